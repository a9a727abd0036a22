"""Linear error-dynamics analysis (book sections 11.2.2 and 11.4.1).

The error dynamics of a joint under linear feedback is a linear ODE with constant coefficients,

.. math:: a_n \\theta_e^{(n)} + \\dots + a_1 \\dot\\theta_e + a_0 \\theta_e = f,

homogeneous when the constant forcing :math:`f` is zero. :class:`ErrorDynamics` holds the
coefficients (highest derivative first, as in ``numpy.roots`` and python-control) and answers the
questions of chapter 11: roots, stability (exactly, by Routh-Hurwitz, :func:`routh_hurwitz`),
natural frequency, damping ratio, damped natural frequency, overshoot, 2% settling time and
steady-state error; :func:`critically_damped_gains` and friends design gains; and
:func:`root_locus_events` finds, exactly with SymPy, the gains at which roots meet on the real axis
(the discriminant in ``s`` vanishes) and at which they cross the imaginary axis.

Step responses are computed exactly from the matrix exponential of the companion form
(``scipy.linalg.expm``), not by numerical integration. python-control supplies transfer functions
(:meth:`ErrorDynamics.transfer_function`) and root-locus branches (:func:`root_locus`); SymPy,
python-control and matplotlib are imported lazily.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from numbers import Number
from typing import TYPE_CHECKING, Any

import numpy as np

from .. import _args
from .._optional import require
from ..errors import InfeasibleError, InvalidInputError, NumericalError

if TYPE_CHECKING:  # pragma: no cover
    pass

__all__ = [
    "ErrorDynamics",
    "LocusPoint",
    "PDGains",
    "PIDGains",
    "RootLocusEvents",
    "RouthHurwitz",
    "critically_damped_gains",
    "damping_ratio_from_overshoot",
    "pi_velocity_gains",
    "pid_gains_from_poles",
    "plot_root_locus",
    "plot_step_response",
    "root_locus",
    "root_locus_events",
    "routh_hurwitz",
    "second_order_gains",
    "stable_gain_range",
    "step_metrics",
]

#: The book's settling-time criterion: the error stays within 2% of its initial value.
SETTLING_FRACTION = 0.02
#: ``-ln(0.02) = 3.91``, which the book rounds to 4: ``t_s = 4 / (zeta omega_n)`` (section 11.2.2.2).
BOOK_SETTLING_FACTOR = 4.0


def _sympy():  # type: ignore[no-untyped-def]
    import sympy

    return sympy


def _exact(x: Any, name: str = "coeffs") -> Any:
    """A SymPy number for ``x``: integers and fractions stay exact, floats become their exact
    rational; SymPy expressions pass unchanged (symbolic coefficients)."""
    sp = _sympy()
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, sp.Basic):
        return x
    if isinstance(x, (int, np.integer)) and not isinstance(x, (bool, np.bool_)):
        return sp.Integer(int(x))
    if isinstance(x, Fraction):
        return sp.Rational(x.numerator, x.denominator)
    # The float's shortest repr as a rational: 0.1 -> 1/10, as the user typed it.
    return sp.Rational(repr(_args.real(name, x)))


def _coef(name: str, x: Any) -> Any:
    """A coefficient argument: a finite real number (ints, fractions and SymPy numbers kept
    exact, 0-d arrays unwrapped) for the exact analyses."""
    sp = _sympy()
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, sp.Basic):
        if not (x.is_number and x.is_real and x.is_finite):
            raise InvalidInputError(f"{name}: expected a finite real number, got {x}")
        return x
    v = _args.real(name, x)  # the checks (type, finite in float64) for every kind of number
    if isinstance(x, (Fraction, np.integer)) or (isinstance(x, int) and not isinstance(x, bool)):
        return x
    return v


def _symbol(name: str, x: Any) -> Any:
    """A SymPy symbol argument (the polynomial variable or the gain)."""
    sp = _sympy()
    if not isinstance(x, sp.Symbol):
        raise TypeError(f"{name}: expected a SymPy symbol, got {type(x).__name__}")
    return x


def _expression(name: str, x: Any) -> Any:
    """A SymPy expression argument (never a string: SymPy would evaluate it as code)."""
    sp = _sympy()
    if not isinstance(x, sp.Basic):
        raise TypeError(f"{name}: expected a SymPy expression, got {type(x).__name__}")
    return x


def _positive(name: str, x: Any, allow_zero: bool = False) -> float:
    return _args.nonnegative(name, x) if allow_zero else _args.positive(name, x)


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


# --------------------------------------------------------------------------------------------------
# Error dynamics


class ErrorDynamics:
    """Linear constant-coefficient error dynamics ``sum_k a_k e^(k) = forcing``.

    Parameters
    ----------
    coeffs : sequence
        ``(a_n, ..., a_1, a_0)``, highest derivative first. Integers, fractions and SymPy
        rationals are kept exact for the exact analyses; floats are used as typed.
    forcing : float
        The constant right-hand side (zero: homogeneous).

    Examples
    --------
    A mass-spring-damper ``2 e'' + 4 e' + 50 e = 0``:

    >>> d = ErrorDynamics.from_mass_spring_damper(2.0, 4.0, 50.0)
    >>> round(d.natural_frequency, 6), round(d.damping_ratio, 6)
    (5.0, 0.2)
    >>> round(d.overshoot, 4), d.settling_time
    (0.5266, 4.0)
    """

    def __init__(self, coeffs: Sequence[Any], forcing: float = 0.0) -> None:
        exact = _coeff_list(coeffs)
        if any(getattr(x, "free_symbols", None) for x in exact):
            raise InvalidInputError(f"coeffs: expected numbers, got symbolic coefficients {exact}")
        try:
            vals = np.array([complex(x) for x in exact])
        except OverflowError:
            raise InvalidInputError(
                f"coeffs: a coefficient is too large for float64: {list(coeffs)!r:.80}"
            ) from None
        if np.any(vals.imag != 0) or not np.all(np.isfinite(vals.real)):
            raise InvalidInputError(f"coeffs: expected finite real numbers, got {list(coeffs)}")
        if len(exact) < 2:
            raise InvalidInputError(
                "coeffs: error dynamics need order >= 1 (at least two coefficients)"
            )
        if vals[0] == 0:
            raise InvalidInputError(
                "coeffs: the leading coefficient (highest derivative) must be non-zero"
            )
        f = _args.real("forcing", forcing)
        self._exact = exact
        self.coeffs = vals.real.astype(float)
        self.forcing = f

    # -- constructors -------------------------------------------------------------------------------
    @classmethod
    def from_mass_spring_damper(
        cls, m: float, b: float, k: float, forcing: float = 0.0
    ) -> ErrorDynamics:
        """``m e'' + b e' + k e = forcing`` (book section 11.2.2.2, the mass-spring-damper analogy)."""
        m = _coef("m", m)
        _positive("m", m)
        return cls([m, _coef("b", b), _coef("k", k)], _args.real("forcing", forcing))

    @classmethod
    def from_pid(
        cls,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        mass: float = 1.0,
        damping: float = 0.0,
        disturbance: float = 0.0,
    ) -> ErrorDynamics:
        """PID control of a joint ``m th'' + b th' = tau + d`` about a constant (or fed-forward) reference.

        The error dynamics are ``m e'' + (b + kd) e' + kp e + ki int(e) = -d``. With ``ki = 0``
        this is second order with forcing ``-d``; with ``ki != 0`` it is differentiated once,
        ``m e''' + (b + kd) e'' + kp e' + ki e = 0``, homogeneous because ``d`` is constant
        (book section 11.2.2.3). Computed-torque control (exercise 11.5) is ``mass = 1``,
        ``damping = 0`` and ``disturbance`` the disturbance acceleration.
        """
        kp, ki, kd = _coef("kp", kp), _coef("ki", ki), _coef("kd", kd)
        mass, damping = _coef("mass", mass), _coef("damping", damping)
        _positive("mass", mass)
        d = _args.real("disturbance", disturbance)
        if ki != 0:
            return cls([mass, damping + kd, kp, ki], 0.0)
        return cls([mass, damping + kd, kp], -d)

    @classmethod
    def from_velocity_control(
        cls, kp: float, ki: float = 0.0, reference_velocity: float = 0.0
    ) -> ErrorDynamics:
        """Velocity-commanded joint ``th' = th_d' + kp e + ki int(e)`` or P control ``th' = kp e``.

        P control (``ki = 0``, no feedforward) of a reference moving at constant speed ``c``:
        ``e' + kp e = c``. PI control: ``e'' + kp e' + ki e = 0`` (book section 11.3.1).
        """
        kp, ki = _coef("kp", kp), _coef("ki", ki)
        c = _args.real("reference_velocity", reference_velocity)
        if ki != 0:
            return cls([1, kp, ki], 0.0)
        return cls([1, kp], c)

    @classmethod
    def from_polynomial(cls, poly: Any, s: Any = None, forcing: float = 0.0) -> ErrorDynamics:
        """From a SymPy characteristic polynomial in ``s`` with numeric coefficients."""
        return cls(_coeff_list(_expression("poly", poly), s), _args.real("forcing", forcing))

    # -- basic properties ---------------------------------------------------------------------------
    @property
    def order(self) -> int:
        return len(self.coeffs) - 1

    @property
    def is_homogeneous(self) -> bool:
        """True when the forcing term is zero."""
        return self.forcing == 0.0

    def polynomial(self, s: Any = None) -> Any:
        """The characteristic polynomial as a SymPy expression in ``s`` (exact coefficients)."""
        sp = _sympy()
        s = sp.Symbol("s") if s is None else s
        return sp.Add(*[a * s ** (self.order - i) for i, a in enumerate(self._exact)])

    @property
    def roots(self) -> np.ndarray:
        """Roots of the characteristic equation (complex, sorted by real part then imaginary part)."""
        r = np.roots(self.coeffs).astype(complex)
        return r[np.lexsort((r.imag, r.real))]

    def exact_roots(self) -> list[Any]:
        """Roots as exact SymPy numbers (radicals or ``CRootOf``), with multiplicity."""
        sp = _sympy()
        s = sp.Symbol("s")
        return (
            sp.Poly(self.polynomial(s), s).all_roots()
            if all(x.is_rational for x in self._exact)
            else list(sp.Poly(self.polynomial(s), s).nroots())
        )

    def routh(self) -> RouthHurwitz:
        """The Routh-Hurwitz test on the characteristic polynomial (:func:`routh_hurwitz`)."""
        return routh_hurwitz(self._exact)

    @property
    def is_stable(self) -> bool:
        """Asymptotically stable (all roots strictly in the left half-plane), decided by Routh-Hurwitz."""
        return bool(self.routh().stable)

    # -- second-order quantities --------------------------------------------------------------------
    def _second_order(self, what: str) -> tuple[float, float, float]:
        if self.order != 2:
            raise InvalidInputError(
                f"{what} is defined for second-order error dynamics; this one has order {self.order}"
            )
        a2, a1, a0 = self.coeffs
        if a0 / a2 <= 0:
            raise InvalidInputError(
                f"{what}: needs k/m > 0 (a restoring spring), got a0/a2 = {a0 / a2}"
            )
        return a2, a1, a0

    @property
    def natural_frequency(self) -> float:
        """``omega_n = sqrt(k / m)`` for ``m e'' + b e' + k e``."""
        a2, _, a0 = self._second_order("natural_frequency")
        return math.sqrt(a0 / a2)

    @property
    def damping_ratio(self) -> float:
        """``zeta = b / (2 sqrt(k m))``."""
        a2, a1, a0 = self._second_order("damping_ratio")
        return float(a1 / (2.0 * math.sqrt(a0 * a2)) * (1.0 if a2 > 0 else -1.0))

    @property
    def damped_natural_frequency(self) -> float:
        """``omega_d = omega_n sqrt(1 - zeta^2)`` (zero unless underdamped)."""
        z = self.damping_ratio
        return self.natural_frequency * math.sqrt(1.0 - z * z) if abs(z) < 1 else 0.0

    @property
    def damping_kind(self) -> str:
        """``"overdamped"``, ``"critically damped"``, ``"underdamped"`` or ``"undamped"`` (second order)."""
        z = self.damping_ratio
        if z == 0:
            return "undamped"
        if np.isclose(z, 1.0, rtol=1e-12, atol=0.0):
            return "critically damped"
        return "overdamped" if z > 1 else "underdamped"

    @property
    def overshoot(self) -> float:
        """Overshoot of the step response as a fraction: ``exp(-pi zeta / sqrt(1 - zeta^2))``, 0 if ``zeta >= 1``.

        The step response is the error from ``e(0) = 1``, ``e'(0) = 0`` (book section 11.2.2.2);
        for a second-order homogeneous system the formula is exact, not an approximation.
        """
        z = self.damping_ratio
        if z <= 0:
            raise InvalidInputError(
                "overshoot: the error dynamics are not asymptotically stable (zeta <= 0)"
            )
        return math.exp(-math.pi * z / math.sqrt(1.0 - z * z)) if z < 1 else 0.0

    @property
    def time_constant(self) -> float:
        """The slowest time constant ``1 / min(-Re(root))`` (``1 / (zeta omega_n)`` when underdamped)."""
        if not self.is_stable:
            raise InvalidInputError(
                "time_constant: the error dynamics are not asymptotically stable"
            )
        return 1.0 / float(np.min(-self.roots.real))

    @property
    def settling_time(self) -> float:
        """The book's 2% settling time, ``4 t`` with ``t`` the slowest time constant (``4 / (zeta omega_n)``).

        This is the book's estimate from the envelope of the dominant root; see
        :meth:`exact_settling_time` for the time the actual step response enters the 2% band.
        """
        return BOOK_SETTLING_FACTOR * self.time_constant

    def steady_state_error(self) -> float:
        """``forcing / a_0`` for stable dynamics (the constant particular solution): 0 when homogeneous."""
        if not self.is_stable:
            raise InfeasibleError(
                "steady_state_error: the error dynamics are not asymptotically stable, no steady state"
            )
        return float(self.forcing / self.coeffs[-1])

    # -- responses ----------------------------------------------------------------------------------
    def _companion(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.order
        a = self.coeffs / self.coeffs[0]
        A = np.zeros((n, n))
        A[:-1, 1:] = np.eye(n - 1)
        A[-1, :] = -a[::-1][:-1]
        B = np.zeros(n)
        B[-1] = self.forcing / self.coeffs[0]
        return A, B

    def response(
        self, t: Any, initial: Sequence[float] | None = None, derivatives: int = 0
    ) -> np.ndarray:
        """The error ``e(t)`` from initial conditions ``(e, e', ..., e^(n-1))`` (default ``(1, 0, ...)``).

        Exact up to rounding: ``x(t) = exp(A_aug t) x_aug(0)`` with the forcing folded into an
        augmented companion matrix. ``derivatives = k`` returns ``(e, e', ..., e^(k))`` stacked on
        the last axis instead.
        """
        from scipy.linalg import expm

        t = _args.array("t", t)
        n = self.order
        x0 = np.zeros(n)
        if initial is None:
            x0[0] = 1.0
        else:
            init = _args.array("initial", initial).ravel()
            if init.size != n:
                raise InvalidInputError(
                    f"initial: expected {n} initial conditions (e, ..., e^({n - 1})), got {init.size}"
                )
            x0[:] = init
        derivatives = _args.count("derivatives", derivatives)
        if not 0 <= derivatives < n:
            raise InvalidInputError(f"derivatives: expected 0..{n - 1}, got {derivatives}")
        A, B = self._companion()
        Aug = np.zeros((n + 1, n + 1))
        Aug[:n, :n] = A
        Aug[:n, n] = B
        z0 = np.append(x0, 1.0)
        flat = t.reshape(-1)
        step = (flat[-1] - flat[0]) / (flat.size - 1) if flat.size > 1 else 0.0
        if flat.size > 64 and step > 0 and np.allclose(np.diff(flat), step, rtol=1e-9, atol=0):
            Z = _expm_on_grid(Aug, z0, float(flat[0]), float(step), flat.size)
        else:
            Z = expm(flat.reshape(-1, 1, 1) * Aug) @ z0
        if not np.all(np.isfinite(Z)):
            raise InvalidInputError(
                f"t: the response overflows float64 at times up to {np.abs(flat).max():g}"
            )
        X = Z[:, :n].reshape(t.shape + (n,))
        return X[..., 0] if derivatives == 0 else X[..., : derivatives + 1]

    def step_response(self, t: Any) -> np.ndarray:
        """The error response from ``e(0) = 1`` with the other initial derivatives zero."""
        return self.response(t)

    def exact_settling_time(
        self, fraction: float = SETTLING_FRACTION, initial: Sequence[float] | None = None
    ) -> float:
        """The last time ``|e(t) - e_ss|`` equals ``fraction * |e(0) - e_ss|`` (the true 2% settling time).

        Found by bracketing on a fine grid up to well past the envelope estimate and refining with
        Brent's method. For a critically damped system the book's ``4 / omega_n`` is optimistic:
        the true value is ``5.83 / omega_n``.
        """
        from scipy.optimize import brentq

        _positive("fraction", fraction)
        ess = self.steady_state_error()
        e0 = self.response(0.0, initial)
        scale = abs(float(e0) - ess) if initial is not None else abs(1.0 - ess)
        if scale == 0:
            return 0.0
        band = fraction * scale

        def f(tt: float) -> float:
            return abs(float(self.response(tt, initial)) - ess) - band

        T = 4.0 * self.settling_time + 10.0 * self.time_constant
        grid = np.linspace(0.0, T, 20001)
        vals = np.abs(self.response(grid, initial) - ess) - band
        outside = np.nonzero(vals > 0)[0]
        if outside.size == 0:
            return 0.0
        i = int(outside[-1])
        if i == grid.size - 1:
            raise NumericalError(
                f"exact_settling_time: the response has not settled within the search "
                f"window (fraction = {fraction:g})"
            )
        return float(brentq(f, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-12))

    def transfer_function(self):  # type: ignore[no-untyped-def]
        """The python-control transfer function from the forcing to the error, ``1 / (a_n s^n + ... + a_0)``."""
        control = require("control", "ErrorDynamics.transfer_function")

        return control.tf([1.0], list(self.coeffs))

    def summary(self) -> dict[str, Any]:
        """Everything the book asks about, as a dict (second-order quantities when order is 2)."""
        out: dict[str, Any] = {
            "order": self.order,
            "coefficients": self.coeffs.tolist(),
            "homogeneous": self.is_homogeneous,
            "roots": self.roots.tolist(),
            "stable": self.is_stable,
        }
        if self.is_stable:
            out.update(
                settling_time=self.settling_time, steady_state_error=self.steady_state_error()
            )
        if self.order == 2 and self.coeffs[2] / self.coeffs[0] > 0:
            out.update(
                natural_frequency=self.natural_frequency,
                damping_ratio=self.damping_ratio,
                damped_natural_frequency=self.damped_natural_frequency,
            )
            if self.is_stable:
                out.update(overshoot=self.overshoot, damping=self.damping_kind)
        return out

    def __repr__(self) -> str:
        return f"ErrorDynamics(coeffs={self.coeffs.tolist()}, forcing={self.forcing})"


def step_metrics(t: Any, e: Any, fraction: float = SETTLING_FRACTION) -> dict[str, float]:
    """Steady-state error, overshoot and settling time measured on a sampled error response.

    The final sample is taken as the steady state ``e_ss``; overshoot is the largest excursion past
    ``e_ss`` on the far side from ``e(0)``, as a fraction of ``|e(0) - e_ss|`` (exercise 11.2); the
    settling time is the first sample after which ``|e - e_ss|`` stays within ``fraction`` of
    ``|e(0) - e_ss|``.

    Examples
    --------
    >>> t = np.linspace(0, 40, 8001)
    >>> m = step_metrics(t, ErrorDynamics([1, 1, 4]).step_response(t))
    >>> round(m["overshoot"], 3), abs(round(m["steady_state_error"], 6))
    (0.444, 0.0)
    """
    _positive("fraction", fraction)
    t = _args.array("t", t)
    e = _args.array("e", e)
    if t.shape != e.shape or t.ndim != 1 or t.size < 2:
        raise InvalidInputError(
            f"t, e: expected two 1-D arrays of equal length >= 2, got {t.shape} and {e.shape}"
        )
    ess = float(e[-1])
    d0 = float(e[0]) - ess
    if d0 == 0:
        return {"steady_state_error": ess, "overshoot": 0.0, "settling_time": 0.0}
    past = -(e - ess) * np.sign(d0)
    overshoot = max(0.0, float(np.max(past))) / abs(d0)
    outside = np.nonzero(np.abs(e - ess) > fraction * abs(d0))[0]
    ts = (
        float(t[outside[-1] + 1])
        if outside.size and outside[-1] + 1 < t.size
        else (0.0 if not outside.size else math.inf)
    )
    return {"steady_state_error": ess, "overshoot": overshoot, "settling_time": ts}


# --------------------------------------------------------------------------------------------------
# Gain design


@dataclass(frozen=True)
class PDGains:
    """Proportional and derivative gains (``k`` and ``b`` of the error dynamics, per unit mass times ``mass``)."""

    kp: float
    kd: float


@dataclass(frozen=True)
class PIDGains:
    kp: float
    ki: float
    kd: float


def damping_ratio_from_overshoot(overshoot: float) -> float:
    """Invert ``M_p = exp(-pi zeta / sqrt(1 - zeta^2))``: ``zeta = -ln M_p / sqrt(pi^2 + ln^2 M_p)``.

    Examples
    --------
    >>> round(damping_ratio_from_overshoot(0.1), 4)
    0.5912
    """
    mp = _args.real("overshoot", overshoot)
    if not 0 < mp < 1:
        raise InvalidInputError(f"overshoot: expected a fraction in (0, 1), got {overshoot}")
    lm = math.log(mp)
    return -lm / math.sqrt(math.pi**2 + lm * lm)


def second_order_gains(
    *,
    settling_time: float | None = None,
    damping_ratio: float | None = None,
    natural_frequency: float | None = None,
    overshoot: float | None = None,
    mass: float = 1.0,
    damping: float = 0.0,
) -> PDGains:
    """PD gains giving ``mass e'' + (damping + kd) e' + kp e = 0`` a chosen ``zeta`` and ``omega_n``.

    Give the damping ratio directly or through ``overshoot``, and the speed through
    ``natural_frequency`` or ``settling_time`` (the book's ``t_s = 4 / (zeta omega_n)``). Then
    ``kp = mass omega_n^2`` and ``kd = 2 zeta omega_n mass - damping``.

    Examples
    --------
    >>> second_order_gains(settling_time=0.1, damping_ratio=1.0)
    PDGains(kp=1600.0, kd=80.0)
    """
    mass = _positive("mass", mass)
    damping = _args.real("damping", damping)
    if (damping_ratio is None) == (overshoot is None):
        raise InvalidInputError("damping_ratio, overshoot: give exactly one of them")
    z = (
        _positive("damping_ratio", damping_ratio)
        if damping_ratio is not None
        else damping_ratio_from_overshoot(overshoot)  # type: ignore[arg-type]
    )
    if (natural_frequency is None) == (settling_time is None):
        raise InvalidInputError("natural_frequency, settling_time: give exactly one of them")
    wn = (
        _positive("natural_frequency", natural_frequency)
        if natural_frequency is not None
        else _ratio(BOOK_SETTLING_FACTOR, z * _positive("settling_time", settling_time))
    )  # type: ignore[arg-type]
    kp, kd = mass * wn * wn, 2.0 * z * wn * mass - damping
    if not (math.isfinite(kp) and math.isfinite(kd)):
        raise InvalidInputError(
            f"settling_time, natural_frequency, damping_ratio, mass: the gains overflow "
            f"float64 (omega_n = {wn:g}, mass = {mass:g})"
        )
    return PDGains(kp=kp, kd=kd)


def _ratio(a: float, b: float) -> float:
    """a / b for the gain formulas; an underflowed denominator is a ValueError naming the inputs."""
    if b == 0.0 or not math.isfinite(a / b):
        raise InvalidInputError(
            f"settling_time, damping_ratio: zeta t_s = {b:g} is too small "
            "(the natural frequency overflows)"
        )
    return a / b


def critically_damped_gains(
    settling_time: float, mass: float = 1.0, damping: float = 0.0
) -> PDGains:
    """``kp``, ``kd`` for critically damped error dynamics with the book's 2% settling time.

    Both roots at ``s = -4 / t_s``: ``kp = mass (4/t_s)^2``, ``kd = 2 mass (4/t_s) - damping``
    (exercise 11.5(c): ``t_s = 0.1 s`` gives ``kp = 1600``, ``kd = 80``).
    """
    return second_order_gains(
        settling_time=settling_time, damping_ratio=1.0, mass=mass, damping=damping
    )


def pi_velocity_gains(settling_time: float, damping_ratio: float = 1.0) -> PDGains:
    """Gains of PI velocity control, ``e'' + kp e' + ki e = 0``: returned as ``PDGains(kp=ki, kd=kp)``.

    The PI error dynamics have the form of a mass-spring-damper with ``k = ki`` and ``b = kp``
    (book section 11.3.1): ``omega_n = sqrt(ki)``, ``zeta = kp / (2 sqrt(ki))``. The result's
    ``kp`` field is the integral gain ``ki`` and its ``kd`` field the proportional gain ``kp``;
    read it as ``g = pi_velocity_gains(...); Kp, Ki = g.kd, g.kp``.
    """
    return second_order_gains(settling_time=settling_time, damping_ratio=damping_ratio)


def pid_gains_from_poles(
    poles: Sequence[complex], mass: float = 1.0, damping: float = 0.0
) -> PIDGains:
    """PID gains placing the three roots of ``mass s^3 + (damping + kd) s^2 + kp s + ki`` at ``poles``.

    Examples
    --------
    >>> pid_gains_from_poles([-40, -40, -1])
    PIDGains(kp=1680.0, ki=1600.0, kd=81.0)
    """
    mass = _positive("mass", mass)
    damping = _args.real("damping", damping)
    p = _poles(poles)
    if p.size != 3:
        raise InvalidInputError(f"poles: expected 3 poles for a PID loop, got {p.size}")
    c = np.poly(p)
    if np.max(np.abs(c.imag)) > 1e-9 * np.max(np.abs(c)):
        raise InvalidInputError("poles: complex poles must come in conjugate pairs")
    c = c.real * mass
    return PIDGains(kp=float(c[2]), ki=float(c[3]), kd=float(c[1] - damping))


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


# --------------------------------------------------------------------------------------------------
# Plots (matplotlib imported lazily; figures returned, never shown)


def _axes(ax: Any):  # type: ignore[no-untyped-def]
    if ax is not None:
        return ax.figure, ax
    fig = require("matplotlib.figure", "mrkit's control plots").Figure()
    return fig, fig.add_subplot(1, 1, 1)


def plot_step_response(
    systems: ErrorDynamics | Sequence[ErrorDynamics],
    t: Any = None,
    labels: Sequence[str] | None = None,
    ax: Any = None,
    band: bool = True,
):  # type: ignore[no-untyped-def]
    """Plot the error step responses of one or more error dynamics; returns the matplotlib Figure.

    ``band`` draws the 2% settling band around each steady state.
    """
    syss = [systems] if isinstance(systems, ErrorDynamics) else list(systems)
    if labels is not None and len(labels) != len(syss):
        raise InvalidInputError(f"labels: expected {len(syss)} labels, got {len(labels)}")
    if t is None:
        tmax = max((s.settling_time * 1.5 if s.is_stable else 10.0) for s in syss)
        t = np.linspace(0.0, tmax, 1000)
    t = np.asarray(t, dtype=float)
    fig, ax = _axes(ax)
    for i, sy in enumerate(syss):
        lab = labels[i] if labels is not None else repr(sy)
        ax.plot(t, sy.step_response(t), label=lab)
        if band and sy.is_stable:
            ess = sy.steady_state_error()
            ax.axhspan(ess - SETTLING_FRACTION, ess + SETTLING_FRACTION, alpha=0.1)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\theta_e$")
    ax.legend()
    return fig


def plot_root_locus(
    char_poly: Any, gain: Any, s: Any, gains: Any, ax: Any = None, events: bool = True
):  # type: ignore[no-untyped-def]
    """Plot the root locus of ``char_poly`` over ``gains``, marking meeting points and axis crossings."""
    g, loci = root_locus(char_poly, gain, s, gains)
    fig, ax = _axes(ax)
    for j in range(loci.shape[1]):
        ax.plot(loci[:, j].real, loci[:, j].imag, "-")
    ax.plot(loci[0].real, loci[0].imag, "x", color="k", label=f"{gain} = {g[0]:g}")
    if events:
        ev = root_locus_events(char_poly, gain, s, (float(g.min()), float(g.max())))
        for p in ev.double_roots:
            ax.plot(
                p.point_value.real,
                p.point_value.imag,
                "o",
                label=f"roots meet, {gain} = {p.gain_value:.6g}",
            )
        for p in ev.crossings:
            ax.plot(
                [p.point_value.real] * 2,
                [p.point_value.imag, -p.point_value.imag],
                "s",
                label=f"imaginary axis, {gain} = {p.gain_value:.6g}",
            )
    ax.axvline(0.0, color="k", lw=0.5)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("Re(s)")
    ax.set_ylabel("Im(s)")
    ax.legend()
    return fig


def _expm_on_grid(A: np.ndarray, z0: np.ndarray, t0: float, step: float, count: int) -> np.ndarray:
    """``exp(A t_k) z0`` for ``t_k = t0 + k step``, k < count (rows), without one expm per sample.

    With ``E = exp(A step)``, blocks of ``b`` samples share the powers ``E^j`` (j < b) and
    start from ``exp(A (t0 + m b step)) z0``, itself propagated by ``E^b``: about ``b + count/b``
    small products, each adding rounding only, so the result is exact to ~1e-13 relative.
    """
    from scipy.linalg import expm

    m = A.shape[0]
    b = min(count, 512)
    E = expm(A * step)
    powers = np.empty((b, m, m))
    powers[0] = np.eye(m)
    for j in range(1, b):
        powers[j] = powers[j - 1] @ E
    Eb = powers[-1] @ E
    blocks = -(-count // b)
    starts = np.empty((blocks, m))
    starts[0] = expm(A * t0) @ z0
    for k in range(1, blocks):
        starts[k] = Eb @ starts[k - 1]
    return np.einsum("bij,kj->kbi", powers, starts).reshape(blocks * b, m)[:count]
