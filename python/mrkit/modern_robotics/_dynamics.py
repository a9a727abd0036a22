"""Drop-in functions of chapter 8 (dynamics of open chains).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
"""

from __future__ import annotations

__all__ = ['InverseDynamics', 'MassMatrix', 'VelQuadraticForces', 'GravityForces', 'EndEffectorForces', 'ForwardDynamics', 'EulerStep', 'InverseDynamicsTrajectory', 'ForwardDynamicsTrajectory']

def InverseDynamics(thetalist, dthetalist, ddthetalist, g, Ftip, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("InverseDynamics is not implemented yet")

def MassMatrix(thetalist, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("MassMatrix is not implemented yet")

def VelQuadraticForces(thetalist, dthetalist, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("VelQuadraticForces is not implemented yet")

def GravityForces(thetalist, g, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("GravityForces is not implemented yet")

def EndEffectorForces(thetalist, Ftip, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("EndEffectorForces is not implemented yet")

def ForwardDynamics(thetalist, dthetalist, taulist, g, Ftip, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ForwardDynamics is not implemented yet")

def EulerStep(thetalist, dthetalist, ddthetalist, dt):  # type: ignore[no-untyped-def]
    raise NotImplementedError("EulerStep is not implemented yet")

def InverseDynamicsTrajectory(thetamat, dthetamat, ddthetamat, g, Ftipmat, Mlist, Glist, Slist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("InverseDynamicsTrajectory is not implemented yet")

def ForwardDynamicsTrajectory(thetalist, dthetalist, taumat, g, Ftipmat, Mlist, Glist, Slist, dt, intRes):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ForwardDynamicsTrajectory is not implemented yet")
