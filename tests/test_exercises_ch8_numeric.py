"""The seed's chapter 8 numeric exercises (8.6, 8.10, 8.11), computed from first principles."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from mrkit import inertia


def test_exercise_8_6_ring_spatial_inertia():
    # A ring of mass 10 and radius 3 in the y_b-z_b plane: every point is 3 from the x_b axis,
    # so I_xx = m r² = 90; by the perpendicular-axis theorem I_yy + I_zz = I_xx with I_yy = I_zz
    # by symmetry, so each is 45. The printed solution agrees.
    G = inertia.spatial_inertia(10.0, (0, 0, 0), inertia.ring(10.0, 3.0, axis="x"))
    np.testing.assert_allclose(G, np.diag([90.0, 45, 45, 10, 10, 10]), atol=1e-13)


def test_exercise_8_10_cube_and_sphere():
    # Cube (m = 2, l = 2) centred at z = 1 and sphere (m = 1, r = 1) centred at z = 3 on one z
    # axis (the sphere resting on the cube). The common centre of mass is at
    # z = (2·1 + 1·3) / 3 = 5/3, so the offsets are 2/3 (cube) and 4/3 (sphere) and
    #   I_xx = I_yy = 2·4/6 + 2·(2/3)² + 2/5 + 1·(4/3)² = 4/3 + 8/9 + 2/5 + 16/9 = 4.4
    #   I_zz = 4/3 + 2/5 = 1.7333...
    # The printed solution, diag(6.48, 6.48, 1.73, 3, 3, 3), divides by 2 instead of the total
    # mass 3 when locating the centre of mass (z = 2.5); its transverse moments are therefore
    # taken about a point that is not the centre of mass and are wrong.
    cube = inertia.spatial_inertia(2.0, inertia=inertia.cube(2.0, 2.0))
    sphere = inertia.spatial_inertia(1.0, inertia=inertia.solid_sphere(1.0, 1.0))
    Tc, Ts = np.eye(4), np.eye(4)
    Tc[2, 3], Ts[2, 3] = 1.0, 3.0
    G, com = inertia.combine([cube, sphere], [Tc, Ts])
    np.testing.assert_allclose(com, [0, 0, 5 / 3], atol=1e-15)
    np.testing.assert_allclose(G, np.diag([4.4, 4.4, 26 / 15, 3, 3, 3]), atol=1e-13)
    assert not np.isclose(G[0, 0], 6.48, atol=1e-2)


@pytest.mark.parametrize("seed", range(5))
def test_exercise_8_11_rnea_on_the_2r_arm(seed):
    # Planar 2R arm, point masses m_i at the link ends (frames {i} at the masses), joints on z,
    # links along x, gravity g along -y. The Lagrangian closed form (book section 8.1.1):
    #   τ1 = (m1 L1² + m2 (L1² + 2 L1 L2 c2 + L2²)) θ̈1 + m2 (L1 L2 c2 + L2²) θ̈2
    #        − m2 L1 L2 s2 (2 θ̇1 θ̇2 + θ̇2²) + (m1 + m2) L1 g c1 + m2 g L2 c12
    #   τ2 = m2 (L1 L2 c2 + L2²) θ̈1 + m2 L2² θ̈2 + m2 L1 L2 θ̇1² s2 + m2 g L2 c12
    # (The printed step-by-step solution has θ̇ where θ̈ belongs in several places, e.g. its
    # τ2 reads "θ̇1 (L2 + L1 cos θ2)"; the final comparison is with this closed form.)
    rng = np.random.default_rng(seed)
    L1, L2, m1, m2 = rng.uniform(0.5, 2.0, 4)
    g = 9.81
    Mlist = np.array([np.eye(4)] * 3)
    Mlist[0][0, 3], Mlist[1][0, 3] = L1, L2  # M_01, M_12; {3} = {2}
    Glist = np.array([np.diag([0, 0, 0, m, m, m]) for m in (m1, m2)])
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -L1, 0]], dtype=float).T
    M = Mlist[0] @ Mlist[1]
    arm = mrkit.OpenChain.from_mr(M, S, Mlist, Glist)
    th, dth, ddth = rng.uniform(-2, 2, (3, 2))
    c1, c2, s2, c12 = np.cos(th[0]), np.cos(th[1]), np.sin(th[1]), np.cos(th.sum())
    tau1 = (
        (m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2)) * ddth[0]
        + m2 * (L1 * L2 * c2 + L2**2) * ddth[1]
        - m2 * L1 * L2 * s2 * (2 * dth[0] * dth[1] + dth[1] ** 2)
        + (m1 + m2) * L1 * g * c1
        + m2 * g * L2 * c12
    )
    tau2 = (
        m2 * (L1 * L2 * c2 + L2**2) * ddth[0]
        + m2 * L2**2 * ddth[1]
        + m2 * L1 * L2 * dth[0] ** 2 * s2
        + m2 * g * L2 * c12
    )
    tau = arm.rnea(th, dth, ddth, g=[0, -g, 0])
    np.testing.assert_allclose(tau, [tau1, tau2], rtol=1e-12, atol=1e-12)
    # and the mass matrix of exercise 8.2
    Mm = arm.mass_matrix(th)
    np.testing.assert_allclose(
        Mm,
        [
            [m1 * L1**2 + m2 * (L1**2 + 2 * L1 * L2 * c2 + L2**2), m2 * (L1 * L2 * c2 + L2**2)],
            [m2 * (L1 * L2 * c2 + L2**2), m2 * L2**2],
        ],
        rtol=1e-12,
    )
