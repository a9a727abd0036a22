"""The book's stick-and-cylinder model of an open chain as scene nodes (figure 4.3's style).

Revolute joints are cylinders along their current axes, prismatic joints boxes (the sleeve, fixed
to the previous link) along their directions, links are rods from {s}'s origin through the
joints to {b}'s origin. Where each joint sits is :func:`mrkit.plot.chain_geometry`'s choice, the
same as the matplotlib drawing's, so both pictures agree.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..plot import _CYL_LENGTH, _CYL_RADIUS, chain_geometry
from .scene_math import quaternion, segment_pose, z_to

if TYPE_CHECKING:  # pragma: no cover
    from ..chain import OpenChain

__all__ = ["StickModel"]

REVOLUTE_COLOR = (143, 168, 200)
PRISMATIC_COLOR = (217, 164, 65)
LINK_COLOR = (60, 60, 60)
_ROD_RADIUS = 0.012  # times the robot's extent L


class StickModel:
    """The nodes ``<root>/sticks/joint_i`` and ``<root>/sticks/rod_k``, posed by :meth:`update`."""

    def __init__(self, scene: Any, chain: OpenChain, root: str, size: float = 1.0) -> None:
        self.chain = chain
        g = chain_geometry(chain)
        self.scale = g.scale
        L = g.scale * size
        self._joints = []
        for i, kind in enumerate(g.joint_types):
            name = f"{root}/sticks/joint_{i + 1}"
            if kind == "revolute":
                h = scene.add_cylinder(
                    name,
                    radius=_CYL_RADIUS * L,
                    height=_CYL_LENGTH * L,
                    color=REVOLUTE_COLOR,
                )
            else:
                half = 1.2 * _CYL_RADIUS * L
                h = scene.add_box(
                    name,
                    color=PRISMATIC_COLOR,
                    dimensions=(2 * half, 2 * half, 1.4 * _CYL_LENGTH * L),
                )
            self._joints.append(h)
        self._rods = [
            scene.add_cylinder(
                f"{root}/sticks/rod_{k}",
                radius=_ROD_RADIUS * L,
                height=1.0,
                color=LINK_COLOR,
                radial_segments=12,
            )
            for k in range(len(g.link_points) - 1)
        ]

    def update(self, theta: np.ndarray) -> None:
        g = chain_geometry(self.chain, theta)
        for h, p, a in zip(self._joints, g.joint_points, g.joint_axes):
            h.position = p
            h.wxyz = quaternion(z_to(a))
        pts = g.link_points
        for k, h in enumerate(self._rods):
            centre, wxyz, length = segment_pose(pts[k], pts[k + 1])
            h.visible = length > 1e-9 * self.scale
            h.position, h.wxyz = centre, wxyz
            h.scale = (1.0, 1.0, max(length, 1e-9 * self.scale))
