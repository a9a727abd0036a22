"""The youBot pick-and-place pipeline of the book's capstone project (section 13.5).

:func:`reference_trajectory` builds the eight-segment gripper reference (to the standoff above the
cube, down to the grasp, close, up, to the standoff above the goal, down, open, up) with screw or
Cartesian segments under fifth-order time scaling (:mod:`mrkit.trajectory`); :func:`run` tracks
it in closed loop (:meth:`MobileManipulator.next_state` and :func:`feedback_control`) and returns
the robot's configurations in the 13-column CoppeliaSim scene format
``(phi, x, y, J1..J5, W1..W4, gripper)`` with the ``X_err`` log. Poses of the cube are
``(x, y, phi)`` on the floor, its frame 0.025 m up (the centre of a 5 cm cube).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import trajectory as tr
from ..errors import InvalidInputError
from .manipulator import MobileManipulator, feedback_control, youbot

__all__ = [
    "DEFAULT_CONFIG0",
    "PickPlaceRun",
    "Reference",
    "cube_pose",
    "grasp_poses",
    "plot_error",
    "reference_trajectory",
    "run",
]

Array = NDArray[np.float64]

#: The capstone's initial reference gripper pose T_se.
T_SE_INITIAL = np.array([[0.0, 0, 1, 0], [0, 1, 0, 0], [-1, 0, 0, 0.5], [0, 0, 0, 1]])
#: An initial youBot configuration about 0.2 m and 30 deg (and more) away from T_SE_INITIAL.
DEFAULT_CONFIG0 = np.array([np.pi / 6, -0.1, 0.1, 0.0, -0.2, -0.2, -1.6, 0.0, 0, 0, 0, 0])
CUBE_HALF_HEIGHT = 0.025


def cube_pose(x: float, y: float, phi: float) -> Array:
    """``T_sc`` of a cube at ``(x, y)`` on the floor, turned by ``phi`` about z."""
    c, s = np.cos(phi), np.sin(phi)
    return np.array([[c, -s, 0, x], [s, c, 0, y], [0, 0, 1, CUBE_HALF_HEIGHT], [0, 0, 0, 1.0]])


def grasp_poses(angle: float = 3 * np.pi / 4, standoff: float = 0.1) -> tuple[Array, Array]:
    """``(T_ce_grasp, T_ce_standoff)``: the gripper turned by ``angle`` about the cube's y-axis
    (3 pi / 4: pointing down and tilted, as in the capstone), at the cube's centre and
    ``standoff`` metres above it."""
    c, s = np.cos(angle), np.sin(angle)
    grasp = np.array([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1.0]])
    above = grasp.copy()
    above[2, 3] = standoff
    return grasp, above


@dataclass(frozen=True)
class Reference:
    """Reference poses ``(N, 4, 4)``, gripper states ``(N,)`` (0 open, 1 closed), the time step,
    and the index of the first sample of each of the eight segments."""

    poses: Array
    gripper: Array
    dt: float
    starts: tuple[int, ...]

    def rows(self) -> Array:
        """The capstone's trajectory CSV rows ``(r11, r12, r13, r21, ..., r33, px, py, pz, gripper)``."""
        R = self.poses[:, :3, :3].reshape(-1, 9)
        return np.column_stack([R, self.poses[:, :3, 3], self.gripper])


def _duration(Xa: Array, Xb: Array, v_max: float, w_max: float, dt: float) -> float:
    dp = float(np.linalg.norm(Xb[:3, 3] - Xa[:3, 3]))
    cos_a = (np.trace(Xa[:3, :3].T @ Xb[:3, :3]) - 1) / 2
    da = float(np.arccos(np.clip(cos_a, -1, 1)))
    T = max(dp / v_max, da / w_max, 1.0)
    return float(np.ceil(T / dt - 1e-9) * dt)


def reference_trajectory(
    T_se_initial: ArrayLike,
    T_sc_initial: ArrayLike,
    T_sc_final: ArrayLike,
    T_ce_grasp: ArrayLike,
    T_ce_standoff: ArrayLike,
    dt: float = 0.01,
    method: str = "screw",
    v_max: float = 0.25,
    w_max: float = 0.5,
    gripper_time: float = 1.0,
) -> Reference:
    """The eight-segment gripper reference of the capstone (quintic time scaling per segment;
    each segment lasts ``max(1 s, distance / v_max, angle / w_max)``, the gripper closing and
    opening ``gripper_time`` >= 0.625 s in place).

    Examples
    --------
    >>> import numpy as np, mrkit.mobile.pick_place as pp
    >>> g, s = pp.grasp_poses()
    >>> ref = pp.reference_trajectory(pp.T_SE_INITIAL, pp.cube_pose(1, 0, 0), pp.cube_pose(0, -1, -np.pi / 2), g, s)
    >>> ref.rows().shape[1], len(ref.starts)
    (13, 8)
    >>> bool(np.allclose(ref.poses[ref.starts[2]], pp.cube_pose(1, 0, 0) @ g))   # grasp reached
    True
    """
    if not (dt > 0 and np.isfinite(dt)):
        raise InvalidInputError(f"dt: expected a finite value > 0, got {dt}")
    if gripper_time < 0.625:
        raise InvalidInputError(
            f"gripper_time: the gripper needs at least 0.625 s, got {gripper_time}"
        )
    if method not in ("screw", "cartesian"):
        raise InvalidInputError(f"method: expected 'screw' or 'cartesian', got {method!r}")
    fn = tr.screw_trajectory if method == "screw" else tr.cartesian_trajectory
    X0 = np.asarray(T_se_initial, float)
    Tsc_i, Tsc_f = np.asarray(T_sc_initial, float), np.asarray(T_sc_final, float)
    G, S = np.asarray(T_ce_grasp, float), np.asarray(T_ce_standoff, float)
    waypoints = [
        X0,
        Tsc_i @ S,
        Tsc_i @ G,
        Tsc_i @ G,
        Tsc_i @ S,
        Tsc_f @ S,
        Tsc_f @ G,
        Tsc_f @ G,
        Tsc_f @ S,
    ]
    grip = [0, 0, 1, 1, 1, 1, 0, 0]
    poses: list[Array] = []
    gripper: list[float] = []
    starts = []
    for k in range(8):
        Xa, Xb = waypoints[k], waypoints[k + 1]
        T = gripper_time if k in (2, 6) else _duration(Xa, Xb, v_max, w_max, dt)
        n = int(round(T / dt))
        t = np.arange(n) * dt
        starts.append(len(poses))
        poses.extend(fn(Xa, Xb, tr.quintic(T), t).poses)
        gripper.extend([float(grip[k])] * n)
    poses.append(waypoints[-1])
    gripper.append(float(grip[-1]))
    return Reference(np.array(poses), np.array(gripper), dt, tuple(starts))


@dataclass(frozen=True)
class PickPlaceRun:
    """A closed-loop run: the robot rows ``(N, 13)`` (phi, x, y, J1..J5, W1..W4, gripper), the
    ``X_err`` log ``(N - 1, 6)``, the reference and the actual gripper poses ``(N, 4, 4)``."""

    configs: Array
    X_err: Array
    reference: Reference
    poses: Array

    def error_at(self, index: int) -> tuple[float, float]:
        """(position error in m, rotation error in rad) between the actual and reference gripper
        poses at sample ``index``."""
        A, B = self.poses[index], self.reference.poses[index]
        dp = float(np.linalg.norm(A[:3, 3] - B[:3, 3]))
        cos_a = (np.trace(A[:3, :3].T @ B[:3, :3]) - 1) / 2
        return dp, float(np.arccos(np.clip(cos_a, -1, 1)))

    def write_csv(self, outdir: str | Path) -> list[Path]:
        """Write ``robot.csv`` (the CoppeliaSim scene's 13 columns), ``X_err.csv`` and
        ``reference.csv`` (the trajectory rows) into ``outdir``; returns the paths."""
        out = Path(outdir)
        out.mkdir(parents=True, exist_ok=True)
        files = [out / "robot.csv", out / "X_err.csv", out / "reference.csv"]
        for path, rows in zip(files, (self.configs, self.X_err, self.reference.rows())):
            np.savetxt(path, rows, delimiter=",", fmt="%.10g")
        return files


def run(
    cube_initial: Sequence[float] = (1.0, 0.0, 0.0),
    cube_final: Sequence[float] = (0.0, -1.0, -np.pi / 2),
    Kp: Any = 6.0,
    Ki: Any = 9.0,
    config0: ArrayLike | None = None,
    *,
    robot: MobileManipulator | None = None,
    T_se_initial: ArrayLike = T_SE_INITIAL,
    grasp: tuple[ArrayLike, ArrayLike] | None = None,
    dt: float = 0.01,
    max_speed: float | None = 30.0,
    method: str = "screw",
    pinv_tol: float = 1e-3,
    progress: Callable[[int, int], None] | None = None,
) -> PickPlaceRun:
    """Generate the reference and track it from ``config0`` (12-vector; default
    :data:`DEFAULT_CONFIG0`, 0.47 m and 39 deg from the reference start) with
    :func:`feedback_control` and ``next_state``, speeds clipped to ``max_speed``. The default gains
    ``Kp = 6, Ki = 9`` place both poles of the error dynamics ``s^2 + Kp s + Ki`` at -3 (a small
    ``Ki`` relative to ``Kp`` leaves a slow pole near ``-Ki / Kp``).

    Examples
    --------
    >>> import mrkit.mobile.pick_place as pp
    >>> r = pp.run()
    >>> r.configs.shape[1]
    13
    >>> dp, da = r.error_at(r.reference.starts[6] - 1)   # gripper at the goal, before opening
    >>> dp < 1e-3 and da < 1e-3
    True
    """
    yb = robot if robot is not None else youbot()
    cfg = np.array(DEFAULT_CONFIG0 if config0 is None else config0, dtype=float)
    if cfg.shape != (yb.config_size,):
        raise InvalidInputError(f"config0: expected ({yb.config_size},), got {cfg.shape}")
    g, s = grasp if grasp is not None else grasp_poses()
    ref = reference_trajectory(
        T_se_initial, cube_pose(*cube_initial), cube_pose(*cube_final), g, s, dt=dt, method=method
    )
    N = ref.poses.shape[0]
    configs = np.empty((N, cfg.size + 1))
    poses = np.empty((N, 4, 4))
    X_err = np.empty((N - 1, 6))
    integral = np.zeros(6)
    for k in range(N):
        X = yb.T_se(cfg)
        configs[k, :-1], configs[k, -1], poses[k] = cfg, ref.gripper[k], X
        if k == N - 1:
            break
        r = feedback_control(
            X,
            ref.poses[k],
            ref.poses[k + 1],
            Kp,
            Ki,
            dt,
            integral,
            robot=yb,
            config=cfg,
            pinv_tol=pinv_tol,
        )
        integral, X_err[k] = r.integral, r.X_err
        assert r.controls is not None
        cfg = yb.next_state(cfg, r.controls, dt, max_speed)
        if progress is not None:
            progress(k + 1, N - 1)
    return PickPlaceRun(configs, X_err, ref, poses)


def plot_error(result: PickPlaceRun, ax: Any = None) -> Any:
    """Plot the six components of ``X_err`` against time (matplotlib, imported here)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(8, 4))
    t = np.arange(result.X_err.shape[0]) * result.reference.dt
    labels = ["$\\omega_x$", "$\\omega_y$", "$\\omega_z$", "$v_x$", "$v_y$", "$v_z$"]
    for i in range(6):
        ax.plot(t, result.X_err[:, i], label=labels[i])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("$X_{err}$")
    ax.set_title("youBot pick and place: end-effector error")
    ax.legend(ncol=3, fontsize="small")
    ax.grid(True, alpha=0.3)
    return ax
