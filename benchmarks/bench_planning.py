"""Sampling planners: mrkit (planning in Rust, collision checks in Rust) against OMPL from Python
(its RRTConnect, RRT*, PRM, with mrkit's checker as the state-validity callback, the way a
Python user combines them) on the same problems. Not a test; run with
`python benchmarks/bench_planning.py [--trials N] [--budget S] [--no-panda]
[--problems panda,maze] [--planners RRTConnect,PRM]`.

Problems: a 2-D maze (a 21 x 21 perfect maze on an occupancy grid), a 2-D narrow passage (a
wall with a gap 1 % of the width), and the Panda (example-robot-data, its collision meshes as
convex hulls, needs `trimesh`) among 20 random spheres and boxes, start and goal random free
configurations. Both libraries get the same start, goal, bounds and collision model (OMPL
calls the very checker mrkit plans with, through `in_collision`).

Segment checks. mrkit checks a segment on the grid of `segment_steps(a, b)` equally spaced
states (section 10.3: no point of the robot moves more than the checker's resolution between
two of them). On the Panda its answer is exactly that of checking every one of those states,
but it certifies them pair by pair (adaptive dynamic collision checking, Schwarzer, Saha and
Latombe 2005): a pair of shapes (a link and an obstacle, or two links) more than d_lo and d_hi
apart at two grid states, which can move at most D relative to each other along the whole
segment, is apart at every grid state between them when (hi - lo) D / N < d_lo + d_hi; spans
that are not certified are bisected for that pair alone, and a state is declared in collision
only by the exact test (the tests compare the answer with checking every state). OMPL checks
its own grid, `validSegmentCount` states spaced `resolution x maximum extent` apart in C-space;
the resolution is set so that OMPL checks as many states per unit of C-space distance as
mrkit's grid has (the median over random short segments), i.e. mrkit's guarantee is no coarser
than OMPL's. The "states" and "motions" columns are the median numbers of configurations
evaluated (mrkit: states whose forward kinematics were computed, start and goals included;
OMPL: calls of the callback) and of segments checked per query.

Printed per problem and planner: median and 90th-percentile wall time to the first solution
(RRT* runs its whole budget: its time is the budget), the success rate within the budget, the
median path length after smoothing (mrkit: `shortcut`, 200 attempts; OMPL: `simplifySolution`)
and OMPL's median time over mrkit's. No timing is asserted anywhere.
"""

from __future__ import annotations

import argparse
import os
import sys
import time

import numpy as np

from mrkit.planning import GridWorld, PointWorld, path_length, prm, rrt_connect, rrt_star, shortcut

try:
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
except ImportError:  # pragma: no cover
    ob = None


def maze(n: int = 21, seed: int = 0) -> np.ndarray:
    """A perfect maze (randomised depth-first search) on an n x n grid, n odd; True = wall."""
    rng = np.random.default_rng(seed)
    occ = np.ones((n, n), bool)
    stack = [(1, 1)]
    occ[1, 1] = False
    while stack:
        r, c = stack[-1]
        nbrs = [
            (r + dr, c + dc, r + dr // 2, c + dc // 2)
            for dr, dc in ((2, 0), (-2, 0), (0, 2), (0, -2))
            if 0 < r + dr < n - 1 and 0 < c + dc < n - 1 and occ[r + dr, c + dc]
        ]
        if not nbrs:
            stack.pop()
            continue
        r2, c2, rm, cm = nbrs[rng.integers(len(nbrs))]
        occ[rm, cm] = occ[r2, c2] = False
        stack.append((r2, c2))
    return occ


def problems(
    panda: bool,
) -> list[tuple[str, object, np.ndarray, list[tuple[np.ndarray, np.ndarray]]]]:
    out = []
    occ = maze()
    g = GridWorld(occ, cell=1.0, resolution=0.05)
    out.append(("2-D maze 21x21", g, g.bounds, [(np.array([1.5, 1.5]), np.array([19.5, 19.5]))]))
    w = PointWorld(
        [[0, 1], [0, 1]],
        boxes=[([0.48, 0.0], [0.52, 0.495]), ([0.48, 0.505], [0.52, 1.0])],
        resolution=0.002,
    )
    out.append(
        ("narrow passage (gap 1%)", w, w.bounds, [(np.array([0.1, 0.1]), np.array([0.9, 0.9]))])
    )
    if panda:
        try:
            out.append(panda_problem())
        except ModuleNotFoundError as e:
            print(f"Panda problem skipped: {e}")
    return out


def panda_problem():
    import sysconfig
    from pathlib import Path

    from scipy.spatial.transform import Rotation

    from mrkit.planning import CollisionChecker, Scene, sample_free

    robots = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
    rng = np.random.default_rng(0)
    scene = Scene()
    while len(scene) < 20:
        c = rng.uniform([-0.8, -0.8, 0.0], [0.8, 0.8, 1.1])
        if np.linalg.norm(c[:2]) < 0.25:
            continue
        if len(scene) % 2 == 0:
            scene.add_sphere(c, rng.uniform(0.03, 0.1))
        else:
            T = np.eye(4)
            T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
            T[:3, 3] = c
            scene.add_box(rng.uniform(0.04, 0.2, 3), T)
    checker = CollisionChecker.from_urdf(
        robots / "panda_description/urdf/panda.urdf",
        "panda_link0",
        "panda_hand",
        scene=scene,
        srdf=robots / "panda_description/srdf/panda.srdf",
    )
    q = sample_free(checker, 20, seed=1)
    return (
        "Panda, 20 obstacles",
        checker,
        checker.chain.joint_limits,
        [(q[2 * i], q[2 * i + 1]) for i in range(10)],
    )


def steps_per_unit(checker, bounds, rng) -> float:
    """The mrkit checker's segment checks per unit of C-space distance (median over random
    short segments)."""
    if not hasattr(checker, "_native") and not hasattr(checker, "_checker"):
        return float("nan")
    nat = getattr(checker, "_native", None) or checker._checker
    a = rng.uniform(bounds[:, 0], bounds[:, 1], (200, len(bounds)))
    d = rng.normal(size=a.shape)
    d *= 0.1 / np.linalg.norm(d, axis=1, keepdims=True)
    b = np.clip(a + d, bounds[:, 0], bounds[:, 1])
    return float(
        np.median(
            [nat.segment_steps(list(x), list(y)) / np.linalg.norm(y - x) for x, y in zip(a, b)]
        )
    )


def mrkit_run(name, checker, start, goal, budget, seed):
    plan = {"RRTConnect": rrt_connect, "RRT*": rrt_star, "PRM": prm}[name]
    t0 = time.perf_counter()
    r = plan(checker, start, goal, budget=budget, seed=seed)
    t = time.perf_counter() - t0
    counts = (getattr(r, "state_checks", np.nan), getattr(r, "motion_checks", np.nan))
    if not r.success:
        return t, False, np.nan, *counts
    return t, True, path_length(shortcut(checker, r.path, 200, seed=seed)), *counts


def ompl_run(name, checker, bounds, start, goal, budget, seed, resolution):
    n = len(bounds)
    space = ob.RealVectorStateSpace(n)
    b = ob.RealVectorBounds(n)
    for i in range(n):
        b.setLow(i, float(bounds[i, 0]))
        b.setHigh(i, float(bounds[i, 1]))
    space.setBounds(b)
    ss = og.SimpleSetup(space)
    buf = np.empty(n)
    calls = [0]

    def valid(s) -> bool:
        calls[0] += 1
        for i in range(n):
            buf[i] = s[i]
        return not checker.in_collision(buf)

    ss.setStateValidityChecker(valid)
    si = ss.getSpaceInformation()
    si.setStateValidityCheckingResolution(resolution)
    ou.RNG.setSeed(seed + 1)
    s, g = space.allocState(), space.allocState()
    for i in range(n):
        s[i], g[i] = float(start[i]), float(goal[i])
    ss.setStartAndGoalStates(s, g)
    ss.setPlanner({"RRTConnect": og.RRTConnect, "RRT*": og.RRTstar, "PRM": og.PRM}[name](si))
    t0 = time.perf_counter()
    ss.solve(budget)
    t = time.perf_counter() - t0
    counts = (calls[0], si.getMotionValidator().getCheckedMotionCount())
    if not ss.haveExactSolutionPath():
        return t, False, np.nan, *counts
    ss.simplifySolution()
    return t, True, ss.getSolutionPath().length(), *counts


def summary(rows):
    t = np.array([r[0] for r in rows])
    ok = np.array([r[1] for r in rows])
    ln = np.array([r[2] for r in rows])
    states = np.median([r[3] for r in rows])
    motions = np.median([r[4] for r in rows])
    return (
        np.median(t),
        np.percentile(t, 90),
        ok.mean(),
        np.nanmedian(ln) if ok.any() else np.nan,
        states,
        motions,
    )


def row(s) -> str:
    """median, p90, success, length, median state checks and motion checks per plan."""
    return f"{s[0]:>10.4f}{s[1]:>10.4f}{s[2]:>9.0%}{s[3]:>9.3f}{s[4]:>9.0f}{s[5]:>9.0f}"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=10)
    ap.add_argument("--budget", type=float, default=1.0)
    ap.add_argument("--rrtstar-budget", type=float, default=0.5)
    ap.add_argument("--no-panda", action="store_true")
    ap.add_argument(
        "--problems", default="", help="comma-separated substrings of problem titles (default: all)"
    )
    ap.add_argument(
        "--planners", default="RRTConnect,RRT*,PRM", help="comma-separated planner names"
    )
    a = ap.parse_args()
    wanted = [w.strip().lower() for w in a.problems.split(",") if w.strip()]
    print(
        f"{os.cpu_count()} CPUs; budget {a.budget} s (RRT*: {a.rrtstar_budget} s); {a.trials} trials"
    )
    if ob is None:
        print("ompl is not installed: mrkit only")
    rng = np.random.default_rng(0)
    for title, checker, bounds, queries in problems(not a.no_panda):
        if wanted and not any(w in title.lower() for w in wanted):
            continue
        bounds = np.asarray(bounds, float)
        extent = float(np.linalg.norm(bounds[:, 1] - bounds[:, 0]))
        spu = steps_per_unit(checker, bounds, rng)
        res = 1.0 / (spu * extent)
        print(f"\n{title}: OMPL resolution {res:.2e} of the extent ({spu:.0f} checks per unit)")
        print(
            f"  {'planner':<11}{'library':<7}{'median s':>10}{'p90 s':>10}{'success':>9}"
            f"{'length':>9}{'states':>9}{'motions':>9}{'OMPL/mrkit':>12}"
        )
        for name in a.planners.split(","):
            budget = a.rrtstar_budget if name == "RRT*" else a.budget
            res_m, res_o = [], []
            for k in range(a.trials):
                s, g = queries[k % len(queries)]
                res_m.append(mrkit_run(name, checker, s, g, budget, k))
                if ob is not None:
                    res_o.append(ompl_run(name, checker, bounds, s, g, budget, k, res))
            sm = summary(res_m)
            print(f"  {name:<11}{'mrkit':<7}{row(sm)}")
            if res_o:
                so = summary(res_o)
                print(f"  {'':<11}{'OMPL':<7}{row(so)}{so[0] / sm[0]:>12.1f}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
