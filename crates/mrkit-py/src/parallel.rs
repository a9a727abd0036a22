//! The one batching engine of the bindings: every batched call (`convert::map_batch`,
//! `lie::map_broadcast`, `batch::batch_call`, `OpenChain.ik` over many targets) fills its output
//! through [`fill_chunks`], with one threshold policy.
//!
//! Policy: a batch releases the GIL from [`DETACH_MIN`] elements on (below that the release
//! costs more than the work), and is split over rayon's threads once its estimated work exceeds
//! the cost of waking them, about 200 µs. The estimate is the element count times the measured
//! cost of one element of the call's [`Cost`] class, so the thresholds are
//! 2048 elements for closed-form group, spatial and kinematics operations (~0.1 µs each; FK of a
//! 6-joint chain 0.19 µs), 256 for one dynamics pass of a chain (RNEA, ABA, CRBA: ~1 µs), 64 for
//! iterative solvers (inverse kinematics, 5 µs and more).
//! Work is handed out in chunks of several elements (four chunks per thread, at most
//! [`Cost::max_chunk`] elements each) so rayon's per-task overhead stays small; iterative solvers,
//! whose cost varies from element to element, take one element per task.

/// Batches with at least this many elements release the GIL while they run.
pub(crate) const DETACH_MIN: usize = 16;

/// The cost class of one batch element (see the module's policy).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Cost {
    /// A closed-form group, spatial or kinematics operation (exp, log, FK, Jacobian): ~0.1 µs.
    Cheap,
    /// One dynamics pass over a chain (RNEA, ABA, CRBA): ~1 µs.
    Dynamics,
    /// An iterative solve (numerical IK): 5 µs and more, varying with the element.
    Iterative,
}

impl Cost {
    /// Batches of at least this many elements run on rayon's threads (≈ 200 µs of work).
    pub(crate) fn parallel_min(self) -> usize {
        match self {
            Cost::Cheap => 2048,
            Cost::Dynamics => 256,
            Cost::Iterative => 64,
        }
    }

    /// The most elements one rayon task takes.
    fn max_chunk(self) -> usize {
        match self {
            Cost::Cheap => 4096,
            Cost::Dynamics => 1024,
            Cost::Iterative => 1,
        }
    }
}

/// Whether a batch of `count` elements releases the GIL.
pub(crate) fn detach(count: usize) -> bool {
    count >= DETACH_MIN
}

/// Fill `out`, `count` blocks of `n_out` numbers, by `chunk(k0, block)`: `block` holds the
/// outputs of elements `k0, k0 + 1, ...` (a whole number of them). Serial batches are one chunk
/// (one workspace borrow, one set-up); large ones are split over rayon's threads by the policy.
/// With `n_out == 0` there is nothing to split: `chunk(0, [])` runs once and validates.
pub(crate) fn fill_chunks<F>(
    count: usize,
    n_out: usize,
    cost: Cost,
    out: &mut [f64],
    chunk: F,
) -> mrkit::Result<()>
where
    F: Fn(usize, &mut [f64]) -> mrkit::Result<()> + Sync,
{
    if n_out == 0 || count < cost.parallel_min() {
        return chunk(0, out);
    }
    use rayon::prelude::*;
    let per = (count / (4 * rayon::current_num_threads().max(1))).clamp(1, cost.max_chunk());
    out.par_chunks_mut(n_out * per)
        .enumerate()
        .try_for_each(|(c, o)| chunk(c * per, o))
}

/// [`fill_chunks`] for M outputs at once: `outs[m]` holds `count` blocks of `n_outs[m]` numbers
/// and `chunk(k0, blocks)` receives, for every output, the blocks of elements `k0, k0 + 1, ...`
/// (the same elements in each), with the same policy.
pub(crate) fn fill_chunks_multi<const M: usize, F>(
    count: usize,
    n_outs: [usize; M],
    cost: Cost,
    outs: [&mut [f64]; M],
    chunk: F,
) -> mrkit::Result<()>
where
    F: Fn(usize, [&mut [f64]; M]) -> mrkit::Result<()> + Sync,
{
    if n_outs.iter().all(|&n| n == 0) || count < cost.parallel_min() {
        return chunk(0, outs);
    }
    use rayon::prelude::*;
    let per = (count / (4 * rayon::current_num_threads().max(1))).clamp(1, cost.max_chunk());
    let mut rest = outs;
    let tasks: Vec<[&mut [f64]; M]> = (0..count.div_ceil(per))
        .map(|c| {
            let len = per.min(count - c * per);
            std::array::from_fn(|m| {
                let (head, tail) = std::mem::take(&mut rest[m]).split_at_mut(len * n_outs[m]);
                rest[m] = tail;
                head
            })
        })
        .collect();
    tasks
        .into_par_iter()
        .enumerate()
        .try_for_each(|(c, o)| chunk(c * per, o))
}
