"""Per-target times of the UR5's closed-form IK (`OpenChain.ik_all`, all up to 8 solutions,
book section 6.1) from Python, single calls and a batch, against the numerical `OpenChain.ik`
(one solution from a random start). Not a test: run with `python benchmarks/ik_closed_form.py`.
Medians of repeated single calls; no timing is asserted anywhere.
"""

from __future__ import annotations

import time

import numpy as np

from mrkit import robots


def median(f, args, k=2000):
    ts = []
    for i in range(k):
        a = args[i % len(args)]
        t0 = time.perf_counter()
        f(a)
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main() -> None:
    chain = robots.ur5()
    rng = np.random.default_rng(0)
    th = rng.uniform(-np.pi, np.pi, (1000, 6))
    T = chain.fk(th)
    single = median(chain.ik_all, list(T))
    batched = np.inf
    for _ in range(5):
        t0 = time.perf_counter()
        sols = chain.ik_all(T)
        batched = min(batched, (time.perf_counter() - t0) / len(T))
    numeric = median(lambda t: chain.ik(t, th[0] * 0.0, method="numerical"), list(T), k=300)
    nearest = median(lambda t: chain.ik(t, th[0] * 0.0), list(T), k=2000)
    mean_k = np.mean([len(s) for s in sols])
    print(
        f"UR5 ik_all, single target      : {single * 1e6:8.1f} us ({mean_k:.2f} solutions on average)"
    )
    print(f"UR5 ik_all, batch of {len(T)}     : {batched * 1e6:8.1f} us per target")
    print(f"UR5 numerical ik, single target: {numeric * 1e6:8.1f} us (one solution)")
    print(f"UR5 ik (closed form, nearest)  : {nearest * 1e6:8.1f} us (one solution)")


if __name__ == "__main__":
    main()
