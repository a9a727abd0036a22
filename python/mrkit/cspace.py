"""Configuration space (book chapter 2): degrees of freedom by Grübler's formula."""

from __future__ import annotations

from collections.abc import Sequence

from . import _args
from .errors import InvalidInputError

__all__ = ["grubler"]


def grubler(links: int, joint_freedoms: Sequence[int], m: int = 6) -> int:
    """Degrees of freedom of a mechanism by Grübler's formula (book eq. 2.4).

    ``dof = m (N - 1 - J) + sum(f_i)`` with ``N`` links (ground included), ``J`` joints and
    ``f_i`` the freedoms of joint ``i``; ``m = 3`` for planar and ``m = 6`` for spatial
    mechanisms. The formula is a lower bound when the joint constraints are not independent.

    Examples
    --------
    >>> from mrkit.cspace import grubler
    >>> grubler(links=4, joint_freedoms=[1, 1, 1, 1], m=3)   # a planar four-bar linkage
    1
    """
    m = _args.count("m", m)
    if m not in (3, 6):
        raise InvalidInputError(f"m: expected 3 (planar) or 6 (spatial), got {m}")
    links = _args.count("links", links)
    if links < 1:
        raise InvalidInputError(f"links: expected at least 1 (the ground), got {links}")
    if isinstance(joint_freedoms, (str, bytes)) or not hasattr(joint_freedoms, "__iter__"):
        raise TypeError(
            f"joint_freedoms: expected a sequence of integers, got {type(joint_freedoms).__name__}"
        )
    freedoms = [_args.count(f"joint_freedoms[{i}]", f) for i, f in enumerate(joint_freedoms)]
    if any(f < 1 or f > m for f in freedoms):
        raise InvalidInputError(
            f"joint_freedoms: each joint has between 1 and {m} freedoms, got {freedoms}"
        )
    return m * (links - 1 - len(freedoms)) + sum(freedoms)
