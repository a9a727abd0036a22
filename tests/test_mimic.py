"""Mimic joints (issue 13.2): ``mrkit.MimicChain`` against independent computations.

A chain whose joints follow coordinates through ``theta = G q + b`` must give: forward
kinematics of the full chain at ``G q + b``; Jacobians equal to finite differences of FK in q;
generalised forces ``G^T tau`` (virtual work: the power ``tau_q . dq`` equals ``tau . dtheta``);
mass matrix ``G^T M G`` (kinetic energy ``1/2 dq^T M_q dq``); forward dynamics inverting inverse
dynamics; IK reaching poses of the coupled chain. Pinocchio's mimic model is compared on real
files in ``tests/test_urdf_example_robot_data.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from mrkit import se3
from mrkit.urdf import load_urdf

LINK = (
    '<link name="{n}"><inertial><origin xyz="0.1 0.02 0"/><mass value="{m}"/>'
    '<inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.015"/></inertial>'
    "</link>"
)


def joint(name, kind, parent, child, xyz, axis, extra=""):
    lim = '<limit lower="-3" upper="3" effort="10" velocity="2"/>'
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}" rpy="0.1 -0.2 0.3"/><axis xyz="{axis}"/>{lim}{extra}</joint>'
    )


def hand(mult2=-1.5, off2=0.2, mult3=0.5, off3=-0.1) -> str:
    """palm - j1 - l1 - j2 (mimics j1) - l2 - j3 (mimics j2: a mimic of a mimic) - l3 - jp - tip,
    and an off-chain finger f (joint jf) whose joint drives jp (prismatic)."""
    links = "".join(
        LINK.format(n=n, m=m)
        for n, m in [("l1", 1.0), ("l2", 0.7), ("l3", 0.5), ("tip", 0.3), ("f", 0.2)]
    )
    return (
        '<robot name="hand"><link name="palm"/>'
        + links
        + joint("j1", "revolute", "palm", "l1", "0 0 0.1", "0 0 1")
        + joint(
            "j2",
            "revolute",
            "l1",
            "l2",
            "0.3 0 0",
            "0 1 0",
            f'<mimic joint="j1" multiplier="{mult2}" offset="{off2}"/>',
        )
        + joint(
            "j3",
            "revolute",
            "l2",
            "l3",
            "0.25 0 0",
            "1 0 1",
            f'<mimic joint="j2" multiplier="{mult3}" offset="{off3}"/>',
        )
        + joint(
            "jp",
            "prismatic",
            "l3",
            "tip",
            "0.1 0 0",
            "0 1 0",
            '<mimic joint="jf" multiplier="2" offset="0.01"/>',
        )
        + joint("jf", "revolute", "palm", "f", "0 0.1 0", "1 0 0")
        + "</robot>"
    )


@pytest.fixture(scope="module")
def chain():
    return mrkit.MimicChain.from_urdf(hand(), tip_link="tip")


def test_coordinates_and_coupling(chain):
    assert chain.full.joint_names == ["j1", "j2", "j3", "jp"]
    assert chain.joint_names == ["j1", "jf"]  # jf is off the chain
    want_G = np.array([[1, 0], [-1.5, 0], [-0.75, 0], [0, 2.0]])
    np.testing.assert_allclose(chain.G, want_G)
    np.testing.assert_allclose(chain.b, [0, 0.2, 0.5 * 0.2 - 0.1, 0.01])
    np.testing.assert_array_equal(chain.joint_limits, [[-3, 3], [-3, 3]])
    assert chain.joint_types == ["revolute", "revolute"]


def test_fk_is_the_full_chain_at_the_coupled_joints(chain):
    q = np.array([0.4, -0.3])
    np.testing.assert_allclose(chain.fk(q), chain.full.fk(chain.G @ q + chain.b), atol=1e-15)
    np.testing.assert_allclose(chain.fk_body(q), chain.fk(q), atol=1e-12)
    qs = np.random.default_rng(0).normal(size=(5, 2))
    np.testing.assert_allclose(chain.fk(qs)[3], chain.fk(qs[3]), atol=1e-15)


def test_jacobians_are_derivatives_of_fk(chain):
    q, h = np.array([0.4, -0.3]), 1e-6
    T = chain.fk(q)
    Js, Jb = chain.jacobian_space(q), chain.jacobian_body(q)
    for c in range(2):
        dq = np.zeros(2)
        dq[c] = h
        dT = (chain.fk(q + dq) - chain.fk(q - dq)) / (2 * h)
        Vs = dT @ se3.inverse(T)  # [V_s] = dT T^-1
        Vb = se3.inverse(T) @ dT
        np.testing.assert_allclose(Js[:, c], [Vs[2, 1], Vs[0, 2], Vs[1, 0], *Vs[:3, 3]], atol=1e-8)
        np.testing.assert_allclose(Jb[:, c], [Vb[2, 1], Vb[0, 2], Vb[1, 0], *Vb[:3, 3]], atol=1e-8)
    np.testing.assert_allclose(chain.jacobian(q, "body"), Jb)


def test_dynamics_by_virtual_work_and_energy(chain):
    rng = np.random.default_rng(1)
    q, dq, ddq = rng.normal(size=(3, 2))
    th, dth, ddth = chain.expand(q), chain.G @ dq, chain.G @ ddq
    g = np.array([0, 0, -9.81])
    tau_full = chain.full.inverse_dynamics(th, dth, ddth, g=g)
    tau = chain.inverse_dynamics(q, dq, ddq, g=g)
    # power: tau_q . v = tau_full . (G v) for every coordinate velocity v
    v = rng.normal(size=2)
    assert tau @ v == pytest.approx(tau_full @ (chain.G @ v), rel=1e-12)
    Mq = chain.mass_matrix(q)
    assert 0.5 * dq @ Mq @ dq == pytest.approx(chain.full.kinetic_energy(th, dth), rel=1e-12)
    np.testing.assert_allclose(Mq, Mq.T, atol=1e-15)
    np.testing.assert_allclose(
        chain.gravity_forces(q, g) + chain.velocity_forces(q, dq) + Mq @ ddq, tau, atol=1e-10
    )
    # forward dynamics inverts inverse dynamics
    np.testing.assert_allclose(chain.forward_dynamics(q, dq, tau, g=g), ddq, atol=1e-9)
    # batches
    np.testing.assert_allclose(chain.mass_matrix(np.stack([q, q]))[1], Mq, atol=1e-15)


def test_ik_reaches_poses_of_the_coupled_chain(chain):
    target = chain.fk([0.5, -0.4])
    r = chain.ik(target, q0=[0.3, -0.1])
    assert r.converged
    np.testing.assert_allclose(chain.fk(r.theta), target, atol=1e-8)
    # a pose the full chain reaches but the coupling does not (follower moved on its own)
    th = chain.expand([0.5, -0.4])
    th[1] += 0.5
    r = chain.ik(chain.full.fk(th), q0=[0.5, -0.4], max_restarts=2, max_iterations=200)
    assert not r.converged


def test_chains_without_mimic_joints_are_the_identity_map():
    xml = hand().replace('<mimic joint="j1" multiplier="-1.5" offset="0.2"/>', "")
    c = mrkit.MimicChain.from_urdf(xml, tip_link="l2")
    np.testing.assert_array_equal(c.G, np.eye(2))
    plain = mrkit.OpenChain.from_urdf(xml, tip_link="l2")
    np.testing.assert_allclose(c.mass_matrix([0.2, 0.3]), plain.mass_matrix([0.2, 0.3]))


def test_lists_refuse_a_coupled_chain_and_name_the_joint():
    with pytest.raises(ValueError, match="joint 'j2'.*mimic.*MimicChain"):
        load_urdf(hand(), tip_link="tip")
    with pytest.raises(ValueError, match="joint 'j2'.*mimic.*MimicChain"):
        mrkit.OpenChain.from_urdf(hand(), tip_link="tip")


def test_unknown_leader_is_an_independent_joint_and_cycles_raise():
    xml = hand().replace('mimic joint="jf"', 'mimic joint="nowhere"')
    c = mrkit.MimicChain.from_urdf(xml, tip_link="tip")
    assert c.joint_names == ["j1", "jp"]
    cyc = hand().replace('<mimic joint="j1"', '<mimic joint="j3"')
    with pytest.raises(ValueError, match="cycle"):
        mrkit.MimicChain.from_urdf(cyc, tip_link="tip")
    bad = hand().replace('multiplier="2"', 'multiplier="nan"')
    with pytest.raises(ValueError, match="joint 'jp'.*mimic"):
        mrkit.MimicChain.from_urdf(bad, tip_link="tip")


def test_bad_coordinates_raise(chain):
    with pytest.raises(ValueError, match=r"q: expected \(\.\.\., 2\)"):
        chain.fk([0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="dq: contains NaN"):
        chain.inverse_dynamics([0, 0], [np.nan, 0], [0, 0])
    with pytest.raises(TypeError, match="full"):
        mrkit.MimicChain("not a chain", np.eye(1))  # type: ignore[arg-type]
