//! URDF → a serial chain of revolute joints with lumped link inertias.
//!
//! Read with quick-xml + serde (the structs below; unknown elements such as `<visual>`,
//! `<transmission>`, `<gazebo>` are ignored), then:
//!
//! 1. **The tree.** Every link but one (the root) is the child of exactly one joint; a link
//!    with two parent joints or a cycle is refused (a closed loop), as is a joint naming an
//!    unknown link.
//! 2. **The tip.** Given (`tip`), it must be a link of the tree. Otherwise the tip is the child
//!    link of the deepest revolute or continuous joint (depth = revolute and continuous joints
//!    on the path from the root, itself included); several such links are an ambiguous tree,
//!    refused with the candidates listed.
//! 3. **The chain** is the path root → tip. Its revolute and continuous joints are the n
//!    joints (1 ≤ n ≤ 12); a prismatic, floating or planar joint on it is refused. Fixed
//!    joints on it are folded into the next joint's placement; links before the first joint
//!    are the fixed base.
//! 4. **Lumping.** Every link hangs from one chain link: its own joint's child link if it is on
//!    the chain, else (fingers, tool flanges, other branches, whatever their joint type, all
//!    taken at joint position 0) the chain link its subtree leaves the chain from. Each chain
//!    link's inertia is the sum of its own and of everything hanging from it, in its frame
//!    (masses add, centres of mass average, tensors move with the parallel-axis theorem).
//!    Its collision geometry ([`crate::collision`]) likewise: every `<collision>` of it and of
//!    what hangs from it, `<origin xyz rpy>` and `<geometry>` (`box size`, `cylinder radius
//!    length`, `sphere radius`; a `mesh` recorded by its `filename` and `scale`, read later by
//!    [`crate::mesh::load_meshes`]), in our frame i.
//! 5. **Joint frames.** Our frame i is the URDF child link frame of joint i rotated by the
//!    shortest rotation `A_i` that takes z onto the joint's unit `<axis>` (`A_i = I` when the
//!    axis is +z), so that every joint turns about its own z: `^{i−1}T_i = (A_{i−1}ᵀ R_o A_i,
//!    A_{i−1}ᵀ p_o) · Rz(q)` with `(R_o, p_o)` the URDF `<origin>` (after the folded fixed
//!    joints). The joint coordinate q is the URDF one; inertias are expressed in our frames.
//!
//! Refused, naming the element and its line: malformed XML (the parser's position), a
//! non-finite number, a zero axis, a moving link with no `<inertial>` anywhere in what is
//! lumped into it, a non-positive mass or an inertia that is not positive definite beyond a
//! relative 1e-9 of its largest principal moment (CAD exports round: a tensor within that is
//! accepted), a `<collision>` whose `<geometry>` has no box, cylinder, sphere or mesh, or a
//! negative or malformed dimension (the link named), an unknown tip, an ambiguous tip, more than 12 or no joints, a closed loop.

use std::collections::HashMap;
use std::fmt;

use nalgebra::{Matrix3, Rotation3, Unit, UnitQuaternion, Vector3};
use serde::Deserialize;

use crate::collision::{CollisionShape, Geometry};

/// Most joints a chain may have.
pub const MAX_JOINTS: usize = 12;

/// Relative tolerance on the positive definiteness of an inertia tensor and on its triangle
/// inequality (of its largest principal moment): CAD-exported tensors are rounded.
pub const INERTIA_TOLERANCE: f64 = 1e-9;

/// Largest link mass accepted \[kg\] (beyond it the dynamics lose all precision).
pub const MAX_MASS: f64 = 1e6;
/// Largest inertia tensor entry accepted \[kg m²\].
pub const MAX_INERTIA: f64 = 1e6;

/// What was wrong with a URDF (for tests and programs; the message says it for people).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UrdfProblem {
    /// The XML does not parse, or lacks a required element or attribute.
    Malformed,
    /// A number is NaN or infinite.
    NonFinite,
    /// A joint's axis is zero.
    ZeroAxis,
    /// A joint on the chain is prismatic, floating or planar (or of an unknown type).
    JointType,
    /// A moving link has no mass.
    NoInertial,
    /// A mass is not positive or an inertia tensor is not a physical one.
    Inertia,
    /// The tip names no link.
    UnknownTip,
    /// More than one deepest link.
    AmbiguousTip,
    /// No joint, or more than [`MAX_JOINTS`].
    JointCount,
    /// A link with two parents, a cycle, or a joint naming an unknown link.
    Tree,
}

/// A refused URDF: what, where (the element and its line when known), why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct UrdfError {
    /// The kind of problem.
    pub problem: UrdfProblem,
    /// The element, e.g. `<joint name="elbow">`.
    pub element: Option<String>,
    /// 1-based line of the element (or of the parser's error).
    pub line: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(line) = self.line {
            write!(f, "line {line}: ")?;
        }
        if let Some(e) = &self.element {
            write!(f, "{e}: ")?;
        }
        f.write_str(&self.message)
    }
}

// ---- the XML shape ---------------------------------------------------------------------------

#[derive(Deserialize)]
struct XmlRobot {
    #[serde(rename = "@name", default)]
    name: String,
    #[serde(rename = "link", default)]
    links: Vec<XmlLink>,
    #[serde(rename = "joint", default)]
    joints: Vec<XmlJoint>,
}

#[derive(Deserialize)]
struct XmlLink {
    #[serde(rename = "@name")]
    name: String,
    inertial: Option<XmlInertial>,
    #[serde(rename = "collision", default)]
    collisions: Vec<XmlCollision>,
}

#[derive(Deserialize)]
struct XmlCollision {
    origin: Option<XmlOrigin>,
    geometry: Option<XmlGeometry>,
}

#[derive(Deserialize)]
struct XmlGeometry {
    #[serde(rename = "box")]
    cuboid: Option<XmlBox>,
    cylinder: Option<XmlCylinder>,
    sphere: Option<XmlSphere>,
    mesh: Option<XmlMesh>,
}

#[derive(Deserialize)]
struct XmlBox {
    #[serde(rename = "@size")]
    size: String,
}

#[derive(Deserialize)]
struct XmlCylinder {
    #[serde(rename = "@radius")]
    radius: String,
    #[serde(rename = "@length")]
    length: String,
}

#[derive(Deserialize)]
struct XmlSphere {
    #[serde(rename = "@radius")]
    radius: String,
}

#[derive(Deserialize)]
struct XmlMesh {
    #[serde(rename = "@filename", default)]
    filename: String,
    #[serde(rename = "@scale")]
    scale: Option<String>,
}

#[derive(Deserialize)]
struct XmlInertial {
    origin: Option<XmlOrigin>,
    mass: XmlValue,
    inertia: XmlInertia,
}

#[derive(Deserialize)]
struct XmlValue {
    #[serde(rename = "@value")]
    value: String,
}

#[derive(Deserialize)]
struct XmlInertia {
    #[serde(rename = "@ixx")]
    ixx: String,
    #[serde(rename = "@ixy", default)]
    ixy: Option<String>,
    #[serde(rename = "@ixz", default)]
    ixz: Option<String>,
    #[serde(rename = "@iyy")]
    iyy: String,
    #[serde(rename = "@iyz", default)]
    iyz: Option<String>,
    #[serde(rename = "@izz")]
    izz: String,
}

#[derive(Deserialize, Default)]
struct XmlOrigin {
    #[serde(rename = "@xyz")]
    xyz: Option<String>,
    #[serde(rename = "@rpy")]
    rpy: Option<String>,
}

#[derive(Deserialize)]
struct XmlJoint {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@type")]
    joint_type: String,
    origin: Option<XmlOrigin>,
    parent: XmlLinkRef,
    child: XmlLinkRef,
    axis: Option<XmlAxis>,
    limit: Option<XmlLimit>,
}

#[derive(Deserialize)]
struct XmlLinkRef {
    #[serde(rename = "@link")]
    link: String,
}

#[derive(Deserialize)]
struct XmlAxis {
    #[serde(rename = "@xyz")]
    xyz: String,
}

#[derive(Deserialize)]
struct XmlLimit {
    #[serde(rename = "@lower")]
    lower: Option<String>,
    #[serde(rename = "@upper")]
    upper: Option<String>,
    #[serde(rename = "@effort")]
    effort: Option<String>,
    #[serde(rename = "@velocity")]
    velocity: Option<String>,
}

// ---- results ---------------------------------------------------------------------------------

/// Limits of one chain joint from its URDF `<limit>` (all `None` when absent).
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct UrdfLimits {
    /// `[lower, upper]` \[rad\]; `None` for a continuous joint, or when the URDF gives
    /// `lower == upper` (a URDF that did not say, as Pinocchio reads it).
    pub position: Option<[f64; 2]>,
    /// `velocity` \[rad/s\].
    pub velocity: Option<f64>,
    /// `effort` \[Nm\].
    pub effort: Option<f64>,
}

/// One joint of the extracted chain, in our frames (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfJoint {
    /// The URDF joint name.
    pub name: String,
    /// The URDF child link name (link i).
    pub link: String,
    /// `continuous` (no position limits).
    pub continuous: bool,
    /// The joint frame's fixed rotation in frame i−1 at q = 0.
    pub rotation: Rotation3<f64>,
    /// The joint frame's origin in frame i−1.
    pub translation: Vector3<f64>,
    /// Limits.
    pub limits: UrdfLimits,
    /// The rotation `A_i` from our frame i to the URDF child link frame (`^{urdf}R_{ours}`).
    pub to_urdf_frame: Rotation3<f64>,
}

/// Lumped inertial parameters of one chain link, in our frame i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UrdfInertia {
    /// Mass \[kg\].
    pub mass: f64,
    /// Centre of mass \[m\].
    pub com: Vector3<f64>,
    /// Inertia about the centre of mass \[kg m²\].
    pub inertia_com: Matrix3<f64>,
}

/// The chain extracted from a URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfChain {
    /// `<robot name>`.
    pub robot_name: String,
    /// The root link (the fixed base).
    pub root: String,
    /// The tip link.
    pub tip: String,
    /// Joints 1..n.
    pub joints: Vec<UrdfJoint>,
    /// Links 1..n with everything lumped into them.
    pub links: Vec<UrdfInertia>,
    /// Names of the links lumped into each chain link (its own name first).
    pub lumped: Vec<Vec<String>>,
    /// Collision geometry of each chain link (its own and that of the links lumped into it),
    /// in our frame i ([`crate::collision`]); empty lists where the URDF gives none.
    pub collision: Vec<Vec<CollisionShape>>,
}

/// The geometry of one `<collision>` (`what` names it for messages).
fn geometry_of(c: &XmlCollision, what: &str) -> Result<Geometry, String> {
    let g = c
        .geometry
        .as_ref()
        .ok_or_else(|| format!("{what} has no <geometry>"))?;
    let dim = |t: &str, w: &str| -> Result<f64, String> {
        let v = number(t, w).map_err(|m| format!("{what}: {m}"))?;
        if v < 0.0 {
            return Err(format!("{what}: {w}=\"{t}\" must not be negative"));
        }
        Ok(v)
    };
    if let Some(b) = &g.cuboid {
        let size = numbers::<3>(&b.size, "<box> size").map_err(|m| format!("{what}: {m}"))?;
        if size.iter().any(|&v| v < 0.0) {
            return Err(format!(
                "{what}: <box size=\"{}\"> must not be negative",
                b.size
            ));
        }
        Ok(Geometry::Box { size })
    } else if let Some(c) = &g.cylinder {
        Ok(Geometry::Cylinder {
            radius: dim(&c.radius, "<cylinder> radius")?,
            length: dim(&c.length, "<cylinder> length")?,
        })
    } else if let Some(s) = &g.sphere {
        Ok(Geometry::Sphere {
            radius: dim(&s.radius, "<sphere> radius")?,
        })
    } else if let Some(m) = &g.mesh {
        let scale = match &m.scale {
            Some(t) => numbers::<3>(t, "<mesh> scale").map_err(|e| format!("{what}: {e}"))?,
            None => [1.0; 3],
        };
        Ok(Geometry::Mesh {
            filename: m.filename.clone(),
            scale,
            mesh: None,
        })
    } else {
        Err(format!(
            "{what}: <geometry> has no <box>, <cylinder>, <sphere> or <mesh>"
        ))
    }
}

// ---- parsing helpers -------------------------------------------------------------------------

/// Where each `<link>` and `<joint>` starts (1-based lines), and which links have an
/// `<inertial>` child, from quick-xml's event reader (the parser's own positions).
#[derive(Default)]
struct Positions {
    links: HashMap<String, usize>,
    joints: HashMap<String, usize>,
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

fn positions(text: &str) -> Result<Positions, UrdfError> {
    use quick_xml::events::Event;
    let mut reader = quick_xml::Reader::from_str(text);
    let mut out = Positions::default();
    let mut depth = 0usize;
    loop {
        let at = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| UrdfError {
            problem: UrdfProblem::Malformed,
            element: None,
            line: Some(line_of(text, reader.error_position() as usize)),
            message: format!("malformed XML: {e}"),
        })?;
        match event {
            Event::Start(ref e) | Event::Empty(ref e) => {
                let is_start = matches!(event, Event::Start(_));
                // Only the robot's direct children (depth 1) are links and joints.
                if depth == 1 {
                    let tag = e.local_name();
                    let which = match tag.as_ref() {
                        b"link" => Some(&mut out.links),
                        b"joint" => Some(&mut out.joints),
                        _ => None,
                    };
                    if let Some(map) = which {
                        let name = e
                            .attributes()
                            .flatten()
                            .find(|a| a.key.as_ref() == b"name")
                            .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()));
                        if let Some(name) = name {
                            map.entry(name).or_insert_with(|| line_of(text, at));
                        }
                    }
                }
                if is_start {
                    depth += 1;
                }
            }
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(out)
}

struct Ctx<'a> {
    pos: &'a Positions,
}

impl Ctx<'_> {
    fn joint(&self, name: &str, problem: UrdfProblem, message: String) -> UrdfError {
        UrdfError {
            problem,
            element: Some(format!("<joint name=\"{name}\">")),
            line: self.pos.joints.get(name).copied(),
            message,
        }
    }
    fn link(&self, name: &str, problem: UrdfProblem, message: String) -> UrdfError {
        UrdfError {
            problem,
            element: Some(format!("<link name=\"{name}\">")),
            line: self.pos.links.get(name).copied(),
            message,
        }
    }
}

/// Parses a whitespace-separated list of `N` finite numbers (`what` names the attribute).
fn numbers<const N: usize>(text: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = text.split_whitespace().collect();
    if parts.len() != N {
        return Err(format!("{what}=\"{text}\" must hold {N} numbers"));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(&parts) {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("{what}=\"{text}\": {p:?} is not a number"))?;
        if !v.is_finite() {
            return Err(format!("{what}=\"{text}\" is not finite"));
        }
        *o = v;
    }
    Ok(out)
}

fn number(text: &str, what: &str) -> Result<f64, String> {
    numbers::<1>(text, what).map(|[v]| v)
}

fn non_finite_or_malformed(m: &str) -> UrdfProblem {
    if m.contains("not finite") {
        UrdfProblem::NonFinite
    } else {
        UrdfProblem::Malformed
    }
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)` and the translation of an `<origin>`.
fn origin(o: Option<&XmlOrigin>) -> Result<(Rotation3<f64>, Vector3<f64>), String> {
    let o = match o {
        Some(o) => o,
        None => return Ok((Rotation3::identity(), Vector3::zeros())),
    };
    let xyz = o
        .xyz
        .as_deref()
        .map(|t| numbers::<3>(t, "xyz"))
        .transpose()?
        .unwrap_or([0.0; 3]);
    let rpy = o
        .rpy
        .as_deref()
        .map(|t| numbers::<3>(t, "rpy"))
        .transpose()?
        .unwrap_or([0.0; 3]);
    Ok((
        Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]),
        Vector3::from(xyz),
    ))
}

/// The shortest rotation taking z onto the unit vector `u` (a half turn about x for −z).
fn z_to(u: &Unit<Vector3<f64>>) -> Rotation3<f64> {
    let z = Vector3::z();
    if (u.into_inner() - z).norm() < 1e-15 {
        Rotation3::identity()
    } else if (u.into_inner() + z).norm() < 1e-12 {
        Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI)
    } else {
        UnitQuaternion::rotation_between(&z, u)
            .map_or_else(Rotation3::identity, |q| q.to_rotation_matrix())
    }
}

/// A rigid body's inertial parameters: mass, centre of mass, inertia about the centre of mass,
/// in one frame.
type Body = (f64, Vector3<f64>, Matrix3<f64>);

/// A rigid body's inertia moved into another frame: `(mass, com, I_com)` given in frame F,
/// with F's pose `(R, p)` in the target frame.
fn transformed((m, c, i): Body, r: &Rotation3<f64>, p: &Vector3<f64>) -> Body {
    let rm = r.matrix();
    (m, r * c + p, rm * i * rm.transpose())
}

/// The sum of rigid bodies (each `(mass, com, I_com)` in one frame).
fn combined(bodies: &[Body]) -> Body {
    let mass: f64 = bodies.iter().map(|b| b.0).sum();
    if mass <= 0.0 {
        return (0.0, Vector3::zeros(), Matrix3::zeros());
    }
    let com = bodies.iter().map(|b| b.1 * b.0).sum::<Vector3<f64>>() / mass;
    let mut inertia = Matrix3::zeros();
    for (m, c, i) in bodies {
        let d = c - com;
        // Parallel axis: I_com + m (|d|² 1 − d dᵀ).
        inertia += i + *m * (Matrix3::identity() * d.norm_squared() - d * d.transpose());
    }
    (mass, com, inertia)
}

/// Checks an inertia tensor (see [`INERTIA_TOLERANCE`]): positive definite when `definite`
/// (a chain link, with everything lumped into it), else positive semi-definite (one URDF link:
/// a point mass or a virtual frame is a body).
fn check_inertia(mass: f64, i: &Matrix3<f64>, definite: bool) -> Result<(), String> {
    if mass <= 0.0 {
        return Err(format!("mass {mass} kg must be positive"));
    }
    let sym = (i + i.transpose()) * 0.5;
    let eig = sym.symmetric_eigenvalues();
    let largest = eig.iter().cloned().fold(0.0_f64, f64::max);
    let tol = INERTIA_TOLERANCE * largest.max(f64::MIN_POSITIVE);
    let not_definite = definite && (largest <= 0.0 || eig.iter().any(|&l| l <= tol * 1e-3));
    if not_definite || eig.iter().any(|&l| l < -tol) {
        return Err(format!(
            "the inertia tensor is not positive definite (principal moments {:.3e}, {:.3e}, {:.3e} kg m²)",
            eig[0], eig[1], eig[2]
        ));
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    if a + b < c - tol || b + c < a - tol || c + a < b - tol {
        return Err(format!(
            "the principal moments {a:.3e}, {b:.3e}, {c:.3e} kg m² violate the triangle inequality (no rigid body has them)"
        ));
    }
    Ok(())
}

/// Reads a URDF and extracts the chain from its root to `tip` (see the module docs).
///
/// # Errors
/// The first problem found (see [`UrdfProblem`]).
pub fn parse_chain(text: &str, tip: Option<&str>) -> Result<UrdfChain, UrdfError> {
    let pos = positions(text)?;
    let ctx = Ctx { pos: &pos };
    let robot: XmlRobot = quick_xml::de::from_str(text).map_err(|e| UrdfError {
        problem: UrdfProblem::Malformed,
        element: None,
        line: None,
        message: format!("not a URDF <robot>: {e}"),
    })?;
    let link_index: HashMap<&str, usize> = robot
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| (l.name.as_str(), i))
        .collect();
    if link_index.len() != robot.links.len() {
        let mut seen = std::collections::HashSet::new();
        if let Some(dup) = robot.links.iter().find(|l| !seen.insert(l.name.as_str())) {
            return Err(ctx.link(
                &dup.name,
                UrdfProblem::Tree,
                "a second link of this name".into(),
            ));
        }
    }
    // Parent joint of each link.
    let mut parent_joint: Vec<Option<usize>> = vec![None; robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        for l in [&joint.parent.link, &joint.child.link] {
            if !link_index.contains_key(l.as_str()) {
                return Err(ctx.joint(
                    &joint.name,
                    UrdfProblem::Tree,
                    format!("names the link {l:?}, which the URDF does not define"),
                ));
            }
        }
        let c = link_index[joint.child.link.as_str()];
        if let Some(prev) = parent_joint[c] {
            return Err(ctx.joint(
                &joint.name,
                UrdfProblem::Tree,
                format!(
                    "link {:?} already has the parent joint {:?}: a closed loop (a URDF is a tree)",
                    joint.child.link, robot.joints[prev].name
                ),
            ));
        }
        parent_joint[c] = Some(j);
    }
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .collect();
    let root = match roots.as_slice() {
        [r] => *r,
        [] => {
            return Err(UrdfError {
                problem: UrdfProblem::Tree,
                element: None,
                line: None,
                message: if robot.links.is_empty() {
                    "the URDF has no <link>".into()
                } else {
                    "every link has a parent joint: the joints form a closed loop".into()
                },
            });
        }
        many => {
            return Err(UrdfError {
                problem: UrdfProblem::Tree,
                element: None,
                line: None,
                message: format!(
                    "{} root links ({}): a URDF has one",
                    many.len(),
                    many.iter()
                        .map(|&l| robot.links[l].name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            });
        }
    };
    // The path from the root of each link (joint indices), detecting cycles.
    let path_of = |mut l: usize| -> Result<Vec<usize>, UrdfError> {
        let mut path = Vec::new();
        while let Some(j) = parent_joint[l] {
            if path.len() > robot.joints.len() {
                return Err(ctx.link(
                    &robot.links[l].name,
                    UrdfProblem::Tree,
                    "is its own ancestor: the joints form a closed loop".into(),
                ));
            }
            path.push(j);
            l = link_index[robot.joints[j].parent.link.as_str()];
        }
        path.reverse();
        Ok(path)
    };
    let movable = |j: usize| {
        matches!(
            robot.joints[j].joint_type.as_str(),
            "revolute" | "continuous"
        )
    };
    let mut paths = Vec::with_capacity(robot.links.len());
    for l in 0..robot.links.len() {
        paths.push(path_of(l)?);
    }
    let tip_link = match tip {
        Some(t) => *link_index.get(t).ok_or_else(|| UrdfError {
            problem: UrdfProblem::UnknownTip,
            element: None,
            line: None,
            message: format!(
                "the tip link {t:?} is not in the URDF (its links: {})",
                robot
                    .links
                    .iter()
                    .map(|l| l.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?,
        None => {
            // Child links of the deepest revolute/continuous joints.
            let depth = |l: usize| paths[l].iter().filter(|&&j| movable(j)).count();
            let candidates: Vec<usize> = (0..robot.links.len())
                .filter(|&l| parent_joint[l].is_some_and(movable))
                .collect();
            let deepest = candidates.iter().map(|&l| depth(l)).max().unwrap_or(0);
            let tips: Vec<usize> = candidates
                .into_iter()
                .filter(|&l| depth(l) == deepest)
                .collect();
            match tips.as_slice() {
                [t] => *t,
                [] => {
                    return Err(UrdfError {
                        problem: UrdfProblem::JointCount,
                        element: None,
                        line: None,
                        message: "the URDF has no revolute or continuous joint".into(),
                    });
                }
                many => {
                    return Err(UrdfError {
                        problem: UrdfProblem::AmbiguousTip,
                        element: None,
                        line: None,
                        message: format!(
                            "the tree has {} deepest links, each {deepest} revolute joints from the root: {}; choose one as the tip",
                            many.len(),
                            many.iter()
                                .map(|&l| robot.links[l].name.as_str())
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    });
                }
            }
        }
    };
    let chain_path = &paths[tip_link];
    for &j in chain_path {
        let joint = &robot.joints[j];
        match joint.joint_type.as_str() {
            "revolute" | "continuous" | "fixed" => {}
            other => {
                return Err(ctx.joint(
                    &joint.name,
                    UrdfProblem::JointType,
                    format!(
                        "a {other} joint on the chain from {} to {}: only revolute, continuous and fixed joints are supported there",
                        robot.links[root].name, robot.links[tip_link].name
                    ),
                ));
            }
        }
    }
    let n = chain_path.iter().filter(|&&j| movable(j)).count();
    if n == 0 || n > MAX_JOINTS {
        return Err(UrdfError {
            problem: UrdfProblem::JointCount,
            element: None,
            line: None,
            message: format!(
                "the chain from {} to {} has {n} revolute joints (1 to {MAX_JOINTS} supported)",
                robot.links[root].name, robot.links[tip_link].name
            ),
        });
    }
    // Per link: its frame's pose in the URDF frame of the chain link it hangs from, and that
    // chain link's index (None: the fixed base).
    let mut owner: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut pose_in_owner: Vec<(Rotation3<f64>, Vector3<f64>)> =
        vec![(Rotation3::identity(), Vector3::zeros()); robot.links.len()];
    let chain_index: HashMap<usize, usize> = chain_path
        .iter()
        .filter(|&&j| movable(j))
        .enumerate()
        .map(|(i, &j)| (j, i))
        .collect();
    // Visit links in order of depth so that parents come first.
    let mut order: Vec<usize> = (0..robot.links.len()).collect();
    order.sort_by_key(|&l| paths[l].len());
    for &l in &order {
        let Some(j) = parent_joint[l] else { continue };
        let joint = &robot.joints[j];
        let (r, p) = origin(joint.origin.as_ref()).map_err(|m| {
            ctx.joint(
                &joint.name,
                non_finite_or_malformed(&m),
                format!("<origin> {m}"),
            )
        })?;
        let parent = link_index[joint.parent.link.as_str()];
        if let Some(&i) = chain_index.get(&j) {
            owner[l] = Some(i);
            pose_in_owner[l] = (Rotation3::identity(), Vector3::zeros());
        } else {
            // Off the chain, or a fixed joint on it: rigid at joint position 0.
            owner[l] = owner[parent];
            let (pr, pp) = pose_in_owner[parent];
            pose_in_owner[l] = (pr * r, pr * p + pp);
        }
    }
    // Chain joints.
    let mut joints = Vec::with_capacity(n);
    let mut prev_align = Rotation3::identity();
    for &j in chain_path.iter().filter(|&&j| movable(j)) {
        let joint = &robot.joints[j];
        let parent = link_index[joint.parent.link.as_str()];
        let (r, p) = origin(joint.origin.as_ref()).map_err(|m| {
            ctx.joint(
                &joint.name,
                non_finite_or_malformed(&m),
                format!("<origin> {m}"),
            )
        })?;
        let axis = match &joint.axis {
            Some(a) => numbers::<3>(&a.xyz, "<axis> xyz")
                .map_err(|m| ctx.joint(&joint.name, non_finite_or_malformed(&m), m))?,
            None => [1.0, 0.0, 0.0],
        };
        let axis = Vector3::from(axis);
        let norm = axis.norm();
        if norm < 1e-12 {
            return Err(ctx.joint(
                &joint.name,
                UrdfProblem::ZeroAxis,
                format!("<axis xyz=\"{} {} {}\"> is zero", axis.x, axis.y, axis.z),
            ));
        }
        let align = z_to(&Unit::new_normalize(axis));
        // The joint's origin in the frame of the chain link (or base) its parent hangs from.
        let (pr, pp) = pose_in_owner[parent];
        let (r_o, p_o) = (pr * r, pr * p + pp);
        let limits = limits_of(joint, &ctx)?;
        joints.push(UrdfJoint {
            name: joint.name.clone(),
            link: joint.child.link.clone(),
            continuous: joint.joint_type == "continuous",
            rotation: prev_align.inverse() * r_o * align,
            translation: prev_align.inverse() * p_o,
            limits,
            to_urdf_frame: align,
        });
        prev_align = align;
    }
    // Lumped inertias, in our frames.
    let mut bodies: Vec<Vec<Body>> = vec![Vec::new(); n];
    let mut lumped: Vec<Vec<String>> = vec![Vec::new(); n];
    let mut collision: Vec<Vec<CollisionShape>> = vec![Vec::new(); n];
    for (l, link) in robot.links.iter().enumerate() {
        let Some(i) = owner[l] else { continue };
        if parent_joint[l].is_some_and(|j| chain_index.contains_key(&j)) {
            lumped[i].insert(0, link.name.clone());
        } else {
            lumped[i].push(link.name.clone());
        }
        for (k, c) in link.collisions.iter().enumerate() {
            let what = format!("<collision> {}", k + 1);
            let bad = |m: String| ctx.link(&link.name, non_finite_or_malformed(&m), m);
            let geometry = geometry_of(c, &what).map_err(bad)?;
            let (rc, pc) =
                origin(c.origin.as_ref()).map_err(|m| bad(format!("{what} <origin> {m}")))?;
            // In the URDF frame of the owning chain link, then in our frame i (Aᵢᵀ).
            let (pr, pp) = pose_in_owner[l];
            let back = joints[i].to_urdf_frame.inverse();
            let rot = back * pr * rc;
            let pos = back * (pr * pc + pp);
            let m = rot.matrix();
            collision[i].push(CollisionShape {
                urdf_link: link.name.clone(),
                rotation: [
                    [m[(0, 0)], m[(0, 1)], m[(0, 2)]],
                    [m[(1, 0)], m[(1, 1)], m[(1, 2)]],
                    [m[(2, 0)], m[(2, 1)], m[(2, 2)]],
                ],
                position: [pos.x, pos.y, pos.z],
                geometry,
            });
        }
        let Some(inertial) = &link.inertial else {
            continue;
        };
        let bad = |m: String| {
            ctx.link(
                &link.name,
                non_finite_or_malformed(&m),
                format!("<inertial> {m}"),
            )
        };
        let mass = number(&inertial.mass.value, "<mass> value").map_err(bad)?;
        let f = |t: &str, w: &str| number(t, w).map_err(bad);
        let o = |t: &Option<String>, w: &str| t.as_deref().map_or(Ok(0.0), |t| f(t, w));
        let ine = &inertial.inertia;
        let (ixx, iyy, izz) = (
            f(&ine.ixx, "ixx")?,
            f(&ine.iyy, "iyy")?,
            f(&ine.izz, "izz")?,
        );
        let (ixy, ixz, iyz) = (
            o(&ine.ixy, "ixy")?,
            o(&ine.ixz, "ixz")?,
            o(&ine.iyz, "iyz")?,
        );
        #[rustfmt::skip]
        let tensor = Matrix3::new(
            ixx, ixy, ixz,
            ixy, iyy, iyz,
            ixz, iyz, izz,
        );
        if mass < 0.0 {
            return Err(ctx.link(
                &link.name,
                UrdfProblem::Inertia,
                format!("<mass value=\"{mass}\"> is negative"),
            ));
        }
        // Finite but absurd numbers overflow the dynamics (a 1e308 kg link gives NaN torques).
        if mass > MAX_MASS || tensor.iter().any(|v| v.abs() > MAX_INERTIA) {
            return Err(ctx.link(
                &link.name,
                UrdfProblem::Inertia,
                format!(
                    "<mass value=\"{mass:e}\"> or an <inertia> entry is beyond {MAX_MASS:e} kg / {MAX_INERTIA:e} kg m²: not an arm's link"
                ),
            ));
        }
        if mass > 0.0 {
            check_inertia(mass, &tensor, false)
                .map_err(|m| ctx.link(&link.name, UrdfProblem::Inertia, m))?;
        }
        let (ri, pi) = origin(inertial.origin.as_ref()).map_err(bad)?;
        // In the URDF frame of the owning chain link, then in our frame i (Aᵢᵀ).
        let (pr, pp) = pose_in_owner[l];
        let in_owner = transformed(
            transformed((mass, Vector3::zeros(), tensor), &ri, &pi),
            &pr,
            &pp,
        );
        let ours = transformed(
            in_owner,
            &joints[i].to_urdf_frame.inverse(),
            &Vector3::zeros(),
        );
        bodies[i].push(ours);
    }
    let mut links = Vec::with_capacity(n);
    for i in 0..n {
        let (mass, com, inertia_com) = combined(&bodies[i]);
        let link_name = &joints[i].link;
        if mass <= 0.0 {
            return Err(ctx.link(
                link_name,
                UrdfProblem::NoInertial,
                format!(
                    "moves with joint {:?} but neither it nor anything fixed to it ({}) has an <inertial> with mass: the dynamics would be singular",
                    joints[i].name,
                    lumped[i].join(", ")
                ),
            ));
        }
        check_inertia(mass, &inertia_com, true).map_err(|m| {
            ctx.link(
                link_name,
                UrdfProblem::Inertia,
                format!("with what is fixed to it: {m}"),
            )
        })?;
        links.push(UrdfInertia {
            mass,
            com,
            inertia_com: (inertia_com + inertia_com.transpose()) * 0.5,
        });
    }
    Ok(UrdfChain {
        robot_name: robot.name,
        root: robot.links[root].name.clone(),
        tip: robot.links[tip_link].name.clone(),
        joints,
        links,
        lumped,
        collision,
    })
}

fn limits_of(joint: &XmlJoint, ctx: &Ctx<'_>) -> Result<UrdfLimits, UrdfError> {
    let Some(l) = &joint.limit else {
        return Ok(UrdfLimits::default());
    };
    let num = |t: &Option<String>, w: &str| -> Result<Option<f64>, UrdfError> {
        t.as_deref().map(|t| number(t, w)).transpose().map_err(|m| {
            ctx.joint(
                &joint.name,
                non_finite_or_malformed(&m),
                format!("<limit> {m}"),
            )
        })
    };
    let (lower, upper) = (num(&l.lower, "lower")?, num(&l.upper, "upper")?);
    // `lower == upper` (often both 0, or both absent) is a URDF that did not say: no position
    // limit, as Pinocchio reads it; `lower > upper` is refused.
    let position = match (
        joint.joint_type.as_str(),
        lower.unwrap_or(0.0),
        upper.unwrap_or(0.0),
    ) {
        ("continuous", _, _) => None,
        (_, a, b) if a < b => Some([a, b]),
        (_, a, b) if a == b => None,
        (_, a, b) => {
            return Err(ctx.joint(
                &joint.name,
                UrdfProblem::Malformed,
                format!("<limit lower=\"{a}\" upper=\"{b}\">: lower must not exceed upper"),
            ));
        }
    };
    let positive = |v: Option<f64>, w: &str| -> Result<Option<f64>, UrdfError> {
        match v {
            Some(x) if x < 0.0 => Err(ctx.joint(
                &joint.name,
                UrdfProblem::Malformed,
                format!("<limit {w}=\"{x}\"> must not be negative"),
            )),
            Some(0.0) => Ok(None),
            other => Ok(other),
        }
    };
    Ok(UrdfLimits {
        position,
        velocity: positive(num(&l.velocity, "velocity")?, "velocity")?,
        effort: positive(num(&l.effort, "effort")?, "effort")?,
    })
}
