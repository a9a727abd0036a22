//! The drop-in's chapter 3 (`mrkit.modern_robotics`: RotInv ... Normalize): exact-shape
//! single-element functions under the reference's names and argument names, returning the
//! reference's shapes with as little per-call work as possible. They compute with the matrix as
//! given, like the reference, and refuse only what is clearly not a pose (`mrkit::compat::pose`:
//! a determinant <= 0, or farther from SO(3) than any rotation typed with 2 decimals); the
//! matrix logarithms are the reference's formulas (`mrkit::compat::log`).
#![allow(non_snake_case)]

use mrkit::compat;
use mrkit::lie::{se3, so3};
use mrkit::{MrError, tol};
use nalgebra::{Matrix3, Matrix4, SMatrix, Vector3};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArray};
use pyo3::prelude::*;
use pyo3::types::{PyFloat, PyInt, PyTuple};

use crate::convert::{VecLayout, array, empty, fmt_shape, new_array, type_name, vector_or_column};
use crate::errors::{internal, py_result, to_py, type_error, value_error};

use crate::lie::{out, read};

const R33: &str = "a (3, 3) rotation matrix";
const M33: &str = "a (3, 3) matrix";
const T44: &str = "a (4, 4) transform";
const M44: &str = "a (4, 4) matrix";
const V3: &str = "a 3-vector (3,)";
const V6: &str = "a 6-vector (6,)";

/// A drop-in rotation argument, used as given (see `mrkit::compat::pose`).
fn rotation(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix3<f64>> {
    let r = read::<3, 3>(obj, name, R33)?;
    py_result(compat::pose::check_rotation(&r, name))?;
    Ok(r)
}

/// A drop-in transform argument, used as given (see `mrkit::compat::pose`).
fn transform(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    let t = read::<4, 4>(obj, name, T44)?;
    py_result(compat::pose::check_transform(&t, name))?;
    Ok(t)
}

/// An R-vector in the caller's layout (see [`VecLayout`]).
fn out_vec<'py, const R: usize>(
    py: Python<'py>,
    v: &SMatrix<f64, R, 1>,
    layout: VecLayout,
) -> PyResult<Bound<'py, PyAny>> {
    if layout == VecLayout::Flat {
        return Ok(out(py, v));
    }
    Ok(new_array(py, v.as_slice().to_vec(), &layout.shape(R))?.into_any())
}

/// Inverse ``R^T`` of a rotation matrix.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.RotInv([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
/// array([[0., 1., 0.],
///        [0., 0., 1.],
///        [1., 0., 0.]])
#[pyfunction(name = "RotInv")]
fn mr_rot_inv<'py>(py: Python<'py>, R: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &rotation(R, "R")?.transpose()))
}

/// The 3x3 skew-symmetric matrix ``[omg]`` of a 3-vector.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.VecToso3([1, 2, 3])
/// array([[ 0., -3.,  2.],
///        [ 3.,  0., -1.],
///        [-2.,  1.,  0.]])
#[pyfunction(name = "VecToso3")]
fn mr_vec_to_so3<'py>(py: Python<'py>, omg: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &so3::hat(&read::<3, 1>(omg, "omg", V3)?)))
}

/// The 3-vector of a 3x3 skew-symmetric matrix.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.so3ToVec([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
/// array([1., 2., 3.])
#[pyfunction(name = "so3ToVec")]
fn mr_so3_to_vec<'py>(py: Python<'py>, so3mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let m = read::<3, 3>(so3mat, "so3mat", "a (3, 3) skew-symmetric matrix")?;
    py_result(so3::check_algebra(&m, "so3mat"))?;
    Ok(out(py, &so3::vee(&m)))
}

/// ``(omghat, theta)`` of exponential coordinates ``omghat * theta``; ``omghat`` has the
/// layout of ``expc3`` ((3,), (3, 1) or (1, 3)), as in the reference.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.AxisAng3([1, 2, 3])
/// (array([0.26726124, 0.53452248, 0.80178373]), 3.7416573867739413)
#[pyfunction(name = "AxisAng3")]
fn mr_axis_ang3<'py>(py: Python<'py>, expc3: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
    let what = "a 3-vector (3,), (3, 1) or (1, 3)";
    let (v, layout) = vector_or_column::<3>(expc3, "expc3", what, true)?;
    let (a, t) = so3::axis_angle(&v);
    PyTuple::new(
        py,
        [out_vec(py, &a, layout)?, t.into_pyobject(py)?.into_any()],
    )
}

/// Rotation ``exp(so3mat)`` of an so(3) matrix (Rodrigues' formula, exact for all angles).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.MatrixExp3([[0, -3, 2], [3, 0, -1], [-2, 1, 0]])
/// array([[-0.69492056,  0.71352099,  0.08929286],
///        [-0.19200697, -0.30378504,  0.93319235],
///        [ 0.69297817,  0.6313497 ,  0.34810748]])
#[pyfunction(name = "MatrixExp3")]
fn mr_matrix_exp3<'py>(py: Python<'py>, so3mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let m = read::<3, 3>(so3mat, "so3mat", "a (3, 3) skew-symmetric matrix")?;
    py_result(so3::check_algebra(&m, "so3mat"))?;
    Ok(out(py, &so3::exp(&so3::vee(&m))))
}

/// The so(3) matrix logarithm ``[omghat] theta``, ``theta`` in ``[0, pi]``.
///
/// Computed as the reference computes it, on the matrix as given (``theta = arccos((tr R - 1)/2)``,
/// ``[omghat] theta = theta / (2 sin theta) (R - R^T)``), so rotations typed with a few decimals
/// give the reference's numbers; within 0.045 rad of a half turn, and for exact rotations below
/// 1e-7 rad (which the reference returns as zero), the exact logarithm instead.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.MatrixLog3([[0, 0, 1], [1, 0, 0], [0, 1, 0]])
/// array([[ 0.        , -1.20919958,  1.20919958],
///        [ 1.20919958,  0.        , -1.20919958],
///        [-1.20919958,  1.20919958,  0.        ]])
#[pyfunction(name = "MatrixLog3")]
fn mr_matrix_log3<'py>(py: Python<'py>, R: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &so3::hat(&compat::log::log3(&rotation(R, "R")?))))
}

/// The 4x4 transform ``[[R, p], [0, 1]]``; ``p`` may be a (3,) vector or a (3, 1) column.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.RpToTrans([[1, 0, 0], [0, 0, -1], [0, 1, 0]], [1, 2, 5])
/// array([[ 1.,  0.,  0.,  1.],
///        [ 0.,  0., -1.,  2.],
///        [ 0.,  1.,  0.,  5.],
///        [ 0.,  0.,  0.,  1.]])
#[pyfunction(name = "RpToTrans")]
fn mr_rp_to_trans<'py>(
    py: Python<'py>,
    R: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let r = rotation(R, "R")?;
    let (pv, _) = vector_or_column::<3>(p, "p", "a 3-vector (3,) or a (3, 1) column", false)?;
    Ok(out(py, &se3::from_rp(&r, &pv)))
}

/// ``(R, p)`` of a transform.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> R, p = mr.TransToRp([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])
/// >>> p
/// array([0., 0., 3.])
#[pyfunction(name = "TransToRp")]
fn mr_trans_to_rp<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
    let (r, p) = se3::to_rp(&transform(T, "T")?);
    PyTuple::new(py, [out(py, &r), out(py, &p)])
}

/// ``T^-1 = [[R^T, -R^T p], [0, 1]]``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.TransInv([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]) + 0.0
/// array([[ 1.,  0.,  0.,  0.],
///        [ 0.,  0.,  1., -3.],
///        [ 0., -1.,  0.,  0.],
///        [ 0.,  0.,  0.,  1.]])
#[pyfunction(name = "TransInv")]
fn mr_trans_inv<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::inverse(&transform(T, "T")?)))
}

/// The 4x4 se(3) matrix of a twist ``V = (omega, v)``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.VecTose3([1, 2, 3, 4, 5, 6])
/// array([[ 0., -3.,  2.,  4.],
///        [ 3.,  0., -1.,  5.],
///        [-2.,  1.,  0.,  6.],
///        [ 0.,  0.,  0.,  0.]])
#[pyfunction(name = "VecTose3")]
fn mr_vec_to_se3<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::hat(&read::<6, 1>(V, "V", V6)?)))
}

/// The twist ``(omega, v)`` of a 4x4 se(3) matrix.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.se3ToVec([[0, -3, 2, 4], [3, 0, -1, 5], [-2, 1, 0, 6], [0, 0, 0, 0]])
/// array([1., 2., 3., 4., 5., 6.])
#[pyfunction(name = "se3ToVec")]
fn mr_se3_to_vec<'py>(py: Python<'py>, se3mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let m = read::<4, 4>(se3mat, "se3mat", "a (4, 4) se(3) matrix")?;
    py_result(se3::check_algebra(&m, "se3mat"))?;
    Ok(out(py, &se3::vee(&m)))
}

/// The 6x6 adjoint ``[[R, 0], [[p] R, R]]`` of a transform.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.Adjoint([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]])
/// array([[ 1.,  0.,  0.,  0.,  0.,  0.],
///        [ 0.,  0., -1.,  0.,  0.,  0.],
///        [ 0.,  1.,  0.,  0.,  0.,  0.],
///        [ 0.,  0.,  3.,  1.,  0.,  0.],
///        [ 3.,  0.,  0.,  0.,  0., -1.],
///        [ 0.,  0.,  0.,  0.,  1.,  0.]])
#[pyfunction(name = "Adjoint")]
fn mr_adjoint<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::adjoint(&transform(T, "T")?)))
}

/// Screw axis ``(s, q x s + h s)`` through ``q`` along ``s`` with pitch ``h``.
///
/// As in the reference, ``s`` is used as given (pass a unit vector for a normalized axis).
/// ``h = inf`` gives the pure translation ``(0, s)`` (the reference returns inf/NaN entries).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.ScrewToAxis([3, 0, 0], [0, 0, 1], 2)
/// array([ 0.,  0.,  1.,  0., -3.,  2.])
#[pyfunction(name = "ScrewToAxis")]
fn mr_screw_to_axis<'py>(
    py: Python<'py>,
    q: &Bound<'py, PyAny>,
    s: &Bound<'py, PyAny>,
    h: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    let qv = read::<3, 1>(q, "q", V3)?;
    let sv = read::<3, 1>(s, "s", V3)?;
    let hv = pitch(h)?;
    let v = if hv.is_infinite() {
        se3::join(&Vector3::zeros(), &(sv * hv.signum()))
    } else {
        se3::join(&sv, &(qv.cross(&sv) + sv * hv))
    };
    Ok(out(py, &v))
}

/// A real scalar pitch: finite or ±inf; NaN, complex and non-numbers are rejected.
pub(crate) fn pitch(h: &Bound<'_, PyAny>) -> PyResult<f64> {
    // Fast path: a Python float (or NumPy float64, a float subclass), read directly; the general
    // path below probes for a `dtype` attribute, which costs an AttributeError on plain floats.
    if let Ok(f) = h.cast::<PyFloat>() {
        let v = f.value();
        if v.is_nan() {
            return Err(to_py(MrError::invalid("h", "the pitch is NaN")));
        }
        return Ok(v);
    }
    if h.is_exact_instance_of::<PyInt>() {
        return h.extract::<f64>().map_err(|_| {
            type_error(format!(
                "h: expected a real scalar pitch, got {}",
                type_name(h)
            ))
        });
    }
    if h.cast::<PyUntypedArray>().is_ok() || h.hasattr("dtype").unwrap_or(false) {
        let a = array(h, "h")?;
        let s = a.shape();
        if !s.is_empty() {
            return Err(value_error(format!(
                "h: expected a scalar pitch, got shape {}",
                fmt_shape(&s)
            )));
        }
    }
    let v: f64 = h.extract().map_err(|_| {
        type_error(format!(
            "h: expected a real scalar pitch, got {}",
            type_name(h)
        ))
    })?;
    if v.is_nan() {
        return Err(to_py(MrError::invalid("h", "the pitch is NaN")));
    }
    Ok(v)
}

/// ``(S, theta)`` of exponential coordinates ``S theta``.
///
/// ``theta = |omega|`` whenever ``omega != 0`` (the reference switches to ``|v|`` below 1e-6).
/// ``S`` has the layout of ``expc6`` ((6,) or (6, 1)), as in the reference.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.AxisAng6([1, 0, 0, 1, 2, 3])
/// (array([1., 0., 0., 1., 2., 3.]), 1.0)
#[pyfunction(name = "AxisAng6")]
fn mr_axis_ang6<'py>(py: Python<'py>, expc6: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyTuple>> {
    let what = "a 6-vector (6,) or a (6, 1) column";
    let (v, layout) = vector_or_column::<6>(expc6, "expc6", what, false)?;
    let (s, t) = se3::axis_angle(&v);
    PyTuple::new(
        py,
        [out_vec(py, &s, layout)?, t.into_pyobject(py)?.into_any()],
    )
}

/// Transform ``exp(se3mat)`` of an se(3) matrix (exact for every angle).
///
/// Examples
/// --------
/// >>> import numpy as np, mrkit.modern_robotics as mr
/// >>> se3mat = [[0, 0, 0, 0], [0, 0, -1.57079632, 2.35619449],
/// ...           [0, 1.57079632, 0, 2.35619449], [0, 0, 0, 0]]
/// >>> np.round(mr.MatrixExp6(se3mat), 6) + 0.0
/// array([[ 1.,  0.,  0.,  0.],
///        [ 0.,  0., -1.,  0.],
///        [ 0.,  1.,  0.,  3.],
///        [ 0.,  0.,  0.,  1.]])
#[pyfunction(name = "MatrixExp6")]
fn mr_matrix_exp6<'py>(py: Python<'py>, se3mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    let m = read::<4, 4>(se3mat, "se3mat", "a (4, 4) se(3) matrix")?;
    py_result(se3::check_algebra(&m, "se3mat"))?;
    Ok(out(py, &se3::exp(&se3::vee(&m))))
}

/// The se(3) matrix logarithm of a transform, computed as the reference computes it on the
/// matrix as given (see ``MatrixLog3``), exact within 0.045 rad of ``theta = pi``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.MatrixLog6([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 3], [0, 0, 0, 1]]) + 0.0
/// array([[ 0.        ,  0.        ,  0.        ,  0.        ],
///        [ 0.        ,  0.        , -1.57079633,  2.35619449],
///        [ 0.        ,  1.57079633,  0.        ,  2.35619449],
///        [ 0.        ,  0.        ,  0.        ,  0.        ]])
#[pyfunction(name = "MatrixLog6")]
fn mr_matrix_log6<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::hat(&compat::log::log6(&transform(T, "T")?))))
}

/// The rotation nearest to ``mat`` (SVD; correct also when ``det(mat) < 0``).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.ProjectToSO3([[0.675, 0.150, 0.720], [0.370, 0.771, -0.511],
/// ...                  [-0.630, 0.619, 0.472]])
/// array([[ 0.67901136,  0.14894516,  0.71885945],
///        [ 0.37320708,  0.77319584, -0.51272279],
///        [-0.63218672,  0.61642804,  0.46942137]])
#[pyfunction(name = "ProjectToSO3")]
fn mr_project_to_so3<'py>(py: Python<'py>, mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &so3::project(&read::<3, 3>(mat, "mat", M33)?)))
}

/// The transform nearest to ``mat``: rotation block projected, last row ``(0, 0, 0, 1)``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.ProjectToSE3([[0.675, 0.150, 0.720, 1.2], [0.370, 0.771, -0.511, 5.4],
/// ...                  [-0.630, 0.619, 0.472, 3.6], [0.003, 0.002, 0.010, 0.9]])
/// array([[ 0.67901136,  0.14894516,  0.71885945,  1.2       ],
///        [ 0.37320708,  0.77319584, -0.51272279,  5.4       ],
///        [-0.63218672,  0.61642804,  0.46942137,  3.6       ],
///        [ 0.        ,  0.        ,  0.        ,  1.        ]])
#[pyfunction(name = "ProjectToSE3")]
fn mr_project_to_se3<'py>(py: Python<'py>, mat: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::project(&read::<4, 4>(mat, "mat", M44)?)))
}

/// The reference's sentinel for "not near SO(3)/SE(3)" (det ≤ 0).
const MR_FAR: f64 = 1e9;

/// The reference's measure ``||mat^T mat - I||_F`` (``1e9`` when ``det(mat) <= 0``).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.DistanceToSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]]), 5)
/// 0.08835
#[pyfunction(name = "DistanceToSO3")]
fn mr_distance_to_so3(mat: &Bound<'_, PyAny>) -> PyResult<f64> {
    let d = so3::orthogonality_defect(&read::<3, 3>(mat, "mat", M33)?);
    Ok(if d.is_finite() { d } else { MR_FAR })
}

/// The reference's measure ``||[[R^T R, 0], [last row]] - I||_F`` (``1e9`` if ``det R <= 0``).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.DistanceToSE3([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5],
/// ...                         [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]]), 6)
/// 0.134931
#[pyfunction(name = "DistanceToSE3")]
fn mr_distance_to_se3(mat: &Bound<'_, PyAny>) -> PyResult<f64> {
    let d = se3::orthogonality_defect(&read::<4, 4>(mat, "mat", M44)?);
    Ok(if d.is_finite() { d } else { MR_FAR })
}

/// Whether ``DistanceToSO3(mat) < 1e-3``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.TestIfSO3([[1.0, 0.0, 0.0], [0.0, 0.1, -0.95], [0.0, 1.0, 0.1]])
/// False
#[pyfunction(name = "TestIfSO3")]
fn mr_test_if_so3(mat: &Bound<'_, PyAny>) -> PyResult<bool> {
    Ok(so3::is_member(
        &read::<3, 3>(mat, "mat", M33)?,
        tol::GROUP_MEMBERSHIP,
    ))
}

/// Whether ``DistanceToSE3(mat) < 1e-3``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.TestIfSE3([[1.0, 0.0, 0.0, 1.2], [0.0, 0.1, -0.95, 1.5],
/// ...               [0.0, 1.0, 0.1, -0.9], [0.0, 0.0, 0.1, 0.98]])
/// False
#[pyfunction(name = "TestIfSE3")]
fn mr_test_if_se3(mat: &Bound<'_, PyAny>) -> PyResult<bool> {
    Ok(se3::is_member(
        &read::<4, 4>(mat, "mat", M44)?,
        tol::GROUP_MEMBERSHIP,
    ))
}

/// The 6x6 matrix ``[ad_V] = [[ [omega], 0 ], [ [v], [omega] ]]``.
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.ad([1, 2, 3, 4, 5, 6])
/// array([[ 0., -3.,  2.,  0.,  0.,  0.],
///        [ 3.,  0., -1.,  0.,  0.,  0.],
///        [-2.,  1.,  0.,  0.,  0.,  0.],
///        [ 0., -6.,  5.,  0., -3.,  2.],
///        [ 6.,  0., -4.,  3.,  0., -1.],
///        [-5.,  4.,  0., -2.,  1.,  0.]])
#[pyfunction(name = "ad")]
fn mr_ad<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    Ok(out(py, &se3::ad(&read::<6, 1>(V, "V", V6)?)))
}

/// ``V / ||V||`` (any shape). A zero vector raises ``ValueError`` (the reference returns NaN).
///
/// Examples
/// --------
/// >>> import mrkit.modern_robotics as mr
/// >>> mr.Normalize([1, 2, 3])
/// array([0.26726124, 0.53452248, 0.80178373])
#[pyfunction(name = "Normalize")]
fn mr_normalize<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = array(V, "V")?;
    let d = a.data()?;
    let m = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if !(m > 0.0) {
        return Err(to_py(MrError::invalid(
            "V",
            "cannot normalize a zero (or empty) vector",
        )));
    }
    let n = m * d.iter().map(|x| (x / m) * (x / m)).sum::<f64>().sqrt();
    // Written straight into a new NumPy array: no intermediate Rust buffer.
    let arr = empty(py, a.dims())?;
    // SAFETY: fresh C-contiguous array of the input's shape, not shared yet.
    let o = unsafe { arr.as_slice_mut() }.map_err(|_| internal("new array not contiguous"))?;
    for (o, x) in o.iter_mut().zip(d.iter()) {
        *o = x / n;
    }
    Ok(arr)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),* $(,)?) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        mr_rot_inv,
        mr_vec_to_so3,
        mr_so3_to_vec,
        mr_axis_ang3,
        mr_matrix_exp3,
        mr_matrix_log3,
        mr_rp_to_trans,
        mr_trans_to_rp,
        mr_trans_inv,
        mr_vec_to_se3,
        mr_se3_to_vec,
        mr_adjoint,
        mr_screw_to_axis,
        mr_axis_ang6,
        mr_matrix_exp6,
        mr_matrix_log6,
        mr_project_to_so3,
        mr_project_to_se3,
        mr_distance_to_so3,
        mr_distance_to_se3,
        mr_test_if_so3,
        mr_test_if_se3,
        mr_ad,
        mr_normalize,
    );
    Ok(())
}
