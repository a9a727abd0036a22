"""The chapter-9 drop-in's direct Rust paths: results, return types and input validation.

`JointTrajectory`, `ScrewTrajectory`, `CartesianTrajectory` and the two time scalings are each
one binding that validates, samples in closed form and builds the return value itself. These
tests pin down what that must preserve: agreement with the reference `modern_robotics` (also on
the branches of the closed-form samplers), fresh independent output arrays, and the drop-in's
argument checks and messages. Correctness only; speed is measured by benchmarks/run.py.
"""

import itertools

import modern_robotics as ref
import numpy as np
import pytest
from scipy.linalg import expm, logm
from scipy.spatial.transform import Rotation

import mrkit.modern_robotics as mr

rng = np.random.default_rng(2024)
POSE_FNS = ["ScrewTrajectory", "CartesianTrajectory"]


def pose(rotvec: object, p: object) -> np.ndarray:
    X = np.eye(4)
    X[:3, :3] = Rotation.from_rotvec(np.asarray(rotvec, dtype=float)).as_matrix()
    X[:3, 3] = p
    return X


# ---------------------------------------------------------------- agreement with the reference


@pytest.mark.parametrize("fn", POSE_FNS)
@pytest.mark.parametrize("angle", [0.0, 1e-9, 5e-7, 2e-6, 1e-3, 0.5, 2.0, 3.0])
@pytest.mark.parametrize("method", [3, 5])
def test_pose_trajectories_on_every_sampler_branch(fn: str, angle: float, method: int) -> None:
    # Relative rotation angles on both sides of the samplers' 1e-6 rad switch between the
    # closed form and the general exponential, up to near a half turn (the reference's log
    # is unreliable at exactly pi).
    axis = rng.normal(size=3)
    Xs = pose(rng.normal(size=3) * 0.7, rng.normal(size=3))
    Xe = Xs @ pose(axis / np.linalg.norm(axis) * angle, rng.normal(size=3))
    got = getattr(mr, fn)(Xs, Xe, 3.0, 25, method)
    assert len(got) == 25
    # Independently: matrix exponential and logarithm by scipy, s from the book's polynomials.
    r = np.linspace(0, 1, 25)
    svals = 3 * r**2 - 2 * r**3 if method == 3 else 10 * r**3 - 15 * r**4 + 6 * r**5
    if fn == "ScrewTrajectory":
        L = np.real(logm(np.linalg.inv(Xs) @ Xe))
        indep = [Xs @ expm(L * s) for s in svals]
    else:
        L = np.real(logm(Xs[:3, :3].T @ Xe[:3, :3]))
        indep = [
            np.block(
                [
                    [Xs[:3, :3] @ expm(L * s), (Xs[:3, 3] + s * (Xe[:3, 3] - Xs[:3, 3]))[:, None]],
                    [np.zeros((1, 3)), np.ones((1, 1))],
                ]
            )
            for s in svals
        ]
    for g, w in zip(got, indep):
        np.testing.assert_allclose(g, w, atol=1e-9, rtol=0)
    # The reference's exponentials treat rotations below its NearZero threshold (1e-6 rad) as
    # none at all, so it is only compared where every sampled rotation angle is above 1e-5.
    for g, w, s in zip(got, getattr(ref, fn)(Xs, Xe, 3.0, 25, method), svals):
        if angle == 0.0 or s == 0.0 or angle * s >= 1e-5:
            np.testing.assert_allclose(g, w, atol=1e-9, rtol=0)
    np.testing.assert_allclose(got[0], Xs, atol=1e-12)
    np.testing.assert_allclose(got[-1], Xe, atol=1e-12)


@pytest.mark.parametrize("fn", POSE_FNS)
def test_identical_endpoints_and_long_lists(fn: str) -> None:
    X = pose([0.3, -0.2, 0.9], [1.0, -2.0, 0.5])
    for g in getattr(mr, fn)(X, X, 1.0, 7, 5):
        np.testing.assert_allclose(g, X, atol=1e-14)
    Xe = pose([-1.0, 0.4, 0.2], [0.0, 1.0, 2.0])
    got, want = getattr(mr, fn)(X, Xe, 10.0, 1000, 3), getattr(ref, fn)(X, Xe, 10.0, 1000, 3)
    np.testing.assert_allclose(np.array(got), np.array(want), atol=1e-9, rtol=0)


@pytest.mark.parametrize("method", [3, 5])
def test_joint_trajectory_sizes(method: int) -> None:
    for n, N in [(1, 2), (6, 100), (7, 1000), (0, 4)]:
        a, b = rng.normal(size=(2, n))
        got = mr.JointTrajectory(a, b, 1.7, N, method)
        want = ref.JointTrajectory(a, b, 1.7, N, method)
        assert got.shape == (N, n) and got.dtype == np.float64
        np.testing.assert_allclose(got, want, atol=1e-9, rtol=0)
        np.testing.assert_array_equal(got[0], a)
        np.testing.assert_array_equal(got[-1], b)


def test_array_like_inputs_agree_with_float_arrays() -> None:
    a, b = [1, 0, 2], (0.5, 1.5, -1)
    want = mr.JointTrajectory(np.array(a, float), np.array(b, float), 2.0, 5, 3)
    for x, y in [
        (a, b),
        (np.array(a), np.array(b)),
        (np.array([a, b], float).T[:, 0], b),
        (np.array(a, np.float32), list(b)),
        ([True, 0, 2], b),
    ]:
        np.testing.assert_array_equal(mr.JointTrajectory(x, y, 2.0, 5, 3), want)
    Xs, Xe = pose([0.1, 0.2, 0.3], [1, 2, 3]), pose([0.4, -0.2, 0.1], [0, 1, 0])
    for fn in POSE_FNS:
        want_list = getattr(mr, fn)(Xs, Xe, 2.0, 4, 5)
        for x, y in [(Xs.tolist(), Xe.tolist()), (np.asfortranarray(Xs), Xe), (Xs, Xe.T.copy().T)]:
            for g, w in zip(getattr(mr, fn)(x, y, 2.0, 4, 5), want_list):
                np.testing.assert_array_equal(g, w)


def test_keyword_arguments_use_the_reference_names() -> None:
    Xs, Xe = np.eye(4), pose([0.0, 0.0, 1.0], [1, 0, 0])
    a = mr.ScrewTrajectory(Xs, Xe, Tf=2.0, N=3, method=3)
    b = mr.CartesianTrajectory(Xstart=Xs, Xend=Xe, Tf=2.0, N=3, method=5)
    c = mr.JointTrajectory(thetastart=[0.0], thetaend=[1.0], Tf=1, N=3, method=3)
    assert len(a) == len(b) == 3 and c.shape == (3, 1)
    assert mr.CubicTimeScaling(Tf=2, t=1) == 0.5


# ---------------------------------------------------------------- return values


@pytest.mark.parametrize("fn", POSE_FNS)
def test_pose_list_entries_are_fresh_and_independent(fn: str) -> None:
    Xs, Xe = pose([0.2, 0.1, -0.3], [1, 2, 3]), pose([-0.5, 0.4, 0.9], [0, -1, 2])
    got = getattr(mr, fn)(Xs, Xe, 2.0, 6, 5)
    assert type(got) is list
    for X in got:
        assert type(X) is np.ndarray and X.dtype == np.float64 and X.shape == (4, 4)
        assert X.flags.c_contiguous and X.flags.writeable
    for X, Y in itertools.combinations(got, 2):
        assert not np.shares_memory(X, Y)
    again = getattr(mr, fn)(Xs, Xe, 2.0, 6, 5)
    assert not any(np.shares_memory(X, Y) for X in got for Y in again)
    # Writing into one entry (as user code may) leaves every other entry, and the next call,
    # untouched.
    snapshot = [X.copy() for X in got]
    got[2][...] = -7.0
    got[4][0, 3] = 99.0
    for i, X in enumerate(got):
        if i not in (2, 4):
            np.testing.assert_array_equal(X, snapshot[i])
    assert got[4][1, 3] == snapshot[4][1, 3]
    for X, Y in zip(getattr(mr, fn)(Xs, Xe, 2.0, 6, 5), snapshot):
        np.testing.assert_array_equal(X, Y)
    # Inputs are never written.
    np.testing.assert_array_equal(Xs, pose([0.2, 0.1, -0.3], [1, 2, 3]))


def test_pose_entries_outlive_the_list() -> None:
    X = mr.ScrewTrajectory(np.eye(4), pose([0, 0, 1.0], [1, 0, 0]), 1.0, 50, 3)[-1]
    np.testing.assert_allclose(X, pose([0, 0, 1.0], [1, 0, 0]), atol=1e-12)


def test_joint_trajectory_is_a_fresh_array() -> None:
    a, b = np.zeros(3), np.ones(3)
    got = mr.JointTrajectory(a, b, 1.0, 4, 3)
    assert type(got) is np.ndarray and got.flags.c_contiguous and got.flags.owndata
    assert not np.shares_memory(got, a) and not np.shares_memory(got, b)
    got[:] = 5.0
    np.testing.assert_array_equal(a, 0.0)
    np.testing.assert_array_equal(b, 1.0)


def test_time_scaling_return_types_and_clamping() -> None:
    for f, g in [
        (mr.CubicTimeScaling, ref.CubicTimeScaling),
        (mr.QuinticTimeScaling, ref.QuinticTimeScaling),
    ]:
        for t in (0, 0.3, 1, 1.9, np.float64(1.2), np.array(0.7)):
            v = f(2, t)
            assert type(v) is float
            assert abs(v - g(2, float(t))) < 1e-15
        assert f(2.0, -1.0) == 0.0 and f(2.0, 3.0) == 1.0
        t = np.linspace(0, 2, 12).reshape(3, 4)
        out = f(2.0, t)
        assert out.shape == (3, 4) and out.dtype == np.float64
        np.testing.assert_allclose(out, g(2.0, t), atol=1e-15)
        np.testing.assert_array_equal(f(2.0, [-1.0, 5.0]), [0.0, 1.0])
        assert f(2.0, []).shape == (0,)


# ---------------------------------------------------------------- validation


@pytest.mark.parametrize("fn", ["JointTrajectory", *POSE_FNS])
def test_N_method_and_Tf_checks(fn: str) -> None:
    args = (
        ([0.0, 1.0], [1.0, 2.0])
        if fn == "JointTrajectory"
        else (np.eye(4), pose([0, 0, 1], [1, 2, 3]))
    )
    f = getattr(mr, fn)
    for N in (4, 4.0, np.int64(4), np.float64(4.0)):
        assert len(f(*args, 1.0, N, 3)) == 4
    for N in (1, 0, -3, 4.5, True, "4"):
        with pytest.raises(
            ValueError, match=r"^N: expected an integer number of points >= 2, got "
        ):
            f(*args, 1.0, N, 3)
    with pytest.raises(ValueError, match=r"^N: .* points exceed the maximum array size"):
        f(*args, 1.0, 2**70, 3)
    for N in (None, [4]):
        with pytest.raises(TypeError):
            f(*args, 1.0, N, 3)
    for m, cubic in ((3, True), (5, False), (3.0, True), (np.int64(5), False)):
        want = f(*args, 1.0, 5, 3 if cubic else 5)
        for g, w in zip(f(*args, 1.0, 5, m), want):
            np.testing.assert_array_equal(g, w)
    for m in (0, 4, 7, "3", 3.5, True, None):
        with pytest.raises(
            ValueError, match=r"^method: expected 3 \(cubic\) or 5 \(quintic\) time scaling, got "
        ):
            f(*args, 1.0, 5, m)
    for Tf in (0, -1.0):
        with pytest.raises(ValueError, match="duration must be positive"):
            f(*args, Tf, 5, 3)
    with pytest.raises(ValueError, match="NaN or infinite"):
        f(*args, float("inf"), 5, 3)
    with pytest.raises(TypeError):
        f(*args, None, 5, 3)
    # N is checked before method, method before Tf.
    with pytest.raises(ValueError, match="^N"):
        f(*args, -1.0, 1, 7)
    with pytest.raises(ValueError, match="^method"):
        f(*args, -1.0, 5, 7)


def test_joint_vector_checks() -> None:
    with pytest.raises(
        ValueError, match=r"^thetaend: expected the shape of thetastart \(2,\), got \(1,\)$"
    ):
        mr.JointTrajectory([0.0, 1.0], [1.0], 1.0, 3, 3)
    with pytest.raises(
        ValueError, match=r"^thetaend: expected the shape of thetastart \(\), got \(\)$"
    ):
        mr.JointTrajectory(0.0, 1.0, 1.0, 3, 3)
    with pytest.raises(ValueError, match=r"\(1, 1\), got \(1, 1\)$"):
        mr.JointTrajectory([[0.0]], [[1.0]], 1.0, 3, 3)
    # NaN passes through, as in the reference.
    assert np.isnan(mr.JointTrajectory([np.nan, 0.0], [1.0, 1.0], 1.0, 3, 3)[:, 0]).all()


@pytest.mark.parametrize("fn", POSE_FNS)
def test_transform_checks(fn: str) -> None:
    f = getattr(mr, fn)
    X = np.eye(4)
    with pytest.raises(ValueError, match=r"^Xstart: expected a \(4, 4\) transform, got \(3, 3\)"):
        f(np.eye(3), X, 1.0, 3, 3)
    with pytest.raises(ValueError, match=r"^Xend: expected a \(4, 4\) transform"):
        f(X, np.eye(3), 1.0, 3, 3)
    bad = np.eye(4)
    bad[3, 0] = 0.5
    for a, b, name in [(bad, X, "Xstart"), (X, bad, "Xend")]:
        with pytest.raises(
            ValueError, match=f"^{name}: not a rigid transform: DistanceToSE3 = 0.500"
        ):
            f(a, b, 1.0, 3, 3)
    nan = np.eye(4)
    nan[0, 3] = np.nan
    with pytest.raises(ValueError, match="^Xstart: contains NaN or infinite entries"):
        f(nan, X, 1.0, 3, 3)
    with pytest.raises(TypeError, match="^Xend"):
        f(X, "not a pose", 1.0, 3, 3)


@pytest.mark.parametrize("fn", POSE_FNS)
def test_poses_are_used_as_given_up_to_the_dropin_tolerance(fn: str) -> None:
    # As the reference, the drop-in computes with the poses it is given (3-decimal poses
    # included); it refuses only those whose DistanceToSE3 exceeds 0.05
    # (docs/modern_robotics_differences.md). Perturbations on either side of the threshold.
    R = pose([0.4, -0.3, 1.1], [1, 2, 3])
    for rel in (1e-6, 0.02, 0.5, 0.9, 0.99, 1.01, 1.1, 2.0):
        for k in range(4):
            X = R.copy()
            if k == 0:
                X[:3, :3] *= np.sqrt(1 + rel * 0.05 / np.sqrt(3))
            elif k == 1:
                X[:3, :3] = X[:3, :3] @ (np.eye(3) + np.diag([rel * 0.025, 0, 0]))
            elif k == 2:
                X[3, :3] = [rel * 0.05, 0, 0]
            else:
                E = rng.normal(size=(3, 3))
                X[:3, :3] += E / np.linalg.norm(E) * rel * 0.025
            d = ref.DistanceToSE3(X)
            if abs(d - 0.05) < 1e-9:
                continue
            if d <= 0.05:
                got = getattr(mr, fn)(X, R, 1.0, 3, 3)
                if rel < 1e-3:
                    continue  # X within 1e-6 rad of R: the reference drops the rotation
                want = getattr(ref, fn)(X, R, 1.0, 3, 3)
                for a, b in zip(got, want):
                    np.testing.assert_allclose(a, b, rtol=0, atol=1e-12)
            else:
                with pytest.raises(ValueError, match="^Xstart: not a rigid transform"):
                    getattr(mr, fn)(X, R, 1.0, 3, 3)


def test_time_scaling_checks() -> None:
    for f in (mr.CubicTimeScaling, mr.QuinticTimeScaling):
        for Tf in (0, -1.0):
            with pytest.raises(ValueError, match="^Tf: a duration must be positive"):
                f(Tf, 0.5)
        with pytest.raises(ValueError, match="^t: contains NaN or infinite entries"):
            f(2.0, float("nan"))
        with pytest.raises(ValueError, match="^t: contains NaN or infinite entries"):
            f(2.0, [0.1, np.inf])
        with pytest.raises(TypeError, match="^t: expected an array of real numbers"):
            f(2.0, "0.5")
        with pytest.raises(TypeError):
            f(None, 0.5)


@pytest.mark.parametrize("fn", POSE_FNS)
def test_pose_buffers_are_reused_only_when_no_pose_is_left(fn: str) -> None:
    # The pose buffer of a call goes back to a small pool once every pose of that call is gone;
    # anything still referring to one pose (the pose, a slice of it) must keep its numbers.
    f = getattr(mr, fn)
    Xs, Xe = pose([0.2, 0.1, -0.3], [1, 2, 3]), pose([-0.5, 0.4, 0.9], [0, -1, 2])
    want = [X.copy() for X in f(Xs, Xe, 2.0, 5, 3)]
    a = f(Xs, Xe, 2.0, 5, 3)
    kept_pose = a[3]
    kept_slice = a[1][:3, 1:]
    kept_copy = kept_slice.copy()
    del a
    others = [f(Xe, Xs, 1.0, 5, 5) for _ in range(10)]  # same size: may take recycled buffers
    np.testing.assert_array_equal(kept_pose, want[3])
    np.testing.assert_array_equal(kept_slice, kept_copy)
    for b, c in itertools.combinations(others, 2):
        assert not any(np.shares_memory(x, y) for x in b for y in c)
        for x, y in zip(b, c):
            np.testing.assert_array_equal(x, y)
    assert not any(np.shares_memory(kept_pose, x) for b in others for x in b)
    del others
    for g, w in zip(f(Xs, Xe, 2.0, 5, 3), want):
        np.testing.assert_array_equal(g, w)
