"""Closed-loop simulation (mrkit.control.simulate): tracking on the UR5 with perfect and wrong
models, set-point regulation, saturation, the Rust fast path against the Python callback path,
and bad input."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import ur5_lists
from mrkit.control import (
    ComputedTorque,
    JointPID,
    PDGravity,
    Reference,
    SimulationLog,
    plot_tracking,
    simulate,
)

TH1 = np.array([1.0, -0.8, 1.2, 0.5, -0.7, 0.9])


@pytest.fixture(scope="module")
def ur5():
    M, S, Ml, Gl = ur5_lists()
    return mrkit.OpenChain(M, S, Ml, Gl)


def wrong_model(scale=1.2):
    M, S, Ml, Gl = ur5_lists()
    return mrkit.OpenChain(M, S, Ml, Gl * scale)


def quintic(th0, th1, T, dt, hold=0.0):
    """Quintic time scaling (eq. 9.11) sampled at k dt, exact derivatives, then a hold."""
    t = np.arange(int(round((T + hold) / dt)) + 1) * dt
    s = np.clip(t / T, 0, 1)
    q = 10 * s**3 - 15 * s**4 + 6 * s**5
    dq = (30 * s**2 - 60 * s**3 + 30 * s**4) / T * (t <= T)
    ddq = (60 * s - 180 * s**2 + 120 * s**3) / T**2 * (t <= T)
    d = th1 - th0
    return Reference(theta=th0 + np.outer(q, d), dtheta=np.outer(dq, d), ddtheta=np.outer(ddq, d))


def test_computed_torque_perfect_model_tracks_quintic(ur5):
    # error dynamics e'' + Kd e' + Kp e = 0 with e(0) = 0: only the zero-order hold of the torque
    # over dt perturbs it, O(dt * jerk / Kp)
    ref = quintic(np.zeros(6), TH1, 2.0, 1e-4)
    log = simulate(ur5, ComputedTorque(ur5, 2500, 0, 100), ref, 1e-4)
    assert np.abs(log.error).max() < 1e-6
    assert np.abs(log.theta[-1] - TH1).max() < 1e-6
    # the trajectory really moved: torques are large
    assert np.abs(log.tau).max() > 10


def test_computed_torque_wrong_model_bounded_and_integral_removes_steady_error(ur5):
    ref = quintic(np.zeros(6), TH1, 2.0, 1e-3, hold=4.0)
    wrong = wrong_model(1.2)
    pd = simulate(ur5, ComputedTorque(wrong, 100, 0, 20), ref, 1e-3)
    pid = simulate(ur5, ComputedTorque(wrong, 100, 200, 20), ref, 1e-3)
    for log in (pd, pid):
        assert np.all(np.isfinite(log.theta))
        assert np.abs(log.error).max() < 0.1  # bounded
    # without the integral term a steady-state error remains (the model's gravity is 20% off)
    e_pd = np.abs(pd.error[-1]).max()
    e_pid = np.abs(pid.error[-1]).max()
    assert e_pd > 1e-2
    assert e_pid < 1e-5
    # the steady PD error is what the wrong gravity model predicts: M~ Kp e = g(θ) - g~(θ) at rest
    g_true = ur5.gravity_forces(pd.theta[-1])
    g_model = wrong.gravity_forces(pd.theta[-1])
    e_pred = np.linalg.solve(wrong.mass_matrix(pd.theta[-1]) * 100, g_true - g_model)
    np.testing.assert_allclose(pd.error[-1], e_pred, atol=1e-4 * np.abs(e_pred).max() + 1e-9)


def test_pd_gravity_converges_to_set_point(ur5):
    ref = Reference.setpoint(TH1, 4000)
    log = simulate(ur5, PDGravity(ur5, 100, 20), ref, 1e-3, theta0=np.zeros(6))
    assert np.abs(log.error[-1]).max() < 1e-5
    assert np.abs(log.dtheta[-1]).max() < 1e-4
    # without gravity compensation PD alone leaves a steady error
    pd = simulate(ur5, JointPID(ur5, 100, 0, 20), ref, 1e-3, theta0=np.zeros(6))
    assert np.abs(pd.error[-1]).max() > 1e-2
    np.testing.assert_allclose(100 * pd.error[-1], ur5.gravity_forces(pd.theta[-1]), atol=1e-3)


def test_torque_limits_saturate(ur5):
    ref = Reference.setpoint(TH1, 300)
    log = simulate(ur5, PDGravity(ur5, 100, 20), ref, 1e-3, theta0=np.zeros(6), tau_limit=5.0)
    assert np.abs(log.tau).max() <= 5.0
    assert np.isclose(np.abs(log.tau).max(), 5.0)
    free = simulate(ur5, PDGravity(ur5, 100, 20), ref, 1e-3, theta0=np.zeros(6))
    assert np.abs(free.tau).max() > 5.0


@pytest.mark.parametrize("method", ["rk4", "euler", "semi_implicit_euler"])
def test_fast_path_equals_callback_path(ur5, method):
    rng = np.random.default_rng(1)
    ref = quintic(np.zeros(6), TH1, 0.2, 1e-3)
    ft = rng.normal(size=(len(ref), 6))
    c = ComputedTorque(wrong_model(0.9), 80, 30, 15, g=[0.1, 0, -9.7])
    fast = simulate(
        ur5,
        c,
        ref,
        1e-3,
        f_tip=ft,
        method=method,
        substeps=2,
        dtheta0=rng.normal(size=6),
        tau_limit=[80, 80, 40, 10, 10, 10],
    )

    def wrapped(t, state, r):  # a plain callable: forces the Python path
        return c(t, state, r)

    c.reset()
    slow = simulate(
        ur5,
        wrapped,
        ref,
        1e-3,
        f_tip=ft,
        method=method,
        substeps=2,
        dtheta0=fast.dtheta[0],
        tau_limit=[80, 80, 40, 10, 10, 10],
    )
    np.testing.assert_allclose(fast.theta, slow.theta, atol=1e-11)
    np.testing.assert_allclose(fast.tau, slow.tau, atol=1e-9)
    np.testing.assert_allclose(fast.error, slow.error, atol=1e-11)


def test_rk4_converges_faster_than_euler(ur5):
    # the same closed loop at dt and dt/2: RK4's plant error is far below Euler's
    ref = Reference.setpoint(TH1, 200)
    c = PDGravity(ur5, 50, 10)
    out = {}
    for m in ("rk4", "euler"):
        a = simulate(ur5, c, ref, 1e-3, theta0=np.zeros(6), method=m, substeps=1)
        b = simulate(ur5, c, ref, 1e-3, theta0=np.zeros(6), method=m, substeps=4)
        out[m] = np.abs(a.theta[-1] - b.theta[-1]).max()
    assert out["rk4"] < 1e-3 * out["euler"]


def test_progress_and_plot(ur5):
    ref = Reference.setpoint(TH1, 50)
    log = simulate(ur5, PDGravity(ur5, 10, 5), ref, 1e-3, theta0=np.zeros(6), progress=True)
    assert isinstance(log, SimulationLog) and log.tau.shape == (50, 6)
    fig = plot_tracking(log)
    assert len(fig.axes) == 2 and len(fig.axes[0].lines) == 6 + 1


@pytest.mark.parametrize(
    "kw, name",
    [
        (dict(dt=0.0), "dt"),
        (dict(dt=-1.0), "dt"),
        (dict(substeps=0), "substeps"),
        (dict(tau_limit=-1.0), "tau_limit"),
        (dict(tau_limit=[1.0, 2.0]), "tau_limit"),
        (dict(f_tip=np.zeros((3, 6))), "f_tip"),
        (dict(theta0=np.zeros(5)), "theta0"),
        (dict(method="midpoint"), "method"),
    ],
)
def test_simulate_bad_input(ur5, kw, name):
    args = dict(dt=1e-3)
    args.update(kw)
    dt = args.pop("dt")
    with pytest.raises(ValueError, match=name):
        simulate(ur5, PDGravity(ur5, 10, 5), Reference.setpoint(TH1, 10), dt, **args)


def test_reference_lengths_must_agree():
    with pytest.raises(ValueError, match="dtheta"):
        Reference(theta=np.zeros((10, 2)), dtheta=np.zeros((9, 2)))
    with pytest.raises(ValueError, match="ddtheta"):
        Reference(theta=np.zeros((10, 2)), ddtheta=np.zeros((10, 3)))
    with pytest.raises(ValueError, match="F"):
        Reference(X=np.repeat(np.eye(4)[None], 4, 0), F=np.zeros((5, 6)))
    with pytest.raises(ValueError, match="dt"):
        Reference.joint(np.zeros((4, 2)), dt=0)
