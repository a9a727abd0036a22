//! Shared generators for the Lie-group tests: a tiny deterministic RNG (no extra dependency) and
//! the curated hard inputs (near π, tiny angles, huge scales; docs/rigid_body.md, Numerics).
#![allow(dead_code)]

use mrkit::lie::{LieGroup, Se3, So3, se3, so3};
use nalgebra::{Matrix3, Vector3, Vector6};
use std::f64::consts::PI;

/// SplitMix64: deterministic, fast, good enough for test sampling.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
    /// Standard normal (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        let u = 1.0 - self.uniform();
        let v = self.uniform();
        (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
    }
    /// Uniform on the unit sphere.
    pub fn unit3(&mut self) -> Vector3<f64> {
        loop {
            let v = Vector3::new(self.normal(), self.normal(), self.normal());
            let n = v.norm();
            if n > 1e-3 {
                return v / n;
            }
        }
    }
    /// A uniformly random rotation.
    pub fn rotation(&mut self) -> Matrix3<f64> {
        so3::exp(&(self.unit3() * self.range(0.0, PI)))
    }
}

/// Angles of the curated list: 0, tiny (1e-16 .. 1e-6), and near π ((1 - 1e-12)π .. (1 - 1e-3)π).
pub fn curated_angles() -> Vec<f64> {
    let mut a = vec![
        0.0, 1e-300, 1e-16, 1e-12, 1e-10, 1e-8, 1e-7, 1e-6, 1e-4, 1e-2,
    ];
    for k in 3..=12 {
        a.push((1.0 - 10f64.powi(-k)) * PI);
    }
    a.push(PI / 2.0);
    a.push(PI - 4.0 * f64::EPSILON);
    a
}

/// Curated axes: coordinate axes (both signs), diagonals and a few awkward directions.
pub fn curated_axes() -> Vec<Vector3<f64>> {
    let mut v = vec![];
    for i in 0..3 {
        let mut e = Vector3::zeros();
        e[i] = 1.0;
        v.push(e);
        v.push(-e);
    }
    v.push(Vector3::new(1.0, 1.0, 1.0).normalize());
    v.push(Vector3::new(1.0, -1.0, 0.0).normalize());
    v.push(Vector3::new(1e-9, 0.0, 1.0).normalize());
    v.push(Vector3::new(0.0, 1e-7, -1.0).normalize());
    v.push(Vector3::new(3.0, -4.0, 12.0).normalize());
    v
}

/// Exact half turns: π about each axis (exact matrices) and conjugated half turns Q diag(1,-1,-1) Qᵀ.
pub fn half_turns(rng: &mut Rng, n: usize) -> Vec<Matrix3<f64>> {
    let mut v = vec![
        Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0)),
        Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0)),
        Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0)),
    ];
    let d = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0));
    for _ in 0..n {
        let q = rng.rotation();
        v.push(q * d * q.transpose());
    }
    v
}

/// What the group-generic tests need of a group besides [`LieGroup`]: tangent vectors from a
/// rotation ω and a linear part v (SO(3) ignores v), and the scales of the tolerances.
pub trait GroupSample: LieGroup {
    /// The tangent vector with rotation part ω and (SE(3)) linear part v.
    fn tangent(w: &Vector3<f64>, v: &Vector3<f64>) -> Self::Tangent;
    /// The rotation angle ‖ω‖ of a tangent vector.
    fn angle(xi: &Self::Tangent) -> f64;
    /// `max(1, ‖p‖)`: the size of an element's matrix entries, to which errors are relative.
    fn scale(x: &Self) -> f64;
    /// What the error of `log(exp ξ)` is relative to for tiny rotations: ‖ω‖ for SO(3) (ω
    /// itself is returned to its last bits), 1 for SE(3) (the linear part is not tiny).
    fn tiny_scale(xi: &Self::Tangent) -> f64;
}

impl GroupSample for So3 {
    fn tangent(w: &Vector3<f64>, _v: &Vector3<f64>) -> Vector3<f64> {
        *w
    }
    fn angle(xi: &Vector3<f64>) -> f64 {
        xi.norm()
    }
    fn scale(_x: &Self) -> f64 {
        1.0
    }
    fn tiny_scale(xi: &Vector3<f64>) -> f64 {
        xi.norm()
    }
}

impl GroupSample for Se3 {
    fn tangent(w: &Vector3<f64>, v: &Vector3<f64>) -> Vector6<f64> {
        se3::join(w, v)
    }
    fn angle(xi: &Vector6<f64>) -> f64 {
        se3::split(xi).0.norm()
    }
    fn scale(x: &Self) -> f64 {
        x.p.norm().max(1.0)
    }
    fn tiny_scale(_xi: &Vector6<f64>) -> f64 {
        1.0
    }
}
