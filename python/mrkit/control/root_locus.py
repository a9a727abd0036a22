"""Root loci of a characteristic polynomial in one gain (book section 11.2.2): the exact gains
at which roots meet on the real axis or cross the imaginary axis, and numerical branches."""

from __future__ import annotations

from dataclasses import dataclass
from numbers import Number
from typing import Any

import numpy as np

from .. import _args
from .._optional import require
from ..errors import InvalidInputError, NumericalError
from ._analysis_common import _coef, _expression, _symbol, _sympy
from .routh_hurwitz import stable_gain_range

__all__ = [
    "LocusPoint",
    "RootLocusEvents",
    "root_locus",
    "root_locus_events",
]


# --------------------------------------------------------------------------------------------------
# Root locus


@dataclass
class LocusPoint:
    """A special point of a root locus: the gain, the point in the s-plane and all roots there."""

    kind: str  # "double root" or "imaginary-axis crossing"
    gain: Any  # exact SymPy number
    point: Any  # exact SymPy number: the double root, or j omega
    roots: list[Any]  # exact roots of the polynomial at this gain, with multiplicity
    on_real_axis: bool = True

    @property
    def gain_value(self) -> float:
        return float(self.gain)

    @property
    def point_value(self) -> complex:
        return complex(self.point)


@dataclass
class RootLocusEvents:
    """Gains at which roots meet (double roots) and cross the imaginary axis, with the stable range."""

    double_roots: list[LocusPoint]
    crossings: list[LocusPoint]
    stable_range: Any


def _poly_in(expr: Any, s: Any) -> Any:
    sp = _sympy()
    return sp.Poly(sp.expand(expr), s)


def _all_roots(P: Any) -> list[Any]:
    """Exact roots with multiplicity: ``CRootOf`` over the rationals, radicals otherwise."""
    sp = _sympy()
    try:
        return list(P.all_roots())
    except (NotImplementedError, sp.PolynomialError):
        r = sp.roots(P, multiple=True)
        if len(r) != P.degree():
            raise NumericalError(
                f"root_locus_events: cannot find the roots of {P.as_expr()} exactly"
            ) from None
        return [sp.simplify(x) for x in r]


def root_locus_events(
    char_poly: Any, gain: Any, s: Any, gain_range: tuple[Any, Any] = (0, None)
) -> RootLocusEvents:
    """Exact special points of the root locus of ``char_poly(s, gain)`` as ``gain`` varies.

    * Double roots (roots meeting, e.g. leaving or joining the real axis): the discriminant of the
      polynomial in ``s`` is a polynomial in the gain; its real roots inside ``gain_range`` (open
      interval; ``None`` is unbounded) are the meeting gains, and ``gcd(p, dp/ds)`` gives the point.
    * Imaginary-axis crossings: ``p(j omega, K) = 0`` split into real and imaginary parts and solved
      for real ``omega >= 0`` and ``K`` in range.

    Everything is solved with SymPy, exactly; nothing is sampled.

    Examples
    --------
    Exercise 11.5(e):

    >>> import sympy as sp
    >>> s, ki = sp.symbols("s k_i")
    >>> ev = root_locus_events(s**3 + 80*s**2 + 1600*s + ki, ki, s)
    >>> [(p.gain, p.point) for p in ev.double_roots]
    [(256000/27, -40/3)]
    >>> [(p.gain, p.point) for p in ev.crossings]
    [(128000, 40*I)]
    """
    sp = _sympy()
    K = _symbol("gain", gain)
    _symbol("s", s)
    p = sp.expand(_expression("char_poly", char_poly))
    if not isinstance(gain_range, (tuple, list)) or len(gain_range) != 2:
        raise TypeError(f"gain_range: expected a pair (low, high), got {gain_range!r:.40}")
    lo = _coef("gain_range[0]", gain_range[0]) if gain_range[0] is not None else -sp.oo
    hi = _coef("gain_range[1]", gain_range[1]) if gain_range[1] is not None else sp.oo
    lo, hi = sp.sympify(lo), sp.sympify(hi)

    def in_range(k: Any) -> bool:
        return bool(k.is_real) and bool(lo < k) and bool(k < hi)

    def roots_at(k: Any) -> list[Any]:
        return _all_roots(sp.Poly(p.subs(K, k), s))

    # Double roots.
    disc = sp.discriminant(_poly_in(p, s), s)
    disc = sp.Poly(sp.expand(disc.as_expr() if hasattr(disc, "as_expr") else disc), K)
    doubles: list[LocusPoint] = []
    for k in sorted(set(disc.real_roots()), key=float) if disc.degree() > 0 else []:
        if not in_range(k):
            continue
        pk = _poly_in(p.subs(K, k), s)
        g = sp.gcd(pk, pk.diff(s))
        for r in (
            sorted(set(_all_roots(sp.Poly(g, s))), key=sp.default_sort_key)
            if g.degree() > 0
            else []
        ):
            doubles.append(
                LocusPoint("double root", k, sp.simplify(r), roots_at(k), bool(sp.im(r) == 0))
            )
    # Remove repeated points (a triple root shows up in gcd as a double root of g).
    seen: set[tuple[Any, Any]] = set()
    uniq = []
    for d in doubles:
        key = (d.gain, d.point)
        if key not in seen:
            seen.add(key)
            uniq.append(d)
    doubles = uniq

    # Imaginary-axis crossings.
    w = sp.Symbol("omega", real=True)
    pw = sp.expand(p.subs(s, sp.I * w))
    re, im = sp.re(pw), sp.im(pw)
    crossings: list[LocusPoint] = []
    Kr = sp.Symbol("K_", real=True)
    sols = sp.solve([re.subs(K, Kr), im.subs(K, Kr)], [w, Kr], dict=True)
    for sol in sols:
        ww, kk = sp.simplify(sol.get(w, w)), sp.simplify(sol.get(Kr, Kr))
        if ww.free_symbols or kk.free_symbols:
            continue
        if not (ww.is_real and ww >= 0 and in_range(kk)):
            continue
        crossings.append(
            LocusPoint("imaginary-axis crossing", kk, sp.I * ww, roots_at(kk), ww == 0)
        )
    crossings.sort(key=lambda c: float(c.gain))
    try:
        stable = stable_gain_range(p, K, s).intersect(sp.Interval.open(lo, hi))
    except ValueError:
        stable = None
    return RootLocusEvents(doubles, crossings, stable)


def _affine_split(char_poly: Any, gain: Any, s: Any) -> tuple[list[float], list[float]] | None:
    """``p(s, K) = a(s) + K b(s)``: the numeric coefficients of ``a`` and ``b``, or None if not affine."""
    sp = _sympy()
    p = sp.expand(char_poly)
    if sp.degree(p, gain) > 1:
        return None
    a = sp.Poly(p.subs(gain, 0), s)
    b = sp.Poly(sp.expand(p.coeff(gain, 1)), s)
    if b.is_zero:
        return None
    return [float(x) for x in a.all_coeffs()], [float(x) for x in b.all_coeffs()]


def root_locus(char_poly: Any, gain: Any, s: Any, gains: Any) -> tuple[np.ndarray, np.ndarray]:
    """Roots of ``char_poly`` for each gain in ``gains``: ``(gains, roots)`` with roots of shape ``(N, n)``.

    When the gain enters affinely, ``a(s) + K b(s)``, this is the root locus of the loop transfer
    function ``b/a`` and python-control's ``root_locus_map`` computes it (branches ordered
    continuously); otherwise the roots are found with ``numpy.roots`` at each gain.
    """
    sp = _sympy()
    _expression("char_poly", char_poly)
    _symbol("gain", gain)
    _symbol("s", s)
    gains = _args.array("gains", gains).ravel()
    if gains.size == 0:
        raise InvalidInputError("gains: expected at least one gain value")
    split = _affine_split(char_poly, gain, s)
    if split is not None:
        control = require("control", "root_locus")

        a, b = split
        data = control.root_locus_map(control.tf(b, a), gains)
        return np.asarray(data.gains, dtype=float), np.asarray(data.loci)
    rows = []
    for k in gains:
        c = [float(x) for x in sp.Poly(sp.expand(char_poly).subs(gain, k), s).all_coeffs()]
        rows.append(np.sort_complex(np.roots(c)))
    return gains, np.array(rows)


def _poles(poles: Any) -> np.ndarray:
    """Poles as a complex array: real or complex finite numbers (never None or strings)."""
    if poles is None or isinstance(poles, (str, bytes)):
        raise TypeError(f"poles: expected a sequence of numbers, got {type(poles).__name__}")
    a = np.asarray(poles)
    if a.dtype.kind == "O":
        for v in a.ravel():
            if isinstance(v, (bool, np.bool_)) or not isinstance(v, (Number, np.number)):
                raise TypeError(
                    f"poles: expected numbers, got {'None' if v is None else type(v).__name__}"
                )
    elif a.dtype.kind not in "iufc":
        raise TypeError(f"poles: expected numbers, got an array of dtype {a.dtype}")
    p = a.astype(complex).ravel()
    if not np.all(np.isfinite(p)):
        raise InvalidInputError("poles: contains NaN or infinite entries")
    return p
