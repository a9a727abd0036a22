//! Time-optimal time scaling along a path θ(s), s ∈ [0, 1] (book section 9.4).
//!
//! Restricted to the path, the dynamics `τ = M(θ)θ̈ + c(θ, θ̇) + g(θ)` become (eq. 9.32)
//! `τ = m(s) s̈ + c(s) ṡ² + g(s)` with `m(s) = M(θ) θ'`, `c(s) = M(θ) θ'' + θ'ᵀΓ(θ)θ'` and
//! `g(s) = g(θ)`. Torque limits `τ_min ≤ τ ≤ τ_max` bound s̈ at each state by the motion cone
//! `L(s, ṡ) ≤ s̈ ≤ U(s, ṡ)` (eqs. 9.34 to 9.36), and the velocity limit curve `ṡ_lim(s)` is where
//! L = U. The solver is the book's bang-bang algorithm (section 9.4.2): integrate s̈ = L backward
//! from (1, 0); integrate s̈ = U forward from (0, 0) until it meets that curve (done) or the
//! velocity limit curve; in the latter case bisect on ṡ to find the curve s̈ = L that touches the
//! velocity limit curve tangentially, integrate it backward to the forward curve (a switch from U
//! to L) and restart forward from the tangent point (a switch from L to U).
//!
//! Implementation notes. Curves are integrated in s with x = ṡ² as the state
//! (dx/ds = 2 s̈, classical RK4 on a uniform grid), which removes the singularity of
//! dt = ds/ṡ at the rest states. All constraints (torques, optional joint accelerations
//! |θ' s̈ + θ'' ṡ²| ≤ a_max, optional joint velocities |θ' ṡ| ≤ v_max) are rows of one form,
//! `lo ≤ a s̈ + b ṡ² + c ≤ hi`; a row with a = 0 bounds the speed only (a velocity cap). Beyond the
//! book, the profile may slide along a velocity cap wherever the cap's slope lies inside the motion
//! cone (for a straight joint-space line with velocity limits that is the trapezoid's cruise).
//! The returned trajectory is evaluated at any time by Hermite interpolation of (s, ṡ) between
//! grid samples with s̈ taken from the active bound at the interpolated state, so the torque limits
//! hold at every instant, not only at grid points.
//!
//! Where θ'(s) = 0 (the ends of a rest-to-rest path, a via point where the path stops) every
//! row's a_i vanishes: s̈ is free there and the cone's bounds grow like 1/|s − s*| next to it.
//! Stiff steps become chord or implicit steps; where the bang-bang construction still fails
//! numerically (or its profile fails its self-check) the greedy pass along the controllable set
//! builds the profile (docs/trajectory.md has the evidence for this order).
//!
//! Files: `constraints` (rows, motion cone, velocity limit curve), `integrate` (the integrator
//! and its stiff steps), `bang_bang` (section 9.4.2), `controllable` (the controllable set and
//! the greedy fallback), `profile` (the result and its evaluation).

mod bang_bang;
mod constraints;
mod controllable;
mod integrate;
mod profile;

use bang_bang::*;
pub use constraints::*;
use controllable::*;
use integrate::*;
pub use profile::*;

use crate::error::{MrError, Result};

/// The time-optimal time scaling for the constraints `cons` along s ∈ [0, 1], starting and
/// ending at rest (section 9.4.2). Errors name the place where the path is infeasible.
pub fn time_optimal<C: PathConstraints>(cons: &C, opts: Options) -> Result<TimeOptimal> {
    if opts.grid < 10 || opts.grid > MAX_GRID {
        return Err(MrError::invalid(
            "grid",
            format!(
                "use 10 to {MAX_GRID} integration steps (memory and time grow linearly), got {}",
                opts.grid
            ),
        ));
    }
    if opts.bisections > MAX_BISECTIONS {
        return Err(MrError::invalid(
            "bisections",
            format!("use at most {MAX_BISECTIONS} (60 reach double precision)"),
        ));
    }
    let mut sv = Solver::new(cons, opts);
    check_rows(&sv)?;
    // Feasibility at rest at both ends and of the speed bounds along the grid.
    for k in 0..=opts.grid {
        let s = k as f64 / opts.grid as f64;
        let (xl, xh, _) = sv.xhi(s);
        if xl > xh || xh < 0.0 {
            return Err(MrError::infeasible(
                "limits",
                format!(
                    "infeasible: at s = {s:.4} no acceleration along the path satisfies the limits at any speed"
                ),
            ));
        }
        if (k == 0 || k == opts.grid) && xl > 0.0 {
            return Err(MrError::infeasible(
                "limits",
                format!(
                    "infeasible: at s = {s} the limits cannot hold the robot at rest (for \
                     example gravity beyond the torque limits); the path must start and end at rest"
                ),
            ));
        }
    }

    let (l0, u0) = sv.cone(0.0, 0.0);
    if u0 <= 0.0 || l0 > u0 {
        return Err(MrError::infeasible(
            "limits",
            format!(
                "infeasible: the limits cannot hold the robot at rest at s = 0 and start it along \
                 the path (maximum acceleration U(0, 0) = {u0:.4} ≤ 0; for example gravity \
                 beyond the torque limits)"
            ),
        ));
    }
    // At rest at either end the torques must balance gravity (s̈ = 0 inside the cone): before
    // t = 0 and after t = T the robot stays there.
    for (se, (l, u)) in [(0.0, (l0, u0)), (1.0, sv.cone(1.0, 0.0))] {
        if l > 0.0 || u < 0.0 {
            return Err(MrError::infeasible(
                "limits",
                format!(
                    "infeasible: at s = {se} the limits cannot hold the robot at rest (the \
                     torques cannot balance gravity there: L = {l:.4}, U = {u:.4} at rest \
                     exclude s̈ = 0); the path must start and end at rest"
                ),
            ));
        }
    }
    let (l1, u1) = sv.cone(1.0, 0.0);
    if l1 >= 0.0 || l1 > u1 {
        return Err(MrError::infeasible(
            "limits",
            format!(
                "infeasible: the limits cannot hold the robot at rest at s = 1 (minimum \
                 acceleration L(1, 0) = {l1:.4} ≥ 0; for example gravity beyond the torque limits)"
            ),
        ));
    }
    // Step 2: the final curve F, integrated backward from (1, 0) with L.
    // Stiff steps (θ'(s) nearly vanishing near the end) are implicit. Should F still stall
    // (reach zero speed or an empty cone), feasibility is decided on the controllable set K below
    // (its recursion is the same implicit step, so it does not stall on a feasible path) and the
    // greedy pass along K builds the profile.
    let mut fcurve = Curve::new();
    sv.implicit_back = true;
    let f_stop = sv.integrate(1.0, 0.0, -1.0, Mode::Min, None, &mut fcurve);
    let f_ok = !matches!(f_stop, Stop::Empty | Stop::Zero | Stop::NonFinite);
    let kcurve = controllable_curve(&mut sv);
    // Feasibility: the controllable set must contain an admissible speed everywhere.
    for k in 0..=opts.grid {
        let s = k as f64 * sv.h;
        let (xl, _, _) = sv.xhi(s);
        if kcurve.x[k] < xl * (1.0 - 1e-9) {
            return Err(MrError::infeasible(
                "limits",
                format!(
                    "infeasible: from s = {s:.4} on, the robot cannot both respect the limits \
                     and stop at s = 1 (the controllable speeds fall below the minimum speed)"
                ),
            ));
        }
    }
    if !f_ok {
        let (pieces, switches) = greedy(&mut sv, &kcurve)?;
        return assemble(&mut sv, pieces, switches);
    }
    let bb = bang_bang(&mut sv, &fcurve, &kcurve)
        .and_then(|(pieces, switches)| assemble(&mut sv, pieces, switches))
        .and_then(|r| consistent(&mut sv, r));
    match bb {
        Ok(r) => Ok(r),
        // The book's construction can fail numerically where the path nearly stops in joint
        // space (θ'(s) ≈ 0) at speed; the greedy pass along the controllable set always works.
        Err(MrError::Numerical { .. }) => {
            let (pieces, switches) = greedy(&mut sv, &kcurve)?;
            assemble(&mut sv, pieces, switches)
        }
        Err(e) => Err(e),
    }
}

/// Largest accepted `grid` (the rows are cached at 2 grid + 1 points).
pub const MAX_GRID: usize = 100_000;

/// Largest accepted number of bisections.
pub const MAX_BISECTIONS: usize = 200;

/// Every cached row finite, and s̈ bounded somewhere on every grid interval. Where θ'(s) = 0
/// every row's a_i vanishes and s̈ is free (a zero-inertia point of all rows at once: the ends
/// of a rest-to-rest path, a via point where the path stops); that is fine at isolated points,
/// but at two neighbouring grid points it means the path stands still on a stretch (or the
/// dynamics are zero), where nothing bounds the speed and the time scaling is undefined.
fn check_rows<C: PathConstraints>(sv: &Solver<'_, C>) -> Result<()> {
    let h = sv.h;
    for (k, rows) in sv.cache.iter().enumerate() {
        if let Some(r) = rows
            .iter()
            .find(|r| !(r.a.is_finite() && r.b.is_finite() && r.c.is_finite()))
        {
            return Err(MrError::invalid(
                "dynamics",
                format!(
                    "non-finite path dynamics at s = {:.6} (row a = {}, b = {}, c = {})",
                    k as f64 * 0.5 * h,
                    r.a,
                    r.b,
                    r.c
                ),
            ));
        }
    }
    let free = |k: usize| sv.cache[2 * k].iter().all(|r| r.a == 0.0);
    for k in 0..sv.opts.grid {
        if free(k) && free(k + 1) {
            let (a, b) = (k as f64 * h, (k + 1) as f64 * h);
            let what = if (0..=sv.opts.grid).all(free) {
                "everywhere: the path does not move (zero length) or the dynamics are zero"
                    .to_string()
            } else {
                format!("on [{a:.6}, {b:.6}]: the path stands still there")
            };
            return Err(MrError::invalid(
                "path",
                format!(
                    "no constraint involves the path acceleration (θ'(s) = 0 {what}), so                      nothing bounds the time scaling"
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// θ = D s, unit mass: τ = D s̈, |τ| ≤ F.
    struct DoubleIntegrator {
        d: f64,
    }
    impl PathDynamics for DoubleIntegrator {
        fn dof(&self) -> usize {
            1
        }
        fn eval(
            &self,
            _s: f64,
            m: &mut [f64],
            c: &mut [f64],
            g: &mut [f64],
            dq: &mut [f64],
            ddq: &mut [f64],
        ) {
            m[0] = self.d;
            c[0] = 0.0;
            g[0] = 0.0;
            dq[0] = self.d;
            ddq[0] = 0.0;
        }
    }

    #[test]
    fn double_integrator_is_bang_bang() {
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: None,
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let r = time_optimal(&cons, Options::default()).unwrap();
        // distance 2 at acceleration 3: T = 2 √(D/a) = 2 √(2/3)
        let want = 2.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            (r.total_time - want).abs() < 1e-9 * want,
            "{} vs {want}",
            r.total_time
        );
        assert_eq!(r.switches.len(), 1);
        assert!((r.switches[0].s - 0.5).abs() < 1e-9);
    }

    #[test]
    fn double_integrator_with_velocity_limit_is_a_trapezoid() {
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: Some(vec![1.0]),
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let r = time_optimal(&cons, Options::default()).unwrap();
        // θ: 0 → 2, v = 1, a = 3: T = D/v + v/a
        let want = 2.0 / 1.0 + 1.0 / 3.0;
        assert!(
            (r.total_time - want).abs() < 1e-9 * want,
            "{} vs {want}",
            r.total_time
        );
    }

    #[test]
    fn greedy_fallback_is_near_optimal_and_inside_the_cone() {
        // The fallback alone on the double integrator: first-order close to the bang-bang time,
        // and every evaluated state (grid points, between them and both ends) inside the cone.
        let di = DoubleIntegrator { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: None,
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &di,
            limits: &lim,
        };
        let mut sv = Solver::new(&cons, Options::default());
        let kc = controllable_curve(&mut sv);
        let (pieces, switches) = greedy(&mut sv, &kc).unwrap();
        let r = assemble(&mut sv, pieces, switches).unwrap();
        let want = 2.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            (r.total_time - want).abs() < 2e-3 * want,
            "{}",
            r.total_time
        );
        let mut rows = Vec::new();
        for i in 0..=5000 {
            let t = r.total_time * i as f64 / 5000.0;
            let (s, sd, sdd) = r.eval(&cons, t, &mut rows);
            cons.rows(s, &mut rows);
            let tau = rows[0].a * sdd + rows[0].b * sd * sd + rows[0].c;
            assert!(tau.abs() <= 3.0 * (1.0 + 1e-12), "t = {t}: tau = {tau}");
        }
    }

    /// θ = D (3s² − 2s³), unit mass: the same straight segment as [`DoubleIntegrator`], with
    /// θ'(0) = θ'(1) = 0 (a rest-to-rest path). The time-optimal motion does not depend on the
    /// parametrization of the segment: T = 2 √(D/a) again.
    struct ClampedCubic {
        d: f64,
    }
    impl PathDynamics for ClampedCubic {
        fn dof(&self) -> usize {
            1
        }
        fn eval(
            &self,
            s: f64,
            m: &mut [f64],
            c: &mut [f64],
            g: &mut [f64],
            dq: &mut [f64],
            ddq: &mut [f64],
        ) {
            dq[0] = self.d * 6.0 * s * (1.0 - s);
            ddq[0] = self.d * (6.0 - 12.0 * s);
            m[0] = dq[0];
            c[0] = ddq[0];
            g[0] = 0.0;
        }
    }

    #[test]
    fn rest_to_rest_path_has_the_parametrization_free_optimum() {
        let p = ClampedCubic { d: 2.0 };
        let lim = Limits {
            tau_min: vec![-3.0],
            tau_max: vec![3.0],
            vel_max: None,
            acc_max: None,
        };
        let cons = DynamicsConstraints {
            dynamics: &p,
            limits: &lim,
        };
        let r = time_optimal(&cons, Options::default()).unwrap();
        // Never faster than the optimum; first-order next to the zero-tangent ends (chord steps,
        // or the greedy pass): 0.23 % slower at grid 2000.
        let want = 2.0 * (2.0f64 / 3.0).sqrt();
        assert!(
            r.total_time >= want * (1.0 - 1e-9) && r.total_time <= want * 1.005,
            "{} vs {want}",
            r.total_time
        );
        assert!(r.sdot.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn exercise_9_6_cone() {
        let rows = [
            Row {
                a: 1.0,
                b: 3.0,
                c: 0.0,
                lo: -10.0,
                hi: 10.0,
            },
            Row {
                a: -1.0,
                b: -3.0,
                c: 5.0,
                lo: -10.0,
                hi: 10.0,
            },
        ];
        let per = motion_cone_rows(&rows, 4.0);
        assert_eq!(per[0], (-22.0, -2.0));
        assert_eq!(per[1], (-17.0, 3.0));
        assert_eq!(motion_cone(&rows, 4.0), (-17.0, -2.0));
    }
}
