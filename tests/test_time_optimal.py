"""Time-optimal time scaling (book section 9.4): closed forms, TOPP-RA, dense limit checks,
feasibility reporting."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PPoly

import _twolink as tl
import mrkit
import mrkit.trajectory as tr


def prismatic_mass(mass: float) -> mrkit.OpenChain:
    """A single prismatic joint along x carrying a point mass (gravity along -z is held by the
    joint's structure): tau = mass * theta''."""
    S = np.array([[0, 0, 0, 1, 0, 0]], dtype=float).T
    G = np.diag([1e-3, 1e-3, 1e-3, mass, mass, mass])
    return mrkit.OpenChain.from_mr(np.eye(4), S, np.array([np.eye(4)] * 2), np.array([G]))


def pendulum(mass: float, length: float) -> mrkit.OpenChain:
    """A point mass on a massless rod, joint about y at the origin; theta = 0 is horizontal."""
    S = np.array([[0, 1, 0, 0, 0, 0]], dtype=float).T
    M = np.eye(4)
    M[0, 3] = length
    G = np.diag([0, 0, 0, mass, mass, mass]).astype(float)
    return mrkit.OpenChain.from_mr(M, S, np.array([M, np.eye(4)]), np.array([G]))


# --------------------------------------------------------------------------- closed forms


@pytest.mark.parametrize("D,m,F", [(2.0, 1.0, 3.0), (0.5, 4.0, 10.0), (3.0, 0.7, 1.3)])
def test_double_integrator_is_bang_bang(D: float, m: float, F: float) -> None:
    path = tr.JointPath.line([0.0], [D])
    r = tr.time_optimal(prismatic_mass(m), path, tau_max=[F])
    a = F / m
    T = 2 * np.sqrt(D / a)
    assert r.total_time == pytest.approx(T, rel=1e-10)
    sw = r.switch_points
    assert len(sw) == 1 and sw[0, 0] == pytest.approx(0.5, abs=1e-10) and sw[0, 3] == 1
    # the scaling is the triangle: s = (a/D) t^2 / 2 before T/2
    t = np.linspace(0, T / 2, 50)
    np.testing.assert_allclose(r.evaluate(t)[:, 0], 0.5 * (a / D) * t**2, atol=1e-10)


@pytest.mark.parametrize("D,m,F,v", [(2.0, 1.0, 3.0, 1.0), (1.0, 2.0, 4.0, 0.5)])
def test_double_integrator_with_velocity_limit_is_the_trapezoid(D, m, F, v) -> None:
    path = tr.JointPath.line([0.0], [D])
    r = tr.time_optimal(prismatic_mass(m), path, tau_max=[F], vel_max=[v])
    a = F / m
    assert r.total_time == pytest.approx(D / v + v / a, rel=1e-10)
    # the same as the book's trapezoid in s: v_s = v / D, a_s = a / D
    trap = tr.trapezoidal(v_max=v / D, a_max=a / D)
    assert trap.duration == pytest.approx(r.total_time, rel=1e-10)
    t = np.linspace(0, r.total_time, 301)
    np.testing.assert_allclose(r.evaluate(t)[:, :2], trap.evaluate(t, 1), atol=1e-8)


def test_pendulum_against_topp_ra_and_dense_limits() -> None:
    toppra = pytest.importorskip("toppra")
    import toppra.algorithm as ta
    import toppra.constraint as tc

    m, L, g = 1.0, 0.5, 9.81
    chain = pendulum(m, L)
    path = tr.JointPath.line([-1.0], [1.2])
    tau = 8.0  # above m g L = 4.9: the pendulum can be held anywhere
    r = tr.time_optimal(chain, path, tau_max=[tau])

    def inv_dyn(q, qd, qdd):  # closed form: I qdd - m g L cos q (a turn about +y lowers the mass)
        q, qdd = np.atleast_1d(q), np.atleast_1d(qdd)
        return m * L**2 * qdd - m * g * L * np.cos(q)

    # the closed-form model agrees with the chain's RNEA
    np.testing.assert_allclose(chain.rnea([0.3], [0.0], [0.7]), inv_dyn(0.3, 0.0, 0.7), atol=1e-12)
    tp = toppra.SplineInterpolator([0.0, 1.0], [[-1.0], [1.2]])
    cons = [
        tc.JointTorqueConstraint(
            inv_dyn,
            np.array([[-tau, tau]]),
            np.zeros(1),
            discretization_scheme=tc.DiscretizationType.Interpolation,
        )
    ]
    ref = ta.TOPPRA(cons, tp, gridpoints=np.linspace(0, 1, 1001)).compute_trajectory(0, 0)
    assert r.total_time <= ref.duration * 1.005
    assert r.total_time == pytest.approx(ref.duration, rel=5e-3)
    t = np.linspace(0, r.total_time, 20001)
    js = r.joint_trajectory(t)
    torque = inv_dyn(js.theta[:, 0], js.dtheta[:, 0], js.ddtheta[:, 0])
    assert np.max(np.abs(torque)) <= tau * (1 + 1e-6)


# --------------------------------------------------------------------------- TOPP-RA, 2R arm


def spline_path(seed: int) -> tuple[CubicSpline, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(1)
    for _ in range(seed + 1):
        way = np.cumsum(rng.normal(size=(5, 2)), axis=0)
    ss = np.linspace(0, 1, len(way))
    return CubicSpline(ss, way), ss, way


def topp_ra_time(ss, way, tau, vel=None, N=1000) -> float:
    toppra = pytest.importorskip("toppra")
    import toppra.algorithm as ta
    import toppra.constraint as tc

    cons = [
        tc.JointTorqueConstraint(
            tl.inverse_dynamics,
            np.stack([-tau, tau], 1),
            np.zeros(2),
            discretization_scheme=tc.DiscretizationType.Interpolation,
        )
    ]
    if vel is not None:
        cons.append(tc.JointVelocityConstraint(np.stack([-vel, vel], 1)))
    traj = ta.TOPPRA(
        cons, toppra.SplineInterpolator(ss, way), gridpoints=np.linspace(0, 1, N + 1)
    ).compute_trajectory(0, 0)
    return float(traj.duration)


def dense_violation(r: tr.TimeOptimalResult, tau: np.ndarray, vel=None) -> tuple[float, float]:
    t = np.linspace(0, r.total_time, 30001)
    js = r.joint_trajectory(t)
    torque = np.array(
        [tl.inverse_dynamics(q, qd, qdd) for q, qd, qdd in zip(js.theta, js.dtheta, js.ddtheta)]
    )
    tv = float(np.max(np.abs(torque) / tau - 1))
    vv = -1.0 if vel is None else float(np.max(np.abs(js.dtheta) / vel - 1))
    return tv, vv


@pytest.mark.parametrize("seed", [0, 1, 2, 3, 4, 5, 6])
def test_two_link_against_topp_ra(seed: int) -> None:
    spl, ss, way = spline_path(seed)
    path = tr.JointPath.from_scipy(spl)
    tau = np.array([40.0, 15.0])
    r = tr.time_optimal(tl.chain(), path, tau_max=tau, g=tl.GRAVITY)
    ref = topp_ra_time(ss, way, tau)
    assert r.total_time <= ref * 1.005, (r.total_time, ref)
    assert r.total_time >= ref * 0.99  # not faster than the optimum by more than the grid error
    tv, _ = dense_violation(r, tau)
    assert tv <= 1e-6
    # the state is continuous and sdot is the derivative of s
    t = np.linspace(0.01, r.total_time - 0.01, 2001)
    st = r.evaluate(t)
    h = 1e-6
    fd = (r.evaluate(t + h)[:, 0] - r.evaluate(t - h)[:, 0]) / (2 * h)
    np.testing.assert_allclose(fd, st[:, 1], atol=1e-5 * st[:, 1].max())


@pytest.mark.parametrize("seed", [0, 5])
def test_two_link_with_velocity_limits_against_topp_ra(seed: int) -> None:
    spl, ss, way = spline_path(seed)
    path = tr.JointPath.from_scipy(spl)
    tau = np.array([40.0, 15.0])
    vel = np.array([2.0, 3.0])
    r = tr.time_optimal(tl.chain(), path, tau_max=tau, vel_max=vel, g=tl.GRAVITY)
    ref = topp_ra_time(ss, way, tau, vel)
    assert ref * 0.99 <= r.total_time <= ref * 1.005
    tv, vv = dense_violation(r, tau, vel)
    assert tv <= 1e-6 and vv <= 1e-6


def test_chain_coefficients_match_closed_form() -> None:
    spl, _, _ = spline_path(2)
    path = tr.JointPath.from_scipy(spl)
    prob = tr.TimeOptimalProblem.for_chain(tl.chain(), path, tau_max=[40.0, 15.0], g=tl.GRAVITY)
    s = np.linspace(0, 1, 13)
    m, c, g = prob.coefficients(s)
    for k, sk in enumerate(s):
        want = tl.path_dynamics(path)(sk)
        np.testing.assert_allclose(m[k], want[0], atol=1e-10)
        np.testing.assert_allclose(c[k], want[1], atol=1e-10)
        np.testing.assert_allclose(g[k], want[2], atol=1e-10)
    # the motion cone of the problem is the free function's cone on these coefficients
    L, U = prob.motion_cone(s, 0.7)
    for k in range(len(s)):
        mc = tr.motion_cone(m[k], c[k], g[k], [-40, -15], [40, 15], 0.7)
        assert (L[k], U[k]) == pytest.approx((mc.L, mc.U), rel=1e-12)


def test_velocity_limit_curve_is_where_the_cone_closes() -> None:
    spl, _, _ = spline_path(0)
    prob = tr.TimeOptimalProblem.for_chain(
        tl.chain(), tr.JointPath.from_scipy(spl), [40.0, 15.0], g=tl.GRAVITY
    )
    s = np.linspace(0.02, 0.98, 41)
    v = prob.velocity_limit(s)
    L, U = prob.motion_cone(s, v * (1 - 1e-6))
    assert np.all(L <= U)
    L, U = prob.motion_cone(s, v * (1 + 1e-6))
    assert np.all(L > U)


def test_callable_problem_matches_chain_problem() -> None:
    spl, _, _ = spline_path(4)
    path = tr.JointPath.from_scipy(spl)
    a = tr.TimeOptimalProblem.for_chain(tl.chain(), path, [40.0, 15.0], g=tl.GRAVITY).solve()
    b = tr.TimeOptimalProblem.from_callable(
        tl.path_dynamics(path), 2, [40.0, 15.0], path=path
    ).solve()
    assert a.total_time == pytest.approx(b.total_time, rel=1e-8)


# --------------------------------------------------------------------------- feasibility


def test_gravity_the_torques_cannot_hold_is_reported() -> None:
    chain = pendulum(1.0, 0.5)  # m g L = 4.905 N m at the horizontal
    path = tr.JointPath.line([0.0], [0.5])
    with pytest.raises(ValueError, match="cannot hold the robot at rest"):
        tr.time_optimal(chain, path, tau_max=[3.0])
    # Lifting the mass from theta = 1.5 (low) to -1.5 (high) takes m g Δz = 9.78 J but the
    # torque can do at most 3 N m * 3 rad = 9 J of work: infeasible, although it can be held at
    # rest at both ends.
    path = tr.JointPath.line([1.5], [-1.5])
    with pytest.raises(ValueError, match="cannot get past"):
        tr.time_optimal(chain, path, tau_max=[3.0])
    # with 4.5 N m it swings through (it still could not hold the mass horizontal)
    r = tr.time_optimal(chain, path, tau_max=[4.5])
    assert r.total_time > 0


def test_invalid_limits_and_paths() -> None:
    chain = pendulum(1.0, 0.5)
    with pytest.raises(ValueError, match="tau_max"):
        tr.time_optimal(chain, tr.JointPath.line([0.0], [1.0]), tau_max=[-1.0])
    with pytest.raises(ValueError, match="path"):
        tr.time_optimal(chain, tr.JointPath.line([0.0, 1.0], [1.0, 2.0]), tau_max=[5.0])
    no_mass = mrkit.OpenChain.from_mr(np.eye(4), np.array([[0, 1, 0, 0, 0, 0]], dtype=float).T)
    with pytest.raises(ValueError, match="mass properties"):
        tr.time_optimal(no_mass, tr.JointPath.line([0.0], [1.0]), tau_max=[5.0])


def test_callback_errors_propagate() -> None:
    def bad(s: float):
        raise ZeroDivisionError("boom")

    prob = tr.TimeOptimalProblem.from_callable(bad, 1, tau_max=[1.0])
    with pytest.raises(ZeroDivisionError, match="boom"):
        prob.solve()


# --------------------------------------------------------------------------- near-stop paths


def near_stop_path(eps: float) -> PPoly:
    """A cubic in joint space with a near-cusp at s = 1/2: theta'(1/2) = eps (1, 1), while
    theta'' turns the direction there. theta = a + eps d3 u + d1 u^2 + d2 u^3, u = s - 1/2."""
    a, d1, d2, d3 = (np.array(v) for v in ([0.4, 1.0], [1.5, -1.0], [1.0, 2.0], [1.0, 1.0]))
    u0 = -0.5
    C = np.zeros((4, 1, 2))
    C[0, 0] = d2
    C[1, 0] = d1 + 3 * d2 * u0
    C[2, 0] = eps * d3 + 2 * d1 * u0 + 3 * d2 * u0**2
    C[3, 0] = a + eps * d3 * u0 + d1 * u0**2 + d2 * u0**3
    return PPoly(C, [0.0, 1.0])


@pytest.mark.parametrize("eps", [1e-3, 1e-4, 1e-5])
def test_path_that_nearly_stops_in_joint_space(eps: float) -> None:
    """Where theta'(s) ~ 0 every m_i(s) nearly vanishes and s'' = U is stiff: the bang-bang
    construction gives way to the fallback along the controllable set (it used to report this
    feasible path as infeasible and overshoot the limits at the final state). The arm can be held
    at rest anywhere (|g(theta)| < tau_max), so the path is feasible."""
    pp = near_stop_path(eps)
    path = tr.JointPath.from_scipy(pp)
    tau = np.array([40.0, 15.0])
    r = tr.time_optimal(tl.chain(), path, tau_max=tau, g=tl.GRAVITY)
    # the path does nearly stop in joint space, at speed along s
    dq = path.evaluate(0.5)[1]
    assert np.max(np.abs(dq)) <= 1.01 * eps
    tm = r.samples[np.argmin(np.abs(r.samples[:, 1] - 0.5))]
    assert tm[2] > 1.0
    # dense torque check through evaluate: tau = M(q) (q' s'' + q'' s'^2) + c + g, closed form
    t = np.linspace(0, r.total_time, 30001)
    st = r.evaluate(t)
    E = path.evaluate(st[:, 0])
    q, q1, q2 = E[:, 0], E[:, 1], E[:, 2]
    qd = q1 * st[:, 1:2]
    qdd = q1 * st[:, 2:3] + q2 * st[:, 1:2] ** 2
    torque = np.array([tl.inverse_dynamics(*z) for z in zip(q, qd, qdd)])
    assert np.max(np.abs(torque) / tau) <= 1 + 1e-6
    # the chain's RNEA agrees with the closed-form model on these states
    idx = np.arange(0, len(t), 997)
    np.testing.assert_allclose(
        tl.chain().rnea(q[idx], qd[idx], qdd[idx], g=tl.GRAVITY), torque[idx], atol=1e-9
    )
    # sdot is the derivative of s
    h = 1e-7
    ti = t[1:-1]
    fd = (r.evaluate(ti + h)[:, 0] - r.evaluate(ti - h)[:, 0]) / (2 * h)
    np.testing.assert_allclose(fd, st[1:-1, 1], atol=1e-3 * st[:, 1].max())
    # near the optimum: TOPP-RA on the identical path (a not-a-knot spline reproduces the cubic)
    ss = np.linspace(0, 1, 41)
    ref = topp_ra_time(ss, pp(ss), tau, N=2000)
    assert ref * 0.99 <= r.total_time <= ref * 1.005, (r.total_time, ref)


# --------------------------------------------------------------------------- tiny tangents


def tiny_tangent_path(q0, e, v, at_end: bool) -> PPoly:
    """theta(s) = q0 + b s + e s^2 with theta' = v (tiny) at s = 0 or at s = 1 (at_end): the
    path comes to (nearly) a standstill in joint space at that end while s keeps moving."""
    q0, e, v = (np.asarray(z, dtype=float) for z in (q0, e, v))
    C = np.zeros((3, 1, len(q0)))
    C[0, 0], C[1, 0], C[2, 0] = e, (v - 2 * e if at_end else v), q0
    return PPoly(C, [0.0, 1.0])


def check_dense_torque(chain, path, r, tau, g) -> float:
    """Largest relative torque-limit violation on 30,001 samples through evaluate, tau by the
    chain's RNEA along theta(s), theta' sdot, theta' sddot + theta'' sdot^2."""
    t = np.linspace(0, r.total_time, 30001)
    st = r.evaluate(t)
    E = path.evaluate(st[:, 0])
    q, q1, q2 = E[:, 0], E[:, 1], E[:, 2]
    qd = q1 * st[:, 1:2]
    qdd = q1 * st[:, 2:3] + q2 * st[:, 1:2] ** 2
    torque = chain.rnea(q, qd, qdd, g=g)
    return float(np.max(np.abs(torque) / tau - 1))


TWO_LINK_TINY = [
    ("line", 1e-6, (1.0, 0.0)),
    ("line", 1e-6, (0.6, -0.8)),
    ("line", 1e-8, (0.0, 1.0)),
    ("end", 1e-4, (0.6, 0.8)),
    ("end", 1e-6, (0.6, 0.8)),
    ("end", 1e-8, (-0.8, 0.6)),
    ("start", 1e-6, (0.6, 0.8)),
]


@pytest.mark.parametrize("kind,eps,d", TWO_LINK_TINY)
def test_two_link_path_with_tiny_tangent(kind: str, eps: float, d) -> None:
    """A tangent of 1e-6 (the robot barely moves per unit s; huge s-dot and s-ddot are allowed):
    feasible, since the torques hold the arm against gravity everywhere. The backward pass from
    (1, 0) used to reach zero speed on the stiff stretch where theta'(1) is tiny and reported
    'cannot come to rest at s = 1'."""
    q0, e = np.array([0.3, 0.5]), np.array([0.4, -0.3])
    d = np.asarray(d)
    if kind == "line":
        pp = tiny_tangent_path(q0, np.zeros(2), eps * d, False)
    else:
        pp = tiny_tangent_path(q0, e, eps * d, kind == "end")
    path = tr.JointPath.from_scipy(pp)
    s_tiny = 1.0 if kind == "end" else 0.0
    assert np.linalg.norm(path.evaluate(s_tiny)[1]) == pytest.approx(eps, rel=1e-6)
    tau = np.array([40.0, 15.0])  # |g(theta)| <= 23.1, 5.5 N m anywhere
    chain = tl.chain()
    r = tr.time_optimal(chain, path, tau_max=tau, g=tl.GRAVITY)
    assert r.total_time > 0 and np.isfinite(r.total_time)
    assert check_dense_torque(chain, path, r, tau, tl.GRAVITY) <= 1e-6
    st = r.evaluate(np.array([0.0, r.total_time]))
    np.testing.assert_allclose(st[:, :2], [[0, 0], [1, 0]], atol=1e-12)
    # sdot is the derivative of s, also across the stiff stretch (constant s-ddot steps there)
    t = np.linspace(0, r.total_time, 20001)[1:-1]
    h = 1e-7 * r.total_time
    fd = (r.evaluate(t + h)[:, 0] - r.evaluate(t - h)[:, 0]) / (2 * h)
    sd = r.evaluate(t)[:, 1]
    np.testing.assert_allclose(fd, sd, atol=1e-5 * sd.max())
    if kind == "line":
        # theta barely moves: M, g are constant to O(eps) and the Coriolis term is O(eps^2)
        # against m = M(q0) theta' = O(eps), a double integrator in s. Bang-bang with the
        # largest acceleration a+ = min_i U_i and deceleration a- = min_i |L_i| at rest over the
        # distance 1: peak speed v^2 = 2 a+ a- / (a+ + a-), T = v / a+ + v / a-. (TOPP-RA
        # reports such a line uncontrollable: its s-ddot bounds are ~1e7.)
        m = tl.mass(q0) @ (eps * d)
        gq = tl.gravity(q0)
        hi, lo = (tau - gq) / m, (-tau - gq) / m
        ap = np.min(np.where(m > 0, hi, lo))
        am = np.min(np.where(m > 0, -lo, -hi))
        v = np.sqrt(2 * ap * am / (ap + am))
        assert r.total_time == pytest.approx(v / ap + v / am, rel=1e-4)
    else:
        ss = np.linspace(0, 1, 41)
        ref = topp_ra_time(ss, pp(ss), tau, N=2000)
        assert ref * 0.99 <= r.total_time <= ref * 1.005, (r.total_time, ref)


@pytest.mark.parametrize("kind,eps", [("line", 1e-6), ("end", 1e-6), ("end", 1e-4)])
def test_ur5_path_with_tiny_tangent(kind: str, eps: float) -> None:
    from mrkit import robots

    chain = robots.ur5()
    g = (0.0, 0.0, -9.81)
    q0 = np.array([0.1, -1.0, 1.2, -0.5, 1.0, 0.2])
    e = np.array([0.3, 0.2, -0.3, 0.4, -0.2, 0.3])
    d = np.ones(6) / np.sqrt(6)
    pp = tiny_tangent_path(q0, np.zeros(6) if kind == "line" else e, eps * d, kind == "end")
    path = tr.JointPath.from_scipy(pp)
    ss = np.linspace(0, 1, 201)
    hold = np.abs(chain.gravity_forces(pp(ss), g=g)).max(0)
    tau = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
    assert np.all(hold < 0.5 * tau)
    r = tr.time_optimal(chain, path, tau_max=tau, g=g)
    assert check_dense_torque(chain, path, r, tau, g) <= 1e-6
    if kind == "end":  # TOPP-RA on the same path, with the chain's RNEA as its inverse dynamics
        toppra = pytest.importorskip("toppra")
        import toppra.algorithm as ta
        import toppra.constraint as tc

        def inv_dyn(q, qd, qdd):
            return chain.rnea(q, qd, qdd, g=g)

        ss = np.linspace(0, 1, 41)
        cons = [
            tc.JointTorqueConstraint(
                inv_dyn,
                np.stack([-tau, tau], 1),
                np.zeros(6),
                discretization_scheme=tc.DiscretizationType.Interpolation,
            )
        ]
        ref = (
            ta.TOPPRA(
                cons, toppra.SplineInterpolator(ss, pp(ss)), gridpoints=np.linspace(0, 1, 2001)
            )
            .compute_trajectory(0, 0)
            .duration
        )
        assert ref * 0.99 <= r.total_time <= ref * 1.005, (r.total_time, ref)


def test_tiny_tangent_with_gravity_the_torques_cannot_hold_is_still_reported() -> None:
    """The same tiny-tangent paths stay infeasible where the torques cannot hold the arm."""
    # the elbow's gravity torque grows monotonically towards the end, where theta' = 1e-6 d
    q0, e = np.array([0.7, 0.2]), np.array([0.4, -0.3])
    path = tr.JointPath.from_scipy(tiny_tangent_path(q0, e, 1e-6 * np.array([0.6, 0.8]), True))
    g0, g1 = (abs(tl.gravity(path.evaluate(s)[0])[1]) for s in (0.0, 1.0))
    assert g0 < 0.9 * g1
    with pytest.raises(ValueError, match="at s = 1 the limits cannot hold the robot at rest"):
        tr.time_optimal(tl.chain(), path, tau_max=[40.0, 0.95 * g1], g=tl.GRAVITY)
    assert tr.time_optimal(tl.chain(), path, tau_max=[40.0, 1.05 * g1], g=tl.GRAVITY).total_time > 0
    # held at both ends, but not in the middle (the elbow passes through horizontal)
    mid = tr.JointPath.from_scipy(tiny_tangent_path([0.3, -1.2], [0.0, -1.6], [0.0, 1e-6], True))
    qs = mid.evaluate(np.linspace(0, 1, 201))[:, 0]
    g2 = np.abs([tl.gravity(q)[1] for q in qs])
    assert g2.max() > 1.2 * max(g2[0], g2[-1])
    lim = 0.5 * (g2.max() + max(g2[0], g2[-1]))
    with pytest.raises(ValueError, match="infeasible"):
        tr.time_optimal(tl.chain(), mid, tau_max=[40.0, lim], g=tl.GRAVITY)


# --------------------------------------------------------------------------- rest-to-rest paths


def _concat(a: PPoly, b: PPoly) -> PPoly:
    """``a`` on [0, 1/2] and ``b`` on [1/2, 1] (both given on [0, 1]) as one PPoly."""
    k = a.c.shape[0]
    scale = (2.0 ** np.arange(k - 1, -1, -1))[:, None, None]  # s -> 2 s: power p gets 2^p
    return PPoly(
        np.concatenate([a.c * scale, b.c * scale], axis=1),
        np.concatenate([0.5 * a.x, 0.5 + 0.5 * b.x[1:]]),
    )


def rest_to_rest_case(seed: int):  # type: ignore[no-untyped-def]
    """A seeded random path at rest in joint space at both ends (theta'(0) = theta'(1) = 0):
    ``through`` (JointPath.through, 2 to 6 waypoints), a clamped CubicSpline, a path that goes
    A -> B and back towards A (it stops and reverses at s = 1/2), or two clamped splines joined
    at rest at s = 1/2; on the 2R arm or the UR5, with torque limits only, joint velocity limits,
    or joint velocity and acceleration limits."""
    from mrkit import robots

    rng = np.random.default_rng(1000 + seed)
    kind = ["through", "clamped", "reverse", "via-stop"][seed % 4]
    robot = ["2R", "UR5"][(seed // 4) % 2]
    lims = ["tau", "vel", "vel+acc"][(seed // 8) % 3]
    if robot == "2R":
        chain, g, q0, tau = tl.chain(), tl.GRAVITY, np.array([0.3, 0.5]), np.array([40.0, 15.0])
    else:
        chain, g = robots.ur5(), (0.0, 0.0, -9.81)
        q0, tau = (
            np.array([0.1, -1.0, 1.2, -0.5, 1.0, 0.2]),
            np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0]),
        )
    n = len(q0)
    K = int(rng.integers(2, 7))
    way = q0 + np.cumsum(rng.normal(scale=0.5, size=(K, n)), axis=0)
    ss = np.linspace(0, 1, K)
    if kind in ("through", "clamped"):
        pp = CubicSpline(ss, way, bc_type="clamped")
    elif kind == "reverse":
        A, B = way[0], way[0] + rng.normal(scale=0.8, size=n)
        pp = _concat(
            CubicSpline([0, 1], [A, B], bc_type="clamped"),
            CubicSpline([0, 1], [B, A + rng.normal(scale=0.3, size=n)], bc_type="clamped"),
        )
    else:
        w2 = way[-1] + np.cumsum(rng.normal(scale=0.5, size=(3, n)), axis=0)
        pp = _concat(
            CubicSpline(ss, way, bc_type="clamped"),
            CubicSpline(np.linspace(0, 1, 4), np.vstack([way[-1], w2]), bc_type="clamped"),
        )
    path = tr.JointPath.through(way) if kind == "through" else tr.JointPath.from_scipy(pp)
    vel = rng.uniform(0.5, 2.0, n) if "vel" in lims else None
    acc = rng.uniform(2.0, 8.0, n) if "acc" in lims else None
    return chain, g, tau, vel, acc, path, pp


def topp_ra_on_ppoly(chain, g, tau, vel, acc, pp, inv=None, N=2000) -> float:  # type: ignore[no-untyped-def]
    """TOPP-RA's duration on the identical path (the PPoly itself), N + 1 grid points."""
    pytest.importorskip("toppra")
    import toppra.algorithm as ta
    import toppra.constraint as tc
    from toppra.interpolator import AbstractGeometricPath

    class Path(AbstractGeometricPath):
        d = (pp, pp.derivative(), pp.derivative(2))

        def __call__(self, s, order=0):  # type: ignore[no-untyped-def]
            return self.d[order](s)

        @property
        def dof(self) -> int:
            return int(pp.c.shape[-1])

        @property
        def path_interval(self):  # type: ignore[no-untyped-def]
            return np.array([0.0, 1.0])

    n = len(tau)
    if inv is None:

        def inv(q, qd, qdd):  # type: ignore[no-untyped-def]
            return chain.rnea(q, qd, qdd, g=g)

    cons = [
        tc.JointTorqueConstraint(
            inv,
            np.stack([-tau, tau], 1),
            np.zeros(n),
            discretization_scheme=tc.DiscretizationType.Interpolation,
        )
    ]
    if vel is not None:
        cons.append(tc.JointVelocityConstraint(np.stack([-vel, vel], 1)))
    if acc is not None:
        cons.append(
            tc.JointAccelerationConstraint(
                np.stack([-acc, acc], 1), discretization_scheme=tc.DiscretizationType.Interpolation
            )
        )
    traj = ta.TOPPRA(cons, Path(), gridpoints=np.linspace(0, 1, N + 1)).compute_trajectory(0, 0)
    assert traj is not None, "TOPP-RA found no solution"
    return float(traj.duration)


@pytest.mark.parametrize("seed", range(24))
def test_rest_to_rest_paths_against_topp_ra(seed: int) -> None:
    """Paths whose tangent is zero at both ends (and for half of them at s = 1/2, where the
    path stops or reverses): every one used to fail with 'zero speed inside the path'. Total
    time within +0.5 % of TOPP-RA's on the identical path (2001 grid points); torque, velocity
    and acceleration limits held at 4000 dense times to 1e-6 relative."""
    chain, g, tau, vel, acc, path, pp = rest_to_rest_case(seed)
    s = np.linspace(0, 1, 101)
    np.testing.assert_allclose(path.evaluate(s)[:, 0], pp(s), atol=1e-12)  # the same path
    np.testing.assert_allclose(path.evaluate([0.0, 1.0])[:, 1], 0.0, atol=1e-12)  # at rest
    r = tr.time_optimal(chain, path, tau_max=tau, vel_max=vel, acc_max=acc, g=g)
    inv = tl.inverse_dynamics if len(tau) == 2 else None
    ref = topp_ra_on_ppoly(chain, g, tau, vel, acc, pp, inv)
    assert ref * 0.99 <= r.total_time <= ref * 1.005, (r.total_time, ref)
    t = np.linspace(0, r.total_time, 4000)
    js = r.joint_trajectory(t)
    if inv is not None:  # the arm's closed-form model, independent of mrkit's RNEA
        torque = np.array([inv(*z) for z in zip(js.theta, js.dtheta, js.ddtheta)])
    else:
        torque = chain.rnea(js.theta, js.dtheta, js.ddtheta, g=g)
    assert np.max(np.abs(torque) / tau) <= 1 + 1e-6
    if vel is not None:
        assert np.max(np.abs(js.dtheta) / vel) <= 1 + 1e-6
    if acc is not None:
        assert np.max(np.abs(js.ddtheta) / acc) <= 1 + 1e-6
    # at rest in joint space at both ends; s runs from 0 to 1; sdot is the derivative of s
    np.testing.assert_allclose(js.dtheta[[0, -1]], 0.0, atol=1e-9)
    np.testing.assert_allclose(js.theta[[0, -1]], pp([0.0, 1.0]), atol=1e-12)
    st = r.evaluate(t)
    h = 1e-7 * r.total_time
    fd = (r.evaluate(t[1:-1] + h)[:, 0] - r.evaluate(t[1:-1] - h)[:, 0]) / (2 * h)
    np.testing.assert_allclose(fd, st[1:-1, 1], atol=2e-3 * st[:, 1].max())


def test_joint_path_through_is_the_clamped_spline_and_solves() -> None:
    """``JointPath.through`` (the example of docs/trajectory.md): a clamped C2 spline, at rest
    at both ends, solved on the UR5 within 0.5 % of TOPP-RA on scipy's clamped spline."""
    from mrkit import robots

    way = np.array(
        [
            [0.0, -1.2, 1.0, 0.0, 1.2, 0.0],
            [0.8, -0.6, 0.4, 0.5, 1.0, 0.3],
            [1.2, -1.0, 0.9, 0.2, 0.6, 0.0],
        ]
    )
    path = tr.JointPath.through(way)
    spl = CubicSpline(np.linspace(0, 1, 3), way, bc_type="clamped")
    s = np.linspace(0, 1, 57)
    E = path.evaluate(s)
    for d in range(3):
        np.testing.assert_allclose(E[:, d], spl(s, d), atol=1e-12)
    tau = np.array([150.0, 150.0, 150.0, 28.0, 28.0, 28.0])
    ur5 = robots.ur5()
    r = tr.time_optimal(ur5, path, tau_max=tau, vel_max=3.0)
    ref = topp_ra_on_ppoly(ur5, (0.0, 0.0, -9.81), tau, np.full(6, 3.0), None, spl)
    assert ref * 0.99 <= r.total_time <= ref * 1.005, (r.total_time, ref)


# --------------------------------------------------------------------------- hostile input


def test_absurd_grid_sizes_are_refused_quickly() -> None:
    path = tr.JointPath.line([0.0], [1.0])
    for grid in (2**63, 2**40, 100_001, 9, 0, -1, 2.5):
        with pytest.raises(ValueError, match="grid"):
            tr.time_optimal(prismatic_mass(1.0), path, tau_max=[1.0], grid=grid)
    for grid in ("2000", None, True):
        with pytest.raises(TypeError, match="grid"):
            tr.time_optimal(prismatic_mass(1.0), path, tau_max=[1.0], grid=grid)  # type: ignore[arg-type]


def test_a_path_that_does_not_move_is_a_value_error() -> None:
    """A zero-length path (theta(s) constant) has no time scaling: every row is free of s'' and
    s'^2 and nothing bounds the speed (it used to return total_time 0 with inf samples)."""
    from mrkit import robots

    th = np.array([0.1, -1.0, 1.2, -0.5, 1.0, 0.2])
    with pytest.raises(ValueError, match="path.*does not move"):
        tr.time_optimal(robots.ur5(), tr.JointPath.line(th, th), tau_max=150.0)
    # zero dynamics from a callable (it used to return NaN)
    prob = tr.TimeOptimalProblem.from_callable(lambda s: ([0.0], [0.0], [0.0]), 1, tau_max=[1.0])
    with pytest.raises(ValueError, match="dynamics are zero"):
        prob.solve()
    # a path that stands still on a stretch in the middle
    a = CubicSpline([0, 1], [[0.0, 0.0], [1.0, -0.5]], bc_type="clamped")
    still = PPoly(np.zeros((4, 1, 2)), [0.0, 1.0])
    still.c[-1, 0] = [1.0, -0.5]
    with pytest.raises(ValueError, match="stands still"):
        tr.time_optimal(
            tl.chain(),
            tr.JointPath.from_scipy(_concat(a, still)),
            tau_max=[40.0, 15.0],
            g=tl.GRAVITY,
        )


def test_non_finite_dynamics_are_reported() -> None:
    prob = tr.TimeOptimalProblem.from_callable(
        lambda s: ([2.0], [np.nan if s > 0.5 else 0.0], [0.0]), 1, tau_max=[3.0]
    )
    with pytest.raises(ValueError, match="dynamics.*(NaN|non-finite)"):
        prob.solve()


def test_limits_of_the_wrong_length_name_the_argument() -> None:
    path = tr.JointPath.line([0.0, 0.0], [1.0, -1.0])
    for name in ("tau_max", "tau_min", "vel_max", "acc_max"):
        kw = {"tau_max": [40.0, 15.0], name: [1.0, 2.0, 3.0]}
        with pytest.raises(ValueError, match=rf"{name}: expected a number or shape \(2,\)"):
            tr.time_optimal(tl.chain(), path, g=tl.GRAVITY, **kw)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="tau_max"):
        tr.time_optimal(tl.chain(), path, tau_max=None, g=tl.GRAVITY)  # type: ignore[arg-type]
    # a number (or one value) applies to every joint
    r1 = tr.time_optimal(tl.chain(), path, tau_max=40.0, g=tl.GRAVITY)
    r2 = tr.time_optimal(tl.chain(), path, tau_max=[40.0, 40.0], g=tl.GRAVITY)
    assert r1.total_time == r2.total_time
