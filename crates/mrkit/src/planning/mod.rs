//! Motion planning (book chapter 10): collision checking, configuration spaces, grid and
//! sampling planners, potential fields and path smoothing.
//!
//! The planners see a robot and its obstacles only through [`StateValidity`]: a configuration
//! is free or not, and a straight C-space segment is cut into enough steps that no point of
//! the robot moves more than the checker's resolution between two checks (section 10.3).
//!
//! - [`space`]: the C-space (joint limits, wrapped joints, distance, interpolation);
//! - [`nn`]: nearest neighbours (a k-d tree in the C-space metric);
//! - [`grid`]: A*, Dijkstra, wavefront and multi-resolution planners on occupancy grids;
//! - [`sampling`]: RRT, RRT-Connect, RRT*, PRM, PRM*;
//! - [`potential`]: potential fields; [`smoothing`]: shortcutting;
//! - [`worlds`]: simple exact checkers (point robots, a planar arm among polygons).

pub mod collision;
pub mod grid;
pub mod nn;
pub mod potential;
pub mod rng;
pub mod sampling;
pub mod smoothing;
pub mod space;
mod validity;
pub mod worlds;

pub use validity::StateValidity;
