"""Drop-in functions of chapter 9 (trajectory generation).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
"""

from __future__ import annotations

__all__ = ['CubicTimeScaling', 'QuinticTimeScaling', 'JointTrajectory', 'ScrewTrajectory', 'CartesianTrajectory']

def CubicTimeScaling(Tf, t):  # type: ignore[no-untyped-def]
    raise NotImplementedError("CubicTimeScaling is not implemented yet")

def QuinticTimeScaling(Tf, t):  # type: ignore[no-untyped-def]
    raise NotImplementedError("QuinticTimeScaling is not implemented yet")

def JointTrajectory(thetastart, thetaend, Tf, N, method):  # type: ignore[no-untyped-def]
    raise NotImplementedError("JointTrajectory is not implemented yet")

def ScrewTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ScrewTrajectory is not implemented yet")

def CartesianTrajectory(Xstart, Xend, Tf, N, method):  # type: ignore[no-untyped-def]
    raise NotImplementedError("CartesianTrajectory is not implemented yet")
