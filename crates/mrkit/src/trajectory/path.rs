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
    let d = se3::distance(x);
    if d >= crate::tol::GROUP_MEMBERSHIP {
        return Err(MrError::NotInGroup {
            arg: arg.to_string(),
            group: "SE(3)",
            distance: d,
        });
    }
    Ok(())
}

/// The constant-screw path `X(s) = X_start exp([log(X_start⁻¹ X_end)] s)` (eq. 9.4).
#[derive(Debug, Clone, PartialEq)]
pub struct ScrewPath {
    start: Matrix4<f64>,
    /// `log(X_start⁻¹ X_end)`: the body twist travelled for s from 0 to 1.
    xi: Vector6<f64>,
}

impl ScrewPath {
    pub fn new(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Result<Self> {
        check_se3("Xstart", start)?;
        check_se3("Xend", end)?;
        Ok(ScrewPath {
            start: *start,
            xi: se3::log(&(se3::inverse(start) * end)),
        })
    }
    /// The twist travelled (body frame of X_start).
    pub fn screw(&self) -> &Vector6<f64> {
        &self.xi
    }
    /// Pose and derivatives at (s, ṡ, s̈). With ξ = log(X_s⁻¹ X_e): `V_b = ξ ṡ`, `V̇_b = ξ s̈`,
    /// `V_s = Ad_X V_b` and `V̇_s = Ad_X V̇_b` (the term `Ad_X [ad_{V_b}] V_b` vanishes).
    pub fn eval(&self, s: f64, sd: f64, sdd: f64) -> PathPoint {
        let pose = self.start * se3::exp(&(self.xi * s));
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
    r0: Matrix3<f64>,
    p0: Vector3<f64>,
    dp: Vector3<f64>,
    /// `log(R_startᵀ R_end)`: body angular displacement.
    w: Vector3<f64>,
}

impl CartesianPath {
    pub fn new(start: &Matrix4<f64>, end: &Matrix4<f64>) -> Result<Self> {
        check_se3("Xstart", start)?;
        check_se3("Xend", end)?;
        let (r0, p0) = se3::to_rp(start);
        let (r1, p1) = se3::to_rp(end);
        Ok(CartesianPath {
            r0,
            p0,
            dp: p1 - p0,
            w: so3::log(&(r0.transpose() * r1)),
        })
    }
    /// Pose and derivatives at (s, ṡ, s̈):
    /// `ṗ = Δp ṡ`, `p̈ = Δp s̈`, `ω_b = w ṡ`, `ω̇_b = w s̈` (w = log(R_sᵀR_e)),
    /// body twist `(ω_b, Rᵀ ṗ)` with derivative `(ω̇_b, −[ω_b] Rᵀ ṗ + Rᵀ p̈)`,
    /// space twist `(R ω_b, ṗ − ω_s × p)` with derivative `(R ω̇_b, p̈ − ω̇_s × p − ω_s × ṗ)`.
    pub fn eval(&self, s: f64, sd: f64, sdd: f64) -> PathPoint {
        let r = self.r0 * so3::exp(&(self.w * s));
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
}
