//! A joint's motion `e^{[S]θ}` as a parry pose (a unit quaternion and a translation), for
//! forward kinematics composed pose by pose instead of through rotation matrices.

use nalgebra::Vector6;
use parry3d_f64::glamx::{DQuat, DVec3};
use parry3d_f64::math::Pose;

/// The screw `S = (ω, v)` of a joint in {s}, with ‖ω‖ = 1 (revolute or helical) or ω = 0
/// (prismatic), kept as what its exponential needs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct JointPose {
    /// ω (zero: prismatic).
    w: DVec3,
    /// `q = ω × v`: the point of the axis nearest the origin (v = −ω × q + hω).
    q: DVec3,
    /// `hω` with the pitch `h = ω · v` (zero for a revolute joint); `v` itself for a
    /// prismatic one.
    lead: DVec3,
}

impl JointPose {
    pub(crate) fn new(s: &Vector6<f64>) -> Self {
        let w = DVec3::new(s[0], s[1], s[2]);
        let v = DVec3::new(s[3], s[4], s[5]);
        if w == DVec3::ZERO {
            return JointPose {
                w,
                q: DVec3::ZERO,
                lead: v,
            };
        }
        JointPose {
            w,
            q: w.cross(v),
            lead: w * w.dot(v),
        }
    }

    /// `e^{[S]θ}`: for ‖ω‖ = 1 the rotation by θ about ω, the quaternion
    /// `(ω sin(θ/2), cos(θ/2))`, and the translation `q − R q + hθω` (a screw motion about
    /// the axis through q); for ω = 0 the translation `vθ`.
    #[inline]
    pub(crate) fn at(&self, theta: f64) -> Pose {
        if self.w == DVec3::ZERO {
            return Pose::from_translation(self.lead * theta);
        }
        let (s, c) = (0.5 * theta).sin_cos();
        let r = DQuat::from_xyzw(self.w.x * s, self.w.y * s, self.w.z * s, c);
        Pose::from_parts(self.q - r * self.q + self.lead * theta, r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::Se3;
    use nalgebra::Vector3;

    /// The pose equals the product of exponentials' `e^{[S]θ}` for revolute, helical and
    /// prismatic screws.
    #[test]
    fn the_pose_is_the_screw_exponential() {
        let axis = Vector3::new(0.3, -0.5, 0.8).normalize();
        let q = Vector3::new(0.2, 0.7, -0.4);
        let v = -axis.cross(&q);
        let screws = [
            Vector6::new(axis.x, axis.y, axis.z, v.x, v.y, v.z),
            Vector6::new(
                axis.x,
                axis.y,
                axis.z,
                v.x + 0.1 * axis.x,
                v.y + 0.1 * axis.y,
                v.z + 0.1 * axis.z,
            ),
            Vector6::new(0.0, 0.0, 0.0, 0.6, 0.0, -0.8),
        ];
        for s in &screws {
            for theta in [-2.5, -0.3, 0.0, 0.7, 3.0] {
                let x = Se3::unit_screw_exp(s, theta).to_matrix();
                let p = JointPose::new(s).at(theta);
                for k in 0..3 {
                    let mut e = DVec3::ZERO;
                    e[k] = 1.0;
                    let got = p.transform_point(e);
                    let want = x.fixed_view::<3, 3>(0, 0).column(k) + x.fixed_view::<3, 1>(0, 3);
                    for i in 0..3 {
                        assert!((got[i] - want[i]).abs() < 1e-14, "{s:?} {theta}");
                    }
                }
            }
        }
    }
}
