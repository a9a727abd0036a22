"""Mobile-robot timings (book chapter 13), not a test: run with `python benchmarks/mobile.py`.

1. One youBot control step, ``next_state`` + ``feedback_control`` with the speeds from J_e^+,
   in mrkit (one call each, computed in the Rust core) beside the straightforward NumPy version
   written with the reference ``modern_robotics`` package, as the book's capstone code does.
2. One Reeds-Shepp query (the shortest length) in mrkit, in OMPL (``ReedsSheppStateSpace.distance``)
   and in a plain-Python port of the same formulas (Reeds & Shepp 1990, 8.1-8.11).

Each pair is also checked for agreement on the same inputs.
"""

from __future__ import annotations

import math
import time

import modern_robotics as mr
import numpy as np

import mrkit.mobile as mob

R, L, W = 0.0475, 0.235, 0.15
F = (
    R
    / 4
    * np.array(
        [[-1 / (L + W), 1 / (L + W), 1 / (L + W), -1 / (L + W)], [1, 1, 1, 1], [-1, 1, -1, 1]]
    )
)
F6 = np.vstack([np.zeros((2, 4)), F, np.zeros((1, 4))])
T_B0 = np.array([[1, 0, 0, 0.1662], [0, 1, 0, 0], [0, 0, 1, 0.0026], [0, 0, 0, 1.0]])
M_0E = np.array([[1, 0, 0, 0.033], [0, 1, 0, 0], [0, 0, 1, 0.6546], [0, 0, 0, 1.0]])
BLIST = np.array(
    [
        [0, 0, 1, 0, 0.033, 0],
        [0, -1, 0, -0.5076, 0, 0],
        [0, -1, 0, -0.3526, 0, 0],
        [0, -1, 0, -0.2176, 0, 0],
        [0, 0, 1, 0, 0, 0],
    ]
).T


def np_next_state(cfg: np.ndarray, u: np.ndarray, dt: float, vmax: float) -> np.ndarray:
    u = np.clip(u, -vmax, vmax)
    new = cfg.copy()
    new[3:8] += u[4:] * dt
    new[8:] += u[:4] * dt
    wz, vx, vy = F @ (u[:4] * dt)
    if abs(wz) < 1e-12:
        dqb = np.array([0, vx, vy])
    else:
        dqb = np.array(
            [
                wz,
                (vx * np.sin(wz) + vy * (np.cos(wz) - 1)) / wz,
                (vy * np.sin(wz) + vx * (1 - np.cos(wz))) / wz,
            ]
        )
    phi = cfg[0]
    new[:3] += (
        np.array([[1, 0, 0], [0, np.cos(phi), -np.sin(phi)], [0, np.sin(phi), np.cos(phi)]]) @ dqb
    )
    return new


def np_step(cfg, Xd, Xd_next, Kp, Ki, dt, integral):
    phi, x, y = cfg[:3]
    T_sb = np.array(
        [
            [np.cos(phi), -np.sin(phi), 0, x],
            [np.sin(phi), np.cos(phi), 0, y],
            [0, 0, 1, 0.0963],
            [0, 0, 0, 1],
        ]
    )
    T_0e = mr.FKinBody(M_0E, BLIST, cfg[3:8])
    X = T_sb @ T_B0 @ T_0e
    Vd = mr.se3ToVec(mr.MatrixLog6(mr.TransInv(Xd) @ Xd_next)) / dt
    X_err = mr.se3ToVec(mr.MatrixLog6(mr.TransInv(X) @ Xd))
    integral = integral + X_err * dt
    V = mr.Adjoint(mr.TransInv(X) @ Xd) @ Vd + Kp @ X_err + Ki @ integral
    J = np.hstack(
        [mr.Adjoint(mr.TransInv(T_0e) @ mr.TransInv(T_B0)) @ F6, mr.JacobianBody(BLIST, cfg[3:8])]
    )
    u = np.linalg.pinv(J, rcond=1e-3 / np.linalg.norm(J, 2)) @ V
    return np_next_state(cfg, u, dt, 30.0), integral


def mk_step(yb, cfg, Xd, Xd_next, Kp, Ki, dt, integral):
    r = mob.feedback_control(yb.T_se(cfg), Xd, Xd_next, Kp, Ki, dt, integral, robot=yb, config=cfg)
    return yb.next_state(cfg, r.controls, dt, 30.0), r.integral


# ---- a plain-Python Reeds-Shepp length (the same formulas as the core, for timing) ----
def _m2pi(x):
    v = math.fmod(x, 2 * math.pi)
    return v + 2 * math.pi if v < -math.pi else v - 2 * math.pi if v > math.pi else v


def _tau_omega(u, v, xi, eta, phi):
    delta = _m2pi(u - v)
    A, B = math.sin(u) - math.sin(delta), math.cos(u) - math.cos(delta) - 1
    t1 = math.atan2(eta * A - xi * B, xi * A + eta * B)
    t2 = 2 * (math.cos(delta) - math.cos(v) - math.cos(u)) + 3
    tau = _m2pi(t1 + math.pi) if t2 < 0 else _m2pi(t1)
    return tau, _m2pi(tau - u + v - phi)


Z = 10 * np.finfo(float).eps


def _lsl(x, y, phi):
    u, t = (
        math.hypot(x - math.sin(phi), y - 1 + math.cos(phi)),
        math.atan2(y - 1 + math.cos(phi), x - math.sin(phi)),
    )
    v = _m2pi(phi - t)
    return abs(t) + u + abs(v) if t >= -Z and v >= -Z else None


def _lsr(x, y, phi):
    u1 = (x + math.sin(phi)) ** 2 + (y - 1 - math.cos(phi)) ** 2
    if u1 < 4:
        return None
    t1 = math.atan2(y - 1 - math.cos(phi), x + math.sin(phi))
    u = math.sqrt(u1 - 4)
    t = _m2pi(t1 + math.atan2(2, u))
    v = _m2pi(t - phi)
    return abs(t) + u + abs(v) if t >= -Z and v >= -Z else None


def _lrl(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1 + math.cos(phi)
    u1, th = math.hypot(xi, eta), math.atan2(eta, xi)
    if u1 > 4:
        return None
    u = -2 * math.asin(0.25 * u1)
    t = _m2pi(th + 0.5 * u + math.pi)
    v = _m2pi(phi - t + u)
    return abs(t) + abs(u) + abs(v) if t >= -Z and u <= Z else None


def _lrlr_a(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1 - math.cos(phi)
    rho = 0.25 * (2 + math.hypot(xi, eta))
    if rho > 1:
        return None
    u = math.acos(rho)
    t, v = _tau_omega(u, -u, xi, eta, phi)
    return abs(t) + 2 * abs(u) + abs(v) if t >= -Z and v <= Z else None


def _lrlr_b(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1 - math.cos(phi)
    rho = (20 - xi * xi - eta * eta) / 16
    if not 0 <= rho <= 1:
        return None
    u = -math.acos(rho)
    if u < -0.5 * math.pi:
        return None
    t, v = _tau_omega(u, u, xi, eta, phi)
    return abs(t) + 2 * abs(u) + abs(v) if t >= -Z and v >= -Z else None


def _lrsl(x, y, phi):
    xi, eta = x - math.sin(phi), y - 1 + math.cos(phi)
    rho, th = math.hypot(xi, eta), math.atan2(eta, xi)
    if rho < 2:
        return None
    r = math.sqrt(rho * rho - 4)
    u = 2 - r
    t = _m2pi(th + math.atan2(r, -2))
    v = _m2pi(phi - 0.5 * math.pi - t)
    return abs(t) + abs(u) + abs(v) + 0.5 * math.pi if t >= -Z and u <= Z and v <= Z else None


def _lrsr(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1 - math.cos(phi)
    rho, th = math.hypot(-eta, xi), math.atan2(xi, -eta)
    if rho < 2:
        return None
    t, u = th, 2 - rho
    v = _m2pi(t + 0.5 * math.pi - phi)
    return abs(t) + abs(u) + abs(v) + 0.5 * math.pi if t >= -Z and u <= Z and v <= Z else None


def _lrslr(x, y, phi):
    xi, eta = x + math.sin(phi), y - 1 - math.cos(phi)
    rho = math.hypot(xi, eta)
    if rho < 2:
        return None
    u = 4 - math.sqrt(rho * rho - 4)
    if u > Z:
        return None
    t = _m2pi(math.atan2((4 - u) * xi - 2 * eta, -2 * xi + (u - 4) * eta))
    v = _m2pi(t - phi)
    return abs(t) + abs(u) + abs(v) + math.pi if t >= -Z and v >= -Z else None


def py_reeds_shepp_length(q0, q1, rho):
    dx, dy = (q1[1] - q0[1]) / rho, (q1[2] - q0[2]) / rho
    c, s = math.cos(q0[0]), math.sin(q0[0])
    x, y, phi = c * dx + s * dy, -s * dx + c * dy, q1[0] - q0[0]
    xb, yb = x * math.cos(phi) + y * math.sin(phi), x * math.sin(phi) - y * math.cos(phi)
    best = math.inf
    sym = lambda X, Y, P: ((X, Y, P), (-X, Y, -P), (X, -Y, -P), (-X, -Y, P))
    for f, g in (
        (_lsl, (x, y, phi)),
        (_lsr, (x, y, phi)),
        (_lrl, (x, y, phi)),
        (_lrl, (xb, yb, phi)),
        (_lrlr_a, (x, y, phi)),
        (_lrlr_b, (x, y, phi)),
        (_lrsl, (x, y, phi)),
        (_lrsr, (x, y, phi)),
        (_lrsl, (xb, yb, phi)),
        (_lrsr, (xb, yb, phi)),
        (_lrslr, (x, y, phi)),
    ):
        for a in sym(*g):
            length = f(*a)
            if length is not None and length < best:
                best = length
    return best * rho


def median(fn, n: int) -> float:
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return float(np.median(ts))


def main() -> None:
    rng = np.random.default_rng(0)
    yb = mob.youbot()
    cfg = np.array([0.3, 0.1, -0.2, 0.1, -0.4, -0.5, -0.8, 0.2, 0, 0, 0, 0])
    Xd = yb.T_se(cfg + np.r_[0.05, 0.02, 0.0, 0.05 * np.ones(5), np.zeros(4)])
    Xd_next = Xd @ mr.MatrixExp6(mr.VecTose3([0, 0, 0.001, 0.001, 0, 0]))
    Kp, Ki = 6 * np.eye(6), 9 * np.eye(6)
    a, ia = mk_step(yb, cfg, Xd, Xd_next, Kp, Ki, 0.01, np.zeros(6))
    b, ib = np_step(cfg, Xd, Xd_next, Kp, Ki, 0.01, np.zeros(6))
    t_mk = median(lambda: mk_step(yb, cfg, Xd, Xd_next, Kp, Ki, 0.01, np.zeros(6)), 2000)
    t_np = median(lambda: np_step(cfg, Xd, Xd_next, Kp, Ki, 0.01, np.zeros(6)), 2000)
    print("youBot control step (feedback_control + J_e^+ + next_state)")
    print(f"  mrkit        {t_mk * 1e6:8.1f} us")
    print(
        f"  NumPy + mr   {t_np * 1e6:8.1f} us   ratio {t_np / t_mk:5.1f}x   max |difference| {np.abs(a - b).max():.1e}"
    )

    from ompl import base as ob

    pairs = [
        (
            rng.uniform([-np.pi, -4, -4], [np.pi, 4, 4]),
            rng.uniform([-np.pi, -4, -4], [np.pi, 4, 4]),
            float(rng.uniform(0.2, 2)),
        )
        for _ in range(2000)
    ]
    spaces, states = {}, []
    for q0, q1, rho in pairs:
        sp = spaces.setdefault(rho, ob.ReedsSheppStateSpace(rho))
        s0, s1 = sp.allocState(), sp.allocState()
        for st, q in ((s0, q0), (s1, q1)):
            st.setX(float(q[1]))
            st.setY(float(q[2]))
            st.setYaw(float(q[0]))
        states.append((sp, s0, s1))
    it = iter(range(10**9))

    def pick(lst):
        return lst[next(it) % len(lst)]

    t_mk = median(lambda: mob.reeds_shepp(*pick(pairs)).length, 20000)
    t_om = median(lambda: (lambda sp, s0, s1: sp.distance(s0, s1))(*pick(states)), 20000)
    t_py = median(lambda: py_reeds_shepp_length(*pick(pairs)), 5000)
    d_om = max(
        abs(mob.reeds_shepp(*p).length - sp.distance(s0, s1))
        for p, (sp, s0, s1) in zip(pairs, states)
    )
    d_py = max(abs(mob.reeds_shepp(*p).length - py_reeds_shepp_length(*p)) for p in pairs)
    print("Reeds-Shepp shortest length, one query (2000 random pairs)")
    print(f"  mrkit        {t_mk * 1e6:8.1f} us")
    print(
        f"  OMPL         {t_om * 1e6:8.1f} us   ratio {t_om / t_mk:5.1f}x   max |difference| {d_om:.1e}"
    )
    print(
        f"  pure Python  {t_py * 1e6:8.1f} us   ratio {t_py / t_mk:5.1f}x   max |difference| {d_py:.1e}"
    )
    q0 = np.array([p[0] for p in pairs])
    q1 = np.array([p[1] for p in pairs])
    t0 = time.perf_counter()
    for _ in range(20):
        mob.reeds_shepp_length(q0, q1, 1.0)
    t_batch = (time.perf_counter() - t0) / (20 * len(pairs))
    print(f"  mrkit batch  {t_batch * 1e6:8.2f} us per pair (reeds_shepp_length over 2000 pairs)")


if __name__ == "__main__":
    main()
