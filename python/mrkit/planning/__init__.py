"""Motion planning (book chapter 10): collision checking, C-space tools, grid and sampling
planners, potential fields and path smoothing.

Examples
--------
>>> import numpy as np
>>> from mrkit.planning import PlanarArm, rrt_connect, astar
>>> arm = PlanarArm([1.0, 1.0], [[(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)]])
>>> r = rrt_connect(arm, [0.0, -1.0], [1.2, 0.5], budget=1.0, seed=0)
>>> r.success and not any(arm.in_collision(r.path))
True
>>> astar(np.zeros((3, 3), bool), (0, 0), (2, 2)).cost == 2 * 2**0.5
True
"""

from __future__ import annotations

from .collision import (
    Box,
    Capsule,
    CollisionChecker,
    ConvexHull,
    Cylinder,
    Distance,
    Mesh,
    Scene,
    Sphere,
    allowed_from_srdf,
)
from .cspace import (
    GridWorld,
    PlanarArm,
    PointWorld,
    obstacle_image,
    sample_free,
    sample_obstacles,
)
from .grid import GridResult, astar, descend, dijkstra, multires_astar, wavefront
from .potential import PotentialField
from .sampling import PlanResult, prm, prm_star, rrt, rrt_connect, rrt_star
from .smoothing import (
    collision_free,
    optimize_effort,
    path_length,
    resample,
    shortcut,
    smooth_path,
    time_optimal,
)

__all__: list[str] = [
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
    "PointWorld",
    "GridWorld",
    "PlanarArm",
    "obstacle_image",
    "sample_free",
    "sample_obstacles",
    "GridResult",
    "astar",
    "dijkstra",
    "wavefront",
    "descend",
    "multires_astar",
    "PotentialField",
    "PlanResult",
    "rrt",
    "rrt_connect",
    "rrt_star",
    "prm",
    "prm_star",
    "shortcut",
    "path_length",
    "resample",
    "collision_free",
    "smooth_path",
    "time_optimal",
    "optimize_effort",
]
