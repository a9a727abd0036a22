"""``mrkit.modern_robotics``: a drop-in replacement for the reference ``modern_robotics`` package.

Replace ``import modern_robotics as mr`` with ``import mrkit.modern_robotics as mr``: every public
function of the reference (all 47) exists with the same name, argument order, defaults, return types
and shapes. Results agree with the reference to 1e-9 wherever the reference is right; where it is
wrong, mrkit returns the mathematically right answer. The differences are listed in
``docs/modern_robotics_differences.md``.
"""

from . import _control, _dynamics, _kinematics, _rigid_body, _trajectory
from ._control import *  # noqa: F403
from ._dynamics import *  # noqa: F403
from ._kinematics import *  # noqa: F403
from ._rigid_body import *  # noqa: F403
from ._trajectory import *  # noqa: F403

__all__ = [
    *_rigid_body.__all__,
    *_kinematics.__all__,
    *_dynamics.__all__,
    *_trajectory.__all__,
    *_control.__all__,
]
