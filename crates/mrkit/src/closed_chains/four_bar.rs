//! The planar four-bar linkage (book sections 7.1 and 7.2, Grashof's condition).
//!
//! Ground pivots O₂ = (0, 0) and O₄ = (g, 0); the input crank of length `a` turns about O₂ by
//! θ₂, the coupler of length `b` joins the crank tip A to the output tip B, the output link of
//! length `c` turns about O₄ by θ₄; θ₃ is the coupler's angle. All angles are measured from the
//! ground line, counterclockwise. The loop closure is
//!
//! ```text
//!   a e^{iθ₂} + b e^{iθ₃} − c e^{iθ₄} − g = 0
//! ```
//!
//! For a given θ₂, B is an intersection of the circle of radius b about A and the circle of
//! radius c about O₄: two assembly branches, none when |b − c| ≤ ‖O₄ − A‖ ≤ b + c fails.
//! Branch 0 puts B on the left of the direction A → O₄, branch 1 on the right.

use nalgebra::{DMatrix, Matrix2x3, RowVector3, Vector2};

use super::singularity::{Singularity, classify};

use super::{check_finite, check_length, circle_intersection};
use crate::error::{MrError, Result};

/// Grashof's classification of a four-bar by its link lengths (s + l versus p + q).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Grashof {
    /// s + l < p + q, the shortest link is the input: the input turns fully, the output rocks.
    CrankRocker,
    /// s + l < p + q, the shortest link is the output: the output turns fully, the input rocks.
    RockerCrank,
    /// s + l < p + q, the shortest link is the ground: both the input and the output turn fully.
    DoubleCrank,
    /// s + l < p + q, the shortest link is the coupler: the coupler turns fully, both
    /// grounded links rock.
    DoubleRocker,
    /// s + l = p + q: the links can become collinear (a change point, where branches meet).
    ChangePoint,
    /// s + l > p + q: no link turns fully relative to another (a triple rocker).
    NonGrashof,
}

impl Grashof {
    pub fn name(&self) -> &'static str {
        match self {
            Grashof::CrankRocker => "crank-rocker",
            Grashof::RockerCrank => "rocker-crank",
            Grashof::DoubleCrank => "double-crank",
            Grashof::DoubleRocker => "double-rocker",
            Grashof::ChangePoint => "change-point",
            Grashof::NonGrashof => "non-Grashof",
        }
    }
}

/// One assembly: the coupler and output angles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assembly {
    pub theta_coupler: f64,
    pub theta_output: f64,
}

/// A four-bar linkage from its link lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar {
    pub ground: f64,
    pub input: f64,
    pub coupler: f64,
    pub output: f64,
}

/// Relative tolerance for the equality s + l = p + q (a change point).
const CHANGE_POINT_TOL: f64 = 1e-12;

impl FourBar {
    /// All four lengths positive and finite, and the longest shorter than the sum of the others
    /// (otherwise the loop cannot close in any configuration).
    pub fn new(ground: f64, input: f64, coupler: f64, output: f64) -> Result<Self> {
        check_length(ground, "ground")?;
        check_length(input, "input")?;
        check_length(coupler, "coupler")?;
        check_length(output, "output")?;
        let l = [ground, input, coupler, output];
        let longest = l.iter().cloned().fold(0.0, f64::max);
        let sum: f64 = l.iter().sum();
        if !(longest < sum - longest) {
            return Err(MrError::invalid(
                "lengths",
                format!(
                    "the longest link ({longest}) must be shorter than the sum of the other three ({}): the loop cannot close",
                    sum - longest
                ),
            ));
        }
        Ok(FourBar {
            ground,
            input,
            coupler,
            output,
        })
    }

    /// Grashof's condition: s + l < p + q with s, l the shortest and longest links; which link
    /// is the shortest decides the type (ties: ground, then input, then output, then coupler).
    pub fn grashof(&self) -> Grashof {
        let l = [self.ground, self.input, self.output, self.coupler];
        let s = l.iter().cloned().fold(f64::INFINITY, f64::min);
        let lg = l.iter().cloned().fold(0.0, f64::max);
        let pq: f64 = l.iter().sum::<f64>() - s - lg;
        let sl = s + lg;
        if (sl - pq).abs() <= CHANGE_POINT_TOL * (sl + pq) {
            return Grashof::ChangePoint;
        }
        if sl > pq {
            return Grashof::NonGrashof;
        }
        match l.iter().position(|&x| x == s) {
            Some(0) => Grashof::DoubleCrank,
            Some(1) => Grashof::CrankRocker,
            Some(2) => Grashof::RockerCrank,
            _ => Grashof::DoubleRocker,
        }
    }

    /// The input angles that can be assembled: cos θ₂ ∈ [lo, hi] with
    /// ‖O₄ − A‖² = a² + g² − 2ag cos θ₂ ∈ [(b − c)², (b + c)²]. Returns (θ_min, θ_max) with
    /// θ₂ ∈ [θ_min, θ_max] ∪ [−θ_max, −θ_min], θ in [0, π]; (0, π) for a full-turn input.
    pub fn input_range(&self) -> (f64, f64) {
        let s = self
            .input
            .max(self.coupler)
            .max(self.output)
            .max(self.ground);
        let (a, b, c, g) = (
            self.input / s,
            self.coupler / s,
            self.output / s,
            self.ground / s,
        );
        let lo = ((a * a + g * g - (b + c) * (b + c)) / (2.0 * a * g)).clamp(-1.0, 1.0);
        let hi = ((a * a + g * g - (b - c) * (b - c)) / (2.0 * a * g)).clamp(-1.0, 1.0);
        (hi.acos(), lo.acos())
    }

    /// Forward kinematics: both assemblies for the input angle θ₂ (branch 0 first), or `None`
    /// when this θ₂ cannot be assembled. At a branch point the two coincide.
    pub fn fk(&self, theta_input: f64) -> Result<Option<[Assembly; 2]>> {
        check_finite(&[theta_input], "theta")?;
        let a = Vector2::new(
            self.input * theta_input.cos(),
            self.input * theta_input.sin(),
        );
        let o4 = Vector2::new(self.ground, 0.0);
        let Some(bs) = circle_intersection(&a, self.coupler, &o4, self.output) else {
            return Ok(None);
        };
        Ok(Some(bs.map(|b| Assembly {
            theta_coupler: (b.y - a.y).atan2(b.x - a.x),
            theta_output: (b.y - o4.y).atan2(b.x - o4.x),
        })))
    }

    /// Inverse kinematics: the input angles θ₂ (with the coupler angle θ₃) that put the output
    /// at θ₄, both branches (A on the left of B → O₂ first), or `None` when unreachable.
    pub fn ik(&self, theta_output: f64) -> Result<Option<[(f64, f64); 2]>> {
        check_finite(&[theta_output], "theta_output")?;
        let b = Vector2::new(
            self.ground + self.output * theta_output.cos(),
            self.output * theta_output.sin(),
        );
        let o2 = Vector2::zeros();
        let Some(as_) = circle_intersection(&b, self.coupler, &o2, self.input) else {
            return Ok(None);
        };
        Ok(Some(
            as_.map(|a| (a.y.atan2(a.x), (b.y - a.y).atan2(b.x - a.x))),
        ))
    }

    /// The loop-closure residual `a e^{iθ₂} + b e^{iθ₃} − c e^{iθ₄} − g` as (x, y).
    pub fn closure(&self, theta: &[f64; 3]) -> Vector2<f64> {
        let [t2, t3, t4] = *theta;
        Vector2::new(
            self.input * t2.cos() + self.coupler * t3.cos() - self.output * t4.cos() - self.ground,
            self.input * t2.sin() + self.coupler * t3.sin() - self.output * t4.sin(),
        )
    }

    /// The constraint Jacobian ∂h/∂(θ₂, θ₃, θ₄) of the loop closure (2 × 3, section 7.3):
    /// columns `a(−sin θ₂, cos θ₂)`, `b(−sin θ₃, cos θ₃)`, `−c(−sin θ₄, cos θ₄)`.
    pub fn constraint_jacobian(&self, theta: &[f64; 3]) -> Matrix2x3<f64> {
        let [t2, t3, t4] = *theta;
        Matrix2x3::from_rows(&[
            RowVector3::new(
                -self.input * t2.sin(),
                -self.coupler * t3.sin(),
                self.output * t4.sin(),
            ),
            RowVector3::new(
                self.input * t2.cos(),
                self.coupler * t3.cos(),
                -self.output * t4.cos(),
            ),
        ])
    }

    /// Rates of the passive joints per unit input rate, (dθ₃/dθ₂, dθ₄/dθ₂), from the loop
    /// closure differentiated and projected on the coupler and output directions:
    /// `dθ₄/dθ₂ = a sin(θ₃ − θ₂) / (c sin(θ₃ − θ₄))`,
    /// `dθ₃/dθ₂ = −a sin(θ₄ − θ₂) / (b sin(θ₄ − θ₃))`.
    /// An error at an actuator singularity (coupler and output aligned, sin(θ₃ − θ₄) = 0).
    pub fn jacobian(&self, theta_input: f64, asm: &Assembly) -> Result<(f64, f64)> {
        let (t2, t3, t4) = (theta_input, asm.theta_coupler, asm.theta_output);
        let s34 = (t3 - t4).sin();
        if !(s34.abs() > 1e-12) {
            return Err(MrError::invalid(
                "theta",
                "actuator singularity: the coupler and the output link are aligned, the output rate is undetermined",
            ));
        }
        let d4 = self.input * (t3 - t2).sin() / (self.output * s34);
        let d3 = -self.input * (t4 - t2).sin() / (self.coupler * (t4 - t3).sin());
        Ok((d3, d4))
    }

    /// Singularity classification (book section 7.4) of the configuration θ = (θ₂, θ₃, θ₄)
    /// with θ₂ actuated and the output angle θ₄ as the end effector: configuration-space
    /// singular when all links are parallel (rank H < 2), actuator singular when the coupler
    /// and the output are aligned, end-effector singular when the crank and the coupler are
    /// aligned (the output at a limit position).
    pub fn singularity(&self, theta: &[f64; 3], tol: f64) -> Result<Singularity> {
        check_finite(theta, "theta")?;
        let h = self.constraint_jacobian(theta);
        let h_a = DMatrix::from_fn(2, 1, |r, _| h[(r, 0)]);
        let h_p = DMatrix::from_fn(2, 2, |r, c| h[(r, c + 1)]);
        let e = DMatrix::from_row_slice(1, 3, &[0.0, 0.0, 1.0]);
        classify(&h_a, &h_p, &e, tol, "theta")
    }
}
