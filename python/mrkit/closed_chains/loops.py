"""General closed chains: loops of joints with screw axes (book sections 7.2-7.3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError
from ._common import RANK_TOL, Singularity, _Array, _scalar_or_array, _singularity


@dataclass(frozen=True)
class LoopClosure:
    """Outcome of :meth:`LoopChain.solve_passive`.

    Attributes
    ----------
    theta : ndarray (..., n)
        All joint values, the actuated ones as given.
    converged : bool or ndarray of bool (...)
        The stacked closure residual is within ``tol``.
    iterations : int or ndarray of int (...)
    residual : float or ndarray (...)
        Largest component of the closure residual.
    """

    theta: _Array
    converged: Any
    iterations: Any
    residual: Any


def _steps(steps: Any, name: str) -> list[tuple[int, float]]:
    out = []
    for s in steps:
        if isinstance(s, (int, np.integer)):
            out.append((int(s), 1.0))
        else:
            j, d = s
            out.append((int(j), float(d)))
    return out


class LoopChain:
    """A closed chain as loops of joints with screw axes (book sections 7.2-7.3).

    Joint ``j`` has the screw axis ``S_j = (omega, v)`` in the fixed frame at the home
    configuration theta = 0, which must be assembled. A loop lists the joints met walking from
    the ground around to the ground, each as an index or ``(index, -1)`` when the walk passes
    the joint from its child link to its parent; its closure is
    ``log(prod_k exp([S_jk] s_k theta_jk)) = 0``. Stacking the loops' space Jacobians gives the
    constraint Jacobian ``H = [H_a H_p]`` split by the ``actuated`` joints; the end effector is
    reached by the joint path ``end_effector[0]`` from the ground with home pose
    ``end_effector[1]``.

    * passive rates ``thetadot_p = -H_p^+ H_a thetadot_a`` (:meth:`passive_jacobian`);
    * forward Jacobian ``V_s = J_a thetadot_a``, ``J_a = J_ee,a - J_ee,p H_p^+ H_a``;
    * ``planar=True`` keeps the closure rows (omega_z, v_x, v_y) of planar mechanisms.

    Examples
    --------
    A four-bar (ground 4, crank 1, coupler 3.5, output 3) as one loop of four revolute joints:

    >>> import numpy as np
    >>> from mrkit.closed_chains import FourBar, LoopChain
    >>> fb = FourBar(4.0, 1.0, 3.5, 3.0)
    >>> s = fb.fk(0.7)
    >>> A = np.array([np.cos(0.7), np.sin(0.7)])
    >>> B = A + 3.5 * np.array([np.cos(s.theta_coupler[0]), np.sin(s.theta_coupler[0])])
    >>> rz = lambda q: [0, 0, 1, q[1], -q[0], 0]
    >>> lc = LoopChain([rz([0, 0]), rz(A), rz(B), rz([4, 0])], loops=[[0, 1, 2, 3]],
    ...                actuated=[0], end_effector=([0, 1], np.eye(4)), planar=True)
    >>> r = lc.solve_passive([0.1, 0, 0, 0])
    >>> th4 = s.theta_output[0] + r.theta[:3].sum()          # relative angles add up
    >>> bool(r.converged), bool(abs(th4 - fb.fk(0.8).theta_output[0]) < 1e-10)
    (True, True)
    """

    def __init__(
        self,
        screw_axes: ArrayLike,
        loops: Any,
        actuated: Any,
        end_effector: tuple[Any, ArrayLike] | None = None,
        planar: bool = False,
    ) -> None:
        path, home = ([], np.eye(4)) if end_effector is None else end_effector
        self._core = _core.LoopChain(
            screw_axes,
            [_steps(l, "loops") for l in loops],
            [int(a) for a in actuated],
            _steps(path, "end_effector"),
            home,
            bool(planar),
        )

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self._core.dof

    @property
    def actuated(self) -> list[int]:
        return self._core.actuated

    @property
    def passive(self) -> list[int]:
        return self._core.passive

    def closure(self, theta: ArrayLike) -> _Array:
        """Stacked loop-closure residuals ``(..., m)`` (6, or 3 if planar, per loop) of joint
        values ``(..., n)``."""
        return self._core.closure(theta)

    def constraint_jacobian(self, theta: ArrayLike) -> _Array:
        """``H`` ``(..., m, n)``: the loops' space Jacobians stacked."""
        return self._core.constraint_jacobian(theta)

    def passive_jacobian(self, theta: ArrayLike) -> _Array:
        """``dtheta_p/dtheta_a = -H_p^+ H_a`` ``(..., n_p, n_a)``; ValueError at an actuator
        singularity."""
        return self._core.passive_jacobian(theta)

    def forward_jacobian(self, theta: ArrayLike) -> _Array:
        """``J_a`` ``(..., 6, n_a)``: the end effector's space twist (omega, v) per actuated
        rate."""
        return self._core.forward_jacobian(theta)

    def actuator_forces(self, theta: ArrayLike, wrench: ArrayLike) -> _Array:
        """Statics (book section 7.3): the actuator forces or torques ``tau = J_a^T F``
        ``(..., n_a)`` that apply the end-effector wrench ``F = (m, f)`` (fixed frame, the
        partner of the space twist), so that ``tau . thetadot_a = F . V_s`` (virtual work). To
        hold a load ``F_ext``, pass ``-F_ext``. ValueError at an actuator singularity."""
        J = self.forward_jacobian(theta)
        return np.einsum("...ji,...j->...i", J, np.asarray(wrench, dtype=np.float64))

    def end_effector(self, theta: ArrayLike) -> _Array:
        """The end-effector poses ``(..., 4, 4)`` along its joint path."""
        return self._core.end_effector(theta)

    def solve_passive(
        self, theta: ArrayLike, tol: float = 1e-12, max_iterations: int = 100
    ) -> LoopClosure:
        """Forward kinematics: hold the actuated joints of ``theta`` and solve the closures for
        the passive ones, starting from their values in ``theta``, by Gauss-Newton
        ``theta_p <- theta_p - H_p^+ h(theta)``. Batched over ``(..., n)`` (one solve per
        element, each from its own start)."""
        if not isinstance(max_iterations, (int, np.integer)) or max_iterations < 0:
            raise InvalidInputError(
                f"max_iterations: expected a non-negative int, got {max_iterations!r}"
            )
        d = self._core.solve_passive(theta, float(tol), int(max_iterations))
        n = self.dof
        return LoopClosure(
            theta=d[..., :n],
            converged=_scalar_or_array(d[..., n] > 0.5),
            iterations=_scalar_or_array(d[..., n + 1].astype(np.int64)),
            residual=_scalar_or_array(d[..., n + 2]),
        )

    def singularity(self, theta: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Section 7.4's classification from the ranks of ``H``, ``H_p`` and the end-effector
        Jacobian on the tangent space."""
        return _singularity(self._core.singularity(theta, float(tol)))
