//! Segment checks pair by pair: adaptive dynamic collision checking (Schwarzer, Saha and
//! Latombe, IEEE T-RO 21(3), 2005) on the grid of [`RobotChecker::steps`] states.
//!
//! Each pair (a robot shape and an obstacle, or two robot shapes of a self pair) is treated
//! separately along the segment. Over the whole segment the pair's shapes move relative to
//! each other by at most `D` (the per-shape, per-segment bound `D_j` of `motion_bound.rs`,
//! never above section 10.3's worst case `D_kj`), i.e. by at most
//! `D / N` per grid step. If the pair is more than `d_lo` apart at grid state `lo` and more
//! than `d_hi` at `hi`, every grid state strictly between them is free for that pair as soon
//! as `(hi − lo) D / N < d_lo + d_hi` (each inner state lies within the clearance of one of the
//! two ends); otherwise the span is bisected and the pair evaluated at the middle state. Far
//! pairs are certified for the whole segment from two evaluations; only near pairs are refined.
//!
//! A pair's clearance at a state is bounded below by the cheap bounding volumes first (the
//! bounding spheres' gap, each sphere's gap to the other shape's oriented box), and by GJK with
//! a proof (the support of the Minkowski difference along the separating direction) only when
//! the cheap bound cannot certify a span and the pair is near enough for a better bound to
//! matter. A grid state is declared in collision only by the exact test of
//! [`RobotChecker::collides`] on that pair (the same broad phase, then parry's boolean test),
//! and every other grid state is proven free for every pair, so the answer equals that of
//! checking every state of the grid. The spans are processed breadth-first over all pairs
//! together (the end state first, then the middle, the quarter points, ...), as the default
//! bisection does, so that a collision in the middle of a long segment is found early; the
//! forward kinematics of a grid state is computed once and shared by all the pairs evaluated
//! there.
//!
//! A body of several shapes first meets each obstacle as one entry, its sphere
//! (`body_spheres.rs`) bisected as a pair would be while at least its radius clear of the
//! obstacle's; where it comes closer it is replaced by its shapes' pairs.

use std::cell::RefCell;

use nalgebra::Vector3;
use parry3d_f64::glamx::DVec3;
use parry3d_f64::math::Pose;

use super::body_spheres::place_body_spheres;
use super::checker::{RobotChecker, guarded, intersects, pair_misses};
use super::motion_bound::{axis_distances, shape_rates};
use super::pose;
use super::robot::{RobotCollisionModel, RobotShape};
use super::scene::Scene;
use super::shape::Shape;
use crate::planning::validity::lerp;

/// A shape of a pair at a state: the shape, the pose of its geometry, its bounding-sphere
/// centre (in {s}).
type Side<'a> = (&'a Shape, &'a Pose, &'a Vector3<f64>);

/// Robot shape `k` in the placements from `at` on.
#[inline(always)]
fn robot_side<'a>(
    shapes: &'a [RobotShape],
    iso: &'a [Pose],
    centers: &'a [Vector3<f64>],
    at: usize,
    k: u32,
) -> Side<'a> {
    let k = k as usize;
    (&shapes[k].shape, &iso[at + k], &centers[at + k])
}

/// A pair of the segment check: robot shape `a` and obstacle `b` or robot shape `b`.
#[derive(Clone, Copy)]
struct Pair {
    a: u32,
    b: u32,
    obstacle: bool,
    /// Where the bound on the pair's relative motion is in the shapes' bounds ([`shape_rates`]:
    /// `s (n + 1) + j` for shape s relative to body j).
    rate_at: u32,
    /// How far the two shapes can move relative to each other per grid step (m).
    step: f64,
    /// An upper bound on the pair's distance at grid state `up_at` (∞: none), which bounds it
    /// at every state (it changes by at most `step` per step): GJK is not tried where it could
    /// not reach the bound needed.
    up: f64,
    up_at: usize,
}

/// What the segment checks learn about a pair, kept from segment to segment (hints only: no
/// certificate rests on them): the last separating direction GJK found, in {s} (zero: none
/// yet), and how much GJK's bound exceeded the bounding volumes' the last time it ran (NaN:
/// never; GJK is not tried where the bounding volumes' bound plus twice that falls short).
#[derive(Clone, Copy)]
struct Memo {
    dir: DVec3,
    slack: f64,
    /// The hull vertices of the last supports of the two shapes, where the next hill climbs
    /// start ([`Shape::climber`]).
    at: [u32; 2],
}

/// A pair still to be certified on a span, with lower bounds on its clearance (distance less
/// the margin) at the span's ends, and whether each bound is already the best one available
/// (from GJK, or from the bounding volumes where GJK cannot help).
#[derive(Clone, Copy)]
struct Entry {
    /// The pair, or for a body sphere against an obstacle `g · (obstacles) + o`.
    pair: u32,
    group: bool,
    lo: f64,
    hi: f64,
    lo_best: bool,
    hi_best: bool,
}

/// A span `(lo, hi)` of grid indices, the slots of its ends' placements and its entries
/// `first..end` (in the level's entry list).
#[derive(Clone, Copy)]
struct Span {
    lo: usize,
    hi: usize,
    slot_lo: usize,
    slot_hi: usize,
    first: usize,
    end: usize,
}

/// Per-thread scratch space of the segment checks.
#[derive(Default)]
struct Work {
    /// Placements of the evaluated states, `shapes` per slot.
    iso: Vec<Pose>,
    centers: Vec<Vector3<f64>>,
    bodies: Vec<Pose>,
    tmp_iso: Vec<Pose>,
    tmp_centers: Vec<Vector3<f64>>,
    q: Vec<f64>,
    /// The centres' axis distances at the segment's start and end, and the shapes' motion
    /// bounds along it ([`shape_rates`]).
    d_start: Vec<f64>,
    d_end: Vec<f64>,
    rates: Vec<f64>,
    /// The body spheres' centres per slot and their motion per grid step; the pairs' bounds at
    /// the end (for the cache of end states) and whether a body sphere holds the pair.
    g_centers: Vec<Vector3<f64>>,
    g_step: Vec<f64>,
    hi_all: Vec<f64>,
    skip: Vec<bool>,
    pairs: Vec<Pair>,
    /// The model's and the scene's ids and self-collision for which `pairs` was built (its
    /// pairs are refreshed, not rebuilt, while they stay).
    pairs_of: (u64, u64, bool),
    /// The memos of the pairs of the checker identified by `memo_of` (the model's address and
    /// the number of pairs).
    memo: Vec<Memo>,
    memo_of: (usize, usize),
    entries: Vec<Entry>,
    next_entries: Vec<Entry>,
    keep: Vec<Entry>,
    /// The entries evaluated at a span's middle (a body's shapes in place of the body when
    /// it came closer than its radius) with their bounds there.
    mid: Vec<(Entry, f64, bool)>,
    spans: Vec<Span>,
    next_spans: Vec<Span>,
    /// The end states of recent segments (their coordinates' bits) with their placements and
    /// the pairs' clearance bounds there, for the checker and scene `ends_of` (the model's and
    /// the scene's ids, the margin's bits, self-collision): a tree's segments start at earlier
    /// segments' ends.
    ends: std::collections::HashMap<Vec<u64>, End>,
    ends_of: (u64, u64, u64, bool),
}

/// A cached end state: the shapes' placements and the pairs' clearance bounds.
struct End {
    iso: Vec<Pose>,
    centers: Vec<Vector3<f64>>,
    bounds: Vec<f64>,
    /// The bounding-sphere centres' distances from the joint axes ([`axis_distances`]).
    dists: Vec<f64>,
    /// The body spheres' centres ([`place_body_spheres`]).
    spheres: Vec<Vector3<f64>>,
}

/// At most this many end states are kept (all dropped when full).
const MAX_ENDS: usize = 1024;

fn bits(q: &[f64]) -> Vec<u64> {
    q.iter().map(|x| x.to_bits()).collect()
}

thread_local! {
    static WORK: RefCell<Work> = RefCell::new(Work::default());
}

/// The relative safety of the certificates against the rounding of the bounds.
const SAFETY: f64 = 1e-9;

/// Whether clearances `lo` and `hi` at the ends of a span of `len` steps of `step` metres
/// cover its inner states.
#[inline(always)]
fn covers(len: usize, step: f64, lo: f64, hi: f64) -> bool {
    len < 2 || (len as f64) * step * (1.0 + SAFETY) + 1e-12 < lo + hi
}

/// A proven lower bound on the distance between the shapes (−∞ for shapes without a support
/// map, or when parry fails), and an upper bound (∞ when none was found): GJK's separating
/// direction `u`, tried first from `dir` (the pair's last direction, in {s}; updated), with the
/// bound `−h_{A−B}(u) = −h_A(u) − h_B(−u)` from the support values `h` of the shapes
/// (exhaustive over a hull's vertices, [`Shape::support_value`]), which holds for any unit `u`. GJK runs (its iterations on hill-climbing supports,
/// [`Shape::climber`], from the vertices `at` of the pair's last supports; updated) only when
/// the last direction proves less than `need`.
fn proven_distance(
    a: Side<'_>,
    b: Side<'_>,
    dir: &mut DVec3,
    at: &mut [u32; 2],
    need: f64,
) -> (f64, f64) {
    use parry3d_f64::query::gjk::{self, CsoPoint, GJKResult, VoronoiSimplex};
    use parry3d_f64::shape::SupportMap;
    let (Some(ga), Some(gb)) = (
        a.0.geometry().as_support_map(),
        b.0.geometry().as_support_map(),
    ) else {
        return (f64::NEG_INFINITY, f64::INFINITY);
    };
    let (ca, cb) = (a.0.climber(at[0]), b.0.climber(at[1]));
    let ia: &dyn SupportMap = match &ca {
        Some(c) => c,
        None => ga,
    };
    let ib: &dyn SupportMap = match &cb {
        Some(c) => c,
        None => gb,
    };
    let (pa, pb) = (a.1, b.1);
    let found = guarded(|| {
        let pos12 = pa.inv_mul(pb);
        // −h_{A−B}(u) = u·t − h_A(u) − h_B(−Rᵀu) for B at (R, t) in A's frame
        let rt = pos12.rotation.inverse();
        let bound = |u: DVec3| {
            let ha = a.0.support_value(u).unwrap_or(f64::INFINITY);
            let hb = b.0.support_value(rt * -u).unwrap_or(f64::INFINITY);
            u.dot(pos12.translation) - ha - hb
        };
        let mut best = f64::NEG_INFINITY;
        let mut start = -pos12.translation;
        if dir.length_squared() > 0.5 {
            let u = pa.rotation.inverse() * *dir;
            best = bound(u);
            if best >= need {
                return (best, f64::INFINITY, None);
            }
            start = u;
        }
        let start = if start.length_squared() > 1e-24 {
            start.normalize()
        } else {
            DVec3::X
        };
        let mut simplex = VoronoiSimplex::new();
        simplex.reset(CsoPoint::from_shapes(&pos12, ia, ib, start));
        // stopped as soon as the distance is proven above `need` or below it
        let (u, up) = match gjk::closest_points(&pos12, ia, ib, f64::MAX, true, &mut simplex) {
            GJKResult::ClosestPoints(p1, p2, u) => (u, (p1 - p2).length()),
            GJKResult::NoIntersection(u) | GJKResult::Proximity(u) => (u, f64::INFINITY),
            GJKResult::Intersection => return (best, 0.0, None),
        };
        let Some(u) = u.try_normalize() else {
            return (best, up, None);
        };
        (best.max(bound(u)), up, Some(pa.rotation * u))
    });
    if let Some(c) = &ca {
        at[0] = c.at();
    }
    if let Some(c) = &cb {
        at[1] = c.at();
    }
    match found {
        Some((d, up, new_dir)) => {
            if let Some(u) = new_dir {
                *dir = u;
            }
            (d - SAFETY * d.abs() - 1e-12, up)
        }
        None => (f64::NEG_INFINITY, f64::INFINITY),
    }
}

impl RobotChecker {
    /// The pairs of a segment check into `w.pairs`, with their relative motion per grid step
    /// (`per_step` times the shapes' bounds `rates` from [`shape_rates`]; 0 without), and the
    /// pairs' memos reset when the model or the number of pairs changed. The list is rebuilt
    /// only when the model, the scene or self-collision changed; otherwise each pair's motion
    /// and upper bound are refreshed.
    fn pairs(
        &self,
        m: &RobotCollisionModel,
        scene: &Scene,
        rates: Option<&[f64]>,
        per_step: f64,
        w: &mut Work,
    ) {
        let of = (m.id(), scene.id(), self.self_collision());
        if w.pairs_of != of || w.pairs.is_empty() {
            w.pairs_of = of;
            self.build_pairs(m, scene, w);
        }
        for p in &mut w.pairs {
            p.step = rates.map_or(0.0, |r| r[p.rate_at as usize] * per_step);
            p.up = f64::INFINITY;
            p.up_at = 0;
        }
        let key = (m as *const _ as usize, w.pairs.len());
        if w.memo_of != key || w.memo.len() != w.pairs.len() {
            w.memo_of = key;
            w.memo.clear();
            w.memo.resize(
                w.pairs.len(),
                Memo {
                    dir: DVec3::ZERO,
                    slack: f64::NAN,
                    at: [0, 0],
                },
            );
        }
    }

    /// The pairs of the model in the scene into `w.pairs`: every robot shape against every
    /// obstacle, then the self pairs when self-collision is on (motion and bounds unset).
    fn build_pairs(&self, m: &RobotCollisionModel, scene: &Scene, w: &mut Work) {
        let shapes = m.shapes();
        let nb = m.dof() + 1;
        let pair = |a: u32, b: u32, obstacle: bool, rate_at: usize| Pair {
            a,
            b,
            obstacle,
            rate_at: rate_at as u32,
            step: 0.0,
            up: f64::INFINITY,
            up_at: 0,
        };
        w.pairs.clear();
        for io in 0..scene.obstacles().len() {
            for k in 0..shapes.len() {
                w.pairs.push(pair(k as u32, io as u32, true, k * nb));
            }
        }
        if self.self_collision() {
            for &(i, j) in m.self_pairs() {
                let (bi, bj) = (shapes[i as usize].body, shapes[j as usize].body);
                // the shape on the later body, relative to the other's body
                let at = if bi > bj {
                    i as usize * nb + bj
                } else {
                    j as usize * nb + bi
                };
                w.pairs.push(pair(i, j, false, at));
            }
        }
    }

    /// [`check_motion`](crate::planning::StateValidity::check_motion) pair by pair (see the
    /// module documentation): whether every state `k / N` (k = 1..=N, N = `steps`) of the
    /// segment `a → b` is free, adding the number of states whose forward kinematics it
    /// evaluated (the start's included) to `states`. `a`, `b` of length n with finite entries.
    pub(super) fn check_segment(
        &self,
        a: &[f64],
        b: &[f64],
        steps: usize,
        states: &mut usize,
    ) -> bool {
        let scene = self.read_scene();
        WORK.with(|w| self.adaptive(&scene, a, b, steps, states, &mut w.borrow_mut()))
    }

    #[allow(clippy::too_many_lines)]
    fn adaptive(
        &self,
        scene: &Scene,
        a: &[f64],
        b: &[f64],
        steps: usize,
        states: &mut usize,
        w: &mut Work,
    ) -> bool {
        let m = self.model();
        let shapes = m.shapes();
        let ns = shapes.len();
        let margin = self.margin();
        let per_step = 1.0 / steps as f64;
        let groups = m.body_spheres();
        w.iso.clear();
        w.centers.clear();
        w.g_centers.clear();
        w.q.resize(a.len(), 0.0);
        // the placements of grid state k into the next slot (with the body spheres' centres)
        let place = |w: &mut Work, k: usize, states: &mut usize| -> usize {
            lerp(a, b, k as f64 * per_step, &mut w.q);
            *states += 1;
            m.place(&w.q, &mut w.bodies, &mut w.tmp_iso, &mut w.tmp_centers);
            w.iso.extend_from_slice(&w.tmp_iso);
            w.centers.extend_from_slice(&w.tmp_centers);
            place_body_spheres(groups, &w.bodies, &mut w.g_centers);
            w.iso.len() / ns.max(1) - 1
        };
        let obstacles = scene.obstacles();
        // The clearance of pair p at slot `slot` (a lower bound) and whether it is the best
        // available, or `None` when the pair collides there (decided as `collides` does). `need`:
        // the clearance that would certify the spans it ends; `decide`: whether a collision
        // may be reported (not at the start, which the grid leaves out).
        let evaluate =
            |w: &mut Work, p: usize, (k, slot): (usize, usize), need: f64, decide: bool| {
                let pr = w.pairs[p];
                let sa = robot_side(shapes, &w.iso, &w.centers, slot * ns, pr.a);
                let sb = if pr.obstacle {
                    let o = &obstacles[pr.b as usize];
                    (&o.shape, o.iso(), &o.center)
                } else {
                    robot_side(shapes, &w.iso, &w.centers, slot * ns, pr.b)
                };
                let (ra, rb) = (sa.0.bounding_radius(), sb.0.bounding_radius());
                let centres = (sa.2 - sb.2).norm();
                let spheres = centres - ra - rb - margin;
                // each oriented box's gap to the other sphere is at most the spheres' gap plus the
                // box's own radius (the sphere's centre is the box's): a span that needs more is
                // bisected on the spheres' bound
                if spheres >= need || (spheres > 0.0 && need > spheres + ra.max(rb)) {
                    return Some((spheres, false));
                }
                let mut gap = spheres
                    .max(sa.0.box_ball_gap(sa.1, pose::vec(sb.2), rb) - margin)
                    .max(sb.0.box_ball_gap(sb.1, pose::vec(sa.2), ra) - margin);
                if gap >= need {
                    return Some((gap, false));
                }
                // GJK only where a bound up to the centres' distance could certify, or to decide
                if gap > 0.0 {
                    let reach = pr.up + (k.abs_diff(pr.up_at) as f64) * pr.step;
                    let slack = w.memo[p].slack;
                    let guess = if slack.is_nan() {
                        f64::INFINITY
                    } else {
                        gap + 2.0 * slack
                    };
                    if need + margin > centres.min(reach) || need > guess {
                        return Some((gap, false));
                    }
                }
                gap = gap.max(sa.0.box_box_gap(sa.1, sb.0, sb.1) * (1.0 - SAFETY) - 1e-12 - margin);
                if gap >= need {
                    return Some((gap, false));
                }
                let (mut dir, mut at) = (w.memo[p].dir, w.memo[p].at);
                let (d, up) = proven_distance(sa, sb, &mut dir, &mut at, need + margin);
                let d = d - margin;
                (w.memo[p].dir, w.memo[p].at) = (dir, at);
                let pm = &mut w.pairs[p];
                if up < f64::INFINITY {
                    (pm.up, pm.up_at) = (up, k);
                }
                let c = gap.max(d);
                if gap > 0.0 && d > f64::NEG_INFINITY {
                    w.memo[p].slack = d - gap;
                }

                if c > 0.0 {
                    return Some((c, true));
                }
                if decide
                    && !pair_misses(sa.0, sa.1, sa.2, sb.0, sb.1, sb.2, margin)
                    && intersects(sa.1, sa.0.geometry(), sb.1, sb.0.geometry(), margin)
                {
                    return None;
                }
                Some((0.0, true))
            };
        // the end state, then the start (not checked: a segment starts at a free state)
        let end = place(w, steps, states);
        if steps < 2 {
            self.pairs(m, scene, None, per_step, w);
            for p in 0..w.pairs.len() {
                if evaluate(w, p, (steps, end), 0.0, true).is_none() {
                    return false;
                }
            }
            return true;
        }
        axis_distances(m, &w.bodies, &w.tmp_centers, &mut w.d_end);
        let of = (m.id(), scene.id(), margin.to_bits(), self.self_collision());
        if w.ends_of != of {
            w.ends.clear();
            w.ends_of = of;
        }
        let known = w.ends.remove(&bits(a));
        let start = match &known {
            Some(e) => {
                w.iso.extend_from_slice(&e.iso);
                w.centers.extend_from_slice(&e.centers);
                w.g_centers.extend_from_slice(&e.spheres);
                w.iso.len() / ns.max(1) - 1
            }
            None => {
                let slot = place(w, 0, states);
                axis_distances(m, &w.bodies, &w.tmp_centers, &mut w.d_start);
                slot
            }
        };
        // the pairs, with the per-shape motion bound from the axis distances at both ends
        if let Some(e) = &known {
            w.d_start.clone_from(&e.dists);
        }
        shape_rates(m, a, b, &w.d_start, &w.d_end, &mut w.rates);
        let rates = std::mem::take(&mut w.rates);
        self.pairs(m, scene, Some(&rates), per_step, w);
        w.rates = rates;
        w.entries.clear();
        w.spans.clear();
        let full = steps as f64;
        // Whole bodies against each obstacle first (`body_spheres.rs`): a body whose sphere is
        // at least its radius clear of the obstacle at the end gets one entry for all its
        // shapes (none if it certifies the segment with the start); its shapes' bound at the
        // end is the body's gap.
        let no = obstacles.len();
        let ng = groups.len();
        w.hi_all.clear();
        w.hi_all.resize(w.pairs.len(), f64::NAN);
        w.skip.clear();
        w.skip.resize(w.pairs.len(), false);
        w.g_step.clear();
        for g in groups {
            // obstacle pairs come obstacle by obstacle, shape by shape
            let step = g
                .members
                .iter()
                .map(|&s| w.pairs[s as usize].step)
                .fold(0.0, f64::max);
            w.g_step.push(step);
        }
        // the gap of body sphere g to obstacle o at slot `slot`
        let gap = |w: &Work, g: usize, o: usize, slot: usize| {
            let ob = &obstacles[o];
            (w.g_centers[slot * ng + g] - ob.center).norm()
                - groups[g].radius
                - ob.shape.bounding_radius()
                - margin
        };
        for (gi, g) in groups.iter().enumerate() {
            for io in 0..no {
                let hi = gap(w, gi, io, end);
                if hi < g.radius {
                    continue;
                }
                let lo = gap(w, gi, io, start);
                for &s in &g.members {
                    let p = io * ns + s as usize;
                    w.skip[p] = true;
                    w.hi_all[p] = hi;
                }
                if !covers(steps, w.g_step[gi], lo, hi) {
                    w.entries.push(Entry {
                        pair: (gi * no + io) as u32,
                        group: true,
                        lo,
                        hi,
                        lo_best: true,
                        hi_best: true,
                    });
                }
            }
        }
        let groups_end = w.entries.len();
        for p in 0..w.pairs.len() {
            if w.skip[p] {
                continue;
            }
            let need = full * w.pairs[p].step * 0.5;
            let Some((hi, hi_best)) = evaluate(w, p, (steps, end), need, true) else {
                return false;
            };
            w.hi_all[p] = hi;
            w.entries.push(Entry {
                pair: p as u32,
                group: false,
                lo: f64::NAN,
                hi,
                lo_best: false,
                hi_best,
            });
        }
        for e in groups_end..w.entries.len() {
            let p = w.entries[e].pair as usize;
            let need = full * w.pairs[p].step - w.entries[e].hi;
            let (lo, lo_best) = match &known {
                Some(e) if e.bounds[p] >= need => (e.bounds[p], false),
                _ => evaluate(w, p, (0, start), need, false).unwrap_or((0.0, true)),
            };
            w.entries[e].lo = lo;
            w.entries[e].lo_best = lo_best;
        }
        // the end, for segments that start there; the start's entry back
        if w.ends.len() >= MAX_ENDS {
            w.ends.clear();
        }
        let end_state = End {
            iso: w.iso[end * ns..(end + 1) * ns].to_vec(),
            centers: w.centers[end * ns..(end + 1) * ns].to_vec(),
            bounds: w.hi_all.clone(),
            dists: w.d_end.clone(),
            spheres: w.g_centers[end * ng..(end + 1) * ng].to_vec(),
        };
        w.ends.insert(bits(b), end_state);
        if let Some(e) = known {
            w.ends.insert(bits(a), e);
        }
        w.spans.push(Span {
            lo: 0,
            hi: steps,
            slot_lo: start,
            slot_hi: end,
            first: 0,
            end: w.entries.len(),
        });
        // breadth-first over the spans, all pairs together
        while !w.spans.is_empty() {
            w.next_spans.clear();
            w.next_entries.clear();
            for si in 0..w.spans.len() {
                let sp = w.spans[si];
                let len = sp.hi - sp.lo;
                // the entries the ends cannot certify, improving their bounds first
                w.keep.clear();
                for e in sp.first..sp.end {
                    let mut en = w.entries[e];
                    if en.group {
                        let step = w.g_step[en.pair as usize / no];
                        if !covers(len, step, en.lo, en.hi) {
                            w.keep.push(en);
                        }
                        continue;
                    }
                    let step = w.pairs[en.pair as usize].step;
                    if covers(len, step, en.lo, en.hi) {
                        continue;
                    }
                    if !en.lo_best {
                        let need = len as f64 * step - en.hi;
                        let (lo, _) =
                            evaluate(w, en.pair as usize, (sp.lo, sp.slot_lo), need, false)
                                .unwrap_or((0.0, true));
                        en.lo = en.lo.max(lo);
                        en.lo_best = true;
                    }
                    if !en.hi_best {
                        let need = len as f64 * step - en.lo;
                        let (hi, _) =
                            evaluate(w, en.pair as usize, (sp.hi, sp.slot_hi), need, false)
                                .unwrap_or((0.0, true));
                        en.hi = en.hi.max(hi);
                        en.hi_best = true;
                    }
                    if !covers(len, step, en.lo, en.hi) {
                        w.keep.push(en);
                    }
                }
                if w.keep.is_empty() {
                    continue;
                }
                // the middle state, for the entries left: each split into the two halves
                let mid = sp.lo + len / 2;
                let slot_mid = place(w, mid, states);
                let (l_len, r_len) = (mid - sp.lo, sp.hi - mid);
                w.mid.clear();
                for e in 0..w.keep.len() {
                    let en = w.keep[e];
                    if en.group {
                        // the body sphere at the middle; closer than its radius: its shapes
                        // one by one there, each bounded at the span's ends by the body's gaps
                        // (both ends proven free for them: a body sphere that far clear, or
                        // the segment's start)
                        let (g, o) = (en.pair as usize / no, en.pair as usize % no);
                        let c = gap(w, g, o, slot_mid);
                        if c >= groups[g].radius {
                            w.mid.push((en, c, true));
                            continue;
                        }
                        for &s in &groups[g].members {
                            let p = o * ns + s as usize;
                            let step = w.pairs[p].step;
                            let need =
                                (l_len as f64 * step - en.lo).max(r_len as f64 * step - en.hi);
                            let Some((c, best)) = evaluate(w, p, (mid, slot_mid), need, true)
                            else {
                                return false;
                            };
                            let member = Entry {
                                pair: p as u32,
                                group: false,
                                lo_best: false,
                                hi_best: false,
                                ..en
                            };
                            w.mid.push((member, c, best));
                        }
                        continue;
                    }
                    let step = w.pairs[en.pair as usize].step;
                    let need = (l_len as f64 * step - en.lo).max(r_len as f64 * step - en.hi);
                    let Some((c, best)) =
                        evaluate(w, en.pair as usize, (mid, slot_mid), need, true)
                    else {
                        return false;
                    };
                    w.mid.push((en, c, best));
                }
                for (half, (from, to, n)) in
                    [(sp.slot_lo, slot_mid, l_len), (slot_mid, sp.slot_hi, r_len)]
                        .into_iter()
                        .enumerate()
                {
                    let first = w.next_entries.len();
                    for &(en, c, best) in &w.mid {
                        let step = if en.group {
                            w.g_step[en.pair as usize / no]
                        } else {
                            w.pairs[en.pair as usize].step
                        };
                        let mut child = en;
                        if half == 0 {
                            (child.hi, child.hi_best) = (c, best);
                        } else {
                            (child.lo, child.lo_best) = (c, best);
                        }
                        if !covers(n, step, child.lo, child.hi) {
                            w.next_entries.push(child);
                        }
                    }
                    if w.next_entries.len() > first {
                        let (lo, hi) = if half == 0 {
                            (sp.lo, mid)
                        } else {
                            (mid, sp.hi)
                        };
                        w.next_spans.push(Span {
                            lo,
                            hi,
                            slot_lo: from,
                            slot_hi: to,
                            first,
                            end: w.next_entries.len(),
                        });
                    }
                }
            }
            std::mem::swap(&mut w.spans, &mut w.next_spans);
            std::mem::swap(&mut w.entries, &mut w.next_entries);
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use std::sync::{Arc, RwLock};

    use nalgebra::{Matrix4, Vector3, Vector6};
    use parry3d_f64::shape::SupportMap;

    use super::super::{RobotCollisionModel, Scene, Shape};
    use super::*;
    use crate::lie::se3;
    use crate::model::OpenChain;
    use crate::planning::StateValidity;
    use crate::planning::rng::Rng;

    /// The convex hull of `m` random points in a box of half extents `h` about `c`.
    fn blob(rng: &mut Rng, c: [f64; 3], h: [f64; 3], m: usize) -> Shape {
        let pts: Vec<[f64; 3]> = (0..m)
            .map(|_| std::array::from_fn(|i| c[i] + rng.range(-h[i], h[i])))
            .collect();
        Shape::convex_hull(&pts).unwrap()
    }

    fn pose(rng: &mut Rng, spread: f64) -> Matrix4<f64> {
        se3::exp(&Vector6::from_fn(|i, _| {
            if i < 3 {
                rng.range(-2.0, 2.0)
            } else {
                rng.range(-spread, spread)
            }
        }))
    }

    /// The number of bodies carrying two shapes or more.
    fn model_groups(shapes: &[(usize, Shape, Matrix4<f64>)]) -> usize {
        (0..5)
            .filter(|b| shapes.iter().filter(|s| s.0 == *b).count() > 1)
            .count()
    }

    /// A spatial 4R arm of convex hulls (a shoulder, two long links, a hand with two fingers;
    /// link 2 and the hand of several hulls each) with self-collision, among `obstacles` spheres, boxes and hulls, with a margin or not.
    fn arm(rng: &mut Rng, obstacles: usize, margin: f64) -> RobotChecker {
        let mut m = Matrix4::identity();
        m[(2, 3)] = 1.6;
        let z = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let y = |h: f64| Vector6::new(0.0, 1.0, 0.0, -h, 0.0, 0.0);
        let x = |h: f64| Vector6::new(1.0, 0.0, 0.0, 0.0, h, 0.0);
        let chain = OpenChain::from_space(m, vec![z, y(0.3), y(0.9), x(1.4)], false).unwrap();
        let links = (0..5).map(|k| (format!("l{k}"), k)).collect();
        let shapes = vec![
            (
                0,
                blob(rng, [0.0, 0.0, 0.1], [0.15, 0.15, 0.1], 30),
                Matrix4::identity(),
            ),
            (
                1,
                blob(rng, [0.0, 0.0, 0.2], [0.08, 0.08, 0.1], 30),
                Matrix4::identity(),
            ),
            (
                2,
                blob(rng, [0.0, 0.0, 0.6], [0.05, 0.05, 0.3], 40),
                Matrix4::identity(),
            ),
            (
                3,
                blob(rng, [0.0, 0.0, 1.15], [0.05, 0.05, 0.25], 40),
                Matrix4::identity(),
            ),
            (
                4,
                blob(rng, [0.0, 0.0, 1.5], [0.1, 0.04, 0.1], 30),
                Matrix4::identity(),
            ),
            // two fingers on the hand and a second hull on link 2: bodies of several shapes
            (
                4,
                blob(rng, [0.07, 0.0, 1.65], [0.02, 0.03, 0.06], 20),
                Matrix4::identity(),
            ),
            (
                4,
                blob(rng, [-0.07, 0.0, 1.65], [0.02, 0.03, 0.06], 20),
                Matrix4::identity(),
            ),
            (
                2,
                blob(rng, [0.06, 0.0, 0.45], [0.04, 0.04, 0.1], 20),
                Matrix4::identity(),
            ),
        ];
        assert_eq!(model_groups(&shapes), 2);
        let model = RobotCollisionModel::new(&chain, links, shapes, &[]).unwrap();
        assert!(!model.self_pairs().is_empty());
        let mut scene = Scene::new();
        for k in 0..obstacles {
            let t = pose(rng, 1.2);
            let s = match k % 3 {
                0 => Shape::sphere(rng.range(0.02, 0.1)).unwrap(),
                1 => Shape::cuboid([rng.range(0.02, 0.2), rng.range(0.02, 0.2), 0.1]).unwrap(),
                _ => blob(rng, [0.0; 3], [0.07, 0.05, 0.1], 20),
            };
            scene.add(s, t).unwrap();
        }
        RobotChecker::new(Arc::new(model), Arc::new(RwLock::new(scene)), 0.01, true)
            .unwrap()
            .with_margin(margin)
            .unwrap()
    }

    /// The number N of grid steps of the segment `a → b` and whether every grid state
    /// `a + (k/N)(b − a)`, k = 1..=N, is free, each checked on its own with `collides`.
    fn grid_verdict(c: &RobotChecker, scene: &Scene, a: &[f64], b: &[f64]) -> (usize, bool) {
        let n = c.steps(a, b);
        let mut q = vec![0.0; a.len()];
        let free = (1..=n).all(|k| {
            lerp(a, b, k as f64 / n as f64, &mut q);
            !c.collides(scene, &q)
        });
        (n, free)
    }

    /// The pair-by-pair segment check answers exactly as checking every state of the grid
    /// `k / N`, k = 1..=N, one by one with `collides`, on random segments of a spatial arm of
    /// hulls among many small hulls, spheres and boxes (self-collision on, with and without a
    /// margin), and evaluates at most the grid's states and the start.
    #[test]
    fn pair_by_pair_segments_equal_checking_every_grid_state() {
        let mut rng = Rng::new(11);
        for margin in [0.0, 0.03] {
            let c = arm(&mut rng, 30, margin);
            let scene = c.read_scene().clone();
            let (mut free, mut blocked, mut saved) = (0, 0, 0usize);
            for _ in 0..600 {
                let a: Vec<f64> = (0..4).map(|_| rng.range(-3.0, 3.0)).collect();
                if c.collides(&scene, &a) {
                    continue;
                }
                let b: Vec<f64> = a.iter().map(|x| x + rng.range(-1.0, 1.0)).collect();
                let (n, want) = grid_verdict(&c, &scene, &a, &b);
                let mut states = 0;
                assert_eq!(c.check_motion(&a, &b, &mut states), want, "{a:?} -> {b:?}");
                assert!(states <= n + 1, "{states} states of a grid of {n}");
                if want {
                    free += 1;
                    saved += n + 1 - states;
                } else {
                    blocked += 1;
                }
            }
            assert!(free > 50 && blocked > 50, "{free} free, {blocked} blocked");
            assert!(saved > 0);
        }
    }

    /// The same equivalence where the body spheres decide most: no self-collision, and small
    /// obstacles only in the shell the hand (a body of three hulls) sweeps, on short segments.
    #[test]
    fn body_sphere_certificates_equal_checking_every_grid_state() {
        let mut rng = Rng::new(23);
        let model = Arc::new(arm(&mut rng, 0, 0.0).model().clone());
        let mut scene = Scene::new();
        while scene.len() < 80 {
            let p: Vector3<f64> = Vector3::from_fn(|_, _| rng.range(-1.6, 1.6));
            let r = (p - Vector3::new(0.0, 0.0, 0.3)).norm();
            if !(0.8..1.35).contains(&r) {
                continue;
            }
            let mut t = Matrix4::identity();
            t.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
            let s = if scene.len().is_multiple_of(2) {
                Shape::sphere(rng.range(0.01, 0.04)).unwrap()
            } else {
                Shape::cuboid([rng.range(0.01, 0.06), rng.range(0.01, 0.06), 0.03]).unwrap()
            };
            scene.add(s, t).unwrap();
        }
        let c = RobotChecker::new(model, Arc::new(RwLock::new(scene)), 0.01, false).unwrap();
        let scene = c.read_scene().clone();
        let (mut free, mut blocked) = (0, 0);
        for _ in 0..1500 {
            let a: Vec<f64> = (0..4).map(|_| rng.range(-3.0, 3.0)).collect();
            if c.collides(&scene, &a) {
                continue;
            }
            let b: Vec<f64> = a.iter().map(|x| x + rng.range(-0.6, 0.6)).collect();
            let (_, want) = grid_verdict(&c, &scene, &a, &b);
            let mut states = 0;
            assert_eq!(c.check_motion(&a, &b, &mut states), want, "{a:?} -> {b:?}");
            if want {
                free += 1;
            } else {
                blocked += 1;
            }
        }
        assert!(
            free > 100 && blocked > 100,
            "{free} free, {blocked} blocked"
        );
    }

    /// Hill climbing on a hull's vertex graph finds the exhaustive support's value.
    #[test]
    fn hill_climbing_supports_equal_the_exhaustive_ones() {
        let mut rng = Rng::new(5);
        for _ in 0..20 {
            let s = blob(&mut rng, [0.1, -0.2, 0.3], [0.3, 0.1, 0.5], 80);
            let climb = s.climber(0).unwrap();
            let g = s.geometry().as_support_map().unwrap();
            for _ in 0..200 {
                let d = DVec3::new(
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                    rng.range(-1.0, 1.0),
                );
                let (a, b) = (climb.local_support_point(d), g.local_support_point(d));
                assert!((a.dot(d) - b.dot(d)).abs() < 1e-12);
            }
        }
    }

    /// The oriented boxes' gap is below the distance between the shapes (parry's), for random
    /// boxes and hulls, and equals it for boxes apart along a face normal.
    #[test]
    fn box_gaps_bound_the_distance() {
        let mut rng = Rng::new(9);
        let mut close = 0;
        for k in 0..400 {
            let a = if k % 2 == 0 {
                Shape::cuboid([0.3, 0.2, 0.5]).unwrap()
            } else {
                blob(&mut rng, [0.0; 3], [0.2, 0.3, 0.1], 30)
            };
            let b = blob(&mut rng, [0.1, 0.0, 0.0], [0.1, 0.2, 0.3], 30);
            let (pa, pb) = (
                pose::from_matrix(&pose(&mut rng, 1.0)),
                pose::from_matrix(&pose(&mut rng, 1.0)),
            );
            let d = parry3d_f64::query::distance(&pa, a.geometry(), &pb, b.geometry())
                .unwrap()
                .distance;
            let g = a.box_box_gap(&pa, &b, &pb);
            assert!(g <= d + 1e-9, "{g} > {d}");
            close += usize::from(g > 0.5 * d && d > 0.0);
        }
        assert!(close > 50, "{close}");
        let a = Shape::cuboid([0.2, 0.2, 0.2]).unwrap();
        let mut t = Matrix4::identity();
        t[(0, 3)] = 0.7;
        let g = a.box_box_gap(&Pose::IDENTITY, &a, &pose::from_matrix(&t));
        assert!((g - 0.5).abs() < 1e-9, "{g}");
    }
}
