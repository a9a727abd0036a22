//! SO(3): rotation matrices and their Lie algebra so(3) (book sections 3.2.1 to 3.2.3.3).
//!
//! Exponential coordinates ω̂θ ∈ R³ map to rotations by Rodrigues' formula (book eq. 3.51)
//! `R = I + sin θ [ω̂] + (1 − cos θ)[ω̂]²`. The logarithm inverts it on the closed ball θ ≤ π.

use nalgebra::{Matrix3, Vector3};

use crate::tol::TAYLOR_ANGLE;

/// `[ω]`: the 3×3 skew-symmetric matrix with `[ω] x = ω × x` (book eq. 3.30, `VecToso3`).
#[inline]
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// The vector ω of a skew-symmetric matrix (`so3ToVec`). Uses the antisymmetric part, so a
/// slightly non-skew input gives the vector of its nearest skew matrix.
#[inline]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// Coefficients (a, b) with `exp([ω]) = I + a [ω] + b [ω]²`, a = sin θ/θ, b = (1 − cos θ)/θ².
///
/// b is evaluated as ½ (sin(θ/2)/(θ/2))², which has no cancellation for small θ.
#[inline]
pub(crate) fn rodrigues_coefficients(theta: f64) -> (f64, f64) {
    if theta < TAYLOR_ANGLE {
        let t2 = theta * theta;
        (1.0 - t2 / 6.0, 0.5 - t2 / 24.0)
    } else {
        let half = 0.5 * theta;
        let sinc_half = half.sin() / half;
        (theta.sin() / theta, 0.5 * sinc_half * sinc_half)
    }
}

/// `exp([ω])`: the rotation by angle ‖ω‖ about ω/‖ω‖ (Rodrigues, book eq. 3.51, `MatrixExp3`).
pub fn exp(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let (a, b) = rodrigues_coefficients(theta);
    let k = hat(w);
    Matrix3::identity() + k * a + k * k * b
}

/// `log(R)`: exponential coordinates ω̂θ with θ ∈ [0, π] (book algorithm of section 3.2.3.3,
/// `MatrixLog3`, made exact everywhere).
///
/// The angle is `atan2(‖s‖, c)` with `c = (tr R − 1)/2` and `s = vee(R − Rᵀ)/2 = sin θ ω̂`, so a
/// trace that rounds outside [−1, 3] is harmless. For θ < π/2 the axis comes from the skew part;
/// for θ ≥ π/2, where sin θ loses precision, it comes from the symmetric part
/// `(R + Rᵀ)/2 − c I = (1 − c) ω̂ω̂ᵀ` (column of the largest diagonal entry), with the sign chosen so
/// that ω̂·s ≥ 0. At exactly θ = π both ±ω̂π are logarithms; the one with the first nonzero
/// component positive is returned.
pub fn log(r: &Matrix3<f64>) -> Vector3<f64> {
    let s = vee(r);
    let c = 0.5 * (r.trace() - 1.0);
    let sn = s.norm();
    if c >= 0.0 {
        // θ ∈ [0, π/2]: θ/sin θ is well conditioned.
        let theta = sn.atan2(c);
        if theta < TAYLOR_ANGLE {
            // θ/sin θ = 1 + θ²/6 + O(θ⁴)
            return s * (1.0 + theta * theta / 6.0);
        }
        return s * (theta / sn);
    }
    // θ ∈ (π/2, π]: axis from the symmetric part.
    let mut sym = (r + r.transpose()) * 0.5;
    for i in 0..3 {
        sym[(i, i)] -= c;
    }
    // sym = (1 − c) ω̂ ω̂ᵀ; take the column with the largest diagonal (best conditioned).
    let mut k = 0;
    for i in 1..3 {
        if sym[(i, i)] > sym[(k, k)] {
            k = i;
        }
    }
    let col = sym.column(k).into_owned();
    let mut axis = col / col.norm();
    let proj = axis.dot(&s);
    if proj < 0.0 {
        axis = -axis;
    }
    let theta = proj.abs().atan2(c);
    if proj == 0.0 {
        // Exactly π: choose the representative with the first nonzero component positive.
        let lead = if axis.x != 0.0 {
            axis.x
        } else if axis.y != 0.0 {
            axis.y
        } else {
            axis.z
        };
        if lead < 0.0 {
            axis = -axis;
        }
    }
    axis * theta
}

/// `Rᵀ`, the inverse of a rotation (`RotInv`).
#[inline]
pub fn inverse(r: &Matrix3<f64>) -> Matrix3<f64> {
    r.transpose()
}

/// Split exponential coordinates ω̂θ into the unit axis ω̂ and the angle θ ≥ 0 (`AxisAng3`).
/// For θ = 0 the axis is undefined; the zero vector is returned with θ = 0.
pub fn axis_angle(expc: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let theta = expc.norm();
    if theta == 0.0 {
        (Vector3::zeros(), 0.0)
    } else {
        (expc / theta, theta)
    }
}

/// `‖RᵀR − I‖_F`, the reference's distance to SO(3), when det R > 0; +∞ otherwise (a reflection
/// or a singular matrix is not near any rotation in the sense of this test).
pub fn distance(r: &Matrix3<f64>) -> f64 {
    if r.determinant() > 0.0 {
        (r.transpose() * r - Matrix3::identity()).norm()
    } else {
        f64::INFINITY
    }
}

/// Whether R is within `tol` of SO(3) in the sense of [`distance`].
pub fn is_member(r: &Matrix3<f64>, tol: f64) -> bool {
    distance(r) < tol
}

/// The rotation nearest to `m` in the Frobenius norm: `U diag(1, 1, det(UVᵀ)) Vᵀ` from the SVD
/// `m = U Σ Vᵀ` (the orthogonal Procrustes solution). Correct also when det m < 0, where the
/// sign flip goes on the singular direction of the smallest singular value.
pub fn project(m: &Matrix3<f64>) -> Matrix3<f64> {
    let svd = m.svd(true, true);
    let mut u = svd.u.expect("svd computed with u");
    let v_t = svd.v_t.expect("svd computed with v_t");
    // Find the smallest singular value explicitly rather than relying on the SVD's ordering.
    let sv = svd.singular_values;
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| {
        sv[b]
            .partial_cmp(&sv[a])
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let r = u * v_t;
    if r.determinant() < 0.0 {
        let last = order[2];
        let col = -u.column(last);
        u.set_column(last, &col);
        return u * v_t;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn log_at_pi_about_each_axis() {
        for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
            let r = exp(&(axis * PI));
            let w = log(&r);
            assert!((w.norm() - PI).abs() < 1e-15);
            assert!((exp(&w) - r).norm() < 1e-15);
        }
    }

    #[test]
    fn tiny_rotation_is_kept() {
        let w = Vector3::new(1e-9, -2e-9, 3e-10);
        let back = log(&exp(&w));
        assert!((back - w).norm() < 1e-24);
    }

    #[test]
    fn projection_of_reflection_is_rotation() {
        let m = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -0.9);
        let r = project(&m);
        assert!((r.determinant() - 1.0).abs() < 1e-12);
        // Nearest rotation flips the direction of the smallest singular value (0.9).
        assert!((r - Matrix3::identity()).norm() < 1e-12);
    }
}
