//! Property tests (proptest) of the Lie groups SO(3) and SE(3), of twists, wrenches and screws.
//!
//! The group identities (docs/rigid_body.md) are written once, generic over
//! [`mrkit::lie::LieGroup`], and run for every group by [`group_suite!`] (the pattern of
//! manif's `MANIF_TEST` and jaxlie's `general_group_test`): random elements, near identity and
//! near π, and the curated singular inputs of `lie_common`. Group-specific properties
//! (projection, hat/vee, the bracket, screw parameters, frame changes) follow.

mod lie_common;

use lie_common::{GroupSample, Rng, curated_angles, curated_axes, half_turns};
use mrkit::lie::{Se3, So3, se3, so3};
use mrkit::spatial::{Twist, Wrench, screw_axis, screw_parameters};
use nalgebra::{Matrix3, Matrix4, Normed, Vector3, Vector6};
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

/// A tangent vector of group G: rotation from [`omega`], linear part (SE(3)) up to 10.
fn tangent<G: GroupSample>() -> impl Strategy<Value = G::Tangent> {
    (omega(), vec3(10.0)).prop_map(|(w, v)| G::tangent(&w, &v))
}

fn twist() -> impl Strategy<Value = Vector6<f64>> {
    tangent::<Se3>()
}

fn transform() -> impl Strategy<Value = Matrix4<f64>> {
    twist().prop_map(|v| se3::exp(&v))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

/// `‖a − b‖ ≤ tol`, or a failure naming the identity.
fn near<T: Copy + std::ops::Sub<Output = T> + Normed<Norm = f64> + std::fmt::Debug>(
    what: &str,
    a: T,
    b: T,
    tol: f64,
) -> Result<(), String> {
    let e = (a - b).norm();
    if e <= tol {
        Ok(())
    } else {
        Err(format!("{what}: error {e:e} > {tol:e} ({a:?} vs {b:?})"))
    }
}

// ---- The group identities, once for every group. ----

/// The element is in its group: orthogonality defect below 1e-13 relative to its size (NaN fails).
fn member<G: GroupSample>(x: &G, what: &str) -> Result<(), String> {
    let d = x.orthogonality_defect();
    if d < 1e-13 * G::scale(x) {
        Ok(())
    } else {
        Err(format!("{}: {what} off the group (defect {d:e})", G::NAME))
    }
}

/// exp lands in the group; exp(−ξ) = exp(ξ)⁻¹; exp(0) is the identity and log(identity) = 0.
fn exp_is_member<G: GroupSample>(a: &G::Tangent) -> Result<(), String> {
    let x = G::exp(a);
    let s = G::scale(&x);
    member(&x, "exp(a)")?;
    near(
        "exp(-a) = exp(a)^-1",
        G::exp(&(-*a)).to_matrix(),
        x.inverse().to_matrix(),
        1e-14 * s,
    )?;
    let zero = *a * 0.0;
    near(
        "exp(0) = e",
        G::exp(&zero).to_matrix(),
        G::identity().to_matrix(),
        0.0,
    )?;
    near("log(e) = 0", G::identity().log(), zero, 0.0)
}

/// log(exp ξ) = ξ inside the injectivity radius, and exp(log X) = X.
fn exp_log_round_trip<G: GroupSample>(a: &G::Tangent) -> Result<(), String> {
    let x = G::exp(a);
    let back = x.log();
    near("log(exp a) = a", back, *a, 1e-12 * a.norm().max(1.0))?;
    near(
        "exp(log X) = X",
        G::exp(&back).to_matrix(),
        x.to_matrix(),
        1e-12 * G::scale(&x),
    )
}

/// X ∘ X⁻¹ = X⁻¹ ∘ X = e, (X⁻¹)⁻¹ = X, X ∘ e = e ∘ X = X, and results stay in the group.
fn inverse_and_identity<G: GroupSample>(a: &G::Tangent, b: &G::Tangent) -> Result<(), String> {
    let (x, y) = (G::exp(a), G::exp(b));
    let e = G::identity().to_matrix();
    let s = G::scale(&x);
    near(
        "X X^-1 = e",
        x.compose(&x.inverse()).to_matrix(),
        e,
        1e-13 * s,
    )?;
    near(
        "X^-1 X = e",
        x.inverse().compose(&x).to_matrix(),
        e,
        1e-13 * s,
    )?;
    near(
        "(X^-1)^-1 = X",
        x.inverse().inverse().to_matrix(),
        x.to_matrix(),
        1e-14 * s,
    )?;
    near(
        "X e = X",
        x.compose(&G::identity()).to_matrix(),
        x.to_matrix(),
        0.0,
    )?;
    near(
        "e X = X",
        G::identity().compose(&x).to_matrix(),
        x.to_matrix(),
        0.0,
    )?;
    near(
        "to/from matrix",
        G::from_matrix(&x.to_matrix()).to_matrix(),
        x.to_matrix(),
        0.0,
    )?;
    near(
        "compose = matrix product",
        x.compose(&y).to_matrix(),
        x.to_matrix() * y.to_matrix(),
        1e-13 * s * G::scale(&y),
    )?;
    member(&x.compose(&y), "X Y")?;
    member(&x.inverse(), "X^-1")
}

/// (X ∘ Y) ∘ Z = X ∘ (Y ∘ Z).
fn associativity<G: GroupSample>(
    a: &G::Tangent,
    b: &G::Tangent,
    c: &G::Tangent,
) -> Result<(), String> {
    let (x, y, z) = (G::exp(a), G::exp(b), G::exp(c));
    let s = G::scale(&x) * G::scale(&y) * G::scale(&z);
    near(
        "(XY)Z = X(YZ)",
        x.compose(&y).compose(&z).to_matrix(),
        x.compose(&y.compose(&z)).to_matrix(),
        1e-13 * s,
    )
}

/// `X exp(ξ) X⁻¹ = exp(Ad_X ξ)`, `X hat(ξ) X⁻¹ = hat(Ad_X ξ)`, `act = [Ad] ·`,
/// `Ad_{XY} = Ad_X Ad_Y` and `Ad_{X⁻¹} Ad_X = I`.
fn adjoint_identities<G: GroupSample>(a: &G::Tangent, b: &G::Tangent) -> Result<(), String> {
    let (x, y) = (G::exp(a), G::exp(b));
    let (sx, sy) = (G::scale(&x), G::scale(&y));
    let s = sx * sx * b.norm().max(1.0);
    let ad_b = x.act(b);
    near("act = [Ad] xi", ad_b, x.adjoint() * *b, 1e-13 * s)?;
    let conj = x.compose(&G::exp(b)).compose(&x.inverse());
    near(
        "X exp(b) X^-1 = exp(Ad_X b)",
        conj.to_matrix(),
        G::exp(&ad_b).to_matrix(),
        1e-11 * s * sy,
    )?;
    let hat = x.to_matrix() * G::hat(b) * x.inverse().to_matrix();
    near("X hat(b) X^-1 = hat(Ad_X b)", hat, G::hat(&ad_b), 1e-12 * s)?;
    near(
        "Ad_XY = Ad_X Ad_Y",
        x.compose(&y).adjoint(),
        x.adjoint() * y.adjoint(),
        1e-12 * sx * sy,
    )?;
    near(
        "Ad_X^-1 Ad_X = I",
        x.inverse().adjoint() * x.adjoint(),
        G::identity().adjoint(),
        1e-12 * sx * sx,
    )
}

/// One-parameter subgroup: `exp(tξ) exp((1 − t)ξ) = exp(ξ)`; exp agrees with the matrix series.
fn one_parameter_subgroup<G: GroupSample>(a: &G::Tangent, t: f64) -> Result<(), String> {
    let prod = G::exp(&(*a * t)).compose(&G::exp(&(*a * (1.0 - t))));
    near(
        "exp(ta) exp((1-t)a) = exp(a)",
        prod.to_matrix(),
        G::exp(a).to_matrix(),
        1e-12 * a.norm().max(1.0),
    )?;
    // Truncated series of exp(hat(0.1 a)).
    let m = G::hat(&(*a * 0.1));
    let mut term = G::identity().to_matrix();
    let mut sum = term;
    for k in 1..30 {
        term = term * m * (1.0 / k as f64);
        sum = sum + term;
    }
    near("exp = series", sum, G::exp(&(*a * 0.1)).to_matrix(), 1e-13)
}

/// The curated hard inputs (tiny angles, near π, on awkward axes) for group G: exp(log X) = X
/// to `tol_exp`, and below π log(exp ξ) = ξ to `tol_log` relative to max(1, ‖ξ‖); at and
/// near identity to `tol_tiny` (relative to ‖ξ‖ for SO(3), where ω itself is tiny).
fn curated<G: GroupSample>(lin: &Vector3<f64>, tol_exp: f64, tol_log: f64, tol_tiny: f64) {
    for th in curated_angles() {
        for axis in curated_axes() {
            let w = axis * th;
            let xi = G::tangent(&w, lin);
            let x = G::exp(&xi);
            let back = x.log();
            let e = (G::exp(&back).to_matrix() - x.to_matrix()).norm();
            assert!(
                e <= tol_exp * G::scale(&x),
                "{}: exp(log) at {xi:?}: {e:e}",
                G::NAME
            );
            if th < PI - 1e-13 {
                let e = (back - xi).norm();
                let tol = if th <= 1e-8 {
                    tol_tiny * G::tiny_scale(&xi)
                } else {
                    tol_log * xi.norm().max(1.0)
                };
                assert!(
                    e <= tol,
                    "{}: log(exp) at {xi:?}: {back:?} ({e:e})",
                    G::NAME
                );
            } else {
                assert!(
                    (G::angle(&back) - th).abs() < 1e-14,
                    "{}: angle at {xi:?}",
                    G::NAME
                );
            }
        }
    }
}

macro_rules! group_suite {
    ($suite:ident, $G:ty) => {
        mod $suite {
            use super::*;
            type G = $G;
            fn ok(r: Result<(), String>) -> Result<(), TestCaseError> {
                r.map_err(TestCaseError::fail)
            }
            proptest! {
                #![proptest_config(ProptestConfig::with_cases(512))]
                #[test]
                fn exp_is_member(a in tangent::<G>()) { ok(super::exp_is_member::<G>(&a))?; }
                #[test]
                fn exp_log_round_trip(a in tangent::<G>()) { ok(super::exp_log_round_trip::<G>(&a))?; }
                #[test]
                fn inverse_and_identity(a in tangent::<G>(), b in tangent::<G>()) {
                    ok(super::inverse_and_identity::<G>(&a, &b))?;
                }
                #[test]
                fn associativity(a in tangent::<G>(), b in tangent::<G>(), c in tangent::<G>()) {
                    ok(super::associativity::<G>(&a, &b, &c))?;
                }
                #[test]
                fn adjoint_identities(a in tangent::<G>(), b in tangent::<G>()) {
                    ok(super::adjoint_identities::<G>(&a, &b))?;
                }
                #[test]
                fn one_parameter_subgroup(a in tangent::<G>(), t in 0.0..1.0f64) {
                    ok(super::one_parameter_subgroup::<G>(&a, t))?;
                }
            }
        }
    };
}

group_suite!(so3_group, So3);
group_suite!(se3_group, Se3);

#[test]
fn curated_singular_inputs_every_group() {
    curated::<So3>(&Vector3::zeros(), 1e-14, 4e-15, 1e-15);
    curated::<Se3>(&Vector3::new(1.0, -2.0, 3.0), 1e-14, 4e-15, 1e-15);
}

// ---- Group-specific properties. ----

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn so3_hat_vee(w in vec3(5.0), x in vec3(5.0)) {
        prop_assert_eq!(so3::vee(&so3::hat(&w)), w);
        prop_assert!((so3::hat(&w) * x - w.cross(&x)).norm() < 1e-13);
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
    fn se3_matrix_functions_are_the_type(t in transform(), v in twist(), f in twist()) {
        // The 4×4 API and the (R, p) type are one implementation seen two ways.
        let x = Se3::from_matrix(&t);
        prop_assert_eq!(se3::inverse(&t), x.inverse().to_matrix());
        prop_assert_eq!(se3::adjoint(&t), x.adjoint());
        prop_assert_eq!(se3::adjoint_apply(&t, &v), x.act(&v));
        prop_assert_eq!(se3::log(&t), x.log());
        prop_assert!((x.coact(&f) - se3::adjoint(&t).transpose() * f).norm() < 1e-12 * (1.0 + f.norm() * 10.0));
        prop_assert!((x.compose_inverse(&x).to_matrix() - Matrix4::identity()).norm() < 1e-13);
    }

    #[test]
    fn bracket_is_commutator_and_jacobi(a in twist(), b in twist(), c in twist()) {
        let comm = se3::hat(&a) * se3::hat(&b) - se3::hat(&b) * se3::hat(&a);
        prop_assert!((se3::hat(&se3::bracket(&a, &b)) - comm).norm() < 1e-11);
        prop_assert!((se3::ad(&a) * b - se3::bracket(&a, &b)).norm() < 1e-12);
        // −[ad_a]ᵀ f, the velocity-product wrench of the dynamics.
        prop_assert!((se3::dual_bracket(&a, &c) + se3::ad(&a).transpose() * c).norm() < 1e-12);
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
        let t = Se3::exp(&(ax * 0.7));
        prop_assert!((t.transform_point(&q) - q - s2 * (h * 0.7)).norm() < 1e-12);
        // The unit-screw exponential of the chain algorithms is the same motion.
        let u = Se3::unit_screw_exp(&ax, 0.7);
        prop_assert!((u.to_matrix() - t.to_matrix()).norm() < 1e-12 * (1.0 + q.norm()));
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
fn exact_half_turns() {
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
