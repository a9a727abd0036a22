"""Twists, wrenches and screw axes, and their changes of frame (book sections 3.3.2 to 3.4).

Conventions, as in the book: a twist is ``V = (omega, v)``, a wrench is ``F = (m, f)`` (moment
first), both 6-vectors. ``T_ab`` is the configuration of frame {b} relative to {a}. Every function
accepts leading batch axes, which broadcast between arguments as in NumPy.

Changing frames (both take ``T_ab`` and turn a quantity given in {b} into {a}):

- twists, book eq. 3.83: ``V_a = [Ad_{T_ab}] V_b``
- wrenches, book eq. 3.98: ``F_a = [Ad_{T_ba}]^T F_b``

so that the power ``V . F = omega . m + v . f`` (:func:`power`) is the same in every frame.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core
from .errors import InvalidInputError

__all__ = [
    "Twist",
    "Wrench",
    "power",
    "screw_axis",
    "screw_parameters",
    "twist_change_frame",
    "wrench_change_frame",
    "wrench_from_force",
]


def screw_axis(q: ArrayLike, s: ArrayLike, h: ArrayLike) -> NDArray[np.float64]:
    """Normalized screw axis ``S = (s_hat, -s_hat x q + h s_hat)`` (book section 3.3.2.2).

    Parameters
    ----------
    q : array_like, shape (..., 3)
        A point on the screw axis.
    s : array_like, shape (..., 3)
        Direction of the axis (normalized here; must be nonzero).
    h : float or array_like of shape (...)
        Pitch (linear speed / angular speed). ``h = inf`` (or ``-inf``) is a pure translation
        along ``s`` (or ``-s``): ``S = (0, +-s_hat)``, and ``q`` is irrelevant.

    Returns
    -------
    ndarray, shape (..., 6)

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.spatial.screw_axis([3.0, 0.0, 0.0], [0.0, 0.0, 1.0], 2.0)
    array([ 0.,  0.,  1.,  0., -3.,  2.])
    >>> mrkit.spatial.screw_axis([0.0, 0.0, 0.0], [0.0, 2.0, 0.0], np.inf)
    array([0., 0., 0., 0., 1., 0.])
    """
    ha = _args.array("h", h, finite=False)
    inf = np.isinf(ha)
    return _core.spatial_screw_axis(q, s, np.where(inf, 0.0, ha), np.where(inf, np.sign(ha), 0.0))


def screw_parameters(
    S: ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64] | float]:
    """The point ``q`` nearest the origin, unit direction ``s_hat`` and pitch ``h`` of a screw.

    For ``S = (omega, v)`` with ``omega != 0``: ``s_hat = omega/|omega|``,
    ``h = omega . v / |omega|^2``, ``q = omega x v / |omega|^2``. For ``omega = 0``: ``q = 0``,
    ``s_hat = v/|v|``, ``h = inf``. The inverse of :func:`screw_axis` (up to the choice of q).

    Examples
    --------
    >>> import mrkit
    >>> q, s, h = mrkit.spatial.screw_parameters([0, 0, 1, 0, -3, 2])
    >>> q + 0.0, s, h
    (array([3., 0., 0.]), array([0., 0., 1.]), 2.0)
    """
    r = _core.spatial_screw_parameters(S)
    h = r[..., 6]
    return r[..., :3], r[..., 3:6], (float(h) if h.ndim == 0 else h)


def twist_change_frame(T_ab: ArrayLike, V_b: ArrayLike) -> NDArray[np.float64]:
    """Twist in {a} of a twist given in {b}: ``V_a = [Ad_{T_ab}] V_b`` (book eq. 3.83).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T_ab = mrkit.se3.from_rp(np.eye(3), [1.0, 0.0, 0.0])
    >>> mrkit.spatial.twist_change_frame(T_ab, [0, 0, 1.0, 0, 0, 0])  # spin about z_b
    array([ 0.,  0.,  1.,  0., -1.,  0.])
    """
    return _core.spatial_twist_change_frame(T_ab, V_b)


def wrench_change_frame(T_ab: ArrayLike, F_b: ArrayLike) -> NDArray[np.float64]:
    """Wrench in {a} of a wrench given in {b}: ``F_a = [Ad_{T_ba}]^T F_b`` (book eq. 3.98).

    Equivalently ``m_a = R m_b + p x (R f_b)``, ``f_a = R f_b`` with ``(R, p)`` of ``T_ab``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> T_ab = mrkit.se3.from_rp(np.eye(3), [1.0, 0.0, 0.0])
    >>> mrkit.spatial.wrench_change_frame(T_ab, [0, 0, 0, 0, 0, -10.0])  # a weight at x = 1
    array([  0.,  10.,   0.,   0.,   0., -10.])
    """
    return _core.spatial_wrench_change_frame(T_ab, F_b)


def power(V: ArrayLike, F: ArrayLike) -> NDArray[np.float64] | float:
    """Power ``V . F = omega . m + v . f`` of a wrench along a twist in the same frame (eq. 3.95).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.spatial.power([0, 0, 2.0, 1.0, 0, 0], [0, 0, 3.0, 5.0, 0, 0])
    11.0
    """
    p = _core.spatial_power(V, F)
    return float(p) if p.ndim == 0 else p


def wrench_from_force(f: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
    """Wrench ``(r x f, f)`` of a force ``f`` applied at the point ``r`` (book eq. 3.94).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.spatial.wrench_from_force([0, 0, -10.0], [1.0, 0, 0]) + 0.0
    array([  0.,  10.,   0.,   0.,   0., -10.])
    """
    fa, ra = _last_axis("f", f, 3), _last_axis("r", r, 3)
    try:
        fa, ra = np.broadcast_arrays(fa, ra)
    except ValueError:
        raise InvalidInputError(
            f"f, r: batch shapes {fa.shape[:-1]} and {ra.shape[:-1]} do not broadcast"
        ) from None
    return np.concatenate([np.cross(ra, fa), fa], axis=-1)


def _last_axis(name: str, x: ArrayLike, k: int) -> NDArray[np.float64]:
    """A float64 array of shape ``(..., k)`` (checked by :mod:`mrkit._args`)."""
    a = _args.array(name, x)
    if a.shape[-1:] != (k,):
        raise InvalidInputError(f"{name}: expected shape (..., {k}), got {a.shape}")
    return a


@dataclass(frozen=True)
class Twist:
    """A twist ``(omega, v)`` with its frame-change and power operations.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> V = mrkit.spatial.Twist([0, 0, 1.0], [0, 0, 0])
    >>> V.change_frame(mrkit.se3.from_rp(np.eye(3), [1.0, 0, 0])).vector
    array([ 0.,  0.,  1.,  0., -1.,  0.])
    """

    omega: NDArray[np.float64]
    v: NDArray[np.float64]

    def __init__(self, omega: ArrayLike, v: ArrayLike) -> None:
        object.__setattr__(self, "omega", _last_axis("omega", omega, 3).copy())
        object.__setattr__(self, "v", _last_axis("v", v, 3).copy())

    @classmethod
    def from_vector(cls, V: ArrayLike) -> Twist:
        """From a ``(..., 6)`` array ``(omega, v)``."""
        a = _last_axis("V", V, 6)
        return cls(a[..., :3], a[..., 3:])

    @property
    def vector(self) -> NDArray[np.float64]:
        """The ``(..., 6)`` array ``(omega, v)``."""
        return np.concatenate([self.omega, self.v], axis=-1)

    def change_frame(self, T_ab: ArrayLike) -> Twist:
        """This twist (given in {b}) expressed in {a}: ``[Ad_{T_ab}] V``."""
        return Twist.from_vector(twist_change_frame(T_ab, self.vector))

    def power(self, F: Wrench) -> NDArray[np.float64] | float:
        """Power of the wrench ``F`` (same frame) along this twist."""
        if not isinstance(F, Wrench):
            raise TypeError(f"F: expected a mrkit.spatial.Wrench, got {type(F).__name__}")
        return power(self.vector, F.vector)


@dataclass(frozen=True)
class Wrench:
    """A wrench ``(m, f)`` with its frame-change operation.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> F = mrkit.spatial.Wrench([0, 0, 0], [0, 0, -10.0])
    >>> F.change_frame(mrkit.se3.from_rp(np.eye(3), [1.0, 0, 0])).m
    array([ 0., 10.,  0.])
    """

    m: NDArray[np.float64]
    f: NDArray[np.float64]

    def __init__(self, m: ArrayLike, f: ArrayLike) -> None:
        object.__setattr__(self, "m", _last_axis("m", m, 3).copy())
        object.__setattr__(self, "f", _last_axis("f", f, 3).copy())

    @classmethod
    def from_vector(cls, F: ArrayLike) -> Wrench:
        """From a ``(..., 6)`` array ``(m, f)``."""
        a = _last_axis("F", F, 6)
        return cls(a[..., :3], a[..., 3:])

    @property
    def vector(self) -> NDArray[np.float64]:
        """The ``(..., 6)`` array ``(m, f)``."""
        return np.concatenate([self.m, self.f], axis=-1)

    def change_frame(self, T_ab: ArrayLike) -> Wrench:
        """This wrench (given in {b}) expressed in {a}: ``[Ad_{T_ba}]^T F``."""
        return Wrench.from_vector(wrench_change_frame(T_ab, self.vector))
