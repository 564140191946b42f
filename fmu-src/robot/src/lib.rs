//! qddot's robot descriptions.
//!
//! - [`urdf`] reads a URDF and extracts the serial chain from its root to a tip link: n
//!   revolute joints, each a fixed placement and a rotation about its own z axis, with the
//!   inertia of everything off the chain lumped into the chain link it hangs from.
#![forbid(unsafe_code)]

pub mod urdf;

pub use urdf::{UrdfChain, UrdfError, UrdfProblem, parse_chain};
