//! The drop-in's chapter 9 (`mrkit.modern_robotics`: JointTrajectory, ScrewTrajectory,
//! CartesianTrajectory, CubicTimeScaling, QuinticTimeScaling).
//
// One binding per `mrkit.modern_robotics` function: the inputs are validated as the Python
// drop-in always did (same exception types and messages), the samples are computed in closed
// form, and the return value is built directly (no intermediate arrays, views or reshapes).

use mrkit::MrError;
use mrkit::trajectory::path::{CartesianPath, ScrewPath};
use mrkit::trajectory::time_scaling;
use nalgebra::Matrix4;
use numpy::npyffi::{self, NPY_TYPES, PY_ARRAY_API, npy_intp};
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::ffi;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyCapsule, PyFloat, PyInt, PyList};
use std::os::raw::c_int;

use crate::chain::transform;
use crate::convert::{array, put, real};
use crate::errors::{arg_error, memory_error, py_result, to_py};

use crate::numpy_alloc::{give_buffer, intp, new_uninit, take_buffer};

/// Fill the row-major (n, 4, 4) buffer `out` with the poses at s_0..s_{n−1} of a rest-to-rest
/// scaling, which is symmetric (s_{n−1−i} = 1 − s_i): pose i and pose n−1−i come as one pair.
fn fill_symmetric(
    out: &mut [f64],
    n: usize,
    s_at: impl Fn(usize) -> f64,
    pair: impl Fn(f64) -> (Matrix4<f64>, Matrix4<f64>),
    single: impl Fn(f64) -> Matrix4<f64>,
) {
    for i in 0..n / 2 {
        let (x, y) = pair(s_at(i));
        let j = n - 1 - i;
        put(&x, &mut out[16 * i..16 * i + 16]);
        put(&y, &mut out[16 * j..16 * j + 16]);
    }
    if n % 2 == 1 {
        let m = n / 2;
        put(&single(s_at(m)), &mut out[16 * m..16 * m + 16]);
    }
}

/// A Python list of `n` C-contiguous (4, 4) float64 arrays filled by `fill`, which receives
/// the row-major (n, 4, 4) buffer.
///
/// The poses are computed into one (n, 4, 4) buffer owned by a capsule, and each list entry is
/// a view of its own 16-number block with the capsule as base: no two entries share memory, so
/// writing into one never shows in another, and NumPy makes no per-pose data allocation (one
/// allocation per pose fewer than owning arrays: a quarter of the cost of building the list).
/// When the last view is gone the capsule hands the buffer back to [`POSE_POOL`].
fn pose_list<'py>(
    py: Python<'py>,
    n: usize,
    fill: impl FnOnce(&mut [f64]),
) -> PyResult<Bound<'py, PyList>> {
    let len = ffi::Py_ssize_t::try_from(n)
        .map_err(|_| memory_error(format!("N = {n} poses do not fit in memory")))?;
    let mut buf = take_buffer(
        n.checked_mul(16)
            .ok_or_else(|| memory_error(format!("N = {n} poses do not fit in memory")))?,
    )?;
    fill(&mut buf);
    // The heap block stays where it is when the Vec moves into the capsule.
    let base = buf.as_mut_ptr();
    let big = PyCapsule::new_with_value_and_destructor(py, buf, c"mrkit.pose_buffer", |v, _| {
        give_buffer(v)
    })?;
    // SAFETY: PyList_New returns a new reference or NULL with an exception set; its slots are
    // NULL until set, which list deallocation tolerates if an error stops the loop early.
    let list = unsafe { Bound::from_owned_ptr_or_err(py, ffi::PyList_New(len))? };
    // SAFETY: the NumPy array type object, looked up under the GIL.
    let array_type = unsafe { npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type) };
    for i in 0..n {
        // SAFETY: NumPy C-API calls under the GIL. The view covers block i of the capsule's
        // buffer (16 n numbers), which it keeps alive through its base reference
        // (PyArray_SetBaseObject steals the new reference to the capsule; on failure it has been
        // released and the view is freed with it).
        // PyArray_NewFromDescr steals the descriptor reference; PyList_SetItem steals the view.
        unsafe {
            let descr = PY_ARRAY_API.PyArray_DescrFromType(py, NPY_TYPES::NPY_DOUBLE as c_int);
            if descr.is_null() {
                return Err(PyErr::fetch(py));
            }
            let mut dims: [npy_intp; 2] = [4, 4];
            let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
                py,
                array_type,
                descr,
                2,
                dims.as_mut_ptr(),
                std::ptr::null_mut(),
                base.add(16 * i).cast(),
                npyffi::NPY_ARRAY_CARRAY,
                std::ptr::null_mut(),
            );
            let view = Bound::from_owned_ptr_or_err(py, ptr)?;
            let owner = big.clone().into_ptr();
            if PY_ARRAY_API.PyArray_SetBaseObject(py, ptr.cast(), owner) != 0 {
                return Err(PyErr::fetch(py));
            }
            if ffi::PyList_SetItem(list.as_ptr(), i as ffi::Py_ssize_t, view.into_ptr()) != 0 {
                return Err(PyErr::fetch(py));
            }
        }
    }
    // SAFETY: made by PyList_New above.
    Ok(unsafe { list.cast_into_unchecked() })
}

/// The number of points: an integer >= 2 (`int(N) == N`, booleans refused).
fn points(obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let bad = || -> PyResult<usize> {
        Err(arg_error(
            "N",
            format!(
                "expected an integer number of points >= 2, got {}",
                obj.repr()?
            ),
        ))
    };
    if obj.is_instance_of::<PyBool>() {
        return bad();
    }
    let int = if obj.is_exact_instance_of::<PyInt>() {
        obj.clone()
    } else {
        // `int(N)`: a wrong type stays a TypeError; inf (OverflowError) and NaN are refused
        // with the message of every other bad count.
        let i = match obj.py().get_type::<PyInt>().call1((obj,)) {
            Ok(i) => i,
            Err(e) if e.is_instance_of::<pyo3::exceptions::PyTypeError>(obj.py()) => return Err(e),
            Err(_) => return bad(),
        };
        if i.ne(obj)? {
            return bad();
        }
        i
    };
    match int.extract::<i64>() {
        Ok(n) if n >= 2 => usize::try_from(n).map_err(|_| too_many(&int)),
        Ok(_) => bad(),
        Err(_) if int.lt(2)? => bad(),
        Err(_) => Err(too_many(&int)),
    }
}

fn too_many(n: &Bound<'_, PyAny>) -> PyErr {
    arg_error(
        "N",
        format!(
            "{} points exceed the maximum array size",
            n.repr().map(|r| r.to_string()).unwrap_or_default()
        ),
    )
}

/// The time-scaling method: true for 3 (cubic), false for 5 (quintic), anything else refused.
fn cubic_method(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    if !obj.is_instance_of::<PyBool>() {
        if obj.is_exact_instance_of::<PyInt>() {
            match obj.extract::<i64>() {
                Ok(3) => return Ok(true),
                Ok(5) => return Ok(false),
                _ => {}
            }
        } else if obj.eq(3).unwrap_or(false) {
            // `unwrap_or`: a comparison that raises (an array's ambiguous truth value) is no
            // method number.
            return Ok(true);
        } else if obj.eq(5).unwrap_or(false) {
            return Ok(false);
        }
    }
    Err(arg_error(
        "method",
        format!(
            "expected 3 (cubic) or 5 (quintic) time scaling, got {} (the reference \
         modern_robotics treats any other value as quintic; mrkit refuses)",
            obj.repr()?
        ),
    ))
}

/// The samples s_i, i < n, of a cubic or quintic rest-to-rest scaling at t_i = i Tf/(N − 1),
/// i.e. at r_i = t_i/Tf = i/(N − 1), exactly 0 and 1 at the ends.
struct Scaling {
    n: usize,
    cubic: bool,
    h: f64,
}

impl Scaling {
    #[inline]
    fn s(&self, r: f64) -> f64 {
        if self.cubic {
            time_scaling::cubic_s(r)
        } else {
            time_scaling::quintic_s(r)
        }
    }

    /// s_i.
    #[inline]
    fn at(&self, i: usize) -> f64 {
        self.s(if i + 1 == self.n {
            1.0
        } else {
            i as f64 * self.h
        })
    }

    /// s_{i0}, s_{i0+1}, … into `out` (a loop the compiler vectorises).
    #[inline]
    fn fill(&self, i0: usize, out: &mut [f64]) {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.s((i0 + k) as f64 * self.h);
        }
        if i0 + out.len() == self.n {
            if let Some(o) = out.last_mut() {
                *o = 1.0;
            }
        }
    }
}

/// Validate (Tf, N, method) as the drop-in does (N, then method, then Tf).
fn samples(
    tf: &Bound<'_, PyAny>,
    n: &Bound<'_, PyAny>,
    method: &Bound<'_, PyAny>,
) -> PyResult<Scaling> {
    let n = points(n)?;
    let cubic = cubic_method(method)?;
    py_result(time_scaling::check_duration("Tf", real(tf, "Tf")?))?;
    Ok(Scaling {
        n,
        cubic,
        h: 1.0 / (n - 1) as f64,
    })
}

/// A shape as Python prints a tuple: `()`, `(6,)`, `(2, 3)`.
fn tuple_repr(s: &[usize]) -> String {
    match s {
        [] => "()".into(),
        [a] => format!("({a},)"),
        _ => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// `JointTrajectory`: the (N, n) array of `s_i θ_end + (1 − s_i) θ_start` (eq. 9.2).
#[pyfunction]
#[pyo3(signature = (thetastart, thetaend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_joint_trajectory<'py>(
    py: Python<'py>,
    thetastart: &Bound<'py, PyAny>,
    thetaend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    // NaN passes through, as in the reference (the samples are NaN too).
    let a = array(thetastart, "thetastart")?;
    let b = array(thetaend, "thetaend")?;
    if a.dims().len() != 1 || a.dims() != b.dims() {
        return Err(arg_error(
            "thetaend",
            format!(
                "expected the shape of thetastart {}, got {}",
                tuple_repr(a.dims()),
                tuple_repr(b.dims())
            ),
        ));
    }
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (a, b) = (a.data_raw()?, b.data_raw()?);
    let (a, b): (&[f64], &[f64]) = (&a, &b);
    let dof = a.len();
    // A sample count whose (N, n) array would hold more than 1e9 values (8 GB, and minutes to
    // fill) is refused before NumPy is asked for it.
    const MAX_VALUES: usize = 1_000_000_000;
    if n.checked_mul(dof.max(1)).is_none_or(|k| k > MAX_VALUES) {
        return Err(memory_error(format!(
            "N: {n} samples of {dof} joint values exceed the limit of {MAX_VALUES} values"
        )));
    }
    let out = new_uninit(py, &mut [intp(n)?, intp(dof)?])?;
    if dof > 0 {
        // SAFETY: a fresh C-contiguous (n, dof) array no one else has seen yet.
        let o = unsafe { std::slice::from_raw_parts_mut(out.data(), n * dof) };
        // The scaling first, 64 rows at a time, then the rows: keeping the polynomial out of
        // the row loop lets both loops vectorise.
        const ROWS: usize = 64;
        let mut sv = [0.0; ROWS];
        for (blk, rows) in o.chunks_mut(ROWS * dof).enumerate() {
            let sv = &mut sv[..rows.len() / dof];
            sc.fill(blk * ROWS, sv);
            for (row, &s) in rows.chunks_exact_mut(dof).zip(sv.iter()) {
                let c = 1.0 - s;
                for ((r, &x), &y) in row.iter_mut().zip(a).zip(b) {
                    *r = s * y + c * x;
                }
            }
        }
    }
    Ok(out)
}

/// A drop-in pose, used as given (`mrkit::compat::pose`: poses typed with 3 decimals pass).
fn dropin_pose(obj: &Bound<'_, PyAny>, name: &'static str) -> PyResult<Matrix4<f64>> {
    let t = transform(obj, name)?;
    py_result(mrkit::compat::pose::check_transform(&t, name))?;
    Ok(t)
}

/// `ScrewTrajectory`: the list of N poses `X_start exp([log(X_start⁻¹ X_end)] s_i)` (eq. 9.4).
#[pyfunction]
#[pyo3(signature = (Xstart, Xend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_screw_trajectory<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (x0, x1) = (dropin_pose(Xstart, "Xstart")?, dropin_pose(Xend, "Xend")?);
    let p = ScrewPath::reference_compatible(&x0, &x1);
    pose_list(py, n, |out| {
        fill_symmetric(out, n, |i| sc.at(i), |s| p.pose_pair(s), |s| p.pose(s))
    })
}

/// `CartesianTrajectory`: straight-line origin, constant-axis rotation (eqs. 9.5, 9.6).
#[pyfunction]
#[pyo3(signature = (Xstart, Xend, Tf, N, method))]
#[allow(non_snake_case)]
fn mr_cartesian_trajectory<'py>(
    py: Python<'py>,
    Xstart: &Bound<'py, PyAny>,
    Xend: &Bound<'py, PyAny>,
    Tf: &Bound<'py, PyAny>,
    N: &Bound<'py, PyAny>,
    method: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyList>> {
    let sc = samples(Tf, N, method)?;
    let n = sc.n;
    let (x0, x1) = (dropin_pose(Xstart, "Xstart")?, dropin_pose(Xend, "Xend")?);
    let p = CartesianPath::reference_compatible(&x0, &x1);
    pose_list(py, n, |out| {
        fill_symmetric(out, n, |i| sc.at(i), |s| p.pose_pair(s), |s| p.pose(s))
    })
}

/// s(t) of a rest-to-rest scaling `f` (in r = t/Tf, clamped to [0, 1]) at a number or an array.
fn scaling_at<'py>(
    py: Python<'py>,
    tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
    f: fn(f64) -> f64,
) -> PyResult<Bound<'py, PyAny>> {
    let tf = real(tf, "Tf")?;
    py_result(time_scaling::check_duration("Tf", tf))?;
    let scalar = if let Ok(x) = t.cast::<PyFloat>() {
        Some(x.value())
    } else if t.is_instance_of::<PyInt>() {
        t.extract::<f64>().ok()
    } else {
        None
    };
    if let Some(x) = scalar {
        if !x.is_finite() {
            return Err(to_py(MrError::non_finite("t")));
        }
        return Ok(PyFloat::new(py, f(x / tf)).into_any());
    }
    let x = array(t, "t")?;
    let shape = x.shape();
    let d = x.data()?;
    if shape.is_empty() {
        return Ok(PyFloat::new(py, f(d[0] / tf)).into_any());
    }
    let mut dims = shape
        .iter()
        .map(|&k| intp(k))
        .collect::<PyResult<Vec<_>>>()?;
    let out = new_uninit(py, &mut dims)?;
    // SAFETY: a fresh C-contiguous array with as many elements as `d`.
    let o = unsafe { std::slice::from_raw_parts_mut(out.data(), d.len()) };
    for (o, &x) in o.iter_mut().zip(d.iter()) {
        *o = f(x / tf);
    }
    Ok(out.into_any())
}

// The two scalings are exported as `mrkit.modern_robotics.CubicTimeScaling` and
// `QuinticTimeScaling` themselves (a Python wrapper would add a third to a call this short), so
// their docstrings below are the drop-in's, doctests included (run through `__test__` in
// python/mrkit/modern_robotics/_trajectory.py).

/// Path parameter ``s(t) = 3 (t/Tf)^2 - 2 (t/Tf)^3`` of a cubic rest-to-rest time scaling.
///
/// ``t`` may be a number (the result is a float) or an array (an array of its shape); it is
/// clamped to ``[0, Tf]`` (the reference extrapolates the polynomial).
///
/// Example Input:
///     Tf = 2
///     t = 0.6
/// Output:
///     0.216
///
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.CubicTimeScaling(2, 0.6), 12)
/// 0.216
#[pyfunction]
#[pyo3(name = "CubicTimeScaling", signature = (Tf, t))]
#[allow(non_snake_case)]
fn mr_cubic_time_scaling<'py>(
    py: Python<'py>,
    Tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    scaling_at(py, Tf, t, time_scaling::cubic_s)
}

/// Path parameter ``s(t) = 10 (t/Tf)^3 - 15 (t/Tf)^4 + 6 (t/Tf)^5`` of a quintic time scaling.
///
/// ``t`` may be a number (the result is a float) or an array (an array of its shape); it is
/// clamped to ``[0, Tf]`` (the reference extrapolates the polynomial).
///
/// Example Input:
///     Tf = 2
///     t = 0.6
/// Output:
///     0.16308
///
/// >>> import mrkit.modern_robotics as mr
/// >>> round(mr.QuinticTimeScaling(2, 0.6), 12)
/// 0.16308
#[pyfunction]
#[pyo3(name = "QuinticTimeScaling", signature = (Tf, t))]
#[allow(non_snake_case)]
fn mr_quintic_time_scaling<'py>(
    py: Python<'py>,
    Tf: &Bound<'py, PyAny>,
    t: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyAny>> {
    scaling_at(py, Tf, t, time_scaling::quintic_s)
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(mr_joint_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_screw_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_cartesian_trajectory, m)?)?;
    m.add_function(wrap_pyfunction!(mr_cubic_time_scaling, m)?)?;
    m.add_function(wrap_pyfunction!(mr_quintic_time_scaling, m)?)?;
    Ok(())
}
