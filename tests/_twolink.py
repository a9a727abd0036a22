"""A planar 2R arm in a vertical plane with point masses at the link ends (book eq. 8.9), in
closed form: an independent model for the time-optimal tests and the benchmark."""

from __future__ import annotations

import numpy as np

M1, M2, L1, L2, G = 1.0, 0.8, 1.0, 0.7, 9.81


def mass(q: np.ndarray) -> np.ndarray:
    c2 = np.cos(q[1])
    a = M1 * L1**2 + M2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2)
    b = M2 * (L1 * L2 * c2 + L2**2)
    return np.array([[a, b], [b, M2 * L2**2]])


def coriolis(q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    s2 = np.sin(q[1])
    return np.array(
        [-M2 * L1 * L2 * s2 * (2 * qd[0] * qd[1] + qd[1] ** 2), M2 * L1 * L2 * qd[0] ** 2 * s2]
    )


def gravity(q: np.ndarray) -> np.ndarray:
    c1, c12 = np.cos(q[0]), np.cos(q[0] + q[1])
    return np.array([(M1 + M2) * L1 * G * c1 + M2 * G * L2 * c12, M2 * G * L2 * c12])


def inverse_dynamics(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
    return mass(q) @ qdd + coriolis(q, qd) + gravity(q)


def path_dynamics(path):  # type: ignore[no-untyped-def]
    """dynamics(s) -> (m, c, g, theta', theta'') along a JointPath."""

    def f(s: float):  # type: ignore[no-untyped-def]
        q, dq, ddq = path.evaluate(s)
        Mq = mass(q)
        return Mq @ dq, Mq @ ddq + coriolis(q, dq), gravity(q), dq, ddq

    return f


def chain():  # type: ignore[no-untyped-def]
    """The same arm as an mrkit.OpenChain: joints about z at the origin and at (L1, 0, 0); point
    masses at the link ends (frames {1}, {2} there, inertia diag(0, 0, 0, m, m, m));
    gravity is (0, -G, 0)."""
    import mrkit

    def tf(x: float) -> np.ndarray:
        T = np.eye(4)
        T[0, 3] = x
        return T

    M = tf(L1 + L2)
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -L1, 0]], dtype=float).T
    Mlist = np.array([tf(L1), tf(L2), tf(0.0)])
    Glist = np.array([np.diag([0, 0, 0, M1, M1, M1]), np.diag([0, 0, 0, M2, M2, M2])], dtype=float)
    return mrkit.OpenChain.from_mr(M, S, Mlist, Glist)


GRAVITY = (0.0, -G, 0.0)
