"""``OpenChain.ik`` through the closed form (issue 20): the solution nearest to the guess among
``ik_all``'s, joint limits honoured with 2π shifts toward the guess, the numerical fallback when
no solution lies within the limits, and chains without a closed form unchanged."""

import numpy as np
import pytest

import mrkit
from _ik_arms import ARMS, _gap
from mrkit import robots


def _nearest(chain, sols, guess):
    """The nearest solution by the documented rule, computed here independently: per joint
    the 2π shift within the limits nearest to the guess (unlimited: angle modulo 2π)."""
    lo, hi = chain.joint_limits.T
    g = np.clip(guess, lo, hi)
    best, best_d = None, np.inf
    for s in sols:
        x = s.copy()
        d2 = 0.0
        for i in range(len(x)):
            if np.isinf(lo[i]) and np.isinf(hi[i]):
                d = _gap(x[i : i + 1], g[i : i + 1])
            else:
                shifts = x[i] + 2 * np.pi * np.arange(-4, 5)
                ok = shifts[(shifts >= lo[i] - 1e-12) & (shifts <= hi[i] + 1e-12)]
                x[i] = ok[np.argmin(np.abs(ok - g[i]))]
                d = abs(x[i] - g[i])
            d2 += d * d
        if d2 < best_d:
            best, best_d = x, d2
    return best


@pytest.mark.parametrize("name", ["ur5", "puma", "kuka"])
def test_result_is_the_nearest_closed_form_solution(name):
    chain = ARMS[name][0]()
    rng = np.random.default_rng(10)
    for _ in range(30):
        th = rng.uniform(-np.pi, np.pi, 6)
        T = chain.fk(th)
        guess = th + rng.normal(scale=0.8, size=6)
        r = chain.ik(T, theta0=guess)
        assert r.method == "closed_form" and r.converged and r.iterations == 0
        assert np.abs(chain.fk(r.theta) - T).max() <= 1e-10
        expect = _nearest(chain, chain.ik_all(T), guess)
        np.testing.assert_allclose(r.theta, expect, atol=1e-12)
        assert r.orientation_error <= 1e-9 and r.position_error <= 1e-9
    # Close guesses give back the generating configuration.
    r = chain.ik(T, theta0=th + 1e-3)
    assert _gap(r.theta, th) < 1e-9


def test_limits_honoured_and_shifted_toward_the_guess():
    ur5 = robots.ur5()
    rng = np.random.default_rng(11)
    lo, hi = np.full(6, -2.5), np.full(6, 2.5)
    lo[0], hi[0] = -2 * np.pi, 2 * np.pi  # room for two shifts of joint 1
    lim = mrkit.OpenChain.from_mr(ur5.M, ur5.Slist, joint_limits=np.c_[lo, hi])
    for _ in range(20):
        th = rng.uniform(-2.0, 2.0, 6)
        T = lim.fk(th)
        guess = th + rng.normal(scale=0.3, size=6)
        guess[0] = th[0] + 2 * np.pi * (1 if th[0] < 0 else -1)  # the other turn
        r = lim.ik(T, theta0=guess)
        assert r.method == "closed_form" and r.converged
        assert np.all(r.theta >= lo) and np.all(r.theta <= hi)
        np.testing.assert_allclose(r.theta, _nearest(lim, lim.ik_all(T), guess), atol=1e-12)
        assert abs(r.theta[0] - guess[0]) < np.pi  # joint 1 took the turn of the guess
    # Guesses outside the limits are projected first; unlimited joints stay in (-pi, pi].
    r = ur5.ik(ur5.fk(th), theta0=th + 2 * np.pi)
    assert np.all(np.abs(r.theta) <= np.pi) and _gap(r.theta, th) < 1e-9


def test_no_solution_within_limits_falls_back_to_numerical():
    ur5 = robots.ur5()
    th = np.array([0.4, -1.0, 1.2, -0.5, 1.0, 0.3])
    T = ur5.fk(th)
    # A box around nothing: every closed-form solution has some joint outside it.
    free = ur5.ik_all(T)
    lo, hi = th + 0.5, th + 0.9
    assert not any(np.all((s >= lo) & (s <= hi)) for s in free)
    box = mrkit.OpenChain.from_mr(ur5.M, ur5.Slist, joint_limits=np.c_[lo, hi])
    assert len(box.ik_all(T)) == 0
    kw = dict(theta0=lo, max_restarts=3)
    r = box.ik(T, **kw)
    n = box.ik(T, method="numerical", **kw)
    assert r.method == "numerical" and not r.converged
    np.testing.assert_array_equal(r.theta, n.theta)
    assert r.iterations == n.iterations > 0
    c = box.ik(T, method="closed_form", **kw)
    assert c.method == "closed_form" and not c.converged and c.iterations == 0
    np.testing.assert_array_equal(c.theta, lo)
    assert c.position_error == pytest.approx(np.linalg.norm(box.fk(lo)[:3, 3] - T[:3, 3]))


def test_forced_numerical_and_position_only():
    ur5 = robots.ur5()
    th = np.array([0.1, -0.5, 0.9, 0.3, 1.2, -0.4])
    T = ur5.fk(th)
    r = ur5.ik(T, theta0=th + 0.05, method="numerical")
    assert r.method == "numerical" and r.converged and r.iterations > 0
    p = ur5.ik(T[:3, 3], theta0=th + 0.05, position_only=True)
    assert p.method == "numerical" and p.converged


def _five_joint_ur5():
    ur5 = robots.ur5()
    return mrkit.OpenChain.from_mr(ur5.M, ur5.Slist[:, :5])


@pytest.mark.parametrize("make", [robots.sawyer, _five_joint_ur5])
def test_chains_without_closed_form_unchanged(make):
    chain = make()
    assert chain.ik_closed_form is None
    rng = np.random.default_rng(12)
    th = rng.uniform(-1, 1, chain.dof)
    T = chain.fk(th)
    for kw in [dict(), dict(theta0=th + 0.2), dict(seed=3)]:
        a, b = chain.ik(T, **kw), chain.ik(T, method="numerical", **kw)
        np.testing.assert_array_equal(a.theta, b.theta)
        assert (a.converged, a.iterations, a.restarts, a.method) == (
            b.converged,
            b.iterations,
            b.restarts,
            "numerical",
        )
    batch = chain.ik(np.stack([T, T]), theta0=th + 0.2)
    assert np.all(batch.method == "numerical")
    with pytest.raises(ValueError, match="chain"):
        chain.ik(T, method="closed_form")


def test_batched_targets_and_guesses():
    ur5 = robots.ur5()
    rng = np.random.default_rng(13)
    th = rng.uniform(-np.pi, np.pi, (2, 3, 6))
    T = ur5.fk(th)
    guesses = th + rng.normal(scale=0.5, size=th.shape)
    r = ur5.ik(T, theta0=guesses)
    assert r.theta.shape == (2, 3, 6) and r.method.shape == (2, 3)
    assert np.all(r.method == "closed_form") and np.all(r.converged)
    for i in range(2):
        for j in range(3):
            one = ur5.ik(T[i, j], theta0=guesses[i, j])
            np.testing.assert_array_equal(r.theta[i, j], one.theta)


def test_bad_arguments():
    ur5 = robots.ur5()
    T = ur5.fk(np.zeros(6))
    with pytest.raises(ValueError, match="method"):
        ur5.ik(T, method="ikfast")
    with pytest.raises(ValueError, match="position_only"):
        ur5.ik(T[:3, 3], position_only=True, method="closed_form")
    with pytest.raises(ValueError, match="theta0"):
        ur5.ik(T, theta0=np.zeros(5))
    with pytest.raises(ValueError, match="theta0"):
        ur5.ik(T, theta0=np.full(6, np.nan))
    bad = T.copy()
    bad[0, 3] = np.inf
    with pytest.raises(ValueError, match="T_target"):
        ur5.ik(bad)
    with pytest.raises(ValueError, match="T_target"):
        ur5.ik(2 * T)
    with pytest.raises(ValueError, match="tol_position"):
        ur5.ik(T, tol_position=0.0)


def test_tight_tolerances_refine_the_closed_form():
    ur5 = robots.ur5()
    th = np.array([0.1, -0.5, 0.9, 0.3, 1.2, -0.4])
    r = ur5.ik(ur5.fk(th), theta0=th, tol_position=1e-20, max_iterations=10, max_restarts=0)
    assert r.method == "closed_form"
    assert _gap(r.theta, th) < 1e-9
