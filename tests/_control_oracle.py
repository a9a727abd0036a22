"""NumPy twins of the control laws of ``mrkit.control`` (chapter 11), an independent oracle
for the core laws: the task-space, force, hybrid and impedance laws written with NumPy and
``mrkit.se3`` term by term as in the book (eqs. 11.16, 11.37, 11.50, 11.61-11.63, section 11.7),
the joint velocity PI in NumPy, and the joint torque laws through ``_core.control_joint`` with
the integral kept here. :func:`numpy_twin` builds the twin of a library controller (same gains,
model and gravity); simulated, it runs through the callback path of ``mrkit.control.simulate``."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mrkit import _args, _core, se3
from mrkit.control.controllers import ReferenceSample, State
from mrkit.errors import InvalidInputError

_F = NDArray[np.float64]

__all__ = [
    "numpy_twin",
    "Controller",
    "JointVelocityPI",
    "JointPID",
    "PDGravity",
    "ComputedTorque",
    "TaskVelocityPI",
    "TaskComputedTorque",
    "ForceControl",
    "HybridMotionForce",
    "Impedance",
    "check_gain",
]

_G = (0.0, 0.0, -9.81)


# --------------------------------------------------------------------------------------------
# validation


def check_gain(name: str, k: Any, n: int, *, matrix: bool = False) -> _F:
    """A gain as a float array: a scalar or (n,) (diagonal), or with ``matrix=True`` also a
    symmetric positive-semidefinite (n, n) matrix. Returns (n,) or (n, n).

    """
    a = _args.array(name, k)
    if a.ndim == 0:
        a = np.full(n, float(a))
    if a.shape == (n,):
        if np.any(a < 0):
            raise InvalidInputError(f"{name}: gains must be non-negative, got {a}")
        return a
    if matrix and a.shape == (n, n):
        if not np.allclose(a, a.T, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(a).max())):
            raise InvalidInputError(f"{name}: a gain matrix must be symmetric")
        if np.linalg.eigvalsh(a).min() < -1e-12 * max(1.0, np.abs(a).max()):
            raise InvalidInputError(f"{name}: a gain matrix must be positive semidefinite")
        return a
    want = f"a scalar, ({n},)" + (f" or ({n}, {n})" if matrix else "")
    raise InvalidInputError(f"{name}: expected {want} gains, got shape {a.shape}")


def _apply(k: _F, x: _F) -> _F:
    return k @ x if k.ndim == 2 else k * x


def _model(model: Any, name: str = "model") -> Any:
    if not isinstance(model, _core.OpenChain):
        raise TypeError(
            f"{name}: expected an OpenChain with mass properties, got {type(model).__name__}"
        )
    try:
        model.mass_matrix(np.zeros(model.dof))
    except ValueError as e:
        raise InvalidInputError(
            f"{name}: the controller model needs mass properties ({e})"
        ) from None
    return model


def _vec3(g: ArrayLike, name: str) -> _F:
    return _args.vector(name, g, 3)


# --------------------------------------------------------------------------------------------
# state and reference


def _inputs(t: Any, state: Any, ref: Any) -> float:
    """Check the arguments of a controller call: the time, a :class:`State` and a
    :class:`ReferenceSample`."""
    if not isinstance(state, State):
        raise TypeError(f"state: expected a mrkit.control.State, got {type(state).__name__}")
    if not isinstance(ref, ReferenceSample):
        raise TypeError(f"ref: expected a mrkit.control.ReferenceSample, got {type(ref).__name__}")
    return _args.real("t", t)


def _need(ref: ReferenceSample, name: str, who: str) -> _F:
    v = getattr(ref, name)
    if v is None:
        raise InvalidInputError(f"reference: {who} needs the reference's {name!r}")
    return np.asarray(v, dtype=float)


class Controller:
    """Base class: ``output``, ``reset()``, integrator bookkeeping."""

    output = "torque"

    def __init__(self) -> None:
        self._eint: _F | None = None
        self._t_last: float | None = None
        self._e_last: _F | None = None

    def reset(self) -> None:
        """Clear the integral terms (called by :func:`mrkit.control.simulate` before a run)."""
        self._eint = None
        self._t_last = None
        self._e_last = None

    def _integral(self, t: float, e: _F) -> _F:
        """Left Riemann sum of e over the call times: the value before adding the current e."""
        if self._eint is None or self._t_last is None or self._e_last is None:
            self._eint = np.zeros_like(e)
        else:
            self._eint = self._eint + (t - self._t_last) * self._e_last
        self._t_last, self._e_last = t, e
        return self._eint

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:  # pragma: no cover
        raise NotImplementedError


# --------------------------------------------------------------------------------------------
# joint space


class JointVelocityPI(Controller):
    """Joint velocity control (exercise 11.4): ``dtheta = dtheta_d + Kp e + Ki int e``."""

    output = "velocity"

    def __init__(self, kp: Any, ki: Any = 0.0, *, n: int, feedforward: bool = True) -> None:
        super().__init__()
        # A joint count beyond any robot (the gain vectors would fill the memory) is refused.
        self.n = n = _args.count("n", n, minimum=1, maximum=100_000)
        self.kp = check_gain("Kp", kp, n)
        self.ki = check_gain("Ki", ki, n)
        self.feedforward = _args.boolean("feedforward", feedforward)

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        e = _need(ref, "theta", "JointVelocityPI") - state.theta
        u = self.kp * e + self.ki * self._integral(t, e)
        if self.feedforward and ref.dtheta is not None:
            u = u + ref.dtheta
        return np.asarray(u, dtype=float)


class _JointTorque(Controller):
    kind = ""

    def __init__(self, model: Any, kp: Any, ki: Any, kd: Any, g: ArrayLike) -> None:
        super().__init__()
        self.model = model
        n = model.dof
        self.kp = check_gain("Kp", kp, n)
        self.ki = check_gain("Ki", ki, n)
        self.kd = check_gain("Kd", kd, n)
        self.g = _vec3(g, "g")

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        td = _need(ref, "theta", type(self).__name__)
        n = td.shape[0]
        dtd = ref.dtheta if ref.dtheta is not None else np.zeros(n)
        ddtd = ref.ddtheta if ref.ddtheta is not None else np.zeros(n)
        eint = self._integral(t, td - state.theta)
        return _core.control_joint(
            self.model,
            self.kind,
            state.theta,
            state.dtheta,
            eint,
            td,
            dtd,
            ddtd,
            self.kp,
            self.ki,
            self.kd,
            self.g,
        )


class JointPID(_JointTorque):
    """PID torque control (eq. 11.32), no model: ``tau = Kp e + Ki int e + Kd de``.

    ``model`` is only used for the number of joints (any OpenChain with inertias).

    """

    kind = "pid"

    def __init__(self, model: Any, kp: Any, ki: Any = 0.0, kd: Any = 0.0) -> None:
        super().__init__(_model(model), kp, ki, kd, _G)


class PDGravity(_JointTorque):
    """PD (optionally PID) control plus gravity compensation (eq. 11.38):
    ``tau = Kp e + Ki int e + Kd de + g~(theta)`` with g~ from ``model`` and ``g``."""

    kind = "pid_gravity"

    def __init__(self, model: Any, kp: Any, kd: Any, ki: Any = 0.0, g: ArrayLike = _G) -> None:
        super().__init__(_model(model), kp, ki, kd, g)


class ComputedTorque(_JointTorque):
    """Computed torque (eq. 11.35): ``tau = M~(theta)(ddtheta_d + Kp e + Ki int e + Kd de) + h~``,
    with M~, h~ from ``model`` (which may differ from the simulated robot) and gravity ``g``.

    """

    kind = "computed_torque"

    def __init__(self, model: Any, kp: Any, ki: Any, kd: Any, g: ArrayLike = _G) -> None:
        super().__init__(_model(model), kp, ki, kd, g)


# --------------------------------------------------------------------------------------------
# task space


def _x_err(X: _F, Xd: _F) -> tuple[_F, _F]:
    """(X_err, X^-1 X_d) with [X_err] = log(X^-1 X_d) (eq. 11.16), a body twist (omega, v)."""
    Xbd = se3.inverse(X) @ Xd
    return np.asarray(se3.log(Xbd), dtype=float), Xbd


def _dj_dtheta(J: _F, dtheta: _F) -> _F:
    """dJ_b/dt dtheta, exactly: with dJ_bi/dtheta_j = [ad_{J_bi}] J_bj for j > i (and 0 for
    j <= i), dJ_b/dt dtheta = sum_i [ad_{J_bi dtheta_i}] sum_{j>i} J_bj dtheta_j."""
    cols = (J * dtheta).T  # (n, 6): J_bi dtheta_i
    after = np.zeros_like(cols)
    acc = np.zeros(6)
    for i in range(cols.shape[0] - 1, -1, -1):
        after[i] = acc
        acc = acc + cols[i]
    return np.asarray(np.sum(se3.bracket(cols, after), axis=0), dtype=float)


class TaskVelocityPI(Controller):
    """Task-space velocity control (eq. 11.16; the mobile-manipulation project's feedback):
    ``V_b = [Ad_{X^-1 X_d}] V_d + Kp X_err + Ki int X_err``, commanded as ``dtheta = J_b^+ V_b``.

    ``reference.X`` is X_d (4, 4) and ``reference.V`` (optional) the body twist of X_d.
    """

    output = "velocity"

    def __init__(self, chain: Any, kp: Any, ki: Any = 0.0) -> None:
        super().__init__()
        if not isinstance(chain, _core.OpenChain):
            raise TypeError(f"chain: expected an OpenChain, got {type(chain).__name__}")
        self.chain = chain
        self.kp = check_gain("Kp", kp, 6, matrix=True)
        self.ki = check_gain("Ki", ki, 6, matrix=True)
        self.last_error: _F = np.zeros(6)

    def twist(self, t: float, state: State, ref: ReferenceSample) -> _F:
        """The commanded end-effector body twist V_b."""
        t = _inputs(t, state, ref)
        X = self.chain.fk(state.theta)
        xe, Xbd = _x_err(X, _need(ref, "X", "TaskVelocityPI"))
        self.last_error = xe
        v = _apply(self.kp, xe) + _apply(self.ki, self._integral(t, xe))
        if ref.V is not None:
            v = v + se3.adjoint(Xbd) @ np.asarray(ref.V, dtype=float)
        return np.asarray(v, dtype=float)

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        v = self.twist(t, state, ref)
        return np.asarray(np.linalg.pinv(self.chain.jacobian_body(state.theta)) @ v, dtype=float)


class _TaskTorque(Controller):
    def __init__(self, model: Any, g: ArrayLike) -> None:
        super().__init__()
        self.model = _model(model)
        self.g = _vec3(g, "g")
        self.last_error: _F = np.zeros(6)

    def _terms(self, state: State) -> tuple[_F, _F, _F, _F]:
        """(J_b, Lambda, h = c + g, dJ dtheta) of the model at the state."""
        th, dth = state.theta, state.dtheta
        J = self.model.jacobian_body(th)
        Mm = self.model.mass_matrix(th)
        Lam = np.linalg.pinv(J @ np.linalg.solve(Mm, J.T))
        h = self.model.rnea(th, dth, np.zeros_like(th), g=self.g)
        return J, Lam, h, _dj_dtheta(J, dth)

    def _motion(
        self, t: float, state: State, ref: ReferenceSample, kp: _F, ki: _F, kd: _F, who: str
    ) -> tuple[_F, _F, _F, _F]:
        """(a, X_err, V_err, X^-1 X_d): the commanded body acceleration of eq. 11.37."""
        X = self.model.fk(state.theta)
        xe, Xbd = _x_err(X, _need(ref, "X", who))
        Ad = se3.adjoint(Xbd)
        Vd = Ad @ np.asarray(ref.V, dtype=float) if ref.V is not None else np.zeros(6)
        V = self.model.jacobian_body(state.theta) @ state.dtheta
        ve = Vd - V
        a = _apply(kp, xe) + _apply(ki, self._integral(t, xe)) + _apply(kd, ve)
        if ref.dV is not None:
            # with Y = X^-1 X_d: dY/dt Y^-1 = [Ad_Y V_d] - [V], so
            # d/dt([Ad_Y] V_d) = [Ad_Y] dV_d + [ad_{Ad_Y V_d - V}] Ad_Y V_d
            #                  = [Ad_Y] dV_d - [ad_V] [Ad_Y] V_d
            a = a + Ad @ np.asarray(ref.dV, dtype=float) - se3.ad(V) @ Vd
        elif ref.V is not None:
            a = a - se3.ad(V) @ Vd
        self.last_error = xe
        return a, xe, ve, Xbd


class TaskComputedTorque(_TaskTorque):
    """Task-space computed torque (eq. 11.37):
    ``tau = J_b^T Lambda~ (a - dJ_b dtheta) + h~``, ``a = d/dt(V_d) + Kp X_err + Ki int X_err +
    Kd V_err`` (all in the end-effector frame)."""

    def __init__(self, model: Any, kp: Any, ki: Any, kd: Any, g: ArrayLike = _G) -> None:
        super().__init__(model, g)
        self.kp = check_gain("Kp", kp, 6, matrix=True)
        self.ki = check_gain("Ki", ki, 6, matrix=True)
        self.kd = check_gain("Kd", kd, 6, matrix=True)

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        J, Lam, h, djdq = self._terms(state)
        a, *_ = self._motion(t, state, ref, self.kp, self.ki, self.kd, "TaskComputedTorque")
        return np.asarray(J.T @ (Lam @ (a - djdq)) + h, dtype=float)


class ForceControl(Controller):
    """Force control with gravity compensation (eq. 11.50):
    ``tau = g~(theta) + J_b^T (F_d + Kfp F_e + Kfi int F_e)``, ``F_e = F_d - F`` with F the
    measured wrench the end-effector applies to the environment (``state.wrench``), in {b}.
    Add ``kv`` (velocity damping, ``- J_b^T Kv V_b``) to damp motion when not in contact."""

    def __init__(
        self, model: Any, kfp: Any, kfi: Any = 0.0, kv: Any = 0.0, g: ArrayLike = _G
    ) -> None:
        super().__init__()
        self.model = _model(model)
        self.kfp = check_gain("Kfp", kfp, 6, matrix=True)
        self.kfi = check_gain("Kfi", kfi, 6, matrix=True)
        self.kv = check_gain("Kv", kv, 6, matrix=True)
        self.g = _vec3(g, "g")

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        Fd = _need(ref, "F", "ForceControl")
        F = state.wrench if state.wrench is not None else np.zeros(6)
        fe = Fd - F
        J = self.model.jacobian_body(state.theta)
        cmd = Fd + _apply(self.kfp, fe) + _apply(self.kfi, self._integral(t, fe))
        cmd = cmd - _apply(self.kv, J @ state.dtheta)
        return np.asarray(self.model.gravity_forces(state.theta, g=self.g) + J.T @ cmd, dtype=float)


class HybridMotionForce(_TaskTorque):
    """Hybrid motion-force control (eqs. 11.61-11.63) with the natural constraints
    ``A V_b = 0`` (``constraints``: k x 6 rows, in the end-effector frame, or a list of indices
    of (omega_x, omega_y, omega_z, v_x, v_y, v_z) that are constrained).

    Motion is controlled in the directions the constraints leave free (task-space computed
    torque through ``P = I - A^T (A Lambda^-1 A^T)^-1 A Lambda^-1``), force in the constrained
    ones (``F_d + Kfp F_e + Kfi int F_e`` through ``I - P``); h~ = c~ + g~ is compensated in
    every direction (the book applies eta through P; compensating gravity everywhere, as force
    control eq. 11.50 does, makes the commanded force the applied one at rest).
    """

    def __init__(
        self,
        model: Any,
        constraints: Any,
        kp: Any,
        ki: Any,
        kd: Any,
        kfp: Any,
        kfi: Any = 0.0,
        g: ArrayLike = _G,
    ) -> None:
        super().__init__(model, g)
        A = _args.array("constraints", constraints)
        raw = np.asarray(constraints)
        if raw.ndim == 1 and raw.dtype.kind in "iu":
            idx = raw
            if np.any(idx < 0) or np.any(idx > 5):
                raise InvalidInputError(f"constraints: indices must be in 0..5, got {idx}")
            A = np.eye(6)[idx]
        A = np.atleast_2d(A)
        if A.ndim != 2 or A.shape[1] != 6 or not 1 <= A.shape[0] <= 6:
            raise InvalidInputError(
                f"constraints: expected (k, 6) rows or indices, got shape {A.shape}"
            )
        self.A = A
        self.kp = check_gain("Kp", kp, 6, matrix=True)
        self.ki = check_gain("Ki", ki, 6, matrix=True)
        self.kd = check_gain("Kd", kd, 6, matrix=True)
        self.kfp = check_gain("Kfp", kfp, 6, matrix=True)
        self.kfi = check_gain("Kfi", kfi, 6, matrix=True)
        self._fint: _F | None = None

    def reset(self) -> None:
        super().reset()
        self._fint = None

    def projection(self, Lam: _F) -> _F:
        """P(theta) = I - A^T (A Lambda^-1 A^T)^-1 A Lambda^-1 (eq. 11.63)."""
        A = self.A
        Li = np.linalg.inv(Lam)
        return np.asarray(np.eye(6) - A.T @ np.linalg.solve(A @ Li @ A.T, A @ Li), dtype=float)

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        J, Lam, h, djdq = self._terms(state)
        P = self.projection(Lam)
        if ref.X is not None:
            a, *_ = self._motion(t, state, ref, self.kp, self.ki, self.kd, "HybridMotionForce")
        else:
            a = -_apply(self.kd, J @ state.dtheta)
        Fd = ref.F if ref.F is not None else np.zeros(6)
        F = state.wrench if state.wrench is not None else np.zeros(6)
        fe = Fd - F
        if self._fint is None:
            self._fint = np.zeros(6)
            self._f_last = (t, fe)
        else:
            t0, f0 = self._f_last
            self._fint = self._fint + (t - t0) * f0
            self._f_last = (t, fe)
        fcmd = Fd + _apply(self.kfp, fe) + _apply(self.kfi, self._fint)
        return np.asarray(J.T @ (P @ (Lam @ (a - djdq)) + (np.eye(6) - P) @ fcmd) + h, dtype=float)


class Impedance(_TaskTorque):
    """Task-space impedance (stiffness) control about X_d (section 11.7):
    ``tau = J_b^T (Lambda~ (dV_d - dJ dtheta) + K X_err + B V_err) + h~``, so that the
    end-effector obeys ``Lambda dV_err + B V_err + K X_err = F_ext`` (the apparent mass is the
    robot's own Lambda; no force sensor is needed). Under a constant wrench F that the
    environment applies to the end-effector, it settles where ``K X_err = -F`` in {b}, i.e. the
    end-effector yields to F with compliance K^-1."""

    def __init__(self, model: Any, stiffness: Any, damping: Any, g: ArrayLike = _G) -> None:
        super().__init__(model, g)
        self.K = check_gain("stiffness", stiffness, 6, matrix=True)
        self.B = check_gain("damping", damping, 6, matrix=True)

    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        J, Lam, h, djdq = self._terms(state)
        z = np.zeros(6)
        a, xe, ve, _ = self._motion(t, state, ref, z, z, z, "Impedance")
        f = Lam @ (a - djdq) + _apply(self.K, xe) + _apply(self.B, ve)
        return np.asarray(J.T @ f + h, dtype=float)


def numpy_twin(c: Any) -> Any:
    """The NumPy twin of the library controller ``c``: the same-named class of this module
    with ``c``'s gains, model and gravity, integrators cleared."""
    cls = globals()[type(c).__name__]
    twin = object.__new__(cls)
    twin.__dict__.update({k: v for k, v in vars(c).items() if not k.startswith("_")})
    Controller.__init__(twin)
    if isinstance(twin, HybridMotionForce):
        twin._fint = None
    if hasattr(cls, "last_error") or isinstance(twin, (TaskVelocityPI, _TaskTorque)):
        twin.last_error = np.zeros(6)
    return twin
