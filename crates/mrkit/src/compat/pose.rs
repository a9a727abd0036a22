//! Which matrices the drop-in accepts as rotations and transforms.
//!
//! The reference computes with whatever it is given. The drop-in computes with the matrix it is
//! given too (no projection), and refuses only what is clearly not a pose: a determinant ≤ 0
//! (a reflection or a singular matrix), or a matrix farther from SO(3) / SE(3) than any rotation
//! typed with 2 or more decimals. Shapes and non-finite entries are checked where the matrix is
//! read.
//!
//! The measure is the reference's own `DistanceToSO3` / `DistanceToSE3` (`‖RᵀR − I‖_F`, with the
//! last row of a transform compared to (0, 0, 0, 1)). Rounding every entry of a rotation to d
//! decimals moves it by E with `|E_ij| ≤ 0.5·10⁻ᵈ`, so `‖RᵀR − I‖_F ≤ 2‖E‖_F + ‖E‖²_F`: at most
//! 0.0031 for 3 decimals and 0.031 for 2. [`POSE_TOLERANCE`] = 0.05 accepts all of these and
//! refuses, e.g., a rotation scaled by 1.02 (0.07) or a random matrix (of order 1).

use nalgebra::{Matrix3, Matrix4, RowVector4};

use crate::error::{MrError, Result};
use crate::lie::so3;

/// Largest `‖RᵀR − I‖_F` (`DistanceToSO3`, `DistanceToSE3`) of an accepted rotation or transform.
pub const POSE_TOLERANCE: f64 = 0.05;

fn too_far(arg: &str, what: &str, measure: &str, d: f64) -> MrError {
    MrError::invalid(
        arg,
        format!(
            "not a {what}: {measure} = {d:.3} exceeds {POSE_TOLERANCE} (rotations typed with \
             2 or more decimals are within 0.031)"
        ),
    )
}

/// Accept `r` as a rotation: det r > 0 and `‖rᵀr − I‖_F ≤` [`POSE_TOLERANCE`].
pub fn check_rotation(r: &Matrix3<f64>, arg: &str) -> Result<()> {
    let det = r.determinant();
    if !(det > 0.0) {
        return Err(MrError::invalid(arg, so3::not_a_rotation(det)));
    }
    let d = (r.transpose() * r - Matrix3::identity()).norm();
    if !(d <= POSE_TOLERANCE) {
        return Err(too_far(arg, "rotation", "DistanceToSO3", d));
    }
    Ok(())
}

/// Accept `t` as a transform: its rotation block as in [`check_rotation`], and the reference's
/// `DistanceToSE3` (which also counts the last row's distance from (0, 0, 0, 1)) within
/// [`POSE_TOLERANCE`].
pub fn check_transform(t: &Matrix4<f64>, arg: &str) -> Result<()> {
    let r = t.fixed_view::<3, 3>(0, 0).into_owned();
    let det = r.determinant();
    if !(det > 0.0) {
        return Err(MrError::invalid(
            arg,
            format!("rotation block: {}", so3::not_a_rotation(det)),
        ));
    }
    let rr = (r.transpose() * r - Matrix3::identity()).norm_squared();
    let last = (t.row(3) - RowVector4::new(0.0, 0.0, 0.0, 1.0)).norm_squared();
    let d = (rr + last).sqrt();
    if !(d <= POSE_TOLERANCE) {
        return Err(too_far(arg, "rigid transform", "DistanceToSE3", d));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_decimal_pose_is_accepted_and_reflections_are_named() {
        let t = Matrix4::new(
            0.170, 0.0, 0.985, 0.387, 0.0, 1.0, 0.0, 0.0, -0.985, 0.0, 0.170, 0.570, 0.0, 0.0, 0.0,
            1.0,
        );
        assert!(check_transform(&t, "T").is_ok());
        let e = check_rotation(&Matrix3::from_diagonal_element(-1.0), "R").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("R: not a rotation: determinant -1"),
            "{e}"
        );
        let e = check_rotation(&Matrix3::zeros(), "R").unwrap_err();
        assert!(e.to_string().contains("singular"), "{e}");
        let e = check_rotation(&(Matrix3::identity() * 1.02), "R").unwrap_err();
        assert!(e.to_string().contains("DistanceToSO3 = 0.070"), "{e}");
    }
}
