"""The benchmark robots, built the same way in mrkit, the reference ``modern_robotics`` (raw
lists) and Pinocchio.

* ``ur5``: the UR5 of the MR course (``mrkit.robots.ur5`` with the real arm's dimensions and
  the course's link inertias).
* ``iiwa``: the KUKA LBR iiwa of practice exercises 4.1 / 5.1 (L1..L4 = 0.34, 0.4, 0.4, 0.15 m)
  with plausible link masses and principal inertias about centres of mass on the z axis. The
  same numbers are in ``crates/mrkit/benches/core.rs``.

Pinocchio orders twists (v, omega) and wrenches (f, m); the book and mrkit (omega, v) and
(m, f): everything crossing the boundary is converted in ``benchmarks/run.py``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

import mrkit


def ur5_lists() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M, Slist, Mlist, Glist) of the MR-course UR5: ``mrkit.robots.ur5`` with the real arm's
    dimensions, whose lists equal the course's (checked in tests/test_robots.py)."""
    return mrkit.robots.description(
        "ur5", W1=0.10915, W2=0.0823, L1=0.425, L2=0.39225, H1=0.089159, H2=0.09465
    ).to_mr()


def iiwa_lists() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(M, Slist, Mlist, Glist) of the 7-joint iiwa with plausible inertias."""
    L1, L2, L3, L4 = 0.34, 0.4, 0.4, 0.15
    com = [0.17, 0.44, 0.64, 0.84, 1.04, 1.19, 1.26]
    mass = [4.0, 4.0, 3.0, 2.7, 1.7, 1.8, 0.3]
    inert = [
        [0.03, 0.03, 0.012],
        [0.03, 0.03, 0.012],
        [0.025, 0.025, 0.01],
        [0.02, 0.02, 0.008],
        [0.012, 0.012, 0.005],
        [0.006, 0.006, 0.004],
        [0.0008, 0.0008, 0.0005],
    ]
    tip = L1 + L2 + L3 + L4
    heights = com + [tip]
    Mlist = np.array([np.eye(4) for _ in heights])
    prev = 0.0
    for i, h in enumerate(heights):
        Mlist[i, 2, 3] = h - prev
        prev = h
    Glist = np.array([np.diag([*inert[i], mass[i], mass[i], mass[i]]) for i in range(7)])
    z, x = np.array([0.0, 0, 1]), np.array([1.0, 0, 0])
    axes = [z, x, z, x, z, x, z]
    points = [0.0, L1, 0.0, L1 + L2, 0.0, L1 + L2 + L3, 0.0]
    Slist = np.zeros((6, 7))
    for i in range(7):
        q = np.array([0.0, 0.0, points[i]])
        Slist[:3, i] = axes[i]
        Slist[3:, i] = -np.cross(axes[i], q)
    M = np.eye(4)
    M[2, 3] = tip
    return M, Slist, Mlist, Glist


def pinocchio_model(lists):
    """A Pinocchio model of the chain with an end-effector frame "ee" at {b}.

    Joint frame J_i sits on joint axis i at home with space-aligned axes; link i's inertia
    (given in its frame {i}, home pose M_0i) is re-expressed in J_i. Returns (model, frame id).
    """
    import pinocchio as pin

    M, S, Mlist, Glist = lists
    n = S.shape[1]
    model = pin.Model()
    home = [np.eye(4)]
    acc = np.eye(4)
    for Mi in Mlist:
        acc = acc @ Mi
        home.append(acc.copy())
    parent, J_prev = 0, np.eye(4)
    for i in range(n):
        w, v = S[:3, i], S[3:, i]
        J = np.eye(4)
        if np.linalg.norm(w) > 0:
            J[:3, 3] = np.cross(w, v)
            jm = pin.JointModelRevoluteUnaligned(w)
        else:
            jm = pin.JointModelPrismaticUnaligned(v)
        jid = model.addJoint(parent, jm, pin.SE3(np.linalg.inv(J_prev) @ J), f"j{i + 1}")
        G = Glist[i]
        m = mrkit.inertia.mass(G)
        c = mrkit.inertia.center_of_mass(G)
        Ic = mrkit.inertia.rotational_inertia(G)
        T_Ji = np.linalg.inv(J) @ home[i + 1]  # {i} seen from J_i
        R, p = T_Ji[:3, :3], T_Ji[:3, 3]
        model.appendBodyToJoint(jid, pin.Inertia(m, R @ c + p, R @ Ic @ R.T), pin.SE3.Identity())
        parent, J_prev = jid, J
    ee = pin.SE3(np.linalg.inv(J_prev) @ M)
    fid = model.addFrame(pin.Frame("ee", parent, ee, pin.FrameType.OP_FRAME))
    return model, fid


@dataclass
class Robot:
    name: str
    lists: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    chain: mrkit.OpenChain
    pin_model: object
    pin_data: object
    pin_frame: int

    @property
    def n(self) -> int:
        return int(self.lists[1].shape[1])


def build(name: str) -> Robot:
    lists = {"ur5": ur5_lists, "iiwa": iiwa_lists}[name]()
    M, S, Mlist, Glist = lists
    chain = mrkit.OpenChain.from_mr(M, S, Mlist, Glist)
    model, fid = pinocchio_model(lists)
    return Robot(name, lists, chain, model, model.createData(), fid)
