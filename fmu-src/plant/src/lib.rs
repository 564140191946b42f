//! Simulated flexible-joint arm with its sensors (pure Rust, no FMI), for any serial chain of
//! n = 1 to 12 revolute joints ([`kinematics::Chain`]): the Table I arm (the default, 7 joints),
//! the Panda, or a custom chain ([`PlantConfig::for_custom_robot`]; `MODEL.md` §2.5).
//!
//! # Model (Spong's reduced flexible-joint model; `fmu-src/plant/MODEL.md` §1)
//! ```text
//! link side:   M(q) q̈ + C(q, q̇) q̇ + g(q) = τ_J + τ_ext
//! motor side:  B θ̈ + τ_J + τ_f(θ̇) = τ_m
//! joint:       τ_J = K (θ − q) + D (θ̇ − q̇)
//! friction:    τ_f(θ̇) = F_v θ̇ + F_c tanh(θ̇ / v_s)
//! controller:  τ_m = Kp (θ_d − θ) + Kd (θ̇_d − θ̇) + τ_J,d [+ B q̈_d] [+ τ_f(q̇_d)],
//!              θ_d = q_d + K⁻¹ τ_J,d,  θ̇_d = q̇_d,
//!              τ_J,d = g(q_d) (gravity compensation) or RNEA(q_d, q̇_d, q̈_d)
//! ```
//! `q` link position, `θ` motor position (reflected through the gear), `B` the reflected rotor
//! inertia (the chain's `rotor_inertia`), `K`, `D` joint stiffness and damping, each a vector of
//! n entries (joint 1..n; [`JointVector`], a `DVector`). The link side is
//! solved by the articulated-body algorithm ([`kinematics::aba`], no rotor); the rigid limit
//! `K → ∞` is `(M + B) q̈ + C q̇ + g = τ_m − τ_f` (`aba(.., with_rotor = true)`).
//!
//! # Integration
//! The state is integrated on the grid of internal steps `t_0 + k h` (1 µs ≤ h ≤ 0.1 ms, default
//! 0.1 ms): a communication step of any length takes the whole internal steps between the ticks
//! it passes and shorter pieces where it begins or ends between ticks (a step of `m h` is
//! exactly `m` internal steps; [`Plant::step`], `MODEL.md` §3.3); inputs are held over the
//! communication step; time is `t_0 + k h + r`. Sensors' filters run at the internal rate, on
//! the ticks; sensors are sampled at the end of each communication step (between ticks, the
//! filtered ones hold their last tick's sample).
//! Three schemes ([`Integrator`]); the default is velocity Verlet with a velocity predictor
//! (one ABA per step, second order). Measured (`cargo run --release -p plant --example
//! explore`; 2 s of the default multi-sine, ideal sensors, against RK4 at h = 10 µs; h = 0.1 ms):
//!
//! | K = 1e4 Nm/rad     | max abs q error | q̈ error    | τ_J error | relative cost |
//! |--------------------|-----------|------------|-----------|---------------|
//! | symplectic Euler   | 2.7e-5 rad | 0.40 rad/s² | 2.5e-3 Nm | 1 |
//! | velocity Verlet    | 2.6e-7 rad | 0.19 rad/s² | 4.3e-5 Nm | 1 |
//! | RK4                | 3.3e-10 rad | 0.015 rad/s² | 3.5e-6 Nm | ≈ 3.1 |
//!
//! (measured before the Table I link 7 got its 0.5 kg tool: the q̈ error was the phase error of
//! the then ≈ 1 kHz wrist elastic mode, now ≈ 300 Hz; at K = 3e4 the figures are alike). Energy with controller, friction and damping off (the arm falls and swings for
//! 10 s, peak kinetic energy 82 J): max |E − E₀| = 0.22 J (symplectic Euler, which is not
//! symplectic here: M depends on q), 2.1e-3 J (velocity Verlet), 3.3e-5 J (RK4). Velocity
//! Verlet costs what symplectic Euler costs and is 100× more accurate; RK4 would cut the
//! real-time factor by three. [`PlantConfig::validate`] rejects an internal step too large for
//! a joint's elastic mode or damping rate ([`PlantError::UnstableStep`]); the defaults pass
//! from K = 3e3 to 3e4 at 0.1 ms.
//!
//! # Speed
//! Per 1 ms communication step of the default study (10 internal steps), 2-core VM shared
//! with other builds (load ≈ 1.5–3.5), December 2026:
//! - co-simulation, `./target/release/harness pack && ./target/release/harness bench-demo
//!   --no-pack`: plant `doStep` 7.3–7.5 µs at load ≈ 3.5 (9.0 µs before the speed work of
//!   issue 6, at load ≈ 0.6);
//! - `cargo bench -p plant --bench plant` (multi-sine sampling, ≈ 0.45 µs, included): every
//!   sensor on 7.4–7.7 µs (real-time factor ≈ 130) against 9.3 µs for the code before, both
//!   benches run alternately in the same minutes; the interleaved A/B at the bench's end:
//!   7.3 µs against 8.8 µs for `Plant::step_reference` (the test oracle, cargo feature
//!   `reference`) on the same kinematics, ideal sensors
//!   5.9 µs, symplectic Euler 7.5 µs, RK4 19.9 µs, K = 3e4 7.3 µs. Criterion's own figures
//!   swing by ±20 % with the load.
//!
//! Where a communication step goes (`perf record` on the bench): 11 ABAs (one per internal
//! step, one more after each `set_inputs` since the rates at the state depend on the inputs)
//! ≈ 50 %; 224 Gaussian draws (ChaCha8 + ziggurat) ≈ 12 %; the friction's 77 `tanh`
//! (branch-free, vectorised over the joints, `src/tanh.rs`) ≈ 9 %; the sensors' specific
//! forces, voltages and filters ≈ 10 %; the feed-forward RNEA ≈ 3 %. What made the step
//! faster, with the model, integrator, internal step and random draws unchanged
//! (`tests/optimised_step.rs` runs both steps on seeded studies: within 1e-10 relative):
//! - the ABA on a [`kinematics::ChainDynamics`]: no per-call cache checks, no base poses (the
//!   sensors take gravity in the link frame from the recursion), the joint rotations carried
//!   by angle addition between exact ones (every 64 internal steps and at each step's end),
//!   and the refresh after `set_inputs` (same positions) reusing the last ABA's articulated
//!   inertias bit for bit;
//! - the friction's `tanh` inline and branch-free (bit for bit ±1 where it saturates);
//! - the temperature's sine by angle addition, the voltage constants precomputed, the
//!   divergence snapshot without copying the random streams.
//!
//! # Sensors (paper Section IV)
//! - Motor encoder, 16 bit over 2π (1 LSB = 2π/2¹⁶ = 9.59e-5 rad): first-order 300 Hz low-pass
//!   (exact discretisation), Gaussian noise σ = 3 LSB (the paper's "three bits"), quantisation,
//!   saturation, in that order.
//! - Joint torque sensor `τ_J + n`, `σ_τ` = 0.05 Nm \[unverified\]; measured link position
//!   `q_meas = θ_meas − τ_J,meas / K` (paper eq. 9).
//! - One ADXL326 per link at a pose in the paper's DH form ([`kinematics::SensorPose`], eq. 7):
//!   specific force `a − g` in sensor axes (paper eq. 10) → volts
//!   `1.5 V + 0.057 V/g (1 + 1e-4/°C (T − 25)) a + 1 mg/°C (T − 25) + b` + white noise
//!   (300/300/350 µg/√Hz, one-sided, σ = N √(f_s/2) per internal sample) → second-order 300 Hz
//!   Butterworth (bilinear, pre-warped) → ±16 g saturation → read back as m/s² with the nominal
//!   57 mV/g and 1.5 V. Temperature `T(t) = 25 + 25 sin(t/2)` °C (paper eq. 11), not measured.
//!   The true mounting differs from the nominal one by a few mm and degrees; both are exposed in
//!   [`SensorTruth`].
//! - Optionally ([`GyroConfig`], off by default) a Bosch BMI088-class rate gyro per link in the
//!   accelerometer's frame: `^SR_i ω_i` + seeded zero-rate offset, bias random walk,
//!   temperature drift, white noise → second-order low-pass → saturation (`MODEL.md` §4.6).
//! - Per-link sensor faults ([`FaultConfig`]: stuck, bias step, dropout, noise burst on the
//!   accelerometer or the gyro; `MODEL.md` §4.7).
//!
//! Every effect is switchable in [`PlantConfig`]; every random source is a ChaCha8 stream of
//! the one seed. [`Plant::step`] and [`Plant::set_inputs`] allocate nothing: every buffer is
//! sized for the robot's n in [`Plant::new`] (`tests/no_alloc.rs`).
//!
//! ```
//! use plant::{Plant, PlantConfig, PlantInputs};
//! let mut p = Plant::new(PlantConfig::default()).unwrap();
//! let q0 = p.outputs().q.clone();
//! p.set_inputs(&PlantInputs::at_rest(&q0)).unwrap();
//! p.step(1e-3).unwrap();
//! assert!((p.outputs().time - 1e-3).abs() < 1e-15);
//! assert!((&p.outputs().q - &q0).amax() < 1e-9); // at rest in equilibrium
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod config;
mod filters;
mod plant;
mod tanh;

pub use config::{
    AccelerometerConfig, AxisValues, ControllerConfig, DEFAULT_GYRO_RANDOM_WALK, DEFAULT_INITIAL_Q,
    Damping, EncoderConfig, FaultConfig, FaultKind, FaultSensor, Feedforward, FrictionConfig,
    GyroConfig, Integrator, JointConfig, MAX_INTERNAL_STEP, MIN_INTERNAL_STEP, PlantConfig,
    REFERENCE_TEMPERATURE, Robot, RobotParameters, STANDARD_GRAVITY, TemperatureConfig,
    TorqueSensorConfig, default_nominal_poses, default_true_poses,
};
pub use filters::{Butterworth2, FirstOrderLowPass};
pub use plant::{
    Energy, GRID_SNAP, JointVector, MAX_STEPS_PER_CALL, Plant, PlantInputs, PlantOutputs,
    PlantState, SensorTruth,
};

/// Errors of the plant. Every variant names what was wrong.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum PlantError {
    /// A configuration value is out of its domain.
    #[error("invalid plant parameter `{parameter}` = {value}: {reason}")]
    InvalidParameter {
        /// Path of the parameter, e.g. `joint.stiffness[2]`.
        parameter: String,
        /// The offending value (NaN where the item is not a number).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A per-joint (or per-link) parameter does not have one entry per joint of the robot.
    #[error("plant parameter `{parameter}` has {len} entries; the robot has {n} joints")]
    WrongLength {
        /// Path of the parameter, e.g. `joint.stiffness`.
        parameter: String,
        /// Its number of entries.
        len: usize,
        /// The robot's number of joints.
        n: usize,
    },
    /// The robot model is invalid (zero mass, non-SPD inertia …).
    #[error("invalid robot model: {0}")]
    Robot(#[from] kinematics::KinematicsError),
    /// An input does not have one entry per joint; the previous inputs are kept.
    #[error("input `{input}` has {len} entries; the robot has {n} joints; inputs unchanged")]
    InputLength {
        /// Input name: `q_d`, `qd_d`, `qdd_d` or `tau_ext`.
        input: &'static str,
        /// Its number of entries.
        len: usize,
        /// The robot's number of joints.
        n: usize,
    },
    /// An input is NaN or infinite; the previous inputs are kept.
    #[error("input `{input}[{joint}]` = {value} is not finite; inputs unchanged")]
    NonFiniteInput {
        /// Input name: `q_d`, `qd_d`, `qdd_d` or `tau_ext`.
        input: &'static str,
        /// 0-based joint index.
        joint: usize,
        /// The offending value.
        value: f64,
    },
    /// The internal step is too large for an elastic mode or damping rate of the configuration
    /// (explicit integration would blow up).
    #[error(
        "internal step {h} s too large for joint {joint}: h·ω = {h_omega:.3} (limit {omega_limit}), \
         h·c = {h_damping:.3} (limit {damping_limit}); reduce internal_step, stiffness or damping"
    )]
    UnstableStep {
        /// The internal step.
        h: f64,
        /// 1-based joint number.
        joint: usize,
        /// `h ω` of the joint's elastic mode.
        h_omega: f64,
        /// Largest `h ω` accepted by the integrator.
        omega_limit: f64,
        /// `h c` of the joint's fastest damping rate.
        h_damping: f64,
        /// Largest `h c` accepted by the integrator.
        damping_limit: f64,
    },
    /// A communication step the plant cannot take.
    #[error("communication step {h} s (internal step {internal_step} s) {reason}")]
    InvalidStep {
        /// The requested step.
        h: f64,
        /// The internal step.
        internal_step: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The state became non-finite; the state at the start of the step was restored.
    #[error("simulation diverged before t = {time} s; state restored to t = {restored} s")]
    Diverged {
        /// Time at which divergence was detected.
        time: f64,
        /// Time of the restored state.
        restored: f64,
    },
}
