//! Serial-chain kinematics and rigid-body dynamics for revolute arms of any joint count n
//! (1 ≤ n ≤ [`MAX_JOINTS`]; pure Rust, no FMI).
//!
//! # Notation (fixed for the whole project; see `fmu-src/estimator/METHOD.md` §1)
//! - A [`Chain`] of n joints; joint i turns about the local z axis of frame i; link i is fixed to
//!   frame i. How frame i sits in frame i−1 is its [`JointFrame`], either
//!   - modified (Craig) DH ([`JointFrame::Dh`]): frame i relative to frame i−1 is
//!     `Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`, with `θ_i = q_i + theta_offset_i`. So
//!     `^{i−1}R_i = Rx(α_{i−1}) Rz(θ_i)` and
//!     `^{i−1}p_i = [a_{i−1}, −d_i sin α_{i−1}, d_i cos α_{i−1}]ᵀ`; or
//!   - a placement ([`JointFrame::Placement`], what a URDF gives): a fixed pose `(R_i, p_i)` of
//!     frame i in frame i−1 at `q_i = 0`, then the joint's rotation: `^{i−1}R_i = R_i Rz(q_i)`,
//!     `^{i−1}p_i = p_i`.
//!
//!   Both read `^{i−1}R_i = F_i Rz(θ_i)` with the fixed rotation `F_i`
//!   ([`JointFrame::fixed_rotation`]: `Rx(α_{i−1})` or `R_i`) and `θ_i = q_i + θ₀`
//!   ([`JointFrame::theta_offset`]: the DH offset, or 0).
//! - ω_i, ω̇_i (`omega`, `omega_dot`): angular velocity / acceleration of link i, in frame i.
//! - Gravity `g_w = [0, 0, −9.81]ᵀ` in the base frame 0. An accelerometer measures the specific
//!   force `a − g` in its own axes.
//! - A sensor mounted on a link is described by the paper's four DH-style parameters
//!   (d_S, θ_S, r_S, α_S) (paper eq. 7): `^iX_S = [r_S, −d_S sin α_S, d_S cos α_S]ᵀ`,
//!   `^iR_S = Rx(α_S) Rz(θ_S)`.
//!
//! Algorithms are free functions over an immutable [`Chain`] and a reusable [`Workspace`]
//! (Pinocchio's shape): the workspace is sized once for the chain's n ([`Workspace::for_chain`])
//! and nothing allocates per call. Joint vectors are passed as anything that reads as a slice of
//! n numbers (`&[f64]`, `Vec<f64>`, `DVector<f64>`, `[f64; n]`: `AsRef<[f64]>`); results (`τ`,
//! `q̈`, `M`) are returned by reference into the workspace. A joint vector of another length is
//! a panic (a programming error, as an index out of bounds).
//!
//! # What is here
//! | function | computes | reference |
//! |---|---|---|
//! | [`forward_kinematics`] | `^0R_i`, `^0p_i`, ω_i, ω̇_i, origin velocity and acceleration (no gravity) | paper eqs. 3b, 3c |
//! | [`specific_force`] | `^S a = ^SR_i (^ia_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g)` | paper eqs. 3, 5, 7 |
//! | [`rnea`] | `τ = M(q) q̈ + C(q, q̇) q̇ + g(q)`, link side | Newton–Euler (Craig ch. 6) |
//! | [`aba`] | `q̈ = (M + [diag B])⁻¹ (τ − C q̇ − g)` | Featherstone, *RBDA* 2008, table 7.1 |
//! | [`mass_matrix`] | `M(q)` (CRBA) | Featherstone table 6.2 |
//! | [`gravity_torque`], [`coriolis_and_gravity`] | `g(q)`, `C q̇ + g` | via RNEA |
//! | [`kinetic_energy`], [`potential_energy`] | `T = ½ q̇ᵀ M q̇`, `V = −Σ m_i gᵀ ^0c_i` | |
//! | [`presets`] | Table I arm (LWR4+-like), Franka Emika Panda (7 joints, modified DH), joint limits; [`RobotPreset`] names them | `fmu-src/plant/MODEL.md` §2 |
//! | [`sin_cos_by_angle_addition`], [`sin_cos_of_sum`] | `sin`, `cos` of an angle moved by a small step, from the last ones (one accuracy bound, `2⁻⁵²`) | angle-addition formulas, Taylor series |
//! | [`ChainDynamics`] | a chain bound to its workspace: ABA without the per-call cache checks, and an ABA that fills the links' motion but not their base poses | for simulation loops (the plant) |
//!
//! Internally ABA and CRBA use spatial (Plücker) vectors with the angular part first,
//! `[ω; v]`, `[n; f]`, at each link frame's origin, in that frame's axes.
//!
//! Rotor inertia `B` (Pinocchio's "armature") is *not* in [`rnea`] or [`mass_matrix`]: they are the
//! link side of the flexible-joint model. [`aba`] adds it to each joint's `D_i` when asked, which is
//! the rigid-joint limit `(M + B) q̈ + C q̇ + g = τ`.
//!
//! # Example
//! ```
//! use kinematics::{Workspace, aba, forward_kinematics, presets, rnea, specific_force, SensorPose};
//!
//! let arm = presets::panda();
//! arm.validate()?;
//! let mut ws = Workspace::for_chain(&arm);
//! let q = [0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8];
//! let qd = vec![0.2; 7];
//! let qdd = nalgebra::DVector::from_element(7, -0.5);
//! let tau = rnea(&arm, &mut ws, &q, &qd, &qdd).to_vec();
//! let back = aba(&arm, &mut ws, &q, &qd, &tau, false);
//! assert!(back.iter().all(|a| (a + 0.5).abs() < 1e-9));
//! // At rest an accelerometer reads g = 9.81 m/s² in magnitude, whatever its pose.
//! forward_kinematics(&arm, &mut ws, &q, &[0.0; 7], &[0.0; 7]);
//! let pose = SensorPose { d: 0.05, theta: 0.3, r: 0.08, alpha: 1.0 };
//! assert!((specific_force(&arm, &ws, 3, &pose).norm() - 9.81).abs() < 1e-12);
//! // The same arm with its joints written as placements has the same dynamics.
//! let placed = arm.to_placements();
//! let again = aba(&placed, &mut ws, &q, &qd, &tau, false);
//! assert!(again.iter().all(|a| (a + 0.5).abs() < 1e-9));
//! # Ok::<(), kinematics::KinematicsError>(())
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]

mod algorithms;
mod angle;
mod dynamics;
mod model;
pub mod presets;
mod spatial;
mod workspace;

pub use algorithms::{
    aba, coriolis_and_gravity, forward_kinematics, gravity_torque, kinetic_energy, mass_matrix,
    potential_energy, rnea, sensor_position, specific_force,
};
pub use angle::{angle_addition_max_step, sin_cos_by_angle_addition, sin_cos_of_sum};
pub use dynamics::ChainDynamics;
pub use model::{
    Chain, DhJoint, GRAVITY, JointFrame, LinkInertia, MAX_JOINTS, SensorPose, SensorPoseDerivatives,
};
pub use presets::{JointLimits, RobotPreset, UnknownRobotPreset};
pub use workspace::{LinkMotion, Workspace};

/// Errors of the chain model.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum KinematicsError {
    /// The chain has no joint, or more than [`MAX_JOINTS`].
    #[error("a chain has 1 to {max} joints, not {n}", max = MAX_JOINTS)]
    JointCount {
        /// The number of joints.
        n: usize,
    },
    /// A per-joint vector of the chain does not have one entry per joint.
    #[error("the chain has {n} joints but {len} {what}")]
    LengthMismatch {
        /// Which vector: `links` or `rotor_inertia`.
        what: &'static str,
        /// Its length.
        len: usize,
        /// The number of joints.
        n: usize,
    },
    /// A placement's rotation is not a rotation (not orthonormal, or a reflection).
    #[error("joint {joint}: the placement's rotation is not a rotation matrix")]
    NotARotation {
        /// 0-based joint index.
        joint: usize,
    },
    /// A parameter is NaN or infinite.
    #[error("{what} {index} is not finite")]
    NonFinite {
        /// Which kind of parameter.
        what: &'static str,
        /// 0-based joint / link index.
        index: usize,
    },
    /// A link mass is zero or negative.
    #[error("link {link}: mass {mass} kg is not positive")]
    NonPositiveMass {
        /// 0-based link index.
        link: usize,
        /// The offending mass.
        mass: f64,
    },
    /// A link inertia tensor is not symmetric.
    #[error("link {link}: inertia tensor is not symmetric")]
    InertiaNotSymmetric {
        /// 0-based link index.
        link: usize,
    },
    /// A link inertia tensor is not positive definite.
    #[error("link {link}: inertia tensor is not positive definite")]
    InertiaNotPositiveDefinite {
        /// 0-based link index.
        link: usize,
    },
    /// The principal moments violate the triangle inequality (no real body has them).
    #[error("link {link}: principal moments of inertia violate the triangle inequality")]
    TriangleInequality {
        /// 0-based link index.
        link: usize,
    },
    /// A rotor inertia is negative.
    #[error("joint {joint}: rotor inertia {value} kg m^2 is negative")]
    NegativeRotorInertia {
        /// 0-based joint index.
        joint: usize,
        /// The offending value.
        value: f64,
    },
}
