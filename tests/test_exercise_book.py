"""The exercise book (`mrkit exercises --json --plots DIR`) checked part by part.

Every expected value is computed here independently of the exercise code: closed forms derived in
the comments, the reference ``modern_robotics`` package, NumPy linear algebra, and SymPy (Euler-
Lagrange with functions of time, simplified to zero). Where a printed solution is wrong, the right
value is asserted (never the printed one).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import modern_robotics as mr
import numpy as np
import pytest
import sympy as sp

PI = np.pi
R2 = np.sqrt(2.0)

# The table: every part id and the answer names it must carry.
TABLE = {
    "2.1": ["dof"], "2.2a": ["dof"], "2.2b": ["dof"],
    "3.2": ["V_b", "S_b", "V_s", "S_s"],
    "3.4a": ["S_c"], "3.4b": ["V_c"], "3.4c": ["expc6"], "3.4d": ["T_cc"], "3.4e": ["F_c"],
    "3.6": ["S_a", "V_a"], "3.8": ["p_b"],
    "3.10a": ["S_a"], "3.10b": ["S_b"], "3.10c": ["S_b_se3"],
    "3.11a": ["xdot_b", "ydot_b", "zdot_b"], "3.11b": ["omega_e"], "3.11c": ["Rdot_eb"],
    "3.11d": ["omega_b_so3", "omega_e_so3"],
    "3.12a": ["omega_hat", "theta", "R"], "3.12b": ["R_bb", "omega_hat", "theta"],
    "3.13b": ["p_cq"], "3.13c": ["T_cc"], "3.14a": ["V_q", "V_t"], "3.14b": ["V_h"],
    "3.15a": ["S_b", "theta"], "3.15c": ["S_w"], "3.16a": ["F_b"], "3.16b": ["F_t"],
    "4.1": ["M", "S_list", "B_list"], "4.2a": ["M"], "4.2b": ["S_list"],
    "4.3b": ["M"], "4.3c": ["S_list", "B_list"], "4.3d": ["T"], "4.4b": ["M"], "4.4c": ["S_list", "T"],
    "5.1a": ["J_s"], "5.1b": ["J_b"], "5.1c": ["rank"],
    "5.1d": ["J_s", "tau", "mu2_angular", "mu2_linear"], "5.1e": ["J_b", "tau", "mu2_angular", "mu2_linear"],
    "5.3": ["J_b"], "5.4a": ["M"], "5.4b": ["S_list"], "5.4c": ["J_b"], "5.4d": ["tau"], "5.4e": ["J_s"],
    "6.3b": ["reachable"], "6.3c": ["reachable", "theta", "T_reached"],
    "8.1f": ["M", "c", "g"], "8.1h": ["Lambda"], "8.3a": ["tau1", "tau2"], "8.3b": ["M", "c", "g"],
    "8.6": ["G_b"], "8.7a": ["tau1"], "8.7b": ["tau2"], "8.9": ["K", "P", "L"], "8.10": ["G_b"],
    "9.1a": ["T_list"], "9.1b": ["T_list"], "9.1c": ["feasible_cartesian", "feasible_screw"],
    "9.2": ["coefficients"], "9.5": ["sdot"], "9.6a": ["L1", "U1", "L2", "U2"],
    "9.6b": ["feasible", "sddot_min", "sddot_max"],
    "11.2a": ["e_ss", "overshoot_percent"], "11.3": ["homogeneous", "roots", "stable"],
    "11.5c": ["kp", "kd"],
    "11.5e": ["ki_double_root", "double_root", "third_root", "ki_marginal", "marginal_roots"],
}  # fmt: skip

PLOTS = {  # part id -> figure file
    "8.1g": "8.1g_mass_matrix_ellipses.png",
    "8.1h": "8.1h_end_effector_mass_ellipses.png",
    "11.4": "11.4_p_pi_velocity_control.png",
    "11.5e": "11.5e_root_locus.png",
    "9.1a": "9.1a_cartesian_trajectory.png",
    "9.1b": "9.1b_screw_trajectory.png",
    "9.6b": "9.6b_motion_cone.png",
    "4.3a": "4.3a_sawyer.png",
}


@pytest.fixture(scope="module")
def run(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    plots = tmp_path_factory.mktemp("plots")
    out = subprocess.run(
        [sys.executable, "-m", "mrkit", "exercises", "--json", "--plots", str(plots)],
        check=True,
        capture_output=True,
        text=True,
        env={k: v for k, v in os.environ.items() if k != "DISPLAY"} | {"MPLBACKEND": "Agg"},
    ).stdout
    return json.loads(out), plots


@pytest.fixture(scope="module")
def book(run: tuple[dict, Path]) -> dict:
    return run[0]


def A(book: dict, pid: str, name: str) -> np.ndarray:
    """A numeric answer as an array (complex numbers come as [re, im] pairs)."""
    return np.asarray(book[pid]["answer"][name], dtype=float)


def close(x: object, y: object, tol: float = 1e-9) -> None:
    np.testing.assert_allclose(
        np.asarray(x, dtype=float), np.asarray(y, dtype=float), rtol=0, atol=tol
    )


def T(R: object = None, p: object = (0, 0, 0)) -> np.ndarray:
    return mr.RpToTrans(np.eye(3) if R is None else np.asarray(R, float), np.asarray(p, float))


def rev(w: object, q: object) -> np.ndarray:
    """Revolute screw axis (w, -w x q) (book section 4.1.1), by hand."""
    w, q = np.asarray(w, float), np.asarray(q, float)
    return np.r_[w, -np.cross(w, q)]


# ------------------------------------------------------------------------------------- the table


def test_every_part_of_the_table_is_answered(book: dict) -> None:
    for pid, names in TABLE.items():
        assert pid in book, f"{pid} missing from the exercise book"
        missing = set(names) - set(book[pid]["answer"])
        assert not missing, f"{pid}: answer names {missing} missing"


def test_differing_parts_explain_which_value_is_right(book: dict) -> None:
    differs = [pid for pid, e in book.items() if e["status"] == "differs"]
    assert differs
    for pid in differs:
        assert len(book[pid]["note"]) > 40, pid
        assert book[pid]["book"] is not None, pid
    # the known wrong printed solutions are all flagged
    for pid in (
        "3.16a",
        "3.16b",
        "4.3c",
        "5.4a",
        "8.1e",
        "8.9",
        "8.10",
        "8.11",
        "9.1c",
        "11.2a",
        "11.3",
    ):
        assert book[pid]["status"] == "differs", pid


def test_statuses_are_consistent_with_the_printed_values(book: dict) -> None:
    for pid, e in book.items():
        assert (e["book"] is None) == (e["status"] == "no printed value"), pid


# ------------------------------------------------------------------------------------- chapter 3


def test_3_2(book: dict) -> None:
    V_b = 3 * np.array([-1, 0, 0, -0.002, 0, 0])  # 2 mm/rad = 0.002 m/rad along -x_b, 3 rad/s
    close(A(book, "3.2", "V_b"), V_b)
    close(A(book, "3.2", "S_b"), V_b / 3)
    T_sb = mr.TransInv(T(np.array([[0, 0, 1], [0, -1, 0], [1, 0, 0]]).T, [0, 0.02, 0]))
    close(A(book, "3.2", "V_s"), mr.Adjoint(T_sb) @ V_b)
    # S_s from (q_s, s_s, h): q_s = (0, 0.02, 0), s_s = -z_s: v = -s x q + h s = (-0.02, 0, -0.002)
    close(A(book, "3.2", "S_s"), [0, 0, -1, -0.02, 0, -0.002])


def test_3_4(book: dict) -> None:
    s, q = np.array([0, 1, 1]) / R2, np.array([0, 3.0, 0])
    S = mr.ScrewToAxis(q, s, 10)
    close(A(book, "3.4a", "S_c"), S)
    close(A(book, "3.4b", "V_c"), S * R2)
    close(A(book, "3.4c", "expc6"), S * PI / 2)
    close(A(book, "3.4d", "T_cc"), mr.MatrixExp6(mr.VecTose3(S * PI / 2)))
    # (e) moment 10 s + q x (20 s), force 20 s
    close(A(book, "3.4e", "F_c"), np.r_[10 * s + np.cross(q, 20 * s), 20 * s])


def test_3_6_and_3_8(book: dict) -> None:
    close(A(book, "3.6", "S_a"), [0, 0, 1, 1, 2, 0])  # -z x (-2, 1, 0) = (1, 2, 0)
    close(A(book, "3.6", "V_a"), [0, 0, 5, 5, 10, 0])
    R_ab = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]])
    close(A(book, "3.8", "p_b"), R_ab.T @ [1, 2, 3])


def test_3_10(book: dict) -> None:
    S_a = np.array([0, 0, 1, 0, 0, 5.0])
    close(A(book, "3.10a", "S_a"), S_a)
    T_ab = T(np.array([[0, 1, 0], [0, 0, 1], [1, 0, 0]]).T, [0, 3, -2])
    S_b = mr.Adjoint(mr.TransInv(T_ab)) @ S_a
    close(A(book, "3.10b", "S_b"), S_b)
    close(A(book, "3.10b", "S_b"), [0, 1, 0, 0, 5, -3])
    close(A(book, "3.10c", "S_b_se3"), mr.VecTose3(S_b))


def test_3_11(book: dict) -> None:
    w_b = np.array([0, 1.0, 1])
    W = mr.VecToso3(w_b)
    close(A(book, "3.11a", "xdot_b"), np.cross(w_b, [1, 0, 0]))
    close(A(book, "3.11a", "ydot_b"), np.cross(w_b, [0, 1, 0]))
    close(A(book, "3.11a", "zdot_b"), np.cross(w_b, [0, 0, 1]))
    R_eb = np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1.0]])  # Rot(z, -90 deg)
    close(A(book, "3.11b", "omega_e"), R_eb @ w_b)
    close(A(book, "3.11c", "Rdot_eb"), R_eb @ W)
    close(A(book, "3.11d", "omega_b_so3"), W)
    close(A(book, "3.11d", "omega_e_so3"), mr.VecToso3(R_eb @ w_b))


def test_3_12(book: dict) -> None:
    close(A(book, "3.12a", "omega_hat"), [0, 1 / R2, 1 / R2])
    close(A(book, "3.12a", "theta"), R2)
    close(A(book, "3.12a", "R"), mr.MatrixExp3(mr.VecToso3([0, 1, 1])))
    R_bb = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1.0]]) @ np.array(
        [[0, -1 / R2, 1 / R2], [1, 0, 0], [0, 1 / R2, 1 / R2]]
    )  # R_eb^T R_eb'
    close(A(book, "3.12b", "R_bb"), R_bb)
    close(A(book, "3.12b", "theta"), PI)
    # at theta = pi, R + I = 2 w w^T: w is +-(0, sqrt((1 - a)/2), sqrt((1 + a)/2)), a = 1/sqrt 2
    w = A(book, "3.12b", "omega_hat")
    close(np.outer(w, w), (R_bb + np.eye(3)) / 2)


def test_3_13_and_3_14(book: dict) -> None:
    T_tq = np.array([[1, 0, 0, 5], [0, 0, -1, 6], [0, 1, 0, 3], [0, 0, 0, 1.0]])
    T_tc = np.array([[0, 1, 0, 4], [-1, 0, 0, 3], [0, 0, 1, 0], [0, 0, 0, 1.0]])
    close(A(book, "3.13b", "p_cq"), (mr.TransInv(T_tc) @ T_tq)[:3, 3])
    close(A(book, "3.13c", "T_cc"), mr.TransInv(T_tc) @ T(None, [5, 6, 0]))
    V_q = np.array([0, 1, 0, 0, 1, 0.0])  # up is y_q
    T_tq = T(mr.MatrixExp3(mr.VecToso3([PI / 2, 0, 0])), [10, 5, 5])
    close(A(book, "3.14a", "V_q"), V_q)
    close(A(book, "3.14a", "V_t"), mr.Adjoint(T_tq) @ V_q)
    close(
        A(book, "3.14b", "V_h"),
        mr.Adjoint(mr.TransInv(T(None, [0, 10, 10]))) @ mr.Adjoint(T_tq) @ V_q,
    )


def test_3_15(book: dict) -> None:
    T_wb, T_wc = T(None, [2, 0, 1]), T(np.diag([-1.0, -1, 1]), [1, 2, 2])
    S_b, th = mr.AxisAng6(mr.se3ToVec(mr.MatrixLog6(mr.TransInv(T_wb) @ T_wc)))
    close(A(book, "3.15a", "S_b"), S_b)
    close(A(book, "3.15a", "theta"), th)
    close(A(book, "3.15c", "S_w"), mr.Adjoint(T_wb) @ S_b)
    close(A(book, "3.15c", "S_w"), [0, 0, 1, 1, -1.5, 1 / PI])


def test_3_16_with_g_981(book: dict) -> None:
    f_b = np.array([-100, 0, -50 * 9.81])
    close(A(book, "3.16a", "F_b"), np.r_[0, 0, 0, f_b])
    R_tb = np.array([[0, 1, 0], [-1, 0, 0], [0, 0, 1.0]])
    f_t = R_tb @ f_b
    close(A(book, "3.16b", "F_t"), np.r_[np.cross([2, 1, 3], f_t), f_t])  # m_t = p_tb x f_t
    close(A(book, "3.16b", "F_t"), [-790.5, 981, 200, 0, 100, -490.5])


# ------------------------------------------------------------------------------------- chapter 4


def _check_chain(
    book: dict, pid_M: str, pid_S: str, M: np.ndarray, S: np.ndarray, tol: float = 1e-9
) -> None:
    close(A(book, pid_M, "M"), M, tol)
    close(A(book, pid_S, "S_list"), S, tol)


def test_4_1(book: dict) -> None:
    L1, L2, L3, L4 = 0.34, 0.4, 0.4, 0.15
    z, x = [0, 0, 1], [1, 0, 0]
    S = np.array(
        [
            rev(z, [0, 0, 0]),
            rev(x, [0, 0, L1]),
            rev(z, [0, 0, 0]),
            rev(x, [0, 0, L1 + L2]),
            rev(z, [0, 0, 0]),
            rev(x, [0, 0, L1 + L2 + L3]),
            rev(z, [0, 0, 0]),
        ]
    ).T
    M = T(None, [0, 0, L1 + L2 + L3 + L4])
    _check_chain(book, "4.1", "4.1", M, S)
    close(A(book, "4.1", "B_list"), mr.Adjoint(mr.TransInv(M)) @ S)


def test_4_2(book: dict) -> None:
    y, z = [0, 1, 0], [0, 0, 1]
    S = np.array(
        [rev(y, [0, 0, 0]), rev(z, [0, 275.5, 0]), rev(z, [0, 685.5, 0]), rev(y, [0, 992.8, -9.8])]
    ).T
    close(A(book, "4.2a", "M"), T(None, [0, 992.8, -9.8]))
    close(A(book, "4.2b", "S_list"), S)


def test_4_3_sawyer(book: dict) -> None:
    x, y, z, h = [1, 0, 0], [0, 1, 0], [0, 0, 1], 317.0
    S = np.array(
        [
            rev(z, [0, 0, 0]),
            rev(y, [83.87, 0, h]),
            rev(x, [0, 192.5, h]),
            rev([0, -1, 0], [483.87, 0, h]),
            rev(x, [0, 24, h]),
            rev(y, [883.87, 0, h]),
            rev(x, [0, 160.3, h]),
        ]
    ).T
    M = np.array([[0, 0, 1, 1003.9], [1, 0, 0, 160.3], [0, 1, 0, 317.0], [0, 0, 0, 1]])
    close(A(book, "4.3b", "M"), M)
    close(A(book, "4.3c", "S_list"), S)
    B = mr.Adjoint(mr.TransInv(M)) @ S
    close(A(book, "4.3c", "B_list"), B)
    close(B[:, 2], [0, 0, 1, 0, -32.2, 0])  # the printed column 3 has -32.2 in the v_x row: a typo
    th = [0, PI / 2, 0, PI / 2, 0, PI / 2, 0]
    close(A(book, "4.3d", "T"), mr.FKinSpace(M, S, th))
    close(A(book, "4.3d", "T"), mr.FKinBody(M, B, th))


def test_4_4_da_vinci(book: dict) -> None:
    x, z = [1, 0, 0], [0, 0, 1]
    S = np.array(
        [
            rev(z, [0, 0, 0]),
            rev(z, [12, 0, 0]),
            rev(x, [0, 0, 45]),
            rev([-1, 0, 0], [0, 0, 75]),
            rev([-1, 0, 0], [0, 0, 50]),
            rev(z, [10, 0, 0]),
        ]
    ).T
    M = T(None, [10, 0, 90])
    _check_chain(book, "4.4b", "4.4c", M, S)
    close(A(book, "4.4c", "T"), mr.FKinSpace(M, S, [0, PI / 4, 0, PI / 4, 3 * PI / 4, PI / 2]))


# ------------------------------------------------------------------------------------- chapter 5


def _mu2(J: np.ndarray) -> float:
    lam = np.linalg.eigvalsh(J @ J.T)
    return float(lam.max() / lam.min())


def test_5_1_iiwa(book: dict) -> None:
    M, S = np.asarray(book["4.1"]["answer"]["M"]), np.asarray(book["4.1"]["answer"]["S_list"])
    B = mr.Adjoint(mr.TransInv(M)) @ S
    z7 = np.zeros(7)
    close(A(book, "5.1a", "J_s"), mr.JacobianSpace(S, z7))
    close(A(book, "5.1b", "J_b"), mr.JacobianBody(B, z7))
    assert book["5.1c"]["answer"]["rank"] == np.linalg.matrix_rank(mr.JacobianSpace(S, z7)) == 3
    th = np.arange(1, 8) * PI / 16
    for pid, J in (("5.1d", mr.JacobianSpace(S, th)), ("5.1e", mr.JacobianBody(B, th))):
        close(A(book, pid, "J_s" if pid == "5.1d" else "J_b"), J)
        close(A(book, pid, "tau"), J.T @ np.ones(6))
        assert book[pid]["answer"]["mu2_angular"] == pytest.approx(_mu2(J[:3]), rel=1e-9)
        assert book[pid]["answer"]["mu2_linear"] == pytest.approx(_mu2(J[3:]), rel=1e-9)
    assert book["5.1d"]["answer"]["mu2_linear"] == pytest.approx(
        30.5, abs=0.05
    )  # printed, 3 digits


def test_5_3_rpr(book: dict) -> None:
    # v_i = -omega x q_i for joints 1 and 3 (omega = x_b), joint 2 along (q3 - q1)/|q3 - q1|
    q1, q3 = np.array([0, -5, -7.0]), np.array([0, -1, -3.0])
    d = (q3 - q1) / np.linalg.norm(q3 - q1)
    J = np.array([rev([1, 0, 0], q1), np.r_[0, 0, 0, d], rev([1, 0, 0], q3)]).T
    close(A(book, "5.3", "J_b"), J)


def test_5_4_pick_and_place(book: dict) -> None:
    M = T(None, [0.40, 0, 0.07])  # aligned with {s}: R = I (the printed M's 0 is a typo)
    z, x = [0, 0, 1], [1, 0, 0]
    S = np.array(
        [
            np.r_[0, 0, 0, z],
            rev(z, [0, 0, 0]),
            rev(z, [0.15, 0, 0]),
            np.r_[0, 0, 0, x],
            np.r_[0, 0, 0, 0, 0, -1],
            rev(z, [0.40, 0, 0]),
        ]
    ).T
    close(A(book, "5.4a", "M"), M)
    close(A(book, "5.4b", "S_list"), S)
    close(A(book, "5.4c", "J_b"), mr.Adjoint(mr.TransInv(M)) @ S)
    close(A(book, "5.4d", "tau"), -S.T @ [0, 0, 0, 5, 10, 0])  # J_s(0) = S_list; resist: -J^T F
    close(A(book, "5.4e", "J_s"), mr.JacobianSpace(S, [10, PI / 4, -PI / 4, 2, 2, 0]))


# ------------------------------------------------------------------------------------- chapter 6


def test_6_3_dressing_assistant(book: dict) -> None:
    target = np.array([[0, 0, 1, 0.15], [0, -1, 0, 0], [1, 0, 0, 0.3], [0, 0, 0, 1.0]])
    assert book["6.3b"]["answer"]["reachable"] is False
    # the left shoulder is at (0.3, 0, 0.3); the wrist centre 0.06 behind {b} is 0.21 m away,
    # below the reach limit |u| - |f| of the elbow (u = (0.045, 0, 0.55), f = (-0.045, 0, 0.3))
    wrist = target[:3, 3] - 0.06 * target[:3, 2]
    assert np.linalg.norm(wrist - [0.3, 0, 0.3]) < np.hypot(0.045, 0.55) - np.hypot(0.045, 0.3)
    c = book["6.3c"]["answer"]
    assert c["reachable"] is True
    L1, L2, L3, W1 = 0.55, 0.3, 0.06, 0.045
    B = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L1 + L2 + L3, 0, 0],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L2 + L3, 0, W1],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L3, 0, 0],
            [0, 0, 1, 0, 0, 0.0],
        ]
    ).T
    M = T(np.diag([-1.0, -1, 1]), [-0.3, 0, 0.3]) @ T(None, [0, 0, L1 + L2 + L3])
    close(mr.FKinBody(M, B, c["theta"]), target, 1e-8)
    close(c["T_reached"], target, 1e-8)


# ------------------------------------------------------------------------------------- chapter 8

t = sp.Symbol("t")


def _euler_lagrange(L_of: object, n: int) -> tuple[list, list, list, list]:
    """tau_i = d/dt dL/d qdot_i - dL/d q_i with q_i(t) SymPy functions of time (independent of
    mrkit.symbolic, which works on plain symbols and the chain rule), returned in plain symbols."""
    qf = [sp.Function(f"q{i}")(t) for i in range(1, n + 1)]
    L = L_of(qf, [f.diff(t) for f in qf])  # type: ignore[operator]
    tau = [sp.diff(sp.diff(L, f.diff(t)), t) - sp.diff(L, f) for f in qf]
    th = sp.symbols(f"theta1:{n + 1}")
    dth = sp.symbols(f"dtheta1:{n + 1}")
    ddth = sp.symbols(f"ddtheta1:{n + 1}")
    sub = {}
    for f, _, b, c in zip(qf, th, dth, ddth):
        sub[f.diff(t, 2)] = c
        sub[f.diff(t)] = b
    out = [e.subs(sub) for e in tau]
    out = [e.subs(dict(zip(qf, th))) for e in out]
    return out, list(th), list(dth), list(ddth)


def _sym(s: object) -> sp.Expr:
    """A JSON answer (string or nested list of strings) as SymPy (plain symbols)."""
    if isinstance(s, list):
        return sp.Matrix([[sp.sympify(e) for e in row] for row in s])
    return sp.sympify(s)


def zero(e: sp.Expr) -> bool:
    d = sp.simplify(e)
    return bool(d == 0 or (getattr(d, "is_Matrix", False) and d.is_zero_matrix))


def test_8_1_rp_robot(book: dict) -> None:
    L1, m1, m2, I1, I2, g = sp.symbols("L1 m1 m2 I1 I2 g")

    def lag(q: list, dq: list) -> sp.Expr:
        x2, y2 = q[1] * sp.cos(q[0]), q[1] * sp.sin(q[0])
        K = (
            (I1 + m1 * L1**2) * dq[0] ** 2 / 2
            + m2 * (x2.diff(t) ** 2 + y2.diff(t) ** 2) / 2
            + I2 * dq[0] ** 2 / 2
        )
        return K - m1 * g * L1 * sp.sin(q[0]) - m2 * g * y2

    tau, (t1, t2), dq, ddq = _euler_lagrange(lag, 2)
    tau = sp.Matrix(tau)
    M = tau.jacobian(ddq)
    gv = tau.subs({**dict.fromkeys(dq, 0), **dict.fromkeys(ddq, 0)})
    c = sp.expand(tau - M * sp.Matrix(ddq) - gv)
    f = book["8.1f"]["answer"]
    assert zero(_sym(f["M"]) - M) and zero(_sym(f["c"]) - c) and zero(_sym(f["g"]) - gv)
    # (h) Lambda = J^-T M J^-1 at theta1 = 0, J of (x2, y2) = theta2 (cos theta1, sin theta1)
    J = sp.Matrix([t2 * sp.cos(t1), t2 * sp.sin(t1)]).jacobian([t1, t2])
    Lam = (J.inv().T * M * J.inv()).subs(t1, 0)
    assert zero(_sym(book["8.1h"]["answer"]["Lambda"]) - Lam)
    assert zero(
        _sym(book["8.1h"]["answer"]["Lambda"])
        - sp.diag(m2, (I1 + I2 + m1 * L1**2 + m2 * t2**2) / t2**2)
    )
    # (e) the printed tau2 = -m2 theta2 ddtheta1 is wrong: tau2 = -m2 theta2 dtheta1^2
    e, *_ = _euler_lagrange(lambda q, dq: m2 * q[1] ** 2 * dq[0] ** 2 / 2, 2)
    assert zero(_sym(book["8.1e"]["answer"]["tau2"]) - e[1]) and zero(e[1] + m2 * t2 * dq[0] ** 2)


def test_8_3_and_8_7(book: dict) -> None:
    m = sp.Symbol("m")
    tau, (t1, t2), dq, ddq = _euler_lagrange(lambda q, d: m * d[0] * d[1] * sp.cos(q[1]), 2)
    a = book["8.3a"]["answer"]
    assert zero(_sym(a["tau1"]) - tau[0]) and zero(_sym(a["tau2"]) - tau[1])
    tau = sp.Matrix(tau)
    M = tau.jacobian(ddq)
    b = book["8.3b"]["answer"]
    assert zero(_sym(b["M"]) - M)
    assert zero(_sym(b["c"]) - (tau - M * sp.Matrix(ddq)))  # no gravity term: g = 0
    assert zero(_sym(b["g"]))
    tau, *_ = _euler_lagrange(lambda q, d: d[0] * d[1] + d[1] ** 2 * sp.cos(q[1]), 2)
    assert zero(_sym(book["8.7a"]["answer"]["tau1"]) - tau[0])
    assert zero(_sym(book["8.7b"]["answer"]["tau2"]) - tau[1])


def test_8_9_quadcopter_pendulum(book: dict) -> None:
    xq, yq, thq, thr, dxq, dyq, dthq, dthr, mq, mr_, Iq, Ir, l, g = sp.symbols(
        "x_q y_q theta_q theta_r dx_q dy_q dtheta_q dtheta_r m_q m_r I_q I_r l g"
    )
    # the rod's centre at (x_q + l cos theta_r, y_q + l sin theta_r); gravity g down (-y)
    K = (
        mq * (dxq**2 + dyq**2)
        + Iq * dthq**2
        + Ir * dthr**2
        + mr_ * ((dxq - l * sp.sin(thr) * dthr) ** 2 + (dyq + l * sp.cos(thr) * dthr) ** 2)
    ) / 2
    P = g * (mq * yq + mr_ * (yq + l * sp.sin(thr)))
    ans = book["8.9"]["answer"]
    assert zero(_sym(ans["K"]) - K) and zero(_sym(ans["P"]) - P) and zero(_sym(ans["L"]) - (K - P))


def test_8_11_newton_euler_equals_lagrange(book: dict) -> None:
    L1, L2, m1, m2, g = sp.symbols("L1 L2 m1 m2 g")

    def lag(q: list, dq: list) -> sp.Expr:  # point masses at the link ends, gravity along -y
        x1, y1 = L1 * sp.cos(q[0]), L1 * sp.sin(q[0])
        x2, y2 = x1 + L2 * sp.cos(q[0] + q[1]), y1 + L2 * sp.sin(q[0] + q[1])
        K = (
            m1 * (x1.diff(t) ** 2 + y1.diff(t) ** 2) + m2 * (x2.diff(t) ** 2 + y2.diff(t) ** 2)
        ) / 2
        return K - g * (m1 * y1 + m2 * y2)

    tau, *_ = _euler_lagrange(lag, 2)
    a = book["8.11"]["answer"]
    assert zero(_sym(a["tau1"]) - tau[0]) and zero(_sym(a["tau2"]) - tau[1])


def test_8_6_and_8_10_inertias(book: dict) -> None:
    close(A(book, "8.6", "G_b"), np.diag([90, 45, 45, 10, 10, 10.0]), 1e-12)  # m r^2, m r^2 / 2
    # centre of mass at z = (2 * 1 + 1 * 3) / 3 = 5/3; parallel axes with offsets 2/3 and 4/3
    Ixx = 2 * 4 / 6 + 2 * (2 / 3) ** 2 + 2 / 5 + 1 * (4 / 3) ** 2
    Izz = 2 * 4 / 6 + 2 / 5
    close(A(book, "8.10", "G_b"), np.diag([Ixx, Ixx, Izz, 3, 3, 3]), 1e-12)
    assert Ixx == pytest.approx(4.4)


# ------------------------------------------------------------------------------------- chapter 9


def test_9_2_quintic(book: dict) -> None:
    # s(1) = 1/2, s'(1) = 3/4, s''(1) = 0, s(2) = 1, s'(2) = s''(2) = 0, solved for a0..a5
    r = lambda tt, k: [
        np.prod(range(j - k + 1, j + 1)) * tt ** (j - k) if j >= k else 0 for j in range(6)
    ]
    Amat = np.array([r(1, 0), r(2, 0), r(1, 1), r(2, 1), r(1, 2), r(2, 2)], float)
    a = np.linalg.solve(Amat, [0.5, 1, 0.75, 0, 0, 0])
    close(A(book, "9.2", "coefficients"), a, 1e-9)
    close(a, [-3, 12, -18, 14, -21 / 4, 3 / 4], 1e-9)  # the printed quintic is right


def test_9_5_and_9_6(book: dict) -> None:
    a, s = sp.symbols("a s", positive=True)
    sdot = sp.sympify(book["9.5"]["answer"]["sdot"], locals={"a": a, "s": s})
    assert zero(sdot - sp.sqrt(2 * a * s))
    assert zero(sdot.subs({a: 3, s: 5}) - sp.sqrt(30))
    # 9.6: -10 <= m_i sddot + c_i sdot^2 + g_i <= 10 at sdot = 2, m = (1, -1), c = (3, -3), g = (0, 5)
    m, c, g = np.array([1, -1.0]), np.array([3, -3.0]), np.array([0, 5.0])
    lo = np.minimum((-10 - c * 4 - g) / m, (10 - c * 4 - g) / m)
    hi = np.maximum((-10 - c * 4 - g) / m, (10 - c * 4 - g) / m)
    ans = book["9.6a"]["answer"]
    close([ans["L1"], ans["U1"], ans["L2"], ans["U2"]], [lo[0], hi[0], lo[1], hi[1]])
    b = book["9.6b"]["answer"]
    assert b["feasible"] is True
    close([b["sddot_min"], b["sddot_max"]], [lo.max(), hi.min()])


def test_9_1_trajectories(book: dict) -> None:
    r = 1 / R2
    Xs = np.array([[r, 0, r, -0.2], [-r, 0, r, 0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])
    Xe = np.array([[-r, 0, r, -0.2], [-r, 0, -r, -0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])
    close(A(book, "9.1a", "T_list"), mr.CartesianTrajectory(Xs, Xe, 5, 11, 3), 1e-9)
    close(A(book, "9.1b", "T_list"), mr.ScrewTrajectory(Xs, Xe, 5, 11, 3), 1e-9)
    c = book["9.1c"]["answer"]
    # Both feasible (the printed "screw leaves the workspace" is wrong for this WAM): the wrist
    # centre, 0.06 behind {b}, stays inside the shell the elbow allows around the shoulder.
    lo, hi = (
        np.hypot(0.045, 0.55) - np.hypot(0.045, 0.3),
        np.hypot(0.045, 0.55) + np.hypot(0.045, 0.3),
    )
    for Ts in (mr.CartesianTrajectory(Xs, Xe, 5, 11, 3), mr.ScrewTrajectory(Xs, Xe, 5, 11, 3)):
        d = [np.linalg.norm(X[:3, 3] - 0.06 * X[:3, 2]) for X in Ts]
        assert lo < min(d) and max(d) < hi
    assert c["feasible_cartesian"] is True and c["feasible_screw"] is True
    # the joint angles found reach the Cartesian poses (reference FK of the WAM, Example 4.6)
    L1, L2, L3, W1 = 0.55, 0.3, 0.06, 0.045
    B = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L1 + L2 + L3, 0, 0],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L2 + L3, 0, W1],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L3, 0, 0],
            [0, 0, 1, 0, 0, 0.0],
        ]
    ).T
    Ms = T(None, [0, 0, L1 + L2 + L3])
    for th, X in zip(c["theta_cartesian"], mr.CartesianTrajectory(Xs, Xe, 5, 11, 3)):
        close(mr.FKinBody(Ms, B, th), X, 1e-6)


# ------------------------------------------------------------------------------------- chapter 11


def test_11_2_and_11_3(book: dict) -> None:
    a = book["11.2a"]["answer"]
    assert a["e_ss"] == pytest.approx(0.088)  # not the printed 0.88
    assert a["overshoot_percent"] == pytest.approx(100 * (0.360 + 0.088) / (1 - 0.088))
    b = book["11.3"]["answer"]
    assert b["homogeneous"] is True and b["stable"] is False
    got = np.array([complex(re, im) for re, im in b["roots"]])
    expect = np.roots([1, 2, 1, 2, 4, 2])
    assert np.allclose(np.sort_complex(got), np.sort_complex(expect), atol=1e-6)
    assert np.min(np.abs(got + 2 ** (1 / 3))) < 1e-6 and np.min(np.abs(got + np.sqrt(2))) > 0.1


def test_11_4_velocity_control(book: dict) -> None:
    a = book["11.4"]["answer"]
    t = np.asarray(a["t"])
    # P: e' + kp e = 1 (theta_d' = 1), e(0) = -0.2; the simulation is explicit Euler, dt = 1e-3
    kp = 20.0
    close(a["theta_e_P"], 1 / kp + (-0.2 - 1 / kp) * np.exp(-kp * t), 5e-3)
    assert a["e_ss_P"] == pytest.approx(1 / kp)
    # PI: e'' + kp e' + ki e = 0, e(0) = -0.2, e'(0) = 1 - kp e(0) = 5
    ki = 200.0
    wn, z = np.sqrt(ki), kp / (2 * np.sqrt(ki))
    wd = wn * np.sqrt(1 - z * z)
    c2 = (5.0 + z * wn * -0.2) / wd
    close(
        a["theta_e_PI"], np.exp(-z * wn * t) * (-0.2 * np.cos(wd * t) + c2 * np.sin(wd * t)), 5e-3
    )
    assert a["e_ss_PI"] == 0


def test_11_5(book: dict) -> None:
    # (s + 4/0.1)^2 = s^2 + 80 s + 1600
    assert book["11.5c"]["answer"]["kp"] == pytest.approx(1600) and book["11.5c"]["answer"][
        "kd"
    ] == pytest.approx(80)
    e = book["11.5e"]["answer"]
    # (s + a)^2 (s + b) = s^3 + 80 s^2 + 1600 s + k_i: b = 80 - 2a, a^2 + 2ab = 1600 -> 3a^2 - 160a
    # + 1600 = 0, a = 40/3 (a = 40 gives b = 0), b = 160/3, k_i = a^2 b
    a_ = 40 / 3
    assert e["double_root"] == pytest.approx(-a_) and e["third_root"] == pytest.approx(
        -(80 - 2 * a_)
    )
    assert e["ki_double_root"] == pytest.approx(a_**2 * (80 - 2 * a_))
    # (s + a)(s^2 + w^2): a = 80, w^2 = 1600, k_i = a w^2 = 128000
    assert e["ki_marginal"] == pytest.approx(128000)
    got = np.array([complex(re, im) for re, im in e["marginal_roots"]])
    assert np.allclose(
        np.sort_complex(got), np.sort_complex(np.roots([1, 80, 1600, 128000])), atol=1e-6
    )


# ------------------------------------------------------------------------------------- figures


def test_plots_are_written_headless(run: tuple[dict, Path]) -> None:
    import matplotlib.image as mpimg

    book, outdir = run
    for name in PLOTS.values():
        path = outdir / name
        assert path.exists(), name
        assert path.stat().st_size > 10_000, name
        img = mpimg.imread(path)
        h, w = img.shape[:2]
        assert 300 <= h <= 2000 and 300 <= w <= 2000, (name, img.shape)
        # not a blank canvas: a good share of pixels differ from the background
        assert (np.abs(img[..., :3] - img[0, 0, :3]).sum(axis=-1) > 0.1).mean() > 0.01, name
    written = {p.name for p in outdir.glob("*.png")}
    assert set(PLOTS.values()) <= written
