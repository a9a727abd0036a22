"""The planar four-bar linkage (book sections 7.1-7.2 and 7.4)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import _core
from ..errors import InvalidInputError
from ._common import (
    RANK_TOL,
    FourBarAssembly,
    FourBarInverse,
    Singularity,
    _Array,
    _scalar_or_array,
    _singularity,
)
from .curves import SingularityCurves, zero_set


class FourBar:
    """The planar four-bar linkage (book sections 7.1-7.2) from its link lengths.

    Ground pivots at ``O2 = (0, 0)`` and ``O4 = (ground, 0)``; the input crank turns about O2 by
    ``theta`` (theta_2), the output link about O4 by theta_4, the coupler makes theta_3 with
    the ground line. Loop closure: ``a e^{i th2} + b e^{i th3} - c e^{i th4} - g = 0``.
    Branch 0 puts the coupler-output joint B on the left of the line from the crank tip A to
    O4, branch 1 on its right.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.closed_chains import FourBar
    >>> fb = FourBar(ground=4.0, input=1.0, coupler=3.5, output=3.0)
    >>> fb.grashof()
    'crank-rocker'
    >>> s = fb.fk(0.5)
    >>> bool(s.reachable), s.theta_output.shape
    (True, (2,))
    >>> th = np.array([0.5, s.theta_coupler[0], s.theta_output[0]])
    >>> bool(np.abs(fb.closure(th)).max() < 1e-12)
    True
    """

    def __init__(self, ground: float, input: float, coupler: float, output: float) -> None:
        self._core = _core.FourBar(float(ground), float(input), float(coupler), float(output))

    @property
    def lengths(self) -> tuple[float, float, float, float]:
        """(ground, input, coupler, output)."""
        return self._core.lengths

    def grashof(self) -> str:
        """Grashof's classification from s + l versus p + q (shortest, longest, the other two):
        ``'crank-rocker'`` (shortest is the input), ``'rocker-crank'`` (the output),
        ``'double-crank'`` (the ground), ``'double-rocker'`` (the coupler), ``'change-point'``
        (s + l = p + q) or ``'non-Grashof'`` (s + l > p + q)."""
        return self._core.grashof()

    def input_range(self) -> tuple[float, float]:
        """``(lo, hi)`` with the input assembling for ``|theta| in [lo, hi]`` (wrapped to
        (-pi, pi]); ``(0, pi)`` when the input turns fully."""
        return self._core.input_range()

    def fk(self, theta: ArrayLike) -> FourBarAssembly:
        """Both assemblies for input angles ``(...)``: coupler and output angles ``(..., 2)``
        (branch 0, branch 1) and a ``reachable`` flag (unreachable inputs give False and zeros,
        never NaN). Closed form: B is an intersection of the circle of radius ``coupler``
        about the crank tip and the circle of radius ``output`` about O4."""
        d = self._core.fk(theta)
        return FourBarAssembly(
            theta_coupler=d[..., [0, 2]],
            theta_output=d[..., [1, 3]],
            reachable=_scalar_or_array(d[..., 4] > 0.5),
        )

    def fk_all(self, theta: float) -> _Array:
        """The distinct assemblies ``(k, 2)`` of (theta_coupler, theta_output) for one input
        angle: k = 0 (unreachable), 1 (a branch point) or 2."""
        s = self.fk(float(theta))
        if not s.reachable:
            return np.zeros((0, 2))
        out = np.stack([s.theta_coupler, s.theta_output], axis=-1)
        same = np.abs(np.angle(np.exp(1j * (out[0] - out[1])))).max() < 1e-12
        return out[:1] if same else out

    def ik(self, theta_output: ArrayLike) -> FourBarInverse:
        """Both input angles and coupler angles for output angles ``(...)``, with
        ``reachable`` flags (the crank tip is an intersection of the circle of radius
        ``input`` about O2 and the circle of radius ``coupler`` about the output tip)."""
        d = self._core.ik(theta_output)
        return FourBarInverse(
            theta_input=d[..., [0, 2]],
            theta_coupler=d[..., [1, 3]],
            reachable=_scalar_or_array(d[..., 4] > 0.5),
        )

    def closure(self, theta: ArrayLike) -> _Array:
        """Loop-closure residual ``(..., 2)`` of joint angles ``(..., 3)`` = (th2, th3, th4)."""
        return self._core.closure(theta)

    def _config(self, theta: ArrayLike, branch: int) -> _Array:
        if branch not in (0, 1):
            raise InvalidInputError(f"branch: expected 0 or 1, got {branch!r}")
        th = np.asarray(theta, dtype=np.float64)
        s = self.fk(th)
        if not np.all(s.reachable):
            raise InvalidInputError(
                "theta: the loop cannot be closed at (some of) these input angles"
            )
        return np.stack([th, s.theta_coupler[..., branch], s.theta_output[..., branch]], axis=-1)

    def jacobian(self, theta: ArrayLike, branch: int = 0) -> _Array:
        """``(..., 2)`` passive rates per unit input rate, (dth3/dth2, dth4/dth2), on the given
        branch: ``dth4/dth2 = a sin(th3 - th2) / (c sin(th3 - th4))``,
        ``dth3/dth2 = -a sin(th4 - th2) / (b sin(th4 - th3))``. Raises ValueError at an
        actuator singularity (coupler and output aligned) or an unreachable input."""
        return self._core.jacobian(self._config(theta, branch))

    def input_torque(self, theta: ArrayLike, output_torque: ArrayLike, branch: int = 0) -> _Array:
        """The input torque that delivers ``output_torque`` at the output (no losses):
        ``tau_in = (dth4/dth2) tau_out`` from ``tau_in th2dot = tau_out th4dot``."""
        return self.jacobian(theta, branch)[..., 1] * np.asarray(output_torque, dtype=np.float64)

    def singularity(self, theta: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Classify joint configurations ``(..., 3)`` = (th2, th3, th4), input actuated, output
        angle as end effector: configuration-space singular where all links are parallel,
        actuator singular where coupler and output are aligned, end-effector singular where
        crank and coupler are aligned (the output at a limit)."""
        return _singularity(self._core.singularity(theta, float(tol)))

    def plot(self, theta: float, branch: int = 0, ax: Any = None, **kw: Any) -> Any:
        """Draw the linkage at input angle ``theta`` (matplotlib)."""
        from ..plot_closed_chains import draw_four_bar

        return draw_four_bar(self, theta, branch=branch, ax=ax, **kw)

    def constraint_jacobian(self, theta: ArrayLike) -> _Array:
        """``H = dh/d(theta2, theta3, theta4)`` ``(..., 2, 3)`` of the loop closure
        :meth:`closure` at joint angles ``(..., 3)``."""
        return self._core.constraint_jacobian(theta)

    def torus_function(self, kind: str) -> Any:
        """The function ``f(theta2, theta4)`` (arrays) whose zero set is the ``kind`` curve of
        :meth:`singularity_curves`: ``'configuration'``, ``'actuator'`` or
        ``'end_effector'``."""
        g, a, b, c = self.lengths
        if kind not in ("configuration", "actuator", "end_effector"):
            raise InvalidInputError(
                f"kind: expected 'configuration', 'actuator' or 'end_effector', got {kind!r}"
            )
        cols = {"actuator": [1, 2], "end_effector": [0, 1]}.get(kind)

        def f(t2: Any, t4: Any) -> Any:
            t2, t4 = np.broadcast_arrays(np.asarray(t2, np.float64), np.asarray(t4, np.float64))
            dx = g + c * np.cos(t4) - a * np.cos(t2)
            dy = c * np.sin(t4) - a * np.sin(t2)
            if cols is None:
                return np.hypot(dx, dy) - b
            H = self.constraint_jacobian(np.stack([t2, np.arctan2(dy, dx), t4], axis=-1))
            return np.linalg.det(H[..., :, cols])

        return f

    def singularity_curves(self, n: int = 181) -> SingularityCurves:
        """Singularity loci over the joint torus ``(theta2, theta4)`` in ``[-pi, pi]^2`` (book
        section 7.4), traced on an ``n`` by ``n`` grid by :func:`~mrkit.closed_chains.zero_set`.

        With A the crank tip, B the output tip and theta3 the direction of B - A, three
        functions of (theta2, theta4) are sampled:

        * ``'configuration'``: ``|B - A| - coupler``, zero on the configuration-space curve
          (the loop closes; both assembly branches);
        * ``'actuator'``: det of the passive columns (theta3, theta4) of the constraint
          Jacobian ``H`` (``-b c sin(theta3 - theta4)``), zero where coupler and output are
          aligned;
        * ``'end_effector'``: det of the (theta2, theta3) columns, zero where crank and coupler
          are aligned (the output angle at a limit).

        The linkage's singular configurations are where the last two curves cross the first.

        Examples
        --------
        >>> import numpy as np
        >>> from mrkit.closed_chains import FourBar
        >>> fb = FourBar(4.0, 1.0, 3.5, 3.0)                 # crank-rocker
        >>> s = fb.singularity_curves(n=91)
        >>> sorted(s.curves), s.axes
        (['actuator', 'configuration', 'end_effector'], ('theta2', 'theta4'))
        >>> q = s.points("end_effector")
        >>> bool(np.abs(fb.torus_function("end_effector")(q[:, 0], q[:, 1])).max() < 1e-9 * 3.5)
        True
        """
        if not isinstance(n, (int, np.integer)) or n < 3:
            raise InvalidInputError(f"n: expected an int >= 3, got {n!r}")
        t = np.linspace(-np.pi, np.pi, int(n))
        T2, T4 = np.meshgrid(t, t)
        kinds = ("configuration", "actuator", "end_effector")
        fs = {k: self.torus_function(k) for k in kinds}
        return SingularityCurves(
            x=t,
            y=t,
            axes=("theta2", "theta4"),
            curves={k: zero_set(fs[k], t, t) for k in kinds},
            values={k: fs[k](T2, T4) for k in kinds},
        )

    def animate(self, theta: ArrayLike, branch: int = 0, **kw: Any) -> Any:
        """A matplotlib ``FuncAnimation`` of the linkage along the input angles ``theta`` (one
        frame each); see :func:`mrkit.plot_closed_chains.animate_four_bar`."""
        from ..plot_closed_chains import animate_four_bar

        return animate_four_bar(self, theta, branch=branch, **kw)
