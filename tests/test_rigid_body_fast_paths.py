"""The fast paths of the chapter-3 drop-ins give the same answers and errors as the general ones.

- ``ProjectToSO3`` takes a Newton polar iteration for well-conditioned det > 0 input and the SVD
  otherwise: both must be the Procrustes solution computed here independently with NumPy's SVD.
- Fixed-shape arguments that are float64 arrays are read in place through their strides
  (views, transposes, negative strides, unaligned buffers): same results as a contiguous copy,
  same error messages as lists.
- ``ScrewToAxis`` reads Python floats and ints directly: same results as the general scalar path.
- The drop-ins are the compiled functions themselves, and their doctests are still collected.
"""

from __future__ import annotations

import doctest

import numpy as np
import pytest

import mrkit.modern_robotics as mr
from mrkit.modern_robotics import _rigid_body

RNG = np.random.default_rng(2024)


def procrustes(M: np.ndarray) -> np.ndarray:
    """Nearest rotation by NumPy's SVD: ``U diag(1, 1, det(U V^T)) V^T``."""
    U, _, Vt = np.linalg.svd(M / np.abs(M).max())
    return U @ np.diag([1.0, 1.0, np.sign(np.linalg.det(U @ Vt))]) @ Vt


def polar_gap(M: np.ndarray) -> float:
    """``(s2 + sign(det) s3) / s1``: the nearest rotation's relative conditioning."""
    M = M / np.abs(M).max()
    s = np.linalg.svd(M, compute_uv=False)
    return float((s[1] + np.sign(np.linalg.det(M)) * s[2]) / s[0])


def random_rotation() -> np.ndarray:
    return mr.MatrixExp3(mr.VecToso3(RNG.normal(size=3)))


def project_cases():
    for _ in range(100):
        R = random_rotation()
        yield R + RNG.normal(scale=1e-4, size=(3, 3))  # nearly orthogonal: Newton
        yield R + RNG.normal(scale=0.3, size=(3, 3))  # far: scaled Newton or SVD
        yield RNG.normal(size=(3, 3))  # anything, either sign of det
        yield R @ np.diag([1.0, RNG.uniform(0.5, 1.5), -RNG.uniform(0.1, 1.0)])  # det < 0
        yield R @ np.diag([1.0, 0.7, 1e-6])  # nearly singular: SVD
        yield (R + RNG.normal(scale=0.05, size=(3, 3))) * 10.0 ** RNG.integers(-150, 150)


@pytest.mark.parametrize("M", list(project_cases()))
def test_project_to_so3_is_the_procrustes_rotation(M):
    P = mr.ProjectToSO3(M)
    tol = max(1e-13, 1e-14 / polar_gap(M))
    np.testing.assert_allclose(P, procrustes(M), rtol=0, atol=tol)
    assert abs(np.linalg.det(P) - 1.0) < 1e-12
    np.testing.assert_allclose(P.T @ P, np.eye(3), rtol=0, atol=1e-14)


def polar_extended(M: np.ndarray) -> np.ndarray:
    """The orthogonal polar factor in extended precision (``np.longdouble``), by 40 plain Newton
    steps ``X <- (X + X^-T) / 2`` with ``X^-T = cof(X) / det X``."""
    X = M.astype(np.longdouble)
    for _ in range(40):
        a, b, c = X[:, 0], X[:, 1], X[:, 2]
        cof = np.stack([np.cross(b, c), np.cross(c, a), np.cross(a, b)], axis=1)
        X = (X + cof / (a @ cof[:, 0])) / 2
    return X


def test_project_to_so3_near_rotation_is_rounding_exact():
    # The benchmark's case: a rotation plus 1e-4 everywhere, here as a strided view.
    extended = np.finfo(np.longdouble).eps < 1e-18
    for _ in range(200):
        T = mr.RpToTrans(random_rotation(), RNG.normal(size=3)) + RNG.normal(scale=1e-4)
        view = T[:3, :3]
        assert not view.flags.c_contiguous
        P = mr.ProjectToSO3(view)
        np.testing.assert_allclose(P, procrustes(view), rtol=0, atol=1e-14)
        if extended:  # NumPy's SVD itself is only good to a few 1e-15 here
            assert np.abs(P - polar_extended(view)).max() < 6e-16
        np.testing.assert_array_equal(P, mr.ProjectToSO3(view.copy()))
        P4 = mr.ProjectToSE3(T)
        np.testing.assert_array_equal(P4[:3, :3], P)
        np.testing.assert_array_equal(P4[:3, 3], T[:3, 3])
        np.testing.assert_array_equal(P4[3], [0, 0, 0, 1])


def test_project_to_so3_is_idempotent_on_rotations():
    for _ in range(100):
        R = random_rotation()
        np.testing.assert_allclose(mr.ProjectToSO3(R), R, rtol=0, atol=1e-15)


def unaligned(a: np.ndarray) -> np.ndarray:
    """A float64 copy of ``a`` at an odd byte address (not aligned)."""
    buf = np.zeros(a.size * 8 + 1, dtype=np.uint8)[1:]
    out = buf.view(np.float64).reshape(a.shape)
    out[...] = a
    assert not out.flags.aligned
    return out


def layouts(a: np.ndarray):
    """The same values in several memory layouts (all float64, mostly not C-contiguous)."""
    yield "contiguous", np.ascontiguousarray(a)
    yield "fortran", np.asfortranarray(a)
    big = np.zeros((2 * a.shape[0] + 1,) + tuple(2 * s for s in a.shape[1:]))
    idx = (slice(1, None, 2),) + tuple(slice(None, None, 2) for _ in a.shape[1:])
    big[idx] = a
    yield "strided", big[idx]
    flipped = np.ascontiguousarray(a[::-1])
    yield "negative stride", flipped[::-1]
    yield "unaligned", unaligned(a)
    yield "list", a.tolist()


def fixed_shape_calls():
    R = random_rotation()
    T = mr.RpToTrans(R, [0.1, -0.2, 0.3])
    w, V = RNG.normal(size=3), RNG.normal(size=6)
    near = T + 1e-4
    return [
        ("RotInv", R),
        ("VecToso3", w),
        ("so3ToVec", mr.VecToso3(w)),
        ("AxisAng3", w),
        ("MatrixExp3", mr.VecToso3(w)),
        ("MatrixLog3", R),
        ("TransToRp", T),
        ("TransInv", T),
        ("VecTose3", V),
        ("se3ToVec", mr.VecTose3(V)),
        ("Adjoint", T),
        ("AxisAng6", V),
        ("MatrixExp6", mr.VecTose3(V)),
        ("MatrixLog6", T),
        ("ProjectToSO3", near[:3, :3]),
        ("ProjectToSE3", near),
        ("DistanceToSO3", near[:3, :3]),
        ("DistanceToSE3", near),
        ("TestIfSO3", near[:3, :3]),
        ("TestIfSE3", near),
        ("ad", V),
    ]


def as_list(x):
    return [np.asarray(y).tolist() for y in x] if isinstance(x, tuple) else np.asarray(x).tolist()


@pytest.mark.parametrize(
    "name,arg", fixed_shape_calls(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_every_memory_layout_gives_the_same_result(name, arg):
    f = getattr(mr, name)
    want = as_list(f(np.array(arg).tolist()))
    for label, a in layouts(np.asarray(arg, dtype=float)):
        assert as_list(f(a)) == want, label


@pytest.mark.parametrize(
    "name,arg", fixed_shape_calls(), ids=lambda v: v if isinstance(v, str) else ""
)
def test_views_raise_the_same_errors_as_lists(name, arg):
    f = getattr(mr, name)
    a = np.array(arg, dtype=float)
    bad = a.copy()
    bad.flat[-1] = np.nan
    for label, b in layouts(bad):
        with pytest.raises(ValueError) as e:
            f(b)
        assert "finite" in str(e.value) or "NaN" in str(e.value), (label, str(e.value))
    # A wrong shape as a strided view: the message of the general path, with the shape.
    wide = np.zeros(a.shape[:-1] + (a.shape[-1] + 1,))
    with pytest.raises(ValueError) as view_err:
        f(np.zeros(wide.shape + (2,))[..., 0])
    with pytest.raises(ValueError) as list_err:
        f(wide.tolist())
    assert str(view_err.value) == str(list_err.value)
    assert str(wide.shape) in str(view_err.value)


def test_view_of_a_non_rotation_is_rejected_like_its_copy():
    T = np.eye(4)
    T[:3, :3] *= 1.05  # DistanceToSO3 0.18: beyond the drop-in tolerance 0.05
    for f in (mr.RotInv, mr.MatrixLog3):
        with pytest.raises(ValueError) as a:
            f(T[:3, :3])
        with pytest.raises(ValueError) as b:
            f(T[:3, :3].copy())
        assert str(a.value) == str(b.value)


@pytest.mark.parametrize(
    "h",
    [
        0.2,
        -3,
        0,
        True,
        np.float64(0.2),
        np.int64(-3),
        np.array(0.5),
        np.float32(0.25),
        10**400 // 10**399,
    ],
)
def test_screw_to_axis_pitch_types(h):
    q, s = np.array([3.0, 0.0, 1.0]), np.array([0.0, 0.6, 0.8])
    hv = float(h)
    want = np.r_[s, np.cross(q, s) + hv * s]
    np.testing.assert_allclose(mr.ScrewToAxis(q, s, h), want, rtol=0, atol=1e-15)


def test_screw_to_axis_pitch_errors():
    q, s = [0.0, 0.0, 0.0], [0.0, 0.0, 1.0]
    with pytest.raises(ValueError, match="h: the pitch is NaN"):
        mr.ScrewToAxis(q, s, float("nan"))
    with pytest.raises(ValueError, match="h: the pitch is NaN"):
        mr.ScrewToAxis(q, s, np.float64("nan"))
    with pytest.raises(TypeError, match="h: expected a real scalar pitch, got int"):
        mr.ScrewToAxis(q, s, 10**400)
    with pytest.raises(TypeError, match="h: expected a real scalar pitch, got str"):
        mr.ScrewToAxis(q, s, "1")
    np.testing.assert_array_equal(mr.ScrewToAxis(q, s, float("inf")), [0, 0, 0, 0, 0, 1])
    np.testing.assert_array_equal(mr.ScrewToAxis(q, s, -np.inf), [0, 0, 0, 0, 0, -1])


def test_normalize_keeps_any_shape():
    for shape in [(3,), (6,), (2, 3), (4, 4), (1,)]:
        V = RNG.normal(size=shape)
        out = mr.Normalize(V)
        assert out.shape == shape and out.dtype == np.float64
        np.testing.assert_allclose(out, V / np.linalg.norm(V), rtol=1e-15)
        np.testing.assert_allclose(mr.Normalize(V.T), V.T / np.linalg.norm(V), rtol=1e-15)


def test_drop_ins_are_compiled_functions_whose_doctests_are_collected():
    names = [n for n in _rigid_body.__all__ if n != "NearZero"]
    for n in names:
        f = getattr(mr, n)
        assert type(f).__name__ == "builtin_function_or_method", n
        assert f.__name__ == n and f.__module__ == "mrkit.modern_robotics._rigid_body"
        assert "Examples\n--------\n>>> " in f.__doc__, n
    tests = doctest.DocTestFinder().find(_rigid_body)
    found = {t.name.rsplit(".", 1)[-1] for t in tests if t.examples}
    assert found == set(_rigid_body.__all__)
