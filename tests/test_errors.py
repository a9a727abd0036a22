"""mrkit's exception classes: each error kind is raised as its class, from Rust and from Python,
and every class is a subclass of the standard exception code written before them catches."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr
import mrkit.trajectory as tr
from _dyn_models import arm3_lists
from mrkit import _args, _core, control, errors, robots

CLASSES = [
    (mrkit.InvalidInputError, ValueError),
    (mrkit.InfeasibleError, ValueError),
    (mrkit.NumericalError, RuntimeError),
]


@pytest.mark.parametrize(("cls", "base"), CLASSES)
def test_one_class_each_exported_everywhere(cls: type, base: type) -> None:
    name = cls.__name__
    assert getattr(errors, name) is getattr(_core, name) is cls
    assert cls.__mro__[1] is base and cls.__module__ == "mrkit"
    e = pickle.loads(pickle.dumps(cls("theta: a message")))
    assert type(e) is cls and str(e) == "theta: a message"


def test_the_classes_are_distinct() -> None:
    assert not issubclass(mrkit.InfeasibleError, mrkit.InvalidInputError)
    assert not issubclass(mrkit.InvalidInputError, mrkit.InfeasibleError)
    assert not issubclass(np.linalg.LinAlgError, mrkit.InvalidInputError)


def test_invalid_input_from_every_core_variant() -> None:
    # MrError::Shape through a batch binding
    with pytest.raises(mrkit.InvalidInputError, match=r"^omega: expected \(\.\.\., 3\)"):
        mrkit.so3.exp([1.0, 2.0])
    # MrError::NonFinite (convert::array)
    with pytest.raises(mrkit.InvalidInputError, match="^R: contains NaN"):
        mrkit.so3.log(np.full((3, 3), np.nan))
    # MrError::NotInGroup
    with pytest.raises(mrkit.InvalidInputError, match="not an element of SO"):
        mrkit.so3.log(2.0 * np.eye(3))
    # MrError::Invalid from the core
    with pytest.raises(mrkit.InvalidInputError, match="tau_max"):
        tr.time_optimal(robots.ur5(), tr.JointPath.line(np.zeros(6), np.ones(6)), tau_max=-1.0)


def test_invalid_input_from_binding_checks_and_python() -> None:
    # a binding's own check (errors::value_error, formerly a direct ValueError)
    with pytest.raises(mrkit.InvalidInputError, match="^joint_limits"):
        mrkit.OpenChain.from_mr(np.eye(4), np.eye(6)[:, :1], joint_limits=[[1.0, -1.0]])
    # the Python layer's shared converter
    with pytest.raises(mrkit.InvalidInputError, match="^mass: expected a positive number"):
        _args.positive("mass", -1.0)
    with pytest.raises(mrkit.InvalidInputError, match="^Kp: gains must be non-negative"):
        control.JointPID(robots.ur5(), kp=[-1.0, 1, 1, 1, 1, 1])
    # wrong types stay TypeError
    with pytest.raises(TypeError):
        _args.real("mass", "1.0")


def test_infeasible_time_scalings() -> None:
    with pytest.raises(mrkit.InfeasibleError, match=r"^v_max, T: v T = 0\.5 ≤ 1"):
        tr.trapezoidal(v_max=0.1, T=5.0)
    with pytest.raises(mrkit.InfeasibleError, match="^v_max, a_max: the cruise velocity"):
        tr.trapezoidal(v_max=2.0, a_max=1.0)
    # time-optimal scaling: a pendulum whose torque cannot hold it horizontal at rest
    S = np.array([[0, 1, 0, 0, 0, 0]], dtype=float).T
    M = np.eye(4)
    M[0, 3] = 0.5
    G = np.diag([0, 0, 0, 1.0, 1.0, 1.0])
    pendulum = mrkit.OpenChain.from_mr(M, S, np.array([M, np.eye(4)]), np.array([G]))
    with pytest.raises(mrkit.InfeasibleError, match="^limits: infeasible"):
        tr.time_optimal(pendulum, tr.JointPath.line([0.0], [0.5]), tau_max=[3.0])
    # with enough torque the same problem is solved
    assert tr.time_optimal(pendulum, tr.JointPath.line([0.0], [0.5]), tau_max=[6.0]).total_time > 0


def test_no_steady_state_is_infeasible() -> None:
    unstable = control.ErrorDynamics([1.0, 0.0, -1.0], forcing=1.0)  # s^2 - 1
    with pytest.raises(mrkit.InfeasibleError, match="not asymptotically stable"):
        unstable.steady_state_error()
    assert control.ErrorDynamics([1.0, 2.0, 1.0], forcing=2.0).steady_state_error() == 2.0


def test_numerical_failures() -> None:
    ur5 = robots.ur5()
    with pytest.raises(mrkit.NumericalError, match="^simulation diverged at step 1 of 50"):
        ur5.simulate(np.zeros(6), np.zeros(6), np.full((50, 6), 1e300), 0.1)
    with pytest.raises(mrkit.NumericalError, match="simulation diverged"):
        mr.ForwardDynamicsTrajectory(
            np.zeros(6),
            np.zeros(6),
            np.full((20, 6), 1e150),
            [0, 0, -9.81],
            np.zeros((20, 6)),
            *ur5.to_mr()[2:],
            ur5.to_mr()[1],
            0.5,
            2,
        )


def test_singular_mass_matrix_stays_linalg_error() -> None:
    M, S, Mlist, Glist = arm3_lists()
    z = Glist.copy()
    z[2] = 0.0
    robot = mrkit.OpenChain.from_mr(M, S, Mlist, z)
    with pytest.raises(np.linalg.LinAlgError, match="singular") as info:
        robot.forward_dynamics(np.zeros(3), np.zeros(3), np.zeros(3))
    assert isinstance(info.value, ValueError)
