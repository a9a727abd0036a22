//! Dynamics of open chains (book chapter 8).
//!
//! | file | algorithm | book |
//! |---|---|---|
//! | [`rnea`] | inverse dynamics, recursive Newton-Euler, O(n) | section 8.3.2, eqs. 8.50-8.56 |
//! | [`crba`] | mass matrix, composite rigid bodies, O(n²) | section 8.4 (Featherstone ch. 6) |
//! | [`aba`] | forward dynamics, articulated bodies, O(n) | section 8.5 (Featherstone ch. 7) |
//! | [`derivatives`] | ∂τ/∂θ, ∂τ/∂θ̇ (RNEA), ∂θ̈/∂(θ, θ̇, τ) (FD), O(n²) | Carpentier & Mansard 2018 |
//! | [`terms`] | g(θ), c(θ, θ̇), Jᵀ F_tip, C(θ, θ̇), Γ(θ), energies, Λ(θ) | sections 8.1-8.6 |
//! | [`integrate`] | explicit / semi-implicit Euler, RK4, `simulate` | section 8.5 |
//! | [`step_derivatives`] | ∂x⁺/∂x, ∂x⁺/∂τ of one integration step | chain rule on [`derivatives`] |
//!
//! All algorithms work on the link frames of [`crate::model::LinkInertias`]: link i's frame {i}
//! (at its centre of mass in the reference's data), joint axis `A_i` in {i}, spatial inertia
//! `G_i` in {i}. Twists (ω, v), wrenches (m, f). Per-call scratch space lives in a
//! [`Workspace`], sized once for n joints, so calls do not allocate.
//!
//! Transforms between successive link frames are kept as rotation/translation pairs ([`Xf`])
//! and applied to 6-vectors through their 3×3 blocks, never as 6×6 adjoint matrices, except in
//! the O(n²) inertia congruences of CRBA and ABA.

pub mod aba;
pub mod crba;
pub mod derivatives;
pub mod integrate;
pub mod rnea;
pub mod step_derivatives;
pub mod terms;

pub use aba::aba;
pub use crba::crba;
pub use derivatives::{aba_derivatives, rnea_derivatives};
pub use integrate::{Integrator, simulate};
pub use rnea::rnea;

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::so3;
use crate::model::{LinkInertias, OpenChain};
use crate::spatial::inertia::RigidInertia;

/// A rigid transform T = (R, p) acting on twists and wrenches.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Xf {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Default for Xf {
    fn default() -> Self {
        Xf {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }
}

#[inline]
fn top(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}
#[inline]
fn bot(v: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(v[3], v[4], v[5])
}
#[inline]
pub(crate) fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
}

impl Xf {
    /// From a 4×4 homogeneous transform.
    #[inline]
    pub fn from_matrix(t: &Matrix4<f64>) -> Self {
        Xf {
            r: t.fixed_view::<3, 3>(0, 0).into_owned(),
            p: Vector3::new(t[(0, 3)], t[(1, 3)], t[(2, 3)]),
        }
    }
    /// The 4×4 matrix.
    pub fn to_matrix(&self) -> Matrix4<f64> {
        crate::lie::se3::from_rp(&self.r, &self.p)
    }
    /// T⁻¹ = (Rᵀ, −Rᵀ p).
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.r.transpose();
        Xf {
            r: rt,
            p: -(rt * self.p),
        }
    }
    /// T₁ T₂.
    #[inline]
    pub fn compose(&self, other: &Xf) -> Self {
        Xf {
            r: self.r * other.r,
            p: self.r * other.p + self.p,
        }
    }
    /// `[Ad_T] V = (R ω, p × R ω + R v)` (eq. 3.83).
    #[inline]
    pub fn act(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let w = self.r * top(v);
        let lin = self.p.cross(&w) + self.r * bot(v);
        join(&w, &lin)
    }
    /// `[Ad_T]ᵀ F = (Rᵀ (m − p × f), Rᵀ f)`: a wrench expressed in the frame T maps into moved
    /// back to the frame it came from (eq. 3.95).
    #[inline]
    pub fn act_t(&self, f: &Vector6<f64>) -> Vector6<f64> {
        let fl = bot(f);
        let m = top(f) - self.p.cross(&fl);
        join(&(self.r.tr_mul(&m)), &(self.r.tr_mul(&fl)))
    }
    /// The 6×6 adjoint `[[R, 0], [[p]R, R]]`.
    pub fn adjoint(&self) -> Matrix6<f64> {
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r);
        a.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(so3::hat(&self.p) * self.r));
        a
    }
    /// `[Ad_T]ᵀ I [Ad_T]`: an inertia expressed in the frame T maps into, seen from the frame
    /// it came from (eq. 8.42).
    ///
    /// With `I = [[A, B], [Bᵀ, C]]` (blocks in (ω, v) order) and `[Ad_T] = [[R, 0], [P R, R]]`,
    /// `P = [p]`, the product is done blockwise on 3×3 blocks (about half the flops of two
    /// dense 6×6 products):
    /// `[[Rᵀ (A + BP + (BP)ᵀ − P C P) R, Rᵀ (B − P C) R], [·ᵀ, Rᵀ C R]]`.
    ///
    /// A rigid-body inertia (and a sum of them, as CRBA's composite inertias) has `C = m I` and
    /// `B = [h]` skew-symmetric (h = m c): detected exactly, the product then needs
    /// `A' = A + p hᵀ + h pᵀ − 2 (h·p) I − m (p pᵀ − |p|² I)`, `B' = [Rᵀ (h − m p)]`, `C' = m I`
    /// (`[h][p] = p hᵀ − (h·p) I`, `[p]² = p pᵀ − |p|² I`, `Rᵀ [x] R = [Rᵀ x]`), a third of the
    /// work of the general case.
    #[inline]
    pub fn congruence(&self, i: &Matrix6<f64>) -> Matrix6<f64> {
        if is_rigid(i) {
            return self.congruence_rigid(i);
        }
        let mut out = Matrix6::zeros();
        self.congruence_add_general(i, &mut out);
        out
    }

    /// [`Xf::congruence`] of an inertia with the rigid-body structure `C = m I`, `B = [h]`
    /// (the caller has checked [`is_rigid`]).
    #[inline]
    pub(crate) fn congruence_rigid(&self, i: &Matrix6<f64>) -> Matrix6<f64> {
        let a: Matrix3<f64> = i.fixed_view::<3, 3>(0, 0).into_owned();
        let b: Matrix3<f64> = i.fixed_view::<3, 3>(0, 3).into_owned();
        let m = i[(3, 3)];
        let h = so3::vee(&b);
        let p = &self.p;
        let hp = h.dot(p);
        let ph = p * h.transpose();
        let a2 = a + ph + ph.transpose() - p * p.transpose() * m
            + Matrix3::identity() * (m * p.norm_squared() - 2.0 * hp);
        let r = &self.r;
        let ta = r.tr_mul(&(a2 * r));
        let tb = so3::hat(&r.tr_mul(&(h - p * m)));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ta);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&tb);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&tb.transpose());
        out[(3, 3)] = m;
        out[(4, 4)] = m;
        out[(5, 5)] = m;
        out
    }

    /// `out += [Ad_T]ᵀ I [Ad_T]` for a general symmetric inertia (the blockwise formula of
    /// [`Xf::congruence`]). The products with `P = [p]` are column cross products
    /// ([`mul_hat`], 18 multiplications instead of 27): `BP = B[p]`, `E = C[p]` gives
    /// `PC = −Eᵀ` and `PCP = −Eᵀ[p]` (C symmetric), so `A' = A + BP + (BP)ᵀ + Eᵀ[p]` and
    /// `B' = B + Eᵀ`; the result is accumulated in place (no 6×6 temporary).
    #[inline]
    pub(crate) fn congruence_add_general(&self, i: &Matrix6<f64>, out: &mut Matrix6<f64>) {
        let a: Matrix3<f64> = i.fixed_view::<3, 3>(0, 0).into_owned();
        let b: Matrix3<f64> = i.fixed_view::<3, 3>(0, 3).into_owned();
        let c: Matrix3<f64> = i.fixed_view::<3, 3>(3, 3).into_owned();
        let p = &self.p;
        let bp = mul_hat(&b, p);
        let et = mul_hat(&c, p).transpose();
        let a2 = a + bp + bp.transpose() + mul_hat(&et, p);
        let b2 = b + et;
        let r = &self.r;
        let ta = r.tr_mul(&(a2 * r));
        let tb = r.tr_mul(&(b2 * r));
        let tc = r.tr_mul(&(c * r));
        for col in 0..3 {
            for row in 0..3 {
                out[(row, col)] += ta[(row, col)];
                out[(row, col + 3)] += tb[(row, col)];
                out[(row + 3, col)] += tb[(col, row)];
                out[(row + 3, col + 3)] += tc[(row, col)];
            }
        }
    }
}

/// `M [p]` by columns: `[p]`'s columns are `(0, p_z, −p_y)`, `(−p_z, 0, p_x)`, `(p_y, −p_x, 0)`.
#[inline(always)]
pub(crate) fn mul_hat(m: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    Matrix3::from_columns(&[
        c1 * p.z - c2 * p.y,
        c2 * p.x - c0 * p.z,
        c0 * p.y - c1 * p.x,
    ])
}

/// Whether a 6×6 inertia has the exact rigid-body structure `[[A, [h]], [[h]ᵀ, m I]]` (a rigid
/// body or a sum of rigid bodies, as CRBA's composites): `C = m I` and `B` skew-symmetric.
#[inline]
pub(crate) fn is_rigid(i: &Matrix6<f64>) -> bool {
    let m = i[(3, 3)];
    i[(4, 4)] == m
        && i[(5, 5)] == m
        && i[(3, 4)] == 0.0
        && i[(3, 5)] == 0.0
        && i[(4, 5)] == 0.0
        && i[(4, 3)] == 0.0
        && i[(5, 3)] == 0.0
        && i[(5, 4)] == 0.0
        && i[(0, 3)] == 0.0
        && i[(1, 4)] == 0.0
        && i[(2, 5)] == 0.0
        && i[(0, 4)] == -i[(1, 3)]
        && i[(0, 5)] == -i[(2, 3)]
        && i[(1, 5)] == -i[(2, 4)]
}

/// `ad_V W = [V, W] = (ω × ω', ω × v' + v × ω')` (eq. 3.87).
#[inline]
pub fn ad_mul(v: &Vector6<f64>, w: &Vector6<f64>) -> Vector6<f64> {
    let (o, l) = (top(v), bot(v));
    let (o2, l2) = (top(w), bot(w));
    join(&o.cross(&o2), &(o.cross(&l2) + l.cross(&o2)))
}

/// `−[ad_V]ᵀ F = (ω × m + v × f, ω × f)`: the velocity-product wrench of eq. 8.41.
#[inline]
pub fn ad_t_neg(v: &Vector6<f64>, f: &Vector6<f64>) -> Vector6<f64> {
    let (o, l) = (top(v), bot(v));
    let (m, fl) = (top(f), bot(f));
    join(&(o.cross(&m) + l.cross(&fl)), &o.cross(&fl))
}

/// `exp(−[A] θ)` for a joint screw A = (ω, v) with ‖ω‖ = 1 (revolute, helical) or ω = 0
/// (prismatic), eq. 3.88; the general ‖ω‖ ≠ 1 case rescales the angle. Always inlined: with
/// two callers (the link transforms and CRBA's base-frame poses) LLVM would otherwise keep it
/// out of line, a call per joint on the hot path of RNEA and ABA.
#[inline(always)]
pub fn screw_exp(a: &Vector6<f64>, theta: f64) -> Xf {
    let w = top(a);
    let s2 = w.norm_squared();
    if s2 == 0.0 {
        return Xf {
            r: Matrix3::identity(),
            p: bot(a) * theta,
        };
    }
    // The joint axes A_i = [Ad_{M_0i^-1}] S_i of a chain have |omega| = 1 to rounding: use the
    // unit-axis expansion directly; otherwise rescale to a unit axis and angle theta |omega|.
    let (r, p) = if (s2 - 1.0).abs() <= 4.0 * f64::EPSILON {
        crate::kinematics::fk::screw_exp_rp(a, theta)
    } else {
        let s = s2.sqrt();
        crate::kinematics::fk::screw_exp_rp(&(a / s), theta * s)
    };
    Xf { r, p }
}

/// Scratch space for the algorithms of this module, sized for n joints. Create one per thread
/// and reuse it: no call allocates once the workspace has the right size.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    n: usize,
    /// `T_{i,i-1}(θ_i) = exp(−[A_i]θ_i) M_{i-1,i}⁻¹` for i = 1..n, then `T_{n+1,n} = M_{n,n+1}⁻¹`.
    pub xf: Vec<Xf>,
    /// Link twists V_i (n + 1 entries, V_0 = 0 for the base).
    pub v: Vec<Vector6<f64>>,
    /// Link accelerations V̇_i (n + 1 entries).
    pub a: Vec<Vector6<f64>>,
    /// Wrenches / bias forces (n entries).
    pub f: Vec<Vector6<f64>>,
    /// Bias accelerations `ad_{V_i} A_i θ̇_i` (ABA, n entries).
    pub c: Vec<Vector6<f64>>,
    /// Composite (CRBA's general path) or articulated (ABA) inertias (n entries).
    pub inertia: Vec<Matrix6<f64>>,
    /// CRBA: composite inertias of links i..n in the base frame, as ten numbers (n entries).
    pub composite: Vec<RigidInertia>,
    /// CRBA: joint axes in the base frame, `[Ad_{T_{0,i}}] A_i` (n entries).
    pub axes: Vec<Vector6<f64>>,
    /// ABA: U_i = I^A_i A_i.
    pub u: Vec<Vector6<f64>>,
    /// ABA: D_i = A_iᵀ U_i and u_i = τ_i − A_iᵀ p^A_i.
    pub d: Vec<f64>,
    pub uu: Vec<f64>,
    /// A joint vector of scratch (n entries).
    pub tmp: Vec<f64>,
}

impl Workspace {
    /// A workspace for n-joint chains.
    pub fn new(n: usize) -> Self {
        let mut w = Workspace::default();
        w.resize(n);
        w
    }
    /// A workspace for `chain`.
    pub fn for_chain(chain: &OpenChain) -> Self {
        Self::new(chain.dof())
    }
    /// Number of joints this workspace is sized for.
    pub fn dof(&self) -> usize {
        self.n
    }
    /// Resize for n joints (allocates only when n changes).
    pub fn resize(&mut self, n: usize) {
        if self.n == n && self.xf.len() == n + 1 {
            return;
        }
        self.n = n;
        self.xf = vec![Xf::default(); n + 1];
        self.v = vec![Vector6::zeros(); n + 1];
        self.a = vec![Vector6::zeros(); n + 1];
        self.f = vec![Vector6::zeros(); n];
        self.c = vec![Vector6::zeros(); n];
        self.inertia = vec![Matrix6::zeros(); n];
        self.composite = vec![RigidInertia::zero(); n];
        self.axes = vec![Vector6::zeros(); n];
        self.u = vec![Vector6::zeros(); n];
        self.d = vec![0.0; n];
        self.uu = vec![0.0; n];
        self.tmp = vec![0.0; n];
    }

    /// Fill `xf` for configuration θ (the first step of every algorithm).
    #[inline]
    pub(crate) fn link_transforms(&mut self, li: &LinkInertias, theta: &[f64]) {
        let n = self.n;
        // Indexes several per-joint arrays in step; clearer than a zip of iterators.
        #[allow(clippy::needless_range_loop)]
        for i in 0..n {
            let minv = Xf::from_matrix(&li.m_list[i]).inverse();
            self.xf[i] = screw_exp(&li.a_list[i], -theta[i]).compose(&minv);
        }
        self.xf[n] = Xf::from_matrix(&li.m_list[n]).inverse();
    }
}

/// Check the sizes of a call: the workspace, the chain's inertias and every joint vector.
pub(crate) fn check_call(
    li: &LinkInertias,
    ws: &mut Workspace,
    vecs: &[(&str, &[f64])],
) -> Result<()> {
    let n = li.g_list.len();
    if li.m_list.len() != n + 1 || li.a_list.len() != n {
        return Err(MrError::invalid(
            "chain",
            "inconsistent mass properties (Mlist must have n + 1 frames, Glist n inertias)",
        ));
    }
    ws.resize(n);
    for (name, v) in vecs {
        if v.len() != n {
            return Err(MrError::shape(
                name,
                format!("({n},) joint values"),
                format!("({},)", v.len()),
            ));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite(name));
        }
    }
    Ok(())
}

/// Build mass properties directly from the reference's raw lists (`Mlist`, `Glist`, `Slist`),
/// as the drop-in functions receive them on every call: shapes and finiteness are checked and
/// every `G_i` must be a symmetric matrix with nonnegative mass (physically impossible ones are
/// computed with, as the reference does), but the transforms are not projected or tested
/// for SE(3) membership (the reference does not either).
pub fn link_inertias_from_raw(
    m_list: Vec<Matrix4<f64>>,
    g_list: Vec<Matrix6<f64>>,
    s_list: &[Vector6<f64>],
) -> Result<LinkInertias> {
    build_link_inertias(m_list, g_list, s_list, |_, _| Ok(()))
}

/// The one place `LinkInertias` are made: list lengths, then `check_frame(i, M_{i-1,i})` on
/// every link frame, then every `G_i` checked as a spatial inertia (errors for what cannot be
/// computed with; physically impossible ones are listed in `impossible`), then the home frames
/// `M_{0,i} = M_{0,1} ... M_{i-1,i}` and the joint axes in the link frames
/// `A_i = [Ad_{M_{0,i}^{-1}}] S_i` (book eq. 8.49).
pub(crate) fn build_link_inertias(
    m_list: Vec<Matrix4<f64>>,
    g_list: Vec<Matrix6<f64>>,
    s_list: &[Vector6<f64>],
    check_frame: impl Fn(usize, &Matrix4<f64>) -> Result<()>,
) -> Result<LinkInertias> {
    let n = s_list.len();
    if m_list.len() != n + 1 {
        return Err(MrError::shape(
            "Mlist",
            format!(
                "{} link frames M_(i-1,i) (n + 1 for the n = {n} screw axes of Slist)",
                n + 1
            ),
            format!("{}", m_list.len()),
        ));
    }
    if g_list.len() != n {
        return Err(MrError::shape(
            "Glist",
            format!("{n} spatial inertias (one per joint)"),
            format!("{}", g_list.len()),
        ));
    }
    for (i, mi) in m_list.iter().enumerate() {
        check_frame(i, mi)?;
    }
    let mut impossible = Vec::new();
    for (i, g) in g_list.iter().enumerate() {
        if let Some(reason) = crate::spatial::inertia::check_computable(g, &format!("Glist[{i}]"))?
        {
            impossible.push((i, reason));
        }
    }
    let mut home_frames = Vec::with_capacity(n + 1);
    let mut acc = Xf::default();
    let mut a_list = Vec::with_capacity(n);
    for (i, mi) in m_list.iter().enumerate() {
        acc = acc.compose(&Xf::from_matrix(mi));
        home_frames.push(acc.to_matrix());
        if i < n {
            a_list.push(acc.inverse().act(&s_list[i]));
        }
    }
    Ok(LinkInertias {
        m_list,
        g_list,
        home_frames,
        a_list,
        impossible,
    })
}

/// Default gravity (m/s²), along −z of the space frame.
pub const GRAVITY: Vector3<f64> = Vector3::new(0.0, 0.0, -9.81);

#[cfg(test)]
mod tests {
    use super::*;

    fn xf(seed: f64) -> Xf {
        let w = Vector3::new(0.3 + seed, -0.7, 0.4 * seed - 0.2);
        Xf {
            r: so3::exp(&w),
            p: Vector3::new(0.25 - seed, 0.6, -0.35 * seed),
        }
    }

    /// The blockwise congruences against the dense product `[Ad]ᵀ I [Ad]`, for a rigid-body
    /// inertia (fast path), a general symmetric positive-definite one (the articulated inertias
    /// of ABA) and the ABA split `[Ad]ᵀ (I − U Uᵀ/D) [Ad] = [Ad]ᵀ I [Ad] − U'U'ᵀ/D`.
    #[test]
    fn congruence_matches_dense_product() {
        for k in 0..5 {
            let x = xf(k as f64 * 0.37);
            let ad = x.adjoint();
            let h = Vector3::new(0.2, -0.1 + 0.05 * k as f64, 0.3);
            let m = 2.5;
            let mut g = Matrix6::zeros();
            let ic = Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.5);
            g.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(ic - so3::hat(&h) * so3::hat(&h) / m));
            g.fixed_view_mut::<3, 3>(0, 3).copy_from(&so3::hat(&h));
            g.fixed_view_mut::<3, 3>(3, 0)
                .copy_from(&so3::hat(&h).transpose());
            g.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(Matrix3::identity() * m));
            assert!(is_rigid(&g));
            let dense = ad.transpose() * g * ad;
            assert!((x.congruence(&g) - dense).amax() < 1e-13);
            assert!((x.congruence_rigid(&g) - dense).amax() < 1e-13);

            let l = Matrix6::from_fn(|i, j| ((i * 7 + j * 3 + k) % 11) as f64 * 0.1 - 0.4);
            let ig = l * l.transpose() + Matrix6::identity();
            assert!(!is_rigid(&ig));
            let dense = ad.transpose() * ig * ad;
            assert!((x.congruence(&ig) - dense).amax() < 1e-12);
            let mut acc = Matrix6::identity();
            x.congruence_add_general(&ig, &mut acc);
            assert!((acc - dense - Matrix6::identity()).amax() < 1e-12);

            let a = Vector6::new(0.0, 0.6, 0.8, 0.1, -0.2, 0.05);
            let u = g * a;
            let d = a.dot(&u);
            let ia = g - u * u.transpose() / d;
            let xu = x.act_t(&u);
            let split = x.congruence_rigid(&g) - xu * xu.transpose() / d;
            assert!((split - ad.transpose() * ia * ad).amax() < 1e-12);
        }
    }
}
