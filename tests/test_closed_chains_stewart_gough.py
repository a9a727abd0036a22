"""Stewart-Gough platform (book sections 7.1.2, 7.3.2): IK/FK round trips on random poses,
the multi-start search, Jacobians against central differences of FK, statics by virtual work,
singularities and bad input."""

import numpy as np
import pytest

from mrkit import se3
from mrkit.closed_chains import StewartGough


@pytest.fixture(scope="module")
def sg():
    return StewartGough.symmetric(1.0, 0.6, 0.2, 0.25)


def random_poses(rng, n, amp=0.25):
    xi = rng.uniform(-amp, amp, (n, 6))
    xi[:, 5] += 1.0
    return se3.exp(xi)


def test_ik_closed_form_and_batch(sg):
    rng = np.random.default_rng(0)
    T = random_poses(rng, 50)
    L = sg.ik(T)
    assert L.shape == (50, 6)
    a, b = sg.base_anchors, sg.platform_anchors
    ref = np.linalg.norm(T[:, None, :3, 3] + np.einsum("nij,kj->nki", T[:, :3, :3], b) - a, axis=-1)
    np.testing.assert_allclose(L, ref, rtol=0, atol=1e-14)
    assert sg.ik(T.reshape(5, 10, 4, 4)).shape == (5, 10, 6)


def test_fk_round_trip_random_poses(sg):
    rng = np.random.default_rng(1)
    T = random_poses(rng, 300)
    L = sg.ik(T)
    guess = T @ se3.exp(rng.uniform(-0.05, 0.05, (300, 6)))
    r = sg.fk(L, guess)
    assert r.T.shape == (300, 4, 4) and r.converged.all()
    assert np.abs(r.T - T).max() < 1e-10
    assert r.residual.max() < 2e-12 and r.iterations.max() <= 8  # 1e-12 x the longest leg
    # From the default guess (the home pose) the working assembly is reached too.
    one = sg.fk(L[0])
    assert one.converged and np.abs(one.T - T[0]).max() < 1e-10


def test_fk_cannot_close(sg):
    r = sg.fk(np.full(6, 0.05))
    assert not r.converged and r.residual > 1e-3
    assert np.all(np.isfinite(r.T))
    s = sg.fk_solutions(np.full(6, 0.05), starts=30)
    assert s.count == 0 and s.poses.shape == (0, 4, 4)


def test_fk_solutions(sg):
    T = se3.exp([0.1, -0.05, 0.2, 0.05, -0.05, 1.1])
    L = sg.ik(T)
    s = sg.fk_solutions(L, starts=300, seed=3)
    assert s.count == len(s.poses) >= 2 and s.converged_starts >= s.count
    assert min(np.abs(P - T).max() for P in s.poses) < 1e-9
    np.testing.assert_allclose(sg.ik(s.poses), np.broadcast_to(L, (s.count, 6)), atol=1e-10)
    # Pairwise distinct, and closed under the mirror in the (planar) base plane.
    flat = s.poses.reshape(s.count, -1)
    d = np.abs(flat[:, None] - flat[None]).max(-1) + np.eye(s.count)
    assert d.min() > 1e-6
    M = np.diag([1.0, 1.0, -1.0, 1.0])
    for P in s.poses:
        assert min(np.abs(Q - M @ P @ M).max() for Q in s.poses) < 1e-8
    # Reproducible for a seed.
    again = sg.fk_solutions(L, starts=300, seed=3)
    np.testing.assert_array_equal(again.poses, s.poses)


def test_jacobian_against_central_differences_of_fk(sg):
    T = se3.exp([0.1, 0.05, -0.2, 0.03, 0.02, 1.05])
    L = sg.ik(T)
    for frame in ("space", "body"):
        J = sg.jacobian(T, frame)
        h = 1e-6
        for k in range(6):
            e = np.zeros(6)
            e[k] = h
            Tp = sg.fk(L + e, T).T
            Tm = sg.fk(L - e, T).T
            if frame == "space":
                V = se3.log(Tp @ se3.inverse(Tm)) / (2 * h)
            else:
                V = se3.log(se3.inverse(Tm) @ Tp) / (2 * h)
            np.testing.assert_allclose(V, J[:, k], atol=1e-6)
        np.testing.assert_allclose(J @ sg.inverse_jacobian(T, frame), np.eye(6), atol=1e-10)
    np.testing.assert_allclose(
        sg.jacobian(T, "body"), se3.adjoint(se3.inverse(T)) @ sg.jacobian(T), atol=1e-10
    )


def test_statics_by_virtual_work(sg):
    rng = np.random.default_rng(4)
    T = random_poses(rng, 20)
    tau = rng.normal(size=(20, 6))
    ldot = rng.normal(size=(20, 6))
    for frame in ("space", "body"):
        F = sg.wrench(T, tau, frame)
        V = np.einsum("nij,nj->ni", sg.jacobian(T, frame), ldot)
        np.testing.assert_allclose(np.sum(tau * ldot, -1), np.sum(F * V, -1), atol=1e-10)
        np.testing.assert_allclose(sg.leg_forces(T, F, frame), tau, atol=1e-9)
    # Body and space wrenches are related by the adjoint transpose.
    np.testing.assert_allclose(
        sg.wrench(T, tau, "body"),
        np.einsum("nji,nj->ni", se3.adjoint(T), sg.wrench(T, tau)),
        atol=1e-12,
    )


def test_singularities(sg):
    T = se3.exp([0, 0, 0, 0, 0, 1.0])
    assert not sg.singularity(T).any
    flat = se3.exp([0, 0, 0.3, 0, 0, 0.0])  # platform in the base plane: legs coplanar
    s = sg.singularity(flat)
    assert s.actuator and not s.configuration_space and not s.end_effector
    with pytest.raises(ValueError, match="actuator singularity"):
        sg.jacobian(flat)
    with pytest.raises(ValueError, match="actuator singularity"):
        sg.leg_forces(flat, np.zeros(6))
    twist = se3.exp([0, 0, np.pi / 2, 0, 0, 1.0])  # the symmetric design's rotational singularity
    near = se3.exp([0, 0, np.pi / 2 - 0.2, 0, 0, 1.0])
    s = sg.singularity(np.stack([twist, near]))
    assert s.actuator.tolist() == [True, False]


def test_bad_input(sg):
    a, b = sg.base_anchors, sg.platform_anchors
    a2, b2 = a.copy(), b.copy()
    a2[1], b2[1] = a2[0], b2[0]
    with pytest.raises(ValueError, match="coinciding"):
        StewartGough(a2, b2)
    with pytest.raises(ValueError, match="one line"):
        StewartGough(np.column_stack([np.arange(6.0), np.zeros(6), np.zeros(6)]), b)
    with pytest.raises(ValueError, match="base_anchors"):
        StewartGough(a[:5], b)
    with pytest.raises(ValueError, match="NaN"):
        StewartGough(np.where(np.eye(6, 3) > 0, np.nan, a), b)
    with pytest.raises(ValueError, match="lengths"):
        sg.fk(-np.ones(6))
    with pytest.raises(ValueError, match="lengths"):
        sg.fk(np.full(6, np.nan))
    with pytest.raises(ValueError, match="T"):
        sg.ik(np.ones((4, 4)))
    with pytest.raises(ValueError, match="guess"):
        sg.fk(np.ones(6), guess=np.ones((4, 4)))
    with pytest.raises(ValueError, match="frame"):
        sg.jacobian(np.eye(4), frame="world")
    with pytest.raises(ValueError, match="starts"):
        sg.fk_solutions(np.ones(6), starts=0)
    with pytest.raises(TypeError):
        sg.ik("identity")
