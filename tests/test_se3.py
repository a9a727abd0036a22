"""mrkit.se3: identities (hypothesis), batch == single, broadcasting, singular inputs."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mrkit import se3, so3
from test_so3 import omegas

lin = arrays(np.float64, 3, elements=st.floats(-100, 100, allow_nan=False))


@st.composite
def twists(draw):
    return np.r_[draw(omegas()), draw(lin)]


@settings(max_examples=300, deadline=None)
@given(twists())
def test_log_exp_round_trip(V):
    T = se3.exp(V)
    assert se3.is_member(T, tol=1e-12)
    assert np.linalg.norm(se3.log(T) - V) <= 1e-12 * max(1.0, np.linalg.norm(V))
    assert np.linalg.norm(se3.exp(se3.log(T)) - T) <= 1e-12 * max(1.0, np.linalg.norm(V[3:]))


@settings(max_examples=100, deadline=None)
@given(twists())
def test_exp_matches_scipy_expm(V):
    from scipy.linalg import expm

    np.testing.assert_allclose(se3.exp(V), expm(se3.hat(V)), atol=1e-10 * max(1, np.linalg.norm(V)))


@settings(max_examples=200, deadline=None)
@given(twists(), twists(), twists())
def test_adjoint_identities(A, B, V):
    TA, TB = se3.exp(A), se3.exp(B)
    np.testing.assert_allclose(se3.adjoint(TA @ TB), se3.adjoint(TA) @ se3.adjoint(TB), atol=1e-9)
    np.testing.assert_allclose(
        se3.hat(se3.adjoint(TA) @ V), TA @ se3.hat(V) @ se3.inverse(TA), atol=1e-9
    )
    np.testing.assert_allclose(se3.inverse(TA) @ TA, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(
        se3.hat(se3.bracket(A, B)), se3.hat(A) @ se3.hat(B) - se3.hat(B) @ se3.hat(A), atol=1e-9
    )
    np.testing.assert_allclose(se3.ad(A) @ B, se3.bracket(A, B), atol=1e-10)


@settings(max_examples=100, deadline=None)
@given(st.lists(twists(), min_size=1, max_size=5))
def test_batch_equals_single(Vs):
    V = np.array(Vs)
    T = se3.exp(V)
    for i in range(len(Vs)):
        assert np.array_equal(T[i], se3.exp(V[i]))
        assert np.array_equal(se3.log(T)[i], se3.log(T[i]))
        assert np.array_equal(se3.adjoint(T)[i], se3.adjoint(T[i]))
        assert np.array_equal(se3.inverse(T)[i], se3.inverse(T[i]))
        assert np.array_equal(se3.ad(V)[i], se3.ad(V[i]))
    R, p = se3.to_rp(T)
    assert np.array_equal(se3.from_rp(R, p), T)
    S, th = se3.axis_angle(V)
    np.testing.assert_allclose(S * np.asarray(th)[:, None], V, rtol=1e-15, atol=1e-300)


def test_broadcasting():
    rng = np.random.default_rng(2)
    V1, V2 = rng.normal(size=(4, 1, 6)), rng.normal(size=(3, 6))
    B = se3.bracket(V1, V2)
    assert B.shape == (4, 3, 6)
    assert np.array_equal(B[2, 1], se3.bracket(V1[2, 0], V2[1]))
    T = se3.from_rp(np.eye(3), rng.normal(size=(5, 3)))
    assert T.shape == (5, 4, 4)
    with pytest.raises(ValueError, match="do not broadcast"):
        se3.bracket(np.zeros((2, 6)), np.zeros((3, 6)))


@pytest.mark.parametrize("k", [0.0, 1e-12, 1e-9, 1e-6])
def test_log_near_pi_with_translation(k):
    rng = np.random.default_rng(3)
    for _ in range(50):
        a = rng.normal(size=3)
        V = np.r_[a / np.linalg.norm(a) * np.pi * (1 - k), rng.normal(size=3) * 5]
        T = se3.exp(V)
        assert np.linalg.norm(se3.exp(se3.log(T)) - T) < 1e-12 * 20
        if k > 0:
            np.testing.assert_allclose(se3.log(T), V, atol=1e-12 * 10)


def test_identity_and_near_identity():
    assert np.array_equal(se3.exp(np.zeros(6)), np.eye(4))
    assert np.array_equal(se3.log(np.eye(4)), np.zeros(6))
    V = np.array([1e-9, -2e-9, 3e-9, 1.0, 2.0, 3.0])
    np.testing.assert_allclose(se3.log(se3.exp(V)), V, rtol=1e-12, atol=1e-22)


def test_projection_and_distance():
    M = se3.exp([0.1, 0.2, 0.3, 1, 2, 3]) + 1e-4 * np.random.default_rng(4).normal(size=(4, 4))
    P = se3.project(M)
    assert se3.is_member(P, tol=1e-12)
    assert se3.distance(M) == pytest.approx(np.linalg.norm(M - P))
    assert so3.is_member(P[:3, :3], tol=1e-12)


def test_validation():
    with pytest.raises(ValueError, match=r"T: not an element of SE\(3\)"):
        se3.log(2 * np.eye(4))
    with pytest.raises(ValueError, match=r"V: expected \(\.\.\., 6\) twists"):
        se3.exp(np.zeros(5))
    with pytest.raises(ValueError, match="V_hat: expected a"):
        se3.vee(np.eye(4))
