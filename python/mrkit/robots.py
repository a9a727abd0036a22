"""The robots of *Modern Robotics* and of its practice exercises, one call away.

Each factory returns a ready :class:`mrkit.OpenChain` (with inertias where the source gives
masses, joint names and limits); ``description(name, **params)`` returns the underlying
:class:`mrkit.description.RobotDescription` (``M``, ``Slist``, ``Mlist``, ``Glist``, names,
limits and the source), whose ``.to_mr()`` hands the lists to the drop-in functions and
``.to_urdf()`` writes a URDF.
Lengths are in metres unless a factory says otherwise; screw axes are the space-frame axes at the
home configuration (book eq. 4.14). Kinematics-only robots say so: their chains' dynamics calls and their descriptions' ``to_mr()``
raise a ``ValueError`` naming the missing mass properties. Sources and verification: docs/robots.md.

Examples
--------
>>> import numpy as np, modern_robotics as mr
>>> from mrkit import robots
>>> ur5 = robots.ur5()
>>> T = ur5.fk([0, -np.pi / 2, 0, 0, np.pi / 2, 0])
>>> np.round(T[:3, 3], 3).tolist()      # book Example 4.5
[0.095, 0.109, 0.988]
>>> bool(np.allclose(T, mr.FKinSpace(ur5.M, ur5.Slist, [0, -np.pi / 2, 0, 0, np.pi / 2, 0])))
True
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import Any

import numpy as np

from . import _args, se3
from .chain import OpenChain
from .description import RobotDescription
from .errors import InvalidInputError

__all__ = [
    "ur5",
    "wam7",
    "iiwa",
    "kinova4",
    "sawyer",
    "da_vinci_arm",
    "rpr_planar",
    "pick_and_place",
    "wam_dressing",
    "planar_2r_point_masses",
    "rp_robot",
    "ALL",
    "DESCRIPTIONS",
    "description",
]


def _lengths(**params: Any) -> list[float]:
    """Dimensions as Python floats (finite reals: offsets may be negative)."""
    return [_args.real(k, v) for k, v in params.items()]


def _masses(**params: Any) -> list[float]:
    """Masses and scalar inertias as Python floats (finite, non-negative)."""
    return [_args.nonnegative(k, v) for k, v in params.items()]


def _T(R=None, p=(0.0, 0.0, 0.0)) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    T[:3, 3] = p
    return T


def _rev(w, q) -> np.ndarray:
    """Revolute screw axis (w, -w x q) through point q (book section 4.1.1)."""
    w = np.asarray(w, dtype=float)
    return np.concatenate([w, -np.cross(w, np.asarray(q, dtype=float))])


def _pri(v) -> np.ndarray:
    return np.concatenate([np.zeros(3), np.asarray(v, dtype=float)])


def _mlist(frames: list[np.ndarray], M: np.ndarray) -> np.ndarray:
    """Mlist (M_{i-1,i}) from the home frames M_{0,i} of the links and the end-effector M."""
    out, prev = [], np.eye(4)
    for F in [*frames, M]:
        out.append(np.linalg.solve(prev, F))
        prev = F
    return np.array(out)


def _ur5(W1=0.109, W2=0.082, L1=0.425, L2=0.392, H1=0.089, H2=0.095) -> RobotDescription:
    """Universal Robots UR5, 6R (book Example 4.5, Figure 4.5), with dynamics.

    Kinematics: the book's dimensions (m) W1 = 0.109, W2 = 0.082, L1 = 0.425, L2 = 0.392,
    H1 = 0.089, H2 = 0.095. Masses and rotational inertias: the UR5 values distributed with the
    Modern Robotics software (course capstone and the reference library's examples), link masses
    3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg, with the link frames {i} of that model placed on
    the book's geometry (centres of mass 0.28 m along link 2 and 0.25 m along link 3, the
    shoulder offset 0.13585 m and elbow offset 0.1197 m of the real arm).
    """
    W1, W2, L1, L2, H1, H2 = _lengths(W1=W1, W2=W2, L1=L1, L2=L2, H1=H1, H2=H2)
    M = _T([[-1, 0, 0], [0, 0, 1], [0, 1, 0]], [L1 + L2, W1 + W2, H1 - H2])
    S = np.array(
        [
            _rev([0, 0, 1], [0, 0, 0]),
            _rev([0, 1, 0], [0, 0, H1]),
            _rev([0, 1, 0], [L1, 0, H1]),
            _rev([0, 1, 0], [L1 + L2, 0, H1]),
            _rev([0, 0, -1], [L1 + L2, W1, 0]),
            _rev([0, 1, 0], [L1 + L2, 0, H1 - H2]),
        ]
    ).T
    Ry = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0.0]])
    Rf = np.diag([-1.0, 1.0, -1.0])
    shoulder, elbow = 0.13585, 0.1197
    frames = [
        _T(None, [0, 0, H1]),
        _T(Ry, [0.28, shoulder, H1]),
        _T(Ry, [L1 + 0.25, shoulder - elbow, H1]),
        _T(Rf, [L1 + L2, shoulder - elbow, H1]),
        _T(Rf, [L1 + L2, W1, H1]),
        _T(Rf, [L1 + L2, W1, H1 - H2]),
    ]
    G = [
        (0.010267495893, 0.010267495893, 0.00666, 3.7),
        (0.22689067591, 0.22689067591, 0.0151074, 8.393),
        (0.049443313556, 0.049443313556, 0.004095, 2.275),
        (0.111172755531, 0.111172755531, 0.21942, 1.219),
        (0.111172755531, 0.111172755531, 0.21942, 1.219),
        (0.0171364731454, 0.0171364731454, 0.033822, 0.1879),
    ]
    Glist = np.array([np.diag([a, b, c, m, m, m]) for a, b, c, m in G])
    names = ("shoulder_pan", "shoulder_lift", "elbow", "wrist_1", "wrist_2", "wrist_3")
    return RobotDescription(
        "ur5",
        M,
        S,
        _mlist(frames, M),
        Glist,
        joint_names=names,
        source="Lynch & Park, Example 4.5 (kinematics); Modern Robotics UR5 mass model",
    )


def _wam7(L1=0.55, L2=0.3, L3=0.06, W1=0.045) -> RobotDescription:
    """Barrett WAM 7R (book Example 4.6, Figure 4.9), kinematics only.

    Home: the arm points straight up along z_s; the end-effector frame is aligned with {s} at
    height L1 + L2 + L3. Joint axes 1, 3, 5, 7 along z, 2, 4, 6 along y; joint 4 is offset by W1
    along x (elbow offset). Body axes B_i as in Example 4.6; S_i = [Ad_M] B_i.
    """
    L1, L2, L3, W1 = _lengths(L1=L1, L2=L2, L3=L3, W1=W1)
    M = _T(None, [0, 0, L1 + L2 + L3])
    B = np.array(
        [
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L1 + L2 + L3, 0, 0],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L2 + L3, 0, W1],
            [0, 0, 1, 0, 0, 0],
            [0, 1, 0, L3, 0, 0],
            [0, 0, 1, 0, 0, 0],
        ],
        dtype=float,
    ).T
    return RobotDescription(
        "wam7", M, se3.adjoint(M) @ B, source="Lynch & Park, Example 4.6 (kinematics only)"
    )


def _iiwa(L1=0.34, L2=0.4, L3=0.4, L4=0.15) -> RobotDescription:
    """KUKA LBR iiwa 7R (practice exercises 4.1 and 5.1, Figure 4.1), kinematics only.

    {s} at the base with y_s out of the page, {b} aligned with {s} at the end-effector,
    L1 + L2 + L3 + L4 above it. Axes 1, 3, 5, 7 along z_s (coincident at home), 2, 4, 6 along
    x_s at heights L1, L1 + L2, L1 + L2 + L3. Dimensions of exercise 5.1 (m).
    """
    L1, L2, L3, L4 = _lengths(L1=L1, L2=L2, L3=L3, L4=L4)
    M = _T(None, [0, 0, L1 + L2 + L3 + L4])
    z, x = [0, 0, 1], [1, 0, 0]
    S = np.array(
        [
            _rev(z, [0, 0, 0]),
            _rev(x, [0, 0, L1]),
            _rev(z, [0, 0, 0]),
            _rev(x, [0, 0, L1 + L2]),
            _rev(z, [0, 0, 0]),
            _rev(x, [0, 0, L1 + L2 + L3]),
            _rev(z, [0, 0, 0]),
        ]
    ).T
    return RobotDescription("iiwa", M, S, source="Practice exercises 4.1 and 5.1 (kinematics only)")


def _kinova4() -> RobotDescription:
    """KINOVA ultra-lightweight 4-dof arm (practice exercise 4.2, Figure 4.2), kinematics only.

    Axes 1 and 4 along y, 2 and 3 along z, through (0, 0, 0), (0, 0.2755, 0), (0, 0.6855, 0),
    (0, 0.9928, -0.0098) m; {b} aligned with {s} at (0, 0.9928, -0.0098).
    """
    M = _T(None, [0, 0.9928, -0.0098])
    y, z = [0, 1, 0], [0, 0, 1]
    S = np.array(
        [
            _rev(y, [0, 0, 0]),
            _rev(z, [0, 0.2755, 0]),
            _rev(z, [0, 0.6855, 0]),
            _rev(y, [0, 0.9928, -0.0098]),
        ]
    ).T
    return RobotDescription("kinova4", M, S, source="Practice exercise 4.2 (kinematics only)")


def _sawyer() -> RobotDescription:
    """Rethink Sawyer 7R (practice exercise 4.3, Figure 4.4), kinematics only.

    Home as in the top view of Figure 4.4, the arm horizontal at the height of joint 2
    (0.317 m); joint axes and points (m) from the exercise's solution: joint 1 along z through
    the origin, joints 2, 4, 6 along y, -y, y through x = 0.08387, 0.48387, 0.88387, joints 3,
    5, 7 along x through y = 0.1925, 0.024, 0.1603; {b} at (1.0039, 0.1603, 0.317) with
    x_b = y_s, y_b = z_s, z_b = x_s.
    """
    h = 0.317
    M = _T([[0, 0, 1], [1, 0, 0], [0, 1, 0]], [1.0039, 0.1603, h])
    x, y = [1, 0, 0], [0, 1, 0]
    S = np.array(
        [
            _rev([0, 0, 1], [0, 0, 0]),
            _rev(y, [0.08387, 0, h]),
            _rev(x, [0, 0.1925, h]),
            _rev([0, -1, 0], [0.48387, 0, h]),
            _rev(x, [0, 0.024, h]),
            _rev(y, [0.88387, 0, h]),
            _rev(x, [0, 0.1603, h]),
        ]
    ).T
    return RobotDescription("sawyer", M, S, source="Practice exercise 4.3 (kinematics only)")


def _da_vinci_arm() -> RobotDescription:
    """One da Vinci Xi arm modelled as a 6R serial chain (practice exercise 4.4, Figure 4.6),
    kinematics only. Dimensions from the exercise's solution, converted from cm to m: {b}
    aligned with {s} at (0.10, 0, 0.90); axes 1, 2, 6 along z through x = 0, 0.12, 0.10 (m),
    axis 3 along x at height 0.45, axes 4, 5 along -x at heights 0.75, 0.50."""
    M = _T(None, [0.10, 0, 0.90])
    S = np.array(
        [
            _rev([0, 0, 1], [0, 0, 0]),
            _rev([0, 0, 1], [0.12, 0, 0]),
            _rev([1, 0, 0], [0, 0, 0.45]),
            _rev([-1, 0, 0], [0, 0, 0.75]),
            _rev([-1, 0, 0], [0, 0, 0.50]),
            _rev([0, 0, 1], [0.10, 0, 0]),
        ]
    ).T
    return RobotDescription("da_vinci_arm", M, S, source="Practice exercise 4.4 (kinematics only)")


def _rpr_planar() -> RobotDescription:
    """The planar RPR robot of practice exercise 5.3 (Figure 5.1), kinematics only, in the
    figure's length units, with {s} chosen to coincide with {b} at the configuration shown
    (so M = I and the screw axes are the body axes there). Joints 1 and 3 rotate about x_b
    through q1 = (0, -5, -7) and q3 = (0, -1, -3); joint 2 slides along (q3 - q1)/|q3 - q1|."""
    q1, q3 = np.array([0, -5.0, -7.0]), np.array([0, -1.0, -3.0])
    d = (q3 - q1) / np.linalg.norm(q3 - q1)
    S = np.array([_rev([1, 0, 0], q1), _pri(d), _rev([1, 0, 0], q3)]).T
    return RobotDescription(
        "rpr_planar", np.eye(4), S, source="Practice exercise 5.3 (kinematics only)"
    )


def _pick_and_place() -> RobotDescription:
    """The pick-and-place arm of practice exercise 5.4 (Figure 5.2), kinematics only.

    Joints: prismatic along z, revolute about z through the origin, revolute about z through
    x = 0.15 m, prismatic along x, prismatic along -z, revolute about z through x = 0.40 m. {b}
    is aligned with {s}, 0.07 m above it, at x = 0.40 m (the printed M has a typo: its (3, 3)
    entry is 1, not 0).
    """
    M = _T(None, [0.40, 0, 0.07])
    z = [0, 0, 1]
    S = np.array(
        [
            _pri(z),
            _rev(z, [0, 0, 0]),
            _rev(z, [0.15, 0, 0]),
            _pri([1, 0, 0]),
            _pri([0, 0, -1]),
            _rev(z, [0.40, 0, 0]),
        ]
    ).T
    return RobotDescription(
        "pick_and_place", M, S, source="Practice exercise 5.4 (kinematics only)"
    )


def _wam_dressing(arm: str = "right", Dx=0.3, Dz=0.3) -> RobotDescription:
    """One WAM arm of the dressing assistant of practice exercise 6.3 (Figure 6.3), in the world
    frame {w}; kinematics only. Each arm is :func:`wam7`; the right arm's base is at
    (-Dx, 0, Dz) turned by pi about z_w (this reproduces the exercise's printed M), the left
    arm's base, mounted symmetrically, at (+Dx, 0, Dz) aligned with {w}."""
    w = _wam7()
    arm = _args.choice("arm", arm, ("left", "right"))
    Dx, Dz = _lengths(Dx=Dx, Dz=Dz)
    if arm == "right":
        base = _T(np.diag([-1.0, -1.0, 1.0]), [-Dx, 0, Dz])
    elif arm == "left":
        base = _T(None, [Dx, 0, Dz])
    else:
        raise InvalidInputError(f"arm: expected 'left' or 'right', got {arm!r}")
    return RobotDescription(
        f"wam_dressing_{arm}",
        base @ w.M,
        se3.adjoint(base) @ w.Slist,
        source="Practice exercise 6.3 (kinematics only)",
    )


def _planar_2r_point_masses(L1=1.0, L2=1.0, m1=1.0, m2=1.0) -> RobotDescription:
    """The planar 2R arm with point masses at the link ends (book section 8.1, Figure 8.2,
    practice exercises 8.2 and 8.11), with dynamics.

    Joints about z through (0, 0, 0) and (L1, 0, 0); frame {i} at the point mass m_i (the end of
    link i), G_i = diag(0, 0, 0, m_i, m_i, m_i); the end-effector frame {3} coincides with {2}
    (exercise 8.11). Gravity acts along -y: use g = (0, -9.81, 0).
    """
    L1, L2 = _lengths(L1=L1, L2=L2)
    m1, m2 = _masses(m1=m1, m2=m2)
    M = _T(None, [L1 + L2, 0, 0])
    S = np.array([_rev([0, 0, 1], [0, 0, 0]), _rev([0, 0, 1], [L1, 0, 0])]).T
    frames = [_T(None, [L1, 0, 0]), _T(None, [L1 + L2, 0, 0])]
    Glist = np.array([np.diag([0, 0, 0, m, m, m]) for m in (m1, m2)], dtype=float)
    return RobotDescription(
        "planar_2r",
        M,
        S,
        _mlist(frames, M),
        Glist,
        source="Lynch & Park section 8.1; practice exercises 8.2, 8.11",
    )


def _rp_robot(m1=1.0, L1=1.0, I1=0.1, m2=1.0, I2=0.1) -> RobotDescription:
    """The RP robot of practice exercise 8.1 (Figure 8.1) in a vertical plane, with dynamics.

    Joint 1 rotates about z (out of the page) at the origin; joint 2 slides along the arm, x at
    home. Link 1's centre of mass is L1 from joint 1; link 2's centre of mass is theta_2 from
    joint 1 (at the origin when theta_2 = 0). The scalar inertias I1, I2 about z are those of
    planar laminae: I_xx = I_yy = I/2, I_zz = I (only I_zz acts in planar motion). The
    end-effector frame is link 2's centre of mass. Gravity acts along -y: g = (0, -9.81, 0).
    """
    (L1,) = _lengths(L1=L1)
    m1, m2 = (_args.positive(k, v) for k, v in (("m1", m1), ("m2", m2)))
    I1, I2 = _masses(I1=I1, I2=I2)
    M = np.eye(4)
    S = np.array([_rev([0, 0, 1], [0, 0, 0]), _pri([1, 0, 0])]).T
    frames = [_T(None, [L1, 0, 0]), np.eye(4)]
    Glist = np.array([np.diag([I / 2, I / 2, I, m, m, m]) for m, I in ((m1, I1), (m2, I2))])
    return RobotDescription(
        "rp_robot", M, S, _mlist(frames, M), Glist, source="Practice exercise 8.1"
    )


#: The description of every built-in robot by name (each callable with its defaults).
DESCRIPTIONS: dict[str, Callable[..., RobotDescription]] = {
    "ur5": _ur5,
    "wam7": _wam7,
    "iiwa": _iiwa,
    "kinova4": _kinova4,
    "sawyer": _sawyer,
    "da_vinci_arm": _da_vinci_arm,
    "rpr_planar": _rpr_planar,
    "pick_and_place": _pick_and_place,
    "wam_dressing": _wam_dressing,
    "planar_2r_point_masses": _planar_2r_point_masses,
    "rp_robot": _rp_robot,
}


def description(name: str, *args: Any, **params: Any) -> RobotDescription:
    """The :class:`~mrkit.description.RobotDescription` of a built-in robot: its lists
    (``M``, ``Slist``, ``Mlist``, ``Glist``), joint names and limits, and ``source``.

    Examples
    --------
    >>> from mrkit import robots
    >>> robots.description("ur5").source.startswith("Lynch & Park")
    True
    """
    if not isinstance(name, str):
        raise TypeError(f"name: expected the name of a built-in robot, got {type(name).__name__}")
    try:
        describe = DESCRIPTIONS[name]
    except KeyError:
        raise InvalidInputError(
            f"name: no built-in robot {name!r}; known: {sorted(DESCRIPTIONS)}"
        ) from None
    return describe(*args, **params)


def _ready(describe: Callable[..., RobotDescription]) -> Callable[..., OpenChain]:
    """The public factory: the same parameters and docstring, returning the OpenChain."""

    @functools.wraps(describe)
    def make(*args: Any, **kwargs: Any) -> OpenChain:
        d = describe(*args, **kwargs)
        chain: OpenChain = d.chain()
        return chain

    # wraps() copied the description's annotations; the factory returns the chain.
    make.__annotations__ = {**describe.__annotations__, "return": "OpenChain"}
    return make


ur5 = _ready(_ur5)
wam7 = _ready(_wam7)
iiwa = _ready(_iiwa)
kinova4 = _ready(_kinova4)
sawyer = _ready(_sawyer)
da_vinci_arm = _ready(_da_vinci_arm)
rpr_planar = _ready(_rpr_planar)
pick_and_place = _ready(_pick_and_place)
wam_dressing = _ready(_wam_dressing)
planar_2r_point_masses = _ready(_planar_2r_point_masses)
rp_robot = _ready(_rp_robot)

#: Every built-in robot's factory by name (each returns an OpenChain).
ALL: dict[str, Callable[..., OpenChain]] = {name: _ready(f) for name, f in DESCRIPTIONS.items()}
