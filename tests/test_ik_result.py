"""mrkit.IKResult, the outcome of OpenChain.ik built by the compiled bindings (issue 15): its
fields and their types for one target and for batches, its record behaviour (read-only,
equality, pickling, copying, repr, pattern matching) and the constructor MimicChain uses."""

import copy
import pickle

import numpy as np
import pytest

import mrkit
from kinematics_robots import ur5

FIELDS = (
    "theta",
    "converged",
    "iterations",
    "restarts",
    "orientation_error",
    "position_error",
    "method",
)


def sawyer():
    """A 7R arm without a closed form: ``ik`` always runs the numerical solver."""
    return mrkit.robots.sawyer()


def reached_errors(chain, theta, T):
    """Orientation (rad) and position (m) errors of fk(theta) against T, computed here."""
    Tr = chain.fk(theta)
    R = np.swapaxes(Tr[..., :3, :3], -1, -2) @ T[..., :3, :3]
    cos = np.clip((np.trace(R, axis1=-2, axis2=-1) - 1) / 2, -1, 1)
    # ||R - I||_F = 2 sqrt(2) sin(angle / 2): accurate for small angles, unlike arccos
    small = 2 * np.arcsin(np.linalg.norm(R - np.eye(3), axis=(-2, -1)) / (2 * np.sqrt(2)))
    angle = np.where(cos > 0.5, small, np.arccos(cos))
    return angle, np.linalg.norm(Tr[..., :3, 3] - T[..., :3, 3], axis=-1)


def assert_scalar_fields(r, chain, T, method):
    assert type(r) is mrkit.IKResult
    assert isinstance(r.theta, np.ndarray) and r.theta.dtype == np.float64
    assert r.theta.shape == (chain.dof,)
    assert type(r.converged) is bool and type(r.iterations) is int and type(r.restarts) is int
    assert type(r.orientation_error) is float and type(r.position_error) is float
    assert type(r.method) is str and r.method == method
    ew, ev = reached_errors(chain, r.theta, T)
    np.testing.assert_allclose([r.orientation_error, r.position_error], [ew, ev], atol=1e-12)


@pytest.mark.parametrize(
    "make, method, expected",
    [(ur5, "auto", "closed_form"), (ur5, "numerical", "numerical"), (sawyer, "auto", "numerical")],
    ids=["ur5-closed-form", "ur5-numerical", "sawyer-numerical"],
)
def test_one_target_gives_python_scalars(make, method, expected):
    c = make()
    q = np.linspace(-0.6, 0.7, c.dof)
    T = c.fk(q)
    for target in (T, T.tolist()):  # the (4, 4) fast path and the general one
        r = c.ik(target, theta0=q + 0.02, method=method)
        assert_scalar_fields(r, c, T, expected)
        assert r.converged and r.restarts == 0
        assert (r.iterations == 0) == (expected == "closed_form")
        np.testing.assert_allclose(c.fk(r.theta), T, atol=1e-9)


def test_position_only_and_unreachable_targets_give_scalars():
    c = sawyer()
    T = c.fk(np.full(7, 0.3))
    r = c.ik(T[:3, 3], position_only=True, seed=1)
    at_p = np.eye(4)  # a position target stands for the pose with the identity orientation
    at_p[:3, 3] = T[:3, 3]
    assert_scalar_fields(r, c, at_p, "numerical")
    assert r.converged and r.position_error <= 1e-9
    far = np.eye(4)
    far[0, 3] = 10.0
    r = c.ik(far, max_restarts=2)
    assert_scalar_fields(r, c, far, "numerical")
    assert r.converged is False and r.restarts == 2


@pytest.mark.parametrize(
    "make, method, expected",
    [(ur5, "auto", "closed_form"), (ur5, "numerical", "numerical"), (sawyer, "auto", "numerical")],
    ids=["ur5-closed-form", "ur5-numerical", "sawyer-numerical"],
)
@pytest.mark.parametrize("batch", [(1,), (2, 3)])
def test_batches_give_arrays_of_the_batch_shape(make, method, expected, batch):
    c = make()
    n = c.dof
    rng = np.random.default_rng(7)
    q = rng.uniform(-1.0, 1.0, batch + (n,))
    T = c.fk(q)
    r = c.ik(T, theta0=q + 0.02, method=method, seed=3)
    assert type(r) is mrkit.IKResult
    assert r.theta.shape == batch + (n,) and r.theta.dtype == np.float64
    for name, dtype in [
        ("converged", np.bool_),
        ("iterations", np.int64),
        ("restarts", np.int64),
        ("orientation_error", np.float64),
        ("position_error", np.float64),
    ]:
        value = getattr(r, name)
        assert isinstance(value, np.ndarray) and value.shape == batch and value.dtype == dtype
    assert isinstance(r.method, np.ndarray) and r.method.shape == batch
    assert r.method.dtype.kind == "U" and np.all(r.method == expected)
    assert np.all(r.converged)
    ew, ev = reached_errors(c, r.theta, T)
    np.testing.assert_allclose(r.orientation_error, ew, atol=1e-12)
    np.testing.assert_allclose(r.position_error, ev, atol=1e-12)
    # each entry is the result of that target alone (target k of a batch uses seed + k)
    flat = r.theta.reshape(-1, n)
    for k, (Tk, gk) in enumerate(zip(T.reshape(-1, 4, 4), (q + 0.02).reshape(-1, n))):
        one = c.ik(Tk, theta0=gk, method=method, seed=3 + k)
        idx = np.unravel_index(k, batch)
        assert one.theta.tobytes() == flat[k].tobytes()
        assert (one.converged, one.iterations, one.restarts, one.method) == (
            r.converged[idx],
            r.iterations[idx],
            r.restarts[idx],
            r.method[idx],
        )


def test_empty_batch():
    c = ur5()
    r = c.ik(np.zeros((0, 4, 4)), method="numerical")
    assert r.theta.shape == (0, 6) and r.converged.shape == (0,) and r.method.shape == (0,)


def test_one_class_under_both_names():
    assert mrkit.chain.IKResult is mrkit.IKResult is mrkit._core.IKResult
    assert mrkit.IKResult.__module__ == "mrkit._core" and "IKResult" in mrkit.__all__
    assert "Attributes" in mrkit.IKResult.__doc__ and "position_error" in mrkit.IKResult.__doc__


def test_constructor_positional_and_keyword():
    theta = np.array([0.5, -1.0])
    a = mrkit.IKResult(theta, True, 4, 1, 1e-12, 2e-12)
    b = mrkit.IKResult(
        theta=theta,
        converged=True,
        iterations=4,
        restarts=1,
        orientation_error=1e-12,
        position_error=2e-12,
        method="numerical",
    )
    assert a == b and a.method == "numerical" and a.theta is theta  # stored as given
    assert tuple(getattr(a, f) for f in FIELDS) == (theta, True, 4, 1, 1e-12, 2e-12, "numerical")
    assert mrkit.IKResult(theta, True, 0, 0, 0.0, 0.0, "closed_form").method == "closed_form"
    with pytest.raises(TypeError):
        mrkit.IKResult(theta, True, 4)
    with pytest.raises(TypeError):
        mrkit.IKResult(theta, True, 4, 1, 0.0, 0.0, solver="x")


def test_fields_are_read_only_and_the_result_unhashable():
    r = ur5().ik(np.eye(4), method="numerical", max_restarts=0)
    for name in FIELDS:
        with pytest.raises(AttributeError):
            setattr(r, name, 1)
    with pytest.raises(AttributeError):
        r.extra = 1
    with pytest.raises(TypeError):
        hash(r)


def test_equality_compares_every_field():
    theta = np.array([0.5, -1.0])
    a = mrkit.IKResult(theta, True, 4, 1, 1e-12, 2e-12)
    assert a == mrkit.IKResult(theta.copy(), True, 4, 1, 1e-12, 2e-12)
    assert not (a != mrkit.IKResult(theta.copy(), True, 4, 1, 1e-12, 2e-12))
    changed = [
        mrkit.IKResult(np.array([0.5, -1.5]), True, 4, 1, 1e-12, 2e-12),
        mrkit.IKResult(np.array([0.5, -1.0, 0.0]), True, 4, 1, 1e-12, 2e-12),
        mrkit.IKResult(theta, False, 4, 1, 1e-12, 2e-12),
        mrkit.IKResult(theta, True, 5, 1, 1e-12, 2e-12),
        mrkit.IKResult(theta, True, 4, 0, 1e-12, 2e-12),
        mrkit.IKResult(theta, True, 4, 1, 3e-12, 2e-12),
        mrkit.IKResult(theta, True, 4, 1, 1e-12, 3e-12),
        mrkit.IKResult(theta, True, 4, 1, 1e-12, 2e-12, "closed_form"),
    ]
    for b in changed:
        assert a != b and not (a == b)
    assert a != (theta, True, 4, 1, 1e-12, 2e-12, "numerical") and a != "IKResult"


@pytest.mark.parametrize("targets", [(), (2, 3)], ids=["one", "batch"])
def test_pickle_and_copy_round_trips(targets):
    c = ur5()
    q = np.zeros(targets + (6,)) + np.linspace(-0.5, 0.5, 6)
    r = c.ik(c.fk(q), theta0=q + 0.01)
    for protocol in range(pickle.HIGHEST_PROTOCOL + 1):
        back = pickle.loads(pickle.dumps(r, protocol=protocol))
        assert type(back) is mrkit.IKResult and back == r and back.theta is not r.theta
        for name in FIELDS:
            a, b = getattr(r, name), getattr(back, name)
            assert type(a) is type(b) and np.array_equal(a, b)
            assert getattr(a, "dtype", None) == getattr(b, "dtype", None)
    shallow = copy.copy(r)
    assert shallow == r and shallow is not r and shallow.theta is r.theta
    deep = copy.deepcopy(r)
    assert deep == r and deep.theta is not r.theta


def test_repr_names_every_field_and_evaluates_back():
    r = mrkit.IKResult(np.array([0.5, -1.0]), False, 3, 0, 0.25, 1.0)
    text = repr(r)
    assert text == (
        "IKResult(theta=array([ 0.5, -1. ]), converged=False, iterations=3, restarts=0, "
        "orientation_error=0.25, position_error=1.0, method='numerical')"
    )
    assert eval(text, {"IKResult": mrkit.IKResult, "array": np.array}) == r
    solved = ur5().ik(np.eye(4), method="numerical", max_restarts=0)
    assert all(f"{name}=" in repr(solved) for name in FIELDS)
    assert repr(solved).startswith("IKResult(theta=array([")


def test_pattern_matching_by_position():
    r = mrkit.IKResult(np.zeros(2), True, 7, 1, 0.0, 0.0, "closed_form")
    match r:
        case mrkit.IKResult(theta, True, iterations, method="closed_form"):
            assert iterations == 7 and theta.shape == (2,)
        case _:
            pytest.fail("the result did not match its own fields")


def test_mimic_chain_builds_the_same_class():
    G = np.zeros((6, 3))
    G[[0, 1, 2, 3], [0, 1, 2, 2]] = [1.0, 1.0, 1.0, -0.5]  # joint 4 follows joint 3
    m = mrkit.MimicChain(ur5(), G)
    q = np.array([0.2, -0.4, 0.6])
    r = m.ik(m.fk(q), q + 0.05)
    assert type(r) is mrkit.IKResult and r.converged and r.method == "numerical"
    np.testing.assert_allclose(m.fk(r.theta), m.fk(q), atol=1e-8)


def test_closed_form_with_position_only_is_an_invalid_input_naming_the_argument():
    with pytest.raises(mrkit.InvalidInputError, match="^position_only: "):
        ur5().ik(np.eye(4), method="closed_form", position_only=True)
