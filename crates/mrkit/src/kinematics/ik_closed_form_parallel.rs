//! 6R arms with three parallel axes (axes 2, 3, 4 parallel, axes 5 and 6 intersecting: the UR
//! family, book section 4.1.2's UR5).
//!
//! `e2 e3 e4` preserves the component along `ω2` of every point and is a rotation about `ω2`,
//! so θ1 (subproblem 4 on the point where axes 5 and 6 meet), θ5 (subproblem 4 on `ω6`), θ6
//! (subproblem 1), then θ2, θ3 (planar 2R: subproblems 3 and 1) and θ4 = φ − θ2 − θ3, φ the
//! angle of the rotation `e2 e3 e4` about `ω2`. Up to 2 × 2 × 2 = 8 solutions. Each angle
//! carries its cosine and sine from the same formula ([`Angle`]): the solver and the
//! forward-kinematics check of the candidates call no `sin`/`cos`.
use nalgebra::{Matrix4, Vector3};

use super::ik_closed_form_6r::{
    Candidates, GEOMETRY_TOL, Kind, Solver6, line_distance, meet, parallel,
};
use super::subproblems::{Angle, Axis, sp1_angle, sp3_angles, sp4_angles};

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

    /// The UR-family solution on the screw-axis model (module documentation), with
    /// `g0 = T M⁻¹ = (R, p)`, every angle with its cosine and sine (no `sin`/`cos` call), and
    /// the products as rotation–position pairs.
    pub(super) fn solve_parallel(&self, g0: &Matrix4<f64>, c: &Vector3<f64>, out: &mut Candidates) {
        let a = &self.axes;
        let tol = GEOMETRY_TOL;
        let r = g0.fixed_view::<3, 3>(0, 0).into_owned();
        let p = g0.fixed_view::<3, 1>(0, 3).into_owned();
        let w2 = a[1].w;
        // A point of axis 4 (fixed by e4) and a unit vector perpendicular to ω2.
        let c4 = a[3].r;
        let u = any_perp(&w2);
        let (s3, s4) = (w2.dot(&a[2].w).signum(), w2.dot(&a[3].w).signum());
        let axis6 = Axis {
            w: a[5].w,
            r: Vector3::zeros(),
        };
        // The point of axis 2 in the plane of c4 (normal ω2), fixed by e2.
        let a2 = a[1].r + w2 * w2.dot(&(c4 - a[1].r));
        // g0 c = e1 e2 e3 e4 c, and e2 e3 e4 preserves ω2ᵀx: θ1 by subproblem 4 about −ω1,
        // ω2ᵀ(e1⁻¹ g0 c) = ω2ᵀ c.
        let pc = r * c + p;
        let h1 = w2.dot(&(c - a[0].r));
        for &t1 in sp4_angles(&-a[0].w, &w2, &(pc - a[0].r), h1, tol).as_slice() {
            let r1 = a[0].rotation(t1);
            // e1⁻¹ g0 = (R1ᵀ R, R1ᵀ (p − r1) + r1).
            let ra = r1.transpose() * r;
            let pa = r1.transpose() * (p - a[0].r) + a[0].r;
            // ω2ᵀ R1ᵀ R ω6 = ω2ᵀ R5 ω6: θ5 by subproblem 4.
            let rw6 = ra * a[5].w;
            for &t5 in sp4_angles(&a[4].w, &w2, &a[5].w, w2.dot(&rw6), tol).as_slice() {
                // R6 (Rᵀ R1 ω2) = R5ᵀ ω2: θ6 by subproblem 1 (directions).
                let (r5, p5) = a[4].motion(t5);
                let t6 = sp1_angle(&axis6, &(ra.transpose() * w2), &(r5.transpose() * w2));
                let (r6, p6) = a[5].motion(t6);
                // e5 e6 = (R5 R6, R5 p6 + p5); g = e1⁻¹ g0 (e5 e6)⁻¹ = e2 e3 e4.
                let r56 = r5 * r6;
                let rg = ra * r56.transpose();
                let pg = pa - rg * (r5 * p6 + p5);
                // e2 e3 e4 is the rotation about ω2 by φ = θ2 + σ3 θ3 + σ4 θ4, σi = ω2ᵀωi = ±1
                // (subproblem 1 on u).
                let gu = rg * u;
                let phi = Angle::atan2(w2.dot(&u.cross(&gu)), u.dot(&gu));
                // e2 e3 c4 = g c4 =: q, a planar 2R problem: |e3 c4 − a2| = |q − a2| gives θ3
                // (subproblem 3), then θ2 by subproblem 1 and θ4 = σ4 (φ − θ2 − σ3 θ3).
                let q = rg * c4 + pg;
                for &t3 in sp3_angles(&a[2], &c4, &a2, (q - a2).norm(), tol).as_slice() {
                    let x3 = a[2].r + a[2].rotation(t3) * (c4 - a[2].r);
                    let t2 = sp1_angle(&a[1], &x3, &q);
                    let t4 = phi.minus(t2).minus(t3.signed(s3)).signed(s4);
                    out.push([t1, t2, t3, t4, t5, t6]);
                }
            }
        }
    }
}
