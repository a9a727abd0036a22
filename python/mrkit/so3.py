"""SO(3): rotation matrices and exponential coordinates (book section 3.2).

Every function accepts leading batch axes: vectors ``(..., 3)``, matrices ``(..., 3, 3)``; the
loop runs in Rust. Functions that need a rotation (``log``, ``inverse``) reject matrices farther
from SO(3) than the reference library's own test (``det R > 0`` and ``||R^T R - I||_F < 1e-3``)
with a ``ValueError``.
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
    "hat",
    "inverse",
    "is_member",
    "log",
    "project",
    "vee",
]


def hat(omega: ArrayLike) -> NDArray[np.float64]:
    """Skew-symmetric matrix ``[omega]`` with ``[omega] x = omega x x`` (book eq. 3.30).

    Parameters
    ----------
    omega : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import mrkit
    >>> mrkit.so3.hat([1, 2, 3])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    return _core.so3_hat(omega)


def vee(omega_hat: ArrayLike) -> NDArray[np.float64]:
    """The vector ``omega`` of a skew-symmetric matrix ``[omega]`` (inverse of :func:`hat`).

    The antisymmetric part is used; a matrix whose symmetric part exceeds 1e-3 (relative to its
    size) is not in so(3) and raises ``ValueError``.

    Parameters
    ----------
    omega_hat : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3)

    Examples
    --------
    >>> import mrkit
    >>> mrkit.so3.vee(mrkit.so3.hat([1.0, 2.0, 3.0]))
    array([1., 2., 3.])
    """
    return _core.so3_vee(omega_hat)


def exp(omega: ArrayLike) -> NDArray[np.float64]:
    """Rotation ``exp([omega])`` of exponential coordinates ``omega = w_hat * theta``.

    Rodrigues' formula (book eq. 3.51): ``R = I + sin(theta) [w_hat] + (1 - cos(theta)) [w_hat]^2``,
    exact for every angle (a series below 1e-8 rad, no threshold that drops small rotations).

    Parameters
    ----------
    omega : array_like, shape (..., 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.0, 0.0, np.pi / 2])
    >>> np.round(R, 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    >>> mrkit.so3.exp(np.zeros((5, 3))).shape
    (5, 3, 3)
    """
    return _core.so3_exp(omega)


def log(R: ArrayLike) -> NDArray[np.float64]:
    """Exponential coordinates ``w_hat * theta`` of a rotation, ``theta`` in ``[0, pi]``.

    Book section 3.2.3.3, made exact everywhere: ``theta = atan2(|vee(R)|, (tr R - 1)/2)``; the
    axis comes from the skew part for ``theta <= pi/2`` and from the symmetric part
    ``(R + R^T)/2 - cos(theta) I = (1 - cos(theta)) w_hat w_hat^T`` beyond, with its sign from the
    skew part. At exactly ``theta = pi`` (where ``-w_hat pi`` is an equally valid answer) the
    representative whose last nonzero component is positive is returned.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If some ``R`` is not a rotation (see the module docstring).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.so3.log(np.diag([1.0, -1.0, -1.0]))  # a half turn about x
    array([3.14159265, 0.        , 0.        ])
    >>> w = np.array([0.0, 3e-9, 0.0])  # tiny rotations are kept
    >>> bool(np.allclose(mrkit.so3.log(mrkit.so3.exp(w)), w, rtol=1e-15, atol=0))
    True
    """
    return _core.so3_log(R)


def inverse(R: ArrayLike) -> NDArray[np.float64]:
    """Inverse ``R^T`` of rotation matrices (checked to be rotations).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.1, 0.2, 0.3])
    >>> bool(np.allclose(mrkit.so3.inverse(R) @ R, np.eye(3)))
    True
    """
    return _core.so3_inverse(R)


def compose(R1: ArrayLike, R2: ArrayLike) -> NDArray[np.float64]:
    """The product ``R1 R2`` of rotations (checked to be rotations); batch axes broadcast.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> a, b = mrkit.so3.exp([0.0, 0.0, 0.3]), mrkit.so3.exp([0.0, 0.0, 0.4])
    >>> bool(np.allclose(mrkit.so3.compose(a, b), mrkit.so3.exp([0.0, 0.0, 0.7])))
    True
    """
    return _core.so3_compose(R1, R2)


def adjoint(R: ArrayLike) -> NDArray[np.float64]:
    """The adjoint ``[Ad_R] = R`` of a rotation (checked): ``R exp([w]) R^T = exp([R w])``.

    The SO(3) counterpart of :func:`mrkit.se3.adjoint`, so that code written for either group
    uses the same name.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.1, 0.2, 0.3])
    >>> bool(np.array_equal(mrkit.so3.adjoint(R), R))
    True
    """
    return _core.so3_adjoint(R)


def act(R: ArrayLike, omega: ArrayLike) -> NDArray[np.float64]:
    """The adjoint action ``[Ad_R] omega = R omega``: an angular velocity (or any vector)
    expressed in frame {b} re-expressed in {a} for ``R = R_ab`` (book eq. 3.50); batch axes
    broadcast. The counterpart of :func:`mrkit.se3.act`.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.0, 0.0, np.pi / 2])
    >>> np.round(mrkit.so3.act(R, [1.0, 0.0, 0.0]), 12)
    array([0., 1., 0.])
    """
    return _core.so3_act(R, omega)


def coact(R: ArrayLike, m: ArrayLike) -> NDArray[np.float64]:
    """The transpose action ``[Ad_R]^T m = R^T m`` on the dual (a moment in {a} expressed in
    {b} for ``R = R_ab``); batch axes broadcast. The counterpart of :func:`mrkit.se3.coact`.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.0, 0.0, np.pi / 2])
    >>> np.round(mrkit.so3.coact(R, [0.0, 1.0, 0.0]), 12)
    array([1., 0., 0.])
    """
    return _core.so3_coact(R, m)


def ad(omega: ArrayLike) -> NDArray[np.float64]:
    """The matrix ``[ad_omega] = [omega]`` of the Lie bracket of so(3): ``[ad_w1] w2 = w1 x w2``.

    The counterpart of :func:`mrkit.se3.ad` (equal to :func:`hat`).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.so3.ad([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """
    return _core.so3_ad(omega)


def bracket(omega1: ArrayLike, omega2: ArrayLike) -> NDArray[np.float64]:
    """Lie bracket of so(3), ``[w1, w2] = w1 x w2`` (``vee([w1][w2] - [w2][w1])``); batch axes
    broadcast. The counterpart of :func:`mrkit.se3.bracket`.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.so3.bracket([1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    array([0., 0., 1.])
    """
    return _core.so3_bracket(omega1, omega2)


def project(M: ArrayLike) -> NDArray[np.float64]:
    """The rotation nearest to ``M`` in the Frobenius norm.

    From the SVD ``M = U S V^T``: ``R = U diag(1, 1, det(U V^T)) V^T`` (the orthogonal Procrustes
    solution; correct also when ``det M < 0``).

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.so3.project(np.diag([2.0, 1.0, -0.5]))  # det < 0: flip the smallest direction
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    return _core.so3_project(M)


def distance(M: ArrayLike) -> NDArray[np.float64] | float:
    """The Frobenius distance ``||M - project(M)||_F`` from ``M`` to SO(3).

    This is a true distance (finite for every matrix, also when ``det M <= 0``). The reference's
    ``DistanceToSO3`` measure ``||M^T M - I||_F`` is what :func:`is_member` tests.

    Returns
    -------
    float or ndarray of shape (...)

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> round(mrkit.so3.distance(np.diag([1.0, 1.0, -1.0])), 12)
    2.0
    """
    d = _core.so3_distance(M)
    return float(d) if d.ndim == 0 else d


def is_member(M: ArrayLike, tol: float = 1e-3) -> NDArray[np.bool_] | bool:
    """Whether ``det M > 0`` and ``||M^T M - I||_F < tol`` (the reference's ``TestIfSO3``).

    This is the test every function that needs a rotation applies to its argument.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.so3.is_member(np.eye(3)), mrkit.so3.is_member(np.diag([1.0, 1.0, -1.0]))
    (True, False)
    """
    d = _core.so3_defect(M) < _args.positive("tol", tol)
    return bool(d) if d.ndim == 0 else d


def axis_angle(omega: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64] | float]:
    """Split exponential coordinates into a unit axis and an angle ``theta = |omega|``.

    For ``omega = 0`` the axis is undefined and returned as zeros (with ``theta = 0``).

    Returns
    -------
    axis : ndarray, shape (..., 3)
    theta : float or ndarray of shape (...)

    Examples
    --------
    >>> import mrkit
    >>> mrkit.so3.axis_angle([0.0, 3.0, 4.0])
    (array([0. , 0.6, 0.8]), 5.0)
    """
    r = _core.so3_axis_angle(omega)
    theta = r[..., 3]
    return r[..., :3], (float(theta) if theta.ndim == 0 else theta)
