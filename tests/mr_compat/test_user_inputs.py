"""The drop-in takes poses and vectors as users write them (issue 13, part 4).

Existing Modern Robotics code passes poses typed with 3 decimals (as the book's youBot capstone
document prints them), position vectors as (3, 1) columns, joint vectors as (n, 1) columns, and
runs its own Newton-Raphson loops on ``MatrixLog6`` of rounded targets. The drop-in must give
the reference's answers on all of these; the reference ``modern_robotics`` 1.1.1 is the oracle.
"""

from __future__ import annotations

import itertools
import warnings

import modern_robotics as ref
import numpy as np
import pytest

import mrkit
import mrkit.modern_robotics as mr

RNG = np.random.default_rng(1313)

# The youBot capstone's FeedbackControl test case (Modern Robotics, "Mobile manipulation
# capstone", milestone 3), as the document prints it: 3 decimals.
X = np.array([[0.170, 0, 0.985, 0.387], [0, 1, 0, 0], [-0.985, 0, 0.170, 0.570], [0, 0, 0, 1]])
XD = np.array([[0, 0, 1, 0.5], [0, 1, 0, 0], [-1, 0, 0, 0.5], [0, 0, 0, 1.0]])
XD_NEXT = np.array([[0, 0, 1, 0.6], [0, 1, 0, 0], [-1, 0, 0, 0.3], [0, 0, 0, 1.0]])

# The UR5 of book example 4.5 (body screw axes).
W1, W2, L1, L2, H1, H2 = 0.109, 0.082, 0.425, 0.392, 0.089, 0.095
UR5_M = np.array([[-1, 0, 0, L1 + L2], [0, 0, 1, W1 + W2], [0, 1, 0, H1 - H2], [0, 0, 0, 1]])
UR5_B = np.array(
    [
        [0, 1, 0, W1 + W2, 0, L1 + L2],
        [0, 0, 1, H2, -L1 - L2, 0],
        [0, 0, 1, H2, -L2, 0],
        [0, 0, 1, H2, 0, 0],
        [0, -1, 0, -W2, 0, 0],
        [0, 0, 1, 0, 0, 0],
    ]
).T
UR5_S = np.asarray(ref.Adjoint(UR5_M)) @ UR5_B

# The 3-joint chain of the reference's IKinBody/IKinSpace docstrings (book example 4.?).
RRP_M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1.0]])
RRP_B = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
RRP_S = np.array([[0, 0, 1, 4, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, -1, -6, 0, -0.1]]).T


def quiet(f, *args):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        with np.errstate(all="ignore"):
            return f(*args)


def close(a, b, tol=1e-12):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    np.testing.assert_allclose(a, b, rtol=0, atol=tol * max(1.0, float(np.abs(b).max())))


def rounded_rotation(decimals, cos_min=-0.999, rng=RNG):
    """A random rotation typed with `decimals` decimals whose (tr R - 1)/2 is in [cos_min, 1)."""
    while True:
        w = rng.normal(size=3)
        w *= rng.uniform(0.0, np.pi) / np.linalg.norm(w)
        r = np.round(np.asarray(ref.MatrixExp3(ref.VecToso3(w))), decimals)
        c = (np.trace(r) - 1) / 2
        if cos_min <= c < 1 and np.linalg.det(r) > 0:
            return r


# ---- poses typed with 3 decimals --------------------------------------------------------------


def test_capstone_feedforward_terms_match_the_reference():
    def feedforward(m):
        vd = m.se3ToVec(m.MatrixLog6(m.TransInv(XD) @ XD_NEXT)) / 0.01
        x_err = m.se3ToVec(m.MatrixLog6(m.TransInv(X) @ XD))
        ad_vd = m.Adjoint(m.TransInv(X) @ XD) @ vd
        return vd, ad_vd, x_err

    got, want = feedforward(mr), feedforward(ref)
    for a, b in zip(got, want):
        close(a, b)
    # Vd: 0.1 m along x and -0.2 m along z of {e} in 0.01 s, no rotation.
    close(got[0], [0, 0, 0, 20, 0, 10], 1e-12)


@pytest.mark.parametrize("name", ["TransInv", "MatrixLog6", "Adjoint", "TransToRp"])
def test_three_decimal_transform_gives_the_reference_answer(name):
    _same(getattr(mr, name)(X), getattr(ref, name)(X))


def test_three_decimal_rotation_gives_the_reference_answer():
    r = X[:3, :3]
    assert not ref.TestIfSO3(r)  # beyond the reference's own 1e-3 membership test
    for name in ["RotInv", "MatrixLog3"]:
        close(getattr(mr, name)(r), getattr(ref, name)(r))
    close(mr.RpToTrans(r, [1, 2, 3]), ref.RpToTrans(r, [1, 2, 3]))


def test_three_decimal_poses_in_kinematics_and_trajectories():
    m3 = np.round(UR5_M + 0.0, 3)
    th = np.array([0.1, -0.4, 0.3, 0.2, -0.5, 0.6])
    close(mr.FKinBody(m3, UR5_B, th), ref.FKinBody(m3, UR5_B, th))
    # The trajectories take the reference's log of Xstart^-1 Xend (the exact log differs by
    # up to 3e-5 on these not-quite-rotations).
    poses = [X, XD] + [
        np.asarray(ref.RpToTrans(rounded_rotation(3, cos_min=-1.0), [1, 2, 3])) for _ in range(100)
    ]
    for f in ("ScrewTrajectory", "CartesianTrajectory"):
        for a_pose, b_pose in itertools.pairwise(poses):
            got = getattr(mr, f)(a_pose, b_pose, 2.0, 5, 5)
            if np.trace(a_pose[:3, :3].T @ b_pose[:3, :3]) < 1 + 2 * -0.999:
                continue  # within 0.045 rad of a half turn apart: the reference's log is off
            want = quiet(getattr(ref, f), a_pose, b_pose, 2.0, 5, 5)
            for a, b in zip(got, want):
                close(a, b, 1e-9)


def test_clearly_not_a_pose_is_refused_with_a_clear_message():
    with pytest.raises(ValueError, match=r"^R: not a rotation: determinant -1 \(a reflection"):
        mr.RotInv(np.diag([1.0, 1, -1]))
    with pytest.raises(
        ValueError,
        match=r"^T: rotation block: not a rotation: determinant 0 "
        r"\(the matrix is singular",
    ):
        mr.TransInv(np.diag([1.0, 0, 1, 1]))
    with pytest.raises(
        ValueError, match=r"^R: not a rotation: DistanceToSO3 = 0\.070 exceeds 0\.05"
    ):
        mr.MatrixLog3(1.02 * np.eye(3))
    bad_last_row = X.copy()
    bad_last_row[3] = [0, 0, 0.1, 1]
    with pytest.raises(ValueError, match=r"^T: not a rigid transform: DistanceToSE3"):
        mr.MatrixLog6(bad_last_row)
    with pytest.raises(ValueError, match="^R: contains NaN"):
        mr.RotInv(np.full((3, 3), np.nan))
    for m in (np.diag([1.0, 1, -1]), np.zeros((3, 3))):
        with pytest.raises(ValueError) as e:
            mr.RotInv(m)
        assert "distance inf" not in str(e.value) and "ValueError" not in str(e.value)


def test_two_decimal_rotations_are_accepted_without_warnings():
    # pytest runs with warnings as errors: a warning here would fail users' suites too.
    for _ in range(200):
        r = rounded_rotation(2, cos_min=-1.0)
        mr.RotInv(r)
        mr.TransInv(ref.RpToTrans(r, [0.1, 0.2, 0.3]))


def test_the_strict_api_still_refuses_three_decimal_rotations():
    with pytest.raises(ValueError, match=r"R: not an element of SO\(3\)"):
        mrkit.so3.log(X[:3, :3])
    with pytest.raises(ValueError, match=r"^R: not a rotation: determinant -1"):
        mrkit.so3.log(np.diag([1.0, 1, -1]))
    with pytest.raises(ValueError, match=r"^T: rotation block: not a rotation: determinant -1"):
        mrkit.se3.log(np.diag([1.0, 1, -1, 1]))


# ---- vectors as columns -----------------------------------------------------------------------


def _dyn_model():
    Mlist = [np.eye(4) for _ in range(4)]
    for i, m in enumerate(Mlist[1:]):
        m[:3, 3] = [0.3, 0.1 * i, 0.2]
    Glist = [np.diag([0.02, 0.03, 0.04, 1.5, 1.5, 1.5]) * (i + 1) for i in range(3)]
    Slist = np.array([[0, 0, 1, 0, 0, 0], [0, 1, 0, -0.2, 0, 0.3], [1, 0, 0, 0, 0.2, -0.1]]).T
    return Mlist, Glist, Slist.astype(float)


ML, GL, SL = _dyn_model()
T3, D3, DD3 = np.array([0.1, -0.3, 0.5]), np.array([0.2, 0.1, -0.4]), np.array([1.0, -2.0, 0.5])
G, F = np.array([0, 0, -9.81]), np.array([0.1, 0.2, -0.3, 1.0, -1.0, 0.5])
TH = np.array([np.pi / 2, 3, np.pi])

# (function, arguments, indices of the vector arguments the reference accepts as (n, 1) columns)
COLUMN_CASES = [
    ("RpToTrans", (X[:3, :3], np.array([1.0, 2, 3])), [1]),
    ("FKinBody", (RRP_M, RRP_B, TH), [2]),
    ("FKinSpace", (RRP_M, RRP_S, TH), [2]),
    ("JacobianBody", (RRP_B, TH), [1]),
    ("JacobianSpace", (RRP_S, TH), [1]),
    ("InverseDynamics", (T3, D3, DD3, G, F, ML, GL, SL), [0, 1, 2]),
    ("MassMatrix", (T3, ML, GL, SL), [0]),
    ("VelQuadraticForces", (T3, D3, ML, GL, SL), [0, 1]),
    ("GravityForces", (T3, G, ML, GL, SL), [0]),
    ("EndEffectorForces", (T3, F, ML, GL, SL), [0]),
    ("ForwardDynamics", (T3, D3, DD3, G, F, ML, GL, SL), [0, 1]),
    ("ComputedTorque", (T3, D3, D3, G, ML, GL, SL, T3, D3, DD3, 1.3, 1.2, 1.1), [9]),
    ("AxisAng3", (np.array([1.0, 2, 3]),), [0]),
    ("AxisAng6", (np.array([1.0, 0, 0, 1, 2, 3]),), [0]),
    ("Normalize", (np.array([1.0, 2, 3]),), [0]),
]


def _same(a, b):
    if isinstance(b, tuple):
        assert isinstance(a, tuple) and len(a) == len(b)
        for x, y in zip(a, b):
            _same(x, y)
        return
    close(a, b, 1e-9)


@pytest.mark.parametrize("name,args,idx", COLUMN_CASES, ids=[c[0] for c in COLUMN_CASES])
@pytest.mark.parametrize("layout", ["column", "np.matrix column", "nested list", "all columns"])
def test_column_vectors_where_the_reference_takes_them(name, args, idx, layout):
    def col(v):
        if layout == "np.matrix column":
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", PendingDeprecationWarning)
                return np.matrix(v).T
        if layout == "nested list":
            return [[float(x)] for x in v]
        return v.reshape(-1, 1)

    which = idx if layout == "all columns" else idx[:1]
    for i in which if layout != "all columns" else [None]:
        call = list(args)
        for j in which if i is None else [i]:
            call[j] = col(args[j])
        try:
            want = quiet(getattr(ref, name), *call)
        except Exception:
            continue
        _same(
            getattr(mr, name)(*call), tuple(want) if isinstance(want, tuple) else np.asarray(want)
        )
        if name in {"FKinBody", "FKinSpace", "JacobianBody", "JacobianSpace"}:
            break


def test_column_and_row_layouts_of_euler_step_and_joint_trajectory():
    for shape in [(3, 1), (1, 3)]:
        args = [v.reshape(shape) for v in (T3, D3, DD3)]
        _same(mr.EulerStep(*args, 0.1), ref.EulerStep(*args, 0.1))
    close(
        mr.JointTrajectory(T3, D3.reshape(1, 3), 2.0, 4, 3),
        ref.JointTrajectory(T3, D3.reshape(1, 3), 2.0, 4, 3),
    )
    with pytest.raises(ValueError, match=r"dthetalist: expected the shape of thetalist \(3, 1\)"):
        mr.EulerStep(T3.reshape(3, 1), D3, DD3, 0.1)


def test_ik_takes_a_column_initial_guess():
    T = ref.FKinBody(RRP_M, RRP_B, TH)
    th, ok = mr.IKinBody(RRP_B, RRP_M, T, (TH + 0.1).reshape(3, 1), 1e-6, 1e-6)
    want, ok_ref = ref.IKinBody(RRP_B, RRP_M, T, TH + 0.1, 1e-6, 1e-6)
    assert ok and ok_ref
    close(th, want, 1e-9)


def test_wrong_vector_shapes_still_name_the_argument():
    with pytest.raises(
        ValueError, match=r"^p: expected a 3-vector \(3,\) or a \(3, 1\) column, got \(1, 3\)"
    ):
        mr.RpToTrans(np.eye(3), [[1, 2, 3]])
    with pytest.raises(ValueError, match="^thetalist: expected"):
        mr.FKinBody(RRP_M, RRP_B, np.zeros((4, 1)))


# ---- matrix logarithms of rounded rotations ---------------------------------------------------


@pytest.mark.parametrize("decimals", [2, 3, 4])
def test_matrix_logs_of_rounded_rotations_are_the_reference_formula(decimals):
    rng = np.random.default_rng(decimals)
    worst_exact = 0.0
    for _ in range(300):
        r = rounded_rotation(decimals, rng=rng)
        got = mr.MatrixLog3(r)
        close(got, quiet(ref.MatrixLog3, r), 1e-14)
        t = np.asarray(ref.RpToTrans(r, rng.normal(size=3)))
        close(mr.MatrixLog6(t), quiet(ref.MatrixLog6, t), 1e-13)
        w = np.asarray(ref.so3ToVec(got))
        exact = mrkit.so3.log(mrkit.so3.project(r))
        worst_exact = max(worst_exact, float(np.abs(w - exact).max()))
    # The reference's formula on a rounded matrix is not the exact log of the nearest rotation:
    # this is the difference that made IK loops diverge from the reference.
    assert worst_exact > {2: 1e-3, 3: 1e-4, 4: 1e-5}[decimals]


def test_matrix_logs_stay_exact_at_the_hard_points():
    for axis in np.eye(3):
        for theta in (np.pi, np.pi - 1e-7, np.pi - 1e-3):
            r = mrkit.so3.exp(axis * theta)
            close(ref.so3ToVec(mr.MatrixLog3(r)), axis * theta, 1e-9)
    # The reference's formula loses digits next to a half turn ...
    r = mrkit.so3.exp(np.array([0.0, 0.6, 0.8]) * (np.pi - 1e-7))
    assert np.abs(quiet(ref.MatrixLog3, r) - mr.MatrixLog3(r)).max() > 1e-3
    # ... and drops rotations whose trace rounds to 3.
    w = np.array([1e-9, -2e-9, 0.5e-9])
    r = mrkit.so3.exp(w)
    assert not np.any(ref.MatrixLog3(r))
    close(ref.so3ToVec(mr.MatrixLog3(r)), w, 1e-18)
    # A 0.02 rad turn typed with 2 decimals has trace 3: not a rotation, the reference's zero.
    r2 = np.array([[1, -0.02, 0], [0.02, 1, 0], [0, 0, 1.0]])
    close(mr.MatrixLog3(r2), ref.MatrixLog3(r2))


# ---- Newton-Raphson on rounded targets --------------------------------------------------------


def ik_body_iterates(m, Blist, M, T, th0, eomg, ev):
    """A course-style IKinBody loop (what students write), counting its iterations."""
    th = np.array(th0, dtype=float)
    Vb = m.se3ToVec(m.MatrixLog6(m.TransInv(m.FKinBody(M, Blist, th)) @ T))
    i = 0
    while (np.linalg.norm(Vb[:3]) > eomg or np.linalg.norm(Vb[3:]) > ev) and i < 20:
        th = th + np.linalg.pinv(m.JacobianBody(Blist, th)) @ Vb
        i += 1
        Vb = m.se3ToVec(m.MatrixLog6(m.TransInv(m.FKinBody(M, Blist, th)) @ T))
    return th, i


@pytest.mark.parametrize("decimals", [3, 4])
def test_course_ik_loop_and_ikin_match_the_reference_on_rounded_targets(decimals):
    """The book's 3-joint example and random UR5 targets (example 4.5), rounded to 3 or 4
    decimals. Where the reference's Newton iteration converges (in fewer than 12 iterations),
    the iteration counts and results are the reference's. A start from which the iteration
    wanders for 12 or more steps is chaotic (rounding-level differences in FK grow without
    bound), so such cases are not compared."""
    rng = np.random.default_rng(100 + decimals)
    compared = 0
    cases = [(RRP_B, RRP_S, RRP_M, TH)] + [
        (UR5_B, UR5_S, UR5_M, rng.uniform(-np.pi, np.pi, 6)) for _ in range(60)
    ]
    for B, S, M, thd in cases:
        T = np.round(np.asarray(ref.FKinBody(M, B, thd)), decimals)
        th0 = thd + rng.normal(scale=0.2, size=thd.size)
        want = quiet(ik_body_iterates, ref, B, M, T, th0, 1e-3, 1e-4)
        if want[1] >= 12:
            continue
        compared += 1
        got = ik_body_iterates(mr, B, M, T, th0, 1e-3, 1e-4)
        assert got[1] == want[1]
        close(got[0], want[0], 1e-9)
        for f, screws in (("IKinBody", B), ("IKinSpace", S)):
            th_ref, ok_ref = quiet(getattr(ref, f), screws, M, T, th0, 1e-3, 1e-4)
            th, ok = getattr(mr, f)(screws, M, T, th0, 1e-3, 1e-4)
            assert ok == ok_ref
            close(th, th_ref, 1e-6)  # (IKinSpace may wander further: rounding grows)
    assert compared > len(cases) // 2


def test_ik_rejects_negative_tolerances_and_euler_step_a_nan_dt():
    T = ref.FKinBody(RRP_M, RRP_B, TH)
    with pytest.raises(ValueError, match=r"^eomg: expected a tolerance >= 0, got -0\.01"):
        mr.IKinBody(RRP_B, RRP_M, T, TH, -0.01, 0.001)
    with pytest.raises(ValueError, match=r"^ev: expected a tolerance >= 0"):
        mr.IKinSpace(RRP_S, RRP_M, T, TH, 0.01, -1)
    for dt in (np.nan, np.inf):
        with pytest.raises(ValueError, match="^dt: expected a finite"):
            mr.EulerStep(T3, D3, DD3, dt)


# ------------------------------------------------------------ fuzz findings (issue 14)


def _ur5_lists():
    d = mrkit.robots.description("ur5")
    return d.Mlist, d.Glist, d.Slist


@pytest.mark.parametrize(
    "name, call",
    [
        ("eomg", lambda x: mr.IKinSpace(np.eye(6)[:, :1], np.eye(4), np.eye(4), [0.0], x, 1e-3)),
        ("ev", lambda x: mr.IKinBody(np.eye(6)[:, :1], np.eye(4), np.eye(4), [0.0], 1e-3, x)),
        ("dt", lambda x: mr.EulerStep([0.1], [0.2], [0.3], x)),
        ("Tf", lambda x: mr.JointTrajectory([0.0], [1.0], x, 3, 3)),
        ("Tf", lambda x: mr.ScrewTrajectory(np.eye(4), np.eye(4), x, 3, 5)),
        ("Tf", lambda x: mr.QuinticTimeScaling(x, 0.5)),
    ],
)
@pytest.mark.parametrize("bad", [None, "abc", {"a": 1}, 1 + 1j, np.ones(2), 10**400])
def test_real_parameters_name_the_argument(name, call, bad):
    with pytest.raises((TypeError, ValueError), match=f"^{name}: expected a"):
        call(bad)


def test_dropin_scalings_name_tf_and_n():
    with pytest.raises(TypeError, match="^Tf: expected a real number"):
        mr.CubicTimeScaling("x", 0.5)
    with pytest.raises(ValueError, match="^Tf: a duration must be positive"):
        mr.CartesianTrajectory(np.eye(4), np.eye(4), -1.0, 3, 3)
    with pytest.raises(ValueError, match="^N: expected an integer number of points"):
        mr.JointTrajectory([0.0], [1.0], 2.0, "a", 3)
    with pytest.raises(ValueError, match="^method: expected 3 .cubic. or 5"):
        mr.JointTrajectory([0.0], [1.0], 2.0, 3, np.array([3, 3]))
    # a huge N is refused before anything is allocated
    for N in (2**62, 10**9):
        with pytest.raises(
            MemoryError, match=f"^N: {N} samples of 6 joint values exceed the limit"
        ):
            mr.JointTrajectory(np.zeros(6), np.ones(6), 2.0, N, 3)


def test_dropin_dynamics_overflow_is_a_runtime_error_not_nan():
    Ml, Gl, Sl = _ur5_lists()
    th = np.full(6, 0.1)
    assert np.isfinite(ref.InverseDynamics(th, th, th, [0, 0, -9.8], np.zeros(6), Ml, Gl, Sl)).all()
    with warnings.catch_warnings():  # the reference overflows to inf/NaN with a warning
        warnings.simplefilter("ignore")
        big = ref.MassMatrix(th, np.full_like(Ml, 1e140), Gl, Sl)
    assert not np.isfinite(big).all()
    with pytest.raises(RuntimeError, match="^dynamics: the result overflows float64"):
        mr.MassMatrix(th, np.full_like(Ml, 1e140), Gl, Sl)
    with pytest.raises(RuntimeError, match="^dynamics: the result overflows float64"):
        mr.InverseDynamics(th, th, th, [0, 0, -9.8], np.zeros(6), Ml, Gl, np.full_like(Sl, 1e140))
    with pytest.raises(RuntimeError, match="^dynamics: the result overflows float64"):
        mr.VelQuadraticForces(th, np.full(6, 1e308), Ml, Gl, Sl)


def test_dropin_forward_dynamics_singular_or_overflowing_mass_matrix_names_the_lists():
    Ml, Gl, Sl = _ur5_lists()
    th = np.full(6, 0.1)
    with pytest.raises(np.linalg.LinAlgError, match="singular .*see Glist, Mlist and Slist"):
        mr.ForwardDynamics(th, th, th, [0, 0, -9.8], np.zeros(6), Ml, np.zeros_like(Gl), Sl)
    with pytest.raises(np.linalg.LinAlgError, match=r"not finite .*\(Mlist, Glist, Slist\)"):
        mr.ForwardDynamics(th, th, th, [0, 0, -9.8], np.zeros(6), np.full_like(Ml, 1e308), Gl, Sl)
    with pytest.raises(ValueError, match="^Mlist: expected 6 link frames .* screw axes of Slist"):
        mr.MassMatrix(th[:5], Ml, Gl[:5], Sl[:, :5])


def test_inverse_dynamics_trajectory_names_the_users_matrices():
    Ml, Gl, Sl = _ur5_lists()
    z = np.zeros((4, 6))
    call = lambda **kw: mr.InverseDynamicsTrajectory(
        kw.get("th", z),
        kw.get("dth", z),
        kw.get("ddth", z),
        [0, 0, -9.8],
        kw.get("F", z),
        Ml,
        Gl,
        Sl,
    )
    np.testing.assert_allclose(
        call(),
        ref.InverseDynamicsTrajectory(z, z, z, [0, 0, -9.8], z, Ml, Gl, Sl),
        rtol=1e-12,
        atol=1e-12,
    )
    with pytest.raises(TypeError, match="^thetamat: "):
        call(th="abc")
    with pytest.raises(ValueError, match=r"^thetamat: expected \(N, 6\) rows for the 6 screw axes"):
        call(th=np.zeros((4, 5)))
    with pytest.raises(
        ValueError, match=r"^dthetamat: expected \(4, 6\), one row per row of thetamat"
    ):
        call(dth=np.zeros((3, 6)))
    with pytest.raises(ValueError, match="^ddthetamat: contains NaN"):
        call(ddth=np.full((4, 6), np.nan))
    with pytest.raises(ValueError, match=r"^Ftipmat: expected \(4, 6\)"):
        call(F=np.zeros(6))


def test_near_zero_names_z():
    with pytest.raises(TypeError, match="^z: expected a number"):
        mr.NearZero("abc")
    assert mr.NearZero(1e-7) and not mr.NearZero(-1.0)
    np.testing.assert_array_equal(mr.NearZero(np.array([1e-7, 1.0])), [True, False])
