"""Dubins and Reeds-Shepp shortest paths (book 13.3.3) against OMPL's state spaces, plus
endpoint integration, sampling continuity and degenerate cases."""

from __future__ import annotations

import numpy as np
import pytest
from ompl import base as ob

import mrkit.mobile as mob

SPACES = {
    "dubins": (mob.dubins, ob.DubinsStateSpace),
    "reeds_shepp": (mob.reeds_shepp, ob.ReedsSheppStateSpace),
}


def _ompl_distance(space: type, q0: np.ndarray, q1: np.ndarray, radius: float) -> float:
    s = space(radius)
    a, b = s.allocState(), s.allocState()
    for st, q in ((a, q0), (b, q1)):
        st.setX(float(q[1]))
        st.setY(float(q[2]))
        st.setYaw(float(q[0]))
    return float(s.distance(a, b))


def _wrap(a: float) -> float:
    return float((a + np.pi) % (2 * np.pi) - np.pi)


def _end_by_integration(path: mob.CarPath) -> np.ndarray:
    """Integrate the segments independently of the core: arcs as rotations about their centres."""
    rho = path.radius
    phi, x, y = path.q0
    for turn, length in path.segments:
        if turn == "S":
            x, y = x + length * np.cos(phi), y + length * np.sin(phi)
            continue
        side = 1.0 if turn == "L" else -1.0
        cx, cy = x - side * rho * np.sin(phi), y + side * rho * np.cos(phi)
        dphi = side * length / rho
        c, s = np.cos(dphi), np.sin(dphi)
        x, y = cx + c * (x - cx) - s * (y - cy), cy + s * (x - cx) + c * (y - cy)
        phi += dphi
    return np.array([phi, x, y])


def _pairs(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, np.ndarray, float]]:
    out = []
    for _ in range(n):
        radius = float(rng.choice([0.01, 0.3, 1.0, 2.5]) * rng.uniform(0.5, 2))
        lo, hi = [-np.pi, -4, -4], [np.pi, 4, 4]
        out.append((rng.uniform(lo, hi), rng.uniform(lo, hi), radius))
    return out


@pytest.mark.parametrize("name", SPACES)
def test_lengths_match_ompl_on_random_pairs(name: str) -> None:
    fn, space = SPACES[name]
    rng = np.random.default_rng(11)
    words = set()
    for q0, q1, radius in _pairs(rng, 3000):
        p = fn(q0, q1, radius)
        d = _ompl_distance(space, q0, q1, radius)
        assert p.length == pytest.approx(d, rel=1e-9, abs=1e-9), (q0, q1, radius, p.word)
        end = _end_by_integration(p)
        assert abs(_wrap(end[0] - q1[0])) < 1e-8
        np.testing.assert_allclose(end[1:], q1[1:], atol=1e-8 * max(1.0, radius))
        words.add(p.word)
        if name == "dubins":
            assert all(length >= 0 for _, length in p.segments)
    if name == "dubins":
        assert words == {"LSL", "RSR", "LSR", "RSL", "RLR", "LRL"}
    else:
        assert len(words) >= 15  # CSC, CCC, CCCC, CCSC, CSCC and CCSCC families all occur


@pytest.mark.parametrize("name", SPACES)
def test_degenerate_cases(name: str) -> None:
    fn, space = SPACES[name]
    q = np.array([0.4, 1.0, -2.0])
    p = fn(q, q, 1.0)
    assert p.length == 0.0
    np.testing.assert_array_equal(p.sample(0.1), [q, q])
    # straight ahead: the length is the distance
    q1 = q + np.array([0.0, 3 * np.cos(0.4), 3 * np.sin(0.4)])
    assert fn(q, q1, 1.0).length == pytest.approx(3.0, abs=1e-12)
    assert fn(q, q1, 1.0).length == pytest.approx(_ompl_distance(space, q, q1, 1.0), abs=1e-12)
    # a small radius: turning on the spot costs almost nothing; the length tends to the distance
    for radius in (1e-3, 1e-5):
        qa, qb = np.array([0.0, 0.0, 0.0]), np.array([2.0, 1.0, 1.0])
        length = fn(qa, qb, radius).length
        assert length == pytest.approx(_ompl_distance(space, qa, qb, radius), rel=1e-9)
        assert length == pytest.approx(np.sqrt(2), abs=10 * radius)


@pytest.mark.parametrize("name", SPACES)
def test_batched_lengths(name: str) -> None:
    fn, space = SPACES[name]
    batch = mob.reeds_shepp_length if name == "reeds_shepp" else mob.dubins_length
    rng = np.random.default_rng(14)
    q0 = rng.uniform([-np.pi, -4, -4], [np.pi, 4, 4], size=(40, 50, 3))
    q1 = rng.uniform([-np.pi, -4, -4], [np.pi, 4, 4], size=(40, 50, 3))
    lengths = batch(q0, q1, 0.7)
    assert lengths.shape == (40, 50)
    for i, j in [(0, 0), (3, 7), (39, 49)]:
        assert lengths[i, j] == fn(q0[i, j], q1[i, j], 0.7).length
        assert lengths[i, j] == pytest.approx(
            _ompl_distance(space, q0[i, j], q1[i, j], 0.7), abs=1e-9
        )
    with pytest.raises(ValueError, match="q1"):
        batch(q0, q1[:, :10], 0.7)
    with pytest.raises(ValueError, match="radius"):
        batch(q0, q1, -1.0)


def test_reeds_shepp_reverse_and_never_longer_than_dubins() -> None:
    p = mob.reeds_shepp([0, 0, 0], [0, -2, 0], 1.0)
    assert p.length == pytest.approx(2.0) and p.segments[1][1] == pytest.approx(-2.0)
    rng = np.random.default_rng(12)
    for q0, q1, radius in _pairs(rng, 500):
        assert mob.reeds_shepp(q0, q1, radius).length <= mob.dubins(q0, q1, radius).length + 1e-12


@pytest.mark.parametrize("name", SPACES)
def test_sampling_continuous_with_exact_endpoints(name: str) -> None:
    fn, _ = SPACES[name]
    rng = np.random.default_rng(13)
    for q0, q1, radius in _pairs(rng, 200):
        p = fn(q0, q1, radius)
        step = max(p.length / 50, 1e-3)
        s = p.sample(step)
        np.testing.assert_array_equal(s[0], q0)
        np.testing.assert_array_equal(s[-1, 1:], q1[1:])
        assert _wrap(s[-1, 0] - q1[0]) == pytest.approx(0.0, abs=1e-12)
        assert s.shape[0] == max(int(np.ceil(p.length / step - 1e-9)), 1) + 1
        # consecutive samples: position moves at most one step, heading at most step / radius
        dxy = np.hypot(*np.diff(s[:, 1:], axis=0).T)
        assert dxy.max() <= step * (1 + 1e-9) + 1e-9
        assert np.abs(np.diff(s[:, 0])).max() <= step / radius * (1 + 1e-9) + 1e-9


def test_bad_input() -> None:
    for fn in (mob.dubins, mob.reeds_shepp):
        with pytest.raises(ValueError, match="radius"):
            fn([0, 0, 0], [0, 1, 1], -1.0)
        with pytest.raises(ValueError, match="radius"):
            fn([0, 0, 0], [0, 1, 1], 0.0)
        with pytest.raises(ValueError, match="q0"):
            fn([0, 0], [0, 1, 1], 1.0)
        with pytest.raises(ValueError, match="q1"):
            fn([0, 0, 0], [0, np.inf, 1], 1.0)
        with pytest.raises(ValueError, match="step"):
            fn([0, 0, 0], [0, 1, 1], 1.0).sample(0.0)
