"""Collision checks of the Panda (example-robot-data, its collision meshes as convex hulls, the
SRDF's disabled pairs) among 20 random spheres and boxes: mrkit against Pinocchio's collision
module (coal) on the same solids and pairs. Not a test; run with
`python benchmarks/bench_collision.py`. No timing is asserted anywhere.

Printed (CPU time of the calling thread, best of 5, so that other processes on a shared
machine do not count; the 10⁵ batch also in wall time): µs per check from Python (one call per configuration), µs per check inside one
batched call (one thread), the time of 10⁵ configurations in one batched call (all cores), and
the same through Pinocchio (`computeCollisions`, stopping at the first collision, which also
updates the geometry placements, as mrkit does).
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests"))

import pinocchio as pin

from test_planning_collision_pinocchio import (
    LOWER,
    UPPER,
    coal_panda,
    panda_checker,
    random_obstacles,
)


def best_of(f, repeat=5, clock=time.thread_time):
    """The best of ``repeat`` runs of ``f`` on ``clock``: this thread's CPU time by default
    (the machines are shared: wall time counts the other processes' turns too)."""
    ts = []
    for _ in range(repeat):
        t0 = clock()
        f()
        ts.append(clock() - t0)
    return min(ts)


def main() -> None:
    rng = np.random.default_rng(0)
    scene = random_obstacles(rng, 20)
    checker = panda_checker(scene)
    model, geom, _ = coal_panda(checker, scene)
    data, gdata = model.createData(), geom.createData()
    print(
        f"Panda: {len(checker.shape_links)} collision shapes, {len(scene)} obstacles, "
        f"{len(checker.self_pairs)} self pairs; coal: {len(geom.collisionPairs)} pairs; "
        f"{os.cpu_count()} CPUs"
    )
    qs = rng.uniform(LOWER, UPPER, (100_000, 7))
    hit = checker.in_collision(qs)
    free = qs[~hit][:2000]
    print(f"random configurations in collision: {hit.mean():.1%}")

    def coal_check(q):
        return pin.computeCollisions(model, data, geom, gdata, q, True)

    assert [coal_check(q) for q in qs[:500]] == hit[:500].tolist()  # same verdicts

    rows = []
    for label, sample in (("random configurations", qs[:2000]), ("free configurations", free)):
        m_py = best_of(lambda: [checker.in_collision(q) for q in sample]) / len(sample)
        small = sample[:1000]  # below the threshold for threads: one thread
        m_batch = best_of(lambda: checker.in_collision(small)) / len(small)
        c_py = best_of(lambda: [coal_check(q) for q in sample]) / len(sample)
        rows.append((label, m_py, m_batch, c_py))
    print(
        f"\n{'µs per check':<24}{'mrkit call':>12}{'mrkit batch':>13}{'coal call':>11}{'ratio':>8}"
    )
    for label, m_py, m_batch, c_py in rows:
        print(
            f"{label:<24}{m_py * 1e6:12.2f}{m_batch * 1e6:13.2f}{c_py * 1e6:11.2f}"
            f"{c_py / m_batch:7.1f}x"
        )
    t_wall = best_of(lambda: checker.in_collision(qs), repeat=3, clock=time.perf_counter)
    t_cpu = best_of(lambda: checker.in_collision(qs), repeat=3, clock=time.process_time)
    t_coal = best_of(lambda: [coal_check(q) for q in qs[:20_000]], repeat=1) * 5
    print(
        f"\n10^5 configurations, one batched call: mrkit {t_wall:.3f} s wall, {t_cpu:.3f} s CPU "
        f"(all threads; load average {os.getloadavg()[0]:.1f}); coal one call each "
        f"(extrapolated from 2*10^4): {t_coal:.2f} s CPU ({t_coal / t_cpu:.0f}x)"
    )
    d_m = best_of(lambda: [checker.distance(q) for q in free[:500]]) / 500

    def coal_dist(q):
        pin.computeDistances(model, data, geom, gdata, q)

    d_c = best_of(lambda: [coal_dist(q) for q in free[:500]]) / 500
    print(
        f"minimum distance (free configurations): mrkit {d_m * 1e6:.1f} µs, coal {d_c * 1e6:.1f} µs"
    )


if __name__ == "__main__":
    main()
