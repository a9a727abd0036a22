"""URDF import and export against Pinocchio, which parses the same files independently.

For each chain mrkit extracts (M, Slist, Mlist, Glist); the reference ``modern_robotics`` package
computes FK, Jacobians, inverse dynamics and the mass matrix from those lists, and the results
are compared with Pinocchio's on the same URDF at random configurations. Pinocchio orders twists
(v, omega) and gives continuous joints two configuration coordinates (cos, sin): both are
converted explicitly. For sub-chains of a tree, Pinocchio gets the URDF pruned to the links mrkit
keeps (the chain and what is rigidly attached to it), since mrkit leaves out links behind movable
joints off the chain.
"""

from __future__ import annotations

import glob
import math
import os
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import modern_robotics as ref
import numpy as np
import pytest

import mrkit
from mrkit import _core
from mrkit.urdf import load_urdf, to_urdf

pin = pytest.importorskip("pinocchio")

DATA = Path(__file__).parent / "data"
G = np.array([0.0, 0.0, -9.81])
TOL = 1e-10


def read(name: str) -> str:
    return (DATA / name).read_text()


# ---------------------------------------------------------------- helpers


def pruned(xml: str, base: str, tip: str, body_links: list[list[str]]) -> str:
    """The URDF reduced to the base-to-tip path and the links merged into the moving bodies."""
    root = ET.fromstring(xml)
    parent_of = {
        j.find("child").get("link"): j.find("parent").get("link") for j in root.findall("joint")
    }
    keep = {base}
    cur = tip
    while cur != base:
        keep.add(cur)
        cur = parent_of[cur]
    for links in body_links:
        keep.update(links)
    for el in list(root):
        if el.tag == "link" and el.get("name") not in keep:
            root.remove(el)
        elif el.tag == "joint" and (
            el.find("child").get("link") not in keep or el.find("parent").get("link") not in keep
        ):
            root.remove(el)
    return ET.tostring(root, encoding="unicode")


class PinChain:
    """Pinocchio's model of the pruned URDF, driven with mrkit's joint vector."""

    def __init__(self, xml: str, d: dict):
        self.model = pin.buildModelFromXML(
            pruned(xml, d["base_link"], d["tip_link"], d["body_links"])
        )
        self.data = self.model.createData()
        self.idx_q, self.idx_v, self.nq2 = [], [], []
        for name in d["joint_names"]:
            jid = self.model.getJointId(name)
            assert jid < self.model.njoints, name
            jm = self.model.joints[jid]
            self.idx_q.append(jm.idx_q)
            self.idx_v.append(jm.idx_v)
            self.nq2.append(jm.nq == 2)
        assert self.model.nv == len(d["joint_names"])
        self.tip = self.model.getFrameId(d["tip_link"])
        self.base = self.model.getFrameId(d["base_link"])

    def q(self, theta):
        q = pin.neutral(self.model)
        for t, iq, two in zip(theta, self.idx_q, self.nq2):
            if two:
                q[iq], q[iq + 1] = math.cos(t), math.sin(t)
            else:
                q[iq] = t
        return q

    def v(self, x):
        v = np.zeros(self.model.nv)
        v[self.idx_v] = x
        return v

    def fk(self, theta):
        pin.framesForwardKinematics(self.model, self.data, self.q(theta))
        return (self.data.oMf[self.base].inverse() * self.data.oMf[self.tip]).homogeneous

    def jacobians(self, theta):
        """(J_space, J_body) in the book's (omega, v) order and mrkit's joint order."""
        q = self.q(theta)
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        jw = pin.getFrameJacobian(self.model, self.data, self.tip, pin.ReferenceFrame.WORLD)
        jl = pin.getFrameJacobian(self.model, self.data, self.tip, pin.ReferenceFrame.LOCAL)
        # (6, nv); Pinocchio returns a one-column Jacobian as a (6,) vector
        sw = lambda J: np.vstack([J[3:], J[:3]]).reshape(6, -1)[:, self.idx_v]
        return sw(jw), sw(jl)

    def rnea(self, theta, dtheta, ddtheta):
        tau = pin.rnea(self.model, self.data, self.q(theta), self.v(dtheta), self.v(ddtheta))
        return tau[self.idx_v]

    def crba(self, theta):
        M = pin.crba(self.model, self.data, self.q(theta))
        M = np.triu(M) + np.triu(M, 1).T
        return M[np.ix_(self.idx_v, self.idx_v)]


def random_states(n, count=8, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        yield rng.uniform(-2, 2, n), rng.normal(size=n), rng.normal(size=n)


def check_against_pinocchio(xml: str, base=None, tip=None, tol=TOL):
    d = _core.urdf_to_mr(xml, base, tip)
    p = PinChain(xml, d)
    M, S, Ml, Gl = d["M"], d["Slist"], d["Mlist"], d["Glist"]
    n = S.shape[1]
    for theta, dtheta, ddtheta in random_states(n):
        T = ref.FKinSpace(M, S, theta)
        np.testing.assert_allclose(T, p.fk(theta), atol=tol, rtol=0)
        js, jb = p.jacobians(theta)
        np.testing.assert_allclose(ref.JacobianSpace(S, theta), js, atol=tol, rtol=0)
        B = ref.Adjoint(ref.TransInv(M)) @ S
        np.testing.assert_allclose(ref.JacobianBody(B, theta), jb, atol=tol, rtol=0)
        tau = ref.InverseDynamics(theta, dtheta, ddtheta, G, np.zeros(6), Ml, Gl, S)
        np.testing.assert_allclose(tau, p.rnea(theta, dtheta, ddtheta), atol=tol, rtol=0)
        np.testing.assert_allclose(
            ref.MassMatrix(theta, Ml, Gl, S), p.crba(theta), atol=tol, rtol=0
        )
    return d


def dynamics_agree(a, b, tol=1e-12, seed=1):
    """Same FK, space Jacobian, inverse dynamics and mass matrix for two (M, S, Ml, Gl)."""
    Ma, Sa, Mla, Gla = a
    Mb, Sb, Mlb, Glb = b
    n = Sa.shape[1]
    assert Sb.shape[1] == n
    for theta, dtheta, ddtheta in random_states(n, 5, seed):
        np.testing.assert_allclose(
            ref.FKinSpace(Ma, Sa, theta), ref.FKinSpace(Mb, Sb, theta), atol=tol, rtol=0
        )
        np.testing.assert_allclose(
            ref.JacobianSpace(Sa, theta), ref.JacobianSpace(Sb, theta), atol=tol, rtol=0
        )
        ta = ref.InverseDynamics(theta, dtheta, ddtheta, G, np.zeros(6), Mla, Gla, Sa)
        tb = ref.InverseDynamics(theta, dtheta, ddtheta, G, np.zeros(6), Mlb, Glb, Sb)
        np.testing.assert_allclose(ta, tb, atol=tol, rtol=0)
        np.testing.assert_allclose(
            ref.MassMatrix(theta, Mla, Gla, Sa),
            ref.MassMatrix(theta, Mlb, Glb, Sb),
            atol=tol,
            rtol=0,
        )


# ---------------------------------------------------------------- import vs Pinocchio


def test_mixed_joint_types_against_pinocchio():
    d = check_against_pinocchio(read("mixed.urdf"), tip="tool0")
    assert d["joint_names"] == ["j1", "j2", "j3", "j4"]
    assert d["joint_types"] == ["revolute", "prismatic", "continuous", "revolute"]
    # the fixed link on the chain, the gripper branch and the payload below the tip are merged;
    # the sensor arm behind a movable joint off the chain is not
    assert set(d["body_links"][2]) == {"link3", "link3b"}
    assert set(d["body_links"][3]) == {
        "link4",
        "gripper",
        "finger_left",
        "finger_right",
        "tool0",
        "payload",
    }
    assert not any("sensor_arm" in b for b in d["body_links"])
    assert d["body_links"][3][0] == "link4"


def test_mixed_merged_masses():
    d = _core.urdf_to_mr(read("mixed.urdf"), None, "tool0")
    masses = [g[3, 3] for g in d["Glist"]]
    np.testing.assert_allclose(
        masses, [3.2, 1.5, 2.0 + 0.7, 1.1 + 0.5 + 0.1 + 0.1 + 0.3], rtol=0, atol=1e-14
    )
    for g in d["Glist"]:
        # frame {i} at the centre of mass: block diagonal, symmetric positive definite
        np.testing.assert_array_equal(g[:3, 3:], 0.0)
        np.testing.assert_allclose(g, g.T, atol=0)
        assert np.linalg.eigvalsh(g).min() > 0


def test_limits_are_read():
    d = _core.urdf_to_mr(read("mixed.urdf"), None, "tool0")
    np.testing.assert_array_equal(d["lower"], [-2.5, -0.2, -np.inf, -1.7])
    np.testing.assert_array_equal(d["upper"], [2.5, 0.3, np.inf, 1.9])
    np.testing.assert_array_equal(d["velocity"], [2.1, 0.5, 3.0, 4.0])
    np.testing.assert_array_equal(d["effort"], [150, 400, 80, 30])


@pytest.mark.parametrize(
    "base,tip",
    [
        ("torso", "right_hand"),
        ("torso", "left_hand"),
        ("chest", "left_hand"),  # base link not the root
        ("torso", "head"),
        ("left_upper", "left_hand"),
    ],
)
def test_tree_sub_chains_against_pinocchio(base, tip):
    d = check_against_pinocchio(read("tree.urdf"), base, tip)
    assert d["base_link"] == base and d["tip_link"] == tip


def test_tree_chain_joints():
    d = _core.urdf_to_mr(read("tree.urdf"), None, "right_hand")
    assert d["joint_names"] == ["torso_yaw", "right_shoulder", "right_slide", "right_wrist"]
    assert d["joint_types"] == ["revolute", "revolute", "prismatic", "continuous"]
    # the other arm and the head hang behind movable joints off the chain: left out
    flat = {x for b in d["body_links"] for x in b}
    assert not flat & {"left_upper", "left_lower", "left_hand", "head"}


def test_default_tip_is_the_deepest_leaf():
    d = _core.urdf_to_mr(read("tree.urdf"), "left_upper", None)
    assert d["tip_link"] == "left_hand"
    assert d["joint_names"] == ["left_elbow", "left_wrist"]


# ---------------------------------------------------------------- real robots


def _erd_file(rel: str) -> str | None:
    for base in [sys.prefix, *sys.path]:
        hits = glob.glob(
            os.path.join(base, "**", "example-robot-data", "robots", rel), recursive=True
        )
        if hits:
            return hits[0]
    return None


@pytest.mark.parametrize(
    "rel,base,tip,n",
    [
        ("ur_description/urdf/ur5_robot.urdf", None, "tool0", 6),
        ("panda_description/urdf/panda.urdf", None, "panda_hand_tcp", 7),
        ("kinova_description/robots/kinova.urdf", None, "j2s6s200_end_effector", 6),
    ],
)
def test_example_robot_data(rel, base, tip, n):
    path = _erd_file(rel)
    if path is None:
        pytest.skip(f"example-robot-data ({rel}) is not installed")
    xml = Path(path).read_text()
    try:
        d = _core.urdf_to_mr(xml, base, tip)
    except ValueError as e:  # an ambiguous default tip is a documented error
        assert "ambiguous" in str(e)
        return
    if n is not None:
        assert d["Slist"].shape == (6, n)
    check_against_pinocchio(xml, base, tip, tol=1e-9)


def test_panda_default_tip_is_ambiguous():
    path = _erd_file("panda_description/urdf/panda.urdf")
    if path is None:
        pytest.skip("example-robot-data is not installed")
    with pytest.raises(ValueError, match="ambiguous.*panda_leftfinger.*panda_rightfinger"):
        load_urdf(path)
    with pytest.raises(ValueError, match="mimic"):
        load_urdf(path, tip_link="panda_rightfinger")


# ---------------------------------------------------------------- export round trip


@pytest.mark.parametrize("name,tip", [("mixed.urdf", "tool0"), ("tree.urdf", "right_hand")])
def test_round_trip(name, tip):
    robot = load_urdf(read(name), tip_link=tip)
    xml = to_urdf(robot)
    back = load_urdf(xml)
    dynamics_agree(robot.to_mr(), back.to_mr())
    assert back.joint_names == robot.joint_names
    assert back.joint_types == robot.joint_types
    assert back.link_names == robot.link_names
    for f in ("lower", "upper", "velocity", "effort"):
        np.testing.assert_array_equal(getattr(back, f), getattr(robot, f))
    # the written file is itself a URDF that Pinocchio reads to the same model
    check_against_pinocchio(xml)


def test_round_trip_of_general_spatial_inertias():
    """G_i given in frames away from the centre of mass (off-diagonal blocks) export correctly."""
    robot = load_urdf(read("mixed.urdf"), tip_link="tool0")
    M, S, Ml, Gl = robot.to_mr()
    rng = np.random.default_rng(3)
    Ml2, Gl2 = Ml.copy(), Gl.copy()
    for i in range(len(Gl)):
        X = ref.MatrixExp6(ref.VecTose3(rng.normal(size=6) * 0.3))  # T_{i, i'}
        Ml2[i] = Ml2[i] @ X
        Ml2[i + 1] = ref.TransInv(X) @ Ml2[i + 1]
        Ad = ref.Adjoint(X)
        Gl2[i] = Ad.T @ Gl2[i] @ Ad
    assert np.abs(Gl2[0][:3, 3:]).max() > 1e-3
    dynamics_agree((M, S, Ml, Gl), (M, S, Ml2, Gl2))  # the same robot
    back = load_urdf(to_urdf((M, S, Ml2, Gl2)))
    dynamics_agree((M, S, Ml, Gl), back.to_mr())


def test_reference_lists_export():
    """The reference's UR5 example lists (docstring of InverseDynamics) survive export."""
    ur5 = mrkit.robots.ur5()
    back = load_urdf(mr_xml := _core.mr_to_urdf(*ur5.to_mr()))
    assert "<robot" in mr_xml
    dynamics_agree(ur5.to_mr(), back.to_mr())
    check_against_pinocchio(mr_xml)


def test_openchain_wiring(tmp_path):
    path = DATA / "mixed.urdf"
    chain = mrkit.OpenChain.from_urdf(path, tip_link="tool0")
    assert chain.dof == 4
    table = chain._joint_table()
    assert table["names"] == ["j1", "j2", "j3", "j4"]
    assert table["types"] == ["revolute", "prismatic", "revolute", "revolute"]
    assert table["upper"][0] == 2.5 and table["upper"][2] == math.inf
    robot = load_urdf(path, tip_link="tool0")
    assert isinstance(chain, mrkit.OpenChain)
    for a, b in zip(chain.to_mr(), robot.to_mr()):
        np.testing.assert_allclose(a, b, atol=1e-15, rtol=0)
    out = tmp_path / "chain.urdf"
    xml = to_urdf(chain, out, robot_name="mixed_copy")
    assert out.read_text() == xml == chain.to_urdf("mixed_copy")
    dynamics_agree(robot.to_mr(), load_urdf(out).to_mr())


# ---------------------------------------------------------------- hostile input


MIXED = read("mixed.urdf")


@pytest.mark.parametrize(
    "xml,base,tip,match",
    [
        (MIXED[: len(MIXED) // 2], None, None, "malformed URDF"),
        ("not xml at all <", None, None, "malformed URDF"),
        ("<robot name='x'></robot>", None, None, "no <link>"),
        (
            MIXED.replace('<child link="link2"/>', '<child link="ghost"/>'),
            None,
            "tool0",
            "joint 'j2'.*'ghost' does not exist",
        ),
        (
            MIXED.replace('<parent link="link3b"/>', '<parent link="nowhere"/>'),
            None,
            "tool0",
            "joint 'j4'.*'nowhere' does not exist",
        ),
        (
            MIXED.replace('type="prismatic"', 'type="floating"'),
            None,
            "tool0",
            "joint 'j2'.*floating",
        ),
        (MIXED.replace('type="prismatic"', 'type="planar"'), None, "tool0", "joint 'j2'.*planar"),
        (MIXED.replace('type="prismatic"', 'type="telescopic"'), None, "tool0", "malformed"),
        (MIXED.replace('xyz="0.1 0 0.4"', 'xyz="0.1 NaN 0.4"'), None, "tool0", "joint 'j2'.*NaN"),
        (
            MIXED.replace('<mass value="1.5"/>', '<mass value="nan"/>'),
            None,
            "tool0",
            "link 'link2'.*NaN",
        ),
        (MIXED.replace('ixy="-0.001"', 'ixy="NaN"'), None, "tool0", "link 'link2'.*NaN"),
        (
            MIXED.replace('<mass value="1.5"/>', '<mass value="-1.5"/>'),
            None,
            "tool0",
            "link 'link2'.*negative mass",
        ),
        (
            MIXED.replace('<axis xyz="0 0.6 0.8"/>', '<axis xyz="0 0 0"/>'),
            None,
            "tool0",
            "joint 'j2'.*zero",
        ),
        (
            MIXED.replace('lower="-0.2" upper="0.3"', 'lower="NaN" upper="0.3"'),
            None,
            "tool0",
            "joint 'j2'.*NaN",
        ),
        (MIXED, "link4", "link1", "'link1' is not below base_link 'link4'"),
        (MIXED, "gripper", "tool0", "'tool0' is not below base_link 'gripper'"),
        (MIXED, "nope", None, "base_link: no link named 'nope'"),
        (MIXED, None, "nope", "tip_link: no link named 'nope'"),
        (MIXED, None, None, "ambiguous"),
        (read("tree.urdf"), None, None, "ambiguous.*left_hand, right_hand"),
        (
            MIXED.replace('<link name="link4">', '<link name="link3">'),
            None,
            "tool0",
            "link 'link3'.*duplicate",
        ),
        (MIXED.replace('name="j3"', 'name="j2"'), None, "tool0", "joint 'j2'.*duplicate"),
        # a second parent for a link (a closed loop)
        (
            MIXED.replace(
                "</robot>",
                '<joint name="loop" type="fixed"><parent link="link4"/>'
                '<child link="link1"/></joint></robot>',
            ),
            None,
            "tool0",
            "joint '(loop|j1)'.*parent joint",
        ),
        # a cycle detached from the root
        (
            MIXED.replace(
                "</robot>",
                '<link name="a"/><link name="b"/>'
                '<joint name="ab" type="fixed"><parent link="a"/><child link="b"/></joint>'
                '<joint name="ba" type="fixed"><parent link="b"/><child link="a"/></joint>'
                "</robot>",
            ),
            None,
            "tool0",
            "closed loop",
        ),
        (
            MIXED.replace("</robot>", '<link name="island"/></robot>'),
            None,
            "tool0",
            "several root links.*island",
        ),
    ],
)
def test_hostile_urdf_raises(xml, base, tip, match):
    with pytest.raises(ValueError, match=match):
        _core.urdf_to_mr(xml, base, tip)


def test_load_urdf_missing_file():
    with pytest.raises(ValueError, match="neither URDF text nor an existing file"):
        load_urdf("/no/such/robot.urdf")


def test_meshes_are_not_needed():
    # mixed.urdf names a mesh that does not exist anywhere
    assert "package://nowhere" in MIXED
    assert load_urdf(MIXED, tip_link="tool0").dof == 4


def test_export_rejects_bad_inertia():
    robot = load_urdf(MIXED, tip_link="tool0")
    M, S, Ml, Gl = robot.to_mr()
    Gl[1, 3, 3] += 1.0  # lower-right block no longer m * identity
    with pytest.raises(ValueError, match=r"Glist\[1\]"):
        to_urdf((M, S, Ml, Gl))
    with pytest.raises(ValueError, match="no mass properties"):
        mrkit.OpenChain.from_mr(M, S).to_urdf()


def test_imported_chain_keeps_link_names():
    chain = mrkit.OpenChain.from_urdf(DATA / "mixed.urdf", tip_link="tool0")
    assert chain.link_names == ["base_link", "link1", "link2", "link3", "link4"]
    assert load_urdf(chain.to_urdf()).link_names == ("link1", "link2", "link3", "link4")


# ---------------------------------------------------------------- what urdfdom tolerates (issue 13.2)

ARM = """<?xml version="1.0"?>
<robot name="arm" xmlns:xacro="http://www.ros.org/wiki/xacro">
  {top}
  <link name="base"/>
  <link name="upper">{inlink}<inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="3"/>{injoint}</joint>
</robot>"""


@pytest.mark.parametrize(
    "top, inlink, injoint",
    [
        # an empty <texture/> (icub.urdf, romeo_laas_small.urdf): urdf-rs refused it
        ('<material name="skin"><texture/></material>', "", ""),
        (
            "",
            '<visual><geometry><mesh filename="x.stl"/></geometry>'
            '<material name="m"><texture/></material></visual>',
            "",
        ),
        # a material without colour, visuals without geometry, several visuals and collisions
        ('<material name="grey"/>', "<visual/><visual><origin/></visual><collision/>", ""),
        # simulator and transmission extensions, xacro leftovers, comments, processing instructions
        (
            '<gazebo reference="upper"><material>Gazebo/Grey</material><plugin><a><b/></a></plugin>'
            '</gazebo><transmission name="t"><type>x</type></transmission><xacro:property name="p"/>'
            "<!-- a comment --><?pi data?>",
            "",
            "",
        ),
        # joint extras urdfdom reads and a kinematic import ignores
        (
            "",
            "",
            '<dynamics damping="0.1" friction="0"/><safety_controller k_velocity="1"/>'
            '<calibration rising="0.0"/>',
        ),
        # a document type declaration (never expanded)
        ("", "", ""),
    ],
)
def test_tolerated_forms_import(top, inlink, injoint):
    xml = ARM.format(top=top, inlink=inlink, injoint=injoint)
    if not (top or inlink or injoint):
        xml = xml.replace('<?xml version="1.0"?>', '<?xml version="1.0"?><!DOCTYPE robot>')
    robot = load_urdf(xml)
    assert robot.joint_names == ("shoulder",)
    np.testing.assert_allclose(robot.M[:3, 3], [0, 0, 0])
    assert float(robot.Glist[0][3, 3]) == 2.0
    check_against_pinocchio(xml)


def test_deeply_nested_xml_raises_instead_of_crashing():
    # issue 14: 15,000 levels overflowed the stack of the recursive parser
    xml = '<robot name="r">' + "<a>" * 20000 + "</a>" * 20000 + "</robot>"
    with pytest.raises(ValueError, match="nested deeper"):
        mrkit.OpenChain.from_urdf(xml)
    with pytest.raises(ValueError, match="malformed URDF"):
        mrkit.OpenChain.from_urdf("<robot>" * 100000)
    # entities are never expanded: an undefined one is malformed, not a billion laughs
    with pytest.raises(ValueError, match="malformed URDF"):
        load_urdf('<!DOCTYPE r [<!ENTITY a "aaaa">]><robot name="&a;"><link name="b"/></robot>')


def test_long_chains_import():
    """A 20,000-link chain (a 6 MB file): linear-time import, right kinematics."""
    n = 20000
    parts = ['<robot name="long"><link name="l0"/>']
    for i in range(1, n + 1):
        parts.append(
            f'<link name="l{i}"><inertial><mass value="1"/><inertia ixx="1" ixy="0" '
            f'ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>'
        )
        kind = "revolute" if i % 1000 == 0 else "fixed"
        parts.append(
            f'<joint name="j{i}" type="{kind}"><parent link="l{i - 1}"/>'
            f'<child link="l{i}"/><origin xyz="0 0 0.001"/><axis xyz="0 1 0"/></joint>'
        )
    parts.append("</robot>")
    d = _core.urdf_to_mr("".join(parts))
    assert d["Slist"].shape == (6, 20)
    np.testing.assert_allclose(d["M"][:3, 3], [0, 0, n * 0.001], rtol=1e-12)
    assert float(d["Glist"][0][3, 3]) == 1000.0  # links 1000..1999 make body 1


def test_export_refuses_names_xml_cannot_hold():
    chain = mrkit.OpenChain.from_urdf(DATA / "mixed.urdf", tip_link="tool0")
    with pytest.raises(ValueError, match="^robot_name: .*control character"):
        to_urdf(chain, robot_name="a\x00b")
    with pytest.raises(ValueError, match="^tip_link: "):
        chain.to_urdf("ok", None, "base_link", "t\x01")
    xml = to_urdf(chain, robot_name='a<&>"b')
    assert load_urdf(xml).name == 'a<&>"b'


def test_warning_and_strict_name_the_urdf_link():
    xml = MIXED.replace('ixx="0.05"', 'ixx="0.5"', 1)  # 0.5 > 0.06 + 0.03
    with pytest.warns(mrkit.PhysicallyImpossibleInertiaWarning, match=r"link '\w+'.*triangle"):
        mrkit.OpenChain.from_urdf(xml, tip_link="tool0")
    with pytest.raises(ValueError, match=r"\(link '\w+'\).*triangle"):
        mrkit.OpenChain.from_urdf(xml, tip_link="tool0", strict=True)


def test_massless_link_keeps_its_rotational_inertia():
    """URDF allows a zero mass with rotational inertia (a flywheel idealised); Pinocchio keeps
    it, and so does the import: the joint turning it needs torque."""
    xml = ARM.format(top="", inlink="", injoint="").replace(
        '<mass value="2"/>', '<mass value="0"/>'
    )
    d = check_against_pinocchio(xml)
    np.testing.assert_allclose(d["Glist"][0], np.diag([0.01, 0.1, 0.1, 0, 0, 0]), atol=1e-15)
    chain = mrkit.OpenChain.from_urdf(xml)
    np.testing.assert_allclose(chain.mass_matrix([0.3]), [[0.1]], atol=1e-15)
