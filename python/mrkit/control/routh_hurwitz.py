"""Routh-Hurwitz stability of a characteristic polynomial, exactly (book section 11.2.2.1):
:func:`routh_hurwitz` and :func:`stable_gain_range`."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import InvalidInputError, NumericalError
from ._analysis_common import _exact, _symbol, _sympy

__all__ = [
    "RouthHurwitz",
    "routh_hurwitz",
    "stable_gain_range",
]


# --------------------------------------------------------------------------------------------------
# Routh-Hurwitz


@dataclass
class RouthHurwitz:
    """The Routh array of a polynomial and what it says about the roots.

    Attributes
    ----------
    table : list of rows (SymPy expressions), the row of ``s**k`` at index ``n - k``.
        An entry may contain ``epsilon`` (a zero pivot replaced by a small positive number).
    first_column : list of SymPy expressions.
    sign_changes : int or None
        Sign changes down the first column (``epsilon -> 0+``): the number of roots in the open
        right half-plane. ``None`` when the coefficients contain free symbols.
    imaginary_axis_roots : int or None
        Roots on the imaginary axis, including ``s = 0`` (from the auxiliary polynomial of a row
        of zeros, and from a zero constant coefficient).
    auxiliary : list of SymPy polynomials found at rows of zeros.
    notes : list of str, the special cases met.
    """

    coeffs: list[Any]
    table: list[list[Any]]
    first_column: list[Any]
    sign_changes: int | None
    imaginary_axis_roots: int | None
    auxiliary: list[Any] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def stable(self) -> bool | None:
        """Asymptotically stable: no roots in the closed right half-plane (``None`` if symbolic)."""
        if self.sign_changes is None or self.imaginary_axis_roots is None:
            return None
        return self.sign_changes == 0 and self.imaginary_axis_roots == 0

    @property
    def rhp_roots(self) -> int | None:
        """Number of roots with positive real part."""
        return self.sign_changes


def _coeff_list(coeffs: Any, s: Any = None) -> list[Any]:
    sp = _sympy()
    if s is not None:
        _symbol("s", s)
    if isinstance(coeffs, sp.Poly):
        return list(coeffs.all_coeffs())
    if isinstance(coeffs, sp.Basic):
        if s is None:
            free = sorted(coeffs.free_symbols, key=str)
            cand = [x for x in free if x.name == "s"]
            if len(cand) != 1:
                raise InvalidInputError(
                    "s: give the polynomial variable when the expression has no symbol named 's'"
                )
            s = cand[0]
        return list(sp.Poly(sp.expand(coeffs), s).all_coeffs())
    if coeffs is None or isinstance(coeffs, (str, bytes)):
        raise TypeError(
            f"coeffs: expected a sequence of coefficients or a SymPy polynomial, "
            f"got {type(coeffs).__name__}"
        )
    try:
        flat = np.atleast_1d(np.asarray(coeffs, dtype=object))
    except ValueError:
        raise InvalidInputError("coeffs: expected a flat sequence of coefficients") from None
    if flat.ndim != 1:
        raise InvalidInputError(
            f"coeffs: expected a flat sequence of coefficients, got shape {flat.shape}"
        )
    c = [_exact(x) for x in flat]
    if len(c) == 0:
        raise InvalidInputError("coeffs: expected at least one coefficient")
    return c


def routh_hurwitz(coeffs: Any, s: Any = None) -> RouthHurwitz:
    """The Routh-Hurwitz test, exact (SymPy), with both special cases handled.

    ``coeffs`` are the characteristic-polynomial coefficients, highest power first (or a SymPy
    polynomial/expression in ``s``). A zero pivot with a non-zero row is replaced by ``epsilon``
    and signs are taken as ``epsilon -> 0+``; a row of zeros is replaced by the derivative of the
    auxiliary polynomial formed from the row above, whose roots (symmetric about the origin) are
    roots of the polynomial. Symbolic coefficients give the table (for stability conditions, see
    :func:`stable_gain_range`) with ``sign_changes = None``.

    Examples
    --------
    Exercise 11.3, a zero pivot: two roots in the right half-plane.

    >>> r = routh_hurwitz([1, 2, 1, 2, 4, 2])
    >>> r.sign_changes, r.imaginary_axis_roots, r.stable
    (2, 0, False)
    >>> routh_hurwitz([1, 0, 1]).imaginary_axis_roots   # s**2 + 1
    2
    """
    sp = _sympy()
    c = [sp.nsimplify(x) if isinstance(x, sp.Float) else x for x in _coeff_list(coeffs, s)]
    while c and c[0] == 0:
        c = c[1:]
    if not c:
        raise InvalidInputError("coeffs: the polynomial is identically zero")
    notes: list[str] = []
    symbolic = any(getattr(x, "free_symbols", set()) for x in c)
    if not symbolic and c[0] < 0:
        c = [-x for x in c]
    # Roots at the origin: a zero constant coefficient.
    zero_roots = 0
    while len(c) > 1 and c[-1] == 0:
        c = c[:-1]
        zero_roots += 1
    if zero_roots:
        notes.append(f"{zero_roots} root(s) at s = 0 (zero constant coefficient) factored out")
    n = len(c) - 1
    eps = sp.Symbol("epsilon", positive=True)
    width = n // 2 + 1
    row0 = [c[i] for i in range(0, n + 1, 2)]
    row1 = [c[i] for i in range(1, n + 1, 2)]
    rows = [
        row0 + [sp.Integer(0)] * (width - len(row0)),
        row1 + [sp.Integer(0)] * (width - len(row1)),
    ]
    aux_polys: list[Any] = []
    x = sp.Symbol("s")
    if n == 0:
        rows = [rows[0]]
    k = 1
    while len(rows) <= n:
        prev = rows[-1]
        power = n - (len(rows) - 1)  # power of s of row `prev`
        if all(sp.simplify(e) == 0 for e in prev):
            # Row of zeros: auxiliary polynomial from the row above (power + 1).
            above = rows[-2]
            deg = power + 1
            A = sp.Add(*[above[j] * x ** (deg - 2 * j) for j in range(width) if deg - 2 * j >= 0])
            aux_polys.append(sp.Poly(A, x))
            dA = sp.Poly(sp.diff(A, x), x).all_coeffs()
            new = [dA[i] for i in range(0, len(dA), 2)]
            rows[-1] = new + [sp.Integer(0)] * (width - len(new))
            notes.append(
                f"row s^{power} was all zeros: replaced by the derivative of the auxiliary polynomial {A}"
            )
            continue
        if not symbolic and sp.simplify(prev[0]) == 0:
            prev = [eps] + prev[1:]
            rows[-1] = prev
            notes.append(f"zero pivot in row s^{power}: replaced by epsilon -> 0+")
        above = rows[-2]
        new = []
        for j in range(width):
            a = above[j + 1] if j + 1 < width else 0
            b = prev[j + 1] if j + 1 < width else 0
            new.append(sp.simplify((prev[0] * a - above[0] * b) / prev[0]))
        rows.append(new)
        k += 1
    first = [r[0] for r in rows]
    if symbolic:
        return RouthHurwitz(c, rows, first, None, None, aux_polys, notes)
    signs = []
    for e in first:
        # Sign as epsilon -> 0+: that of the leading term c epsilon**k (epsilon > 0).
        v = sp.simplify(e).as_leading_term(eps).subs(eps, 1) if e.has(eps) else e
        if v == 0:
            raise NumericalError(
                "Routh-Hurwitz: first-column entry vanishes in the limit; cannot decide"
            )
        signs.append(1 if v > 0 else -1)
    changes = sum(1 for a, b in itertools.pairwise(signs) if a != b)
    # Roots on the imaginary axis: the real omega with p(j omega) = 0 (every symmetric pair the
    # auxiliary polynomials reveal is among them), plus the roots at the origin factored out above.
    imag = zero_roots + _imaginary_axis_root_count(
        sp.Poly(sp.Add(*[a * x ** (n - i) for i, a in enumerate(c)]), x)
    )
    return RouthHurwitz(c, rows, first, changes, imag, aux_polys, notes)


def _imaginary_axis_root_count(A: Any) -> int:
    """Roots of a polynomial (with multiplicity) on the imaginary axis, exactly."""
    sp = _sympy()
    s = A.gens[0]
    w = sp.Symbol("omega", real=True)
    expr = sp.expand(A.as_expr().subs(s, sp.I * w))
    re, im = sp.re(expr), sp.im(expr)
    g = sp.gcd(sp.Poly(re, w), sp.Poly(im, w)) if im != 0 else sp.Poly(re, w)
    if g.degree() <= 0:
        return 0
    # Real omega with p(j omega) = 0, counted with multiplicity.
    return len(g.real_roots())


def stable_gain_range(char_poly: Any, gain: Any, s: Any = None) -> Any:
    """The set of real values of ``gain`` for which the polynomial is asymptotically stable.

    From the Routh array: every first-column entry must be positive (and the leading coefficient
    positive). Returns a SymPy set.

    Examples
    --------
    Exercise 11.5(e): computed torque with ``kp = 1600``, ``kd = 80`` and integral gain ``ki``.

    >>> import sympy as sp
    >>> s, ki = sp.symbols("s k_i")
    >>> stable_gain_range(s**3 + 80*s**2 + 1600*s + ki, ki, s)
    Interval.open(0, 128000)
    """
    sp = _sympy()
    gain = _symbol("gain", gain)
    if not isinstance(char_poly, sp.Basic):
        raise TypeError(
            f"char_poly: expected a SymPy polynomial in s, got {type(char_poly).__name__}"
        )
    r = routh_hurwitz(char_poly, s)
    out = sp.Reals
    for e in r.first_column:
        e = sp.simplify(e)
        if e.free_symbols - {gain}:
            raise InvalidInputError(
                f"char_poly: only {gain} may be symbolic, found {e.free_symbols - {gain}}"
            )
        if not e.free_symbols:
            if not e > 0:
                return sp.S.EmptySet
            continue
        out = out.intersect(sp.solveset(e > 0, gain, sp.Reals))
    return out
