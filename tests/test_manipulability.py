"""Chapter 5: manipulability and force ellipsoids, singular values, rank, statics."""

import numpy as np
import pytest

import mrkit
from kinematics_robots import iiwa, ur5


def planar_2r(L1=1.0, L2=1.0):
    M = np.eye(4)
    M[0, 3] = L1 + L2
    return mrkit.OpenChain.from_axes(M, [[0, 0, 1], [0, 0, 1]], [[0, 0, 0], [L1, 0, 0]])


@pytest.mark.parametrize("frame", ["space", "body"])
@pytest.mark.parametrize("part", ["angular", "linear", "position"])
def test_ellipsoid_matches_eigendecomposition(frame, part):
    c = ur5()
    t = np.random.default_rng(0).uniform(-np.pi, np.pi, 6)
    if part == "position":
        J = c.jacobian_position(t)
    else:
        J = c.jacobian(t, frame)[:3] if part == "angular" else c.jacobian(t, frame)[3:]
    A = J @ J.T
    lam = np.sort(np.linalg.eigvalsh(A))[::-1]
    e = c.manipulability_ellipsoid(t, frame, part)
    np.testing.assert_allclose(e.eigenvalues, lam, rtol=1e-12)
    np.testing.assert_allclose(e.semi_axes, np.sqrt(lam), rtol=1e-12)
    assert e.mu1 == pytest.approx(np.sqrt(lam[0] / lam[2]), rel=1e-12)
    assert e.mu2 == pytest.approx(e.mu1**2, rel=1e-12)
    assert e.mu3 == pytest.approx(np.sqrt(np.linalg.det(A)), rel=1e-10)
    # each direction is an eigenvector with its semi-axis: A v = lambda v
    for k in range(3):
        v = e.directions[:, k]
        np.testing.assert_allclose(A @ v, e.semi_axes[k] ** 2 * v, atol=1e-12)
    f = c.force_ellipsoid(t, frame, part)
    np.testing.assert_allclose(f.semi_axes, 1 / np.sqrt(lam[::-1]), rtol=1e-12)
    assert f.mu1 == pytest.approx(e.mu1) and f.mu2 == pytest.approx(e.mu2)
    assert f.mu3 == pytest.approx(1 / e.mu3, rel=1e-10)
    for k in range(3):  # the longest force axis is the shortest velocity axis
        v = f.directions[:, k]
        np.testing.assert_allclose(np.linalg.solve(A, v), f.semi_axes[k] ** 2 * v, atol=1e-9)


def test_planar_2r_closed_form():
    # Position Jacobian of a planar 2R with unit links: det J_xy = L1 L2 sin(theta2); the xy
    # ellipsoid has semi-axes sigma_1, sigma_2 with sigma_1 sigma_2 = |sin theta2| and the z axis
    # is degenerate (the arm cannot move out of its plane).
    c = planar_2r()
    t = np.array([0.4, 1.1])
    e = c.manipulability_ellipsoid(t, part="position")
    assert e.semi_axes[2] == pytest.approx(0.0, abs=1e-15)
    assert e.semi_axes[0] * e.semi_axes[1] == pytest.approx(abs(np.sin(1.1)), rel=1e-12)
    assert np.isinf(e.mu1) and np.isinf(e.mu2)
    assert e.mu3 == 0.0
    assert np.all(np.isinf(c.force_ellipsoid(t, part="position").semi_axes[:1]))


def test_batched_ellipsoid():
    c = iiwa()
    th = np.random.default_rng(1).uniform(-1, 1, (5, 7))
    e = c.manipulability_ellipsoid(th, "body", "linear")
    assert e.semi_axes.shape == (5, 3) and e.directions.shape == (5, 3, 3) and e.mu2.shape == (5,)
    one = c.manipulability_ellipsoid(th[3], "body", "linear")
    np.testing.assert_array_equal(e.semi_axes[3], one.semi_axes)
    assert e.mu2[3] == one.mu2


def test_singular_values_and_rank():
    c = ur5()
    t = np.random.default_rng(2).uniform(-np.pi, np.pi, 6)
    for frame in ("space", "body"):
        np.testing.assert_allclose(
            c.singular_values(t, frame),
            np.linalg.svd(c.jacobian(t, frame), compute_uv=False),
            rtol=1e-12,
        )
    assert c.rank(t) == 6 and not c.is_singular(t)
    # UR5 singularities: wrist (theta5 = 0, joints 4 and 6 parallel), elbow (theta3 = 0)
    for s in ([0.3, -0.5, 1.0, 0.2, 0.0, 0.4], [0.3, -0.5, 0.0, 0.2, 0.7, 0.4]):
        assert c.rank(s) == 5 and c.is_singular(s)
    # the singular values of a batch
    assert c.singular_values(np.zeros((3, 6))).shape == (3, 6)


def test_rank_of_redundant_arm_and_tolerance():
    c = iiwa()
    assert c.rank(np.zeros(7)) == 3  # exercise 5.1(c)
    assert c.rank(np.full(7, 0.3)) == 6 and not c.is_singular(np.full(7, 0.3))
    assert c.rank(np.full(7, 0.3), tol=10.0) < 6
    with pytest.raises(ValueError, match="tol"):
        c.rank(np.zeros(7), tol=-1.0)


def test_joint_torques_virtual_work():
    # tau . dtheta = F . V for V = J dtheta, in either frame (eq. 5.25)
    c = iiwa()
    rng = np.random.default_rng(3)
    t, dt, F = rng.normal(size=7), rng.normal(size=7), rng.normal(size=6)
    for frame in ("space", "body"):
        tau = c.joint_torques(t, F, frame)
        V = c.jacobian(t, frame) @ dt
        assert tau @ dt == pytest.approx(F @ V, rel=1e-12)
    # a body wrench and the same wrench in {s} need the same torques: F_s = Ad_Tbs^T F_b
    T = c.fk(t)
    R, p = T[:3, :3], T[:3, 3]
    P = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    Ad = np.block([[R, np.zeros((3, 3))], [P @ R, R]])
    Fs = np.linalg.solve(Ad.T, F)
    np.testing.assert_allclose(c.joint_torques(t, Fs), c.joint_torques(t, F, "body"), atol=1e-12)
    # broadcasting over a batch of configurations
    assert c.joint_torques(np.zeros((4, 7)), F).shape == (4, 7)
    with pytest.raises(ValueError, match="wrench"):
        c.joint_torques(t, np.ones(5))


def test_bad_part_and_frame():
    c = ur5()
    with pytest.raises(ValueError, match="part"):
        c.manipulability_ellipsoid(np.zeros(6), part="twist")
    with pytest.raises(ValueError, match="frame"):
        c.singular_values(np.zeros(6), frame="world")
