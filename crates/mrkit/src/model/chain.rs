//! `OpenChain`: the constant description of a serial robot (book chapters 4 and 8).
//!
//! A chain of n one-dof joints is described, as in the book's product-of-exponentials formula
//! (eq. 4.14), by the home configuration `M` of the end-effector frame and the screw axes
//! `S_1..S_n` expressed in {s} at the home configuration. The body-frame axes
//! `B_i = [Ad_{M⁻¹}] S_i` (eq. 4.16) are stored beside them. For dynamics, the link frames
//! `M_{i-1,i}` (frame {i} at the centre of mass of link i, relative to {i-1} at home; the last one
//! is `M_{n,n+1}`, the end-effector frame relative to {n}) and the spatial inertias `G_i`
//! (expressed in {i}) may be given, as in the reference's `Mlist` and `Glist` (section 8.3).
//!
//! The struct is immutable after construction; algorithms keep their scratch space in workspace
//! objects of their own so that hot calls do not allocate.

use nalgebra::{Matrix4, Matrix6, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::se3;

/// Tolerance on the unit norm of a joint's rotation axis or prismatic direction. Axes typed in
/// from a drawing carry rounding of a few ulps; a user who scales an axis by mistake is far off.
pub const UNIT_AXIS_TOL: f64 = 1e-6;

/// Tolerance on `ω·v = 0` for a revolute screw axis (zero pitch): `v = −ω × q` is orthogonal to
/// ω. Screws with pitch are accepted only through [`OpenChain::from_space`] with
/// `allow_pitch = true`.
pub const ZERO_PITCH_TOL: f64 = 1e-6;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointType {
    Revolute,
    Prismatic,
}

/// One joint: its type, name and (optional) limits. Missing limits are ±∞.
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    pub name: String,
    pub kind: JointType,
    /// Position limits [lower, upper] (rad or m).
    pub lower: f64,
    pub upper: f64,
    /// Maximum joint speed |θ̇| (rad/s or m/s); +∞ if not given.
    pub velocity_limit: f64,
    /// Maximum joint torque or force |τ| (N·m or N); +∞ if not given.
    pub effort_limit: f64,
}

impl Joint {
    pub fn new(name: impl Into<String>, kind: JointType) -> Self {
        Joint {
            name: name.into(),
            kind,
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity_limit: f64::INFINITY,
            effort_limit: f64::INFINITY,
        }
    }
    pub fn has_position_limits(&self) -> bool {
        self.lower.is_finite() || self.upper.is_finite()
    }
}

/// The mass properties a chain needs for dynamics (book section 8.3): link frames and spatial
/// inertias, plus quantities derived from them once at construction.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkInertias {
    /// `M_{i-1,i}` for i = 1..n+1 (n + 1 entries; the last is the end-effector frame in {n}).
    pub m_list: Vec<Matrix4<f64>>,
    /// `G_i`, the 6×6 spatial inertia of link i in its frame {i} (n entries).
    pub g_list: Vec<Matrix6<f64>>,
    /// `M_{0,i}`: frame {i} in {s} at the home configuration (n + 1 entries).
    pub home_frames: Vec<Matrix4<f64>>,
    /// `A_i = [Ad_{M_{0,i}⁻¹}] S_i`: joint i's screw axis in link frame {i} (n entries).
    pub a_list: Vec<Vector6<f64>>,
    /// The links whose `G_i` no rigid body has (index, reason; see
    /// [`crate::spatial::inertia::check_computable`]). Dynamics computes with them as given.
    pub impossible: Vec<(usize, String)>,
}

/// A serial robot: home configuration, screw axes (space and body), joints and optional inertias.
#[derive(Debug, Clone, PartialEq)]
pub struct OpenChain {
    m: Matrix4<f64>,
    screws_space: Vec<Vector6<f64>>,
    screws_body: Vec<Vector6<f64>>,
    joints: Vec<Joint>,
    inertias: Option<LinkInertias>,
    /// Home poses of the joint frames (see [`OpenChain::joint_home_frames`]).
    joint_frames: Vec<Matrix4<f64>>,
    /// Names of the n + 1 links: the base, then link i moved by joint i.
    link_names: Vec<String>,
}

/// The home pose of the frame of joint i: aligned with {s}, with its origin at the point of the
/// joint axis nearest the origin of {s} (`q = ω × v` for a revolute or helical axis with
/// ‖ω‖ = 1, since `v = −ω × q` gives `ω × v = q − (ω·q) ω`), or at the origin for a prismatic
/// joint.
fn joint_frame(s: &Vector6<f64>) -> Matrix4<f64> {
    let (w, v) = se3::split(s);
    let q = if w.norm_squared() > 0.0 {
        w.cross(&v)
    } else {
        Vector3::zeros()
    };
    se3::from_rp(&nalgebra::Matrix3::identity(), &q)
}

fn check_finite_mat4(arg: &str, m: &Matrix4<f64>) -> Result<()> {
    if m.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MrError::non_finite(arg))
    }
}

fn check_transform(arg: &str, m: &Matrix4<f64>) -> Result<()> {
    check_finite_mat4(arg, m)?;
    let d = se3::distance(m);
    if d < crate::tol::GROUP_MEMBERSHIP {
        Ok(())
    } else {
        Err(MrError::NotInGroup {
            arg: arg.to_string(),
            group: "SE(3)",
            distance: d,
        })
    }
}

/// Classify a screw axis as revolute (‖ω‖ = 1, zero pitch unless allowed) or prismatic
/// (ω = 0, ‖v‖ = 1).
fn joint_type_of(arg: &str, s: &Vector6<f64>, allow_pitch: bool) -> Result<JointType> {
    if s.iter().any(|x| !x.is_finite()) {
        return Err(MrError::non_finite(arg));
    }
    let (w, v) = se3::split(s);
    let wn = w.norm();
    if wn == 0.0 {
        if (v.norm() - 1.0).abs() > UNIT_AXIS_TOL {
            return Err(MrError::invalid(
                arg,
                format!(
                    "a prismatic screw axis (omega = 0) needs a unit direction v, got |v| = {}",
                    v.norm()
                ),
            ));
        }
        return Ok(JointType::Prismatic);
    }
    if (wn - 1.0).abs() > UNIT_AXIS_TOL {
        return Err(MrError::invalid(
            arg,
            format!("a revolute screw axis needs a unit rotation axis omega, got |omega| = {wn}"),
        ));
    }
    if !allow_pitch && w.dot(&v).abs() > ZERO_PITCH_TOL * (1.0 + v.norm()) {
        return Err(MrError::invalid(
            arg,
            format!(
                "a revolute joint's screw axis has zero pitch (omega . v = 0), got omega . v = {} \
                 (a helical joint needs allow_pitch)",
                w.dot(&v)
            ),
        ));
    }
    Ok(JointType::Revolute)
}

impl OpenChain {
    /// From the home configuration `M` and the space-frame screw axes `S_i` (the reference's
    /// `M`, `Slist`). Joint types follow from the axes: ‖ω‖ = 1 is revolute, ω = 0 with ‖v‖ = 1
    /// is prismatic; anything else is rejected. `allow_pitch` admits helical joints (ω·v ≠ 0).
    pub fn from_space(
        m: Matrix4<f64>,
        screws: Vec<Vector6<f64>>,
        allow_pitch: bool,
    ) -> Result<Self> {
        check_transform("M", &m)?;
        let mut joints = Vec::with_capacity(screws.len());
        let mut screws = screws;
        for (i, s) in screws.iter_mut().enumerate() {
            let kind = joint_type_of(&format!("Slist column {i}"), s, allow_pitch)?;
            joints.push(Joint::new(format!("joint{}", i + 1), kind));
            // Within the unit-norm tolerance, rescale to exactly unit ‖ω‖ (or ‖v‖ for a
            // prismatic axis): the same screw, and the chain's exponentials stay exact rotations.
            let (w, v) = se3::split(s);
            let nrm = if kind == JointType::Prismatic {
                v.norm()
            } else {
                w.norm()
            };
            *s /= nrm;
        }
        let mut m = m;
        // Re-orthonormalise M's rotation (accepted within GROUP_MEMBERSHIP of SE(3)).
        if se3::distance(&m) > 0.0 {
            m = se3::project(&m);
        }
        let ad_minv = se3::adjoint(&se3::inverse(&m));
        let screws_body = screws.iter().map(|s| ad_minv * s).collect();
        let joint_frames = screws.iter().map(joint_frame).collect();
        let n = screws.len();
        let mut link_names = vec!["base".to_string()];
        link_names.extend((1..=n).map(|i| format!("link{i}")));
        Ok(OpenChain {
            m,
            screws_space: screws,
            screws_body,
            joints,
            inertias: None,
            joint_frames,
            link_names,
        })
    }

    /// From `M` and the body-frame screw axes `B_i` (eq. 4.16; the reference's `Blist`).
    pub fn from_body(
        m: Matrix4<f64>,
        screws: Vec<Vector6<f64>>,
        allow_pitch: bool,
    ) -> Result<Self> {
        check_transform("M", &m)?;
        for (i, b) in screws.iter().enumerate() {
            joint_type_of(&format!("Blist column {i}"), b, allow_pitch)?;
        }
        let ad_m = se3::adjoint(&m);
        let space = screws.iter().map(|b| ad_m * b).collect();
        Self::from_space(m, space, allow_pitch)
    }

    /// From joint axes and points, the way the exercises describe robots: for a revolute joint
    /// the unit axis ω̂ and any point q on it give `S = (ω̂, −ω̂ × q)`; for a prismatic joint the
    /// unit direction v̂ gives `S = (0, v̂)` (book section 4.1.1). `joints` holds
    /// (type, axis, point); the point is ignored for prismatic joints.
    pub fn from_axes(
        m: Matrix4<f64>,
        joints: &[(JointType, Vector3<f64>, Vector3<f64>)],
    ) -> Result<Self> {
        let mut screws = Vec::with_capacity(joints.len());
        for (i, (kind, axis, q)) in joints.iter().enumerate() {
            let arg = format!("joint {i} axis");
            if axis.iter().chain(q.iter()).any(|x| !x.is_finite()) {
                return Err(MrError::non_finite(&arg));
            }
            if (axis.norm() - 1.0).abs() > UNIT_AXIS_TOL {
                return Err(MrError::invalid(
                    &arg,
                    format!("expected a unit vector, got norm {}", axis.norm()),
                ));
            }
            screws.push(match kind {
                JointType::Revolute => se3::join(axis, &(-axis.cross(q))),
                JointType::Prismatic => se3::join(&Vector3::zeros(), axis),
            });
        }
        Self::from_space(m, screws, false)
    }

    /// Attach mass properties: `m_list` = `M_{i-1,i}` for i = 1..n+1 and `g_list` = `G_i` for
    /// i = 1..n (the reference's `Mlist`, `Glist`). Each `G_i` must be a valid spatial inertia
    /// (symmetric; validity of the mass properties is checked by the spatial-inertia module).
    pub fn with_inertias(
        mut self,
        m_list: Vec<Matrix4<f64>>,
        g_list: Vec<Matrix6<f64>>,
    ) -> Result<Self> {
        self.inertias = Some(crate::dynamics::build_link_inertias(
            m_list,
            g_list,
            &self.screws_space,
            |i, mi| check_transform(&format!("Mlist[{i}]"), mi),
        )?);
        Ok(self)
    }

    /// Set position limits (lower[i] ≤ upper[i], either may be infinite).
    pub fn with_position_limits(mut self, lower: &[f64], upper: &[f64]) -> Result<Self> {
        let n = self.dof();
        if lower.len() != n || upper.len() != n {
            return Err(MrError::shape(
                "limits",
                format!("{n} lower and {n} upper limits"),
                format!("{} and {}", lower.len(), upper.len()),
            ));
        }
        for i in 0..n {
            if lower[i].is_nan() || upper[i].is_nan() {
                return Err(MrError::non_finite("limits"));
            }
            if lower[i] > upper[i] {
                return Err(MrError::invalid(
                    "limits",
                    format!(
                        "joint {i}: lower limit {} > upper limit {}",
                        lower[i], upper[i]
                    ),
                ));
            }
            self.joints[i].lower = lower[i];
            self.joints[i].upper = upper[i];
        }
        Ok(self)
    }

    /// Replace the joints' descriptions (names and limits); types must match the screw axes.
    pub fn with_joints(mut self, joints: Vec<Joint>) -> Result<Self> {
        if joints.len() != self.dof() {
            return Err(MrError::shape(
                "joints",
                format!("{} joints", self.dof()),
                format!("{}", joints.len()),
            ));
        }
        for (i, (new, old)) in joints.iter().zip(&self.joints).enumerate() {
            if new.kind != old.kind {
                return Err(MrError::invalid(
                    "joints",
                    format!(
                        "joint {i} is {:?} by its screw axis, not {:?}",
                        old.kind, new.kind
                    ),
                ));
            }
            if new.lower.is_nan() || new.upper.is_nan() || new.lower > new.upper {
                return Err(MrError::invalid(
                    "joints",
                    format!("joint {i}: invalid limits [{}, {}]", new.lower, new.upper),
                ));
            }
        }
        self.joints = joints;
        Ok(self)
    }

    /// Name the n + 1 links (base first).
    pub fn with_link_names(mut self, names: Vec<String>) -> Result<Self> {
        if names.len() != self.dof() + 1 {
            return Err(MrError::shape(
                "link_names",
                format!("{} names (the base and one link per joint)", self.dof() + 1),
                format!("{}", names.len()),
            ));
        }
        self.link_names = names;
        Ok(self)
    }

    /// Names of the n + 1 links, base first.
    #[inline]
    pub fn link_names(&self) -> &[String] {
        &self.link_names
    }

    /// Home poses of the n joint frames: frame i is aligned with {s} and has its origin on
    /// joint axis i, at the point nearest the origin of {s} (at the origin for a prismatic
    /// joint). It is the frame `link_frames` reports for link i of a chain without mass
    /// properties.
    #[inline]
    pub fn joint_home_frames(&self) -> &[Matrix4<f64>] {
        &self.joint_frames
    }

    /// Home poses `M_{0,i}` of the n link frames used by forward kinematics of intermediate
    /// links: the centre-of-mass frames of `Mlist` when the chain has mass properties, the
    /// joint frames ([`OpenChain::joint_home_frames`]) otherwise.
    #[inline]
    pub fn link_home_frames(&self) -> &[Matrix4<f64>] {
        match &self.inertias {
            Some(li) => &li.home_frames[..self.dof()],
            None => &self.joint_frames,
        }
    }

    /// Number of joints n.
    #[inline]
    pub fn dof(&self) -> usize {
        self.screws_space.len()
    }
    /// Home configuration M of the end-effector frame in {s}.
    #[inline]
    pub fn home(&self) -> &Matrix4<f64> {
        &self.m
    }
    /// Space-frame screw axes S_i at home.
    #[inline]
    pub fn screws_space(&self) -> &[Vector6<f64>] {
        &self.screws_space
    }
    /// Body-frame screw axes B_i = [Ad_{M⁻¹}] S_i.
    #[inline]
    pub fn screws_body(&self) -> &[Vector6<f64>] {
        &self.screws_body
    }
    #[inline]
    pub fn joints(&self) -> &[Joint] {
        &self.joints
    }
    /// The mass properties, if the chain has them.
    #[inline]
    pub fn inertias(&self) -> Option<&LinkInertias> {
        self.inertias.as_ref()
    }
    /// The mass properties, or an error naming what is missing (for dynamics calls).
    pub fn require_inertias(&self) -> Result<&LinkInertias> {
        self.inertias.as_ref().ok_or_else(|| {
            MrError::invalid(
                "chain",
                "this robot has no mass properties (link frames Mlist and spatial inertias \
                 Glist); dynamics needs them",
            )
        })
    }

    /// Name the joint of a [`MrError::SingularMassMatrix`] (the algorithms know its index only).
    pub fn name_joint(&self, e: MrError) -> MrError {
        match e {
            MrError::SingularMassMatrix { joint, msg } => {
                let name = self
                    .joints
                    .get(joint)
                    .map(|j| j.name.as_str())
                    .unwrap_or("?");
                MrError::SingularMassMatrix {
                    joint,
                    msg: msg.replacen(
                        &format!("beyond joint {joint} "),
                        &format!("beyond joint '{name}' (index {joint}) "),
                        1,
                    ),
                }
            }
            other => other,
        }
    }

    /// Check a joint vector has length n and finite entries.
    pub fn check_joint_vector(&self, arg: &str, theta: &[f64]) -> Result<()> {
        if theta.len() != self.dof() {
            return Err(MrError::shape(
                arg,
                format!("({},) joint values", self.dof()),
                format!("({},)", theta.len()),
            ));
        }
        if theta.iter().any(|x| !x.is_finite()) {
            return Err(MrError::non_finite(arg));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_axes_are_adjoint_of_space_axes() {
        let m = se3::from_rp(&nalgebra::Matrix3::identity(), &Vector3::new(1.0, 0.0, 0.0));
        let c = OpenChain::from_axes(
            m,
            &[
                (JointType::Revolute, Vector3::z(), Vector3::zeros()),
                (JointType::Prismatic, Vector3::x(), Vector3::zeros()),
            ],
        )
        .unwrap();
        assert_eq!(
            c.screws_body()[0],
            Vector6::new(0.0, 0.0, 1.0, 0.0, 1.0, 0.0)
        );
        assert_eq!(c.joints()[1].kind, JointType::Prismatic);
    }

    #[test]
    fn non_unit_axis_is_rejected() {
        let r = OpenChain::from_space(
            Matrix4::identity(),
            vec![Vector6::new(0.0, 0.0, 2.0, 0.0, 0.0, 0.0)],
            false,
        );
        assert!(matches!(r, Err(MrError::Invalid { .. })));
    }
}
