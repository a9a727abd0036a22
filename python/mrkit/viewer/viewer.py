"""``Viewer``: an open chain in an interactive 3D scene served to the browser (viser).

The server listens on 127.0.0.1 (nothing on other interfaces unless ``host`` says so) on a port
the operating system picks, so two viewers never collide; the URL is printed. It stops at
interpreter exit, on :meth:`Viewer.close` or at the end of a ``with`` block.
"""

from __future__ import annotations

import atexit
import contextlib
import io
import os
import sys
import threading
import time
import warnings
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args
from .._optional import require
from ..errors import InvalidInputError
from ..plot import _extent_points, chain_geometry
from .playback import Clock, Track
from .scene_math import (
    quaternion,
    spread_labels,
    twist_arrows,
    wrench_arrows,
)
from .sticks import StickModel

if TYPE_CHECKING:  # pragma: no cover
    from ..chain import OpenChain

__all__ = ["Viewer", "show"]

_Array = NDArray[np.float64]

SPACE_FRAME = "{s}"
BODY_FRAME = "{b}"
ELLIPSOID_COLORS = {"manipulability": (90, 170, 90), "force": (200, 110, 60)}
ANGULAR_COLOR, LINEAR_COLOR = (200, 60, 200), (230, 150, 20)
_FRAME_LENGTH = 0.16  # times the robot's extent L, as in mrkit.plot


class Viewer:
    """An interactive 3D view of ``chain`` in the browser.

    Parameters
    ----------
    chain : OpenChain
        The robot. Drawn with ``meshes`` when given (see :meth:`from_urdf`), otherwise as the
        book's stick-and-cylinder model.
    theta : (n,) array, optional
        The configuration shown first (default: home).
    host : str
        The interface to listen on; ``"127.0.0.1"`` (this machine only) unless asked.
    port : int
        ``0`` (default): a free port chosen by the operating system.
    meshes : mrkit.viewer.meshes.MeshModel factory, optional
        Used by :meth:`from_urdf`.
    frames, screw_axes, labels : bool
        The overlays shown at start (each can be switched in the page and from Python):
        {s} and {b}, the joints' current screw axes, the joint labels.
    title : str, optional
        The control panel's title.
    environment_map : bool
        Light with an environment map (image-based lighting: the nicest shading, but tens of
        seconds to set up in a browser without a GPU); default a hemisphere light.
    shadows : bool
        The default lights cast shadows.
    grid : bool
        The floor grid (4 L wide, L the robot's size; cells of L / 10).
    verbose : bool
        Print the URL.

    Attributes
    ----------
    url : str
        ``http://host:port/``.
    theta : ndarray
        The configuration shown; assigning it moves the robot (and the sliders).

    Examples
    --------
    >>> import mrkit
    >>> from mrkit.viewer import Viewer
    >>> with Viewer(mrkit.robots.ur5(), verbose=False) as v:   # doctest: +SKIP
    ...     v.theta = [0, -1.57, 0, 0, 1.57, 0]
    ...     v.show_ellipsoid("manipulability")
    """

    def __init__(
        self,
        chain: OpenChain,
        theta: ArrayLike | None = None,
        *,
        host: str = "127.0.0.1",
        port: int = 0,
        meshes: Any = None,
        frames: bool = True,
        screw_axes: bool = False,
        labels: bool = False,
        title: str | None = None,
        environment_map: bool = False,
        shadows: bool = True,
        grid: bool = True,
        verbose: bool = True,
    ) -> None:
        from ..chain import OpenChain

        if not isinstance(chain, OpenChain):
            raise TypeError(f"chain: expected an mrkit.OpenChain, got {type(chain).__name__}")
        viser = require("viser", "mrkit.viewer")
        self.chain = chain
        n = chain.dof
        self._theta = np.zeros(n)
        self._L = float(chain_geometry(chain).scale)  # the robot's size L (as mrkit.plot)
        self._lock = threading.RLock()
        self._syncing = False
        self._closed = False
        port = _args.count("port", port, maximum=65535)
        with contextlib.redirect_stdout(io.StringIO()):  # viser's own banner: the URL is ours
            self._server = viser.ViserServer(host=host, port=port, verbose=False)
        self.host = host
        self.port = int(self._server.get_port())
        self.url = f"http://{'127.0.0.1' if host in ('0.0.0.0', '') else host}:{self.port}/"
        atexit.register(self.close)
        self.clock = Clock(self._on_time)
        try:
            scene = self._server.scene
            self._scene = scene
            scene.world_axes.visible = False
            self._server.gui.configure_theme(show_share_button=False, show_logo=False)
            if title:
                self._server.gui.set_panel_label(title)
            self._camera_home()
            self._lights(
                _args.boolean("environment_map", environment_map), _args.boolean("shadows", shadows)
            )
            self.grid = scene.add_grid(
                "/world/grid",
                width=4 * self._L,
                height=4 * self._L,
                cell_size=self._L / 10,
                section_size=self._L / 2,
                visible=_args.boolean("grid", grid),
            )
            self.robot = scene.add_frame("/robot", show_axes=False)
            self.model = meshes(self) if meshes is not None else StickModel(scene, chain, "/robot")
            self.missing_meshes: tuple[str, ...] = getattr(self.model, "missing", ())
            fl = _FRAME_LENGTH * self._L
            fr = 0.06 * fl
            self._frame_s = scene.add_frame("/robot/frames/s", axes_length=fl, axes_radius=fr)
            self._frame_b = scene.add_frame("/robot/frames/b", axes_length=fl, axes_radius=fr)
            self._frame_labels = [
                scene.add_label("/robot/frames/s_label", SPACE_FRAME, anchor="bottom-left"),
                scene.add_label("/robot/frames/b_label", BODY_FRAME, anchor="bottom-left"),
            ]
            self._link_frames = [
                scene.add_frame(
                    f"/robot/frames/link_{i}", axes_length=0.6 * fl, axes_radius=0.6 * fr
                )
                for i in range(n)
            ]
            self._screws = scene.add_line_segments(
                "/robot/screws",
                points=np.zeros((max(n, 1), 2, 3)),
                colors=(20, 20, 220),
                thickness=2.0,
                thickness_units="screen",
            )
            self._joint_labels = [
                scene.add_label(f"/robot/labels/joint_{i + 1}", name, anchor="bottom-left")
                for i, name in enumerate(chain.joint_names)
            ]
            self._ellipsoid: dict[str, Any] = {}
            self._arrows: dict[str, tuple[str, _Array, str, float]] = {}
            self._arrow_nodes: dict[str, Any] = {}
            self._tracks: dict[str, Track] = {}
            self._build_gui(frames, screw_axes, labels)
            self.set_frames(space=frames, body=frames, links=False)
            self.set_screw_axes(screw_axes)
            self.set_labels(labels)
            self.theta = np.zeros(n) if theta is None else theta
        except BaseException:
            self.close()  # a bad argument or a bad URDF mesh leaves no server behind
            raise
        if verbose:
            print(f"mrkit viewer: {self.url}", flush=True)
        if self.missing_meshes:
            warnings.warn(
                "mesh files not found (drawn without them): " + ", ".join(self.missing_meshes),
                UserWarning,
                stacklevel=2,
            )

    # ---- construction helpers ----

    @classmethod
    def from_urdf(
        cls,
        path: str | os.PathLike[str],
        base_link: str | None = None,
        tip_link: str | None = None,
        *,
        package_dirs: Sequence[str | os.PathLike[str]] = (),
        theta: ArrayLike | None = None,
        **options: Any,
    ) -> Viewer:
        """The chain of a URDF file drawn with its visual meshes and their colours.

        Meshes (STL, OBJ, DAE: anything trimesh reads) are found relative to the file or, for
        ``package://pkg/...``, in ``package_dirs`` (each a directory holding ``pkg`` or the
        package itself). A mesh file that cannot be found or read is left out, the rest is
        drawn, and a ``UserWarning`` names the file (also in :attr:`missing_meshes`).
        """
        from ..chain import OpenChain
        from .meshes import MeshModel

        chain = OpenChain.from_urdf(path, base_link, tip_link)

        def make(v: Viewer) -> MeshModel:
            return MeshModel(v._scene, chain, path, "/robot", package_dirs=package_dirs)

        return cls(chain, theta, meshes=make, **options)

    def _lights(self, environment_map: bool, shadows: bool) -> None:
        scene = self._scene
        scene.configure_default_lights(True, cast_shadow=shadows)
        if not environment_map:
            # Image-based lighting costs tens of seconds of set-up in a browser without a GPU
            # (software WebGL); a sky/ground hemisphere light shades nearly as well.
            scene.configure_environment_map(None)
            scene.add_light_hemisphere(
                "/world/sky", sky_color=(255, 255, 255), ground_color=(110, 110, 120), intensity=2.2
            )

    def _camera_home(self) -> None:
        L = self._L
        cam = self._server.initial_camera
        P = _extent_points(chain_geometry(self.chain))
        c = 0.5 * (P.min(0) + P.max(0))
        cam.position = tuple(c + np.array([1.0, -1.25, 0.75]) * L)
        cam.look_at = tuple(c)
        cam.fov = np.deg2rad(50.0)
        cam.near, cam.far = 1e-3 * L, 100.0 * L  # robots in millimetres too
        cam.up = (0.0, 0.0, 1.0)

    # ---- the page's controls ----

    def _build_gui(self, frames: bool, screws: bool, labels: bool) -> None:
        gui = self._server.gui
        chain = self.chain
        self._sliders = []
        with gui.add_folder("Joints"):
            for i, (name, kind, (lo, hi)) in enumerate(
                zip(chain.joint_names, chain.joint_types, chain.joint_limits)
            ):
                span = np.pi if kind == "revolute" else self._L
                lo = float(lo) if np.isfinite(lo) else -span
                hi = float(hi) if np.isfinite(hi) else span
                unit = "rad" if kind == "revolute" else "m"
                s = gui.add_slider(
                    f"{name} ({unit})",
                    min=lo,
                    max=hi,
                    step=(hi - lo) / 1000,
                    initial_value=min(max(0.0, lo), hi),
                )
                s.on_update(lambda _e, i=i, s=s: self._slider_moved(i, s.value))
                self._sliders.append(s)
            self._pose_text = gui.add_markdown("")
        with gui.add_folder("Show"):
            cb_frames = gui.add_checkbox("frames {s}, {b}", initial_value=frames)
            cb_links = gui.add_checkbox("link frames", initial_value=False)
            cb_screws = gui.add_checkbox("screw axes", initial_value=screws)
            cb_labels = gui.add_checkbox("joint labels", initial_value=labels)
            ell = gui.add_dropdown(
                "ellipsoid", ("none", "manipulability", "force"), initial_value="none"
            )
            part = gui.add_dropdown(
                "ellipsoid of", ("position", "linear", "angular"), initial_value="position"
            )
        self._controls = dict(
            frames=cb_frames,
            links=cb_links,
            screws=cb_screws,
            labels=cb_labels,
            ellipsoid=ell,
            part=part,
        )

        def by_user(action: Callable[[], object]) -> Callable[[Any], None]:
            def handler(_e: Any) -> None:
                if not self._syncing:  # not a change from Python being shown
                    action()

            return handler

        cb_frames.on_update(
            by_user(lambda: self.set_frames(space=cb_frames.value, body=cb_frames.value))
        )
        cb_links.on_update(by_user(lambda: self.set_frames(links=cb_links.value)))
        cb_screws.on_update(by_user(lambda: self.set_screw_axes(cb_screws.value)))
        cb_labels.on_update(by_user(lambda: self.set_labels(cb_labels.value)))

        def ellipsoid_changed(_e: Any) -> None:
            if self._syncing:
                return
            kind, of = ell.value, part.value  # hide_ellipsoids() shows "none" in the page
            self.hide_ellipsoids()
            if kind != "none":
                self.show_ellipsoid(kind, part=of)

        ell.on_update(ellipsoid_changed)
        part.on_update(ellipsoid_changed)
        self._playback_gui: dict[str, Any] = {}

    def _reflect(self, control: str, value: Any) -> None:
        """Show a change made from Python in the page's control (without acting on it again)."""
        h = getattr(self, "_controls", {}).get(control)
        if h is None:
            return
        self._syncing = True
        try:
            h.value = value
        finally:
            self._syncing = False

    def _slider_moved(self, i: int, value: float) -> None:
        if self._syncing:
            return
        th = self._theta.copy()
        th[i] = value
        self.set_pose(th)

    # ---- the pose ----

    @property
    def theta(self) -> _Array:
        return self._theta.copy()

    @theta.setter
    def theta(self, theta: ArrayLike) -> None:
        self.set_pose(theta)

    @property
    def T_sb(self) -> _Array:
        """The end-effector pose at :attr:`theta` (in the robot's base frame {s})."""
        return np.asarray(self.chain.fk(self._theta))

    def set_pose(self, theta: ArrayLike) -> None:
        """Show the robot at ``theta`` (n,): the model, the overlays, the sliders and the
        end-effector pose readout follow."""
        th = _args.vector("theta", theta, self.chain.dof)
        with self._lock:
            if self._closed:
                return
            self._theta = th.copy()
            with self._server.atomic():
                self.model.update(th)
                self._update_overlays()
            self._syncing = True
            try:
                for s, v in zip(self._sliders, th):
                    s.value = float(min(max(v, s.min), s.max))
            finally:
                self._syncing = False
            T = self.T_sb
            shown = np.round(T[:3], 4) + 0.0  # no "-0.0000"
            rows = "\n".join(" ".join(f"{x:8.4f}" for x in r) for r in shown)
            self._pose_text.content = f"**T_sb** (end effector in {{s}}):\n```\n{rows}\n```"

    def _update_overlays(self) -> None:
        chain, th = self.chain, self._theta
        frames = np.asarray(chain.link_frames(th))
        T = frames[-1]
        self._frame_b.position, self._frame_b.wxyz = T[:3, 3], quaternion(T[:3, :3])
        fl = _FRAME_LENGTH * self._L
        self._frame_labels[1].position = T[:3, 3] + 0.3 * fl * T[:3, 2]
        self._frame_labels[0].position = np.array([0.0, 0.0, -0.15 * fl])
        for h, F in zip(self._link_frames, frames[:-1]):
            h.position, h.wxyz = F[:3, 3], quaternion(F[:3, :3])
        g = chain_geometry(chain, th)
        half = 0.35 * self._L
        segs = np.stack(
            [g.joint_points - half * g.joint_axes, g.joint_points + half * g.joint_axes], 1
        )
        if len(segs):
            self._screws.points = segs
        anchors = spread_labels(g.joint_points + 0.06 * self._L, 0.07 * self._L)
        for h, p in zip(self._joint_labels, anchors):
            h.position = p
        for kind, (node, part, frame, scale) in list(self._ellipsoid.items()):
            self._place_ellipsoid(kind, node, part, frame, scale)
        for name in list(self._arrows):
            self._place_arrow(name)

    # ---- overlays ----

    def set_frames(
        self, *, space: bool | None = None, body: bool | None = None, links: bool | None = None
    ) -> None:
        """Show or hide {s}, {b} and the link frames (None: leave as is)."""
        if space is not None:
            self._frame_s.visible = self._frame_labels[0].visible = bool(space)
        if body is not None:
            self._frame_b.visible = self._frame_labels[1].visible = bool(body)
        if links is not None:
            for h in self._link_frames:
                h.visible = bool(links)
            self._reflect("links", bool(links))
        self._reflect("frames", bool(self._frame_s.visible or self._frame_b.visible))

    def set_screw_axes(self, visible: bool = True) -> None:
        """Show the joints' current screw axes ``S_i(theta)`` (columns of the space Jacobian)
        as lines through the joints."""
        self._screws.visible = bool(visible) and self.chain.dof > 0
        self._reflect("screws", bool(visible))

    def set_labels(self, visible: bool = True) -> None:
        """Show the joint names next to the joints (moved apart where they would overlap)."""
        for h in self._joint_labels:
            h.visible = bool(visible)
        self._reflect("labels", bool(visible))

    def show_ellipsoid(
        self,
        kind: str = "manipulability",
        *,
        part: str = "position",
        frame: str = "space",
        scale: float | None = None,
    ) -> None:
        """Draw the manipulability or force ellipsoid (section 5.4) at the end effector.

        ``part`` and ``frame`` are those of :meth:`mrkit.OpenChain.manipulability_ellipsoid`.
        Semi-axes are drawn times ``scale`` (default: the longest one at the current pose is
        drawn 0.3 times the robot's size, kept as the pose changes so the shape can be
        compared). At a singularity a force ellipsoid's infinite axis hides it.
        """
        kind = _args.choice("kind", kind, ("manipulability", "force"))
        part = _args.choice("part", part, ("position", "linear", "angular"))
        frame = _args.choice("frame", frame, ("space", "body"))
        e = self._ellipsoid_of(kind, part, frame)
        if scale is None:
            finite = e.semi_axes[np.isfinite(e.semi_axes)]
            big = float(finite.max()) if finite.size else 0.0
            scale = 0.3 * self._L / big if big > 0 else 1.0
        scale = _args.positive("scale", scale)
        node = self._scene.add_icosphere(
            f"/robot/ellipsoid/{kind}",
            radius=1.0,
            color=ELLIPSOID_COLORS[kind],
            opacity=0.45,
            subdivisions=3,
        )
        self._ellipsoid[kind] = (node, part, frame, scale)
        self._place_ellipsoid(kind, node, part, frame, scale)
        self._reflect("ellipsoid", kind)
        self._reflect("part", part)

    def _ellipsoid_of(self, kind: str, part: str, frame: str) -> Any:
        f = self.chain.force_ellipsoid if kind == "force" else self.chain.manipulability_ellipsoid
        return f(self._theta, frame=frame, part=part)

    def _place_ellipsoid(self, kind: str, node: Any, part: str, frame: str, scale: float) -> None:
        e = self._ellipsoid_of(kind, part, frame)
        D = np.array(e.directions, dtype=float)
        if frame == "body":  # body-Jacobian ellipsoids are expressed in {b}
            D = self.T_sb[:3, :3] @ D
        if np.linalg.det(D) < 0:
            D[:, 2] *= -1
        a = np.asarray(e.semi_axes, dtype=float) * scale
        node.visible = bool(np.all(np.isfinite(a)))
        if node.visible:
            node.position = self.T_sb[:3, 3]
            node.wxyz = quaternion(D)
            node.scale = tuple(float(max(x, 1e-4 * self._L)) for x in a)

    def hide_ellipsoids(self) -> None:
        for node, *_ in self._ellipsoid.values():
            node.remove()
        self._ellipsoid.clear()
        self._reflect("ellipsoid", "none")

    def show_twist(
        self, V: ArrayLike, frame: str = "space", scale: float = 1.0, name: str = "twist"
    ) -> None:
        """Draw the twist ``V = (omega, v)`` (given in {s} or {b}) at the end effector: the
        angular velocity (magenta) and the velocity of {b}'s origin (orange), times ``scale``
        (scene units per unit of the twist). It follows the end effector as the pose changes."""
        self._set_arrow(name, "twist", V, frame, scale)

    def show_wrench(
        self, F: ArrayLike, frame: str = "space", scale: float = 1.0, name: str = "wrench"
    ) -> None:
        """Draw the wrench ``F = (m, f)`` (given in {s} or {b}) at the end effector: the moment
        about {b}'s origin (magenta) and the force (orange), times ``scale``."""
        self._set_arrow(name, "wrench", F, frame, scale)

    def _set_arrow(self, name: str, kind: str, x: ArrayLike, frame: str, scale: float) -> None:
        vec = _args.vector(kind, x, 6)
        frame = _args.choice("frame", frame, ("space", "body"))
        self._arrows[name] = (kind, vec, frame, _args.positive("scale", scale))
        self._place_arrow(name)

    def _place_arrow(self, name: str) -> None:
        kind, vec, frame, scale = self._arrows[name]
        T = self.T_sb
        to = twist_arrows if kind == "twist" else wrench_arrows
        ang, lin = to(vec, T, frame)
        p = T[:3, 3]
        pts = np.array([[p, p + scale * ang], [p, p + scale * lin]])
        keep = np.linalg.norm(pts[:, 1] - pts[:, 0], axis=1) > 1e-12
        old = self._arrow_nodes.pop(name, None)
        if old is not None:
            old.remove()
        if keep.any():
            colors = np.array([ANGULAR_COLOR, LINEAR_COLOR], dtype=np.uint8)[keep]
            r = 0.008 * self._L
            self._arrow_nodes[name] = self._scene.add_arrows(
                f"/robot/arrows/{name}",
                points=pts[keep],
                colors=colors,
                shaft_radius=r,
                head_radius=2.5 * r,
                head_length=6 * r,
            )

    def remove_arrow(self, name: str) -> None:
        self._arrows.pop(name, None)
        node = self._arrow_nodes.pop(name, None)
        if node is not None:
            node.remove()

    def add_label(self, name: str, text: str, position: ArrayLike) -> Any:
        """A text label at ``position`` in {s} (the robot's base frame)."""
        p = _args.vector("position", position, 3)
        return self._scene.add_label(
            f"/robot/user_labels/{name}", str(text), position=p, anchor="bottom-left"
        )

    def add_path(self, name: str, points: ArrayLike, color: Sequence[int] = (220, 40, 40)) -> Any:
        """A polyline through ``points`` (k, 3) in {s}: a planned end-effector path, a tree's
        branch, a measured trace."""
        P = _args.array("points", points)
        if P.ndim != 2 or P.shape[1] != 3 or len(P) < 2:
            raise InvalidInputError(f"points: expected (k, 3) with k >= 2, got {P.shape}")
        return self.add_segments(name, np.stack([P[:-1], P[1:]], 1), color)

    def add_segments(
        self, name: str, segments: ArrayLike, color: Sequence[int] = (120, 120, 120)
    ) -> Any:
        """Line segments (k, 2, 3) in {s}: the edges of a search tree or a roadmap."""
        S = _args.array("segments", segments)
        if S.ndim != 3 or S.shape[1:] != (2, 3):
            raise InvalidInputError(f"segments: expected (k, 2, 3), got {S.shape}")
        return self._scene.add_line_segments(
            f"/robot/paths/{name}",
            points=S,
            colors=tuple(int(c) for c in color),
            thickness=2.0,
            thickness_units="screen",
        )

    def add_box(
        self,
        name: str,
        size: ArrayLike,
        T: ArrayLike | None = None,
        color: Sequence[int] = (180, 60, 60),
        opacity: float = 0.6,
    ) -> Any:
        """An obstacle: a box of side lengths ``size`` (3,) posed by ``T`` (4, 4) in {s}."""
        d = _args.vector("size", size, 3)
        P = np.eye(4) if T is None else _args.matrix("T", T, (4, 4))
        return self._scene.add_box(
            f"/robot/obstacles/{name}",
            color=tuple(int(c) for c in color),
            dimensions=d,
            position=P[:3, 3],
            wxyz=quaternion(P[:3, :3]),
            opacity=opacity,
        )

    def add_sphere(
        self,
        name: str,
        radius: float,
        center: ArrayLike,
        color: Sequence[int] = (180, 60, 60),
        opacity: float = 0.6,
    ) -> Any:
        """An obstacle: a sphere in {s}."""
        return self._scene.add_icosphere(
            f"/robot/obstacles/{name}",
            radius=_args.positive("radius", radius),
            color=tuple(int(c) for c in color),
            position=_args.vector("center", center, 3),
            opacity=opacity,
        )

    # ---- playback ----

    def play(
        self,
        theta: ArrayLike,
        times: ArrayLike | None = None,
        *,
        dt: float | None = None,
        speed: float = 1.0,
        loop: bool = True,
        start: bool = True,
    ) -> None:
        """Play a joint trajectory: ``theta`` (k, n) samples at ``times`` (k,) (or every ``dt``
        seconds; default 1 s). The page gets a timeline (play/pause, a time slider to scrub,
        speed, loop); between samples the joints are interpolated linearly.

        A trajectory of chapter 9 (``mrkit.trajectory``) gives ``theta`` and ``times``; a
        simulation log, :meth:`play_log`."""
        tr = Track("theta", theta, times, dt)
        if tr.values.ndim != 2 or tr.values.shape[1] != self.chain.dof:
            raise InvalidInputError(
                f"theta: expected (k, {self.chain.dof}) joint samples, got {tr.values.shape}"
            )
        self._add_track(tr, speed, loop, start)

    def play_log(self, log: Any, **options: Any) -> None:
        """Play a simulation log (``mrkit.control.SimulationLog``, or anything with ``t`` and
        ``theta``; chapter 11)."""
        if not (hasattr(log, "t") and hasattr(log, "theta")):
            raise TypeError(
                f"log: expected a simulation log with t and theta, got {type(log).__name__}"
            )
        self.play(log.theta, log.t, **options)

    def play_base(
        self,
        q: ArrayLike,
        times: ArrayLike | None = None,
        *,
        dt: float | None = None,
        height: float = 0.0,
        path: bool = True,
        speed: float = 1.0,
        loop: bool = True,
        start: bool = True,
    ) -> None:
        """Move the robot's base along a planar path ``q`` (k, 3) rows ``(phi, x, y)`` (the
        chassis configuration of chapter 13) on the timeline, and draw the path on the floor."""
        tr = Track("q", q, times, dt)
        if tr.values.ndim != 2 or tr.values.shape[1] != 3:
            raise InvalidInputError(
                f"q: expected (k, 3) chassis configurations (phi, x, y), got {tr.values.shape}"
            )
        self._base_height = _args.real("height", height)
        if path:
            xy = tr.values[:, 1:]
            P = np.column_stack([xy, np.zeros(len(xy))])
            if len(P) >= 2:
                self._scene.add_line_segments(
                    "/world/base_path",
                    points=np.stack([P[:-1], P[1:]], 1),
                    colors=(40, 120, 220),
                    thickness=3.0,
                    thickness_units="screen",
                )
        self._add_track(Track("base", tr.values, tr.times), speed, loop, start)

    def _add_track(self, tr: Track, speed: float, loop: bool, start: bool) -> None:
        self._tracks[tr.name] = tr
        t0 = min(t.start for t in self._tracks.values())
        t1 = max(t.end for t in self._tracks.values())
        self.clock.set_range(t0, t1)
        self.clock.speed = _args.positive("speed", speed)
        self.clock.loop = _args.boolean("loop", loop)
        self._playback_controls(t0, t1)
        self._playback_gui["speed"].value = self.clock.speed
        self._playback_gui["loop"].value = self.clock.loop
        self.clock.seek(t0)
        if start:
            self.clock.play()
        self._play_button.label = "Pause" if self.clock.playing else "Play"

    def _playback_controls(self, t0: float, t1: float) -> None:
        if self._playback_gui:
            s = self._playback_gui["time"]
            s.min, s.max, s.step = t0, t1, (t1 - t0) / 1000 if t1 > t0 else 1.0
            return
        gui = self._server.gui
        with gui.add_folder("Playback"):
            button = gui.add_button("Pause")
            s = gui.add_slider(
                "time (s)",
                min=t0,
                max=max(t1, t0 + 1e-9),
                step=(t1 - t0) / 1000 if t1 > t0 else 1.0,
                initial_value=t0,
            )
            speed = gui.add_number(
                "speed", initial_value=self.clock.speed, min=0.01, max=100.0, step=0.01
            )
            loop = gui.add_checkbox("loop", initial_value=self.clock.loop)
        self._play_button = button

        def toggle(_e: Any) -> None:
            if self.clock.playing:
                self.pause()
            else:
                self.resume()

        button.on_click(toggle)
        s.on_update(lambda _e: None if self._syncing else self.seek(s.value))
        speed.on_update(lambda _e: setattr(self.clock, "speed", float(speed.value)))
        loop.on_update(lambda _e: setattr(self.clock, "loop", bool(loop.value)))
        self._playback_gui = {"time": s, "speed": speed, "loop": loop}

    def _on_time(self, t: float) -> None:
        with self._lock:
            if self._closed:
                return
            base = self._tracks.get("base")
            if base is not None:
                phi, x, y = base.at(t)
                self.robot.position = (x, y, self._base_height)
                self.robot.wxyz = (np.cos(phi / 2), 0.0, 0.0, np.sin(phi / 2))
            th = self._tracks.get("theta")
            if th is not None:
                self.set_pose(th.at(t))
            s = self._playback_gui.get("time")
            if s is not None:
                self._syncing = True
                try:
                    s.value = float(t)
                finally:
                    self._syncing = False

    @property
    def time(self) -> float:
        """The timeline's current time (s)."""
        return self.clock.time

    def seek(self, t: float) -> None:
        """Show the timeline at time ``t`` (s)."""
        self.clock.seek(_args.real("t", t))

    def pause(self) -> None:
        self.clock.pause()
        if self._playback_gui:
            self._play_button.label = "Play"

    def resume(self) -> None:
        if not self._tracks:
            raise RuntimeError("nothing to play: give a trajectory with play() first")
        self.clock.play()
        self._play_button.label = "Pause"

    # ---- export, notebooks, lifetime ----

    def export_html(
        self, path: str | os.PathLike[str], *, animation: bool = True, fps: float = 20.0
    ) -> Path:
        """Write a self-contained HTML file of the scene (viser's embedded player: no server
        needed to open it). With a timeline and ``animation=True`` the whole timeline is
        recorded at ``fps`` frames per second and plays in the file."""
        fps = _args.positive("fps", fps)
        out = Path(path)
        with self._lock:
            was_playing, t_now = self.clock.playing, self.clock.time
            self.clock.pause()
            ser = self._server.get_scene_serializer()
            if animation and self._tracks:
                t0, t1 = self.clock.start, self.clock.end
                for t in np.arange(t0, t1 + 0.5 / fps, 1.0 / fps):
                    self.clock.seek(min(t, t1))
                    ser.insert_sleep(1.0 / fps)
            html = ser.as_html()
            self.clock.seek(t_now)
            if was_playing:
                self.clock.play()
        out.write_text(html, encoding="utf-8")
        return out

    def _repr_html_(self) -> str:
        """Inline in a notebook: the live page in an iframe."""
        return f'<iframe src="{self.url}" width="100%" height="520" style="border:none"></iframe>'

    def wait(self) -> None:
        """Block until Ctrl-C (``block=True`` of :func:`show`), then close."""
        try:
            while not self._closed:
                time.sleep(0.2)
        except KeyboardInterrupt:
            pass
        finally:
            self.close()

    def close(self) -> None:
        """Stop the playback thread and the server (idempotent; also run at exit)."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
        atexit.unregister(self.close)
        self.clock.stop()
        with contextlib.redirect_stdout(io.StringIO()):
            self._server.stop()

    def __enter__(self) -> Viewer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "closed" if self._closed else self.url
        return f"<mrkit.viewer.Viewer {self.chain.dof}-dof, {state}>"


def show(
    chain: OpenChain, theta: ArrayLike | None = None, *, block: bool = False, **options: Any
) -> Viewer:
    """Open ``chain`` in a :class:`Viewer` at ``theta`` and return it (``block=True``: wait
    until Ctrl-C, for scripts that have nothing else to do)."""
    v = Viewer(chain, theta, **options)
    if block:
        v.wait()
    elif "ipykernel" in sys.modules and options.get("verbose", True):
        try:
            from IPython.display import display  # type: ignore[import-not-found]

            display(v)
        except ImportError:  # pragma: no cover
            pass
    return v
