"""The epsilon-metric (mrkit.grasp.quality) against brute force.

The distance from the origin (inside) to the boundary of the convex hull of the primitive
wrenches is (1) the smallest distance to a supporting hyperplane through n of the wrenches,
found by trying every n-subset, and (2) min over unit directions u of the support function
h(u) = max_i u . w_i, which sampled directions can only overestimate."""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pytest

from mrkit import grasp


def fibonacci_sphere(count: int) -> np.ndarray:
    i = np.arange(count) + 0.5
    z = 1 - 2 * i / count
    phi = np.pi * (1 + 5**0.5) * i
    r = np.sqrt(1 - z * z)
    return np.column_stack([r * np.cos(phi), r * np.sin(phi), z])


def support_min(W: np.ndarray, U: np.ndarray) -> tuple[float, np.ndarray]:
    h = (U @ W.T).max(axis=1)
    j = int(np.argmin(h))
    return float(h[j]), U[j]


def brute_force_epsilon(W: np.ndarray) -> float:
    """Min distance from 0 to the hyperplanes a . x = 1 through n wrenches that support them all."""
    m, n = W.shape
    subsets = np.array(list(combinations(range(m), n)))
    A = W[subsets]  # (s, n, n)
    ok = np.abs(np.linalg.det(A)) > 1e-12
    a = np.linalg.solve(A[ok], np.ones((int(ok.sum()), n, 1)))[..., 0]
    support = np.all(a @ W.T <= 1 + 1e-9, axis=1)
    return float(np.min(1 / np.linalg.norm(a[support], axis=1)))


def random_grasp(rng, dim, k):
    p = rng.uniform(-1, 1, (k, dim))
    n = rng.standard_normal((k, dim)) - 2.5 * p
    return p, n / np.linalg.norm(n, axis=1, keepdims=True)


def test_planar_epsilon_matches_facet_enumeration_and_sampling():
    rng = np.random.default_rng(0)
    U = fibonacci_sphere(50_000)  # spacing ~ 0.016 rad
    checked = 0
    while checked < 60:
        p, n = random_grasp(rng, 2, int(rng.integers(2, 5)))
        mu = rng.uniform(0.2, 1.0)
        length = rng.uniform(0.5, 2.0)
        eps = grasp.epsilon_metric(p, n, mu, length=length)
        closed = bool(grasp.force_closure(p, n, mu))
        assert (eps > 0) == closed
        if not closed:
            continue
        W, _ = grasp.primitive_wrenches(p, n, mu)
        W[:, 0] /= length
        assert eps == pytest.approx(brute_force_epsilon(W), rel=1e-9, abs=1e-12)
        sampled, _ = support_min(W, U)
        R = np.linalg.norm(W, axis=1).max()
        assert eps <= sampled + 1e-12  # sampling only overestimates
        assert sampled - eps <= R * 0.02 + 1e-9  # h is R-Lipschitz; spacing < 0.02 rad
        checked += 1


def test_spatial_epsilon_matches_facet_enumeration():
    rng = np.random.default_rng(1)
    U = rng.standard_normal((100_000, 6))
    U /= np.linalg.norm(U, axis=1, keepdims=True)
    checked = 0
    while checked < 10:
        p, n = random_grasp(rng, 3, 3)
        mu = rng.uniform(0.4, 1.0)
        eps = grasp.epsilon_metric(p, n, mu, cone_edges=6)
        closed = bool(grasp.force_closure(p, n, mu, cone_edges=6))
        assert (eps > 0) == closed
        if not closed:
            continue
        W, _ = grasp.primitive_wrenches(p, n, mu, 6)
        assert eps == pytest.approx(brute_force_epsilon(W), rel=1e-9, abs=1e-12)
        sampled, _ = support_min(W, U)
        assert eps <= sampled + 1e-12
        checked += 1


def test_epsilon_examples_and_invariances():
    # disc of radius 1 pinched antipodally with mu = 1: a regular tetrahedron of wrenches
    # (+-1, +-1, +-1) with an even number of minus signs... its inradius is 1 / sqrt(3)
    eps = grasp.epsilon_metric([[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]], mu=1.0)
    assert eps == pytest.approx(1 / np.sqrt(3), rel=1e-12)
    # more friction, a better grasp; not closed, zero
    pts, nrm = [[1.0, 0.0], [-1.0, 0.0]], [[-1.0, 0.0], [1.0, 0.0]]
    assert grasp.epsilon_metric(pts, nrm, mu=0.5) < eps
    assert grasp.epsilon_metric(pts, nrm, mu=0.0) == 0.0
    # four frictionless fingers on a square: a rotated copy has the same metric
    sq_p = np.array([[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]) - 0.5
    sq_n = np.array([[0, 1], [-1, 0], [0, -1], [1, 0]], float)
    a = 0.7
    R = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    e1 = grasp.epsilon_metric(sq_p, sq_n)
    assert e1 > 0
    assert grasp.epsilon_metric(sq_p @ R.T, sq_n @ R.T) == pytest.approx(e1, rel=1e-10)
    assert grasp.epsilon_metric_wrenches([[1, 0], [0, 1]]) == 0.0
