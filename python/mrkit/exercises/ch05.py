"""Chapter 5: velocity kinematics and statics. Jacobians, singularities, statics, manipulability.

J_s(theta) has columns J_si = [Ad_{e^[S_1]theta_1 ... e^[S_{i-1}]theta_{i-1}}] S_i (eq. 5.11),
J_b(theta) = [Ad_{T_bs}] J_s(theta) (eq. 5.18); the joint torques that produce an end-effector
wrench F are tau = J^T F (eq. 5.26); mu2 = lambda_max / lambda_min of A = J J^T (section 5.4).
"""

from __future__ import annotations

import numpy as np

import mrkit
from mrkit import robots

from ._registry import Answer, omit, part
from .ch04 import iiwa

# ---- 5.1: the iiwa of 4.1 with L1 = 0.34, L2 = 0.4, L3 = 0.4, L4 = 0.15 m ------------------------
_home = np.zeros(7)
_theta_51 = np.arange(1, 8) * np.pi / 16  # theta_i = i pi / 16
_F = np.ones(6)  # (1 Nm, 1 Nm, 1 Nm, 1 N, 1 N, 1 N)


@part(
    "5.1a",
    "iiwa: space Jacobian at home",
    book={
        "J_s": [
            [0, 1, 0, 1, 0, 1, 0],
            [0, 0, 0, 0, 0, 0, 0],
            [1, 0, 1, 0, 1, 0, 1],
            [0, 0, 0, 0, 0, 0, 0],
            [0, 0.34, 0, 0.74, 0, 1.14, 0],
            [0, 0, 0, 0, 0, 0, 0],
        ]
    },
    rtol=0,
    atol=1e-9,
    note="The printed solution says 'linear units are mm'; the numbers are in metres.",
)
def ex_5_1a() -> Answer:
    return {"J_s": iiwa().jacobian_space(_home)}


@part(
    "5.1b",
    "iiwa: body Jacobian at home",
    book={
        "J_b": [
            [0, 1, 0, 1, 0, 1, 0],
            [0, 0, 0, 0, 0, 0, 0],
            [1, 0, 1, 0, 1, 0, 1],
            [0, 0, 0, 0, 0, 0, 0],
            [0, -0.95, 0, -0.55, 0, -0.15, 0],
            [0, 0, 0, 0, 0, 0, 0],
        ]
    },
    rtol=0,
    atol=1e-9,
)
def ex_5_1b() -> Answer:
    return {"J_b": iiwa().jacobian_body(_home)}


@part(
    "5.1c",
    "iiwa: rank at home, singularity, dimension of the feasible twists",
    book={"rank": 3, "singular": True, "feasible_twist_dimension": 3},
    rtol=0,
    atol=0,
)
def ex_5_1c() -> Answer:
    c = iiwa()
    rank = c.rank(_home)  # the same for J_s and J_b = [Ad] J_s
    # The feasible twists are the column space of J, of dimension rank J.
    return {"rank": rank, "singular": c.is_singular(_home), "feasible_twist_dimension": rank}


@part(
    "5.1d",
    "iiwa at theta_i = i pi/16: J_s, tau = J_s^T F_s, mu2 of the angular and linear ellipsoids",
    book={
        "tau": [1, 1.44, 0.78, 1.72, 1.13, 0.54, 2.29],
        "mu2_angular": 2.427,
        "mu2_linear": 30.5,
    },
    rtol=2e-3,
    atol=5e-3,
)
def ex_5_1d() -> Answer:
    c = iiwa()
    return {
        "J_s": c.jacobian_space(_theta_51),
        "tau": c.joint_torques(_theta_51, _F, frame="space"),
        "mu2_angular": c.manipulability_ellipsoid(_theta_51, "space", "angular").mu2,
        "mu2_linear": c.manipulability_ellipsoid(_theta_51, "space", "linear").mu2,
    }


@part(
    "5.1e",
    "iiwa at theta_i = i pi/16: J_b, tau = J_b^T F_b, mu2 of the angular and linear ellipsoids",
    book={
        "tau": [-0.19, 1.76, 0.18, 0.26, 1.36, -0.96, 1],
        "mu2_angular": 2.427,
        "mu2_linear": 20.6,
    },
    rtol=2e-3,
    atol=5e-3,
)
def ex_5_1e() -> Answer:
    c = iiwa()
    return {
        "J_b": c.jacobian_body(_theta_51),
        "tau": c.joint_torques(_theta_51, _F, frame="body"),
        "mu2_angular": c.manipulability_ellipsoid(_theta_51, "body", "angular").mu2,
        "mu2_linear": c.manipulability_ellipsoid(_theta_51, "body", "linear").mu2,
    }


omit("5.2", "answers in terms of an unspecified rank k (8 - k, 6 - k) and qualitative statements")


# ---- 5.3: planar RPR --------------------------------------------------------------------------
@part(
    "5.3",
    "Planar RPR: body Jacobian at the configuration shown",
    book={
        "J_b": [
            [1, 0, 1],
            [0, 0, 0],
            [0, 0, 0],
            [0, 0, 0],
            [-7, 1 / np.sqrt(2), -3],
            [5, 1 / np.sqrt(2), 1],
        ]
    },
    rtol=0,
    atol=1e-12,
)
def ex_5_3() -> Answer:
    # Joints 1 and 3 turn about x_b through q1 = (0, -5, -7) and q3 = (0, -1, -3) (in {b});
    # joint 2 slides from joint 1 towards joint 3. mrkit.robots.rpr_planar takes the configuration
    # shown as home with {s} = {b} there, so the body Jacobian there is the list of screw axes.
    c = robots.rpr_planar()
    return {"J_b": c.jacobian_body(np.zeros(3))}


# ---- 5.4: the pick-and-place PRRPPR arm (m) ------------------------------------------------------


def pick_and_place() -> mrkit.OpenChain:
    """Figure 5.2: P along z_s; R about z_s through the origin; R about z through (0.15, 0, 0);
    P along x_s; P along -z_s; R about z through (0.40, 0, 0). {b} aligned with {s}, 0.40 m along
    x_s and 7 cm above {s} (see :func:`mrkit.robots.pick_and_place`)."""
    return robots.pick_and_place()


@part(
    "5.4a",
    "Pick-and-place arm: M",
    book={"M": [[1, 0, 0, 0.40], [0, 1, 0, 0], [0, 0, 0, 0.07], [0, 0, 0, 1]]},
    rtol=0,
    atol=1e-12,
    note="The printed M has 0 in the (3, 3) entry, which is not a rotation matrix; {b} is "
    "aligned with {s} (the caption of Figure 5.2), so R = I and the entry is 1. A typo.",
)
def ex_5_4a() -> Answer:
    return {"M": pick_and_place().M}


@part(
    "5.4b",
    "Pick-and-place arm: S_list = J_s(0)",
    book={
        "S_list": [
            [0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 1],
            [0, 0, 0, 1, 0, 0],
            [0, 0, -0.15, 0, 0, -0.40],
            [1, 0, 0, 0, -1, 0],
        ]
    },
    rtol=0,
    atol=1e-12,
)
def ex_5_4b() -> Answer:
    return {"S_list": pick_and_place().Slist}


@part(
    "5.4c",
    "Pick-and-place arm: J_b(0) = [Ad_M^-1] S_list",
    book={
        "J_b": [
            [0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 1],
            [0, 0, 0, 1, 0, 0],
            [0, 0.4, 0.25, 0, 0, 0],
            [1, 0, 0, 0, -1, 0],
        ]
    },
    rtol=0,
    atol=1e-12,
)
def ex_5_4c() -> Answer:
    return {"J_b": pick_and_place().jacobian_body(np.zeros(6))}


@part(
    "5.4d",
    "Pick-and-place arm: torques resisting F_s = (0, 0, 0, 5, 10, 0) at home",
    book={"tau": [0, 0, 1.5, -5, 0, 4]},
    rtol=0,
    atol=1e-12,
)
def ex_5_4d() -> Answer:
    # To resist the wrench F_s the environment applies, the joints produce -J_s^T F_s.
    F_s = np.array([0, 0, 0, 5, 10, 0.0])
    return {"tau": -pick_and_place().joint_torques(np.zeros(6), F_s, frame="space")}


@part(
    "5.4e",
    "Pick-and-place arm: J_s at theta = (10, pi/4, -pi/4, 2, 2, 0)",
    book={
        "J_s": [
            [0, 0, 0, 0, 0, 0],
            [0, 0, 0, 0, 0, 0],
            [0, 1, 1, 0, 0, 1],
            [0, 0, 0.11, 1, 0, 0.11],
            [0, 0, -0.11, 0, 0, -2.36],
            [1, 0, 0, 0, -1, 0],
        ]
    },
    rtol=0,
    atol=5e-3,  # printed to two decimals
)
def ex_5_4e() -> Answer:
    return {"J_s": pick_and_place().jacobian_space([10, np.pi / 4, -np.pi / 4, 2, 2, 0])}
