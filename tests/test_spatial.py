"""mrkit.spatial: screw axes, changes of frame of twists and wrenches, power."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mrkit import se3, spatial
from test_se3 import twists


@settings(max_examples=200, deadline=None)
@given(twists(), twists(), twists(), twists())
def test_power_is_frame_independent(X, Y, V, F):
    T_ab, T_bc = se3.exp(X), se3.exp(Y)
    V_a = spatial.twist_change_frame(T_ab, V)
    F_a = spatial.wrench_change_frame(T_ab, F)
    scale = 1 + np.linalg.norm(V) * np.linalg.norm(F) * 100
    assert spatial.power(V_a, F_a) == pytest.approx(spatial.power(V, F), abs=1e-10 * scale)
    # F_a = Ad_{T_ba}^T F_b (book eq. 3.98), V_a = Ad_{T_ab} V_b (eq. 3.83).
    np.testing.assert_allclose(F_a, se3.adjoint(se3.inverse(T_ab)).T @ F, atol=1e-9 * scale)
    np.testing.assert_allclose(V_a, se3.adjoint(T_ab) @ V, atol=1e-9 * scale)
    # Composition of frame changes.
    np.testing.assert_allclose(
        spatial.twist_change_frame(T_ab, spatial.twist_change_frame(T_bc, V)),
        spatial.twist_change_frame(T_ab @ T_bc, V),
        atol=1e-9 * scale,
    )


@settings(max_examples=200, deadline=None)
@given(
    st.lists(st.floats(-5, 5), min_size=3, max_size=3),
    st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda s: np.linalg.norm(s) > 1e-2),
    st.floats(-10, 10),
)
def test_screw_axis_round_trip(q, s, h):
    S = spatial.screw_axis(q, s, h)
    shat = np.asarray(s) / np.linalg.norm(s)
    # Independent formula: (s, -s x q + h s).
    np.testing.assert_allclose(S, np.r_[shat, -np.cross(shat, q) + h * shat], atol=1e-12)
    q2, s2, h2 = spatial.screw_parameters(S)
    np.testing.assert_allclose(s2, shat, atol=1e-14)
    assert h2 == pytest.approx(h, abs=1e-12)
    assert np.linalg.norm(np.cross(q2 - np.asarray(q), s2)) < 1e-11


def test_screw_axis_batches_and_infinite_pitch():
    q = np.zeros((4, 3))
    S = spatial.screw_axis(q, [0, 0, 1.0], [0.0, 1.0, np.inf, -np.inf])
    np.testing.assert_array_equal(
        S,
        [[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, 0, 1], [0, 0, 0, 0, 0, 1], [0, 0, 0, 0, 0, -1]],
    )
    q, s, h = spatial.screw_parameters(S[2])
    assert h == np.inf and np.array_equal(s, [0, 0, 1.0])
    with pytest.raises(ValueError, match="h: .*NaN"):
        spatial.screw_axis([0, 0, 0], [0, 0, 1], np.nan)
    with pytest.raises(ValueError, match="s: the screw direction"):
        spatial.screw_axis([0, 0, 0], [0, 0, 0], 1.0)
    with pytest.raises(TypeError, match="h:"):
        spatial.screw_axis([0, 0, 0], [0, 0, 1], 1j)
    with pytest.raises(ValueError, match="S: the zero twist"):
        spatial.screw_parameters(np.zeros(6))


def test_batch_equals_single_and_broadcast():
    rng = np.random.default_rng(8)
    T = se3.exp(rng.normal(size=(5, 6)))
    V = rng.normal(size=(5, 6))
    Va = spatial.twist_change_frame(T, V)
    Fa = spatial.wrench_change_frame(T, V)
    for i in range(5):
        assert np.array_equal(Va[i], spatial.twist_change_frame(T[i], V[i]))
        assert np.array_equal(Fa[i], spatial.wrench_change_frame(T[i], V[i]))
    assert spatial.twist_change_frame(T[0], V).shape == (5, 6)
    assert spatial.power(V, V).shape == (5,)
    with pytest.raises(ValueError, match=r"T_ab: not an element of SE\(3\)"):
        spatial.twist_change_frame(2 * np.eye(4), V[0])


def test_classes():
    V = spatial.Twist([0, 0, 1.0], [1.0, 0, 0])
    F = spatial.Wrench.from_vector([0, 0, 2.0, 3.0, 0, 0])
    T = se3.exp([0.3, -0.2, 0.1, 1, 2, 3])
    assert V.change_frame(T).power(F.change_frame(T)) == pytest.approx(V.power(F))
    assert V.power(F) == 5.0
    np.testing.assert_array_equal(
        spatial.wrench_from_force([0, 0, 1.0], [1.0, 0, 0]), [0, -1, 0, 0, 0, 1]
    )
