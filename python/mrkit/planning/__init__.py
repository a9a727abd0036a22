"""Motion planning (book chapter 10): collision checking, C-space tools, grid and sampling
planners, potential fields and path smoothing."""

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
]
