"""mrkit.planning collision checking against closed forms: distances between spheres, boxes and
capsules, the segment bound of section 10.3 on densely sampled motions, self-collision pairs,
and clear errors for bad input."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from mrkit import se3
from mrkit.planning import (
    Box,
    Capsule,
    CollisionChecker,
    ConvexHull,
    Cylinder,
    Mesh,
    Scene,
    Sphere,
)

RNG = np.random.default_rng(11)


def probe(shape, scene: Scene) -> CollisionChecker:
    """A one-joint prismatic robot carrying ``shape``, at rest at theta = 0: distances from the
    shape to the scene."""
    chain = mrkit.OpenChain.from_axes(np.eye(4), axes=[[1, 0, 0]], joint_types="P")
    return CollisionChecker.from_chain(chain, {1: shape}, scene=scene)


def random_pose() -> np.ndarray:
    return se3.exp(np.concatenate([RNG.normal(size=3), RNG.normal(size=3)]))


def box_point_distance(size, T, p) -> float:
    """Distance from point p to the solid box (0 inside)."""
    local = se3.inverse(T) @ np.append(p, 1.0)
    h = np.asarray(size) / 2
    return float(np.linalg.norm(np.maximum(np.abs(local[:3]) - h, 0.0)))


def segment_distance(a0, a1, b0, b1) -> float:
    """Distance between two segments, by dense minimisation over one parameter and the
    closed-form projection on the other (independent of parry)."""
    best = np.inf
    for s in np.linspace(0, 1, 2001):
        p = a0 + s * (a1 - a0)
        d = b1 - b0
        t = np.clip(np.dot(p - b0, d) / np.dot(d, d), 0, 1)
        best = min(best, np.linalg.norm(p - (b0 + t * d)))
    return best


def test_sphere_sphere():
    for _ in range(20):
        c1, c2 = RNG.normal(size=3), RNG.normal(size=3)
        r1, r2 = RNG.uniform(0.05, 1, 2)
        scene = Scene()
        scene.add_sphere(c2, r2)
        d = probe(Sphere(c1, r1), scene).distance([0.0])
        want = np.linalg.norm(c1 - c2) - r1 - r2
        assert d.distance == pytest.approx(want, abs=1e-9)
        assert probe(Sphere(c1, r1), scene).in_collision([0.0]) == (want < 0)
        if want > 0:  # the closest points lie on the line of centres
            u = (c2 - c1) / np.linalg.norm(c2 - c1)
            np.testing.assert_allclose(d.point, c1 + r1 * u, atol=1e-9)
            np.testing.assert_allclose(d.other_point, c2 - r2 * u, atol=1e-9)


def test_sphere_box():
    for _ in range(30):
        size, T = RNG.uniform(0.1, 1.0, 3), random_pose()
        c, r = T[:3, 3] + RNG.normal(size=3), RNG.uniform(0.01, 0.3)
        scene = Scene()
        scene.add_box(size, T)
        want = box_point_distance(size, T, c) - r
        if want > -r:  # the centre outside the box: distance to the surface minus the radius
            d = probe(Sphere(c, r), scene).distance([0.0])
            assert d.distance == pytest.approx(want, abs=1e-9)


def test_capsule_capsule():
    for _ in range(15):
        a0, a1, b0, b1 = (RNG.normal(size=3) for _ in range(4))
        ra, rb = RNG.uniform(0.01, 0.2, 2)
        scene = Scene()
        scene.add_capsule(b0, b1, rb)
        want = segment_distance(a0, a1, b0, b1) - ra - rb
        d = probe(Capsule(a0, a1, ra), scene).distance([0.0])
        if want > 0:
            assert d.distance == pytest.approx(want, abs=1e-6)
        else:
            assert d.distance <= 1e-9
        assert probe(Capsule(a0, a1, ra), scene).in_collision([0.0]) == (want < 0)


def test_box_box_separations():
    """Axis-aligned boxes apart along one axis, then along a diagonal (edge to edge), rotated
    together by a random rotation: distances are the gaps."""
    for _ in range(20):
        R = se3.exp(np.concatenate([RNG.normal(size=3), np.zeros(3)]))
        s1, s2 = RNG.uniform(0.1, 1, 3), RNG.uniform(0.1, 1, 3)
        gap = np.where(
            RNG.uniform(size=3) < 0.5, RNG.uniform(0.01, 0.5, 3), RNG.uniform(-0.05, -0.01, 3)
        )
        offset = (s1 + s2) / 2 + gap
        T1 = R.copy()
        T2 = R @ np.block([[np.eye(3), offset[:, None]], [np.zeros((1, 3)), 1]])
        want = np.linalg.norm(np.maximum(gap, 0)) if np.any(gap > 0) else None
        scene = Scene()
        scene.add_box(s2, T2)
        d = probe(Box(s1, T1), scene).distance([0.0])
        if want is not None:
            assert d.distance == pytest.approx(want, abs=1e-9)
        else:  # overlapping on every axis
            assert d.distance <= 0
            assert -d.distance == pytest.approx(np.min(-gap), abs=1e-9)


def test_cylinder_along_z_and_meshes_and_hulls():
    scene = Scene()
    scene.add_cylinder(0.2, 1.0, np.eye(4))  # along z: its top at z = 0.5
    assert probe(Sphere([0, 0, 0.7], 0.1), scene).distance([0.0]).distance == pytest.approx(0.1)
    assert probe(Sphere([0.5, 0, 0], 0.1), scene).distance([0.0]).distance == pytest.approx(0.2)
    # a robot cylinder along x (turned from z) beside the obstacle: gap 1.0 - 0.2 - 0.1
    along_x = se3.exp([0, np.pi / 2, 0, 0, 0, 0]) @ np.diag([1.0, 1, 1, 1])
    along_x[:3, 3] = [0, 1.0, 0]
    d = probe(Cylinder(0.1, 3.0, along_x), scene).distance([0.0])
    assert d.distance == pytest.approx(0.7) and abs(d.point[1] - 0.9) < 1e-9
    # a unit cube as a convex hull and as a closed triangle surface
    v = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)], float)
    hull = ConvexHull(v)
    faces = [[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
             [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]]  # fmt: skip
    mesh = Mesh(v, faces)
    inside = Scene()
    inside.add_sphere([0.5, 0.5, 0.5], 0.1)
    assert probe(hull, inside).in_collision([0.0])  # a solid
    assert not probe(mesh, inside).in_collision([0.0])  # a surface: the sphere is inside it
    outside = Scene()
    outside.add_sphere([2.0, 0.5, 0.5], 0.25)
    for s in (hull, mesh):
        assert probe(s, outside).distance([0.0]).distance == pytest.approx(0.75)
    scene2 = Scene()
    scene2.add_mesh(v, np.eye(4), faces=faces)
    scene2.add_mesh(v + 5, convex=True)
    assert probe(Sphere([0.5, 0.5, 1.3], 0.1), scene2).distance([0.0]).distance == pytest.approx(
        0.2
    )


def two_link_arm(scene=None, **kw):
    """A spatial 3R arm with capsule links (shoulder about z, then y, elbow about y)."""
    M = np.eye(4)
    M[:3, 3] = [0, 0, 1.2]
    chain = mrkit.OpenChain.from_axes(
        M, axes=[[0, 0, 1], [0, 1, 0], [0, 1, 0]], points=[[0, 0, 0], [0, 0, 0.2], [0, 0, 0.7]]
    )
    shapes = {
        0: Sphere([0, 0, 0], 0.15),
        1: Capsule([0, 0, 0.05], [0, 0, 0.2], 0.06),
        2: Capsule([0, 0, 0.2], [0, 0, 0.7], 0.05),
        3: [
            Capsule([0, 0, 0.7], [0, 0, 1.1], 0.04),
            Box([0.1, 0.2, 0.1], np.eye(4) + np.pad([[0], [0], [1.15]], ((0, 1), (3, 0)))),
        ],
    }
    return CollisionChecker.from_chain(chain, shapes, scene=scene, **kw)


def test_segment_bound_holds_on_densely_sampled_motions():
    """Along a segment cut into segment_steps(a, b) steps, no point of any shape moves more
    than the resolution (path length, sampled 200 times per step) between two checked states."""
    checker = two_link_arm(resolution=0.02)
    rng = np.random.default_rng(5)
    # points of each moving shape (in {s} at theta = 0): capsule ends pushed out by their
    # radius, the box's corners
    on_shape = {
        1: [[0.06, 0, 0.2], [0, 0.06, 0.05], [0, 0, 0.26]],
        2: [[0.05, 0, 0.7], [0, 0, 0.75], [0, -0.05, 0.2]],
        3: [[0.04, 0, 1.1], [0, 0, 1.14]],
        4: [[x, y, z] for x in (-0.05, 0.05) for y in (-0.1, 0.1) for z in (1.1, 1.2)],
    }
    home = checker.shape_poses(np.zeros(3))
    worst = 0.0
    for _ in range(10):
        a, b = rng.uniform(-3, 3, 3), rng.uniform(-3, 3, 3)
        steps = checker.segment_steps(a, b)
        assert steps >= 1
        k = 200
        ts = np.linspace(0, 1, steps * k + 1)
        poses = np.array([checker.shape_poses(a + t * (b - a)) for t in ts])  # (T, shapes, 4, 4)
        for s, pts in on_shape.items():
            for p in pts:
                local = se3.inverse(home[s]) @ np.append(p, 1)  # p carried by shape s
                path = poses[:, s] @ local
                seg = np.linalg.norm(np.diff(path[:, :3], axis=0), axis=1)
                per_step = seg.reshape(steps, k).sum(axis=1)
                assert per_step.max() <= checker.resolution * (1 + 1e-9)
                worst = max(worst, per_step.max())
    assert worst > 0.5 * checker.resolution  # the bound is not vacuous


def test_radii_match_the_farthest_points():
    """Joint 3 (the elbow) moves only link 3: its radius is the farthest point of link 3 from
    the elbow axis, exactly (the box corner)."""
    checker = two_link_arm()
    corner = np.array([0.05, 0.1, 1.2])  # box corner; the elbow axis is y through z = 0.7
    want = np.hypot(corner[0], corner[2] - 0.7)
    assert checker.radii[2] == pytest.approx(want, abs=1e-12)
    assert np.all(checker.radii[:2] >= checker.radii[2] - 1e-12)


def test_segment_valid_finds_a_thin_obstacle_crossed_mid_segment():
    scene = Scene()
    scene.add_box([0.02, 0.02, 2.0], se3.exp([0, 0, 0, 0.0, 0.9, 0.0]))  # a thin post at y = 0.9
    checker = two_link_arm(scene, resolution=0.005)
    a, b = np.array([-0.5, np.pi / 2, 0]), np.array([2.0, np.pi / 2, 0])  # sweeping the arm
    assert not checker.in_collision(a) and not checker.in_collision(b)
    assert not checker.segment_valid(a, b)
    # the crossing exists: a state of the segment collides
    ts = np.linspace(0, 1, 2001)
    assert checker.in_collision(a + ts[:, None] * (b - a)).any()


def test_self_collision_pairs_and_allowed():
    checker = two_link_arm()
    # adjacent bodies (0-1, 1-2, 2-3) are excluded; same-body shapes too
    assert checker.self_pairs == [("base", "link2"), ("base", "link3"), ("link1", "link3")]
    folded = [0.0, 0.0, 3.0]  # the forearm folded back onto the upper arm and base
    assert checker.in_collision(folded)
    assert checker.distance(folded).kind == "self"
    names = {checker.distance(folded).link, checker.distance(folded).other}
    allowed = two_link_arm(allowed=[tuple(sorted(names))])
    assert tuple(sorted(names)) not in allowed.self_pairs
    no_self = two_link_arm(self_collision=False)
    assert not no_self.in_collision(folded)
    assert no_self.distance(folded) is None  # no obstacles, no self pairs


def test_batched_checks_equal_single_ones_and_use_threads_for_large_batches():
    scene = Scene()
    for _ in range(10):
        scene.add_sphere(RNG.uniform(-1, 1, 3) + [0, 0, 0.8], 0.15)
    checker = two_link_arm(scene)
    qs = RNG.uniform(-3, 3, (5000, 3))  # above the threshold for several threads
    batch = checker.in_collision(qs)
    assert batch.dtype == bool and batch.shape == (5000,)
    assert batch.tolist() == [checker.in_collision(q) for q in qs]
    assert 0 < batch.sum() < len(qs)
    assert checker.in_collision(np.zeros((0, 3))).shape == (0,)


def test_scene_changes_are_seen_by_the_checker():
    scene = Scene()
    checker = two_link_arm(scene)
    q = [0.0, 0.0, 0.0]
    assert not checker.in_collision(q)
    scene.add_sphere([0, 0, 0.9], 0.1)
    assert checker.in_collision(q)
    scene.clear()
    assert not checker.in_collision(q)


def test_bad_input_gets_clear_errors():
    scene = Scene()
    with pytest.raises(ValueError, match="radius"):
        scene.add_sphere([0, 0, 0], -1.0)
    with pytest.raises(ValueError, match="center"):
        scene.add_sphere([0, 0], 1.0)
    with pytest.raises(ValueError, match="center"):
        scene.add_sphere([0, np.nan, 0], 1.0)
    with pytest.raises(ValueError, match="size"):
        scene.add_box([1, 0, 1])
    with pytest.raises(ValueError, match="pose"):
        scene.add_box([1, 1, 1], np.ones((4, 4)))
    with pytest.raises(ValueError, match="points"):
        scene.add_mesh(np.zeros((3, 3)), convex=True)
    with pytest.raises(ValueError, match="faces"):
        scene.add_mesh(np.eye(3), faces=[[0, 1, 5]])
    with pytest.raises(ValueError, match="faces"):
        scene.add_mesh(np.eye(3))
    with pytest.raises(FileNotFoundError, match="nowhere.stl"):
        scene.add_mesh("/nowhere.stl")
    with pytest.raises(TypeError, match="shape"):
        scene.add("sphere")  # type: ignore[arg-type]
    assert len(scene) == 0
    checker = two_link_arm(scene)
    with pytest.raises(ValueError, match=r"theta: expected \(3,\) or \(N, 3\)"):
        checker.in_collision([0.0, 0.0])
    with pytest.raises(ValueError, match="theta"):
        checker.in_collision([0.0, np.nan, 0.0])
    with pytest.raises(ValueError, match="theta"):
        checker.distance(np.zeros((2, 3)))
    with pytest.raises(ValueError, match="a: expected"):
        checker.segment_valid([0, 0], [0, 0, 0])
    for bad in (0.0, -0.1, np.nan):
        with pytest.raises(ValueError, match="resolution"):
            two_link_arm(resolution=bad)
    with pytest.raises(ValueError, match="resolution"):
        two_link_arm(resolution=1e-12).segment_valid([0, 0, 0], [3, 3, 3])
    with pytest.raises(ValueError, match="allowed"):
        two_link_arm(allowed=[("base", "nolink")])
    with pytest.raises(ValueError, match="link_shapes"):
        CollisionChecker.from_chain(two_link_arm().chain, {7: Sphere([0, 0, 0], 1)})
    with pytest.raises(TypeError, match="link_shapes"):
        CollisionChecker.from_chain(two_link_arm().chain, {1: "capsule"})  # type: ignore[dict-item]


def test_cylinder_shapes_in_a_urdf(tmp_path):
    xml = """<robot name="r"><link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
      <link name="arm"><collision><origin xyz="0.5 0 0" rpy="0 1.5707963267948966 0"/>
        <geometry><cylinder radius="0.05" length="1"/></geometry></collision></link>
      <link name="tool"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
      <joint name="j1" type="revolute"><parent link="base"/><child link="arm"/><origin xyz="0 0 0.3"/>
        <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
      <joint name="f" type="fixed"><parent link="arm"/><child link="tool"/><origin xyz="1.1 0 0"/></joint>
    </robot>"""
    scene = Scene()
    scene.add_sphere([0.5, 0.0, 0.5], 0.1)  # above the arm's middle: 0.5 - 0.3 - 0.05 - 0.1
    checker = CollisionChecker.from_urdf(xml, scene=scene)
    assert checker.shape_links == ["base", "arm", "tool"]
    assert checker.distance([0.0]).distance == pytest.approx(0.05)
    assert checker.distance([0.0]).link == "arm"
    # the fixed tool sphere rides on the arm: radius of joint 1 is its far side, 1.1 + 0.1
    assert checker.radii[0] == pytest.approx(1.2)
    with pytest.raises(FileNotFoundError, match="gone.stl"):
        CollisionChecker.from_urdf(
            xml.replace('<sphere radius="0.1"/>', '<mesh filename="gone.stl"/>')
        )
    skipped = CollisionChecker.from_urdf(
        xml.replace('<sphere radius="0.1"/>', '<mesh filename="gone.stl"/>'), skip_missing=True
    )
    assert skipped.missing == ("gone.stl",) and skipped.shape_links == ["base", "arm"]
