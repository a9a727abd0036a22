"""Smoothing a planned path (book sections 10.7-10.8): random shortcutting (in Rust), then a
time-optimal time scaling (chapter 9) along a spline that is re-checked for collisions, and a
small trajectory optimisation that minimises effort subject to clearance constraints (SciPy's
SLSQP), warm-started from the sampled path.

Examples
--------
>>> import numpy as np
>>> from mrkit.planning import PointWorld, rrt_connect, shortcut, path_length
>>> world = PointWorld([[0, 1], [0, 1]], boxes=[([0.45, 0.0], [0.55, 0.8])])
>>> r = rrt_connect(world, [0.1, 0.1], [0.9, 0.1], iterations=5000, budget=None, seed=3)
>>> s = shortcut(world, r.path, attempts=300, seed=0)
>>> bool(path_length(s) <= path_length(r.path)), s[0].tolist(), s[-1].tolist()
(True, [0.1, 0.1], [0.9, 0.1])
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from .. import trajectory as _tr
from ..errors import InvalidInputError
from .sampling import _native

__all__ = [
    "shortcut",
    "path_length",
    "resample",
    "collision_free",
    "smooth_path",
    "time_optimal",
    "optimize_effort",
    "OptimizedPath",
]

_F = NDArray[np.float64]


def _path(path: ArrayLike) -> _F:
    p = _args.array("path", path)
    if p.ndim != 2 or len(p) < 1:
        raise InvalidInputError(f"path: expected (k, n) waypoints, got shape {p.shape}")
    return p


def path_length(path: ArrayLike) -> float:
    """Sum of the Euclidean lengths of the path's segments."""
    p = _path(path)
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def shortcut(
    checker: Any,
    path: ArrayLike,
    attempts: int = 200,
    seed: int = 0,
    resolution: float | None = None,
) -> _F:
    """Random shortcutting: ``attempts`` times, two random points along the path (by arc
    length); when the straight segment between them is free, the stretch between them is cut
    out. Never longer than the input; keeps the ends. ``resolution``: step of a Python
    checker's segment checks (default 1/100 of the path's length)."""
    p = _path(path)
    if resolution is None:
        resolution = max(path_length(p), 1e-12) / 100
    return np.asarray(
        _core.shortcut(
            _native(checker),
            p,
            _args.count("attempts", attempts),
            _args.count("seed", seed),
            _args.positive("resolution", resolution),
        )
    )


def resample(path: ArrayLike, count: int) -> _F:
    """``count`` points evenly spaced by arc length along the polyline (ends included)."""
    p = _path(path)
    count = _args.count("count", count, minimum=2)
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    if s[-1] == 0:
        return np.repeat(p[:1], count, axis=0)
    t = np.linspace(0, s[-1], count)
    return np.stack([np.interp(t, s, p[:, j]) for j in range(p.shape[1])], axis=1)


def collision_free(checker: Any, path: ArrayLike, step: float) -> bool:
    """Whether every point of the polyline, sampled every ``step`` (and at the waypoints), is
    free: one batched ``in_collision`` call."""
    p = _path(path)
    step = _args.positive("step", step)
    pts = [p[:1]]
    for a, b in itertools.pairwise(p):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        pts.append(a + np.linspace(0, 1, k + 1)[1:, None] * (b - a))
    q = np.concatenate(pts)
    return not bool(np.any(checker.in_collision(q)))


def _knots(p: _F) -> _F:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])
    return s / s[-1]


def _stop_at_corners(p: _F) -> _tr.JointPath:
    """The polyline itself, each segment with ``3u^2 - 2u^3`` in its arc parameter: C1, at rest
    at every waypoint, exactly on the checked segments."""
    k = _knots(p)
    h = np.diff(k)
    d = np.diff(p, axis=0)
    c = np.zeros((len(d), p.shape[1], 4))
    c[:, :, 0] = p[:-1]
    c[:, :, 2] = 3 * d / h[:, None] ** 2
    c[:, :, 3] = -2 * d / h[:, None] ** 3
    return _tr.JointPath(_core.PiecewisePolynomial(k, c))


def smooth_path(
    checker: Any, path: ArrayLike, step: float | None = None, rounds: int = 6
) -> _tr.JointPath:
    """A C2 cubic spline through the waypoints (knots by arc length, at rest at both ends),
    checked every ``step`` along it; where it collides, the polyline segments are split at
    their midpoints and the spline refitted (up to ``rounds`` times). If it still collides, the
    polyline itself at rest at every corner (always free where the polyline is)."""
    p = _path(path)
    if len(p) < 2:
        raise InvalidInputError("path: expected at least 2 waypoints")
    keep = np.concatenate([[True], np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-12])
    p = p[keep]
    if len(p) < 2:
        raise InvalidInputError("path: the path does not move")
    step = path_length(p) / 400 if step is None else _args.positive("step", step)
    for _ in range(_args.count("rounds", rounds)):
        jp = _tr.JointPath.through(p, _knots(p))
        s = np.linspace(0, 1, max(2, int(np.ceil(path_length(p) / step)) * 2))
        q = jp.evaluate(s, 0)[:, 0]
        hit = np.asarray(checker.in_collision(q), dtype=bool)
        if not hit.any():
            return jp
        k = _knots(p)
        bad = np.unique(np.clip(np.searchsorted(k, s[hit]) - 1, 0, len(p) - 2))
        mids = 0.5 * (p[bad] + p[bad + 1])
        p = np.insert(p, bad + 1, mids, axis=0)
    return _stop_at_corners(p)


def time_optimal(
    chain: Any,
    checker: Any,
    path: ArrayLike,
    tau_max: ArrayLike,
    *,
    vel_max: ArrayLike | None = None,
    acc_max: ArrayLike | None = None,
    g: ArrayLike = (0.0, 0.0, -9.81),
    step: float | None = None,
) -> tuple[Any, _tr.JointPath]:
    """The time-optimal motion (section 9.4) of ``chain`` along :func:`smooth_path` of a planned
    (preferably shortcut) path: ``(TimeOptimalResult, JointPath)``."""
    jp = smooth_path(checker, path, step)
    r = _tr.time_optimal(chain, jp, tau_max=tau_max, vel_max=vel_max, acc_max=acc_max, g=g)
    return r, jp


@dataclass
class OptimizedPath:
    """``path``: (K, n) knots at equal times over ``duration``; ``effort`` and
    ``initial_effort``: the objective after and before; ``success``: SLSQP converged and the
    result is free at every knot and midpoint with the required clearance."""

    path: _F
    duration: float
    effort: float
    initial_effort: float
    success: bool
    message: str


def _clearance(checker: Any, pts: _F) -> _F:
    """Distances at each row: batched when the checker takes (N, n), else one call per row
    (a result with a ``distance`` attribute, as :class:`CollisionChecker` returns, or None
    for nothing to measure: infinitely far)."""
    try:
        d = np.asarray(checker.distance(pts), dtype=float)
        if d.shape == (len(pts),):
            return d
    except (TypeError, ValueError):
        pass
    out = []
    for q in pts:
        r = checker.distance(q)
        out.append(np.inf if r is None else float(getattr(r, "distance", r)))
    return np.array(out)


def optimize_effort(
    checker: Any,
    path: ArrayLike,
    duration: float = 1.0,
    knots: int = 16,
    clearance: float = 0.0,
    chain: Any = None,
    g: ArrayLike = (0.0, 0.0, -9.81),
    max_iterations: int = 100,
) -> OptimizedPath:
    """Minimise effort along a path from ``path[0]`` to ``path[-1]`` in time ``duration``
    (book section 10.7): knots ``q_0 .. q_{K-1}`` at equal times ``dt``, at rest at both ends,
    velocities and accelerations by central differences; the effort is
    ``sum_k |tau_k|^2 dt`` with ``tau_k`` from ``chain.rnea`` (joint torques) or, without a
    chain, ``sum_k |qdd_k|^2 dt``. Constraints: ``checker.distance(q) >= clearance`` at every
    knot and at the midpoints between them. Warm start: the path resampled by arc length."""
    if not hasattr(checker, "distance"):
        raise TypeError("checker: optimize_effort needs a checker with distance(q)")
    from scipy.optimize import minimize

    K = _args.count("knots", knots, minimum=3)
    T = _args.positive("duration", duration)
    c = _args.nonnegative("clearance", clearance)
    q0 = resample(path, K)
    n = q0.shape[1]
    a, b = q0[0].copy(), q0[-1].copy()
    dt = T / (K - 1)

    def full(x: _F) -> _F:
        return np.vstack([a, x.reshape(K - 2, n), b])

    def effort(x: _F) -> float:
        q = full(x)
        qe = np.vstack([q[:1], q, q[-1:]])  # at rest at both ends
        v = (qe[2:] - qe[:-2]) / (2 * dt)
        acc = (qe[2:] - 2 * qe[1:-1] + qe[:-2]) / dt**2
        if chain is None:
            return float(np.sum(acc**2) * dt)
        tau = chain.rnea(q, v, acc, g=g)
        return float(np.sum(np.asarray(tau) ** 2) * dt)

    def clear(x: _F) -> _F:
        q = full(x)
        pts = np.vstack([q[1:-1], 0.5 * (q[1:] + q[:-1])])
        return _clearance(checker, pts) - c

    x0 = q0[1:-1].ravel()
    e0 = effort(x0)
    res = minimize(
        effort,
        x0,
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": clear}],
        options={"maxiter": _args.count("max_iterations", max_iterations), "ftol": 1e-9},
    )
    x = res.x if np.all(clear(res.x) >= -1e-9) else x0
    ok = bool(res.success) and bool(np.all(clear(res.x) >= -1e-9))
    return OptimizedPath(full(x), T, effort(x), e0, ok, str(res.message))
