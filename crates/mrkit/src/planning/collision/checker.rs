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

/// The prediction distance (m) of the first pair measured by [`RobotChecker::distance`]: farther
/// than any two shapes of a scene are apart.
const FAR: f64 = 1e9;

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
}

/// `|a − b| > r`, i.e. two bounding spheres of radii summing to `r` are apart.
#[inline(always)]
fn apart(a: &Vector3<f64>, b: &Vector3<f64>, r: f64) -> bool {
    (a - b).norm_squared() > r * r
}

/// The broad phase of a pair: bounding spheres apart, or either sphere clear of the other
/// shape's oriented box.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn pair_misses(
    a: &super::Shape,
    pa: &Pose,
    ca: &Vector3<f64>,
    b: &super::Shape,
    pb: &Pose,
    cb: &Vector3<f64>,
) -> bool {
    let (ra, rb) = (a.bounding_radius(), b.bounding_radius());
    apart(ca, cb, ra + rb)
        || a.box_misses_ball(pa, pose::vec(cb), rb)
        || b.box_misses_ball(pb, pose::vec(ca), ra)
}

/// parry's boolean test; a pair of shapes it cannot test counts as colliding (never reached with
/// the shapes of [`Shape`](super::Shape), all of which parry pairs).
#[inline]
fn intersects(
    p1: &Pose,
    g1: &dyn parry3d_f64::shape::Shape,
    p2: &Pose,
    g2: &dyn parry3d_f64::shape::Shape,
) -> bool {
    query::intersection_test(p1, g1, p2, g2).map_or(true, |r| r.intersecting)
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
        })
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
                    ) {
                        continue;
                    }
                    if intersects(
                        &ws.iso[k],
                        s.shape.geometry(),
                        ob.iso(),
                        ob.shape.geometry(),
                    ) {
                        return true;
                    }
                }
            }
            if self.self_collision {
                for &(i, j) in m.self_pairs() {
                    let (i, j) = (i as usize, j as usize);
                    let (a, b) = (&shapes[i].shape, &shapes[j].shape);
                    if apart(
                        &ws.centers[i],
                        &ws.centers[j],
                        a.bounding_radius() + b.bounding_radius(),
                    ) {
                        continue;
                    }
                    if intersects(&ws.iso[i], a.geometry(), &ws.iso[j], b.geometry()) {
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
    /// distance so far are skipped.
    pub fn distance(&self, theta: &[f64]) -> Result<Option<Closest>> {
        self.check_theta(theta)?;
        let scene = self.read_scene();
        Ok(WORKSPACE.with(|ws| {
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
                if lower >= cap {
                    return;
                }
                // parry's contact with a prediction distance: the signed distance and the
                // points, for separated pairs within the prediction and overlapping ones
                // (the first pair measured gets a prediction beyond any robot's workspace)
                let prediction = if cap.is_finite() { cap.max(0.0) } else { FAR };
                if let Ok(Some(c)) =
                    query::contact(pa, ga.geometry(), pb, gb.geometry(), prediction)
                {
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
        }))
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
                let c = query::contact(&pa, ga, &pb, gb, FAR);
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
}
