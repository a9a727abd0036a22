//! Inverse dynamics by the recursive Newton-Euler algorithm (book section 8.3.2).
//!
//! Forward iterations, i = 1..n (eqs. 8.50-8.52):
//! ```text
//! T_{i,i-1} = exp(−[A_i] θ_i) M_{i-1,i}⁻¹
//! V_i  = [Ad_{T_{i,i-1}}] V_{i-1} + A_i θ̇_i
//! V̇_i  = [Ad_{T_{i,i-1}}] V̇_{i-1} + [ad_{V_i}] A_i θ̇_i + A_i θ̈_i      V_0 = 0, V̇_0 = (0, −g)
//! ```
//! Backward iterations, i = n..1 (eqs. 8.53-8.54):
//! ```text
//! F_i = [Ad_{T_{i+1,i}}]ᵀ F_{i+1} + G_i V̇_i − [ad_{V_i}]ᵀ G_i V_i       F_{n+1} = F_tip
//! τ_i = F_iᵀ A_i
//! ```
//! Gravity enters as the base acceleration V̇_0 = (0, −g); F_tip is the wrench the end-effector
//! applies to the environment, expressed in the end-effector frame {n+1}.

use nalgebra::{Vector3, Vector6};

use super::{Workspace, check_call};
use crate::error::Result;
use crate::lie::se3::{bracket, dual_bracket, join};
use crate::model::LinkInertias;

/// τ = M(θ) θ̈ + c(θ, θ̇) + g(θ) + Jᵀ(θ) F_tip by RNEA; writes n torques into `tau`.
// The book's argument list (InverseDynamics, section 8.3) plus the workspace and output buffer.
#[allow(clippy::too_many_arguments)]
pub fn rnea(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    ddtheta: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    tau: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[
            ("theta", theta),
            ("dtheta", dtheta),
            ("ddtheta", ddtheta),
            ("tau", tau),
        ],
    )?;
    ws.link_transforms(li, theta);
    rnea_unchecked(li, ws, dtheta, ddtheta, g, f_tip, tau);
    Ok(())
}

/// RNEA once `ws.xf` holds the link transforms for θ (sizes already checked).
#[inline]
pub(crate) fn rnea_unchecked(
    li: &LinkInertias,
    ws: &mut Workspace,
    dtheta: &[f64],
    ddtheta: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    tau: &mut [f64],
) {
    let n = ws.dof();
    ws.v[0] = Vector6::zeros();
    ws.a[0] = join(&Vector3::zeros(), &(-g));
    for i in 0..n {
        let x = &ws.xf[i];
        let ai = &li.a_list[i];
        let vi = x.act(&ws.v[i]) + ai * dtheta[i];
        let acc = x.act(&ws.a[i]) + bracket(&vi, ai) * dtheta[i] + ai * ddtheta[i];
        ws.v[i + 1] = vi;
        ws.a[i + 1] = acc;
    }
    let mut f = match f_tip {
        Some(ft) => *ft,
        None => Vector6::zeros(),
    };
    for i in (0..n).rev() {
        let gi = &li.g_list[i];
        let vi = &ws.v[i + 1];
        f = ws.xf[i + 1].coact(&f) + gi * ws.a[i + 1] + dual_bracket(vi, &(gi * vi));
        tau[i] = f.dot(&li.a_list[i]);
    }
}
