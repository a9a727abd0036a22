"""Planar graphical methods (mrkit.grasp.moment_labels, book sections 12.1.6 and 12.2.2): the
labels against the feasible-twist cone and the closure LPs, the regions against the labels."""

from __future__ import annotations

import numpy as np

from mrkit import grasp


def rotation_about(r, w):
    """Planar twist of the rotation with rate w about the point r."""
    return np.array([w, w * r[1], -w * r[0]])


def random_contacts(rng, k):
    p = rng.uniform(-1, 1, (k, 2))
    n = rng.standard_normal((k, 2)) - 1.5 * p
    return p, n / np.linalg.norm(n, axis=1, keepdims=True)


def test_labels_are_the_feasible_rotation_centres():
    rng = np.random.default_rng(0)
    seen = set()
    for _ in range(100):
        p, n = random_contacts(rng, int(rng.integers(1, 5)))
        cone = grasp.feasible_twists(p, n)
        q = rng.uniform(-4, 4, (50, 2))
        for r, lab in zip(q, grasp.moment_labels(p, n, q)):
            ccw, cw = cone.contains(rotation_about(r, 1.0)), cone.contains(rotation_about(r, -1.0))
            assert (
                lab
                == {(True, False): "+", (False, True): "-", (False, False): "", (True, True): "±"}[
                    (ccw, cw)
                ]
            )
            seen.add(lab)
    assert seen == {"+", "-", ""}
    # on the normal line of a single contact both senses are allowed
    assert grasp.moment_labels([[0.0, 0.0]], [[0.0, 1.0]], [[0.0, 3.0], [0.0, -2.0]]) == ["±", "±"]


def test_regions_hold_exactly_the_labelled_points():
    rng = np.random.default_rng(1)
    box = (-3.0, -3.0, 3.0, 3.0)
    nonempty = 0
    for _ in range(100):
        p, n = random_contacts(rng, int(rng.integers(1, 5)))
        reg = grasp.labelled_regions(p, n, box)
        q = rng.uniform(-3, 3, (400, 2))
        labels = np.array(grasp.moment_labels(p, n, q))
        for sign in "+-":
            poly = reg[sign]
            inside = _in_convex_polygon(q, poly) if poly.shape[0] else np.zeros(len(q), bool)
            # away from the region's boundary, in the polygon <=> labelled with that sign
            M = grasp.moments_about(p, n, q) * (1 if sign == "+" else -1)
            clear = np.abs(M).min(axis=1) > 1e-6
            assert np.array_equal(inside[clear], (labels == sign)[clear])
            nonempty += poly.shape[0] > 0
    assert nonempty > 20


def _in_convex_polygon(q, poly):
    # orient counter-clockwise, then q is inside iff left of every edge
    x, y = poly[:, 0], poly[:, 1]
    if np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)) < 0:
        poly = poly[::-1]
    e = np.roll(poly, -1, axis=0) - poly
    d = q[:, None, :] - poly[None, :, :]
    return np.all(e[None, :, 0] * d[..., 1] - e[None, :, 1] * d[..., 0] >= 0, axis=1)


def test_form_closure_iff_no_rotation_centre_and_no_translation():
    rng = np.random.default_rng(2)
    closed = 0
    for _ in range(300):
        p, n = random_contacts(rng, int(rng.integers(3, 6)))
        reg = grasp.rotation_centers(p, n, (-1e3, -1e3, 1e3, 1e3))
        free = reg["+"].shape[0] > 0 or reg["-"].shape[0] > 0
        r = grasp.form_closure(p, n)
        if r:
            closed += 1
            assert not free
        elif not free:
            # no centre with area in the box: the free motion is a translation, or its centre
            # is far away or the region is thin; the certificate twist is feasible either way
            assert grasp.feasible_twists(p, n).contains(r.twist)
        if not r and abs(r.twist[0]) > 1e-6:
            # the certificate's rotation centre carries its sign
            centre = np.array([-r.twist[2], r.twist[1]]) / r.twist[0]
            lab = grasp.moment_labels(p, n, centre[None], tol=1e-7)[0]
            assert lab in ("+±" if r.twist[0] > 0 else "-±")
    assert closed > 30


def test_moment_labelling_of_friction_cones_and_force_closure():
    """Labels of the friction-cone edges: force closure <=> no + or - point (section 12.2.2)."""
    rng = np.random.default_rng(3)
    closed = 0
    for _ in range(200):
        p, n = random_contacts(rng, int(rng.integers(2, 4)))
        mu = rng.uniform(0.1, 1.0)
        W, owner = grasp.primitive_wrenches(p, n, mu)
        E = np.vstack([grasp.friction_cone(n[i], mu) for i in range(len(p))])
        P = p[owner]
        assert np.allclose(W[:, 1:], E)
        r = grasp.force_closure(p, n, mu)
        reg = grasp.labelled_regions(P, E, (-1e3, -1e3, 1e3, 1e3))
        if r:
            closed += 1
            assert reg["+"].shape[0] == 0 and reg["-"].shape[0] == 0
        elif abs(r.twist[0]) > 1e-6:
            centre = np.array([-r.twist[2], r.twist[1]]) / r.twist[0]
            lab = grasp.moment_labels(P, E, centre[None], tol=1e-7)[0]
            assert lab in ("+±" if r.twist[0] > 0 else "-±")
    assert closed > 20
