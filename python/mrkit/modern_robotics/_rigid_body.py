"""Drop-in functions of chapter 3 (rigid-body motions) and ``ad``.

Same names, argument order, defaults, return types and shapes as the reference
``modern_robotics`` 1.1.1; results agree with it to 1e-9 wherever it is right. Where it is wrong
(matrix logs at and near pi, rotations below 1e-6 rad dropped, nearest rotation when det < 0, ...)
mrkit is right: docs/rigid_body.md lists every difference. Arrays come back as float64.

Every function checks its input: wrong shapes, NaN/inf entries and non-numeric input raise
``ValueError``/``TypeError`` naming the argument and the expected shape; matrices that must be
rotations (transforms) but fail the reference's own ``TestIfSO3`` (``TestIfSE3``) raise
``ValueError``.

Every function except ``NearZero`` is the compiled function itself (``mrkit._core``), bound here
under the reference's name: no Python frame per call. Their docstrings live in
crates/mrkit-py/src/lie.rs; their ``__module__`` is set to this module so that the doctests of
their ``Examples`` run (pytest ``--doctest-modules`` collects routines whose module is this one)
and ``help()`` / pickling point here.
"""

from __future__ import annotations

from typing import Any

from .._core import (  # noqa: F401  (re-exported through __all__)
    Normalize as Normalize,
    RotInv as RotInv,
    VecToso3 as VecToso3,
    so3ToVec as so3ToVec,
    AxisAng3 as AxisAng3,
    MatrixExp3 as MatrixExp3,
    MatrixLog3 as MatrixLog3,
    RpToTrans as RpToTrans,
    TransToRp as TransToRp,
    TransInv as TransInv,
    VecTose3 as VecTose3,
    se3ToVec as se3ToVec,
    Adjoint as Adjoint,
    ScrewToAxis as ScrewToAxis,
    AxisAng6 as AxisAng6,
    MatrixExp6 as MatrixExp6,
    MatrixLog6 as MatrixLog6,
    ProjectToSO3 as ProjectToSO3,
    ProjectToSE3 as ProjectToSE3,
    DistanceToSO3 as DistanceToSO3,
    DistanceToSE3 as DistanceToSE3,
    TestIfSO3 as TestIfSO3,
    TestIfSE3 as TestIfSE3,
    ad as ad,
)

__all__ = ['NearZero', 'Normalize', 'RotInv', 'VecToso3', 'so3ToVec', 'AxisAng3', 'MatrixExp3', 'MatrixLog3', 'RpToTrans', 'TransToRp', 'TransInv', 'VecTose3', 'se3ToVec', 'Adjoint', 'ScrewToAxis', 'AxisAng6', 'MatrixExp6', 'MatrixLog6', 'ProjectToSO3', 'ProjectToSE3', 'DistanceToSO3', 'DistanceToSE3', 'TestIfSO3', 'TestIfSE3', 'ad']  # noqa: E501

for _name in __all__:
    if _name != 'NearZero':
        globals()[_name].__module__ = __name__
del _name


def NearZero(z: Any) -> Any:
    """Whether ``abs(z) < 1e-6`` (the reference's threshold, kept for compatibility).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.NearZero(-1e-7)
    True
    """
    try:
        return abs(z) < 1e-6
    except TypeError:
        raise TypeError(f"z: expected a number or an array of numbers, got {type(z).__name__}") from None
