//! Property tests (proptest) of SO(3), SE(3), twists, wrenches and screws: the identities of
//! the Lie groups (docs/rigid_body.md) at identity, near identity, on random elements and on the
//! curated singular inputs.

mod lie_common;

use lie_common::{Rng, curated_angles, curated_axes, half_turns};
use mrkit::lie::{se3, so3};
use mrkit::spatial::{Twist, Wrench, screw_axis, screw_parameters};
use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};
use proptest::prelude::*;
use std::f64::consts::PI;

fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-r..r, -r..r, -r..r).prop_map(|(a, b, c)| Vector3::new(a, b, c))
}

/// Exponential coordinates with ‖ω‖ < π, including scaled-down tiny ones and near-π ones.
fn omega() -> impl Strategy<Value = Vector3<f64>> {
    fn axis() -> impl Strategy<Value = Vector3<f64>> {
        vec3(1.0)
            .prop_filter("nonzero", |v| v.norm() > 1e-3)
            .prop_map(|v| v.normalize())
    }
    prop_oneof![
        (axis(), 0.0..(PI - 1e-9)).prop_map(|(a, t)| a * t),
        (axis(), -16.0..-5.0f64).prop_map(|(a, k)| a * 10f64.powf(k)),
        (axis(), -12.0..-3.0f64).prop_map(|(a, k)| a * (PI * (1.0 - 10f64.powf(k)))),
    ]
}

fn twist() -> impl Strategy<Value = Vector6<f64>> {
    (omega(), vec3(10.0)).prop_map(|(w, v)| se3::join(&w, &v))
}

fn transform() -> impl Strategy<Value = Matrix4<f64>> {
    twist().prop_map(|v| se3::exp(&v))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn so3_exp_is_a_rotation(w in omega()) {
        let r = so3::exp(&w);
        prop_assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        prop_assert!(close(r.determinant(), 1.0, 1e-14));
        prop_assert!((so3::exp(&-w) - r.transpose()).norm() < 1e-15);
    }

    #[test]
    fn so3_log_exp_round_trip(w in omega()) {
        let r = so3::exp(&w);
        let back = so3::log(&r);
        prop_assert!((back - w).norm() <= 1e-12 * w.norm().max(1.0), "{w:?} -> {back:?}");
        prop_assert!((so3::exp(&back) - r).norm() <= 1e-12);
    }

    #[test]
    fn so3_hat_vee(w in vec3(5.0), x in vec3(5.0)) {
        prop_assert_eq!(so3::vee(&so3::hat(&w)), w);
        prop_assert!((so3::hat(&w) * x - w.cross(&x)).norm() < 1e-13);
    }

    #[test]
    fn so3_adjoint_identity(w in omega(), u in omega()) {
        // R exp([u]) Rᵀ = exp([R u])
        let r = so3::exp(&w);
        let lhs = r * so3::exp(&u) * r.transpose();
        prop_assert!((lhs - so3::exp(&(r * u))).norm() < 1e-13);
    }

    #[test]
    fn so3_projection_of_noisy_rotation(w in omega(), n in proptest::array::uniform9(-1e-4..1e-4f64)) {
        let r = so3::exp(&w);
        let noisy = r + Matrix3::from_row_slice(&n);
        let p = so3::project(&noisy);
        prop_assert!(so3::orthogonality_defect(&p) < 1e-14);
        prop_assert!((p - r).norm() < 1e-3);
        // Nearest: no farther than the rotation we perturbed.
        prop_assert!(so3::distance(&noisy) <= (noisy - r).norm() + 1e-15);
        // Idempotent.
        prop_assert!((so3::project(&p) - p).norm() < 1e-14);
        // log of a noisy rotation is close to log of the rotation (no blow-up near π).
        let lw = so3::log(&noisy);
        prop_assert!(lw.iter().all(|x| x.is_finite()));
        prop_assert!((so3::exp(&lw) - r).norm() < 1e-2);
    }

    #[test]
    fn so3_projection_of_reflection(w in omega(), s in proptest::array::uniform3(0.5..2.0f64)) {
        // m = R diag(s) with one sign flipped has det < 0; the nearest rotation beats every
        // sampled rotation and in particular R itself.
        let r = so3::exp(&w);
        let m = r * Matrix3::from_diagonal(&Vector3::new(s[0], s[1], -s[2]));
        let p = so3::project(&m);
        prop_assert!(close(p.determinant(), 1.0, 1e-12));
        prop_assert!((m - p).norm() <= (m - r).norm() + 1e-12);
    }

    #[test]
    fn se3_exp_log_round_trip(v in twist()) {
        let t = se3::exp(&v);
        prop_assert!(se3::orthogonality_defect(&t) < 1e-13);
        let back = se3::log(&t);
        prop_assert!((back - v).norm() <= 1e-12 * v.norm().max(1.0), "{v:?} -> {back:?}");
        let (_, p) = se3::to_rp(&t);
        prop_assert!((se3::exp(&back) - t).norm() <= 1e-12 * p.norm().max(1.0));
    }

    #[test]
    fn se3_exp_is_one_parameter_subgroup(v in twist(), a in 0.0..1.0f64) {
        // exp(aV) exp((1 - a)V) = exp(V)
        let prod = se3::exp(&(v * a)) * se3::exp(&(v * (1.0 - a)));
        prop_assert!((prod - se3::exp(&v)).norm() < 1e-12 * v.norm().max(1.0));
    }

    #[test]
    fn se3_exp_matches_series(v in twist()) {
        // Compare with the truncated matrix series of exp([V]) for moderately sized V.
        let m = se3::hat(&(v * 0.1));
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..30 {
            term = term * m / k as f64;
            sum += term;
        }
        prop_assert!((sum - se3::exp(&(v * 0.1))).norm() < 1e-13);
    }

    #[test]
    fn adjoint_of_product(a in transform(), b in transform()) {
        let lhs = se3::adjoint(&(a * b));
        let rhs = se3::adjoint(&a) * se3::adjoint(&b);
        prop_assert!((lhs - rhs).norm() < 1e-11);
        let inv = se3::adjoint(&se3::inverse(&a)) * se3::adjoint(&a);
        prop_assert!((inv - Matrix6::identity()).norm() < 1e-11);
        prop_assert!((a * se3::inverse(&a) - Matrix4::identity()).norm() < 1e-12);
    }

    #[test]
    fn adjoint_conjugates_hat(t in transform(), v in twist()) {
        // [Ad_T V] = T [V] T⁻¹
        let lhs = se3::hat(&(se3::adjoint(&t) * v));
        let rhs = t * se3::hat(&v) * se3::inverse(&t);
        prop_assert!((lhs - rhs).norm() < 1e-11);
        // T exp([V]) T⁻¹ = exp([Ad_T V])
        let e = t * se3::exp(&v) * se3::inverse(&t);
        prop_assert!((e - se3::exp(&se3::adjoint_apply(&t, &v))).norm() < 1e-10);
    }

    #[test]
    fn bracket_is_commutator_and_jacobi(a in twist(), b in twist(), c in twist()) {
        let comm = se3::hat(&a) * se3::hat(&b) - se3::hat(&b) * se3::hat(&a);
        prop_assert!((se3::hat(&se3::bracket(&a, &b)) - comm).norm() < 1e-11);
        prop_assert!((se3::ad(&a) * b - se3::bracket(&a, &b)).norm() < 1e-12);
        let j = se3::bracket(&a, &se3::bracket(&b, &c))
            + se3::bracket(&b, &se3::bracket(&c, &a))
            + se3::bracket(&c, &se3::bracket(&a, &b));
        prop_assert!(j.norm() < 1e-9);
    }

    #[test]
    fn twist_and_wrench_change_frame(t in transform(), u in transform(), v in twist(), f in twist()) {
        let vb = Twist::from_vector(&v);
        let fb = Wrench::from_vector(&f);
        let va = vb.change_frame(&t);
        let fa = fb.change_frame(&t);
        // Power is frame independent (book section 3.4).
        prop_assert!(close(va.power(&fa), vb.power(&fb), 1e-10 * (1.0 + v.norm() * f.norm() * 100.0)));
        // F_a = Ad_{T_ba}ᵀ F_b.
        let want = se3::adjoint(&se3::inverse(&t)).transpose() * f;
        prop_assert!((fa.to_vector() - want).norm() < 1e-11 * (1.0 + f.norm() * 10.0));
        // Composition: changing {c} -> {b} -> {a} equals changing with T_ab T_bc.
        let twice = vb.change_frame(&u).change_frame(&t);
        prop_assert!((twice.to_vector() - vb.change_frame(&(t * u)).to_vector()).norm() < 1e-10 * (1.0 + v.norm() * 100.0));
        let twice = fb.change_frame(&u).change_frame(&t);
        prop_assert!((twice.to_vector() - fb.change_frame(&(t * u)).to_vector()).norm() < 1e-10 * (1.0 + f.norm() * 100.0));
    }

    #[test]
    fn screw_axis_round_trip(q in vec3(5.0), s in vec3(1.0), h in -5.0..5.0f64) {
        prop_assume!(s.norm() > 1e-3);
        let ax = screw_axis(&q, &s, h).unwrap();
        let (q2, s2, h2) = screw_parameters(&ax).unwrap();
        prop_assert!((s2 - s.normalize()).norm() < 1e-14);
        prop_assert!(close(h2, h, 1e-12));
        // q2 lies on the same line as q: (q2 - q) ∥ s.
        prop_assert!((q2 - q).cross(&s2).norm() < 1e-12);
        // Rotating about the screw by θ moves q along the axis by hθ.
        let t = se3::exp(&(ax * 0.7));
        let moved = t.fixed_view::<3, 3>(0, 0) * q + t.fixed_view::<3, 1>(0, 3);
        prop_assert!((moved - q - s2 * (h * 0.7)).norm() < 1e-12);
    }

    #[test]
    fn axis_angle_round_trip(v in twist()) {
        let (s, th) = se3::axis_angle(&v);
        prop_assert!((s * th - v).norm() < 1e-14 * v.norm().max(1.0));
        let w = Vector3::new(s[0], s[1], s[2]);
        prop_assert!(close(w.norm(), 1.0, 1e-14) || w.norm() == 0.0);
    }
}

#[test]
fn at_identity_and_near_identity() {
    assert_eq!(so3::exp(&Vector3::zeros()), Matrix3::identity());
    assert_eq!(so3::log(&Matrix3::identity()), Vector3::zeros());
    assert_eq!(se3::exp(&Vector6::zeros()), Matrix4::identity());
    assert_eq!(se3::log(&Matrix4::identity()), Vector6::zeros());
    for axis in curated_axes() {
        for scale in [1e-8, 1e-12, 1e-16] {
            let w = axis * scale;
            let back = so3::log(&so3::exp(&w));
            assert!((back - w).norm() <= 1e-15 * scale, "{w:?}");
            let v = se3::join(&w, &Vector3::new(1.0, -2.0, 3.0));
            let back = se3::log(&se3::exp(&v));
            assert!((back - v).norm() <= 1e-15, "{v:?}");
        }
    }
}

#[test]
fn curated_singular_inputs() {
    for th in curated_angles() {
        for axis in curated_axes() {
            let w = axis * th;
            let r = so3::exp(&w);
            let back = so3::log(&r);
            assert!((so3::exp(&back) - r).norm() <= 1e-14, "exp(log) at {w:?}");
            if th < PI - 1e-13 {
                assert!(
                    (back - w).norm() <= 4e-15 * th.max(1.0),
                    "log(exp) at {w:?}: {back:?}"
                );
            } else {
                assert!((back.norm() - th).abs() < 1e-14);
            }
        }
    }
    let mut rng = Rng(7);
    for r in half_turns(&mut rng, 200) {
        let w = so3::log(&r);
        assert!((w.norm() - PI).abs() < 1e-14);
        assert!((so3::exp(&w) - r).norm() < 1e-14);
    }
}

#[test]
fn traces_rounding_past_minus_one_and_three() {
    // Slightly scaled half turn: trace = -1.0000000000000004 < -1.
    let r = Matrix3::from_diagonal(&Vector3::new(-1.0, -1.0, 1.0)) * (1.0 + 2e-16);
    assert!(r.trace() < -1.0);
    let w = so3::log(&r);
    assert!((w - Vector3::new(0.0, 0.0, PI)).norm() < 1e-15);
    // Near-identity with trace rounded above 3.
    let r = Matrix3::identity() * (1.0 + 4e-16) + so3::hat(&Vector3::new(1e-9, 0.0, 0.0));
    assert!(r.trace() > 3.0);
    let w = so3::log(&r);
    assert!((w - Vector3::new(1e-9, 0.0, 0.0)).norm() < 1e-20);
    // A rotation just short of π whose trace rounds to exactly -1: the skew part still decides
    // the sign (the reference returns the opposite axis here).
    let axis = Vector3::new(0.0, 0.6, 0.8);
    let w0 = axis * (PI - 1e-9);
    let r = so3::exp(&w0);
    let w = so3::log(&r);
    assert!((w - w0).norm() < 1e-14);
    let w0 = -axis * (PI - 1e-9);
    assert!((so3::log(&so3::exp(&w0)) - w0).norm() < 1e-14);
}

#[test]
fn membership_and_validation() {
    let mut rng = Rng(3);
    let r = rng.rotation();
    assert!(so3::check(&r, "R").is_ok());
    assert!(so3::check(&(r * 1.001), "R").is_err());
    let refl = r * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
    assert!(so3::check(&refl, "R").is_err());
    let mut t = se3::from_rp(&r, &Vector3::new(1.0, 2.0, 3.0));
    assert!(se3::check(&t, "T").is_ok());
    t[(3, 0)] = 0.01;
    let e = se3::check(&t, "T").unwrap_err().to_string();
    assert!(e.starts_with("T: not an element of SE(3)"), "{e}");
    assert!(so3::check_algebra(&so3::hat(&Vector3::new(1.0, 2.0, 3.0)), "so3mat").is_ok());
    assert!(so3::check_algebra(&Matrix3::identity(), "so3mat").is_err());
    let mut m = se3::hat(&Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0));
    assert!(se3::check_algebra(&m, "se3mat").is_ok());
    m[(3, 3)] = 1.0;
    assert!(se3::check_algebra(&m, "se3mat").is_err());
    // True distances.
    assert!(so3::distance(&r) < 1e-14);
    let d = so3::distance(&(r * 1.1));
    assert!((d - 0.1 * 3f64.sqrt()).abs() < 1e-12);
    let mut m = se3::from_rp(&(r * 1.1), &Vector3::zeros());
    m[(3, 3)] = 1.5;
    assert!((se3::distance(&m) - (0.03 + 0.25f64).sqrt()).abs() < 1e-12);
}
