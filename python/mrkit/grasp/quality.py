"""Grasp quality: the epsilon-metric (Ferrari and Canny, 1992), the largest ball of wrenches resisted.

With the contact forces bounded by a total normal force of 1 (``sum_i f_i . n_i <= 1``), the
wrenches a grasp can apply form the convex hull of its primitive wrenches (the friction-cone
edges, each with unit normal component; :func:`mrkit.grasp.primitive_wrenches`). The
epsilon-metric is the radius of the largest ball about the origin inside that hull: every
external wrench of norm up to epsilon can be resisted. It is 0 when the grasp is not in force
closure. Computed from the facets of ``scipy.spatial.ConvexHull`` (Qhull): epsilon is the
smallest distance from the origin to a facet's plane.

The metric mixes moments and forces: moments are divided by ``length`` (a characteristic size of
the object, default 1) before the norm is taken, and depend on the origin of the frame in which
the points are given (take it at the object's centre of mass, as is usual).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from ._lp import rank_and_null
from .friction import primitive_wrenches

__all__ = ["epsilon_metric", "epsilon_metric_wrenches"]

_Array = NDArray[np.float64]


def epsilon_metric_wrenches(wrenches: ArrayLike) -> float:
    """Distance from the origin to the boundary of the convex hull of ``wrenches`` (m, n) rows.

    0 when the origin is not strictly inside the hull (the rows do not positively span R^n).

    Examples
    --------
    >>> from mrkit.grasp import epsilon_metric_wrenches
    >>> epsilon_metric_wrenches([[1, 0], [0, 1], [-1, 0], [0, -1]])   # the unit diamond
    0.7071067811865475
    """
    from scipy.spatial import ConvexHull, QhullError

    W = _checks.as_float(wrenches, "wrenches")
    if W.ndim != 2 or W.shape[0] < 1 or W.shape[1] < 2:
        raise InvalidInputError(
            f"wrenches: expected (m, n) with n >= 2, one wrench per row, got {W.shape}"
        )
    if W.shape[0] <= W.shape[1] or rank_and_null(W)[0] < W.shape[1]:
        return 0.0
    try:
        hull = ConvexHull(W)
    except QhullError:  # flat hull: rank deficiency within Qhull's tolerance
        return 0.0
    # hull.equations rows (a, b) with |a| = 1 and a . x + b <= 0 inside: distance of 0 is -b
    return float(max(0.0, float(np.min(-hull.equations[:, -1]))))


def epsilon_metric(
    points: ArrayLike,
    normals: ArrayLike,
    mu: ArrayLike = 0.0,
    cone_edges: int = 8,
    *,
    kind: str = "inner",
    length: float = 1.0,
) -> float:
    """The epsilon-metric of a grasp (0 if not in force closure); moments divided by ``length``.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.grasp import epsilon_metric
    >>> # a disc of radius 1 pinched at two antipodal points with mu = 1
    >>> eps = epsilon_metric([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], mu=1.0)
    >>> round(eps, 6)
    0.57735
    >>> epsilon_metric([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], mu=0.0)
    0.0
    """
    scale = _checks.positive(length, "length")
    W, _ = primitive_wrenches(points, normals, mu, cone_edges, kind)
    W[:, : W.shape[1] // 2] /= scale
    return epsilon_metric_wrenches(W)
