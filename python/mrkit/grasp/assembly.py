"""Quasistatic assemblies of planar bodies under gravity with frictional contacts (section 12.3).

An assembly is a list of :class:`Body` (mass and centre of mass) and of :class:`AssemblyContact`
between a body and another body or the fixed ground. Each contact's normal points *into*
``body`` (away from ``other``); the force ``other`` applies on ``body`` lies in the Coulomb cone
``f = a (n + mu t) + b (n - mu t)``, ``a, b >= 0``, ``t = (-n_y, n_x)``; ``body`` applies the
opposite force on ``other``.

A contact mode gives each contact a label, ``R`` (rolling or at rest), ``S`` (sliding) or ``B``
(breaking), as in section 12.1. It is **consistent** with quasistatic equilibrium when

1. *kinematics*: some twists of the bodies realise it (the relative velocity at R contacts is
   zero, at S contacts tangential with the stated sign, at B contacts separating); and
2. *forces*: contact forces balance gravity (and the given external wrenches) on every body,
   with zero force at B contacts, any force in the cone at R contacts, and at an S contact a
   force on the cone edge that opposes the sliding (``n - mu t`` when ``body`` slides along
   ``+t`` relative to ``other``).

Both are linear programs (HiGHS); the assembly *stands* when the mode with every contact R and
every body at rest is consistent. When no mode is consistent the assembly cannot move
quasistatically: it accelerates (falls), which is a question for dynamics.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from itertools import product

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from ._lp import linprog, rank_and_null, strict_feasible
from .contacts import point_velocity_matrix

__all__ = ["Assembly", "AssemblyContact", "AssemblyMode", "Body"]

_Array = NDArray[np.float64]
# consistent_modes tries 3^k label strings (times 2^s sliding senses): beyond this, too many LPs
MAX_CONTACTS = 7


@dataclass(frozen=True, eq=False)
class Body:
    """A rigid planar body: ``mass`` (kg, >= 0) and centre of mass ``com`` (2,)."""

    mass: float
    com: ArrayLike
    name: str = ""


@dataclass(frozen=True, eq=False)
class AssemblyContact:
    """A point contact on ``body`` (index) with ``other`` (index, or None for the ground).

    ``normal`` points into ``body``; ``mu >= 0`` is the friction coefficient.
    """

    body: int
    other: int | None
    point: ArrayLike
    normal: ArrayLike
    mu: float = 0.0


@dataclass(frozen=True, eq=False)
class AssemblyMode:
    """A consistent contact mode: labels, sliding senses, witness twists and contact forces.

    Attributes
    ----------
    mode : str
        One label per contact, e.g. ``'RRSB'``.
    sliding : tuple of int
        ``+1`` / ``-1`` where ``body`` slides along ``+t`` / ``-t`` relative to ``other``,
        0 elsewhere.
    twists : ndarray (b, 3)
        Body twists ``(omega, v_x, v_y)`` that realise the mode (zero for the assembly at rest).
    forces : ndarray (c, 2)
        Force on ``body`` at each contact (``other`` feels the opposite).
    """

    mode: str
    sliding: tuple[int, ...]
    twists: _Array
    forces: _Array = field(repr=False)


class Assembly:
    """Planar bodies in frictional contact under gravity (book section 12.3).

    Parameters
    ----------
    bodies : sequence of Body
    contacts : sequence of AssemblyContact
    gravity : (2,) array_like
        Acceleration of gravity, default ``(0, -9.81)``.
    external : mapping of body index to (3,) wrench, optional
        Further wrenches ``(m_z, f_x, f_y)`` (in the common frame) on bodies, e.g. a finger's.

    Examples
    --------
    >>> from mrkit.grasp import Assembly, AssemblyContact, Body
    >>> # two unit blocks stacked on a table, the top one shifted right by 0.3
    >>> blocks = [Body(1.0, [0.5, 0.5]), Body(1.0, [0.8, 1.5])]
    >>> up = [0.0, 1.0]
    >>> contacts = [AssemblyContact(0, None, [0.0, 0.0], up, 0.5),
    ...             AssemblyContact(0, None, [1.0, 0.0], up, 0.5),
    ...             AssemblyContact(1, 0, [0.3, 1.0], up, 0.5),
    ...             AssemblyContact(1, 0, [1.0, 1.0], up, 0.5)]
    >>> stack = Assembly(blocks, contacts)
    >>> bool(stack.stands())
    True
    >>> [m.mode for m in stack.consistent_modes()]
    ['RRRR']
    >>> shifted = Assembly([blocks[0], Body(1.0, [1.2, 1.5])],
    ...                    contacts[:2] + [AssemblyContact(1, 0, [0.7, 1.0], up, 0.5),
    ...                                    AssemblyContact(1, 0, [1.0, 1.0], up, 0.5)])
    >>> bool(shifted.stands()), shifted.consistent_modes()      # overhangs: it falls
    (False, ())
    """

    def __init__(
        self,
        bodies: Sequence[Body],
        contacts: Sequence[AssemblyContact],
        gravity: ArrayLike = (0.0, -9.81),
        external: Mapping[int, ArrayLike] | None = None,
    ) -> None:
        if len(bodies) < 1:
            raise InvalidInputError("bodies: expected at least one Body")
        if len(contacts) < 1:
            raise InvalidInputError("contacts: expected at least one AssemblyContact")
        self.bodies = tuple(bodies)
        self.contacts = tuple(contacts)
        b, c = len(bodies), len(contacts)
        self._mass = np.array(
            [_checks.as_float(x.mass, f"bodies[{i}].mass") for i, x in enumerate(bodies)]
        )
        if np.any(self._mass < 0):
            raise InvalidInputError(f"bodies[{int(np.argmax(self._mass < 0))}].mass: expected >= 0")
        self._com = np.array([_vec2(x.com, f"bodies[{i}].com") for i, x in enumerate(bodies)])
        g = _vec2(gravity, "gravity")
        self._p = np.zeros((c, 2))
        self._n = np.zeros((c, 2))
        self._mu = np.zeros(c)
        for i, ct in enumerate(contacts):
            if not (0 <= ct.body < b) or (ct.other is not None and not (0 <= ct.other < b)):
                raise InvalidInputError(
                    f"contacts[{i}]: body and other must be indices below {b} (other may be None)"
                )
            if ct.other == ct.body:
                raise InvalidInputError(f"contacts[{i}]: a body cannot touch itself")
            self._p[i] = _vec2(ct.point, f"contacts[{i}].point")
            n = _vec2(ct.normal, f"contacts[{i}].normal")
            if np.linalg.norm(n) <= _checks.ZERO_NORMAL:
                raise InvalidInputError(
                    f"contacts[{i}].normal: is zero (a contact normal needs a direction)"
                )
            self._n[i] = n / np.linalg.norm(n)
            self._mu[i] = _checks.friction(ct.mu, 1, f"contacts[{i}].mu")[0]
        # wrench of each body's weight plus external wrenches: (b, 3)
        self._load = np.array(
            [point_velocity_matrix(self._com[i]).T @ (self._mass[i] * g) for i in range(b)]
        )
        for key, w in (external or {}).items():
            if not (0 <= int(key) < b):
                raise InvalidInputError(f"external: body index {key} out of range (0..{b - 1})")
            wv = _checks.as_float(w, f"external[{key}]")
            if wv.shape != (3,):
                raise InvalidInputError(
                    f"external[{key}]: expected a planar wrench (m_z, f_x, f_y), got {wv.shape}"
                )
            self._load[int(key)] += wv

    # -- the two LPs -------------------------------------------------------------------------

    def _rel(self, i: int) -> _Array:
        """(2, 3b): the relative velocity of contact i's point on ``body`` w.r.t. ``other``."""
        b = len(self.bodies)
        J = point_velocity_matrix(self._p[i])
        out = np.zeros((2, 3 * b))
        ct = self.contacts[i]
        out[:, 3 * ct.body : 3 * ct.body + 3] += J
        if ct.other is not None:
            out[:, 3 * ct.other : 3 * ct.other + 3] -= J
        return out

    def _tangent(self, i: int) -> _Array:
        return np.array([-self._n[i, 1], self._n[i, 0]])

    def _kinematics(self, labels: str, sliding: Sequence[int]) -> _Array | None:
        eq, strict = [], []
        for i, c in enumerate(labels):
            D = self._rel(i)
            if c == "R":
                eq.append(D)
            elif c == "S":
                eq.append(self._n[i] @ D)
                strict.append(sliding[i] * (self._tangent(i) @ D))
            else:
                strict.append(self._n[i] @ D)
        nv = 3 * len(self.bodies)
        A_eq = np.vstack(eq) if eq else np.zeros((0, nv))
        A_st = np.vstack(strict) if strict else np.zeros((0, nv))
        _, null = rank_and_null(A_eq)
        V = strict_feasible(A_st, null)
        return None if V is None else V.reshape(-1, 3)

    def _forces(self, labels: str, sliding: Sequence[int]) -> _Array | None:
        cols, owner = [], []
        for i, c in enumerate(labels):
            n, t, mu = self._n[i], self._tangent(i), self._mu[i]
            edges = {"R": [n + mu * t, n - mu * t], "S": [n - sliding[i] * mu * t], "B": []}[c]
            for e in edges:
                cols.append(e)
                owner.append(i)
        b = len(self.bodies)
        A = np.zeros((3 * b, len(cols)))
        for j, (e, i) in enumerate(zip(cols, owner)):
            w = point_velocity_matrix(self._p[i]).T @ e
            ct = self.contacts[i]
            A[3 * ct.body : 3 * ct.body + 3, j] += w
            if ct.other is not None:
                A[3 * ct.other : 3 * ct.other + 3, j] -= w
        rhs = -self._load.reshape(-1)
        if not cols:
            return np.zeros((len(labels), 2)) if np.allclose(rhs, 0.0) else None
        lp = linprog(c=np.zeros(len(cols)), A_eq=A, b_eq=rhs, bounds=[(0.0, None)] * len(cols))
        if lp.status != 0:
            return None
        forces = np.zeros((len(labels), 2))
        for j, (e, i) in enumerate(zip(cols, owner)):
            forces[i] += lp.x[j] * e
        return forces

    # -- public API --------------------------------------------------------------------------

    def mode(self, labels: str) -> AssemblyMode | None:
        """The mode ``labels`` (e.g. ``'RRSB'``) if consistent, else None.

        An ``S`` label is tried with both sliding senses; the first consistent one is returned.
        """
        if len(labels) != len(self.contacts) or set(labels) - set("RSB"):
            raise InvalidInputError(
                f"labels: expected {len(self.contacts)} of R, S, B, got {labels!r}"
            )
        slide_at = [i for i, c in enumerate(labels) if c == "S"]
        for signs in product((1, -1), repeat=len(slide_at)):
            sliding = [0] * len(labels)
            for i, s in zip(slide_at, signs):
                sliding[i] = s
            twists = self._kinematics(labels, sliding)
            if twists is None:
                continue
            forces = self._forces(labels, sliding)
            if forces is not None:
                return AssemblyMode(labels, tuple(sliding), twists, forces)
        return None

    def stands(self) -> AssemblyMode | None:
        """The mode with every contact R and the bodies at rest, if consistent (else None)."""
        labels = "R" * len(self.contacts)
        forces = self._forces(labels, [0] * len(labels))
        if forces is None:
            return None
        return AssemblyMode(labels, (0,) * len(labels), np.zeros((len(self.bodies), 3)), forces)

    def consistent_modes(self) -> tuple[AssemblyMode, ...]:
        """Every consistent contact mode (tries the ``3^k`` label strings, ``k <= 7``)."""
        k = len(self.contacts)
        if k > MAX_CONTACTS:
            raise InvalidInputError(
                f"contacts: consistent_modes tries 3^k label strings; k = {k} > {MAX_CONTACTS}"
            )
        found = []
        for labels in product("RSB", repeat=k):
            m = self.mode("".join(labels))
            if m is not None:
                found.append(m)
        return tuple(found)


def _vec2(x: ArrayLike, name: str) -> _Array:
    v = _checks.as_float(x, name)
    if v.shape != (2,):
        raise InvalidInputError(f"{name}: expected a planar (2,) vector, got shape {v.shape}")
    return v
