"""Hostile replacements of one argument, built from its valid base value.

``KINDS`` names every replacement; ``make(kind, base)`` builds it (or returns ``SKIP`` when the
kind does not apply to that base value). ``EQUIVALENT`` kinds hold the same numbers as the base
value in another container or memory layout (a list, Fortran order, a strided, big-endian,
read-only or unaligned view): a call with them must give the base call's result.
"""

from __future__ import annotations

from typing import Any

import numpy as np

SKIP = object()


def _is_num(x: Any) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(
        x, (bool, np.bool_)
    )


def _is_arr(x: Any) -> bool:
    return isinstance(x, np.ndarray) and x.dtype.kind in "biuf" and x.ndim >= 1


def _unaligned(a: np.ndarray) -> np.ndarray:
    buf = np.empty(a.nbytes + 1, dtype=np.uint8)
    out = np.frombuffer(buf.data, dtype=a.dtype, count=a.size, offset=1).reshape(a.shape)
    out[...] = a
    return out


def _strided(a: np.ndarray) -> np.ndarray:
    big = np.zeros(a.shape + (2,))
    big[..., 0] = a
    return big[..., 0]


def _fill(a: np.ndarray, v: float) -> np.ndarray:
    return np.full(a.shape, v)


def _one(a: np.ndarray, v: float) -> np.ndarray:
    out = a.astype(np.float64, copy=True)
    out.flat[out.size // 2] = v
    return out


# kind -> builder(base) for arrays, scalars and anything else
_ARRAY = {
    "nan": lambda a: _one(a, np.nan),
    "inf": lambda a: _one(a, np.inf),
    "-inf": lambda a: _one(a, -np.inf),
    "big": lambda a: _fill(a, 1e308),
    "-big": lambda a: _fill(a, -1e308),
    "large": lambda a: _fill(a, 1e140),
    "subnormal": lambda a: _fill(a, 5e-324),
    "zeros": lambda a: np.zeros(a.shape),
    "negative": lambda a: -np.abs(a.astype(float)) - 1.0,
    "complex": lambda a: a + 1j,
    "complex0": lambda a: a.astype(complex),
    "float32": lambda a: a.astype(np.float32),
    "int": lambda a: np.round(a).astype(np.int64),
    "bool": lambda a: a != 0,
    "object_none": lambda a: np.array([None] * a.size, dtype=object).reshape(a.shape),
    "list_none": lambda a: [None] * len(a),
    "strings": lambda a: np.full(a.shape, "1.5"),
    "empty": lambda a: np.empty((0,) + a.shape[1:]),
    "empty1d": lambda a: np.empty(0),
    "scalar": lambda a: np.array(1.0),
    "short": lambda a: a[..., :-1] if a.shape[-1] > 1 else np.ones(a.shape[:-1] + (2,)),
    "long": lambda a: np.concatenate([a, a[..., :1]], axis=-1),
    "extra_axis": lambda a: np.stack([a, a, a]),
    "trailing_axis": lambda a: a[..., None],
    "ragged": lambda a: [[1.0, 2.0], [3.0]],
    # equivalent views and containers
    "list": lambda a: a.tolist(),
    "fortran": lambda a: np.asfortranarray(a),
    "strided": _strided,
    "bigendian": lambda a: a.astype(a.dtype.newbyteorder(">")),
    "readonly": lambda a: _readonly(a),
    "unaligned": _unaligned,
}

_SCALAR = {
    "nan": lambda x: float("nan"),
    "inf": lambda x: float("inf"),
    "-inf": lambda x: float("-inf"),
    "big": lambda x: 1e308,
    "-big": lambda x: -1e308,
    "large": lambda x: 1e140,
    "subnormal": lambda x: 5e-324,
    "zeros": lambda x: 0 if isinstance(x, (int, np.integer)) else 0.0,
    "negative": lambda x: -abs(x) - 1,
    "complex": lambda x: complex(x, 1.0),
    "complex0": lambda x: complex(x, 0.0),
    "float32": lambda x: np.float32(x),
    "bool": lambda x: True,
    "huge_int": lambda x: 2**64,
    "-huge_int": lambda x: -(2**64),
    "vast_int": lambda x: 10**400,
    "fraction": lambda x: x + 0.5,
    "array1": lambda x: np.array([x]),
    "array2": lambda x: np.array([x, x]),
    # equivalent
    "0d": lambda x: np.array(x),
    "numpy": lambda x: np.float64(x) if isinstance(x, float) else np.int64(x),
}

_ANY = {
    "none": lambda x: None,
    "str": lambda x: "abc",
    "bytes": lambda x: b"1",
    "dict": lambda x: {"a": 1},
    "object": lambda x: object(),
    "number": lambda x: 1.5,
    "vector": lambda x: np.ones(3),
    "callable": lambda x: lambda *a, **k: None,
}

EQUIVALENT = frozenset(
    {"list", "fortran", "strided", "bigendian", "readonly", "unaligned", "0d", "numpy"}
)

KINDS: tuple[str, ...] = tuple(dict.fromkeys([*_ANY, *_ARRAY, *_SCALAR]))


def _readonly(a: np.ndarray) -> np.ndarray:
    out = a.copy()
    out.flags.writeable = False
    return out


def make(kind: str, base: Any) -> Any:
    """The hostile value ``kind`` built from the valid ``base`` (``SKIP`` if it does not apply)."""
    if kind in _ANY:
        v = _ANY[kind](base)
        if kind == "number" and _is_num(base):
            return SKIP
        if kind == "str" and isinstance(base, str):
            return SKIP
        if kind == "callable" and callable(base):
            return SKIP
        return v
    if _is_arr(base) and kind in _ARRAY:
        if kind in ("list_none", "ragged") and base.ndim != (1 if kind == "list_none" else 2):
            return SKIP
        return _ARRAY[kind](base)
    if _is_num(base) and kind in _SCALAR:
        if kind == "fraction" and not isinstance(base, (int, np.integer)):
            return SKIP
        return _SCALAR[kind](base)
    return SKIP


def max_abs(x: Any, depth: int = 0) -> float:
    """The largest |entry| over the numbers in x (nan if any NaN, inf if any inf), 0 when none."""
    if depth > 4:
        return 0.0
    if isinstance(x, (bool, np.bool_)):
        return 0.0
    if isinstance(x, (int, float, np.integer, np.floating)):
        try:
            return abs(float(x))
        except OverflowError:
            return float("inf")
    if isinstance(x, np.ndarray) and x.dtype.kind in "iuf" and x.size:
        a = np.abs(x.astype(float))
        return float("nan") if np.isnan(a).any() else float(a.max())
    if isinstance(x, (list, tuple)):
        vals = [max_abs(v, depth + 1) for v in x]
        return max(vals, key=lambda v: (np.isnan(v), v)) if vals else 0.0
    return 0.0
