"""Chapter 4: forward kinematics. The robots of the exercises are in ``mrkit.robots``.

A revolute joint turning about the unit axis omega_i through the point q_i has the space screw
axis S_i = (omega_i, -omega_i x q_i) (book section 4.1.1): each factory of ``mrkit.robots`` builds
its S_list that way from the joint axes and points of the exercise's figure (its docstring lists
them; ``OpenChain.from_axes`` does the same for your own robots). The body axes are
B_i = [Ad_{M^-1}] S_i, and T(theta) = e^[S_1]theta_1 ... e^[S_n]theta_n M (eq. 4.14)
= M e^[B_1]theta_1 ... e^[B_n]theta_n (eq. 4.16).
"""

from __future__ import annotations

import numpy as np

import mrkit
from mrkit import robots

from ._registry import Answer, part, plot

# ---- 4.1 / 5.1: KUKA LBR iiwa --------------------------------------------------------------------
IIWA_L = _L1, _L2, _L3, _L4 = (0.34, 0.4, 0.4, 0.15)  # L1..L4 of exercise 5.1 (m)


def in_units(robot: mrkit.OpenChain, unit: float) -> mrkit.OpenChain:
    """The robot with lengths in metres / ``unit`` (``unit=1e-3``: millimetres), as the exercise
    states them. Lengths enter M's position and the screw axes' linear parts v = -omega x q."""
    M, S = robot.M.copy(), robot.Slist.copy()
    M[:3, 3] /= unit
    S[3:] /= unit
    return mrkit.OpenChain.from_mr(M, S)


MM, CM = 1e-3, 1e-2


def iiwa() -> mrkit.OpenChain:
    """Figure 4.1 with the lengths of 5.1 (see :func:`mrkit.robots.iiwa`)."""
    return robots.iiwa(*IIWA_L)


@part(
    "4.1",
    "KUKA LBR iiwa: M, S_list, B_list (lengths of 5.1: 0.34, 0.4, 0.4, 0.15 m)",
    book={  # the printed matrices, in L1..L4, with the lengths of 5.1
        "M": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, _L1 + _L2 + _L3 + _L4], [0, 0, 0, 1]],
        "S_list": [
            [0, 1, 0, 1, 0, 1, 0],
            [0, 0, 0, 0, 0, 0, 0],
            [1, 0, 1, 0, 1, 0, 1],
            [0, 0, 0, 0, 0, 0, 0],
            [0, _L1, 0, _L1 + _L2, 0, _L1 + _L2 + _L3, 0],
            [0, 0, 0, 0, 0, 0, 0],
        ],
        "B_list": [
            [0, 1, 0, 1, 0, 1, 0],
            [0, 0, 0, 0, 0, 0, 0],
            [1, 0, 1, 0, 1, 0, 1],
            [0, 0, 0, 0, 0, 0, 0],
            [0, -(_L2 + _L3 + _L4), 0, -(_L3 + _L4), 0, -_L4, 0],
            [0, 0, 0, 0, 0, 0, 0],
        ],
    },
    rtol=0,
    atol=1e-12,
)
def ex_4_1() -> Answer:
    c = iiwa()
    return {"M": c.M, "S_list": c.Slist, "B_list": c.Blist}


# ---- 4.2: KINOVA 4-dof (mm) ---------------------------------------------------------------------


def kinova4() -> mrkit.OpenChain:
    """Figure 4.2 in mm: joints 1 and 4 about y, 2 and 3 about z, at 0, 275.5, 685.5 and 992.8 mm
    along y_s (joint 4 and {b} 9.8 mm behind, -z_s); {b} aligned with {s}."""
    return in_units(robots.kinova4(), MM)


@part(
    "4.2a",
    "KINOVA 4-dof arm: M (mm)",
    book={"M": [[1, 0, 0, 0], [0, 1, 0, 992.8], [0, 0, 1, -9.8], [0, 0, 0, 1]]},
    rtol=0,
    atol=1e-9,
)
def ex_4_2a() -> Answer:
    return {"M": kinova4().M}


@part(
    "4.2b",
    "KINOVA 4-dof arm: S_list (mm)",
    book={
        "S_list": [
            [0, 0, 0, 0],
            [1, 0, 0, 1],
            [0, 1, 1, 0],
            [0, 275.5, 685.5, 9.8],
            [0, 0, 0, 0],
            [0, 0, 0, 0],
        ]
    },
    rtol=0,
    atol=1e-9,
)
def ex_4_2b() -> Answer:
    return {"S_list": kinova4().Slist}


# ---- 4.3: Sawyer (mm) ---------------------------------------------------------------------------


def sawyer() -> mrkit.OpenChain:
    """Figure 4.4 in mm (joint 2 is 317 mm above {s}): joint 1 about z_s; joints 2, 4, 6 about
    y, -y, y through x = 83.87, 483.87, 883.87; joints 3, 5, 7 about x through y = 192.5, 24,
    160.3; {b} at (1003.9, 160.3, 317) with x_b = y_s, y_b = z_s, z_b = x_s."""
    return in_units(robots.sawyer(), MM)


@part("4.3a", "Sawyer: a stick-and-cylinder model (the figure), joint axes and points (mm)")
def ex_4_3a() -> Answer:
    c = sawyer()
    # The drawing's data: each revolute joint's axis omega_i and a point q_i on it, from S_i.
    omega = c.Slist[:3].T
    q = np.cross(omega, c.Slist[3:].T)  # the point of the axis closest to {s}: omega x v
    return {"joint_axes": omega, "joint_points": q, "M": c.M}


@plot("4.3a", "4.3a_sawyer.png")
def plot_4_3a() -> object:
    return sawyer().plot(labels=True, title="4.3(a): Sawyer at home (mm)", figsize=(7, 6))


@part(
    "4.3b",
    "Sawyer: M (mm)",
    book={"M": [[0, 0, 1, 1003.9], [1, 0, 0, 160.3], [0, 1, 0, 317.0], [0, 0, 0, 1]]},
    rtol=0,
    atol=1e-9,
)
def ex_4_3b() -> Answer:
    return {"M": sawyer().M}


@part(
    "4.3c",
    "Sawyer: S_list and B_list (mm)",
    book={
        "S_list": [
            [0, 0, 1, 0, 1, 0, 1],
            [0, 1, 0, -1, 0, 1, 0],
            [1, 0, 0, 0, 0, 0, 0],
            [0, -317, 0, 317, 0, -317, 0],
            [0, 0, 317, 0, 317, 0, 317],
            [0, 83.87, -192.5, -483.87, -24, 883.87, -160.3],
        ],
        "B_list": [
            [0, 1, 0, -1, 0, 1, 0],
            [1, 0, 0, 0, 0, 0, 0],
            [0, 0, 1, 0, 1, 0, 1],
            [1003.9, 0, -32.2, 0, 0, 0, 0],
            [0, -920, 0, 520, 136.3, -120, 0],
            [-160.3, 0, 0, 0, 0, 0, 0],
        ],
    },
    rtol=0,
    atol=0.05,  # the printed -920, 520, -120 are -920.03, 520.03, -120.03 rounded
    note="The printed B_list has a typo in column 3: B_3 = (0, 0, 1, 0, -32.2, 0) (axis 3 is z_b "
    "through q_b = (32.2, 0, *), so v_b = -z_b x q_b = (0, -32.2, 0)); the printed column puts "
    "-32.2 in the v_x row. The printed S_list is right.",
)
def ex_4_3c() -> Answer:
    c = sawyer()
    return {"S_list": c.Slist, "B_list": c.Blist}


@part(
    "4.3d",
    "Sawyer: T at theta = (0, pi/2, 0, pi/2, 0, pi/2, 0) (mm)",
    book={"T": [[0, 1, 0, 483.87], [1, 0, 0, 160.3], [0, 0, -1, -203], [0, 0, 0, 1]]},
    rtol=0,
    atol=0.05,  # -203 is -203.03 rounded
)
def ex_4_3d() -> Answer:
    c, theta = sawyer(), [0, np.pi / 2, 0, np.pi / 2, 0, np.pi / 2, 0]
    return {"T": c.fk(theta), "T_body": c.fk_body(theta)}  # e^[S]theta M = M e^[B]theta


# ---- 4.4: da Vinci Xi arm as a 6R chain (cm) ----------------------------------------------------


def da_vinci_arm() -> mrkit.OpenChain:
    """Figure 4.6 in cm: {b} aligned with {s} at (10, 0, 90); axes 1, 2, 6 along z through x = 0,
    12, 10; axis 3 along x at height 45, axes 4 and 5 along -x at heights 75 and 50."""
    return in_units(robots.da_vinci_arm(), CM)


@part(
    "4.4b",
    "da Vinci arm: M (cm)",
    book={"M": [[1, 0, 0, 10], [0, 1, 0, 0], [0, 0, 1, 90], [0, 0, 0, 1]]},
    rtol=0,
    atol=1e-9,
    note="The printed solution labels this part (b); the exercise asks for M in (a).",
)
def ex_4_4b() -> Answer:
    return {"M": da_vinci_arm().M}


@part(
    "4.4c",
    "da Vinci arm: S_list and T at theta = (0, pi/4, 0, pi/4, 3pi/4, pi/2) (cm)",
    book={
        "S_list": [
            [0, 0, 1, -1, -1, 0],
            [0, 0, 0, 0, 0, 0],
            [1, 1, 0, 0, 0, 1],
            [0, 0, 0, 0, 0, 0],
            [0, -12, 45, -75, -50, -10],
            [0, 0, 0, 0, 0, 0],
        ],
        "T": [[0.7071, -0.7071, 0, 23], [-0.7071, -0.7071, 0, -14], [0, 0, -1, 17], [0, 0, 0, 1]],
    },
    rtol=0,
    atol=0.5,  # the printed position is rounded to the centimetre: (23.09, -13.91, 17.32)
)
def ex_4_4c() -> Answer:
    c = da_vinci_arm()
    return {"S_list": c.Slist, "T": c.fk([0, np.pi / 4, 0, np.pi / 4, 3 * np.pi / 4, np.pi / 2])}
