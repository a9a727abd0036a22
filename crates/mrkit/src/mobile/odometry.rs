//! Odometry (book section 13.4): the chassis configuration `q = (φ, x, y)` from wheel-angle
//! increments, integrating the body twist exactly.
//!
//! Wheel increments Δθ over one step give the body twist held for unit time `V_b = F Δθ =
//! (ω_bz, v_bx, v_by)`. Its exact integral, expressed in {b} at the start of the step, is
//! (eqs. 13.35-13.36)
//!
//! ```text
//! ω_bz = 0:  Δq_b = (0, v_bx, v_by)
//! ω_bz ≠ 0:  Δq_b = (ω_bz,
//!                    (v_bx sin ω_bz + v_by (cos ω_bz − 1)) / ω_bz,
//!                    (v_by sin ω_bz + v_bx (1 − cos ω_bz)) / ω_bz)
//! ```
//!
//! and `q_{k+1} = q_k + [[1, 0, 0], [0, cos φ_k, −sin φ_k], [0, sin φ_k, cos φ_k]] Δq_b`.
//! Both branches are one formula with `s = sin ω/ω` and `c = (1 − cos ω)/ω = 2 sin²(ω/2)/ω`,
//! which have no cancellation for small ω (s → 1, c → 0 continuously at ω = 0).

use super::omni::WheeledBase;
use super::{check_finite, check_len};
use crate::error::{MrError, Result};

/// `Δq_b`: the displacement in the start frame {b_k} after following `V_b` for unit time.
pub fn body_displacement(vb: &[f64; 3]) -> [f64; 3] {
    let [w, vx, vy] = *vb;
    let (s, c) = if w == 0.0 {
        (1.0, 0.0)
    } else {
        let h = (0.5 * w).sin();
        (w.sin() / w, 2.0 * h * h / w)
    };
    [w, vx * s - vy * c, vy * s + vx * c]
}

/// One step: `q` followed by the body twist `vb` for unit time.
pub fn integrate_twist(q: &[f64; 3], vb: &[f64; 3]) -> [f64; 3] {
    let d = body_displacement(vb);
    let (sp, cp) = q[0].sin_cos();
    [
        q[0] + d[0],
        q[1] + cp * d[1] - sp * d[2],
        q[2] + sp * d[1] + cp * d[2],
    ]
}

/// Odometry over N steps: `increments` holds N rows of m wheel-angle increments (row-major),
/// `out` receives the N configurations after each step (row-major N × 3).
pub fn odometry(base: &WheeledBase, q0: &[f64], increments: &[f64], out: &mut [f64]) -> Result<()> {
    check_len("q0", q0, 3)?;
    check_finite("dtheta", increments)?;
    let m = base.n_wheels();
    if !increments.len().is_multiple_of(m) || out.len() * m != increments.len() * 3 {
        return Err(MrError::shape(
            "dtheta",
            format!("(N, {m}) wheel increments"),
            format!("{} values", increments.len()),
        ));
    }
    let mut q = [q0[0], q0[1], q0[2]];
    for (du, o) in increments.chunks(m).zip(out.chunks_mut(3)) {
        q = integrate_twist(&q, &base.body_twist(du));
        o.copy_from_slice(&q);
    }
    Ok(())
}
