"""Grid planners (book section 10.4) against SciPy's Dijkstra (scipy.sparse.csgraph) on the
same graph built independently in NumPy."""

import itertools

import numpy as np
import pytest
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra as sp_dijkstra

from mrkit.planning import astar, descend, dijkstra, multires_astar, wavefront


def graph(occ, full, wrap=False):
    """The grid's move graph: free cells, moves to free neighbours, Euclidean step costs
    (with `wrap`, every axis wraps around: moves by np.roll)."""
    shape = occ.shape
    idx = np.arange(occ.size).reshape(shape)
    rows, cols, w = [], [], []
    for d in itertools.product((-1, 0, 1), repeat=occ.ndim):
        nz = sum(x != 0 for x in d)
        if nz == 0 or (not full and nz > 1):
            continue
        if wrap:
            dst_idx = np.roll(idx, [-x for x in d], axis=tuple(range(occ.ndim)))
            ok = ~occ & ~occ.ravel()[dst_idx]
            rows.append(idx[ok])
            cols.append(dst_idx[ok])
            w.append(np.full(ok.sum(), np.sqrt(nz)))
            continue
        src = tuple(slice(max(0, -x), s - max(0, x)) for x, s in zip(d, shape))
        dst = tuple(slice(max(0, x), s - max(0, -x)) for x, s in zip(d, shape))
        ok = ~occ[src] & ~occ[dst]
        rows.append(idx[src][ok])
        cols.append(idx[dst][ok])
        w.append(np.full(ok.sum(), np.sqrt(nz)))
    r, c, ww = map(np.concatenate, (rows, cols, w))
    return coo_matrix((ww, (r, c)), shape=(occ.size, occ.size)).tocsr()


def random_grid(rng, shape, p):
    occ = rng.random(shape) < p
    occ.flat[0] = occ.flat[-1] = False
    return occ


@pytest.mark.parametrize("shape", [(30, 40), (9, 10, 11)])
@pytest.mark.parametrize("full", [False, True])
def test_astar_cost_equals_scipy_dijkstra(shape, full):
    rng = np.random.default_rng(len(shape) + 10 * full)
    conn = 3 ** len(shape) - 1 if full else 2 * len(shape)
    found = 0
    for _ in range(10):
        occ = random_grid(rng, shape, 0.3)
        d = sp_dijkstra(graph(occ, full), indices=0)
        start, goal = (0,) * len(shape), tuple(s - 1 for s in shape)
        for h in ["octile", "euclidean", "zero"]:
            r = astar(occ, start, goal, connectivity=conn, heuristic=h)
            if np.isinf(d[-1]):
                assert r.path is None and np.isinf(r.cost)
                continue
            found += 1
            assert r.cost == pytest.approx(d[-1], abs=1e-9)
            # the path itself: free cells, legal moves, step lengths adding up to the cost
            p = r.path
            assert p[0].tolist() == list(start) and p[-1].tolist() == list(goal)
            assert not occ[tuple(p.T)].any()
            steps = np.abs(np.diff(p, axis=0))
            assert steps.max() == 1 and (full or steps.sum(axis=1).max() == 1)
            assert np.sqrt((steps != 0).sum(axis=1)).sum() == pytest.approx(r.cost)
        # the wavefront is Dijkstra from the goal to every cell
        f = wavefront(occ, goal, connectivity=conn)
        dg = sp_dijkstra(graph(occ, full), indices=occ.size - 1)
        dg[occ.ravel()] = np.inf
        np.testing.assert_allclose(f.ravel(), dg, atol=1e-9)
    assert found > 0


def test_no_path_is_a_result_and_bad_cells_are_errors():
    occ = np.zeros((6, 6), bool)
    occ[:, 3] = True
    r = dijkstra(occ, (0, 0), (0, 5))
    assert r.path is None and r.cost == np.inf
    assert descend(occ, wavefront(occ, (0, 5)), (0, 0)) is None
    assert multires_astar(occ, (0, 0), (0, 5)).path is None
    with pytest.raises(ValueError, match="start"):
        astar(occ, (0, 3), (0, 5))
    with pytest.raises(ValueError, match="goal"):
        astar(occ, (0, 0), (0, 9))
    with pytest.raises(ValueError, match="connectivity"):
        astar(occ, (0, 0), (0, 1), connectivity=6)
    with pytest.raises(TypeError, match="occupancy"):
        astar(occ.astype(int), (0, 0), (0, 1))


def test_descending_the_wavefront_is_optimal():
    rng = np.random.default_rng(4)
    occ = random_grid(rng, (25, 25), 0.25)
    f = wavefront(occ, (24, 24))
    if np.isinf(f[0, 0]):
        pytest.skip("unlucky grid")
    p = descend(occ, f, (0, 0))
    steps = np.sqrt((np.diff(p, axis=0) != 0).sum(axis=1))
    assert steps.sum() == pytest.approx(f[0, 0])
    assert steps.sum() == pytest.approx(astar(occ, (0, 0), (24, 24)).cost)


def test_multires_path_stays_free_and_merges_open_ground():
    occ = np.zeros((64, 64), bool)
    occ[10:50, 30:34] = True
    r = multires_astar(occ, (32, 2), (32, 60))
    fine = astar(occ, (32, 2), (32, 60))
    assert r.path is not None and fine.path is not None
    assert len(r.sizes) < occ.size / 10  # far fewer nodes than cells
    # covers the grid exactly once
    assert sum(int(s) ** 2 for s in r.sizes) == 64 * 64
    for a, b in zip(r.path[:-1], r.path[1:]):
        for t in np.linspace(0, 1, 200):
            x = a + t * (b - a)
            cells = {
                (int(np.floor(x[0] + dx + 0.5)), int(np.floor(x[1] + dy + 0.5)))
                for dx in (-1e-9, 1e-9)
                for dy in (-1e-9, 1e-9)
            }
            assert any(not occ[c] for c in cells if 0 <= c[0] < 64 and 0 <= c[1] < 64)
    # at least the straight-line distance
    assert r.cost >= np.hypot(0, 58) - 1e-9


def test_wrapped_axes_match_scipy_on_a_torus():
    """A C-space grid of a 2R arm wraps in both joints: A* with wrap= against SciPy on the
    torus graph, and the obstacle image of the book's figure planned on."""
    from mrkit.planning import PlanarArm, obstacle_image

    arm = PlanarArm(
        [1.0, 1.0],
        [
            [(1.2, 0.3), (1.8, 0.3), (1.8, 0.9), (1.2, 0.9)],
            [(-1.5, -1.0), (-0.6, -1.4), (-0.9, -0.4)],
        ],
    )
    occ = obstacle_image(arm, shape=(48, 48))
    free = np.argwhere(~occ)
    rng = np.random.default_rng(1)
    for full, conn in [(False, 4), (True, 8)]:
        gr = graph(occ, full, wrap=True)
        for _ in range(5):
            s, g = free[rng.choice(len(free), 2, replace=False)]
            d = sp_dijkstra(gr, indices=np.ravel_multi_index(s, occ.shape))
            want = d[np.ravel_multi_index(g, occ.shape)]
            r = astar(occ, s, g, connectivity=conn, wrap=True)
            assert (r.cost == pytest.approx(want)) if np.isfinite(want) else r.path is None
            flat = astar(occ, s, g, connectivity=conn)
            assert r.cost <= flat.cost + 1e-12
    with pytest.raises(ValueError, match="wrap"):
        astar(occ, (0, 0), (1, 1), wrap=[True, True, True])
