//! NumPy arrays allocated by NumPy itself (no Rust allocation, so an absurd size is NumPy's
//! `MemoryError`, never an abort) and the recycled buffers behind pose-list views.

use std::sync::Mutex;

use numpy::PyArrayDyn;
use numpy::npyffi::{self, NPY_TYPES, PY_ARRAY_API, npy_intp};
use pyo3::prelude::*;
use std::os::raw::c_int;

use crate::errors::memory_error;

/// A new, uninitialised, C-contiguous float64 array; NumPy reports a failed allocation as
/// `MemoryError` (no Rust allocation, so no abort on absurd sizes). Both callers write every
/// element before returning it (`mr_joint_trajectory`: every row of the (N, n) block from inputs
/// already read in full; `scaling_at`: one output per input element), and return nothing else
/// on an error.
pub(crate) fn new_uninit<'py>(
    py: Python<'py>,
    dims: &mut [npy_intp],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    // SAFETY: plain NumPy C-API calls under the GIL. `PyArray_NewFromDescr` steals the new
    // descriptor reference; a NULL result carries a Python exception.
    unsafe {
        let descr = PY_ARRAY_API.PyArray_DescrFromType(py, NPY_TYPES::NPY_DOUBLE as c_int);
        if descr.is_null() {
            return Err(PyErr::fetch(py));
        }
        let ptr = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            npyffi::get_type_object(py, npyffi::NpyTypes::PyArray_Type),
            descr,
            dims.len() as c_int,
            dims.as_mut_ptr(),
            std::ptr::null_mut(),
            std::ptr::null_mut(),
            0,
            std::ptr::null_mut(),
        );
        Ok(Bound::from_owned_ptr_or_err(py, ptr)?.cast_into_unchecked())
    }
}

pub(crate) fn intp(n: usize) -> PyResult<npy_intp> {
    npy_intp::try_from(n).map_err(|_| memory_error(format!("{n} elements do not fit")))
}

/// Pose buffers of at most this many numbers (1024 poses) are recycled by [`POSE_POOL`].
const POOL_MAX_LEN: usize = 16 * 1024;
/// How many free pose buffers are kept (at most 4 × 128 KiB).
const POOL_SLOTS: usize = 4;
/// Free pose buffers, each of exactly 16 N numbers. A loop computing trajectories of the same N
/// takes back the buffer its previous result released instead of asking malloc for a large
/// block each time, a request that makes glibc consolidate its small free chunks (the ones
/// NumPy's array headers just returned) and slows down every array created after it.
static POSE_POOL: Mutex<Vec<Vec<f64>>> = Mutex::new(Vec::new());

/// A buffer of `len` numbers, from the pool when one of that size is free; its content is
/// arbitrary (finite numbers) and is overwritten by the caller.
pub(crate) fn take_buffer(len: usize) -> PyResult<Vec<f64>> {
    if len <= POOL_MAX_LEN {
        if let Ok(mut pool) = POSE_POOL.lock() {
            if let Some(k) = pool.iter().position(|v| v.len() == len) {
                return Ok(pool.swap_remove(k));
            }
        }
    }
    let mut v = Vec::new();
    v.try_reserve_exact(len)
        .map_err(|_| memory_error(format!("{len} pose entries do not fit in memory")))?;
    v.resize(len, 0.0);
    Ok(v)
}

/// Return a buffer whose last pose view has gone (capsule destructor).
pub(crate) fn give_buffer(v: Vec<f64>) {
    if v.len() <= POOL_MAX_LEN {
        if let Ok(mut pool) = POSE_POOL.lock() {
            if pool.len() >= POOL_SLOTS {
                pool.remove(0);
            }
            pool.push(v);
        }
    }
}
