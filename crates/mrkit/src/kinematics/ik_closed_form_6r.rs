//! The 6R closed-form solver of [`super::ik_closed_form`]: detection of the structure from the
//! six space screw axes and the steps shared by both structures. The structures themselves are
//! solved in [`super::ik_closed_form_wrist`] (spherical wrist, Pieper's condition) and
//! [`super::ik_closed_form_parallel`] (three parallel axes, the UR family).
use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};

use super::ik_closed_form_parallel::Parallel;
use super::ik_closed_form_wrist::Shoulder;
use super::subproblems::{Angle, Axis, sp1, sp3, sp4};
use crate::lie::se3;

/// Tolerance of the structure tests on the screw axes (parallel directions, intersecting lines),
/// and of the subproblems.
pub const GEOMETRY_TOL: f64 = 1e-9;

/// The structure a 6R chain admits.
#[derive(Clone, Copy, Debug)]
pub(super) enum Kind {
    SphericalWrist {
        w: Vector3<f64>,
        shoulder: Shoulder,
    },
    /// Axes 2, 3, 4 parallel (axes 5 and 6 meeting), with the solution's constants.
    ThreeParallel(Parallel),
}

/// Up to 8 candidate solutions of a 6R solver (each angle with its cosine and sine), without
/// allocation, each with upper bounds on the rotation and position parts of its
/// forward-kinematics error when the solver certifies them (`INFINITY` when not).
#[derive(Clone, Copy, Debug)]
pub(super) struct Candidates {
    items: [[Angle; 6]; 8],
    bounds: [[f64; 2]; 8],
    len: usize,
}

impl Candidates {
    pub(super) fn new() -> Self {
        Candidates {
            items: [[Angle::of(0.0); 6]; 8],
            bounds: [[f64::INFINITY; 2]; 8],
            len: 0,
        }
    }

    /// Add a candidate (the solvers find at most 2 × 2 × 2 = 8).
    pub(super) fn push(&mut self, a: [Angle; 6]) {
        self.push_bounded(a, [f64::INFINITY; 2]);
    }

    /// Add a candidate whose entries of `|FK(θ) − T|` are at most `bound[0]` in the rotation
    /// part and `bound[1]` in the position part.
    pub(super) fn push_bounded(&mut self, a: [Angle; 6], bound: [f64; 2]) {
        debug_assert!(self.len < 8, "at most 8 closed-form candidates");
        if self.len < 8 {
            self.items[self.len] = a;
            self.bounds[self.len] = bound;
            self.len += 1;
        }
    }

    pub(super) fn as_slice(&self) -> &[[Angle; 6]] {
        &self.items[..self.len]
    }

    /// The solver's bounds on the candidates' forward-kinematics errors.
    #[cfg(test)]
    pub(super) fn bounds(&self) -> &[[f64; 2]] {
        &self.bounds[..self.len]
    }
}

/// A closed-form solver of a 6R chain `T = e^{[S1]θ1} ⋯ e^{[S6]θ6} M`.
#[derive(Clone, Debug)]
pub(super) struct Solver6 {
    pub(super) kind: Kind,
    pub(super) axes: [Axis; 6],
    pub(super) m_inv: Matrix4<f64>,
    pub(super) home: Matrix4<f64>,
}

pub(super) fn parallel(a: &Axis, b: &Axis) -> bool {
    a.w.cross(&b.w).norm() < GEOMETRY_TOL
}

/// Distance of the point `p` from the line of `a`.
pub(super) fn line_distance(a: &Axis, p: &Vector3<f64>) -> f64 {
    let d = p - a.r;
    (d - a.w * a.w.dot(&d)).norm()
}

/// The point where two non-parallel axes meet, `None` when they are parallel or skew.
pub(super) fn meet(a: &Axis, b: &Axis) -> Option<Vector3<f64>> {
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
pub(super) fn tp(t: &Matrix4<f64>, p: &Vector3<f64>) -> Vector3<f64> {
    t.fixed_view::<3, 3>(0, 0) * p + t.fixed_view::<3, 1>(0, 3)
}

impl Solver6 {
    /// Detect the structure of the chain with space screw axes `screws` (six) and home `home`;
    /// `Err(reason)` when it admits none.
    pub(super) fn detect(
        screws: &[Vector6<f64>],
        home: &Matrix4<f64>,
    ) -> std::result::Result<Self, String> {
        if screws.len() != 6 {
            return Err(format!(
                "closed-form IK needs 6 joints (or 7 with one fixed), the chain has {}",
                screws.len()
            ));
        }
        let mut axes = [Axis {
            w: Vector3::zeros(),
            r: Vector3::zeros(),
        }; 6];
        for (i, s) in screws.iter().enumerate() {
            let w = Vector3::new(s[0], s[1], s[2]);
            let v = Vector3::new(s[3], s[4], s[5]);
            if (w.norm() - 1.0).abs() > 1e-6 || w.dot(&v).abs() > 1e-6 {
                return Err(format!(
                    "closed-form IK needs revolute joints of pitch 0, joint {} is not",
                    i + 1
                ));
            }
            axes[i] = Axis { w, r: w.cross(&v) };
        }
        let kind = Self::spherical_wrist(&axes)
            .or_else(|| Self::three_parallel(&axes))
            .ok_or_else(|| {
                "the chain has neither a spherical wrist (axes 4, 5, 6 meeting in a point, with \
                 two of axes 1 to 3 meeting or parallel) nor three parallel axes (2, 3, 4, with \
                 axes 5 and 6 meeting)"
                    .to_string()
            })?;
        Ok(Solver6 {
            kind,
            axes,
            m_inv: se3::inverse(home),
            home: *home,
        })
    }

    /// "spherical wrist" or "three parallel axes".
    pub(super) fn describe(&self) -> &'static str {
        match self.kind {
            Kind::SphericalWrist { .. } => "spherical wrist",
            Kind::ThreeParallel { .. } => "three parallel axes",
        }
    }

    /// `e^{[S_i]θ}` from the angle's cosine and sine: `(R, r_i − R r_i)` about axis `i`.
    pub(super) fn e_angle(&self, i: usize, a: Angle) -> Matrix4<f64> {
        let (r, p) = self.axes[i].motion(a);
        se3::from_rp(&r, &p)
    }

    /// The candidate solutions (unchecked) for the target `t`, into `out` (emptied first).
    pub(super) fn candidates(&self, t: &Matrix4<f64>, out: &mut Candidates) {
        out.len = 0;
        match &self.kind {
            Kind::SphericalWrist { w, shoulder } => {
                self.solve_wrist(&(t * self.m_inv), w, *shoulder, out)
            }
            Kind::ThreeParallel(k) => {
                // g0 = T M⁻¹ as a rotation–position pair.
                let (rt, pt) = (t.fixed_view::<3, 3>(0, 0), t.fixed_view::<3, 1>(0, 3));
                let (rm, pm) = (
                    self.m_inv.fixed_view::<3, 3>(0, 0),
                    self.m_inv.fixed_view::<3, 1>(0, 3),
                );
                self.solve_parallel((&(rt * rm), &(rt * pm + pt)), k, out)
            }
        }
    }

    /// The largest entry of `|FK(θ) − T|` over the top three rows for every candidate, or the
    /// solver's bound on it when that is at most `tol`. `FK(θ) = e1 ⋯ e6 M` (eq. 4.14) is
    /// composed as rotation–position pairs from the angles' cosines and sines:
    /// `e_i = (R_i, r_i − R_i r_i)` for the axis through `r_i`. Consecutive candidates with the
    /// same θ1 (cosine and sine) reuse the factor `e1`, those with the same θ5, θ6 the factor
    /// `e5 e6 M`.
    pub(super) fn reach_errors(&self, cands: &Candidates, t: &Matrix4<f64>, tol: f64) -> [f64; 8] {
        let mut err = cands.bounds.map(|[r, p]| r.max(p));
        let m = &self.home;
        let (rt, pt) = (t.fixed_view::<3, 3>(0, 0), t.fixed_view::<3, 1>(0, 3));
        // A factor (R, p) remembered with the cosines and sines it was built from.
        type Factor<K> = Option<(K, Matrix3<f64>, Vector3<f64>)>;
        let key = |a: &Angle| [a.cos, a.sin];
        let mut head: Factor<[f64; 2]> = None;
        let mut tail: Factor<[[f64; 2]; 2]> = None;
        for (e, a) in err.iter_mut().zip(cands.as_slice()) {
            if *e <= tol {
                continue;
            }
            let (mut r, mut p) = match head {
                Some((k, r, p)) if k == key(&a[0]) => (r, p),
                _ => {
                    let (r, p) = self.axes[0].motion(a[0]);
                    head = Some((key(&a[0]), r, p));
                    (r, p)
                }
            };
            let (rb, pb) = match tail {
                Some((k, r, p)) if k == [key(&a[4]), key(&a[5])] => (r, p),
                _ => {
                    let (r5, p5) = self.axes[4].motion(a[4]);
                    let (r6, p6) = self.axes[5].motion(a[5]);
                    let r56 = r5 * r6;
                    let rb = r56 * m.fixed_view::<3, 3>(0, 0);
                    let pb = r56 * m.fixed_view::<3, 1>(0, 3) + r5 * p6 + p5;
                    tail = Some(([key(&a[4]), key(&a[5])], rb, pb));
                    (rb, pb)
                }
            };
            for (axis, &ang) in self.axes[1..4].iter().zip(&a[1..4]) {
                let (ri, pi) = axis.motion(ang);
                p += r * pi;
                r *= ri;
            }
            let dr = r * rb - rt;
            let dp = r * pb + p - pt;
            *e = dr.amax().max(dp.amax());
        }
        err
    }

    /// The angles θi of axis `i` with `ω_jᵀ(e_i⁻¹ p) = ω_jᵀ x` (axes j.. parallel, preserving
    /// the component along `ω_j`): subproblem 4 about `−ω_i`.
    pub(super) fn plane_angle(
        &self,
        i: usize,
        j: usize,
        p: &Vector3<f64>,
        x: &Vector3<f64>,
    ) -> Vec<f64> {
        let (ai, wj) = (&self.axes[i], self.axes[j].w);
        sp4(&-ai.w, &wj, &(p - ai.r), wj.dot(&(x - ai.r)), GEOMETRY_TOL)
    }

    /// Planar 2R with parallel axes `i`, `i2`: every `(θi, θi2)` with `e_i e_i2 x = q`.
    /// `a`, the point of axis `i` in the plane of `x`, is fixed by `e_i`, so
    /// `|e_i2 x − a| = |q − a|` (subproblem 3), then θi by subproblem 1.
    pub(super) fn planar_2r(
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
}
