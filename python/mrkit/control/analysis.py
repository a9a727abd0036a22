"""Linear error-dynamics analysis (book sections 11.2.2 and 11.4.1).

The error dynamics of a joint under linear feedback is a linear ODE with constant coefficients,

.. math:: a_n \\theta_e^{(n)} + \\dots + a_1 \\dot\\theta_e + a_0 \\theta_e = f,

homogeneous when the constant forcing :math:`f` is zero. :class:`ErrorDynamics` holds the
coefficients (highest derivative first, as in ``numpy.roots`` and python-control) and answers the
questions of chapter 11: roots, stability (exactly, by Routh-Hurwitz, :func:`routh_hurwitz`),
natural frequency, damping ratio, damped natural frequency, overshoot, 2% settling time and
steady-state error; :func:`critically_damped_gains` and friends design gains; and
:func:`root_locus_events` finds, exactly with SymPy, the gains at which roots meet on the real axis
(the discriminant in ``s`` vanishes) and at which they cross the imaginary axis.

Step responses are computed exactly from the matrix exponential of the companion form
(``scipy.linalg.expm``), not by numerical integration. python-control supplies transfer functions
(:meth:`ErrorDynamics.transfer_function`) and root-locus branches (:func:`root_locus`); SymPy,
python-control and matplotlib are imported lazily.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import _args
from .._optional import require
from ..errors import InfeasibleError, InvalidInputError, NumericalError
from ._analysis_common import (
    BOOK_SETTLING_FACTOR,
    SETTLING_FRACTION,
    _coef,
    _expression,
    _positive,
    _sympy,
)

# The analysis of chapter 11 in one namespace: Routh-Hurwitz (routh_hurwitz.py), gain design
# (gain_design.py) and root loci (root_locus.py) are re-exported with the error dynamics.
from .gain_design import (
    PDGains,
    PIDGains,
    critically_damped_gains,
    damping_ratio_from_overshoot,
    pi_velocity_gains,
    pid_gains_from_poles,
    second_order_gains,
)
from .root_locus import LocusPoint, RootLocusEvents, root_locus, root_locus_events
from .routh_hurwitz import (
    RouthHurwitz,
    _coeff_list,
    routh_hurwitz,
    stable_gain_range,
)

__all__ = [
    "ErrorDynamics",
    "LocusPoint",
    "PDGains",
    "PIDGains",
    "RootLocusEvents",
    "RouthHurwitz",
    "critically_damped_gains",
    "damping_ratio_from_overshoot",
    "pi_velocity_gains",
    "pid_gains_from_poles",
    "plot_root_locus",
    "plot_step_response",
    "root_locus",
    "root_locus_events",
    "routh_hurwitz",
    "second_order_gains",
    "stable_gain_range",
    "step_metrics",
]

# --------------------------------------------------------------------------------------------------
# Error dynamics


class ErrorDynamics:
    """Linear constant-coefficient error dynamics ``sum_k a_k e^(k) = forcing``.

    Parameters
    ----------
    coeffs : sequence
        ``(a_n, ..., a_1, a_0)``, highest derivative first. Integers, fractions and SymPy
        rationals are kept exact for the exact analyses; floats are used as typed.
    forcing : float
        The constant right-hand side (zero: homogeneous).

    Examples
    --------
    A mass-spring-damper ``2 e'' + 4 e' + 50 e = 0``:

    >>> d = ErrorDynamics.from_mass_spring_damper(2.0, 4.0, 50.0)
    >>> round(d.natural_frequency, 6), round(d.damping_ratio, 6)
    (5.0, 0.2)
    >>> round(d.overshoot, 4), d.settling_time
    (0.5266, 4.0)
    """

    def __init__(self, coeffs: Sequence[Any], forcing: float = 0.0) -> None:
        exact = _coeff_list(coeffs)
        if any(getattr(x, "free_symbols", None) for x in exact):
            raise InvalidInputError(f"coeffs: expected numbers, got symbolic coefficients {exact}")
        try:
            vals = np.array([complex(x) for x in exact])
        except OverflowError:
            raise InvalidInputError(
                f"coeffs: a coefficient is too large for float64: {list(coeffs)!r:.80}"
            ) from None
        if np.any(vals.imag != 0) or not np.all(np.isfinite(vals.real)):
            raise InvalidInputError(f"coeffs: expected finite real numbers, got {list(coeffs)}")
        if len(exact) < 2:
            raise InvalidInputError(
                "coeffs: error dynamics need order >= 1 (at least two coefficients)"
            )
        if vals[0] == 0:
            raise InvalidInputError(
                "coeffs: the leading coefficient (highest derivative) must be non-zero"
            )
        f = _args.real("forcing", forcing)
        self._exact = exact
        self.coeffs = vals.real.astype(float)
        self.forcing = f

    # -- constructors -------------------------------------------------------------------------------
    @classmethod
    def from_mass_spring_damper(
        cls, m: float, b: float, k: float, forcing: float = 0.0
    ) -> ErrorDynamics:
        """``m e'' + b e' + k e = forcing`` (book section 11.2.2.2, the mass-spring-damper analogy)."""
        m = _coef("m", m)
        _positive("m", m)
        return cls([m, _coef("b", b), _coef("k", k)], _args.real("forcing", forcing))

    @classmethod
    def from_pid(
        cls,
        kp: float,
        ki: float = 0.0,
        kd: float = 0.0,
        *,
        mass: float = 1.0,
        damping: float = 0.0,
        disturbance: float = 0.0,
    ) -> ErrorDynamics:
        """PID control of a joint ``m th'' + b th' = tau + d`` about a constant (or fed-forward) reference.

        The error dynamics are ``m e'' + (b + kd) e' + kp e + ki int(e) = -d``. With ``ki = 0``
        this is second order with forcing ``-d``; with ``ki != 0`` it is differentiated once,
        ``m e''' + (b + kd) e'' + kp e' + ki e = 0``, homogeneous because ``d`` is constant
        (book section 11.2.2.3). Computed-torque control (exercise 11.5) is ``mass = 1``,
        ``damping = 0`` and ``disturbance`` the disturbance acceleration.
        """
        kp, ki, kd = _coef("kp", kp), _coef("ki", ki), _coef("kd", kd)
        mass, damping = _coef("mass", mass), _coef("damping", damping)
        _positive("mass", mass)
        d = _args.real("disturbance", disturbance)
        if ki != 0:
            return cls([mass, damping + kd, kp, ki], 0.0)
        return cls([mass, damping + kd, kp], -d)

    @classmethod
    def from_velocity_control(
        cls, kp: float, ki: float = 0.0, reference_velocity: float = 0.0
    ) -> ErrorDynamics:
        """Velocity-commanded joint ``th' = th_d' + kp e + ki int(e)`` or P control ``th' = kp e``.

        P control (``ki = 0``, no feedforward) of a reference moving at constant speed ``c``:
        ``e' + kp e = c``. PI control: ``e'' + kp e' + ki e = 0`` (book section 11.3.1).
        """
        kp, ki = _coef("kp", kp), _coef("ki", ki)
        c = _args.real("reference_velocity", reference_velocity)
        if ki != 0:
            return cls([1, kp, ki], 0.0)
        return cls([1, kp], c)

    @classmethod
    def from_polynomial(cls, poly: Any, s: Any = None, forcing: float = 0.0) -> ErrorDynamics:
        """From a SymPy characteristic polynomial in ``s`` with numeric coefficients."""
        return cls(_coeff_list(_expression("poly", poly), s), _args.real("forcing", forcing))

    # -- basic properties ---------------------------------------------------------------------------
    @property
    def order(self) -> int:
        return len(self.coeffs) - 1

    @property
    def is_homogeneous(self) -> bool:
        """True when the forcing term is zero."""
        return self.forcing == 0.0

    def polynomial(self, s: Any = None) -> Any:
        """The characteristic polynomial as a SymPy expression in ``s`` (exact coefficients)."""
        sp = _sympy()
        s = sp.Symbol("s") if s is None else s
        return sp.Add(*[a * s ** (self.order - i) for i, a in enumerate(self._exact)])

    @property
    def roots(self) -> np.ndarray:
        """Roots of the characteristic equation (complex, sorted by real part then imaginary part)."""
        r = np.roots(self.coeffs).astype(complex)
        return r[np.lexsort((r.imag, r.real))]

    def exact_roots(self) -> list[Any]:
        """Roots as exact SymPy numbers (radicals or ``CRootOf``), with multiplicity."""
        sp = _sympy()
        s = sp.Symbol("s")
        return (
            sp.Poly(self.polynomial(s), s).all_roots()
            if all(x.is_rational for x in self._exact)
            else list(sp.Poly(self.polynomial(s), s).nroots())
        )

    def routh(self) -> RouthHurwitz:
        """The Routh-Hurwitz test on the characteristic polynomial (:func:`routh_hurwitz`)."""
        return routh_hurwitz(self._exact)

    @property
    def is_stable(self) -> bool:
        """Asymptotically stable (all roots strictly in the left half-plane), decided by Routh-Hurwitz."""
        return bool(self.routh().stable)

    # -- second-order quantities --------------------------------------------------------------------
    def _second_order(self, what: str) -> tuple[float, float, float]:
        if self.order != 2:
            raise InvalidInputError(
                f"{what} is defined for second-order error dynamics; this one has order {self.order}"
            )
        a2, a1, a0 = self.coeffs
        if a0 / a2 <= 0:
            raise InvalidInputError(
                f"{what}: needs k/m > 0 (a restoring spring), got a0/a2 = {a0 / a2}"
            )
        return a2, a1, a0

    @property
    def natural_frequency(self) -> float:
        """``omega_n = sqrt(k / m)`` for ``m e'' + b e' + k e``."""
        a2, _, a0 = self._second_order("natural_frequency")
        return math.sqrt(a0 / a2)

    @property
    def damping_ratio(self) -> float:
        """``zeta = b / (2 sqrt(k m))``."""
        a2, a1, a0 = self._second_order("damping_ratio")
        return float(a1 / (2.0 * math.sqrt(a0 * a2)) * (1.0 if a2 > 0 else -1.0))

    @property
    def damped_natural_frequency(self) -> float:
        """``omega_d = omega_n sqrt(1 - zeta^2)`` (zero unless underdamped)."""
        z = self.damping_ratio
        return self.natural_frequency * math.sqrt(1.0 - z * z) if abs(z) < 1 else 0.0

    @property
    def damping_kind(self) -> str:
        """``"overdamped"``, ``"critically damped"``, ``"underdamped"`` or ``"undamped"`` (second order)."""
        z = self.damping_ratio
        if z == 0:
            return "undamped"
        if np.isclose(z, 1.0, rtol=1e-12, atol=0.0):
            return "critically damped"
        return "overdamped" if z > 1 else "underdamped"

    @property
    def overshoot(self) -> float:
        """Overshoot of the step response as a fraction: ``exp(-pi zeta / sqrt(1 - zeta^2))``, 0 if ``zeta >= 1``.

        The step response is the error from ``e(0) = 1``, ``e'(0) = 0`` (book section 11.2.2.2);
        for a second-order homogeneous system the formula is exact, not an approximation.
        """
        z = self.damping_ratio
        if z <= 0:
            raise InvalidInputError(
                "overshoot: the error dynamics are not asymptotically stable (zeta <= 0)"
            )
        return math.exp(-math.pi * z / math.sqrt(1.0 - z * z)) if z < 1 else 0.0

    @property
    def time_constant(self) -> float:
        """The slowest time constant ``1 / min(-Re(root))`` (``1 / (zeta omega_n)`` when underdamped)."""
        if not self.is_stable:
            raise InvalidInputError(
                "time_constant: the error dynamics are not asymptotically stable"
            )
        return 1.0 / float(np.min(-self.roots.real))

    @property
    def settling_time(self) -> float:
        """The book's 2% settling time, ``4 t`` with ``t`` the slowest time constant (``4 / (zeta omega_n)``).

        This is the book's estimate from the envelope of the dominant root; see
        :meth:`exact_settling_time` for the time the actual step response enters the 2% band.
        """
        return BOOK_SETTLING_FACTOR * self.time_constant

    def steady_state_error(self) -> float:
        """``forcing / a_0`` for stable dynamics (the constant particular solution): 0 when homogeneous."""
        if not self.is_stable:
            raise InfeasibleError(
                "steady_state_error: the error dynamics are not asymptotically stable, no steady state"
            )
        return float(self.forcing / self.coeffs[-1])

    # -- responses ----------------------------------------------------------------------------------
    def _companion(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.order
        a = self.coeffs / self.coeffs[0]
        A = np.zeros((n, n))
        A[:-1, 1:] = np.eye(n - 1)
        A[-1, :] = -a[::-1][:-1]
        B = np.zeros(n)
        B[-1] = self.forcing / self.coeffs[0]
        return A, B

    def response(
        self, t: Any, initial: Sequence[float] | None = None, derivatives: int = 0
    ) -> np.ndarray:
        """The error ``e(t)`` from initial conditions ``(e, e', ..., e^(n-1))`` (default ``(1, 0, ...)``).

        Exact up to rounding: ``x(t) = exp(A_aug t) x_aug(0)`` with the forcing folded into an
        augmented companion matrix. ``derivatives = k`` returns ``(e, e', ..., e^(k))`` stacked on
        the last axis instead.
        """
        from scipy.linalg import expm

        t = _args.array("t", t)
        n = self.order
        x0 = np.zeros(n)
        if initial is None:
            x0[0] = 1.0
        else:
            init = _args.array("initial", initial).ravel()
            if init.size != n:
                raise InvalidInputError(
                    f"initial: expected {n} initial conditions (e, ..., e^({n - 1})), got {init.size}"
                )
            x0[:] = init
        derivatives = _args.count("derivatives", derivatives)
        if not 0 <= derivatives < n:
            raise InvalidInputError(f"derivatives: expected 0..{n - 1}, got {derivatives}")
        A, B = self._companion()
        Aug = np.zeros((n + 1, n + 1))
        Aug[:n, :n] = A
        Aug[:n, n] = B
        z0 = np.append(x0, 1.0)
        flat = t.reshape(-1)
        step = (flat[-1] - flat[0]) / (flat.size - 1) if flat.size > 1 else 0.0
        if flat.size > 64 and step > 0 and np.allclose(np.diff(flat), step, rtol=1e-9, atol=0):
            Z = _expm_on_grid(Aug, z0, float(flat[0]), float(step), flat.size)
        else:
            Z = expm(flat.reshape(-1, 1, 1) * Aug) @ z0
        if not np.all(np.isfinite(Z)):
            raise InvalidInputError(
                f"t: the response overflows float64 at times up to {np.abs(flat).max():g}"
            )
        X = Z[:, :n].reshape(t.shape + (n,))
        return X[..., 0] if derivatives == 0 else X[..., : derivatives + 1]

    def step_response(self, t: Any) -> np.ndarray:
        """The error response from ``e(0) = 1`` with the other initial derivatives zero."""
        return self.response(t)

    def exact_settling_time(
        self, fraction: float = SETTLING_FRACTION, initial: Sequence[float] | None = None
    ) -> float:
        """The last time ``|e(t) - e_ss|`` equals ``fraction * |e(0) - e_ss|`` (the true 2% settling time).

        Found by bracketing on a fine grid up to well past the envelope estimate and refining with
        Brent's method. For a critically damped system the book's ``4 / omega_n`` is optimistic:
        the true value is ``5.83 / omega_n``.
        """
        from scipy.optimize import brentq

        _positive("fraction", fraction)
        ess = self.steady_state_error()
        e0 = self.response(0.0, initial)
        scale = abs(float(e0) - ess) if initial is not None else abs(1.0 - ess)
        if scale == 0:
            return 0.0
        band = fraction * scale

        def f(tt: float) -> float:
            return abs(float(self.response(tt, initial)) - ess) - band

        T = 4.0 * self.settling_time + 10.0 * self.time_constant
        grid = np.linspace(0.0, T, 20001)
        vals = np.abs(self.response(grid, initial) - ess) - band
        outside = np.nonzero(vals > 0)[0]
        if outside.size == 0:
            return 0.0
        i = int(outside[-1])
        if i == grid.size - 1:
            raise NumericalError(
                f"exact_settling_time: the response has not settled within the search "
                f"window (fraction = {fraction:g})"
            )
        return float(brentq(f, grid[i], grid[i + 1], xtol=1e-14, rtol=1e-12))

    def transfer_function(self):  # type: ignore[no-untyped-def]
        """The python-control transfer function from the forcing to the error, ``1 / (a_n s^n + ... + a_0)``."""
        control = require("control", "ErrorDynamics.transfer_function")

        return control.tf([1.0], list(self.coeffs))

    def summary(self) -> dict[str, Any]:
        """Everything the book asks about, as a dict (second-order quantities when order is 2)."""
        out: dict[str, Any] = {
            "order": self.order,
            "coefficients": self.coeffs.tolist(),
            "homogeneous": self.is_homogeneous,
            "roots": self.roots.tolist(),
            "stable": self.is_stable,
        }
        if self.is_stable:
            out.update(
                settling_time=self.settling_time, steady_state_error=self.steady_state_error()
            )
        if self.order == 2 and self.coeffs[2] / self.coeffs[0] > 0:
            out.update(
                natural_frequency=self.natural_frequency,
                damping_ratio=self.damping_ratio,
                damped_natural_frequency=self.damped_natural_frequency,
            )
            if self.is_stable:
                out.update(overshoot=self.overshoot, damping=self.damping_kind)
        return out

    def __repr__(self) -> str:
        return f"ErrorDynamics(coeffs={self.coeffs.tolist()}, forcing={self.forcing})"


def step_metrics(t: Any, e: Any, fraction: float = SETTLING_FRACTION) -> dict[str, float]:
    """Steady-state error, overshoot and settling time measured on a sampled error response.

    The final sample is taken as the steady state ``e_ss``; overshoot is the largest excursion past
    ``e_ss`` on the far side from ``e(0)``, as a fraction of ``|e(0) - e_ss|`` (exercise 11.2); the
    settling time is the first sample after which ``|e - e_ss|`` stays within ``fraction`` of
    ``|e(0) - e_ss|``.

    Examples
    --------
    >>> t = np.linspace(0, 40, 8001)
    >>> m = step_metrics(t, ErrorDynamics([1, 1, 4]).step_response(t))
    >>> round(m["overshoot"], 3), abs(round(m["steady_state_error"], 6))
    (0.444, 0.0)
    """
    _positive("fraction", fraction)
    t = _args.array("t", t)
    e = _args.array("e", e)
    if t.shape != e.shape or t.ndim != 1 or t.size < 2:
        raise InvalidInputError(
            f"t, e: expected two 1-D arrays of equal length >= 2, got {t.shape} and {e.shape}"
        )
    ess = float(e[-1])
    d0 = float(e[0]) - ess
    if d0 == 0:
        return {"steady_state_error": ess, "overshoot": 0.0, "settling_time": 0.0}
    past = -(e - ess) * np.sign(d0)
    overshoot = max(0.0, float(np.max(past))) / abs(d0)
    outside = np.nonzero(np.abs(e - ess) > fraction * abs(d0))[0]
    ts = (
        float(t[outside[-1] + 1])
        if outside.size and outside[-1] + 1 < t.size
        else (0.0 if not outside.size else math.inf)
    )
    return {"steady_state_error": ess, "overshoot": overshoot, "settling_time": ts}


# --------------------------------------------------------------------------------------------------
# Plots (matplotlib imported lazily; figures returned, never shown)


def _axes(ax: Any):  # type: ignore[no-untyped-def]
    if ax is not None:
        return ax.figure, ax
    fig = require("matplotlib.figure", "mrkit's control plots").Figure()
    return fig, fig.add_subplot(1, 1, 1)


def plot_step_response(
    systems: ErrorDynamics | Sequence[ErrorDynamics],
    t: Any = None,
    labels: Sequence[str] | None = None,
    ax: Any = None,
    band: bool = True,
):  # type: ignore[no-untyped-def]
    """Plot the error step responses of one or more error dynamics; returns the matplotlib Figure.

    ``band`` draws the 2% settling band around each steady state.
    """
    syss = [systems] if isinstance(systems, ErrorDynamics) else list(systems)
    if labels is not None and len(labels) != len(syss):
        raise InvalidInputError(f"labels: expected {len(syss)} labels, got {len(labels)}")
    if t is None:
        tmax = max((s.settling_time * 1.5 if s.is_stable else 10.0) for s in syss)
        t = np.linspace(0.0, tmax, 1000)
    t = np.asarray(t, dtype=float)
    fig, ax = _axes(ax)
    for i, sy in enumerate(syss):
        lab = labels[i] if labels is not None else repr(sy)
        ax.plot(t, sy.step_response(t), label=lab)
        if band and sy.is_stable:
            ess = sy.steady_state_error()
            ax.axhspan(ess - SETTLING_FRACTION, ess + SETTLING_FRACTION, alpha=0.1)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\theta_e$")
    ax.legend()
    return fig


def plot_root_locus(
    char_poly: Any, gain: Any, s: Any, gains: Any, ax: Any = None, events: bool = True
):  # type: ignore[no-untyped-def]
    """Plot the root locus of ``char_poly`` over ``gains``, marking meeting points and axis crossings."""
    g, loci = root_locus(char_poly, gain, s, gains)
    fig, ax = _axes(ax)
    for j in range(loci.shape[1]):
        ax.plot(loci[:, j].real, loci[:, j].imag, "-")
    ax.plot(loci[0].real, loci[0].imag, "x", color="k", label=f"{gain} = {g[0]:g}")
    if events:
        ev = root_locus_events(char_poly, gain, s, (float(g.min()), float(g.max())))
        for p in ev.double_roots:
            ax.plot(
                p.point_value.real,
                p.point_value.imag,
                "o",
                label=f"roots meet, {gain} = {p.gain_value:.6g}",
            )
        for p in ev.crossings:
            ax.plot(
                [p.point_value.real] * 2,
                [p.point_value.imag, -p.point_value.imag],
                "s",
                label=f"imaginary axis, {gain} = {p.gain_value:.6g}",
            )
    ax.axvline(0.0, color="k", lw=0.5)
    ax.axhline(0.0, color="k", lw=0.5)
    ax.set_xlabel("Re(s)")
    ax.set_ylabel("Im(s)")
    ax.legend()
    return fig


def _expm_on_grid(A: np.ndarray, z0: np.ndarray, t0: float, step: float, count: int) -> np.ndarray:
    """``exp(A t_k) z0`` for ``t_k = t0 + k step``, k < count (rows), without one expm per sample.

    With ``E = exp(A step)``, blocks of ``b`` samples share the powers ``E^j`` (j < b) and
    start from ``exp(A (t0 + m b step)) z0``, itself propagated by ``E^b``: about ``b + count/b``
    small products, each adding rounding only, so the result is exact to ~1e-13 relative.
    """
    from scipy.linalg import expm

    m = A.shape[0]
    b = min(count, 512)
    E = expm(A * step)
    powers = np.empty((b, m, m))
    powers[0] = np.eye(m)
    for j in range(1, b):
        powers[j] = powers[j - 1] @ E
    Eb = powers[-1] @ E
    blocks = -(-count // b)
    starts = np.empty((blocks, m))
    starts[0] = expm(A * t0) @ z0
    for k in range(1, blocks):
        starts[k] = Eb @ starts[k - 1]
    return np.einsum("bij,kj->kbi", powers, starts).reshape(blocks * b, m)[:count]
