"""Argument layouts the reference accepts, for the drop-in wrappers.

The reference indexes joint vectors element by element, so an ``(n, 1)`` column
(``np.array(...).reshape(-1, 1)``, ``np.matrix(...).T``, ``[[0.1], [0.2]]``) works wherever it
loops over the joints (``FKinBody``, ``JacobianSpace``, ``InverseDynamics``, ...). The drop-in
reads such a column as the ``(n,)`` vector it stands for, in every function that takes one joint
vector per joint list; results have the reference's shapes.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def _columns(screws: Any) -> int | None:
    """The number of columns of a (6, n) screw list, or None when it has no such shape."""
    shape = np.shape(screws)
    return shape[1] if len(shape) == 2 else None


def joint_vector(x: Any, screws: Any) -> Any:
    """``x`` as an (n,) vector when it is an (n, 1) column with n the number of columns of
    ``screws``; anything else is returned unchanged (and checked by the compiled function).

    >>> import numpy as np
    >>> joint_vector(np.array([[0.1], [0.2]]), np.zeros((6, 2)))
    array([0.1, 0.2])
    >>> joint_vector([[0.1], [0.2]], np.zeros((6, 2))).shape
    (2,)
    >>> joint_vector(np.zeros((3, 1)), np.zeros((6, 2))).shape  # not this robot's column
    (3, 1)
    """
    if isinstance(x, np.ndarray):
        if x.ndim != 2 or x.shape[1] != 1:
            return x
    elif isinstance(x, list) and x and isinstance(x[0], (list, tuple)):
        a = np.asarray(x)
        if a.ndim != 2 or a.shape[1] != 1:
            return x
        x = a
    else:
        return x
    return np.asarray(x).reshape(-1) if x.shape[0] == _columns(screws) else x
