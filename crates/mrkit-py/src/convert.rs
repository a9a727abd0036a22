//! NumPy <-> nalgebra conversion, shape checks and batching over leading axes.
//!
//! Every binding takes its array arguments as `&Bound<PyAny>` and goes through [`array`]: float64
//! NumPy arrays are borrowed without a copy when C-contiguous; anything else array-like (lists,
//! ints, non-contiguous or transposed views) is converted once by `numpy.asarray`. Arrays are
//! row-major (NumPy order); nalgebra matrices are filled with `from_row_slice`.

use std::borrow::Cow;

use mrkit::MrError;
use nalgebra::SMatrix;
use numpy::npyffi::{PY_ARRAY_API, npy_intp};
use numpy::{
    Element, PyArrayDescrMethods, PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{
    PyBool, PyBytes, PyComplex, PyFloat, PyInt, PyList, PySequence, PyString, PyTuple,
};
use std::os::raw::c_int;

use crate::errors::{arg_error, arg_type_error, internal, memory_error, shape_error, to_py};
use crate::parallel::{Cost, detach, fill_chunks};

/// A float64 array argument, validated: finite entries, trailing shape checked by the caller.
pub struct ArrayArg<'py> {
    src: Source<'py>,
    pub name: &'static str,
}

/// Where the numbers of an [`ArrayArg`] live: a borrowed NumPy array (no copy), or a buffer
/// read directly from nested Python sequences of numbers (no NumPy round trip).
enum Source<'py> {
    Array(Bound<'py, PyArrayDyn<f64>>),
    Owned { shape: Vec<usize>, data: Vec<f64> },
}

static NUMPY_ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
static FLOAT64: PyOnceLock<Py<PyAny>> = PyOnceLock::new();

pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "an unknown type".into())
}

fn not_real(name: &str, obj: &Bound<'_, PyAny>, detail: &str) -> PyErr {
    arg_type_error(
        name,
        format!(
            "expected an array of real numbers, got {}{detail}",
            type_name(obj)
        ),
    )
}

/// Outcome of reading a nested sequence directly.
enum Seq {
    /// Rectangular, all numbers: shape and row-major data.
    Ok(Vec<usize>, Vec<f64>),
    /// Something the fast reader does not handle (ragged, other element types): let NumPy try.
    Fallback,
}

/// Read a list/tuple of numbers (or of equally shaped lists/tuples/float64 arrays) without
/// NumPy. Strings and complex numbers are rejected with `TypeError`, as NumPy would silently
/// parse or truncate them.
fn read_seq(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Seq> {
    let mut r = SeqReader {
        shape: Vec::new(),
        data: Vec::new(),
        frozen: false,
    };
    let ok = r.fill(obj, name, 0)?;
    Ok(if ok {
        Seq::Ok(r.shape, r.data)
    } else {
        Seq::Fallback
    })
}

struct SeqReader {
    shape: Vec<usize>,
    data: Vec<f64>,
    /// The full shape is known (a number or an array has been met): no axis may be added.
    frozen: bool,
}

impl SeqReader {
    /// Returns Ok(false) when the input is not a rectangular nest of numbers.
    fn fill(&mut self, obj: &Bound<'_, PyAny>, name: &str, depth: usize) -> PyResult<bool> {
        if let Ok(f) = obj.cast::<PyFloat>() {
            return Ok(self.leaf(depth, f.value()));
        }
        if obj.is_instance_of::<PyInt>() {
            // Python ints and bools (NumPy turns True into 1.0).
            return match obj.extract::<f64>() {
                Ok(x) => Ok(self.leaf(depth, x)),
                Err(_) => Ok(false),
            };
        }
        if obj.is_instance_of::<PyString>() || obj.is_instance_of::<PyBytes>() {
            return Err(not_real(name, obj, " (a string is not a number)"));
        }
        if obj.is_instance_of::<PyComplex>() {
            return Err(not_real(name, obj, " (complex numbers are not accepted)"));
        }
        if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
            // A float64 array inside a sequence (e.g. Mlist as a list of (4, 4) arrays).
            let sub = a.shape();
            if self.frozen {
                if self.shape.len() != depth + sub.len() || self.shape[depth..] != *sub {
                    return Ok(false);
                }
            } else {
                if self.shape.len() != depth {
                    return Ok(false);
                }
                self.shape.extend_from_slice(sub);
                self.frozen = true;
            }
            self.data.extend_from_slice(&borrow_or_copy(a)?);
            return Ok(true);
        }
        if !(obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>()) {
            return Ok(false);
        }
        let items = obj.cast::<PySequence>()?;
        let len = items.len()?;
        if depth == self.shape.len() {
            if self.frozen || depth > 32 {
                return Ok(false);
            }
            self.shape.push(len);
            if len == 0 {
                self.frozen = true;
                return Ok(true);
            }
        } else if self.shape[depth] != len {
            return Ok(false);
        }
        for i in 0..len {
            let item = items.get_item(i)?;
            if !self.fill(&item, name, depth + 1)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    #[inline]
    fn leaf(&mut self, depth: usize, x: f64) -> bool {
        if depth != self.shape.len() {
            return false;
        }
        self.frozen = true;
        self.data.push(x);
        true
    }
}

/// Borrow `obj` as a float64 array.
///
/// - C-contiguous float64 NumPy arrays are borrowed without a copy (the fast path);
/// - other real NumPy arrays (bool, integer, float32, non-contiguous) are converted once;
/// - lists and tuples of numbers, or of equally shaped sequences or float64 arrays, are read
///   directly, without a NumPy round trip;
/// - anything else goes through `numpy.asarray`.
///
/// Complex, string and other non-numeric input raises `TypeError` naming the argument (NumPy
/// would silently drop imaginary parts or parse strings); NaN or infinite entries raise
/// `ValueError` when the data is read ([`ArrayArg::data`]).
pub fn array<'py>(obj: &Bound<'py, PyAny>, name: &'static str) -> PyResult<ArrayArg<'py>> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>() {
        return Ok(ArrayArg {
            src: Source::Array(a.clone()),
            name,
        });
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        if let Seq::Ok(shape, data) = read_seq(obj, name)? {
            return Ok(ArrayArg {
                src: Source::Owned { shape, data },
                name,
            });
        }
    } else if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(ArrayArg {
            src: Source::Owned {
                shape: vec![],
                data: vec![f.value()],
            },
            name,
        });
    } else if obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyComplex>()
    {
        return Err(not_real(name, obj, ""));
    }
    let py = obj.py();
    // A NumPy array already, or whatever numpy.asarray makes of the object.
    let arr = if obj.cast::<PyUntypedArray>().is_ok() {
        obj.clone()
    } else {
        let asarray = NUMPY_ASARRAY.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
            Ok(py.import("numpy")?.getattr("asarray")?.unbind())
        })?;
        asarray
            .bind(py)
            .call1((obj,))
            .map_err(|_| not_real(name, obj, ""))?
    };
    let kind: char = match arr.cast::<PyUntypedArray>() {
        Ok(a) => a.dtype().kind() as char,
        Err(_) => return Err(not_real(name, obj, "")),
    };
    match kind {
        'b' | 'i' | 'u' | 'f' => {
            let f64t = FLOAT64.get_or_try_init(py, || -> PyResult<Py<PyAny>> {
                Ok(py.import("numpy")?.getattr("float64")?.unbind())
            })?;
            let conv = arr
                .call_method1("astype", (f64t.bind(py),))
                .map_err(|_| not_real(name, obj, ""))?;
            let a = conv
                .cast_into::<PyArrayDyn<f64>>()
                .map_err(|_| not_real(name, obj, ""))?;
            Ok(ArrayArg {
                src: Source::Array(a),
                name,
            })
        }
        'O' => {
            // Object arrays: read their elements as nested lists (rejecting strings/complex).
            let shape: Vec<usize> = arr.cast::<PyUntypedArray>()?.shape().to_vec();
            let flat = arr.call_method0("ravel")?.call_method0("tolist")?;
            let mut data = Vec::new();
            for item in flat.try_iter()? {
                let item = item?;
                if item.is_instance_of::<PyString>()
                    || item.is_instance_of::<PyBytes>()
                    || item.is_instance_of::<PyComplex>()
                {
                    return Err(not_real(name, obj, " (an element is not a real number)"));
                }
                data.push(
                    item.extract::<f64>()
                        .map_err(|_| not_real(name, obj, " (an element is not a real number)"))?,
                );
            }
            Ok(ArrayArg {
                src: Source::Owned { shape, data },
                name,
            })
        }
        _ => Err(not_real(name, obj, &format!(" with dtype kind '{kind}'"))),
    }
}

impl<'py> ArrayArg<'py> {
    pub fn shape(&self) -> Vec<usize> {
        self.dims().to_vec()
    }

    /// The shape, borrowed.
    #[inline]
    pub fn dims(&self) -> &[usize] {
        match &self.src {
            Source::Array(a) => a.shape(),
            Source::Owned { shape, .. } => shape,
        }
    }

    fn shape_str(&self) -> String {
        fmt_shape(&self.shape())
    }

    /// The data in row-major order, borrowed when C-contiguous and aligned and copied otherwise;
    /// checked finite.
    pub fn data(&self) -> PyResult<Cow<'_, [f64]>> {
        let data = self.data_raw()?;
        if data.iter().any(|x| !x.is_finite()) {
            return Err(to_py(MrError::non_finite(self.name)));
        }
        Ok(data)
    }

    /// [`Self::data`] without the finiteness check, for the callers that accept NaN or infinite
    /// entries (joint limits, the drop-in functions that pass NaN through as the reference does).
    pub fn data_raw(&self) -> PyResult<Cow<'_, [f64]>> {
        Ok(match &self.src {
            Source::Array(arr) => borrow_or_copy(arr)?,
            Source::Owned { data, .. } => Cow::Borrowed(data),
        })
    }

    /// Check the trailing axes equal `tail` and return the leading (batch) shape.
    /// `what` describes the expected layout for the error message, e.g. "(..., 4, 4) transforms".
    pub fn batch_shape(&self, tail: &[usize], what: &str) -> PyResult<Vec<usize>> {
        self.batch_shape_with(tail, || what.to_string())
    }

    /// [`Self::batch_shape`] with the description built only when the shape is wrong.
    pub fn batch_shape_with(
        &self,
        tail: &[usize],
        what: impl FnOnce() -> String,
    ) -> PyResult<Vec<usize>> {
        let s = self.dims();
        if s.len() < tail.len() || s[s.len() - tail.len()..] != *tail {
            return Err(shape_error(self.name, what(), self.shape_str()));
        }
        Ok(s[..s.len() - tail.len()].to_vec())
    }

    /// Exactly the shape `want` (no batch axes).
    pub fn exact(&self, want: &[usize], what: &str) -> PyResult<Cow<'_, [f64]>> {
        if self.dims() != want {
            return Err(shape_error(self.name, what, self.shape_str()));
        }
        self.data()
    }
}

/// Exactly one `R×C` matrix (`C == 1`: a vector of shape `(R,)`), for the fixed-shape drop-in
/// functions: the same checks, conversions and error messages as
/// `array(obj, name)?.exact(shape, what)`, with a fast path for the common case, a float64 NumPy
/// array of exactly that shape, contiguous or not (e.g. `T[:3, :3]`), which is read in place
/// through its strides: no intermediate buffer, no allocation.
pub fn fixed<const R: usize, const C: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    what: &str,
) -> PyResult<SMatrix<f64, R, C>> {
    let want: &[usize] = if C == 1 { &[R] } else { &[R, C] };
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
        && a.shape() == want
    {
        let st = a.strides();
        let (s0, s1) = (st[0], if C == 1 { 0 } else { st[1] });
        let base = a.data() as *const u8;
        let mut m = SMatrix::<f64, R, C>::zeros();
        for i in 0..R {
            for j in 0..C {
                // SAFETY: (i, j) is inside the array's shape, so the byte offset
                // i * strides[0] + j * strides[1] from its data pointer addresses one of its
                // float64 elements (possibly unaligned in a NumPy view of a raw buffer); the
                // array is alive and read under the GIL.
                m[(i, j)] = unsafe {
                    base.offset(i as isize * s0 + j as isize * s1)
                        .cast::<f64>()
                        .read_unaligned()
                };
            }
        }
        if m.iter().any(|x| !x.is_finite()) {
            return Err(to_py(MrError::non_finite(name)));
        }
        return Ok(m);
    }
    let a = array(obj, name)?;
    let d = a.exact(want, what)?;
    Ok(SMatrix::<f64, R, C>::from_row_slice(&d))
}

/// The elements of a float64 array in row-major order: borrowed when the array is C-contiguous
/// and aligned (the fast path), copied by [`copy_strided`] otherwise.
pub(crate) fn borrow_or_copy<'a>(a: &'a Bound<'_, PyArrayDyn<f64>>) -> PyResult<Cow<'a, [f64]>> {
    // `as_slice` refuses misaligned and non-contiguous arrays but accepts Fortran-ordered ones,
    // so C order is tested as well.
    // SAFETY: the array stays alive (and referenced) for the lifetime of the borrow. NumPy's own
    // borrow tracking is skipped on purpose (it costs a hash-map insert per argument per call):
    // mrkit never writes into an input, and Python code that mutates an input from another
    // thread while a call runs without the GIL gets the same unspecified-but-memory-safe mix of
    // old and new values as in NumPy itself.
    match unsafe { a.as_slice() } {
        Ok(s) if a.is_c_contiguous() => Ok(Cow::Borrowed(s)),
        _ => Ok(Cow::Owned(copy_strided(a)?)),
    }
}

/// The elements of any float64 array in row-major order, read through its byte strides one
/// unaligned load at a time, so that every NumPy layout is read right: views with negative or
/// zero strides, Fortran order, misaligned buffers (`np.frombuffer(b, offset=1)`) and strides
/// that are not a multiple of 8 (a field of a structured array). The buffer is allocated
/// fallibly: a view far larger than its memory (`np.broadcast_to(x, (10**12, 6))`) raises
/// `MemoryError` instead of aborting the process on a failed allocation.
pub(crate) fn copy_strided(a: &Bound<'_, PyArrayDyn<f64>>) -> PyResult<Vec<f64>> {
    let len = a.len();
    let shape = a.shape();
    let strides = a.strides();
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| {
        memory_error(format!(
            "cannot copy an array of shape {} ({len} float64 values)",
            fmt_shape(shape)
        ))
    })?;
    if len == 0 {
        return Ok(v);
    }
    let base = a.data() as *const u8;
    // SAFETY (both reads): the index (i_0, ..., i_{d-1}) stays inside the array's shape, so the
    // byte offset sum_k i_k strides[k] from its data pointer addresses one of its float64
    // elements (possibly misaligned, hence `read_unaligned`); the array is alive and read under
    // the GIL.
    let Some((&n_last, outer)) = shape.split_last() else {
        v.push(unsafe { base.cast::<f64>().read_unaligned() });
        return Ok(v);
    };
    let s_last = strides[outer.len()];
    // The `as isize` casts below are exact: NumPy keeps every dimension (and every byte offset
    // inside an array) within `npy_intp`, i.e. `isize`.
    let mut idx = vec![0usize; outer.len()];
    let mut off: isize = 0;
    loop {
        for k in 0..n_last {
            v.push(unsafe {
                base.offset(off + k as isize * s_last)
                    .cast::<f64>()
                    .read_unaligned()
            });
        }
        // Advance the index over the outer axes, last axis fastest (an odometer).
        let mut ax = outer.len();
        loop {
            if ax == 0 {
                return Ok(v);
            }
            ax -= 1;
            idx[ax] += 1;
            off += strides[ax];
            if idx[ax] < outer[ax] {
                break;
            }
            off -= strides[ax] * outer[ax] as isize;
            idx[ax] = 0;
        }
    }
}

/// A count argument (N, grid sizes, steps, substeps, iterations, restarts, method numbers): a
/// Python or NumPy integer, or a float with an integral value (the reference passes `N` through
/// `int`), at least `min`. Anything else is a `ValueError` naming the argument (`N: expected a
/// non-negative integer, got -3`) where PyO3's extraction would raise `OverflowError` without
/// the name; booleans are refused (True is not a count). Objects that are not numbers at all
/// (None, strings, lists) are a `TypeError` naming the argument. A value beyond `u64` is refused
/// as too large; callers that allocate from a count do so fallibly.
pub fn count(obj: &Bound<'_, PyAny>, name: &str, min: u64) -> PyResult<u64> {
    let expected = || {
        if min == 0 {
            "a non-negative integer".to_string()
        } else {
            format!("an integer >= {min}")
        }
    };
    let bad = |why: &str| -> PyErr {
        let got = obj
            .repr()
            .map(|r| r.to_string())
            .unwrap_or_else(|_| type_name(obj));
        arg_error(name, format!("expected {}, got {got}{why}", expected()))
    };
    if obj.is_instance_of::<PyBool>() {
        return Err(bad(""));
    }
    let int = if obj.is_instance_of::<PyInt>() {
        obj.clone()
    } else if let Ok(i) = obj.call_method0("__index__") {
        // NumPy integers and other integer-like objects, exactly.
        i
    } else if let Ok(f) = obj.extract::<f64>() {
        if !(f.is_finite() && f == f.trunc()) {
            return Err(bad(""));
        }
        // An integral float: through Python's int for the exact value.
        obj.py().get_type::<PyInt>().call1((f,))?
    } else {
        return Err(arg_type_error(
            name,
            format!("expected {}, got {}", expected(), type_name(obj)),
        ));
    };
    match int.extract::<i128>() {
        Ok(v) if v < i128::from(min) => Err(bad("")),
        Ok(v) => u64::try_from(v).map_err(|_| bad(" (too large)")),
        // Beyond i128: negative ones are below `min`, positive ones too large.
        Err(_) if int.lt(0)? => Err(bad("")),
        Err(_) => Err(bad(" (too large)")),
    }
}

/// [`count`] as a `usize` (a count beyond the address space is refused as too large).
pub fn count_usize(obj: &Bound<'_, PyAny>, name: &str, min: u64) -> PyResult<usize> {
    let n = count(obj, name, min)?;
    usize::try_from(n).map_err(|_| arg_error(name, format!("{n} is too large")))
}

/// A real scalar argument (a tolerance, a time step, a duration, a timeout): a Python float or
/// int, a NumPy real scalar or a 0-d real array. Anything else is a `TypeError` naming the
/// argument (PyO3's extraction says only "must be real number" and lets a complex NumPy scalar
/// through with a warning): None, strings, bytes, booleans, complex numbers, arrays with axes.
/// An integer too large for float64 is a `ValueError` naming it (not an `OverflowError`). NaN
/// and the infinities pass: callers check the range their argument allows.
pub fn real(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<f64> {
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(f.value());
    }
    let got = || {
        obj.repr()
            .map(|r| format!("{} {:.40}", type_name(obj), r.to_string()))
            .unwrap_or_else(|_| type_name(obj))
    };
    let refuse = || arg_type_error(name, format!("expected a real number, got {}", got()));
    if obj.is_instance_of::<PyBool>()
        || obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyComplex>()
    {
        return Err(refuse());
    }
    if obj.is_instance_of::<PyInt>() {
        return obj.extract::<f64>().map_err(|_| {
            arg_error(
                name,
                "expected a finite real number, got an integer too large for float64",
            )
        });
    }
    if let Ok(dtype) = obj.getattr("dtype") {
        // NumPy scalars and arrays: real dtypes only, no axes.
        let kind: String = dtype.getattr("kind")?.extract()?;
        let ndim: usize = obj.getattr("ndim")?.extract()?;
        if !"iuf".contains(kind.as_str()) || kind.len() != 1 || ndim != 0 {
            return Err(refuse());
        }
    }
    match obj.py().get_type::<PyFloat>().call1((obj,)) {
        Ok(f) => f.extract(),
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) => {
            Err(arg_error(
                name,
                "expected a finite real number, got a value too large for float64",
            ))
        }
        Err(_) => Err(refuse()),
    }
}

/// [`real`] for an optional argument (`None` or absent: `None`).
pub fn real_opt(obj: Option<&Bound<'_, PyAny>>, name: &str) -> PyResult<Option<f64>> {
    match obj {
        Some(o) if !o.is_none() => real(o, name).map(Some),
        _ => Ok(None),
    }
}

/// A boolean flag argument: `True`/`False` or NumPy booleans; anything else (None, numbers,
/// strings) is a `TypeError` naming the argument.
pub fn flag(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<bool> {
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(b.is_true());
    }
    if obj.get_type().name().is_ok_and(|n| n == "bool") {
        // numpy.bool_ (a subclass of neither bool nor int).
        return obj.is_truthy();
    }
    Err(arg_type_error(
        name,
        format!(
            "expected True or False, got {}",
            obj.repr()
                .map(|r| r.to_string())
                .unwrap_or_else(|_| type_name(obj))
        ),
    ))
}

/// An optional string argument: `default` when not given, else as [`text`].
pub fn text_or(obj: Option<&Bound<'_, PyAny>>, name: &str, default: &str) -> PyResult<String> {
    obj.map_or_else(|| Ok(default.to_owned()), |o| text(o, name))
}

/// A string argument (a method or frame name): `TypeError` naming the argument otherwise.
pub fn text(obj: &Bound<'_, PyAny>, name: &str) -> PyResult<String> {
    match obj.cast::<PyString>() {
        Ok(s) => Ok(s.to_str()?.to_owned()),
        Err(_) => Err(arg_type_error(
            name,
            format!("expected a string, got {}", type_name(obj)),
        )),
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
    let arr = empty(py, shape)?;
    // SAFETY: fresh C-contiguous array, not shared yet.
    let out = unsafe { arr.as_slice_mut() }.map_err(|_| internal("new array not contiguous"))?;
    if out.len() != data.len() {
        return Err(internal(format!(
            "{} values for shape {}",
            data.len(),
            fmt_shape(shape)
        )));
    }
    out.copy_from_slice(&data);
    Ok(arr)
}

/// A new, zeroed, C-contiguous float64 array (NumPy allocates it with calloc: one object, no
/// Rust buffer to hand over, and large batches get lazily zeroed pages). Zeroed rather than
/// uninitialised because some core functions check their output buffers' sizes and values.
/// A shape too large to allocate raises NumPy's `MemoryError` (or `ValueError` for a size that
/// overflows), where `PyArrayDyn::zeros` would panic on the NULL result.
#[inline]
pub fn empty<'py>(py: Python<'py>, shape: &[usize]) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    // NumPy allows at most 64 dimensions; no heap allocation for the dims on this hot path.
    let mut buf = [0 as npy_intp; 64];
    let dims = buf
        .get_mut(..shape.len())
        .ok_or_else(|| arg_error("result", format!("{} dimensions are too many", shape.len())))?;
    for (o, &d) in dims.iter_mut().zip(shape) {
        *o = npy_intp::try_from(d)
            .map_err(|_| arg_error("result", format!("dimension {d} is too large")))?;
    }
    // SAFETY: NumPy C-API call under the GIL; `PyArray_Zeros` steals the descriptor reference
    // and returns a new reference, or NULL with a Python exception set.
    unsafe {
        let ptr = PY_ARRAY_API.PyArray_Zeros(
            py,
            dims.len() as c_int,
            dims.as_mut_ptr(),
            f64::get_dtype(py).into_dtype_ptr(),
            0,
        );
        Ok(Bound::from_owned_ptr_or_err(py, ptr)?.cast_into_unchecked())
    }
}

/// Allocate an output array of `shape` and fill it with `fill`, which receives the row-major
/// buffer. `fill` runs with the GIL released when `detach` is true.
pub fn new_filled<'py, F>(
    py: Python<'py>,
    shape: &[usize],
    detach: bool,
    fill: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: FnOnce(&mut [f64]) -> mrkit::Result<()> + Send,
{
    let arr = empty(py, shape)?;
    // SAFETY: fresh C-contiguous array owned by this call and not visible to Python until it
    // is returned; with the GIL released no Python code can reach it either.
    let out = unsafe { arr.as_slice_mut() }.map_err(|_| internal("new array not contiguous"))?;
    let res = if detach {
        py.detach(|| fill(out))
    } else {
        fill(out)
    };
    res.map_err(to_py)?;
    Ok(arr)
}

/// Apply `f` to every element of a batch: `x` has shape `(..., *tail_in)`, the result has shape
/// `(..., *tail_out)`. `f` maps one row-major input block to one output block and may fail with
/// an `MrError`, which becomes a Python exception. Long batches release the GIL and large ones
/// run in parallel (`parallel::fill_chunks`, the [`Cost::Cheap`] class). The output is written straight into a NumPy-allocated array.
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
    let mut shape = batch;
    shape.extend_from_slice(tail_out);
    let data: &[f64] = &data;
    let f = &f;
    new_filled(py, &shape, detach(count), move |out: &mut [f64]| {
        if n_in == 0 {
            return out.chunks_mut(n_out.max(1)).try_for_each(|o| f(&[], o));
        }
        fill_chunks(count, n_out, Cost::Cheap, out, |k0, o| {
            o.chunks_mut(n_out.max(1))
                .zip(data[k0 * n_in..].chunks(n_in))
                .try_for_each(|(o, i)| f(i, o))
        })
    })
}

/// How a drop-in vector argument was laid out: `(R,)`, an `(R, 1)` column or a `(1, R)` row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VecLayout {
    Flat,
    Column,
    Row,
}

impl VecLayout {
    /// The shape of an R-vector in this layout (results given back in the caller's layout).
    pub fn shape(self, r: usize) -> Vec<usize> {
        match self {
            VecLayout::Flat => vec![r],
            VecLayout::Column => vec![r, 1],
            VecLayout::Row => vec![1, r],
        }
    }
}

/// A drop-in vector argument of length R given as `(R,)` or, as the reference accepts it, as an
/// `(R, 1)` column (`np.matrix(...).T`, `x.reshape(-1, 1)`), and as a `(1, R)` row when `row`.
/// `what` describes the accepted layouts for the error message.
pub fn vector_or_column<const R: usize>(
    obj: &Bound<'_, PyAny>,
    name: &'static str,
    what: &str,
    row: bool,
) -> PyResult<(SMatrix<f64, R, 1>, VecLayout)> {
    if let Ok(a) = obj.cast::<PyArrayDyn<f64>>()
        && a.shape() == [R]
    {
        // The common case, read in place through its strides (e.g. `T[:3, 3]`).
        return Ok((fixed::<R, 1>(obj, name, what)?, VecLayout::Flat));
    }
    let a = array(obj, name)?;
    let layout = match *a.dims() {
        [r] if r == R => VecLayout::Flat,
        [r, 1] if r == R => VecLayout::Column,
        [1, c] if row && c == R => VecLayout::Row,
        _ => {
            return Err(crate::errors::shape_error(name, what, a.shape_str()));
        }
    };
    Ok((SMatrix::<f64, R, 1>::from_column_slice(&a.data()?), layout))
}
