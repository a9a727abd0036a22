"""Drawings and animations of the closed chains of :mod:`mrkit.closed_chains` (matplotlib,
imported on demand).

Each ``draw_*`` function draws one configuration into new axes (2D for the planar mechanisms,
3D for the Stewart-Gough and the Delta) or into ``ax``, and returns the figure; ``plt.show()``
is never called. Every drawn element carries a ``gid`` (``'ground'``, ``'leg 0'``,
``'platform'``, ...) so that the geometry can be read back, which the tests do. A
configuration is first turned into its geometry, a dict from gid to the points of one
polyline (``*_geometry``); drawings plot it and each ``animate_*`` function computes it for
every frame up front (so an unreachable frame raises before anything is drawn), fixes the axis
limits to hold all frames, and returns a ``matplotlib.animation.FuncAnimation`` that moves the
same lines (``anim.save(path, writer='pillow')`` or ``anim.to_jshtml()`` render it).

:func:`draw_singularity_curves` draws a :class:`~mrkit.closed_chains.SingularityCurves`
(gid ``'singular actuator'``, ``'singular end_effector'``, ...) and :func:`draw_workspace` a
:class:`~mrkit.closed_chains.Workspace` (gid ``'workspace'``).

Examples
--------
>>> import matplotlib; matplotlib.use("Agg")
>>> import numpy as np
>>> from mrkit.closed_chains import FourBar
>>> fig = FourBar(4.0, 1.0, 3.5, 3.0).plot(0.5)
>>> sorted(l.get_gid() for l in fig.axes[0].lines)
['coupler', 'ground', 'input', 'output']
>>> anim = FourBar(4.0, 1.0, 3.5, 3.0).animate(np.linspace(0, 2 * np.pi, 12))
>>> len(anim.to_jshtml()) > 1000
True
>>> import matplotlib.pyplot as plt; plt.close("all")
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import InfeasibleError, InvalidInputError

if TYPE_CHECKING:
    from .closed_chains import (
        Delta,
        FourBar,
        SingularityCurves,
        StewartGough,
        ThreeRPR,
        ThreeRRR,
        Workspace,
    )

__all__ = [
    "four_bar_geometry",
    "three_rpr_geometry",
    "three_rrr_geometry",
    "stewart_gough_geometry",
    "delta_geometry",
    "draw_four_bar",
    "draw_three_rpr",
    "draw_three_rrr",
    "draw_stewart_gough",
    "draw_delta",
    "draw_singularity_curves",
    "draw_workspace",
    "animate_four_bar",
    "animate_three_rpr",
    "animate_three_rrr",
    "animate_stewart_gough",
    "animate_delta",
]

Geometry = dict[str, np.ndarray]

#: Line styles by gid prefix.
_STYLE: dict[str, dict[str, Any]] = {
    "ground": dict(color="0.4", lw=3),
    "base": dict(color="0.5", lw=2, ls=":"),
    "input": dict(color="tab:red", lw=2, marker="o"),
    "coupler": dict(color="tab:blue", lw=2, marker="o"),
    "output": dict(color="tab:green", lw=2, marker="o"),
    "leg": dict(color="tab:red", lw=2, marker="o", ms=3),
    "proximal": dict(color="tab:red", lw=3, marker="o", ms=3),
    "distal": dict(color="tab:orange", lw=2, marker="o", ms=3),
    "upper arm": dict(color="tab:red", lw=3, marker="o", ms=3),
    "forearm": dict(color="tab:orange", lw=2),
    "platform": dict(color="tab:blue", lw=2),
}


def _style(gid: str) -> dict[str, Any]:
    for k, v in _STYLE.items():
        if gid.startswith(k):
            return v
    return {}


def _axes(ax: Any, three_d: bool, figsize: tuple[float, float]) -> Any:
    if ax is not None:
        if three_d and getattr(ax, "name", None) != "3d":
            raise InvalidInputError("ax: expected 3D axes (fig.add_subplot(projection='3d'))")
        return ax
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=figsize)
    return fig.add_subplot(projection="3d") if three_d else fig.add_subplot()


def _rot2(phi: float) -> np.ndarray:
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def _closed(p: np.ndarray) -> np.ndarray:
    return np.vstack([p, p[:1]])


# ---------------------------------------------------------------- geometry of one configuration


def four_bar_geometry(fb: FourBar, theta: float, branch: int = 0) -> Geometry:
    """Ground, input, coupler and output polylines at input angle ``theta`` on ``branch``."""
    if branch not in (0, 1):
        raise InvalidInputError(f"branch: expected 0 or 1, got {branch!r}")
    theta = float(theta)
    s = fb.fk(theta)
    if not s.reachable:
        raise InfeasibleError(f"theta: the loop cannot be closed at theta = {theta}")
    g, a, b, _ = fb.lengths
    A = a * np.array([np.cos(theta), np.sin(theta)])
    t3 = s.theta_coupler[branch]
    B = A + b * np.array([np.cos(t3), np.sin(t3)])
    return {
        "ground": np.array([[0.0, 0.0], [g, 0.0]]),
        "input": np.array([[0.0, 0.0], A]),
        "coupler": np.array([A, B]),
        "output": np.array([[g, 0.0], B]),
    }


def three_rpr_geometry(m: ThreeRPR, pose: Any) -> Geometry:
    """Base triangle, the three legs and the platform triangle at ``pose`` = (phi, x, y)."""
    phi, x, y = np.asarray(pose, dtype=np.float64)
    P = np.array([x, y]) + m.platform_points @ _rot2(phi).T
    out: Geometry = {"base": _closed(m.base_points)}
    for i in range(3):
        out[f"leg {i}"] = np.array([m.base_points[i], P[i]])
    out["platform"] = _closed(P)
    return out


def three_rrr_geometry(m: ThreeRRR, pose: Any, branches: Any = (0, 0, 0)) -> Geometry:
    """Base triangle, proximal and distal links and the platform at ``pose`` = (phi, x, y),
    the elbows on ``branches`` (ValueError when a leg cannot reach)."""
    pose = np.asarray(pose, dtype=np.float64)
    E = m.elbows(m.ik(pose, branches))
    P = pose[1:] + m.platform_points @ _rot2(pose[0]).T
    out: Geometry = {"base": _closed(m.base_points)}
    for i in range(3):
        out[f"proximal {i}"] = np.array([m.base_points[i], E[i]])
        out[f"distal {i}"] = np.array([E[i], P[i]])
    out["platform"] = _closed(P)
    return out


def stewart_gough_geometry(sg: StewartGough, T: Any) -> Geometry:
    """Base and platform hexagons and the six legs at pose ``T``."""
    T = np.asarray(T, dtype=np.float64)
    a = sg.base_anchors
    b = sg.platform_anchors @ T[:3, :3].T + T[:3, 3]
    out: Geometry = {"base": _closed(a), "platform": _closed(b)}
    for i in range(6):
        out[f"leg {i}"] = np.array([a[i], b[i]])
    return out


def delta_geometry(d: Delta, theta: Any) -> Geometry:
    """Base and platform triangles, upper arms and forearms at motor angles ``theta`` (the
    lower FK solution)."""
    th = np.asarray(theta, dtype=np.float64)
    sols = d.fk(th)
    if len(sols) == 0:
        raise InfeasibleError("theta: the loops cannot be closed at these motor angles")
    R, r, _, _ = d.dimensions
    e = np.array([[np.cos(t), np.sin(t), 0.0] for t in 2 * np.pi / 3 * np.arange(3)])
    E = d.elbows(th)
    plat = sols[0] + r * e
    out: Geometry = {"base": _closed(R * e), "platform": _closed(plat)}
    for i in range(3):
        out[f"upper arm {i}"] = np.array([R * e[i], E[i]])
        out[f"forearm {i}"] = np.array([E[i], plat[i]])
    return out


# ---------------------------------------------------------------- drawing


def _plot(ax: Any, geo: Geometry) -> dict[str, Any]:
    lines = {}
    for gid, p in geo.items():
        (ln,) = ax.plot(*np.asarray(p).T, **_style(gid))
        ln.set_gid(gid)
        lines[gid] = ln
    return lines


def _limits(ax: Any, pts: np.ndarray, three_d: bool) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    if three_d:
        c, r = (lo + hi) / 2, max((hi - lo).max() / 2, 1e-9) * 1.1
        ax.set_xlim(c[0] - r, c[0] + r)
        ax.set_ylim(c[1] - r, c[1] + r)
        ax.set_zlim(c[2] - r, c[2] + r)
        ax.set_box_aspect((1, 1, 1))
    else:
        pad = 0.05 * max((hi - lo).max(), 1e-9)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")


def _draw(geo: Geometry, three_d: bool, ax: Any, figsize: tuple[float, float]) -> Any:
    ax = _axes(ax, three_d, figsize)
    _plot(ax, geo)
    _limits(ax, np.vstack(list(geo.values())), three_d)
    return ax.figure


def draw_four_bar(
    fb: FourBar,
    theta: float,
    branch: int = 0,
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
) -> Any:
    """The four-bar at input angle ``theta`` on ``branch``: ground, input, coupler, output."""
    return _draw(four_bar_geometry(fb, theta, branch), False, ax, figsize)


def draw_three_rpr(
    m: ThreeRPR, pose: Any, ax: Any = None, figsize: tuple[float, float] = (5, 4)
) -> Any:
    """The 3xRPR at ``pose`` = (phi, x, y): the three legs and the platform triangle."""
    return _draw(three_rpr_geometry(m, pose), False, ax, figsize)


def draw_three_rrr(
    m: ThreeRRR,
    pose: Any,
    branches: Any = (0, 0, 0),
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
) -> Any:
    """The 3xRRR at ``pose`` with the elbows on ``branches``."""
    return _draw(three_rrr_geometry(m, pose, branches), False, ax, figsize)


def draw_stewart_gough(
    sg: StewartGough, T: Any, ax: Any = None, figsize: tuple[float, float] = (6, 6)
) -> Any:
    """The Stewart-Gough platform at pose ``T``: base and platform polygons and six legs."""
    return _draw(stewart_gough_geometry(sg, T), True, ax, figsize)


def draw_delta(d: Delta, theta: Any, ax: Any = None, figsize: tuple[float, float] = (6, 6)) -> Any:
    """The Delta at motor angles ``theta`` (the lower FK solution): upper arms, forearms and the
    platform triangle."""
    return _draw(delta_geometry(d, theta), True, ax, figsize)


_KIND_COLOR = {"actuator": "tab:red", "end_effector": "tab:purple", "configuration": "0.2"}


def draw_singularity_curves(
    curves: SingularityCurves, ax: Any = None, figsize: tuple[float, float] = (5, 4)
) -> Any:
    """Draw every kind of curve of a :class:`~mrkit.closed_chains.SingularityCurves` (one line
    per polyline, gid ``'singular <kind>'``, ``'configuration'`` for the four-bar's
    configuration-space curve), labelled once per kind."""
    ax = _axes(ax, False, figsize)
    for kind, lines in curves.curves.items():
        gid = kind if kind == "configuration" else f"singular {kind}"
        for j, p in enumerate(lines):
            (ln,) = ax.plot(
                p[:, 0],
                p[:, 1],
                color=_KIND_COLOR.get(kind, "k"),
                lw=1.5,
                label=kind.replace("_", "-") if j == 0 else None,
            )
            ln.set_gid(gid)
    ax.set_xlim(curves.x[0], curves.x[-1])
    ax.set_ylim(curves.y[0], curves.y[-1])
    ax.set_xlabel(curves.axes[0])
    ax.set_ylabel(curves.axes[1])
    if curves.axes == ("x", "y"):
        ax.set_aspect("equal")
    if any(curves.curves.values()):
        ax.legend(loc="best", fontsize="small")
    fixed = ", ".join(f"{k} = {v:.3g}" for k, v in curves.fixed.items())
    ax.set_title("singularities" + (f" at {fixed}" if fixed else ""))
    return ax.figure


def draw_workspace(
    ws: Workspace, ax: Any = None, figsize: tuple[float, float] = (5, 4), color: str = "tab:blue"
) -> Any:
    """Fill the reachable samples of a :class:`~mrkit.closed_chains.Workspace` (gid
    ``'workspace'``) and outline its boundary (gid ``'workspace boundary'``)."""
    ax = _axes(ax, False, figsize)
    cs = ax.contourf(
        ws.x, ws.y, ws.reachable.astype(float), levels=[0.5, 1.5], colors=[color], alpha=0.3
    )
    cs.set_gid("workspace")
    for p in ws.boundary():
        (ln,) = ax.plot(p[:, 0], p[:, 1], color=color, lw=1)
        ln.set_gid("workspace boundary")
    ax.set_xlim(ws.x[0], ws.x[-1])
    ax.set_ylim(ws.y[0], ws.y[-1])
    ax.set_aspect("equal")
    ax.set_xlabel(ws.axes[0])
    ax.set_ylabel(ws.axes[1])
    fixed = ", ".join(f"{k} = {v:.3g}" for k, v in ws.fixed.items())
    ax.set_title(f"reachable workspace at {fixed}, area {ws.area:.3g}")
    return ax.figure


# ---------------------------------------------------------------- animation


def _animate(
    frames: list[Geometry], three_d: bool, ax: Any, figsize: tuple[float, float], interval: float
) -> Any:
    from matplotlib.animation import FuncAnimation

    if not frames:
        raise InvalidInputError("path: expected at least one configuration")
    ax = _axes(ax, three_d, figsize)
    lines = _plot(ax, frames[0])
    _limits(ax, np.vstack([p for g in frames for p in g.values()]), three_d)

    def update(k: int) -> list[Any]:
        for gid, p in frames[k].items():
            if three_d:
                lines[gid].set_data_3d(p[:, 0], p[:, 1], p[:, 2])
            else:
                lines[gid].set_data(p[:, 0], p[:, 1])
        return list(lines.values())

    anim = FuncAnimation(ax.figure, update, frames=len(frames), interval=interval, blit=False)
    anim.frame_geometry = frames  # type: ignore[attr-defined]
    return anim


def _rows(path: Any, width: tuple[int, ...], name: str) -> np.ndarray:
    p = np.asarray(path, dtype=np.float64)
    if p.ndim != 1 + len(width) or p.shape[1:] != width:
        raise InvalidInputError(
            f"{name}: expected (frames, {', '.join(map(str, width))}), got {p.shape}"
        )
    return p


def animate_four_bar(
    fb: FourBar,
    theta: Any,
    branch: int = 0,
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
    interval: float = 50,
) -> Any:
    """Animate the four-bar along the input angles ``theta`` (frames,) on ``branch``.

    Returns the ``FuncAnimation`` (its ``frame_geometry`` holds every frame's polylines);
    ValueError when some input angle cannot close the loop."""
    th = np.asarray(theta, dtype=np.float64)
    if th.ndim != 1:
        raise InvalidInputError(f"theta: expected (frames,) input angles, got {th.shape}")
    return _animate([four_bar_geometry(fb, t, branch) for t in th], False, ax, figsize, interval)


def animate_three_rpr(
    m: ThreeRPR,
    poses: Any,
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
    interval: float = 50,
) -> Any:
    """Animate the 3xRPR along the poses ``(frames, 3)`` = (phi, x, y)."""
    p = _rows(poses, (3,), "poses")
    return _animate([three_rpr_geometry(m, q) for q in p], False, ax, figsize, interval)


def animate_three_rrr(
    m: ThreeRRR,
    poses: Any,
    branches: Any = (0, 0, 0),
    ax: Any = None,
    figsize: tuple[float, float] = (5, 4),
    interval: float = 50,
) -> Any:
    """Animate the 3xRRR along the poses ``(frames, 3)`` with the elbows on ``branches``."""
    p = _rows(poses, (3,), "poses")
    return _animate([three_rrr_geometry(m, q, branches) for q in p], False, ax, figsize, interval)


def animate_stewart_gough(
    sg: StewartGough,
    T: Any,
    ax: Any = None,
    figsize: tuple[float, float] = (6, 6),
    interval: float = 50,
) -> Any:
    """Animate the Stewart-Gough platform along the poses ``(frames, 4, 4)``."""
    p = _rows(T, (4, 4), "T")
    return _animate([stewart_gough_geometry(sg, t) for t in p], True, ax, figsize, interval)


def animate_delta(
    d: Delta,
    theta: Any,
    ax: Any = None,
    figsize: tuple[float, float] = (6, 6),
    interval: float = 50,
) -> Any:
    """Animate the Delta along the motor angles ``(frames, 3)``."""
    p = _rows(theta, (3,), "theta")
    return _animate([delta_geometry(d, t) for t in p], True, ax, figsize, interval)
