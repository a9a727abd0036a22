"""Nonholonomic bases in the canonical form and Lie brackets of vector fields (book section 13.3).

The unicycle, the differential drive and the car share the canonical simplified model (eq. 13.18)
``qdot = g1(q) v + g2(q) omega`` with ``q = (phi, x, y)``, ``g1 = (0, cos phi, sin phi)``,
``g2 = (1, 0, 0)``; they differ in the admissible ``(v, omega)`` (for the car
``|omega| <= |v| / r_min``). The Lie bracket (eq. 13.20) is
``[f, g](q) = (dg/dq) f(q) - (df/dq) g(q)``; ``[g1, g2] = (0, sin phi, -cos phi)``, the sideways
direction that makes the canonical model small-time locally controllable.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..errors import InvalidInputError

__all__ = [
    "canonical_lie_bracket",
    "canonical_velocity",
    "car_to_canonical",
    "diff_drive_to_canonical",
    "lie_bracket",
    "lie_bracket_symbolic",
]

Array = NDArray[np.float64]


def canonical_velocity(q: ArrayLike, u: ArrayLike) -> Array:
    """``qdot = G(q) u`` of the canonical model for ``u = (v, omega)``; batched over leading axes.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> mob.canonical_velocity([np.pi / 2, 0, 0], [2.0, 0.5]).round(12).tolist()
    [0.5, 0.0, 2.0]
    """
    q = np.asarray(q, dtype=float)
    u = np.asarray(u, dtype=float)
    if q.shape[-1:] != (3,) or u.shape[-1:] != (2,):
        raise InvalidInputError(
            f"q, u: expected (..., 3) and (..., 2), got {q.shape} and {u.shape}"
        )
    if not (np.isfinite(q).all() and np.isfinite(u).all()):
        raise InvalidInputError("q, u: contain NaN or infinite entries")
    phi, v, w = q[..., 0], u[..., 0], u[..., 1]
    return np.stack(np.broadcast_arrays(w, v * np.cos(phi), v * np.sin(phi)), axis=-1)


def diff_drive_to_canonical(
    radius: float, d: float, u_l: ArrayLike, u_r: ArrayLike
) -> tuple[Array, Array]:
    """``(v, omega) = (r (u_L + u_R) / 2, r (u_R - u_L) / (2 d))`` for wheel speeds u_L, u_R.

    Examples
    --------
    >>> import mrkit.mobile as mob
    >>> [float(a) for a in mob.diff_drive_to_canonical(0.1, 0.25, 1.0, 3.0)]
    [0.2, 0.4]
    """
    if not (radius > 0 and d > 0):
        raise InvalidInputError(f"radius, d: expected > 0, got {radius}, {d}")
    ul, ur = np.asarray(u_l, dtype=float), np.asarray(u_r, dtype=float)
    return 0.5 * radius * (ul + ur), 0.5 * radius * (ur - ul) / d


def car_to_canonical(wheelbase: float, v: ArrayLike, steer: ArrayLike) -> tuple[Array, Array]:
    """``(v, omega) = (v, v tan(psi) / l)`` for rear-axle speed v and steering angle psi.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> [round(float(a), 12) for a in mob.car_to_canonical(2.0, 1.0, np.pi / 4)]
    [1.0, 0.5]
    """
    if not wheelbase > 0:
        raise InvalidInputError(f"wheelbase: expected > 0, got {wheelbase}")
    v = np.asarray(v, dtype=float)
    return v, v * np.tan(np.asarray(steer, dtype=float)) / wheelbase


def canonical_lie_bracket(q: ArrayLike) -> Array:
    """``[g1, g2](q)`` of the canonical model, computed numerically in the core.

    Examples
    --------
    >>> import mrkit.mobile.nonholonomic as nh
    >>> nh.canonical_lie_bracket([0.0, 0, 0]).round(8).tolist()
    [0.0, 0.0, -1.0]
    """
    return _core.canonical_lie_bracket(q)


def lie_bracket(
    f: Callable[[Array], ArrayLike], g: Callable[[Array], ArrayLike], q: ArrayLike, h: float = 1e-6
) -> Array:
    """``[f, g](q) = (dg/dq) f(q) - (df/dq) g(q)`` by central differences along f(q) and g(q).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile as mob
    >>> g1 = lambda q: np.array([0.0, np.cos(q[0]), np.sin(q[0])])
    >>> g2 = lambda q: np.array([1.0, 0.0, 0.0])
    >>> mob.lie_bracket(g1, g2, [np.pi / 2, 0, 0]).round(8).tolist()
    [0.0, 1.0, 0.0]
    """
    q = np.asarray(q, dtype=float)
    if not np.isfinite(q).all():
        raise InvalidInputError("q: contains NaN or infinite entries")
    if not h > 0:
        raise InvalidInputError(f"h: expected > 0, got {h}")

    def along(field: Callable[[Array], ArrayLike], w: Array) -> Array:
        diff = np.asarray(field(q + h * w), float) - np.asarray(field(q - h * w), float)
        return np.asarray(diff / (2 * h), dtype=float)

    fq, gq = np.asarray(f(q), float), np.asarray(g(q), float)
    return along(g, fq) - along(f, gq)


def lie_bracket_symbolic(f: Sequence[Any], g: Sequence[Any], q: Sequence[Any]) -> Any:
    """The Lie bracket of SymPy vector fields ``f(q)``, ``g(q)`` (sequences of expressions in the
    symbols ``q``), simplified: a SymPy column matrix.

    Examples
    --------
    >>> import sympy as sp, mrkit.mobile as mob
    >>> phi, x, y = sp.symbols("phi x y")
    >>> mob.lie_bracket_symbolic([0, sp.cos(phi), sp.sin(phi)], [1, 0, 0], [phi, x, y]).T
    Matrix([[0, sin(phi), -cos(phi)]])
    """
    import sympy as sp

    F, G, Q = sp.Matrix(f), sp.Matrix(g), sp.Matrix(q)
    return sp.simplify(G.jacobian(Q) * F - F.jacobian(Q) * G)
