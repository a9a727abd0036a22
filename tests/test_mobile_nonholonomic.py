"""Canonical nonholonomic models, Lie brackets (numeric and SymPy), the unicycle tracking
controller of book section 13.5, and the drawings."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest
import sympy as sp

import mrkit.mobile as mob
import mrkit.mobile.nonholonomic as nh
import mrkit.mobile.tracking as tk
from mrkit import _core
from mrkit.mobile.plot import plot_base, plot_car_path


def g1(q: np.ndarray) -> np.ndarray:
    return np.array([0.0, np.cos(q[0]), np.sin(q[0])])


def g2(q: np.ndarray) -> np.ndarray:
    return np.array([1.0, 0.0, 0.0])


def test_lie_brackets_numeric_symbolic_and_core_agree() -> None:
    phi, x, y = sp.symbols("phi x y")
    f = [0, sp.cos(phi), sp.sin(phi)]
    g = [1, 0, 0]
    sym = mob.lie_bracket_symbolic(f, g, [phi, x, y])
    # the second-order bracket [g2, [g1, g2]] = -g1 direction: (0, cos phi, sin phi)
    sym2 = mob.lie_bracket_symbolic(g, list(sym), [phi, x, y])
    assert sp.simplify(sym2 - sp.Matrix([0, sp.cos(phi), sp.sin(phi)])) == sp.zeros(3, 1)
    num_fn = sp.lambdify([phi, x, y], sym, "numpy")
    rng = np.random.default_rng(0)
    for _ in range(20):
        q = rng.uniform(-3, 3, 3)
        exact = np.array(num_fn(*q), dtype=float).ravel()
        np.testing.assert_allclose(mob.lie_bracket(g1, g2, q), exact, atol=1e-8)
        np.testing.assert_allclose(nh.canonical_lie_bracket(q), exact, atol=1e-8)
    # controllability rank: g1, g2, [g1, g2] span R^3 everywhere
    q = rng.uniform(-3, 3, 3)
    assert np.linalg.matrix_rank(np.column_stack([g1(q), g2(q), mob.lie_bracket(g1, g2, q)])) == 3


def test_bracket_of_a_nonlinear_field_against_jacobians() -> None:
    def f(q: np.ndarray) -> np.ndarray:
        return np.array([q[1] ** 2, np.sin(q[0]) * q[2], q[0] * q[1]])

    def Jf(q: np.ndarray) -> np.ndarray:
        return np.array([[0, 2 * q[1], 0], [np.cos(q[0]) * q[2], 0, np.sin(q[0])], [q[1], q[0], 0]])

    q = np.array([0.3, -0.7, 1.1])
    expected = -Jf(q) @ g2(q)  # g2 is constant
    np.testing.assert_allclose(mob.lie_bracket(f, g2, q), expected, atol=1e-8)


def test_canonical_velocity_and_conversions() -> None:
    q = np.array([[0.2, 1, 2], [1.0, 0, 0]])
    u = np.array([[2.0, 0.3], [1.0, -1.0]])
    qd = mob.canonical_velocity(q, u)
    for k in range(2):
        np.testing.assert_allclose(qd[k], u[k, 0] * g1(q[k]) + u[k, 1] * g2(q[k]))
    # diff drive: canonical velocity equals the base's F applied to the wheel speeds
    base = mob.diff_drive(0.1, 0.3)
    v, w = mob.diff_drive_to_canonical(0.1, 0.3, 1.5, 2.5)
    np.testing.assert_allclose(base.body_twist([1.5, 2.5]), [w, v, 0], atol=1e-15)
    v, w = mob.car_to_canonical(2.5, 1.2, 0.3)
    assert w == pytest.approx(1.2 * np.tan(0.3) / 2.5)
    with pytest.raises(ValueError, match="wheelbase"):
        mob.car_to_canonical(-1, 1, 0)
    with pytest.raises(ValueError, match="q, u"):
        mob.canonical_velocity([0, 0], [1, 1])


def test_integrate_planar_twist_is_the_odometry_integral() -> None:
    base = mob.youbot_base()
    q = np.array([0.4, 1.0, -1.0])
    du = np.array([1.0, -2.0, 3.0, 0.5])
    np.testing.assert_allclose(
        _core.integrate_planar_twist(q, base.body_twist(du)), base.odometry(q, du), atol=1e-15
    )
    with pytest.raises(ValueError, match="Vb"):
        _core.integrate_planar_twist(q, [1.0, 2.0])


def test_tracking_zero_error_gives_feedforward() -> None:
    assert tk.tracking_control([0.3, 1, 2], [0.3, 1, 2], 0.7, -0.2, 3, 4, 5) == pytest.approx(
        (0.7, -0.2)
    )


def test_tracking_converges_on_a_circle_and_a_line() -> None:
    t = np.arange(0, 25, 0.01)
    qd, vd, wd = tk.circle_reference(2.0, 1.0, t)
    log = tk.simulate_tracking(qd[0] + [np.pi / 6, 0.5, -0.3], t, qd, vd, wd, 2.0, 2.0, 2.0)
    assert np.abs(log.error[0]).max() > 0.5
    assert np.abs(log.error[-200:]).max() < 1e-3
    # a straight line, reversing (v_d < 0): |v_d| keeps the controller stable
    qd = np.column_stack([np.zeros_like(t), -0.5 * t, np.zeros_like(t)])
    log = tk.simulate_tracking(
        [0.3, 0.0, 0.4], t, qd, np.full(t.size, -0.5), np.zeros(t.size), 1.0, 2.0, 2.0
    )
    assert np.abs(log.error[-200:]).max() < 1e-3


def test_tracking_bad_input() -> None:
    with pytest.raises(ValueError, match="heading error"):
        tk.tracking_control([2.0, 0, 0], [0.0, 0, 0], 1.0, 0.0)
    with pytest.raises(ValueError, match="k1"):
        tk.tracking_control([0.0, 0, 0], [0.0, 0, 0], 1.0, 0.0, k1=0)
    with pytest.raises(ValueError, match="t"):
        tk.simulate_tracking([0, 0, 0], [0.0], np.zeros((1, 3)), [0.0], [0.0])


def test_drawings() -> None:
    fig, axs = plt.subplots(1, 3)
    for ax, base in zip(
        axs, (mob.youbot_base(), mob.three_omni_base(0.05, 0.2), mob.diff_drive(0.1, 0.25))
    ):
        plot_base(base, (0.1, 0.2, 0.3), ax)
        assert len(ax.patches) == 1 + base.n_wheels
    p = mob.dubins([0, 0, 0], [1.0, 2, 1], 0.5)
    ax = plot_car_path(p)
    xy = np.vstack([line.get_xydata() for line in ax.lines])
    np.testing.assert_allclose(xy[-1], [2, 1], atol=1e-9)  # the last segment ends at the goal
    plt.close("all")


def test_animation(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from PIL import Image

    from mrkit.mobile.plot import animate_base

    q = mob.dubins([0, 0, 0], [1.0, 1, 0.5], 0.5).sample(0.25)
    out = animate_base(mob.youbot_base(), q, tmp_path / "base.gif", fps=10)
    with Image.open(out) as im:
        assert im.n_frames == q.shape[0]
    with pytest.raises(ValueError, match="path"):
        animate_base(mob.youbot_base(), q, tmp_path / "base.avi")
    with pytest.raises(ValueError, match="q_traj"):
        animate_base(mob.youbot_base(), q[:, :2], tmp_path / "base.gif")
