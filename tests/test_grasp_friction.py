"""Friction cones (mrkit.grasp.friction, book section 12.2.1): exact planar edges, and the
polyhedral approximation's convergence to the circular cone, measured by projecting rays."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import nnls

from mrkit import grasp


def angle_to_cone(d: np.ndarray, E: np.ndarray) -> float:
    """Angle between the ray d and the cone spanned by the rows of E (projection by NNLS)."""
    c, _ = nnls(E.T, d)
    proj = E.T @ c
    if np.linalg.norm(proj - d) < 1e-12:
        return 0.0
    if np.linalg.norm(proj) < 1e-15:
        return np.pi / 2
    return float(np.arccos(np.clip(d @ proj / np.linalg.norm(d) / np.linalg.norm(proj), -1, 1)))


def cone_boundary(n: np.ndarray, mu: float, samples: int) -> np.ndarray:
    t1, t2 = grasp.tangent_basis(n)
    a = np.linspace(0, 2 * np.pi, samples, endpoint=False)
    return n + mu * (np.cos(a)[:, None] * t1 + np.sin(a)[:, None] * t2)


def half_angle(v: np.ndarray, n: np.ndarray) -> np.ndarray:
    return np.arccos(np.clip(v @ n / np.linalg.norm(v, axis=-1), -1, 1))


def test_planar_cone_is_exact():
    rng = np.random.default_rng(0)
    for _ in range(100):
        n = rng.standard_normal(2)
        n /= np.linalg.norm(n)
        mu = rng.uniform(0, 2)
        E = grasp.friction_cone(n, mu)
        if mu == 0:
            continue
        assert E.shape == (2, 2)
        assert np.allclose(E @ n, 1.0)
        assert np.allclose(half_angle(E, n), np.arctan(mu))
        # the two edges are on either side of the normal (+90 degrees is t)
        cross = n[0] * E[:, 1] - n[1] * E[:, 0]
        assert cross[0] > 0 > cross[1]


@pytest.mark.parametrize("mu", [0.2, 0.5, 1.0])
def test_inner_pyramid_converges_to_the_exact_cone(mu):
    rng = np.random.default_rng(1)
    n = rng.standard_normal(3)
    n /= np.linalg.norm(n)
    gaps = []
    for edges in (4, 8, 16, 32):
        E = grasp.friction_cone(n, mu, edges, kind="inner")
        # the edges are on the exact cone, so the pyramid is inside it
        assert np.allclose(half_angle(E, n), np.arctan(mu))
        # measured: the largest angle from the exact cone's boundary to the pyramid
        measured = max(angle_to_cone(d, E) for d in cone_boundary(n, mu, 16 * edges))
        assert measured == pytest.approx(grasp.cone_angle_gap(mu, edges, "inner"), rel=1e-6)
        gaps.append(measured)
    ratios = np.array(gaps[:-1]) / np.array(gaps[1:])
    assert np.all((ratios > 3.5) & (ratios < 4.5))  # O(1 / edges^2)


@pytest.mark.parametrize("mu", [0.2, 0.5, 1.0])
def test_outer_pyramid_contains_the_exact_cone_and_converges(mu):
    rng = np.random.default_rng(2)
    n = rng.standard_normal(3)
    n /= np.linalg.norm(n)
    gaps = []
    for edges in (8, 16, 32, 64):
        E = grasp.friction_cone(n, mu, edges, kind="outer")
        assert max(angle_to_cone(d, E) for d in cone_boundary(n, mu, 16 * edges)) < 1e-7
        # how far the pyramid sticks out: its boundary's largest half-angle beyond atan(mu)
        s = np.linspace(0, 1, 64)[:, None]
        rim = np.vstack([(1 - s) * E[j] + s * E[(j + 1) % edges] for j in range(edges)])
        measured = float(half_angle(rim, n).max() - np.arctan(mu))
        assert measured == pytest.approx(grasp.cone_angle_gap(mu, edges, "outer"), rel=1e-9)
        gaps.append(measured)
    ratios = np.array(gaps[:-1]) / np.array(gaps[1:])
    assert np.all((ratios > 3.5) & (ratios < 4.5))


def test_closure_brackets_tighten_with_more_edges():
    """A spatial grasp whose inner and outer answers differ with 4 edges agrees with 64."""
    rng = np.random.default_rng(3)
    split = resolved = 0
    for _ in range(150):
        p = rng.uniform(-1, 1, (3, 3))
        n = rng.standard_normal((3, 3)) - 2 * p
        mu = rng.uniform(0.1, 0.8)
        coarse = [bool(grasp.force_closure(p, n, mu, 4, kind=k)) for k in ("inner", "outer")]
        if coarse[0] != coarse[1]:
            split += 1
            fine = [bool(grasp.force_closure(p, n, mu, 64, kind=k)) for k in ("inner", "outer")]
            assert fine[1] or not fine[0]
            resolved += fine[0] == fine[1]
    assert split > 3 and resolved >= 0.75 * split


def test_primitive_wrenches_and_frictionless_edge():
    W, owner = grasp.primitive_wrenches(
        [[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]], [[0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]], [0.5, 0.0], 6
    )
    assert W.shape == (7, 6) and owner.tolist() == [0] * 6 + [1]
    assert np.allclose(W[:, :3], np.cross([[0, 0, 1]] * 6 + [[1, 0, 0]], W[:, 3:]))
    t = grasp.tangent_basis([0.3, -0.2, 0.9])
    nn = np.array([0.3, -0.2, 0.9]) / np.linalg.norm([0.3, -0.2, 0.9])
    assert np.allclose(t @ t.T, np.eye(2)) and np.allclose(t @ nn, 0)
    assert np.allclose(np.cross(t[0], t[1]), nn)
