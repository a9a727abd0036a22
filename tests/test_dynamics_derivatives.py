"""Analytical derivatives of inverse and forward dynamics (issue 20) against Pinocchio's
``computeRNEADerivatives`` / ``computeABADerivatives`` on the same robots (built as in
test_pinocchio_oracle.py) and against central finite differences of mrkit's own RNEA / ABA."""

from __future__ import annotations

import numpy as np
import pytest

import mrkit
from _dyn_models import chain, random_lists, ur5_lists

# 60 random chains of 1 to 7 joints (revolute and prismatic), plus the UR5.
CASES = [("ur5", ur5_lists())] + [
    (f"random{k}_n{1 + k % 7}", random_lists(np.random.default_rng(2000 + k), 1 + k % 7))
    for k in range(60)
]
G = np.array([0.3, -1.2, -9.81])


def fd(f, x, h=1e-6):
    """Central differences of f at x, columns along x's entries."""
    cols = []
    for j in range(x.size):
        e = np.zeros_like(x)
        e[j] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


def close(a, b, tol):
    np.testing.assert_allclose(a, b, rtol=tol, atol=tol * max(1.0, np.abs(b).max()))


@pytest.mark.parametrize("lists", [c[1] for c in CASES], ids=[c[0] for c in CASES])
def test_against_pinocchio(lists):
    pin = pytest.importorskip("pinocchio")
    from test_pinocchio_oracle import pinocchio_model

    robot = chain(lists)
    model, _ = pinocchio_model(lists)
    data = model.createData()
    model.gravity = pin.Motion(G, np.zeros(3))
    n = robot.dof
    rng = np.random.default_rng(7 * n + 1)
    for _ in range(3):
        q, v, a, tau = rng.uniform(-2, 2, (4, n))
        dq, dv = robot.rnea_derivatives(q, v, a, g=G)
        pq, pv, pa = pin.computeRNEADerivatives(model, data, q, v, a)
        close(dq, pq, 1e-9)
        close(dv, pv, 1e-9)
        aq, av, minv = robot.aba_derivatives(q, v, tau, g=G)
        pq, pv, pminv = pin.computeABADerivatives(model, data, q, v, tau)
        pminv = np.triu(pminv) + np.triu(pminv, 1).T
        close(aq, pq, 1e-9)
        close(av, pv, 1e-9)
        close(minv, pminv, 1e-9)


@pytest.mark.parametrize("lists", [c[1] for c in CASES[:15]], ids=[c[0] for c in CASES[:15]])
def test_against_finite_differences(lists):
    robot = chain(lists)
    n = robot.dof
    rng = np.random.default_rng(11 + n)
    q, v, a, tau = rng.uniform(-2, 2, (4, n))
    F = rng.normal(size=6)
    dq, dv = robot.rnea_derivatives(q, v, a, g=G, f_tip=F)
    close(dq, fd(lambda x: robot.rnea(x, v, a, g=G, f_tip=F), q), 1e-6)
    close(dv, fd(lambda x: robot.rnea(q, x, a, g=G, f_tip=F), v), 1e-6)
    aq, av, minv = robot.aba_derivatives(q, v, tau, g=G, f_tip=F)
    close(aq, fd(lambda x: robot.forward_dynamics(x, v, tau, g=G, f_tip=F), q), 1e-6)
    close(av, fd(lambda x: robot.forward_dynamics(q, x, tau, g=G, f_tip=F), v), 1e-6)
    close(minv, fd(lambda x: robot.forward_dynamics(q, v, x, g=G, f_tip=F), tau), 1e-6)
    close(minv, np.linalg.inv(robot.mass_matrix(q)), 1e-10)


def test_batched_matches_single():
    robot = chain(ur5_lists())
    rng = np.random.default_rng(3)
    q, v, a = rng.uniform(-2, 2, (3, 4, 5, 6))
    dq, dv = robot.rnea_derivatives(q, v, a)
    assert dq.shape == dv.shape == (4, 5, 6, 6)
    aq, av, minv = robot.aba_derivatives(q, v, a)
    assert aq.shape == av.shape == minv.shape == (4, 5, 6, 6)
    for idx in [(0, 0), (3, 4), (2, 1)]:
        s = robot.rnea_derivatives(q[idx], v[idx], a[idx])
        np.testing.assert_array_equal(dq[idx], s[0])
        np.testing.assert_array_equal(dv[idx], s[1])
        s = robot.aba_derivatives(q[idx], v[idx], a[idx])
        np.testing.assert_array_equal(aq[idx], s[0])
        np.testing.assert_array_equal(minv[idx], s[2])


def test_large_batch_on_threads_matches_single():
    """600 elements run on rayon's threads (from 256), each result its own C-contiguous array;
    a shared (unbatched) torque and a batched f_tip, every element equal to its single call."""
    robot = chain(ur5_lists())
    rng = np.random.default_rng(5)
    q, v = rng.uniform(-2, 2, (2, 600, 6))
    tau, F = rng.uniform(-2, 2, 6), rng.normal(size=(600, 6))
    out = robot.aba_derivatives(q, v, tau, g=G, f_tip=F)
    for m in out:
        assert m.shape == (600, 6, 6) and m.flags.c_contiguous and m.flags.owndata
    dq, dv = robot.rnea_derivatives(q, v, q, g=G, f_tip=F)
    for k in [0, 255, 256, 599]:
        for a, b in zip(out, robot.aba_derivatives(q[k], v[k], tau, g=G, f_tip=F[k])):
            np.testing.assert_array_equal(a[k], b)
        s = robot.rnea_derivatives(q[k], v[k], q[k], g=G, f_tip=F[k])
        np.testing.assert_array_equal(dq[k], s[0])
        np.testing.assert_array_equal(dv[k], s[1])


def test_public_ur5():
    robot = mrkit.robots.ur5()
    q = np.linspace(-1, 1, 6)
    dq, dv = robot.rnea_derivatives(q, q, q)
    close(dq, fd(lambda x: robot.rnea(x, q, q), q), 1e-6)
    close(dv, fd(lambda x: robot.rnea(q, x, q), q), 1e-6)


@pytest.mark.parametrize(
    "bad, name",
    [
        (dict(theta=np.zeros(5)), "theta"),
        (dict(dtheta=np.zeros((6, 2))), "dtheta"),
        (dict(theta=np.full(6, np.nan)), "theta"),
        (dict(ddtheta=np.array([0, 0, np.inf, 0, 0, 0.0])), "ddtheta"),
        (dict(g=np.zeros(2)), "g"),
        (dict(f_tip=np.zeros(5)), "f_tip"),
    ],
)
def test_bad_input(bad, name):
    robot = chain(ur5_lists())
    args = dict(theta=np.zeros(6), dtheta=np.zeros(6), ddtheta=np.zeros(6)) | bad
    with pytest.raises(ValueError, match=name):
        robot.rnea_derivatives(**args)
    args["tau"] = args.pop("ddtheta")
    with pytest.raises(ValueError, match="tau" if name == "ddtheta" else name):
        robot.aba_derivatives(**args)
