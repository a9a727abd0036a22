"""Spatial inertias of rigid bodies (book section 8.2).

A body of mass m with centre of mass at c (in a frame {b}) and rotational inertia I_c about its
centre of mass has the 6x6 spatial inertia (twists (omega, v), wrenches (m, f))::

    G_b = [[I_c + m [c]^T [c],  m [c]],
           [m [c]^T,            m I  ]]

and, seen from another frame {a}, ``G_a = [Ad_{T_ba}]^T G_b [Ad_{T_ba}]`` (eq. 8.42).

The standard solids return the 3x3 rotational inertia about their centre of mass; turn it into a
spatial inertia with :func:`spatial_inertia`. :func:`validate` rejects physically impossible
inertias: not symmetric, not of rigid-body form, negative mass, a rotational inertia that is not
positive semidefinite or whose principal moments violate the triangle inequality
I1 + I2 >= I3. Idealised bodies (point masses, thin rods) are only semidefinite and are accepted,
as is the all-zero inertia of a massless link.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _args, _core
from .errors import InvalidInputError

__all__ = [
    "PhysicallyImpossibleInertiaWarning",
    "spatial_inertia",
    "change_frame",
    "combine",
    "validate",
    "is_valid",
    "mass",
    "center_of_mass",
    "rotational_inertia",
    "principal_axes",
    "moment_about",
    "point_mass",
    "rod",
    "ring",
    "disc",
    "cylinder",
    "box",
    "cube",
    "solid_sphere",
    "hollow_sphere",
]

_F = NDArray[np.float64]
_Z = (0.0, 0.0, 1.0)


def spatial_inertia(
    mass: float, com: ArrayLike = (0.0, 0.0, 0.0), inertia: ArrayLike | None = None
) -> _F:
    """The 6x6 spatial inertia of a body of ``mass`` whose centre of mass is at ``com`` and whose
    rotational inertia about the centre of mass is ``inertia`` (3x3, default zero: a point mass).

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.spatial_inertia(10.0, inertia=mrkit.inertia.ring(10.0, 3.0, axis="x")).diagonal()
    array([90., 45., 45., 10., 10., 10.])
    """
    i = np.zeros((3, 3)) if inertia is None else _args.matrix("inertia", inertia, (3, 3))
    return _core.inertia_spatial(_args.real("mass", mass), _args.vector("com", com, 3), i)


def change_frame(G_b: ArrayLike, T_ba: ArrayLike) -> _F:
    """The inertia ``G_b`` (expressed in {b}) expressed in {a}: ``[Ad_{T_ba}]^T G_b [Ad_{T_ba}]``
    (eq. 8.42), where ``T_ba`` is frame {a} relative to {b}.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> G = mrkit.inertia.spatial_inertia(2.0)
    >>> T_ba = np.eye(4); T_ba[0, 3] = 1.0          # {a} is 1 m along x of {b}
    >>> mrkit.inertia.center_of_mass(mrkit.inertia.change_frame(G, T_ba))
    array([-1.,  0.,  0.])
    """
    G = _args.matrix("G_b", G_b, (6, 6))
    _core.inertia_validate(G, "G_b")
    return _core.inertia_change_frame(G, T_ba)


def combine(inertias: Sequence[ArrayLike], frames: Sequence[ArrayLike]) -> tuple[_F, _F]:
    """Combine rigidly attached bodies (exercise 8.10). ``inertias[k]`` is body k's spatial
    inertia in its own frame {k} and ``frames[k]`` is T_ak, the pose of {k} in a common frame
    {a}. Returns ``(G, com)``: the total spatial inertia in the frame at the common centre of
    mass with axes parallel to {a}'s, and the position of that centre of mass in {a}.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> G1 = mrkit.inertia.spatial_inertia(1.0)
    >>> T1, T2 = np.eye(4), np.eye(4); T1[0, 3], T2[0, 3] = -1.0, 1.0
    >>> G, com = mrkit.inertia.combine([G1, G1], [T1, T2])
    >>> G.diagonal(), com
    (array([0., 2., 2., 2., 2., 2.]), array([0., 0., 0.]))
    """
    return _core.inertia_combine(_sequence("inertias", inertias), _sequence("frames", frames))


def _sequence(name: str, x: object) -> list[object]:
    """A list of the items of a sequence of arrays (a single 2-D array is not a sequence here)."""
    if x is None or isinstance(x, (str, bytes)) or not hasattr(x, "__iter__"):
        raise TypeError(f"{name}: expected a sequence of arrays, got {type(x).__name__}")
    return list(x)  # type: ignore[call-overload]


class PhysicallyImpossibleInertiaWarning(UserWarning):
    """A model holds a spatial inertia no rigid body has (principal moments about the centre of
    mass that are negative or break the triangle inequality ``I1 + I2 >= I3``, or a 6 x 6 matrix
    without the rigid-body block structure).

    The dynamics is well defined for any symmetric 6 x 6 matrix, so :class:`mrkit.OpenChain`
    computes with it and warns once per model, naming the links; ``OpenChain(...,
    strict=True)`` (or :func:`validate`) refuses it instead. Filter it as any warning::

        warnings.filterwarnings("ignore", category=mrkit.PhysicallyImpossibleInertiaWarning)

    Examples
    --------
    >>> import warnings, numpy as np, mrkit
    >>> G = np.diag([1.0, 1.0, 3.0, 1.0, 1.0, 1.0])          # 1 + 1 < 3
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     chain = mrkit.OpenChain(np.eye(4), np.eye(6)[:, [2]], [np.eye(4)] * 2, [G])
    >>> w[0].category.__name__, "link 'link1'" in str(w[0].message)
    ('PhysicallyImpossibleInertiaWarning', True)
    >>> chain.mass_matrix([0.0])
    array([[3.]])
    """


def validate(G: ArrayLike, name: str = "G") -> None:
    """Raise ValueError (naming ``name`` and the violated property) unless ``G`` is a physically
    possible spatial inertia (the strict check; models only warn, see
    :class:`PhysicallyImpossibleInertiaWarning`). Moments about the centre of mass are compared
    with the absolute tolerance ``1e-9 (|A| + m * 1 m^2)`` (``A`` the upper-left block), so a
    point-like link whose moments are round-off (``-5e-20``) passes.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.inertia.validate(np.diag([1.0, 1.0, 3.0, 1.0, 1.0, 1.0]))
    Traceback (most recent call last):
        ...
    mrkit.InvalidInputError: G: principal moments about the centre of mass 1.000000e0, 1.000000e0, 3.000000e0 violate the triangle inequality I1 + I2 >= I3 (no mass distribution has them)
    """
    if not isinstance(name, str):
        raise TypeError(
            f"name: expected the argument name to report, a str, got {type(name).__name__}"
        )
    _core.inertia_validate(G, name)


def is_valid(G: ArrayLike) -> bool:
    """True when :func:`validate` accepts ``G``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> mrkit.inertia.is_valid(np.diag([1.0, 1.0, 1.0, 2.0, 2.0, 2.0])), mrkit.inertia.is_valid(-np.eye(6))
    (True, False)
    """
    try:
        _core.inertia_validate(G, "G")
    except ValueError:
        return False
    return True


def mass(G: ArrayLike) -> float:
    """The mass of a spatial inertia.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.mass(mrkit.inertia.spatial_inertia(3.0, (1.0, 0.0, 0.0)))
    3.0
    """
    return float(_core.inertia_decompose(G)[0])


def center_of_mass(G: ArrayLike) -> _F:
    """The centre of mass, in the frame of ``G``.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.center_of_mass(mrkit.inertia.spatial_inertia(3.0, (1.0, 2.0, 0.0)))
    array([1., 2., 0.])
    """
    return _core.inertia_decompose(G)[1]


def rotational_inertia(G: ArrayLike) -> _F:
    """The 3x3 rotational inertia about the centre of mass (axes of the frame of ``G``).

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> I = mrkit.inertia.solid_sphere(1.0, 1.0)
    >>> np.allclose(mrkit.inertia.rotational_inertia(mrkit.inertia.spatial_inertia(1.0, (0, 0, 2.0), I)), I)
    True
    """
    return _core.inertia_decompose(G)[2]


def principal_axes(inertia: ArrayLike) -> tuple[_F, _F]:
    """Principal moments (ascending) and principal axes (columns of a rotation matrix) of a 3x3
    rotational inertia.

    Examples
    --------
    >>> import mrkit
    >>> moments, axes = mrkit.inertia.principal_axes(mrkit.inertia.box(12.0, 1.0, 2.0, 3.0))
    >>> moments
    array([ 5., 10., 13.])
    """
    return _core.inertia_principal_axes(inertia)


def moment_about(
    inertia: ArrayLike, axis: ArrayLike, mass: float = 0.0, offset: ArrayLike = (0.0, 0.0, 0.0)
) -> float:
    """The scalar moment of inertia ``u^T I u`` about the unit axis u through the centre of
    mass, or, given the ``mass`` and the ``offset`` of a parallel axis from the centre of mass,
    about that axis (parallel-axis theorem: ``+ m d^2`` with d the distance between the axes).

    Examples
    --------
    >>> import mrkit
    >>> I = mrkit.inertia.ring(10.0, 3.0, axis="x")
    >>> round(mrkit.inertia.moment_about(I, [1, 1, 0]), 9)     # (90 + 45) / 2
    67.5
    """
    u = _args.vector("axis", axis, 3)
    norm = float(np.linalg.norm(u))
    if not norm > 0 or not np.isfinite(norm):
        raise InvalidInputError(f"axis: expected a nonzero finite direction, got {u}")
    u = u / norm
    m = _args.nonnegative("mass", mass)
    r = _args.vector("offset", offset, 3)
    d = r - (r @ u) * u
    return float(u @ _args.matrix("inertia", inertia, (3, 3)) @ u + m * (d @ d))


def _axis(axis: ArrayLike | str) -> _F:
    if isinstance(axis, str):
        try:
            return np.eye(3)["xyz".index(axis.lower())]
        except ValueError:
            raise InvalidInputError(
                f"axis: expected 'x', 'y', 'z' or a 3-vector, got {axis!r}"
            ) from None
    return _args.vector("axis", axis, 3)


def point_mass(mass: float) -> _F:
    """A point mass: zero rotational inertia about itself.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.point_mass(2.0)
    array([[0., 0., 0.],
           [0., 0., 0.],
           [0., 0., 0.]])
    """
    return _core.inertia_solid("point_mass", _args.real("mass", mass), [], _Z)


def rod(mass: float, length: float, axis: ArrayLike | str = "z") -> _F:
    """A thin rod along ``axis``: m L^2 / 12 about perpendicular axes through its centre.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.rod(12.0, 1.0).diagonal()
    array([1., 1., 0.])
    """
    return _core.inertia_solid(
        "rod", _args.real("mass", mass), [_args.nonnegative("length", length)], _axis(axis)
    )


def ring(mass: float, radius: float, axis: ArrayLike | str = "z") -> _F:
    """A thin ring with normal ``axis``: m r^2 about the normal, m r^2 / 2 about any diameter.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.ring(10.0, 3.0, axis="x").diagonal()
    array([90., 45., 45.])
    """
    return _core.inertia_solid(
        "ring", _args.real("mass", mass), [_args.nonnegative("radius", radius)], _axis(axis)
    )


def disc(mass: float, radius: float, axis: ArrayLike | str = "z") -> _F:
    """A thin uniform disc with normal ``axis``: m r^2 / 2 about the normal, m r^2 / 4 about a
    diameter.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.disc(4.0, 1.0).diagonal()
    array([1., 1., 2.])
    """
    return _core.inertia_solid(
        "disc", _args.real("mass", mass), [_args.nonnegative("radius", radius)], _axis(axis)
    )


def cylinder(mass: float, radius: float, height: float, axis: ArrayLike | str = "z") -> _F:
    """A solid cylinder along ``axis``: m r^2 / 2 about the axis, m (3 r^2 + h^2) / 12 about
    perpendicular axes through the centre.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.cylinder(12.0, 1.0, 2.0).diagonal()
    array([7., 7., 6.])
    """
    return _core.inertia_solid(
        "cylinder",
        _args.real("mass", mass),
        [_args.nonnegative("radius", radius), _args.nonnegative("height", height)],
        _axis(axis),
    )


def box(mass: float, a: float, b: float, c: float) -> _F:
    """A solid box with sides a, b, c along x, y, z: m (b^2 + c^2) / 12, ...

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.box(12.0, 1.0, 2.0, 3.0).diagonal()
    array([13., 10.,  5.])
    """
    return _core.inertia_solid(
        "box",
        _args.real("mass", mass),
        [_args.nonnegative("a", a), _args.nonnegative("b", b), _args.nonnegative("c", c)],
        _Z,
    )


def cube(mass: float, side: float) -> _F:
    """A solid cube: m l^2 / 6 about every axis through its centre.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.cube(3.0, 2.0).diagonal()
    array([2., 2., 2.])
    """
    s = _args.nonnegative("side", side)
    return box(mass, s, s, s)


def solid_sphere(mass: float, radius: float) -> _F:
    """A solid sphere: 2 m r^2 / 5.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.solid_sphere(5.0, 1.0).diagonal()
    array([2., 2., 2.])
    """
    return _core.inertia_solid(
        "solid_sphere", _args.real("mass", mass), [_args.nonnegative("radius", radius)], _Z
    )


def hollow_sphere(mass: float, radius: float) -> _F:
    """A thin spherical shell: 2 m r^2 / 3.

    Examples
    --------
    >>> import mrkit
    >>> mrkit.inertia.hollow_sphere(3.0, 1.0).diagonal()
    array([2., 2., 2.])
    """
    return _core.inertia_solid(
        "hollow_sphere", _args.real("mass", mass), [_args.nonnegative("radius", radius)], _Z
    )
