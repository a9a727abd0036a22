"""Plots of chapter 10 (matplotlib, imported lazily): C-space obstacle images, trees and
roadmaps of the sampling planners, grids with their paths, a planar arm in its workspace and its
animation along a path.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> from mrkit.planning import PlanarArm, rrt_connect
>>> from mrkit.planning import plot
>>> arm = PlanarArm([1.0, 1.0], [[(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)]])
>>> r = rrt_connect(arm, [0.0, -1.0], [1.2, 0.5], iterations=3000, budget=None, seed=0)
>>> ax = plot.cspace(arm, shape=(64, 64))
>>> ax = plot.tree(r, ax=ax)
>>> ax = plot.arm_path(arm, r.path)                 # the motion in the workspace
>>> anim = plot.animate_arm(arm, r.path, frames=10)
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .cspace import bounds_of, obstacle_image

__all__ = ["cspace", "tree", "path", "grid", "arm", "arm_path", "animate_arm"]


def _ax(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots()
    return ax


def cspace(
    checker: Any,
    shape: tuple[int, int] = (256, 256),
    bounds: ArrayLike | None = None,
    ax: Any = None,
) -> Any:
    """The C-space obstacle of a 2-D C-space (grey), first coordinate along x."""
    ax = _ax(ax)
    b = bounds_of(checker, bounds)
    img = obstacle_image(checker, shape, b)
    ax.imshow(
        img.T,
        origin="lower",
        extent=(b[0, 0], b[0, 1], b[1, 0], b[1, 1]),
        cmap="Greys",
        vmin=0,
        vmax=1.5,
        aspect="auto",
    )
    ax.set_xlabel(r"$\theta_1$")
    ax.set_ylabel(r"$\theta_2$")
    return ax


def tree(result: Any, ax: Any = None, dims: tuple[int, int] = (0, 1), wrapped: bool = True) -> Any:
    """A planner's tree or roadmap (edges in light blue) and its path (red), projected on
    ``dims``. Edges longer than half the plot (wrapped coordinates) are not drawn."""
    from matplotlib.collections import LineCollection

    ax = _ax(ax)
    v = np.asarray(result.vertices)[:, list(dims)]
    e = np.asarray(result.edges)
    if len(e):
        segs = v[e]
        if wrapped:
            span = np.ptp(v, axis=0) + 1e-12
            segs = segs[np.all(np.abs(segs[:, 1] - segs[:, 0]) < 0.5 * span, axis=1)]
        ax.add_collection(LineCollection(segs, colors="tab:blue", linewidths=0.5, alpha=0.6))
    ax.plot(v[:, 0], v[:, 1], ".", ms=1.5, color="tab:blue")
    if result.path is not None:
        path(result.path, ax=ax, dims=dims)
    return ax


def path(p: ArrayLike, ax: Any = None, dims: tuple[int, int] = (0, 1), **kw: Any) -> Any:
    """A path (k, n) projected on ``dims``."""
    ax = _ax(ax)
    q = np.asarray(p)[:, list(dims)]
    ax.plot(q[:, 0], q[:, 1], kw.pop("fmt", "-o"), color=kw.pop("color", "tab:red"), ms=3, **kw)
    return ax


def grid(occupancy: ArrayLike, cells: ArrayLike | None = None, ax: Any = None) -> Any:
    """A 2-D occupancy grid (row index down) and a path of cells."""
    ax = _ax(ax)
    ax.imshow(np.asarray(occupancy, bool), cmap="Greys", origin="upper")
    if cells is not None:
        c = np.asarray(cells)
        ax.plot(c[:, 1], c[:, 0], "-", color="tab:red")
    return ax


def arm(world: Any, q: ArrayLike, ax: Any = None, color: str = "tab:blue") -> Any:
    """A planar arm at ``q`` among its polygons."""
    from matplotlib.patches import Polygon

    ax = _ax(ax)
    for poly in world.polygons:
        ax.add_patch(Polygon(poly, closed=True, color="0.6"))
    pts = world.points(q)
    ax.plot(pts[:, 0], pts[:, 1], "-o", color=color, ms=3)
    r = float(np.sum(world.lengths)) * 1.05
    ax.set_xlim(-r, r)
    ax.set_ylim(-r, r)
    ax.set_aspect("equal")
    return ax


def arm_path(world: Any, p: ArrayLike, count: int = 8, ax: Any = None) -> Any:
    """The path in the workspace: ``count`` poses of the planar arm along it (lighter to
    darker) and the trace of its tip."""
    from .smoothing import resample

    ax = _ax(ax)
    q = resample(p, max(count, 2))
    tips = np.array([world.points(x)[-1] for x in resample(p, 200)])
    for i, x in enumerate(q):
        arm(world, x, ax=ax, color=str(0.8 - 0.8 * i / (len(q) - 1)))
    ax.plot(tips[:, 0], tips[:, 1], "-", color="tab:red", lw=1)
    return ax


def animate_arm(world: Any, p: ArrayLike, frames: int = 100, interval: int = 40) -> Any:
    """A ``matplotlib.animation.FuncAnimation`` of the planar arm along the path (resampled
    to ``frames`` poses by arc length)."""
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    from .smoothing import resample

    q = resample(p, frames)
    fig, ax = plt.subplots()
    arm(world, q[0], ax=ax)
    (line,) = ax.plot([], [], "-o", color="tab:red", ms=3)

    def update(i: int) -> Any:
        pts = world.points(q[i])
        line.set_data(pts[:, 0], pts[:, 1])
        return (line,)

    return FuncAnimation(fig, update, frames=len(q), interval=interval, blit=True)
