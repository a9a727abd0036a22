//! Grid methods (book section 10.4): A* and Dijkstra on n-dimensional occupancy grids,
//! wavefront navigation functions, and A* on a multi-resolution (2ⁿ-tree) decomposition.
//!
//! A grid is row-major (the last axis fastest, NumPy's C order); `true` marks a blocked cell.
//! A move goes to one of the 2n face neighbours ([`Connectivity::Faces`]) or of all 3ⁿ − 1
//! neighbours ([`Connectivity::Full`], diagonal moves allowed between blocked cells that share a
//! corner) and costs its Euclidean length `√(number of changed coordinates)`.

use std::collections::{BinaryHeap, HashMap};

use crate::error::{MrError, Result};

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Connectivity {
    /// 2n neighbours (4 in the plane).
    Faces,
    /// 3ⁿ − 1 neighbours (8 in the plane).
    Full,
}

/// The cost-to-goal estimate of A*.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Heuristic {
    /// None: Dijkstra's algorithm.
    Zero,
    /// Straight-line distance: admissible for both connectivities.
    Euclidean,
    /// The exact cost on an empty grid: Manhattan distance for face moves; for full moves
    /// `Σ_k (√k − √(k−1)) δ_(k)` with `δ_(1) ≥ δ_(2) ≥ …` the sorted coordinate differences
    /// (the octile distance in the plane). Admissible and consistent; the tightest of the three.
    Octile,
}

/// A grid: its shape, row-major blocked flags, and which axes wrap around (the C-space grid
/// of a revolute joint: cell `n − 1` neighbours cell 0).
pub struct Grid<'a> {
    shape: &'a [usize],
    blocked: &'a [bool],
    strides: Vec<usize>,
    wrap: Vec<bool>,
}

/// A path of cells with its cost and the number of cells A* expanded.
#[derive(Clone, Debug, PartialEq)]
pub struct GridPath {
    pub cells: Vec<Vec<usize>>,
    pub cost: f64,
    pub expanded: usize,
}

#[derive(PartialEq)]
struct Open(f64, f64, usize); // f, g, index: smallest f first, then largest g
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.0.total_cmp(&self.0)
            .then(self.1.total_cmp(&o.1))
            .then(o.2.cmp(&self.2))
    }
}

impl<'a> Grid<'a> {
    pub fn new(shape: &'a [usize], blocked: &'a [bool]) -> Result<Self> {
        if shape.is_empty() || shape.contains(&0) {
            return Err(MrError::invalid(
                "occupancy",
                format!("expected a non-empty grid, got shape {shape:?}"),
            ));
        }
        if shape.len() > 12 {
            return Err(MrError::invalid(
                "occupancy",
                "grids of more than 12 dimensions are not supported",
            ));
        }
        let n: usize = shape.iter().product();
        if n != blocked.len() {
            return Err(MrError::invalid(
                "occupancy",
                "the cells do not match the shape",
            ));
        }
        let mut strides = vec![1; shape.len()];
        for i in (0..shape.len() - 1).rev() {
            strides[i] = strides[i + 1] * shape[i + 1];
        }
        Ok(Grid {
            shape,
            blocked,
            strides,
            wrap: vec![false; shape.len()],
        })
    }

    /// The same grid with the flagged axes wrapping around (an axis of fewer than 3 cells
    /// cannot wrap: its neighbours would repeat).
    pub fn wrapping(mut self, wrap: &[bool]) -> Result<Self> {
        if wrap.is_empty() {
            return Ok(self);
        }
        if wrap.len() != self.shape.len() {
            return Err(MrError::shape(
                "wrap",
                format!("({},)", self.shape.len()),
                format!("({},)", wrap.len()),
            ));
        }
        if wrap.iter().zip(self.shape).any(|(&w, &n)| w && n < 3) {
            return Err(MrError::invalid(
                "wrap",
                "a wrapped axis needs at least 3 cells",
            ));
        }
        self.wrap = wrap.to_vec();
        Ok(self)
    }

    pub fn index(&self, arg: &str, cell: &[usize]) -> Result<usize> {
        if cell.len() != self.shape.len() || cell.iter().zip(self.shape).any(|(c, n)| c >= n) {
            return Err(MrError::invalid(
                arg,
                format!(
                    "{cell:?} is not a cell of the grid of shape {:?}",
                    self.shape
                ),
            ));
        }
        Ok(cell.iter().zip(&self.strides).map(|(c, s)| c * s).sum())
    }

    pub fn cell(&self, mut i: usize) -> Vec<usize> {
        self.strides
            .iter()
            .map(|s| {
                let c = i / s;
                i %= s;
                c
            })
            .collect()
    }

    /// The neighbour offsets of a connectivity: (per-axis offsets, step length).
    fn moves(&self, c: Connectivity) -> Vec<(Vec<i64>, f64)> {
        let n = self.shape.len();
        let mut out = vec![];
        for code in 0..3usize.pow(n as u32) {
            let mut k = code;
            let d: Vec<i64> = (0..n)
                .map(|_| {
                    let x = (k % 3) as i64 - 1;
                    k /= 3;
                    x
                })
                .collect();
            let nz = d.iter().filter(|&&x| x != 0).count();
            if nz == 0 || (c == Connectivity::Faces && nz > 1) {
                continue;
            }
            out.push((d, (nz as f64).sqrt()));
        }
        out
    }

    /// The free neighbours of cell index `i` with their step lengths.
    fn neighbours<'m>(
        &'m self,
        i: usize,
        moves: &'m [(Vec<i64>, f64)],
    ) -> impl Iterator<Item = (usize, f64)> + 'm {
        let c = self.cell(i);
        moves.iter().filter_map(move |(d, w)| {
            let mut j = 0usize;
            for k in 0..c.len() {
                let n = self.shape[k] as i64;
                let mut x = c[k] as i64 + d[k];
                if self.wrap[k] {
                    x = x.rem_euclid(n);
                } else if x < 0 || x >= n {
                    return None;
                }
                j += x as usize * self.strides[k];
            }
            (!self.blocked[j]).then_some((j, *w))
        })
    }

    fn heuristic(&self, h: Heuristic, c: Connectivity, a: &[usize], b: &[usize]) -> f64 {
        // per-axis differences, the short way round on wrapped axes
        let mut d: Vec<f64> = (0..a.len())
            .map(|k| {
                let d = (a[k] as f64 - b[k] as f64).abs();
                if self.wrap[k] {
                    d.min(self.shape[k] as f64 - d)
                } else {
                    d
                }
            })
            .collect();
        match (h, c) {
            (Heuristic::Zero, _) => 0.0,
            (Heuristic::Euclidean, _) => d.iter().map(|x| x * x).sum::<f64>().sqrt(),
            (Heuristic::Octile, Connectivity::Faces) => d.iter().sum(),
            (Heuristic::Octile, Connectivity::Full) => {
                d.sort_by(|x, y| y.total_cmp(x));
                d.iter()
                    .enumerate()
                    .map(|(k, x)| (((k + 1) as f64).sqrt() - (k as f64).sqrt()) * x)
                    .sum()
            }
        }
    }
}

/// A* from `start` to `goal` (Dijkstra with [`Heuristic::Zero`]); `None` when the goal cannot be
/// reached. A blocked start or goal is an error naming it.
pub fn astar(
    grid: &Grid<'_>,
    start: &[usize],
    goal: &[usize],
    c: Connectivity,
    h: Heuristic,
) -> Result<Option<GridPath>> {
    let s = grid.index("start", start)?;
    let g = grid.index("goal", goal)?;
    for (arg, i) in [("start", s), ("goal", g)] {
        if grid.blocked[i] {
            return Err(MrError::invalid(
                arg,
                format!("cell {:?} is blocked", grid.cell(i)),
            ));
        }
    }
    let moves = grid.moves(c);
    let n = grid.blocked.len();
    let mut cost = vec![f64::INFINITY; n];
    let mut prev = vec![usize::MAX; n];
    let mut closed = vec![false; n];
    cost[s] = 0.0;
    let mut open = BinaryHeap::from([Open(grid.heuristic(h, c, start, goal), 0.0, s)]);
    let mut expanded = 0;
    while let Some(Open(_, gc, i)) = open.pop() {
        if closed[i] || gc > cost[i] {
            continue;
        }
        closed[i] = true;
        expanded += 1;
        if i == g {
            let mut v = vec![i];
            while prev[*v.last().unwrap()] != usize::MAX {
                v.push(prev[*v.last().unwrap()]);
            }
            v.reverse();
            return Ok(Some(GridPath {
                cells: v.into_iter().map(|k| grid.cell(k)).collect(),
                cost: cost[g],
                expanded,
            }));
        }
        for (j, w) in grid.neighbours(i, &moves) {
            let nc = gc + w;
            if nc < cost[j] && !closed[j] {
                cost[j] = nc;
                prev[j] = i;
                open.push(Open(nc + grid.heuristic(h, c, &grid.cell(j), goal), nc, j));
            }
        }
    }
    Ok(None)
}

/// The wavefront (Dijkstra from the goal over the whole grid): every free cell's cost to the
/// goal, `inf` for blocked and unreachable cells. It is a navigation function on the grid
/// (section 10.6): its only local minimum is the goal.
pub fn wavefront(grid: &Grid<'_>, goal: &[usize], c: Connectivity) -> Result<Vec<f64>> {
    let g = grid.index("goal", goal)?;
    if grid.blocked[g] {
        return Err(MrError::invalid(
            "goal",
            format!("cell {goal:?} is blocked"),
        ));
    }
    let moves = grid.moves(c);
    let mut cost = vec![f64::INFINITY; grid.blocked.len()];
    cost[g] = 0.0;
    let mut open = BinaryHeap::from([Open(0.0, 0.0, g)]);
    while let Some(Open(d, _, i)) = open.pop() {
        if d > cost[i] {
            continue;
        }
        for (j, w) in grid.neighbours(i, &moves) {
            if d + w < cost[j] {
                cost[j] = d + w;
                open.push(Open(d + w, 0.0, j));
            }
        }
    }
    Ok(cost)
}

/// Follow a navigation function downhill from `start`: each step goes to the neighbour
/// minimising step length + field value, which on a wavefront field is an optimal path.
/// `None` when the start is unreachable (infinite field).
pub fn descend(
    grid: &Grid<'_>,
    field: &[f64],
    start: &[usize],
    c: Connectivity,
) -> Result<Option<Vec<Vec<usize>>>> {
    let mut i = grid.index("start", start)?;
    if field.len() != grid.blocked.len() {
        return Err(MrError::invalid("field", "one value per cell expected"));
    }
    if !field[i].is_finite() {
        return Ok(None);
    }
    let moves = grid.moves(c);
    let mut path = vec![grid.cell(i)];
    while field[i] > 0.0 {
        let next = grid
            .neighbours(i, &moves)
            .map(|(j, w)| (j, w + field[j]))
            .min_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        match next {
            Some((j, _)) if field[j] < field[i] => i = j,
            _ => return Ok(None), // a local minimum: not a navigation function
        }
        path.push(grid.cell(i));
        if path.len() > grid.blocked.len() {
            return Ok(None);
        }
    }
    Ok(Some(path))
}

/// One leaf of a multi-resolution decomposition: the cube of cells `lo + [0, size)ⁿ`.
#[derive(Clone, Debug, PartialEq)]
pub struct Leaf {
    pub lo: Vec<usize>,
    pub size: usize,
    pub free: bool,
}

/// A path through a multi-resolution decomposition: points in cell coordinates (cell `c`'s
/// centre at `c`), its length, and the decomposition.
#[derive(Clone, Debug)]
pub struct MultiResPath {
    pub points: Option<Vec<Vec<f64>>>,
    pub cost: f64,
    pub leaves: Vec<Leaf>,
}

/// A* on the 2ⁿ-tree (quadtree in the plane, section 10.4) of the grid: cubes of cells
/// that are all free or all blocked are kept whole and mixed ones split, so large free regions
/// are single nodes. Adjacent free leaves are joined through the centre of their common face
/// (or edge, or corner for full connectivity), so the path's straight pieces stay inside free
/// leaves. Its pieces run at any angle, so it may be shorter than the fine grid's optimum on
/// open ground and longer near obstacles (coarse leaves force detours through their centres).
pub fn multires_astar(
    grid: &Grid<'_>,
    start: &[usize],
    goal: &[usize],
    c: Connectivity,
) -> Result<MultiResPath> {
    let s = grid.index("start", start)?;
    let g = grid.index("goal", goal)?;
    for (arg, i) in [("start", s), ("goal", g)] {
        if grid.blocked[i] {
            return Err(MrError::invalid(
                arg,
                format!("cell {:?} is blocked", grid.cell(i)),
            ));
        }
    }
    if grid.wrap.iter().any(|&w| w) {
        return Err(MrError::invalid(
            "wrap",
            "the multi-resolution planner does not wrap axes",
        ));
    }
    let n = grid.shape.len();
    let side = grid.shape.iter().max().unwrap().next_power_of_two();
    let mut leaves: Vec<Leaf> = vec![];
    let mut owner = vec![usize::MAX; grid.blocked.len()];
    // 0 free, 1 blocked, 2 mixed
    fn build(
        grid: &Grid<'_>,
        lo: Vec<usize>,
        size: usize,
        leaves: &mut Vec<Leaf>,
        owner: &mut [usize],
        emit: bool,
    ) -> u8 {
        let n = lo.len();
        let state = if size == 1 {
            if lo.iter().zip(grid.shape).any(|(a, b)| a >= b) {
                1
            } else {
                grid.blocked[grid.index("", &lo).unwrap()] as u8
            }
        } else {
            let h = size / 2;
            let mut kids = vec![];
            for code in 0..(1usize << n) {
                let l: Vec<usize> = (0..n).map(|k| lo[k] + h * ((code >> k) & 1)).collect();
                kids.push((l.clone(), build(grid, l, h, leaves, owner, false)));
            }
            if kids.iter().all(|k| k.1 == 0) {
                0
            } else if kids.iter().all(|k| k.1 == 1) {
                1
            } else {
                for (l, st) in kids {
                    if st < 2 {
                        emit_leaf(grid, l, h, st == 0, leaves, owner);
                    }
                }
                2
            }
        };
        if emit && state < 2 {
            emit_leaf(grid, lo, size, state == 0, leaves, owner);
        }
        state
    }
    fn emit_leaf(
        grid: &Grid<'_>,
        lo: Vec<usize>,
        size: usize,
        free: bool,
        leaves: &mut Vec<Leaf>,
        owner: &mut [usize],
    ) {
        let id = leaves.len();
        let n = lo.len();
        for code in 0..size.pow(n as u32) {
            let mut k = code;
            let cell: Vec<usize> = (0..n)
                .map(|a| {
                    let x = lo[a] + k % size;
                    k /= size;
                    x
                })
                .collect();
            if cell.iter().zip(grid.shape).all(|(a, b)| a < b) {
                owner[grid.index("", &cell).unwrap()] = id;
            }
        }
        leaves.push(Leaf { lo, size, free });
    }
    build(grid, vec![0; n], side, &mut leaves, &mut owner, true);

    // adjacency between free leaves, through the centre of their shared boundary
    let moves = grid.moves(c);
    let mut adj: Vec<Vec<(usize, f64, Vec<f64>)>> = vec![vec![]; leaves.len()];
    let mut seen: HashMap<(usize, usize), ()> = HashMap::new();
    let centre = |l: &Leaf| -> Vec<f64> {
        l.lo.iter()
            .map(|&x| x as f64 + (l.size as f64 - 1.0) / 2.0)
            .collect()
    };
    for i in 0..grid.blocked.len() {
        if grid.blocked[i] {
            continue;
        }
        for (j, _) in grid.neighbours(i, &moves) {
            let (a, b) = (owner[i], owner[j]);
            if a == b || seen.insert((a.min(b), a.max(b)), ()).is_some() {
                continue;
            }
            let (la, lb) = (&leaves[a], &leaves[b]);
            let m: Vec<f64> = (0..n)
                .map(|k| {
                    let lo = la.lo[k].max(lb.lo[k]) as f64 - 0.5;
                    let hi = (la.lo[k] + la.size).min(lb.lo[k] + lb.size) as f64 - 0.5;
                    0.5 * (lo + hi)
                })
                .collect();
            let d = |p: &[f64], q: &[f64]| {
                p.iter()
                    .zip(q)
                    .map(|(x, y)| (x - y).powi(2))
                    .sum::<f64>()
                    .sqrt()
            };
            let w = d(&centre(la), &m) + d(&m, &centre(lb));
            adj[a].push((b, w, m.clone()));
            adj[b].push((a, w, m));
        }
    }
    let (ls, lg) = (owner[s], owner[g]);
    let sc: Vec<f64> = start.iter().map(|&x| x as f64).collect();
    let gc: Vec<f64> = goal.iter().map(|&x| x as f64).collect();
    let dist = |p: &[f64], q: &[f64]| {
        p.iter()
            .zip(q)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let mut cost = vec![f64::INFINITY; leaves.len()];
    let mut prev: Vec<Option<(usize, Vec<f64>)>> = vec![None; leaves.len()];
    cost[ls] = 0.0;
    let mut open = BinaryHeap::from([Open(dist(&centre(&leaves[ls]), &gc), 0.0, ls)]);
    let mut found = ls == lg;
    while let Some(Open(_, d, i)) = open.pop() {
        if d > cost[i] {
            continue;
        }
        if i == lg {
            found = true;
            break;
        }
        for (j, w, m) in &adj[i] {
            if d + w < cost[*j] {
                cost[*j] = d + w;
                prev[*j] = Some((i, m.clone()));
                open.push(Open(d + w + dist(&centre(&leaves[*j]), &gc), d + w, *j));
            }
        }
    }
    let mut points = None;
    let mut total = f64::INFINITY;
    if found {
        // goal cell, then back through the leaves' centres and shared boundaries
        let mut v = vec![gc.clone()];
        let mut k = lg;
        while let Some((p, m)) = &prev[k] {
            if k != lg {
                v.push(centre(&leaves[k]));
            }
            v.push(m.clone());
            k = *p;
        }
        v.push(sc.clone());
        v.reverse();
        v.dedup();
        total = v.windows(2).map(|w| dist(&w[0], &w[1])).sum();
        points = Some(v);
    }
    Ok(MultiResPath {
        points,
        cost: total,
        leaves,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::rng::Rng;

    fn random(shape: &[usize], p: f64, seed: u64) -> Vec<bool> {
        let mut r = Rng::new(seed);
        (0..shape.iter().product())
            .map(|_| r.uniform() < p)
            .collect()
    }

    #[test]
    fn heuristics_agree_with_dijkstra() {
        for seed in 0..20 {
            let shape = [17, 23];
            let mut b = random(&shape, 0.3, seed);
            b[0] = false;
            *b.last_mut().unwrap() = false;
            let g = Grid::new(&shape, &b).unwrap();
            for c in [Connectivity::Faces, Connectivity::Full] {
                let d = astar(&g, &[0, 0], &[16, 22], c, Heuristic::Zero).unwrap();
                for h in [Heuristic::Euclidean, Heuristic::Octile] {
                    let a = astar(&g, &[0, 0], &[16, 22], c, h).unwrap();
                    match (&d, &a) {
                        (Some(d), Some(a)) => {
                            assert!((d.cost - a.cost).abs() < 1e-9);
                            assert!(a.expanded <= d.expanded);
                        }
                        (None, None) => {}
                        _ => panic!("A* and Dijkstra disagree on reachability"),
                    }
                }
                let f = wavefront(&g, &[16, 22], c).unwrap();
                match &d {
                    Some(d) => {
                        assert!((f[0] - d.cost).abs() < 1e-9);
                        let p = descend(&g, &f, &[0, 0], c).unwrap().unwrap();
                        assert_eq!(p.last().unwrap(), &vec![16, 22]);
                    }
                    None => assert!(f[0].is_infinite()),
                }
                let m = multires_astar(&g, &[0, 0], &[16, 22], c).unwrap();
                match &d {
                    Some(_) => {
                        let p = m.points.as_ref().unwrap();
                        // every point of every piece lies in a free cell (or on its boundary)
                        for w in p.windows(2) {
                            for k in 0..=100 {
                                let t = k as f64 / 100.0;
                                let x: Vec<f64> =
                                    (0..2).map(|a| w[0][a] + t * (w[1][a] - w[0][a])).collect();
                                let free = |dx: f64, dy: f64| {
                                    let (i, j) = ((x[0] + dx).round(), (x[1] + dy).round());
                                    i >= 0.0
                                        && j >= 0.0
                                        && i < 17.0
                                        && j < 23.0
                                        && !b[i as usize * 23 + j as usize]
                                };
                                let e = 1e-9;
                                assert!(
                                    free(e, e) || free(-e, e) || free(e, -e) || free(-e, -e),
                                    "{x:?}"
                                );
                            }
                        }
                    }
                    None => assert!(m.points.is_none()),
                }
            }
        }
    }

    #[test]
    fn empty_grid_costs_are_closed_form() {
        let shape = [5, 6, 7];
        let b = vec![false; 210];
        let g = Grid::new(&shape, &b).unwrap();
        let p = astar(
            &g,
            &[0, 0, 0],
            &[4, 2, 6],
            Connectivity::Full,
            Heuristic::Octile,
        )
        .unwrap()
        .unwrap();
        // sorted differences 6, 4, 2: 2 √3 + 2 √2 + 2
        assert!((p.cost - (2.0 * 3f64.sqrt() + 2.0 * 2f64.sqrt() + 2.0)).abs() < 1e-12);
        let p = astar(
            &g,
            &[0, 0, 0],
            &[4, 2, 6],
            Connectivity::Faces,
            Heuristic::Octile,
        )
        .unwrap()
        .unwrap();
        assert_eq!(p.cost, 12.0);
        assert_eq!(p.cells.len(), 13);
        // a 5×6×7 grid pads to 8³ with blocked cells outside: many leaves; an 8³ grid is one
        let m = multires_astar(&g, &[0, 0, 0], &[4, 2, 6], Connectivity::Full).unwrap();
        assert!(m.leaves.len() > 1 && m.points.is_some());
        let (shape, b) = ([8, 8, 8], vec![false; 512]);
        let m = multires_astar(
            &Grid::new(&shape, &b).unwrap(),
            &[0, 0, 0],
            &[7, 2, 6],
            Connectivity::Full,
        )
        .unwrap();
        assert_eq!(m.leaves.len(), 1);
        assert!((m.cost - (49.0f64 + 4.0 + 36.0).sqrt()).abs() < 1e-12);
    }

    #[test]
    fn wrapped_axes_go_round() {
        // a wall across the middle column: the way from column 1 to 8 is round the edge
        let shape = [6, 10];
        let mut b = vec![false; 60];
        for i in 0..6 {
            b[i * 10 + 5] = true;
        }
        let g = Grid::new(&shape, &b)
            .unwrap()
            .wrapping(&[false, true])
            .unwrap();
        let p = astar(&g, &[2, 1], &[2, 8], Connectivity::Faces, Heuristic::Octile)
            .unwrap()
            .unwrap();
        assert_eq!(p.cost, 3.0); // 1 → 0 → 9 → 8
        let f = wavefront(&g, &[2, 8], Connectivity::Faces).unwrap();
        assert_eq!(f[2 * 10 + 1], 3.0);
        assert!(Grid::new(&shape, &b).unwrap().wrapping(&[true]).is_err());
    }

    #[test]
    fn walls_block() {
        let shape = [5, 5];
        let mut b = vec![false; 25];
        for i in 0..5 {
            b[i * 5 + 2] = true;
        }
        let g = Grid::new(&shape, &b).unwrap();
        assert!(
            astar(&g, &[0, 0], &[0, 4], Connectivity::Full, Heuristic::Octile)
                .unwrap()
                .is_none()
        );
        assert!(astar(&g, &[0, 2], &[0, 4], Connectivity::Full, Heuristic::Octile).is_err());
        assert!(
            multires_astar(&g, &[0, 0], &[0, 4], Connectivity::Full)
                .unwrap()
                .points
                .is_none()
        );
    }
}
