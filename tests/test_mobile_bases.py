"""Wheeled bases (book 13.2) and odometry (13.4) against closed forms and numerical integration."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import mrkit.mobile as mob

R, L, W = 0.0475, 0.235, 0.15


def test_youbot_F_matches_capstone() -> None:
    a = 1 / (L + W)
    F = R / 4 * np.array([[-a, a, a, -a], [1, 1, 1, 1], [-1, 1, -1, 1]])
    H0 = np.array([[-L - W, 1, -1], [L + W, 1, 1], [L + W, 1, -1], [-L - W, 1, 1]]) / R  # eq. 13.10
    b = mob.youbot_base()
    np.testing.assert_allclose(b.F, F, atol=1e-15)
    np.testing.assert_allclose(b.H0, H0, atol=1e-12)
    np.testing.assert_allclose(b.F @ b.H0, np.eye(3), atol=1e-12)


def test_three_omni_eq_13_9() -> None:
    r, d = 0.05, 0.2
    s = np.sin(np.pi / 3)
    H0 = np.array([[-d, 1, 0], [-d, -0.5, -s], [-d, -0.5, s]]) / r
    b = mob.three_omni_base(r, d)
    np.testing.assert_allclose(b.H0, H0, atol=1e-12)
    np.testing.assert_allclose(b.F @ b.H0, np.eye(3), atol=1e-12)


def test_rows_eq_13_5_random_geometry() -> None:
    rng = np.random.default_rng(3)
    for _ in range(20):
        m = int(rng.integers(3, 7))
        x, y, beta = rng.normal(size=m), rng.normal(size=m), rng.uniform(-np.pi, np.pi, m)
        gamma, r = rng.uniform(-1.2, 1.2, m), rng.uniform(0.02, 0.2, m)
        b = mob.omni_base(x, y, beta, gamma, r)
        phi = rng.uniform(-np.pi, np.pi)
        rot = np.array([[1, 0, 0], [0, np.cos(phi), np.sin(phi)], [0, -np.sin(phi), np.cos(phi)]])
        for i in range(m):
            a = beta[i] + gamma[i]
            # wheel speed as (driving direction of the rollers' free axis) . (wheel-centre velocity) / r
            row = np.array([x[i] * np.sin(a) - y[i] * np.cos(a), np.cos(a), np.sin(a)]) / (
                r[i] * np.cos(gamma[i])
            )
            np.testing.assert_allclose(b.H0[i], row, atol=1e-12)
            np.testing.assert_allclose(b.H(phi)[i], row @ rot, atol=1e-12)
        np.testing.assert_allclose(b.F, np.linalg.pinv(b.H0), atol=1e-10)
        assert b.H([0.1, 0.2]).shape == (2, m, 3)


def test_h0_is_wheel_centre_velocity_along_free_direction() -> None:
    # independent derivation: the wheel centre moves at v_b + omega x p; the wheel rolls along
    # its heading while the roller slides freely along the direction at beta + gamma + pi/2
    rng = np.random.default_rng(4)
    x, y, beta, gamma, r = 0.3, -0.2, 0.7, 0.4, 0.05
    b = mob.omni_base([x], [y], [beta], [gamma], [r])
    for _ in range(5):
        w, vx, vy = rng.normal(size=3)
        vc = np.array([vx - w * y, vy + w * x])
        drive = np.array([np.cos(beta), np.sin(beta)])
        free = np.array([np.cos(beta + gamma + np.pi / 2), np.sin(beta + gamma + np.pi / 2)])
        # vc = r u drive + s free  ->  solve for u
        u, _s = np.linalg.solve(np.column_stack([r * drive, free]), vc)
        assert b.H0[0] @ [w, vx, vy] == pytest.approx(u, abs=1e-12)


def test_diff_drive_F() -> None:
    r, d = 0.1, 0.3
    b = mob.diff_drive(r, d)
    np.testing.assert_allclose(
        b.F, r * np.array([[-1 / (2 * d), 1 / (2 * d)], [0.5, 0.5], [0, 0]]), atol=1e-14
    )
    assert b.kind == "diff_drive" and mob.youbot_base().kind == "omnidirectional"
    v, w = mob.diff_drive_to_canonical(r, d, 2.0, 3.0)
    np.testing.assert_allclose(b.body_twist([2.0, 3.0]), [w, v, 0.0], atol=1e-14)


@pytest.mark.parametrize(
    "speeds, expected",
    [
        ((10, 10, 10, 10), (0.0, 10 * R, 0.0)),
        ((-10, 10, -10, 10), (0.0, 0.0, 10 * R)),
        ((-10, 10, 10, -10), (10 * R / (L + W), 0.0, 0.0)),
    ],
)
def test_youbot_known_motions(speeds: tuple[float, ...], expected: tuple[float, ...]) -> None:
    yb = mob.youbot()
    q = np.zeros(12)
    for _ in range(100):
        q = yb.next_state(q, list(speeds) + [0.0] * 5, 0.01)
    np.testing.assert_allclose(q[:3], expected, atol=1e-9)
    np.testing.assert_allclose(q[8:], np.array(speeds) * 1.0, atol=1e-12)


def test_known_values_rounded() -> None:
    assert 10 * R == pytest.approx(0.475, abs=1e-15)
    assert round(10 * R / (L + W), 3) == 1.234


def _integrate(F: np.ndarray, q0: np.ndarray, u: np.ndarray) -> np.ndarray:
    vb = F @ u

    def rhs(_t: float, q: np.ndarray) -> np.ndarray:
        c, s = np.cos(q[0]), np.sin(q[0])
        return np.array([vb[0], c * vb[1] - s * vb[2], s * vb[1] + c * vb[2]])

    return solve_ivp(rhs, (0, 1), q0, rtol=1e-12, atol=1e-12).y[:, -1]


def test_odometry_against_fine_integration_batched() -> None:
    rng = np.random.default_rng(5)
    for base in (mob.youbot_base(), mob.three_omni_base(0.05, 0.2), mob.diff_drive(0.1, 0.25)):
        m = base.n_wheels
        dtheta = rng.normal(scale=3, size=(6, m))
        dtheta[2] = 1.0  # for the youBot a pure translation: omega_bz = 0 exactly
        q0 = rng.normal(size=3)
        out = base.odometry(q0, dtheta)
        assert out.shape == (6, 3)
        q = q0
        for k in range(6):
            q = _integrate(base.F, q, dtheta[k])
            np.testing.assert_allclose(out[k], q, atol=1e-9)
        np.testing.assert_allclose(base.odometry(q0, dtheta[0]), out[0], atol=0)


def test_odometry_small_rotation_continuous() -> None:
    b = mob.youbot_base()
    u = np.array([1.0, 1.0, 1.0, 1.0]) + np.array([-1, 1, 1, -1]) * 1e-9
    q = b.odometry([0.3, 0, 0], u)
    q0 = b.odometry([0.3, 0, 0], [1.0, 1.0, 1.0, 1.0])
    np.testing.assert_allclose(q, q0, atol=1e-9)


def test_bad_input() -> None:
    b = mob.youbot_base()
    with pytest.raises(ValueError, match="dtheta"):
        b.odometry([0, 0, 0], [1.0, 2.0])
    with pytest.raises(ValueError, match="q0"):
        b.odometry([0, 0], [1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="dtheta"):
        b.odometry([0, 0, 0], [1.0, np.nan, 3.0, 4.0])
    with pytest.raises(ValueError, match="radius"):
        mob.mecanum_base(-0.1, 0.2, 0.2)
    with pytest.raises(ValueError, match="gamma"):
        mob.omni_base([0.0], [0.0], [0.0], [np.pi / 2], [0.1])
    with pytest.raises(ValueError, match="y"):
        mob.omni_base([0.0, 1.0], [0.0], [0.0, 0.0], [0.0, 0.0], [0.1, 0.1])
    with pytest.raises(ValueError, match="d"):
        mob.diff_drive(0.1, 0.0)
