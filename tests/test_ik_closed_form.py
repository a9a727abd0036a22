"""Closed-form inverse kinematics (issue 20, book section 6.1): ``OpenChain.ik_all`` and
``OpenChain.ik_closed_form`` on UR-family and spherical-wrist arms, checked against forward
kinematics, the generating configurations and the numerical IK."""

import numpy as np
import pytest

import mrkit
from mrkit import robots


def _rev(w, q):
    w = np.asarray(w, float) / np.linalg.norm(w)
    return np.r_[w, -np.cross(w, q)]


def _chain(axes, M_p):
    S = np.array([_rev(w, q) for w, q in axes]).T
    M = np.eye(4)
    M[:3, 3] = M_p
    return mrkit.OpenChain.from_mr(M, S)


def puma():
    """PUMA type (section 6.1.1): axes 1, 2 meet, 2 parallel 3, shoulder offset, wrist at w."""
    w = [0.45, 0.15, 0.43]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 1, 0], [0, 0, 0]),
            ([0, 1, 0], [0, 0, 0.43]),
            ([1, 0, 0], w),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
        ],
        [0.55, 0.15, 0.43],
    )


def kuka():
    """Industrial type: axis 2 offset from axis 1, axes 2 and 3 parallel, spherical wrist."""
    w = [0.9, 0.0, 1.15]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 1, 0], [0.2, 0, 0.4]),
            ([0, 1, 0], [0.2, 0, 0.95]),
            ([1, 0, 0], w),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
        ],
        [1.0, 0.0, 1.15],
    )


def tilted():
    """Axes 2 and 3 meeting, skew to axis 1, an oblique wrist: no textbook geometry."""
    w = np.array([0.3, 0.6, 0.9])
    b = [0.3, 0.0, 0.5]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([1, 0, 0], b),
            ([0, 0.6, 0.8], b),
            ([0, 1, 0], w),
            ([1, 0, 1], w),
            ([0, 1, 1], w),
        ],
        w + [0.1, 0.2, 0.05],
    )


def scara_like():
    """Axes 1 and 2 parallel (skew to 3), spherical wrist."""
    w = [0.7, 0.2, 0.6]
    return _chain(
        [
            ([0, 0, 1], [0, 0, 0]),
            ([0, 0, 1], [0.4, 0, 0]),
            ([1, 0, 0], [0.4, 0, 0.3]),
            ([0, 1, 0], w),
            ([1, 0, 0], w),
            ([0, 0, 1], w),
        ],
        [0.7, 0.2, 0.8],
    )


UR10 = dict(L1=0.612, L2=0.5723, H1=0.1273, W1=0.163941, H2=0.1157, W2=0.0922)
UR3 = dict(L1=0.24365, L2=0.21325, H1=0.1519, W1=0.11235, H2=0.08535, W2=0.0819)
ARMS = {
    "ur5": (robots.ur5, "three parallel axes"),
    "ur10": (lambda: robots.ur5(**UR10), "three parallel axes"),
    "ur3": (lambda: robots.ur5(**UR3), "three parallel axes"),
    "puma": (puma, "spherical wrist"),
    "kuka": (kuka, "spherical wrist"),
    "tilted": (tilted, "spherical wrist"),
    "scara_like": (scara_like, "spherical wrist"),
}


def _gap(a, b):
    return np.abs((a - b + np.pi) % (2 * np.pi) - np.pi).max(axis=-1)


@pytest.mark.parametrize("name", list(ARMS))
def test_random_targets_all_solutions_reach_and_contain_generator(name):
    make, kind = ARMS[name]
    chain = make()
    assert chain.ik_closed_form == kind
    rng = np.random.default_rng(1)
    counts = []
    for _ in range(40):
        th = rng.uniform(-np.pi, np.pi, 6)
        T = chain.fk(th)
        sols = chain.ik_all(T)
        assert sols.ndim == 2 and sols.shape[1] == 6 and 1 <= len(sols) <= 8
        for s in sols:
            assert np.abs(chain.fk(s) - T).max() <= 1e-10
            assert np.all(np.abs(s) <= np.pi + 1e-12)
        assert _gap(sols, th).min() < 1e-7
        # distinct
        for i in range(len(sols)):
            assert np.all(_gap(np.delete(sols, i, axis=0), sols[i]) > 1e-7)
        counts.append(len(sols))
    assert max(counts) == 8


@pytest.mark.parametrize("name", ["ur5", "puma", "kuka"])
def test_contains_every_numerical_solution(name):
    chain = ARMS[name][0]()
    rng = np.random.default_rng(2)
    for _ in range(2):
        T = chain.fk(rng.uniform(-np.pi, np.pi, 6))
        sols = chain.ik_all(T)
        guesses = rng.uniform(-np.pi, np.pi, (1000, 6))
        r = chain.ik(np.broadcast_to(T, (1000, 4, 4)).copy(), guesses, max_restarts=0)
        found = r.theta[r.converged]
        assert len(found) > 100
        for th in found:
            assert _gap(sols, th).min() < 1e-6


@pytest.mark.parametrize("name", list(ARMS))
def test_unreachable_gives_no_solution(name):
    chain = ARMS[name][0]()
    T = np.eye(4)
    T[:3, 3] = [10.0, -3.0, 4.0]
    out = chain.ik_all(T)
    assert out.shape == (0, 6)


def test_batched_targets_nested_lists():
    chain = robots.ur5()
    rng = np.random.default_rng(3)
    th = rng.uniform(-np.pi, np.pi, (2, 3, 6))
    T = chain.fk(th)
    out = chain.ik_all(T)
    assert isinstance(out, list) and len(out) == 2 and len(out[0]) == 3
    for i in range(2):
        for j in range(3):
            np.testing.assert_array_equal(out[i][j], chain.ik_all(T[i, j]))
            assert _gap(out[i][j], th[i, j]).min() < 1e-7
    flat = chain.ik_all(T.reshape(6, 4, 4))
    assert isinstance(flat, list) and len(flat) == 6


def test_joint_limits_wrap_and_filter():
    chain = robots.ur5()
    rng = np.random.default_rng(4)
    th = rng.uniform(-1.0, 1.0, 6)
    T = chain.fk(th)
    free = chain.ik_all(T)
    lo, hi = np.full(6, -1.5), np.full(6, 1.5)
    lo[0], hi[0] = 2.0, 2.0 + 2 * np.pi  # joint 1 must be shifted by 2pi
    lim = mrkit.OpenChain.from_mr(chain.M, chain.Slist, joint_limits=np.c_[lo, hi])
    sols = lim.ik_all(T)
    assert len(sols) >= 1
    assert np.all(sols >= lo - 1e-12) and np.all(sols <= hi + 1e-12)
    inside = [s for s in free if np.all(np.abs(s[1:]) <= 1.5)]
    assert len(sols) == len(inside)
    for s in sols:
        assert np.abs(lim.fk(s) - T).max() <= 1e-10


def test_no_closed_form():
    rng = np.random.default_rng(5)
    S = np.array([_rev(rng.normal(size=3), rng.normal(size=3)) for _ in range(6)]).T
    chain = mrkit.OpenChain.from_mr(np.eye(4), S)
    assert chain.ik_closed_form is None
    with pytest.raises(ValueError, match="closed-form"):
        chain.ik_all(np.eye(4))
    wam = robots.wam7()
    assert wam.ik_closed_form is None
    with pytest.raises(ValueError, match="6 joints"):
        wam.ik_all(np.eye(4))


def test_bad_targets():
    chain = robots.ur5()
    T = np.eye(4)
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="T"):
        chain.ik_all(T)
    with pytest.raises(ValueError, match="T"):
        chain.ik_all(np.eye(3))
    with pytest.raises(ValueError, match="T"):
        chain.ik_all(2 * np.eye(4))


def _erd_ur(name):
    import pathlib

    import mrkit.urdf

    root = pathlib.Path(np.__file__).parents[1] / "cmeel.prefix/share/example-robot-data/robots"
    path = root / "ur_description/urdf" / f"{name}_robot.urdf"
    if not path.exists():
        pytest.skip("example-robot-data not installed")
    return mrkit.urdf.load_urdf(str(path), tip_link="tool0").chain()


@pytest.mark.parametrize("name", ["ur3", "ur5", "ur10", "ur5_joint_limited"])
def test_ur_family_from_urdf(name):
    chain = _erd_ur(name)
    assert chain.ik_closed_form == "three parallel axes"
    lo, hi = chain.joint_limits.T
    rng = np.random.default_rng(6)
    for _ in range(20):
        th = rng.uniform(np.maximum(lo, -np.pi), np.minimum(hi, np.pi))
        T = chain.fk(th)
        sols = chain.ik_all(T)
        assert len(sols) >= 1
        assert max(np.abs(chain.fk(s) - T).max() for s in sols) <= 1e-10
        assert np.all(sols >= lo - 1e-12) and np.all(sols <= hi + 1e-12)
        assert _gap(sols, th).min() < 1e-7
    guesses = rng.uniform(-np.pi, np.pi, (1000, 6))
    r = chain.ik(np.broadcast_to(T, (1000, 4, 4)).copy(), guesses, max_restarts=0)
    for t in r.theta[r.converged]:
        assert _gap(sols, t).min() < 1e-6
