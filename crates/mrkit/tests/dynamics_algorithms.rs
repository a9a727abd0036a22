//! Core dynamics: CRBA against columns of RNEA, ABA inverting RNEA, energies, simulation errors,
//! on random chains (proptest).

use mrkit::dynamics::{self, Integrator, Workspace, terms};

use mrkit::model::OpenChain;
use nalgebra::{Matrix6, Vector3, Vector6};
use proptest::prelude::*;

mod common;
use common::random_chain;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn crba_rnea_aba_agree(seed in prop::collection::vec(-1.5f64..1.5, 16..40), n in 1usize..9) {
        let chain = random_chain(&seed, n);
        let li = chain.require_inertias().unwrap();
        let mut ws = Workspace::for_chain(&chain);
        let th: Vec<f64> = (0..n).map(|i| seed[i % seed.len()]).collect();
        let dth: Vec<f64> = (0..n).map(|i| seed[(i + 3) % seed.len()]).collect();
        let ddth: Vec<f64> = (0..n).map(|i| seed[(i + 5) % seed.len()]).collect();
        let g = Vector3::new(0.1, -0.2, -9.81);
        let mut m = vec![0.0; n * n];
        dynamics::crba(li, &mut ws, &th, &mut m).unwrap();
        let zero = vec![0.0; n];
        let mut col = vec![0.0; n];
        for j in 0..n {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            dynamics::rnea(li, &mut ws, &th, &zero, &e, &Vector3::zeros(), None, &mut col).unwrap();
            for i in 0..n {
                prop_assert!((m[i * n + j] - col[i]).abs() < 1e-10 * (1.0 + m[i * n + j].abs()));
            }
        }
        let f = Vector6::new(0.3, -0.1, 0.2, 1.0, -2.0, 0.5);
        let mut tau = vec![0.0; n];
        dynamics::rnea(li, &mut ws, &th, &dth, &ddth, &g, Some(&f), &mut tau).unwrap();
        let mut acc = vec![0.0; n];
        dynamics::aba(li, &mut ws, &th, &dth, &tau, &g, Some(&f), &mut acc).unwrap();
        for i in 0..n {
            prop_assert!((acc[i] - ddth[i]).abs() < 1e-7 * (1.0 + ddth[i].abs()));
        }
        // K = ½ θ̇ᵀ M θ̇
        let k = terms::kinetic_energy(li, &mut ws, &th, &dth).unwrap();
        let mut q = 0.0;
        for i in 0..n { for j in 0..n { q += 0.5 * dth[i] * m[i * n + j] * dth[j]; } }
        prop_assert!((k - q).abs() < 1e-10 * (1.0 + q.abs()));
    }
}

#[test]
fn size_errors_and_divergence() {
    let chain = random_chain(&[0.3, -0.7, 1.1, 0.2, -0.4], 3);
    let li = chain.require_inertias().unwrap();
    let mut ws = Workspace::new(3);
    let mut out = vec![0.0; 3];
    let g = dynamics::GRAVITY;
    assert!(
        dynamics::rnea(
            li, &mut ws, &[0.0; 2], &[0.0; 3], &[0.0; 3], &g, None, &mut out
        )
        .is_err()
    );
    assert!(
        dynamics::rnea(
            li,
            &mut ws,
            &[f64::NAN, 0.0, 0.0],
            &[0.0; 3],
            &[0.0; 3],
            &g,
            None,
            &mut out
        )
        .is_err()
    );
    let mut tau = vec![0.0; 30];
    for t in tau.iter_mut().skip(15) {
        *t = 1e300;
    }
    let (mut th, mut dth) = (vec![0.0; 33], vec![0.0; 33]);
    let e = dynamics::simulate(
        li,
        &mut ws,
        &[0.0; 3],
        &[0.0; 3],
        &tau,
        None,
        &g,
        0.01,
        1,
        Integrator::Euler,
        &mut th,
        &mut dth,
    )
    .unwrap_err();
    assert!(matches!(e, mrkit::MrError::Numerical { .. }), "{e}");
    assert!(e.to_string().contains("diverged at step"), "{e}");
}

#[test]
fn impossible_inertia_is_computed_with_and_listed() {
    // Issue 13.3: a spatial inertia no rigid body has is kept (and reported), not refused.
    let chain = random_chain(&[0.3, -0.7, 1.1, 0.2, -0.4], 2);
    let li = chain.require_inertias().unwrap();
    let mut bad = li.g_list.clone();
    bad[1] = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 5.0, 1.0, 1.0, 1.0));
    let c = OpenChain::from_space(*chain.home(), chain.screws_space().to_vec(), false)
        .unwrap()
        .with_inertias(li.m_list.clone(), bad.clone())
        .unwrap();
    let imp = &c.require_inertias().unwrap().impossible;
    assert_eq!(imp.len(), 1);
    assert_eq!(imp[0].0, 1);
    assert!(imp[0].1.starts_with("principal moments"), "{}", imp[0].1);
    let e = mrkit::spatial::inertia::validate_named(&bad[1], "Glist[1]").unwrap_err();
    assert!(
        e.to_string().starts_with("Glist[1]: principal moments"),
        "{e}"
    );
}
