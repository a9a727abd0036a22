"""Trajectory tracking for the unicycle / differential drive / car in the canonical form (book
section 13.5, the nonlinear feedback controller).

With the reference ``q_d(t) = (phi_d, x_d, y_d)`` and its inputs ``(v_d, omega_d)``, the error in the
reference frame is ``(phi_e, x_e, y_e) = [[1, 0, 0], [0, cos phi_d, sin phi_d],
[0, -sin phi_d, cos phi_d]] (q - q_d)`` and the controller (eq. 13.31) is

    v     = (v_d - k1 |v_d| (x_e + y_e tan phi_e)) / cos phi_e
    omega = omega_d - (k2 v_d y_e + k3 |v_d| tan phi_e) cos^2 phi_e

with ``k1, k2, k3 > 0``; it is defined for ``|phi_e| < pi/2``. :func:`simulate_tracking` holds
``(v, omega)`` over each step and integrates the unicycle exactly (the odometry integral of
section 13.4, in the core).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _core
from ..errors import InvalidInputError

__all__ = ["TrackingLog", "circle_reference", "simulate_tracking", "tracking_control"]

Array = NDArray[np.float64]


def _wrap(a: Array) -> Array:
    return np.asarray((a + np.pi) % (2 * np.pi) - np.pi)


def tracking_control(
    q: ArrayLike,
    q_d: ArrayLike,
    v_d: float,
    omega_d: float,
    k1: float = 1.0,
    k2: float = 1.0,
    k3: float = 1.0,
) -> tuple[float, float]:
    """``(v, omega)`` of eq. 13.31 for the configuration ``q`` and the reference ``q_d``.

    Examples
    --------
    >>> import mrkit.mobile.tracking as tk
    >>> tk.tracking_control([0.3, 1.0, 2.0], [0.3, 1.0, 2.0], 0.5, 0.1)    # on the reference
    (0.5, 0.1)
    """
    q, q_d = np.asarray(q, float), np.asarray(q_d, float)
    if q.shape != (3,) or q_d.shape != (3,):
        raise InvalidInputError(
            f"q, q_d: expected (3,) configurations (phi, x, y), got {q.shape} and {q_d.shape}"
        )
    if not (np.isfinite(q).all() and np.isfinite(q_d).all() and np.isfinite([v_d, omega_d]).all()):
        raise InvalidInputError("q, q_d, v_d, omega_d: contain NaN or infinite entries")
    if not (k1 > 0 and k2 > 0 and k3 > 0):
        raise InvalidInputError(f"k1, k2, k3: expected > 0, got {k1}, {k2}, {k3}")
    c, s = np.cos(q_d[0]), np.sin(q_d[0])
    d = q - q_d
    phi_e = float(_wrap(d[0]))
    if abs(phi_e) >= np.pi / 2:
        raise InvalidInputError(
            f"q: heading error {phi_e:.3f} rad is outside (-pi/2, pi/2), where the controller is defined"
        )
    x_e, y_e = c * d[1] + s * d[2], -s * d[1] + c * d[2]
    t, ce = np.tan(phi_e), np.cos(phi_e)
    v = (v_d - k1 * abs(v_d) * (x_e + y_e * t)) / ce
    w = omega_d - (k2 * v_d * y_e + k3 * abs(v_d) * t) * ce * ce
    return float(v), float(w)


def circle_reference(radius: float, speed: float, t: ArrayLike) -> tuple[Array, Array, Array]:
    """A circle of ``radius`` about the origin driven counter-clockwise at ``speed`` from (radius, 0)
    heading +y: ``q_d (N, 3)``, ``v_d (N,)``, ``omega_d (N,)``.

    Examples
    --------
    >>> import mrkit.mobile.tracking as tk
    >>> q, v, w = tk.circle_reference(2.0, 1.0, [0.0])
    >>> q.round(6).tolist(), float(w[0])
    ([[1.570796, 2.0, 0.0]], 0.5)
    """
    if not (radius > 0 and np.isfinite(speed)):
        raise InvalidInputError(f"radius: expected > 0, got {radius}")
    t = np.atleast_1d(np.asarray(t, float))
    a = speed / radius * t
    q = np.column_stack([a + np.pi / 2, radius * np.cos(a), radius * np.sin(a)])
    return q, np.full(t.shape, float(speed)), np.full(t.shape, speed / radius)


@dataclass(frozen=True)
class TrackingLog:
    """Times ``(N,)``, configurations ``(N, 3)``, inputs ``(N - 1, 2)`` and errors ``(N, 3)``
    ``(phi_e, x_e, y_e)`` in the reference frame."""

    t: Array
    q: Array
    u: Array
    error: Array


def simulate_tracking(
    q0: ArrayLike,
    t: ArrayLike,
    q_d: ArrayLike,
    v_d: ArrayLike,
    omega_d: ArrayLike,
    k1: float = 1.0,
    k2: float = 1.0,
    k3: float = 1.0,
) -> TrackingLog:
    """Track the sampled reference ``q_d (N, 3)``, ``v_d (N,)``, ``omega_d (N,)`` at times ``t``
    from ``q0`` with :func:`tracking_control`, each input held over its step.

    Examples
    --------
    >>> import numpy as np, mrkit.mobile.tracking as tk
    >>> t = np.arange(0, 20, 0.01)
    >>> qd, vd, wd = tk.circle_reference(2.0, 1.0, t)
    >>> log = tk.simulate_tracking(qd[0] + [0.3, 0.4, -0.2], t, qd, vd, wd, 2.0, 2.0, 2.0)
    >>> bool(np.abs(log.error[-1]).max() < 1e-3)
    True
    """
    t = np.asarray(t, float)
    q_d, v_d, w_d = np.asarray(q_d, float), np.asarray(v_d, float), np.asarray(omega_d, float)
    N = t.size
    if t.ndim != 1 or N < 2 or not np.all(np.diff(t) > 0):
        raise InvalidInputError("t: expected increasing times, at least two")
    if q_d.shape != (N, 3) or v_d.shape != (N,) or w_d.shape != (N,):
        raise InvalidInputError(
            f"q_d, v_d, omega_d: expected ({N}, 3), ({N},), ({N},), got {q_d.shape}, {v_d.shape}, {w_d.shape}"
        )
    q = np.empty((N, 3))
    q[0] = np.asarray(q0, float)
    u = np.empty((N - 1, 2))
    for k in range(N - 1):
        u[k] = tracking_control(q[k], q_d[k], float(v_d[k]), float(w_d[k]), k1, k2, k3)
        dt = t[k + 1] - t[k]
        q[k + 1] = _core.integrate_planar_twist(q[k], [u[k, 1] * dt, u[k, 0] * dt, 0.0])
    c, s = np.cos(q_d[:, 0]), np.sin(q_d[:, 0])
    d = q - q_d
    err = np.column_stack([_wrap(d[:, 0]), c * d[:, 1] + s * d[:, 2], -s * d[:, 1] + c * d[:, 2]])
    return TrackingLog(t, q, u, err)
