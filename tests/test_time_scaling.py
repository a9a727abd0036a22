"""Time scalings: boundary conditions, continuity, derivatives, clamping, invalid requests."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mrkit.trajectory as tr


def num_deriv(f, t, h=1e-6):
    return (f(t + h) - f(t - h)) / (2 * h)


def check_derivatives(sc: tr.TimeScaling, rtol: float = 1e-6) -> None:
    # interior samples away from the breakpoints (where the higher derivatives jump)
    t = np.linspace(sc.start, sc.end, 401)[1:-1]
    b = sc.breaks
    t = t[np.min(np.abs(t[:, None] - b[None, :]), axis=1) > 1e-4]
    ev = sc.evaluate(t, 3)
    scale = np.max(np.abs(ev), axis=0) + 1e-12
    for d in range(3):
        fd = num_deriv(lambda x: sc.evaluate(x, 3)[..., d], t)
        np.testing.assert_allclose(fd, ev[:, d + 1], atol=rtol * scale[d + 1] + 1e-7)


def check_continuity(sc: tr.TimeScaling, order: int) -> None:
    for b in sc.breaks[1:-1]:
        lo = sc.evaluate(b - 1e-10, order)
        hi = sc.evaluate(b + 1e-10, order)
        np.testing.assert_allclose(lo, hi, atol=1e-6)


def check_rest_to_rest(sc: tr.TimeScaling, order: int) -> None:
    a = sc.evaluate(sc.start, order)
    b = sc.evaluate(sc.end, order)
    np.testing.assert_allclose(a, [0.0] + [0.0] * order, atol=1e-12)
    np.testing.assert_allclose(b, [1.0] + [0.0] * order, atol=1e-9)


@pytest.mark.parametrize("T", [0.3, 1.0, 4.5])
def test_cubic_and_quintic_closed_forms(T: float) -> None:
    t = np.linspace(0, T, 50)
    u = t / T
    np.testing.assert_allclose(tr.cubic(T)(t), 3 * u**2 - 2 * u**3, atol=1e-14)
    np.testing.assert_allclose(tr.quintic(T)(t), 10 * u**3 - 15 * u**4 + 6 * u**5, atol=1e-14)
    check_rest_to_rest(tr.cubic(T), 1)
    check_rest_to_rest(tr.quintic(T), 2)
    check_derivatives(tr.cubic(T))
    check_derivatives(tr.quintic(T))
    # book: peak velocities 3/(2T) (cubic) and 15/(8T) (quintic) at T/2
    assert tr.cubic(T).sdot(T / 2) == pytest.approx(1.5 / T)
    assert tr.quintic(T).sdot(T / 2) == pytest.approx(15 / (8 * T))


@pytest.mark.parametrize(
    "kw",
    [
        dict(v_max=0.5, a_max=1.0),
        dict(v_max=1.2, T=1.5),
        dict(a_max=5.0, T=1.0),
        dict(v_max=1.0, a_max=1.0),
    ],
)
def test_trapezoid(kw: dict) -> None:
    sc = tr.trapezoidal(**kw)
    check_rest_to_rest(sc, 1)
    check_continuity(sc, 1)
    check_derivatives(sc)
    t = np.linspace(0, sc.duration, 1001)
    ev = sc.evaluate(t)
    v, a = ev[:, 1].max(), np.abs(ev[:, 2]).max()
    if "v_max" in kw:
        assert v == pytest.approx(kw["v_max"], rel=1e-9)
    if "a_max" in kw:
        assert a == pytest.approx(kw["a_max"], rel=1e-9)
    if "T" in kw:
        assert sc.duration == pytest.approx(kw["T"])
    # the three ways of specifying the same trapezoid agree (closed form T = (a + v^2)/(v a))
    T = (a + v * v) / (v * a)
    assert sc.duration == pytest.approx(T, rel=1e-9)


def test_trapezoid_feasibility_condition() -> None:
    # v^2/a <= 1 (book eq. 9.16)
    tr.trapezoidal(v_max=1.0, a_max=1.0)  # the triangle limit
    with pytest.raises(ValueError, match="v²/a"):
        tr.trapezoidal(v_max=1.01, a_max=1.0)
    with pytest.raises(ValueError, match="v T"):
        tr.trapezoidal(v_max=0.5, T=2.0)  # vT = 1: never arrives
    with pytest.raises(ValueError, match="v T"):
        tr.trapezoidal(v_max=2.5, T=1.0)  # vT > 2
    with pytest.raises(ValueError, match="a T²"):
        tr.trapezoidal(a_max=3.0, T=1.0)
    with pytest.raises(ValueError, match="exactly two"):
        tr.trapezoidal(v_max=1.0)
    with pytest.raises(ValueError, match="exactly two"):
        tr.trapezoidal(v_max=1.0, a_max=2.0, T=3.0)
    with pytest.raises(ValueError, match="positive"):
        tr.trapezoidal(v_max=-1.0, a_max=2.0)


@given(v=st.floats(0.05, 20), a=st.floats(0.05, 50), j=st.floats(0.05, 500))
@settings(max_examples=60, deadline=None)
def test_s_curve_limits_and_ends(v: float, a: float, j: float) -> None:
    sc = tr.s_curve(v, a, j)
    check_rest_to_rest(sc, 2)
    t = np.linspace(0, sc.duration, 2001)
    ev = sc.evaluate(t, 3)
    assert ev[:, 1].max() <= v * (1 + 1e-9)
    assert np.abs(ev[:, 2]).max() <= a * (1 + 1e-9)
    assert np.abs(ev[:, 3]).max() <= j * (1 + 1e-9)
    assert np.all(np.diff(ev[:, 0]) >= -1e-12)
    check_continuity(sc, 2)


def test_s_curve_closed_form_time() -> None:
    # all limits reached: T = 1/v + v/a + a/j
    v, a, j = 0.5, 1.0, 10.0
    assert tr.s_curve(v, a, j).duration == pytest.approx(1 / v + v / a + a / j, rel=1e-12)
    check_derivatives(tr.s_curve(v, a, j))


def test_clamping_outside() -> None:
    for sc in (tr.cubic(2.0), tr.trapezoidal(v_max=0.8, a_max=1.0), tr.s_curve(1, 1, 1)):
        np.testing.assert_array_equal(sc.evaluate([-1.0, -1e-3], 2)[:, 1:], 0.0)
        np.testing.assert_array_equal(sc.evaluate([-1.0], 2)[0, 0], 0.0)
        after = sc.evaluate([sc.end + 1e-3, sc.end + 10], 2)
        np.testing.assert_allclose(after[:, 0], 1.0, atol=1e-12)
        np.testing.assert_array_equal(after[:, 1:], 0.0)


def test_invalid_durations() -> None:
    for T in (0.0, -1.0, np.inf, np.nan):
        with pytest.raises(ValueError):
            tr.cubic(T)
        with pytest.raises(ValueError):
            tr.quintic(T)
    with pytest.raises(ValueError):
        tr.polynomial(1.0, 1.0, [0.0], [1.0])


def test_general_polynomial_matches_conditions() -> None:
    start = [0.2, -1.0, 3.0, 0.5]
    end = [1.0, 0.4]
    p = tr.polynomial(0.5, 2.0, start, end)
    assert p.coefficients.shape == (1, 6)
    np.testing.assert_allclose(p.evaluate(0.5, 3), start, atol=1e-12)
    np.testing.assert_allclose(p.evaluate(2.0, 1), end, atol=1e-10)


def test_batch_shapes() -> None:
    sc = tr.quintic(1.0)
    assert sc.evaluate(np.zeros((3, 4)), 2).shape == (3, 4, 3)
    assert sc(np.zeros((2, 5))).shape == (2, 5)
    assert isinstance(sc(0.5), np.ndarray) and sc(0.5).shape == ()
