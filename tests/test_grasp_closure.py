"""Form and force closure (mrkit.grasp, book sections 12.1.7 and 12.2.3) against independent tests.

Oracle: wrenches positively span R^n iff they have rank n and the origin lies strictly inside
their convex hull (scipy.spatial.ConvexHull, i.e. Qhull, a different algorithm from the LP).
Two-finger planar force closure is also checked against Nguyen's geometric criterion.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import ConvexHull, QhullError

from mrkit import grasp

# cases whose origin is within this distance of a hull facet are too close to call
MARGIN = 1e-6


def hull_oracle(W: np.ndarray) -> bool | None:
    """True/False by the convex hull test, None when the origin is within MARGIN of the boundary."""
    n = W.shape[1]
    if W.shape[0] <= n or np.linalg.matrix_rank(W, tol=1e-9 * np.abs(W).max()) < n:
        return False
    try:
        hull = ConvexHull(W)
    except QhullError:
        return False
    worst = float(np.max(hull.equations[:, -1]))  # a . 0 + b <= 0 inside; < 0 strictly
    if abs(worst) <= 1e-12:
        # the origin on a facet exactly: a subset of the wrenches spans a hyperplane through
        # it (e.g. all the wrenches of two contacts have no moment about the line joining
        # them), so it is on the boundary: not strictly inside
        return False
    if abs(worst) < MARGIN:
        return None
    return worst < 0


def random_directions(rng: np.random.Generator, k: int, d: int) -> np.ndarray:
    v = rng.standard_normal((k, d))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def check_certificate(r: grasp.ClosureResult) -> None:
    W = r.wrenches
    if r.closed:
        assert r.coefficients is not None and r.twist is None and r.reason == ""
        assert r.coefficients.min() >= 1 - 1e-7
        assert np.linalg.norm(W.T @ r.coefficients) <= 1e-6 * max(1.0, r.coefficients.max())
    else:
        assert r.coefficients is None and r.twist is not None and r.reason
        assert abs(np.linalg.norm(r.twist) - 1) < 1e-9
        assert np.all(W @ r.twist >= -1e-7)


def run_random(rng, cases, dim, kmin, kmax, mu_max, edges=8, inward=0.0):
    agree = closed = undecided = 0
    for _ in range(cases):
        k = int(rng.integers(kmin, kmax + 1))
        p = rng.uniform(-1, 1, (k, dim))
        n = random_directions(rng, k, dim) - inward * p  # inward > 0: normals toward the centre
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        if mu_max == 0:
            r = grasp.form_closure(p, n)
        else:
            r = grasp.force_closure(p, n, rng.uniform(0, mu_max, k), cone_edges=edges)
        expected = hull_oracle(r.wrenches)
        check_certificate(r)
        if expected is None:
            undecided += 1
            continue
        assert bool(r) == expected, (p, n)
        agree += 1
        closed += bool(r)
    return agree, closed, undecided


def test_planar_form_closure_matches_hull_oracle():
    agree, closed, undecided = run_random(np.random.default_rng(1), 2000, 2, 2, 8, 0.0)
    assert undecided <= 2 and agree >= 1998
    assert closed >= 300 and agree - closed >= 300  # both answers are exercised


def test_planar_force_closure_matches_hull_oracle():
    agree, closed, undecided = run_random(np.random.default_rng(2), 1500, 2, 1, 4, 1.0)
    assert undecided <= 2 and closed >= 200 and agree - closed >= 200


def test_spatial_form_closure_matches_hull_oracle():
    agree, closed, undecided = run_random(np.random.default_rng(3), 1500, 3, 4, 14, 0.0)
    assert undecided <= 2 and closed >= 100 and agree - closed >= 200


def test_spatial_force_closure_matches_hull_oracle():
    agree, closed, undecided = run_random(
        np.random.default_rng(4), 800, 3, 2, 4, 1.2, edges=5, inward=2.0
    )
    assert undecided <= 2 and closed >= 100 and agree - closed >= 100


def test_two_finger_planar_force_closure_matches_nguyen():
    """Two planar frictional contacts close iff the segment joining them lies strictly inside
    both friction cones (Nguyen 1988): angle(p2 - p1, n1) < atan mu and angle(p1 - p2, n2) < atan mu."""
    rng = np.random.default_rng(5)
    closed = 0
    for _ in range(1000):
        p = rng.uniform(-1, 1, (2, 2))
        d = (p[1] - p[0]) / np.linalg.norm(p[1] - p[0])
        # normals near the joining line so that both answers occur
        a = rng.uniform(-1.2, 1.2, 2)
        rot = lambda v, t: np.array(
            [np.cos(t) * v[0] - np.sin(t) * v[1], np.sin(t) * v[0] + np.cos(t) * v[1]]
        )
        n = np.array([rot(d, a[0]), rot(-d, a[1])])
        mu = rng.uniform(0.05, 1.5)
        margin = np.arctan(mu) - np.abs(a)
        if np.min(np.abs(margin)) < 1e-6:
            continue
        expected = bool(np.all(margin > 0))
        r = grasp.force_closure(p, n, mu)
        assert bool(r) == expected
        closed += expected
    assert 150 < closed < 850


def test_book_four_frictionless_fingers_on_a_square():
    pts = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]
    nrm = [[0, 1], [-1, 0], [0, -1], [1, 0]]
    r = grasp.form_closure(pts, nrm)
    assert r and r.closed and r.rank == 3
    check_certificate(r)
    # the internal forces are nonzero pushes along each normal and balance
    assert r.forces is not None and np.all(
        np.einsum("ij,ij->i", r.forces, np.array(nrm, float)) >= 1 - 1e-9
    )
    # the same offsets in one rotational sense: every finger resists clockwise turning only
    pin = [[0.3, 0.0], [1.0, 0.3], [0.7, 1.0], [0.0, 0.7]]
    r = grasp.form_closure(pin, nrm)
    assert not r and r.twist[0] < 0  # every finger pushes clockwise: a clockwise turn is free
    assert grasp.feasible_twists(pin, nrm).contains(r.twist)
    # any three of the four: a consequence of the LP, with the count in the reason
    for drop in range(4):
        keep = [i for i in range(4) if i != drop]
        r3 = grasp.form_closure(np.array(pts)[keep], np.array(nrm)[keep])
        assert not r3
        assert "at least 4 are needed" in r3.reason
        check_certificate(r3)


def test_counting_is_a_consequence_spatial():
    """Six frictionless contacts never form-close a spatial body; seven can (a cube)."""
    # a cube [-1, 1]^3: the bottom face three times, two side faces, the top, the far side
    pts = np.array(
        [
            [0.5, 0.5, -1],
            [-0.5, 0.5, -1],
            [0.0, -0.5, -1],
            [1, 0.3, 0.3],
            [-1, -0.3, -0.3],
            [0.2, 0.6, 1],
            [0.4, -1, 0.4],
        ]
    )
    nrm = np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1], [-1, 0, 0], [1, 0, 0], [0, 0, -1], [0, 1, 0]])
    r = grasp.form_closure(pts, nrm)
    assert bool(r) == hull_oracle(r.wrenches)
    rng = np.random.default_rng(6)
    for _ in range(300):
        p = rng.uniform(-1, 1, (6, 3))
        r6 = grasp.form_closure(p, random_directions(rng, 6, 3))
        assert not r6 and "at least 7 are needed" in r6.reason


def test_seven_contacts_can_form_close_a_cube():
    rng = np.random.default_rng(7)
    found = decided = 0
    faces = np.vstack([np.eye(3), -np.eye(3)])
    for _ in range(400):
        f = rng.integers(0, 6, 7)
        n = -faces[f]  # into the cube
        p = rng.uniform(-1, 1, (7, 3))
        p[np.arange(7), f % 3] = faces[f].sum(axis=1)
        r = grasp.form_closure(p, n)
        expected = hull_oracle(r.wrenches)
        if expected is not None:  # axis-aligned normals put the origin on facets now and then
            assert bool(r) == expected
            decided += 1
            found += bool(r)
    assert found > 0 and decided > 300


def test_book_triangle_two_frictional_fingers():
    s3 = np.sqrt(3)
    pts = [[0.25, s3 / 4], [0.75, s3 / 4]]
    nrm = [[s3 / 2, -0.5], [-s3 / 2, -0.5]]
    threshold = np.tan(np.pi / 6)
    for mu in (0.3, 0.55, threshold - 1e-4, threshold + 1e-4, 0.7, 2.0):
        r = grasp.force_closure(pts, nrm, mu)
        assert bool(r) == (mu > threshold)
        check_certificate(r)
    # frictionless, the same two fingers are far from closure: the rank says so
    r = grasp.force_closure(pts, nrm, 0.0)
    assert not r and r.rank == 2 and "rank 2 < 3" in r.reason


def test_force_closure_with_zero_friction_is_form_closure():
    rng = np.random.default_rng(8)
    for _ in range(200):
        dim = int(rng.integers(2, 4))
        k = int(rng.integers(3, 9))
        p, n = rng.uniform(-1, 1, (k, dim)), random_directions(rng, k, dim)
        assert bool(grasp.force_closure(p, n, 0.0)) == bool(grasp.form_closure(p, n))


def test_inner_cone_closure_implies_outer():
    rng = np.random.default_rng(9)
    gaps = 0
    for _ in range(150):
        k = int(rng.integers(2, 4))
        p, n = rng.uniform(-1, 1, (k, 3)), random_directions(rng, k, 3)
        mu = rng.uniform(0.1, 1.0)
        inner = bool(grasp.force_closure(p, n, mu, cone_edges=4, kind="inner"))
        outer = bool(grasp.force_closure(p, n, mu, cone_edges=4, kind="outer"))
        assert outer or not inner
        gaps += outer and not inner
    assert gaps > 0  # four edges are coarse: the bracket is visible


def test_positively_spans_plain_wrenches():
    assert grasp.positively_spans(np.vstack([np.eye(4), -np.ones((1, 4))]))
    r = grasp.positively_spans(np.vstack([np.eye(4), -np.ones((1, 4))])[:4])
    assert not r and "at least 5 are needed" in r.reason
    with pytest.raises(ValueError, match="wrenches"):
        grasp.positively_spans(np.zeros(3))
