"""Optional dependencies: imported when used, with an error that says which extra installs them.

- matplotlib, ``pip install "mrkit[plot]"``: ``mrkit.plot``, ``OpenChain.plot``, every
  ``plot_*`` function, ``SimulateControl(..., plot=True)``, ``mrkit exercises --plots``.
- python-control, ``pip install "mrkit[control]"``: ``ErrorDynamics.transfer_function``,
  ``root_locus``.
- trimesh, ``pip install "mrkit[mesh]"``: reading URDF meshes (``mrkit.urdf_geometry``,
  ``CollisionChecker.from_urdf``, ``Scene.add_mesh`` from a file).
"""

from __future__ import annotations

import importlib
import importlib.util
from types import ModuleType

__all__ = ["available", "require"]

EXTRAS = {"matplotlib": "plot", "control": "control", "trimesh": "mesh"}


def available(module: str) -> bool:
    """Whether ``module`` can be imported (without importing it).

    >>> available("numpy"), available("no_such_module_here")
    (True, False)
    """
    try:
        return importlib.util.find_spec(module) is not None
    except (ImportError, ValueError):
        return False


def missing_message(module: str, what: str) -> str:
    """``"<what> needs <module>: pip install "mrkit[<extra>]""``.

    >>> print(missing_message("matplotlib", "OpenChain.plot"))
    OpenChain.plot needs matplotlib: pip install "mrkit[plot]"
    """
    return f'{what} needs {module}: pip install "mrkit[{EXTRAS[module]}]"'


def require(module: str, what: str) -> ModuleType:
    """Import the optional dependency ``module`` (a key of ``EXTRAS``, or one of its submodules),
    or raise ``ModuleNotFoundError`` naming the extra that installs it.

    >>> require("matplotlib.figure", "a figure").__name__
    'matplotlib.figure'
    """
    try:
        return importlib.import_module(module)
    except ImportError as e:
        top = module.partition(".")[0]
        raise ModuleNotFoundError(missing_message(top, what), name=top) from e
