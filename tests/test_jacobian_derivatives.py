"""dJ/dt and the kinematic Hessian dJ/dtheta (issue 20) against central finite differences of
mrkit's Jacobians, on random chains (revolute and prismatic) and the UR5."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import chain, random_lists, ur5_lists

CASES = [("ur5", ur5_lists())] + [
    (f"random{k}_n{1 + k % 7}", random_lists(np.random.default_rng(3000 + k), 1 + k % 7))
    for k in range(14)
]
FRAMES = {"space": "jacobian_space", "body": "jacobian_body"}


def close(a, b, tol=1e-7):
    np.testing.assert_allclose(a, b, rtol=tol, atol=tol * max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("frame", FRAMES)
@pytest.mark.parametrize("lists", [c[1] for c in CASES], ids=[c[0] for c in CASES])
def test_against_finite_differences(lists, frame):
    robot = chain(lists)
    jac = getattr(robot, FRAMES[frame])
    n = robot.dof
    rng = np.random.default_rng(5 + n)
    q, v = rng.uniform(-2, 2, (2, n))
    h = 1e-6
    close(robot.jacobian_dot(q, v, frame=frame), (jac(q + h * v) - jac(q - h * v)) / (2 * h))
    H = robot.kinematic_hessian(q, frame=frame)
    assert H.shape == (n, 6, n)
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        close(H[j], (jac(q + e) - jac(q - e)) / (2 * h))
    # dJ/dt = sum_j dJ/dtheta_j dtheta_j
    close(robot.jacobian_dot(q, v, frame=frame), np.einsum("jri,j->ri", H, v), 1e-12)


def test_batched_and_default_frame():
    robot = mrkit.robots.ur5()
    rng = np.random.default_rng(1)
    Q, V = rng.uniform(-2, 2, (2, 3, 4, 6))
    Jd = robot.jacobian_dot(Q, V)
    H = robot.kinematic_hessian(Q, frame="body")
    assert Jd.shape == (3, 4, 6, 6) and H.shape == (3, 4, 6, 6, 6)
    np.testing.assert_array_equal(Jd[2, 1], robot.jacobian_dot(Q[2, 1], V[2, 1], frame="space"))
    np.testing.assert_array_equal(H[0, 3], robot.kinematic_hessian(Q[0, 3], frame="body"))


@pytest.mark.parametrize(
    "call, name",
    [
        (lambda r: r.jacobian_dot(np.zeros(5), np.zeros(6)), "theta"),
        (lambda r: r.jacobian_dot(np.zeros(6), np.full(6, np.nan)), "dtheta"),
        (lambda r: r.jacobian_dot(np.zeros(6), np.zeros(6), frame="world"), "frame"),
        (lambda r: r.kinematic_hessian(np.array([0, 0, np.inf, 0, 0, 0.0])), "theta"),
        (lambda r: r.kinematic_hessian(np.zeros((2, 7))), "theta"),
    ],
)
def test_bad_input(call, name):
    with pytest.raises(ValueError, match=name):
        call(mrkit.robots.ur5())
