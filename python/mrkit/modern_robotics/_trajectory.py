"""Drop-in functions of chapter 9 (trajectory generation).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
Differences (see ``docs/trajectory.md``):

- ``method`` must be 3 (cubic) or 5 (quintic); the reference silently treats any other value as
  quintic, mrkit raises ``ValueError``.
- ``N`` must be an integer >= 2 (the reference divides by ``N - 1``).
- ``JointTrajectory`` accepts a (1, n) row ``thetaend`` with an (n,) ``thetastart``, as the
  reference's broadcasting does; ``Xstart``/``Xend`` are used as given (3-decimal poses).
- ``CubicTimeScaling`` / ``QuinticTimeScaling`` clamp ``t`` to ``[0, Tf]`` (the reference
  extrapolates the polynomial, leaving [0, 1]); inside the interval the values agree.
- ``ScrewTrajectory`` / ``CartesianTrajectory`` return a list of C-contiguous (4, 4) arrays that
  are views of disjoint blocks of one buffer (no two share memory; ``X.copy()`` owns its data).
"""

from __future__ import annotations

import numpy as np

from .. import _core

__all__ = [
    "CubicTimeScaling",
    "QuinticTimeScaling",
    "JointTrajectory",
    "ScrewTrajectory",
    "CartesianTrajectory",
]

# The time scalings are the bindings themselves (docstrings and doctests live with them in
# crates/mrkit-py/src/trajectory.rs; a Python frame would add half again to a call this short).
# The trajectories are thin wrappers, for their docstrings, around one binding each that
# validates the arguments, samples in closed form and builds the return value; module-level
# aliases spare the attribute lookup on every call.
CubicTimeScaling = _core.CubicTimeScaling
QuinticTimeScaling = _core.QuinticTimeScaling
_joint = _core.mr_joint_trajectory
_screw = _core.mr_screw_trajectory
_cartesian = _core.mr_cartesian_trajectory

# Let doctest (pytest --doctest-modules) find the builtins' examples.
__test__ = {
    "CubicTimeScaling": CubicTimeScaling.__doc__ or "",
    "QuinticTimeScaling": QuinticTimeScaling.__doc__ or "",
}


def JointTrajectory(thetastart, thetaend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Straight-line joint trajectory: an ``N x n`` array, row i at time ``i Tf / (N - 1)``.

    >>> import mrkit.modern_robotics as mr
    >>> mr.JointTrajectory([1, 0], [1.2, 0.5], 4, 3, 3).round(6).tolist()
    [[1.0, 0.0], [1.1, 0.25], [1.2, 0.5]]
    """
    try:
        return _joint(thetastart, thetaend, Tf, N, method)
    except ValueError:
        # The reference broadcasts a (1, n) row thetaend against an (n,) thetastart.
        start, end = np.asarray(thetastart), np.asarray(thetaend)
        if start.ndim == 1 and end.shape == (1, start.size):
            return _joint(thetastart, end[0], Tf, N, method)
        raise


def ScrewTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Constant-screw trajectory: a list of N transforms ``Xstart exp(log(Xstart^-1 Xend) s_i)``.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 2, 3]
    >>> [float(X[0, 3]) for X in mr.ScrewTrajectory(np.eye(4), Xe, 2, 3, 5)]
    [0.0, 0.5, 1.0]
    """
    return _screw(Xstart, Xend, Tf, N, method)


def CartesianTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    """Decoupled trajectory: straight-line origin, constant-axis rotation; a list of N transforms.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 2, 3]
    >>> [float(X[1, 3]) for X in mr.CartesianTrajectory(np.eye(4), Xe, 2, 3, 3)]
    [0.0, 1.0, 2.0]
    """
    return _cartesian(Xstart, Xend, Tf, N, method)
