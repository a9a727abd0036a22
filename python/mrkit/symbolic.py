"""Symbolic rigid-body dynamics with SymPy (book chapter 8).

Two entry points:

* :func:`lagrangian_dynamics` takes a Lagrangian :math:`\\mathcal{L}(q, \\dot q)` written as a SymPy
  expression and returns the equations of motion
  :math:`\\tau = M(q)\\ddot q + c(q, \\dot q) + g(q)` (Euler-Lagrange, book section 8.1.1), with
  :math:`c` split into its Coriolis (:math:`\\dot q_i \\dot q_j`, :math:`i \\ne j`) and centripetal
  (:math:`\\dot q_i^2`) parts and every term of every :math:`\\tau_i` labelled.
* :class:`SymbolicChain` is an open chain whose screw axes, link frames and spatial inertias are
  SymPy matrices (symbols allowed). Its mass matrix comes from the product of exponentials,
  :math:`M(\\theta) = \\sum_i J_{ib}^T(\\theta) \\mathcal{G}_i J_{ib}(\\theta)` (book section 8.4), its
  velocity-product terms from the Christoffel symbols of :math:`M` (section 8.1.2), its gravity terms from
  the potential energy, and :meth:`SymbolicChain.rnea` runs the recursive Newton-Euler algorithm
  (book section 8.3) on symbols as an independent second derivation.

Nothing here calls the numeric core. SymPy is imported when this module is imported, which is why
``import mrkit`` does not import this module: use ``import mrkit.symbolic``.

Conventions follow the book: twists (omega, v), wrenches (m, f), spatial inertia
:math:`\\mathcal{G} = \\begin{bmatrix} \\mathcal{I} & m[c] \\\\ m[c]^T & m I \\end{bmatrix}` for a
body whose centre of mass is at :math:`c` in the frame of expression (block diagonal in a frame at
the centre of mass).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from . import _args
from .errors import InvalidInputError

__all__ = [
    "EquationsOfMotion",
    "Term",
    "SymbolicChain",
    "lagrangian_dynamics",
    "christoffel_symbols",
    "coriolis_matrix",
    "joint_symbols",
    "skew",
    "screw_exp",
    "adjoint",
    "ad",
    "spatial_inertia",
    "planar_2r",
    "rp_robot",
]

# Labels used in :attr:`Term.kind`.
MASS = "mass matrix"
CORIOLIS = "Coriolis"
CENTRIPETAL = "centripetal"
GRAVITY = "gravity"
VELOCITY = (
    "velocity"  # terms linear in the velocities (gyroscopic/damping-like); not c's quadratic part
)
MIXED = "other"


def joint_symbols(
    n: int, name: str = "theta"
) -> tuple[list[sp.Symbol], list[sp.Symbol], list[sp.Symbol]]:
    """Real symbols ``q_1..q_n``, their rates and accelerations.

    Examples
    --------
    >>> q, dq, ddq = joint_symbols(2)
    >>> q, dq, ddq
    ([theta1, theta2], [dtheta1, dtheta2], [ddtheta1, ddtheta2])
    """
    n = _args.count("n", n, maximum=10_000)
    if not isinstance(name, str) or not name.isidentifier():
        raise TypeError(f"name: expected an identifier (str) for the symbols, got {name!r:.40}")
    q = list(sp.symbols(f"{name}1:{n + 1}", real=True))
    dq = list(sp.symbols(f"d{name}1:{n + 1}", real=True))
    ddq = list(sp.symbols(f"dd{name}1:{n + 1}", real=True))
    return q, dq, ddq


@dataclass(frozen=True)
class Term:
    """One additive term of a generalized force: ``tau[joint]`` contains ``expr``, of kind ``kind``.

    ``kind`` is one of ``"mass matrix"`` (proportional to an acceleration), ``"Coriolis"``
    (a product of two different velocities), ``"centripetal"`` (a squared velocity), ``"gravity"``
    (configuration only), ``"velocity"`` (linear in a velocity, which a Lagrangian with terms linear
    in the velocities can produce) or ``"other"``.
    """

    joint: int
    expr: sp.Expr
    kind: str


@dataclass
class EquationsOfMotion:
    """``tau = M(q) qdd + c(q, qd) + g(q)`` with the pieces and their labels.

    Attributes
    ----------
    q, dq, ddq : list of Symbol
        Coordinates, velocities, accelerations (plain symbols).
    tau : Matrix (n, 1)
        The generalized forces, expanded.
    M, c, g : Matrix
        Mass matrix (n, n), velocity-product forces (n, 1), gravity (configuration-only) forces (n, 1).
    coriolis, centripetal : Matrix (n, 1)
        ``c = coriolis + centripetal + velocity``: the ``dq_i dq_j`` (i != j) terms and the
        ``dq_i**2`` terms of ``c``.
    velocity : Matrix (n, 1)
        Terms of ``c`` linear in the velocities (zero for a Lagrangian ``1/2 dq^T M dq - P``).
    """

    q: list[sp.Symbol]
    dq: list[sp.Symbol]
    ddq: list[sp.Symbol]
    tau: sp.Matrix
    M: sp.Matrix
    c: sp.Matrix
    g: sp.Matrix
    coriolis: sp.Matrix
    centripetal: sp.Matrix
    velocity: sp.Matrix
    _terms: list[Term] = field(default_factory=list, repr=False)

    @property
    def n(self) -> int:
        return len(self.q)

    def terms(self, joint: int | None = None) -> list[Term]:
        """The labelled terms of ``tau`` (all joints, or one joint, 0-based)."""
        if joint is None:
            return list(self._terms)
        return [t for t in self._terms if t.joint == joint]

    def terms_of_kind(self, kind: str, joint: int | None = None) -> sp.Expr:
        """The sum of the terms of one kind (of one joint), e.g. ``terms_of_kind("Coriolis", 0)``."""
        return sp.Add(*[t.expr for t in self.terms(joint) if t.kind == kind])

    def christoffel(self) -> list[sp.Matrix]:
        """Christoffel symbols of the first kind of ``M``: ``Gamma[i][j, k]`` (book section 8.1.2)."""
        return christoffel_symbols(self.M, self.q)

    def coriolis_matrix(self) -> sp.Matrix:
        """``C(q, qd)`` with ``c = C qd`` and ``Mdot - 2C`` skew-symmetric."""
        return coriolis_matrix(self.M, self.q, self.dq)

    def simplify(self) -> EquationsOfMotion:
        """A copy with every matrix trigonometrically simplified."""

        def s(m: sp.Matrix) -> sp.Matrix:
            return m.applyfunc(lambda e: sp.trigsimp(sp.simplify(e)))

        return EquationsOfMotion(
            self.q,
            self.dq,
            self.ddq,
            s(self.tau),
            s(self.M),
            s(self.c),
            s(self.g),
            s(self.coriolis),
            s(self.centripetal),
            s(self.velocity),
            list(self._terms),
        )

    def report(self) -> str:
        """A human-readable table: each joint's terms with their labels."""
        lines = []
        for i in range(self.n):
            lines.append(f"tau_{i + 1} = {sp.sstr(self.tau[i])}")
            for t in self.terms(i):
                lines.append(f"    {sp.sstr(t.expr):<40s} {t.kind}")
        return "\n".join(lines)


def _time_derivative(
    expr: sp.Expr, q: Sequence[sp.Symbol], dq: Sequence[sp.Symbol], ddq: Sequence[sp.Symbol]
) -> sp.Expr:
    """d/dt of ``expr(q, dq)`` by the chain rule."""
    return sp.Add(*[sp.diff(expr, qi) * dqi for qi, dqi in zip(q, dq)]) + sp.Add(
        *[sp.diff(expr, dqi) * ddqi for dqi, ddqi in zip(dq, ddq)]
    )


def _classify(
    expr: sp.Expr, i: int, dq: Sequence[sp.Symbol], ddq: Sequence[sp.Symbol]
) -> list[Term]:
    """Split an expanded generalized force into labelled terms (grouped by velocity monomial)."""
    expr = sp.expand(expr)
    gens = list(ddq) + list(dq)
    if expr == 0:
        return []
    poly = sp.Poly(expr, *gens)
    out: list[Term] = []
    nd = len(ddq)
    for monom, coeff in poly.terms():
        acc = monom[:nd]
        vel = monom[nd:]
        term = coeff * sp.Mul(*[g**e for g, e in zip(gens, monom)])
        if sum(acc) == 1 and sum(vel) == 0:
            kind = MASS
        elif sum(acc) == 0 and sum(vel) == 2:
            kind = CENTRIPETAL if max(vel) == 2 else CORIOLIS
        elif sum(acc) == 0 and sum(vel) == 0:
            kind = GRAVITY
        elif sum(acc) == 0 and sum(vel) == 1:
            kind = VELOCITY
        else:
            kind = MIXED
        out.append(Term(i, term, kind))
    return out


def lagrangian_dynamics(
    L: sp.Expr,
    q: Sequence[sp.Symbol],
    dq: Sequence[sp.Symbol],
    ddq: Sequence[sp.Symbol] | None = None,
    *,
    simplify: bool = True,
) -> EquationsOfMotion:
    """Equations of motion of a Lagrangian by Euler-Lagrange, split and labelled.

    ``tau_i = d/dt (dL/d dq_i) - dL/dq_i`` (book section 8.1.1), then
    ``M_ij = d tau_i / d ddq_j``, ``g = tau(dq = 0, ddq = 0)`` and ``c = tau - M ddq - g``, whose
    terms are labelled Coriolis (``dq_i dq_j``, i != j) or centripetal (``dq_i**2``).

    Parameters
    ----------
    L : sympy expression in ``q`` and ``dq`` (plain symbols; any other symbols are parameters).
    q, dq : the generalized coordinates and velocities.
    ddq : symbols for the accelerations (created as ``dd<name>`` if omitted).
    simplify : trigonometrically simplify M, c, g (on by default).

    Examples
    --------
    The component of exercise 8.7's Lagrangian:

    >>> q, dq, ddq = joint_symbols(2)
    >>> eom = lagrangian_dynamics(dq[0] * dq[1] + dq[1]**2 * sp.cos(q[1]), q, dq, ddq)
    >>> eom.tau.T
    Matrix([[ddtheta2, ddtheta1 + 2*ddtheta2*cos(theta2) - dtheta2**2*sin(theta2)]])
    >>> [(t.expr, t.kind) for t in eom.terms(1)]
    [(ddtheta1, 'mass matrix'), (2*ddtheta2*cos(theta2), 'mass matrix'), (-dtheta2**2*sin(theta2), 'centripetal')]
    """
    q = list(q)
    dq = list(dq)
    if len(q) != len(dq):
        raise InvalidInputError(f"dq: expected {len(q)} velocity symbols, got {len(dq)}")
    if ddq is None:
        ddq = [sp.Symbol(f"dd{qi.name}", real=True) for qi in q]
    ddq = list(ddq)
    if len(ddq) != len(q):
        raise InvalidInputError(f"ddq: expected {len(q)} acceleration symbols, got {len(ddq)}")
    L = sp.sympify(L)
    bad = L.free_symbols & set(ddq)
    if bad:
        raise InvalidInputError(
            f"L: the Lagrangian may not depend on accelerations, found {sorted(map(str, bad))}"
        )
    n = len(q)
    tau = sp.Matrix(
        [
            sp.expand(_time_derivative(sp.diff(L, dq[i]), q, dq, ddq) - sp.diff(L, q[i]))
            for i in range(n)
        ]
    )
    zero_v = {v: 0 for v in dq + ddq}
    M = tau.jacobian(ddq)
    g = tau.subs(zero_v)
    c = sp.expand(tau - M * sp.Matrix(ddq) - g)
    terms: list[Term] = []
    cor, cen, vel = sp.zeros(n, 1), sp.zeros(n, 1), sp.zeros(n, 1)
    for i in range(n):
        for t in _classify(c[i], i, dq, ddq):
            if t.kind == CORIOLIS:
                cor[i] += t.expr
            elif t.kind == CENTRIPETAL:
                cen[i] += t.expr
            elif t.kind == VELOCITY:
                vel[i] += t.expr
        terms.extend(_classify(tau[i], i, dq, ddq))
    eom = EquationsOfMotion(q, dq, ddq, tau, M, c, g, cor, cen, vel, terms)
    return eom.simplify() if simplify else eom


def christoffel_symbols(M: sp.Matrix, q: Sequence[sp.Symbol]) -> list[sp.Matrix]:
    """Christoffel symbols of the first kind ``Gamma[i][j, k]`` of a mass matrix.

    ``Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)`` (book section 8.1.2), so that
    ``c_i = dq^T Gamma_i dq``.

    Examples
    --------
    >>> q, dq, _ = joint_symbols(2)
    >>> m = sp.Symbol("m")
    >>> G = christoffel_symbols(sp.Matrix([[m * q[1]**2, 0], [0, m]]), q)
    >>> G[0][0, 1], G[0][1, 0], G[1][0, 0], G[1][1, 1]
    (m*theta2, m*theta2, -m*theta2, 0)
    """
    n = len(q)
    dM = [M.diff(qk) for qk in q]
    # sp.Matrix calls the lambda while building row i, so the loop variable is bound in time.
    return [
        sp.Matrix(n, n, lambda j, k: sp.simplify((dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) / 2))  # noqa: B023
        for i in range(n)
    ]


def coriolis_matrix(M: sp.Matrix, q: Sequence[sp.Symbol], dq: Sequence[sp.Symbol]) -> sp.Matrix:
    """``C_ij = sum_k Gamma_ijk dq_k`` (book section 8.1.2): ``c = C dq`` and ``Mdot - 2C`` is skew."""
    G = christoffel_symbols(M, q)
    v = sp.Matrix(dq)
    return sp.Matrix.vstack(*[(G[i] * v).T for i in range(len(q))])


# --------------------------------------------------------------------------------------------------
# Lie-group helpers on SymPy matrices (book chapter 3)


def skew(w: Sequence[sp.Expr]) -> sp.Matrix:
    """``[w]``, the 3x3 skew-symmetric matrix of a 3-vector."""
    x, y, z = (sp.sympify(w[0]), sp.sympify(w[1]), sp.sympify(w[2]))
    return sp.Matrix([[0, -z, y], [z, 0, -x], [-y, x, 0]])


# Numeric (Float) screw entries are accepted as unit/zero within this tolerance: SymPy Floats from
# NumPy data are not exactly unit, but the derivation assumes |omega| = 1 exactly.
_FLOAT_TOL = 1e-9


def _is_zero_scalar(e: sp.Expr) -> bool:
    e = sp.simplify(e)
    if e.is_number:
        return bool(abs(complex(e)) < _FLOAT_TOL)
    return bool(e == 0)


def _is_zero(v: sp.Matrix) -> bool:
    return all(_is_zero_scalar(e) for e in v)


def _scalar(name: str, x: object) -> sp.Expr:
    """A scalar SymPy expression or a real number (0-d arrays unwrapped; never a string, which
    SymPy would evaluate as code)."""
    if isinstance(x, np.ndarray) and x.ndim == 0:
        x = x[()]
    if isinstance(x, sp.Basic):
        if not isinstance(x, sp.Expr):
            raise TypeError(f"{name}: expected a scalar expression, got {type(x).__name__}")
        return x
    v = _args.real(name, x)  # rejects None, strings, bools, complex, NaN and infinities
    return sp.Integer(int(x)) if isinstance(x, (int, np.integer)) else sp.Float(v)


def screw_exp(S: Sequence[sp.Expr], theta: sp.Expr) -> sp.Matrix:
    """``exp([S] theta)`` for a screw axis with ``|omega| = 1`` or ``omega = 0`` (book section 3.3.3.2).

    Examples
    --------
    >>> t = sp.Symbol("t", real=True)
    >>> screw_exp([0, 0, 1, 0, 0, 0], t)[:2, :2]
    Matrix([
    [cos(t), -sin(t)],
    [sin(t),  cos(t)]])
    """
    if isinstance(S, (str, bytes)) or not hasattr(S, "__len__"):
        raise TypeError(f"S: expected a 6-vector screw axis, got {type(S).__name__}")
    Sm = sp.Matrix([_scalar("S", e) for e in (list(S) if not isinstance(S, sp.MatrixBase) else S)])
    if Sm.shape != (6, 1):
        raise InvalidInputError(f"S: expected a 6-vector screw axis, got shape {Sm.shape}")
    theta = _scalar("theta", theta)
    w, v = Sm[:3, 0], Sm[3:, 0]
    T = sp.eye(4)
    if _is_zero(w):
        T[:3, 3] = v * theta
        return T
    if not _is_zero_scalar(w.dot(w) - 1):
        raise InvalidInputError(
            f"S: the rotation part must be a unit vector or zero, got {list(w)}"
        )
    W = skew(w)
    T[:3, :3] = sp.eye(3) + sp.sin(theta) * W + (1 - sp.cos(theta)) * W * W
    T[:3, 3] = (sp.eye(3) * theta + (1 - sp.cos(theta)) * W + (theta - sp.sin(theta)) * W * W) * v
    return T


def trans_inv(T: sp.Matrix) -> sp.Matrix:
    """Inverse of a homogeneous transform."""
    R, p = T[:3, :3], T[:3, 3]
    out = sp.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T * p
    return out


def adjoint(T: sp.Matrix) -> sp.Matrix:
    """``[Ad_T] = [[R, 0], [[p]R, R]]`` (book section 3.3.2)."""
    R, p = T[:3, :3], T[:3, 3]
    A = sp.zeros(6, 6)
    A[:3, :3] = R
    A[3:, 3:] = R
    A[3:, :3] = skew(p) * R
    return A


def ad(V: Sequence[sp.Expr]) -> sp.Matrix:
    """``[ad_V] = [[[w], 0], [[v], [w]]]`` (book section 8.2.2)."""
    Vm = sp.Matrix(V)
    A = sp.zeros(6, 6)
    A[:3, :3] = skew(Vm[:3, 0])
    A[3:, 3:] = skew(Vm[:3, 0])
    A[3:, :3] = skew(Vm[3:, 0])
    return A


def spatial_inertia(
    m: sp.Expr, I: sp.Matrix | Sequence[sp.Expr] | None = None, com: Sequence[sp.Expr] | None = None
) -> sp.Matrix:
    """Spatial inertia of a body of mass ``m`` (book section 8.2.1).

    ``I`` is the rotational inertia about the centre of mass (3x3, or the 3 principal moments;
    ``None`` for a point mass); ``com`` is the centre of mass in the frame of expression (default
    the origin). The result is ``[[I + m [c]^T [c], m [c]], [m [c]^T, m 1]]``.

    Examples
    --------
    >>> m, a = sp.symbols("m a", positive=True)
    >>> spatial_inertia(m, com=[a, 0, 0])[:3, :3]
    Matrix([
    [0,      0,      0],
    [0, a**2*m,      0],
    [0,      0, a**2*m]])
    """
    m = _scalar("m", m)
    if I is None:
        Ic = sp.zeros(3, 3)
    else:
        Ic = sp.Matrix(I)
        if Ic.shape in ((3, 1), (1, 3)):
            Ic = sp.diag(*list(Ic))
        if Ic.shape != (3, 3):
            raise InvalidInputError(
                f"I: expected a 3x3 rotational inertia or 3 principal moments, got {Ic.shape}"
            )
    c = sp.Matrix(com) if com is not None else sp.zeros(3, 1)
    C = skew(c)
    G = sp.zeros(6, 6)
    G[:3, :3] = Ic + m * C.T * C
    G[:3, 3:] = m * C
    G[3:, :3] = m * C.T
    G[3:, 3:] = m * sp.eye(3)
    return G


# --------------------------------------------------------------------------------------------------
# Symbolic open chains


def _expand(e: sp.Expr) -> sp.Expr:
    """Cheap normal form for intermediate results: polynomial in sin/cos of single joint angles."""
    return sp.expand(sp.expand_trig(e))


def _reduce_pythagoras(e: sp.Expr) -> sp.Expr:
    """Rewrite ``sin(x)**2`` as ``1 - cos(x)**2`` for every angle ``x``: a canonical polynomial form.

    Reducing modulo ``{sin(x)**2 + cos(x)**2 - 1}`` (a Groebner basis, one per angle) is exact and
    much faster than ``trigsimp`` on the large expanded sums a chain produces.
    """
    e = sp.expand(sp.expand_trig(e))
    sins = sorted({a for a in e.atoms(sp.sin)}, key=sp.default_sort_key)
    if not sins:
        return e
    rep = {}
    for k, sn in enumerate(sins):
        x = sn.args[0]
        rep[sn] = sp.Symbol(f"_s{k}")
        rep[sp.cos(x)] = sp.Symbol(f"_c{k}")
    ep = sp.expand(e.xreplace(rep))
    back = {v: k for k, v in rep.items()}
    for sn in sins:
        S_, C_ = rep[sn], rep[sp.cos(sn.args[0])]
        ep = sp.expand(ep.subs(S_**2, 1 - C_**2)) if ep.has(S_) else ep
        # odd powers keep one sin: s**3 -> s (1 - c**2)
        while any(isinstance(t, sp.Pow) and t.base == S_ and t.exp > 1 for t in ep.atoms(sp.Pow)):
            # replace() calls both lambdas before the loop moves on: S_ and C_ are current.
            ep = sp.expand(
                ep.replace(
                    lambda t: isinstance(t, sp.Pow) and t.base == S_ and t.exp > 1,  # noqa: B023
                    lambda t: S_ ** (t.exp - 2) * (1 - C_**2),  # noqa: B023
                )
            )
    return ep.xreplace(back)


def _simp(e: sp.Expr) -> sp.Expr:
    """Final simplification of a dynamics entry (sin^2 + cos^2 = 1, then angle sums, then factor)."""
    e = _reduce_pythagoras(e)
    if e.is_number:
        return e
    return sp.factor_terms(sp.trigsimp(e))


class SymbolicChain:
    """An open chain whose description may contain symbols (the symbolic twin of ``OpenChain``).

    Parameters
    ----------
    screws : (6, n) SymPy matrix or list of 6-vectors
        Space-frame screw axes ``S_i`` (book section 4.1), omega unit or zero.
    link_frames : list of n 4x4 matrices
        ``M_{0,i}``: the frame of link ``i`` (in which ``inertias[i]`` is expressed) at the home
        configuration, relative to the base.
    inertias : list of n 6x6 matrices
        Spatial inertias ``G_i`` in the link frames (:func:`spatial_inertia`).
    q : joint symbols (default ``theta1..thetan``, with ``dtheta``/``ddtheta`` rates).
    ee_frame : optional 4x4 home end-effector frame ``M`` (used by :meth:`mr_lists`).

    Examples
    --------
    >>> arm = planar_2r()
    >>> M = arm.mass_matrix()
    >>> M[0, 1], M[1, 1]
    (L2*m2*(L1*cos(theta2) + L2), L2**2*m2)
    >>> arm.velocity_forces()[1]
    L1*L2*dtheta1**2*m2*sin(theta2)
    """

    def __init__(
        self,
        screws: sp.Matrix | Sequence[Sequence[sp.Expr]],
        link_frames: Sequence[sp.Matrix],
        inertias: Sequence[sp.Matrix],
        q: Sequence[sp.Symbol] | None = None,
        ee_frame: sp.Matrix | None = None,
        name: str = "theta",
    ) -> None:
        S = (
            sp.Matrix(screws)
            if isinstance(screws, sp.MatrixBase)
            else sp.Matrix.hstack(*[sp.Matrix(s) for s in screws])
        )
        if S.rows != 6:
            raise InvalidInputError(
                f"screws: expected (6, n) with screw axes as columns, got {S.shape}"
            )
        n = S.cols
        if len(link_frames) != n:
            raise InvalidInputError(
                f"link_frames: expected {n} frames M_(0,i), got {len(link_frames)}"
            )
        if len(inertias) != n:
            raise InvalidInputError(f"inertias: expected {n} spatial inertias, got {len(inertias)}")
        self.S = S
        self.n = n
        self.link_frames = [sp.Matrix(Mi) for Mi in link_frames]
        self.inertias = [sp.Matrix(Gi) for Gi in inertias]
        for i, (Mi, Gi) in enumerate(zip(self.link_frames, self.inertias)):
            if Mi.shape != (4, 4):
                raise InvalidInputError(f"link_frames[{i}]: expected 4x4, got {Mi.shape}")
            if Gi.shape != (6, 6):
                raise InvalidInputError(f"inertias[{i}]: expected 6x6, got {Gi.shape}")
            if sp.simplify(Gi - Gi.T) != sp.zeros(6, 6):
                raise InvalidInputError(f"inertias[{i}]: a spatial inertia must be symmetric")
        self.ee_frame = sp.Matrix(ee_frame) if ee_frame is not None else self.link_frames[-1]
        qq, dq, ddq = joint_symbols(n, name)
        if q is not None:
            q = list(q)
            if len(q) != n:
                raise InvalidInputError(f"q: expected {n} joint symbols, got {len(q)}")
            qq = q
            dq = [sp.Symbol(f"d{s.name}", real=True) for s in q]
            ddq = [sp.Symbol(f"dd{s.name}", real=True) for s in q]
        self.q, self.dq, self.ddq = qq, dq, ddq
        self._cache: dict[str, object] = {}

    # -- kinematics ---------------------------------------------------------------------------------
    def _exps(self) -> list[sp.Matrix]:
        if "exps" not in self._cache:
            self._cache["exps"] = [screw_exp(self.S[:, i], self.q[i]) for i in range(self.n)]
        return self._cache["exps"]  # type: ignore[return-value]

    def link_transform(self, i: int) -> sp.Matrix:
        """``T_{0,i}(theta) = e^{[S_1]theta_1} ... e^{[S_i]theta_i} M_{0,i}`` (0-based ``i``)."""
        T = sp.eye(4)
        for k in range(i + 1):
            T = T * self._exps()[k]
        return (T * self.link_frames[i]).applyfunc(_expand)

    def space_jacobian(self) -> sp.Matrix:
        """``J_s(theta)``: columns ``Ad_{e^{[S_1]theta_1}...e^{[S_{i-1}]theta_{i-1}}} S_i`` (book section 5.1.1)."""
        if "Js" not in self._cache:
            cols, T = [], sp.eye(4)
            for i in range(self.n):
                cols.append(adjoint(T) * self.S[:, i])
                T = T * self._exps()[i]
            self._cache["Js"] = sp.Matrix.hstack(*cols).applyfunc(_expand)
        return self._cache["Js"]  # type: ignore[return-value]

    def link_jacobian(self, i: int) -> sp.Matrix:
        """``J_ib``: body twist of link ``i`` in its own frame is ``J_ib dtheta`` (book section 8.4)."""
        Js = self.space_jacobian()
        Ti_inv = trans_inv(self.link_transform(i))
        J = adjoint(Ti_inv) * Js
        J[:, i + 1 :] = sp.zeros(6, self.n - i - 1)
        return J.applyfunc(_expand)

    # -- dynamics by the Lagrangian -----------------------------------------------------------------
    def mass_matrix(self) -> sp.Matrix:
        """``M(theta) = sum_i J_ib^T G_i J_ib`` (book section 8.4), simplified."""
        if "M" not in self._cache:
            M = sp.zeros(self.n, self.n)
            for i in range(self.n):
                J = self.link_jacobian(i)
                M += J.T * self.inertias[i] * J
            self._cache["M"] = M.applyfunc(_simp)
        return self._cache["M"]  # type: ignore[return-value]

    def christoffel(self) -> list[sp.Matrix]:
        """Christoffel symbols ``Gamma[i][j, k]`` of ``M(theta)``; ``c_i = dtheta^T Gamma_i dtheta``."""
        if "Gamma" not in self._cache:
            self._cache["Gamma"] = christoffel_symbols(self.mass_matrix(), self.q)
        return self._cache["Gamma"]  # type: ignore[return-value]

    def coriolis_matrix(self) -> sp.Matrix:
        """``C(theta, dtheta)``, ``C_ij = sum_k Gamma_ijk dtheta_k``."""
        v = sp.Matrix(self.dq)
        return sp.Matrix.vstack(*[(G * v).T for G in self.christoffel()]).applyfunc(_simp)

    def velocity_forces(self) -> sp.Matrix:
        """``c(theta, dtheta) = C(theta, dtheta) dtheta`` (Coriolis and centripetal terms)."""
        v = sp.Matrix(self.dq)
        return sp.Matrix([_simp((v.T * G * v)[0, 0]) for G in self.christoffel()])

    def kinetic_energy(self) -> sp.Expr:
        """``K = 1/2 dtheta^T M(theta) dtheta``."""
        v = sp.Matrix(self.dq)
        return sp.expand((v.T * self.mass_matrix() * v)[0, 0] / 2)

    def centres_of_mass(self) -> list[sp.Matrix]:
        """The centre of mass of each link in the base frame, as a function of ``theta``."""
        out = []
        for i, G in enumerate(self.inertias):
            m = G[3, 3]
            # Lower-left block is m [c]^T = -m [c].
            Cm = -G[3:, :3]
            c_link = sp.Matrix([Cm[2, 1], Cm[0, 2], Cm[1, 0]]) / m if m != 0 else sp.zeros(3, 1)
            T = self.link_transform(i)
            out.append((T[:3, :3] * c_link + T[:3, 3]).applyfunc(_expand))
        return out

    def potential_energy(self, g: Sequence[sp.Expr] = (0, 0, -sp.Symbol("g"))) -> sp.Expr:
        """``P(theta) = - sum_i m_i g^T p_i(theta)`` with ``p_i`` the centre of mass of link ``i``."""
        gv = sp.Matrix(g)
        return _simp(
            -sp.Add(
                *[G[3, 3] * (gv.T * p)[0, 0] for G, p in zip(self.inertias, self.centres_of_mass())]
            )
        )

    def gravity_forces(self, g: Sequence[sp.Expr] = (0, 0, -sp.Symbol("g"))) -> sp.Matrix:
        """``g(theta) = dP/dtheta``."""
        P = self.potential_energy(g)
        return sp.Matrix([_simp(sp.diff(P, qi)) for qi in self.q])

    def lagrangian(self, g: Sequence[sp.Expr] = (0, 0, -sp.Symbol("g"))) -> sp.Expr:
        """``L = K - P``."""
        return self.kinetic_energy() - self.potential_energy(g)

    def equations_of_motion(
        self, g: Sequence[sp.Expr] = (0, 0, -sp.Symbol("g"))
    ) -> EquationsOfMotion:
        """``tau = M ddtheta + c + g`` from the chain's Lagrangian, split and labelled."""
        return lagrangian_dynamics(self.lagrangian(g), self.q, self.dq, self.ddq)

    # -- dynamics by Newton-Euler (a second, independent derivation) --------------------------------
    def rnea(
        self,
        g: Sequence[sp.Expr] = (0, 0, -sp.Symbol("g")),
        f_tip: Sequence[sp.Expr] | None = None,
        dq: Sequence[sp.Expr] | None = None,
        ddq: Sequence[sp.Expr] | None = None,
        simplify: bool = True,
    ) -> sp.Matrix:
        """Inverse dynamics by the recursive Newton-Euler algorithm on symbols (book section 8.3.2).

        Forward: ``T_{i,i-1} = e^{-[A_i]theta_i} M_{i,i-1}``,
        ``V_i = Ad_{T_{i,i-1}} V_{i-1} + A_i dtheta_i``,
        ``dV_i = Ad_{T_{i,i-1}} dV_{i-1} + ad_{V_i} A_i dtheta_i + A_i ddtheta_i`` with
        ``dV_0 = (0, -g)``. Backward: ``F_i = Ad^T_{T_{i+1,i}} F_{i+1} + G_i dV_i - ad^T_{V_i} G_i V_i``,
        ``tau_i = F_i^T A_i``. ``f_tip`` is the wrench applied by the end-effector, in ``ee_frame``.
        """
        n = self.n
        dq = sp.Matrix(self.dq if dq is None else dq)
        ddq = sp.Matrix(self.ddq if ddq is None else ddq)
        Ms = self.link_frames + [self.ee_frame]
        A = [adjoint(trans_inv(self.link_frames[i])) * self.S[:, i] for i in range(n)]
        V = sp.zeros(6, 1)
        dV = sp.Matrix([0, 0, 0] + [-e for e in g])
        Tback: list[sp.Matrix] = []  # T_{i,i-1}
        Vs, dVs = [], []
        for i in range(n):
            M_prev_i = trans_inv(Ms[i - 1]) * Ms[i] if i > 0 else Ms[0]
            T = screw_exp(-A[i], self.q[i]) * trans_inv(M_prev_i)
            Ad = adjoint(T)
            V = Ad * V + A[i] * dq[i]
            dV = Ad * dV + ad(V) * A[i] * dq[i] + A[i] * ddq[i]
            Tback.append(T)
            Vs.append(V)
            dVs.append(dV)
        F = sp.Matrix(f_tip) if f_tip is not None else sp.zeros(6, 1)
        T_next = trans_inv(trans_inv(Ms[n - 1]) * Ms[n])  # T_{n+1,n}
        tau = sp.zeros(n, 1)
        for i in reversed(range(n)):
            G = self.inertias[i]
            F = adjoint(T_next).T * F + G * dVs[i] - ad(Vs[i]).T * G * Vs[i]
            tau[i] = (F.T * A[i])[0, 0]
            T_next = Tback[i]
        return tau.applyfunc(_simp) if simplify else tau.applyfunc(sp.expand)

    # -- interop ------------------------------------------------------------------------------------
    def mr_lists(self) -> tuple[list[sp.Matrix], list[sp.Matrix], sp.Matrix]:
        """``(Mlist, Glist, Slist)`` in the reference package's convention (``M_{i-1,i}``, n + 1 of them)."""
        Ms = self.link_frames + [self.ee_frame]
        Mlist = [Ms[0]] + [trans_inv(Ms[i - 1]) * Ms[i] for i in range(1, self.n + 1)]
        return Mlist, list(self.inertias), self.S

    @classmethod
    def from_mr_lists(
        cls,
        Mlist: Sequence[sp.Matrix],
        Glist: Sequence[sp.Matrix],
        Slist: sp.Matrix,
        q: Sequence[sp.Symbol] | None = None,
    ) -> SymbolicChain:
        """From the reference package's ``Mlist`` (``M_{i-1,i}``, n + 1 frames), ``Glist``, ``Slist``."""
        S = sp.Matrix(Slist)
        n = S.cols
        if len(Mlist) != n + 1:
            raise InvalidInputError(
                f"Mlist: expected {n + 1} frames M_(i-1,i) (links and end-effector), got {len(Mlist)}"
            )
        frames, T = [], sp.eye(4)
        for Mi in Mlist:
            T = T * sp.Matrix(Mi)
            frames.append(T)
        return cls(S, frames[:n], Glist, q=q, ee_frame=frames[n])

    def lambdify(self, expr: sp.Expr | sp.Matrix, params: dict | None = None):  # type: ignore[no-untyped-def]
        """A NumPy function ``f(theta, dtheta, ddtheta)`` of an expression after substituting ``params``."""
        e = expr.subs(params or {})
        return sp.lambdify((self.q, self.dq, self.ddq), e, "numpy")


def planar_2r(point_masses: bool = True) -> SymbolicChain:
    """The 2R arm of the book's section 8.1.1 (links ``L1``, ``L2``, masses ``m1``, ``m2`` at the link ends).

    Joint axes along ``z`` through the origin and ``(L1, 0, 0)``; link frames at the masses. With
    ``point_masses=False`` each link also has a scalar inertia ``I1``, ``I2`` about ``z`` at its mass.
    """
    L1, L2, m1, m2 = sp.symbols("L1 L2 m1 m2", positive=True)
    S = sp.Matrix([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -L1, 0]]).T
    M1 = sp.eye(4)
    M1[0, 3] = L1
    M2 = sp.eye(4)
    M2[0, 3] = L1 + L2
    if point_masses:
        G1, G2 = spatial_inertia(m1), spatial_inertia(m2)
    else:
        I1, I2 = sp.symbols("I1 I2", positive=True)
        G1, G2 = spatial_inertia(m1, [0, 0, I1]), spatial_inertia(m2, [0, 0, I2])
    return SymbolicChain(S, [M1, M2], [G1, G2])


def rp_robot() -> SymbolicChain:
    """The RP robot of exercise 8.1 (figure 8.1), in the plane ``z = 0`` with gravity ``(0, -g, 0)``.

    Joint 1 revolute about ``z`` at the origin; joint 2 prismatic along link 1. Link 1 has mass
    ``m1`` and inertia ``I1`` with its centre of mass at ``L1``; link 2 has mass ``m2`` and inertia
    ``I2`` with its centre of mass at distance ``theta2`` from joint 1.
    """
    L1, m1, m2, I1, I2 = sp.symbols("L1 m1 m2 I1 I2", positive=True)
    S = sp.Matrix([[0, 0, 1, 0, 0, 0], [0, 0, 0, 1, 0, 0]]).T
    M1 = sp.eye(4)
    M1[0, 3] = L1
    return SymbolicChain(
        S, [M1, sp.eye(4)], [spatial_inertia(m1, [0, 0, I1]), spatial_inertia(m2, [0, 0, I2])]
    )
