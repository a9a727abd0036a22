//! Paden-Kahan subproblems against constructed answers, and closed-form IK (book section 6.1)
//! of the UR5 and a PUMA-type arm against the configurations that generated the targets.

use std::f64::consts::{PI, TAU};

use mrkit::kinematics::fk;
use mrkit::kinematics::ik_closed_form::{ClosedFormIk, IkMethod, ik_all, ik_all_with, ik_select};
use mrkit::kinematics::subproblems::{Axis, sp1, sp2, sp3, sp4};
use mrkit::kinematics::{IkOptions, IkWorkspace};
use mrkit::model::{JointType, OpenChain};
use nalgebra::{Matrix4, Vector3};

/// Deterministic pseudo-random values in [-a, a].
fn pseudo(k: usize, m: usize, a: f64) -> Vec<f64> {
    (0..m)
        .map(|i| a * ((k * 7919 + i * 104729) as f64 * 0.618_033_988_75).sin())
        .collect()
}

fn v3(x: &[f64]) -> Vector3<f64> {
    Vector3::new(x[0], x[1], x[2])
}

fn axis(k: usize) -> Axis {
    Axis {
        w: v3(&pseudo(k, 3, 1.0)).normalize(),
        r: v3(&pseudo(k + 100, 3, 2.0)),
    }
}

fn ang(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

#[test]
fn sp1_recovers_the_rotation_angle() {
    for k in 0..50 {
        let (a, th) = (axis(k), pseudo(k + 7, 1, PI)[0]);
        let p = v3(&pseudo(k + 200, 3, 1.5));
        let q = a.rotate(th, &p);
        assert!(ang(sp1(&a, &p, &q), th) < 1e-12);
    }
}

#[test]
fn sp2_finds_both_solutions() {
    for k in 0..50 {
        let a1 = axis(k);
        let a2 = Axis {
            w: axis(k + 50).w,
            r: a1.r,
        };
        let t = pseudo(k + 9, 2, PI);
        let p = v3(&pseudo(k + 300, 3, 1.5));
        let q = a1.rotate(t[0], &a2.rotate(t[1], &p));
        let sols = sp2(&a1, &a2, &p, &q, 1e-9);
        assert_eq!(sols.len(), 2);
        for &(x, y) in &sols {
            assert!((a1.rotate(x, &a2.rotate(y, &p)) - q).norm() < 1e-10);
        }
        let best = sols
            .iter()
            .map(|&(x, y)| ang(x, t[0]).max(ang(y, t[1])))
            .fold(9.0, f64::min);
        assert!(best < 1e-7, "{k} {best}");
        // A point farther from r than p can never be reached.
        let far = a1.r + (q - a1.r) * 1.5;
        assert!(sp2(&a1, &a2, &p, &far, 1e-9).is_empty());
    }
}

#[test]
fn sp3_meets_the_distance() {
    for k in 0..50 {
        let (a, th) = (axis(k), pseudo(k + 11, 1, PI)[0]);
        let p = v3(&pseudo(k + 400, 3, 1.5));
        let q = v3(&pseudo(k + 500, 3, 1.5));
        let delta = (q - a.rotate(th, &p)).norm();
        let sols = sp3(&a, &p, &q, delta, 1e-9);
        assert!(!sols.is_empty());
        for &s in &sols {
            assert!(((q - a.rotate(s, &p)).norm() - delta).abs() < 1e-10);
        }
        assert!(sols.iter().any(|&s| ang(s, th) < 1e-7));
        assert!(sp3(&a, &p, &q, delta + 100.0, 1e-9).is_empty());
    }
}

#[test]
fn sp4_meets_the_plane() {
    for k in 0..50 {
        let w = axis(k).w;
        let h = axis(k + 60).w;
        let p = v3(&pseudo(k + 600, 3, 1.5));
        let th = pseudo(k + 13, 1, PI)[0];
        let rot = |t: f64| mrkit::lie::so3::exp(&(w * t)) * p;
        let d = h.dot(&rot(th));
        let sols = sp4(&w, &h, &p, d, 1e-9);
        for &s in &sols {
            assert!((h.dot(&rot(s)) - d).abs() < 1e-12);
        }
        assert!(sols.iter().any(|&s| ang(s, th) < 1e-7));
        assert!(sp4(&w, &h, &p, 10.0, 1e-9).is_empty());
    }
}

fn chain(axes: &[(Vector3<f64>, Vector3<f64>)], tip: Vector3<f64>) -> OpenChain {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(&tip);
    let joints: Vec<_> = axes
        .iter()
        .map(|(w, q)| (JointType::Revolute, w.normalize(), *q))
        .collect();
    OpenChain::from_axes(m, &joints).unwrap()
}

fn ur5() -> OpenChain {
    let (w1, w2, l1, l2, h1, h2) = (0.109, 0.082, 0.425, 0.392, 0.089, 0.095);
    let y = Vector3::y();
    let mut c = chain(
        &[
            (Vector3::z(), Vector3::zeros()),
            (y, Vector3::new(0.0, 0.0, h1)),
            (y, Vector3::new(l1, 0.0, h1)),
            (y, Vector3::new(l1 + l2, 0.0, h1)),
            (-Vector3::z(), Vector3::new(l1 + l2, w1, 0.0)),
            (y, Vector3::new(l1 + l2, 0.0, h1 - h2)),
        ],
        Vector3::new(l1 + l2, w1 + w2, h1 - h2),
    );
    c = c.with_position_limits(&[-PI; 6], &[PI; 6]).unwrap();
    c
}

fn puma() -> OpenChain {
    let w = Vector3::new(0.45, 0.15, 0.43);
    chain(
        &[
            (Vector3::z(), Vector3::zeros()),
            (Vector3::y(), Vector3::zeros()),
            (Vector3::y(), Vector3::new(0.0, 0.0, 0.43)),
            (Vector3::x(), w),
            (Vector3::y(), w),
            (Vector3::x(), w),
        ],
        Vector3::new(0.55, 0.15, 0.43),
    )
}

fn round_trips(c: &OpenChain, kind: &str) {
    assert_eq!(ClosedFormIk::detect(c).unwrap().describe(), kind);
    let mut eight = 0;
    for k in 0..100 {
        let th = pseudo(k, 6, PI);
        let t = fk::fk_space(c, &th).unwrap();
        let sols = ik_all(c, &t).unwrap();
        assert!(!sols.is_empty() && sols.len() <= 8);
        eight += usize::from(sols.len() == 8);
        for s in &sols {
            let e = (fk::fk_space(c, s).unwrap() - t).amax();
            assert!(e <= 1e-10, "{e}");
        }
        assert!(
            sols.iter()
                .any(|s| s.iter().zip(&th).all(|(a, b)| ang(*a, *b) < 1e-7))
        );
    }
    assert!(eight > 0);
}

#[test]
fn ur5_all_solutions() {
    round_trips(&ur5(), "three parallel axes");
}

#[test]
fn puma_all_solutions() {
    round_trips(&puma(), "spherical wrist");
}

#[test]
fn unreachable_and_no_closed_form() {
    let mut far = Matrix4::identity();
    far[(0, 3)] = 5.0;
    assert!(ik_all(&ur5(), &far).unwrap().is_empty());
    assert!(ik_all(&puma(), &far).unwrap().is_empty());
    let axes: Vec<_> = (0..6).map(|k| (axis(k).w, axis(k).r)).collect();
    let random = chain(&axes, Vector3::zeros());
    assert!(ClosedFormIk::detect(&random).is_err());
    assert!(ik_all(&random, &far).is_err());
    let mut nan = far;
    nan[(1, 1)] = f64::NAN;
    assert!(ik_all(&ur5(), &nan).is_err());
}

/// The iiwa of practice exercise 4.1: axes 1, 3, 5, 7 along z, 2, 4, 6 along x at heights
/// 0.34, 0.74, 1.14; joint 3 (index 2) is the redundancy parameter.
fn iiwa() -> OpenChain {
    let (z, x) = (Vector3::z(), Vector3::x());
    chain(
        &[
            (z, Vector3::zeros()),
            (x, Vector3::new(0.0, 0.0, 0.34)),
            (z, Vector3::zeros()),
            (x, Vector3::new(0.0, 0.0, 0.74)),
            (z, Vector3::zeros()),
            (x, Vector3::new(0.0, 0.0, 1.14)),
            (z, Vector3::zeros()),
        ],
        Vector3::new(0.0, 0.0, 1.29),
    )
}

#[test]
fn iiwa_all_solutions_with_joint_3_fixed() {
    let c = iiwa();
    let solver = ClosedFormIk::detect(&c).unwrap();
    assert_eq!(solver.redundant_joint(), Some(2));
    assert!(ik_all(&c, &Matrix4::identity()).is_err()); // needs the redundancy
    for k in 0..50 {
        let th = pseudo(k, 7, PI);
        let t = fk::fk_space(&c, &th).unwrap();
        let sols = ik_all_with(&solver, &c, &t, Some(th[2])).unwrap();
        assert!(!sols.is_empty() && sols.len() <= 8);
        for s in &sols {
            assert_eq!(s[2], th[2]);
            assert!((fk::fk_space(&c, s).unwrap() - t).amax() <= 1e-10);
        }
        assert!(
            sols.iter()
                .any(|s| s.iter().zip(&th).all(|(a, b)| ang(*a, *b) < 1e-7))
        );
    }
}

#[test]
fn ik_select_takes_the_nearest_solution() {
    let c = ur5();
    let solver = ClosedFormIk::detect(&c).unwrap();
    let mut ws = IkWorkspace::new(6);
    let opts = IkOptions::default();
    for k in 0..20 {
        let th = pseudo(k, 6, 3.0);
        let t = fk::fk_space(&c, &th).unwrap();
        let guess: Vec<f64> = th.iter().map(|x| x + 1e-3).collect();
        let (r, closed) = ik_select(
            &c,
            Some(&solver),
            &t,
            Some(&guess),
            &opts,
            IkMethod::Auto,
            &mut ws,
        )
        .unwrap();
        assert!(closed && r.converged && r.iterations == 0);
        assert!(r.theta.iter().zip(&th).all(|(a, b)| (a - b).abs() < 1e-9));
        let (n, closed) =
            ik_select(&c, None, &t, Some(&guess), &opts, IkMethod::Auto, &mut ws).unwrap();
        assert!(!closed && n.converged && n.iterations > 0);
    }
}

#[test]
fn subproblem_angles_carry_their_cosine_and_sine() {
    use mrkit::kinematics::subproblems::{Angle, sp1_angle, sp3_angles, sp4_angles};
    let close =
        |a: &Angle| (a.cos - a.theta.cos()).abs() < 1e-14 && (a.sin - a.theta.sin()).abs() < 1e-14;
    for k in 0..200 {
        let (a, th) = (axis(k), pseudo(k + 7, 1, PI)[0]);
        let p = v3(&pseudo(k + 200, 3, 1.5));
        let q = v3(&pseudo(k + 500, 3, 1.5));
        let s1 = sp1_angle(&a, &p, &a.rotate(th, &p));
        assert!(close(&s1) && ang(s1.theta, th) < 1e-12);
        // The rotation built from the carried cosine and sine is the rotation by θ.
        assert!((a.rotation(s1) - mrkit::lie::so3::exp(&(a.w * s1.theta))).amax() < 1e-14);
        let delta = (q - a.rotate(th, &p)).norm();
        let s3 = sp3_angles(&a, &p, &q, delta, 1e-9);
        assert!(!s3.as_slice().is_empty() && s3.as_slice().iter().all(close));
        let h = axis(k + 60).w;
        let d = h.dot(&(mrkit::lie::so3::exp(&(a.w * th)) * p));
        let s4 = sp4_angles(&a.w, &h, &p, d, 1e-9);
        assert!(!s4.as_slice().is_empty() && s4.as_slice().iter().all(close));
        // Angle sums stay in (−π, π] and keep cos/sin consistent.
        let (x, y) = (s3.as_slice()[0], s4.as_slice()[0]);
        for z in [x.plus(y), x.minus(y), x.minus(y).signed(-1.0)] {
            assert!(close(&z) && z.theta > -PI && z.theta <= PI);
        }
    }
}

#[test]
fn ik_all_into_matches_ik_all_and_reaches_by_general_fk() {
    use mrkit::kinematics::ik_closed_form::{IkSolutions, ik_all_into};
    let c = ur5();
    let solver = ClosedFormIk::detect(&c).unwrap();
    let mut out = IkSolutions::new();
    for k in 0..300 {
        let th = pseudo(k + 3, 6, PI);
        let t = fk::fk_space_unchecked(&c, &th);
        ik_all_into(&solver, &c, &t, None, &mut out).unwrap();
        assert_eq!(out.to_vecs(), ik_all(&c, &t).unwrap());
        assert!(!out.is_empty() && out.dof() == 6);
        for s in out.iter() {
            let e = (fk::fk_space_unchecked(&c, s) - t).amax();
            assert!(
                e <= 1e-10 * t.fixed_view::<3, 1>(0, 3).amax().max(1.0),
                "{k} {e}"
            );
        }
        assert!(
            out.iter()
                .any(|s| s.iter().zip(&th).all(|(x, y)| ang(*x, *y) < 1e-8))
        );
    }
}
