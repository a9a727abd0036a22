"""Iterative algorithms stop with a clear error when their intermediate values overflow.

A NaN or infinite Jacobian, pose error, mass matrix or state ends the iteration with a
``RuntimeError`` naming the computation (as NumPy's ``LinAlgError("SVD did not converge")``): no
SVD is ever fed NaN (nalgebra's loops forever on it, or panics with "Singular value was NaN"),
and no NaN is returned as a result. The calls that used to hang run in a subprocess with a
timeout so that a regression fails instead of stalling the suite.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr
from mrkit import robots, se3, so3

UR5 = robots.ur5()


def run_isolated(code: str, timeout: float = 60.0) -> str:
    """Run `code` in a fresh interpreter; a crash, a panic or a hang fails the calling test."""
    p = subprocess.run(
        [sys.executable, "-c", textwrap.dedent(code)],
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert p.returncode == 0, f"exit {p.returncode}\n{p.stdout}\n{p.stderr[-3000:]}"
    assert "PanicException" not in p.stdout + p.stderr
    return p.stdout


@pytest.mark.parametrize("n", [7, 2, 6])
@pytest.mark.parametrize("fn", ["IKinBody", "IKinSpace"])
def test_dropin_ik_with_overflowing_screws_stops_with_an_error(fn: str, n: int) -> None:
    """(6, 7) used to loop forever in the SVD, (6, 2) to panic inside it."""
    out = run_isolated(f"""
        import numpy as np, mrkit.modern_robotics as mr
        try:
            mr.{fn}(np.full((6, {n}), 1e200), np.eye(4), np.eye(4), np.full({n}, 0.1), 1e-6, 1e-6)
        except RuntimeError as e:
            print("RuntimeError:", e)
        """)
    assert out.startswith(f"RuntimeError: {fn}: NaN or infinite intermediate values"), out


def test_dropin_ik_still_solves_ordinary_and_degenerate_problems() -> None:
    M, S, _, _ = UR5.to_mr()
    th = np.array([0.3, -0.8, 1.1, 0.4, -0.2, 0.7])
    T = mr.FKinSpace(M, S, th)
    sol, ok = mr.IKinSpace(S, M, T, th + 0.05, 1e-10, 1e-10)
    assert ok
    np.testing.assert_allclose(mr.FKinSpace(M, S, sol), T, atol=1e-9)
    # No joints: nothing to move, success exactly when the target is the home pose.
    assert mr.IKinBody(np.zeros((6, 0)), np.eye(4), np.eye(4), np.zeros(0), 1e-6, 1e-6)[1]
    assert not mr.IKinBody(
        np.zeros((6, 0)), np.eye(4), se3.exp([0, 0, 0, 1, 0, 0]), np.zeros(0), 1e-6, 1e-6
    )[1]
    # A zero screw list: J = 0, pinv(J) = 0, the iteration stays put (20 iterations, no error).
    sol, ok = mr.IKinBody(
        np.zeros((6, 3)), np.eye(4), se3.exp([0, 0, 0, 1, 0, 0]), np.ones(3), 1e-6, 1e-6
    )
    assert not ok
    np.testing.assert_array_equal(sol, np.ones(3))


def test_dropin_ik_nan_tolerance_never_counts_as_converged() -> None:
    with pytest.raises(
        ValueError, match=r"eomg: expected a (tolerance( >= 0)?|finite real number), got (NaN|nan)"
    ):
        mr.IKinBody(np.eye(6)[:, :2], np.eye(4), np.eye(4), np.zeros(2), np.nan, 1e-6)


@pytest.mark.parametrize("timeout", [1e308, 1e20, float("inf")])
def test_ik_huge_timeout_means_no_limit(timeout: float) -> None:
    th = np.array([0.3, -0.8, 1.1, 0.4, -0.2, 0.7])
    r = UR5.ik(UR5.fk(th), theta0=th + 0.1, timeout=timeout)
    assert r.converged
    np.testing.assert_allclose(UR5.fk(r.theta), UR5.fk(th), atol=1e-8)


@pytest.mark.parametrize("timeout", [-1.0, 0.0, float("nan"), -float("inf")])
def test_ik_invalid_timeout_is_a_value_error(timeout: float) -> None:
    with pytest.raises(ValueError, match=r"^timeout: expected a positive number of seconds"):
        UR5.ik(np.eye(4), timeout=timeout)


def test_robust_ik_with_an_overflowing_target_returns_its_own_start() -> None:
    """A target near 1e308 makes the cost overflow to inf, so no step is ever accepted: the
    result is not converged and holds the first start, not a configuration left in the
    thread's workspace by an earlier solve."""
    S = np.array([[0, 0, 0, 0, 0, 1], [0, 0, 0, 1, 0, 0]], dtype=float).T
    c = mrkit.OpenChain.from_mr(np.eye(4), S)
    T = np.eye(4)
    T[:3, 3] = [0.5, 0, 0.7]
    assert c.ik(T, theta0=[0.1, 0.1]).converged  # leaves (0.7, 0.5) in the workspace
    T[:3, 3] = [1e308, 0, 1e308]
    r = c.ik(T, theta0=[0.25, -0.5], max_restarts=3)
    assert not r.converged
    np.testing.assert_array_equal(r.theta, [0.25, -0.5])


def test_simulation_divergence_is_a_runtime_error_naming_the_step() -> None:
    tau = np.full((50, 6), 1e300)
    with pytest.raises(RuntimeError, match=r"^simulation diverged at step 1 of 50"):
        UR5.simulate(np.zeros(6), np.zeros(6), tau, 0.1)
    # The reference's last torque row is unused: 19 steps.
    with pytest.raises(RuntimeError, match=r"^simulation diverged at step \d+ of 19"):
        mr.ForwardDynamicsTrajectory(
            np.zeros(6),
            np.zeros(6),
            np.full((20, 6), 1e150),
            [0, 0, -9.81],
            np.zeros((20, 6)),
            *UR5.to_mr()[2:],
            UR5.to_mr()[1],
            0.5,
            2,
        )


def test_simulation_work_is_bounded_before_it_starts() -> None:
    out = run_isolated("""
        import numpy as np
        from mrkit import robots
        ur5 = robots.ur5()
        for k in (10**18, 2**63):
            try:
                ur5.simulate(np.zeros(6), np.zeros(6), np.ones((5, 6)), 0.1, substeps=k)
            except ValueError as e:
                print(str(e).split(" (")[0])
        """)
    assert out.splitlines() == [
        "substeps: 5 steps of 1000000000000000000 sub-steps each",
        "substeps: 5 steps of 9223372036854775808 sub-steps each",
    ]


def test_task_mass_matrix_refuses_an_overflowed_mass_matrix() -> None:
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 0, 0, 0, 1]], dtype=float).T
    c = mrkit.OpenChain.from_mr(np.eye(4), S, np.stack([np.eye(4)] * 3), np.stack([np.eye(6)] * 2))
    lam = c.task_mass_matrix([0.3, 0.5])
    assert np.isfinite(lam).all()
    with pytest.raises(RuntimeError, match="^task_mass_matrix: NaN or infinite"):
        c.task_mass_matrix([0.0, 1e308])


@pytest.mark.parametrize("scale", [5e-324, 1e-310, 1e-300, 1.0, 1e300])
def test_projections_of_subnormal_and_huge_matrices(scale: float) -> None:
    """The projection is invariant under positive scaling; 5e-324 used to give NaN."""
    m = np.full((3, 3), scale)
    want = so3.project(np.ones((3, 3)))
    for p in (so3.project(m), mr.ProjectToSO3(m)):
        np.testing.assert_allclose(p, want, atol=1e-14)
        np.testing.assert_allclose(p.T @ p, np.eye(3), atol=1e-14)
    T = np.eye(4)
    T[:3, :3] = m
    for p in (se3.project(T), mr.ProjectToSE3(T)):
        np.testing.assert_allclose(p[:3, :3], want, atol=1e-14)
    # The distance ‖s 1 − R‖_F, computed by NumPy without overflow: s ‖1 − R/s‖ for large s.
    d = so3.distance(m)
    if scale >= 1:
        exact = scale * np.linalg.norm(np.ones((3, 3)) - want / scale)
    else:
        exact = np.linalg.norm(m - want)
    assert np.isfinite(d)
    assert d == pytest.approx(exact, rel=1e-12)
    assert se3.distance(T) == pytest.approx(exact, rel=1e-12)
