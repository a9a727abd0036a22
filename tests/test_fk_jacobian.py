"""Forward kinematics and Jacobians: two algorithms agree, finite differences, batches."""

import numpy as np
import pytest

import mrkit
from kinematics_robots import iiwa, ur5


def _se3_exp(V):
    return mrkit.se3.exp(V)


def rrprrr():
    """A chain with prismatic joints and skewed axes, to exercise every branch."""
    rng = np.random.default_rng(7)
    axes = rng.normal(size=(6, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    pts = rng.normal(size=(6, 3))
    M = _se3_exp(np.array([0.3, -0.2, 0.5, 1.0, 0.2, 0.7]))
    return mrkit.OpenChain.from_axes(M, axes, pts, "RRPRPR")


CHAINS = {"ur5": ur5, "iiwa": iiwa, "rrprpr": rrprrr}


@pytest.fixture(params=sorted(CHAINS))
def chain(request):
    return CHAINS[request.param]()


def thetas(n, k=20, seed=0):
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (k, n))


def test_fk_home_is_M(chain):
    np.testing.assert_allclose(chain.fk(np.zeros(chain.dof)), chain.M, atol=1e-15)


def test_fk_space_equals_body(chain):
    th = thetas(chain.dof)
    np.testing.assert_allclose(chain.fk(th), chain.fk_body(th), atol=1e-12)


def test_fk_is_product_of_exponentials(chain):
    # independent evaluation with the Lie exp of mrkit.se3 (eq. 4.14)
    th = thetas(chain.dof, 3)
    for t in th:
        T = np.eye(4)
        for i in range(chain.dof):
            T = T @ _se3_exp(chain.Slist[:, i] * t[i])
        np.testing.assert_allclose(chain.fk(t), T @ chain.M, atol=1e-12)


def test_batch_equals_single(chain):
    th = thetas(chain.dof, 40).reshape(4, 10, chain.dof)  # 40 >= 16: runs without the GIL
    for f, tail in [
        (chain.fk, (4, 4)),
        (chain.fk_body, (4, 4)),
        (chain.jacobian_space, (6, chain.dof)),
        (chain.jacobian_body, (6, chain.dof)),
        (chain.jacobian_position, (3, chain.dof)),
        (chain.link_frames, (chain.dof + 1, 4, 4)),
    ]:
        out = f(th)
        assert out.shape == (4, 10) + tail
        np.testing.assert_array_equal(out[2, 3], f(th[2, 3]))


def test_space_jacobian_is_adjoint_of_body(chain):
    for t in thetas(chain.dof, 10):
        T = chain.fk(t)
        R, p = T[:3, :3], T[:3, 3]
        P = np.array([[0, -p[2], p[1]], [p[2], 0, -p[0]], [-p[1], p[0], 0]])
        Ad = np.block([[R, np.zeros((3, 3))], [P @ R, R]])
        np.testing.assert_allclose(chain.jacobian_space(t), Ad @ chain.jacobian_body(t), atol=1e-12)


def test_jacobian_columns_match_central_differences(chain):
    # [V_s] = dT T^-1 and [V_b] = T^-1 dT for dtheta_i = 1 (eqs. 5.6, 5.14)
    h = 1e-6
    for t in thetas(chain.dof, 5, seed=3):
        Js, Jb = chain.jacobian_space(t), chain.jacobian_body(t)
        T = chain.fk(t)
        Tinv = np.linalg.inv(T)
        for i in range(chain.dof):
            e = np.zeros(chain.dof)
            e[i] = h
            dT = (chain.fk(t + e) - chain.fk(t - e)) / (2 * h)
            Vs, Vb = dT @ Tinv, Tinv @ dT
            vs = np.array([Vs[2, 1], Vs[0, 2], Vs[1, 0], *Vs[:3, 3]])
            vb = np.array([Vb[2, 1], Vb[0, 2], Vb[1, 0], *Vb[:3, 3]])
            np.testing.assert_allclose(Js[:, i], vs, atol=1e-8)
            np.testing.assert_allclose(Jb[:, i], vb, atol=1e-8)


def test_position_jacobian_matches_differences_and_rotated_body_rows(chain):
    h = 1e-6
    for t in thetas(chain.dof, 5, seed=4):
        Jp = chain.jacobian_position(t)
        fd = np.stack(
            [
                (chain.fk(t + h * e)[:3, 3] - chain.fk(t - h * e)[:3, 3]) / (2 * h)
                for e in np.eye(chain.dof)
            ],
            axis=1,
        )
        np.testing.assert_allclose(Jp, fd, atol=1e-8)
        R = chain.fk(t)[:3, :3]
        np.testing.assert_allclose(Jp, R @ chain.jacobian_body(t)[3:], atol=1e-12)


def test_link_frames(chain):
    t = thetas(chain.dof, 1)[0]
    F = chain.link_frames(t)
    assert F.shape == (chain.dof + 1, 4, 4)
    np.testing.assert_allclose(F[-1], chain.fk(t), atol=1e-13)
    # frame i rides on link i: only joints 1..i move it
    for i in range(chain.dof):
        t2 = t.copy()
        t2[i + 1 :] += 0.7
        np.testing.assert_allclose(chain.link_frames(t2)[i], F[i], atol=1e-13)
    # joint frame i's origin stays on joint axis i (revolute): the axis point moves with
    # links < i, so its velocity is the space-Jacobian column's point
    for i, kind in enumerate(chain.joint_types):
        if kind == "revolute":
            w, v = chain.jacobian_space(t)[:3, i], chain.jacobian_space(t)[3:, i]
            q = F[i][:3, 3]
            np.testing.assert_allclose(-np.cross(w, q), v, atol=1e-12)


def test_link_frames_with_mlist_use_com_frames():
    M = np.eye(4)
    M[0, 3] = 2.0
    S = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, 0, -1, 0]], float).T
    Ml = np.array([np.eye(4)] * 3)
    Ml[0][0, 3], Ml[1][0, 3], Ml[2][0, 3] = 0.5, 1.0, 0.5
    Gl = np.array([np.eye(6)] * 2)
    c = mrkit.OpenChain.from_mr(M, S, Ml, Gl)
    F = c.link_frames([np.pi / 2, 0.0])
    np.testing.assert_allclose(F[0][:3, 3], [0, 0.5, 0], atol=1e-15)
    np.testing.assert_allclose(F[1][:3, 3], [0, 1.5, 0], atol=1e-15)


def test_jacobian_frame_argument():
    c = ur5()
    t = np.full(6, 0.3)
    np.testing.assert_array_equal(c.jacobian(t), c.jacobian_space(t))
    np.testing.assert_array_equal(c.jacobian(t, "body"), c.jacobian_body(t))
    with pytest.raises(ValueError, match="frame"):
        c.jacobian(t, "world")
