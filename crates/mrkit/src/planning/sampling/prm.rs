//! Probabilistic roadmaps (book section 10.5.2, Algorithm 10.4): PRM and PRM*, with k-nearest
//! or radius neighbourhoods, searched by Dijkstra.

use std::collections::BinaryHeap;

use super::{Clock, Options, Plan, Problem, setup, unit_ball};
use crate::error::{MrError, Result};
use crate::planning::nn::KdTree;
use crate::planning::space::CSpace;

/// How a new node chooses the nodes it tries to connect to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Connect {
    /// The `k` nearest.
    K(usize),
    /// All within a fixed radius.
    Radius(f64),
    /// `k(n) = ⌈e (1 + 1/d) ln n⌉`, the asymptotically optimal k-nearest rule (PRM*, RRT*).
    KStar,
    /// `r(n) = γ (ln n / n)^{1/d}`, `γ = 2 (1 + 1/d)^{1/d} (μ(C)/ζ_d)^{1/d}` (μ(C) the C-space
    /// volume, an upper bound on the free volume), capped at the step `range` for RRT*.
    RadiusStar,
}

impl Connect {
    pub(crate) fn check(&self) -> Result<()> {
        match *self {
            Connect::K(0) => Err(MrError::invalid("k", "expected at least 1 neighbour")),
            Connect::Radius(r) if !(r > 0.0) || !r.is_finite() => Err(MrError::invalid(
                "radius",
                format!("expected a positive radius, got {r}"),
            )),
            _ => Ok(()),
        }
    }
}

/// The neighbours of `q` in `kd` when the structure will hold `n` nodes.
pub(crate) fn neighbours(
    kd: &KdTree,
    space: &CSpace,
    q: &[f64],
    n: usize,
    c: Connect,
    cap: f64,
) -> Vec<(usize, f64)> {
    let d = space.dim() as f64;
    let ln = (n.max(2) as f64).ln();
    match c {
        Connect::K(k) => kd.k_nearest(q, k),
        Connect::Radius(r) => kd.within(q, r),
        Connect::KStar => kd.k_nearest(
            q,
            (std::f64::consts::E * (1.0 + 1.0 / d) * ln).ceil() as usize,
        ),
        Connect::RadiusStar => {
            let gamma = 2.0
                * (1.0 + 1.0 / d).powf(1.0 / d)
                * (space.volume() / unit_ball(space.dim())).powf(1.0 / d);
            kd.within(q, (gamma * (ln / n as f64).powf(1.0 / d)).min(cap))
        }
    }
}

struct Roadmap {
    kd: KdTree,
    adj: Vec<Vec<(usize, f64)>>,
    comp: Vec<usize>, // union-find parents
}

impl Roadmap {
    fn find(&mut self, mut i: usize) -> usize {
        while self.comp[i] != i {
            self.comp[i] = self.comp[self.comp[i]];
            i = self.comp[i];
        }
        i
    }

    /// Add a free milestone and the free edges to its neighbours.
    fn add(&mut self, p: &Problem<'_>, q: &[f64], c: Connect) {
        let nb = neighbours(&self.kd, p.space, q, self.kd.len() + 1, c, f64::INFINITY);
        let id = self.kd.insert(q);
        self.adj.push(vec![]);
        self.comp.push(id);
        for (j, dj) in nb {
            if p.motion(self.kd.point(j), q) {
                self.adj[id].push((j, dj));
                self.adj[j].push((id, dj));
                let (a, b) = (self.find(id), self.find(j));
                self.comp[a] = b;
            }
        }
    }

    /// Dijkstra from node 0 to the cheapest of the nodes `goals`: (node list, cost).
    fn shortest(&self, goals: std::ops::Range<usize>) -> Option<(Vec<usize>, f64)> {
        #[derive(PartialEq)]
        struct E(f64, usize);
        impl Eq for E {}
        impl PartialOrd for E {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for E {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
            }
        }
        let n = self.adj.len();
        let mut dist = vec![f64::INFINITY; n];
        let mut prev = vec![usize::MAX; n];
        let mut heap = BinaryHeap::from([E(0.0, 0)]);
        dist[0] = 0.0;
        while let Some(E(d, i)) = heap.pop() {
            if d > dist[i] {
                continue;
            }
            if goals.contains(&i) {
                let mut v = vec![i];
                while prev[*v.last().unwrap()] != usize::MAX {
                    v.push(prev[*v.last().unwrap()]);
                }
                v.reverse();
                return Some((v, d));
            }
            for &(j, w) in &self.adj[i] {
                if d + w < dist[j] {
                    dist[j] = d + w;
                    prev[j] = i;
                    heap.push(E(d + w, j));
                }
            }
        }
        None
    }
}

/// PRM / PRM*: the start and goals are the first milestones, then free uniform samples, each
/// connected to its neighbours by free straight edges. With `until_solved` (classic PRM) the
/// roadmap stops growing as soon as the start and a goal share a component; otherwise (PRM*)
/// it grows for the whole budget. The path is the roadmap's shortest.
pub fn prm(p: &Problem<'_>, o: &Options, connect: Connect, until_solved: bool) -> Result<Plan> {
    let (_, mut rng) = setup(p, o)?;
    connect.check()?;
    let mut clock = Clock::start(o.budget)?;
    let mut r = Roadmap {
        kd: KdTree::new(p.space),
        adj: vec![],
        comp: vec![],
    };
    r.add(p, &p.start, connect);
    for g in &p.goals {
        r.add(p, g, connect);
    }
    let goals = 1..1 + p.goals.len();
    let mut plan = Plan {
        cost: f64::INFINITY,
        first_solution_time: f64::NAN,
        ..Plan::default()
    };
    let solved = |r: &mut Roadmap| {
        let s = r.find(0);
        goals.clone().any(|g| r.find(g) == s)
    };
    let mut connected = solved(&mut r);
    if connected {
        plan.first_solution_time = clock.elapsed();
    }
    while !(until_solved && connected) && clock.tick(p.validity) {
        let q = p.space.sample(&mut rng);
        if !p.valid(&q) {
            continue;
        }
        r.add(p, &q, connect);
        if !connected && solved(&mut r) {
            connected = true;
            plan.first_solution_time = clock.elapsed();
        }
    }
    if let Some((nodes, _)) = r.shortest(goals) {
        let configs = nodes.iter().map(|&i| r.kd.point(i).to_vec()).collect();
        let (path, cost) = p.unwrap_path(configs);
        plan.path = Some(path);
        plan.cost = cost;
        plan.cost_history
            .push((clock.iterations, clock.elapsed(), cost));
    }
    plan.iterations = clock.iterations;
    plan.time = clock.elapsed();
    p.count_checks(&mut plan);
    for i in 0..r.kd.len() {
        plan.vertices.push(r.kd.point(i).to_vec());
        plan.edges
            .extend(r.adj[i].iter().filter(|e| e.0 < i).map(|e| (e.0, i)));
    }
    Ok(plan)
}
