"""The seed's practice exercises 4.1-4.4, 5.1, 5.3, 5.4 and 6.3, with robots built from the text.

Expectations are derived by hand in the comments (v = -omega x q for a revolute axis through q)
and compared with mrkit; printed solutions are checked where they are right, and where they are
wrong the right value is asserted with the reason.
"""

import numpy as np
import pytest

import mrkit
from kinematics_robots import iiwa

PI = np.pi


# ---- 4.1 / 5.1: KUKA LBR iiwa, L1 = 0.34, L2 = 0.4, L3 = 0.4, L4 = 0.15 m ----

L1, L2, L3, L4 = 0.34, 0.4, 0.4, 0.15


def test_4_1_iiwa_home_and_screw_axes():
    c = iiwa(limits=False)
    M = np.eye(4)
    M[2, 3] = L1 + L2 + L3 + L4
    np.testing.assert_allclose(c.M, M)
    # joints 2, 4, 6 about x through (0, 0, h): v = -x × (0, 0, h) = (0, h, 0)
    S = np.zeros((6, 7))
    S[2, [0, 2, 4, 6]] = 1
    S[0, [1, 3, 5]] = 1
    S[4, [1, 3, 5]] = [L1, L1 + L2, L1 + L2 + L3]
    np.testing.assert_allclose(c.Slist, S, atol=1e-15)
    # in {b} (height L1+...+L4 above {s}) the heights become -(distance below {b})
    B = S.copy()
    B[4, [1, 3, 5]] = [-(L2 + L3 + L4), -(L3 + L4), -L4]
    np.testing.assert_allclose(c.Blist, B, atol=1e-15)


def test_5_1_iiwa_jacobians_rank_torques_and_mu2():
    c = iiwa(limits=False)
    z = np.zeros(7)
    # (a), (b) at home J_s = Slist, J_b = Blist
    np.testing.assert_allclose(c.jacobian_space(z)[4, [1, 3, 5]], [0.34, 0.74, 1.14], atol=1e-15)
    np.testing.assert_allclose(c.jacobian_body(z)[4, [1, 3, 5]], [-0.95, -0.55, -0.15], atol=1e-15)
    # (c) columns 1, 3, 5, 7 are equal, 2, 4, 6 span a 2-d space with one of them: rank 3,
    # a singularity, and a 3-dimensional space of feasible twists
    assert c.rank(z) == 3 and c.is_singular(z)
    th = np.arange(1, 8) * PI / 16
    F = np.ones(6)
    # (d), (e): printed tau, mu2 (two significant digits) agree with independent evaluations
    # tau = J^T F (numpy on mrkit's Jacobian is the definition; checked against the finite
    # difference Jacobians in test_fk_jacobian)
    np.testing.assert_allclose(
        c.joint_torques(th, F), [1, 1.44, 0.78, 1.72, 1.13, 0.54, 2.29], atol=6e-3
    )
    np.testing.assert_allclose(
        c.joint_torques(th, F, "body"), [-0.19, 1.76, 0.18, 0.26, 1.36, -0.96, 1], atol=6e-3
    )
    for frame, lin in (("space", 30.5), ("body", 20.6)):
        assert c.manipulability_ellipsoid(th, frame, "angular").mu2 == pytest.approx(
            2.427, abs=6e-4
        )
        assert c.manipulability_ellipsoid(th, frame, "linear").mu2 == pytest.approx(lin, abs=0.06)
    # the angular ellipsoid is the same in both frames (J_sw = R_sb J_bw is a rotation of it)
    Js, Jb = c.jacobian_space(th), c.jacobian_body(th)
    R = c.fk(th)[:3, :3]
    np.testing.assert_allclose(Js[:3], R @ Jb[:3], atol=1e-12)


# ---- 4.2: KINOVA 4-dof, mm ----


def test_4_2_kinova():
    M = np.eye(4)
    M[1, 3], M[2, 3] = 992.8, -9.8
    y, z = [0, 1, 0], [0, 0, 1]
    q = [[0, 0, 0], [0, 275.5, 0], [0, 685.5, 0], [0, 992.8, -9.8]]
    c = mrkit.OpenChain.from_axes(M, [y, z, z, y], q)
    # v = -omega x q: joint 2: -z × (0, 275.5, 0) = (275.5, 0, 0); joint 4: -y × (0, 992.8, -9.8)
    # = (9.8, 0, 0)
    S = np.array(
        [[0, 1, 0, 0, 0, 0], [0, 0, 1, 275.5, 0, 0], [0, 0, 1, 685.5, 0, 0], [0, 1, 0, 9.8, 0, 0]]
    ).T
    np.testing.assert_allclose(c.Slist, S, atol=1e-12)
    # (c) T(theta) = e^[S1]th1 ... e^[S4]th4 M, checked against composing the rotations about
    # the four axes by hand for one configuration
    th = np.array([0.3, -0.4, 0.5, 0.6])
    T = np.eye(4)
    for i in range(4):
        T = T @ mrkit.se3.exp(S[:, i] * th[i])
    np.testing.assert_allclose(c.fk(th), T @ M, atol=1e-9)
    # joint 4 turns about y_b through {b}'s origin: only the orientation changes
    np.testing.assert_allclose(c.fk([0, 0, 0, 0.7])[:3, 3], M[:3, 3], atol=1e-9)


# ---- 4.3: Sawyer (mm); axes and points read off the solution's figure data ----


def sawyer():
    M = np.array([[0, 0, 1, 1003.9], [1, 0, 0, 160.3], [0, 1, 0, 317.0], [0, 0, 0, 1]])
    x, y, z = np.eye(3)
    axes = [z, y, x, -y, x, y, x]
    h = 317.0
    pts = [
        [0, 0, 0],
        [83.87, 0, h],
        [0, 192.5, h],
        [483.87, 0, h],
        [0, 24, h],
        [883.87, 0, h],
        [0, 160.3, h],
    ]
    return mrkit.OpenChain.from_axes(M, axes, pts)


def test_4_3_sawyer():
    c = sawyer()
    S = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, -317, 0, 83.87],
            [1, 0, 0, 0, 317, -192.5],
            [0, -1, 0, 317, 0, -483.87],
            [1, 0, 0, 0, 317, -24],
            [0, 1, 0, -317, 0, 883.87],
            [1, 0, 0, 0, 317, -160.3],
        ]
    ).T
    np.testing.assert_allclose(c.Slist, S, atol=1e-12)  # the printed S_list is right
    # B_3: axis 3 is x_s through (.., 192.5, 317), i.e. z_b through q_b = (32.2, 0, *) in {b}
    # (R_sb^T (q - p) with p = (1003.9, 160.3, 317)), so v_b = -z × q_b = (0, -32.2, 0).
    # The printed B_list puts -32.2 in the v_x row: a typo; the right column is asserted.
    np.testing.assert_allclose(c.Blist[:, 2], [0, 0, 1, 0, -32.2, 0], atol=1e-9)
    np.testing.assert_allclose(c.Blist[:, 0], [0, 1, 0, 1003.9, 0, -160.3], atol=1e-9)
    # printed -920, 520, -120 are 1003.9 - 83.87 = 920.03 etc. rounded
    np.testing.assert_allclose(c.Blist[4, [1, 3, 5]], [-920.03, 520.03, -120.03], atol=1e-9)
    # (d) T at (0, pi/2, 0, pi/2, 0, pi/2, 0); the printed -203 is -203.03 rounded
    T = c.fk([0, PI / 2, 0, PI / 2, 0, PI / 2, 0])
    expect = np.array([[0, 1, 0, 483.87], [1, 0, 0, 160.3], [0, 0, -1, -203.03], [0, 0, 0, 1]])
    np.testing.assert_allclose(T, expect, atol=1e-9)
    np.testing.assert_allclose(c.fk_body([0, PI / 2, 0, PI / 2, 0, PI / 2, 0]), expect, atol=1e-9)


# ---- 4.4: da Vinci arm (cm), axes from the solution's S_list ----


def test_4_4_da_vinci():
    M = np.eye(4)
    M[0, 3], M[2, 3] = 10, 90
    x, z = np.eye(3)[0], np.eye(3)[2]
    axes = [z, z, x, -x, -x, z]
    pts = [[0, 0, 0], [12, 0, 0], [0, 0, 45], [0, 0, 75], [0, 0, 50], [10, 0, 0]]
    c = mrkit.OpenChain.from_axes(M, axes, pts)
    S = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 0, 1, 0, -12, 0],
            [1, 0, 0, 0, 45, 0],
            [-1, 0, 0, 0, -75, 0],
            [-1, 0, 0, 0, -50, 0],
            [0, 0, 1, 0, -10, 0],
        ]
    ).T
    np.testing.assert_allclose(c.Slist, S, atol=1e-12)
    T = c.fk([0, PI / 4, 0, PI / 4, 3 * PI / 4, PI / 2])
    # orientation as printed; the printed position (23, -14, 17) is rounded to the centimetre:
    # exactly (10 + 12 + ...) = (23.086, -13.914, 17.322) cm
    r = np.sqrt(0.5)
    np.testing.assert_allclose(T[:3, :3], [[r, -r, 0], [-r, -r, 0], [0, 0, -1]], atol=1e-12)
    np.testing.assert_allclose(T[:3, 3], [23, -14, 17], atol=0.5)
    np.testing.assert_allclose(T[:3, 3], [23.0858, -13.9142, 17.3223], atol=1e-4)


# ---- 5.3: planar RPR, body Jacobian at the configuration shown ----


def test_5_3_rpr_body_jacobian():
    q1, q3 = np.array([0, -5, -7.0]), np.array([0, -1, -3.0])
    d = (q3 - q1) / np.linalg.norm(q3 - q1)  # joint 2 slides from joint 1 towards joint 3
    x = [1, 0, 0]
    # {s} := {b} at the configuration shown, so theta = 0 there and J_b = B_list
    c = mrkit.OpenChain.from_axes(np.eye(4), [x, d, x], [q1, [0, 0, 0], q3], "RPR", frame="body")
    s = 1 / np.sqrt(2)
    expect = np.array([[1, 0, 0, 0, -7, 5], [0, 0, 0, 0, s, s], [1, 0, 0, 0, -3, 1]]).T
    np.testing.assert_allclose(c.jacobian_body(np.zeros(3)), expect, atol=1e-12)


# ---- 5.4: pick-and-place robot PRRPPR (m) ----


def pick_and_place():
    # {b} 0.40 m along x_s and 0.07 m above {s}, aligned with {s}. The printed M has a 0 in the
    # (3, 3) entry: not a rotation matrix (the caption says {b} is aligned with {s}); R = I is
    # asserted below. The joints (consistent with the printed J_s(0), J_b(0) and J_s(theta)):
    # P along z, R about z through the origin, R about z through (0.15, 0), P along x,
    # P along -z, R about z through (0.40, 0).
    M = np.eye(4)
    M[0, 3], M[2, 3] = 0.40, 0.07
    x, z = np.eye(3)[0], np.eye(3)[2]
    axes = [z, z, z, x, -z, z]
    pts = [[0, 0, 0], [0, 0, 0], [0.15, 0, 0], [0, 0, 0], [0, 0, 0], [0.40, 0, 0]]
    return mrkit.OpenChain.from_axes(M, axes, pts, "PRRPPR")


def test_5_4_pick_and_place():
    c = pick_and_place()
    np.testing.assert_allclose(c.M[:3, :3], np.eye(3))
    Js0 = np.array(
        [
            [0, 0, 0, 0, 0, 1],
            [0, 0, 1, 0, 0, 0],
            [0, 0, 1, 0, -0.15, 0],
            [0, 0, 0, 1, 0, 0],
            [0, 0, 0, 0, 0, -1],
            [0, 0, 1, 0, -0.40, 0],
        ]
    ).T
    np.testing.assert_allclose(c.jacobian_space(np.zeros(6)), Js0, atol=1e-15)
    # J_b(0) = Ad_{M^-1} S: v_b = v_s + omega × p with p = (0.4, 0, 0.07)
    Jb0 = Js0.copy()
    Jb0[4, [1, 2, 5]] = [0.4, 0.25, 0.0]
    np.testing.assert_allclose(c.jacobian_body(np.zeros(6)), Jb0, atol=1e-15)
    # (d) to resist F_s applied by the environment the joints produce -J_s^T F_s
    Fs = np.array([0, 0, 0, 5, 10, 0.0])
    np.testing.assert_allclose(-c.joint_torques(np.zeros(6), Fs), [0, 0, 1.5, -5, 0, 4], atol=1e-12)
    # (e) J_s(theta): column 3's axis point (0.15, 0) turned by pi/4 is (0.106, 0.106), so
    # v = (0.106, -0.106, 0); column 6's point after the motion is (2.356, 0.106)
    th = [10, PI / 4, -PI / 4, 2, 2, 0]
    J = c.jacobian_space(th)
    a = 0.15 * np.sqrt(0.5)
    np.testing.assert_allclose(J[:, 2], [0, 0, 1, a, -a, 0], atol=1e-12)
    np.testing.assert_allclose(J[:, 3], [0, 0, 0, 1, 0, 0], atol=1e-12)
    # axis 6 through (0.4, 0): joint 4 slides it to (2.4, 0); joint 3 turns it by -pi/4 about
    # (0.15, 0) to (0.15 + 2.25 c, -2.25 s); joint 2 turns that by pi/4 about the origin to
    # (2.25 + 0.15 c, 0.15 s), with c = s = sqrt(1/2)
    q6 = np.array([2.25 + a, a, 0])
    np.testing.assert_allclose(J[3:, 5], [q6[1], -q6[0], 0], atol=1e-12)
    np.testing.assert_allclose(J[3:, 5], [0.11, -2.36, 0], atol=5e-3)  # printed, rounded


# ---- 6.3: the dressing assistant's two WAM arms ----

WL1, WL2, WL3, WW1 = 0.55, 0.3, 0.06, 0.045  # the WAM of book section 4.1.3


def wam(T_base):
    """The 7R WAM from its body screw axes (book Example 4.? in section 4.1.3): {s} at the
    shoulder, {b} L1 + L2 + L3 above it; mounted at T_base in the world frame."""
    B = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, WL1 + WL2 + WL3, 0, 0],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, WL2 + WL3, 0, WW1],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, WL3, 0, 0],
            [0, 0, 1, 0, 0, 0],
        ],
        float,
    ).T
    Mw = np.eye(4)
    Mw[2, 3] = WL1 + WL2 + WL3
    return mrkit.OpenChain.from_body(T_base @ Mw, B)


D = 0.3
T_RIGHT = np.array(
    [[-1, 0, 0, -D], [0, -1, 0, 0], [0, 0, 1, D], [0, 0, 0, 1.0]]
)  # M = T_RIGHT M_wam
T_LEFT = np.array([[1, 0, 0, D], [0, 1, 0, 0], [0, 0, 1, D], [0, 0, 0, 1.0]])  # its mirror image
TARGET = np.array([[0, 0, 1, 0.15], [0, -1, 0, 0], [1, 0, 0, 0.3], [0, 0, 0, 1.0]])


def test_6_3_right_arm_reaches():
    right = wam(T_RIGHT)
    np.testing.assert_allclose(
        right.M, [[-1, 0, 0, -0.3], [0, -1, 0, 0], [0, 0, 1, 1.21], [0, 0, 0, 1]], atol=1e-15
    )  # the printed M
    # the printed solution, given to 4 decimals, reaches the target to ~1e-4
    printed = np.array([0, -2.2130, 0, 2.6198, 0, -1.9776, 0])
    np.testing.assert_allclose(right.fk(printed), TARGET, atol=3e-4)
    r = right.ik(TARGET)
    assert r.converged
    np.testing.assert_allclose(right.fk(r.theta), TARGET, atol=1e-9)
    # (a) redundant: infinitely many solutions; a second start finds a different one
    r2 = right.ik(TARGET, printed)
    assert r2.converged and np.abs(r2.theta - r.theta).max() > 1e-3


def shoulder_to_wrist_range():
    # joints 1-3 meet at the shoulder, 5-7 at the wrist centre (L3 behind {b} along z_b); their
    # distance depends on theta4 only: |u + Rot_y(theta4) f| with u the shoulder-elbow and f the
    # elbow-wrist offsets
    u = np.array([WW1, 0, WL1])
    f = np.array([-WW1, 0, WL2])
    return np.linalg.norm(u) - np.linalg.norm(f), np.linalg.norm(u) + np.linalg.norm(f)


def test_6_3_left_arm_cannot_reach():
    lo, hi = shoulder_to_wrist_range()
    for base, reachable in ((T_LEFT, False), (T_RIGHT, True)):
        wrist = TARGET[:3, 3] - WL3 * TARGET[:3, 2]
        d = np.linalg.norm(wrist - base[:3, 3])
        assert (lo <= d <= hi) == reachable
    # left: the wrist centre would be 0.21 m from the shoulder, closer than the 0.248 m minimum
    left = wam(T_LEFT)
    r = left.ik(TARGET, max_restarts=20)
    assert not r.converged and r.position_error > 0.01
