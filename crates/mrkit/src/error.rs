//! The one error type of the core. Every validation point returns `Result<_, MrError>`; the Python
//! bindings map each variant to a Python exception in one place (`mrkit-py/src/errors.rs`).

use std::fmt;

/// Errors raised on invalid user input. Messages name the offending argument and what was expected.
#[derive(Debug, Clone, PartialEq)]
pub enum MrError {
    /// An argument has the wrong shape or length.
    Shape {
        arg: String,
        expected: String,
        got: String,
    },
    /// An argument holds NaN or infinite entries.
    NonFinite { arg: String },
    /// A matrix that must be a rotation (or transform) is farther from SO(3) (SE(3)) than allowed.
    NotInGroup {
        arg: String,
        group: &'static str,
        distance: f64,
    },
    /// Any other invalid value (a negative mass, lower > upper limits, an unknown method, ...).
    Invalid { arg: String, msg: String },
    /// A well-formed problem with no solution: limits that a time scaling cannot respect, a
    /// target no configuration reaches, contacts that admit no grasp. The message says where.
    Infeasible { arg: String, msg: String },
    /// A computation cannot proceed (a singular matrix, a diverged simulation, ...).
    Numerical { msg: String },
    /// The model's mass matrix is singular: the bodies beyond `joint` (0-based) carry no
    /// inertia about its axis (a property of the input model: Python's `LinAlgError`).
    SingularMassMatrix { joint: usize, msg: String },
}

impl MrError {
    pub fn shape(arg: &str, expected: impl Into<String>, got: impl Into<String>) -> Self {
        MrError::Shape {
            arg: arg.to_string(),
            expected: expected.into(),
            got: got.into(),
        }
    }
    pub fn non_finite(arg: &str) -> Self {
        MrError::NonFinite {
            arg: arg.to_string(),
        }
    }
    pub fn invalid(arg: &str, msg: impl Into<String>) -> Self {
        MrError::Invalid {
            arg: arg.to_string(),
            msg: msg.into(),
        }
    }
    pub fn infeasible(arg: &str, msg: impl Into<String>) -> Self {
        MrError::Infeasible {
            arg: arg.to_string(),
            msg: msg.into(),
        }
    }
    pub fn numerical(msg: impl Into<String>) -> Self {
        MrError::Numerical { msg: msg.into() }
    }
}

impl fmt::Display for MrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MrError::Shape { arg, expected, got } => {
                write!(f, "{arg}: expected {expected}, got {got}")
            }
            MrError::NonFinite { arg } => write!(f, "{arg}: contains NaN or infinite entries"),
            MrError::NotInGroup {
                arg,
                group,
                distance,
            } if distance.is_infinite() => write!(
                f,
                "{arg}: not an element of {group}: the rotation has determinant <= 0 (a \
                 reflection or a singular matrix)"
            ),
            MrError::NotInGroup {
                arg,
                group,
                distance,
            } => write!(
                f,
                "{arg}: not an element of {group} (distance {distance:.3e} exceeds the tolerance)"
            ),
            MrError::Invalid { arg, msg } | MrError::Infeasible { arg, msg } => {
                write!(f, "{arg}: {msg}")
            }
            MrError::Numerical { msg } | MrError::SingularMassMatrix { msg, .. } => {
                write!(f, "{msg}")
            }
        }
    }
}

impl std::error::Error for MrError {}

pub type Result<T> = std::result::Result<T, MrError>;
