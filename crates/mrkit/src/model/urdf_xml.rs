//! The URDF document model read from XML: links with their `<inertial>`, joints with their
//! kinematics, limits and `<mimic>`; nothing else (visuals, collisions, materials, textures,
//! transmissions and simulator extensions are skipped unread).
//!
//! The reader is a single pass over the events of the `quick-xml` pull parser: linear in the
//! size of the document and without recursion, so neither a 10 MB file nor a deeply nested one
//! can exhaust time or the stack. Nesting deeper than [`MAX_DEPTH`] elements is refused.
//!
//! What is accepted follows urdfdom (the ROS and Pinocchio parser), which is the practice URDF
//! files are written against:
//!
//! * `<link>` and `<joint>` are read where urdfdom reads them: as children of the root
//!   `<robot>` element; any other element, anywhere, is skipped (so an empty `<texture/>` or a
//!   `<material>` without colour never stops a kinematic import);
//! * of repeated children (`<inertial>`, `<origin>`, `<axis>`, ...) the first counts;
//! * omitted `origin` attributes are zero, an omitted `axis` is `1 0 0`, omitted `<limit>`
//!   attributes are 0, an omitted `<inertial>` is a massless link, `<mimic>`'s `multiplier` and
//!   `offset` default to 1 and 0;
//! * numbers are read as Rust reads `f64` (so `NaN` and `inf` reach the checks of the chain
//!   builder, which name the element); vectors are three whitespace-separated numbers (an empty
//!   attribute is the default).
//!
//! Refused, as `MrError::Invalid` with the element named: malformed XML (unbalanced or
//! mismatched tags, unknown entities: no document type definition is ever expanded), a missing
//! `name` on the robot, a link or a joint, a joint without `type`, `<parent>` or `<child>`, an
//! unknown joint type, an `<inertial>` without `<mass value>`, or `<inertia>` attributes missing.

use quick_xml::events::{BytesStart, Event};

use crate::error::{MrError, Result};

/// Deepest element nesting accepted. Real URDFs nest 4 or 5 levels (`robot/link/inertial/mass`);
/// simulator extensions a few more.
pub const MAX_DEPTH: usize = 256;

/// An `<origin xyz rpy>`.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Pose {
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
}

/// A link's `<inertial>`: its origin (the centre-of-mass frame), mass and the six entries
/// `ixx ixy ixz iyy iyz izz` of the rotational inertia about the centre of mass.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Inertial {
    pub origin: Pose,
    pub mass: f64,
    pub inertia: [f64; 6],
}

#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    pub name: String,
    pub inertial: Inertial,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl JointKind {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "revolute" => JointKind::Revolute,
            "continuous" => JointKind::Continuous,
            "prismatic" => JointKind::Prismatic,
            "fixed" => JointKind::Fixed,
            "floating" => JointKind::Floating,
            "planar" => JointKind::Planar,
            "spherical" => JointKind::Spherical,
            _ => return None,
        })
    }
}

/// `<limit lower upper effort velocity>` (omitted attributes are 0).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Limit {
    pub lower: f64,
    pub upper: f64,
    pub effort: f64,
    pub velocity: f64,
}

/// `<mimic joint multiplier offset>`: this joint's position is `multiplier * q_joint + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    pub joint: String,
    pub multiplier: f64,
    pub offset: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct JointEl {
    pub name: String,
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    pub origin: Pose,
    pub axis: [f64; 3],
    pub limit: Limit,
    pub mimic: Option<Mimic>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<JointEl>,
}

fn malformed(msg: impl std::fmt::Display) -> MrError {
    MrError::invalid("urdf", format!("malformed URDF: {msg}"))
}

/// The element's attributes, unescaped (predefined and numeric character references only).
fn attrs(e: &BytesStart<'_>) -> Result<Vec<(String, String)>> {
    let mut out = Vec::new();
    for a in e.attributes() {
        let a = a.map_err(malformed)?;
        let key = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let val = a.unescape_value().map_err(malformed)?.into_owned();
        out.push((key, val));
    }
    Ok(out)
}

fn get<'a>(a: &'a [(String, String)], key: &str) -> Option<&'a str> {
    a.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
}

fn number(el: &str, key: &str, s: &str) -> Result<f64> {
    s.trim()
        .parse::<f64>()
        .map_err(|_| MrError::invalid(el, format!("malformed URDF: {key}=\"{s}\" is not a number")))
}

fn number_or(el: &str, a: &[(String, String)], key: &str, default: f64) -> Result<f64> {
    match get(a, key) {
        Some(s) if !s.trim().is_empty() => number(el, key, s),
        _ => Ok(default),
    }
}

fn vec3_or(el: &str, a: &[(String, String)], key: &str, default: [f64; 3]) -> Result<[f64; 3]> {
    let Some(s) = get(a, key) else {
        return Ok(default);
    };
    let parts: Vec<&str> = s.split_whitespace().collect();
    if parts.is_empty() {
        return Ok(default);
    }
    if parts.len() != 3 {
        return Err(MrError::invalid(
            el,
            format!("malformed URDF: {key}=\"{s}\" needs three numbers"),
        ));
    }
    Ok([
        number(el, key, parts[0])?,
        number(el, key, parts[1])?,
        number(el, key, parts[2])?,
    ])
}

fn pose(el: &str, a: &[(String, String)]) -> Result<Pose> {
    Ok(Pose {
        xyz: vec3_or(el, a, "xyz", [0.0; 3])?,
        rpy: vec3_or(el, a, "rpy", [0.0; 3])?,
    })
}

/// Where an open element sits, as far as the URDF model is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Ctx {
    Robot,
    Link,
    Inertial,
    Joint,
    Skipped,
}

/// A joint being read: its required parts may still be missing.
struct JointDraft {
    name: String,
    kind: String,
    parent: Option<String>,
    child: Option<String>,
    origin: Option<Pose>,
    axis: Option<[f64; 3]>,
    limit: Option<Limit>,
    mimic: Option<Mimic>,
}

/// An inertial being read.
#[derive(Default)]
struct InertialDraft {
    origin: Option<Pose>,
    mass: Option<f64>,
    inertia: Option<[f64; 6]>,
}

#[derive(Default)]
struct State {
    robot_name: Option<String>,
    links: Vec<Link>,
    joints: Vec<JointEl>,
    link_inertial_seen: bool,
    inertial: Option<InertialDraft>,
    joint: Option<JointDraft>,
}

impl State {
    /// An element opens (or is empty) under `parent`; returns its context.
    fn open(&mut self, parent: Option<Ctx>, e: &BytesStart<'_>) -> Result<Ctx> {
        let name = e.name();
        let tag = name.as_ref();
        match parent {
            None => {
                if tag != b"robot" {
                    return Err(malformed(format!(
                        "the root element is <{}>, not <robot>",
                        String::from_utf8_lossy(tag)
                    )));
                }
                let a = attrs(e)?;
                let n = get(&a, "name").ok_or_else(|| {
                    MrError::invalid("robot", "malformed URDF: <robot> has no name attribute")
                })?;
                self.robot_name = Some(n.to_string());
                Ok(Ctx::Robot)
            }
            Some(Ctx::Robot) => match tag {
                b"link" => {
                    let a = attrs(e)?;
                    let n = get(&a, "name").ok_or_else(|| {
                        malformed(format!(
                            "<link> number {} has no name",
                            self.links.len() + 1
                        ))
                    })?;
                    self.links.push(Link {
                        name: n.to_string(),
                        inertial: Inertial::default(),
                    });
                    self.link_inertial_seen = false;
                    Ok(Ctx::Link)
                }
                b"joint" => {
                    let a = attrs(e)?;
                    let n = get(&a, "name").ok_or_else(|| {
                        malformed(format!(
                            "<joint> number {} has no name",
                            self.joints.len() + 1
                        ))
                    })?;
                    let el = format!("joint '{n}'");
                    let kind = get(&a, "type").ok_or_else(|| {
                        MrError::invalid(&el, "malformed URDF: the joint has no type")
                    })?;
                    self.joint = Some(JointDraft {
                        name: n.to_string(),
                        kind: kind.to_string(),
                        parent: None,
                        child: None,
                        origin: None,
                        axis: None,
                        limit: None,
                        mimic: None,
                    });
                    Ok(Ctx::Joint)
                }
                _ => Ok(Ctx::Skipped),
            },
            Some(Ctx::Link) if tag == b"inertial" && !self.link_inertial_seen => {
                self.link_inertial_seen = true;
                self.inertial = Some(InertialDraft::default());
                Ok(Ctx::Inertial)
            }
            Some(Ctx::Inertial) => {
                let link = &self.links.last().expect("inside a link").name;
                let el = format!("link '{link}' inertial");
                let d = self.inertial.as_mut().expect("inside an inertial");
                match tag {
                    b"origin" if d.origin.is_none() => d.origin = Some(pose(&el, &attrs(e)?)?),
                    b"mass" if d.mass.is_none() => {
                        let a = attrs(e)?;
                        let v = get(&a, "value").ok_or_else(|| {
                            MrError::invalid(&el, "malformed URDF: <mass> has no value")
                        })?;
                        d.mass = Some(number(&el, "mass value", v)?);
                    }
                    b"inertia" if d.inertia.is_none() => {
                        let a = attrs(e)?;
                        let mut v = [0.0; 6];
                        for (k, key) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                            .iter()
                            .enumerate()
                        {
                            let s = get(&a, key).ok_or_else(|| {
                                MrError::invalid(
                                    &el,
                                    format!("malformed URDF: <inertia> has no {key}"),
                                )
                            })?;
                            v[k] = number(&el, key, s)?;
                        }
                        d.inertia = Some(v);
                    }
                    _ => {}
                }
                Ok(Ctx::Skipped)
            }
            Some(Ctx::Joint) => {
                let d = self.joint.as_mut().expect("inside a joint");
                let el = format!("joint '{}'", d.name);
                match tag {
                    b"parent" | b"child" => {
                        let a = attrs(e)?;
                        let l = get(&a, "link").ok_or_else(|| {
                            MrError::invalid(
                                &el,
                                format!(
                                    "malformed URDF: <{}> has no link attribute",
                                    String::from_utf8_lossy(tag)
                                ),
                            )
                        })?;
                        let slot = if tag == b"parent" {
                            &mut d.parent
                        } else {
                            &mut d.child
                        };
                        if slot.is_none() {
                            *slot = Some(l.to_string());
                        }
                    }
                    b"origin" if d.origin.is_none() => d.origin = Some(pose(&el, &attrs(e)?)?),
                    b"axis" if d.axis.is_none() => {
                        d.axis = Some(vec3_or(&el, &attrs(e)?, "xyz", [1.0, 0.0, 0.0])?)
                    }
                    b"limit" if d.limit.is_none() => {
                        let a = attrs(e)?;
                        d.limit = Some(Limit {
                            lower: number_or(&el, &a, "lower", 0.0)?,
                            upper: number_or(&el, &a, "upper", 0.0)?,
                            effort: number_or(&el, &a, "effort", 0.0)?,
                            velocity: number_or(&el, &a, "velocity", 0.0)?,
                        });
                    }
                    b"mimic" if d.mimic.is_none() => {
                        let a = attrs(e)?;
                        let j = get(&a, "joint").ok_or_else(|| {
                            MrError::invalid(&el, "malformed URDF: <mimic> has no joint attribute")
                        })?;
                        d.mimic = Some(Mimic {
                            joint: j.to_string(),
                            multiplier: number_or(&el, &a, "multiplier", 1.0)?,
                            offset: number_or(&el, &a, "offset", 0.0)?,
                        });
                    }
                    _ => {}
                }
                Ok(Ctx::Skipped)
            }
            Some(_) => Ok(Ctx::Skipped),
        }
    }

    /// An element of context `ctx` closes.
    fn close(&mut self, ctx: Ctx) -> Result<()> {
        match ctx {
            Ctx::Inertial => {
                let d = self.inertial.take().expect("inside an inertial");
                let link = self.links.last_mut().expect("inside a link");
                let el = format!("link '{}' inertial", link.name);
                let mass = d
                    .mass
                    .ok_or_else(|| MrError::invalid(&el, "malformed URDF: no <mass value>"))?;
                let inertia = d
                    .inertia
                    .ok_or_else(|| MrError::invalid(&el, "malformed URDF: no <inertia>"))?;
                link.inertial = Inertial {
                    origin: d.origin.unwrap_or_default(),
                    mass,
                    inertia,
                };
            }
            Ctx::Joint => {
                let d = self.joint.take().expect("inside a joint");
                let el = format!("joint '{}'", d.name);
                let kind = JointKind::parse(&d.kind).ok_or_else(|| {
                    MrError::invalid(
                        &el,
                        format!("malformed URDF: unknown joint type '{}'", d.kind),
                    )
                })?;
                let parent = d
                    .parent
                    .ok_or_else(|| MrError::invalid(&el, "malformed URDF: no <parent link>"))?;
                let child = d
                    .child
                    .ok_or_else(|| MrError::invalid(&el, "malformed URDF: no <child link>"))?;
                self.joints.push(JointEl {
                    name: d.name,
                    kind,
                    parent,
                    child,
                    origin: d.origin.unwrap_or_default(),
                    axis: d.axis.unwrap_or([1.0, 0.0, 0.0]),
                    limit: d.limit.unwrap_or_default(),
                    mimic: d.mimic,
                });
            }
            _ => {}
        }
        Ok(())
    }
}

/// Read the URDF model of a document (see the module documentation).
pub fn read(xml: &str) -> Result<Robot> {
    let mut reader = quick_xml::Reader::from_str(xml);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Ctx> = Vec::new();
    let mut st = State::default();
    let mut root_done = false;
    loop {
        let ev = reader
            .read_event()
            .map_err(|e| malformed(format!("{e} (at byte {})", reader.error_position())))?;
        match ev {
            Event::Start(ref e) | Event::Empty(ref e) => {
                if root_done && stack.is_empty() {
                    return Err(malformed("content after the closing </robot>"));
                }
                if stack.len() >= MAX_DEPTH {
                    return Err(malformed(format!(
                        "elements nested deeper than {MAX_DEPTH} levels"
                    )));
                }
                let ctx = st.open(stack.last().copied(), e)?;
                if matches!(ev, Event::Start(_)) {
                    stack.push(ctx);
                } else {
                    st.close(ctx)?;
                    if stack.is_empty() {
                        root_done = true;
                    }
                }
            }
            Event::End(_) => {
                let ctx = stack
                    .pop()
                    .ok_or_else(|| malformed("unbalanced closing tag"))?;
                st.close(ctx)?;
                if stack.is_empty() {
                    root_done = true;
                }
            }
            Event::Text(ref t) if stack.is_empty() && !t.iter().all(u8::is_ascii_whitespace) => {
                return Err(malformed("text outside the <robot> element"));
            }
            // Entities are never expanded; a document type declaration is only allowed before
            // the root and is otherwise ignored (urdfdom ignores it too).
            Event::DocType(_) if root_done || !stack.is_empty() => {
                return Err(malformed("a document type declaration inside the document"));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    if !stack.is_empty() {
        return Err(malformed(format!(
            "the document ends inside {} unclosed element(s)",
            stack.len()
        )));
    }
    let name = st
        .robot_name
        .ok_or_else(|| malformed("no <robot> element"))?;
    Ok(Robot {
        name,
        links: st.links,
        joints: st.joints,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn visuals_and_textures_are_skipped() {
        let r = read(
            r#"<?xml version="1.0"?><robot name="r"><material name="m"><texture/></material>
            <link name="a"><visual><geometry><mesh/></geometry><material><texture/></material>
            </visual><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1"
            iyz="0" izz="1"/></inertial></link></robot>"#,
        )
        .unwrap();
        assert_eq!(r.links.len(), 1);
        assert_eq!(r.links[0].inertial.mass, 1.0);
    }

    #[test]
    fn deep_nesting_is_refused_not_a_crash() {
        let xml = format!(
            "<robot name='r'>{}{}</robot>",
            "<a>".repeat(20000),
            "</a>".repeat(20000)
        );
        let e = read(&xml).unwrap_err().to_string();
        assert!(e.contains("nested deeper"), "{e}");
    }

    #[test]
    fn unbalanced_documents_are_malformed() {
        for xml in [
            "<robot name='x'><link name='a'>",
            "<robot name='x'></link></robot>",
            "x <",
        ] {
            let e = read(xml).unwrap_err().to_string();
            assert!(e.contains("malformed"), "{xml}: {e}");
        }
    }

    #[test]
    fn defaults_follow_urdfdom() {
        let r = read(
            r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="revolute"><parent link="a"/><child link="b"/>
            <mimic joint="k"/></joint></robot>"#,
        )
        .unwrap();
        let j = &r.joints[0];
        assert_eq!(j.axis, [1.0, 0.0, 0.0]);
        assert_eq!(j.origin, Pose::default());
        assert_eq!(j.limit, Limit::default());
        let m = j.mimic.as_ref().unwrap();
        assert_eq!((m.multiplier, m.offset), (1.0, 0.0));
    }
}
