"""Virtual potential fields (book section 10.6) for a point robot among balls, in Rust.

``P(q) = 1/2 zeta |q - q_goal|^2 + sum_B 1/2 eta (1/d_B(q) - 1/d_0)^2`` (the repulsive term
only where ``d_B < d_0``), followed downhill by gradient descent. A ball straight between the
start and the goal makes a local minimum where attraction and repulsion cancel: the descent
stops there (``outcome == "local_minimum"``). The grid wavefront
(:func:`mrkit.planning.grid.wavefront`) is a navigation function without that failure.

Examples
--------
>>> from mrkit.planning import PotentialField
>>> f = PotentialField(goal=[4, 0], balls=[([2, 0], 1.0)], zeta=1.0, eta=1.0, range=1.0)
>>> f.descend([0, 0]).outcome          # the ball on the line to the goal traps it
'local_minimum'
>>> f.descend([0, 1]).outcome          # from off the line it slides round to the goal
'goal'
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core

__all__ = ["PotentialField", "Descent"]


@dataclass
class Descent:
    """``path``: (k, n) visited points; ``outcome``: ``"goal"``, ``"local_minimum"`` or
    ``"steps"`` (the step limit came first)."""

    path: NDArray[np.float64]
    outcome: str


class PotentialField:
    """Attractive quadratic plus repulsive ball potentials (gains ``zeta``, ``eta``; repulsion
    range ``range``)."""

    def __init__(
        self,
        goal: ArrayLike,
        balls: Sequence[tuple[ArrayLike, float]] = (),
        zeta: float = 1.0,
        eta: float = 1.0,
        range: float = 1.0,
    ) -> None:
        self.goal = _args.vector("goal", goal)
        n = len(self.goal)
        c = np.array([_args.vector("balls", b[0], n) for b in balls]).reshape(-1, n)
        r = [_args.nonnegative("balls", b[1]) for b in balls]
        self._f = _core.PotentialField(
            self.goal.tolist(),
            c,
            r,
            _args.positive("zeta", zeta),
            _args.positive("eta", eta),
            _args.positive("range", range),
        )

    def value(self, q: ArrayLike) -> NDArray[np.float64]:
        """``P`` at each row of ``q`` (inf inside a ball)."""
        a = _args.array("q", q)
        return np.asarray(self._f.value(a.reshape(-1, len(self.goal)))).reshape(a.shape[:-1])

    def gradient(self, q: ArrayLike) -> NDArray[np.float64]:
        """``grad P`` at each row of ``q``."""
        a = _args.array("q", q)
        return np.asarray(self._f.gradient(a.reshape(-1, len(self.goal)))).reshape(a.shape)

    def descend(
        self,
        start: ArrayLike,
        step: float = 0.1,
        max_step: float = 0.05,
        tol: float = 1e-6,
        max_iterations: int = 100_000,
    ) -> Descent:
        """Gradient descent ``q <- q - step grad P`` (moves capped at ``max_step``) until within
        ``tol`` of the goal, the gradient norm falls below ``tol``, or ``max_iterations``."""
        p, o = self._f.descend(
            _args.vector("start", start, len(self.goal)).tolist(),
            _args.positive("step", step),
            _args.positive("max_step", max_step),
            _args.positive("tol", tol),
            _args.count("max_iterations", max_iterations),
        )
        return Descent(np.asarray(p), o)
