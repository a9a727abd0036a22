"""Headless (Agg) tests of the stick-and-cylinder drawings and animations (mrkit.plot)."""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.image as mpimg
import matplotlib.pyplot as plt
import modern_robotics as ref
import numpy as np
import pytest
from PIL import Image

import mrkit
from kinematics_robots import iiwa, ur5
from mrkit.plot import animate, chain_geometry, draw_chain


def sawyer() -> mrkit.OpenChain:
    """The Sawyer of practice exercise 4.3 (mm), axes and points as in test_exercises_ch4_6."""
    M = np.array([[0, 0, 1, 1003.9], [1, 0, 0, 160.3], [0, 1, 0, 317.0], [0, 0, 0, 1]])
    x, y, z = np.eye(3)
    h = 317.0
    pts = [
        [0, 0, 0],
        [83.87, 0, h],
        [0, 192.5, h],
        [483.87, 0, h],
        [0, 24, h],
        [883.87, 0, h],
        [0, 160.3, h],
    ]
    return mrkit.OpenChain.from_axes(M, [z, y, x, -y, x, y, x], pts)


def rpr() -> mrkit.OpenChain:
    """A spatial RPRP chain with a prismatic joint along a tilted direction."""
    M = np.eye(4)
    M[:3, 3] = [1.0, 0.2, 0.5]
    axes = [[0, 0, 1], np.array([1, 0, 1]) / np.sqrt(2), [0, 1, 0], [1, 0, 0]]
    pts = [[0, 0, 0], [0, 0, 0], [0.6, 0, 0.5], [0, 0, 0]]
    return mrkit.OpenChain.from_axes(M, axes, pts, "RPRP")


ROBOTS = {"sawyer": sawyer, "ur5": ur5, "iiwa": iiwa, "rprp": rpr}


def lines(fig, prefix: str) -> dict[str, np.ndarray]:
    """The 3D data of the figure's lines whose gid starts with ``prefix``: gid -> (k, 3)."""
    out = {}
    for ln in fig.axes[0].lines:
        gid = ln.get_gid() or ""
        if gid.startswith(prefix):
            out[gid] = np.array(ln.get_data_3d()).T
    return out


def link_polyline(fig) -> np.ndarray:
    segs = lines(fig, "link ")
    pts = [segs[f"link {k}"] for k in range(len(segs))]
    for a, b in itertools.pairwise(pts):
        np.testing.assert_allclose(a[1], b[0])  # consecutive sticks join
    return np.vstack([pts[0][:1]] + [p[1:] for p in pts])


def poe_prefixes(chain: mrkit.OpenChain, theta: np.ndarray) -> list[np.ndarray]:
    """E_k = e^[S1 th1] ... e^[Sk thk], k = 0..n, by the reference library (an independent oracle)."""
    S = chain.Slist
    E = [np.eye(4)]
    for i in range(chain.dof):
        E.append(E[-1] @ ref.MatrixExp6(ref.VecTose3(S[:, i] * theta[i])))
    return E


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def test_sawyer_home_placement_by_hand():
    # Exercise 4.3(a): each joint at the point of its axis closest to the previous joint;
    # joint 1 (whose axis passes through {s}'s origin) halfway up to joint 2's height.
    g = chain_geometry(sawyer())
    h = 317.0
    expect = [
        [0, 0, h / 2],
        [83.87, 0, h],
        [83.87, 192.5, h],
        [483.87, 192.5, h],
        [483.87, 24, h],
        [883.87, 24, h],
        [883.87, 160.3, h],
    ]
    np.testing.assert_allclose(g.joint_points, expect, atol=1e-9)
    x, y, z = np.eye(3)
    np.testing.assert_allclose(g.joint_axes, [z, y, x, -y, x, y, x], atol=1e-12)
    np.testing.assert_allclose(g.link_points[[0, -1]], [[0, 0, 0], [1003.9, 160.3, h]], atol=1e-9)
    assert g.joint_types == ["revolute"] * 7


def test_iiwa_coincident_joints_are_spread_along_their_axes():
    # Joints 3, 5, 7 (z axes through joints 2, 4, 6) move halfway towards the next joint,
    # joint 1 (through {s}'s origin) halfway up to joint 2.
    g = chain_geometry(iiwa())
    z = g.joint_points[:, 2]
    np.testing.assert_allclose(g.joint_points[:, :2], 0.0, atol=1e-12)
    np.testing.assert_allclose(z, [0.17, 0.34, 0.54, 0.74, 0.94, 1.14, 1.215], atol=1e-12)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_drawn_geometry_matches_kinematics(name):
    chain = ROBOTS[name]()
    rng = np.random.default_rng(7)
    home = chain_geometry(chain)
    for _ in range(3):
        th = rng.uniform(-np.pi, np.pi, chain.dof)
        fig = chain.plot(th)
        poly = link_polyline(fig)
        E = poe_prefixes(chain, th)
        T = chain.fk(th)
        np.testing.assert_allclose(T, E[-1] @ chain.M, atol=1e-9)
        # sticks: {s}'s origin, the joints (prismatic: sleeve then rod end), {b}'s origin
        expect = [np.zeros(3)]
        Js = chain.jacobian_space(th)
        for i, kind in enumerate(chain.joint_types):
            p = E[i][:3, :3] @ home.joint_points[i] + E[i][:3, 3]
            expect.append(p)
            w, v = Js[:3, i], Js[3:, i]
            axis = lines(fig, f"axis {i + 1}")[f"axis {i + 1}"]
            d = axis[1] - axis[0]
            d /= np.linalg.norm(d)
            np.testing.assert_allclose(axis.mean(axis=0), p, atol=1e-9)
            if kind == "prismatic":
                np.testing.assert_allclose(d, v, atol=1e-9)  # S_i(theta) = (0, v)
                expect.append(p + th[i] * v)
            else:
                np.testing.assert_allclose(d, w, atol=1e-9)  # S_i(theta) = (w, -w x p)
                np.testing.assert_allclose(v, -np.cross(w, p), atol=1e-9 * chain_scale(chain))
        expect.append(T[:3, 3])
        np.testing.assert_allclose(poly, np.array(expect), atol=1e-9 * chain_scale(chain))
        # frames: {b} at fk(theta), {s} at the identity, x/y/z along the rotation's columns
        for k, ax_name in enumerate("xyz"):
            seg = lines(fig, f"frame b {ax_name}")[f"frame b {ax_name}"]
            np.testing.assert_allclose(seg[0], T[:3, 3], atol=1e-9 * chain_scale(chain))
            d = (seg[1] - seg[0]) / np.linalg.norm(seg[1] - seg[0])
            np.testing.assert_allclose(d, T[:3, k], atol=1e-12)
            seg = lines(fig, f"frame s {ax_name}")[f"frame s {ax_name}"]
            np.testing.assert_allclose(seg[0], 0.0)
            np.testing.assert_allclose(seg[1] / np.linalg.norm(seg[1]), np.eye(3)[k])
        gids = sorted(c.get_gid() for c in fig.axes[0].collections)
        assert gids == sorted(f"joint {i + 1}" for i in range(chain.dof))
        plt.close(fig)


def chain_scale(chain) -> float:
    return max(1.0, float(np.abs(chain.M[:3, 3]).max()))


def test_revolute_joint_is_closest_point_to_previous_at_any_configuration():
    # For a revolute chain the carried point is the current axis's point closest to the
    # previous joint: (p_i - p_{i-1}) . w_i(theta) = 0 (no coincidences in the Sawyer after
    # joint 1).
    c = sawyer()
    th = np.random.default_rng(3).uniform(-np.pi, np.pi, 7)
    g = chain_geometry(c, th)
    p = g.joint_points
    dots = np.einsum("ij,ij->i", p[1:] - p[:-1], g.joint_axes[1:])
    np.testing.assert_allclose(dots, 0.0, atol=1e-9)


@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_png_is_a_nonempty_image_of_the_right_size(name, tmp_path):
    chain = ROBOTS[name]()
    fig = chain.plot(labels=True, figsize=(5.0, 4.0), title=name)
    path = tmp_path / f"{name}.png"
    fig.savefig(path, dpi=100)
    img = mpimg.imread(path)
    assert img.shape[:2] == (400, 500)
    rgb = img[..., :3]
    ink = np.mean(np.any(rgb < 0.8, axis=-1))  # fraction of pixels that are not background
    assert 0.01 < ink < 0.6
    # the three frame colours are there: some clearly red, green and blue pixels
    r, gch, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    assert np.any((r > 0.7) & (gch < 0.3) & (b < 0.3))
    assert np.any((gch > 0.5) & (r < 0.3) & (b < 0.3))
    assert np.any((b > 0.7) & (r < 0.3) & (gch < 0.5))


def test_equal_aspect_and_draw_into_given_axes():
    c = sawyer()
    fig = plt.figure()
    ax = fig.add_subplot(projection="3d")
    out = c.plot(ax=ax)
    assert out is fig
    # equal aspect ratio: the box's sides are proportional to the data ranges
    spans = np.array([np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())])
    box = np.asarray(ax.get_box_aspect())
    np.testing.assert_allclose(box / box[0], spans / spans[0], rtol=1e-9)
    # the whole robot is inside the limits
    g = chain_geometry(c)
    lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
    assert np.all(g.link_points >= lims[:, 0]) and np.all(g.link_points <= lims[:, 1])
    assert any(t.get_text() == "{s}" for t in ax.texts)
    with pytest.raises(ValueError, match="ax: expected 3D axes"):
        c.plot(ax=fig.add_subplot(2, 2, 1))


def test_labels_and_errors():
    c = ur5()
    fig = draw_chain(c, np.zeros(6), labels=True)
    texts = {t.get_gid(): t.get_text() for t in fig.axes[0].texts}
    assert [texts[f"label {i}"] for i in range(1, 7)] == [f"J{i}" for i in range(1, 7)]
    fig = draw_chain(c, None, labels="abcdef")
    assert {t.get_text() for t in fig.axes[0].texts} >= set("abcdef")
    with pytest.raises(ValueError, match="labels: expected 6"):
        draw_chain(c, None, labels=["a"])
    with pytest.raises(ValueError, match=r"theta: expected \(6,\)"):
        c.plot([0.0, 1.0])
    with pytest.raises(ValueError, match="theta: expected finite"):
        c.plot([0, 0, np.nan, 0, 0, 0])


def test_plot_never_shows(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("plt.show called")

    monkeypatch.setattr(plt, "show", boom)
    assert isinstance(sawyer().plot(), matplotlib.figure.Figure)


def test_gif_has_one_frame_per_configuration(tmp_path):
    c = ur5()
    traj = np.linspace(0.0, 1.0, 6)[:, None] * np.array([1.0, -0.8, 1.2, 0.5, 0.9, 1.5])
    path = animate(c, traj, tmp_path / "ur5.gif", fps=10, dpi=50, figsize=(4.0, 3.0), labels=True)
    assert path == tmp_path / "ur5.gif"
    with Image.open(path) as im:
        assert im.n_frames == 6
        assert im.size == (200, 150)
        assert im.info.get("duration") == 100  # ms per frame at 10 fps
        im.seek(5)
        last = np.asarray(im.convert("RGB"))
    assert last.std() > 0


def test_animate_prismatic_chain_and_trace(tmp_path):
    c = rpr()
    traj = np.column_stack(
        [
            np.linspace(0, 1, 4),
            np.linspace(0, 0.5, 4),
            np.linspace(0, -1, 4),
            np.linspace(0, 0.3, 4),
        ]
    )
    path = animate(c, traj, str(tmp_path / "rprp.gif"), fps=5, dpi=40, figsize=(3.0, 3.0))
    with Image.open(path) as im:
        assert im.n_frames == 4 and im.size == (120, 120)


def test_animate_errors(tmp_path, monkeypatch):
    c = ur5()
    with pytest.raises(ValueError, match=r"theta_traj: expected \(N, 6\)"):
        animate(c, np.zeros((3, 5)), tmp_path / "x.gif")
    with pytest.raises(ValueError, match=r"expected a \.gif or \.mp4"):
        animate(c, np.zeros((2, 6)), tmp_path / "x.avi")
    with pytest.raises(ValueError, match="fps"):
        animate(c, np.zeros((2, 6)), tmp_path / "x.gif", fps=0)
    from matplotlib import animation

    monkeypatch.setattr(animation.writers, "is_available", lambda name: False)
    with pytest.raises(RuntimeError, match="needs the ffmpeg program"):
        animate(c, np.zeros((2, 6)), tmp_path / "x.mp4")
    assert not (tmp_path / "x.mp4").exists()


def test_import_mrkit_does_not_import_matplotlib():
    import subprocess
    import sys

    code = "import sys, mrkit; mrkit.plot.chain_geometry; print('matplotlib' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
