"""Screenshots of the viewer in headless Chromium: the documentation's pictures and the browser
tests use the same scenes and the same capture.

``python -m mrkit.viewer.screenshots [DIR]`` (``make docs-img``) writes ``viewer_panda.png``
(the Franka Panda of example-robot-data with its meshes) and ``viewer_ur5.png`` (the book's UR5
as sticks, with its screw axes and manipulability ellipsoid) into DIR (default ``docs/img``).
"""

from __future__ import annotations

import sys
import sysconfig
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .browser import Browser, changed_fraction, drawn_fraction, image_array
from .viewer import Viewer

__all__ = ["PANDA_POSE", "UR5_POSE", "panda_urdf", "panda_viewer", "ur5_viewer", "capture"]

PANDA_POSE = (0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8)
UR5_POSE = (0.3, -1.0, 1.4, -0.4, 1.57, 0.0)


def panda_urdf() -> Path:
    """The Panda URDF of example-robot-data (its meshes are found next to it)."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    path = share / "example-robot-data" / "robots" / "panda_description" / "urdf" / "panda.urdf"
    if not path.is_file():
        raise FileNotFoundError(f"{path}: install example-robot-data (the test extra has it)")
    return path


def panda_viewer(path: Path | None = None, **options: Any) -> Viewer:
    """The Panda from its URDF, arm from ``panda_link0`` to ``panda_hand``, at ``PANDA_POSE``."""
    options.setdefault("verbose", False)
    return Viewer.from_urdf(
        path or panda_urdf(), "panda_link0", "panda_hand", theta=PANDA_POSE, **options
    )


def ur5_viewer(**options: Any) -> Viewer:
    """The book's UR5 (``mrkit.robots.ur5``) as sticks at ``UR5_POSE``, with screw axes, joint
    labels and the manipulability ellipsoid of the end-effector position."""
    from .. import robots

    options.setdefault("verbose", False)
    v = Viewer(robots.ur5(), UR5_POSE, screw_axes=True, labels=True, **options)
    v.show_ellipsoid("manipulability", part="position")
    return v


def capture(
    browser: Browser,
    viewer: Viewer | None = None,
    *,
    timeout: float = 120.0,
    min_drawn: float = 0.01,
    path: Path | None = None,
) -> NDArray[np.uint8]:
    """Open ``viewer``'s page (or keep the page open when None), hide the control panel, and
    screenshot until the scene is drawn (more than ``min_drawn`` of the pixels off the
    background) and two consecutive shots agree; return the image (and write it to ``path``)."""
    if viewer is not None:
        browser.open(viewer.url, settle=0.5)
    browser.hide_panels()
    deadline = time.monotonic() + timeout
    previous = None
    while True:
        png = browser.screenshot()
        img = image_array(png)
        steady = previous is not None and changed_fraction(previous, img) < 0.002
        if drawn_fraction(img) >= min_drawn and steady:
            break
        if time.monotonic() > deadline:
            raise TimeoutError(
                f"the scene did not settle in {timeout} s (drawn {drawn_fraction(img):.4f})"
            )
        previous = img
        time.sleep(0.3)
    if path is not None:
        Path(path).write_bytes(png)
    return img


def main(argv: Sequence[str] | None = None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    out = Path(args[0] if args else "docs/img")
    out.mkdir(parents=True, exist_ok=True)
    with Browser(960, 640) as b:
        for name, make in (("panda", panda_viewer), ("ur5", ur5_viewer)):
            with make() as v:
                target = out / f"viewer_{name}.png"
                capture(b, v, path=target)
                print(target)
    return 0


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
