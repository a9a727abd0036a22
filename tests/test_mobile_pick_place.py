"""The youBot pick-and-place capstone: reference trajectory, closed-loop run, CSVs and CLI."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import mrkit.mobile as mob
import mrkit.mobile.pick_place as pp
import mrkit.se3 as se3
from mrkit.cli import main

CUBE_I, CUBE_F = (1.0, 0.0, 0.0), (0.0, -1.0, -np.pi / 2)


@pytest.mark.parametrize("method", ["screw", "cartesian"])
def test_reference_segments(method: str) -> None:
    g, s = pp.grasp_poses()
    Ti, Tf = pp.cube_pose(*CUBE_I), pp.cube_pose(*CUBE_F)
    ref = pp.reference_trajectory(pp.T_SE_INITIAL, Ti, Tf, g, s, method=method)
    waypoints = [pp.T_SE_INITIAL, Ti @ s, Ti @ g, Ti @ g, Ti @ s, Tf @ s, Tf @ g, Tf @ g]
    for k, start in enumerate(ref.starts):
        np.testing.assert_allclose(ref.poses[start], waypoints[k], atol=1e-12)
    np.testing.assert_allclose(ref.poses[-1], Tf @ s, atol=1e-12)
    # gripper closes in segment 3 and opens in segment 7; closing and opening take >= 0.625 s
    st = ref.starts
    assert ref.gripper[: st[2]].max() == 0 and ref.gripper[st[2] : st[6]].min() == 1
    assert ref.gripper[st[6] :].max() == 0
    assert (st[3] - st[2]) * ref.dt >= 0.625 and (st[7] - st[6]) * ref.dt >= 0.625
    # the gripper holds still while closing; quintic scaling: samples move smoothly (no jumps)
    np.testing.assert_allclose(
        ref.poses[st[2] : st[3]], np.broadcast_to(Ti @ g, (st[3] - st[2], 4, 4)), atol=1e-12
    )
    steps = np.linalg.norm(np.diff(ref.poses[:, :3, 3], axis=0), axis=1)
    # peak quintic speed is 15/8 of the mean (v_max = 0.25 m/s on a straight Cartesian segment;
    # a screw segment's position curve is longer than the chord)
    bound = 0.25 * 1.875 * ref.dt * (1.0 if method == "cartesian" else 2.0)
    assert steps.max() < bound + 1e-9
    rows = ref.rows()
    assert rows.shape == (ref.poses.shape[0], 13)
    np.testing.assert_allclose(rows[5, :9].reshape(3, 3), ref.poses[5, :3, :3])


def test_closed_loop_grasps_and_places_within_1mm() -> None:
    yb = mob.youbot()
    X0 = yb.T_se(pp.DEFAULT_CONFIG0)
    err0 = se3.log(np.linalg.inv(X0) @ pp.T_SE_INITIAL)
    assert (
        np.linalg.norm(err0[:3]) > np.pi / 6
        and np.linalg.norm(X0[:3, 3] - pp.T_SE_INITIAL[:3, 3]) > 0.2
    )
    r = pp.run(CUBE_I, CUBE_F)
    assert r.configs.shape == (r.reference.poses.shape[0], 13)
    np.testing.assert_array_equal(r.configs[:, 12], r.reference.gripper)
    # the logged poses are T_se of the logged configurations
    np.testing.assert_allclose(r.poses[::97], yb.T_se(r.configs[::97, :12]), atol=1e-12)
    grasp, place = r.reference.starts[2], r.reference.starts[6] - 1
    for idx in (grasp, place):
        dp, da = r.error_at(idx)
        assert dp < 1e-3 and da < 1e-3
    # the gripper at the place sample holds the cube at its final pose: T_sc = T_se T_ce^-1
    g, _ = pp.grasp_poses()
    T_sc = r.poses[place] @ np.linalg.inv(g)
    np.testing.assert_allclose(T_sc[:3, 3], pp.cube_pose(*CUBE_F)[:3, 3], atol=1e-3)
    assert np.linalg.norm(r.X_err[0]) > 0.5 and np.abs(r.X_err[-200:]).max() < 1e-3


def test_cli_writes_csvs_and_plot(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    rc = main(
        [
            "youbot",
            "--cube-initial",
            "1,0.2,0.3",
            "--cube-final",
            "0.2,-1,-1.2",
            "--kp",
            "6",
            "--ki",
            "9",
            "--out",
            str(out),
        ]
    )
    assert rc == 0
    robot = np.loadtxt(out / "robot.csv", delimiter=",")
    assert robot.shape[1] == 13
    assert np.loadtxt(out / "X_err.csv", delimiter=",").shape == (robot.shape[0] - 1, 6)
    assert np.loadtxt(out / "reference.csv", delimiter=",").shape == (robot.shape[0], 13)
    assert (out / "X_err.png").stat().st_size > 1000
    text = capsys.readouterr().out
    assert "robot.csv" in text and "position error" in text
    mm = float(text.split("position error ")[1].split(" mm")[0])
    assert mm < 1.0


def test_bad_input() -> None:
    g, s = pp.grasp_poses()
    with pytest.raises(ValueError, match="dt"):
        pp.reference_trajectory(pp.T_SE_INITIAL, np.eye(4), np.eye(4), g, s, dt=-0.01)
    with pytest.raises(ValueError, match="method"):
        pp.reference_trajectory(pp.T_SE_INITIAL, np.eye(4), np.eye(4), g, s, method="spline")
    with pytest.raises(ValueError, match="gripper_time"):
        pp.reference_trajectory(pp.T_SE_INITIAL, np.eye(4), np.eye(4), g, s, gripper_time=0.1)
    with pytest.raises(ValueError, match="config0"):
        pp.run(config0=np.zeros(5))
    with pytest.raises(SystemExit):
        main(["youbot", "--cube-initial", "1,0", "--out", "x"])
