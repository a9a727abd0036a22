"""Sampling planners (book section 10.5): paths re-checked densely by an independent NumPy
test at a finer step than the planners used, seeds, budgets, goal forms and bad input."""

import itertools
import time

import numpy as np
import pytest

import mrkit
from mrkit.planning import PlanarArm, PointWorld, prm, prm_star, rrt, rrt_connect, rrt_star

PLANNERS = {
    "rrt": rrt,
    "rrt_connect": rrt_connect,
    "rrt_star": rrt_star,
    "rrt_star_radius": lambda *a, **k: rrt_star(*a, connect="radius", **k),
    "prm": prm,
    "prm_radius": lambda *a, **k: prm(*a, connect="radius", radius=0.15, **k),
    "prm_star": prm_star,
    "prm_star_radius": lambda *a, **k: prm_star(*a, connect="radius", **k),
}

BALLS = [([0.3, 0.3], 0.12), ([0.5, 0.7], 0.15), ([0.7, 0.35], 0.14), ([0.5, 0.5], 0.08)]


def world():
    return PointWorld([[0, 1], [0, 1]], balls=BALLS, boxes=[([0.85, 0.0], [0.9, 0.6])])


def free_dense(path, step):
    """Independent check: every point every `step` along the path outside every obstacle."""
    for a, b in itertools.pairwise(path):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        q = a + np.linspace(0, 1, k + 1)[:, None] * (b - a)
        for c, r in BALLS:
            if np.any(np.linalg.norm(q - c, axis=1) <= r):
                return False
        if np.any((q[:, 0] >= 0.85) & (q[:, 0] <= 0.9) & (q[:, 1] <= 0.6)):
            return False
    return True


@pytest.mark.parametrize("name", PLANNERS)
def test_paths_are_free_when_rechecked_densely(name):
    w = world()
    for seed in range(5):
        r = PLANNERS[name](w, [0.05, 0.05], [0.95, 0.95], budget=None, iterations=4000, seed=seed)
        assert r.success, (name, seed)
        assert r.path[0].tolist() == [0.05, 0.05] and r.path[-1].tolist() == [0.95, 0.95]
        assert free_dense(r.path, w.resolution / 20), (name, seed)
        seg = np.linalg.norm(np.diff(r.path, axis=0), axis=1).sum()
        assert r.cost == pytest.approx(seg)
        assert r.cost >= np.hypot(0.9, 0.9) - 1e-12


@pytest.mark.parametrize("name", PLANNERS)
def test_seeds_reproduce(name):
    w = world()
    kw = dict(budget=None, iterations=1500)
    a = PLANNERS[name](w, [0.05, 0.05], [0.95, 0.95], seed=11, **kw)
    b = PLANNERS[name](w, [0.05, 0.05], [0.95, 0.95], seed=11, **kw)
    c = PLANNERS[name](w, [0.05, 0.05], [0.95, 0.95], seed=12, **kw)
    np.testing.assert_array_equal(a.path, b.path)
    np.testing.assert_array_equal(a.vertices, b.vertices)
    assert a.path.shape != c.path.shape or not np.array_equal(a.path, c.path)


@pytest.mark.parametrize("name", ["rrt_star", "rrt_star_radius", "prm_star", "prm_star_radius"])
def test_optimal_planners_improve_with_the_budget(name):
    w = world()
    budgets = [300, 1000, 4000]
    costs = np.array(
        [
            [
                PLANNERS[name](
                    w, [0.05, 0.05], [0.95, 0.95], budget=None, iterations=n, seed=s
                ).cost
                for n in budgets
            ]
            for s in range(8)
        ]
    )
    # same seed, more iterations: the run extends the shorter one, so never worse
    assert np.all(np.diff(costs, axis=1) <= 1e-12), costs
    # and over seeds the median cost falls
    med = np.median(costs, axis=0)
    assert med[2] < med[0], med
    # the cost history is non-increasing too
    h = PLANNERS[name](w, [0.05, 0.05], [0.95, 0.95], budget=None, iterations=3000, seed=0)
    assert np.all(np.diff(h.cost_history[:, 2]) <= 0)


def test_budgets_are_kept_and_unreachable_goals_give_no_path():
    closed = PointWorld([[0, 1], [0, 1]], boxes=[([0.45, -1], [0.55, 2])])
    for name, plan in PLANNERS.items():
        t0 = time.perf_counter()
        r = plan(closed, [0.1, 0.5], [0.9, 0.5], budget=0.2, seed=0)
        assert r.path is None and r.cost == np.inf, name
        assert time.perf_counter() - t0 < 1.5, name
        r = plan(closed, [0.1, 0.5], [0.9, 0.5], budget=None, iterations=200, seed=0)
        assert r.path is None and r.iterations <= 200, name


def test_bad_start_and_goal():
    w = world()
    with pytest.raises(ValueError, match="start.*collision"):
        rrt_connect(w, [0.3, 0.3], [0.95, 0.95])
    with pytest.raises(ValueError, match="start.*limits"):
        rrt_connect(w, [1.3, 0.3], [0.95, 0.95])
    with pytest.raises(ValueError, match="goal.*collision"):
        rrt_connect(w, [0.05, 0.05], [0.3, 0.3])
    with pytest.raises(ValueError, match="start"):
        rrt_connect(w, [0.05, 0.05, 0.1], [0.95, 0.95])
    with pytest.raises(ValueError, match="budget"):
        rrt(w, [0.05, 0.05], [0.95, 0.95], budget=None)
    with pytest.raises(ValueError, match="budget"):
        rrt(w, [0.05, 0.05], [0.95, 0.95], budget=-1.0)
    with pytest.raises(ValueError, match="bounds"):
        rrt(lambda q: False, [0.05, 0.05], [0.95, 0.95])
    # a goal set: the colliding member is dropped, the free one reached
    r = rrt_connect(w, [0.05, 0.05], [[0.3, 0.3], [0.95, 0.95]], iterations=4000, budget=None)
    assert r.path[-1].tolist() == [0.95, 0.95]


def test_a_python_callback_drives_the_planners():
    calls = []

    def hit(q):
        calls.append(1)
        # a margin of half the step: free checked states make free segments
        m = 0.001
        in_box = 0.85 - m <= q[0] <= 0.9 + m and q[1] <= 0.6 + m
        return in_box or any(np.linalg.norm(q - c) <= r + m for c, r in BALLS)

    for plan in (rrt_connect, rrt_star, prm):
        r = plan(
            hit,
            [0.05, 0.05],
            [0.95, 0.95],
            bounds=[[0, 1], [0, 1]],
            resolution=0.002,
            budget=None,
            iterations=3000,
            seed=2,
        )
        assert r.success and free_dense(r.path, 0.0005)
    assert len(calls) > 100

    class Broken:
        def in_collision(self, q):
            raise RuntimeError("sensor offline")

    with pytest.raises(RuntimeError, match="sensor offline"):
        rrt_connect(Broken(), [0.05, 0.05], [0.95, 0.95], bounds=[[0, 1], [0, 1]])


def test_planar_arm_with_wrapped_joints():
    """The 2R arm among polygons (book section 10.2.1): every joint wraps, paths are unwrapped."""
    square = [(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)]
    tri = [(-1.5, -1.0), (-0.6, -1.4), (-0.9, -0.4)]
    arm = PlanarArm([1.0, 1.0], [square, tri])
    for name, plan in PLANNERS.items():
        if "radius" in name and "prm" in name and "star" not in name:
            continue
        n = 1000 if "prm" in name else 3000
        r = plan(arm, [0.0, -1.0], [1.2, 0.5], budget=None, iterations=n, seed=0)
        assert r.success, name
        assert np.all(np.abs(np.diff(r.path, axis=0)) <= np.pi + 1e-12), name
        # dense check with the arm's distance (a second algorithm from its collision test)
        q = np.concatenate(
            [a + np.linspace(0, 1, 200)[:, None] * (b - a) for a, b in zip(r.path[:-1], r.path[1:])]
        )
        assert np.all(arm.distance(q) > 0), name
        assert np.allclose(np.angle(np.exp(1j * (r.path[-1] - [1.2, 0.5]))), 0), name


def test_pose_goal_through_ik():
    """A planar 2R chain's end-effector pose as the goal: the path ends at an IK solution."""
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], dtype=float).T
    M = np.eye(4)
    M[0, 3] = 2.0
    chain = mrkit.OpenChain.from_mr(M, S, joint_limits=[[-np.pi, np.pi]] * 2)
    arm = PlanarArm([1.0, 1.0], [[(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)]])
    T = chain.fk([1.2, 0.5])
    r = rrt_connect(arm, [0.0, -1.0], T, chain=chain, budget=None, iterations=3000, seed=0)
    assert r.success and 1 <= len(r.goals) <= 2
    np.testing.assert_allclose(chain.fk(r.path[-1]), T, atol=1e-7)
    np.testing.assert_allclose(arm.points(r.path[-1])[-1], T[:2, 3], atol=1e-7)
    with pytest.raises(ValueError, match="chain"):
        rrt_connect(arm, [0.0, -1.0], T)


def test_panda_among_obstacles_planned_natively():
    """The Panda's CollisionChecker drives the planners in Rust; every path re-checked at 4x
    the checker's own step count."""
    pytest.importorskip("trimesh")
    import sysconfig
    from pathlib import Path

    from mrkit.planning import CollisionChecker, Scene, sample_free

    robots = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
    urdf = robots / "panda_description/urdf/panda.urdf"
    if not urdf.is_file():
        pytest.skip("example-robot-data is not installed")
    scene = Scene()
    scene.add_sphere([0.45, 0.0, 0.5], 0.12)
    scene.add_box(
        [0.1, 0.8, 0.6], np.array([[1, 0, 0, -0.5], [0, 1, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1.0]])
    )
    c = CollisionChecker.from_urdf(
        urdf,
        "panda_link0",
        "panda_hand",
        scene=scene,
        srdf=robots / "panda_description/srdf/panda.srdf",
    )
    q = sample_free(c, 6, seed=3)
    for plan in (rrt_connect, rrt_star, prm):
        for k in range(3):
            r = plan(c, q[2 * k], q[2 * k + 1], budget=2.0, iterations=3000, seed=k)
            assert r.success, plan.__name__
            for a, b in zip(r.path[:-1], r.path[1:]):
                n = 4 * c.segment_steps(a, b)
                assert not c.in_collision(a + np.linspace(0, 1, n + 1)[:, None] * (b - a)).any()
    with pytest.raises(ValueError, match="start"):
        rrt_connect(c, c.chain.joint_limits[:, 1] + 0.1, q[1])


def test_plans_count_their_checks():
    """``state_checks`` and ``motion_checks``: at least one state per segment plus the start
    and goal, equal for equal seeds, and a plain-function checker's callback calls."""
    world = PointWorld([[0, 1], [0, 1]], boxes=[([0.45, 0.0], [0.55, 0.8])])
    a = rrt_connect(world, [0.1, 0.1], [0.9, 0.1], iterations=3000, budget=None, seed=4)
    b = rrt_connect(world, [0.1, 0.1], [0.9, 0.1], iterations=3000, budget=None, seed=4)
    assert (a.state_checks, a.motion_checks) == (b.state_checks, b.motion_checks)
    assert a.state_checks >= a.motion_checks + 2 > 2
    calls = []

    def blocked(q):
        calls.append(1)
        return world.in_collision(q)

    c = rrt_connect(
        blocked,
        [0.1, 0.1],
        [0.9, 0.1],
        iterations=3000,
        budget=None,
        seed=4,
        bounds=[[0, 1], [0, 1]],
        resolution=0.01,
    )
    assert c.state_checks == len(calls) and c.motion_checks > 0
