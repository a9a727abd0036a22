//! Core kinematics: FK space = body, J_s = Ad J_b, Jacobian columns vs central differences,
//! IK round trips on the book's UR5, joint projection, the reference Newton-Raphson example.

use std::f64::consts::PI;

use mrkit::kinematics::{fk, ik, jacobian, manipulability};
use mrkit::lie::se3;
use mrkit::model::{JointType, OpenChain};
use nalgebra::{Matrix4, Vector3, Vector6};

fn ur5() -> OpenChain {
    let (w1, w2, l1, l2, h1, h2) = (0.109, 0.082, 0.425, 0.392, 0.089, 0.095);
    let m = Matrix4::new(
        -1.0,
        0.0,
        0.0,
        l1 + l2,
        0.0,
        0.0,
        1.0,
        w1 + w2,
        0.0,
        1.0,
        0.0,
        h1 - h2,
        0.0,
        0.0,
        0.0,
        1.0,
    );
    let r = JointType::Revolute;
    let y = Vector3::y();
    let joints = [
        (r, Vector3::z(), Vector3::zeros()),
        (r, y, Vector3::new(0.0, 0.0, h1)),
        (r, y, Vector3::new(l1, 0.0, h1)),
        (r, y, Vector3::new(l1 + l2, 0.0, h1)),
        (r, -Vector3::z(), Vector3::new(l1 + l2, w1, 0.0)),
        (r, y, Vector3::new(l1 + l2, 0.0, h1 - h2)),
    ];
    OpenChain::from_axes(m, &joints)
        .unwrap()
        .with_position_limits(&[-PI; 6], &[PI; 6])
        .unwrap()
}

/// Deterministic pseudo-random values in [-a, a].
fn pseudo(k: usize, a: f64) -> Vec<f64> {
    (0..6)
        .map(|i| a * ((k * 7919 + i * 104729) as f64 * 0.618_033_988_75).sin())
        .collect()
}

#[test]
fn fk_space_equals_body_and_home_is_m() {
    let c = ur5();
    assert!((fk::fk_space(&c, &[0.0; 6]).unwrap() - c.home()).norm() < 1e-15);
    for k in 0..50 {
        let th = pseudo(k, PI);
        let a = fk::fk_space(&c, &th).unwrap();
        let b = fk::fk_body(&c, &th).unwrap();
        assert!((a - b).norm() < 1e-12);
    }
}

#[test]
fn space_jacobian_is_adjoint_of_body_jacobian_and_matches_differences() {
    let c = ur5();
    let mut js = vec![Vector6::zeros(); 6];
    let mut jb = vec![Vector6::zeros(); 6];
    for k in 0..20 {
        let th = pseudo(k, PI);
        jacobian::jacobian_space(&c, &th, &mut js).unwrap();
        jacobian::jacobian_body(&c, &th, &mut jb).unwrap();
        let t = fk::fk_space(&c, &th).unwrap();
        let ad = se3::adjoint(&t);
        let tinv = se3::inverse(&t);
        let h = 1e-6;
        for i in 0..6 {
            assert!((js[i] - ad * jb[i]).norm() < 1e-12);
            let mut tp = th.clone();
            let mut tm = th.clone();
            tp[i] += h;
            tm[i] -= h;
            let dt = (fk::fk_space(&c, &tp).unwrap() - fk::fk_space(&c, &tm).unwrap()) / (2.0 * h);
            let vs = se3::vee(&(dt * tinv));
            assert!((vs - js[i]).norm() < 1e-8, "column {i}: {vs} vs {}", js[i]);
        }
    }
}

#[test]
fn wrong_length_is_an_error_not_a_panic() {
    let c = ur5();
    assert!(fk::fk_space(&c, &[0.0; 5]).is_err());
    let mut cols = vec![Vector6::zeros(); 5];
    assert!(jacobian::jacobian_space(&c, &[0.0; 6], &mut cols).is_err());
}

#[test]
fn ik_round_trips_within_limits() {
    let c = ur5();
    let mut ws = ik::IkWorkspace::new(6);
    let opts = ik::IkOptions::default();
    let mut ok = 0;
    for k in 0..300 {
        let truth = pseudo(k, PI);
        let t = fk::fk_space(&c, &truth).unwrap();
        let guess = pseudo(k + 1000, PI);
        let r = ik::ik(&c, &t, Some(&guess), &opts, &mut ws).unwrap();
        if r.converged {
            ok += 1;
            assert!(r.theta.iter().all(|x| x.abs() <= PI));
            let reached = fk::fk_space(&c, &r.theta).unwrap();
            assert!((reached - t).abs().max() < 1e-8);
        }
    }
    assert!(ok >= 299, "{ok} of 300");
}

#[test]
fn projection_wraps_and_clamps() {
    let r = JointType::Revolute;
    let inf = f64::INFINITY;
    // unlimited: into (-pi, pi]
    assert!((ik::project_joint(r, -inf, inf, 3.0 * PI) - PI).abs() < 1e-12);
    assert!((ik::project_joint(r, -inf, inf, -PI) - PI).abs() < 1e-12);
    assert!((ik::project_joint(r, -inf, inf, 7.0) - (7.0 - 2.0 * PI)).abs() < 1e-12);
    // limited: shifted by 2 pi into the limits when possible, else clamped to the nearer bound
    assert!((ik::project_joint(r, 0.0, 1.0, 0.5 + 2.0 * PI) - 0.5).abs() < 1e-12);
    assert_eq!(ik::project_joint(r, 0.0, 1.0, 1.2), 1.0);
    assert_eq!(ik::project_joint(r, 0.0, 1.0, -0.2), 0.0);
    assert_eq!(ik::project_joint(JointType::Prismatic, 0.0, 1.0, 7.0), 1.0);
}

#[test]
fn reference_newton_raphson_example() {
    // The reference's IKinBody docstring example and its printed output.
    let blist = [
        Vector6::new(0.0, 0.0, -1.0, 2.0, 0.0, 0.0),
        Vector6::new(0.0, 0.0, 0.0, 0.0, 1.0, 0.0),
        Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.1),
    ];
    let m = Matrix4::new(
        -1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 6.0, 0.0, 0.0, -1.0, 2.0, 0.0, 0.0, 0.0, 1.0,
    );
    let t = Matrix4::new(
        0.0, 1.0, 0.0, -5.0, 1.0, 0.0, 0.0, 4.0, 0.0, 0.0, -1.0, 1.6858, 0.0, 0.0, 0.0, 1.0,
    );
    let (th, ok) = ik::ik_mr_body(&blist, &m, &t, &[1.5, 2.5, 3.0], 0.01, 0.001).unwrap();
    assert!(ok);
    for (a, b) in th.iter().zip([1.57073819, 2.999667, 3.14153913]) {
        assert!((a - b).abs() < 1e-6);
    }
}

#[test]
fn rank_and_ellipsoid_measures() {
    // three parallel columns: rank 1
    let cols = vec![Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0); 3];
    assert_eq!(manipulability::rank(&cols, None).unwrap(), 1);
    let e = manipulability::ellipsoid(
        &[Vector3::x(), Vector3::y() * 2.0, Vector3::z() * 4.0],
        false,
    );
    assert!((e.mu1 - 4.0).abs() < 1e-12 && (e.mu2 - 16.0).abs() < 1e-12);
    assert!((e.mu3 - 8.0).abs() < 1e-12);
}

/// A joint whose limits coincide is held: the other joints do the work. The iiwa of practice
/// exercise 4.1 with joint 3 held at the target's value is a 6-joint problem, solved from a
/// nearby guess without restarts.
#[test]
fn ik_with_a_held_joint_converges() {
    let (r, z, x) = (JointType::Revolute, Vector3::z(), Vector3::x());
    let mut m = Matrix4::identity();
    m[(2, 3)] = 1.29;
    let joints = [
        (r, z, Vector3::zeros()),
        (r, x, Vector3::new(0.0, 0.0, 0.34)),
        (r, z, Vector3::zeros()),
        (r, x, Vector3::new(0.0, 0.0, 0.74)),
        (r, z, Vector3::zeros()),
        (r, x, Vector3::new(0.0, 0.0, 1.14)),
        (r, z, Vector3::zeros()),
    ];
    let free = OpenChain::from_axes(m, &joints).unwrap();
    let mut ws = ik::IkWorkspace::new(7);
    let opts = ik::IkOptions::default();
    let mut ok = 0;
    let (mut its, mut rs) = (0, 0);
    for k in 0..100 {
        let mut truth = pseudo(k, 2.5);
        truth.push(0.3 * truth[0]);
        let t = fk::fk_space(&free, &truth).unwrap();
        let (mut lo, mut hi) = (vec![-PI; 7], vec![PI; 7]);
        (lo[2], hi[2]) = (truth[2], truth[2]);
        let c = free.clone().with_position_limits(&lo, &hi).unwrap();
        let guess: Vec<f64> = truth.iter().map(|v| v + 0.4).collect();
        let r = ik::ik(&c, &t, Some(&guess), &opts, &mut ws).unwrap();
        its += r.iterations;
        rs += r.restarts;
        if r.converged {
            ok += 1;
            assert_eq!(r.theta[2], truth[2]);
            assert!((fk::fk_space(&c, &r.theta).unwrap() - t).abs().max() < 1e-8);
        }
    }
    // Before held joints left the step, the same targets took 24 times the iterations and 164
    // restarts, and 2 of them failed.
    assert_eq!(ok, 100);
    assert_eq!(rs, 0, "restarts");
    assert!(its <= 1500, "{its} iterations");
}
