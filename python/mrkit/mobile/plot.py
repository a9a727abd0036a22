"""Drawings for chapter 13 (matplotlib, imported only here): a wheeled base seen from above, a
Dubins / Reeds-Shepp path, and a GIF of a base following a chassis trajectory."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError

__all__ = ["animate_base", "plot_base", "plot_car_path"]


def _axes(ax: Any) -> Any:
    if ax is None:
        import matplotlib.pyplot as plt

        _, ax = plt.subplots(figsize=(5, 5))
    return ax


def plot_base(base: _core.WheeledBase, q: ArrayLike = (0.0, 0.0, 0.0), ax: Any = None) -> Any:
    """Top view of ``base`` at the chassis configuration ``q = (phi, x, y)``: the chassis outline
    around the wheels, each wheel as a rectangle along its driving direction ``beta_i`` (2 r long),
    short lines across it along its free-sliding direction ``beta_i + gamma_i + pi/2`` (the
    rollers' sliding direction), and the chassis frame axes x_b (red) and y_b (green).

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import mrkit.mobile as mob
    >>> from mrkit.mobile.plot import plot_base
    >>> ax = plot_base(mob.youbot_base(), (0.3, 1.0, 0.5))
    >>> len(ax.patches)                                  # chassis + 4 wheels
    5
    """
    from matplotlib.patches import Polygon

    ax = _axes(ax)
    phi, x0, y0 = (float(v) for v in np.asarray(q, float))
    c, s = np.cos(phi), np.sin(phi)
    Rm = np.array([[c, -s], [s, c]])

    def world(p: np.ndarray) -> np.ndarray:
        return np.asarray(np.asarray(p) @ Rm.T + [x0, y0], dtype=float)

    wheels = base.wheels
    r_max = float(wheels[:, 4].max())
    pts = wheels[:, :2]
    lo, hi = pts.min(axis=0) - 1.2 * r_max, pts.max(axis=0) + 1.2 * r_max
    if base.kind == "diff_drive":
        lo[0], hi[0] = -2 * r_max, 2 * r_max
    box = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
    ax.add_patch(Polygon(world(box), closed=True, fill=False, edgecolor="0.3", lw=1.5))
    for wx, wy, beta, gamma, r in wheels:
        d = np.array([np.cos(beta), np.sin(beta)])
        n = np.array([-d[1], d[0]])
        half_w = 0.35 * r
        corners = np.array([[wx, wy]]) + np.array(
            [r * d + half_w * n, -r * d + half_w * n, -r * d - half_w * n, r * d - half_w * n]
        )
        ax.add_patch(Polygon(world(corners), closed=True, facecolor="0.75", edgecolor="k", lw=1))
        f = np.array([np.cos(beta + gamma + np.pi / 2), np.sin(beta + gamma + np.pi / 2)])
        for a in np.linspace(-0.6, 0.6, 4):
            centre = np.array([wx, wy]) + a * r * d
            seg = world(np.array([centre - 0.8 * half_w * f, centre + 0.8 * half_w * f]))
            ax.plot(seg[:, 0], seg[:, 1], color="k", lw=0.8)
    L = 0.5 * float(np.max(hi - lo))
    for axis, colour in ((np.array([1.0, 0]), "r"), (np.array([0, 1.0]), "g")):
        e = world(np.array([[0, 0], 0.5 * L * axis]))
        ax.annotate("", e[1], e[0], arrowprops={"arrowstyle": "->", "color": colour})
    ax.set_aspect("equal")
    ax.autoscale_view()
    return ax


def plot_car_path(path: _core.CarPath, step: float | None = None, ax: Any = None) -> Any:
    """Plot a Dubins or Reeds-Shepp path in the plane: forward segments solid, reverse segments
    dashed, the start and goal headings as arrows, the word and length in the title.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import mrkit.mobile as mob
    >>> from mrkit.mobile.plot import plot_car_path
    >>> ax = plot_car_path(mob.reeds_shepp([0, 0, 0], [0.5, -1, 1], 0.5))
    >>> ax.get_title().split()[0], sum(1 for line in ax.lines if line.get_linestyle() == "--") > 0
    ('LSRL', True)
    """
    ax = _axes(ax)
    step = step if step is not None else max(path.length / 400, 1e-3)
    q0 = np.asarray(path.q0, float)
    start = q0
    total = 0.0
    for turn, length in path.segments:
        if length == 0:
            continue
        seg = _segment_samples(start, turn, length, path.radius, step)
        ax.plot(seg[:, 1], seg[:, 2], "-" if length > 0 else "--", color="C0")
        start = seg[-1]
        total += abs(length)
    for q, colour in ((q0, "g"), (np.asarray(path.q1, float), "r")):
        a = 0.3 * max(path.radius, 0.2 * max(total, 1e-9))
        ax.arrow(
            q[1],
            q[2],
            a * np.cos(q[0]),
            a * np.sin(q[0]),
            color=colour,
            width=0.02 * a,
            length_includes_head=True,
        )
    ax.set_title(f"{path.word} path, length {path.length:.3f} m (dashed: reverse)")
    ax.set_aspect("equal")
    ax.autoscale_view()
    return ax


def _segment_samples(
    q: np.ndarray, turn: str, length: float, rho: float, step: float
) -> np.ndarray:
    s = np.append(np.arange(0.0, abs(length), step), abs(length)) * np.sign(length)
    phi, x, y = q
    if turn == "S":
        return np.column_stack([np.full(s.shape, phi), x + s * np.cos(phi), y + s * np.sin(phi)])
    side = 1.0 if turn == "L" else -1.0
    a = phi + side * s / rho
    return np.column_stack(
        [a, x + side * rho * (np.sin(a) - np.sin(phi)), y - side * rho * (np.cos(a) - np.cos(phi))]
    )


def animate_base(
    base: _core.WheeledBase,
    q_traj: ArrayLike,
    path: str | Path,
    fps: float = 20.0,
    *,
    dpi: float = 80.0,
    figsize: tuple[float, float] = (5.0, 5.0),
) -> Path:
    """Save a GIF of ``base`` following the chassis configurations ``q_traj`` (N, 3) (e.g. a
    ``CarPath.sample`` or the first three columns of a youBot run), with the trace of {b}'s origin.

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import tempfile, pathlib, mrkit.mobile as mob
    >>> from mrkit.mobile.plot import animate_base
    >>> q = mob.reeds_shepp([0, 0, 0], [1.0, 1, 0.5], 0.5).sample(0.2)
    >>> out = animate_base(mob.diff_drive(0.05, 0.15), q, pathlib.Path(tempfile.mkdtemp()) / "a.gif")
    >>> out.stat().st_size > 0
    True
    """
    from matplotlib import animation
    from matplotlib.figure import Figure

    traj = np.asarray(q_traj, dtype=float)
    if traj.ndim != 2 or traj.shape[1] != 3 or traj.shape[0] == 0 or not np.isfinite(traj).all():
        raise InvalidInputError(
            f"q_traj: expected (N, 3) finite configurations (phi, x, y), got {traj.shape}"
        )
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps: expected a positive number, got {fps}")
    out = Path(path)
    if out.suffix.lower() != ".gif":
        raise InvalidInputError(f"path: expected a .gif file name, got {str(path)!r}")
    wheels = base.wheels
    size = float(np.abs(wheels[:, :2]).max() + 2 * wheels[:, 4].max())
    lo, hi = traj[:, 1:].min(axis=0) - 1.5 * size, traj[:, 1:].max(axis=0) + 1.5 * size
    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_subplot()

    def frame(k: int) -> list[Any]:
        ax.clear()
        ax.plot(traj[: k + 1, 1], traj[: k + 1, 2], color="C1", lw=1)
        plot_base(base, traj[k], ax)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        return []

    anim = animation.FuncAnimation(fig, frame, frames=traj.shape[0], blit=False)
    anim.save(out, writer=animation.PillowWriter(fps=fps))  # type: ignore[arg-type]
    return out
