"""Form closure (book section 12.1.7) and force closure (section 12.2.3) by linear programming.

Both ask whether a set of wrenches (one per frictionless contact, or one per friction-cone edge)
*positively spans* the wrench space R^n (n = 3 planar, 6 spatial): every wrench is a
nonnegative combination of them. With ``F`` the (n, m) matrix of the wrenches as columns, that
holds iff ``rank F = n`` and the LP

    find k minimizing 1^T k  subject to  F k = 0,  k_i >= 1

is feasible (the book's LP, section 12.1.7). Counting results are consequences, not special
cases: m wrenches with m <= n never positively span R^n (the LP or the rank test fails), so a
planar body needs at least 4 frictionless contacts and a spatial one 7; the reason string of a
failed test mentions the count when it is below n + 1.

When the grasp does not close, the certificate is a direction ``V`` with ``F^T V >= 0``
(Farkas' lemma). For frictionless contacts ``V`` is a twist that moves the body without
penetrating any contact. In general no wrench ``w`` with ``V . w < 0`` can be produced, so the
external wrenches with ``V . w_ext > 0`` cannot be resisted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError
from . import _checks
from ._lp import positive_span
from .contacts import _wrenches
from .friction import edge_rows

__all__ = ["ClosureResult", "form_closure", "force_closure", "positively_spans"]

_Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class ClosureResult:
    """The answer of :func:`form_closure` / :func:`force_closure`; ``bool(result)`` is ``closed``.

    Attributes
    ----------
    closed : bool
        Whether the wrenches positively span the wrench space.
    coefficients : ndarray (m,) or None
        When closed: ``k >= 1`` with ``wrenches.T @ k = 0`` (the LP's solution), one per wrench.
    forces : ndarray (k, d) or None
        When closed: the contact forces ``sum_j k_j e_j`` (edges ``e_j`` of each contact's cone),
        an internal force that balances to zero wrench with every contact pushing.
    twist : ndarray (n,) or None
        When not closed: a unit direction ``V`` with ``wrenches @ V >= 0``.
    wrenches : ndarray (m, n)
        The primitive wrenches tested, one per row (the book's ``F`` transposed).
    owner : ndarray (m,)
        The contact each wrench belongs to.
    rank : int
        Rank of ``wrenches``.
    reason : str
        Why the grasp does not close (empty when it does).
    """

    closed: bool
    coefficients: _Array | None
    forces: _Array | None
    twist: _Array | None
    wrenches: _Array
    owner: NDArray[np.intp]
    rank: int
    reason: str

    def __bool__(self) -> bool:
        return self.closed


def positively_spans(wrenches: ArrayLike) -> ClosureResult:
    """Whether the rows of ``wrenches`` (m, n) positively span R^n, by the LP above.

    Examples
    --------
    >>> from mrkit.grasp import positively_spans
    >>> bool(positively_spans([[1, 0], [0, 1], [-1, -1]])), bool(positively_spans([[1, 0], [0, 1]]))
    (True, False)
    """
    W = _checks.as_float(wrenches, "wrenches")
    if W.ndim != 2 or W.shape[0] < 1 or W.shape[1] < 1:
        raise InvalidInputError(
            f"wrenches: expected (m, n) with one wrench per row, got shape {W.shape}"
        )
    return _decide(W, np.arange(W.shape[0]), None, "wrenches")


def _decide(W: _Array, owner: NDArray[np.intp], edges: _Array | None, what: str) -> ClosureResult:
    m, n = W.shape
    rank, k, V = positive_span(W)
    if k is not None:
        forces = None
        if edges is not None:
            forces = np.zeros((int(owner.max()) + 1, edges.shape[1]))
            np.add.at(forces, owner, k[:, None] * edges)
        return ClosureResult(True, k, forces, None, W, owner, rank, "")
    assert V is not None  # positive_span returns a direction whenever k is None
    if rank < n:
        reason = (
            f"the {what} span only a {rank}-dimensional subspace of the {n}-dimensional "
            f"wrench space (rank {rank} < {n})"
        )
    else:
        reason = (
            f"the {what} do not positively span R^{n}: the direction V = "
            f"{np.array2string(V, precision=4, suppress_small=True)} has F_i . V >= 0 "
            f"for every wrench"
        )
    if m <= n:
        reason += f"; {m} wrenches cannot positively span R^{n}: at least {n + 1} are needed"
    return ClosureResult(False, None, None, V, W, owner, rank, reason)


def form_closure(points: ArrayLike, normals: ArrayLike) -> ClosureResult:
    """First-order form closure of frictionless point contacts (book section 12.1.7).

    ``points`` and ``normals`` are ``(k, 2)`` (planar) or ``(k, 3)`` (spatial), normals pointing
    into the body. The contact wrenches ``F_i = (p_i x n_i, n_i)`` must positively span the
    wrench space; when they do not, ``result.twist`` is a feasible motion (``F_i^T V >= 0``).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.grasp import form_closure
    >>> # a unit square held by four frictionless fingers, one on each side, off-centre
    >>> pts = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]
    >>> nrm = [[0, 1], [-1, 0], [0, -1], [1, 0]]
    >>> r = form_closure(pts, nrm)
    >>> bool(r), bool(np.allclose(r.wrenches.T @ r.coefficients, 0)), bool(r.coefficients.min() >= 1)
    (True, True, True)
    >>> r = form_closure(pts[:3], nrm[:3])
    >>> bool(r), r.reason
    (False, 'the contact wrenches do not positively span R^3: ...; 3 wrenches cannot positively span R^3: at least 4 are needed')
    """
    p, n = _checks.contacts(points, normals)
    return _decide(_wrenches(p, n), np.arange(p.shape[0]), n, "contact wrenches")


def force_closure(
    points: ArrayLike,
    normals: ArrayLike,
    mu: ArrayLike,
    cone_edges: int = 8,
    *,
    kind: str = "inner",
) -> ClosureResult:
    """Force closure of point contacts with Coulomb friction (book section 12.2.3).

    The wrenches of the friction cones' edges (:func:`mrkit.grasp.primitive_wrenches`) must
    positively span the wrench space. Planar cones are exact (two edges); spatial cones are
    pyramids of ``cone_edges`` edges, inscribed (``kind="inner"``, the default: a grasp reported
    closed is closed with the real cone) or circumscribed (``"outer"``: a grasp reported open is
    open with the real cone). ``mu`` is one number or one per contact, each >= 0.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.grasp import force_closure
    >>> # an equilateral triangle squeezed by two fingers at the middles of two edges: the line
    >>> # between them makes 30 degrees with the normals, so it closes iff mu > tan 30 = 0.577
    >>> pts = [[0.25, np.sqrt(3) / 4], [0.75, np.sqrt(3) / 4]]
    >>> nrm = [[np.sqrt(3) / 2, -0.5], [-np.sqrt(3) / 2, -0.5]]
    >>> bool(force_closure(pts, nrm, mu=0.7)), bool(force_closure(pts, nrm, mu=0.5))
    (True, False)
    """
    p, n = _checks.contacts(points, normals)
    mus = _checks.friction(mu, p.shape[0])
    P, edges, owner = edge_rows(p, n, mus, cone_edges, kind)
    return _decide(_wrenches(P, edges), owner, edges, "friction-cone wrenches")
