"""Hostile input for the closed chains: extreme scales give the scaled answers (or a clear
ValueError), never NaN, a hang or a panic."""

import numpy as np
import pytest

from mrkit.closed_chains import Delta, FourBar, LoopChain, StewartGough, ThreeRPR

BASE = np.array([[0, 0], [4, 0], [1, 3.5]], float)
PLAT = np.array([[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]], float)


@pytest.mark.parametrize("k", [1e-150, 1e-6, 1e6, 1e150])
def test_scaled_mechanisms_give_scaled_answers(k):
    m, mk = ThreeRPR(BASE, PLAT), ThreeRPR(BASE * k, PLAT * k)
    q = np.array([-1.2, 1.5, 1.2])
    L = m.ik(q)
    a, b = m.fk_all(L), mk.fk_all(L * k)
    assert a.shape == b.shape and len(a) >= 2
    np.testing.assert_allclose(b[:, 0], a[:, 0], atol=1e-9)
    np.testing.assert_allclose(b[:, 1:] / k, a[:, 1:], atol=1e-9)
    fb, fbk = FourBar(4.0, 1.0, 3.5, 3.0), FourBar(4.0 * k, 1.0 * k, 3.5 * k, 3.0 * k)
    np.testing.assert_allclose(fbk.fk(0.7).theta_output, fb.fk(0.7).theta_output, atol=1e-12)
    np.testing.assert_allclose(fbk.input_range(), fb.input_range(), atol=1e-12)
    d, dk = Delta(0.2, 0.05, 0.3, 0.8), Delta(0.2 * k, 0.05 * k, 0.3 * k, 0.8 * k)
    th = d.ik([0.05, 0.0, -0.6])
    np.testing.assert_allclose(dk.fk(th) / k, d.fk(th), atol=1e-10)


def test_overflowing_configurations_raise():
    sg = StewartGough.symmetric(1.0, 0.6)
    T = np.eye(4)
    T[0, 3] = 1e300
    with pytest.raises(ValueError, match="T: the configuration is too large"):
        sg.singularity(T)
    with pytest.raises(ValueError, match="T"):
        sg.jacobian(T)
    m = ThreeRPR(BASE, PLAT)
    with pytest.raises(ValueError, match="lengths"):
        m.fk_all([1e200, 1e200, 1e200])  # far beyond the mechanism: undetermined


def test_unreachable_and_empty_batches():
    sg = StewartGough.symmetric(1.0, 0.6)
    assert sg.ik(np.zeros((0, 4, 4))).shape == (0, 6)
    r = sg.fk(np.full(6, 1e-300))
    assert not r.converged and np.all(np.isfinite(r.T))
    assert FourBar(4.0, 1.0, 3.5, 3.0).fk(np.zeros((0,))).theta_output.shape == (0, 2)
    assert ThreeRPR(BASE, PLAT).fk_all([1e-300] * 3).shape == (0, 3)
    lc = LoopChain([[0, 0, 1, 0, 0, 0], [0, 0, 1, 1, 0, 0]], [[0, 1]], [0])
    r = lc.solve_passive([1e300, 0.0])
    assert np.all(np.isfinite(r.theta))


def test_curves_workspaces_and_animations_reject_bad_arguments():
    import re

    m = ThreeRPR(BASE, PLAT)
    g = np.linspace(0, 1, 5)
    for call, msg in [
        (lambda: m.singularity_curves(np.nan, g, g), "phi: expected a finite value"),
        (lambda: m.singularity_curves("a", g, g), "phi: expected a real number"),
        (lambda: m.singularity_curves(0.0, [[0, 1]], g), "x: expected a 1-D grid"),
        (lambda: m.singularity_curves(0.0, g, [0.0, np.inf]), "y: grid values must be finite"),
        (lambda: m.workspace(0.0, g, g, leg_range=(-1.0, 2.0)), "leg_range"),
        (lambda: Delta(0.2, 0.05, 0.3, 0.8).workspace(np.inf, g, g), "z: expected a finite"),
        (lambda: Delta(0.2, 0.05, 0.3, 0.8).workspace(-0.6, g, g, elbow="up"), "elbow"),
        (lambda: FourBar(4.0, 1.0, 3.5, 3.0).singularity_curves(n=2), "n: expected an int"),
    ]:
        with pytest.raises(ValueError, match=re.escape(msg)):
            call()
