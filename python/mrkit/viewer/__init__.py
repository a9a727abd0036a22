"""Interactive 3D views of robots in the browser (issue 21), on viser.

``Viewer(chain)`` (or ``chain.show(theta)``) serves the robot on http://127.0.0.1:<free port>/:
URDF meshes with their colours (:meth:`Viewer.from_urdf`) or the book's stick-and-cylinder model,
joint sliders within the limits, the end-effector pose, frames, screw axes, manipulability and
force ellipsoids, twists and wrenches as arrows, labels, and a timeline that plays joint
trajectories, simulation logs and mobile-base paths. ``export_html`` writes a self-contained file.
See ``docs/viewer.md``.

Install with ``pip install "mrkit[viewer]"`` (viser and trimesh).
"""

from __future__ import annotations

from .viewer import Viewer, show

__all__ = ["Viewer", "show"]
