"""Drop-in functions of chapter 8 (dynamics of open chains).

Same names, argument order, defaults and return types as the reference ``modern_robotics``.
The reference recomputes everything from ``Mlist``, ``Glist`` and ``Slist`` on every call and
builds the mass matrix from n inverse-dynamics passes and inverts it; these read the lists once
per call in Rust and run RNEA, CRBA and ABA there (``ForwardDynamicsTrajectory`` reproduces the
reference's explicit Euler integration step for step). Like the reference, they compute with
any symmetric 6 x 6 ``Glist`` entry (random positive definite matrices, inertias breaking the
triangle inequality) without a warning; only non-finite entries, wrong shapes, asymmetric
matrices and negative masses raise ValueError naming ``Glist[i]``. Joint vectors
may also be (n, 1) columns, as in the reference.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .. import _args, _core
from ._layout import joint_vector

__all__ = [
    "InverseDynamics",
    "MassMatrix",
    "VelQuadraticForces",
    "GravityForces",
    "EndEffectorForces",
    "ForwardDynamics",
    "EulerStep",
    "InverseDynamicsTrajectory",
    "ForwardDynamicsTrajectory",
]

_F = NDArray[np.float64]


def InverseDynamics(
    thetalist: ArrayLike,
    dthetalist: ArrayLike,
    ddthetalist: ArrayLike,
    g: ArrayLike,
    Ftip: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
) -> _F:
    """Joint torques by recursive Newton-Euler: tau = M(theta) ddtheta + c + g(theta) + J^T Ftip.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Glist = [np.diag([0, 0, 0, 2.0, 2, 2])]  # a 2 kg point mass 1 m from a z joint
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> mr.InverseDynamics([0.0], [0.0], [1.0], [0, 0, 0], [0] * 6, Mlist, Glist, S)
    array([2.])
    """
    return _core.mr_inverse_dynamics(
        joint_vector(thetalist, Slist),
        joint_vector(dthetalist, Slist),
        joint_vector(ddthetalist, Slist),
        g,
        Ftip,
        Mlist,
        Glist,
        Slist,
    )


def MassMatrix(thetalist: ArrayLike, Mlist: Any, Glist: Any, Slist: ArrayLike) -> _F:
    """The mass matrix M(theta) (composite-rigid-body algorithm).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> mr.MassMatrix([0.3], Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], np.array([[0, 0, 1.0, 0, 0, 0]]).T)
    array([[2.]])
    """
    return _core.mr_mass_matrix(joint_vector(thetalist, Slist), Mlist, Glist, Slist)


def VelQuadraticForces(
    thetalist: ArrayLike, dthetalist: ArrayLike, Mlist: Any, Glist: Any, Slist: ArrayLike
) -> _F:
    """The Coriolis and centripetal torques c(theta, dtheta).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> mr.VelQuadraticForces([0.3], [2.0], Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], np.array([[0, 0, 1.0, 0, 0, 0]]).T)
    array([0.])
    """
    return _core.mr_inverse_dynamics(
        joint_vector(thetalist, Slist),
        joint_vector(dthetalist, Slist),
        None,
        None,
        None,
        Mlist,
        Glist,
        Slist,
    )


def GravityForces(
    thetalist: ArrayLike, g: ArrayLike, Mlist: Any, Glist: Any, Slist: ArrayLike
) -> _F:
    """The joint torques g(theta) that hold the robot against gravity.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> mr.GravityForces([0.0], [0, -9.8, 0], Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], S)
    array([19.6])
    """
    return _core.mr_inverse_dynamics(
        joint_vector(thetalist, Slist), None, None, g, None, Mlist, Glist, Slist
    )


def EndEffectorForces(
    thetalist: ArrayLike, Ftip: ArrayLike, Mlist: Any, Glist: Any, Slist: ArrayLike
) -> _F:
    """The joint torques J^T(theta) Ftip that create the tip wrench Ftip (in frame {n+1}).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> mr.EndEffectorForces([0.0], [0, 0, 0, 0, 1.0, 0], Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], S)
    array([1.])
    """
    return _core.mr_inverse_dynamics(
        joint_vector(thetalist, Slist), None, None, None, Ftip, Mlist, Glist, Slist
    )


def ForwardDynamics(
    thetalist: ArrayLike,
    dthetalist: ArrayLike,
    taulist: ArrayLike,
    g: ArrayLike,
    Ftip: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
) -> _F:
    """Joint accelerations by the articulated-body algorithm (no explicit inverse of M).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> mr.ForwardDynamics([0.0], [0.0], [4.0], [0, 0, 0], [0] * 6, Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], S)
    array([2.])
    """
    return _core.mr_forward_dynamics(
        joint_vector(thetalist, Slist),
        joint_vector(dthetalist, Slist),
        joint_vector(taulist, Slist),
        g,
        Ftip,
        Mlist,
        Glist,
        Slist,
    )


def EulerStep(
    thetalist: ArrayLike, dthetalist: ArrayLike, ddthetalist: ArrayLike, dt: float
) -> tuple[_F, _F]:
    """One explicit Euler step: (theta + dt dtheta, dtheta + dt ddtheta).

    The three vectors have one shape: (n,), or, as in the reference, all (n, 1) columns or all
    (1, n) rows (the results then have that shape too). ``dt`` must be finite.

    Examples
    --------
    >>> import mrkit.modern_robotics as mr
    >>> mr.EulerStep([0.1, 0.1, 0.1], [0.1, 0.2, 0.3], [2, 1.5, 1], 0.1)
    (array([0.11, 0.12, 0.13]), array([0.3 , 0.35, 0.4 ]))
    """
    h = _args.real("dt", dt)
    shape = getattr(thetalist, "shape", None)
    if shape is not None and len(shape) == 2 and 1 in shape:
        # Columns or rows, as the reference accepts them when all three agree.
        args = [np.asarray(a, dtype=float) for a in (thetalist, dthetalist, ddthetalist)]
        for a, name in zip(args[1:], ("dthetalist", "ddthetalist")):
            if a.shape != shape:
                raise ValueError(
                    f"{name}: expected the shape of thetalist {tuple(shape)}, got {a.shape}"
                )
        th, dth = _core.mr_euler_step(
            args[0].reshape(-1), args[1].reshape(-1), args[2].reshape(-1), h
        )
        return th.reshape(shape), dth.reshape(shape)
    return _core.mr_euler_step(thetalist, dthetalist, ddthetalist, h)


def InverseDynamicsTrajectory(
    thetamat: ArrayLike,
    dthetamat: ArrayLike,
    ddthetamat: ArrayLike,
    g: ArrayLike,
    Ftipmat: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
) -> _F:
    """Joint torques along a trajectory: rows of (N, n) arrays, Ftipmat (N, 6).

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> th = np.zeros((3, 1)); dd = np.array([[0.0], [1.0], [2.0]])
    >>> mr.InverseDynamicsTrajectory(th, th, dd, [0, 0, 0], np.zeros((3, 6)), Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], S)
    array([[0.],
           [2.],
           [4.]])
    """
    # The rows are checked here, under the user's names (the binding's are those of
    # InverseDynamics: thetalist, ..., Ftip).
    th = _args.array("thetamat", thetamat)
    if th.ndim != 2:
        raise ValueError(
            f"thetamat: expected (N, n) joint values, one row per time step, got {th.shape}"
        )
    S = np.shape(Slist) if isinstance(Slist, np.ndarray) else ()
    if len(S) == 2 and S[0] == 6 and th.shape[1] != S[1]:
        raise ValueError(
            f"thetamat: expected (N, {S[1]}) rows for the {S[1]} screw axes of "
            f"Slist, got {th.shape}"
        )
    rows = [th]
    for name, x, want in (
        ("dthetamat", dthetamat, th.shape),
        ("ddthetamat", ddthetamat, th.shape),
        ("Ftipmat", Ftipmat, (th.shape[0], 6)),
    ):
        a = _args.array(name, x)
        if a.shape != want:
            raise ValueError(f"{name}: expected {want}, one row per row of thetamat, got {a.shape}")
        rows.append(a)
    return _core.mr_inverse_dynamics(rows[0], rows[1], rows[2], g, rows[3], Mlist, Glist, Slist)


def ForwardDynamicsTrajectory(
    thetalist: ArrayLike,
    dthetalist: ArrayLike,
    taumat: ArrayLike,
    g: ArrayLike,
    Ftipmat: ArrayLike,
    Mlist: Any,
    Glist: Any,
    Slist: ArrayLike,
    dt: float,
    intRes: int,
) -> tuple[_F, _F]:
    """Simulate under the torque history ``taumat`` (N, n) with ``intRes`` explicit Euler steps
    per interval ``dt``, as the reference does (row 0 is the initial state; the last torque row
    is not used). Returns (thetamat, dthetamat), each (N, n). A diverging simulation raises
    RuntimeError naming the step.

    Examples
    --------
    >>> import numpy as np, mrkit.modern_robotics as mr
    >>> Mlist = [np.array([[1, 0, 0, 1.0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), np.eye(4)]
    >>> S = np.array([[0, 0, 1.0, 0, 0, 0]]).T
    >>> th, dth = mr.ForwardDynamicsTrajectory([0.0], [0.0], [[2.0], [2.0], [0.0]], [0, 0, 0],
    ...     np.zeros((3, 6)), Mlist, [np.diag([0, 0, 0, 2.0, 2, 2])], S, 0.1, 1)
    >>> th.ravel(), dth.ravel()
    (array([0.  , 0.  , 0.01]), array([0. , 0.1, 0.2]))
    """
    return _core.mr_forward_dynamics_trajectory(
        thetalist, dthetalist, taumat, g, Ftipmat, Mlist, Glist, Slist, _args.real("dt", dt), intRes
    )
