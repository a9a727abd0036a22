"""The computational practice exercises of chapter 3 (seed: exercises 3.2 to 3.16), solved with
mrkit's own functions and checked against independent closed forms.

The figures are not part of the seed. Where a frame depends on a figure, it is reconstructed from
the exercise text and checked for consistency with the printed solution (comments say how).
Printed solutions are checked, not copied: each expected value is derived in a comment or by an
independent formula (e.g. p = (I - R) q + h theta s for a screw motion).
"""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr
from mrkit import se3, so3, spatial

S2 = np.sqrt(2.0)
a = 1 / S2


def rot_z(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])


def rot_x(t):
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0, 0], [0, c, -s], [0, s, c]])


def close(x, y, tol=1e-12):
    np.testing.assert_allclose(x, y, rtol=0, atol=tol)


def test_exercise_3_2_screwdriver():
    # Pitch 4 pi mm per revolution = 2 mm/rad = 0.002 m/rad. Right-handed threads: advancing
    # into the hole (along -x_b) means rotating about -x_b at 3 rad/s.
    S_b = spatial.screw_axis([0, 0, 0], [-1.0, 0, 0], 0.002)
    close(S_b, [-1, 0, 0, -0.002, 0, 0])
    V_b = 3.0 * S_b
    close(V_b, [-3, 0, 0, -0.006, 0, 0])
    # {s}: origin 2 cm along y_b, z_s = x_b, x_s = z_b, so y_s = z_s x x_s = -y_b.
    R_bs = np.column_stack([[0, 0, 1.0], [0, -1.0, 0], [1.0, 0, 0]])
    T_bs = se3.from_rp(R_bs, [0, 0.02, 0])
    T_sb = se3.inverse(T_bs)
    V_s = spatial.twist_change_frame(T_sb, V_b)
    close(V_s, [0, 0, -3, -0.06, 0, -0.006])
    # Independently, from (q_s, s_s, h): q_s = origin of {b} in {s}, s_s = -z_s.
    q_s = T_sb[:3, 3]
    close(q_s, [0, 0.02, 0])
    S_s = spatial.screw_axis(q_s, [0, 0, -1.0], 0.002)
    close(S_s, [0, 0, -1, -0.02, 0, -0.002])
    close(V_s, 3.0 * S_s)
    close(mr.Adjoint(T_sb) @ S_b, S_s)


def test_exercise_3_4_screw_in_the_yz_plane():
    s_hat = np.array([0, a, a])
    q = np.array([0, 3.0, 0])
    h = 10.0
    S_c = spatial.screw_axis(q, s_hat, h)
    close(S_c, np.array([0, 1, 1, 3, 10, 10]) / S2)
    close(mr.ScrewToAxis(q, s_hat, h), S_c)
    close(
        mr.VecTose3(S_c), [[0, -a, a, 3 * a], [a, 0, 0, 10 * a], [-a, 0, 0, 10 * a], [0, 0, 0, 0]]
    )
    # (b) V = S theta_dot with theta_dot = sqrt 2.
    close(S_c * S2, [0, 1, 1, 3, 10, 10])
    # (c) exponential coordinates for theta = pi/2.
    expc = S_c * np.pi / 2
    close(expc, np.array([0, 1, 1, 3, 10, 10]) * np.pi / (2 * S2))
    # (d) T_cc': rotation by pi/2 about the line through q along s, then h theta along s.
    T = mr.MatrixExp6(mr.VecTose3(expc))
    R = np.eye(3) + mr.VecToso3(s_hat) + mr.VecToso3(s_hat) @ mr.VecToso3(s_hat)  # theta = pi/2
    p = (np.eye(3) - R) @ q + h * (np.pi / 2) * s_hat
    close(T[:3, :3], R)
    close(T[:3, 3], p)
    close(T[:3, 3], [2.12, 12.61, 9.61], tol=5e-3)  # the printed (rounded) values
    close(se3.log(T), expc)
    # (e) force 20 along the axis and moment 10 about it, through q: in a frame {a} at q aligned
    # with {c}, F_a = (10 s, 20 s); F_c = [Ad_{T_ac}]^T F_a.
    F_a = np.r_[10 * s_hat, 20 * s_hat]
    T_ca = se3.from_rp(np.eye(3), q)
    F_c = spatial.wrench_change_frame(T_ca, F_a)
    close(F_c, np.r_[S2 * np.array([30, 5, 5]), 0, 10 * S2, 10 * S2])
    close(F_c, mr.Adjoint(mr.TransInv(T_ca)).T @ F_a)


def test_exercise_3_6_zero_pitch_screw():
    S_a = spatial.screw_axis([-2.0, 1, 0], [0, 0, 1.0], 0.0)
    close(S_a, [0, 0, 1, 1, 2, 0])  # v = -z x q = (1, 2, 0)
    close(5 * S_a, [0, 0, 5, 5, 10, 0])


def test_exercise_3_8_change_of_frame_of_a_point():
    R_ab = np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]])
    p_b = so3.inverse(R_ab) @ [1.0, 2, 3]
    close(p_b, [1, 3, -2])
    close(mr.RotInv(R_ab) @ [1, 2, 3], p_b)


def test_exercise_3_10_machine_screw():
    # (a) 5 mm/rad along +z_a when advancing: S_a = (0, 0, 1, 0, 0, 5) (units: mm, rad).
    S_a = spatial.screw_axis([0, 0, 0], [0, 0, 1.0], 5.0)
    close(S_a, [0, 0, 1, 0, 0, 5])
    # {b} at p_a = (0, 3, -2), z_b = x_a (out of the page); the printed S_b has omega_b = (0,1,0),
    # i.e. y_b = z_a, so x_b = y_b x z_b = y_a.
    R_ab = np.column_stack([[0, 1.0, 0], [0, 0, 1.0], [1.0, 0, 0]])
    T_ab = se3.from_rp(R_ab, [0, 3.0, -2])
    # (b) S_b = [Ad_{T_ba}] S_a, and independently from the axis through q_b = p of {a} in {b}.
    S_b = spatial.twist_change_frame(se3.inverse(T_ab), S_a)
    close(S_b, [0, 1, 0, 0, 5, -3])
    q_b = se3.inverse(T_ab)[:3, 3]
    close(q_b, [-3, 2, 0])
    close(spatial.screw_axis(q_b, [0, 1.0, 0], 5.0), S_b)
    # (c) [S_b]
    close(mr.VecTose3(S_b), [[0, 0, 1, 0], [0, 0, 0, 5], [-1, 0, 0, -3], [0, 0, 0, 0]])
    # (d), (e): T_ab' = exp([S_a] theta) T_ab = T_ab exp([S_b] theta).
    for th in (0.3, 2.0, np.pi, 5.0):
        close(se3.exp(S_a * th) @ T_ab, T_ab @ se3.exp(S_b * th), tol=1e-11)


def test_exercise_3_11_satellite_velocities():
    w_b = np.array([0, 1.0, 1])
    # (a) axis velocities in {b}: the columns of [w_b] I.
    xd, yd, zd = (so3.hat(w_b) @ np.eye(3)).T
    close(xd, [0, 1, -1])
    close(yd, [-1, 0, 0])
    close(zd, [1, 0, 0])
    # (b) {b} is {e} rotated by -90 degrees about z_e.
    R_eb = so3.exp([0, 0, -np.pi / 2])
    close(R_eb, rot_z(-np.pi / 2))
    w_e = R_eb @ w_b
    close(w_e, [1, 0, 1])
    # (c) R_dot = [w_e] R_eb = R_eb [w_b].
    R_dot = so3.hat(w_e) @ R_eb
    close(R_dot, R_eb @ so3.hat(w_b))
    close(R_dot, [[1, 0, 0], [0, 1, -1], [-1, 0, 0]])
    # (d)
    close(mr.VecToso3(w_b), [[0, -1, 1], [1, 0, 0], [-1, 0, 0]])
    close(mr.VecToso3(w_e), [[0, -1, 0], [1, 0, -1], [0, 1, 0]])


def test_exercise_3_12_satellite_orientations():
    # (a) omega_b as exponential coordinates.
    axis, theta = so3.axis_angle([0, 1.0, 1])
    close(axis, [0, a, a])
    assert theta == pytest.approx(S2, abs=1e-15)
    R = so3.exp([0, 1.0, 1])
    c, s = np.cos(S2), np.sin(S2)
    K = so3.hat(axis)
    close(R, np.eye(3) + s * K + (1 - c) * K @ K)  # Rodrigues
    close(R, [[0.1559, -0.6985, 0.6985], [0.6985, 0.5780, 0.4220], [-0.6985, 0.4220, 0.5780]], 1e-4)
    # (b) R_bb' = R_eb^T R_eb', a half turn.
    R_eb = rot_z(-np.pi / 2)
    R_ebp = np.array([[0, -a, a], [1.0, 0, 0], [0, a, a]])
    R_bbp = so3.inverse(R_eb) @ R_ebp
    close(R_bbp, [[-1, 0, 0], [0, -a, a], [0, a, a]])
    w = so3.log(R_bbp)
    axis, theta = so3.axis_angle(w)
    assert theta == pytest.approx(np.pi, abs=1e-15)
    # Independently: R + I = 2 w w^T at theta = pi; w_y^2 = (1 - a)/2, w_z^2 = (1 + a)/2.
    close(axis, [0, np.sqrt((1 - a) / 2), np.sqrt((1 + a) / 2)])
    close(axis, [0, 0.3827, 0.9239], 1e-4)
    close(so3.exp(w), R_bbp)


def test_exercise_3_13_park():
    # T_tq and T_tc come from the figure (not in the seed): taken from the printed solution, whose
    # positions are the figure's distances (d1, d2, 0) = (4, 3, 0) and (d4, d3, d5) = (5, 6, 3).
    T_tq = np.array([[1.0, 0, 0, 5], [0, 0, -1, 6], [0, 1, 0, 3], [0, 0, 0, 1]])
    T_tc = np.array([[0.0, 1, 0, 4], [-1, 0, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1]])
    assert mr.TestIfSE3(T_tq) and mr.TestIfSE3(T_tc)
    # (a) T_tm = T_tc T_cm, T_cm = (Rot(x, 45 deg), (0, 2, 1)).
    T_cm = se3.from_rp(rot_x(np.pi / 4), [0, 2.0, 1])
    T_tm = T_tc @ T_cm
    close(T_tm, [[0, a, -a, 6], [-1, 0, 0, 3], [0, a, a, 1], [0, 0, 0, 1]])
    # (b) p_cq = T_ct p_tq.
    T_cq = se3.inverse(T_tc) @ T_tq
    close(T_cq[:3, 3], [-3, 1, 3])
    # (c) {c'} under the quadcopter, aligned with {t}: T_cc' = T_tc^-1 T_tc'.
    T_tcp = se3.from_rp(np.eye(3), [5.0, 6, 0])
    T_ccp = mr.TransInv(T_tc) @ T_tcp
    close(T_ccp, [[0, -1, 0, -3], [1, 0, 0, 1], [0, 0, 1, 0], [0, 0, 0, 1]])


def test_exercise_3_14_quadcopter_twists():
    # The printed V_q = (0, 1, 0, 0, 1, 0): 'up' is y_q, and V_t's omega = z_t means y_q = z_t.
    # The other axes of {q} do not affect the answer; take R_tq = Rot(x, 90 deg). The printed V_h
    # is consistent with {h} aligned with {t} (checked below by two routes).
    V_q = np.array([0, 1.0, 0, 0, 1, 0])
    T_tq = se3.from_rp(rot_x(np.pi / 2), [10.0, 5, 5])
    V_t = spatial.twist_change_frame(T_tq, V_q)
    close(V_t, [0, 0, 1, 5, -10, 1])  # v_t = p x w + R v_q = (5, -10, 0) + (0, 0, 1)
    T_th = se3.from_rp(np.eye(3), [0, 10.0, 10])
    V_h = mr.Adjoint(mr.TransInv(T_th)) @ V_t
    close(V_h, [0, 0, 1, -5, -10, 1])
    close(V_h, spatial.twist_change_frame(se3.inverse(T_th) @ T_tq, V_q))


def test_exercise_3_15_ant_on_a_cube():
    # Cube [0, 2]^3 in {w}. The printed axis (along z_w through (x, y) = (1.5, 1)) and pitch
    # 1/pi put {b} at the midpoint (2, 0, 1) of a vertical edge, aligned with {w}, and {c} at the
    # midpoint (1, 2, 2) of a top edge, turned by pi about z: a half turn about that axis plus a
    # rise of 1 (= h theta) carries one onto the other.
    T_wb = se3.from_rp(np.eye(3), [2.0, 0, 1])
    T_wc = se3.from_rp(rot_z(np.pi), [1.0, 2, 2])
    # (a) T_bc = exp([S_b] theta).
    S_b, theta = se3.axis_angle(se3.log(se3.inverse(T_wb) @ T_wc))
    assert theta == pytest.approx(np.pi, abs=1e-14)
    close(S_b, [0, 0, 1, 1, 0.5, 1 / np.pi])
    # (b) axis through (1.5, 1) in {w}, along z.
    q, s, h = spatial.screw_parameters(spatial.twist_change_frame(T_wb, S_b))
    close(q[:2], [1.5, 1])
    close(s, [0, 0, 1])
    assert h == pytest.approx(1 / np.pi, abs=1e-15)
    # (c) S_w = [Ad_T_wb] S_b.
    S_w = mr.Adjoint(T_wb) @ S_b
    close(S_w, [0, 0, 1, 1, -1.5, 1 / np.pi])
    # (d) without the adjoint: T_wc = exp([S_w] theta) T_wb.
    S_w2, th2 = mr.AxisAng6(mr.se3ToVec(mr.MatrixLog6(T_wc @ mr.TransInv(T_wb))))
    close(S_w2, S_w)
    assert th2 == pytest.approx(np.pi, abs=1e-14)


@pytest.mark.parametrize("g", [9.81, 10.0])
def test_exercise_3_16_wind_on_a_branch(g):
    # The printed answer, F_b = (0, 0, 0, -100, 0, -500), takes g = 10 m/s^2: the weight of 50 kg
    # is 490.5 N with g = 9.81. With g = 9.81 the right values are F_b = (0, 0, 0, -100, 0, -490.5)
    # and F_t = (-790.5, 981, 200, 0, 100, -490.5); g = 10 reproduces the printed ones.
    # Frames from the printed F_t: f_t = (0, 100, -500) = R_tb f_b, so x_b = -y_t, z_b = z_t.
    W = 50 * g
    F_b = np.array([0, 0, 0, -100.0, 0, -W])  # both forces act at the origin of {b}
    R_tb = np.column_stack([[0, -1.0, 0], [1.0, 0, 0], [0, 0, 1.0]])
    T_tb = se3.from_rp(R_tb, [2.0, 1, 3])
    F_t = spatial.wrench_change_frame(T_tb, F_b)
    f_t = R_tb @ F_b[3:]
    close(F_t, np.r_[np.cross([2.0, 1, 3], f_t), f_t], 1e-12)  # m_t = p x f_t
    close(F_t, mr.Adjoint(mr.TransInv(T_tb)).T @ F_b, 1e-12)
    if g == 10.0:
        close(F_t, [-800, 1000, 200, 0, 100, -500], 1e-12)
    else:
        close(F_t, [-790.5, 981, 200, 0, 100, -490.5], 1e-12)
    # Power is frame independent: V_t . F_t = V_b . F_b.
    V_b = np.array([0.1, -0.2, 0.3, 1.0, 2.0, 3.0])
    assert spatial.power(spatial.twist_change_frame(T_tb, V_b), F_t) == pytest.approx(
        spatial.power(V_b, F_b), abs=1e-9
    )


def test_mrkit_namespace_has_the_chapter_3_modules():
    assert mrkit.so3 is so3 and mrkit.se3 is se3 and mrkit.spatial is spatial
