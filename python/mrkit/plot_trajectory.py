"""Plots of chapter 9: poses along a path, time scalings, and the (s, sdot) phase plane.

matplotlib is an optional dependency (``pip install "mrkit[plot]"``) imported when a function is
called. Every function returns the :class:`matplotlib.figure.Figure` and never calls
``plt.show()``; pass ``ax``/``axes`` to draw into existing axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import so3
from ._optional import require

__all__ = ["plot_pose_trajectory", "plot_time_scaling", "plot_phase_plane"]


def _plt() -> Any:
    return require("matplotlib.pyplot", "mrkit's trajectory plots")


def plot_pose_trajectory(
    t: ArrayLike, poses: ArrayLike, axes: Sequence[Any] | None = None, label: str = ""
) -> Any:
    """Position (x, y, z) and exponential coordinates of rotation ``log(R)`` of poses
    ``(N, 4, 4)`` against time (exercise 9.1): two panels.

    Examples
    --------
    >>> import numpy as np, mrkit.trajectory as tr
    >>> from mrkit.plot_trajectory import plot_pose_trajectory
    >>> Xe = np.eye(4); Xe[:3, 3] = [1, 0, 0]
    >>> r = tr.screw_trajectory(np.eye(4), Xe, tr.cubic(1.0), np.linspace(0, 1, 5))
    >>> fig = plot_pose_trajectory(r.t, r.poses)
    >>> len(fig.axes)
    2
    """
    plt = _plt()
    tt = np.asarray(t, dtype=float)
    X = np.asarray(poses, dtype=float)
    if axes is None:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6, 5))
    else:
        fig = axes[0].figure
    w = so3.log(X[:, :3, :3])
    pre = f"{label} " if label else ""
    for i, name in enumerate("xyz"):
        axes[0].plot(tt, X[:, i, 3], marker=".", label=f"{pre}{name}")
    for i, name in enumerate(("ω̂θ₁", "ω̂θ₂", "ω̂θ₃")):
        axes[1].plot(tt, w[:, i], marker=".", label=f"{pre}{name}")
    axes[0].set_ylabel("position")
    axes[1].set_ylabel("exponential coordinates")
    axes[1].set_xlabel("t")
    for a in axes:
        a.legend(fontsize="small")
        a.grid(True, alpha=0.3)
    return fig


def plot_time_scaling(
    scaling: Any, n: int = 400, axes: Sequence[Any] | None = None, derivatives: int = 2
) -> Any:
    """``s(t)``, ``sdot(t)`` (and ``sddot(t)`` with ``derivatives=2``) of a
    :class:`mrkit.trajectory.TimeScaling` or a :class:`mrkit.trajectory.TimeOptimalResult`.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> from mrkit.plot_trajectory import plot_time_scaling
    >>> fig = plot_time_scaling(tr.trapezoidal(v_max=0.8, a_max=2.0))
    >>> [a.get_ylabel() for a in fig.axes]
    ['s', 'ṡ', 's̈']
    """
    plt = _plt()
    if hasattr(scaling, "total_time"):
        t = np.linspace(0.0, scaling.total_time, n)
        ev = scaling.evaluate(t)
    else:
        t = np.linspace(scaling.start, scaling.end, n)
        ev = scaling.evaluate(t, 2)
    k = 1 + min(max(derivatives, 1), 2)
    if axes is None:
        fig, axes = plt.subplots(k, 1, sharex=True, figsize=(6, 1.8 * k + 1))
    else:
        fig = axes[0].figure
    for i, name in zip(range(k), ("s", "ṡ", "s̈")):
        axes[i].plot(t, ev[:, i])
        axes[i].set_ylabel(name)
        axes[i].grid(True, alpha=0.3)
    axes[-1].set_xlabel("t")
    return fig


def plot_phase_plane(
    problem: Any,
    result: Any = None,
    n: int = 400,
    cones: int = 12,
    sdot_max: float | None = None,
    ax: Any = None,
) -> Any:
    """The (s, sdot) plane of a :class:`mrkit.trajectory.TimeOptimalProblem`: the velocity limit
    curve, motion cones (the directions ``(sdot, L)`` and ``(sdot, U)`` of d/dt (s, sdot)) on a
    ``cones x cones`` grid below it, and, if given, the time-optimal scaling with its switch
    points.

    Examples
    --------
    >>> import mrkit.trajectory as tr
    >>> from mrkit.plot_trajectory import plot_phase_plane
    >>> prob = tr.TimeOptimalProblem.from_callable(lambda s: ([2.0], [0.0], [0.0]), 1, [3.0])
    >>> fig = plot_phase_plane(prob, prob.solve(), sdot_max=2.0)
    >>> fig.axes[0].get_xlabel()
    's'
    """
    plt = _plt()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7, 4.5))
    else:
        fig = ax.figure
    s = np.linspace(0.0, 1.0, n)
    vlim = problem.velocity_limit(s)
    top = sdot_max
    if top is None:
        finite = vlim[np.isfinite(vlim)]
        cand = [float(np.max(result.samples[:, 2])) * 1.6] if result is not None else []
        if finite.size:
            cand.append(float(np.percentile(finite, 90)))
        top = max(cand) if cand else 1.0
    ax.plot(s, np.minimum(vlim, 10 * top), "k-", lw=1.2, label="velocity limit ṡ_lim(s)")
    if cones > 0:
        cs = np.linspace(0.04, 0.96, cones)
        cv = np.linspace(0.06 * top, 0.94 * top, cones)
        S, V = np.meshgrid(cs, cv)
        lim = problem.velocity_limit(S)
        ok = V < lim
        L, U = problem.motion_cone(S, V)
        scale = 0.35 / cones
        for lo_hi, color in ((L, "tab:blue"), (U, "tab:red")):
            dx, dy = V, lo_hi
            # directions in plot units, normalized to a fixed length
            nx, ny = dx / 1.0, dy / top
            norm = np.hypot(nx, ny) + 1e-300
            ax.quiver(
                S[ok],
                V[ok],
                (nx / norm)[ok] * scale,
                (ny / norm)[ok] * scale * top,
                angles="xy",
                scale_units="xy",
                scale=1,
                color=color,
                width=0.002,
                alpha=0.7,
            )
    if result is not None:
        smp = result.samples
        ax.plot(smp[:, 1], smp[:, 2], "g-", lw=2, label="time-optimal ṡ(s)")
        sw = result.switch_points
        if len(sw):
            ax.plot(sw[:, 0], sw[:, 1], "o", color="tab:orange", label="switch points")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, top)
    ax.set_xlabel("s")
    ax.set_ylabel("ṡ")
    ax.legend(fontsize="small", loc="upper right")
    ax.set_title("phase plane: blue arrows s̈ = L, red arrows s̈ = U")
    return fig
