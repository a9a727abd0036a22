"""One property suite run over every matrix Lie group of mrkit (SO(3), SE(3)) and over the batch
shapes ``()``, ``(1,)`` and ``(3, 1, 2)``: the groups share one vocabulary (exp, log, hat, vee,
inverse, compose, act, coact, adjoint, ad, bracket, is_member, distance, project), so the same
axioms are checked for each.

Independent references: matrix products and SciPy's matrix exponential of the hat matrix.
The curated near-pi and tiny-angle cases and the 10^6-sample run stay in test_so3.py,
test_se3.py and the core's lie_million test.
"""

from __future__ import annotations

from types import ModuleType

import numpy as np
import pytest
from scipy.linalg import expm

from mrkit import se3, so3

GROUPS: list[tuple[ModuleType, int, int]] = [(so3, 3, 3), (se3, 6, 4)]  # (module, dof, matrix)
BATCHES: list[tuple[int, ...]] = [(), (1,), (3, 1, 2)]
CASES = [(g, d, m, b) for g, d, m in GROUPS for b in BATCHES]
IDS = [f"{g.__name__.rsplit('.', 1)[1]}-{b}" for g, _, _, b in CASES]


def tangent(dof: int, batch: tuple[int, ...], seed: int) -> np.ndarray:
    """Random tangent vectors with rotation angles below pi (where log inverts exp)."""
    rng = np.random.default_rng(seed)
    x = rng.normal(size=(*batch, dof))
    w = x[..., :3]
    n = np.linalg.norm(w, axis=-1, keepdims=True)
    x[..., :3] = w / n * rng.uniform(0.0, 3.0, size=(*batch, 1))
    return x


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_exp_is_the_matrix_exponential_of_hat(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    x = tangent(dof, batch, 1)
    X = g.exp(x)
    assert X.shape == (*batch, m, m)
    H = g.hat(x).reshape(-1, m, m)
    ref = np.array([expm(h) for h in H]).reshape(X.shape)
    np.testing.assert_allclose(X, ref, atol=1e-12)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_log_inverts_exp_and_hat_inverts_vee(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    x = tangent(dof, batch, 2)
    np.testing.assert_allclose(g.log(g.exp(x)), x, atol=1e-11)
    np.testing.assert_allclose(g.vee(g.hat(x)), x, atol=0)
    assert g.log(g.exp(x)).shape == (*batch, dof)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_inverse_composes_to_the_identity(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    X = g.exp(tangent(dof, batch, 3))
    Xi = g.inverse(X)
    assert Xi.shape == X.shape
    np.testing.assert_allclose(Xi @ X, np.broadcast_to(np.eye(m), X.shape), atol=1e-12)
    np.testing.assert_allclose(g.inverse(Xi), X, atol=1e-12)
    # exp(-x) is the inverse of exp(x): the one-parameter subgroup
    np.testing.assert_allclose(g.exp(-tangent(dof, batch, 3)), Xi, atol=1e-12)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_members_are_members_and_their_own_projection(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    X = g.exp(tangent(dof, batch, 4))
    member = g.is_member(X)
    dist = g.distance(X)
    if batch == ():
        assert member is True and isinstance(dist, float)
    else:
        assert member.shape == batch and member.all()
        assert dist.shape == batch
    assert np.max(dist) < 1e-13
    np.testing.assert_allclose(g.project(X), X, atol=1e-13)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_non_members_are_told_apart_and_projected_back(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    X = g.exp(tangent(dof, batch, 5))
    bad = X.copy()
    bad[..., :3, :3] *= 1.1  # a scaled rotation block
    member = g.is_member(bad)
    assert not np.any(member)
    P = g.project(bad)
    assert np.all(g.is_member(P))
    # the projection of a scaled rotation is the rotation itself, at distance 0.1 sqrt(3)
    np.testing.assert_allclose(P, X, atol=1e-12)
    np.testing.assert_allclose(g.distance(bad), 0.1 * np.sqrt(3), rtol=1e-12)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_exp_is_a_homomorphism_on_one_axis(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    x = tangent(dof, batch, 6)
    s, t = 0.3, 0.45
    np.testing.assert_allclose(g.exp(s * x) @ g.exp(t * x), g.exp((s + t) * x), atol=1e-12)


def _vecmat(A: np.ndarray, x: np.ndarray) -> np.ndarray:
    """``A @ x`` over batch axes (matrix times vector)."""
    return np.einsum("...ij,...j->...i", A, x)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_compose_is_the_matrix_product_and_broadcasts(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    A, B = g.exp(tangent(dof, batch, 7)), g.exp(tangent(dof, batch, 8))
    np.testing.assert_allclose(g.compose(A, B), A @ B, atol=1e-15)
    # one element against a batch: broadcast like NumPy
    np.testing.assert_allclose(g.compose(A, np.eye(m)), A, atol=0)
    C = g.exp(tangent(dof, (), 9))
    np.testing.assert_allclose(g.compose(C, B), C @ B, atol=1e-15)
    assert g.compose(C, B).shape == B.shape


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_act_conjugates_the_exponential(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    """``X exp(x) X^-1 = exp(Ad_X x)``: the defining property of the adjoint action."""
    X, x = g.exp(tangent(dof, batch, 10)), tangent(dof, batch, 11)
    lhs = X @ g.exp(x) @ g.inverse(X)
    np.testing.assert_allclose(g.exp(g.act(X, x)), lhs, atol=1e-11)
    np.testing.assert_allclose(g.hat(g.act(X, x)), X @ g.hat(x) @ g.inverse(X), atol=1e-11)
    np.testing.assert_allclose(_vecmat(g.adjoint(X), x), g.act(X, x), atol=1e-12)
    assert g.adjoint(X).shape == (*batch, dof, dof)


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_act_is_a_homomorphism_and_coact_its_dual(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    A, B = g.exp(tangent(dof, batch, 12)), g.exp(tangent(dof, batch, 13))
    x, y = tangent(dof, batch, 14), tangent(dof, batch, 15)
    np.testing.assert_allclose(g.act(A @ B, x), g.act(A, g.act(B, x)), atol=1e-11)
    np.testing.assert_allclose(g.adjoint(A @ B), g.adjoint(A) @ g.adjoint(B), atol=1e-11)
    np.testing.assert_allclose(g.act(g.inverse(A), g.act(A, x)), x, atol=1e-11)
    # power is frame-independent: <Ad_X x, y> = <x, Ad_X^T y>
    lhs = np.sum(g.act(A, x) * y, axis=-1)
    rhs = np.sum(x * g.coact(A, y), axis=-1)
    np.testing.assert_allclose(lhs, rhs, atol=1e-11)
    np.testing.assert_allclose(
        g.coact(A, y), _vecmat(np.swapaxes(g.adjoint(A), -1, -2), y), atol=1e-12
    )


@pytest.mark.parametrize("g,dof,m,batch", CASES, ids=IDS)
def test_bracket_is_the_commutator_of_hats(g, dof, m, batch) -> None:  # type: ignore[no-untyped-def]
    x, y = tangent(dof, batch, 16), tangent(dof, batch, 17)
    hx, hy = g.hat(x), g.hat(y)
    np.testing.assert_allclose(g.bracket(x, y), g.vee(hx @ hy - hy @ hx), atol=1e-12)
    np.testing.assert_allclose(_vecmat(g.ad(x), y), g.bracket(x, y), atol=1e-12)
    assert g.ad(x).shape == (*batch, dof, dof)


@pytest.mark.parametrize("g,dof,m", GROUPS, ids=["so3", "se3"])
def test_group_operations_refuse_non_members_naming_the_argument(g, dof, m) -> None:  # type: ignore[no-untyped-def]
    import mrkit

    X = g.exp(tangent(dof, (), 18))
    bad = X.copy()
    bad[:3, :3] *= 1.1
    x = tangent(dof, (), 19)
    first, second = ("R1", "R2") if g is so3 else ("T1", "T2")
    one = "R" if g is so3 else "T"
    for call, name in [
        (lambda: g.compose(bad, X), first),
        (lambda: g.compose(X, bad), second),
        (lambda: g.act(bad, x), one),
        (lambda: g.coact(bad, x), one),
        (lambda: g.adjoint(bad), one),
    ]:
        with pytest.raises(mrkit.InvalidInputError, match=rf"^{name}\b"):
            call()
    with pytest.raises(mrkit.InvalidInputError, match="broadcast"):
        g.act(np.broadcast_to(X, (2, m, m)), np.zeros((3, dof)))
