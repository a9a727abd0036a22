"""Gain design from the second-order error dynamics (book sections 11.2.2.2, 11.4.1): damping
ratio from overshoot, critically damped, PI velocity and PID gains from poles."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from .. import _args
from ..errors import InvalidInputError
from ._analysis_common import BOOK_SETTLING_FACTOR, _positive
from .root_locus import _poles

__all__ = [
    "PDGains",
    "PIDGains",
    "critically_damped_gains",
    "damping_ratio_from_overshoot",
    "pi_velocity_gains",
    "pid_gains_from_poles",
    "second_order_gains",
]


# --------------------------------------------------------------------------------------------------
# Gain design


@dataclass(frozen=True)
class PDGains:
    """Proportional and derivative gains (``k`` and ``b`` of the error dynamics, per unit mass times ``mass``)."""

    kp: float
    kd: float


@dataclass(frozen=True)
class PIDGains:
    kp: float
    ki: float
    kd: float


def damping_ratio_from_overshoot(overshoot: float) -> float:
    """Invert ``M_p = exp(-pi zeta / sqrt(1 - zeta^2))``: ``zeta = -ln M_p / sqrt(pi^2 + ln^2 M_p)``.

    Examples
    --------
    >>> round(damping_ratio_from_overshoot(0.1), 4)
    0.5912
    """
    mp = _args.real("overshoot", overshoot)
    if not 0 < mp < 1:
        raise InvalidInputError(f"overshoot: expected a fraction in (0, 1), got {overshoot}")
    lm = math.log(mp)
    return -lm / math.sqrt(math.pi**2 + lm * lm)


def second_order_gains(
    *,
    settling_time: float | None = None,
    damping_ratio: float | None = None,
    natural_frequency: float | None = None,
    overshoot: float | None = None,
    mass: float = 1.0,
    damping: float = 0.0,
) -> PDGains:
    """PD gains giving ``mass e'' + (damping + kd) e' + kp e = 0`` a chosen ``zeta`` and ``omega_n``.

    Give the damping ratio directly or through ``overshoot``, and the speed through
    ``natural_frequency`` or ``settling_time`` (the book's ``t_s = 4 / (zeta omega_n)``). Then
    ``kp = mass omega_n^2`` and ``kd = 2 zeta omega_n mass - damping``.

    Examples
    --------
    >>> second_order_gains(settling_time=0.1, damping_ratio=1.0)
    PDGains(kp=1600.0, kd=80.0)
    """
    mass = _positive("mass", mass)
    damping = _args.real("damping", damping)
    if (damping_ratio is None) == (overshoot is None):
        raise InvalidInputError("damping_ratio, overshoot: give exactly one of them")
    z = (
        _positive("damping_ratio", damping_ratio)
        if damping_ratio is not None
        else damping_ratio_from_overshoot(overshoot)  # type: ignore[arg-type]
    )
    if (natural_frequency is None) == (settling_time is None):
        raise InvalidInputError("natural_frequency, settling_time: give exactly one of them")
    wn = (
        _positive("natural_frequency", natural_frequency)
        if natural_frequency is not None
        else _ratio(BOOK_SETTLING_FACTOR, z * _positive("settling_time", settling_time))
    )  # type: ignore[arg-type]
    kp, kd = mass * wn * wn, 2.0 * z * wn * mass - damping
    if not (math.isfinite(kp) and math.isfinite(kd)):
        raise InvalidInputError(
            f"settling_time, natural_frequency, damping_ratio, mass: the gains overflow "
            f"float64 (omega_n = {wn:g}, mass = {mass:g})"
        )
    return PDGains(kp=kp, kd=kd)


def _ratio(a: float, b: float) -> float:
    """a / b for the gain formulas; an underflowed denominator is a ValueError naming the inputs."""
    if b == 0.0 or not math.isfinite(a / b):
        raise InvalidInputError(
            f"settling_time, damping_ratio: zeta t_s = {b:g} is too small "
            "(the natural frequency overflows)"
        )
    return a / b


def critically_damped_gains(
    settling_time: float, mass: float = 1.0, damping: float = 0.0
) -> PDGains:
    """``kp``, ``kd`` for critically damped error dynamics with the book's 2% settling time.

    Both roots at ``s = -4 / t_s``: ``kp = mass (4/t_s)^2``, ``kd = 2 mass (4/t_s) - damping``
    (exercise 11.5(c): ``t_s = 0.1 s`` gives ``kp = 1600``, ``kd = 80``).
    """
    return second_order_gains(
        settling_time=settling_time, damping_ratio=1.0, mass=mass, damping=damping
    )


def pi_velocity_gains(settling_time: float, damping_ratio: float = 1.0) -> PDGains:
    """Gains of PI velocity control, ``e'' + kp e' + ki e = 0``: returned as ``PDGains(kp=ki, kd=kp)``.

    The PI error dynamics have the form of a mass-spring-damper with ``k = ki`` and ``b = kp``
    (book section 11.3.1): ``omega_n = sqrt(ki)``, ``zeta = kp / (2 sqrt(ki))``. The result's
    ``kp`` field is the integral gain ``ki`` and its ``kd`` field the proportional gain ``kp``;
    read it as ``g = pi_velocity_gains(...); Kp, Ki = g.kd, g.kp``.
    """
    return second_order_gains(settling_time=settling_time, damping_ratio=damping_ratio)


def pid_gains_from_poles(
    poles: Sequence[complex], mass: float = 1.0, damping: float = 0.0
) -> PIDGains:
    """PID gains placing the three roots of ``mass s^3 + (damping + kd) s^2 + kp s + ki`` at ``poles``.

    Examples
    --------
    >>> pid_gains_from_poles([-40, -40, -1])
    PIDGains(kp=1680.0, ki=1600.0, kd=81.0)
    """
    mass = _positive("mass", mass)
    damping = _args.real("damping", damping)
    p = _poles(poles)
    if p.size != 3:
        raise InvalidInputError(f"poles: expected 3 poles for a PID loop, got {p.size}")
    c = np.poly(p)
    if np.max(np.abs(c.imag)) > 1e-9 * np.max(np.abs(c)):
        raise InvalidInputError("poles: complex poles must come in conjugate pairs")
    c = c.real * mass
    return PIDGains(kp=float(c[2]), ki=float(c[3]), kd=float(c[1] - damping))
