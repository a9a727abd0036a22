"""Contact kinematics (mrkit.grasp.contacts, book section 12.1): labels of constructed twists,
contact modes, and the feasible-twist cone's generators."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import nnls

from mrkit import grasp


def unit(v):
    return v / np.linalg.norm(v)


def velocity(p, V):
    """Velocity of body point p, written out directly (not through J(p))."""
    if p.shape == (2,):
        w, v = V[0], V[1:]
        return v + w * np.array([-p[1], p[0]])
    return V[3:] + np.cross(V[:3], p)


def roll_twist(rng, p):
    """A rotation about the contact point itself: pdot = 0."""
    if p.shape == (2,):
        w = rng.uniform(-2, 2)
        return np.array([w, w * p[1], -w * p[0]])
    w = rng.standard_normal(3)
    return np.concatenate([w, -np.cross(w, p)])


def test_contact_wrench_is_p_cross_n():
    rng = np.random.default_rng(0)
    p, n = rng.standard_normal((5, 3)), rng.standard_normal((5, 3))
    F = grasp.contact_wrenches(p, n)
    nu = n / np.linalg.norm(n, axis=1, keepdims=True)
    assert np.allclose(F, np.hstack([np.cross(p, nu), nu]))
    P, N = p[:, :2], n[:, :2]
    F2 = grasp.contact_wrenches(P, N)
    assert np.allclose(
        F2, grasp.contact_wrenches(np.c_[P, 0 * P[:, :1]], np.c_[N, 0 * N[:, :1]])[:, [2, 3, 4]]
    )


@pytest.mark.parametrize("dim", [2, 3])
def test_constructed_twists_roll_slide_break(dim):
    rng = np.random.default_rng(dim)
    for _ in range(300):
        p, n = rng.uniform(-2, 2, dim), unit(rng.standard_normal(dim))
        t = grasp.tangent_basis(n)[0]
        roll = roll_twist(rng, p)
        slide = roll + np.concatenate([np.zeros(1 if dim == 2 else 3), rng.uniform(0.1, 2) * t])
        lift = roll + np.concatenate([np.zeros(1 if dim == 2 else 3), rng.uniform(0.1, 2) * n])
        press = roll - np.concatenate([np.zeros(1 if dim == 2 else 3), rng.uniform(0.1, 2) * n])
        assert np.allclose(velocity(p, roll), 0)
        assert np.allclose(grasp.point_velocity(p, slide), velocity(p, slide))
        assert [grasp.classify_contact(p, n, V) for V in (roll, slide, lift, press)] == [
            "R",
            "S",
            "B",
            "P",
        ]
        # relative to a moving body B: only V_A - V_B matters
        VB = rng.standard_normal(3 if dim == 2 else 6)
        assert [grasp.classify_contact(p, n, V + VB, VB) for V in (roll, slide, lift)] == [
            "R",
            "S",
            "B",
        ]


def test_contact_mode_of_multi_contact_twists():
    """A twist built to roll at contact i, slide at j and break at k is labelled 'RSB'."""
    rng = np.random.default_rng(4)
    for _ in range(200):
        p = rng.uniform(-1, 1, (3, 2))
        # rotation about p0 (rolls there); choose the other normals from the resulting velocities
        w = rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 2)
        V = np.array([w, w * p[0, 1], -w * p[0, 0]])
        v1, v2 = velocity(p[1], V), velocity(p[2], V)
        n0 = unit(rng.standard_normal(2))
        n1 = unit(np.array([-v1[1], v1[0]])) * rng.choice([-1, 1])  # perpendicular: sliding
        n2 = unit(v2 + 0.5 * np.linalg.norm(v2) * unit(rng.standard_normal(2)))  # n . v2 > 0
        assert grasp.contact_mode(p, [n0, n1, n2], V) == "RSB"


def test_block_on_table_modes_from_first_principles():
    """Two corner contacts with upward normals: rest RR, slide SS, lift BB, tip about either
    corner RB/BR, and slide one corner while the other lifts SB/BS; RS and SR are impossible
    (rolling at one corner is a rotation about it, which moves the other corner vertically)."""
    pts, nrm = [[-1.0, 0.0], [1.0, 0.0]], [[0.0, 1.0], [0.0, 1.0]]
    modes = grasp.contact_modes(pts, nrm)
    assert sorted(m.mode for m in modes) == sorted(["RR", "SS", "BB", "RB", "BR", "SB", "BS"])
    for m in modes:
        assert grasp.contact_mode(pts, nrm, m.twist) == m.mode


@pytest.mark.parametrize("dim,k", [(2, 3), (2, 4), (3, 3)])
def test_contact_modes_cover_sampled_twists(dim, k):
    rng = np.random.default_rng(10 * dim + k)
    p = rng.uniform(-1, 1, (k, dim))
    n = np.array([unit(-q + 0.8 * rng.standard_normal(dim)) for q in p])
    modes = grasp.contact_modes(p, n)
    names = {m.mode for m in modes}
    for m in modes:  # each witness realises its mode
        assert grasp.contact_mode(p, n, m.twist) == m.mode
    assert "R" * k in names
    # every mode met by random twists, and by twists rolling about one contact, is enumerated
    cone = grasp.feasible_twists(p, n)
    met: set[str] = set()
    for _ in range(2000):
        V = rng.standard_normal(3 if dim == 2 else 6)
        if rng.random() < 0.5:
            V = roll_twist(rng, p[rng.integers(k)])
        mode = grasp.contact_mode(p, n, V)
        if "P" not in mode:
            assert mode in names
            assert cone.contains(V)
            met.add(mode)
    # twists on the cone's edges and 2-faces (combinations of one or two extreme rays)
    R = cone.rays
    for i in range(R.shape[0]):
        for j in range(i, R.shape[0]):
            mode = grasp.contact_mode(p, n, R[i] + rng.uniform(0, 1) * R[j] * (i != j))
            assert mode in names
            met.add(mode)
    assert len(met) >= 3


@pytest.mark.parametrize("dim", [2, 3])
def test_feasible_twist_generators(dim):
    rng = np.random.default_rng(20 + dim)
    nv = 3 if dim == 2 else 6
    insides = 0
    for _ in range(25):
        k = int(rng.integers(1, 8 if dim == 2 else 9))
        p = rng.uniform(-1, 1, (k, dim))
        n = np.array([unit(-q + rng.standard_normal(dim)) for q in p])
        cone = grasp.feasible_twists(p, n)
        F = grasp.contact_wrenches(p, n)
        assert np.all(F @ cone.rays.T >= -1e-9)
        assert np.allclose(F @ cone.lineality.T, 0, atol=1e-9)
        G = np.vstack([cone.rays, cone.lineality, -cone.lineality])
        assert (cone.dim == 0) == bool(grasp.form_closure(p, n))
        for _ in range(200):
            V = rng.standard_normal(nv)
            inside = bool(np.all(F @ V >= 0))
            assert cone.contains(V) == inside
            insides += inside
            if inside:  # a nonnegative combination of the generators
                if G.shape[0] == 0:
                    assert np.allclose(V, 0)
                    continue
                c, res = nnls(G.T, V)
                assert res <= 1e-8 * np.linalg.norm(V)
    assert insides >= 300
