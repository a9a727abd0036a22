"""Pinocchio as an independent oracle: the same robots built in Pinocchio, RNEA / CRBA / ABA
agree to 1e-10. Pinocchio orders spatial vectors (v, omega) and forces (f, m); mrkit, like the
book, (omega, v) and (m, f): every value crossing the boundary is converted explicitly."""

from __future__ import annotations

import numpy as np
import pytest

pin = pytest.importorskip("pinocchio")

import mrkit  # noqa: E402
from _dyn_models import chain, random_lists, ur5_lists  # noqa: E402


def to_pin_force(w: np.ndarray) -> pin.Force:
    """Book wrench (m, f) -> Pinocchio Force(linear=f, angular=m)."""
    return pin.Force(np.asarray(w[3:], dtype=float), np.asarray(w[:3], dtype=float))


def adjoint(T: np.ndarray) -> np.ndarray:
    R, p = T[:3, :3], T[:3, 3]
    px = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    return np.block([[R, np.zeros((3, 3))], [px @ R, R]])


def pinocchio_model(lists):
    """Each joint frame J_i sits on the joint axis at home with space-aligned axes; link i's
    inertia (given in its frame {i} with home pose M_0i) is re-expressed in J_i."""
    M, S, Mlist, Glist = lists
    n = S.shape[1]
    model = pin.Model()
    home = [np.eye(4)]
    acc = np.eye(4)
    for Mi in Mlist:
        acc = acc @ Mi
        home.append(acc.copy())
    parent, J_prev = 0, np.eye(4)
    joints = []
    for i in range(n):
        w, v = S[:3, i], S[3:, i]
        J = np.eye(4)
        if np.linalg.norm(w) > 0:
            J[:3, 3] = np.cross(w, v)  # the point on the axis closest to the origin
            jm = pin.JointModelRevoluteUnaligned(w)
        else:
            jm = pin.JointModelPrismaticUnaligned(v)
        placement = pin.SE3(np.linalg.inv(J_prev) @ J)
        jid = model.addJoint(parent, jm, placement, f"j{i}")
        m, c, Ic = (
            mrkit.inertia.mass(Glist[i]),
            mrkit.inertia.center_of_mass(Glist[i]),
            mrkit.inertia.rotational_inertia(Glist[i]),
        )
        T_Ji = np.linalg.inv(J) @ home[i + 1]  # {i} in J_i
        R, p = T_Ji[:3, :3], T_Ji[:3, 3]
        model.appendBodyToJoint(jid, pin.Inertia(m, R @ c + p, R @ Ic @ R.T), pin.SE3.Identity())
        parent, J_prev = jid, J
        joints.append(J)
    T_tip = np.linalg.inv(home[n + 1]) @ joints[-1]  # J_n seen from {n+1}
    return model, T_tip


CASES = [("ur5", ur5_lists())] + [
    (f"random{n}", random_lists(np.random.default_rng(40 + n), n)) for n in (1, 2, 3, 6, 9)
]


@pytest.fixture(params=[c[1] for c in CASES], ids=[c[0] for c in CASES])
def pair(request):
    lists = request.param
    model, T_tip = pinocchio_model(lists)
    return chain(lists), model, model.createData(), T_tip


def close(a, b):
    np.testing.assert_allclose(a, b, rtol=1e-10, atol=1e-10 * max(1.0, np.abs(b).max()))


def test_rnea_crba_aba_agree(pair):
    robot, model, data, T_tip = pair
    n = robot.dof
    rng = np.random.default_rng(n)
    g = np.array([0.3, -1.2, -9.81])
    model.gravity = pin.Motion(g, np.zeros(3))
    for _ in range(5):
        q, v, a, tau = rng.uniform(-2, 2, (4, n))
        close(robot.rnea(q, v, a, g=g), pin.rnea(model, data, q, v, a))
        M = pin.crba(model, data, q)
        M = np.triu(M) + np.triu(M, 1).T  # Pinocchio fills the upper triangle
        close(robot.mass_matrix(q), M)
        close(robot.forward_dynamics(q, v, tau, g=g), pin.aba(model, data, q, v, tau))
        close(robot.gravity_forces(q, g=g), pin.computeGeneralizedGravity(model, data, q))
        close(robot.coriolis_matrix(q, v), pin.computeCoriolisMatrix(model, data, q, v))


def test_tip_wrench(pair):
    """F_tip is the wrench the end-effector applies to the environment, in {n+1}: Pinocchio
    takes external forces acting on the body, in the joint frame: f_ext = -[Ad_{T_{n+1,J}}]^T F."""
    robot, model, data, T_tip = pair
    n = robot.dof
    rng = np.random.default_rng(100 + n)
    model.gravity = pin.Motion(np.array([0, 0, -9.81]), np.zeros(3))
    q, v, a = rng.uniform(-2, 2, (3, n))
    F = rng.normal(size=6)
    fJ = adjoint(T_tip).T @ F
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    fext[n] = to_pin_force(-fJ)
    close(robot.rnea(q, v, a, f_tip=F), pin.rnea(model, data, q, v, a, fext))
    tau = rng.normal(size=n)
    close(robot.forward_dynamics(q, v, tau, f_tip=F), pin.aba(model, data, q, v, tau, fext))
