"""Drop-in functions of chapter 3 (rigid-body motions) and ``ad``.

Same names, argument order, defaults, return types and shapes as the reference
``modern_robotics`` 1.1.1; results agree with it to 1e-9 wherever it is right. Where it is wrong
(matrix logs at and near pi, rotations below 1e-6 rad dropped, nearest rotation when det < 0, ...)
mrkit is right: docs/rigid_body.md lists every difference. Arrays come back as float64.

Every function checks its input: wrong shapes, NaN/inf entries and non-numeric input raise
``ValueError``/``TypeError`` naming the argument and the expected shape; matrices that must be
rotations (transforms) but fail the reference's own ``TestIfSO3`` (``TestIfSE3``) raise
``ValueError``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core

__all__ = ['NearZero', 'Normalize', 'RotInv', 'VecToso3', 'so3ToVec', 'AxisAng3', 'MatrixExp3', 'MatrixLog3', 'RpToTrans', 'TransToRp', 'TransInv', 'VecTose3', 'se3ToVec', 'Adjoint', 'ScrewToAxis', 'AxisAng6', 'MatrixExp6', 'MatrixLog6', 'ProjectToSO3', 'ProjectToSE3', 'DistanceToSO3', 'DistanceToSE3', 'TestIfSO3', 'TestIfSE3', 'ad']  # noqa: E501

F64 = NDArray[np.float64]

_rot_inv = _core.mr_rot_inv
_vec_to_so3 = _core.mr_vec_to_so3
_so3_to_vec = _core.mr_so3_to_vec
_axis_ang3 = _core.mr_axis_ang3
_matrix_exp3 = _core.mr_matrix_exp3
_matrix_log3 = _core.mr_matrix_log3
_rp_to_trans = _core.mr_rp_to_trans
_trans_to_rp = _core.mr_trans_to_rp
_trans_inv = _core.mr_trans_inv
_vec_to_se3 = _core.mr_vec_to_se3
_se3_to_vec = _core.mr_se3_to_vec
_adjoint = _core.mr_adjoint
_screw_to_axis = _core.mr_screw_to_axis
_axis_ang6 = _core.mr_axis_ang6
_matrix_exp6 = _core.mr_matrix_exp6
_matrix_log6 = _core.mr_matrix_log6
_project_to_so3 = _core.mr_project_to_so3
_project_to_se3 = _core.mr_project_to_se3
_distance_to_so3 = _core.mr_distance_to_so3
_distance_to_se3 = _core.mr_distance_to_se3
_test_if_so3 = _core.mr_test_if_so3
_test_if_se3 = _core.mr_test_if_se3
_ad = _core.mr_ad
_normalize = _core.mr_normalize


def NearZero(z: Any) -> Any:
    """Whether ``abs(z) < 1e-6`` (the reference's threshold, kept for compatibility).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.NearZero(-1e-7)
    True
    """
    return abs(z) < 1e-6


def Normalize(V: ArrayLike) -> F64:
    """``V / ||V||`` (any shape). A zero vector raises ``ValueError`` (the reference returns NaN).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.Normalize([1, 2, 3])
    array([0.26726124, 0.53452248, 0.80178373])
    """
    return _normalize(V)


def RotInv(R: ArrayLike) -> F64:
    """Inverse ``R^T`` of a rotation matrix.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.RotInv([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    array([[0., 1., 0.],
           [0., 0., 1.],
           [1., 0., 0.]])
    """
    return _rot_inv(R)


def VecToso3(omg: ArrayLike) -> F64:
    """The 3x3 skew-symmetric matrix ``[omg]`` of a 3-vector.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.VecToso3([1, 2, 3])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    return _vec_to_so3(omg)


def so3ToVec(so3mat: ArrayLike) -> F64:
    """The 3-vector of a 3x3 skew-symmetric matrix.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.so3ToVec([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
    array([1., 2., 3.])
    """
    return _so3_to_vec(so3mat)


def AxisAng3(expc3: ArrayLike) -> tuple[F64, float]:
    """``(omghat, theta)`` of exponential coordinates ``omghat * theta``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.AxisAng3([1, 2, 3])
    (array([0.26726124, 0.53452248, 0.80178373]), 3.7416573867739413)
    """
    return _axis_ang3(expc3)  # type: ignore[no-any-return]


def MatrixExp3(so3mat: ArrayLike) -> F64:
    """Rotation ``exp(so3mat)`` of an so(3) matrix (Rodrigues' formula, exact for all angles).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.MatrixExp3([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
    array([[-0.69492056,  0.71352099,  0.08929286],
           [-0.19200697, -0.30378504,  0.93319235],
           [ 0.69297817,  0.6313497 ,  0.34810748]])
    """
    return _matrix_exp3(so3mat)


def MatrixLog3(R: ArrayLike) -> F64:
    """The so(3) matrix logarithm ``[omghat] theta``, ``theta`` in ``[0, pi]``, exact near pi.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.MatrixLog3([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
    array([[ 0.        , -1.20919958,  1.20919958],
           [ 1.20919958,  0.        , -1.20919958],
           [-1.20919958,  1.20919958,  0.        ]])
    """
    return _matrix_log3(R)


def RpToTrans(R: ArrayLike, p: ArrayLike) -> F64:
    """The 4x4 transform ``[[R, p], [0, 1]]``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.RpToTrans([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [1, 2, 5])
    array([[ 1.,  0.,  0.,  1.],
           [ 0.,  0., -1.,  2.],
           [ 0.,  1.,  0.,  5.],
           [ 0.,  0.,  0.,  1.]])
    """
    return _rp_to_trans(R, p)


def TransToRp(T: ArrayLike) -> tuple[F64, F64]:
    """``(R, p)`` of a transform.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> R, p = mr.TransToRp([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])
    >>> p
    array([0., 0., 3.])
    """
    return _trans_to_rp(T)  # type: ignore[no-any-return]


def TransInv(T: ArrayLike) -> F64:
    """``T^-1 = [[R^T, -R^T p], [0, 1]]``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.TransInv([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]) + 0.0
    array([[ 1.,  0.,  0.,  0.],
           [ 0.,  0.,  1., -3.],
           [ 0., -1.,  0.,  0.],
           [ 0.,  0.,  0.,  1.]])
    """
    return _trans_inv(T)


def VecTose3(V: ArrayLike) -> F64:
    """The 4x4 se(3) matrix of a twist ``V = (omega, v)``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.VecTose3([1, 2, 3, 4, 5, 6])
    array([[ 0., -3.,  2.,  4.],
           [ 3.,  0., -1.,  5.],
           [-2.,  1.,  0.,  6.],
           [ 0.,  0.,  0.,  0.]])
    """
    return _vec_to_se3(V)


def se3ToVec(se3mat: ArrayLike) -> F64:
    """The twist ``(omega, v)`` of a 4x4 se(3) matrix.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.se3ToVec([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]])
    array([1., 2., 3., 4., 5., 6.])
    """
    return _se3_to_vec(se3mat)


def Adjoint(T: ArrayLike) -> F64:
    """The 6x6 adjoint ``[[R, 0], [[p] R, R]]`` of a transform.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.Adjoint([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])
    array([[ 1.,  0.,  0.,  0.,  0.,  0.],
           [ 0.,  0., -1.,  0.,  0.,  0.],
           [ 0.,  1.,  0.,  0.,  0.,  0.],
           [ 0.,  0.,  3.,  1.,  0.,  0.],
           [ 3.,  0.,  0.,  0.,  0., -1.],
           [ 0.,  0.,  0.,  0.,  1.,  0.]])
    """
    return _adjoint(T)


def ScrewToAxis(q: ArrayLike, s: ArrayLike, h: Any) -> F64:
    """Screw axis ``(s, q x s + h s)`` through ``q`` along ``s`` with pitch ``h``.

    As in the reference, ``s`` is used as given (pass a unit vector for a normalized axis).
    ``h = inf`` gives the pure translation ``(0, s)`` (the reference returns inf/NaN entries).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.ScrewToAxis([3, 0, 0], [0, 0, 1], 2)
    array([ 0.,  0.,  1.,  0., -3.,  2.])
    """
    return _screw_to_axis(q, s, h)


def AxisAng6(expc6: ArrayLike) -> tuple[F64, float]:
    """``(S, theta)`` of exponential coordinates ``S theta``.

    ``theta = |omega|`` whenever ``omega != 0`` (the reference switches to ``|v|`` below 1e-6).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.AxisAng6([1, 0, 0, 1, 2, 3])
    (array([1., 0., 0., 1., 2., 3.]), 1.0)
    """
    return _axis_ang6(expc6)  # type: ignore[no-any-return]


def MatrixExp6(se3mat: ArrayLike) -> F64:
    """Transform ``exp(se3mat)`` of an se(3) matrix (exact for every angle).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> se3mat = [[0, 0, 0, 0], [0, 0, -1.57079632, 2.35619449],
    ...           [0, 1.57079632, 0, 2.35619449], [0, 0, 0, 0]]
    >>> np.round(mr.MatrixExp6(se3mat), 6) + 0.0
    array([[ 1.,  0.,  0.,  0.],
           [ 0.,  0., -1.,  0.],
           [ 0.,  1.,  0.,  3.],
           [ 0.,  0.,  0.,  1.]])
    """
    return _matrix_exp6(se3mat)


def MatrixLog6(T: ArrayLike) -> F64:
    """The se(3) matrix logarithm of a transform, exact at and near ``theta = pi``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.MatrixLog6([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]) + 0.0
    array([[ 0.        ,  0.        ,  0.        ,  0.        ],
           [ 0.        ,  0.        , -1.57079633,  2.35619449],
           [ 0.        ,  1.57079633,  0.        ,  2.35619449],
           [ 0.        ,  0.        ,  0.        ,  0.        ]])
    """
    return _matrix_log6(T)


def ProjectToSO3(mat: ArrayLike) -> F64:
    """The rotation nearest to ``mat`` (SVD; correct also when ``det(mat) < 0``).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.ProjectToSO3([[0.675, 0.150, 0.720], [0.370, 0.771, -0.511],
    ...                  [-0.630, 0.619, 0.472]])
    array([[ 0.67901136,  0.14894516,  0.71885945],
           [ 0.37320708,  0.77319584, -0.51272279],
           [-0.63218672,  0.61642804,  0.46942137]])
    """
    return _project_to_so3(mat)


def ProjectToSE3(mat: ArrayLike) -> F64:
    """The transform nearest to ``mat``: rotation block projected, last row ``(0, 0, 0, 1)``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.ProjectToSE3([[0.675, 0.150, 0.720, 1.2], [0.370, 0.771, -0.511, 5.4],
    ...                  [-0.630, 0.619, 0.472, 3.6], [0.003, 0.002, 0.010, 0.9]])
    array([[ 0.67901136,  0.14894516,  0.71885945,  1.2       ],
           [ 0.37320708,  0.77319584, -0.51272279,  5.4       ],
           [-0.63218672,  0.61642804,  0.46942137,  3.6       ],
           [ 0.        ,  0.        ,  0.        ,  1.        ]])
    """
    return _project_to_se3(mat)


def DistanceToSO3(mat: ArrayLike) -> float:
    """The reference's measure ``||mat^T mat - I||_F`` (``1e9`` when ``det(mat) <= 0``).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> round(mr.DistanceToSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]]), 5)
    0.08835
    """
    return _distance_to_so3(mat)  # type: ignore[no-any-return]


def DistanceToSE3(mat: ArrayLike) -> float:
    """The reference's measure ``||[[R^T R, 0], [last row]] - I||_F`` (``1e9`` if ``det R <= 0``).

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> round(mr.DistanceToSE3([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5],
    ...                         [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]]), 6)
    0.134931
    """
    return _distance_to_se3(mat)  # type: ignore[no-any-return]


def TestIfSO3(mat: ArrayLike) -> bool:
    """Whether ``DistanceToSO3(mat) < 1e-3``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.TestIfSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]])
    False
    """
    return _test_if_so3(mat)  # type: ignore[no-any-return]


def TestIfSE3(mat: ArrayLike) -> bool:
    """Whether ``DistanceToSE3(mat) < 1e-3``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.TestIfSE3([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5],
    ...               [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]])
    False
    """
    return _test_if_se3(mat)  # type: ignore[no-any-return]


def ad(V: ArrayLike) -> F64:
    """The 6x6 matrix ``[ad_V] = [[ [omega], 0 ], [ [v], [omega] ]]``.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.ad([1, 2, 3, 4, 5, 6])
    array([[ 0., -3.,  2.,  0.,  0.,  0.],
           [ 3.,  0., -1.,  0.,  0.,  0.],
           [-2.,  1.,  0.,  0.,  0.,  0.],
           [ 0., -6.,  5.,  0., -3.,  2.],
           [ 6.,  0., -4.,  3.,  0., -1.],
           [-5.,  4.,  0., -2.,  1.,  0.]])
    """
    return _ad(V)
