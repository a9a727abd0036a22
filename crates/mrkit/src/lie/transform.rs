//! [`Se3`]: a rigid transform T = (R, p) ∈ SE(3) as a rotation–translation pair, the one type
//! of rigid-body motion used by kinematics, dynamics, control and planning (book section 3.3).
//!
//! It acts on twists by the adjoint ([`Se3::act`], `[Ad_T] V`, book eq. 3.83), on wrenches by
//! its transpose ([`Se3::coact`], `[Ad_T]ᵀ F`, eq. 3.95) and on spatial inertias by the
//! congruence ([`Se3::congruence`], `[Ad_T]ᵀ I [Ad_T]`, eq. 8.42), all through 3×3 blocks,
//! never forming the 6×6 adjoint (except [`Se3::adjoint`], when it is wanted). The chain
//! algorithms compose joint transforms from [`Se3::unit_screw_exp`], the product of
//! exponentials expanded for a unit screw axis (one sine, one cosine, no 3×3 product). The
//! operations of the chain recursions are always inlined (as the helpers they replace were).
//!
//! The 4×4-matrix functions of [`super::se3`] (`exp`, `log`, `inverse`, `adjoint`,
//! `adjoint_apply`, `screw_exp`) are this type's methods seen through
//! [`Se3::from_matrix`]/[`Se3::to_matrix`]: every formula is written once, here.

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use super::group::LieGroup;
use super::se3::{from_rp, join, split, to_rp};
use super::so3;
use crate::tol::{TAYLOR_ANGLE, TAYLOR_ANGLE_CUBIC};

/// A rigid transform `T = [[R, p], [0, 1]]` ∈ SE(3), kept as its rotation R and translation p.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3 {
    /// The rotation R ∈ SO(3).
    pub r: Matrix3<f64>,
    /// The translation p ∈ R³.
    pub p: Vector3<f64>,
}

impl Default for Se3 {
    fn default() -> Self {
        Se3::identity()
    }
}

/// `(1 − sin θ/θ)`, accurate for all θ ≥ 0 (series below [`TAYLOR_ANGLE_CUBIC`]).
#[inline]
fn one_minus_sinc(theta: f64) -> f64 {
    if theta < TAYLOR_ANGLE_CUBIC {
        let t2 = theta * theta;
        t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0))
    } else {
        1.0 - theta.sin() / theta
    }
}

impl Se3 {
    /// The identity transform (R = I, p = 0).
    #[inline]
    pub fn identity() -> Self {
        Se3 {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }

    /// The transform (R, p).
    #[inline]
    pub fn new(r: Matrix3<f64>, p: Vector3<f64>) -> Self {
        Se3 { r, p }
    }

    /// From a 4×4 homogeneous transform (not checked: see [`super::se3::check`]).
    #[inline(always)]
    pub fn from_matrix(t: &Matrix4<f64>) -> Self {
        let (r, p) = to_rp(t);
        Se3 { r, p }
    }

    /// The 4×4 matrix `[[R, p], [0, 1]]` (book eq. 3.62).
    #[inline(always)]
    pub fn to_matrix(&self) -> Matrix4<f64> {
        from_rp(&self.r, &self.p)
    }

    /// `exp([V])` for a twist V = (ω, v) (book eq. 3.88, `MatrixExp6`):
    /// `R = exp([ω])`, `p = (Iθ + (1 − cos θ)[ω̂] + (θ − sin θ)[ω̂]²) v/θ` with θ = ‖ω‖,
    /// ω̂ = ω/θ. For ω = 0 this is the pure translation by v; tiny ω is kept (series, no
    /// threshold).
    #[inline]
    pub fn exp(v: &Vector6<f64>) -> Self {
        let (w, lin) = split(v);
        let theta = so3::norm3(&w);
        let r = so3::exp(&w);
        let p = if theta < TAYLOR_ANGLE {
            // p = v + [ω]v/2 + [ω]²v/6 + O(θ³)
            let k = so3::hat(&w);
            let kv = k * lin;
            lin + kv * 0.5 + k * kv / 6.0
        } else {
            let k = so3::hat(&(w / theta));
            let kv = k * lin;
            let sh = (0.5 * theta).sin();
            // (1 − cos θ)/θ = 2 sin²(θ/2)/θ
            lin + kv * (2.0 * sh * sh / theta) + k * kv * one_minus_sinc(theta)
        };
        Se3 { r, p }
    }

    /// `log(T)`: the twist V = (ω̂θ, vθ) with θ ∈ [0, π] and exp([V]) = T (book section
    /// 3.3.3.2, `MatrixLog6`). With ω = ω̂θ from [`so3::log`], `vθ = (I − [ω]/2 + d [ω]²) p`,
    /// `d = (1 − (θ/2) cot(θ/2))/θ²` (series 1/12 + θ²/720 + θ⁴/30240 for small θ), which is
    /// `G⁻¹(θ) p θ` of book eq. 3.92 without the 1/θ singularity.
    #[inline]
    pub fn log(&self) -> Vector6<f64> {
        let w = so3::log(&self.r);
        let theta = so3::norm3(&w);
        let d = if theta < TAYLOR_ANGLE_CUBIC {
            let t2 = theta * theta;
            1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0
        } else {
            let half = 0.5 * theta;
            (1.0 - half * half.cos() / half.sin()) / (theta * theta)
        };
        let k = so3::hat(&w);
        let kp = k * self.p;
        let lin = self.p - kp * 0.5 + k * kp * d;
        join(&w, &lin)
    }

    /// `e^{[S]θ}` for a screw axis with ‖ω‖ = 1 (revolute or helical) or ω = 0 (prismatic): book
    /// eqs. 3.51 and 3.88 expanded for a unit ω so that no 3×3 product is formed,
    /// `R = cos θ I + sin θ [ω] + (1 − cos θ) ω ωᵀ` (since `[ω]² = ω ωᵀ − I`) and
    /// `p = θ v + (1 − cos θ)(ω × v) + (θ − sin θ)(ω (ω·v) − v)`; for ω = 0, `R = I`, `p = vθ`.
    /// One sine and one cosine, no division: the hot path of every chain algorithm (the chains'
    /// axes are unit by construction). For any other ‖ω‖ use [`Se3::screw_exp`].
    #[inline(always)]
    pub fn unit_screw_exp(s: &Vector6<f64>, theta: f64) -> Self {
        let (wx, wy, wz) = (s[0], s[1], s[2]);
        let v = Vector3::new(s[3], s[4], s[5]);
        if wx == 0.0 && wy == 0.0 && wz == 0.0 {
            return Se3 {
                r: Matrix3::identity(),
                p: v * theta,
            };
        }
        let (st, ct) = theta.sin_cos();
        let c1 = 1.0 - ct;
        let (xy, xz, yz) = (c1 * wx * wy, c1 * wx * wz, c1 * wy * wz);
        #[rustfmt::skip]
        let r = Matrix3::new(
            ct + c1 * wx * wx, xy - st * wz,      xz + st * wy,
            xy + st * wz,      ct + c1 * wy * wy, yz - st * wx,
            xz - st * wy,      yz + st * wx,      ct + c1 * wz * wz,
        );
        let w = Vector3::new(wx, wy, wz);
        let wv = w.cross(&v);
        let h = w.dot(&v);
        let p = v * theta + wv * c1 + (w * h - v) * (theta - st);
        Se3 { r, p }
    }

    /// `e^{[A]θ}` for any screw A = (ω, v): [`Se3::unit_screw_exp`] when ‖ω‖ = 1 to rounding
    /// (the joint axes `A_i = [Ad_{M_0i⁻¹}] S_i` of a chain) or ω = 0, otherwise the unit axis
    /// `A/‖ω‖` by the angle `θ‖ω‖` (equal to [`Se3::exp`] of Aθ). Always inlined: with two
    /// callers (the link transforms and CRBA's base-frame poses) LLVM would otherwise keep it
    /// out of line, a call per joint on the hot path of RNEA and ABA.
    #[inline(always)]
    pub fn screw_exp(a: &Vector6<f64>, theta: f64) -> Self {
        let s2 = a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
        if s2 == 0.0 || (s2 - 1.0).abs() <= 4.0 * f64::EPSILON {
            Se3::unit_screw_exp(a, theta)
        } else {
            let s = s2.sqrt();
            Se3::unit_screw_exp(&(a / s), theta * s)
        }
    }

    /// `T⁻¹ = (Rᵀ, −Rᵀ p)` (book eq. 3.64).
    #[inline]
    pub fn inverse(&self) -> Self {
        let rt = self.r.transpose();
        Se3 {
            r: rt,
            p: -(rt * self.p),
        }
    }

    /// `T₁ T₂ = (R₁R₂, R₁p₂ + p₁)`.
    #[inline(always)]
    pub fn compose(&self, other: &Se3) -> Self {
        Se3 {
            r: self.r * other.r,
            p: self.r * other.p + self.p,
        }
    }

    /// `T₁ T₂⁻¹ = (R₁R₂ᵀ, p₁ − R₁R₂ᵀ p₂)`, without forming T₂⁻¹.
    #[inline(always)]
    pub fn compose_inverse(&self, other: &Se3) -> Self {
        let r = self.r * other.r.transpose();
        Se3 {
            r,
            p: self.p - r * other.p,
        }
    }

    /// `T x = R x + p`, the image of a point.
    #[inline]
    pub fn transform_point(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.r * x + self.p
    }

    /// `[Ad_T] V = (R ω, p × R ω + R v)` (book eq. 3.83, definition 3.20): a twist in the
    /// moving frame expressed in the fixed one.
    #[inline(always)]
    pub fn act(&self, v: &Vector6<f64>) -> Vector6<f64> {
        let (w, lin) = split(v);
        let w = self.r * w;
        let lin = self.p.cross(&w) + self.r * lin;
        join(&w, &lin)
    }

    /// `[Ad_T]ᵀ F = (Rᵀ (m − p × f), Rᵀ f)`: a wrench expressed in the frame T maps into, moved
    /// back to the frame it came from (book eq. 3.95, the coadjoint action of T⁻¹).
    #[inline(always)]
    pub fn coact(&self, f: &Vector6<f64>) -> Vector6<f64> {
        let (m, fl) = split(f);
        let m = m - self.p.cross(&fl);
        join(&(self.r.tr_mul(&m)), &(self.r.tr_mul(&fl)))
    }

    /// The 6×6 adjoint `[Ad_T] = [[R, 0], [[p]R, R]]` (book definition 3.20).
    #[inline]
    pub fn adjoint(&self) -> Matrix6<f64> {
        let mut a = Matrix6::zeros();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r);
        a.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r);
        a.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(so3::hat(&self.p) * self.r));
        a
    }

    /// `[Ad_T]ᵀ I [Ad_T]`: an inertia expressed in the frame T maps into, seen from the frame
    /// it came from (book eq. 8.42).
    ///
    /// With `I = [[A, B], [Bᵀ, C]]` (blocks in (ω, v) order) and `[Ad_T] = [[R, 0], [P R, R]]`,
    /// `P = [p]`, the product is done blockwise on 3×3 blocks (about half the flops of two
    /// dense 6×6 products):
    /// `[[Rᵀ (A + BP + (BP)ᵀ − P C P) R, Rᵀ (B − P C) R], [·ᵀ, Rᵀ C R]]`.
    ///
    /// A rigid-body inertia (and a sum of them, as CRBA's composite inertias) has `C = m I` and
    /// `B = [h]` skew-symmetric (h = m c): detected exactly ([`is_rigid`]), the product then
    /// needs `A' = A + p hᵀ + h pᵀ − 2 (h·p) I − m (p pᵀ − |p|² I)`, `B' = [Rᵀ (h − m p)]`,
    /// `C' = m I` (`[h][p] = p hᵀ − (h·p) I`, `[p]² = p pᵀ − |p|² I`, `Rᵀ [x] R = [Rᵀ x]`), a
    /// third of the work of the general case.
    #[inline]
    pub fn congruence(&self, i: &Matrix6<f64>) -> Matrix6<f64> {
        if is_rigid(i) {
            return self.congruence_rigid(i);
        }
        let mut out = Matrix6::zeros();
        self.congruence_add_general(i, &mut out);
        out
    }

    /// [`Se3::congruence`] of an inertia with the rigid-body structure `C = m I`, `B = [h]`
    /// (the caller has checked [`is_rigid`]).
    #[inline]
    pub fn congruence_rigid(&self, i: &Matrix6<f64>) -> Matrix6<f64> {
        let a: Matrix3<f64> = i.fixed_view::<3, 3>(0, 0).into_owned();
        let b: Matrix3<f64> = i.fixed_view::<3, 3>(0, 3).into_owned();
        let m = i[(3, 3)];
        let h = so3::vee(&b);
        let p = &self.p;
        let hp = h.dot(p);
        let ph = p * h.transpose();
        let a2 = a + ph + ph.transpose() - p * p.transpose() * m
            + Matrix3::identity() * (m * p.norm_squared() - 2.0 * hp);
        let r = &self.r;
        let ta = r.tr_mul(&(a2 * r));
        let tb = so3::hat(&r.tr_mul(&(h - p * m)));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&ta);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&tb);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&tb.transpose());
        out[(3, 3)] = m;
        out[(4, 4)] = m;
        out[(5, 5)] = m;
        out
    }

    /// `out += [Ad_T]ᵀ I [Ad_T]` for a general symmetric inertia (the blockwise formula of
    /// [`Se3::congruence`]). The products with `P = [p]` are column cross products
    /// ([`mul_hat`], 18 multiplications instead of 27): `BP = B[p]`, `E = C[p]` gives
    /// `PC = −Eᵀ` and `PCP = −Eᵀ[p]` (C symmetric), so `A' = A + BP + (BP)ᵀ + Eᵀ[p]` and
    /// `B' = B + Eᵀ`; the result is accumulated in place (no 6×6 temporary).
    #[inline]
    pub fn congruence_add_general(&self, i: &Matrix6<f64>, out: &mut Matrix6<f64>) {
        let a: Matrix3<f64> = i.fixed_view::<3, 3>(0, 0).into_owned();
        let b: Matrix3<f64> = i.fixed_view::<3, 3>(0, 3).into_owned();
        let c: Matrix3<f64> = i.fixed_view::<3, 3>(3, 3).into_owned();
        let p = &self.p;
        let bp = mul_hat(&b, p);
        let et = mul_hat(&c, p).transpose();
        let a2 = a + bp + bp.transpose() + mul_hat(&et, p);
        let b2 = b + et;
        let r = &self.r;
        let ta = r.tr_mul(&(a2 * r));
        let tb = r.tr_mul(&(b2 * r));
        let tc = r.tr_mul(&(c * r));
        for col in 0..3 {
            for row in 0..3 {
                out[(row, col)] += ta[(row, col)];
                out[(row, col + 3)] += tb[(row, col)];
                out[(row + 3, col)] += tb[(col, row)];
                out[(row + 3, col + 3)] += tc[(row, col)];
            }
        }
    }
}

/// `M [p]` by columns: `[p]`'s columns are `(0, p_z, −p_y)`, `(−p_z, 0, p_x)`, `(p_y, −p_x, 0)`.
#[inline(always)]
fn mul_hat(m: &Matrix3<f64>, p: &Vector3<f64>) -> Matrix3<f64> {
    let (c0, c1, c2) = (m.column(0), m.column(1), m.column(2));
    Matrix3::from_columns(&[
        c1 * p.z - c2 * p.y,
        c2 * p.x - c0 * p.z,
        c0 * p.y - c1 * p.x,
    ])
}

/// Whether a 6×6 inertia has the exact rigid-body structure `[[A, [h]], [[h]ᵀ, m I]]` (a rigid
/// body or a sum of rigid bodies, as CRBA's composites): `C = m I` and `B` skew-symmetric.
#[inline]
pub fn is_rigid(i: &Matrix6<f64>) -> bool {
    let m = i[(3, 3)];
    i[(4, 4)] == m
        && i[(5, 5)] == m
        && i[(3, 4)] == 0.0
        && i[(3, 5)] == 0.0
        && i[(4, 5)] == 0.0
        && i[(4, 3)] == 0.0
        && i[(5, 3)] == 0.0
        && i[(5, 4)] == 0.0
        && i[(0, 3)] == 0.0
        && i[(1, 4)] == 0.0
        && i[(2, 5)] == 0.0
        && i[(0, 4)] == -i[(1, 3)]
        && i[(0, 5)] == -i[(2, 3)]
        && i[(1, 5)] == -i[(2, 4)]
}

impl LieGroup for Se3 {
    type Tangent = Vector6<f64>;
    type Matrix = Matrix4<f64>;
    type Adjoint = Matrix6<f64>;
    const NAME: &'static str = "SE(3)";

    fn identity() -> Self {
        Se3::identity()
    }
    fn exp(xi: &Vector6<f64>) -> Self {
        Se3::exp(xi)
    }
    fn log(&self) -> Vector6<f64> {
        Se3::log(self)
    }
    fn inverse(&self) -> Self {
        Se3::inverse(self)
    }
    fn compose(&self, other: &Self) -> Self {
        Se3::compose(self, other)
    }
    fn act(&self, xi: &Vector6<f64>) -> Vector6<f64> {
        Se3::act(self, xi)
    }
    fn adjoint(&self) -> Matrix6<f64> {
        Se3::adjoint(self)
    }
    fn to_matrix(&self) -> Matrix4<f64> {
        Se3::to_matrix(self)
    }
    fn from_matrix(m: &Matrix4<f64>) -> Self {
        Se3::from_matrix(m)
    }
    fn hat(xi: &Vector6<f64>) -> Matrix4<f64> {
        super::se3::hat(xi)
    }
    fn orthogonality_defect(&self) -> f64 {
        super::se3::orthogonality_defect(&self.to_matrix())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(seed: f64) -> Se3 {
        let w = Vector3::new(0.3 + seed, -0.7, 0.4 * seed - 0.2);
        Se3 {
            r: so3::exp(&w),
            p: Vector3::new(0.25 - seed, 0.6, -0.35 * seed),
        }
    }

    /// The blockwise congruences against the dense product `[Ad]ᵀ I [Ad]`, for a rigid-body
    /// inertia (fast path), a general symmetric positive-definite one (the articulated inertias
    /// of ABA) and the ABA split `[Ad]ᵀ (I − U Uᵀ/D) [Ad] = [Ad]ᵀ I [Ad] − U'U'ᵀ/D`.
    #[test]
    fn congruence_matches_dense_product() {
        for k in 0..5 {
            let x = pose(k as f64 * 0.37);
            let ad = x.adjoint();
            let h = Vector3::new(0.2, -0.1 + 0.05 * k as f64, 0.3);
            let m = 2.5;
            let mut g = Matrix6::zeros();
            let ic = Matrix3::new(0.4, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.5);
            g.fixed_view_mut::<3, 3>(0, 0)
                .copy_from(&(ic - so3::hat(&h) * so3::hat(&h) / m));
            g.fixed_view_mut::<3, 3>(0, 3).copy_from(&so3::hat(&h));
            g.fixed_view_mut::<3, 3>(3, 0)
                .copy_from(&so3::hat(&h).transpose());
            g.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(Matrix3::identity() * m));
            assert!(is_rigid(&g));
            let dense = ad.transpose() * g * ad;
            assert!((x.congruence(&g) - dense).amax() < 1e-13);
            assert!((x.congruence_rigid(&g) - dense).amax() < 1e-13);

            let l = Matrix6::from_fn(|i, j| ((i * 7 + j * 3 + k) % 11) as f64 * 0.1 - 0.4);
            let ig = l * l.transpose() + Matrix6::identity();
            assert!(!is_rigid(&ig));
            let dense = ad.transpose() * ig * ad;
            assert!((x.congruence(&ig) - dense).amax() < 1e-12);
            let mut acc = Matrix6::identity();
            x.congruence_add_general(&ig, &mut acc);
            assert!((acc - dense - Matrix6::identity()).amax() < 1e-12);

            let a = Vector6::new(0.0, 0.6, 0.8, 0.1, -0.2, 0.05);
            let u = g * a;
            let d = a.dot(&u);
            let ia = g - u * u.transpose() / d;
            let xu = x.coact(&u);
            let split = x.congruence_rigid(&g) - xu * xu.transpose() / d;
            assert!((split - ad.transpose() * ia * ad).amax() < 1e-12);
            // coact is the transpose of act, compose_inverse the product with the inverse.
            assert!((x.coact(&u) - ad.transpose() * u).amax() < 1e-13);
            assert!((x.act(&a) - ad * a).amax() < 1e-13);
            let y = pose(0.5 - k as f64 * 0.2);
            let c = x.compose_inverse(&y).to_matrix() - x.compose(&y.inverse()).to_matrix();
            assert!(c.amax() < 1e-14);
        }
    }

    /// The unit-screw expansion and its rescaled form against the general exponential, for
    /// revolute, helical, prismatic and non-unit axes.
    #[test]
    fn screw_exp_matches_general_exp() {
        let axes = [
            Vector6::new(0.0, 0.6, 0.8, 0.1, -0.2, 0.05),
            Vector6::new(1.0, 0.0, 0.0, 0.3, 0.0, 0.0),
            Vector6::new(0.0, 0.0, 0.0, 0.0, 0.6, 0.8),
            Vector6::new(0.0, 1.2, 1.6, 0.2, -0.4, 0.1),
            Vector6::new(1e-3, 0.0, 0.0, 0.0, 1.0, 0.0),
        ];
        for a in axes {
            let wn = a.fixed_rows::<3>(0).norm();
            // A short axis rescales to a long linear part ‖v‖/‖ω‖, by which the rounding of
            // `1 − cos θ` in the expansion is multiplied.
            let ratio: f64 = if wn > 0.0 {
                a.fixed_rows::<3>(3).norm() / wn
            } else {
                1.0
            };
            let tol = 2e-14 * ratio.max(1.0);
            for th in [-2.5, -1e-9, 0.0, 0.3, 3.0] {
                let want = Se3::exp(&(a * th)).to_matrix();
                let got = Se3::screw_exp(&a, th).to_matrix();
                let e = (got - want).amax();
                assert!(e < tol, "{a:?} {th}: {e:e}");
                if wn == 0.0 || wn == 1.0 {
                    let unit = Se3::unit_screw_exp(&a, th).to_matrix();
                    assert!((unit - want).amax() < 1e-14, "{a:?} {th}");
                }
            }
        }
    }
}
