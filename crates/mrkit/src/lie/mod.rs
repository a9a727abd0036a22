//! Lie groups of rigid-body motion (book chapter 3): SO(3) rotations and SE(3) transforms.
//!
//! | item | what | book |
//! |---|---|---|
//! | [`LieGroup`] | the one vocabulary: identity, exp, log, inverse, compose, act, adjoint | ch. 3 |
//! | [`So3`], [`so3`] | rotations: the type, and the 3×3-matrix API (Rodrigues, log, projection) | 3.2 |
//! | [`Se3`] | rigid transforms (R, p): act on twists, coact on wrenches, inertia congruence, unit-screw exp | 3.3, 8.2 |
//! | [`se3`] | the 4×4-matrix API, the algebra se(3) (hat, vee, bracket, dual bracket), checks | 3.3, 8.2 |
//!
//! Every formula is written once: the matrix functions of [`se3`] are [`Se3`]'s methods through
//! `from_matrix`/`to_matrix`, [`So3`] is the [`LieGroup`] face of [`so3`]'s functions.
pub mod group;
pub mod se3;
pub mod so3;
pub mod transform;

pub use group::LieGroup;
pub use so3::So3;
pub use transform::Se3;
