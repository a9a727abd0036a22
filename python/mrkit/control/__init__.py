"""mrkit.control: robot control (book chapter 11).

:mod:`mrkit.control.analysis` analyses linear error dynamics: roots, natural frequency, damping
ratio, overshoot, settling time, steady-state error and step responses; it re-exports
:mod:`~mrkit.control.routh_hurwitz` (exact stability), :mod:`~mrkit.control.gain_design` and
:mod:`~mrkit.control.root_locus` (exact root-locus events, branches). :mod:`mrkit.control.controllers` holds the controllers
(joint P/PI velocity, PID, PD plus gravity, computed torque; task-space velocity and computed
torque; force, hybrid motion-force and impedance control), :mod:`mrkit.control.simulate` the
closed-loop simulation and :mod:`mrkit.control.plot` its plots. Their names are re-exported here.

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
from .controllers import (
    ComputedTorque,
    Controller,
    ForceControl,
    HybridMotionForce,
    Impedance,
    JointPID,
    JointVelocityPI,
    PDGravity,
    ReferenceSample,
    State,
    TaskComputedTorque,
    TaskVelocityPI,
)
from .plot import plot_joint_tracking, plot_tracking
from .simulate import Reference, SimulationLog, simulate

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
    "ComputedTorque",
    "Controller",
    "ForceControl",
    "HybridMotionForce",
    "Impedance",
    "JointPID",
    "JointVelocityPI",
    "PDGravity",
    "ReferenceSample",
    "State",
    "TaskComputedTorque",
    "TaskVelocityPI",
    "Reference",
    "SimulationLog",
    "simulate",
    "plot_tracking",
    "plot_joint_tracking",
]
