"""mrkit.symbolic: closed forms, two symbolic derivations against each other, and the reference."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

import mrkit.symbolic as ms

mr = pytest.importorskip("modern_robotics")

g_ = sp.Symbol("g", positive=True)
L1, L2, m1, m2 = sp.symbols("L1 L2 m1 m2", positive=True)


def test_import_mrkit_does_not_import_sympy() -> None:
    code = "import sys, mrkit; print('sympy' in sys.modules)"
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert out.strip() == "False"


@pytest.fixture(scope="module")
def arm() -> ms.SymbolicChain:
    return ms.planar_2r()


def test_planar_2r_closed_form(arm: ms.SymbolicChain) -> None:
    """The book's 2R arm (section 8.1.1): M, c and g in closed form, gravity -g along y."""
    t1, t2 = arm.q
    d1, d2 = arm.dq
    c2 = sp.cos(t2)
    M_book = sp.Matrix(
        [
            [m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2), m2 * (L1 * L2 * c2 + L2**2)],
            [m2 * (L1 * L2 * c2 + L2**2), m2 * L2**2],
        ]
    )
    c_book = sp.Matrix(
        [-m2 * L1 * L2 * sp.sin(t2) * (2 * d1 * d2 + d2**2), m2 * L1 * L2 * d1**2 * sp.sin(t2)]
    )
    g_book = sp.Matrix(
        [
            (m1 + m2) * L1 * g_ * sp.cos(t1) + m2 * g_ * L2 * sp.cos(t1 + t2),
            m2 * g_ * L2 * sp.cos(t1 + t2),
        ]
    )
    gv = (0, -g_, 0)
    assert sp.simplify(arm.mass_matrix() - M_book) == sp.zeros(2, 2)
    assert sp.simplify(arm.velocity_forces() - c_book) == sp.zeros(2, 1)
    assert sp.simplify(arm.gravity_forces(gv) - g_book) == sp.zeros(2, 1)
    # Simplified: the printed form has the book's compact entries.
    assert arm.mass_matrix()[1, 1] == m2 * L2**2
    assert arm.gravity_forces(gv)[1] == L2 * g_ * m2 * sp.cos(t1 + t2)


def test_2r_three_derivations_agree(arm: ms.SymbolicChain) -> None:
    gv = (0, -g_, 0)
    eom = arm.equations_of_motion(gv)  # Euler-Lagrange on K - P
    tau_rnea = arm.rnea(gv)  # Newton-Euler on symbols
    tau_poe = (
        arm.mass_matrix() * sp.Matrix(arm.ddq) + arm.velocity_forces() + arm.gravity_forces(gv)
    )
    assert sp.simplify(eom.tau - tau_rnea) == sp.zeros(2, 1)
    assert sp.simplify(eom.tau - tau_poe) == sp.zeros(2, 1)
    assert sp.simplify(eom.M - arm.mass_matrix()) == sp.zeros(2, 2)
    # c splits into Coriolis (dq1 dq2) and centripetal (dq2^2, dq1^2) terms.
    d1, d2 = arm.dq
    t2 = arm.q[1]
    assert sp.simplify(eom.coriolis[0] + 2 * m2 * L1 * L2 * sp.sin(t2) * d1 * d2) == 0
    assert sp.simplify(eom.centripetal[0] + m2 * L1 * L2 * sp.sin(t2) * d2**2) == 0
    assert eom.coriolis[1] == 0
    assert sp.simplify(eom.centripetal[1] - m2 * L1 * L2 * sp.sin(t2) * d1**2) == 0


def test_christoffel_and_coriolis_matrix(arm: ms.SymbolicChain) -> None:
    M, q, dq = arm.mass_matrix(), arm.q, arm.dq
    v = sp.Matrix(dq)
    Gam = arm.christoffel()
    c = sp.Matrix([(v.T * G * v)[0, 0] for G in Gam])
    assert sp.simplify(c - arm.velocity_forces()) == sp.zeros(2, 1)
    C = arm.coriolis_matrix()
    assert sp.simplify(C * v - c) == sp.zeros(2, 1)
    Mdot = sp.Matrix(2, 2, lambda i, j: sum(sp.diff(M[i, j], q[k]) * dq[k] for k in range(2)))
    N = sp.simplify(Mdot - 2 * C)
    assert sp.simplify(N + N.T) == sp.zeros(2, 2)
    for G in Gam:  # symmetric in the last two indices
        assert sp.simplify(G - G.T) == sp.zeros(2, 2)


def test_2r_against_reference_at_numeric_parameters(arm: ms.SymbolicChain) -> None:
    rng = np.random.default_rng(0)
    vals = {L1: 0.7, L2: 1.3, m1: 2.1, m2: 0.6, g_: 9.81}
    Mlist, Glist, Slist = arm.mr_lists()
    num = lambda X: np.array(X.subs(vals), dtype=float)
    Ml, Gl, Sl = [num(X) for X in Mlist], [num(X) for X in Glist], num(Slist)
    fM = arm.lambdify(arm.mass_matrix(), vals)
    fc = arm.lambdify(arm.velocity_forces(), vals)
    fg = arm.lambdify(arm.gravity_forces((0, -g_, 0)), vals)
    for _ in range(5):
        th, dth = rng.uniform(-np.pi, np.pi, 2), rng.uniform(-2, 2, 2)
        z = np.zeros(2)
        np.testing.assert_allclose(fM(th, dth, z), mr.MassMatrix(th, Ml, Gl, Sl), atol=1e-12)
        np.testing.assert_allclose(
            np.ravel(fc(th, dth, z)), mr.VelQuadraticForces(th, dth, Ml, Gl, Sl), atol=1e-12
        )
        np.testing.assert_allclose(
            np.ravel(fg(th, dth, z)), mr.GravityForces(th, [0, -9.81, 0], Ml, Gl, Sl), atol=1e-12
        )


def _cayley(a: list[sp.Rational]) -> sp.Matrix:
    """An exactly orthogonal rational rotation (Cayley transform of a rational skew matrix)."""
    A = ms.skew(a)
    return (sp.eye(3) - A).inv() * (sp.eye(3) + A)


def _random_chain(rng: np.random.Generator, n: int) -> ms.SymbolicChain:
    R = lambda: sp.Rational(int(rng.integers(-9, 10)), int(rng.integers(1, 6)))
    screws, frames, inertias = [], [], []
    for i in range(n):
        if i == 1:  # one prismatic joint
            w = sp.zeros(3, 1)
            v = _cayley([R(), R(), R()])[:, 0]
        else:
            w = _cayley([R(), R(), R()])[:, 2]
            v = -w.cross(sp.Matrix([R(), R(), R()]))
        screws.append(list(w) + list(v))
        T = sp.eye(4)
        T[:3, :3] = _cayley([R(), R(), R()])
        T[:3, 3] = sp.Matrix([R(), R(), R()])
        frames.append(T)
        Rb = _cayley([R(), R(), R()])
        Ib = Rb * sp.diag(*[sp.Rational(int(x), 7) for x in rng.integers(2, 9, 3)]) * Rb.T
        # rotational inertia must satisfy the triangle inequality; diag entries 2..8 over 7, sorted check
        inertias.append(
            ms.spatial_inertia(sp.Rational(int(rng.integers(1, 9)), 3), Ib, [R(), R(), R()])
        )
    ee = sp.eye(4)
    ee[:3, 3] = sp.Matrix([R(), R(), R()])
    return ms.SymbolicChain(sp.Matrix(screws).T, frames, inertias, ee_frame=ee)


def test_random_spatial_chain_against_reference() -> None:
    """A 3-joint RPR chain with arbitrary rational geometry and off-centre inertias."""
    rng = np.random.default_rng(7)
    ch = _random_chain(rng, 3)
    gvec = (sp.Rational(1, 2), sp.Rational(-3, 2), sp.Rational(-49, 5))
    Mlist, Glist, Slist = ch.mr_lists()
    Ml = [np.array(X, dtype=float) for X in Mlist]
    Gl = [np.array(X, dtype=float) for X in Glist]
    Sl = np.array(Slist, dtype=float)
    gnum = np.array(gvec, dtype=float)
    Ftip = sp.Matrix([sp.Rational(k, 3) for k in (1, -2, 4, 5, -1, 2)])
    fM = ch.lambdify(ch.mass_matrix())
    fc = ch.lambdify(ch.velocity_forces())
    fg = ch.lambdify(ch.gravity_forces(gvec))
    ftau = ch.lambdify(ch.rnea(gvec, f_tip=Ftip, simplify=False))
    for _ in range(4):
        th, dth, ddth = rng.uniform(-np.pi, np.pi, 3), rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        z = np.zeros(3)
        np.testing.assert_allclose(
            fM(th, dth, z), mr.MassMatrix(th, Ml, Gl, Sl), rtol=1e-11, atol=1e-11
        )
        np.testing.assert_allclose(
            np.ravel(fc(th, dth, z)),
            mr.VelQuadraticForces(th, dth, Ml, Gl, Sl),
            rtol=1e-10,
            atol=1e-10,
        )
        np.testing.assert_allclose(
            np.ravel(fg(th, dth, z)), mr.GravityForces(th, gnum, Ml, Gl, Sl), rtol=1e-11, atol=1e-11
        )
        np.testing.assert_allclose(
            np.ravel(ftau(th, dth, ddth)),
            mr.InverseDynamics(
                th, dth, ddth, gnum, np.array(Ftip, dtype=float).ravel(), Ml, Gl, Sl
            ),
            rtol=1e-10,
            atol=1e-10,
        )


def test_from_mr_lists_roundtrip(arm: ms.SymbolicChain) -> None:
    Mlist, Glist, Slist = arm.mr_lists()
    again = ms.SymbolicChain.from_mr_lists(Mlist, Glist, Slist)
    assert sp.simplify(again.mass_matrix() - arm.mass_matrix()) == sp.zeros(2, 2)


def test_spatial_inertia_change_of_point() -> None:
    # A point mass at c: G = Ad_T^T G_c Ad_T with T the frame at the mass seen from the origin frame.
    m = sp.Symbol("m", positive=True)
    c = [sp.Rational(1, 2), -2, 3]
    T = sp.eye(4)
    T[:3, 3] = -sp.Matrix(c)  # T_{c,o}: origin frame as seen from the centre-of-mass frame
    G = ms.adjoint(T).T * ms.spatial_inertia(m, [1, 2, 3]) * ms.adjoint(T)
    assert sp.simplify(G - ms.spatial_inertia(m, [1, 2, 3], c)) == sp.zeros(6, 6)


def test_lagrangian_with_velocity_linear_terms_is_labelled() -> None:
    q, dq, ddq = ms.joint_symbols(2, "q")
    b = sp.Symbol("b")
    eom = ms.lagrangian_dynamics(b * q[0] * dq[1] + dq[0] ** 2 / 2, q, dq, ddq)
    kinds = {(t.joint, t.kind) for t in eom.terms()}
    assert (1, "velocity") in kinds and (0, "velocity") in kinds
    assert sp.simplify(eom.velocity - sp.Matrix([-b * dq[1], b * dq[0]])) == sp.zeros(2, 1)


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: ms.SymbolicChain(sp.zeros(5, 2), [sp.eye(4)] * 2, [sp.eye(6)] * 2), "screws"),
        (
            lambda: ms.SymbolicChain(
                sp.Matrix([[0, 0, 1, 0, 0, 0]]).T, [sp.eye(4)] * 2, [sp.eye(6)]
            ),
            "link_frames",
        ),
        (lambda: ms.SymbolicChain(sp.Matrix([[0, 0, 1, 0, 0, 0]]).T, [sp.eye(4)], []), "inertias"),
        (lambda: ms.screw_exp([0, 0, 2, 0, 0, 0], sp.Symbol("t")), "unit"),
        (lambda: ms.spatial_inertia(1, [1, 2]), "I"),
        (
            lambda: ms.lagrangian_dynamics(
                sp.Symbol("ddx"), [sp.Symbol("x")], [sp.Symbol("dx")], [sp.Symbol("ddx")]
            ),
            "accelerations",
        ),
        (lambda: ms.lagrangian_dynamics(0, [sp.Symbol("x")], []), "dq"),
    ],
)
def test_bad_input(call, match: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match=match):
        call()
