"""Per-target times of closed-form IK from Python (book section 6.1): the UR5's
`OpenChain.ik_all` (all up to 8 solutions), single calls and a batch, and `OpenChain.ik` from a
nearby guess with ``method="auto"`` (the closed-form solution nearest to the guess) against
``method="numerical"``, on the UR5 and the iiwa, all in one run so that the ratios are
comparable on a loaded machine. Not a test: run with `python benchmarks/ik_closed_form.py`.
Medians of repeated single calls (CPU time, `time.process_time_ns` over blocks of calls); no
timing is asserted anywhere.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from mrkit import robots


def per_call(
    f: Callable[[Any], object], args: Sequence[Any], block: int = 200, reps: int = 15
) -> float:
    """Median over `reps` blocks of the CPU time per call of `f` (seconds)."""
    ts = []
    for r in range(reps):
        t0 = time.process_time_ns()
        for i in range(block):
            f(args[(r * block + i) % len(args)])
        ts.append((time.process_time_ns() - t0) / block)
    return float(np.median(ts)) * 1e-9


def interleaved(
    fs: dict[str, Callable[[Any], object]], args: Sequence[Any], block: int = 100, reps: int = 31
) -> dict[str, float]:
    """:func:`per_call` of every function of `fs`, their blocks alternating (the load drifts)."""
    ts: dict[str, list[float]] = {k: [] for k in fs}
    for r in range(reps):
        for k, f in fs.items():
            ts[k].append(per_call(f, args[r * block % len(args) :], block=block, reps=1))
    return {k: float(np.median(v)) for k, v in ts.items()}


def main() -> None:
    ur5 = robots.ur5()
    rng = np.random.default_rng(0)
    th = rng.uniform(-np.pi, np.pi, (1000, 6))
    T = ur5.fk(th)
    single = per_call(ur5.ik_all, list(T))
    batched = min(per_call(ur5.ik_all, [T], block=1, reps=5) for _ in range(3)) / len(T)
    mean_k = np.mean([len(s) for s in ur5.ik_all(T)])
    print(
        f"UR5 ik_all, single target      : {single * 1e6:8.2f} us ({mean_k:.2f} solutions on average)"
    )
    print(f"UR5 ik_all, batch of {len(T)}     : {batched * 1e6:8.2f} us per target")
    for name, chain in [("UR5 ", ur5), ("iiwa", robots.iiwa())]:
        n = chain.dof
        q = rng.uniform(-1.5, 1.5, (500, n))
        targets = list(chain.fk(q))
        # Guesses 0.05 rad away in every joint: "from a nearby guess".
        pairs = list(zip(targets, q + 0.05, strict=True))
        times = interleaved(
            {m: (lambda a, m=m: chain.ik(a[0], a[1], method=m)) for m in ("numerical", "auto")},
            pairs,
        )
        print(
            f"{name} ik from a nearby guess    : numerical {times['numerical'] * 1e6:7.2f} us,"
            f" auto (closed form) {times['auto'] * 1e6:7.2f} us,"
            f" ratio auto/numerical {times['auto'] / times['numerical']:.2f}"
        )


if __name__ == "__main__":
    main()
