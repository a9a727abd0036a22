"""Drop-in functions of chapter 11 (robot control).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
Both run in Rust: ``ComputedTorque`` is one RNEA pass of the model at the commanded acceleration,
``SimulateControl`` the whole closed loop in one call, reproducing the reference's integration
order (explicit Euler with ``intRes`` sub-steps on the true robot) and its integral-error
accumulation step for step.

Differences from the reference (see docs/control.md): ``SimulateControl`` does not plot; pass
``plot=True`` for the reference's figure of actual and desired joint angles, returned
(``(taumat, thetamat, fig)``) rather than shown. Gains may be scalars (as in the reference) or
one value per joint; joint vectors may be (n, 1) columns; negative gains, mismatched trajectory lengths, ``dt <= 0`` and
``intRes < 1`` raise ``ValueError`` naming the argument. ``Ftipmat`` may be the scalar ``0``
for no tip forces, as the reference's docstring says (the reference itself fails on it).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ._layout import joint_vector

__all__ = ["ComputedTorque", "SimulateControl"]

_F = NDArray[np.float64]


def ComputedTorque(
    thetalist: ArrayLike,
    dthetalist: ArrayLike,
    eint: ArrayLike,
    g: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
    thetalistd: ArrayLike,
    dthetalistd: ArrayLike,
    ddthetalistd: ArrayLike,
    Kp: Any,
    Ki: Any,
    Kd: Any,
) -> _F:
    """Computed-torque control (eq. 11.35) at one instant, as the reference computes it:
    ``tau = M(theta) (Kp e + Ki (eint + e) + Kd de) + InverseDynamics(theta, dtheta, ddthetad, g)``
    with ``e = thetad - theta``, ``de = dthetad - dtheta``.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> Glist = [np.diag([0, 0, 0, 2.0, 2, 2])]   # 2 kg point mass on a 1 m arm about z
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> # M = 2: tau = 2 (Kp e + Ki (eint + e) + Kd de + ddthetad)
    >>> mr.ComputedTorque([0.0], [0.0], [0.0], [0, 0, -9.8], Mlist, Glist, S,
    ...                   [0.5], [0.0], [1.0], 10, 0, 0)
    array([12.])
    """
    th, dth, e, thd, dthd, ddthd = (
        joint_vector(x, Slist)
        for x in (thetalist, dthetalist, eint, thetalistd, dthetalistd, ddthetalistd)
    )
    return _core.mr_computed_torque(
        th, dth, e, g, Mlist, Glist, Slist, thd, dthd, ddthd, Kp, Ki, Kd
    )


def SimulateControl(
    thetalist: ArrayLike,
    dthetalist: ArrayLike,
    g: ArrayLike,
    Ftipmat: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
    thetamatd: ArrayLike,
    dthetamatd: ArrayLike,
    ddthetamatd: ArrayLike,
    gtilde: ArrayLike,
    Mtildelist: Any,
    Gtildelist: Any,
    Kp: Any,
    Ki: Any,
    Kd: Any,
    dt: float,
    intRes: int,
    plot: bool = False,
) -> Any:
    """Simulate computed-torque control of the true robot (``Mlist``, ``Glist``, ``g``) with a
    controller that uses the model (``Mtildelist``, ``Gtildelist``, ``gtilde``) along the desired
    trajectory (N rows each); returns ``(taumat, thetamat)``, each (N, n): the torque commanded
    at row i and the joint values after integrating it over ``dt`` (``intRes`` Euler steps).

    Unlike the reference, nothing is plotted unless ``plot=True``; then the figure of actual and
    desired joint angles is returned as a third element (never shown).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> Glist = [np.diag([0, 0, 0, 2.0, 2, 2])]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> N = 200; thd = np.full((N, 1), 0.5); z = np.zeros((N, 1))
    >>> tau, th = mr.SimulateControl([0.0], [0.0], [0, 0, -9.8], np.zeros((N, 6)), Mlist, Glist,
    ...                              S, thd, z, z, [0, 0, -9.8], Mlist, Glist, 100, 0, 20, 0.01, 4)
    >>> tau.shape, th.shape, bool(abs(th[-1, 0] - 0.5) < 1e-3)
    ((200, 1), (200, 1), True)
    """
    taumat, thetamat = _core.mr_simulate_control(
        joint_vector(thetalist, Slist),
        joint_vector(dthetalist, Slist),
        g,
        Ftipmat,
        Mlist,
        Glist,
        Slist,
        thetamatd,
        dthetamatd,
        ddthetamatd,
        gtilde,
        Mtildelist,
        Gtildelist,
        Kp,
        Ki,
        Kd,
        dt,
        intRes,
    )
    try:
        plot = bool(plot)
    except (TypeError, ValueError):  # an array of several flags
        raise TypeError(f"plot: expected True or False, got {type(plot).__name__}") from None
    if not plot:
        return taumat, thetamat
    from ..control.plot import plot_joint_tracking

    N = thetamat.shape[0]
    t = np.linspace(0, N * dt, N)
    fig = plot_joint_tracking(t, thetamat, np.asarray(thetamatd, dtype=float))
    return taumat, thetamat, fig
