"""Input checks shared by :mod:`mrkit.grasp`: shapes, finiteness, unit normals, friction values.

Every check raises ``ValueError`` (``TypeError`` for non-numeric input) whose message starts
with the user's argument name, as everywhere in mrkit.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError

_Array = NDArray[np.float64]

# A normal shorter than this (relative to 1) has no direction: the contact is rejected.
ZERO_NORMAL = 1e-12


def as_float(x: ArrayLike, name: str) -> _Array:
    """``x`` as a float64 array, with a ``TypeError`` naming ``name`` for non-numeric input."""
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise TypeError(f"{name}: expected numbers, got {type(x).__name__} ({exc})") from None
    if not np.all(np.isfinite(a)):
        bad = tuple(int(i) for i in np.argwhere(~np.isfinite(a))[0])
        raise InvalidInputError(f"{name}: entry {bad if len(bad) != 1 else bad[0]} is not finite")
    return a


def contacts(
    points: ArrayLike, normals: ArrayLike, names: tuple[str, str] = ("points", "normals")
) -> tuple[_Array, _Array]:
    """Check ``(k, 2)`` or ``(k, 3)`` points and normals; return them with unit normals."""
    pname, nname = names
    p = as_float(points, pname)
    n = as_float(normals, nname)
    if p.ndim != 2 or p.shape[1] not in (2, 3) or p.shape[0] < 1:
        raise InvalidInputError(
            f"{pname}: expected (k, 2) planar or (k, 3) spatial contact points with k >= 1, "
            f"got shape {p.shape}"
        )
    if n.shape != p.shape:
        raise InvalidInputError(f"{nname}: expected shape {p.shape} like {pname}, got {n.shape}")
    lengths = np.linalg.norm(n, axis=1)
    zero = np.flatnonzero(lengths <= ZERO_NORMAL)
    if zero.size:
        raise InvalidInputError(
            f"{nname}: row {int(zero[0])} is zero (a contact normal needs a direction)"
        )
    return p, n / lengths[:, None]


def one_contact(point: ArrayLike, normal: ArrayLike) -> tuple[_Array, _Array]:
    """One contact: a (2,) or (3,) ``point`` and a nonzero ``normal`` of the same shape."""
    p = as_float(point, "point")
    n = as_float(normal, "normal")
    if p.shape not in ((2,), (3,)):
        raise InvalidInputError(
            f"point: expected a planar (2,) or spatial (3,) point, got shape {p.shape}"
        )
    if n.shape != p.shape:
        raise InvalidInputError(f"normal: expected shape {p.shape} like point, got {n.shape}")
    length = float(np.linalg.norm(n))
    if length <= ZERO_NORMAL:
        raise InvalidInputError("normal: is zero (a contact normal needs a direction)")
    return p, n / length


def friction(mu: ArrayLike, k: int, name: str = "mu") -> _Array:
    """Friction coefficients: a scalar or one per contact, each >= 0; returned with shape (k,)."""
    m = as_float(mu, name)
    if m.ndim == 0:
        m = np.full(k, float(m))
    elif m.shape != (k,):
        raise InvalidInputError(
            f"{name}: expected a number or one per contact, shape ({k},), got {m.shape}"
        )
    if np.any(m < 0):
        raise InvalidInputError(
            f"{name}: friction coefficients must be >= 0, got {float(m[m < 0][0])}"
        )
    return m


def twist(V: ArrayLike, dim: int, name: str = "twist") -> _Array:
    """A planar (3,) or spatial (6,) twist matching the contacts' dimension ``dim``."""
    n = 3 if dim == 2 else 6
    v = as_float(V, name)
    if v.shape != (n,):
        kind = "planar (omega_z, v_x, v_y)" if dim == 2 else "spatial (omega, v)"
        raise InvalidInputError(f"{name}: expected a {kind} twist of shape ({n},), got {v.shape}")
    return v


def positive(x: float, name: str) -> float:
    """A finite number > 0."""
    v = float(as_float(x, name))
    if not v > 0:
        raise InvalidInputError(f"{name}: expected a number > 0, got {v}")
    return v
