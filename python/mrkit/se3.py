"""SE(3): homogeneous transforms and twists ``V = (omega, v)`` (book section 3.3).

Every function accepts leading batch axes: twists ``(..., 6)``, transforms ``(..., 4, 4)``; the
loop runs in Rust. Functions that need a transform reject matrices farther from SE(3) than the
reference library's own test (``det R > 0`` and the ``DistanceToSE3`` measure ``< 1e-3``, which
also covers the last row) with a ``ValueError``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core

__all__ = [
    "act",
    "ad",
    "adjoint",
    "axis_angle",
    "bracket",
    "coact",
    "compose",
    "distance",
    "exp",
    "from_rp",
    "hat",
    "inverse",
    "is_member",
    "log",
    "project",
    "to_rp",
    "vee",
]


def hat(V: ArrayLike) -> NDArray[np.float64]:
    """The se(3) matrix ``[V] = [[ [omega], v ], [0, 0]]`` of a twist (book eq. 3.70).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.se3.hat([1, 2, 3, 4, 5, 6])
    array([[ 0., -3.,  2.,  4.],
           [ 3.,  0., -1.,  5.],
           [-2.,  1.,  0.,  6.],
           [ 0.,  0.,  0.,  0.]])
    """
    return _core.se3_hat(V)


def vee(V_hat: ArrayLike) -> NDArray[np.float64]:
    """The twist ``(omega, v)`` of an se(3) matrix (inverse of :func:`hat`).

    Raises ``ValueError`` if the top-left block is not skew-symmetric or the last row is not
    zero (beyond 1e-3 relative to the size of the matrix).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.se3.vee(mrkit.se3.hat([1, 2, 3, 4, 5, 6]))
    array([1., 2., 3., 4., 5., 6.])
    """
    return _core.se3_vee(V_hat)


def exp(V: ArrayLike) -> NDArray[np.float64]:
    """Transform ``exp([V])`` of exponential coordinates ``V = (omega, v)`` (book eq. 3.88).

    ``R = exp([omega])``, ``p = (I theta + (1 - cos theta)[w] + (theta - sin theta)[w]^2) v / theta``
    with ``theta = |omega|``, ``w = omega/theta``; ``p = v`` for ``omega = 0``. Small rotations are
    kept (series, no threshold).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.se3.exp([0, 0, 0, 1.0, 2.0, 3.0])  # a pure translation
    array([[1., 0., 0., 1.],
           [0., 1., 0., 2.],
           [0., 0., 1., 3.],
           [0., 0., 0., 1.]])
    >>> T = mrkit.se3.exp(np.pi / 2 * np.array([0, 0, 1, 0, -1, 0]))  # quarter turn about x = 1
    >>> np.round(T[:3, 3], 12) + 0.0
    array([ 1., -1.,  0.])
    """
    return _core.se3_exp(V)


def log(T: ArrayLike) -> NDArray[np.float64]:
    """Exponential coordinates ``(omega, v)`` of a transform, ``|omega|`` in ``[0, pi]``.

    ``omega = so3.log(R)``; ``v = (I - [omega]/2 + d [omega]^2) p`` with
    ``d = (1 - (theta/2) cot(theta/2)) / theta^2`` (book section 3.3.3.2 written without the
    ``1/theta`` singularity). Exact at ``theta = 0``, for tiny rotations and at and near ``pi``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> V = np.array([0.1, -0.2, 0.3, 1.0, 2.0, 3.0])
    >>> bool(np.allclose(mrkit.se3.log(mrkit.se3.exp(V)), V, rtol=0, atol=1e-14))
    True
    """
    return _core.se3_log(T)


def inverse(T: ArrayLike) -> NDArray[np.float64]:
    """``T^-1 = [[R^T, -R^T p], [0, 1]]`` (book eq. 3.64).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T = mrkit.se3.exp([0.1, 0.2, 0.3, 1.0, 2.0, 3.0])
    >>> bool(np.allclose(mrkit.se3.inverse(T) @ T, np.eye(4)))
    True
    """
    return _core.se3_inverse(T)


def compose(T1: ArrayLike, T2: ArrayLike) -> NDArray[np.float64]:
    """The product ``T1 T2`` of transforms (checked to be transforms); batch axes broadcast.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> a = mrkit.se3.from_rp(np.eye(3), [1.0, 0.0, 0.0])
    >>> mrkit.se3.compose(a, a)[:3, 3]
    array([2., 0., 0.])
    """
    return _core.se3_compose(T1, T2)


def adjoint(T: ArrayLike) -> NDArray[np.float64]:
    """The 6x6 adjoint ``[Ad_T] = [[R, 0], [[p] R, R]]`` (book definition 3.20).

    ``V_a = [Ad_{T_ab}] V_b`` changes the frame of a twist; ``Ad_{AB} = Ad_A Ad_B``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T = mrkit.se3.from_rp(np.eye(3), [0.0, 0.0, 1.0])
    >>> mrkit.se3.adjoint(T)[3:, :3]
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  0.]])
    """
    return _core.se3_adjoint(T)


def act(T: ArrayLike, V: ArrayLike) -> NDArray[np.float64]:
    """The adjoint action ``[Ad_T] V = (R w, p x R w + R v)`` without the 6x6 matrix: a twist
    in {b} re-expressed in {a} for ``T = T_ab`` (book eq. 3.83); batch axes broadcast.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T = mrkit.se3.from_rp(np.eye(3), [0.0, 1.0, 0.0])
    >>> mrkit.se3.act(T, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])  # spinning about a shifted axis
    array([0., 0., 1., 1., 0., 0.])
    """
    return _core.se3_act(T, V)


def coact(T: ArrayLike, F: ArrayLike) -> NDArray[np.float64]:
    """The transpose action ``[Ad_T]^T F = (R^T (m - p x f), R^T f)``: a wrench in {a}
    re-expressed in {b} for ``T = T_ab`` (book eq. 3.95); batch axes broadcast. Power is kept:
    ``act(T, V) . F == V . coact(T, F)``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T = mrkit.se3.from_rp(np.eye(3), [1.0, 0.0, 0.0])
    >>> mrkit.se3.coact(T, [0.0, 0.0, 0.0, 0.0, 1.0, 0.0])  # a force at {a}'s origin, seen from {b}
    array([ 0.,  0., -1.,  0.,  1.,  0.])
    """
    return _core.se3_coact(T, F)


def ad(V: ArrayLike) -> NDArray[np.float64]:
    """The 6x6 matrix ``[ad_V] = [[ [omega], 0 ], [ [v], [omega] ]]`` (book eq. 8.38).

    ``[ad_V1] V2`` is the Lie bracket :func:`bracket`.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.se3.ad([1, 2, 3, 4, 5, 6])[3:, :3]
    array([[ 0., -6.,  5.],
           [ 6.,  0., -4.],
           [-5.,  4.,  0.]])
    """
    return _core.se3_ad(V)


def bracket(V1: ArrayLike, V2: ArrayLike) -> NDArray[np.float64]:
    """Lie bracket ``[V1, V2] = (w1 x w2, w1 x v2 + v1 x w2)``; batch axes broadcast.

    Equal to ``vee([V1][V2] - [V2][V1])`` and to ``ad(V1) @ V2``.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.se3.bracket([1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0])
    array([0., 0., 1., 0., 0., 0.])
    """
    return _core.se3_bracket(V1, V2)


def from_rp(R: ArrayLike, p: ArrayLike) -> NDArray[np.float64]:
    """The transform ``[[R, p], [0, 1]]`` (book eq. 3.62); batch axes broadcast.

    ``R`` must be a rotation (``ValueError`` otherwise).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.se3.from_rp(np.eye(3), [1.0, 2.0, 3.0])[:, 3]
    array([1., 2., 3., 1.])
    >>> mrkit.se3.from_rp(np.eye(3), np.zeros((7, 3))).shape
    (7, 4, 4)
    """
    return _core.se3_from_rp(R, p)


def to_rp(T: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Split transforms into rotation ``(..., 3, 3)`` and translation ``(..., 3)``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R, p = mrkit.se3.to_rp(mrkit.se3.from_rp(np.eye(3), [1.0, 2.0, 3.0]))
    >>> p
    array([1., 2., 3.])
    """
    x = _core.se3_to_rp(T)
    return x[..., :9].reshape(x.shape[:-1] + (3, 3)), x[..., 9:]


def project(M: ArrayLike) -> NDArray[np.float64]:
    """The transform nearest to ``M`` in the Frobenius norm.

    The rotation block is projected onto SO(3) (:func:`mrkit.so3.project`), the translation
    kept and the last row set to ``(0, 0, 0, 1)``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[3] = [0.01, 0.0, 0.0, 0.9]; M[0, 3] = 2.0
    >>> mrkit.se3.project(M)[3]
    array([0., 0., 0., 1.])
    """
    return _core.se3_project(M)


def distance(M: ArrayLike) -> NDArray[np.float64] | float:
    """The Frobenius distance ``||M - project(M)||_F`` from ``M`` to SE(3).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[3, 3] = 1.5
    >>> mrkit.se3.distance(M)
    0.5
    """
    d = _core.se3_distance(M)
    return float(d) if d.ndim == 0 else d


def is_member(M: ArrayLike, tol: float = 1e-3) -> NDArray[np.bool_] | bool:
    """The reference's ``TestIfSE3``: ``det R > 0`` and ``||[[R^T R, 0], [last row]] - I||_F < tol``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.se3.is_member(np.eye(4)), mrkit.se3.is_member(2 * np.eye(4))
    (True, False)
    """
    d = _core.se3_defect(M) < _args.positive("tol", tol)
    return bool(d) if d.ndim == 0 else d


def axis_angle(V: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64] | float]:
    """Split exponential coordinates ``S theta`` into a screw axis ``S`` and ``theta``.

    ``theta = |omega|`` if ``omega != 0``, else ``theta = |v|`` (pure translation); for ``V = 0``
    both are zero.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.se3.axis_angle([0, 0, 2.0, 0, 2.0, 4.0])
    (array([0., 0., 1., 0., 1., 2.]), 2.0)
    >>> mrkit.se3.axis_angle([0, 0, 0, 0, 3.0, 4.0])
    (array([0. , 0. , 0. , 0. , 0.6, 0.8]), 5.0)
    """
    r = _core.se3_axis_angle(V)
    theta = r[..., 6]
    return r[..., :6], (float(theta) if theta.ndim == 0 else theta)
