//! The Stewart-Gough platform (6×UPS or 6×SPS, book sections 7.1.2 and 7.3.2).
//!
//! Leg i joins the base anchor `a_i` (fixed frame {s}) to the platform anchor `b_i` (platform
//! frame {b}). For the platform pose `T_sb = (R, p)` the leg vector is `d_i = p + R b_i − a_i`
//! and its length `l_i = ‖d_i‖` (the closed-form inverse kinematics of section 7.1.2). With the
//! unit leg directions `u_i = d_i / l_i` and `r_i = p + R b_i`,
//!
//! ```text
//!   l̇ = J⁻¹ V_s,   row i of J⁻¹ = [ (r_i × u_i)ᵀ  u_iᵀ ]          (space twist (ω, v))
//!   F_s = J⁻ᵀ τ                                                  (leg forces τ → platform wrench)
//! ```
//!
//! so `τᵀ l̇ = F_sᵀ V_s` (virtual work). Each row is the unit line (Plücker) wrench of a leg.
//! The forward kinematics solves `l(T) = L` by Newton's method on SE(3): the correction is a
//! body twist δ with `J⁻¹_b δ = −(l(T) − L)`, applied as `T ← T exp([δ])`, with a
//! Levenberg-Marquardt fallback when the plain Newton step does not reduce the residual.

use nalgebra::{DMatrix, Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use super::singularity::{Singularity, classify};
use super::{CLOSURE_TOL, COINCIDENT, SplitMix64, check_finite, check_length, scale3};
use crate::error::{MrError, Result};
use crate::lie::{se3, so3};

/// A Stewart-Gough platform: six base anchors (in {s}) and six platform anchors (in {b}).
#[derive(Debug, Clone, PartialEq)]
pub struct StewartGough {
    pub base: [Vector3<f64>; 6],
    pub platform: [Vector3<f64>; 6],
    scale: f64,
}

/// The outcome of the Newton forward kinematics.
#[derive(Debug, Clone, PartialEq)]
pub struct ForwardResult {
    /// The pose found (the last iterate when not converged).
    pub t: Matrix4<f64>,
    pub converged: bool,
    pub iterations: usize,
    /// max_i |l_i(T) − L_i| at `t`.
    pub residual: f64,
}

/// Options of the Newton forward kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Stop when max_i |l_i(T) − L_i| ≤ tol · max(1, largest anchor radius, longest leg).
    pub tol: f64,
    pub max_iterations: usize,
}

impl Default for NewtonOptions {
    fn default() -> Self {
        NewtonOptions {
            tol: CLOSURE_TOL,
            max_iterations: 100,
        }
    }
}

/// Every distinct real solution found by the multi-start search.
#[derive(Debug, Clone, PartialEq)]
pub struct SolutionSet {
    /// Distinct poses, sorted by decreasing height of the platform origin.
    pub poses: Vec<Matrix4<f64>>,
    /// Starts tried and starts that converged.
    pub starts: usize,
    pub converged_starts: usize,
}

fn points_collinear(p: &[Vector3<f64>; 6], tol: f64) -> bool {
    // Collinear when every point lies on the line through the two farthest-apart points.
    let (mut i0, mut j0, mut best) = (0, 0, -1.0);
    for i in 0..6 {
        for j in i + 1..6 {
            let d = (p[i] - p[j]).norm();
            if d > best {
                (i0, j0, best) = (i, j, d);
            }
        }
    }
    if best <= tol {
        return true;
    }
    let e = (p[j0] - p[i0]) / best;
    p.iter().all(|q| (q - p[i0]).cross(&e).norm() <= tol)
}

impl StewartGough {
    /// Validate the anchors: finite; no two legs with the same base and the same platform anchor
    /// (identical legs make every pose singular); neither set of anchors on one line (rotations
    /// about that line would be undetermined). Shared anchors of 6-3 and 3-3 designs (two legs
    /// meeting at one base or one platform point) are accepted.
    pub fn new(base: [Vector3<f64>; 6], platform: [Vector3<f64>; 6]) -> Result<Self> {
        for p in &base {
            check_finite(p.as_slice(), "base_anchors")?;
        }
        for p in &platform {
            check_finite(p.as_slice(), "platform_anchors")?;
        }
        let scale = scale3(&base).max(scale3(&platform));
        // Coincidence and collinearity relative to each set's own size.
        let size = |p: &[Vector3<f64>; 6]| p.iter().map(|q| q.norm()).fold(0.0, f64::max);
        let (tol_b, tol_p) = (COINCIDENT * size(&base), COINCIDENT * size(&platform));
        for i in 0..6 {
            for j in i + 1..6 {
                if (base[i] - base[j]).norm() <= tol_b
                    && (platform[i] - platform[j]).norm() <= tol_p
                {
                    return Err(MrError::invalid(
                        "base_anchors",
                        format!(
                            "legs {i} and {j} have coinciding base and platform anchors (identical legs: every pose is singular)"
                        ),
                    ));
                }
            }
        }
        if points_collinear(&base, tol_b) {
            return Err(MrError::invalid(
                "base_anchors",
                "the six base anchors lie on one line (every pose is singular)",
            ));
        }
        if points_collinear(&platform, tol_p) {
            return Err(MrError::invalid(
                "platform_anchors",
                "the six platform anchors lie on one line (every pose is singular)",
            ));
        }
        Ok(StewartGough {
            base,
            platform,
            scale,
        })
    }

    /// A symmetric 6-6 platform: base anchors at radius `rb` and angles `±half_b` about
    /// 0°, 120°, 240°, platform anchors at radius `rp` and angles `60° ± half_p`, paired so that
    /// the legs cross over (the common design).
    pub fn symmetric(rb: f64, rp: f64, half_b: f64, half_p: f64) -> Result<Self> {
        check_length(rb, "base_radius")?;
        check_length(rp, "platform_radius")?;
        check_finite(&[half_b, half_p], "half_angles")?;
        let mut base = [Vector3::zeros(); 6];
        let mut plat = [Vector3::zeros(); 6];
        for k in 0..3 {
            let c = 2.0 * std::f64::consts::PI / 3.0 * k as f64;
            for (s, sign) in [(0usize, -1.0), (1, 1.0)] {
                let ab = c + sign * half_b;
                // Leg 2k+s goes to the platform pair centred 60° away on that side.
                let ap = c + sign * (std::f64::consts::PI / 3.0 - half_p);
                base[2 * k + s] = Vector3::new(rb * ab.cos(), rb * ab.sin(), 0.0);
                plat[2 * k + s] = Vector3::new(rp * ap.cos(), rp * ap.sin(), 0.0);
            }
        }
        Self::new(base, plat)
    }

    /// The size against which the tolerances are relative: max(1, largest anchor radius).
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Leg vectors `d_i = p + R b_i − a_i` (in {s}).
    pub fn leg_vectors(&self, t: &Matrix4<f64>) -> [Vector3<f64>; 6] {
        let (r, p) = se3::to_rp(t);
        std::array::from_fn(|i| p + r * self.platform[i] - self.base[i])
    }

    /// Inverse kinematics: the leg lengths `l_i = ‖p + R b_i − a_i‖`.
    pub fn ik(&self, t: &Matrix4<f64>) -> Vector6<f64> {
        let d = self.leg_vectors(t);
        Vector6::from_fn(|i, _| so3::norm3(&d[i]))
    }

    /// `J⁻¹` in the space frame: `l̇ = J⁻¹ V_s`, row i = `[(r_i × u_i)ᵀ, u_iᵀ]`. A leg of zero
    /// length has no direction: its row is zero (a configuration-space singularity).
    pub fn inverse_jacobian_space(&self, t: &Matrix4<f64>) -> Matrix6<f64> {
        let (r, p) = se3::to_rp(t);
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let ri = p + r * self.platform[i];
            let d = ri - self.base[i];
            let n = so3::norm3(&d);
            if n > 0.0 {
                let u = d / n;
                let m = ri.cross(&u);
                for k in 0..3 {
                    j[(i, k)] = m[k];
                    j[(i, k + 3)] = u[k];
                }
            }
        }
        j
    }

    /// `J⁻¹` in the body frame: `l̇ = J⁻¹_b V_b`, row i = `[(b_i × ũ_i)ᵀ, ũ_iᵀ]`, `ũ_i = Rᵀu_i`.
    pub fn inverse_jacobian_body(&self, t: &Matrix4<f64>) -> Matrix6<f64> {
        let (r, _) = se3::to_rp(t);
        let d = self.leg_vectors(t);
        let mut j = Matrix6::zeros();
        for i in 0..6 {
            let n = so3::norm3(&d[i]);
            if n > 0.0 {
                let u = r.transpose() * d[i] / n;
                let m = self.platform[i].cross(&u);
                for k in 0..3 {
                    j[(i, k)] = m[k];
                    j[(i, k + 3)] = u[k];
                }
            }
        }
        j
    }

    /// The forward Jacobian `J = (J⁻¹)⁻¹` (`V = J l̇`) in the space or body frame, or an error at
    /// an actuator singularity (the leg lines linearly dependent, book section 7.4).
    pub fn jacobian(&self, t: &Matrix4<f64>, body: bool) -> Result<Matrix6<f64>> {
        let ji = if body {
            self.inverse_jacobian_body(t)
        } else {
            self.inverse_jacobian_space(t)
        };
        invert_checked(&ji)
    }

    /// Platform wrench `F = J⁻ᵀ τ` produced by the leg forces τ (space or body frame).
    pub fn wrench(&self, t: &Matrix4<f64>, forces: &Vector6<f64>, body: bool) -> Vector6<f64> {
        let ji = if body {
            self.inverse_jacobian_body(t)
        } else {
            self.inverse_jacobian_space(t)
        };
        ji.transpose() * forces
    }

    /// Leg forces τ that produce the platform wrench F: solves `J⁻ᵀ τ = F` (τ = Jᵀ F), an error
    /// at an actuator singularity, where some wrenches cannot be resisted.
    pub fn leg_forces(
        &self,
        t: &Matrix4<f64>,
        wrench: &Vector6<f64>,
        body: bool,
    ) -> Result<Vector6<f64>> {
        let ji = if body {
            self.inverse_jacobian_body(t)
        } else {
            self.inverse_jacobian_space(t)
        };
        Ok(invert_checked(&ji)?.transpose() * wrench)
    }

    /// Singularity classification (book section 7.4) at the pose with the legs at their IK
    /// lengths, from the closure `‖d_i‖² − l_i² = 0` with actuated l and passive pose
    /// (space twist coordinates): `H_a = −2 diag(l)`, rows of `H_p` = `2[(r_i × d_i)ᵀ, d_iᵀ]`,
    /// the end effector being the platform. Actuator singular when the six leg lines are
    /// linearly dependent (as Plücker lines); a leg of zero length is a configuration-space
    /// singularity.
    pub fn singularity(&self, t: &Matrix4<f64>, tol: f64) -> Result<Singularity> {
        check_finite(t.as_slice(), "T")?;
        se3::check(t, "T")?;
        let d = self.leg_vectors(t);
        let (r, p) = se3::to_rp(t);
        let h_a = DMatrix::from_fn(6, 6, |i, j| if i == j { -2.0 * d[i].norm() } else { 0.0 });
        let h_p = DMatrix::from_fn(6, 6, |i, j| {
            let ri = p + r * self.platform[i];
            if j < 3 {
                2.0 * ri.cross(&d[i])[j]
            } else {
                2.0 * d[i][j - 3]
            }
        });
        let e = DMatrix::from_fn(6, 12, |i, j| if j == i + 6 { 1.0 } else { 0.0 });
        classify(&h_a, &h_p, &e, tol, "T")
    }

    fn check_lengths(&self, lengths: &Vector6<f64>) -> Result<()> {
        check_finite(lengths.as_slice(), "lengths")?;
        for (i, &l) in lengths.iter().enumerate() {
            if !(l > 0.0) {
                return Err(MrError::invalid(
                    "lengths",
                    format!("leg {i}: expected a positive length, got {l}"),
                ));
            }
        }
        Ok(())
    }

    /// Forward kinematics by Newton's method on SE(3) from `guess`.
    ///
    /// Each iteration solves `J⁻¹_b δ = −(l(T) − L)` for a body twist δ and sets
    /// `T ← T exp([δ])` (quadratic convergence near a regular solution). When that step does
    /// not decrease ‖l(T) − L‖ (far from a solution, or near a singularity) a
    /// Levenberg-Marquardt step `(J⁻¹ᵀJ⁻¹ + λ D) δ = −J⁻¹ᵀ r` with growing λ is taken
    /// instead. Converged when max_i |l_i − L_i| ≤ `tol · max(scale, max L)`; lengths no pose can
    /// realise end with `converged = false` and the residual reached (never an error).
    pub fn fk(
        &self,
        lengths: &Vector6<f64>,
        guess: &Matrix4<f64>,
        opts: &NewtonOptions,
    ) -> Result<ForwardResult> {
        self.check_lengths(lengths)?;
        check_finite(guess.as_slice(), "guess")?;
        se3::check(guess, "guess")?;
        // Start from the nearest rigid transform so the iterates stay on SE(3).
        Ok(self.newton(lengths, &se3::project(guess), opts))
    }

    fn newton(
        &self,
        lengths: &Vector6<f64>,
        guess: &Matrix4<f64>,
        opts: &NewtonOptions,
    ) -> ForwardResult {
        // Relative to the mechanism's size, legs included.
        let tol = opts.tol * self.scale.max(lengths.max());
        let mut t = *guess;
        let mut r = self.ik(&t) - lengths;
        let mut cost = r.norm_squared();
        let mut lambda = 1e-6;
        let mut it = 0;
        while it < opts.max_iterations {
            if r.amax() <= tol {
                break;
            }
            it += 1;
            let j = self.inverse_jacobian_body(&t);
            let mut accepted = false;
            // 1. The Newton step.
            if let Some(delta) = j.lu().solve(&(-r)) {
                if delta.iter().all(|x| x.is_finite()) {
                    let tn = t * se3::exp(&delta);
                    let rn = self.ik(&tn) - lengths;
                    if rn.norm_squared() < cost {
                        (t, r, cost) = (tn, rn, rn.norm_squared());
                        accepted = true;
                    }
                }
            }
            // 2. Levenberg-Marquardt steps with increasing damping.
            if !accepted {
                let jtj = j.transpose() * j;
                let g = j.transpose() * r;
                let dmax = jtj.diagonal().max().max(1e-300);
                for _ in 0..40 {
                    let mut a = jtj;
                    for k in 0..6 {
                        a[(k, k)] += lambda * dmax.max(jtj[(k, k)]);
                    }
                    if let Some(ch) = a.cholesky() {
                        let delta = ch.solve(&(-g));
                        let tn = t * se3::exp(&delta);
                        let rn = self.ik(&tn) - lengths;
                        if rn.norm_squared() < cost {
                            (t, r, cost) = (tn, rn, rn.norm_squared());
                            lambda = (lambda * 0.1).max(1e-12);
                            accepted = true;
                            break;
                        }
                    }
                    lambda *= 10.0;
                    if lambda > 1e16 {
                        break;
                    }
                }
            }
            if !accepted {
                break; // a local minimum of the residual that is not a solution
            }
        }
        // Products of exact exponentials drift from SE(3) by rounding only (~1e-16 per step);
        // one projection at the end removes it.
        if it > 0 {
            t = se3::project(&t);
            r = self.ik(&t) - lengths;
        }
        let residual = r.amax();
        ForwardResult {
            t,
            converged: residual <= tol,
            iterations: it,
            residual,
        }
    }

    /// Every distinct real forward-kinematics solution reached by Newton from `starts` random
    /// poses (uniform rotations, positions uniform in the ball about the base centroid of radius
    /// max L + largest platform radius), seeded by `seed`. Solutions count as one when their
    /// poses differ by less than 1e-6 (relative). The search is a heuristic: it reports what it
    /// finds (up to 40 complex solutions exist in general) and the number of starts that
    /// converged.
    pub fn fk_solutions(
        &self,
        lengths: &Vector6<f64>,
        starts: usize,
        seed: u64,
    ) -> Result<SolutionSet> {
        self.check_lengths(lengths)?;
        let mut rng = SplitMix64(seed);
        let centroid = self.base.iter().sum::<Vector3<f64>>() / 6.0;
        let radius = lengths.max() + self.platform.iter().map(|b| b.norm()).fold(0.0, f64::max);
        let opts = NewtonOptions {
            tol: CLOSURE_TOL,
            max_iterations: 60,
        };
        let mut poses: Vec<Matrix4<f64>> = Vec::new();
        let mut converged = 0;
        for _ in 0..starts {
            let r = random_rotation(&mut rng);
            let p = centroid + random_in_ball(&mut rng) * radius;
            let res = self.newton(lengths, &se3::from_rp(&r, &p), &opts);
            if !res.converged {
                continue;
            }
            converged += 1;
            let dup = poses
                .iter()
                .any(|q| pose_distance(q, &res.t, self.scale) < 1e-6);
            if !dup {
                poses.push(res.t);
            }
        }
        poses.sort_by(|a, b| b[(2, 3)].total_cmp(&a[(2, 3)]));
        Ok(SolutionSet {
            poses,
            starts,
            converged_starts: converged,
        })
    }
}

/// ‖R₁ − R₂‖_F + ‖p₁ − p₂‖ / scale.
pub(crate) fn pose_distance(a: &Matrix4<f64>, b: &Matrix4<f64>, scale: f64) -> f64 {
    let (ra, pa) = se3::to_rp(a);
    let (rb, pb) = se3::to_rp(b);
    (ra - rb).norm() + (pa - pb).norm() / scale
}

/// Inverse of a 6×6 matrix with a relative singularity check on its singular values.
fn invert_checked(m: &Matrix6<f64>) -> Result<Matrix6<f64>> {
    super::check_finite_matrix(m.as_slice(), "T")?;
    let sv = m.singular_values();
    let (smax, smin) = (sv.max(), sv.min());
    if !(smin > super::RANK_TOL * smax) {
        return Err(MrError::invalid(
            "T",
            format!(
                "the pose is an actuator singularity of the platform (leg lines dependent: singular values {smin:.3e} / {smax:.3e})"
            ),
        ));
    }
    m.lu()
        .try_inverse()
        .ok_or_else(|| MrError::invalid("T", "the pose is an actuator singularity"))
}

/// A uniformly distributed rotation (Shoemake's method, unit quaternion from three uniforms).
pub(crate) fn random_rotation(rng: &mut SplitMix64) -> Matrix3<f64> {
    let (u1, u2, u3) = (rng.uniform(), rng.uniform(), rng.uniform());
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    let q = nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    );
    *nalgebra::UnitQuaternion::from_quaternion(q)
        .to_rotation_matrix()
        .matrix()
}

/// A point uniform in the unit ball (rejection sampling).
pub(crate) fn random_in_ball(rng: &mut SplitMix64) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
        );
        if v.norm_squared() <= 1.0 {
            return v;
        }
    }
}
