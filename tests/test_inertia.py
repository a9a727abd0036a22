"""mrkit.inertia: construction, standard solids (against numerical integration), change of
frame, combination, validity."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mrkit
from mrkit import inertia

RNG = np.random.default_rng(3)


def sampled_inertia(points: np.ndarray, mass: float) -> np.ndarray:
    """Rotational inertia about the centroid of equal point masses: Σ m_k ([r]ᵀ[r])."""
    r = points - points.mean(axis=0)
    mk = mass / len(points)
    return mk * (np.sum(r * r) * np.eye(3) - r.T @ r)


def test_solids_against_sampled_mass_distributions():
    n = 200_000
    u = RNG.uniform(size=(n, 3))
    # box a x b x c
    a, b, c = 1.0, 2.0, 3.0
    pts = (u - 0.5) * [a, b, c]
    np.testing.assert_allclose(
        inertia.box(2.0, a, b, c), sampled_inertia(pts, 2.0), rtol=2e-2, atol=1e-2
    )
    # solid sphere by rejection
    p = RNG.uniform(-1, 1, size=(n, 3))
    p = p[np.sum(p * p, axis=1) <= 1]
    np.testing.assert_allclose(
        inertia.solid_sphere(3.0, 1.0), sampled_inertia(p, 3.0), rtol=2e-2, atol=2e-2
    )
    # hollow sphere: normalised gaussians
    s = RNG.normal(size=(n, 3))
    s /= np.linalg.norm(s, axis=1, keepdims=True)
    np.testing.assert_allclose(
        inertia.hollow_sphere(3.0, 1.0), sampled_inertia(s, 3.0), rtol=2e-2, atol=2e-2
    )
    # ring of radius 3 in the y-z plane (normal x), uniform in angle
    t = RNG.uniform(0, 2 * np.pi, n)
    ring = np.stack([0 * t, 3 * np.cos(t), 3 * np.sin(t)], axis=1)
    np.testing.assert_allclose(
        inertia.ring(10.0, 3.0, axis="x"), sampled_inertia(ring, 10.0), rtol=2e-2, atol=0.5
    )
    # disc: radius sqrt(uniform)
    rr = np.sqrt(RNG.uniform(size=n))
    disc = np.stack([rr * np.cos(t), rr * np.sin(t), 0 * t], axis=1)
    np.testing.assert_allclose(
        inertia.disc(4.0, 1.0), sampled_inertia(disc, 4.0), rtol=2e-2, atol=2e-2
    )
    # cylinder along z, radius 1, height 2
    cyl = np.stack([rr * np.cos(t), rr * np.sin(t), RNG.uniform(-1, 1, n)], axis=1)
    np.testing.assert_allclose(
        inertia.cylinder(12.0, 1.0, 2.0), sampled_inertia(cyl, 12.0), rtol=2e-2, atol=5e-2
    )
    # rod along z, length 2
    rod = np.stack([0 * t, 0 * t, RNG.uniform(-1, 1, n)], axis=1)
    np.testing.assert_allclose(
        inertia.rod(3.0, 2.0), sampled_inertia(rod, 3.0), rtol=2e-2, atol=1e-2
    )
    np.testing.assert_allclose(inertia.cube(6.0, 2.0), 4.0 * np.eye(3), atol=1e-14)
    np.testing.assert_array_equal(inertia.point_mass(1.0), np.zeros((3, 3)))


def test_ring_about_any_axis():
    I = inertia.ring(2.0, 1.5, axis=[1.0, 1.0, 0.0])
    u = np.array([1.0, 1.0, 0.0]) / np.sqrt(2)
    assert inertia.moment_about(I, u) == pytest.approx(2.0 * 1.5**2)
    w = np.array([1.0, -1.0, 0.0]) / np.sqrt(2)
    assert inertia.moment_about(I, w) == pytest.approx(0.5 * 2.0 * 1.5**2)
    # about a tangent line (parallel-axis theorem): m r²/2 + m r²
    assert inertia.moment_about(I, [0, 0, 1], mass=2.0, offset=1.5 * w) == pytest.approx(
        1.5 * 2.0 * 1.5**2
    )


def test_spatial_inertia_roundtrip_and_kinetic_energy():
    m, c = 2.5, np.array([0.1, -0.2, 0.3])
    Ic = inertia.box(m, 0.2, 0.4, 0.6)
    G = inertia.spatial_inertia(m, c, Ic)
    assert inertia.mass(G) == pytest.approx(m)
    np.testing.assert_allclose(inertia.center_of_mass(G), c, atol=1e-15)
    np.testing.assert_allclose(inertia.rotational_inertia(G), Ic, atol=1e-15)
    # ½ Vᵀ G V equals ½ m |v_c|² + ½ ωᵀ I_c ω with v_c = v + ω × c
    w, v = RNG.normal(size=3), RNG.normal(size=3)
    V = np.r_[w, v]
    vc = v + np.cross(w, c)
    assert 0.5 * V @ G @ V == pytest.approx(0.5 * m * vc @ vc + 0.5 * w @ Ic @ w)


def test_change_frame_is_eq_8_42_and_composes():
    G = inertia.spatial_inertia(1.3, [0.1, 0.0, 0.2], inertia.cylinder(1.3, 0.1, 0.5))
    T1 = np.eye(4)
    T1[:3, :3] = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    T1[:3, 3] = [1, 2, 3]
    T2 = np.eye(4)
    T2[:3, :3] = Rotation.from_rotvec([-0.4, 0.1, 0.2]).as_matrix()
    T2[:3, 3] = [-1, 0, 0.5]
    R, p = T1[:3, :3], T1[:3, 3]
    px = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
    Ad = np.block([[R, np.zeros((3, 3))], [px @ R, R]])
    np.testing.assert_allclose(inertia.change_frame(G, T1), Ad.T @ G @ Ad, atol=1e-13)
    np.testing.assert_allclose(
        inertia.change_frame(inertia.change_frame(G, T1), T2),
        inertia.change_frame(G, T1 @ T2),
        atol=1e-12,
    )
    # same body, so mass and the inertia about the centre of mass (rotated) are unchanged
    Ga = inertia.change_frame(G, T1)
    assert inertia.mass(Ga) == pytest.approx(1.3)
    np.testing.assert_allclose(
        inertia.rotational_inertia(Ga), R.T @ inertia.rotational_inertia(G) @ R, atol=1e-13
    )


@pytest.mark.parametrize(
    "bad, msg",
    [
        (np.diag([1.0, 1.0, 3.0, 1.0, 1.0, 1.0]), "triangle inequality"),
        (np.diag([-1.0, 1.0, 1.0, 1.0, 1.0, 1.0]), "not positive definite"),
        (np.diag([1.0, 1.0, 1.0, -1.0, -1.0, -1.0]), "positive mass"),
        (np.diag([1.0, 1.0, 1.0, 1.0, 2.0, 1.0]), "lower-right 3x3 block"),
        (np.eye(6) + 0.1 * np.triu(np.ones((6, 6)), 1), "symmetric"),
        (np.eye(6) + 0.1 * (np.eye(6, k=3) + np.eye(6, k=-3)), "skew-symmetric"),
    ],
)
def test_validate_rejects_impossible_inertias(bad, msg):
    with pytest.raises(ValueError, match=msg):
        inertia.validate(bad)
    assert not inertia.is_valid(bad)


def test_validate_accepts_idealised_bodies():
    for I in (
        inertia.point_mass(1.0),
        inertia.rod(1.0, 2.0),
        inertia.ring(1.0, 1.0),
        inertia.disc(2.0, 0.3),
    ):
        inertia.validate(inertia.spatial_inertia(1.0, RNG.normal(size=3), I))
    inertia.validate(np.zeros((6, 6)))  # a massless link
    with pytest.raises(ValueError, match="^mass: a rigid body needs a positive mass"):
        inertia.spatial_inertia(0.0)
    with pytest.raises(ValueError, match="^inertia: principal moments"):
        inertia.spatial_inertia(1.0, inertia=np.diag([1.0, 1.0, 2.5]))
    with pytest.raises(ValueError, match="^G: expected a \\(6, 6\\) spatial inertia"):
        inertia.validate(np.eye(5))


def test_combine_sums_about_the_common_centre_of_mass():
    G1 = inertia.spatial_inertia(2.0, inertia=inertia.box(2.0, 1, 1, 1))
    G2 = inertia.spatial_inertia(1.0, inertia=inertia.solid_sphere(1.0, 0.5))
    T1, T2 = np.eye(4), np.eye(4)
    T1[:3, 3] = [0, 0, 0]
    T2[:3, 3] = [3.0, 0, 0]
    G, com = inertia.combine([G1, G2], [T1, T2])
    np.testing.assert_allclose(com, [1.0, 0, 0], atol=1e-15)
    # parallel axis: about y through the COM, 2·1² + 1·2² added to the bodies' own moments
    want_y = 2.0 / 6 + 0.4 * 0.25 + 2.0 * 1.0 + 1.0 * 4.0
    assert G[1, 1] == pytest.approx(want_y)
    assert G[0, 0] == pytest.approx(2.0 / 6 + 0.4 * 0.25)
    np.testing.assert_allclose(G[3:, 3:], 3.0 * np.eye(3))
    np.testing.assert_allclose(G[:3, 3:], 0.0, atol=1e-14)
    with pytest.raises(ValueError, match="^bodies\\[1\\]"):
        inertia.combine([G1, -np.eye(6)], [T1, T2])


# ------------------------------------------------------------- inertias as users have them
# (issue 13.3: compute with physically impossible inertias, warn once in the idiomatic API)

import warnings  # noqa: E402

import modern_robotics as ref  # noqa: E402

from mrkit import modern_robotics as mr  # noqa: E402


def random_spd_robot(rng, n):
    """Random kinematics and random symmetric positive definite 6 x 6 Glist (no rigid-body
    structure), as course code tests dynamics."""
    Slist = np.zeros((6, n))
    for i in range(n):
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        Slist[:3, i], Slist[3:, i] = w, -np.cross(w, rng.normal(size=3))
    Mlist = []
    for _ in range(n + 1):
        T = np.eye(4)
        T[:3, :3] = Rotation.from_rotvec(rng.normal(size=3)).as_matrix()
        T[:3, 3] = rng.normal(size=3)
        Mlist.append(T)
    Glist = []
    for _ in range(n):
        A = rng.normal(size=(6, 6))
        Glist.append(A @ A.T + 0.1 * np.eye(6))
    return np.array(Mlist), np.array(Glist), Slist


@pytest.mark.parametrize("seed", range(100))
def test_drop_in_computes_with_random_spd_inertias_as_the_reference(seed):
    rng = np.random.default_rng(1000 + seed)
    n = int(rng.integers(1, 7))
    Ml, Gl, S = random_spd_robot(rng, n)
    th, dth, ddth = rng.normal(size=(3, n))
    g, Ftip, tau = np.array([0, 0, -9.8]), rng.normal(size=6), rng.normal(size=n)
    close = dict(rtol=1e-9, atol=1e-9)
    with warnings.catch_warnings():
        warnings.simplefilter(
            "error"
        )  # the drop-in does not warn (docs/modern_robotics_differences.md)
        np.testing.assert_allclose(
            mr.InverseDynamics(th, dth, ddth, g, Ftip, Ml, Gl, S),
            ref.InverseDynamics(th, dth, ddth, g, Ftip, Ml, Gl, S),
            **close,
        )
        np.testing.assert_allclose(
            mr.MassMatrix(th, Ml, Gl, S), ref.MassMatrix(th, Ml, Gl, S), **close
        )
        np.testing.assert_allclose(
            mr.VelQuadraticForces(th, dth, Ml, Gl, S),
            ref.VelQuadraticForces(th, dth, Ml, Gl, S),
            **close,
        )
        np.testing.assert_allclose(
            mr.GravityForces(th, g, Ml, Gl, S), ref.GravityForces(th, g, Ml, Gl, S), **close
        )
        np.testing.assert_allclose(
            mr.EndEffectorForces(th, Ftip, Ml, Gl, S),
            ref.EndEffectorForces(th, Ftip, Ml, Gl, S),
            **close,
        )
        np.testing.assert_allclose(
            mr.ForwardDynamics(th, dth, tau, g, Ftip, Ml, Gl, S),
            ref.ForwardDynamics(th, dth, tau, g, Ftip, Ml, Gl, S),
            rtol=1e-7,
            atol=1e-7,
        )
        eint = rng.normal(size=n)
        args = (th, dth, eint, g, Ml, Gl, S, th + 0.1, dth, ddth, 2.0, 0.5, 1.0)
        np.testing.assert_allclose(mr.ComputedTorque(*args), ref.ComputedTorque(*args), **close)
        if seed % 10 == 0:  # the trajectory functions loop over the same entry points
            k = 4
            taumat, Ftipmat = rng.normal(size=(k, n)), np.zeros((k, 6))
            a = mr.ForwardDynamicsTrajectory(th, dth, taumat, g, Ftipmat, Ml, Gl, S, 1e-3, 2)
            b = ref.ForwardDynamicsTrajectory(th, dth, taumat, g, Ftipmat, Ml, Gl, S, 1e-3, 2)
            np.testing.assert_allclose(a[0], b[0], rtol=1e-7, atol=1e-9)
            thd = np.tile(th, (k, 1))
            a = mr.SimulateControl(
                th,
                dth,
                g,
                Ftipmat,
                Ml,
                Gl,
                S,
                thd,
                0 * thd,
                0 * thd,
                g,
                Ml,
                Gl,
                1.0,
                0.1,
                1.0,
                1e-3,
                2,
            )
            b = ref.SimulateControl(
                th,
                dth,
                g,
                Ftipmat,
                Ml,
                Gl,
                S,
                thd,
                0 * thd,
                0 * thd,
                g,
                Ml,
                Gl,
                1.0,
                0.1,
                1.0,
                1e-3,
                2,
            )
            np.testing.assert_allclose(a[0], b[0], rtol=1e-7, atol=1e-9)


def test_idiomatic_api_warns_once_naming_the_links_and_strict_refuses():
    rng = np.random.default_rng(7)
    Ml, Gl, S = random_spd_robot(rng, 3)
    M = Ml[0] @ Ml[1] @ Ml[2] @ Ml[3]
    with pytest.warns(mrkit.PhysicallyImpossibleInertiaWarning) as rec:
        chain = mrkit.OpenChain(M, S, Ml, Gl, link_names=["b", "x", "y", "z"])
    assert len(rec) == 1
    assert all(f"link '{n}'" in str(rec[0].message) for n in "xyz")
    th = rng.normal(size=3)
    np.testing.assert_allclose(chain.mass_matrix(th), ref.MassMatrix(th, Ml, Gl, S), rtol=1e-10)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        chain.mass_matrix(th)  # computing does not warn again
    with pytest.raises(ValueError, match=r"^Glist\[0\] \(link 'x'\)"):
        mrkit.OpenChain(M, S, Ml, Gl, link_names=["b", "x", "y", "z"], strict=True)
    with pytest.raises(ValueError, match="no mass distribution"):
        inertia.validate(inertia.spatial_inertia(1.0) + np.diag([1, 1, 3, 0, 0, 0.0]))


@pytest.mark.parametrize(
    "G, why",
    [
        (np.full((6, 6), np.nan), "NaN|non-finite|finite"),
        (np.eye(6) + 0.1 * np.triu(np.ones((6, 6)), 1), "symmetric"),
        (np.diag([1.0, 1, 1, -1, -1, -1]), "positive mass"),
    ],
)
def test_only_inertias_without_an_answer_raise(G, why):
    S = np.eye(6)[:, [2]]
    with pytest.raises(ValueError, match=why):
        mrkit.OpenChain(np.eye(4), S, [np.eye(4)] * 2, [G])
    with pytest.raises(ValueError, match=why):
        mr.MassMatrix([0.0], [np.eye(4)] * 2, [G], S)


def test_round_off_moments_pass_and_real_violations_warn():
    # iCub r_hip_2: ixx = iyy = -5.42e-20 with m = 0.526 kg is round-off, not a bad model
    G = inertia.spatial_inertia(0.526, [0.0, 0.0, 0.0], np.zeros((3, 3)))
    G[0, 0] = G[1, 1] = -5.42e-20
    inertia.validate(G)
    # romeo_small RShoulderYawLink: 0.006565 > 0.000679 + 0.000662 (triangle inequality)
    G2 = inertia.spatial_inertia(1.0, [0.0, 0.0, 0.1], np.eye(3) * 1e-3)
    G2[:3, :3] += np.diag([0.000679, 0.000662, 0.006565]) - 1e-3 * np.eye(3)
    assert not inertia.is_valid(G2)
    with pytest.warns(mrkit.PhysicallyImpossibleInertiaWarning, match="triangle"):
        mrkit.OpenChain(np.eye(4), np.eye(6)[:, [2]], [np.eye(4)] * 2, [G2])


def test_massless_body_with_rotational_inertia_is_kept():
    # URDF allows it and Pinocchio keeps it: a joint turning it needs torque
    G = np.diag([0.5, 0.5, 0.5, 0.0, 0.0, 0.0])
    inertia.validate(G)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        chain = mrkit.OpenChain(np.eye(4), np.eye(6)[:, [2]], [np.eye(4)] * 2, [G])
    np.testing.assert_allclose(chain.mass_matrix([0.3]), [[0.5]])
    np.testing.assert_allclose(chain.forward_dynamics([0.3], [0.0], [1.0], g=[0, 0, 0]), [2.0])
