"""Counts, flags and names reach the compiled bindings through converters that name the argument.

Before issue 14, PyO3's extraction raised ``OverflowError: can't convert negative int to
unsigned`` for ``substeps=-3``, ``OverflowError: int too big to convert`` for 2**70, and for
``method=3`` a ``TypeError`` whose message did not say which argument was wrong. Each case below
asserts the exception type and the message, and that valid spellings (NumPy integers, integral
floats) give the same result as a plain int.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import mrkit._core as core
import mrkit.modern_robotics as mr
from mrkit import robots

UR5 = robots.ur5()
TH = np.array([0.3, -0.8, 1.1, 0.4, -0.2, 0.7])
M, S, ML, GL = UR5.to_mr()


def sim(**kw: Any) -> Any:
    return core.OpenChain.simulate(UR5, np.zeros(6), np.zeros(6), np.ones((3, 6)), 0.01, **kw)


def fdt(int_res: Any) -> Any:
    return mr.ForwardDynamicsTrajectory(
        np.zeros(6),
        np.zeros(6),
        np.ones((3, 6)),
        [0, 0, -9.81],
        np.zeros((3, 6)),
        ML,
        GL,
        S,
        0.01,
        int_res,
    )


def sim_control(int_res: Any) -> Any:
    traj = np.stack([TH] * 3)
    return mr.SimulateControl(
        np.zeros(6),
        np.zeros(6),
        [0, 0, -9.81],
        np.zeros((3, 6)),
        ML,
        GL,
        S,
        traj,
        traj * 0,
        traj * 0,
        [0, 0, -9.81],
        ML,
        GL,
        1.0,
        0.1,
        1.0,
        0.01,
        int_res,
    )


COUNTS: list[tuple[str, Callable[[Any], Any], int]] = [
    ("substeps", lambda k: sim(substeps=k), 1),
    ("intRes", fdt, 1),
    ("intRes", sim_control, 1),
    ("max_iterations", lambda k: UR5.ik(UR5.fk(TH), theta0=TH, max_iterations=k), 0),
    ("max_restarts", lambda k: UR5.ik(UR5.fk(TH), theta0=TH, max_restarts=k), 0),
    (
        "max_iterations_per_start",
        lambda k: UR5.ik(UR5.fk(TH), theta0=TH, max_iterations_per_start=k),
        1,
    ),
    ("seed", lambda k: UR5.ik(UR5.fk(TH), seed=k), 0),
    (
        "order",
        lambda k: core.PiecewisePolynomial(np.array([0.0, 1.0]), np.ones((1, 1, 2))).evaluate(
            0.5, k
        ),
        0,
    ),
]


@pytest.mark.parametrize("name,call,lo", COUNTS, ids=[f"{c[0]}-{i}" for i, c in enumerate(COUNTS)])
def test_bad_counts_are_value_errors_naming_the_argument(
    name: str, call: Callable[[Any], Any], lo: int
) -> None:
    want = "a non-negative integer" if lo == 0 else f"an integer >= {lo}"
    for bad in (-3, lo - 1, 2**70, -(2**70), float("inf"), float("nan"), 2.5, True):
        if bad == lo - 1 and lo == 0:
            continue
        with pytest.raises(ValueError, match=rf"^{name}: expected {want}, got "):
            call(bad)
    # None means the default where the argument has one (substeps, order).
    for bad in ("3", [3]) if name in ("substeps", "order") else (None, "3", [3]):
        with pytest.raises(TypeError, match=rf"^{name}: expected {want}, got "):
            call(bad)


@pytest.mark.parametrize("name,call,lo", COUNTS, ids=[f"{c[0]}-{i}" for i, c in enumerate(COUNTS)])
def test_integer_spellings_of_a_count_agree(name: str, call: Callable[[Any], Any], lo: int) -> None:
    k = 2 if name != "order" else 1
    plain = call(k)
    for other in (np.int64(k), np.uint8(k), float(k), np.float64(k)):
        got = call(other)
        if isinstance(plain, tuple):
            for a, b in zip(plain, got):
                np.testing.assert_array_equal(a, b)
        elif isinstance(plain, np.ndarray):
            np.testing.assert_array_equal(plain, got)
        else:
            np.testing.assert_array_equal(plain.theta, got.theta)


def test_counts_too_large_for_the_work_are_refused_before_running() -> None:
    with pytest.raises(ValueError, match=r"^intRes: 2 steps of 1000000000000 sub-steps each"):
        fdt(10**12)
    with pytest.raises(ValueError, match=r"^substeps: .* exceed the limit of 1000000000$"):
        sim(substeps=2**62)
    with pytest.raises(ValueError, match=r"^order: at most 8, got 9$"):
        core.PiecewisePolynomial(np.array([0.0, 1.0]), np.ones((1, 1, 2))).evaluate(0.5, 9)


def test_dropin_N_inf_and_nan_are_value_errors() -> None:
    for bad in (float("inf"), float("nan"), -float("inf")):
        with pytest.raises(ValueError, match=r"^N: expected an integer number of points >= 2"):
            mr.JointTrajectory(np.zeros(3), np.ones(3), 1.0, bad, 3)


@pytest.mark.parametrize(
    "call,name,want",
    [
        (lambda v: sim(method=v), "method", "a string"),
        (
            lambda v: core.simulate_joint_control(
                UR5,
                UR5,
                v,
                1.0,
                0.0,
                1.0,
                TH,
                TH,
                np.stack([TH] * 2),
                np.zeros((2, 6)),
                np.zeros((2, 6)),
                0.01,
                [0, 0, -9.81],
                [0, 0, -9.81],
            ),
            "controller",
            "a string",
        ),
        (
            lambda v: core.simulate_joint_velocity(
                1.0, 0.0, TH, TH, np.stack([TH] * 2), np.zeros((2, 6)), 0.01, v
            ),
            "feedforward",
            "True or False",
        ),
        (lambda v: UR5.ik(UR5.fk(TH), position_only=v), "position_only", "True or False"),
        (lambda v: UR5.ik(UR5.fk(TH), respect_limits=v), "respect_limits", "True or False"),
    ],
)
def test_wrong_types_of_flags_and_names_are_type_errors_naming_the_argument(
    call: Callable[[Any], Any], name: str, want: str
) -> None:
    # None means the default where the argument has one (method, feedforward).
    for bad in (3, 1.5, [True]) if name in ("method", "feedforward") else (None, 3, 1.5, [True]):
        with pytest.raises(TypeError, match=rf"^{name}: expected {want}, got "):
            call(bad)


def test_numpy_booleans_are_flags() -> None:
    a = UR5.ik(UR5.fk(TH), theta0=TH, respect_limits=np.bool_(False))
    b = UR5.ik(UR5.fk(TH), theta0=TH, respect_limits=False)
    np.testing.assert_array_equal(a.theta, b.theta)
