//! A motion bound per shape and per segment (section 10.3 of Lynch and Park, *Modern
//! Robotics*), tighter than the worst case over all configurations of
//! [`RobotCollisionModel::body_radii`].
//!
//! Along the straight C-space segment `θ(t) = a + t (b − a)`, t ∈ [0, 1], a point p of body k
//! moves in {s} at the velocity `Σ_{i<k} Δθ_i (ω_i × (p − q_i) + h_i ω_i)` (revolute or helical
//! joint i with unit axis ω_i through q_i and pitch h_i, all at θ(t); `Δθ_i v_i` for a
//! prismatic one), so its speed is at most `Σ_i |Δθ_i| (ρ_i(p, t) + |h_i|)`, with `ρ_i(p, t)`
//! the distance of p from axis i. Section 10.3 bounds `ρ_i` by its largest value over every
//! configuration; here it is bounded along the segment from its values at the two ends.
//!
//! Let c be the centre of a shape's bounding sphere (radius R) on body k, and `d_i(0)`,
//! `d_i(1)` its distances from axis i at the ends. Axis i is fixed in body i + 1 (the body
//! joint i turns, 0-based), in which c moves only by the joints `i < m < k`, at a speed of at
//! most `M_i = Σ_{i<m<k} |Δθ_m| e_m` with `e_m ≥ sup_t (ρ_m(c, t) + |h_m|)` (1 for a prismatic
//! joint m). So `ρ_i(c, t) ≤ min(d_i(0) + M_i t, d_i(1) + M_i (1 − t)) ≤ (d_i(0) + d_i(1) +
//! M_i) / 2`, which gives `e_i = (d_i(0) + d_i(1) + M_i) / 2 + |h_i|`, computed from the last
//! joint (`M_{k−1} = 0`) down to the first. Every point p of the shape lies within R of c, so
//! `ρ_i(p, t) ≤ ρ_i(c, t) + R`, and joint i moves it at most `min(r_ki, e_i + R) |Δθ_i|` over
//! the whole segment (`r_ki`: section 10.3's radius of body k, which already holds the pitch).
//!
//! The shape then moves relative to body j ≤ k (joints before j move both rigidly, which
//! changes no distance between them) by at most `D_j = Σ_{j≤i<k} |Δθ_i| min(r_ki, e_i + R)`
//! over the segment, uniformly in t: `D_j |t₂ − t₁|` between any two of its states.

use nalgebra::Vector3;
use parry3d_f64::math::Pose;

use super::pose;
use super::robot::RobotCollisionModel;

/// A joint's axis at θ = 0 in {s}: a point on it, its unit direction and its pitch (revolute
/// and helical joints), or `None` for a prismatic joint.
#[derive(Debug, Clone, Copy)]
pub(super) struct Axis {
    pub point: Vector3<f64>,
    pub dir: Vector3<f64>,
    pub pitch: f64,
}

/// The axes of the unit screws `S_i = (ω_i, v_i)`: for `|ω_i| = 1`, the point `ω_i × v_i` (the
/// foot of the origin on the axis), the direction ω_i and the pitch `|ω_i · v_i|`.
pub(super) fn axes(screws: &[nalgebra::Vector6<f64>]) -> Vec<Option<Axis>> {
    screws
        .iter()
        .map(|s| {
            let w = Vector3::new(s[0], s[1], s[2]);
            let v = Vector3::new(s[3], s[4], s[5]);
            (w.norm_squared() > 0.0).then(|| Axis {
                point: w.cross(&v),
                dir: w,
                pitch: w.dot(&v).abs(),
            })
        })
        .collect()
}

/// The distances `d_i` of each shape's bounding-sphere centre from the axis of each joint i
/// before its body, at the state whose body poses are `bodies` (from
/// [`RobotCollisionModel::place`]) and centres `centers`, into `out[s n + i]` (n: the number
/// of joints; 0 for prismatic joints and for `i ≥` the shape's body).
pub(super) fn axis_distances(
    model: &RobotCollisionModel,
    bodies: &[Pose],
    centers: &[Vector3<f64>],
    out: &mut Vec<f64>,
) {
    let n = model.dof();
    let shapes = model.shapes();
    out.clear();
    out.resize(shapes.len() * n, 0.0);
    for (i, ax) in model.axes().iter().enumerate() {
        let Some(ax) = ax else { continue };
        // joint i's axis moves with the bodies before it: body i's pose (body 0: the base)
        let b = &bodies[i];
        let q = pose::point(*b * pose::vec(&ax.point));
        let w = pose::point(b.rotation * pose::vec(&ax.dir));
        for (s, sh) in shapes.iter().enumerate() {
            if sh.body > i {
                let d = centers[s] - q;
                out[s * n + i] = (d - w * w.dot(&d)).norm();
            }
        }
    }
}

/// `D_j` of the module documentation for every shape s and body j, into `out[s (n + 1) + j]`
/// (0 for j ≥ the shape's body), for the segment `a → b` with the centres' axis distances `d0`
/// at a and `d1` at b (from [`axis_distances`]).
pub(super) fn shape_rates(
    model: &RobotCollisionModel,
    a: &[f64],
    b: &[f64],
    d0: &[f64],
    d1: &[f64],
    out: &mut Vec<f64>,
) {
    let n = model.dof();
    let nb = n + 1;
    let shapes = model.shapes();
    let radii = model.body_radii();
    let axes = model.axes();
    out.clear();
    out.resize(shapes.len() * nb, 0.0);
    for (s, sh) in shapes.iter().enumerate() {
        let k = sh.body;
        let r = sh.shape.bounding_radius();
        // m: the centre's speed coefficient from the joints beyond i (M_i); sum: D_i
        let (mut m, mut sum) = (0.0, 0.0);
        for i in (0..k).rev() {
            let dq = (b[i] - a[i]).abs();
            let (centre, point) = match &axes[i] {
                Some(ax) => {
                    let e = 0.5 * (d0[s * n + i] + d1[s * n + i] + m) + ax.pitch;
                    (e, radii[k][i].min(e + r))
                }
                None => (1.0, radii[k][i]),
            };
            m += dq * centre;
            sum += dq * point;
            out[s * nb + i] = sum;
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix4, Vector6};

    use super::super::Shape;
    use super::super::checker::segment_rates;
    use super::*;
    use crate::model::OpenChain;
    use crate::planning::rng::Rng;
    use crate::planning::validity::lerp;

    /// Joint 3's travel (prismatic), and joint 2's (helical).
    const SLIDE: f64 = 0.3;
    const TURN: f64 = 3.2;

    /// A spatial arm of boxes (edges 0.1 × 0.06 × 0.2): revolute joints about varied axes, a
    /// helical joint and a prismatic one.
    fn arm() -> RobotCollisionModel {
        let mut m = Matrix4::identity();
        m[(2, 3)] = 1.5;
        let z = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let y = |h: f64| Vector6::new(0.0, 1.0, 0.0, -h, 0.0, 0.0);
        let x = |h: f64, p: f64| Vector6::new(1.0, 0.0, 0.0, p, h, 0.0);
        let slide = Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let screws = vec![z, y(0.3), x(0.8, 0.05), slide, y(1.2), z];
        let inf = f64::INFINITY;
        let chain = OpenChain::from_space(m, screws, true)
            .unwrap()
            .with_position_limits(
                &[-inf, -inf, -TURN, -SLIDE, -inf, -inf],
                &[inf, inf, TURN, SLIDE, inf, inf],
            )
            .unwrap();
        let links = (0..7).map(|k| (format!("l{k}"), k)).collect();
        let shapes = (1..7)
            .map(|k| {
                let mut t = Matrix4::identity();
                t[(2, 3)] = 0.25 * k as f64;
                t[(0, 3)] = 0.1 * (k % 2) as f64;
                (k, Shape::cuboid([0.1, 0.06, 0.2]).unwrap(), t)
            })
            .collect();
        RobotCollisionModel::new(&chain, links, shapes, &[]).unwrap()
    }

    /// On random segments, no vertex of any shape moves between two consecutive states of a
    /// fine grid, nor between the segment's ends, farther than `D_0 |t₂ − t₁|` in {s} or
    /// `D_j |t₂ − t₁|` in body j's frame (the vertices placed by the forward kinematics); the
    /// bound is never above section 10.3's, is approached by some vertex, and is well below
    /// section 10.3's on average.
    #[test]
    fn shape_rates_bound_the_motion_of_every_vertex() {
        let model = arm();
        let (n, nb) = (model.dof(), model.dof() + 1);
        let mut rng = Rng::new(4);
        let (mut bodies, mut iso, mut centers) = (Vec::new(), Vec::new(), Vec::new());
        let (mut d0, mut d1, mut rates) = (Vec::new(), Vec::new(), Vec::new());
        let (mut worst, mut ratio, mut count) = (0.0f64, 0.0, 0);
        let corners: Vec<Vector3<f64>> = (0..8)
            .map(|c| {
                let sign = |bit: usize| if c & bit == 0 { -1.0 } else { 1.0 };
                Vector3::new(0.05 * sign(1), 0.03 * sign(2), 0.1 * sign(4))
            })
            .collect();
        let fine = 200;
        let ns = model.shapes().len();
        for _ in 0..300 {
            let draw = |rng: &mut Rng, i: usize| {
                if i == 3 {
                    rng.range(-SLIDE, SLIDE)
                } else {
                    rng.range(-3.0, 3.0)
                }
            };
            let a: Vec<f64> = (0..n).map(|i| draw(&mut rng, i)).collect();
            let scale = rng.range(0.0, 1.0);
            let b: Vec<f64> = (0..n)
                .map(|i| a[i] + (draw(&mut rng, i) - a[i]) * scale)
                .collect();
            model.place(&a, &mut bodies, &mut iso, &mut centers);
            axis_distances(&model, &bodies, &centers, &mut d0);
            model.place(&b, &mut bodies, &mut iso, &mut centers);
            axis_distances(&model, &bodies, &centers, &mut d1);
            shape_rates(&model, &a, &b, &d0, &d1, &mut rates);
            let old = segment_rates(&model, &a, &b);
            // vertex v of shape s in body j's frame at fine state t: track[t][j][s * 8 + v]
            let mut q = vec![0.0; n];
            let track: Vec<Vec<Vec<Vector3<f64>>>> = (0..=fine)
                .map(|t| {
                    lerp(&a, &b, t as f64 / fine as f64, &mut q);
                    model.place(&q, &mut bodies, &mut iso, &mut centers);
                    (0..nb)
                        .map(|j| {
                            let inv = bodies[j].inverse();
                            (0..ns)
                                .flat_map(|s| {
                                    let p = iso[s];
                                    corners
                                        .iter()
                                        .map(move |c| pose::point(inv * (p * pose::vec(c))))
                                })
                                .collect()
                        })
                        .collect()
                })
                .collect();
            let spans = (0..fine).map(|t| (t, t + 1)).chain([(0, fine)]);
            for (t1, t2) in spans {
                let dt = (t2 - t1) as f64 / fine as f64;
                for (s, sh) in model.shapes().iter().enumerate() {
                    for j in 0..sh.body {
                        let bound = rates[s * nb + j];
                        assert!(bound <= old[sh.body * nb + j] * (1.0 + 1e-12) + 1e-15);
                        for v in 0..8 {
                            let i = s * 8 + v;
                            let moved = (track[t2][j][i] - track[t1][j][i]).norm();
                            assert!(
                                moved <= bound * dt * (1.0 + 1e-9) + 1e-12,
                                "shape {s} relative to body {j}: {moved} > {bound} × {dt}"
                            );
                            worst = worst.max(moved / (bound * dt));
                        }
                    }
                }
            }
            for (s, sh) in model.shapes().iter().enumerate() {
                if old[sh.body * nb] > 0.0 {
                    ratio += rates[s * nb] / old[sh.body * nb];
                    count += 1;
                }
            }
        }
        let mean = ratio / count as f64;
        assert!(worst > 0.5, "the largest motion is {worst} of the bound");
        assert!(
            mean < 0.9,
            "the bound is {mean} of section 10.3's on average"
        );
    }
}
