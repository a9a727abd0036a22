"""Closed-loop simulation timings of mrkit.control.simulate (chapter 11): the library controllers
(their core laws in the Rust plant loop), a user-written controller (a Python callable called
from the same loop) and the drop-in's SimulateControl, on the UR5.

Run: ``python benchmarks/controllers.py`` (prints microseconds per control step, best of 5).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

import mrkit
import mrkit.modern_robotics as mr
from mrkit import se3
from mrkit.control import (
    ComputedTorque,
    ForceControl,
    Impedance,
    JointVelocityPI,
    Reference,
    TaskComputedTorque,
    TaskVelocityPI,
    simulate,
)

TH0 = np.array([0.3, -0.9, 1.1, -0.6, -1.2, 0.4])
DT = 1e-3


def best(fn: Callable[[], Any], steps: int, repeats: int = 5) -> float:
    """Best wall time over ``repeats`` runs, in microseconds per control step."""
    fn()
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return 1e6 * min(out) / steps


def main() -> None:
    ur5 = mrkit.robots.ur5()
    wrong = mrkit.OpenChain(ur5.M, ur5.Slist, ur5.Mlist, 1.2 * np.asarray(ur5.Glist))
    N = 2000
    joint = Reference.setpoint(TH0 + 0.1, N)
    X = np.repeat((ur5.fk(TH0) @ se3.exp([0.05, -0.04, 0.03, 0.01, 0.02, -0.015]))[None], N, 0)
    task = Reference(X=X, F=np.zeros((N, 6)))
    ct = ComputedTorque(wrong, 100.0, 10.0, 20.0)

    def user(t: float, state: Any, ref: Any) -> np.ndarray:
        return 50.0 * (ref.theta - state.theta) - 10.0 * state.dtheta

    cases: list[tuple[str, Callable[[], Any], int]] = [
        ("ComputedTorque, rk4", lambda: simulate(ur5, ct, joint, DT), N),
        (
            "JointVelocityPI",
            lambda: simulate(ur5, JointVelocityPI(20.0, 5.0, n=6), joint, DT),
            N,
        ),
        (
            "TaskComputedTorque, rk4",
            lambda: simulate(ur5, TaskComputedTorque(wrong, 100, 0, 20), task, DT, theta0=TH0),
            N,
        ),
        (
            "TaskVelocityPI",
            lambda: simulate(ur5, TaskVelocityPI(ur5, 20.0), task, DT, theta0=TH0),
            N,
        ),
        (
            "ForceControl, rk4",
            lambda: simulate(ur5, ForceControl(wrong, 1.0, kv=5.0), task, DT, theta0=TH0),
            N,
        ),
        (
            "Impedance, rk4",
            lambda: simulate(ur5, Impedance(wrong, 200.0, 30.0), task, DT, theta0=TH0),
            N,
        ),
        ("user callable (PD), rk4", lambda: simulate(ur5, user, joint, DT), N),
    ]
    S, Mlist, Glist = ur5.Slist, np.asarray(ur5.Mlist), np.asarray(ur5.Glist)
    thd = np.tile(TH0 + 0.1, (N, 1))
    z = np.zeros((N, 6))
    cases.append(
        (
            "drop-in SimulateControl",
            lambda: mr.SimulateControl(
                TH0,
                np.zeros(6),
                [0, 0, -9.81],
                z,
                Mlist,
                Glist,
                S,
                thd,
                z,
                z,
                [0, 0, -9.81],
                Mlist,
                1.2 * Glist,
                100,
                10,
                20,
                DT,
                4,
            ),
            N,
        )
    )
    for name, fn, steps in cases:
        print(f"{name:32s} {best(fn, steps):8.2f} us/step")


if __name__ == "__main__":
    main()
