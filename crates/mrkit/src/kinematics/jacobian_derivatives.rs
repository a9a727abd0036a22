//! Time derivative and joint-angle derivatives of the Jacobians of section 5.1 (issue 20).
//!
//! From eq. 5.11, `J_si = [Ad_{e^{[S_1]θ_1} ⋯ e^{[S_{i−1}]θ_{i−1}}}] S_i` changes with θ_j only
//! for j < i, and then by the Lie bracket (differentiating the adjoint products of eq. 5.11; the
//! kinematic Hessian of Carpentier & Mansard 2018):
//! ```text
//! ∂J_si/∂θ_j = [ad_{J_sj}] J_si    (j < i),   0 otherwise
//! ∂J_bi/∂θ_j = [ad_{J_bi}] J_bj    (j > i),   0 otherwise   (from eq. 5.18)
//! ```
//! so `dJ_si/dt = [ad_{Σ_{j<i} J_sj θ̇_j}] J_si` and `dJ_bi/dt = [ad_{J_bi}] Σ_{j>i} J_bj θ̇_j`:
//! O(n) for J̇ (the partial sums are the twists of the links), O(n²) for the Hessian.

use nalgebra::Vector6;

use super::jacobian::{jacobian_body, jacobian_space};
use crate::error::{MrError, Result};
use crate::lie::se3::bracket;
use crate::model::OpenChain;

fn columns(chain: &OpenChain, body: bool, theta: &[f64]) -> Result<Vec<Vector6<f64>>> {
    let mut cols = vec![Vector6::zeros(); chain.dof()];
    if body {
        jacobian_body(chain, theta, &mut cols)?;
    } else {
        jacobian_space(chain, theta, &mut cols)?;
    }
    Ok(cols)
}

fn check_out(out: &[f64], len: usize) -> Result<()> {
    if out.len() != len {
        return Err(MrError::shape(
            "out",
            format!("{len} entries"),
            format!("{}", out.len()),
        ));
    }
    Ok(())
}

/// `dJ/dt` of the space (`body = false`) or body Jacobian at (θ, θ̇), written row-major as a
/// 6 × n matrix into `out`.
pub fn jacobian_dot(
    chain: &OpenChain,
    body: bool,
    theta: &[f64],
    dtheta: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let n = chain.dof();
    chain.check_joint_vector("dtheta", dtheta)?;
    check_out(out, 6 * n)?;
    let cols = columns(chain, body, theta)?;
    let mut sum = Vector6::zeros();
    let mut put = |i: usize, c: Vector6<f64>| {
        for r in 0..6 {
            out[r * n + i] = c[r];
        }
    };
    if body {
        for i in (0..n).rev() {
            put(i, bracket(&cols[i], &sum));
            sum += cols[i] * dtheta[i];
        }
    } else {
        for i in 0..n {
            put(i, bracket(&sum, &cols[i]));
            sum += cols[i] * dtheta[i];
        }
    }
    Ok(())
}

/// The kinematic Hessian `∂J/∂θ` of the space or body Jacobian: `out[(j * 6 + r) * n + i]` =
/// `∂J_{r,i}/∂θ_j` (an n × 6 × n array, slice j being ∂J/∂θ_j).
pub fn kinematic_hessian(
    chain: &OpenChain,
    body: bool,
    theta: &[f64],
    out: &mut [f64],
) -> Result<()> {
    let n = chain.dof();
    check_out(out, 6 * n * n)?;
    let cols = columns(chain, body, theta)?;
    out.fill(0.0);
    for j in 0..n {
        for i in 0..n {
            let d = if body && j > i {
                bracket(&cols[i], &cols[j])
            } else if !body && j < i {
                bracket(&cols[j], &cols[i])
            } else {
                continue;
            };
            for r in 0..6 {
                out[(j * 6 + r) * n + i] = d[r];
            }
        }
    }
    Ok(())
}
