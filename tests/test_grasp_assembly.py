"""Quasistatic planar assemblies (mrkit.grasp.assembly, book section 12.3) against closed forms:
stacks stand iff each sub-stack's centre of mass lies over its support, a block on a slope
stands iff mu >= tan(slope), and a pushed block stands iff it neither slides nor tips."""

from __future__ import annotations

import numpy as np
import pytest

from mrkit.grasp import Assembly, AssemblyContact, Body

UP = [0.0, 1.0]


def stack(offset, mu=0.5, width=1.0):
    """Block 0 on the table, block 1 (same size, mass 2) on it shifted by ``offset``."""
    lo, hi = max(0.0, offset), min(width, offset + width)
    bodies = [Body(1.0, [width / 2, 0.5]), Body(2.0, [offset + width / 2, 1.5])]
    contacts = [
        AssemblyContact(0, None, [0.0, 0.0], UP, mu),
        AssemblyContact(0, None, [width, 0.0], UP, mu),
        AssemblyContact(1, 0, [lo, 1.0], UP, mu),
        AssemblyContact(1, 0, [hi, 1.0], UP, mu),
    ]
    return Assembly(bodies, contacts)


def test_two_block_stack_stands_iff_the_top_com_is_over_the_support():
    rng = np.random.default_rng(0)
    counts = [0, 0]
    for _ in range(150):
        a = rng.uniform(-0.95, 0.95)
        com_top = a + 0.5
        com_all = (1.0 * 0.5 + 2.0 * com_top) / 3.0
        expected = max(0.0, a) <= com_top <= min(1.0, a + 1.0) and 0.0 <= com_all <= 1.0
        if (
            min(
                abs(com_top - max(0.0, a)),
                abs(com_top - min(1.0, a + 1)),
                abs(com_all),
                abs(com_all - 1),
            )
            < 1e-6
        ):
            continue
        s = stack(a)
        m = s.stands()
        assert (m is not None) == expected
        counts[expected] += 1
        if m is not None:
            # the forces balance: total upward force on the table contacts is the total weight
            assert m.forces[:2, 1].sum() == pytest.approx(3 * 9.81)
            assert m.forces[2:, 1].sum() == pytest.approx(2 * 9.81)
            assert np.all(m.forces[:, 1] >= -1e-9)
    assert min(counts) > 20


def test_stack_modes_only_rest_when_it_stands_none_when_it_topples():
    assert [m.mode for m in stack(0.2).consistent_modes()] == ["RRRR"]
    assert stack(0.7).consistent_modes() == ()
    assert stack(0.7).stands() is None


@pytest.mark.parametrize("slope", [0.2, 0.4, 0.6])
def test_block_on_a_slope(slope):
    c, s = np.cos(slope), np.sin(slope)
    n = [-s, c]
    along = np.array([c, s])
    for mu in (np.tan(slope) * 0.9, np.tan(slope) * 1.1):
        a = Assembly(
            [Body(1.0, 0.2 * along + 0.1 * np.array(n))],
            [
                AssemblyContact(0, None, [0.0, 0.0], n, mu),
                AssemblyContact(0, None, 0.4 * along, n, mu),
            ],
        )
        assert (a.stands() is not None) == (mu >= np.tan(slope))
        # sliding down the slope is never quasistatic unless mu = tan exactly
        assert a.mode("SS") is None
    # at mu = tan(slope) exactly, sliding down balances: the friction edge opposes it
    a = Assembly(
        [Body(1.0, 0.2 * along + 0.1 * np.array(n))],
        [
            AssemblyContact(0, None, [0.0, 0.0], n, np.tan(slope)),
            AssemblyContact(0, None, 0.4 * along, n, np.tan(slope)),
        ],
    )
    m = a.mode("SS")
    assert m is not None and m.sliding == (1, 1)  # t = (-n_y, n_x) = -(cos, sin): down the slope
    assert np.allclose(m.twists[0, 0], 0) and np.dot(m.twists[0, 1:], along) < 0


def test_pushed_block_slides_or_tips_against_closed_form():
    """A unit block (mass m, half-width w) pushed horizontally with force F at height h:
    it stays iff F <= mu m g (no sliding) and F h <= m g w (no tipping about the far corner)."""
    rng = np.random.default_rng(1)
    g, w = 9.81, 0.5
    counts = [0, 0]
    for _ in range(120):
        m, mu = rng.uniform(0.5, 2), rng.uniform(0.2, 1.0)
        F, h = rng.uniform(0, 1.5) * mu * m * g, rng.uniform(0.1, 1.5)
        slide, tip = mu * m * g - F, m * g * w - F * h
        if min(abs(slide), abs(tip)) < 1e-6:
            continue
        # the push at (-w, h) along +x: wrench (m_z, f_x, f_y) = (-h F, F, 0)
        a = Assembly(
            [Body(m, [0.0, 0.5])],
            [
                AssemblyContact(0, None, [-w, 0.0], UP, mu),
                AssemblyContact(0, None, [w, 0.0], UP, mu),
            ],
            external={0: [-h * F, F, 0.0]},
        )
        expected = slide > 0 and tip > 0
        assert (a.stands() is not None) == expected
        counts[expected] += 1
        if not expected and tip < 0 < slide:
            # tipping about the far corner (left corner lifts): not quasistatic either, as the
            # moment about the corner is unbalanced
            assert a.mode("BR") is None
    assert min(counts) > 20


def test_assembly_bad_input():
    with pytest.raises(ValueError, match="contacts\\[0\\].normal"):
        Assembly([Body(1.0, [0, 0])], [AssemblyContact(0, None, [0, 0], [0, 0], 0.5)])
    with pytest.raises(ValueError, match="contacts\\[0\\].mu"):
        Assembly([Body(1.0, [0, 0])], [AssemblyContact(0, None, [0, 0], UP, -0.1)])
    with pytest.raises(ValueError, match="contacts\\[0\\]"):
        Assembly([Body(1.0, [0, 0])], [AssemblyContact(2, None, [0, 0], UP, 0.1)])
    with pytest.raises(ValueError, match="bodies\\[0\\].com"):
        Assembly([Body(1.0, [0, 0, 0])], [AssemblyContact(0, None, [0, 0], UP, 0.1)])
    with pytest.raises(ValueError, match="labels"):
        stack(0.1).mode("RRX")
