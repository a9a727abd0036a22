"""Contact kinematics (book section 12.1): contact wrenches, first-order contact labels, modes.

A contact is a point ``p`` and a unit normal ``n`` pointing *into* the body (body A in the book,
the other body B being fixed unless its twist is given). Planar quantities use the book's
ordering: twists ``(omega_z, v_x, v_y)``, wrenches ``(m_z, f_x, f_y)``; spatial ones are
``(omega, v)`` and ``(m, f)`` as everywhere in mrkit. Contacts are plain arrays: ``points`` and
``normals`` of shape ``(k, 2)`` (planar) or ``(k, 3)`` (spatial), one contact per row.

- The contact wrench of a unit force along ``n`` at ``p`` is ``F = (p x n, n)``; planar
  ``F = (p_x n_y - p_y n_x, n_x, n_y)`` (section 12.1.1).
- Impenetrability (section 12.1.1): ``F^T (V_A - V_B) >= 0``.
- Labels: **B** (breaking) when ``F^T (V_A - V_B) > 0``; otherwise **R** (rolling, the contact
  points have equal velocities ``pdot_A = pdot_B``) or **S** (sliding, ``pdot_A != pdot_B``).
  A twist that violates impenetrability gets the label **P** (penetrating; not one of the book's
  labels: it marks an infeasible twist instead of raising, so twists can be screened in bulk).
- The feasible twists of a body against fixed contacts form the polyhedral cone
  ``{V : F_i^T V >= 0}`` (section 12.1.3); :func:`feasible_twists` returns it in both its
  H-representation and its generators.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from ._lp import cone_generators, rank_and_null, strict_feasible

__all__ = [
    "ContactMode",
    "TwistCone",
    "classify_contact",
    "contact_mode",
    "contact_modes",
    "contact_wrenches",
    "feasible_twists",
    "point_velocity",
    "point_velocity_matrix",
]

_Array = NDArray[np.float64]

# Velocity tolerance of the labels, relative to max(1, |V| max(1, |p|)): a normal velocity
# within it counts as zero (not breaking), a contact-point velocity within it as rolling.
LABEL_TOL = 1e-9
# contact_modes tries up to 3^k label strings; beyond this many contacts that is too many LPs.
MAX_MODE_CONTACTS = 8


def contact_wrenches(points: ArrayLike, directions: ArrayLike) -> _Array:
    """Wrenches of unit forces along ``directions`` at ``points``, one per row (section 12.1.1).

    ``F_i = (p_i x d_i, d_i)``: shape ``(k, 3)`` for planar ``(k, 2)`` input (``(m_z, f_x, f_y)``),
    ``(k, 6)`` for spatial ``(k, 3)`` input (``(m, f)``). The directions are normalised. The
    book's matrix ``F = [F_1 ... F_k]`` is the transpose of the result.

    Examples
    --------
    >>> from mrkit.grasp import contact_wrenches
    >>> contact_wrenches([[1.0, 0.0]], [[0.0, 1.0]])     # upward force at x = 1: m_z = 1
    array([[1., 0., 1.]])
    """
    p, n = _checks.contacts(points, directions)
    return _wrenches(p, n)


def _wrenches(p: _Array, n: _Array) -> _Array:
    if p.shape[1] == 2:
        m = p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0]
        return np.column_stack([m, n])
    return np.hstack([np.cross(p, n), n])


def point_velocity_matrix(point: ArrayLike) -> _Array:
    """The matrix ``J(p)`` with ``pdot = J(p) V`` for a point ``p`` of a body with twist ``V``.

    Planar: ``pdot = (v_x - omega p_y, v_y + omega p_x)``, ``J = [[-p_y, 1, 0], [p_x, 0, 1]]``.
    Spatial: ``pdot = v + omega x p``, ``J = [-[p], I]``. Its transpose maps a force at ``p`` to
    its wrench: ``F = J(p)^T f``.

    Examples
    --------
    >>> from mrkit.grasp import point_velocity_matrix
    >>> point_velocity_matrix([2.0, 0.0]) @ [1.0, 0.0, 0.0]   # unit rotation: (0, 2) at (2, 0)
    array([0., 2.])
    """
    p = _checks.as_float(point, "point")
    if p.shape == (2,):
        return np.array([[-p[1], 1.0, 0.0], [p[0], 0.0, 1.0]])
    if p.shape == (3,):
        hat = np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])
        return np.hstack([-hat, np.eye(3)])
    raise InvalidInputError(
        f"point: expected a planar (2,) or spatial (3,) point, got shape {p.shape}"
    )


def point_velocity(point: ArrayLike, twist: ArrayLike) -> _Array:
    """Velocity ``pdot = J(p) V`` of the body point ``point`` when the body moves with ``twist``.

    Examples
    --------
    >>> from mrkit.grasp import point_velocity
    >>> point_velocity([0.0, 1.0, 0.0], [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])   # omega = z at y = 1
    array([-1.,  0.,  0.])
    """
    J = point_velocity_matrix(point)
    return J @ _checks.twist(twist, J.shape[0])


def _scale(V: _Array, p: _Array) -> float:
    return max(1.0, float(np.max(np.abs(V))) * max(1.0, float(np.max(np.abs(p)))))


def _label(p: _Array, n: _Array, V: _Array, tol: float) -> str:
    J = point_velocity_matrix(p)
    pdot = J @ V
    tol_v = tol * _scale(V, p)
    normal = float(n @ pdot)
    if normal > tol_v:
        return "B"
    if normal < -tol_v:
        return "P"
    return "R" if float(np.max(np.abs(pdot))) <= tol_v else "S"


def classify_contact(
    point: ArrayLike,
    normal: ArrayLike,
    twist: ArrayLike,
    other_twist: ArrayLike | None = None,
    *,
    tol: float = LABEL_TOL,
) -> str:
    """First-order label of one contact: ``'B'``, ``'S'``, ``'R'`` (book section 12.1.1) or ``'P'``.

    ``normal`` points into the body moving with ``twist`` (body A); ``other_twist`` is body B's
    twist (default: fixed). With ``V = V_A - V_B``: ``B`` if ``F^T V > 0``; ``R`` if the contact
    points move together (``J(p) V = 0``); ``S`` if ``F^T V = 0`` but they do not; ``P`` if
    ``F^T V < 0`` (the twist penetrates: infeasible). Comparisons use ``tol`` relative to
    ``max(1, |V| max(1, |p|))``.

    Examples
    --------
    >>> from mrkit.grasp import classify_contact
    >>> p, n = [0.0, 0.0], [0.0, 1.0]                     # body above a table at the origin
    >>> [classify_contact(p, n, V) for V in ([0, 0, 1], [0, 1, 0], [0, 0, 0], [0, 0, -1])]
    ['B', 'S', 'R', 'P']
    """
    p, n = _checks.one_contact(point, normal)
    V = _checks.twist(twist, p.shape[0])
    if other_twist is not None:
        V = V - _checks.twist(other_twist, p.shape[0], "other_twist")
    return _label(p, n, V, tol)


def contact_mode(
    points: ArrayLike, normals: ArrayLike, twist: ArrayLike, *, tol: float = LABEL_TOL
) -> str:
    """The contact mode of ``twist`` against fixed contacts: one label per contact, e.g. ``'SRB'``.

    Examples
    --------
    >>> from mrkit.grasp import contact_mode
    >>> pts, nrm = [[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]]   # block on a table
    >>> contact_mode(pts, nrm, [-1.0, 0.0, 1.0])    # turn cw about the right corner: left lifts
    'BR'
    """
    p, n = _checks.contacts(points, normals)
    V = _checks.twist(twist, p.shape[1])
    return "".join(_label(p[i], n[i], V, tol) for i in range(p.shape[0]))


@dataclass(frozen=True, eq=False)
class TwistCone:
    """The feasible twists ``{V : A V >= 0}`` of a body against fixed contacts (section 12.1.3).

    Attributes
    ----------
    inequalities : ndarray (k, n)
        ``A``: the contact wrenches, one row per contact (H-representation).
    rays : ndarray (r, n)
        Extreme rays of the cone's pointed part (unit length).
    lineality : ndarray (l, n)
        Orthonormal basis of the twists that keep every contact (``A V = 0``, rolling or
        sliding at every contact, both ways). Every feasible twist is
        ``rays^T a + lineality^T b`` with ``a >= 0``.
    """

    inequalities: _Array
    rays: _Array
    lineality: _Array

    @property
    def dim(self) -> int:
        """Dimension of the cone (0 when only the zero twist is feasible: form closure)."""
        gens = np.vstack([self.rays, self.lineality])
        return rank_and_null(gens)[0] if gens.shape[0] else 0

    def contains(self, twist: ArrayLike, tol: float = 1e-9) -> bool:
        """Whether ``A V >= -tol |V|`` (the twist penetrates no contact)."""
        V = _checks.as_float(twist, "twist")
        if V.shape != (self.inequalities.shape[1],):
            raise InvalidInputError(
                f"twist: expected shape ({self.inequalities.shape[1]},), got {V.shape}"
            )
        return bool(np.all(self.inequalities @ V >= -tol * max(1.0, float(np.linalg.norm(V)))))


def feasible_twists(points: ArrayLike, normals: ArrayLike) -> TwistCone:
    """The cone of twists that penetrate no fixed contact, ``{V : F_i^T V >= 0}`` (section 12.1.3).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.grasp import feasible_twists
    >>> cone = feasible_twists([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]])
    >>> cone.dim, cone.rays.shape[0], cone.lineality.shape[0]  # tip about either corner; slide
    (3, 2, 1)
    >>> cone.contains([0.0, 0.0, 1.0]), cone.contains([0.0, 0.0, -1.0])
    (True, False)
    """
    p, n = _checks.contacts(points, normals)
    A = _wrenches(p, n)
    rays, lin = cone_generators(A)
    return TwistCone(A, rays, lin)


@dataclass(frozen=True, eq=False)
class ContactMode:
    """A feasible contact mode (section 12.1.3) and a twist that realises it."""

    mode: str
    twist: _Array


def contact_modes(points: ArrayLike, normals: ArrayLike) -> tuple[ContactMode, ...]:
    """Every contact mode a body against fixed contacts can have, each with a witness twist.

    A label string (one of ``R``, ``S``, ``B`` per contact) is feasible when some twist V has
    ``J(p_i) V = 0`` at the R contacts, ``F_i^T V = 0`` and ``J(p_i) V != 0`` at the S contacts,
    and ``F_i^T V > 0`` at the B contacts. The equalities give a subspace L; the strict
    inequalities are decided by one LP on L (maximise ``t`` with ``F_i^T V >= t``, ``|V| <= 1``);
    ``J(p_i) V != 0`` on a relatively open set in L holds unless ``J(p_i)`` vanishes on all of L.
    At most ``3^k`` label strings are tried (``k <= 8``). ``'R' * k`` (at rest) is always listed.

    Examples
    --------
    >>> from mrkit.grasp import contact_modes
    >>> [m.mode for m in contact_modes([[0.0, 0.0]], [[0.0, 1.0]])]   # one planar contact
    ['R', 'S', 'B']
    """
    p, n = _checks.contacts(points, normals)
    k = p.shape[0]
    if k > MAX_MODE_CONTACTS:
        raise InvalidInputError(
            f"points: contact_modes tries up to 3^k label strings; k = {k} > {MAX_MODE_CONTACTS}"
        )
    F = _wrenches(p, n)
    Js = [point_velocity_matrix(p[i]) for i in range(k)]
    found: list[ContactMode] = []
    for labels in product("RSB", repeat=k):
        eq = [Js[i] if c == "R" else F[i : i + 1] for i, c in enumerate(labels) if c != "B"]
        A_eq = np.vstack(eq) if eq else np.zeros((0, F.shape[1]))
        _, null = rank_and_null(A_eq)
        sliding = [i for i, c in enumerate(labels) if c == "S"]
        if any(np.linalg.norm(Js[i] @ null) <= 1e-9 for i in sliding):
            continue
        strict = F[[i for i, c in enumerate(labels) if c == "B"]]
        V = strict_feasible(strict, null)
        if V is None:
            continue
        if sliding:  # move off the sets J(p_i) V = 0 (measure zero in L) with a generic step
            rng = np.random.default_rng(len(found))
            for _ in range(20):
                W = V + 1e-3 * (null @ rng.standard_normal(null.shape[1]))
                if all(np.linalg.norm(Js[i] @ W) > 1e-9 for i in sliding) and (
                    strict.shape[0] == 0 or np.all(strict @ W > 0)
                ):
                    V = W
                    break
        found.append(ContactMode("".join(labels), V))
    return tuple(found)
