"""The geometry the viewer places in the scene, in NumPy only (no server needed to test it).

Every node of the 3D scene is posed by a position and a unit quaternion ``(w, x, y, z)``
(three.js's and viser's convention); the functions here turn the library's quantities (link
frames, screw axes, ellipsoids, twists, wrenches) into such poses, segments and arrows, all in
the space frame {s}.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidInputError

if TYPE_CHECKING:  # pragma: no cover
    from ..chain import OpenChain

__all__ = [
    "quaternion",
    "z_to",
    "segment_pose",
    "motion_transforms",
    "twist_arrows",
    "wrench_arrows",
    "spread_labels",
]

_Array = NDArray[np.float64]


def quaternion(R: ArrayLike) -> _Array:
    """The unit quaternion ``(w, x, y, z)`` (``w >= 0``) of the rotation matrix ``R``.

    Shepperd's method: the largest of ``4w^2 = 1 + tr R`` and ``4x^2 = 1 + 2 R_xx - tr R`` (and
    y, z) is taken as the pivot, so no division by a small number occurs.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.viewer.scene_math import quaternion
    >>> quaternion(np.eye(3))
    array([1., 0., 0., 0.])
    >>> Rz = np.array([[0.0, -1, 0], [1, 0, 0], [0, 0, 1]])   # 90 degrees about z
    >>> np.round(quaternion(Rz), 12)
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    R = np.asarray(R, dtype=float)
    t = np.trace(R)
    d = np.diag(R)
    k = int(np.argmax([t, *d]))
    if k == 0:
        w = 0.5 * np.sqrt(1.0 + t)
        q = np.array([w, R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        q[1:] /= 4.0 * w
    else:
        i = k - 1
        j, m = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + 2.0 * R[i, i] - t)
        q = np.empty(4)
        q[0] = (R[m, j] - R[j, m]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + m] = (R[m, i] + R[i, m]) / s
    if q[0] < 0:
        q = -q
    return q / np.linalg.norm(q)


def z_to(a: ArrayLike) -> _Array:
    """The smallest rotation taking the z axis to the direction ``a`` (cylinders, boxes and rods
    are modelled along their local z): about ``z x a`` by the angle between them (Rodrigues,
    eq. 3.51: ``R = I + [k] + [k]^2 / (1 + c)`` with ``k = z x a``, ``c = z . a``). For ``a``
    in the lower half-space (``c < 0``, where ``1 + c`` gets small) a half turn about x first
    takes z to -z, and the rest is computed from there.

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.viewer.scene_math import z_to
    >>> R = z_to([1.0, 0.0, 0.0])
    >>> np.round(R @ [0, 0, 1], 12) + 0.0, bool(np.allclose(R.T @ R, np.eye(3)))
    (array([1., 0., 0.]), True)
    >>> z_to([0, 0, 2.0])
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
    """
    u = np.asarray(a, dtype=float)
    u = u / np.linalg.norm(u)
    c = float(u[2])
    if c < 0.0:
        flip = np.diag([1.0, -1.0, -1.0])  # a half turn about x: z to -z
        return flip @ z_to(flip @ u)
    k = np.array([-u[1], u[0], 0.0])  # z x u
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + K + K @ K / (1.0 + c)


def segment_pose(p: ArrayLike, q: ArrayLike) -> tuple[_Array, _Array, float]:
    """``(centre, wxyz, length)`` of a rod from ``p`` to ``q`` (local z along ``q - p``);
    a zero-length rod gets the identity orientation.

    Examples
    --------
    >>> from mrkit.viewer.scene_math import segment_pose
    >>> c, wxyz, L = segment_pose([0, 0, 0], [0, 0, 2])
    >>> c, wxyz, L
    (array([0., 0., 1.]), array([1., 0., 0., 0.]), 2.0)
    """
    p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
    d = q - p
    L = float(np.linalg.norm(d))
    wxyz = quaternion(z_to(d)) if L > 0 else np.array([1.0, 0.0, 0.0, 0.0])
    return 0.5 * (p + q), wxyz, L


def motion_transforms(chain: OpenChain, theta: ArrayLike) -> _Array:
    """``E_0 .. E_n`` (n+1, 4, 4): ``E_i = e^[S1 theta1] ... e^[Si thetai]`` (eq. 4.14), the
    motion of everything riding on joint i (``E_0 = I``, the base). A body fixed to link i with
    pose ``T`` at home is at ``E_i T`` at ``theta``.

    Computed from the link frames as ``E_i = T_i(theta) T_i(0)^-1``.

    Examples
    --------
    >>> import numpy as np, mrkit
    >>> from mrkit.viewer.scene_math import motion_transforms
    >>> M = np.eye(4); M[0, 3] = 1.0
    >>> c = mrkit.OpenChain.from_axes(M, [[0, 0, 1]])
    >>> E = motion_transforms(c, [np.pi / 2])
    >>> np.round(E[1] @ M, 12)[:3, 3] + 0.0      # the tip, carried by joint 1: fk(theta)
    array([0., 1., 0.])
    """
    n = chain.dof
    th = np.asarray(theta, dtype=float).reshape(n)
    frames = np.asarray(chain.link_frames(th)).reshape(n + 1, 4, 4)
    home = np.asarray(chain.link_frames(np.zeros(n))).reshape(n + 1, 4, 4)
    E = np.empty((n + 1, 4, 4))
    E[0] = np.eye(4)
    E[1:] = frames[:n] @ np.linalg.inv(home[:n])
    return E


def _at(T_sb: _Array, frame: str) -> tuple[_Array, _Array]:
    if frame not in ("space", "body"):
        raise InvalidInputError(f"frame: expected 'space' or 'body', got {frame!r}")
    return T_sb[:3, :3], T_sb[:3, 3]


def twist_arrows(V: ArrayLike, T_sb: ArrayLike, frame: str = "space") -> tuple[_Array, _Array]:
    """The angular velocity and the velocity of {b}'s origin of the twist ``V = (omega, v)``
    (given in {s} or in {b}), both as vectors in {s} drawn from {b}'s origin.

    A space twist's v is the velocity of the point at {s}'s origin, so the origin p of {b} moves
    at ``v + omega x p``; a body twist's parts are rotated by R_sb (section 3.3.2).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.viewer.scene_math import twist_arrows
    >>> T = np.eye(4); T[:3, 3] = [1.0, 0, 0]
    >>> w, v = twist_arrows([0, 0, 1, 0, 0, 0], T)    # spinning about z_s
    >>> v                                               # {b}'s origin at (1, 0, 0) moves along y
    array([0., 1., 0.])
    """
    V = np.asarray(V, dtype=float).reshape(6)
    R, p = _at(np.asarray(T_sb, dtype=float), frame)
    if frame == "space":
        return V[:3].copy(), V[3:] + np.cross(V[:3], p)
    return R @ V[:3], R @ V[3:]


def wrench_arrows(F: ArrayLike, T_sb: ArrayLike, frame: str = "space") -> tuple[_Array, _Array]:
    """The moment about {b}'s origin and the force of the wrench ``F = (m, f)`` (given in {s} or
    in {b}), as vectors in {s}. A space wrench's moment is about {s}'s origin; about p it is
    ``m - p x f`` (section 3.4).

    Examples
    --------
    >>> import numpy as np
    >>> from mrkit.viewer.scene_math import wrench_arrows
    >>> T = np.eye(4); T[:3, 3] = [1.0, 0, 0]
    >>> m, f = wrench_arrows([0, 0, 1, 0, 1, 0], T)    # 1 N along y at (1, 0, 0): no moment there
    >>> m + 0.0
    array([0., 0., 0.])
    """
    F = np.asarray(F, dtype=float).reshape(6)
    R, p = _at(np.asarray(T_sb, dtype=float), frame)
    if frame == "space":
        return F[:3] - np.cross(p, F[3:]), F[3:].copy()
    return R @ F[:3], R @ F[3:]


def spread_labels(
    points: ArrayLike, height: float, width: float | None = None, up: ArrayLike = (0, 0, 1)
) -> _Array:
    """Label anchors moved so that no two labels' boxes overlap.

    A label is a box ``height`` tall along ``up`` and ``width`` (default ``3 height``) across
    (text is written horizontally, so labels side by side need less room than labels above each
    other). Greedy, in order: a label whose box meets one already placed is lifted along ``up``
    just above it, until it is clear. Labels that were clear are not moved.

    Examples
    --------
    >>> from mrkit.viewer.scene_math import spread_labels
    >>> spread_labels([[0, 0, 0], [0.05, 0, 0], [1, 0, 0]], 0.1)
    array([[0.  , 0.  , 0.  ],
           [0.05, 0.  , 0.1 ],
           [1.  , 0.  , 0.  ]])
    """
    P = np.array(points, dtype=float).reshape(-1, 3)
    u = np.asarray(up, dtype=float)
    u = u / np.linalg.norm(u)
    w = 3.0 * height if width is None else width
    tol = 1e-9 * height
    for i in range(1, len(P)):
        for _ in range(len(P)):
            along = (P[:i] - P[i]) @ u  # how far above label i each placed label is
            across = np.linalg.norm((P[:i] - P[i]) - along[:, None] * u, axis=1)
            hit = (np.abs(along) < height - tol) & (across < w - tol)
            if not hit.any():
                break
            P[i] += u * (along[hit].max() + height)  # just above the highest one it meets
    return P
