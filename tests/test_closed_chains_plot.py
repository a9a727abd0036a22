"""Headless (Agg) tests of the closed-chain drawings: the drawn geometry is the mechanism's."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mrkit import se3
from mrkit.closed_chains import Delta, FourBar, StewartGough, ThreeRPR, ThreeRRR

BASE = [[0, 0], [4, 0], [1, 3.5]]
PLAT = [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]]


def lines(fig):
    out = {}
    for ln in fig.axes[0].lines:
        data = [np.asarray(ln.get_xdata()), np.asarray(ln.get_ydata())]
        if hasattr(ln, "get_data_3d"):
            data = list(ln.get_data_3d())
        out[ln.get_gid()] = np.column_stack(data)
    return out


def test_four_bar_drawing_closes_the_loop():
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    fig = fb.plot(0.8, branch=1)
    g = lines(fig)
    np.testing.assert_allclose(g["coupler"][-1], g["output"][-1], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(np.diff(g["output"], axis=0)), 3.0)
    np.testing.assert_allclose(np.linalg.norm(np.diff(g["coupler"], axis=0)), 3.5)
    plt.close(fig)
    with pytest.raises(ValueError, match="cannot be closed"):
        FourBar(3.0, 3.5, 1.0, 3.0).plot(0.0)


def test_three_rpr_and_stewart_gough_legs_have_the_ik_lengths():
    m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
    q = [0.3, 1.5, 1.2]
    fig = m.plot(q)
    g = lines(fig)
    np.testing.assert_allclose(
        [np.linalg.norm(np.diff(g[f"leg {i}"], axis=0)) for i in range(3)], m.ik(q)
    )
    plt.close(fig)
    sg = StewartGough.symmetric(1.0, 0.6)
    T = se3.exp([0.1, 0.0, 0.2, 0.0, 0.1, 1.0])
    fig = sg.plot(T)
    g = lines(fig)
    np.testing.assert_allclose(
        [np.linalg.norm(np.diff(g[f"leg {i}"], axis=0)) for i in range(6)], sg.ik(T)
    )
    plt.close(fig)
    with pytest.raises(ValueError, match="3D axes"):
        sg.plot(T, ax=plt.figure().add_subplot())
    plt.close("all")


def test_delta_drawing_arm_lengths():
    d = Delta(0.2, 0.05, 0.3, 0.8)
    th = d.ik([0.05, 0.0, -0.6])
    fig = d.plot(th)
    g = lines(fig)
    for i in range(3):
        assert np.linalg.norm(np.diff(g[f"upper arm {i}"], axis=0)) == pytest.approx(0.3)
        assert np.linalg.norm(np.diff(g[f"forearm {i}"], axis=0)) == pytest.approx(0.8)
    plt.close(fig)


def test_three_rrr_drawing_link_lengths():
    m = ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])
    q = [0.2, 1.7, 1.3]
    g = lines(m.plot(q, branches=(1, 0, 1)))
    for i, (l1, l2) in enumerate(zip([1.2, 1.3, 1.1], [1.5, 1.4, 1.6])):
        assert np.linalg.norm(np.diff(g[f"proximal {i}"], axis=0)) == pytest.approx(l1)
        assert np.linalg.norm(np.diff(g[f"distal {i}"], axis=0)) == pytest.approx(l2)
        np.testing.assert_allclose(g[f"proximal {i}"][1], g[f"distal {i}"][0])
    np.testing.assert_allclose(g["proximal 0"][1], m.elbows(m.ik(q, (1, 0, 1)))[0], atol=1e-12)
    plt.close("all")


def test_singularity_curves_and_workspace_are_drawn():
    m = ThreeRPR(BASE, PLAT)
    x, y = np.linspace(-1, 5, 61), np.linspace(-1, 4.5, 56)
    c = m.singularity_curves(0.3, x, y)
    fig = m.plot_singularities(0.3, x, y)
    drawn = [
        np.column_stack(ln.get_data())
        for ln in fig.axes[0].lines
        if ln.get_gid() == "singular actuator"
    ]
    assert len(drawn) == len(c.curves["actuator"]) > 0
    for d, ref in zip(drawn, c.curves["actuator"]):
        np.testing.assert_array_equal(d, ref)
    plt.close(fig)
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    fig = fb.singularity_curves(n=61).plot()
    gids = {ln.get_gid() for ln in fig.axes[0].lines}
    assert gids == {"configuration", "singular actuator", "singular end_effector"}
    assert fig.axes[0].get_xlabel() == "theta2"
    plt.close(fig)
    w = m.workspace(0.3, x, y, leg_range=(1.0, 3.5))
    fig = w.plot()
    ax = fig.axes[0]
    assert any(c.get_gid() == "workspace" for c in ax.collections)
    assert any(ln.get_gid() == "workspace boundary" for ln in ax.lines)
    assert f"{w.area:.3g}" in ax.get_title()
    plt.close(fig)


def frames_of(anim):
    return anim.frame_geometry


def render(anim, tmp_path, name):
    """Save with the Pillow writer (a GIF) and return its frame count."""
    from PIL import Image

    path = tmp_path / f"{name}.gif"
    anim.save(path, writer="pillow", fps=10, dpi=40)
    with Image.open(path) as im:
        return im.n_frames


def test_planar_animations(tmp_path):
    fb = FourBar(4.0, 1.0, 3.5, 3.0)
    th = np.linspace(0, 2 * np.pi, 8, endpoint=False)
    ax = plt.figure().add_subplot()
    anim = fb.animate(th, branch=1, ax=ax)
    f = frames_of(anim)
    assert len(f) == 8
    for t, g in zip(th, f):
        np.testing.assert_allclose(g["coupler"][-1], g["output"][-1], atol=1e-12)
        np.testing.assert_allclose(g["input"][1], [np.cos(t), np.sin(t)], atol=1e-12)
    assert render(anim, tmp_path, "four_bar") == 8
    # After rendering, the lines hold the last frame.
    last = {ln.get_gid(): np.column_stack(ln.get_data()) for ln in ax.lines}
    np.testing.assert_allclose(last["coupler"], f[-1]["coupler"])
    m = ThreeRPR(BASE, PLAT)
    poses = np.column_stack([np.linspace(0, 0.4, 5), np.linspace(1.4, 1.8, 5), np.full(5, 1.2)])
    anim = m.animate(poses)
    for q, g in zip(poses, frames_of(anim)):
        np.testing.assert_allclose(
            [np.linalg.norm(np.diff(g[f"leg {i}"], axis=0)) for i in range(3)], m.ik(q)
        )
    assert len(anim.to_jshtml()) > 1000
    mr = ThreeRRR(BASE, PLAT, proximal=[1.2, 1.3, 1.1], distal=[1.5, 1.4, 1.6])
    anim = mr.animate(poses)
    assert len(frames_of(anim)) == 5 and len(anim.to_jshtml()) > 1000
    with pytest.raises(ValueError, match="cannot be closed"):
        FourBar(3.0, 3.5, 1.0, 3.0).animate([0.0, 0.1])
    with pytest.raises(ValueError, match=r"poses: expected \(frames, 3\)"):
        m.animate(poses[0])
    plt.close("all")


def test_spatial_animations(tmp_path):
    sg = StewartGough.symmetric(1.0, 0.6)
    T = np.array([se3.exp([0.0, 0.0, 0.1 * k, 0.02 * k, 0.0, 1.0]) for k in range(4)])
    ax = plt.figure().add_subplot(projection="3d")
    anim = sg.animate(T, ax=ax)
    for t, g in zip(T, frames_of(anim)):
        np.testing.assert_allclose(
            [np.linalg.norm(np.diff(g[f"leg {i}"], axis=0)) for i in range(6)], sg.ik(t)
        )
    assert render(anim, tmp_path, "stewart_gough") == 4
    last = {ln.get_gid(): np.column_stack(ln.get_data_3d()) for ln in ax.lines}
    np.testing.assert_allclose(last["leg 0"], frames_of(anim)[-1]["leg 0"])
    d = Delta(0.2, 0.05, 0.3, 0.8)
    p = np.column_stack([np.linspace(-0.1, 0.1, 5), np.zeros(5), np.full(5, -0.6)])
    anim = d.animate(d.ik(p))
    for q, g in zip(p, frames_of(anim)):
        np.testing.assert_allclose(g["platform"][:3].mean(axis=0), q, atol=1e-12)
    assert len(anim.to_jshtml()) > 1000
    with pytest.raises(ValueError, match="3D axes"):
        d.animate(d.ik(p), ax=plt.figure().add_subplot())
    plt.close("all")
