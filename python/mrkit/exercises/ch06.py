"""Chapter 6: inverse kinematics. Numerical IK (Newton-Raphson / damped least squares) on the WAM.

``OpenChain.ik(T)`` iterates theta^{i+1} = theta^i + J_b^+ V_b with [V_b] = log(T(theta^i)^-1 T)
(book section 6.2.2, with damping and restarts); an unreachable target comes back with
``converged=False`` and the closest configuration found.
"""

from __future__ import annotations

import numpy as np

import mrkit
from mrkit import robots

from ._registry import Answer, omit, part

omit("6.1", "graphical Newton-Raphson on a function given only by a plot (Figure 6.1)")
omit("6.2", "the RRP robot's geometry is given only by a drawing (Figure 6.2)")

# ---- 6.3: the dressing assistant's two 7R WAM arms ---------------------------------------------
WAM_L1, WAM_L2, WAM_L3, WAM_W1 = 0.55, 0.3, 0.06, 0.045  # the WAM of book section 4.1.3 (m)


def wam(arm: str) -> mrkit.OpenChain:
    """One arm of Figure 6.3(b), D_x = D_z = 0.3 m, in {w}: the 7R WAM of book section 4.1.3, the
    right arm's base at (-D_x, 0, D_z) turned by pi about z_w, the left arm's mounted
    symmetrically at (D_x, 0, D_z) (see :func:`mrkit.robots.wam_dressing`)."""
    return robots.wam_dressing(arm, Dx=0.3, Dz=0.3)


LEFT_SHOULDER = np.array([0.3, 0, 0.3])  # where joints 1-3 of the left arm meet
TARGET_63 = np.array([[0, 0, 1, 0.15], [0, -1, 0, 0], [1, 0, 0, 0.3], [0, 0, 0, 1.0]])


@part(
    "6.3a",
    "Dressing assistant: how many IK solutions to expect",
    book={"solutions": "infinitely many"},
)
def ex_6_3a() -> Answer:
    # A 7R arm positioning a frame in SE(3) (6 dof) is redundant by 7 - 6 = 1: a reachable
    # target generically has a one-parameter family of solutions.
    redundancy = wam("right").dof - 6
    return {
        "redundancy": redundancy,
        "solutions": "infinitely many" if redundancy > 0 else "finitely many",
    }


@part(
    "6.3b",
    "Dressing assistant: can the left arm reach T?",
    book={"reachable": False},
    note="The wrist centre would be 0.21 m from the left shoulder, closer than the 0.248 m the "
    "elbow allows: outside the workspace, as printed.",
)
def ex_6_3b() -> Answer:
    left = wam("left")
    r = left.ik(TARGET_63, max_restarts=20)
    # Why: joints 1-3 meet at the shoulder, 5-7 at the wrist centre (L3 behind {b} along z_b);
    # their distance depends on theta_4 only, between ||u|| - ||f|| and ||u|| + ||f|| with u, f
    # the shoulder-elbow and elbow-wrist offsets.
    u, f = np.array([WAM_W1, 0, WAM_L1]), np.array([-WAM_W1, 0, WAM_L2])
    wrist = TARGET_63[:3, 3] - WAM_L3 * TARGET_63[:3, 2]
    return {
        "reachable": bool(r.converged),
        "closest_position_error": r.position_error,
        "shoulder_to_wrist": np.linalg.norm(wrist - LEFT_SHOULDER),
        "shoulder_to_wrist_range": [
            np.linalg.norm(u) - np.linalg.norm(f),
            np.linalg.norm(u) + np.linalg.norm(f),
        ],
    }


@part(
    "6.3c",
    "Dressing assistant: can the right arm reach T? (IK, then FK to verify)",
    book={
        "reachable": True,
        "M": [[-1, 0, 0, -0.3], [0, -1, 0, 0], [0, 0, 1, 1.21], [0, 0, 0, 1]],
        "J_b_home": [
            [0, 0, 0, 0, 0, 0, 0],
            [0, 1, 0, 1, 0, 1, 0],
            [1, 0, 1, 0, 1, 0, 1],
            [0, 0.91, 0, 0.36, 0, 0.06, 0],
            [0, 0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0.045, 0, 0, 0],
        ],
    },
    rtol=0,
    atol=1e-9,
    note="The arm is redundant, so theta is one solution of infinitely many; the printed "
    "theta = (0, -2.2130, 0, 2.6198, 0, -1.9776, 0) is another (it reaches T to 3e-4).",
)
def ex_6_3c() -> Answer:
    right = wam("right")
    r = right.ik(TARGET_63)
    return {
        "reachable": bool(r.converged),
        "theta": r.theta,
        "T_reached": right.fk(r.theta),  # forward kinematics to verify
        "M": right.M,
        "J_b_home": right.jacobian_body(np.zeros(7)),
    }
