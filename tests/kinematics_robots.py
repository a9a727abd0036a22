"""Robots of the book and of the exercises, built from their text (shared by the kinematics tests)."""

from __future__ import annotations

import numpy as np

import mrkit

PI_LIMITS = np.pi


def ur5(limits: bool = True) -> mrkit.OpenChain:
    """The UR5 of book Example 4.5 (W1=0.109, W2=0.082, L1=0.425, L2=0.392, H1=0.089, H2=0.095 m),
    from its joint axes and points at the home configuration of Figure 4.11."""
    W1, W2, L1, L2, H1, H2 = 0.109, 0.082, 0.425, 0.392, 0.089, 0.095
    M = np.array([[-1, 0, 0, L1 + L2], [0, 0, 1, W1 + W2], [0, 1, 0, H1 - H2], [0, 0, 0, 1]], float)
    axes = [[0, 0, 1], [0, 1, 0], [0, 1, 0], [0, 1, 0], [0, 0, -1], [0, 1, 0]]
    points = [
        [0, 0, 0],
        [0, 0, H1],
        [L1, 0, H1],
        [L1 + L2, 0, H1],
        [L1 + L2, W1, 0],
        [L1 + L2, 0, H1 - H2],
    ]
    lim = np.tile([-np.pi, np.pi], (6, 1)) if limits else None
    return mrkit.OpenChain.from_axes(M, axes, points, "RRRRRR", joint_limits=lim)


def iiwa(limits: bool = True) -> mrkit.OpenChain:
    """The KUKA LBR iiwa of practice exercises 4.1 and 5.1 (L1=0.34, L2=0.4, L3=0.4, L4=0.15 m):
    joints 1, 3, 5, 7 about z_s through the origin; joints 2, 4, 6 about x_s at heights L1,
    L1+L2, L1+L2+L3 (the axis direction used by the printed solutions 4.1 and 5.1); {b} aligned
    with {s} at height L1+L2+L3+L4."""
    L1, L2, L3, L4 = 0.34, 0.4, 0.4, 0.15
    M = np.eye(4)
    M[2, 3] = L1 + L2 + L3 + L4
    z, x = [0, 0, 1], [1, 0, 0]
    axes = [z, x, z, x, z, x, z]
    points = [
        [0, 0, 0],
        [0, 0, L1],
        [0, 0, 0],
        [0, 0, L1 + L2],
        [0, 0, 0],
        [0, 0, L1 + L2 + L3],
        [0, 0, 0],
    ]
    lim = np.tile([-np.pi, np.pi], (7, 1)) if limits else None
    return mrkit.OpenChain.from_axes(M, axes, points, joint_limits=lim)
