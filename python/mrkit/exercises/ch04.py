"""Chapter 4: forward kinematics. Each robot is built from its joint axes, as the exercise asks.

A revolute joint turning about the unit axis omega_i through the point q_i has the space screw
axis S_i = (omega_i, -omega_i x q_i) (book section 4.1.1); ``OpenChain.from_axes`` does exactly
that. The body axes are B_i = [Ad_{M^-1}] S_i, and T(theta) = e^[S_1]theta_1 ... e^[S_n]theta_n M
(eq. 4.14) = M e^[B_1]theta_1 ... e^[B_n]theta_n (eq. 4.16).
"""

from __future__ import annotations

import numpy as np

import mrkit

from ._registry import Answer, part, plot

x, y, z = np.eye(3)


def T_from(R: object = None, p: object = (0, 0, 0)) -> np.ndarray:
    """The homogeneous transform (R, p)."""
    return mrkit.se3.from_rp(np.eye(3) if R is None else R, p)


# ---- 4.1 / 5.1: KUKA LBR iiwa --------------------------------------------------------------------
IIWA_L = _L1, _L2, _L3, _L4 = (0.34, 0.4, 0.4, 0.15)  # L1..L4 of exercise 5.1 (m)


def iiwa(L1: float = 0.34, L2: float = 0.4, L3: float = 0.4, L4: float = 0.15) -> mrkit.OpenChain:
    """Figure 4.1: joints 1, 3, 5, 7 about z_s through the origin, joints 2, 4, 6 about x_s at
    heights L1, L1+L2, L1+L2+L3 (the direction the solutions use); {b} aligned with {s} on top."""
    M = T_from(None, [0, 0, L1 + L2 + L3 + L4])
    axes = [z, x, z, x, z, x, z]
    points = [[0, 0, 0], [0, 0, L1], [0, 0, 0], [0, 0, L1 + L2], [0, 0, 0], [0, 0, L1 + L2 + L3], [0, 0, 0]]
    return mrkit.OpenChain.from_axes(M, axes, points)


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
    c = iiwa(*IIWA_L)
    return {"M": c.M, "S_list": c.Slist, "B_list": c.Blist}


# ---- 4.2: KINOVA 4-dof (mm) ---------------------------------------------------------------------


def kinova4() -> mrkit.OpenChain:
    """Figure 4.2 (mm): {b} aligned with {s}, 992.8 along y_s and 9.8 behind (-z_s); joints 1 and
    4 about y, 2 and 3 about z, at 0, 275.5, 685.5 and 992.8 mm along y_s."""
    M = T_from(None, [0, 992.8, -9.8])
    points = [[0, 0, 0], [0, 275.5, 0], [0, 685.5, 0], [0, 992.8, -9.8]]
    return mrkit.OpenChain.from_axes(M, [y, z, z, y], points)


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
    """Figure 4.4 (top view, mm; joint 2 is 317 mm above {s}): joint 1 about z_s; joints 2, 4, 6
    about y, -y, y through x = 83.87, 483.87, 883.87; joints 3, 5, 7 about x through
    y = 192.5, 24, 160.3 (the figure's dimensions, as the solution reads them); {b} at
    (1003.9, 160.3, 317) with x_b = y_s, y_b = z_s, z_b = x_s."""
    h = 317.0
    M = T_from(np.column_stack([y, z, x]), [1003.9, 160.3, h])
    axes = [z, y, x, -y, x, y, x]
    points = [[0, 0, 0], [83.87, 0, h], [0, 192.5, h], [483.87, 0, h], [0, 24, h], [883.87, 0, h], [0, 160.3, h]]
    return mrkit.OpenChain.from_axes(M, axes, points)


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
    """Figure 4.6 (cm): {b} aligned with {s} at (10, 0, 90); axes 1, 2, 6 along z through x = 0,
    12, 10; axis 3 along x at height 45, axes 4 and 5 along -x at heights 75 and 50 (the figure's
    dimensions, as the solution reads them)."""
    M = T_from(None, [10, 0, 90])
    axes = [z, z, x, -x, -x, z]
    points = [[0, 0, 0], [12, 0, 0], [0, 0, 45], [0, 0, 75], [0, 0, 50], [10, 0, 0]]
    return mrkit.OpenChain.from_axes(M, axes, points)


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
