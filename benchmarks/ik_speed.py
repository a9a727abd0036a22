"""Median IK solve time of mrkit.OpenChain.ik on the book's UR5 and the exercises' KUKA iiwa,
beside the reference IKinBody (not a test; run with `python benchmarks/ik_speed.py`).

Cases: a nearby guess (truth + N(0, 0.05) rad), a random guess (uniform in the +-pi limits),
single calls from Python and a batch of targets solved in Rust.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import modern_robotics as ref

from kinematics_robots import iiwa, ur5


def median_single(chain, T, guess, k=500):
    ts = []
    for i in range(k):
        t0 = time.perf_counter()
        chain.ik(T[i], guess[i])
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main() -> None:
    rng = np.random.default_rng(0)
    for name, chain in (("UR5", ur5()), ("iiwa", iiwa())):
        n = chain.dof
        N = 10_000
        truth = rng.uniform(-np.pi, np.pi, (N, n))
        T = chain.fk(truth)
        near = truth + rng.normal(0, 0.05, truth.shape)
        rand = rng.uniform(-np.pi, np.pi, (N, n))
        print(f"{name} ({n} joints)")
        for label, guess in (("nearby guess", near), ("random guess", rand)):
            single = median_single(chain, T, guess)
            t0 = time.perf_counter()
            r = chain.ik(T, guess)
            batch = (time.perf_counter() - t0) / N
            print(
                f"  {label}: median single call {single * 1e6:7.1f} us, batch mean {batch * 1e6:6.1f} us/target,"
                f" success {r.converged.mean() * 100:.2f}%, median iterations {np.median(r.iterations):.0f}"
            )
        M = chain.M
        B = chain.Blist
        ts, ok = [], 0
        for i in range(300):
            t0 = time.perf_counter()
            th, s = ref.IKinBody(B, M, T[i], rand[i], 1e-6, 1e-6)
            ts.append(time.perf_counter() - t0)
            ok += s
        print(
            f"  reference IKinBody, random guess: median {np.median(ts) * 1e6:7.1f} us,"
            f" success {ok / 3:.1f}%"
        )


if __name__ == "__main__":
    main()
