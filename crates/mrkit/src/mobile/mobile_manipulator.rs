//! Mobile manipulation (book section 13.5): a wheeled base carrying an arm ([`OpenChain`]) whose
//! base frame {0} is fixed in the chassis frame {b} at `T_b0`.
//!
//! The configuration is `(φ, x, y, θ_1..θ_n, wheel angles 1..m)` and the controls are
//! `(wheel speeds 1..m, joint speeds 1..n)`. The end-effector pose is
//! `T_se = T_sb(q) T_b0 T_0e(θ)` with `T_sb(q)` the chassis at (x, y, z_b) rotated by φ about ẑ
//! (z_b the height of {b} above the floor). The end-effector Jacobian is
//! `J_e = [J_base, J_arm]`, 6 × (m + n), in {e}: `J_arm = J_b(θ)` of the arm, and
//! `J_base = [Ad_{T_0e⁻¹ T_b0⁻¹}] F_6` with `F_6` the 6 × m matrix whose rows 3-5 are
//! `F = H(0)⁺` and whose other rows are zero (the planar twist (ω_bz, v_bx, v_by) as a spatial
//! twist of {b}).
//!
//! The kinematic task-space feedback controller (eq. 13.37, the book's capstone) is
//!
//! ```text
//! V(t) = [Ad_{X⁻¹ X_d}] V_d + K_p X_err + K_i ∫ X_err dt,   X_err = log(X⁻¹ X_d)
//! ```
//!
//! with the feedforward twist `V_d = log(X_d⁻¹ X_d,next) / Δt`; the wheel and joint speeds are
//! `J_e⁺ V`, with singular values of `J_e` below a tolerance treated as zero, and with columns of
//! joints that would leave their limits in the next step zeroed (joint-limit avoidance).

use nalgebra::{DMatrix, DVector, Matrix4, Matrix6, Vector6};

use super::omni::WheeledBase;
use super::{check_finite, check_len, check_positive, odometry};
use crate::error::{MrError, Result};
use crate::kinematics::{fk, jacobian};
use crate::lie::se3;
use crate::model::OpenChain;

/// A base, an arm and where the arm is mounted.
#[derive(Debug, Clone)]
pub struct MobileManipulator {
    pub base: WheeledBase,
    pub t_b0: Matrix4<f64>,
    pub arm: OpenChain,
    /// Height of the chassis frame {b} above the floor (m).
    pub chassis_height: f64,
}

/// The commanded twist of [`feedback_control`], its error and the updated integral.
#[derive(Debug, Clone, PartialEq)]
pub struct Feedback {
    pub twist: Vector6<f64>,
    pub x_err: Vector6<f64>,
    pub integral: Vector6<f64>,
    /// The feedforward twist V_d.
    pub feedforward: Vector6<f64>,
}

/// Eq. 13.37: the commanded end-effector twist in {e} from the current pose `X`, the reference
/// `X_d` now and `X_d,next` one step `dt` later, gains `kp`, `ki` (6 × 6) and the running
/// integral of `X_err` (updated by the rectangle rule, `∫ += X_err Δt`, before it is used).
pub fn feedback_control(
    x: &Matrix4<f64>,
    xd: &Matrix4<f64>,
    xd_next: &Matrix4<f64>,
    kp: &Matrix6<f64>,
    ki: &Matrix6<f64>,
    dt: f64,
    integral: &Vector6<f64>,
) -> Result<Feedback> {
    check_positive("dt", dt)?;
    for (arg, t) in [("X", x), ("Xd", xd), ("Xd_next", xd_next)] {
        check_finite(arg, t.as_slice())?;
        se3::check(t, arg)?;
    }
    check_finite("Kp", kp.as_slice())?;
    check_finite("Ki", ki.as_slice())?;
    check_finite("integral", integral.as_slice())?;
    let feedforward = se3::log(&(se3::inverse(xd) * xd_next)) / dt;
    let x_to_xd = se3::inverse(x) * xd;
    let x_err = se3::log(&x_to_xd);
    let integral = integral + x_err * dt;
    let twist = se3::adjoint(&x_to_xd) * feedforward + kp * x_err + ki * integral;
    Ok(Feedback {
        twist,
        x_err,
        integral,
        feedforward,
    })
}

/// `T_sb(q)` of a chassis at `(φ, x, y)` whose frame is `height` above the floor.
pub fn chassis_pose(phi: f64, x: f64, y: f64, height: f64) -> Matrix4<f64> {
    let (s, c) = phi.sin_cos();
    Matrix4::new(
        c, -s, 0.0, x, s, c, 0.0, y, 0.0, 0.0, 1.0, height, 0.0, 0.0, 0.0, 1.0,
    )
}

/// `J_e⁺ V` by the SVD with singular values below `tol` treated as zero.
fn pinv_solve(j: &DMatrix<f64>, v: &Vector6<f64>, tol: f64) -> Result<DVector<f64>> {
    crate::linalg::ensure_finite("pseudo-inverse of J_e", j.iter().chain(v.iter()))?;
    let svd = j
        .clone()
        .try_svd(true, true, f64::EPSILON, crate::linalg::SVD_MAX_ITERATIONS)
        .ok_or_else(|| MrError::numerical("pseudo-inverse of J_e: SVD did not converge"))?;
    svd.solve(&DVector::from_column_slice(v.as_slice()), tol)
        .map_err(|e| MrError::numerical(format!("pseudo-inverse of J_e: {e}")))
}

impl MobileManipulator {
    pub fn new(
        base: WheeledBase,
        t_b0: Matrix4<f64>,
        arm: OpenChain,
        chassis_height: f64,
    ) -> Result<Self> {
        check_finite("T_b0", t_b0.as_slice())?;
        se3::check(&t_b0, "T_b0")?;
        check_finite("chassis_height", &[chassis_height])?;
        Ok(MobileManipulator {
            base,
            t_b0,
            arm,
            chassis_height,
        })
    }

    /// The KUKA youBot of the book's capstone project (section 13.5 and its project page).
    pub fn youbot() -> Self {
        let t_b0 = Matrix4::new(
            1.0, 0.0, 0.0, 0.1662, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0026, 0.0, 0.0, 0.0, 1.0,
        );
        let m0e = Matrix4::new(
            1.0, 0.0, 0.0, 0.033, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.6546, 0.0, 0.0, 0.0, 1.0,
        );
        let b = vec![
            Vector6::new(0.0, 0.0, 1.0, 0.0, 0.033, 0.0),
            Vector6::new(0.0, -1.0, 0.0, -0.5076, 0.0, 0.0),
            Vector6::new(0.0, -1.0, 0.0, -0.3526, 0.0, 0.0),
            Vector6::new(0.0, -1.0, 0.0, -0.2176, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
        ];
        let arm = OpenChain::from_body(m0e, b, false).expect("valid constant youBot arm");
        MobileManipulator::new(WheeledBase::youbot(), t_b0, arm, 0.0963).expect("valid youBot")
    }

    /// Number of wheels m.
    pub fn n_wheels(&self) -> usize {
        self.base.n_wheels()
    }

    /// Number of arm joints n.
    pub fn n_joints(&self) -> usize {
        self.arm.dof()
    }

    /// Length of a configuration: 3 + n + m.
    pub fn config_len(&self) -> usize {
        3 + self.n_joints() + self.n_wheels()
    }

    /// Length of a control vector: m + n.
    pub fn controls_len(&self) -> usize {
        self.n_wheels() + self.n_joints()
    }

    fn check_config(&self, config: &[f64]) -> Result<()> {
        check_len("config", config, self.config_len())
    }

    fn theta<'a>(&self, config: &'a [f64]) -> &'a [f64] {
        &config[3..3 + self.n_joints()]
    }

    /// `T_se(config)`.
    pub fn t_se(&self, config: &[f64]) -> Result<Matrix4<f64>> {
        self.check_config(config)?;
        let t_0e = fk::fk_body(&self.arm, self.theta(config))?;
        Ok(chassis_pose(config[0], config[1], config[2], self.chassis_height) * self.t_b0 * t_0e)
    }

    /// `J_e(config)`, 6 × (m + n): base columns first, then the arm's body Jacobian.
    pub fn jacobian_e(&self, config: &[f64]) -> Result<DMatrix<f64>> {
        self.check_config(config)?;
        let (m, n) = (self.n_wheels(), self.n_joints());
        let theta = self.theta(config);
        let mut jb = vec![Vector6::zeros(); n];
        jacobian::jacobian_body(&self.arm, theta, &mut jb)?;
        let t_0e = fk::fk_body(&self.arm, theta)?;
        let ad_eb = se3::adjoint(&se3::inverse(&(self.t_b0 * t_0e)));
        let f = self.base.f();
        let mut j = DMatrix::zeros(6, m + n);
        for c in 0..m {
            let f6 = Vector6::new(0.0, 0.0, f[(0, c)], f[(1, c)], f[(2, c)], 0.0);
            j.set_column(c, &(ad_eb * f6));
        }
        for (c, col) in jb.iter().enumerate() {
            j.set_column(m + c, col);
        }
        Ok(j)
    }

    /// One step of length `dt`: arm joints and wheel angles by Euler's rule, the chassis by
    /// odometry with the wheel increments `u dt`. With `max_speed`, every control is clipped to
    /// ±max_speed first.
    pub fn next_state(
        &self,
        config: &[f64],
        controls: &[f64],
        dt: f64,
        max_speed: Option<f64>,
    ) -> Result<Vec<f64>> {
        self.check_config(config)?;
        check_len("controls", controls, self.controls_len())?;
        check_positive("dt", dt)?;
        if let Some(s) = max_speed {
            check_positive("max_speed", s)?;
        }
        let clip = |u: f64| match max_speed {
            Some(s) => u.clamp(-s, s),
            None => u,
        };
        let (m, n) = (self.n_wheels(), self.n_joints());
        let mut next = config.to_vec();
        let dwheel: Vec<f64> = controls[..m].iter().map(|&u| clip(u) * dt).collect();
        for i in 0..n {
            next[3 + i] += clip(controls[m + i]) * dt;
        }
        for i in 0..m {
            next[3 + n + i] += dwheel[i];
        }
        let q = [config[0], config[1], config[2]];
        let q1 = odometry::integrate_twist(&q, &self.base.body_twist(&dwheel));
        next[..3].copy_from_slice(&q1);
        Ok(next)
    }

    /// Wheel and joint speeds `J_e⁺ V` for the twist `v` (in {e}). With `avoid_limits`, arm
    /// joints whose next position `θ + θ̇ dt` would pass a limit while moving outward get their
    /// Jacobian column zeroed and the speeds are recomputed (repeated until no new joint is
    /// dropped). Returns the speeds and, per arm joint, whether it was dropped.
    pub fn speeds(
        &self,
        config: &[f64],
        v: &Vector6<f64>,
        dt: f64,
        pinv_tol: f64,
        avoid_limits: bool,
    ) -> Result<(Vec<f64>, Vec<bool>)> {
        check_finite("V", v.as_slice())?;
        check_positive("dt", dt)?;
        if !(pinv_tol >= 0.0) || !pinv_tol.is_finite() {
            return Err(MrError::invalid(
                "pinv_tol",
                format!("expected a finite value >= 0, got {pinv_tol}"),
            ));
        }
        let mut j = self.jacobian_e(config)?;
        let (m, n) = (self.n_wheels(), self.n_joints());
        let theta = self.theta(config);
        let mut dropped = vec![false; n];
        loop {
            let u = pinv_solve(&j, v, pinv_tol)?;
            let mut changed = false;
            if avoid_limits {
                for (i, joint) in self.arm.joints().iter().enumerate() {
                    let w = u[m + i];
                    let next = theta[i] + w * dt;
                    if !dropped[i]
                        && ((next > joint.upper && w > 0.0) || (next < joint.lower && w < 0.0))
                    {
                        dropped[i] = true;
                        j.column_mut(m + i).fill(0.0);
                        changed = true;
                    }
                }
            }
            if !changed {
                let mut u: Vec<f64> = u.iter().copied().collect();
                for (i, d) in dropped.iter().enumerate() {
                    if *d {
                        u[m + i] = 0.0;
                    }
                }
                return Ok((u, dropped));
            }
        }
    }
}
