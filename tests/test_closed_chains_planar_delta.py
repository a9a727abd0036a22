"""Four-bar linkage and Delta robot (book sections 7.1-7.4): closed-form FK/IK round trips,
loop closure of every solution, Jacobians against central differences, statics by virtual
work, singularities of each kind, unreachable input and bad input."""

import numpy as np
import pytest

from mrkit.closed_chains import Delta, FourBar


def wrap(x):
    return np.angle(np.exp(1j * np.asarray(x)))


@pytest.mark.parametrize(
    "lengths, kind",
    [
        ((4.0, 1.0, 3.5, 3.0), "crank-rocker"),
        ((1.0, 3.0, 3.5, 3.0), "double-crank"),
        ((3.0, 3.5, 1.0, 3.0), "double-rocker"),
        ((4.0, 3.5, 3.0, 1.0), "rocker-crank"),
        ((2.0, 1.0, 2.0, 1.0), "change-point"),
        ((3.0, 2.0, 2.5, 2.2), "non-Grashof"),
    ],
)
def test_grashof(lengths, kind):
    fb = FourBar(*lengths)
    assert fb.grashof() == kind
    if kind == "change-point":
        return  # on the boundary: turning passes a branch point
    # Independent check: which links turn fully, by sampling the input (and output) range.
    th = np.linspace(-np.pi, np.pi, 2001)
    input_turns = bool(np.all(fb.fk(th).reachable))
    assert input_turns == (kind in ("crank-rocker", "double-crank"))
    output_turns = bool(np.all(fb.ik(th).reachable))
    assert output_turns == (kind in ("rocker-crank", "double-crank"))


def test_four_bar_fk_both_branches_batched_and_closing():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    th = np.random.default_rng(0).uniform(-np.pi, np.pi, (20, 10))
    s = fb.fk(th)
    assert s.theta_output.shape == (20, 10, 2) and s.reachable.all()
    for b in (0, 1):
        q = np.stack([th, s.theta_coupler[..., b], s.theta_output[..., b]], -1)
        assert np.abs(fb.closure(q)).max() < 1e-12
    # The two branches are mirror images in the line from the crank tip A to O4.
    assert np.abs(wrap(s.theta_output[..., 0] - s.theta_output[..., 1])).min() > 1e-6


def test_four_bar_assembly_count_matches_dense_sampling_on_random_geometries():
    # Independent count: for a fixed input angle, the output angles that close the loop are
    # the zeros of r(th4) = |B(th4) - A| - coupler over the circle; sample 20,000 angles,
    # bisect every sign change and compare with fk_all (count and angles).
    rng = np.random.default_rng(7)
    grid = np.linspace(-np.pi, np.pi, 20_001)
    n_two = n_none = 0
    for _ in range(60):
        g, a, b, c = rng.uniform(0.5, 4.0, 4)
        try:
            fb = FourBar(g, a, b, c)
        except ValueError:
            continue  # links that can never close
        t2 = rng.uniform(-np.pi, np.pi)
        A = a * np.array([np.cos(t2), np.sin(t2)])
        r = lambda t4: np.hypot(g + c * np.cos(t4) - A[0], c * np.sin(t4) - A[1]) - b
        v = r(grid)
        roots = []
        for k in np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:])):
            lo, hi = grid[k], grid[k + 1]
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                lo, hi = (lo, mid) if np.sign(r(lo)) != np.sign(r(mid)) else (mid, hi)
            roots.append(0.5 * (lo + hi))
        sols = fb.fk_all(t2)
        assert len(sols) == len(roots), (g, a, b, c, t2)
        for t4 in roots:
            assert np.abs(wrap(sols[:, 1] - t4)).min() < 1e-9
        for t3, t4 in sols:
            assert np.abs(fb.closure([t2, t3, t4])).max() < 1e-10 * max(g, a, b, c)
        n_two += len(sols) == 2
        n_none += len(sols) == 0
    assert n_two > 10 and n_none > 5  # both cases were exercised


def test_four_bar_constraint_jacobian_against_differences():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    q = np.random.default_rng(8).uniform(-np.pi, np.pi, (5, 3))
    H = fb.constraint_jacobian(q)
    h = 1e-6
    for k in range(3):
        e = np.zeros(3)
        e[k] = h
        np.testing.assert_allclose(
            H[..., k], (fb.closure(q + e) - fb.closure(q - e)) / (2 * h), atol=1e-8
        )


def test_four_bar_ik_round_trip():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    th = np.random.default_rng(1).uniform(-np.pi, np.pi, 300)
    s = fb.fk(th)
    for b in (0, 1):
        back = fb.ik(s.theta_output[:, b])
        assert back.reachable.all()
        err = np.minimum(
            np.abs(wrap(back.theta_input[:, 0] - th)), np.abs(wrap(back.theta_input[:, 1] - th))
        )
        assert err.max() < 1e-10


def test_four_bar_unreachable_is_flagged_not_nan():
    fb = FourBar(3.0, 3.5, 1.0, 3.0)  # double rocker
    lo, hi = fb.input_range()
    th = np.array([0.5 * lo, 0.5 * (lo + hi), -0.5 * (lo + hi), 0.5 * (hi + np.pi)])
    s = fb.fk(th)
    assert s.reachable.tolist() == [False, True, True, False]
    assert np.all(np.isfinite(s.theta_output))
    assert fb.fk_all(0.5 * lo).shape == (0, 2)
    assert fb.fk_all(0.5 * (lo + hi)).shape == (2, 2)
    assert fb.fk_all(lo).shape[0] in (1, 2)  # a branch point
    with pytest.raises(ValueError, match="cannot be closed"):
        fb.jacobian(0.5 * lo)


def test_four_bar_jacobian_and_statics():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    th = np.linspace(-3, 3, 25)
    h = 1e-6
    for b in (0, 1):
        J = fb.jacobian(th, b)
        p, m = fb.fk(th + h), fb.fk(th - h)
        np.testing.assert_allclose(
            wrap(p.theta_coupler[:, b] - m.theta_coupler[:, b]) / (2 * h), J[:, 0], atol=1e-6
        )
        np.testing.assert_allclose(
            wrap(p.theta_output[:, b] - m.theta_output[:, b]) / (2 * h), J[:, 1], atol=1e-6
        )
        tau_out = np.linspace(-2, 2, 25)
        # Virtual work: tau_in th2dot = tau_out th4dot.
        np.testing.assert_allclose(fb.input_torque(th, tau_out, b) * 1.0, tau_out * J[:, 1])


def test_four_bar_singularities_of_each_kind():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    s = fb.fk(1.0)
    assert not fb.singularity([1.0, s.theta_coupler[0], s.theta_output[0]]).any
    # End effector: crank and coupler aligned (|O2 B| = a + b, the rocker at its limit).
    g, a, b, c = 4.0, 1.0, 3.5, 3.0
    t4 = np.arccos(-(g * g + c * c - (a + b) ** 2) / (2 * g * c))
    B = np.array([g + c * np.cos(t4), c * np.sin(t4)])
    t2 = np.arctan2(B[1], B[0])
    s = fb.singularity([t2, t2, t4])
    assert (s.configuration_space, s.actuator, s.end_effector) == (False, False, True)
    # Actuator: at the input limit of a double rocker coupler and output are aligned.
    dr = FourBar(3.0, 3.5, 1.0, 3.0)
    lo, _ = dr.input_range()
    asm = dr.fk(lo)
    s = dr.singularity([lo, asm.theta_coupler[0], asm.theta_output[0]], tol=1e-6)
    assert s.actuator and not s.configuration_space
    asm = dr.fk(lo + 0.05)
    assert not dr.singularity([lo + 0.05, asm.theta_coupler[0], asm.theta_output[0]], 1e-6).any
    # Configuration space: a change-point linkage folded flat on the ground line.
    s = FourBar(2.0, 1.0, 2.0, 1.0).singularity([0.0, 0.0, 0.0])
    assert s.configuration_space


def test_four_bar_bad_input():
    with pytest.raises(ValueError, match="cannot close"):
        FourBar(10.0, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="ground"):
        FourBar(-1.0, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="input"):
        FourBar(1.0, float("nan"), 1.0, 1.0)
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    with pytest.raises(ValueError, match="theta"):
        fb.fk([0.0, np.inf])
    with pytest.raises(ValueError, match="branch"):
        fb.jacobian(0.0, branch=2)


@pytest.fixture(scope="module")
def delta():
    return Delta(base_radius=0.2, platform_radius=0.05, upper_arm=0.3, forearm=0.8)


def workspace_points(rng, n):
    return np.column_stack([rng.uniform(-0.12, 0.12, (n, 2)), rng.uniform(-0.75, -0.55, n)])


def test_delta_round_trip(delta):
    rng = np.random.default_rng(5)
    p = workspace_points(rng, 300)
    for elbow in ("out", "in"):
        th = delta.ik(p, elbow)
        assert th.shape == (300, 3)
        for ti, pi in zip(th, p):
            sols = delta.fk(ti)
            assert sols.shape == (2, 3) and sols[0, 2] < sols[1, 2]
            assert np.abs(sols - pi).max(axis=1).min() < 1e-10
            # Every solution closes the three loops.
            E = delta.elbows(ti)
            e = np.array([[np.cos(a), np.sin(a), 0] for a in 2 * np.pi / 3 * np.arange(3)])
            for s in sols:
                np.testing.assert_allclose(
                    np.linalg.norm(s + 0.05 * e - E, axis=1), 0.8, atol=1e-12
                )
    # The usual (elbow-out) assembly is the lower FK solution.
    th = delta.ik(p, "out")
    np.testing.assert_allclose(np.array([delta.fk(t)[0] for t in th]), p, atol=1e-10)


def test_delta_jacobian_and_statics(delta):
    rng = np.random.default_rng(6)
    for pi in workspace_points(rng, 20):
        th = delta.ik(pi)
        J = delta.jacobian(th)
        h = 1e-6
        for k in range(3):
            e = np.zeros(3)
            e[k] = h
            np.testing.assert_allclose(
                (delta.fk(th + e)[0] - delta.fk(th - e)[0]) / (2 * h), J[:, k], atol=1e-7
            )
        F, w = rng.normal(size=3), rng.normal(size=3)
        assert abs(delta.motor_torques(th, F) @ w - F @ (J @ w)) < 1e-12


def test_delta_unreachable_and_singular(delta):
    far = [[0.0, 0.0, -0.6], [0.0, 0.0, -5.0]]
    assert delta.reachable(far).tolist() == [True, False]
    with pytest.raises(ValueError, match="out of the workspace"):
        delta.ik(far)
    # Arbitrary motor angles: each solution returned closes the loops, none when none can.
    counts = set()
    e = np.array([[np.cos(a), np.sin(a), 0] for a in 2 * np.pi / 3 * np.arange(3)])
    for th in np.random.default_rng(7).uniform(-np.pi, np.pi, (200, 3)):
        sols = delta.fk(th)
        counts.add(len(sols))
        for s in sols:
            np.testing.assert_allclose(
                np.linalg.norm(s + 0.05 * e - delta.elbows(th), axis=1), 0.8, atol=1e-12
            )
    assert counts == {0, 2}
    # Arms folded back along the forearms (cos th = (R - r)/(L_b - L_a)): end-effector singular.
    th0 = -np.arccos(0.15 / 0.5)
    p = [0.0, 0.0, 0.15 * np.tan(th0)]
    s = delta.singularity(np.full(3, th0), p)
    assert (s.configuration_space, s.actuator, s.end_effector) == (False, False, True)
    p2 = [0.0, 0.0, 0.15 * np.tan(th0) - 0.05]
    assert not delta.singularity(delta.ik(p2), p2).any
    with pytest.raises(ValueError, match="elbow"):
        delta.ik([0, 0, -0.6], elbow="up")
    with pytest.raises(ValueError, match="forearm"):
        Delta(0.2, 0.05, 0.3, 0.0)
