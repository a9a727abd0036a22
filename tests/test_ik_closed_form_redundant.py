"""Closed-form IK of 7R arms with a spherical wrist and one redundant joint (issue 20): the iiwa
of practice exercise 4.1 and the WAM of Example 4.6, with the redundant joint fixed at a given
value. Checked by forward kinematics, against the generating configurations, and against the
numerical IK of the 6R chain left when the joint is fixed."""

import numpy as np
import pytest

import mrkit
from _ik_arms import _gap
from mrkit import robots

ARMS7 = {"iiwa": robots.iiwa, "wam7": robots.wam7}


@pytest.mark.parametrize("name", list(ARMS7))
def test_all_solutions_for_the_fixed_joint(name):
    chain = ARMS7[name]()
    assert chain.ik_closed_form == "spherical wrist"
    j = chain.ik_redundant_joint
    assert j == 2
    rng = np.random.default_rng(20)
    counts = []
    for _ in range(40):
        th = rng.uniform(-np.pi, np.pi, 7)
        T = chain.fk(th)
        sols = chain.ik_all(T, redundancy=th[j])
        assert sols.ndim == 2 and sols.shape[1] == 7 and 1 <= len(sols) <= 8
        assert np.all(sols[:, j] == th[j])
        for s in sols:
            assert np.abs(chain.fk(s) - T).max() <= 1e-10
        assert _gap(sols, th).min() < 1e-7
        for i in range(len(sols)):
            assert np.all(_gap(np.delete(sols, i, axis=0), sols[i]) > 1e-7)
        counts.append(len(sols))
    assert max(counts) == 8


def _held(chain, j, q):
    """The 6R chain of the other joints with joint j fixed at q, built with the reference
    ``modern_robotics``: S'_k = [Ad_{e_j}] S_k (k > j), M' = e_j M, e_j = exp([S_j] q)."""
    import modern_robotics as mr

    S = chain.Slist
    e = mr.MatrixExp6(mr.VecTose3(S[:, j] * q))
    cols = [S[:, k] if k < j else mr.Adjoint(e) @ S[:, k] for k in range(7) if k != j]
    return mrkit.OpenChain.from_mr(e @ chain.M, np.array(cols).T)


@pytest.mark.parametrize("name", list(ARMS7))
def test_contains_every_numerical_solution_with_the_joint_held(name):
    chain = ARMS7[name]()
    j = chain.ik_redundant_joint
    rng = np.random.default_rng(21)
    for _ in range(2):
        th = rng.uniform(-np.pi, np.pi, 7)
        T = chain.fk(th)
        sols = chain.ik_all(T, redundancy=th[j])
        held = _held(chain, j, th[j])
        guesses = rng.uniform(-np.pi, np.pi, (1000, 6))
        targets = np.broadcast_to(T, (1000, 4, 4)).copy()
        r = held.ik(targets, guesses, max_restarts=0, method="numerical")
        found = np.insert(r.theta[r.converged], j, th[j], axis=1)
        assert len(found) > 100
        for t in found:
            assert _gap(sols, t).min() < 1e-6
        # several of the closed-form solutions are found from random guesses
        assert sum(_gap(found, s).min() < 1e-6 for s in sols) >= 2
        # the held chain's own closed form agrees
        six = held.ik_all(T)
        assert len(six) == len(sols)
        for s in six:
            assert _gap(sols, np.insert(s, j, th[j])).min() < 1e-9


def test_other_redundant_joint_and_limits():
    iiwa = robots.iiwa()
    rng = np.random.default_rng(22)
    th = rng.uniform(-np.pi, np.pi, 7)
    T = iiwa.fk(th)
    sols = iiwa.ik_all(T, redundancy=th[0], redundant_joint=0)
    assert np.all(sols[:, 0] == th[0]) and _gap(sols, th).min() < 1e-7
    assert max(np.abs(iiwa.fk(s) - T).max() for s in sols) <= 1e-10
    # the elbow (joint 4) leaves three shoulder axes through one point: no closed form
    with pytest.raises(ValueError, match="redundant_joint"):
        iiwa.ik_all(T, redundancy=th[3], redundant_joint=3)
    # a fixed value outside its limits: no solution; shifted by 2pi into them when that fits
    lim = mrkit.OpenChain.from_mr(iiwa.M, iiwa.Slist, joint_limits=np.tile([-np.pi, np.pi], (7, 1)))
    assert lim.ik_all(T, redundancy=th[2] + 2 * np.pi).shape[0] == len(sols)
    narrow = mrkit.OpenChain.from_mr(iiwa.M, iiwa.Slist, joint_limits=np.tile([-0.1, 0.1], (7, 1)))
    assert narrow.ik_all(T, redundancy=1.0).shape == (0, 7)


def test_ik_uses_the_guess_value_of_the_redundant_joint():
    iiwa = robots.iiwa()
    rng = np.random.default_rng(23)
    for _ in range(10):
        th = rng.uniform(-2, 2, 7)
        T = iiwa.fk(th)
        guess = th + rng.normal(scale=0.2, size=7)
        r = iiwa.ik(T, theta0=guess)
        if r.method == "closed_form":
            assert r.converged and r.theta[2] == guess[2]
            sols = iiwa.ik_all(T, redundancy=guess[2])
            d = np.linalg.norm((sols - guess + np.pi) % (2 * np.pi) - np.pi, axis=1)
            np.testing.assert_allclose(r.theta, sols[np.argmin(d)], atol=1e-12)
        else:  # that value of joint 3 admits no solution: the numerical solver moves it
            assert len(iiwa.ik_all(T, redundancy=guess[2])) == 0
        assert r.converged
    # the generating guess always has a solution
    assert iiwa.ik(T, theta0=th).method == "closed_form"


def test_redundancy_argument_errors():
    iiwa, ur5 = robots.iiwa(), robots.ur5()
    T = iiwa.fk(np.zeros(7))
    with pytest.raises(ValueError, match="redundancy"):
        iiwa.ik_all(T)
    with pytest.raises(ValueError, match="redundancy"):
        iiwa.ik_all(T, redundancy=np.nan)
    with pytest.raises(TypeError, match="redundancy"):
        iiwa.ik_all(T, redundancy="joint 3")
    with pytest.raises(ValueError, match="redundant_joint"):
        iiwa.ik_all(T, redundancy=0.0, redundant_joint=7)
    with pytest.raises(ValueError, match="redundancy"):
        ur5.ik_all(ur5.fk(np.zeros(6)), redundancy=0.0)
    with pytest.raises(ValueError, match="redundant_joint"):
        ur5.ik_all(ur5.fk(np.zeros(6)), redundant_joint=1)
    out = iiwa.ik_all(np.stack([T, T]), redundancy=0.0)
    assert isinstance(out, list) and len(out) == 2 and out[0].shape[1] == 7
