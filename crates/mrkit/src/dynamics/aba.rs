//! Forward dynamics by the articulated-body algorithm (Featherstone, *Rigid Body Dynamics
//! Algorithms*, section 7.3), O(n). The reference solves M θ̈ = τ − h with an explicit inverse
//! of M (book eq. 8.84); ABA never forms M.
//!
//! Pass 1 (outward): V_i and the bias acceleration c_i = [ad_{V_i}] A_i θ̇_i as in RNEA; the
//! articulated inertia starts as I^A_i = G_i and the bias force as p^A_i = −[ad_{V_i}]ᵀ G_i V_i
//! (plus [Ad_{T_{n+1,n}}]ᵀ F_tip on the last link).
//! Pass 2 (inward): U_i = I^A_i A_i, D_i = A_iᵀ U_i, u_i = τ_i − A_iᵀ p^A_i, and the parent
//! receives `[Ad]ᵀ (I^A_i − U_i U_iᵀ / D_i) [Ad]` and `[Ad]ᵀ (p^A_i + I^a_i c_i + U_i u_i / D_i)`.
//! Pass 3 (outward): a'_i = [Ad_{T_{i,i-1}}] a_{i-1} + c_i, θ̈_i = (u_i − U_iᵀ a'_i) / D_i,
//! a_i = a'_i + A_i θ̈_i, with the base acceleration a_0 = (0, −g) standing in for gravity.

use nalgebra::{Vector3, Vector6};

use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::lie::se3::{bracket, dual_bracket, join};
use crate::lie::transform::is_rigid;
use crate::model::LinkInertias;

/// θ̈ = M(θ)⁻¹ (τ − c(θ, θ̇) − g(θ) − Jᵀ F_tip) by ABA, written into `ddtheta`.
/// Fails with a numerical error when an articulated inertia about a joint axis is not positive
/// (a singular mass matrix, e.g. a distal link without mass).
#[allow(clippy::too_many_arguments)]
pub fn aba(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    ddtheta: &mut [f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[
            ("theta", theta),
            ("dtheta", dtheta),
            ("tau", tau),
            ("ddtheta", ddtheta),
        ],
    )?;
    ws.link_transforms(li, theta);
    aba_unchecked(li, ws, dtheta, tau, g, f_tip, ddtheta)
}

/// ABA once `ws.xf` holds the link transforms.
pub(crate) fn aba_unchecked(
    li: &LinkInertias,
    ws: &mut Workspace,
    dtheta: &[f64],
    tau: &[f64],
    g: &Vector3<f64>,
    f_tip: Option<&Vector6<f64>>,
    ddtheta: &mut [f64],
) -> Result<()> {
    let n = ws.dof();
    ws.v[0] = Vector6::zeros();
    // The twist is carried in a local from one link to the next (not re-read from `ws.v`): the
    // reload of a just-stored vector stalls on store forwarding.
    let mut v = Vector6::zeros();
    // Indexes several per-joint arrays in step; clearer than a zip of iterators.
    #[allow(clippy::needless_range_loop)]
    for i in 0..n {
        let ai = &li.a_list[i];
        let vi = ws.xf[i].act(&v) + ai * dtheta[i];
        ws.c[i] = bracket(&vi, ai) * dtheta[i];
        let gi = &li.g_list[i];
        ws.f[i] = dual_bracket(&vi, &(gi * vi));
        ws.inertia[i] = *gi;
        ws.v[i + 1] = vi;
        v = vi;
    }
    if let (Some(ft), true) = (f_tip, n > 0) {
        let add = ws.xf[n].coact(ft);
        ws.f[n - 1] += add;
    }
    for i in (0..n).rev() {
        let ai = &li.a_list[i];
        let u = ws.inertia[i] * ai;
        let d = ai.dot(&u);
        // The articulated inertia is positive semi-definite, so its largest entry in magnitude
        // is on the diagonal.
        let ii = &ws.inertia[i];
        let scale = (0..6).fold(0.0f64, |m, k| m.max(ii[(k, k)].abs()));
        if !(d > 1e-14 * scale.max(f64::MIN_POSITIVE)) || !d.is_finite() {
            // The message names the inputs the articulated inertias come from.
            let msg = if d.is_finite() {
                format!(
                    "forward dynamics: the mass matrix is singular (the links beyond joint {i} \
                     have no inertia about its axis, D = {d:e}; see Glist, Mlist and Slist)"
                )
            } else {
                format!(
                    "forward dynamics: the articulated inertia about joint {i} is not finite \
                     (D = {d:e}): the link frames, inertias or screw axes (Mlist, Glist, Slist) \
                     are too large for float64"
                )
            };
            return Err(MrError::SingularMassMatrix { joint: i, msg });
        }
        let uu = tau[i] - ai.dot(&ws.f[i]);
        ws.u[i] = u;
        ws.d[i] = d;
        ws.uu[i] = uu;
        if i > 0 {
            let x = ws.xf[i];
            let c = ws.c[i];
            let ud = u * (1.0 / d);
            let (parent, rest) = ws.inertia.split_at_mut(i);
            let ii = &rest[0];
            let parent = &mut parent[i - 1];
            // I^a c = I^A c − U (Uᵀ c) / D, without forming I^a for the bias force.
            let pa = ws.f[i] + ii * c + ud * (uu - u.dot(&c));
            if is_rigid(ii) {
                // A lone rigid link (the last one): [Ad]ᵀ (I^A − U Uᵀ/D) [Ad] =
                // [Ad]ᵀ I^A [Ad] − (U' U'ᵀ)/D with U' = [Ad]ᵀ U, and the first term takes the
                // rigid-body congruence, a third of the general one.
                let xu = x.coact(&u);
                *parent += x.congruence_rigid(ii) - xu * (xu.transpose() * (1.0 / d));
            } else {
                let ia = ii - ud * u.transpose();
                x.congruence_add_general(&ia, parent);
            }
            ws.f[i - 1] += x.coact(&pa);
        }
    }
    let mut a = join(&Vector3::zeros(), &(-g));
    // Indexes several per-joint arrays in step; clearer than a zip of iterators.
    #[allow(clippy::needless_range_loop)]
    for i in 0..n {
        let ap = ws.xf[i].act(&a) + ws.c[i];
        // 1/D_i does not depend on the acceleration carried from the parent: as a separate
        // reciprocal it leaves the loop-carried chain (a division there is ~15 cycles of latency
        // per joint).
        let d_inv = 1.0 / ws.d[i];
        let qdd = (ws.uu[i] - ws.u[i].dot(&ap)) * d_inv;
        ddtheta[i] = qdd;
        a = ap + li.a_list[i] * qdd;
    }
    Ok(())
}
