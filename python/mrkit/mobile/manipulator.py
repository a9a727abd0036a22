"""Mobile manipulators (book section 13.5): a wheeled base carrying an arm, and the kinematic
task-space feedback controller of eq. 13.37 (the book's capstone project).

The configuration is ``(phi, x, y, theta_1..theta_n, wheel angles 1..m)`` and the controls
``(wheel speeds 1..m, joint speeds 1..n)``. ``T_se(config) = T_sb(q) T_b0 T_0e(theta)`` and the
end-effector Jacobian ``J_e = [J_base, J_arm]`` (6, m + n) in {e}, with
``J_base = [Ad_{T_0e^-1 T_b0^-1}] F6`` (F6 is F padded with zero rows for omega_x, omega_y, v_z).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..chain import OpenChain
from ..errors import InvalidInputError

__all__ = ["FeedbackResult", "MobileManipulator", "feedback_control", "gain_matrix", "youbot"]

Array = NDArray[np.float64]


class MobileManipulator(_core.MobileManipulator):
    """A base (:class:`~mrkit.mobile.WheeledBase`), an arm (:class:`~mrkit.OpenChain`, its
    home pose ``M_0e`` and screw axes in its base frame {0}) mounted at ``T_b0`` in the chassis
    frame {b}, and the height of {b} above the floor.

    Methods (computed in the core): ``T_se(config)`` (batched over leading axes),
    ``jacobian_e(config)`` (6, m + n), ``next_state(config, controls, dt, max_speed=None)`` (one
    Euler step of the arm and wheel angles with the controls clipped to +-max_speed, the chassis
    by exact odometry), ``speeds(config, V, dt, pinv_tol=1e-3, avoid_limits=True)`` (``J_e^+ V``
    with singular values below ``pinv_tol`` dropped; with ``avoid_limits``, the columns of arm
    joints that would pass a limit in the next step while moving outward are zeroed and the
    speeds recomputed; returns the speeds and the per-joint dropped flags).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> yb = mob.youbot()
    >>> yb.T_se(np.zeros(12))[:3, 3].round(4).tolist()    # 0.1662 + 0.033, 0.0963 + 0.0026 + 0.6546
    [0.1992, 0.0, 0.7535]
    >>> yb.jacobian_e(np.zeros(12)).shape
    (6, 9)
    """

    @property
    def config_size(self) -> int:
        """3 + n + m."""
        return 3 + self.n_joints + self.n_wheels


def youbot(joint_limits: ArrayLike | None = None) -> MobileManipulator:
    """The KUKA youBot of the book's capstone: the base of :func:`~mrkit.mobile.youbot_base`,
    ``T_b0`` = translation (0.1662, 0, 0.0026), ``M_0e`` = translation (0.033, 0, 0.6546), body
    screw axes ``B1 = (0,0,1, 0,0.033,0)``, ``B2 = (0,-1,0, -0.5076,0,0)``,
    ``B3 = (0,-1,0, -0.3526,0,0)``, ``B4 = (0,-1,0, -0.2176,0,0)``, ``B5 = (0,0,1, 0,0,0)``, chassis
    frame 0.0963 m above the floor. ``joint_limits`` (5, 2) rows ``(lower, upper)`` bound the arm
    joints (none by default).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> yb = mob.youbot()
    >>> q = np.zeros(12)
    >>> for _ in range(100):
    ...     q = yb.next_state(q, [10, 10, 10, 10, 0, 0, 0, 0, 0], 0.01)
    >>> (q[:3].round(12) + 0.0).tolist()                        # 10 r = 0.475 m along x_b
    [0.0, 0.475, 0.0]
    """
    core = _core.MobileManipulator._youbot()
    arm = core.arm
    chain = OpenChain(arm.M, arm.Blist, body=True, joint_limits=joint_limits)
    return MobileManipulator(core.base, core.T_b0, chain, core.chassis_height)


def gain_matrix(K: Any, name: str) -> Array:
    """A gain as a (6, 6) matrix: a scalar k (k I), six diagonal entries, or a (6, 6) matrix."""
    a = np.asarray(K, dtype=float)
    if a.ndim == 0:
        a = a * np.eye(6)
    elif a.shape == (6,):
        a = np.diag(a)
    if a.shape != (6, 6):
        raise InvalidInputError(
            f"{name}: expected a scalar, (6,) diagonal or (6, 6) gain, got shape {a.shape}"
        )
    return a


@dataclass(frozen=True)
class FeedbackResult:
    """Output of :func:`feedback_control`: the commanded twist ``V`` in {e}, ``X_err``, the updated
    integral of ``X_err``, the feedforward twist ``V_d`` and, with a robot, the controls and the
    arm joints dropped for their limits."""

    V: Array
    X_err: Array
    integral: Array
    V_d: Array
    controls: Array | None = None
    dropped: tuple[bool, ...] | None = None


def feedback_control(
    X: ArrayLike,
    Xd: ArrayLike,
    Xd_next: ArrayLike,
    Kp: Any,
    Ki: Any,
    dt: float,
    integral: ArrayLike | None = None,
    *,
    robot: _core.MobileManipulator | None = None,
    config: ArrayLike | None = None,
    pinv_tol: float = 1e-3,
    avoid_limits: bool = True,
) -> FeedbackResult:
    """The kinematic task-space feedforward plus PI controller (eq. 13.37):
    ``V = [Ad_{X^-1 Xd}] V_d + Kp X_err + Ki integral``, ``X_err = log(X^-1 Xd)``,
    ``V_d = log(Xd^-1 Xd_next) / dt``, ``integral = integral + X_err dt`` (updated before use).
    Gains are scalars, six diagonal entries or (6, 6). With ``robot`` (a
    :class:`MobileManipulator`) and its ``config``, also the controls ``J_e^+ V``
    (see :meth:`MobileManipulator.speeds`).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob, mrkit.se3 as se3
    >>> Xd = np.eye(4); Xd_next = se3.exp([0, 0, 0.01, 0.001, 0, 0])
    >>> r = mob.feedback_control(Xd, Xd, Xd_next, 0, 0, 0.01)
    >>> (r.V.round(9) + 0.0).tolist()                           # the feedforward twist
    [0.0, 0.0, 1.0, 0.1, 0.0, 0.0]
    """
    if integral is None:
        integral = np.zeros(6)
    V, X_err, integ, V_d = _core.mobile_feedback_control(
        X, Xd, Xd_next, gain_matrix(Kp, "Kp"), gain_matrix(Ki, "Ki"), dt, integral
    )
    if robot is None:
        if config is not None:
            raise InvalidInputError("config: given without robot")
        return FeedbackResult(V, X_err, integ, V_d)
    if config is None:
        raise InvalidInputError("config: required with robot")
    u, dropped = robot.speeds(config, V, dt, pinv_tol, avoid_limits)
    return FeedbackResult(V, X_err, integ, V_d, u, tuple(dropped))
