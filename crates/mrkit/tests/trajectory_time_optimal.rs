//! Time-optimal scaling of an `OpenChain` (RNEA along the path) against closed forms.

use mrkit::model::OpenChain;
use mrkit::trajectory::chain_path::ChainPath;
use mrkit::trajectory::poly::PiecewisePoly;
use mrkit::trajectory::time_optimal::{DynamicsConstraints, Limits, Options, time_optimal};
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

/// One prismatic joint along x carrying mass m: τ = m θ̈ (gravity along −z is structural).
fn slider(m: f64) -> OpenChain {
    let g = Matrix6::from_diagonal(&Vector6::new(1e-3, 1e-3, 1e-3, m, m, m));
    OpenChain::from_space(
        Matrix4::identity(),
        vec![Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)],
        false,
    )
    .unwrap()
    .with_inertias(vec![Matrix4::identity(); 2], vec![g])
    .unwrap()
}

fn line(d: f64) -> PiecewisePoly {
    PiecewisePoly::single(0.0, 1.0, &[vec![0.0, d]]).unwrap()
}

#[test]
fn slider_is_bang_bang_and_trapezoid() {
    let (m, d, f) = (2.0, 1.5, 5.0);
    let cp = ChainPath::new(slider(m), line(d), Vector3::new(0.0, 0.0, -9.81)).unwrap();
    let mut lim = Limits {
        tau_min: vec![-f],
        tau_max: vec![f],
        vel_max: None,
        acc_max: None,
    };
    let a = f / m;
    let r = time_optimal(
        &DynamicsConstraints {
            dynamics: &cp,
            limits: &lim,
        },
        Options::default(),
    )
    .unwrap();
    let want = 2.0 * (d / a).sqrt();
    assert!(
        (r.total_time - want).abs() < 1e-10 * want,
        "{} {want}",
        r.total_time
    );
    lim.vel_max = Some(vec![0.8]);
    let r = time_optimal(
        &DynamicsConstraints {
            dynamics: &cp,
            limits: &lim,
        },
        Options::default(),
    )
    .unwrap();
    let want = d / 0.8 + 0.8 / a;
    assert!(
        (r.total_time - want).abs() < 1e-10 * want,
        "{} {want}",
        r.total_time
    );
}

#[test]
fn path_of_wrong_size_and_missing_inertias_are_errors() {
    assert!(
        ChainPath::new(
            slider(1.0),
            PiecewisePoly::single(0.0, 1.0, &[vec![0.0], vec![1.0]]).unwrap(),
            Vector3::zeros()
        )
        .is_err()
    );
    let bare = OpenChain::from_space(
        Matrix4::identity(),
        vec![Vector6::new(0.0, 0.0, 0.0, 1.0, 0.0, 0.0)],
        false,
    )
    .unwrap();
    assert!(ChainPath::new(bare, line(1.0), Vector3::zeros()).is_err());
}
