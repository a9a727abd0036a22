"""Curves and regions of mechanisms over a grid: singularity loci (book section 7.4) and
reachable workspaces, from batched evaluations of each mechanism's own functions.

:func:`zero_set` traces where a function sampled on a rectangular grid vanishes: marching
squares (``contourpy``, the contouring engine matplotlib installs and uses, imported on demand)
gives polylines through linearly interpolated edge crossings; each vertex is then polished by
Newton's method along the gradient (``q <- q - f(q) grad f / |grad f|^2``, central differences
with a step of 1e-6 of a grid cell) until ``|f(q)| <= rtol * max|f|`` over the grid. Vertices
that do not converge (where ``f`` is undefined nearby, e.g. at the workspace boundary), or that
move by more than a cell, are dropped and their polyline split there, so every returned point
is on the curve to ``rtol`` of the function's scale.

Examples
--------
The unit circle as the zero set of ``x^2 + y^2 - 1``:

>>> import numpy as np
>>> from mrkit.closed_chains import zero_set
>>> g = np.linspace(-2, 2, 41)
>>> (c,) = zero_set(lambda x, y: x**2 + y**2 - 1, g, g)
>>> bool(np.abs(np.hypot(c[:, 0], c[:, 1]) - 1).max() < 1e-12)
True
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError

_Array = NDArray[np.float64]

__all__ = ["zero_set", "SingularityCurves", "Workspace"]


def finite_scalar(v: Any, name: str) -> float:
    """``float(v)``, or ValueError naming ``name`` when it is not a finite real number."""
    try:
        f = float(v)
    except (TypeError, ValueError) as e:
        raise InvalidInputError(f"{name}: expected a real number, got {v!r}") from e
    if not np.isfinite(f):
        raise InvalidInputError(f"{name}: expected a finite value, got {f}")
    return f


def grid_axis(v: ArrayLike, name: str) -> _Array:
    """A 1-D, finite, strictly increasing grid axis of at least two samples, or ValueError."""
    a = np.asarray(v, dtype=np.float64)
    if a.ndim != 1 or a.size < 2:
        raise InvalidInputError(
            f"{name}: expected a 1-D grid of at least 2 values, got shape {a.shape}"
        )
    if not np.all(np.isfinite(a)):
        raise InvalidInputError(f"{name}: grid values must be finite")
    if not np.all(np.diff(a) > 0):
        raise InvalidInputError(f"{name}: grid values must be strictly increasing")
    return a


def _contour(x: _Array, y: _Array, F: _Array, level: float) -> list[_Array]:
    try:
        import contourpy
    except ImportError as e:  # pragma: no cover - installed with matplotlib
        raise ImportError(
            "tracing curves needs contourpy, installed with matplotlib (pip install 'mrkit[plot]')"
        ) from e
    gen = contourpy.contour_generator(x, y, np.ma.masked_invalid(F), line_type="Separate")
    return [np.asarray(line, dtype=np.float64) for line in gen.lines(level)]


def _polish(
    f: Callable[[_Array, _Array], _Array],
    p: _Array,
    tol: float,
    cell: _Array,
    iterations: int,
) -> NDArray[np.bool_]:
    """Newton along the gradient, in place on the rows of ``p``; the converged rows."""
    h = 1e-6 * cell
    q = p.copy()
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for _ in range(iterations):
            v = np.asarray(f(q[:, 0], q[:, 1]), dtype=np.float64)
            todo = np.isfinite(v) & (np.abs(v) > tol)
            if not todo.any():
                break
            gx = (f(q[:, 0] + h[0], q[:, 1]) - f(q[:, 0] - h[0], q[:, 1])) / (2 * h[0])
            gy = (f(q[:, 0], q[:, 1] + h[1]) - f(q[:, 0], q[:, 1] - h[1])) / (2 * h[1])
            g2 = gx * gx + gy * gy
            step = np.where(todo & (g2 > 0), v / np.where(g2 > 0, g2, 1.0), 0.0)
            q -= np.stack([step * gx, step * gy], axis=-1)
        v = np.asarray(f(q[:, 0], q[:, 1]), dtype=np.float64)
        ok = np.isfinite(v) & (np.abs(v) <= tol) & np.all(np.abs(q - p) <= cell, axis=1)
    p[:] = q
    return ok


def zero_set(
    f: Callable[[_Array, _Array], Any],
    x: ArrayLike,
    y: ArrayLike,
    *,
    polish: bool = True,
    rtol: float = 1e-10,
    iterations: int = 30,
) -> list[_Array]:
    """Polylines ``(m, 2)`` of ``(x, y)`` points where ``f`` vanishes over the grid ``x`` by ``y``.

    Parameters
    ----------
    f : callable
        ``f(X, Y)`` on arrays of any (equal) shape, NaN where undefined (e.g. unreachable).
    x, y : array_like (nx,), (ny,)
        Strictly increasing grid axes.
    polish : bool
        Refine each vertex by Newton's method (see the module notes); without it the vertices
        are marching squares' linear interpolations (error of order cell² × curvature of f).
    rtol : float
        Polished vertices satisfy ``|f| <= rtol * max |f|`` over the grid.

    Returns
    -------
    list of ndarray (m, 2)
        Empty when ``f`` does not change sign over the grid (or is nowhere defined).
    """
    xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
    X, Y = np.meshgrid(xs, ys)
    F = np.asarray(f(X, Y), dtype=np.float64)
    fin = np.isfinite(F)
    if not fin.any():
        return []
    scale = float(np.abs(F[fin]).max())
    if scale == 0.0:
        return []
    lines = [ln for ln in _contour(xs, ys, F, 0.0) if len(ln) >= 2]
    if not polish or not lines:
        return lines
    cell = np.array([np.diff(xs).min(), np.diff(ys).min()])
    pts = np.concatenate(lines)
    ok = _polish(
        lambda a, b: np.asarray(f(a, b), dtype=np.float64), pts, rtol * scale, cell, iterations
    )
    out: list[_Array] = []
    start = 0
    for ln in lines:
        seg_p, seg_ok = pts[start : start + len(ln)], ok[start : start + len(ln)]
        start += len(ln)
        # Runs of consecutive converged vertices.
        edges = np.flatnonzero(np.diff(np.r_[0, seg_ok.astype(np.int8), 0]))
        for a, b in zip(edges[::2], edges[1::2]):
            if b - a >= 2:
                out.append(seg_p[a:b].copy())
    return out


@dataclass(frozen=True)
class SingularityCurves:
    """Singularity loci of a mechanism over a 2-D grid (book section 7.4).

    Attributes
    ----------
    x, y : ndarray (nx,), (ny,)
        The grid axes, named by :attr:`axes`.
    axes : tuple of str
        What ``x`` and ``y`` are, e.g. ``('x', 'y')`` (platform position) or
        ``('theta2', 'theta4')`` (joint angles).
    curves : dict of str to list of ndarray (m, 2)
        Polylines per kind (``'actuator'``, ``'end_effector'``, ...), each vertex polished onto
        the locus (see :func:`zero_set`).
    values : dict of str to ndarray
        The sampled functions whose zero sets are the curves, ``(ny, nx)`` (or ``(3, ny, nx)``,
        one per leg), NaN where the configuration does not exist.
    fixed : dict of str to float
        The coordinates held fixed (e.g. ``{'phi': 0.3}``).
    """

    x: _Array
    y: _Array
    axes: tuple[str, str]
    curves: dict[str, list[_Array]]
    values: dict[str, _Array]
    fixed: dict[str, float] = field(default_factory=dict)

    def points(self, kind: str) -> _Array:
        """All vertices of the ``kind`` curves, ``(M, 2)``."""
        lines = self.curves[kind]
        return np.concatenate(lines) if lines else np.zeros((0, 2))

    def plot(self, ax: Any = None, **kw: Any) -> Any:
        """Draw the curves (:func:`mrkit.plot_closed_chains.draw_singularity_curves`)."""
        from ..plot_closed_chains import draw_singularity_curves

        return draw_singularity_curves(self, ax=ax, **kw)


@dataclass(frozen=True)
class Workspace:
    """A reachable region sampled on a grid.

    Attributes
    ----------
    x, y : ndarray (nx,), (ny,)
        The grid axes, named by :attr:`axes`.
    axes : tuple of str
    reachable : ndarray of bool (ny, nx)
        True where the inverse kinematics is feasible (within the given limits).
    fixed : dict of str to float
        The coordinates held fixed (the platform angle, or the Delta's height).
    """

    x: _Array
    y: _Array
    axes: tuple[str, str]
    reachable: NDArray[np.bool_]
    fixed: dict[str, float] = field(default_factory=dict)

    @property
    def area(self) -> float:
        """Estimated area: the reachable samples times the area of the grid cell about each
        (``np.gradient`` spacing; exact in the limit of a fine grid)."""
        dx, dy = np.gradient(self.x), np.gradient(self.y)
        return float((self.reachable * np.outer(dy, dx)).sum())

    def boundary(self) -> list[_Array]:
        """Polylines of the region's boundary (half-way between reachable and unreachable
        samples; accurate to a grid cell)."""
        return _contour(self.x, self.y, self.reachable.astype(np.float64), 0.5)

    def plot(self, ax: Any = None, **kw: Any) -> Any:
        """Draw the region (:func:`mrkit.plot_closed_chains.draw_workspace`)."""
        from ..plot_closed_chains import draw_workspace

        return draw_workspace(self, ax=ax, **kw)
