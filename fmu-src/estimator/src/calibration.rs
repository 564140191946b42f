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
//! (the convention of [`kinematics::SensorPose`]: `α_S` turns about the link's x axis, `θ_S`
//! then about the sensor's own z axis; a rotation about the link's y axis is not in the family,
//! so the four parameters cannot describe an arbitrary misalignment).
//!
//! # Measurement model (eq. 5)
//! For any motion of link i, with `ω_i`, `ω̇_i` its angular velocity and acceleration and
//! `f_i = ^ia_i − ^iR_0 g` the specific force at the origin of frame i (all in frame i),
//!
//! ```text
//! ^S a = ^SR_i (f_i + A_i ^iX_S) + b,      A_i = [ω̇_i×] + [ω_i×]²           (3, 5, 7)
//! ```
//!
//! which is linear in the 13 motion features `φ = [vec(A_i) (row-major), f_i, 1]`:
//! `^S a = W(x) φ`, `W ∈ R^{3×13}`. The least-squares cost `Σ_k |y_k − W(x) φ_k|²` therefore
//! depends on the samples only through `Σ φφᵀ`, `Σ yφᵀ` and `Σ y∘y`: [`SensorCalibrator`]
//! keeps these sufficient statistics (constant memory, no allocation, any number of samples)
//! and forms the Gauss–Newton normal equations `JᵀJ`, `Jᵀr` from them exactly.
//!
//! ## The paper's procedure: one joint excited, the others still
//! While joint j ≤ i moves alone, the frame of joint j before its rotation is inertial; the
//! paper's world frame w sits there, so only `q_j, q̇_j, q̈_j` are needed
//! ([`CalibrationSample`]). In frame j (turning by `θ_j = q_j + θ₀,j` about its z axis),
//! `A_j = q̈_j [z×] + q̇_j² [z×]²`, `f_j = −Rz(θ_j)ᵀ g_j`, and with `^jT_i = (L, p)` the still
//! joints between j and i ([`ExcitationGeometry`]):
//!
//! ```text
//! ^j a_S = q̈_j z × P + q̇_j² z × (z × P) − Rz(θ_j)ᵀ g_j,   P = p + L ^iX_S     (5) J_S q̈ + J̇_S q̇ − g
//! A_i = Lᵀ A_j L,   f_i = Lᵀ (A_j p + f_j)
//! ```
//!
//! `g_j` (gravity in frame j at `θ_j = 0`) is **computed once** per window from the still
//! upstream joints through the chain ([`ExcitationGeometry::from_chain`]), not estimated: two
//! more unknowns (its direction) would be nearly confounded with `θ_S` and the bias.
//! When the arm's every joint is tracked, [`LinkSample`] takes `ω_i`, `ω̇_i`, `f_i` from
//! forward kinematics instead, which also covers the small motion of the "still" joints of a
//! flexible-joint arm.
//!
//! # Estimator: batch MAP Levenberg–Marquardt (not an EKF)
//! The parameters are constants and every sample is available at the end of the excitation,
//! so the batch solution is the better choice: it iterates the linearisation to convergence
//! (an EKF with zero dynamics linearises once per sample around a still-wrong estimate and
//! depends on the order of the data), costs nothing per sample beyond the statistics, and
//! yields the covariance and the observability of the whole record from one 7×7 matrix.
//! The objective is `S(x)/σ² + Σ_p ((x_p − x₀,p)/s_p)²` with the prior mean `x₀` (the nominal
//! mounting) and a weak prior `s_p` ([`CalibrationOptions::prior_std`]); `σ²` is re-estimated
//! from the residual, `σ̂² = S(x̂) / (3n − 7)`, and the covariance is
//! `(JᵀJ/σ̂² + diag(s)⁻²)⁻¹`. The analytic Jacobian is checked against central differences in
//! the unit tests.
//!
//! # Observability
//! A parameter is *observable* when the data, not the prior, fix it: posterior standard
//! deviation at most [`CalibrationOptions::observable_ratio`] (10 %) of the prior's.
//! Unobservable parameters are left exactly at the prior and the others are re-solved with
//! them pinned; their reported `std` is the posterior one (≈ the prior). Structural facts for
//! a single excited joint:
//! - The component of `P` along the joint axis never enters (`z × P`, `z × (z × P)`): with
//!   j = i that is `d_S cos α_S`. When `α_S ≈ 0` (sensor offset along the joint axis) `d_S` is
//!   only seen through `−d_S sin α_S` and is unobservable from its own joint's window; adding
//!   the *upstream* joint's window (axis perpendicular in a twisted chain,
//!   [`ExcitationGeometry::from_chain`] with `joint < link`) makes it observable.
//! - For a joint with a vertical axis (joint 1) gravity is constant in the link frame: the
//!   sensor's tilt (`θ_S`, `α_S` when `α_S ≈ π/2`) and the bias are told apart only by the
//!   small motion terms `q̈ r_S`, `q̇² r_S`.
//!
//! # The sensor's low-pass, matched on the features
//! The accelerometer's built-in low-pass (second order, 300 Hz) filters the true motion, while
//! tracked kinematics carry everything (e.g. a joint ringing near 1 kHz). Because
//! `^S a = W φ` with constant `W`, the filtered reading is *exactly* `W` times the filtered
//! features: [`CalibrationOptions::feature_filter`] runs the same filter on `φ` at the rate
//! samples are pushed, and [`CalibrationOptions::decimation`] keeps one filtered sample in k
//! for the statistics, so that the residuals stay nearly uncorrelated (the covariance assumes
//! white residuals).
#![allow(clippy::needless_range_loop)]

use std::f64::consts::PI;

use crate::MAX_JOINTS;
use kinematics::{JointFrame, LinkMotion, SensorPose};
use nalgebra::{Cholesky, Matrix3, SMatrix, SVector, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

/// Number of calibrated parameters per sensor: `[d_S, θ_S, r_S, α_S, b_x, b_y, b_z]`.
pub const PARAMETERS: usize = 7;

/// Names of the parameters, in the order of [`SensorParameters::to_vector`].
pub const PARAMETER_NAMES: [&str; PARAMETERS] = ["d", "theta", "r", "alpha", "b_x", "b_y", "b_z"];

/// Number of motion features `φ = [vec(A) (9), f (3), 1]`.
const FEATURES: usize = 13;

/// A parameter vector `x = [d_S, θ_S, r_S, α_S, b_x, b_y, b_z]ᵀ`.
pub type ParameterVector = SVector<f64, PARAMETERS>;
/// A 7×7 matrix over the parameters (normal matrix, covariance).
pub type ParameterMatrix = SMatrix<f64, PARAMETERS, PARAMETERS>;

type Features = SVector<f64, FEATURES>;
type FeatureMatrix = SMatrix<f64, FEATURES, FEATURES>;
type Model = SMatrix<f64, 3, FEATURES>;
type ColumnJacobian = SMatrix<f64, 3, PARAMETERS>;

const DEG: f64 = PI / 180.0;
/// 1 mg in m/s² (the plant's and the tests' convention, g = 9.81 m/s²).
const MG: f64 = 9.81e-3;
/// Errors of the calibration.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum CalibrationError {
    /// [`SensorCalibrator::push`] before any [`SensorCalibrator::begin_window`].
    #[error("no excitation window: call begin_window before pushing samples")]
    NoWindow,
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
    /// A posture does not have one angle per joint of the chain.
    #[error("a posture of {len} joint angles for a chain of {n} joints")]
    PostureLength {
        /// Angles given.
        len: usize,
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
    /// A link number is outside `1..=n` or repeated.
    #[error("sensor link {link} is out of 1..={n} or repeated")]
    Link {
        /// The offending link.
        link: usize,
        /// The number of links n it was checked against ([`MAX_JOINTS`] when the reader's
        /// joint count was not given).
        n: usize,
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
    /// `joint <= link`), from the chain's n joints (`joints`, base gravity `gravity`) and the
    /// still posture `q` (n entries; the excited joint's is not used): gravity through the
    /// upstream joints, the pose of link `link` in the frame of `joint` through the joints in
    /// between.
    ///
    /// # Errors
    /// [`CalibrationError::InvalidJoint`] unless `joint <= link < n`;
    /// [`CalibrationError::PostureLength`] unless `q` has n entries;
    /// [`CalibrationError::NonFinite`] for a non-finite posture or gravity.
    pub fn from_chain(
        joints: &[JointFrame],
        gravity: &Vector3<f64>,
        q: &[f64],
        joint: usize,
        link: usize,
    ) -> Result<Self, CalibrationError> {
        let n = joints.len();
        if joint > link || link >= n {
            return Err(CalibrationError::InvalidJoint { joint, link, n });
        }
        if q.len() != n {
            return Err(CalibrationError::PostureLength { len: q.len(), n });
        }
        if q.iter().any(|v| !v.is_finite()) || gravity.iter().any(|v| !v.is_finite()) {
            return Err(CalibrationError::NonFinite {
                what: "posture or gravity",
            });
        }
        // ^0R_{j−1}: the still upstream joints.
        let mut rot = Matrix3::identity();
        for k in 0..joint {
            rot *= joints[k].rotation(q[k]).matrix();
        }
        let twist = joints[joint].fixed_rotation();
        // g_j = R₀ᵀ ^{j−1}R_0 g (R₀ = Rx(α_{j−1}) for a DH joint).
        let gravity = twist.matrix().transpose() * (rot.transpose() * gravity);
        // ^jT_i through the still joints j+1..i.
        let mut link_rotation = Matrix3::identity();
        let mut link_origin = Vector3::zeros();
        for k in joint + 1..=link {
            link_origin += link_rotation * joints[k].origin();
            link_rotation *= joints[k].rotation(q[k]).matrix();
        }
        Ok(Self {
            gravity,
            theta_offset: joints[joint].theta_offset(),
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

/// One reading with the link's motion known in full (every joint tracked): the link's
/// angular velocity and acceleration and the specific force at its frame origin, all in
/// frame i, e.g. from [`kinematics::forward_kinematics`] ([`Self::from_motion`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinkSample {
    /// `ω_i` \[rad/s\].
    pub omega: Vector3<f64>,
    /// `ω̇_i` \[rad/s²\].
    pub omega_dot: Vector3<f64>,
    /// `f_i = ^ia_i − ^iR_0 g`: specific force at the origin of frame i \[m/s²\].
    pub origin_specific_force: Vector3<f64>,
    /// Accelerometer reading, sensor axes \[m/s²\].
    pub acc: Vector3<f64>,
}

impl LinkSample {
    /// From a link's motion after a forward pass, gravity `g` in the base frame, and the
    /// reading.
    pub fn from_motion(motion: &LinkMotion, gravity: &Vector3<f64>, acc: Vector3<f64>) -> Self {
        Self {
            omega: motion.omega,
            omega_dot: motion.omega_dot,
            origin_specific_force: motion.accel
                - motion.rotation_to_base.inverse_transform_vector(gravity),
            acc,
        }
    }

    /// `φ = [vec([ω̇×] + [ω×]²), f, 1]`.
    fn features(&self) -> Features {
        let w = &self.omega;
        let a = self.omega_dot.cross_matrix() + w * w.transpose()
            - Matrix3::identity() * w.norm_squared();
        features(&a, &self.origin_specific_force)
    }

    fn is_finite(&self) -> bool {
        [
            self.omega,
            self.omega_dot,
            self.origin_specific_force,
            self.acc,
        ]
        .iter()
        .all(|v| v.iter().all(|x| x.is_finite()))
    }
}

/// `φ = [A (row-major), f, 1]`.
fn features(a: &Matrix3<f64>, f: &Vector3<f64>) -> Features {
    let mut phi = Features::zeros();
    for r in 0..3 {
        for c in 0..3 {
            phi[3 * r + c] = a[(r, c)];
        }
        phi[9 + r] = f[r];
    }
    phi[12] = 1.0;
    phi
}

impl CalibrationSample {
    /// Link-frame features of this single-joint sample in the window `g` (module docs):
    /// `A_i = Lᵀ A_j L`, `f_i = Lᵀ (A_j p − Rz(θ_j)ᵀ g_j)`.
    fn features(&self, g: &ExcitationGeometry) -> Features {
        // [z×] and [z×]².
        #[rustfmt::skip]
        let k = Matrix3::new(
            0.0, -1.0, 0.0,
            1.0,  0.0, 0.0,
            0.0,  0.0, 0.0,
        );
        let a_j = k * self.qdd + k * k * (self.qd * self.qd);
        let (s, c) = (self.q + g.theta_offset).sin_cos();
        let gv = &g.gravity;
        // Rz(θ)ᵀ g.
        let g_rot = Vector3::new(c * gv.x + s * gv.y, -s * gv.x + c * gv.y, gv.z);
        let f_j = a_j * g.link_origin - g_rot;
        let l = &g.link_rotation;
        features(&(l.transpose() * a_j * l), &(l.transpose() * f_j))
    }

    fn is_finite(&self) -> bool {
        self.q.is_finite()
            && self.qd.is_finite()
            && self.qdd.is_finite()
            && self.acc.iter().all(|v| v.is_finite())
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

    /// The modelled reading (eq. 5) of a single-joint sample in window geometry `g`.
    pub fn predict(&self, g: &ExcitationGeometry, sample: &CalibrationSample) -> Vector3<f64> {
        model(&self.to_vector()).0 * sample.features(g)
    }

    /// The modelled reading (eq. 5) for a fully known link motion.
    pub fn predict_link(&self, sample: &LinkSample) -> Vector3<f64> {
        model(&self.to_vector()).0 * sample.features()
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
    /// (`[m, rad, m, rad, m/s², m/s², m/s²]`; default 10 mm, 5°, 10 mm, 5°, 10 mg): a weak
    /// prior that only matters where the data say little. 10 mg is a few times the plant's
    /// 0 g offsets (±3 mg) \[unverified for a real ADXL326\]; it decides which way a
    /// tilt/bias degeneracy (joint 1) is resolved.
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
            prior_std: [
                0.01,
                5.0 * DEG,
                0.01,
                5.0 * DEG,
                10.0 * MG,
                10.0 * MG,
                10.0 * MG,
            ],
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

/// Accumulates the calibration samples of one sensor as sufficient statistics (constant
/// memory, no allocation per sample) and solves for mounting and bias by batch MAP
/// Levenberg–Marquardt.
///
/// Single-joint samples ([`Self::push`]) need the window's geometry first
/// ([`Self::begin_window`]); fully tracked samples ([`Self::push_link`]) need none. Both kinds
/// may be mixed.
///
/// ```
/// use estimator::calibration::{CalibrationOptions, CalibrationSample, ExcitationGeometry,
///     SensorCalibrator, SensorParameters};
/// use kinematics::SensorPose;
/// use nalgebra::Vector3;
/// let mut cal = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
/// // A joint with a horizontal axis: gravity along −y of its frame at θ = 0.
/// let geometry = ExcitationGeometry::own_joint(Vector3::new(0.0, -9.81, 0.0), 0.0);
/// cal.begin_window(geometry).unwrap();
/// let truth = SensorParameters {
///     pose: SensorPose { d: 0.05, theta: 0.02, r: 0.08, alpha: 1.5 },
///     bias: Vector3::new(0.02, -0.01, 0.03),
/// };
/// for k in 0..4000 {
///     let t = k as f64 * 1e-3;
///     let mut s = CalibrationSample { q: t.sin(), qd: t.cos(), qdd: -t.sin(), acc: Vector3::zeros() };
///     s.acc = truth.predict(&geometry, &s); // noise-free reading
///     cal.push(&s).unwrap();
/// }
/// let nominal = SensorParameters {
///     pose: SensorPose { d: 0.05, theta: 0.0, r: 0.08, alpha: 1.5708 },
///     bias: Vector3::zeros(),
/// };
/// let c = cal.solve(&nominal).unwrap();
/// assert!((c.pose.theta - 0.02).abs() < 1e-6 && (c.bias.x - 0.02).abs() < 1e-6);
/// ```
// Serialisable so that an FMU in calibration mode can save its state by value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorCalibrator {
    options: CalibrationOptions,
    /// Geometry of the current single-joint window, if one was begun.
    geometry: Option<ExcitationGeometry>,
    windows: usize,
    /// `Σ φ φᵀ`.
    phi_phi: FeatureMatrix,
    /// `Σ y φᵀ`.
    y_phi: Model,
    /// `Σ y∘y` per axis.
    yy: Vector3<f64>,
    /// Samples in the statistics.
    samples: usize,
    /// Feature filter state (direct form II transposed), `[s1, s2]` per feature.
    filter_state: [[f64; 2]; FEATURES],
    /// Samples pushed since the filter was (re)started.
    pushed: usize,
}

/// The objective's pieces at one parameter vector.
struct Normal {
    /// Data cost `S(x) = Σ |y − W φ|²`.
    cost: f64,
    /// `JᵀJ`.
    jtj: ParameterMatrix,
    /// `Jᵀr`.
    jtr: ParameterVector,
}

/// The unconstrained linear fit `W* = Σyφᵀ (Σφφᵀ)⁺` and its residual `S*`, so that exactly
/// `S(x) = S* + tr((W* − W) Σφφᵀ (W* − W)ᵀ)`, free of the cancellation of `Σ y∘y − …`.
#[derive(Clone, Copy, Debug)]
struct LinearFit {
    w_star: Model,
    s_star: f64,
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
            geometry: None,
            windows: 0,
            phi_phi: FeatureMatrix::zeros(),
            y_phi: Model::zeros(),
            yy: Vector3::zeros(),
            samples: 0,
            filter_state: [[0.0; 2]; FEATURES],
            pushed: 0,
        })
    }

    /// The options.
    pub fn options(&self) -> &CalibrationOptions {
        &self.options
    }

    /// Starts a single-joint excitation window: the following [`Self::push`] samples are of
    /// the joint and geometry `geometry`. Restarts the feature filter and the decimation.
    ///
    /// # Errors
    /// [`CalibrationError::NonFinite`] for a non-finite geometry.
    pub fn begin_window(&mut self, geometry: ExcitationGeometry) -> Result<(), CalibrationError> {
        if !geometry.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "excitation geometry",
            });
        }
        self.geometry = Some(geometry);
        self.windows += 1;
        self.pushed = 0;
        Ok(())
    }

    /// Adds one single-joint sample to the current window. Allocates nothing.
    ///
    /// # Errors
    /// [`CalibrationError::NoWindow`] before [`Self::begin_window`];
    /// [`CalibrationError::NonFinite`] for a non-finite sample (which is skipped).
    pub fn push(&mut self, sample: &CalibrationSample) -> Result<(), CalibrationError> {
        let Some(g) = self.geometry else {
            return Err(CalibrationError::NoWindow);
        };
        if !sample.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "calibration sample",
            });
        }
        self.accumulate(sample.features(&g), &sample.acc);
        Ok(())
    }

    /// Adds one sample of a fully known link motion. Allocates nothing. Call
    /// [`Self::restart_filter`] across a gap in the record.
    ///
    /// # Errors
    /// [`CalibrationError::NonFinite`] for a non-finite sample (which is skipped).
    pub fn push_link(&mut self, sample: &LinkSample) -> Result<(), CalibrationError> {
        if !sample.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "link sample",
            });
        }
        self.accumulate(sample.features(), &sample.acc);
        Ok(())
    }

    /// Restarts the feature filter (at rest with the next sample) and the decimation count.
    pub fn restart_filter(&mut self) {
        self.pushed = 0;
    }

    /// Filter, decimate, accumulate.
    fn accumulate(&mut self, mut phi: Features, acc: &Vector3<f64>) {
        if let Some(f) = self.options.feature_filter {
            let (b0, a1, a2) = f.coefficients();
            for (x, st) in phi.iter_mut().zip(self.filter_state.iter_mut()) {
                if self.pushed == 0 {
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
        self.pushed += 1;
        if !(self.pushed - 1).is_multiple_of(self.options.decimation) {
            return;
        }
        self.phi_phi += phi * phi.transpose();
        self.y_phi += acc * phi.transpose();
        self.yy += acc.component_mul(acc);
        self.samples += 1;
    }

    /// Samples in the statistics (after decimation).
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Single-joint windows begun.
    pub fn windows(&self) -> usize {
        self.windows
    }

    /// Forgets every window and sample (keeps the options).
    pub fn reset(&mut self) {
        *self = Self {
            options: self.options,
            geometry: None,
            windows: 0,
            phi_phi: FeatureMatrix::zeros(),
            y_phi: Model::zeros(),
            yy: Vector3::zeros(),
            samples: 0,
            filter_state: [[0.0; 2]; FEATURES],
            pushed: 0,
        };
    }

    /// Data cost `S(x) = Σ_k |y_k − W(x) φ_k|²` of the accumulated samples at `x`.
    pub fn cost(&self, x: &SensorParameters) -> f64 {
        self.normal(&self.linear_fit(), &x.to_vector()).cost
    }

    /// Solves for mounting and bias, starting from (and with the prior centred on) `initial`,
    /// normally the nominal mounting with zero bias.
    ///
    /// # Errors
    /// [`CalibrationError::TooFewSamples`] below 3 samples; [`CalibrationError::NonFinite`] for
    /// a non-finite initial value; [`CalibrationError::NotPositiveDefinite`] /
    /// [`CalibrationError::NotConverged`] if the solver fails.
    pub fn solve(&self, initial: &SensorParameters) -> Result<SensorCalibration, CalibrationError> {
        let n = self.samples;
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
        let fit = self.linear_fit();
        let all = [true; PARAMETERS];
        let mut iterations = 0;
        // Pass 1 with the guessed σ², then re-estimate σ² from the residual and solve again.
        let mut sigma2 = self.options.noise_std.powi(2);
        let mut x = x0;
        for _ in 0..2 {
            let (xs, it) = self.levenberg_marquardt(&fit, &x0, &x, &all, sigma2, &prior_info)?;
            iterations += it;
            x = xs;
            sigma2 = (self.normal(&fit, &x).cost / dof).max(f64::MIN_POSITIVE);
        }
        // Posterior covariance (JᵀJ/σ̂² + diag(s)⁻²)⁻¹ at the full solution.
        let ne = self.normal(&fit, &x);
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
                self.levenberg_marquardt(&fit, &x0, &start, &observable, sigma2, &prior_info)?;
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
            residual_rms: (self.normal(&fit, &x).cost.max(0.0) / (3 * n) as f64).sqrt(),
            samples: n,
            condition,
            iterations,
        })
    }

    /// MAP Levenberg–Marquardt over the `free` parameters (the others stay at `start`):
    /// minimises `S(x)/σ² + Σ_p λ₀,p (x_p − x₀,p)²`.
    fn levenberg_marquardt(
        &self,
        fit: &LinearFit,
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
        let scale = prior_info.map(f64::sqrt);
        let mut x = *start;
        let mut ne = self.normal(fit, &x);
        if !ne.cost.is_finite() {
            return Err(CalibrationError::NonFinite {
                what: "calibration statistics",
            });
        }
        let mut obj = objective(&ne, &x);
        let mut lambda = 1e-3;
        for it in 1..=self.options.max_iterations {
            // Gauss–Newton half Hessian and negative half gradient of the objective.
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
                // Step in prior std units; decrease predicted by the quadratic model.
                let step = delta.component_mul(&scale).amax();
                let predicted = 2.0 * delta.dot(&b) - (delta.transpose() * a * delta)[0];
                if step < 1e-12 || predicted <= 1e-14 * (1.0 + obj) {
                    return Ok((x, it));
                }
                let x_new = x + delta;
                let ne_new = self.normal(fit, &x_new);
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

    /// `W* = Σyφᵀ (Σφφᵀ)⁺` (eigenvalues below 1e-12 of the largest dropped: the features of a
    /// single-joint record span fewer than 13 dimensions) and `S* = Σ y∘y − tr(W* Σφyᵀ)`.
    fn linear_fit(&self) -> LinearFit {
        let eig = SymmetricEigen::new(self.phi_phi);
        let top = eig.eigenvalues.amax();
        let inv = eig
            .eigenvalues
            .map(|l| if l > 1e-12 * top { 1.0 / l } else { 0.0 });
        let pinv =
            eig.eigenvectors * FeatureMatrix::from_diagonal(&inv) * eig.eigenvectors.transpose();
        let w_star = self.y_phi * pinv;
        let s_star = self.yy.sum() - w_star.component_mul(&self.y_phi).sum();
        LinearFit {
            w_star,
            s_star: s_star.max(0.0),
        }
    }

    /// `S(x)`, `JᵀJ`, `Jᵀr` from the statistics, with `E = W* − W(x)`:
    /// `S = S* + tr(E Σφφᵀ Eᵀ)`, `J_k = Σ_f D_f φ_k,f`, `JᵀJ = Σ_{f,g} Σφφᵀ_{fg} D_fᵀ D_g`,
    /// `Jᵀr = Σ_f D_fᵀ (E Σφφᵀ)_f`.
    fn normal(&self, fit: &LinearFit, x: &ParameterVector) -> Normal {
        let (m, d) = model(x);
        let e = fit.w_star - m;
        let ephi = e * self.phi_phi;
        let cost = fit.s_star + e.component_mul(&ephi).sum();
        let mut jtj = ParameterMatrix::zeros();
        let mut jtr = ParameterVector::zeros();
        for f in 0..FEATURES {
            jtr += d[f].transpose() * ephi.column(f);
            for g in 0..FEATURES {
                let w = self.phi_phi[(f, g)];
                if w != 0.0 {
                    jtj += d[f].transpose() * d[g] * w;
                }
            }
        }
        Normal { cost, jtj, jtr }
    }
}

/// `W(x)` of `^S a = W φ` (eq. 5 with eq. 7) and the Jacobians `D_f = ∂W_f/∂x` of its 13
/// columns (3×7 each). With `C = ^SR_i = Rz(θ_S)ᵀ Rx(α_S)ᵀ` and `X = ^iX_S`:
/// column `3r + c` (entry `A_rc`) is `X_c C e_r`, column `9 + r` (entry `f_r`) is `C e_r`,
/// column 12 is the bias `b`.
fn model(x: &ParameterVector) -> (Model, [ColumnJacobian; FEATURES]) {
    let pose = SensorPose {
        d: x[0],
        theta: x[1],
        r: x[2],
        alpha: x[3],
    };
    // C = (^iR_S)ᵀ and X = ^iX_S (eq. 7), and their derivatives.
    let c = pose.rotation().matrix().transpose();
    let xs = pose.position();
    let dp = pose.derivatives();
    let c_theta = dp.rotation_by_theta.transpose();
    let c_alpha = dp.rotation_by_alpha.transpose();
    let (x_d, x_r, x_alpha) = (dp.position_by_d, dp.position_by_r, dp.position_by_alpha);
    let mut m = Model::zeros();
    let mut dm = [ColumnJacobian::zeros(); FEATURES];
    for row in 0..3 {
        let (ce, ce_theta, ce_alpha) = (c.column(row), c_theta.column(row), c_alpha.column(row));
        for col in 0..3 {
            let f = 3 * row + col;
            m.set_column(f, &(ce * xs[col]));
            dm[f].set_column(0, &(ce * x_d[col]));
            dm[f].set_column(1, &(ce_theta * xs[col]));
            dm[f].set_column(2, &(ce * x_r[col]));
            dm[f].set_column(3, &(ce_alpha * xs[col] + ce * x_alpha[col]));
        }
        m.set_column(9 + row, &ce);
        dm[9 + row].set_column(1, &ce_theta);
        dm[9 + row].set_column(3, &ce_alpha);
    }
    m.set_column(12, &Vector3::new(x[4], x[5], x[6]));
    dm[12]
        .fixed_view_mut::<3, 3>(0, 4)
        .copy_from(&Matrix3::identity());
    (m, dm)
}

/// Format tag of [`CalibrationFile`].
pub const CALIBRATION_FORMAT: &str = "qddot-calibration/1";

/// One sensor of a [`CalibrationFile`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibratedSensor {
    /// Link 1..n (1-based).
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

    /// Checks the format tag, the link numbers (1..=[`MAX_JOINTS`], each at most once) and
    /// finiteness: what holds for any reader; [`Self::validate_for`] checks the links against
    /// the reader's joint count.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), CalibrationFileError> {
        self.validate_for(MAX_JOINTS)
    }

    /// [`Self::validate`] for a reader with `n` links (`n ≤` [`MAX_JOINTS`]): link numbers
    /// 1..=n, each at most once.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate_for(&self, n: usize) -> Result<(), CalibrationFileError> {
        if self.format != CALIBRATION_FORMAT {
            return Err(CalibrationFileError::Format {
                found: self.format.clone(),
            });
        }
        let n = n.min(MAX_JOINTS);
        let mut seen = [false; MAX_JOINTS];
        for s in &self.sensors {
            if !(1..=n).contains(&s.link) || seen[s.link - 1] {
                return Err(CalibrationFileError::Link { link: s.link, n });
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

    /// Parses and validates JSON ([`Self::validate`]).
    ///
    /// # Errors
    /// Malformed JSON or a failed [`Self::validate`].
    pub fn from_json(text: &str) -> Result<Self, CalibrationFileError> {
        Self::from_json_for(text, MAX_JOINTS)
    }

    /// Parses and validates JSON for a reader with `n` links ([`Self::validate_for`]).
    ///
    /// # Errors
    /// Malformed JSON or a failed [`Self::validate_for`].
    pub fn from_json_for(text: &str, n: usize) -> Result<Self, CalibrationFileError> {
        let f: Self = serde_json::from_str(text)?;
        f.validate_for(n)?;
        Ok(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng as _, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn random_x(rng: &mut ChaCha8Rng) -> ParameterVector {
        ParameterVector::from_fn(|p, _| match p {
            0 | 2 => rng.random_range(-0.2..0.2),
            1 | 3 => rng.random_range(-3.1..3.1),
            _ => rng.random_range(-0.1..0.1),
        })
    }

    /// `D_f = ∂W_f/∂x` against central differences of `W`, on 500 random parameter vectors.
    #[test]
    fn model_jacobian_matches_central_differences() {
        let mut rng = ChaCha8Rng::seed_from_u64(0xca11_0001);
        let h = 1e-6;
        for _ in 0..500 {
            let x = random_x(&mut rng);
            let (_, d) = model(&x);
            for p in 0..PARAMETERS {
                let mut xp = x;
                let mut xm = x;
                xp[p] += h;
                xm[p] -= h;
                let fd = (model(&xp).0 - model(&xm).0) / (2.0 * h);
                for f in 0..FEATURES {
                    let err = (fd.column(f) - d[f].column(p)).amax();
                    assert!(err < 1e-8, "feature {f}, parameter {p}: error {err:e}");
                }
            }
        }
    }

    /// The cost, `JᵀJ` and `Jᵀr` from the sufficient statistics against explicit sums over
    /// the samples, with each sample's Jacobian by central differences of its prediction.
    #[test]
    fn normal_equations_match_explicit_sums() {
        let mut rng = ChaCha8Rng::seed_from_u64(0xca11_0002);
        let truth = SensorParameters::from_vector(&random_x(&mut rng));
        let x = SensorParameters::from_vector(&random_x(&mut rng));
        let mut cal = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
        let mut samples = Vec::new();
        for w in 0..3 {
            let g = ExcitationGeometry {
                gravity: Vector3::new(
                    rng.random_range(-5.0..5.0),
                    rng.random_range(-5.0..5.0),
                    rng.random_range(-5.0..5.0),
                ),
                theta_offset: rng.random_range(-1.0..1.0),
                link_rotation: *nalgebra::Rotation3::from_scaled_axis(Vector3::new(
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                    rng.random_range(-2.0..2.0),
                ))
                .matrix(),
                link_origin: Vector3::new(0.1 * w as f64, -0.2, 0.3),
            };
            cal.begin_window(g).unwrap();
            for _ in 0..40 {
                let mut s = CalibrationSample {
                    q: rng.random_range(-3.0..3.0),
                    qd: rng.random_range(-2.0..2.0),
                    qdd: rng.random_range(-5.0..5.0),
                    acc: Vector3::zeros(),
                };
                s.acc = truth.predict(&g, &s)
                    + Vector3::new(
                        rng.random_range(-0.1..0.1),
                        rng.random_range(-0.1..0.1),
                        rng.random_range(-0.1..0.1),
                    );
                cal.push(&s).unwrap();
                samples.push((g, s));
            }
        }
        let xv = x.to_vector();
        let mut cost = 0.0;
        let mut jtj = ParameterMatrix::zeros();
        let mut jtr = ParameterVector::zeros();
        let h = 1e-6;
        for (g, s) in &samples {
            let r = s.acc - x.predict(g, s);
            cost += r.norm_squared();
            let j = SMatrix::<f64, 3, PARAMETERS>::from_fn(|a, p| {
                let mut xp = xv;
                let mut xm = xv;
                xp[p] += h;
                xm[p] -= h;
                let yp = SensorParameters::from_vector(&xp).predict(g, s);
                let ym = SensorParameters::from_vector(&xm).predict(g, s);
                (yp[a] - ym[a]) / (2.0 * h)
            });
            jtj += j.transpose() * j;
            jtr += j.transpose() * r;
        }
        let ne = cal.normal(&cal.linear_fit(), &xv);
        assert!(
            (ne.cost - cost).abs() < 1e-9 * cost,
            "{} vs {cost}",
            ne.cost
        );
        assert!((ne.jtj - jtj).amax() < 1e-6 * jtj.amax(), "JᵀJ");
        assert!((ne.jtr - jtr).amax() < 1e-6 * jtr.amax(), "Jᵀr");
    }
}
