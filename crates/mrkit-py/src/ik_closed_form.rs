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
    /// The closed-form inverse kinematics the chain admits, detected from its space screw axes
    /// (tolerance 1e-9): ``"spherical wrist"`` (6R, axes 4, 5, 6 meeting in a point, Pieper's
    /// condition, book section 6.1.1), ``"three parallel axes"`` (6R, axes 2, 3, 4 parallel and
    /// axes 5, 6 meeting: the UR family), or None.
    ///
    /// Examples
    /// --------
    /// >>> from mrkit import robots
    /// >>> robots.ur5().ik_closed_form
    /// 'three parallel axes'
    /// >>> robots.wam7().ik_closed_form is None
    /// True
    #[getter]
    fn ik_closed_form(&self) -> Option<&'static str> {
        ClosedFormIk::detect(&self.inner).ok().map(|s| s.describe())
    }

    /// Every distinct solution θ of ``fk(θ) = T`` in closed form (book section 6.1).
    ///
    /// The Paden-Kahan subproblems on the space screw axes: for a spherical wrist the wrist
    /// centre ``p_w = T M⁻¹ w`` gives θ1..θ3, then ``e4 e5 e6 = (e1 e2 e3)⁻¹ T M⁻¹`` gives
    /// θ4..θ6; for three parallel axes θ1, θ5, θ6, θ2, θ3, θ4 in turn. Each solution reaches
    /// T to 1e-10 in every entry (after Newton steps when needed; failures are dropped), is
    /// wrapped into the joint limits (into (-pi, pi] when that fits, else the nearest 2π shift
    /// that fits; solutions with no fitting shift are dropped), and solutions equal modulo 2π
    /// are merged.
    ///
    /// Parameters
    /// ----------
    /// T : (4, 4) or (..., 4, 4) array
    ///     Target poses of {b} in {s}.
    ///
    /// Returns
    /// -------
    /// (k, 6) array for one target (k = 0 when T is unreachable, never an error), for a batch
    /// nested lists with the batch shape holding one (k, 6) array per target.
    ///
    /// Raises ValueError for a chain with no closed form (the reason named), non-finite T or a
    /// T that is not a rigid transform.
    ///
    /// Examples
    /// --------
    /// >>> import numpy as np
    /// >>> from mrkit import robots
    /// >>> ur5 = robots.ur5()
    /// >>> theta = np.array([0.1, -0.5, 0.9, 0.3, 1.2, -0.4])
    /// >>> sols = ur5.ik_all(ur5.fk(theta))
    /// >>> sols.shape
    /// (8, 6)
    /// >>> bool(np.abs(sols - theta).max(axis=1).min() < 1e-9)
    /// True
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
