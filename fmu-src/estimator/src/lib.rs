//! Joint velocity and acceleration estimation for serial-chain arms (pure Rust, no FMI):
//! the decentralised EKF chain of Birjandi, Kühn, Haddadin (IROS 2019), its linear
//! constant-jerk KF, and encoder-only baselines, behind one front, [`JointStateEstimator`].
//!
//! # Notation (paper; `fmu-src/estimator/METHOD.md` §1)
//! - Joint state `x_i = [q_i, q̇_i, q̈_i, q⃛_i]ᵀ` (`q`, `qd`, `qdd`, `qddd`), constant-jerk model
//!   driven by white snap of density `S` (eq. 1); exact discretisation `F = exp(A h)`, `Q(h, S)`
//!   ([`discrete`]).
//! - Kalman notation: `F`, `Q`, `H`, `R`, `P`, `K`, innovation `ν`, `S = H P Hᵀ + R`, `NIS = νᵀS⁻¹ν`.
//!   The linear KFs update in Joseph form ([`kalman::joseph_update`]); the EKF chain by
//!   rank-one downdates `P − ũũᵀ/d` row by row (equal to the Joseph form for the optimal
//!   gain; upper triangle computed and mirrored, so `P` stays exactly symmetric; positive
//!   definiteness is checked by property tests over long random runs), see
//!   [`ekf::JointEkf::update_pattern`].
//! - A serial chain of n revolute joints, `1 ≤ n ≤` [`MAX_JOINTS`], each turning about the z
//!   axis of its own frame: `^{i−1}R_i(q_i) = R₀ Rz(q_i + θ₀)` with a fixed rotation `R₀`
//!   (`Rx(α_{i−1})` in modified DH, see the `kinematics` crate, or any rotation:
//!   [`ekf::FixedRotation`]). Link kinematics: `ω_i`, `ω̇_i` (`omega`, `omega_dot`) in frame
//!   i; `^iX_S` the accelerometer point (eq. 7), `^iX_v = ^ip_{i+1}` the virtual sensor at the
//!   next joint (eq. 4); an accelerometer measures specific force `a − g` in its axes, plus a
//!   bias `b` (eq. 8).
//! - EKF chain ([`ekf`]): joints processed 1 → n, each a 4-state EKF (+ 3 random-walk bias
//!   states by default) with measurement `[q_i; ^Sa_i(q_i, q̇_i, q̈_i) + b_i]` (eqs. 2, 3, 3b, 3c,
//!   8); neighbours exchange only a [`ekf::LinkMessage`] `(ω, ω̇, a_v)` (eq. 4).
//! - Full-chain EKF ([`ekf_full`], `ekf_full`, issue 13): one filter over
//!   `x = [x_1ᵀ, …, x_nᵀ, b_1ᵀ, …, b_nᵀ]ᵀ` (`7n` states), every encoder and every accelerometer
//!   axis each step, `h(x) = [q_i; ^Sa_i(q_{1..i}, q̇_{1..i}, q̈_{1..i}) + b_i]` by the model-based
//!   recursion of eqs. 3, 3b, 3c, 4, 8 from the base, with its exact Jacobian (forward mode);
//!   `METHOD.md` §12.
//!
//! # Invariants
//! - No `unsafe`; no FMI, no I/O, no logging: events are returned in [`Estimate::flags`] and
//!   [`Estimate::counters`].
//! - The joint count n is a run-time value, fixed at construction: every per-joint vector
//!   (configuration, filters, measurement, estimate) is sized to n there, validated with an
//!   error naming the field. [`JointStateEstimator::step`] allocates nothing (checked by
//!   `tests/no_alloc.rs` for n = 2, 3, 7 and 12); the per-joint maths is fixed-size nalgebra (the
//!   7-state filter, 3×3 link algebra); `F`, `Q` are recomputed only when `h` changes.
//! - Outputs are always finite: non-finite readings skip their update, non-finite internal
//!   values re-initialise the joint.
#![forbid(unsafe_code)]
#![deny(missing_docs)]

/// The largest joint count n an estimator accepts (the smallest is 1).
pub const MAX_JOINTS: usize = 12;

pub mod baselines;
pub mod calibration;
pub mod config;
pub mod discrete;
pub mod ekf;
pub mod ekf_full;
pub mod fault;
mod front;
pub mod kalman;
pub mod smoother;

pub use calibration::{
    CalibratedSensor, CalibrationError, CalibrationFile, CalibrationOptions, CalibrationSample,
    ExcitationGeometry, FeatureFilter, LinkSample, SensorCalibration, SensorCalibrator,
    SensorParameters,
};
pub use config::{
    ChainSpec, ConfigError, EstimatorConfig, EstimatorKind, InitialStd, MAX_SMOOTHER_LAG,
    ParseNameError,
};
pub use ekf::{FixedRotation, LinkGeometry, LinkKinematics, LinkMessage};
pub use fault::FaultDetectionConfig;
pub use front::{
    Estimate, EventCounters, JointFlags, JointStateEstimator, Measurement, SMOOTHER_MIN_STEP,
    SmoothedEstimate, StepFlags,
};
pub use kinematics::RobotPreset;
