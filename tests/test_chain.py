"""OpenChain construction, properties, round trips and bad input (issue 3, items 1 and 7)."""

import pickle

import numpy as np
import pytest

import mrkit
from kinematics_robots import iiwa, ur5

# The reference's 3-joint example (FKinSpace docstring): revolute, prismatic, helical-free
M3 = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]], float)
S3 = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]], float).T
B3 = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]], float).T


def test_from_mr_properties_and_body_axes():
    c = mrkit.OpenChain.from_mr(M3, S3, allow_pitch=True)
    assert isinstance(c, mrkit.OpenChain)
    assert c.dof == 3
    assert c.joint_types == ["revolute", "prismatic", "revolute"]
    np.testing.assert_array_equal(c.M, M3)
    np.testing.assert_array_equal(c.Slist, S3)
    # B_i = Ad_{M^-1} S_i: the reference example's Blist (hand-given in its docstring)
    np.testing.assert_allclose(c.Blist, B3, atol=1e-15)
    assert c.joint_names == ["joint1", "joint2", "joint3"]
    assert c.link_names == ["base", "link1", "link2", "link3"]
    assert np.all(np.isinf(c.joint_limits))
    assert not c.has_dynamics and c.Mlist is None and c.Glist is None


def test_from_body_equals_from_mr():
    a = mrkit.OpenChain.from_mr(M3, S3, allow_pitch=True)
    b = mrkit.OpenChain.from_body(M3, B3, allow_pitch=True)
    np.testing.assert_allclose(b.Slist, a.Slist, atol=1e-15)
    assert isinstance(b, mrkit.OpenChain)


def test_from_axes_builds_screws_from_axis_and_point():
    # UR5, Example 4.5: the book's printed space screw axes
    W1, L1, L2, H1, H2 = 0.109, 0.425, 0.392, 0.089, 0.095
    S = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, -H1, 0, 0],
            [0, 1, 0, -H1, 0, L1],
            [0, 1, 0, -H1, 0, L1 + L2],
            [0, 0, -1, -W1, L1 + L2, 0],
            [0, 1, 0, H2 - H1, 0, L1 + L2],
        ]
    ).T
    np.testing.assert_allclose(ur5().Slist, S, atol=1e-15)


def test_from_axes_prismatic_and_body_frame():
    M = np.eye(4)
    M[:3, 3] = [1.0, 2.0, 0.0]
    c = mrkit.OpenChain.from_axes(M, [[0, 0, 1], [1, 0, 0]], [[0, 0, 0], [9, 9, 9]], "RP")
    np.testing.assert_array_equal(c.Slist[:, 1], [0, 0, 0, 1, 0, 0])  # point ignored
    cb = mrkit.OpenChain.from_axes(M, [[0, 0, 1]], [[-1.0, -2.0, 0]], frame="body")
    # joint through {b}'s (-1,-2,0), i.e. {s}'s origin
    np.testing.assert_allclose(cb.Slist[:, 0], [0, 0, 1, 0, 0, 0], atol=1e-15)
    assert mrkit.OpenChain.from_axes(M, [[0, 0, 1]], joint_types=["prismatic"]).joint_types == [
        "prismatic"
    ]


def test_limits_names_and_to_mr_round_trip():
    lim = [[-1, 1], [0, 2], [-np.inf, np.inf]]
    c = mrkit.OpenChain.from_mr(
        M3,
        S3,
        allow_pitch=True,
        joint_limits=lim,
        joint_names=["a", "b", "c"],
        velocity_limits=[1, 2, 3],
    )
    np.testing.assert_array_equal(c.joint_limits, lim)
    np.testing.assert_array_equal(c.velocity_limits, [1, 2, 3])
    assert c.joint_names == ["a", "b", "c"]
    M, S, Ml, Gl = c.to_mr()
    assert Ml is None and Gl is None
    d = mrkit.OpenChain.from_mr(M, S, allow_pitch=True)
    np.testing.assert_array_equal(d.Slist, S3)


def test_dynamics_lists_kept():
    n = 2
    M = np.eye(4)
    M[0, 3] = 2
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], float).T
    Ml = np.array([np.eye(4)] * (n + 1))
    for k in range(n + 1):
        Ml[k][0, 3] = 0.5 if k == 0 else (1.0 if k < n else 0.5)
    Gl = np.array([np.diag([0.1, 0.1, 0.1, 1, 1, 1.0])] * n)
    c = mrkit.OpenChain.from_mr(M, S, Ml, Gl)
    assert c.has_dynamics
    M2, S2, Ml2, Gl2 = c.to_mr()
    np.testing.assert_array_equal(Ml2, Ml)
    np.testing.assert_array_equal(Gl2, Gl)


def test_pickle_and_repr():
    c = mrkit.OpenChain.from_mr(
        M3,
        S3,
        allow_pitch=True,
        joint_limits=[[-1, 1], [0, 2], [-3, 3]],
        joint_names=["a", "b", "c"],
    )
    d = pickle.loads(pickle.dumps(c))
    assert type(d) is mrkit.OpenChain
    assert d == c
    np.testing.assert_array_equal(d.joint_limits, c.joint_limits)
    assert repr(c) == "OpenChain(dof=3, joints='RPR', has_dynamics=False)"
    assert c != mrkit.OpenChain.from_mr(M3, S3, allow_pitch=True)


# ---- bad input (issue 3, item 7) ----


def test_screw_list_wrong_shape():
    with pytest.raises(
        ValueError, match=r"Slist: expected \(6, n\) with screw axes as columns, got \(7, 3\)"
    ):
        mrkit.OpenChain.from_mr(M3, np.zeros((7, 3)))


def test_screw_list_as_rows_gets_hint():
    with pytest.raises(ValueError, match=r"got \(3, 6\).*rows"):
        mrkit.OpenChain.from_mr(M3, S3.T)


def test_theta_wrong_length():
    c = ur5()
    with pytest.raises(ValueError, match=r"theta: expected \(\.\.\., 6\) joint values.*got \(5,\)"):
        c.fk(np.zeros(5))
    with pytest.raises(ValueError, match="theta"):
        c.jacobian_body(np.zeros((3, 7)))


def test_non_unit_axis():
    S = S3.copy()
    S[2, 0] = 2.0
    with pytest.raises(ValueError, match="Slist column 0.*unit"):
        mrkit.OpenChain.from_mr(M3, S)
    with pytest.raises(ValueError, match=r"axes\[1\]: expected a unit vector"):
        mrkit.OpenChain.from_axes(np.eye(4), [[0, 0, 1], [0, 0, 2]])


def test_limits_lower_above_upper():
    with pytest.raises(ValueError, match="joint_limits.*joint 1.*lower limit 2 > upper limit 1"):
        mrkit.OpenChain.from_mr(M3, S3, allow_pitch=True, joint_limits=[[-1, 1], [2, 1], [0, 1]])
    with pytest.raises(ValueError, match=r"joint_limits: expected \(3, 2\)"):
        mrkit.OpenChain.from_mr(M3, S3, allow_pitch=True, joint_limits=[[-1, 1]])


def test_nan_inputs():
    c = ur5()
    T = c.fk(np.zeros(6))
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="T_target: contains NaN"):
        c.ik(T)
    with pytest.raises(ValueError, match="theta: contains NaN"):
        c.fk([0, 0, np.nan, 0, 0, 0])
    bad = M3.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="M: contains NaN"):
        mrkit.OpenChain.from_mr(bad, S3)


def test_helical_joint_needs_allow_pitch():
    with pytest.raises(ValueError, match="Slist column 2.*zero pitch.*allow_pitch"):
        mrkit.OpenChain.from_mr(M3, S3)


def test_not_a_transform():
    with pytest.raises(ValueError, match="M: not an element of SE"):
        mrkit.OpenChain.from_mr(2 * np.eye(4), S3)


def test_seven_joint_arm_builds():
    assert iiwa().dof == 7
