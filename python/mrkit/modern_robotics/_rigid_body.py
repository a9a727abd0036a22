"""Drop-in functions of chapter 3 (rigid-body motions).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
"""

from __future__ import annotations

__all__ = ['NearZero', 'Normalize', 'RotInv', 'VecToso3', 'so3ToVec', 'AxisAng3', 'MatrixExp3', 'MatrixLog3', 'RpToTrans', 'TransToRp', 'TransInv', 'VecTose3', 'se3ToVec', 'Adjoint', 'ScrewToAxis', 'AxisAng6', 'MatrixExp6', 'MatrixLog6', 'ProjectToSO3', 'ProjectToSE3', 'DistanceToSO3', 'DistanceToSE3', 'TestIfSO3', 'TestIfSE3', 'ad']

def NearZero(z):  # type: ignore[no-untyped-def]
    raise NotImplementedError("NearZero is not implemented yet")

def Normalize(V):  # type: ignore[no-untyped-def]
    raise NotImplementedError("Normalize is not implemented yet")

def RotInv(R):  # type: ignore[no-untyped-def]
    raise NotImplementedError("RotInv is not implemented yet")

def VecToso3(omg):  # type: ignore[no-untyped-def]
    raise NotImplementedError("VecToso3 is not implemented yet")

def so3ToVec(so3mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("so3ToVec is not implemented yet")

def AxisAng3(expc3):  # type: ignore[no-untyped-def]
    raise NotImplementedError("AxisAng3 is not implemented yet")

def MatrixExp3(so3mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("MatrixExp3 is not implemented yet")

def MatrixLog3(R):  # type: ignore[no-untyped-def]
    raise NotImplementedError("MatrixLog3 is not implemented yet")

def RpToTrans(R, p):  # type: ignore[no-untyped-def]
    raise NotImplementedError("RpToTrans is not implemented yet")

def TransToRp(T):  # type: ignore[no-untyped-def]
    raise NotImplementedError("TransToRp is not implemented yet")

def TransInv(T):  # type: ignore[no-untyped-def]
    raise NotImplementedError("TransInv is not implemented yet")

def VecTose3(V):  # type: ignore[no-untyped-def]
    raise NotImplementedError("VecTose3 is not implemented yet")

def se3ToVec(se3mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("se3ToVec is not implemented yet")

def Adjoint(T):  # type: ignore[no-untyped-def]
    raise NotImplementedError("Adjoint is not implemented yet")

def ScrewToAxis(q, s, h):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ScrewToAxis is not implemented yet")

def AxisAng6(expc6):  # type: ignore[no-untyped-def]
    raise NotImplementedError("AxisAng6 is not implemented yet")

def MatrixExp6(se3mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("MatrixExp6 is not implemented yet")

def MatrixLog6(T):  # type: ignore[no-untyped-def]
    raise NotImplementedError("MatrixLog6 is not implemented yet")

def ProjectToSO3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ProjectToSO3 is not implemented yet")

def ProjectToSE3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ProjectToSE3 is not implemented yet")

def DistanceToSO3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("DistanceToSO3 is not implemented yet")

def DistanceToSE3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("DistanceToSE3 is not implemented yet")

def TestIfSO3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("TestIfSO3 is not implemented yet")

def TestIfSE3(mat):  # type: ignore[no-untyped-def]
    raise NotImplementedError("TestIfSE3 is not implemented yet")

def ad(V):  # type: ignore[no-untyped-def]
    raise NotImplementedError("ad is not implemented yet")
