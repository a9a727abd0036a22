//! Nearest-neighbour search in a [`CSpace`]: an incremental k-d tree whose metric is the
//! C-space distance, wrapped coordinates included.
//!
//! Points are added one at a time (a growing tree or roadmap) and never removed. Each node
//! splits on coordinate `depth mod n`; a subtree is skipped when the distance from the query
//! to its half-space already exceeds the current bound. On a wrapped coordinate the half-space
//! `x ≥ s` is the arc `[s, hi)`, whose distance from `q < s` is `min(s − q, q − lo)` (the way
//! round through `lo ≡ hi`), which keeps the bound a true lower bound on the circle.
//!
//! Why not a crate such as `kiddo`: its trees fix the dimension at compile time (one
//! monomorphised planner per dimension) and have no metric for coordinates on a circle.

use std::collections::BinaryHeap;

use super::space::CSpace;

const NONE: u32 = u32::MAX;

/// Squared distance with its index, ordered by distance then index (deterministic ties).
#[derive(Clone, Copy, PartialEq)]
struct Cand(f64, usize);
impl Eq for Cand {}
impl PartialOrd for Cand {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cand {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(self.1.cmp(&o.1))
    }
}

/// A k-d tree of configurations (stored normalized) under the metric of a [`CSpace`].
#[derive(Clone, Debug)]
pub struct KdTree {
    space: CSpace,
    points: Vec<f64>,
    left: Vec<u32>,
    right: Vec<u32>,
}

impl KdTree {
    pub fn new(space: &CSpace) -> Self {
        KdTree {
            space: space.clone(),
            points: vec![],
            left: vec![],
            right: vec![],
        }
    }

    pub fn len(&self) -> usize {
        self.left.len()
    }
    pub fn is_empty(&self) -> bool {
        self.left.is_empty()
    }

    /// The stored (normalized) point `i`.
    pub fn point(&self, i: usize) -> &[f64] {
        let n = self.space.dim();
        &self.points[i * n..(i + 1) * n]
    }

    /// Add `q`; returns its index (insertion order).
    pub fn insert(&mut self, q: &[f64]) -> usize {
        let n = self.space.dim();
        let mut q = q.to_vec();
        self.space.normalize(&mut q);
        let id = self.len();
        self.points.extend_from_slice(&q);
        self.left.push(NONE);
        self.right.push(NONE);
        if id == 0 {
            return 0;
        }
        let (mut node, mut depth) = (0usize, 0usize);
        loop {
            let d = depth % n;
            let slot = if q[d] < self.points[node * n + d] {
                &mut self.left[node]
            } else {
                &mut self.right[node]
            };
            if *slot == NONE {
                *slot = id as u32;
                return id;
            }
            node = *slot as usize;
            depth += 1;
        }
    }

    fn dist2(&self, q: &[f64], i: usize) -> f64 {
        let p = self.point(i);
        (0..q.len())
            .map(|d| self.space.diff1(d, q[d], p[d]).powi(2))
            .sum()
    }

    /// Distance from `q` to the far half-space of the split `x_d = s`.
    fn plane(&self, d: usize, q: f64, s: f64) -> f64 {
        let lin = (q - s).abs();
        if self.space.wrapped()[d] {
            let round = if q < s {
                q - self.space.lower()[d]
            } else {
                self.space.upper()[d] - q
            };
            lin.min(round.max(0.0))
        } else {
            lin
        }
    }

    /// Visit the tree near-side first; `offer(i, d²)` returns the current squared bound.
    fn search(&self, q: &[f64], mut offer: impl FnMut(usize, f64) -> f64) {
        if self.is_empty() {
            return;
        }
        let n = self.space.dim();
        let mut q = q.to_vec();
        self.space.normalize(&mut q);
        let mut bound = f64::INFINITY;
        let mut stack = vec![(0usize, 0usize, 0.0f64)];
        while let Some((node, depth, lb2)) = stack.pop() {
            if lb2 > bound {
                continue;
            }
            bound = offer(node, self.dist2(&q, node));
            let d = depth % n;
            let s = self.points[node * n + d];
            let (near, far) = if q[d] < s {
                (self.left[node], self.right[node])
            } else {
                (self.right[node], self.left[node])
            };
            if far != NONE {
                let p = self.plane(d, q[d], s);
                if p * p <= bound {
                    stack.push((far as usize, depth + 1, p * p));
                }
            }
            if near != NONE {
                stack.push((near as usize, depth + 1, 0.0));
            }
        }
    }

    /// The nearest stored point and its distance.
    pub fn nearest(&self, q: &[f64]) -> Option<(usize, f64)> {
        let mut best = Cand(f64::INFINITY, usize::MAX);
        self.search(q, |i, d2| {
            if Cand(d2, i) < best {
                best = Cand(d2, i);
            }
            best.0
        });
        (best.1 != usize::MAX).then(|| (best.1, best.0.sqrt()))
    }

    /// The `k` nearest stored points, nearest first.
    pub fn k_nearest(&self, q: &[f64], k: usize) -> Vec<(usize, f64)> {
        if k == 0 {
            return vec![];
        }
        let mut heap: BinaryHeap<Cand> = BinaryHeap::with_capacity(k + 1);
        self.search(q, |i, d2| {
            if heap.len() < k {
                heap.push(Cand(d2, i));
            } else if Cand(d2, i) < *heap.peek().unwrap() {
                heap.pop();
                heap.push(Cand(d2, i));
            }
            if heap.len() < k {
                f64::INFINITY
            } else {
                heap.peek().unwrap().0
            }
        });
        let mut v: Vec<Cand> = heap.into_vec();
        v.sort();
        v.into_iter().map(|c| (c.1, c.0.sqrt())).collect()
    }

    /// Every stored point within distance `r`, nearest first.
    pub fn within(&self, q: &[f64], r: f64) -> Vec<(usize, f64)> {
        let r2 = r * r;
        let mut v = vec![];
        self.search(q, |i, d2| {
            if d2 <= r2 {
                v.push(Cand(d2, i));
            }
            r2
        });
        v.sort();
        v.into_iter().map(|c| (c.1, c.0.sqrt())).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planning::rng::Rng;
    use std::f64::consts::PI;

    fn brute(t: &KdTree, s: &CSpace, q: &[f64]) -> Vec<(usize, f64)> {
        let mut v: Vec<(usize, f64)> = (0..t.len())
            .map(|i| (i, s.distance(q, t.point(i))))
            .collect();
        v.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
        v
    }

    #[test]
    fn queries_match_brute_force_with_wrapped_coordinates() {
        for wrapped in [vec![false, false, false], vec![true, false, true]] {
            let s = CSpace::new(vec![-PI, -1.0, -PI], vec![PI, 1.0, PI], wrapped).unwrap();
            let mut rng = Rng::new(3);
            let mut t = KdTree::new(&s);
            for _ in 0..2000 {
                t.insert(&s.sample(&mut rng));
            }
            for _ in 0..200 {
                let q = s.sample(&mut rng);
                let b = brute(&t, &s, &q);
                let (i, d) = t.nearest(&q).unwrap();
                assert!((d - b[0].1).abs() < 1e-12 && i == b[0].0);
                let k = t.k_nearest(&q, 7);
                assert_eq!(
                    k.iter().map(|x| x.0).collect::<Vec<_>>(),
                    b[..7].iter().map(|x| x.0).collect::<Vec<_>>()
                );
                let r = t.within(&q, 0.5);
                let want: Vec<usize> = b.iter().take_while(|x| x.1 <= 0.5).map(|x| x.0).collect();
                assert_eq!(r.iter().map(|x| x.0).collect::<Vec<_>>(), want);
            }
        }
    }
}
