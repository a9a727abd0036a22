"""Collision checking (book section 10.3): a robot's shapes against a scene of obstacles and
against itself, on parry (dimforge's collision library) in the Rust core.

- :class:`Scene`: obstacles (spheres, boxes, capsules, cylinders, convex hulls, triangle
  meshes) at fixed poses in the world frame {s}. A checker sees obstacles added after it was
  built.
- :class:`CollisionChecker`: a serial robot's collision model, from a URDF's ``<collision>``
  elements (:meth:`~CollisionChecker.from_urdf`) or from shapes given per link
  (:meth:`~CollisionChecker.from_chain`), posed by the product of exponentials. Self-collision
  is checked between links on different bodies, except adjacent bodies (no shape on any body
  between them: they touch at their joint) and the ``allowed`` link pairs (MoveIt's allowed
  collision matrix; :func:`allowed_from_srdf` reads an SRDF's ``<disable_collisions>``).
  ``margin`` (m, MoveIt's padding) counts shapes closer than it as colliding.
- Queries: :meth:`~CollisionChecker.in_collision` (one configuration, or a batch (N, n) on
  several threads), :meth:`~CollisionChecker.distance` (signed minimum distance and the closest
  pair), :meth:`~CollisionChecker.segment_valid` (a straight C-space segment checked at
  :meth:`~CollisionChecker.segment_steps` states so that no point of the robot moves more than
  ``resolution`` metres between two checked states: a point moves at most
  ``Σ_i r_i |Δθ_i|``, with ``r_i`` the farthest any point of the links joint i moves can be
  from its axis, and ``|Δθ_i|`` for a prismatic joint).

Shapes are solids, except triangle meshes (``add_mesh(..., convex=False)``), which are
surfaces: an obstacle wholly inside a closed mesh does not touch it. URDF meshes are convex-
hulled by default (``convex=True``: solid, and the fast path of the narrow phase).

Examples
--------
>>> import numpy as np, mrkit
>>> from mrkit.planning import Scene, CollisionChecker, Capsule
>>> arm = mrkit.OpenChain.from_axes(                  # planar 2R, links of 1 m along x
...     np.array([[1, 0, 0, 2], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
...     axes=[[0, 0, 1], [0, 0, 1]], points=[[0, 0, 0], [1, 0, 0]])
>>> scene = Scene()
>>> scene.add_sphere([1.3, 1.0, 0.0], 0.3)
0
>>> checker = CollisionChecker.from_chain(arm, {
...     1: Capsule([0, 0, 0], [1, 0, 0], 0.05),       # shapes at theta = 0, in {s}
...     2: Capsule([1, 0, 0], [2, 0, 0], 0.05)}, scene=scene, resolution=0.01)
>>> checker.in_collision([0.0, 0.0]), checker.in_collision([0.0, np.pi / 2])
(False, True)
>>> d = checker.distance([0.0, 0.0])          # tip link to the sphere: 1 - 0.3 - 0.05
>>> d.link, d.other, round(d.distance, 9)
('link2', 0, 0.65)
>>> checker.in_collision(np.array([[0, 0], [0, np.pi / 2]])).tolist()
[False, True]
>>> checker.segment_valid([0.0, -0.5], [0.0, 0.5]), checker.segment_valid([0, 0], [0, 2])
(True, False)
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..errors import InvalidInputError

__all__ = [
    "Box",
    "Capsule",
    "CollisionChecker",
    "ConvexHull",
    "Cylinder",
    "Distance",
    "Mesh",
    "Scene",
    "Sphere",
    "allowed_from_srdf",
]

_Array = NDArray[np.float64]


def _pose(pose: ArrayLike | None) -> _Array:
    return np.eye(4) if pose is None else np.asarray(pose, dtype=float)


def _translation(p: ArrayLike) -> _Array:
    T = np.eye(4)
    T[:3, 3] = p
    return T


# --- shapes ----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Sphere:
    """A sphere of ``radius`` at ``center``."""

    center: ArrayLike
    radius: float

    def _core(self) -> tuple[Any, _Array]:
        c = np.asarray(self.center, dtype=float)
        if c.shape != (3,):
            raise InvalidInputError(f"center: expected (3,), got {c.shape}")
        if not np.all(np.isfinite(c)):
            raise InvalidInputError("center: contains NaN or infinite entries")
        return _core.CollisionShape.sphere(self.radius), _translation(c)


@dataclass(frozen=True)
class Box:
    """A box with edge lengths ``size``, centred at the origin of ``pose`` and aligned with it."""

    size: ArrayLike
    pose: ArrayLike | None = None

    def _core(self) -> tuple[Any, _Array]:
        return _core.CollisionShape.box(self.size), _pose(self.pose)


@dataclass(frozen=True)
class Capsule:
    """The points within ``radius`` of the segment ``a``–``b``."""

    a: ArrayLike
    b: ArrayLike
    radius: float

    def _core(self) -> tuple[Any, _Array]:
        return _core.CollisionShape.capsule(self.a, self.b, self.radius), np.eye(4)


@dataclass(frozen=True)
class Cylinder:
    """A solid cylinder of ``radius`` and ``length`` along the z axis of ``pose``, centred at
    its origin (the URDF convention)."""

    radius: float
    length: float
    pose: ArrayLike | None = None

    def _core(self) -> tuple[Any, _Array]:
        return _core.CollisionShape.cylinder(self.radius, self.length), _pose(self.pose)


@dataclass(frozen=True)
class ConvexHull:
    """The convex hull of ``points`` ((m, 3), at least 4 not in one plane) placed at ``pose``."""

    points: ArrayLike
    pose: ArrayLike | None = None

    def _core(self) -> tuple[Any, _Array]:
        return _core.CollisionShape.convex_hull(self.points), _pose(self.pose)


@dataclass(frozen=True)
class Mesh:
    """A triangle mesh (a surface): ``vertices`` (m, 3), ``faces`` (f, 3) 0-based, at ``pose``."""

    vertices: ArrayLike
    faces: ArrayLike
    pose: ArrayLike | None = None

    def _core(self) -> tuple[Any, _Array]:
        return _core.CollisionShape.trimesh(self.vertices, self.faces), _pose(self.pose)


ShapeSpec = Sphere | Box | Capsule | Cylinder | ConvexHull | Mesh
_SHAPES = (Sphere, Box, Capsule, Cylinder, ConvexHull, Mesh)


def _read_mesh_file(
    path: str | os.PathLike[str], scale: ArrayLike
) -> tuple[_Array, NDArray[np.int64]]:
    from ..urdf_geometry import _read_mesh

    p = Path(path)
    if not p.is_file():
        raise FileNotFoundError(f"path_or_vertices: mesh file {str(path)!r} not found")
    s = np.broadcast_to(np.asarray(scale, dtype=float), (3,))
    return _read_mesh(p, s, "path_or_vertices")


# --- the scene -------------------------------------------------------------------------------


class Scene:
    """Obstacles at fixed poses in {s}; ``add_*`` return the obstacle's index (the index a
    :class:`Distance` names). Checkers built on a scene see obstacles added later.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.planning import Scene
    >>> s = Scene()
    >>> s.add_box([1, 1, 0.1], np.eye(4)), s.add_sphere([0, 0, 1], 0.2), len(s)
    (0, 1, 2)
    >>> s.obstacles[1]
    Sphere(center=array([0., 0., 1.]), radius=0.2)
    """

    def __init__(self) -> None:
        self._core = _core.CollisionScene()
        self._obstacles: list[ShapeSpec] = []

    def add(self, shape: ShapeSpec) -> int:
        """Add a shape (:class:`Sphere`, :class:`Box`, ...); returns its index."""
        if not isinstance(shape, _SHAPES):
            raise TypeError(
                f"shape: expected Sphere, Box, Capsule, Cylinder, ConvexHull or Mesh, got "
                f"{type(shape).__name__}"
            )
        core, pose = shape._core()
        i = int(self._core.add(core, pose))
        self._obstacles.append(shape)
        return i

    def add_sphere(self, center: ArrayLike, radius: float) -> int:
        """A sphere of ``radius`` at ``center``."""
        return self.add(Sphere(np.asarray(center, dtype=float), radius))

    def add_box(self, size: ArrayLike, pose: ArrayLike | None = None) -> int:
        """A box of edge lengths ``size`` centred at the origin of ``pose`` ((4, 4), default
        identity), its edges along the axes of ``pose``."""
        return self.add(Box(np.asarray(size, dtype=float), _pose(pose)))

    def add_capsule(self, a: ArrayLike, b: ArrayLike, radius: float) -> int:
        """The points within ``radius`` of the segment ``a``–``b``."""
        return self.add(Capsule(np.asarray(a, dtype=float), np.asarray(b, dtype=float), radius))

    def add_cylinder(self, radius: float, length: float, pose: ArrayLike | None = None) -> int:
        """A cylinder along the z axis of ``pose``, centred at its origin."""
        return self.add(Cylinder(radius, length, _pose(pose)))

    def add_mesh(
        self,
        path_or_vertices: str | os.PathLike[str] | ArrayLike,
        pose: ArrayLike | None = None,
        faces: ArrayLike | None = None,
        convex: bool = False,
        scale: ArrayLike = 1.0,
    ) -> int:
        """A mesh from a file (STL, OBJ, PLY, DAE: read with trimesh, scaled by ``scale``) or
        from ``vertices`` (m, 3) and ``faces`` (f, 3); as its convex hull with ``convex``
        (a solid; ``faces`` are then not needed), else as a triangle surface."""
        f: NDArray[Any] | None
        if isinstance(path_or_vertices, (str, os.PathLike)):
            v, f = _read_mesh_file(path_or_vertices, scale)
        else:
            v = np.asarray(path_or_vertices, dtype=float)
            f = None if faces is None else np.asarray(faces)
        if convex:
            return self.add(ConvexHull(v, _pose(pose)))
        if f is None:
            raise InvalidInputError("faces: a triangle mesh needs faces (or pass convex=True)")
        return self.add(Mesh(v, f, _pose(pose)))

    @property
    def obstacles(self) -> tuple[ShapeSpec, ...]:
        """The obstacles, in index order."""
        return tuple(self._obstacles)

    def clear(self) -> None:
        """Remove every obstacle."""
        self._core.clear()
        self._obstacles.clear()

    def __len__(self) -> int:
        return len(self._obstacles)

    def __repr__(self) -> str:
        return f"Scene({len(self)} obstacles)"


# --- the checker -----------------------------------------------------------------------------


@dataclass(frozen=True)
class Distance:
    """The closest pair at a configuration: signed ``distance`` (m; negative is the penetration
    depth of overlapping shapes), the robot ``link`` and the ``other`` side (an obstacle index
    for ``kind == "obstacle"``, a link name for ``"self"``), and the closest points ``point``
    (on ``link``) and ``other_point``, in {s}."""

    distance: float
    kind: Literal["obstacle", "self"]
    link: str
    other: int | str
    point: _Array = field(repr=False)
    other_point: _Array = field(repr=False)


def allowed_from_srdf(path_or_xml: str | os.PathLike[str]) -> list[tuple[str, str]]:
    """The ``<disable_collisions link1= link2=>`` pairs of an SRDF (a path or the XML text).

    >>> allowed_from_srdf('<robot name="r"><disable_collisions link1="a" link2="b"/></robot>')
    [('a', 'b')]
    """
    from ..urdf import read_urdf_text

    try:
        root = ET.fromstring(read_urdf_text(path_or_xml))
    except ET.ParseError as e:
        raise InvalidInputError(f"srdf: malformed XML: {e}") from None
    return [
        (str(d.get("link1")), str(d.get("link2")))
        for d in root.iter("disable_collisions")
        if d.get("link1") and d.get("link2")
    ]


def _pairs(allowed: Iterable[Sequence[str]]) -> list[tuple[str, str]]:
    out = []
    for p in allowed:
        if isinstance(p, str) or len(p) != 2 or not all(isinstance(x, str) for x in p):
            raise TypeError(f"allowed: expected pairs of link names, got {p!r}")
        out.append((p[0], p[1]))
    return out


class CollisionChecker:
    """A serial robot's collision model in a :class:`Scene` (see the module docstring).

    Build it with :meth:`from_urdf` or :meth:`from_chain`. ``chain`` is the
    :class:`mrkit.OpenChain` whose joint vector the queries take; ``link_names`` are the links
    that carry shapes or may be named in ``allowed``.
    """

    def __init__(self, core: Any, chain: Any, scene: Scene) -> None:
        self._checker = core
        self.chain = chain
        self.scene = scene
        self._shape_links: list[str] = [core.link_names[i] for i in core.shape_links]

    # construction ------------------------------------------------------------------------

    @classmethod
    def from_chain(
        cls,
        chain: Any,
        link_shapes: Mapping[int | str, ShapeSpec | Sequence[ShapeSpec]],
        *,
        scene: Scene | None = None,
        allowed: Iterable[Sequence[str]] = (),
        resolution: float = 0.01,
        self_collision: bool = True,
        margin: float = 0.0,
    ) -> CollisionChecker:
        """Shapes given per link: ``link_shapes`` maps a body index (0 = base, i = the link
        moved by joints 1..i) or a link name of ``chain.link_names`` to a shape or a list of
        shapes (:class:`Sphere`, :class:`Capsule`, ...), placed in {s} at ``theta = 0``."""
        names = list(chain.link_names) if chain.link_names else None
        n = chain.dof
        if names is None or len(names) != n + 1:
            names = ["base", *(f"link{i}" for i in range(1, n + 1))]
        links = [(name, i) for i, name in enumerate(names)]
        shapes = []
        for key, spec in link_shapes.items():
            if isinstance(key, str):
                if key not in names:
                    raise InvalidInputError(
                        f"link_shapes: unknown link {key!r} (the links: {names})"
                    )
                body = names.index(key)
            elif isinstance(key, (int, np.integer)) and not isinstance(key, bool) and 0 <= key <= n:
                body = int(key)
            else:
                raise InvalidInputError(
                    f"link_shapes: keys are link names or body indices 0..{n}, got {key!r}"
                )
            for s in [spec] if isinstance(spec, _SHAPES) else list(spec):
                if not isinstance(s, _SHAPES):
                    raise TypeError(
                        f"link_shapes[{key!r}]: expected Sphere, Box, Capsule, Cylinder, "
                        f"ConvexHull or Mesh, got {type(s).__name__}"
                    )
                core, pose = s._core()
                shapes.append((body, core, pose))
        scene = Scene() if scene is None else scene
        core = _core.RobotCollisionChecker(
            chain, links, shapes, _pairs(allowed), scene._core, resolution, self_collision, margin
        )
        return cls(core, chain, scene)

    @classmethod
    def from_urdf(
        cls,
        path_or_xml: str | os.PathLike[str],
        base_link: str | None = None,
        tip_link: str | None = None,
        *,
        scene: Scene | None = None,
        package_dirs: Sequence[str | os.PathLike[str]] = (),
        allowed: Iterable[Sequence[str]] = (),
        srdf: str | os.PathLike[str] | None = None,
        resolution: float = 0.01,
        self_collision: bool = True,
        margin: float = 0.0,
        convex: bool = True,
        skip_missing: bool = False,
    ) -> CollisionChecker:
        """The chain ``base_link → tip_link`` of a URDF (as :meth:`mrkit.OpenChain.from_urdf`)
        with the ``<collision>`` shapes of every link that moves with it (links fixed to a body
        ride on it; links behind joints off the chain, such as fingers, are held at their zero
        position). Mesh URIs are resolved as :func:`mrkit.urdf_geometry.resolve_mesh_path`
        does; meshes are convex-hulled unless ``convex=False``. ``srdf`` adds its
        ``<disable_collisions>`` pairs (those naming links of the chain) to ``allowed``. A
        missing mesh raises ``FileNotFoundError`` naming it, or is left out with
        ``skip_missing`` (listed in ``.missing``).

        Examples
        --------
        >>> import sysconfig
        >>> from pathlib import Path
        >>> from mrkit.planning import CollisionChecker, Scene
        >>> robots = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
        >>> scene = Scene()
        >>> scene.add_sphere([0.5, 0.0, 0.5], 0.1)
        0
        >>> panda = CollisionChecker.from_urdf(
        ...     robots / "panda_description/urdf/panda.urdf", "panda_link0", "panda_hand",
        ...     scene=scene, srdf=robots / "panda_description/srdf/panda.srdf")
        >>> q_ready = [0, -0.785, 0, -2.356, 0, 1.571, 0.785]
        >>> panda.in_collision(q_ready), panda.in_collision([0, 0.9, 0, -1.0, 0, 1.9, 0.785])
        (False, True)
        """
        from .. import chain as _chain
        from ..urdf_geometry import chain_links, load_geometry

        oc = _chain.OpenChain.from_urdf(path_or_xml, base_link, tip_link)
        cl = chain_links(path_or_xml, base_link, tip_link)
        geo = load_geometry(
            path_or_xml, package_dirs=package_dirs, meshes="collision", skip_missing=skip_missing
        )
        names = [l.name for l in cl.links]
        links = [(l.name, l.body) for l in cl.links]
        shapes = []
        for k, l in enumerate(cl.links):
            for g in geo.links[l.name].collisions if l.name in geo.links else ():
                home = l.home @ g.origin
                shape: Any  # the URDF reader filled the fields of each kind
                if g.kind == "box":
                    shape = _core.CollisionShape.box(g.size)  # type: ignore[arg-type]
                elif g.kind == "sphere":
                    shape = _core.CollisionShape.sphere(g.radius)  # type: ignore[arg-type]
                elif g.kind == "cylinder":
                    shape = _core.CollisionShape.cylinder(g.radius, g.length)  # type: ignore[arg-type]
                elif g.vertices is None:
                    continue  # a missing mesh, with skip_missing
                elif convex:
                    shape = _core.CollisionShape.convex_hull(g.vertices)
                else:
                    shape = _core.CollisionShape.trimesh(g.vertices, g.faces)  # type: ignore[arg-type]
                shapes.append((k, shape, home))
        pairs = _pairs(allowed)
        if srdf is not None:
            pairs += [p for p in allowed_from_srdf(srdf) if p[0] in names and p[1] in names]
        scene = Scene() if scene is None else scene
        core = _core.RobotCollisionChecker(
            oc, links, shapes, pairs, scene._core, resolution, self_collision, margin
        )
        out = cls(core, oc, scene)
        out.missing = geo.missing
        return out

    missing: tuple[str, ...] = ()
    """Mesh files left out with ``skip_missing=True``."""

    # properties --------------------------------------------------------------------------

    @property
    def state_validity(self) -> Any:
        """The compiled checker (``mrkit._core.RobotCollisionChecker``), which the planners'
        bindings run in Rust without the GIL."""
        return self._checker

    @property
    def dof(self) -> int:
        return int(self._checker.dof)

    @property
    def resolution(self) -> float:
        """The largest distance (m) any point of the robot moves between two checked states of
        a segment."""
        return float(self._checker.resolution)

    @property
    def margin(self) -> float:
        """Shapes closer than this (m) count as colliding."""
        return float(self._checker.margin)

    @property
    def link_names(self) -> list[str]:
        return list(self._checker.link_names)

    @property
    def shape_links(self) -> list[str]:
        """The link of each collision shape, in the order of :meth:`shape_poses`."""
        return list(self._shape_links)

    @property
    def self_pairs(self) -> list[tuple[str, str]]:
        """The link pairs checked for self-collision."""
        s = self._shape_links
        return sorted({(s[i], s[j]) for i, j in self._checker.self_pairs})

    @property
    def radii(self) -> _Array:
        """``r_i`` of the segment bound: joint i moves no point more than ``r_i |Δθ_i|``."""
        return np.asarray(self._checker.radii)

    # queries -----------------------------------------------------------------------------

    def shape_poses(self, theta: ArrayLike) -> _Array:
        """The pose in {s} of every collision shape at ``theta``, (k, 4, 4)."""
        return np.asarray(self._checker.shape_poses(theta))

    def in_collision(self, theta: ArrayLike) -> Any:
        """Whether the robot at ``theta`` touches an obstacle or itself: a bool for (n,), a
        bool array (N,) for (N, n) (checked on several threads for large N)."""
        return self._checker.in_collision(theta)

    def is_valid(self, theta: ArrayLike) -> bool:
        """``not in_collision(theta)`` (for OMPL-style state-validity callbacks)."""
        return not self._checker.in_collision(theta)

    def distance(self, theta: ArrayLike) -> Distance | None:
        """The closest pair at ``theta`` (over the obstacles and, with self-collision, the self
        pairs), or None when there is nothing to measure (an empty scene, no self pairs)."""
        r = self._checker.distance(theta)
        if r is None:
            return None
        d, kind, a, b, pa, pb = r
        other: int | str = int(b) if kind == "obstacle" else self._shape_links[b]
        return Distance(float(d), kind, self._shape_links[a], other, pa, pb)

    def segment_steps(self, a: ArrayLike, b: ArrayLike) -> int:
        """The number of equal steps of the straight segment ``a → b`` so that no point of the
        robot moves more than :attr:`resolution` between two checked states."""
        return int(self._checker.segment_steps(a, b))

    def segment_valid(self, a: ArrayLike, b: ArrayLike) -> bool:
        """Whether the straight segment ``a → b`` is free at every checked state (``a``
        excluded, ``b`` included; midpoints first).

        The answer is that of checking all :meth:`segment_steps` equally spaced states, but
        states within a clearance "bubble" are certified without a check: from a state where
        the robot is ``d`` from every obstacle (and its self pairs ``d`` apart), a body that can
        move at most ``D`` along the whole segment stays free for a fraction ``d / D`` of it
        either way (section 10.3's bound per body)."""
        return bool(self._checker.motion_valid(a, b))

    def __repr__(self) -> str:
        return (
            f"CollisionChecker({self.dof} joints, {len(self._shape_links)} shapes, "
            f"{len(self.scene)} obstacles, resolution={self.resolution})"
        )
