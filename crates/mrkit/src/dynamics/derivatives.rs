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
//! section IV), with M⁻¹ from a Cholesky factorisation of the CRBA mass matrix (one triangular
//! inverse, see [`aba_derivatives`]).

use std::cell::RefCell;

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::crba::crba_unchecked;
use super::rnea::rnea_unchecked;
use super::{Workspace, check_call};
use crate::error::{MrError, Result};
use crate::lie::se3::{bracket, dual_bracket, join};
use crate::lie::so3;
use crate::lie::transform::is_rigid;
use crate::model::LinkInertias;

/// Per-thread scratch of the derivatives (sized on first use for n joints, reused after), so
/// that a call allocates nothing once warm.
#[derive(Default)]
struct Scratch {
    /// Partials of V_i, V̇_i along θ_j and θ̇_j (n × n each, index i * n + j).
    dvq: Vec<Vector6<f64>>,
    dvv: Vec<Vector6<f64>>,
    daq: Vec<Vector6<f64>>,
    dav: Vec<Vector6<f64>>,
    /// Partials of F_{i+1} along θ_j, θ̇_j (n each).
    dfq: Vec<Vector6<f64>>,
    dfv: Vec<Vector6<f64>>,
    /// Mass matrix, then its Cholesky factor (n × n); bias torques and zeros (n each).
    m: Vec<f64>,
    bias: Vec<f64>,
    zeros: Vec<f64>,
    /// 1 / L_ii of the Cholesky factor; θ̈ of [`aba_derivatives`] (n each).
    inv_diag: Vec<f64>,
    acc: Vec<f64>,
}

impl Scratch {
    fn resize(&mut self, n: usize) {
        if self.dfq.len() == n {
            return;
        }
        let z = Vector6::zeros();
        for v in [&mut self.dvq, &mut self.dvv, &mut self.daq, &mut self.dav] {
            *v = vec![z; n * n];
        }
        self.dfq = vec![z; n];
        self.dfv = vec![z; n];
        self.m = vec![0.0; n * n];
        self.bias = vec![0.0; n];
        self.zeros = vec![0.0; n];
        self.inv_diag = vec![0.0; n];
        self.acc = vec![0.0; n];
    }
}

/// `G x` for a link inertia: by the blocks `[[I, [h]], [[h]ᵀ, m 1]]` when it has the rigid-body
/// structure (`G (ω, v) = (I ω + h × v, m v − h × ω)`, 15 multiplications instead of 36), else
/// the dense product.
enum InertiaMul<'a> {
    Rigid {
        m: f64,
        h: Vector3<f64>,
        i: Matrix3<f64>,
    },
    Dense(&'a Matrix6<f64>),
}

impl<'a> InertiaMul<'a> {
    fn new(g: &'a Matrix6<f64>) -> Self {
        if is_rigid(g) {
            InertiaMul::Rigid {
                m: g[(3, 3)],
                h: so3::vee(&g.fixed_view::<3, 3>(0, 3).into_owned()),
                i: g.fixed_view::<3, 3>(0, 0).into_owned(),
            }
        } else {
            InertiaMul::Dense(g)
        }
    }

    #[inline]
    fn mul(&self, x: &Vector6<f64>) -> Vector6<f64> {
        match self {
            InertiaMul::Rigid { m, h, i } => {
                let (w, v) = (
                    Vector3::new(x[0], x[1], x[2]),
                    Vector3::new(x[3], x[4], x[5]),
                );
                join(&(i * w + h.cross(&v)), &(v * *m - h.cross(&w)))
            }
            InertiaMul::Dense(g) => *g * x,
        }
    }
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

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
/// ([`super::crba`]).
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
    SCRATCH.with_borrow_mut(|sc| {
        sc.resize(n);
        rnea_derivatives_unchecked(
            li,
            ws,
            sc,
            dtheta,
            ddtheta,
            g,
            f_tip,
            dtau_dtheta,
            dtau_ddtheta,
        );
    });
    Ok(())
}

/// [`rnea_derivatives`] once `ws.xf` holds the link transforms (sizes checked).
#[allow(clippy::too_many_arguments)]
fn rnea_derivatives_unchecked(
    li: &LinkInertias,
    ws: &mut Workspace,
    sc: &mut Scratch,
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
    let Scratch {
        dvq,
        dvv,
        daq,
        dav,
        dfq,
        dfv,
        ..
    } = sc;
    ws.v[0] = z;
    ws.a[0] = join(&Vector3::zeros(), &(-g));
    for i in 0..n {
        let x = ws.xf[i];
        let ai = li.a_list[i];
        let qd = dtheta[i];
        let xv = x.act(&ws.v[i]);
        let xa = x.act(&ws.a[i]);
        let vi = xv + ai * qd;
        let acc = xa + bracket(&vi, &ai) * qd + ai * ddtheta[i];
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
                q += bracket(&xv, &ai);
                v += ai;
                aq += bracket(&xa, &ai);
                av += bracket(&vi, &ai);
            }
            aq += bracket(&q, &ai) * qd;
            av += bracket(&v, &ai) * qd;
            dvq[k] = q;
            dvv[k] = v;
            daq[k] = aq;
            dav[k] = av;
        }
    }
    // Backward pass: dfq[j], dfv[j] hold ∂F_{i+1}/∂θ_j, ∂F_{i+1}/∂θ̇_j.
    dfq.fill(z);
    dfv.fill(z);
    let mut f_next = f_tip.copied().unwrap_or(z);
    for i in (0..n).rev() {
        let xn = ws.xf[i + 1];
        let gi = InertiaMul::new(&li.g_list[i]);
        let ai = &li.a_list[i];
        let vi = ws.v[i + 1];
        let gv = gi.mul(&vi);
        let f = xn.coact(&f_next) + gi.mul(&ws.a[i + 1]) + dual_bracket(&vi, &gv);
        let jump = (i + 1 < n).then(|| xn.coact(&dual_bracket(&li.a_list[i + 1], &f_next)));
        for j in 0..n {
            let mut q = xn.coact(&dfq[j]);
            let mut v = xn.coact(&dfv[j]);
            if j == i + 1 {
                if let Some(d) = jump {
                    q += d;
                }
            }
            if j <= i {
                let k = i * n + j;
                q += gi.mul(&daq[k])
                    + dual_bracket(&dvq[k], &gv)
                    + dual_bracket(&vi, &gi.mul(&dvq[k]));
                v += gi.mul(&dav[k])
                    + dual_bracket(&dvv[k], &gv)
                    + dual_bracket(&vi, &gi.mul(&dvv[k]));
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
    check_aba_call(
        li,
        ws,
        theta,
        dtheta,
        tau,
        f_tip,
        dacc_dtheta,
        dacc_ddtheta,
        minv,
    )?;
    SCRATCH.with_borrow_mut(|sc| {
        sc.resize(ws.dof());
        // θ̈ goes to the scratch's own buffer (no allocation per call).
        let mut acc = std::mem::take(&mut sc.acc);
        let res = aba_derivatives_unchecked(
            li,
            ws,
            sc,
            theta,
            dtheta,
            tau,
            g,
            f_tip,
            &mut acc,
            dacc_dtheta,
            dacc_ddtheta,
            minv,
        );
        sc.acc = acc;
        res
    })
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
    check_aba_call(
        li,
        ws,
        theta,
        dtheta,
        tau,
        f_tip,
        dacc_dtheta,
        dacc_ddtheta,
        minv,
    )?;
    let n = ws.dof();
    if acc.len() != n {
        return Err(MrError::shape(
            "acc",
            format!("({n},) joint accelerations"),
            format!("({},)", acc.len()),
        ));
    }
    SCRATCH.with_borrow_mut(|sc| {
        sc.resize(n);
        aba_derivatives_unchecked(
            li,
            ws,
            sc,
            theta,
            dtheta,
            tau,
            g,
            f_tip,
            acc,
            dacc_dtheta,
            dacc_ddtheta,
            minv,
        )
    })
}

/// The argument checks of [`aba_derivatives`], in its order (inputs, outputs, F_tip).
#[allow(clippy::too_many_arguments)]
fn check_aba_call(
    li: &LinkInertias,
    ws: &mut Workspace,
    theta: &[f64],
    dtheta: &[f64],
    tau: &[f64],
    f_tip: Option<&Vector6<f64>>,
    dacc_dtheta: &[f64],
    dacc_ddtheta: &[f64],
    minv: &[f64],
) -> Result<()> {
    check_call(
        li,
        ws,
        &[("theta", theta), ("dtheta", dtheta), ("tau", tau)],
    )?;
    let n = ws.dof();
    check_out("dacc_dtheta", dacc_dtheta, n)?;
    check_out("dacc_ddtheta", dacc_ddtheta, n)?;
    check_out("minv", minv, n)?;
    if let Some(ft) = f_tip {
        if ft.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite("f_tip"));
        }
    }
    Ok(())
}

/// The forward-dynamics derivatives once the sizes are checked (`acc`: n entries).
///
/// One pass of link transforms serves everything: M by CRBA, the bias b = ID(θ, θ̇, 0) by RNEA,
/// `M = L Lᵀ` (Cholesky), θ̈ = M⁻¹ (τ − b), then ∂ID/∂θ, ∂ID/∂θ̇ at θ̈ (Carpentier & Mansard's
/// order: FD, then the RNEA derivatives at FD's θ̈). M⁻¹ comes from the one triangular inverse
/// L⁻¹ (`M⁻¹ = L⁻ᵀ L⁻¹`, lower triangle then mirrored), and `−M⁻¹ ∂ID/∂x` by two triangular
/// solves in place, both done by whole rows so that the inner loops run over contiguous memory.
#[allow(clippy::too_many_arguments)]
fn aba_derivatives_unchecked(
    li: &LinkInertias,
    ws: &mut Workspace,
    sc: &mut Scratch,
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
    let n = ws.dof();
    ws.link_transforms(li, theta);
    crba_unchecked(li, ws, &mut sc.m);
    rnea_unchecked(li, ws, dtheta, &sc.zeros, g, f_tip, &mut sc.bias);
    if !cholesky(&mut sc.m, &mut sc.inv_diag, n) {
        return Err(MrError::numerical(
            "mass matrix is not positive definite (cannot factor M)",
        ));
    }
    for i in 0..n {
        acc[i] = tau[i] - sc.bias[i];
    }
    let (l, inv_d) = (&sc.m[..], &sc.inv_diag[..]);
    solve_rows(l, inv_d, n, acc, 1, 1.0);
    if acc.iter().any(|x| !x.is_finite()) {
        return Err(MrError::numerical(
            "forward dynamics: the accelerations are not finite",
        ));
    }
    rnea_derivatives_unchecked(li, ws, sc, dtheta, acc, g, f_tip, dacc_dtheta, dacc_ddtheta);
    let (l, inv_d) = (&sc.m[..], &sc.inv_diag[..]);
    cholesky_inverse(l, inv_d, n, minv);
    solve_rows(l, inv_d, n, dacc_dtheta, n, -1.0);
    solve_rows(l, inv_d, n, dacc_ddtheta, n, -1.0);
    Ok(())
}

/// In-place Cholesky factorisation `M = L Lᵀ` of the row-major n × n matrix `a` (L in the lower
/// triangle, `inv_diag` = 1 / L_ii); false when M is not positive definite.
fn cholesky(a: &mut [f64], inv_diag: &mut [f64], n: usize) -> bool {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if !(d > 0.0) || !d.is_finite() {
            return false;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        let inv = 1.0 / d;
        inv_diag[j] = inv;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s * inv;
        }
    }
    true
}

/// `row -= c · src` over the common length.
#[inline(always)]
fn axpy_neg(row: &mut [f64], c: f64, src: &[f64]) {
    for (x, y) in row.iter_mut().zip(src) {
        *x -= c * y;
    }
}

/// Solve `L Lᵀ X = sign · B` in place for the row-major n × m right-hand side `b`, by whole
/// rows: forward `Y_i = (B_i − Σ_{k<i} L_ik Y_k) / L_ii`, backward
/// `X_i = (Y_i − Σ_{k>i} L_ki X_k) / L_ii` (each step an update of m contiguous numbers).
fn solve_rows(l: &[f64], inv_diag: &[f64], n: usize, b: &mut [f64], m: usize, sign: f64) {
    for i in 0..n {
        let (done, rest) = b.split_at_mut(i * m);
        let row = &mut rest[..m];
        if sign != 1.0 {
            row.iter_mut().for_each(|x| *x *= sign);
        }
        for k in 0..i {
            axpy_neg(row, l[i * n + k], &done[k * m..(k + 1) * m]);
        }
        let s = inv_diag[i];
        row.iter_mut().for_each(|x| *x *= s);
    }
    for i in (0..n).rev() {
        let (head, tail) = b.split_at_mut((i + 1) * m);
        let row = &mut head[i * m..];
        for k in i + 1..n {
            axpy_neg(row, l[k * n + i], &tail[(k - i - 1) * m..(k - i) * m]);
        }
        let s = inv_diag[i];
        row.iter_mut().for_each(|x| *x *= s);
    }
}

/// `M⁻¹ = L⁻ᵀ L⁻¹` into the row-major n × n `out`: the rows of the lower-triangular `Y = L⁻¹`
/// by forward substitution on the identity (row i has entries in columns ≤ i only), then the
/// lower triangle of `X = L⁻ᵀ Y`, `X_i[..=i] = (Y_i − Σ_{k>i} L_ki X_k)[..=i] / L_ii` (row k > i
/// of X is needed in columns ≤ i < k only: its lower triangle), mirrored into the upper one.
fn cholesky_inverse(l: &[f64], inv_diag: &[f64], n: usize, out: &mut [f64]) {
    out.fill(0.0);
    for i in 0..n {
        let (done, rest) = out.split_at_mut(i * n);
        let row = &mut rest[..n];
        row[i] = 1.0;
        for k in 0..i {
            axpy_neg(&mut row[..=k], l[i * n + k], &done[k * n..=k * n + k]);
        }
        let s = inv_diag[i];
        row[..=i].iter_mut().for_each(|x| *x *= s);
    }
    for i in (0..n).rev() {
        let (head, tail) = out.split_at_mut((i + 1) * n);
        let row = &mut head[i * n..i * n + i + 1];
        for k in i + 1..n {
            let off = (k - i - 1) * n;
            axpy_neg(row, l[k * n + i], &tail[off..off + i + 1]);
        }
        let s = inv_diag[i];
        row.iter_mut().for_each(|x| *x *= s);
    }
    for i in 0..n {
        for j in 0..i {
            out[j * n + i] = out[i * n + j];
        }
    }
}
