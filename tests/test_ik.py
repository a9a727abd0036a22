"""Chapter 6: the robust IK solver (mrkit.OpenChain.ik)."""

import numpy as np
import pytest

import mrkit
from kinematics_robots import iiwa, ur5


def rot_angle(Ra, Rb):
    # ||Ra - Rb||_F = 2 sqrt(2) sin(theta / 2): accurate for small angles, unlike arccos
    return 2 * np.arcsin(np.linalg.norm(Ra - Rb) / (2 * np.sqrt(2)))


@pytest.mark.parametrize("make", [ur5, iiwa], ids=["ur5", "iiwa"])
def test_10000_random_reachable_targets_from_random_guesses(make):
    # Issue 3 acceptance: +-pi limits, random reachable targets, random initial guesses:
    # >= 99.9% converge, every solution inside the limits and within 1e-6 of its target.
    c = make()
    n = c.dof
    rng = np.random.default_rng(2024)
    N = 10_000
    truth = rng.uniform(-np.pi, np.pi, (N, n))
    T = c.fk(truth)
    guess = rng.uniform(-np.pi, np.pi, (N, n))
    r = c.ik(T, guess)
    assert r.converged.mean() >= 0.999
    assert np.all(np.abs(r.theta) <= np.pi)
    ok = r.converged
    reached = c.fk(r.theta[ok])
    assert np.abs(reached - T[ok]).max() <= 1e-6
    # the reported errors are the true ones
    pe = np.linalg.norm(reached[:, :3, 3] - T[ok][:, :3, 3], axis=1)
    np.testing.assert_allclose(r.position_error[ok], pe, atol=1e-12)
    assert np.all(r.orientation_error[ok] <= 1e-9) and np.all(r.position_error[ok] <= 1e-9)


def test_round_trip_single_and_batch_equal():
    c = ur5()
    rng = np.random.default_rng(5)
    th = rng.uniform(-np.pi, np.pi, (100, 6))  # >= 64 targets: the parallel path
    T = c.fk(th)
    g = th + rng.normal(0, 0.1, th.shape)
    rb = c.ik(T, g, method="numerical")  # the UR5 has a closed form: test the solver itself
    for k in (0, 17, 99):
        rs = c.ik(T[k], g[k], seed=k, method="numerical")  # target k of a batch uses seed + k
        np.testing.assert_array_equal(rb.theta[k], rs.theta)
        assert rb.converged[k] == rs.converged and rb.iterations[k] == rs.iterations
    np.testing.assert_allclose(c.fk(rb.theta), T, atol=1e-8)
    # from a nearby guess the solver converges to the nearby solution in a few iterations
    assert np.all(rb.restarts == 0) and np.median(rb.iterations) <= 8
    # ... and mostly to the very solution it started near (not always: near an elbow or wrist
    # singularity two solutions are close together)
    near = np.all(np.abs(rb.theta - ((th + np.pi) % (2 * np.pi) - np.pi)) < 1e-6, axis=1)
    assert near.mean() >= 0.9


def test_deterministic_restarts():
    c = iiwa()
    T = c.fk(np.full(7, 0.5))
    a, b = c.ik(T, seed=3), c.ik(T, seed=3)
    np.testing.assert_array_equal(a.theta, b.theta)
    assert a.converged and b.converged


def test_joint_limits_respected_and_wrapping():
    W = ur5(limits=False)
    lim = np.array([[-1.0, 1.0]] * 6)
    c = mrkit.OpenChain.from_mr(W.M, W.Slist, joint_limits=lim)
    rng = np.random.default_rng(8)
    th = rng.uniform(-0.9, 0.9, (200, 6))
    r = c.ik(c.fk(th))
    assert r.converged.mean() > 0.99
    assert np.all(r.theta >= -1.0) and np.all(r.theta <= 1.0)
    # unlimited revolute joints come back in (-pi, pi]
    r2 = W.ik(W.fk(th + 4 * np.pi), th + 4 * np.pi + 0.01)
    assert np.all(r2.theta > -np.pi) and np.all(r2.theta <= np.pi)
    np.testing.assert_allclose(W.fk(r2.theta), W.fk(th), atol=1e-8)
    assert np.mean(np.all(np.abs(r2.theta - th) < 1e-6, axis=1)) >= 0.95


def test_limits_exclude_the_only_solution():
    # one revolute joint limited to [0, 1]; the target needs theta = 2: not converged, the
    # closest configuration inside the limits is the upper limit
    M = np.eye(4)
    M[0, 3] = 1.0
    c = mrkit.OpenChain.from_axes(M, [[0, 0, 1]], joint_limits=[[0.0, 1.0]])
    T = mrkit.OpenChain.from_axes(M, [[0, 0, 1]]).fk([2.0])
    r = c.ik(T, [0.5], max_restarts=3)
    assert not r.converged
    assert r.theta[0] == pytest.approx(1.0)
    assert r.orientation_error == pytest.approx(1.0, abs=1e-9)


def test_prismatic_limits():
    c = mrkit.OpenChain.from_axes(
        np.eye(4),
        [[1, 0, 0], [0, 0, 1]],
        joint_types="PR",
        joint_limits=[[0, 0.5], [-np.pi, np.pi]],
    )
    T = c.fk([0.3, 0.2])
    r = c.ik(T)
    assert r.converged and 0 <= r.theta[0] <= 0.5
    np.testing.assert_allclose(r.theta, [0.3, 0.2], atol=1e-9)


def test_position_only():
    c = ur5()
    p = c.fk(np.array([0.1, -0.7, 1.2, 0.3, 0.9, -0.4]))[:3, 3]
    r = c.ik(p, position_only=True, tol_position=1e-10)
    assert r.converged
    np.testing.assert_allclose(c.fk(r.theta)[:3, 3], p, atol=1e-10)
    # a batch of positions (..., 3) works too
    rb = c.ik(np.stack([p, p]), position_only=True)
    assert rb.theta.shape == (2, 6) and np.all(rb.converged)


def test_tolerances_in_radians_and_metres():
    c = iiwa()
    T = c.fk(np.linspace(-1, 1, 7))
    r = c.ik(T, np.zeros(7), tol_orientation=1e-3, tol_position=1e-3)
    Tr = c.fk(r.theta)
    assert r.converged
    assert rot_angle(Tr[:3, :3], T[:3, :3]) == pytest.approx(r.orientation_error, abs=1e-12)
    assert np.linalg.norm(Tr[:3, 3] - T[:3, 3]) == pytest.approx(r.position_error, abs=1e-12)
    assert r.orientation_error <= 1e-3 and r.position_error <= 1e-3


def test_unreachable_target_is_not_an_error():
    c = ur5()
    T = np.eye(4)
    T[0, 3] = 5.0  # far beyond the UR5's ~1 m reach
    r = c.ik(T, max_restarts=5)
    assert not r.converged and r.restarts == 5
    # the closest configuration: the arm stretched towards the target, ~5 - reach away
    assert 3.9 < r.position_error < 4.3
    assert np.all(np.abs(r.theta) <= np.pi)


def test_budgets():
    c = ur5()
    T = np.eye(4)
    T[0, 3] = 5.0
    r = c.ik(T, max_iterations=50)
    assert r.iterations <= 50 + 1
    r = c.ik(T, timeout=1e-4, max_restarts=10**6, max_iterations=10**9)
    assert not r.converged  # stopped by the time budget, not by the restarts


def test_bad_options_and_guess():
    c = ur5()
    T = c.fk(np.zeros(6))
    with pytest.raises(ValueError, match="tol_position"):
        c.ik(T, tol_position=0.0)
    with pytest.raises(ValueError, match=r"theta0: expected \(6,\)"):
        c.ik(T, np.zeros(5))
    with pytest.raises(ValueError, match="T_target"):
        c.ik(np.zeros((4, 3)))
    with pytest.raises(ValueError, match="timeout"):
        c.ik(T, timeout=-1.0)
    bad = T.copy()
    bad[:3, :3] *= 2
    with pytest.raises(ValueError, match="T_target: not an element of SE"):
        c.ik(bad)
