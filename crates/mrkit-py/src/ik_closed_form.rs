//! Bindings of closed-form inverse kinematics (book section 6.1): `OpenChain.ik_all` and
//! `OpenChain.ik_closed_form`. The solvers live in `mrkit::kinematics::ik_closed_form`.

use mrkit::kinematics::ik_closed_form::{ClosedFormIk, ik_all_with};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::chain::PyOpenChain;
use crate::convert::{array, mat, new_array};
use crate::errors::{arg_error, py_result};

/// Nothing to register: the methods are on `OpenChain` (multiple `#[pymethods]`).
pub fn register(_m: &Bound<'_, PyModule>) -> PyResult<()> {
    Ok(())
}

#[pymethods]
impl PyOpenChain {
    /// The closed-form IK solver the chain admits ("spherical wrist", "three parallel axes"),
    /// or None.
    #[getter]
    fn ik_closed_form(&self) -> Option<&'static str> {
        ClosedFormIk::detect(&self.inner).ok().map(|s| s.describe())
    }

    /// Every distinct IK solution of a (4, 4) target as a (k, 6) array (k = 0: unreachable);
    /// (..., 4, 4) targets give nested lists of such arrays.
    #[pyo3(name = "ik_all")]
    fn ik_all_py<'py>(
        &self,
        py: Python<'py>,
        #[allow(non_snake_case)] T: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let a = array(T, "T")?;
        let batch = a.batch_shape(&[4, 4], "(..., 4, 4) transforms")?;
        let data = a.data()?;
        let solver = ClosedFormIk::detect(&self.inner)
            .map_err(|m| arg_error("chain", format!("no closed-form inverse kinematics: {m}")))?;
        let mut arrays = Vec::with_capacity(data.len() / 16);
        for chunk in data.chunks(16) {
            let sols = py_result(ik_all_with(&solver, &self.inner, &mat::<4, 4>(chunk)))?;
            let flat: Vec<f64> = sols.iter().flatten().copied().collect();
            arrays.push(new_array(py, flat, &[sols.len(), 6])?.into_any().unbind());
        }
        if batch.is_empty() {
            return Ok(arrays.pop().expect("one target"));
        }
        nest(py, arrays, &batch)
    }
}

/// Group a flat row-major list of objects into nested lists of shape `shape`.
fn nest(py: Python<'_>, items: Vec<Py<PyAny>>, shape: &[usize]) -> PyResult<Py<PyAny>> {
    if shape.len() == 1 {
        return Ok(PyList::new(py, items)?.into_any().unbind());
    }
    let step = items.len() / shape[0].max(1);
    let mut it = items.into_iter();
    let mut outer = Vec::with_capacity(shape[0]);
    for _ in 0..shape[0] {
        let chunk: Vec<Py<PyAny>> = it.by_ref().take(step).collect();
        outer.push(nest(py, chunk, &shape[1..])?);
    }
    Ok(PyList::new(py, outer)?.into_any().unbind())
}
