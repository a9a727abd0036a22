"""Chapter 3: rigid-body motions. Rotations, transforms, twists, screws and wrenches.

Notation of the book: ``T_ab`` is frame {b} relative to {a}; twists ``V = (omega, v)`` and screw
axes ``S`` change frame with ``[Ad_T]`` (``spatial.twist_change_frame(T_ab, V_b) = V_a``), wrenches
``F = (m, f)`` with ``[Ad_T]^T`` (``spatial.wrench_change_frame(T_ab, F_b) = F_a``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mrkit import se3, so3, spatial

from ._registry import Answer, omit, part

r2 = np.sqrt(2.0)


def _rot(axis: str, angle: float) -> np.ndarray:
    """Rot(axis, angle) by the exponential of the unit axis times the angle."""
    return so3.exp(np.eye(3)["xyz".index(axis)] * angle)


omit("3.1", "a symbolic composition of rotation matrices (R_ec, R_1, R_2), no numbers")


@part(
    "3.2",
    "Screwdriver: twist and screw axis in {b} and {s}",
    book={
        "V_b": [-3, 0, 0, -0.006, 0, 0],
        "S_b": [-1, 0, 0, -0.002, 0, 0],
        "V_s": [0, 0, -3, -0.06, 0, -0.006],
        "S_s": [0, 0, -1, -0.02, 0, -0.002],
    },
    rtol=0,
    atol=1e-9,
)
def ex_3_2() -> Answer:
    # Pitch 4 pi mm per revolution = 2 mm/rad = 0.002 m/rad. Right-handed threads: advancing into
    # the hole (along -x_b) the screw turns about -x_b, here at theta_dot = 3 rad/s.
    S_b = spatial.screw_axis(q=[0, 0, 0], s=[-1, 0, 0], h=0.002)
    V_b = S_b * 3.0
    # {s}: origin 2 cm along y_b, z_s = x_b, x_s = z_b (so y_s = z_s x x_s = -y_b).
    R_bs = np.column_stack([[0, 0, 1], [0, -1, 0], [1, 0, 0]])
    T_sb = se3.inverse(se3.from_rp(R_bs, [0, 0.02, 0]))
    # V_s = [Ad_T_sb] V_b, S_s = [Ad_T_sb] S_b
    return {
        "V_b": V_b,
        "S_b": S_b,
        "V_s": spatial.twist_change_frame(T_sb, V_b),
        "S_s": spatial.twist_change_frame(T_sb, S_b),
    }


omit("3.3", "a derivation (F_a = [Ad_T_ba]^T F_b from the invariance of power), no numbers")

# 3.4: the screw axis in the (y_c, z_c) plane, 45 degrees from y_c, through q = (0, 3, 0), h = 10.
_S34: dict[str, Any] = {"q": [0, 3, 0], "s": [0, np.cos(np.pi / 4), np.sin(np.pi / 4)], "h": 10.0}


@part(
    "3.4a",
    "Screw axis S_c in the (y_c, z_c) plane (and its se(3) form)",
    book={"S_c": [0, 1 / r2, 1 / r2, 3 / r2, 10 / r2, 10 / r2]},
    rtol=0,
    atol=1e-9,
)
def ex_3_4a() -> Answer:
    S_c = spatial.screw_axis(**_S34)  # (s_hat, -s_hat x q + h s_hat)
    return {"S_c": S_c, "S_c_se3": se3.hat(S_c)}


@part(
    "3.4b",
    "Twist V_c for theta_dot = sqrt(2)",
    book={"V_c": [0, 1, 1, 3, 10, 10]},
    rtol=0,
    atol=1e-9,
)
def ex_3_4b() -> Answer:
    return {"V_c": spatial.screw_axis(**_S34) * np.sqrt(2.0)}


@part(
    "3.4c",
    "Exponential coordinates of {c'} after theta = pi/2 about the screw",
    book={"expc6": list(np.array([0, 1, 1, 3, 10, 10]) * np.pi / (2 * r2))},
    rtol=0,
    atol=1e-9,
)
def ex_3_4c() -> Answer:
    return {"expc6": spatial.screw_axis(**_S34) * (np.pi / 2)}


@part(
    "3.4d",
    "T_cc' = exp([S_c] pi/2)",
    book={
        "T_cc": [
            [0, -0.71, 0.71, 2.12],
            [0.71, 0.5, 0.5, 12.61],
            [-0.71, 0.5, 0.5, 9.61],
            [0, 0, 0, 1],
        ]
    },
    rtol=0,
    atol=5e-3,  # printed to two decimals
)
def ex_3_4d() -> Answer:
    return {"T_cc": se3.exp(spatial.screw_axis(**_S34) * (np.pi / 2))}


@part(
    "3.4e",
    "Wrench F_c: force 20 along the axis, moment 10 about it",
    book={"F_c": [30 * r2, 5 * r2, 5 * r2, 0, 10 * r2, 10 * r2]},
    rtol=0,
    atol=1e-9,
)
def ex_3_4e() -> Answer:
    # In a frame {a} at q aligned with {c}: F_a = (10 s_hat, 20 s_hat); F_c = [Ad_T_ac]^T F_a.
    s_hat = np.asarray(_S34["s"])
    F_a = np.concatenate([10 * s_hat, 20 * s_hat])
    T_ca = se3.from_rp(np.eye(3), np.asarray(_S34["q"], float))
    return {"F_c": spatial.wrench_change_frame(T_ca, F_a)}


omit("3.5", "naming T_dot T^-1 and T^-1 T_dot ([V_s], [V_b]), no numbers")


@part(
    "3.6",
    "Zero-pitch screw along z_a through (-2, 1, 0), theta_dot = 5",
    book={"S_a": [0, 0, 1, 1, 2, 0], "V_a": [0, 0, 5, 5, 10, 0]},
    rtol=0,
    atol=1e-12,
)
def ex_3_6() -> Answer:
    S_a = spatial.screw_axis(q=[-2, 1, 0], s=[0, 0, 1], h=0.0)
    return {"S_a": S_a, "V_a": 5.0 * S_a}


omit("3.7", "a symbolic change of frame of a wrench ([Ad_{T_2^-1 T_1}]^T F_c), no numbers")


@part("3.8", "p_b from R_ab and p_a = (1, 2, 3)", book={"p_b": [1, 3, -2]}, rtol=0, atol=1e-12)
def ex_3_8() -> Answer:
    R_ab = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    return {"p_b": so3.inverse(R_ab) @ [1, 2, 3]}  # p_b = R_ba p_a = R_ab^T p_a


omit("3.9", "a symbolic expression (V_a = (1/t) vec(log(T_ac T_ab^-1))), no numbers")

# 3.10 (mm, rad): the machine screw advances 5 mm per radian along +z_a. {b} at p_a = (0, 3, -2)
# with z_b = x_a (out of the page); the figure (as the printed S_b shows, omega_b = (0, 1, 0))
# has y_b = z_a, so x_b = y_b x z_b = y_a.
_T_ab_310 = se3.from_rp(np.column_stack([[0, 1, 0], [0, 0, 1], [1, 0, 0]]), [0, 3, -2])


@part("3.10a", "Machine screw: S_a (mm, rad)", book={"S_a": [0, 0, 1, 0, 0, 5]}, rtol=0, atol=1e-12)
def ex_3_10a() -> Answer:
    return {"S_a": spatial.screw_axis(q=[0, 0, 0], s=[0, 0, 1], h=5.0)}


@part(
    "3.10b",
    "Machine screw: S_b = [Ad_T_ba] S_a",
    book={"S_b": [0, 1, 0, 0, 5, -3]},
    rtol=0,
    atol=1e-12,
)
def ex_3_10b() -> Answer:
    S_a = spatial.screw_axis(q=[0, 0, 0], s=[0, 0, 1], h=5.0)
    return {"S_b": spatial.twist_change_frame(se3.inverse(_T_ab_310), S_a)}


@part(
    "3.10c",
    "Machine screw: [S_b]",
    book={"S_b_se3": [[0, 0, 1, 0], [0, 0, 0, 5], [-1, 0, 0, -3], [0, 0, 0, 0]]},
    rtol=0,
    atol=1e-12,
)
def ex_3_10c() -> Answer:
    return {"S_b_se3": se3.hat(ex_3_10b()["S_b"])}


omit("3.10d", "symbolic: T = exp([S_a] theta) (checked numerically in tests/test_exercises_ch3.py)")
omit("3.10e", "symbolic: T = exp([S_b] theta) (checked numerically in tests/test_exercises_ch3.py)")

# 3.11, 3.12: the satellite, omega_b = (0, 1, 1); {b} is {e} rotated by -90 degrees about z_e.
_w_b = np.array([0.0, 1.0, 1.0])
_R_eb = _rot("z", -np.pi / 2)


@part(
    "3.11a",
    "Satellite: axis velocities of {b} in {b}",
    book={"xdot_b": [0, 1, -1], "ydot_b": [-1, 0, 0], "zdot_b": [1, 0, 0]},
    rtol=0,
    atol=1e-12,
)
def ex_3_11a() -> Answer:
    # The axes of {b} in {b} are the columns of I; each moves with [omega_b] times it.
    xdot_b, ydot_b, zdot_b = (so3.hat(_w_b) @ np.eye(3)).T
    return {"xdot_b": xdot_b, "ydot_b": ydot_b, "zdot_b": zdot_b}


@part("3.11b", "Satellite: omega_e = R_eb omega_b", book={"omega_e": [1, 0, 1]}, rtol=0, atol=1e-12)
def ex_3_11b() -> Answer:
    return {"omega_e": _R_eb @ _w_b}


@part(
    "3.11c",
    "Satellite: R_dot_eb = [omega_e] R_eb",
    book={"Rdot_eb": [[1, 0, 0], [0, 1, -1], [-1, 0, 0]]},
    rtol=0,
    atol=1e-12,
)
def ex_3_11c() -> Answer:
    return {"Rdot_eb": so3.hat(_R_eb @ _w_b) @ _R_eb}


@part(
    "3.11d",
    "Satellite: [omega_b] and [omega_e]",
    book={
        "omega_b_so3": [[0, -1, 1], [1, 0, 0], [-1, 0, 0]],
        "omega_e_so3": [[0, -1, 0], [1, 0, -1], [0, 1, 0]],
    },
    rtol=0,
    atol=1e-12,
)
def ex_3_11d() -> Answer:
    return {"omega_b_so3": so3.hat(_w_b), "omega_e_so3": so3.hat(_R_eb @ _w_b)}


@part(
    "3.12a",
    "omega_b = (0, 1, 1) as exponential coordinates: axis, angle, R",
    book={
        "omega_hat": [0, r2 / 2, r2 / 2],
        "theta": r2,
        "R": [[0.1559, -0.6985, 0.6985], [0.6985, 0.5780, 0.4220], [-0.6985, 0.4220, 0.5780]],
    },
    rtol=0,
    atol=5e-5,  # printed to four decimals
)
def ex_3_12a() -> Answer:
    omega_hat, theta = so3.axis_angle(_w_b)
    return {"omega_hat": omega_hat, "theta": theta, "R": so3.exp(_w_b)}


@part(
    "3.12b",
    "Rotation from {b} to {b'}: R_bb' = R_eb^T R_eb', its axis and angle",
    book={
        "R_bb": [[-1, 0, 0], [0, -r2 / 2, r2 / 2], [0, r2 / 2, r2 / 2]],
        "omega_hat": [0, 0.3827, 0.9239],
        "theta": np.pi,
    },
    rtol=0,
    atol=5e-5,
    note="theta = pi: the axis is defined up to sign; mrkit returns the one printed.",
)
def ex_3_12b() -> Answer:
    R_ebp = np.array([[0, -r2 / 2, r2 / 2], [1, 0, 0], [0, r2 / 2, r2 / 2]])
    R_bb = so3.inverse(_R_eb) @ R_ebp
    omega_hat, theta = so3.axis_angle(so3.log(R_bb))
    return {"R_bb": R_bb, "omega_hat": omega_hat, "theta": theta}


# 3.13: the park. Positions from the distances d1 = 4, d2 = 3, d3 = 6, d4 = 5, d5 = 3 m; the
# orientations of {q} and {c} are those of Figure 3.7 (not in the text; as the solution draws them).
_d1, _d2, _d3, _d4, _d5 = 4.0, 3.0, 6.0, 5.0, 3.0
_T_tq = se3.from_rp(_rot("x", np.pi / 2), [_d4, _d3, _d5])
_T_tc = se3.from_rp(_rot("z", -np.pi / 2), [_d1, _d2, 0])


@part(
    "3.13a",
    "Park: T_tq, T_tc and T_tm = T_tc T_cm",
    book={
        "T_tq": [[1, 0, 0, 5], [0, 0, -1, 6], [0, 1, 0, 3], [0, 0, 0, 1]],
        "T_tc": [[0, 1, 0, 4], [-1, 0, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1]],
        "T_tm": [[0, r2 / 2, -r2 / 2, 6], [-1, 0, 0, 3], [0, r2 / 2, r2 / 2, 1], [0, 0, 0, 1]],
    },
    rtol=0,
    atol=1e-12,
    note="The frames' orientations come from Figure 3.7 (only the distances are in the text).",
)
def ex_3_13a() -> Answer:
    T_cm = se3.from_rp(_rot("x", np.pi / 4), [0, 2, 1])  # p_cm = (0, 2, 1), 45 deg about x_c
    return {"T_tq": _T_tq, "T_tc": _T_tc, "T_tm": _T_tc @ T_cm}


@part(
    "3.13b", "Park: the quadcopter's position in {c}", book={"p_cq": [-3, 1, 3]}, rtol=0, atol=1e-12
)
def ex_3_13b() -> Answer:
    return {"p_cq": (se3.inverse(_T_tc) @ _T_tq)[:3, 3]}  # T_cq = T_tc^-1 T_tq


@part(
    "3.13c",
    "Park: T_cc' to put the chassis under the quadcopter, aligned with {t}",
    book={"T_cc": [[0, -1.0, 0, -3.0], [1.0, 0, 0, 1.0], [0, 0, 1.0, 0], [0, 0, 0, 1.0]]},
    rtol=0,
    atol=1e-12,
)
def ex_3_13c() -> Answer:
    T_tcp = se3.from_rp(np.eye(3), [_d4, _d3, 0])  # under {q}, aligned with {t}
    return {"T_cc": se3.inverse(_T_tc) @ T_tcp}


# 3.14: quadcopter at p_tq = (10, 5, 5), house at p_th = (0, 10, 10). "Up" is y_q and equals z_t in
# Figure 3.8 (R_tq = Rot(x, 90 deg)); {h} is aligned with {t}.
_T_tq_314 = se3.from_rp(_rot("x", np.pi / 2), [10, 5, 5])
_T_th_314 = se3.from_rp(np.eye(3), [0, 10, 10])


@part(
    "3.14a",
    "Quadcopter rising at 1 m/s and turning at 1 rad/s: V_q and V_t",
    book={"V_q": [0, 1, 0, 0, 1, 0], "V_t": [0, 0, 1, 5, -10, 1]},
    rtol=0,
    atol=1e-12,
    note="The printed solution calls V_q 'V_b'. Axes of {q} from Figure 3.8: up is y_q = z_t.",
)
def ex_3_14a() -> Answer:
    up = np.array([0, 1.0, 0])  # y_q
    V_q = np.concatenate([1.0 * up, 1.0 * up])  # omega = 1 rad/s about up, v = 1 m/s up
    return {"V_q": V_q, "V_t": spatial.twist_change_frame(_T_tq_314, V_q)}


@part(
    "3.14b",
    "Quadcopter twist in the house frame",
    book={"V_h": [0, 0, 1, -5, -10, 1]},
    rtol=0,
    atol=1e-12,
)
def ex_3_14b() -> Answer:
    V_t = ex_3_14a()["V_t"]
    return {"V_h": spatial.twist_change_frame(se3.inverse(_T_th_314), V_t)}  # [Ad_T_ht] V_t


# 3.15: the cube [0, 2]^3 in {w}; from Figure 3.9 {b} is at the midpoint (2, 0, 1) of a vertical
# edge, aligned with {w}; {c} at the midpoint (1, 2, 2) of a top edge, turned by pi about z.
_T_wb = se3.from_rp(np.eye(3), [2, 0, 1])
_T_wc = se3.from_rp(_rot("z", np.pi), [1, 2, 2])


@part(
    "3.15a",
    "Ant on a cube: screw S_b and angle theta taking {b} to {c}",
    book={"S_b": [0, 0, 1, 1, 0.5, 1 / np.pi], "theta": np.pi},
    rtol=0,
    atol=1e-9,
    note="Frames from Figure 3.9 (not in the text), placed as the printed axis requires.",
)
def ex_3_15a() -> Answer:
    S_b, theta = se3.axis_angle(se3.log(se3.inverse(_T_wb) @ _T_wc))  # T_bc = exp([S_b] theta)
    q, s, h = spatial.screw_parameters(spatial.twist_change_frame(_T_wb, S_b))
    return {"S_b": S_b, "theta": theta, "axis_point_w": q, "axis_direction_w": s, "pitch": h}


@part(
    "3.15c",
    "Ant on a cube: S_w = [Ad_T_wb] S_b",
    book={"S_w": [0, 0, 1, 1, -1.5, 1 / np.pi], "theta": np.pi},
    rtol=0,
    atol=1e-9,
)
def ex_3_15c() -> Answer:
    a = ex_3_15a()
    S_w = spatial.twist_change_frame(_T_wb, a["S_b"])
    # (d) without the adjoint: T_wc = exp([S_w] theta) T_wb, so S_w theta = log(T_wc T_wb^-1).
    S_w_log, theta = se3.axis_angle(se3.log(_T_wc @ se3.inverse(_T_wb)))
    return {"S_w": S_w, "theta": a["theta"], "S_w_from_log": S_w_log}


# 3.16: the branch at p_tb = (2, 1, 3); wind of 100 N along -x_b and the weight of 50 kg along -z_b,
# both through the origin of {b}. Figure 3.10 has x_b = -y_t, y_b = x_t, z_b = z_t.
_G = 9.81


@part(
    "3.16a",
    "Branch in the wind: wrench F_b (g = 9.81)",
    book={"F_b": [0, 0, 0, -100, 0, -500]},
    rtol=0,
    atol=1e-9,
    note="The printed solution takes g = 10 m/s^2 (weight 500 N); with g = 9.81 the weight is "
    "490.5 N, so f_z = -490.5 is right. With g = 10 the printed values are reproduced exactly.",
)
def ex_3_16a() -> Answer:
    f_b = np.array([-100.0, 0, 0]) + np.array([0, 0, -50 * _G])
    return {"F_b": spatial.wrench_from_force(f_b, [0, 0, 0])}


@part(
    "3.16b",
    "Branch in the wind: the same wrench in the tree frame",
    book={"F_t": [-800, 1000, 200, 0, 100, -500]},
    rtol=0,
    atol=1e-9,
    note="g = 10 in the printed solution; with g = 9.81, F_t = (-790.5, 981, 200, 0, 100, -490.5).",
)
def ex_3_16b() -> Answer:
    T_tb = se3.from_rp(np.column_stack([[0, -1, 0], [1, 0, 0], [0, 0, 1]]), [2, 1, 3])
    F_b = ex_3_16a()["F_b"]
    return {"F_t": spatial.wrench_change_frame(T_tb, F_b)}  # F_t = [Ad_T_bt]^T F_b
