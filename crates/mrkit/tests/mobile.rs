//! Core tests of the mobile domain (book chapter 13): base models against eqs. 13.5-13.10,
//! odometry against fine Runge-Kutta integration, the youBot's known motions, J_e against finite
//! differences of T_se, the feedback law at zero gains, and Dubins / Reeds-Shepp paths whose
//! integrated segments reach the goal, Reeds-Shepp never longer than Dubins, bad input.

use std::f64::consts::PI;

use mrkit::MrError;
use mrkit::lie::se3;
use mrkit::mobile::mobile_manipulator::{MobileManipulator, feedback_control};
use mrkit::mobile::nonholonomic::{g1, g2, lie_bracket};
use mrkit::mobile::odometry::{integrate_twist, odometry};
use mrkit::mobile::omni::WheeledBase;
use mrkit::mobile::{dubins::dubins, reeds_shepp::reeds_shepp};
use nalgebra::{Matrix4, Matrix6, Vector6};

const R: f64 = 0.0475;
const L: f64 = 0.235;
const W: f64 = 0.15;

/// A small deterministic generator (xorshift) for random inputs.
struct Rng(u64);
impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

#[test]
fn youbot_f_and_h0_eq_13_10() {
    let b = WheeledBase::youbot();
    let a = 1.0 / (L + W);
    let f = [[-a, a, a, -a], [1.0; 4], [-1.0, 1.0, -1.0, 1.0]];
    let h = [
        [-L - W, 1.0, -1.0],
        [L + W, 1.0, 1.0],
        [L + W, 1.0, -1.0],
        [-L - W, 1.0, 1.0],
    ];
    for i in 0..3 {
        for j in 0..4 {
            assert!((b.f()[(i, j)] - R / 4.0 * f[i][j]).abs() < 1e-15);
            assert!((b.h0()[(j, i)] - h[j][i] / R).abs() < 1e-12);
        }
    }
    let fh = b.f() * b.h0();
    assert!((fh - nalgebra::DMatrix::<f64>::identity(3, 3)).norm() < 1e-12);
}

#[test]
fn h_phi_is_h0_times_rotation() {
    let b = WheeledBase::three_omni(0.05, 0.2).unwrap();
    let phi = 0.7;
    let mut out = vec![0.0; 9];
    b.h_phi_into(phi, &mut out);
    let (s, c) = phi.sin_cos();
    for i in 0..3 {
        let h = b.h0().row(i);
        let expect = [h[0], h[1] * c - h[2] * s, h[1] * s + h[2] * c];
        for j in 0..3 {
            assert!((out[i * 3 + j] - expect[j]).abs() < 1e-12);
        }
    }
}

/// RK4 with many small steps of q̇ = R(φ) V_b for unit time.
fn rk4(q: [f64; 3], vb: [f64; 3]) -> [f64; 3] {
    let f = |q: &[f64; 3]| {
        let (s, c) = q[0].sin_cos();
        [vb[0], c * vb[1] - s * vb[2], s * vb[1] + c * vb[2]]
    };
    let n = 2000;
    let h = 1.0 / n as f64;
    let mut q = q;
    let add =
        |a: &[f64; 3], b: &[f64; 3], k: f64| [a[0] + k * b[0], a[1] + k * b[1], a[2] + k * b[2]];
    for _ in 0..n {
        let k1 = f(&q);
        let k2 = f(&add(&q, &k1, h / 2.0));
        let k3 = f(&add(&q, &k2, h / 2.0));
        let k4 = f(&add(&q, &k3, h));
        for i in 0..3 {
            q[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    q
}

#[test]
fn odometry_matches_fine_integration() {
    let mut rng = Rng(7);
    for _ in 0..50 {
        let q = [
            rng.uniform(-PI, PI),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let vb = [
            rng.uniform(-3.0, 3.0),
            rng.uniform(-1.0, 1.0),
            rng.uniform(-1.0, 1.0),
        ];
        let a = integrate_twist(&q, &vb);
        let b = rk4(q, vb);
        for i in 0..3 {
            assert!((a[i] - b[i]).abs() < 1e-10, "{a:?} vs {b:?}");
        }
    }
    // ω = 0 exactly and ω tiny agree
    let a = integrate_twist(&[0.2, 0.0, 0.0], &[0.0, 1.0, 0.5]);
    let b = integrate_twist(&[0.2, 0.0, 0.0], &[1e-12, 1.0, 0.5]);
    for i in 0..3 {
        assert!((a[i] - b[i]).abs() < 1e-11);
    }
}

#[test]
fn youbot_known_motions() {
    let yb = MobileManipulator::youbot();
    let cases = [
        ([10.0, 10.0, 10.0, 10.0], [0.0, 10.0 * R, 0.0]),
        ([-10.0, 10.0, -10.0, 10.0], [0.0, 0.0, 10.0 * R]),
        ([-10.0, 10.0, 10.0, -10.0], [10.0 * R / (L + W), 0.0, 0.0]),
    ];
    for (u, expect) in cases {
        let mut q = vec![0.0; 12];
        let mut c = u.to_vec();
        c.extend([0.0; 5]);
        for _ in 0..100 {
            q = yb.next_state(&q, &c, 0.01, None).unwrap();
        }
        for i in 0..3 {
            assert!((q[i] - expect[i]).abs() < 1e-9, "{q:?}");
        }
    }
    // the same wheel increments through the batched odometry
    let b = WheeledBase::youbot();
    let inc = vec![0.1; 400];
    let mut out = vec![0.0; 300];
    odometry(&b, &[0.0, 0.0, 0.0], &inc, &mut out).unwrap();
    let last = &out[297..];
    assert!(last[0].abs() < 1e-12 && (last[1] - 0.475).abs() < 1e-12 && last[2].abs() < 1e-12);
}

#[test]
fn jacobian_e_matches_finite_differences() {
    let yb = MobileManipulator::youbot();
    let mut rng = Rng(11);
    for _ in 0..5 {
        let cfg: Vec<f64> = (0..12).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let j = yb.jacobian_e(&cfg).unwrap();
        let x_inv = se3::inverse(&yb.t_se(&cfg).unwrap());
        let h = 1e-6;
        for c in 0..9 {
            let mut u = vec![0.0; 9];
            u[c] = 1.0;
            let up = yb.next_state(&cfg, &u, h, None).unwrap();
            u[c] = -1.0;
            let um = yb.next_state(&cfg, &u, h, None).unwrap();
            let vp = se3::log(&(x_inv * yb.t_se(&up).unwrap()));
            let vm = se3::log(&(x_inv * yb.t_se(&um).unwrap()));
            let v = (vp - vm) / (2.0 * h);
            for r in 0..6 {
                assert!((j[(r, c)] - v[r]).abs() < 1e-7);
            }
        }
    }
}

#[test]
fn feedback_zero_gains_is_feedforward() {
    let x = se3::exp(&Vector6::new(0.1, -0.2, 0.3, 0.4, 0.5, -0.6));
    let xd = se3::exp(&Vector6::new(-0.3, 0.1, 0.2, 0.0, 0.2, 0.1));
    let step = Vector6::new(0.01, 0.0, -0.02, 0.003, 0.0, 0.001);
    let xd_next = xd * se3::exp(&step);
    let z = Matrix6::zeros();
    let fb = feedback_control(&x, &xd, &xd_next, &z, &z, 0.01, &Vector6::zeros()).unwrap();
    let expect = se3::adjoint(&(se3::inverse(&x) * xd)) * (step / 0.01);
    assert!((fb.twist - expect).norm() < 1e-9);
    assert!(matches!(
        feedback_control(&x, &xd, &xd_next, &z, &z, -1.0, &Vector6::zeros()),
        Err(MrError::Invalid { .. })
    ));
    let bad = Matrix4::identity() * 2.0;
    assert!(feedback_control(&x, &bad, &xd_next, &z, &z, 0.01, &Vector6::zeros()).is_err());
}

#[test]
fn canonical_bracket_is_sideways() {
    for &phi in &[0.0, 0.4, -2.0] {
        let b = lie_bracket(&g1, &g2, &[phi, 0.3, -0.1], 1e-5);
        let expect = [0.0, phi.sin(), -phi.cos()];
        for i in 0..3 {
            assert!((b[i] - expect[i]).abs() < 1e-9);
        }
    }
}

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(2.0 * PI) - PI
}

#[test]
fn paths_reach_the_goal_and_reeds_shepp_is_shorter() {
    let mut rng = Rng(3);
    for _ in 0..2000 {
        let q0 = [
            rng.uniform(-PI, PI),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        ];
        let q1 = [
            rng.uniform(-PI, PI),
            rng.uniform(-3.0, 3.0),
            rng.uniform(-3.0, 3.0),
        ];
        let rho = rng.uniform(0.05, 2.0);
        let d = dubins(&q0, &q1, rho).unwrap();
        let r = reeds_shepp(&q0, &q1, rho).unwrap();
        for p in [&d, &r] {
            let e = p.end();
            assert!(wrap(e[0] - q1[0]).abs() < 1e-8, "{} {e:?} {q1:?}", p.word());
            assert!((e[1] - q1[1]).abs() < 1e-8 && (e[2] - q1[2]).abs() < 1e-8);
        }
        assert!(r.length() <= d.length() + 1e-12);
        assert!(d.segments.iter().all(|s| s.1 >= 0.0));
        let straight = ((q1[1] - q0[1]).powi(2) + (q1[2] - q0[2]).powi(2)).sqrt();
        assert!(r.length() >= straight - 1e-12);
    }
}

#[test]
fn bad_input_names_the_argument() {
    let msg = |e: MrError| e.to_string();
    assert!(msg(dubins(&[0.0; 3], &[0.0, 1.0, 0.0], -1.0).unwrap_err()).starts_with("radius"));
    assert!(msg(reeds_shepp(&[0.0; 2], &[0.0; 3], 1.0).unwrap_err()).starts_with("q0"));
    assert!(msg(reeds_shepp(&[0.0; 3], &[f64::NAN, 0.0, 0.0], 1.0).unwrap_err()).starts_with("q1"));
    let yb = MobileManipulator::youbot();
    assert!(msg(yb.next_state(&[0.0; 12], &[0.0; 9], 0.0, None).unwrap_err()).starts_with("dt"));
    assert!(
        msg(yb.next_state(&[0.0; 11], &[0.0; 9], 0.1, None).unwrap_err()).starts_with("config")
    );
    assert!(msg(yb.t_se(&[f64::INFINITY; 12]).unwrap_err()).starts_with("config"));
    assert!(WheeledBase::mecanum(0.0, 0.1, 0.1).is_err());
    assert!(WheeledBase::diff_drive(0.1, -1.0).is_err());
}
