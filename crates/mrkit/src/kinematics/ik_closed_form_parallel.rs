//! 6R arms with three parallel axes (axes 2, 3, 4 parallel, axes 5 and 6 intersecting: the UR
//! family, book section 4.1.2's UR5).
//!
//! `e2 e3 e4` preserves the component along `ω2` of every point and is a rotation about `ω2`,
//! so θ1 (subproblem 4 on the point where axes 5 and 6 meet), θ5 (subproblem 4 on `ω6`), θ6
//! (subproblem 1), then θ2, θ3 (planar 2R: subproblems 3 and 1) and θ4 = φ − θ2 − θ3, φ the
//! angle of the rotation `e2 e3 e4` about `ω2`. Up to 2 × 2 × 2 = 8 solutions. Each angle
//! carries its cosine and sine from the same formula ([`Angle`]): the solver and the
//! forward-kinematics check of the candidates ([`MiddleCheck`]) call no `sin`/`cos`. What
//! depends on the axes alone (subproblems 3 and 4 for θ3 and θ5, the check's basis) is
//! prepared once at detection ([`Parallel`]).
use nalgebra::{Matrix3, Vector3};

use super::ik_closed_form_6r::{
    Candidates, GEOMETRY_TOL, Kind, Solver6, line_distance, meet, parallel,
};
use super::subproblems::{Angle, Axis, Subproblem1, Subproblem3, Subproblem4};

/// A unit vector perpendicular to the unit vector `w`.
fn any_perp(w: &Vector3<f64>) -> Vector3<f64> {
    let e = if w.x.abs() < 0.6 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    w.cross(&e).normalize()
}

/// The forward-kinematics check of the candidates that share θ1, θ5, θ6 (one per θ3).
///
/// With `FK(θ) = e1 (e2 e3 e4) B`, `B = e5 e6 M = (R_B, p_B)` and `G = e1⁻¹ T B⁻¹`, so that
/// `T = e1 G B`: `FK(θ) − T = e1 (e2 e3 e4 − G) B`. Write `e2 e3 e4 − G = (ΔR, Δp)`; the
/// rotation part of the error, `R1 ΔR R_B`, has entries at most `‖ΔR‖_F`, and the position
/// part `R1 (ΔR p_B + Δp)` entries at most `|ΔR p_B + Δp|`. Both are computed exactly on an
/// orthonormal basis `ω4, n, k = ω4 × n` and the point `r4` of axis 4, which `e4` leaves in
/// place: `e2 e3 e4` maps `ω4` to `R2 R3 ω4`, `n` to `R2 R3 (cos θ4 n + sin θ4 k)` (eq. 3.51,
/// `n ⟂ ω4`), `k` to the cross product of those two, and `r4` to `e2 (e3 r4)`;
/// `‖ΔR‖²_F = |ΔR ω4|² + |ΔR n|² + |ΔR k|²` and `ΔR p_B + Δp = d + ΔR (p_B − r4)`, `d` the
/// difference of the images of `r4`.
struct MiddleCheck {
    /// `G r4` and `R_G ω4`, `R_G n`, `R_G k`.
    g_r4: Vector3<f64>,
    g_basis: [Vector3<f64>; 3],
    /// The coordinates of `p_B − r4` on `ω4, n, k`.
    lever: [f64; 3],
}

impl MiddleCheck {
    /// `[‖ΔR‖_F, |ΔR p_B + Δp|]` (type documentation) for `θ2`, `θ4` and the rotation `r3` of
    /// θ3, with `x3 = e3 r4`; `basis = [ω4, n, k]`.
    #[inline(always)]
    fn error(
        &self,
        a: &[Axis; 6],
        basis: &[Vector3<f64>; 3],
        t2: Angle,
        t4: Angle,
        r3: &Matrix3<f64>,
        x3: &Vector3<f64>,
    ) -> [f64; 2] {
        let r2 = a[1].rotation(t2);
        let d = r2 * (x3 - a[1].r) + a[1].r - self.g_r4;
        let [w4, n, k] = basis;
        let mw = r2 * (r3 * w4);
        let mn = r2 * (r3 * (n * t4.cos + k * t4.sin));
        let dw = mw - self.g_basis[0];
        let dn = mn - self.g_basis[1];
        let dk = mw.cross(&mn) - self.g_basis[2];
        let [la, lb, lc] = self.lever;
        let pos = d + dw * la + dn * lb + dk * lc;
        let rot2 = dw.norm_squared() + dn.norm_squared() + dk.norm_squared();
        [rot2.sqrt(), pos.norm()]
    }
}

/// What the three-parallel-axes solution needs of the axes alone, computed once at detection.
#[derive(Clone, Copy, Debug)]
pub(super) struct Parallel {
    /// Where axes 5 and 6 meet.
    c: Vector3<f64>,
    /// The point of axis 2 in the plane through `r4` normal to `ω2` (fixed by `e2`).
    a2: Vector3<f64>,
    /// `σ3 = ω2ᵀω3`, `σ4 = ω2ᵀω4` (±1).
    s3: f64,
    s4: f64,
    /// The orthonormal basis `ω4, n, k = ω4 × n` of the candidates' check ([`MiddleCheck`]);
    /// `n`, perpendicular to `ω4` and so (to the parallelism tolerance) to `ω2`, also measures
    /// the rotation angle φ of `e2 e3 e4` about `ω2`.
    basis: [Vector3<f64>; 3],
    /// θ5 from `ω2ᵀ R5 ω6 = d` and θ3 from `|e3 r4 − a2| = δ`, prepared.
    theta5: Subproblem4,
    theta3: Subproblem3,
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
        let (w2, w4, r4) = (a[1].w, a[3].w, a[3].r);
        let a2 = a[1].r + w2 * w2.dot(&(r4 - a[1].r));
        let n = any_perp(&w4);
        Some(Kind::ThreeParallel(Parallel {
            c,
            a2,
            s3: w2.dot(&a[2].w).signum(),
            s4: w2.dot(&w4).signum(),
            basis: [w4, n, w4.cross(&n)],
            theta5: Subproblem4::new(&a[4].w, &w2, &a[5].w, GEOMETRY_TOL),
            theta3: Subproblem3::new(&a[2], &r4, &a2, GEOMETRY_TOL),
        }))
    }

    /// The UR-family solution on the screw-axis model (module documentation), with
    /// `g0 = T M⁻¹ = (R, p)`, every angle with its cosine and sine (no `sin`/`cos` call), and
    /// the products as rotation–position pairs.
    pub(super) fn solve_parallel(
        &self,
        (r, p): (&Matrix3<f64>, &Vector3<f64>),
        k: &Parallel,
        out: &mut Candidates,
    ) {
        let a = &self.axes;
        let tol = GEOMETRY_TOL;
        let pm = self.home.fixed_view::<3, 1>(0, 3).into_owned();
        let (w2, c, a2, basis) = (a[1].w, k.c, k.a2, &k.basis);
        // A point of axis 4, fixed by e4.
        let c4 = a[3].r;
        let axis6 = Axis {
            w: a[5].w,
            r: Vector3::zeros(),
        };
        // g0 c = e1 e2 e3 e4 c, and e2 e3 e4 preserves ω2ᵀx: θ1 by subproblem 4 about −ω1,
        // ω2ᵀ(e1⁻¹ g0 c) = ω2ᵀ c.
        let pc = r * c + p;
        let h1 = w2.dot(&(c - a[0].r));
        let theta1 = Subproblem4::new(&-a[0].w, &w2, &(pc - a[0].r), tol);
        for &t1 in theta1.angles(h1, tol).as_slice() {
            let r1 = a[0].rotation(t1);
            // e1⁻¹ g0 = (R1ᵀ R, R1ᵀ (p − r1) + r1).
            let ra = r1.transpose() * r;
            let pa = r1.transpose() * (p - a[0].r) + a[0].r;
            // ω2ᵀ R1ᵀ R ω6 = ω2ᵀ R5 ω6: θ5 by subproblem 4.
            let rw6 = ra * a[5].w;
            // R6 (Rᵀ R1 ω2) = R5ᵀ ω2: θ6 by subproblem 1 (directions), prepared on Rᵀ R1 ω2.
            let theta6 = Subproblem1::from_point(&axis6, &(ra.transpose() * w2));
            for &t5 in k.theta5.angles(w2.dot(&rw6), tol).as_slice() {
                let (r5, p5) = a[4].motion(t5);
                let t6 = theta6.angle(&(r5.transpose() * w2));
                let (r6, p6) = a[5].motion(t6);
                // e5 e6 = (R5 R6, R5 p6 + p5); g = e1⁻¹ g0 (e5 e6)⁻¹ = e2 e3 e4
                // = (R_g, p_a − R_g p56).
                let r56 = r5 * r6;
                let p56 = r5 * p6 + p5;
                let rg = ra * r56.transpose();
                // e2 e3 e4 is the rotation about ω2 by φ = θ2 + σ3 θ3 + σ4 θ4, σi = ω2ᵀωi = ±1
                // (subproblem 1 on n ⟂ ω2).
                let g_basis = basis.map(|b| rg * b);
                let (n, gn) = (&basis[1], &g_basis[1]);
                let phi = Angle::atan2(w2.dot(&n.cross(gn)), n.dot(gn));
                // e2 e3 c4 = g c4 =: q, a planar 2R problem: |e3 c4 − a2| = |q − a2| gives θ3
                // (subproblem 3), then θ2 by subproblem 1 (prepared on q) and
                // θ4 = σ4 (φ − θ2 − σ3 θ3).
                let q = rg * (c4 - p56) + pa;
                // p_B − r4 with p_B the position of e5 e6 M, for the check.
                let lever = r56 * pm + p56 - c4;
                let check = MiddleCheck {
                    g_r4: q,
                    g_basis,
                    lever: basis.map(|b| b.dot(&lever)),
                };
                let theta2 = Subproblem1::to_point(&a[1], &q);
                for &t3 in k.theta3.angles((q - a2).norm(), tol).as_slice() {
                    let r3 = a[2].rotation(t3);
                    let x3 = r3 * (c4 - a[2].r) + a[2].r;
                    let t2 = theta2.angle(&x3);
                    let t4 = phi.minus(t2).minus(t3.signed(k.s3)).signed(k.s4);
                    let bound = check.error(a, basis, t2, t4, &r3, &x3);
                    out.push_bounded([t1, t2, t3, t4, t5, t6], bound);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::{Matrix4, Rotation3, Vector3};

    use super::super::fk::fk_space_unchecked;
    use super::super::ik_closed_form_6r::{Candidates, Solver6};
    use crate::model::{JointType, OpenChain};

    /// The book's UR5 (example 4.5) with axis 3 tilted by `tilt` rad about x, still three
    /// parallel axes to the detection's tolerance when `tilt < 1e-9`.
    fn ur5(tilt: f64) -> OpenChain {
        let (w1, w2, l1, l2, h1, h2) = (0.109, 0.082, 0.425, 0.392, 0.089, 0.095);
        let y = Vector3::y();
        let y3 = Rotation3::from_axis_angle(&Vector3::x_axis(), tilt) * y;
        let axes = [
            (Vector3::z(), Vector3::zeros()),
            (y, Vector3::new(0.0, 0.0, h1)),
            (y3, Vector3::new(l1, 0.0, h1)),
            (y, Vector3::new(l1 + l2, 0.0, h1)),
            (-Vector3::z(), Vector3::new(l1 + l2, w1, 0.0)),
            (y, Vector3::new(l1 + l2, 0.0, h1 - h2)),
        ];
        let joints: Vec<_> = axes
            .iter()
            .map(|(w, q)| (JointType::Revolute, *w, *q))
            .collect();
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 1>(0, 3)
            .copy_from(&Vector3::new(l1 + l2, w1 + w2, h1 - h2));
        OpenChain::from_axes(m, &joints).unwrap()
    }

    /// The largest entries of the rotation and position parts of `|FK(θ) − T|`.
    fn fk_errors(c: &OpenChain, theta: &[f64], t: &Matrix4<f64>) -> [f64; 2] {
        let d = fk_space_unchecked(c, theta) - t;
        [
            d.fixed_view::<3, 3>(0, 0).amax(),
            d.fixed_view::<3, 1>(0, 3).amax(),
        ]
    }

    /// Each part of the middle-factor check lies between the largest entry of that part of the
    /// FK error and three times it (a Frobenius norm of a 3×3 matrix, the length of a
    /// 3-vector), to rounding (1e-14, FK's own rounding with `sin`/`cos` of the angles): on
    /// exact axes and on axes 3e-10 and 9e-10 rad off parallel, whose candidates miss T by
    /// about 1e-10.
    #[test]
    fn middle_check_brackets_the_fk_error() {
        for tilt in [0.0, 3e-10, 9e-10] {
            let c = ur5(tilt);
            let s = Solver6::detect(c.screws_space(), c.home()).unwrap();
            assert_eq!(s.describe(), "three parallel axes");
            let mut cands = Candidates::new();
            let mut largest = [0.0f64; 2];
            for k in 0..200 {
                let th: Vec<f64> = (0..6)
                    .map(|i| ((k * 6 + i) as f64 * 0.7548).sin() * 3.0)
                    .collect();
                let t = fk_space_unchecked(&c, &th);
                s.candidates(&t, &mut cands);
                assert!(!cands.as_slice().is_empty());
                for (a, bound) in cands.as_slice().iter().zip(cands.bounds()) {
                    let theta: Vec<f64> = a.iter().map(|x| x.theta).collect();
                    let e = fk_errors(&c, &theta, &t);
                    for i in 0..2 {
                        largest[i] = largest[i].max(e[i]);
                        let ok = bound[i] >= e[i] - 1e-14 && bound[i] <= 3.0 * e[i] + 1e-14;
                        assert!(ok, "{tilt} {k} part {i}: {bound:?} {e:?}");
                    }
                }
            }
            // The tilted axes make errors of both parts the check must see.
            assert!(
                tilt == 0.0 || largest.iter().all(|&e| e > 1e-11),
                "{tilt} {largest:?}"
            );
        }
    }
}
