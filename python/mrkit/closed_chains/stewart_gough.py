"""The Stewart-Gough platform (6xUPS, book sections 7.1.2 and 7.3.2)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError
from ._common import (
    RANK_TOL,
    ForwardResult,
    Singularity,
    SolutionSet,
    _Array,
    _frame,
    _scalar_or_array,
    _singularity,
)


class StewartGough:
    """The Stewart-Gough platform (6xUPS, book sections 7.1.2 and 7.3.2).

    Leg ``i`` joins the base anchor ``a_i`` (fixed frame {s}) to the platform anchor ``b_i``
    (platform frame {b}); for the pose ``T_sb = (R, p)`` its length is
    ``l_i = |p + R b_i - a_i|``.

    Parameters
    ----------
    base_anchors : array_like (6, 3)
        The ``a_i`` in {s}.
    platform_anchors : array_like (6, 3)
        The ``b_i`` in {b}.

    Raises
    ------
    ValueError
        Non-finite anchors, two legs with the same base and platform anchors, or either set of
        anchors on one line (every pose would be singular). Shared anchors of 6-3 and 3-3
        designs are accepted.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.closed_chains import StewartGough
    >>> sg = StewartGough.symmetric(1.0, 0.6)
    >>> T = np.eye(4); T[2, 3] = 1.0
    >>> np.round(sg.ik(T), 6)
    array([1.169488, 1.169488, 1.169488, 1.169488, 1.169488, 1.169488])
    """

    def __init__(self, base_anchors: ArrayLike, platform_anchors: ArrayLike) -> None:
        self._core = _core.StewartGough(base_anchors, platform_anchors)

    @classmethod
    def symmetric(
        cls,
        base_radius: float,
        platform_radius: float,
        base_half_angle: float = 0.2,
        platform_half_angle: float = 0.25,
    ) -> StewartGough:
        """The common symmetric 6-6 design: base anchor pairs at ``0, 120, 240`` degrees
        ``± base_half_angle`` (rad) on a circle of radius ``base_radius`` in the plane z = 0,
        platform pairs at ``60, 180, 300`` degrees ``± platform_half_angle``, each leg going to
        the nearer anchor of the neighbouring platform pair."""
        obj = cls.__new__(cls)
        obj._core = _core.StewartGough.symmetric(
            float(base_radius),
            float(platform_radius),
            float(base_half_angle),
            float(platform_half_angle),
        )
        return obj

    @property
    def base_anchors(self) -> _Array:
        return self._core.base_anchors

    @property
    def platform_anchors(self) -> _Array:
        return self._core.platform_anchors

    def ik(self, T: ArrayLike) -> _Array:
        """Leg lengths ``l_i = |p + R b_i - a_i|`` for poses ``(..., 4, 4)`` -> ``(..., 6)``."""
        return self._core.ik(T)

    def home(self, height: float = 1.0) -> _Array:
        """A pose with the platform parallel to the base, its origin ``height`` above the base
        anchors' centroid (a neutral starting guess for :meth:`fk`)."""
        T = np.eye(4)
        T[:3, 3] = self.base_anchors.mean(axis=0)
        T[2, 3] += float(height)
        return T

    def fk(
        self,
        lengths: ArrayLike,
        guess: ArrayLike | None = None,
        tol: float = 1e-12,
        max_iterations: int = 100,
    ) -> ForwardResult:
        """Forward kinematics by Newton's method on SE(3).

        Each iteration solves ``J^-1_b(T) delta = -(l(T) - L)`` for a body twist ``delta``
        (rows of ``J^-1_b`` are the legs' unit line coordinates in {b}) and sets
        ``T <- T exp([delta])``; when that step does not reduce the residual a damped
        (Levenberg-Marquardt) step is taken. Lengths that no pose realises give
        ``converged=False`` with the residual reached; the call never raises for that.

        Parameters
        ----------
        lengths : array_like (..., 6)
            Leg lengths (positive).
        guess : array_like (4, 4) or (..., 4, 4), optional
            Starting pose; the assembly mode found is the one Newton reaches from it. Default
            :meth:`home` at the mean leg length.
        tol : float
            Stop when ``max_i |l_i - L_i| <= tol * max(1, anchor radius, longest leg)``.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit import se3
        >>> from mrkit.closed_chains import StewartGough
        >>> sg = StewartGough.symmetric(1.0, 0.6)
        >>> T = se3.exp([0.1, 0.0, 0.0, 0.0, 0.1, 1.1])
        >>> r = sg.fk(sg.ik(T))
        >>> bool(r.converged), r.iterations < 10, bool(np.allclose(r.T, T, atol=1e-10))
        (True, True, True)
        """
        if not isinstance(max_iterations, (int, np.integer)) or max_iterations < 0:
            raise InvalidInputError(
                f"max_iterations: expected a non-negative int, got {max_iterations!r}"
            )
        if guess is None:
            mean = float(np.mean(np.asarray(lengths, dtype=np.float64)))
            g: ArrayLike = self.home(mean if np.isfinite(mean) else 1.0)
        else:
            g = guess
        d = self._core.fk(lengths, g, float(tol), int(max_iterations))
        if d.ndim == 1:  # one pose: plain Python scalars
            v = d.tolist()
            return ForwardResult(
                T=d[:16].reshape(4, 4), converged=v[16] > 0.5, iterations=int(v[17]), residual=v[18]
            )
        T = d[..., :16].reshape(d.shape[:-1] + (4, 4))
        return ForwardResult(
            T=T,
            converged=_scalar_or_array(d[..., 16] > 0.5),
            iterations=_scalar_or_array(d[..., 17].astype(np.int64)),
            residual=_scalar_or_array(d[..., 18]),
        )

    def fk_solutions(self, lengths: ArrayLike, starts: int = 200, seed: int = 0) -> SolutionSet:
        """Distinct real forward-kinematics solutions from ``starts`` random starting poses.

        Newton (as :meth:`fk`) runs from uniformly random rotations and positions in a ball about
        the base centroid large enough to hold every pose the legs allow; converged poses that
        differ by more than 1e-6 are kept. The count is what the search found: a general
        platform has up to 40 complex solutions, of which the real ones vary; more ``starts``
        find more. For a planar base and platform the mirror image of each solution in the
        base plane is a solution too.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit import se3
        >>> from mrkit.closed_chains import StewartGough
        >>> sg = StewartGough.symmetric(1.0, 0.6)
        >>> T = se3.exp([0.1, 0.0, 0.0, 0.0, 0.1, 1.1])
        >>> s = sg.fk_solutions(sg.ik(T), starts=200, seed=1)
        >>> s.count >= 2, bool(min(np.abs(P - T).max() for P in s.poses) < 1e-9)
        (True, True)
        """
        if not isinstance(starts, (int, np.integer)) or starts < 1:
            raise InvalidInputError(f"starts: expected a positive int, got {starts!r}")
        if not isinstance(seed, (int, np.integer)) or seed < 0:
            raise InvalidInputError(f"seed: expected a non-negative int, got {seed!r}")
        poses, conv = self._core.fk_solutions(lengths, int(starts), int(seed))
        return SolutionSet(
            poses=poses, count=len(poses), starts=int(starts), converged_starts=int(conv)
        )

    def inverse_jacobian(self, T: ArrayLike, frame: str = "space") -> _Array:
        """``J^-1`` with ``ldot = J^-1 V`` (book section 7.3.2): row i is the unit line of leg
        i, ``[(r_i x u_i)^T, u_i^T]`` for the space twist (``r_i = p + R b_i``) or
        ``[(b_i x R^T u_i)^T, (R^T u_i)^T]`` for the body twist. ``(..., 4, 4) -> (..., 6, 6)``.
        """
        return self._core.inverse_jacobian(T, _frame(frame))

    def jacobian(self, T: ArrayLike, frame: str = "space") -> _Array:
        """The forward Jacobian ``J = (J^-1)^-1``, ``V = J ldot`` (twist (omega, v) in the space
        or body frame). Raises ValueError at an actuator singularity."""
        return self._core.jacobian(T, _frame(frame))

    def wrench(self, T: ArrayLike, forces: ArrayLike, frame: str = "space") -> _Array:
        """The wrench (m, f) the leg forces apply to the platform, ``F = J^-T tau``, so that
        ``tau . ldot = F . V`` (virtual work)."""
        return self._core.wrench(T, forces, _frame(frame))

    def leg_forces(self, T: ArrayLike, wrench: ArrayLike, frame: str = "space") -> _Array:
        """The leg forces that apply the wrench (m, f) to the platform: ``tau = J^T F``
        (to hold a load ``F_ext``, pass ``-F_ext``). Raises ValueError at an actuator
        singularity."""
        return self._core.leg_forces(T, wrench, _frame(frame))

    def singularity(self, T: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Classify poses ``(..., 4, 4)`` (legs at their IK lengths) from the closure
        ``|d_i|^2 - l_i^2 = 0``: actuator singular where the six leg lines are linearly
        dependent; a zero-length leg is a configuration-space singularity; the end effector
        (the platform) has no singularities of its own."""
        return _singularity(self._core.singularity(T, float(tol)))

    def plot(self, T: ArrayLike, ax: Any = None, **kw: Any) -> Any:
        """Draw the platform at pose ``T`` (matplotlib, 3D); see
        :func:`mrkit.plot_closed_chains.draw_stewart_gough`."""
        from ..plot_closed_chains import draw_stewart_gough

        return draw_stewart_gough(self, T, ax=ax, **kw)

    def animate(self, T: ArrayLike, **kw: Any) -> Any:
        """A matplotlib ``FuncAnimation`` along the platform poses ``(frames, 4, 4)``; see
        :func:`mrkit.plot_closed_chains.animate_stewart_gough`."""
        from ..plot_closed_chains import animate_stewart_gough

        return animate_stewart_gough(self, T, **kw)
