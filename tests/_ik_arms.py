"""Arms shared by the closed-form IK tests (issue 20): PUMA-type, industrial, oblique and
SCARA-like spherical-wrist arms, and the UR family."""

import numpy as np

import mrkit
from mrkit import robots


def _rev(w, q):
    w = np.asarray(w, float) / np.linalg.norm(w)
    return np.r_[w, -np.cross(w, q)]


def _chain(axes, M_p):
    S = np.array([_rev(w, q) for w, q in axes]).T
    M = np.eye(4)
    M[:3, 3] = M_p
    return mrkit.OpenChain.from_mr(M, S)


def puma():
    """PUMA type (section 6.1.1): axes 1, 2 meet, 2 parallel 3, shoulder offset, wrist at w."""
    w = [0.45, 0.15, 0.43]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 1, 0], [0, 0, 0]),
            ([0, 1, 0], [0, 0, 0.43]),
            ([1, 0, 0], w),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
        ],
        [0.55, 0.15, 0.43],
    )


def kuka():
    """Industrial type: axis 2 offset from axis 1, axes 2 and 3 parallel, spherical wrist."""
    w = [0.9, 0.0, 1.15]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 1, 0], [0.2, 0, 0.4]),
            ([0, 1, 0], [0.2, 0, 0.95]),
            ([1, 0, 0], w),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
        ],
        [1.0, 0.0, 1.15],
    )


def tilted():
    """Axes 2 and 3 meeting, skew to axis 1, an oblique wrist: no textbook geometry."""
    w = np.array([0.3, 0.6, 0.9])
    b = [0.3, 0.0, 0.5]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([1, 0, 0], b),
            ([0, 0.6, 0.8], b),
            ([0, 1, 0], w),
            ([1, 0, 1], w),
            ([0, 1, 1], w),
        ],
        w + [0.1, 0.2, 0.05],
    )


def scara_like():
    """Axes 1 and 2 parallel (skew to 3), spherical wrist."""
    w = [0.7, 0.2, 0.6]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 0, 1], [0.4, 0, 0]),
            ([1, 0, 0], [0.4, 0, 0.3]),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
            ([0, 0, 1], w),
        ],
        [0.7, 0.2, 0.8],
    )


UR10 = dict(L1=0.612, L2=0.5723, H1=0.1273, W1=0.163941, H2=0.1157, W2=0.0922)
UR3 = dict(L1=0.24365, L2=0.21325, H1=0.1519, W1=0.11235, H2=0.08535, W2=0.0819)
ARMS = {
    "ur5": (robots.ur5, "three parallel axes"),
    "ur10": (lambda: robots.ur5(**UR10), "three parallel axes"),
    "ur3": (lambda: robots.ur5(**UR3), "three parallel axes"),
    "puma": (puma, "spherical wrist"),
    "kuka": (kuka, "spherical wrist"),
    "tilted": (tilted, "spherical wrist"),
    "scara_like": (scara_like, "spherical wrist"),
}


def _gap(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi).max(axis=-1)
