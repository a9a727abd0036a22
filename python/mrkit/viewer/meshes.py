"""A URDF robot's ``<visual>`` shapes as scene nodes, one node per link posed by the chain.

The shapes, their materials and the mesh files (``package://`` resolved) come from
:func:`mrkit.urdf_geometry.load_geometry`; which link rides on which joint, and where it is at
home, from :func:`mrkit.urdf_geometry.chain_links`. At ``theta`` link ``l`` riding on body k is
at ``E_k(theta) M_l`` (:func:`mrkit.viewer.scene_math.motion_transforms`).

Mesh files are read with trimesh keeping the file's own materials (a COLLADA file's colours and
textures, as the Panda's); a URDF ``<material>`` colour, when given, replaces them. A mesh file
that is missing or unreadable is left out and named in :attr:`MeshModel.missing`.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .._optional import require
from ..errors import InvalidInputError
from ..urdf_geometry import Geometry, chain_links, load_geometry
from .scene_math import motion_transforms, quaternion

if TYPE_CHECKING:  # pragma: no cover
    from ..chain import OpenChain

__all__ = ["MeshModel"]

DEFAULT_COLOR = (180, 180, 190)


def _rgb(
    rgba: tuple[float, float, float, float] | None,
) -> tuple[tuple[int, int, int], float | None]:
    if rgba is None:
        return DEFAULT_COLOR, None
    rgb = tuple(int(round(255 * min(max(c, 0.0), 1.0))) for c in rgba[:3])
    return rgb, (None if rgba[3] >= 1.0 else float(rgba[3]))  # type: ignore[return-value]


def _pose(T: np.ndarray) -> dict[str, Any]:
    return dict(position=T[:3, 3], wxyz=quaternion(T[:3, :3]))


class MeshModel:
    """The visual shapes of the links of ``chain`` (built from the URDF at ``path``)."""

    def __init__(
        self,
        scene: Any,
        chain: OpenChain,
        path: str | os.PathLike[str],
        root: str,
        *,
        package_dirs: Sequence[str | os.PathLike[str]] = (),
    ) -> None:
        self.chain = chain
        base, tip = chain.link_names[0], chain.link_names[-1]
        geo = load_geometry(path, package_dirs=package_dirs, meshes="none", skip_missing=True)
        links = chain_links(path, base, tip)
        on_chain = {l.name for l in links.links}
        missing = [
            g.filename
            for name, lg in geo.links.items()
            if name in on_chain
            for g in lg.visuals
            if g.kind == "mesh" and g.path is None
        ]
        self._links: list[tuple[Any, int, np.ndarray]] = []
        for cl in links.links:
            lg = geo.links.get(cl.name)
            if lg is None or not lg.visuals:
                continue
            node = scene.add_frame(f"{root}/links/{cl.name}", show_axes=False)
            for k, g in enumerate(lg.visuals):
                name = f"{root}/links/{cl.name}/visual_{k}"
                if g.kind == "mesh" and g.path is not None:
                    try:
                        self._add_mesh(scene, name, g)
                    except ValueError:
                        missing.append(f"{g.filename} (unreadable)")
                elif g.kind != "mesh":
                    self._add_primitive(scene, name, g)
            self._links.append((node, cl.body, cl.home))
        self.missing: tuple[str, ...] = tuple(str(m) for m in missing)

    @staticmethod
    def _add_primitive(scene: Any, name: str, g: Geometry) -> None:
        color, opacity = _rgb(g.rgba)
        pose = _pose(g.origin)
        if g.kind == "box":
            scene.add_box(name, color=color, dimensions=np.asarray(g.size), opacity=opacity, **pose)
        elif g.kind == "cylinder":
            scene.add_cylinder(
                name, radius=g.radius, height=g.length, color=color, opacity=opacity, **pose
            )
        else:
            scene.add_icosphere(name, radius=g.radius, color=color, opacity=opacity, **pose)

    @staticmethod
    def _add_mesh(scene: Any, name: str, g: Geometry) -> None:
        trimesh = require("trimesh", "drawing URDF meshes")
        try:
            loaded = trimesh.load(str(g.path), force="scene")
        except Exception as e:  # trimesh raises many types for unreadable files
            raise InvalidInputError(f"could not read mesh file {g.path}: {e}") from e
        S = np.diag([*np.asarray(g.scale, dtype=float), 1.0])
        parts = []
        for node in loaded.graph.nodes_geometry:
            T, geom_name = loaded.graph[node]
            m = loaded.geometry[geom_name].copy()
            m.apply_transform(S @ T)
            parts.append(m)
        if not parts:
            raise InvalidInputError(f"mesh file {g.path} holds no triangles")
        color, opacity = _rgb(g.rgba)
        for j, m in enumerate(parts):
            node_name = f"{name}/part_{j}"
            if g.rgba is not None:  # the URDF's colour replaces the file's materials
                scene.add_mesh_simple(
                    node_name,
                    np.asarray(m.vertices),
                    np.asarray(m.faces),
                    color=color,
                    opacity=opacity,
                    **_pose(g.origin),
                )
            else:
                scene.add_mesh_trimesh(node_name, m, **_pose(g.origin))

    def update(self, theta: np.ndarray) -> None:
        E = motion_transforms(self.chain, theta)
        for node, body, home in self._links:
            T = E[body] @ home
            node.position, node.wxyz = T[:3, 3], quaternion(T[:3, :3])
