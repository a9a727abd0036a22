"""Practice exercises 11.1 to 11.5 (seed chapter 11), computed from first principles.

Where the printed solution is wrong or inconsistent, the test asserts the right value and says why:

* 11.2: the printed steady-state error "0.88" contradicts the overshoot formula printed next to it,
  which uses 0.088 (the value consistent with the figure); overshoot = 49.12%.
* 11.3: the exercise's last term "2 theta" must be "2 theta_e" for the printed (homogeneous)
  answer. The real roots are -1, -1 and -2**(1/3) = -1.26, not -sqrt(2): the factor is s**3 + 2.
* 11.5(c): the gains kp = 1600, kd = 80 are right for the book's settling-time estimate
  4 / omega_n = 0.1 s; the true 2% settling time of that critically damped response is 0.146 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp

from mrkit.control import (
    ErrorDynamics,
    critically_damped_gains,
    root_locus_events,
    routh_hurwitz,
    stable_gain_range,
    step_metrics,
)

# -- 11.1 ----------------------------------------------------------------------------------------
# Figure 11.1 is not in the seed; place the roots as the text describes. A, B, C on the circle
# |s| = 1 at 20, 45 and 70 degrees from the negative real axis; D and E on the ray through C at
# |s| = 0.7 and 0.45 (closer to the origin than C, as the printed orderings require).
MASS = 2.0
ROOTS = {
    "A": 1.0 * np.exp(1j * np.radians(180 - 20)),
    "B": 1.0 * np.exp(1j * np.radians(180 - 45)),
    "C": 1.0 * np.exp(1j * np.radians(180 - 70)),
    "D": 0.7 * np.exp(1j * np.radians(180 - 70)),
    "E": 0.45 * np.exp(1j * np.radians(180 - 70)),
}


def _system(root: complex) -> ErrorDynamics:
    # m s^2 + b s + k with roots root and its conjugate: b = -2 m Re(root), k = m |root|^2.
    return ErrorDynamics.from_mass_spring_damper(MASS, -2 * MASS * root.real, MASS * abs(root) ** 2)


SYSTEMS = {name: _system(r) for name, r in ROOTS.items()}


def _order(key, reverse: bool = True) -> list[tuple[str, ...]]:  # type: ignore[no-untyped-def]
    """Names sorted by key (highest first), equal values (to 1e-9) grouped."""
    items = sorted(SYSTEMS.items(), key=lambda kv: key(kv[1]), reverse=reverse)
    groups: list[list[str]] = []
    last = None
    for name, d in items:
        v = key(d)
        if last is not None and math.isclose(v, last, rel_tol=1e-9):
            groups[-1].append(name)
        else:
            groups.append([name])
        last = v
    return [tuple(sorted(g)) for g in groups]


def test_11_1_a_formulas() -> None:
    for d in SYSTEMS.values():
        m, b, k = d.coeffs
        assert d.natural_frequency == pytest.approx(math.sqrt(k / m))
        assert d.damping_ratio == pytest.approx(b / (2 * math.sqrt(k * m)))
    # The roots are where they were placed.
    for name, r in ROOTS.items():
        assert np.min(np.abs(SYSTEMS[name].roots - r)) < 1e-12


def test_11_1_b_to_f_orderings() -> None:
    assert _order(lambda d: d.natural_frequency) == [("A", "B", "C"), ("D",), ("E",)]
    assert _order(lambda d: d.damped_natural_frequency) == [("C",), ("B",), ("D",), ("E",), ("A",)]
    assert _order(lambda d: d.damping_ratio) == [("A",), ("B",), ("C", "D", "E")]
    assert _order(lambda d: d.overshoot) == [("C", "D", "E"), ("B",), ("A",)]
    assert _order(lambda d: d.settling_time) == [("E",), ("D",), ("C",), ("B",), ("A",)]
    # The same orderings hold for the true 2% settling time here, not just the 4/(zeta wn) estimate.
    assert _order(lambda d: d.exact_settling_time()) == [("E",), ("D",), ("C",), ("B",), ("A",)]


def test_11_1_g_best_is_A() -> None:
    a = SYSTEMS["A"]
    assert all(
        a.settling_time <= d.settling_time and a.overshoot <= d.overshoot for d in SYSTEMS.values()
    )


def test_11_1_h_make_A_like_C() -> None:
    (_, bA, kA), (_, bC, kC) = SYSTEMS["A"].coeffs, SYSTEMS["C"].coeffs
    assert kC == pytest.approx(kA)  # same natural frequency: k unchanged
    assert bC < bA  # lower damping ratio: decrease b


def test_11_1_i_make_E_like_C() -> None:
    (_, bE, kE), (_, bC, kC) = SYSTEMS["E"].coeffs, SYSTEMS["C"].coeffs
    assert kC > kE and bC > bE  # both increase ...
    assert bC / math.sqrt(kC) == pytest.approx(
        bE / math.sqrt(kE)
    )  # ... keeping b / sqrt(k) (zeta) fixed
    assert bC == pytest.approx(bE * math.sqrt(kC / kE))


# -- 11.2 ----------------------------------------------------------------------------------------


def test_11_2_overshoot_from_plot_values() -> None:
    # Values read off figure 11.2 (as the printed solution uses them): e(0) = 1, the extreme
    # excursion -0.360, steady state 0.088. The printed "e_ss = 0.88" is a typo for 0.088.
    t = np.array([0.0, 1.0, 2.0, 3.0])
    e = np.array([1.0, -0.360, 0.088, 0.088])
    m = step_metrics(t, e)
    assert m["steady_state_error"] == pytest.approx(0.088)
    assert m["overshoot"] == pytest.approx(0.448 / 0.912)
    assert 100 * m["overshoot"] == pytest.approx(49.123, abs=1e-3)


# -- 11.3 ----------------------------------------------------------------------------------------


def test_11_3_homogeneous_and_unstable() -> None:
    d = ErrorDynamics([1, 2, 1, 2, 4, 2])
    assert d.is_homogeneous
    r = routh_hurwitz([1, 2, 1, 2, 4, 2])
    assert r.notes and "zero pivot" in r.notes[0]  # row s^3 starts with 0: epsilon method
    assert r.sign_changes == 2 and not r.stable
    assert not d.is_stable
    s = sp.Symbol("s")
    assert sp.expand((s**3 + 2) * (s + 1) ** 2 - d.polynomial(s)) == 0
    roots = d.roots
    np.testing.assert_allclose(
        np.sort(roots.real[np.abs(roots.imag) < 1e-6]), [-(2 ** (1 / 3)), -1, -1], atol=1e-6
    )
    # The printed "-sqrt(2)" is wrong: the cube root of -2 is -1.2599, and -sqrt(2) is not a root.
    assert abs(complex(d.polynomial(s).subs(s, -sp.sqrt(2)))) > 0.1
    cplx = roots[roots.imag > 1e-6][0]
    assert cplx == pytest.approx(2 ** (1 / 3) * complex(0.5, math.sqrt(3) / 2))
    assert (round(cplx.real, 2), round(cplx.imag, 2)) == (0.63, 1.09)
    exact = d.exact_roots()
    assert -sp.root(2, 3) in exact and exact.count(-1) == 2


def test_11_3_literal_reading_is_nonhomogeneous() -> None:
    # Read literally, the last term is 2 theta = 2 (theta_d - theta_e): with a constant theta_d != 0
    # the error dynamics are e5 + 2 e4 + e3 + 2 e2 + 4 e1 - 2 e = -2 theta_d, nonhomogeneous.
    d = ErrorDynamics([1, 2, 1, 2, 4, -2], forcing=-2 * 0.5)
    assert not d.is_homogeneous and not d.is_stable


# -- 11.4 ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("kp", [2.0, 20.0])
def test_11_4_p_velocity_control(kp: float) -> None:
    # theta_d = t (c = 1), theta(0) = 0.2: e' + kp e = 1, e(0) = -0.2.
    d = ErrorDynamics.from_velocity_control(kp, reference_velocity=1.0)
    t = np.linspace(0, 2, 201)
    np.testing.assert_allclose(
        d.response(t, initial=[-0.2]), 1 / kp + (-0.2 - 1 / kp) * np.exp(-kp * t), atol=1e-13
    )
    assert d.steady_state_error() == pytest.approx(1 / kp)


def test_11_4_pi_velocity_control() -> None:
    kp, ki = 20.0, 200.0
    d = ErrorDynamics.from_velocity_control(kp, ki)
    wn, z = math.sqrt(ki), kp / (2 * math.sqrt(ki))
    assert (d.natural_frequency, d.damping_ratio) == (pytest.approx(wn), pytest.approx(z))
    e0 = -0.2
    de0 = 1.0 - kp * e0  # e' = theta_d' - theta' = 1 - (kp e + ki * 0) at t = 0
    wd = wn * math.sqrt(1 - z * z)
    c1, c2 = e0, (de0 + z * wn * e0) / wd
    t = np.linspace(0, 1, 201)
    expect = np.exp(-z * wn * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t))
    np.testing.assert_allclose(d.response(t, initial=[e0, de0]), expect, atol=1e-12)
    assert d.is_homogeneous and d.steady_state_error() == 0.0


# -- 11.5 ----------------------------------------------------------------------------------------


def test_11_5_b_error_dynamics_sign() -> None:
    # e'' + kd e' + kp e + ki int e = -dist (printed (11.1)): with ki = 0 the forcing is -dist, and
    # the simulated error settles at -dist/kp; with ki != 0 the differentiated form is homogeneous.
    d = ErrorDynamics.from_pid(9.0, 0.0, 6.0, disturbance=0.9)
    assert d.forcing == -0.9 and list(d.coeffs) == [1.0, 6.0, 9.0]
    assert d.response(20.0, initial=[0.0, 0.0]) == pytest.approx(-0.1, abs=1e-9)
    d = ErrorDynamics.from_pid(9.0, 2.0, 6.0, disturbance=0.9)
    assert d.is_homogeneous and list(d.coeffs) == [1.0, 6.0, 9.0, 2.0]


def test_11_5_c_critically_damped_gains() -> None:
    g = critically_damped_gains(0.1)
    assert (g.kp, g.kd) == (pytest.approx(1600.0), pytest.approx(80.0))
    d = ErrorDynamics.from_pid(g.kp, 0.0, g.kd)
    np.testing.assert_allclose(d.roots, [-40, -40], atol=1e-6)
    assert d.damping_kind == "critically damped" and d.settling_time == pytest.approx(0.1)
    assert d.steady_state_error() == 0.0
    # Stability of e'' + kd e' + kp e = 0: Routh first column 1, kd, kp.
    kp, kd = sp.symbols("k_p k_d")
    assert routh_hurwitz([1, kd, kp]).first_column == [1, kd, kp]
    # The true 2% settling time of (1 + 40 t) exp(-40 t) is 5.834 / 40 = 0.146 s.
    assert d.exact_settling_time() == pytest.approx(0.14585, abs=1e-5)


def test_11_5_d_constant_disturbance() -> None:
    c = np.array([1.0, -2.0, 0.5])  # a disturbance acceleration per joint
    for cj in c:
        d = ErrorDynamics.from_pid(1600.0, 0.0, 80.0, disturbance=cj)
        assert not d.is_homogeneous
        assert d.steady_state_error() == pytest.approx(-cj / 1600.0)
        assert d.response(2.0) == pytest.approx(-cj / 1600.0, abs=1e-12)


def test_11_5_e_root_locus_in_ki() -> None:
    s, ki = sp.symbols("s k_i")
    poly = s**3 + 80 * s**2 + 1600 * s + ki
    # Tiny ki: roots near -40, -40 and -ki/1600.
    d = ErrorDynamics.from_pid(1600.0, 1e-3, 80.0)
    r = np.sort(d.roots.real)
    assert r[2] == pytest.approx(-1e-3 / 1600, rel=1e-3)
    np.testing.assert_allclose(r[:2], [-40, -40], atol=0.01)
    ev = root_locus_events(poly, ki, s)
    (dbl,) = ev.double_roots
    assert dbl.gain == sp.Rational(256000, 27) and dbl.point == sp.Rational(-40, 3)
    assert sorted(dbl.roots) == [sp.Rational(-160, 3), sp.Rational(-40, 3), sp.Rational(-40, 3)]
    assert (
        round(float(dbl.gain), 2) == 9481.48
    )  # printed a = 13.33, b = 53.33, k_i = 9481.48: right
    (cross,) = ev.crossings
    assert cross.gain == 128000 and cross.point == 40 * sp.I
    assert set(cross.roots) == {-80, 40 * sp.I, -40 * sp.I}
    assert stable_gain_range(poly, ki, s) == sp.Interval.open(0, 128000)
    # Steady-state error is zero for every stabilizing ki (homogeneous), even with a disturbance.
    d = ErrorDynamics.from_pid(1600.0, 5000.0, 80.0, disturbance=3.0)
    assert d.is_homogeneous and d.is_stable and d.steady_state_error() == 0.0
    assert not ErrorDynamics.from_pid(1600.0, 128001.0, 80.0).is_stable
    assert ErrorDynamics.from_pid(1600.0, 127999.0, 80.0).is_stable
