"""Coulomb friction cones and their wrench cones (book section 12.2.1).

A contact with normal ``n`` (into the body) and friction coefficient ``mu`` can push with any
force ``f`` in the cone ``|f_t| <= mu f_n`` (``f_n = f . n``, ``f_t`` the tangential part).

- **Planar**: the cone is exactly the two edges ``n + mu t`` and ``n - mu t`` with
  ``t = (-n_y, n_x)`` (``n`` turned by +90 degrees); ``cone_edges`` does not apply.
- **Spatial**: the circular cone is replaced by a pyramid with ``edges`` edges
  ``n + mu_e (cos a_j t_1 + sin a_j t_2)``, ``a_j = 2 pi j / edges``. ``kind="inner"`` (default)
  takes ``mu_e = mu``: the pyramid is inscribed, so a grasp that closes with it closes with the
  real cone (conservative). ``kind="outer"`` takes ``mu_e = mu / cos(pi / edges)``: the pyramid's
  faces touch the cone, so a grasp that fails with it fails with the real cone. The angular gap
  to the exact cone (:func:`cone_angle_gap`) is ``atan(mu) - atan(mu cos(pi/edges))`` (inner)
  or ``atan(mu / cos(pi/edges)) - atan(mu)`` (outer), both ``O(mu pi^2 / (2 edges^2))``.
- **Exact cone**: deciding closure with the circular cone is a second-order cone program.
  SciPy has no SOCP solver and mrkit keeps no other, so it is not offered; the inner and outer
  pyramids bracket it (inner closes => exact closes => outer closes) and their gap shrinks as
  ``1 / edges^2``.

Edges are scaled to unit normal component (``f . n = 1``), so coefficients on them add up to the
total normal force. With ``mu = 0`` a contact has the single edge ``n`` (frictionless).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from .contacts import _wrenches

__all__ = ["cone_angle_gap", "friction_cone", "primitive_wrenches", "tangent_basis"]

_Array = NDArray[np.float64]
_KINDS = ("inner", "outer")


def tangent_basis(normal: ArrayLike) -> _Array:
    """Tangent directions of a contact: planar ``(1, 2)`` ``[t]``, spatial ``(2, 3)`` ``[t1, t2]``.

    Planar ``t`` is ``n`` turned by +90 degrees; spatial ``(t1, t2, n)`` is right-handed.

    Examples
    --------
    >>> from mrkit.grasp import tangent_basis
    >>> tangent_basis([0.0, 1.0])
    array([[-1.,  0.]])
    """
    n = _checks.as_float(normal, "normal")
    if n.shape not in ((2,), (3,)) or np.linalg.norm(n) <= _checks.ZERO_NORMAL:
        raise InvalidInputError(f"normal: expected a nonzero (2,) or (3,) vector, got {n.tolist()}")
    n = n / np.linalg.norm(n)
    if n.shape == (2,):
        return np.array([[-n[1], n[0]]])
    a = np.eye(3)[int(np.argmin(np.abs(n)))]
    t1 = np.cross(a, n)
    t1 /= np.linalg.norm(t1)
    return np.array([t1, np.cross(n, t1)])


def _edges_count(edges: int) -> int:
    if isinstance(edges, bool) or not isinstance(edges, (int, np.integer)):
        raise TypeError(f"cone_edges: expected an integer, got {type(edges).__name__}")
    if edges < 3:
        raise InvalidInputError(
            f"cone_edges: a spatial friction pyramid needs at least 3 edges, got {edges}"
        )
    return int(edges)


def friction_cone(normal: ArrayLike, mu: float, edges: int = 8, kind: str = "inner") -> _Array:
    """Edges of a friction cone, one per row, each with unit normal component.

    Planar normals give the exact two edges ``[n + mu t, n - mu t]``; spatial normals a pyramid of
    ``edges`` edges, inscribed (``kind="inner"``) or circumscribed (``"outer"``). ``mu = 0`` gives
    the single edge ``[n]``.

    Examples
    --------
    >>> from mrkit.grasp import friction_cone
    >>> friction_cone([0.0, 1.0], 0.5)
    array([[-0.5,  1. ],
           [ 0.5,  1. ]])
    >>> friction_cone([0.0, 0.0, 1.0], 1.0, edges=4).shape
    (4, 3)
    """
    if kind not in _KINDS:
        raise InvalidInputError(f"kind: expected 'inner' or 'outer', got {kind!r}")
    T = tangent_basis(normal)
    n = _checks.as_float(normal, "normal")
    n = n / np.linalg.norm(n)
    m = float(_checks.friction(mu, 1)[0])
    if m == 0.0:
        return n[None, :].copy()
    if n.shape == (2,):
        return np.array([n + m * T[0], n - m * T[0]])
    k = _edges_count(edges)
    if kind == "outer":
        m /= np.cos(np.pi / k)
    a = 2.0 * np.pi * np.arange(k) / k
    return n[None, :] + m * (np.cos(a)[:, None] * T[0] + np.sin(a)[:, None] * T[1])


def primitive_wrenches(
    points: ArrayLike,
    normals: ArrayLike,
    mu: ArrayLike = 0.0,
    cone_edges: int = 8,
    kind: str = "inner",
) -> tuple[_Array, NDArray[np.intp]]:
    """The wrenches of every friction-cone edge at every contact (section 12.2.1).

    Their nonnegative combinations are the composite wrench cone of the grasp. Returns
    ``(wrenches, owner)``: ``wrenches`` (m, 3) or (m, 6) one per row, and ``owner`` (m,) the
    contact index of each row.

    Examples
    --------
    >>> from mrkit.grasp import primitive_wrenches
    >>> W, owner = primitive_wrenches([[1.0, 0.0]], [[-1.0, 0.0]], mu=0.5)
    >>> W, owner
    (array([[-0.5, -1. , -0.5],
           [ 0.5, -1. ,  0.5]]), array([0, 0]))
    """
    p, n = _checks.contacts(points, normals)
    P, E, owner = edge_rows(p, n, _checks.friction(mu, p.shape[0]), cone_edges, kind)
    return _wrenches(P, E), owner


def edge_rows(
    p: _Array, n: _Array, mus: _Array, cone_edges: int, kind: str
) -> tuple[_Array, _Array, NDArray[np.intp]]:
    """Checked contacts to ``(points, edges, owner)``: one row per friction-cone edge."""
    if p.shape[1] == 3 and np.any(mus > 0):
        _edges_count(cone_edges)
    cones = [friction_cone(n[i], float(mus[i]), cone_edges, kind) for i in range(p.shape[0])]
    counts = [E.shape[0] for E in cones]
    owner = np.repeat(np.arange(p.shape[0], dtype=np.intp), counts)
    return p[owner], np.vstack(cones), owner


def cone_angle_gap(mu: float, edges: int, kind: str = "inner") -> float:
    """Largest angle (rad) between the exact friction cone's boundary and the pyramid's.

    Inner: ``atan(mu) - atan(mu cos(pi/edges))`` (at the middle of each face); outer:
    ``atan(mu / cos(pi/edges)) - atan(mu)`` (along each edge).

    Examples
    --------
    >>> from mrkit.grasp import cone_angle_gap
    >>> round(cone_angle_gap(0.5, 8), 6), round(cone_angle_gap(0.5, 64), 6)
    (0.030909, 0.000482)
    """
    if kind not in _KINDS:
        raise InvalidInputError(f"kind: expected 'inner' or 'outer', got {kind!r}")
    m = float(_checks.friction(mu, 1)[0])
    c = np.cos(np.pi / _edges_count(edges))
    if kind == "inner":
        return float(np.arctan(m) - np.arctan(m * c))
    return float(np.arctan(m / c) - np.arctan(m))
