#!/usr/bin/env python3
"""mrkit against the reference ``modern_robotics`` and Pinocchio, in one run on one machine.

    make bench                         # or: .venv/bin/python benchmarks/run.py [--quick]

1. Builds the same robots in all three (``benchmarks/robots.py``: the book UR5 with the MR
   course's inertias, and a 7-joint iiwa with plausible link inertias).
2. Checks that all three give the same answers for every timed operation and stops with an
   error before any timing if they do not.
3. Times each operation (timeit loops calibrated to a time budget; the median of several
   repeats) through mrkit's idiomatic ``OpenChain`` API, mrkit's drop-in
   ``mrkit.modern_robotics``, the reference and Pinocchio from Python; then every drop-in
   function against the reference.
4. Prints the tables with the ratios mrkit / Pinocchio and reference / drop-in (speed-up), the
   issue's targets met or missed, and writes everything to ``benchmarks/results/latest.json``.

The reference is slow (a 1000-step simulation takes about 10 s): it gets fewer repetitions, and
where a batch would take minutes its time is measured on a slice of the batch and scaled
(marked ``*``). ``--quick`` shrinks budgets, batches (10,000) and the reference's simulation
(100 steps, scaled) for a smoke test of well under a minute.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
import timeit
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

# Small-matrix work only: OpenBLAS worker threads would just add noise to every library alike.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

import modern_robotics as ref
import pinocchio as pin

import mrkit
import mrkit.modern_robotics as mrd
import robots

G = np.array([0.0, 0.0, -9.81])
# Pinocchio (v, omega) <-> book (omega, v)
SWAP = [3, 4, 5, 0, 1, 2]


# --------------------------------------------------------------------------------------------
# timing


class Timer:
    def __init__(self, budget: float, repeats: int, ref_budget: float, ref_repeats: int):
        self.budget, self.repeats = budget, repeats
        self.ref_budget, self.ref_repeats = ref_budget, ref_repeats

    def per_call(self, fn: Callable[[], Any], slow: bool = False) -> float:
        """Median over repeats of the mean time of one call (seconds), timeit-style loops."""
        budget = self.ref_budget if slow else self.budget
        repeats = self.ref_repeats if slow else self.repeats
        t = timeit.Timer(fn)
        number, dt = 1, t.timeit(1)
        while dt < budget:
            number = max(number * 2, int(number * budget / max(dt, 1e-9) * 1.2))
            dt = t.timeit(number)
        runs = [dt / number] + [x / number for x in t.repeat(repeats - 1, number)]
        return statistics.median(runs)

    def once(self, fn: Callable[[], Any], repeats: int) -> float:
        """Median of `repeats` single timed calls (for long operations)."""
        runs = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            fn()
            runs.append(time.perf_counter() - t0)
        return statistics.median(runs)


# --------------------------------------------------------------------------------------------
# correctness checks


class CheckFailed(SystemExit):
    pass


def agree(what: str, a: Any, b: Any, tol: float = 1e-8) -> None:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if a.shape != b.shape:
        raise CheckFailed(f"CHECK FAILED {what}: shapes {a.shape} vs {b.shape}")
    scale = max(1.0, float(np.abs(b).max(initial=0.0)))
    err = float(np.abs(a - b).max(initial=0.0))
    if not np.isfinite(err) or err > tol * scale:
        raise CheckFailed(
            f"CHECK FAILED {what}: max difference {err:.3e} (tolerance {tol * scale:.1e})"
        )


def pin_fk(r: robots.Robot, q: np.ndarray) -> np.ndarray:
    pin.forwardKinematics(r.pin_model, r.pin_data, q)
    return pin.updateFramePlacement(r.pin_model, r.pin_data, r.pin_frame).homogeneous


def pin_sim(r: robots.Robot, q0: np.ndarray, v0: np.ndarray, taus: np.ndarray, dt: float):
    model, data = r.pin_model, r.pin_data
    q, v = q0.copy(), v0.copy()
    for tau in taus:
        a = pin.aba(model, data, q, v, tau)
        q = q + dt * v
        v = v + dt * a
    return q, v


def ik_case(r: robots.Robot, rng: np.random.Generator):
    q = rng.uniform(-1.5, 1.5, r.n)
    T = r.chain.fk(q)
    guess = q + rng.uniform(-0.05, 0.05, r.n)
    return q, T, guess


def check_all(rs: list[robots.Robot]) -> int:
    """Every timed operation, all implementations, a few random inputs. Returns the count."""
    rng = np.random.default_rng(2024)
    count = 0
    for _ in range(5):
        V = rng.normal(size=6)
        V[:3] *= 1.5 / np.linalg.norm(V[:3])
        T = mrkit.se3.exp(V)
        se3m = ref.VecTose3(V)
        agree("exp6 drop-in", mrd.MatrixExp6(se3m), T)
        agree("exp6 reference", ref.MatrixExp6(se3m), T)
        agree("exp6 Pinocchio", pin.exp6(V[SWAP]).homogeneous, T)
        agree("log6 mrkit", mrkit.se3.log(T), V)
        agree("log6 drop-in", mrd.MatrixLog6(T), se3m)
        agree("log6 reference", ref.MatrixLog6(T), se3m)
        agree("log6 Pinocchio", pin.log6(T).vector[SWAP], V)
        count += 8
    for r in rs:
        M, S, Mlist, Glist = r.lists
        n = r.n
        model, data = r.pin_model, r.pin_data
        for k in range(5):
            q, v, a, tau = rng.uniform(-2, 2, (4, n))
            tag = f"[{r.name} #{k}]"
            T = r.chain.fk(q)
            agree(f"FK drop-in {tag}", mrd.FKinSpace(M, S, q), T)
            agree(f"FK reference {tag}", ref.FKinSpace(M, S, q), T)
            agree(f"FK Pinocchio {tag}", pin_fk(r, q), T)
            J = r.chain.jacobian_space(q)
            agree(f"Jacobian drop-in {tag}", mrd.JacobianSpace(S, q), J)
            agree(f"Jacobian reference {tag}", ref.JacobianSpace(S, q), J)
            agree(f"Jacobian Pinocchio {tag}", pin.computeJointJacobians(model, data, q)[SWAP], J)
            tau_id = r.chain.rnea(q, v, a)
            agree(
                f"RNEA drop-in {tag}",
                mrd.InverseDynamics(q, v, a, G, np.zeros(6), Mlist, Glist, S),
                tau_id,
            )
            agree(
                f"RNEA reference {tag}",
                ref.InverseDynamics(q, v, a, G, np.zeros(6), Mlist, Glist, S),
                tau_id,
            )
            agree(f"RNEA Pinocchio {tag}", pin.rnea(model, data, q, v, a), tau_id)
            Mq = r.chain.mass_matrix(q)
            agree(f"mass matrix drop-in {tag}", mrd.MassMatrix(q, Mlist, Glist, S), Mq)
            agree(f"mass matrix reference {tag}", ref.MassMatrix(q, Mlist, Glist, S), Mq)
            Mp = pin.crba(model, data, q)
            agree(f"mass matrix Pinocchio {tag}", np.triu(Mp) + np.triu(Mp, 1).T, Mq)
            dd = r.chain.forward_dynamics(q, v, tau)
            agree(
                f"forward dynamics drop-in {tag}",
                mrd.ForwardDynamics(q, v, tau, G, np.zeros(6), Mlist, Glist, S),
                dd,
            )
            agree(
                f"forward dynamics reference {tag}",
                ref.ForwardDynamics(q, v, tau, G, np.zeros(6), Mlist, Glist, S),
                dd,
                1e-7,
            )
            agree(f"forward dynamics Pinocchio {tag}", pin.aba(model, data, q, v, tau), dd)
            qi, Ti, guess = ik_case(r, rng)
            res = r.chain.ik(Ti, theta0=guess)
            if not res.converged:
                raise CheckFailed(f"CHECK FAILED IK mrkit {tag}: not converged from a nearby guess")
            agree(f"IK mrkit {tag}", r.chain.fk(res.theta), Ti, 1e-8)
            th_d, ok_d = mrd.IKinSpace(S, M, Ti, guess, 1e-7, 1e-7)
            th_r, ok_r = ref.IKinSpace(S, M, Ti, guess, 1e-7, 1e-7)
            if not (ok_d and ok_r):
                raise CheckFailed(f"CHECK FAILED IKinSpace {tag}: drop-in {ok_d}, reference {ok_r}")
            agree(f"IKinSpace drop-in vs reference {tag}", th_d, th_r, 1e-6)
            count += 19
        # batches agree with single calls
        Q = rng.uniform(-2, 2, (7, n))
        agree(
            f"batched FK [{r.name}]", r.chain.fk(Q), np.array([ref.FKinSpace(M, S, x) for x in Q])
        )
        agree(
            f"batched Jacobian [{r.name}]",
            r.chain.jacobian_space(Q),
            np.array([ref.JacobianSpace(S, x) for x in Q]),
        )
        agree(
            f"batched RNEA [{r.name}]",
            r.chain.rnea(Q, Q, Q),
            np.array([pin.rnea(model, data, x, x, x) for x in Q]),
        )
        # simulation: 50 Euler steps agree in all three
        q0, v0 = rng.uniform(-1, 1, (2, n))
        taus = rng.uniform(-1, 1, (50, n))
        dt = 1e-3
        th, dth = r.chain.simulate(q0, v0, taus, dt, method="euler")
        th_d, dth_d = mrd.ForwardDynamicsTrajectory(
            q0, v0, np.vstack([taus, np.zeros(n)]), G, np.zeros((51, 6)), Mlist, Glist, S, dt, 1
        )
        th_r, dth_r = ref.ForwardDynamicsTrajectory(
            q0, v0, np.vstack([taus, np.zeros(n)]), G, np.zeros((51, 6)), Mlist, Glist, S, dt, 1
        )
        qp, vp = pin_sim(r, q0, v0, taus, dt)
        agree(f"simulation drop-in [{r.name}]", np.hstack([th_d, dth_d]), np.hstack([th, dth]))
        agree(
            f"simulation reference [{r.name}]", np.hstack([th_r, dth_r]), np.hstack([th, dth]), 1e-7
        )
        agree(f"simulation Pinocchio [{r.name}]", np.hstack([qp, vp]), np.hstack([th[-1], dth[-1]]))
        count += 6
    return count


# --------------------------------------------------------------------------------------------
# the operations


def per_call_ops(r: robots.Robot, rng: np.random.Generator, sim_steps_ref: int):
    """(operation, {impl: (callable, slow)}, scale) for one robot; scale multiplies a measured
    time to get the reported one (a reference simulation measured on fewer steps)."""
    M, S, Mlist, Glist = r.lists
    n = r.n
    model, data, fid = r.pin_model, r.pin_data, r.pin_frame
    q, v, a, tau = rng.uniform(-2, 2, (4, n))
    c = r.chain
    ft = np.zeros(6)
    _, Ti, guess = ik_case(r, rng)
    steps = 1000
    dt = 1e-3
    q0, v0 = rng.uniform(-1, 1, (2, n))
    taus = np.zeros((steps, n))
    taus_ref = np.zeros((steps + 1, n))
    ftm = np.zeros((steps + 1, 6))
    taus_ref_short = np.zeros((sim_steps_ref + 1, n))
    ftm_short = np.zeros((sim_steps_ref + 1, 6))

    def pin_fk_call():
        pin.forwardKinematics(model, data, q)
        return pin.updateFramePlacement(model, data, fid).homogeneous

    ops = [
        (
            "FK",
            {
                "mrkit": (lambda: c.fk(q), False),
                "drop-in": (lambda: mrd.FKinSpace(M, S, q), False),
                "reference": (lambda: ref.FKinSpace(M, S, q), True),
                "pinocchio": (pin_fk_call, False),
            },
            {},
        ),
        (
            "space Jacobian",
            {
                "mrkit": (lambda: c.jacobian_space(q), False),
                "drop-in": (lambda: mrd.JacobianSpace(S, q), False),
                "reference": (lambda: ref.JacobianSpace(S, q), True),
                "pinocchio": (lambda: pin.computeJointJacobians(model, data, q), False),
            },
            {},
        ),
        (
            "IK (nearby guess)",
            {
                "mrkit": (lambda: c.ik(Ti, theta0=guess), False),
                "drop-in": (lambda: mrd.IKinSpace(S, M, Ti, guess, 1e-7, 1e-7), False),
                "reference": (lambda: ref.IKinSpace(S, M, Ti, guess, 1e-7, 1e-7), True),
            },
            {},
        ),
        (
            "RNEA",
            {
                "mrkit": (lambda: c.rnea(q, v, a), False),
                "drop-in": (lambda: mrd.InverseDynamics(q, v, a, G, ft, Mlist, Glist, S), False),
                "reference": (lambda: ref.InverseDynamics(q, v, a, G, ft, Mlist, Glist, S), True),
                "pinocchio": (lambda: pin.rnea(model, data, q, v, a), False),
            },
            {},
        ),
        (
            "mass matrix (CRBA)",
            {
                "mrkit": (lambda: c.mass_matrix(q), False),
                "drop-in": (lambda: mrd.MassMatrix(q, Mlist, Glist, S), False),
                "reference": (lambda: ref.MassMatrix(q, Mlist, Glist, S), True),
                "pinocchio": (lambda: pin.crba(model, data, q), False),
            },
            {},
        ),
        (
            "forward dynamics (ABA)",
            {
                "mrkit": (lambda: c.forward_dynamics(q, v, tau), False),
                "drop-in": (lambda: mrd.ForwardDynamics(q, v, tau, G, ft, Mlist, Glist, S), False),
                "reference": (lambda: ref.ForwardDynamics(q, v, tau, G, ft, Mlist, Glist, S), True),
                "pinocchio": (lambda: pin.aba(model, data, q, v, tau), False),
            },
            {},
        ),
        (
            "simulate 1000 Euler steps",
            {
                "mrkit": (lambda: c.simulate(q0, v0, taus, dt, method="euler"), False),
                "drop-in": (
                    lambda: mrd.ForwardDynamicsTrajectory(
                        q0, v0, taus_ref, G, ftm, Mlist, Glist, S, dt, 1
                    ),
                    False,
                ),
                "reference": (
                    lambda: ref.ForwardDynamicsTrajectory(
                        q0, v0, taus_ref_short, G, ftm_short, Mlist, Glist, S, dt, 1
                    ),
                    "once",
                ),
                "pinocchio": (lambda: pin_sim(r, q0, v0, taus, dt), False),
            },
            {"reference": steps / sim_steps_ref},
        ),
    ]
    return ops


def batch_ops(r: robots.Robot, rng: np.random.Generator, N: int, ref_slice: int):
    M, S, Mlist, Glist = r.lists
    n = r.n
    model, data, fid = r.pin_model, r.pin_data, r.pin_frame
    c = r.chain
    Q, V, A = rng.uniform(-2, 2, (3, N, n))
    Ts = c.fk(Q)
    guesses = Q + rng.uniform(-0.05, 0.05, Q.shape)
    ftm = np.zeros((N, 6))
    k = ref_slice
    k_ik = max(1, ref_slice // 5)
    out_fk = np.empty((N, 4, 4))
    out_j = np.empty((N, 6, n))
    out_t = np.empty((N, n))

    def pin_fk_loop():
        for i in range(N):
            pin.forwardKinematics(model, data, Q[i])
            out_fk[i] = pin.updateFramePlacement(model, data, fid).homogeneous

    def pin_jac_loop():
        for i in range(N):
            out_j[i] = pin.computeJointJacobians(model, data, Q[i])

    def pin_rnea_loop():
        for i in range(N):
            out_t[i] = pin.rnea(model, data, Q[i], V[i], A[i])

    def dropin_fk_loop():
        for i in range(k):
            mrd.FKinSpace(M, S, Q[i])

    def dropin_jac_loop():
        for i in range(k):
            mrd.JacobianSpace(S, Q[i])

    def dropin_ik_loop():
        for i in range(k):
            mrd.IKinSpace(S, M, Ts[i], guesses[i], 1e-7, 1e-7)

    def ref_fk_loop():
        for i in range(k):
            ref.FKinSpace(M, S, Q[i])

    def ref_jac_loop():
        for i in range(k):
            ref.JacobianSpace(S, Q[i])

    def ref_ik_loop():
        for i in range(k_ik):
            ref.IKinSpace(S, M, Ts[i], guesses[i], 1e-7, 1e-7)

    Qk, Vk, Ak, fk_ = Q[:k], V[:k], A[:k], ftm[:k]
    scale = N / k
    label = f"{N:,}"
    return [
        (
            f"{label} FK",
            {
                "mrkit": (lambda: c.fk(Q), "batch"),
                "drop-in": (dropin_fk_loop, "once"),
                "reference": (ref_fk_loop, "once"),
                "pinocchio": (pin_fk_loop, "once"),
            },
            {"drop-in": scale, "reference": scale},
        ),
        (
            f"{label} space Jacobians",
            {
                "mrkit": (lambda: c.jacobian_space(Q), "batch"),
                "drop-in": (dropin_jac_loop, "once"),
                "reference": (ref_jac_loop, "once"),
                "pinocchio": (pin_jac_loop, "once"),
            },
            {"drop-in": scale, "reference": scale},
        ),
        (
            f"{label} RNEA",
            {
                "mrkit": (lambda: c.rnea(Q, V, A), "batch"),
                "drop-in": (
                    lambda: mrd.InverseDynamicsTrajectory(Q, V, A, G, ftm, Mlist, Glist, S),
                    "batch",
                ),
                "reference": (
                    lambda: ref.InverseDynamicsTrajectory(Qk, Vk, Ak, G, fk_, Mlist, Glist, S),
                    "once",
                ),
                "pinocchio": (pin_rnea_loop, "once"),
            },
            {"reference": scale},
        ),
        (
            f"{label} IK solves",
            {
                "mrkit": (lambda: c.ik(Ts, theta0=guesses), "once"),
                "drop-in": (dropin_ik_loop, "once"),
                "reference": (ref_ik_loop, "once"),
            },
            {"drop-in": scale, "reference": N / k_ik},
        ),
    ], k


def lie_ops(rng: np.random.Generator):
    V = rng.normal(size=6)
    V[:3] *= 1.2 / np.linalg.norm(V[:3])
    T = mrkit.se3.exp(V)
    se3m = ref.VecTose3(V)
    Vp = V[SWAP].copy()
    return [
        (
            "exp6",
            {
                "mrkit": (lambda: mrkit.se3.exp(V), False),
                "drop-in": (lambda: mrd.MatrixExp6(se3m), False),
                "reference": (lambda: ref.MatrixExp6(se3m), True),
                "pinocchio": (lambda: pin.exp6(Vp).homogeneous, False),
            },
            {},
        ),
        (
            "log6",
            {
                "mrkit": (lambda: mrkit.se3.log(T), False),
                "drop-in": (lambda: mrd.MatrixLog6(T), False),
                "reference": (lambda: ref.MatrixLog6(T), True),
                "pinocchio": (lambda: pin.log6(T).vector, False),
            },
            {},
        ),
    ]


def dropin_calls(r: robots.Robot, rng: np.random.Generator):
    """Arguments for every drop-in function (UR5 for chapters 4 to 11)."""
    M, S, Mlist, Glist = r.lists
    n = r.n
    Ml, Gl = list(Mlist), list(Glist)
    q, v, a, tau = rng.uniform(-1, 1, (4, n))
    R = mrkit.so3.exp(np.array([0.3, -0.4, 0.5]))
    w = np.array([0.3, -0.4, 0.5])
    p = np.array([0.1, 0.2, 0.3])
    Tm = ref.RpToTrans(R, p)
    V = np.array([0.3, -0.4, 0.5, 0.1, 0.2, 0.3])
    Tt = ref.FKinSpace(M, S, q)
    guess = q + 0.03
    B = np.linalg.inv(ref.Adjoint(M)) @ S
    Tb = ref.FKinBody(M, B, q)
    N = 100
    th_m, dth_m, ddth_m = rng.uniform(-1, 1, (3, N, n))
    X2 = ref.FKinSpace(M, S, q + 0.5)
    near = Tm + 1e-4
    thd = np.tile(q, (N, 1))
    Kp, Ki, Kd = 20.0, 10.0, 18.0
    ftm = np.zeros((N, 6))
    sims = (
        q,
        v,
        G,
        ftm,
        Ml,
        Gl,
        S,
        thd,
        np.zeros((N, n)),
        np.zeros((N, n)),
        G * 0.9,
        Ml,
        Gl,
        Kp,
        Ki,
        Kd,
        0.01,
        2,
    )
    return [
        ("NearZero", (1e-7,)),
        ("Normalize", (V,)),
        ("RotInv", (R,)),
        ("VecToso3", (w,)),
        ("so3ToVec", (ref.VecToso3(w),)),
        ("AxisAng3", (w,)),
        ("MatrixExp3", (ref.VecToso3(w),)),
        ("MatrixLog3", (R,)),
        ("RpToTrans", (R, p)),
        ("TransToRp", (Tm,)),
        ("TransInv", (Tm,)),
        ("VecTose3", (V,)),
        ("se3ToVec", (ref.VecTose3(V),)),
        ("Adjoint", (Tm,)),
        ("ScrewToAxis", (p, w / np.linalg.norm(w), 0.2)),
        ("AxisAng6", (V,)),
        ("MatrixExp6", (ref.VecTose3(V),)),
        ("MatrixLog6", (Tm,)),
        ("ProjectToSO3", (near[:3, :3],)),
        ("ProjectToSE3", (near,)),
        ("DistanceToSO3", (near[:3, :3],)),
        ("DistanceToSE3", (near,)),
        ("TestIfSO3", (near[:3, :3],)),
        ("TestIfSE3", (near,)),
        ("ad", (V,)),
        ("FKinBody", (M, B, q)),
        ("FKinSpace", (M, S, q)),
        ("JacobianBody", (B, q)),
        ("JacobianSpace", (S, q)),
        ("IKinBody", (B, M, Tb, guess, 1e-7, 1e-7)),
        ("IKinSpace", (S, M, Tt, guess, 1e-7, 1e-7)),
        ("InverseDynamics", (q, v, a, G, np.zeros(6), Ml, Gl, S)),
        ("MassMatrix", (q, Ml, Gl, S)),
        ("VelQuadraticForces", (q, v, Ml, Gl, S)),
        ("GravityForces", (q, G, Ml, Gl, S)),
        ("EndEffectorForces", (q, np.ones(6), Ml, Gl, S)),
        ("ForwardDynamics", (q, v, tau, G, np.zeros(6), Ml, Gl, S)),
        ("EulerStep", (q, v, a, 0.01)),
        ("InverseDynamicsTrajectory", (th_m, dth_m, ddth_m, G, ftm, Ml, Gl, S)),
        ("ForwardDynamicsTrajectory", (q, v, th_m, G, ftm, Ml, Gl, S, 0.01, 2)),
        ("CubicTimeScaling", (2.0, 0.6)),
        ("QuinticTimeScaling", (2.0, 0.6)),
        ("JointTrajectory", (q, q + 1, 2.0, N, 5)),
        ("ScrewTrajectory", (Tt, X2, 2.0, N, 5)),
        ("CartesianTrajectory", (Tt, X2, 2.0, N, 5)),
        ("ComputedTorque", (q, v, np.zeros(n), G, Ml, Gl, S, q + 0.1, v, a, Kp, Ki, Kd)),
        ("SimulateControl", sims),
    ]


# functions whose issue target is 1000x rather than 100x
THOUSAND = {
    "MassMatrix",
    "ForwardDynamics",
    "JointTrajectory",
    "ScrewTrajectory",
    "CartesianTrajectory",
    "SimulateControl",
    "ForwardDynamicsTrajectory",
    "InverseDynamicsTrajectory",
}


def outputs_agree(name: str, a: Any, b: Any) -> None:
    if isinstance(a, tuple) or (isinstance(a, list) and name != "Normalize"):
        if not isinstance(b, (tuple, list)) or len(a) != len(b):
            raise CheckFailed(f"CHECK FAILED drop-in {name}: structure differs from the reference")
        for x, y in zip(a, b):
            outputs_agree(name, x, y)
        return
    agree(f"drop-in {name} vs reference", a, b, 1e-6)


# --------------------------------------------------------------------------------------------
# reporting


def fmt_t(s: float | None) -> str:
    if s is None:
        return "—"
    if s < 1e-3:
        return f"{s * 1e6:.2f} µs"
    if s < 1.0:
        return f"{s * 1e3:.2f} ms"
    return f"{s:.2f} s"


def fmt_ratio(x: float | None) -> str:
    if x is None:
        return "—"
    return f"{x:.2f}" if x < 100 else f"{x:,.0f}"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true", help="small budgets and batches (smoke test)")
    ap.add_argument(
        "--json", default=str(Path(__file__).resolve().parent / "results" / "latest.json")
    )
    ap.add_argument("--skip-dropin-table", action="store_true")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    quick = args.quick
    timer = Timer(
        budget=0.005 if quick else 0.025,
        repeats=3 if quick else 7,
        ref_budget=0.003 if quick else 0.02,
        ref_repeats=1 if quick else 3,
    )
    N = 10_000 if quick else 100_000
    ref_slice = 100 if quick else 1000
    sim_steps_ref = 100 if quick else 1000
    t_start = time.perf_counter()

    print(
        f"mrkit {getattr(mrkit, '__version__', '?')}, modern_robotics {getattr(ref, '__version__', '?')}, "
        f"Pinocchio {pin.__version__}, NumPy {np.__version__}, Python {platform.python_version()}"
    )
    print(
        f"{platform.processor() or platform.machine()}, {os.cpu_count()} CPUs; "
        f"{'--quick' if quick else 'full run'}"
    )
    rs = [robots.build("ur5"), robots.build("iiwa")]
    n_checks = check_all(rs)
    print(
        f"correctness: {n_checks} comparisons of mrkit, its drop-in, the reference and Pinocchio agree"
    )

    rng = np.random.default_rng(7)
    rows: list[dict[str, Any]] = []

    def measure(op: str, robot: str, impls: dict, scale: dict) -> dict[str, Any]:
        row: dict[str, Any] = {"op": op, "robot": robot, "seconds": {}, "scaled": []}
        for impl, (fn, mode) in impls.items():
            if mode == "once":
                reps = 1 if impl == "reference" or quick else 3
                s = timer.once(fn, reps)
            elif mode == "batch":
                s = timer.once(fn, 3 if quick else 7)
            else:
                s = timer.per_call(fn, slow=bool(mode))
            if impl in scale:
                s *= scale[impl]
                row["scaled"].append(impl)
            row["seconds"][impl] = s
        sec = row["seconds"]
        row["mrkit/pinocchio"] = sec["mrkit"] / sec["pinocchio"] if "pinocchio" in sec else None
        row["mrkit/reference"] = sec["mrkit"] / sec["reference"] if "reference" in sec else None
        row["reference/drop-in"] = (
            sec["reference"] / sec["drop-in"] if "drop-in" in sec and "reference" in sec else None
        )
        rows.append(row)
        print(".", end="", flush=True)
        return row

    print("timing", end="", flush=True)
    for op, impls, scale in lie_ops(rng):
        measure(op, "—", impls, scale)
    for r in rs:
        for op, impls, scale in per_call_ops(r, rng, sim_steps_ref):
            measure(op, r.name, impls, scale)
    for r in rs:
        ops, _ = batch_ops(r, rng, N, ref_slice)
        for op, impls, scale in ops:
            measure(op, r.name, impls, scale)
    print()

    # every drop-in function against the reference (UR5)
    drop_rows: list[dict[str, Any]] = []
    if not args.skip_dropin_table:
        for name, fargs in dropin_calls(rs[0], np.random.default_rng(3)):
            fd, fr = getattr(mrd, name), getattr(ref, name)
            try:
                out_d = fd(*fargs)
            except NotImplementedError:
                drop_rows.append({"function": name, "status": "not implemented"})
                continue
            outputs_agree(name, out_d, fr(*fargs))
            td = timer.per_call(lambda: fd(*fargs))
            tr = timer.per_call(lambda: fr(*fargs), slow=True)
            drop_rows.append(
                {
                    "function": name,
                    "drop-in": td,
                    "reference": tr,
                    "speedup": tr / td,
                    "target": 1000 if name in THOUSAND else 100,
                }
            )

    # ---- tables
    head = f"{'operation':<28} {'robot':<5} {'mrkit':>10} {'drop-in':>10} {'reference':>10} {'Pinocchio':>10} {'mrkit/pin':>9} {'mrkit/ref':>9} {'ref/drop-in':>11}"
    print(
        "\nMedian time per call (per batch for the batch rows); * = measured on part of the work and scaled"
    )
    print(head)
    print("-" * len(head))
    for row in rows:
        sec = row["seconds"]

        def cell(k: str) -> str:
            return fmt_t(sec.get(k)) + ("*" if k in row["scaled"] else "")

        mr_ref = row["mrkit/reference"]
        print(
            f"{row['op']:<28} {row['robot']:<5} {cell('mrkit'):>10} {cell('drop-in'):>10} {cell('reference'):>10} "
            f"{cell('pinocchio'):>10} {fmt_ratio(row['mrkit/pinocchio']):>9} "
            f"{(f'{mr_ref:.1e}' if mr_ref else '—'):>9} {fmt_ratio(row['reference/drop-in']):>11}"
        )
    if drop_rows:
        print("\nThe drop-in against the reference, every function (UR5 for chapters 4-11)")
        print(f"{'function':<27} {'drop-in':>10} {'reference':>10} {'speed-up':>9} {'target':>7}")
        for d in drop_rows:
            if "speedup" not in d:
                print(f"{d['function']:<27} {'(not implemented yet)':>30}")
                continue
            mark = "ok" if d["speedup"] >= d["target"] else "MISS"
            print(
                f"{d['function']:<27} {fmt_t(d['drop-in']):>10} {fmt_t(d['reference']):>10} "
                f"{fmt_ratio(d['speedup']):>8}x {d['target']:>6}x {mark}"
            )

    # ---- targets of issue 9
    targets: list[dict[str, Any]] = []

    def target(what: str, value: float, limit: float, unit: str, ok: bool | None = None) -> None:
        ok = value <= limit if ok is None else ok
        targets.append(
            {"target": what, "value": value, "limit": limit, "unit": unit, "met": bool(ok)}
        )

    for row in rows:
        if row["robot"] == "ur5" and row["op"] in (
            "FK",
            "space Jacobian",
            "RNEA",
            "mass matrix (CRBA)",
            "forward dynamics (ABA)",
        ):
            target(
                f"{row['op']} mrkit/Pinocchio from Python (UR5)",
                row["mrkit/pinocchio"],
                1.0,
                "ratio",
            )
        if row["op"] == "IK (nearby guess)":
            target(
                f"IK median, nearby guess ({row['robot']})",
                row["seconds"]["mrkit"] * 1e6,
                10.0,
                "µs",
            )
        if row["op"].endswith(" FK") and row["robot"] == "ur5":
            t100k = row["seconds"]["mrkit"] * 100_000 / N
            target("100,000 FK (UR5, both cores)", t100k * 1e3, 24.0, "ms")
    for d in drop_rows:
        if "speedup" in d:
            target(
                f"drop-in {d['function']} vs reference",
                d["speedup"],
                d["target"],
                "x faster",
                ok=d["speedup"] >= d["target"],
            )
    print("\nTargets (issue 9)")
    for t in targets:
        if t["target"].startswith("drop-in") and t["met"]:
            continue
        print(
            f"  {'met ' if t['met'] else 'MISS'}  {t['target']}: {t['value']:.3g} {t['unit']} (limit {t['limit']:g})"
        )
    n_drop = sum(1 for t in targets if t["target"].startswith("drop-in"))
    n_drop_ok = sum(1 for t in targets if t["target"].startswith("drop-in") and t["met"])
    if n_drop:
        print(
            f"  drop-in speed-up targets met for {n_drop_ok} of {n_drop} functions (misses listed above)"
        )
    elapsed = time.perf_counter() - t_start
    print(f"\ntotal run time {elapsed:.0f} s")

    out = Path(args.json)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(
        json.dumps(
            {
                "machine": {
                    "processor": platform.processor() or platform.machine(),
                    "cpus": os.cpu_count(),
                    "python": platform.python_version(),
                    "numpy": np.__version__,
                    "pinocchio": pin.__version__,
                },
                "quick": quick,
                "batch_size": N,
                "checks": n_checks,
                "operations": rows,
                "dropin": drop_rows,
                "targets": targets,
                "elapsed_seconds": elapsed,
            },
            indent=1,
        )
    )
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
