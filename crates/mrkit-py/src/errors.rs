//! The one place where errors become Python exceptions: core errors ([`to_py`]) and the
//! bindings' own argument errors ([`arg_error`], [`arg_type_error`], [`shape_error`],
//! [`internal`]). Messages name the user's argument first (`theta: expected (6,), got (7,)`)
//! and never repeat the exception's type name.

use mrkit::MrError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};

pyo3::import_exception!(numpy.linalg, LinAlgError);

/// Map a core error to a Python exception: invalid input is `ValueError`, a computation that
/// cannot proceed (a diverged simulation, a singular system, an iteration whose values
/// overflowed) is `RuntimeError`, a singular mass matrix of the user's model is
/// `numpy.linalg.LinAlgError` (a `ValueError` subclass).
pub fn to_py(e: MrError) -> PyErr {
    match e {
        MrError::Numerical { .. } => PyRuntimeError::new_err(e.to_string()),
        // numpy.linalg.LinAlgError is a ValueError: the model, not the computation, is at fault
        MrError::SingularMassMatrix { .. } => LinAlgError::new_err(e.to_string()),
        _ => PyValueError::new_err(e.to_string()),
    }
}

/// `?`-friendly conversion: `core_call().map_err(to_py)?` or `py_result(core_call())?`.
pub fn py_result<T>(r: mrkit::Result<T>) -> pyo3::PyResult<T> {
    r.map_err(to_py)
}

/// `ValueError("{arg}: {msg}")`: an invalid value of the argument `arg`.
pub fn arg_error(arg: &str, msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(format!("{arg}: {msg}"))
}

/// `ValueError(msg)` for a message that already names the argument (a core message with the
/// argument renamed to the caller's).
pub fn value_error(msg: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(msg.to_string())
}

/// `TypeError("{arg}: {msg}")`: an argument of the wrong type.
pub fn arg_type_error(arg: &str, msg: impl std::fmt::Display) -> PyErr {
    PyTypeError::new_err(format!("{arg}: {msg}"))
}

/// `ValueError("{arg}: expected {expected}, got {got}")`: an argument of the wrong shape.
pub fn shape_error(
    arg: &str,
    expected: impl std::fmt::Display,
    got: impl std::fmt::Display,
) -> PyErr {
    PyValueError::new_err(format!("{arg}: expected {expected}, got {got}"))
}

/// A broken internal invariant of the bindings (never the user's input): `RuntimeError`.
pub fn internal(msg: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("internal error in mrkit: {msg}"))
}
