//! The drop-in's chapters 4 to 6 (`mrkit.modern_robotics`: FKinSpace, FKinBody, JacobianSpace,
//! JacobianBody, IKinBody, IKinSpace) on the reference's raw matrices.

use mrkit::kinematics::{fk, ik, jacobian};
use nalgebra::Vector6;
use pyo3::prelude::*;

use crate::batch::Arr;
use crate::chain::{screw_columns, transform};
use crate::convert::{array, fmt_shape, new_array, put};
use crate::errors::{arg_error, py_result, shape_error};

use crate::kinematics::*;

// ---- raw-matrix functions behind the drop-in ----

fn raw_theta(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    n: usize,
    screws: &str,
) -> PyResult<Vec<f64>> {
    let a = array(obj, name)?;
    let s = a.shape();
    if s != [n] {
        return Err(shape_error(
            name,
            format!("({n},) joint values, one per column of {screws}"),
            fmt_shape(&s),
        ));
    }
    Ok(a.data()?.to_vec())
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_fkin_space<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    Slist: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let m = transform(M, "M")?;
    let s = screw_columns(Slist, "Slist")?;
    let th = raw_theta(thetalist, "thetalist", s.len(), "Slist")?;
    let mut o = vec![0.0; 16];
    put(&fk::fk_space_raw(&m, &s, &th), &mut o);
    new_array(py, o, &[4, 4])
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_fkin_body<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
    Blist: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let m = transform(M, "M")?;
    let b = screw_columns(Blist, "Blist")?;
    let th = raw_theta(thetalist, "thetalist", b.len(), "Blist")?;
    let mut o = vec![0.0; 16];
    put(&fk::fk_body_raw(&m, &b, &th), &mut o);
    new_array(py, o, &[4, 4])
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_jacobian_space<'py>(
    py: Python<'py>,
    Slist: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let s = screw_columns(Slist, "Slist")?;
    let th = raw_theta(thetalist, "thetalist", s.len(), "Slist")?;
    let mut cols = vec![Vector6::zeros(); s.len()];
    jacobian::jacobian_space_raw(&s, &th, &mut cols);
    let mut o = vec![0.0; 6 * s.len()];
    write_columns(&cols, &mut o);
    new_array(py, o, &[6, s.len()])
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_jacobian_body<'py>(
    py: Python<'py>,
    Blist: &Bound<'py, PyAny>,
    thetalist: &Bound<'py, PyAny>,
) -> PyResult<Arr<'py>> {
    let b = screw_columns(Blist, "Blist")?;
    let th = raw_theta(thetalist, "thetalist", b.len(), "Blist")?;
    let mut cols = vec![Vector6::zeros(); b.len()];
    jacobian::jacobian_body_raw(&b, &th, &mut cols);
    let mut o = vec![0.0; 6 * b.len()];
    write_columns(&cols, &mut o);
    new_array(py, o, &[6, b.len()])
}

fn tol_arg(x: f64, name: &str) -> PyResult<f64> {
    if x.is_nan() {
        return Err(arg_error(name, "expected a tolerance, got NaN"));
    }
    Ok(x)
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_ikin_body<'py>(
    py: Python<'py>,
    Blist: &Bound<'py, PyAny>,
    M: &Bound<'py, PyAny>,
    T: &Bound<'py, PyAny>,
    thetalist0: &Bound<'py, PyAny>,
    eomg: f64,
    ev: f64,
) -> PyResult<(Arr<'py>, bool)> {
    let b = screw_columns(Blist, "Blist")?;
    let m = transform(M, "M")?;
    let t = transform(T, "T")?;
    let th = raw_theta(thetalist0, "thetalist0", b.len(), "Blist")?;
    let (eomg, ev) = (tol_arg(eomg, "eomg")?, tol_arg(ev, "ev")?);
    let (theta, ok) = py_result(ik::ik_mr_body(&b, &m, &t, &th, eomg, ev))?;
    let n = theta.len();
    Ok((new_array(py, theta, &[n])?, ok))
}

#[pyfunction]
#[allow(non_snake_case)]
fn mr_ikin_space<'py>(
    py: Python<'py>,
    Slist: &Bound<'py, PyAny>,
    M: &Bound<'py, PyAny>,
    T: &Bound<'py, PyAny>,
    thetalist0: &Bound<'py, PyAny>,
    eomg: f64,
    ev: f64,
) -> PyResult<(Arr<'py>, bool)> {
    let s = screw_columns(Slist, "Slist")?;
    let m = transform(M, "M")?;
    let t = transform(T, "T")?;
    let th = raw_theta(thetalist0, "thetalist0", s.len(), "Slist")?;
    let (eomg, ev) = (tol_arg(eomg, "eomg")?, tol_arg(ev, "ev")?);
    let (theta, ok) = py_result(ik::ik_mr_space(&s, &m, &t, &th, eomg, ev))?;
    let n = theta.len();
    Ok((new_array(py, theta, &[n])?, ok))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mr_fkin_space, m)?)?;
    m.add_function(wrap_pyfunction!(mr_fkin_body, m)?)?;
    m.add_function(wrap_pyfunction!(mr_jacobian_space, m)?)?;
    m.add_function(wrap_pyfunction!(mr_jacobian_body, m)?)?;
    m.add_function(wrap_pyfunction!(mr_ikin_body, m)?)?;
    m.add_function(wrap_pyfunction!(mr_ikin_space, m)?)?;
    Ok(())
}
