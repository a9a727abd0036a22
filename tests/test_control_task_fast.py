"""The core task-space, force, hybrid motion-force and impedance laws in the Rust loop of
mrkit.control.simulate against their NumPy twins (``tests/_control_oracle.py``) called back from
the same loop once per step, on the UR5 with a 20%-wrong controller model: same commands, same logs,
to rounding; the environment callable is called at the same instants with the same states."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import mrkit
from _control_oracle import numpy_twin
from mrkit import se3
from mrkit.control import (
    ForceControl,
    HybridMotionForce,
    Impedance,
    Reference,
    TaskComputedTorque,
    TaskVelocityPI,
    simulate,
)

simulate_module = importlib.import_module("mrkit.control.simulate")

TH0 = np.array([0.3, -0.9, 1.1, -0.6, -1.2, 0.4])
N = 300
DT = 1e-3
ATOL = 1e-9


@pytest.fixture(scope="module")
def ur5():
    return mrkit.robots.ur5()


@pytest.fixture(scope="module")
def wrong(ur5):
    """The controller's model: the UR5's kinematics with every link inertia 20% too large."""
    return mrkit.OpenChain(ur5.M, ur5.Slist, ur5.Mlist, 1.2 * np.asarray(ur5.Glist))


def moving_reference(ur5, F=None):
    """X_d(t) = X_0 exp([V0] (1 - cos w t)/w) (offset from the start pose), whose body twist is
    V_d = V0 sin(w t) and V̇_d = w V0 cos(w t) exactly (one fixed screw)."""
    X0 = ur5.fk(TH0) @ se3.exp([0.05, -0.04, 0.03, 0.01, 0.02, -0.015])
    V0 = np.array([0.3, -0.2, 0.4, 0.05, -0.08, 0.06])
    w = 5.0
    t = np.arange(N) * DT
    X = np.array([X0 @ se3.exp(V0 * (1 - np.cos(w * tk)) / w) for tk in t])
    V = np.sin(w * t)[:, None] * V0
    dV = w * np.cos(w * t)[:, None] * V0
    return Reference(X=X, V=V, dV=dV, F=F)


def wall(ur5, k_env=1e4, b_env=300.0):
    """A spring-damper wall through the start position, normal to the end-effector's z axis;
    returns the wrench (in {b}) the end-effector applies to it, and records every call."""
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


def both(ur5, c, ref, **kw):
    fast = simulate(ur5, c, ref, DT, theta0=TH0, **kw)
    slow = simulate(ur5, numpy_twin(c), ref, DT, theta0=TH0, **kw)
    return fast, slow


def assert_same(fast, slow):
    for name in ("t", "theta", "dtheta", "tau", "error", "derror", "wrench"):
        a, b = getattr(fast, name), getattr(slow, name)
        if b is None:
            assert a is None, name
            continue
        assert a.shape == b.shape, name
        np.testing.assert_allclose(a, b, rtol=0, atol=ATOL, err_msg=name)


def test_fast_path_is_taken(ur5, wrong, monkeypatch):
    def boom(*a, **k):
        raise AssertionError("the callback path was used")

    monkeypatch.setattr(simulate_module, "_simulate_callback", boom)
    ref = moving_reference(ur5)
    for c in (
        TaskVelocityPI(wrong, 5.0),
        TaskComputedTorque(wrong, 64, 1, 16),
        Impedance(wrong, 100.0, 20.0),
    ):
        simulate(ur5, c, ref, DT, theta0=TH0)

    # a subclass keeping the library's __call__ runs the core law in the loop; one overriding
    # __call__ is called back
    class Same(TaskComputedTorque):
        pass

    class Mine(TaskComputedTorque):
        def __call__(self, t, state, ref):
            return super().__call__(t, state, ref)

    simulate(ur5, Same(wrong, 64, 1, 16), ref, DT, theta0=TH0)
    with pytest.raises(AssertionError, match="callback path"):
        simulate(ur5, Mine(wrong, 64, 1, 16), ref, DT, theta0=TH0)


def test_task_velocity_pi_matches_callback(ur5, wrong):
    ref = moving_reference(ur5)
    kp = np.diag([4.0, 5, 6, 7, 8, 9])
    c = TaskVelocityPI(wrong, kp, ki=np.full(6, 3.0))
    fast, slow = both(ur5, c, ref)
    assert_same(fast, slow)
    assert np.abs(fast.error[-1]).max() < 0.5 * np.abs(fast.error[0]).max()
    # the command is J_b^+ V: at the first step with the plant's own kinematics
    np.testing.assert_allclose(fast.dtheta[1], fast.tau[0], atol=0)


@pytest.mark.parametrize("method", ["rk4", "euler", "semi_implicit_euler"])
def test_task_computed_torque_matches_callback(ur5, wrong, method):
    rng = np.random.default_rng(3)
    ref = moving_reference(ur5)
    Kp = np.diag([80.0, 80, 80, 120, 120, 120])
    Kp[0, 1] = Kp[1, 0] = 10.0  # a full symmetric gain matrix
    c = TaskComputedTorque(wrong, Kp, 20.0, np.full(6, 18.0), g=[0.05, 0, -9.7])
    ft = rng.normal(scale=2.0, size=(N, 6))
    fast, slow = both(
        ur5,
        c,
        ref,
        method=method,
        substeps=2,
        f_tip=ft,
        dtheta0=rng.normal(scale=0.3, size=6),
        tau_limit=[150, 150, 150, 1.5, 1.5, 1.5],
    )
    assert_same(fast, slow)
    assert np.isclose(np.abs(fast.tau[:, 3:]).max(), 1.5)  # saturation was exercised


def test_force_control_matches_callback_with_environment(ur5, wrong):
    env, calls = wall(ur5)
    Fd = np.array([0, 0, 0, 0, 0, 8.0])
    ref = Reference(F=np.repeat(Fd[None], N, 0))
    c = ForceControl(wrong, kfp=0.5, kfi=20.0, kv=np.diag([1, 1, 1, 20, 20, 0.0]))
    fast = simulate(ur5, c, ref, DT, theta0=TH0, environment=env, substeps=2)
    fast_calls = list(calls)
    calls.clear()
    slow = simulate(ur5, numpy_twin(c), ref, DT, theta0=TH0, environment=env, substeps=2)
    assert_same(fast, slow)
    # the environment is called at the same instants, in the same order, with the same states
    assert len(fast_calls) == len(calls) == 3 * N
    for (tf, thf, dthf), (ts, ths, dths) in zip(fast_calls, calls):
        assert tf == ts
        np.testing.assert_allclose(thf, ths, rtol=0, atol=ATOL)
        np.testing.assert_allclose(dthf, dths, rtol=0, atol=ATOL)
    assert np.abs(fast.wrench[:, 5]).max() > 1.0  # the wall was touched


@pytest.mark.parametrize("constraints", [[5], "rows"])
def test_hybrid_matches_callback_with_environment(ur5, wrong, constraints):
    env, _ = wall(ur5)
    if constraints == "rows":
        constraints = np.array([[0, 0, 0, 0, 0.6, 0.8], [1.0, 0, 0, 0, 0, 0]])
    Fd = np.array([0, 0, 0, 0, 0, 10.0])
    ref = moving_reference(ur5, F=np.repeat(Fd[None], N, 0))
    c = HybridMotionForce(wrong, constraints, kp=100.0, ki=5.0, kd=20.0, kfp=0.5, kfi=20.0)
    fast, slow = both(ur5, c, ref, environment=env, substeps=2)
    assert_same(fast, slow)


def test_hybrid_without_motion_reference_matches_callback(ur5, wrong):
    rng = np.random.default_rng(5)
    Fd = np.array([0, 0, 0, 0, 0, 5.0])
    ref = Reference(F=np.repeat(Fd[None], N, 0))
    c = HybridMotionForce(wrong, [3, 4, 5], kp=100.0, ki=0.0, kd=20.0, kfp=0.3, kfi=10.0)
    fast, slow = both(ur5, c, ref, f_tip=rng.normal(size=(N, 6)), method="euler")
    assert_same(fast, slow)


def test_impedance_matches_callback(ur5, wrong):
    ref = moving_reference(ur5)
    K = np.diag([20.0, 20, 20, 400, 400, 400])
    B = np.diag([8.0, 8, 8, 120, 120, 120])
    ft = np.repeat(np.array([0.1, 0, 0, 0, 2.0, 4.0])[None], N, 0)
    c = Impedance(wrong, K, B)
    fast = simulate(ur5, c, ref, DT, theta0=TH0, f_tip=ft, substeps=3)
    fast_last = c.last_error.copy()
    slow = simulate(ur5, numpy_twin(c), ref, DT, theta0=TH0, f_tip=ft, substeps=3)
    assert_same(fast, slow)
    assert np.abs(fast_last).max() > 1e-4
    np.testing.assert_allclose(fast_last, c.last_error, rtol=0, atol=ATOL)


def test_joint_reference_logs_joint_errors(ur5, wrong):
    ref0 = moving_reference(ur5)
    ref = Reference(theta=np.repeat(TH0[None], N, 0), X=ref0.X, V=ref0.V)
    fast, slow = both(ur5, TaskComputedTorque(wrong, 50, 0, 14), ref)
    assert fast.error.shape == (N, 6) and fast.derror is not None
    assert_same(fast, slow)


def test_environment_errors_propagate(ur5, wrong):
    def env(t, th, dth):
        if t > 0.01:
            raise KeyError("boom")
        return np.zeros(6)

    ref = Reference(F=np.zeros((N, 6)))
    with pytest.raises(KeyError, match="boom"):
        simulate(ur5, ForceControl(wrong, 1.0), ref, DT, theta0=TH0, environment=env)
    with pytest.raises(ValueError, match="environment"):
        simulate(
            ur5,
            ForceControl(wrong, 1.0),
            ref,
            DT,
            theta0=TH0,
            environment=lambda t, th, dth: np.zeros(5),
        )


def test_missing_reference_part_is_named(ur5, wrong):
    ref = Reference(F=np.zeros((10, 6)))
    with pytest.raises(ValueError, match="TaskComputedTorque needs the reference's 'X'"):
        simulate(ur5, TaskComputedTorque(wrong, 1, 0, 1), ref, DT, theta0=TH0)
    ref = Reference(X=np.repeat(np.eye(4)[None], 10, 0))
    with pytest.raises(ValueError, match="ForceControl needs the reference's 'F'"):
        simulate(ur5, ForceControl(wrong, 1.0), ref, DT, theta0=TH0)
