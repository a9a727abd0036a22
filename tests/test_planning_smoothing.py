"""Smoothing (book sections 10.7-10.8): shortcutting, the collision-checked spline handed to the
time-optimal scaling of chapter 9, and the effort-minimising trajectory optimisation."""

import itertools

import numpy as np
import pytest

import mrkit.trajectory as tr
from mrkit import robots
from mrkit.planning import (
    PointWorld,
    optimize_effort,
    path_length,
    resample,
    rrt_connect,
    shortcut,
    smooth_path,
    time_optimal,
)
from mrkit.planning.smoothing import _stop_at_corners

BALLS = [([0.3, 0.3], 0.12), ([0.5, 0.7], 0.15), ([0.7, 0.35], 0.14), ([0.5, 0.5], 0.08)]


def outside(q):
    """Independent check of (N, 2) points against the balls."""
    return all(np.all(np.linalg.norm(q - c, axis=1) > r) for c, r in BALLS)


def dense(path, step=1e-4):
    return np.concatenate(
        [
            a + np.linspace(0, 1, max(2, int(np.linalg.norm(b - a) / step)))[:, None] * (b - a)
            for a, b in itertools.pairwise(path)
        ]
    )


@pytest.fixture(scope="module")
def planned():
    w = PointWorld([[0, 1], [0, 1]], balls=BALLS)
    r = rrt_connect(w, [0.05, 0.05], [0.95, 0.95], budget=None, iterations=5000, seed=0)
    return w, r.path


def test_shortcut_never_lengthens_and_stays_free(planned):
    w, p = planned
    for seed in range(5):
        s = shortcut(w, p, attempts=300, seed=seed)
        assert path_length(s) <= path_length(p) + 1e-12
        np.testing.assert_array_equal(s[[0, -1]], p[[0, -1]])
        assert outside(dense(s))
    # the same through a Python callback (margin of half the step)
    hit = lambda q: (
        not outside(q[None]) or any(np.linalg.norm(q - c) <= r + 0.001 for c, r in BALLS)
    )
    s = shortcut(hit, p, attempts=300, seed=0, resolution=0.002)
    assert path_length(s) <= path_length(p) and outside(dense(s))


def test_smoothed_spline_is_free_and_at_rest_at_the_ends(planned):
    w, p = planned
    jp = smooth_path(w, shortcut(w, p, 300), step=0.002)
    q = jp.evaluate(np.linspace(0, 1, 20001))
    assert outside(q[:, 0])
    np.testing.assert_allclose(q[[0, -1], 0], p[[0, -1]], atol=1e-12)
    np.testing.assert_allclose(q[[0, -1], 1], 0, atol=1e-12)


def test_stop_at_corners_is_the_polyline_itself():
    p = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]])
    jp = _stop_at_corners(p)
    knots = np.array([0.0, 1 / 3, 1.0])
    q = jp.evaluate(knots)
    np.testing.assert_allclose(q[:, 0], p, atol=1e-12)
    np.testing.assert_allclose(q[:, 1], 0, atol=1e-9)  # at rest at every waypoint
    mid = jp.evaluate([1 / 6])[0, 0]
    assert mid[1] == pytest.approx(0.0) and 0 < mid[0] < 1


def test_time_optimal_motion_of_a_ur5_around_joint_space_obstacles():
    ur5 = robots.ur5()
    lim = np.tile([-np.pi, np.pi], (6, 1))
    w = PointWorld(lim, balls=[(np.zeros(6), 0.6), ([0.8, -0.5, 0.5, 0.0, 0.8, 0.0], 0.4)])
    a = np.array([-1.0, -1.0, 1.0, 0.0, 1.0, 0.0])
    b = np.array([1.2, -0.2, -0.6, 0.3, 0.6, 0.2])
    r = rrt_connect(w, a, b, budget=None, iterations=5000, seed=1)
    tau_max = np.array([150, 150, 150, 28, 28, 28])
    res, jp = time_optimal(ur5, w, shortcut(w, r.path, 200), tau_max=tau_max, vel_max=3.0)
    t = np.linspace(0, res.total_time, 2001)
    js = res.joint_trajectory(t)
    assert not w.in_collision(js.theta).any()
    tau = ur5.rnea(js.theta, js.dtheta, js.ddtheta, g=(0, 0, -9.81))
    assert np.all(np.abs(tau) <= tau_max * (1 + 1e-6))
    np.testing.assert_allclose(js.theta[[0, -1]], [a, b], atol=1e-9)


def test_effort_optimisation_lowers_effort_and_keeps_clearance(planned):
    w, p = planned
    s = shortcut(w, p, 300)
    o = optimize_effort(w, s, duration=1.0, knots=12, clearance=0.01)
    assert o.success, o.message
    assert o.effort < o.initial_effort
    np.testing.assert_allclose(o.path[[0, -1]], p[[0, -1]])
    mids = 0.5 * (o.path[1:] + o.path[:-1])
    assert np.all(w.distance(np.vstack([o.path, mids])) >= 0.01 - 1e-6)
    # against an independent evaluation of the objective on the result
    dt = 1.0 / 11
    qe = np.vstack([o.path[:1], o.path, o.path[-1:]])
    acc = (qe[2:] - 2 * qe[1:-1] + qe[:-2]) / dt**2
    assert o.effort == pytest.approx(np.sum(acc**2) * dt)
    with pytest.raises(TypeError, match="distance"):
        optimize_effort(lambda q: False, s)
    np.testing.assert_allclose(resample(s, 5)[[0, -1]], s[[0, -1]])


def test_bad_paths():
    w = PointWorld([[0, 1], [0, 1]])
    with pytest.raises(ValueError, match="path"):
        shortcut(w, np.zeros(3))
    with pytest.raises(ValueError, match="does not move"):
        smooth_path(w, np.zeros((3, 2)))
    assert isinstance(smooth_path(w, [[0, 0], [1, 1]]), tr.JointPath)
