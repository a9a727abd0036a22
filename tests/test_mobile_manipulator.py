"""Mobile manipulation (book 13.5): T_se, J_e, next_state and the task-space feedback controller,
against the reference modern_robotics package, finite differences and closed loops."""

from __future__ import annotations

import modern_robotics as mr
import numpy as np
import pytest

import mrkit.mobile as mob
import mrkit.se3 as se3

T_B0 = np.array([[1, 0, 0, 0.1662], [0, 1, 0, 0], [0, 0, 1, 0.0026], [0, 0, 0, 1.0]])
M_0E = np.array([[1, 0, 0, 0.033], [0, 1, 0, 0], [0, 0, 1, 0.6546], [0, 0, 0, 1.0]])
BLIST = np.array(
    [
        [0, 0, 1, 0, 0.033, 0],
        [0, -1, 0, -0.5076, 0, 0],
        [0, -1, 0, -0.3526, 0, 0],
        [0, -1, 0, -0.2176, 0, 0],
        [0, 0, 1, 0, 0, 0],
    ]
).T


def _tsb(q: np.ndarray) -> np.ndarray:
    c, s = np.cos(q[0]), np.sin(q[0])
    return np.array([[c, -s, 0, q[1]], [s, c, 0, q[2]], [0, 0, 1, 0.0963], [0, 0, 0, 1]])


def test_T_se_against_modern_robotics() -> None:
    yb = mob.youbot()
    rng = np.random.default_rng(0)
    cfg = rng.uniform(-1, 1, size=(20, 12))
    T = yb.T_se(cfg)
    assert T.shape == (20, 4, 4)
    for k in range(20):
        ref = _tsb(cfg[k]) @ T_B0 @ mr.FKinBody(M_0E, BLIST, cfg[k, 3:8])
        np.testing.assert_allclose(T[k], ref, atol=1e-12)


def test_jacobian_e_blocks_and_finite_differences() -> None:
    yb = mob.youbot()
    rng = np.random.default_rng(1)
    F6 = np.zeros((6, 4))
    F6[2:5] = mob.youbot_base().F
    for _ in range(10):
        cfg = rng.uniform(-1, 1, 12)
        J = yb.jacobian_e(cfg)
        T0e = mr.FKinBody(M_0E, BLIST, cfg[3:8])
        np.testing.assert_allclose(J[:, 4:], mr.JacobianBody(BLIST, cfg[3:8]), atol=1e-12)
        np.testing.assert_allclose(
            J[:, :4], mr.Adjoint(mr.TransInv(T0e) @ mr.TransInv(T_B0)) @ F6, atol=1e-12
        )
        # the twist produced by each control, by central differences of next_state
        X = yb.T_se(cfg)
        h = 1e-6
        for i in range(9):
            u = np.zeros(9)
            u[i] = 1.0
            Xp = yb.T_se(yb.next_state(cfg, u, h))
            Xm = yb.T_se(yb.next_state(cfg, -u, h))
            Vb = (se3.log(np.linalg.inv(X) @ Xp) - se3.log(np.linalg.inv(X) @ Xm)) / (2 * h)
            np.testing.assert_allclose(J[:, i], Vb, atol=1e-7)


def test_next_state_clipping_and_euler() -> None:
    yb = mob.youbot()
    cfg = np.arange(12) * 0.1
    u = np.array([20, -30, 5, 0, 1, -2, 3, -40, 0.5])
    nxt = yb.next_state(cfg, u, 0.01, max_speed=10)
    uc = np.clip(u, -10, 10)
    np.testing.assert_allclose(nxt[3:8], cfg[3:8] + uc[4:] * 0.01, atol=1e-15)
    np.testing.assert_allclose(nxt[8:], cfg[8:] + uc[:4] * 0.01, atol=1e-15)
    np.testing.assert_allclose(
        nxt[:3], mob.youbot_base().odometry(cfg[:3], uc[:4] * 0.01), atol=1e-15
    )


def test_feedforward_only_when_gains_zero() -> None:
    rng = np.random.default_rng(2)
    for _ in range(10):
        X = se3.exp(rng.normal(size=6))
        Xd = se3.exp(rng.normal(size=6))
        Xd_next = Xd @ se3.exp(rng.normal(size=6) * 0.01)
        r = mob.feedback_control(X, Xd, Xd_next, 0.0, 0.0, 0.01)
        Vd = se3.log(np.linalg.inv(Xd) @ Xd_next) / 0.01
        np.testing.assert_allclose(r.V_d, Vd, atol=1e-10)
        np.testing.assert_allclose(r.V, mr.Adjoint(np.linalg.inv(X) @ Xd) @ Vd, atol=1e-9)
        np.testing.assert_allclose(r.X_err, se3.log(np.linalg.inv(X) @ Xd), atol=1e-12)
        np.testing.assert_allclose(r.integral, r.X_err * 0.01, atol=1e-15)
        r2 = mob.feedback_control(
            X, Xd, Xd_next, np.arange(6.0), 2 * np.eye(6), 0.01, integral=np.ones(6)
        )
        np.testing.assert_allclose(
            r2.V, r.V + np.arange(6.0) * r.X_err + 2 * (np.ones(6) + r.X_err * 0.01), atol=1e-9
        )


def _reference(t: np.ndarray) -> np.ndarray:
    """A feasible youBot motion: configurations along smooth functions of time."""
    cfg = np.zeros((t.size, 12))
    cfg[:, 0] = 0.3 * np.sin(0.5 * t)
    cfg[:, 1] = 0.2 * t
    cfg[:, 2] = 0.1 * np.sin(t)
    cfg[:, 3:8] = np.array([0.0, -0.3, -0.6, -0.9, 0.0]) + 0.2 * np.sin(
        np.outer(t, [0.7, 0.5, 0.9, 0.3, 1.1])
    )
    return cfg


def test_closed_loop_converges_from_30_degrees_and_20_cm() -> None:
    yb = mob.youbot()
    dt = 0.01
    t = np.arange(0, 6 + dt / 2, dt)
    Xd = yb.T_se(_reference(t))
    cfg = _reference(t[:1])[0].copy()
    cfg[0] += np.pi / 6  # 30 deg of chassis heading
    cfg[1] += 0.2  # and 20 cm
    X0 = yb.T_se(cfg)
    err0 = se3.log(np.linalg.inv(X0) @ Xd[0])
    assert np.linalg.norm(err0[:3]) == pytest.approx(np.pi / 6, abs=1e-9)
    integral = np.zeros(6)
    errs = []
    for k in range(t.size - 1):
        r = mob.feedback_control(
            yb.T_se(cfg), Xd[k], Xd[k + 1], 6.0, 9.0, dt, integral, robot=yb, config=cfg
        )
        integral = r.integral
        errs.append(np.linalg.norm(r.X_err))
        cfg = yb.next_state(cfg, r.controls, dt)
    assert errs[0] > 0.5
    assert max(errs[-100:]) < 1e-3
    # Kp = 6, Ki = 9: error dynamics s^2 + 6 s + 9 = (s + 3)^2; after 3 s below 1 % of the start
    assert max(errs[300:]) < 0.01 * errs[0]


def test_joint_limit_avoidance_drops_columns() -> None:
    limits = np.array([[-3, 3], [-3, 3], [-3, -0.2], [-3, -0.2], [-3, 3.0]])
    yb = mob.youbot(joint_limits=limits)
    cfg = np.zeros(12)
    cfg[5], cfg[6] = -0.21, -0.21
    X = yb.T_se(cfg)
    # a twist that would need joints 3 and 4 to move upward past -0.2
    u_probe = np.zeros(9)
    u_probe[6] = u_probe[7] = 5.0
    V = yb.jacobian_e(cfg) @ u_probe
    u_free, d_free = yb.speeds(cfg, V, 0.01, avoid_limits=False)
    u, dropped = yb.speeds(cfg, V, 0.01)
    assert not any(d_free)
    assert u_free[6] > 0 and u_free[7] > 0
    assert dropped[2] and dropped[3]
    assert u[6] == 0.0 and u[7] == 0.0
    nxt = yb.next_state(cfg, u, 0.01)
    assert nxt[5] <= -0.2 and nxt[6] <= -0.2
    # the dropped solve is the pseudo-inverse of J_e with those columns zeroed
    J = yb.jacobian_e(cfg)
    J[:, 6:8] = 0
    np.testing.assert_allclose(
        u, np.linalg.pinv(J, rcond=1e-3 / np.linalg.norm(J, 2)) @ V, atol=1e-9
    )
    del X


def test_bad_input() -> None:
    yb = mob.youbot()
    with pytest.raises(ValueError, match="config"):
        yb.next_state(np.zeros(11), np.zeros(9), 0.01)
    with pytest.raises(ValueError, match="controls"):
        yb.next_state(np.zeros(12), np.zeros(8), 0.01)
    with pytest.raises(ValueError, match="dt"):
        yb.next_state(np.zeros(12), np.zeros(9), -0.01)
    with pytest.raises(ValueError, match="max_speed"):
        yb.next_state(np.zeros(12), np.zeros(9), 0.01, max_speed=-1)
    with pytest.raises(ValueError, match="config"):
        yb.T_se(np.full(12, np.nan))
    with pytest.raises(ValueError, match="config"):
        yb.jacobian_e(np.zeros(9))
    with pytest.raises(ValueError, match="dt"):
        mob.feedback_control(np.eye(4), np.eye(4), np.eye(4), 1, 0, 0.0)
    with pytest.raises(ValueError, match="Kp"):
        mob.feedback_control(np.eye(4), np.eye(4), np.eye(4), np.ones(5), 0, 0.01)
    with pytest.raises(ValueError, match="Xd"):
        mob.feedback_control(np.eye(4), 2 * np.eye(4), np.eye(4), 1, 0, 0.01)
    with pytest.raises(ValueError, match="config"):
        mob.feedback_control(np.eye(4), np.eye(4), np.eye(4), 1, 0, 0.01, robot=yb)
