//! Wrenches F = (m, f) (book section 3.4): a moment m and a force f, both expressed in one frame,
//! the moment taken about that frame's origin.

use nalgebra::{Matrix4, Vector3, Vector6};

use super::twist::Twist;
use crate::lie::se3;

/// A wrench (m, f), in the book's order (moment first).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrench {
    /// Moment about the frame origin.
    pub m: Vector3<f64>,
    /// Force.
    pub f: Vector3<f64>,
}

impl Wrench {
    pub fn new(m: Vector3<f64>, f: Vector3<f64>) -> Self {
        Wrench { m, f }
    }

    pub fn zero() -> Self {
        Wrench::new(Vector3::zeros(), Vector3::zeros())
    }

    /// A pure force `f` applied at the point `r` (both in the frame of representation):
    /// `F = (r × f, f)` (book eq. 3.94).
    pub fn force_at(f: &Vector3<f64>, r: &Vector3<f64>) -> Self {
        Wrench::new(r.cross(f), *f)
    }

    /// From the 6-vector (m, f).
    pub fn from_vector(x: &Vector6<f64>) -> Self {
        let (m, f) = se3::split(x);
        Wrench { m, f }
    }

    /// The 6-vector (m, f).
    pub fn to_vector(&self) -> Vector6<f64> {
        se3::join(&self.m, &self.f)
    }

    /// Change of frame (book eq. 3.98): given this wrench as `F_b` and `T_ab` (frame {b} in {a}),
    /// return `F_a = [Ad_{T_ba}]ᵀ F_b = (R m_b + p × (R f_b), R f_b)`, so that the power
    /// `V_a·F_a = V_b·F_b` is frame independent.
    pub fn change_frame(&self, t_ab: &Matrix4<f64>) -> Wrench {
        let (r, p) = se3::to_rp(t_ab);
        let rf = r * self.f;
        Wrench::new(r * self.m + p.cross(&rf), rf)
    }

    /// The power `ω·m + v·f` of this wrench along a twist in the same frame.
    pub fn power(&self, v: &Twist) -> f64 {
        v.power(self)
    }
}
