"""``MimicChain``: a serial chain with mimic (coupled) joints, as URDF grippers and hands have.

A URDF joint with ``<mimic joint="l" multiplier="a" offset="b"/>`` moves as ``a * q_l + b``. The
chain's coordinates ``q`` (``k`` of them) are its independent joints and the leaders of its mimic
joints (on the chain or not: a finger usually mimics the other finger's joint); its ``n`` joints
follow them through the affine map

    theta = G q + b,        G (n, k): G[i, c] = a_i when joint i follows coordinate c.

Everything follows from the chain rule, as in Pinocchio's mimic joints:

- forward kinematics ``T(q) = T_full(G q + b)``; Jacobians ``J(q) = J_full(theta) G`` (the columns
  of the joints following one coordinate are combined);
- joint velocities and accelerations ``dtheta = G dq``, ``ddtheta = G ddq``; generalised forces
  ``tau_q = G^T tau_full`` (virtual work); mass matrix ``G^T M_full(theta) G``; forward dynamics
  solves ``G^T M G ddq = tau_q - G^T h(theta, G dq)``, h the bias forces (``rnea`` at zero
  acceleration);
- inverse kinematics runs damped least squares on ``J(q)``.

The map is applied here, at the boundary: the compiled algorithms run on :attr:`full`, the
:class:`mrkit.OpenChain` of all ``n`` joints, so chains without mimic joints pay nothing. A
``MimicChain`` is not an ``OpenChain`` (functions taking an ``OpenChain``, such as the
controllers, ``time_optimal`` or ``to_mr``, see the independent joints only through ``full`` and
``expand``), so no function can silently treat the followers as independent.

Examples
--------
>>> import numpy as np, mrkit
>>> xml = '''<robot name="gripper"><link name="palm"/>
...   <link name="left"><inertial><mass value="0.1"/>
...     <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
...   <link name="right"><inertial><mass value="0.1"/>
...     <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>
...   <joint name="left_joint" type="prismatic"><parent link="palm"/><child link="left"/>
...     <axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
...   <joint name="right_joint" type="prismatic"><parent link="palm"/><child link="right"/>
...     <axis xyz="0 -1 0"/><mimic joint="left_joint"/>
...     <limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
... </robot>'''
>>> right = mrkit.MimicChain.from_urdf(xml, tip_link="right")
>>> right.joint_names, right.full.joint_names     # the coordinate is the leader, off the chain
(['left_joint'], ['right_joint'])
>>> right.fk([0.03])[:3, 3]
array([ 0.  , -0.03,  0.  ])
>>> right.mass_matrix([0.03])
array([[0.1]])
"""

from __future__ import annotations

import os
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import se3
from .chain import IKResult, OpenChain
from .errors import InvalidInputError

__all__ = ["MimicChain"]

_Array = NDArray[np.float64]


class MimicChain:
    """A serial chain whose ``n`` joints follow ``k`` coordinates: ``theta = G q + b`` (see the
    module documentation).

    Parameters
    ----------
    full : OpenChain
        The chain in all its joint coordinates (``n`` joints).
    G : (n, k) array
        ``G[i, c]``: how much joint i moves per unit of coordinate c.
    b : (n,) array
        Joint values at ``q = 0``.
    coordinate_names : list of str, optional
        Names of the ``k`` coordinates (default ``q1..qk``).
    joint_limits : (k, 2) array, optional
        ``[lower, upper]`` of each coordinate (default: none).
    velocity_limits, effort_limits : (k,) arrays, optional
    joint_types : list of str, optional
        ``"revolute"``/``"prismatic"`` per coordinate (default: the type of the first joint it
        drives).
    """

    def __init__(
        self,
        full: OpenChain,
        G: ArrayLike,
        b: ArrayLike | None = None,
        *,
        coordinate_names: list[str] | None = None,
        joint_limits: ArrayLike | None = None,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
        joint_types: list[str] | None = None,
    ) -> None:
        if not isinstance(full, OpenChain):
            raise TypeError(f"full: expected an OpenChain, got {type(full).__name__}")
        n = full.dof
        Gm = np.array(G, dtype=float)
        if Gm.ndim != 2 or Gm.shape[0] != n:
            raise InvalidInputError(f"G: expected ({n}, k), one row per joint, got {Gm.shape}")
        if not np.all(np.isfinite(Gm)):
            raise InvalidInputError("G: contains NaN or infinite entries")
        k = Gm.shape[1]
        bv = np.zeros(n) if b is None else np.array(b, dtype=float)
        if bv.shape != (n,) or not np.all(np.isfinite(bv)):
            raise InvalidInputError(f"b: expected ({n},) finite joint offsets, got {bv.shape}")
        self.full, self.G, self.b = full, Gm, bv
        self.G.flags.writeable = False
        self.b.flags.writeable = False
        self.joint_names = (
            list(coordinate_names)
            if coordinate_names is not None
            else [f"q{i + 1}" for i in range(k)]
        )
        if len(self.joint_names) != k:
            raise InvalidInputError(
                f"coordinate_names: expected {k} names, got {len(self.joint_names)}"
            )
        if joint_types is None:
            first = [int(np.flatnonzero(Gm[:, c])[0]) if Gm[:, c].any() else 0 for c in range(k)]
            joint_types = [full.joint_types[i] if n else "revolute" for i in first]
        self.joint_types = list(joint_types)

        def per(x: ArrayLike | None, name: str, shape: tuple[int, ...], fill: Any) -> _Array:
            a = np.full(shape, fill, dtype=float) if x is None else np.array(x, dtype=float)
            if a.shape != shape or np.isnan(a).any():
                raise InvalidInputError(
                    f"{name}: expected {shape} values without NaN, got {a.shape}"
                )
            a.flags.writeable = False
            return a

        unlimited = np.column_stack([np.full(k, -np.inf), np.full(k, np.inf)])
        self.joint_limits = per(
            unlimited if joint_limits is None else joint_limits, "joint_limits", (k, 2), np.inf
        )
        if np.any(self.joint_limits[:, 0] > self.joint_limits[:, 1]):
            raise InvalidInputError("joint_limits: lower > upper")
        self.velocity_limits = per(velocity_limits, "velocity_limits", (k,), np.inf)
        self.effort_limits = per(effort_limits, "effort_limits", (k,), np.inf)

    @classmethod
    def from_urdf(
        cls,
        path_or_xml: str | os.PathLike[str],
        base_link: str | None = None,
        tip_link: str | None = None,
        *,
        strict: bool = False,
    ) -> MimicChain:
        """The chain from ``base_link`` to ``tip_link`` of a URDF with its mimic joints (see
        :func:`mrkit.urdf.load_urdf` for the conventions). Works for chains without mimic joints
        too (then ``G`` is the identity)."""
        from .urdf import _chain_dict

        d = _chain_dict(path_or_xml, base_link, tip_link)
        full = OpenChain(
            d["M"],
            d["Slist"],
            d["Mlist"],
            d["Glist"],
            joint_limits=np.column_stack([d["lower"], d["upper"]]),
            joint_names=list(d["joint_names"]),
            link_names=[d["base_link"], *d["link_names"]],
            velocity_limits=d["velocity"],
            effort_limits=d["effort"],
            strict=strict,
        )
        n, k = len(d["joint_names"]), len(d["coordinate_names"])
        G = np.zeros((n, k))
        G[np.arange(n), np.asarray(d["mimic_coordinate"], dtype=int)] = d["mimic_multiplier"]
        types = ["prismatic" if t == "prismatic" else "revolute" for t in d["coordinate_types"]]
        return cls(
            full,
            G,
            d["mimic_offset"],
            coordinate_names=list(d["coordinate_names"]),
            joint_limits=np.column_stack([d["coordinate_lower"], d["coordinate_upper"]]),
            velocity_limits=d["coordinate_velocity"],
            effort_limits=d["coordinate_effort"],
            joint_types=types,
        )

    def __repr__(self) -> str:
        return (
            f"MimicChain({self.dof} coordinates {self.joint_names} driving "
            f"{self.full.dof} joints {self.full.joint_names})"
        )

    # ---- the map ----

    @property
    def dof(self) -> int:
        """Number of coordinates k."""
        return int(self.G.shape[1])

    @property
    def M(self) -> _Array:
        """Home configuration of the end-effector frame (at ``q = 0``, i.e. ``theta = b``)."""
        return self.full.fk(self.b)

    def _q(self, q: ArrayLike, name: str) -> _Array:
        a = np.asarray(q, dtype=float)
        if a.shape[-1:] != (self.dof,):
            raise InvalidInputError(
                f"{name}: expected (..., {self.dof}) coordinate values, got {a.shape}"
            )
        if not np.all(np.isfinite(a)):
            raise InvalidInputError(f"{name}: contains NaN or infinite values")
        return a

    def expand(self, q: ArrayLike) -> _Array:
        """All joint values ``theta = G q + b`` (broadcasts over leading axes)."""
        return np.asarray(self._q(q, "q") @ self.G.T + self.b)

    def _rates(self, dq: ArrayLike, name: str) -> _Array:
        return np.asarray(self._q(dq, name) @ self.G.T)

    def _project(self, tau_full: _Array) -> _Array:
        return np.asarray(tau_full @ self.G)

    # ---- kinematics ----

    def fk(self, q: ArrayLike) -> _Array:
        """End-effector pose ``T_sb(q)`` (..., 4, 4)."""
        return self.full.fk(self.expand(q))

    def fk_body(self, q: ArrayLike) -> _Array:
        """End-effector pose by the body-frame product of exponentials (same as :meth:`fk`)."""
        return self.full.fk_body(self.expand(q))

    def link_frames(self, q: ArrayLike) -> _Array:
        """The frames of the n links of :attr:`full` at ``q``."""
        return self.full.link_frames(self.expand(q))

    def jacobian_space(self, q: ArrayLike) -> _Array:
        """Space Jacobian in the coordinates, ``J_s(theta) G`` (..., 6, k)."""
        return np.asarray(self.full.jacobian_space(self.expand(q)) @ self.G)

    def jacobian_body(self, q: ArrayLike) -> _Array:
        """Body Jacobian in the coordinates, ``J_b(theta) G`` (..., 6, k)."""
        return np.asarray(self.full.jacobian_body(self.expand(q)) @ self.G)

    def jacobian(self, q: ArrayLike, frame: str = "space") -> _Array:
        """:meth:`jacobian_space` (``frame="space"``) or :meth:`jacobian_body` (``"body"``)."""
        if frame == "space":
            return self.jacobian_space(q)
        if frame == "body":
            return self.jacobian_body(q)
        raise InvalidInputError(f"frame: expected 'space' or 'body', got {frame!r}")

    def ik(
        self,
        T_target: ArrayLike,
        q0: ArrayLike | None = None,
        *,
        tol_orientation: float = 1e-9,
        tol_position: float = 1e-9,
        max_iterations: int = 500,
        max_restarts: int = 20,
        seed: int = 0,
    ) -> IKResult:
        """Inverse kinematics in the coordinates: damped least squares on the body twist error
        ``log(T(q)^-1 T_target)`` with :meth:`jacobian_body`, coordinates clipped to their
        limits, seeded random restarts. Returns an :class:`mrkit.chain.IKResult`; an unreachable
        target gives ``converged=False`` and the closest configuration found."""
        Td = np.asarray(T_target, dtype=float)
        if Td.shape != (4, 4) or not se3.is_member(Td):
            raise InvalidInputError(f"T_target: expected a (4, 4) transform, got shape {Td.shape}")
        if not (tol_orientation > 0 and tol_position > 0):
            raise InvalidInputError("tol_orientation, tol_position: expected positive tolerances")
        lo, hi = self.joint_limits[:, 0], self.joint_limits[:, 1]
        rng = np.random.default_rng(seed)

        def start() -> _Array:
            a, b = np.maximum(lo, -np.pi), np.minimum(hi, np.pi)
            return np.asarray(rng.uniform(a, np.maximum(a, b)))

        q = start() if q0 is None else np.clip(self._q(q0, "q0").astype(float), lo, hi)
        best = (np.inf, q.copy(), np.inf, np.inf)
        used = 0
        for restart in range(max_restarts + 1):
            lam = 1e-3
            for _ in range(max_iterations):
                used += 1
                V = se3.log(se3.inverse(self.fk(q)) @ Td)
                ew, ev = (
                    float(np.linalg.norm(V[:3])),
                    float(np.linalg.norm(self.fk(q)[:3, 3] - Td[:3, 3])),
                )
                if ew + ev < best[0]:
                    best = (ew + ev, q.copy(), ew, ev)
                if ew <= tol_orientation and ev <= tol_position:
                    return IKResult(q, True, used, restart, ew, ev)
                J = self.jacobian_body(q)
                step = np.linalg.solve(J.T @ J + lam * np.eye(self.dof), J.T @ V)
                qn = np.clip(q + step, lo, hi)
                Vn = se3.log(se3.inverse(self.fk(qn)) @ Td)
                if np.linalg.norm(Vn) < np.linalg.norm(V):
                    q, lam = qn, max(lam / 3, 1e-12)
                else:
                    lam *= 5
                    if lam > 1e8:
                        break
            q = start()
        _, qb, ew, ev = best
        return IKResult(qb, False, used, max_restarts, ew, ev)

    # ---- dynamics: tau_q = G^T tau_full, M_q = G^T M G ----

    def inverse_dynamics(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        ddq: ArrayLike,
        g: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
    ) -> _Array:
        """Generalised forces ``G^T tau_full(theta, G dq, G ddq)`` (..., k)."""
        tau = self.full.inverse_dynamics(
            self.expand(q), self._rates(dq, "dq"), self._rates(ddq, "ddq"), g, f_tip
        )
        return self._project(tau)

    rnea = inverse_dynamics

    def mass_matrix(self, q: ArrayLike) -> _Array:
        """``G^T M_full(theta) G`` (..., k, k)."""
        Mf = self.full.mass_matrix(self.expand(q))
        return np.asarray(np.swapaxes(Mf @ self.G, -1, -2) @ self.G)

    def gravity_forces(self, q: ArrayLike, g: ArrayLike | None = None) -> _Array:
        """``G^T g_full(theta)``."""
        return self._project(self.full.gravity_forces(self.expand(q), g))

    def velocity_forces(self, q: ArrayLike, dq: ArrayLike) -> _Array:
        """``G^T c_full(theta, G dq)`` (Coriolis and centripetal)."""
        return self._project(self.full.velocity_forces(self.expand(q), self._rates(dq, "dq")))

    def end_effector_forces(self, q: ArrayLike, f_tip: ArrayLike) -> _Array:
        """``G^T tau_full`` for the tip wrench ``f_tip`` (as
        :meth:`mrkit.OpenChain.end_effector_forces`)."""
        return self._project(self.full.end_effector_forces(self.expand(q), f_tip))

    def forward_dynamics(
        self,
        q: ArrayLike,
        dq: ArrayLike,
        tau: ArrayLike,
        g: ArrayLike | None = None,
        f_tip: ArrayLike | None = None,
    ) -> _Array:
        """Coordinate accelerations: ``G^T M G ddq = tau - G^T h(theta, G dq)``; a singular
        ``G^T M G`` raises :class:`numpy.linalg.LinAlgError` (a ValueError)."""
        th, dth = self.expand(q), self._rates(dq, "dq")
        t = self._q(tau, "tau")
        h = self._project(self.full.inverse_dynamics(th, dth, np.zeros_like(dth), g, f_tip))
        Mq = self.mass_matrix(q)
        return np.asarray(np.linalg.solve(Mq, (t - h)[..., None])[..., 0])
