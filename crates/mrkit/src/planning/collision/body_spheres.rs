//! One sphere per body holding all of that body's shapes, for certifying a whole body against
//! an obstacle along a segment before going pair by pair (section 10.3 of Lynch and Park,
//! *Modern Robotics*; the hierarchy of bounding volumes of adaptive dynamic collision checking,
//! Schwarzer, Saha and Latombe 2005).
//!
//! Body k's sphere has centre `c_g` (fixed in the body) and radius `R_g = max_s (|c_s − c_g| +
//! R_s)` over the bounding spheres `(c_s, R_s)` of the body's shapes, so it holds every point
//! of every shape of the body at every configuration. Its gap to an obstacle's bounding sphere
//! `(c_o, R_o)`, `|c_g − c_o| − R_g − R_o`, is then a lower bound on the distance of each of
//! its shapes to the obstacle, and each shape moves at most `D_0` ([`super::motion_bound`])
//! along the segment. With `D = max_s D_0(s)` over the body's shapes, gaps `g_0` at the start
//! and `g_1` at the end with `D < g_0 + g_1` (the pair condition of `segment.rs` with `N`
//! steps of `D / N`) certify every grid state of the segment for every shape of the body
//! against that obstacle at once.

use nalgebra::Vector3;
use parry3d_f64::math::Pose;

use super::pose;
use super::robot::RobotShape;

/// The sphere of a body with two shapes or more: its centre in {s} at θ = 0 (a point fixed in
/// the body), its radius, and the shapes it holds (indices into the model's shapes).
#[derive(Debug, Clone)]
pub(super) struct BodySphere {
    pub body: usize,
    pub center: Vector3<f64>,
    pub radius: f64,
    pub members: Vec<u32>,
}

/// The spheres of the bodies that carry two shapes or more, from the shapes' bounding spheres
/// at θ = 0 (centres `home_center`): centred on the middle of the box of those spheres.
pub(super) fn body_spheres(shapes: &[RobotShape], home_center: &[Vector3<f64>]) -> Vec<BodySphere> {
    let bodies = shapes.iter().map(|s| s.body + 1).max().unwrap_or(0);
    let mut out = Vec::new();
    for body in 0..bodies {
        let members: Vec<u32> = (0..shapes.len() as u32)
            .filter(|&s| shapes[s as usize].body == body)
            .collect();
        if members.len() < 2 {
            continue;
        }
        let (mut lo, mut hi) = (
            Vector3::repeat(f64::INFINITY),
            Vector3::repeat(f64::NEG_INFINITY),
        );
        for &s in &members {
            let (c, r) = (
                home_center[s as usize],
                shapes[s as usize].shape.bounding_radius(),
            );
            lo = lo.inf(&c.add_scalar(-r));
            hi = hi.sup(&c.add_scalar(r));
        }
        let center = (lo + hi) * 0.5;
        let radius = members
            .iter()
            .map(|&s| {
                (home_center[s as usize] - center).norm()
                    + shapes[s as usize].shape.bounding_radius()
            })
            .fold(0.0, f64::max);
        out.push(BodySphere {
            body,
            center,
            radius: radius * (1.0 + 1e-12) + 1e-12,
            members,
        });
    }
    out
}

/// The spheres' centres in {s} at the state whose body poses are `bodies`, appended to `out`.
pub(super) fn place_body_spheres(
    spheres: &[BodySphere],
    bodies: &[Pose],
    out: &mut Vec<Vector3<f64>>,
) {
    out.extend(
        spheres
            .iter()
            .map(|g| pose::point(bodies[g.body] * pose::vec(&g.center))),
    );
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix4, Vector6};

    use super::super::{RobotCollisionModel, Shape};
    use super::*;
    use crate::lie::se3;
    use crate::model::OpenChain;
    use crate::planning::rng::Rng;

    /// At random configurations of a 3R arm with several shapes per body, every vertex of every
    /// shape (placed by the forward kinematics) lies inside its body's sphere.
    #[test]
    fn a_body_sphere_holds_every_shape_of_the_body() {
        let mut m = Matrix4::identity();
        m[(2, 3)] = 1.0;
        let z = Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0);
        let y = |h: f64| Vector6::new(0.0, 1.0, 0.0, -h, 0.0, 0.0);
        let chain = OpenChain::from_space(m, vec![z, y(0.3), y(0.7)], false).unwrap();
        let links = (0..4).map(|k| (format!("l{k}"), k)).collect();
        let mut rng = Rng::new(2);
        let mut shapes = Vec::new();
        for body in 1..4 {
            for _ in 0..3 {
                let t = se3::exp(&Vector6::from_fn(|i, _| {
                    if i < 3 {
                        rng.range(-2.0, 2.0)
                    } else {
                        rng.range(-0.3, 0.3) + if i == 5 { 0.3 * body as f64 } else { 0.0 }
                    }
                }));
                let size = [
                    rng.range(0.02, 0.2),
                    rng.range(0.02, 0.2),
                    rng.range(0.02, 0.2),
                ];
                shapes.push((body, Shape::cuboid(size).unwrap(), t, size));
            }
        }
        let model = RobotCollisionModel::new(
            &chain,
            links,
            shapes
                .iter()
                .map(|(b, s, t, _)| (*b, s.clone(), *t))
                .collect(),
            &[],
        )
        .unwrap();
        let spheres = model.body_spheres();
        assert_eq!(spheres.len(), 3);
        let (mut bodies, mut iso, mut centers, mut placed) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut tight = 0.0f64;
        for _ in 0..200 {
            let q: Vec<f64> = (0..3).map(|_| rng.range(-3.0, 3.0)).collect();
            model.place(&q, &mut bodies, &mut iso, &mut centers);
            placed.clear();
            place_body_spheres(spheres, &bodies, &mut placed);
            for (g, c) in spheres.iter().zip(&placed) {
                for &s in &g.members {
                    let h = shapes[s as usize].3;
                    for v in 0..8 {
                        let sign = |bit: usize| if v & bit == 0 { -0.5 } else { 0.5 };
                        let corner = pose::vec(&Vector3::new(
                            sign(1) * h[0],
                            sign(2) * h[1],
                            sign(4) * h[2],
                        ));
                        let p = pose::point(iso[s as usize] * corner);
                        let d = (p - c).norm();
                        assert!(d <= g.radius, "{d} > {}", g.radius);
                        tight = tight.max(d / g.radius);
                    }
                }
            }
        }
        // some vertex reaches the sphere: a radius 5 % smaller would fail the test
        assert!(tight > 0.95, "{tight}");
    }
}
