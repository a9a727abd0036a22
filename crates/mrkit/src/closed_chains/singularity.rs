//! Singularities of closed chains (book section 7.4) from the ranks of the constraint
//! Jacobians.
//!
//! A closed chain with joint (or configuration) variables θ = (θ_a, θ_p), actuated and passive,
//! satisfies the loop closure h(θ) = 0 (m equations). With `H = [H_a  H_p] = ∂h/∂θ` and the
//! end-effector coordinates x(θ) with `E = ∂x/∂θ`:
//!
//! - **configuration-space singularity**: rank H < m (the configuration space is not a smooth
//!   manifold there, e.g. a four-bar with all links collinear at a change point);
//! - **actuator singularity**: rank H_p < number of passive variables (with the actuators
//!   locked the passive joints can still move, the forward kinematics branches meet; for
//!   parallel platforms, the leg lines become dependent);
//! - **end-effector singularity**: E restricted to the tangent space null(H) loses rank (the
//!   end-effector cannot move in some direction whatever the actuators do; e.g. a Delta arm
//!   stretched straight).
//!
//! Ranks are decided on singular values relative to the largest singular value of H (E for
//! the end-effector test) with the threshold `tol`.

use nalgebra::DMatrix;

use super::check_finite_matrix;
use crate::error::Result;

/// The classification of one configuration, with the smallest relative singular value behind
/// each decision (0 = exactly singular).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Singularity {
    pub configuration_space: bool,
    pub actuator: bool,
    pub end_effector: bool,
    pub sigma_constraint: f64,
    pub sigma_passive: f64,
    pub sigma_end_effector: f64,
}

impl Singularity {
    pub fn any(&self) -> bool {
        self.configuration_space || self.actuator || self.end_effector
    }
}

fn singular_values_padded(m: &DMatrix<f64>) -> Result<(nalgebra::DVector<f64>, DMatrix<f64>)> {
    // Pad to a square matrix so the SVD returns a full set of right singular vectors.
    let n = m.nrows().max(m.ncols());
    let mut sq = DMatrix::zeros(n, n);
    sq.view_mut((0, 0), (m.nrows(), m.ncols())).copy_from(m);
    let svd = crate::linalg::svd(sq, false, true, "singularity classification")?;
    let vt = svd.v_t.unwrap_or_else(|| DMatrix::identity(n, n));
    Ok((svd.singular_values, vt))
}

/// Classify a configuration from `H_a` (m × n_a), `H_p` (m × n_p) and `E` (k × (n_a + n_p)),
/// columns of E ordered (actuated, passive).
/// An error naming `arg` when an entry is not finite (the configuration overflowed).
pub fn classify(
    h_a: &DMatrix<f64>,
    h_p: &DMatrix<f64>,
    e: &DMatrix<f64>,
    tol: f64,
    arg: &str,
) -> Result<Singularity> {
    for m in [h_a, h_p, e] {
        check_finite_matrix(m.as_slice(), arg)?;
    }
    // Ranks do not depend on scale: work with the largest entry of each matrix at 1.
    let hs = h_a.amax().max(h_p.amax());
    let hs = if hs > 0.0 { hs } else { 1.0 };
    let es = if e.amax() > 0.0 { e.amax() } else { 1.0 };
    let (h_a, h_p, e) = (&(h_a / hs), &(h_p / hs), &(e / es));
    let (m, na, np) = (h_a.nrows(), h_a.ncols(), h_p.ncols());
    let n = na + np;
    let mut h = DMatrix::zeros(m, n);
    h.view_mut((0, 0), (m, na)).copy_from(h_a);
    h.view_mut((0, na), (m, np)).copy_from(h_p);
    let (sv, vt) = singular_values_padded(&h)?;
    let smax = sv.max();
    let rel = |s: f64| if smax > 0.0 { s / smax } else { 0.0 };
    // The m largest singular values of H decide its row rank.
    let mut sorted: Vec<f64> = sv.iter().cloned().collect();
    sorted.sort_by(|a, b| b.total_cmp(a));
    let sigma_constraint = if m <= n { rel(sorted[m - 1]) } else { 0.0 };
    let rank_h = sorted.iter().filter(|&&s| rel(s) > tol).count();

    let (svp, _) = singular_values_padded(h_p)?;
    let mut sp: Vec<f64> = svp.iter().cloned().collect();
    sp.sort_by(|a, b| b.total_cmp(a));
    let sigma_passive = rel(sp.get(np.min(m).saturating_sub(1)).cloned().unwrap_or(0.0));
    let actuator = np > m || sigma_passive <= tol;

    // Tangent space: right singular vectors of H with (relatively) zero singular values.
    let null: Vec<usize> = (0..n).filter(|&i| rel(sv[i]) <= tol).collect();
    let sigma_end_effector = if null.is_empty() {
        1.0
    } else {
        let mut basis = DMatrix::zeros(n, null.len());
        for (c, &i) in null.iter().enumerate() {
            for r in 0..n {
                basis[(r, c)] = vt[(i, r)];
            }
        }
        let en = e * basis;
        let emax = crate::linalg::svd(e.clone(), false, false, "singularity classification")?
            .singular_values
            .max();
        let want = e.nrows().min(null.len());
        let (s_en, _) = singular_values_padded(&en)?;
        let mut s: Vec<f64> = s_en.iter().cloned().collect();
        s.sort_by(|a, b| b.total_cmp(a));
        if emax > 0.0 {
            s.get(want.saturating_sub(1)).cloned().unwrap_or(0.0) / emax
        } else {
            0.0
        }
    };
    Ok(Singularity {
        configuration_space: rank_h < m,
        actuator,
        end_effector: sigma_end_effector <= tol,
        sigma_constraint,
        sigma_passive,
        sigma_end_effector,
    })
}
