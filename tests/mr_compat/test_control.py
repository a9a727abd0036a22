"""Differential tests of the chapter 11 drop-in (ComputedTorque, SimulateControl) against the
reference package. Reference simulations are kept short: they cost ~10 ms per Euler sub-step."""

from __future__ import annotations

import os
import sys

import modern_robotics as ref
import numpy as np
import pytest

import mrkit.modern_robotics as mr

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from _dyn_models import arm3_lists, ur5_lists


def close(a, b, tol=1e-9):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    np.testing.assert_allclose(a, b, rtol=tol, atol=tol * max(1.0, np.abs(b).max()))


@pytest.fixture
def no_show(monkeypatch):
    """The reference's SimulateControl always plots and calls plt.show(): silence it."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    monkeypatch.setattr(plt, "show", lambda *a, **k: None)
    yield
    plt.close("all")


# the reference's docstring example
DOC_M = np.array(
    [
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]],
        [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]],
        [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]],
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.14225], [0, 0, 0, 1]],
    ],
    dtype=float,
)
DOC_G = np.array(
    [
        np.diag([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7]),
        np.diag([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393]),
        np.diag([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275]),
    ]
)
DOC_S = np.array(
    [[1, 0, 1, 0, 1, 0], [0, 1, 0, -0.089, 0, 0], [0, 1, 0, -0.089, 0, 0.425]], dtype=float
).T


def test_computed_torque_docstring_example():
    tau = mr.ComputedTorque(
        [0.1, 0.1, 0.1],
        [0.1, 0.2, 0.3],
        [0.2, 0.2, 0.2],
        [0, 0, -9.8],
        DOC_M,
        DOC_G,
        DOC_S,
        [1.0, 1.0, 1.0],
        [2, 1.2, 2],
        [0.1, 0.1, 0.1],
        1.3,
        1.2,
        1.1,
    )
    expect = ref.ComputedTorque(
        np.array([0.1, 0.1, 0.1]),
        np.array([0.1, 0.2, 0.3]),
        np.array([0.2, 0.2, 0.2]),
        np.array([0, 0, -9.8]),
        DOC_M,
        DOC_G,
        DOC_S,
        np.array([1.0, 1.0, 1.0]),
        np.array([2, 1.2, 2]),
        np.array([0.1, 0.1, 0.1]),
        1.3,
        1.2,
        1.1,
    )
    close(tau, expect)
    close(tau, [133.00525246, -29.94223324, -3.03276856], 1e-8)  # printed in the docstring


@pytest.mark.parametrize("seed", range(5))
def test_computed_torque_random_ur5(seed):
    rng = np.random.default_rng(seed)
    _, S, Ml, Gl = ur5_lists()
    th, dth, ei, td, dtd, ddtd = rng.uniform(-2, 2, (6, 6))
    g = rng.normal(size=3)
    kp, ki, kd = rng.uniform(0, 50, 3)
    close(
        mr.ComputedTorque(th, dth, ei, g, Ml, Gl, S, td, dtd, ddtd, kp, ki, kd),
        ref.ComputedTorque(th, dth, ei, g, Ml, Gl, S, td, dtd, ddtd, kp, ki, kd),
    )


def _desired(thetastart, thetaend, N, dt):
    traj = np.array(ref.JointTrajectory(thetastart, thetaend, (N - 1) * dt, N, 5))
    d = np.zeros_like(traj)
    dd = np.zeros_like(traj)
    for i in range(N - 1):  # the reference docstring's finite differences
        d[i + 1] = (traj[i + 1] - traj[i]) / dt
        dd[i + 1] = (d[i + 1] - d[i]) / dt
    return traj, d, dd


def test_simulate_control_docstring_setup(no_show):
    # the reference docstring's example, shortened to 12 steps
    N, dt = 12, 0.01
    th0 = np.array([0.1, 0.1, 0.1])
    thd, dthd, ddthd = _desired(th0, np.array([np.pi / 2, np.pi, 1.5 * np.pi]), N, dt)
    gt = np.array([0.8, 0.2, -8.8])
    Mt = DOC_M.copy()
    Mt[0, 2, 3], Mt[1, :2, 3], Mt[2, 1:3, 3], Mt[3, 2, 3] = 0.1, [0.3, 0.2], [-0.2, 0.4], 0.2
    Gt = np.array(
        [
            np.diag([0.1, 0.1, 0.1, 4, 4, 4]),
            np.diag([0.3, 0.3, 0.1, 9, 9, 9]),
            np.diag([0.1, 0.1, 0.1, 3, 3, 3]),
        ]
    )
    args = (
        th0,
        np.array([0.1, 0.2, 0.3]),
        np.array([0, 0, -9.8]),
        np.ones((N, 6)),
        DOC_M,
        DOC_G,
        DOC_S,
        thd,
        dthd,
        ddthd,
        gt,
        Mt,
        Gt,
        20,
        10,
        18,
        dt,
        8,
    )
    tau_r, th_r = ref.SimulateControl(*args)
    tau_m, th_m = mr.SimulateControl(*args)
    close(tau_m, tau_r)
    close(th_m, th_r)


def test_simulate_control_ur5_wrong_model(no_show):
    rng = np.random.default_rng(3)
    _, S, Ml, Gl = ur5_lists()
    N, dt = 15, 0.02
    th0 = rng.uniform(-1, 1, 6)
    thd, dthd, ddthd = _desired(th0 + 0.05, th0 + rng.uniform(-1, 1, 6), N, dt)
    Gt = Gl * 1.2
    Mt = Ml.copy()
    Mt[2, 1, 3] += 0.03
    args = (
        th0,
        rng.uniform(-0.5, 0.5, 6),
        np.array([0, 0, -9.81]),
        rng.uniform(-2, 2, (N, 6)),
        Ml,
        Gl,
        S,
        thd,
        dthd,
        ddthd,
        np.array([0.2, 0, -9.6]),
        Mt,
        Gt,
        30,
        5,
        12,
        dt,
        3,
    )
    tau_r, th_r = ref.SimulateControl(*args)
    tau_m, th_m = mr.SimulateControl(*args)
    close(tau_m, tau_r)
    close(th_m, th_r)


def test_simulate_control_does_not_plot_unless_asked(monkeypatch):
    import matplotlib.pyplot as plt

    def boom(*a, **k):  # pragma: no cover - must not be called
        raise AssertionError("plt.show() called")

    monkeypatch.setattr(plt, "show", boom)
    _, S, Ml, Gl = arm3_lists()
    N = 5
    z = np.zeros((N, 3))
    out = mr.SimulateControl(
        np.zeros(3),
        np.zeros(3),
        [0, 0, -9.8],
        0,
        Ml,
        Gl,
        S,
        z + 0.1,
        z,
        z,
        [0, 0, -9.8],
        Ml,
        Gl,
        10,
        0,
        5,
        0.01,
        2,
    )
    assert len(out) == 2 and out[0].shape == (N, 3) and out[1].shape == (N, 3)
    tau, th, fig = mr.SimulateControl(
        np.zeros(3),
        np.zeros(3),
        [0, 0, -9.8],
        0,
        Ml,
        Gl,
        S,
        z + 0.1,
        z,
        z,
        [0, 0, -9.8],
        Ml,
        Gl,
        10,
        0,
        5,
        0.01,
        2,
        plot=True,
    )
    assert np.array_equal(th, out[1])
    assert len(fig.axes[0].lines) == 6  # actual and desired per joint
    # Ftipmat = 0 means no tip force: same as zeros
    tau0, th0 = mr.SimulateControl(
        np.zeros(3),
        np.zeros(3),
        [0, 0, -9.8],
        np.zeros((N, 6)),
        Ml,
        Gl,
        S,
        z + 0.1,
        z,
        z,
        [0, 0, -9.8],
        Ml,
        Gl,
        10,
        0,
        5,
        0.01,
        2,
    )
    assert np.array_equal(th0, th)


def _args3(N=4, **over):
    _, S, Ml, Gl = arm3_lists()
    z = np.zeros((N, 3))
    a = dict(
        thetalist=np.zeros(3),
        dthetalist=np.zeros(3),
        g=[0, 0, -9.8],
        Ftipmat=np.zeros((N, 6)),
        Mlist=Ml,
        Glist=Gl,
        Slist=S,
        thetamatd=z,
        dthetamatd=z,
        ddthetamatd=z,
        gtilde=[0, 0, -9.8],
        Mtildelist=Ml,
        Gtildelist=Gl,
        Kp=1.0,
        Ki=1.0,
        Kd=1.0,
        dt=0.01,
        intRes=1,
    )
    a.update(over)
    return a


@pytest.mark.parametrize(
    "over, name",
    [
        (dict(dt=0.0), "dt"),
        (dict(dt=-0.01), "dt"),
        (dict(intRes=0), "intRes"),
        (dict(Kp=-1.0), "Kp"),
        (dict(Ki=[1.0, 2.0]), "Ki"),
        (dict(Kd=np.eye(3)), "Kd"),
        (dict(dthetamatd=np.zeros((5, 3))), "dthetamatd"),
        (dict(ddthetamatd=np.zeros((4, 2))), "ddthetamatd"),
        (dict(Ftipmat=np.zeros((3, 6))), "Ftipmat"),
        (dict(thetalist=np.zeros(2)), "thetalist"),
        (dict(Gtildelist=arm3_lists()[3][:2]), "Gtildelist"),
    ],
)
def test_simulate_control_bad_input(over, name):
    with pytest.raises(ValueError, match=name):
        mr.SimulateControl(**_args3(**over))


def test_computed_torque_bad_input():
    _, S, Ml, Gl = arm3_lists()
    z = np.zeros(3)
    with pytest.raises(ValueError, match="Kp"):
        mr.ComputedTorque(z, z, z, [0, 0, -9.8], Ml, Gl, S, z, z, z, -1.0, 0, 0)
    with pytest.raises(ValueError, match="eint"):
        mr.ComputedTorque(z, z, np.zeros(2), [0, 0, -9.8], Ml, Gl, S, z, z, z, 1.0, 0, 0)
