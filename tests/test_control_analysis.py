"""mrkit.control.analysis against closed forms, python-control and NumPy root finding."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from mrkit.control import (
    ErrorDynamics,
    critically_damped_gains,
    damping_ratio_from_overshoot,
    pid_gains_from_poles,
    plot_root_locus,
    plot_step_response,
    root_locus,
    root_locus_events,
    routh_hurwitz,
    second_order_gains,
    stable_gain_range,
    step_metrics,
)

S = sp.Symbol("s")
K = sp.Symbol("K")


def test_import_is_lazy() -> None:
    code = "import sys, mrkit, mrkit.control; print(sorted(m for m in ('sympy', 'control', 'matplotlib') if m in sys.modules))"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "[]"


# -- second-order closed forms -------------------------------------------------------------------


@pytest.mark.parametrize(
    "m,b,k",
    [(1.0, 0.4, 4.0), (2.5, 3.0, 7.0), (0.3, 2.0 * math.sqrt(0.3 * 5.0), 5.0), (1.0, 9.0, 4.0)],
)
def test_second_order_quantities(m: float, b: float, k: float) -> None:
    d = ErrorDynamics.from_mass_spring_damper(m, b, k)
    wn, z = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    assert d.natural_frequency == pytest.approx(wn, rel=1e-14)
    assert d.damping_ratio == pytest.approx(z, rel=1e-14)
    # Roots of m s^2 + b s + k from the quadratic formula.
    disc = complex(b * b - 4 * m * k) ** 0.5
    expect = sorted([(-b - disc) / (2 * m), (-b + disc) / (2 * m)], key=lambda r: (r.real, r.imag))
    np.testing.assert_allclose(d.roots, expect, rtol=1e-7)
    if z < 1:
        assert d.damped_natural_frequency == pytest.approx(wn * math.sqrt(1 - z * z))
        assert d.overshoot == pytest.approx(math.exp(-math.pi * z / math.sqrt(1 - z * z)))
        assert d.settling_time == pytest.approx(4 / (z * wn))
        assert d.damping_kind == "underdamped"
    else:
        assert d.damped_natural_frequency == 0.0 and d.overshoot == 0.0
        slow = min(-r.real for r in expect)
        assert d.settling_time == pytest.approx(4 / slow)


def _closed_form_step(m: float, b: float, k: float, t: np.ndarray) -> np.ndarray:
    """e(t) for m e'' + b e' + k e = 0, e(0) = 1, e'(0) = 0 (book section 11.2.2.2)."""
    wn, z = math.sqrt(k / m), b / (2 * math.sqrt(k * m))
    if z < 1:
        wd = wn * math.sqrt(1 - z * z)
        return np.exp(-z * wn * t) * (np.cos(wd * t) + z * wn / wd * np.sin(wd * t))
    if z == 1:
        return (1 + wn * t) * np.exp(-wn * t)
    s1 = -z * wn + wn * math.sqrt(z * z - 1)
    s2 = -z * wn - wn * math.sqrt(z * z - 1)
    c1, c2 = -s2 / (s1 - s2), s1 / (s1 - s2)
    return c1 * np.exp(s1 * t) + c2 * np.exp(s2 * t)


@pytest.mark.parametrize(
    "m,b,k",
    [(1.0, 0.4, 4.0), (2.0, 2.0 * math.sqrt(2.0 * 8.0), 8.0), (1.0, 9.0, 4.0), (1.0, 0.0, 4.0)],
)
def test_step_response_matches_closed_form(m: float, b: float, k: float) -> None:
    t = np.linspace(0, 10, 501)
    d = ErrorDynamics([m, b, k])
    np.testing.assert_allclose(d.step_response(t), _closed_form_step(m, b, k, t), atol=1e-12)


def test_overshoot_is_exact_for_second_order() -> None:
    d = ErrorDynamics([1.0, 0.6, 9.0])
    wd = d.damped_natural_frequency
    # The first extremum past zero is at t = pi / omega_d; the error there is -overshoot.
    assert d.step_response(math.pi / wd) == pytest.approx(-d.overshoot, rel=1e-12)
    t = np.linspace(0, 20, 200001)
    assert -d.step_response(t).min() == pytest.approx(d.overshoot, rel=1e-8)


def test_exact_settling_time_critically_damped() -> None:
    wn = 7.0
    d = ErrorDynamics([1.0, 2 * wn, wn * wn])
    x = brentq(lambda x: (1 + x) * math.exp(-x) - 0.02, 1.0, 20.0, xtol=1e-15)
    assert x == pytest.approx(5.8339, abs=1e-4)
    assert d.exact_settling_time() == pytest.approx(x / wn, rel=1e-10)
    assert d.settling_time == pytest.approx(4 / wn)  # the book's estimate is optimistic here


def test_exact_settling_time_first_order() -> None:
    d = ErrorDynamics([1.0, 3.0])
    assert d.exact_settling_time() == pytest.approx(-math.log(0.02) / 3.0, rel=1e-10)


def test_forced_response_against_python_control() -> None:
    control = pytest.importorskip("control")
    d = ErrorDynamics([2.0, 3.0, 5.0, 1.5], forcing=2.0)
    t = np.linspace(0, 15, 301)
    _, y = control.step_response(d.transfer_function(), t)
    np.testing.assert_allclose(d.response(t, initial=[0, 0, 0]), 2.0 * y, atol=1e-9)
    assert d.steady_state_error() == pytest.approx(2.0 / 1.5)
    assert not d.is_homogeneous


def test_first_order_with_constant_forcing() -> None:
    kp, c, e0 = 4.0, 1.0, -0.2
    d = ErrorDynamics.from_velocity_control(kp, reference_velocity=c)
    t = np.linspace(0, 3, 61)
    np.testing.assert_allclose(
        d.response(t, initial=[e0]), c / kp + (e0 - c / kp) * np.exp(-kp * t), atol=1e-13
    )
    assert d.steady_state_error() == pytest.approx(c / kp)


def test_response_derivatives() -> None:
    d = ErrorDynamics([1.0, 1.0, 4.0])
    t = np.linspace(0, 5, 11)
    X = d.response(t, derivatives=1)
    h = 1e-6
    np.testing.assert_allclose(
        X[:, 1], (d.response(t + h) - d.response(t - h)) / (2 * h), atol=1e-7
    )


# -- Routh-Hurwitz -------------------------------------------------------------------------------


def test_routh_matches_numpy_roots_on_random_polynomials() -> None:
    rng = np.random.default_rng(1)
    for _ in range(60):
        n = int(rng.integers(1, 7))
        c = [int(x) for x in rng.integers(-9, 10, size=n + 1)]
        if c[0] == 0:
            c[0] = 1
        r = np.roots(c)
        if np.any(np.abs(r.real) < 1e-6):
            continue  # roots on (or numerically at) the axis: counted exactly in other tests
        rh = routh_hurwitz(c)
        assert rh.sign_changes == int(np.sum(r.real > 0)), c
        assert rh.imaginary_axis_roots == 0
        assert rh.stable == bool(np.all(r.real < 0))


@pytest.mark.parametrize("a3,a2,a1,a0", [(1, 2, 3, 5), (1, 2, 3, 7), (2, 1, 1, 1), (1, 5, 1, 4)])
def test_routh_third_order_condition(a3: int, a2: int, a1: int, a0: int) -> None:
    # Hurwitz: all coefficients positive and a2 a1 > a3 a0.
    assert routh_hurwitz([a3, a2, a1, a0]).stable == (a2 * a1 > a3 * a0)


@pytest.mark.parametrize(
    "poly,rhp,imag",
    [
        ((S + 1) * (S**2 + 4), 0, 2),  # row of zeros
        ((S**2 + 1) ** 2 * (S + 3), 0, 4),  # repeated imaginary pair
        (S * (S + 1) * (S + 2), 0, 1),  # root at the origin
        ((S - 1) * (S**2 + 2) * (S + 5), 1, 2),
        ((S**2 - 4) * (S + 1), 1, 0),  # symmetric real pair: row of zeros, no axis roots
        (S**4 + S**3 + 2 * S**2 + 2 * S + 3, 2, 0),  # zero pivot
    ],
)
def test_routh_special_cases(poly: sp.Expr, rhp: int, imag: int) -> None:
    r = routh_hurwitz(sp.expand(poly), S)
    assert (r.sign_changes, r.imaginary_axis_roots, r.stable) == (rhp, imag, False)
    roots = np.roots([float(x) for x in sp.Poly(sp.expand(poly), S).all_coeffs()])
    assert int(np.sum(roots.real > 1e-6)) == rhp


def test_stable_gain_range_general_cubic() -> None:
    # s (s + 1)(s + 2) + K: stable for 0 < K < 6 (a2 a1 = 3 * 2 > K).
    assert stable_gain_range(S * (S + 1) * (S + 2) + K, K, S) == sp.Interval.open(0, 6)


# -- root locus ----------------------------------------------------------------------------------


def test_root_locus_events_classic_cubic() -> None:
    ev = root_locus_events(sp.expand(S * (S + 1) * (S + 2)) + K, K, S)
    assert len(ev.double_roots) == 1
    p = ev.double_roots[0]
    # dK/ds = 0 on K = -s(s+1)(s+2): 3s^2 + 6s + 2 = 0, s = -1 + 1/sqrt(3).
    s0 = -1 + 1 / math.sqrt(3)
    assert p.point_value == pytest.approx(s0)
    assert p.gain_value == pytest.approx(-s0 * (s0 + 1) * (s0 + 2))
    assert sp.simplify(p.gain - 2 * sp.sqrt(3) / 9) == 0
    (c,) = ev.crossings
    assert c.gain == 6 and c.point == sp.I * sp.sqrt(2)
    assert ev.stable_range == sp.Interval.open(0, 6)
    # At the crossing gain numpy finds the roots +-j sqrt(2).
    r = np.roots([1, 3, 2, 6])
    assert np.min(np.abs(r - 1j * math.sqrt(2))) < 1e-9


def test_root_locus_events_quadratic() -> None:
    ev = root_locus_events(S**2 + 2 * S + K, K, S)
    assert [(p.gain, p.point) for p in ev.double_roots] == [(1, -1)]
    assert ev.crossings == []
    assert ev.stable_range == sp.Interval.open(0, sp.oo)


def test_root_locus_uses_python_control_and_matches_numpy() -> None:
    pytest.importorskip("control")
    gains = np.linspace(0, 200000, 41)
    g, loci = root_locus(S**3 + 80 * S**2 + 1600 * S + K, K, S, gains)
    assert loci.shape == (41, 3)
    for gi, row in zip(g, loci):
        expect = np.sort_complex(np.roots([1, 80, 1600, gi]))
        np.testing.assert_allclose(
            np.sort_complex(row), expect, atol=1e-6 * max(1.0, abs(expect).max())
        )


# -- gain design ---------------------------------------------------------------------------------


def test_critically_damped_gains() -> None:
    g = critically_damped_gains(0.5, mass=2.0, damping=1.0)
    d = ErrorDynamics([2.0, 1.0 + g.kd, g.kp])
    assert d.damping_ratio == pytest.approx(1.0)
    assert d.settling_time == pytest.approx(0.5)


def test_second_order_gains_from_overshoot() -> None:
    g = second_order_gains(overshoot=0.05, settling_time=2.0)
    d = ErrorDynamics([1.0, g.kd, g.kp])
    assert d.overshoot == pytest.approx(0.05)
    assert d.settling_time == pytest.approx(2.0)
    assert damping_ratio_from_overshoot(d.overshoot) == pytest.approx(d.damping_ratio)


def test_pid_gains_from_poles() -> None:
    poles = [-3.0, -2.0 + 1.0j, -2.0 - 1.0j]
    g = pid_gains_from_poles(poles, mass=1.5, damping=0.5)
    d = ErrorDynamics.from_pid(g.kp, g.ki, g.kd, mass=1.5, damping=0.5)
    np.testing.assert_allclose(np.sort_complex(d.roots), np.sort_complex(poles), atol=1e-12)


def test_step_metrics_on_sampled_response() -> None:
    d = ErrorDynamics([1.0, 1.2, 9.0], forcing=0.9)
    t = np.linspace(0, 30, 300001)
    e = d.step_response(t)
    m = step_metrics(t, e)
    assert m["steady_state_error"] == pytest.approx(0.1, abs=1e-7)
    # Overshoot relative to the distance travelled is the homogeneous one.
    assert m["overshoot"] == pytest.approx(math.exp(-math.pi * 0.2 / math.sqrt(1 - 0.04)), rel=1e-6)
    assert m["settling_time"] == pytest.approx(d.exact_settling_time(), abs=2e-4)


# -- plots ---------------------------------------------------------------------------------------


def test_plots_return_figures() -> None:
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    fig = plot_step_response(
        [ErrorDynamics([1, 2, 4]), ErrorDynamics([1, 4, 4])], labels=["a", "b"]
    )
    assert isinstance(fig, Figure) and len(fig.axes[0].lines) >= 2
    fig = plot_root_locus(S**3 + 80 * S**2 + 1600 * S + K, K, S, np.linspace(0, 150000, 200))
    assert isinstance(fig, Figure)
    labels = [ln.get_label() for ln in fig.axes[0].lines]
    assert any("meet" in lab for lab in labels) and any("imaginary" in lab for lab in labels)


# -- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: ErrorDynamics([0, 1, 2]), "coeffs"),
        (lambda: ErrorDynamics([1]), "coeffs"),
        (lambda: ErrorDynamics([1, float("nan")]), "coeffs"),
        (lambda: ErrorDynamics([1, 2], forcing=float("inf")), "forcing"),
        (lambda: ErrorDynamics.from_mass_spring_damper(-1, 1, 1), "m"),
        (lambda: ErrorDynamics([1, 2, 3, 4]).damping_ratio, "second-order"),
        (lambda: ErrorDynamics([1, -1, 4]).steady_state_error(), "not asymptotically stable"),
        (lambda: ErrorDynamics([1, 1, 4]).response([0, 1], initial=[1]), "initial"),
        (lambda: critically_damped_gains(0.0), "settling_time"),
        (lambda: damping_ratio_from_overshoot(1.5), "overshoot"),
        (lambda: second_order_gains(settling_time=1.0), "damping_ratio"),
        (lambda: pid_gains_from_poles([-1, -2]), "poles"),
        (lambda: step_metrics([0, 1], [1]), "t, e"),
    ],
)
def test_bad_input(call, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=match):
        call()
