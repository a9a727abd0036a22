//! Checked dense linear algebra for the iterative algorithms (IK, control, dynamics terms).
//!
//! nalgebra's SVD loops forever on a matrix holding NaN or infinite entries and panics
//! ("Singular value was NaN") when its sums of squares overflow (entries near 1e160 and above).
//! Every pseudo-inverse of the core goes through [`pinv`], which
//!
//! * refuses non-finite matrices with a [`MrError::Numerical`] naming the computation (as NumPy's
//!   `LinAlgError("SVD did not converge")`): a NaN there means the iteration that built the
//!   matrix has diverged or overflowed;
//! * scales the matrix by a power of two to max |aᵢⱼ| ∈ [1, 2) before the SVD (exact, and
//!   `pinv(cA) = pinv(A)/c`), so no intermediate over- or underflows for any finite input;
//! * bounds the SVD's iterations ([`SVD_MAX_ITERATIONS`]).

use nalgebra::allocator::Allocator;
use nalgebra::{DefaultAllocator, Dim, DimDiff, DimMin, DimMinimum, DimSub, OMatrix, U1};

use crate::error::{MrError, Result};

/// Implicit-shift QR sweeps allowed in one SVD (nalgebra's count, over all singular values). A
/// 6 × n Jacobian takes a few dozen; the cap only stops a pathological input from spinning.
pub const SVD_MAX_ITERATIONS: usize = 10_000;

/// `Err` naming `what` when any of `values` is NaN or infinite: the stop of an iterative
/// algorithm whose intermediate values have overflowed.
pub fn ensure_finite<'a>(what: &str, values: impl IntoIterator<Item = &'a f64>) -> Result<()> {
    if values.into_iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MrError::numerical(format!(
            "{what}: NaN or infinite intermediate values (the computation overflowed or \
             diverged); no solution can be computed from them"
        )))
    }
}

/// `2^k` for any k with a normal result, as a product of two representable powers (2^k itself
/// may not be representable on the way: 2^1074 overflows although 2^537 · 2^537 · x does not).
#[inline]
fn pow2_pair(k: i32) -> (f64, f64) {
    let a = k / 2;
    (2f64.powi(a), 2f64.powi(k - a))
}

/// The exponent e with 2^e ≤ a < 2^(e+1) for a finite a > 0 (subnormals included).
#[inline]
fn exponent(a: f64) -> i32 {
    // log2 is exact at powers of two and monotone, so floor(log2 a) is e up to the rounding of
    // a value just below a power of two, which the correction fixes.
    // For finite a > 0, log2 a lies in [−1074, 1024]: the cast is exact.
    let mut e = a.log2().floor() as i32;
    let (x, y) = pow2_pair(-e);
    if a * x * y >= 2.0 {
        e += 1;
    } else if a * x * y < 1.0 {
        e -= 1;
    }
    e
}

/// The Moore-Penrose pseudo-inverse of `m`, NumPy's `pinv(m, rcond)`: singular values at or
/// below `rcond` σ_max are dropped. `what` names the computation in the error for a non-finite
/// `m` (see the module documentation). A zero (or empty) matrix has the zero pseudo-inverse.
pub fn pinv<R, C>(m: &OMatrix<f64, R, C>, rcond: f64, what: &str) -> Result<OMatrix<f64, C, R>>
where
    R: DimMin<C>,
    C: Dim,
    DimMinimum<R, C>: DimSub<U1>,
    DefaultAllocator: Allocator<R, C>
        + Allocator<C, R>
        + Allocator<C>
        + Allocator<R>
        + Allocator<DimDiff<DimMinimum<R, C>, U1>>
        + Allocator<DimMinimum<R, C>, C>
        + Allocator<R, DimMinimum<R, C>>
        + Allocator<DimMinimum<R, C>>,
{
    ensure_finite(what, m.iter())?;
    let (r, c) = m.shape_generic();
    let amax = m.amax();
    if !(amax > 0.0) {
        // Zero or empty (nalgebra's SVD panics on an empty matrix).
        return Ok(OMatrix::zeros_generic(c, r));
    }
    let e = exponent(amax);
    let (x, y) = pow2_pair(-e);
    let scaled = m.map(|v| v * x * y);
    let svd = scaled
        .try_svd_unordered(true, true, f64::EPSILON, SVD_MAX_ITERATIONS)
        .ok_or_else(|| MrError::numerical(format!("{what}: SVD did not converge")))?;
    ensure_finite(what, svd.singular_values.iter())?;
    let smax = svd.singular_values.iter().copied().fold(0.0, f64::max);
    let p = svd
        .pseudo_inverse(rcond * smax)
        .map_err(|e| MrError::numerical(format!("{what}: pseudo-inverse failed: {e}")))?;
    // pinv(m) = pinv(2^-e m) 2^-e. Scaling back may overflow for a tiny, well-conditioned m
    // (entries near 1e-308 have a pseudo-inverse near 1e308): that result is refused too.
    let p = p.map(|v| v * x * y);
    ensure_finite(what, p.iter())?;
    Ok(p)
}

/// The SVD of a dynamic matrix for the solvers that need it whole (ranks, null spaces,
/// least-squares steps): non-finite entries are refused with an error naming `what`, and the
/// iterations are bounded by [`SVD_MAX_ITERATIONS`] (nalgebra's unbounded SVD can spin on
/// subnormal or non-finite entries).
pub fn svd(
    m: nalgebra::DMatrix<f64>,
    compute_u: bool,
    compute_v: bool,
    what: &str,
) -> Result<nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>> {
    ensure_finite(what, m.iter())?;
    if m.is_empty() {
        return Err(MrError::numerical(format!(
            "{what}: SVD of an empty matrix"
        )));
    }
    m.try_svd(compute_u, compute_v, f64::EPSILON, SVD_MAX_ITERATIONS)
        .ok_or_else(|| MrError::numerical(format!("{what}: SVD did not converge")))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, Matrix3, Matrix6};

    #[test]
    fn exponent_is_exact_at_and_between_powers_of_two() {
        for a in [
            1.0,
            1.5,
            2.0,
            0.75,
            1e300,
            1e-300,
            5e-324,
            f64::MAX,
            2f64.powi(-1022),
        ] {
            let e = exponent(a);
            let (x, y) = pow2_pair(-e);
            let s = a * x * y;
            assert!((1.0..2.0).contains(&s), "a = {a:e}: 2^-{e} a = {s}");
        }
    }

    #[test]
    fn pinv_is_the_inverse_of_an_invertible_matrix_at_every_scale() {
        let a = Matrix3::new(2.0, 1.0, 0.0, 0.5, 3.0, 1.0, 0.0, -1.0, 4.0);
        let inv = a.try_inverse().unwrap();
        for s in [1.0, 1e200, 1e-200] {
            let p = pinv(&(a * s), 1e-15, "test").unwrap();
            assert!(((p * s) - inv).amax() < 1e-14, "scale {s:e}");
        }
    }

    #[test]
    fn pinv_satisfies_the_penrose_identities_for_a_wide_rank_deficient_matrix() {
        // Rank 2, 3 × 5, entries near 1e250 (their squares overflow without the scaling).
        let u = DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 2.0, 1.0, -1.0, 3.0]);
        let v =
            DMatrix::from_row_slice(2, 5, &[1.0, 2.0, 0.0, -1.0, 1.0, 0.0, 1.0, 1.0, 2.0, -2.0]);
        let a = (&u * &v) * 1e250;
        let p = pinv(&a, 1e-15, "test").unwrap();
        let apa = &a * &p * &a;
        let pap = &p * &a * &p;
        assert!((&apa - &a).amax() < 1e-13 * a.amax());
        assert!((&pap - &p).amax() < 1e-13 * p.amax());
        let ap = &a * &p;
        assert!((&ap - ap.transpose()).amax() < 1e-13);
    }

    #[test]
    fn pinv_refuses_non_finite_and_handles_zero_and_empty() {
        let mut m = Matrix6::<f64>::identity();
        m[(2, 3)] = f64::NAN;
        let e = pinv(&m, 1e-15, "IKinBody").unwrap_err();
        assert!(matches!(e, MrError::Numerical { .. }));
        assert!(
            e.to_string().starts_with("IKinBody: NaN or infinite"),
            "{e}"
        );
        m[(2, 3)] = f64::INFINITY;
        assert!(pinv(&m, 1e-15, "x").is_err());
        assert_eq!(
            pinv(&Matrix6::zeros(), 1e-15, "x").unwrap(),
            Matrix6::zeros()
        );
        let empty = DMatrix::<f64>::zeros(6, 0);
        assert_eq!(pinv(&empty, 1e-15, "x").unwrap().shape(), (0, 6));
    }
}
