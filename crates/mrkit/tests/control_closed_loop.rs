//! Core tests of the control domain: computed torque against M(θ) a + h(θ, θ̇) from CRBA and
//! RNEA, closed-loop convergence, the reference's integral rule and input validation.

use mrkit::control::{
    ClosedLoop, Gains, IntegralRule, JointController, computed_torque, simulate_control,
};
use mrkit::dynamics::{self, Integrator, Workspace};
use mrkit::model::LinkInertias;
use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

/// The reference's 3-link example arm.
fn arm3() -> LinkInertias {
    let t = |x: f64, y: f64, z: f64| {
        let mut m = Matrix4::identity();
        m[(0, 3)] = x;
        m[(1, 3)] = y;
        m[(2, 3)] = z;
        m
    };
    let mut m12 = t(0.28, 0.13585, 0.0);
    m12[(0, 0)] = 0.0;
    m12[(0, 2)] = 1.0;
    m12[(2, 0)] = -1.0;
    m12[(2, 2)] = 0.0;
    let ml = vec![
        t(0.0, 0.0, 0.089159),
        m12,
        t(0.0, -0.1197, 0.395),
        t(0.0, 0.0, 0.14225),
    ];
    let d = |a: [f64; 6]| Matrix6::from_diagonal(&Vector6::from_row_slice(&a));
    let gl = vec![
        d([0.010267, 0.010267, 0.00666, 3.7, 3.7, 3.7]),
        d([0.22689, 0.22689, 0.0151074, 8.393, 8.393, 8.393]),
        d([0.0494433, 0.0494433, 0.004095, 2.275, 2.275, 2.275]),
    ];
    let s = vec![
        Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
        Vector6::new(0.0, 1.0, 0.0, -0.089159, 0.0, 0.0),
        Vector6::new(0.0, 1.0, 0.0, -0.089159, 0.0, 0.425),
    ];
    dynamics::link_inertias_from_raw(ml, gl, &s).unwrap()
}

#[test]
fn computed_torque_is_mass_matrix_times_command_plus_bias() {
    let li = arm3();
    let mut ws = Workspace::new(3);
    let g = Vector3::new(0.1, -0.2, -9.7);
    let (th, dth, ei) = ([0.3, -0.5, 0.9], [0.2, -0.1, 0.4], [0.05, -0.02, 0.01]);
    let (td, dtd, ddtd) = ([0.5, -0.2, 1.0], [0.0, 0.3, -0.2], [1.0, -0.5, 0.3]);
    let k = Gains::new(3, &[10.0, 20.0, 30.0], &[1.0], &[5.0]).unwrap();
    let mut tau = [0.0; 3];
    computed_torque(
        &li, &mut ws, &th, &dth, &ei, &g, &td, &dtd, &ddtd, &k, &mut tau,
    )
    .unwrap();
    let mut m = [0.0; 9];
    dynamics::crba(&li, &mut ws, &th, &mut m).unwrap();
    let mut h = [0.0; 3];
    dynamics::rnea(&li, &mut ws, &th, &dth, &[0.0; 3], &g, None, &mut h).unwrap();
    for i in 0..3 {
        let mut expect = h[i];
        for j in 0..3 {
            let a =
                ddtd[j] + k.kp[j] * (td[j] - th[j]) + k.ki[j] * ei[j] + k.kd[j] * (dtd[j] - dth[j]);
            expect += m[i * 3 + j] * a;
        }
        assert!(
            (tau[i] - expect).abs() < 1e-10,
            "{i}: {} vs {expect}",
            tau[i]
        );
    }
}

fn run(
    li: &LinkInertias,
    ctl: JointController,
    ki: f64,
    steps: usize,
    rule: IntegralRule,
) -> mrkit::Result<mrkit::control::SimulationLog> {
    let k = Gains::new(3, &[100.0], &[ki], &[20.0])?;
    let cl = ClosedLoop {
        plant: li,
        g: dynamics::GRAVITY,
        model: li,
        g_model: dynamics::GRAVITY,
        controller: ctl,
        gains: &k,
        tau_limit: None,
        dt: 1e-3,
        substeps: 1,
        method: Integrator::Rk4,
        integral: rule,
    };
    let td: Vec<f64> = (0..steps).flat_map(|_| [0.5, -0.3, 0.8]).collect();
    let z = vec![0.0; 3 * steps];
    let (mut a, mut b) = (Workspace::new(3), Workspace::new(3));
    simulate_control(
        &cl, &mut a, &mut b, &[0.0; 3], &[0.0; 3], &td, &z, &z, None, None, None,
    )
}

#[test]
fn closed_loop_set_point_converges() {
    let li = arm3();
    for ctl in [JointController::ComputedTorque, JointController::PidGravity] {
        let log = run(&li, ctl, 0.0, 3000, IntegralRule::Standard).unwrap();
        let last = &log.error[log.error.len() - 3..];
        assert!(last.iter().all(|e| e.abs() < 1e-6), "{ctl:?}: {last:?}");
    }
    // PID without gravity compensation: a steady error that the integral term removes
    let worst = |l: &mrkit::control::SimulationLog| {
        l.error[l.error.len() - 3..]
            .iter()
            .fold(0.0f64, |m, e| m.max(e.abs()))
    };
    let pd = run(&li, JointController::Pid, 0.0, 8000, IntegralRule::Standard).unwrap();
    let pid = run(
        &li,
        JointController::Pid,
        50.0,
        8000,
        IntegralRule::Standard,
    )
    .unwrap();
    assert!(worst(&pd) > 0.05, "{}", worst(&pd));
    assert!(
        worst(&pid) < 0.1 * worst(&pd),
        "{} vs {}",
        worst(&pid),
        worst(&pd)
    );
}

#[test]
fn reference_integral_rule_adds_current_error() {
    let li = arm3();
    let log = run(
        &li,
        JointController::ComputedTorque,
        1.0,
        3,
        IntegralRule::Reference,
    )
    .unwrap();
    // at step 0 the controller sees eint = 0 + e_0; at step 1, dt (θ_d − θ_1) + e_1
    for i in 0..3 {
        assert_eq!(log.eint[i], log.error[i]);
        let td = [0.5, -0.3, 0.8][i];
        let expect = 1e-3 * (td - log.theta[3 + i]) + log.error[3 + i];
        assert!((log.eint[3 + i] - expect).abs() < 1e-15);
    }
}

#[test]
fn bad_input_names_the_argument() {
    let li = arm3();
    assert!(
        matches!(Gains::new(3, &[1.0, 2.0], &[0.0], &[0.0]), Err(e) if e.to_string().starts_with("Kp"))
    );
    assert!(
        matches!(Gains::new(3, &[1.0], &[-1.0], &[0.0]), Err(e) if e.to_string().starts_with("Ki"))
    );
    let k = Gains::new(3, &[1.0], &[0.0], &[1.0]).unwrap();
    let mut cl = ClosedLoop {
        plant: &li,
        g: dynamics::GRAVITY,
        model: &li,
        g_model: dynamics::GRAVITY,
        controller: JointController::Pid,
        gains: &k,
        tau_limit: None,
        dt: 0.0,
        substeps: 1,
        method: Integrator::Euler,
        integral: IntegralRule::Standard,
    };
    let (mut a, mut b) = (Workspace::new(3), Workspace::new(3));
    let z = vec![0.0; 6];
    let e = simulate_control(
        &cl, &mut a, &mut b, &[0.0; 3], &[0.0; 3], &z, &z, &z, None, None, None,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("dt"), "{e}");
    cl.dt = 0.01;
    let e = simulate_control(
        &cl,
        &mut a,
        &mut b,
        &[0.0; 3],
        &[0.0; 3],
        &z,
        &z[..3],
        &z,
        None,
        None,
        None,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("dthetamatd"), "{e}");
    let lim = [1.0, 0.0, 1.0];
    cl.tau_limit = Some(&lim);
    let e = simulate_control(
        &cl, &mut a, &mut b, &[0.0; 3], &[0.0; 3], &z, &z, &z, None, None, None,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("tau_limit"), "{e}");
}
