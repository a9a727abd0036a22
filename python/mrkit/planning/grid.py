"""Grid methods (book section 10.4) on n-dimensional occupancy grids (``True`` = blocked), in
Rust: A* and Dijkstra, the wavefront navigation function, and A* on a multi-resolution
(2^n-tree) decomposition.

Cells are index tuples; a move goes to one of the 2n face neighbours (``connectivity=4`` in the
plane, ``"faces"`` in any dimension) or of all 3^n - 1 neighbours (``8``, ``"full"``) and costs
its Euclidean length (1, sqrt 2, sqrt 3, ...). Diagonal moves may pass between two blocked cells
that touch at a corner. No path is a result (``path=None``, ``cost=inf``), not an exception; a
blocked or out-of-grid start or goal is a ``ValueError``.

Examples
--------
>>> import numpy as np
>>> from mrkit.planning import astar
>>> occ = np.zeros((5, 7), bool); occ[1:5, 3] = True          # a wall with a gap at row 0
>>> r = astar(occ, (4, 0), (4, 6))
>>> r.path[[0, -1]].tolist(), round(r.cost, 4)
([[4, 0], [4, 6]], 10.4853)
>>> astar(occ, (4, 0), (4, 6), connectivity=4).cost
14.0
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ..errors import InvalidInputError

__all__ = [
    "GridResult",
    "MultiResResult",
    "astar",
    "dijkstra",
    "wavefront",
    "descend",
    "multires_astar",
]


@dataclass
class GridResult:
    """``path``: (k, d) cells from start to goal or None; ``cost``: the sum of the steps'
    Euclidean lengths (inf without a path); ``expanded``: cells A* closed."""

    path: NDArray[np.int64] | None
    cost: float
    expanded: int


@dataclass
class MultiResResult:
    """``path``: (k, d) points in cell coordinates (cell ``c``'s centre at ``c``) or None;
    ``cost``: its length; ``leaves``: (L, d) lowest cells, ``sizes`` (L,) edges in cells and
    ``free`` (L,) flags of the decomposition's cubes."""

    path: NDArray[np.float64] | None
    cost: float
    leaves: NDArray[np.int64]
    sizes: NDArray[np.int64]
    free: NDArray[np.bool_]


def _grid(occupancy: ArrayLike) -> NDArray[np.bool_]:
    a = np.asarray(occupancy)
    if a.dtype != bool:
        raise TypeError(f"occupancy: expected a boolean array (True = blocked), got {a.dtype}")
    if a.ndim < 1 or a.size == 0:
        raise InvalidInputError(f"occupancy: expected a non-empty grid, got shape {a.shape}")
    return np.ascontiguousarray(a)


def _conn(connectivity: Any, d: int) -> str:
    faces, full = {"faces", 2 * d}, {"full", 3**d - 1}
    if isinstance(connectivity, (int, np.integer, str)) and not isinstance(connectivity, bool):
        if connectivity in faces:
            return "faces"
        if connectivity in full:
            return "full"
    raise InvalidInputError(
        f"connectivity: expected {2 * d} or 'faces', {3**d - 1} or 'full' on a {d}-D grid, "
        f"got {connectivity!r}"
    )


def _cell(name: str, c: ArrayLike, shape: tuple[int, ...]) -> list[int]:
    v = np.asarray(c)
    if v.shape != (len(shape),) or v.dtype.kind not in "iu":
        raise InvalidInputError(f"{name}: expected {len(shape)} integer cell indices, got {c!r}")
    if np.any(v < 0) or np.any(v >= shape):
        raise InvalidInputError(f"{name}: {v.tolist()} is outside the grid of shape {shape}")
    return [int(x) for x in v]


def _wrap(wrap: Any, d: int) -> list[bool]:
    if wrap is None:
        return [False] * d
    w = np.asarray(wrap, dtype=bool).reshape(-1)
    if w.shape == (1,):
        w = np.repeat(w, d)
    if w.shape != (d,):
        raise InvalidInputError(f"wrap: expected {d} flags (one per axis), got {np.shape(wrap)}")
    return [bool(x) for x in w]


def astar(
    occupancy: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    connectivity: int | str = 8,
    heuristic: str = "octile",
    wrap: Any = None,
) -> GridResult:
    """A* from ``start`` to ``goal``. ``heuristic``: ``"octile"`` (the exact cost on an empty
    grid: Manhattan for face moves, ``sum_k (sqrt k - sqrt(k-1)) delta_(k)`` over the sorted
    coordinate differences for full moves), ``"euclidean"`` or ``"zero"`` (Dijkstra); all
    admissible, so the cost is optimal. ``wrap``: axes that wrap around (a C-space grid of
    revolute joints, e.g. :func:`mrkit.planning.obstacle_image` of a 2R arm)."""
    g = _grid(occupancy)
    h = _args.choice("heuristic", heuristic, ["octile", "euclidean", "zero"])
    c = _conn(connectivity, g.ndim)
    path, cost, expanded = _core.grid_astar(
        g, _cell("start", start, g.shape), _cell("goal", goal, g.shape), c, h, _wrap(wrap, g.ndim)
    )
    return GridResult(path, float(cost), int(expanded))


def dijkstra(
    occupancy: ArrayLike,
    start: ArrayLike,
    goal: ArrayLike,
    connectivity: int | str = 8,
    wrap: Any = None,
) -> GridResult:
    """Dijkstra's algorithm: :func:`astar` with the zero heuristic."""
    return astar(occupancy, start, goal, connectivity, "zero", wrap)


def wavefront(
    occupancy: ArrayLike, goal: ArrayLike, connectivity: int | str = 8, wrap: Any = None
) -> NDArray[np.float64]:
    """The wavefront: every cell's cost to ``goal`` (inf for blocked and unreachable cells),
    a navigation function on the grid (section 10.6): no local minimum but the goal."""
    g = _grid(occupancy)
    return np.asarray(
        _core.grid_wavefront(
            g, _cell("goal", goal, g.shape), _conn(connectivity, g.ndim), _wrap(wrap, g.ndim)
        )
    )


def descend(
    occupancy: ArrayLike,
    field: ArrayLike,
    start: ArrayLike,
    connectivity: int | str = 8,
    wrap: Any = None,
) -> NDArray[np.int64] | None:
    """Follow a navigation function (e.g. :func:`wavefront`) downhill from ``start`` to its
    zero; None when the start is unreachable or the field has a local minimum."""
    g = _grid(occupancy)
    f = np.ascontiguousarray(_args.array("field", field, finite=False))
    return _core.grid_descend(
        g, f, _cell("start", start, g.shape), _conn(connectivity, g.ndim), _wrap(wrap, g.ndim)
    )


def multires_astar(
    occupancy: ArrayLike, start: ArrayLike, goal: ArrayLike, connectivity: int | str = 8
) -> MultiResResult:
    """A* on the 2^n-tree decomposition (quadtree in the plane, section 10.4): uniform
    cubes of cells are single nodes, joined through the centres of their shared faces."""
    g = _grid(occupancy)
    c = _conn(connectivity, g.ndim)
    path, cost, lo, sizes, free = _core.grid_multires(
        g, _cell("start", start, g.shape), _cell("goal", goal, g.shape), c
    )
    return MultiResResult(path, float(cost), lo, np.asarray(sizes), np.asarray(free, bool))
