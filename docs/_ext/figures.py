"""MkDocs hook: the figures of the chapter pages, drawn by mrkit when the site is built.

Each figure is the drawing of the worked example on its page (docs/book/chNN.md), made with the
same calls, so a figure cannot drift from the code beside it. They are written to a temporary
directory and added to the site as ``figures/<name>.png``; nothing is written into docs/. A
figure that fails to draw fails the build.

Used by ``mkdocs.yml`` (``hooks: - docs/_ext/figures.py``); needs matplotlib (the docs extra).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")

import numpy as np
from mkdocs.structure.files import File, Files

import mrkit


def _figure(obj: Any) -> Any:
    """The Figure of a Figure or of an Axes."""
    return obj if hasattr(obj, "savefig") else obj.figure


def _ur5() -> Any:
    return mrkit.robots.ur5().plot(np.array([0, -np.pi / 2, 0, 0, np.pi / 2, 0]))


def _four_bar() -> Any:
    from mrkit.closed_chains import FourBar

    return FourBar(ground=4, input=2, coupler=3, output=3).plot(1.0)


def _quintic() -> Any:
    from mrkit.plot_trajectory import plot_time_scaling

    return plot_time_scaling(mrkit.trajectory.quintic(2.0))


def _tracking() -> Any:
    from mrkit.control import (
        ComputedTorque,
        Reference,
        critically_damped_gains,
        plot_tracking,
        simulate,
    )

    gains = critically_damped_gains(settling_time=0.5)
    ur5 = mrkit.robots.ur5()
    goal = np.array([0.5, -0.5, 0.5, 0.0, 0.3, 0.0])
    controller = ComputedTorque(ur5, gains.kp, 0, gains.kd)
    log = simulate(ur5, controller, Reference.setpoint(goal, 101), 0.01, theta0=np.zeros(6))
    return plot_tracking(log, title="UR5, computed torque, t_s = 0.5 s")


def _grasp() -> Any:
    pts = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]
    nrm = [[0, 1], [-1, 0], [0, -1], [1, 0]]
    square = [[0, 0], [1, 0], [1, 1], [0, 1]]
    return mrkit.grasp.plot_grasp(pts, nrm, body=square)


def _dubins() -> Any:
    return mrkit.mobile.plot_car_path(mrkit.mobile.dubins([0, 0, 0], [np.pi, 0, 2], 1.0))


FIGURES: dict[str, Callable[[], Any]] = {
    "ch04_ur5": _ur5,
    "ch07_four_bar": _four_bar,
    "ch09_quintic": _quintic,
    "ch11_tracking": _tracking,
    "ch12_grasp": _grasp,
    "ch13_dubins": _dubins,
}

_out = tempfile.TemporaryDirectory(prefix="mrkit-figures-")


def on_files(files: Files, config: Any) -> Files:
    import matplotlib.pyplot as plt

    out = Path(_out.name)
    for name, draw in FIGURES.items():
        path = out / f"{name}.png"
        fig = _figure(draw())
        fig.savefig(path, dpi=90, bbox_inches="tight")
        plt.close(fig)
        files.append(File.generated(config, f"figures/{name}.png", abs_src_path=str(path)))
    return files
