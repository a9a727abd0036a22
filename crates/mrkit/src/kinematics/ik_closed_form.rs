//! Closed-form inverse kinematics of 6R arms on the product-of-exponentials model (book
//! section 6.1): every solution of `T = e^{[S1]θ1} ⋯ e^{[S6]θ6} M`, found from the geometry of
//! the space screw axes with the Paden-Kahan subproblems of [`super::subproblems`].
//!
//! Two structures are detected from the screw axes (with the tolerance [`GEOMETRY_TOL`]):
//!
//! - **spherical wrist** (Pieper's condition: axes 4, 5, 6 meet in one point `w`, the PUMA-type
//!   arm of section 6.1.1, ABB/KUKA style arms): `e4 e5 e6` fixes `w`, so the wrist centre
//!   `p_w = T M⁻¹ w = e1 e2 e3 w` gives θ1..θ3 by a 3R position problem, solved when two of the
//!   first three axes intersect (subproblems 3 then 2) or are parallel (subproblem 4, 3, 1);
//!   then `e4 e5 e6 = (e1 e2 e3)⁻¹ T M⁻¹` gives θ4, θ5 (subproblem 2) and θ6 (subproblem 1).
//!   Up to 4 × 2 = 8 solutions.
//! - **three parallel axes** (axes 2, 3, 4 parallel, axes 5 and 6 intersecting: the UR family,
//!   section 4.1.2's UR5): `e2 e3 e4` preserves the component along `ω2` of every point and is
//!   a rotation about `ω2`, so θ1 (subproblem 4 on the point where axes 5 and 6 meet), θ5
//!   (subproblem 4 on `ω6`), θ6 (subproblem 1), then θ2, θ3 (planar 2R: subproblems 3 and 1)
//!   and θ4 (subproblem 1). Up to 2 × 2 × 2 = 8 solutions.
//!
//! Every candidate is checked by forward kinematics, polished by Newton steps when it misses T
//! by more than [`REACH_TOL`], dropped if it still misses, wrapped into the joint limits
//! (dropped when no 2π shift fits) and de-duplicated.
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

use super::fk::{fk_space_unchecked, screw_exp};
use super::jacobian::jacobian_body;
use super::subproblems::{Axis, sp1, sp2, sp3, sp4};
use crate::error::{MrError, Result};
use crate::lie::se3;
use crate::model::OpenChain;

/// Tolerance of the structure tests on the screw axes (parallel directions, intersecting lines),
/// and of the subproblems.
pub const GEOMETRY_TOL: f64 = 1e-9;
/// A solution reaches T when every entry of `FK(θ) − T` is at most this (times `max(1, |p|)`).
pub const REACH_TOL: f64 = 1e-10;
/// Two solutions are the same when their joint values agree to this modulo 2π.
const SAME_TOL: f64 = 1e-7;

/// How the first three joints are solved for the wrist centre in the spherical-wrist case.
#[derive(Clone, Copy, Debug)]
enum Shoulder {
    /// Axes 1 and 2 meet at the point: θ3 by subproblem 3, then θ1, θ2 by subproblem 2.
    Axes12Meet(Vector3<f64>),
    /// Axes 2 and 3 meet at the point: θ1 by subproblem 3, then θ2, θ3 by subproblem 2.
    Axes23Meet(Vector3<f64>),
    /// Axes 2 and 3 parallel: θ1 by subproblem 4, θ3 by 3, θ2 by 1.
    Axes23Parallel,
    /// Axes 1 and 2 parallel: θ3 by subproblem 4, θ2 by 3, θ1 by 1.
    Axes12Parallel,
}

/// The structure a 6R chain admits.
#[derive(Clone, Copy, Debug)]
enum Kind {
    SphericalWrist {
        w: Vector3<f64>,
        shoulder: Shoulder,
    },
    /// Axes 2, 3, 4 parallel; `c`: where axes 5 and 6 meet.
    ThreeParallel {
        c: Vector3<f64>,
    },
}

/// A closed-form solver detected on a chain: see the module documentation.
#[derive(Clone, Debug)]
pub struct ClosedFormIk {
    kind: Kind,
    axes: [Axis; 6],
    screws: [Vector6<f64>; 6],
    m_inv: Matrix4<f64>,
}

fn parallel(a: &Axis, b: &Axis) -> bool {
    a.w.cross(&b.w).norm() < GEOMETRY_TOL
}

/// Distance of the point `p` from the line of `a`.
fn line_distance(a: &Axis, p: &Vector3<f64>) -> f64 {
    let d = p - a.r;
    (d - a.w * a.w.dot(&d)).norm()
}

/// The point where two non-parallel axes meet, `None` when they are parallel or skew.
fn meet(a: &Axis, b: &Axis) -> Option<Vector3<f64>> {
    let n = a.w.cross(&b.w);
    let n2 = n.norm_squared();
    if n2.sqrt() < GEOMETRY_TOL {
        return None;
    }
    let d = b.r - a.r;
    if d.dot(&n).abs() / n2.sqrt() > GEOMETRY_TOL * d.norm().max(1.0) {
        return None;
    }
    let s = d.cross(&b.w).dot(&n) / n2;
    Some(a.r + a.w * s)
}

/// Apply a rigid transform to a point.
fn tp(t: &Matrix4<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    t.fixed_view::<3, 3>(0, 0) * p + t.fixed_view::<3, 1>(0, 3)
}

/// A unit vector perpendicular to the unit vector `w`.
fn any_perp(w: &Vector3<f64>) -> Vector3<f64> {
    let e = if w.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    w.cross(&e).normalize()
}

impl ClosedFormIk {
    /// Detect the closed-form structure of `chain`; `Err(reason)` when it admits none.
    pub fn detect(chain: &OpenChain) -> std::result::Result<Self, String> {
        if chain.dof() != 6 {
            return Err(format!(
                "closed-form IK needs 6 joints, the chain has {}",
                chain.dof()
            ));
        }
        let mut axes = [Axis {
            w: Vector3::zeros(),
            r: Vector3::zeros(),
        }; 6];
        let mut screws = [Vector6::zeros(); 6];
        for (i, s) in chain.screws_space().iter().enumerate() {
            let w = Vector3::new(s[0], s[1], s[2]);
            let v = Vector3::new(s[3], s[4], s[5]);
            if (w.norm() - 1.0).abs() > 1e-6 || w.dot(&v).abs() > 1e-6 {
                return Err(format!(
                    "closed-form IK needs revolute joints of pitch 0, joint {} is not",
                    i + 1
                ));
            }
            axes[i] = Axis { w, r: w.cross(&v) };
            screws[i] = *s;
        }
        let kind = Self::spherical_wrist(&axes)
            .or_else(|| Self::three_parallel(&axes))
            .ok_or_else(|| {
                "the chain has neither a spherical wrist (axes 4, 5, 6 meeting in a point, with \
                 two of axes 1 to 3 meeting or parallel) nor three parallel axes (2, 3, 4, with \
                 axes 5 and 6 meeting)"
                    .to_string()
            })?;
        Ok(ClosedFormIk {
            kind,
            axes,
            screws,
            m_inv: se3::inverse(chain.home()),
        })
    }

    fn spherical_wrist(a: &[Axis; 6]) -> Option<Kind> {
        let w = meet(&a[3], &a[4])?;
        if line_distance(&a[5], &w) > GEOMETRY_TOL || parallel(&a[4], &a[5]) {
            return None;
        }
        let off = |ax: &Axis, p: &Vector3<f64>| line_distance(ax, p) > GEOMETRY_TOL;
        let shoulder =
            if let Some(p) = meet(&a[0], &a[1]).filter(|p| off(&a[2], p) && off(&a[2], &w)) {
                Shoulder::Axes12Meet(p)
            } else if let Some(p) = meet(&a[1], &a[2]).filter(|p| off(&a[0], p)) {
                Shoulder::Axes23Meet(p)
            } else if parallel(&a[1], &a[2])
                && !parallel(&a[0], &a[1])
                && off(&a[2], &a[1].r)
                && off(&a[2], &w)
            {
                Shoulder::Axes23Parallel
            } else if parallel(&a[0], &a[1]) && !parallel(&a[2], &a[0]) && off(&a[1], &a[0].r) {
                Shoulder::Axes12Parallel
            } else {
                return None;
            };
        Some(Kind::SphericalWrist { w, shoulder })
    }

    fn three_parallel(a: &[Axis; 6]) -> Option<Kind> {
        if !(parallel(&a[1], &a[2]) && parallel(&a[1], &a[3])) || parallel(&a[0], &a[1]) {
            return None;
        }
        if parallel(&a[4], &a[1]) || line_distance(&a[2], &a[1].r) < GEOMETRY_TOL {
            return None;
        }
        let c = meet(&a[4], &a[5])?;
        Some(Kind::ThreeParallel { c })
    }

    /// A short description of the solver: "spherical wrist" or "three parallel axes".
    pub fn describe(&self) -> &'static str {
        match self.kind {
            Kind::SphericalWrist { .. } => "spherical wrist",
            Kind::ThreeParallel { .. } => "three parallel axes",
        }
    }

    fn e(&self, i: usize, th: f64) -> Matrix4<f64> {
        screw_exp(&self.screws[i], th)
    }

    /// The candidate solutions (unchecked) for the target `t`.
    pub fn candidates(&self, t: &Matrix4<f64>) -> Vec<[f64; 6]> {
        let g0 = t * self.m_inv;
        match self.kind {
            Kind::SphericalWrist { w, shoulder } => self.solve_wrist(&g0, &w, shoulder),
            Kind::ThreeParallel { c } => self.solve_parallel(&g0, &c),
        }
    }

    /// θ1..θ3 with `e1 e2 e3 w = p`, then the wrist angles from `Q = (e1 e2 e3)⁻¹ g0`.
    fn solve_wrist(&self, g0: &Matrix4<f64>, w: &Vector3<f64>, sh: Shoulder) -> Vec<[f64; 6]> {
        let a = &self.axes;
        let tol = GEOMETRY_TOL;
        let p = tp(g0, w);
        let mut arm: Vec<[f64; 3]> = Vec::new();
        match sh {
            Shoulder::Axes12Meet(c) => {
                for t3 in sp3(&a[2], w, &c, (p - c).norm(), tol) {
                    let w3 = a[2].rotate(t3, w);
                    let (a1, a2) = (Axis { w: a[0].w, r: c }, Axis { w: a[1].w, r: c });
                    for (t1, t2) in sp2(&a1, &a2, &w3, &p, tol) {
                        arm.push([t1, t2, t3]);
                    }
                }
            }
            Shoulder::Axes23Meet(c) => {
                for t1 in sp3(&a[0], &c, &p, (w - c).norm(), tol) {
                    let q = a[0].rotate(-t1, &p);
                    let (a2, a3) = (Axis { w: a[1].w, r: c }, Axis { w: a[2].w, r: c });
                    for (t2, t3) in sp2(&a2, &a3, w, &q, tol) {
                        arm.push([t1, t2, t3]);
                    }
                }
            }
            Shoulder::Axes23Parallel => {
                for t1 in self.plane_angle(0, 1, &p, w) {
                    let q = a[0].rotate(-t1, &p);
                    for (t2, t3) in self.planar_2r(1, 2, w, &q) {
                        arm.push([t1, t2, t3]);
                    }
                }
            }
            Shoulder::Axes12Parallel => {
                // ω1ᵀ(e3 w) = ω1ᵀ p: subproblem 4 on axis 3.
                let d = a[0].w.dot(&(p - a[2].r));
                for t3 in sp4(&a[2].w, &a[0].w, &(w - a[2].r), d, tol) {
                    let w3 = a[2].rotate(t3, w);
                    for (t1, t2) in self.planar_2r(0, 1, &w3, &p) {
                        arm.push([t1, t2, t3]);
                    }
                }
            }
        }
        let mut out = Vec::new();
        let (a4, a5) = (Axis { w: a[3].w, r: *w }, Axis { w: a[4].w, r: *w });
        let p6 = w + a[5].w;
        let x6 = w + a[4].w.cross(&a[5].w).normalize();
        for [t1, t2, t3] in arm {
            let e123 = self.e(0, t1) * self.e(1, t2) * self.e(2, t3);
            let q = se3::inverse(&e123) * g0;
            for (t4, t5) in sp2(&a4, &a5, &p6, &tp(&q, &p6), tol) {
                let r45 = se3::inverse(&(self.e(3, t4) * self.e(4, t5))) * q;
                let t6 = sp1(&a[5], &x6, &tp(&r45, &x6));
                out.push([t1, t2, t3, t4, t5, t6]);
            }
        }
        out
    }

    /// The angles θi of axis `i` with `ω_jᵀ(e_i⁻¹ p) = ω_jᵀ x` (axes j.. parallel, preserving
    /// the component along `ω_j`): subproblem 4 about `−ω_i`.
    fn plane_angle(&self, i: usize, j: usize, p: &Vector3<f64>, x: &Vector3<f64>) -> Vec<f64> {
        let (ai, wj) = (&self.axes[i], self.axes[j].w);
        sp4(&-ai.w, &wj, &(p - ai.r), wj.dot(&(x - ai.r)), GEOMETRY_TOL)
    }

    /// Planar 2R with parallel axes `i`, `i2`: every `(θi, θi2)` with `e_i e_i2 x = q`.
    /// `a`, the point of axis `i` in the plane of `x`, is fixed by `e_i`, so
    /// `|e_i2 x − a| = |q − a|` (subproblem 3), then θi by subproblem 1.
    fn planar_2r(
        &self,
        i: usize,
        i2: usize,
        x: &Vector3<f64>,
        q: &Vector3<f64>,
    ) -> Vec<(f64, f64)> {
        let (ai, aj) = (&self.axes[i], &self.axes[i2]);
        let a = ai.r + ai.w * ai.w.dot(&(x - ai.r));
        sp3(aj, x, &a, (q - a).norm(), GEOMETRY_TOL)
            .into_iter()
            .map(|t2| (sp1(ai, &aj.rotate(t2, x), q), t2))
            .collect()
    }

    /// The UR-family solution on the screw-axis model (module documentation).
    fn solve_parallel(&self, g0: &Matrix4<f64>, c: &Vector3<f64>) -> Vec<[f64; 6]> {
        let a = &self.axes;
        let tol = GEOMETRY_TOL;
        let r = g0.fixed_view::<3, 3>(0, 0).into_owned();
        let w2 = a[1].w;
        let mut out = Vec::new();
        // g0 c = e1 e2 e3 e4 c, and e2 e3 e4 preserves ω2ᵀx: θ1 by subproblem 4.
        for t1 in self.plane_angle(0, 1, &tp(g0, c), c) {
            let e1 = self.e(0, t1);
            let r1 = e1.fixed_view::<3, 3>(0, 0).into_owned();
            // ω2ᵀ R1ᵀ R ω6 = ω2ᵀ R5 ω6: θ5 by subproblem 4.
            let h = w2.dot(&(r1.transpose() * r * a[5].w));
            for t5 in sp4(&a[4].w, &w2, &a[5].w, h, tol) {
                // R6 (Rᵀ R1 ω2) = R5ᵀ ω2: θ6 by subproblem 1 (directions).
                let x = r.transpose() * r1 * w2;
                let y = crate::lie::so3::exp(&(a[4].w * -t5)) * w2;
                let t6 = sp1(
                    &Axis {
                        w: a[5].w,
                        r: Vector3::zeros(),
                    },
                    &x,
                    &y,
                );
                let g = se3::inverse(&e1) * g0 * se3::inverse(&(self.e(4, t5) * self.e(5, t6)));
                // g = e2 e3 e4; a point of axis 4 gives the planar 2R problem.
                let c4 = a[3].r;
                let x4 = c4 + any_perp(&a[3].w);
                for (t2, t3) in self.planar_2r(1, 2, &c4, &tp(&g, &c4)) {
                    let g4 = se3::inverse(&(self.e(1, t2) * self.e(2, t3))) * g;
                    let t4 = sp1(&a[3], &x4, &tp(&g4, &x4));
                    out.push([t1, t2, t3, t4, t5, t6]);
                }
            }
        }
        out
    }
}

/// Largest entry of `|FK(θ) − T|` over the top three rows.
fn reach_error(chain: &OpenChain, theta: &[f64], t: &Matrix4<f64>) -> f64 {
    let d = fk_space_unchecked(chain, theta) - t;
    d.fixed_view::<3, 4>(0, 0).amax()
}

/// Newton steps `Δθ = J_b⁺ log(FK(θ)⁻¹ T)` (section 6.2.2) until `θ` reaches `t` or 5 steps.
fn polish(chain: &OpenChain, theta: &mut [f64], t: &Matrix4<f64>, tol: f64) -> bool {
    let mut cols = [Vector6::zeros(); 6];
    for _ in 0..5 {
        if reach_error(chain, theta, t) <= tol {
            return true;
        }
        let vb = se3::log(&(se3::inverse(&fk_space_unchecked(chain, theta)) * t));
        if jacobian_body(chain, theta, &mut cols).is_err() {
            return false;
        }
        let j = Matrix6::from_columns(&cols);
        let Ok(d) = j.svd(true, true).solve(&vb, 1e-12) else {
            return false;
        };
        for (th, dt) in theta.iter_mut().zip(d.iter()) {
            *th += dt;
        }
    }
    reach_error(chain, theta, t) <= tol
}

/// Wrap `θ` into `[lower, upper]`: the 2π shift of `θ` in `(−π, π]` if it fits, else the
/// smallest shift that fits; `None` when none does.
fn wrap_into(theta: f64, lower: f64, upper: f64) -> Option<f64> {
    use std::f64::consts::{PI, TAU};
    let base = theta - TAU * ((theta + PI) / TAU).floor();
    let base = if base <= -PI { base + TAU } else { base };
    let eps = 1e-12;
    (0..8)
        .flat_map(|k| [k, -k])
        .map(|k| base + TAU * k as f64)
        .find(|&x| x >= lower - eps && x <= upper + eps)
        .map(|x| x.clamp(lower, upper))
}

/// Angular distance of two joint vectors modulo 2π (largest joint).
fn angle_gap(a: &[f64], b: &[f64]) -> f64 {
    use std::f64::consts::{PI, TAU};
    a.iter()
        .zip(b)
        .map(|(x, y)| {
            let d = (x - y).rem_euclid(TAU);
            d.min(TAU - d)
        })
        .fold(0.0, |m: f64, d| m.max(d.min(PI)))
}

/// Every distinct solution of `FK(θ) = t` (book section 6.1), each reaching `t` to
/// [`REACH_TOL`] and wrapped into the joint limits; empty when `t` is unreachable.
///
/// Errors: `t` not finite or not a rigid transform; a chain with no closed form (the reason
/// is in the message, argument `chain`).
pub fn ik_all(chain: &OpenChain, t: &Matrix4<f64>) -> Result<Vec<[f64; 6]>> {
    let solver = ClosedFormIk::detect(chain).map_err(|m| MrError::invalid("chain", m))?;
    ik_all_with(&solver, chain, t)
}

/// [`ik_all`] with a solver already detected on `chain`.
pub fn ik_all_with(
    solver: &ClosedFormIk,
    chain: &OpenChain,
    t: &Matrix4<f64>,
) -> Result<Vec<[f64; 6]>> {
    if t.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite("T"));
    }
    se3::check(t, "T")?;
    let tol = REACH_TOL * t.fixed_view::<3, 1>(0, 3).amax().max(1.0);
    let mut out: Vec<[f64; 6]> = Vec::new();
    'cand: for mut th in solver.candidates(t) {
        if th.iter().any(|x| !x.is_finite()) || !polish(chain, &mut th, t, tol) {
            continue;
        }
        for (x, j) in th.iter_mut().zip(chain.joints()) {
            match wrap_into(*x, j.lower, j.upper) {
                Some(v) => *x = v,
                None => continue 'cand,
            }
        }
        if reach_error(chain, &th, t) > tol {
            continue;
        }
        if out.iter().all(|o| angle_gap(o, &th) > SAME_TOL) {
            out.push(th);
        }
    }
    Ok(out)
}
