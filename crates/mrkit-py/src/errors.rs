//! The one place where errors become Python exceptions: core errors ([`to_py`]) and the
//! bindings' own argument errors ([`arg_error`], [`arg_type_error`], [`shape_error`],
//! [`memory_error`], [`internal`], [`type_error`], [`value_error`]). Messages name the user's argument first
//! (`theta: expected (6,), got (7,)`) and never repeat the exception's type name.
//!
//! mrkit's own exception classes are created here, once, and exported as `mrkit.<Name>`:
//!
//! | class | base | raised for |
//! |---|---|---|
//! | `InvalidInputError` | `ValueError` | a value, shape or non-finite entry the function refuses |
//! | `InfeasibleError` | `ValueError` | a well-formed problem with no solution (limits a time scaling cannot respect) |
//! | `NumericalError` | `RuntimeError` | a computation that cannot proceed (a diverged simulation, an overflow) |
//! | `numpy.linalg.LinAlgError` | `ValueError` | a singular mass matrix of the user's model |
//!
//! `InfeasibleError` subclasses `ValueError`: the problem as posed (its limits, its target) has
//! no answer, a fault of the input that no retry of the computation fixes, as NumPy's
//! `LinAlgError` for a singular matrix; `RuntimeError` is kept for computations that fail on an
//! answerable problem. Wrong types stay `TypeError`, sizes beyond memory `MemoryError`.

use mrkit::MrError;
use pyo3::PyErr;
use pyo3::exceptions::{PyMemoryError, PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;

pyo3::import_exception!(numpy.linalg, LinAlgError);
pyo3::create_exception!(
    mrkit,
    InvalidInputError,
    PyValueError,
    "An argument mrkit refuses: a wrong shape, a NaN or infinite entry, a value out of range."
);
pyo3::create_exception!(
    mrkit,
    InfeasibleError,
    PyValueError,
    "A well-formed problem with no solution, e.g. limits no time scaling of the path respects."
);
pyo3::create_exception!(
    mrkit,
    NumericalError,
    PyRuntimeError,
    "A computation that cannot proceed: a diverged simulation, values that overflowed."
);

/// Add the exception classes to `mrkit._core`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InvalidInputError", py.get_type::<InvalidInputError>())?;
    m.add("InfeasibleError", py.get_type::<InfeasibleError>())?;
    m.add("NumericalError", py.get_type::<NumericalError>())?;
    Ok(())
}

/// Map a core error to its Python exception (the table above).
pub fn to_py(e: MrError) -> PyErr {
    match e {
        MrError::Numerical { .. } => NumericalError::new_err(e.to_string()),
        MrError::Infeasible { .. } => InfeasibleError::new_err(e.to_string()),
        // numpy.linalg.LinAlgError is a ValueError: the model, not the computation, is at fault
        MrError::SingularMassMatrix { .. } => LinAlgError::new_err(e.to_string()),
        MrError::Shape { .. }
        | MrError::NonFinite { .. }
        | MrError::NotInGroup { .. }
        | MrError::Invalid { .. } => InvalidInputError::new_err(e.to_string()),
    }
}

/// `?`-friendly conversion: `core_call().map_err(to_py)?` or `py_result(core_call())?`.
pub fn py_result<T>(r: mrkit::Result<T>) -> pyo3::PyResult<T> {
    r.map_err(to_py)
}

/// `InvalidInputError("{arg}: {msg}")`: an invalid value of the argument `arg`.
pub fn arg_error(arg: &str, msg: impl std::fmt::Display) -> PyErr {
    InvalidInputError::new_err(format!("{arg}: {msg}"))
}

/// `InvalidInputError(msg)` for a message that already names the argument (a core message with
/// the argument renamed to the caller's).
pub fn value_error(msg: impl std::fmt::Display) -> PyErr {
    InvalidInputError::new_err(msg.to_string())
}

/// `TypeError("{arg}: {msg}")`: an argument of the wrong type.
pub fn arg_type_error(arg: &str, msg: impl std::fmt::Display) -> PyErr {
    PyTypeError::new_err(format!("{arg}: {msg}"))
}

/// `TypeError(msg)` for a message that already names the argument.
pub fn type_error(msg: impl std::fmt::Display) -> PyErr {
    PyTypeError::new_err(msg.to_string())
}

/// `InvalidInputError("{arg}: expected {expected}, got {got}")`: an argument of the wrong shape.
pub fn shape_error(
    arg: &str,
    expected: impl std::fmt::Display,
    got: impl std::fmt::Display,
) -> PyErr {
    InvalidInputError::new_err(format!("{arg}: expected {expected}, got {got}"))
}

/// `MemoryError(msg)`: a result that cannot be allocated (the message names the size).
pub fn memory_error(msg: impl std::fmt::Display) -> PyErr {
    PyMemoryError::new_err(msg.to_string())
}

/// A broken internal invariant of the bindings (never the user's input): `RuntimeError`.
pub fn internal(msg: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("internal error in mrkit: {msg}"))
}
