"""Practice exercises 8.1, 8.3, 8.7 and 8.9 (seed chapter 8) with mrkit.symbolic.

Differences from the printed solutions, asserted below:

* 8.1(e): the printed tau_2 = -m2 theta2 ddtheta1 is wrong; it is -m2 theta2 dtheta1**2, a
  centripetal term (the Lagrangian has no ddtheta1 in tau_2: d/dt(dL/d dtheta2) = 0).
* 8.9: the printed potential energy "1/2 m_q y_q + 1/2 m_r (y_q + l sin th_r)" has 1/2 where g
  belongs, and the printed Lagrangian then adds the rod's potential instead of subtracting it. The
  right ones are P = m_q g y_q + m_r g (y_q + l sin th_r) and L = K - P.
"""

from __future__ import annotations

import sympy as sp

import mrkit.symbolic as ms

g = sp.Symbol("g", positive=True)


def _kinds(eom: ms.EquationsOfMotion, joint: int) -> dict[str, sp.Expr]:
    out: dict[str, sp.Expr] = {}
    for t in eom.terms(joint):
        out[t.kind] = sp.simplify(out.get(t.kind, 0) + t.expr)
    return out


# -- 8.1 -----------------------------------------------------------------------------------------
L1, m1, m2, I1, I2 = sp.symbols("L1 m1 m2 I1 I2", positive=True)
q, dq, ddq = ms.joint_symbols(2)
t1, t2 = q
d1, d2 = dq
a1, a2 = ddq


def _rp_lagrangian() -> sp.Expr:
    # (a) centres of mass and their velocities, (b) potentials, (c) kinetic energies, (d) L.
    x1, y1 = L1 * sp.cos(t1), L1 * sp.sin(t1)
    x2, y2 = t2 * sp.cos(t1), t2 * sp.sin(t1)
    dt = lambda e: sum(sp.diff(e, qi) * dqi for qi, dqi in zip(q, dq))
    assert sp.simplify(dt(x2) - (d2 * sp.cos(t1) - t2 * d1 * sp.sin(t1))) == 0
    assert sp.simplify(dt(y2) - (d2 * sp.sin(t1) + t2 * d1 * sp.cos(t1))) == 0
    P1, P2 = m1 * g * y1, m2 * g * y2
    K1 = m1 * (dt(x1) ** 2 + dt(y1) ** 2) / 2 + I1 * d1**2 / 2
    K2 = m2 * (dt(x2) ** 2 + dt(y2) ** 2) / 2 + I2 * d1**2 / 2
    assert sp.simplify(K1 - (I1 + m1 * L1**2) * d1**2 / 2) == 0
    assert sp.simplify(K2 - ((I2 + m2 * t2**2) * d1**2 + m2 * d2**2) / 2) == 0
    return K1 + K2 - P1 - P2


def test_8_1_e_single_term() -> None:
    eom = ms.lagrangian_dynamics(m2 * t2**2 * d1**2 / 2, q, dq, ddq)
    k0, k1 = _kinds(eom, 0), _kinds(eom, 1)
    assert k0 == {"mass matrix": m2 * t2**2 * a1, "Coriolis": 2 * m2 * t2 * d1 * d2}
    # Printed: "tau_2 = -m2 theta2 ddtheta1, a centripetal term". The term is -m2 theta2 dtheta1**2.
    assert k1 == {"centripetal": -m2 * t2 * d1**2}
    assert sp.simplify(eom.tau[1] + m2 * t2 * a1) != 0


def test_8_1_f_full_lagrangian() -> None:
    eom = ms.lagrangian_dynamics(_rp_lagrangian(), q, dq, ddq)
    assert sp.simplify(eom.M - sp.diag(I1 + I2 + m1 * L1**2 + m2 * t2**2, m2)) == sp.zeros(2, 2)
    assert sp.simplify(eom.c - sp.Matrix([2 * m2 * t2 * d1 * d2, -m2 * t2 * d1**2])) == sp.zeros(
        2, 1
    )
    assert sp.simplify(
        eom.g - sp.Matrix([(m1 * L1 + m2 * t2) * g * sp.cos(t1), m2 * g * sp.sin(t1)])
    ) == sp.zeros(2, 1)
    assert eom.coriolis == sp.Matrix([2 * m2 * t2 * d1 * d2, 0])
    assert eom.centripetal == sp.Matrix([0, -m2 * t2 * d1**2])
    # c = dtheta^T Gamma dtheta with the Christoffel symbols of M.
    v = sp.Matrix(dq)
    assert sp.simplify(
        sp.Matrix([(v.T * G * v)[0, 0] for G in eom.christoffel()]) - eom.c
    ) == sp.zeros(2, 1)


def test_8_1_symbolic_chain_matches_lagrangian() -> None:
    """The RP robot as a SymbolicChain (screw axes, link frames, spatial inertias) gives the same M, c, g."""
    rp = ms.rp_robot()
    eom = ms.lagrangian_dynamics(_rp_lagrangian(), q, dq, ddq)
    gv = (0, -g, 0)
    assert rp.mass_matrix() == sp.Matrix([[I1 + I2 + L1**2 * m1 + m2 * t2**2, 0], [0, m2]])
    assert sp.simplify(rp.velocity_forces() - eom.c) == sp.zeros(2, 1)
    assert sp.simplify(rp.gravity_forces(gv) - eom.g) == sp.zeros(2, 1)
    assert sp.simplify(rp.rnea(gv) - eom.tau) == sp.zeros(2, 1)


def test_8_1_h_end_effector_mass_matrix() -> None:
    eom = ms.lagrangian_dynamics(_rp_lagrangian(), q, dq, ddq)
    x2, y2 = t2 * sp.cos(t1), t2 * sp.sin(t1)
    J = sp.Matrix([x2, y2]).jacobian(q)
    assert sp.simplify(
        J - sp.Matrix([[-t2 * sp.sin(t1), sp.cos(t1)], [t2 * sp.cos(t1), sp.sin(t1)]])
    ) == sp.zeros(2, 2)
    Jinv = J.inv()
    Lam = sp.simplify((Jinv.T * eom.M * Jinv).subs(t1, 0))
    assert sp.simplify(Lam - sp.diag(m2, (I1 + I2 + m1 * L1**2 + m2 * t2**2) / t2**2)) == sp.zeros(
        2, 2
    )
    assert sp.limit(Lam[1, 1], t2, sp.oo) == m2  # a point mass m2 far out


# -- 8.3 -----------------------------------------------------------------------------------------


def test_8_3() -> None:
    m = sp.Symbol("m")
    eom = ms.lagrangian_dynamics(m * d1 * d2 * sp.cos(t2), q, dq, ddq)
    assert sp.simplify(
        eom.tau - sp.Matrix([m * a2 * sp.cos(t2) - m * d2**2 * sp.sin(t2), m * a1 * sp.cos(t2)])
    ) == sp.zeros(2, 1)
    assert eom.M == sp.Matrix([[0, m * sp.cos(t2)], [m * sp.cos(t2), 0]])
    assert eom.c == sp.Matrix([-m * d2**2 * sp.sin(t2), 0])
    assert eom.g == sp.zeros(2, 1)
    assert eom.centripetal == eom.c and eom.coriolis == sp.zeros(2, 1)


# -- 8.7 -----------------------------------------------------------------------------------------


def test_8_7() -> None:
    eom = ms.lagrangian_dynamics(d1 * d2 + d2**2 * sp.cos(t2), q, dq, ddq)
    assert _kinds(eom, 0) == {"mass matrix": a2}
    assert _kinds(eom, 1) == {
        "mass matrix": a1 + 2 * a2 * sp.cos(t2),
        "centripetal": -(d2**2) * sp.sin(t2),
    }


# -- 8.9 -----------------------------------------------------------------------------------------


def test_8_9_quadcopter_pendulum() -> None:
    mq, mr, Iq, Ir, l = sp.symbols("m_q m_r I_q I_r l", positive=True)
    (xq, yq, thq, thr), (dxq, dyq, dthq, dthr), dd = (
        ms.joint_symbols(4, "x")[0],
        ms.joint_symbols(4, "x")[1],
        ms.joint_symbols(4, "x")[2],
    )
    dxr = dxq - l * sp.sin(thr) * dthr
    dyr = dyq + l * sp.cos(thr) * dthr
    K = (
        mq * (dxq**2 + dyq**2) / 2
        + Iq * dthq**2 / 2
        + mr * (dxr**2 + dyr**2) / 2
        + Ir * dthr**2 / 2
    )
    P = mq * g * yq + mr * g * (yq + l * sp.sin(thr))
    coords, vels = [xq, yq, thq, thr], [dxq, dyq, dthq, dthr]
    eom = ms.lagrangian_dynamics(K - P, coords, vels, dd)
    M_expect = sp.Matrix(
        [
            [mq + mr, 0, 0, -mr * l * sp.sin(thr)],
            [0, mq + mr, 0, mr * l * sp.cos(thr)],
            [0, 0, Iq, 0],
            [-mr * l * sp.sin(thr), mr * l * sp.cos(thr), 0, Ir + mr * l**2],
        ]
    )
    assert sp.simplify(eom.M - M_expect) == sp.zeros(4, 4)
    assert sp.simplify(
        eom.centripetal
        - sp.Matrix([-mr * l * sp.cos(thr) * dthr**2, -mr * l * sp.sin(thr) * dthr**2, 0, 0])
    ) == sp.zeros(4, 1)
    assert eom.coriolis == sp.zeros(4, 1)
    assert sp.simplify(
        eom.g - sp.Matrix([0, (mq + mr) * g, 0, mr * g * l * sp.cos(thr)])
    ) == sp.zeros(4, 1)
    # The printed Lagrangian (1/2 for g, and + for the rod's potential) gives the wrong gravity terms.
    L_printed = K - mq * yq / 2 + mr * (yq + l * sp.sin(thr)) / 2
    wrong = ms.lagrangian_dynamics(L_printed, coords, vels, dd)
    assert sp.simplify(wrong.g - eom.g) != sp.zeros(4, 1)
    assert sp.simplify(wrong.M - eom.M) == sp.zeros(4, 4)
