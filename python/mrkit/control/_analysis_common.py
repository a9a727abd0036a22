"""Shared helpers of the error-dynamics analysis (``mrkit.control.analysis``): exact
coefficients, symbols and positive reals, and the settling-time constants."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import numpy as np

from .. import _args
from ..errors import InvalidInputError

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
