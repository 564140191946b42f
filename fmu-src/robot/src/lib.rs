//! qddot's robot descriptions.
//!
//! - [`urdf`] reads a URDF and extracts the serial chain from its root to a tip link: n
//!   revolute joints, each a fixed placement and a rotation about its own z axis, with the
//!   inertia of everything off the chain lumped into the chain link it hangs from.
//! - [`model`] is what the FMUs receive: the chain, the joints' drive parameters and limits,
//!   the sensors' layout ([`RobotModel`], `resources/robot.json`).
#![forbid(unsafe_code)]

pub mod model;
pub mod resources;
pub mod urdf;

pub use model::{JointParams, Limits, RobotError, RobotModel};

pub use urdf::{UrdfChain, UrdfError, UrdfProblem, parse_chain};
