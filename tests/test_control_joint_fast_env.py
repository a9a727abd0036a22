"""The Rust fast path of mrkit.control.simulate for the joint-space controllers (ComputedTorque,
JointPID, PDGravity, JointVelocityPI) with an ``environment`` callable, against the Python
callback path (their twins of ``tests/_control_oracle.py`` called back from the loop), on the UR5 pushing on a spring-damper wall: same logs to 1e-9,
the environment called at the same instants with the same states, its exceptions unchanged."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import mrkit
from _control_oracle import numpy_twin
from mrkit.control import ComputedTorque, JointPID, JointVelocityPI, PDGravity, Reference, simulate

simulate_module = importlib.import_module("mrkit.control.simulate")

TH0 = np.array([0.3, -0.9, 1.1, -0.6, -1.2, 0.4])
N = 250
DT = 2e-3
ATOL = 1e-9


@pytest.fixture(scope="module")
def ur5():
    return mrkit.robots.ur5()


@pytest.fixture(scope="module")
def wrong(ur5):
    """The controller's model: the UR5's kinematics with every link inertia 20% too large."""
    return mrkit.OpenChain(ur5.M, ur5.Slist, ur5.Mlist, 1.2 * np.asarray(ur5.Glist))


@pytest.fixture(scope="module")
def ref():
    """A joint reference swinging about the start configuration (in and out of the wall)."""
    t = np.arange(N) * DT
    w = np.array([4.0, 5, 6, 7, 8, 9])
    a = np.array([0.05, -0.06, 0.07, 0.1, -0.1, 0.12])
    theta = TH0 + a * np.sin(w * t[:, None])
    return Reference(
        theta=theta,
        dtheta=a * w * np.cos(w * t[:, None]),
        ddtheta=-a * w**2 * np.sin(w * t[:, None]),
    )


def wall(ur5, k_env=2e4, b_env=200.0):
    """A spring-damper wall 2e-4 m behind the start position, normal to the end-effector's z
    axis there; returns the wrench (in {b}) the end-effector applies to it, and records every
    call (t, theta, dtheta)."""
    X0 = ur5.fk(TH0)
    n, p0 = X0[:3, 2].copy(), X0[:3, 3].copy() - 2e-4 * X0[:3, 2]
    calls = []

    def env(t, th, dth):
        calls.append((t, np.array(th), np.array(dth)))
        X = ur5.fk(th)
        R, p = X[:3, :3], X[:3, 3]
        d = n @ (p - p0)
        if d <= 0:
            return np.zeros(6)
        v = R @ (ur5.jacobian_body(th) @ dth)[3:]
        f = max(k_env * d + b_env * (n @ v), 0.0) * n
        return np.concatenate([np.zeros(3), R.T @ f])

    return env, calls


def assert_same(fast, slow):
    for name in ("t", "theta", "dtheta", "tau", "error", "derror", "wrench"):
        a, b = getattr(fast, name), getattr(slow, name)
        if b is None:
            assert a is None, name
            continue
        assert a is not None and a.shape == b.shape, name
        np.testing.assert_allclose(a, b, rtol=0, atol=ATOL, err_msg=name)


def assert_same_calls(fast_calls, slow_calls):
    assert len(fast_calls) == len(slow_calls)
    for (tf, thf, dthf), (ts, ths, dths) in zip(fast_calls, slow_calls):
        assert tf == ts
        np.testing.assert_allclose(thf, ths, rtol=0, atol=ATOL)
        np.testing.assert_allclose(dthf, dths, rtol=0, atol=ATOL)


def run_both(ur5, c, ref, **kw):
    env_f, calls_f = wall(ur5)
    env_s, calls_s = wall(ur5)
    fast = simulate(ur5, c, ref, DT, theta0=TH0, environment=env_f, **kw)
    slow = simulate(ur5, numpy_twin(c), ref, DT, theta0=TH0, environment=env_s, **kw)
    assert_same(fast, slow)
    assert_same_calls(calls_f, calls_s)
    return fast, calls_f


def controllers(ur5, wrong):
    return {
        "computed_torque": ComputedTorque(wrong, 120.0, 15.0, 22.0, g=[0.05, 0, -9.7]),
        "pid": JointPID(ur5, [300.0, 300, 200, 40, 40, 20], 30.0, [30.0, 30, 20, 4, 4, 2]),
        "pd_gravity": PDGravity(
            wrong, [300.0, 300, 200, 40, 40, 20], [30.0, 30, 20, 4, 4, 2], ki=5.0
        ),
    }


@pytest.mark.parametrize("method", ["rk4", "euler", "semi_implicit_euler"])
@pytest.mark.parametrize("substeps", [1, 3])
@pytest.mark.parametrize("kind", ["computed_torque", "pid", "pd_gravity"])
def test_joint_torque_with_environment_matches_callback(ur5, wrong, ref, method, substeps, kind):
    c = controllers(ur5, wrong)[kind]
    lim = [150.0, 150, 150, 2.0, 2.0, 2.0]
    fast, calls = run_both(
        ur5, c, ref, method=method, substeps=substeps, tau_limit=lim, dtheta0=np.full(6, 0.05)
    )
    # the environment: once per control step for the measured wrench, once per sub-step
    assert len(calls) == N * (1 + substeps)
    # the logged wrench is the measured one at t_k; the run was in and out of contact
    assert fast.wrench is not None and fast.wrench.shape == (N, 6)
    env, _ = wall(ur5)
    for k in (0, N // 3, N - 1):
        np.testing.assert_allclose(
            fast.wrench[k], env(k * DT, fast.theta[k], fast.dtheta[k]), rtol=0, atol=1e-12
        )
    contact = np.abs(fast.wrench).max(axis=1) > 0
    assert contact.any() and not contact.all()
    # the saturation was exercised
    assert np.isclose(np.abs(fast.tau[:, 3:]).max(), 2.0)


def test_environment_and_f_tip_rows_agree(ur5, wrong, ref):
    """An environment returning the rows of f_tip gives the f_tip run (the wrench is held over
    the step in both), and the f_tip run logs f_tip as the wrench."""
    rng = np.random.default_rng(7)
    ft = rng.normal(scale=3.0, size=(N, 6))
    c = ComputedTorque(wrong, 100.0, 5.0, 20.0)
    with_ft = simulate(ur5, c, ref, DT, theta0=TH0, f_tip=ft, substeps=2)
    with_env = simulate(
        ur5,
        c,
        ref,
        DT,
        theta0=TH0,
        substeps=2,
        environment=lambda t, th, dth: ft[int(round(t / DT - 0.25))],
    )
    assert_same(with_env, with_ft)
    np.testing.assert_array_equal(with_ft.wrench, ft)


def test_fast_path_is_taken(ur5, wrong, ref, monkeypatch):
    def boom(*a, **k):
        raise AssertionError("the callback path was used")

    monkeypatch.setattr(simulate_module, "_simulate_callback", boom)
    for c in [*controllers(ur5, wrong).values(), JointVelocityPI(5.0, 1.0, n=6)]:
        env, calls = wall(ur5)
        log = simulate(ur5, c, ref, DT, theta0=TH0, environment=env, substeps=2)
        assert log.wrench is not None and len(calls) >= N

    # a subclass keeping the library's __call__ runs its core law in the loop; one overriding
    # __call__ is called back
    class Same(JointVelocityPI):
        pass

    class Mine(JointVelocityPI):
        def __call__(self, t, state, ref):
            return super().__call__(t, state, ref)

    simulate(ur5, Same(5.0, n=6), ref, DT, theta0=TH0)
    with pytest.raises(AssertionError, match="callback path"):
        simulate(ur5, Mine(5.0, n=6), ref, DT, theta0=TH0)


@pytest.mark.parametrize("feedforward", [True, False])
def test_joint_velocity_pi_matches_callback(ur5, ref, feedforward):
    c = JointVelocityPI([5.0, 6, 7, 8, 9, 10], [2.0, 1, 0, 3, 1, 2], n=6, feedforward=feedforward)
    fast, calls = run_both(ur5, c, ref, dtheta0=np.full(6, 0.1), substeps=3)
    assert len(calls) == N  # a rate-commanded plant: only the measured wrench
    # the kinematic plant: theta_{k+1} = theta_k + dt u_k, dtheta_{k+1} = u_k
    np.testing.assert_allclose(fast.theta[1:], fast.theta[:-1] + DT * fast.tau, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(fast.dtheta[1:], fast.tau)
    # no environment, with and without f_tip rows
    ft = np.random.default_rng(1).normal(size=(N, 6))
    for kw in ({}, {"f_tip": ft}):
        a = simulate(ur5, c, ref, DT, theta0=TH0, **kw)
        b = simulate(ur5, numpy_twin(c), ref, DT, theta0=TH0, **kw)
        assert_same(a, b)


def test_environment_errors_propagate(ur5, wrong, ref):
    def env(t, th, dth):
        if t > 0.01:
            raise KeyError("boom")
        return np.zeros(6)

    for c in (ComputedTorque(wrong, 100.0, 0.0, 20.0), JointVelocityPI(5.0, n=6)):
        with pytest.raises(KeyError, match="boom"):
            simulate(ur5, c, ref, DT, theta0=TH0, environment=env)
        with pytest.raises(ValueError, match="environment"):
            simulate(ur5, c, ref, DT, theta0=TH0, environment=lambda t, th, dth: np.zeros(5))
        with pytest.raises(ValueError, match="environment"):
            simulate(ur5, c, ref, DT, theta0=TH0, environment=lambda t, th, dth: np.full(6, np.nan))


def test_subclass_overriding_call_takes_the_callback_path():
    # A subclass of a built-in joint controller that changes the law must be simulated with its
    # own __call__, not the Rust loop of the parent class.
    ur5 = mrkit.robots.ur5()

    class Zero(ComputedTorque):
        def __call__(self, t, state, ref):
            return np.zeros(ur5.dof)

    ref = Reference.setpoint(np.full(ur5.dof, 0.3), 20)
    log = simulate(ur5, Zero(ur5, 50.0, 0.0, 10.0), ref, 0.01)
    assert np.all(log.tau == 0.0)


@pytest.mark.parametrize("twin", [False, True])
def test_velocity_control_that_overflows_stops_with_an_error(twin):
    # theta += dt u overflowing to inf at the last step is a divergence, not a result.
    ur5 = mrkit.robots.ur5()
    ref = Reference.joint(np.full((3, ur5.dof), 1.75e308), dt=1.0)
    # u = kp (theta_d - theta) = 5e307 and the error integral are finite; theta + dt u is not.
    with pytest.raises(RuntimeError, match="diverged at step 1 "):
        simulate(
            ur5,
            (numpy_twin if twin else lambda c: c)(JointVelocityPI(10.0, n=ur5.dof)),
            ref,
            1.0,
            theta0=np.full(ur5.dof, 1.7e308),
        )
