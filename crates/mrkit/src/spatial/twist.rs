//! Twists V = (ω, v) (book section 3.3.2): angular velocity ω and the linear velocity v of the
//! point at the origin of the frame of representation.

use nalgebra::{Matrix4, Vector3, Vector6};

use super::wrench::Wrench;
use crate::lie::se3;

/// A twist (ω, v), in the book's order (Pinocchio and most libraries use (v, ω)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    /// Angular velocity ω.
    pub w: Vector3<f64>,
    /// Linear velocity v of the point at the frame origin.
    pub v: Vector3<f64>,
}

impl Twist {
    pub fn new(w: Vector3<f64>, v: Vector3<f64>) -> Self {
        Twist { w, v }
    }

    pub fn zero() -> Self {
        Twist::new(Vector3::zeros(), Vector3::zeros())
    }

    /// From the 6-vector (ω, v).
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        let (w, v) = se3::split(x);
        Twist { w, v }
    }

    /// The 6-vector (ω, v).
    pub fn to_vector(&self) -> Vector6<f64> {
        se3::join(&self.w, &self.v)
    }

    /// Change of frame (book eq. 3.83): given this twist as `V_b` and `T_ab` (frame {b} in {a}),
    /// return `V_a = [Ad_{T_ab}] V_b = (R ω_b, p × (R ω_b) + R v_b)`.
    pub fn change_frame(&self, t_ab: &Matrix4<f64>) -> Twist {
        Twist::from_vector(&se3::adjoint_apply(t_ab, &self.to_vector()))
    }

    /// The power `Vᵀ F = ω·m + v·f` of a wrench along this twist (book eq. 3.95); both must be
    /// expressed in the same frame. The result does not depend on that frame.
    pub fn power(&self, f: &Wrench) -> f64 {
        self.w.dot(&f.m) + self.v.dot(&f.f)
    }

    /// The Lie bracket `[ad_self] other` (book eq. 8.38).
    pub fn bracket(&self, other: &Twist) -> Twist {
        Twist::from_vector(&se3::bracket(&self.to_vector(), &other.to_vector()))
    }
}
