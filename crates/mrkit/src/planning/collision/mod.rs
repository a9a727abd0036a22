//! Collision checking of a robot against a scene of obstacles (section 10.3), on parry.
//!
//! - [`Shape`]: spheres, boxes, capsules, cylinders, convex hulls and triangle meshes, each with
//!   a bounding sphere for the broad phase;
//! - [`Scene`]: obstacles with poses;
//! - [`RobotCollisionModel`]: shapes fixed to the bodies of an [`OpenChain`](crate::model::OpenChain),
//!   posed by the product of exponentials, with the pairs checked for self-collision;
//! - [`RobotChecker`]: a model in a scene at a resolution, the [`StateValidity`](super::StateValidity)
//!   of the planners.
//!
//! Every query first compares bounding spheres (centre distance against the sum of radii) and
//! calls parry's narrow phase only for pairs whose spheres overlap.

mod body_spheres;
mod checker;
mod hull_support;
mod motion_bound;
mod pose;
mod robot;
mod scene;
mod segment;
mod shape;

pub use checker::{Closest, PairKind, RobotChecker};
pub use robot::{RobotCollisionModel, RobotShape};
pub use scene::{Obstacle, Scene};
pub use shape::{Shape, ShapeKind};
