//! Bidirectional RRT-Connect (Kuffner & LaValle 2000; book section 10.5.1, "bidirectional").

use super::{Clock, Options, Plan, Problem, ROOT, Tree, setup};
use crate::error::Result;

enum Step {
    Trapped,
    Advanced(usize),
    Reached(usize),
}

/// One step of at most `range` from the nearest node of `t` toward `q`.
fn extend(p: &Problem<'_>, t: &mut Tree, q: &[f64], range: f64) -> Step {
    let (near, d) = t.kd.nearest(q).unwrap();
    let qn = t.q(near).to_vec();
    let qnew = p.steer(&qn, q, range);
    if !p.motion(&qn, &qnew) {
        return Step::Trapped;
    }
    let c = t.cost[near] + d.min(range);
    let id = t.add(&qnew, near, c);
    if d <= range {
        Step::Reached(id)
    } else {
        Step::Advanced(id)
    }
}

/// RRT-Connect: a tree from the start and one rooted at every goal; each iteration extends one
/// tree toward a uniform sample and then greedily connects the other tree to the new node
/// (repeated steps until it reaches it or is blocked); the trees swap roles every iteration.
/// Stops at the first connection.
pub fn rrt_connect(p: &Problem<'_>, o: &Options) -> Result<Plan> {
    let (range, mut rng) = setup(p, o)?;
    let mut clock = Clock::start(o.budget)?;
    let mut ta = Tree::new(p.space);
    ta.add(&p.start, ROOT, 0.0);
    let mut tb = Tree::new(p.space);
    for g in &p.goals {
        tb.add(g, ROOT, 0.0);
    }
    let mut plan = Plan {
        cost: f64::INFINITY,
        first_solution_time: f64::NAN,
        ..Plan::default()
    };
    // `a_is_start`: whether `ta` is the start tree
    let mut a_is_start = true;
    'outer: while clock.tick(p.validity) {
        let qs = p.space.sample(&mut rng);
        if let Step::Advanced(i) | Step::Reached(i) = extend(p, &mut ta, &qs, range) {
            let qnew = ta.q(i).to_vec();
            loop {
                match extend(p, &mut tb, &qnew, range) {
                    Step::Trapped => break,
                    Step::Advanced(_) => {}
                    Step::Reached(j) => {
                        let (s, g) = if a_is_start { (i, j) } else { (j, i) };
                        let (ts, tg) = if a_is_start { (&ta, &tb) } else { (&tb, &ta) };
                        let mut configs = ts.branch(s);
                        let mut back = tg.branch(g);
                        back.reverse();
                        configs.extend(back.into_iter().skip(1)); // the meeting point once
                        let (path, cost) = p.unwrap_path(configs);
                        plan.path = Some(path);
                        plan.cost = cost;
                        plan.first_solution_time = clock.elapsed();
                        plan.cost_history
                            .push((clock.iterations, plan.first_solution_time, cost));
                        break 'outer;
                    }
                }
            }
        }
        std::mem::swap(&mut ta, &mut tb);
        a_is_start = !a_is_start;
    }
    plan.iterations = clock.iterations;
    plan.time = clock.elapsed();
    p.count_checks(&mut plan);
    let (ts, tg) = if a_is_start { (&ta, &tb) } else { (&tb, &ta) };
    ts.export(&mut plan);
    tg.export(&mut plan);
    Ok(plan)
}
