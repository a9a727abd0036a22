//! The planar 3×RRR parallel mechanism (book section 7.1.1).
//!
//! Leg i: an actuated revolute joint at the base point `a_i` turns the proximal link (length
//! `l1_i`) by θ_i to the elbow `E_i = a_i + l1_i (cos θ_i, sin θ_i)`; the distal link (length
//! `l2_i`) joins the elbow to the platform pivot `P_i = p + R(φ) b_i`. Loop closure:
//! `‖P_i − E_i(θ_i)‖ = l2_i`.
//!
//! Inverse kinematics is closed form per leg (two elbow branches each: up to 8 solutions).
//! With the actuated joints fixed the elbows are fixed points, and the platform hangs from them
//! on three links of fixed length: forward kinematics is the 3×RPR's with base points E_i and
//! leg lengths l2_i ([`ThreeRpr::fk_all`]), every real assembly mode (up to 6).

use nalgebra::{DMatrix, Matrix2, Matrix3, Vector2, Vector3};

use super::singularity::{Singularity, classify};
use super::three_rpr::ThreeRpr;
use super::{check_finite, check_finite_matrix, check_length, circle_intersection};
use crate::error::{MrError, Result};

#[derive(Debug, Clone, PartialEq)]
pub struct ThreeRrr {
    pub base: [Vector2<f64>; 3],
    pub platform: [Vector2<f64>; 3],
    pub proximal: [f64; 3],
    pub distal: [f64; 3],
}

fn rot(phi: f64) -> Matrix2<f64> {
    let (s, c) = phi.sin_cos();
    Matrix2::new(c, -s, s, c)
}

impl ThreeRrr {
    /// Finite points, positive link lengths; base and platform points are validated as for
    /// [`ThreeRpr`] (no two coinciding).
    pub fn new(
        base: [Vector2<f64>; 3],
        platform: [Vector2<f64>; 3],
        proximal: [f64; 3],
        distal: [f64; 3],
    ) -> Result<Self> {
        ThreeRpr::new(base, platform)?;
        for l in proximal {
            check_length(l, "proximal")?;
        }
        for l in distal {
            check_length(l, "distal")?;
        }
        Ok(ThreeRrr {
            base,
            platform,
            proximal,
            distal,
        })
    }

    /// The elbow positions for the actuated angles θ.
    pub fn elbows(&self, theta: &Vector3<f64>) -> [Vector2<f64>; 3] {
        std::array::from_fn(|i| {
            self.base[i] + Vector2::new(theta[i].cos(), theta[i].sin()) * self.proximal[i]
        })
    }

    /// Platform pivots `P_i = p + R(φ) b_i` for the pose (φ, x, y).
    pub fn pivots(&self, pose: &Vector3<f64>) -> [Vector2<f64>; 3] {
        let r = rot(pose[0]);
        let p = Vector2::new(pose[1], pose[2]);
        std::array::from_fn(|i| p + r * self.platform[i])
    }

    /// Inverse kinematics: the actuated angles for the pose, leg i on elbow branch
    /// `branches[i]` (0: the elbow on the left of a_i → P_i, 1: on the right), or `None` when a
    /// leg cannot reach.
    pub fn ik(&self, pose: &Vector3<f64>, branches: [usize; 3]) -> Result<Option<Vector3<f64>>> {
        check_finite(pose.as_slice(), "pose")?;
        let piv = self.pivots(pose);
        let mut th = Vector3::zeros();
        for i in 0..3 {
            let Some(e) =
                circle_intersection(&self.base[i], self.proximal[i], &piv[i], self.distal[i])
            else {
                return Ok(None);
            };
            let d = e[branches[i].min(1)] - self.base[i];
            th[i] = d.y.atan2(d.x);
        }
        Ok(Some(th))
    }

    /// Every real assembly mode (k, 3) for the actuated angles θ: the 3×RPR with base points at
    /// the elbows and leg lengths l2. An error when two elbows coincide (the two legs then act
    /// as one: a continuum of assemblies).
    pub fn fk_all(&self, theta: &Vector3<f64>) -> Result<Vec<Vector3<f64>>> {
        check_finite(theta.as_slice(), "theta")?;
        let rpr = ThreeRpr::new(self.elbows(theta), self.platform).map_err(|_| {
            MrError::invalid(
                "theta",
                "two elbows coincide: the platform is not determined",
            )
        })?;
        rpr.fk_all(&Vector3::from(self.distal))
    }

    /// `A ẋ = B θ̇` with rows of A `[(R b_i) × d_i, d_iᵀ]`, `d_i = P_i − E_i`, and
    /// `B_ii = d_i · ∂E_i/∂θ_i`, `∂E_i/∂θ_i = l1_i (−sin θ_i, cos θ_i)`.
    pub fn closure_jacobians(
        &self,
        pose: &Vector3<f64>,
        theta: &Vector3<f64>,
    ) -> (Matrix3<f64>, Matrix3<f64>) {
        let r = rot(pose[0]);
        let piv = self.pivots(pose);
        let el = self.elbows(theta);
        let mut a = Matrix3::zeros();
        let mut b = Matrix3::zeros();
        for i in 0..3 {
            let d = piv[i] - el[i];
            let rb = r * self.platform[i];
            a[(i, 0)] = rb.x * d.y - rb.y * d.x;
            a[(i, 1)] = d.x;
            a[(i, 2)] = d.y;
            let de = Vector2::new(-theta[i].sin(), theta[i].cos()) * self.proximal[i];
            b[(i, i)] = d.dot(&de);
        }
        (a, b)
    }

    /// The forward Jacobian `(φ̇, ẋ, ẏ) = J θ̇`, `J = A⁻¹ B`, at a configuration that closes
    /// the loops; an error at an actuator singularity (A singular: the distal links' lines
    /// concurrent or parallel).
    pub fn jacobian(&self, pose: &Vector3<f64>, theta: &Vector3<f64>) -> Result<Matrix3<f64>> {
        check_finite(pose.as_slice(), "pose")?;
        check_finite(theta.as_slice(), "theta")?;
        let (a, b) = self.closure_jacobians(pose, theta);
        check_finite_matrix(a.as_slice(), "pose")?;
        let sv = a.singular_values();
        if !(sv.min() > super::RANK_TOL * sv.max()) {
            return Err(MrError::invalid(
                "pose",
                "actuator singularity: the distal links' lines are concurrent or parallel",
            ));
        }
        a.lu()
            .solve(&b)
            .ok_or_else(|| MrError::invalid("pose", "actuator singularity"))
    }

    /// Singularity classification (section 7.4) from `‖P_i − E_i‖² − l2_i² = 0`:
    /// `H_a = −2B`, `H_p = 2A`, end effector (φ, x, y). End-effector singular when a leg is
    /// stretched or folded (`B_ii = 0`), actuator singular when A is singular.
    pub fn singularity(
        &self,
        pose: &Vector3<f64>,
        theta: &Vector3<f64>,
        tol: f64,
    ) -> Result<Singularity> {
        check_finite(pose.as_slice(), "pose")?;
        check_finite(theta.as_slice(), "theta")?;
        let (a, b) = self.closure_jacobians(pose, theta);
        let h_a = DMatrix::from_fn(3, 3, |i, j| -2.0 * b[(i, j)]);
        let h_p = DMatrix::from_fn(3, 3, |i, j| 2.0 * a[(i, j)]);
        let e = DMatrix::from_fn(3, 6, |i, j| if j == i + 3 { 1.0 } else { 0.0 });
        classify(&h_a, &h_p, &e, tol, "pose")
    }
}
