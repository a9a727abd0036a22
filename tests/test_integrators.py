"""Integrators: energy behaviour on a free-swinging arm, agreement of the schemes, divergence."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import arm3_lists, chain

G = np.array([0.0, 0.0, -9.81])


def energy(robot, th, dth):
    return robot.kinetic_energy(th, dth) + robot.potential_energy(th, g=G)


def swing_arm():
    """A 3R arm swinging in a vertical plane: three 1 m, 10 kg uniform rods (radius 5 cm) on
    horizontal joint axes (y), links along x at home, frames {i} at the rods' centres."""
    L, m = 1.0, 10.0
    S = np.zeros((6, 3))
    for i in range(3):
        S[:3, i] = [0, 1, 0]
        S[3:, i] = -np.cross([0, 1, 0], [i * L, 0, 0])
    Ml = [np.eye(4) for _ in range(4)]
    Ml[0][0, 3], Ml[1][0, 3], Ml[2][0, 3], Ml[3][0, 3] = L / 2, L, L, L / 2
    Gi = mrkit.inertia.spatial_inertia(m, (0, 0, 0), mrkit.inertia.cylinder(m, 0.05, L, axis="x"))
    return mrkit.OpenChain.from_mr(np.linalg.multi_dot(Ml), S, np.array(Ml), np.array([Gi] * 3))


@pytest.fixture(scope="module")
def arm():
    return chain(arm3_lists())


def run(arm, method, dt=0.01, T=2.0, th0=(0.1, 0.1, 0.1), dth0=(0.1, 0.2, 0.3)):
    th0, dth0 = np.array(th0, dtype=float), np.array(dth0, dtype=float)
    steps = int(round(T / dt))
    th, dth = arm.simulate(th0, dth0, np.zeros((steps, 3)), dt, method=method, g=G)
    assert th.shape == dth.shape == (steps + 1, 3)
    np.testing.assert_array_equal(th[0], th0)
    E = energy(arm, th, dth)
    return th, dth, E - E[0]


def test_rk4_conserves_energy_explicit_euler_gains():
    """Zero torque, 10 ms steps, 2 s, released at rest 0.5 rad from hanging straight down."""
    robot = swing_arm()
    start = dict(th0=(np.pi / 2 - 0.5, 0.0, 0.0), dth0=(0.0, 0.0, 0.0))
    _, _, drift_rk4 = run(robot, "rk4", **start)
    assert np.abs(drift_rk4).max() < 1e-5
    _, _, drift_euler = run(robot, "euler", **start)
    # explicit Euler pumps energy into a conservative system: about 8 J by t = 2 s
    assert 6.0 < drift_euler[-1] < 10.0
    assert np.all(np.diff(drift_euler[::10]) > 0)
    _, _, drift_semi = run(robot, "semi_implicit_euler", **start)
    # the symplectic scheme's energy error stays bounded, far below explicit Euler's
    assert np.abs(drift_semi).max() < 0.2 * drift_euler[-1]
    assert abs(drift_semi[-1]) < 0.05 * drift_euler[-1]


def test_rk4_energy_error_is_fourth_order(arm):
    """The UR5's first three links falling from near-horizontal reach 30 rad/s: RK4 at 10 ms
    drifts by about 2e-2 J there, and the drift shrinks like dt^4."""
    _, _, d1 = run(arm, "rk4", dt=0.01)
    _, _, d2 = run(arm, "rk4", dt=0.005)
    _, _, d3 = run(arm, "rk4", dt=0.0025)
    r1, r2 = np.abs(d1).max() / np.abs(d2).max(), np.abs(d2).max() / np.abs(d3).max()
    assert r1 > 10 and r2 > 10


def test_schemes_converge_to_the_same_motion(arm):
    ref, _, _ = run(arm, "rk4", dt=0.001, T=0.5)
    rk4, _, _ = run(arm, "rk4", dt=0.01, T=0.5)
    eul, _, _ = run(arm, "euler", dt=0.001, T=0.5)
    np.testing.assert_allclose(rk4[-1], ref[-1], atol=1e-4)
    np.testing.assert_allclose(eul[-1], ref[-1], atol=5e-2)
    # first-order error: halving the step roughly halves Euler's error
    eul2, _, _ = run(arm, "euler", dt=0.0005, T=0.5)
    e1, e2 = np.abs(eul[-1] - ref[-1]).max(), np.abs(eul2[-1] - ref[-1]).max()
    assert 1.6 < e1 / e2 < 2.4


def test_substeps_equal_smaller_steps(arm):
    tau = np.tile([1.0, -2.0, 0.5], (10, 1))
    a, _ = arm.simulate([0, 0, 0], [0, 0, 0], tau, 0.02, method="euler", substeps=4)
    fine = np.repeat(tau, 4, axis=0)
    b, _ = arm.simulate([0, 0, 0], [0, 0, 0], fine, 0.005, method="euler")
    np.testing.assert_allclose(a, b[::4], rtol=1e-12, atol=1e-14)


def test_simulation_follows_the_torque(arm):
    # holding the gravity torque keeps the arm at rest
    th0 = np.array([0.3, -0.5, 0.8])
    tau = np.tile(arm.gravity_forces(th0, g=G), (50, 1))
    th, dth = arm.simulate(th0, np.zeros(3), tau, 0.01, g=G)
    np.testing.assert_allclose(th, np.tile(th0, (51, 1)), atol=1e-10)


def test_divergence_raises_with_the_step(arm):
    tau = np.zeros((100, 3))
    tau[40:] = 1e300  # the state overflows after a few steps of this
    with pytest.raises(RuntimeError, match=r"simulation diverged at step 4[0-9] of 100"):
        arm.simulate(np.zeros(3), np.zeros(3), tau, 0.01, method="euler")


def test_bad_arguments(arm):
    with pytest.raises(ValueError, match="^method: unknown integrator"):
        arm.simulate(np.zeros(3), np.zeros(3), np.zeros((2, 3)), 0.01, method="verlet")
    with pytest.raises(ValueError, match="^dt: expected a positive time step"):
        arm.simulate(np.zeros(3), np.zeros(3), np.zeros((2, 3)), -0.01)
    with pytest.raises(ValueError, match="^tau: expected \\(N, 3\\)"):
        arm.simulate(np.zeros(3), np.zeros(3), np.zeros((2, 4)), 0.01)
    with pytest.raises(ValueError, match="NaN"):
        arm.simulate([np.nan, 0, 0], np.zeros(3), np.zeros((2, 3)), 0.01)
