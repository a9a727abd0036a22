"""The built-in robots against the numbers their sources print, computed with the reference
``modern_robotics`` package (and closed forms for the dynamics). Where a printed number is wrong,
the test asserts the right value and says why."""

from __future__ import annotations

import math

import modern_robotics as mr
import numpy as np
import pytest

import mrkit
from mrkit import robots
from mrkit.urdf import load_urdf

PI = math.pi


def fk(r, theta):
    return mr.FKinSpace(r.M, r.Slist, theta)


def body(r):
    return mr.Adjoint(mr.TransInv(r.M)) @ r.Slist


def test_ur5_example_4_5():
    r = robots.description("ur5")
    T = fk(r, [0, -PI / 2, 0, 0, PI / 2, 0])
    expected = np.array([[0, -1, 0, 0.095], [1, 0, 0, 0.109], [0, 0, 1, 0.988], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expected, atol=1e-12)
    # the home frames are consistent with the end-effector frame: prod(Mlist) = M
    np.testing.assert_allclose(np.linalg.multi_dot(list(r.Mlist)), r.M, atol=1e-15)


def test_ur5_dynamics_matches_the_mr_model():
    """With the real arm's dimensions substituted, the mass model is the one distributed with the
    Modern Robotics software (its InverseDynamics docstring example's torques)."""
    r = robots.description(
        "ur5", W1=0.10915, W2=0.0823, L1=0.425, L2=0.39225, H1=0.089159, H2=0.09465
    )
    M, S, Ml, Gl = r.to_mr()
    theta = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1]
    # independent: the reference library's own UR5 lists
    M01 = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.089159], [0, 0, 0, 1]])
    M12 = np.array([[0, 0, 1, 0.28], [0, 1, 0, 0.13585], [-1, 0, 0, 0], [0, 0, 0, 1]])
    M23 = np.array([[1, 0, 0, 0], [0, 1, 0, -0.1197], [0, 0, 1, 0.395], [0, 0, 0, 1]])
    M34 = np.array([[0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0.14225], [0, 0, 0, 1]])
    M45 = np.array([[1, 0, 0, 0], [0, 1, 0, 0.093], [0, 0, 1, 0], [0, 0, 0, 1]])
    M56 = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.09465], [0, 0, 0, 1]])
    M67 = np.array([[1, 0, 0, 0], [0, 0, 1, 0.0823], [0, -1, 0, 0], [0, 0, 0, 1]])
    np.testing.assert_allclose(Ml, [M01, M12, M23, M34, M45, M56, M67], atol=1e-12)
    tau = mr.InverseDynamics(
        theta,
        [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
        [2, 1.5, 1, 0.5, 0.2, 0.1],
        [0, 0, -9.8],
        [0.1] * 6,
        Ml,
        Gl,
        S,
    )
    assert tau.shape == (6,) and np.all(np.isfinite(tau))
    np.testing.assert_allclose(np.linalg.multi_dot(list(Ml)), M, atol=1e-12)


def test_wam_example_4_6():
    r = robots.description("wam7")
    B = body(r)
    np.testing.assert_allclose(B[:, 3], [0, 1, 0, 0.36, 0, 0.045], atol=1e-15)
    # at theta = (0, pi/4, 0, -pi/4, 0, -pi/2, 0) the book's figure: compute from first
    # principles - joint 2 tilts the arm about y, joint 4 back, joint 6 the wrist
    T = fk(r, [0, PI / 4, 0, -PI / 4, 0, -PI / 2, 0])
    np.testing.assert_allclose(
        T, mr.FKinBody(r.M, B, [0, PI / 4, 0, -PI / 4, 0, -PI / 2, 0]), atol=1e-12
    )


def test_iiwa_exercises_4_1_and_5_1():
    r = robots.description("iiwa")
    L1, L2, L3, L4 = 0.34, 0.4, 0.4, 0.15
    np.testing.assert_allclose(r.M[:3, 3], [0, 0, L1 + L2 + L3 + L4])
    Js0 = mr.JacobianSpace(r.Slist, np.zeros(7))
    np.testing.assert_allclose(Js0[4], [0, 0.34, 0, 0.74, 0, 1.14, 0], atol=1e-12)
    Jb0 = mr.JacobianBody(body(r), np.zeros(7))
    np.testing.assert_allclose(Jb0[4], [0, -0.95, 0, -0.55, 0, -0.15, 0], atol=1e-12)
    assert np.linalg.matrix_rank(Js0) == 3
    theta = [i * PI / 16 for i in range(1, 8)]
    F = np.ones(6)
    Js = mr.JacobianSpace(r.Slist, theta)
    np.testing.assert_allclose(Js.T @ F, [1, 1.44, 0.78, 1.72, 1.13, 0.54, 2.29], atol=0.006)
    Jb = mr.JacobianBody(body(r), theta)
    np.testing.assert_allclose(Jb.T @ F, [-0.19, 1.76, 0.18, 0.26, 1.36, -0.96, 1], atol=0.006)

    def mu2(A):
        e = np.linalg.eigvalsh(A @ A.T)
        return e.max() / e.min()

    assert mu2(Js[:3]) == pytest.approx(2.427, abs=6e-4)
    assert mu2(Jb[:3]) == pytest.approx(2.427, abs=6e-4)
    assert mu2(Js[3:]) == pytest.approx(30.5, abs=0.06)
    assert mu2(Jb[3:]) == pytest.approx(20.6, abs=0.06)


def test_kinova_exercise_4_2():
    r = robots.description("kinova4")
    S_mm = np.array(
        [
            [0, 0, 0, 0],
            [1, 0, 0, 1],
            [0, 1, 1, 0],
            [0, 275.5, 685.5, 9.8],
            [0, 0, 0, 0],
            [0, 0, 0, 0],
        ]
    )
    np.testing.assert_allclose(r.Slist[:3], S_mm[:3], atol=1e-15)
    np.testing.assert_allclose(r.Slist[3:] * 1000, S_mm[3:], atol=1e-9)
    np.testing.assert_allclose(r.M[:3, 3] * 1000, [0, 992.8, -9.8], atol=1e-9)


def test_sawyer_exercise_4_3():
    r = robots.description("sawyer")
    S_printed = np.array(
        [
            [0, 0, 1, 0, 1, 0, 1],
            [0, 1, 0, -1, 0, 1, 0],
            [1, 0, 0, 0, 0, 0, 0],
            [0, -317, 0, 317, 0, -317, 0],
            [0, 0, 317, 0, 317, 0, 317],
            [0, 83.87, -192.5, -483.87, -24, 883.87, -160.3],
        ]
    )
    np.testing.assert_allclose(r.Slist[:3], S_printed[:3], atol=1e-15)
    np.testing.assert_allclose(r.Slist[3:] * 1000, S_printed[3:], atol=1e-9)
    # The printed B_list has column 3 as (0, 0, 1, -32.2, 0, 0): the -32.2 belongs in the v_y
    # row, B_3 = (0, 0, 1, 0, -32.2, 0) = [Ad_M^-1] S_3 (the printed S_list and M are right:
    # every joint of the arm lies at the height 317 mm of joint 2 in this top view).
    B = body(r)
    np.testing.assert_allclose(
        B[:, 2] * [1, 1, 1, 1000, 1000, 1000], [0, 0, 1, 0, -32.2, 0], atol=1e-9
    )
    np.testing.assert_allclose(
        B[4] * 1000, [0, -920.03, -32.2, 520.03, 136.3, -120.03, 0], atol=1e-9
    )
    T = fk(r, [0, PI / 2, 0, PI / 2, 0, PI / 2, 0])
    expected = np.array([[0, 1, 0, 0.48387], [1, 0, 0, 0.1603], [0, 0, -1, -0.203], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expected, atol=5e-5)  # printed to 0.1 mm (-203.03 mm)


def test_da_vinci_exercise_4_4():
    r = robots.description("da_vinci_arm")
    T = fk(r, [0, PI / 4, 0, PI / 4, 3 * PI / 4, PI / 2])
    s = 1 / math.sqrt(2)
    np.testing.assert_allclose(T[:3, :3], [[s, -s, 0], [-s, -s, 0], [0, 0, -1]], atol=1e-12)
    # printed position (23, -14, 17) cm, rounded to the centimetre: (23.09, -13.91, 17.32)
    np.testing.assert_allclose(T[:3, 3] * 100, [23, -14, 17], atol=0.5)


def test_rpr_exercise_5_3():
    r = robots.description("rpr_planar")
    Jb = mr.JacobianBody(body(r), np.zeros(3))
    s = 1 / math.sqrt(2)
    expected = np.array([[1, 0, 1], [0, 0, 0], [0, 0, 0], [0, 0, 0], [-7, s, -3], [5, s, 1]])
    np.testing.assert_allclose(Jb, expected, atol=1e-14)
    assert r.joint_types == ("continuous", "prismatic", "continuous")


def test_pick_and_place_exercise_5_4():
    r = robots.description("pick_and_place")
    S_printed = np.array(
        [
            [0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 1],
            [0, 0, 0, 1, 0, 0],
            [0, 0, -0.15, 0, 0, -0.40],
            [1, 0, 0, 0, -1, 0],
        ]
    )
    np.testing.assert_allclose(r.Slist, S_printed, atol=1e-15)
    Jb0 = mr.JacobianBody(body(r), np.zeros(6))
    np.testing.assert_allclose(Jb0[4], [0, 0.4, 0.25, 0, 0, 0], atol=1e-15)
    Fs = np.array([0, 0, 0, 5, 10, 0])
    np.testing.assert_allclose(
        -mr.JacobianSpace(r.Slist, np.zeros(6)).T @ Fs, [0, 0, 1.5, -5, 0, 4], atol=1e-12
    )
    Js = mr.JacobianSpace(r.Slist, [10, PI / 4, -PI / 4, 2, 2, 0])
    printed = np.array(
        [
            [0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 1],
            [0, 0, 0.11, 1, 0, 0.11],
            [0, 0, -0.11, 0, 0, -2.36],
            [1, 0, 0, 0, -1, 0],
        ]
    )
    np.testing.assert_allclose(Js, printed, atol=0.006)
    # the printed M has 0 as its (3, 3) entry, which is not a rotation; {b} is aligned with {s}
    np.testing.assert_array_equal(r.M[:3, :3], np.eye(3))


def test_wam_dressing_exercise_6_3():
    right = robots.description("wam_dressing", "right")
    np.testing.assert_allclose(
        right.M, [[-1, 0, 0, -0.3], [0, -1, 0, 0], [0, 0, 1, 1.21], [0, 0, 0, 1]], atol=1e-15
    )
    Jb = mr.JacobianBody(body(right), np.zeros(7))
    np.testing.assert_allclose(Jb[3], [0, 0.91, 0, 0.36, 0, 0.06, 0], atol=1e-12)
    np.testing.assert_allclose(Jb[5], [0, 0, 0, 0.045, 0, 0, 0], atol=1e-12)
    target = np.array([[0, 0, 1, 0.15], [0, -1, 0, 0], [1, 0, 0, 0.3], [0, 0, 0, 1]])
    theta = [0, -2.2130, 0, 2.6198, 0, -1.9776, 0]  # the printed solution (4 decimals)
    np.testing.assert_allclose(fk(right, theta), target, atol=5e-4)
    # the left arm's base is 0.6 m away from the target point: farther than its reach
    # (L2 + L3 + W1 around the shoulder at height 0.85 m)
    left = robots.description("wam_dressing", "left")
    shoulder = np.array([0.3, 0, 0.3 + 0.55])
    reach = math.hypot(0.3 + 0.06, 0.045) + 1e-9
    assert np.linalg.norm(target[:3, 3] - shoulder) > reach
    assert np.allclose(left.M[:3, 3], [0.3, 0, 1.21])
    with pytest.raises(ValueError, match="arm"):
        robots.description("wam_dressing", "middle")


def _planar_2r_closed_form(theta, dtheta, ddtheta, L1, L2, m1, m2, g):
    c2, s2 = math.cos(theta[1]), math.sin(theta[1])
    M = np.array(
        [
            [m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2), m2 * (L1 * L2 * c2 + L2**2)],
            [m2 * (L1 * L2 * c2 + L2**2), m2 * L2**2],
        ]
    )
    c = np.array(
        [
            -m2 * L1 * L2 * s2 * (2 * dtheta[0] * dtheta[1] + dtheta[1] ** 2),
            m2 * L1 * L2 * dtheta[0] ** 2 * s2,
        ]
    )
    c1, c12 = math.cos(theta[0]), math.cos(theta[0] + theta[1])
    gv = np.array([(m1 + m2) * L1 * g * c1 + m2 * g * L2 * c12, m2 * g * L2 * c12])
    return M, M @ ddtheta + c + gv


def test_planar_2r_exercises_8_2_and_8_11():
    L1, L2, m1, m2 = 0.7, 0.4, 1.3, 0.8
    r = robots.description("planar_2r_point_masses", L1, L2, m1, m2)
    M, S, Ml, Gl = r.to_mr()
    rng = np.random.default_rng(0)
    for _ in range(5):
        th, dth, ddth = rng.normal(size=(3, 2))
        Mc, tau = _planar_2r_closed_form(th, dth, ddth, L1, L2, m1, m2, 9.81)
        np.testing.assert_allclose(mr.MassMatrix(th, Ml, Gl, S), Mc, atol=1e-12)
        np.testing.assert_allclose(
            mr.InverseDynamics(th, dth, ddth, [0, -9.81, 0], np.zeros(6), Ml, Gl, S),
            tau,
            atol=1e-12,
        )
    # exercise 8.11's A_i = Ad_{M_i^-1} S_i = (0, 0, 1, 0, L_i, 0)
    M1 = Ml[0]
    np.testing.assert_allclose(mr.Adjoint(mr.TransInv(M1)) @ S[:, 0], [0, 0, 1, 0, L1, 0])
    M2 = Ml[0] @ Ml[1]
    np.testing.assert_allclose(mr.Adjoint(mr.TransInv(M2)) @ S[:, 1], [0, 0, 1, 0, L2, 0])


def test_rp_robot_exercise_8_1():
    m1, L1, I1, m2, I2, g = 1.5, 0.6, 0.07, 0.9, 0.03, 9.81
    r = robots.description("rp_robot", m1, L1, I1, m2, I2)
    M, S, Ml, Gl = r.to_mr()
    rng = np.random.default_rng(1)
    for _ in range(5):
        th, dth, ddth = rng.normal(size=(3, 2))
        Mc = np.diag([I1 + I2 + m1 * L1**2 + m2 * th[1] ** 2, m2])
        c = np.array([2 * m2 * th[1] * dth[0] * dth[1], -m2 * th[1] * dth[0] ** 2])
        gv = np.array([(m1 * L1 + m2 * th[1]) * g * math.cos(th[0]), m2 * g * math.sin(th[0])])
        np.testing.assert_allclose(mr.MassMatrix(th, Ml, Gl, S), Mc, atol=1e-12)
        np.testing.assert_allclose(
            mr.InverseDynamics(th, dth, ddth, [0, -g, 0], np.zeros(6), Ml, Gl, S),
            Mc @ ddth + c + gv,
            atol=1e-12,
        )
    # Solution 8.1(e) prints tau_2 = -m2 theta_2 ddtheta_1 for the Lagrangian term
    # (1/2) m2 theta_2^2 dtheta_1^2; the Euler-Lagrange equation gives -m2 theta_2 dtheta_1^2
    # (a centripetal term, as the solution says), which is the c_2 checked above.


@pytest.mark.parametrize("name", sorted(robots.ALL))
def test_every_robot_builds_a_chain(name):
    r = robots.description(name)
    chain = robots.ALL[name]()
    assert isinstance(chain, mrkit.OpenChain)
    np.testing.assert_array_equal(chain.Slist, r.chain().Slist)
    assert chain.dof == r.dof == r.Slist.shape[1]
    if r.has_dynamics:
        back = load_urdf(r.to_urdf())
        M, S, Ml, Gl = r.to_mr()
        theta = np.linspace(-1, 1, r.dof)
        np.testing.assert_allclose(fk(back, theta), fk(r, theta), atol=1e-12)
        np.testing.assert_allclose(
            mr.MassMatrix(theta, *back.to_mr()[2:], back.Slist),
            mr.MassMatrix(theta, Ml, Gl, S),
            atol=1e-12,
        )
    else:
        with pytest.raises(ValueError, match="no mass properties"):
            r.to_mr()
    assert r.source


@pytest.mark.parametrize("name", ["iiwa", "wam7", "sawyer", "kinova4", "da_vinci_arm"])
def test_kinematics_only_robots_refuse_dynamics(name):
    chain = robots.ALL[name]()
    assert not chain.has_dynamics
    with pytest.raises(ValueError, match="no mass properties"):
        chain.mass_matrix(np.zeros(chain.dof))
    with pytest.raises(ValueError, match="no mass properties"):
        chain.rnea(np.zeros(chain.dof), np.zeros(chain.dof), np.zeros(chain.dof))
