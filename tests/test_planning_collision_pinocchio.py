"""The Panda's collision model against Pinocchio's collision module (coal) at random
configurations among random obstacles: the same verdict (collision or not) and the same
minimum distances.

Both sides use the same solids: the Panda's collision meshes are convex (each STL's volume
equals its hull's), so mrkit's convex hulls are coal's ``Convex`` of the same vertices, and the
fingers' URDF boxes are boxes on both sides. The finger joints (off the chain
``panda_link0 → panda_hand``) are held at zero on both sides (Pinocchio's reduced model).

With ``convex=False`` both sides use the STL triangles as surfaces (coal's BVH, parry's
``TriMesh``).

Tolerances: both libraries compute distances between convex solids by GJK/EPA to about 1e-6 m
(coal's default GJK tolerance is 1e-6); distances are compared to 1e-5 m, and verdicts are
compared only away from contact (|minimum distance| > 1e-4 m on coal's side), where rounding
cannot flip them.
"""

from __future__ import annotations

import sysconfig
from pathlib import Path

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")
coal = pytest.importorskip("coal")
pytest.importorskip("trimesh")

from mrkit.planning import CollisionChecker, Scene  # noqa: E402

ROBOTS = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix/share/example-robot-data/robots"
URDF = ROBOTS / "panda_description/urdf/panda.urdf"
SRDF = ROBOTS / "panda_description/srdf/panda.srdf"
if not URDF.is_file():  # pragma: no cover - example-robot-data is a test dependency
    pytest.skip("example-robot-data is not installed", allow_module_level=True)

LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])


def random_obstacles(rng: np.random.Generator, n: int = 20) -> Scene:
    """``n`` spheres and boxes around the Panda (half each), none at its base."""
    scene = Scene()
    while len(scene) < n:
        c = rng.uniform([-0.8, -0.8, 0.0], [0.8, 0.8, 1.1])
        if np.linalg.norm(c[:2]) < 0.25:
            continue
        if len(scene) % 2 == 0:
            scene.add_sphere(c, rng.uniform(0.03, 0.1))
        else:
            T = np.eye(4)
            T[:3, :3] = pin.exp3(rng.normal(size=3))
            T[:3, 3] = c
            scene.add_box(rng.uniform(0.04, 0.2, 3), T)
    return scene


def panda_checker(scene: Scene, **kw) -> CollisionChecker:
    return CollisionChecker.from_urdf(
        URDF, "panda_link0", "panda_hand", scene=scene, srdf=SRDF, **kw
    )


def coal_panda(checker: CollisionChecker, scene: Scene, convex: bool = True):
    """Pinocchio's reduced 7-joint Panda with convex collision geometry (or, with ``convex``
    false, its triangle meshes as coal BVHs), the scene's obstacles attached to the universe,
    and exactly mrkit's pairs (robot-obstacle and self)."""
    model = pin.buildModelFromUrdf(str(URDF))
    geom = pin.buildGeomFromUrdf(
        model, str(URDF), pin.COLLISION, package_dirs=[str(ROBOTS.parent.parent)]
    )
    fingers = [model.getJointId(j) for j in ("panda_finger_joint1", "panda_finger_joint2")]
    model, geom = pin.buildReducedModel(model, geom, fingers, pin.neutral(model))
    for go in geom.geometryObjects:
        if convex and isinstance(go.geometry, coal.BVHModelBase):
            go.geometry.buildConvexRepresentation(False)
            go.geometry = go.geometry.convex
    link_of = [model.frames[go.parentFrame].name for go in geom.geometryObjects]
    robot = list(range(len(link_of)))
    obstacles = []
    for k, ob in enumerate(scene.obstacles):
        if type(ob).__name__ == "Sphere":
            g, M = coal.Sphere(ob.radius), pin.SE3(np.eye(3), np.asarray(ob.center))
        else:
            g, M = coal.Box(*np.asarray(ob.size)), pin.SE3(np.asarray(ob.pose))
        obstacles.append(geom.addGeometryObject(pin.GeometryObject(f"obstacle{k}", 0, 0, M, g)))
    for o in obstacles:
        for r in robot:
            geom.addCollisionPair(pin.CollisionPair(r, o))
    pairs = set(checker.self_pairs)
    for i in robot:
        for j in robot:
            if i < j and ((link_of[i], link_of[j]) in pairs or (link_of[j], link_of[i]) in pairs):
                geom.addCollisionPair(pin.CollisionPair(i, j))
    return model, geom, link_of


def coal_min_distance(model, geom, q) -> float:
    data, gdata = model.createData(), geom.createData()
    pin.computeDistances(model, data, geom, gdata, q)
    return min(r.min_distance for r in gdata.distanceResults)


def test_same_shapes_and_poses_as_pinocchio():
    checker = panda_checker(Scene())
    model, geom, link_of = coal_panda(checker, Scene())
    assert sorted(link_of) == sorted(checker.shape_links)
    data, gdata = model.createData(), geom.createData()
    rng = np.random.default_rng(3)
    for _ in range(5):
        q = rng.uniform(LOWER, UPPER)
        pin.updateGeometryPlacements(model, data, geom, gdata, q)
        ours = checker.shape_poses(q)
        # same multiset of (link, pose): match each coal object to one of ours on its link
        for go, M in zip(geom.geometryObjects, gdata.oMg):
            cands = [
                ours[k] for k, l in enumerate(checker.shape_links) if l == go.name.rsplit("_", 1)[0]
            ]
            assert min(np.abs(c - M.homogeneous).max() for c in cands) < 1e-10


@pytest.mark.parametrize(("seed", "convex"), [(0, True), (1, True), (2, True), (3, False)])
def test_verdicts_and_distances_agree_with_coal(seed, convex):
    """``convex=False``: mrkit's triangle meshes against coal's BVHs of the same STL files
    (surfaces on both sides)."""
    rng = np.random.default_rng(seed)
    scene = random_obstacles(rng)
    checker = panda_checker(scene, convex=convex)
    model, geom, _ = coal_panda(checker, scene, convex)
    data, gdata = model.createData(), geom.createData()
    qs = rng.uniform(LOWER, UPPER, (200, 7))
    batch = checker.in_collision(qs)
    compared = 0
    hits = 0
    for q, ours_batched in zip(qs, batch):
        d_coal = coal_min_distance(model, geom, q)
        pin.computeCollisions(model, data, geom, gdata, q, False)
        coal_hit = any(r.isCollision() for r in gdata.collisionResults)
        d = checker.distance(q)
        assert bool(ours_batched) == checker.in_collision(q)
        if abs(d_coal) > 1e-4:
            compared += 1
            hits += coal_hit
            assert checker.in_collision(q) == coal_hit, (q, d_coal)
            if convex:  # (a surface's penetration depth is per triangle in both libraries)
                assert (d.distance < 0) == coal_hit
        if d_coal > 1e-4 and (convex or d.distance > 0):
            # separated: both give the true minimum distance of convex solids
            assert d.distance == pytest.approx(d_coal, abs=1e-5), q
    assert compared > 190 and 0 < hits < compared  # both verdicts occur


def test_distance_points_are_on_the_named_shapes():
    rng = np.random.default_rng(7)
    scene = random_obstacles(rng)
    checker = panda_checker(scene)
    for q in rng.uniform(LOWER, UPPER, (30, 7)):
        d = checker.distance(q)
        if d.distance > 0:
            assert np.linalg.norm(d.point - d.other_point) == pytest.approx(d.distance, abs=1e-9)


@pytest.mark.parametrize("convex, margin", [(True, 0.0), (False, 0.0), (True, 0.02)])
def test_segment_checks_equal_checking_every_state(convex, margin):
    """``segment_valid`` (clearance bubbles skip states) answers exactly as checking all
    ``segment_steps`` equally spaced states in one batch, on random Panda segments among
    random obstacles, with self-collision, as meshes too, and with a margin."""
    rng = np.random.default_rng(7)
    scene = random_obstacles(rng)
    checker = panda_checker(scene, convex=convex, margin=margin)
    answers = []
    for _ in range(60 if convex else 20):
        a = rng.uniform(LOWER, UPPER)
        while checker.in_collision(a):
            a = rng.uniform(LOWER, UPPER)
        b = np.clip(a + rng.normal(scale=0.6, size=7), LOWER, UPPER)
        n = checker.segment_steps(a, b)
        grid = a + np.arange(1, n + 1)[:, None] / n * (b - a)
        want = not np.any(checker.in_collision(grid))
        assert checker.segment_valid(a, b) == want, (a, b)
        answers.append(want)
    assert 0 < sum(answers) < len(answers)  # both free and blocked segments were tried
