"""Argument converters shared by the Python layer: every public argument is checked once, where
it enters, and every message names the user's argument.

Each converter takes the argument's public name and the value, and returns the value in the form
the library computes with (Python ``float``/``int``, float64 NumPy arrays), or raises

- ``TypeError`` for a value of the wrong kind (``None``, strings, bytes, complex numbers, bools
  where a number is meant, an object that is not callable, ...),
- ``mrkit.InvalidInputError`` (a ``ValueError``) for a value of the right kind that is not allowed (NaN or infinite entries, a
  negative mass, a wrong shape, a non-integral or negative count, ...).

Everything computes in float64: a ``numpy.float32`` scalar becomes a Python ``float``, so it
never switches the arithmetic that follows to single precision. Arrays follow the rules of the
compiled bindings (``convert::array``): integer, bool and float arrays of any byte order and
layout are converted to C-contiguous float64; object arrays are accepted when every entry is a
real number (a list holding ``None`` is rejected, never turned into NaN); complex values are
rejected rather than having their imaginary part dropped.

Examples
--------
>>> import numpy as np
>>> from mrkit import _args
>>> _args.real("mass", np.float32(1.5)), type(_args.real("mass", np.array(2)))
(1.5, <class 'float'>)
>>> _args.positive("mass", -1.0)
Traceback (most recent call last):
    ...
mrkit.InvalidInputError: mass: expected a positive number, got -1.0
>>> _args.vector("p", [1, 2, None])
Traceback (most recent call last):
    ...
TypeError: p: expected real numbers, got None at index (2,)
>>> _args.count("N", 2**70)
Traceback (most recent call last):
    ...
mrkit.InvalidInputError: N: expected a count of at most 4611686018427387904, got 1180591620717411303424
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .errors import InvalidInputError

__all__ = [
    "real",
    "positive",
    "nonnegative",
    "count",
    "boolean",
    "choice",
    "callable_",
    "array",
    "vector",
    "matrix",
    "optional",
]

_F = NDArray[np.float64]

#: The largest count any entry point accepts (sample counts, grid sizes, degrees of freedom).
MAX_COUNT = 2**62


def _kind(x: Any) -> str:
    """``None``, or the type and a short repr of ``x``, for messages."""
    return "None" if x is None else f"{type(x).__name__} {x!r:.40}"


def _scalar_of(name: str, x: Any) -> Any:
    """Unwrap a 0-d array (or a NumPy scalar) to the object it holds; reject bigger arrays."""
    if isinstance(x, np.ndarray):
        if x.ndim != 0:
            raise InvalidInputError(f"{name}: expected a scalar, got an array of shape {x.shape}")
        x = x[()]
    return x


def real(name: str, x: Any, *, finite: bool = True) -> float:
    """A real scalar as a Python float: int, float, NumPy scalars of any real dtype, 0-d arrays,
    ``fractions.Fraction`` and other ``numbers.Real``. ``finite=False`` lets +-inf through (NaN
    never passes)."""
    x = _scalar_of(name, x)
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name}: expected a real number, got a bool ({x})")
    if isinstance(x, (complex, np.complexfloating)):
        raise TypeError(f"{name}: expected a real number, got the complex number {x}")
    if isinstance(x, numbers.Integral):
        try:
            out = float(int(x))
        except OverflowError:
            raise InvalidInputError(
                f"{name}: expected a finite real number, got an integer too large for float64"
            ) from None
    elif isinstance(x, (numbers.Real, np.floating)):
        out = float(x)
    elif isinstance(x, (str, bytes, bytearray)) or not hasattr(x, "__float__"):
        raise TypeError(f"{name}: expected a real number, got {_kind(x)}")
    else:  # e.g. a SymPy number: anything that converts exactly to float
        try:
            out = float(x)
        except (TypeError, ValueError, OverflowError):
            raise TypeError(f"{name}: expected a real number, got {_kind(x)}") from None
    if math.isnan(out) or (finite and math.isinf(out)):
        raise InvalidInputError(f"{name}: expected a finite real number, got {out}")
    return out


def positive(name: str, x: Any, *, finite: bool = True) -> float:
    """A real number > 0 (``finite=False`` also accepts +inf)."""
    v = real(name, x, finite=finite)
    if not v > 0:
        raise InvalidInputError(f"{name}: expected a positive number, got {v}")
    return v


def nonnegative(name: str, x: Any, *, finite: bool = True) -> float:
    """A real number >= 0 (``finite=False`` also accepts +inf)."""
    v = real(name, x, finite=finite)
    if not v >= 0:
        raise InvalidInputError(f"{name}: expected a non-negative number, got {v}")
    return v


def count(name: str, x: Any, *, minimum: int = 0, maximum: int = MAX_COUNT) -> int:
    """An integer count in ``[minimum, maximum]`` as a Python int: ints, NumPy integers, 0-d
    integer arrays and integral floats (``5.0``). Never OverflowError: out-of-range counts are a
    ValueError."""
    x = _scalar_of(name, x)
    if isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name}: expected an integer, got a bool ({x})")
    if isinstance(x, numbers.Integral):
        v = int(x)
    elif isinstance(x, (float, np.floating)):
        f = float(x)
        if not math.isfinite(f) or f != math.floor(f):
            raise InvalidInputError(f"{name}: expected an integer, got {f}")
        v = int(f)
    else:
        raise TypeError(f"{name}: expected an integer, got {_kind(x)}")
    if v < minimum:
        raise InvalidInputError(f"{name}: expected an integer >= {minimum}, got {v}")
    if v > maximum:
        raise InvalidInputError(f"{name}: expected a count of at most {maximum}, got {v}")
    return v


def boolean(name: str, x: Any) -> bool:
    """A flag: ``True``/``False`` or a NumPy bool."""
    x = _scalar_of(name, x)
    if not isinstance(x, (bool, np.bool_)):
        raise TypeError(f"{name}: expected True or False, got {_kind(x)}")
    return bool(x)


def choice(name: str, x: Any, options: Sequence[str]) -> str:
    """One of the strings ``options``."""
    if not isinstance(x, str):
        raise TypeError(f"{name}: expected one of {list(options)}, got {_kind(x)}")
    if x not in options:
        raise InvalidInputError(f"{name}: expected one of {list(options)}, got {x!r:.40}")
    return x


def callable_(name: str, x: Any) -> Callable[..., Any]:
    """A callable object."""
    if not callable(x):
        raise TypeError(f"{name}: expected a callable, got {type(x).__name__}")
    return x  # type: ignore[no-any-return]


def _check_objects(name: str, a: np.ndarray) -> None:
    """Every entry of an object array is a real number (not None, str, complex, ...)."""
    for idx, v in np.ndenumerate(a):
        if isinstance(v, (bool, np.bool_)) or not isinstance(
            v, (numbers.Real, np.floating, np.integer)
        ):
            what = "None" if v is None else f"{type(v).__name__} {v!r:.30}"
            raise TypeError(f"{name}: expected real numbers, got {what} at index {idx}")


def array(
    name: str, x: Any, shape: Sequence[int | None] | None = None, *, finite: bool = True
) -> _F:
    """A float64 array (C-contiguous). ``shape`` (optional) gives the expected shape with
    ``None`` for any length. ``finite=False`` lets +-inf through (NaN never passes)."""
    if x is None:
        raise TypeError(f"{name}: expected an array of real numbers, got None")
    if isinstance(x, (str, bytes, bytearray)):
        raise TypeError(f"{name}: expected an array of real numbers, got {_kind(x)}")
    try:
        a = np.asarray(x)
    except (ValueError, TypeError) as e:  # ragged nested lists
        raise InvalidInputError(
            f"{name}: expected a rectangular array of real numbers ({e})"
        ) from None
    kind = a.dtype.kind
    if kind == "c":
        raise TypeError(
            f"{name}: expected real numbers, got complex values (pass x.real "
            "explicitly to drop the imaginary part)"
        )
    if kind == "O":
        _check_objects(name, a)
    elif kind not in "biuf":
        raise TypeError(f"{name}: expected real numbers, got an array of dtype {a.dtype}")
    try:
        out = np.asarray(a, dtype=np.float64, order="C")
    except OverflowError:  # object arrays of huge Python ints
        raise InvalidInputError(f"{name}: an entry is too large for float64") from None
    if shape is not None and (
        out.ndim != len(shape) or any(s is not None and s != k for s, k in zip(shape, out.shape))
    ):
        want = (
            "("
            + ", ".join("n" if s is None else str(s) for s in shape)
            + ("," if len(shape) == 1 else "")
            + ")"
        )
        raise InvalidInputError(f"{name}: expected shape {want}, got {out.shape}")
    if out.size and not (np.isfinite(out).all() if finite else not np.isnan(out).any()):
        raise InvalidInputError(
            f"{name}: contains NaN or infinite entries"
            if finite
            else f"{name}: contains NaN entries"
        )
    return out


def vector(name: str, x: Any, n: int | None = None, *, finite: bool = True) -> _F:
    """A 1-D float64 array, of length ``n`` when given."""
    return array(name, x, (n,), finite=finite)


def matrix(name: str, x: Any, shape: tuple[int | None, int | None], *, finite: bool = True) -> _F:
    """A 2-D float64 array of the given shape (``None``: any length)."""
    return array(name, x, shape, finite=finite)


def optional(convert: Callable[..., Any], name: str, x: Any, *args: Any, **kwargs: Any) -> Any:
    """``None`` stays ``None``; anything else goes through ``convert(name, x, ...)``."""
    return None if x is None else convert(name, x, *args, **kwargs)
