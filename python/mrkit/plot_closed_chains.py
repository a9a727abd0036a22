"""Drawings of the closed chains of :mod:`mrkit.closed_chains` (matplotlib, imported on demand).

Each function draws one configuration into new axes (2D for the planar mechanisms, 3D for the
Stewart-Gough and the Delta) or into ``ax``, and returns the figure; ``plt.show()`` is never
called. Every drawn element carries a ``gid`` (``'ground'``, ``'leg 0'``, ``'platform'``, ...)
so that the geometry can be read back, which the tests do.

Examples
--------
>>> import matplotlib; matplotlib.use("Agg")
>>> from mrkit.closed_chains import FourBar
>>> fig = FourBar(4.0, 1.0, 3.5, 3.0).plot(0.5)
>>> sorted(l.get_gid() for l in fig.axes[0].lines)
['coupler', 'ground', 'input', 'output']
>>> import matplotlib.pyplot as plt; plt.close(fig)
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from .closed_chains import Delta, FourBar, StewartGough, ThreeRPR

__all__ = [
    "draw_four_bar",
    "draw_three_rpr",
    "draw_singularity_curves",
    "draw_stewart_gough",
    "draw_delta",
]


def _axes(ax: Any, three_d: bool, figsize: tuple[float, float]) -> Any:
    if ax is not None:
        if three_d and getattr(ax, "name", None) != "3d":
            raise ValueError("ax: expected 3D axes (fig.add_subplot(projection='3d'))")
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize)
    return fig.add_subplot(projection="3d") if three_d else fig.add_subplot()


def _line(ax: Any, pts: Any, gid: str, **kw: Any) -> None:
    p = np.asarray(pts, dtype=np.float64)
    (ln,) = ax.plot(*p.T, **kw)
    ln.set_gid(gid)


def _equal_3d(ax: Any, pts: np.ndarray) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-9) * 1.1
    ax.set_xlim(c[0] - r, c[0] + r)
    ax.set_ylim(c[1] - r, c[1] + r)
    ax.set_zlim(c[2] - r, c[2] + r)
    ax.set_box_aspect((1, 1, 1))


def draw_four_bar(
    fb: FourBar,
    theta: float,
    branch: int = 0,
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
) -> Any:
    """The four-bar at input angle ``theta`` on ``branch``: ground, input, coupler, output."""
    s = fb.fk(float(theta))
    if not s.reachable:
        raise ValueError(f"theta: the loop cannot be closed at theta = {theta}")
    g, a, b, _ = fb.lengths
    A = a * np.array([np.cos(theta), np.sin(theta)])
    B = A + b * np.array([np.cos(s.theta_coupler[branch]), np.sin(s.theta_coupler[branch])])
    ax = _axes(ax, False, figsize)
    _line(ax, [[0, 0], [g, 0]], "ground", color="0.4", lw=3)
    _line(ax, [[0, 0], A], "input", color="tab:red", lw=2, marker="o")
    _line(ax, [A, B], "coupler", color="tab:blue", lw=2, marker="o")
    _line(ax, [[g, 0], B], "output", color="tab:green", lw=2, marker="o")
    ax.set_aspect("equal")
    return ax.figure


def draw_three_rpr(
    m: ThreeRPR, pose: Any, ax: Any = None, figsize: tuple[float, float] = (5, 4)
) -> Any:
    """The 3xRPR at ``pose`` = (phi, x, y): the three legs and the platform triangle."""
    phi, x, y = np.asarray(pose, dtype=np.float64)
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    P = np.array([x, y]) + m.platform_points @ R.T
    ax = _axes(ax, False, figsize)
    _line(ax, np.vstack([m.base_points, m.base_points[:1]]), "base", color="0.6", ls=":")
    for i in range(3):
        _line(ax, [m.base_points[i], P[i]], f"leg {i}", color="tab:red", lw=2, marker="o")
    _line(ax, np.vstack([P, P[:1]]), "platform", color="tab:blue", lw=2)
    ax.set_aspect("equal")
    return ax.figure


def draw_singularity_curves(
    m: ThreeRPR, phi: float, x: Any, y: Any, ax: Any = None, figsize: tuple[float, float] = (5, 4)
) -> Any:
    """The actuator-singularity curves of a 3xRPR at platform angle ``phi``: the zero contour
    of ``det J^-1`` over the grid ``x`` by ``y`` (gid ``'singular'``), with the base points."""
    x, y = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
    D = m.singularity_map(phi, x, y)
    ax = _axes(ax, False, figsize)
    cs = ax.contour(x, y, D, levels=[0.0], colors="tab:red")
    cs.set_gid("singular")
    _line(ax, m.base_points, "base", color="0.3", ls="none", marker="s")
    ax.set_aspect("equal")
    ax.set_title(f"actuator singularities at phi = {phi:.3g} rad")
    return ax.figure


def draw_stewart_gough(
    sg: StewartGough, T: Any, ax: Any = None, figsize: tuple[float, float] = (6, 6)
) -> Any:
    """The Stewart-Gough platform at pose ``T``: base and platform polygons and six legs."""
    T = np.asarray(T, dtype=np.float64)
    a = sg.base_anchors
    b = sg.platform_anchors @ T[:3, :3].T + T[:3, 3]
    ax = _axes(ax, True, figsize)
    _line(ax, np.vstack([a, a[:1]]), "base", color="0.4", lw=2)
    _line(ax, np.vstack([b, b[:1]]), "platform", color="tab:blue", lw=2)
    for i in range(6):
        _line(ax, [a[i], b[i]], f"leg {i}", color="tab:red", lw=2, marker="o", ms=3)
    _equal_3d(ax, np.vstack([a, b]))
    return ax.figure


def draw_delta(d: Delta, theta: Any, ax: Any = None, figsize: tuple[float, float] = (6, 6)) -> Any:
    """The Delta at motor angles ``theta`` (the lower FK solution): upper arms, forearms and the
    platform triangle."""
    th = np.asarray(theta, dtype=np.float64)
    sols = d.fk(th)
    if len(sols) == 0:
        raise ValueError("theta: the loops cannot be closed at these motor angles")
    p = sols[0]
    R, r, _, _ = d.dimensions
    e = np.array([[np.cos(t), np.sin(t), 0.0] for t in 2 * np.pi / 3 * np.arange(3)])
    E = d.elbows(th)
    ax = _axes(ax, True, figsize)
    _line(ax, np.vstack([R * e, R * e[:1]]), "base", color="0.4", lw=2)
    plat = p + r * e
    _line(ax, np.vstack([plat, plat[:1]]), "platform", color="tab:blue", lw=2)
    for i in range(3):
        _line(ax, [R * e[i], E[i]], f"upper arm {i}", color="tab:red", lw=3, marker="o", ms=3)
        _line(ax, [E[i], plat[i]], f"forearm {i}", color="tab:orange", lw=2)
    _equal_3d(ax, np.vstack([R * e, E, plat]))
    return ax.figure
