"""Drop-in functions of chapters 4 to 6 (forward kinematics, velocity kinematics, inverse kinematics).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
They work on the raw matrices (any screw list the reference accepts, no validated robot model
is built per call) and run in Rust. Differences from the reference, all where it is wrong:

* ``FKinBody``/``FKinSpace``/``Jacobian*`` use the exact matrix exponential: the reference drops
  rotations smaller than 1e-6 rad (``MatrixExp6``'s ``NearZero`` test).
* ``IKinBody``/``IKinSpace`` reproduce the reference's Newton-Raphson iterates (same logarithm,
  NumPy's pseudo-inverse cut-off, 20 iterations, ``(theta, success)``), except that an error
  twist within 0.045 rad of a half turn uses the exact logarithm, where the reference's formula
  loses its digits (or returns NaN).
* Joint vectors may also be (n, 1) columns, as the reference's loops accept them; ``M`` and
  ``T`` are used as given (3-decimal poses included), as in the reference.
* Malformed input raises ``ValueError`` naming the argument and the expected shape; so do a
  negative or NaN ``eomg``/``ev`` (the reference would iterate with them and report failure).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import _args, _core
from ._layout import joint_vector

__all__ = ["FKinBody", "FKinSpace", "JacobianBody", "JacobianSpace", "IKinBody", "IKinSpace"]


def _tol(x: Any, name: str) -> float:
    """An IK tolerance: a real number >= 0 (the reference iterates 20 times with a negative one
    and reports failure; NaN would never stop)."""
    v = _args.real(name, x, finite=False)
    if not v >= 0.0:
        raise ValueError(f"{name}: expected a tolerance >= 0, got {v}")
    return v


def FKinBody(M: Any, Blist: Any, thetalist: Any) -> np.ndarray:
    """Forward kinematics in the body frame, ``T = M e^[B1]th1 ... e^[Bn]thn`` (eq. 4.16).

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    >>> np.round(mr.FKinBody(M, Blist, [np.pi / 2.0, 3, np.pi]), 8) + 0.0
    array([[ 0.        ,  1.        ,  0.        , -5.        ],
           [ 1.        ,  0.        ,  0.        ,  4.        ],
           [ 0.        ,  0.        , -1.        ,  1.68584073],
           [ 0.        ,  0.        ,  0.        ,  1.        ]])
    """
    return _core.mr_fkin_body(M, Blist, joint_vector(thetalist, Blist))


def FKinSpace(M: Any, Slist: Any, thetalist: Any) -> np.ndarray:
    """Forward kinematics in the space frame, ``T = e^[S1]th1 ... e^[Sn]thn M`` (eq. 4.14).

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
    >>> np.round(mr.FKinSpace(M, Slist, [np.pi / 2.0, 3, np.pi])[:3, 3], 8)
    array([-5.        ,  4.        ,  1.68584073])
    """
    return _core.mr_fkin_space(M, Slist, joint_vector(thetalist, Slist))


def JacobianBody(Blist: Any, thetalist: Any) -> np.ndarray:
    """Body Jacobian ``J_b(theta)`` (6, n) (eq. 5.18).

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> Blist = np.array([[0, 0, 1, 0, 0.2, 0.2], [1, 0, 0, 2, 0, 3],
    ...                   [0, 1, 0, 0, 2, 1], [1, 0, 0, 0.2, 0.3, 0.4]]).T
    >>> np.round(mr.JacobianBody(Blist, [0.2, 1.1, 0.1, 1.2])[:, 0], 6)
    array([-0.045284,  0.743593, -0.667097,  2.32586 , -1.443212, -2.066396])
    """
    return _core.mr_jacobian_body(Blist, joint_vector(thetalist, Blist))


def JacobianSpace(Slist: Any, thetalist: Any) -> np.ndarray:
    """Space Jacobian ``J_s(theta)`` (6, n) (eq. 5.11).

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> Slist = np.array([[0, 0, 1, 0, 0.2, 0.2], [1, 0, 0, 2, 0, 3],
    ...                   [0, 1, 0, 0, 2, 1], [1, 0, 0, 0.2, 0.3, 0.4]]).T
    >>> np.round(mr.JacobianSpace(Slist, [0.2, 1.1, 0.1, 1.2])[:, 3], 6)
    array([ 0.957494,  0.284876, -0.045284, -0.511615,  2.775357,  2.225124])
    """
    return _core.mr_jacobian_space(Slist, joint_vector(thetalist, Slist))


def IKinBody(
    Blist: Any, M: Any, T: Any, thetalist0: Any, eomg: Any, ev: Any
) -> tuple[np.ndarray, bool]:
    """Newton-Raphson inverse kinematics in the body frame (section 6.2.2): at most 20
    iterations ``theta += pinv(J_b) V_b``; returns ``(thetalist, success)``.

    For robust IK (limits, restarts, batches) use :meth:`mrkit.OpenChain.ik`.

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])
    >>> theta, ok = mr.IKinBody(Blist, M, T, [1.5, 2.5, 3], 0.01, 0.001)
    >>> np.round(theta, 6), ok
    (array([1.570738, 2.999667, 3.141539]), True)
    """
    return _core.mr_ikin_body(
        Blist, M, T, joint_vector(thetalist0, Blist), _tol(eomg, "eomg"), _tol(ev, "ev")
    )


def IKinSpace(
    Slist: Any, M: Any, T: Any, thetalist0: Any, eomg: Any, ev: Any
) -> tuple[np.ndarray, bool]:
    """Newton-Raphson inverse kinematics in the space frame: at most 20 iterations
    ``theta += pinv(J_s) V_s`` with ``V_s = [Ad_Tsb] log(T_sb^-1 T)``; returns
    ``(thetalist, success)``.

    Examples
    --------
    >>> import numpy as np
    >>> import mrkit.modern_robotics as mr
    >>> Slist = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T
    >>> M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    >>> T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])
    >>> theta, ok = mr.IKinSpace(Slist, M, T, [1.5, 2.5, 3], 0.01, 0.001)
    >>> np.round(theta, 6), ok
    (array([1.570738, 2.999664, 3.141534]), True)
    """
    return _core.mr_ikin_space(
        Slist, M, T, joint_vector(thetalist0, Slist), _tol(eomg, "eomg"), _tol(ev, "ev")
    )
