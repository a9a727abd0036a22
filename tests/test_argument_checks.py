"""Regression tests for the argument checks of the Python layer (issue 14, ``mrkit._args``).

Each test is one defect the fuzzing run found: the call must raise ValueError (bad value) or
TypeError (bad type) with the user's argument name in the message, or compute in float64.
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import mrkit
from mrkit import _args, control, cspace, inertia, robots, spatial
from mrkit import trajectory as traj

TH = np.array([0.1, -0.2, 0.3, -0.4, 0.5, -0.6])


# ------------------------------------------------------------------------ the converters


@pytest.mark.parametrize(
    "x",
    [
        1,
        1.5,
        np.float32(1.5),
        np.int8(3),
        np.array(2.0),
        np.array(2),
        Fraction(1, 4),
        np.float64(7.0),
        np.array(1.0, dtype=">f8"),
    ],
)
def test_real_accepts_real_scalars_as_python_float(x):
    v = _args.real("x", x)
    assert type(v) is float and v == float(np.asarray(x))


@pytest.mark.parametrize(
    "x, err",
    [
        (None, TypeError),
        ("1", TypeError),
        (b"1", TypeError),
        (1 + 0j, TypeError),
        (np.complex64(1), TypeError),
        (True, TypeError),
        (np.nan, ValueError),
        (np.inf, ValueError),
        (np.ones(2), ValueError),
        (10**400, ValueError),
        ([1.0], TypeError),
    ],
)
def test_real_rejects_non_real_values_naming_the_argument(x, err):
    with pytest.raises(err, match="^mass: "):
        _args.real("mass", x)


@pytest.mark.parametrize(
    "x, err",
    [
        (-1, ValueError),
        (2.5, ValueError),
        (np.inf, ValueError),
        (2**64, ValueError),
        (-(2**64), ValueError),
        (None, TypeError),
        (True, TypeError),
        ("3", TypeError),
    ],
)
def test_count_raises_value_or_type_error_never_overflow(x, err):
    with pytest.raises(err, match="^N: "):
        _args.count("N", x)
    assert _args.count("N", np.int64(3)) == 3 and _args.count("N", 4.0) == 4


@pytest.mark.parametrize(
    "x, err",
    [
        (None, TypeError),
        ([1.0, None, 2.0], TypeError),
        ([1.0 + 1j, 0, 0], TypeError),
        ("abc", TypeError),
        (b"abc", TypeError),
        (["1", "2", "3"], TypeError),
        ([[1.0, 2.0], [3.0]], ValueError),
        ([1.0, np.nan, 2.0], ValueError),
        (np.ones(4), ValueError),
    ],
)
def test_vector_rejects_what_would_become_nan_or_lose_information(x, err):
    with pytest.raises(err, match="^p: "):
        _args.vector("p", x, 3)


def test_vector_converts_odd_layouts_to_the_same_float64_values():
    a = np.arange(3.0)
    strided = np.zeros((3, 2))[:, 0]
    strided[:] = a
    for x in (
        [0, 1, 2],
        a.astype(">f8"),
        strided,
        np.array([0, 1, 2], dtype=object),
        a.astype(np.float32),
    ):
        out = _args.vector("p", x, 3)
        assert out.dtype == np.float64 and out.flags.c_contiguous and np.array_equal(out, a)


# ------------------------------------------------------------------------ float64 arithmetic


def test_float32_scalars_do_not_switch_arithmetic_to_float32():
    g = control.second_order_gains(settling_time=0.5, damping_ratio=0.7, mass=np.float32(1.0))
    assert type(g.kp) is float
    wn = 4.0 / (0.7 * 0.5)
    assert g.kp == wn * wn  # float64 arithmetic: exactly the Python-float value
    M = robots.ur5(L1=np.float32(0.425)).M
    assert M[0, 3] == float(np.float32(0.425)) + 0.392


# ------------------------------------------------------------------------ None never becomes NaN


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: spatial.Twist(None, [0, 0, 0]), "omega"),
        (lambda: spatial.Wrench([0, 0, 0], None), "f"),
        (lambda: spatial.wrench_from_force([None] * 3, [0, 0, 1.0]), "f"),
        (lambda: traj.joint_trajectory(TH, [None] * 6, traj.cubic(2.0), [0.0, 1.0]), "theta_end"),
        (lambda: traj.joint_trajectory(TH, TH + 1, traj.cubic(2.0), [0.0, None]), "t"),
        (lambda: inertia.moment_about(np.eye(3), [1.0, None, 0.0]), "axis"),
        (lambda: inertia.moment_about(np.eye(3), [1.0, 0, 0.0], mass=None), "mass"),
        (lambda: control.JointVelocityPI(None, n=2), "Kp"),
    ],
)
def test_none_is_a_type_error_not_nan(call, name):
    with pytest.raises(TypeError, match=f"^{name}: "):
        call()


def test_complex_joint_values_are_rejected_not_truncated():
    with pytest.raises(TypeError, match="^theta_start: .*complex"):
        traj.JointPath.line(TH + 1j, TH)


def test_bytes_are_not_parsed_as_numbers():
    with pytest.raises(TypeError, match="^mass: "):
        inertia.rod(b"1", 0.5)
    with pytest.raises(TypeError, match="^radius: "):
        inertia.disc(1.0, "0.5")


def test_change_frame_rejects_a_negative_mass_naming_g_b():
    G = inertia.spatial_inertia(2.0, inertia=inertia.box(2.0, 1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="^G_b: .*mass"):
        inertia.change_frame(-G, np.eye(4))


def test_joint_trajectory_rejects_a_piecewise_polynomial_in_place_of_a_time_scaling():
    with pytest.raises(TypeError, match="^scaling: .*TimeScaling"):
        traj.joint_trajectory(TH, TH + 1, traj.cubic(2.0).polynomial, np.linspace(0, 2, 11))


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda: traj.joint_trajectory(TH, TH + 1, None, [0.0]), "scaling"),
        (lambda: traj.screw_trajectory(np.eye(4), np.eye(4), "cubic", [0.0]), "scaling"),
        (lambda: traj.piecewise(traj.cubic(1.0), 2.0), "scalings[1]"),
        (
            lambda: control.simulate(
                None, lambda *a: np.zeros(6), control.Reference.setpoint(TH, 3), 0.01
            ),
            "chain",
        ),
        (
            lambda: control.simulate(robots.ur5(), None, control.Reference.setpoint(TH, 3), 0.01),
            "controller",
        ),
        (lambda: control.simulate(robots.ur5(), lambda *a: 0, np.zeros((3, 6)), 0.01), "reference"),
        (lambda: robots.description(None), "name"),
        (lambda: cspace.grubler(None, [1, 1]), "links"),
    ],
)
def test_wrong_object_types_are_type_errors_naming_the_argument(call, name):
    with pytest.raises(TypeError, match=f"^{name.replace('[', '.').replace(']', '.')}: "):
        call()


def test_zero_dimensional_arrays_are_accepted_where_scalars_are():
    d = control.ErrorDynamics.from_mass_spring_damper(np.array(1.0), 2.0, np.array(5))
    ref = control.ErrorDynamics.from_mass_spring_damper(1.0, 2.0, 5.0)
    assert d.natural_frequency == ref.natural_frequency and d.damping_ratio == ref.damping_ratio
    assert traj.cubic(np.array(2.0)).duration == 2.0
    assert inertia.rod(np.array(12.0), 1.0)[0, 0] == 1.0


def test_twist_from_a_scalar_array_is_a_value_error():
    with pytest.raises(ValueError, match=r"^V: expected shape \(\.\.\., 6\), got \(\)"):
        spatial.Twist.from_vector(np.array(0.5))


def test_gains_that_underflow_are_a_value_error_not_zero_division():
    with pytest.raises(ValueError, match="damping_ratio"):
        control.pi_velocity_gains(0.5, 5e-324)
    with pytest.raises(ValueError, match="mass"):
        control.second_order_gains(natural_frequency=1e200, damping_ratio=1.0, mass=1e100)


# ------------------------------------------------------------------------ the user's names


def test_simulate_names_theta0_tau_limit_and_the_reference():
    ur5 = robots.ur5()
    pid = control.JointPID(ur5, 10.0, 0.0, 1.0)
    ref = control.Reference.setpoint(TH, 3)
    with pytest.raises(ValueError, match="^theta0: "):
        control.simulate(ur5, pid, ref, 0.01, theta0=np.full(6, np.nan))
    with pytest.raises(ValueError, match="^tau_limit: "):
        control.simulate(ur5, pid, ref, 0.01, tau_limit=-1.0)
    with pytest.raises(ValueError, match="^substeps: "):
        control.simulate(ur5, pid, ref, 0.01, substeps=2**70)
    # a wrong-length set point blames the reference, not the theta0 the user did not pass
    with pytest.raises(ValueError, match="^reference: .*5 joint values .* 6 joints"):
        control.simulate(ur5, pid, control.Reference.setpoint(TH[:5], 3), 0.01)


def test_robot_factories_name_their_parameters():
    with pytest.raises(ValueError, match="^m1: "):
        robots.planar_2r_point_masses(m1=-1)
    with pytest.raises(TypeError, match="^L1: "):
        robots.ur5(L1=None)
    with pytest.raises(ValueError, match="^arm: "):
        robots.wam_dressing("middle")


def test_reference_setpoint_count_is_checked():
    with pytest.raises(ValueError, match="^N: "):
        control.Reference.setpoint(TH, -1)
    with pytest.raises(TypeError, match="^N: "):
        control.Reference.setpoint(TH, "3")


def test_sympy_entry_points_refuse_strings():
    import sympy as sp

    s = sp.Symbol("s")
    with pytest.raises(TypeError, match="^gain: "):
        control.stable_gain_range(s**2 + s + 1, "k", s)
    with pytest.raises(TypeError, match="^coeffs: "):
        control.routh_hurwitz("1, 2, 3")
    with pytest.raises(TypeError, match="^poles: "):
        control.pid_gains_from_poles([-1, None, -3])


# ------------------------------------------------------------------------ found by the fuzzing suite


def test_joint_symbols_refuses_absurd_counts_instead_of_hanging():
    from mrkit import symbolic

    with pytest.raises(ValueError, match="^n: "):
        symbolic.joint_symbols(2**64)
    with pytest.raises(TypeError, match="^theta: "):
        symbolic.screw_exp([0, 0, 1, 0, 0, 0], None)
    with pytest.raises(TypeError, match="^m: "):
        symbolic.spatial_inertia("m")


def test_error_response_that_overflows_is_an_error_not_nan():
    d = control.ErrorDynamics([1.0, 2.0, 5.0])
    with pytest.raises(ValueError, match="^t: .*overflows"):
        d.response([0.0, 1e140])
    assert np.isfinite(d.response([0.0, 10.0])).all()


def test_time_scaling_errors_name_the_users_arguments():
    with pytest.raises(ValueError, match="^v_max, a_max: "):
        traj.trapezoidal(v_max=1.0, a_max=5e-324)
    with pytest.raises(ValueError, match="^t0, t1: "):
        traj.polynomial(1e300, 1.0, [0.0], [1.0])
    with pytest.raises(ValueError, match="^v_max, a_max, j_max: "):
        traj.s_curve(5e-324, 1.0, 1.0)
    with pytest.raises(ValueError, match="^X_start: "):
        traj.screw_trajectory(2 * np.eye(4), np.eye(4), traj.cubic(1.0), [0.0])
    with pytest.raises(ValueError, match="^knots: "):
        traj.JointPath.through([[0.0], [1.0], [2.0]], [0.0, 1.0, 0.5])


def test_controller_calls_check_state_and_reference():
    pid = control.JointPID(robots.ur5(), 10.0)
    ref = control.Reference.setpoint(TH, 2).sample(0)
    with pytest.raises(TypeError, match="^state: "):
        pid(0.0, None, ref)
    with pytest.raises(TypeError, match="^ref: "):
        pid(0.0, control.State(TH, TH * 0), {"theta": TH})
    with pytest.raises(ValueError, match="^t: "):
        pid(10**400, control.State(TH, TH * 0), ref)


def test_openchain_python_conveniences_check_their_arguments():
    ur5 = robots.ur5()
    with pytest.raises(TypeError, match="^frame: "):
        ur5.jacobian(TH, np.ones(3))
    with pytest.raises(TypeError, match="^wrench: "):
        ur5.joint_torques(TH, [None] * 6)
    with pytest.raises(TypeError, match="^axes: "):
        mrkit.OpenChain.from_axes(np.eye(4), [["a", "b", "c"]])


def test_boundary_conditions_and_knots_name_the_users_arguments():
    with pytest.raises(ValueError, match="^start, end: "):
        traj.polynomial(
            0.0, 1.0, [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0], [1e300] * 12
        )
    with pytest.raises(ValueError, match="^knots: "):
        traj.JointPath.through([[0.0], [1.0], [2.0]], [0.0, 0.5, 2.0])


def test_joint_velocity_pi_refuses_a_joint_count_beyond_any_robot() -> None:
    """n = 2**33 used to allocate gain vectors of 64 GB (a hang while the memory filled)."""
    from mrkit.control import JointVelocityPI

    with pytest.raises(ValueError, match="^n: expected a count of at most 100000"):
        JointVelocityPI(1.0, n=2**33)
    assert JointVelocityPI(1.0, n=7).kp.shape == (7,)
