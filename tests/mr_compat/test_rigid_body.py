"""Differential tests of the chapter-3 drop-in against the reference ``modern_robotics`` 1.1.1.

On inputs where the reference is right, every function must agree with it to 1e-9 (same type,
same shape). The tests at the end pin each deliberate difference (docs/rigid_body.md).
"""

from __future__ import annotations

import warnings

import modern_robotics as ref
import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr

RNG = np.random.default_rng(20240601)
N = 200


def unit(rng: np.random.Generator = RNG) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def rotation(theta_max: float = np.pi - 0.01) -> np.ndarray:
    return np.asarray(ref.MatrixExp3(ref.VecToso3(unit() * RNG.uniform(1e-4, theta_max))))


def transform(theta_max: float = np.pi - 0.01) -> np.ndarray:
    return np.asarray(ref.RpToTrans(rotation(theta_max), RNG.normal(scale=3.0, size=3)))


def quiet(f, *args):
    """Call a reference function with its NumPy warnings (arccos of < -1, 0/0) silenced."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with np.errstate(all="ignore"):
            return f(*args)


def same(a, b, tol: float = 1e-9) -> None:
    """Same structure, shapes and values (to tol, relative to the size of the values)."""
    if isinstance(b, tuple):
        assert isinstance(a, tuple) and len(a) == len(b)
        for x, y in zip(a, b):
            same(x, y, tol)
        return
    if isinstance(b, np.ndarray):
        assert isinstance(a, np.ndarray) and a.dtype == np.float64
        assert a.shape == b.shape, (a.shape, b.shape)
        scale = max(1.0, float(np.max(np.abs(b), initial=0.0)))
        np.testing.assert_allclose(a, b, rtol=0, atol=tol * scale)
        return
    if isinstance(b, (bool, np.bool_)):
        assert isinstance(a, (bool, np.bool_)) and bool(a) == bool(b)
        return
    assert isinstance(a, float)
    assert abs(a - float(b)) <= tol * max(1.0, abs(float(b)))


CASES = {
    "NearZero": lambda: (float(RNG.choice([-1, 1]) * 10 ** RNG.uniform(-9, -3)),),
    "Normalize": lambda: (RNG.normal(size=int(RNG.integers(1, 8))),),
    "RotInv": lambda: (rotation(),),
    "VecToso3": lambda: (RNG.normal(size=3),),
    "so3ToVec": lambda: (ref.VecToso3(RNG.normal(size=3)),),
    "AxisAng3": lambda: (RNG.normal(size=3) * 10 ** RNG.uniform(-5, 2),),
    "MatrixExp3": lambda: (ref.VecToso3(unit() * 10 ** RNG.uniform(-5, 2)),),
    "MatrixLog3": lambda: (rotation(),),
    "RpToTrans": lambda: (rotation(), RNG.normal(size=3)),
    "TransToRp": lambda: (transform(),),
    "TransInv": lambda: (transform(),),
    "VecTose3": lambda: (RNG.normal(size=6),),
    "se3ToVec": lambda: (ref.VecTose3(RNG.normal(size=6)),),
    "Adjoint": lambda: (transform(),),
    "ScrewToAxis": lambda: (RNG.normal(size=3), unit(), float(RNG.normal(scale=3))),
    "AxisAng6": lambda: (np.r_[unit() * RNG.uniform(1e-5, 4), RNG.normal(size=3)],),
    "MatrixExp6": lambda: (
        ref.VecTose3(np.r_[unit() * 10 ** RNG.uniform(-5, 1), RNG.normal(scale=3, size=3)]),
    ),
    "MatrixLog6": lambda: (transform(),),
    "ProjectToSO3": lambda: (rotation() + RNG.normal(scale=0.05, size=(3, 3)),),
    "ProjectToSE3": lambda: (transform() + RNG.normal(scale=0.05, size=(4, 4)),),
    "DistanceToSO3": lambda: (
        rotation() + RNG.normal(scale=10 ** RNG.uniform(-5, 0), size=(3, 3)),
    ),
    "DistanceToSE3": lambda: (
        transform() + RNG.normal(scale=10 ** RNG.uniform(-5, 0), size=(4, 4)),
    ),
    "TestIfSO3": lambda: (rotation() + RNG.normal(scale=10 ** RNG.uniform(-6, -2), size=(3, 3)),),
    "TestIfSE3": lambda: (transform() + RNG.normal(scale=10 ** RNG.uniform(-6, -2), size=(4, 4)),),
    "ad": lambda: (RNG.normal(size=6),),
}


def test_every_chapter3_function_is_covered():
    assert sorted(CASES) == sorted(mr._rigid_body.__all__)
    assert len(CASES) == 25


@pytest.mark.parametrize("name", sorted(CASES))
def test_agrees_with_reference_on_random_inputs(name):
    ours, theirs = getattr(mr, name), getattr(ref, name)
    for _ in range(N):
        args = CASES[name]()
        want = theirs(*args)
        if isinstance(want, np.ndarray):
            want = want.astype(np.float64)
        if name == "AxisAng3" or name == "AxisAng6":
            want = (want[0], float(want[1]))
        if name in ("DistanceToSO3", "DistanceToSE3"):
            want = float(want)
        same(ours(*args), want)


def test_lists_and_int_arrays_are_accepted_like_the_reference():
    assert mr.VecToso3([1, 2, 3]).dtype == np.float64
    same(
        mr.RpToTrans([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [1, 2, 5]),
        ref.RpToTrans(np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]]), [1, 2, 5]).astype(float),
    )
    same(mr.MatrixLog6(np.eye(4, dtype=int)), np.zeros((4, 4)))


# ---------------------------------------------------------------------------------------------
# Deliberate differences (each listed in docs/rigid_body.md).
# ---------------------------------------------------------------------------------------------


def half_turns(n: int = 300) -> list[np.ndarray]:
    out = [np.diag([1.0, -1.0, -1.0]), np.diag([-1.0, 1.0, -1.0]), np.diag([-1.0, -1.0, 1.0])]
    for _ in range(n):
        q = mrkit.so3.exp(unit() * RNG.uniform(0, np.pi))
        out.append(q @ np.diag([1.0, -1.0, -1.0]) @ q.T)
    for _ in range(n):
        out.append(mrkit.so3.exp(unit() * np.pi))
    return out


def test_matrix_log3_is_exact_at_pi_where_the_reference_is_not():
    worst_ref, worst_ours = 0.0, 0.0
    for R in half_turns():
        L = mr.MatrixLog3(R)
        worst_ours = max(worst_ours, np.linalg.norm(mr.MatrixExp3(L) - R))
        assert abs(np.linalg.norm(mr.so3ToVec(L)) - np.pi) < 1e-13
        worst_ref = max(worst_ref, np.linalg.norm(ref.MatrixExp3(quiet(ref.MatrixLog3, R)) - R))
    assert worst_ours < 1e-13
    assert worst_ref > 1.0  # the reference is off by up to 2.83 (= 2 sqrt 2) here


@pytest.mark.parametrize("k", [1e-15, 1e-12, 1e-9, 1e-6])
def test_matrix_log3_is_exact_near_pi_where_the_reference_is_not(k):
    worst_ref, worst_ours = 0.0, 0.0
    for _ in range(300):
        w = unit() * np.pi * (1 - k)
        R = mrkit.so3.exp(w)
        ours = mr.so3ToVec(mr.MatrixLog3(R))
        worst_ours = max(worst_ours, np.linalg.norm(ours - w))
        worst_ref = max(worst_ref, np.linalg.norm(ref.so3ToVec(quiet(ref.MatrixLog3, R)) - w))
    assert worst_ours < 1e-12
    assert worst_ref > 1e-5


def test_matrix_log6_is_exact_near_and_at_pi():
    worst_ref = 0.0
    for R in half_turns(100):
        T = mr.RpToTrans(R, RNG.normal(size=3))
        assert np.linalg.norm(mr.MatrixExp6(mr.MatrixLog6(T)) - T) < 1e-12
        worst_ref = max(worst_ref, np.linalg.norm(ref.MatrixExp6(quiet(ref.MatrixLog6, T)) - T))
    assert worst_ref > 1.0
    V = np.r_[unit() * np.pi * (1 - 1e-10), 1.0, 2.0, 3.0]
    T = mrkit.se3.exp(V)
    same(mr.se3ToVec(mr.MatrixLog6(T)), V, 1e-12)


@pytest.mark.parametrize("theta", [1e-7, 1e-9, 1e-12])
def test_small_rotations_are_kept(theta):
    w = unit() * theta
    # MatrixExp3/6: the reference returns the identity rotation below 1e-6 rad.
    R = mr.MatrixExp3(mr.VecToso3(w))
    np.testing.assert_allclose(R - np.eye(3), mr.VecToso3(w), rtol=0, atol=theta**2)
    assert np.array_equal(ref.MatrixExp3(ref.VecToso3(w)), np.eye(3))
    V = np.r_[w, 1.0, 0.0, 0.0]
    T = mr.MatrixExp6(mr.VecTose3(V))
    assert np.linalg.norm(T[:3, :3] - R) < 1e-16
    assert np.array_equal(ref.MatrixExp6(ref.VecTose3(V))[:3, :3], np.eye(3))
    # MatrixLog3/6 keep the rotation even when tr R rounds to 3.
    same(mr.so3ToVec(mr.MatrixLog3(R)), w, 1e-15 / theta * theta)
    np.testing.assert_allclose(mr.so3ToVec(mr.MatrixLog3(R)), w, rtol=1e-6, atol=0)
    np.testing.assert_allclose(mr.se3ToVec(mr.MatrixLog6(T)), V, rtol=0, atol=1e-15)
    # AxisAng6: theta = |omega| whenever omega != 0 (the reference uses |v| below 1e-6).
    S, th = mr.AxisAng6(V)
    assert th == pytest.approx(theta, rel=1e-15)
    np.testing.assert_allclose(S * th, V, rtol=1e-15)
    assert ref.AxisAng6(V)[1] == pytest.approx(1.0)


def test_matrix_log3_tiny_rotation_where_trace_rounds_to_three():
    w = np.array([1e-9, 0.0, 0.0])
    R = mrkit.so3.exp(w)
    assert np.trace(R) == 3.0
    assert np.all(ref.MatrixLog3(R) == 0)
    np.testing.assert_allclose(mr.so3ToVec(mr.MatrixLog3(R)), w, rtol=1e-15)


def test_project_to_so3_with_negative_determinant():
    for _ in range(100):
        R = mrkit.so3.exp(unit() * RNG.uniform(0, np.pi))
        M = R @ np.diag(RNG.uniform(0.5, 2.0, size=3) * [1, 1, -1])
        assert np.linalg.det(M) < 0
        ours, theirs = mr.ProjectToSO3(M), ref.ProjectToSO3(M)
        assert mr.TestIfSO3(ours)
        # Ours is the nearest rotation: no farther than the reference's, nor than R itself.
        assert np.linalg.norm(M - ours) <= np.linalg.norm(M - theirs) + 1e-12
        assert np.linalg.norm(M - ours) <= np.linalg.norm(M - R) + 1e-12
    # An explicit case where the reference's column flip is far from optimal.
    M = np.diag([-0.1, 1.0, 1.0])
    np.testing.assert_allclose(mr.ProjectToSO3(M), np.eye(3), atol=1e-15)
    assert np.linalg.norm(M - ref.ProjectToSO3(M)) > np.linalg.norm(M - np.eye(3)) + 0.5


def test_zero_vectors():
    with pytest.raises(ValueError, match="V: cannot normalize"):
        mr.Normalize([0.0, 0.0, 0.0])
    axis, theta = mr.AxisAng3([0, 0, 0])
    assert theta == 0.0 and np.array_equal(axis, np.zeros(3))
    S, theta = mr.AxisAng6(np.zeros(6))
    assert theta == 0.0 and np.array_equal(S, np.zeros(6))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert np.isnan(ref.AxisAng3(np.zeros(3))[0]).all()


def test_screw_to_axis_infinite_pitch_is_a_translation():
    same(mr.ScrewToAxis([1, 2, 3], [0, 0, 1], np.inf), np.array([0, 0, 0, 0, 0, 1.0]))
    same(mr.ScrewToAxis([1, 2, 3], [0, 0, 1], -np.inf), np.array([0, 0, 0, 0, 0, -1.0]))
    # A non-unit s is used as given, as in the reference (ScrewToAxis is linear in s).
    same(
        mr.ScrewToAxis([1, 2, 3], [0, 0, 2], 0.5),
        ref.ScrewToAxis([1, 2, 3], [0, 0, 2], 0.5).astype(float),
    )


def test_matrices_off_the_group_are_rejected():
    # Accepted and used as given up to DistanceToSO3 0.05 (tests/mr_compat/test_user_inputs.py);
    # 1.05 on a diagonal entry is 0.1 away.
    bad_R = np.diag([1.0, 1.0, 1.05])
    for f in (mr.RotInv, mr.MatrixLog3):
        with pytest.raises(ValueError, match=r"^R: not a rotation: DistanceToSO3 = 0\.103"):
            f(bad_R)
    with pytest.raises(ValueError, match=r"^R: not a rotation: determinant -1"):
        mr.RpToTrans(np.diag([1.0, 1.0, -1.0]), [0, 0, 0])
    bad_T = np.eye(4)
    bad_T[3, 0] = 0.1
    for f in (mr.TransInv, mr.TransToRp, mr.Adjoint, mr.MatrixLog6):
        with pytest.raises(ValueError, match=r"^T: not a rigid transform: DistanceToSE3 = 0\.100"):
            f(bad_T)
    same(mr.RotInv(np.diag([1.0, 1.0, 1.01])), ref.RotInv(np.diag([1.0, 1.0, 1.01])))
    # Within the reference's 1e-3 test: accepted.
    mr.MatrixLog3(np.diag([1.0, 1.0, 1.0 + 1e-4]))
    with pytest.raises(ValueError, match="so3mat: expected a skew-symmetric"):
        mr.MatrixExp3(np.eye(3))
    with pytest.raises(ValueError, match="so3mat: expected a skew-symmetric"):
        mr.so3ToVec(np.ones((3, 3)))
    with pytest.raises(ValueError, match="se3mat: expected a .4, 4. matrix in se.3."):
        mr.MatrixExp6(np.eye(4))
    with pytest.raises(ValueError, match="se3mat"):
        mr.se3ToVec(np.eye(4))


def test_distance_sentinel_matches_reference():
    M = np.diag([1.0, 1.0, -1.0])
    assert mr.DistanceToSO3(M) == ref.DistanceToSO3(M) == 1e9
    T = np.eye(4)
    T[:3, :3] = M
    assert mr.DistanceToSE3(T) == ref.DistanceToSE3(T) == 1e9
    assert mr.TestIfSO3(M) is False and mr.TestIfSE3(T) is False
