"""Closed-loop simulation of an :class:`~mrkit.OpenChain` under a controller (chapter 11).

:func:`simulate` runs the true robot (``chain``, gravity ``g``) under a controller whose model
(``controller.model``) may differ from it. The loop (measured wrench, command, saturation,
integration, logs) always runs in Rust (``mrkit::control::simulate``), in one Python call:

* a controller of :mod:`mrkit.control` whose ``__call__`` is the library's (the class itself or
  a subclass that does not override it) runs its core law in the loop: the joint torque laws
  and :class:`~mrkit.control.JointVelocityPI` with a joint reference, the task-space, force,
  hybrid and impedance laws with any reference (their integrators continue from the
  controller's state: :func:`simulate` resets the controller first);
* any other controller -- a subclass overriding ``__call__``, or any callable
  ``controller(t, state, ref) -> command`` -- is called back from the loop once per control step
  with a :class:`~mrkit.control.State` and a :class:`~mrkit.control.ReferenceSample`, as
  ``environment`` is (tens of microseconds per step instead of a few).

The environment is called from the loop at the same instants on both paths (once at each
control step for the measured wrench, logged in ``SimulationLog.wrench``, and before each
integration sub-step of a torque controller); an exception it or a controller raises
propagates unchanged.

Controllers with ``output == "velocity"`` (joint or task velocity control) command joint rates
directly (the kinematic model of section 11.3: theta_{k+1} = theta_k + dt u_k).
"""

from __future__ import annotations

import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ..errors import InvalidInputError
from .controllers import Controller, LoopSettings, ReferenceSample, State

_F = NDArray[np.float64]

__all__ = ["Reference", "SimulationLog", "simulate"]


def _rows(name: str, a: Any, width: int | None, N: int | None) -> _F:
    x = _args.array(name, a)
    if x.ndim == 1 and width is not None and width != 1 and x.shape[0] == width:
        raise InvalidInputError(
            f"{name}: expected (N, {width}) rows, one per time step, got shape {x.shape}"
        )
    if x.ndim == 1:
        x = x[:, None]
    if x.ndim != 2 or (width is not None and x.shape[1] != width):
        w = width if width is not None else "n"
        raise InvalidInputError(
            f"{name}: expected (N, {w}) rows, one per time step, got shape {x.shape}"
        )
    if N is not None and x.shape[0] != N:
        raise InvalidInputError(
            f"{name}: has {x.shape[0]} rows but the reference has {N} samples "
            "(the trajectories must have the same length)"
        )
    return x


@dataclass
class Reference:
    """A sampled reference, N samples at t_k = k dt. Give the joint part (``theta`` (N, n),
    optional ``dtheta``, ``ddtheta``), the task part (``X`` (N, 4, 4), optional body twists
    ``V`` (N, 6) and their derivatives ``dV``) and/or a desired wrench ``F`` (N, 6); missing
    derivatives are zero. :meth:`joint` and :meth:`setpoint` build common ones; lengths are
    checked (``ValueError`` naming the argument).

    Examples
    --------
    >>> r = Reference.setpoint([0.1, 0.2], 5)
    >>> r.theta.shape, r.dtheta.shape, len(r)
    ((5, 2), (5, 2), 5)
    """

    theta: _F | None = None
    dtheta: _F | None = None
    ddtheta: _F | None = None
    X: _F | None = None
    V: _F | None = None
    dV: _F | None = None
    F: _F | None = None

    def __post_init__(self) -> None:
        N: int | None = None
        if self.theta is not None:
            self.theta = _rows("theta", self.theta, None, None)
            N, n = self.theta.shape
            self.dtheta = (
                np.zeros((N, n)) if self.dtheta is None else _rows("dtheta", self.dtheta, n, N)
            )
            self.ddtheta = (
                np.zeros((N, n)) if self.ddtheta is None else _rows("ddtheta", self.ddtheta, n, N)
            )
        if self.X is not None:
            X = _args.array("X", self.X)
            if X.ndim != 3 or X.shape[1:] != (4, 4):
                raise InvalidInputError(f"X: expected (N, 4, 4) transforms, got shape {X.shape}")
            if N is not None and X.shape[0] != N:
                raise InvalidInputError(f"X: has {X.shape[0]} samples but theta has {N}")
            self.X = X
            N = X.shape[0]
        for name in ("V", "dV", "F"):
            v = getattr(self, name)
            if v is not None:
                v = _rows(name, v, 6, N)
                setattr(self, name, v)
                N = v.shape[0]
        if N is None:
            raise InvalidInputError("reference: give at least one of theta, X or F")
        self._N = N

    def __len__(self) -> int:
        return self._N

    @classmethod
    def joint(
        cls,
        theta: ArrayLike,
        dt: float | None = None,
        dtheta: ArrayLike | None = None,
        ddtheta: ArrayLike | None = None,
    ) -> Reference:
        """A joint reference; with ``dt`` and no derivatives they are taken by central
        differences (``numpy.gradient``)."""
        th = _rows("theta", theta, None, None)
        N, n = th.shape
        dth = None if dtheta is None else _rows("dtheta", dtheta, n, N)
        ddth = None if ddtheta is None else _rows("ddtheta", ddtheta, n, N)
        if dt is not None:
            _check_dt(dt)
            if N < 2:
                raise InvalidInputError(f"theta: differences need at least 2 samples, got {N}")
            if dth is None:
                dth = np.gradient(th, dt, axis=0)
            if ddth is None:
                ddth = np.gradient(dth, dt, axis=0)
        return cls(theta=th, dtheta=dth, ddtheta=ddth)

    @classmethod
    def setpoint(cls, theta: ArrayLike, N: int) -> Reference:
        """A constant joint set point held for N samples."""
        th = _args.vector("theta", theta).reshape(1, -1)
        N = _args.count("N", N, minimum=1, maximum=10**9)
        return cls(theta=np.repeat(th, N, axis=0))

    def sample(self, k: int) -> ReferenceSample:
        """Sample k as a :class:`~mrkit.control.ReferenceSample`."""
        k = _args.count("k", k, maximum=max(self._N - 1, 0))

        def at(a: _F | None) -> _F | None:
            return None if a is None else a[k]

        return ReferenceSample(
            at(self.theta),
            at(self.dtheta),
            at(self.ddtheta),
            at(self.X),
            at(self.V),
            at(self.dV),
            at(self.F),
        )


@dataclass
class SimulationLog:
    """Logs of a closed-loop run with N control steps: ``t`` (N + 1,), ``theta`` and ``dtheta``
    (N + 1, n) (row k at t_k = k dt, row N the final state), ``tau`` (N, n) the applied command
    (torques after saturation, or joint rates for velocity controllers), ``error`` (N, n) the
    joint error theta_d - theta (or (N, 6) X_err for a task reference), ``derror`` its rate (for
    joint references), ``wrench`` (N, 6) the tip wrench applied to the environment (when
    ``f_tip`` or ``environment`` was given)."""

    t: _F
    theta: _F
    dtheta: _F
    tau: _F
    error: _F
    derror: _F | None = None
    wrench: _F | None = None

    @property
    def final_error(self) -> _F:
        """The last logged error row."""
        return self.error[-1]

    def plot(self, **kw: Any) -> Any:
        """:func:`mrkit.control.plot_tracking` of this log."""
        from .plot import plot_tracking

        return plot_tracking(self, **kw)


def _check_dt(dt: Any) -> float:
    return _args.positive("dt", dt)


def _progress_bar(enabled: bool | None, N: int) -> Any:
    if enabled is None:
        enabled = N >= 2000 and sys.stderr.isatty()
    if not enabled:
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover
        return None
    return tqdm(total=N, desc="simulate", unit="step", disable=not enabled)


def simulate(
    chain: Any,
    controller: Any,
    reference: Reference,
    dt: float,
    *,
    theta0: ArrayLike | None = None,
    dtheta0: ArrayLike | None = None,
    g: ArrayLike = (0.0, 0.0, -9.81),
    f_tip: ArrayLike | None = None,
    environment: Callable[[float, _F, _F], ArrayLike] | None = None,
    tau_limit: ArrayLike | float | None = None,
    method: str = "rk4",
    substeps: int = 1,
    progress: bool | None = None,
) -> SimulationLog:
    """Simulate ``chain`` (the true robot) under ``controller`` along ``reference``.

    Parameters
    ----------
    chain : OpenChain with mass properties (the plant).
    controller : a controller of :mod:`mrkit.control` (its ``model`` may differ from ``chain``)
        or any callable ``(t, state, ref) -> command`` (torques unless it has
        ``output = "velocity"``).
    reference : :class:`Reference` with N samples; the run has N control steps of ``dt``.
    theta0, dtheta0 : initial state (default: the first reference sample, at rest).
    g : the true gravity.
    f_tip : (N, 6) wrenches the end-effector applies to the environment (in {b}), held over
        each step.
    environment : ``f(t, theta, dtheta) -> (6,)`` wrench the end-effector applies to the
        environment, evaluated at every integration sub-step (e.g. a stiff wall); measured by
        force controllers as ``state.wrench``.
    tau_limit : actuator limits, scalar or (n,): torques are clipped to ``[-limit, limit]``.
    method : ``"rk4"``, ``"euler"`` (the reference's) or ``"semi_implicit_euler"``.
    substeps : integration steps per control step.
    progress : show a tqdm bar (default: for runs of 2000 steps or more when stderr is a
        terminal).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> from mrkit.control import ComputedTorque, Reference, simulate
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> S = np.array([[0, 1.0, 0, 0, 0, 0]]).T            # a pendulum about y
    >>> arm = mrkit.OpenChain(M, S, [M, np.eye(4)], [np.diag([0.01, 0.01, 0.01, 1, 1, 1])])
    >>> log = simulate(arm, ComputedTorque(arm, 100, 0, 20), Reference.setpoint([0.5], 300), 0.01)
    >>> log.theta.shape, bool(abs(log.theta[-1, 0] - 0.5) < 1e-3)
    ((301, 1), True)
    """
    if not isinstance(chain, _core.OpenChain):
        raise TypeError(
            f"chain: expected an OpenChain with mass properties, got {type(chain).__name__}"
        )
    _args.callable_("controller", controller)
    if not isinstance(reference, Reference):
        raise TypeError(
            f"reference: expected a mrkit.control.Reference, got {type(reference).__name__}"
        )
    dt = _check_dt(dt)
    substeps = _args.count("substeps", substeps, minimum=1, maximum=10**6)
    method = _args.choice("method", method, ("rk4", "euler", "semi_implicit_euler"))
    _args.optional(_args.callable_, "environment", environment)
    _args.optional(_args.boolean, "progress", progress)
    n = chain.dof
    N = len(reference)
    gv = _args.vector("g", g, 3)
    if reference.theta is not None and reference.theta.shape[1] != n:
        raise InvalidInputError(
            f"reference: its theta has {reference.theta.shape[1]} joint values per "
            f"sample but the chain has {n} joints"
        )
    if theta0 is None:
        if reference.theta is None:
            raise InvalidInputError("theta0: required when the reference has no joint part")
        th0 = reference.theta[0]
    else:
        th0 = _args.vector("theta0", theta0, n)
    dth0 = np.zeros(n) if dtheta0 is None else _args.vector("dtheta0", dtheta0, n)
    ft = None if f_tip is None else _rows("f_tip", f_tip, 6, N)
    lim = None
    if tau_limit is not None:
        lim = _args.array("tau_limit", tau_limit, finite=False)
        lim = np.full(n, float(lim)) if lim.ndim == 0 else lim
        if lim.shape != (n,):
            raise InvalidInputError(
                f"tau_limit: expected a scalar or ({n},) limits, got shape {lim.shape}"
            )
        if np.any(~(lim > 0)):
            raise InvalidInputError(f"tau_limit: limits must be positive (inf for none), got {lim}")
    t = np.arange(N + 1, dtype=np.float64) * dt
    bar = _progress_bar(progress, N)
    run = LoopSettings(
        chain, reference, dt, th0, dth0, gv, ft, environment, lim, method, substeps, _reporter(bar)
    )
    try:
        d = None
        if isinstance(controller, Controller) and getattr(
            type(controller).__call__, "_mrkit_core_law", False
        ):
            d = controller._simulate(run)
        if d is None:
            d = _simulate_callback(controller, run)
    finally:
        if bar is not None:
            bar.close()
    return SimulationLog(
        t=t,
        theta=d["theta"],
        dtheta=d["dtheta"],
        tau=d["tau"],
        error=d["error"],
        derror=d.get("derror"),
        wrench=d.get("wrench"),
    )


def _reporter(bar: Any) -> Callable[[int], None] | None:
    if bar is None:
        return None
    last = [0]

    def report(done: int) -> None:
        bar.update(done - last[0])
        last[0] = done

    return report


def _simulate_callback(c: Any, run: LoopSettings) -> dict[str, Any]:
    """Any controller, called back from the Rust plant loop once per control step with a
    :class:`State` and the reference's :class:`ReferenceSample` (``_core.simulate_control_loop``)."""
    ref = run.reference
    if hasattr(c, "reset"):
        c.reset()

    def command(k: int, t: float, theta: _F, dtheta: _F, wrench: _F | None) -> Any:
        return c(t, State(theta, dtheta, wrench), ref.sample(k))

    return dict(
        _core.simulate_control_loop(
            run.plant,
            command,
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
            velocity=getattr(c, "output", "torque") == "velocity",
        )
    )
