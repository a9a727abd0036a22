"""The general loop-closure form (book sections 7.2-7.3) against the dedicated mechanisms: the
3xRPR rebuilt as two loops of nine joints (R-P-R legs, prismatic joints actuated) must give the
same forward kinematics, forward Jacobian and singularities as ThreeRPR; bad descriptions raise."""

import numpy as np
import pytest

from mrkit import se3
from mrkit.closed_chains import LoopChain, ThreeRPR

BASE = np.array([[0, 0], [4, 0], [1, 3.5]], float)
PLAT = np.array([[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]], float)
HOME = np.array([-1.2, 1.5, 1.2])  # well away from the singularity near phi = 0.1


def rz(q):
    return [0, 0, 1, q[1], -q[0], 0]


def rpr_loops(home=HOME):
    """Joints 3i, 3i+1, 3i+2: base revolute, prismatic along the leg, platform revolute."""
    c, s = np.cos(home[0]), np.sin(home[0])
    R = np.array([[c, -s], [s, c]])
    pivots = home[1:] + PLAT @ R.T
    screws = []
    for a, b in zip(BASE, pivots):
        u = (b - a) / np.linalg.norm(b - a)
        screws += [rz(a), [0, 0, 0, u[0], u[1], 0], rz(b)]
    leg = lambda i: [3 * i, 3 * i + 1, 3 * i + 2]
    back = lambda i: [(3 * i + 2, -1), (3 * i + 1, -1), (3 * i, -1)]
    T0 = np.eye(4)
    T0[:2, :2], T0[:2, 3] = R, home[1:]
    return LoopChain(
        screws,
        loops=[leg(0) + back(1), leg(0) + back(2)],
        actuated=[1, 4, 7],
        end_effector=(leg(0), T0),
        planar=True,
    )


def pose_of(T):
    return np.array([np.arctan2(T[1, 0], T[0, 0]), T[0, 3], T[1, 3]])


def test_three_rpr_as_loops_matches_the_dedicated_mechanism():
    m = ThreeRPR(BASE, PLAT)
    lc = rpr_loops()
    assert lc.dof == 9 and lc.passive == [0, 2, 3, 5, 6, 8]
    L0 = m.ik(HOME)
    rng = np.random.default_rng(0)
    for _ in range(20):
        dl = rng.uniform(-0.15, 0.15, 3)
        th = np.zeros(9)
        th[[1, 4, 7]] = dl
        r = lc.solve_passive(th)
        assert r.converged and r.residual < 1e-12
        pose = pose_of(lc.end_effector(r.theta))
        np.testing.assert_allclose(m.ik(pose), L0 + dl, atol=1e-10)
        assert np.abs(m.fk_all(L0 + dl) - pose).max(axis=1).min() < 1e-9
        # Forward Jacobian: space twist (omega_z, v) -> pose rates (phidot, pdot = v + w x p).
        Ja = lc.forward_jacobian(r.theta)
        w, v = Ja[2], Ja[3:5]
        rates = np.vstack([w, v + np.outer([-pose[2], pose[1]], w)])
        np.testing.assert_allclose(rates, m.jacobian(pose), atol=1e-9)
        # Passive rates satisfy the differentiated closure.
        H = lc.constraint_jacobian(r.theta)
        dp = lc.passive_jacobian(r.theta)
        np.testing.assert_allclose(H[:, lc.actuated] + H[:, lc.passive] @ dp, 0, atol=1e-12)


def test_statics_by_virtual_work_against_differences_of_fk():
    # tau = J_a^T F must do the work F . V_s, with the twist V_s taken from central
    # differences of the end-effector pose as each actuated joint moves (FK by solve_passive).
    lc = rpr_loops()
    th = lc.solve_passive(np.r_[0, 0.05, 0, 0, -0.04, 0, 0, 0.03, 0]).theta
    F = np.random.default_rng(2).normal(size=6)
    tau = lc.actuator_forces(th, F)
    h = 1e-6
    for k, j in enumerate(lc.actuated):
        T = []
        for s in (h, -h):
            q = th.copy()
            q[j] += s
            r = lc.solve_passive(q)
            assert r.converged
            T.append(lc.end_effector(r.theta))
        V = se3.log(T[0] @ np.linalg.inv(T[1])) / (2 * h)
        assert tau[k] == pytest.approx(F @ V, abs=1e-7)
    np.testing.assert_allclose(lc.actuator_forces(np.stack([th, th]), F), [tau, tau], atol=1e-14)


def test_singularity_agrees_with_the_dedicated_mechanism():
    m = ThreeRPR(BASE, PLAT)
    f = lambda phi: np.linalg.det(m.inverse_jacobian([phi, 1.5, 1.2]))
    grid = np.linspace(-3.1, 3.1, 401)
    k = np.nonzero(np.sign([f(g) for g in grid[:-1]]) != np.sign([f(g) for g in grid[1:]]))[0][0]
    lo, hi = grid[k], grid[k + 1]
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if np.sign(f(lo)) != np.sign(f(mid)) else (mid, hi)
    sing = rpr_loops(np.array([lo, 1.5, 1.2])).singularity(np.zeros(9))
    assert sing.actuator and not sing.configuration_space
    assert not rpr_loops().singularity(np.zeros(9)).any
    with pytest.raises(ValueError, match="actuator singularity"):
        rpr_loops(np.array([lo, 1.5, 1.2])).forward_jacobian(np.zeros(9))


def test_spatial_loop_closure_jacobian_against_differences():
    # A spatial RSSR-like loop made of revolute joints: its H must match differences of h.
    rng = np.random.default_rng(1)
    screws = []
    for _ in range(7):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        q = rng.normal(size=3)
        screws.append(np.concatenate([w, -np.cross(w, q)]))
    lc = LoopChain(screws, loops=[list(range(7))], actuated=[0])
    th = rng.normal(scale=0.1, size=7)
    H = lc.constraint_jacobian(th)
    h = 1e-6
    for j in range(7):
        e = np.zeros(7)
        e[j] = h
        # At a configuration that does not close, d log(T)/dt differs from Tdot T^-1; compare
        # the right-invariant differential directly.
        Tp = se3.exp(np.zeros(6))
        fwd = [se3.exp(np.asarray(s) * t) for s, t in zip(screws, th + e)]
        bwd = [se3.exp(np.asarray(s) * t) for s, t in zip(screws, th - e)]
        Pf, Pb = Tp.copy(), Tp.copy()
        for A, B in zip(fwd, bwd):
            Pf, Pb = Pf @ A, Pb @ B
        np.testing.assert_allclose(se3.log(Pf @ se3.inverse(Pb)) / (2 * h), H[:, j], atol=1e-7)
    # Six passive joints close the loop from a perturbed start (a 1-dof spatial 7R).
    r = lc.solve_passive(np.r_[0.05, np.zeros(6)])
    assert r.converged and np.abs(lc.closure(r.theta)).max() < 1e-12


def test_bad_descriptions():
    s = [rz([0, 0]), rz([1, 0])]
    with pytest.raises(ValueError, match="loops"):
        LoopChain(s, loops=[[0, 5]], actuated=[0])
    with pytest.raises(ValueError, match="loops"):
        LoopChain(s, loops=[[0, (1, 2)]], actuated=[0])
    with pytest.raises(ValueError, match="actuated"):
        LoopChain(s, loops=[[0, 1]], actuated=[0, 0])
    with pytest.raises(ValueError, match="screw_axes"):
        LoopChain([[0, 0, 2, 0, 0, 0], rz([1, 0])], loops=[[0, 1]], actuated=[0])
    with pytest.raises(ValueError, match="screw_axes"):
        LoopChain(np.zeros((2, 5)), loops=[[0, 1]], actuated=[0])
    lc = LoopChain(s, loops=[[0, 1]], actuated=[0])
    with pytest.raises(ValueError, match="theta"):
        lc.closure([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="theta"):
        lc.closure([0.0, np.nan])
