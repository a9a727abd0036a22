//! Sampling-based planners (book section 10.5): RRT, bidirectional RRT-Connect, RRT*, PRM and
//! PRM*, in any [`CSpace`] seen through a [`StateValidity`].
//!
//! Shared conventions:
//!
//! - **Problem.** A start configuration and one or more goal configurations (a goal region
//!   given as an end-effector pose is turned into goal configurations by IK before planning).
//!   A start outside the limits or in collision is an error naming `start`; goals outside the
//!   limits or in collision are dropped, and an error names `goal` when none is left.
//! - **Edges** are straight segments, the short way round on wrapped coordinates, checked by
//!   [`StateValidity::motion_valid`]; a step toward a sample is at most `range` long.
//! - **Budget.** A time limit, an iteration limit or both, whichever comes first; the planners
//!   check it once per iteration, so they never run past it by more than one iteration.
//! - **Seeds.** Every random choice comes from one [`Rng`] seeded by `seed`: a run with an
//!   iteration budget (or one that finishes before its time limit) is reproduced exactly.
//! - **Result.** The path from the start to a goal (each waypoint the representative of its
//!   configuration nearest the previous one, so wrapped joints never jump by a full turn), or
//!   `None`, with the tree or roadmap for plotting and the statistics.

mod prm;
mod rrt;
mod rrt_connect;
mod rrt_star;

pub use prm::{Connect, prm};
pub use rrt::rrt;
pub use rrt_connect::rrt_connect;
pub use rrt_star::rrt_star;

use std::cell::Cell;
use std::time::Instant;

use super::nn::KdTree;
use super::rng::Rng;
use super::space::CSpace;
use super::validity::StateValidity;
use crate::error::{MrError, Result};

/// When a planner stops (whichever limit comes first).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Budget {
    /// Seconds of wall-clock time.
    pub time: Option<f64>,
    /// Iterations (samples drawn).
    pub iterations: Option<usize>,
}

impl Budget {
    pub fn seconds(t: f64) -> Self {
        Budget {
            time: Some(t),
            iterations: None,
        }
    }
    pub fn iterations(n: usize) -> Self {
        Budget {
            time: None,
            iterations: Some(n),
        }
    }
    fn check(&self) -> Result<()> {
        if self.time.is_none() && self.iterations.is_none() {
            return Err(MrError::invalid(
                "budget",
                "give a time limit, an iteration limit or both",
            ));
        }
        if let Some(t) = self.time {
            if !(t > 0.0) || !t.is_finite() {
                return Err(MrError::invalid(
                    "budget",
                    format!("expected a positive time in seconds, got {t}"),
                ));
            }
        }
        if self.iterations == Some(0) {
            return Err(MrError::invalid("iterations", "expected at least 1"));
        }
        Ok(())
    }
}

/// Planner settings shared by all planners.
#[derive(Clone, Debug)]
pub struct Options {
    pub budget: Budget,
    pub seed: u64,
    /// Longest step toward a sample; 0 picks 0.2 × the C-space's extent (OMPL's default).
    pub range: f64,
    /// Probability of sampling a goal instead of a uniform configuration (RRT, RRT*).
    pub goal_bias: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            budget: Budget::seconds(1.0),
            seed: 0,
            range: 0.0,
            goal_bias: 0.05,
        }
    }
}

/// The outcome of a planning query.
#[derive(Clone, Debug, Default)]
pub struct Plan {
    /// Waypoints from the start to a goal, or `None`.
    pub path: Option<Vec<Vec<f64>>>,
    /// The path's length (C-space distance), `inf` without a path.
    pub cost: f64,
    /// Iterations run.
    pub iterations: usize,
    /// Seconds spent.
    pub time: f64,
    /// Seconds until the first solution (NaN without one).
    pub first_solution_time: f64,
    /// (iteration, seconds, cost) each time the best cost improved.
    pub cost_history: Vec<(usize, f64, f64)>,
    /// The tree(s) or roadmap: its configurations and edges (index pairs).
    pub vertices: Vec<Vec<f64>>,
    pub edges: Vec<(usize, usize)>,
    /// Configurations the checker evaluated (inside segment checks too, the start and goals
    /// included) and segments checked.
    pub state_checks: usize,
    pub motion_checks: usize,
}

/// A validated planning problem.
pub struct Problem<'a> {
    pub validity: &'a dyn StateValidity,
    pub space: &'a CSpace,
    pub start: Vec<f64>,
    pub goals: Vec<Vec<f64>>,
    /// States evaluated (the start's and goals' checks: `checked`) and segments checked in
    /// the current run.
    checked: usize,
    states: Cell<usize>,
    motions: Cell<usize>,
}

impl<'a> Problem<'a> {
    /// Check the start and goals (see the module documentation).
    pub fn new(
        validity: &'a dyn StateValidity,
        space: &'a CSpace,
        start: &[f64],
        goals: &[Vec<f64>],
    ) -> Result<Self> {
        let n = space.dim();
        if validity.dim() != n {
            return Err(MrError::invalid(
                "bounds",
                format!(
                    "the C-space has {n} coordinates but the checker {}",
                    validity.dim()
                ),
            ));
        }
        if start.len() != n {
            return Err(MrError::shape(
                "start",
                format!("({n},)"),
                format!("({},)", start.len()),
            ));
        }
        if !space.contains(start) {
            return Err(MrError::invalid(
                "start",
                format!("{start:?} is outside the joint limits"),
            ));
        }
        if !validity.is_valid(start) {
            return Err(MrError::invalid(
                "start",
                format!("{start:?} is in collision"),
            ));
        }
        if goals.is_empty() {
            return Err(MrError::invalid("goal", "no goal configuration given"));
        }
        let mut kept = vec![];
        let mut why = String::new();
        let mut checked = 1; // the start
        for g in goals {
            if g.len() != n {
                return Err(MrError::shape(
                    "goal",
                    format!("({n},)"),
                    format!("({},)", g.len()),
                ));
            }
            if !space.contains(g) {
                why = format!("{g:?} is outside the joint limits");
                continue;
            }
            checked += 1;
            if validity.is_valid(g) {
                kept.push(g.clone());
            } else {
                why = format!("{g:?} is in collision");
            }
        }
        if kept.is_empty() {
            let msg = if goals.len() == 1 {
                why
            } else {
                format!(
                    "none of the {} goal configurations is free and within the limits ({why})",
                    goals.len()
                )
            };
            return Err(MrError::invalid("goal", msg));
        }
        Ok(Problem {
            validity,
            space,
            start: start.to_vec(),
            checked,
            states: Cell::new(checked),
            goals: kept,
            motions: Cell::new(0),
        })
    }

    /// Whether the straight segment `a → b` (short way round) is free.
    pub(crate) fn motion(&self, a: &[f64], b: &[f64]) -> bool {
        let mut states = self.states.get();
        let ok = self
            .validity
            .check_motion(a, &self.space.unwrap_toward(a, b), &mut states);
        self.states.set(states);
        self.motions.set(self.motions.get() + 1);
        ok
    }

    /// Whether configuration `q` is free.
    pub(crate) fn valid(&self, q: &[f64]) -> bool {
        self.states.set(self.states.get() + 1);
        self.validity.is_valid(q)
    }

    /// The plan's check counters, from this problem's.
    pub(crate) fn count_checks(&self, plan: &mut Plan) {
        plan.state_checks = self.states.get();
        plan.motion_checks = self.motions.get();
    }

    /// The point at most `range` from `a` toward `b`.
    pub(crate) fn steer(&self, a: &[f64], b: &[f64], range: f64) -> Vec<f64> {
        let d = self.space.distance(a, b);
        if d <= range {
            b.to_vec()
        } else {
            self.space.interpolate(a, b, range / d)
        }
    }

    /// A path through configurations, each the representative nearest the one before,
    /// starting exactly at the given start.
    pub(crate) fn unwrap_path(&self, configs: Vec<Vec<f64>>) -> (Vec<Vec<f64>>, f64) {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(configs.len());
        let mut cost = 0.0;
        for q in configs {
            match out.last() {
                None => out.push(self.start.clone()),
                Some(p) => {
                    cost += self.space.distance(p, &q);
                    out.push(self.space.unwrap_toward(p, &q));
                }
            }
        }
        (out, cost)
    }
}

/// The stopwatch and iteration counter of a run.
pub(crate) struct Clock {
    t0: Instant,
    budget: Budget,
    pub iterations: usize,
}

impl Clock {
    pub fn start(budget: Budget) -> Result<Self> {
        budget.check()?;
        Ok(Clock {
            t0: Instant::now(),
            budget,
            iterations: 0,
        })
    }
    pub fn elapsed(&self) -> f64 {
        self.t0.elapsed().as_secs_f64()
    }
    /// Counts one iteration; false when the budget is spent or the checker asks to stop.
    pub fn tick(&mut self, validity: &dyn StateValidity) -> bool {
        if self.budget.iterations.is_some_and(|n| self.iterations >= n)
            || self.budget.time.is_some_and(|t| self.elapsed() >= t)
            || validity.aborted()
        {
            return false;
        }
        self.iterations += 1;
        true
    }
}

pub(crate) const ROOT: usize = usize::MAX;

/// A tree of configurations with parents and costs-to-come.
pub(crate) struct Tree {
    pub kd: KdTree,
    pub parent: Vec<usize>,
    pub cost: Vec<f64>,
}

impl Tree {
    pub fn new(space: &CSpace) -> Self {
        Tree {
            kd: KdTree::new(space),
            parent: vec![],
            cost: vec![],
        }
    }
    pub fn add(&mut self, q: &[f64], parent: usize, cost: f64) -> usize {
        self.parent.push(parent);
        self.cost.push(cost);
        self.kd.insert(q)
    }
    pub fn q(&self, i: usize) -> &[f64] {
        self.kd.point(i)
    }
    /// Configurations from the root to node `i`.
    pub fn branch(&self, mut i: usize) -> Vec<Vec<f64>> {
        let mut v = vec![];
        while i != ROOT {
            v.push(self.q(i).to_vec());
            i = self.parent[i];
        }
        v.reverse();
        v
    }
    /// Append this tree's vertices and edges to a plan (indices offset).
    pub fn export(&self, plan: &mut Plan) {
        let off = plan.vertices.len();
        for i in 0..self.kd.len() {
            plan.vertices.push(self.q(i).to_vec());
            if self.parent[i] != ROOT {
                plan.edges.push((self.parent[i] + off, i + off));
            }
        }
    }
}

/// Resolved settings: range, and the seeded generator; the check counters restarted (a problem
/// may be planned several times).
pub(crate) fn setup(p: &Problem<'_>, o: &Options) -> Result<(f64, Rng)> {
    p.states.set(p.checked);
    p.motions.set(0);
    if !(o.range >= 0.0) || !o.range.is_finite() {
        return Err(MrError::invalid(
            "range",
            format!(
                "expected a positive step (or 0: automatic), got {}",
                o.range
            ),
        ));
    }
    if !(0.0..=1.0).contains(&o.goal_bias) {
        return Err(MrError::invalid(
            "goal_bias",
            format!("expected a probability, got {}", o.goal_bias),
        ));
    }
    let range = if o.range > 0.0 {
        o.range
    } else {
        0.2 * p.space.extent()
    };
    Ok((range, Rng::new(o.seed)))
}

/// A goal-biased sample.
pub(crate) fn sample(p: &Problem<'_>, rng: &mut Rng, goal_bias: f64) -> Vec<f64> {
    if goal_bias > 0.0 && rng.uniform() < goal_bias {
        p.goals[rng.below(p.goals.len())].clone()
    } else {
        p.space.sample(rng)
    }
}

/// The "unit ball" volume ζ_d of dimension d.
pub(crate) fn unit_ball(d: usize) -> f64 {
    // ζ_d = π^{d/2} / Γ(d/2 + 1), by the recurrence ζ_d = 2π/d ζ_{d−2}
    let mut z = if d.is_multiple_of(2) { 1.0 } else { 2.0 };
    let mut k = if d.is_multiple_of(2) { 2 } else { 3 };
    while k <= d {
        z *= 2.0 * std::f64::consts::PI / k as f64;
        k += 2;
    }
    z
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::planning::validity::StateValidity;

    /// The unit square with a wall at x ∈ [0.45, 0.55] for y < 0.8 (a gap at the top), checked
    /// every 0.002 with a margin of half that: consecutive checked points are then both at least
    /// 0.001 from the wall, so no point between them can be inside it.
    pub struct Wall;
    pub fn in_wall(q: &[f64], margin: f64) -> bool {
        q[0] > 0.45 - margin && q[0] < 0.55 + margin && q[1] < 0.8 + margin
    }
    impl StateValidity for Wall {
        fn dim(&self) -> usize {
            2
        }
        fn is_valid(&self, q: &[f64]) -> bool {
            !in_wall(q, 0.001)
        }
        fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
            (((b[0] - a[0]).hypot(b[1] - a[1])) / 0.002).ceil().max(1.0) as usize
        }
    }

    pub fn square() -> CSpace {
        CSpace::cube(2, 0.0, 1.0).unwrap()
    }

    /// Every edge of the path is free at a finer step than the planner's.
    pub fn dense_free(path: &[Vec<f64>]) -> bool {
        path.windows(2).all(|w| {
            let n = 2000;
            (0..=n).all(|k| {
                let t = k as f64 / n as f64;
                !in_wall(
                    &[
                        w[0][0] + t * (w[1][0] - w[0][0]),
                        w[0][1] + t * (w[1][1] - w[0][1]),
                    ],
                    0.0,
                )
            })
        })
    }

    #[test]
    fn problems_reject_bad_starts_and_keep_free_goals() {
        let s = square();
        let e = Problem::new(&Wall, &s, &[0.5, 0.1], &[vec![0.9, 0.1]])
            .err()
            .unwrap();
        assert!(
            e.to_string().contains("start") && e.to_string().contains("collision"),
            "{e}"
        );
        assert!(Problem::new(&Wall, &s, &[1.5, 0.1], &[vec![0.9, 0.1]]).is_err());
        let p = Problem::new(&Wall, &s, &[0.1, 0.1], &[vec![0.5, 0.1], vec![0.9, 0.1]]).unwrap();
        assert_eq!(p.goals.len(), 1);
        assert!(Problem::new(&Wall, &s, &[0.1, 0.1], &[vec![0.5, 0.1]]).is_err());
        assert!(Budget::default().check().is_err());
        assert!((unit_ball(2) - std::f64::consts::PI).abs() < 1e-12);
        assert!((unit_ball(3) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
    }

    type Run = fn(&Problem<'_>, &Options) -> Result<Plan>;
    fn planners() -> Vec<(&'static str, Run)> {
        vec![
            ("rrt", rrt),
            ("rrt_connect", rrt_connect),
            ("rrt_star", |p, o| rrt_star(p, o, Connect::KStar)),
            ("rrt_star_radius", |p, o| {
                rrt_star(p, o, Connect::RadiusStar)
            }),
            ("prm", |p, o| prm(p, o, Connect::K(10), true)),
            ("prm_star", |p, o| prm(p, o, Connect::KStar, false)),
            ("prm_radius", |p, o| prm(p, o, Connect::RadiusStar, false)),
        ]
    }

    #[test]
    fn every_planner_finds_a_free_path_and_reproduces_it() {
        let s = square();
        let p = Problem::new(&Wall, &s, &[0.1, 0.1], &[vec![0.9, 0.1]]).unwrap();
        for (name, run) in planners() {
            let o = Options {
                budget: Budget::iterations(3000),
                seed: 5,
                ..Options::default()
            };
            let a = run(&p, &o).unwrap();
            let path = a.path.clone().unwrap_or_else(|| panic!("{name}: no path"));
            assert_eq!(path[0], vec![0.1, 0.1], "{name}");
            assert_eq!(path.last().unwrap(), &vec![0.9, 0.1], "{name}");
            assert!(dense_free(&path), "{name}");
            // over the wall's top: at least the length through its corners
            assert!(
                a.cost >= 2.0 * 0.35f64.hypot(0.7) + 0.1 - 1e-9,
                "{name}: {}",
                a.cost
            );
            let b = run(&p, &o).unwrap();
            assert_eq!(b.path, a.path, "{name}: not reproduced");
            // the counters restart with each run: 2 states (start, goal) before planning
            assert_eq!(
                (b.state_checks, b.motion_checks),
                (a.state_checks, a.motion_checks)
            );
            assert!(a.state_checks > 2 + a.motion_checks, "{name}");
            let c = run(&p, &Options { seed: 6, ..o }).unwrap();
            assert_ne!(c.path, a.path, "{name}: the seed is ignored");
        }
    }

    #[test]
    fn optimal_planners_never_get_worse_with_more_iterations() {
        let s = square();
        let p = Problem::new(&Wall, &s, &[0.1, 0.1], &[vec![0.9, 0.1]]).unwrap();
        for (name, run) in &planners()[2..] {
            if *name == "prm" {
                continue;
            }
            let costs: Vec<f64> = [300, 1000, 3000]
                .iter()
                .map(|&n| {
                    run(
                        &p,
                        &Options {
                            budget: Budget::iterations(n),
                            seed: 2,
                            ..Options::default()
                        },
                    )
                    .unwrap()
                    .cost
                })
                .collect();
            assert!(
                costs.windows(2).all(|w| w[1] <= w[0] + 1e-12),
                "{name}: {costs:?}"
            );
        }
    }

    #[test]
    fn paths_wrap_the_short_way_round() {
        // x on a circle, a wall across x in [-0.3, 0.3]: the way from -1 to 1 goes through ±π
        struct Ring;
        impl StateValidity for Ring {
            fn dim(&self) -> usize {
                2
            }
            fn is_valid(&self, q: &[f64]) -> bool {
                let x = (q[0] + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI)
                    - std::f64::consts::PI;
                x.abs() > 0.3
            }
            fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
                (((b[0] - a[0]).hypot(b[1] - a[1])) / 0.005).ceil().max(1.0) as usize
            }
        }
        let pi = std::f64::consts::PI;
        let s = CSpace::new(vec![-pi, 0.0], vec![pi, 1.0], vec![true, false]).unwrap();
        let p = Problem::new(&Ring, &s, &[-1.0, 0.5], &[vec![1.0, 0.5]]).unwrap();
        for (name, run) in planners() {
            let plan = run(
                &p,
                &Options {
                    budget: Budget::iterations(2000),
                    seed: 1,
                    ..Options::default()
                },
            )
            .unwrap();
            let path = plan.path.unwrap_or_else(|| panic!("{name}: no path"));
            // unwrapped: consecutive waypoints close, the end at 1 − 2π (the way through −π)
            assert!(
                path.windows(2).all(|w| (w[1][0] - w[0][0]).abs() <= pi),
                "{name}"
            );
            assert!(
                (path.last().unwrap()[0] - (1.0 - 2.0 * pi)).abs() < 1e-9,
                "{name}"
            );
            assert!(plan.cost >= 2.0 * pi - 2.0 - 1e-9, "{name}");
            for w in path.windows(2) {
                assert!(
                    (0..=500).all(|k| {
                        let t = k as f64 / 500.0;
                        Ring.is_valid(&[
                            w[0][0] + t * (w[1][0] - w[0][0]),
                            w[0][1] + t * (w[1][1] - w[0][1]),
                        ])
                    }),
                    "{name}"
                );
            }
        }
    }

    #[test]
    fn no_path_within_the_budget_and_the_time_limit_is_kept() {
        // the wall closed: no way round
        struct Closed;
        impl StateValidity for Closed {
            fn dim(&self) -> usize {
                2
            }
            fn is_valid(&self, q: &[f64]) -> bool {
                !(q[0] > 0.45 && q[0] < 0.55)
            }
            fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
                (((b[0] - a[0]).hypot(b[1] - a[1])) / 0.01).ceil().max(1.0) as usize
            }
        }
        let s = square();
        let p = Problem::new(&Closed, &s, &[0.1, 0.1], &[vec![0.9, 0.1]]).unwrap();
        for (name, run) in planners() {
            let plan = run(
                &p,
                &Options {
                    budget: Budget::seconds(0.05),
                    ..Options::default()
                },
            )
            .unwrap();
            assert!(plan.path.is_none() && plan.cost.is_infinite(), "{name}");
            assert!(plan.time < 0.5, "{name}: {}", plan.time);
        }
    }
}
