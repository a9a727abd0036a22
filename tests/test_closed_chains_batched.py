"""Batched forward kinematics of the closed chains: every element of a batch equals the
single-element call (which the other test files check against independent computations),
padding is zero and counted, batch shapes are kept, and bad batches raise naming the argument."""

import numpy as np
import pytest

from mrkit.closed_chains import Delta, FourBar, LoopChain, ThreeRPR, ThreeRRR

BASE = [[0, 0], [4, 0], [1, 3.5]]
PLAT = [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]]


def random_poses(rng, shape):
    return np.stack(
        [
            rng.uniform(-np.pi, np.pi, shape),
            rng.uniform(0.5, 3.0, shape),
            rng.uniform(0.5, 2.5, shape),
        ],
        axis=-1,
    )


def check_modes(r, single, batch, K):
    assert r.poses.shape == batch + (K, 3) and np.shape(r.count) == batch
    for idx in np.ndindex(*batch):
        ref = single(idx)
        assert r.count[idx] == len(ref)
        np.testing.assert_array_equal(r.solutions(idx), ref)
        assert np.all(r.poses[idx][len(ref) :] == 0)
        np.testing.assert_array_equal(r.valid[idx], np.arange(K) < len(ref))


def test_three_rpr_fk_modes_equals_fk_all_per_element():
    m = ThreeRPR(BASE, PLAT)
    rng = np.random.default_rng(3)
    q = random_poses(rng, (4, 5))
    L = m.ik(q)
    L[0, 0] = [0.01, 0.01, 0.01]  # no assembly: count 0, zero rows
    r = m.fk_modes(L)
    check_modes(r, lambda i: m.fk_all(L[i]), (4, 5), 6)
    assert r.count[0, 0] == 0
    # The generating pose is among the modes of every other element.
    for idx in np.ndindex(4, 5):
        if idx != (0, 0):
            d = np.abs(np.angle(np.exp(1j * (r.solutions(idx)[:, 0] - q[idx][0]))))
            assert np.min(d + np.abs(r.solutions(idx)[:, 1:] - q[idx][1:]).max(axis=1)) < 1e-9
    one = m.fk_modes(L[1, 1])
    assert one.poses.shape == (6, 3) and isinstance(one.count, int)
    assert m.fk_modes(np.zeros((0, 3))).poses.shape == (0, 6, 3)


def test_three_rrr_fk_modes_equals_fk_all_per_element():
    m = ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])
    rng = np.random.default_rng(4)
    th = []
    while len(th) < 12:
        q = random_poses(rng, ())
        if m.reachable(q):
            th.append(m.ik(q))
    th = np.array(th).reshape(3, 4, 3)
    r = m.fk_modes(th)
    check_modes(r, lambda i: m.fk_all(th[i]), (3, 4), 6)
    assert np.all(r.count >= 1)


def test_delta_fk_modes_equals_fk_per_element():
    d = Delta(0.2, 0.05, 0.5, 0.6)
    rng = np.random.default_rng(5)
    p = rng.uniform([-0.3, -0.3, -1.0], [0.3, 0.3, -0.2], (200, 3))
    p = p[d.reachable(p)][:10]
    th = d.ik(p)
    th[3] = 0.0  # arms horizontal: the sphere centres are farther apart than the forearms reach
    r = d.fk_modes(th)
    check_modes(r, lambda i: d.fk(th[i]), (10,), 2)
    assert r.count[3] == 0
    keep = np.arange(10) != 3
    np.testing.assert_allclose(r.poses[keep, 0], p[keep], atol=1e-12)
    # The batched Jacobian defaults p to the lower solution of each element.
    J = d.jacobian(th[keep])
    np.testing.assert_allclose(
        J, np.array([d.jacobian(t, q) for t, q in zip(th[keep], p[keep])]), atol=1e-12
    )
    with pytest.raises(ValueError, match="theta: the loops cannot be closed"):
        d.jacobian(th)


def four_bar_loop():
    """The four-bar (4, 1, 3.5, 3) as one planar loop of four revolute joints, assembled at
    input angle 0.7 on branch 0."""
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    s = fb.fk(0.7)
    A = np.array([np.cos(0.7), np.sin(0.7)])
    B = A + 3.5 * np.array([np.cos(s.theta_coupler[0]), np.sin(s.theta_coupler[0])])
    rz = lambda q: [0, 0, 1, q[1], -q[0], 0]
    lc = LoopChain(
        [rz([0, 0]), rz(A), rz(B), rz([4, 0])],
        loops=[[0, 1, 2, 3]],
        actuated=[0],
        end_effector=([0, 1], np.eye(4)),
        planar=True,
    )
    return fb, s, lc


def test_loop_chain_is_batched_over_leading_axes():
    fb, s, lc = four_bar_loop()
    th = np.zeros((2, 3, 4))
    th[..., 0] = np.linspace(-0.3, 0.3, 6).reshape(2, 3)
    r = lc.solve_passive(th)
    assert (
        r.theta.shape == (2, 3, 4)
        and r.converged.shape == (2, 3)
        and r.iterations.dtype == np.int64
    )
    for idx in np.ndindex(2, 3):
        one = lc.solve_passive(th[idx])
        np.testing.assert_array_equal(r.theta[idx], one.theta)
        assert r.converged[idx] == one.converged and r.residual[idx] == one.residual
        # The output angle agrees with the four-bar's closed form (relative angles add up).
        th4 = s.theta_output[0] + r.theta[idx][:3].sum()
        assert abs(th4 - fb.fk(0.7 + th[idx][0]).theta_output[0]) < 1e-10
    q = r.theta
    for name, tail in [
        ("closure", (3,)),
        ("constraint_jacobian", (3, 4)),
        ("passive_jacobian", (3, 1)),
        ("forward_jacobian", (6, 1)),
        ("end_effector", (4, 4)),
    ]:
        f = getattr(lc, name)
        out = f(q)
        assert out.shape == (2, 3) + tail, name
        np.testing.assert_array_equal(out[1, 2], f(q[1, 2]))
    sing = lc.singularity(q)
    assert sing.actuator.shape == (2, 3) and not sing.actuator.any()
    with pytest.raises(ValueError, match=r"theta: expected \(\.\.\., 4\) joint values"):
        lc.closure(np.zeros((2, 5)))


def test_bad_batches_name_the_argument():
    m = ThreeRPR(BASE, PLAT)
    with pytest.raises(ValueError, match=r"lengths: expected \(3,\) leg lengths.*fk_modes"):
        m.fk_all(np.ones((2, 3)))
    with pytest.raises(ValueError, match=r"lengths: expected \(\.\.\., 3\) leg lengths"):
        m.fk_modes(np.ones((2, 4)))
    with pytest.raises(ValueError, match="lengths"):
        m.fk_modes([[1.0, 1.0, np.nan]])
    mr = ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])
    with pytest.raises(ValueError, match="batch shapes differ"):
        mr.jacobian(np.zeros((2, 3)), np.zeros((3, 3)))
    with pytest.raises(ValueError, match="theta"):
        Delta(0.2, 0.05, 0.3, 0.8).fk(np.zeros((2, 3)))
