"""mrkit.so3: identities (hypothesis), batch == single, curated singular inputs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mrkit import so3

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vec3 = arrays(np.float64, 3, elements=finite)


@st.composite
def omegas(draw, max_angle=np.pi * (1 - 1e-9)):
    """Exponential coordinates with |omega| < pi: uniform, tiny and near-pi angles."""
    axis = draw(vec3.filter(lambda v: np.linalg.norm(v) > 1e-3))
    axis = axis / np.linalg.norm(axis)
    kind = draw(st.sampled_from(["uniform", "tiny", "near_pi"]))
    if kind == "uniform":
        th = draw(st.floats(0, max_angle))
    elif kind == "tiny":
        th = 10 ** draw(st.floats(-16, -5))
    else:
        th = np.pi * (1 - 10 ** draw(st.floats(-12, -3)))
    return axis * th


@settings(max_examples=300, deadline=None)
@given(omegas())
def test_log_exp_round_trip(w):
    R = so3.exp(w)
    assert np.linalg.norm(so3.log(R) - w) <= 1e-12 * max(1.0, np.linalg.norm(w))
    assert np.linalg.norm(so3.exp(so3.log(R)) - R) <= 1e-12
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=1e-14)
    assert np.linalg.det(R) == pytest.approx(1.0, abs=1e-14)


@settings(max_examples=200, deadline=None)
@given(vec3, vec3)
def test_hat_vee_and_cross(w, x):
    assert np.array_equal(so3.vee(so3.hat(w)), w)
    np.testing.assert_allclose(so3.hat(w) @ x, np.cross(w, x), atol=1e-12)


@settings(max_examples=200, deadline=None)
@given(omegas(), omegas())
def test_conjugation(w, u):
    R = so3.exp(w)
    np.testing.assert_allclose(R @ so3.exp(u) @ R.T, so3.exp(R @ u), atol=1e-13)
    np.testing.assert_allclose(so3.inverse(R), so3.exp(-w), atol=1e-15)


@settings(max_examples=100, deadline=None)
@given(st.lists(omegas(), min_size=1, max_size=6))
def test_batch_equals_single(ws):
    W = np.array(ws)
    R = so3.exp(W)
    assert R.shape == (len(ws), 3, 3)
    for i, w in enumerate(ws):
        assert np.array_equal(R[i], so3.exp(w))
    L = so3.log(R)
    for i in range(len(ws)):
        assert np.array_equal(L[i], so3.log(R[i]))
    axes, th = so3.axis_angle(W)
    np.testing.assert_allclose(axes * np.asarray(th)[:, None], W, rtol=1e-15, atol=1e-300)


def test_nested_batch_and_empty_batch():
    W = np.random.default_rng(1).normal(size=(2, 3, 3))
    R = so3.exp(W)
    assert R.shape == (2, 3, 3, 3)
    assert so3.log(R).shape == (2, 3, 3)
    assert so3.is_member(R).shape == (2, 3)
    assert so3.exp(np.zeros((0, 3))).shape == (0, 3, 3)
    assert so3.log(np.zeros((0, 3, 3))).shape == (0, 3)


@pytest.mark.parametrize("axis", list(np.eye(3)) + list(-np.eye(3)) + [np.ones(3) / np.sqrt(3)])
@pytest.mark.parametrize("k", [0.0, 1e-15, 1e-12, 1e-9, 1e-6, 1e-3])
def test_near_and_at_pi(axis, k):
    w = axis * np.pi * (1 - k)
    R = so3.exp(w)
    L = so3.log(R)
    assert np.linalg.norm(so3.exp(L) - R) < 1e-14
    if k >= 1e-12:
        np.testing.assert_allclose(L, w, atol=1e-14)
    else:
        assert abs(np.linalg.norm(L) - np.pi * (1 - k)) < 1e-14


def test_exact_half_turn_representative():
    # Exactly pi: both +-w pi are logs; the last nonzero component is made positive.
    assert np.array_equal(so3.log(np.diag([-1.0, -1.0, 1.0])), [0, 0, np.pi])
    assert np.array_equal(so3.log(np.diag([-1.0, 1.0, -1.0])), [0, np.pi, 0])


def test_noisy_rotation_and_projection():
    rng = np.random.default_rng(5)
    R = so3.exp(rng.normal(size=(50, 3)))
    noisy = R + rng.normal(scale=1e-5, size=R.shape)
    P = so3.project(noisy)
    assert so3.is_member(P, tol=1e-13).all()
    assert (np.linalg.norm(P - R, axis=(1, 2)) < 1e-4).all()
    d = so3.distance(noisy)
    assert (d <= np.linalg.norm(noisy - R, axis=(1, 2)) + 1e-15).all()
    np.testing.assert_allclose(d, np.linalg.norm(noisy - P, axis=(1, 2)), rtol=1e-12)
    assert np.linalg.norm(so3.exp(so3.log(noisy)) - R, axis=(1, 2)).max() < 1e-4


def test_projection_matches_an_independent_procrustes():
    rng = np.random.default_rng(9)
    for _ in range(50):
        M = rng.normal(size=(3, 3))
        U, _, Vt = np.linalg.svd(M)
        D = np.diag([1.0, 1.0, np.linalg.det(U @ Vt)])
        np.testing.assert_allclose(so3.project(M), U @ D @ Vt, atol=1e-12)


def test_validation():
    with pytest.raises(ValueError, match=r"^R: not a rotation: determinant -1 \(a reflection"):
        so3.log(np.diag([1.0, 1.0, -1.0]))
    with pytest.raises(
        ValueError, match=r"R: expected \(\.\.\., 3, 3\) rotation matrices, got \(3,\)"
    ):
        so3.log(np.ones(3))
    with pytest.raises(ValueError, match="omega_hat: expected a skew-symmetric"):
        so3.vee(np.eye(3))
    assert so3.is_member(np.eye(3)) is True
    assert so3.distance(2 * np.eye(3)) == pytest.approx(np.sqrt(3))
