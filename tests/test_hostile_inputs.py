"""Hostile inputs to every chapter-3 function: each either works (finite float64 output) or
raises ValueError/TypeError; never a Rust panic (pyo3's PanicException is a BaseException, so it
would escape the ``except`` below and fail the test) and never a crash."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit.modern_robotics as mr
from mrkit import se3, so3, spatial

R0 = so3.exp([0.1, 0.2, 0.3])
T0 = se3.exp([0.1, 0.2, 0.3, 1, 2, 3])


def hostile(shape):
    """Bad or odd versions of an argument whose good shape is `shape`."""
    good = np.ones(shape)
    big = np.full(shape, 1e308)
    fortran = np.asfortranarray(np.arange(np.prod(shape), dtype=float).reshape(shape))
    strided = np.ones(shape + (2,))[..., 0]
    return [
        [],
        np.empty((0,) + shape),
        np.empty((0,)),
        np.array(1.0),
        1.0,
        None,
        "abc",
        np.array(["1.5"] * int(np.prod(shape))).reshape(shape),
        np.full(shape, "x", dtype=object),
        good.astype(complex) * 1j,
        np.complex128(1 + 1j),
        good.astype(np.float32),
        good.astype(int),
        good.astype(bool),
        good.astype(object),
        big,
        -big,
        np.full(shape, 5e-324),
        np.full(shape, np.nan),
        np.full(shape, np.inf),
        fortran,
        strided,
        good.T,
        good.tolist(),
        [good.tolist(), good.tolist()],
        [[1, 2], [3]],
        {"a": 1},
        np.ones(shape + (1,)),
        np.ones((2,) + shape)[:, None],
    ]


def check(f, *args):
    try:
        out = f(*args)
    except (ValueError, TypeError):
        return
    for o in out if isinstance(out, tuple) else (out,):
        if isinstance(o, np.ndarray):
            assert o.dtype in (np.float64, np.bool_)
        elif not isinstance(o, (float, bool)):
            raise AssertionError(f"unexpected output type {type(o)}")


ONE_ARG = [
    (so3.hat, (3,)),
    (so3.vee, (3, 3)),
    (so3.exp, (3,)),
    (so3.log, (3, 3)),
    (so3.inverse, (3, 3)),
    (so3.project, (3, 3)),
    (so3.distance, (3, 3)),
    (so3.is_member, (3, 3)),
    (so3.axis_angle, (3,)),
    (se3.hat, (6,)),
    (se3.vee, (4, 4)),
    (se3.exp, (6,)),
    (se3.log, (4, 4)),
    (se3.inverse, (4, 4)),
    (se3.adjoint, (4, 4)),
    (se3.ad, (6,)),
    (se3.to_rp, (4, 4)),
    (se3.project, (4, 4)),
    (se3.distance, (4, 4)),
    (se3.is_member, (4, 4)),
    (se3.axis_angle, (6,)),
    (spatial.screw_parameters, (6,)),
    (mr.Normalize, (3,)),
    (mr.RotInv, (3, 3)),
    (mr.VecToso3, (3,)),
    (mr.so3ToVec, (3, 3)),
    (mr.AxisAng3, (3,)),
    (mr.MatrixExp3, (3, 3)),
    (mr.MatrixLog3, (3, 3)),
    (mr.TransToRp, (4, 4)),
    (mr.TransInv, (4, 4)),
    (mr.VecTose3, (6,)),
    (mr.se3ToVec, (4, 4)),
    (mr.Adjoint, (4, 4)),
    (mr.AxisAng6, (6,)),
    (mr.MatrixExp6, (4, 4)),
    (mr.MatrixLog6, (4, 4)),
    (mr.ProjectToSO3, (3, 3)),
    (mr.ProjectToSE3, (4, 4)),
    (mr.DistanceToSO3, (3, 3)),
    (mr.DistanceToSE3, (4, 4)),
    (mr.TestIfSO3, (3, 3)),
    (mr.TestIfSE3, (4, 4)),
    (mr.ad, (6,)),
]


@pytest.mark.parametrize(
    "f,shape", ONE_ARG, ids=[f"{f.__module__}.{f.__name__}" for f, _ in ONE_ARG]
)
def test_one_argument_functions(f, shape):
    for x in hostile(shape):
        check(f, x)


TWO_ARG = [
    (se3.bracket, (6,), np.ones(6), True),
    (se3.from_rp, (3, 3), np.zeros(3), True),
    (spatial.twist_change_frame, (4, 4), np.ones(6), True),
    (spatial.wrench_change_frame, (4, 4), np.ones(6), True),
    (spatial.power, (6,), np.ones(6), True),
    (mr.RpToTrans, (3, 3), np.zeros(3), True),
]


@pytest.mark.parametrize("f,shape,other,first", TWO_ARG, ids=[f.__name__ for f, *_ in TWO_ARG])
def test_two_argument_functions(f, shape, other, first):
    good_first = {(3, 3): R0, (4, 4): T0, (6,): np.ones(6)}[shape]
    for x in hostile(shape):
        check(f, x, other)
    for y in hostile(other.shape):
        check(f, good_first, y)


def test_screw_functions():
    for x in hostile((3,)):
        check(spatial.screw_axis, x, [0, 0, 1.0], 1.0)
        check(spatial.screw_axis, [0, 0, 0], x, 1.0)
        check(mr.ScrewToAxis, x, [0, 0, 1.0], 1.0)
        check(mr.ScrewToAxis, [0, 0, 0], x, 1.0)
    for h in [None, "a", 1j, np.nan, [1, 2], np.array([1.0]), np.array(2.0), np.inf, 1e308, True]:
        check(spatial.screw_axis, [0, 0, 0], [0, 0, 1.0], h)
        check(mr.ScrewToAxis, [0, 0, 0], [0, 0, 1.0], h)


def test_non_contiguous_and_transposed_inputs_give_the_same_answer():
    rng = np.random.default_rng(0)
    Rs = so3.exp(rng.normal(size=(6, 3)))
    Rt = np.transpose(np.transpose(Rs, (0, 2, 1)).copy(), (0, 2, 1))  # same values, F-ordered
    assert not Rt.flags.c_contiguous
    assert np.array_equal(so3.log(Rt), so3.log(Rs))
    assert np.array_equal(so3.log(Rs[::2]), so3.log(Rs[::2].copy()))
    assert np.array_equal(mr.MatrixLog3(np.asfortranarray(Rs[0])), mr.MatrixLog3(Rs[0]))
    W = rng.normal(size=(3, 5))
    assert np.array_equal(so3.exp(W.T), so3.exp(W.T.copy()))


def test_error_messages_name_argument_and_shape():
    with pytest.raises(ValueError, match=r"^R: expected a \(3, 3\) rotation matrix, got \(4, 4\)$"):
        mr.RotInv(np.eye(4))
    with pytest.raises(ValueError, match=r"^omg: expected a 3-vector \(3,\), got \(6,\)$"):
        mr.VecToso3(np.ones(6))
    with pytest.raises(ValueError, match=r"^T: contains NaN or infinite entries$"):
        mr.TransInv(np.full((4, 4), np.nan))
    with pytest.raises(TypeError, match=r"^V: expected an array of real numbers"):
        mr.VecTose3(np.ones(6) * 1j)
    with pytest.raises(TypeError, match=r"^omega: expected an array of real numbers"):
        so3.exp(["a", "b", "c"])
    with pytest.raises(ValueError, match=r"^omega: expected \(\.\.\., 3\) vectors, got a scalar"):
        so3.exp(np.array(1.0))


def test_huge_values_stay_finite():
    R = so3.exp([1e300, -1e300, 1e299])
    assert np.isfinite(R).all() and so3.is_member(R)
    T = se3.exp([1e200, 0, 0, 1e300, 1e300, 0])
    assert np.isfinite(T).all()
    assert np.isfinite(mr.MatrixExp3(mr.VecToso3([1e300, 2e300, 0]))).all()
    np.testing.assert_allclose(mr.Normalize([1e308, 1e308]), [2**-0.5, 2**-0.5])
