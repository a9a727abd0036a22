"""OpenChain dynamics: two algorithms for one quantity, derivatives, energies, bad input."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import arm3_lists, chain, random_lists, ur5_lists
from mrkit import modern_robotics as mr

RNG = np.random.default_rng(8)
CHAINS = [
    ("ur5", ur5_lists()),
    ("arm3", arm3_lists()),
    *[(f"random{n}", random_lists(np.random.default_rng(n), n)) for n in (1, 2, 4, 7)],
]
IDS = [c[0] for c in CHAINS]
G = np.array([0.0, 0.0, -9.81])


@pytest.fixture(params=[c[1] for c in CHAINS], ids=IDS)
def robot(request):
    return chain(request.param)


def state(n, rng=RNG):
    return rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)


def test_crba_equals_columns_of_rnea(robot):
    n = robot.dof
    th, _, _ = state(n)
    M = robot.mass_matrix(th)
    cols = np.array([robot.rnea(th, np.zeros(n), e, g=np.zeros(3)) for e in np.eye(n)]).T
    np.testing.assert_allclose(M, cols, atol=1e-12 * max(1.0, abs(M).max()))


def test_mass_matrix_symmetric_positive_definite(robot):
    th, _, _ = state(robot.dof)
    M = robot.mass_matrix(th)
    np.testing.assert_allclose(M, M.T, atol=1e-13 * abs(M).max())
    assert np.linalg.eigvalsh(M).min() > 0


def test_aba_inverts_rnea(robot):
    th, dth, ddth = state(robot.dof)
    f_tip = RNG.normal(size=6)
    tau = robot.rnea(th, dth, ddth, g=G, f_tip=f_tip)
    back = robot.forward_dynamics(th, dth, tau, g=G, f_tip=f_tip)
    np.testing.assert_allclose(back, ddth, rtol=1e-9, atol=1e-9)


def test_rnea_decomposes_into_the_terms(robot):
    n = robot.dof
    th, dth, ddth = state(n)
    f = RNG.normal(size=6)
    tau = robot.rnea(th, dth, ddth, g=G, f_tip=f)
    parts = (
        robot.mass_matrix(th) @ ddth
        + robot.velocity_forces(th, dth)
        + robot.gravity_forces(th, g=G)
        + robot.end_effector_forces(th, f)
    )
    np.testing.assert_allclose(tau, parts, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(
        robot.rnea(th, np.zeros(n), np.zeros(n), g=G), robot.gravity_forces(th, g=G), atol=1e-12
    )
    np.testing.assert_allclose(robot.inverse_dynamics(th, dth, ddth, G, f), tau, atol=0)


def test_velocity_forces_from_christoffel_and_coriolis(robot):
    th, dth, _ = state(robot.dof)
    c = robot.velocity_forces(th, dth)
    gam = robot.christoffel(th)
    np.testing.assert_allclose(np.einsum("ijk,j,k->i", gam, dth, dth), c, rtol=1e-9, atol=1e-10)
    np.testing.assert_allclose(robot.coriolis_matrix(th, dth) @ dth, c, rtol=1e-9, atol=1e-10)
    # Γ_ijk is symmetric in (j, k)
    np.testing.assert_allclose(gam, gam.transpose(0, 2, 1), atol=1e-12)


def test_mdot_minus_2c_is_skew(robot):
    th, dth, _ = state(robot.dof)
    h = 1e-6
    mdot = (robot.mass_matrix(th + h * dth) - robot.mass_matrix(th - h * dth)) / (2 * h)
    N = mdot - 2 * robot.coriolis_matrix(th, dth)
    np.testing.assert_allclose(N, -N.T, atol=1e-6 * max(1.0, abs(mdot).max()))
    # and C reproduces Ṁ = C + Cᵀ
    C = robot.coriolis_matrix(th, dth)
    np.testing.assert_allclose(C + C.T, mdot, atol=1e-6 * max(1.0, abs(mdot).max()))


def test_energies(robot):
    th, dth, _ = state(robot.dof)
    M = robot.mass_matrix(th)
    assert robot.kinetic_energy(th, dth) == pytest.approx(0.5 * dth @ M @ dth, rel=1e-12)
    # g(θ) = ∂P/∂θ
    h = 1e-6
    grad = np.array(
        [
            (robot.potential_energy(th + h * e, g=G) - robot.potential_energy(th - h * e, g=G))
            / (2 * h)
            for e in np.eye(robot.dof)
        ]
    )
    np.testing.assert_allclose(grad, robot.gravity_forces(th, g=G), rtol=1e-6, atol=1e-6)


def test_end_effector_forces_are_jacobian_transpose():
    robot = chain(ur5_lists())
    th, _, _ = state(6)
    # J of {n+1} by finite differences of the link transforms would need kinematics; instead the
    # power balance: for any dθ, the tip twist V = J dθ satisfies τᵀ dθ = Fᵀ V, so τ = Jᵀ F for
    # J the Jacobian of end-effector twists.  V_b from finite differences of FK(θ) = Π M ... :
    M, S, Mlist, _ = ur5_lists()
    from scipy.linalg import expm, logm

    def fk(t):
        T = np.eye(4)
        for i in range(6):
            w, v = S[:3, i], S[3:, i]
            X = np.zeros((4, 4))
            X[:3, :3] = [[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]]
            X[:3, 3] = v
            T = T @ expm(X * t[i])
        return T @ M

    h = 1e-6
    J = np.zeros((6, 6))
    for k in range(6):
        e = np.eye(6)[k]
        X = logm(np.linalg.inv(fk(th - h * e)) @ fk(th + h * e)).real / (2 * h)
        J[:, k] = [X[2, 1], X[0, 2], X[1, 0], X[0, 3], X[1, 3], X[2, 3]]
    F = RNG.normal(size=6)
    np.testing.assert_allclose(robot.end_effector_forces(th, F), J.T @ F, rtol=1e-6, atol=1e-6)
    # the task-space mass matrix of the square, nonsingular UR5: Λ = J⁻ᵀ M J⁻¹
    Ji = np.linalg.inv(J)
    np.testing.assert_allclose(
        robot.task_mass_matrix(th), Ji.T @ robot.mass_matrix(th) @ Ji, rtol=1e-5, atol=1e-5
    )


def test_task_mass_matrix_pseudo_inverse_for_non_square():
    robot = chain(arm3_lists())
    th = np.array([0.3, -0.7, 1.1])
    lam = robot.task_mass_matrix(th)
    assert lam.shape == (6, 6)
    np.testing.assert_allclose(lam, lam.T, atol=1e-12)
    assert np.linalg.matrix_rank(lam, tol=1e-9 * abs(lam).max()) == 3


def test_batches_and_trajectories(robot):
    n = robot.dof
    th = RNG.uniform(-1, 1, (5, 4, n))
    dth = RNG.uniform(-1, 1, (5, 4, n))
    ddth = RNG.uniform(-1, 1, (5, 4, n))
    tau = robot.rnea(th, dth, ddth)
    assert tau.shape == (5, 4, n)
    np.testing.assert_allclose(tau[2, 3], robot.rnea(th[2, 3], dth[2, 3], ddth[2, 3]), atol=1e-12)
    M = robot.mass_matrix(th)
    assert M.shape == (5, 4, n, n)
    np.testing.assert_allclose(M[1, 2], robot.mass_matrix(th[1, 2]), atol=1e-12)
    acc = robot.forward_dynamics(th, dth, tau)
    np.testing.assert_allclose(acc, ddth, rtol=1e-8, atol=1e-8)
    big = RNG.uniform(-1, 1, (3000, n))  # large enough to run in parallel
    np.testing.assert_allclose(
        robot.forward_dynamics(big, big, robot.rnea(big, big, big)), big, rtol=1e-8, atol=1e-8
    )
    assert robot.kinetic_energy(th, dth).shape == (5, 4)
    assert isinstance(robot.kinetic_energy(th[0, 0], dth[0, 0]), float)
    assert robot.christoffel(th[0]).shape == (4, n, n, n)


def test_default_gravity_is_minus_z():
    robot = chain(arm3_lists())
    th = np.array([0.2, 0.4, -0.3])
    np.testing.assert_allclose(robot.gravity_forces(th), robot.gravity_forces(th, g=[0, 0, -9.81]))
    np.testing.assert_allclose(robot.rnea(th, 0 * th, 0 * th), robot.gravity_forces(th))


class TestBadInput:
    robot = chain(arm3_lists())
    th = np.zeros(3)

    def test_wrong_gravity_size(self):
        with pytest.raises(
            ValueError, match="^g: expected a \\(3,\\) gravity vector, got \\(2,\\)"
        ):
            self.robot.rnea(self.th, self.th, self.th, g=[0, -9.8])

    def test_nan_state(self):
        with pytest.raises(ValueError, match="^dtheta: contains NaN"):
            self.robot.rnea(self.th, [0, np.nan, 0], self.th)
        with pytest.raises(ValueError, match="^tau: contains NaN"):
            self.robot.forward_dynamics(self.th, self.th, [np.inf, 0, 0])

    def test_wrong_joint_count(self):
        with pytest.raises(
            ValueError, match="^theta: expected \\(\\.\\.\\., 3\\) joint values, got \\(4,\\)"
        ):
            self.robot.mass_matrix(np.zeros(4))

    def test_mismatched_batches(self):
        with pytest.raises(ValueError, match="batch shapes differ"):
            self.robot.rnea(np.zeros((2, 3)), np.zeros((3, 3)), np.zeros(3))

    def test_invalid_inertias_rejected_at_construction(self):
        # physically impossible: a warning, or a ValueError with strict=True (issue 13.3)
        M, S, Mlist, Glist = arm3_lists()
        bad = Glist.copy()
        bad[1, 0, 0] = -1.0
        with pytest.raises(
            ValueError, match="^Glist\\[1\\] \\(link 'link2'\\): not positive definite"
        ):
            mrkit.OpenChain.from_mr(M, S, Mlist, bad, strict=True)
        with pytest.warns(mrkit.PhysicallyImpossibleInertiaWarning, match="Glist\\[1\\]"):
            mrkit.OpenChain.from_mr(M, S, Mlist, bad)
        asym = Glist.copy()
        asym[2, 0, 1] = 0.01
        with pytest.raises(ValueError, match="^Glist\\[2\\]: a spatial inertia must be symmetric"):
            mrkit.OpenChain.from_mr(M, S, Mlist, asym)
        masses = Glist.copy()
        masses[0, 5, 5] = 1.0
        with pytest.raises(
            ValueError, match="^Glist\\[0\\] \\(link 'link1'\\): the lower-right 3x3 block"
        ):
            mrkit.OpenChain.from_mr(M, S, Mlist, masses, strict=True)

    def test_wrong_link_frame_count(self):
        M, S, Mlist, Glist = arm3_lists()
        with pytest.raises(ValueError, match="^Mlist: expected 4 link frames"):
            mrkit.OpenChain.from_mr(M, S, Mlist[:3], Glist)

    def test_no_inertias(self):
        M, S, _, _ = arm3_lists()
        with pytest.raises(ValueError, match="no mass properties"):
            mrkit.OpenChain.from_mr(M, S).mass_matrix(np.zeros(3))

    def test_massless_tip_is_a_singular_mass_matrix(self):
        M, S, Mlist, Glist = arm3_lists()
        z = Glist.copy()
        z[2] = 0.0
        robot = mrkit.OpenChain.from_mr(M, S, Mlist, z)
        # a property of the model: numpy's LinAlgError (a ValueError) naming the joint
        with pytest.raises(np.linalg.LinAlgError, match="singular.*joint 'joint3' \\(index 2\\)"):
            robot.forward_dynamics(self.th, self.th, self.th)
        with pytest.raises(ValueError, match="singular"):
            mr.ForwardDynamics(self.th, self.th, self.th, [0, 0, -9.81], np.zeros(6), Mlist, z, S)
