"""Drop-in functions of chapter 9 (trajectory generation).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
Differences (see ``docs/trajectory.md``):

- ``method`` must be 3 (cubic) or 5 (quintic); the reference silently treats any other value as
  quintic, mrkit raises ``ValueError``.
- ``N`` must be an integer >= 2 (the reference divides by ``N - 1``).
- ``CubicTimeScaling`` / ``QuinticTimeScaling`` clamp ``t`` to ``[0, Tf]`` (the reference
  extrapolates the polynomial, leaving [0, 1]); inside the interval the values agree.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _core

__all__ = ['CubicTimeScaling', 'QuinticTimeScaling', 'JointTrajectory', 'ScrewTrajectory', 'CartesianTrajectory']


def _scalar_or_array(pp: Any, t: Any) -> Any:
    arr = np.asarray(t, dtype=float)
    out = np.asarray(pp.evaluate(arr, 0))[..., 0, 0]
    return float(out) if arr.ndim == 0 else out


def CubicTimeScaling(Tf, t):  # type: ignore[no-untyped-def]
    """Path parameter ``s(t) = 3 (t/Tf)^2 - 2 (t/Tf)^3`` of a cubic rest-to-rest time scaling.

    Example Input:
        Tf = 2
        t = 0.6
    Output:
        0.216

    >>> import mrkit.modern_robotics as mr
    >>> round(mr.CubicTimeScaling(2, 0.6), 12)
    0.216
    """
    tt, tf = type(t), type(Tf)
    if (tt is float or tt is int) and (tf is float or tf is int) and 0 <= t <= Tf and Tf > 0:
        # Fast path for one time inside [0, Tf]: the closed form, no array round trip.
        r = t / Tf
        return r * r * (3.0 - 2.0 * r)
    return _scalar_or_array(_core.scaling_cubic(float(Tf)), t)


def QuinticTimeScaling(Tf, t):  # type: ignore[no-untyped-def]
    """Path parameter ``s(t) = 10 (t/Tf)^3 - 15 (t/Tf)^4 + 6 (t/Tf)^5`` of a quintic time scaling.

    >>> import mrkit.modern_robotics as mr
    >>> round(mr.QuinticTimeScaling(2, 0.6), 12)
    0.16308
    """
    tt, tf = type(t), type(Tf)
    if (tt is float or tt is int) and (tf is float or tf is int) and 0 <= t <= Tf and Tf > 0:
        r = t / Tf
        return r * r * r * (10.0 + r * (-15.0 + 6.0 * r))
    return _scalar_or_array(_core.scaling_quintic(float(Tf)), t)


def _samples(Tf: Any, N: Any, method: Any) -> np.ndarray:
    if isinstance(N, bool) or int(N) != N or int(N) < 2:
        raise ValueError(f"N: expected an integer number of points >= 2, got {N!r}")
    if isinstance(method, bool) or method not in (3, 5):
        raise ValueError(
            f"method: expected 3 (cubic) or 5 (quintic) time scaling, got {method!r} "
            "(the reference modern_robotics treats any other value as quintic; mrkit refuses)"
        )
    n = int(N)
    Tf = float(Tf)
    pp = _core.scaling_cubic(Tf) if method == 3 else _core.scaling_quintic(Tf)
    t = (Tf / (n - 1.0)) * np.arange(n)
    return np.asarray(pp.evaluate(t, 2))[..., 0]


def JointTrajectory(thetastart, thetaend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Straight-line joint trajectory: an ``N x n`` array, row i at time ``i Tf / (N - 1)``.

    >>> import mrkit.modern_robotics as mr
    >>> mr.JointTrajectory([1, 0], [1.2, 0.5], 4, 3, 3).round(6).tolist()
    [[1.0, 0.0], [1.1, 0.25], [1.2, 0.5]]
    """
    a = np.asarray(thetastart, dtype=float)
    b = np.asarray(thetaend, dtype=float)
    if a.ndim != 1 or a.shape != b.shape:
        raise ValueError(f"thetaend: expected the shape of thetastart {a.shape}, got {b.shape}")
    s = _samples(Tf, N, method)[:, :1]
    return s * b + (1 - s) * a


def _pose_list(fn: Any, Xstart: Any, Xend: Any, Tf: Any, N: Any, method: Any) -> list[np.ndarray]:
    sv = _samples(Tf, N, method)
    sv[:, 1:] = 0.0
    out = np.asarray(fn(Xstart, Xend, sv))
    return list(out[:, :16].reshape(-1, 4, 4))


def ScrewTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Constant-screw trajectory: a list of N transforms ``Xstart exp(log(Xstart^-1 Xend) s_i)``.

    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 2, 3]
    >>> [float(X[0, 3]) for X in mr.ScrewTrajectory(np.eye(4), Xe, 2, 3, 5)]
    [0.0, 0.5, 1.0]
    """
    return _pose_list(_core.screw_path, Xstart, Xend, Tf, N, method)


def CartesianTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Decoupled trajectory: straight-line origin, constant-axis rotation; a list of N transforms.

    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 2, 3]
    >>> [float(X[1, 3]) for X in mr.CartesianTrajectory(np.eye(4), Xe, 2, 3, 3)]
    [0.0, 1.0, 2.0]
    """
    return _pose_list(_core.cartesian_path, Xstart, Xend, Tf, N, method)
