//! Bindings of `mrkit::spatial` (book chapter 3): screw axes, changes of frame of twists and
//! wrenches, power. Batched with broadcasting leading axes.
#![allow(non_snake_case)]

use mrkit::lie::se3;
use mrkit::spatial::{Twist, Wrench, screw_axis, screw_parameters};
use numpy::PyArrayDyn;
use pyo3::prelude::*;

use crate::convert::array;
use crate::convert::{map_batch, mat, put};
use crate::lie::map_broadcast;

const VEC3: &str = "(..., 3) vectors";
const VEC6T: &str = "(..., 6) twists (omega, v)";
const VEC6F: &str = "(..., 6) wrenches (m, f)";
const TRANS4: &str = "(..., 4, 4) transforms";

/// Screw axes `(s_hat, q x s_hat + h s_hat)`. Infinite pitches cannot cross the finiteness check,
/// so the Python wrapper passes `h` with infinities replaced by 0 and `translation` = ±1 where
/// the pitch is ±inf (0 elsewhere); all four broadcast over their leading axes.
#[pyfunction]
fn spatial_screw_axis<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    h: &Bound<'py, PyAny>,
    translation: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let qa = array(q, "q")?;
    let sa = array(s, "s")?;
    let ha = array(h, "h")?;
    let ta = array(translation, "h")?;
    map_broadcast(
        py,
        [&qa, &sa, &ha, &ta],
        [&[3], &[3], &[], &[]],
        [VEC3, VEC3, "scalar pitches", "scalar pitches"],
        &[6],
        |[qi, si, hi, ti], o| {
            let hh = if ti[0] != 0.0 {
                f64::INFINITY * ti[0]
            } else {
                hi[0]
            };
            put(&screw_axis(&mat::<3, 1>(qi), &mat::<3, 1>(si), hh)?, o);
            Ok(())
        },
    )
}

/// `(q, s_hat, h)` of screw axes as `(..., 7)`: q, s_hat, h (h = inf for translations).
#[pyfunction]
fn spatial_screw_parameters<'py>(
    py: Python<'py>,
    S: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(S, "S")?;
    map_batch(
        py,
        &x,
        &[6],
        "(..., 6) screw axes or twists",
        &[7],
        |i, o| {
            let (q, s, h) = screw_parameters(&mat::<6, 1>(i))?;
            o[..3].copy_from_slice(q.as_slice());
            o[3..6].copy_from_slice(s.as_slice());
            o[6] = h;
            Ok(())
        },
    )
}

#[pyfunction]
fn spatial_twist_change_frame<'py>(
    py: Python<'py>,
    T_ab: &Bound<'py, PyAny>,
    V_b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let t = array(T_ab, "T_ab")?;
    let v = array(V_b, "V_b")?;
    map_broadcast(
        py,
        [&t, &v],
        [&[4, 4], &[6]],
        [TRANS4, VEC6T],
        &[6],
        |[ti, vi], o| {
            let tm = mat::<4, 4>(ti);
            se3::check(&tm, "T_ab")?;
            put(
                &Twist::from_vector(&mat::<6, 1>(vi))
                    .change_frame(&tm)
                    .to_vector(),
                o,
            );
            Ok(())
        },
    )
}

#[pyfunction]
fn spatial_wrench_change_frame<'py>(
    py: Python<'py>,
    T_ab: &Bound<'py, PyAny>,
    F_b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let t = array(T_ab, "T_ab")?;
    let f = array(F_b, "F_b")?;
    map_broadcast(
        py,
        [&t, &f],
        [&[4, 4], &[6]],
        [TRANS4, VEC6F],
        &[6],
        |[ti, fi], o| {
            let tm = mat::<4, 4>(ti);
            se3::check(&tm, "T_ab")?;
            put(
                &Wrench::from_vector(&mat::<6, 1>(fi))
                    .change_frame(&tm)
                    .to_vector(),
                o,
            );
            Ok(())
        },
    )
}

#[pyfunction]
fn spatial_power<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
    F: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let v = array(V, "V")?;
    let f = array(F, "F")?;
    map_broadcast(
        py,
        [&v, &f],
        [&[6], &[6]],
        [VEC6T, VEC6F],
        &[],
        |[vi, fi], o| {
            o[0] =
                Twist::from_vector(&mat::<6, 1>(vi)).power(&Wrench::from_vector(&mat::<6, 1>(fi)));
            Ok(())
        },
    )
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(spatial_screw_axis, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_screw_parameters, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_twist_change_frame, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_wrench_change_frame, m)?)?;
    m.add_function(wrap_pyfunction!(spatial_power, m)?)?;
    Ok(())
}
