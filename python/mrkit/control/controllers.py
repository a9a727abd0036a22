"""Controllers of chapter 11: small objects mapping ``(t, state, reference)`` to a command.

Every controller has ``output`` (``"torque"`` or ``"velocity"``), ``reset()`` (clears its
integrators) and ``__call__(t, state, ref)`` where ``state`` is a :class:`State` and ``ref`` a
:class:`ReferenceSample`. Integral terms are accumulated inside the controller by the left
Riemann sum over the times it is called at (``eint`` at time t_k is sum_{j<k} e_j (t_{j+1} - t_j)),
the same rule the closed-loop simulation uses in Rust.

Joint space (section 11.3-11.4):

* :class:`JointVelocityPI` (exercise 11.4) -- ``dtheta = dtheta_d + Kp e + Ki int e`` (P with
  ``ki=0``; ``feedforward=False`` drops ``dtheta_d``);
* :class:`JointPID` -- ``tau = Kp e + Ki int e + Kd de`` (eq. 11.32);
* :class:`PDGravity` -- ``tau = Kp e + Ki int e + Kd de + g~(theta)`` (eq. 11.38);
* :class:`ComputedTorque` -- ``tau = M~(theta)(ddtheta_d + Kp e + Ki int e + Kd de) + h~``
  (eq. 11.35).

Each law exists once, in the Rust core (``mrkit::control``): these classes check and hold the
gains and call the core law, one step at a time from ``__call__`` or, inside
:func:`mrkit.control.simulate`, for the whole run in the Rust plant loop. A subclass that
overrides ``__call__``, or any callable ``(t, state, ref) -> command``, runs in the same loop as
a callback, once per control step.

Task space (sections 11.3.2, 11.4.4; end-effector frame {b}, twists (omega, v), body frame):

* :class:`TaskVelocityPI` -- ``V_b = [Ad_{X^-1 X_d}] V_d + Kp X_err + Ki int X_err`` with
  ``[X_err] = log(X^-1 X_d)`` (eq. 11.16), ``dtheta = J_b^+ V_b``;
* :class:`TaskComputedTorque` -- ``tau = J_b^T Lambda~ (a - dJ_b dtheta) + h~`` with the commanded
  acceleration ``a = d/dt([Ad] V_d) + Kp X_err + Ki int X_err + Kd V_err`` (eq. 11.37).

Force (section 11.5-11.7; wrenches (m, f) the end-effector applies to the environment, in {b},
as ``f_tip`` everywhere in mrkit):

* :class:`ForceControl` -- ``tau = g~(theta) + J_b^T (F_d + Kfp F_e + Kfi int F_e)``,
  ``F_e = F_d - F`` (eq. 11.50);
* :class:`HybridMotionForce` -- constraints ``A V_b = 0`` (rows of A, k x 6), projection
  ``P = I - A^T (A Lambda^-1 A^T)^-1 A Lambda^-1`` (eq. 11.63) and
  ``tau = J_b^T (P Lambda~ (a - dJ dtheta) + (I - P) F_cmd) + h~`` (eq. 11.61);
* :class:`Impedance` -- ``tau = J_b^T (Lambda~ (dV_d' - dJ dtheta) + K X_err + B V_err) + h~``:
  the end-effector behaves as a spring K and damper B about X_d with the robot's own apparent
  mass Lambda, so a constant external wrench F gives the steady offset ``K X_err = F``
  (section 11.7, stiffness control without a force sensor).

Gains are scalars, one value per coordinate, or (for task-space and force controllers) a
symmetric positive-semidefinite matrix; a wrong shape or a negative gain raises
:class:`mrkit.InvalidInputError` naming the gain.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ..errors import InvalidInputError

_F = NDArray[np.float64]

__all__ = [
    "LoopSettings",
    "State",
    "ReferenceSample",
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

    Examples
    --------
    >>> check_gain("Kp", 2.0, 3)
    array([2., 2., 2.])
    >>> check_gain("Kp", [1, -1, 1], 3)
    Traceback (most recent call last):
    ...
    mrkit.InvalidInputError: Kp: gains must be non-negative, got [ 1. -1.  1.]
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


@dataclass
class State:
    """The measured state handed to a controller: joint values, rates and (for force control)
    the wrench the end-effector applies to the environment, in {b}."""

    theta: _F
    dtheta: _F
    wrench: _F | None = None


@dataclass
class ReferenceSample:
    """One sample of a reference: joint (``theta``, ``dtheta``, ``ddtheta``), task (``X``
    (4, 4), ``V`` the body twist of X_d in {d}, ``dV`` its derivative) and force (``F``, in
    {b}) parts; a controller reads the parts it needs."""

    theta: _F | None = None
    dtheta: _F | None = None
    ddtheta: _F | None = None
    X: _F | None = None
    V: _F | None = None
    dV: _F | None = None
    F: _F | None = None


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


def _core_law(call: Any) -> Any:
    """Mark a ``__call__`` that evaluates a core law: :func:`mrkit.control.simulate` then runs
    the law in the Rust plant loop (``Controller._simulate``). A subclass overriding
    ``__call__`` loses the mark, and its own ``__call__`` is called back from the loop."""
    call._mrkit_core_law = True
    return call


@dataclass
class LoopSettings:
    """What :func:`mrkit.control.simulate` hands a controller's ``_simulate``: the plant, the
    reference, the checked run settings and the progress callback."""

    plant: Any
    reference: Any
    dt: float
    theta0: _F
    dtheta0: _F
    g: _F
    f_tip: _F | None
    environment: Any
    tau_limit: _F | None
    method: str
    substeps: int
    progress: Any


class Controller:
    """Base class: ``output``, ``reset()``, integrator bookkeeping."""

    output = "torque"

    def _simulate(self, run: LoopSettings) -> dict[str, Any] | None:
        """The whole run in Rust as a dict of logs, or None when this controller and reference
        need the callback path."""
        return None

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
    """Joint velocity control (exercise 11.4): ``dtheta = dtheta_d + Kp e + Ki int e``.

    Examples
    --------
    >>> import numpy as np
    >>> c = JointVelocityPI(kp=20, ki=200, n=1)
    >>> c(0.0, State(np.array([-0.2]), np.zeros(1)), ReferenceSample(np.zeros(1), np.ones(1)))
    array([5.])
    """

    output = "velocity"

    def __init__(self, kp: Any, ki: Any = 0.0, *, n: int, feedforward: bool = True) -> None:
        super().__init__()
        # A joint count beyond any robot (the gain vectors would fill the memory) is refused.
        self.n = n = _args.count("n", n, minimum=1, maximum=100_000)
        self.kp = check_gain("Kp", kp, n)
        self.ki = check_gain("Ki", ki, n)
        self.feedforward = _args.boolean("feedforward", feedforward)

    @_core_law
    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        e = _need(ref, "theta", "JointVelocityPI") - state.theta
        u = self.kp * e + self.ki * self._integral(t, e)
        if self.feedforward and ref.dtheta is not None:
            u = u + ref.dtheta
        return np.asarray(u, dtype=float)

    def _simulate(self, run: LoopSettings) -> dict[str, Any] | None:
        ref = run.reference
        if ref.theta is None or self.n != run.plant.dof:
            return None
        return dict(
            _core.simulate_joint_velocity(
                self.kp,
                self.ki,
                run.theta0,
                run.dtheta0,
                ref.theta,
                ref.dtheta,
                run.dt,
                feedforward=bool(self.feedforward),
                f_tip=run.f_tip,
                progress=run.progress,
                environment=run.environment,
            )
        )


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

    @_core_law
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

    def _simulate(self, run: LoopSettings) -> dict[str, Any] | None:
        ref = run.reference
        if ref.theta is None:
            return None
        return dict(
            _core.simulate_joint_control(
                run.plant,
                self.model,
                self.kind,
                self.kp,
                self.ki,
                self.kd,
                run.theta0,
                run.dtheta0,
                ref.theta,
                ref.dtheta,
                ref.ddtheta,
                run.dt,
                run.g,
                self.g,
                f_tip=run.f_tip,
                tau_limit=run.tau_limit,
                method=run.method,
                substeps=run.substeps,
                progress=run.progress,
                environment=run.environment,
            )
        )


class JointPID(_JointTorque):
    """PID torque control (eq. 11.32), no model: ``tau = Kp e + Ki int e + Kd de``.

    ``model`` is only used for the number of joints (any OpenChain with inertias).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> Mlist = [M, np.eye(4)]; Glist = [np.diag([0.1, 0.1, 0.1, 1, 1, 1])]
    >>> c = JointPID(mrkit.OpenChain(M, S, Mlist, Glist), kp=10, ki=0, kd=2)
    >>> c(0.0, State(np.zeros(1), np.zeros(1)), ReferenceSample(np.array([0.5])))
    array([5.])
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

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> arm = mrkit.OpenChain(M, S, [M, np.eye(4)], [np.diag([0, 0, 0, 2.0, 2, 2])])
    >>> c = ComputedTorque(arm, kp=10, ki=0, kd=0)          # M = 2 about the z joint
    >>> c(0.0, State(np.zeros(1), np.zeros(1)), ReferenceSample(np.array([0.5]), None, np.array([1.0])))
    array([12.])
    """

    kind = "computed_torque"

    def __init__(self, model: Any, kp: Any, ki: Any, kd: Any, g: ArrayLike = _G) -> None:
        super().__init__(_model(model), kp, ki, kd, g)


# --------------------------------------------------------------------------------------------
# task space


class _TaskLaw(Controller):
    """A holder of a core task-space law (``_core.TaskControlLaw``): the gains, the model, its
    gravity and the integrators live in the core object."""

    _law: Any

    def _hold(self, model: Any, law: str, gains: dict[str, _F], g: _F, A: Any = None) -> None:
        self._law = _core.TaskControlLaw(
            model, law, gains, g, constraints=A, label=type(self).__name__
        )

    def reset(self) -> None:
        """Clear the integral terms and the last error."""
        super().reset()
        self._law.reset()

    @property
    def last_error(self) -> _F:
        """The configuration error X_err (6,) of the last call (of the controller's model)."""
        return np.asarray(self._law.last_error)

    @_core_law
    def __call__(self, t: float, state: State, ref: ReferenceSample) -> _F:
        t = _inputs(t, state, ref)
        return np.asarray(
            self._law.command(
                t, state.theta, state.dtheta, state.wrench, ref.X, ref.V, ref.dV, ref.F
            )
        )

    def _simulate(self, run: LoopSettings) -> dict[str, Any] | None:
        ref = run.reference
        self.reset()
        return dict(
            _core.simulate_control_loop(
                run.plant,
                self._law,
                run.theta0,
                run.dtheta0,
                run.dt,
                run.g,
                X=ref.X,
                V=ref.V,
                dV=ref.dV,
                F=ref.F,
                theta_d=ref.theta,
                dtheta_d=ref.dtheta,
                f_tip=run.f_tip,
                environment=run.environment,
                tau_limit=run.tau_limit,
                method=run.method,
                substeps=run.substeps,
                progress=run.progress,
            )
        )


class TaskVelocityPI(_TaskLaw):
    """Task-space velocity control (eq. 11.16; the mobile-manipulation project's feedback):
    ``V_b = [Ad_{X^-1 X_d}] V_d + Kp X_err + Ki int X_err``, commanded as ``dtheta = J_b^+ V_b``.

    ``reference.X`` is X_d (4, 4) and ``reference.V`` (optional) the body twist of X_d.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> arm = mrkit.robots.ur5()
    >>> c = TaskVelocityPI(arm, kp=2.0)
    >>> th = np.full(6, 0.3)
    >>> Xd = arm.fk(th) @ mrkit.se3.exp([0, 0, 0, 0.01, 0, 0])     # 1 cm along x of {b}
    >>> dth = c(0.0, State(th, np.zeros(6)), ReferenceSample(X=Xd))
    >>> np.round(arm.jacobian_body(th) @ dth, 12) + 0.0           # V_b = Kp X_err
    array([0.  , 0.  , 0.  , 0.02, 0.  , 0.  ])
    """

    output = "velocity"

    def __init__(self, chain: Any, kp: Any, ki: Any = 0.0) -> None:
        super().__init__()
        if not isinstance(chain, _core.OpenChain):
            raise TypeError(f"chain: expected an OpenChain, got {type(chain).__name__}")
        self.chain = chain
        self.kp = check_gain("Kp", kp, 6, matrix=True)
        self.ki = check_gain("Ki", ki, 6, matrix=True)
        self._hold(chain, "velocity_pi", {"kp": self.kp, "ki": self.ki}, np.array(_G))


class _TaskTorque(_TaskLaw):
    def __init__(self, model: Any, g: ArrayLike) -> None:
        super().__init__()
        self.model = _model(model)
        self.g = _vec3(g, "g")


class TaskComputedTorque(_TaskTorque):
    """Task-space computed torque (eq. 11.37):
    ``tau = J_b^T Lambda~ (a - dJ_b dtheta) + h~``, ``a = d/dt(V_d) + Kp X_err + Ki int X_err +
    Kd V_err`` (all in the end-effector frame)."""

    def __init__(self, model: Any, kp: Any, ki: Any, kd: Any, g: ArrayLike = _G) -> None:
        super().__init__(model, g)
        self.kp = check_gain("Kp", kp, 6, matrix=True)
        self.ki = check_gain("Ki", ki, 6, matrix=True)
        self.kd = check_gain("Kd", kd, 6, matrix=True)
        self._hold(
            self.model, "computed_torque", {"kp": self.kp, "ki": self.ki, "kd": self.kd}, self.g
        )


class ForceControl(_TaskTorque):
    """Force control with gravity compensation (eq. 11.50):
    ``tau = g~(theta) + J_b^T (F_d + Kfp F_e + Kfi int F_e)``, ``F_e = F_d - F`` with F the
    measured wrench the end-effector applies to the environment (``state.wrench``), in {b}.
    Add ``kv`` (velocity damping, ``- J_b^T Kv V_b``) to damp motion when not in contact."""

    def __init__(
        self, model: Any, kfp: Any, kfi: Any = 0.0, kv: Any = 0.0, g: ArrayLike = _G
    ) -> None:
        super().__init__(model, g)
        self.kfp = check_gain("Kfp", kfp, 6, matrix=True)
        self.kfi = check_gain("Kfi", kfi, 6, matrix=True)
        self.kv = check_gain("Kv", kv, 6, matrix=True)
        self._hold(self.model, "force", {"kfp": self.kfp, "kfi": self.kfi, "kv": self.kv}, self.g)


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
        gains = {"kp": self.kp, "ki": self.ki, "kd": self.kd, "kfp": self.kfp, "kfi": self.kfi}
        self._hold(self.model, "hybrid", gains, self.g, A)

    def projection(self, Lam: ArrayLike) -> _F:
        """P(theta) = I - A^T (A Lambda^-1 A^T)^-1 A Lambda^-1 (eq. 11.63) for the task-space
        mass matrix ``Lam`` (6, 6): the core's projection."""
        return np.asarray(_core.hybrid_projection(Lam, self.A))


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
        self._hold(self.model, "impedance", {"stiffness": self.K, "damping": self.B}, self.g)
