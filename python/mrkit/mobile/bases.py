"""Wheeled bases from their wheel geometry (book section 13.2) and odometry (section 13.4).

A base is a :class:`WheeledBase` (the compiled ``mrkit._core.WheeledBase``): ``H0`` is ``H(0)``
(m, 3), mapping the planar body twist ``V_b = (omega_bz, v_bx, v_by)`` to wheel speeds (eq. 13.5),
``H(phi)`` maps ``qdot = (phidot, xdot, ydot)`` to wheel speeds, ``F = H(0)^+`` (3, m) maps wheel
speeds (or increments) back to ``V_b``, and ``odometry(q0, dtheta)`` integrates wheel increments
exactly (eqs. 13.35-13.36).
"""

from __future__ import annotations

from numpy.typing import ArrayLike

from .. import _core

WheeledBase = _core.WheeledBase

__all__ = [
    "WheeledBase",
    "diff_drive",
    "mecanum_base",
    "omni_base",
    "three_omni_base",
    "youbot_base",
]


def omni_base(
    x: ArrayLike, y: ArrayLike, beta: ArrayLike, gamma: ArrayLike, radius: ArrayLike
) -> WheeledBase:
    """An omnidirectional base from per-wheel arrays: position ``(x_i, y_i)`` in {b}, driving
    direction ``beta_i``, free-sliding angle ``gamma_i`` (0 omniwheel, +-pi/4 mecanum), radius
    ``r_i``. Row i of ``H(0)`` is eq. 13.5:
    ``1/(r_i cos gamma_i) [x_i sin(beta_i+gamma_i) - y_i cos(beta_i+gamma_i), cos(beta_i+gamma_i), sin(beta_i+gamma_i)]``.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> b = mob.omni_base([0.2], [0.1], [0.0], [0.0], [0.05])
    >>> b.H0.round(6).tolist()
    [[-2.0, 20.0, 0.0]]
    """
    return WheeledBase(x, y, beta, gamma, radius)


def mecanum_base(radius: float, l: float, w: float) -> WheeledBase:
    """Four mecanum wheels at ``(+-l, +-w)`` (book Figure 13.5, eq. 13.10), numbered front-left,
    front-right, rear-right, rear-left with ``gamma = -pi/4, pi/4, -pi/4, pi/4``:
    ``H(0) = 1/r [[-l-w, 1, -1], [l+w, 1, 1], [l+w, 1, -1], [-l-w, 1, 1]]``.

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> (mob.mecanum_base(1.0, 0.5, 0.5).H0.round(12) + 0.0).tolist()[0]
    [-1.0, 1.0, -1.0]
    """
    return _core.WheeledBase._mecanum(radius, l, w)


def youbot_base() -> WheeledBase:
    """The youBot's mecanum base: ``mecanum_base(0.0475, 0.235, 0.15)``, so that
    ``F = r/4 [[-1/(l+w), 1/(l+w), 1/(l+w), -1/(l+w)], [1, 1, 1, 1], [-1, 1, -1, 1]]``.

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> mob.youbot_base().F[1].round(6).tolist()
    [0.011875, 0.011875, 0.011875, 0.011875]
    """
    return _core.WheeledBase._mecanum(0.0475, 0.235, 0.15)


def three_omni_base(radius: float, d: float) -> WheeledBase:
    """Three omniwheels 120 deg apart at distance ``d`` from the centre, wheel 1 at ``(0, d)``
    driving along x_b (book Figure 13.4, eq. 13.9):
    ``H(0) = 1/r [[-d, 1, 0], [-d, -1/2, -sin(pi/3)], [-d, -1/2, sin(pi/3)]]``.

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> (mob.three_omni_base(1.0, 1.0).H0[0].round(12) + 0.0).tolist()
    [-1.0, 1.0, 0.0]
    """
    return _core.WheeledBase._three_omni(radius, d)


def diff_drive(radius: float, d: float) -> WheeledBase:
    """A differential drive: wheels ``(u_L, u_R)`` at ``(0, +-d)`` (section 13.3.1), so that
    ``F = r [[-1/(2d), 1/(2d)], [1/2, 1/2], [0, 0]]`` (no sideways motion).

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> (mob.diff_drive(0.1, 0.25).F.round(12) + 0.0).tolist()
    [[-0.2, 0.2], [0.05, 0.05], [0.0, 0.0]]
    """
    return _core.WheeledBase._diff_drive(radius, d)
