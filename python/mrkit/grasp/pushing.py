"""The motion cone of a planar pusher (book section 12.3; Mason 1986, Lynch and Mason 1996).

A slider rests on a table; a point pusher touches it at ``p`` with normal ``n`` (into the
slider) and friction ``mu``. Quasistatically the pusher's force ``f`` (in its friction cone)
balances the support friction, and the slider's twist is normal to the *limit surface* at the
wrench ``w = J(p)^T f = (p x f, f)``. With the ellipsoidal approximation of the limit surface
(Lee and Cutkosky 1991; Lynch et al. 1992), with the centre of friction at the origin,

    V  ∝  H w,   H = diag(1 / c^2, 1, 1)          (twists (omega, v_x, v_y), wrenches (m, f_x, f_y))

where ``c = m_max / f_max`` is the ratio of the largest support friction moment to the largest
support friction force (``2 R / 3`` for a disc of radius R under uniform pressure, about
``0.3826 a`` for an ``a x a`` square). The **motion cone** is the set of slider twists when the
pusher sticks: ``cone{H J^T (n + mu t), H J^T (n - mu t)}``; the matching contact-point
velocities ``J(p) V`` form a cone of pusher velocities. A pusher velocity inside it sticks and
the slider's twist is the combination reproducing it; outside it the pusher slides and the
slider moves along the nearer edge of the cone, with the normal velocity of the pusher.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from .contacts import point_velocity_matrix

__all__ = ["MotionCone", "PushResult", "motion_cone", "push"]

_Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class MotionCone:
    """The two edges of a planar pusher's motion cone.

    Attributes
    ----------
    forces : ndarray (2, 2)
        Pusher force edges ``n + mu t`` and ``n - mu t`` (``t = (-n_y, n_x)``).
    wrenches : ndarray (2, 3)
        Their wrenches on the slider ``(m_z, f_x, f_y)``.
    twists : ndarray (2, 3)
        Slider twists ``H w`` of the edges (the motion cone's generators).
    velocities : ndarray (2, 2)
        Contact-point velocities ``J(p) H w`` of the edges: pusher velocities that stick.
    """

    forces: _Array
    wrenches: _Array
    twists: _Array
    velocities: _Array


@dataclass(frozen=True, eq=False)
class PushResult:
    """The slider's motion under a pusher velocity.

    ``mode`` is ``'sticking'``, ``'sliding'`` or ``'breaking'`` (the pusher moves away; twist 0);
    ``twist`` the slider's twist; ``force`` the direction of the pusher's force (unit normal
    component; zero when breaking).
    """

    mode: str
    twist: _Array
    force: _Array


def motion_cone(point: ArrayLike, normal: ArrayLike, mu: float, c: float) -> MotionCone:
    """The motion cone of a point pusher at ``point`` with ``normal`` (into the slider).

    Examples
    --------
    >>> from mrkit.grasp import motion_cone
    >>> mc = motion_cone([-1.0, 0.0], [1.0, 0.0], mu=0.3, c=0.5)   # push the left side at the COM
    >>> mc.twists.round(3)               # rotations of opposite signs, both moving forward (+x)
    array([[-1.2,  1. ,  0.3],
           [ 1.2,  1. , -0.3]])
    """
    p, n = _checks.one_contact(point, normal)
    if p.shape != (2,):
        raise InvalidInputError(f"point: expected a planar (2,) point, got shape {p.shape}")
    m = float(_checks.friction(mu, 1)[0])
    cc = _checks.positive(c, "c")
    t = np.array([-n[1], n[0]])
    F = np.array([n + m * t, n - m * t])
    J = point_velocity_matrix(p)
    W = F @ J
    Vs = W * np.array([1.0 / cc**2, 1.0, 1.0])
    return MotionCone(F, W, Vs, Vs @ J.T)


def push(
    point: ArrayLike, normal: ArrayLike, mu: float, c: float, pusher_velocity: ArrayLike
) -> PushResult:
    """The slider's twist when the pusher at ``point`` moves with ``pusher_velocity`` (2,).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.grasp import push
    >>> r = push([-1.0, 0.0], [1.0, 0.0], mu=0.3, c=0.5, pusher_velocity=[1.0, 0.0])
    >>> r.mode, r.twist                  # pushing through the centre: straight translation
    ('sticking', array([0., 1., 0.]))
    >>> push([-1.0, 0.0], [1.0, 0.0], 0.3, 0.5, [1.0, 2.0]).mode
    'sliding'
    """
    mc = motion_cone(point, normal, mu, c)
    v = _checks.as_float(pusher_velocity, "pusher_velocity")
    if v.shape != (2,):
        raise InvalidInputError(f"pusher_velocity: expected (2,), got shape {v.shape}")
    n = mc.forces.mean(axis=0)  # the unit normal (the edges are n +- mu t)
    if float(n @ v) <= 0.0:
        return PushResult("breaking", np.zeros(3), np.zeros(2))
    U = mc.velocities  # (2, 2) rows u+, u-
    scale = max(1.0, float(np.abs(U).max())) * max(1.0, float(np.abs(v).max()))
    det = U[0, 0] * U[1, 1] - U[0, 1] * U[1, 0]
    if abs(det) > 1e-12 * scale**2:  # sticking iff v = a u+ + b u- with a, b >= 0
        ab = np.linalg.solve(U.T, v)
        if np.all(ab >= -1e-12):
            f = ab @ mc.forces
            return PushResult("sticking", ab @ mc.twists, f / float(f @ n))
    elif abs(U[0, 0] * v[1] - U[0, 1] * v[0]) <= 1e-12 * scale**2:  # mu = 0: one ray
        s = float(n @ v) / float(n @ U[0])
        return PushResult("sticking", s * mc.twists[0], mc.forces[0].copy())
    # sliding: the slider follows the edge on v's side, at the pusher's normal velocity
    t = np.array([-n[1], n[0]])
    ratio = lambda w: float(t @ w) / float(n @ w)
    j = 0 if ratio(v) > ratio(U[0]) else 1
    un = float(n @ U[j])
    if un <= 0.0:  # pragma: no cover - the limit-surface model keeps it positive for mu c ok
        raise InvalidInputError(
            "pusher_velocity: the motion cone edge does not advance along the normal"
        )
    s = float(n @ v) / un
    return PushResult("sliding", s * mc.twists[j], mc.forces[j].copy())
