"""Potential fields (book section 10.6): the gradient against finite differences, and the
local minimum of a ball on the line to the goal located independently."""

import numpy as np
import pytest
from scipy.optimize import brentq

from mrkit.planning import PotentialField, descend, wavefront


def test_gradient_is_the_derivative_of_the_value():
    f = PotentialField([3, 1, 0.5], [([1, 0.5, 0], 0.5), ([2, 2, 0], 0.3)], 2.0, 0.7, 1.2)
    rng = np.random.default_rng(0)
    q = rng.uniform(-1, 3, (20, 3))
    q = q[np.isfinite(f.value(q))]
    g = f.gradient(q)
    h = 1e-6
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        np.testing.assert_allclose((f.value(q + e) - f.value(q - e)) / (2 * h), g[:, i], atol=1e-5)


def test_descent_stops_at_the_local_minimum_where_the_forces_cancel():
    zeta, eta, d0 = 1.0, 1.0, 1.0
    f = PotentialField([4, 0], [([2, 0], 1.0)], zeta, eta, d0)
    d = f.descend([0, 0], step=0.05, max_step=0.02, tol=1e-8)
    assert d.outcome == "local_minimum"
    # on the axis, x < 1: zeta (x - 4) + eta (1/d - 1/d0) / d^2 = 0 with d = 1 - x
    x_star = brentq(
        lambda x: zeta * (x - 4) + eta * (1 / (1 - x) - 1 / d0) / (1 - x) ** 2, 0.0, 0.999
    )
    assert d.path[-1] == pytest.approx([x_star, 0.0], abs=1e-6)
    assert np.linalg.norm(f.gradient(d.path[-1])) < 1e-7
    # the value decreases along the descent
    assert np.all(np.diff(f.value(d.path)) <= 1e-12)
    assert f.descend([0, 1]).outcome == "goal"


def test_the_wavefront_has_no_local_minimum():
    """The same trap on a grid: the wavefront navigation function leads around the obstacle."""
    occ = np.zeros((41, 41), bool)
    yy, xx = np.mgrid[:41, :41]
    occ[(xx - 20) ** 2 + (yy - 20) ** 2 <= 36] = True
    f = wavefront(occ, (20, 40))
    p = descend(occ, f, (20, 0))
    assert p is not None and p[-1].tolist() == [20, 40]
    with pytest.raises(ValueError, match="start"):
        PotentialField([4, 0], [([2, 0], 1.0)]).descend([2, 0])
