//! Argument parsing and batch dispatch shared by the batched `OpenChain` methods of
//! `kinematics.rs` and `dynamics.rs`, so that each method says only what is its own: which
//! arrays it takes, the shape of one output, and the core call for one batch element.
//!
//! * [`theta_map`]: one `(..., n)` joint array in, one output per batch element (kinematics).
//! * [`batch_call`]: K array arguments with their own element shapes (joint vectors, wrenches)
//!   and an optional one, broadcast over a common batch shape, run on the thread's dynamics
//!   [`Workspace`] (dynamics). [`run_batch`] underneath is also what the drop-in's irregular
//!   signatures use directly.
//! * [`batch_call_multi`]: the same with several outputs (the derivatives' matrices), each its
//!   own NumPy array filled in place; a call without batch axes goes straight to the core.
//! * [`label_table!`](crate::label_table): shape labels for error messages, formatted once per
//!   joint count (a `format!` per call is measurable on sub-microsecond calls).
//!
//! Batches are run by the one engine, `parallel::fill_chunks` (the [`Cost::Dynamics`] class: the GIL
//! released from 16 elements, rayon's threads from 256), each task on its thread's workspace.

use std::borrow::Cow;
use std::cell::RefCell;

use mrkit::dynamics::Workspace;
use numpy::{PyArrayDyn, PyArrayMethods};
use pyo3::prelude::*;

use crate::convert::{ArrayArg, array, empty, fmt_shape, map_batch, new_filled};
use crate::errors::{arg_error, internal, to_py};
use crate::parallel::{Cost, detach, fill_chunks, fill_chunks_multi};

pub(crate) type Arr<'py> = Bound<'py, PyArrayDyn<f64>>;

thread_local! {
    static WS: RefCell<Workspace> = RefCell::new(Workspace::default());
}

/// Run `f` with this thread's dynamics workspace.
#[inline]
pub(crate) fn with_ws<R>(f: impl FnOnce(&mut Workspace) -> R) -> R {
    WS.with(|w| f(&mut w.borrow_mut()))
}

/// Most array inputs of one batched call.
const MAX_INPUTS: usize = 8;

/// `label_table!(fn name(n) => "… {n} …")` defines `fn name(n: usize) -> Cow<'static, str>`
/// returning that `format!`, formatted once for n = 0..=16 and on demand beyond.
#[macro_export]
macro_rules! label_table {
    ($(#[$doc:meta])* fn $name:ident($n:ident) => $fmt:literal) => {
        $(#[$doc])*
        fn $name($n: usize) -> ::std::borrow::Cow<'static, str> {
            static TABLE: ::std::sync::LazyLock<Vec<String>> =
                ::std::sync::LazyLock::new(|| (0..=16usize).map(|$n| format!($fmt)).collect());
            match TABLE.get($n) {
                Some(s) => ::std::borrow::Cow::Borrowed(s.as_str()),
                None => ::std::borrow::Cow::Owned(format!($fmt)),
            }
        }
    };
}

/// Map a `(..., n)` joint array `theta` (argument name "theta", shape label `what`) to outputs
/// of shape `(..., *out_tail)`, `f` filling one element from one joint vector.
#[inline]
pub(crate) fn theta_map<'py, F>(
    py: Python<'py>,
    theta: &Bound<'py, PyAny>,
    n: usize,
    what: &str,
    out_tail: &[usize],
    f: F,
) -> PyResult<Arr<'py>>
where
    F: Fn(&[f64], &mut [f64]) -> mrkit::Result<()> + Sync,
{
    let x = array(theta, "theta")?;
    map_batch(py, &x, &[n], what, out_tail, f)
}

/// One array input of a batched call: its data, its batch shape and the width of one element.
#[derive(Default)]
pub(crate) struct Input<'a> {
    pub data: Cow<'a, [f64]>,
    pub batch: Vec<usize>,
    pub width: usize,
}

/// Check `a` against the element shape `tail` (label `what`) and borrow its data.
pub(crate) fn input<'a>(a: &'a ArrayArg<'_>, tail: &[usize], what: &str) -> PyResult<Input<'a>> {
    let batch = a.batch_shape(tail, what)?;
    Ok(Input {
        data: a.data()?,
        batch,
        width: tail.iter().product(),
    })
}

/// Apply `f` over the common batch shape of `ins` (each input has that batch shape or none,
/// in which case it is shared by every element). The output has shape `batch + out_tail`.
/// At most [`MAX_INPUTS`] inputs.
pub(crate) fn run_batch<'py, F>(
    py: Python<'py>,
    ins: &[Input<'_>],
    out_tail: &[usize],
    f: F,
) -> PyResult<Arr<'py>>
where
    F: Fn(&mut Workspace, &[&[f64]], &mut [f64]) -> mrkit::Result<()> + Sync,
{
    run_inputs(py, ins, None, out_tail, f)
}

/// [`run_batch`] on `ins` followed by `extra` when given (no need to gather them in one
/// buffer).
fn run_inputs<'py, F>(
    py: Python<'py>,
    ins: &[Input<'_>],
    extra: Option<&Input<'_>>,
    out_tail: &[usize],
    f: F,
) -> PyResult<Arr<'py>>
where
    F: Fn(&mut Workspace, &[&[f64]], &mut [f64]) -> mrkit::Result<()> + Sync,
{
    if ins.len() + usize::from(extra.is_some()) > MAX_INPUTS {
        return Err(internal("too many batched inputs"));
    }
    let batch = common_batch(ins, extra)?;
    let count: usize = batch.iter().product();
    let n_out: usize = out_tail.iter().product();
    let calls = validation_calls(ins, extra, count);
    let one = |k: usize, o: &mut [f64], ws: &mut Workspace| -> mrkit::Result<()> {
        let mut views: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
        let used = element(ins, extra, k, &mut views);
        f(ws, &views[..used], o)
    };
    let one = &one;
    let run = move |out: &mut [f64]| -> mrkit::Result<()> {
        if n_out == 0 {
            return with_ws(|ws| (0..calls).try_for_each(|k| one(k, &mut [], ws)));
        }
        // One workspace borrow per chunk.
        fill_chunks(count, n_out, Cost::Dynamics, out, |k0, o| {
            with_ws(|ws| {
                o.chunks_mut(n_out)
                    .enumerate()
                    .try_for_each(|(j, o)| one(k0 + j, o, ws))
            })
        })
    };
    let mut shape = batch;
    shape.extend_from_slice(out_tail);
    new_filled(py, &shape, detach(count), run)
}

/// The common batch shape of `ins` and `extra` (each has it or none).
fn common_batch(ins: &[Input<'_>], extra: Option<&Input<'_>>) -> PyResult<Vec<usize>> {
    let mut batch: Vec<usize> = Vec::new();
    for i in ins.iter().chain(extra) {
        if !i.batch.is_empty() {
            if batch.is_empty() {
                batch = i.batch.clone();
            } else if batch != i.batch {
                return Err(arg_error(
                    "batch shapes differ",
                    format!(
                        "{} and {} (give every batched argument the same leading axes)",
                        fmt_shape(&batch),
                        fmt_shape(&i.batch)
                    ),
                ));
            }
        }
    }
    Ok(batch)
}

/// How many calls validate a batch of `count` elements whose output is empty (n = 0 joints):
/// `count`, or one when no batched input holds any number either (e.g. theta of shape
/// (10**9, 10**9, 0)): every element is then the same call, made once instead of `count` times
/// (which would never end).
fn validation_calls(ins: &[Input<'_>], extra: Option<&Input<'_>>, count: usize) -> usize {
    if ins
        .iter()
        .chain(extra)
        .any(|i| !i.batch.is_empty() && i.width > 0)
    {
        count
    } else {
        count.min(1)
    }
}

/// The views of batch element `k` of `ins` then `extra` (an unbatched input is shared by every
/// element) into `views`; returns how many were written.
#[inline]
fn element<'a>(
    ins: &'a [Input<'_>],
    extra: Option<&'a Input<'_>>,
    k: usize,
    views: &mut [&'a [f64]; MAX_INPUTS],
) -> usize {
    let mut used = 0;
    for (v, i) in views.iter_mut().zip(ins.iter().chain(extra)) {
        *v = if i.batch.is_empty() {
            &i.data[..]
        } else {
            &i.data[k * i.width..(k + 1) * i.width]
        };
        used += 1;
    }
    used
}

/// One array argument of [`batch_call`]: the Python object, its argument name (for
/// conversion errors), the shape of one element and that shape's label (for shape errors).
pub(crate) struct Arg<'a, 'py> {
    pub obj: &'a Bound<'py, PyAny>,
    pub name: &'static str,
    pub tail: &'a [usize],
    pub what: &'a str,
}

impl<'a, 'py> Arg<'a, 'py> {
    #[inline]
    pub fn new(
        obj: &'a Bound<'py, PyAny>,
        name: &'static str,
        tail: &'a [usize],
        what: &'a str,
    ) -> Self {
        Arg {
            obj,
            name,
            tail,
            what,
        }
    }
}

/// Convert `args` and then `opt` (in that order, stopping at the first bad argument), check
/// their element shapes in the same order, and run `f` on every element of their common batch:
/// `f(ws, [one element of each arg], the element of opt if given, out)`. No heap allocation.
pub(crate) fn batch_call<'py, const K: usize, F>(
    py: Python<'py>,
    args: [Arg<'_, 'py>; K],
    opt: Option<Arg<'_, 'py>>,
    out_tail: &[usize],
    f: F,
) -> PyResult<Arr<'py>>
where
    F: Fn(&mut Workspace, [&[f64]; K], Option<&[f64]>, &mut [f64]) -> mrkit::Result<()> + Sync,
{
    const { assert!(K < MAX_INPUTS, "run_batch takes at most 8 inputs") };
    with_inputs(args, opt, |ins, extra| {
        let has_opt = extra.is_some();
        run_inputs(py, ins, extra, out_tail, |ws, v, o| {
            let each: [&[f64]; K] = std::array::from_fn(|j| v[j]);
            let extra = if has_opt { v.get(K).copied() } else { None };
            f(ws, each, extra, o)
        })
    })
}

/// Convert `args` and then `opt` (in that order, stopping at the first bad argument), check
/// their element shapes in the same order, and hand the inputs to `run`.
fn with_inputs<'py, const K: usize, R>(
    args: [Arg<'_, 'py>; K],
    opt: Option<Arg<'_, 'py>>,
    run: impl FnOnce(&[Input<'_>; K], Option<&Input<'_>>) -> PyResult<R>,
) -> PyResult<R> {
    let mut arrays: [Option<ArrayArg<'py>>; K] = std::array::from_fn(|_| None);
    for (slot, a) in arrays.iter_mut().zip(&args) {
        *slot = Some(array(a.obj, a.name)?);
    }
    let opt_array = match &opt {
        Some(a) => Some(array(a.obj, a.name)?),
        None => None,
    };
    let mut ins: [Input<'_>; K] = std::array::from_fn(|_| Input::default());
    for ((slot, a), x) in ins.iter_mut().zip(&args).zip(&arrays) {
        if let Some(x) = x {
            *slot = input(x, a.tail, a.what)?;
        }
    }
    let extra = match (&opt, &opt_array) {
        (Some(a), Some(x)) => Some(input(x, a.tail, a.what)?),
        _ => None,
    };
    run(&ins, extra.as_ref())
}

/// [`batch_call`] with M outputs, each allocated by NumPy and filled in place (no combined
/// array to slice from Python): output m has shape `batch + tails[m]`, and
/// `f(ws, [one element of each arg], the element of opt, [that element's block of each output])`.
/// The same argument checks, error messages, GIL release and threads as [`batch_call`]; a call
/// without batch axes goes straight to `f` on this thread's workspace.
pub(crate) fn batch_call_multi<'py, const K: usize, const M: usize, F>(
    py: Python<'py>,
    args: [Arg<'_, 'py>; K],
    opt: Option<Arg<'_, 'py>>,
    tails: [&[usize]; M],
    f: F,
) -> PyResult<[Arr<'py>; M]>
where
    F: Fn(&mut Workspace, [&[f64]; K], Option<&[f64]>, [&mut [f64]; M]) -> mrkit::Result<()> + Sync,
{
    const { assert!(K < MAX_INPUTS, "run_batch takes at most 8 inputs") };
    with_inputs(args, opt, |ins, extra| {
        let batch = common_batch(ins, extra)?;
        if batch.is_empty() {
            // One element: no batch bookkeeping, no chunking.
            let outs = try_array(|m| empty(py, tails[m]))?;
            // SAFETY: fresh C-contiguous arrays owned by this call and not visible to Python until
            // they are returned (with the GIL released no Python code can reach them either);
            // each output is a distinct array, so the M slices do not alias.
            let slices = try_array(|m| unsafe { outs[m].as_slice_mut() }.map_err(not_contiguous))?;
            let each: [&[f64]; K] = std::array::from_fn(|j| &ins[j].data[..]);
            let extra = extra.map(|e| &e.data[..]);
            with_ws(|ws| f(ws, each, extra, slices)).map_err(to_py)?;
            return Ok(outs);
        }
        let count: usize = batch.iter().product();
        let n_outs: [usize; M] = std::array::from_fn(|m| tails[m].iter().product());
        let calls = validation_calls(ins, extra, count);
        let outs = try_array(|m| {
            let mut shape = batch.clone();
            shape.extend_from_slice(tails[m]);
            empty(py, &shape)
        })?;
        // SAFETY: as for the single element above.
        let slices = try_array(|m| unsafe { outs[m].as_slice_mut() }.map_err(not_contiguous))?;
        let one = |k: usize, o: [&mut [f64]; M], ws: &mut Workspace| -> mrkit::Result<()> {
            let mut views: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
            element(ins, extra, k, &mut views);
            let each: [&[f64]; K] = std::array::from_fn(|j| views[j]);
            let opt = extra.map(|_| views[K]);
            f(ws, each, opt, o)
        };
        let one = &one;
        let run = move |outs: [&mut [f64]; M]| -> mrkit::Result<()> {
            if n_outs.iter().all(|&n| n == 0) {
                return with_ws(|ws| {
                    (0..calls).try_for_each(|k| one(k, std::array::from_fn(|_| &mut [][..]), ws))
                });
            }
            fill_chunks_multi(count, n_outs, Cost::Dynamics, outs, |k0, o| {
                with_ws(|ws| {
                    // The elements of this chunk, from any output that is not empty.
                    let len = n_outs
                        .iter()
                        .zip(&o)
                        .find(|(n, _)| **n > 0)
                        .map_or(0, |(n, s)| s.len() / n);
                    let mut m = 0;
                    let mut parts = o.map(|s| {
                        let p = s.chunks_mut(n_outs[m].max(1));
                        m += 1;
                        p
                    });
                    (0..len).try_for_each(|j| {
                        let blocks = std::array::from_fn(|m| parts[m].next().unwrap_or_default());
                        one(k0 + j, blocks, ws)
                    })
                })
            })
        };
        let res = if detach(count) {
            py.detach(|| run(slices))
        } else {
            run(slices)
        };
        res.map_err(to_py)?;
        Ok(outs)
    })
}

/// `[f(0)?, ..., f(M - 1)?]`.
fn try_array<T, const M: usize>(f: impl FnMut(usize) -> PyResult<T>) -> PyResult<[T; M]> {
    let items = (0..M).map(f).collect::<PyResult<Vec<T>>>()?;
    items
        .try_into()
        .map_err(|_| internal("output count mismatch"))
}

fn not_contiguous<E>(_: E) -> PyErr {
    internal("new array not contiguous")
}
