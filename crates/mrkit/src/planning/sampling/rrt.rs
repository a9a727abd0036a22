//! The rapidly-exploring random tree (book section 10.5.1, Algorithm 10.3).

use super::{Clock, Options, Plan, Problem, ROOT, Tree, sample, setup};
use crate::error::Result;
use crate::planning::nn::KdTree;

/// RRT: grow one tree from the start toward uniform samples (a goal with probability
/// `goal_bias`), a step of at most `range` at a time; stop when a new node sees a goal within
/// `range` along a free segment.
pub fn rrt(p: &Problem<'_>, o: &Options) -> Result<Plan> {
    let (range, mut rng) = setup(p, o)?;
    let mut clock = Clock::start(o.budget)?;
    let mut goals = KdTree::new(p.space);
    for g in &p.goals {
        goals.insert(g);
    }
    let mut t = Tree::new(p.space);
    t.add(&p.start, ROOT, 0.0);
    let mut plan = Plan {
        cost: f64::INFINITY,
        first_solution_time: f64::NAN,
        ..Plan::default()
    };
    while clock.tick(p.validity) {
        let qs = sample(p, &mut rng, o.goal_bias);
        let (near, _) = t.kd.nearest(&qs).unwrap();
        let qn = t.q(near).to_vec();
        let qnew = p.steer(&qn, &qs, range);
        if !p.motion(&qn, &qnew) {
            continue;
        }
        let c = t.cost[near] + p.space.distance(&qn, &qnew);
        let id = t.add(&qnew, near, c);
        let (g, dg) = goals.nearest(&qnew).unwrap();
        let qg = goals.point(g).to_vec();
        if dg <= range && (dg == 0.0 || p.motion(&qnew, &qg)) {
            let end = if dg == 0.0 {
                id
            } else {
                t.add(&qg, id, c + dg)
            };
            let (path, cost) = p.unwrap_path(t.branch(end));
            plan.path = Some(path);
            plan.cost = cost;
            plan.first_solution_time = clock.elapsed();
            plan.cost_history
                .push((clock.iterations, plan.first_solution_time, cost));
            break;
        }
    }
    plan.iterations = clock.iterations;
    plan.time = clock.elapsed();
    p.count_checks(&mut plan);
    t.export(&mut plan);
    Ok(plan)
}
