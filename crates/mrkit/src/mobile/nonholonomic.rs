//! Nonholonomic bases in the canonical form (book section 13.3) and Lie brackets of vector fields.
//!
//! The unicycle, the differential drive and the car share the canonical simplified model
//! (eq. 13.18) `q̇ = G(q) u = g1(q) v + g2(q) ω` with `q = (φ, x, y)`, `g1 = (0, cos φ, sin φ)` the
//! forward field and `g2 = (1, 0, 0)` the spinning field. The models differ only in the set of
//! admissible `(v, ω)`: any for the unicycle and diff drive (each bounded by the wheel speeds), and
//! `|ω| ≤ |v| / r_min` for the car. Their inputs convert as
//!
//! - unicycle (wheel radius r, heading speed u_1, turning speed u_2): `v = r u_1`, `ω = u_2`;
//! - diff drive (radius r, half-track d, wheel speeds u_L, u_R): `v = r (u_L + u_R)/2`,
//!   `ω = r (u_R − u_L)/(2d)`;
//! - car (wheelbase ℓ, rear-axle speed v, steering angle ψ): `ω = v tan ψ / ℓ`.
//!
//! The Lie bracket of vector fields is (eq. 13.20) `[f, g](q) = (∂g/∂q) f(q) − (∂f/∂q) g(q)`;
//! `[g1, g2] = (0, sin φ, −cos φ)`, the sideways direction, which makes the canonical model
//! controllable (section 13.3.2).

/// The forward field `g1(q) = (0, cos φ, sin φ)`.
pub fn g1(q: &[f64; 3]) -> [f64; 3] {
    [0.0, q[0].cos(), q[0].sin()]
}

/// The spinning field `g2(q) = (1, 0, 0)`.
pub fn g2(_q: &[f64; 3]) -> [f64; 3] {
    [1.0, 0.0, 0.0]
}

/// `q̇ = G(q) u` of the canonical model for `u = (v, ω)`.
pub fn canonical_velocity(q: &[f64; 3], u: &[f64; 2]) -> [f64; 3] {
    let a = g1(q);
    [a[0] * u[0] + u[1], a[1] * u[0], a[2] * u[0]]
}

/// `(v, ω)` of a differential drive from its wheel speeds (u_L, u_R).
pub fn diff_drive_to_canonical(radius: f64, d: f64, u_l: f64, u_r: f64) -> [f64; 2] {
    [0.5 * radius * (u_l + u_r), 0.5 * radius * (u_r - u_l) / d]
}

/// `(v, ω)` of a car from its rear-axle speed and steering angle.
pub fn car_to_canonical(wheelbase: f64, v: f64, steer: f64) -> [f64; 2] {
    [v, v * steer.tan() / wheelbase]
}

/// Numerical Jacobian-vector product `(∂f/∂q) w` by central differences with step `h`.
fn directional<const N: usize>(
    f: &dyn Fn(&[f64; N]) -> [f64; N],
    q: &[f64; N],
    w: &[f64; N],
    h: f64,
) -> [f64; N] {
    let mut qp = *q;
    let mut qm = *q;
    for i in 0..N {
        qp[i] += h * w[i];
        qm[i] -= h * w[i];
    }
    let (fp, fm) = (f(&qp), f(&qm));
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = (fp[i] - fm[i]) / (2.0 * h);
    }
    out
}

/// The Lie bracket `[f, g](q) = (∂g/∂q) f − (∂f/∂q) g` by central differences along f(q) and g(q)
/// (one pair of evaluations each; error O(h²)).
pub fn lie_bracket<const N: usize>(
    f: &dyn Fn(&[f64; N]) -> [f64; N],
    g: &dyn Fn(&[f64; N]) -> [f64; N],
    q: &[f64; N],
    h: f64,
) -> [f64; N] {
    let a = directional(g, q, &f(q), h);
    let b = directional(f, q, &g(q), h);
    let mut out = [0.0; N];
    for i in 0..N {
        out[i] = a[i] - b[i];
    }
    out
}
