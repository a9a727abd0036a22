//! Core tests of the closed chains (book chapter 7): inverse/forward round trips, loop
//! closure of every forward solution, Jacobians against central differences of the forward
//! kinematics, statics by virtual work, singularities constructed of each kind, bad input.

use mrkit::closed_chains::delta::{Delta, Elbow};
use mrkit::closed_chains::four_bar::{FourBar, Grashof};
use mrkit::closed_chains::singularity::Singularity;
use mrkit::closed_chains::stewart_gough::{NewtonOptions, StewartGough};
use mrkit::closed_chains::three_rpr::ThreeRpr;
use mrkit::lie::se3;
use nalgebra::{Matrix4, Vector2, Vector3, Vector6};

struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn s(&mut self) -> f64 {
        2.0 * self.u() - 1.0
    }
}

fn platform() -> StewartGough {
    StewartGough::symmetric(1.0, 0.6, 0.2, 0.25).unwrap()
}

/// A pose near the platform's working position, 1 m above the base.
fn pose(rng: &mut Rng, amp: f64) -> Matrix4<f64> {
    let mut v = Vector6::from_fn(|_, _| rng.s() * amp);
    v[5] += 1.0;
    se3::exp(&v)
}

/// The stopping tolerance 1e-12 relative to the longest leg (about 1.2 here).
const SG_TOL: f64 = 2e-12;

#[test]
fn stewart_gough_round_trip_from_a_nearby_guess() {
    let sg = platform();
    let mut rng = Rng(1);
    for _ in 0..200 {
        let t = pose(&mut rng, 0.2);
        let l = sg.ik(&t);
        let guess = t * se3::exp(&Vector6::from_fn(|_, _| rng.s() * 0.05));
        let r = sg.fk(&l, &guess, &NewtonOptions::default()).unwrap();
        assert!(r.converged, "{r:?}");
        assert!(r.iterations <= 8, "{}", r.iterations);
        assert!((r.t - t).amax() < 1e-10, "{}", (r.t - t).amax());
        assert!((sg.ik(&r.t) - l).amax() < SG_TOL);
    }
}

#[test]
fn stewart_gough_jacobian_matches_central_differences() {
    let sg = platform();
    let mut rng = Rng(2);
    for _ in 0..20 {
        let t = pose(&mut rng, 0.2);
        let ji = sg.inverse_jacobian_space(&t);
        let jb = sg.inverse_jacobian_body(&t);
        let h = 1e-6;
        for k in 0..6 {
            let mut e = Vector6::zeros();
            e[k] = h;
            // Space twist: T(ε) = exp(ε) T; body twist: T exp(ε).
            let ds = (sg.ik(&(se3::exp(&e) * t)) - sg.ik(&(se3::exp(&-e) * t))) / (2.0 * h);
            let db = (sg.ik(&(t * se3::exp(&e))) - sg.ik(&(t * se3::exp(&-e)))) / (2.0 * h);
            assert!((ds - ji.column(k)).amax() < 1e-8);
            assert!((db - jb.column(k)).amax() < 1e-8);
        }
        // Forward Jacobian: V = J l̇ is the inverse, and J_b = Ad_{T^-1} J_s.
        let j = sg.jacobian(&t, false).unwrap();
        assert!((j * ji - nalgebra::Matrix6::identity()).amax() < 1e-9);
        let jbf = sg.jacobian(&t, true).unwrap();
        assert!((jbf - se3::adjoint(&se3::inverse(&t)) * j).amax() < 1e-9);
        // Statics by virtual work: τᵀ l̇ = Fᵀ V for the wrench F produced by τ.
        let tau = Vector6::from_fn(|_, _| rng.s());
        let v = Vector6::from_fn(|_, _| rng.s());
        let f = sg.wrench(&t, &tau, false);
        assert!((tau.dot(&(ji * v)) - f.dot(&v)).abs() < 1e-12);
        let back = sg.leg_forces(&t, &f, false).unwrap();
        assert!((back - tau).amax() < 1e-9);
    }
}

#[test]
fn stewart_gough_search_finds_the_true_pose_and_only_closing_ones() {
    let sg = platform();
    let mut rng = Rng(3);
    let t = pose(&mut rng, 0.2);
    let l = sg.ik(&t);
    let set = sg.fk_solutions(&l, 300, 7).unwrap();
    assert!(set.poses.len() >= 2, "{}", set.poses.len());
    assert!(set.poses.iter().any(|q| (q - t).amax() < 1e-9));
    for q in &set.poses {
        assert!((sg.ik(q) - l).amax() < 1e-10);
        assert!(se3::distance(q) < 1e-12);
    }
    // Planar base and platform: the mirror image in the base plane is a solution too.
    let mirror = Matrix4::from_diagonal(&nalgebra::Vector4::new(1.0, 1.0, -1.0, 1.0));
    let tm = mirror * t * mirror;
    assert!(set.poses.iter().any(|q| (q - tm).amax() < 1e-9));
}

#[test]
fn stewart_gough_lengths_that_cannot_close() {
    let sg = platform();
    // Legs far too short to span the anchors' offsets.
    let l = Vector6::repeat(0.05);
    let r = sg
        .fk(&l, &Matrix4::identity(), &NewtonOptions::default())
        .unwrap();
    assert!(!r.converged && r.residual > 1e-3);
    assert!(sg.fk_solutions(&l, 50, 0).unwrap().poses.is_empty());
    assert!(
        sg.fk(
            &Vector6::repeat(-1.0),
            &Matrix4::identity(),
            &NewtonOptions::default()
        )
        .is_err()
    );
}

#[test]
fn stewart_gough_rejects_degenerate_anchors() {
    let sg = platform();
    let mut b = sg.base;
    let mut p = sg.platform;
    b[1] = b[0];
    p[1] = p[0];
    assert!(StewartGough::new(b, p).is_err());
    // A 6-3 design (pairs sharing a platform anchor) is legitimate.
    let mut p3 = sg.platform;
    p3[1] = p3[0];
    assert!(StewartGough::new(sg.base, p3).is_ok());
    let line = std::array::from_fn(|i| Vector3::new(i as f64, 0.0, 0.0));
    assert!(StewartGough::new(line, sg.platform).is_err());
}

#[test]
fn stewart_gough_singularities() {
    let sg = platform();
    let t = se3::exp(&Vector6::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0));
    let s = sg.singularity(&t, 1e-9).unwrap();
    assert!(!s.any(), "{s:?}");
    // Platform in the base plane, rotated: all six legs horizontal, lines in one plane.
    let flat = se3::exp(&Vector6::new(0.0, 0.0, 0.3, 0.0, 0.0, 0.0));
    let s = sg.singularity(&flat, 1e-9).unwrap();
    assert!(s.actuator && !s.configuration_space, "{s:?}");
    assert!(sg.jacobian(&flat, false).is_err());
    // Rotated by 90° about z (Fichter's singularity of the symmetric design).
    let twist = se3::exp(&Vector6::new(
        0.0,
        0.0,
        std::f64::consts::FRAC_PI_2,
        0.0,
        0.0,
        1.0,
    ));
    assert!(sg.singularity(&twist, 1e-9).unwrap().actuator);
    let near = se3::exp(&Vector6::new(0.0, 0.0, 1.4, 0.0, 0.0, 1.0));
    assert!(!sg.singularity(&near, 1e-9).unwrap().actuator);
}

#[test]
fn four_bar_grashof_types() {
    let g = |a: f64, b: f64, c: f64, d: f64| FourBar::new(a, b, c, d).unwrap().grashof();
    assert_eq!(g(4.0, 1.0, 3.5, 3.0), Grashof::CrankRocker);
    assert_eq!(g(1.0, 3.0, 3.5, 3.0), Grashof::DoubleCrank);
    assert_eq!(g(3.0, 3.5, 1.0, 3.0), Grashof::DoubleRocker);
    assert_eq!(g(4.0, 3.5, 3.0, 1.0), Grashof::RockerCrank);
    assert_eq!(g(2.0, 1.0, 2.0, 1.0), Grashof::ChangePoint);
    assert_eq!(g(3.0, 2.0, 2.5, 2.2), Grashof::NonGrashof);
    assert!(FourBar::new(10.0, 1.0, 1.0, 1.0).is_err());
}

#[test]
fn four_bar_forward_and_inverse() {
    let fb = FourBar::new(4.0, 1.0, 3.5, 3.0).unwrap();
    let mut rng = Rng(4);
    for _ in 0..200 {
        let t2 = rng.s() * std::f64::consts::PI;
        let sols = fb
            .fk(t2)
            .unwrap()
            .expect("a crank-rocker assembles at every input");
        for s in sols {
            let th = [t2, s.theta_coupler, s.theta_output];
            assert!(fb.closure(&th).amax() < 1e-12);
            // Inverse: one of the inputs for this output is t2.
            let back = fb.ik(s.theta_output).unwrap().unwrap();
            assert!(back.iter().any(|(a, _)| {
                (Vector2::new(a.cos(), a.sin()) - Vector2::new(t2.cos(), t2.sin())).amax() < 1e-10
            }));
            // Jacobian against central differences of the same branch.
            let (d3, d4) = fb.jacobian(t2, &s).unwrap();
            let h = 1e-6;
            let near = |x: f64| {
                fb.fk(x)
                    .unwrap()
                    .unwrap()
                    .into_iter()
                    .min_by(|p, q| {
                        (p.theta_output - s.theta_output)
                            .abs()
                            .total_cmp(&(q.theta_output - s.theta_output).abs())
                    })
                    .unwrap()
            };
            let (p, m) = (near(t2 + h), near(t2 - h));
            assert!(((p.theta_output - m.theta_output) / (2.0 * h) - d4).abs() < 1e-6);
            assert!(((p.theta_coupler - m.theta_coupler) / (2.0 * h) - d3).abs() < 1e-6);
        }
    }
    // A double rocker cannot take every input angle: outside its range no assembly.
    let dr = FourBar::new(3.0, 3.5, 1.0, 3.0).unwrap();
    let (lo, hi) = dr.input_range();
    assert!(lo > 0.0 && hi < std::f64::consts::PI);
    assert!(dr.fk(0.5 * lo).unwrap().is_none());
    assert!(dr.fk(0.5 * (lo + hi)).unwrap().is_some());
}

fn sing(s: Singularity) -> (bool, bool, bool) {
    (s.configuration_space, s.actuator, s.end_effector)
}

#[test]
fn four_bar_singularities_of_each_kind() {
    let tol = 1e-9;
    let fb = FourBar::new(4.0, 1.0, 3.5, 3.0).unwrap();
    // Regular.
    let s = fb.fk(1.0).unwrap().unwrap()[0];
    assert_eq!(
        sing(
            fb.singularity(&[1.0, s.theta_coupler, s.theta_output], tol)
                .unwrap()
        ),
        (false, false, false)
    );
    // End-effector: crank and coupler aligned (the output at a limit position), |O₂B| = a + b.
    let ext = fb.input + fb.coupler; // |O₂B| = 4.5
    // Interior angle at O₄ is π − θ₄.
    let cos4 = -(fb.ground * fb.ground + fb.output * fb.output - ext * ext)
        / (2.0 * fb.ground * fb.output);
    let t4 = cos4.acos();
    let b = Vector2::new(fb.ground + fb.output * t4.cos(), fb.output * t4.sin());
    let t2 = b.y.atan2(b.x);
    let th = [t2, t2, t4];
    assert!(fb.closure(&th).amax() < 1e-12);
    assert_eq!(
        sing(fb.singularity(&th, tol).unwrap()),
        (false, false, true)
    );
    // Actuator: coupler and output aligned (θ₃ = θ₄ + π, i.e. B folded back over the output).
    let dr = FourBar::new(3.0, 3.5, 1.0, 3.0).unwrap(); // double rocker: input limit positions
    let (lo, _) = dr.input_range();
    let asm = dr.fk(lo).unwrap().unwrap()[0];
    let th = [lo, asm.theta_coupler, asm.theta_output];
    assert!(dr.closure(&th).amax() < 1e-9);
    let s = dr.singularity(&th, 1e-6).unwrap();
    assert!(s.actuator && !s.configuration_space, "{s:?}");
    let asm = dr.fk(lo + 0.05).unwrap().unwrap()[0];
    assert!(
        !dr.singularity(&[lo + 0.05, asm.theta_coupler, asm.theta_output], 1e-6)
            .unwrap()
            .actuator
    );
    // Configuration space: change-point linkage with all links on the ground line.
    let cp = FourBar::new(2.0, 1.0, 2.0, 1.0).unwrap();
    let th = [0.0, 0.0, 0.0]; // A = (1,0), B = (3,0), O₄B = 1 ✓
    assert!(cp.closure(&th).amax() < 1e-15);
    let s = cp.singularity(&th, tol).unwrap();
    assert!(s.configuration_space, "{s:?}");
}

fn rpr() -> ThreeRpr {
    ThreeRpr::new(
        [
            Vector2::new(0.0, 0.0),
            Vector2::new(4.0, 0.0),
            Vector2::new(1.0, 3.5),
        ],
        [
            Vector2::new(-0.5, -0.3),
            Vector2::new(0.7, -0.2),
            Vector2::new(0.1, 0.6),
        ],
    )
    .unwrap()
}

#[test]
fn three_rpr_forward_kinematics_contains_the_pose_and_closes() {
    let m = rpr();
    let mut rng = Rng(5);
    for _ in 0..300 {
        let pose = Vector3::new(rng.s() * 3.0, 1.5 + rng.s(), 1.2 + rng.s());
        let l = m.ik(&pose);
        let sols = m.fk_all(&l).unwrap();
        // A real sextic has an even number of real roots (no root at t = ∞ by construction).
        assert!(
            sols.len() <= 6 && sols.len().is_multiple_of(2),
            "{}",
            sols.len()
        );
        assert!(
            sols.iter().any(|s| (s - pose).amax() < 1e-10),
            "{pose:?} {sols:?}"
        );
        for s in &sols {
            assert!((m.ik(s) - l).amax() < 1e-10);
        }
        // The Jacobian against central differences of the inverse kinematics (whose inverse
        // it is) and of the forward kinematics on the same assembly mode.
        let ji = m.inverse_jacobian(&pose);
        let h = 1e-6;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let d = (m.ik(&(pose + e)) - m.ik(&(pose - e))) / (2.0 * h);
            assert!((d - ji.column(k)).amax() < 1e-7);
        }
    }
}

#[test]
fn three_rpr_singularities() {
    let m = rpr();
    let pose = Vector3::new(0.2, 1.5, 1.2);
    assert!(!m.singularity(&pose, 1e-9).unwrap().any());
    // A leg of zero length: platform pivot 0 on base pivot 0.
    let p0 = Vector3::new(0.0, 0.5, 0.3); // R(0) b_0 = (-0.5, -0.3)
    let s = m.singularity(&p0, 1e-9).unwrap();
    assert!(
        s.configuration_space && s.actuator && !s.end_effector,
        "{s:?}"
    );
    // Actuator singularity: at fixed (x, y) det J⁻¹(φ) changes sign; bisect to its zero.
    let det = |phi: f64| {
        m.inverse_jacobian(&Vector3::new(phi, 1.5, 1.2))
            .determinant()
    };
    let grid: Vec<f64> = (0..=400).map(|k| -3.1 + 6.2 * k as f64 / 400.0).collect();
    let k = (0..400)
        .find(|&k| det(grid[k]) * det(grid[k + 1]) < 0.0)
        .unwrap();
    let (mut lo, mut hi) = (grid[k], grid[k + 1]);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(lo) * det(mid) <= 0.0 {
            hi = mid
        } else {
            lo = mid
        }
    }
    let s = m.singularity(&Vector3::new(lo, 1.5, 1.2), 1e-9).unwrap();
    assert!(
        s.actuator && !s.configuration_space && !s.end_effector,
        "{s:?}"
    );
    assert!(m.jacobian(&Vector3::new(lo, 1.5, 1.2)).is_err());
    assert!(
        !m.singularity(&Vector3::new(lo + 0.05, 1.5, 1.2), 1e-9)
            .unwrap()
            .any()
    );
}

#[test]
fn three_rpr_bad_input() {
    let m = rpr();
    assert!(m.fk_all(&Vector3::new(1.0, -1.0, 1.0)).is_err());
    // Legs far too short: no assembly.
    assert!(
        m.fk_all(&Vector3::new(0.01, 0.01, 0.01))
            .unwrap()
            .is_empty()
    );
    let b = [
        Vector2::new(0.0, 0.0),
        Vector2::new(0.0, 0.0),
        Vector2::new(1.0, 3.5),
    ];
    assert!(ThreeRpr::new(b, m.platform).is_err());
}

fn delta() -> Delta {
    Delta::new(0.2, 0.05, 0.3, 0.8).unwrap()
}

#[test]
fn delta_round_trip_and_jacobian() {
    let d = delta();
    let mut rng = Rng(6);
    for _ in 0..300 {
        let p = Vector3::new(rng.s() * 0.12, rng.s() * 0.12, -0.65 + rng.s() * 0.1);
        let th = d.ik(&p, Elbow::Out).unwrap().unwrap();
        let sols = d.fk(&th).unwrap();
        assert_eq!(sols.len(), 2);
        assert!((sols[0] - p).amax() < 1e-10, "{:?} {p:?}", sols[0]);
        assert!(sols[0].z < sols[1].z);
        let th_in = d.ik(&p, Elbow::In).unwrap().unwrap();
        assert!(d.fk(&th_in).unwrap().iter().any(|s| (s - p).amax() < 1e-10));
        let j = d.jacobian(&th, &p).unwrap();
        let h = 1e-6;
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            let dp = (d.fk(&(th + e)).unwrap()[0] - d.fk(&(th - e)).unwrap()[0]) / (2.0 * h);
            assert!((dp - j.column(k)).amax() < 1e-6, "{dp:?} {:?}", j.column(k));
        }
        // Statics: τ = Jᵀ F gives τᵀ θ̇ = Fᵀ ṗ.
        let f = Vector3::new(rng.s(), rng.s(), rng.s());
        let w = Vector3::new(rng.s(), rng.s(), rng.s());
        assert!(((j.transpose() * f).dot(&w) - f.dot(&(j * w))).abs() < 1e-12);
    }
    assert!(
        d.ik(&Vector3::new(0.0, 0.0, -5.0), Elbow::Out)
            .unwrap()
            .is_none()
    );
}

#[test]
fn delta_singularities() {
    let d = delta();
    let p = Vector3::new(0.0, 0.0, -0.6);
    let th = d.ik(&p, Elbow::Out).unwrap().unwrap();
    assert!(!d.singularity(&th, &p, 1e-9).unwrap().any());
    // All three arms folded, forearm back along the upper arm: with s = R − r, on the axis
    // at cos θ = s / (L_b − L_a), z = s tan θ (θ < 0, arms up): B = 0, A regular.
    let sr = d.base_radius - d.platform_radius;
    let th0 = -(sr / (d.forearm - d.upper_arm)).acos();
    let th = Vector3::repeat(th0);
    let p = Vector3::new(0.0, 0.0, sr * th0.tan());
    for i in 0..3 {
        assert!(((p - d.centre(i, th0).0).norm() - d.forearm).abs() < 1e-12);
    }
    let s = d.singularity(&th, &p, 1e-9).unwrap();
    assert_eq!(sing(s), (false, false, true), "{s:?}");
    let p = Vector3::new(0.0, 0.0, sr * th0.tan() - 0.05);
    let th = d.ik(&p, Elbow::Out).unwrap().unwrap();
    assert!(!d.singularity(&th, &p, 1e-9).unwrap().any());
}

mod general_loops {
    use super::*;
    use mrkit::closed_chains::loops::LoopChain;
    use nalgebra::DVector;

    fn revolute_z(x: f64, y: f64) -> Vector6<f64> {
        Vector6::new(0.0, 0.0, 1.0, y, -x, 0.0)
    }

    /// The four-bar (4, 1, 3.5, 3) as one loop of four revolute joints at its pivots, assembled
    /// at the input angle t0 on branch 0; joint values are relative angles from there.
    fn four_bar_loop(t0: f64) -> (FourBar, LoopChain, [f64; 3]) {
        let fb = FourBar::new(4.0, 1.0, 3.5, 3.0).unwrap();
        let s = fb.fk(t0).unwrap().unwrap()[0];
        let a = (t0.cos(), t0.sin());
        let b = (
            a.0 + 3.5 * s.theta_coupler.cos(),
            a.1 + 3.5 * s.theta_coupler.sin(),
        );
        let screws = vec![
            revolute_z(0.0, 0.0),
            revolute_z(a.0, a.1),
            revolute_z(b.0, b.1),
            revolute_z(4.0, 0.0),
        ];
        let mut m = Matrix4::identity();
        m[(0, 3)] = b.0;
        m[(1, 3)] = b.1;
        let lc = LoopChain::new(
            screws,
            vec![vec![(0, 1.0), (1, 1.0), (2, 1.0), (3, 1.0)]],
            vec![0],
            vec![(0, 1.0), (1, 1.0)],
            m,
            true,
        )
        .unwrap();
        (fb, lc, [t0, s.theta_coupler, s.theta_output])
    }

    #[test]
    fn four_bar_as_a_general_loop_matches_the_closed_form() {
        let (fb, lc, home) = four_bar_loop(0.7);
        for d in [-0.3, -0.1, 0.05, 0.2, 0.4] {
            let mut th = DVector::zeros(4);
            th[0] = d;
            let r = lc.solve_passive(&th, 1e-13, 50).unwrap();
            assert!(r.converged, "{r:?}");
            let t2 = home[0] + d;
            let t3 = home[1] + r.theta[0] + r.theta[1];
            let t4 = home[2] + r.theta[0] + r.theta[1] + r.theta[2];
            assert!(fb.closure(&[t2, t3, t4]).amax() < 1e-12);
            let s = fb.fk(t2).unwrap().unwrap()[0];
            assert!((s.theta_output - t4).abs() < 1e-10);
            // Passive rates in relative angles: θ₃ = θ₂ + θ_A, θ₄ = θ₃ + θ_B.
            let dp = lc.passive_jacobian(&r.theta).unwrap();
            let (d3, d4) = fb.jacobian(t2, &s).unwrap();
            assert!((1.0 + dp[(0, 0)] - d3).abs() < 1e-9);
            assert!((1.0 + dp[(0, 0)] + dp[(1, 0)] - d4).abs() < 1e-9);
            // Forward Jacobian (planar twist of the coupler point frame) against differences.
            let ja = lc.forward_jacobian(&r.theta).unwrap();
            let h = 1e-6;
            let pose_at = |x: f64| {
                let mut t = r.theta.clone();
                t[0] = x;
                let rr = lc.solve_passive(&t, 1e-14, 50).unwrap();
                lc.end_effector(&rr.theta).unwrap()
            };
            let v = se3::log(&(pose_at(d + h) * se3::inverse(&pose_at(d - h)))) / (2.0 * h);
            for row in 0..6 {
                assert!((v[row] - ja[(row, 0)]).abs() < 1e-6, "{v:?} {ja:?}");
            }
        }
        let th = DVector::zeros(4);
        assert!(!lc.singularity(&th, 1e-9).unwrap().any());
    }

    #[test]
    fn bad_loop_descriptions() {
        let s = vec![revolute_z(0.0, 0.0), revolute_z(1.0, 0.0)];
        let m = Matrix4::identity();
        assert!(
            LoopChain::new(
                s.clone(),
                vec![vec![(0, 1.0), (5, 1.0)]],
                vec![0],
                vec![],
                m,
                true
            )
            .is_err()
        );
        assert!(
            LoopChain::new(
                s.clone(),
                vec![vec![(0, 1.0), (1, 2.0)]],
                vec![0],
                vec![],
                m,
                true
            )
            .is_err()
        );
        assert!(
            LoopChain::new(
                s.clone(),
                vec![vec![(0, 1.0), (1, 1.0)]],
                vec![0, 0],
                vec![],
                m,
                true
            )
            .is_err()
        );
        let bad = vec![
            Vector6::new(0.0, 0.0, 2.0, 0.0, 0.0, 0.0),
            revolute_z(1.0, 0.0),
        ];
        assert!(
            LoopChain::new(
                bad,
                vec![vec![(0, 1.0), (1, 1.0)]],
                vec![0],
                vec![],
                m,
                true
            )
            .is_err()
        );
    }
}

#[test]
fn three_rrr_round_trip_on_every_branch() {
    use mrkit::closed_chains::three_rrr::ThreeRrr;
    let m = ThreeRrr::new(rpr().base, rpr().platform, [1.2, 1.3, 1.1], [1.5, 1.4, 1.6]).unwrap();
    let mut rng = Rng(8);
    let mut n = 0;
    for _ in 0..100 {
        let pose = Vector3::new(rng.s() * 0.6, 1.7 + rng.s() * 0.5, 1.2 + rng.s() * 0.4);
        for br in 0..8usize {
            let branches = [br & 1, (br >> 1) & 1, (br >> 2) & 1];
            let Some(th) = m.ik(&pose, branches).unwrap() else {
                continue;
            };
            let modes = m.fk_all(&th).unwrap();
            assert!(modes.iter().any(|q| (q - pose).amax() < 1e-10));
            let el = m.elbows(&th);
            for q in &modes {
                let piv = m.pivots(q);
                for i in 0..3 {
                    assert!(((piv[i] - el[i]).norm() - m.distal[i]).abs() < 1e-10);
                }
            }
            n += 1;
        }
    }
    assert!(n > 100, "{n}");
}
