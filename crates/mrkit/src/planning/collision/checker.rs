//! A robot in a scene at a resolution: collision and distance queries at a configuration, and
//! the [`StateValidity`] the planners use.

use std::cell::RefCell;
use std::sync::{Arc, RwLock, RwLockReadGuard};

use nalgebra::Vector3;
use parry3d_f64::math::Pose;
use parry3d_f64::query;

use super::pose;
use super::robot::RobotCollisionModel;
use super::scene::Scene;
use crate::error::{MrError, Result};
use crate::planning::StateValidity;

/// Which two shapes a distance is between.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairKind {
    /// Robot shape `shape` (an index into the model's shapes) and scene obstacle `obstacle`.
    Obstacle { shape: usize, obstacle: usize },
    /// Two robot shapes (self-collision).
    SelfPair { a: usize, b: usize },
}

/// The nearest pair at a configuration: the signed `distance` (negative: the penetration depth
/// of overlapping shapes) and the nearest (or deepest) points of each, in {s}.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Closest {
    pub distance: f64,
    pub pair: PairKind,
    pub point_a: Vector3<f64>,
    pub point_b: Vector3<f64>,
}

/// parry's query `f`, with a panic inside parry (its EPA indexes out of bounds on some
/// degenerate simplices, as at coordinates near 1e300) turned into `None`.
#[inline]
pub(super) fn guarded<T>(f: impl FnOnce() -> T) -> Option<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).ok()
}

/// Per-thread scratch space of the queries: body poses, shape poses, bounding-sphere centres.
#[derive(Default)]
struct Workspace {
    bodies: Vec<Pose>,
    iso: Vec<Pose>,
    centers: Vec<Vector3<f64>>,
}

thread_local! {
    static WORKSPACE: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// A robot's collision model in a shared scene, checked at `resolution` along segments.
///
/// The scene is shared (`Arc<RwLock<Scene>>`): obstacles added to it are seen by the next query.
#[derive(Debug, Clone)]
pub struct RobotChecker {
    model: Arc<RobotCollisionModel>,
    scene: Arc<RwLock<Scene>>,
    resolution: f64,
    self_collision: bool,
    /// Shapes closer than this (m) count as colliding (MoveIt's padding); 0 by default.
    margin: f64,
}

/// `|a − b| > r`, i.e. two bounding spheres of radii summing to `r` are apart.
#[inline(always)]
fn apart(a: &Vector3<f64>, b: &Vector3<f64>, r: f64) -> bool {
    (a - b).norm_squared() > r * r
}

/// The broad phase of a pair: bounding spheres more than `margin` apart, or either sphere
/// (grown by `margin`) clear of the other shape's oriented box.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn pair_misses(
    a: &super::Shape,
    pa: &Pose,
    ca: &Vector3<f64>,
    b: &super::Shape,
    pb: &Pose,
    cb: &Vector3<f64>,
    margin: f64,
) -> bool {
    let (ra, rb) = (a.bounding_radius() + margin, b.bounding_radius() + margin);
    apart(ca, cb, ra + rb - margin)
        || a.box_misses_ball(pa, pose::vec(cb), rb)
        || b.box_misses_ball(pb, pose::vec(ca), ra)
}

/// parry's boolean test; a pair of shapes it cannot test counts as colliding (never reached with
/// the shapes of [`Shape`](super::Shape), all of which parry pairs), and so does a pair on which
/// parry fails. With a `margin` > 0, "closer than the margin" (parry's contact within that prediction).
#[inline]
pub(super) fn intersects(
    p1: &Pose,
    g1: &dyn parry3d_f64::shape::Shape,
    p2: &Pose,
    g2: &dyn parry3d_f64::shape::Shape,
    margin: f64,
) -> bool {
    if margin > 0.0 {
        return guarded(|| query::contact(p1, g1, p2, g2, margin))
            .and_then(|r| r.ok())
            .is_none_or(|c| c.is_some_and(|c| c.dist < margin));
    }
    guarded(|| query::intersection_test(p1, g1, p2, g2))
        .and_then(|r| r.ok())
        .is_none_or(|r| r.intersecting)
}

impl RobotChecker {
    /// `model` in `scene`; segments are checked so that no point of the robot moves more than
    /// `resolution` (m, > 0) between two checked states. `self_collision` checks the model's
    /// self pairs too.
    pub fn new(
        model: Arc<RobotCollisionModel>,
        scene: Arc<RwLock<Scene>>,
        resolution: f64,
        self_collision: bool,
    ) -> Result<Self> {
        if !resolution.is_finite() || !(resolution > 0.0) {
            return Err(MrError::invalid(
                "resolution",
                format!("expected a positive distance in metres, got {resolution}"),
            ));
        }
        Ok(RobotChecker {
            model,
            scene,
            resolution,
            self_collision,
            margin: 0.0,
        })
    }

    /// The checker with shapes closer than `margin` (m, ≥ 0) counted as colliding.
    pub fn with_margin(mut self, margin: f64) -> Result<Self> {
        if !margin.is_finite() || !(margin >= 0.0) {
            return Err(MrError::invalid(
                "margin",
                format!("expected a non-negative distance in metres, got {margin}"),
            ));
        }
        self.margin = margin;
        Ok(self)
    }

    pub fn margin(&self) -> f64 {
        self.margin
    }

    pub fn model(&self) -> &RobotCollisionModel {
        &self.model
    }

    pub fn scene(&self) -> &Arc<RwLock<Scene>> {
        &self.scene
    }

    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    pub fn self_collision(&self) -> bool {
        self.self_collision
    }

    /// A read lock on the scene (a poisoned lock still holds a consistent scene: writers only
    /// push whole obstacles).
    pub fn read_scene(&self) -> RwLockReadGuard<'_, Scene> {
        self.scene.read().unwrap_or_else(|e| e.into_inner())
    }

    fn check_theta(&self, theta: &[f64]) -> Result<()> {
        let n = self.model.dof();
        if theta.len() != n {
            return Err(MrError::shape(
                "theta",
                format!("({n},)"),
                format!("({},)", theta.len()),
            ));
        }
        if theta.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite("theta"));
        }
        Ok(())
    }

    /// Whether the robot at `theta` touches an obstacle or (with self-collision on) itself.
    pub fn in_collision(&self, theta: &[f64]) -> Result<bool> {
        self.check_theta(theta)?;
        Ok(self.collides(&self.read_scene(), theta))
    }

    /// [`in_collision`](Self::in_collision) for `theta` of length n with finite entries, in a
    /// scene already locked (the batched and planner paths).
    pub fn collides(&self, scene: &Scene, theta: &[f64]) -> bool {
        WORKSPACE.with(|ws| {
            let ws = &mut *ws.borrow_mut();
            let m = &*self.model;
            m.place(theta, &mut ws.bodies, &mut ws.iso, &mut ws.centers);
            let shapes = m.shapes();
            for ob in scene.obstacles() {
                for (k, s) in shapes.iter().enumerate() {
                    if pair_misses(
                        &s.shape,
                        &ws.iso[k],
                        &ws.centers[k],
                        &ob.shape,
                        ob.iso(),
                        &ob.center,
                        self.margin,
                    ) {
                        continue;
                    }
                    if intersects(
                        &ws.iso[k],
                        s.shape.geometry(),
                        ob.iso(),
                        ob.shape.geometry(),
                        self.margin,
                    ) {
                        return true;
                    }
                }
            }
            if self.self_collision {
                for &(i, j) in m.self_pairs() {
                    let (i, j) = (i as usize, j as usize);
                    let (a, b) = (&shapes[i].shape, &shapes[j].shape);
                    let (pi, pj) = (&ws.iso[i], &ws.iso[j]);
                    let (ci, cj) = (&ws.centers[i], &ws.centers[j]);
                    if pair_misses(a, pi, ci, b, pj, cj, self.margin) {
                        continue;
                    }
                    if intersects(pi, a.geometry(), pj, b.geometry(), self.margin) {
                        return true;
                    }
                }
            }
            false
        })
    }

    /// `in_collision` for each of the `thetas.len() / n` configurations stored row after row,
    /// into `out`, on this thread (the bindings split large batches over threads).
    pub fn collides_batch(&self, scene: &Scene, thetas: &[f64], out: &mut [bool]) {
        let n = self.model.dof().max(1);
        for (q, o) in thetas.chunks_exact(n).zip(out.iter_mut()) {
            *o = self.collides(scene, q);
        }
    }

    /// The nearest pair of shapes at `theta` (robot–obstacle, and robot–robot over the self
    /// pairs when self-collision is on), or `None` when there is no pair to measure (an empty
    /// scene and no self pairs). Pairs whose bounding spheres are farther apart than the best
    /// distance so far are skipped. A pair parry fails on is a `Numerical` error.
    pub fn distance(&self, theta: &[f64]) -> Result<Option<Closest>> {
        self.check_theta(theta)?;
        let scene = self.read_scene();
        let mut failed: Option<PairKind> = None;
        let mut measured = false;
        let best = WORKSPACE.with(|ws| {
            let ws = &mut *ws.borrow_mut();
            let m = &*self.model;
            m.place(theta, &mut ws.bodies, &mut ws.iso, &mut ws.centers);
            let shapes = m.shapes();
            let mut best: Option<Closest> = None;
            let mut consider = |pa: &Pose,
                                ga: &super::Shape,
                                ca: &Vector3<f64>,
                                pb: &Pose,
                                gb: &super::Shape,
                                cb: &Vector3<f64>,
                                pair: PairKind| {
                let lower = (ca - cb).norm() - ga.bounding_radius() - gb.bounding_radius();
                let cap = best.map_or(f64::INFINITY, |b| b.distance);
                if lower >= cap && cap.is_finite() {
                    return;
                }
                measured = true;
                // parry's contact with a prediction distance: the signed distance and the
                // points, for separated pairs within the prediction and overlapping ones. The
                // pair is at most `|ca − cb| + ra + rb` apart (two points of the spheres), so
                // that prediction always finds it.
                let upper = (ca - cb).norm() + ga.bounding_radius() + gb.bounding_radius();
                let prediction = cap.min(upper * (1.0 + 1e-9)).max(0.0);
                let found =
                    guarded(|| query::contact(pa, ga.geometry(), pb, gb.geometry(), prediction));
                let Some(found) = found else {
                    failed.get_or_insert(pair);
                    return;
                };
                if let Ok(Some(c)) = found {
                    if c.dist < cap {
                        best = Some(Closest {
                            distance: c.dist,
                            pair,
                            point_a: pose::point(c.point1),
                            point_b: pose::point(c.point2),
                        });
                    }
                }
            };
            for (io, ob) in scene.obstacles().iter().enumerate() {
                for (k, s) in shapes.iter().enumerate() {
                    consider(
                        &ws.iso[k],
                        &s.shape,
                        &ws.centers[k],
                        ob.iso(),
                        &ob.shape,
                        &ob.center,
                        PairKind::Obstacle {
                            shape: k,
                            obstacle: io,
                        },
                    );
                }
            }
            if self.self_collision {
                for &(i, j) in m.self_pairs() {
                    let (i, j) = (i as usize, j as usize);
                    consider(
                        &ws.iso[i],
                        &shapes[i].shape,
                        &ws.centers[i],
                        &ws.iso[j],
                        &shapes[j].shape,
                        &ws.centers[j],
                        PairKind::SelfPair { a: i, b: j },
                    );
                }
            }
            best
        });
        if best.is_none() && measured && failed.is_none() {
            return Err(MrError::numerical(
                "the narrow phase found no distance: the shapes are beyond the collision \
                 library's range",
            ));
        }
        if let Some(pair) = failed {
            return Err(MrError::numerical(format!(
                "the narrow phase failed on the pair {pair:?} (coordinates beyond the collision \
                 library's range?)"
            )));
        }
        Ok(best)
    }

    /// The number of equal steps for the segment `a → b` (section 10.3): no point of the robot
    /// moves more than the resolution between two checked states, since a point moves at most
    /// `Σ_i r_i |Δθ_i|` ([`RobotCollisionModel::max_displacement`]).
    pub fn steps(&self, a: &[f64], b: &[f64]) -> usize {
        let d = self.model.max_displacement(a, b);
        if !d.is_finite() {
            return usize::MAX;
        }
        // d / resolution below 2^52 converts exactly; beyond, the saturating cast is a bound
        ((d / self.resolution).ceil() as usize).max(1)
    }
}

impl StateValidity for RobotChecker {
    fn dim(&self) -> usize {
        self.model.dof()
    }

    /// Free of collisions; a configuration of the wrong length or with NaN entries is invalid.
    fn is_valid(&self, q: &[f64]) -> bool {
        if q.len() != self.model.dof() || q.iter().any(|x| !x.is_finite()) {
            return false;
        }
        !self.collides(&self.read_scene(), q)
    }

    fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
        self.steps(a, b)
    }

    /// The states of the default bisection, certified pair by pair (section 10.3; adaptive
    /// dynamic collision checking, see `segment.rs`).
    ///
    /// Along the segment, joint i moves the points of body k at most `r_ki |b_i − a_i|`
    /// ([`RobotCollisionModel::body_radii`]), so body k moves at most `D_k0 = Σ_{i<k} r_ki
    /// |b_i − a_i|` in {s}, and relative to body j < k at most `D_kj = Σ_{j≤i<k} r_ki |b_i −
    /// a_i|` (joints before j move both bodies rigidly, which changes no distance between
    /// them). Each shape uses the smaller per-segment bound of `motion_bound.rs` (its
    /// bounding-sphere centre's distances from the joint axes at the segment's ends in place of
    /// the worst case `r_ki`). A pair more than `d_lo` apart at grid state `lo` and `d_hi` at `hi` is therefore
    /// apart at every grid state between them when `(hi − lo) D / N < d_lo + d_hi` (N: the
    /// number of steps); spans that are not certified are bisected for that pair alone. Every
    /// grid state is either proven free for every pair or decided by the same test as
    /// [`collides`](RobotChecker::collides), so the answer is that of checking every state of
    /// the grid, and the states whose forward kinematics are evaluated are a subset of it.
    ///
    /// The start `a` is not checked (a segment's start is a free tree node), but the pairs'
    /// clearances there are bounded when the segment has inner states.
    fn check_motion(&self, a: &[f64], b: &[f64], states: &mut usize) -> bool {
        let n = self.model.dof();
        if a.len() != n || b.len() != n || a.iter().chain(b).any(|x| !x.is_finite()) {
            return false;
        }
        self.check_segment(a, b, self.steps(a, b), states)
    }
}

/// `D_kj` of [`RobotChecker::check_motion`] for the segment `a → b`, at `[k (n + 1) + j]`
/// (bodies 0 ≤ j ≤ k ≤ n; 0 where j ≥ k): section 10.3's worst case, which the per-segment
/// bound of `motion_bound.rs` never exceeds (its tests compare the two).
#[cfg(test)]
pub(super) fn segment_rates(model: &RobotCollisionModel, a: &[f64], b: &[f64]) -> Vec<f64> {
    let nb = model.dof() + 1;
    let mut out = vec![0.0; nb * nb];
    for (k, r) in model.body_radii().iter().enumerate() {
        // D_kj = Σ_{j≤i<k} r_ki |Δθ_i|, summed from i = k − 1 down
        let mut sum = 0.0;
        for j in (0..k).rev() {
            sum += r[j] * (b[j] - a[j]).abs();
            out[k * nb + j] = sum;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::Shape;
    use super::*;
    use crate::model::OpenChain;
    use nalgebra::{Matrix4, Vector6};

    fn cube() -> (Vec<[f64; 3]>, Vec<[u32; 3]>) {
        let v: Vec<[f64; 3]> = (0..8)
            .map(|k| [(k & 1) as f64, ((k >> 1) & 1) as f64, ((k >> 2) & 1) as f64])
            .collect();
        #[rustfmt::skip]
        let f = vec![[0, 1, 3], [0, 3, 2], [4, 6, 7], [4, 7, 5], [0, 4, 5], [0, 5, 1],
                     [2, 3, 7], [2, 7, 6], [0, 2, 6], [0, 6, 4], [1, 5, 7], [1, 7, 3]];
        (v, f)
    }

    fn every_kind() -> Vec<Shape> {
        let (v, f) = cube();
        vec![
            Shape::sphere(0.3).unwrap(),
            Shape::cuboid([0.2, 0.3, 0.4]).unwrap(),
            Shape::capsule([0.0; 3], [0.0, 0.0, 0.5], 0.1).unwrap(),
            Shape::cylinder(0.2, 0.6).unwrap(),
            Shape::convex_hull(&v).unwrap(),
            Shape::trimesh(&v, &f).unwrap(),
        ]
    }

    /// Every pair of shape kinds is answered by parry (an unsupported pair would count as a
    /// collision in `collides` and be skipped in `distance`).
    #[test]
    fn parry_answers_every_pair_of_kinds() {
        let far = pose::from_matrix(&crate::lie::se3::exp(&Vector6::new(
            0.3, 0.2, 0.1, 3.0, 0.5, 0.2,
        )));
        for a in every_kind() {
            for b in every_kind() {
                let (ga, gb) = (a.geometry(), b.geometry());
                let pa = a.geometry_pose(&Pose::IDENTITY);
                let pb = b.geometry_pose(&far);
                let hit = query::intersection_test(&pa, ga, &pb, gb);
                assert!(
                    matches!(hit, Ok(r) if !r.intersecting),
                    "{:?} {:?}",
                    a.kind(),
                    b.kind()
                );
                let c = query::contact(&pa, ga, &pb, gb, 1e9);
                assert!(
                    matches!(c, Ok(Some(c)) if c.dist > 1.0),
                    "{:?} {:?}",
                    a.kind(),
                    b.kind()
                );
            }
        }
    }

    /// A planar 2R arm of capsules (links of 1 m along x) and a sphere: the closed-form distance,
    /// and segment steps from the radii (joint 1 reaches 2.05 m, joint 2 reaches 1.05 m).
    #[test]
    fn planar_arm_against_a_sphere() {
        let mut m = Matrix4::identity();
        m[(0, 3)] = 2.0;
        let s1 = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let s2 = Vector6::new(0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
        let chain = OpenChain::from_space(m, vec![s1, s2], false).unwrap();
        let links = vec![
            ("base".to_string(), 0),
            ("l1".to_string(), 1),
            ("l2".to_string(), 2),
        ];
        let shapes = vec![
            (
                1,
                Shape::capsule([0.0; 3], [1.0, 0.0, 0.0], 0.05).unwrap(),
                Matrix4::identity(),
            ),
            (
                2,
                Shape::capsule([1.0, 0.0, 0.0], [2.0, 0.0, 0.0], 0.05).unwrap(),
                Matrix4::identity(),
            ),
        ];
        let model = RobotCollisionModel::new(&chain, links, shapes, &[]).unwrap();
        assert!(model.self_pairs().is_empty()); // adjacent bodies
        assert!((model.radii()[0] - 2.05).abs() < 1e-12 && (model.radii()[1] - 1.05).abs() < 1e-12);
        let mut scene = Scene::new();
        let mut t = Matrix4::identity();
        t[(0, 3)] = 1.5;
        t[(1, 3)] = 1.0;
        scene.add(Shape::sphere(0.3).unwrap(), t).unwrap();
        let c =
            RobotChecker::new(Arc::new(model), Arc::new(RwLock::new(scene)), 0.01, true).unwrap();
        let d = c.distance(&[0.0, 0.0]).unwrap().unwrap();
        assert!((d.distance - 0.65).abs() < 1e-9);
        assert_eq!(
            d.pair,
            PairKind::Obstacle {
                shape: 1,
                obstacle: 0
            }
        );
        assert!(!c.in_collision(&[0.0, 0.0]).unwrap());
        // link 2 turned by 1.2 rad: its tip (1.36, 0.93) is 0.15 m from the centre
        assert!(c.in_collision(&[0.0, 1.2]).unwrap());
        assert_eq!(c.segment_steps(&[0.0, 0.0], &[0.1, 0.0]), 21); // 2.05 * 0.1 / 0.01 = 20.5
        assert!(c.in_collision(&[0.0]).is_err());
        assert!(RobotChecker::new(c.model.clone(), c.scene.clone(), 0.0, true).is_err());
    }

    /// The checker's own segment checks answer exactly as the plain bisection over the same
    /// grid of states does (the plain one evaluates every state), with no more states: a
    /// planar 3R arm folding onto itself among spheres and boxes, on random segments.
    #[test]
    fn segment_checks_agree_with_the_plain_bisection() {
        struct Plain<'a>(&'a RobotChecker);
        impl StateValidity for Plain<'_> {
            fn dim(&self) -> usize {
                self.0.dim()
            }
            fn is_valid(&self, q: &[f64]) -> bool {
                self.0.is_valid(q)
            }
            fn segment_steps(&self, a: &[f64], b: &[f64]) -> usize {
                self.0.segment_steps(a, b)
            }
        }
        let mut m = Matrix4::identity();
        m[(0, 3)] = 2.4;
        let z = |x: f64| Vector6::new(0.0, 0.0, 1.0, 0.0, -x, 0.0);
        let chain = OpenChain::from_space(m, vec![z(0.0), z(1.0), z(1.8)], false).unwrap();
        let links = (0..4).map(|k| (format!("l{k}"), k)).collect();
        let capsule = |a: f64, b: f64| Shape::capsule([a, 0.0, 0.0], [b, 0.0, 0.0], 0.05).unwrap();
        let shapes = vec![
            (1, capsule(0.0, 1.0), Matrix4::identity()),
            (2, capsule(1.0, 1.8), Matrix4::identity()),
            (3, capsule(1.8, 2.4), Matrix4::identity()),
        ];
        let model = RobotCollisionModel::new(&chain, links, shapes, &[]).unwrap();
        assert_eq!(model.self_pairs(), &[(0, 2)]);
        // body 3 (x from 1.8 to 2.45) about joint 1's axis, joint 2's (x = 1) and its own
        let r3 = &model.body_radii()[3];
        assert!((r3[0] - 2.45).abs() < 1e-12 && (r3[1] - 1.45).abs() < 1e-12);
        assert!((r3[2] - 0.65).abs() < 1e-12 && model.body_radii()[1][1] == 0.0);
        let mut scene = Scene::new();
        let mut rng = crate::planning::rng::Rng::new(3);
        for k in 0..6 {
            let mut t = Matrix4::identity();
            t[(0, 3)] = rng.range(-2.5, 2.5);
            t[(1, 3)] = rng.range(-2.5, 2.5);
            let s = if k % 2 == 0 {
                Shape::sphere(rng.range(0.05, 0.3)).unwrap()
            } else {
                Shape::cuboid([rng.range(0.1, 0.5), rng.range(0.1, 0.5), 0.2]).unwrap()
            };
            scene.add(s, t).unwrap();
        }
        let c =
            RobotChecker::new(Arc::new(model), Arc::new(RwLock::new(scene)), 0.01, true).unwrap();
        let (mut fewer, mut free, mut blocked) = (0, 0, 0);
        for _ in 0..400 {
            let a: Vec<f64> = (0..3).map(|_| rng.range(-3.0, 3.0)).collect();
            if !c.is_valid(&a) {
                continue;
            }
            let b: Vec<f64> = a.iter().map(|x| x + rng.range(-1.0, 1.0)).collect();
            let (mut mine, mut plain) = (0, 0);
            let ok = c.check_motion(&a, &b, &mut mine);
            assert_eq!(
                ok,
                Plain(&c).check_motion(&a, &b, &mut plain),
                "{a:?} -> {b:?}"
            );
            assert!(mine <= plain + 1, "{mine} > {plain} + the start");
            if ok {
                free += 1;
                fewer += usize::from(mine < plain);
            } else {
                blocked += 1;
            }
        }
        assert!(free > 50 && blocked > 50, "{free} free, {blocked} blocked");
        assert!(
            fewer > free / 2,
            "the segment checks saved states on only {fewer} of {free}"
        );
    }
}
