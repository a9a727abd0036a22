#!/usr/bin/env python3
"""Analytical derivatives of dynamics (issue 20): mrkit against Pinocchio from Python, in one run.

    .venv/bin/python benchmarks/derivatives.py [--quick]

For the UR5 and the 7-joint iiwa of ``benchmarks/robots.py`` (built identically in both), checks
that ``OpenChain.rnea_derivatives`` / ``aba_derivatives`` agree with Pinocchio's
``computeRNEADerivatives`` / ``computeABADerivatives`` (and stops if not), then prints the
per-call time of each and the ratio mrkit / Pinocchio, plus a batched mrkit call (per element).
The two sides of a row are timed in alternation (a calibrated timeit loop of one, then of the
other, repeated), each time the fastest of its rounds, and single calls are timed in the calling
thread's CPU time (``time.thread_time``: neither side releases the GIL or starts threads), so
that on a shared machine time spent descheduled counts for neither side; the batched call runs
on rayon's threads and is timed by the wall clock. No timing is asserted.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
import timeit
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import pinocchio as pin

import robots

G = np.array([0.0, 0.0, -9.81])


def per_call(fns, budget: float, repeats: int, timer=time.thread_time) -> list[float]:
    """Seconds per call of each of ``fns`` by ``timer``: calibrated timeit loops run in turn,
    ``repeats`` rounds, the fastest round of each."""
    timers = [timeit.Timer(f, timer=timer) for f in fns]
    numbers = [max(1, int(t.autorange()[0] * budget / (0.2 * repeats))) for t in timers]
    best = [float("inf")] * len(fns)
    for _ in range(repeats):
        for k, (t, number) in enumerate(zip(timers, numbers)):
            best[k] = min(best[k], t.timeit(number) / number)
    return best


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    budget, repeats = (0.05, 5) if args.quick else (0.5, 50)
    rng = np.random.default_rng(0)
    print(
        f"{'robot':6} {'operation':18} {'mrkit us':>10} {'pinocchio us':>13} {'ratio':>7}  max |diff|"
    )
    for name in ("ur5", "iiwa"):
        r = robots.build(name)
        model, data, chain, n = r.pin_model, r.pin_data, r.chain, r.n
        model.gravity = pin.Motion(G, np.zeros(3))
        q, v, a = rng.uniform(-2, 2, (3, n))
        dq, dv = chain.rnea_derivatives(q, v, a, g=G)
        pq, pv, _ = pin.computeRNEADerivatives(model, data, q, v, a)
        err_r = max(np.abs(dq - pq).max(), np.abs(dv - pv).max())
        aq, av, mi = chain.aba_derivatives(q, v, a, g=G)
        pq, pv, pm = pin.computeABADerivatives(model, data, q, v, a)
        pm = np.triu(pm) + np.triu(pm, 1).T
        err_a = max(np.abs(aq - pq).max(), np.abs(av - pv).max(), np.abs(mi - pm).max())
        if max(err_r, err_a) > 1e-8:
            raise SystemExit(f"{name}: mrkit and Pinocchio disagree ({err_r:.2e}, {err_a:.2e})")
        rows = [
            (
                "rnea_derivatives",
                lambda: chain.rnea_derivatives(q, v, a, g=G),
                lambda: pin.computeRNEADerivatives(model, data, q, v, a),
                err_r,
            ),
            (
                "aba_derivatives",
                lambda: chain.aba_derivatives(q, v, a, g=G),
                lambda: pin.computeABADerivatives(model, data, q, v, a),
                err_a,
            ),
        ]
        for op, f_mr, f_pin, err in rows:
            t_mr, t_pin = (t * 1e6 for t in per_call([f_mr, f_pin], budget, repeats))
            print(f"{name:6} {op:18} {t_mr:10.2f} {t_pin:13.2f} {t_mr / t_pin:7.2f}  {err:.1e}")
        Q, V, A = rng.uniform(-2, 2, (3, 1000, n))
        (t_b,) = per_call(
            [lambda: chain.rnea_derivatives(Q, V, A, g=G)], budget, repeats, time.perf_counter
        )
        t_b *= 1e3
        print(
            f"{name:6} {'rnea_deriv. x1000':18} {t_b:10.2f} {'':>13} {'':>7}  (us per element, batched)"
        )


if __name__ == "__main__":
    main()
