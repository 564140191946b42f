//! Estimator selection and configuration (serde), with validation that names the bad field.

use std::fmt;
use std::str::FromStr;

use crate::MAX_JOINTS;
use crate::fault::{FaultDetectionConfig, MAX_WINDOW};
use kinematics::{DhJoint, GRAVITY, JointFrame, RobotPreset, SensorPose};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Which estimator [`crate::JointStateEstimator`] runs (all on the same measurements).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The paper's EKF chain: encoder + link accelerometers (eqs. 2–4, 8).
    Ekf,
    /// The paper's constant-jerk KF on the encoder alone (eq. 1).
    Kf,
    /// Backward differences.
    Fd,
    /// Backward differences + 2nd-order Butterworth.
    FdButterworth,
    /// Constant-acceleration KF on the encoder alone.
    CaKf,
    /// Causal Savitzky–Golay.
    SavitzkyGolay,
    /// Levant's robust exact differentiator, order 2.
    Levant,
    /// One EKF over every joint's constant-jerk states and every bias state, corrected by every
    /// encoder and every accelerometer axis with the exact Jacobian of the whole chain
    /// ([`crate::ekf_full`], issue 13).
    EkfFull,
}

impl EstimatorKind {
    /// Every kind, in the order of the documentation.
    pub const ALL: [Self; 8] = [
        Self::Ekf,
        Self::Kf,
        Self::Fd,
        Self::FdButterworth,
        Self::CaKf,
        Self::SavitzkyGolay,
        Self::Levant,
        Self::EkfFull,
    ];

    /// The parameter string: `"ekf"`, `"kf"`, `"fd"`, `"fd_butterworth"`, `"ca_kf"`,
    /// `"savitzky_golay"`, `"levant"`, `"ekf_full"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Ekf => "ekf",
            Self::Kf => "kf",
            Self::Fd => "fd",
            Self::FdButterworth => "fd_butterworth",
            Self::CaKf => "ca_kf",
            Self::SavitzkyGolay => "savitzky_golay",
            Self::Levant => "levant",
            Self::EkfFull => "ekf_full",
        }
    }
}

impl fmt::Display for EstimatorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// An unknown estimator name.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("unknown {what} {name:?} (expected one of: {expected})")]
pub struct ParseNameError {
    /// What was parsed ("estimator kind").
    pub what: &'static str,
    /// The rejected string.
    pub name: String,
    /// The accepted names, comma-separated.
    pub expected: &'static str,
}

impl FromStr for EstimatorKind {
    type Err = ParseNameError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|k| k.as_str() == s)
            .ok_or_else(|| ParseNameError {
                what: "estimator kind",
                name: s.to_owned(),
                expected: "ekf, kf, fd, fd_butterworth, ca_kf, savitzky_golay, levant, ekf_full",
            })
    }
}

/// The chain geometry the EKF uses: a preset, explicit modified-DH joints, or explicit joint
/// frames (DH or placements, as a URDF gives). Its length is the estimator's joint count n.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainSpec {
    /// A named preset (`{"preset": "table_one"}`).
    Preset(RobotPreset),
    /// Explicit joints 1..n (`{"dh": [{"a": …, "alpha": …, "d": …, "theta_offset": …}, …]}`).
    Dh(Vec<DhJoint>),
    /// Explicit joint frames 1..n, each DH or a placement (`{"joints": [{"rotation": [[…], …],
    /// "translation": [x, y, z]}, …]}`; see `kinematics::JointFrame`).
    Joints(Vec<JointFrame>),
}

impl ChainSpec {
    /// The joint frames 1..n.
    #[must_use]
    pub fn joints(&self) -> Vec<JointFrame> {
        match self {
            Self::Preset(p) => p.chain().joints,
            Self::Dh(j) => j.iter().copied().map(JointFrame::Dh).collect(),
            Self::Joints(j) => j.clone(),
        }
    }

    /// The number of joints n.
    #[must_use]
    pub fn joint_count(&self) -> usize {
        match self {
            Self::Preset(p) => p.chain().joints.len(),
            Self::Dh(j) => j.len(),
            Self::Joints(j) => j.len(),
        }
    }
}

/// Initial standard deviations of the filter states (the covariance is diagonal at start and
/// after a re-initialisation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct InitialStd {
    /// `q` \[rad\].
    pub q: f64,
    /// `q̇` \[rad/s\].
    pub qd: f64,
    /// `q̈` \[rad/s²\].
    pub qdd: f64,
    /// `q⃛` \[rad/s³\].
    pub qddd: f64,
    /// Accelerometer bias, per axis \[m/s²\].
    pub bias: f64,
    /// Gyro bias, per axis \[rad/s\] (`use_gyro`). Default 0.02: the BMI088's ±1 °/s
    /// zero-rate offset (`fmu-src/plant/MODEL.md` §4.6).
    pub gyro_bias: f64,
}

impl Default for InitialStd {
    fn default() -> Self {
        Self {
            q: 1e-3,
            qd: 1.0,
            qdd: 10.0,
            qddd: 300.0,
            bias: 0.3,
            gyro_bias: 0.02,
        }
    }
}

/// One LSB of the paper's 16-bit encoder over 2π \[rad\].
pub const ENCODER_LSB: f64 = 2.0 * std::f64::consts::PI / 65536.0;

/// Full swing of the ADXL326 0 g offset over the paper's temperature cycle: 1 mg/°C × 25 °C
/// \[m/s²\] (`fmu-src/plant/MODEL.md` §4.3).
pub const BIAS_SWING: f64 = 25e-3 * 9.81;

/// Everything [`crate::JointStateEstimator::new`] needs. Defaults are the paper's sensor figures
/// (`fmu-src/plant/MODEL.md` §4.1, §4.3) and the tuning the accuracy study uses.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EstimatorConfig {
    /// Which estimator runs.
    pub kind: EstimatorKind,
    /// Kinematic chain; its length is the joint count n of every estimator (the geometry
    /// itself is used by the EKF only).
    pub chain: ChainSpec,
    /// Nominal accelerometer pose on each link 1..n (EKF only), paper eq. 7.
    pub sensor_poses: Vec<SensorPose>,
    /// Nominal accelerometer bias of each sensor 1..n, sensor axes \[m/s²\]: the constant bias
    /// without bias states, the initial bias estimate with them.
    pub sensor_biases: Vec<Vector3<f64>>,
    /// Which links carry a sensor (accelerometer, and gyro with `use_gyro`), 1..n; empty (the
    /// default): every link (issue 14). A link without one is never read (its inputs are
    /// ignored, no invalid-reading flags, no fault detection): in `ekf` its joint takes the
    /// encoder-only update and hands on the model-based virtual sensor (as for a non-finite
    /// reading, `METHOD.md` §7); `ekf_full` simply has no rows for it (the sensors further out
    /// still inform its joint).
    pub sensor_mounted: Vec<bool>,
    /// Gravity in the base frame \[m/s²\].
    pub gravity: Vector3<f64>,
    /// Encoder noise standard deviation \[rad\]; default 3 LSB of 16 bit.
    pub sigma_q: f64,
    /// Accelerometer noise standard deviation per axis and 1 kHz sample \[m/s²\], white-noise
    /// equivalent. Default 0.066 from the ADXL326 density `N` = 300 µg/√Hz (X, Y; Z is 350,
    /// `fmu-src/plant/MODEL.md` §4.3): `N √(f_s/2)` = 300e-6 · 9.80665 · √500. The per-sample RMS
    /// after the sensor's 300 Hz filter is smaller (0.054), but those samples are positively
    /// correlated; a filter that averages many samples sees the low-frequency density, which is
    /// what this figure matches (measured on the accuracy study: median q̈ RMSE 0.331 with
    /// 0.066, 0.334 with 0.054).
    pub sigma_a: f64,
    /// Time constant of the encoder's first-order low-pass \[s\], modelled in the KF/EKF
    /// measurement row `[1, −τ, τ², −τ³]`; default `1/(2π·300 Hz)`, 0 turns it off.
    pub encoder_lag: f64,
    /// Delay of the accelerometer readings \[s\]: the EKF evaluates the accelerometer model at
    /// `t − δ` (`F(−δ) x`); default the low-frequency group delay `√2 / (2π · 300 Hz)` of the
    /// ADXL326's second-order 300 Hz filter, 0 turns it off.
    pub accelerometer_delay: f64,
    /// Scale of the upstream (virtual-sensor) variance terms in the EKF's accelerometer noise
    /// (1 = the first-order propagation of the module doc of [`crate::ekf`]). Default 0.3,
    /// grid-searched on the accuracy study (0.3, 0.5, 1, 3: median q̈ RMSE 0.331, 0.335, 0.421,
    /// 0.736).
    /// The first-order terms are a rough, isotropic figure: they add the upstream `ω̇` error over
    /// the virtual-sensor lever and over `^iX_S` as if independent, while in the model they
    /// enter together, through the vector from sensor i−1 to sensor i (`δω̇ × (lever + R X_S)`),
    /// which the default mounting keeps short (`plant::default_nominal_poses`); on this study
    /// they overstate the upstream error. (On the earlier 0.1–2 Hz excitation with a 3–15 cm
    /// mounting, 3 was best: the optimum depends on the motion and the mounting.)
    pub virtual_sensor_variance_scale: f64,
    /// White-snap density `S` of the EKF \[(rad/s⁴)²·s\]. Default 1e6, grid-searched on the
    /// accuracy study's 1–6 Hz multi-sine (5e5, 1e6, 2e6: median q̈ RMSE 0.335, 0.331, 0.332);
    /// gentler motions want less (3e3 was best on a 0.1–2 Hz multi-sine).
    pub snap_density: f64,
    /// White-snap density `S` of `ekf_full` \[(rad/s⁴)²·s\] (its own: the full filter sees
    /// every accelerometer through the exact chain model and wants another trade-off than the
    /// chain). Default 1e6 (see `METHOD.md`, "ekf_full", for the grid).
    pub ekf_full_snap_density: f64,
    /// Random-walk density of `ekf_full`'s bias states \[(m/s²)²/s\]. Default 3e-3, as the
    /// chain's `bias_random_walk_density` (`METHOD.md`, "ekf_full").
    pub ekf_full_bias_density: f64,
    /// White-snap density `S` of the constant-jerk KF baseline. Default 6e5: its best median
    /// q̈ RMSE on the accuracy study, grid-searched like the EKF's (1e5, 2e5, 3e5, 4e5, 5e5,
    /// 6e5, 7e5, 8e5, 1e6, 2e6: 2.27, 2.03, 1.94, 1.90, 1.881, 1.879, 1.885, 1.90, 1.93, 2.14
    /// rad/s²), inside the typical 1e5–1e6 (`fmu-src/estimator/METHOD.md` §10).
    pub kf_snap_density: f64,
    /// White-jerk density of the constant-acceleration KF baseline.
    pub ca_jerk_density: f64,
    /// Random-walk density of the bias states \[(m/s²)²/s\]. Sizing from the drift: a walk
    /// whose standard deviation reaches the full ±25 mg swing over a quarter (π s) of the 4π s
    /// temperature cycle has `BIAS_SWING²/π ≈ 0.019`; the accuracy study (Table I arm,
    /// multi-sine) is best at 1e-3–3e-3 (grid 1e-3, 3e-3, 1e-2: median q̈ RMSE 0.327, 0.331,
    /// 0.353; the 1 % between the first two is inside the seed-to-seed spread, and 3e-3 follows
    /// faster drifts; the drift is smooth: its rate is at most 0.12 m/s³, a walk of 3e-3 spreads
    /// 0.055 m/s² per second), the default.
    pub bias_random_walk_density: f64,
    /// Estimate accelerometer biases online as random walks (on by default). Off: the nominal
    /// biases are trusted as constants.
    pub bias_states: bool,
    /// Initial standard deviations.
    pub initial_std: InitialStd,
    /// Butterworth cut-off for the velocity \[Hz\] (`fd_butterworth`).
    pub butterworth_velocity_cutoff: f64,
    /// Butterworth cut-off for the acceleration \[Hz\] (`fd_butterworth`).
    pub butterworth_acceleration_cutoff: f64,
    /// Savitzky–Golay window length N (samples).
    pub savgol_window: usize,
    /// Savitzky–Golay polynomial order p.
    pub savgol_order: usize,
    /// Levant Lipschitz constant L \[rad/s³\].
    pub levant_lipschitz: f64,
    /// Levant Euler sub-steps per sample.
    pub levant_substeps: u32,
    /// NIS divergence test window (steps); 0 disables the test.
    pub divergence_window: u32,
    /// Divergence when the windowed mean NIS per degree of freedom exceeds this (a consistent
    /// filter has 1). Default 100; in the accuracy study the largest 200-step window reaches
    /// 1.3 (KF), 1.0 (EKF) and 27 (EKF without bias states, under the temperature drift).
    pub divergence_nis_ratio: f64,
    /// Fuse a rate gyro per link (`ekf` and `ekf_full`; inputs `gyro[i]`, in the
    /// accelerometer's sensor frame, issue 15). `ekf`: the gyro row along joint i's axis in
    /// joint i's update, `^SR_i ω_i(q_i, q̇_i) + b_g`, and the measured `ω_i` (bias removed)
    /// handed on in the chain's message; `ekf_full`: all three axes of every gyro, through the
    /// whole chain's Jacobian, with 3 gyro-bias states per link. Off by default.
    pub use_gyro: bool,
    /// Gyro noise standard deviation per axis and 1 kHz sample \[rad/s\], white-noise
    /// equivalent as `sigma_a`: `N √(f_s/2)` = 2.44e-4 · √500 = 5.5e-3 (BMI088 density,
    /// `fmu-src/plant/MODEL.md` §4.6).
    pub sigma_g: f64,
    /// Delay of the gyro readings \[s\] (the model is evaluated at `t − δ_g`); default the
    /// low-frequency group delay `√2 / (2π · 230 Hz)` = 9.786e-4 s of the BMI088's second-order
    /// 230 Hz filter (to four digits, a number JSON round-trips).
    pub gyro_delay: f64,
    /// Random-walk density of the gyro-bias estimates \[(rad/s)²/s\]. Default 1e-6
    /// (grid on the accuracy study with gyros, 4 seeds, median q̇ RMSE ratio to `ekf` without
    /// gyros: 1e-7 0.66, 1e-6 0.50, 1e-5 0.51 on seed 1; the temperature drift's
    /// ±6.5e-3 rad/s over a quarter cycle would suggest `(6.5e-3)²/π` = 1.3e-5, but the
    /// encoder observes the bias only slowly).
    pub gyro_bias_density: f64,
    /// Nominal gyro bias of each sensor 1..n, sensor axes \[rad/s\] (initial estimate); empty
    /// (the default): zero for every sensor.
    pub gyro_biases: Vec<Vector3<f64>>,
    /// Sensor fault detection and isolation (issue 15; off by default): [`crate::fault`].
    pub fault_detection: FaultDetectionConfig,
    /// Fixed-lag smoothing (issue 13) \[s\]: `0` off (the default), up to
    /// [`MAX_SMOOTHER_LAG`]. With a lag `L` the estimate also carries the smoothed state at
    /// `t − L` (`Estimate::smoothed`): each joint's `(q, q̇, q̈, q⃛)` of the `kf`, `ekf` or
    /// `ekf_full` posterior smoothed back over the last `L` by RTS ([`crate::smoother`];
    /// `METHOD.md` §14). The other kinds ignore it.
    pub smoother_lag: f64,
    /// Self-calibrating standard deviations (issue 13; off by default; a stepped estimator
    /// needs `smoother_lag > 0`, [`crate::JointStateEstimator::new`] refuses it without; like
    /// the lag it applies to `kf`, `ekf`, `ekf_full`). Per joint and per
    /// `q`, `q̇`, `q̈`, the fixed-lag smoother's correction `x_f − x_s` at `t − L` is compared
    /// with the variance the model gives it, `P_f − P_s`; every reported standard deviation
    /// of that quantity (filtered and smoothed) is multiplied by
    /// `α = √(Σ w (x_f − x_s)² / Σ w (P_f − P_s))` over the last
    /// [`Self::adaptive_std_window`]. The estimates are unchanged. Offline
    /// ([`crate::JointStateEstimator::estimate_and_smooth`]) `α` comes from the whole record's
    /// RTS corrections and no lag is needed. `METHOD.md` §14.1.
    pub adaptive_std: bool,
    /// Time constant of `adaptive_std`'s exponentially weighted sums \[s\] (> 0; default 2).
    /// Until the run is one window old the scale is 1.
    pub adaptive_std_window: f64,
}

/// The longest [`EstimatorConfig::smoother_lag`] \[s\].
pub const MAX_SMOOTHER_LAG: f64 = 0.1;

/// Nominal sensor poses of the default robot (the Table I arm), link 1..7 `(d_S, θ_S, r_S, α_S)`: the same table as
/// the plant's nominal mounting (`plant::default_nominal_poses`, which documents the design;
/// equality checked by a test). Points `^iX_S` \[m\]: (−0.105, 0.2, 0), (0, 0.185, −0.2),
/// (0, 0.2, −0.185), (0, −0.185, 0.2), (0, 0.2, −0.175), (0.2, 0.05, 0), (0.2, 0, 0.08), each
/// about 0.2 m from its joint axis, sensors 2|3, 4|5 and 6|7 in pairs across joints 3, 5, 7.
#[must_use]
pub fn default_sensor_poses() -> Vec<SensorPose> {
    vec![
        SensorPose::from_position([-0.105, 0.2, 0.0], 0.0),
        SensorPose::from_position([0.0, 0.185, -0.2], 0.0),
        SensorPose::from_position([0.0, 0.2, -0.185], 0.0),
        SensorPose::from_position([0.0, -0.185, 0.2], 0.0),
        SensorPose::from_position([0.0, 0.2, -0.175], 0.0),
        SensorPose::from_position([0.2, 0.05, 0.0], 0.0),
        SensorPose::from_position([0.2, 0.0, 0.08], 0.0),
    ]
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        Self {
            kind: EstimatorKind::Ekf,
            chain: ChainSpec::Preset(RobotPreset::TableOne),
            sensor_poses: default_sensor_poses(),
            sensor_biases: vec![Vector3::zeros(); 7],
            sensor_mounted: Vec::new(),
            gravity: GRAVITY,
            sigma_q: 3.0 * ENCODER_LSB,
            sigma_a: 0.066,
            encoder_lag: 1.0 / (2.0 * std::f64::consts::PI * 300.0),
            accelerometer_delay: std::f64::consts::SQRT_2 / (2.0 * std::f64::consts::PI * 300.0),
            virtual_sensor_variance_scale: 0.3,
            snap_density: 1e6,
            kf_snap_density: 6e5,
            ekf_full_snap_density: 1e6,
            ekf_full_bias_density: 3e-3,
            ca_jerk_density: 3e2,
            bias_random_walk_density: 3e-3,
            bias_states: true,
            initial_std: InitialStd::default(),
            butterworth_velocity_cutoff: 40.0,
            butterworth_acceleration_cutoff: 25.0,
            savgol_window: 61,
            savgol_order: 3,
            levant_lipschitz: 500.0,
            levant_substeps: 10,
            divergence_window: 200,
            divergence_nis_ratio: 100.0,
            use_gyro: false,
            sigma_g: 5.5e-3,
            gyro_delay: 9.786e-4,
            gyro_bias_density: 1e-6,
            gyro_biases: Vec::new(),
            fault_detection: FaultDetectionConfig::default(),
            smoother_lag: 0.0,
            adaptive_std: false,
            adaptive_std_window: 2.0,
        }
    }
}

/// Renders `[i]` for an array field, nothing for a scalar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Index(pub Option<usize>);

impl fmt::Display for Index {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(i) => write!(f, "[{i}]"),
            None => Ok(()),
        }
    }
}

/// A configuration field that failed validation.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    /// A number is NaN or infinite.
    #[error("{field}{index} is not finite ({value})")]
    NonFinite {
        /// Field name as in the serde form (dotted for nested fields).
        field: &'static str,
        /// Array index, if the field is an array.
        index: Index,
        /// The offending value.
        value: f64,
    },
    /// A number must be strictly positive.
    #[error("{field}{index} = {value} must be > 0")]
    NotPositive {
        /// Field name.
        field: &'static str,
        /// Array index, if any.
        index: Index,
        /// The offending value.
        value: f64,
    },
    /// A number must be non-negative.
    #[error("{field}{index} = {value} must be >= 0")]
    Negative {
        /// Field name.
        field: &'static str,
        /// Array index, if any.
        index: Index,
        /// The offending value.
        value: f64,
    },
    /// A chain has no joints or more than [`MAX_JOINTS`].
    #[error("{field} has {n} joints (expected 1 ..= {max})", max = MAX_JOINTS)]
    JointCount {
        /// Field name.
        field: &'static str,
        /// The number of joints found.
        n: usize,
    },
    /// A per-joint list does not have one entry per joint of the chain.
    #[error("{field} has {len} entries for {joints} joints")]
    Length {
        /// Field name.
        field: &'static str,
        /// The number of entries found.
        len: usize,
        /// The joint count n.
        joints: usize,
    },
    /// A matrix that must be a rotation is not orthonormal with determinant +1.
    #[error("{field}{index} is not a rotation (|RᵀR − I| = {deviation:e}, or det R < 0)")]
    NotARotation {
        /// Field name.
        field: &'static str,
        /// Array index.
        index: Index,
        /// The largest entry of `RᵀR − I`.
        deviation: f64,
    },
    /// An integer is out of its range.
    #[error("{field} = {value} is out of range ({expected})")]
    OutOfRange {
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: u64,
        /// The accepted range, in words.
        expected: &'static str,
    },
    /// An option that needs another one.
    #[error("{field} needs {needs}")]
    Requires {
        /// Field name.
        field: &'static str,
        /// What it needs, in words.
        needs: &'static str,
    },
    /// A real number is out of its range.
    #[error("{field} = {value} is out of range ({expected})")]
    RealOutOfRange {
        /// Field name.
        field: &'static str,
        /// The offending value.
        value: f64,
        /// The accepted range, in words.
        expected: &'static str,
    },
}

/// Every number of a joint frame.
fn joint_numbers(j: &JointFrame) -> Vec<f64> {
    match j {
        JointFrame::Dh(d) => vec![d.a, d.alpha, d.d, d.theta_offset],
        JointFrame::Placement {
            rotation,
            translation,
        } => rotation
            .matrix()
            .iter()
            .chain(translation.iter())
            .copied()
            .collect(),
    }
}

fn finite(field: &'static str, index: Option<usize>, value: f64) -> Result<(), ConfigError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ConfigError::NonFinite {
            field,
            index: Index(index),
            value,
        })
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), ConfigError> {
    finite(field, None, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(ConfigError::NotPositive {
            field,
            index: Index(None),
            value,
        })
    }
}

fn non_negative(field: &'static str, value: f64) -> Result<(), ConfigError> {
    finite(field, None, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(ConfigError::Negative {
            field,
            index: Index(None),
            value,
        })
    }
}

impl EstimatorConfig {
    /// The default configuration (tuning, sensor figures) for another chain, with its nominal
    /// sensor poses (one per joint) and zero nominal biases. Not validated (see
    /// [`Self::validate`]).
    #[must_use]
    pub fn for_chain(chain: ChainSpec, sensor_poses: Vec<SensorPose>) -> Self {
        Self {
            chain,
            sensor_biases: vec![Vector3::zeros(); sensor_poses.len()],
            sensor_poses,
            ..Self::default()
        }
    }

    /// The joint count n (the chain's length).
    #[must_use]
    pub fn joint_count(&self) -> usize {
        self.chain.joint_count()
    }

    /// The default configuration with another estimator kind.
    #[must_use]
    pub fn with_kind(kind: EstimatorKind) -> Self {
        Self {
            kind,
            ..Self::default()
        }
    }

    /// Check every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let n = self.joint_count();
        if !(1..=MAX_JOINTS).contains(&n) {
            return Err(ConfigError::JointCount { field: "chain", n });
        }
        let per_joint = [
            ("sensor_poses", self.sensor_poses.len()),
            ("sensor_biases", self.sensor_biases.len()),
        ];
        for (field, len) in per_joint {
            if len != n {
                return Err(ConfigError::Length {
                    field,
                    len,
                    joints: n,
                });
            }
        }
        if !self.sensor_mounted.is_empty() && self.sensor_mounted.len() != n {
            return Err(ConfigError::Length {
                field: "sensor_mounted",
                len: self.sensor_mounted.len(),
                joints: n,
            });
        }
        if let ChainSpec::Dh(joints) = &self.chain {
            for (i, j) in joints.iter().enumerate() {
                finite("chain.dh.a", Some(i), j.a)?;
                finite("chain.dh.alpha", Some(i), j.alpha)?;
                finite("chain.dh.d", Some(i), j.d)?;
                finite("chain.dh.theta_offset", Some(i), j.theta_offset)?;
            }
        }
        if let ChainSpec::Joints(joints) = &self.chain {
            for (i, j) in joints.iter().enumerate() {
                if let Some(v) = joint_numbers(j).into_iter().find(|v| !v.is_finite()) {
                    finite("chain.joints", Some(i), v)?;
                }
                if let JointFrame::Placement { rotation, .. } = j {
                    let r = rotation.matrix();
                    let off = (r.transpose() * r - nalgebra::Matrix3::identity()).amax();
                    if off > 1e-9 || r.determinant() < 0.0 {
                        return Err(ConfigError::NotARotation {
                            field: "chain.joints.rotation",
                            index: Index(Some(i)),
                            deviation: off,
                        });
                    }
                }
            }
        }
        for (i, p) in self.sensor_poses.iter().enumerate() {
            finite("sensor_poses.d", Some(i), p.d)?;
            finite("sensor_poses.theta", Some(i), p.theta)?;
            finite("sensor_poses.r", Some(i), p.r)?;
            finite("sensor_poses.alpha", Some(i), p.alpha)?;
        }
        for (i, b) in self.sensor_biases.iter().enumerate() {
            for v in b.iter() {
                finite("sensor_biases", Some(i), *v)?;
            }
        }
        for v in self.gravity.iter() {
            finite("gravity", None, *v)?;
        }
        positive("sigma_q", self.sigma_q)?;
        positive("sigma_a", self.sigma_a)?;
        non_negative("encoder_lag", self.encoder_lag)?;
        non_negative("accelerometer_delay", self.accelerometer_delay)?;
        non_negative(
            "virtual_sensor_variance_scale",
            self.virtual_sensor_variance_scale,
        )?;
        positive("snap_density", self.snap_density)?;
        positive("kf_snap_density", self.kf_snap_density)?;
        positive("ekf_full_snap_density", self.ekf_full_snap_density)?;
        positive("ekf_full_bias_density", self.ekf_full_bias_density)?;
        positive("ca_jerk_density", self.ca_jerk_density)?;
        positive("bias_random_walk_density", self.bias_random_walk_density)?;
        positive("initial_std.q", self.initial_std.q)?;
        positive("initial_std.qd", self.initial_std.qd)?;
        positive("initial_std.qdd", self.initial_std.qdd)?;
        positive("initial_std.qddd", self.initial_std.qddd)?;
        positive("initial_std.bias", self.initial_std.bias)?;
        positive(
            "butterworth_velocity_cutoff",
            self.butterworth_velocity_cutoff,
        )?;
        positive(
            "butterworth_acceleration_cutoff",
            self.butterworth_acceleration_cutoff,
        )?;
        if self.savgol_window < 2 || self.savgol_window > 10_000 {
            return Err(ConfigError::OutOfRange {
                field: "savgol_window",
                value: self.savgol_window as u64,
                expected: "2 ..= 10000",
            });
        }
        if self.savgol_order > 5 || self.savgol_order >= self.savgol_window {
            return Err(ConfigError::OutOfRange {
                field: "savgol_order",
                value: self.savgol_order as u64,
                expected: "<= 5 and < savgol_window",
            });
        }
        positive("levant_lipschitz", self.levant_lipschitz)?;
        if self.levant_substeps == 0 || self.levant_substeps > 1000 {
            return Err(ConfigError::OutOfRange {
                field: "levant_substeps",
                value: u64::from(self.levant_substeps),
                expected: "1 ..= 1000",
            });
        }
        positive("divergence_nis_ratio", self.divergence_nis_ratio)?;
        if !self.gyro_biases.is_empty() && self.gyro_biases.len() != n {
            return Err(ConfigError::Length {
                field: "gyro_biases",
                len: self.gyro_biases.len(),
                joints: n,
            });
        }
        for (i, b) in self.gyro_biases.iter().enumerate() {
            for v in b.iter() {
                finite("gyro_biases", Some(i), *v)?;
            }
        }
        positive("sigma_g", self.sigma_g)?;
        non_negative("gyro_delay", self.gyro_delay)?;
        positive("gyro_bias_density", self.gyro_bias_density)?;
        positive("initial_std.gyro_bias", self.initial_std.gyro_bias)?;
        if !(0.0..=MAX_SMOOTHER_LAG).contains(&self.smoother_lag) {
            return Err(ConfigError::RealOutOfRange {
                field: "smoother_lag",
                value: self.smoother_lag,
                expected: "0 (off) ..= 0.1 s",
            });
        }
        positive("adaptive_std_window", self.adaptive_std_window)?;
        let f = &self.fault_detection;
        positive("fault_detection.false_alarm_rate", f.false_alarm_rate)?;
        if f.false_alarm_rate >= 0.5 {
            return Err(ConfigError::OutOfRange {
                field: "fault_detection.false_alarm_rate",
                value: 1,
                expected: "0 < rate < 0.5",
            });
        }
        if !(1..=MAX_WINDOW).contains(&f.window) {
            return Err(ConfigError::OutOfRange {
                field: "fault_detection.window",
                value: u64::from(f.window),
                expected: "1 ..= 1000",
            });
        }
        if f.confirm_steps == 0 {
            return Err(ConfigError::OutOfRange {
                field: "fault_detection.confirm_steps",
                value: 0,
                expected: ">= 1",
            });
        }
        if f.stuck_steps == 0 {
            return Err(ConfigError::OutOfRange {
                field: "fault_detection.stuck_steps",
                value: 0,
                expected: ">= 1",
            });
        }
        non_negative("fault_detection.recovery_time", f.recovery_time)?;
        non_negative("fault_detection.stuck_tolerance", f.stuck_tolerance)?;
        non_negative(
            "fault_detection.stuck_min_change_accel",
            f.stuck_min_change_accel,
        )?;
        non_negative(
            "fault_detection.stuck_min_change_gyro",
            f.stuck_min_change_gyro,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kind_names_round_trip_and_match_serde() {
        for k in EstimatorKind::ALL {
            assert_eq!(k.as_str().parse::<EstimatorKind>(), Ok(k));
            let json = serde_json::to_string(&k).expect("serialise");
            assert_eq!(json, format!("\"{}\"", k.as_str()));
        }
        let err = "ekff".parse::<EstimatorKind>().expect_err("must fail");
        assert!(err.to_string().contains("ekff"));
    }

    #[test]
    fn default_config_is_valid_and_round_trips_through_json() {
        let c = EstimatorConfig::default();
        c.validate().expect("valid");
        let json = serde_json::to_string(&c).expect("serialise");
        let back: EstimatorConfig = serde_json::from_str(&json).expect("deserialise");
        assert_eq!(back, c);
        // Partial JSON fills the rest from the defaults; presets by name.
        let partial: EstimatorConfig =
            serde_json::from_str(r#"{"kind": "fd_butterworth", "chain": {"preset": "panda"}}"#)
                .expect("partial");
        assert_eq!(partial.kind, EstimatorKind::FdButterworth);
        assert_eq!(partial.chain.joints(), kinematics::presets::panda().joints);
        assert_eq!(partial.joint_count(), 7);
        let json = serde_json::to_value(&c).expect("serialise");
        assert_eq!(json["chain"], serde_json::json!({"preset": "table_one"}));
        let e = serde_json::from_str::<EstimatorConfig>(r#"{"chain": {"preset": "lwr"}}"#)
            .expect_err("unknown preset");
        assert!(e.to_string().contains("unknown variant `lwr`"), "{e}");
        assert!(serde_json::from_str::<EstimatorConfig>(r#"{"sigma_qq": 1}"#).is_err());
    }

    /// Today's JSON forms (explicit DH joints, per-joint arrays) are read for any joint count;
    /// the per-joint lists must have one entry per joint, the chain 1..=12 joints.
    #[test]
    fn per_joint_fields_follow_the_chain_length() {
        let joint = r#"{"a": 0.1, "alpha": 1.5707963267948966, "d": 0.2, "theta_offset": 0.0}"#;
        let pose = r#"{"d": 0.0, "theta": 0.0, "r": 0.1, "alpha": 0.0}"#;
        let json = |joints: usize, poses: usize, biases: usize| {
            let list = |item: &str, k: usize| vec![item; k].join(", ");
            format!(
                r#"{{"chain": {{"dh": [{}]}}, "sensor_poses": [{}], "sensor_biases": [{}]}}"#,
                list(joint, joints),
                list(pose, poses),
                list("[0.01, 0.0, -0.02]", biases)
            )
        };
        for n in [1, 3, 7, 12] {
            let c: EstimatorConfig = serde_json::from_str(&json(n, n, n)).expect("parse");
            assert_eq!(c.joint_count(), n);
            c.validate().expect("valid");
            assert_eq!(c.sensor_biases[n - 1], Vector3::new(0.01, 0.0, -0.02));
            // The serialised form is the same shape.
            let back: EstimatorConfig =
                serde_json::from_str(&serde_json::to_string(&c).expect("serialise"))
                    .expect("parse back");
            assert_eq!(back, c);
        }
        let c: EstimatorConfig = serde_json::from_str(&json(3, 2, 3)).expect("parse");
        assert_eq!(
            c.validate().expect_err("short").to_string(),
            "sensor_poses has 2 entries for 3 joints"
        );
        let c: EstimatorConfig = serde_json::from_str(&json(3, 3, 4)).expect("parse");
        assert_eq!(
            c.validate().expect_err("long").to_string(),
            "sensor_biases has 4 entries for 3 joints"
        );
        // The default poses (seven) do not fit another chain.
        let c: EstimatorConfig =
            serde_json::from_str(&format!(r#"{{"chain": {{"dh": [{joint}, {joint}]}}}}"#))
                .expect("parse");
        assert!(matches!(
            c.validate(),
            Err(ConfigError::Length {
                field: "sensor_poses",
                len: 7,
                joints: 2
            })
        ));
        for n in [0, 13] {
            let c: EstimatorConfig = serde_json::from_str(&json(n, n, n)).expect("parse");
            assert_eq!(
                c.validate().expect_err("joint count").to_string(),
                format!("chain has {n} joints (expected 1 ..= 12)")
            );
        }
        // `for_chain`: the chain's poses, zero biases, the default tuning.
        let joints = vec![DhJoint::new(0.0, 0.0, 0.3); 2];
        let poses = vec![SensorPose::from_position([0.1, 0.0, 0.0], 0.0); 2];
        let c = EstimatorConfig::for_chain(ChainSpec::Dh(joints), poses.clone());
        c.validate().expect("valid");
        assert_eq!(c.sensor_poses, poses);
        assert_eq!(c.sensor_biases, vec![Vector3::zeros(); 2]);
        assert_eq!(c.snap_density, EstimatorConfig::default().snap_density);
    }

    #[test]
    fn validation_names_the_bad_field() {
        let c = EstimatorConfig {
            sigma_a: -1.0,
            ..EstimatorConfig::default()
        };
        let e = c.validate().expect_err("negative sigma_a");
        assert!(matches!(
            e,
            ConfigError::NotPositive {
                field: "sigma_a",
                ..
            }
        ));
        let mut c = EstimatorConfig::default();
        c.sensor_poses[3].alpha = f64::NAN;
        let e = c.validate().expect_err("NaN pose");
        assert_eq!(e.to_string(), "sensor_poses.alpha[3] is not finite (NaN)");
        let c = EstimatorConfig {
            savgol_order: 61,
            ..EstimatorConfig::default()
        };
        assert!(matches!(
            c.validate(),
            Err(ConfigError::OutOfRange {
                field: "savgol_order",
                ..
            })
        ));
        let mut c = EstimatorConfig::default();
        c.initial_std.qdd = 0.0;
        assert!(matches!(
            c.validate(),
            Err(ConfigError::NotPositive {
                field: "initial_std.qdd",
                ..
            })
        ));
    }
}
