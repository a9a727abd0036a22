"""The Delta robot (3xRUU, book section 7.1.3)."""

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
from .curves import Workspace, finite_scalar, grid_axis


class Delta:
    """The Delta robot (3xRUU, book section 7.1.3).

    Motor ``i`` sits at ``base_radius`` along the direction at ``120 i`` degrees about z; its
    upper arm (``upper_arm``) makes the angle theta_i below the horizontal (positive down);
    the forearm parallelogram (``forearm``) reaches the platform point at ``platform_radius``
    from the platform centre p, which stays parallel to the base. Loop closure per arm:
    ``|p - C_i(theta_i)| = forearm`` with ``C_i = (R - r + L_a cos th_i) e_i - L_a sin th_i e_z``.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.closed_chains import Delta
    >>> d = Delta(base_radius=0.2, platform_radius=0.05, upper_arm=0.3, forearm=0.8)
    >>> th = d.ik([0.05, -0.02, -0.6])
    >>> bool(np.allclose(d.fk(th)[0], [0.05, -0.02, -0.6], atol=1e-12))
    True
    """

    def __init__(
        self, base_radius: float, platform_radius: float, upper_arm: float, forearm: float
    ) -> None:
        self._core = _core.Delta(
            float(base_radius), float(platform_radius), float(upper_arm), float(forearm)
        )

    @property
    def dimensions(self) -> tuple[float, float, float, float]:
        """(base_radius, platform_radius, upper_arm, forearm)."""
        return self._core.dimensions

    def reachable(self, p: ArrayLike, elbow: str = "out") -> Any:
        """Whether each platform position ``(..., 3)`` can be reached by all three arms."""
        return _scalar_or_array(self._core.ik(p, elbow)[..., 3] > 0.5)

    def ik(self, p: ArrayLike, elbow: str = "out") -> _Array:
        """Motor angles ``(..., 3)`` for platform positions ``(..., 3)``, closed form per arm:
        ``th = -atan2(z, rho) -/+ acos(K / sqrt(rho^2 + z^2))`` with
        ``K = (|q|^2 + L_a^2 - L_b^2) / (2 L_a)``. ``elbow='out'`` (the usual assembly) or
        ``'in'``. Raises ValueError when some position is out of reach (see
        :meth:`reachable`)."""
        d = self._core.ik(p, elbow)
        ok = d[..., 3] > 0.5
        if not np.all(ok):
            raise InvalidInputError(
                f"p: {int(np.size(ok) - np.count_nonzero(ok))} position(s) out of "
                "the workspace (use Delta.reachable to mask them)"
            )
        return d[..., :3]

    def fk(self, theta: ArrayLike) -> _Array:
        """Platform positions ``(k, 3)`` for motor angles ``(3,)``: the intersections of the
        three spheres of radius ``forearm`` about the ``C_i``, the lower one (the working
        assembly) first; k = 0 when the arms cannot close the loops."""
        return _single(self._core.fk_modes(theta), "theta", "(3,) motor angles")

    def fk_modes(self, theta: ArrayLike) -> AssemblyModes:
        """Both assemblies of a batch of motor angles ``(..., 3)``: positions ``(..., 2, 3)``
        zero-padded (the lower first) and the count ``(...)`` (0, 1 or 2) of each. Collinear
        sphere centres (a circle of solutions) anywhere in the batch raise ValueError.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import Delta
        >>> d = Delta(0.2, 0.05, 0.3, 0.8)
        >>> p = np.array([[0.05, -0.02, -0.6], [0.0, 0.1, -0.7]])
        >>> r = d.fk_modes(d.ik(p))
        >>> r.count.tolist(), bool(np.allclose(r.poses[:, 0], p, atol=1e-12))
        ([2, 2], True)
        """
        return _modes(self._core.fk_modes(theta))

    def _position(self, theta: ArrayLike, p: ArrayLike | None) -> ArrayLike:
        if p is not None:
            return p
        r = self.fk_modes(theta)
        if np.any(np.asarray(r.count) == 0):
            raise InvalidInputError(
                "theta: the loops cannot be closed at (some of) these motor angles"
            )
        return r.poses[..., 0, :]

    def jacobian(self, theta: ArrayLike, p: ArrayLike | None = None) -> _Array:
        """``pdot = J thetadot`` ``(..., 3, 3)``, ``J = A^-1 B`` from ``A pdot = B thetadot``
        (rows of A: ``(p - C_i)^T``, ``B_ii = (p - C_i) . dC_i/dth_i``), at (theta, p); p
        defaults to the lower FK solution. ValueError at an actuator singularity."""
        return self._core.jacobian(theta, self._position(theta, p))

    def motor_torques(
        self, theta: ArrayLike, force: ArrayLike, p: ArrayLike | None = None
    ) -> _Array:
        """Motor torques that apply the force ``force`` to the platform: ``tau = J^T F``."""
        j = self.jacobian(theta, p)
        return np.einsum("...ji,...j->...i", j, np.asarray(force, dtype=np.float64))

    def elbows(self, theta: ArrayLike) -> _Array:
        """Elbow positions ``(..., 3, 3)`` (one row per arm), for drawings."""
        return self._core.elbows(theta)

    def singularity(
        self, theta: ArrayLike, p: ArrayLike | None = None, tol: float = RANK_TOL
    ) -> Singularity:
        """Classify (theta, p): actuator singular where A is (the forearms parallel to one
        plane), end-effector singular where some ``B_ii = 0`` (an upper arm in line with its
        forearm)."""
        return _singularity(self._core.singularity(theta, self._position(theta, p), float(tol)))

    def plot(self, theta: ArrayLike, ax: Any = None, **kw: Any) -> Any:
        """Draw the robot at motor angles ``theta`` (matplotlib, 3D)."""
        from ..plot_closed_chains import draw_delta

        return draw_delta(self, theta, ax=ax, **kw)

    def workspace(
        self,
        z: float,
        x: ArrayLike,
        y: ArrayLike,
        elbow: str = "out",
        theta_range: tuple[float, float] | None = None,
    ) -> Workspace:
        """The horizontal slice at height ``z`` of the reachable workspace over the grid ``x``
        by ``y``: the positions where all three arms close (:meth:`reachable`) and, when
        ``theta_range = (lo, hi)`` is given, every motor angle of the ``elbow`` solution lies
        in it.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import Delta
        >>> d = Delta(0.2, 0.05, 0.3, 0.8)
        >>> g = np.linspace(-0.8, 0.8, 81)
        >>> w = d.workspace(-0.6, g, g)
        >>> bool(w.reachable[40, 40]), bool(w.reachable[0, 0])     # centre in, corner out
        (True, False)
        """
        z = finite_scalar(z, "z")
        xs, ys = grid_axis(x, "x"), grid_axis(y, "y")
        X, Y = np.meshgrid(xs, ys)
        d = self._core.ik(np.stack([X, Y, np.full_like(X, z)], axis=-1), elbow)
        ok = d[..., 3] > 0.5
        if theta_range is not None:
            lo, hi = (float(v) for v in theta_range)
            if not lo < hi:
                raise InvalidInputError(f"theta_range: expected lo < hi, got {theta_range!r}")
            ok &= np.all((d[..., :3] >= lo) & (d[..., :3] <= hi), axis=-1)
        return Workspace(x=xs, y=ys, axes=("x", "y"), reachable=ok, fixed={"z": z})

    def animate(self, theta: ArrayLike, **kw: Any) -> Any:
        """A matplotlib ``FuncAnimation`` along the motor angles ``(frames, 3)``; see
        :func:`mrkit.plot_closed_chains.animate_delta`."""
        from ..plot_closed_chains import animate_delta

        return animate_delta(self, theta, **kw)
