"""Chapter 9: trajectory generation. Time scalings, Cartesian and screw paths, motion cones.

A path X(s), s in [0, 1], under a time scaling s(t): the screw path X(s) = X_start
exp(log(X_start^-1 X_end) s) (eq. 9.4) or the decoupled Cartesian path with a straight-line
position and R(s) = R_start exp(log(R_start^T R_end) s) (eqs. 9.5, 9.6). The cubic time scaling
s = 3 (t/T)^2 - 2 (t/T)^3 (eq. 9.9). Along a path, the dynamics m(s) sddot + c(s) sdot^2 + g(s) = tau
with tau_min <= tau <= tau_max bound sddot to the motion cone [L, U] (eqs. 9.34 to 9.36).
"""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np

from mrkit import robots, so3, trajectory

from ._registry import Answer, omit, part, plot

# ---- 9.1: Cartesian and screw trajectories for the WAM ------------------------------------------
_r = 1 / np.sqrt(2)
X_START = np.array([[_r, 0, _r, -0.2], [-_r, 0, _r, 0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])
X_END = np.array([[-_r, 0, _r, -0.2], [-_r, 0, -_r, -0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])
T_TOTAL, N_POSES = 5.0, 11  # 11 poses, cubic time scaling, 5 s


@cache
def _trajectories() -> dict[str, Any]:
    scaling = trajectory.cubic(T_TOTAL)
    t = np.linspace(0.0, T_TOTAL, N_POSES)
    return {
        "t": t,
        "cartesian": trajectory.cartesian_trajectory(X_START, X_END, scaling, t),
        "screw": trajectory.screw_trajectory(X_START, X_END, scaling, t),
    }


@part("9.1a", "WAM: Cartesian trajectory, 11 poses, cubic time scaling, T = 5 s")
def ex_9_1a() -> Answer:
    tr = _trajectories()
    return {"t": tr["t"], "T_list": tr["cartesian"].poses}


@part("9.1b", "WAM: screw trajectory, 11 poses, cubic time scaling, T = 5 s")
def ex_9_1b() -> Answer:
    tr = _trajectories()
    return {"t": tr["t"], "T_list": tr["screw"].poses}


def _follow(poses: np.ndarray) -> tuple[bool, np.ndarray, list[float]]:
    """IK along the poses, each from the previous solution (the first from a free search)."""
    arm = robots.wam7()  # the WAM of section 4.1.3 with {s} at its base
    theta, thetas, errors, ok = None, [], [], True
    for X in poses:
        r = arm.ik(X, theta)
        ok = ok and bool(r.converged)
        errors.append(float(r.position_error))
        theta = r.theta
        thetas.append(r.theta)
    return ok, np.array(thetas), errors


@part(
    "9.1c",
    "WAM: can the arm follow both trajectories (IK from pose to pose)?",
    book={"feasible_cartesian": True, "feasible_screw": False},
    note="The printed 'the screw trajectory leaves the workspace' does not hold for the WAM of "
    "section 4.1.3 (joint limits ignored, as the exercise says): joints 1-3 and 5-7 meet in "
    "points (shoulder and wrist), so a pose is reachable iff the wrist centre is between "
    "0.248 and 0.855 m from the shoulder, and along the screw path it stays 0.456-0.471 m "
    "away (the Cartesian path: 0.471-0.477 m). IK converges at every pose of both paths "
    "(mrkit, and the reference IKinBody from the previous solution): both are feasible.",
)
def ex_9_1c() -> Answer:
    tr = _trajectories()
    ok_c, th_c, err_c = _follow(tr["cartesian"].poses)
    ok_s, th_s, err_s = _follow(tr["screw"].poses)
    return {
        "feasible_cartesian": ok_c,
        "feasible_screw": ok_s,
        "theta_cartesian": th_c,
        "position_error_screw": err_s,  # nonzero where a path would leave the workspace
        # Why: the distance from the shoulder (joints 1-3) to the wrist centre (L3 behind {b})
        # depends on theta_4 only, so it must lie in [|u| - |f|, |u| + |f|] (elbow offsets u, f).
        "wrist_distance_cartesian": _wrist_distance(tr["cartesian"].poses),
        "wrist_distance_screw": _wrist_distance(tr["screw"].poses),
        "wrist_distance_reachable": _WRIST_RANGE,
    }


_L1, _L2, _L3, _W1 = 0.55, 0.3, 0.06, 0.045  # the WAM of section 4.1.3
_u, _f = np.array([_W1, 0, _L1]), np.array([-_W1, 0, _L2])
_WRIST_RANGE = [np.linalg.norm(_u) - np.linalg.norm(_f), np.linalg.norm(_u) + np.linalg.norm(_f)]


def _wrist_distance(poses: np.ndarray) -> np.ndarray:
    return np.linalg.norm(poses[:, :3, 3] - _L3 * poses[:, :3, 2], axis=-1)


def _plot_poses(kind: str) -> Any:
    from matplotlib.figure import Figure

    tr = _trajectories()
    t = np.linspace(0.0, T_TOTAL, 201)
    fine = getattr(trajectory, f"{kind}_trajectory")(
        X_START, X_END, trajectory.cubic(T_TOTAL), t
    ).poses
    coarse = tr[kind].poses
    fig = Figure(figsize=(10, 4))
    ax1, ax2 = fig.subplots(1, 2)
    for k, name in enumerate("xyz"):
        ax1.plot(t, fine[:, k, 3], color=f"C{k}", label=name)
        ax1.plot(tr["t"], coarse[:, k, 3], "o", color=f"C{k}", ms=4)
    w_fine, w_coarse = so3.log(fine[:, :3, :3]), so3.log(coarse[:, :3, :3])
    for k in range(3):
        ax2.plot(t, w_fine[:, k], color=f"C{k}", label=f"omega_hat theta {k + 1}")
        ax2.plot(tr["t"], w_coarse[:, k], "o", color=f"C{k}", ms=4)
    ax1.set(xlabel="t (s)", ylabel="position (m)", title=f"9.1: {kind} trajectory, (x, y, z)")
    ax2.set(
        xlabel="t (s)", ylabel="rad", title=f"9.1: {kind} trajectory, exponential coordinates of R"
    )
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend()
    fig.tight_layout()
    return fig


@plot("9.1a", "9.1a_cartesian_trajectory.png")
def plot_9_1a() -> Any:
    return _plot_poses("cartesian")


@plot("9.1b", "9.1b_screw_trajectory.png")
def plot_9_1b() -> Any:
    return _plot_poses("screw")


# ---- 9.2: cubic on [0, 1], then a quintic on [1, 2] ---------------------------------------------
@part(
    "9.2",
    "Cubic switching to a quintic at t = 1: the quintic's coefficients a0..a5",
    book={"coefficients": [-3, 12, -18, 14, -21 / 4, 3 / 4]},
    rtol=0,
    atol=1e-9,
)
def ex_9_2() -> Answer:
    # The cubic 3 (t/2)^2 - 2 (t/2)^3 (T = 2) gives s(1) = 1/2, sdot(1) = 3/4, sddot(1) = 0.
    cubic = trajectory.cubic(2.0)
    start = cubic.evaluate(1.0)  # (s, sdot, sddot) at t = 1

    # Rows d^k/dt^k (a0 + a1 t + ... + a5 t^5) at t = 1 and t = 2, k = 0, 1, 2, as the exercise asks.
    def row(t: float, k: int) -> list[float]:
        return [
            float(np.prod(np.arange(j - k + 1, j + 1))) * t ** (j - k) if j >= k else 0.0
            for j in range(6)
        ]

    A = np.array([row(1, 0), row(2, 0), row(1, 1), row(2, 1), row(1, 2), row(2, 2)])
    b = np.array([start[0], 1.0, start[1], 0.0, start[2], 0.0])  # at rest at s = 1 at t = 2
    a = np.linalg.solve(A, b)
    # The same quintic from mrkit's Hermite solve, joined to the cubic: s(t) on [0, 2].
    s = trajectory.piecewise(
        trajectory.polynomial(0.0, 1.0, [0.0, 0.0], start[:2]),
        trajectory.polynomial(1.0, 2.0, start, [1.0, 0.0, 0.0]),
    )
    t = np.array([1.0, 1.25, 1.5, 1.75, 2.0])
    return {
        "coefficients": a,
        "start_at_1": start,
        "t": t,
        "s": s(t),
        "s_from_coefficients": np.polyval(a[::-1], t),
    }


omit("9.3", "the four time scalings are given only by a figure (Figure 9.1)")
omit("9.4", "a sketch of a bounded-jerk time scaling")


@part(
    "9.5",
    "The first trapezoidal segment s = a t^2 / 2 as sdot(s)",
    book=lambda: _sym95("sqrt(2*a*s)"),
)
def ex_9_5() -> Answer:
    import sympy as sp

    a, s, t = sp.symbols("a s t", positive=True)
    # s = a t^2 / 2 and sdot = a t: eliminate t.
    (t_of_s,) = sp.solve(sp.Eq(s, a * t**2 / 2), t)
    return {"sdot": sp.simplify(sp.diff(a * t**2 / 2, t).subs(t, t_of_s))}


def _sym95(expr: str) -> dict[str, Any]:
    import sympy as sp

    a, s = sp.symbols("a s", positive=True)
    return {"sdot": sp.sympify(expr, locals={"a": a, "s": s})}


# ---- 9.6: motion cone at (s, sdot) = (0.5, 2) -----------------------------------------------------
_M96, _C96, _G96 = [1, -1], [3, -3], [0, 5]
_TAU = 10.0


def _cone() -> Any:
    return trajectory.motion_cone(_M96, _C96, _G96, [-_TAU, -_TAU], [_TAU, _TAU], sdot=2.0)


@part(
    "9.6a",
    "Bounds on sddot from each joint at (s, sdot) = (0.5, 2), |tau_i| <= 10",
    book={"L1": -22, "U1": -2, "L2": -17, "U2": 3},
    rtol=0,
    atol=1e-12,
)
def ex_9_6a() -> Answer:
    mc = _cone()
    (L1, L2), (U1, U2) = mc.lower_joint, mc.upper_joint
    return {"L1": L1, "U1": U1, "L2": L2, "U2": U2}


@part(
    "9.6b",
    "Can the robot stay on the path? The feasible sddot (the motion cone)",
    book={"feasible": True, "sddot_min": -17, "sddot_max": -2},
    rtol=0,
    atol=1e-12,
)
def ex_9_6b() -> Answer:
    mc = _cone()  # L = max L_i, U = min U_i
    return {"feasible": mc.feasible, "sddot_min": mc.L, "sddot_max": mc.U}


@plot("9.6b", "9.6b_motion_cone.png")
def plot_9_6b() -> Any:
    from matplotlib.figure import Figure

    mc = _cone()
    s0, sd0 = 0.5, 2.0
    fig = Figure(figsize=(6.5, 5))
    ax = fig.add_subplot()
    # In the (s, sdot) plane the state moves along (sdot, sddot): the cone spans sddot in [L, U].
    h = 0.05
    for sdd, lab in ((mc.L, f"L = {mc.L:g}"), (mc.U, f"U = {mc.U:g}")):
        ax.annotate(
            "", (s0 + h * sd0, sd0 + h * sdd), (s0, sd0), arrowprops=dict(arrowstyle="->", lw=1.5)
        )
        ax.text(s0 + 1.05 * h * sd0, sd0 + 1.05 * h * sdd, lab)
    fan = np.linspace(mc.L, mc.U, 30)
    ax.fill(
        np.r_[s0, s0 + h * sd0 * np.ones_like(fan)],
        np.r_[sd0, sd0 + h * fan],
        alpha=0.3,
        label="motion cone",
    )
    ax.plot(s0, sd0, "ko")
    ax.set(xlim=(0.4, 0.7), ylim=(0.9, 2.4), xlabel="s", ylabel="sdot",
           title="9.6(b): the motion cone at (s, sdot) = (0.5, 2)")  # fmt: skip
    ax.grid(True, alpha=0.3)
    ax.legend()
    return fig


omit("9.7", "the time-optimal time scaling is given only by a figure (Figure 9.3)")
