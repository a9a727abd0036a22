//! Poses at the boundary with parry, which does its mathematics on glam (`DPose3`: a unit
//! quaternion and a translation) while mrkit uses nalgebra matrices.

use nalgebra::{Matrix3, Matrix4, Vector3};
use parry3d_f64::glamx::{DMat3, DQuat, DVec3};
use parry3d_f64::math::Pose;

/// A point as parry's vector.
#[inline]
pub fn vec(p: &Vector3<f64>) -> DVec3 {
    DVec3::new(p.x, p.y, p.z)
}

/// A parry vector as a nalgebra point.
#[inline]
pub fn point(v: DVec3) -> Vector3<f64> {
    Vector3::new(v.x, v.y, v.z)
}

/// The parry pose of the rigid transform `(R, p)` (R a rotation matrix).
#[inline]
pub fn from_rp(r: &Matrix3<f64>, p: &Vector3<f64>) -> Pose {
    let m = DMat3::from_cols(
        DVec3::new(r[(0, 0)], r[(1, 0)], r[(2, 0)]),
        DVec3::new(r[(0, 1)], r[(1, 1)], r[(2, 1)]),
        DVec3::new(r[(0, 2)], r[(1, 2)], r[(2, 2)]),
    );
    Pose::from_parts(vec(p), DQuat::from_mat3(&m).normalize())
}

/// The parry pose of a 4×4 homogeneous transform.
#[inline]
pub fn from_matrix(t: &Matrix4<f64>) -> Pose {
    let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
    let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into_owned();
    from_rp(&r, &p)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lie::se3;
    use nalgebra::Vector6;

    #[test]
    fn a_converted_pose_maps_points_as_the_matrix_does() {
        for k in 0..50 {
            let x = k as f64 * 0.37;
            let t = se3::exp(&Vector6::new(
                x.sin() * 3.0,
                x.cos(),
                0.3 - x * 0.05,
                1.0,
                -x,
                0.2,
            ));
            let q = Vector3::new(0.3, -1.2, x);
            let want = t.fixed_view::<3, 3>(0, 0) * q + t.fixed_view::<3, 1>(0, 3);
            let got = point(from_matrix(&t) * vec(&q));
            assert!((want - got).norm() < 1e-12, "{want} {got}");
        }
    }
}
