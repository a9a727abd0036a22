"""Stick-and-cylinder drawings of open chains (book chapter 4) and trajectory animations.

The drawing is the book's: revolute joints are cylinders along their axes, prismatic joints are
boxes along their directions, links are sticks joining consecutive joints and the end-effector,
and the space frame {s} and the end-effector frame {b} are drawn as red/green/blue x/y/z axes.

Where a joint is drawn (a screw axis is a line, the joint is a point on it) is decided once, at
the home configuration, and the point is then carried by the links (see :func:`chain_geometry`);
for an all-revolute chain this is the point of the *current* axis
``S_i(theta) = Ad_{e^[S1 theta1] ... e^[S_{i-1} theta_{i-1}]} S_i`` closest to the previous joint.

matplotlib is imported only when something is drawn. Nothing here calls ``plt.show()``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._optional import require
from .errors import InvalidInputError

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.figure import Figure

    from .chain import OpenChain

__all__ = ["ChainGeometry", "chain_geometry", "draw_chain", "animate"]

_Array = NDArray[np.float64]

# Relative tolerance (times the robot's size) under which two drawn points count as coincident:
# the joints then overlap exactly, and the later one is moved along its axis (rule 3 below).
_COINCIDENT = 1e-6
# Default sizes, as fractions of the robot's extent L (the largest distance between two of
# {s}'s origin, the drawn joints and {b}'s origin at home): chunky enough to read at a glance,
# as in the book's figures, small enough not to swallow short links.
_CYL_LENGTH = 0.12
_CYL_RADIUS = 0.04
_FRAME_LENGTH = 0.16


@dataclass(frozen=True)
class ChainGeometry:
    """What :func:`draw_chain` draws, at one configuration (all in {s}).

    Attributes
    ----------
    joint_points : ndarray (n, 3)
        Centre of joint i's cylinder (revolute) or box (prismatic: the sleeve, fixed to link i-1).
    joint_axes : ndarray (n, 3)
        Unit direction of joint i at this configuration: the omega (revolute) or v (prismatic)
        part of the current screw axis ``S_i(theta)``, i.e. of column i of the space Jacobian.
    joint_types : list of str
        ``"revolute"`` or ``"prismatic"``.
    link_points : ndarray (k, 3)
        The stick polyline: {s}'s origin, each joint (a prismatic joint adds the end of its
        sliding rod, ``joint_points[i] + theta_i * joint_axes[i]``) and {b}'s origin.
    T_sb : ndarray (4, 4)
        The end-effector frame, ``chain.fk(theta)``.
    scale : float
        The robot's extent L at home, which sets the cylinder and frame sizes.
    """

    joint_points: _Array
    joint_axes: _Array
    joint_types: list[str]
    link_points: _Array
    T_sb: _Array
    scale: float


def _home_placement(chain: OpenChain) -> tuple[_Array, _Array, float]:
    """Joint points and directions at home, and the extent L.

    1. Revolute joint i: the point of its axis closest to the previous joint's point ({s}'s
       origin for joint 1).
    2. Prismatic joint i (a direction, not a line): the midpoint between the previous and the
       next joint point (or {b}'s origin); the next joint is placed relative to the previous one.
    3. A revolute joint whose point coincides with the previous joint's, or joint 1 at {s}'s
       origin (an axis through the previous joint, e.g. joints 3, 5, 7 of the KUKA iiwa, or
       joint 1 of most arms) moves along its axis halfway to the point of its axis closest to
       the next joint (or {b}'s origin), so the two do not overlap.
    """
    S = np.asarray(chain.Slist, dtype=float)
    kinds = list(chain.joint_types)
    n = S.shape[1]
    home_ee = np.asarray(chain.M, dtype=float)[:3, 3]
    dirs = np.zeros((n, 3))
    on_axis = np.zeros((n, 3))
    first = np.zeros((n, 3))
    prev = np.zeros(3)
    for i in range(n):
        w, v = S[:3, i], S[3:, i]
        if kinds[i] == "prismatic":
            dirs[i] = v / np.linalg.norm(v)
            first[i] = prev
            continue
        nw = np.linalg.norm(w)
        w = w / nw
        dirs[i] = w
        on_axis[i] = np.cross(w, v) / nw  # the axis point closest to {s}'s origin (helical too)
        q = on_axis[i]
        first[i] = q + w * np.dot(prev - q, w)
        prev = first[i]
    pts = np.vstack([np.zeros((1, 3)), first, home_ee[None]])
    L = float(max(np.linalg.norm(pts[:, None] - pts[None], axis=-1).max(), 0.0))
    if not np.isfinite(L) or L <= 0.0:
        L = 1.0
    tol = _COINCIDENT * L
    placed = first.copy()
    for i in range(n):
        nxt = first[i + 1] if i + 1 < n else home_ee
        before = first[i - 1] if i > 0 else np.zeros(3)
        if kinds[i] == "prismatic":
            placed[i] = 0.5 * (before + nxt)
        elif np.linalg.norm(first[i] - before) < tol:
            w = dirs[i]
            target = first[i] + w * np.dot(nxt - first[i], w)
            if np.linalg.norm(target - first[i]) > tol:
                placed[i] = 0.5 * (first[i] + target)
    return placed, dirs, L


def _theta_array(chain: OpenChain, theta: ArrayLike | None) -> _Array:
    n = chain.dof
    if theta is None:
        return np.zeros(n)
    th = np.asarray(theta, dtype=float)
    if th.shape != (n,):
        raise InvalidInputError(f"theta: expected ({n},) joint values, got {th.shape}")
    if not np.all(np.isfinite(th)):
        raise InvalidInputError("theta: expected finite joint values")
    return th


def _geometry_batch(chain: OpenChain, thetas: _Array) -> list[ChainGeometry]:
    """Geometries for a (N, n) batch of configurations (one Rust call for all the frames)."""
    placed, dirs, L = _home_placement(chain)
    kinds = list(chain.joint_types)
    n = chain.dof
    home = np.asarray(chain.link_frames(np.zeros(n)))  # (n+1, 4, 4)
    frames = np.asarray(chain.link_frames(thetas)).reshape((-1, n + 1, 4, 4))
    # Link frame i moves as T_i(theta) = E_i(theta) T_i(0) with E_i = e^[S1 th1]...e^[Si thi],
    # so E_i(theta) = T_i(theta) T_i(0)^-1 (E_0 = I).
    home_inv = np.linalg.inv(home[:n])
    out = []
    for th, fr in zip(thetas, frames):
        E = np.empty((n + 1, 4, 4))
        E[0] = np.eye(4)
        E[1:] = fr[:n] @ home_inv
        jp = np.einsum("kij,kj->ki", E[:n, :3, :3], placed) + E[:n, :3, 3]
        ja = np.einsum("kij,kj->ki", E[:n, :3, :3], dirs)
        link = [np.zeros(3)]
        for i in range(n):
            link.append(jp[i])
            if kinds[i] == "prismatic":
                link.append(jp[i] + th[i] * ja[i])
        link.append(fr[n, :3, 3])
        out.append(
            ChainGeometry(
                joint_points=jp,
                joint_axes=ja,
                joint_types=kinds,
                link_points=np.array(link),
                T_sb=fr[n].copy(),
                scale=L,
            )
        )
    return out


def chain_geometry(chain: OpenChain, theta: ArrayLike | None = None) -> ChainGeometry:
    """Where the joints, links and frames of ``chain`` are drawn at ``theta`` (default: home).

    Joint i's direction is that of its current screw axis
    ``S_i(theta) = Ad_{e^[S1 theta1] ... e^[S_{i-1} theta_{i-1}]} S_i`` (column i of the space
    Jacobian, eq. 5.11). Its point is chosen at home (rules below) and carried along by joints
    1..i-1, so it stays on the current axis and fixed to its link: for a revolute chain it is
    the current axis's point closest to the previous joint.

    Home placement: a revolute joint sits at the point of its axis closest to the previous joint
    ({s}'s origin for joint 1); if that coincides with the previous joint (an axis through it, as
    in the KUKA iiwa), it moves halfway towards the next joint along its axis. A prismatic joint
    (a direction, not a line) sits midway between the previous and the next joint.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> from mrkit.plot import chain_geometry
    >>> M = np.eye(4); M[0, 3] = 2.0
    >>> c = mrkit.OpenChain.from_axes(M, [[0, 0, 1], [0, 0, 1]], [[0, 0, 0], [1, 0, 0]])
    >>> g = chain_geometry(c, [np.pi / 2, 0.0])
    >>> np.round(g.joint_points, 12) + 0.0
    array([[0., 0., 0.],
           [0., 1., 0.]])
    >>> np.round(g.link_points[-1], 12) + 0.0   # {b}'s origin: fk(theta)[:3, 3]
    array([0., 2., 0.])
    """
    return _geometry_batch(chain, _theta_array(chain, theta)[None])[0]


# ---- drawing primitives (numpy only; matplotlib is touched in draw_chain) ----


def _perp_basis(a: _Array) -> tuple[_Array, _Array]:
    """Two unit vectors completing the unit vector ``a`` to a right-handed orthonormal basis."""
    helper = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    u = np.cross(a, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(a, u)


_LIGHT = np.array([0.35, -0.55, 0.75]) / np.linalg.norm([0.35, -0.55, 0.75])


def _shade(rgb: _Array, normals: _Array) -> _Array:
    k = 0.5 + 0.5 * np.clip(normals @ _LIGHT, 0.0, 1.0)
    return np.clip(rgb[None, :] * k[:, None], 0.0, 1.0)


def _cylinder_faces(c: _Array, a: _Array, length: float, radius: float, m: int = 24):
    u, w = _perp_basis(a)
    ang = np.linspace(0.0, 2 * np.pi, m, endpoint=False)
    ring = np.cos(ang)[:, None] * u + np.sin(ang)[:, None] * w  # (m, 3) radial directions
    bottom = c - 0.5 * length * a + radius * ring
    top = c + 0.5 * length * a + radius * ring
    faces = [[bottom[k], bottom[(k + 1) % m], top[(k + 1) % m], top[k]] for k in range(m)]
    mid = 0.5 * (ang + np.roll(ang, -1) + np.where(np.arange(m) == m - 1, 2 * np.pi, 0.0))
    normals = [np.cos(t) * u + np.sin(t) * w for t in mid]
    # caps as fans of quads (centre and three consecutive ring points), so that every face has
    # four vertices: ragged face lists become masked arrays inside mplot3d
    for cap, sign in ((bottom, -1.0), (top, 1.0)):
        centre = c + sign * 0.5 * length * a
        for k in range(0, m, 2):
            quad = [centre, cap[k], cap[(k + 1) % m], cap[(k + 2) % m]]
            faces.append(quad if sign > 0 else quad[::-1])
            normals.append(sign * a)
    return faces, np.array(normals)


def _box_faces(c: _Array, a: _Array, length: float, half: float):
    u, w = _perp_basis(a)
    corners = {}
    for sa in (-1, 1):
        for su in (-1, 1):
            for sw in (-1, 1):
                corners[sa, su, sw] = c + sa * 0.5 * length * a + su * half * u + sw * half * w
    faces, normals = [], []
    for axis, vec in ((0, a), (1, u), (2, w)):
        for s in (-1, 1):
            quad = []
            for p, q in ((-1, -1), (-1, 1), (1, 1), (1, -1)):
                key = [p, q]
                key.insert(axis, s)
                quad.append(corners[tuple(key)])  # type: ignore[index]
            faces.append(quad)
            normals.append(s * vec)
    return faces, np.array(normals)


def _box_limits(points: _Array, pad: float) -> tuple[tuple[float, float], ...]:
    """Padded bounds of ``points``, each side at least a third of the longest (a flat robot
    keeps some depth)."""
    lo, hi = points.min(axis=0) - pad, points.max(axis=0) + pad
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    half = np.maximum(half, half.max() / 3.0)
    return tuple((float(m - h), float(m + h)) for m, h in zip(mid, half))


def _labels_for(chain: OpenChain, labels: Any) -> list[str] | None:
    if labels is None or labels is False:
        return None
    n = chain.dof
    if labels is True:
        names = list(chain.joint_names)
        return [
            f"J{i + 1}" if (not nm or nm == f"joint{i + 1}") else nm for i, nm in enumerate(names)
        ]
    out = [str(s) for s in labels]
    if len(out) != n:
        raise InvalidInputError(f"labels: expected {n} joint labels, got {len(out)}")
    return out


def _draw_frame(ax: Any, T: _Array, length: float, name: str, lw: float) -> None:
    o = T[:3, 3]
    for k, (axis, color) in enumerate(zip("xyz", ("#d62728", "#2ca02c", "#1f4fd6"))):
        e = o + length * T[:3, k]
        ax.plot(*zip(o, e), color=color, lw=lw, solid_capstyle="round", gid=f"frame {name} {axis}")
    ax.text(
        *(o - 0.18 * length * (T[:3, 0] + T[:3, 1] + T[:3, 2])),
        f"{{{name}}}",
        fontsize=10,
        ha="center",
        va="center",
        gid=f"frame {name} label",
        zorder=1e4,
    )


def _draw_geometry(
    ax: Any,
    g: ChainGeometry,
    *,
    joint_size: float,
    joint_color: Any,
    prismatic_color: Any,
    link_color: Any,
    link_width: float,
    frame_length: float | None,
    show_frames: bool,
    axis_lines: bool,
    labels: list[str] | None,
    ee_name: str,
) -> None:
    from matplotlib.colors import to_rgb
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # type: ignore[import-untyped]

    L = g.scale
    length, radius = _CYL_LENGTH * L * joint_size, _CYL_RADIUS * L * joint_size
    lp = g.link_points
    for k in range(len(lp) - 1):
        ax.plot(
            *zip(lp[k], lp[k + 1]),
            color=link_color,
            lw=link_width,
            solid_capstyle="round",
            gid=f"link {k}",
        )
    jc, pc = np.array(to_rgb(joint_color)), np.array(to_rgb(prismatic_color))
    for i, (c, a, kind) in enumerate(zip(g.joint_points, g.joint_axes, g.joint_types)):
        if kind == "prismatic":
            faces, normals = _box_faces(c, a, 1.6 * length, 1.1 * radius)
            color = pc
        else:
            faces, normals = _cylinder_faces(c, a, length, radius)
            color = jc
        poly = Poly3DCollection(faces, facecolors=_shade(color, normals), edgecolors="none")
        poly.set_gid(f"joint {i + 1}")
        ax.add_collection3d(poly, autolim=False)  # the limits are set below
        if axis_lines:
            h = 0.9 * length if kind != "prismatic" else 1.1 * length
            ax.plot(
                *zip(c - h * a, c + h * a),
                color="0.35",
                lw=0.8,
                ls=(0, (4, 3)),
                gid=f"axis {i + 1}",
            )
        if labels is not None:
            off = c + 2.2 * radius * _perp_basis(a)[1] + 0.7 * length * a
            ax.text(
                *off,
                labels[i],
                fontsize=8,
                color="0.05",
                gid=f"label {i + 1}",
                zorder=1e4,
                bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="0.6", lw=0.5, alpha=0.8),
            )
    if show_frames:
        fl = _FRAME_LENGTH * L if frame_length is None else float(frame_length)
        _draw_frame(ax, np.eye(4), fl, "s", 2.2)
        _draw_frame(ax, g.T_sb, fl, ee_name, 2.2)


def _setup_axes(
    ax: Any, limits: Any, elev: float, azim: float, title: str | None, show_grid: bool, zoom: float
) -> None:
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_zlim(*limits[2])
    # equal aspect ratio: the box's sides are proportional to the data ranges
    ax.set_box_aspect(tuple(float(hi - lo) for lo, hi in limits), zoom=zoom)
    ax.view_init(elev=elev, azim=azim)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    if not show_grid:
        ax.set_axis_off()
    if title:
        ax.set_title(title)


def _extent_points(g: ChainGeometry) -> _Array:
    return np.vstack([g.link_points, g.joint_points, np.zeros((1, 3))])


def draw_chain(
    chain: OpenChain,
    theta: ArrayLike | None = None,
    ax: Any = None,
    *,
    joint_size: float = 1.0,
    joint_color: Any = "#8fa8c8",
    prismatic_color: Any = "#d9a441",
    link_color: Any = "0.2",
    link_width: float = 4.0,
    frame_length: float | None = None,
    show_frames: bool = True,
    axis_lines: bool = True,
    labels: bool | Sequence[str] | None = False,
    ee_name: str = "b",
    limits: Any = None,
    elev: float = 22.0,
    azim: float = -58.0,
    figsize: tuple[float, float] = (7.0, 5.6),
    title: str | None = None,
    show_grid: bool = True,
    zoom: float = 1.0,
) -> Figure:
    """Draw the stick-and-cylinder model of ``chain`` at ``theta`` (default: home).

    Revolute joints are cylinders along their current axes, prismatic joints boxes along their
    directions (the sleeve on link i-1; the stick through it is the sliding rod), links are
    sticks from {s}'s origin through the joints to {b}'s origin, and {s} and {b} are drawn as
    red/green/blue x/y/z axes. Placement: :func:`chain_geometry`. Sizes scale with the robot's
    extent L at home (cylinders ``0.11 L`` long, frames ``0.16 L``), so any unit works.

    Parameters
    ----------
    chain : OpenChain
    theta : (n,) array, optional
        The configuration (default: zeros, the home configuration).
    ax : mpl_toolkits.mplot3d.Axes3D, optional
        Draw into these 3D axes (its figure is returned); default: a new pyplot figure.
    joint_size : float
        Multiplies the default cylinder and box size.
    joint_color, prismatic_color, link_color : matplotlib colours
    link_width : float
        Stick line width (points).
    frame_length : float, optional
        Length of the frame axes in the chain's units (default ``0.16 L``).
    show_frames, axis_lines : bool
        Draw {s} and {b}; draw each joint's axis as a dashed centre line.
    labels : bool or sequence of str
        ``True`` labels the joints J1..Jn (or by their names when the chain has custom names);
        a sequence gives the n labels.
    ee_name : str
        Name of the end-effector frame ("b").
    limits : ((xmin, xmax), (ymin, ymax), (zmin, zmax)), optional
        Axis limits (default: a box around the robot). The box's sides are proportional to
        the limits, so the aspect ratio is always equal.
    elev, azim : float
        The camera (degrees), as in ``Axes3D.view_init``.
    figsize, title, show_grid, zoom
        Figure size (inches) for a new figure, axes title, whether to keep the 3D panes and
        ticks, and the magnification of the 3D box in its axes.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn into (``plt.show()`` is never called).

    Examples
    --------
    >>> import numpy as np, matplotlib, mrkit
    >>> matplotlib.use("Agg")
    >>> M = np.eye(4); M[0, 3] = 2.0
    >>> c = mrkit.OpenChain.from_axes(M, [[0, 0, 1], [0, 0, 1]], [[0, 0, 0], [1, 0, 0]])
    >>> fig = c.plot([0.3, -0.6], labels=True)
    >>> sorted(a.get_gid() for a in fig.axes[0].collections)
    ['joint 1', 'joint 2']
    >>> import matplotlib.pyplot as plt; plt.close(fig)
    """
    require("matplotlib", "drawing a chain")
    g = chain_geometry(chain, theta)
    names = _labels_for(chain, labels)
    if ax is None:
        import matplotlib.pyplot as plt

        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    elif getattr(ax, "name", None) != "3d":
        raise InvalidInputError("ax: expected 3D axes (fig.add_subplot(projection='3d'))")
    if limits is None:
        pad = max(_CYL_LENGTH * joint_size, _FRAME_LENGTH if show_frames else 0.0) * g.scale
        limits = _box_limits(_extent_points(g), pad)
    _draw_geometry(
        ax,
        g,
        joint_size=joint_size,
        joint_color=joint_color,
        prismatic_color=prismatic_color,
        link_color=link_color,
        link_width=link_width,
        frame_length=frame_length,
        show_frames=show_frames,
        axis_lines=axis_lines,
        labels=names,
        ee_name=ee_name,
    )
    _setup_axes(ax, limits, elev, azim, title, show_grid, zoom)
    return ax.figure


def animate(
    chain: OpenChain,
    theta_traj: ArrayLike,
    path: str | os.PathLike[str],
    fps: float = 20.0,
    *,
    dpi: float = 80.0,
    figsize: tuple[float, float] = (6.0, 6.0),
    trace: bool = True,
    trace_color: Any = "#e377c2",
    **options: Any,
) -> Path:
    """Save an animation of ``chain`` following ``theta_traj`` to ``path`` (GIF or MP4).

    Every frame is :func:`draw_chain` at one row of ``theta_traj``, with fixed axis limits (a box
    around the whole motion) and fixed sizes. ``.gif`` uses matplotlib's ``PillowWriter`` (pillow
    comes with matplotlib); ``.mp4`` uses ``FFMpegWriter`` and needs the ``ffmpeg`` program
    (a ``RuntimeError`` says so when it is missing). Pillow merges consecutive identical frames
    of a GIF into one longer frame.

    Parameters
    ----------
    chain : OpenChain
    theta_traj : (N, n) array
        One configuration per frame (e.g. from ``mrkit.trajectory``).
    path : str or path-like
        Output file; the suffix (``.gif`` or ``.mp4``) picks the format.
    fps : float
        Frames per second.
    dpi, figsize : float, (float, float)
        Pixel size of the frames is ``figsize * dpi``.
    trace : bool
        Draw the path of {b}'s origin up to the current frame.
    **options
        Passed to :func:`draw_chain` (``labels``, ``elev``, ``azim``, ``joint_size``, ...).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    animation = require("matplotlib.animation", "mrkit.plot.animate")
    from matplotlib.figure import Figure

    n = chain.dof
    traj = np.asarray(theta_traj, dtype=float)
    if traj.ndim != 2 or traj.shape[1] != n or traj.shape[0] == 0:
        raise InvalidInputError(
            f"theta_traj: expected (N, {n}) configurations, one per frame, got {traj.shape}"
        )
    if not np.all(np.isfinite(traj)):
        raise InvalidInputError("theta_traj: expected finite joint values")
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidInputError(f"fps: expected a positive number, got {fps}")
    out = Path(path)
    suffix = out.suffix.lower()
    writer: Any
    if suffix == ".gif":
        writer = animation.PillowWriter(fps=fps)  # type: ignore[arg-type]
    elif suffix == ".mp4":
        if not animation.writers.is_available("ffmpeg"):
            raise RuntimeError(
                "animate: writing MP4 needs the ffmpeg program, which was not found "
                "(matplotlib rcParams['animation.ffmpeg_path'] = "
                f"{__import__('matplotlib').rcParams['animation.ffmpeg_path']!r}); "
                "install ffmpeg or save a .gif instead"
            )
        writer = animation.FFMpegWriter(fps=fps)  # type: ignore[arg-type]
    else:
        raise InvalidInputError(f"path: expected a .gif or .mp4 file name, got {str(path)!r}")

    geoms = _geometry_batch(chain, traj)
    show_frames = options.get("show_frames", True)
    joint_size = options.get("joint_size", 1.0)
    L = geoms[0].scale
    pad = max(_CYL_LENGTH * joint_size, _FRAME_LENGTH if show_frames else 0.0) * L
    limits = options.pop("limits", None)
    if limits is None:
        limits = _box_limits(np.vstack([_extent_points(g) for g in geoms]), pad)
    for key in ("ax", "figsize"):
        if key in options:
            raise TypeError(f"animate: {key!r} is not an option here")
    ee = np.array([g.T_sb[:3, 3] for g in geoms])

    fig = Figure(figsize=figsize, dpi=dpi)
    ax = fig.add_subplot(projection="3d")
    with writer.saving(fig, os.fspath(out), dpi):
        for k in range(len(traj)):
            ax.cla()
            draw_chain(chain, traj[k], ax=ax, limits=limits, **options)
            if trace and k > 0:
                ax.plot(*ee[: k + 1].T, color=trace_color, lw=1.5, gid="trace")
            writer.grab_frame()
    return out
