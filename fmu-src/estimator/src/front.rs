//! The common front: one [`JointStateEstimator`] runs the configured [`EstimatorKind`] on all
//! n joints of its chain, checks inputs, tracks invalid-sample streaks and divergence, and fills
//! an [`Estimate`] without allocating (every per-joint vector is sized to n at construction).

// Numerical code indexes several parallel per-joint / per-state arrays with one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::MAX_JOINTS;
use crate::baselines::{
    BackwardDifference, FdButterworth, JointDerivatives, Levant, SavitzkyGolay, impulse_noise_gains,
};
use crate::config::{ConfigError, EstimatorConfig, EstimatorKind};
use crate::discrete::DiscreteModel;
use crate::ekf::{
    EkfChain, EkfChainParams, GyroParams, JointReport, LinkGeometry, LinkKinematics, SensorValidity,
};
use crate::ekf_full::{EkfFull, EkfFullParams, FullLink};
use crate::fault::{Change, FaultMonitor, Observation, SensorMonitor};
use crate::kalman::{ConstantAccelerationKf, ConstantJerkKf, IntegratorKf};
use crate::smoother::RtsSmoother;

/// One step's sensor readings, joints 1..n (both vectors of length n: a caller keeps one
/// [`Measurement::zeros`] and overwrites it each step).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Joint encoder readings `q_1..q_n` \[rad\]; NaN/∞ = invalid this step.
    pub q_meas: Vec<f64>,
    /// Link accelerometer readings, sensor axes \[m/s²\]; any non-finite axis = invalid.
    pub acc: Vec<Vector3<f64>>,
}

impl Measurement {
    /// All-zero readings of `n` joints.
    #[must_use]
    pub fn zeros(n: usize) -> Self {
        Self {
            q_meas: vec![0.0; n],
            acc: vec![Vector3::zeros(); n],
        }
    }
}

/// Per-joint status bits of one step. Streak bits let a caller log "once per streak".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct JointFlags(pub u16);

impl JointFlags {
    /// The encoder reading was non-finite: its update was skipped.
    pub const ENCODER_INVALID: Self = Self(1 << 0);
    /// The accelerometer reading was non-finite: its update was skipped (EKF only).
    pub const ACCEL_INVALID: Self = Self(1 << 1);
    /// First invalid encoder sample after valid ones.
    pub const ENCODER_STREAK_START: Self = Self(1 << 2);
    /// First valid encoder sample after an invalid streak.
    pub const ENCODER_STREAK_END: Self = Self(1 << 3);
    /// First invalid accelerometer sample after valid ones (EKF only).
    pub const ACCEL_STREAK_START: Self = Self(1 << 4);
    /// First valid accelerometer sample after an invalid streak (EKF only).
    pub const ACCEL_STREAK_END: Self = Self(1 << 5);
    /// The NIS test declared divergence: the joint was re-initialised from the measurement.
    pub const DIVERGENCE_RESET: Self = Self(1 << 6);
    /// A non-finite internal value appeared: the joint was re-initialised.
    pub const NUMERIC_RESET: Self = Self(1 << 7);
    /// The update was rejected (singular innovation covariance); the prediction was kept.
    pub const UPDATE_REJECTED: Self = Self(1 << 8);
    /// The virtual sensor handed downstream was model-based (EKF only).
    pub const VIRTUAL_SENSOR_FROM_MODEL: Self = Self(1 << 9);
    /// No valid encoder sample has been seen yet for this joint: outputs are placeholders.
    pub const NOT_INITIALISED: Self = Self(1 << 10);
    /// Fault detection declared this link's accelerometer faulty in this step: it is not used
    /// from the next step on (`Estimate::sensor_ok`).
    pub const ACCEL_FAULT: Self = Self(1 << 11);
    /// This link's accelerometer behaved for the recovery time: used again from the next step.
    pub const ACCEL_RECOVERED: Self = Self(1 << 12);
    /// As `ACCEL_FAULT`, for the link's gyro (`Estimate::gyro_ok`).
    pub const GYRO_FAULT: Self = Self(1 << 13);
    /// As `ACCEL_RECOVERED`, for the link's gyro.
    pub const GYRO_RECOVERED: Self = Self(1 << 14);

    /// Whether every bit of `other` is set.
    #[must_use]
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }

    /// Set the bits of `other`.
    pub fn insert(&mut self, other: Self) {
        self.0 |= other.0;
    }
}

/// Status bits of the whole step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct StepFlags(pub u8);

impl StepFlags {
    /// This step initialised the estimator from the measurement (the first step).
    pub const INITIALISED: Self = Self(1 << 0);
    /// `h` was not finite and positive: the step was ignored, the previous estimate returned.
    pub const INVALID_STEP: Self = Self(1 << 1);

    /// Whether every bit of `other` is set.
    #[must_use]
    pub const fn contains(self, other: Self) -> bool {
        self.0 & other.0 == other.0
    }
}

/// Cumulative event counters since construction (per joint, 1..n).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct EventCounters {
    /// Invalid encoder samples.
    pub encoder_invalid: Vec<u64>,
    /// Invalid accelerometer samples (EKF only).
    pub accel_invalid: Vec<u64>,
    /// Invalid-encoder streaks started.
    pub encoder_streaks: Vec<u32>,
    /// Invalid-accelerometer streaks started (EKF only).
    pub accel_streaks: Vec<u32>,
    /// Re-initialisations after a failed NIS test.
    pub divergence_resets: Vec<u32>,
    /// Re-initialisations after a non-finite internal value.
    pub numeric_resets: Vec<u32>,
    /// Rejected updates.
    pub rejected_updates: Vec<u32>,
    /// Steps ignored for an invalid `h`.
    pub invalid_steps: u64,
}

impl EventCounters {
    /// All counters of `n` joints at zero.
    #[must_use]
    pub fn zeros(n: usize) -> Self {
        Self {
            encoder_invalid: vec![0; n],
            accel_invalid: vec![0; n],
            encoder_streaks: vec![0; n],
            accel_streaks: vec![0; n],
            divergence_resets: vec![0; n],
            numeric_resets: vec![0; n],
            rejected_updates: vec![0; n],
            invalid_steps: 0,
        }
    }
}

/// The estimator output of one step, joints 1..n (every vector of length n).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// `q` \[rad\].
    pub q: Vec<f64>,
    /// `q̇` \[rad/s\].
    pub qd: Vec<f64>,
    /// `q̈` \[rad/s²\].
    pub qdd: Vec<f64>,
    /// Standard deviation of `q`: from `P` for the Kalman filters, the white-noise gain of the
    /// linear filter times `σ_q` for `fd`, `fd_butterworth`, `savitzky_golay` (noise only, no lag
    /// error); 0 (unknown) for `levant`.
    pub q_std: Vec<f64>,
    /// Standard deviation of `q̇` (as `q_std`).
    pub qd_std: Vec<f64>,
    /// Standard deviation of `q̈` (as `q_std`).
    pub qdd_std: Vec<f64>,
    /// Accelerometer bias, sensor axes \[m/s²\] (estimated with bias states, else nominal;
    /// zero for the encoder-only estimators).
    pub bias: Vec<Vector3<f64>>,
    /// NIS of the joint's update in this step (0 without one; Kalman filters only).
    pub nis: Vec<f64>,
    /// Per-joint status bits of this step.
    pub flags: Vec<JointFlags>,
    /// Status bits of the step.
    pub step_flags: StepFlags,
    /// Cumulative counters.
    pub counters: EventCounters,
    /// Per link: its accelerometer is in use (false: fault detection isolated it; always true
    /// without fault detection).
    pub sensor_ok: Vec<bool>,
    /// Per link: its gyro is in use (as `sensor_ok`; true without gyros).
    pub gyro_ok: Vec<bool>,
    /// Sensors isolated now (accelerometers and gyros).
    pub isolated_sensors: u32,
    /// The smoothed state at `t − smoother_lag` ([`EstimatorConfig::smoother_lag`]); the
    /// filtered estimate itself without smoothing.
    pub smoothed: SmoothedEstimate,
}

/// The fixed-lag smoother's output: the state of each joint at `t − smoother_lag` given the
/// measurements up to `t` (`METHOD.md` §14), and its standard deviations. Until the run is
/// `smoother_lag` old, the smoothed state at the first step (a shorter lag).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct SmoothedEstimate {
    /// `q` \[rad\].
    pub q: Vec<f64>,
    /// `q̇` \[rad/s\].
    pub qd: Vec<f64>,
    /// `q̈` \[rad/s²\].
    pub qdd: Vec<f64>,
    /// Standard deviation of `q`.
    pub q_std: Vec<f64>,
    /// Standard deviation of `q̇`.
    pub qd_std: Vec<f64>,
    /// Standard deviation of `q̈`.
    pub qdd_std: Vec<f64>,
    /// How far back the smoothed state is, `t − t_s` \[s\] (`smoother_lag` once the run is
    /// that old; 0 without smoothing).
    pub lag: f64,
}

impl SmoothedEstimate {
    /// Joint `i`'s `(q, q̇, q̈)` and their standard deviations from the variances `var`.
    fn set_joint(&mut self, i: usize, [q, qd, qdd]: [f64; 3], var: [f64; 3]) {
        let [sq, sqd, sqdd] = var.map(|v| v.max(0.0).sqrt());
        self.q[i] = q;
        self.qd[i] = qd;
        self.qdd[i] = qdd;
        self.q_std[i] = sq;
        self.qd_std[i] = sqd;
        self.qdd_std[i] = sqdd;
    }

    fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            q_std: vec![0.0; n],
            qd_std: vec![0.0; n],
            qdd_std: vec![0.0; n],
            lag: 0.0,
        }
    }
}

/// Smallest step for which the fixed-lag buffer holds the whole `smoother_lag` \[s\] (it is
/// sized for `smoother_lag / SMOOTHER_MIN_STEP` steps; shorter steps shorten the lag).
pub const SMOOTHER_MIN_STEP: f64 = 1e-4;

/// Fixed-lag smoothing of the joints' constant-jerk blocks (`smoother_lag > 0`).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct LagSmoother {
    rts: RtsSmoother<4>,
    /// `F`, `Q` of each step, with the smoothed filter's snap density.
    model: DiscreteModel<4>,
    lag: f64,
    /// Time since the first step \[s\].
    t: f64,
    /// Joints re-initialised in this step.
    reset: Vec<bool>,
    /// Recording a whole run for [`JointStateEstimator::estimate_and_smooth`]: no fixed-lag
    /// pass per step.
    offline: bool,
    /// `adaptive_std`: the scale of the reported standard deviations.
    scale: Option<StdScale>,
}

/// `adaptive_std` (`METHOD.md` §14.1): per joint and per `q`, `q̇`, `q̈`, exponentially
/// weighted sums of the smoother's correction, `(x_f − x_s)²`, and of the variance the model
/// gives it, `P_f − P_s` (the filtered error is the correction plus the smoothed error,
/// uncorrelated with it, so `E (x_f − x_s)² = P_f − P_s` when the model is right). Their
/// ratio's root `α` scales every reported σ of that quantity. Online the sums decay with the
/// window and `α` follows them once the run is a window old; offline the window is infinite
/// (plain sums over the record) and `α` is taken once at the end.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct StdScale {
    /// Time constant of the sums \[s\] (`∞`: no decay).
    window: f64,
    /// The sums start this far into the run \[s\].
    settle: f64,
    /// How long the sums have run \[s\].
    age: f64,
    /// `Σ w (x_f − x_s)²` per joint, `[q, q̇, q̈]`.
    residual: Vec<[f64; 3]>,
    /// `Σ w (P_f − P_s)` per joint.
    model: Vec<[f64; 3]>,
    /// The current `α` per joint (1 until it is first taken).
    alpha: Vec<[f64; 3]>,
}

/// `adaptive_std` ignores the first `STD_SCALE_SETTLE × adaptive_std_window` of a run (the
/// start-up transient: `P_f − P_s` large while the initial covariance shrinks, no sample of the
/// steady model).
const STD_SCALE_SETTLE: f64 = 0.2;

/// The range `α` is held to (a guard against a window with almost no motion).
const STD_SCALE_RANGE: (f64, f64) = (0.1, 10.0);

impl StdScale {
    /// Sums of `n` joints with the time constant `window` (`adaptive_std_window`; `∞` offline),
    /// starting a fifth of `adaptive_std_window` into the run.
    fn new(n: usize, window: f64, adaptive_std_window: f64) -> Self {
        Self {
            window,
            settle: STD_SCALE_SETTLE * adaptive_std_window,
            age: 0.0,
            residual: vec![[0.0; 3]; n],
            model: vec![[0.0; 3]; n],
            alpha: vec![[1.0; 3]; n],
        }
    }

    /// Add one step of `h` \[s\]: `corrections(i)` gives joint i's `(x_f − x_s, P_f − P_s)` of
    /// `q`, `q̇`, `q̈` (non-finite pairs are left out).
    fn add(&mut self, h: f64, corrections: impl Fn(usize) -> [(f64, f64); 3]) {
        self.age += h;
        if self.age < self.settle {
            return;
        }
        let decay = (-h / self.window).exp();
        for i in 0..self.alpha.len() {
            for (k, (d, m)) in corrections(i).into_iter().enumerate() {
                let (r, m) = (d * d, m.max(0.0));
                if r.is_finite() && m.is_finite() {
                    self.residual[i][k] = self.residual[i][k] * decay + r;
                    self.model[i][k] = self.model[i][k] * decay + m;
                }
            }
        }
    }

    /// `α` from the sums, wherever the model gives the corrections a variance.
    fn take_alpha(&mut self) {
        for ((a, r), m) in self.alpha.iter_mut().zip(&self.residual).zip(&self.model) {
            for k in 0..3 {
                if m[k] > 0.0 {
                    a[k] = (r[k] / m[k])
                        .sqrt()
                        .clamp(STD_SCALE_RANGE.0, STD_SCALE_RANGE.1);
                }
            }
        }
    }

    /// Multiply the standard deviations `[q_std, qd_std, qdd_std]` by `α`, joint by joint.
    fn apply(&self, [q, qd, qdd]: [&mut [f64]; 3]) {
        for (i, a) in self.alpha.iter().enumerate() {
            q[i] *= a[0];
            qd[i] *= a[1];
            qdd[i] *= a[2];
        }
    }
}

impl Estimate {
    /// `smoothed` := the filtered estimate (lag 0): the smoothed outputs without a smoother.
    fn copy_filtered_to_smoothed(&mut self) {
        let s = &mut self.smoothed;
        s.q.copy_from_slice(&self.q);
        s.qd.copy_from_slice(&self.qd);
        s.qdd.copy_from_slice(&self.qdd);
        s.q_std.copy_from_slice(&self.q_std);
        s.qd_std.copy_from_slice(&self.qd_std);
        s.qdd_std.copy_from_slice(&self.qdd_std);
        s.lag = 0.0;
    }

    /// The filtered estimate as a smoothed one (allocating; the offline smoother's start).
    fn filtered_as_smoothed(&self) -> SmoothedEstimate {
        let mut e = self.clone();
        e.copy_filtered_to_smoothed();
        e.smoothed
    }

    /// An all-zero estimate of `n` joints, no flags, counters at zero.
    #[must_use]
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
            q_std: vec![0.0; n],
            qd_std: vec![0.0; n],
            qdd_std: vec![0.0; n],
            bias: vec![Vector3::zeros(); n],
            nis: vec![0.0; n],
            flags: vec![JointFlags::default(); n],
            step_flags: StepFlags::default(),
            counters: EventCounters::zeros(n),
            sensor_ok: vec![true; n],
            gyro_ok: vec![true; n],
            isolated_sensors: 0,
            smoothed: SmoothedEstimate::zeros(n),
        }
    }
}

/// `adaptive_std` offline (`METHOD.md` §14.1): [`StdScale`] with an infinite window over the
/// whole record (the first `adaptive_std_window / 5` left out, as online, by the steps' h),
/// then every step's filtered and smoothed σ multiplied by the one `α` per joint and quantity.
fn scale_std_over_record(
    steps: &[(f64, Measurement)],
    adaptive_std_window: f64,
    filtered: &mut [Estimate],
    smoothed: &mut [SmoothedEstimate],
) {
    let Some(n) = filtered.first().map(|e| e.q.len()) else {
        return;
    };
    let mut scale = StdScale::new(n, f64::INFINITY, adaptive_std_window);
    for ((e, s), (h, _)) in filtered.iter().zip(smoothed.iter()).zip(steps).skip(1) {
        let var = |sf: f64, ss: f64| sf * sf - ss * ss;
        scale.add(*h, |i| {
            [
                (e.q[i] - s.q[i], var(e.q_std[i], s.q_std[i])),
                (e.qd[i] - s.qd[i], var(e.qd_std[i], s.qd_std[i])),
                (e.qdd[i] - s.qdd[i], var(e.qdd_std[i], s.qdd_std[i])),
            ]
        });
    }
    scale.take_alpha();
    for (e, s) in filtered.iter_mut().zip(smoothed.iter_mut()) {
        scale.apply([&mut e.q_std, &mut e.qd_std, &mut e.qdd_std]);
        scale.apply([&mut s.q_std, &mut s.qd_std, &mut s.qdd_std]);
    }
}

/// Windowed NIS test of one joint: divergence when `Σ NIS / Σ dof > ratio` over a window.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct NisMonitor {
    sum: f64,
    dof: u32,
    steps: u32,
}

impl NisMonitor {
    fn push(&mut self, nis: f64, dof: u8, window: u32, ratio: f64) -> bool {
        if window == 0 {
            return false;
        }
        self.sum += nis;
        self.dof += u32::from(dof);
        self.steps += 1;
        if self.steps < window {
            return false;
        }
        let diverged = self.dof > 0 && self.sum > ratio * f64::from(self.dof);
        *self = Self::default();
        diverged
    }
}

/// Cached white-noise gains `(g_v, g_a)` of a linear filter at one step length.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
struct GainCache {
    h: f64,
    gv: f64,
    ga: f64,
}

impl Default for GainCache {
    fn default() -> Self {
        Self {
            h: 0.0,
            gv: 0.0,
            ga: 0.0,
        }
    }
}

/// The filters of the configured kind, one per joint (the EKF chain holds its n filters).
#[derive(Debug, Clone, Serialize, Deserialize)]
enum Filters {
    Ekf(Box<EkfChain<7>>),
    EkfNoBias(Box<EkfChain<4>>),
    /// `ekf` with gyros and bias states: the gyro-bias state along each joint axis is state 7.
    EkfGyro(Box<EkfChain<8>>),
    EkfFull(Box<EkfFull>),
    Kf(Vec<ConstantJerkKf>),
    CaKf(Vec<ConstantAccelerationKf>),
    Fd(Vec<BackwardDifference>),
    FdButterworth(Vec<FdButterworth>),
    SavitzkyGolay(Vec<SavitzkyGolay>),
    Levant(Vec<Levant>),
}

/// Joint state estimator for an n-joint arm (n from the configuration's chain, `1 ≤ n ≤`
/// [`MAX_JOINTS`]): the common front over every [`EstimatorKind`].
///
/// `Clone + Serialize + Deserialize`: the FMU saves and restores its state by value.
/// [`step`](Self::step) allocates nothing.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct JointStateEstimator {
    config: EstimatorConfig,
    filters: Filters,
    /// Whether the first step (initialisation) has happened.
    started: bool,
    /// Per joint: a valid encoder sample has initialised it.
    joint_initialised: Vec<bool>,
    /// Every joint initialised.
    all_initialised: bool,
    /// Last valid encoder reading (re-initialisation source when the current one is invalid).
    last_q: Vec<f64>,
    monitors: Vec<NisMonitor>,
    gains: GainCache,
    estimate: Estimate,
    /// This step's sensor validity; at the start of a step, the previous step's (streak
    /// tracking).
    valid: SensorValidity,
    /// Every sensor of `valid` valid.
    all_valid: bool,
    /// This step's per-joint filter reports (as `valid`).
    reports: Vec<JointReport>,
    /// Fault detection of the accelerometers and the gyros (`ekf`, when enabled).
    acc_monitor: Option<FaultMonitor>,
    gyro_monitor: Option<FaultMonitor>,
    /// Gyros fused (`ekf` with `use_gyro`).
    gyro: bool,
    /// What the filters use this step (with fault detection or gyros): `valid` less the
    /// isolated sensors, and the gyros.
    used: SensorValidity,
    /// Fixed-lag smoothing (`smoother_lag > 0`; `kf`, `ekf`, `ekf_full`).
    smoother: Option<LagSmoother>,
    /// Per link: it carries a sensor (`sensor_mounted`, every link by default).
    mounted: Vec<bool>,
}

fn kf_p0<const N: usize>(std: &[f64]) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| if i == j { std[i] * std[i] } else { 0.0 })
}

impl JointStateEstimator {
    /// Build the estimator; fails with the first invalid configuration field, or with
    /// [`ConfigError::Requires`] for `adaptive_std` without `smoother_lag`.
    pub fn new(config: EstimatorConfig) -> Result<Self, ConfigError> {
        config.validate()?;
        // Stepped, the scale comes from the fixed-lag smoother (offline, from the whole
        // record: `estimate_and_smooth` needs no lag).
        if config.adaptive_std && config.smoother_lag <= 0.0 {
            return Err(ConfigError::Requires {
                field: "adaptive_std",
                needs: "smoother_lag > 0 (its corrections calibrate the standard deviations)",
            });
        }
        let c = &config;
        let n = c.joint_count();
        let gyro = c.use_gyro.then(|| GyroParams {
            sigma_g: c.sigma_g,
            delay: c.gyro_delay,
            bias_density: c.gyro_bias_density,
            nominal_bias: if c.gyro_biases.is_empty() {
                vec![Vector3::zeros(); n]
            } else {
                c.gyro_biases.clone()
            },
            bias_std: c.initial_std.gyro_bias,
        });
        let mut filters = match c.kind {
            EstimatorKind::Ekf => {
                let joints = c.chain.joints();
                let geometry = (0..n)
                    .map(|i| {
                        LinkGeometry::from_joint(&joints[i], joints.get(i + 1), &c.sensor_poses[i])
                    })
                    .collect();
                let params = EkfChainParams {
                    geometry,
                    gravity: c.gravity,
                    sigma_q: c.sigma_q,
                    sigma_a: c.sigma_a,
                    encoder_lag: c.encoder_lag,
                    snap_density: c.snap_density,
                    bias_density: c.bias_random_walk_density,
                    nominal_bias: c.sensor_biases.clone(),
                    accel_delay: c.accelerometer_delay,
                    virtual_variance_scale: c.virtual_sensor_variance_scale,
                };
                if c.bias_states
                    && let Some(g) = &gyro
                {
                    let mut chain = EkfChain::new(&params, &Self::p0_ekf::<8>(c))?;
                    chain.enable_gyro(g)?;
                    Filters::EkfGyro(Box::new(chain))
                } else if c.bias_states {
                    Filters::Ekf(Box::new(EkfChain::new(&params, &Self::p0_ekf::<7>(c))?))
                } else {
                    let mut chain = EkfChain::new(&params, &Self::p0_ekf::<4>(c))?;
                    if let Some(g) = &gyro {
                        chain.enable_gyro(g)?;
                    }
                    Filters::EkfNoBias(Box::new(chain))
                }
            }
            EstimatorKind::EkfFull => {
                let joints = c.chain.joints();
                let links = (0..n)
                    .map(|i| {
                        FullLink::from_joint(&joints[i], joints.get(i + 1), &c.sensor_poses[i])
                    })
                    .collect();
                let s = &c.initial_std;
                Filters::EkfFull(Box::new(EkfFull::new(&EkfFullParams {
                    links,
                    gravity: c.gravity,
                    sigma_q: c.sigma_q,
                    sigma_a: c.sigma_a,
                    encoder_lag: c.encoder_lag,
                    snap_density: c.ekf_full_snap_density,
                    bias_density: c.ekf_full_bias_density,
                    bias_states: c.bias_states,
                    nominal_bias: c.sensor_biases.clone(),
                    accel_delay: c.accelerometer_delay,
                    initial_std: [s.q, s.qd, s.qdd, s.qddd, s.bias],
                    gyro,
                })?))
            }
            EstimatorKind::Kf => Filters::Kf(vec![
                IntegratorKf::new(
                    c.kf_snap_density,
                    c.sigma_q,
                    c.encoder_lag,
                    SVector::zeros(),
                    Self::p0_kf::<4>(c),
                );
                n
            ]),
            EstimatorKind::CaKf => Filters::CaKf(vec![
                IntegratorKf::new(
                    c.ca_jerk_density,
                    c.sigma_q,
                    c.encoder_lag,
                    SVector::zeros(),
                    Self::p0_kf::<3>(c),
                );
                n
            ]),
            EstimatorKind::Fd => Filters::Fd(vec![BackwardDifference::default(); n]),
            EstimatorKind::FdButterworth => Filters::FdButterworth(vec![
                FdButterworth::new(
                    c.butterworth_velocity_cutoff,
                    c.butterworth_acceleration_cutoff,
                );
                n
            ]),
            EstimatorKind::SavitzkyGolay => {
                let sg = SavitzkyGolay::new(c.savgol_window, c.savgol_order).map_err(|_| {
                    ConfigError::OutOfRange {
                        field: "savgol_order",
                        value: c.savgol_order as u64,
                        expected: "<= 5 and < savgol_window",
                    }
                })?;
                Filters::SavitzkyGolay(vec![sg; n])
            }
            EstimatorKind::Levant => {
                Filters::Levant(vec![Levant::new(c.levant_lipschitz, c.levant_substeps); n])
            }
        };
        let watched = matches!(c.kind, EstimatorKind::Ekf | EstimatorKind::EkfFull);
        let gyro = watched && c.use_gyro;
        let fd = &c.fault_detection;
        let (acc_monitor, gyro_monitor) = if watched && fd.enabled {
            (
                Some(FaultMonitor::new(
                    fd,
                    n,
                    3,
                    fd.stuck_min_change_accel,
                    c.sigma_a,
                )),
                gyro.then(|| FaultMonitor::new(fd, n, 3, fd.stuck_min_change_gyro, c.sigma_g)),
            )
        } else {
            (None, None)
        };
        let all_mounted = c.sensor_mounted.iter().all(|&m| m);
        if !all_mounted {
            // Links without a sensor: their joints are encoder-only filters (the KF's
            // density), downstream of them the model-based virtual sensor's variance is
            // scaled as after an isolated sensor.
            let k = c.kf_snap_density / c.snap_density;
            match &mut filters {
                Filters::Ekf(ch) => (0..n)
                    .filter(|&i| !c.sensor_mounted[i])
                    .for_each(|i| ch.set_snap_scale(i, k)),
                Filters::EkfNoBias(ch) => (0..n)
                    .filter(|&i| !c.sensor_mounted[i])
                    .for_each(|i| ch.set_snap_scale(i, k)),
                Filters::EkfGyro(ch) => (0..n)
                    .filter(|&i| !c.sensor_mounted[i])
                    .for_each(|i| ch.set_snap_scale(i, k)),
                Filters::EkfFull(f) => {
                    // Only the joints beyond the last sensor: a sensor further out sees the
                    // others.
                    let k = c.kf_snap_density / c.ekf_full_snap_density;
                    let last = c.sensor_mounted.iter().rposition(|&m| m);
                    for i in last.map_or(0, |l| l + 1)..n {
                        f.set_snap_scale(i, k);
                    }
                }
                _ => {}
            }
        }
        if acc_monitor.is_some() || !all_mounted {
            let s = Some(c.fault_detection.fallback_variance_scale);
            match &mut filters {
                Filters::Ekf(c) => c.set_fallback_variance_scale(s),
                Filters::EkfNoBias(c) => c.set_fallback_variance_scale(s),
                Filters::EkfGyro(c) => c.set_fallback_variance_scale(s),
                _ => {}
            }
        }
        let mut used = SensorValidity::all_valid(n);
        if !gyro {
            used.gyro.fill(false);
        }
        let snap = match c.kind {
            EstimatorKind::Ekf => Some(c.snap_density),
            EstimatorKind::EkfFull => Some(c.ekf_full_snap_density),
            EstimatorKind::Kf => Some(c.kf_snap_density),
            _ => None,
        };
        let smoother = snap.filter(|_| c.smoother_lag > 0.0).map(|s| LagSmoother {
            rts: RtsSmoother::new(n, (c.smoother_lag / SMOOTHER_MIN_STEP).ceil() as usize + 2),
            model: DiscreteModel::new(s),
            lag: c.smoother_lag,
            t: 0.0,
            reset: vec![false; n],
            offline: false,
            scale: c
                .adaptive_std
                .then(|| StdScale::new(n, c.adaptive_std_window, c.adaptive_std_window)),
        });
        let mounted = if c.sensor_mounted.is_empty() {
            vec![true; n]
        } else {
            c.sensor_mounted.clone()
        };
        let mut valid = SensorValidity::all_valid(n);
        valid.accel.copy_from_slice(&mounted);
        for (g, &m) in used.gyro.iter_mut().zip(&mounted) {
            *g &= m;
        }
        Ok(Self {
            smoother,
            mounted,
            acc_monitor,
            gyro_monitor,
            gyro,
            used,
            config,
            filters,
            started: false,
            joint_initialised: vec![false; n],
            all_initialised: false,
            last_q: vec![0.0; n],
            monitors: vec![NisMonitor::default(); n],
            gains: GainCache::default(),
            estimate: Estimate::zeros(n),
            valid,
            all_valid: all_mounted,
            reports: vec![JointReport::default(); n],
        })
    }

    /// The joint count n.
    #[must_use]
    pub fn joint_count(&self) -> usize {
        self.last_q.len()
    }

    fn p0_ekf<const NX: usize>(c: &EstimatorConfig) -> SMatrix<f64, NX, NX> {
        let s = &c.initial_std;
        let std = [
            s.q,
            s.qd,
            s.qdd,
            s.qddd,
            s.bias,
            s.bias,
            s.bias,
            s.gyro_bias,
        ];
        kf_p0::<NX>(&std)
    }

    fn p0_kf<const N: usize>(c: &EstimatorConfig) -> SMatrix<f64, N, N> {
        let s = &c.initial_std;
        kf_p0::<N>(&[s.q, s.qd, s.qdd, s.qddd])
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &EstimatorConfig {
        &self.config
    }

    /// The configured kind.
    #[must_use]
    pub fn kind(&self) -> EstimatorKind {
        self.config.kind
    }

    /// The last estimate.
    #[must_use]
    pub fn estimate(&self) -> &Estimate {
        &self.estimate
    }

    /// The EKF's posterior link kinematics (`ω_i`, `ω̇_i`, model readings) of the last step,
    /// links 1..n (computed on demand, allocating); `None` for the other kinds.
    #[must_use]
    pub fn link_kinematics(&self) -> Option<Vec<LinkKinematics>> {
        match &self.filters {
            Filters::Ekf(c) => Some(c.kinematics()),
            Filters::EkfNoBias(c) => Some(c.kinematics()),
            Filters::EkfGyro(c) => Some(c.kinematics()),
            _ => None,
        }
    }

    /// Re-initialise joint `i` from position `q` (derivatives 0, initial covariance).
    fn reset_joint(&mut self, i: usize, q: f64) {
        let c = &self.config;
        match &mut self.filters {
            Filters::Ekf(chain) => chain.reset_joint(i, q, &Self::p0_ekf::<7>(c)),
            Filters::EkfNoBias(chain) => chain.reset_joint(i, q, &Self::p0_ekf::<4>(c)),
            Filters::EkfGyro(chain) => chain.reset_joint(i, q, &Self::p0_ekf::<8>(c)),
            Filters::EkfFull(f) => f.reset_joint(i, q),
            Filters::Kf(f) => f[i].reset(SVector::from([q, 0.0, 0.0, 0.0]), Self::p0_kf::<4>(c)),
            Filters::CaKf(f) => f[i].reset(SVector::from([q, 0.0, 0.0]), Self::p0_kf::<3>(c)),
            Filters::Fd(f) => f[i].reset(q),
            Filters::FdButterworth(f) => f[i].reset(q),
            Filters::SavitzkyGolay(f) => f[i].reset(q),
            Filters::Levant(f) => f[i].reset(q),
        }
        self.monitors[i] = NisMonitor::default();
        if let Some(s) = &mut self.smoother {
            s.reset[i] = true;
        }
    }

    /// One estimation step after a time step `h` \[s\] with measurement `m`.
    ///
    /// The first call initialises every joint from its (valid) encoder reading and returns
    /// that state. Non-finite readings skip the respective update (flags and counters report
    /// them); `h` not finite and positive ignores the step. Outputs are always finite.
    ///
    /// # Panics
    /// If `m` has not n joints ([`Measurement::zeros`] with [`Self::joint_count`] sizes it).
    pub fn step(&mut self, h: f64, m: &Measurement) -> &Estimate {
        self.step_imu(h, m, None)
    }

    /// [`Self::step`] with the links' gyro readings (sensor axes \[rad/s\], n of them; any
    /// non-finite axis: not used this step), fused by `ekf` and `ekf_full` with `use_gyro`
    /// (ignored otherwise).
    ///
    /// # Panics
    /// As [`Self::step`]; also if `gyro` has not n entries.
    pub fn step_with_gyro(&mut self, h: f64, m: &Measurement, gyro: &[Vector3<f64>]) -> &Estimate {
        assert!(
            gyro.len() == self.last_q.len(),
            "{} gyros for {} joints",
            gyro.len(),
            self.last_q.len()
        );
        self.step_imu(h, m, Some(gyro))
    }

    /// Whether this estimator fuses gyros (`ekf` or `ekf_full` with `use_gyro`).
    #[must_use]
    pub fn uses_gyro(&self) -> bool {
        self.gyro
    }

    /// The fault-detection state of link `i`'s accelerometer and gyro (`None`: not watched).
    #[must_use]
    pub fn fault_monitors(&self, i: usize) -> (Option<&SensorMonitor>, Option<&SensorMonitor>) {
        (
            self.acc_monitor.as_ref().map(|m| m.sensor(i)),
            self.gyro_monitor.as_ref().map(|m| m.sensor(i)),
        )
    }

    /// The χ² thresholds (`Σ NIS` over a window) of the accelerometers and gyros.
    #[must_use]
    pub fn fault_thresholds(&self) -> (Option<f64>, Option<f64>) {
        (
            self.acc_monitor.as_ref().map(FaultMonitor::threshold),
            self.gyro_monitor.as_ref().map(FaultMonitor::threshold),
        )
    }

    /// The gyro-bias estimate of link `i` (sensor axes; zero without gyros).
    #[must_use]
    pub fn gyro_bias(&self, i: usize) -> Vector3<f64> {
        match &self.filters {
            Filters::Ekf(c) => c.gyro_bias(i),
            Filters::EkfNoBias(c) => c.gyro_bias(i),
            Filters::EkfGyro(c) => c.gyro_bias(i),
            Filters::EkfFull(f) => f.gyro_bias(i),
            _ => Vector3::zeros(),
        }
    }

    fn step_imu(&mut self, h: f64, m: &Measurement, gyro: Option<&[Vector3<f64>]>) -> &Estimate {
        let n = self.last_q.len();
        assert!(
            m.q_meas.len() == n && m.acc.len() == n,
            "a measurement of {} encoders and {} accelerometers for {n} joints",
            m.q_meas.len(),
            m.acc.len()
        );
        let ekf = matches!(
            self.filters,
            Filters::Ekf(_) | Filters::EkfNoBias(_) | Filters::EkfGyro(_) | Filters::EkfFull(_)
        );
        let est = &mut self.estimate;
        est.flags.fill(JointFlags::default());
        est.step_flags = StepFlags::default();
        if self.started && !(h.is_finite() && h > 0.0) {
            est.nis.fill(0.0);
            est.step_flags = StepFlags::INVALID_STEP;
            est.counters.invalid_steps += 1;
            return &self.estimate;
        }
        // (Every later path writes all of `nis`: the filters' reports, or the zeros they had
        // before the first step.)
        // Input checks and streaks. Fast path: every reading finite (their sum is finite only
        // then, or on overflow, which takes the per-sensor path) and no streak open (the
        // previous step's sensors, still in `valid`, all valid: then `valid` stays as it is).
        let sum = pair_sum(
            m.q_meas
                .iter()
                .zip(&m.acc)
                .map(|(q, a)| (q + a.x) + (a.y + a.z)),
        );
        let steady = sum.is_finite() && self.all_valid;
        if steady {
            self.last_q.copy_from_slice(&m.q_meas);
        } else {
            let valid = &mut self.valid;
            for i in 0..n {
                let enc = m.q_meas[i].is_finite();
                let acc = m.acc[i].iter().all(|v| v.is_finite());
                let mounted = self.mounted[i];
                let acc = acc && mounted;
                let (was_enc, was_acc) = (valid.encoder[i], valid.accel[i]);
                valid.encoder[i] = enc;
                valid.accel[i] = acc;
                let f = &mut est.flags[i];
                if enc {
                    self.last_q[i] = m.q_meas[i];
                    if !was_enc {
                        f.insert(JointFlags::ENCODER_STREAK_END);
                    }
                } else {
                    f.insert(JointFlags::ENCODER_INVALID);
                    est.counters.encoder_invalid[i] += 1;
                    if was_enc {
                        f.insert(JointFlags::ENCODER_STREAK_START);
                        est.counters.encoder_streaks[i] += 1;
                    }
                }
                if ekf && mounted {
                    if acc {
                        if !was_acc {
                            f.insert(JointFlags::ACCEL_STREAK_END);
                        }
                    } else {
                        f.insert(JointFlags::ACCEL_INVALID);
                        est.counters.accel_invalid[i] += 1;
                        if was_acc {
                            f.insert(JointFlags::ACCEL_STREAK_START);
                            est.counters.accel_streaks[i] += 1;
                        }
                    }
                }
            }
            self.all_valid = valid.encoder.iter().chain(&valid.accel).all(|&ok| ok);
            // (Without a sensor on every link `valid.accel` is never all true: this path.)
        }
        // Initialisation: the first step, and any joint whose first valid sample arrives later.
        let first = !self.started;
        self.started = true;
        let mut fresh = [false; MAX_JOINTS];
        if !self.all_initialised {
            for i in 0..n {
                if !self.joint_initialised[i] && self.valid.encoder[i] {
                    self.reset_joint(i, m.q_meas[i]);
                    self.joint_initialised[i] = true;
                    fresh[i] = true;
                }
            }
            self.all_initialised = self.joint_initialised.iter().all(|&ok| ok);
        }
        if first {
            self.estimate.step_flags = StepFlags::INITIALISED;
        } else {
            // With nothing isolated and no gyros the filters use `valid` as it is.
            let select = self.gyro || self.estimate.isolated_sensors > 0;
            if select {
                self.select_sensors(gyro);
            }
            self.run_filters(h, m, gyro.filter(|_| self.gyro), &fresh[..n], select);
            if self.acc_monitor.is_some() {
                self.watch_sensors(h, m, gyro);
            }
        }
        self.write_estimate(h);
        self.smooth(h, first);
        &self.estimate
    }

    /// Offline estimation with a full forward–backward (RTS) pass (issue 13, `harness estimate
    /// --smooth rts`): `config`'s estimator stepped over the record `steps` (`(h, m)` per
    /// step, as [`Self::step`]; the first step initialises), then every joint's
    /// `(q, q̇, q̈, q⃛)` block smoothed by RTS over the whole record ([`RtsSmoother`]; a joint's
    /// re-initialisation breaks its chain there). `out(k, &filtered, &smoothed)` for every step
    /// k in order: the filter's estimate at step k and the smoothed state *at the same time*
    /// (`lag` 0). `kf` and `ekf` are smoothed joint block by joint block, `ekf_full` over its
    /// whole state ([`Self::full_state_rts`]); the other kinds return their estimate as the
    /// smoothed one. Allocates O(steps): the record.
    ///
    /// # Errors
    /// An invalid `config`.
    ///
    /// # Panics
    /// If a measurement has not the chain's n joints.
    pub fn estimate_and_smooth(
        config: EstimatorConfig,
        steps: &[(f64, Measurement)],
        mut out: impl FnMut(usize, &Estimate, &SmoothedEstimate),
    ) -> Result<(), ConfigError> {
        // Run without the fixed lag: the whole record is smoothed (and `adaptive_std` takes
        // its scale from the whole record's corrections, no lag needed).
        let adaptive = config.adaptive_std.then_some(config.adaptive_std_window);
        let config = EstimatorConfig {
            smoother_lag: 0.0,
            adaptive_std: false,
            ..config
        };
        let mut est = Self::new(config)?;
        if est.config.kind == EstimatorKind::EkfFull {
            let segment = (steps.len() as f64).sqrt().ceil() as usize;
            let (mut filtered, mut smoothed) = est.full_state_rts(steps, segment.max(1));
            if let Some(window) = adaptive {
                scale_std_over_record(steps, window, &mut filtered, &mut smoothed);
            }
            for (k, (e, s)) in filtered.iter().zip(&smoothed).enumerate() {
                out(k, e, s);
            }
            return Ok(());
        }
        let n = est.joint_count();
        let c = &est.config;
        let snap = match c.kind {
            EstimatorKind::Ekf => Some(c.snap_density),
            EstimatorKind::Kf => Some(c.kf_snap_density),
            _ => None,
        };
        est.smoother = snap.map(|s| LagSmoother {
            rts: RtsSmoother::new(n, steps.len().max(2)),
            model: DiscreteModel::new(s),
            lag: 0.0,
            t: 0.0,
            reset: vec![false; n],
            offline: true,
            scale: None,
        });
        let mut filtered = Vec::with_capacity(steps.len());
        for (h, m) in steps {
            filtered.push(est.step(*h, m).clone());
        }
        let mut smoothed: Vec<SmoothedEstimate> = filtered
            .iter()
            .map(Estimate::filtered_as_smoothed)
            .collect();
        if let Some(s) = &mut est.smoother {
            // The recorded steps are the stepped ones but for ignored (invalid) steps: map
            // recorded index → step index by the order of the valid steps.
            let recorded: Vec<usize> = filtered
                .iter()
                .enumerate()
                .filter(|(_, e)| !e.step_flags.contains(StepFlags::INVALID_STEP))
                .map(|(k, _)| k)
                .collect();
            s.rts.smooth_all(|k, _, i, x, p| {
                if let Some(&step) = recorded.get(k) {
                    smoothed[step].set_joint(
                        i,
                        [x[0], x[1], x[2]],
                        [p[(0, 0)], p[(1, 1)], p[(2, 2)]],
                    );
                }
            });
            if let Some(window) = adaptive {
                scale_std_over_record(steps, window, &mut filtered, &mut smoothed);
            }
        }
        for (k, (e, s)) in filtered.iter().zip(&smoothed).enumerate() {
            out(k, e, s);
        }
        Ok(())
    }

    /// [`Self::estimate_and_smooth`] for `ekf_full` (a fresh estimator `self`): the RTS over
    /// its whole state (every joint's block and every bias, with their cross-covariances;
    /// `METHOD.md` §14), not the per-joint marginals. Memory `O(K / segment + segment)` full
    /// covariances: the forward pass keeps a copy of the estimator every `segment` steps; the
    /// backward pass re-runs each segment from its copy (the same posteriors, to the bit: the
    /// estimator is deterministic), last segment first, recording `x`, `P` of its steps. A step
    /// whose posterior does not follow from the previous one by the filter's prediction and
    /// update (the first, a joint (re-)initialised, a gyro's isolation inflating `P`) breaks
    /// the chain: smoothed = filtered before it. `pub(crate)` for its test.
    pub(crate) fn full_state_rts(
        mut self,
        steps: &[(f64, Measurement)],
        segment: usize,
    ) -> (Vec<Estimate>, Vec<SmoothedEstimate>) {
        use nalgebra::{DMatrix, DVector};
        let segment = segment.max(1);
        let mut checkpoints = Vec::new();
        let mut filtered: Vec<Estimate> = Vec::with_capacity(steps.len());
        for (k, (h, m)) in steps.iter().enumerate() {
            if k % segment == 0 {
                checkpoints.push(self.clone());
            }
            filtered.push(self.step(*h, m).clone());
        }
        const BREAKS: u16 = JointFlags::DIVERGENCE_RESET.0
            | JointFlags::NUMERIC_RESET.0
            | JointFlags::GYRO_FAULT.0
            | JointFlags::NOT_INITIALISED.0;
        let stepped = |e: &Estimate| !e.step_flags.contains(StepFlags::INVALID_STEP);
        // Whether step k's posterior follows from the previous stepped one.
        let mut linked = vec![false; steps.len()];
        let mut previous_ok = false;
        for (k, e) in filtered.iter().enumerate() {
            if !stepped(e) {
                continue;
            }
            let clean = !e.step_flags.contains(StepFlags::INITIALISED)
                && e.flags.iter().all(|f| f.0 & BREAKS == 0);
            linked[k] = previous_ok && clean;
            previous_ok = e
                .flags
                .iter()
                .all(|f| !f.contains(JointFlags::NOT_INITIALISED));
        }
        let mut smoothed: Vec<SmoothedEstimate> = filtered
            .iter()
            .map(Estimate::filtered_as_smoothed)
            .collect();
        // (x^s, P^s, h, linked) of the step after the one being smoothed.
        let mut carry: Option<(DVector<f64>, DMatrix<f64>, f64, bool)> = None;
        for (c, start_copy) in checkpoints.into_iter().enumerate().rev() {
            let start = c * segment;
            let end = (start + segment).min(steps.len());
            let mut e = start_copy;
            let mut record: Vec<Option<(DVector<f64>, DMatrix<f64>)>> =
                Vec::with_capacity(end - start);
            for (h, m) in &steps[start..end] {
                let ok = stepped(e.step(*h, m));
                record.push(match (&e.filters, ok) {
                    (Filters::EkfFull(f), true) => {
                        Some((DVector::from_column_slice(f.state()), f.covariance_matrix()))
                    }
                    _ => None,
                });
            }
            let Filters::EkfFull(filter) = &e.filters else {
                continue;
            };
            for k in (start..end).rev() {
                let Some((x, p)) = record[k - start].take() else {
                    continue;
                };
                let (xs, ps) = match carry.take() {
                    Some((xs_next, ps_next, h_next, true)) => {
                        let (f, q) = filter.process_model(h_next);
                        let fp = &f * &p;
                        let p_pred = &fp * f.transpose() + q;
                        let p_pred = (&p_pred + p_pred.transpose()) * 0.5;
                        let x_pred = &f * &x;
                        match p_pred.clone().cholesky() {
                            Some(chol) => {
                                // Gᵀ = P_{k+1|k}⁻¹ F P_{k|k}.
                                let g = chol.solve(&fp).transpose();
                                let xs = &x + &g * (xs_next - x_pred);
                                let ps = &p + &g * (ps_next - p_pred) * g.transpose();
                                let ps = (&ps + ps.transpose()) * 0.5;
                                if xs.iter().chain(ps.iter()).all(|v| v.is_finite()) {
                                    (xs, ps)
                                } else {
                                    (x, p)
                                }
                            }
                            None => (x, p),
                        }
                    }
                    _ => (x, p),
                };
                let o = &mut smoothed[k];
                for i in 0..o.q.len() {
                    let s = 4 * i;
                    o.set_joint(
                        i,
                        [xs[s], xs[s + 1], xs[s + 2]],
                        [ps[(s, s)], ps[(s + 1, s + 1)], ps[(s + 2, s + 2)]],
                    );
                }
                carry = Some((xs, ps, steps[k].0, linked[k]));
            }
        }
        (filtered, smoothed)
    }

    /// The smoothed outputs of this step: the joints' posterior blocks recorded, the fixed-lag
    /// pass (`smoother_lag > 0`), else the filtered estimate copied.
    fn smooth(&mut self, h: f64, first: bool) {
        let est = &mut self.estimate;
        let Some(s) = &mut self.smoother else {
            est.copy_filtered_to_smoothed();
            return;
        };
        if !first {
            s.t += h;
        }
        let (f, q) = {
            let (f, q) = s.model.matrices(h);
            (*f, *q)
        };
        let filters = &self.filters;
        s.rts.push(s.t, &f, !first, |i| {
            let (x, p, k) = joint_block(filters, i);
            (x, p, if k == 1.0 { q } else { q * k })
        });
        for (i, r) in s.reset.iter_mut().enumerate() {
            if *r && !first {
                s.rts.break_block(i);
            }
            *r = false;
        }
        if s.offline {
            return;
        }
        let n = s.reset.len();
        let mut xs = [SVector::<f64, 4>::zeros(); MAX_JOINTS];
        let mut ps = [SMatrix::<f64, 4, 4>::zeros(); MAX_JOINTS];
        let mut xf = [SVector::<f64, 4>::zeros(); MAX_JOINTS];
        let mut pf = [SMatrix::<f64, 4, 4>::zeros(); MAX_JOINTS];
        let Some(t_s) = s.rts.fixed_lag_and_filtered(s.lag, |i, x, p, x_f, p_f| {
            xs[i] = *x;
            ps[i] = *p;
            xf[i] = *x_f;
            pf[i] = *p_f;
        }) else {
            return;
        };
        if let Some(a) = &mut s.scale
            && !first
        {
            a.add(h, |i| {
                std::array::from_fn(|k| (xf[i][k] - xs[i][k], pf[i][(k, k)] - ps[i][(k, k)]))
            });
            if a.age >= a.window {
                a.take_alpha();
            }
        }
        // From the recorded step to t − L exactly (within a step) by the constant-jerk model.
        let d = (s.t - s.lag) - t_s;
        let out = &mut est.smoothed;
        out.lag = s.t - t_s;
        if d != 0.0 && d.abs() < h {
            let fd = crate::discrete::transition::<4>(d);
            for i in 0..n {
                xs[i] = fd * xs[i];
                ps[i] = fd * ps[i] * fd.transpose();
            }
            out.lag = s.lag;
        }
        for i in 0..n {
            let (x, p) = (&xs[i], &ps[i]);
            out.set_joint(i, [x[0], x[1], x[2]], [p[(0, 0)], p[(1, 1)], p[(2, 2)]]);
        }
        if let Some(a) = &s.scale {
            a.apply([&mut est.q_std, &mut est.qd_std, &mut est.qdd_std]);
            let o = &mut est.smoothed;
            a.apply([&mut o.q_std, &mut o.qd_std, &mut o.qdd_std]);
        }
    }

    /// Test oracle (feature `reference`): the `ekf_full` filter, to experiment on its `P`.
    #[cfg(feature = "reference")]
    pub fn ekf_full_mut(&mut self) -> Option<&mut EkfFull> {
        match &mut self.filters {
            Filters::EkfFull(f) => Some(f),
            _ => None,
        }
    }

    /// Advance the filters (not on the first step) with this step's `self.valid`; `fresh[i]`:
    /// joint i was initialised in this step.
    fn run_filters(
        &mut self,
        h: f64,
        m: &Measurement,
        gyro: Option<&[Vector3<f64>]>,
        fresh: &[bool],
        watched: bool,
    ) {
        let reports = &mut self.reports;
        let valid = if watched { &self.used } else { &self.valid };
        let enc = |i: usize| valid.encoder[i].then_some(m.q_meas[i]);
        // The EKF chain writes every joint's report; the others only those they update.
        if !matches!(
            self.filters,
            Filters::Ekf(_) | Filters::EkfNoBias(_) | Filters::EkfGyro(_) | Filters::EkfFull(_)
        ) {
            reports.fill(JointReport::default());
        }
        match &mut self.filters {
            Filters::Ekf(chain) => chain.step_imu(h, &m.q_meas, &m.acc, gyro, valid, reports),
            Filters::EkfNoBias(chain) => {
                chain.step_imu(h, &m.q_meas, &m.acc, gyro, valid, reports);
            }
            Filters::EkfGyro(chain) => {
                chain.step_imu(h, &m.q_meas, &m.acc, gyro, valid, reports);
            }
            Filters::EkfFull(f) => f.step(h, &m.q_meas, &m.acc, gyro, valid, reports),
            Filters::Kf(f) => kf_step(f, h, &enc, fresh, reports),
            Filters::CaKf(f) => kf_step(f, h, &enc, fresh, reports),
            Filters::Fd(f) => f.iter_mut().enumerate().for_each(|(i, f)| {
                if !fresh[i] {
                    f.step(h, enc(i));
                }
            }),
            Filters::FdButterworth(f) => f.iter_mut().enumerate().for_each(|(i, f)| {
                if !fresh[i] {
                    f.step(h, enc(i));
                }
            }),
            Filters::SavitzkyGolay(f) => f.iter_mut().enumerate().for_each(|(i, f)| {
                if !fresh[i] {
                    f.step(h, enc(i));
                }
            }),
            Filters::Levant(f) => f.iter_mut().enumerate().for_each(|(i, f)| {
                if !fresh[i] {
                    f.step(h, enc(i));
                }
            }),
        }
        // Divergence test and rejected updates.
        let (window, ratio) = (
            self.config.divergence_window,
            self.config.divergence_nis_ratio,
        );
        let est = &mut self.estimate;
        // Joints to re-initialise after the loop (each reset touches only its own joint).
        let (mut diverged, mut any) = ([false; MAX_JOINTS], false);
        let per_joint = self
            .reports
            .iter()
            .zip(&mut est.flags)
            .zip(est.nis.iter_mut().zip(&mut self.monitors));
        for (i, ((r, f), (nis, monitor))) in per_joint.enumerate() {
            if r.rejected {
                f.insert(JointFlags::UPDATE_REJECTED);
                est.counters.rejected_updates[i] += 1;
            }
            if r.virtual_from_model {
                f.insert(JointFlags::VIRTUAL_SENSOR_FROM_MODEL);
            }
            *nis = r.nis;
            if monitor.push(r.nis, r.dof, window, ratio) {
                f.insert(JointFlags::DIVERGENCE_RESET);
                est.counters.divergence_resets[i] += 1;
                diverged[i] = true;
                any = true;
            }
        }
        if any {
            for i in 0..self.last_q.len() {
                if diverged[i] {
                    let q = self.last_q[i];
                    self.reset_joint(i, q);
                }
            }
        }
    }

    /// `self.used` for this step: the valid sensors less the isolated ones (these only watched
    /// while finite), and the finite gyros.
    fn select_sensors(&mut self, gyro: Option<&[Vector3<f64>]>) {
        let n = self.last_q.len();
        let used = &mut self.used;
        used.encoder.copy_from_slice(&self.valid.encoder);
        for i in 0..n {
            let finite = self.valid.accel[i];
            let faulty = self.acc_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
            used.accel[i] = finite && !faulty;
            used.monitor_accel[i] = finite && faulty;
        }
        if self.gyro {
            for i in 0..n {
                let finite =
                    self.mounted[i] && gyro.is_some_and(|g| g[i].iter().all(|v| v.is_finite()));
                let faulty = self.gyro_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
                used.gyro[i] = finite && !faulty;
                used.monitor_gyro[i] = finite && faulty;
            }
        }
    }

    /// Fault detection after the filters' step: each watched sensor's tests, then, link by link
    /// from the base, the isolation and the hysteresis ([`crate::fault`]), the flags of a change
    /// and the outputs.
    fn watch_sensors(&mut self, h: f64, m: &Measurement, gyro: Option<&[Vector3<f64>]>) {
        let n = self.last_q.len();
        let est = &mut self.estimate;
        let (mut acc_fail, mut gyro_fail) = ([false; MAX_JOINTS], [false; MAX_JOINTS]);
        if let Some(mon) = &mut self.acc_monitor {
            for i in (0..n).filter(|&i| self.mounted[i]) {
                let r = &self.reports[i];
                let obs = Observation {
                    reading: m.acc[i],
                    model: r.acc_model,
                    nis: r.acc_nis,
                };
                acc_fail[i] = mon.test(i, &obs);
            }
        }
        if let (Some(mon), Some(g)) = (&mut self.gyro_monitor, gyro) {
            for i in (0..n).filter(|&i| self.mounted[i]) {
                let r = &self.reports[i];
                let obs = Observation {
                    reading: g[i],
                    model: r.gyro_model,
                    nis: r.gyro_nis,
                };
                gyro_fail[i] = mon.test(i, &obs);
            }
        }
        if !acc_fail[..n].iter().chain(&gyro_fail[..n]).any(|&f| f) && est.isolated_sensors == 0 {
            // Nothing failing, nothing isolated: every streak ends, nothing changes.
            for i in 0..n {
                if let Some(mon) = &mut self.acc_monitor {
                    mon.decide(i, h, false, false);
                }
                if let Some(mon) = &mut self.gyro_monitor {
                    mon.decide(i, h, false, false);
                }
            }
            return;
        }
        let mut changed = false;
        // `ekf_full`: one filter, every sensor drives every innovation: of the sensors in use
        // failing in this step only the most severe one counts (`(link, gyro)`).
        let full = matches!(self.filters, Filters::EkfFull(_));
        let mut worst: Option<(usize, bool, (u8, f64))> = None;
        if full {
            let monitors = [
                (&self.acc_monitor, &acc_fail, false),
                (&self.gyro_monitor, &gyro_fail, true),
            ];
            for (mon, fail, is_gyro) in monitors {
                let Some(mon) = mon else { continue };
                for i in 0..n {
                    if fail[i] && !mon.faulty(i) {
                        let sev = mon.severity(i);
                        if worst
                            .is_none_or(|(_, _, w)| sev.0 > w.0 || (sev.0 == w.0 && sev.1 > w.1))
                        {
                            worst = Some((i, is_gyro, sev));
                        }
                    }
                }
            }
        }
        // Some sensor in use upstream of link i fails in this step (`ekf`).
        let mut upstream = false;
        for i in 0..n {
            let acc_used = self.acc_monitor.as_ref().is_some_and(|mon| !mon.faulty(i));
            let gyro_used = self.gyro_monitor.as_ref().is_some_and(|mon| !mon.faulty(i));
            let (a, g) = (acc_fail[i] && acc_used, gyro_fail[i] && gyro_used);
            // Both sensors of the link failing: the more severe one counts.
            let (acc_held, gyro_held) = match (&self.acc_monitor, &self.gyro_monitor) {
                (Some(am), Some(gm)) if a && g => {
                    let (ra, rg) = (am.severity(i), gm.severity(i));
                    if ra.0 > rg.0 || (ra.0 == rg.0 && ra.1 >= rg.1) {
                        (false, true)
                    } else {
                        (true, false)
                    }
                }
                _ => (false, false),
            };
            let mut fault_here = false;
            let acc_held = acc_held || (full && worst.is_some_and(|(w, g, _)| w != i || g));
            let gyro_held = gyro_held || (full && worst.is_some_and(|(w, g, _)| w != i || !g));
            if let Some(mon) = &mut self.acc_monitor {
                match mon.decide(i, h, acc_fail[i], upstream || acc_held) {
                    Change::None => {}
                    Change::Fault => {
                        est.flags[i].insert(JointFlags::ACCEL_FAULT);
                        fault_here = true;
                        changed = true;
                    }
                    Change::Recovered => {
                        est.flags[i].insert(JointFlags::ACCEL_RECOVERED);
                        changed = true;
                    }
                }
            }
            if let Some(mon) = &mut self.gyro_monitor {
                match mon.decide(i, h, gyro_fail[i], upstream || gyro_held) {
                    Change::None => {}
                    Change::Fault => {
                        est.flags[i].insert(JointFlags::GYRO_FAULT);
                        fault_here = true;
                        // `ekf_full`: the faulty gyro's samples moved every joint it informs;
                        // their motion states forget them (`EkfFull::inflate_motion`).
                        if let Filters::EkfFull(f) = &mut self.filters {
                            f.inflate_motion(i);
                        }
                        changed = true;
                    }
                    Change::Recovered => {
                        est.flags[i].insert(JointFlags::GYRO_RECOVERED);
                        changed = true;
                    }
                }
            }
            if fault_here {
                // The faulty samples' NIS must not reset the joint for divergence, and the
                // sensors it drove start their windows afresh (`ekf_full`: every sensor).
                self.monitors[i] = NisMonitor::default();
                if full {
                    self.monitors.fill(NisMonitor::default());
                    for j in 0..i {
                        if let Some(mon) = &mut self.acc_monitor {
                            mon.clear_window(j);
                        }
                        if let Some(mon) = &mut self.gyro_monitor {
                            mon.clear_window(j);
                        }
                    }
                }
                let acc_now = self.acc_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
                let gyro_now = self.gyro_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
                for j in i..n {
                    if let Some(mon) = &mut self.acc_monitor
                        && (j > i || !acc_now)
                    {
                        mon.clear_window(j);
                    }
                    if let Some(mon) = &mut self.gyro_monitor
                        && (j > i || !gyro_now)
                    {
                        mon.clear_window(j);
                    }
                }
            }
            upstream |= !full && (a || g);
        }
        if changed {
            let mut isolated = 0;
            for i in 0..n {
                let acc = self.acc_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
                let gyr = self.gyro_monitor.as_ref().is_some_and(|mon| mon.faulty(i));
                est.sensor_ok[i] = !acc;
                est.gyro_ok[i] = !gyr;
                isolated += u32::from(acc) + u32::from(gyr);
            }
            est.isolated_sensors = isolated;
        }
    }

    /// Fill `self.estimate` from the filters; re-initialise any joint with a non-finite value.
    fn write_estimate(&mut self, h: f64) {
        let sigma_q = self.config.sigma_q;
        // The EKF's fast path, every joint initialised: straight from the chain, done if all
        // outputs are finite (otherwise the per-joint path below overwrites them).
        if self.all_initialised {
            let done = match &self.filters {
                Filters::Ekf(c) => Some(fill_from_chain(&mut self.estimate, c)),
                Filters::EkfNoBias(c) => Some(fill_from_chain(&mut self.estimate, c)),
                Filters::EkfGyro(c) => Some(fill_from_chain(&mut self.estimate, c)),
                Filters::EkfFull(f) => Some(fill_from_full(&mut self.estimate, f)),
                _ => None,
            };
            if done == Some(true) {
                return;
            }
        }
        let n = self.last_q.len();
        for pass in 0..2 {
            let mut bad = [false; MAX_JOINTS];
            let gains = self.noise_gains(h);
            let est = &mut self.estimate;
            for i in 0..n {
                let (d, std, bias) = joint_output(&self.filters, i, sigma_q, gains);
                let ok = [d.q, d.qd, d.qdd, std.q, std.qd, std.qdd]
                    .iter()
                    .chain(bias.iter())
                    .all(|v| v.is_finite());
                if !ok {
                    bad[i] = true;
                    continue;
                }
                est.q[i] = d.q;
                est.qd[i] = d.qd;
                est.qdd[i] = d.qdd;
                est.q_std[i] = std.q;
                est.qd_std[i] = std.qd;
                est.qdd_std[i] = std.qdd;
                est.bias[i] = bias;
                if !self.joint_initialised[i] {
                    est.flags[i].insert(JointFlags::NOT_INITIALISED);
                }
            }
            if !bad.iter().any(|&b| b) {
                return;
            }
            // One filter over all joints: a non-finite value anywhere re-initialises all of
            // them (the cross covariances carry it everywhere).
            if let Filters::EkfFull(_) = &self.filters {
                bad[..n].fill(true);
            }
            for (i, &b) in bad[..n].iter().enumerate() {
                if b {
                    self.estimate.flags[i].insert(JointFlags::NUMERIC_RESET);
                    self.estimate.counters.numeric_resets[i] += 1;
                    let q = if pass == 0 && self.last_q[i].is_finite() {
                        self.last_q[i]
                    } else {
                        0.0
                    };
                    self.reset_joint(i, q);
                }
            }
        }
        // After a reset to a finite state every output is finite; keep the guard total anyway.
        let est = &mut self.estimate;
        for i in 0..n {
            for v in [
                &mut est.q[i],
                &mut est.qd[i],
                &mut est.qdd[i],
                &mut est.q_std[i],
                &mut est.qd_std[i],
                &mut est.qdd_std[i],
            ] {
                if !v.is_finite() {
                    *v = 0.0;
                }
            }
        }
    }

    /// White-noise gains of the linear encoder-only filters at step `h` (cached by `h`).
    fn noise_gains(&mut self, h: f64) -> (f64, f64) {
        if !(h.is_finite() && h > 0.0) {
            return (0.0, 0.0);
        }
        if crate::discrete::same_step(h, self.gains.h) {
            return (self.gains.gv, self.gains.ga);
        }
        let (gv, ga) = match &self.filters {
            Filters::Fd(_) => (std::f64::consts::SQRT_2 / h, 6f64.sqrt() / (h * h)),
            Filters::FdButterworth(_) => {
                let mut f = FdButterworth::new(
                    self.config.butterworth_velocity_cutoff,
                    self.config.butterworth_acceleration_cutoff,
                );
                f.reset(0.0);
                impulse_noise_gains(8192, |y| {
                    let o = f.step(h, Some(y));
                    (o.qd, o.qdd)
                })
            }
            Filters::SavitzkyGolay(f) => {
                let (_, gv, ga) = f[0].noise_gains(h);
                (gv, ga)
            }
            _ => (0.0, 0.0),
        };
        self.gains = GainCache { h, gv, ga };
        (gv, ga)
    }
}

fn kf_step<const N: usize>(
    f: &mut [IntegratorKf<N>],
    h: f64,
    enc: &impl Fn(usize) -> Option<f64>,
    fresh: &[bool],
    reports: &mut [JointReport],
) {
    for (i, kf) in f.iter_mut().enumerate() {
        if fresh[i] {
            continue;
        }
        kf.predict(h);
        if let Some(y) = enc(i) {
            reports[i] = match kf.update(y) {
                Ok(o) => JointReport {
                    nis: o.nis,
                    dof: o.dof as u8,
                    ..JointReport::default()
                },
                Err(_) => JointReport {
                    rejected: true,
                    ..JointReport::default()
                },
            };
        }
    }
}

/// `Σ v` in two interleaved partial sums (a short dependency chain: the sums only test
/// finiteness).
#[inline]
fn pair_sum(values: impl Iterator<Item = f64>) -> f64 {
    let mut sums = [0.0, 0.0];
    for (k, v) in values.enumerate() {
        sums[k & 1] += v;
    }
    sums[0] + sums[1]
}

/// Every joint's estimate, standard deviations and bias straight from the EKF chain into `est`;
/// whether all of them are finite (their sum is finite only then, or on overflow).
fn fill_from_chain<const NX: usize>(est: &mut Estimate, chain: &EkfChain<NX>) -> bool {
    let n = chain.joints.len();
    // Every output cut to n once: the indexing below needs no further checks.
    let (q, qd, qdd) = (&mut est.q[..n], &mut est.qd[..n], &mut est.qdd[..n]);
    let (q_std, qd_std, qdd_std) = (
        &mut est.q_std[..n],
        &mut est.qd_std[..n],
        &mut est.qdd_std[..n],
    );
    let bias_out = &mut est.bias[..n];
    let mut sums = [0.0, 0.0];
    for (i, joint) in chain.joints.iter().enumerate() {
        let (x, p) = (&joint.x, &joint.p);
        let bias = chain.bias(i);
        let std = [
            p[(0, 0)].max(0.0).sqrt(),
            p[(1, 1)].max(0.0).sqrt(),
            p[(2, 2)].max(0.0).sqrt(),
        ];
        q[i] = x[0];
        qd[i] = x[1];
        qdd[i] = x[2];
        q_std[i] = std[0];
        qd_std[i] = std[1];
        qdd_std[i] = std[2];
        bias_out[i] = bias;
        sums[i & 1] +=
            ((x[0] + x[1]) + (x[2] + std[0])) + ((std[1] + std[2]) + (bias.x + bias.y + bias.z));
    }
    (sums[0] + sums[1]).is_finite()
}

/// [`fill_from_chain`] for `ekf_full` (its update keeps `P` finite: a row whose gain is not
/// finite is rejected).
fn fill_from_full(est: &mut Estimate, f: &EkfFull) -> bool {
    let n = f.joint_count();
    let mut sums = [0.0, 0.0];
    for i in 0..n {
        let ([q, qd, qdd], std, bias) = (f.joint_state(i), f.joint_std(i), f.bias(i));
        est.q[i] = q;
        est.qd[i] = qd;
        est.qdd[i] = qdd;
        est.q_std[i] = std[0];
        est.qd_std[i] = std[1];
        est.qdd_std[i] = std[2];
        est.bias[i] = bias;
        sums[i & 1] +=
            ((q + qd) + (qdd + std[0])) + ((std[1] + std[2]) + (bias.x + bias.y + bias.z));
    }
    (sums[0] + sums[1]).is_finite()
}

/// Joint `i`'s kinematic block `(x, P)` (`[q, q̇, q̈, q⃛]` and its 4×4 marginal covariance) of
/// the filters the smoother runs on (`kf`, `ekf`, `ekf_full`; zeros for the others), and the
/// factor on the smoother's `Q` (the chain's per-joint snap scale, else 1).
fn joint_block(filters: &Filters, i: usize) -> (SVector<f64, 4>, SMatrix<f64, 4, 4>, f64) {
    fn of<const N: usize>(
        x: &SVector<f64, N>,
        p: &SMatrix<f64, N, N>,
        k: f64,
    ) -> (SVector<f64, 4>, SMatrix<f64, 4, 4>, f64) {
        (
            x.fixed_rows::<4>(0).into_owned(),
            p.fixed_view::<4, 4>(0, 0).into_owned(),
            k,
        )
    }
    match filters {
        Filters::Ekf(c) => of(&c.joints[i].x, &c.joints[i].p, c.snap_scale(i)),
        Filters::EkfNoBias(c) => of(&c.joints[i].x, &c.joints[i].p, c.snap_scale(i)),
        Filters::EkfGyro(c) => of(&c.joints[i].x, &c.joints[i].p, c.snap_scale(i)),
        Filters::EkfFull(f) => {
            let s = f.state();
            (
                SVector::<f64, 4>::from_fn(|r, _| s[4 * i + r]),
                SMatrix::<f64, 4, 4>::from_fn(|r, c| f.covariance(4 * i + r, 4 * i + c)),
                1.0,
            )
        }
        Filters::Kf(f) => of(&f[i].x, &f[i].p, 1.0),
        _ => (SVector::zeros(), SMatrix::zeros(), 1.0),
    }
}

/// `(estimate, std, bias)` of joint `i`.
fn joint_output(
    filters: &Filters,
    i: usize,
    sigma_q: f64,
    (gv, ga): (f64, f64),
) -> (JointDerivatives, JointDerivatives, Vector3<f64>) {
    fn from_x(x: &[f64]) -> JointDerivatives {
        JointDerivatives {
            q: x[0],
            qd: x[1],
            qdd: x[2],
        }
    }
    fn std_from_p<const N: usize>(p: &SMatrix<f64, N, N>) -> JointDerivatives {
        JointDerivatives {
            q: p[(0, 0)].max(0.0).sqrt(),
            qd: p[(1, 1)].max(0.0).sqrt(),
            qdd: p[(2, 2)].max(0.0).sqrt(),
        }
    }
    let lin_std = JointDerivatives {
        q: sigma_q,
        qd: sigma_q * gv,
        qdd: sigma_q * ga,
    };
    match filters {
        Filters::Ekf(c) => (
            from_x(c.joints[i].x.as_slice()),
            std_from_p(&c.joints[i].p),
            c.bias(i),
        ),
        Filters::EkfGyro(c) => (
            from_x(c.joints[i].x.as_slice()),
            std_from_p(&c.joints[i].p),
            c.bias(i),
        ),
        Filters::EkfNoBias(c) => (
            from_x(c.joints[i].x.as_slice()),
            std_from_p(&c.joints[i].p),
            c.bias(i),
        ),
        Filters::EkfFull(f) => {
            let ([q, qd, qdd], [sq, sqd, sqdd]) = (f.joint_state(i), f.joint_std(i));
            (
                JointDerivatives { q, qd, qdd },
                JointDerivatives {
                    q: sq,
                    qd: sqd,
                    qdd: sqdd,
                },
                f.bias(i),
            )
        }
        Filters::Kf(f) => (
            from_x(f[i].x.as_slice()),
            std_from_p(&f[i].p),
            Vector3::zeros(),
        ),
        Filters::CaKf(f) => (
            from_x(f[i].x.as_slice()),
            std_from_p(&f[i].p),
            Vector3::zeros(),
        ),
        Filters::Fd(f) => (f[i].current(), lin_std, Vector3::zeros()),
        Filters::FdButterworth(f) => (f[i].current(), lin_std, Vector3::zeros()),
        Filters::SavitzkyGolay(f) => (f[i].current(), lin_std, Vector3::zeros()),
        Filters::Levant(f) => (
            f[i].current(),
            JointDerivatives::default(),
            Vector3::zeros(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The offline full-state RTS of `ekf_full` does not depend on how the record is cut into
    /// segments (checkpoints every step, every 17, one segment): the same bits; it smooths (the
    /// first step's state differs from the filter's), the last step is the filter's.
    #[test]
    fn full_state_rts_is_the_same_for_any_segment_length() {
        let steps: Vec<(f64, Measurement)> = (0..300)
            .map(|k| {
                let t = k as f64 * 1e-3;
                let mut m = Measurement::zeros(7);
                for i in 0..7 {
                    m.q_meas[i] = 0.3 * (t * (1.0 + i as f64)).sin();
                    m.acc[i] =
                        Vector3::new(0.1 * (t + i as f64).cos(), 9.81 * (0.2 * t).cos(), 0.3);
                }
                (if k % 3 == 0 { 5e-4 } else { 1e-3 }, m)
            })
            .collect();
        let config = EstimatorConfig::with_kind(EstimatorKind::EkfFull);
        let run = |segment: usize| {
            JointStateEstimator::new(config.clone())
                .expect("valid")
                .full_state_rts(&steps, segment)
        };
        let bits = |(f, s): &(Vec<Estimate>, Vec<SmoothedEstimate>)| -> Vec<u64> {
            f.iter()
                .flat_map(|e| e.qdd.clone())
                .chain(
                    s.iter()
                        .flat_map(|e| [e.qdd.clone(), e.qdd_std.clone()].concat()),
                )
                .map(f64::to_bits)
                .collect()
        };
        let one = run(300);
        for segment in [1, 17] {
            assert!(bits(&run(segment)) == bits(&one), "segment {segment}");
        }
        let (f, s) = &one;
        assert_eq!(s[299].qdd, f[299].qdd);
        assert_ne!(s[150].qdd, f[150].qdd);
        assert!(
            s[150]
                .qdd_std
                .iter()
                .zip(&f[150].qdd_std)
                .all(|(a, b)| a <= b)
        );
    }
}
