#!/usr/bin/env python3
"""Trajectory optimisation with analytical derivatives (issue 20, section 3): a UR5 point-to-point
motion minimising the integral of tau^T tau subject to torque limits, by SciPy's SLSQP fed the
analytical step derivatives (``OpenChain.step_derivatives``) against the same problem with
SciPy's finite differences. Prints time, iterations and evaluations of both.

    .venv/bin/python benchmarks/trajopt.py [--intervals N]

Single shooting: the decision variables are the torques u_k held over N intervals of dt (RK4,
``simulate``), the cost is dt * sum_k u_k^T u_k, the torque limits are bounds on u, and the final
state must be the goal at rest. The constraint Jacobian is
d x_N / d u_k = A_{N-1} ... A_{k+1} B_k with (A_k, B_k) = ``step_derivatives`` at the simulated
states (one batched call). Used by ``tests/test_step_derivatives.py``; no timing is asserted.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from mrkit import robots

Q_GOAL = np.array([1.0, -0.8, 1.2, -0.5, 0.8, 0.4])
# The torque limits are 90% of each joint's peak torque along the cubic path of `guess`.
LIMIT_FRACTION = 0.9


@dataclass
class Outcome:
    u: np.ndarray  # (N, 6) torques
    tau_max: np.ndarray  # (6,) torque limits
    cost: float
    success: bool
    iterations: int
    evaluations: int  # rollouts (constraint values and finite-difference columns)
    seconds: float
    final_error: float  # largest entry of x_N - x_goal


def guess(chain, N: int, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Inverse dynamics along a cubic rest-to-rest path (book section 9.2), and the torque
    limits (LIMIT_FRACTION of its peak per joint, so that the cubic path violates every one);
    the torques are returned clipped into the limits."""
    t = np.arange(N) * dt
    T = N * dt
    s = 3 * (t / T) ** 2 - 2 * (t / T) ** 3
    ds, dds = 6 * t / T**2 - 6 * t**2 / T**3, 6 / T**2 - 12 * t / T**3
    d = Q_GOAL
    u = chain.rnea(s[:, None] * d, ds[:, None] * d, dds[:, None] * d)
    tau_max = LIMIT_FRACTION * np.abs(u).max(axis=0)
    return np.clip(u, -tau_max, tau_max), tau_max


def solve(N: int = 10, dt: float = 0.1, analytic: bool = True) -> Outcome:
    chain = robots.ur5()
    n = chain.dof
    x_goal = np.r_[Q_GOAL, np.zeros(n)]
    rollouts = 0

    def roll(u):
        nonlocal rollouts
        rollouts += 1
        return chain.simulate(np.zeros(n), np.zeros(n), u.reshape(N, n), dt)

    def final_state(u):
        th, dth = roll(u)
        return np.r_[th[-1], dth[-1]] - x_goal

    def final_jacobian(u):
        u = u.reshape(N, n)
        th, dth = roll(u)
        _, A, B = chain.step_derivatives(th[:-1], dth[:-1], u, dt)
        J = np.empty((2 * n, N, n))
        P = np.eye(2 * n)
        for k in range(N - 1, -1, -1):
            J[:, k] = P @ B[k]
            P = P @ A[k]
        return J.reshape(2 * n, N * n)

    con = {"type": "eq", "fun": final_state}
    if analytic:
        con["jac"] = final_jacobian
    u0, tau_max = guess(chain, N, dt)
    t0 = time.perf_counter()
    r = minimize(
        lambda u: dt * u @ u,
        u0.ravel(),
        jac=lambda u: 2 * dt * u,
        bounds=[(-m, m) for m in np.tile(tau_max, N)],
        constraints=[con],
        method="SLSQP",
        options={"maxiter": 300, "ftol": 1e-10},
    )
    seconds = time.perf_counter() - t0
    err = float(np.abs(final_state(r.x)).max())
    evaluations = rollouts - 1
    u = r.x.reshape(N, n)
    return Outcome(u, tau_max, float(r.fun), bool(r.success), int(r.nit), evaluations, seconds, err)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--intervals", type=int, default=10)
    a = p.parse_args()
    N = a.intervals
    print(f"UR5 point-to-point, {N} intervals of {1.0 / N:.3f} s, SLSQP")
    for name, analytic in [("analytical", True), ("finite differences", False)]:
        o = solve(N, 1.0 / N, analytic)
        print(
            f"{name:>18}: {o.seconds:6.2f} s, {o.iterations:3d} iterations, {o.evaluations:5d} rollouts, "
            f"cost {o.cost:.6f}, final error {o.final_error:.1e}, success {o.success}"
        )


if __name__ == "__main__":
    main()
