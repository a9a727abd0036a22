"""The viewer's page in a real browser (issue 21): headless Chromium (Debian's ``chromium``,
installed by ``make browser``) opens the page, and its screenshots are checked: the robot is
drawn, moving it from Python or playing a trajectory changes the picture, a URDF with a missing
mesh still draws the rest.

Skipped, with the reason, only where no Chromium is installed (``make browser`` could not
install it: not root, or no apt-get)."""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import numpy as np
import pytest

from mrkit.viewer.browser import Browser, changed_fraction, drawn_fraction, find_chromium
from mrkit.viewer.screenshots import (
    PANDA_POSE,
    UR5_POSE,
    capture,
    panda_urdf,
    panda_viewer,
    ur5_viewer,
)

pytestmark = pytest.mark.skipif(
    find_chromium() is None,
    reason="no Chromium on this machine: `make browser` installs Debian's chromium "
    "(it needs root and apt-get); or set MRKIT_CHROMIUM to a Chromium executable",
)

# Without the floor grid (grid=False) the pixels off the white background are the robot's and
# its overlays'; the empty scene is measured below as the baseline. Shadows off: faster in
# software WebGL.
W, H = 800, 600
SCENE = dict(shadows=False, grid=False)


@pytest.fixture(scope="module")
def browser():
    with Browser(W, H) as b:
        yield b


def test_empty_scene_baseline_and_the_robots_drawn(browser: Browser) -> None:
    with ur5_viewer(**SCENE) as v:
        img = capture(browser, v)
        drawn = drawn_fraction(img)
        # the same page with the robot and its overlays hidden: grid only
        for h in [*v.model._joints, *v.model._rods]:
            h.visible = False
        v.set_frames(space=False, body=False)
        v.set_screw_axes(False)
        v.set_labels(False)
        v.hide_ellipsoids()
        empty = capture(browser, min_drawn=0.0)
    assert drawn_fraction(empty) < 0.001, drawn_fraction(empty)  # a blank canvas
    assert drawn > 0.01, drawn
    assert changed_fraction(img, empty) > 0.01


def test_setting_the_pose_from_python_changes_the_picture(browser: Browser) -> None:
    with ur5_viewer(**SCENE) as v:
        a = capture(browser, v)
        v.theta = np.array(UR5_POSE) + [1.2, 0.5, -0.8, 0.0, 0.0, 0.0]
        b = capture(browser)
        v.theta = UR5_POSE
        c = capture(browser)
    assert changed_fraction(a, b) > 0.005
    assert changed_fraction(a, c) < 0.002  # back to the first pose: the first picture


def test_playback_advances_in_the_page(browser: Browser) -> None:
    with ur5_viewer(**SCENE) as v:
        times = np.linspace(0.0, 4.0, 41)
        traj = np.array(UR5_POSE) + np.outer(np.sin(times), [1.5, 0.0, 0.0, 0.0, 0.0, 0.0])
        v.play(traj, times, loop=False, speed=0.25, start=False)
        first = capture(browser, v)  # at t = 0, paused
        t_first = v.time
        v.resume()
        deadline = time.monotonic() + 60
        while v.time < t_first + 0.4 and time.monotonic() < deadline:
            time.sleep(0.1)
        v.pause()
        later = capture(browser)
        assert v.time > t_first
    assert changed_fraction(first, later) > 0.002


def test_panda_with_its_meshes(browser: Browser) -> None:
    with panda_viewer(**SCENE) as v:
        assert v.missing_meshes == ()
        img = capture(browser, v)
        v.theta = np.array(PANDA_POSE) + [1.0, 0.4, 0.0, 0.5, 0.0, 0.0, 0.0]
        moved = capture(browser)
    assert drawn_fraction(img) > 0.01
    assert changed_fraction(img, moved) > 0.005


def test_a_missing_mesh_draws_the_rest(browser: Browser, tmp_path: Path) -> None:
    src = panda_urdf()
    desc = tmp_path / "panda_description"
    shutil.copytree(src.parent.parent / "meshes", desc / "meshes")
    (desc / "urdf").mkdir()
    urdf = desc / "urdf" / "panda.urdf"
    urdf.write_text(src.read_text().replace("visual/link5.dae", "visual/gone_link5.dae"))
    with pytest.warns(UserWarning, match=r"gone_link5\.dae"):
        v = panda_viewer(urdf, package_dirs=[src.parents[3]], **SCENE)
    with v:
        img = capture(browser, v)
    with panda_viewer(**SCENE) as full:
        ref = capture(browser, full)
    full, partial = drawn_fraction(ref), drawn_fraction(img)
    assert partial > 0.6 * full  # the other links are there
    assert partial < full - 0.0005  # and link 5 is not


def test_the_exported_html_file_draws_the_robot_without_a_server(
    browser: Browser, tmp_path: Path
) -> None:
    with ur5_viewer(**SCENE) as v:
        live = capture(browser, v)
        page = v.export_html(tmp_path / "ur5.html", animation=False)
    browser.open(page.as_uri(), settle=0.5)  # the server is gone
    img = capture(browser)
    assert drawn_fraction(img) > 0.5 * drawn_fraction(live)
