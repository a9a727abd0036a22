"""Practice exercises of chapter 9, computed from first principles with mrkit (and SymPy)."""

import numpy as np
import pytest
import sympy as sp

import mrkit
import mrkit.modern_robotics as mr
import mrkit.trajectory as tr

# ---------------------------------------------------------------- 9.1: WAM, Cartesian vs screw

L1, L2, L3, W1 = 0.55, 0.3, 0.06, 0.045  # the WAM of book section 4.1.3, in metres
WAM_M = np.eye(4)
WAM_M[2, 3] = L1 + L2 + L3
# body screw axes: revolute about z or y through the shoulder (0, 0, 0), the elbow (W1, 0, L1)
# and the wrist (0, 0, L1 + L2), expressed in the end-effector frame: v = -w x q
WAM_B = np.array(
    [
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, L1 + L2 + L3, 0, 0],
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, L2 + L3, 0, W1],
        [0, 0, 1, 0, 0, 0],
        [0, 1, 0, L3, 0, 0],
        [0, 0, 1, 0, 0, 0],
    ],
    dtype=float,
).T
R2 = np.sqrt(2) / 2
X_START = np.array([[R2, 0, R2, -0.2], [-R2, 0, R2, 0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])
X_END = np.array([[-R2, 0, R2, -0.2], [-R2, 0, -R2, -0.1], [0, -1, 0, 0.4], [0, 0, 0, 1]])


def test_9_1_wam_axes_from_geometry() -> None:
    # each body axis is the space axis (w, -w x q) mapped by Ad_{M^-1}
    pts = [
        np.zeros(3),
        np.zeros(3),
        np.zeros(3),
        np.array([W1, 0, L1]),
        np.zeros(3),
        np.array([0, 0, L1 + L2]),
        np.zeros(3),
    ]
    ws = [np.array(w, float) for w in ([0, 0, 1], [0, 1, 0]) * 3] + [np.array([0, 0, 1.0])]
    S = np.array([np.hstack([w, -np.cross(w, q)]) for w, q in zip(ws, pts)]).T
    np.testing.assert_allclose(mr.Adjoint(mr.TransInv(WAM_M)) @ S, WAM_B, atol=1e-15)


@pytest.mark.parametrize("fn", [tr.cartesian_trajectory, tr.screw_trajectory])
def test_9_1_trajectories_and_plots(fn) -> None:
    t = np.linspace(0, 5, 11)
    r = fn(X_START, X_END, tr.cubic(5.0), t)
    np.testing.assert_allclose(r.poses[0], X_START, atol=1e-14)
    np.testing.assert_allclose(r.poses[-1], X_END, atol=1e-12)
    drop = (mr.CartesianTrajectory if fn is tr.cartesian_trajectory else mr.ScrewTrajectory)(
        X_START, X_END, 5, 11, 3
    )
    np.testing.assert_allclose(r.poses, np.array(drop), atol=1e-12)
    if fn is tr.cartesian_trajectory:
        # straight line in position: x, z constant, y from 0.1 to -0.1
        np.testing.assert_allclose(r.poses[:, 0, 3], -0.2, atol=1e-15)
        np.testing.assert_allclose(r.poses[:, 2, 3], 0.4, atol=1e-15)
    else:
        # the screw path's origin leaves the straight line (x changes)
        assert np.ptp(r.poses[:, 0, 3]) > 0.02
    pytest.importorskip("matplotlib")
    from mrkit import plot_trajectory as pt

    fig = pt.plot_pose_trajectory(t, r.poses)
    assert len(fig.axes) == 2
    ys = fig.axes[1].lines[0].get_ydata()
    np.testing.assert_allclose(ys, mrkit.so3.log(r.poses[:, :3, :3])[:, 0], atol=1e-12)


def test_9_1c_both_trajectories_are_feasible_ignoring_joint_limits() -> None:
    # The printed solution says the screw trajectory leaves the workspace. With the joint limits
    # ignored, as the exercise says, IK converges at all 11 frames of both trajectories (warm
    # started from the previous frame), and the wrist centre stays 0.456 to 0.477 m from the
    # shoulder, well inside the reachable shell [|sqrt(W1^2+L1^2) - sqrt(W1^2+L2^2)|, L1 + L2].
    rng = np.random.default_rng(0)
    lo = abs(np.hypot(W1, L1) - np.hypot(W1, L2))
    for fn in (mr.CartesianTrajectory, mr.ScrewTrajectory):
        traj = fn(X_START, X_END, 5, 11, 3)
        for _ in range(200):
            th, ok = mr.IKinBody(WAM_B, WAM_M, traj[0], rng.uniform(-np.pi, np.pi, 7), 1e-6, 1e-6)
            if ok:
                break
        assert ok
        for X in traj:
            th, ok = mr.IKinBody(WAM_B, WAM_M, X, th, 1e-6, 1e-6)
            assert ok
            np.testing.assert_allclose(mr.FKinBody(WAM_M, WAM_B, th), X, atol=1e-5)
            wrist = X[:3, 3] - X[:3, :3] @ [0, 0, L3]
            assert lo + 0.1 < np.linalg.norm(wrist) < L1 + L2 - 0.3


# ---------------------------------------------------------------- 9.2: cubic switching to quintic


def test_9_2_switching_time_scaling_with_sympy() -> None:
    t = sp.symbols("t")
    a = sp.symbols("a0:6")
    q = sum(ai * t**i for i, ai in enumerate(a))
    eqs = [
        q.subs(t, 1) - sp.Rational(1, 2),
        sp.diff(q, t).subs(t, 1) - sp.Rational(3, 4),
        sp.diff(q, t, 2).subs(t, 1),
        q.subs(t, 2) - 1,
        sp.diff(q, t).subs(t, 2),
        sp.diff(q, t, 2).subs(t, 2),
    ]
    sol = sp.solve(eqs, a)
    quintic = sp.expand(q.subs(sol))
    # the printed solution is right
    assert quintic == sp.expand(
        -3 + 12 * t - 18 * t**2 + 14 * t**3 - sp.Rational(21, 4) * t**4 + sp.Rational(3, 4) * t**5
    )
    cubic = sp.Rational(3, 4) * t**2 - sp.Rational(1, 4) * t**3
    # mrkit: the cubic of T = 2 on [0, 1], then the polynomial from the boundary conditions
    c = tr.polynomial(0.0, 1.0, [0.0, 0.0], [0.5, 0.75])
    assert float(c.sddot(1.0)) == pytest.approx(0.0, abs=1e-12)  # the cubic ends with s'' = 0
    s = tr.piecewise(c, tr.polynomial(1.0, 2.0, [0.5, 0.75, 0.0], [1.0, 0.0, 0.0]))
    tt = np.linspace(0, 2, 41)
    f = sp.lambdify(t, sp.Piecewise((cubic, t < 1), (quintic, True)))
    df = sp.lambdify(t, sp.Piecewise((sp.diff(cubic, t), t < 1), (sp.diff(quintic, t), True)))
    np.testing.assert_allclose(s(tt), [f(x) for x in tt], atol=1e-12)
    np.testing.assert_allclose(s.sdot(tt), [df(x) for x in tt], atol=1e-12)
    # the local coefficients of the quintic piece are the global ones shifted to tau = t - 1
    tau = sp.symbols("tau")
    local = sp.Poly(sp.expand(quintic.subs(t, tau + 1)), tau).all_coeffs()[::-1]
    np.testing.assert_allclose(s.coefficients[1], [float(v) for v in local], atol=1e-12)


# ---------------------------------------------------------------- 9.5: trapezoid as sdot(s)


def test_9_5_first_trapezoid_segment_in_the_phase_plane() -> None:
    t, a, s = sp.symbols("t a s", positive=True)
    st = a * t**2 / 2
    t_of_s = sp.solve(sp.Eq(st, s), t)[0]
    sdot_of_s = sp.simplify(sp.diff(st, t).subs(t, t_of_s))
    assert sp.simplify(sdot_of_s - sp.sqrt(2 * a * s)) == 0
    # mrkit's trapezoid follows it during the acceleration phase
    sc = tr.trapezoidal(v_max=0.5, a_max=2.0)
    tt = np.linspace(0, 0.5 / 2.0, 20)
    ev = sc.evaluate(tt)
    np.testing.assert_allclose(ev[:, 1], np.sqrt(2 * 2.0 * ev[:, 0]), atol=1e-12)


# ---------------------------------------------------------------- 9.6: the motion cone


def test_9_6_motion_cone() -> None:
    # joint 1: -10 <= sdd + 3*4 + 0 <= 10 -> [-22, -2]; joint 2: -10 <= -sdd - 12 + 5 <= 10
    # -> [-17, 3]; the cone is [max L, min U] = [-17, -2], nonempty: the robot can stay on the path.
    m, c, g = [1.0, -1.0], [3.0, -3.0], [0.0, 5.0]
    mc = tr.motion_cone(m, c, g, [-10, -10], [10, 10], sdot=2.0)
    np.testing.assert_array_equal(mc.lower_joint, [-22, -17])
    np.testing.assert_array_equal(mc.upper_joint, [-2, 3])
    assert (mc.L, mc.U) == (-17.0, -2.0) and mc.feasible
    # the same numbers from the time-optimal machinery (a path whose m, c, g are those numbers)
    prob = tr.TimeOptimalProblem.from_callable(lambda s: (m, c, g), 2, tau_max=[10.0, 10.0])
    L, U = prob.motion_cone(0.5, 2.0)
    assert (float(L), float(U)) == (-17.0, -2.0)
    # with x = sdot^2: row 1 gives [-10 - 3x, 10 - 3x], row 2 [-5 - 3x, 15 - 3x]; equal slopes,
    # so the cone [-5 - 3x, 10 - 3x] never closes: no velocity limit at this s.
    assert np.isinf(float(prob.velocity_limit(0.5)))
