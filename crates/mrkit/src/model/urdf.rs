//! URDF import and export in the book's description of a serial chain.
//!
//! # Import ([`parse_urdf`])
//!
//! The XML is read by [`urdf_xml`] (one linear pass, tolerant of what urdfdom tolerates); this
//! module turns the link/joint tree into the product-of-exponentials description of one serial
//! chain of it (book sections 4.1 and 8.3):
//!
//! * the chain runs from `base_link` (default: the root of the tree) to `tip_link` (default: the
//!   deepest leaf below the base, counted in movable joints; an error when two leaves tie);
//! * `{s}` is the base link's frame; the end-effector frame is the tip link's frame, so `M` is
//!   the tip link's frame at the zero configuration (eq. 4.14);
//! * each movable joint (revolute, continuous, prismatic) gives one screw axis
//!   `S_i = (ω, −ω × q)` or `(0, v)` in `{s}` at home, from the joint's frame (its `origin`
//!   composed along the tree) and its `axis` (normalised, expressed in the joint frame);
//! * body i is the child link of movable joint i together with every link rigidly attached to it
//!   through fixed joints only, on the chain or branching off it (a gripper, a mounting block,
//!   a tool flange below the tip). Its masses, centres of mass and rotational inertias are
//!   combined (parallel-axis theorem), as Pinocchio does when it merges fixed joints;
//! * frame `{i}` (the book's link frame for dynamics) has its origin at body i's combined centre
//!   of mass and its axes aligned with the URDF frame of the child link of joint i (not with the
//!   principal axes, which are not unique for symmetric bodies); `G_i = diag(I_i, m_i·1)` is
//!   expressed in `{i}`, in the book's (ω, v) order (eq. 8.32). A massless body puts `{i}` at the
//!   link frame, keeping any rotational inertia it has (`G_i = diag(I_i, 0)`);
//! * `Mlist` holds `M_{i-1,i}` for i = 1..n and `M_{n,n+1}` = the tip frame in `{n}`; `{0}` is
//!   the base frame.
//!
//! Links that are neither on the chain nor rigidly attached to a moving body of it (the rest of a
//! tree behind a movable joint that is off the chain, e.g. fingers, or the arm beyond the chosen
//! tip) are left out, and so is everything attached to the base body (it does not move).
//! Meshes, visuals and collisions are not read.
//!
//! Errors (all [`MrError::Invalid`] naming the element): malformed XML, duplicate link or joint
//! names, a joint naming a missing link, a link with two parents or a loop, no or several roots,
//! a floating, planar or spherical joint on the chain, NaN or infinite numbers, a zero joint
//! axis, a tip link that is not below the base link, an ambiguous default tip, mimic joints
//! forming a cycle.
//!
//! Mimic joints: each chain joint follows the chain's coordinates through
//! [`UrdfChain::coupling`] (θ_joint = multiplier · q_coordinate + offset; see `resolve_mimic`).
//! [`UrdfChain::to_chain`] refuses a chain with mimic joints, whose joints are not independent
//! coordinates; Python's `mrkit.MimicChain` applies the map around the chain of all joints.
//!
//! Limits: `lower`/`upper` of revolute and prismatic joints; continuous joints have none. Since
//! URDF 1.0 fills omitted attributes with 0, a velocity or effort limit of 0 and a position range
//! `lower = upper = 0` are read as "not given" (±∞).
//!
//! # Export ([`write_urdf`])
//!
//! The writer inverts this: URDF link i's frame has the orientation of `{i}` and its origin on
//! joint i's axis (the point of the axis nearest to the centre of mass; at `{i}` itself for a
//! prismatic joint), with the inertial origin at the centre of mass. A `base_link`, and a fixed
//! joint to a massless `tip` link at `M_{n,n+1}`, close the chain. Importing the result gives the
//! same `M`, `Slist` and dynamics (to rounding).

use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

use nalgebra::{Matrix3, Matrix4, Matrix6, Vector3, Vector6};

use crate::error::{MrError, Result};
use crate::lie::{se3, so3};
use crate::model::chain::{Joint, JointType, OpenChain};
use crate::model::urdf_xml;

/// The kind of a movable URDF joint on the chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfJointKind {
    Revolute,
    Continuous,
    Prismatic,
}

impl UrdfJointKind {
    pub fn as_str(&self) -> &'static str {
        match self {
            UrdfJointKind::Revolute => "revolute",
            UrdfJointKind::Continuous => "continuous",
            UrdfJointKind::Prismatic => "prismatic",
        }
    }
    pub fn joint_type(&self) -> JointType {
        match self {
            UrdfJointKind::Prismatic => JointType::Prismatic,
            _ => JointType::Revolute,
        }
    }
}

/// One serial chain of a URDF, in the book's description.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfChain {
    /// The robot's `name` attribute.
    pub robot_name: String,
    pub base_link: String,
    pub tip_link: String,
    /// Home configuration of the tip link's frame in the base link's frame.
    pub m: Matrix4<f64>,
    /// Space-frame screw axes at home (n).
    pub slist: Vec<Vector6<f64>>,
    /// `M_{i-1,i}`, i = 1..n+1.
    pub mlist: Vec<Matrix4<f64>>,
    /// `G_i` in `{i}` (n).
    pub glist: Vec<Matrix6<f64>>,
    /// Joint names, types (revolute/prismatic) and limits (n).
    pub joints: Vec<Joint>,
    /// The URDF kind of each joint (continuous is revolute without position limits).
    pub kinds: Vec<UrdfJointKind>,
    /// The child link of each movable joint (the link whose frame orients `{i}`), n entries.
    pub link_names: Vec<String>,
    /// Every link merged into each moving body (child link first), n entries.
    pub body_links: Vec<Vec<String>>,
    /// The chain's coordinates: its independent joints and the leaders of its mimic joints
    /// (the same as `joints` when no mimic joint is on the chain).
    pub coordinates: Vec<Joint>,
    pub coordinate_kinds: Vec<UrdfJointKind>,
    /// How each of the n joints follows the coordinates (n entries).
    pub coupling: Vec<Coupling>,
}

/// Chain joint i moves as `multiplier · q[coordinate] + offset` (a URDF `<mimic>`; 1 and 0
/// for an independent joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coupling {
    pub coordinate: usize,
    pub multiplier: f64,
    pub offset: f64,
}

impl UrdfChain {
    /// Whether some joint of the chain is a mimic joint (its coordinates differ from its joints).
    pub fn is_coupled(&self) -> bool {
        (0..self.joints.len()).any(|i| self.follows(i))
    }

    /// Whether chain joint i is not its own coordinate.
    fn follows(&self, i: usize) -> bool {
        let c = self.coupling[i];
        self.coordinates[c.coordinate].name != self.joints[i].name
            || c.multiplier != 1.0
            || c.offset != 0.0
    }

    /// The chain as an [`OpenChain`] with inertias, joint names and limits (an error for a
    /// chain with mimic joints, whose joints are not its coordinates).
    pub fn to_chain(&self) -> Result<OpenChain> {
        if let Some(i) = (0..self.joints.len()).find(|&i| self.follows(i)) {
            return Err(err(
                format!("joint '{}'", self.joints[i].name),
                "a mimic joint is on the chain: its joints are not independent coordinates \
                 (load it with mrkit.MimicChain.from_urdf)",
            ));
        }
        let mut names = vec![self.base_link.clone()];
        names.extend(self.link_names.iter().cloned());
        OpenChain::from_space(self.m, self.slist.clone(), false)?
            .with_inertias(self.mlist.clone(), self.glist.clone())?
            .with_joints(self.joints.clone())?
            .with_link_names(names)
    }
}

fn err(element: impl AsRef<str>, msg: impl Into<String>) -> MrError {
    MrError::invalid(element.as_ref(), msg)
}

fn finite3(element: &str, what: &str, v: &[f64; 3]) -> Result<Vector3<f64>> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(Vector3::new(v[0], v[1], v[2]))
    } else {
        Err(err(
            element,
            format!("{what} holds NaN or infinite values: {v:?}"),
        ))
    }
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`, the URDF convention for `rpy`.
pub fn rpy_to_rotation(rpy: &Vector3<f64>) -> Matrix3<f64> {
    so3::exp(&(Vector3::z() * rpy[2]))
        * so3::exp(&(Vector3::y() * rpy[1]))
        * so3::exp(&(Vector3::x() * rpy[0]))
}

/// Roll, pitch, yaw of a rotation (inverse of [`rpy_to_rotation`]; at pitch = ±π/2 the roll is
/// set to 0).
pub fn rotation_to_rpy(r: &Matrix3<f64>) -> Vector3<f64> {
    let cp = (r[(0, 0)].powi(2) + r[(1, 0)].powi(2)).sqrt();
    let pitch = (-r[(2, 0)]).atan2(cp);
    if cp < 1e-12 {
        // Gimbal lock: only yaw − roll (or yaw + roll) is determined.
        let yaw = (-r[(0, 1)]).atan2(r[(1, 1)]);
        Vector3::new(0.0, pitch, yaw)
    } else {
        Vector3::new(
            r[(2, 1)].atan2(r[(2, 2)]),
            pitch,
            r[(1, 0)].atan2(r[(0, 0)]),
        )
    }
}

fn pose(element: &str, p: &urdf_xml::Pose) -> Result<Matrix4<f64>> {
    let xyz = finite3(element, "origin xyz", &p.xyz)?;
    let rpy = finite3(element, "origin rpy", &p.rpy)?;
    Ok(se3::from_rp(&rpy_to_rotation(&rpy), &xyz))
}

/// The mass properties of one URDF link, in the link's frame: mass, centre of mass, rotational
/// inertia about the centre of mass with axes of the link frame.
struct MassProps {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

fn link_mass(link: &urdf_xml::Link) -> Result<MassProps> {
    let el = format!("link '{}' inertial", link.name);
    let i = &link.inertial;
    let t = pose(&el, &i.origin)?;
    let m = i.mass;
    let v = i.inertia;
    if !m.is_finite() || v.iter().any(|x| !x.is_finite()) {
        return Err(err(&el, "mass or inertia holds NaN or infinite values"));
    }
    if m < 0.0 {
        return Err(err(&el, format!("negative mass {m}")));
    }
    let ic = Matrix3::new(v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5]);
    let (r, p) = se3::to_rp(&t);
    Ok(MassProps {
        mass: m,
        com: p,
        inertia: r * ic * r.transpose(),
    })
}

/// A movable joint's description (name, type, limits) from its URDF element.
fn joint_description(el: &str, joint: &urdf_xml::JointEl, kind: UrdfJointKind) -> Result<Joint> {
    let lim = &joint.limit;
    for (name, v) in [
        ("lower", lim.lower),
        ("upper", lim.upper),
        ("effort", lim.effort),
        ("velocity", lim.velocity),
    ] {
        if v.is_nan() {
            return Err(err(el, format!("limit {name} is NaN")));
        }
    }
    let unset = |v: f64| if v == 0.0 { f64::INFINITY } else { v.abs() };
    let mut jt = Joint::new(joint.name.clone(), kind.joint_type());
    if kind != UrdfJointKind::Continuous && !(lim.lower == 0.0 && lim.upper == 0.0) {
        if lim.lower > lim.upper {
            return Err(err(
                el,
                format!("limit lower {} > upper {}", lim.lower, lim.upper),
            ));
        }
        jt.lower = lim.lower;
        jt.upper = lim.upper;
    }
    jt.velocity_limit = unset(lim.velocity);
    jt.effort_limit = unset(lim.effort);
    Ok(jt)
}

/// The one-dof kind of a joint element (`None` for fixed), or an error for a multi-dof joint.
fn movable_kind(el: &str, joint: &urdf_xml::JointEl) -> Result<Option<UrdfJointKind>> {
    Ok(match joint.kind {
        urdf_xml::JointKind::Fixed => None,
        urdf_xml::JointKind::Revolute => Some(UrdfJointKind::Revolute),
        urdf_xml::JointKind::Continuous => Some(UrdfJointKind::Continuous),
        urdf_xml::JointKind::Prismatic => Some(UrdfJointKind::Prismatic),
        other => {
            let t = match other {
                urdf_xml::JointKind::Floating => "floating",
                urdf_xml::JointKind::Planar => "planar",
                _ => "spherical",
            };
            return Err(err(
                el,
                format!(
                    "a {t} joint is not a one-dof joint; a serial chain takes revolute, \
                     continuous, prismatic and fixed joints (choose a base_link below it)"
                ),
            ));
        }
    })
}

/// Spatial inertia at the centre of mass, (ω, v) order: diag(I, m·1) (eq. 8.32).
fn spatial_inertia(m: f64, i: &Matrix3<f64>) -> Matrix6<f64> {
    let mut g = Matrix6::zeros();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(i);
    g.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * m));
    g
}

/// Parse a URDF and extract the serial chain from `base_link` to `tip_link` (see the module
/// documentation for the conventions and the defaults).
pub fn parse_urdf(xml: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<UrdfChain> {
    let robot = urdf_xml::read(xml)?;

    // Index links and joints; reject duplicates.
    let mut link_idx: HashMap<&str, usize> = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_idx.insert(l.name.as_str(), i).is_some() {
            return Err(err(format!("link '{}'", l.name), "duplicate link name"));
        }
    }
    if robot.links.is_empty() {
        return Err(err("urdf", "the robot has no <link> elements"));
    }
    let mut joint_names = HashSet::new();
    // parent_joint[link] = index of the joint whose child it is.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        let el = format!("joint '{}'", joint.name);
        if !joint_names.insert(joint.name.as_str()) {
            return Err(err(&el, "duplicate joint name"));
        }
        let p = *link_idx.get(joint.parent.as_str()).ok_or_else(|| {
            err(
                &el,
                format!("parent link '{}' does not exist", joint.parent),
            )
        })?;
        let c = *link_idx
            .get(joint.child.as_str())
            .ok_or_else(|| err(&el, format!("child link '{}' does not exist", joint.child)))?;
        if let Some(other) = parent_joint[c] {
            return Err(err(
                &el,
                format!(
                    "link '{}' already has the parent joint '{}' (a URDF must be a tree; \
                     closed loops are not supported)",
                    joint.child, robot.joints[other].name
                ),
            ));
        }
        if p == c {
            return Err(err(&el, "a joint cannot connect a link to itself (loop)"));
        }
        parent_joint[c] = Some(j);
        children[p].push(j);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&i| parent_joint[i].is_none())
        .collect();
    // Loops: every link has at most one parent, so a link not reached from a root lies on (or
    // below) a cycle. One pass down from the roots, then one walk up the cycle to name a joint.
    let mut reached = vec![false; robot.links.len()];
    let mut stack = roots.clone();
    while let Some(l) = stack.pop() {
        reached[l] = true;
        stack.extend(
            children[l]
                .iter()
                .map(|&j| link_idx[robot.joints[j].child.as_str()]),
        );
    }
    if let Some(start) = reached.iter().position(|r| !r) {
        let mut seen = vec![false; robot.links.len()];
        let mut cur = start;
        let mut j = 0;
        while !seen[cur] {
            seen[cur] = true;
            j = parent_joint[cur].expect("a link off the tree has a parent");
            cur = link_idx[robot.joints[j].parent.as_str()];
        }
        return Err(err(
            format!("joint '{}'", robot.joints[j].name),
            "the joints form a closed loop (a URDF must be a tree)",
        ));
    }
    if roots.len() > 1 {
        let names: Vec<&str> = roots
            .iter()
            .map(|&i| robot.links[i].name.as_str())
            .collect();
        return Err(err(
            "urdf",
            format!("several root links (a URDF has one): {}", names.join(", ")),
        ));
    }

    let base = match base_link {
        Some(b) => *link_idx
            .get(b)
            .ok_or_else(|| err("base_link", format!("no link named '{b}'")))?,
        None => roots[0],
    };
    let is_movable = |j: usize| robot.joints[j].kind != urdf_xml::JointKind::Fixed;
    let child_of = |j: usize| link_idx[robot.joints[j].child.as_str()];

    let tip = match tip_link {
        Some(t) => *link_idx
            .get(t)
            .ok_or_else(|| err("tip_link", format!("no link named '{t}'")))?,
        None => {
            // Deepest leaf below the base, in movable joints.
            let mut best: Vec<usize> = Vec::new();
            let mut best_depth = 0usize;
            let mut stack = vec![(base, 0usize)];
            while let Some((l, d)) = stack.pop() {
                if children[l].is_empty() {
                    if best.is_empty() || d > best_depth {
                        best = vec![l];
                        best_depth = d;
                    } else if d == best_depth {
                        best.push(l);
                    }
                }
                for &j in &children[l] {
                    stack.push((child_of(j), d + usize::from(is_movable(j))));
                }
            }
            if best.len() > 1 {
                let mut names: Vec<&str> =
                    best.iter().map(|&i| robot.links[i].name.as_str()).collect();
                names.sort_unstable();
                return Err(err(
                    "tip_link",
                    format!(
                        "ambiguous: the leaves {} are equally deep below '{}'; pass tip_link",
                        names.join(", "),
                        robot.links[base].name
                    ),
                ));
            }
            best[0]
        }
    };

    // Path from base to tip (joint indices).
    let mut path = Vec::new();
    let mut cur = tip;
    while cur != base {
        match parent_joint[cur] {
            Some(j) => {
                path.push(j);
                cur = link_idx[robot.joints[j].parent.as_str()];
            }
            None => {
                return Err(err(
                    "tip_link",
                    format!(
                        "link '{}' is not below base_link '{}'",
                        robot.links[tip].name, robot.links[base].name
                    ),
                ));
            }
        }
    }
    path.reverse();

    // Home frames of the links on the path, and the movable joints.
    let mut t_link = Matrix4::identity();
    let mut m_home = Matrix4::identity();
    let mut slist = Vec::new();
    let mut joints = Vec::new();
    let mut kinds = Vec::new();
    let mut link_names = Vec::new();
    let mut body_frames: Vec<Matrix4<f64>> = Vec::new(); // URDF frame of each body's child link
    let mut body_of_link: HashMap<usize, usize> = HashMap::new(); // on-path link -> body (0 = base)
    body_of_link.insert(base, 0);
    let mut link_frames: HashMap<usize, Matrix4<f64>> = HashMap::new();
    link_frames.insert(base, Matrix4::identity());
    let mut path_joints = Vec::new(); // the joint element of each movable joint on the chain
    for &j in &path {
        let joint = &robot.joints[j];
        let el = format!("joint '{}'", joint.name);
        t_link *= pose(&el, &joint.origin)?;
        let c = child_of(j);
        link_frames.insert(c, t_link);
        let kind = movable_kind(&el, joint)?;
        if let Some(kind) = kind {
            let a = finite3(&el, "axis xyz", &joint.axis)?;
            if a.norm() < 1e-9 {
                return Err(err(&el, "axis xyz is the zero vector"));
            }
            let a = a / a.norm();
            let (r, p) = se3::to_rp(&t_link);
            let w = r * a;
            let s = match kind {
                UrdfJointKind::Prismatic => se3::join(&Vector3::zeros(), &w),
                _ => se3::join(&w, &p.cross(&w)),
            };
            slist.push(s);
            let jt = joint_description(&el, joint, kind)?;
            path_joints.push(j);
            joints.push(jt);
            kinds.push(kind);
            link_names.push(robot.links[c].name.clone());
            body_frames.push(t_link);
            body_of_link.insert(c, slist.len());
        } else {
            let parent = link_idx[joint.parent.as_str()];
            let b = body_of_link[&parent];
            body_of_link.insert(c, b);
        }
    }
    m_home.copy_from(&t_link);
    let n = slist.len();
    let (coordinates, coordinate_kinds, coupling) =
        resolve_mimic(&robot, &path_joints, &joints, &kinds)?;

    // Rigidly attached off-path links (fixed joints only) join the body of their parent; the
    // tip's fixed descendants join the tip's body. Off-path links behind movable joints are
    // left out.
    let on_path: HashSet<usize> = body_of_link.keys().copied().collect();
    let mut members: Vec<Vec<(usize, Matrix4<f64>)>> = vec![Vec::new(); n + 1];
    let mut stack: Vec<usize> = Vec::new();
    for &l in &on_path {
        members[body_of_link[&l]].push((l, link_frames[&l]));
        stack.push(l);
    }
    // Keep each body's child link first, then a deterministic order.
    while let Some(l) = stack.pop() {
        for &j in &children[l] {
            let c = child_of(j);
            if on_path.contains(&c) || is_movable(j) {
                continue;
            }
            let el = format!("joint '{}'", robot.joints[j].name);
            let t = link_frames[&l] * pose(&el, &robot.joints[j].origin)?;
            let b = body_of_link[&l];
            body_of_link.insert(c, b);
            link_frames.insert(c, t);
            members[b].push((c, t));
            stack.push(c);
        }
    }

    // Combine the mass properties of each moving body in base coordinates at home.
    let mut home_frames = Vec::with_capacity(n);
    let mut glist = Vec::with_capacity(n);
    let mut body_links = Vec::with_capacity(n);
    for b in 1..=n {
        let frame = body_frames[b - 1];
        let (rb, pb) = se3::to_rp(&frame);
        let mut mlist_sorted = members[b].clone();
        mlist_sorted.sort_by_key(|(l, _)| (robot.links[*l].name != link_names[b - 1], *l));
        let mut mass = 0.0;
        let mut first = Vector3::zeros();
        let mut parts = Vec::new();
        for (l, t) in &mlist_sorted {
            let mp = link_mass(&robot.links[*l])?;
            let (r, p) = se3::to_rp(t);
            let c = r * mp.com + p;
            let i = r * mp.inertia * r.transpose();
            mass += mp.mass;
            first += mp.mass * c;
            parts.push((mp.mass, c, i));
        }
        let (com, inertia) = if mass > 0.0 {
            let com = first / mass;
            let mut i_s = Matrix3::zeros();
            for (m, c, i) in &parts {
                let d = c - com;
                i_s += i + *m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
            }
            (com, i_s)
        } else {
            // A massless body keeps its rotational inertia (URDF allows it; Pinocchio keeps
            // it): with no mass, moving it to another point changes nothing.
            (pb, parts.iter().map(|(_, _, i)| i).sum())
        };
        // Rotate into the child link's axes; symmetrise against rounding.
        let ib = rb.transpose() * inertia * rb;
        let ib = (ib + ib.transpose()) * 0.5;
        home_frames.push(se3::from_rp(&rb, &com));
        glist.push(spatial_inertia(mass, &ib));
        body_links.push(
            mlist_sorted
                .iter()
                .map(|(l, _)| robot.links[*l].name.clone())
                .collect(),
        );
    }
    let mut mlist = Vec::with_capacity(n + 1);
    let mut prev = Matrix4::identity();
    for f in &home_frames {
        mlist.push(se3::inverse(&prev) * f);
        prev = *f;
    }
    mlist.push(se3::inverse(&prev) * m_home);

    Ok(UrdfChain {
        robot_name: robot.name.clone(),
        base_link: robot.links[base].name.clone(),
        tip_link: robot.links[tip].name.clone(),
        m: m_home,
        slist,
        mlist,
        glist,
        joints,
        kinds,
        link_names,
        body_links,
        coordinates,
        coordinate_kinds,
        coupling,
    })
}

/// The chain's coordinates and how each chain joint follows them (book: a coupled chain,
/// θ_all = G θ + b). A joint with `<mimic joint="l" multiplier="a" offset="b"/>` moves as
/// `a · θ_l + b`; a mimic of a mimic is composed. The coordinates are the independent joints
/// driving the chain, in the order they first drive a chain joint: the chain's own independent
/// joints and the leaders of its mimic joints (on the chain or not: a gripper finger usually
/// mimics the other finger's joint). A `<mimic>` naming a joint that does not exist is ignored
/// (the joint is independent, as urdfdom and Pinocchio without mimic support read it).
#[allow(clippy::type_complexity)]
fn resolve_mimic(
    robot: &urdf_xml::Robot,
    path_joints: &[usize],
    joints: &[Joint],
    kinds: &[UrdfJointKind],
) -> Result<(Vec<Joint>, Vec<UrdfJointKind>, Vec<Coupling>)> {
    let joint_idx: HashMap<&str, usize> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| (j.name.as_str(), i))
        .collect();
    let mut coord_of: HashMap<usize, usize> = HashMap::new();
    let mut coordinates = Vec::new();
    let mut coordinate_kinds = Vec::new();
    let mut coupling = Vec::with_capacity(path_joints.len());
    for (k, &j) in path_joints.iter().enumerate() {
        let el = format!("joint '{}'", robot.joints[j].name);
        let (mut cur, mut multiplier, mut offset) = (j, 1.0, 0.0);
        let mut steps = 0;
        while let Some(m) = &robot.joints[cur].mimic {
            let Some(&leader) = joint_idx.get(m.joint.as_str()) else {
                break;
            };
            if !m.multiplier.is_finite() || !m.offset.is_finite() {
                return Err(err(
                    format!("joint '{}'", robot.joints[cur].name),
                    "mimic multiplier or offset holds NaN or infinite values",
                ));
            }
            offset += multiplier * m.offset;
            multiplier *= m.multiplier;
            cur = leader;
            steps += 1;
            if steps > robot.joints.len() {
                return Err(err(&el, "the mimic joints form a cycle"));
            }
        }
        let c = match coord_of.get(&cur) {
            Some(&c) => c,
            None => {
                let lel = format!("joint '{}'", robot.joints[cur].name);
                let (jt, kind) = if cur == j {
                    (joints[k].clone(), kinds[k])
                } else if let Some(pos) = path_joints.iter().position(|&p| p == cur) {
                    (joints[pos].clone(), kinds[pos])
                } else {
                    let kind = movable_kind(&lel, &robot.joints[cur])?.ok_or_else(|| {
                        err(
                            &el,
                            format!("mimics the fixed joint '{}'", robot.joints[cur].name),
                        )
                    })?;
                    (joint_description(&lel, &robot.joints[cur], kind)?, kind)
                };
                coordinates.push(jt);
                coordinate_kinds.push(kind);
                coord_of.insert(cur, coordinates.len() - 1);
                coordinates.len() - 1
            }
        };
        coupling.push(Coupling {
            coordinate: c,
            multiplier,
            offset,
        });
    }
    Ok((coordinates, coordinate_kinds, coupling))
}

/// Escape a name for an XML attribute.
fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
        .replace('\'', "&apos;")
}

/// Shortest text that parses back to the same f64.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_string()
    } else {
        format!("{x:?}")
    }
}

fn origin_xml(t: &Matrix4<f64>) -> String {
    let (r, p) = se3::to_rp(t);
    let rpy = rotation_to_rpy(&r);
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(p[0]),
        num(p[1]),
        num(p[2]),
        num(rpy[0]),
        num(rpy[1]),
        num(rpy[2])
    )
}

/// Split a spatial inertia expressed in some frame into (mass, centre of mass in that frame,
/// rotational inertia about the centre of mass). `G = [[I_c + m[c]ᵀ[c], m[c]], [m[c]ᵀ, m·1]]`
/// in (ω, v) order (eq. 8.42 with a pure translation).
fn split_inertia(arg: &str, g: &Matrix6<f64>) -> Result<(f64, Vector3<f64>, Matrix3<f64>)> {
    let lower = g.fixed_view::<3, 3>(3, 3).into_owned();
    let m = lower.trace() / 3.0;
    let scale = 1e-9 * (1.0 + g.norm());
    if (lower - Matrix3::identity() * m).norm() > scale {
        return Err(err(
            arg,
            "the lower-right block of a spatial inertia must be m times the identity",
        ));
    }
    if m < 0.0 {
        return Err(err(arg, format!("negative mass {m}")));
    }
    let upper_right = g.fixed_view::<3, 3>(0, 3).into_owned();
    let (c, i_c) = if m > 0.0 {
        let c = so3::vee(&(upper_right / m));
        let cx = so3::hat(&c);
        if (upper_right - m * cx).norm() > scale {
            return Err(err(
                arg,
                "the off-diagonal block of a spatial inertia must be m[c] (skew-symmetric)",
            ));
        }
        let i_o = g.fixed_view::<3, 3>(0, 0).into_owned();
        (c, i_o - m * cx.transpose() * cx)
    } else {
        if upper_right.norm() > scale {
            return Err(err(
                arg,
                "a massless body has no off-diagonal spatial inertia",
            ));
        }
        (Vector3::zeros(), g.fixed_view::<3, 3>(0, 0).into_owned())
    };
    Ok((m, c, (i_c + i_c.transpose()) * 0.5))
}

/// Names and URDF kinds for [`write_urdf`]. Empty vectors mean defaults (`joint1`..,
/// `link1`..; revolute joints without position limits are written as continuous).
#[derive(Debug, Clone, Default)]
pub struct UrdfNames {
    pub robot_name: String,
    pub link_names: Vec<String>,
    pub base_link: String,
    pub tip_link: String,
}

/// Write a URDF (version 1.0) of a chain with inertias (see the module documentation).
pub fn write_urdf(chain: &OpenChain, names: &UrdfNames) -> Result<String> {
    let inertias = chain.require_inertias()?;
    let n = chain.dof();
    // Link names: given ones, else the chain's own (base first), else link1..linkn.
    let own = chain.link_names();
    let link_name = |i: usize| -> String {
        names
            .link_names
            .get(i)
            .cloned()
            .or_else(|| own.get(i + 1).cloned())
            .unwrap_or_else(|| format!("link{}", i + 1))
    };
    if !names.link_names.is_empty() && names.link_names.len() != n {
        return Err(MrError::shape(
            "link_names",
            format!("{n} link names (one per joint)"),
            format!("{}", names.link_names.len()),
        ));
    }
    let base = if names.base_link.is_empty() {
        "base_link".to_string()
    } else {
        names.base_link.clone()
    };
    let tip = if names.tip_link.is_empty() {
        "tip".to_string()
    } else {
        names.tip_link.clone()
    };
    let robot = if names.robot_name.is_empty() {
        "mrkit_robot".to_string()
    } else {
        names.robot_name.clone()
    };
    // XML 1.0 has no escape for control characters (a NUL in a name would make the file
    // unreadable): refuse them, naming the argument.
    let xml_name = |arg: &str, v: &str| -> Result<()> {
        match v
            .chars()
            .find(|c| c.is_control() && !matches!(c, '\t' | '\n' | '\r'))
        {
            Some(c) => Err(err(
                arg,
                format!(
                    "{v:?} holds the control character {:?}, which XML cannot represent",
                    c
                ),
            )),
            None => Ok(()),
        }
    };
    xml_name("robot_name", &robot)?;
    xml_name("base_link", &base)?;
    xml_name("tip_link", &tip)?;
    for i in 0..n {
        xml_name("link_names", &link_name(i))?;
    }
    for j in chain.joints() {
        xml_name("joint_names", &j.name)?;
    }
    let mut all = HashSet::new();
    for l in (0..n).map(link_name).chain([base.clone(), tip.clone()]) {
        if !all.insert(l.clone()) {
            return Err(err("link_names", format!("duplicate link name '{l}'")));
        }
    }
    let mut jn = HashSet::new();
    for j in chain.joints() {
        if !jn.insert(j.name.clone()) {
            return Err(err(
                "joint_names",
                format!("duplicate joint name '{}'", j.name),
            ));
        }
    }

    let mut out = String::new();
    let _ = writeln!(out, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        out,
        "<!-- Written by mrkit: link frames have the axes of the book's {{i}} (Mlist); inertial \
         origins are the centres of mass. -->"
    );
    let _ = writeln!(out, "<robot name=\"{}\">", xml_escape(&robot));
    let _ = writeln!(out, "  <link name=\"{}\"/>", xml_escape(&base));

    // URDF frame of link i in {s} at home: orientation of {i}, origin on the joint axis.
    let mut prev = Matrix4::identity();
    let mut last_frame = Matrix4::identity();
    for i in 0..n {
        let fi = inertias.home_frames[i];
        let (ri, pi) = se3::to_rp(&fi);
        let s = chain.screws_space()[i];
        let (w, v) = se3::split(&s);
        let joint = &chain.joints()[i];
        let (m, c_local, i_c) = split_inertia(&format!("Glist[{i}]"), &inertias.g_list[i])?;
        // Centre of mass in {s}.
        let com = ri * c_local + pi;
        let origin = match joint.kind {
            JointType::Revolute => {
                // A point on the axis: q0 = ω × v (for ‖ω‖ = 1, zero pitch), then the point
                // nearest the centre of mass.
                let q0 = w.cross(&v);
                q0 + w * w.dot(&(com - q0))
            }
            JointType::Prismatic => pi,
        };
        let frame = se3::from_rp(&ri, &origin);
        let rel = se3::inverse(&prev) * frame;
        let axis = ri.transpose()
            * match joint.kind {
                JointType::Revolute => w,
                JointType::Prismatic => v,
            };
        let kind = match joint.kind {
            JointType::Prismatic => "prismatic",
            JointType::Revolute if joint.lower.is_finite() || joint.upper.is_finite() => "revolute",
            JointType::Revolute => "continuous",
        };
        let parent = if i == 0 {
            base.clone()
        } else {
            link_name(i - 1)
        };
        let lname = link_name(i);
        let com_local = ri.transpose() * (com - origin);
        let _ = writeln!(out, "  <link name=\"{}\">", xml_escape(&lname));
        let _ = writeln!(out, "    <inertial>");
        let _ = writeln!(
            out,
            "      <origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/>",
            num(com_local[0]),
            num(com_local[1]),
            num(com_local[2])
        );
        let _ = writeln!(out, "      <mass value=\"{}\"/>", num(m));
        let _ = writeln!(
            out,
            "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/>",
            num(i_c[(0, 0)]),
            num(i_c[(0, 1)]),
            num(i_c[(0, 2)]),
            num(i_c[(1, 1)]),
            num(i_c[(1, 2)]),
            num(i_c[(2, 2)])
        );
        let _ = writeln!(out, "    </inertial>");
        let _ = writeln!(out, "  </link>");
        let _ = writeln!(
            out,
            "  <joint name=\"{}\" type=\"{kind}\">",
            xml_escape(&joint.name)
        );
        let _ = writeln!(out, "    <parent link=\"{}\"/>", xml_escape(&parent));
        let _ = writeln!(out, "    <child link=\"{}\"/>", xml_escape(&lname));
        let _ = writeln!(out, "    {}", origin_xml(&rel));
        let _ = writeln!(
            out,
            "    <axis xyz=\"{} {} {}\"/>",
            num(axis[0]),
            num(axis[1]),
            num(axis[2])
        );
        // URDF 1.0 requires a velocity whenever <limit> is present; 0 means "not given".
        let fin = |x: f64| {
            if x.is_finite() {
                num(x)
            } else {
                "0".to_string()
            }
        };
        let has_pos = joint.lower.is_finite() || joint.upper.is_finite();
        if has_pos || joint.velocity_limit.is_finite() || joint.effort_limit.is_finite() {
            let pos = if kind == "continuous" || !has_pos {
                String::new()
            } else {
                let b = |x: f64| {
                    if x.is_finite() {
                        num(x)
                    } else if x > 0.0 {
                        "inf".into()
                    } else {
                        "-inf".into()
                    }
                };
                format!("lower=\"{}\" upper=\"{}\" ", b(joint.lower), b(joint.upper))
            };
            let _ = writeln!(
                out,
                "    <limit {pos}effort=\"{}\" velocity=\"{}\"/>",
                fin(joint.effort_limit),
                fin(joint.velocity_limit)
            );
        }
        let _ = writeln!(out, "  </joint>");
        prev = frame;
        last_frame = frame;
    }
    let tip_rel = se3::inverse(&last_frame) * chain.home();
    let parent = if n == 0 {
        base.clone()
    } else {
        link_name(n - 1)
    };
    let _ = writeln!(out, "  <link name=\"{}\"/>", xml_escape(&tip));
    let _ = writeln!(
        out,
        "  <joint name=\"{}_joint\" type=\"fixed\">",
        xml_escape(&tip)
    );
    let _ = writeln!(out, "    <parent link=\"{}\"/>", xml_escape(&parent));
    let _ = writeln!(out, "    <child link=\"{}\"/>", xml_escape(&tip));
    let _ = writeln!(out, "    {}", origin_xml(&tip_rel));
    let _ = writeln!(out, "  </joint>");
    let _ = writeln!(out, "</robot>");
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TWO_LINK: &str = r#"
<robot name="two">
  <link name="base"/>
  <link name="a"><inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="2"/>
    <inertia ixx="0.1" ixy="0.01" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
  <link name="b"><inertial><origin xyz="0 0 0.2" rpy="0.3 0 0"/><mass value="1"/>
    <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.02"/></inertial></link>
  <link name="tool"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="2" effort="10" velocity="3"/></joint>
  <joint name="j2" type="prismatic"><parent link="a"/><child link="b"/>
    <origin xyz="1 0 0" rpy="0.1 0.2 0.3"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.5" effort="100" velocity="1"/></joint>
  <joint name="jt" type="fixed"><parent link="b"/><child link="tool"/>
    <origin xyz="0 0 0.3"/></joint>
</robot>"#;

    #[test]
    fn rpy_round_trip() {
        for rpy in [
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(3.0, 1.2, -2.0),
            Vector3::new(0.0, std::f64::consts::FRAC_PI_2, 0.4),
        ] {
            let r = rpy_to_rotation(&rpy);
            let r2 = rpy_to_rotation(&rotation_to_rpy(&r));
            assert!((r - r2).norm() < 1e-14);
        }
    }

    #[test]
    fn two_link_chain() {
        let c = parse_urdf(TWO_LINK, None, None).unwrap();
        assert_eq!(c.tip_link, "tool");
        assert_eq!(c.slist.len(), 2);
        assert_eq!(
            c.kinds,
            vec![UrdfJointKind::Revolute, UrdfJointKind::Prismatic]
        );
        assert_eq!(c.joints[0].upper, 2.0);
        assert_eq!(c.joints[1].velocity_limit, 1.0);
        // Joint 1: axis z through (0, 0, 0.1).
        let s1 = c.slist[0];
        assert!((s1 - Vector6::new(0.0, 0.0, 1.0, 0.0, 0.0, 0.0)).norm() < 1e-15);
        let chain = c.to_chain().unwrap();
        assert_eq!(chain.joints()[1].name, "j2");
    }

    #[test]
    fn export_round_trip() {
        let c = parse_urdf(TWO_LINK, None, None).unwrap();
        let chain = c.to_chain().unwrap();
        let xml = write_urdf(&chain, &UrdfNames::default()).unwrap();
        let c2 = parse_urdf(&xml, None, None).unwrap();
        assert!((c.m - c2.m).norm() < 1e-12);
        for i in 0..2 {
            assert!((c.slist[i] - c2.slist[i]).norm() < 1e-12);
            assert!((c.glist[i] - c2.glist[i]).norm() < 1e-12);
            assert!((c.mlist[i] - c2.mlist[i]).norm() < 1e-12);
        }
        assert_eq!(c.joints, c2.joints);
    }

    #[test]
    fn export_refuses_names_xml_cannot_hold() {
        let chain = parse_urdf(TWO_LINK, None, None)
            .unwrap()
            .to_chain()
            .unwrap();
        let names = UrdfNames {
            robot_name: "a\0b".into(),
            ..Default::default()
        };
        let e = write_urdf(&chain, &names).unwrap_err().to_string();
        assert!(e.starts_with("robot_name:"), "{e}");
        let names = UrdfNames {
            robot_name: "a<&>\"b".into(),
            ..Default::default()
        };
        let xml = write_urdf(&chain, &names).unwrap();
        assert_eq!(parse_urdf(&xml, None, None).unwrap().robot_name, "a<&>\"b");
    }

    #[test]
    fn errors_name_the_element() {
        let e = parse_urdf("<robot name='x'><link name='a'>", None, None).unwrap_err();
        assert!(e.to_string().contains("malformed"), "{e}");
        let bad = TWO_LINK.replace("<child link=\"b\"/>", "<child link=\"nope\"/>");
        let e = parse_urdf(&bad, None, None).unwrap_err();
        assert!(
            e.to_string().contains("joint 'j2'") && e.to_string().contains("nope"),
            "{e}"
        );
        let bad = TWO_LINK.replace("type=\"prismatic\"", "type=\"floating\"");
        let e = parse_urdf(&bad, None, None).unwrap_err();
        assert!(e.to_string().contains("joint 'j2'"), "{e}");
        let bad = TWO_LINK.replace("xyz=\"1 0 0\" rpy", "xyz=\"1 NaN 0\" rpy");
        let e = parse_urdf(&bad, None, None).unwrap_err();
        assert!(e.to_string().contains("joint 'j2'"), "{e}");
        let e = parse_urdf(TWO_LINK, Some("b"), Some("a")).unwrap_err();
        assert!(e.to_string().contains("not below"), "{e}");
    }
}
