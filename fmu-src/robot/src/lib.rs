//! qddot's robot descriptions.
//!
//! - [`urdf`] reads a URDF and extracts the serial chain from its root to a tip link: n
//!   revolute joints, each a fixed placement and a rotation about its own z axis, with the
//!   inertia of everything off the chain lumped into the chain link it hangs from.
//! - [`model`] is what the FMUs receive: the chain, the joints' drive parameters and limits,
//!   the sensors' layout ([`RobotModel`], `resources/robot.json`), built from a URDF
//!   ([`RobotModel::from_urdf`]) or a preset's chain ([`RobotModel::from_chain`]).
//! - [`collision`]: a link's collision geometry from the URDF's `<collision>` (boxes,
//!   cylinders, spheres; meshes recorded) and the signed distance to it.
//! - [`mesh`]: STL collision meshes (resolving `package://` and relative filenames, reading
//!   binary and ASCII STL, signed distance to a triangle mesh).
//! - [`files`] reads the joints file and the layout file (JSON or TOML): what a URDF does
//!   not say, over the defaults derived from the robot.
#![forbid(unsafe_code)]

pub mod collision;
pub mod files;
pub mod mesh;
pub mod model;
pub mod resources;
pub mod urdf;

pub use collision::{CollisionShape, Geometry};
pub use files::{JointOverrides, JointsFile, LayoutFile};
pub use model::{JointParams, Limits, RobotError, RobotModel};

pub use urdf::{UrdfChain, UrdfError, UrdfProblem, parse_chain};
