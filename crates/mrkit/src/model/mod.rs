//! The constant description of a robot (Pinocchio's Model): [`OpenChain`].
pub mod chain;
pub mod urdf;
pub mod urdf_xml;

pub use chain::{Joint, JointType, LinkInertias, OpenChain};
