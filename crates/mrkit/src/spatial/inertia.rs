//! Spatial inertias of rigid bodies (book section 8.2.2).
//!
//! A rigid body of mass m whose centre of mass sits at `c` in a frame {b}, with rotational
//! inertia `I_c` about its centre of mass (axes parallel to {b}'s), has the 6×6 spatial inertia
//! (twists (ω, v), wrenches (m, f), as in the book)
//!
//! ```text
//!        [ I_c + m [c]ᵀ[c]   m [c] ]
//! G_b =  [                          ]          (eq. 8.32 with the parallel-axis theorem, eq. 8.26)
//!        [ m [c]ᵀ            m I₃  ]
//! ```
//!
//! and in another frame {a}, `G_a = [Ad_{T_ba}]ᵀ G_b [Ad_{T_ba}]` (eq. 8.42). A 6×6 matrix is a
//! physically possible spatial inertia when it has this structure, m > 0, and the rotational
//! inertia about the centre of mass is positive semidefinite with principal moments satisfying
//! the triangle inequality `I₁ + I₂ ≥ I₃` (equivalently, the second moment of the mass
//! distribution `Σ = ½ tr(I_c) I₃ − I_c` is positive semidefinite). Idealised bodies of the
//! exercises (point masses, thin rods, rings' limits) sit on the boundary: their `I_c` is only
//! semidefinite and they are accepted; a spatial inertia that is exactly zero (a massless link)
//! is accepted too.

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::{se3, so3};

/// Relative tolerance for the structure checks (symmetry, the m·I₃ block, the skew coupling
/// blocks) and for the semidefiniteness of `I_c` and `Σ`. Inertias assembled in floating point
/// (parallel-axis shifts, changes of frame) carry relative rounding of a few 1e-16 per
/// operation; 1e-9 leaves ample room while still rejecting any physically different matrix.
pub const INERTIA_TOL: f64 = 1e-9;

/// The spatial inertia of a body of mass `m` with centre of mass at `com` (in the frame) and
/// rotational inertia `i_com` about the centre of mass (axes of the frame).
pub fn spatial_inertia(m: f64, com: &Vector3<f64>, i_com: &Matrix3<f64>) -> Result<Matrix6<f64>> {
    if !m.is_finite() || com.iter().any(|x| !x.is_finite()) || i_com.iter().any(|x| !x.is_finite())
    {
        return Err(MrError::non_finite("inertia"));
    }
    if m <= 0.0 {
        return Err(MrError::invalid(
            "mass",
            format!("a rigid body needs a positive mass, got {m}"),
        ));
    }
    check_rotational(i_com, "inertia")?;
    Ok(assemble(m, com, i_com))
}

/// Assemble `G` from (m, c, I_c) without checks.
fn assemble(m: f64, c: &Vector3<f64>, i_com: &Matrix3<f64>) -> Matrix6<f64> {
    let cx = so3::hat(c);
    let mut g = Matrix6::zeros();
    let top = i_com + cx.transpose() * cx * m;
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(&top);
    g.fixed_view_mut::<3, 3>(0, 3).copy_from(&(cx * m));
    g.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(cx.transpose() * m));
    g.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    g
}

/// Mass, centre of mass (in the frame of `G`) and rotational inertia about the centre of mass of
/// a spatial inertia with rigid-body structure (not validated: see [`validate`]).
pub fn decompose(g: &Matrix6<f64>) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let m = (g[(3, 3)] + g[(4, 4)] + g[(5, 5)]) / 3.0;
    if m == 0.0 {
        return (
            0.0,
            Vector3::zeros(),
            g.fixed_view::<3, 3>(0, 0).into_owned(),
        );
    }
    let ur = g.fixed_view::<3, 3>(0, 3).into_owned();
    let c = so3::vee(&ur) / m;
    let cx = so3::hat(&c);
    let top = g.fixed_view::<3, 3>(0, 0).into_owned();
    let i_com = top - cx.transpose() * cx * m;
    (m, c, 0.5 * (i_com + i_com.transpose()))
}

/// `G_a = [Ad_{T_ba}]ᵀ G_b [Ad_{T_ba}]` (eq. 8.42): the inertia `G_b` expressed in {b} seen from
/// frame {a}, where `t_ba` is {a} relative to {b}.
pub fn change_frame(g_b: &Matrix6<f64>, t_ba: &Matrix4<f64>) -> Matrix6<f64> {
    let ad = se3::adjoint(t_ba);
    let g = ad.transpose() * g_b * ad;
    0.5 * (g + g.transpose())
}

/// Combine rigidly attached bodies. Each entry is (G_i expressed in its own frame {i}, T_{a,i}),
/// the pose of {i} in a common frame {a}. Returns the total spatial inertia expressed in a frame
/// at the common centre of mass with axes parallel to {a}'s (exercise 8.10), and the position of
/// that centre of mass in {a}.
pub fn combine(parts: &[(Matrix6<f64>, Matrix4<f64>)]) -> Result<(Matrix6<f64>, Vector3<f64>)> {
    if parts.is_empty() {
        return Err(MrError::invalid(
            "bodies",
            "need at least one body to combine",
        ));
    }
    let mut g_a = Matrix6::zeros();
    for (k, (g, t_ai)) in parts.iter().enumerate() {
        validate(g).map_err(|e| rename(e, &format!("bodies[{k}]")))?;
        g_a += change_frame(g, &se3::inverse(t_ai));
    }
    let (m, c, i_com) = decompose(&g_a);
    if m <= 0.0 {
        return Err(MrError::invalid("bodies", "the combined body has no mass"));
    }
    Ok((assemble(m, &Vector3::zeros(), &i_com), c))
}

fn rename(e: MrError, arg: &str) -> MrError {
    match e {
        MrError::Invalid { msg, .. } => MrError::invalid(arg, msg),
        MrError::NonFinite { .. } => MrError::non_finite(arg),
        other => other,
    }
}

/// Check a rotational inertia about the centre of mass: symmetric, positive semidefinite,
/// principal moments obeying the triangle inequality.
pub fn check_rotational(i: &Matrix3<f64>, arg: &str) -> Result<()> {
    if i.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    let scale = i.abs().max().max(f64::MIN_POSITIVE);
    let tol = INERTIA_TOL * scale;
    if (i - i.transpose()).abs().max() > tol {
        return Err(MrError::invalid(
            arg,
            "a rotational inertia must be symmetric",
        ));
    }
    let sym = 0.5 * (i + i.transpose());
    let ev = sym.symmetric_eigenvalues();
    let (lo, hi) = (ev.min(), ev.max());
    if lo < -tol {
        return Err(MrError::invalid(
            arg,
            format!(
                "the rotational inertia about the centre of mass must be positive semidefinite, \
                 got principal moments {:.6}, {:.6}, {:.6}",
                ev[0], ev[1], ev[2]
            ),
        ));
    }
    let sum = ev.sum();
    if 2.0 * hi > sum + tol {
        return Err(MrError::invalid(
            arg,
            format!(
                "principal moments {:.6}, {:.6}, {:.6} violate the triangle inequality \
                 I1 + I2 >= I3 (no mass distribution has them)",
                ev[0], ev[1], ev[2]
            ),
        ));
    }
    Ok(())
}

/// Validate a 6×6 spatial inertia: finite, symmetric, rigid-body structure (m·I₃ lower-right
/// block, coupling blocks m[c] and m[c]ᵀ), m > 0 (or G = 0 exactly for a massless link), and a
/// rotational inertia about the centre of mass that is positive semidefinite with principal
/// moments obeying the triangle inequality. The error names the violated property. This is the
/// strict check (`OpenChain(..., strict=True)`, `mrkit.inertia.validate`); models are built with
/// [`check_computable`], which only refuses what cannot be computed with.
pub fn validate(g: &Matrix6<f64>) -> Result<()> {
    validate_named(g, "G")
}

/// [`validate`] with the argument name used in the error message (e.g. "Glist[2]").
pub fn validate_named(g: &Matrix6<f64>, arg: &str) -> Result<()> {
    match check_computable(g, arg)? {
        Some(reason) => Err(MrError::invalid(arg, reason)),
        None => Ok(()),
    }
}

/// Length of the absolute part of the tolerance on rotational inertias (m): moments about the
/// centre of mass are compared with `INERTIA_TOL · (|A| + m·L²)`, where `|A|` is the largest entry
/// of the upper-left block (about the frame's origin). A near-zero tensor (a point-like link
/// whose moments are round-off such as −5e-20 kg·m²) is then judged against its mass, not
/// against its own vanishing size.
pub const INERTIA_LENGTH: f64 = 1.0;

/// The checks every model runs on a spatial inertia. Refused (an error naming `arg`), because
/// nothing can be computed with it: non-finite entries, an asymmetric matrix, a negative mass
/// (a negative diagonal entry of the lower-right block). Returned as `Some(reason)`, because the
/// dynamics is well defined for any symmetric 6×6 matrix but no rigid body has it: a
/// lower-right block that is not m·I₃, coupling blocks that are not m[c], a rotational inertia
/// about the centre of mass that is not positive semidefinite or breaks the triangle inequality
/// `I₁ + I₂ ≥ I₃`. A zero matrix, and a massless body with a valid rotational inertia (URDF
/// allows it), are physically possible.
pub fn check_computable(g: &Matrix6<f64>, arg: &str) -> Result<Option<String>> {
    if g.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    if g.iter().all(|&x| x == 0.0) {
        return Ok(None);
    }
    let scale = g.abs().max();
    let tol = INERTIA_TOL * scale;
    if (g - g.transpose()).abs().max() > tol {
        return Err(MrError::invalid(arg, "a spatial inertia must be symmetric"));
    }
    let m_min = g[(3, 3)].min(g[(4, 4)]).min(g[(5, 5)]);
    if m_min < -tol {
        return Err(MrError::invalid(
            arg,
            format!(
                "a spatial inertia needs a positive mass G[3,3] = G[4,4] = G[5,5] (or zero for \
                 a massless link), got {m_min}"
            ),
        ));
    }
    let m = g[(3, 3)];
    let lr = g.fixed_view::<3, 3>(3, 3);
    if (lr - Matrix3::identity() * m).abs().max() > tol {
        return Ok(Some(
            "the lower-right 3x3 block of a spatial inertia must be m*I (one mass for all \
             three directions)"
                .into(),
        ));
    }
    let ur = g.fixed_view::<3, 3>(0, 3).into_owned();
    if (ur + ur.transpose()).abs().max() > 2.0 * tol {
        return Ok(Some(
            "the upper-right 3x3 block of a spatial inertia must be skew-symmetric (m[c] for \
             the centre of mass c)"
                .into(),
        ));
    }
    if m <= tol && ur.abs().max() > tol {
        return Ok(Some(
            "a massless body has no coupling blocks (upper-right 3x3 block must be 0)".into(),
        ));
    }
    let (_, _, i_com) = decompose(g);
    // Shifting the inertia to the centre of mass subtracts m|c|²-sized terms: compare with the
    // size of the original block and the mass, not with the (possibly much smaller) result.
    let top_scale = g.fixed_view::<3, 3>(0, 0).abs().max();
    let tol_i = INERTIA_TOL * (top_scale + m.max(0.0) * INERTIA_LENGTH * INERTIA_LENGTH);
    let mut ev = i_com.symmetric_eigenvalues();
    ev.as_mut_slice().sort_by(f64::total_cmp);
    if ev.min() < -tol_i {
        return Ok(Some(format!(
            "not positive definite: the rotational inertia about the centre of mass has \
             principal moments {:.6e}, {:.6e}, {:.6e}",
            ev[0], ev[1], ev[2]
        )));
    }
    if 2.0 * ev.max() > ev.sum() + tol_i {
        return Ok(Some(format!(
            "principal moments about the centre of mass {:.6e}, {:.6e}, {:.6e} violate the \
             triangle inequality I1 + I2 >= I3 (no mass distribution has them)",
            ev[0], ev[1], ev[2]
        )));
    }
    Ok(None)
}

/// Principal moments (ascending) and principal axes (columns, right-handed) of a rotational
/// inertia.
pub fn principal_axes(i: &Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let eig = nalgebra::SymmetricEigen::new(0.5 * (i + i.transpose()));
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&a, &b| eig.eigenvalues[a].total_cmp(&eig.eigenvalues[b]));
    let vals = Vector3::new(
        eig.eigenvalues[idx[0]],
        eig.eigenvalues[idx[1]],
        eig.eigenvalues[idx[2]],
    );
    let mut axes = Matrix3::zeros();
    for (k, &j) in idx.iter().enumerate() {
        axes.set_column(k, &eig.eigenvectors.column(j));
    }
    if axes.determinant() < 0.0 {
        let c = -axes.column(2);
        axes.set_column(2, &c);
    }
    (vals, axes)
}

/// Unit vector along `axis`, or an error naming it.
fn unit(axis: &Vector3<f64>) -> Result<Vector3<f64>> {
    let n = axis.norm();
    if !n.is_finite() || n == 0.0 {
        return Err(MrError::invalid("axis", "expected a nonzero finite axis"));
    }
    Ok(axis / n)
}

fn check_positive(name: &str, x: f64) -> Result<()> {
    if !x.is_finite() {
        return Err(MrError::non_finite(name));
    }
    if x <= 0.0 {
        return Err(MrError::invalid(
            name,
            format!("expected a positive value, got {x}"),
        ));
    }
    Ok(())
}

fn check_nonneg(name: &str, x: f64) -> Result<()> {
    if !x.is_finite() {
        return Err(MrError::non_finite(name));
    }
    if x < 0.0 {
        return Err(MrError::invalid(
            name,
            format!("expected a nonnegative value, got {x}"),
        ));
    }
    Ok(())
}

/// An axisymmetric inertia: `a` about the symmetry axis u, `b` about any perpendicular axis:
/// `I = a u uᵀ + b (I₃ − u uᵀ)`.
fn axisymmetric(a: f64, b: f64, axis: &Vector3<f64>) -> Result<Matrix3<f64>> {
    let u = unit(axis)?;
    let uu = u * u.transpose();
    Ok(uu * a + (Matrix3::identity() - uu) * b)
}

/// Rotational inertia of a point mass about itself: zero.
pub fn point_mass(m: f64) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    Ok(Matrix3::zeros())
}

/// Thin rod of length `l` along `axis`, about its centre: m l²/12 about perpendicular axes, 0
/// about its own axis.
pub fn rod(m: f64, l: f64, axis: &Vector3<f64>) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("length", l)?;
    axisymmetric(0.0, m * l * l / 12.0, axis)
}

/// Thin ring (hoop) of radius `r` with normal `axis`: m r² about the normal, m r²/2 about any
/// diameter (exercise 8.6).
pub fn ring(m: f64, r: f64, axis: &Vector3<f64>) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("radius", r)?;
    axisymmetric(m * r * r, m * r * r / 2.0, axis)
}

/// Thin uniform disc of radius `r` with normal `axis`: m r²/2 about the normal, m r²/4 about a
/// diameter.
pub fn disc(m: f64, r: f64, axis: &Vector3<f64>) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("radius", r)?;
    axisymmetric(m * r * r / 2.0, m * r * r / 4.0, axis)
}

/// Solid cylinder of radius `r` and height `h` along `axis`: m r²/2 about the axis,
/// m (3r² + h²)/12 about perpendicular axes through the centre (book Figure 8.5).
pub fn cylinder(m: f64, r: f64, h: f64, axis: &Vector3<f64>) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("radius", r)?;
    check_nonneg("height", h)?;
    axisymmetric(m * r * r / 2.0, m * (3.0 * r * r + h * h) / 12.0, axis)
}

/// Solid box with side lengths (a, b, c) along x, y, z: diag(b²+c², a²+c², a²+b²)·m/12.
pub fn cuboid(m: f64, a: f64, b: f64, c: f64) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("a", a)?;
    check_nonneg("b", b)?;
    check_nonneg("c", c)?;
    Ok(
        Matrix3::from_diagonal(&Vector3::new(b * b + c * c, a * a + c * c, a * a + b * b))
            * (m / 12.0),
    )
}

/// Solid sphere of radius r: (2/5) m r² I₃.
pub fn solid_sphere(m: f64, r: f64) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("radius", r)?;
    Ok(Matrix3::identity() * (0.4 * m * r * r))
}

/// Thin spherical shell of radius r: (2/3) m r² I₃.
pub fn hollow_sphere(m: f64, r: f64) -> Result<Matrix3<f64>> {
    check_positive("mass", m)?;
    check_nonneg("radius", r)?;
    Ok(Matrix3::identity() * (2.0 / 3.0 * m * r * r))
}

/// Relative asymmetry of the top-left 3×3 block that [`RigidInertia::from_matrix`] treats as
/// rounding (a rotated inertia `R I Rᵀ` is symmetric to a few 1e-16 only).
pub const SYMMETRY_TOL: f64 = 1e-12;

/// A rigid-body spatial inertia (or a sum of them, as a composite inertia) stored as its ten
/// independent numbers: mass m, first moment of mass `h = m c` (c the centre of mass), and the
/// rotational inertia `I_o` about the frame's origin (`I_o = I_c + m [c]ᵀ[c]`, symmetric). The
/// 6×6 matrix it stands for is
///
/// ```text
/// G = [ I_o     [h] ]
///     [ [h]ᵀ   m I₃ ]
/// ```
///
/// (twists (ω, v), wrenches (m, f)). Changing its frame and applying it to a twist need a few
/// 3×3 and 3-vector products instead of 6×6 ones (Featherstone, *Rigid Body Dynamics
/// Algorithms*, section 2.13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia {
    pub m: f64,
    pub h: Vector3<f64>,
    pub i: Matrix3<f64>,
}

impl Default for RigidInertia {
    fn default() -> Self {
        Self::zero()
    }
}

impl RigidInertia {
    /// The inertia of nothing (massless).
    #[inline]
    pub fn zero() -> Self {
        RigidInertia {
            m: 0.0,
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }

    /// The ten numbers of `g` when it has exactly the rigid-body structure: lower-right block
    /// `m I₃`, coupling blocks `[h]` and `[h]ᵀ`, and a top-left block symmetric to within
    /// [`SYMMETRY_TOL`] of its diagonal (its symmetric part is kept), as [`spatial_inertia`]
    /// assembles it and a URDF inertial gives it. `None` otherwise (for instance after a change
    /// of frame in floating point, or within the 1e-9 that [`validate`] tolerates), so that
    /// callers can fall back to general 6×6 arithmetic on exactly the matrix they were given.
    /// The test is a few dozen comparisons.
    #[inline]
    pub fn from_matrix(g: &Matrix6<f64>) -> Option<Self> {
        let m = g[(3, 3)];
        let h = Vector3::new(g[(2, 4)], g[(0, 5)], g[(1, 3)]);
        // Every entry the ten numbers do not carry, against its value in the structure.
        // Branch-free (the compiler vectorises it); a NaN fails `==`.
        let pairs = [
            (g[(4, 4)], m),
            (g[(5, 5)], m),
            (g[(3, 4)], 0.0),
            (g[(3, 5)], 0.0),
            (g[(4, 3)], 0.0),
            (g[(4, 5)], 0.0),
            (g[(5, 3)], 0.0),
            (g[(5, 4)], 0.0),
            (g[(0, 3)], 0.0),
            (g[(1, 4)], 0.0),
            (g[(2, 5)], 0.0),
            (g[(3, 0)], 0.0),
            (g[(4, 1)], 0.0),
            (g[(5, 2)], 0.0),
            (g[(1, 5)], -h.x),
            (g[(4, 2)], h.x),
            (g[(5, 1)], -h.x),
            (g[(2, 3)], -h.y),
            (g[(5, 0)], h.y),
            (g[(3, 2)], -h.y),
            (g[(0, 4)], -h.z),
            (g[(3, 1)], h.z),
            (g[(4, 0)], -h.z),
            (m, m),
            (h.x, h.x),
            (h.y, h.y),
            (h.z, h.z),
        ];
        // The rotational block only to rounding: R I Rᵀ in floating point is symmetric to a few
        // ulps, not exactly. Its symmetric part is used.
        let a = g.fixed_view::<3, 3>(0, 0);
        let tol = SYMMETRY_TOL * (a[(0, 0)].abs() + a[(1, 1)].abs() + a[(2, 2)].abs());
        let asym = [
            a[(0, 1)] - a[(1, 0)],
            a[(0, 2)] - a[(2, 0)],
            a[(1, 2)] - a[(2, 1)],
        ];
        let ok = pairs.iter().fold(true, |ok, (x, y)| ok & (x == y))
            & asym
                .iter()
                .fold(tol.is_finite(), |ok, d| ok & (d.abs() <= tol));
        if !ok {
            return None;
        }
        let (i01, i02, i12) = (
            0.5 * (a[(0, 1)] + a[(1, 0)]),
            0.5 * (a[(0, 2)] + a[(2, 0)]),
            0.5 * (a[(1, 2)] + a[(2, 1)]),
        );
        Some(RigidInertia {
            m,
            h,
            i: Matrix3::new(
                a[(0, 0)],
                i01,
                i02,
                i01,
                a[(1, 1)],
                i12,
                i02,
                i12,
                a[(2, 2)],
            ),
        })
    }

    /// The 6×6 matrix.
    #[inline]
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let hx = so3::hat(&self.h);
        let mut g = Matrix6::zeros();
        g.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.i);
        g.fixed_view_mut::<3, 3>(0, 3).copy_from(&hx);
        g.fixed_view_mut::<3, 3>(3, 0).copy_from(&hx.transpose());
        g.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.m));
        g
    }

    /// The wrench `G V = (I_o ω + h × v, m v − h × ω)` for the twist V = (ω, v).
    #[inline]
    pub fn mul(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let w = Vector3::new(v[0], v[1], v[2]);
        let l = Vector3::new(v[3], v[4], v[5]);
        let top = self.i * w + self.h.cross(&l);
        let bot = l * self.m - self.h.cross(&w);
        Vector6::new(top.x, top.y, top.z, bot.x, bot.y, bot.z)
    }

    /// The same inertia expressed in frame {a}, given in {b} with `T_ab = (r, p)` the pose of
    /// {b} in {a}: `[Ad_{T_ba}]ᵀ G [Ad_{T_ba}]` (eq. 8.42), here
    /// `h' = R h + m p` and, with `h_R = R h`, the parallel-axis shift of the rotated inertia
    /// from {b}'s origin p to {a}'s:
    /// `I' = R I_o Rᵀ − [h_R][p] − [p][h_R] − m [p]²`
    /// `   = R I_o Rᵀ − (p h_Rᵀ + h_R pᵀ) + 2 (h_R·p) I₃ + m (|p|² I₃ − p pᵀ)`.
    #[inline]
    pub fn transform(&self, r: &Matrix3<f64>, p: &Vector3<f64>) -> Self {
        let m = self.m;
        let hr = r * self.h;
        // `p h_Rᵀ + h_R pᵀ + m p pᵀ = p uᵀ + u pᵀ` and `2 h_R·p + m |p|² = 2 u·p` with
        // u = h_R + m p / 2.
        let u = hr + p * (0.5 * m);
        let d = 2.0 * u.dot(p);
        // R I Rᵀ as (R I) Rᵀ, upper triangle only (it is symmetric).
        let ri = r * self.i;
        let s = |a: usize, b: usize| -> f64 {
            ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)]
                - p[a] * u[b]
                - u[a] * p[b]
        };
        let (i00, i11, i22) = (s(0, 0) + d, s(1, 1) + d, s(2, 2) + d);
        let (i01, i02, i12) = (s(0, 1), s(0, 2), s(1, 2));
        RigidInertia {
            m,
            h: hr + p * m,
            i: Matrix3::new(i00, i01, i02, i01, i11, i12, i02, i12, i22),
        }
    }
}

impl std::ops::AddAssign for RigidInertia {
    #[inline]
    fn add_assign(&mut self, o: Self) {
        self.m += o.m;
        self.h += o.h;
        self.i += o.i;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ring_exercise_8_6() {
        let i = ring(10.0, 3.0, &Vector3::x()).unwrap();
        let g = spatial_inertia(10.0, &Vector3::zeros(), &i).unwrap();
        let want =
            Matrix6::from_diagonal(&nalgebra::Vector6::new(90.0, 45.0, 45.0, 10.0, 10.0, 10.0));
        assert!((g - want).abs().max() < 1e-12);
    }

    #[test]
    fn triangle_inequality_is_enforced() {
        let bad = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
        assert!(check_rotational(&bad, "I").is_err());
        let g = assemble(1.0, &Vector3::new(0.1, 0.2, 0.3), &bad);
        assert!(validate(&g).is_err());
        let rodi = rod(2.0, 1.0, &Vector3::z()).unwrap();
        assert!(validate(&assemble(2.0, &Vector3::x(), &rodi)).is_ok());
    }

    #[test]
    fn change_frame_moves_the_centre_of_mass() {
        let g = spatial_inertia(2.0, &Vector3::zeros(), &solid_sphere(2.0, 0.5).unwrap()).unwrap();
        // {a} sits at (1, 0, 0) in {b}: the centre of mass is at (-1, 0, 0) in {a}.
        let t_ba = se3::from_rp(&Matrix3::identity(), &Vector3::new(1.0, 0.0, 0.0));
        let (m, c, _) = decompose(&change_frame(&g, &t_ba));
        assert!((m - 2.0).abs() < 1e-14);
        assert!((c - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-14);
    }
}
