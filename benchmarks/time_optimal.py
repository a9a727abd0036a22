"""Time-optimal time scaling: mrkit (book's bang-bang algorithm, Rust, RNEA along the path)
against TOPP-RA on the same 2R arm, spline paths (not-a-knot, and rest-to-rest through
JointPath.through) and torque limits.

Run: .venv/bin/python benchmarks/time_optimal.py
TOPP-RA gets the arm's closed-form inverse dynamics as a Python function (its usual interface);
mrkit computes m(s), c(s), g(s) by RNEA in Rust. Times are the median of several runs.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np
from scipy.interpolate import CubicSpline

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

import toppra
import toppra.algorithm as ta
import toppra.constraint as tc

import _twolink as tl
import mrkit.trajectory as tr

toppra.setup_logging("WARNING")


def median_time(f, repeat: int = 5) -> tuple[float, object]:
    ts, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = f()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts)), out


def main() -> None:
    chain = tl.chain()
    tau = np.array([40.0, 15.0])
    rng = np.random.default_rng(1)
    rows = []
    for seed in range(7):
        way = np.cumsum(rng.normal(size=(5, 2)), axis=0)
        ss = np.linspace(0, 1, len(way))
        path = tr.JointPath.from_scipy(CubicSpline(ss, way))
        prob = tr.TimeOptimalProblem.for_chain(chain, path, tau, g=tl.GRAVITY)
        for grid in (1000, 2000):
            tm, r = median_time(lambda: prob.solve(grid))
            cons = [
                tc.JointTorqueConstraint(
                    tl.inverse_dynamics,
                    np.stack([-tau, tau], 1),
                    np.zeros(2),
                    discretization_scheme=tc.DiscretizationType.Interpolation,
                )
            ]
            inst = lambda: ta.TOPPRA(
                cons,
                toppra.SplineInterpolator(ss, way),
                gridpoints=np.linspace(0, 1, grid + 1),
            ).compute_trajectory(0, 0)
            tt, j = median_time(inst, 3)
            rows.append((seed, grid, r.total_time, j.duration, tm, tt))
    # Rest-to-rest paths (theta' = 0 at both ends): JointPath.through, the clamped spline that
    # TOPP-RA is given too.
    for seed in range(3):
        way = np.cumsum(rng.normal(size=(4, 2)), axis=0)
        ss = np.linspace(0, 1, len(way))
        prob = tr.TimeOptimalProblem.for_chain(chain, tr.JointPath.through(way), tau, g=tl.GRAVITY)
        for grid in (1000, 2000):
            tm, r = median_time(lambda: prob.solve(grid))
            cons = [
                tc.JointTorqueConstraint(
                    tl.inverse_dynamics,
                    np.stack([-tau, tau], 1),
                    np.zeros(2),
                    discretization_scheme=tc.DiscretizationType.Interpolation,
                )
            ]
            inst = lambda: ta.TOPPRA(
                cons,
                toppra.SplineInterpolator(ss, way, bc_type="clamped"),
                gridpoints=np.linspace(0, 1, grid + 1),
            ).compute_trajectory(0, 0)
            tt, j = median_time(inst, 3)
            rows.append((f"r{seed}", grid, r.total_time, j.duration, tm, tt))
    # A path that nearly stops in joint space (theta'(1/2) = 1e-4 (1, 1)): the solver's fallback.
    sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))
    from test_time_optimal import near_stop_path

    pp = near_stop_path(1e-4)
    ss = np.linspace(0, 1, 41)
    way = pp(ss)
    prob = tr.TimeOptimalProblem.for_chain(chain, tr.JointPath.from_scipy(pp), tau, g=tl.GRAVITY)
    for grid in (1000, 2000):
        tm, r = median_time(lambda: prob.solve(grid))
        cons = [
            tc.JointTorqueConstraint(
                tl.inverse_dynamics,
                np.stack([-tau, tau], 1),
                np.zeros(2),
                discretization_scheme=tc.DiscretizationType.Interpolation,
            )
        ]
        inst = lambda: ta.TOPPRA(
            cons,
            toppra.SplineInterpolator(ss, way),
            gridpoints=np.linspace(0, 1, grid + 1),
        ).compute_trajectory(0, 0)
        tt, j = median_time(inst, 3)
        rows.append(("stop", grid, r.total_time, j.duration, tm, tt))
    # A path whose tangent nearly vanishes at the end (theta'(1) = 1e-6 (0.6, 0.8)): implicit
    # (constant-s-ddot) steps in the backward pass.
    from test_time_optimal import tiny_tangent_path

    pp = tiny_tangent_path([0.3, 0.5], [0.4, -0.3], 1e-6 * np.array([0.6, 0.8]), True)
    way = pp(ss)
    prob = tr.TimeOptimalProblem.for_chain(chain, tr.JointPath.from_scipy(pp), tau, g=tl.GRAVITY)
    for grid in (1000, 2000):
        tm, r = median_time(lambda: prob.solve(grid))
        cons = [
            tc.JointTorqueConstraint(
                tl.inverse_dynamics,
                np.stack([-tau, tau], 1),
                np.zeros(2),
                discretization_scheme=tc.DiscretizationType.Interpolation,
            )
        ]
        inst = lambda: ta.TOPPRA(
            cons,
            toppra.SplineInterpolator(ss, way),
            gridpoints=np.linspace(0, 1, grid + 1),
        ).compute_trajectory(0, 0)
        tt, j = median_time(inst, 3)
        rows.append(("tiny", grid, r.total_time, j.duration, tm, tt))
    print(
        f"{'path':>4} {'grid':>5} {'T mrkit':>10} {'T toppra':>10} {'ΔT':>9} {'mrkit ms':>9} {'toppra ms':>9} {'speed-up':>8}"
    )
    for seed, grid, a, b, tm, tt in rows:
        print(
            f"{seed:>4} {grid:>5} {a:10.6f} {b:10.6f} {100 * (a / b - 1):8.3f}% {1e3 * tm:9.2f} {1e3 * tt:9.2f} {tt / tm:8.1f}"
        )
    tms = np.array([r[4] for r in rows])
    tts = np.array([r[5] for r in rows])
    print(
        f"median speed-up {np.median(tts / tms):.1f}x; worst ΔT {max(100 * (r[2] / r[3] - 1) for r in rows):+.3f}%"
    )


if __name__ == "__main__":
    main()
