"""Kinematics of closed chains (book chapter 7): parallel mechanisms with every assembly mode.

Four mechanisms, each built from its geometry, with closed-form inverse kinematics (batched over
leading axes), forward kinematics that returns every real assembly mode it can, Jacobians,
statics by virtual work and the singularity classification of section 7.4:

* :class:`StewartGough` -- the 6xUPS platform from six base and six platform anchors;
* :class:`FourBar` -- the planar four-bar linkage from its four link lengths;
* :class:`ThreeRPR` -- the planar 3xRPR platform (all real assembly modes, up to 6);
* :class:`ThreeRRR` -- the planar 3xRRR platform (its FK is a 3xRPR's from the elbows);
* :class:`Delta` -- the Delta robot (3xRUU) from its radii and arm lengths;
* :class:`LoopChain` -- any closed chain as loops of joints with screw axes (section 7.2).

Twists are (omega, v) and wrenches (m, f) as everywhere in mrkit. The mathematics runs in Rust
(``crates/mrkit/src/closed_chains``); the formulas are in ``docs/closed_chains.md``.

Examples
--------
>>> import numpy as np
>>> from mrkit import se3
>>> from mrkit.closed_chains import StewartGough, ThreeRPR
>>> sg = StewartGough.symmetric(base_radius=1.0, platform_radius=0.6)
>>> T = se3.exp([0.05, -0.1, 0.2, 0.02, 0.03, 1.0])     # platform pose T_sb
>>> L = sg.ik(T)                                         # six leg lengths, closed form
>>> r = sg.fk(L, guess=se3.exp([0, 0, 0, 0, 0, 0.9]))   # Newton on SE(3)
>>> bool(r.converged), bool(np.allclose(r.T, T, atol=1e-10))
(True, True)
>>> rpr = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
>>> modes = rpr.fk_all(rpr.ik([0.3, 1.5, 1.2]))         # every real assembly (phi, x, y)
>>> bool(np.any(np.all(np.abs(modes - [0.3, 1.5, 1.2]) < 1e-10, axis=1)))
True
"""

from ._common import (
    RANK_TOL,
    AssemblyModes,
    ForwardResult,
    FourBarAssembly,
    FourBarInverse,
    Singularity,
    SolutionSet,
)
from .curves import SingularityCurves, Workspace, zero_set
from .delta import Delta
from .four_bar import FourBar
from .loops import LoopChain, LoopClosure
from .stewart_gough import StewartGough
from .three_rpr import ThreeRPR
from .three_rrr import ThreeRRR

__all__ = [
    "StewartGough",
    "FourBar",
    "ThreeRPR",
    "ThreeRRR",
    "Delta",
    "LoopChain",
    "LoopClosure",
    "ForwardResult",
    "SolutionSet",
    "AssemblyModes",
    "FourBarAssembly",
    "FourBarInverse",
    "Singularity",
    "SingularityCurves",
    "Workspace",
    "zero_set",
    "RANK_TOL",
]
