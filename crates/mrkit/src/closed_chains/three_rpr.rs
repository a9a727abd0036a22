//! The planar 3×RPR parallel mechanism (book section 7.1.1, Gosselin's formulation).
//!
//! Leg i joins the base pivot `a_i` to the platform pivot `b_i` (platform frame) with a
//! prismatic joint of length `l_i`. For the pose q = (φ, x, y), p = (x, y), the leg vector is
//! `d_i = p + R(φ) b_i − a_i` and `l_i = ‖d_i‖` (closed-form inverse kinematics).
//!
//! **Forward kinematics, every assembly mode.** With `c_i(φ) = R(φ) b_i − a_i` the three circle
//! equations `‖p + c_i‖² = L_i²` minus the first are linear in p:
//! `M(φ) p = r(φ)`, rows `2(c_i − c_1)ᵀ`, `r_i = ‖c_1‖² − ‖c_i‖² + L_i² − L_1²` (i = 2, 3).
//! Eliminating p by Cramer's rule leaves one equation in φ,
//!
//! ```text
//!   f(φ) = ‖adj(M) r + det(M) c_1‖² − L_1² det(M)² = 0 .
//! ```
//!
//! det M and r are trigonometric polynomials of degree 1 in φ (R(φ)u × R(φ)w = u × w), so f
//! has degree at most 4; its degree-4 Fourier coefficients vanish identically (each rotating
//! vector's e^{2iφ} part is isotropic, (1, ±i)·z, whose square is zero), so f is a
//! trigonometric polynomial of degree 3: at most 6 real roots on [−π, π), Gosselin's sextic.
//! The seven coefficients come exactly (to rounding) from a 16-point DFT of f; substituting
//! t = tan((φ − φ₀)/2) gives the degree-6 real polynomial
//! `Q(t) = Σ_k c_k e^{ikφ₀} (1 + it)^{3+k} (1 − it)^{3−k}`, whose roots are the eigenvalues of
//! its companion matrix. φ₀ is chosen so that φ₀ + π is the sample where |f| is largest, so
//! no root sits at t = ∞ and the leading coefficient is not small. Each (near-)real root gives
//! φ, then p from M p = r, and the pose is polished by Newton's method on the three loop
//! closures; poses that do not close to 1e-10 are dropped and duplicates merged.

use nalgebra::{Complex, DMatrix, Matrix2, Matrix3, Vector2, Vector3};

use super::singularity::{Singularity, classify};
use super::{COINCIDENT, check_finite, check_finite_matrix, check_length, wrap_angle};
use crate::error::{MrError, Result};

/// A 3×RPR platform: base pivots (fixed frame) and platform pivots (platform frame).
#[derive(Debug, Clone, PartialEq)]
pub struct ThreeRpr {
    pub base: [Vector2<f64>; 3],
    pub platform: [Vector2<f64>; 3],
    scale: f64,
}

/// Accept a polished pose when every leg closes to this (relative to the mechanism's size).
const ACCEPT_TOL: f64 = 1e-10;

fn rot(phi: f64) -> Matrix2<f64> {
    let (s, c) = phi.sin_cos();
    Matrix2::new(c, -s, s, c)
}

fn cross2(a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    a.x * b.y - a.y * b.x
}

impl ThreeRpr {
    /// Finite points, no two base pivots and no two platform pivots coinciding.
    pub fn new(base: [Vector2<f64>; 3], platform: [Vector2<f64>; 3]) -> Result<Self> {
        for p in &base {
            check_finite(p.as_slice(), "base_points")?;
        }
        for p in &platform {
            check_finite(p.as_slice(), "platform_points")?;
        }
        // Coincidence is relative to the mechanism's own size; tolerances elsewhere to max(1, size).
        let size = base
            .iter()
            .chain(platform.iter())
            .map(|p| p.norm())
            .fold(0.0, f64::max);
        let scale = size.max(1.0);
        for (pts, arg) in [(&base, "base_points"), (&platform, "platform_points")] {
            for i in 0..3 {
                for j in i + 1..3 {
                    if (pts[i] - pts[j]).norm() <= COINCIDENT * size {
                        return Err(MrError::invalid(
                            arg,
                            format!("points {i} and {j} coincide"),
                        ));
                    }
                }
            }
        }
        Ok(ThreeRpr {
            base,
            platform,
            scale,
        })
    }

    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Leg vectors `d_i = p + R(φ) b_i − a_i` for the pose (φ, x, y).
    pub fn leg_vectors(&self, pose: &Vector3<f64>) -> [Vector2<f64>; 3] {
        let r = rot(pose[0]);
        let p = Vector2::new(pose[1], pose[2]);
        std::array::from_fn(|i| p + r * self.platform[i] - self.base[i])
    }

    /// Inverse kinematics: the leg lengths `l_i = ‖p + R(φ) b_i − a_i‖`.
    pub fn ik(&self, pose: &Vector3<f64>) -> Vector3<f64> {
        let d = self.leg_vectors(pose);
        Vector3::new(d[0].norm(), d[1].norm(), d[2].norm())
    }

    /// `J⁻¹` with `l̇ = J⁻¹ (φ̇, ẋ, ẏ)`: row i = `[(R b_i) × u_i, u_iᵀ]`, u_i = d_i / l_i (a leg
    /// of zero length gives a zero row). Its transpose maps leg forces to the platform wrench
    /// (m_z about the platform origin, f_x, f_y) in fixed-frame axes.
    pub fn inverse_jacobian(&self, pose: &Vector3<f64>) -> Matrix3<f64> {
        let r = rot(pose[0]);
        let d = self.leg_vectors(pose);
        let mut j = Matrix3::zeros();
        for i in 0..3 {
            let n = d[i].norm();
            if n > 0.0 {
                let u = d[i] / n;
                j[(i, 0)] = cross2(&(r * self.platform[i]), &u);
                j[(i, 1)] = u.x;
                j[(i, 2)] = u.y;
            }
        }
        j
    }

    /// The forward Jacobian `(φ̇, ẋ, ẏ) = J l̇`, or an error at an actuator singularity (the
    /// three leg lines concurrent or parallel).
    pub fn jacobian(&self, pose: &Vector3<f64>) -> Result<Matrix3<f64>> {
        let ji = self.inverse_jacobian(pose);
        check_finite_matrix(ji.as_slice(), "pose")?;
        let sv = ji.singular_values();
        if !(sv.min() > super::RANK_TOL * sv.max()) {
            return Err(MrError::invalid(
                "pose",
                "actuator singularity: the three leg lines are concurrent or parallel",
            ));
        }
        ji.lu()
            .try_inverse()
            .ok_or_else(|| MrError::invalid("pose", "actuator singularity"))
    }

    fn check_lengths(&self, lengths: &Vector3<f64>) -> Result<()> {
        check_finite(lengths.as_slice(), "lengths")?;
        for &l in lengths.iter() {
            check_length(l, "lengths")?;
        }
        Ok(())
    }

    /// The linear system `M(φ) p = r(φ)` and `c_1(φ)` of the elimination.
    fn elimination(
        &self,
        phi: f64,
        l: &Vector3<f64>,
    ) -> (Matrix2<f64>, Vector2<f64>, Vector2<f64>) {
        let r = rot(phi);
        let c: [Vector2<f64>; 3] = std::array::from_fn(|i| r * self.platform[i] - self.base[i]);
        let m = Matrix2::from_rows(&[
            ((c[1] - c[0]) * 2.0).transpose(),
            ((c[2] - c[0]) * 2.0).transpose(),
        ]);
        let rhs = Vector2::new(
            c[0].norm_squared() - c[1].norm_squared() + l[1] * l[1] - l[0] * l[0],
            c[0].norm_squared() - c[2].norm_squared() + l[2] * l[2] - l[0] * l[0],
        );
        (m, rhs, c[0])
    }

    /// The eliminant `f(φ) = ‖adj(M) r + det(M) c_1‖² − L_1² det(M)²`: zero exactly at the
    /// platform angles of the assembly modes (and where M and adj(M) r both vanish).
    pub fn eliminant(&self, phi: f64, lengths: &Vector3<f64>) -> f64 {
        let (m, r, c1) = self.elimination(phi, lengths);
        let det = m.determinant();
        let adj = Matrix2::new(m[(1, 1)], -m[(0, 1)], -m[(1, 0)], m[(0, 0)]);
        let g = adj * r + c1 * det;
        g.norm_squared() - lengths[0] * lengths[0] * det * det
    }

    /// Every real assembly mode (φ, x, y) for the leg lengths, φ in (−π, π], sorted by φ. Empty
    /// when the lengths cannot close the loop. An error when f vanishes identically (an
    /// architecture singularity with a continuum of assemblies).
    pub fn fk_all(&self, lengths: &Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
        self.check_lengths(lengths)?;
        // Solve in units of the largest dimension (the eliminant has degree 8 in lengths, so
        // unscaled it would overflow from lengths of about 1e38 on).
        let s = self
            .base
            .iter()
            .chain(self.platform.iter())
            .map(|p| p.norm())
            .fold(lengths.max(), f64::max);
        if s != 1.0 {
            let unit = ThreeRpr {
                base: self.base.map(|p| p / s),
                platform: self.platform.map(|p| p / s),
                scale: 1.0,
            };
            let mut out = unit.fk_all_unit(&(lengths / s))?;
            for q in &mut out {
                q[1] *= s;
                q[2] *= s;
            }
            return Ok(out);
        }
        self.fk_all_unit(lengths)
    }

    fn fk_all_unit(&self, lengths: &Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
        const N: usize = 16;
        let samples: [f64; N] = std::array::from_fn(|j| {
            self.eliminant(std::f64::consts::TAU * j as f64 / N as f64, lengths)
        });
        let fmax = samples.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let j_star = (0..N)
            .max_by(|&i, &j| samples[i].abs().total_cmp(&samples[j].abs()))
            .unwrap_or(0);
        let lscale = self.scale + lengths.max();
        if fmax <= 1e-13 * lscale.powi(8) {
            return Err(MrError::invalid(
                "lengths",
                "the eliminant vanishes to working precision at every platform angle: a continuum of assemblies (architecture singularity), or legs far longer than the mechanism",
            ));
        }
        // Fourier coefficients c_k, k = 0..3 (c_{-k} = conj c_k), rotated by φ₀.
        let phi0 = std::f64::consts::TAU * j_star as f64 / N as f64 - std::f64::consts::PI;
        let mut ck = [Complex::new(0.0, 0.0); 4];
        for (k, c) in ck.iter_mut().enumerate() {
            let mut s = Complex::new(0.0, 0.0);
            for (j, &fj) in samples.iter().enumerate() {
                let ang = -(k as f64) * std::f64::consts::TAU * j as f64 / N as f64;
                s += Complex::new(ang.cos(), ang.sin()) * fj;
            }
            let rotate = Complex::new(((k as f64) * phi0).cos(), ((k as f64) * phi0).sin());
            *c = s / N as f64 * rotate;
        }
        // Q(t) = Σ_{k=-3..3} c_k (1 + it)^{3+k} (1 − it)^{3−k}, coefficients low to high.
        let mut q = [0.0f64; 7];
        for k in -3i32..=3 {
            let c = if k >= 0 {
                ck[k as usize]
            } else {
                ck[(-k) as usize].conj()
            };
            let mut poly = vec![Complex::new(1.0, 0.0)];
            for _ in 0..(3 + k) {
                poly = poly_mul(&poly, &[Complex::new(1.0, 0.0), Complex::new(0.0, 1.0)]);
            }
            for _ in 0..(3 - k) {
                poly = poly_mul(&poly, &[Complex::new(1.0, 0.0), Complex::new(0.0, -1.0)]);
            }
            for (i, pc) in poly.iter().enumerate() {
                q[i] += (c * pc).re;
            }
        }
        let mut out: Vec<Vector3<f64>> = Vec::new();
        for t in real_roots(&q) {
            let phi = phi0 + 2.0 * t.atan();
            let (m, r, _) = self.elimination(phi, lengths);
            let Some(p) = m.lu().solve(&r) else { continue };
            let Some(pose) = self.polish(&Vector3::new(phi, p.x, p.y), lengths) else {
                continue;
            };
            let dup = out.iter().any(|o| {
                wrap_angle(o[0] - pose[0]).abs()
                    + ((o[1] - pose[1]).hypot(o[2] - pose[2])) / self.scale
                    < 1e-8
            });
            if !dup {
                out.push(pose);
            }
        }
        out.sort_by(|a, b| a[0].total_cmp(&b[0]));
        Ok(out)
    }

    /// Singularity classification (book section 7.4) at the pose with the legs at their IK
    /// lengths, from the closure `‖d_i‖² − l_i² = 0` with actuated l and passive (φ, x, y):
    /// `H_a = −2 diag(l)`, rows of `H_p` = `2[(R b_i) × d_i, d_iᵀ]`, end effector (φ, x, y).
    /// Actuator singular when the leg lines are concurrent or parallel; a leg of zero length is
    /// a configuration-space (and end-effector) singularity.
    pub fn singularity(&self, pose: &Vector3<f64>, tol: f64) -> Result<Singularity> {
        check_finite(pose.as_slice(), "pose")?;
        let d = self.leg_vectors(pose);
        let r = rot(pose[0]);
        let h_a = DMatrix::from_fn(3, 3, |i, j| if i == j { -2.0 * d[i].norm() } else { 0.0 });
        let h_p = DMatrix::from_fn(3, 3, |i, j| match j {
            0 => 2.0 * cross2(&(r * self.platform[i]), &d[i]),
            _ => 2.0 * d[i][j - 1],
        });
        let e = DMatrix::from_fn(3, 6, |i, j| if j == i + 3 { 1.0 } else { 0.0 });
        classify(&h_a, &h_p, &e, tol, "pose")
    }

    /// Newton's method on the loop closures `‖d_i‖² − L_i² = 0` from `pose`; the polished pose
    /// (φ wrapped to (−π, π]) when every leg closes to [`ACCEPT_TOL`], else `None`.
    pub fn polish(&self, pose: &Vector3<f64>, lengths: &Vector3<f64>) -> Option<Vector3<f64>> {
        let mut x = *pose;
        let tol = ACCEPT_TOL * self.scale;
        for _ in 0..50 {
            let d = self.leg_vectors(&x);
            let res = Vector3::from_fn(|i, _| d[i].norm_squared() - lengths[i] * lengths[i]);
            let err = (self.ik(&x) - lengths).amax();
            if err <= 1e-3 * tol {
                break;
            }
            // ∂‖d_i‖²/∂(φ, x, y) = 2 [ (R b_i) × d_i, d_iᵀ ].
            let r = rot(x[0]);
            let mut j = Matrix3::zeros();
            for i in 0..3 {
                j[(i, 0)] = 2.0 * cross2(&(r * self.platform[i]), &d[i]);
                j[(i, 1)] = 2.0 * d[i].x;
                j[(i, 2)] = 2.0 * d[i].y;
            }
            let Some(step) = j.lu().solve(&(-res)) else {
                break;
            };
            if !step.iter().all(|v| v.is_finite()) {
                break;
            }
            x += step;
        }
        if !x.iter().all(|v| v.is_finite()) || (self.ik(&x) - lengths).amax() > tol {
            return None;
        }
        x[0] = wrap_angle(x[0]);
        Some(x)
    }
}

fn poly_mul(a: &[Complex<f64>], b: &[Complex<f64>]) -> Vec<Complex<f64>> {
    let mut out = vec![Complex::new(0.0, 0.0); a.len() + b.len() - 1];
    for (i, x) in a.iter().enumerate() {
        for (j, y) in b.iter().enumerate() {
            out[i + j] += x * y;
        }
    }
    out
}

/// Real parts of the roots of the polynomial Σ q_i t^i whose imaginary parts are small enough
/// to be a perturbed real root (|Im| ≤ 1e-4 (1 + |z|), generous: the caller polishes each and
/// keeps only exact closures), from the eigenvalues of the companion matrix.
fn real_roots(q: &[f64]) -> Vec<f64> {
    let qmax = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let mut deg = q.len() - 1;
    while deg > 0 && q[deg].abs() <= 1e-14 * qmax {
        deg -= 1;
    }
    if deg == 0 {
        return Vec::new();
    }
    let mut c = DMatrix::<f64>::zeros(deg, deg);
    for i in 1..deg {
        c[(i, i - 1)] = 1.0;
    }
    for i in 0..deg {
        c[(i, deg - 1)] = -q[i] / q[deg];
    }
    c.complex_eigenvalues()
        .iter()
        .filter(|z| z.im.abs() <= 1e-4 * (1.0 + z.norm()))
        .map(|z| z.re)
        .collect()
}
