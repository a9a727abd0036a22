"""mrkit: the mathematics of *Modern Robotics* (Lynch & Park, 2017) with a Rust core.

Conventions, as in the book: twists are (omega, v), wrenches are (m, f); ``T_sb`` is frame {b}
relative to {s}; SI units and radians; float64 NumPy arrays in and out, with leading batch axes
accepted where noted.

Modules
-------
so3, se3
    Rotations and rigid-body transforms (chapter 3): exp, log, hat, vee, adjoint, ...
spatial
    Twists, wrenches, screw axes and their changes of frame (chapter 3).
inertia
    Spatial inertias: construction, standard solids, combination, validity (chapter 8).
chain
    ``OpenChain``: forward and inverse kinematics, Jacobians, dynamics (chapters 4 to 8);
    ``IKResult`` (also ``mrkit.IKResult``), the outcome of ``OpenChain.ik``.
trajectory
    Time scalings, paths and time-optimal time scaling (chapter 9).
control
    Error dynamics, controllers and closed-loop simulation (chapter 11).
closed_chains
    Parallel mechanisms: Stewart-Gough, four-bar, 3xRPR, 3xRRR, Delta, general loops (chapter 7).
grasp
    Contact kinematics, form and force closure, friction cones, grasp quality, planar graphical
    methods, quasistatic assemblies and pushing (chapter 12).
mobile
    Wheeled bases, odometry, Dubins and Reeds-Shepp paths, mobile manipulation (chapter 13).
robots
    The robots of the book and of its exercises.
urdf, description
    URDF import and export; ``RobotDescription`` (M, Slist, Mlist, Glist, joints).
plot
    Stick-and-cylinder drawings and animations (matplotlib, imported when drawing).
errors
    mrkit's exception classes: ``InvalidInputError`` and ``InfeasibleError`` (``ValueError``),
    ``NumericalError`` (``RuntimeError``); also exported as ``mrkit.<Name>``.
symbolic (imported on demand)
    Lagrangian dynamics with SymPy.

The drop-in replacement for the reference package is ``mrkit.modern_robotics``.
"""

from . import (
    _core,
    closed_chains,
    control,
    description,
    grasp,
    inertia,
    mobile,
    plot,
    robots,
    se3,
    so3,
    spatial,
    trajectory,
    urdf,
)
from .chain import IKResult, OpenChain
from .errors import InfeasibleError, InvalidInputError, NumericalError
from .inertia import PhysicallyImpossibleInertiaWarning
from .mimic import MimicChain

__version__: str = _core.__version__

__all__ = [
    "IKResult",
    "InfeasibleError",
    "InvalidInputError",
    "NumericalError",
    "MimicChain",
    "OpenChain",
    "closed_chains",
    "PhysicallyImpossibleInertiaWarning",
    "control",
    "description",
    "grasp",
    "inertia",
    "mobile",
    "plot",
    "robots",
    "se3",
    "so3",
    "spatial",
    "trajectory",
    "urdf",
    "__version__",
]
