# Type stubs of the compiled module mrkit._core (checked by `python -m mypy.stubtest mrkit._core`).
# One section per binding file of crates/mrkit-py/src; keep each section next to its marker.

from typing import Any

import numpy as np
from typing_extensions import disjoint_base
from numpy.typing import ArrayLike, NDArray

__version__: str

# ---- lie.rs (chapter 3) ----
def so3_exp(omega: ArrayLike) -> NDArray[np.float64]: ...
def so3_log(r: ArrayLike) -> NDArray[np.float64]: ...
def se3_exp(twist: ArrayLike) -> NDArray[np.float64]: ...
def se3_log(t: ArrayLike) -> NDArray[np.float64]: ...

# ---- spatial.rs (chapter 3) ----

# ---- chain.rs, kinematics.rs (chapters 4 to 6): OpenChain ----
@disjoint_base
class OpenChain:
    @staticmethod
    def _from_mr(
        M: ArrayLike,
        Slist: ArrayLike,
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
    ) -> OpenChain: ...
    @property
    def dof(self) -> int: ...
    # ---- urdf.rs methods ----
    @staticmethod
    def _from_urdf(xml: str, base_link: str | None = None, tip_link: str | None = None) -> OpenChain: ...
    @staticmethod
    def _from_description(
        M: ArrayLike,
        Slist: ArrayLike,
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
        joint_names: list[str] | None = None,
        lower: list[float] | None = None,
        upper: list[float] | None = None,
        velocity: list[float] | None = None,
        effort: list[float] | None = None,
    ) -> OpenChain: ...
    def to_urdf(
        self,
        robot_name: str = "mrkit_robot",
        link_names: list[str] | None = None,
        base_link: str = "base_link",
        tip_link: str = "tip",
    ) -> str: ...
    def _joint_table(self) -> dict[str, list[Any]]: ...
    def _mr_lists(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | None, NDArray[np.float64] | None]: ...
    # ---- kinematics.rs methods ----

    # ---- dynamics.rs methods ----

    # ---- trajectory.rs / control.rs methods ----

# ---- dynamics.rs free functions (chapter 8) ----

# ---- trajectory.rs (chapter 9) ----

# ---- control.rs (chapter 11) ----

# ---- urdf.rs (URDF import and export) ----
def urdf_to_mr(xml: str, base_link: str | None = None, tip_link: str | None = None) -> dict[str, Any]: ...
def mr_to_urdf(
    M: ArrayLike,
    Slist: ArrayLike,
    Mlist: ArrayLike,
    Glist: ArrayLike,
    joint_names: list[str] | None = None,
    lower: list[float] | None = None,
    upper: list[float] | None = None,
    velocity: list[float] | None = None,
    effort: list[float] | None = None,
    link_names: list[str] | None = None,
    robot_name: str = "mrkit_robot",
    base_link: str = "base_link",
    tip_link: str = "tip",
) -> str: ...
