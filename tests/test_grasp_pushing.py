"""The planar pusher's motion cone (mrkit.grasp.pushing) against the quasistatic conditions it
must satisfy: limit-surface normality, Coulomb friction at the pusher, matching normal
velocity, and sticking or slip opposite to the friction's tangential part."""

from __future__ import annotations

import numpy as np
import pytest

from mrkit import grasp


def test_push_satisfies_the_quasistatic_conditions():
    rng = np.random.default_rng(0)
    modes = {"sticking": 0, "sliding": 0, "breaking": 0}
    for _ in range(1000):
        a = rng.uniform(0, 2 * np.pi)
        p = 0.5 * np.array([np.cos(a), np.sin(a)])  # on a disc of radius 0.5
        n = -p / np.linalg.norm(p) + 0.3 * rng.standard_normal(2)
        n /= np.linalg.norm(n)
        mu, c = rng.uniform(0, 1), rng.uniform(0.2, 0.6)
        v = rng.standard_normal(2)
        r = grasp.push(p, n, mu, c, v)
        modes[r.mode] += 1
        if r.mode == "breaking":
            assert n @ v <= 0 and np.allclose(r.twist, 0)
            continue
        f = r.force
        t = np.array([-n[1], n[0]])
        # Coulomb: f . n = 1 and |f . t| <= mu
        assert f @ n == pytest.approx(1.0) and abs(f @ t) <= mu + 1e-9
        # ellipsoidal limit surface: the twist is parallel to H w(f), same sense
        w = np.array([p[0] * f[1] - p[1] * f[0], f[0], f[1]])
        Hw = w * np.array([1 / c**2, 1, 1])
        assert np.allclose(np.cross(r.twist, Hw), 0, atol=1e-9) and r.twist @ Hw > 0
        # the slider's contact point keeps up with the pusher along the normal
        vp = r.twist[1:] + r.twist[0] * np.array([-p[1], p[0]])
        assert n @ vp == pytest.approx(n @ v)
        slip = (v - vp) @ t  # pusher's tangential velocity relative to the slider
        if r.mode == "sticking":
            assert np.allclose(vp, v)
        else:
            # sliding: the friction is on the cone edge, dragging the slider along the slip
            assert abs(f @ t) == pytest.approx(mu)
            assert abs(slip) > 1e-12 and (mu == 0 or slip * (f @ t) > 0)
    assert min(modes.values()) > 50


def test_push_through_the_centre_translates():
    for mu in (0.0, 0.3, 1.0):
        r = grasp.push([-1.0, 0.0], [1.0, 0.0], mu, 0.4, [0.7, 0.0])
        assert r.mode == "sticking" and np.allclose(r.twist, [0.0, 0.7, 0.0])


def test_motion_cone_edges():
    mc = grasp.motion_cone([-1.0, 0.5], [1.0, 0.0], 0.4, 0.5)
    assert np.allclose(mc.forces @ [1.0, 0.0], 1.0)
    J = grasp.point_velocity_matrix([-1.0, 0.5])
    assert np.allclose(mc.wrenches, mc.forces @ J)
    assert np.allclose(mc.velocities, mc.twists @ J.T)
    # a point pushed above the centre turns the slider clockwise for both edges
    assert np.all(mc.twists[:, 0] < 0)
