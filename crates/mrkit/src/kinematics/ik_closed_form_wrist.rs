//! 6R arms with a spherical wrist (Pieper's condition: axes 4, 5, 6 meet in one point `w`; the
//! PUMA-type arm of book section 6.1.1, ABB/KUKA style arms).
//!
//! `e4 e5 e6` fixes `w`, so the wrist centre `p_w = T M⁻¹ w = e1 e2 e3 w` gives θ1..θ3 by a 3R
//! position problem, solved when two of the first three axes intersect (subproblems 3 then 2)
//! or are parallel (subproblems 4, 3, 1); then `e4 e5 e6 = (e1 e2 e3)⁻¹ T M⁻¹` gives θ4, θ5
//! (subproblem 2) and θ6 (subproblem 1). Up to 4 × 2 = 8 solutions.
use nalgebra::{Matrix4, Vector3};

use super::ik_closed_form_6r::{
    Candidates, GEOMETRY_TOL, Kind, Solver6, line_distance, meet, parallel, tp,
};
use super::subproblems::{Angle, Axis, sp1_angle, sp2, sp3, sp4};
use crate::lie::se3;

/// How the first three joints are solved for the wrist centre.
#[derive(Clone, Copy, Debug)]
pub(super) enum Shoulder {
    /// Axes 1 and 2 meet at the point: θ3 by subproblem 3, then θ1, θ2 by subproblem 2.
    Axes12Meet(Vector3<f64>),
    /// Axes 2 and 3 meet at the point: θ1 by subproblem 3, then θ2, θ3 by subproblem 2.
    Axes23Meet(Vector3<f64>),
    /// Axes 2 and 3 parallel: θ1 by subproblem 4, θ3 by 3, θ2 by 1.
    Axes23Parallel,
    /// Axes 1 and 2 parallel: θ3 by subproblem 4, θ2 by 3, θ1 by 1.
    Axes12Parallel,
}

impl Solver6 {
    /// The spherical-wrist structure of the axes, if they have it.
    pub(super) fn spherical_wrist(a: &[Axis; 6]) -> Option<Kind> {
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

    /// θ1..θ3 with `e1 e2 e3 w = p`, then the wrist angles from `Q = (e1 e2 e3)⁻¹ g0`, into
    /// `out`.
    pub(super) fn solve_wrist(
        &self,
        g0: &Matrix4<f64>,
        w: &Vector3<f64>,
        sh: Shoulder,
        out: &mut Candidates,
    ) {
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
        let (a4, a5) = (Axis { w: a[3].w, r: *w }, Axis { w: a[4].w, r: *w });
        let p6 = w + a[5].w;
        let x6 = w + a[4].w.cross(&a[5].w).normalize();
        // One sine and cosine per distinct angle, shared by the products and the FK check.
        for [t1, t2, t3] in arm {
            let (c1, c2, c3) = (Angle::of(t1), Angle::of(t2), Angle::of(t3));
            let e123 = self.e_angle(0, c1) * self.e_angle(1, c2) * self.e_angle(2, c3);
            let q = se3::inverse(&e123) * g0;
            for (t4, t5) in sp2(&a4, &a5, &p6, &tp(&q, &p6), tol) {
                let (c4, c5) = (Angle::of(t4), Angle::of(t5));
                let r45 = se3::inverse(&(self.e_angle(3, c4) * self.e_angle(4, c5))) * q;
                let c6 = sp1_angle(&a[5], &x6, &tp(&r45, &x6));
                out.push([c1, c2, c3, c4, c5, c6]);
            }
        }
    }
}
