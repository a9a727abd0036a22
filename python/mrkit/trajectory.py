"""Trajectory generation (book chapter 9): time scalings, paths, via points and time-optimal
time scaling.

A *time scaling* ``s(t)`` maps ``[0, T]`` onto ``[0, 1]``; a *path* maps ``s`` to a
configuration. Every time scaling here is a piecewise polynomial evaluated in Rust; evaluating
outside ``[0, T]`` clamps to the rest states (``s = 0`` before, ``s = 1`` after, derivatives
zero). Invalid requests (negative durations, a trapezoid whose cruise velocity cannot be reached)
raise ``ValueError``.

Twists follow the book: ``(omega, v)``; ``V_b`` with ``[V_b] = X^-1 Xdot`` and ``V_s`` with
``[V_s] = Xdot X^-1``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core
from .errors import InvalidInputError

__all__ = [
    "PiecewisePolynomial",
    "TimeScaling",
    "cubic",
    "quintic",
    "trapezoidal",
    "s_curve",
    "polynomial",
    "piecewise",
    "JointSamples",
    "PoseSamples",
    "joint_trajectory",
    "screw_trajectory",
    "cartesian_trajectory",
    "ViaPointTrajectory",
    "via_points",
    "JointPath",
    "MotionCone",
    "motion_cone",
    "TimeOptimalProblem",
    "TimeOptimalResult",
    "time_optimal",
]

Array = NDArray[np.float64]
PiecewisePolynomial = _core.PiecewisePolynomial


# --------------------------------------------------------------------------- time scalings


class TimeScaling:
    """A time scaling ``s(t)`` (a one-component piecewise polynomial).

    Calling it returns ``s(t)``; :meth:`evaluate` returns ``(s, sdot, sddot, ...)`` stacked on the
    last axis. Outside ``[start, end]`` the scaling holds its end value with zero derivatives.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> s = tr.cubic(2.0)
    >>> float(s(1.0)), float(s(5.0))
    (0.5, 1.0)
    >>> s.evaluate(1.0).round(6).tolist()   # s, sdot, sddot at the middle
    [0.5, 0.75, 0.0]
    """

    def __init__(self, pp: Any) -> None:
        if not isinstance(pp, _core.PiecewisePolynomial):
            raise TypeError(f"pp: expected a PiecewisePolynomial, got {type(pp).__name__}")
        if pp.dim != 1:
            raise InvalidInputError(f"a time scaling has one component, got {pp.dim}")
        self._pp = pp

    @property
    def duration(self) -> float:
        """The end time T (start time 0 for the standard scalings)."""
        return float(self._pp.end)

    @property
    def start(self) -> float:
        return float(self._pp.start)

    @property
    def end(self) -> float:
        return float(self._pp.end)

    @property
    def breaks(self) -> Array:
        """Times where the polynomial pieces join."""
        return np.asarray(self._pp.breaks)

    @property
    def coefficients(self) -> Array:
        """(K, ncoef) local coefficients: on piece k, ``s = sum_j c[k, j] (t - t_k)^j``."""
        return np.asarray(self._pp.coefficients)[:, 0, :]

    @property
    def polynomial(self) -> Any:
        """The underlying :class:`PiecewisePolynomial`."""
        return self._pp

    def evaluate(self, t: ArrayLike, order: int = 2) -> Array:
        """Derivatives ``0..order`` at t, shape ``(*t.shape, order + 1)``."""
        return np.asarray(
            self._pp.evaluate(_args.array("t", t, finite=False), _args.count("order", order))
        )[..., 0]

    def __call__(self, t: ArrayLike) -> Array:
        return self.evaluate(t, 0)[..., 0]

    def sdot(self, t: ArrayLike) -> Array:
        return self.evaluate(t, 1)[..., 1]

    def sddot(self, t: ArrayLike) -> Array:
        return self.evaluate(t, 2)[..., 2]

    def jerk(self, t: ArrayLike) -> Array:
        return self.evaluate(t, 3)[..., 3]

    def __repr__(self) -> str:
        return f"TimeScaling(pieces={len(self.breaks) - 1}, T={self.end:g})"


def cubic(T: float) -> TimeScaling:
    """Cubic time scaling ``s = 3 (t/T)^2 - 2 (t/T)^3`` (book eq. 9.9, rest to rest).

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> tr.cubic(2.0).coefficients.round(12).tolist()
    [[0.0, 0.0, 0.75, -0.25]]
    """
    return _built("T", _core.scaling_cubic, _args.positive("T", T))


def quintic(T: float) -> TimeScaling:
    """Quintic time scaling ``s = 10 (t/T)^3 - 15 (t/T)^4 + 6 (t/T)^5`` (eq. 9.14): zero velocity
    and acceleration at both ends.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> float(tr.quintic(1.0).sddot(0.0))
    0.0
    """
    return _built("T", _core.scaling_quintic, _args.positive("T", T))


def trapezoidal(
    v_max: float | None = None, a_max: float | None = None, T: float | None = None
) -> TimeScaling:
    """Trapezoidal time scaling (section 9.2.2.2) from exactly two of ``v_max``, ``a_max``, ``T``.

    - ``v_max, a_max``: ``T = (a + v^2)/(v a)``; requires ``v^2/a <= 1`` (else the cruise speed is
      never reached);
    - ``v_max, T``: ``a = v^2/(vT - 1)``; requires ``1 < vT <= 2``;
    - ``a_max, T``: ``v = (aT - sqrt(a^2 T^2 - 4a))/2``; requires ``a T^2 >= 4``.

    Raises ``mrkit.InfeasibleError`` (a ``ValueError``) when the combination is infeasible.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> round(tr.trapezoidal(v_max=0.5, a_max=1.0).duration, 12)
    2.5
    >>> tr.trapezoidal(v_max=2.0, a_max=1.0)
    Traceback (most recent call last):
    ...
    mrkit.InfeasibleError: v_max, a_max: the cruise velocity cannot be reached: v²/a = 4 > 1 (the book's condition v²/a ≤ 1); the fastest profile with this acceleration is a triangle peaking at √a = 1
    """
    args = (
        _args.optional(_args.positive, "v_max", v_max),
        _args.optional(_args.positive, "a_max", a_max),
        _args.optional(_args.positive, "T", T),
    )
    try:
        return _built("v_max, a_max, T", _core.scaling_trapezoidal, *args)
    except ValueError as e:  # the core names one limit; the condition involves the pair given
        given = ", ".join(k for k, v in zip(("v_max", "a_max", "T"), args) if v is not None)
        msg = str(e)
        if msg.startswith(given):
            raise
        raise type(e)(f"{given}: {msg.split(': ', 1)[-1]}") from None


def s_curve(v_max: float, a_max: float, j_max: float) -> TimeScaling:
    """Seven-segment jerk-limited (S-curve) time scaling from ``s = 0`` to ``1`` with
    ``|sdot| <= v_max``, ``|sddot| <= a_max`` and ``|jerk| <= j_max`` (section 9.2.2.3). Limits
    that the distance does not allow to reach are lowered (peak acceleration ``sqrt(v j)``, or
    the largest cruise velocity that fits).

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> s = tr.s_curve(1.0, 2.0, 10.0)
    >>> len(s.breaks) - 1, round(float(s(s.duration)), 12)
    (7, 1.0)
    """
    return _built(
        "v_max, a_max, j_max",
        _core.scaling_s_curve,
        _args.positive("v_max", v_max),
        _args.positive("a_max", a_max),
        _args.positive("j_max", j_max),
    )


def polynomial(t0: float, t1: float, start: ArrayLike, end: ArrayLike) -> TimeScaling:
    """The polynomial on ``[t0, t1]`` matching ``start = (s, sdot, sddot, ...)`` at t0 and
    ``end`` at t1 (degree ``len(start) + len(end) - 1``), e.g. the quintic of exercise 9.2.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> q = tr.polynomial(1.0, 2.0, [0.5, 0.75, 0.0], [1.0, 0.0, 0.0])
    >>> round(float(q(1.5)), 12)
    0.8671875
    """
    a = _args.array("start", start).reshape(-1, 1)
    b = _args.array("end", end).reshape(-1, 1)
    if a.shape[0] == 0 or b.shape[0] == 0:
        raise InvalidInputError(
            f"start, end: expected at least one value each, got {a.shape[0]} and {b.shape[0]}"
        )
    t0, t1 = _args.real("t0", t0), _args.real("t1", t1)
    if not t1 > t0:
        raise InvalidInputError(f"t0, t1: expected t0 < t1, got t0 = {t0}, t1 = {t1}")
    return TimeScaling(
        _renamed(
            {"boundary conditions": "start, end"},
            _polynomial_from,
            "t0, t1, start, end",
            _core.hermite_polynomial,
            t0,
            t1,
            a,
            b,
        )
    )


def _polynomial_from(names: str, make: Callable[..., Any], *args: Any) -> Any:
    """A piecewise polynomial from the core. The core checks the polynomial it builds
    (``breaks``, ``coefs``); such an error from checked arguments means their combination
    overflows or underflows float64, and is reported with the user's argument names."""
    try:
        return make(*args)
    except ValueError as e:
        msg = str(e)
        if msg.startswith(("breaks:", "coefs:", "coefficients:")):
            raise InvalidInputError(
                f"{names}: these values give polynomials that float64 cannot represent ({msg})"
            ) from None
        raise


def _built(names: str, make: Callable[..., Any], *args: Any) -> TimeScaling:
    """A time scaling from the core (:func:`_polynomial_from`)."""
    return TimeScaling(_polynomial_from(names, make, *args))


def piecewise(*scalings: TimeScaling) -> TimeScaling:
    """Join time scalings end to end (each must start when the previous ends), e.g. the cubic
    that switches to a quintic at t = 1 in exercise 9.2.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> c = tr.polynomial(0.0, 1.0, [0.0, 0.0], [0.5, 0.75])
    >>> q = tr.polynomial(1.0, 2.0, [0.5, 0.75, 0.0], [1.0, 0.0, 0.0])
    >>> s = tr.piecewise(c, q)
    >>> s.breaks.tolist()
    [0.0, 1.0, 2.0]
    """
    if not scalings:
        raise InvalidInputError("scalings: expected at least one time scaling")
    for k, s in enumerate(scalings):
        _scaling(f"scalings[{k}]", s)
    return TimeScaling(_core.PiecewisePolynomial.concatenate([s._pp for s in scalings]))


def _scaling(name: str, s: Any) -> TimeScaling:
    if not isinstance(s, TimeScaling):
        raise TypeError(
            f"{name}: expected a mrkit.trajectory.TimeScaling (e.g. cubic(T)), "
            f"got {type(s).__name__}"
        )
    return s


# --------------------------------------------------------------------------- paths


@dataclass(frozen=True)
class JointSamples:
    """Joint positions, velocities and accelerations at the sample times, each ``(N, n)``."""

    t: Array
    theta: Array
    dtheta: Array
    ddtheta: Array


@dataclass(frozen=True)
class PoseSamples:
    """Poses ``(N, 4, 4)`` with body/space twists and their time derivatives ``(N, 6)``."""

    t: Array
    poses: Array
    twists_body: Array
    twists_space: Array
    accels_body: Array
    accels_space: Array


def _scaling_samples(scaling: TimeScaling, t: ArrayLike) -> tuple[Array, Array]:
    tt = np.atleast_1d(_args.array("t", t, finite=False))
    if tt.ndim != 1:
        raise InvalidInputError(
            f"t: expected a scalar or a 1-D array of times, got shape {tt.shape}"
        )
    return tt, _scaling("scaling", scaling).evaluate(tt, 2)


def joint_trajectory(
    theta_start: ArrayLike, theta_end: ArrayLike, scaling: TimeScaling, t: ArrayLike
) -> JointSamples:
    """Straight line in joint space ``theta(s) = theta_start + s (theta_end - theta_start)``
    (eq. 9.1) under a time scaling, sampled at times t.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> r = tr.joint_trajectory([0, 0], [1, 2], tr.cubic(1.0), [0.0, 0.5, 1.0])
    >>> r.theta.tolist()
    [[0.0, 0.0], [0.5, 1.0], [1.0, 2.0]]
    """
    a, b = _endpoints(theta_start, theta_end)
    tt, sv = _scaling_samples(scaling, t)
    d = b - a
    return JointSamples(tt, a + sv[:, :1] * d, sv[:, 1:2] * d, sv[:, 2:3] * d)


def _endpoints(theta_start: ArrayLike, theta_end: ArrayLike) -> tuple[Array, Array]:
    a = _args.vector("theta_start", theta_start)
    b = _args.vector("theta_end", theta_end)
    if a.shape != b.shape:
        raise InvalidInputError(
            f"theta_end: expected the shape of theta_start {a.shape}, got {b.shape}"
        )
    return a, b


def _renamed(names: dict[str, str], fn: Callable[..., Any], *args: Any) -> Any:
    """Call a core function whose messages use its own parameter names (``Xstart:``), and
    report them with the names of this module's arguments (``X_start:``)."""
    try:
        return fn(*args)
    except (ValueError, TypeError) as e:
        msg = str(e)
        for core, user in names.items():
            if msg.startswith(core + ":"):
                raise type(e)(user + msg[len(core) :]) from None
        raise


def _pose_samples(
    fn: Any, X_start: ArrayLike, X_end: ArrayLike, scaling: TimeScaling, t: ArrayLike
) -> PoseSamples:
    tt, sv = _scaling_samples(scaling, t)
    Xs = _args.matrix("X_start", X_start, (4, 4))
    Xe = _args.matrix("X_end", X_end, (4, 4))
    out = np.asarray(_renamed({"Xstart": "X_start", "Xend": "X_end"}, fn, Xs, Xe, sv))
    return PoseSamples(
        tt,
        out[:, :16].reshape(-1, 4, 4),
        out[:, 16:22],
        out[:, 22:28],
        out[:, 28:34],
        out[:, 34:40],
    )


def screw_trajectory(
    X_start: ArrayLike, X_end: ArrayLike, scaling: TimeScaling, t: ArrayLike
) -> PoseSamples:
    """Constant-screw path ``X(s) = X_start exp(log(X_start^-1 X_end) s)`` (eq. 9.4) under a
    time scaling: ``V_b = log(X_start^-1 X_end) sdot``, ``V_s = Ad_X V_b``.

    Examples
    --------
    >>> import numpy as np, mrkit.trajectory as tr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 2, 3]
    >>> r = tr.screw_trajectory(np.eye(4), Xe, tr.quintic(2.0), [0.0, 2.0])
    >>> r.poses[-1][:3, 3].tolist()
    [1.0, 2.0, 3.0]
    """
    return _pose_samples(_core.screw_path, X_start, X_end, scaling, t)


def cartesian_trajectory(
    X_start: ArrayLike, X_end: ArrayLike, scaling: TimeScaling, t: ArrayLike
) -> PoseSamples:
    """Decoupled path: straight-line position ``p(s)`` and constant-axis rotation
    ``R(s) = R_start exp(log(R_start^T R_end) s)`` (eqs. 9.5, 9.6) under a time scaling.

    Examples
    --------
    >>> import numpy as np, mrkit.trajectory as tr
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 0, 0]
    >>> r = tr.cartesian_trajectory(np.eye(4), Xe, tr.cubic(1.0), [0.5])
    >>> r.twists_space[0].round(6).tolist()
    [0.0, 0.0, 0.0, 1.5, 0.0, 0.0]
    """
    return _pose_samples(_core.cartesian_path, X_start, X_end, scaling, t)


# --------------------------------------------------------------------------- via points


class ViaPointTrajectory:
    """A joint trajectory through via points (section 9.3): a cubic or quintic per segment.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> v = tr.via_points([0, 1, 2], [[0.0], [1.0], [0.0]], velocities="heuristic")
    >>> v.evaluate([1.0])[0].tolist()      # position, velocity, acceleration at the via point
    [[1.0], [0.0], [-6.0]]
    """

    def __init__(self, pp: Any) -> None:
        if not isinstance(pp, _core.PiecewisePolynomial):
            raise TypeError(f"pp: expected a PiecewisePolynomial, got {type(pp).__name__}")
        self._pp = pp

    @property
    def polynomial(self) -> Any:
        return self._pp

    @property
    def times(self) -> Array:
        return np.asarray(self._pp.breaks)

    def evaluate(self, t: ArrayLike, order: int = 2) -> Array:
        """Shape ``(*t.shape, order + 1, n)``: position, velocity, acceleration, ..."""
        return np.asarray(
            self._pp.evaluate(_args.array("t", t, finite=False), _args.count("order", order))
        )

    def __call__(self, t: ArrayLike) -> Array:
        return self.evaluate(t, 0)[..., 0, :]


def via_points(
    times: ArrayLike,
    points: ArrayLike,
    velocities: ArrayLike | str = "spline",
    *,
    v_start: ArrayLike | None = None,
    v_end: ArrayLike | None = None,
    order: int = 3,
    accelerations: ArrayLike | None = None,
) -> ViaPointTrajectory:
    """Interpolate via points ``points[k]`` (shape ``(K, n)``) at ``times[k]``.

    ``velocities`` is an array ``(K, n)`` of given via velocities, ``"spline"`` (the velocities
    making the cubic twice continuously differentiable) or ``"heuristic"`` (the mean of the
    neighbouring segments' average velocities, zero where they change sign). ``v_start`` and
    ``v_end`` default to zero. ``order=5`` uses quintics matching also accelerations (given, or
    those of the spline for ``"spline"``, zero otherwise).

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> v = tr.via_points([0, 1, 3], [[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
    >>> v([3.0]).tolist()
    [[2.0, 0.0]]
    """
    p = _args.array("points", points)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2:
        raise InvalidInputError(f"points: expected (K, n) via points, got shape {p.shape}")
    n = p.shape[-1]
    ts = _args.vector("times", times)
    if ts.shape[0] != p.shape[0]:
        raise InvalidInputError(
            f"times: expected one time per via point of points ({p.shape[0]}), got {ts.shape[0]}"
        )
    vs = np.zeros(n) if v_start is None else _broadcast("v_start", v_start, (n,))
    ve = np.zeros(n) if v_end is None else _broadcast("v_end", v_end, (n,))
    order = _args.count("order", order)
    if order not in (3, 5):
        raise InvalidInputError(f"order: expected 3 (cubic) or 5 (quintic), got {order}")
    if isinstance(velocities, str):
        method, vel = _args.choice("velocities", velocities, ("spline", "heuristic")), None
    else:
        method, vel = "given", _broadcast("velocities", velocities, p.shape)
    acc = None if accelerations is None else _broadcast("accelerations", accelerations, p.shape)
    pp = _polynomial_from(
        "times, points, velocities, v_start, v_end, accelerations",
        _core.via_trajectory,
        ts,
        p,
        method,
        vel,
        vs,
        ve,
        order == 5,
        acc,
    )
    return ViaPointTrajectory(pp)


# --------------------------------------------------------------------------- time-optimal


class JointPath:
    """A joint-space path ``theta(s)``, ``s in [0, 1]``, as a piecewise polynomial.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> p = tr.JointPath.line([0, 0], [1, -1])
    >>> p.evaluate([0.5])[0].tolist()      # theta, theta', theta''
    [[0.5, -0.5], [1.0, -1.0], [0.0, 0.0]]
    """

    def __init__(self, pp: Any) -> None:
        if not isinstance(pp, _core.PiecewisePolynomial):
            raise TypeError(f"pp: expected a PiecewisePolynomial, got {type(pp).__name__}")
        if abs(pp.start) > 1e-12 or abs(pp.end - 1.0) > 1e-12:
            raise InvalidInputError(
                f"path: expected the domain s in [0, 1], got [{pp.start}, {pp.end}]"
            )
        self._pp = pp

    @classmethod
    def line(cls, theta_start: ArrayLike, theta_end: ArrayLike) -> JointPath:
        """``theta(s) = theta_start + s (theta_end - theta_start)``."""
        a, b = _endpoints(theta_start, theta_end)
        c = np.stack([a, b - a], axis=-1)[None]
        return cls(_core.PiecewisePolynomial([0.0, 1.0], c))

    @classmethod
    def through(cls, waypoints: ArrayLike, knots: ArrayLike | None = None) -> JointPath:
        """A C2 cubic spline through waypoints ``(K, n)`` at knots (default uniform on [0, 1]),
        with zero path velocity at both ends."""
        w = _args.array("waypoints", waypoints)
        if w.ndim not in (1, 2) or w.shape[0] < 2:
            raise InvalidInputError(
                f"waypoints: expected (K, n) with K >= 2 waypoints, got shape {w.shape}"
            )
        k = np.linspace(0.0, 1.0, len(w)) if knots is None else _args.vector("knots", knots)
        if k.shape[0] != w.shape[0]:
            raise InvalidInputError(
                f"knots: expected one knot per row of waypoints ({w.shape[0]}), got {k.shape[0]}"
            )
        if k[0] != 0.0 or k[-1] != 1.0:
            raise InvalidInputError(
                f"knots: expected knots from 0 to 1 (the path's domain), got [{k[0]}, {k[-1]}]"
            )
        return cls(
            _renamed(
                {"times": "knots", "points": "waypoints"}, via_points, k, w, "spline"
            ).polynomial
        )

    @classmethod
    def from_scipy(cls, spline: Any) -> JointPath:
        """From a ``scipy.interpolate.PPoly`` / ``CubicSpline`` on [0, 1] with vector values."""
        if not hasattr(spline, "c") or not hasattr(spline, "x"):
            raise TypeError(
                f"spline: expected a scipy.interpolate.PPoly, got {type(spline).__name__}"
            )
        c = _args.array("spline.c", spline.c)  # (k+1, m, n), highest power first
        if c.ndim not in (2, 3):
            raise InvalidInputError(
                f"spline.c: expected (k+1, m) or (k+1, m, n) coefficients, got shape {c.shape}"
            )
        if c.ndim == 2:
            c = c[..., None]
        coef = np.ascontiguousarray(np.transpose(c[::-1], (1, 2, 0)))
        return cls(_core.PiecewisePolynomial(_args.vector("spline.x", spline.x), coef))

    @property
    def polynomial(self) -> Any:
        return self._pp

    @property
    def dof(self) -> int:
        return int(self._pp.dim)

    def evaluate(self, s: ArrayLike, order: int = 2) -> Array:
        """``(*s.shape, order + 1, n)``: theta, theta', theta'' (derivatives in s)."""
        return np.asarray(
            self._pp.evaluate(_args.array("s", s, finite=False), _args.count("order", order))
        )


@dataclass(frozen=True)
class MotionCone:
    """Bounds on ``sddot`` at a state: per joint ``(L_i, U_i)`` and the cone ``L = max L_i``,
    ``U = min U_i`` (eqs. 9.34 to 9.36). ``feasible`` is ``L <= U``."""

    lower_joint: Array
    upper_joint: Array
    L: float
    U: float

    @property
    def feasible(self) -> bool:
        return bool(self.L <= self.U)


def motion_cone(
    m: ArrayLike,
    c: ArrayLike,
    g: ArrayLike,
    tau_min: ArrayLike,
    tau_max: ArrayLike,
    sdot: float,
) -> MotionCone:
    """The motion cone of ``tau = m sddot + c sdot^2 + g`` with ``tau_min <= tau <= tau_max`` at
    speed ``sdot`` (the same core function the time-optimal solver uses). A row with ``m = 0``
    does not bound ``sddot``: ``L = -inf`` or ``U = inf`` when no row does.

    Examples
    --------
    Exercise 9.6:

    >>> import mrkit.trajectory as tr
    >>> mc = tr.motion_cone([1, -1], [3, -3], [0, 5], [-10, -10], [10, 10], sdot=2.0)
    >>> mc.lower_joint.tolist(), mc.upper_joint.tolist(), mc.L, mc.U
    ([-22.0, -17.0], [-2.0, 3.0], -17.0, -2.0)
    """
    names = ("m", "c", "g", "tau_min", "tau_max")
    vals = [_args.array(name, v) for name, v in zip(names, (m, c, g, tau_min, tau_max))]
    try:
        arrs = np.broadcast_arrays(*vals)
    except ValueError:
        shapes = ", ".join(f"{name} {v.shape}" for name, v in zip(names, vals))
        raise InvalidInputError(
            f"m, c, g, tau_min, tau_max: expected shapes that broadcast together, got {shapes}"
        ) from None
    rows = np.stack([a.reshape(-1) for a in arrs], axis=-1)
    out = np.asarray(_core.motion_cone_rows(rows, _args.real("sdot", sdot)))
    return MotionCone(out[:-1, 0], out[:-1, 1], float(out[-1, 0]), float(out[-1, 1]))


class TimeOptimalResult:
    """A time-optimal time scaling: ``total_time``, ``switch_points`` (rows ``(s, sdot, t,
    to_min)``), integration ``samples`` (rows ``(t, s, sdot, sddot)``) and :meth:`evaluate` at any
    times (torque limits hold at every instant)."""

    def __init__(self, sol: Any, problem: TimeOptimalProblem) -> None:
        self._sol = sol
        self.problem = problem

    @property
    def total_time(self) -> float:
        return float(self._sol.total_time)

    @property
    def switch_points(self) -> Array:
        return np.asarray(self._sol.switch_points)

    @property
    def samples(self) -> Array:
        return np.asarray(self._sol.samples)

    @property
    def modes(self) -> Array:
        """+1 maximum acceleration, -1 minimum, 0 constant acceleration inside the cone (sliding
        on a velocity limit, or the fallback along the controllable set), per interval."""
        return np.asarray(self._sol.modes)

    def evaluate(self, t: ArrayLike) -> Array:
        """``(*t.shape, 3)``: s, sdot, sddot at times t (clamped to [0, T])."""
        return np.asarray(self._sol.evaluate(t))

    def joint_trajectory(self, t: ArrayLike) -> JointSamples:
        """Joint positions, velocities, accelerations along the path at times t (needs a path)."""
        path = self.problem.path
        if path is None:
            raise InvalidInputError("this problem has no joint path (built from a callable)")
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        st = self.evaluate(tt)
        q = path.evaluate(st[:, 0])
        s1, s2 = st[:, 1:2], st[:, 2:3]
        return JointSamples(tt, q[:, 0], q[:, 1] * s1, q[:, 1] * s2 + q[:, 2] * s1**2)

    def __repr__(self) -> str:
        return f"TimeOptimalResult(total_time={self.total_time:.6g}, switches={len(self.switch_points)})"


class TimeOptimalProblem:
    """Time-optimal time scaling along a path (section 9.4).

    The dynamics along the path are ``tau = m(s) sddot + c(s) sdot^2 + g(s)`` with limits
    ``tau_min <= tau <= tau_max``, optionally ``|theta'(s) sdot| <= vel_max`` and
    ``|theta' sddot + theta'' sdot^2| <= acc_max``. Build it from a robot with
    :meth:`for_chain` or from a callable ``dynamics(s) -> (m, c, g[, theta', theta''])`` with
    :meth:`from_callable`.

    Examples
    --------
    A unit mass moved 2 m with |f| <= 3 N: bang-bang in 2 sqrt(2/3) s.

    >>> import numpy as np, mrkit.trajectory as tr
    >>> dyn = lambda s: ([2.0], [0.0], [0.0])
    >>> prob = tr.TimeOptimalProblem.from_callable(dyn, 1, tau_max=[3.0])
    >>> bool(abs(prob.solve().total_time - 2 * np.sqrt(2 / 3)) < 1e-9)
    True
    """

    def __init__(self, core: Any, path: JointPath | None = None) -> None:
        self._core = core
        self.path = path

    @classmethod
    def from_callable(
        cls,
        dynamics: Callable[[float], Sequence[ArrayLike]],
        n: int,
        tau_max: ArrayLike,
        tau_min: ArrayLike | None = None,
        vel_max: ArrayLike | None = None,
        acc_max: ArrayLike | None = None,
        path: JointPath | None = None,
    ) -> TimeOptimalProblem:
        """From ``dynamics(s) -> (m, c, g)`` or ``(m, c, g, theta', theta'')`` (each ``(n,)``);
        velocity/acceleration limits need the 5-tuple. ``path`` (optional) lets the result
        report joint trajectories."""
        hi = _limit(tau_max, n, "tau_max")
        lo = -hi if tau_min is None else _limit(tau_min, n, "tau_min")
        return cls(
            _core.TimeOptimalProblem.from_callable(
                dynamics, n, lo, hi, _opt(vel_max, n, "vel_max"), _opt(acc_max, n, "acc_max")
            ),
            path,
        )

    @classmethod
    def for_chain(
        cls,
        chain: Any,
        path: JointPath,
        tau_max: ArrayLike,
        tau_min: ArrayLike | None = None,
        vel_max: ArrayLike | None = None,
        acc_max: ArrayLike | None = None,
        g: ArrayLike = (0.0, 0.0, -9.81),
    ) -> TimeOptimalProblem:
        """For an :class:`mrkit.OpenChain` with mass properties along a :class:`JointPath`:
        ``m(s) = M theta'``, ``c(s) = M theta'' + theta'^T Gamma theta'``, ``g(s) = g(theta)``
        by RNEA in Rust (eq. 9.32). ``tau_min`` defaults to ``-tau_max``."""
        n = path.dof
        hi = _limit(tau_max, n, "tau_max")
        lo = -hi if tau_min is None else _limit(tau_min, n, "tau_min")
        core = _core.TimeOptimalProblem.from_chain(
            chain,
            path.polynomial,
            lo,
            hi,
            _opt(vel_max, n, "vel_max"),
            _opt(acc_max, n, "acc_max"),
            np.asarray(g, dtype=float),
        )
        return cls(core, path)

    @property
    def dof(self) -> int:
        return int(self._core.dof)

    def coefficients(self, s: ArrayLike) -> tuple[Array, Array, Array]:
        """``m(s), c(s), g(s)``, each ``(*s.shape, n)``."""
        out = np.asarray(self._core.coefficients(s))
        return out[..., 0, :], out[..., 1, :], out[..., 2, :]

    def motion_cone(self, s: ArrayLike, sdot: ArrayLike) -> tuple[Array, Array]:
        """``(L, U)`` at states ``(s, sdot)`` (broadcast)."""
        a, b = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(sdot, dtype=float))
        out = np.asarray(self._core.motion_cone(np.stack([a, b], axis=-1)))
        return out[..., 0], out[..., 1]

    def velocity_limit(self, s: ArrayLike) -> Array:
        """The velocity limit curve ``sdot_lim(s)`` (largest speed with ``L <= U``)."""
        return np.asarray(self._core.velocity_limit(s))[..., 1]

    def minimum_speed(self, s: ArrayLike) -> Array:
        """The smallest admissible speed (positive where the robot cannot hold still)."""
        return np.asarray(self._core.velocity_limit(s))[..., 0]

    def rows(self, s: float) -> Array:
        """Constraint rows ``(a, b, c, lo, hi)``: ``lo <= a sddot + b sdot^2 + c <= hi``."""
        return np.asarray(self._core.rows(s))

    def solve(self, grid: int = 2000, bisections: int = 60) -> TimeOptimalResult:
        """Time-optimal scaling on ``grid`` integration steps (10 to 100,000); ``ValueError``
        explains an infeasible path."""
        return TimeOptimalResult(
            self._core.solve(
                _args.count("grid", grid, minimum=10, maximum=100_000),
                _args.count("bisections", bisections, minimum=1, maximum=200),
            ),
            self,
        )


def _broadcast(name: str, x: Any, shape: tuple[int, ...]) -> Array:
    """``x`` (checked by :mod:`mrkit._args`) broadcast to ``shape``, as a new array."""
    a = _args.array(name, x)
    try:
        return np.broadcast_to(a, shape).copy()
    except ValueError:
        if a.size == int(np.prod(shape)):  # e.g. (K,) values for (K, 1) via points
            return a.reshape(shape).copy()
        raise InvalidInputError(
            f"{name}: expected shape {shape} (one value per joint of the points, or one "
            f"that broadcasts to it), got {a.shape}"
        ) from None


def _limit(v: ArrayLike, n: int, name: str) -> Array:
    """A per-joint limit: a number (every joint) or a vector of length n."""
    a = _args.array(name, v)
    if a.size == 1 and a.ndim <= 1:
        return np.full(n, float(a.reshape(-1)[0]))
    if a.shape != (n,):
        raise InvalidInputError(
            f"{name}: expected a number or shape ({n},) (one per joint), got shape {a.shape}"
        )
    return a.copy()


def _opt(v: ArrayLike | None, n: int, name: str) -> Array | None:
    return None if v is None else _limit(v, n, name)


def time_optimal(
    chain: Any,
    path: JointPath,
    tau_max: ArrayLike,
    tau_min: ArrayLike | None = None,
    vel_max: ArrayLike | None = None,
    acc_max: ArrayLike | None = None,
    g: ArrayLike = (0.0, 0.0, -9.81),
    grid: int = 2000,
) -> TimeOptimalResult:
    """Time-optimal time scaling of ``path`` for the robot ``chain`` (section 9.4).

    Limits are a number (every joint) or one value per joint; ``tau_min`` defaults to
    ``-tau_max``. The path may start, end or stop in between with ``theta'(s) = 0`` (a
    rest-to-rest path such as :meth:`JointPath.through`); a path that does not move is a
    ``ValueError``.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> from mrkit import robots
    >>> path = tr.JointPath.through([[0, -1.2, 1.0, 0, 1.2, 0], [1.2, -1.0, 0.9, 0.2, 0.6, 0]])
    >>> r = tr.time_optimal(robots.ur5(), path, tau_max=[150, 150, 150, 28, 28, 28])
    >>> r.evaluate([0.0, r.total_time])[:, 0].tolist()   # s runs from 0 to 1
    [0.0, 1.0]
    """
    return TimeOptimalProblem.for_chain(chain, path, tau_max, tau_min, vel_max, acc_max, g).solve(
        grid
    )
