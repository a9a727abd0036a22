//! A robot's collision model: shapes fixed to the bodies of a serial chain, posed by the product
//! of exponentials (eq. 4.14), the pairs checked for self-collision, and the per-joint radii of
//! the segment bound of section 10.3.

use nalgebra::{Matrix4, Vector3, Vector6};
use parry3d_f64::math::Pose;

use super::body_spheres::{BodySphere, body_spheres};
use super::motion_bound::{Axis, axes};
use super::pose;
use super::shape::Shape;
use crate::error::{MrError, Result};
use crate::lie::{Se3, se3};
use crate::model::{JointType, OpenChain};

/// One shape of the robot: on link `link` (an index into the model's link names), which rides
/// on body `body` (moved by joints `1..=body`; 0 is the base), at pose `home` in {s} when
/// θ = 0. At θ its pose is `e^{[S_1]θ_1} ⋯ e^{[S_body]θ_body} home`.
#[derive(Debug, Clone)]
pub struct RobotShape {
    pub link: usize,
    pub body: usize,
    pub shape: Shape,
    pub home: Matrix4<f64>,
}

/// The constant collision description of a robot (see the module docs).
#[derive(Debug, Clone)]
pub struct RobotCollisionModel {
    /// Unique to this model's contents (clones share it), for caches of its placements.
    id: u64,
    screws: Vec<Vector6<f64>>,
    link_names: Vec<String>,
    shapes: Vec<RobotShape>,
    /// `home` as parry poses of the geometry, and the bounding-sphere centres in {s} at θ = 0.
    home_iso: Vec<Pose>,
    home_center: Vec<Vector3<f64>>,
    pairs: Vec<(u32, u32)>,
    /// Joint i moves no point of the robot farther than `radii[i] |Δθ_i|` (revolute) or
    /// `|Δθ_i|` (prismatic, `radii[i] = 1`).
    radii: Vec<f64>,
    /// `body_radii[k][i]`: the same bound for the points of body k alone (0 for i ≥ k: joint
    /// i does not move body k); `radii[i]` is the largest over k.
    body_radii: Vec<Vec<f64>>,
    /// The joints' axes at θ = 0 (`None`: prismatic), for the per-segment motion bound.
    axes: Vec<Option<Axis>>,
    /// One sphere per body of two shapes or more, holding them all.
    body_spheres: Vec<BodySphere>,
}

/// The point of line `(q1, w1)` nearest line `(q2, w2)` (unit directions); for parallel lines,
/// the projection of `q2`.
fn nearest_on_line(
    q1: &Vector3<f64>,
    w1: &Vector3<f64>,
    q2: &Vector3<f64>,
    w2: &Vector3<f64>,
) -> Vector3<f64> {
    let d = q2 - q1;
    let b = w1.dot(w2);
    let den = 1.0 - b * b;
    let t = if den > 1e-12 {
        (w1.dot(&d) - b * w2.dot(&d)) / den
    } else {
        w1.dot(&d)
    };
    q1 + w1 * t
}

impl RobotCollisionModel {
    /// A model of `chain` with shapes on named links.
    ///
    /// `links` gives each link's name and body (0..=n); `shapes` holds `(link index, shape,
    /// home pose in {s})`. Self-collision is checked between shapes on different bodies except
    /// adjacent ones (bodies a < b with no shape on any body between them: they touch at the
    /// joint) and the link-name pairs of `allowed` (in either order; an unknown name is an
    /// error naming `allowed`).
    pub fn new(
        chain: &OpenChain,
        links: Vec<(String, usize)>,
        shapes: Vec<(usize, Shape, Matrix4<f64>)>,
        allowed: &[(String, String)],
    ) -> Result<Self> {
        let n = chain.dof();
        if let Some((name, b)) = links.iter().find(|(_, b)| *b > n) {
            return Err(MrError::invalid(
                "links",
                format!("link '{name}' rides on body {b}, but the chain has {n} joints"),
            ));
        }
        let mut rs = Vec::with_capacity(shapes.len());
        for (k, (link, shape, home)) in shapes.into_iter().enumerate() {
            let Some((_, body)) = links.get(link) else {
                return Err(MrError::invalid(
                    "shapes",
                    format!(
                        "shape {k} names link {link}, but there are {} links",
                        links.len()
                    ),
                ));
            };
            se3::check(&home, "shapes")?;
            rs.push(RobotShape {
                link,
                body: *body,
                shape,
                home: se3::project(&home),
            });
        }
        let index = |name: &str| {
            links.iter().position(|(l, _)| l == name).ok_or_else(|| {
                MrError::invalid(
                    "allowed",
                    format!(
                        "unknown link '{name}' (the links: {})",
                        links
                            .iter()
                            .map(|(l, _)| l.as_str())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                )
            })
        };
        let mut allowed_idx = Vec::with_capacity(allowed.len());
        for (a, b) in allowed {
            let (ia, ib) = (index(a)?, index(b)?);
            allowed_idx.push((ia.min(ib), ia.max(ib)));
        }
        let mut has_shape = vec![false; n + 1];
        for s in &rs {
            has_shape[s.body] = true;
        }
        let adjacent = |a: usize, b: usize| {
            let (lo, hi) = (a.min(b), a.max(b));
            lo == hi || has_shape[lo + 1..hi].iter().all(|h| !h)
        };
        let mut pairs = Vec::new();
        for i in 0..rs.len() {
            for j in i + 1..rs.len() {
                let (a, b) = (&rs[i], &rs[j]);
                let key = (a.link.min(b.link), a.link.max(b.link));
                if !adjacent(a.body, b.body) && !allowed_idx.contains(&key) {
                    pairs.push((i as u32, j as u32));
                }
            }
        }
        let home_iso = rs
            .iter()
            .map(|s| s.shape.geometry_pose(&pose::from_matrix(&s.home)))
            .collect();
        let home_center: Vec<Vector3<f64>> = rs
            .iter()
            .map(|s| {
                s.home.fixed_view::<3, 3>(0, 0) * s.shape.bounding_center()
                    + s.home.fixed_view::<3, 1>(0, 3)
            })
            .collect();
        let spheres = body_spheres(&rs, &home_center);
        let mut model = RobotCollisionModel {
            id: super::scene::fresh_id(),
            screws: chain.screws_space().to_vec(),
            link_names: links.into_iter().map(|(l, _)| l).collect(),
            shapes: rs,
            home_iso,
            home_center,
            pairs,
            radii: Vec::new(),
            body_radii: Vec::new(),
            axes: axes(chain.screws_space()),
            body_spheres: spheres,
        };
        model.body_radii = model.joint_radii(chain)?;
        model.radii = (0..n)
            .map(|i| model.body_radii.iter().map(|r| r[i]).fold(0.0, f64::max))
            .collect();
        Ok(model)
    }

    /// Section 10.3's bound: for each joint i, the largest distance from its axis of any point
    /// of the bodies it moves, over all configurations of the joints beyond it.
    ///
    /// A point p of body j ≥ i satisfies `|p − a_i| ≤ Σ_{k=i}^{j−1} |a_{k+1} − a_k| + |p − a_j|`
    /// for points a_k on the joint axes: a_{k+1} and a_k are both fixed in body k, so each term
    /// is its value at θ = 0 (plus the travel `max(|lower|, |upper|)` of a prismatic joint
    /// k + 1, whose two sides slide apart, and `|h| max(|lower|, |upper|)` of a helical joint
    /// k + 1 of pitch `h = ω·v`, whose sides slide along its axis). Body i itself turns about
    /// axis i, so its distances from the axis are taken exactly. A helical joint i adds its
    /// pitch `|h|` (its points also move along the axis at `|h| |θ̇_i|`). Returns the
    /// bound per body and joint (`[k][i]`, bodies 0..=n).
    fn joint_radii(&self, chain: &OpenChain) -> Result<Vec<Vec<f64>>> {
        let n = self.screws.len();
        let joints = chain.joints();
        // a point on each axis at θ = 0, and the unit direction
        let mut q: Vec<Vector3<f64>> = Vec::with_capacity(n);
        let w: Vec<Vector3<f64>> = self
            .screws
            .iter()
            .map(|s| {
                let (w, v) = se3::split(s);
                if w.norm_squared() > 0.0 { w } else { v }
            })
            .collect();
        for s in &self.screws {
            let (w, v) = se3::split(s);
            q.push(if w.norm_squared() > 0.0 {
                w.cross(&v)
            } else {
                Vector3::zeros()
            });
        }
        // choose a_k on axis k nearest axis k+1 (the last: nearest the body's shapes)
        let mut a = vec![Vector3::zeros(); n];
        for k in (0..n).rev() {
            if joints[k].kind == JointType::Prismatic {
                continue;
            }
            a[k] = if k + 1 < n && joints[k + 1].kind == JointType::Revolute {
                nearest_on_line(&q[k], &w[k], &q[k + 1], &w[k + 1])
            } else {
                let on: Vec<&Vector3<f64>> = (0..self.shapes.len())
                    .filter(|&s| self.shapes[s].body > k)
                    .map(|s| &self.home_center[s])
                    .collect();
                let c = if on.is_empty() {
                    q[k]
                } else {
                    on.iter().copied().sum::<Vector3<f64>>() / on.len() as f64
                };
                q[k] + w[k] * w[k].dot(&(c - q[k]))
            };
        }
        // prismatic joints: the point of the previous revolute axis (the sum gets their travel)
        for k in 0..n {
            if joints[k].kind == JointType::Prismatic {
                a[k] = if k > 0 { a[k - 1] } else { Vector3::zeros() };
            }
        }
        // |p − a_j| over the shapes of body j (bodies 1..=n; body j rides on joint j, index j−1)
        let mut reach = vec![0.0f64; n + 1];
        for s in self.shapes.iter().filter(|s| s.body > 0) {
            let rt = s.home.fixed_view::<3, 3>(0, 0).transpose();
            let ql = rt * (a[s.body - 1] - s.home.fixed_view::<3, 1>(0, 3));
            // a zero direction: the distance from the point itself
            let r = s.shape.max_distance_from_line(&ql, &Vector3::zeros());
            reach[s.body] = reach[s.body].max(r);
        }
        let pitch: Vec<f64> = self
            .screws
            .iter()
            .map(|s| {
                let (w, v) = se3::split(s);
                w.dot(&v).abs()
            })
            .collect();
        let mut radii = vec![vec![0.0; n]; n + 1];
        for i in 0..n {
            if joints[i].kind == JointType::Prismatic {
                for r in &mut radii[i + 1..] {
                    r[i] = 1.0;
                }
                continue;
            }
            // body i + 1 (0-based joint i moves bodies i+1..=n): distance from the axis, exactly
            let mut r: f64 = 0.0;
            for s in self.shapes.iter().filter(|s| s.body == i + 1) {
                let rt = s.home.fixed_view::<3, 3>(0, 0).transpose();
                let p = s.home.fixed_view::<3, 1>(0, 3);
                let ql = rt * (q[i] - p);
                let wl = rt * w[i];
                r = r.max(s.shape.max_distance_from_line(&ql, &wl));
            }
            let mut per_body = vec![0.0; n + 1];
            per_body[i + 1] = r;
            let mut along = 0.0;
            for j in i + 2..=n {
                // from a on joint j−2 (body j−1's near axis) to a on joint j−1
                along += (a[j - 1] - a[j - 2]).norm();
                let t = joints[j - 1].lower.abs().max(joints[j - 1].upper.abs());
                if joints[j - 1].kind == JointType::Prismatic {
                    along += t;
                } else if pitch[j - 1] > 0.0 {
                    // a helical joint slides its two sides apart along its axis too
                    along += pitch[j - 1] * t;
                }
                if reach[j] > 0.0 {
                    per_body[j] = along + reach[j];
                    r = r.max(per_body[j]);
                }
            }
            if !r.is_finite() {
                let bad = (i + 1..n)
                    .find(|&k| {
                        (joints[k].kind == JointType::Prismatic || pitch[k] > 0.0)
                            && !(joints[k].lower.is_finite() && joints[k].upper.is_finite())
                    })
                    .map(|k| joints[k].name.clone())
                    .unwrap_or_default();
                return Err(MrError::invalid(
                    "chain",
                    format!(
                        "prismatic or helical joint '{bad}' has no finite position limits, which \
                         the segment bound needs for the links beyond it"
                    ),
                ));
            }
            for (k, rk) in per_body.iter().enumerate().skip(i + 1) {
                radii[k][i] = rk + pitch[i];
            }
        }
        Ok(radii)
    }

    pub fn dof(&self) -> usize {
        self.screws.len()
    }

    /// Unique to the model's contents (see the field).
    pub(crate) fn id(&self) -> u64 {
        self.id
    }

    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    pub fn shapes(&self) -> &[RobotShape] {
        &self.shapes
    }

    /// The shape pairs checked for self-collision (indices into [`shapes`](Self::shapes)).
    pub fn self_pairs(&self) -> &[(u32, u32)] {
        &self.pairs
    }

    /// The per-joint coefficients of the segment bound (see [`joint_radii`](Self::joint_radii)).
    pub fn radii(&self) -> &[f64] {
        &self.radii
    }

    /// `body_radii()[k][i]`: joint i moves no point of body k farther than that times `|Δθ_i|`.
    pub fn body_radii(&self) -> &[Vec<f64>] {
        &self.body_radii
    }

    /// The spheres of the bodies with two shapes or more ([`BodySphere`]).
    pub(super) fn body_spheres(&self) -> &[BodySphere] {
        &self.body_spheres
    }

    /// The joints' axes at θ = 0 (`None`: prismatic).
    pub(super) fn axes(&self) -> &[Option<Axis>] {
        &self.axes
    }

    /// The largest distance any point of the robot can move along the straight C-space segment
    /// `a → b`: `Σ_i radii[i] |b_i − a_i|` (section 10.3).
    pub fn max_displacement(&self, a: &[f64], b: &[f64]) -> f64 {
        self.radii
            .iter()
            .zip(a.iter().zip(b))
            .map(|(r, (x, y))| r * (y - x).abs())
            .sum()
    }

    /// The poses in {s} of bodies 0..=n at `theta` (length n, unchecked): body k at
    /// `e^{[S_1]θ_1} ⋯ e^{[S_k]θ_k}`.
    pub fn body_poses(&self, theta: &[f64]) -> Vec<Matrix4<f64>> {
        let mut out = Vec::with_capacity(self.screws.len() + 1);
        out.push(Matrix4::identity());
        let mut x = Se3::identity();
        for (s, t) in self.screws.iter().zip(theta) {
            x = x.compose(&Se3::unit_screw_exp(s, *t));
            out.push(x.to_matrix());
        }
        out
    }

    /// The poses at `theta` of parry's geometry of every shape and the centres of their
    /// bounding spheres, into `iso` and `centers` (resized; `theta` of length n, unchecked).
    pub fn place(
        &self,
        theta: &[f64],
        bodies: &mut Vec<Pose>,
        iso: &mut Vec<Pose>,
        centers: &mut Vec<Vector3<f64>>,
    ) {
        let n = self.screws.len();
        bodies.clear();
        bodies.push(Pose::IDENTITY);
        let mut x = Se3::identity();
        for (s, t) in self.screws.iter().zip(theta).take(n) {
            x = x.compose(&Se3::unit_screw_exp(s, *t));
            bodies.push(pose::from_rp(&x.r, &x.p));
        }
        iso.clear();
        centers.clear();
        for ((s, h), c) in self
            .shapes
            .iter()
            .zip(&self.home_iso)
            .zip(&self.home_center)
        {
            let b = &bodies[s.body];
            iso.push(*b * *h);
            centers.push(pose::point(*b * pose::vec(c)));
        }
    }
}
