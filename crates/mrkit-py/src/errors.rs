//! The one place where core errors become Python exceptions.

use mrkit::MrError;
use pyo3::PyErr;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

pyo3::import_exception!(numpy.linalg, LinAlgError);

/// Map a core error to a Python exception: invalid input is `ValueError`, a computation that
/// cannot proceed (a diverged simulation, a singular system) is `RuntimeError`, a singular mass
/// matrix of the user's model is `numpy.linalg.LinAlgError` (a `ValueError` subclass).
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
