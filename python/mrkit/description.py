"""``RobotDescription``: a serial robot in the book's raw terms (M, Slist, Mlist, Glist, joints).

This is what URDF import (:func:`mrkit.urdf.load_urdf`) and the built-in robots
(:mod:`mrkit.robots`) produce: the product-of-exponentials description of chapter 4 (home
configuration ``M`` of the end-effector frame and space screw axes ``Slist`` as columns) and,
when the masses are known, the link frames ``Mlist`` (``M_{i-1,i}``, frame {i} at the centre of
mass of link i) and spatial inertias ``Glist`` (``G_i`` in {i}, (omega, v) order) of section 8.3,
together with joint names, types and limits. ``to_mr()`` hands the lists to the drop-in functions
of :mod:`mrkit.modern_robotics` (or to the reference package); ``chain()`` builds an
:class:`mrkit.OpenChain`; ``to_urdf()`` writes a URDF.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core
from .errors import InvalidInputError

__all__ = ["RobotDescription"]

F64 = NDArray[np.float64]


def _vec(x: ArrayLike | None, n: int, default: float, name: str) -> F64:
    if x is None:
        return np.full(n, default)
    a = np.asarray(x, dtype=np.float64).reshape(-1)
    if a.shape != (n,):
        raise InvalidInputError(f"{name}: expected ({n},) values, one per joint, got {a.shape}")
    if np.isnan(a).any():
        raise InvalidInputError(f"{name}: contains NaN")
    return a


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """A serial chain: ``M`` (4, 4), ``Slist`` (6, n), optional ``Mlist`` (n+1, 4, 4) and
    ``Glist`` (n, 6, 6), joint names, types (``"revolute"``, ``"continuous"``, ``"prismatic"``)
    and limits (``lower``, ``upper``, ``velocity``, ``effort``; ±inf where not given).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.description import RobotDescription
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> robot = RobotDescription("1R", M, np.array([[0, 0, 1, 0, 0, 0.0]]).T)
    >>> robot.dof, robot.joint_types, robot.has_dynamics
    (1, ('continuous',), False)
    """

    name: str
    M: F64
    Slist: F64
    Mlist: F64 | None = None
    Glist: F64 | None = None
    joint_names: tuple[str, ...] = ()
    joint_types: tuple[str, ...] = ()
    lower: F64 = field(default_factory=lambda: np.zeros(0))
    upper: F64 = field(default_factory=lambda: np.zeros(0))
    velocity: F64 = field(default_factory=lambda: np.zeros(0))
    effort: F64 = field(default_factory=lambda: np.zeros(0))
    link_names: tuple[str, ...] = ()
    source: str = ""

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        M = _args.array("M", self.M, finite=False).copy()
        S = _args.array("Slist", self.Slist, finite=False).copy()
        if S.ndim == 1 and S.size % 6 == 0:
            S = S.reshape(6, -1)
        if M.shape != (4, 4):
            raise InvalidInputError(f"M: expected (4, 4), got {M.shape}")
        if S.ndim != 2 or S.shape[0] != 6:
            raise InvalidInputError(
                f"Slist: expected (6, n) with screw axes as columns, got {S.shape}"
            )
        n = S.shape[1]
        set_(self, "M", M)
        set_(self, "Slist", S)
        if (self.Mlist is None) != (self.Glist is None):
            raise InvalidInputError("Mlist and Glist: give both or neither")
        if self.Mlist is not None and self.Glist is not None:
            Ml = _args.array("Mlist", self.Mlist, finite=False).copy()
            Gl = _args.array("Glist", self.Glist, finite=False).copy()
            if Ml.shape != (n + 1, 4, 4):
                raise InvalidInputError(
                    f"Mlist: expected ({n + 1}, 4, 4) for the {n} joints of Slist, got {Ml.shape}"
                )
            if Gl.shape != (n, 6, 6):
                raise InvalidInputError(
                    f"Glist: expected ({n}, 6, 6) for the {n} joints of Slist, got {Gl.shape}"
                )
            set_(self, "Mlist", Ml)
            set_(self, "Glist", Gl)
        kinds = []
        for i in range(n):
            kinds.append("prismatic" if np.allclose(S[:3, i], 0.0) else "revolute")
        names = tuple(self.joint_names) or tuple(f"joint{i + 1}" for i in range(n))
        if len(names) != n:
            raise InvalidInputError(f"joint_names: expected {n} names, got {len(names)}")
        set_(self, "joint_names", names)
        set_(self, "lower", _vec(self.lower if len(self.lower) else None, n, -math.inf, "lower"))
        set_(self, "upper", _vec(self.upper if len(self.upper) else None, n, math.inf, "upper"))
        set_(
            self,
            "velocity",
            _vec(self.velocity if len(self.velocity) else None, n, math.inf, "velocity"),
        )
        set_(self, "effort", _vec(self.effort if len(self.effort) else None, n, math.inf, "effort"))
        types = tuple(self.joint_types)
        if not types:
            types = tuple(
                "revolute"
                if k == "revolute" and (np.isfinite(lo) or np.isfinite(up))
                else ("continuous" if k == "revolute" else k)
                for k, lo, up in zip(kinds, self.lower, self.upper)
            )
        if len(types) != n:
            raise InvalidInputError(f"joint_types: expected {n} types, got {len(types)}")
        for i, (t, k) in enumerate(zip(types, kinds)):
            if (t == "prismatic") != (k == "prismatic") or t not in (
                "revolute",
                "continuous",
                "prismatic",
            ):
                raise InvalidInputError(
                    f"joint_types[{i}]: {t!r} does not match the screw axis (a {k} joint)"
                )
        set_(self, "joint_types", types)
        links = tuple(self.link_names) or tuple(f"link{i + 1}" for i in range(n))
        if len(links) != n:
            raise InvalidInputError(f"link_names: expected {n} names, got {len(links)}")
        set_(self, "link_names", links)

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return int(self.Slist.shape[1])

    @property
    def has_dynamics(self) -> bool:
        """Whether link frames and spatial inertias are known."""
        return self.Glist is not None

    def to_mr(self) -> tuple[F64, F64, F64, F64]:
        """``(M, Slist, Mlist, Glist)`` for the drop-in functions (``FKinSpace``,
        ``InverseDynamics``, ``MassMatrix``, ...). Raises ``ValueError`` for a kinematics-only
        robot."""
        if self.Mlist is None or self.Glist is None:
            raise InvalidInputError(
                f"{self.name}: this robot has no mass properties (Mlist and Glist); only its "
                "kinematics (M, Slist) is known"
            )
        return self.M.copy(), self.Slist.copy(), self.Mlist.copy(), self.Glist.copy()

    def chain(self) -> Any:
        """The robot as an :class:`mrkit.OpenChain` (with inertias when known, joint names and
        limits)."""
        from .chain import OpenChain

        return OpenChain(
            self.M,
            self.Slist,
            self.Mlist,
            self.Glist,
            joint_limits=np.column_stack([self.lower, self.upper]),
            joint_names=list(self.joint_names),
            velocity_limits=self.velocity,
            effort_limits=self.effort,
        )

    def to_urdf(
        self, robot_name: str | None = None, base_link: str = "base_link", tip_link: str = "tip"
    ) -> str:
        """A URDF document of the robot (needs ``Mlist`` and ``Glist``; see
        :func:`mrkit.urdf.to_urdf`)."""
        M, S, Ml, Gl = self.to_mr()
        return _core.mr_to_urdf(
            M,
            S,
            Ml,
            Gl,
            list(self.joint_names),
            self.lower.tolist(),
            self.upper.tolist(),
            self.velocity.tolist(),
            self.effort.tolist(),
            list(self.link_names),
            robot_name or self.name or "mrkit_robot",
            base_link,
            tip_link,
        )
