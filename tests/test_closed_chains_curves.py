"""Singularity curves (book section 7.4) and reachable workspaces of the closed chains, checked
against independent computations: every point of a traced curve has a vanishing determinant
relative to its scale and a rank drop of the Jacobian by SVD; configurations constructed to be
singular (a stretched leg, concurrent distal links, a folded four-bar) lie on the curves; the
workspace masks equal the reach conditions written out geometrically."""

import itertools

import numpy as np
import pytest

from mrkit.closed_chains import Delta, FourBar, ThreeRPR, ThreeRRR, zero_set

BASE = np.array([[0, 0], [4, 0], [1, 3.5]], float)
PLAT = np.array([[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]], float)


def rot(phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s], [s, c]])


def distance_to_curves(p, lines):
    """Distance from the point p to the nearest segment of the polylines."""
    best = np.inf
    for ln in lines:
        a, b = ln[:-1], ln[1:]
        ab = b - a
        t = np.clip(
            np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300),
            0,
            1,
        )
        best = min(best, np.linalg.norm(a + t[:, None] * ab - p, axis=1).min())
    return best


def on_curve(p, lines, cell):
    """p is on the polylines to within the sag of a chord between polished vertices (the
    vertices themselves are on the curve to rounding; the sag is h^2 kappa / 8 for vertex
    spacing h and curvature kappa, under 1% of a cell here)."""
    return distance_to_curves(p, lines) < 1e-2 * cell


def relative_sigma_min(M):
    s = np.linalg.svd(M, compute_uv=False)
    return s[..., -1] / s[..., 0]


def test_zero_set_polishes_onto_the_curve_and_splits_at_undefined_regions():
    g = np.linspace(-2, 2, 31)
    f = lambda x, y: x**2 + y**2 - 1
    (raw,) = zero_set(f, g, g, polish=False)
    (pol,) = zero_set(f, g, g)
    err = lambda c: np.abs(np.hypot(c[:, 0], c[:, 1]) - 1).max()
    assert err(pol) < 1e-9 < 1e-4 < err(raw)
    # Undefined (NaN) on the left half: only the right half-circle is returned.
    half = zero_set(lambda x, y: np.where(x > 0, f(x, y), np.nan), g, g)
    pts = np.vstack(half)
    assert pts[:, 0].min() > 0 and err(pts) < 1e-9
    assert zero_set(lambda x, y: x**2 + y**2 + 1, g, g) == []
    with pytest.raises(ValueError, match="x: grid values must be strictly increasing"):
        zero_set(f, g[::-1], g)


def test_three_rpr_curve_points_are_actuator_singular():
    m = ThreeRPR(BASE, PLAT)
    x, y = np.linspace(-1, 5, 121), np.linspace(-1, 4.5, 111)
    c = m.singularity_curves(0.3, x, y)
    q = c.points("actuator")
    assert len(q) > 50
    poses = np.column_stack([np.full(len(q), 0.3), q])
    Ji = m.inverse_jacobian(poses)
    scale = np.nanmax(np.abs(c.values["actuator"]))
    assert np.abs(np.linalg.det(Ji)).max() < 1e-9 * scale
    assert relative_sigma_min(Ji).max() < 1e-8
    assert m.singularity(poses).actuator.all()
    # Half a grid cell ... a few cells off the curve the leg lines are independent again.
    off = m.singularity(poses + [0, 0.15, 0.15], tol=1e-6)
    assert not off.actuator.any() or off.actuator.mean() < 0.05


@pytest.fixture(scope="module")
def rrr():
    return ThreeRRR(BASE, PLAT, proximal=[1.5, 1.5, 1.5], distal=[1.6, 1.6, 1.6])


def test_three_rrr_actuator_curve_has_rank_drop(rrr):
    x = y = np.linspace(-1, 5, 91)
    c = rrr.singularity_curves(0.2, x, y, branches=(0, 0, 0))
    q = c.points("actuator")
    assert len(q) > 20
    poses = np.column_stack([np.full(len(q), 0.2), q])
    th = rrr.ik(poses)
    A, B = rrr.closure_jacobians(poses, th)
    scale = np.nanmax(np.abs(c.values["actuator"]))
    assert np.abs(np.linalg.det(A)).max() < 1e-9 * scale
    assert relative_sigma_min(A).max() < 1e-8
    assert rrr.singularity(poses, th).actuator.all()


def test_three_rrr_end_effector_curve_is_a_stretched_or_folded_leg(rrr):
    x = y = np.linspace(-1, 5, 91)
    c = rrr.singularity_curves(0.2, x, y)
    q = c.points("end_effector")
    assert len(q) > 50
    l1, l2 = 1.5, 1.6
    P = q[:, None, :] + (PLAT @ rot(0.2).T)[None]
    r = np.linalg.norm(P - BASE[None], axis=-1)  # (M, 3)
    res = np.minimum(np.abs(r - (l1 + l2)), np.abs(r - abs(l1 - l2)))
    leg = res.argmin(axis=1)
    assert res.min(axis=1).max() < 1e-9
    # At each point, the leg's elbow on the line base -> pivot (stretched: +u; folded with
    # l1 < l2: -u) gives B_ii = 0 and a rank drop of B.
    for k in range(0, len(q), 7):
        i = leg[k]
        u = (P[k, i] - BASE[i]) / r[k, i]
        s = 1.0 if abs(r[k, i] - (l1 + l2)) < 1e-6 else -1.0
        th = np.zeros(3)
        th[i] = np.arctan2(s * u[1], s * u[0])
        _, B = rrr.closure_jacobians(np.r_[0.2, q[k]], th)
        assert abs(B[i, i]) < 1e-8 * l1 * l2
        assert relative_sigma_min(B) < 1e-8
    # Every point is also reachable by the two other legs.
    other = np.ones_like(r, bool)
    other[np.arange(len(q)), leg] = False
    ok = (r >= abs(l1 - l2) - 1e-9) & (r <= l1 + l2 + 1e-9)
    assert np.all(ok[other])


def test_three_rrr_known_singular_configurations_lie_on_the_curves():
    phi, p = 0.2, np.array([1.8, 1.3])
    l2 = np.array([1.6, 1.5, 1.7])
    Pi = p + PLAT @ rot(phi).T
    Q = np.array([1.6, 1.9])  # the distal links' lines all pass through Q: actuator singular
    E = Pi + l2[:, None] * (Pi - Q) / np.linalg.norm(Pi - Q, axis=1)[:, None]
    l1 = np.linalg.norm(E - BASE, axis=1)
    m = ThreeRRR(BASE, PLAT, proximal=l1, distal=l2)
    pose = np.r_[phi, p]
    br = next(
        b
        for b in itertools.product((0, 1), repeat=3)
        if np.allclose(m.elbows(m.ik(pose, b)), E, atol=1e-9)
    )
    assert m.singularity(pose, m.ik(pose, br)).actuator
    g = np.linspace(0.0, 3.5, 71)
    c = m.singularity_curves(phi, g, g, branches=br)
    assert on_curve(p, c.curves["actuator"], g[1] - g[0])
    # Stretched leg 0 (links aligned): the pivot at l1 + l2 from its base point.
    for alpha in np.linspace(0, 2 * np.pi, 73):
        P0 = BASE[0] + (l1[0] + l2[0]) * np.array([np.cos(alpha), np.sin(alpha)])
        p0 = P0 - rot(phi) @ PLAT[0]
        r = np.linalg.norm(p0 + PLAT @ rot(phi).T - BASE, axis=1)
        if np.all((r[1:] > np.abs(l1 - l2)[1:] + 0.05) & (r[1:] < (l1 + l2)[1:] - 0.05)):
            break  # legs 1 and 2 reach comfortably
    else:
        raise AssertionError("no pose with leg 0 stretched and the other legs reaching")
    g = np.linspace(-1.0, 5.0, 91)
    c = m.singularity_curves(phi, g, g, branches=br)
    assert on_curve(p0, c.curves["end_effector"], g[1] - g[0])


def test_four_bar_curves_hold_the_closed_form_singular_configurations():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)  # crank-rocker: the rocker has limits, the crank none
    g, a, b, c_ = fb.lengths
    s = fb.singularity_curves(n=121)
    for kind in ("configuration", "actuator", "end_effector"):
        q = s.points(kind)
        assert len(q) > 20
        f = fb.torus_function(kind)
        assert np.abs(f(q[:, 0], q[:, 1])).max() < 1e-9 * np.nanmax(np.abs(s.values[kind]))
    # Rank drop by SVD of the passive (theta3, theta4) or (theta2, theta3) columns of H, theta3
    # being the direction from the crank tip to the output tip.
    for kind, cols in (("actuator", [1, 2]), ("end_effector", [0, 1])):
        q = s.points(kind)[::5]
        A = a * np.column_stack([np.cos(q[:, 0]), np.sin(q[:, 0])])
        B = np.array([g, 0]) + c_ * np.column_stack([np.cos(q[:, 1]), np.sin(q[:, 1])])
        t3 = np.arctan2(*(B - A).T[::-1])
        H = fb.constraint_jacobian(np.column_stack([q[:, 0], t3, q[:, 1]]))
        assert relative_sigma_min(H[..., cols]).max() < 1e-8
    # The rocker's limits: crank and coupler aligned, |O2 B| = b + a (stretched) or b - a
    # (folded); closed form for theta4, theta2 = direction of B.
    for reach in (b + a, b - a):
        for sign in (1, -1):
            t4 = sign * np.arccos((reach**2 - g**2 - c_**2) / (2 * g * c_))
            Bp = np.array([g + c_ * np.cos(t4), c_ * np.sin(t4)])
            t2 = np.arctan2(Bp[1], Bp[0]) + (0 if reach == b + a else np.pi)
            t2 = np.angle(np.exp(1j * t2))
            pt = np.array([t2, t4])
            assert on_curve(pt, s.curves["end_effector"], s.x[1] - s.x[0])
            assert on_curve(pt, s.curves["configuration"], s.x[1] - s.x[0])
            t3 = np.arctan2(*(Bp - a * np.array([np.cos(t2), np.sin(t2)]))[::-1])
            assert fb.singularity([t2, t3, t4]).end_effector
            if reach == b + a and sign == 1:  # the gap is chord sag: it shrinks as h^2
                fine = fb.singularity_curves(n=361)
                d0 = distance_to_curves(pt, s.curves["configuration"])
                assert distance_to_curves(pt, fine.curves["configuration"]) < d0 / 4
    # The crank turns fully: the actuator curve never meets the configuration curve.
    q = s.points("actuator")
    assert np.abs(fb.torus_function("configuration")(q[:, 0], q[:, 1])).min() > 0.1


def test_four_bar_input_limit_is_on_the_actuator_curve():
    fb = FourBar(4.0, 3.0, 2.0, 2.5)  # non-Grashof: the input stops where coupler and output align
    assert fb.grashof() == "non-Grashof"
    g, a, b, c_ = fb.lengths
    t2 = np.arccos((a**2 + g**2 - (b + c_) ** 2) / (2 * a * g))
    A = a * np.array([np.cos(t2), np.sin(t2)])
    Bp = A + b * (np.array([g, 0]) - A) / np.linalg.norm(np.array([g, 0]) - A)
    t4 = np.arctan2(Bp[1], Bp[0] - g)
    t3 = np.arctan2(*(Bp - A)[::-1])
    assert fb.singularity([t2, t3, t4]).actuator
    assert t2 == pytest.approx(max(np.abs(fb.input_range())), abs=1e-9) or t2 == pytest.approx(
        min(np.abs(fb.input_range())), abs=1e-9
    )
    s = fb.singularity_curves(n=241)  # the loop turns back here: high curvature
    assert on_curve(np.array([t2, t4]), s.curves["actuator"], s.x[1] - s.x[0])
    assert on_curve(np.array([t2, t4]), s.curves["configuration"], s.x[1] - s.x[0])


def test_three_rrr_workspace_is_the_intersection_of_annuli(rrr):
    g = np.linspace(-1, 5, 121)
    w = rrr.workspace(0.2, g, g)
    X, Y = np.meshgrid(g, g)
    P = np.stack([X, Y], -1)[..., None, :] + (PLAT @ rot(0.2).T)
    r = np.linalg.norm(P - BASE, axis=-1)
    ref = np.all((r >= 0.1) & (r <= 3.1), axis=-1)
    # Samples within rounding of a circle may go either way.
    edge = np.any((np.abs(r - 0.1) < 1e-12) | (np.abs(r - 3.1) < 1e-12), axis=-1)
    assert np.array_equal(w.reachable[~edge], ref[~edge]) and ref.sum() > 100
    fine = np.linspace(-1, 5, 481)
    assert rrr.workspace(0.2, fine, fine).area == pytest.approx(w.area, rel=0.03)
    assert all(len(b) >= 2 for b in w.boundary())


def test_three_rpr_workspace_with_leg_limits():
    m = ThreeRPR(BASE, PLAT)
    g = np.linspace(-1, 5, 61)
    w = m.workspace(0.4, g, g, leg_range=(1.0, 3.5))
    X, Y = np.meshgrid(g, g)
    P = np.stack([X, Y], -1)[..., None, :] + (PLAT @ rot(0.4).T)
    r = np.linalg.norm(P - BASE, axis=-1)
    assert np.array_equal(w.reachable, np.all((r >= 1.0) & (r <= 3.5), axis=-1))
    with pytest.raises(ValueError, match="leg_range"):
        m.workspace(0.4, g, g, leg_range=(2.0, 1.0))


def test_delta_workspace_slice_matches_the_arm_reach_and_round_trips():
    d = Delta(0.2, 0.05, 0.3, 0.8)
    R, r, La, Lb = d.dimensions
    g = np.linspace(-0.9, 0.9, 91)
    z = -0.6
    w = d.workspace(z, g, g)
    X, Y = np.meshgrid(g, g)
    p = np.stack([X, Y, np.full_like(X, z)], -1)
    ok = np.ones(X.shape, bool)
    for i in range(3):
        a = 2 * np.pi * i / 3
        e, t = np.array([np.cos(a), np.sin(a), 0]), np.array([-np.sin(a), np.cos(a), 0])
        q = p + r * e - R * e  # the forearm's platform end relative to the motor axis
        rho, w_t, h = q @ e, q @ t, q[..., 2]
        # Distances from q to the circle of elbows (radius La in the (e, z) plane).
        near = np.hypot(np.hypot(rho, h) - La, w_t)
        far = np.hypot(np.hypot(rho, h) + La, w_t)
        ok &= (near <= Lb) & (Lb <= far)
    assert np.array_equal(w.reachable, ok) and 0 < ok.sum() < ok.size
    pts = p[w.reachable]
    modes = d.fk_modes(d.ik(pts))
    assert np.all(modes.count >= 1)
    # The working (lower) assembly returns the position (the upper one for points above the
    # plane of the sphere centres).
    err = np.abs(modes.poses - pts[:, None, :]).max(axis=-1)
    assert np.where(modes.valid, err, np.inf).min(axis=1).max() < 1e-10
    lim = d.workspace(z, g, g, theta_range=(-0.5, 1.2))
    th = d.ik(pts)
    inside = np.all((th >= -0.5) & (th <= 1.2), axis=-1)
    assert np.array_equal(lim.reachable[w.reachable], inside) and 0 < inside.sum() < len(inside)
