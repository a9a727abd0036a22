//! Bindings of `mrkit::lie` (book chapter 3): batched over leading axes.

use mrkit::lie::{se3, so3};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::{array, map_batch, mat, put};

const VEC3: &str = "(..., 3) vectors";
const MAT3: &str = "(..., 3, 3) matrices";
const VEC6: &str = "(..., 6) twists (omega, v)";
const MAT4: &str = "(..., 4, 4) matrices";

#[pyfunction]
fn so3_exp<'py>(
    py: Python<'py>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(omega, "omega")?;
    map_batch(py, &x, &[3], VEC3, &[3, 3], |i, o| {
        put(&so3::exp(&mat::<3, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_log<'py>(py: Python<'py>, r: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(r, "R")?;
    map_batch(py, &x, &[3, 3], MAT3, &[3], |i, o| {
        put(&so3::log(&mat::<3, 3>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_exp<'py>(
    py: Python<'py>,
    twist: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(twist, "V")?;
    map_batch(py, &x, &[6], VEC6, &[4, 4], |i, o| {
        put(&se3::exp(&mat::<6, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_log<'py>(py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(t, "T")?;
    map_batch(py, &x, &[4, 4], MAT4, &[6], |i, o| {
        put(&se3::log(&mat::<4, 4>(i)), o);
        Ok(())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(so3_exp, m)?)?;
    m.add_function(wrap_pyfunction!(so3_log, m)?)?;
    m.add_function(wrap_pyfunction!(se3_exp, m)?)?;
    m.add_function(wrap_pyfunction!(se3_log, m)?)?;
    Ok(())
}
