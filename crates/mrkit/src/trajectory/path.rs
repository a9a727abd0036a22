//! Paths (book section 9.1): straight lines in joint space, constant-screw motions in SE(3) and
//! decoupled Cartesian motions (straight-line position, constant-axis rotation). Each is evaluated
//! at a path parameter s with its time derivatives ṡ, s̈ from a time scaling, giving poses,
//! twists (body and space) and twist derivatives.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::{se3, so3};

/// A pose on a path with its first and second time derivatives as twists.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathPoint {
    pub pose: Matrix4<f64>,
    /// Body twist V_b: `[V_b] = X⁻¹ Ẋ`.
    pub twist_body: Vector6<f64>,
    /// Space twist V_s: `[V_s] = Ẋ X⁻¹ = Ad_X V_b`.
    pub twist_space: Vector6<f64>,
    /// d/dt V_b.
    pub accel_body: Vector6<f64>,
    /// d/dt V_s.
    pub accel_space: Vector6<f64>,
}

fn check_se3(arg: &str, x: &Matrix4<f64>) -> Result<()> {
    if x.iter().any(|v| !v.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    // Fast accept without the SVD of `se3::distance`: with det R > 0 and the polar
    // decomposition R = Q P, the distance to SO(3) is ‖P − I‖_F ≤ ‖P² − I‖_F = ‖RᵀR − I‖_F
    // (each singular value σ contributes |σ − 1| ≤ |σ − 1|(σ + 1)), so a small orthogonality
    // defect already proves membership; otherwise decide (and report) with the true distance.
    let tol = crate::tol::GROUP_MEMBERSHIP;
    let (r, _) = se3::to_rp(x);
    let last = x.row(3) - nalgebra::RowVector4::new(0.0, 0.0, 0.0, 1.0);
    let bound = so3::orthogonality_defect(&r).powi(2) + last.norm_squared();
    if bound < (tol * (1.0 - 1e-9)).powi(2) {
        return Ok(());
    }
    let d = se3::distance(x);
    if d >= tol {
        return Err(MrError::NotInGroup {
            arg: arg.to_string(),
            group: "SE(3)",
            distance: d,
        });
    }
    Ok(())
}

/// Below this rotation angle (rad) the samplers fall back to the general exponentials, whose
/// series branches handle θ → 0; above it the closed forms below lose nothing to rounding.
const SAMPLER_MIN_ANGLE: f64 = 1e-6;

/// Above this rotation angle (rad) pose pairs at s and 1 − s share one sine and cosine
/// (angle-difference formulas); their rounding error grows like 1/θ, negligible from here on.
const MIRROR_MIN_ANGLE: f64 = 0.1;

/// φ with sin φ, cos φ and `1 − cos φ` (free of cancellation for small φ: `sin²φ / (1 + cos φ)`
/// while cos φ ≥ 0, the difference itself beyond).
#[derive(Debug, Clone, Copy)]
struct Trig {
    phi: f64,
    sin: f64,
    cos: f64,
    omc: f64,
}

impl Trig {
    #[inline]
    fn from_sin_cos(phi: f64, sin: f64, cos: f64) -> Self {
        let omc = if cos >= 0.0 {
            sin * sin / (1.0 + cos)
        } else {
            1.0 - cos
        };
        Trig { phi, sin, cos, omc }
    }
    #[inline]
    fn new(phi: f64) -> Self {
        let (s, c) = phi.sin_cos();
        Self::from_sin_cos(phi, s, c)
    }
}

/// `R(s) = R₀ exp([ŵ] θ s)` for many s at the cost of one sine and cosine each: Rodrigues'
/// formula (eq. 3.51) premultiplied by R₀ once, `R(s) = R₀ + sin φ R₀[ŵ] + (1 − cos φ) R₀[ŵ]²`
/// with φ = θ s.
#[derive(Debug, Clone, PartialEq)]
struct RotationSampler {
    r0: Matrix3<f64>,
    /// The full displacement ŵθ (used below [`SAMPLER_MIN_ANGLE`]).
    w: Vector3<f64>,
    theta: f64,
    /// sin θ, cos θ (for the mirrored samples).
    sin_theta: f64,
    cos_theta: f64,
    /// R₀[ŵ] and R₀[ŵ]².
    r0k: Matrix3<f64>,
    r0k2: Matrix3<f64>,
}

impl RotationSampler {
    fn new(r0: &Matrix3<f64>, w: &Vector3<f64>) -> Self {
        let theta = so3::norm3(w);
        let k = if theta >= SAMPLER_MIN_ANGLE {
            so3::hat(&(w / theta))
        } else {
            Matrix3::zeros()
        };
        let (sin_theta, cos_theta) = theta.sin_cos();
        RotationSampler {
            r0: *r0,
            w: *w,
            theta,
            sin_theta,
            cos_theta,
            r0k: r0 * k,
            r0k2: r0 * k * k,
        }
    }

    #[inline]
    fn closed_form(&self) -> bool {
        self.theta >= SAMPLER_MIN_ANGLE
    }

    #[inline]
    fn mirrored(&self) -> bool {
        self.theta >= MIRROR_MIN_ANGLE
    }

    #[inline]
    fn trig(&self, s: f64) -> Trig {
        Trig::new(self.theta * s)
    }

    /// The angle θ − φ of the sample at 1 − s, from sin(θ − φ) = sin θ cos φ − cos θ sin φ and
    /// cos(θ − φ) = cos θ cos φ + sin θ sin φ.
    #[inline]
    fn mirror(&self, t: &Trig) -> Trig {
        Trig::from_sin_cos(
            self.theta - t.phi,
            self.sin_theta * t.cos - self.cos_theta * t.sin,
            self.cos_theta * t.cos + self.sin_theta * t.sin,
        )
    }

    #[inline]
    fn rotation(&self, t: &Trig) -> Matrix3<f64> {
        self.r0 + self.r0k * t.sin + self.r0k2 * t.omc
    }

    /// R(s) by the closed form when it applies, the general exponential otherwise.
    #[inline]
    fn eval(&self, s: f64) -> Matrix3<f64> {
        if self.closed_form() {
            self.rotation(&self.trig(s))
        } else {
            self.r0 * so3::exp(&(self.w * s))
        }
    }
}

/// The constant-screw path `X(s) = X_start exp([log(X_start⁻¹ X_end)] s)` (eq. 9.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewPath {
    start: Matrix4<f64>,
    /// `log(X_start⁻¹ X_end)`: the body twist travelled for s from 0 to 1.
    xi: Vector6<f64>,
    rot: RotationSampler,
    p0: Vector3<f64>,
    /// With ξ = (ŵθ, v) and u = v/θ: R₀u, R₀[ŵ]u, R₀[ŵ]²u (see [`ScrewPath::pose`]).
    tr: [Vector3<f64>; 3],
}

impl ScrewPath {
    pub fn new(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Result<Self> {
        check_se3("Xstart", start)?;
        check_se3("Xend", end)?;
        Ok(Self::with_screw(
            start,
            se3::log(&(se3::inverse(start) * end)),
        ))
    }
    /// The drop-in's `ScrewTrajectory` path: `start` and `end` used as given (the caller checks
    /// them with [`crate::compat::pose`]) and the twist from the reference's `MatrixLog6`
    /// ([`crate::compat::log::log6`]), so that poses typed with 3 decimals give the reference's
    /// samples.
    pub fn reference_compatible(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Self {
        Self::with_screw(
            start,
            crate::compat::log::log6(&(se3::inverse(start) * end)),
        )
    }
    fn with_screw(start: &Matrix4<f64>, xi: Vector6<f64>) -> Self {
        let (r0, p0) = se3::to_rp(start);
        let (w, v) = se3::split(&xi);
        let rot = RotationSampler::new(&r0, &w);
        let tr = if rot.closed_form() {
            let u = v / rot.theta;
            [r0 * u, rot.r0k * u, rot.r0k2 * u]
        } else {
            [Vector3::zeros(); 3]
        };
        ScrewPath {
            start: *start,
            xi,
            rot,
            p0,
            tr,
        }
    }
    /// The pose `X(s) = X_start exp([ξ] s)` alone. With ξ = (ŵθ, v), φ = θ s and u = v/θ,
    /// eq. 3.88 gives `exp([ξ] s) = [e^{[ŵ]φ}, G(φ) u]` with `G(φ) = I φ + (1 − cos φ)[ŵ] +
    /// (φ − sin φ)[ŵ]²` (eq. 3.87), so `X(s) = [R(s), p₀ + φ R₀u + (1 − cos φ) R₀[ŵ]u +
    /// (φ − sin φ) R₀[ŵ]²u]`: one sine and cosine and a few multiply-adds per sample (for
    /// rotations below 1e-6 rad, the general exponential).
    #[inline]
    pub fn pose(&self, s: f64) -> Matrix4<f64> {
        if !self.rot.closed_form() {
            return self.start * se3::exp(&(self.xi * s));
        }
        self.pose_at(&self.rot.trig(s))
    }
    #[inline]
    fn pose_at(&self, t: &Trig) -> Matrix4<f64> {
        let [a, b, c] = &self.tr;
        let p = self.p0 + a * t.phi + b * t.omc + c * (t.phi - t.sin);
        se3::from_rp(&self.rot.rotation(t), &p)
    }
    /// The poses at s and at 1 − s, sharing one sine and cosine when the rotation is large
    /// enough (0.1 rad) for the angle-difference formulas to lose nothing.
    #[inline]
    pub fn pose_pair(&self, s: f64) -> (Matrix4<f64>, Matrix4<f64>) {
        if !self.rot.mirrored() {
            return (self.pose(s), self.pose(1.0 - s));
        }
        let t = self.rot.trig(s);
        (self.pose_at(&t), self.pose_at(&self.rot.mirror(&t)))
    }
    /// The twist travelled (body frame of X_start).
    pub fn screw(&self) -> &Vector6<f64> {
        &self.xi
    }
    /// Pose and derivatives at (s, ṡ, s̈). With ξ = log(X_s⁻¹ X_e): `V_b = ξ ṡ`, `V̇_b = ξ s̈`,
    /// `V_s = Ad_X V_b` and `V̇_s = Ad_X V̇_b` (the term `Ad_X [ad_{V_b}] V_b` vanishes).
    pub fn eval(&self, s: f64, sd: f64, sdd: f64) -> PathPoint {
        let pose = self.pose(s);
        let ad = se3::adjoint(&pose);
        let vb = self.xi * sd;
        let ab = self.xi * sdd;
        PathPoint {
            pose,
            twist_body: vb,
            twist_space: ad * vb,
            accel_body: ab,
            accel_space: ad * ab,
        }
    }
}

/// The decoupled path `p(s) = p_start + s (p_end − p_start)`, `R(s) = R_start exp([log(R_startᵀ
/// R_end)] s)` (eqs. 9.5 and 9.6).
#[derive(Debug, Clone, PartialEq)]
pub struct CartesianPath {
    p0: Vector3<f64>,
    dp: Vector3<f64>,
    /// `log(R_startᵀ R_end)`: body angular displacement.
    w: Vector3<f64>,
    rot: RotationSampler,
}

impl CartesianPath {
    pub fn new(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Result<Self> {
        check_se3("Xstart", start)?;
        check_se3("Xend", end)?;
        Ok(Self::with_log(start, end, so3::log))
    }
    /// The drop-in's `CartesianTrajectory` path: `start` and `end` used as given (the caller
    /// checks them with [`crate::compat::pose`]) and the rotation from the reference's
    /// `MatrixLog3` ([`crate::compat::log::log3`]).
    pub fn reference_compatible(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Self {
        Self::with_log(start, end, crate::compat::log::log3)
    }
    fn with_log(
        start: &Matrix4<f64>,
        end: &Matrix4<f64>,
        log: fn(&Matrix3<f64>) -> Vector3<f64>,
    ) -> Self {
        let (r0, p0) = se3::to_rp(start);
        let (r1, p1) = se3::to_rp(end);
        let w = log(&(r0.transpose() * r1));
        CartesianPath {
            p0,
            dp: p1 - p0,
            w,
            rot: RotationSampler::new(&r0, &w),
        }
    }
    /// The pose alone: `(R₀ exp([w] s), p₀ + s Δp)`, the rotation by Rodrigues' formula
    /// premultiplied by R₀ (one sine and cosine per sample).
    #[inline]
    pub fn pose(&self, s: f64) -> Matrix4<f64> {
        se3::from_rp(&self.rot.eval(s), &(self.p0 + self.dp * s))
    }
    /// The poses at s and at 1 − s (one sine and cosine for both, as [`ScrewPath::pose_pair`]).
    #[inline]
    pub fn pose_pair(&self, s: f64) -> (Matrix4<f64>, Matrix4<f64>) {
        if !self.rot.mirrored() {
            return (self.pose(s), self.pose(1.0 - s));
        }
        let t = self.rot.trig(s);
        let m = self.rot.mirror(&t);
        (
            se3::from_rp(&self.rot.rotation(&t), &(self.p0 + self.dp * s)),
            se3::from_rp(&self.rot.rotation(&m), &(self.p0 + self.dp * (1.0 - s))),
        )
    }
    /// Pose and derivatives at (s, ṡ, s̈):
    /// `ṗ = Δp ṡ`, `p̈ = Δp s̈`, `ω_b = w ṡ`, `ω̇_b = w s̈` (w = log(R_sᵀR_e)),
    /// body twist `(ω_b, Rᵀ ṗ)` with derivative `(ω̇_b, −[ω_b] Rᵀ ṗ + Rᵀ p̈)`,
    /// space twist `(R ω_b, ṗ − ω_s × p)` with derivative `(R ω̇_b, p̈ − ω̇_s × p − ω_s × ṗ)`.
    pub fn eval(&self, s: f64, sd: f64, sdd: f64) -> PathPoint {
        let r = self.rot.eval(s);
        let p = self.p0 + self.dp * s;
        let pd = self.dp * sd;
        let pdd = self.dp * sdd;
        let wb = self.w * sd;
        let wbd = self.w * sdd;
        let rt = r.transpose();
        let vb = rt * pd;
        let ws = r * wb;
        let wsd = r * wbd;
        PathPoint {
            pose: se3::from_rp(&r, &p),
            twist_body: se3::join(&wb, &vb),
            twist_space: se3::join(&ws, &(pd - ws.cross(&p))),
            accel_body: se3::join(&wbd, &(-wb.cross(&vb) + rt * pdd)),
            accel_space: se3::join(&wsd, &(pdd - wsd.cross(&p) - ws.cross(&pd))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(w: [f64; 3], p: [f64; 3]) -> Matrix4<f64> {
        se3::from_rp(&so3::exp(&Vector3::from(w)), &Vector3::from(p))
    }

    fn check_fd(f: &dyn Fn(f64, f64, f64) -> PathPoint) {
        // s(t) = t² / 2 + 0.1 t: ṡ = t + 0.1, s̈ = 1
        let st = |t: f64| (0.5 * t * t + 0.1 * t, t + 0.1, 1.0);
        let h = 1e-5;
        for &t in &[0.2, 0.5, 0.9] {
            let (s, sd, sdd) = st(t);
            let pt = f(s, sd, sdd);
            let (a, b) = (st(t + h), st(t - h));
            let xp = f(a.0, a.1, a.2);
            let xm = f(b.0, b.1, b.2);
            let xdot = (xp.pose - xm.pose) / (2.0 * h);
            let inv = se3::inverse(&pt.pose);
            let vb = se3::vee(&(inv * xdot));
            let vs = se3::vee(&(xdot * inv));
            assert!((vb - pt.twist_body).norm() < 1e-8, "{vb} {}", pt.twist_body);
            assert!((vs - pt.twist_space).norm() < 1e-8);
            let ab = (xp.twist_body - xm.twist_body) / (2.0 * h);
            let as_ = (xp.twist_space - xm.twist_space) / (2.0 * h);
            assert!((ab - pt.accel_body).norm() < 1e-7);
            assert!((as_ - pt.accel_space).norm() < 1e-7);
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let a = pose([0.1, -0.3, 0.4], [1.0, 2.0, -0.5]);
        let b = pose([1.0, 0.5, -0.2], [-0.3, 0.7, 1.5]);
        let sp = ScrewPath::new(&a, &b).unwrap();
        check_fd(&|s, sd, sdd| sp.eval(s, sd, sdd));
        let cp = CartesianPath::new(&a, &b).unwrap();
        check_fd(&|s, sd, sdd| cp.eval(s, sd, sdd));
        assert!((sp.eval(1.0, 0.0, 0.0).pose - b).norm() < 1e-12);
        assert!((cp.eval(1.0, 0.0, 0.0).pose - b).norm() < 1e-12);
    }

    #[test]
    // 3.14159 is a deliberate near half turn just short of π, not a misspelt PI.
    #[allow(clippy::approx_constant)]
    fn sampled_poses_match_the_exponentials() {
        // Rotation angles across the closed-form threshold, up to a near half turn, and a
        // pure translation.
        let a = pose([0.1, -0.3, 0.4], [1.0, 2.0, -0.5]);
        for &ang in &[
            0.0, 1e-9, 5e-7, 2e-6, 1e-3, 0.09, 0.11, 0.7, 2.0, 3.1, 3.14159,
        ] {
            let w = Vector3::new(0.6, -0.8, 0.0) * ang;
            let b = a * pose([w.x, w.y, w.z], [0.3, -1.2, 0.8]);
            let sp = ScrewPath::new(&a, &b).unwrap();
            let cp = CartesianPath::new(&a, &b).unwrap();
            let (r0, p0) = se3::to_rp(&a);
            let (r1, p1) = se3::to_rp(&b);
            let wc = so3::log(&(r0.transpose() * r1));
            let screw = |s: f64| a * se3::exp(&(sp.screw() * s));
            let cart = |s: f64| se3::from_rp(&(r0 * so3::exp(&(wc * s))), &(p0 + (p1 - p0) * s));
            for k in 0..=10 {
                let s = k as f64 / 10.0;
                assert!((sp.pose(s) - screw(s)).norm() < 1e-14, "screw {ang} {s}");
                assert!((cp.pose(s) - cart(s)).norm() < 1e-14, "cartesian {ang} {s}");
                let (x, y) = sp.pose_pair(s);
                assert!((x - screw(s)).norm() + (y - screw(1.0 - s)).norm() < 1e-14);
                let (x, y) = cp.pose_pair(s);
                assert!((x - cart(s)).norm() + (y - cart(1.0 - s)).norm() < 1e-14);
            }
            assert!((sp.pose(1.0) - b).norm() < 1e-12);
            assert!((cp.pose(1.0) - b).norm() < 1e-12);
        }
    }
}
