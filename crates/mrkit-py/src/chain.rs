//! The `OpenChain` Python class (`mrkit._core.OpenChain`, subclassed by `mrkit.OpenChain`).
//!
//! The pyclass wraps the core [`mrkit::model::OpenChain`] in `inner`. Methods live in several
//! `#[pymethods]` blocks (PyO3's `multiple-pymethods`), one per domain file: construction and
//! kinematics here and in `kinematics.rs`, dynamics in `dynamics.rs`, and so on.

use mrkit::model::OpenChain;
use nalgebra::{Matrix4, Matrix6, Vector6};
use pyo3::prelude::*;

use crate::convert::{array, mat};
use crate::errors::py_result;

#[pyclass(name = "OpenChain", module = "mrkit._core", subclass, frozen)]
pub struct PyOpenChain {
    pub inner: OpenChain,
}

/// Read a (6, n) screw list with the axes as columns.
pub fn screw_columns(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Vector6<f64>>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s.len() != 2 || s[0] != 6 {
        return Err(pyo3::exceptions::PyValueError::new_err(format!(
            "{name}: expected (6, n) with screw axes as columns, got {}",
            crate::convert::fmt_shape(&s)
        )));
    }
    let d = a.data()?;
    let n = s[1];
    Ok((0..n)
        .map(|j| Vector6::from_fn(|i, _| d[i * n + j]))
        .collect())
}

/// Read a (4, 4) transform.
pub fn transform(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    let a = array(obj, name)?;
    Ok(mat::<4, 4>(&a.exact(&[4, 4], "a (4, 4) transform")?))
}

/// Read a list of (4, 4) transforms given as an (k, 4, 4) array.
pub fn transforms(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Matrix4<f64>>> {
    let a = array(obj, name)?;
    a.batch_shape(&[4, 4], "(k, 4, 4) transforms")?;
    let d = a.data()?;
    Ok(d.chunks(16).map(mat::<4, 4>).collect())
}

/// Read a list of (6, 6) matrices given as an (k, 6, 6) array.
pub fn matrices6(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Vec<Matrix6<f64>>> {
    let a = array(obj, name)?;
    a.batch_shape(&[6, 6], "(k, 6, 6) spatial inertias")?;
    let d = a.data()?;
    Ok(d.chunks(36).map(mat::<6, 6>).collect())
}

#[pymethods]
impl PyOpenChain {
    /// Build from the reference's lists: M (4, 4), Slist (6, n) space screw axes as columns,
    /// optionally Mlist (n+1, 4, 4) and Glist (n, 6, 6).
    #[staticmethod]
    #[pyo3(signature = (M, Slist, Mlist=None, Glist=None))]
    #[allow(non_snake_case)]
    fn _from_mr(
        M: &Bound<'_, PyAny>,
        Slist: &Bound<'_, PyAny>,
        Mlist: Option<&Bound<'_, PyAny>>,
        Glist: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let mut chain = py_result(OpenChain::from_space(
            transform(M, "M")?,
            screw_columns(Slist, "Slist")?,
            false,
        ))?;
        match (Mlist, Glist) {
            (Some(ml), Some(gl)) => {
                chain = py_result(
                    chain.with_inertias(transforms(ml, "Mlist")?, matrices6(gl, "Glist")?),
                )?;
            }
            (None, None) => {}
            _ => {
                return Err(pyo3::exceptions::PyValueError::new_err(
                    "Mlist and Glist: give both (link frames and spatial inertias) or neither",
                ));
            }
        }
        Ok(PyOpenChain { inner: chain })
    }

    /// Number of joints.
    #[getter]
    fn dof(&self) -> usize {
        self.inner.dof()
    }
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyOpenChain>()?;
    Ok(())
}
