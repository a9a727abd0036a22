"""Planar graphical methods: moment labels and rotation centres (book sections 12.1.6, 12.2.2).

A planar force ``d`` acting at ``p`` has the moment ``m(r) = (p - r) x d`` about a point ``r``
(2-D cross product), positive for counter-clockwise. For a set of forces, a point ``r`` is
labelled

- ``'+'`` if every force has ``m(r) >= 0`` (and one ``> 0``): the points left of every line of
  force;
- ``'-'`` if every force has ``m(r) <= 0`` (and one ``< 0``): right of every line of force;
- ``'±'`` if every force has ``m(r) = 0`` (``r`` lies on every line of force);
- ``''`` (no label) otherwise.

**Rotation centres (section 12.1.6).** A planar twist ``(omega, v)`` with ``omega != 0`` is a
rotation about ``r = (-v_y, v_x) / omega``, and the velocity of ``p`` is then ``omega z x (p - r)``;
the contact with normal ``n`` at ``p`` allows it iff ``omega m(r) >= 0`` for the force ``n`` at
``p``. So the labels of the contact *normals* are the book's labels of rotation centres: ``'+'``
points are centres of feasible counter-clockwise rotations, ``'-'`` of clockwise ones, ``'±'``
of both, and unlabelled points of none. **Moment labelling (section 12.2.2).** For the edges of
friction cones, the labels represent the composite wrench cone: a wrench lies in it iff its
moment is ``>= 0`` about every ``'+'`` point and ``<= 0`` about every ``'-'`` point; the grasp is
in force closure iff no point is labelled (and not all lines of force meet in one point).

The ``'+'`` and ``'-'`` regions are convex: intersections of the half-planes left (right) of
each line of force. :func:`labelled_regions` returns them as polygons clipped to a box.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks

__all__ = ["labelled_regions", "moment_labels", "moments_about", "rotation_centers"]

_Array = NDArray[np.float64]

# Moments within this (relative to max(1, |p - r|)) count as zero: the point is on the line.
LINE_TOL = 1e-9


def _planar(points: ArrayLike, directions: ArrayLike) -> tuple[_Array, _Array]:
    p, d = _checks.contacts(points, directions)
    if p.shape[1] != 2:
        raise InvalidInputError(f"points: moment labels are planar, expected (k, 2), got {p.shape}")
    return p, d


def moments_about(points: ArrayLike, directions: ArrayLike, query: ArrayLike) -> _Array:
    """Moments ``(p_i - r_j) x d_i`` of unit forces about query points: shape (q, k).

    Examples
    --------
    >>> from mrkit.grasp import moments_about
    >>> moments_about([[0.0, 0.0]], [[0.0, 1.0]], [[-1.0, 0.0], [1.0, 0.0]])   # upward force
    array([[ 1.],
           [-1.]])
    """
    p, d = _planar(points, directions)
    r = _checks.as_float(query, "query")
    if r.ndim != 2 or r.shape[1] != 2:
        raise InvalidInputError(f"query: expected (q, 2) points, got shape {r.shape}")
    diff = p[None, :, :] - r[:, None, :]
    return np.asarray(diff[..., 0] * d[None, :, 1] - diff[..., 1] * d[None, :, 0])


def moment_labels(
    points: ArrayLike, directions: ArrayLike, query: ArrayLike, *, tol: float = LINE_TOL
) -> list[str]:
    """The label ``'+'``, ``'-'``, ``'±'`` or ``''`` of each query point (q, 2).

    Examples
    --------
    >>> from mrkit.grasp import moment_labels
    >>> # a block on a table: upward normals at (-1, 0) and (1, 0)
    >>> moment_labels([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]],
    ...               [[-2.0, 0.0], [0.0, 0.0], [2.0, 0.0], [-1.0, 0.0]])
    ['+', '', '-', '+']
    """
    M = moments_about(points, directions, query)
    r = _checks.as_float(query, "query")
    p, _ = _planar(points, directions)
    dist = np.linalg.norm(p[None, :, :] - r[:, None, :], axis=2)
    t = tol * np.maximum(1.0, dist)
    pos, neg = M > t, M < -t
    out = []
    for i in range(M.shape[0]):
        if not pos[i].any() and not neg[i].any():
            out.append("±")
        elif not neg[i].any():
            out.append("+")
        elif not pos[i].any():
            out.append("-")
        else:
            out.append("")
    return out


def _clip(poly: _Array, a: _Array, b: float) -> _Array:
    """Sutherland-Hodgman: the part of polygon ``poly`` (m, 2) with ``a . x <= b``."""
    if poly.shape[0] == 0:
        return poly
    out = []
    s = poly @ a - b
    for i in range(poly.shape[0]):
        j = (i + 1) % poly.shape[0]
        if s[i] <= 0:
            out.append(poly[i])
        if (s[i] < 0 < s[j]) or (s[j] < 0 < s[i]):
            out.append(poly[i] + (poly[j] - poly[i]) * (s[i] / (s[i] - s[j])))
    return np.array(out) if out else np.zeros((0, 2))


def labelled_regions(
    points: ArrayLike, directions: ArrayLike, bounds: ArrayLike
) -> dict[str, _Array]:
    """The ``'+'`` and ``'-'`` regions as convex polygons (m, 2) clipped to ``bounds``.

    ``bounds`` is ``(x_min, y_min, x_max, y_max)``. A region with no area inside the box is an
    empty (0, 2) array. Point ``r`` is in the closed ``'+'`` region iff
    ``(d_y, -d_x) . r <= p x d`` for every force, i.e. ``m(r) >= 0``.

    Examples
    --------
    >>> from mrkit.grasp import labelled_regions
    >>> reg = labelled_regions([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]], (-3, -3, 3, 3))
    >>> reg["+"].min(axis=0), reg["+"].max(axis=0)        # x <= -1: left of both normals
    (array([-3., -3.]), array([-1.,  3.]))
    """
    p, d = _planar(points, directions)
    box = _checks.as_float(bounds, "bounds")
    if box.shape != (4,) or not (box[0] < box[2] and box[1] < box[3]):
        raise InvalidInputError(
            f"bounds: expected (x_min, y_min, x_max, y_max) with min < max, got {box}"
        )
    x0, y0, x1, y1 = box
    square = np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])
    A = np.column_stack([d[:, 1], -d[:, 0]])
    b = p[:, 0] * d[:, 1] - p[:, 1] * d[:, 0]
    regions = {}
    for label, s in (("+", 1.0), ("-", -1.0)):
        poly = square
        for i in range(p.shape[0]):
            poly = _clip(poly, s * A[i], s * b[i])
        area = 0.0
        if poly.shape[0] >= 3:
            x, y = poly[:, 0], poly[:, 1]
            area = 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))
        regions[label] = poly if area > 1e-12 * (x1 - x0) * (y1 - y0) else np.zeros((0, 2))
    return regions


def rotation_centers(points: ArrayLike, normals: ArrayLike, bounds: ArrayLike) -> dict[str, _Array]:
    """Regions of feasible rotation centres of a body against fixed contacts (section 12.1.6).

    ``'+'``: centres of counter-clockwise rotations that penetrate no contact; ``'-'``: of
    clockwise ones. The labels of the contact normals (see the module docstring).

    Examples
    --------
    >>> from mrkit.grasp import rotation_centers
    >>> pts = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]       # form closure: none
    >>> reg = rotation_centers(pts, [[0, 1], [-1, 0], [0, -1], [1, 0]], (-5, -5, 5, 5))
    >>> reg["+"].shape, reg["-"].shape
    ((0, 2), (0, 2))
    """
    return labelled_regions(points, normals, bounds)
