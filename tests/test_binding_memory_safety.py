"""Every array layout NumPy can hand a binding gives the result of the same values as a plain array.

The bindings read float64 arrays in place when they are C-contiguous and aligned, and copy every
other layout through its byte strides (``convert::copy_strided``). These tests feed each binding
family the same numbers as a misaligned view (``np.frombuffer(b, offset=1)``), big-endian
(``>f8``), reversed (negative strides), Fortran-ordered, a field of a structured array (a stride of
12 bytes, not a multiple of 8) and a zero-stride broadcast, and compare with the plain array:
before issue 14, misaligned inputs of ``JointTrajectory`` were skipped and its uninitialised output
returned (values like 4.6e-310), and strides that are not a multiple of 8 read the wrong elements.
0-size batches give 0-size results of the right shape.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr
from mrkit import robots, se3, so3, spatial


def misaligned(a: np.ndarray) -> np.ndarray:
    """The same values in a C-contiguous float64 view one byte into a buffer (not aligned)."""
    a = np.ascontiguousarray(a, dtype=float)
    v = np.frombuffer(b"x" + a.tobytes(), offset=1).reshape(a.shape)
    assert (not v.flags.aligned or a.size == 0) and v.flags.c_contiguous
    return v


def big_endian(a: np.ndarray) -> np.ndarray:
    return np.asarray(a, dtype=">f8")


def reversed_strides(a: np.ndarray) -> np.ndarray:
    """The same values seen through negative strides on every axis."""
    a = np.asarray(a, dtype=float)
    flip = tuple(slice(None, None, -1) for _ in range(a.ndim))
    v = np.ascontiguousarray(a[flip])[flip]
    assert all(s < 0 for s in v.strides) or a.size <= 1
    return v


def fortran(a: np.ndarray) -> np.ndarray:
    return np.asfortranarray(a, dtype=float)


def struct_field(a: np.ndarray) -> np.ndarray:
    """A field of a structured array: float64 elements 12 bytes apart (misaligned, too)."""
    a = np.asarray(a, dtype=float)
    s = np.zeros(a.shape, dtype=[("x", "<f8"), ("pad", "<f4")])
    s["x"] = a
    v = s["x"]
    assert a.ndim == 0 or a.size == 0 or v.strides[-1] == 12
    return v


def misaligned_reversed(a: np.ndarray) -> np.ndarray:
    """Misaligned and with negative strides."""
    return reversed_strides(misaligned(a)) if np.ndim(a) else misaligned(a)


LAYOUTS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "misaligned": misaligned,
    "big_endian": big_endian,
    "reversed": reversed_strides,
    "fortran": fortran,
    "struct_field": struct_field,
    "misaligned_reversed": misaligned_reversed,
}

UR5 = robots.ur5()
TH = np.array([0.3, -0.8, 1.1, 0.4, -0.2, 0.7])
DTH = np.array([0.1, 0.2, -0.3, 0.4, -0.5, 0.6])
TAU = np.array([1.0, -2.0, 0.5, 0.1, 0.0, -0.3])
T0 = se3.exp([0.3, -0.5, 0.9, 0.4, -1.2, 2.5])
T1 = se3.exp([-0.2, 0.4, 0.1, 1.0, 0.3, -0.7])
V6 = np.array([0.3, -0.5, 0.9, 1.5, -2.0, 0.25])


def _mr_ur5() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The UR5 as the drop-in's raw lists: M, Slist (6, n), Mlist, Glist."""
    M, S, Ml, Gl = UR5.to_mr()
    assert Ml is not None and Gl is not None
    return M, S, Ml, Gl


# Each case: a name, the function of its array arguments, and those arguments. Every argument is
# replaced by each layout in turn (one at a time, and all at once).
def cases() -> list[tuple[str, Callable[..., Any], tuple[np.ndarray, ...]]]:
    M, S, Ml, Gl = _mr_ur5()
    B = mr.Adjoint(mr.TransInv(M)) @ S
    batch_th = np.stack([TH, TH * 0.5, -TH])
    return [
        ("so3.exp", so3.exp, (np.array([[0.3, -0.5, 0.9], [1.0, 2.0, 3.0]]),)),
        ("so3.log", so3.log, (so3.exp([0.3, -0.5, 0.9]),)),
        (
            "so3.project",
            so3.project,
            (np.array([[1.0, 0.2, 0.1], [0.0, 0.9, 0.3], [0.2, 0.0, 1.1]]),),
        ),
        ("se3.exp", se3.exp, (np.stack([V6, -V6]),)),
        ("se3.log", se3.log, (T0,)),
        ("se3.inverse", se3.inverse, (np.stack([T0, T1]),)),
        ("se3.distance", se3.distance, (T0 * 1.01,)),
        ("spatial.twist_change_frame", spatial.twist_change_frame, (T0, V6)),
        ("spatial.wrench_change_frame", spatial.wrench_change_frame, (T0, V6)),
        ("chain.fk", UR5.fk, (batch_th,)),
        ("chain.jacobian", UR5.jacobian, (TH,)),
        ("chain.rnea", UR5.rnea, (batch_th, batch_th * 0.3, batch_th * -0.2)),
        ("chain.mass_matrix", UR5.mass_matrix, (TH,)),
        ("chain.forward_dynamics", UR5.forward_dynamics, (TH, DTH, TAU)),
        (
            "chain.simulate",
            lambda a, b, c: UR5.simulate(a, b, c, 0.01),
            (TH, DTH, np.stack([TAU] * 4)),
        ),
        ("mr.MatrixExp6", mr.MatrixExp6, (mr.VecTose3(V6),)),
        ("mr.TransInv", mr.TransInv, (T0,)),
        ("mr.Adjoint", mr.Adjoint, (T0,)),
        ("mr.ProjectToSO3", mr.ProjectToSO3, (T0[:3, :3] * 1.1,)),
        ("mr.FKinSpace", mr.FKinSpace, (M, S, TH)),
        ("mr.JacobianBody", mr.JacobianBody, (B, TH)),
        (
            "mr.IKinSpace",
            lambda s, m, t, th: mr.IKinSpace(s, m, t, th, 1e-9, 1e-9),
            (S, M, UR5.fk(TH), TH + 0.05),
        ),
        (
            "mr.InverseDynamics",
            lambda a, b, c: mr.InverseDynamics(a, b, c, [0, 0, -9.81], np.zeros(6), Ml, Gl, S),
            (TH, DTH, TAU),
        ),
        ("mr.MassMatrix", lambda a: mr.MassMatrix(a, Ml, Gl, S), (TH,)),
        ("mr.JointTrajectory", lambda a, b: mr.JointTrajectory(a, b, 2.0, 5, 3), (TH, -TH)),
        ("mr.ScrewTrajectory", lambda a, b: mr.ScrewTrajectory(a, b, 2.0, 4, 5), (T0, T1)),
        ("mr.CartesianTrajectory", lambda a, b: mr.CartesianTrajectory(a, b, 2.0, 4, 3), (T0, T1)),
        (
            "mr.QuinticTimeScaling",
            lambda t: mr.QuinticTimeScaling(2.0, t),
            (np.array([0.0, 0.3, 1.7]),),
        ),
        (
            "mr.ComputedTorque",
            lambda a, b, e, td, dtd, ddtd: mr.ComputedTorque(
                a, b, e, [0, 0, -9.81], Ml, Gl, S, td, dtd, ddtd, 1.3, 0.2, 1.1
            ),
            (TH, DTH, TH * 0.1, -TH, DTH * 0.5, TAU),
        ),
    ]


CASES = cases()


def _same(a: Any, b: Any) -> None:
    if isinstance(a, (tuple, list)):
        assert type(a) is type(b) and len(a) == len(b)
        for x, y in zip(a, b):
            _same(x, y)
    elif isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _same(a[k], b[k])
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape and a.dtype == b.dtype
        np.testing.assert_array_equal(a, b)
    elif hasattr(a, "__dataclass_fields__"):
        _same(vars(a), vars(b))
    else:
        assert a == b


@pytest.mark.parametrize("layout", list(LAYOUTS))
@pytest.mark.parametrize("name,fn,args", CASES, ids=[c[0] for c in CASES])
def test_every_layout_gives_the_plain_result(
    name: str, fn: Callable[..., Any], args: tuple[np.ndarray, ...], layout: str
) -> None:
    plain = fn(*[np.ascontiguousarray(a, dtype=float) for a in args])
    f = LAYOUTS[layout]
    for k in range(len(args)):
        odd = list(args)
        odd[k] = f(args[k])
        np.testing.assert_array_equal(np.asarray(odd[k], dtype=float), args[k])
        _same(plain, fn(*odd))
    _same(plain, fn(*[f(a) for a in args]))


def test_joint_trajectory_misaligned_regression() -> None:
    """The issue-14 call: the misaligned end used to be skipped and garbage returned."""
    bad = np.frombuffer(b"x" + np.ones(3).tobytes(), offset=1)
    want = mr.JointTrajectory(np.zeros(3), np.ones(3), 1.0, 3, 3)
    np.testing.assert_array_equal(mr.JointTrajectory(np.zeros(3), bad, 1.0, 3, 3), want)
    np.testing.assert_array_equal(mr.JointTrajectory(bad, np.zeros(3), 1.0, 3, 3), want[::-1])
    np.testing.assert_array_equal(want, [[0, 0, 0], [0.5, 0.5, 0.5], [1, 1, 1]])


def test_zero_stride_broadcast_inputs() -> None:
    th = np.broadcast_to(TH, (5, 6))
    assert th.strides[0] == 0
    np.testing.assert_array_equal(UR5.fk(th), UR5.fk(np.ascontiguousarray(th)))
    v = np.broadcast_to(misaligned(V6), (4, 6))
    np.testing.assert_array_equal(se3.exp(v), se3.exp(np.ascontiguousarray(v)))


@pytest.mark.parametrize("layout", ["plain", *LAYOUTS])
def test_zero_size_batches(layout: str) -> None:
    f = LAYOUTS.get(layout, lambda a: a)
    assert so3.exp(f(np.zeros((0, 3)))).shape == (0, 3, 3)
    assert se3.exp(f(np.zeros((0, 6)))).shape == (0, 4, 4)
    assert se3.inverse(f(np.zeros((2, 0, 4, 4)))).shape == (2, 0, 4, 4)
    assert UR5.fk(f(np.zeros((0, 6)))).shape == (0, 4, 4)
    assert UR5.rnea(f(np.zeros((0, 6))), f(np.zeros((0, 6))), f(np.zeros((0, 6)))).shape == (0, 6)
    assert mr.JointTrajectory(f(np.zeros(0)), f(np.zeros(0)), 1.0, 4, 3).shape == (4, 0)


def test_inputs_are_never_written() -> None:
    args = [misaligned(TH), reversed_strides(DTH), struct_field(TAU)]
    before = [a.copy() for a in args]
    UR5.rnea(*args)
    UR5.forward_dynamics(*args)
    mr.JointTrajectory(args[0], args[2], 1.0, 7, 5)
    for a, b in zip(args, before):
        np.testing.assert_array_equal(a, b)


def test_joint_limits_read_through_any_layout() -> None:
    """Limits may hold inf; they go through the same strided reader (no NaN allowed)."""
    M, S, Ml, Gl = _mr_ur5()
    lim = np.stack([-np.full(6, np.inf), np.linspace(1.0, 3.0, 6)], axis=1)
    plain = mrkit.OpenChain.from_mr(M, S, Ml, Gl, joint_limits=lim)
    for f in LAYOUTS.values():
        odd = mrkit.OpenChain.from_mr(M, S, Ml, Gl, joint_limits=f(lim))
        np.testing.assert_array_equal(plain.joint_limits, odd.joint_limits)
    with pytest.raises(ValueError, match="contains NaN"):
        mrkit.OpenChain.from_mr(M, S, Ml, Gl, joint_limits=misaligned(np.full((6, 2), np.nan)))
