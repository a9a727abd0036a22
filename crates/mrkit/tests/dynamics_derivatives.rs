//! Core analytical derivatives (issue 20): RNEA / ABA derivatives and the Jacobian's time
//! derivative and Hessian against central finite differences of the core's own algorithms, on
//! random chains with revolute and prismatic joints (proptest).

use mrkit::dynamics::{self, Workspace};
use mrkit::kinematics::{jacobian, jacobian_derivatives};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

mod common;
use common::random_chain;

/// Central differences of `f` (n outputs) along each of the n entries of `x`: row-major n × n.
fn fd(x: &[f64], mut f: impl FnMut(&[f64]) -> Vec<f64>) -> Vec<f64> {
    let n = x.len();
    let h = 1e-6;
    let mut out = Vec::new();
    let mut cols = Vec::new();
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (fp, fm) = (f(&xp), f(&xm));
        cols.push(
            fp.iter()
                .zip(&fm)
                .map(|(a, b)| (a - b) / (2.0 * h))
                .collect::<Vec<_>>(),
        );
    }
    let m = cols.first().map_or(0, |c| c.len());
    for i in 0..m {
        for c in &cols {
            out.push(c[i]);
        }
    }
    out
}

fn assert_close(a: &[f64], b: &[f64], tol: f64) -> Result<(), TestCaseError> {
    let scale = b.iter().fold(1.0f64, |s, x| s.max(x.abs()));
    for (x, y) in a.iter().zip(b) {
        prop_assert!((x - y).abs() < tol * scale, "{x} vs {y}");
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn derivatives_match_finite_differences(seed in prop::collection::vec(-1.5f64..1.5, 16..40), n in 1usize..8) {
        let chain = random_chain(&seed, n);
        let li = chain.require_inertias().unwrap();
        let mut ws = Workspace::for_chain(&chain);
        let th: Vec<f64> = (0..n).map(|i| seed[i % seed.len()]).collect();
        let dth: Vec<f64> = (0..n).map(|i| seed[(i + 3) % seed.len()]).collect();
        let ddth: Vec<f64> = (0..n).map(|i| seed[(i + 5) % seed.len()]).collect();
        let g = Vector3::new(0.1, -0.2, -9.81);
        let f = Vector6::new(0.3, -0.1, 0.2, 1.0, -2.0, 0.5);
        let (mut dq, mut dv) = (vec![0.0; n * n], vec![0.0; n * n]);
        dynamics::rnea_derivatives(li, &mut ws, &th, &dth, &ddth, &g, Some(&f), &mut dq, &mut dv).unwrap();
        let mut w2 = Workspace::for_chain(&chain);
        let mut id = |q: &[f64], v: &[f64], a: &[f64]| {
            let mut t = vec![0.0; n];
            dynamics::rnea(li, &mut w2, q, v, a, &g, Some(&f), &mut t).unwrap();
            t
        };
        assert_close(&dq, &fd(&th, |x| id(x, &dth, &ddth)), 1e-6)?;
        assert_close(&dv, &fd(&dth, |x| id(&th, x, &ddth)), 1e-6)?;

        let (mut aq, mut av, mut minv) = (vec![0.0; n * n], vec![0.0; n * n], vec![0.0; n * n]);
        dynamics::aba_derivatives(li, &mut ws, &th, &dth, &ddth, &g, Some(&f), &mut aq, &mut av, &mut minv).unwrap();
        let mut fwd = |q: &[f64], v: &[f64], t: &[f64]| {
            let mut a = vec![0.0; n];
            dynamics::aba(li, &mut w2, q, v, t, &g, Some(&f), &mut a).unwrap();
            a
        };
        assert_close(&aq, &fd(&th, |x| fwd(x, &dth, &ddth)), 1e-5)?;
        assert_close(&av, &fd(&dth, |x| fwd(&th, x, &ddth)), 1e-5)?;
        assert_close(&minv, &fd(&ddth, |x| fwd(&th, &dth, x)), 1e-5)?;

        for body in [false, true] {
            let jac = |q: &[f64]| {
                let mut c = vec![Vector6::zeros(); n];
                if body { jacobian::jacobian_body(&chain, q, &mut c).unwrap() }
                else { jacobian::jacobian_space(&chain, q, &mut c).unwrap() }
                let mut m = vec![0.0; 6 * n];
                for (i, col) in c.iter().enumerate() { for r in 0..6 { m[r * n + i] = col[r]; } }
                m
            };
            let mut jd = vec![0.0; 6 * n];
            jacobian_derivatives::jacobian_dot(&chain, body, &th, &dth, &mut jd).unwrap();
            let h = 1e-6;
            let qp: Vec<f64> = th.iter().zip(&dth).map(|(q, v)| q + h * v).collect();
            let qm: Vec<f64> = th.iter().zip(&dth).map(|(q, v)| q - h * v).collect();
            let want: Vec<f64> = jac(&qp).iter().zip(jac(&qm)).map(|(a, b)| (a - b) / (2.0 * h)).collect();
            assert_close(&jd, &want, 1e-6)?;
            let mut hess = vec![0.0; 6 * n * n];
            jacobian_derivatives::kinematic_hessian(&chain, body, &th, &mut hess).unwrap();
            let mut sum = vec![0.0; 6 * n];
            for j in 0..n { for k in 0..6 * n { sum[k] += hess[j * 6 * n + k] * dth[j]; } }
            assert_close(&sum, &jd, 1e-12)?;
        }
    }
}

#[test]
fn size_and_value_errors() {
    let chain = random_chain(&[0.3, -0.7, 1.1, 0.2, -0.4], 3);
    let li = chain.require_inertias().unwrap();
    let mut ws = Workspace::new(3);
    let g = dynamics::GRAVITY;
    let (mut a, mut b, mut c) = (vec![0.0; 9], vec![0.0; 9], vec![0.0; 9]);
    let z = [0.0; 3];
    let e = dynamics::rnea_derivatives(li, &mut ws, &[0.0; 2], &z, &z, &g, None, &mut a, &mut b);
    assert!(e.unwrap_err().to_string().contains("theta"));
    let e = dynamics::rnea_derivatives(
        li,
        &mut ws,
        &z,
        &z,
        &[f64::NAN, 0.0, 0.0],
        &g,
        None,
        &mut a,
        &mut b,
    );
    assert!(e.unwrap_err().to_string().contains("ddtheta"));
    let e = dynamics::aba_derivatives(
        li,
        &mut ws,
        &z,
        &[0.0, f64::INFINITY, 0.0],
        &z,
        &g,
        None,
        &mut a,
        &mut b,
        &mut c,
    );
    assert!(e.unwrap_err().to_string().contains("dtheta"));
    let mut short = vec![0.0; 8];
    assert!(
        dynamics::aba_derivatives(
            li, &mut ws, &z, &z, &z, &g, None, &mut a, &mut b, &mut short
        )
        .is_err()
    );
    assert!(
        jacobian_derivatives::jacobian_dot(&chain, false, &z, &[0.0; 4], &mut [0.0; 18]).is_err()
    );
    assert!(jacobian_derivatives::kinematic_hessian(&chain, true, &z, &mut [0.0; 17]).is_err());
}
