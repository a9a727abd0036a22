"""Bad input to mrkit.grasp: a ValueError (TypeError for non-numbers) naming the argument, or a
negative answer with its reason."""

from __future__ import annotations

import numpy as np
import pytest

from mrkit import grasp

P4 = [[0.3, 0.0], [1.0, 0.7], [0.7, 1.0], [0.0, 0.3]]
N4 = [[0, 1], [-1, 0], [0, -1], [1, 0]]


@pytest.mark.parametrize(
    "fn",
    [
        grasp.form_closure,
        lambda p, n: grasp.force_closure(p, n, 0.5),
        grasp.feasible_twists,
        grasp.contact_modes,
        lambda p, n: grasp.epsilon_metric(p, n, 0.5),
    ],
)
def test_contact_arrays_are_checked(fn):
    with pytest.raises(ValueError, match="normals: row 1 is zero"):
        fn(P4, [[0, 1], [0, 0], [0, -1], [1, 0]])
    with pytest.raises(ValueError, match="points: entry"):
        fn([[0.3, np.nan], [1, 0.7], [0.7, 1], [0, 0.3]], N4)
    with pytest.raises(ValueError, match="normals: entry"):
        fn(P4, [[0, np.inf], [-1, 0], [0, -1], [1, 0]])
    with pytest.raises(
        ValueError, match="points: expected \\(k, 2\\) planar or \\(k, 3\\) spatial"
    ):
        fn([0.3, 0.0], [0, 1])
    with pytest.raises(ValueError, match="points: expected"):
        fn(np.zeros((3, 4)), np.ones((3, 4)))
    with pytest.raises(ValueError, match="points: expected"):
        fn(np.zeros((0, 2)), np.zeros((0, 2)))
    with pytest.raises(ValueError, match="normals: expected shape \\(4, 2\\)"):
        fn(P4, np.ones((4, 3)))
    with pytest.raises(TypeError, match="points: expected numbers"):
        fn([["a", "b"]], [[0, 1]])


def test_friction_values_are_checked():
    with pytest.raises(ValueError, match="mu: friction coefficients must be >= 0"):
        grasp.force_closure(P4, N4, -0.1)
    with pytest.raises(ValueError, match="mu: expected a number or one per contact"):
        grasp.force_closure(P4, N4, [0.1, 0.2])
    with pytest.raises(ValueError, match="mu: entry"):
        grasp.force_closure(P4, N4, np.nan)
    with pytest.raises(ValueError, match="cone_edges: a spatial friction pyramid needs at least 3"):
        grasp.force_closure(np.eye(3), -np.eye(3), 0.5, cone_edges=2)
    with pytest.raises(TypeError, match="cone_edges"):
        grasp.force_closure(np.eye(3), -np.eye(3), 0.5, cone_edges=4.5)
    with pytest.raises(ValueError, match="kind"):
        grasp.force_closure(np.eye(3), -np.eye(3), 0.5, kind="exact")
    with pytest.raises(ValueError, match="length"):
        grasp.epsilon_metric(P4, N4, length=0.0)
    with pytest.raises(ValueError, match="c: expected a number > 0"):
        grasp.motion_cone([0, 0], [1, 0], 0.3, -1.0)


def test_twists_and_points_are_checked():
    with pytest.raises(ValueError, match="twist: expected a planar \\(omega_z, v_x, v_y\\) twist"):
        grasp.contact_mode(P4, N4, [0, 0, 0, 0, 0, 0])
    with pytest.raises(ValueError, match="twist: expected a spatial"):
        grasp.classify_contact([0, 0, 0], [0, 0, 1], [1, 0, 0])
    with pytest.raises(ValueError, match="other_twist"):
        grasp.classify_contact([0, 0], [0, 1], [1, 0, 0], [1, 0])
    with pytest.raises(ValueError, match="normal: is zero"):
        grasp.classify_contact([0, 0], [0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="normal: expected shape \\(2,\\)"):
        grasp.classify_contact([0, 0], [0, 0, 1], [1, 0, 0])
    with pytest.raises(ValueError, match="point: expected a planar \\(2,\\) point"):
        grasp.motion_cone([0, 0, 0], [1, 0, 0], 0.3, 0.5)
    with pytest.raises(ValueError, match="point: expected"):
        grasp.point_velocity_matrix([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match="query"):
        grasp.moment_labels(P4, N4, [1.0, 2.0])
    with pytest.raises(ValueError, match="bounds"):
        grasp.labelled_regions(P4, N4, (1, 1, 0, 0))
    with pytest.raises(ValueError, match="points: moment labels are planar"):
        grasp.moment_labels(np.eye(3), np.eye(3), [[0.0, 0.0]])
    with pytest.raises(ValueError, match="pusher_velocity"):
        grasp.push([0, 0], [1, 0], 0.3, 0.5, [1.0])
    with pytest.raises(ValueError, match="points: contact_modes tries up to 3\\^k"):
        grasp.contact_modes(np.random.default_rng(0).uniform(size=(9, 2)), np.ones((9, 2)))


def test_too_few_contacts_is_a_negative_answer_with_its_reason():
    r = grasp.form_closure([[0.0, 0.0]], [[0.0, 1.0]])
    assert not r and "1 wrenches cannot positively span R^3: at least 4 are needed" in r.reason
    r = grasp.force_closure([[0.0, 0.0]], [[0.0, 1.0]], 0.5)
    assert not r and "at least 4 are needed" in r.reason
    r = grasp.force_closure([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]], [[1.0, 0, 0], [-1.0, 0, 0]], 0.5)
    assert not r and "rank 5 < 6" in r.reason  # no moment about the line between two fingers
    assert grasp.epsilon_metric([[0.0, 0.0]], [[0.0, 1.0]], 0.5) == 0.0
    # all-coincident contacts: a rank-deficient set, a negative answer, not an error
    r = grasp.form_closure([[0.0, 0.0]] * 5, [[0, 1], [1, 0], [-1, 0], [0, -1], [1, 1]])
    assert not r and "rank 2 < 3" in r.reason
