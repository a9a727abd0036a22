"""3xRRR platform (book section 7.1.1): IK on every elbow branch, FK round trips with every
mode closing the loops, FK against the 3xRPR of the elbows, Jacobian against central
differences of FK, statics by virtual work, singularities and bad input."""

import itertools

import numpy as np
import pytest

from mrkit.closed_chains import ThreeRPR, ThreeRRR

BASE = [[0, 0], [4, 0], [1, 3.5]]
PLAT = [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]]


@pytest.fixture(scope="module")
def m():
    return ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])


def closure(m, pose, theta):
    c, s = np.cos(pose[0]), np.sin(pose[0])
    P = np.asarray(pose[1:]) + np.asarray(PLAT) @ np.array([[c, -s], [s, c]]).T
    return np.linalg.norm(P - m.elbows(theta), axis=1) - [1.5, 1.4, 1.6]


def test_round_trip_on_every_branch(m):
    rng = np.random.default_rng(0)
    n = 0
    for _ in range(60):
        q = np.array([rng.uniform(-0.6, 0.6), *rng.uniform([1.2, 0.8], [2.2, 1.6])])
        for br in itertools.product((0, 1), repeat=3):
            if not m.reachable(q, br):
                continue
            th = m.ik(q, br)
            assert np.abs(closure(m, q, th)).max() < 1e-12
            modes = m.fk_all(th)
            assert 1 <= len(modes) <= 6
            assert np.abs(modes - q).max(axis=1).min() < 1e-10
            for mode in modes:
                assert np.abs(closure(m, mode, th)).max() < 1e-10
            # Independent route: the 3xRPR with base points at the elbows.
            rpr = ThreeRPR(m.elbows(th), PLAT)
            np.testing.assert_allclose(rpr.fk_all([1.5, 1.4, 1.6]), modes, atol=1e-12)
            n += 1
    assert n > 100


def test_jacobian_and_statics(m):
    q = np.array([0.2, 1.7, 1.3])
    th = m.ik(q)
    J = m.jacobian(q, th)
    h = 1e-6
    near = lambda t: (lambda s: s[np.argmin(np.abs(s - q).sum(1))])(m.fk_all(t))
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        np.testing.assert_allclose((near(th + e) - near(th - e)) / (2 * h), J[:, k], atol=1e-7)
    F, w = np.array([0.3, -1.0, 2.0]), np.array([0.5, 0.1, -0.7])
    assert abs(m.actuator_torques(q, th, F) @ w - F @ (J @ w)) < 1e-12


def test_singularities(m):
    q = np.array([0.2, 1.7, 1.3])
    th = m.ik(q)
    assert not m.singularity(q, th).any
    # Leg 0 stretched: the elbow on the segment from a_0 to P_0, |a_0 P_0| = l1 + l2.
    P0 = np.array([-0.5, -0.3])
    phi = 0.1
    c, s = np.cos(phi), np.sin(phi)
    u = np.array([np.cos(0.8), np.sin(0.8)])
    p = u * 2.7 - np.array([[c, -s], [s, c]]) @ P0  # P_0 = 2.7 u from a_0 = 0
    pose = np.array([phi, *p])
    th = np.array([0.8, *m.ik(pose, (0, 0, 0))[1:]]) if m.reachable(pose) else None
    assert th is not None
    assert np.abs(closure(m, pose, th)).max() < 1e-12
    sing = m.singularity(pose, th, tol=1e-8)
    assert sing.end_effector and not sing.configuration_space


def test_bad_input(m):
    with pytest.raises(ValueError, match="proximal"):
        ThreeRRR(BASE, PLAT, proximal=[1.0, -1.0, 1.0], distal=[1, 1, 1])
    with pytest.raises(ValueError, match="base_points"):
        ThreeRRR([[0, 0], [0, 0], [1, 1]], PLAT, proximal=[1, 1, 1], distal=[1, 1, 1])
    with pytest.raises(ValueError, match="out of reach"):
        m.ik([0.0, 30.0, 30.0])
    with pytest.raises(ValueError, match="branches"):
        m.ik([0.2, 1.7, 1.3], branches=(0, 2, 0))
    assert m.fk_all([np.pi, 0.0, 0.0]).shape[1] == 3
