# Type stubs of the compiled module mrkit._core (checked by `python -m mypy.stubtest mrkit._core`).
# One section per binding file of crates/mrkit-py/src; keep each section next to its marker.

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
    # ---- kinematics.rs methods ----

    # ---- dynamics.rs methods ----

    # ---- trajectory.rs / control.rs methods ----

# ---- dynamics.rs free functions (chapter 8) ----

# ---- trajectory.rs (chapter 9) ----

# ---- control.rs (chapter 11) ----
