"""Hostile inputs to the code paths added in the performance work: the strided fixed-shape reader
of the chapter-3 drop-ins (``convert::fixed``), the capsule-backed pose lists of the chapter-9
drop-ins, the shared batch plumbing of the dynamics and kinematics methods (``batch.rs``), the
base-frame CRBA and the Rust task-space controllers.

Every check compares against an independent computation (a plain C-contiguous copy, the reference
``modern_robotics``, the Python callback path) or asserts the exact failure mode. The checks that
could crash the interpreter or never end (allocation aborts, panics, endless loops) run in a
subprocess with a memory cap and a timeout, so that a regression fails the test instead of taking
pytest down.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
import threading

import modern_robotics as ref
import numpy as np
import pytest
from numpy.lib.stride_tricks import as_strided

import mrkit
import mrkit.modern_robotics as mr
from _control_oracle import numpy_twin
from mrkit import se3, so3
from mrkit.control import (
    ForceControl,
    Impedance,
    Reference,
    TaskComputedTorque,
    TaskVelocityPI,
    simulate,
)

R0 = so3.exp([0.3, -0.5, 0.9])
T0 = se3.from_rp(R0, [0.4, -1.2, 2.5])
V6 = np.array([0.3, -0.5, 0.9, 1.5, -2.0, 0.25])


def run_isolated(code: str, timeout: float = 120.0) -> str:
    """Run `code` in a fresh interpreter limited to 4 GiB of address space; return its stdout.
    A crash (abort, segfault), a Rust panic or a hang fails the calling test."""
    prog = "import resource\nresource.setrlimit(resource.RLIMIT_AS, (4 << 30, 4 << 30))\n"
    prog += textwrap.dedent(code)
    p = subprocess.run(
        [sys.executable, "-c", prog],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={"RUST_BACKTRACE": "0", "OPENBLAS_NUM_THREADS": "1", "PATH": "/usr/bin:/bin"},
    )
    assert p.returncode == 0, (
        f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr[-3000:]}"
    )
    assert "PanicException" not in p.stdout + p.stderr
    return p.stdout


def zero_joint_chain() -> mrkit.OpenChain:
    return mrkit.OpenChain.from_mr(
        np.eye(4), np.zeros((6, 0)), np.eye(4)[None], np.zeros((0, 6, 6))
    )


# ------------------------------------------------------------------ the strided fixed reader


def unaligned(a: np.ndarray) -> np.ndarray:
    """The same values in a float64 view that starts one byte into a buffer (not aligned)."""
    raw = np.zeros(a.nbytes + 1, np.uint8)
    raw[1:] = np.frombuffer(np.ascontiguousarray(a, dtype=float).tobytes(), np.uint8)
    v = np.frombuffer(raw.data, dtype=np.float64, count=a.size, offset=1).reshape(a.shape)
    assert not v.flags.aligned
    return v


class Sub(np.ndarray):
    pass


def variants(a: np.ndarray):
    """Layouts and dtypes of the same values (`a` float64, exactly representable as float32)."""
    ro = a.copy()
    ro.flags.writeable = False
    big = np.zeros(a.shape + (3,))
    big[..., 1] = a
    rev = np.ascontiguousarray(a[(slice(None, None, -1),) * a.ndim])[
        (slice(None, None, -1),) * a.ndim
    ]
    assert all(s < 0 for s in rev.strides)

    def freed_base():
        tmp = np.zeros((2,) + a.shape)
        tmp[1] = a
        return tmp[1][(slice(None),) * a.ndim]

    yield "fortran", np.asfortranarray(a)
    yield "negative strides", rev
    yield "strided view", big[..., 1]
    yield "big-endian", a.astype(">f8")
    yield "big-endian strided", np.asfortranarray(a).astype(">f8")[(slice(None),) * a.ndim]
    yield "unaligned", unaligned(a)
    yield "read-only", ro
    yield "subclass", a.view(Sub)
    yield "base freed", freed_base()
    yield "float32", a.astype(np.float32)
    yield "object", a.astype(object)
    yield "list", a.tolist()


@pytest.mark.parametrize(
    "f, arg",
    [
        (mr.VecToso3, np.array([1.0, -2.0, 0.5])),
        (mr.RotInv, R0),
        (mr.TransInv, T0),
        (mr.VecTose3, V6),
        (mr.Adjoint, T0),
        (mr.ad, V6),
        (mr.ProjectToSO3, R0 + 0.01),
        (mr.MatrixLog6, T0),
    ],
)
def test_fixed_reader_layouts_agree_with_a_contiguous_copy(f, arg):
    arg = np.asarray(arg, dtype=np.float32).astype(float) if f is mr.VecToso3 else arg
    want = f(np.ascontiguousarray(arg, dtype=float))
    for label, v in variants(np.ascontiguousarray(arg)):
        if label == "float32" and f is not mr.VecToso3:
            continue  # not exactly representable
        got = f(v)
        assert got.dtype == np.float64 and got.flags.c_contiguous, label
        np.testing.assert_array_equal(got, want, err_msg=label)


def test_fixed_reader_overlapping_and_broadcast_strides():
    base = np.array([1.0, 2.0, 3.0, 4.0])
    # as_strided with overlapping rows: [[1, 2, 3], [2, 3, 4], [3, 4, 5?]] stays inside base
    m = as_strided(base, shape=(2, 2), strides=(8, 8))
    np.testing.assert_array_equal(
        mr.ProjectToSO3(np.pad(m, ((0, 1), (0, 1))) + np.diag([0, 0, 1])),
        mr.ProjectToSO3(np.ascontiguousarray(np.pad(m, ((0, 1), (0, 1))) + np.diag([0, 0, 1]))),
    )
    rows = as_strided(base, shape=(3, 3), strides=(8, 8))[::-1]  # overlapping, negative
    np.testing.assert_array_equal(mr.ProjectToSO3(rows), mr.ProjectToSO3(rows.copy()))
    zero = np.broadcast_to(np.array([0.5, -1.0, 2.0]), (3, 3))  # stride 0 on axis 0
    np.testing.assert_array_equal(mr.ProjectToSO3(zero), mr.ProjectToSO3(zero.copy()))
    np.testing.assert_array_equal(
        mr.VecToso3(as_strided(base, (3,), (0,))), mr.VecToso3([1.0, 1.0, 1.0])
    )


@pytest.mark.parametrize(
    "bad, exc, match",
    [
        (np.array(1.0), ValueError, r"omg: expected a 3-vector \(3,\), got a scalar"),
        (np.zeros(0), ValueError, r"got \(0,\)"),
        (np.zeros((0, 3)), ValueError, r"got \(0, 3\)"),
        (np.zeros((1, 3)), ValueError, r"got \(1, 3\)"),
        (np.ones(3, dtype=complex), TypeError, "omg"),
        (np.array([1.0, np.nan, 0.0]).astype(">f8"), ValueError, "omg: contains NaN"),
        (unaligned(np.array([1.0, np.inf, 0.0])), ValueError, "omg: contains NaN"),
        (np.array([1.0, 2.0, 3.0])[::-1].astype(np.float16)[None][:, ::1], ValueError, r"\(1, 3\)"),
    ],
)
def test_fixed_reader_bad_input_is_a_clear_error(bad, exc, match):
    with pytest.raises(exc, match=match):
        mr.VecToso3(bad)


def test_fixed_reader_bool_and_int_are_converted():
    np.testing.assert_array_equal(
        mr.VecToso3(np.array([True, False, True])), mr.VecToso3([1.0, 0.0, 1.0])
    )
    np.testing.assert_array_equal(
        mr.VecToso3(np.array([1, -2, 3], dtype=">i2")), mr.VecToso3([1.0, -2.0, 3.0])
    )


# ------------------------------------------------------------------ capsule-backed pose lists

X1 = se3.from_rp(so3.exp([0.0, 0.0, 1.2]), [1.0, 2.0, 3.0])


@pytest.mark.parametrize("traj", [mr.ScrewTrajectory, mr.CartesianTrajectory])
def test_pose_lists_are_independent_writeable_views_that_outlive_the_pool(traj):
    want = (
        ref.ScrewTrajectory(np.eye(4), X1, 2.0, 7, 5)
        if traj is mr.ScrewTrajectory
        else ref.CartesianTrajectory(np.eye(4), X1, 2.0, 7, 5)
    )
    poses = traj(np.eye(4), X1, 2.0, 7, 5)
    assert isinstance(poses, list) and len(poses) == 7
    for p, w in zip(poses, want):
        assert p.shape == (4, 4) and p.dtype == np.float64 and p.flags.c_contiguous
        assert p.flags.writeable and p.flags.aligned
        np.testing.assert_allclose(p, w, atol=1e-12)
    # each view has its own 16 numbers: writing one leaves the others as they were
    for i in range(7):
        for j in range(7):
            assert (i == j) == np.shares_memory(poses[i], poses[j])
    snapshot = [p.copy() for p in poses]
    poses[3][...] = -7.0
    for i, p in enumerate(poses):
        if i != 3:
            np.testing.assert_array_equal(p, snapshot[i])
    # keep one pose (and a view of it), drop the list, and make the pool recycle buffers of
    # the same size many times: the kept pose must not change (its buffer is not handed out)
    kept, part = poses[5], poses[5][1:3, ::-1]
    del poses
    for _ in range(50):
        for q in traj(np.eye(4), X1, 2.0, 7, 5):
            q[...] = np.nan
    np.testing.assert_array_equal(kept, snapshot[5])
    np.testing.assert_array_equal(part, snapshot[5][1:3, ::-1])


def test_pose_lists_from_threads_never_share_a_buffer():
    errors = []

    def work(k):
        try:
            for _ in range(300):
                a = mr.CartesianTrajectory(np.eye(4), X1, 1.0, 6 + k % 2, 3)
                b = [p.copy() for p in a]
                for p in a:
                    p[...] = np.nan  # scribble on our views before they go back to the pool
                c = mr.CartesianTrajectory(np.eye(4), X1, 1.0, 6 + k % 2, 3)
                del a
                for p, q in zip(c, b):
                    np.testing.assert_array_equal(p, q)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    ts = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    assert not errors, errors[0]


def test_pose_list_refuses_impossible_sizes_cleanly():
    for n in (2**62, 2**40):
        with pytest.raises(MemoryError):
            mr.ScrewTrajectory(np.eye(4), X1, 1.0, n, 3)


# ------------------------------------------------------------------ batch plumbing


@pytest.fixture(scope="module")
def ur5():
    return mrkit.robots.ur5()


def test_empty_batches_have_the_batch_shape(ur5):
    z = np.zeros(6)
    e = np.zeros((0, 6))
    assert ur5.mass_matrix(e).shape == (0, 6, 6)
    assert ur5.rnea(e, z, z).shape == (0, 6)
    assert ur5.rnea(np.zeros((2, 0, 6)), z, z, f_tip=np.zeros(6)).shape == (2, 0, 6)
    assert ur5.forward_dynamics(e, e, e).shape == (0, 6)
    assert ur5.kinetic_energy(e, z).shape == (0,)
    assert ur5.fk(e).shape == (0, 4, 4)
    assert ur5.jacobian_space(np.zeros((3, 0, 6))).shape == (3, 0, 6, 6)
    assert ur5.task_mass_matrix(e).shape == (0, 6, 6)


def test_shared_and_batched_arguments(ur5):
    rng = np.random.default_rng(1)
    th = rng.normal(size=(4, 6))
    d = rng.normal(size=6)
    dd = rng.normal(size=(4, 6))
    ft = rng.normal(size=(4, 6))
    got = ur5.rnea(th, d, dd, f_tip=ft)
    for k in range(4):
        np.testing.assert_allclose(got[k], ur5.rnea(th[k], d, dd[k], f_tip=ft[k]), atol=1e-12)
    with pytest.raises(ValueError, match=r"batch shapes differ: \(4,\) and \(3,\)"):
        ur5.rnea(th, d, dd[:3])
    with pytest.raises(ValueError, match=r"batch shapes differ"):
        ur5.rnea(th, d, dd, f_tip=ft[:1])
    with pytest.raises(ValueError, match=r"theta: expected \(\.\.\., 6\) joint values"):
        ur5.mass_matrix(np.zeros((4, 7)))
    with pytest.raises(ValueError, match="dtheta: contains NaN"):
        ur5.rnea(th, np.full(6, np.nan), dd)


def test_huge_views_raise_memory_error_not_abort_or_panic():
    # A broadcast view of a few bytes that stands for terabytes: copying it (it is not
    # contiguous) or allocating the result must raise MemoryError; before, Rust aborted the
    # process on the failed allocation, or rust-numpy's zeros() panicked on NumPy's NULL.
    out = run_isolated("""
        import numpy as np, mrkit, mrkit.modern_robotics as mr
        from mrkit import se3
        c = mrkit.robots.ur5()
        z0 = mrkit.OpenChain.from_mr(np.eye(4), np.zeros((6, 0)), np.eye(4)[None],
                                     np.zeros((0, 6, 6)))
        big = np.broadcast_to(np.zeros(6), (10**11, 6))
        cases = {
            "mass_matrix": lambda: c.mass_matrix(big),
            "fk": lambda: c.fk(big),
            "rnea": lambda: c.rnea(big, np.zeros(6), np.zeros(6)),
            "mass_matrix result": lambda: c.mass_matrix(np.broadcast_to(np.zeros(6), (2 * 10**7, 6))),
            "fk result": lambda: z0.fk(np.zeros((10**6, 10**6, 0))),
            "kinetic_energy result": lambda: z0.kinetic_energy(np.zeros((10**6, 10**6, 0)),
                                                               np.zeros(0)),
            "JointTrajectory": lambda: mr.JointTrajectory(
                np.broadcast_to(1.0, (10**12,)), np.broadcast_to(1.0, (10**12,)), 1, 2, 3),
            "list of views": lambda: mr.VecToso3([np.broadcast_to(1.0, (10**12,))]),
            "broadcast": lambda: se3.bracket(np.zeros((10**6, 1, 6)), np.zeros((1, 10**6, 6))),
        }
        for name, f in cases.items():
            try:
                f()
                print(name, "no error")
            except MemoryError:
                print(name, "MemoryError")
            except BaseException as e:
                print(name, type(e).__name__, e)
    """)
    lines = out.strip().splitlines()
    assert len(lines) == 9, out
    for line in lines:
        assert line.endswith("MemoryError"), out


def test_zero_joint_batches_run_once_not_count_times():
    # n = 0: an empty output and a theta of shape (10**9, 10**9, 0) (no numbers at all): before,
    # the loop ran 10**18 empty calls with the GIL released and never returned.
    out = run_isolated(
        """
        import numpy as np, mrkit, mrkit.modern_robotics as mr
        c = mrkit.OpenChain.from_mr(np.eye(4), np.zeros((6, 0)), np.eye(4)[None],
                                    np.zeros((0, 6, 6)))
        th = np.zeros((10**9, 10**9, 0))
        print(c.mass_matrix(th).shape)
        print(c.rnea(th, np.zeros(0), np.zeros(0)).shape)
        print(c.forward_dynamics(th, np.zeros(0), np.zeros(0)).shape)
        print(mr.MassMatrix(th, np.eye(4)[None], np.zeros((0, 6, 6)), np.zeros((6, 0))).shape)
        # a batched argument that holds numbers still gives every element its own call
        print(c.rnea(np.zeros((3, 0)), np.zeros(0), np.zeros(0), f_tip=np.ones((3, 6))).shape)
    """,
        timeout=60,
    )
    assert out.split("\n")[:5] == [
        "(1000000000, 1000000000, 0, 0)",
        "(1000000000, 1000000000, 0)",
        "(1000000000, 1000000000, 0)",
        "(1000000000, 1000000000, 0, 0)",
        "(3, 0)",
    ], out


def test_zero_joint_task_mass_matrix_is_zero():
    c = zero_joint_chain()
    np.testing.assert_array_equal(c.task_mass_matrix(np.zeros(0)), np.zeros((6, 6)))
    np.testing.assert_array_equal(c.task_mass_matrix(np.zeros((2, 0))), np.zeros((2, 6, 6)))


# ------------------------------------------------------------------ CRBA base-frame fast path


def random_chain(rng, kinds: str, massless=()):
    """Random kinematics, rigid-body inertias (exact structure, so the ten-number path runs)
    with offset centres of mass; links in `massless` have G = 0."""
    m_list, g_list, s = [], [], []
    for i, kind in enumerate(kinds):
        m_list.append(se3.from_rp(so3.exp(rng.normal(size=3)), rng.normal(size=3)))
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        q = rng.normal(size=3)
        s.append(np.r_[w, -np.cross(w, q)] if kind == "R" else np.r_[0, 0, 0, w])
        if i in massless:
            g_list.append(np.zeros((6, 6)))
            continue
        m = rng.uniform(0.5, 3.0)
        q_rot = so3.exp(rng.normal(size=3))
        ic = q_rot @ np.diag(rng.uniform(1.0, 1.5, size=3)) @ q_rot.T
        hx = m * so3.hat(0.1 * rng.normal(size=3))
        g = np.zeros((6, 6))
        g[:3, :3] = ic + hx.T @ hx / m
        g[:3, 3:], g[3:, :3], g[3:, 3:] = hx, hx.T, m * np.eye(3)
        g_list.append(g)
    m_list.append(np.eye(4))
    return np.array(m_list), np.array(g_list), np.array(s).T


@pytest.mark.parametrize(
    "kinds, massless",
    [
        ("R", ()),
        ("P", ()),
        ("PP", (0, 1)),
        ("RPR", (1,)),
        ("RRPRRPR", (0, 6)),
        ("RRRRRRRRR", ()),
    ],
)
def test_crba_matches_reference_on_prismatic_massless_and_long_chains(kinds, massless):
    rng = np.random.default_rng(len(kinds) * 7 + len(massless))
    ml, gl, sl = random_chain(rng, kinds, massless)
    th = rng.normal(size=len(kinds))
    want = ref.MassMatrix(th, ml, gl, sl)
    np.testing.assert_allclose(mr.MassMatrix(th, ml, gl, sl), want, rtol=0, atol=1e-11)
    chain = mrkit.OpenChain.from_mr(
        np.linalg.multi_dot(list(ml)) if len(ml) > 2 else ml[0] @ ml[1], sl, ml, gl
    )
    got = chain.mass_matrix(np.stack([th, th]))
    np.testing.assert_allclose(got[1], want, rtol=0, atol=1e-11)
    np.testing.assert_array_equal(got[0], got[0].T)  # mirrored exactly


def test_crba_general_path_for_inertias_off_the_rigid_structure():
    rng = np.random.default_rng(5)
    ml, gl, sl = random_chain(rng, "RRR")
    gl[1] = (
        se3.adjoint(se3.from_rp(so3.exp([0.7, -0.5, 0.2]), [0, 0, 0])).T
        @ gl[1]
        @ se3.adjoint(se3.from_rp(so3.exp([0.7, -0.5, 0.2]), [0, 0, 0]))
    )  # rotated in floating point
    gl[2][3, 4] = gl[2][4, 3] = 1e-10  # off-structure within the validation's tolerance
    th = rng.normal(size=3)
    np.testing.assert_allclose(
        mr.MassMatrix(th, ml, gl, sl), ref.MassMatrix(th, ml, gl, sl), rtol=0, atol=1e-12
    )


def test_singular_mass_matrix_of_massless_chain_is_returned_not_garbage():
    rng = np.random.default_rng(2)
    ml, gl, sl = random_chain(rng, "RR", massless=(0, 1))
    np.testing.assert_array_equal(mr.MassMatrix([0.3, 0.4], ml, gl, sl), np.zeros((2, 2)))


# ------------------------------------------------------------------ task-space controllers


@pytest.mark.parametrize(
    "make",
    [
        lambda c: TaskVelocityPI(c, 1.0),
        lambda c: TaskComputedTorque(c, 1.0, 1.0, 1.0),
        lambda c: Impedance(c, 1.0, 1.0),
        lambda c: ForceControl(c, 1.0),
    ],
    ids=["velocity", "computed_torque", "impedance", "force"],
)
def test_task_space_fast_path_with_zero_joints(make):
    # Before: the torque laws indexed past the end of a default-sized workspace (a Rust panic).
    c = zero_joint_chain()
    n_steps = 5
    r = Reference(X=np.repeat(np.eye(4)[None], n_steps, 0), F=np.zeros((n_steps, 6)))
    fast = simulate(c, make(c), r, 1e-3, theta0=np.zeros(0))
    slow = simulate(c, numpy_twin(make(c)), r, 1e-3, theta0=np.zeros(0))
    assert fast.tau.shape == slow.tau.shape == (n_steps, 0)
    assert fast.theta.shape == slow.theta.shape == (n_steps + 1, 0)


def test_task_space_singular_pose_and_massless_model_match_callback(ur5):
    # The UR5's zero pose is singular (J_b has rank < 6): the SVD branch of the pseudo-inverses.
    th0 = np.zeros(6)
    X = np.repeat(ur5.fk(th0 + 0.01)[None], 40, 0)
    g = np.asarray(ur5.Glist).copy()
    g[2] = 0.0  # a massless link in the controller's model
    model = mrkit.OpenChain(ur5.M, ur5.Slist, ur5.Mlist, g)
    # the velocity law from the singular pose: the first command (after it the rates are huge
    # and the run is ill-conditioned, so only the first step is compared)
    c = TaskVelocityPI(ur5, 5.0)
    fast = simulate(ur5, c, Reference(X=X[:1]), 1e-3, theta0=th0)
    slow = simulate(ur5, numpy_twin(c), Reference(X=X[:1]), 1e-3, theta0=th0)
    np.testing.assert_allclose(fast.tau, slow.tau, rtol=0, atol=1e-9)
    for c in (TaskComputedTorque(ur5, 50.0, 1.0, 10.0), TaskComputedTorque(model, 50.0, 1.0, 10.0)):
        # from the singular pose the torques grow to ~1e6 and the two paths' pseudo-inverses
        # (LU / SVD switch here, LAPACK there) part ways by rounding after ~20 steps: compare 10
        for start, steps in ((th0, 10), (th0 + 0.2, 40)):
            fast = simulate(ur5, c, Reference(X=X[:steps]), 1e-3, theta0=start)
            slow = simulate(ur5, numpy_twin(c), Reference(X=X[:steps]), 1e-3, theta0=start)
            assert np.all(np.isfinite(fast.tau))
            scale = 1.0 + np.abs(slow.tau).max()
            np.testing.assert_allclose(fast.tau, slow.tau, rtol=0, atol=1e-10 * scale)
