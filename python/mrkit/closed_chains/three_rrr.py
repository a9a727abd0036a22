"""The planar 3xRRR parallel mechanism (book sections 7.1.1, 7.3 and 7.4)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError
from ._common import (
    RANK_TOL,
    AssemblyModes,
    Singularity,
    _Array,
    _modes,
    _scalar_or_array,
    _single,
    _singularity,
)
from .curves import SingularityCurves, Workspace, finite_scalar, grid_axis, zero_set


class ThreeRRR:
    """The planar 3xRRR parallel mechanism (book section 7.1.1).

    Leg ``i``: the actuated joint at ``base_points[i]`` turns the proximal link (``proximal[i]``)
    by theta_i to the elbow; the distal link (``distal[i]``) joins it to the platform pivot
    ``platform_points[i]`` (platform frame). Poses are ``(phi, x, y)``.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.closed_chains import ThreeRRR
    >>> m = ThreeRRR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]],
    ...              proximal=[1.2, 1.2, 1.2], distal=[1.5, 1.5, 1.5])
    >>> q = np.array([0.2, 1.7, 1.3])
    >>> th = m.ik(q)                                    # closed form, elbow branches (0, 0, 0)
    >>> bool(np.abs(m.fk_all(th) - q).max(axis=1).min() < 1e-10)
    True
    """

    def __init__(
        self,
        base_points: ArrayLike,
        platform_points: ArrayLike,
        proximal: ArrayLike,
        distal: ArrayLike,
    ) -> None:
        self._core = _core.ThreeRRR(base_points, platform_points, proximal, distal)

    @property
    def base_points(self) -> _Array:
        return self._core.base_points

    @property
    def platform_points(self) -> _Array:
        return self._core.platform_points

    def reachable(self, pose: ArrayLike, branches: Any = (0, 0, 0)) -> Any:
        """Whether every leg reaches its platform pivot at each pose ``(..., 3)``."""
        return _scalar_or_array(self._core.ik(pose, [int(b) for b in branches])[..., 3] > 0.5)

    def ik(self, pose: ArrayLike, branches: Any = (0, 0, 0)) -> _Array:
        """Actuated angles ``(..., 3)`` for poses ``(..., 3)``: per leg the elbow is an
        intersection of the circle of radius ``proximal`` about the base point and the circle
        of radius ``distal`` about the platform pivot; ``branches[i]`` picks it (0: left of the
        line from base point to pivot). ValueError when some leg cannot reach."""
        d = self._core.ik(pose, [int(b) for b in branches])
        ok = d[..., 3] > 0.5
        if not np.all(ok):
            raise InvalidInputError(
                f"pose: {int(np.size(ok) - np.count_nonzero(ok))} pose(s) out of "
                "reach (use ThreeRRR.reachable to mask them)"
            )
        return d[..., :3]

    def fk_all(self, theta: ArrayLike) -> _Array:
        """Every real assembly mode ``(k, 3)`` for actuated angles ``(3,)``: with the elbows
        fixed, the platform hangs on three links of fixed length, a 3xRPR with base points at
        the elbows (:meth:`ThreeRPR.fk_all`, k <= 6)."""
        return _single(self._core.fk_modes(theta), "theta", "(3,) actuated angles")

    def fk_modes(self, theta: ArrayLike) -> AssemblyModes:
        """Every real assembly mode of a batch of actuated angles ``(..., 3)``: poses
        ``(..., 6, 3)`` zero-padded and the count ``(...)`` of each (see :meth:`fk_all`)."""
        return _modes(self._core.fk_modes(theta))

    def elbows(self, theta: ArrayLike) -> _Array:
        """Elbow positions ``(..., 3, 2)``."""
        return self._core.elbows(theta)

    def jacobian(self, pose: ArrayLike, theta: ArrayLike) -> _Array:
        """``(phidot, xdot, ydot) = J thetadot``, ``J = A^-1 B`` from the differentiated closures
        (rows of A ``[(R b_i) x d_i, d_i^T]``, ``B_ii = d_i . dE_i/dtheta_i``,
        ``d_i = P_i - E_i``); ValueError at an actuator singularity."""
        return self._core.jacobian(pose, theta)

    def actuator_torques(self, pose: ArrayLike, theta: ArrayLike, wrench: ArrayLike) -> _Array:
        """Joint torques that apply the platform wrench (m_z, f_x, f_y): ``tau = J^T F``."""
        j = self.jacobian(pose, theta)
        return np.einsum("...ji,...j->...i", j, np.asarray(wrench, dtype=np.float64))

    def singularity(self, pose: ArrayLike, theta: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Actuator singular where the distal links' lines are concurrent or parallel,
        end-effector singular where a leg is stretched or folded."""
        return _singularity(self._core.singularity(pose, theta, float(tol)))

    @property
    def link_lengths(self) -> tuple[_Array, _Array]:
        """(proximal (3,), distal (3,))."""
        p, d = self._core.link_lengths
        return np.asarray(p, dtype=np.float64), np.asarray(d, dtype=np.float64)

    def closure_jacobians(self, pose: ArrayLike, theta: ArrayLike) -> tuple[_Array, _Array]:
        """``A, B`` ``(..., 3, 3)`` of the differentiated closures ``A xdot = B thetadot``: rows
        of A ``[(R b_i) x d_i, d_i^T]`` (``d_i = P_i - E_i``, the distal links), ``B`` diagonal
        with ``B_ii = d_i . dE_i/dtheta_i``. A singular: actuator singularity; B singular:
        end-effector singularity (a leg stretched or folded)."""
        d = self._core.closure_jacobians(pose, theta)
        return d[..., 0, :, :], d[..., 1, :, :]

    def _leg_reach(self, phi: float, X: Any, Y: Any) -> _Array:
        """``(3, ...)`` distances from each base point to its platform pivot at (phi, X, Y)."""
        c, s = np.cos(phi), np.sin(phi)
        b = self.platform_points @ np.array([[c, s], [-s, c]])  # rows R b_i
        d = b[:, None] - self.base_points[:, None]
        flat = np.stack([np.ravel(X), np.ravel(Y)], axis=-1)
        return np.linalg.norm(flat[None] + d, axis=-1).reshape((3,) + np.shape(X))

    def singularity_curves(
        self, phi: float, x: ArrayLike, y: ArrayLike, branches: Any = (0, 0, 0)
    ) -> SingularityCurves:
        """Singularity curves at platform angle ``phi`` over the grid ``x`` by ``y`` (book
        section 7.4), traced by :func:`~mrkit.closed_chains.zero_set`:

        * ``'actuator'``: ``det A = 0`` with the elbows on ``branches`` (the working mode):
          the distal links' lines concurrent or parallel; undefined (NaN) outside the
          workspace;
        * ``'end_effector'``: ``det B = 0``, a leg stretched or folded: for leg i the circle
          ``|P_i - a_i| = proximal_i + distal_i`` or ``|proximal_i - distal_i|``, traced as the
          zero set of ``(|P_i - a_i| - l1 - l2)(|P_i - a_i| - |l1 - l2|)`` where the other two
          legs reach (``values['end_effector']`` is ``(3, ny, nx)``, one per leg). These are
          the boundary of the workspace and of its regions.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import ThreeRRR
        >>> m = ThreeRRR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]],
        ...              proximal=[1.5, 1.5, 1.5], distal=[1.6, 1.6, 1.6])
        >>> g = np.linspace(-1, 5, 61)
        >>> c = m.singularity_curves(0.2, g, g)
        >>> q = c.points("actuator")
        >>> poses = np.column_stack([np.full(len(q), 0.2), q])
        >>> bool(len(q) > 0 and np.all(m.singularity(poses, m.ik(poses)).actuator))
        True
        """
        phi = finite_scalar(phi, "phi")
        br = [int(b) for b in branches]
        l1, l2 = self.link_lengths

        def actuator(X: Any, Y: Any) -> Any:
            X, Y = np.broadcast_arrays(np.asarray(X, np.float64), np.asarray(Y, np.float64))
            poses = np.stack([np.full_like(X, phi), X, Y], axis=-1)
            d = self._core.ik(poses, br)
            A = self._core.closure_jacobians(poses, d[..., :3])[..., 0, :, :]
            return np.where(d[..., 3] > 0.5, np.linalg.det(A), np.nan)

        def leg(i: int) -> Any:
            def f(X: Any, Y: Any) -> Any:
                r = self._leg_reach(phi, X, Y)
                shape = (3,) + (1,) * (r.ndim - 1)
                inside = (r >= np.abs(l1 - l2).reshape(shape)) & (r <= (l1 + l2).reshape(shape))
                others = np.all(np.delete(inside, i, axis=0), axis=0)
                v = (r[i] - (l1[i] + l2[i])) * (r[i] - abs(l1[i] - l2[i]))
                return np.where(others, v, np.nan)

            return f

        xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
        X, Y = np.meshgrid(xs, ys)
        legs = [leg(i) for i in range(3)]
        return SingularityCurves(
            x=xs,
            y=ys,
            axes=("x", "y"),
            curves={
                "actuator": zero_set(actuator, xs, ys),
                "end_effector": [c for f in legs for c in zero_set(f, xs, ys)],
            },
            values={
                "actuator": actuator(X, Y),
                "end_effector": np.stack([f(X, Y) for f in legs]),
            },
            fixed={"phi": phi},
        )

    def workspace(self, phi: float, x: ArrayLike, y: ArrayLike) -> Workspace:
        """The reachable workspace at platform angle ``phi`` over the grid ``x`` by ``y``: the
        positions where every leg reaches its platform pivot (the inverse kinematics is
        feasible; the same for every elbow branch).

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import ThreeRRR
        >>> m = ThreeRRR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]],
        ...              proximal=[1.5, 1.5, 1.5], distal=[1.6, 1.6, 1.6])
        >>> g = np.linspace(-1, 5, 121)
        >>> w = m.workspace(0.2, g, g)
        >>> bool(w.reachable.any() and not w.reachable.all())
        True
        """
        phi = finite_scalar(phi, "phi")
        xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
        X, Y = np.meshgrid(xs, ys)
        ok = self.reachable(np.stack([np.full_like(X, phi), X, Y], axis=-1))
        return Workspace(x=xs, y=ys, axes=("x", "y"), reachable=np.asarray(ok), fixed={"phi": phi})

    def plot(self, pose: ArrayLike, branches: Any = (0, 0, 0), ax: Any = None, **kw: Any) -> Any:
        """Draw the mechanism at ``pose`` = (phi, x, y) with the elbows on ``branches``."""
        from ..plot_closed_chains import draw_three_rrr

        return draw_three_rrr(self, pose, branches=branches, ax=ax, **kw)

    def animate(self, poses: ArrayLike, branches: Any = (0, 0, 0), **kw: Any) -> Any:
        """A matplotlib ``FuncAnimation`` along the poses ``(frames, 3)``; see
        :func:`mrkit.plot_closed_chains.animate_three_rrr`."""
        from ..plot_closed_chains import animate_three_rrr

        return animate_three_rrr(self, poses, branches=branches, **kw)
