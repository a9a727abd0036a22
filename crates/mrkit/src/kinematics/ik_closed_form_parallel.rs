//! 6R arms with three parallel axes (axes 2, 3, 4 parallel, axes 5 and 6 intersecting: the UR
//! family, book section 4.1.2's UR5).
//!
//! `e2 e3 e4` preserves the component along `ω2` of every point and is a rotation about `ω2`,
//! so θ1 (subproblem 4 on the point where axes 5 and 6 meet), θ5 (subproblem 4 on `ω6`), θ6
//! (subproblem 1), then θ2, θ3 (planar 2R: subproblems 3 and 1) and θ4 (subproblem 1). Up to
//! 2 × 2 × 2 = 8 solutions.
use nalgebra::{Matrix4, Vector3};

use super::ik_closed_form_6r::{GEOMETRY_TOL, Kind, Solver6, line_distance, meet, parallel, tp};
use super::subproblems::{Axis, sp1, sp4};
use crate::lie::{se3, so3};

/// A unit vector perpendicular to the unit vector `w`.
fn any_perp(w: &Vector3<f64>) -> Vector3<f64> {
    let e = if w.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    w.cross(&e).normalize()
}

impl Solver6 {
    /// The three-parallel-axes structure of the axes, if they have it.
    pub(super) fn three_parallel(a: &[Axis; 6]) -> Option<Kind> {
        if !(parallel(&a[1], &a[2]) && parallel(&a[1], &a[3])) || parallel(&a[0], &a[1]) {
            return None;
        }
        if parallel(&a[4], &a[1]) || line_distance(&a[2], &a[1].r) < GEOMETRY_TOL {
            return None;
        }
        let c = meet(&a[4], &a[5])?;
        Some(Kind::ThreeParallel { c })
    }

    /// The UR-family solution on the screw-axis model (module documentation).
    pub(super) fn solve_parallel(&self, g0: &Matrix4<f64>, c: &Vector3<f64>) -> Vec<[f64; 6]> {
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
                let y = so3::exp(&(a[4].w * -t5)) * w2;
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
