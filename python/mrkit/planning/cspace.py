"""Configuration-space tools (book section 10.2): simple worlds with exact collision tests, the
C-space obstacle image of a planar arm among polygons (the book's C-space obstacle figure, section 10.2.1), free and
obstacle sampling, and the distance from a configuration to the obstacles.

Every world has ``in_collision(q)`` (a bool for ``(n,)``, ``(N,)`` bools for ``(N, n)``),
``bounds`` (the C-space box, ``(n, 2)``) and ``wrapped`` (which coordinates are angles on a
circle), which is all the planners of :mod:`mrkit.planning.sampling` need. Any other object with
``in_collision(q) -> bool`` drives the planners too (called back from Rust for each state).

Examples
--------
>>> import numpy as np
>>> from mrkit.planning.cspace import PlanarArm, obstacle_image
>>> arm = PlanarArm([1.0, 1.0], [[(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)]])
>>> bool(arm.in_collision([0.45, 0.0])), bool(arm.in_collision([-1.0, 0.5]))
(True, False)
>>> img = obstacle_image(arm, shape=(64, 64))      # True where the arm hits the square
>>> img.shape, bool(0.0 < img.mean() < 0.5)
((64, 64), True)
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ..errors import InfeasibleError, InvalidInputError

__all__ = [
    "PointWorld",
    "GridWorld",
    "PlanarArm",
    "obstacle_image",
    "sample_free",
    "sample_obstacles",
    "bounds_of",
]

_F = NDArray[np.float64]


def _bounds(bounds: ArrayLike, n: int | None = None) -> _F:
    b = _args.matrix("bounds", bounds, (n, 2))
    if not np.all(b[:, 0] < b[:, 1]):
        raise InvalidInputError(f"bounds: expected lower < upper in every row, got {b.tolist()}")
    return b


class _World:
    """The methods shared by the worlds; ``_native`` is the compiled checker."""

    _native: Any
    bounds: _F
    wrapped: NDArray[np.bool_]

    @property
    def dim(self) -> int:
        return int(self._native.dim)

    @property
    def resolution(self) -> float:
        return float(self._native.resolution)

    def in_collision(self, q: ArrayLike) -> Any:
        """Whether ``q`` (n,) is in collision, or ``(N,)`` bools for ``(N, n)``."""
        return self._native.in_collision(_args.array("q", q))

    def motion_valid(self, a: ArrayLike, b: ArrayLike) -> bool:
        """Whether every checked state of the straight segment ``a -> b`` is free."""
        return bool(
            self._native.motion_valid(
                _args.vector("a", a, self.dim).tolist(), _args.vector("b", b, self.dim).tolist()
            )
        )


class PointWorld(_World):
    """A point robot in R^n among balls and axis-aligned boxes.

    Parameters
    ----------
    bounds : (n, 2) array
        The C-space box.
    balls : sequence of (center, radius), optional
    boxes : sequence of (lower corner, upper corner), optional
    resolution : float, optional
        Step of the segment checks (default 1/200 of the box's diagonal).
    margin : float, optional
        Free means farther than ``margin`` from every obstacle (default ``resolution / 2``:
        then a free segment is free at every point, not only at the checked ones).
    """

    def __init__(
        self,
        bounds: ArrayLike,
        balls: Sequence[tuple[ArrayLike, float]] = (),
        boxes: Sequence[tuple[ArrayLike, ArrayLike]] = (),
        resolution: float | None = None,
        margin: float | None = None,
    ) -> None:
        self.bounds = _bounds(bounds)
        n = len(self.bounds)
        self.wrapped = np.zeros(n, bool)
        res = _default_resolution(self.bounds, resolution)
        m = res / 2 if margin is None else _args.nonnegative("margin", margin)
        c = np.array([_args.vector("balls", b[0], n) for b in balls]).reshape(-1, n)
        r = [_args.nonnegative("balls", b[1]) for b in balls]
        lo = np.array([_args.vector("boxes", b[0], n) for b in boxes]).reshape(-1, n)
        hi = np.array([_args.vector("boxes", b[1], n) for b in boxes]).reshape(-1, n)
        self.balls = [(c[i], r[i]) for i in range(len(r))]
        self.boxes = [(lo[i], hi[i]) for i in range(len(lo))]
        self._native = _core.PointWorld(n, c, r, lo, hi, res, m)

    def distance(self, q: ArrayLike) -> Any:
        """Signed distance to the nearest obstacle (negative inside), per row of ``q``."""
        a = _args.array("q", q)
        d = self._native.distance(a.reshape(-1, self.dim))
        return float(d[0]) if a.ndim == 1 else d


class GridWorld(_World):
    """A point robot on an occupancy grid (``True`` = blocked): cell ``(i, j, ...)`` covers
    ``[i h, (i + 1) h) x [j h, (j + 1) h) x ...``; outside the grid is blocked.

    Segments are checked every ``resolution`` (default ``cell / 4``); a segment may clip the
    corner of a blocked cell by less than ``resolution / 2``.
    """

    def __init__(self, occupancy: ArrayLike, cell: float = 1.0, resolution: float | None = None):
        occ = np.ascontiguousarray(np.asarray(occupancy, dtype=bool))
        if occ.ndim < 1 or occ.size == 0:
            raise InvalidInputError(f"occupancy: expected a non-empty grid, got shape {occ.shape}")
        h = _args.positive("cell", cell)
        self.occupancy = occ
        self.bounds = np.array([[0.0, s * h] for s in occ.shape])
        self.wrapped = np.zeros(occ.ndim, bool)
        res = h / 4 if resolution is None else _args.positive("resolution", resolution)
        self._native = _core.GridWorld(occ, h, res)


class PlanarArm(_World):
    """A planar arm of revolute joints at the origin (relative joint angles, thin links)
    among polygons; its C-space is the torus ``[-pi, pi)^n`` (every joint wraps).

    Parameters
    ----------
    lengths : (n,) link lengths
    polygons : sequence of (k, 2) vertex arrays
    resolution : float, optional
        Largest displacement of any point of the arm between two checks of a segment
        (default 1/200 of the arm's reach); the number of checks follows the bound of
        section 10.3, ``sum_i |dtheta_i| R_i`` with ``R_i`` the reach beyond joint ``i``.
    margin : float, optional
        Free means farther than ``margin`` from every polygon (default ``resolution / 2``).
    """

    def __init__(
        self,
        lengths: ArrayLike,
        polygons: Sequence[ArrayLike] = (),
        resolution: float | None = None,
        margin: float | None = None,
    ) -> None:
        self.lengths = _args.vector("lengths", lengths)
        n = len(self.lengths)
        self.bounds = np.tile([-np.pi, np.pi], (n, 1))
        self.wrapped = np.ones(n, bool)
        reach = float(np.sum(np.abs(self.lengths)))
        res = reach / 200 if resolution is None else _args.positive("resolution", resolution)
        m = res / 2 if margin is None else _args.nonnegative("margin", margin)
        self.polygons = [_args.matrix("polygons", p, (None, 2)) for p in polygons]
        self._native = _core.PlanarArm(self.lengths.tolist(), self.polygons, res, m)

    def points(self, q: ArrayLike) -> _F:
        """The base, the joints and the tip in the plane, ``(n + 1, 2)``."""
        return np.asarray(self._native.points(_args.vector("q", q, self.dim).tolist()))

    def distance(self, q: ArrayLike) -> Any:
        """Distance from the arm to the nearest polygon (0 in contact), per row of ``q``."""
        a = _args.array("q", q)
        d = self._native.distance(a.reshape(-1, self.dim))
        return float(d[0]) if a.ndim == 1 else d


def _default_resolution(bounds: _F, resolution: float | None) -> float:
    if resolution is not None:
        return _args.positive("resolution", resolution)
    return float(np.linalg.norm(bounds[:, 1] - bounds[:, 0])) / 200


def bounds_of(checker: Any, bounds: ArrayLike | None = None) -> _F:
    """The C-space box of a planning problem: ``bounds`` when given, else the checker's
    ``bounds`` or ``joint_limits`` attribute, or its chain's joint limits."""
    if bounds is not None:
        return _bounds(bounds)
    chain = getattr(checker, "chain", None)
    for attr, b in (
        ("bounds", getattr(checker, "bounds", None)),
        ("joint_limits", getattr(checker, "joint_limits", None)),
        ("chain.joint_limits", getattr(chain, "joint_limits", None)),
    ):
        if b is not None and not callable(b):
            b = np.asarray(b, dtype=float)
            if not np.all(np.isfinite(b)):
                raise InvalidInputError(
                    f"bounds: the checker's {attr} are not all finite; pass finite bounds="
                )
            return _bounds(b)
    raise InvalidInputError("bounds: the checker has no bounds or joint_limits; pass bounds=(n, 2)")


def obstacle_image(
    checker: Any, shape: tuple[int, int] = (256, 256), bounds: ArrayLike | None = None
) -> NDArray[np.bool_]:
    """The C-space obstacle of a 2-D C-space as an image: ``img[i, j]`` is whether
    ``(q0_i, q1_j)`` is in collision, ``q0_i``, ``q1_j`` the cell centres (row = first
    coordinate). Checked in one batched call."""
    b = bounds_of(checker, bounds)
    if len(b) != 2:
        raise InvalidInputError(f"checker: expected a 2-D C-space, got {len(b)} coordinates")
    n0, n1 = (_args.count("shape", s, minimum=1) for s in shape)
    a = b[0, 0] + (np.arange(n0) + 0.5) * (b[0, 1] - b[0, 0]) / n0
    c = b[1, 0] + (np.arange(n1) + 0.5) * (b[1, 1] - b[1, 0]) / n1
    q = np.stack(np.meshgrid(a, c, indexing="ij"), axis=-1).reshape(-1, 2)
    return np.asarray(checker.in_collision(q), dtype=bool).reshape(n0, n1)


def _samples(checker: Any, count: int, seed: int, bounds: ArrayLike | None, free: bool) -> _F:
    b = bounds_of(checker, bounds)
    count = _args.count("count", count)
    rng = np.random.default_rng(seed)
    out: list[_F] = []
    have = 0
    for _ in range(1000):
        q = rng.uniform(b[:, 0], b[:, 1], size=(max(64, 2 * count), len(b)))
        hit = np.asarray(checker.in_collision(q), dtype=bool)
        keep = q[~hit] if free else q[hit]
        out.append(keep)
        have += len(keep)
        if have >= count:
            return np.concatenate(out)[:count]
    kind = "free" if free else "obstacle"
    raise InfeasibleError(f"checker: found only {have} {kind} samples in 1000 rounds")


def sample_free(checker: Any, count: int, seed: int = 0, bounds: ArrayLike | None = None) -> _F:
    """``count`` uniform samples of the free C-space (rejection sampling), ``(count, n)``."""
    return _samples(checker, count, seed, bounds, True)


def sample_obstacles(
    checker: Any, count: int, seed: int = 0, bounds: ArrayLike | None = None
) -> _F:
    """``count`` uniform samples of the C-space obstacle, ``(count, n)``."""
    return _samples(checker, count, seed, bounds, False)
