"""The linear programs of chapter 12 on SciPy's HiGHS (``linprog(method="highs")``).

SciPy is imported here, inside the functions, so that ``import mrkit`` stays fast.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

_Array = NDArray[np.float64]

# Singular values below RANK_TOL * (largest singular value) count as zero when the rank of a
# set of wrenches (or of the equality constraints on twists) is taken: far above rounding
# (~1e-16) and far below any geometric feature a user would draw.
RANK_TOL = 1e-9
# An LP optimum t > STRICT_TOL (with every variable boxed to [-1, 1]) certifies that strict
# inequalities hold: HiGHS' primal feasibility tolerance is 1e-7, so smaller optima are noise.
STRICT_TOL = 1e-7
# The fallback LP's margin t (with 1^T k = 1) must exceed this to count as closed: t is the
# reciprocal of the book's optimum 1^T k, so this caps that optimum at 1e10.
NORMALISED_TOL = 1e-10


def linprog(**kwargs: Any) -> Any:
    """``scipy.optimize.linprog`` with HiGHS, imported on first use."""
    from scipy.optimize import linprog as _linprog

    return _linprog(method="highs", **kwargs)


def rank_and_null(A: _Array) -> tuple[int, _Array]:
    """Rank of ``A`` (m, n) and an orthonormal basis (n, n - rank) of its null space."""
    n = A.shape[1]
    if A.shape[0] == 0:
        return 0, np.eye(n)
    _, s, vt = np.linalg.svd(A)
    scale = s[0] if s.size and s[0] > 0 else 1.0
    r = int(np.sum(s > RANK_TOL * scale)) if s.size and s[0] > 0 else 0
    return r, vt[r:].T.copy()


def positive_span(W: _Array) -> tuple[int, _Array | None, _Array | None]:
    """Whether the rows of ``W`` (m, n) positively span R^n (book section 12.1.7).

    Returns ``(rank, k, V)``. When they do, ``k`` (m,) solves the book's LP

        minimize 1^T k  subject to  F k = 0,  k_i >= 1        (F = W^T)

    and ``V`` is None. Otherwise ``k`` is None and ``V`` (n,), unit length, is a separating
    direction: ``W @ V >= 0`` for every row (Farkas' lemma). It is found by

        maximize 1^T F^T V  subject to  F^T V >= 0,  -1 <= V <= 1,

    which is positive unless every feasible V has F^T V = 0; then V spans the null space of F^T
    (rank F < n).
    """
    m, n = W.shape
    rank, null = rank_and_null(W)
    if rank == n:
        lp = linprog(c=np.ones(m), A_eq=W.T, b_eq=np.zeros(n), bounds=(1.0, None))
        if lp.status == 0:
            return rank, np.asarray(lp.x, dtype=np.float64), None
        if lp.status != 2:
            k = _normalised_span(W)
            if k is not None:
                return rank, k, None
    sep = linprog(c=-W.sum(axis=0), A_ub=-W, b_ub=np.zeros(m), bounds=(-1.0, 1.0))
    V = np.asarray(sep.x, dtype=np.float64) if sep.status == 0 else np.zeros(n)
    if not (sep.status == 0 and -sep.fun > STRICT_TOL):
        V = null[:, 0] if null.shape[1] else V
    norm = np.linalg.norm(V)
    return rank, None, V / norm if norm > 0 else V


def _normalised_span(W: _Array) -> _Array | None:
    """Fallback when HiGHS cannot decide the book's LP (status "unknown", seen within ~1e-9 of
    the closure boundary, where its solution k grows without bound). The bounded equivalent

        maximize t  subject to  F k = 0,  k_i >= t,  1^T k = 1

    has ``t > 0`` iff the book's LP is feasible; then ``k / t`` solves it (``k / t >= 1``).
    """
    m, n = W.shape
    c = np.zeros(m + 1)
    c[-1] = -1.0
    A_eq = np.zeros((n + 1, m + 1))
    A_eq[:n, :m] = W.T
    A_eq[n, :m] = 1.0
    b_eq = np.zeros(n + 1)
    b_eq[n] = 1.0
    A_ub = np.hstack([-np.eye(m), np.ones((m, 1))])
    lp = linprog(
        c=c,
        A_ub=A_ub,
        b_ub=np.zeros(m),
        A_eq=A_eq,
        b_eq=b_eq,
        bounds=[(0.0, None)] * m + [(None, None)],
    )
    if lp.status != 0 or -lp.fun <= NORMALISED_TOL:
        return None
    return np.asarray(lp.x[:m] / -lp.fun, dtype=np.float64)


def strict_feasible(A_strict: _Array, null: _Array) -> _Array | None:
    """A vector ``x = null @ y`` with ``A_strict @ x > 0`` (all rows), or None if none exists.

    Solves ``maximize t  s.t.  A_strict null y >= t,  t <= 1,  -1 <= y <= 1``.
    """
    d = null.shape[1]
    if A_strict.shape[0] == 0:
        return np.zeros(null.shape[0])
    if d == 0:
        return None
    A = A_strict @ null
    c = np.zeros(d + 1)
    c[-1] = -1.0
    A_ub = np.hstack([-A, np.ones((A.shape[0], 1))])
    lp = linprog(
        c=c, A_ub=A_ub, b_ub=np.zeros(A.shape[0]), bounds=[(-1.0, 1.0)] * d + [(None, 1.0)]
    )
    if lp.status != 0 or -lp.fun <= STRICT_TOL:
        return None
    return np.asarray(null @ lp.x[:d], dtype=np.float64)


def cone_generators(A: _Array) -> tuple[_Array, _Array]:
    """Generators of the polyhedral cone ``{x : A x >= 0}`` (A is (m, n)).

    Returns ``(rays, lineality)``: the extreme rays (r, n) of the pointed part and an orthonormal
    basis (l, n) of the lineality space ``{x : A x = 0}``; every x in the cone is
    ``rays^T a + lineality^T b`` with ``a >= 0``. The rays are found by enumeration: in the
    complement of the lineality space (dimension d = rank A), each extreme ray is the null
    direction of d - 1 linearly independent rows of A that satisfies all the others.
    """
    from itertools import combinations

    n = A.shape[1]
    rank, lin = rank_and_null(A)
    if rank == 0:
        return np.zeros((0, n)), lin.T
    _, _, vt = np.linalg.svd(A)
    Q = vt[:rank].T  # (n, d) basis of the complement of the lineality space
    B = A @ Q  # (m, d): the cone is pointed in these coordinates
    scale = np.linalg.norm(B, axis=1)
    keep = scale > RANK_TOL * max(float(scale.max()), 1.0)
    B = B[keep] / scale[keep, None]
    rays: list[_Array] = []
    for rows in combinations(range(B.shape[0]), rank - 1):
        sub = B[list(rows)]
        r, null = rank_and_null(sub) if rows else (0, np.eye(rank))
        if r != rank - 1 or null.shape[1] != 1:
            continue
        y = null[:, 0]
        for s in (1.0, -1.0):
            if np.all(B @ (s * y) >= -1e-10):
                x = Q @ (s * y)
                if not any(np.allclose(x, q, atol=1e-9) for q in rays):
                    rays.append(x)
                break
    return (np.array(rays) if rays else np.zeros((0, n))), lin.T
