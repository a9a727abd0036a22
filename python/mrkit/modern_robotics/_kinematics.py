"""Drop-in functions of chapters 4 to 6 (forward kinematics, velocity kinematics, inverse kinematics).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
"""

from __future__ import annotations

__all__ = ['FKinBody', 'FKinSpace', 'JacobianBody', 'JacobianSpace', 'IKinBody', 'IKinSpace']

def FKinBody(M, Blist, thetalist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("FKinBody is not implemented yet")

def FKinSpace(M, Slist, thetalist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("FKinSpace is not implemented yet")

def JacobianBody(Blist, thetalist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("JacobianBody is not implemented yet")

def JacobianSpace(Slist, thetalist):  # type: ignore[no-untyped-def]
    raise NotImplementedError("JacobianSpace is not implemented yet")

def IKinBody(Blist, M, T, thetalist0, eomg, ev):  # type: ignore[no-untyped-def]
    raise NotImplementedError("IKinBody is not implemented yet")

def IKinSpace(Slist, M, T, thetalist0, eomg, ev):  # type: ignore[no-untyped-def]
    raise NotImplementedError("IKinSpace is not implemented yet")
