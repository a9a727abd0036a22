"""The 3D viewer without a browser (issue 21): the scene it builds, checked against independent
computations; the server's address, ports and shutdown; playback; HTML export; the exercise
book's robots. The page itself is checked in a real browser in test_viewer_browser.py."""

from __future__ import annotations

import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request
import warnings
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import mrkit
from mrkit import robots
from mrkit.plot import chain_geometry
from mrkit.viewer import Viewer
from mrkit.viewer.playback import Track
from mrkit.viewer.scene_math import (
    motion_transforms,
    quaternion,
    segment_pose,
    spread_labels,
    twist_arrows,
    wrench_arrows,
    z_to,
)

RNG = np.random.default_rng(21)


def rot(wxyz) -> np.ndarray:
    w, x, y, z = wxyz
    return Rotation.from_quat([x, y, z, w]).as_matrix()


def listening(port: int) -> bool:
    with socket.socket() as s:
        s.settimeout(1.0)
        return s.connect_ex(("127.0.0.1", port)) == 0


def listen_addresses(port: int) -> set[str]:
    """Local addresses of the sockets listening on ``port`` (Linux /proc/net/tcp{,6})."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        if not os.path.exists(table):
            continue
        for line in Path(table).read_text().splitlines()[1:]:
            f = line.split()
            addr, p = f[1].split(":")
            if int(p, 16) == port and f[3] == "0A":  # LISTEN
                out.add(addr)
    return out


@pytest.fixture(scope="module")
def ur5_viewer():
    with Viewer(robots.ur5(), verbose=False) as v:
        yield v


# ---- geometry of the scene ------------------------------------------------------------------


def test_quaternion_matches_scipy() -> None:
    for R in Rotation.random(200, random_state=3).as_matrix():
        q = quaternion(R)
        x, y, z, w = Rotation.from_matrix(R).as_quat()
        ref = np.array([w, x, y, z]) * (1 if w >= 0 else -1)
        assert np.allclose(q, ref, atol=1e-12)
    for R in (np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1])):
        assert np.allclose(rot(quaternion(R)), R, atol=1e-12)  # 180-degree turns


def test_z_to_and_segments() -> None:
    for a in [*RNG.normal(size=(50, 3)), [0, 0, -1.0], [1e-9, 0, -1.0], [0, 0, 1.0], [1, 0, 0.0]]:
        R = z_to(a)
        assert np.allclose(R @ [0, 0, 1], a / np.linalg.norm(a))
        assert np.allclose(R.T @ R, np.eye(3)) and np.isclose(np.linalg.det(R), 1.0)
    p, q = RNG.normal(size=3), RNG.normal(size=3)
    c, wxyz, L = segment_pose(p, q)
    assert np.isclose(L, np.linalg.norm(q - p))
    assert np.allclose(c + rot(wxyz) @ [0, 0, L / 2], q)


def test_motion_transforms_are_products_of_exponentials() -> None:
    chain = robots.ur5()
    th = RNG.uniform(-np.pi, np.pi, 6)
    E = motion_transforms(chain, th)
    T = np.eye(4)
    for i in range(6):
        T = T @ mrkit.se3.exp(chain.Slist[:, i] * th[i])
        assert np.allclose(E[i + 1], T, atol=1e-12)
    assert np.allclose(E[6] @ chain.M, chain.fk(th))


def test_twist_and_wrench_arrows_agree_in_both_frames() -> None:
    chain = robots.ur5()
    th = RNG.uniform(-2, 2, 6)
    T = chain.fk(th)
    Vb, Fb = RNG.normal(size=6), RNG.normal(size=6)
    Ad = mrkit.se3.adjoint(T)
    Vs, Fs = Ad @ Vb, np.linalg.inv(Ad).T @ Fb  # V_s = [Ad_T] V_b, F_b = [Ad_T]^T F_s
    for a, b in zip(twist_arrows(Vs, T, "space"), twist_arrows(Vb, T, "body")):
        assert np.allclose(a, b)
    for a, b in zip(wrench_arrows(Fs, T, "space"), wrench_arrows(Fb, T, "body")):
        assert np.allclose(a, b)
    # the velocity of {b}'s origin by finite differences of fk along the joint rates
    dth = RNG.normal(size=6)
    Vs = chain.jacobian_space(th) @ dth
    h = 1e-6
    v_fd = (chain.fk(th + h * dth)[:3, 3] - chain.fk(th - h * dth)[:3, 3]) / (2 * h)
    assert np.allclose(twist_arrows(Vs, T)[1], v_fd, atol=1e-6)
    with pytest.raises(ValueError, match="frame"):
        twist_arrows(Vs, T, "world")


def test_labels_are_spread_apart() -> None:
    P = np.vstack([np.zeros((4, 3)), RNG.uniform(-0.2, 0.2, size=(20, 3))])
    h = 0.05
    Q = spread_labels(P, h)
    assert np.allclose(Q[:, :2], P[:, :2])  # only lifted
    assert np.all(Q[:, 2] >= P[:, 2] - 1e-12)
    for i in range(len(Q)):
        for j in range(i):
            dz = abs(Q[i, 2] - Q[j, 2])
            dxy = np.linalg.norm(Q[i, :2] - Q[j, :2])
            assert dz >= h - 1e-9 or dxy >= 3 * h - 1e-9  # the boxes do not overlap
    far = np.eye(3)
    assert np.array_equal(spread_labels(far, 0.1), far)


def test_stick_model_follows_the_chain(ur5_viewer: Viewer) -> None:
    v = ur5_viewer
    th = RNG.uniform(-2, 2, 6)
    v.theta = th
    g = chain_geometry(v.chain, th)
    for h, p, a in zip(v.model._joints, g.joint_points, g.joint_axes):
        assert np.allclose(h.position, p)
        assert np.allclose(rot(h.wxyz) @ [0, 0, 1], a, atol=1e-9)
    ends = []
    for h in v.model._rods:
        if h.visible:
            half = rot(h.wxyz) @ [0, 0, h.scale[2] / 2]
            ends.append((h.position - half, h.position + half))
    pts = g.link_points
    chain_ends = [
        (pts[k], pts[k + 1])
        for k in range(len(pts) - 1)
        if np.linalg.norm(pts[k + 1] - pts[k]) > 1e-9
    ]
    assert np.allclose(np.array(ends), np.array(chain_ends), atol=1e-9)
    assert np.allclose(v.T_sb, v.chain.fk(th))
    assert np.allclose(v._frame_b.position, v.chain.fk(th)[:3, 3])
    assert np.allclose(rot(v._frame_b.wxyz), v.chain.fk(th)[:3, :3], atol=1e-9)
    assert "T_sb" in v._pose_text.content
    assert f"{np.round(v.chain.fk(th)[0, 3], 4) + 0.0:8.4f}" in v._pose_text.content


def test_sliders_span_the_joint_limits_and_move_the_robot() -> None:
    M = np.eye(4)
    M[0, 3] = 1.0
    chain = mrkit.OpenChain.from_axes(
        M, [[0, 0, 1], [1, 0, 0]], joint_types="RP", joint_limits=[[-1.0, 2.0], [0.0, 0.3]]
    )
    with Viewer(chain, verbose=False) as v:
        assert [(s.min, s.max) for s in v._sliders] == [(-1.0, 2.0), (0.0, 0.3)]
        v._sliders[0].value = 0.5  # as a user dragging it: the callbacks run
        v._sliders[1].value = 0.2
        assert np.allclose(v.theta, [0.5, 0.2])
        assert np.allclose(v.T_sb, chain.fk([0.5, 0.2]))
        v.theta = [3.0, 0.1]  # outside the limits: shown as asked, the slider at its end
        assert v._sliders[0].value == 2.0 and np.allclose(v.theta, [3.0, 0.1])
    with Viewer(robots.ur5(), verbose=False) as v:  # unlimited revolute joints: [-pi, pi]
        assert all(np.isclose(s.min, -np.pi) and np.isclose(s.max, np.pi) for s in v._sliders)


def test_ellipsoids_are_the_chains(ur5_viewer: Viewer) -> None:
    v = ur5_viewer
    th = np.array([0.3, -1.0, 1.4, -0.4, 1.57, 0.0])
    v.theta = th
    v.show_ellipsoid("manipulability", part="position", scale=2.0)
    node = v._ellipsoid["manipulability"][0]
    # independent: the eigen-decomposition of J_v J_v^T of the position Jacobian
    Jp = v.chain.jacobian_position(th)
    lam, U = np.linalg.eigh(Jp @ Jp.T)
    A_drawn = rot(node.wxyz) @ np.diag(np.square(node.scale)) @ rot(node.wxyz).T
    assert np.allclose(A_drawn, 4.0 * (U @ np.diag(lam) @ U.T), atol=1e-9)
    assert np.allclose(node.position, v.chain.fk(th)[:3, 3])
    v.show_ellipsoid("force", part="position", scale=0.01)
    f = v._ellipsoid["force"][0]
    assert np.allclose(sorted(f.scale), sorted(0.01 / np.sqrt(lam)), rtol=1e-9)
    v.theta = th + 0.2  # the ellipsoids follow the pose
    Jp = v.chain.jacobian_position(th + 0.2)
    assert np.allclose(np.sort(np.square(node.scale)), 4.0 * np.linalg.eigvalsh(Jp @ Jp.T))
    v.hide_ellipsoids()
    assert v._ellipsoid == {} and v._controls["ellipsoid"].value == "none"
    v.show_ellipsoid("manipulability", part="angular")  # the page's controls show it
    assert (v._controls["ellipsoid"].value, v._controls["part"].value) == (
        "manipulability",
        "angular",
    )
    v._controls["ellipsoid"].value = "force"  # as chosen in the page
    assert list(v._ellipsoid) == ["force"] and v._ellipsoid["force"][1] == "angular"
    v._controls["ellipsoid"].value = "none"
    assert v._ellipsoid == {}
    v.set_labels(True)
    assert v._controls["labels"].value is True
    v._controls["labels"].value = False
    assert not any(h.visible for h in v._joint_labels)
    with pytest.raises(ValueError, match="kind"):
        v.show_ellipsoid("inertia")


def test_screw_axes_lie_on_the_space_jacobian(ur5_viewer: Viewer) -> None:
    v = ur5_viewer
    th = RNG.uniform(-2, 2, 6)
    v.theta = th
    v.set_screw_axes(True)
    Js = v.chain.jacobian_space(th)
    for (p, q), S in zip(v._screws.points, Js.T):
        w, vv = S[:3], S[3:]
        d = (q - p) / np.linalg.norm(q - p)
        assert np.allclose(np.cross(d, w), 0, atol=1e-6)  # along omega
        assert np.allclose(-np.cross(w, p), vv, atol=1e-5)  # p on the axis: v = -omega x p


def test_twist_arrow_follows_the_end_effector(ur5_viewer: Viewer) -> None:
    v = ur5_viewer
    v.theta = np.zeros(6)
    v.show_twist([0, 0, 1, 0, 0, 0], frame="space", scale=0.5)
    pts = v._arrow_nodes["twist"].points
    p = v.chain.fk(np.zeros(6))[:3, 3]
    assert np.allclose(pts[:, 0], p, atol=1e-6)
    assert np.allclose(pts[1, 1] - p, 0.5 * np.cross([0, 0, 1], p), atol=1e-6)
    v.theta = [0.4, 0, 0, 0, 0, 0]
    p2 = v.chain.fk([0.4, 0, 0, 0, 0, 0])[:3, 3]
    assert np.allclose(v._arrow_nodes["twist"].points[:, 0], p2, atol=1e-6)
    v.show_wrench([0, 0, 0, 0, 0, -9.81], frame="body", scale=0.01)
    assert "wrench" in v._arrow_nodes
    v.remove_arrow("twist")
    v.remove_arrow("wrench")
    assert v._arrow_nodes == {}


# ---- server ------------------------------------------------------------------------------------


def test_two_viewers_get_different_free_ports_on_loopback_only() -> None:
    chain = robots.ur5()
    with Viewer(chain, verbose=False) as a, Viewer(chain, verbose=False) as b:
        assert a.port != b.port
        for v in (a, b):
            assert v.url == f"http://127.0.0.1:{v.port}/"
            assert listening(v.port)
            with urllib.request.urlopen(v.url, timeout=10) as r:
                assert r.status == 200 and b"<html" in r.read(2000).lower()
            if sys.platform.startswith("linux"):
                assert listen_addresses(v.port) == {"0100007F"}  # 127.0.0.1, nothing else
    assert not listening(a.port) and not listening(b.port)
    a.close()  # idempotent


def test_the_url_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    with Viewer(robots.ur5()) as v:
        out = capsys.readouterr().out
    assert out.strip() == f"mrkit viewer: {v.url}"


def test_the_server_stops_at_interpreter_exit() -> None:
    # chain.show returns at once (block=False); the script ends with the server and the
    # playback clock running
    code = (
        "import mrkit\n"
        "v = mrkit.robots.ur5().show([0.1] * 6)\n"
        "v.play([[0.0] * 6, [1.0] * 6], [0.0, 1.0])\n"
    )
    t0 = time.monotonic()
    r = subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        timeout=120,
        env=os.environ | {"PYTHONWARNINGS": "error"},
    )
    assert r.returncode == 0, r.stderr
    m = re.search(r"http://127\.0\.0\.1:(\d+)/", r.stdout)
    assert m, r.stdout
    assert not listening(int(m.group(1)))
    assert time.monotonic() - t0 < 100  # exit does not hang on the server or the clock thread


def test_bad_arguments(monkeypatch: pytest.MonkeyPatch) -> None:
    import viser

    with pytest.raises(TypeError, match="chain"):
        Viewer("ur5")  # type: ignore[arg-type]
    started = []

    class Recorded(viser.ViserServer):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            started.append(self)

    monkeypatch.setattr(viser, "ViserServer", Recorded)
    with pytest.raises(ValueError, match="theta"):
        Viewer(robots.ur5(), [0.0, 1.0], verbose=False)
    (server,) = started
    assert not listening(server.get_port())  # the server it had started is stopped
    monkeypatch.undo()
    with Viewer(robots.ur5(), verbose=False) as v:
        with pytest.raises(ValueError, match="theta"):
            v.theta = [0.0, 1.0]
        with pytest.raises(ValueError, match="theta"):
            v.play(np.zeros((3, 5)))
        with pytest.raises(ValueError, match="times"):
            v.play(np.zeros((3, 6)), [0.0, 1.0, 1.0])
        with pytest.raises(ValueError, match="q"):
            v.play_base(np.zeros((3, 2)))
        with pytest.raises(TypeError, match="log"):
            v.play_log(object())
        with pytest.raises(RuntimeError, match="nothing to play"):
            v.resume()


# ---- playback ----------------------------------------------------------------------------------


def test_track_interpolates_like_numpy() -> None:
    t = np.sort(RNG.uniform(0, 5, 12))
    x = RNG.normal(size=(12, 3))
    tr = Track("x", x, t)
    for s in RNG.uniform(-1, 6, 40):
        assert np.allclose(tr.at(s), [np.interp(s, t, x[:, j]) for j in range(3)])


def test_playback_advances_and_scrubs() -> None:
    chain = robots.ur5()
    times = np.linspace(0.0, 2.0, 21)
    traj = np.outer(times, np.ones(6)) * 0.5
    with Viewer(chain, verbose=False) as v:
        v.play(traj, times, start=False)
        v.seek(1.05)
        assert np.allclose(v.theta, 0.525)  # halfway between the samples at 1.0 and 1.1
        assert np.allclose(v.T_sb, chain.fk(np.full(6, 0.525)))
        assert v._playback_gui["time"].value == pytest.approx(1.05)
        v._playback_gui["time"].value = 0.5  # the user scrubs
        assert np.allclose(v.theta, 0.25)
        t_before = v.time
        v.resume()
        deadline = time.monotonic() + 10
        while v.time == t_before and time.monotonic() < deadline:
            time.sleep(0.05)
        v.pause()
        assert v.time > t_before
        assert np.allclose(v.theta, 0.5 * v.time)
        v._playback_gui["loop"].value = False  # the page's controls
        v._playback_gui["speed"].value = 50.0
        assert v.clock.speed == 50.0 and not v.clock.loop
        v.resume()
        deadline = time.monotonic() + 10
        while v.clock.playing and time.monotonic() < deadline:
            time.sleep(0.05)
        assert not v.clock.playing and v.time == 2.0  # stopped at the end
        assert np.allclose(v.theta, 1.0)


def test_simulation_log_and_base_path() -> None:
    from mrkit import control

    chain = robots.ur5()
    thetas = np.zeros((4, 6))
    thetas[:, 0] = [0, 0.1, 0.2, 0.3]
    log = control.SimulationLog(
        t=np.array([0.0, 0.1, 0.2, 0.3]),
        theta=thetas,
        dtheta=np.zeros((4, 6)),
        tau=np.zeros((3, 6)),
        error=np.zeros((3, 6)),
    )
    with Viewer(chain, verbose=False) as v:
        v.play_log(log, start=False)
        v.seek(0.15)
        assert np.allclose(v.theta[0], 0.15)
        q = np.array([[0.0, 0.0, 0.0], [np.pi / 2, 1.0, 0.0], [np.pi, 1.0, 1.0]])
        v.play_base(q, [0.0, 0.1, 0.3], start=False)
        v.seek(0.05)
        assert np.allclose(v.robot.position, [0.5, 0.0, 0.0])
        assert np.allclose(rot(v.robot.wxyz), Rotation.from_euler("z", np.pi / 4).as_matrix())
        assert v.clock.end == pytest.approx(0.3)


def test_paths_trees_and_obstacles() -> None:
    with Viewer(robots.ur5(), verbose=False) as v:
        P = RNG.normal(size=(5, 3))
        h = v.add_path("ee", P)
        assert np.allclose(h.points, np.stack([P[:-1], P[1:]], 1))
        edges = RNG.normal(size=(7, 2, 3))
        assert np.allclose(v.add_segments("tree", edges).points, edges)
        T = mrkit.se3.exp(RNG.normal(size=6))
        box = v.add_box("wall", [0.1, 0.2, 0.3], T)
        assert np.allclose(box.position, T[:3, 3]) and np.allclose(rot(box.wxyz), T[:3, :3])
        ball = v.add_sphere("ball", 0.1, [0.3, 0.0, 0.2])
        assert np.allclose(ball.position, [0.3, 0.0, 0.2]) and ball.radius == 0.1
        label = v.add_label("goal", "goal", [0.3, 0.0, 0.5])
        assert label.text == "goal"
        with pytest.raises(ValueError, match="points"):
            v.add_path("bad", np.zeros((1, 3)))
        with pytest.raises(ValueError, match="segments"):
            v.add_segments("bad", np.zeros((3, 3)))


# ---- export ------------------------------------------------------------------------------------


def test_html_export(tmp_path: Path) -> None:
    with Viewer(robots.ur5(), verbose=False) as v:
        still = v.export_html(tmp_path / "ur5.html")
        v.play(np.outer(np.linspace(0, 1, 11), np.ones(6)), np.linspace(0, 2, 11), start=False)
        v.seek(0.7)
        anim = v.export_html(tmp_path / "ur5_anim.html", fps=10)
        assert v.time == pytest.approx(0.7)  # the timeline is put back
    a, b = still.read_text(), anim.read_text()
    assert "window.__VISER_EMBED_DATA__" in a and "<html" in a.lower()
    assert len(b) > len(a)  # 21 recorded frames of poses


# ---- URDF meshes -------------------------------------------------------------------------------


def panda_urdf() -> Path:
    from mrkit.viewer.screenshots import panda_urdf as find

    return find()  # example-robot-data is in the test extra: missing, the test fails


def test_panda_links_ride_on_their_joints() -> None:
    from mrkit.urdf_geometry import chain_links

    path = panda_urdf()
    with Viewer.from_urdf(path, "panda_link0", "panda_hand", verbose=False) as v:
        assert v.missing_meshes == ()
        cl = chain_links(path, "panda_link0", "panda_hand")
        th = RNG.uniform(-1, 1, 7)
        v.theta = th
        nodes = {n.name.rsplit("/", 1)[-1]: n for n, _, _ in v.model._links}
        assert {"panda_link0", "panda_link7", "panda_hand", "panda_leftfinger"} <= set(nodes)
        for name, node in nodes.items():
            T = cl.link_pose(v.chain, th, name)
            assert np.allclose(node.position, T[:3, 3], atol=1e-9)
            assert np.allclose(rot(node.wxyz), T[:3, :3], atol=1e-9)


def test_a_missing_mesh_is_named_and_the_rest_drawn(tmp_path: Path) -> None:
    src = panda_urdf()
    text = src.read_text().replace("meshes/visual/link3.dae", "meshes/visual/no_such_link3.dae")
    desc = tmp_path / "panda_description"
    shutil.copytree(src.parent.parent / "meshes", desc / "meshes")
    (desc / "urdf").mkdir()
    (desc / "urdf" / "panda.urdf").write_text(text)
    share = src.parents[3]
    with pytest.warns(UserWarning, match=r"no_such_link3\.dae"):
        v = Viewer.from_urdf(
            desc / "urdf" / "panda.urdf",
            "panda_link0",
            "panda_hand",
            package_dirs=[share],
            verbose=False,
        )
    with v:
        assert len(v.missing_meshes) == 1 and "no_such_link3.dae" in v.missing_meshes[0]
        names = {n.name.rsplit("/", 1)[-1] for n, _, _ in v.model._links}
        assert "panda_link4" in names and "panda_link2" in names


# ---- the exercise book -------------------------------------------------------------------------


def test_exercise_robots() -> None:
    from mrkit import exercises
    from mrkit.exercises.ch04 import kinova4
    from mrkit.viewer.exercises import robots_of

    parts = exercises.load()
    (c,) = robots_of(parts["4.2a"])
    assert c == kinova4()  # the robot of the figure, in millimetres as the exercise has it
    assert [r.dof for r in robots_of(parts["5.4a"])] == [6]
    assert robots_of(parts["11.3"]) == []  # an error-dynamics exercise: no robot


def test_cli_view_serves_the_exercise_robot_until_interrupted() -> None:
    lines: list[str] = []
    url = None
    with subprocess.Popen(
        [sys.executable, "-m", "mrkit", "exercises", "--id", "4.2", "--view"],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    ) as p:
        assert p.stdout is not None
        out = p.stdout
        reader = threading.Thread(target=lambda: lines.extend(out), daemon=True)
        reader.start()
        try:
            deadline = time.monotonic() + 120
            while url is None and time.monotonic() < deadline and p.poll() is None:
                m = re.search(
                    r"exercise 4\.2a, 4\.2b: mrkit viewer: (http://127\.0\.0\.1:\d+/)",
                    "".join(lines),
                )
                url = m.group(1) if m else None
                time.sleep(0.1)
            assert url, "no viewer URL printed: " + "".join(lines)[-2000:]
            with urllib.request.urlopen(url, timeout=10) as r:
                assert r.status == 200
            p.send_signal(signal.SIGINT)  # Ctrl-C: the viewers close, the command ends
            assert p.wait(timeout=60) == 0
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
        reader.join(timeout=10)
    port = int(url.rsplit(":", 1)[1].strip("/"))
    assert not listening(port)


def test_viewer_without_viser_names_the_extra(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in [m for m in sys.modules if m == "viser" or m.startswith("viser.")]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "viser", None)
    with warnings.catch_warnings():
        with pytest.raises(ModuleNotFoundError, match=r'pip install "mrkit\[viewer\]"'):
            robots.ur5().show()
