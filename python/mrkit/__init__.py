"""mrkit: the mathematics of *Modern Robotics* (Lynch & Park, 2017) with a Rust core.

Conventions, as in the book: twists are (omega, v), wrenches are (m, f); ``T_sb`` is frame {b}
relative to {s}; SI units and radians; float64 NumPy arrays in and out, with leading batch axes
accepted where noted.

Modules
-------
so3, se3
    Rotations and rigid-body transforms (chapter 3): exp, log, hat, vee, adjoint, ...

The drop-in replacement for the reference package is ``mrkit.modern_robotics``.
"""

from . import _core, se3, so3

__version__: str = _core.__version__

__all__ = ["se3", "so3", "__version__"]
