"""Plots of closed-loop runs: tracking errors and torques (matplotlib, imported lazily).

Figures are built with ``matplotlib.figure.Figure`` (no pyplot state) and returned; nothing is
ever shown. Display them with ``fig.savefig(...)`` or, in a notebook, by returning them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .._optional import require

__all__ = ["plot_tracking", "plot_joint_tracking"]


def _figure(rows: int) -> Any:
    Figure = require("matplotlib.figure", "mrkit's tracking plots").Figure
    fig = Figure(figsize=(7.0, 2.6 * rows), layout="constrained")
    axes = [fig.add_subplot(rows, 1, i + 1) for i in range(rows)]
    return fig, axes


def plot_tracking(log: Any, joints: Sequence[int] | None = None, title: str | None = None) -> Any:
    """Tracking errors (top) and commands (bottom) of a :class:`~mrkit.control.SimulationLog`
    against time; returns the ``Figure``.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.control import SimulationLog, plot_tracking
    >>> t = np.linspace(0, 1, 11)
    >>> log = SimulationLog(t, np.zeros((11, 2)), np.zeros((11, 2)), np.ones((10, 2)),
    ...                     np.exp(-t[:-1, None]) * [1, 2])
    >>> fig = plot_tracking(log)
    >>> [ax.get_ylabel() for ax in fig.axes]
    ['error', 'torque']
    """
    fig, (ax_e, ax_t) = _figure(2)
    t = np.asarray(log.t)[: log.error.shape[0]]
    cols = range(log.error.shape[1]) if joints is None else joints
    for i in cols:
        ax_e.plot(t, log.error[:, i], label=f"e{i + 1}")
    ax_e.axhline(0.0, color="0.6", lw=0.8)
    ax_e.set_ylabel("error")
    ax_e.legend(loc="upper right", fontsize="small", ncol=3)
    tc = np.asarray(log.t)[: log.tau.shape[0]]
    cols = range(log.tau.shape[1]) if joints is None else joints
    for i in cols:
        ax_t.plot(tc, log.tau[:, i], label=f"τ{i + 1}")
    ax_t.set_ylabel("torque")
    ax_t.set_xlabel("time (s)")
    ax_t.legend(loc="upper right", fontsize="small", ncol=3)
    if title:
        fig.suptitle(title)
    return fig


def plot_joint_tracking(t: ArrayLike, theta: ArrayLike, theta_d: ArrayLike) -> Any:
    """Actual (lines) and desired (dots) joint angles against time, as the reference's
    ``SimulateControl`` plots them (fixed colours instead of random ones); returns the Figure.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0, 1, 5)
    >>> fig = plot_joint_tracking(t, np.zeros((5, 2)), np.ones((5, 2)))
    >>> fig.axes[0].get_title()
    'Actual and desired joint angles'
    """
    fig, (ax,) = _figure(1)
    th, thd = np.asarray(theta, dtype=float), np.asarray(theta_d, dtype=float)
    for i in range(th.shape[1]):
        (line,) = ax.plot(t, th[:, i], "-", label=f"ActualTheta{i + 1}")
        ax.plot(t, thd[:, i], ".", color=line.get_color(), label=f"DesiredTheta{i + 1}")
    ax.legend(loc="upper left", fontsize="small")
    ax.set_xlabel("Time")
    ax.set_ylabel("Joint Angles")
    ax.set_title("Actual and desired joint angles")
    return fig
