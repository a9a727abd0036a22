"""``OpenChain``: the constant description of a serial robot (book chapters 4 to 8).

The class is the compiled ``mrkit._core.OpenChain`` (kinematics and dynamics run in Rust),
subclassed here so that Python-side conveniences (constructors from the exercises'
descriptions, result objects, pickling) live next to it.

Conventions: twists are (omega, v), wrenches (m, f); ``T_sb`` is the end-effector frame {b} in
the space frame {s}; joint vectors are ``(n,)`` with leading batch axes accepted by ``fk``,
``fk_body``, ``link_frames``, the Jacobians and ``ik``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core
from .errors import InvalidInputError

__all__ = ["OpenChain", "IKResult", "Ellipsoid"]

_Array = NDArray[np.float64]

#: The outcome of :meth:`OpenChain.ik`, a compiled class (also ``mrkit.IKResult``).
IKResult = _core.IKResult

# Let doctest (pytest --doctest-modules) find the compiled class's examples.
__test__ = {"IKResult": IKResult.__doc__ or ""}


@dataclass(frozen=True)
class Ellipsoid:
    """A manipulability or force ellipsoid (book section 5.4).

    Attributes
    ----------
    semi_axes : ndarray (3,)
        Principal semi-axis lengths, longest first.
    directions : ndarray (3, 3)
        Unit principal directions as columns, in the order of ``semi_axes``.
    eigenvalues : ndarray (3,)
        Eigenvalues of ``A = J J^T``, largest first.
    mu1, mu2, mu3 : float
        ``mu1`` = longest / shortest semi-axis, ``mu2 = mu1**2`` (condition number of A),
        ``mu3`` = sqrt(det A) for the manipulability ellipsoid, 1/sqrt(det A) for the force
        ellipsoid. ``inf`` at a singularity.
    """

    semi_axes: _Array
    directions: _Array
    eigenvalues: _Array
    mu1: Any
    mu2: Any
    mu3: Any


def _rebuild(cls: type, M: Any, Slist: Any, Mlist: Any, Glist: Any, kw: dict[str, Any]) -> Any:
    return cls(M, Slist, Mlist, Glist, **kw)


def _limit_kwargs(
    joint_limits: ArrayLike | None,
    joint_names: Sequence[str] | None,
    link_names: Sequence[str] | None,
    velocity_limits: ArrayLike | None,
    effort_limits: ArrayLike | None,
) -> dict[str, Any]:
    return dict(
        joint_limits=joint_limits,
        joint_names=None if joint_names is None else list(joint_names),
        link_names=None if link_names is None else list(link_names),
        velocity_limits=velocity_limits,
        effort_limits=effort_limits,
    )


class OpenChain(_core.OpenChain):
    """A serial chain of revolute and prismatic joints (product-of-exponentials model, eq. 4.14).

    Build it with :meth:`from_mr` (the reference's ``M``, ``Slist``, ``Mlist``, ``Glist``),
    :meth:`from_body` (``M``, ``Blist``) or :meth:`from_axes` (joint axes and points, as the
    exercises describe robots). The constructor ``OpenChain(M, Slist, Mlist=None, Glist=None,
    *, body=False, joint_limits=None, joint_names=None, link_names=None, velocity_limits=None,
    effort_limits=None, allow_pitch=False, strict=False)`` is the same as :meth:`from_mr`.

    Spatial inertias no rigid body has (principal moments breaking ``I1 + I2 >= I3``, slightly
    negative ones, off the rigid-body block structure) are computed with as given and reported
    once per model by a :class:`mrkit.PhysicallyImpossibleInertiaWarning` naming the links;
    ``strict=True`` raises ValueError instead. Non-finite, asymmetric or negative-mass inertias
    always raise.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[0, 3] = 2.0
    >>> S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], dtype=float).T
    >>> chain = mrkit.OpenChain.from_mr(M, S)
    >>> chain.dof, chain.joint_types
    (2, ['revolute', 'revolute'])
    >>> np.round(chain.fk([0.0, np.pi / 2])[:3, 3], 12)
    array([1., 1., 0.])
    >>> chain.fk(np.zeros((5, 2))).shape
    (5, 4, 4)
    """

    @classmethod
    def from_mr(
        cls,
        M: ArrayLike,
        Slist: ArrayLike,
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
        *,
        joint_limits: ArrayLike | None = None,
        joint_names: Sequence[str] | None = None,
        link_names: Sequence[str] | None = None,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
        allow_pitch: bool = False,
        strict: bool = False,
    ) -> OpenChain:
        """From the reference's lists: ``M`` (4, 4), ``Slist`` (6, n) with the space-frame screw
        axes as columns, and optionally ``Mlist`` (n+1, 4, 4) and ``Glist`` (n, 6, 6) for
        dynamics.

        Joint types follow from the axes (``|omega| = 1``: revolute, ``omega = 0`` and
        ``|v| = 1``: prismatic). ``joint_limits`` is (n, 2) rows ``[lower, upper]`` (``±inf``
        for none); names default to ``joint1..jointn`` and ``base, link1..linkn``. ``strict``
        refuses physically impossible inertias instead of warning.

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]], dtype=float).T
        >>> c = mrkit.OpenChain.from_mr(np.eye(4), S, joint_limits=[[-1, 1], [0, 0.5]])
        >>> c.joint_types
        ['revolute', 'prismatic']
        >>> c.joint_limits
        array([[-1. ,  1. ],
               [ 0. ,  0.5]])
        """
        kw = _limit_kwargs(joint_limits, joint_names, link_names, velocity_limits, effort_limits)
        return cls(M, Slist, Mlist, Glist, allow_pitch=allow_pitch, strict=strict, **kw)

    @classmethod
    def from_body(
        cls,
        M: ArrayLike,
        Blist: ArrayLike,
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
        *,
        joint_limits: ArrayLike | None = None,
        joint_names: Sequence[str] | None = None,
        link_names: Sequence[str] | None = None,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
        allow_pitch: bool = False,
        strict: bool = False,
    ) -> OpenChain:
        """From ``M`` and the body-frame screw axes ``Blist`` (6, n) as columns (eq. 4.16);
        ``S_i = [Ad_M] B_i``.

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M = np.eye(4); M[0, 3] = 2.0
        >>> c = mrkit.OpenChain.from_body(M, [[0], [0], [1], [0], [2], [0]])
        >>> c.Slist[:, 0]
        array([0., 0., 1., 0., 0., 0.])
        """
        kw = _limit_kwargs(joint_limits, joint_names, link_names, velocity_limits, effort_limits)
        return cls(M, Blist, Mlist, Glist, body=True, allow_pitch=allow_pitch, strict=strict, **kw)

    @classmethod
    def from_axes(
        cls,
        M: ArrayLike,
        axes: ArrayLike,
        points: ArrayLike | None = None,
        joint_types: str | Sequence[str] | None = None,
        *,
        frame: str = "space",
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
        joint_limits: ArrayLike | None = None,
        joint_names: Sequence[str] | None = None,
        link_names: Sequence[str] | None = None,
        velocity_limits: ArrayLike | None = None,
        effort_limits: ArrayLike | None = None,
        strict: bool = False,
    ) -> OpenChain:
        """From joint axes and points, the way the exercises describe robots (section 4.1.1).

        Revolute joint i turns about the unit axis ``axes[i]`` through the point ``points[i]``:
        ``S_i = (omega, -omega x q)``. Prismatic joint i slides along the unit direction
        ``axes[i]``: ``S_i = (0, v)`` (its point is ignored). ``joint_types`` is a string such as
        ``"RRPR"`` or a list of ``"revolute"``/``"prismatic"`` (default: all revolute).
        With ``frame="body"`` axes and points are given in the end-effector frame {b} at home.

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M = np.eye(4); M[:3, 3] = [0.4, 0, 0]
        >>> c = mrkit.OpenChain.from_axes(M, [[0, 0, 1], [0, 0, 1], [1, 0, 0]],
        ...                               [[0, 0, 0], [0.2, 0, 0], [0, 0, 0]], "RRP")
        >>> c.Slist
        array([[ 0. ,  0. ,  0. ],
               [ 0. ,  0. ,  0. ],
               [ 1. ,  1. ,  0. ],
               [ 0. ,  0. ,  1. ],
               [ 0. , -0.2,  0. ],
               [ 0. ,  0. ,  0. ]])
        """
        w = _args.array("axes", axes)
        if w.ndim != 2 or w.shape[1] != 3:
            raise InvalidInputError(
                f"axes: expected (n, 3) joint axes, one row per joint, got {w.shape}"
            )
        n = w.shape[0]
        q = np.zeros((n, 3)) if points is None else _args.array("points", points)
        if q.shape != (n, 3):
            raise InvalidInputError(
                f"points: expected ({n}, 3) points on the joint axes, got {q.shape}"
            )
        if joint_types is None:
            kinds = ["R"] * n
        elif isinstance(joint_types, str) or hasattr(joint_types, "__iter__"):
            kinds = [str(k)[:1].upper() for k in joint_types]
        else:
            raise TypeError(
                f"joint_types: expected a string or a sequence of joint types, got "
                f"{type(joint_types).__name__}"
            )
        if len(kinds) != n or any(k not in ("R", "P") for k in kinds):
            raise InvalidInputError(
                f"joint_types: expected {n} entries 'R'/'P' (or 'revolute'/'prismatic'), "
                f"got {joint_types!r}"
            )
        if not (np.all(np.isfinite(w)) and np.all(np.isfinite(q))):
            raise InvalidInputError("axes, points: contain NaN or infinite entries")
        norms = np.linalg.norm(w, axis=1)
        bad = np.flatnonzero(np.abs(norms - 1.0) > 1e-6)
        if bad.size:
            i = int(bad[0])
            raise InvalidInputError(f"axes[{i}]: expected a unit vector, got norm {norms[i]:.6g}")
        S = np.zeros((6, n))
        for i, k in enumerate(kinds):
            if k == "R":
                S[:3, i] = w[i]
                S[3:, i] = -np.cross(w[i], q[i])
            else:
                S[3:, i] = w[i]
        S += 0.0  # no negative zeros
        if frame not in ("space", "body"):
            raise InvalidInputError(f"frame: expected 'space' or 'body', got {frame!r}")
        kw = _limit_kwargs(joint_limits, joint_names, link_names, velocity_limits, effort_limits)
        return cls(M, S, Mlist, Glist, body=frame == "body", strict=strict, **kw)

    @classmethod
    def from_urdf(
        cls,
        path_or_xml: str | os.PathLike[str],
        base_link: str | None = None,
        tip_link: str | None = None,
        *,
        strict: bool = False,
    ) -> OpenChain:
        """The chain from ``base_link`` to ``tip_link`` of a URDF (a path, or the XML text) with
        inertias, joint names, link names (base first) and limits; see
        :func:`mrkit.urdf.load_urdf` for the conventions. ``strict`` refuses physically
        impossible inertias instead of warning. A chain with mimic joints raises ValueError:
        it is a :class:`mrkit.MimicChain` (``MimicChain.from_urdf``).

        Examples
        --------
        >>> import mrkit
        >>> xml = '''<robot name="r"><link name="base"/>
        ...   <link name="arm"><inertial><origin xyz="0.5 0 0"/><mass value="1"/>
        ...     <inertia ixx="0" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
        ...   <joint name="shoulder" type="continuous"><parent link="base"/><child link="arm"/>
        ...     <axis xyz="0 0 1"/></joint></robot>'''
        >>> c = mrkit.OpenChain.from_urdf(xml)
        >>> c.joint_names, c.link_names
        (['shoulder'], ['base', 'arm'])
        >>> c.mass_matrix([0.0]).round(6)      # 0.02 + 1 kg * (0.5 m)^2
        array([[0.27]])
        """
        from .urdf import _uncoupled_dict  # urdf.py imports this module

        d = _uncoupled_dict(path_or_xml, base_link, tip_link)
        return cls(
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

    def to_mr(self) -> tuple[_Array, _Array, _Array | None, _Array | None]:
        """``(M, Slist, Mlist, Glist)`` for the reference functions (``None`` when absent).

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M, S, Ml, Gl = mrkit.OpenChain.from_mr(np.eye(4), np.eye(6)[:, [2]]).to_mr()
        >>> S.shape, Ml is None
        ((6, 1), True)
        """
        return self.M, self.Slist, self.Mlist, self.Glist

    def __reduce__(self) -> tuple[Any, ...]:
        kw = dict(
            joint_limits=self.joint_limits,
            joint_names=self.joint_names,
            link_names=self.link_names,
            velocity_limits=self.velocity_limits,
            effort_limits=self.effort_limits,
            allow_pitch=True,
        )
        return (_rebuild, (type(self), self.M, self.Slist, self.Mlist, self.Glist, kw))

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, _core.OpenChain):
            return NotImplemented
        a, b = self.__reduce__()[1], OpenChain.__reduce__(other)[1]  # type: ignore[arg-type]
        same = all(
            (x is None and y is None) or (x is not None and y is not None and np.array_equal(x, y))
            for x, y in zip(a[1:5], b[1:5])
        )
        return same and all(np.array_equal(np.asarray(a[5][k]), np.asarray(b[5][k])) for k in a[5])

    __hash__ = None  # type: ignore[assignment]

    def plot(self, theta: ArrayLike | None = None, ax: Any = None, **options: Any) -> Any:
        """Draw the stick-and-cylinder model at ``theta`` (default: home) and return the
        matplotlib figure; see :func:`mrkit.plot.draw_chain` for the options."""
        from .plot import draw_chain  # matplotlib is imported only when drawing

        return draw_chain(self, theta, ax, **options)

    def show(self, theta: ArrayLike | None = None, *, block: bool = False, **options: Any) -> Any:
        """Open the chain at ``theta`` in the 3D viewer in the browser and return the
        :class:`mrkit.viewer.Viewer` (its URL is printed); see :func:`mrkit.viewer.show`."""
        from .viewer import show  # viser is imported only when viewing

        return show(self, theta, block=block, **options)

    # ---- kinematics conveniences (the heavy lifting is in Rust) ----

    def jacobian(self, theta: ArrayLike, frame: str = "space") -> _Array:
        """The space (``frame="space"``, eq. 5.11) or body (eq. 5.18) Jacobian, (..., 6, n)."""
        if _args.choice("frame", frame, ("space", "body")) == "space":
            return self.jacobian_space(theta)
        return self.jacobian_body(theta)

    def joint_torques(self, theta: ArrayLike, wrench: ArrayLike, frame: str = "space") -> _Array:
        """Joint forces/torques ``tau = J^T(theta) F`` that produce the end-effector wrench
        ``F = (m, f)`` given in {s} (``frame="space"``) or {b} (eq. 5.26). Broadcasts over
        leading axes.

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M = np.eye(4); M[0, 3] = 1.0
        >>> c = mrkit.OpenChain.from_axes(M, [[0, 0, 1]])
        >>> c.joint_torques([0.0], [0, 0, 0, 0, 2.0, 0], frame="body")  # 2 N along y_b at 1 m
        array([2.])
        >>> c.joint_torques([0.0], [0, 0, 0, 0, 2.0, 0])  # the same force through {s}'s origin
        array([0.])
        """
        J = self.jacobian(theta, frame)
        F = _args.array("wrench", wrench)
        if F.shape[-1:] != (6,):
            raise InvalidInputError(f"wrench: expected (..., 6) wrenches (m, f), got {F.shape}")
        return np.einsum("...ji,...j->...i", J, F)

    def _ell(self, theta: ArrayLike, frame: str, part: str, force: bool) -> Ellipsoid:
        d = self._ellipsoid(theta, frame, part, force)
        lead = d.shape[:-1]
        return Ellipsoid(
            semi_axes=d[..., 0:3],
            directions=d[..., 3:12].reshape(lead + (3, 3)),
            eigenvalues=d[..., 12:15],
            mu1=d[..., 15] if lead else float(d[15]),
            mu2=d[..., 16] if lead else float(d[16]),
            mu3=d[..., 17] if lead else float(d[17]),
        )

    def manipulability_ellipsoid(
        self, theta: ArrayLike, frame: str = "space", part: str = "angular"
    ) -> Ellipsoid:
        """The manipulability ellipsoid of the angular (``part="angular"``: rows J_omega) or
        linear (``"linear"``: rows J_v) part of the space or body Jacobian, or of the position
        Jacobian of the end-effector origin (``"position"``), with the measures mu1, mu2, mu3 of
        section 5.4. ``A = J J^T``; semi-axes ``sqrt(lambda_i)``.

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M = np.eye(4); M[0, 3] = 2.0
        >>> S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], dtype=float).T
        >>> e = mrkit.OpenChain.from_mr(M, S).manipulability_ellipsoid([0, np.pi/2], part="position")
        >>> round(e.mu2, 9)   # planar 2R: A = diag(...) has a zero eigenvalue along z
        inf
        """
        return self._ell(theta, frame, part, False)

    def force_ellipsoid(
        self, theta: ArrayLike, frame: str = "space", part: str = "angular"
    ) -> Ellipsoid:
        """The force ellipsoid ``f^T (J J^T) f <= 1`` of the same blocks as
        :meth:`manipulability_ellipsoid` (eq. 5.33): semi-axes ``1/sqrt(lambda_i)``,
        ``mu3 = 1/sqrt(det A)``."""
        return self._ell(theta, frame, part, True)

    def ik(
        self,
        T_target: ArrayLike,
        theta0: ArrayLike | None = None,
        *,
        tol_orientation: float = 1e-9,
        tol_position: float = 1e-9,
        position_only: bool = False,
        respect_limits: bool = True,
        max_iterations: int = 3000,
        max_iterations_per_start: int = 60,
        max_restarts: int = 100,
        seed: int = 0,
        timeout: float | None = None,
        method: str = "auto",
    ) -> IKResult:
        """Inverse kinematics: joint values that put {b} at ``T_target`` (book chapter 6).

        With ``method="auto"`` (default), a chain that admits a closed form
        (:attr:`ik_closed_form`) and a full-pose target are solved in closed form: of the
        solutions of :meth:`ik_all` within the joint limits, each revolute angle shifted by the
        multiple of 2π within its limits nearest to the guess (unlimited joints stay in
        (-pi, pi]), the one nearest to ``theta0`` (Euclidean distance; θ = 0 projected into the
        limits when no guess is given) is the result, with ``iterations`` 0 and
        ``method="closed_form"``. A 7R arm takes its redundant joint (:attr:`ik_redundant_joint`)
        at the guess's value. When no solution lies within the limits, the numerical solver
        runs. ``method="numerical"`` always runs it; ``method="closed_form"`` never does (a
        chain without a closed form raises ValueError; no solution gives ``converged=False``
        and the guess).

        Levenberg-Marquardt (damped least squares) with adaptive damping on the orientation
        error ``log(R_d R^T)`` (rad) and the position error ``p_d - p`` (m), joint limits
        respected, revolute angles wrapped into the limits (or (-pi, pi]), and seeded random
        restarts when a start stalls. Never raises for an unreachable target: the result has
        ``converged=False`` and the closest configuration found.

        Parameters
        ----------
        T_target : (..., 4, 4) array, or (..., 3) positions when ``position_only``
            Target poses of {b} in {s}; leading axes are a batch (solved in Rust, in parallel).
        theta0 : (n,) or (..., n) array, optional
            First guess (shared or one per target); default: a seeded random configuration.
        tol_orientation, tol_position : float
            Tolerances on the rotation angle (rad) and on the distance (m) to the target.
        position_only : bool
            Reach only the position of the end-effector origin.
        respect_limits : bool
            Keep joints inside their limits (default). Revolute angles are always wrapped.
        max_iterations, max_iterations_per_start, max_restarts : int
            Total iteration budget, iterations before a start counts as stalled, and random
            restarts allowed.
        seed : int
            Seed of the restart generator (target k of a batch uses ``seed + k``).
        timeout : float, optional
            Wall-time budget per target (s).
        method : {"auto", "closed_form", "numerical"}
            Which solver (above).

        Examples
        --------
        >>> import numpy as np, mrkit
        >>> M = np.eye(4); M[0, 3] = 2.0
        >>> S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], dtype=float).T
        >>> c = mrkit.OpenChain.from_mr(M, S)
        >>> r = c.ik(c.fk([0.3, -0.8]), theta0=[0.0, -0.5])
        >>> r.converged, np.round(r.theta, 9)
        (True, array([ 0.3, -0.8]))
        >>> far = np.eye(4); far[0, 3] = 3.0
        >>> r = c.ik(far)                      # out of reach: not an error
        >>> r.converged, round(r.position_error, 9)
        (False, 1.0)
        >>> ur5 = mrkit.robots.ur5()
        >>> r = ur5.ik(ur5.fk([0.1, -0.5, 0.9, 0.3, 1.2, -0.4]), theta0=np.zeros(6))
        >>> r.method, r.iterations, np.round(r.theta, 9)
        ('closed_form', 0, array([ 0.1, -0.5,  0.9,  0.3,  1.2, -0.4]))
        """
        method = _args.choice("method", method, ("auto", "closed_form", "numerical"))
        if method == "closed_form" and position_only:
            raise InvalidInputError("position_only: method='closed_form' solves full poses")
        if method == "closed_form" or (
            method == "auto" and not position_only and self.ik_closed_form is not None
        ):
            return self._ik_closed_form(
                T_target,
                theta0,
                method,
                tol_orientation,
                tol_position,
                position_only,
                respect_limits,
                max_iterations_per_start,
                max_iterations,
                max_restarts,
                seed,
                timeout,
            )
        if not position_only and isinstance(T_target, np.ndarray) and T_target.shape == (4, 4):
            # One target: the fast path (positional call, no batch set-up).
            return self._ik1(
                T_target,
                theta0,
                tol_orientation,
                tol_position,
                position_only,
                respect_limits,
                max_iterations_per_start,
                max_iterations,
                max_restarts,
                seed,
                timeout,
            )
        T = _args.array("T_target", T_target)
        if position_only and T.shape[-1:] == (3,) and T.shape[-2:] != (4, 3):
            full = np.broadcast_to(np.eye(4), T.shape[:-1] + (4, 4)).copy()
            full[..., :3, 3] = T
            T = full
        return self._ik(
            T,
            theta0,
            tol_orientation=tol_orientation,
            tol_position=tol_position,
            position_only=position_only,
            respect_limits=respect_limits,
            max_iterations_per_start=max_iterations_per_start,
            max_iterations=max_iterations,
            max_restarts=max_restarts,
            seed=seed,
            timeout=timeout,
        )
