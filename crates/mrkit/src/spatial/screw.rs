//! Screw axes (book section 3.3.2.2): the normalized twist S = (ŝ, −ŝ × q + h ŝ) of a screw
//! through the point q with direction ŝ and pitch h, and back.

use nalgebra::{Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::{se3, so3};

/// The screw axis of a screw through `q` along `s` with pitch `h` (book eq. 3.81 ff.,
/// `ScrewToAxis` with ŝ normalized): `S = (ŝ, −ŝ × q + h ŝ)`, ŝ = s/‖s‖.
/// An infinite pitch `h = ±∞` is a pure translation: `S = (0, ±ŝ)` (q is irrelevant).
/// Fails if `s` is zero or `h` is NaN.
pub fn screw_axis(q: &Vector3<f64>, s: &Vector3<f64>, h: f64) -> Result<Vector6<f64>> {
    let n = so3::norm3(s);
    if !(n > 0.0) || !n.is_finite() {
        return Err(MrError::invalid(
            "s",
            "the screw direction must be a nonzero vector",
        ));
    }
    if h.is_nan() {
        return Err(MrError::invalid(
            "h",
            "the pitch must be a number (inf for a translation)",
        ));
    }
    let sh = s / n;
    if h.is_infinite() {
        let dir = if h > 0.0 { sh } else { -sh };
        return Ok(se3::join(&Vector3::zeros(), &dir));
    }
    Ok(se3::join(&sh, &(q.cross(&sh) + sh * h)))
}

/// The parameters (q, ŝ, h) of a screw axis or twist S = (ω, v): for ω ≠ 0, ŝ = ω/‖ω‖,
/// h = ω·v/‖ω‖², and q = ω × v/‖ω‖² is the point of the axis nearest the origin; for ω = 0
/// (a pure translation), q = 0, ŝ = v/‖v‖ and h = +∞. Fails for S = 0.
pub fn screw_parameters(s: &Vector6<f64>) -> Result<(Vector3<f64>, Vector3<f64>, f64)> {
    let (w, v) = se3::split(s);
    let n = so3::norm3(&w);
    if n > 0.0 {
        let n2 = n * n;
        if n2 > 0.0 {
            return Ok((w.cross(&v) / n2, w / n, w.dot(&v) / n2));
        }
        // ‖ω‖² underflows: work with the unit axis.
        let wh = w / n;
        return Ok((wh.cross(&v) / n, wh, wh.dot(&v) / n));
    }
    let nv = so3::norm3(&v);
    if nv > 0.0 {
        return Ok((Vector3::zeros(), v / nv, f64::INFINITY));
    }
    Err(MrError::invalid("S", "the zero twist has no screw axis"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reference_example_and_round_trip() {
        let s = screw_axis(&Vector3::new(3.0, 0.0, 0.0), &Vector3::z(), 2.0).unwrap();
        assert_eq!(s, Vector6::new(0.0, 0.0, 1.0, 0.0, -3.0, 2.0));
        let (q, sh, h) = screw_parameters(&s).unwrap();
        assert!((q - Vector3::new(3.0, 0.0, 0.0)).norm() < 1e-15);
        assert_eq!(sh, Vector3::z());
        assert_eq!(h, 2.0);
    }

    #[test]
    fn infinite_pitch_is_translation() {
        let s = screw_axis(
            &Vector3::new(1.0, 2.0, 3.0),
            &Vector3::new(0.0, 2.0, 0.0),
            f64::INFINITY,
        );
        assert_eq!(s.unwrap(), Vector6::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0));
        assert!(screw_axis(&Vector3::zeros(), &Vector3::zeros(), 1.0).is_err());
        assert!(screw_axis(&Vector3::zeros(), &Vector3::x(), f64::NAN).is_err());
    }
}
