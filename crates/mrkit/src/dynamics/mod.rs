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
//! | [`crate::lie::Se3`], [`crate::lie::se3`] (not here) | link transforms: act, coact, congruence, screw exp; brackets | sections 3.3, 8.2 |
//!
//! All algorithms work on the link frames of [`crate::model::LinkInertias`]: link i's frame {i}
//! (at its centre of mass in the reference's data), joint axis `A_i` in {i}, spatial inertia
//! `G_i` in {i}. Twists (ω, v), wrenches (m, f). Per-call scratch space lives in a
//! [`Workspace`], sized once for n joints, so calls do not allocate.
//!
//! Transforms between successive link frames are [`Se3`] rotation–translation pairs (the one
//! SE(3) type, `lie/transform.rs`), applied to twists by [`Se3::act`], to wrenches by
//! [`Se3::coact`] and to inertias by [`Se3::congruence`] through their 3×3 blocks, never as 6×6
//! adjoint matrices; the velocity products are [`se3::bracket`](crate::lie::se3::bracket)
//! (`ad_V W`) and [`se3::dual_bracket`](crate::lie::se3::dual_bracket) (`−ad_Vᵀ F`).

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

use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::Se3;
use crate::model::{LinkInertias, OpenChain};
use crate::spatial::inertia::RigidInertia;

/// Scratch space for the algorithms of this module, sized for n joints. Create one per thread
/// and reuse it: no call allocates once the workspace has the right size.
#[derive(Debug, Clone, Default)]
pub struct Workspace {
    n: usize,
    /// `T_{i,i-1}(θ_i) = exp(−[A_i]θ_i) M_{i-1,i}⁻¹` for i = 1..n, then `T_{n+1,n} = M_{n,n+1}⁻¹`.
    pub xf: Vec<Se3>,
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
        self.xf = vec![Se3::identity(); n + 1];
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
            let minv = Se3::from_matrix(&li.m_list[i]).inverse();
            self.xf[i] = Se3::screw_exp(&li.a_list[i], -theta[i]).compose(&minv);
        }
        self.xf[n] = Se3::from_matrix(&li.m_list[n]).inverse();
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
    let mut acc = Se3::identity();
    let mut a_list = Vec::with_capacity(n);
    for (i, mi) in m_list.iter().enumerate() {
        acc = acc.compose(&Se3::from_matrix(mi));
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
