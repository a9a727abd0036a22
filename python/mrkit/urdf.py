"""URDF import and export for serial chains (the XML is read in the Rust core).

:func:`load_urdf` reads a URDF (a path or the XML text) and extracts the serial chain between two
links of its tree in the book's description (:class:`mrkit.description.RobotDescription`):

- ``{s}`` is the frame of ``base_link`` (default: the root link); the end-effector frame is the
  frame of ``tip_link`` (default: the deepest leaf below the base, counted in movable joints; a
  ``ValueError`` lists the candidates when two leaves are equally deep);
- revolute, continuous and prismatic joints become screw axes ``S_i`` at the zero configuration;
  fixed joints are folded into the link transforms;
- body i is the child link of movable joint i plus every link rigidly attached to it through
  fixed joints (on the chain, branching off it, or below the tip: a gripper, a flange); their
  masses and inertias are combined as Pinocchio does;
- frame {i} of ``Mlist`` is at body i's centre of mass with the axes of the URDF frame of joint
  i's child link, and ``G_i = diag(I_i, m_i 1)`` is expressed in it ((omega, v) order);
- links behind movable joints that are not on the chain (fingers, the arm beyond the chosen tip,
  other branches of a tree) are left out, and so is what is attached to the base (it does not
  move). Meshes are never read.

Malformed XML, a joint naming a missing link, loops, floating/planar joints on the chain, NaN
values and a tip that is not below the base raise ``ValueError`` naming the element. A chain with
mimic joints is a :class:`mrkit.MimicChain` (``MimicChain.from_urdf``): ``load_urdf`` and
``OpenChain.from_urdf`` refuse it, since its joints are not independent coordinates. Visual,
collision, material and other elements are never read, so an empty ``<texture/>`` or a missing
mesh does not stop an import.

:func:`to_urdf` writes a URDF that loads back to the same kinematics and dynamics.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Union

from . import _core
from .description import RobotDescription
from .errors import InvalidInputError

__all__ = ["load_urdf", "to_urdf", "read_urdf_text"]

PathOrXml = Union[str, "os.PathLike[str]"]


def read_urdf_text(path_or_xml: PathOrXml) -> str:
    """The XML text: ``path_or_xml`` itself when it looks like XML (starts with ``<``), else the
    contents of the file it names."""
    if isinstance(path_or_xml, str) and path_or_xml.lstrip().startswith("<"):
        return path_or_xml
    if not isinstance(path_or_xml, (str, os.PathLike)):
        raise TypeError(
            "path_or_xml: expected URDF text or the path of a URDF file, got "
            f"{type(path_or_xml).__name__}"
        )
    p = Path(path_or_xml)
    if not p.is_file():
        raise InvalidInputError(
            f"path_or_xml: {str(path_or_xml)!r} is neither URDF text nor an existing file"
        )
    return p.read_text(encoding="utf-8")


def _link_name(name: str, x: Any) -> None:
    """A link name argument is None (the default) or a string."""
    if x is not None and not isinstance(x, str):
        raise TypeError(f"{name}: expected a link name (str) or None, got {type(x).__name__}")


def _chain_dict(
    path_or_xml: PathOrXml, base_link: str | None, tip_link: str | None
) -> dict[str, Any]:
    """The chain as the core's dict (with the mimic coupling)."""
    _link_name("base_link", base_link)
    _link_name("tip_link", tip_link)
    return dict(_core.urdf_to_mr(read_urdf_text(path_or_xml), base_link, tip_link))


def _uncoupled_dict(
    path_or_xml: PathOrXml, base_link: str | None, tip_link: str | None
) -> dict[str, Any]:
    """:func:`_chain_dict`, refusing a chain with mimic joints (its joints are not its
    coordinates, so ``M, Slist`` cannot describe it)."""
    d = _chain_dict(path_or_xml, base_link, tip_link)
    if d["coupled"]:
        names, coords = d["joint_names"], d["coordinate_names"]
        i = next(
            i
            for i, c in enumerate(d["mimic_coordinate"])
            if names[i] != coords[c]
            or d["mimic_multiplier"][i] != 1.0
            or d["mimic_offset"][i] != 0.0
        )
        raise InvalidInputError(
            f"joint '{names[i]}': a mimic joint is on the chain (it follows "
            f"'{coords[d['mimic_coordinate'][i]]}'), so its joints are not independent "
            "coordinates; load it with mrkit.MimicChain.from_urdf"
        )
    return d


def load_urdf(
    path_or_xml: PathOrXml, base_link: str | None = None, tip_link: str | None = None
) -> RobotDescription:
    """Load the serial chain from ``base_link`` to ``tip_link`` of a URDF.

    Returns a :class:`~mrkit.description.RobotDescription` with ``M``, ``Slist``, ``Mlist``,
    ``Glist``, joint names/types/limits and the child link name of each joint;
    ``.chain()`` makes an :class:`mrkit.OpenChain` of it and ``.to_mr()`` gives the lists for the
    drop-in functions.

    Examples
    --------
    >>> from mrkit.urdf import load_urdf
    >>> xml = '''<robot name="arm">
    ...   <link name="base"/>
    ...   <link name="upper"><inertial><origin xyz="0.5 0 0"/><mass value="2"/>
    ...     <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
    ...   <link name="hand"/>
    ...   <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    ...     <axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="3"/></joint>
    ...   <joint name="wrist" type="fixed"><parent link="upper"/><child link="hand"/>
    ...     <origin xyz="1 0 0"/></joint>
    ... </robot>'''
    >>> robot = load_urdf(xml)
    >>> robot.joint_names, robot.link_names, robot.joint_types
    (('shoulder',), ('upper',), ('revolute',))
    >>> robot.M[:3, 3].tolist(), robot.Slist[:, 0].tolist()
    ([1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    >>> robot.Mlist[0][:3, 3].tolist(), float(robot.Glist[0][3, 3])
    ([0.5, 0.0, 0.0], 2.0)
    """
    d = _uncoupled_dict(path_or_xml, base_link, tip_link)
    return RobotDescription(
        name=d["robot_name"],
        M=d["M"],
        Slist=d["Slist"],
        Mlist=d["Mlist"],
        Glist=d["Glist"],
        joint_names=tuple(d["joint_names"]),
        joint_types=tuple(d["joint_types"]),
        lower=d["lower"],
        upper=d["upper"],
        velocity=d["velocity"],
        effort=d["effort"],
        link_names=tuple(d["link_names"]),
        source=f"URDF chain {d['base_link']} -> {d['tip_link']}",
    )


def to_urdf(
    robot: Any,
    path: str | os.PathLike[str] | None = None,
    *,
    robot_name: str | None = None,
    base_link: str = "base_link",
    tip_link: str = "tip",
) -> str:
    """Write a URDF of ``robot``: a :class:`~mrkit.description.RobotDescription`, an
    :class:`mrkit.OpenChain` with inertias, or a tuple ``(M, Slist, Mlist, Glist)``.

    URDF link i's frame has the orientation of the book's {i} and its origin on joint i's axis;
    the inertial origin is the centre of mass; a massless ``tip_link`` carries the end-effector
    frame. :func:`load_urdf` of the result gives the same forward kinematics and dynamics.
    Returns the XML text, also written to ``path`` when given.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.urdf import load_urdf, to_urdf
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> S = np.array([[0, 0, 1, 0, 0, 0.0]]).T
    >>> Mlist = np.array([np.eye(4), M]); Mlist[0][0, 3] = 0.5; Mlist[1][0, 3] = 0.5
    >>> Glist = np.array([np.diag([0.01, 0.1, 0.1, 2, 2, 2.0])])
    >>> back = load_urdf(to_urdf((M, S, Mlist, Glist)))
    >>> np.allclose(back.M, M), np.allclose(back.Glist, Glist), back.joint_types
    (True, True, ('continuous',))
    """
    for name, x in (("robot_name", robot_name), ("base_link", base_link), ("tip_link", tip_link)):
        if not isinstance(x, str) and not (x is None and name == "robot_name"):
            raise TypeError(f"{name}: expected a string, got {type(x).__name__}")
    if isinstance(robot, tuple):
        M, S, Ml, Gl = robot
        robot = RobotDescription(robot_name or "mrkit_robot", M, S, Ml, Gl)
    if isinstance(robot, RobotDescription):
        xml = robot.to_urdf(robot_name, base_link, tip_link)
    elif isinstance(robot, _core.OpenChain):
        xml = robot.to_urdf(robot_name or "mrkit_robot", None, base_link, tip_link)
    else:
        raise TypeError(
            "robot: expected a RobotDescription, an OpenChain or (M, Slist, Mlist, Glist), "
            f"got {type(robot).__name__}"
        )
    if path is not None:
        Path(path).write_text(xml, encoding="utf-8")
    return xml
