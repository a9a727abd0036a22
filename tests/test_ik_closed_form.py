"""Closed-form inverse kinematics (issue 20, book section 6.1): ``OpenChain.ik_all`` and
``OpenChain.ik_closed_form`` on UR-family and spherical-wrist arms, checked against forward
kinematics, the generating configurations and the numerical IK."""

import numpy as np
import pytest

import mrkit
from _ik_arms import ARMS, _gap, _rev
from mrkit import robots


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
    sawyer = robots.sawyer()  # 7R with offsets: no joint leaves a 6R closed form
    assert sawyer.ik_closed_form is None and sawyer.ik_redundant_joint is None
    with pytest.raises(ValueError, match="chain"):
        sawyer.ik_all(np.eye(4), redundancy=0.0)
    ur5 = robots.ur5()
    short = mrkit.OpenChain.from_mr(ur5.M, ur5.Slist[:, :5])
    with pytest.raises(ValueError, match="6 joints"):
        short.ik_all(np.eye(4))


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
