"""Paths (joint lines, constant screw, decoupled Cartesian) and via-point trajectories."""

import numpy as np
import pytest
from scipy.linalg import expm, logm
from scipy.spatial.transform import Rotation

import mrkit.trajectory as tr

rng = np.random.default_rng(99)


def pose(r: np.random.Generator) -> np.ndarray:
    X = np.eye(4)
    w = r.normal(size=3)
    X[:3, :3] = Rotation.from_rotvec(w * r.uniform(0.1, 2.5) / np.linalg.norm(w)).as_matrix()
    X[:3, 3] = r.normal(size=3)
    return X


def vee(M: np.ndarray) -> np.ndarray:
    return np.array([M[2, 1], M[0, 2], M[1, 0], M[0, 3], M[1, 3], M[2, 3]])


@pytest.mark.parametrize("fn", [tr.screw_trajectory, tr.cartesian_trajectory])
@pytest.mark.parametrize("scaling", [tr.cubic(2.0), tr.quintic(2.0), tr.s_curve(0.8, 1.5, 6.0)])
def test_twists_match_finite_differences(fn, scaling) -> None:
    Xs, Xe = pose(rng), pose(rng)
    T = scaling.duration
    t = np.linspace(0.05 * T, 0.95 * T, 9)
    h = 1e-6
    r, rp, rm = fn(Xs, Xe, scaling, t), fn(Xs, Xe, scaling, t + h), fn(Xs, Xe, scaling, t - h)
    assert r.poses.shape == (9, 4, 4) and r.twists_body.shape == (9, 6)
    for k in range(len(t)):
        Xd = (rp.poses[k] - rm.poses[k]) / (2 * h)
        Xi = np.linalg.inv(r.poses[k])
        np.testing.assert_allclose(vee(Xi @ Xd), r.twists_body[k], atol=1e-7)
        np.testing.assert_allclose(vee(Xd @ Xi), r.twists_space[k], atol=1e-7)
        np.testing.assert_allclose(
            (rp.twists_body[k] - rm.twists_body[k]) / (2 * h), r.accels_body[k], atol=1e-6
        )
        np.testing.assert_allclose(
            (rp.twists_space[k] - rm.twists_space[k]) / (2 * h), r.accels_space[k], atol=1e-6
        )


def test_end_poses_exact_and_screw_closed_form() -> None:
    for _ in range(5):
        Xs, Xe = pose(rng), pose(rng)
        for fn in (tr.screw_trajectory, tr.cartesian_trajectory):
            r = fn(Xs, Xe, tr.cubic(1.0), [0.0, 1.0])
            np.testing.assert_allclose(r.poses[0], Xs, atol=1e-14)
            np.testing.assert_allclose(r.poses[1], Xe, atol=1e-12)
            np.testing.assert_array_equal(r.twists_body[0], 0.0)
        # constant screw with scipy's matrix exp/log (independent implementation)
        r = tr.screw_trajectory(Xs, Xe, tr.cubic(1.0), [0.3])
        s = float(tr.cubic(1.0)(0.3))
        L = np.real(logm(np.linalg.inv(Xs) @ Xe))
        np.testing.assert_allclose(r.poses[0], Xs @ expm(L * s), atol=1e-10)
        # decoupled: the origin moves on the straight line
        r = tr.cartesian_trajectory(Xs, Xe, tr.cubic(1.0), [0.3])
        np.testing.assert_allclose(
            r.poses[0][:3, 3], Xs[:3, 3] + s * (Xe[:3, 3] - Xs[:3, 3]), atol=1e-14
        )


def test_screw_body_twist_is_constant_direction() -> None:
    Xs, Xe = pose(rng), pose(rng)
    r = tr.screw_trajectory(Xs, Xe, tr.quintic(3.0), np.linspace(0.1, 2.9, 7))
    d = r.twists_body / np.linalg.norm(r.twists_body, axis=1, keepdims=True)
    np.testing.assert_allclose(d, np.broadcast_to(d[0], d.shape), atol=1e-12)


def test_joint_trajectory_derivatives() -> None:
    a, b = rng.normal(size=(2, 4))
    sc = tr.trapezoidal(v_max=0.7, a_max=2.0)
    t = np.linspace(0, sc.duration, 31)
    r = tr.joint_trajectory(a, b, sc, t)
    np.testing.assert_allclose(r.theta[-1], b, atol=1e-12)
    np.testing.assert_allclose(r.dtheta, sc.sdot(t)[:, None] * (b - a), atol=1e-14)
    with pytest.raises(ValueError, match="theta_end"):
        tr.joint_trajectory([0, 1], [1], sc, t)


def test_bad_poses_raise() -> None:
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(ValueError, match="X_start"):
        tr.screw_trajectory(bad, np.eye(4), tr.cubic(1.0), [0.5])
    with pytest.raises(ValueError, match="X_end"):
        tr.cartesian_trajectory(np.eye(4), np.eye(3), tr.cubic(1.0), [0.5])


# ---------------------------------------------------------------- via points


TIMES = np.array([0.0, 1.0, 2.5, 3.0, 4.2])
POINTS = rng.normal(size=(5, 3))


@pytest.mark.parametrize("how", ["spline", "heuristic", "given"])
@pytest.mark.parametrize("order", [3, 5])
def test_via_points_interpolate(how: str, order: int) -> None:
    vel = rng.normal(size=POINTS.shape) if how == "given" else how
    v = tr.via_points(TIMES, POINTS, vel, order=order)
    ev = v.evaluate(TIMES, 2)
    np.testing.assert_allclose(ev[:, 0], POINTS, atol=1e-12)
    if how == "given":
        np.testing.assert_allclose(ev[:, 1], vel, atol=1e-10)
    else:
        np.testing.assert_allclose(ev[[0, -1], 1], 0.0, atol=1e-12)
    # continuity of velocity (always) and acceleration (spline, quintic) across the via points
    for tk in TIMES[1:-1]:
        lo, hi = v.evaluate(tk - 1e-9, 2), v.evaluate(tk + 1e-9, 2)
        np.testing.assert_allclose(lo[:2], hi[:2], atol=1e-6)
        if how == "spline" or order == 5:
            np.testing.assert_allclose(lo[2], hi[2], atol=1e-5)
    # derivatives against finite differences inside a segment
    t = np.array([0.4, 1.7, 3.6])
    h = 1e-6
    fd = (v(t + h) - v(t - h)) / (2 * h)
    np.testing.assert_allclose(fd, v.evaluate(t, 1)[:, 1], atol=1e-6)


def test_cubic_spline_matches_scipy() -> None:
    from scipy.interpolate import CubicSpline

    v = tr.via_points(TIMES, POINTS, "spline")
    cs = CubicSpline(TIMES, POINTS, bc_type="clamped")
    t = np.linspace(0, TIMES[-1], 57)
    np.testing.assert_allclose(v(t), cs(t), atol=1e-12)


def test_heuristic_velocity_rule() -> None:
    # the neighbouring average velocities are 1 and 2: mean 1.5; they differ in sign: 0
    v = tr.via_points([0, 1, 2, 3], [[0.0], [1.0], [3.0], [2.0]], "heuristic")
    np.testing.assert_allclose(v.evaluate([1.0, 2.0], 1)[:, 1, 0], [1.5, 0.0], atol=1e-14)


def test_book_cubic_via_coefficients() -> None:
    # eqs. 9.18 to 9.21: a2 = (3 dq - (2 v0 + v1) T)/T^2, a3 = (-2 dq + (v0 + v1) T)/T^3
    v = tr.via_points([0.0, 2.0], [[1.0], [4.0]], [[0.5], [-1.0]])
    T, dq, v0, v1 = 2.0, 3.0, 0.5, -1.0
    c = v.polynomial.coefficients[0, 0]
    np.testing.assert_allclose(
        c,
        [1.0, v0, (3 * dq - (2 * v0 + v1) * T) / T**2, (-2 * dq + (v0 + v1) * T) / T**3],
        atol=1e-14,
    )


def test_via_points_errors() -> None:
    with pytest.raises(ValueError, match="increasing"):
        tr.via_points([0, 2, 1], [[0], [1], [2]])
    with pytest.raises(ValueError, match="order"):
        tr.via_points([0, 1], [[0], [1]], order=4)
    with pytest.raises(ValueError):
        tr.via_points([0, 1], [[0], [1]], "fancy")
