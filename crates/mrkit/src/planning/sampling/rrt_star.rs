//! RRT* (Karaman & Frazzoli 2011; book section 10.5.3): RRT with the choice of the cheapest
//! parent among the new node's neighbours and rewiring of the neighbours through it, which
//! makes the path cost converge to the optimum as the tree grows.

use super::prm::{Connect, neighbours};
use super::{Clock, Options, Plan, Problem, ROOT, Tree, sample, setup};
use crate::error::Result;
use crate::planning::nn::KdTree;

/// RRT*: runs the whole budget (an anytime planner); the best path found to any goal is
/// returned, its cost never increasing with the iterations. `connect` chooses the
/// neighbourhood: [`Connect::KStar`] (`k = ⌈e (1 + 1/d) ln n⌉`) or [`Connect::RadiusStar`]
/// (`r = min(range, γ (ln n / n)^{1/d})`, `γ = 2 (1 + 1/d)^{1/d} (μ(C)/ζ_d)^{1/d}`).
pub fn rrt_star(p: &Problem<'_>, o: &Options, connect: Connect) -> Result<Plan> {
    let (range, mut rng) = setup(p, o)?;
    connect.check()?;
    let mut clock = Clock::start(o.budget)?;
    let mut goals = KdTree::new(p.space);
    for g in &p.goals {
        goals.insert(g);
    }
    let mut goal_node: Vec<Option<usize>> = vec![None; p.goals.len()];
    let mut t = Tree::new(p.space);
    t.add(&p.start, ROOT, 0.0);
    let mut children: Vec<Vec<usize>> = vec![vec![]];
    let mut plan = Plan {
        cost: f64::INFINITY,
        first_solution_time: f64::NAN,
        ..Plan::default()
    };
    let mut best: Option<usize> = None;

    let attach =
        |t: &mut Tree, children: &mut Vec<Vec<usize>>, q: &[f64], parent: usize, c: f64| {
            let id = t.add(q, parent, c);
            children.push(vec![]);
            children[parent].push(id);
            id
        };

    while clock.tick(p.validity) {
        let qs = sample(p, &mut rng, o.goal_bias);
        let (near, _) = t.kd.nearest(&qs).unwrap();
        let qn = t.q(near).to_vec();
        let qnew = p.steer(&qn, &qs, range);
        if !p.motion(&qn, &qnew) {
            continue;
        }
        let mut nb = neighbours(&t.kd, p.space, &qnew, t.kd.len() + 1, connect, range);
        if !nb.iter().any(|&(j, _)| j == near) {
            nb.push((near, p.space.distance(&qn, &qnew)));
        }
        // cheapest parent first; the first free edge wins
        let mut order: Vec<(usize, f64)> = nb.clone();
        order.sort_by(|a, b| {
            (t.cost[a.0] + a.1)
                .total_cmp(&(t.cost[b.0] + b.1))
                .then(a.0.cmp(&b.0))
        });
        let mut free = std::collections::HashMap::new();
        free.insert(near, true);
        let mut parent = near;
        let mut c = t.cost[near] + p.space.distance(&qn, &qnew);
        for &(j, dj) in &order {
            if t.cost[j] + dj >= c {
                break;
            }
            let ok = p.motion(t.q(j), &qnew);
            free.insert(j, ok);
            if ok {
                parent = j;
                c = t.cost[j] + dj;
                break;
            }
        }
        let id = attach(&mut t, &mut children, &qnew, parent, c);
        // rewire the neighbours through the new node
        for &(j, dj) in &nb {
            if j == parent || c + dj >= t.cost[j] - 1e-12 {
                continue;
            }
            let ok = match free.get(&j) {
                Some(&ok) => ok,
                None => p.motion(&qnew, t.q(j)),
            };
            if !ok {
                continue;
            }
            let old = t.parent[j];
            children[old].retain(|&x| x != j);
            children[id].push(j);
            t.parent[j] = id;
            let delta = c + dj - t.cost[j];
            let mut stack = vec![j];
            while let Some(k) = stack.pop() {
                t.cost[k] += delta;
                stack.extend(children[k].iter().copied());
            }
        }
        // connect a goal within reach
        let (g, dg) = goals.nearest(&qnew).unwrap();
        if goal_node[g].is_none() && dg <= range {
            let qg = goals.point(g).to_vec();
            if dg == 0.0 {
                goal_node[g] = Some(id);
            } else if p.motion(&qnew, &qg) {
                goal_node[g] = Some(attach(&mut t, &mut children, &qg, id, c + dg));
            }
        }
        let cur = goal_node
            .iter()
            .flatten()
            .copied()
            .min_by(|&a, &b| t.cost[a].total_cmp(&t.cost[b]));
        if let Some(b) = cur {
            if best.is_none_or(|_| t.cost[b] < plan.cost - 1e-12) {
                if best.is_none() {
                    plan.first_solution_time = clock.elapsed();
                }
                best = Some(b);
                plan.cost = t.cost[b];
                plan.cost_history
                    .push((clock.iterations, clock.elapsed(), plan.cost));
            }
        }
    }
    if let Some(b) = best {
        let (path, cost) = p.unwrap_path(t.branch(b));
        plan.path = Some(path);
        plan.cost = cost;
    }
    plan.iterations = clock.iterations;
    plan.time = clock.elapsed();
    p.count_checks(&mut plan);
    t.export(&mut plan);
    Ok(plan)
}
