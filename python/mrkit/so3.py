"""SO(3): rotation matrices and exponential coordinates (book section 3.2).

All functions accept leading batch axes: ``omega`` of shape ``(..., 3)``, ``R`` of shape
``(..., 3, 3)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core

__all__ = ["exp", "log"]


def exp(omega: ArrayLike) -> NDArray[np.float64]:
    """Rotation matrix ``exp([omega])`` of exponential coordinates ``omega = w_hat * theta``.

    Rodrigues' formula (book eq. 3.51): ``R = I + sin(theta) [w] + (1 - cos(theta)) [w]^2``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> R = mrkit.so3.exp([0.0, 0.0, np.pi / 2])
    >>> np.round(R, 12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    return _core.so3_exp(omega)


def log(R: ArrayLike) -> NDArray[np.float64]:
    """Exponential coordinates ``w_hat * theta`` of a rotation, with ``theta`` in ``[0, pi]``.

    Exact at ``theta = 0``, for tiny angles and at and near ``theta = pi`` (book section 3.2.3.3,
    with the axis taken from the symmetric part of R when ``theta > pi/2``).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.so3.log(np.diag([1.0, -1.0, -1.0]))  # a half turn about x
    array([3.14159265, 0.        , 0.        ])
    """
    return _core.so3_log(R)
