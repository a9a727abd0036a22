"""Kinematics of closed chains (book chapter 7): parallel mechanisms with every assembly mode.

Four mechanisms, each built from its geometry, with closed-form inverse kinematics (batched over
leading axes), forward kinematics that returns every real assembly mode it can, Jacobians,
statics by virtual work and the singularity classification of section 7.4:

* :class:`StewartGough` -- the 6xUPS platform from six base and six platform anchors;
* :class:`FourBar` -- the planar four-bar linkage from its four link lengths;
* :class:`ThreeRPR` -- the planar 3xRPR platform (all real assembly modes, up to 6);
* :class:`ThreeRRR` -- the planar 3xRRR platform (its FK is a 3xRPR's from the elbows);
* :class:`Delta` -- the Delta robot (3xRUU) from its radii and arm lengths;
* :class:`LoopChain` -- any closed chain as loops of joints with screw axes (section 7.2).

Twists are (omega, v) and wrenches (m, f) as everywhere in mrkit. The mathematics runs in Rust
(``crates/mrkit/src/closed_chains``); the formulas are in ``docs/closed_chains.md``.

Examples
--------
>>> import numpy as np
>>> from mrkit import se3
>>> from mrkit.closed_chains import StewartGough, ThreeRPR
>>> sg = StewartGough.symmetric(base_radius=1.0, platform_radius=0.6)
>>> T = se3.exp([0.05, -0.1, 0.2, 0.02, 0.03, 1.0])     # platform pose T_sb
>>> L = sg.ik(T)                                         # six leg lengths, closed form
>>> r = sg.fk(L, guess=se3.exp([0, 0, 0, 0, 0, 0.9]))   # Newton on SE(3)
>>> bool(r.converged), bool(np.allclose(r.T, T, atol=1e-10))
(True, True)
>>> rpr = ThreeRPR([[0, 0], [4, 0], [1, 3.5]], [[-0.5, -0.3], [0.7, -0.2], [0.1, 0.6]])
>>> modes = rpr.fk_all(rpr.ik([0.3, 1.5, 1.2]))         # every real assembly (phi, x, y)
>>> bool(np.any(np.all(np.abs(modes - [0.3, 1.5, 1.2]) < 1e-10, axis=1)))
True
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _core

__all__ = [
    "StewartGough",
    "FourBar",
    "ThreeRPR",
    "ThreeRRR",
    "Delta",
    "LoopChain",
    "LoopClosure",
    "ForwardResult",
    "SolutionSet",
    "FourBarAssembly",
    "FourBarInverse",
    "Singularity",
]

_Array = NDArray[np.float64]

#: Default relative singular-value threshold of the singularity classification.
RANK_TOL = 1e-9


def _frame(frame: str) -> bool:
    if frame not in ("space", "body"):
        raise ValueError(f"frame: expected 'space' or 'body', got {frame!r}")
    return frame == "body"


def _scalar_or_array(x: NDArray[Any]) -> Any:
    return x.item() if x.ndim == 0 else x


@dataclass(frozen=True)
class ForwardResult:
    """Outcome of :meth:`StewartGough.fk` (arrays with the batch shape when batched).

    Attributes
    ----------
    T : ndarray (..., 4, 4)
        The platform pose found (the last iterate when not converged).
    converged : bool or ndarray of bool
        Every leg length is matched to ``tol`` (relative to the platform's size).
    iterations : int or ndarray
        Newton iterations used.
    residual : float or ndarray
        ``max_i |l_i(T) - L_i|`` at ``T``.
    """

    T: _Array
    converged: Any
    iterations: Any
    residual: Any


@dataclass(frozen=True)
class SolutionSet:
    """Distinct real forward-kinematics solutions found by a multi-start search.

    Attributes
    ----------
    poses : ndarray (k, 4, 4)
        The solutions, by decreasing height of the platform origin.
    count : int
        ``k``, the number of distinct solutions found.
    starts, converged_starts : int
        Starts tried and starts whose Newton iteration converged.
    """

    poses: _Array
    count: int
    starts: int
    converged_starts: int


@dataclass(frozen=True)
class FourBarAssembly:
    """Both assembly branches of a four-bar for each input (or output) angle.

    Attributes
    ----------
    theta_coupler : ndarray (..., 2)
        The coupler angle on branch 0 and branch 1.
    theta_output : ndarray (..., 2)
        The output angle on each branch.
    reachable : bool or ndarray of bool
        False where the loop cannot be closed; the angles there are 0 and meaningless.
    """

    theta_coupler: _Array
    theta_output: _Array
    reachable: Any


@dataclass(frozen=True)
class FourBarInverse:
    """Both inverse-kinematics branches of a four-bar for each output angle.

    Attributes
    ----------
    theta_input, theta_coupler : ndarray (..., 2)
        Input and coupler angles on branch 0 (the crank tip on the left of the line from the
        output tip to O2) and branch 1.
    reachable : bool or ndarray of bool
        False where the loop cannot be closed; the angles there are 0 and meaningless.
    """

    theta_input: _Array
    theta_coupler: _Array
    reachable: Any


@dataclass(frozen=True)
class Singularity:
    """Singularity classification of a closed-chain configuration (book section 7.4).

    Attributes
    ----------
    configuration_space : bool or ndarray of bool
        The constraint Jacobian ``H = [H_a H_p]`` loses rank: the configuration space is not
        smooth here.
    actuator : bool or ndarray of bool
        ``H_p`` loses rank: with the actuators locked the mechanism can still move (the forward
        kinematics branches meet; for platforms, the leg lines are dependent).
    end_effector : bool or ndarray of bool
        The end-effector map restricted to the configuration space loses rank: the end effector
        cannot move in some direction whatever the actuators do.
    sigma_constraint, sigma_passive, sigma_end_effector : float or ndarray
        The smallest relative singular value behind each decision (0 = exactly singular).
    """

    configuration_space: Any
    actuator: Any
    end_effector: Any
    sigma_constraint: Any
    sigma_passive: Any
    sigma_end_effector: Any

    @property
    def any(self) -> Any:
        """True where the configuration is singular of some kind."""
        return np.logical_or(
            np.logical_or(self.configuration_space, self.actuator), self.end_effector
        )


def _singularity(d: _Array) -> Singularity:
    def f(k: int, flag: bool) -> Any:
        v = d[..., k] > 0.5 if flag else d[..., k]
        return _scalar_or_array(np.asarray(v))

    return Singularity(f(0, True), f(1, True), f(2, True), f(3, False), f(4, False), f(5, False))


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
            raise ValueError(f"max_iterations: expected a non-negative int, got {max_iterations!r}")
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
            raise ValueError(f"starts: expected a positive int, got {starts!r}")
        if not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ValueError(f"seed: expected a non-negative int, got {seed!r}")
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
        from .plot_closed_chains import draw_stewart_gough

        return draw_stewart_gough(self, T, ax=ax, **kw)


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
            raise ValueError(f"branch: expected 0 or 1, got {branch!r}")
        th = np.asarray(theta, dtype=np.float64)
        s = self.fk(th)
        if not np.all(s.reachable):
            raise ValueError("theta: the loop cannot be closed at (some of) these input angles")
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
        from .plot_closed_chains import draw_four_bar

        return draw_four_bar(self, theta, branch=branch, ax=ax, **kw)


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
        return self._core.fk_all(lengths)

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

    def plot_singularities(
        self, phi: float, x: ArrayLike, y: ArrayLike, ax: Any = None, **kw: Any
    ) -> Any:
        """Draw the actuator-singularity curves at platform angle ``phi`` over the grid (the
        zero contour of :meth:`singularity_map`) with the base points."""
        from .plot_closed_chains import draw_singularity_curves

        return draw_singularity_curves(self, phi, x, y, ax=ax, **kw)

    def plot(self, pose: ArrayLike, ax: Any = None, **kw: Any) -> Any:
        """Draw the mechanism at ``pose`` = (phi, x, y) (matplotlib)."""
        from .plot_closed_chains import draw_three_rpr

        return draw_three_rpr(self, pose, ax=ax, **kw)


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
            raise ValueError(
                f"pose: {int(np.size(ok) - np.count_nonzero(ok))} pose(s) out of "
                "reach (use ThreeRRR.reachable to mask them)"
            )
        return d[..., :3]

    def fk_all(self, theta: ArrayLike) -> _Array:
        """Every real assembly mode ``(k, 3)`` for actuated angles ``(3,)``: with the elbows
        fixed, the platform hangs on three links of fixed length, a 3xRPR with base points at
        the elbows (:meth:`ThreeRPR.fk_all`, k <= 6)."""
        return self._core.fk_all(theta)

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
            raise ValueError(
                f"p: {int(np.size(ok) - np.count_nonzero(ok))} position(s) out of "
                "the workspace (use Delta.reachable to mask them)"
            )
        return d[..., :3]

    def fk(self, theta: ArrayLike) -> _Array:
        """Platform positions ``(k, 3)`` for motor angles ``(3,)``: the intersections of the
        three spheres of radius ``forearm`` about the ``C_i``, the lower one (the working
        assembly) first; k = 0 when the arms cannot close the loops."""
        return self._core.fk(theta)

    def _position(self, theta: ArrayLike, p: ArrayLike | None) -> ArrayLike:
        if p is not None:
            return p
        sols = self.fk(theta)
        if len(sols) == 0:
            raise ValueError("theta: the loops cannot be closed at these motor angles")
        return sols[0]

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
        from .plot_closed_chains import draw_delta

        return draw_delta(self, theta, ax=ax, **kw)


@dataclass(frozen=True)
class LoopClosure:
    """Outcome of :meth:`LoopChain.solve_passive`.

    Attributes
    ----------
    theta : ndarray (n,)
        All joint values, the actuated ones as given.
    converged : bool
        The stacked closure residual is within ``tol``.
    iterations : int
    residual : float
        Largest component of the closure residual.
    """

    theta: _Array
    converged: bool
    iterations: int
    residual: float


def _steps(steps: Any, name: str) -> list[tuple[int, float]]:
    out = []
    for s in steps:
        if isinstance(s, (int, np.integer)):
            out.append((int(s), 1.0))
        else:
            j, d = s
            out.append((int(j), float(d)))
    return out


class LoopChain:
    """A closed chain as loops of joints with screw axes (book sections 7.2-7.3).

    Joint ``j`` has the screw axis ``S_j = (omega, v)`` in the fixed frame at the home
    configuration theta = 0, which must be assembled. A loop lists the joints met walking from
    the ground around to the ground, each as an index or ``(index, -1)`` when the walk passes
    the joint from its child link to its parent; its closure is
    ``log(prod_k exp([S_jk] s_k theta_jk)) = 0``. Stacking the loops' space Jacobians gives the
    constraint Jacobian ``H = [H_a H_p]`` split by the ``actuated`` joints; the end effector is
    reached by the joint path ``end_effector[0]`` from the ground with home pose
    ``end_effector[1]``.

    * passive rates ``thetadot_p = -H_p^+ H_a thetadot_a`` (:meth:`passive_jacobian`);
    * forward Jacobian ``V_s = J_a thetadot_a``, ``J_a = J_ee,a - J_ee,p H_p^+ H_a``;
    * ``planar=True`` keeps the closure rows (omega_z, v_x, v_y) of planar mechanisms.

    Examples
    --------
    A four-bar (ground 4, crank 1, coupler 3.5, output 3) as one loop of four revolute joints:

    >>> import numpy as np
    >>> from mrkit.closed_chains import FourBar, LoopChain
    >>> fb = FourBar(4.0, 1.0, 3.5, 3.0)
    >>> s = fb.fk(0.7)
    >>> A = np.array([np.cos(0.7), np.sin(0.7)])
    >>> B = A + 3.5 * np.array([np.cos(s.theta_coupler[0]), np.sin(s.theta_coupler[0])])
    >>> rz = lambda q: [0, 0, 1, q[1], -q[0], 0]
    >>> lc = LoopChain([rz([0, 0]), rz(A), rz(B), rz([4, 0])], loops=[[0, 1, 2, 3]],
    ...                actuated=[0], end_effector=([0, 1], np.eye(4)), planar=True)
    >>> r = lc.solve_passive([0.1, 0, 0, 0])
    >>> th4 = s.theta_output[0] + r.theta[:3].sum()          # relative angles add up
    >>> bool(r.converged), bool(abs(th4 - fb.fk(0.8).theta_output[0]) < 1e-10)
    (True, True)
    """

    def __init__(
        self,
        screw_axes: ArrayLike,
        loops: Any,
        actuated: Any,
        end_effector: tuple[Any, ArrayLike] | None = None,
        planar: bool = False,
    ) -> None:
        path, home = ([], np.eye(4)) if end_effector is None else end_effector
        self._core = _core.LoopChain(
            screw_axes,
            [_steps(l, "loops") for l in loops],
            [int(a) for a in actuated],
            _steps(path, "end_effector"),
            home,
            bool(planar),
        )

    @property
    def dof(self) -> int:
        """Number of joints."""
        return self._core.dof

    @property
    def actuated(self) -> list[int]:
        return self._core.actuated

    @property
    def passive(self) -> list[int]:
        return self._core.passive

    def closure(self, theta: ArrayLike) -> _Array:
        """Stacked loop-closure residuals (6, or 3 if planar, per loop)."""
        return self._core.closure(theta)

    def constraint_jacobian(self, theta: ArrayLike) -> _Array:
        """``H`` (rows x n): the loops' space Jacobians stacked."""
        return self._core.constraint_jacobian(theta)

    def passive_jacobian(self, theta: ArrayLike) -> _Array:
        """``dtheta_p/dtheta_a = -H_p^+ H_a``; ValueError at an actuator singularity."""
        return self._core.passive_jacobian(theta)

    def forward_jacobian(self, theta: ArrayLike) -> _Array:
        """``J_a`` (6 x n_a): the end effector's space twist (omega, v) per actuated rate."""
        return self._core.forward_jacobian(theta)

    def end_effector(self, theta: ArrayLike) -> _Array:
        """The end-effector pose (4, 4) along its joint path."""
        return self._core.end_effector(theta)

    def solve_passive(
        self, theta: ArrayLike, tol: float = 1e-12, max_iterations: int = 100
    ) -> LoopClosure:
        """Forward kinematics: hold the actuated joints of ``theta`` and solve the closures for
        the passive ones, starting from their values in ``theta``, by Gauss-Newton
        ``theta_p <- theta_p - H_p^+ h(theta)``."""
        th, ok, it, res = self._core.solve_passive(theta, float(tol), int(max_iterations))
        return LoopClosure(theta=th, converged=ok, iterations=it, residual=res)

    def singularity(self, theta: ArrayLike, tol: float = RANK_TOL) -> Singularity:
        """Section 7.4's classification from the ranks of ``H``, ``H_p`` and the end-effector
        Jacobian on the tangent space."""
        return _singularity(self._core.singularity(theta, float(tol)))
