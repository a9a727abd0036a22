//! The mass matrix by the composite-rigid-body algorithm (Featherstone, *Rigid Body Dynamics
//! Algorithms*, section 6.2), O(n²) where the reference builds M column by column from n RNEA
//! passes (book section 8.4).
//!
//! With the composite inertia of links i..n expressed in {i},
//! `I^c_i = G_i + [Ad_{T_{i+1,i}}]ᵀ I^c_{i+1} [Ad_{T_{i+1,i}}]`, column i of M is the wrench
//! `F = I^c_i A_i` carried down the chain: `M_ii = A_iᵀ F`, and for j < i
//! `F ← [Ad_{T_{j+1,j}}]ᵀ F`, `M_ij = M_ji = A_jᵀ F`. M = Σ_i J_iᵀ G_i J_i (eq. 8.57) follows.

use nalgebra::DMatrixViewMut;

use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::model::LinkInertias;

/// M(θ) into `out`, an n × n row-major buffer.
pub fn crba(li: &LinkInertias, ws: &mut Workspace, theta: &[f64], out: &mut [f64]) -> Result<()> {
    check_call(li, ws, &[("theta", theta)])?;
    let n = ws.dof();
    if out.len() != n * n {
        return Err(MrError::shape(
            "out",
            format!("{} entries", n * n),
            format!("{}", out.len()),
        ));
    }
    ws.link_transforms(li, theta);
    crba_unchecked(li, ws, out);
    Ok(())
}

/// CRBA once `ws.xf` holds the link transforms.
pub(crate) fn crba_unchecked(li: &LinkInertias, ws: &mut Workspace, out: &mut [f64]) {
    let n = ws.dof();
    let mut m = DMatrixViewMut::from_slice(out, n, n);
    for i in 0..n {
        ws.inertia[i] = li.g_list[i];
    }
    for i in (0..n).rev() {
        let mut f = ws.inertia[i] * li.a_list[i];
        m[(i, i)] = f.dot(&li.a_list[i]);
        let mut j = i;
        while j > 0 {
            f = ws.xf[j].act_t(&f);
            j -= 1;
            let mij = f.dot(&li.a_list[j]);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
        if i > 0 {
            let add = ws.xf[i].congruence(&ws.inertia[i]);
            ws.inertia[i - 1] += add;
        }
    }
}
