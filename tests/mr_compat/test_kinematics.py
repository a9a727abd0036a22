"""Differential tests of the drop-in FKinBody, FKinSpace, JacobianBody, JacobianSpace, IKinBody,
IKinSpace against the reference ``modern_robotics`` package."""

import modern_robotics as ref
import numpy as np
import pytest

import mrkit.modern_robotics as mr


def random_robot(rng, n, general=False):
    """A random chain: revolute axes through random points, some prismatic joints; with
    ``general`` any screw list the reference accepts (non-unit omega, pitch)."""
    S = np.zeros((6, n))
    for i in range(n):
        if general:
            S[:, i] = rng.normal(size=6)
        elif rng.random() < 0.25:
            v = rng.normal(size=3)
            S[3:, i] = v / np.linalg.norm(v)
        else:
            w = rng.normal(size=3)
            w /= np.linalg.norm(w)
            S[:3, i] = w
            S[3:, i] = -np.cross(w, rng.normal(size=3))
    M = ref.MatrixExp6(ref.VecTose3(rng.normal(size=6)))
    return M, S


@pytest.mark.parametrize("seed", range(40))
def test_fk_and_jacobians_agree(seed):
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 9))
    M, S = random_robot(rng, n, general=seed % 4 == 0)
    th = rng.uniform(-3, 3, n)
    np.testing.assert_allclose(mr.FKinSpace(M, S, th), ref.FKinSpace(M, S, th), rtol=0, atol=1e-9)
    np.testing.assert_allclose(mr.FKinBody(M, S, th), ref.FKinBody(M, S, th), rtol=0, atol=1e-9)
    np.testing.assert_allclose(mr.JacobianSpace(S, th), ref.JacobianSpace(S, th), rtol=0, atol=1e-9)
    np.testing.assert_allclose(mr.JacobianBody(S, th), ref.JacobianBody(S, th), rtol=0, atol=1e-9)


def test_accepts_lists_and_ints():
    M = [[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    S = [[0], [0], [1], [0], [0], [0]]
    np.testing.assert_allclose(
        mr.FKinSpace(M, S, [1]), ref.FKinSpace(np.array(M), np.array(S), [1]), atol=1e-12
    )
    out = mr.JacobianSpace(S, [0])
    assert out.dtype == np.float64 and out.shape == (6, 1)


@pytest.mark.parametrize("seed", range(40))
def test_ik_reproduces_reference_iterates(seed):
    rng = np.random.default_rng(100 + seed)
    n = int(rng.integers(3, 8))
    M, S = random_robot(rng, n)
    truth = rng.uniform(-2, 2, n)
    T = ref.FKinSpace(M, S, truth)
    guess = truth + rng.normal(0, 0.2, n)
    B = ref.Adjoint(ref.TransInv(M)) @ S
    eomg, ev = 1e-7, 1e-7
    for ours, theirs, screws in ((mr.IKinSpace, ref.IKinSpace, S), (mr.IKinBody, ref.IKinBody, B)):
        th_ref, ok_ref = theirs(screws, M, T, guess, eomg, ev)
        th, ok = ours(screws, M, T, guess, eomg, ev)
        assert ok == ok_ref
        assert isinstance(ok, bool) and th.shape == (n,)
        if ok_ref and not np.allclose(th, th_ref, rtol=0, atol=1e-9):
            # The stopping test ‖ω_b‖ > eomg can flip on a rounding-level difference when an
            # iterate's error lands within ulps of the tolerance; then one solver takes one more
            # Newton step than the other. Both results must still meet the tolerance and differ
            # by at most that last (quadratically small) step.
            for result in (th, th_ref):
                Tb = ref.TransInv(ref.FKinSpace(M, S, result)) @ T
                err = ref.se3ToVec(ref.MatrixLog6(Tb))
                assert np.linalg.norm(err[:3]) <= eomg and np.linalg.norm(err[3:]) <= ev
            assert np.max(np.abs(th - th_ref)) < 1e-6


def test_ik_reference_docstring_example_and_cap():
    Blist = np.array([[0, 0, -1, 2, 0, 0], [0, 0, 0, 0, 1, 0], [0, 0, 1, 0, 0, 0.1]]).T
    M = np.array([[-1, 0, 0, 0], [0, 1, 0, 6], [0, 0, -1, 2], [0, 0, 0, 1]])
    T = np.array([[0, 1, 0, -5], [1, 0, 0, 4], [0, 0, -1, 1.6858], [0, 0, 0, 1]])
    for args in (
        (Blist, M, T, np.array([1.5, 2.5, 3]), 0.01, 0.001),
        # an impossible tolerance: both run the full 20 iterations and report failure
        (Blist, M, T, np.array([1.5, 2.5, 3]), 0.0, 0.0),
    ):
        th_ref, ok_ref = ref.IKinBody(*args)
        th, ok = mr.IKinBody(*args)
        assert ok == ok_ref
        np.testing.assert_allclose(th, th_ref, rtol=0, atol=1e-9)
    # zero iterations when the guess already satisfies the tolerances: the guess comes back
    th, ok = mr.IKinBody(
        Blist, M, ref.FKinBody(M, Blist, [0.1, 0.2, 0.3]), [0.1, 0.2, 0.3], 1e-3, 1e-3
    )
    assert ok and np.array_equal(th, [0.1, 0.2, 0.3])


def test_bad_input_names_argument_and_shape():
    M = np.eye(4)
    S = np.zeros((6, 3))
    S[2] = 1
    with pytest.raises(
        ValueError, match=r"Slist: expected \(6, n\) with screw axes as columns, got \(7, 6\)"
    ):
        mr.FKinSpace(M, np.zeros((7, 6)), np.zeros(6))
    with pytest.raises(ValueError, match=r"Blist: .*got \(3, 6\).*rows"):
        mr.JacobianBody(S.T, np.zeros(3))
    with pytest.raises(ValueError, match=r"thetalist: expected \(3,\) joint values.*got \(2,\)"):
        mr.FKinBody(M, S, [0, 0])
    with pytest.raises(ValueError, match=r"M: expected a \(4, 4\) transform, got \(3, 3\)"):
        mr.FKinBody(np.eye(3), S, [0, 0, 0])
    with pytest.raises(ValueError, match="T: contains NaN"):
        mr.IKinSpace(S, M, np.full((4, 4), np.nan), [0, 0, 0], 1e-3, 1e-3)
    with pytest.raises(ValueError, match=r"thetalist0: expected \(3,\)"):
        mr.IKinBody(S, M, M, [0, 0], 1e-3, 1e-3)
