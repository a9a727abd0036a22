//! NumPy <-> nalgebra conversion, shape checks and batching over leading axes.
//!
//! Every binding takes its array arguments as `&Bound<PyAny>` and goes through [`array`]: float64
//! NumPy arrays are borrowed without a copy when C-contiguous; anything else array-like (lists,
//! ints, non-contiguous or transposed views) is converted once by `numpy.asarray`. Arrays are
//! row-major (NumPy order); nalgebra matrices are filled with `from_row_slice`.

use std::borrow::Cow;

use mrkit::MrError;
use nalgebra::SMatrix;
use numpy::{PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyUntypedArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::to_py;

/// Batches with at least this many elements release the GIL while they run.
const DETACH_MIN: usize = 16;
/// Batches with at least this many elements are split over threads with rayon.
const PARALLEL_MIN: usize = 2048;

/// A float64 array argument, validated: finite entries, trailing shape checked by the caller.
pub struct ArrayArg<'py> {
    arr: PyReadonlyArrayDyn<'py, f64>,
    pub name: &'static str,
}

/// Borrow `obj` as a float64 array, converting array-likes with `numpy.asarray(obj, float64)`.
/// Non-numeric input raises `TypeError` naming the argument; NaN or infinite entries raise
/// `ValueError`.
pub fn array<'py>(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<ArrayArg<'py>> {
    let arr = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) => a.readonly(),
        Err(_) => {
            let py = obj.py();
            let np = py.import("numpy")?;
            let kwargs = PyDict::new(py);
            kwargs.set_item("dtype", "float64")?;
            let conv = np
                .call_method("asarray", (obj,), Some(&kwargs))
                .map_err(|_| {
                    PyTypeError::new_err(format!(
                        "{name}: expected an array of real numbers, got {}",
                        obj.get_type()
                            .name()
                            .map(|n| n.to_string())
                            .unwrap_or_else(|_| "an unknown type".into())
                    ))
                })?;
            conv.cast_into::<PyArrayDyn<f64>>()
                .map_err(|_| PyTypeError::new_err(format!("{name}: expected a float64 array")))?
                .readonly()
        }
    };
    let a = ArrayArg { arr, name };
    Ok(a)
}

impl<'py> ArrayArg<'py> {
    pub fn shape(&self) -> Vec<usize> {
        self.arr.shape().to_vec()
    }

    fn shape_str(&self) -> String {
        fmt_shape(&self.shape())
    }

    /// The data in row-major order, borrowed when C-contiguous and copied otherwise; checked
    /// finite.
    pub fn data(&self) -> PyResult<Cow<'_, [f64]>> {
        // `as_slice` also accepts Fortran-ordered arrays, so test C order first.
        let data: Cow<[f64]> = match self.arr.as_slice() {
            Ok(s) if self.arr.is_c_contiguous() => Cow::Borrowed(s),
            _ => Cow::Owned(self.arr.as_array().iter().copied().collect()),
        };
        if data.iter().any(|x| !x.is_finite()) {
            return Err(to_py(MrError::non_finite(self.name)));
        }
        Ok(data)
    }

    /// Check the trailing axes equal `tail` and return the leading (batch) shape.
    /// `what` describes the expected layout for the error message, e.g. "(..., 4, 4) transforms".
    pub fn batch_shape(&self, tail: &[usize], what: &str) -> PyResult<Vec<usize>> {
        let s = self.shape();
        if s.len() < tail.len() || s[s.len() - tail.len()..] != *tail {
            return Err(PyValueError::new_err(format!(
                "{}: expected {}, got {}",
                self.name,
                what,
                self.shape_str()
            )));
        }
        Ok(s[..s.len() - tail.len()].to_vec())
    }

    /// Exactly the shape `want` (no batch axes).
    pub fn exact(&self, want: &[usize], what: &str) -> PyResult<Cow<'_, [f64]>> {
        if self.shape() != want {
            return Err(PyValueError::new_err(format!(
                "{}: expected {}, got {}",
                self.name,
                what,
                self.shape_str()
            )));
        }
        self.data()
    }
}

/// "(4, 4)" style shape text.
pub fn fmt_shape(s: &[usize]) -> String {
    match s.len() {
        0 => "a scalar (shape ())".to_string(),
        1 => format!("({},)", s[0]),
        _ => format!(
            "({})",
            s.iter()
                .map(|d| d.to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// A fixed-size matrix from a row-major slice.
#[inline]
pub fn mat<const R: usize, const C: usize>(s: &[f64]) -> SMatrix<f64, R, C> {
    SMatrix::<f64, R, C>::from_row_slice(s)
}

/// Write a fixed-size matrix into a row-major slice.
#[inline]
pub fn put<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>, out: &mut [f64]) {
    for i in 0..R {
        for j in 0..C {
            out[i * C + j] = m[(i, j)];
        }
    }
}

/// A new float64 array of the given shape holding `data` (row-major).
pub fn new_array<'py>(
    py: Python<'py>,
    data: Vec<f64>,
    shape: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    numpy::PyArray1::from_vec(py, data).reshape(shape.to_vec())
}

/// Apply `f` to every element of a batch: `x` has shape `(..., *tail_in)`, the result has shape
/// `(..., *tail_out)`. `f` maps one row-major input block to one output block and may fail with
/// an `MrError`, which becomes a Python exception. Long batches release the GIL and large ones
/// run in parallel.
pub fn map_batch<'py, F>(
    py: Python<'py>,
    x: &ArrayArg<'py>,
    tail_in: &[usize],
    what: &str,
    tail_out: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&[f64], &mut [f64]) -> mrkit::Result<()> + Sync,
{
    let batch = x.batch_shape(tail_in, what)?;
    let data = x.data()?;
    let n_in: usize = tail_in.iter().product();
    let n_out: usize = tail_out.iter().product();
    let count: usize = batch.iter().product();
    let mut out = vec![0.0; count * n_out];
    let run = |out: &mut [f64]| -> mrkit::Result<()> {
        if count >= PARALLEL_MIN && n_in > 0 && n_out > 0 {
            use rayon::prelude::*;
            out.par_chunks_mut(n_out)
                .zip(data.par_chunks(n_in))
                .try_for_each(|(o, i)| f(i, o))
        } else if n_in == 0 {
            out.chunks_mut(n_out.max(1)).try_for_each(|o| f(&[], o))
        } else {
            out.chunks_mut(n_out.max(1))
                .zip(data.chunks(n_in))
                .try_for_each(|(o, i)| f(i, o))
        }
    };
    let res = if count >= DETACH_MIN {
        py.detach(|| run(&mut out))
    } else {
        run(&mut out)
    };
    res.map_err(to_py)?;
    let mut shape = batch;
    shape.extend_from_slice(tail_out);
    new_array(py, out, &shape)
}
