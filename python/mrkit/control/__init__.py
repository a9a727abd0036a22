"""mrkit.control: robot control (book chapter 11).

:mod:`mrkit.control.analysis` analyses linear error dynamics: roots, stability (Routh-Hurwitz),
natural frequency, damping ratio, overshoot, settling time, steady-state error, gain design, exact
root-locus events and step responses. Its names are re-exported here.

Importing this package is cheap: SymPy, python-control and matplotlib are imported only by the
functions that need them.
"""

from __future__ import annotations

from .analysis import (
    ErrorDynamics,
    LocusPoint,
    PDGains,
    PIDGains,
    RootLocusEvents,
    RouthHurwitz,
    critically_damped_gains,
    damping_ratio_from_overshoot,
    pi_velocity_gains,
    pid_gains_from_poles,
    plot_root_locus,
    plot_step_response,
    root_locus,
    root_locus_events,
    routh_hurwitz,
    second_order_gains,
    stable_gain_range,
    step_metrics,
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
