"""Differential tests of the chapter 8 drop-in functions against the reference package."""

from __future__ import annotations

import os
import sys

import modern_robotics as ref
import numpy as np
import pytest

import mrkit.modern_robotics as mr

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from _dyn_models import random_lists, ur5_lists


def close(a, b, rtol=1e-9):
    a, b = np.asarray(a), np.asarray(b)
    assert a.shape == b.shape
    np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * max(1.0, np.abs(b).max()))


# the reference's own docstring example (with its non-unit screw axes)
EX_M = np.array(
    [
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]],
        [[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]],
        [[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]],
        [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.14225], [0, 0, 0, 1]],
    ]
)
EX_G = np.array(
    [
        np.diag([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7]),
        np.diag([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393]),
        np.diag([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275]),
    ]
)
EX_S = np.array([[1, 0, 1, 0, 1, 0], [0, 1, 0, -0.089, 0, 0], [0, 1, 0, -0.089, 0, 0.425]]).T

CASES = [("docstring", (None, EX_S, EX_M, EX_G)), ("ur5", ur5_lists())] + [
    (f"random{n}", random_lists(np.random.default_rng(100 + n), n)) for n in (1, 3, 5, 7)
]


@pytest.fixture(params=[c[1] for c in CASES], ids=[c[0] for c in CASES])
def lists(request):
    _, S, Ml, Gl = request.param
    return S, Ml, Gl


def test_docstring_examples():
    th, dth, ddth = np.array([0.1, 0.1, 0.1]), np.array([0.1, 0.2, 0.3]), np.array([2, 1.5, 1])
    g, F = np.array([0, 0, -9.8]), np.array([1, 1, 1, 1, 1, 1])
    close(
        mr.InverseDynamics(th, dth, ddth, g, F, EX_M, EX_G, EX_S),
        [74.69616155, -33.06766016, -3.23057314],
        1e-8,
    )
    close(
        mr.ForwardDynamics(th, dth, [0.5, 0.6, 0.7], g, F, EX_M, EX_G, EX_S),
        [-0.97392907, 25.58466784, -32.91499212],
        1e-8,
    )
    close(mr.GravityForces(th, g, EX_M, EX_G, EX_S), [28.40331262, -37.64094817, -5.4415892], 1e-8)


def test_single_configuration_functions(lists):
    S, Ml, Gl = lists
    n = S.shape[1]
    rng = np.random.default_rng(n)
    for _ in range(3):
        th, dth, ddth, tau = rng.uniform(-2, 2, (4, n))
        g, F = rng.normal(size=3) * 5, rng.normal(size=6)
        close(
            mr.InverseDynamics(th, dth, ddth, g, F, Ml, Gl, S),
            ref.InverseDynamics(th, dth, ddth, g, F, Ml, Gl, S),
        )
        close(mr.MassMatrix(th, Ml, Gl, S), ref.MassMatrix(th, Ml, Gl, S))
        close(mr.VelQuadraticForces(th, dth, Ml, Gl, S), ref.VelQuadraticForces(th, dth, Ml, Gl, S))
        close(mr.GravityForces(th, g, Ml, Gl, S), ref.GravityForces(th, g, Ml, Gl, S))
        close(mr.EndEffectorForces(th, F, Ml, Gl, S), ref.EndEffectorForces(th, F, Ml, Gl, S))
        close(
            mr.ForwardDynamics(th, dth, tau, g, F, Ml, Gl, S),
            ref.ForwardDynamics(th, dth, tau, g, F, Ml, Gl, S),
            1e-8,
        )
        a, b = mr.EulerStep(th, dth, ddth, 0.01), ref.EulerStep(th, dth, ddth, 0.01)
        close(a[0], b[0])
        close(a[1], b[1])


def test_lists_of_lists_are_accepted():
    _, S, Ml, Gl = ur5_lists()
    th = np.linspace(-1, 1, 6)
    close(
        mr.MassMatrix(list(th), [m.tolist() for m in Ml], [g.tolist() for g in Gl], S.tolist()),
        ref.MassMatrix(th, Ml, Gl, S),
    )


def test_trajectories(lists):
    S, Ml, Gl = lists
    n = S.shape[1]
    rng = np.random.default_rng(7 + n)
    N = 12
    thm, dthm, ddthm = rng.uniform(-1, 1, (3, N, n))
    g, Fm = np.array([0, 0, -9.8]), rng.normal(size=(N, 6))
    close(
        mr.InverseDynamicsTrajectory(thm, dthm, ddthm, g, Fm, Ml, Gl, S),
        ref.InverseDynamicsTrajectory(thm, dthm, ddthm, g, Fm, Ml, Gl, S),
    )
    taum = rng.uniform(-1, 1, (N, n))
    th0, dth0 = rng.uniform(-1, 1, (2, n))
    a = mr.ForwardDynamicsTrajectory(th0, dth0, taum, g, Fm, Ml, Gl, S, 0.01, 3)
    b = ref.ForwardDynamicsTrajectory(th0, dth0, taum, g, Fm, Ml, Gl, S, 0.01, 3)
    close(a[0], b[0], 1e-9)
    close(a[1], b[1], 1e-9)


class TestBadInput:
    _, S, Ml, Gl = ur5_lists()
    th = np.zeros(6)

    def test_glist_not_positive_definite_is_computed_as_the_reference_does(self):
        # issue 13.3: the drop-in runs existing code unchanged; only asymmetry raises
        bad = self.Gl.copy()
        bad[3, 1, 1] = -0.5
        np.testing.assert_allclose(
            mr.MassMatrix(self.th, self.Ml, bad, self.S),
            ref.MassMatrix(self.th, self.Ml, bad, self.S),
            atol=1e-12,
        )
        bad[3, 0, 1] = 0.3
        with pytest.raises(ValueError, match="^Glist\\[3\\]: a spatial inertia must be symmetric"):
            mr.MassMatrix(self.th, self.Ml, bad, self.S)

    def test_wrong_mlist_length(self):
        with pytest.raises(ValueError, match="^Mlist: expected 7 link frames"):
            mr.InverseDynamics(
                self.th, self.th, self.th, [0, 0, -9.8], np.zeros(6), self.Ml[:6], self.Gl, self.S
            )

    def test_wrong_gravity(self):
        with pytest.raises(ValueError, match="^g: expected a \\(3,\\) gravity vector"):
            mr.GravityForces(self.th, [0, 0, 0, -9.8], self.Ml, self.Gl, self.S)

    def test_nan_state(self):
        with pytest.raises(ValueError, match="^dthetalist: contains NaN"):
            mr.ForwardDynamics(
                self.th, [np.nan] * 6, self.th, [0, 0, -9.8], np.zeros(6), self.Ml, self.Gl, self.S
            )
        with pytest.raises(ValueError, match="^thetalist: contains NaN"):
            mr.EulerStep([np.nan] * 6, self.th, self.th, 0.1)

    def test_diverging_trajectory(self):
        taum = np.zeros((50, 6))
        taum[10:] = 1e300
        with pytest.raises(RuntimeError, match="diverged at step 1[0-9] of 49"):
            mr.ForwardDynamicsTrajectory(
                self.th,
                self.th,
                taum,
                [0, 0, -9.8],
                np.zeros((50, 6)),
                self.Ml,
                self.Gl,
                self.S,
                0.01,
                2,
            )
