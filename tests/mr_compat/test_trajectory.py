"""Drop-in chapter 9 against the reference modern_robotics (to 1e-9 on valid input)."""

import modern_robotics as ref
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mrkit.modern_robotics as mr

rng = np.random.default_rng(9)


def random_pose(r: np.random.Generator) -> np.ndarray:
    X = np.eye(4)
    # keep rotations away from pi, where the reference's log is wrong
    w = r.normal(size=3)
    w *= r.uniform(0, 2.8) / np.linalg.norm(w)
    X[:3, :3] = Rotation.from_rotvec(w).as_matrix()
    X[:3, 3] = r.normal(size=3)
    return X


@pytest.mark.parametrize("Tf", [0.5, 2.0, 7.3])
def test_time_scalings(Tf: float) -> None:
    for t in np.linspace(0, Tf, 17):
        assert abs(mr.CubicTimeScaling(Tf, t) - ref.CubicTimeScaling(Tf, t)) < 1e-12
        assert abs(mr.QuinticTimeScaling(Tf, t) - ref.QuinticTimeScaling(Tf, t)) < 1e-12
    t = np.linspace(0, Tf, 5)
    np.testing.assert_allclose(mr.CubicTimeScaling(Tf, t), ref.CubicTimeScaling(Tf, t), atol=1e-12)


@pytest.mark.parametrize("method", [3, 5])
def test_joint_trajectory(method: int) -> None:
    for _ in range(10):
        a, b = rng.normal(size=(2, 6))
        N = int(rng.integers(2, 30))
        got = mr.JointTrajectory(a, b, 3.2, N, method)
        want = ref.JointTrajectory(a, b, 3.2, N, method)
        assert got.shape == want.shape == (N, 6)
        np.testing.assert_allclose(got, want, atol=1e-9, rtol=0)


@pytest.mark.parametrize("method", [3, 5])
@pytest.mark.parametrize("fn", ["ScrewTrajectory", "CartesianTrajectory"])
def test_pose_trajectories(fn: str, method: int) -> None:
    for _ in range(10):
        Xs, Xe = random_pose(rng), random_pose(rng)
        N = int(rng.integers(2, 20))
        got = getattr(mr, fn)(Xs, Xe, 4.0, N, method)
        want = getattr(ref, fn)(Xs, Xe, 4.0, N, method)
        assert isinstance(got, list) and len(got) == len(want) == N
        for g, w in zip(got, want):
            np.testing.assert_allclose(g, w, atol=1e-9, rtol=0)
        np.testing.assert_allclose(got[-1], Xe, atol=1e-12)


def test_reference_docstring_examples() -> None:
    Xs = np.array([[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]], dtype=float)
    Xe = np.array([[0, 0, 1, 0.1], [1, 0, 0, 0], [0, 1, 0, 4.1], [0, 0, 0, 1]])
    for fn in ("ScrewTrajectory", "CartesianTrajectory"):
        for g, w in zip(getattr(mr, fn)(Xs, Xe, 5, 4, 3), getattr(ref, fn)(Xs, Xe, 5, 4, 3)):
            np.testing.assert_allclose(g, w, atol=1e-12)
    np.testing.assert_allclose(
        mr.JointTrajectory([1, 0, 0, 1, 1, 0.2, 0, 1], [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1], 4, 6, 3),
        ref.JointTrajectory(
            [1, 0, 0, 1, 1, 0.2, 0, 1], [1.2, 0.5, 0.6, 1.1, 2, 2, 0.9, 1], 4, 6, 3
        ),
        atol=1e-12,
    )


@pytest.mark.parametrize("method", [0, 4, 7, "3", 3.5, True])
def test_unknown_method_raises(method: object) -> None:
    # The reference silently uses a quintic for any method other than 3.
    with pytest.raises(ValueError, match="method"):
        mr.JointTrajectory([0.0], [1.0], 1.0, 5, method)
    with pytest.raises(ValueError, match="method"):
        mr.ScrewTrajectory(np.eye(4), np.eye(4), 1.0, 5, method)


def test_bad_N_and_shapes() -> None:
    with pytest.raises(ValueError, match="N"):
        mr.JointTrajectory([0.0], [1.0], 1.0, 1, 3)
    with pytest.raises(ValueError, match="thetaend"):
        mr.JointTrajectory([0.0, 1.0], [1.0], 1.0, 3, 3)
    with pytest.raises(ValueError, match="Xstart"):
        mr.ScrewTrajectory(np.eye(3), np.eye(4), 1.0, 3, 3)
    with pytest.raises(ValueError, match="duration must be positive"):
        mr.CubicTimeScaling(-1.0, 0.5)
