"""Shortest paths of the Dubins car (forward only) and the Reeds-Shepp car (forward and reverse)
with a minimum turning radius (book section 13.3.3).

Configurations are ``(phi, x, y)`` as in the book. Both functions return a ``CarPath`` with
``length`` (m), ``word`` (e.g. ``"LSR"``), ``segments`` (``[(turn, signed length in m), ...]``,
negative lengths driven in reverse), ``q0``, ``q1``, ``radius`` and ``sample(step)``: configurations
every ``step`` metres of path plus the end, shape (k, 3), with phi continuous (unwrapped) and
both endpoints exact (the last row has q1's x, y and q1's phi up to a multiple of 2 pi).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core

CarPath = _core.CarPath

__all__ = ["CarPath", "dubins", "dubins_length", "reeds_shepp", "reeds_shepp_length"]


def dubins(q0: ArrayLike, q1: ArrayLike, radius: float) -> CarPath:
    """The shortest forward path: the best of LSL, RSR, LSR, RSL, RLR, LRL (Dubins 1957).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> p = mob.dubins([0, 0, 0], [np.pi, 0, 2], 1.0)    # a U-turn of radius 1
    >>> p.word, round(p.length, 12)
    ('LSL', 3.14159265359)
    """
    return _core.dubins_path(q0, q1, radius)


def reeds_shepp(q0: ArrayLike, q1: ArrayLike, radius: float) -> CarPath:
    """The shortest forward-and-reverse path among the 48 words of Reeds & Shepp (1990).

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> p = mob.reeds_shepp([0, 0, 0], [0, -1, 0], 1.0)  # straight back
    >>> p.word, round(p.length, 12), p.segments[1][1]
    ('LSL', 1.0, -1.0)
    """
    return _core.reeds_shepp_path(q0, q1, radius)


def dubins_length(q0: ArrayLike, q1: ArrayLike, radius: float) -> NDArray[np.float64]:
    """Shortest Dubins lengths for batches of start and goal configurations ``(..., 3)``
    (computed in the core, without building path objects): shape ``(...)``.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> mob.dubins_length([[0, 0, 0], [0, 0, 0]], [[0, 2, 0], [np.pi, 0, 2]], 1.0).round(9).tolist()
    [2.0, 3.141592654]
    """
    return _core.car_path_length(q0, q1, radius, False)


def reeds_shepp_length(q0: ArrayLike, q1: ArrayLike, radius: float) -> NDArray[np.float64]:
    """Shortest Reeds-Shepp lengths for batches of start and goal configurations ``(..., 3)``
    (the metric of a car planner): shape ``(...)``.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> mob.reeds_shepp_length(np.zeros((2, 3)), [[0, -2, 0], [0, 2, 0]], 1.0).tolist()
    [2.0, 2.0]
    """
    return _core.car_path_length(q0, q1, radius, True)
