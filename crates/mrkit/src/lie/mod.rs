//! Lie groups of rigid-body motion (book chapter 3): SO(3) rotations and SE(3) transforms.
pub mod se3;
pub mod so3;
