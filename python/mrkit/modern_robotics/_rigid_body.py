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

from .._core import (
    Adjoint as Adjoint,
)
from .._core import (
    AxisAng3 as AxisAng3,
)
from .._core import (
    AxisAng6 as AxisAng6,
)
from .._core import (
    DistanceToSE3 as DistanceToSE3,
)
from .._core import (
    DistanceToSO3 as DistanceToSO3,
)
from .._core import (
    MatrixExp3 as MatrixExp3,
)
from .._core import (
    MatrixExp6 as MatrixExp6,
)
from .._core import (
    MatrixLog3 as MatrixLog3,
)
from .._core import (
    MatrixLog6 as MatrixLog6,
)
from .._core import (
    Normalize as Normalize,
)
from .._core import (
    ProjectToSE3 as ProjectToSE3,
)
from .._core import (
    ProjectToSO3 as ProjectToSO3,
)
from .._core import (
    RotInv as RotInv,
)
from .._core import (
    RpToTrans as RpToTrans,
)
from .._core import (
    ScrewToAxis as ScrewToAxis,
)
from .._core import (
    TestIfSE3 as TestIfSE3,
)
from .._core import (
    TestIfSO3 as TestIfSO3,
)
from .._core import (
    TransInv as TransInv,
)
from .._core import (
    TransToRp as TransToRp,
)
from .._core import (
    VecTose3 as VecTose3,
)
from .._core import (
    VecToso3 as VecToso3,
)
from .._core import (
    ad as ad,
)
from .._core import (
    se3ToVec as se3ToVec,
)
from .._core import (
    so3ToVec as so3ToVec,
)

__all__ = [
    "NearZero",
    "Normalize",
    "RotInv",
    "VecToso3",
    "so3ToVec",
    "AxisAng3",
    "MatrixExp3",
    "MatrixLog3",
    "RpToTrans",
    "TransToRp",
    "TransInv",
    "VecTose3",
    "se3ToVec",
    "Adjoint",
    "ScrewToAxis",
    "AxisAng6",
    "MatrixExp6",
    "MatrixLog6",
    "ProjectToSO3",
    "ProjectToSE3",
    "DistanceToSO3",
    "DistanceToSE3",
    "TestIfSO3",
    "TestIfSE3",
    "ad",
]

for _name in __all__:
    if _name != "NearZero":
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
        raise TypeError(
            f"z: expected a number or an array of numbers, got {type(z).__name__}"
        ) from None
