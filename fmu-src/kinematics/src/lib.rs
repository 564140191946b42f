//! Serial-chain kinematics and rigid-body dynamics for revolute arms (pure Rust, no FMI).
//!
//! # Notation (fixed for the whole project; see `shared/docs/method.md`)
//! - Modified (Craig) DH: frame i relative to frame i−1 is `Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i)`,
//!   with `θ_i = q_i + theta_offset_i`. So `^{i−1}R_i = Rx(α_{i−1}) Rz(θ_i)` and
//!   `^{i−1}p_i = [a_{i−1}, −d_i sin α_{i−1}, d_i cos α_{i−1}]ᵀ`.
//! - Joint i turns about the local z axis of frame i; link i is fixed to frame i.
//! - ω_i, ω̇_i (`omega`, `omega_dot`): angular velocity / acceleration of link i, in frame i.
//! - Gravity `g_w = [0, 0, −9.81]ᵀ` in the base frame 0. An accelerometer measures the specific
//!   force `a − g` in its own axes.
//! - A sensor mounted on a link is described by the paper's four DH-style parameters
//!   (d_S, θ_S, r_S, α_S) (paper eq. 7): `^iX_S = [r_S, −d_S sin α_S, d_S cos α_S]ᵀ`,
//!   `^iR_S = Rx(α_S) Rz(θ_S)`.
//!
//! Algorithms are free functions over an immutable [`Chain`] and a reusable [`Workspace`]
//! (Pinocchio's shape); nothing allocates per call.
#![forbid(unsafe_code)]
