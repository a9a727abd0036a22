"""The geometry of a URDF: the ``<visual>`` and ``<collision>`` shapes of every link, their
meshes, and where each link of a serial chain is at the zero configuration.

:func:`load_geometry` reads every link's shapes:

- a shape is a :class:`Geometry`: ``kind`` (``"box"``, ``"cylinder"``, ``"sphere"`` or
  ``"mesh"``), its pose ``origin`` in the link frame (the URDF ``<origin xyz rpy>``, roll-pitch-
  yaw about fixed x, y, z: ``R = Rz(yaw) Ry(pitch) Rx(roll)``), its size (box edges ``size``,
  ``radius``, cylinder ``length`` along its z axis), and for meshes the ``filename`` as written,
  the resolved ``path``, the ``scale`` and the ``vertices``/``faces`` (scaled, in the geometry
  frame) read with trimesh (``pip install "mrkit[mesh]"``);
- visuals carry their material: ``material`` (name) and ``rgba`` in [0, 1], looked up among the
  robot-level ``<material>`` elements when the visual names one without a colour;
- mesh filenames are resolved as Pinocchio does: ``package://pkg/rest`` is ``d/pkg/rest`` for
  the first directory ``d`` of ``package_dirs`` (then of ``$ROS_PACKAGE_PATH``) that holds it,
  or ``d/rest`` when ``d`` is itself named ``pkg``; failing those, the directories above the
  URDF file are tried the same way (a package laid out as usual around its ``urdf/`` folder
  needs no ``package_dirs``); ``file:///abs`` is ``/abs``; other relative paths are relative to
  the URDF file (to ``base_dir`` for URDF text).

A mesh that cannot be found or read raises ``FileNotFoundError``/``ValueError`` naming the file
and the link; with ``skip_missing=True`` the shape keeps ``vertices = None`` and its filename is
listed in ``RobotGeometry.missing``.

:func:`chain_links` gives, for the chain of :meth:`mrkit.OpenChain.from_urdf` between the same
``base_link`` and ``tip_link``, every URDF link that moves with it: its home pose ``M_link`` in
the base frame {s} and the body it rides on (``body = k``: joints 1..k move it, ``0`` for links
fixed to the base), so that the link's pose at ``theta`` is
``exp([S_1] theta_1) ... exp([S_k] theta_k) M_link`` (the product of exponentials, eq. 4.14).
Links fixed to a body through fixed joints ride on that body; links behind movable joints that
are not on the chain (a gripper's fingers) are placed with those joints at zero (listed in
``ChainLink.frozen``); links above the base are left out.

Examples
--------
>>> import numpy as np, mrkit
>>> from mrkit.urdf_geometry import load_geometry, chain_links
>>> import sysconfig
>>> from pathlib import Path
>>> share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
>>> path = share / "example-robot-data/robots/panda_description/urdf/panda.urdf"
>>> geo = load_geometry(path, meshes="collision")   # package:// found above the URDF file
>>> g = geo.links["panda_link3"].collisions[0]
>>> g.kind, g.path.name, g.vertices.shape[1], g.faces.dtype
('mesh', 'link3.stl', 3, dtype('int64'))
>>> [c.kind for c in geo.links["panda_leftfinger"].collisions]
['box', 'box', 'box', 'box']
>>> cl = chain_links(path, "panda_link0", "panda_hand")
>>> [(l.name, l.body) for l in cl.links][-4:]
[('panda_hand', 7), ('panda_hand_tcp', 7), ('panda_leftfinger', 7), ('panda_rightfinger', 7)]
>>> cl.link("panda_leftfinger").frozen        # held at zero: not a joint of the chain
('panda_finger_joint1',)
>>> chain = mrkit.OpenChain.from_urdf(path, "panda_link0", "panda_hand")
>>> theta = np.zeros(7)
>>> np.allclose(cl.link_pose(chain, theta, "panda_hand"), chain.fk(theta))   # tip = hand
True
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._optional import require
from .errors import InvalidInputError
from .urdf import PathOrXml, _uncoupled_dict, read_urdf_text

__all__ = [
    "Geometry",
    "LinkGeometry",
    "RobotGeometry",
    "ChainLink",
    "ChainLinks",
    "load_geometry",
    "chain_links",
    "resolve_mesh_path",
    "origin_transform",
]

Kind = Literal["box", "cylinder", "sphere", "mesh"]
_Array = NDArray[np.float64]


@dataclass(frozen=True)
class Geometry:
    """One ``<visual>`` or ``<collision>`` element of a link.

    ``origin`` is the 4x4 pose of the shape in its link's frame. Boxes have ``size`` (edge
    lengths, centred), cylinders ``radius`` and ``length`` (along z, centred), spheres
    ``radius``. Meshes have ``filename`` (as written), ``path`` (resolved, or None when not
    found with ``skip_missing``), ``scale`` and, once read, ``vertices`` ((m, 3), scaled) and
    ``faces`` ((f, 3) vertex indices). Visuals carry ``material`` and ``rgba`` (None if unset).
    """

    kind: Kind
    origin: _Array
    name: str | None = None
    size: _Array | None = None
    radius: float | None = None
    length: float | None = None
    filename: str | None = None
    path: Path | None = None
    scale: _Array = field(default_factory=lambda: np.ones(3))
    vertices: _Array | None = None
    faces: NDArray[np.int64] | None = None
    material: str | None = None
    rgba: tuple[float, float, float, float] | None = None


@dataclass(frozen=True)
class LinkGeometry:
    """The shapes of one link: ``visuals`` and ``collisions``, in document order."""

    name: str
    visuals: tuple[Geometry, ...]
    collisions: tuple[Geometry, ...]


@dataclass(frozen=True)
class RobotGeometry:
    """Every link's shapes (``links``, by link name, in document order), the robot-level
    materials (``materials``: name → rgba, or None for a texture-only material) and the mesh
    files that were not found (``missing``, with ``skip_missing=True``)."""

    name: str
    links: dict[str, LinkGeometry]
    materials: dict[str, tuple[float, float, float, float] | None]
    missing: tuple[str, ...] = ()


@dataclass(frozen=True)
class ChainLink:
    """A URDF link that moves with a chain: its pose ``home`` in the base frame {s} at
    ``theta = 0`` and the ``body`` it rides on (joints ``1..body`` move it; 0 is the base).
    ``frozen`` names the movable joints off the chain between the body and the link (held at
    zero)."""

    name: str
    body: int
    home: _Array
    frozen: tuple[str, ...] = ()


@dataclass(frozen=True)
class ChainLinks:
    """The links of the chain ``base_link → tip_link`` (``joint_names`` as in
    :meth:`mrkit.OpenChain.from_urdf`), base-fixed links first, then body by body."""

    base_link: str
    tip_link: str
    joint_names: tuple[str, ...]
    links: tuple[ChainLink, ...]

    def link(self, name: str) -> ChainLink:
        """The link called ``name`` (``KeyError`` listing the chain's links otherwise)."""
        for l in self.links:
            if l.name == name:
                return l
        raise KeyError(
            f"link {name!r} is not on the chain; its links: {[l.name for l in self.links]}"
        )

    def link_pose(self, chain: Any, theta: Any, name: str) -> _Array:
        """``exp([S_1] theta_1) ... exp([S_k] theta_k) M_link``: the pose of link ``name`` in
        {s} at ``theta`` (``chain`` an :class:`mrkit.OpenChain` of the same URDF chain)."""
        from . import se3

        l = self.link(name)
        th = np.asarray(theta, dtype=float)
        T = np.eye(4)
        for i in range(l.body):
            T = T @ se3.exp(chain.Slist[:, i] * th[i])
        return T @ l.home


# --- XML helpers -------------------------------------------------------------------------------


def _floats(text: str | None, n: int, what: str) -> _Array:
    """``n`` finite floats from a space-separated attribute (``ValueError`` naming ``what``)."""
    try:
        v = np.array([float(t) for t in (text or "").split()], dtype=float)
    except ValueError:
        raise InvalidInputError(f"{what}: expected {n} numbers, got {text!r}") from None
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise InvalidInputError(f"{what}: expected {n} finite numbers, got {text!r}")
    return v


def _positive(el: ET.Element, attr: str, what: str) -> float:
    v = _floats(el.get(attr), 1, f"{what} {attr}")[0]
    if v <= 0:
        raise InvalidInputError(f"{what} {attr}: expected a positive length, got {v}")
    return float(v)


def origin_transform(xyz: ArrayLike, rpy: ArrayLike) -> _Array:
    """The 4x4 pose of a URDF ``<origin xyz rpy>``: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.

    >>> origin_transform([1, 2, 3], [0, 0, np.pi / 2]).round(6)[:3].tolist()
    [[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [-0.0, 0.0, 1.0, 3.0]]
    """
    r, p, y = (float(a) for a in np.asarray(rpy, dtype=float).reshape(3))
    cr, sr, cp, sp, cy, sy = (
        math.cos(r),
        math.sin(r),
        math.cos(p),
        math.sin(p),
        math.cos(y),
        math.sin(y),
    )
    T = np.eye(4)
    T[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    T[:3, 3] = np.asarray(xyz, dtype=float).reshape(3)
    return T


def _origin(el: ET.Element | None, what: str) -> _Array:
    o = None if el is None else el.find("origin")
    if o is None:
        return np.eye(4)
    xyz = _floats(o.get("xyz", "0 0 0"), 3, f"{what} origin xyz")
    rpy = _floats(o.get("rpy", "0 0 0"), 3, f"{what} origin rpy")
    return origin_transform(xyz, rpy)


def _rgba(mat: ET.Element, what: str) -> tuple[float, float, float, float] | None:
    c = mat.find("color")
    if c is None:
        return None
    v = _floats(c.get("rgba"), 4, f"{what} color rgba")
    return (float(v[0]), float(v[1]), float(v[2]), float(v[3]))


# --- mesh paths --------------------------------------------------------------------------------


def _package_candidates(pkg: str, rest: str, dirs: Iterable[Path]) -> Iterable[Path]:
    for d in dirs:
        yield d / pkg / rest
        if d.name == pkg:
            yield d / rest


def resolve_mesh_path(
    filename: str,
    *,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
    base_dir: str | os.PathLike[str] | None = None,
) -> Path | None:
    """The file a URDF mesh ``filename`` names, or None when no candidate exists.

    ``package://pkg/rest`` is tried under ``package_dirs``, then ``$ROS_PACKAGE_PATH``, then
    ``base_dir`` and its parents (``d/pkg/rest``, or ``d/rest`` for a ``d`` named ``pkg``);
    ``file://`` URIs and absolute paths name the file; other paths are relative to ``base_dir``.

    >>> import sysconfig
    >>> share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    >>> p = resolve_mesh_path(
    ...     "package://example-robot-data/robots/panda_description/meshes/collision/link0.stl",
    ...     package_dirs=[share])
    >>> p.relative_to(share).as_posix()
    'example-robot-data/robots/panda_description/meshes/collision/link0.stl'
    """
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    if filename.startswith("package://"):
        pkg, _, rest = filename[len("package://") :].partition("/")
        dirs = [Path(d) for d in package_dirs]
        dirs += [Path(d) for d in os.environ.get("ROS_PACKAGE_PATH", "").split(os.pathsep) if d]
        dirs += [base.resolve(), *base.resolve().parents]
        for c in _package_candidates(pkg, rest, dirs):
            if c.is_file():
                return c
        return None
    if filename.startswith("file://"):
        p = Path(filename[len("file://") :])
    else:
        p = Path(filename)
        if not p.is_absolute():
            p = base / p
    return p if p.is_file() else None


def _read_mesh(path: Path, scale: _Array, what: str) -> tuple[_Array, NDArray[np.int64]]:
    trimesh = require("trimesh", "reading URDF meshes")
    try:
        m = trimesh.load(str(path), force="mesh", process=True)  # merges duplicate vertices
    except Exception as e:  # trimesh raises many types for unreadable files
        raise InvalidInputError(f"{what}: could not read mesh file {str(path)!r}: {e}") from e
    v = np.asarray(m.vertices, dtype=float) * scale
    f = np.asarray(m.faces, dtype=np.int64)
    if v.ndim != 2 or len(v) == 0 or f.ndim != 2 or len(f) == 0:
        raise InvalidInputError(f"{what}: mesh file {str(path)!r} holds no triangles")
    return v, f


# --- the geometry ------------------------------------------------------------------------------


def _geometry(
    el: ET.Element,
    what: str,
    materials: dict[str, tuple[float, float, float, float] | None],
    package_dirs: Sequence[str | os.PathLike[str]],
    base_dir: Path | None,
    load_meshes: bool,
    missing: list[str] | None,
) -> Geometry | None:
    g = el.find("geometry")
    shape = None if g is None else next(iter(g), None)
    if shape is None:
        raise InvalidInputError(f"{what}: no <geometry> shape")
    origin = _origin(el, what)
    name = el.get("name")
    mat_name, rgba = None, None
    mat = el.find("material")
    if mat is not None:
        mat_name = mat.get("name")
        rgba = _rgba(mat, what)
        if rgba is None and mat_name in materials:
            rgba = materials[mat_name]
    common: dict[str, Any] = dict(origin=origin, name=name, material=mat_name, rgba=rgba)
    tag = shape.tag
    if tag == "box":
        size = _floats(shape.get("size"), 3, f"{what} box size")
        if np.any(size <= 0):
            raise InvalidInputError(
                f"{what} box size: expected positive edge lengths, got {size.tolist()}"
            )
        return Geometry("box", size=size, **common)
    if tag == "cylinder":
        return Geometry(
            "cylinder",
            radius=_positive(shape, "radius", f"{what} cylinder"),
            length=_positive(shape, "length", f"{what} cylinder"),
            **common,
        )
    if tag == "sphere":
        return Geometry("sphere", radius=_positive(shape, "radius", f"{what} sphere"), **common)
    if tag == "mesh":
        filename = shape.get("filename")
        if not filename:
            raise InvalidInputError(f"{what}: <mesh> without a filename")
        scale = _floats(shape.get("scale", "1 1 1"), 3, f"{what} mesh scale")
        path = resolve_mesh_path(filename, package_dirs=package_dirs, base_dir=base_dir)
        if path is None:
            if missing is None:
                raise FileNotFoundError(
                    f"{what}: mesh file {filename!r} not found (package_dirs="
                    f"{[str(d) for d in package_dirs]}, base_dir={str(base_dir)!r}); pass "
                    "package_dirs, or skip_missing=True to list it in .missing"
                )
            missing.append(filename)
            return Geometry("mesh", filename=filename, scale=scale, **common)
        v, f = _read_mesh(path, scale, what) if load_meshes else (None, None)
        return Geometry(
            "mesh", filename=filename, path=path, scale=scale, vertices=v, faces=f, **common
        )
    raise InvalidInputError(
        f"{what}: unknown geometry <{tag}> (expected box, cylinder, sphere, mesh)"
    )


def _parse(path_or_xml: PathOrXml) -> tuple[ET.Element, Path | None]:
    text = read_urdf_text(path_or_xml)
    try:
        root = ET.fromstring(text)
    except ET.ParseError as e:
        raise InvalidInputError(f"path_or_xml: malformed URDF XML: {e}") from None
    if root.tag != "robot":
        raise InvalidInputError(f"path_or_xml: the root element is <{root.tag}>, expected <robot>")
    is_text = isinstance(path_or_xml, str) and path_or_xml.lstrip().startswith("<")
    return root, None if is_text else Path(path_or_xml).resolve().parent


def load_geometry(
    path_or_xml: PathOrXml,
    *,
    package_dirs: Sequence[str | os.PathLike[str]] = (),
    base_dir: str | os.PathLike[str] | None = None,
    meshes: Literal["all", "visual", "collision", "none"] = "all",
    skip_missing: bool = False,
) -> RobotGeometry:
    """Every link's ``<visual>`` and ``<collision>`` shapes of a URDF (a path or the XML text).

    ``package_dirs`` resolve ``package://`` mesh URIs (see :func:`resolve_mesh_path`);
    ``base_dir`` is where relative mesh paths start for URDF text (default: the URDF file's
    directory, or the working directory for text). ``meshes`` says whose mesh files are read
    (``"collision"`` for a collision model, ``"none"`` to only resolve paths, without trimesh). ``skip_missing`` lists unfound meshes in ``.missing`` instead of
    raising ``FileNotFoundError``.

    Examples
    --------
    >>> from mrkit.urdf_geometry import load_geometry
    >>> xml = '''<robot name="r">
    ...   <material name="blue"><color rgba="0 0 1 1"/></material>
    ...   <link name="a"><visual><origin xyz="0 0 0.5"/><geometry><cylinder radius="0.1" length="1"/>
    ...     </geometry><material name="blue"/></visual>
    ...     <collision><geometry><mesh filename="package://nowhere/a.stl"/></geometry></collision>
    ...   </link></robot>'''
    >>> geo = load_geometry(xml, skip_missing=True)
    >>> v = geo.links["a"].visuals[0]
    >>> v.kind, v.radius, v.length, v.rgba, float(v.origin[2, 3])
    ('cylinder', 0.1, 1.0, (0.0, 0.0, 1.0, 1.0), 0.5)
    >>> geo.missing
    ('package://nowhere/a.stl',)
    """
    if meshes not in ("all", "visual", "collision", "none"):
        raise InvalidInputError(
            f"meshes: expected 'all', 'visual', 'collision' or 'none', got {meshes!r}"
        )
    root, urdf_dir = _parse(path_or_xml)
    bdir = Path(base_dir) if base_dir is not None else urdf_dir
    materials: dict[str, tuple[float, float, float, float] | None] = {}
    for m in root.findall("material"):
        if m.get("name"):
            materials[str(m.get("name"))] = _rgba(m, f"material '{m.get('name')}'")
    missing: list[str] | None = [] if skip_missing else None
    links: dict[str, LinkGeometry] = {}
    for link in root.findall("link"):
        lname = link.get("name")
        if not lname:
            raise InvalidInputError("path_or_xml: a <link> without a name")
        shapes: dict[str, list[Geometry]] = {"visual": [], "collision": []}
        for tag, out in shapes.items():
            for k, el in enumerate(link.findall(tag)):
                read = meshes == "all" or meshes == tag
                g = _geometry(
                    el, f"link '{lname}' {tag} {k}", materials, package_dirs, bdir, read, missing
                )
                if g is not None:
                    out.append(g)
        links[lname] = LinkGeometry(lname, tuple(shapes["visual"]), tuple(shapes["collision"]))
    return RobotGeometry(
        name=root.get("name", ""), links=links, materials=materials, missing=tuple(missing or ())
    )


# --- the chain ---------------------------------------------------------------------------------


def chain_links(
    path_or_xml: PathOrXml, base_link: str | None = None, tip_link: str | None = None
) -> ChainLinks:
    """The links moving with the chain ``base_link → tip_link`` of
    :meth:`mrkit.OpenChain.from_urdf` (same defaults), with their home poses in {s} and the body
    each rides on (see the module docstring).

    Examples
    --------
    >>> from mrkit.urdf_geometry import chain_links
    >>> xml = '''<robot name="r"><link name="base"/><link name="arm"/><link name="tool"/>
    ...   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
    ...     <origin xyz="0 0 1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    ...   <joint name="f" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="0.5 0 0"/></joint>
    ... </robot>'''
    >>> cl = chain_links(xml)
    >>> [(l.name, l.body, l.home[:3, 3].tolist()) for l in cl.links]
    [('base', 0, [0.0, 0.0, 0.0]), ('arm', 1, [0.0, 0.0, 1.0]), ('tool', 1, [0.5, 0.0, 1.0])]
    """
    d = _uncoupled_dict(path_or_xml, base_link, tip_link)
    base, tip = str(d["base_link"]), str(d["tip_link"])
    chain_joints = tuple(str(j) for j in d["joint_names"])
    body_of_joint = {j: i + 1 for i, j in enumerate(chain_joints)}
    root, _ = _parse(path_or_xml)
    children: dict[str, list[tuple[str, str, str, _Array]]] = {}
    for j in root.findall("joint"):
        p, c = j.find("parent"), j.find("child")
        if p is None or c is None:
            continue  # the core refused malformed joints above
        jname, jtype = str(j.get("name")), str(j.get("type"))
        children.setdefault(str(p.get("link")), []).append(
            (jname, jtype, str(c.get("link")), _origin(j, f"joint '{jname}'"))
        )
    out: list[ChainLink] = []
    # depth-first from the base: (link, pose in {s}, body, frozen joints)
    stack: list[tuple[str, _Array, int, tuple[str, ...]]] = [(base, np.eye(4), 0, ())]
    while stack:
        name, T, body, frozen = stack.pop()
        out.append(ChainLink(name, body, T, frozen))
        for jname, jtype, child, T_pj in reversed(children.get(name, [])):
            if jname in body_of_joint and not frozen:
                stack.append((child, T @ T_pj, body_of_joint[jname], ()))
            elif jtype == "fixed":
                stack.append((child, T @ T_pj, body, frozen))
            else:
                stack.append((child, T @ T_pj, body, (*frozen, jname)))
    out.sort(key=lambda l: l.body)  # stable: document order within a body
    return ChainLinks(base, tip, chain_joints, tuple(out))
