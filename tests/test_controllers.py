"""Controllers of mrkit.control: single evaluations against independent formulas, the
exercise 11.4 velocity-control responses against their closed forms, task-space, hybrid
motion-force and impedance control in closed loop, and bad gains."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import ur5_lists
from mrkit import se3
from mrkit.control import (
    ComputedTorque,
    ForceControl,
    HybridMotionForce,
    Impedance,
    JointPID,
    JointVelocityPI,
    PDGravity,
    Reference,
    ReferenceSample,
    State,
    TaskComputedTorque,
    TaskVelocityPI,
    simulate,
)

TH0 = np.array([0.3, -0.9, 1.1, -0.6, -1.2, 0.4])


@pytest.fixture(scope="module")
def ur5():
    M, S, Ml, Gl = ur5_lists()
    return mrkit.OpenChain(M, S, Ml, Gl)


def one_dof():
    """A frictionless unit-mass slider along x (prismatic): the plant theta'' = tau."""
    S = np.array([[0, 0, 0, 1.0, 0, 0]]).T
    return mrkit.OpenChain(np.eye(4), S, [np.eye(4), np.eye(4)], [np.diag([1, 1, 1, 1.0, 1, 1])])


def test_joint_torque_laws_match_formulas(ur5):
    rng = np.random.default_rng(0)
    th, dth, td, dtd, ddtd = rng.uniform(-1, 1, (5, 6))
    kp, ki, kd = rng.uniform(1, 10, (3, 6))
    wrong = mrkit.OpenChain(*ur5_lists()[:3], ur5_lists()[3] * 0.7)
    st, r = State(th, dth), ReferenceSample(td, dtd, ddtd)
    e, de = td - th, dtd - dth
    g = np.array([0.1, 0.2, -9.7])
    # the first call has a zero integral
    np.testing.assert_allclose(JointPID(ur5, kp, ki, kd)(0.0, st, r), kp * e + kd * de, atol=1e-12)
    np.testing.assert_allclose(
        PDGravity(wrong, kp, kd, g=g)(0.0, st, r),
        kp * e + kd * de + wrong.gravity_forces(th, g=g),
        atol=1e-10,
    )
    ct = ComputedTorque(wrong, kp, ki, kd, g=g)
    expect = wrong.mass_matrix(th) @ (ddtd + kp * e + kd * de) + wrong.rnea(
        th, dth, np.zeros(6), g=g
    )
    np.testing.assert_allclose(ct(0.0, st, r), expect, atol=1e-10)
    # the integral: left Riemann sum over the call times
    ct(0.5, st, r)
    out = ct(0.75, st, r)
    eint = 0.5 * e + 0.25 * e
    expect = wrong.mass_matrix(th) @ (ddtd + kp * e + ki * eint + kd * de) + wrong.rnea(
        th, dth, np.zeros(6), g=g
    )
    np.testing.assert_allclose(out, expect, atol=1e-10)


def _run_velocity(kp, ki, dt=1e-4, T=1.0):
    """Exercise 11.4: theta_d(t) = t, theta(0) = 0.2 (so theta_e(0) = -0.2), no feedforward."""
    chain = one_dof()
    N = int(round(T / dt))
    t = np.arange(N) * dt
    ref = Reference(theta=t[:, None], dtheta=np.ones((N, 1)))
    c = JointVelocityPI(kp, ki, n=1, feedforward=False)
    log = simulate(chain, c, ref, dt, theta0=[0.2])
    return t, log.error[:, 0]


def test_exercise_11_4_p_control_closed_form():
    kp, dt = 20.0, 1e-4
    t, e = _run_velocity(kp, 0.0, dt)
    k = np.arange(len(t))
    # the simulation is the exact Euler map e_{k+1} = e_k + dt (1 - kp e_k)
    np.testing.assert_allclose(e, 1 / kp + (-0.2 - 1 / kp) * (1 - kp * dt) ** k, atol=1e-12)
    # and approaches the continuous closed form c/kp + (e0 - c/kp) exp(-kp t), c = 1
    np.testing.assert_allclose(e, 1 / kp + (-0.2 - 1 / kp) * np.exp(-kp * t), atol=5e-4)
    assert abs(e[-1] - 1 / kp) < 1e-6  # steady-state error 1/kp = 0.05


def test_exercise_11_4_pi_control_closed_form():
    kp, ki = 20.0, 200.0
    t, e = _run_velocity(kp, ki)
    wn, zeta = np.sqrt(ki), kp / (2 * np.sqrt(ki))
    wd = wn * np.sqrt(1 - zeta**2)
    e0, de0 = -0.2, 1 + 0.2 * kp
    c1, c2 = e0, (de0 + zeta * wn * e0) / wd
    closed = np.exp(-zeta * wn * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    np.testing.assert_allclose(e, closed, atol=2e-3)
    assert abs(e[-1]) < 1e-4  # no steady-state error with PI


def test_feedforward_velocity_control_has_no_steady_error():
    t, _ = _run_velocity(20.0, 0.0)
    chain = one_dof()
    N = len(t)
    ref = Reference(theta=t[:, None], dtheta=np.ones((N, 1)))
    log = simulate(chain, JointVelocityPI(20.0, n=1), ref, 1e-4, theta0=[0.2])
    assert abs(log.error[-1, 0]) < 1e-8


def test_task_velocity_control_converges_on_pose(ur5):
    Xd = ur5.fk(TH0 + np.array([0.2, -0.15, 0.1, 0.2, -0.1, 0.25]))
    N = 2000
    ref = Reference(X=np.repeat(Xd[None], N, 0))
    log = simulate(ur5, TaskVelocityPI(ur5, 5.0), ref, 2e-3, theta0=TH0)
    assert np.linalg.norm(log.error[0]) > 0.1
    X = ur5.fk(log.theta[-1])
    np.testing.assert_allclose(X, Xd, atol=1e-6)


def test_task_computed_torque_converges_on_pose(ur5):
    Xd = ur5.fk(TH0 + np.array([0.15, -0.1, 0.1, 0.1, -0.1, 0.2]))
    N = 3000
    ref = Reference(X=np.repeat(Xd[None], N, 0))
    log = simulate(ur5, TaskComputedTorque(ur5, 64.0, 0.0, 16.0), ref, 1e-3, theta0=TH0)
    np.testing.assert_allclose(ur5.fk(log.theta[-1]), Xd, atol=1e-6)
    assert np.abs(log.dtheta[-1]).max() < 1e-4


def _wall(ur5, k_env=1e4, b_env=300.0):
    """A spring-damper wall through the initial end-effector position, normal to its z axis:
    the wrench (in {b}) the end-effector applies to it is (0, R^T f_s) with f_s = (k d + b d') n."""
    X0 = ur5.fk(TH0)
    n, p0 = X0[:3, 2].copy(), X0[:3, 3].copy()

    def env(t, th, dth):
        X = ur5.fk(th)
        R, p = X[:3, :3], X[:3, 3]
        d = n @ (p - p0)
        if d <= 0:
            return np.zeros(6)
        v = R @ (ur5.jacobian_body(th) @ dth)[3:]
        f = max(k_env * d + b_env * (n @ v), 0.0) * n
        return np.concatenate([np.zeros(3), R.T @ f])

    return X0, env


def test_hybrid_motion_force_holds_force_against_wall(ur5):
    X0, env = _wall(ur5)
    N = 2000
    Fd = np.array([0, 0, 0, 0, 0, 10.0])  # push 10 N along the end-effector's z
    ref = Reference(X=np.repeat(X0[None], N, 0), F=np.repeat(Fd[None], N, 0))
    c = HybridMotionForce(ur5, [5], kp=100.0, ki=0.0, kd=20.0, kfp=0.5, kfi=20.0)
    log = simulate(ur5, c, ref, 1e-3, theta0=TH0, environment=env, substeps=2)
    fz = log.wrench[:, 5]
    assert fz[0] == 0.0 and abs(fz[-1] - 10.0) < 0.05
    assert np.abs(fz[-200:] - 10.0).max() < 0.1  # settled
    # the free directions hold the pose: the end-effector moved only into the wall (~1 mm)
    X = ur5.fk(log.theta[-1])
    assert np.linalg.norm(X[:3, 3] - X0[:3, 3]) < 2e-3
    assert np.abs(X[:3, :3] - X0[:3, :3]).max() < 5e-3


def test_force_control_applies_commanded_force(ur5):
    X0, env = _wall(ur5)
    N = 2000
    Fd = np.array([0, 0, 0, 0, 0, 8.0])
    ref = Reference(F=np.repeat(Fd[None], N, 0))
    c = ForceControl(ur5, kfp=0.5, kfi=20.0, kv=np.diag([1, 1, 1, 20, 20, 0.0]))
    log = simulate(ur5, c, ref, 1e-3, theta0=TH0, environment=env, substeps=2)
    assert abs(log.wrench[-1, 5] - 8.0) < 0.1


def test_impedance_steady_deflection_is_compliance_times_force(ur5):
    X0 = ur5.fk(TH0)
    N = 4000
    K = np.diag([20.0, 20, 20, 400, 400, 400])
    B = np.diag([8.0, 8, 8, 120, 120, 120])
    ftip = np.array([0.1, 0, 0, 0, 2.0, 4.0])  # the end-effector pushes on the environment
    ref = Reference(X=np.repeat(X0[None], N, 0))
    log = simulate(
        ur5, Impedance(ur5, K, B), ref, 1e-3, theta0=TH0, f_tip=np.repeat(ftip[None], N, 0)
    )
    xe = se3.log(se3.inverse(ur5.fk(log.theta[-1])) @ X0)
    np.testing.assert_allclose(xe, np.linalg.solve(K, ftip), atol=1e-6)


def test_hybrid_projection_properties(ur5):
    c = HybridMotionForce(ur5, [3, 5], 1, 0, 1, 1)
    J = ur5.jacobian_body(TH0)
    Lam = np.linalg.inv(J @ np.linalg.solve(ur5.mass_matrix(TH0), J.T))
    P = c.projection(Lam)
    np.testing.assert_allclose(P @ P, P, atol=1e-10)  # a projection
    np.testing.assert_allclose(P @ c.A.T, 0, atol=1e-10)  # constraint wrenches are removed
    np.testing.assert_allclose(np.linalg.matrix_rank(P), 4)


@pytest.mark.parametrize(
    "make, name",
    [
        (lambda c: JointPID(c, -1.0), "Kp"),
        (lambda c: JointPID(c, 1.0, [1, 2]), "Ki"),
        (lambda c: PDGravity(c, 1.0, np.ones((6, 6))), "Kd"),
        (lambda c: ComputedTorque(c, 1, 1, 1, g=[0, 0]), "g"),
        (lambda c: TaskVelocityPI(c, np.ones(5)), "Kp"),
        (lambda c: TaskComputedTorque(c, 1, 1, -np.eye(6)), "Kd"),
        (lambda c: TaskComputedTorque(c, np.triu(np.ones((6, 6))), 0, 1), "Kp"),
        (lambda c: Impedance(c, np.diag([1.0] * 5 + [-1.0]), 1), "stiffness"),
        (lambda c: HybridMotionForce(c, [7], 1, 0, 1, 1), "constraints"),
        (lambda c: HybridMotionForce(c, np.ones((2, 5)), 1, 0, 1, 1), "constraints"),
        (lambda c: ForceControl(c, [np.nan] * 6), "Kfp"),
        (lambda c: JointVelocityPI("a", n=2), "Kp"),
    ],
)
def test_bad_gains(ur5, make, name):
    with pytest.raises((ValueError, TypeError), match=name):
        make(ur5)


def test_controller_model_needs_inertias():
    bare = mrkit.OpenChain(np.eye(4), np.array([[0, 0, 1.0, 0, 0, 0]]).T)
    with pytest.raises(ValueError, match="model"):
        ComputedTorque(bare, 1, 1, 1)
