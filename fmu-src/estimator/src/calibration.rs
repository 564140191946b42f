//! Accelerometer pose and bias calibration (paper Section III.C, eqs. 5–7).
//!
//! # Notation
//! One triaxial accelerometer S is fixed on link i. Its mounting is the paper's four DH-style
//! parameters plus a bias, seven constants with zero dynamics (eq. 6):
//! `x = [d_S, θ_S, r_S, α_S, b_x, b_y, b_z]ᵀ` (indices 0..6, [`PARAMETER_NAMES`]), with
//!
//! ```text
//! ^iX_S = [r_S, −d_S sin α_S, d_S cos α_S]ᵀ                   (7)  sensor point in frame i
//! ^iR_S = Rx(α_S) Rz(θ_S)                                          sensor axes in frame i
//! ```
//!
//! (the same convention as [`kinematics::SensorPose`]: `α_S` turns about the link's x axis,
//! `θ_S` then about the sensor's own z axis; a rotation about the link's y axis is not in the
//! family, so the four parameters cannot describe an arbitrary misalignment).
//!
//! # Measurement model during the excitation of one joint (eq. 5)
//! While joint j moves and every other joint is still, the frame of joint j *before* its
//! rotation is inertial (frame j−1 turned by `Rx(α_{j−1})`); the paper's world frame w sits
//! there. In frame j (which turns by `θ_j = q_j + θ₀,j` about its z axis):
//! `ω = q̇_j z`, `ω̇ = q̈_j z`, the origin is at rest, and the sensor point is
//! `P = ^jp_i + ^jR_i ^iX_S` (for the paper's case j = i: `P = ^iX_S`). Then
//!
//! ```text
//! ^j a_S = q̈_j z × P + q̇_j² z × (z × P) − Rz(θ_j)ᵀ g_j                 (5) (J_S q̈ + J̇_S q̇ − g)
//! ^S a   = ^S R_i · ^iR_j · ^j a_S + b                                 (5)
//! ```
//!
//! `g_j` is gravity in the joint frame at `θ_j = 0`, **computed once** from the still upstream
//! joints through the chain ([`ExcitationGeometry::from_chain`]); it is not estimated, because
//! two more unknowns (its direction) would be nearly confounded with `θ_S` and the bias.
//! The model is linear in a five-element feature vector of the motion,
//!
//! ```text
//! φ = [q̈_j, q̇_j², cos θ_j, sin θ_j, 1]ᵀ,      ^S a = W(x) φ,       W ∈ R^{3×5}
//! ```
//!
//! so the least-squares cost `Σ_k |y_k − W(x) φ_k|²` depends on the samples only through
//! `Σ φ φᵀ` (5×5), `Σ y φᵀ` (3×5) and `Σ y∘y` per window: [`SensorCalibrator`] keeps those
//! sufficient statistics (constant memory, no allocation, any number of samples) and the
//! Gauss–Newton normal equations `JᵀJ`, `Jᵀr` are formed from them exactly.
//!
//! # Estimator: batch MAP Levenberg–Marquardt (not an EKF)
//! The parameters are constants and all samples are available at the end of the excitation,
//! so the batch solution is the better choice: it iterates the linearisation to convergence
//! (an EKF with zero dynamics linearises once per sample around a still-wrong estimate and is
//! path dependent), and it yields the covariance and the observability of the whole window in
//! one 7×7 matrix. The objective is `S(x)/σ² + Σ_p ((x_p − x₀,p)/s_p)²` with the prior mean
//! `x₀` (the nominal mounting) and a weak prior `s_p` ([`CalibrationOptions::prior_std`]);
//! `σ²` is re-estimated from the residual, `σ̂² = S(x̂) / (3n − 7)`. The covariance is
//! `(JᵀJ/σ̂² + diag(s)⁻²)⁻¹`.
//!
//! # Observability
//! A parameter is *observable* when the data, not the prior, fixes it: posterior standard
//! deviation at most [`CalibrationOptions::observable_ratio`] (10 %) of the prior's.
//! Unobservable parameters are left exactly at the prior and the others are re-solved with
//! them pinned; their reported `std` is the posterior one (≈ the prior). Structural facts for a
//! single excited joint (the paper's procedure):
//! - The component of `P` along the joint axis never enters (`z × P`, `z × (z × P)`): with
//!   j = i that is `d_S cos α_S`. When `α_S ≈ 0` (a sensor offset along the joint axis),
//!   `d_S` is only seen through `−d_S sin α_S` and is unobservable; adding the samples of the
//!   *upstream* joint's window (whose axis is perpendicular in a twisted chain) makes it
//!   observable ([`ExcitationGeometry::from_chain`] with `joint < link`).
//! - For a joint with a vertical axis (joint 1) gravity is constant in the link frame: the
//!   sensor's tilt and the bias are separated only by the motion terms `q̈ r`, `q̇² r`, which
//!   needs a brisk excitation.
//!
//!
//! # The sensor's low-pass, matched on the features
//! The accelerometer's built-in low-pass (second order, 300 Hz) sees the true motion, while
//! the tracked `q̈` carries everything: on the flexible-joint plant the wrist joint rings near
//! 1 kHz (≈ 0.9 rad/s² RMS during its excitation), which the sensor attenuates about tenfold
//! and which a 1 kHz sampling of `q̈` aliases to low frequencies. Regressing the filtered
//! reading on the unfiltered feature shrinks the lever arm (−8 mm of a 32 mm `r_S` in the
//! test). Because `^S a = W φ` with constant `W`, the filtered reading is *exactly* `W` times
//! the filtered features: [`CalibrationOptions::feature_filter`] runs the same filter (a
//! second-order Butterworth, bilinear with pre-warped cut-off, at the rate samples are pushed)
//! on `φ`, and [`CalibrationOptions::decimation`] keeps one filtered sample in k for the
//! statistics, so that the accumulated residuals are nearly uncorrelated (the covariance
//! assumes white residuals).
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use kinematics::{Chain, DhJoint, SensorPose};
use nalgebra::{Cholesky, Matrix3, SMatrix, SVector, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

/// Number of calibrated parameters per sensor: `[d_S, θ_S, r_S, α_S, b_x, b_y, b_z]`.
pub const PARAMETERS: usize = 7;

/// Names of the parameters, in the order of [`SensorParameters::to_vector`].
pub const PARAMETER_NAMES: [&str; PARAMETERS] = ["d", "theta", "r", "alpha", "b_x", "b_y", "b_z"];

/// Most excitation windows one [`SensorCalibrator`] accumulates.
pub const MAX_WINDOWS: usize = 8;

/// Number of motion features `φ = [q̈, q̇², cos θ, sin θ, 1]`.
const FEATURES: usize = 5;

/// A parameter vector `x = [d_S, θ_S, r_S, α_S, b_x, b_y, b_z]ᵀ`.
pub type ParameterVector = SVector<f64, PARAMETERS>;
/// A 7×7 matrix over the parameters (normal matrix, covariance).
pub type ParameterMatrix = SMatrix<f64, PARAMETERS, PARAMETERS>;

type Features = SVector<f64, FEATURES>;
type FeatureMatrix = SMatrix<f64, FEATURES, FEATURES>;
type Model = SMatrix<f64, 3, FEATURES>;
type ColumnJacobian = SMatrix<f64, 3, PARAMETERS>;

const DEG: f64 = PI / 180.0;

/// Errors of the calibration.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum CalibrationError {
    /// [`SensorCalibrator::push`] before any [`SensorCalibrator::begin_window`].
    #[error("no excitation window: call begin_window before pushing samples")]
    NoWindow,
    /// More windows than [`MAX_WINDOWS`].
    #[error("at most {max} excitation windows per sensor")]
    TooManyWindows {
        /// [`MAX_WINDOWS`].
        max: usize,
    },
    /// A sample, geometry, prior or option is NaN or infinite (the sample is not used).
    #[error("{what} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
    },
    /// An option is out of its domain.
    #[error("calibration option `{option}` = {value}: {reason}")]
    InvalidOption {
        /// The option's name.
        option: &'static str,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A window geometry asked for a joint after the sensor's link, or out of the chain.
    #[error("excited joint {joint} and sensor link {link} (0-based) need joint <= link < {n}")]
    InvalidJoint {
        /// 0-based excited joint.
        joint: usize,
        /// 0-based sensor link.
        link: usize,
        /// Number of joints of the chain.
        n: usize,
    },
    /// Not enough samples for the seven parameters and the noise variance.
    #[error("{samples} samples accumulated; at least {needed} needed")]
    TooFewSamples {
        /// Samples accumulated.
        samples: usize,
        /// The minimum.
        needed: usize,
    },
    /// The normal matrix lost positive definiteness (non-finite statistics).
    #[error("normal equations are not positive definite")]
    NotPositiveDefinite,
    /// Levenberg–Marquardt stopped without meeting its tolerance.
    #[error("Levenberg–Marquardt did not converge in {iterations} iterations")]
    NotConverged {
        /// Iterations taken.
        iterations: usize,
    },
}

/// Errors reading a [`CalibrationFile`].
#[derive(thiserror::Error, Debug)]
pub enum CalibrationFileError {
    /// Not JSON of the expected shape.
    #[error("not a calibration file: {0}")]
    Json(#[from] serde_json::Error),
    /// The `format` field is not [`CALIBRATION_FORMAT`].
    #[error("format {found:?} is not {CALIBRATION_FORMAT}")]
    Format {
        /// The format found.
        found: String,
    },
    /// A link number is outside `1..=7` or repeated.
    #[error("sensor link {link} is out of 1..=7 or repeated")]
    Link {
        /// The offending link.
        link: usize,
    },
    /// A pose, bias or standard deviation is NaN or infinite.
    #[error("sensor on link {link}: {what} is not finite")]
    NonFinite {
        /// The link.
        link: usize,
        /// Which field.
        what: &'static str,
    },
}

/// One reading of the calibration excitation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationSample {
    /// Position `q_j` of the excited joint \[rad\] (without the DH offset).
    pub q: f64,
    /// Velocity `q̇_j` \[rad/s\].
    pub qd: f64,
    /// Acceleration `q̈_j` \[rad/s²\].
    pub qdd: f64,
    /// Accelerometer reading, sensor axes \[m/s²\].
    pub acc: Vector3<f64>,
}

/// What is fixed while one joint j moves and the others are still: gravity in the joint frame
/// at `θ_j = 0`, the joint's DH offset, and the pose of the sensor's link i in frame j.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ExcitationGeometry {
    /// `g_j = Rx(α_{j−1})ᵀ ^{j−1}R_0 g`: gravity in frame j at `θ_j = 0` \[m/s²\].
    pub gravity: Vector3<f64>,
    /// DH offset `θ₀,j` of the excited joint: `θ_j = q_j + θ₀,j` \[rad\].
    pub theta_offset: f64,
    /// `^jR_i`: axes of the sensor's link frame i in frame j (identity when j = i).
    pub link_rotation: Matrix3<f64>,
    /// `^jp_i`: origin of frame i in frame j \[m\] (zero when j = i).
    pub link_origin: Vector3<f64>,
}

impl Default for ExcitationGeometry {
    /// The sensor's own joint with a vertical axis: `g_j = [0, 0, −9.81]`, no offset.
    fn default() -> Self {
        Self::own_joint(kinematics::GRAVITY, 0.0)
    }
}

impl ExcitationGeometry {
    /// The paper's case: the excited joint is the sensor's own joint (j = i), with gravity `g_j`
    /// in the joint frame at `θ_j = 0` and the joint's DH offset.
    pub fn own_joint(gravity: Vector3<f64>, theta_offset: f64) -> Self {
        Self {
            gravity,
            theta_offset,
            link_rotation: Matrix3::identity(),
            link_origin: Vector3::zeros(),
        }
    }

    /// The geometry of exciting joint `joint` (0-based) for a sensor on link `link` (0-based,
    /// `joint <= link`), from the chain and the still posture `q` (the excited joint's entry is
    /// not used): gravity through the upstream joints, the pose of link `link` in the frame of
    /// `joint` through the joints in between.
    ///
    /// # Errors
    /// [`CalibrationError::InvalidJoint`] unless `joint <= link < N`;
    /// [`CalibrationError::NonFinite`] for a non-finite posture.
    pub fn from_chain<const N: usize>(
        chain: &Chain<N>,
        q: &SVector<f64, N>,
        joint: usize,
        link: usize,
    ) -> Result<Self, CalibrationError> {
        if joint > link || link >= N {
            return Err(CalibrationError::InvalidJoint { joint, link, n: N });
        }
        if q.iter().any(|v| !v.is_finite()) || chain.gravity.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NonFinite {
                what: "posture or gravity",
            });
        }
        // ^0R_{j−1}: the still upstream joints.
        let mut rot = Matrix3::identity();
        for k in 0..joint {
            rot *= chain.joints[k].rotation(q[k]).matrix();
        }
        let twist = DhJoint::new(0.0, chain.joints[joint].alpha, 0.0).rotation(0.0);
        // g_j = Rx(α_{j−1})ᵀ ^{j−1}R_0 g.
        let gravity = twist.matrix().transpose() * (rot.transpose() * chain.gravity);
        // ^jT_i through the still joints j+1..i.
        let mut link_rotation = Matrix3::identity();
        let mut link_origin = Vector3::zeros();
        for k in joint + 1..=link {
            link_origin += link_rotation * chain.joints[k].origin();
            link_rotation *= chain.joints[k].rotation(q[k]).matrix();
        }
        Ok(Self {
            gravity,
            theta_offset: chain.joints[joint].theta_offset,
            link_rotation,
            link_origin,
        })
    }

    fn is_finite(&self) -> bool {
        self.gravity.iter().all(|v| v.is_finite())
            && self.theta_offset.is_finite()
            && self.link_rotation.iter().all(|v| v.is_finite())
            && self.link_origin.iter().all(|v| v.is_finite())
    }
}

/// The seven calibrated quantities of one sensor: mounting and bias.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorParameters {
    /// Mounting `(d_S, θ_S, r_S, α_S)` (eq. 7).
    pub pose: SensorPose,
    /// Bias `b`, sensor axes \[m/s²\].
    pub bias: Vector3<f64>,
}

impl SensorParameters {
    /// `x = [d_S, θ_S, r_S, α_S, b_x, b_y, b_z]ᵀ`.
    pub fn to_vector(&self) -> ParameterVector {
        let p = &self.pose;
        ParameterVector::from([
            p.d,
            p.theta,
            p.r,
            p.alpha,
            self.bias.x,
            self.bias.y,
            self.bias.z,
        ])
    }

    /// The inverse of [`Self::to_vector`].
    pub fn from_vector(x: &ParameterVector) -> Self {
        Self {
            pose: SensorPose {
                d: x[0],
                theta: x[1],
                r: x[2],
                alpha: x[3],
            },
            bias: Vector3::new(x[4], x[5], x[6]),
        }
    }
}

/// Options of [`SensorCalibrator`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CalibrationOptions {
    /// Prior standard deviation of each parameter around the initial value
    /// (`[m, rad, m, rad, m/s², m/s², m/s²]`; default 10 mm, 5°, 10 mm, 5°, 0.5 m/s² ≈ 51 mg):
    /// a weak prior that only matters where the data say nothing.
    pub prior_std: [f64; PARAMETERS],
    /// A parameter is observable when its posterior std is at most this fraction of its prior
    /// std (default 0.1).
    pub observable_ratio: f64,
    /// First guess of the per-axis noise std `σ` \[m/s²\] (default 0.054, the ADXL326 after its
    /// 300 Hz filter); replaced by the residual estimate after the first solution.
    pub noise_std: f64,
    /// The sensor's low-pass, applied to the features at the push rate (default none).
    pub feature_filter: Option<FeatureFilter>,
    /// Keep one (filtered) sample in `decimation` for the statistics (default 1: all).
    pub decimation: usize,
    /// Iteration limit of Levenberg–Marquardt (default 100).
    pub max_iterations: usize,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        Self {
            prior_std: [0.01, 5.0 * DEG, 0.01, 5.0 * DEG, 0.5, 0.5, 0.5],
            observable_ratio: 0.1,
            noise_std: 0.054,
            feature_filter: None,
            decimation: 1,
            max_iterations: 100,
        }
    }
}

impl CalibrationOptions {
    /// Checks every option.
    ///
    /// # Errors
    /// [`CalibrationError::InvalidOption`] naming the first bad one.
    pub fn validate(&self) -> Result<(), CalibrationError> {
        let bad = |option, value, reason| {
            Err(CalibrationError::InvalidOption {
                option,
                value,
                reason,
            })
        };
        if let Some(&s) = self
            .prior_std
            .iter()
            .find(|s| !(s.is_finite() && **s > 0.0))
        {
            return bad("prior_std", s, "must be finite and > 0");
        }
        if !(self.observable_ratio > 0.0 && self.observable_ratio < 1.0) {
            return bad(
                "observable_ratio",
                self.observable_ratio,
                "must be in (0, 1)",
            );
        }
        if !(self.noise_std.is_finite() && self.noise_std > 0.0) {
            return bad("noise_std", self.noise_std, "must be finite and > 0");
        }
        if let Some(f) = &self.feature_filter {
            if !(f.sample_period.is_finite() && f.sample_period > 0.0) {
                return bad(
                    "feature_filter.sample_period",
                    f.sample_period,
                    "must be finite and > 0",
                );
            }
            if !(f.cutoff_hz > 0.0 && f.cutoff_hz * f.sample_period < 0.5) {
                return bad(
                    "feature_filter.cutoff_hz",
                    f.cutoff_hz,
                    "must be in (0, Nyquist)",
                );
            }
        }
        if self.decimation == 0 {
            return bad("decimation", 0.0, "must be >= 1");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be >= 1");
        }
        Ok(())
    }
}

/// The accelerometer's second-order Butterworth low-pass (bilinear transform, cut-off
/// pre-warped, `K = tan(π f_c h)`), run on the features at the rate samples are pushed:
/// `H(z) = b₀ (1 + 2z⁻¹ + z⁻²) / (1 + a₁ z⁻¹ + a₂ z⁻²)`, unit DC gain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FeatureFilter {
    /// Cut-off `f_c` \[Hz\] (300 for the ADXL326 model).
    pub cutoff_hz: f64,
    /// Interval between pushed samples `h` \[s\].
    pub sample_period: f64,
}

impl FeatureFilter {
    /// `(b₀, a₁, a₂)`.
    fn coefficients(&self) -> (f64, f64, f64) {
        let k = (PI * self.cutoff_hz * self.sample_period).tan();
        let (k2, s2k) = (k * k, std::f64::consts::SQRT_2 * k);
        let norm = 1.0 / (1.0 + s2k + k2);
        (k2 * norm, 2.0 * (k2 - 1.0) * norm, (1.0 - s2k + k2) * norm)
    }
}

/// Result of [`SensorCalibrator::solve`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorCalibration {
    /// Estimated mounting (unobservable parameters at the initial value).
    pub pose: SensorPose,
    /// Estimated bias, sensor axes \[m/s²\].
    pub bias: Vector3<f64>,
    /// Posterior standard deviation of `[d_S, θ_S, r_S, α_S, b_x, b_y, b_z]`
    /// (`[m, rad, m, rad, m/s², m/s², m/s²]`).
    pub std: [f64; PARAMETERS],
    /// Whether the excitation determines each parameter (see the module docs).
    pub observable: [bool; PARAMETERS],
    /// RMS of the residual over all samples and axes \[m/s²\].
    pub residual_rms: f64,
    /// Samples used.
    pub samples: usize,
    /// Condition number of the data normal matrix `JᵀJ` scaled by the prior std
    /// (`diag(s) JᵀJ diag(s)`); infinite when singular.
    pub condition: f64,
    /// Levenberg–Marquardt iterations, all passes.
    pub iterations: usize,
}

impl SensorCalibration {
    /// Mounting and bias.
    pub fn parameters(&self) -> SensorParameters {
        SensorParameters {
            pose: self.pose,
            bias: self.bias,
        }
    }

    /// This sensor's entry of a [`CalibrationFile`], `link` 1-based.
    pub fn entry(&self, link: usize) -> CalibratedSensor {
        CalibratedSensor {
            link,
            pose: self.pose,
            bias: self.bias.into(),
            std: self.std,
            observable: self.observable,
            residual_rms: self.residual_rms,
        }
    }
}

/// Accumulated statistics of one excitation window.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Window {
    geometry: ExcitationGeometry,
    /// `Σ φ φᵀ`.
    phi_phi: FeatureMatrix,
    /// `Σ y φᵀ`.
    y_phi: Model,
    /// `Σ y∘y` per axis.
    yy: Vector3<f64>,
    samples: usize,
    /// Feature filter state (direct form II transposed), `[s1, s2]` per feature.
    filter_state: [[f64; 2]; FEATURES],
    /// Samples pushed in this window (filtered, before decimation).
    pushed: usize,
}

impl Default for Window {
    fn default() -> Self {
        Self {
            geometry: ExcitationGeometry::default(),
            phi_phi: FeatureMatrix::zeros(),
            y_phi: Model::zeros(),
            yy: Vector3::zeros(),
            samples: 0,
            filter_state: [[0.0; 2]; FEATURES],
            pushed: 0,
        }
    }
}

/// Accumulates the calibration samples of one sensor, window by window, as sufficient
/// statistics (constant memory, no allocation per sample), and solves for the mounting and
/// bias by batch Levenberg–Marquardt.
///
/// ```
/// use estimator::calibration::{CalibrationOptions, CalibrationSample, ExcitationGeometry,
///     SensorCalibrator, SensorParameters};
/// use kinematics::SensorPose;
/// use nalgebra::Vector3;
/// let mut cal = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
/// // Joint 2 of a chain: axis horizontal, gravity along −y of frame 2 at θ = 0.
/// cal.begin_window(ExcitationGeometry::own_joint(Vector3::new(0.0, -9.81, 0.0), 0.0)).unwrap();
/// let truth = SensorPose { d: 0.05, theta: 0.02, r: 0.08, alpha: 1.5 };
/// for k in 0..4000 {
///     let t = k as f64 * 1e-3;
///     let (q, qd, qdd) = (t.sin(), t.cos(), -t.sin());
///     // The reading from the model itself (noise-free).
///     let x = truth.position();
///     let z = Vector3::z();
///     let g = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), q).inverse()
///         * Vector3::new(0.0, -9.81, 0.0);
///     let a = qdd * z.cross(&x) + qd * qd * z.cross(&z.cross(&x)) - g;
///     let acc = truth.rotation().inverse() * a + Vector3::new(0.02, -0.01, 0.03);
///     cal.push(&CalibrationSample { q, qd, qdd, acc }).unwrap();
/// }
/// let nominal = SensorParameters {
///     pose: SensorPose { d: 0.05, theta: 0.0, r: 0.08, alpha: 1.5708 },
///     bias: Vector3::zeros(),
/// };
/// let c = cal.solve(&nominal).unwrap();
/// assert!((c.pose.theta - 0.02).abs() < 1e-6 && (c.bias.x - 0.02).abs() < 1e-6);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct SensorCalibrator {
    options: CalibrationOptions,
    windows: [Window; MAX_WINDOWS],
    /// Windows begun.
    count: usize,
}

/// Linear-algebra pieces of the objective at one parameter vector.
struct Normal {
    /// Data cost `S(x) = Σ |y − W φ|²`.
    cost: f64,
    /// `JᵀJ`.
    jtj: ParameterMatrix,
    /// `Jᵀr`.
    jtr: ParameterVector,
}

impl SensorCalibrator {
    /// An empty calibrator.
    ///
    /// # Errors
    /// [`CalibrationError::InvalidOption`] for bad options.
    pub fn new(options: CalibrationOptions) -> Result<Self, CalibrationError> {
        options.validate()?;
        Ok(Self {
            options,
            windows: [Window::default(); MAX_WINDOWS],
            count: 0,
        })
    }

    /// The options.
    pub fn options(&self) -> &CalibrationOptions {
        &self.options
    }

    /// Starts a new excitation window; the following samples belong to it. Returns its index.
    ///
    /// # Errors
    /// [`CalibrationError::TooManyWindows`] beyond [`MAX_WINDOWS`];
    /// [`CalibrationError::NonFinite`] for a non-finite geometry.
    pub fn begin_window(
        &mut self,
        geometry: ExcitationGeometry,
    ) -> Result<usize, CalibrationError> {
        if !geometry.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "excitation geometry",
            });
        }
        if self.count == MAX_WINDOWS {
            return Err(CalibrationError::TooManyWindows { max: MAX_WINDOWS });
        }
        self.windows[self.count] = Window {
            geometry,
            ..Window::default()
        };
        self.count += 1;
        Ok(self.count - 1)
    }

    /// Adds one sample to the current window. Allocates nothing.
    ///
    /// # Errors
    /// [`CalibrationError::NoWindow`] before [`Self::begin_window`];
    /// [`CalibrationError::NonFinite`] for a non-finite sample (which is skipped).
    pub fn push(&mut self, sample: &CalibrationSample) -> Result<(), CalibrationError> {
        if self.count == 0 {
            return Err(CalibrationError::NoWindow);
        }
        let finite = sample.q.is_finite()
            && sample.qd.is_finite()
            && sample.qdd.is_finite()
            && sample.acc.iter().all(|v| v.is_finite());
        if !finite {
            return Err(CalibrationError::NonFinite {
                what: "calibration sample",
            });
        }
        let (filter, decimation) = (self.options.feature_filter, self.options.decimation);
        let w = &mut self.windows[self.count - 1];
        let (s, c) = (sample.q + w.geometry.theta_offset).sin_cos();
        let mut phi = Features::from([sample.qdd, sample.qd * sample.qd, c, s, 1.0]);
        if let Some(f) = filter {
            let (b0, a1, a2) = f.coefficients();
            for (x, st) in phi.iter_mut().zip(w.filter_state.iter_mut()) {
                if w.pushed == 0 {
                    // At rest with the first input: y = x, s2 = (b0 − a2) x, s1 = (2 b0 − a1) x + s2.
                    st[1] = (b0 - a2) * *x;
                    st[0] = (2.0 * b0 - a1) * *x + st[1];
                }
                let y = b0 * *x + st[0];
                st[0] = 2.0 * b0 * *x - a1 * y + st[1];
                st[1] = b0 * *x - a2 * y;
                *x = y;
            }
        }
        w.pushed += 1;
        if (w.pushed - 1) % decimation != 0 {
            return Ok(());
        }
        w.phi_phi += phi * phi.transpose();
        w.y_phi += sample.acc * phi.transpose();
        w.yy += sample.acc.component_mul(&sample.acc);
        w.samples += 1;
        Ok(())
    }

    /// Samples accumulated, all windows.
    pub fn samples(&self) -> usize {
        self.windows[..self.count].iter().map(|w| w.samples).sum()
    }

    /// Windows begun.
    pub fn windows(&self) -> usize {
        self.count
    }

    /// Forgets every window and sample.
    pub fn reset(&mut self) {
        self.count = 0;
        self.windows = [Window::default(); MAX_WINDOWS];
    }

    /// Data cost `S(x) = Σ_k |y_k − W(x) φ_k|²` at parameters `x` (from the statistics).
    pub fn cost(&self, x: &SensorParameters) -> f64 {
        self.normal(&self.fits(), &x.to_vector()).cost
    }

    /// The model `^S a = W(x) φ` of one sample in window `window` (for diagnostics and tests).
    ///
    /// # Panics
    /// If `window` has not been begun.
    pub fn predict(
        &self,
        x: &SensorParameters,
        window: usize,
        sample: &CalibrationSample,
    ) -> Vector3<f64> {
        assert!(window < self.count, "window {window} not begun");
        let g = &self.windows[window].geometry;
        let (s, c) = (sample.q + g.theta_offset).sin_cos();
        let phi = Features::from([sample.qdd, sample.qd * sample.qd, c, s, 1.0]);
        model(&x.to_vector(), g).0 * phi
    }

    /// Solves for mounting and bias from the accumulated windows, starting from (and with the
    /// prior centred on) `initial`, normally the nominal mounting with zero bias.
    ///
    /// # Errors
    /// [`CalibrationError::TooFewSamples`] below 3 samples; [`CalibrationError::NonFinite`] for
    /// a non-finite initial value; [`CalibrationError::NotPositiveDefinite`] /
    /// [`CalibrationError::NotConverged`] if the solver fails.
    pub fn solve(&self, initial: &SensorParameters) -> Result<SensorCalibration, CalibrationError> {
        let n = self.samples();
        if n < 3 {
            return Err(CalibrationError::TooFewSamples {
                samples: n,
                needed: 3,
            });
        }
        let x0 = initial.to_vector();
        if x0.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NonFinite {
                what: "initial parameters",
            });
        }
        let prior_std = ParameterVector::from(self.options.prior_std);
        let prior_info = prior_std.map(|s| 1.0 / (s * s));
        let dof = (3 * n).saturating_sub(PARAMETERS).max(1) as f64;
        let all = [true; PARAMETERS];
        let fits = self.fits();
        let mut iterations = 0;
        // Pass 1 with the guessed σ², then re-estimate σ² from the residual and solve again.
        let mut sigma2 = self.options.noise_std.powi(2);
        let mut x = x0;
        for _ in 0..2 {
            let (xs, it) = self.levenberg_marquardt(&fits, &x0, &x, &all, sigma2, &prior_info)?;
            iterations += it;
            x = xs;
            sigma2 = (self.normal(&fits, &x).cost / dof).max(f64::MIN_POSITIVE);
        }
        // Posterior covariance (JᵀJ/σ̂² + diag(s)⁻²)⁻¹ at the full solution.
        let ne = self.normal(&fits, &x);
        let info = ne.jtj / sigma2 + ParameterMatrix::from_diagonal(&prior_info);
        let cov = Cholesky::new(info)
            .ok_or(CalibrationError::NotPositiveDefinite)?
            .inverse();
        let std: [f64; PARAMETERS] = std::array::from_fn(|p| cov[(p, p)].max(0.0).sqrt());
        let observable: [bool; PARAMETERS] =
            std::array::from_fn(|p| std[p] <= self.options.observable_ratio * prior_std[p]);
        // Pin the unobservable parameters at the prior and re-solve the others.
        if observable.iter().any(|o| !o) {
            let start = ParameterVector::from_fn(|p, _| if observable[p] { x[p] } else { x0[p] });
            let (xs, it) =
                self.levenberg_marquardt(&fits, &x0, &start, &observable, sigma2, &prior_info)?;
            iterations += it;
            x = xs;
        }
        let scaled = ParameterMatrix::from_diagonal(&prior_std)
            * ne.jtj
            * ParameterMatrix::from_diagonal(&prior_std);
        let eig = SymmetricEigen::new(scaled).eigenvalues;
        let (lo, hi) = (eig.min(), eig.max());
        let condition = if lo > 0.0 { hi / lo } else { f64::INFINITY };
        let result = SensorParameters::from_vector(&x);
        Ok(SensorCalibration {
            pose: result.pose,
            bias: result.bias,
            std,
            observable,
            residual_rms: (self.normal(&fits, &x).cost.max(0.0) / (3 * n) as f64).sqrt(),
            samples: n,
            condition,
            iterations,
        })
    }

    /// MAP Levenberg–Marquardt over the `free` parameters (the others stay at `start`):
    /// minimises `S(x)/σ² + Σ_p λ₀,p (x_p − x₀,p)²`.
    fn levenberg_marquardt(
        &self,
        fits: &[WindowFit; MAX_WINDOWS],
        x0: &ParameterVector,
        start: &ParameterVector,
        free: &[bool; PARAMETERS],
        sigma2: f64,
        prior_info: &ParameterVector,
    ) -> Result<(ParameterVector, usize), CalibrationError> {
        let objective = |ne: &Normal, x: &ParameterVector| {
            ne.cost / sigma2
                + (x - x0)
                    .component_mul(&(x - x0))
                    .component_mul(prior_info)
                    .sum()
        };
        let scale = ParameterVector::from_fn(|p, _| prior_info[p].sqrt());
        let mut x = *start;
        let mut ne = self.normal(fits, &x);
        if !ne.cost.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "calibration statistics",
            });
        }
        let mut obj = objective(&ne, &x);
        let mut lambda = 1e-3;
        for it in 1..=self.options.max_iterations {
            // Half gradient and Gauss–Newton half Hessian of the objective.
            let mut a = ne.jtj / sigma2 + ParameterMatrix::from_diagonal(prior_info);
            let mut b = ne.jtr / sigma2 - prior_info.component_mul(&(x - x0));
            for p in 0..PARAMETERS {
                if !free[p] {
                    a.row_mut(p).fill(0.0);
                    a.column_mut(p).fill(0.0);
                    a[(p, p)] = 1.0;
                    b[p] = 0.0;
                }
            }
            let mut accepted = false;
            for _ in 0..40 {
                let mut m = a;
                for p in 0..PARAMETERS {
                    m[(p, p)] *= 1.0 + lambda;
                }
                let delta = Cholesky::new(m)
                    .ok_or(CalibrationError::NotPositiveDefinite)?
                    .solve(&b);
                // Step in units of the prior std, and the decrease the quadratic model predicts.
                let step = delta.component_mul(&scale).amax();
                let predicted = 2.0 * delta.dot(&b) - (delta.transpose() * a * delta)[0];
                if step < 1e-12 || predicted <= 1e-14 * (1.0 + obj) {
                    return Ok((x, it));
                }
                let x_new = x + delta;
                let ne_new = self.normal(fits, &x_new);
                let obj_new = objective(&ne_new, &x_new);
                if obj_new.is_finite() && obj_new <= obj {
                    (x, ne, obj) = (x_new, ne_new, obj_new);
                    lambda = (lambda / 3.0).max(1e-12);
                    accepted = true;
                    if step < 1e-10 {
                        return Ok((x, it));
                    }
                    break;
                }
                lambda *= 4.0;
            }
            if !accepted {
                // No decrease even with a tiny step: at the minimum up to round-off.
                return Ok((x, it));
            }
        }
        Err(CalibrationError::NotConverged {
            iterations: self.options.max_iterations,
        })
    }

    /// Per window, the unconstrained linear least-squares fit `W* = Σyφᵀ (Σφφᵀ)⁺` and its
    /// residual `S* = Σ y∘y − tr(W* Σφyᵀ)`, so that exactly
    /// `S(x) = Σ_w S*_w + tr((W − W*) Σφφᵀ (W − W*)ᵀ)` without cancellation.
    fn fits(&self) -> [WindowFit; MAX_WINDOWS] {
        let mut fits = [WindowFit::default(); MAX_WINDOWS];
        for (fit, w) in fits.iter_mut().zip(&self.windows[..self.count]) {
            if w.samples == 0 {
                continue;
            }
            let eig = SymmetricEigen::new(w.phi_phi);
            let top = eig.eigenvalues.amax();
            let inv = eig
                .eigenvalues
                .map(|l| if l > 1e-12 * top { 1.0 / l } else { 0.0 });
            let pinv = eig.eigenvectors
                * FeatureMatrix::from_diagonal(&inv)
                * eig.eigenvectors.transpose();
            let w_star = w.y_phi * pinv;
            let s_star = w.yy.sum() - w_star.component_mul(&w.y_phi).sum();
            *fit = WindowFit {
                w_star,
                s_star: s_star.max(0.0),
            };
        }
        fits
    }

    /// `S(x)`, `JᵀJ`, `Jᵀr` from the sufficient statistics, with `E = W* − W(x)`:
    /// `S = S* + tr(E Σφφᵀ Eᵀ)`, `J_k = Σ_f D_f φ_k,f`, `JᵀJ = Σ_{f,g} Σφφᵀ_{fg} D_fᵀ D_g`,
    /// `Jᵀr = Σ_f D_fᵀ (E Σφφᵀ)_f`.
    fn normal(&self, fits: &[WindowFit; MAX_WINDOWS], x: &ParameterVector) -> Normal {
        let mut cost = 0.0;
        let mut jtj = ParameterMatrix::zeros();
        let mut jtr = ParameterVector::zeros();
        for (w, fit) in self.windows[..self.count].iter().zip(fits) {
            if w.samples == 0 {
                continue;
            }
            let (m, d) = model(x, &w.geometry);
            let e = fit.w_star - m;
            let ephi = e * w.phi_phi;
            cost += fit.s_star + e.component_mul(&ephi).sum();
            for f in 0..FEATURES {
                jtr += d[f].transpose() * ephi.column(f);
                for g in 0..FEATURES {
                    jtj += d[f].transpose() * d[g] * w.phi_phi[(f, g)];
                }
            }
        }
        Normal { cost, jtj, jtr }
    }
}

/// Unconstrained per-window fit (see [`SensorCalibrator::fits`]).
#[derive(Clone, Copy, Debug, Default)]
struct WindowFit {
    w_star: Model,
    s_star: f64,
}

/// `[z×] v = [−v_y, v_x, 0]`.
fn z_cross(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.y, v.x, 0.0)
}

/// `[z×]² v = [−v_x, −v_y, 0]`.
fn z_cross2(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.x, -v.y, 0.0)
}

/// `W(x)` (eq. 5 in feature form) and its columns' Jacobians `D_f = ∂W_f/∂x` (3×7 each).
fn model(x: &ParameterVector, g: &ExcitationGeometry) -> (Model, [ColumnJacobian; FEATURES]) {
    let (d, theta, r, alpha) = (x[0], x[1], x[2], x[3]);
    let bias = Vector3::new(x[4], x[5], x[6]);
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    #[rustfmt::skip]
    let rz_t = Matrix3::new(
         ct, st, 0.0,
        -st, ct, 0.0,
        0.0, 0.0, 1.0,
    );
    #[rustfmt::skip]
    let drz_t = Matrix3::new(
        -st,  ct, 0.0,
        -ct, -st, 0.0,
        0.0, 0.0, 0.0,
    );
    #[rustfmt::skip]
    let rx_t = Matrix3::new(
        1.0, 0.0, 0.0,
        0.0,  ca,  sa,
        0.0, -sa,  ca,
    );
    #[rustfmt::skip]
    let drx_t = Matrix3::new(
        0.0, 0.0, 0.0,
        0.0, -sa,  ca,
        0.0, -ca, -sa,
    );
    let l = &g.link_rotation;
    let lt = l.transpose();
    // C = ^SR_i ^iR_j = Rz(θ_S)ᵀ Rx(α_S)ᵀ ^jR_iᵀ and its derivatives.
    let c = rz_t * rx_t * lt;
    let c_theta = drz_t * rx_t * lt;
    let c_alpha = rz_t * drx_t * lt;
    // P = ^jp_i + ^jR_i ^iX_S (eq. 7) and its derivatives.
    let p = g.link_origin + l * Vector3::new(r, -d * sa, d * ca);
    let p_d = l * Vector3::new(0.0, -sa, ca);
    let p_r = l * Vector3::new(1.0, 0.0, 0.0);
    let p_alpha = l * Vector3::new(0.0, -d * ca, -d * sa);
    let gv = &g.gravity;
    let g_cos = Vector3::new(gv.x, gv.y, 0.0);
    let g_sin = Vector3::new(gv.y, -gv.x, 0.0);
    let g_z = Vector3::new(0.0, 0.0, gv.z);
    let mut m = Model::zeros();
    let mut dm = [ColumnJacobian::zeros(); FEATURES];
    // Tangential (q̈) and centripetal (q̇²) columns: C [z×] P, C [z×]² P.
    for (f, op) in [
        (0, z_cross as fn(&Vector3<f64>) -> Vector3<f64>),
        (1, z_cross2),
    ] {
        let kp = op(&p);
        m.set_column(f, &(c * kp));
        dm[f].set_column(0, &(c * op(&p_d)));
        dm[f].set_column(1, &(c_theta * kp));
        dm[f].set_column(2, &(c * op(&p_r)));
        dm[f].set_column(3, &(c_alpha * kp + c * op(&p_alpha)));
    }
    // Gravity columns: −C Rz(θ_j)ᵀ g_j = −cos θ_j C g_cos − sin θ_j C g_sin − C g_z.
    for (f, gc) in [(2, g_cos), (3, g_sin), (4, g_z)] {
        m.set_column(f, &(-(c * gc)));
        dm[f].set_column(1, &(-(c_theta * gc)));
        dm[f].set_column(3, &(-(c_alpha * gc)));
    }
    // Bias on the constant column.
    let col = m.column(4) + bias;
    m.set_column(4, &col);
    dm[4]
        .fixed_view_mut::<3, 3>(0, 4)
        .copy_from(&Matrix3::identity());
    (m, dm)
}

/// Format tag of [`CalibrationFile`].
pub const CALIBRATION_FORMAT: &str = "qddot-calibration/1";

/// One sensor of a [`CalibrationFile`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibratedSensor {
    /// Link 1..7 (1-based).
    pub link: usize,
    /// Mounting; JSON fields `d`, `theta`, `r`, `alpha` \[m, rad\].
    pub pose: SensorPose,
    /// Bias `[b_x, b_y, b_z]`, sensor axes \[m/s²\].
    pub bias: [f64; 3],
    /// Posterior std of `[d, theta, r, alpha, b_x, b_y, b_z]`.
    pub std: [f64; PARAMETERS],
    /// Whether each of the seven parameters was observable.
    pub observable: [bool; PARAMETERS],
    /// RMS residual \[m/s²\].
    pub residual_rms: f64,
}

/// The calibration file the estimator FMU reads:
/// `{"format": "qddot-calibration/1", "sensors": [{"link": 1, "pose": {"d", "theta", "r",
/// "alpha"}, "bias": [..3], "std": [..7], "observable": [..7], "residual_rms": ..}, ...]}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationFile {
    /// [`CALIBRATION_FORMAT`].
    pub format: String,
    /// One entry per link.
    pub sensors: Vec<CalibratedSensor>,
}

impl CalibrationFile {
    /// A file of the given sensors.
    pub fn new(sensors: Vec<CalibratedSensor>) -> Self {
        Self {
            format: CALIBRATION_FORMAT.to_owned(),
            sensors,
        }
    }

    /// Checks the format tag, the link numbers (1..=7, each at most once) and finiteness.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), CalibrationFileError> {
        if self.format != CALIBRATION_FORMAT {
            return Err(CalibrationFileError::Format {
                found: self.format.clone(),
            });
        }
        let mut seen = [false; 7];
        for s in &self.sensors {
            if !(1..=7).contains(&s.link) || seen[s.link - 1] {
                return Err(CalibrationFileError::Link { link: s.link });
            }
            seen[s.link - 1] = true;
            let nonfinite = |what| CalibrationFileError::NonFinite { link: s.link, what };
            if !s.pose.is_finite() {
                return Err(nonfinite("pose"));
            }
            if s.bias.iter().any(|v| !v.is_finite()) {
                return Err(nonfinite("bias"));
            }
        }
        Ok(())
    }

    /// Pretty JSON.
    ///
    /// # Errors
    /// If serialisation fails.
    pub fn to_json(&self) -> Result<String, CalibrationFileError> {
        Ok(serde_json::to_string_pretty(self)?)
    }

    /// Parses and validates JSON.
    ///
    /// # Errors
    /// Malformed JSON or a failed [`Self::validate`].
    pub fn from_json(text: &str) -> Result<Self, CalibrationFileError> {
        let f: Self = serde_json::from_str(text)?;
        f.validate()?;
        Ok(f)
    }
}
