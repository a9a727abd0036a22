"""Result types and argument helpers shared by the mechanisms of :mod:`mrkit.closed_chains`."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import InvalidInputError

_Array = NDArray[np.float64]


#: Default relative singular-value threshold of the singularity classification.
RANK_TOL = 1e-9


def _frame(frame: str) -> bool:
    if frame not in ("space", "body"):
        raise InvalidInputError(f"frame: expected 'space' or 'body', got {frame!r}")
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


@dataclass(frozen=True)
class AssemblyModes:
    """Every real assembly mode of a batch of forward-kinematics problems, padded.

    A batch of lengths or angles ``(..., 3)`` has a variable number ``k`` of solutions per
    element; they come as one array with room for the most there can be (``K`` = 6 for the
    3xRPR and 3xRRR, 2 for the Delta), the first ``count`` rows of each element filled in the
    order of the single-element call and the rest zero (never NaN).

    Attributes
    ----------
    poses : ndarray (..., K, d)
        The solutions, zero-padded.
    count : int or ndarray of int (...,)
        ``k``, the number of real solutions of each element (0 when the loops cannot close).
    """

    poses: _Array
    count: Any

    @property
    def valid(self) -> NDArray[np.bool_]:
        """``(..., K)`` mask of the filled rows of :attr:`poses`."""
        k = np.asarray(self.count)
        return np.arange(self.poses.shape[-2]) < k[..., None]

    def solutions(self, index: Any = ()) -> _Array:
        """The ``(k, d)`` solutions of the batch element ``index`` (a tuple of indices; ``()``
        for an unbatched call)."""
        k = int(np.asarray(self.count)[index])
        return self.poses[index][:k]


def _modes(d: _Array, dim: int = 3) -> AssemblyModes:
    """Split the bindings' padded ``(..., 1 + K d)`` rows into :class:`AssemblyModes`."""
    count = d[..., 0].astype(np.int64)
    poses = d[..., 1:].reshape(d.shape[:-1] + ((d.shape[-1] - 1) // dim, dim))
    return AssemblyModes(poses=poses, count=_scalar_or_array(count))


def _single(d: _Array, arg: str, what: str, dim: int = 3) -> _Array:
    """The ``(k, d)`` solutions of an unbatched call from the bindings' padded row;
    ValueError naming ``arg`` for a batch."""
    if d.ndim != 1:
        raise InvalidInputError(
            f"{arg}: expected {what}, got shape {d.shape[:-1] + (3,)} (use fk_modes for batches)"
        )
    k = int(d[0])
    return d[1 : 1 + dim * k].reshape(k, dim)
