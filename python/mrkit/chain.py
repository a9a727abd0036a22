"""``OpenChain``: the constant description of a serial robot (book chapters 4 to 8).

The class is the compiled ``mrkit._core.OpenChain`` (kinematics and dynamics run in Rust),
subclassed here so that Python-side conveniences (constructors from the exercises' descriptions,
plotting, URDF) live next to it.
"""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from . import _core

__all__ = ["OpenChain"]


class OpenChain(_core.OpenChain):
    """A serial chain of revolute and prismatic joints (product-of-exponentials model, eq. 4.14).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[0, 3] = 2.0
    >>> S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], dtype=float).T
    >>> chain = mrkit.OpenChain.from_mr(M, S)
    >>> chain.dof
    2
    """

    @classmethod
    def from_mr(
        cls,
        M: ArrayLike,
        Slist: ArrayLike,
        Mlist: ArrayLike | None = None,
        Glist: ArrayLike | None = None,
        **kwargs: Any,
    ) -> OpenChain:
        """From the reference's lists: ``M`` (4, 4), ``Slist`` (6, n) with screw axes as columns,
        and optionally ``Mlist`` (n+1, 4, 4) and ``Glist`` (n, 6, 6) for dynamics."""
        if kwargs:
            raise TypeError(f"unexpected keyword arguments: {sorted(kwargs)}")
        return cls._from_mr(M, Slist, Mlist, Glist)  # type: ignore[return-value]
