//! Analytical derivatives of inverse and forward dynamics (issue 20), in the style of
//! Carpentier & Mansard, "Analytical derivatives of rigid body dynamics algorithms" (RSS 2018),
//! on the product-of-exponentials RNEA of book section 8.3.2 (see [`super::rnea`]).
//!
//! With `X_i = [Ad_{T_{i,i-1}}]`, `T_{i,i-1} = exp(−[A_i] θ_i) M_{i-1,i}⁻¹`, the only joint-angle
//! dependence of a transform is `∂X_i/∂θ_i = −[ad_{A_i}] X_i`. Differentiating the forward
//! recursion (eqs. 8.50-8.52) along θ_j and θ̇_j (j ≤ i; zero for j > i):
//! ```text
//! ∂V_i/∂θ_j  = X_i ∂V_{i-1}/∂θ_j + δ_ij [X_i V_{i-1}, A_i]
//! ∂V̇_i/∂θ_j  = X_i ∂V̇_{i-1}/∂θ_j + [∂V_i/∂θ_j, A_i] θ̇_i + δ_ij [X_i V̇_{i-1}, A_i]
//! ∂V_i/∂θ̇_j  = X_i ∂V_{i-1}/∂θ̇_j + δ_ij A_i
//! ∂V̇_i/∂θ̇_j  = X_i ∂V̇_{i-1}/∂θ̇_j + [∂V_i/∂θ̇_j, A_i] θ̇_i + δ_ij [V_i, A_i]
//! ```
//! and the backward recursion (eqs. 8.53-8.54), for every j, with `∂x` either partial:
//! ```text
//! ∂F_i = X_{i+1}ᵀ ∂F_{i+1} + δ_{j,i+1} X_{i+1}ᵀ (−[ad_{A_{i+1}}]ᵀ F_{i+1})
//!        + G_i ∂V̇_i − [ad_{∂V_i}]ᵀ G_i V_i − [ad_{V_i}]ᵀ G_i ∂V_i
//! ∂τ_i = A_iᵀ ∂F_i
//! ```
//! (`F_{n+1} = F_tip` is constant). The cost is O(n²) six-vector operations.
//!
//! Forward dynamics θ̈ = FD(θ, θ̇, τ) satisfies ID(θ, θ̇, FD(θ, θ̇, τ)) = τ, so
//! `∂FD/∂x = −M⁻¹ ∂ID/∂x` at θ̈ = FD (x = θ, θ̇) and `∂FD/∂τ = M⁻¹` (Carpentier & Mansard,
//! section IV), with M⁻¹ from a Cholesky factorisation of the CRBA mass matrix.

use nalgebra::{DMatrix, Vector3, Vector6};

use super::{Workspace, aba, ad_mul, ad_t_neg, check_call, crba, join};
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

fn check_out(name: &str, out: &[f64], n: usize) -> Result<()> {
    if out.len() != n * n {
        return Err(MrError::shape(
            name,
            format!("{} entries ({n} × {n})", n * n),
            format!("{}", out.len()),
        ));
    }
    Ok(())
}

/// ∂τ/∂θ and ∂τ/∂θ̇ of τ = RNEA(θ, θ̇, θ̈, g, F_tip), written row-major into `dtau_dtheta` and
/// `dtau_ddtheta` (n × n each, entry (i, j) = ∂τ_i/∂x_j). ∂τ/∂θ̈ is the mass matrix
/// ([`crba`]).
#[allow(clippy::too_many_arguments)]
pub fn rnea_derivatives(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    ddtheta: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    dtau_dtheta: &mut [f64],
    dtau_ddtheta: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[("theta", theta), ("dtheta", dtheta), ("ddtheta", ddtheta)],
    )?;
    let n = ws.dof();
    check_out("dtau_dtheta", dtau_dtheta, n)?;
    check_out("dtau_ddtheta", dtau_ddtheta, n)?;
    if let Some(ft) = f_tip {
        if ft.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite("f_tip"));
        }
    }
    ws.link_transforms(li, theta);
    rnea_derivatives_unchecked(li, ws, dtheta, ddtheta, g, f_tip, dtau_dtheta, dtau_ddtheta);
    Ok(())
}

/// [`rnea_derivatives`] once `ws.xf` holds the link transforms (sizes checked).
#[allow(clippy::too_many_arguments)]
fn rnea_derivatives_unchecked(
    li: &LinkInertias,
    ws: &mut Workspace,
    dtheta: &[f64],
    ddtheta: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    dq_out: &mut [f64],
    dv_out: &mut [f64],
) {
    let n = ws.dof();
    let z = Vector6::zeros();
    // Partials of V_i and V̇_i (link i = 0..n-1) along θ_j and θ̇_j, index i * n + j, j ≤ i.
    let mut dvq = vec![z; n * n];
    let mut dvv = vec![z; n * n];
    let mut daq = vec![z; n * n];
    let mut dav = vec![z; n * n];
    ws.v[0] = z;
    ws.a[0] = join(&Vector3::zeros(), &(-g));
    for i in 0..n {
        let x = ws.xf[i];
        let ai = li.a_list[i];
        let qd = dtheta[i];
        let xv = x.act(&ws.v[i]);
        let xa = x.act(&ws.a[i]);
        let vi = xv + ai * qd;
        let acc = xa + ad_mul(&vi, &ai) * qd + ai * ddtheta[i];
        ws.v[i + 1] = vi;
        ws.a[i + 1] = acc;
        for j in 0..=i {
            let k = i * n + j;
            let (mut q, mut v, mut aq, mut av) = if j < i {
                let p = (i - 1) * n + j;
                (
                    x.act(&dvq[p]),
                    x.act(&dvv[p]),
                    x.act(&daq[p]),
                    x.act(&dav[p]),
                )
            } else {
                (z, z, z, z)
            };
            if j == i {
                q += ad_mul(&xv, &ai);
                v += ai;
                aq += ad_mul(&xa, &ai);
                av += ad_mul(&vi, &ai);
            }
            aq += ad_mul(&q, &ai) * qd;
            av += ad_mul(&v, &ai) * qd;
            dvq[k] = q;
            dvv[k] = v;
            daq[k] = aq;
            dav[k] = av;
        }
    }
    // Backward pass: dfq[j], dfv[j] hold ∂F_{i+1}/∂θ_j, ∂F_{i+1}/∂θ̇_j.
    let mut dfq = vec![z; n];
    let mut dfv = vec![z; n];
    let mut f_next = f_tip.copied().unwrap_or(z);
    for i in (0..n).rev() {
        let xn = ws.xf[i + 1];
        let gi = &li.g_list[i];
        let ai = &li.a_list[i];
        let vi = ws.v[i + 1];
        let gv = gi * vi;
        let f = xn.act_t(&f_next) + gi * ws.a[i + 1] + ad_t_neg(&vi, &gv);
        let jump = (i + 1 < n).then(|| xn.act_t(&ad_t_neg(&li.a_list[i + 1], &f_next)));
        for j in 0..n {
            let mut q = xn.act_t(&dfq[j]);
            let mut v = xn.act_t(&dfv[j]);
            if j == i + 1 {
                if let Some(d) = jump {
                    q += d;
                }
            }
            if j <= i {
                let k = i * n + j;
                q += gi * daq[k] + ad_t_neg(&dvq[k], &gv) + ad_t_neg(&vi, &(gi * dvq[k]));
                v += gi * dav[k] + ad_t_neg(&dvv[k], &gv) + ad_t_neg(&vi, &(gi * dvv[k]));
            }
            dfq[j] = q;
            dfv[j] = v;
            dq_out[i * n + j] = q.dot(ai);
            dv_out[i * n + j] = v.dot(ai);
        }
        f_next = f;
    }
}

/// ∂θ̈/∂θ, ∂θ̈/∂θ̇ and ∂θ̈/∂τ = M⁻¹ of θ̈ = FD(θ, θ̇, τ, g, F_tip), row-major n × n each, by
/// `∂FD/∂x = −M⁻¹ ∂ID/∂x` at θ̈ = FD (Cholesky of M). Errors when M is not positive definite.
#[allow(clippy::too_many_arguments)]
pub fn aba_derivatives(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    dacc_dtheta: &mut [f64],
    dacc_ddtheta: &mut [f64],
    minv: &mut [f64],
) -> Result<()> {
    let mut acc = vec![0.0; theta.len()];
    aba_derivatives_acc(
        li,
        ws,
        theta,
        dtheta,
        tau,
        g,
        f_tip,
        &mut acc,
        dacc_dtheta,
        dacc_ddtheta,
        minv,
    )
}

/// [`aba_derivatives`] that also writes θ̈ = FD(θ, θ̇, τ) into `acc` (n entries).
#[allow(clippy::too_many_arguments)]
pub fn aba_derivatives_acc(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    acc: &mut [f64],
    dacc_dtheta: &mut [f64],
    dacc_ddtheta: &mut [f64],
    minv: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[("theta", theta), ("dtheta", dtheta), ("tau", tau)],
    )?;
    let n = ws.dof();
    if acc.len() != n {
        return Err(MrError::shape(
            "acc",
            format!("({n},) joint accelerations"),
            format!("({},)", acc.len()),
        ));
    }
    check_out("dacc_dtheta", dacc_dtheta, n)?;
    check_out("dacc_ddtheta", dacc_ddtheta, n)?;
    check_out("minv", minv, n)?;
    aba(li, ws, theta, dtheta, tau, g, f_tip, acc)?;
    let mut m = vec![0.0; n * n];
    crba(li, ws, theta, &mut m)?;
    rnea_derivatives(
        li,
        ws,
        theta,
        dtheta,
        acc,
        g,
        f_tip,
        dacc_dtheta,
        dacc_ddtheta,
    )?;
    let mm = DMatrix::from_row_slice(n, n, &m);
    let chol = mm.cholesky().ok_or_else(|| {
        MrError::numerical("mass matrix is not positive definite (cannot factor M)")
    })?;
    let inv = chol.inverse();
    for dst in [&mut *dacc_dtheta, &mut *dacc_ddtheta] {
        let d = DMatrix::from_row_slice(n, n, dst);
        let r = -(&chol.solve(&d));
        for i in 0..n {
            for j in 0..n {
                dst[i * n + j] = r[(i, j)];
            }
        }
    }
    for i in 0..n {
        for j in 0..n {
            minv[i * n + j] = inv[(i, j)];
        }
    }
    Ok(())
}
