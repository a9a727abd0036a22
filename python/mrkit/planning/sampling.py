"""Sampling-based planners (book section 10.5): RRT, RRT-Connect, RRT*, PRM and PRM*, in Rust.

Each planner takes a checker (a world of :mod:`mrkit.planning.cspace`, a collision checker, or
any object with ``in_collision(q) -> bool``, even a plain function), a start, a goal and a
budget, and returns a :class:`PlanResult`.

- **C-space.** ``bounds`` (n, 2) default to the checker's ``bounds`` or ``joint_limits``;
  ``wrapped`` (n,) flags coordinates that live on a circle of circumference ``upper - lower``
  (continuous joints, ``[-pi, pi]``); distances and edges go the short way round on them.
- **Goal.** A configuration ``(n,)``, a set of configurations ``(m, n)`` (any one will do), or
  an end-effector pose ``(4, 4)`` together with ``chain=``: the goal configurations are then
  the chain's IK solutions within the bounds (``chain.ik_all`` where the chain has a closed
  form, else ``chain.ik`` from ``ik_starts`` seeded random starts).
- **Invalid input.** A start outside the bounds or in collision is a ``ValueError`` naming
  ``start``; goal configurations outside the bounds or in collision are dropped, and a
  ``ValueError`` names ``goal`` when none is left. A goal that simply cannot be reached is not
  an error: the result has ``path=None``.
- **Budget.** ``budget`` seconds and/or ``iterations``, whichever ends first (``budget=None``
  with ``iterations`` for a purely iteration-limited run). RRT, RRT-Connect and PRM stop at
  their first solution; RRT* and PRM* use the whole budget and return the best path found.
- **Reproducibility.** Equal seeds give equal paths whenever the run is not cut by the clock
  (an iteration budget, or a solution found before the time limit).
- **Segments** are checked by the checker's own ``motion_valid`` (native worlds, collision
  checkers); a Python checker's segments are cut into steps of at most ``resolution``
  (default: 1/100 of the C-space's extent, OMPL's default).

Examples
--------
>>> import numpy as np
>>> from mrkit.planning import PointWorld, rrt_connect
>>> world = PointWorld([[0, 1], [0, 1]], boxes=[([0.45, 0.0], [0.55, 0.8])])
>>> r = rrt_connect(world, [0.1, 0.1], [0.9, 0.1], iterations=5000, budget=None, seed=1)
>>> r.success, r.path[0].tolist(), r.path[-1].tolist()
(True, [0.1, 0.1], [0.9, 0.1])
>>> bool(r.cost > 2 * np.hypot(0.35, 0.7))      # over the wall, never through it
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ..errors import InfeasibleError, InvalidInputError
from .cspace import bounds_of

__all__ = ["PlanResult", "rrt", "rrt_connect", "rrt_star", "prm", "prm_star", "goal_configurations"]

_F = NDArray[np.float64]


@dataclass
class PlanResult:
    """The outcome of a planning query.

    Attributes
    ----------
    path : (k, n) array or None
        Waypoints from the start to a goal (wrapped coordinates unwrapped: consecutive
        waypoints never differ by more than half a turn), or None without a solution.
    cost : float
        The path's length in the C-space metric (``inf`` without a path).
    iterations, time, first_solution_time :
        Iterations run, seconds spent, seconds to the first solution (NaN without one).
    state_checks, motion_checks : int
        Configurations the checker evaluated (the start, the goals and the states inside
        segment checks included) and straight segments checked.
    cost_history : (h, 3) array
        ``(iteration, seconds, best cost)`` rows, one per improvement.
    vertices, edges : (V, n) and (E, 2) arrays
        The tree(s) or roadmap, for plotting.
    planner : str
    goals : (m, n) array
        The goal configurations asked for (IK solutions for a pose goal); members in collision
        or outside the bounds were left out of planning.
    """

    path: _F | None
    cost: float
    iterations: int
    time: float
    first_solution_time: float
    state_checks: int
    motion_checks: int
    cost_history: _F
    vertices: _F
    edges: NDArray[np.int64]
    planner: str
    goals: _F = field(repr=False)

    @property
    def success(self) -> bool:
        return self.path is not None


def goal_configurations(
    goal: ArrayLike,
    n: int,
    bounds: _F,
    chain: Any = None,
    ik_starts: int = 16,
    seed: int = 0,
) -> _F:
    """Goal configurations ``(m, n)`` from a configuration, a set of them, or a pose with
    ``chain`` (IK solutions inside ``bounds``, duplicates removed)."""
    g = _args.array("goal", goal)
    if g.shape == (4, 4) and (chain is not None or n != 4):
        if chain is None:
            raise InvalidInputError("goal: a (4, 4) pose needs chain= to find goal configurations")
        sols: list[_F] = []
        try:  # closed-form IK: every solution at once
            sols = [np.asarray(s, dtype=float) for s in np.atleast_2d(chain.ik_all(g))]
        except (AttributeError, ValueError):  # none for this chain: seeded numerical IK
            sols = []
        if not sols:
            rng = np.random.default_rng(seed)
            for _ in range(_args.count("ik_starts", ik_starts, minimum=1)):
                r = chain.ik(g, rng.uniform(bounds[:, 0], bounds[:, 1]), seed=seed)
                if bool(r.converged):
                    sols.append(np.asarray(r.theta, dtype=float))
        inside = [s for s in sols if np.all(s >= bounds[:, 0]) and np.all(s <= bounds[:, 1])]
        uniq: list[_F] = []
        for s in inside:
            if all(np.linalg.norm(s - u) > 1e-6 for u in uniq):
                uniq.append(s)
        if not uniq:
            raise InfeasibleError("goal: the pose has no IK solution within the bounds")
        return np.array(uniq)
    if g.ndim == 1:
        g = g[None]
    if g.ndim != 2 or g.shape[1] != n:
        raise InvalidInputError(
            f"goal: expected ({n},), (m, {n}) or a (4, 4) pose, got shape {g.shape}"
        )
    return g


def _native(checker: Any) -> Any:
    """The compiled checker behind a world or a CollisionChecker (planned with in Rust)."""
    for attr in ("_native", "_checker"):
        if hasattr(checker, attr):
            return getattr(checker, attr)
    return checker


def _plan(
    planner: str,
    checker: Any,
    start: ArrayLike,
    goal: ArrayLike,
    budget: float | None,
    iterations: int | None,
    seed: int,
    bounds: ArrayLike | None,
    wrapped: ArrayLike | None,
    resolution: float | None,
    range: float | None,
    goal_bias: float,
    connect: str,
    k: int,
    radius: float | None,
    chain: Any,
) -> PlanResult:
    b = bounds_of(checker, bounds)
    n = len(b)
    q0 = _args.vector("start", start, n)
    w = getattr(checker, "wrapped", None) if wrapped is None else wrapped
    w = np.zeros(n, bool) if w is None else np.asarray(w, dtype=bool).reshape(-1)
    if w.shape != (n,):
        raise InvalidInputError(f"wrapped: expected ({n},) flags, got shape {w.shape}")
    goals = goal_configurations(goal, n, b, chain, seed=seed)
    t = None if budget is None else _args.positive("budget", budget)
    it = None if iterations is None else _args.count("iterations", iterations, minimum=1)
    if t is None and it is None:
        raise InvalidInputError("budget: give a time budget (seconds), iterations=, or both")
    extent = math.sqrt(float(np.sum(np.where(w, 0.5, 1.0) ** 2 * (b[:, 1] - b[:, 0]) ** 2)))
    res = 0.01 * extent if resolution is None else _args.positive("resolution", resolution)
    step = 0.0 if range is None else _args.positive("range", range)
    rad = 0.0 if radius is None else _args.positive("radius", radius)
    if connect == "radius" and radius is None:
        raise InvalidInputError("radius: connect='radius' needs radius=")
    d = _core.plan(
        planner,
        _native(checker),
        q0.tolist(),
        goals,
        b[:, 0].tolist(),
        b[:, 1].tolist(),
        w.tolist(),
        res,
        t,
        it,
        _args.count("seed", seed),
        step,
        _args.real("goal_bias", goal_bias),
        connect,
        _args.count("k", k, minimum=1),
        rad,
    )
    return PlanResult(planner=planner, goals=goals, **d)


_DOC = """

    Parameters
    ----------
    checker : object with ``in_collision(q) -> bool`` (or a callable)
    start : (n,) array
    goal : (n,), (m, n) or (4, 4) with ``chain``
    budget : float or None
        Seconds (default 1).
    iterations : int, optional
    seed : int
    bounds, wrapped : optional
        The C-space (default: the checker's ``bounds`` / ``joint_limits`` and ``wrapped``).
    resolution : float, optional
        Step of a Python checker's segment checks.
    range : float, optional
        Longest tree edge (default 0.2 x the C-space's extent).
    chain : OpenChain, optional
        For a pose goal.
    """


def rrt(
    checker: Any,
    start: ArrayLike,
    goal: ArrayLike,
    budget: float | None = 1.0,
    *,
    iterations: int | None = None,
    seed: int = 0,
    bounds: ArrayLike | None = None,
    wrapped: ArrayLike | None = None,
    resolution: float | None = None,
    range: float | None = None,
    goal_bias: float = 0.05,
    chain: Any = None,
) -> PlanResult:
    """RRT (Algorithm 10.3): one tree from the start, goal-biased samples; stops at the first
    solution."""
    return _plan(
        "rrt",
        checker,
        start,
        goal,
        budget,
        iterations,
        seed,
        bounds,
        wrapped,
        resolution,
        range,
        goal_bias,
        "k",
        1,
        None,
        chain,
    )


def rrt_connect(
    checker: Any,
    start: ArrayLike,
    goal: ArrayLike,
    budget: float | None = 1.0,
    *,
    iterations: int | None = None,
    seed: int = 0,
    bounds: ArrayLike | None = None,
    wrapped: ArrayLike | None = None,
    resolution: float | None = None,
    range: float | None = None,
    chain: Any = None,
) -> PlanResult:
    """Bidirectional RRT-Connect: trees from the start and from the goals, each greedily
    connected to the other's new nodes; stops at the first connection."""
    return _plan(
        "rrt_connect",
        checker,
        start,
        goal,
        budget,
        iterations,
        seed,
        bounds,
        wrapped,
        resolution,
        range,
        0.0,
        "k",
        1,
        None,
        chain,
    )


def rrt_star(
    checker: Any,
    start: ArrayLike,
    goal: ArrayLike,
    budget: float | None = 1.0,
    *,
    iterations: int | None = None,
    seed: int = 0,
    bounds: ArrayLike | None = None,
    wrapped: ArrayLike | None = None,
    resolution: float | None = None,
    range: float | None = None,
    goal_bias: float = 0.05,
    connect: str = "k",
    chain: Any = None,
) -> PlanResult:
    """RRT*: cheapest-parent choice and rewiring among ``k(n) = e (1 + 1/d) ln n`` nearest
    (``connect="k"``) or within ``r(n) = gamma (ln n / n)^(1/d)`` (``connect="radius"``);
    anytime, uses the whole budget."""
    c = {"k": "k*", "radius": "radius*"}.get(_args.choice("connect", connect, ["k", "radius"]))
    return _plan(
        "rrt_star",
        checker,
        start,
        goal,
        budget,
        iterations,
        seed,
        bounds,
        wrapped,
        resolution,
        range,
        goal_bias,
        str(c),
        1,
        None,
        chain,
    )


def prm(
    checker: Any,
    start: ArrayLike,
    goal: ArrayLike,
    budget: float | None = 1.0,
    *,
    iterations: int | None = None,
    seed: int = 0,
    bounds: ArrayLike | None = None,
    wrapped: ArrayLike | None = None,
    resolution: float | None = None,
    connect: str = "k",
    k: int = 10,
    radius: float | None = None,
    star: bool = False,
    chain: Any = None,
) -> PlanResult:
    """PRM (Algorithm 10.4): free samples joined to their ``k`` nearest (``connect="k"``) or
    to all within ``radius`` (``connect="radius"``); stops growing once the start and a goal
    are connected. ``star=True`` is PRM*: ``k(n)`` / ``r(n)`` as for RRT*, the whole budget."""
    c = _args.choice("connect", connect, ["k", "radius"])
    if _args.boolean("star", star):
        return _plan(
            "prm_star",
            checker,
            start,
            goal,
            budget,
            iterations,
            seed,
            bounds,
            wrapped,
            resolution,
            None,
            0.0,
            c + "*",
            1,
            None,
            chain,
        )
    return _plan(
        "prm",
        checker,
        start,
        goal,
        budget,
        iterations,
        seed,
        bounds,
        wrapped,
        resolution,
        None,
        0.0,
        c,
        k,
        radius,
        chain,
    )


def prm_star(
    checker: Any, start: ArrayLike, goal: ArrayLike, budget: float | None = 1.0, **kw: Any
) -> PlanResult:
    """PRM*: :func:`prm` with ``star=True``."""
    return prm(checker, start, goal, budget, star=True, **kw)


for _f in (rrt, rrt_connect, rrt_star, prm):
    _f.__doc__ = (_f.__doc__ or "") + _DOC
