"""Headless (Agg) tests of the closed-chain drawings: the drawn geometry is the mechanism's."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pytest

from mrkit import se3
from mrkit.closed_chains import Delta, FourBar, StewartGough, ThreeRPR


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
