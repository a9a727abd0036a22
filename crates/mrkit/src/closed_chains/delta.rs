//! The Delta robot (3×RUU with parallelogram forearms, book section 7.1.3).
//!
//! Three actuated revolute joints on the base at radius `R` (arm i at angle α_i = 2πi/3 about
//! z, radial unit vector e_i, axes tangent to the circle), upper arms of length `L_a`, forearm
//! parallelograms of length `L_b` to the platform at radius `r`. The parallelograms keep the
//! platform parallel to the base, so its pose is the position p of its centre. θ_i is the
//! upper arm's angle below the horizontal (positive down): the elbow is
//! `E_i = R e_i + L_a (cos θ_i e_i − sin θ_i e_z)`. Each arm closes when
//!
//! ```text
//!   ‖p + r e_i − E_i‖ = L_b ,   i.e.   ‖p − C_i(θ_i)‖ = L_b,   C_i = E_i − r e_i .
//! ```
//!
//! Inverse kinematics is closed-form per arm; forward kinematics is the intersection of the
//! three spheres of radius L_b about the C_i (two points, mirror images in the plane of the
//! centres).

use nalgebra::{DMatrix, Matrix3, Vector3};

use super::singularity::{Singularity, classify};
use super::{check_finite, check_finite_matrix, check_length, wrap_angle};
use crate::error::{MrError, Result};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Delta {
    pub base_radius: f64,
    pub platform_radius: f64,
    pub upper_arm: f64,
    pub forearm: f64,
}

/// Elbow branch of the Delta's inverse kinematics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Elbow {
    /// The usual assembly: elbows outward, θ = −β − acos(K/ρ).
    Out,
    /// The other root, θ = −β + acos(K/ρ).
    In,
}

impl Delta {
    /// All lengths positive and finite, and the platform radius smaller than the base radius
    /// plus the upper arm (otherwise the spheres' centres cannot surround the platform).
    pub fn new(
        base_radius: f64,
        platform_radius: f64,
        upper_arm: f64,
        forearm: f64,
    ) -> Result<Self> {
        check_length(base_radius, "base_radius")?;
        check_length(platform_radius, "platform_radius")?;
        check_length(upper_arm, "upper_arm")?;
        check_length(forearm, "forearm")?;
        Ok(Delta {
            base_radius,
            platform_radius,
            upper_arm,
            forearm,
        })
    }

    fn radial(i: usize) -> Vector3<f64> {
        let a = std::f64::consts::TAU / 3.0 * i as f64;
        Vector3::new(a.cos(), a.sin(), 0.0)
    }

    /// The sphere centre `C_i(θ_i) = (R − r + L_a cos θ_i) e_i − L_a sin θ_i e_z` and its
    /// derivative with respect to θ_i.
    pub fn centre(&self, i: usize, theta: f64) -> (Vector3<f64>, Vector3<f64>) {
        let e = Self::radial(i);
        let (s, c) = theta.sin_cos();
        let la = self.upper_arm;
        let ez = Vector3::z();
        (
            e * (self.base_radius - self.platform_radius + la * c) - ez * (la * s),
            -e * (la * s) - ez * (la * c),
        )
    }

    /// The elbow position `E_i` (for drawings).
    pub fn elbow(&self, i: usize, theta: f64) -> Vector3<f64> {
        self.centre(i, theta).0 + Self::radial(i) * self.platform_radius
    }

    /// Inverse kinematics: the three motor angles that put the platform centre at p, for the
    /// chosen elbow branch, or `None` when some arm cannot reach. Per arm, with
    /// `q = p − (R − r) e_i` split into radial ρ, tangential τ and vertical z components,
    /// `ρ cos θ − z sin θ = K = (‖q‖² + L_a² − L_b²) / (2 L_a)`, so
    /// `θ = −atan2(z, ρ) ∓ acos(K / √(ρ² + z²))`.
    pub fn ik(&self, p: &Vector3<f64>, elbow: Elbow) -> Result<Option<Vector3<f64>>> {
        check_finite(p.as_slice(), "p")?;
        let mut th = Vector3::zeros();
        let (la, lb) = (self.upper_arm, self.forearm);
        for i in 0..3 {
            let e = Self::radial(i);
            let q = p - e * (self.base_radius - self.platform_radius);
            let rho = q.dot(&e);
            let z = q.z;
            let k = (q.norm_squared() + la * la - lb * lb) / (2.0 * la);
            let rr = rho.hypot(z);
            if !(rr > 0.0) {
                return Ok(None);
            }
            let ratio = k / rr;
            let ratio = if ratio.abs() <= 1.0 {
                ratio
            } else if ratio.abs() <= 1.0 + 1e-12 {
                ratio.signum()
            } else {
                return Ok(None);
            };
            let beta = z.atan2(rho);
            let alpha = ratio.acos();
            th[i] = wrap_angle(match elbow {
                Elbow::Out => -beta - alpha,
                Elbow::In => -beta + alpha,
            });
        }
        Ok(Some(th))
    }

    /// Forward kinematics: the platform positions for the motor angles θ, the lower one (below
    /// the plane of the sphere centres, the working assembly) first. Empty when the spheres do
    /// not meet; one point when they touch. An error when the three centres are collinear
    /// (the intersection is a circle: a singular configuration).
    pub fn fk(&self, theta: &Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
        check_finite(theta.as_slice(), "theta")?;
        // In units of the largest dimension, so that the squares below cannot overflow.
        let scale = self
            .base_radius
            .max(self.platform_radius)
            .max(self.upper_arm)
            .max(self.forearm);
        let c: [Vector3<f64>; 3] = std::array::from_fn(|i| self.centre(i, theta[i]).0 / scale);
        let lb = self.forearm / scale;
        let u = c[1] - c[0];
        let v = c[2] - c[0];
        let n = u.cross(&v);
        let n2 = n.norm_squared();
        if !(n2.sqrt() > 1e-12) {
            return Err(MrError::invalid(
                "theta",
                "the three sphere centres are collinear: a continuum of platform positions (singular)",
            ));
        }
        // Circumcentre of the triangle of centres, then ± the height along its normal.
        let off = (v * u.norm_squared() - u * v.norm_squared()).cross(&n) / (2.0 * n2);
        let c0 = c[0] + off;
        let h2 = lb * lb - off.norm_squared();
        let nh = n / n2.sqrt();
        let mut out = if h2 >= 0.0 {
            let h = h2.sqrt();
            if h == 0.0 {
                vec![c0]
            } else {
                vec![c0 + nh * h, c0 - nh * h]
            }
        } else if h2 > -1e-12 * lb * lb {
            vec![c0]
        } else {
            vec![]
        };
        for p in &mut out {
            *p *= scale;
        }
        out.sort_by(|a, b| a.z.total_cmp(&b.z));
        Ok(out)
    }

    /// The two matrices of the differentiated closure `A ṗ = B θ̇`: rows of A are
    /// `(p − C_i)ᵀ`, B is diagonal with `B_ii = (p − C_i) · ∂C_i/∂θ_i`.
    pub fn closure_jacobians(
        &self,
        theta: &Vector3<f64>,
        p: &Vector3<f64>,
    ) -> (Matrix3<f64>, Matrix3<f64>) {
        let mut a = Matrix3::zeros();
        let mut b = Matrix3::zeros();
        for i in 0..3 {
            let (c, dc) = self.centre(i, theta[i]);
            let d = p - c;
            for k in 0..3 {
                a[(i, k)] = d[k];
            }
            b[(i, i)] = d.dot(&dc);
        }
        (a, b)
    }

    /// The Jacobian `ṗ = J θ̇`, `J = A⁻¹ B`, at a configuration (θ, p) that closes the loops.
    /// An error at an actuator singularity (A singular: the forearms' directions coplanar).
    pub fn jacobian(&self, theta: &Vector3<f64>, p: &Vector3<f64>) -> Result<Matrix3<f64>> {
        check_finite(theta.as_slice(), "theta")?;
        check_finite(p.as_slice(), "p")?;
        let (a, b) = self.closure_jacobians(theta, p);
        check_finite_matrix(a.as_slice(), "p")?;
        check_finite_matrix(b.as_slice(), "p")?;
        let sv = a.singular_values();
        if !(sv.min() > super::RANK_TOL * sv.max()) {
            return Err(MrError::invalid(
                "theta",
                "actuator singularity: the three forearms are parallel to one plane",
            ));
        }
        a.lu()
            .solve(&b)
            .ok_or_else(|| MrError::invalid("theta", "actuator singularity"))
    }

    /// Singularity classification (book section 7.4) of the configuration (θ, p), from the
    /// closure `‖p − C_i(θ_i)‖² − L_b² = 0`: `H_a = −2B`, `H_p = 2A`, end effector p. Actuator
    /// singular when A is (forearms parallel to one plane), end-effector singular when some
    /// `B_ii = 0` (an upper arm in line with its forearm: the platform cannot move along it).
    pub fn singularity(
        &self,
        theta: &Vector3<f64>,
        p: &Vector3<f64>,
        tol: f64,
    ) -> Result<Singularity> {
        check_finite(theta.as_slice(), "theta")?;
        check_finite(p.as_slice(), "p")?;
        let (a, b) = self.closure_jacobians(theta, p);
        let h_a = DMatrix::from_fn(3, 3, |i, j| -2.0 * b[(i, j)]);
        let h_p = DMatrix::from_fn(3, 3, |i, j| 2.0 * a[(i, j)]);
        let e = DMatrix::from_fn(3, 6, |i, j| if j == i + 3 { 1.0 } else { 0.0 });
        classify(&h_a, &h_p, &e, tol, "p")
    }
}
