"""Per-call times of the closed-chain kinematics (book chapter 7) from Python (not a test; run
with `python benchmarks/closed_chains.py`): Stewart-Gough IK and Newton FK (single calls and
batches solved in Rust), the multi-start FK search, 3xRPR all-modes FK, four-bar and Delta.
Medians of repeated single calls; no timing is asserted anywhere.
"""

from __future__ import annotations

import time

import numpy as np

from mrkit import se3
from mrkit.closed_chains import Delta, FourBar, StewartGough, ThreeRPR


def median(f, args, k=2000):
    ts = []
    for i in range(k):
        a = args[i % len(args)]
        t0 = time.perf_counter()
        f(*a)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def per_item(f, n):
    t0 = time.perf_counter()
    f()
    return (time.perf_counter() - t0) / n


def row(label, seconds, extra=""):
    print(f"  {label:<42} {seconds * 1e6:9.2f} us {extra}")


def main() -> None:
    rng = np.random.default_rng(0)
    sg = StewartGough.symmetric(1.0, 0.6)
    N = 10_000
    xi = rng.uniform(-0.2, 0.2, (N, 6))
    xi[:, 5] += 1.0
    T = se3.exp(xi)
    L = sg.ik(T)
    near = T @ se3.exp(rng.normal(0, 0.02, (N, 6)))
    print("Stewart-Gough (6xUPS)")
    row("IK, single call", median(sg.ik, [(t,) for t in T[:500]]))
    row("IK, batch of 10,000 (per pose)", per_item(lambda: sg.ik(T), N))
    r = sg.fk(L, near)
    row(
        "Newton FK, nearby guess, single call",
        median(sg.fk, list(zip(L[:500], near[:500]))),
        f"(median {np.median(r.iterations):.0f} iterations, {r.converged.mean() * 100:.1f}% converged)",
    )
    row("Newton FK, batch of 10,000 (per pose)", per_item(lambda: sg.fk(L, near), N))
    home = sg.home()
    r = sg.fk(L, home)
    row(
        "Newton FK from the home pose, single call",
        median(sg.fk, [(l, home) for l in L[:500]]),
        f"(median {np.median(r.iterations):.0f} iterations, {r.converged.mean() * 100:.1f}% converged)",
    )
    t0 = time.perf_counter()
    s = sg.fk_solutions(L[0], starts=200)
    row("fk_solutions, 200 starts", time.perf_counter() - t0, f"({s.count} distinct solutions)")

    print("3xRPR")
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
    poses = np.column_stack([rng.uniform(-np.pi, np.pi, 500), rng.uniform(0, 3, (500, 2))])
    lengths = m.ik(poses)
    row("fk_all (every assembly mode), single call", median(m.fk_all, [(x,) for x in lengths]))
    print("Four-bar")
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    th = rng.uniform(-np.pi, np.pi, N)
    row("fk (both branches), batch of 10,000 (per angle)", per_item(lambda: fb.fk(th), N))
    print("Delta")
    d = Delta(0.2, 0.05, 0.3, 0.8)
    p = np.column_stack([rng.uniform(-0.1, 0.1, (N, 2)), rng.uniform(-0.7, -0.6, N)])
    row("IK, batch of 10,000 (per position)", per_item(lambda: d.ik(p), N))
    ths = d.ik(p[:500])
    row("FK (both solutions), single call", median(d.fk, [(t,) for t in ths]))


if __name__ == "__main__":
    main()
