"""SE(3): homogeneous transforms and twists (omega, v) (book section 3.3).

All functions accept leading batch axes: twists ``(..., 6)``, transforms ``(..., 4, 4)``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core

__all__ = ["exp", "log"]


def exp(V: ArrayLike) -> NDArray[np.float64]:
    """Transform ``exp([V])`` of a twist (exponential coordinates) ``V = (omega, v)`` (book eq. 3.88).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.se3.exp([0, 0, 0, 1.0, 2.0, 3.0])  # a pure translation
    array([[1., 0., 0., 1.],
           [0., 1., 0., 2.],
           [0., 0., 1., 3.],
           [0., 0., 0., 1.]])
    """
    return _core.se3_exp(V)


def log(T: ArrayLike) -> NDArray[np.float64]:
    """Exponential coordinates ``(omega * theta, v * theta)`` of a transform, ``theta`` in ``[0, pi]``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> V = np.array([0.1, -0.2, 0.3, 1.0, 2.0, 3.0])
    >>> bool(np.allclose(mrkit.se3.log(mrkit.se3.exp(V)), V))
    True
    """
    return _core.se3_log(T)
