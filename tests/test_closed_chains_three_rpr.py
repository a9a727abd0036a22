"""3xRPR platform (book section 7.1.1): every real assembly mode against an independent count
(dense sampling of a leg-closure residual plus bisection), a geometry with all six real modes,
round trips, Jacobians against central differences, statics by virtual work, singularities and
bad input."""

import numpy as np
import pytest

from mrkit.closed_chains import ThreeRPR

# Found by random search over geometries and leg lengths (about 1 draw in 100 gives six
# real assembly modes); the independent count below confirms the six.
SIX_BASE = [[-0.56, 2.46], [-2.74, 1.94], [-0.51, 1.98]]
SIX_PLATFORM = [[-1.96, -0.54], [-1.69, 0.61], [-0.90, 0.81]]
SIX_LENGTHS = [1.30, 2.25, 0.78]


def _rot(phi):
    c, s = np.cos(phi), np.sin(phi)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def independent_modes(base, platform, lengths, n=20000):
    """Platform angles of the assembly modes by sampling, without the eliminant.

    For each phi, p lies on the circles |p + c_i(phi)| = L_i of legs 1 and 2 (two
    intersections, branch +/-); the third leg's residual e(phi) = |p + c_3| - L_3 is followed
    along the closed curve formed by the two branches over each interval where the circles
    meet (the branches join at the interval's ends) and its sign changes are refined by
    bisection. Returns (angle, accuracy) per root: 1e-9 after bisection, the grid step for a
    root next to a branch junction."""
    a, b, L = (np.asarray(x, float) for x in (base, platform, lengths))

    def branches(phi):
        R = _rot(phi)
        c = np.einsum("...ij,kj->...ki", R, b) - a  # (..., 3, 2)
        c1, c2 = -c[..., 0, :], -c[..., 1, :]
        e = c2 - c1
        d = np.linalg.norm(e, axis=-1)
        x = (L[0] ** 2 - L[1] ** 2 + d**2) / (2 * d)
        h2 = L[0] ** 2 - x**2
        ok = h2 >= 0
        h = np.sqrt(np.where(ok, h2, 0.0))
        u = e / d[..., None]
        perp = np.stack([-u[..., 1], u[..., 0]], -1)
        out = []
        for s in (1.0, -1.0):
            p = c1 + u * x[..., None] + s * perp * h[..., None]
            out.append(np.linalg.norm(p + c[..., 2, :], axis=-1) - L[2])
        return ok, out[0], out[1]

    step = 2 * np.pi / n
    phi = -np.pi + step * np.arange(n)
    ok, ep, em = branches(phi)
    roots = []

    def refine(lo, hi, s):
        """Bisection of branch s on [lo, hi] (both ends defined, opposite signs)."""
        v_lo = branches(np.array(lo))[1 if s > 0 else 2]
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            okm, p, m = branches(np.array(mid))
            if not okm:
                return (mid, step)
            v = p if s > 0 else m
            if np.sign(v) == np.sign(v_lo):
                lo, v_lo = mid, v
            else:
                hi = mid
        return (0.5 * (lo + hi), 1e-9)

    if ok.all():
        for s, e in ((1, ep), (-1, em)):
            for k in np.nonzero(np.sign(e) != np.sign(np.roll(e, -1)))[0]:
                hi = phi[k] + 2 * np.pi / n
                roots.append(refine(phi[k], hi, s))
        return roots
    # Runs of defined samples, cyclically: start after each False.
    idx = np.roll(np.arange(n), -int(np.argmin(ok)))  # begin at an undefined sample
    okr = ok[idx]
    k = 0
    while k < n:
        if not okr[k]:
            k += 1
            continue
        j = k
        while j < n and okr[j]:
            j += 1
        run = idx[k:j]
        cyc = np.concatenate([ep[run], em[run][::-1]])
        where = np.concatenate([run, run[::-1]])
        sgn = np.sign(cyc)
        for m in np.nonzero(sgn != np.roll(sgn, -1))[0]:
            i0, i1 = where[m], where[(m + 1) % len(where)]
            if m < len(run) - 1:  # along branch +
                roots.append(refine(phi[i0], phi[i0] + 2 * np.pi / n, 1))
            elif len(run) <= m < 2 * len(run) - 1:  # along branch -
                roots.append(refine(phi[i1], phi[i1] + 2 * np.pi / n, -1))
            else:  # across a junction
                roots.append((phi[i0], 2 * step))
        k = j
    return roots


def _match(modes, roots):
    for r, acc in roots:
        d = np.abs(np.angle(np.exp(1j * (modes[:, 0] - r))))
        assert d.min() < max(acc, 1e-7), (r, acc, modes[:, 0])


def test_six_real_assembly_modes():
    m = ThreeRPR(SIX_BASE, SIX_PLATFORM)
    modes = m.fk_all(SIX_LENGTHS)
    assert modes.shape == (6, 3)
    assert np.abs(m.ik(modes) - SIX_LENGTHS).max() < 1e-10
    roots = independent_modes(SIX_BASE, SIX_PLATFORM, SIX_LENGTHS)
    assert len(roots) == 6
    _match(modes, roots)
    # The six are distinct poses.
    d = np.abs(modes[:, None, :] - modes[None, :, :]).sum(-1) + np.eye(6)
    assert d.min() > 1e-3


@pytest.mark.parametrize("seed", range(8))
def test_mode_count_matches_independent_count_on_random_geometries(seed):
    rng = np.random.default_rng(100 + seed)
    for _ in range(6):
        base = rng.uniform(-3, 3, (3, 2))
        plat = rng.uniform(-1.5, 1.5, (3, 2))
        m = ThreeRPR(base, plat)
        pose = np.array([rng.uniform(-np.pi, np.pi), *rng.uniform(-2, 2, 2)])
        for lengths in (m.ik(pose), rng.uniform(0.5, 5, 3)):
            modes = m.fk_all(lengths)
            roots = independent_modes(base, plat, lengths)
            assert len(modes) == len(roots), (base, plat, lengths, modes, roots)
            _match(modes, roots)
            if len(modes):
                assert np.abs(m.ik(modes) - lengths).max() < 1e-10


def test_round_trip_batched_ik_and_fk():
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
    rng = np.random.default_rng(1)
    poses = np.column_stack([rng.uniform(-np.pi, np.pi, 200), rng.uniform(0, 3, (200, 2))])
    L = m.ik(poses)
    assert L.shape == (200, 3)
    for q, l in zip(poses, L):
        modes = m.fk_all(l)
        err = np.abs(modes - q)
        err[:, 0] = np.abs(np.angle(np.exp(1j * (modes[:, 0] - q[0]))))
        assert err.max(axis=1).min() < 1e-10


def test_jacobian_against_central_differences_of_fk_and_statics():
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
    q = np.array([0.3, 1.5, 1.2])
    L = m.ik(q)
    J = m.jacobian(q)
    h = 1e-6

    def fk_near(lengths):
        modes = m.fk_all(lengths)
        return modes[np.argmin(np.abs(modes - q).sum(1))]

    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        np.testing.assert_allclose((fk_near(L + e) - fk_near(L - e)) / (2 * h), J[:, k], atol=1e-7)
    np.testing.assert_allclose(J @ m.inverse_jacobian(q), np.eye(3), atol=1e-12)
    rng = np.random.default_rng(2)
    tau, ldot = rng.normal(size=3), rng.normal(size=3)
    F = m.wrench(q, tau)
    assert abs(tau @ ldot - F @ (J @ ldot)) < 1e-12  # tau . ldot = F . qdot
    np.testing.assert_allclose(m.leg_forces(q, F), tau, atol=1e-12)


def test_singularities():
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
    assert not m.singularity([0.2, 1.5, 1.2]).any
    # Leg lines concurrent: a zero of det J^-1 along phi at fixed (x, y), by bisection.
    f = lambda phi: np.linalg.det(m.inverse_jacobian([phi, 1.5, 1.2]))
    grid = np.linspace(-3.1, 3.1, 401)
    k = np.nonzero(np.sign([f(g) for g in grid[:-1]]) != np.sign([f(g) for g in grid[1:]]))[0][0]
    lo, hi = grid[k], grid[k + 1]
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (lo, mid) if np.sign(f(lo)) != np.sign(f(mid)) else (mid, hi)
    s = m.singularity([lo, 1.5, 1.2])
    assert s.actuator and not s.configuration_space and not s.end_effector
    with pytest.raises(ValueError, match="actuator singularity"):
        m.jacobian([lo, 1.5, 1.2])
    # A zero-length leg.
    s = m.singularity([0.0, 0.5, 0.3])
    assert s.configuration_space
    batch = m.singularity(np.array([[0.2, 1.5, 1.2], [lo, 1.5, 1.2]]))
    assert batch.actuator.tolist() == [False, True]


def test_bad_input():
    good = [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]]
    with pytest.raises(ValueError, match="base_points"):
        ThreeRPR([[0, 0], [0, 0], [1, 3.5]], good)
    with pytest.raises(ValueError, match="platform_points"):
        ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[0, 0], [0, 0], [1, 1]])
    with pytest.raises(ValueError, match="base_points"):
        ThreeRPR([[0, 0], [4, 0]], good)
    with pytest.raises(ValueError, match="NaN"):
        ThreeRPR([[0, np.nan], [4, 0], [1, 3.5]], good)
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], good)
    with pytest.raises(ValueError, match="lengths"):
        m.fk_all([1.0, -1.0, 1.0])
    with pytest.raises(ValueError, match="lengths"):
        m.fk_all([1.0, np.inf, 1.0])
    assert m.fk_all([0.01, 0.01, 0.01]).shape == (0, 3)
    assert m.fk_all([100.0, 0.1, 0.1]).shape == (0, 3)
