//! Kinematic models of wheeled bases from their wheel geometry (book section 13.2).
//!
//! Wheel i sits at `(x_i, y_i)` in the chassis frame {b}, drives in the direction at angle `β_i`
//! from x̂_b, has radius `r_i` and free-sliding (roller) angle `γ_i` (0 for a plain or omniwheel,
//! ±45° for a mecanum wheel). Its driving speed is (eq. 13.5)
//!
//! ```text
//! u_i = 1/(r_i cos γ_i) [x_i sin(β_i+γ_i) − y_i cos(β_i+γ_i), cos(β_i+γ_i), sin(β_i+γ_i)] V_b
//! ```
//!
//! with the planar body twist `V_b = (ω_bz, v_bx, v_by)`; stacking the rows gives `u = H(0) V_b`
//! and, with `V_b = R(φ)ᵀ q̇`, `u = H(φ) q̇` (eqs. 13.5-13.10). The odometry matrix is the
//! pseudo-inverse `F = H(0)⁺` (section 13.4), so that `V_b = F Δθ` for wheel increments Δθ.
//! A differential drive is the same model with two wheels at `(0, ±d)`, `β = γ = 0`: its `H(0)`
//! has rank 2 and `F`'s last row is zero (no sideways motion, the nonholonomic constraint).

use nalgebra::{DMatrix, Matrix3};

use super::{check_finite, check_positive};
use crate::error::{MrError, Result};

/// Below this |cos γ| a wheel's rollers are parallel to its driving direction: it cannot drive.
const MIN_COS_GAMMA: f64 = 1e-6;
/// Relative singular-value cutoff of the pseudo-inverse `F = H(0)⁺` (exact rank-2 diff drives).
const PINV_RCOND: f64 = 1e-12;

/// One driven wheel of a base.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheel {
    pub x: f64,
    pub y: f64,
    /// Driving direction, angle from x̂_b (rad).
    pub beta: f64,
    /// Free-sliding angle of the rollers (rad).
    pub gamma: f64,
    pub radius: f64,
}

/// Which kind of base a [`WheeledBase`] is (for names and drawings; the kinematics are general).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseKind {
    Omnidirectional,
    DiffDrive,
}

/// A wheeled base: the wheels, `H(0)` (m × 3) and `F = H(0)⁺` (3 × m).
#[derive(Debug, Clone, PartialEq)]
pub struct WheeledBase {
    pub kind: BaseKind,
    wheels: Vec<Wheel>,
    h0: DMatrix<f64>,
    f: DMatrix<f64>,
}

/// Row `h_i(0)` of eq. 13.5.
fn wheel_row(w: &Wheel) -> [f64; 3] {
    let a = w.beta + w.gamma;
    let k = 1.0 / (w.radius * w.gamma.cos());
    [
        k * (w.x * a.sin() - w.y * a.cos()),
        k * a.cos(),
        k * a.sin(),
    ]
}

/// `R(φ)ᵀ` acting on (φ̇, ẋ, ẏ): the matrix of eq. 13.5 that turns q̇ into V_b.
pub fn body_from_space(phi: f64) -> Matrix3<f64> {
    let (s, c) = phi.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, s, 0.0, -s, c)
}

impl WheeledBase {
    /// A base from its wheels. Rejects no wheels, non-finite geometry, radii ≤ 0 and rollers
    /// parallel to the driving direction (cos γ = 0).
    pub fn new(kind: BaseKind, wheels: Vec<Wheel>) -> Result<Self> {
        if wheels.is_empty() {
            return Err(MrError::invalid(
                "wheels",
                "a base needs at least one wheel",
            ));
        }
        for (i, w) in wheels.iter().enumerate() {
            check_finite(
                &format!("wheel {i}"),
                &[w.x, w.y, w.beta, w.gamma, w.radius],
            )?;
            check_positive(&format!("wheel {i} radius"), w.radius)?;
            if w.gamma.cos().abs() < MIN_COS_GAMMA {
                return Err(MrError::invalid(
                    &format!("wheel {i} gamma"),
                    format!(
                        "free-sliding angle {} makes cos(gamma) = 0: the wheel cannot drive",
                        w.gamma
                    ),
                ));
            }
        }
        let m = wheels.len();
        let h0 = DMatrix::from_fn(m, 3, |i, j| wheel_row(&wheels[i])[j]);
        // Checked and scaled (crate::linalg): extreme radii (1/r overflowing) are refused, and the
        // SVD never spins on subnormal entries.
        let f = crate::linalg::pinv(&h0, PINV_RCOND, "pseudo-inverse of H(0)")?;
        Ok(WheeledBase {
            kind,
            wheels,
            h0,
            f,
        })
    }

    /// An omnidirectional base from per-wheel arrays (all of one length).
    pub fn omnidirectional(
        x: &[f64],
        y: &[f64],
        beta: &[f64],
        gamma: &[f64],
        radius: &[f64],
    ) -> Result<Self> {
        let m = x.len();
        for (arg, a) in [
            ("y", y),
            ("beta", beta),
            ("gamma", gamma),
            ("radius", radius),
        ] {
            if a.len() != m {
                return Err(MrError::shape(
                    arg,
                    format!("({m},) like x"),
                    format!("({},)", a.len()),
                ));
            }
        }
        let wheels = (0..m)
            .map(|i| Wheel {
                x: x[i],
                y: y[i],
                beta: beta[i],
                gamma: gamma[i],
                radius: radius[i],
            })
            .collect();
        Self::new(BaseKind::Omnidirectional, wheels)
    }

    /// The four-mecanum-wheel base of book Figure 13.5 / eq. 13.10: wheels at (±l, ±w), all
    /// driving along x̂_b, numbered front-left, front-right, rear-right, rear-left with
    /// γ = −45°, +45°, −45°, +45°.
    pub fn mecanum(radius: f64, l: f64, w: f64) -> Result<Self> {
        let q = std::f64::consts::FRAC_PI_4;
        Self::omnidirectional(
            &[l, l, -l, -l],
            &[w, -w, -w, w],
            &[0.0; 4],
            &[-q, q, -q, q],
            &[radius; 4],
        )
    }

    /// The youBot base: `mecanum(0.0475, 0.235, 0.15)`.
    pub fn youbot() -> Self {
        Self::mecanum(0.0475, 0.235, 0.15).expect("valid constant geometry")
    }

    /// Three omniwheels (γ = 0) at distance `d` from the centre, 120° apart, wheel 1 at (0, d)
    /// driving along x̂_b (book Figure 13.4 / eq. 13.9): wheel i at angle π/2 − 2π(i−1)/3,
    /// driving direction that angle − π/2.
    pub fn three_omni(radius: f64, d: f64) -> Result<Self> {
        check_positive("d", d)?;
        let mut x = [0.0; 3];
        let mut y = [0.0; 3];
        let mut beta = [0.0; 3];
        for i in 0..3 {
            let a = std::f64::consts::FRAC_PI_2 - 2.0 * std::f64::consts::PI * i as f64 / 3.0;
            x[i] = d * a.cos();
            y[i] = d * a.sin();
            beta[i] = a - std::f64::consts::FRAC_PI_2;
        }
        Self::omnidirectional(&x, &y, &beta, &[0.0; 3], &[radius; 3])
    }

    /// A differential drive: left wheel at (0, d), right wheel at (0, −d), radius r (wheel speeds
    /// ordered (u_L, u_R), section 13.3.1). `F = r [[−1/(2d), 1/(2d)], [1/2, 1/2], [0, 0]]`.
    pub fn diff_drive(radius: f64, d: f64) -> Result<Self> {
        check_positive("radius", radius)?;
        check_positive("d", d)?;
        let wheel = |y| Wheel {
            x: 0.0,
            y,
            beta: 0.0,
            gamma: 0.0,
            radius,
        };
        Self::new(BaseKind::DiffDrive, vec![wheel(d), wheel(-d)])
    }

    pub fn wheels(&self) -> &[Wheel] {
        &self.wheels
    }

    pub fn n_wheels(&self) -> usize {
        self.wheels.len()
    }

    /// `H(0)`, m × 3: wheel speeds from the body twist (ω_bz, v_bx, v_by).
    pub fn h0(&self) -> &DMatrix<f64> {
        &self.h0
    }

    /// `F = H(0)⁺`, 3 × m: body twist from wheel speeds.
    pub fn f(&self) -> &DMatrix<f64> {
        &self.f
    }

    /// `H(φ) = H(0) R(φ)ᵀ`, m × 3, row-major into `out` (eq. 13.5): wheel speeds from q̇.
    pub fn h_phi_into(&self, phi: f64, out: &mut [f64]) {
        let r = body_from_space(phi);
        let m = self.n_wheels();
        for i in 0..m {
            for j in 0..3 {
                out[i * 3 + j] = (0..3).map(|k| self.h0[(i, k)] * r[(k, j)]).sum();
            }
        }
    }

    /// Body twist `V_b = F u` (3,) from wheel speeds or increments `u` (m,).
    pub fn body_twist(&self, u: &[f64]) -> [f64; 3] {
        let mut v = [0.0; 3];
        for (i, vi) in v.iter_mut().enumerate() {
            *vi = (0..self.n_wheels()).map(|j| self.f[(i, j)] * u[j]).sum();
        }
        v
    }
}
