//! The vocabulary every Lie group of this crate speaks ([`So3`](super::So3),
//! [`Se3`](super::Se3)), after manif and jaxlie: one set of names, one property-test suite run
//! over every group (`tests/lie_properties.rs`).
//!
//! A group element X acts on its tangent space (the Lie algebra, as a vector ξ: ω for SO(3),
//! the twist (ω, v) for SE(3)) by the adjoint `Ad_X ξ = vee(X hat(ξ) X⁻¹)` (book eqs. 3.83,
//! 3.20); `exp` and `log` are the exponential map and its inverse on the injectivity ball
//! ‖ω‖ < π (book sections 3.2.3 and 3.3.3).

use nalgebra::Normed;
use std::fmt::Debug;
use std::ops::{Add, Mul, Neg, Sub};

/// A matrix Lie group with vector tangent space.
///
/// Identities (checked for every implementation by the group-generic property suite):
/// `exp(log X) = X`; `log(exp ξ) = ξ` for ‖ω‖ < π; `X ∘ X⁻¹ = identity`;
/// `(X ∘ Y) ∘ Z = X ∘ (Y ∘ Z)`; `X ∘ exp(ξ) ∘ X⁻¹ = exp(Ad_X ξ)`; `Ad_{XY} = Ad_X Ad_Y`;
/// `exp(aξ) ∘ exp(bξ) = exp((a + b)ξ)`.
pub trait LieGroup: Copy + Debug + Sized {
    /// Tangent vectors (elements of the Lie algebra in vector form).
    type Tangent: Copy
        + Debug
        + Add<Output = Self::Tangent>
        + Sub<Output = Self::Tangent>
        + Neg<Output = Self::Tangent>
        + Mul<f64, Output = Self::Tangent>
        + Normed<Norm = f64>;
    /// The group element as a square matrix (3×3 rotation, 4×4 homogeneous transform).
    type Matrix: Copy
        + Debug
        + Add<Output = Self::Matrix>
        + Sub<Output = Self::Matrix>
        + Mul<Output = Self::Matrix>
        + Mul<f64, Output = Self::Matrix>
        + Normed<Norm = f64>;
    /// The adjoint representation, a square matrix acting on tangent vectors.
    type Adjoint: Copy
        + Debug
        + Sub<Output = Self::Adjoint>
        + Mul<Output = Self::Adjoint>
        + Mul<Self::Tangent, Output = Self::Tangent>
        + Normed<Norm = f64>;

    /// The group's name, as in error messages ("SO(3)", "SE(3)").
    const NAME: &'static str;

    /// The identity element.
    fn identity() -> Self;
    /// The exponential map `exp(hat(ξ))`.
    fn exp(xi: &Self::Tangent) -> Self;
    /// The logarithm, the inverse of [`LieGroup::exp`] with rotation angle in [0, π].
    fn log(&self) -> Self::Tangent;
    /// The inverse element.
    fn inverse(&self) -> Self;
    /// The product `self ∘ other`.
    fn compose(&self, other: &Self) -> Self;
    /// `Ad_X ξ`, the adjoint action on a tangent vector, without forming the matrix.
    fn act(&self, xi: &Self::Tangent) -> Self::Tangent;
    /// The matrix `[Ad_X]` of the adjoint action.
    fn adjoint(&self) -> Self::Adjoint;
    /// The element as a matrix.
    fn to_matrix(&self) -> Self::Matrix;
    /// The element of a matrix (not checked: see the modules' `check`).
    fn from_matrix(m: &Self::Matrix) -> Self;
    /// `hat(ξ)`: the tangent vector as a matrix of the Lie algebra.
    fn hat(xi: &Self::Tangent) -> Self::Matrix;
    /// The reference library's distance from the group of the element's matrix (zero on the
    /// group; `so3::orthogonality_defect`, `se3::orthogonality_defect`).
    fn orthogonality_defect(&self) -> f64;
}
