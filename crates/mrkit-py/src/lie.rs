//! Bindings of `mrkit::lie` (book chapter 3): `so3_*` / `se3_*`, the idiomatic API, batched over
//! leading axes (`convert::map_batch`, or [`map_broadcast`] for several arguments with
//! broadcasting batch shapes). Every matrix that must be a rotation or transform is checked
//! against the reference's own membership test (1e-3, `so3::check` / `se3::check`). The drop-in's
//! chapter 3 is `mr_rigid_body.rs`.
#![allow(non_snake_case)]

use mrkit::lie::{se3, so3};
use nalgebra::SMatrix;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

use crate::convert::{ArrayArg, array, fixed, fmt_shape, map_batch, mat, new_array, put};
use crate::errors::{memory_error, to_py, value_error};
use crate::parallel::{Cost, detach, fill_chunks};

const VEC3: &str = "(..., 3) vectors";
const MAT3: &str = "(..., 3, 3) matrices";
const ROT3: &str = "(..., 3, 3) rotation matrices";
const VEC6: &str = "(..., 6) twists (omega, v)";
const MAT4: &str = "(..., 4, 4) matrices";
const TRANS4: &str = "(..., 4, 4) transforms";

/// Read exactly one `R×C` matrix (`C == 1`: a vector of shape `(R,)`), see [`fixed`].
#[inline]
pub(crate) fn read<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    what: &str,
) -> PyResult<SMatrix<f64, R, C>> {
    fixed::<R, C>(obj, name, what)
}

/// A new `R×C` float64 NumPy array (or `(R,)` for `C == 1`), allocated by NumPy and filled in
/// place (cheaper than wrapping a Rust-owned buffer).
pub(crate) fn out<'py, const R: usize, const C: usize>(
    py: Python<'py>,
    m: &SMatrix<f64, R, C>,
) -> Bound<'py, PyAny> {
    if C == 1 {
        return PyArray1::from_slice(py, m.as_slice()).into_any();
    }
    // SAFETY: the array is freshly created, C-contiguous, of R*C elements, and not yet shared;
    // every element is written before it is returned.
    let a = unsafe { PyArray2::<f64>::new(py, [R, C], false) };
    if let Ok(s) = unsafe { a.as_slice_mut() } {
        put(m, s);
        a.into_any()
    } else {
        PyArray2::from_owned_array(py, Array2::from_shape_fn((R, C), |(i, j)| m[(i, j)])).into_any()
    }
}

/// Apply `f` over broadcast leading axes of K arguments: argument k has shape
/// `(..., *tails[k])`; the leading shapes broadcast as in NumPy; the result has shape
/// `(broadcast..., *tail_out)`. Runs with the GIL released.
pub(crate) fn map_broadcast<'py, const K: usize, F>(
    py: Python<'py>,
    args: [&ArrayArg<'py>; K],
    tails: [&[usize]; K],
    whats: [&str; K],
    tail_out: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn([&[f64]; K], &mut [f64]) -> mrkit::Result<()> + Sync,
{
    let mut batches: Vec<Vec<usize>> = Vec::with_capacity(K);
    for k in 0..K {
        batches.push(args[k].batch_shape(tails[k], whats[k])?);
    }
    let nd = batches.iter().map(|b| b.len()).max().unwrap_or(0);
    let mut shape = vec![1usize; nd];
    for b in &batches {
        let off = nd - b.len();
        for (i, &d) in b.iter().enumerate() {
            let s = &mut shape[off + i];
            if *s == 1 {
                *s = d;
            } else if d != 1 && d != *s {
                let desc: Vec<String> = (0..K)
                    .map(|k| format!("{} {}", args[k].name, fmt_shape(&batches[k])))
                    .collect();
                return Err(value_error(format!(
                    "{}: leading (batch) shapes do not broadcast: {}",
                    args[0].name,
                    desc.join(", ")
                )));
            }
        }
    }
    // Element strides of each argument over the broadcast axes (0 on broadcast axes).
    let mut strides = vec![vec![0usize; nd]; K];
    for k in 0..K {
        let b = &batches[k];
        let off = nd - b.len();
        let mut acc = 1usize;
        for i in (0..b.len()).rev() {
            strides[k][off + i] = if b[i] == 1 { 0 } else { acc };
            acc *= b[i];
        }
    }
    let mut datas = Vec::with_capacity(K);
    for a in args.iter().take(K) {
        datas.push(a.data()?);
    }
    let sizes: Vec<usize> = tails.iter().map(|t| t.iter().product()).collect();
    let n_out: usize = tail_out.iter().product::<usize>().max(1);
    let count: usize = shape.iter().product();
    // Fallible: broadcasting small arguments, e.g. (10**6, 1, 3) against (1, 10**6, 3), can ask
    // for far more than memory holds; that is a MemoryError, not an aborted process.
    let mut outv: Vec<f64> = Vec::new();
    let total = count.checked_mul(n_out);
    if total.is_none_or(|len| outv.try_reserve_exact(len).is_err()) {
        return Err(memory_error(format!(
            "{}: the broadcast result of shape {} does not fit in memory",
            args[0].name,
            fmt_shape(&shape)
        )));
    }
    outv.resize(count * n_out, 0.0);
    let slices: Vec<&[f64]> = datas.iter().map(|d| d.as_ref()).collect();
    let broadcast_chunk = |k0: usize, outv: &mut [f64]| -> mrkit::Result<()> {
        let mut idx = vec![0usize; nd];
        for (j, o) in outv.chunks_mut(n_out).enumerate() {
            let mut rem = k0 + j;
            for i in (0..nd).rev() {
                idx[i] = rem % shape[i];
                rem /= shape[i];
            }
            let blocks: [&[f64]; K] = std::array::from_fn(|k| {
                let e: usize = (0..nd).map(|i| idx[i] * strides[k][i]).sum();
                &slices[k][e * sizes[k]..(e + 1) * sizes[k]]
            });
            f(blocks, o)?;
        }
        Ok(())
    };
    let run = |outv: &mut [f64]| -> mrkit::Result<()> {
        fill_chunks(count, n_out, Cost::Cheap, outv, |k0, chunk| {
            broadcast_chunk(k0, chunk)
        })
    };
    let res = if detach(count) {
        py.detach(|| run(&mut outv))
    } else {
        run(&mut outv)
    };
    res.map_err(to_py)?;
    shape.extend_from_slice(tail_out);
    new_array(py, outv, &shape)
}

// ------------------------------------------------------------------------------------------
// SO(3), batched
// ------------------------------------------------------------------------------------------

#[pyfunction]
fn so3_hat<'py>(
    py: Python<'py>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(omega, "omega")?;
    map_batch(py, &x, &[3], VEC3, &[3, 3], |i, o| {
        put(&so3::hat(&mat::<3, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_vee<'py>(
    py: Python<'py>,
    omega_hat: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(omega_hat, "omega_hat")?;
    map_batch(
        py,
        &x,
        &[3, 3],
        "(..., 3, 3) skew-symmetric matrices",
        &[3],
        |i, o| {
            let m = mat::<3, 3>(i);
            so3::check_algebra(&m, "omega_hat")?;
            put(&so3::vee(&m), o);
            Ok(())
        },
    )
}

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
fn so3_log<'py>(py: Python<'py>, R: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(R, "R")?;
    map_batch(py, &x, &[3, 3], ROT3, &[3], |i, o| {
        let r = mat::<3, 3>(i);
        so3::check(&r, "R")?;
        put(&so3::log(&r), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_inverse<'py>(
    py: Python<'py>,
    R: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(R, "R")?;
    map_batch(py, &x, &[3, 3], ROT3, &[3, 3], |i, o| {
        let r = mat::<3, 3>(i);
        so3::check(&r, "R")?;
        put(&so3::inverse(&r), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_project<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[3, 3], MAT3, &[3, 3], |i, o| {
        put(&so3::project(&mat::<3, 3>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn so3_distance<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[3, 3], MAT3, &[], |i, o| {
        o[0] = so3::distance(&mat::<3, 3>(i));
        Ok(())
    })
}

#[pyfunction]
fn so3_defect<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[3, 3], MAT3, &[], |i, o| {
        o[0] = so3::orthogonality_defect(&mat::<3, 3>(i));
        Ok(())
    })
}

#[pyfunction]
fn so3_axis_angle<'py>(
    py: Python<'py>,
    omega: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(omega, "omega")?;
    map_batch(py, &x, &[3], VEC3, &[4], |i, o| {
        let (a, t) = so3::axis_angle(&mat::<3, 1>(i));
        o[..3].copy_from_slice(a.as_slice());
        o[3] = t;
        Ok(())
    })
}

// ------------------------------------------------------------------------------------------
// SE(3), batched
// ------------------------------------------------------------------------------------------

#[pyfunction]
fn se3_hat<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(V, "V")?;
    map_batch(py, &x, &[6], VEC6, &[4, 4], |i, o| {
        put(&se3::hat(&mat::<6, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_vee<'py>(
    py: Python<'py>,
    V_hat: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(V_hat, "V_hat")?;
    map_batch(
        py,
        &x,
        &[4, 4],
        "(..., 4, 4) se(3) matrices",
        &[6],
        |i, o| {
            let m = mat::<4, 4>(i);
            se3::check_algebra(&m, "V_hat")?;
            put(&se3::vee(&m), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn se3_exp<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(V, "V")?;
    map_batch(py, &x, &[6], VEC6, &[4, 4], |i, o| {
        put(&se3::exp(&mat::<6, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_log<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(T, "T")?;
    map_batch(py, &x, &[4, 4], TRANS4, &[6], |i, o| {
        let t = mat::<4, 4>(i);
        se3::check(&t, "T")?;
        put(&se3::log(&t), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_inverse<'py>(
    py: Python<'py>,
    T: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(T, "T")?;
    map_batch(py, &x, &[4, 4], TRANS4, &[4, 4], |i, o| {
        let t = mat::<4, 4>(i);
        se3::check(&t, "T")?;
        put(&se3::inverse(&t), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_adjoint<'py>(
    py: Python<'py>,
    T: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(T, "T")?;
    map_batch(py, &x, &[4, 4], TRANS4, &[6, 6], |i, o| {
        let t = mat::<4, 4>(i);
        se3::check(&t, "T")?;
        put(&se3::adjoint(&t), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_ad<'py>(py: Python<'py>, V: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(V, "V")?;
    map_batch(py, &x, &[6], VEC6, &[6, 6], |i, o| {
        put(&se3::ad(&mat::<6, 1>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_bracket<'py>(
    py: Python<'py>,
    V1: &Bound<'py, PyAny>,
    V2: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = array(V1, "V1")?;
    let b = array(V2, "V2")?;
    map_broadcast(
        py,
        [&a, &b],
        [&[6], &[6]],
        [VEC6, VEC6],
        &[6],
        |[x, y], o| {
            put(&se3::bracket(&mat::<6, 1>(x), &mat::<6, 1>(y)), o);
            Ok(())
        },
    )
}

#[pyfunction]
fn se3_from_rp<'py>(
    py: Python<'py>,
    R: &Bound<'py, PyAny>,
    p: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let a = array(R, "R")?;
    let b = array(p, "p")?;
    map_broadcast(
        py,
        [&a, &b],
        [&[3, 3], &[3]],
        [ROT3, VEC3],
        &[4, 4],
        |[x, y], o| {
            let r = mat::<3, 3>(x);
            so3::check(&r, "R")?;
            put(&se3::from_rp(&r, &mat::<3, 1>(y)), o);
            Ok(())
        },
    )
}

/// `(..., 12)`: R row-major then p; split in Python.
#[pyfunction]
fn se3_to_rp<'py>(py: Python<'py>, T: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(T, "T")?;
    map_batch(py, &x, &[4, 4], TRANS4, &[12], |i, o| {
        let t = mat::<4, 4>(i);
        se3::check(&t, "T")?;
        let (r, p) = se3::to_rp(&t);
        put(&r, &mut o[..9]);
        o[9..].copy_from_slice(p.as_slice());
        Ok(())
    })
}

#[pyfunction]
fn se3_project<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[4, 4], MAT4, &[4, 4], |i, o| {
        put(&se3::project(&mat::<4, 4>(i)), o);
        Ok(())
    })
}

#[pyfunction]
fn se3_distance<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[4, 4], MAT4, &[], |i, o| {
        o[0] = se3::distance(&mat::<4, 4>(i));
        Ok(())
    })
}

#[pyfunction]
fn se3_defect<'py>(
    py: Python<'py>,
    M: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(M, "M")?;
    map_batch(py, &x, &[4, 4], MAT4, &[], |i, o| {
        o[0] = se3::orthogonality_defect(&mat::<4, 4>(i));
        Ok(())
    })
}

#[pyfunction]
fn se3_axis_angle<'py>(
    py: Python<'py>,
    V: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let x = array(V, "V")?;
    map_batch(py, &x, &[6], VEC6, &[7], |i, o| {
        let (s, t) = se3::axis_angle(&mat::<6, 1>(i));
        o[..6].copy_from_slice(s.as_slice());
        o[6] = t;
        Ok(())
    })
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    macro_rules! add {
        ($($f:ident),* $(,)?) => { $( m.add_function(wrap_pyfunction!($f, m)?)?; )* };
    }
    add!(
        so3_hat,
        so3_vee,
        so3_exp,
        so3_log,
        so3_inverse,
        so3_project,
        so3_distance,
        so3_defect,
        so3_axis_angle,
        se3_hat,
        se3_vee,
        se3_exp,
        se3_log,
        se3_inverse,
        se3_adjoint,
        se3_ad,
        se3_bracket,
        se3_from_rp,
        se3_to_rp,
        se3_project,
        se3_distance,
        se3_defect,
        se3_axis_angle,
    );
    Ok(())
}
