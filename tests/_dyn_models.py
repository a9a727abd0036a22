"""Robots shared by the dynamics tests: the reference's 3-link example, the MR course's UR5
(book Example 4.5 kinematics with the course's link inertias) and random chains."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

import mrkit


def ur5_lists() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M, Slist, Mlist, Glist) of the UR5 used with the MR library (course parameters)."""
    Mlist = np.array(
        [
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]],
            [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]],
            [[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0.14225], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 1, 0, 0.093], [0, 0, 1, 0], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.09465], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 0, 1, 0.0823], [0, -1, 0, 0], [0, 0, 0, 1]],
        ],
        dtype=float,
    )
    Glist = np.array(
        [
            np.diag([0.010267495893, 0.010267495893, 0.00666, 3.7, 3.7, 3.7]),
            np.diag([0.22689067591, 0.22689067591, 0.0151074, 8.393, 8.393, 8.393]),
            np.diag([0.049443313556, 0.049443313556, 0.004095, 2.275, 2.275, 2.275]),
            np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
            np.diag([0.111172755531, 0.111172755531, 0.21942, 1.219, 1.219, 1.219]),
            np.diag([0.0171364731454, 0.0171364731454, 0.033822, 0.1879, 0.1879, 0.1879]),
        ]
    )
    Slist = np.array(
        [
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 1, 0, 1],
            [1, 0, 0, 0, -1, 0],
            [0, -0.089159, -0.089159, -0.089159, -0.10915, 0.005491],
            [0, 0, 0, 0, 0.81725, 0],
            [0, 0, 0.425, 0.81725, 0, 0.81725],
        ],
        dtype=float,
    )
    M = np.linalg.multi_dot(list(Mlist))
    return M, Slist, Mlist, Glist


def arm3_lists() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The first three UR5 links (the reference docstrings' 3-link robot with unit axes)."""
    Mlist = np.array(
        [
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]],
            [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]],
            [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.14225], [0, 0, 0, 1]],
        ],
        dtype=float,
    )
    Glist = np.array(
        [
            np.diag([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7]),
            np.diag([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393]),
            np.diag([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275]),
        ]
    )
    Slist = np.array(
        [[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.089159, 0, 0], [0, 1, 0, -0.089159, 0, 0.425]],
        dtype=float,
    ).T
    M = np.linalg.multi_dot(list(Mlist))
    return M, Slist, Mlist, Glist


def random_transform(rng: np.random.Generator, scale: float = 0.5) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    T[:3, 3] = rng.normal(scale=scale, size=3)
    return T


def random_inertia(rng: np.random.Generator) -> np.ndarray:
    """A random valid spatial inertia whose frame is not at the centre of mass."""
    m = rng.uniform(0.5, 3.0)
    sides = rng.uniform(0.05, 0.5, size=3)
    R = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
    Ic = R @ mrkit.inertia.box(m, *sides) @ R.T
    return mrkit.inertia.spatial_inertia(m, rng.normal(scale=0.1, size=3), Ic)


def random_lists(rng: np.random.Generator, n: int, prismatic: bool = True):
    """(M, Slist, Mlist, Glist) of a random n-joint chain (some joints prismatic)."""
    Mlist = np.array([random_transform(rng) for _ in range(n + 1)])
    S = np.zeros((6, n))
    for i in range(n):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        if prismatic and i % 3 == 2:
            S[3:, i] = w
        else:
            q = rng.normal(scale=0.5, size=3)
            S[:3, i] = w
            S[3:, i] = -np.cross(w, q)
    Glist = np.array([random_inertia(rng) for _ in range(n)])
    M = np.linalg.multi_dot(list(Mlist))
    return M, S, Mlist, Glist


def chain(lists) -> mrkit.OpenChain:
    M, S, Mlist, Glist = lists
    return mrkit.OpenChain.from_mr(M, S, Mlist, Glist)
