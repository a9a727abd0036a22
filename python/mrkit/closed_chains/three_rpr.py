"""The planar 3xRPR parallel mechanism (book sections 7.1.1, 7.3 and 7.4)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError
from ._common import RANK_TOL, AssemblyModes, Singularity, _Array, _modes, _single, _singularity
from .curves import SingularityCurves, Workspace, finite_scalar, grid_axis, zero_set


class ThreeRPR:
    """The planar 3xRPR parallel mechanism (book section 7.1.1).

    Leg ``i`` is a prismatic joint between the base pivot ``a_i`` and the platform pivot
    ``b_i`` (platform frame); poses are ``(phi, x, y)`` and ``l_i = |p + R(phi) b_i - a_i|``.

    Parameters
    ----------
    base_points, platform_points : array_like (3, 2)

    Raises
    ------
    ValueError
        Non-finite points, or two base (or two platform) pivots coinciding.
    """

    def __init__(self, base_points: ArrayLike, platform_points: ArrayLike) -> None:
        self._core = _core.ThreeRPR(base_points, platform_points)

    @property
    def base_points(self) -> _Array:
        return self._core.base_points

    @property
    def platform_points(self) -> _Array:
        return self._core.platform_points

    def ik(self, pose: ArrayLike) -> _Array:
        """Leg lengths ``(..., 3)`` for poses ``(..., 3)`` = (phi, x, y)."""
        return self._core.ik(pose)

    def fk_all(self, lengths: ArrayLike) -> _Array:
        """Every real assembly mode ``(k, 3)`` (phi in (-pi, pi], sorted by phi), k <= 6.

        The three circle equations minus the first are linear in p; eliminating p leaves a
        trigonometric polynomial of degree 3 in phi (Gosselin's sextic in tan(phi/2)), whose
        coefficients come from a DFT of the eliminant and whose roots come from a companion
        matrix; each root is polished by Newton's method on the loop closures and kept only if
        every leg closes to 1e-10. Empty when the lengths cannot close the loop.

        Examples
        --------
        >>> from mrkit.closed_chains import ThreeRPR
        >>> m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
        >>> m.fk_all([0.01, 0.01, 0.01]).shape        # far too short: no assembly
        (0, 3)
        """
        return _single(self._core.fk_modes(lengths), "lengths", "(3,) leg lengths")

    def fk_modes(self, lengths: ArrayLike) -> AssemblyModes:
        """Every real assembly mode of a batch of leg lengths ``(..., 3)``: poses
        ``(..., 6, 3)`` zero-padded and the count ``(...)`` of each (see :meth:`fk_all`; an
        error on any element, e.g. non-positive lengths, raises for the whole batch).

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import ThreeRPR
        >>> m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
        >>> L = m.ik([[0.3, 1.5, 1.2], [0.1, 2.0, 1.0]])
        >>> r = m.fk_modes(L)
        >>> r.poses.shape, bool(np.all(r.count % 2 == 0))
        ((2, 6, 3), True)
        >>> bool(np.abs(m.ik(r.solutions((1,))) - L[1]).max() < 1e-10)
        True
        """
        return _modes(self._core.fk_modes(lengths))

    def eliminant(self, phi: ArrayLike, lengths: ArrayLike) -> _Array:
        """The eliminant ``f(phi)`` whose zeros are the assembly modes' platform angles."""
        return self._core.eliminant(phi, lengths)

    def inverse_jacobian(self, pose: ArrayLike) -> _Array:
        """``J^-1`` ``(..., 3, 3)``: ``ldot = J^-1 (phidot, xdot, ydot)``, rows
        ``[(R b_i) x u_i, u_i^T]``."""
        return self._core.inverse_jacobian(pose)

    def jacobian(self, pose: ArrayLike) -> _Array:
        """``(phidot, xdot, ydot) = J ldot`` ``(..., 3, 3)``; ValueError at an actuator
        singularity (leg lines concurrent or parallel)."""
        return self._core.jacobian(pose)

    def wrench(self, pose: ArrayLike, forces: ArrayLike) -> _Array:
        """Platform wrench (m_z about the platform origin, f_x, f_y) from leg forces:
        ``F = J^-T tau``."""
        ji = self.inverse_jacobian(pose)
        return np.einsum("...ji,...j->...i", ji, np.asarray(forces, dtype=np.float64))

    def leg_forces(self, pose: ArrayLike, wrench: ArrayLike) -> _Array:
        """Leg forces that apply the platform wrench (m_z, f_x, f_y): ``tau = J^T F``."""
        j = self.jacobian(pose)
        return np.einsum("...ji,...j->...i", j, np.asarray(wrench, dtype=np.float64))

    def singularity(self, pose: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Classify poses (legs at their IK lengths): actuator singular where the leg lines are
        concurrent or parallel; a zero-length leg is a configuration-space singularity."""
        return _singularity(self._core.singularity(pose, float(tol)))

    def singularity_map(self, phi: float, x: ArrayLike, y: ArrayLike) -> _Array:
        """``det J^-1(phi, x, y)`` on the grid ``x`` (nx,) by ``y`` (ny,) -> (ny, nx) at a fixed
        platform angle: its zero level set is the curve of actuator singularities (leg lines
        concurrent or parallel) over the workspace, book section 7.4."""
        X, Y = np.meshgrid(np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64))
        poses = np.stack([np.full_like(X, float(phi)), X, Y], axis=-1)
        return np.asarray(np.linalg.det(self.inverse_jacobian(poses)))

    def singularity_curves(self, phi: float, x: ArrayLike, y: ArrayLike) -> SingularityCurves:
        """The actuator-singularity curves at platform angle ``phi`` over the grid ``x`` by
        ``y``: the zero set of ``det J^-1`` (:meth:`singularity_map`), traced and polished by
        :func:`~mrkit.closed_chains.zero_set` (kind ``'actuator'``; the 3xRPR has no
        end-effector singularities, and zero-length legs only at the base points).

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import ThreeRPR
        >>> m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
        >>> g = np.linspace(-1, 5, 61)
        >>> c = m.singularity_curves(0.3, g, g)
        >>> q = c.points("actuator")
        >>> poses = np.column_stack([np.full(len(q), 0.3), q])
        >>> bool(np.all(m.singularity(poses).actuator))
        True
        """
        phi = finite_scalar(phi, "phi")

        def f(X: Any, Y: Any) -> Any:
            X, Y = np.broadcast_arrays(np.asarray(X, np.float64), np.asarray(Y, np.float64))
            poses = np.stack([np.full_like(X, phi), X, Y], axis=-1)
            return np.linalg.det(self.inverse_jacobian(poses))

        xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
        return SingularityCurves(
            x=xs,
            y=ys,
            axes=("x", "y"),
            curves={"actuator": zero_set(f, xs, ys)},
            values={"actuator": f(*np.meshgrid(xs, ys))},
            fixed={"phi": phi},
        )

    def workspace(
        self, phi: float, x: ArrayLike, y: ArrayLike, leg_range: tuple[float, float]
    ) -> Workspace:
        """The reachable workspace at platform angle ``phi`` over the grid ``x`` by ``y``: the
        positions whose three leg lengths (inverse kinematics) lie in
        ``leg_range = (shortest, longest)`` (a 3xRPR without limits reaches every position).

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import ThreeRPR
        >>> m = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
        >>> g = np.linspace(-1, 5, 121)
        >>> w = m.workspace(0.0, g, g, leg_range=(1.0, 3.5))
        >>> bool(w.reachable[np.searchsorted(g, 1.2), np.searchsorted(g, 1.5)]), w.area > 0
        (True, True)
        """
        lo, hi = (float(v) for v in leg_range)
        if not (0.0 <= lo < hi and np.isfinite(hi)):
            raise InvalidInputError(
                f"leg_range: expected 0 <= shortest < longest, got {leg_range!r}"
            )
        phi = finite_scalar(phi, "phi")
        xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
        X, Y = np.meshgrid(xs, ys)
        L = self.ik(np.stack([np.full_like(X, phi), X, Y], axis=-1))
        ok = np.all((L >= lo) & (L <= hi), axis=-1)
        return Workspace(x=xs, y=ys, axes=("x", "y"), reachable=ok, fixed={"phi": phi})

    def plot_singularities(
        self, phi: float, x: ArrayLike, y: ArrayLike, ax: Any = None, **kw: Any
    ) -> Any:
        """Draw :meth:`singularity_curves` (``self.singularity_curves(phi, x, y).plot()``)."""
        return self.singularity_curves(phi, x, y).plot(ax=ax, **kw)

    def animate(self, poses: ArrayLike, **kw: Any) -> Any:
        """A matplotlib ``FuncAnimation`` of the mechanism along the poses ``(frames, 3)``; see
        :func:`mrkit.plot_closed_chains.animate_three_rpr`."""
        from ..plot_closed_chains import animate_three_rpr

        return animate_three_rpr(self, poses, **kw)

    def plot(self, pose: ArrayLike, ax: Any = None, **kw: Any) -> Any:
        """Draw the mechanism at ``pose`` = (phi, x, y) (matplotlib)."""
        from ..plot_closed_chains import draw_three_rpr

        return draw_three_rpr(self, pose, ax=ax, **kw)
