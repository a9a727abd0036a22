"""Derivatives of one integration step of the forward dynamics (issue 20):
``OpenChain.step_derivatives`` for RK4, semi-implicit and explicit Euler against central finite
differences of ``OpenChain.simulate`` (a separate code path) on the UR5 and random chains."""

from __future__ import annotations

import numpy as np
import pytest

from _dyn_models import chain, random_lists, ur5_lists

METHODS = ["rk4", "semi_implicit_euler", "euler"]
CASES = [("ur5", ur5_lists())] + [
    (f"random{k}_n{1 + k % 7}", random_lists(np.random.default_rng(3000 + k), 1 + k % 7))
    for k in range(12)
]
G = np.array([0.3, -1.2, -9.81])


def _flow(c, tau, dt, method, substeps, g, f_tip):
    """x -> x_next by simulate (one torque row)."""
    n = c.dof

    def step(x):
        th, dth = c.simulate(
            x[:n],
            x[n:],
            tau[None],
            dt,
            method=method,
            substeps=substeps,
            g=g,
            f_tip=None if f_tip is None else f_tip[None],
        )
        return np.r_[th[1], dth[1]]

    return step


def _fd(f, x, h=1e-6):
    cols = []
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name,lists", CASES, ids=[c[0] for c in CASES])
def test_against_central_differences_of_simulate(name, lists, method):
    c = chain(lists)
    n = c.dof
    rng = np.random.default_rng(len(name) + n)
    q, dq, tau = rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-2, 2, n)
    f_tip = rng.normal(size=6) if n % 2 else None
    dt, substeps = 0.01, 1 + n % 3
    x1, A, B = c.step_derivatives(
        q, dq, tau, dt, method=method, substeps=substeps, g=G, f_tip=f_tip
    )
    assert x1.shape == (2 * n,) and A.shape == (2 * n, 2 * n) and B.shape == (2 * n, n)
    step = _flow(c, tau, dt, method, substeps, G, f_tip)
    x = np.r_[q, dq]
    np.testing.assert_allclose(x1, step(x), rtol=0, atol=1e-14)
    np.testing.assert_allclose(A, _fd(step, x), rtol=0, atol=1e-6)

    def of_tau(t):
        return _flow(c, t, dt, method, substeps, G, f_tip)(x)

    np.testing.assert_allclose(B, _fd(of_tau, tau), rtol=0, atol=1e-6)


def test_small_steps_approach_the_continuous_linearisation():
    """As dt -> 0, (A - I)/dt -> [[0, I], [dFD/dq, dFD/ddq]] and B/dt -> [[0], [M^-1]]."""
    c = chain(ur5_lists())
    q, dq, tau = np.linspace(-1, 1, 6), np.full(6, 0.4), np.full(6, 0.5)
    dq_, dv_, minv = c.aba_derivatives(q, dq, tau)
    F = np.block([[np.zeros((6, 6)), np.eye(6)], [dq_, dv_]])
    for method in METHODS:
        dt = 1e-7
        _, A, B = c.step_derivatives(q, dq, tau, dt, method=method)
        np.testing.assert_allclose((A - np.eye(12)) / dt, F, atol=1e-5 * np.abs(F).max())
        np.testing.assert_allclose(B[6:] / dt, minv, rtol=1e-5)


def test_substeps_compose_single_steps():
    c = chain(ur5_lists())
    q, dq, tau = np.linspace(-1, 1, 6), np.full(6, 0.4), np.full(6, 0.5)
    x1, A1, B1 = c.step_derivatives(q, dq, tau, 0.01)
    x2, A2, B2 = c.step_derivatives(x1[:6], x1[6:], tau, 0.01)
    x, A, B = c.step_derivatives(q, dq, tau, 0.02, substeps=2)
    np.testing.assert_allclose(x, x2, atol=1e-14)
    np.testing.assert_allclose(A, A2 @ A1, atol=1e-12)
    np.testing.assert_allclose(B, A2 @ B1 + B2, atol=1e-12)


def test_batched():
    c = chain(ur5_lists())
    rng = np.random.default_rng(7)
    q, dq, tau = rng.uniform(-1, 1, (2, 3, 6)), rng.uniform(-1, 1, (2, 3, 6)), np.ones(6)
    x, A, B = c.step_derivatives(q, dq, tau, 0.005, method="semi_implicit_euler")
    assert x.shape == (2, 3, 12) and A.shape == (2, 3, 12, 12) and B.shape == (2, 3, 12, 6)
    for i in range(2):
        for j in range(3):
            one = c.step_derivatives(q[i, j], dq[i, j], tau, 0.005, method="semi_implicit_euler")
            for a, b in zip((x, A, B), one):
                np.testing.assert_array_equal(a[i, j], b)


def test_bad_arguments():
    c = chain(ur5_lists())
    z = np.zeros(6)
    with pytest.raises(ValueError, match="dt"):
        c.step_derivatives(z, z, z, 0.0)
    with pytest.raises(ValueError, match="dt"):
        c.step_derivatives(z, z, z, np.nan)
    with pytest.raises(ValueError, match="method"):
        c.step_derivatives(z, z, z, 0.01, method="midpoint")
    with pytest.raises(ValueError, match="substeps"):
        c.step_derivatives(z, z, z, 0.01, substeps=0)
    with pytest.raises(ValueError, match="tau"):
        c.step_derivatives(z, z, np.zeros(5), 0.01)
    with pytest.raises(ValueError, match="dtheta"):
        c.step_derivatives(z, np.full(6, np.inf), z, 0.01)
    with pytest.raises(ValueError, match="f_tip"):
        c.step_derivatives(z, z, z, 0.01, f_tip=np.zeros(5))


def test_trajectory_optimisation_example():
    """Issue 20 section 3 (benchmarks/trajopt.py): the UR5 point-to-point motion of least
    integral tau^T tau under torque limits, by SLSQP with the analytical step derivatives and
    with finite differences: both reach the goal at rest and the same optimum; the analytical
    Jacobian needs far fewer rollouts."""
    import sys
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
    import trajopt

    a = trajopt.solve(N=6, dt=1 / 6, analytic=True)
    f = trajopt.solve(N=6, dt=1 / 6, analytic=False)
    for o in (a, f):
        assert o.success and o.final_error < 1e-8
        assert np.all(np.abs(o.u) <= o.tau_max + 1e-12)
    assert abs(a.cost - f.cost) <= 1e-6 * a.cost
    np.testing.assert_allclose(a.u, f.u, atol=1e-4 * a.tau_max.max())
    # the limits matter: some torque sits on its bound
    assert np.any(np.isclose(np.abs(a.u), a.tau_max, rtol=1e-9))
    assert a.evaluations * 5 < f.evaluations
