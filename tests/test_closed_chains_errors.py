"""The closed chains' argument errors are mrkit.InvalidInputError (a ValueError) and their
message starts with the name of the user's argument, whether the compiled bindings
(crates/mrkit-py/src/closed_chains.rs, through errors.rs) or the Python layer refuse it."""

import re

import numpy as np
import pytest

import mrkit
from mrkit.closed_chains import Delta, FourBar, LoopChain, StewartGough, ThreeRPR, ThreeRRR

BASE = np.array([[0, 0], [4, 0], [1, 3.5]], float)
PLAT = np.array([[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]], float)


def far_pose():
    T = np.eye(4)
    T[0, 3] = 1e300
    return T


def three_rrr():
    return ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])


def delta():
    return Delta(0.2, 0.05, 0.3, 0.8)


sg = StewartGough.symmetric(1.0, 0.6)
grid = np.linspace(0.0, 1.0, 5)

CASES = {
    # refused by the compiled bindings
    "StewartGough.ik shape": (lambda: sg.ik(np.eye(3)), "T"),
    "StewartGough.fk NaN": (lambda: sg.fk([np.nan] * 6), "lengths"),
    "StewartGough.singularity overflow": (lambda: sg.singularity(far_pose()), "T"),
    "StewartGough.singularity tol": (lambda: sg.singularity(np.eye(4), tol=2.0), "tol"),
    "FourBar length": (lambda: FourBar(-4.0, 1.0, 3.5, 3.0), "ground"),
    "ThreeRPR base shape": (lambda: ThreeRPR(BASE[:2], PLAT), "base_points"),
    "ThreeRPR too long": (lambda: ThreeRPR(BASE, PLAT).fk_all([1e200] * 3), "lengths"),
    "ThreeRRR branches": (lambda: three_rrr().ik([1.5, 1.5, 0.0], branches=(0, 2, 0)), "branches"),
    "Delta length": (lambda: Delta(-0.2, 0.05, 0.3, 0.8), "base_radius"),
    "Delta elbow": (lambda: delta().ik([0.05, 0.0, -0.6], elbow="up"), "elbow"),
    "LoopChain screw axes": (lambda: LoopChain([[0, 0, 1, 0, 0]], [[0]], [0]), "screw_axes"),
    # refused by the Python layer
    "StewartGough.fk max_iterations": (
        lambda: sg.fk(np.ones(6), max_iterations=-1),
        "max_iterations",
    ),
    "StewartGough.fk_solutions starts": (lambda: sg.fk_solutions(np.ones(6), starts=0), "starts"),
    "StewartGough.fk_solutions seed": (lambda: sg.fk_solutions(np.ones(6), seed=-1), "seed"),
    "StewartGough.jacobian frame": (lambda: sg.jacobian(np.eye(4), frame="world"), "frame"),
    "FourBar.jacobian branch": (
        lambda: FourBar(4.0, 1.0, 3.5, 3.0).jacobian(0.7, branch=2),
        "branch",
    ),
    "FourBar.singularity_curves n": (
        lambda: FourBar(4.0, 1.0, 3.5, 3.0).singularity_curves(n=2),
        "n",
    ),
    "ThreeRPR.workspace leg_range": (
        lambda: ThreeRPR(BASE, PLAT).workspace(0.0, grid, grid, leg_range=(2.0, 1.0)),
        "leg_range",
    ),
    "ThreeRPR.singularity_curves phi": (
        lambda: ThreeRPR(BASE, PLAT).singularity_curves(np.nan, grid, grid),
        "phi",
    ),
    "ThreeRPR.singularity_curves x": (
        lambda: ThreeRPR(BASE, PLAT).singularity_curves(0.0, grid[::-1], grid),
        "x",
    ),
    "ThreeRRR.ik unreachable": (lambda: three_rrr().ik([100.0, 100.0, 0.0]), "pose"),
    "Delta.ik unreachable": (lambda: delta().ik([0.0, 0.0, -10.0]), "p"),
    "Delta.workspace theta_range": (
        lambda: delta().workspace(-0.6, grid, grid, theta_range=(1.0, 0.0)),
        "theta_range",
    ),
    "LoopChain.solve_passive max_iterations": (
        lambda: LoopChain([[0, 0, 1, 0, 0, 0], [0, 0, 1, 1, 0, 0]], [[0, 1]], [0]).solve_passive(
            [0.1, 0.2], max_iterations=-1
        ),
        "max_iterations",
    ),
}


@pytest.mark.parametrize("call, arg", CASES.values(), ids=CASES.keys())
def test_errors_are_invalid_input_naming_the_argument(call, arg):
    with pytest.raises(mrkit.InvalidInputError, match=f"^{re.escape(arg)}: ") as e:
        call()
    assert isinstance(e.value, ValueError)
