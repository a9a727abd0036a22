"""Every root-to-leaf chain of every URDF in example-robot-data that Pinocchio loads imports, and
agrees with Pinocchio (issue 13.2): forward kinematics and the space and body Jacobians to 1e-9,
and inverse dynamics (RNEA) and the mass matrix (CRBA) to 1e-9.

Pinocchio gets the URDF pruned to what mrkit keeps of the chain (the base-to-tip path and the
links rigidly attached to its moving bodies, see ``tests/test_urdf.py``), plus, for a mimic joint
whose leader is off the chain (a finger mimicking the other finger), the leader joint with its
child link made massless: mrkit leaves the leader's body out, and a massless body changes
nothing. Pinocchio models mimic joints (``mimic=True``: nq = nv = the independent joints, the
followers' Jacobian columns combined), so mrkit's ``MimicChain`` is compared with it coordinate
by coordinate. A ``<mimic>`` naming a joint that does not exist is dropped on both sides (mrkit
reads the joint as independent; Pinocchio refuses such a file with ``mimic=True``). Where
Pinocchio refuses the mimic model (a mimic joint whose parent joint is a mimic joint: romeo's
fingers), its model of all joints is used with the chain rule ``J G``, ``G^T tau(G dq, G ddq)``,
``G^T M G`` applied here.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest

import mrkit

pin = pytest.importorskip("pinocchio")

ROOT = Path(pin.__file__).resolve()
for _up in ROOT.parents:
    _cand = _up / "cmeel.prefix" / "share" / "example-robot-data" / "robots"
    if _cand.is_dir():
        ROBOTS = _cand
        break
else:  # pragma: no cover - example-robot-data is a test dependency
    ROBOTS = None

TOL = 1e-9
G = np.array([0.0, 0.0, -9.81])


def _files() -> list[str]:
    if ROBOTS is None:
        return []
    out = []
    for f in sorted(ROBOTS.rglob("*.urdf")):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                pin.buildModelFromUrdf(str(f))
        except Exception:
            continue
        out.append(str(f.relative_to(ROBOTS)))
    return out


FILES = _files()


def leaves(root: ET.Element) -> list[str]:
    parents = {j.find("parent").get("link") for j in root.findall("joint")}
    return [lk.get("name") for lk in root.findall("link") if lk.get("name") not in parents]


def pinocchio_xml(root: ET.Element, d: dict) -> str:
    """The URDF pruned to mrkit's chain, with off-chain mimic leaders kept massless."""
    joints = {j.get("name"): j for j in root.findall("joint")}
    parent_of = {
        j.find("child").get("link"): j.find("parent").get("link") for j in root.findall("joint")
    }
    keep = {d["base_link"]}
    cur = d["tip_link"]
    while cur != d["base_link"]:
        keep.add(cur)
        cur = parent_of[cur]
    for links in d["body_links"]:
        keep.update(links)
    massless = set()
    for name in d["coordinate_names"]:
        child = joints[name].find("child").get("link")
        if child not in keep:
            assert joints[name].find("parent").get("link") in keep, name
            keep.add(child)
            massless.add(child)
    root = ET.fromstring(ET.tostring(root))
    for el in list(root):
        if el.tag == "link" and el.get("name") not in keep:
            root.remove(el)
        elif el.tag == "link" and el.get("name") in massless:
            for inertial in el.findall("inertial"):
                el.remove(inertial)
        elif el.tag == "joint" and (
            el.find("child").get("link") not in keep or el.find("parent").get("link") not in keep
        ):
            root.remove(el)
        elif el.tag == "joint":
            m = el.find("mimic")
            if m is not None and m.get("joint") not in joints:
                el.remove(m)
    # Pinocchio wants a mimic leader built before its followers: put the leader joints first
    leaders = [el for el in root if el.tag == "joint" and el.get("name") in d["coordinate_names"]]
    for el in leaders:
        root.remove(el)
    for i, el in enumerate(leaders):
        root.insert(i, el)
    return ET.tostring(root, encoding="unicode")


class PinModel:
    """Pinocchio's model of the pruned URDF, driven with mrkit's coordinates."""

    def __init__(self, xml: str, chain: mrkit.MimicChain, d: dict):
        try:
            self.model = pin.buildModelFromXML(xml, mimic=True)
            names, self.G, self.b = chain.joint_names, None, None
        except ValueError:
            # Pinocchio 3 refuses a mimic joint whose parent joint is a mimic joint too (romeo's
            # three-phalanx fingers): its model of all joints, then the chain rule by hand
            self.model = pin.buildModelFromXML(xml)
            names, self.G, self.b = chain.full.joint_names, chain.G, chain.b
        self.data = self.model.createData()
        self.iq, self.iv, self.two = [], [], []
        for name in names:
            jm = self.model.joints[self.model.getJointId(name)]
            self.iq.append(jm.idx_q)
            self.iv.append(jm.idx_v)
            self.two.append(jm.nq == 2)
        if self.G is None:
            assert self.model.nv == chain.dof
        self.tip = self.model.getFrameId(d["tip_link"])
        self.base = self.model.getFrameId(d["base_link"])

    def q(self, theta):
        q = pin.neutral(self.model)
        for t, i, two in zip(theta, self.iq, self.two):
            if two:
                q[i], q[i + 1] = math.cos(t), math.sin(t)
            else:
                q[i] = t
        return q

    def v(self, x):
        v = np.zeros(self.model.nv)
        v[self.iv] = x
        return v

    def check(self, chain: mrkit.MimicChain, rng) -> None:
        k = chain.dof
        # chain rule for the fallback model of all joints: theta = G q + b
        Gm = np.eye(k) if self.G is None else self.G
        up = (lambda x: x) if self.G is None else (lambda x: self.G @ x)
        for _ in range(2):
            th, dth, ddth = rng.uniform(-1.5, 1.5, k), rng.normal(size=k), rng.normal(size=k)
            q = self.q(th if self.G is None else chain.expand(th))
            pin.framesForwardKinematics(self.model, self.data, q)
            oMb = self.data.oMf[self.base]
            T = (oMb.inverse() * self.data.oMf[self.tip]).homogeneous
            np.testing.assert_allclose(chain.fk(th), T, atol=TOL, rtol=0)
            if k == 0:  # Pinocchio's frame Jacobian of a model without joints crashes
                assert chain.jacobian_space(th).shape == (6, 0)
                continue
            pin.computeJointJacobians(self.model, self.data, q)
            pin.updateFramePlacements(self.model, self.data)
            Jw = pin.getFrameJacobian(self.model, self.data, self.tip, pin.ReferenceFrame.WORLD)
            Jl = pin.getFrameJacobian(self.model, self.data, self.tip, pin.ReferenceFrame.LOCAL)
            # (6, nv); a one-column Jacobian comes back as a (6,) vector
            sw = lambda J: np.vstack([J[3:], J[:3]]).reshape(6, -1)[:, self.iv]
            # mrkit's {s} is the base link; Pinocchio's world is the root: the same frame for
            # root-to-leaf chains
            np.testing.assert_allclose(chain.jacobian_space(th), sw(Jw) @ Gm, atol=TOL, rtol=0)
            np.testing.assert_allclose(chain.jacobian_body(th), sw(Jl) @ Gm, atol=TOL, rtol=0)
            if not chain.full.has_dynamics:
                continue
            tau = pin.rnea(self.model, self.data, q, self.v(up(dth)), self.v(up(ddth)))[self.iv]
            np.testing.assert_allclose(
                chain.inverse_dynamics(th, dth, ddth, g=G), Gm.T @ tau, atol=TOL, rtol=0
            )
            Mp = pin.crba(self.model, self.data, q)
            Mp = (np.triu(Mp) + np.triu(Mp, 1).T)[np.ix_(self.iv, self.iv)]
            np.testing.assert_allclose(chain.mass_matrix(th), Gm.T @ Mp @ Gm, atol=TOL, rtol=0)


@pytest.mark.skipif(not FILES, reason="example-robot-data is not installed")
@pytest.mark.parametrize("rel", FILES)
def test_every_chain_imports_and_agrees_with_pinocchio(rel):
    path = ROBOTS / rel
    xml = path.read_text()
    root = ET.fromstring(xml)
    rng = np.random.default_rng(len(rel))
    for leaf in leaves(root):
        with warnings.catch_warnings():
            # a few files hold inertias no rigid body has (romeo_small RShoulderYawLink breaks
            # the triangle inequality): they import with a warning
            warnings.simplefilter("ignore", mrkit.PhysicallyImpossibleInertiaWarning)
            chain = mrkit.MimicChain.from_urdf(xml, tip_link=leaf)
            d = mrkit.urdf._chain_dict(xml, None, leaf)
            if not d["coupled"]:
                plain = mrkit.OpenChain.from_urdf(xml, tip_link=leaf)
                assert plain.dof == chain.dof
        PinModel(pinocchio_xml(root, d), chain, d).check(chain, rng)


def test_the_sweep_covers_the_files_of_the_issue():
    if not FILES:
        pytest.skip("example-robot-data is not installed")
    count = sum(len(leaves(ET.parse(ROBOTS / f).getroot())) for f in FILES)
    assert count >= 720
