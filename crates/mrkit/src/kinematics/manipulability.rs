//! Velocity kinematics and statics (book sections 5.2 to 5.4): manipulability and force
//! ellipsoids, their measures, singular values, rank, and joint torques `τ = Jᵀ F`.
//!
//! For a 3 × n Jacobian block J (the angular rows `J_ω` or the linear rows `J_v` of a space or
//! body Jacobian, or the position Jacobian), the manipulability ellipsoid is
//! `{ẋ : ẋᵀ (J Jᵀ)⁻¹ ẋ ≤ 1}`, the image of the unit ball of joint velocities (eq. 5.29). With
//! `A = J Jᵀ` and eigenvalues λ_1 ≥ λ_2 ≥ λ_3 ≥ 0, its principal semi-axes have lengths √λ_i along
//! the eigenvectors v_i. The force ellipsoid `{f : fᵀ (J Jᵀ) f ≤ 1}` (eq. 5.33) has the same axes
//! with lengths 1/√λ_i. The book's measures (section 5.4) are
//! `μ1 = √(λ_max/λ_min) ≥ 1` (ratio of the longest to the shortest semi-axis),
//! `μ2 = λ_max/λ_min = μ1²` (condition number of A) and `μ3 = √(λ_1 λ_2 λ_3) = √det A`
//! (proportional to the volume). For the force ellipsoid μ1 and μ2 are the same, μ3 is
//! `1/√det A`. At a singularity λ_min = 0: μ1 = μ2 = ∞ and the force ellipsoid is unbounded.

use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3, Vector6};

use crate::error::{MrError, Result};

/// A manipulability or force ellipsoid with its measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipsoid {
    /// Principal semi-axis lengths, longest first.
    pub semi_axes: Vector3<f64>,
    /// Unit principal directions: column i goes with `semi_axes[i]`.
    pub directions: Matrix3<f64>,
    /// The eigenvalues λ of `A = J Jᵀ`, largest first (for both kinds of ellipsoid).
    pub eigenvalues: Vector3<f64>,
    /// Longest / shortest semi-axis (≥ 1; ∞ at a singularity).
    pub mu1: f64,
    /// μ1², the condition number of `A`.
    pub mu2: f64,
    /// Volume measure: √det A (manipulability), 1/√det A (force).
    pub mu3: f64,
}

/// The manipulability (`force = false`) or force (`force = true`) ellipsoid of a 3 × n Jacobian
/// block given by its columns (section 5.4, eqs. 5.29 to 5.33).
pub fn ellipsoid(columns: &[Vector3<f64>], force: bool) -> Ellipsoid {
    let mut a = Matrix3::zeros();
    for c in columns {
        a += c * c.transpose();
    }
    let eig = SymmetricEigen::new(a);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| eig.eigenvalues[j].total_cmp(&eig.eigenvalues[i]));
    // Eigenvalues of a Gram matrix are ≥ 0; rounding may leave −1e-17.
    let lam = Vector3::from_fn(|i, _| eig.eigenvalues[order[i]].max(0.0));
    let mut dirs = Matrix3::zeros();
    for (k, &i) in order.iter().enumerate() {
        dirs.set_column(k, &eig.eigenvectors.column(i));
    }
    let ratio = if lam[2] > 0.0 {
        lam[0] / lam[2]
    } else {
        f64::INFINITY
    };
    let det = lam[0] * lam[1] * lam[2];
    let (semi_axes, mu3) = if force {
        // Longest force axis goes with the smallest λ: reverse the order.
        let d = dirs;
        dirs.set_column(0, &d.column(2));
        dirs.set_column(2, &d.column(0));
        (
            Vector3::new(
                1.0 / lam[2].sqrt(),
                1.0 / lam[1].sqrt(),
                1.0 / lam[0].sqrt(),
            ),
            1.0 / det.sqrt(),
        )
    } else {
        (
            Vector3::new(lam[0].sqrt(), lam[1].sqrt(), lam[2].sqrt()),
            det.sqrt(),
        )
    };
    Ellipsoid {
        semi_axes,
        directions: dirs,
        eigenvalues: lam,
        mu1: ratio.sqrt(),
        mu2: ratio,
        mu3,
    }
}

/// Singular values of the 6 × n Jacobian with the given columns, largest first
/// (min(6, n) values), by an SVD of J itself (not of J Jᵀ, whose eigenvalues lose the small
/// singular values to rounding).
pub fn singular_values(columns: &[Vector6<f64>]) -> Vec<f64> {
    let n = columns.len();
    if n == 0 {
        return Vec::new();
    }
    let j = DMatrix::from_fn(6, n, |r, c| columns[c][r]);
    let mut s: Vec<f64> = j.singular_values().iter().copied().collect();
    s.sort_by(|a, b| b.total_cmp(a));
    s
}

/// Default rank tolerance, as NumPy's `matrix_rank`: `σ_max · max(6, n) · ε`.
pub fn default_rank_tol(sv: &[f64], n: usize) -> f64 {
    sv.first().copied().unwrap_or(0.0) * (n.max(6) as f64) * f64::EPSILON
}

/// Rank of the 6 × n Jacobian: the number of singular values above `tol` (default
/// [`default_rank_tol`]). A configuration is singular when the rank is below min(6, n)
/// (section 5.3).
pub fn rank(columns: &[Vector6<f64>], tol: Option<f64>) -> Result<usize> {
    let sv = singular_values(columns);
    let tol = match tol {
        Some(t) if t.is_nan() || t < 0.0 => {
            return Err(MrError::invalid("tol", "expected a tolerance >= 0"));
        }
        Some(t) => t,
        None => default_rank_tol(&sv, columns.len()),
    };
    Ok(sv.iter().filter(|&&s| s > tol).count())
}

/// Joint forces and torques that produce the wrench F at the end-effector, `τ = Jᵀ(θ) F`
/// (eq. 5.26), with J and F in the same frame (`J_s`, `F_s` or `J_b`, `F_b`). Writes n values.
pub fn joint_torques(columns: &[Vector6<f64>], wrench: &Vector6<f64>, out: &mut [f64]) {
    for (o, c) in out.iter_mut().zip(columns) {
        *o = c.dot(wrench);
    }
}
