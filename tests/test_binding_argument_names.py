"""Regression tests: the compiled bindings name the user's argument for real-number parameters
(``convert::real``), for the arrays of ``OpenChain.simulate`` and for the names and paths of the
URDF functions; ``RobotDescription`` goes through ``mrkit._args`` (issue 14, fuzz findings).
"""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr
from mrkit import robots, urdf
from mrkit.description import RobotDescription

TH = np.array([0.1, -0.2, 0.3, -0.4, 0.5, -0.6])
BAD_REALS = [
    (None, TypeError),
    ("abc", TypeError),
    (b"1", TypeError),
    (True, TypeError),
    (1 + 1j, TypeError),
    (np.complex128(1.0), TypeError),
    (np.ones(2), TypeError),
    (np.array([1.0]), TypeError),
    ({"a": 1}, TypeError),
    (10**400, ValueError),
]


@pytest.fixture(scope="module")
def ur5() -> mrkit.OpenChain:
    return robots.ur5()


def _calls(ur5: mrkit.OpenChain):
    T = ur5.fk(TH)
    tau = np.zeros((3, 6))
    return {
        "tol": lambda x: ur5.rank(TH, tol=x),
        "tol_orientation": lambda x: ur5.ik(T, TH, tol_orientation=x),
        "tol_position": lambda x: ur5.ik(T, TH, tol_position=x),
        "timeout": lambda x: ur5.ik(T, TH, timeout=x),
        "dt": lambda x: ur5.simulate(TH, np.zeros(6), tau, x),
        "Tf": lambda x: mr.CubicTimeScaling(x, 0.5),
    }


@pytest.mark.parametrize("arg", ["tol", "tol_orientation", "tol_position", "timeout", "dt", "Tf"])
@pytest.mark.parametrize("bad, err", BAD_REALS)
def test_real_parameters_name_the_argument(ur5, arg, bad, err):
    if bad is None and arg in ("tol", "timeout"):
        pytest.skip("None is the default (no limit / the default tolerance)")
    with pytest.raises(err, match=f"^{arg}: expected a"):
        _calls(ur5)[arg](bad)


@pytest.mark.parametrize(
    "arg, value",
    [("tol", 1e-6), ("dt", 0.01), ("Tf", 2.0), ("timeout", 5.0), ("tol_position", 1e-8)],
)
def test_real_parameters_accept_numpy_scalars_and_0d_arrays_as_the_float(ur5, arg, value):
    f = _calls(ur5)[arg]
    ref = f(value)
    for same in (np.float64(value), np.array(value), np.float32(value)):
        got = f(same)
        if arg in ("tol", "Tf"):
            assert got == f(float(np.float64(same)))
        elif arg == "dt":
            np.testing.assert_array_equal(got[0], f(float(np.float64(same)))[0])
        else:
            assert got.converged == ref.converged
    if arg == "Tf":  # ints are durations too
        assert f(2) == ref


def test_simulate_names_theta0_dtheta0_tau_and_f_tip(ur5):
    tau = np.zeros((3, 6))
    with pytest.raises(ValueError, match=r"^theta0: expected \(6,\)"):
        ur5.simulate(TH[:5], np.zeros(6), tau, 0.01)
    with pytest.raises(TypeError, match="^dtheta0: "):
        ur5.simulate(TH, "x", tau, 0.01)
    with pytest.raises(ValueError, match=r"^tau: expected \(N, 6\)"):
        ur5.simulate(TH, np.zeros(6), np.zeros((3, 5)), 0.01)
    with pytest.raises(
        ValueError, match=r"^f_tip: expected \(0, 6\) wrenches, one row per row of tau"
    ):
        ur5.simulate(TH, np.zeros(6), np.zeros((0, 6)), 0.01, f_tip=np.zeros((3, 6)))
    # the drop-in keeps the reference's names
    d = robots.description("ur5")
    with pytest.raises(ValueError, match="^thetalist: "):
        mr.ForwardDynamicsTrajectory(
            TH[:5],
            np.zeros(6),
            tau,
            [0, 0, -9.8],
            np.zeros((3, 6)),
            d.Mlist,
            d.Glist,
            d.Slist,
            0.01,
            1,
        )


@pytest.mark.parametrize("arg", ["robot_name", "base_link", "tip_link", "link_names"])
@pytest.mark.parametrize("bad", [b"x", 1.5, np.ones(3), object()])
def test_to_urdf_names_are_strings_naming_the_argument(ur5, arg, bad):
    with pytest.raises(TypeError, match=f"^{arg}: "):
        ur5.to_urdf(**{arg: bad})
    if arg != "link_names":
        with pytest.raises(TypeError, match=f"^{arg}: "):
            urdf.to_urdf(ur5, **{arg: bad})


def test_to_urdf_link_names_refuses_one_string_and_none_means_the_defaults(ur5):
    with pytest.raises(
        TypeError, match="^link_names: expected a sequence of link names, got one string"
    ):
        ur5.to_urdf(link_names="abc")
    assert ur5.to_urdf(robot_name=None) == ur5.to_urdf()
    xml = ur5.to_urdf(link_names=[f"l{i}" for i in range(6)], base_link="b", tip_link="t")
    assert 'link name="l3"' in xml and 'link name="b"' in xml and 'link name="t"' in xml


@pytest.mark.parametrize("bad", [None, b"<robot/>", 1.5, np.ones(3), print])
def test_urdf_readers_name_path_or_xml(bad):
    for f in (urdf.load_urdf, urdf.read_urdf_text, mrkit.OpenChain.from_urdf):
        with pytest.raises(TypeError, match="^path_or_xml: expected URDF text or the path"):
            f(bad)
    with pytest.raises(ValueError, match="^path_or_xml: 'no such file' is neither"):
        urdf.load_urdf("no such file")


def test_load_urdf_link_names_are_strings():
    xml = urdf.to_urdf(robots.planar_2r_point_masses())
    for arg in ("base_link", "tip_link"):
        with pytest.raises(TypeError, match=f"^{arg}: expected a link name"):
            urdf.load_urdf(xml, **{arg: b"x"})


def test_robot_description_names_its_arrays():
    d = robots.description("ur5")
    with pytest.raises(TypeError, match="^M: "):
        RobotDescription("r", "abc", d.Slist)
    with pytest.raises(TypeError, match="^Glist: "):
        RobotDescription("r", d.M, d.Slist, d.Mlist, {"a": 1})
    with pytest.raises(ValueError, match=r"^Slist: expected \(6, n\)"):
        RobotDescription("r", d.M, np.ones(3))
    with pytest.raises(ValueError, match=r"^Mlist: expected \(6, 4, 4\) for the 5 joints of Slist"):
        RobotDescription("r", d.M, d.Slist[:, :5], d.Mlist, d.Glist[:5])
    # inputs are copied, not aliased
    M = d.M.copy()
    r = RobotDescription("r", M, d.Slist)
    M[0, 0] = 5.0
    assert r.M[0, 0] == d.M[0, 0]
