//! Serialisable plant configuration, its defaults (Table I arm, every effect on, seed 1), the
//! configuration of a custom robot ([`PlantConfig::for_custom_robot`]) and the validation.
//!
//! Every per-joint (per-link) parameter is a vector of the robot's n entries, joint (link)
//! 1..n; [`PlantConfig::validate`] checks the lengths and names the field of a wrong one. The
//! defaults' vectors have the Table I arm's 7 entries.
//!
//! Parameters without a public source are tagged **\[unverified\]** (see
//! `fmu-src/plant/MODEL.md` §0); they are documented defaults meant to be swept.

use std::f64::consts::PI;

use kinematics::{Chain, RobotPreset, SensorPose, Workspace, mass_matrix};
use serde::{Deserialize, Serialize, de};

use crate::PlantError;

/// Standard gravity, the unit "g" of the accelerometer's data sheet \[m/s²\]. (The chain's own
/// gravity vector may use 9.81; the sensor converts with this constant both ways, so the choice
/// cancels.)
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// Temperature at which the accelerometer's coefficients are specified \[°C\].
pub const REFERENCE_TEMPERATURE: f64 = 25.0;

/// Largest internal integration step accepted \[s\] (0.1 ms).
pub const MAX_INTERNAL_STEP: f64 = 1e-4;

/// Smallest internal integration step accepted \[s\] (1 µs): a 1 ms communication step is then
/// 1000 internal steps, ~1 ms of computing for the default arm (100× the default's cost,
/// real time at best); below it a step would take seconds (1e-9 s: ~1 s per 1 ms step) for no
/// accuracy a 1 kHz estimator could see (velocity Verlet's error falls as h², ~1e-11 rad at
/// 1 µs).
pub const MIN_INTERNAL_STEP: f64 = 1e-6;

/// Which arm the plant simulates: a preset of `kinematics::presets` (7 joints), or any chain of
/// 1 to 12 joints ([`kinematics::MAX_JOINTS`]).
///
/// Serialised by name for a preset (`"table_one"`, `"panda"`: [`RobotPreset::as_str`]) and as
/// `{"custom": {"chain": {..}}}` for a chain; in a binary format, as the variant index (the
/// presets in the order of [`RobotPreset::ALL`], then `custom`) and the chain.
#[derive(Clone, Debug, PartialEq)]
pub enum Robot {
    /// A named arm.
    Preset(RobotPreset),
    /// Any chain of 1 to 12 joints.
    Custom {
        /// The chain (its `rotor_inertia` is the motor-side `B`).
        chain: Box<Chain>,
    },
}

impl Robot {
    /// The chain model.
    pub fn chain(&self) -> Chain {
        match self {
            Self::Preset(p) => p.chain(),
            Self::Custom { chain } => (**chain).clone(),
        }
    }

    /// The number of joints n.
    pub fn n(&self) -> usize {
        match self {
            Self::Preset(p) => p.dh_joints().len(),
            Self::Custom { chain } => chain.n(),
        }
    }
}

impl From<RobotPreset> for Robot {
    fn from(p: RobotPreset) -> Self {
        Self::Preset(p)
    }
}

/// The serde name of [`Robot::Custom`].
const CUSTOM: &str = "custom";

/// The serde variant names of [`Robot`]: the presets' names, then [`CUSTOM`] (the binary
/// variant indices follow this order).
const ROBOT_VARIANTS: [&str; RobotPreset::ALL.len() + 1] = {
    let mut names = [CUSTOM; RobotPreset::ALL.len() + 1];
    let mut i = 0;
    while i < RobotPreset::ALL.len() {
        names[i] = RobotPreset::ALL[i].as_str();
        i += 1;
    }
    names
};

/// The body of [`Robot::Custom`] as serde writes it.
#[derive(Serialize)]
struct CustomRef<'a> {
    chain: &'a Chain,
}

/// The body of [`Robot::Custom`] as serde reads it.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CustomBody {
    chain: Box<Chain>,
}

impl Serialize for Robot {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Preset(p) => {
                let index = RobotPreset::ALL.iter().take_while(|q| *q != p).count();
                s.serialize_unit_variant("Robot", index as u32, p.as_str())
            }
            Self::Custom { chain } => s.serialize_newtype_variant(
                "Robot",
                RobotPreset::ALL.len() as u32,
                CUSTOM,
                &CustomRef { chain },
            ),
        }
    }
}

/// Which variant of [`Robot`] a serialised one is.
enum RobotTag {
    Preset(RobotPreset),
    Custom,
}

impl<'de> Deserialize<'de> for RobotTag {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct TagVisitor;
        impl de::Visitor<'_> for TagVisitor {
            type Value = RobotTag;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("variant identifier")
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RobotTag, E> {
                let n = RobotPreset::ALL.len();
                match usize::try_from(v) {
                    Ok(i) if i < n => Ok(RobotTag::Preset(RobotPreset::ALL[i])),
                    Ok(i) if i == n => Ok(RobotTag::Custom),
                    _ => Err(E::invalid_value(
                        de::Unexpected::Unsigned(v),
                        &"a variant index of Robot",
                    )),
                }
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<RobotTag, E> {
                if v == CUSTOM {
                    return Ok(RobotTag::Custom);
                }
                v.parse()
                    .map(RobotTag::Preset)
                    .map_err(|_| E::unknown_variant(v, &ROBOT_VARIANTS))
            }
            fn visit_bytes<E: de::Error>(self, v: &[u8]) -> Result<RobotTag, E> {
                match std::str::from_utf8(v) {
                    Ok(s) => self.visit_str(s),
                    Err(_) => Err(E::invalid_value(de::Unexpected::Bytes(v), &self)),
                }
            }
        }
        d.deserialize_identifier(TagVisitor)
    }
}

impl<'de> Deserialize<'de> for Robot {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct RobotVisitor;
        impl<'de> de::Visitor<'de> for RobotVisitor {
            type Value = Robot;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("enum Robot")
            }
            fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<Robot, A::Error> {
                use de::VariantAccess;
                let (tag, variant) = data.variant::<RobotTag>()?;
                match tag {
                    RobotTag::Preset(p) => variant.unit_variant().map(|()| Robot::Preset(p)),
                    RobotTag::Custom => variant
                        .newtype_variant::<CustomBody>()
                        .map(|b| Robot::Custom { chain: b.chain }),
                }
            }
        }
        d.deserialize_enum("Robot", &ROBOT_VARIANTS, RobotVisitor)
    }
}

/// Time integration scheme of the internal step.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Semi-implicit (symplectic) Euler: velocities from the forces at the current state, then
    /// positions from the new velocities. One ABA per step; stable for `h ω < 2` on the spring
    /// (`h < 0.83 ms` at K = 3e4 for a Panda-like arm). First order.
    SymplecticEuler,
    /// Velocity Verlet with a velocity predictor for the velocity-dependent forces
    /// (`x⁺ = x + h v + h²/2 a`, `ṽ = v + h a`, `a⁺ = f(x⁺, ṽ)`, `v⁺ = v + h/2 (a + a⁺)`):
    /// second order, one ABA per step, stable for `h ω < 2` on the undamped spring. The
    /// default: see the crate docs for the measurement behind the choice.
    VelocityVerlet,
    /// Classical fourth-order Runge–Kutta: four ABAs per step.
    Rk4,
}

/// Joint elasticity `τ_J = K (θ − q) + D (θ̇ − q̇)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JointConfig {
    /// Stiffness `K` per joint \[Nm/rad\] (> 0). Default 1e4 \[unverified: 1e3–1e4 typical\]:
    /// elastic modes 25–66 Hz (joints 1–4) and 180–300 Hz (wrist; joint 7 with the preset's
    /// tool, `kinematics::presets::table_one`) on the Table I arm at its home posture, all
    /// below the 500 Hz Nyquist frequency of a 1 kHz estimator.
    pub stiffness: Vec<f64>,
    /// Damping `D`.
    pub damping: Damping,
}

impl Default for JointConfig {
    fn default() -> Self {
        Self {
            stiffness: vec![1e4; 7],
            damping: Damping::ModalRatio { zeta: 0.05 },
        }
    }
}

/// How the joint damping `D` is given.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Damping {
    /// `D_i = 2 ζ √(K_i μ_i)` with the two-mass reduced inertia `μ_i = B_i M_ii / (B_i + M_ii)`,
    /// `M_ii` the link-side mass-matrix diagonal at the initial posture \[unverified: ζ ≈ 0.01–0.1\].
    ModalRatio {
        /// Modal damping ratio ζ (≥ 0).
        zeta: f64,
    },
    /// Explicit values \[Nm·s/rad\] (≥ 0).
    Explicit {
        /// `D` per joint.
        d: Vec<f64>,
    },
}

/// Motor-side friction `τ_f(θ̇) = F_v θ̇ + F_c tanh(θ̇ / v_s)` (viscous + smooth Coulomb).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrictionConfig {
    /// Friction on or off.
    pub enabled: bool,
    /// Viscous coefficient `F_v` per joint \[Nm·s/rad\].
    pub viscous: Vec<f64>,
    /// Coulomb level `F_c` per joint \[Nm\].
    pub coulomb: Vec<f64>,
    /// Smoothing velocity `v_s` of the Coulomb term \[rad/s\] (> 0).
    pub coulomb_velocity: f64,
}

impl Default for FrictionConfig {
    /// LWR joint 1: `F_c = 11.6 Nm`, `F_v = 14.4 Nm·s/rad` \[src: see
    /// `fmu-src/plant/MODEL.md` §3.2\]; the other joints scaled by their torque rating (176, 176,
    /// 100, 100, 100, 38, 38 Nm) \[unverified scaling\]. `v_s = 0.01 rad/s` \[unverified\].
    fn default() -> Self {
        let scale = [176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0].map(|t| t / 176.0);
        Self {
            enabled: true,
            viscous: scale.map(|s| 14.4 * s).to_vec(),
            coulomb: scale.map(|s| 11.6 * s).to_vec(),
            coulomb_velocity: 0.01,
        }
    }
}

/// Feed-forward of the motor-side joint controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Feedforward {
    /// None: `τ_J,d = 0`, `θ_d = q_d`.
    None,
    /// Gravity compensation: `τ_J,d = g(q_d)`.
    Gravity,
    /// Rigid inverse dynamics: `τ_J,d = M(q_d) q̈_d + C(q_d, q̇_d) q̇_d + g(q_d)` (RNEA), and
    /// `B q̈_d` added to the motor torque.
    InverseDynamics,
}

/// Motor-side PD joint controller:
/// `τ_m = Kp (θ_d − θ) + Kd (θ̇_d − θ̇) + τ_J,d [+ B q̈_d] [+ τ_f(q̇_d)]`,
/// `θ_d = q_d + K⁻¹ τ_J,d`, `θ̇_d = q̇_d`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ControllerConfig {
    /// Controller on; off means `τ_m = 0`.
    pub enabled: bool,
    /// Proportional gain on the motor position per joint \[Nm/rad\].
    pub kp: Vec<f64>,
    /// Derivative gain on the motor velocity per joint \[Nm·s/rad\].
    pub kd: Vec<f64>,
    /// Feed-forward kind.
    pub feedforward: Feedforward,
    /// Add the friction model at `q̇_d` to the motor torque (only if friction is enabled).
    pub friction_feedforward: bool,
    /// Motor torque saturation per joint \[Nm\] (> 0): the commanded `τ_m` is clipped to
    /// `±torque_limit[i]`, as a drive's current limit does. `None` (the default): unlimited.
    /// A robot packed from a URDF takes its joints' `<limit effort>` here.
    pub torque_limit: Option<Vec<f64>>,
}

impl Default for ControllerConfig {
    fn default() -> Self {
        Self {
            enabled: true,
            kp: vec![3000.0, 3000.0, 2000.0, 2000.0, 1000.0, 500.0, 500.0],
            kd: vec![120.0, 120.0, 80.0, 80.0, 40.0, 20.0, 20.0],
            feedforward: Feedforward::InverseDynamics,
            friction_feedforward: true,
            torque_limit: None,
        }
    }
}

/// Motor encoder (paper Section IV.A). Order of effects: filter, noise, quantise, saturate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EncoderConfig {
    /// Resolution in bits over 2π (16: 1 LSB = 9.59e-5 rad).
    pub bits: u32,
    /// Noise standard deviation in LSB (paper: "three bits", taken as σ = 3 LSB).
    pub noise_lsb: f64,
    /// First-order low-pass cut-off \[Hz\].
    pub cutoff_hz: f64,
    /// Lower end of the measurable range \[rad\].
    pub range_min: f64,
    /// Upper end of the measurable range \[rad\].
    pub range_max: f64,
    /// Gaussian noise on.
    pub noise: bool,
    /// Low-pass filter on.
    pub filter: bool,
    /// Quantisation on.
    pub quantization: bool,
    /// Saturation to the range on.
    pub saturation: bool,
}

impl Default for EncoderConfig {
    fn default() -> Self {
        Self {
            bits: 16,
            noise_lsb: 3.0,
            cutoff_hz: 300.0,
            range_min: -PI,
            range_max: PI,
            noise: true,
            filter: true,
            quantization: true,
            saturation: true,
        }
    }
}

/// Joint torque sensor: `τ_J,meas = τ_J + n`, `n ~ N(0, σ_τ²)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorqueSensorConfig {
    /// Noise standard deviation `σ_τ` \[Nm\] \[unverified: 0.01–0.1\].
    pub sigma: f64,
    /// Noise on.
    pub noise: bool,
    /// Stiffness used in `q_meas = θ_meas − τ_J,meas / K` (paper eq. 9: the *estimated* `K_J`);
    /// `None` uses the true `K`.
    pub eq9_stiffness: Option<Vec<f64>>,
}

impl Default for TorqueSensorConfig {
    fn default() -> Self {
        Self {
            sigma: 0.05,
            noise: true,
            eq9_stiffness: None,
        }
    }
}

/// Per-sensor, per-axis values (accelerometer bias, offset drift), given or drawn from the seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum AxisValues {
    /// Given values, link 1..n × axis x, y, z.
    Explicit {
        /// The values.
        values: Vec<[f64; 3]>,
    },
    /// `±magnitude`, the sign of each axis drawn from the seed.
    SeededSigns {
        /// Magnitude (≥ 0).
        magnitude: f64,
    },
    /// Uniform in `[−max_abs, max_abs]`, drawn from the seed.
    SeededUniform {
        /// Bound (≥ 0).
        max_abs: f64,
    },
}

/// One ADXL326 per link (paper Section IV.B, Fig. 3).
///
/// `V = V_0 + S (1 + TC_S (T − 25)) a + S (b + δ (T − 25)) + S n` (a, b, δ, n in g), then the
/// second-order 300 Hz Butterworth low-pass (bilinear at the internal rate), ±16 g saturation,
/// and read back as `a_meas = (V − V_0) / S · g0` with the nominal `S`, `V_0`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AccelerometerConfig {
    /// Nominal mounting per link (what a designer would write down; the estimator's prior).
    pub nominal_poses: Vec<SensorPose>,
    /// True mounting per link (the plant simulates these; calibration is scored against them).
    pub true_poses: Vec<SensorPose>,
    /// 0 g level `V_0` \[V\] (1.5 V at 3 V supply).
    pub zero_g_voltage: f64,
    /// Sensitivity `S` \[V/g\] (0.057).
    pub sensitivity: f64,
    /// Sensitivity temperature coefficient `TC_S` \[1/°C\] (0.01 %/°C = 1e-4).
    pub sensitivity_tempco: f64,
    /// 0 g offset drift `δ` \[g/°C\] per sensor and axis (±1 mg/°C).
    pub offset_drift: AxisValues,
    /// Constant bias `b` at 25 °C \[g\] per sensor and axis (a few mg).
    pub bias: AxisValues,
    /// Noise density, axes x, y, z \[g/√Hz\] (300, 300, 350 µg/√Hz \[unverified\]).
    pub noise_density: [f64; 3],
    /// Low-pass cut-off \[Hz\] (300).
    pub cutoff_hz: f64,
    /// Measurement range ± \[g\] (16).
    pub range_g: f64,
    /// White noise on.
    pub noise: bool,
    /// Low-pass filter on.
    pub filter: bool,
    /// Temperature effects (sensitivity change and offset drift) on.
    pub temperature_effects: bool,
    /// Constant bias on.
    pub bias_enabled: bool,
    /// Saturation on.
    pub saturation: bool,
}

/// Nominal sensor mountings of the Table I arm, link 1..7, in the paper's DH form
/// `(d_S, θ_S, r_S, α_S)` (built by [`SensorPose::from_position`] from the point `^iX_S` in link
/// frame i, θ_S = 0).
///
/// Where an integrator would put them \[approx: a design, no public source\]: every sensor on a
/// bracket about 0.2 m from its own joint axis (the upper end of "a few cm to 0.2 m" of
/// `fmu-src/plant/MODEL.md` §4.5), since the
/// accelerometer-derived q̈ noise is ∝ σ_a / lever. The sensors straddle joints 3, 5 and 7 in
/// pairs 3 cm apart (links 2|3 at the joint-3 drive in mid upper arm, 4|5 at the joint-5
/// drive in mid forearm, 6|7 across the flange), and sensor 1 sits straight below sensor 2
/// at home. Why: in the EKF chain (paper eqs. 3, 4) the upstream angular-acceleration error
/// `δω̇_{i−1}` enters joint i's accelerometer model only through the vector from sensor i−1 to
/// sensor i (`δω̇_{i−1} × (^{i−1}X_v − ^{i−1}X_S + R ^iX_S)`), so a short (or, for link 1,
/// vertical: `δω̇_1 ∥ z_1`) sensor-to-sensor vector keeps the upstream errors out. Measured on
/// the accuracy study (`estimator/tests/accuracy.rs`): with the sensors at the links' distal
/// ends instead (same 0.2 m levers) the median EKF q̈ RMSE is ≈ 1.4× larger.
///
/// | link | `^iX_S` \[m\] | place (home posture) | axis distance |
/// |---|---|---|---|
/// | 1 | (−0.105, 0.2, 0) | shoulder housing, side, below sensor 2 | 0.23 |
/// | 2 | (0, 0.185, −0.2) | end of link 2 at the joint-3 drive, 0.2 m to the side | 0.19 |
/// | 3 | (0, 0.2, −0.185) | start of link 3 across the joint-3 drive | 0.20 |
/// | 4 | (0, −0.185, 0.2) | end of link 4 at the joint-5 drive, 0.2 m to the side | 0.19 |
/// | 5 | (0, 0.2, −0.175) | start of link 5 across the joint-5 drive | 0.20 |
/// | 6 | (0.2, 0.05, 0) | wrist housing, flange side | 0.21 |
/// | 7 | (0.2, 0, 0.08) | tool bracket across the flange | 0.20 |
pub fn default_nominal_poses() -> [SensorPose; 7] {
    [
        SensorPose::from_position([-0.105, 0.2, 0.0], 0.0),
        SensorPose::from_position([0.0, 0.185, -0.2], 0.0),
        SensorPose::from_position([0.0, 0.2, -0.185], 0.0),
        SensorPose::from_position([0.0, -0.185, 0.2], 0.0),
        SensorPose::from_position([0.0, 0.2, -0.175], 0.0),
        SensorPose::from_position([0.2, 0.05, 0.0], 0.0),
        SensorPose::from_position([0.2, 0.0, 0.08], 0.0),
    ]
}

/// True mountings: the nominal ones misplaced by 1–4 mm in `d_S`, `r_S` and 0.5–2.5° in `θ_S`,
/// `α_S` (the `α_S` errors kept ≤ 1° on the long brackets of links 1–5, where `d_S α_S` moves
/// the point: at most ≈ 6 mm in all), a fixed, documented table independent of the seed, so
/// calibration scores are comparable across seeds.
pub fn default_true_poses() -> [SensorPose; 7] {
    let deg = PI / 180.0;
    // (Δd [m], Δθ [rad], Δr [m], Δα [rad])
    let delta = [
        (0.003, 1.5 * deg, -0.002, -0.75 * deg),
        (-0.002, -2.0 * deg, 0.004, 0.75 * deg),
        (0.004, 1.0 * deg, 0.002, 1.0 * deg),
        (-0.003, 2.5 * deg, -0.003, -0.5 * deg),
        (0.002, -1.5 * deg, 0.003, 0.5 * deg),
        (-0.004, 0.5 * deg, -0.001, -2.0 * deg),
        (0.001, -deg, 0.002, 1.5 * deg),
    ];
    let nominal = default_nominal_poses();
    std::array::from_fn(|i| {
        let (dd, dt, dr, da) = delta[i];
        SensorPose {
            d: nominal[i].d + dd,
            theta: nominal[i].theta + dt,
            r: nominal[i].r + dr,
            alpha: nominal[i].alpha + da,
        }
    })
}

impl Default for AccelerometerConfig {
    fn default() -> Self {
        Self {
            nominal_poses: default_nominal_poses().to_vec(),
            true_poses: default_true_poses().to_vec(),
            zero_g_voltage: 1.5,
            sensitivity: 0.057,
            sensitivity_tempco: 1e-4,
            offset_drift: AxisValues::SeededSigns { magnitude: 1e-3 },
            bias: AxisValues::SeededUniform { max_abs: 3e-3 },
            noise_density: [300e-6, 300e-6, 350e-6],
            cutoff_hz: 300.0,
            range_g: 16.0,
            noise: true,
            filter: true,
            temperature_effects: true,
            bias_enabled: true,
            saturation: true,
        }
    }
}

/// Degrees to radians.
const DEG: f64 = PI / 180.0;

/// One MEMS rate gyroscope per link, in the accelerometer's (true) sensor frame: the gyro of a
/// Bosch BMI088 6-axis IMU (`fmu-src/plant/MODEL.md` §4.6 has every figure with its tag).
///
/// Per axis, at every internal step: `y = ω_S + b + w(t) + δ (T − 25) + σ n`, with `ω_S = ^SR_i
/// ω_i` the link's true angular velocity in sensor axes, `b` the constant zero-rate offset,
/// `w` a random walk (the bias instability), `δ` the offset's temperature drift and `n` white
/// noise; then a second-order Butterworth low-pass (bilinear at the internal rate) and, at each
/// sample, saturation at `±range`. Everything in rad/s. Off by default (`enabled = false`):
/// the plant then draws nothing for it and every other output is what it was without a gyro.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GyroConfig {
    /// Gyroscopes simulated (and their outputs written); false: outputs 0.
    pub enabled: bool,
    /// Rate noise density, axes x, y, z \[(rad/s)/√Hz\], one-sided (0.014 °/s/√Hz
    /// \[unverified\]: 2.44e-4).
    pub noise_density: [f64; 3],
    /// Zero-rate offset at 25 °C per sensor and axis \[rad/s\] (uniform in ±1 °/s
    /// \[unverified\]).
    pub bias: AxisValues,
    /// Rate random walk of the bias `w` \[(rad/s)/√s\]: per internal step `w` moves by
    /// `bias_random_walk · √h · N(0, 1)`. Default 1.68e-6, derived from the bias instability of
    /// 2 °/h \[unverified\] (`MODEL.md` §4.6).
    pub bias_random_walk: f64,
    /// Zero-rate offset temperature drift `δ` per sensor and axis \[rad/s per °C\] (±0.015 °/s/K
    /// \[unverified\], signs drawn from the seed).
    pub offset_drift: AxisValues,
    /// Low-pass cut-off \[Hz\] (230 \[unverified\]: a BMI088 filter setting).
    pub cutoff_hz: f64,
    /// Measurement range ± \[rad/s\] (2000 °/s \[src: BMI088 data sheet\] = 34.9 rad/s).
    pub range: f64,
    /// White noise on.
    pub noise: bool,
    /// Low-pass filter on.
    pub filter: bool,
    /// Constant zero-rate offset on.
    pub bias_enabled: bool,
    /// Bias random walk (bias instability) on.
    pub random_walk: bool,
    /// Offset temperature drift on.
    pub temperature_effects: bool,
    /// Saturation at the range on.
    pub saturation: bool,
}

impl Default for GyroConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            noise_density: [0.014 * DEG; 3],
            bias: AxisValues::SeededUniform { max_abs: DEG },
            bias_random_walk: DEFAULT_GYRO_RANDOM_WALK,
            offset_drift: AxisValues::SeededSigns {
                magnitude: 0.015 * DEG,
            },
            cutoff_hz: 230.0,
            range: 2000.0 * DEG,
            noise: true,
            filter: true,
            bias_enabled: true,
            random_walk: true,
            temperature_effects: true,
            saturation: true,
        }
    }
}

/// The default rate random walk of the gyro's bias \[(rad/s)/√s\], derived from the BMI088's
/// bias instability `B` = 2 °/h \[unverified\]: the random walk whose Allan deviation
/// `K √(τ/3)` reaches `B` at τ = 100 s, `K = B √(3/τ)` = 1.68e-6 \[derived, approx: a
/// random walk stands in for the flicker floor the figure describes\].
pub const DEFAULT_GYRO_RANDOM_WALK: f64 = 2.0 / 3600.0 * DEG * 0.173_205_080_756_887_72;

/// Which sensor of a link a fault hits.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FaultSensor {
    /// The accelerometer (all three axes).
    #[default]
    Acc,
    /// The gyroscope (all three axes; needs `gyro.enabled`).
    Gyro,
}

/// What a fault does to its sensor's three axes (`MODEL.md` §4.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum FaultKind {
    /// No fault.
    #[default]
    None,
    /// The reading holds the sample of the last internal step at or before `time`.
    Stuck,
    /// `size` (m/s² for the accelerometer, rad/s for the gyro) is added to every reading from
    /// `time` on (before saturation).
    BiasStep,
    /// Every reading from `time` on is NaN.
    Dropout,
    /// The sensor's white noise is multiplied by `size` (≥ 0) on the internal steps in
    /// `[time, time + duration)`.
    NoiseBurst,
}

impl FaultSensor {
    /// Its name (`acc`, `gyro`): the FMU's Enumeration item and the serde name.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Acc => "acc",
            Self::Gyro => "gyro",
        }
    }
}

impl FaultKind {
    /// Its name (`none`, `stuck`, `bias_step`, `dropout`, `noise_burst`): the FMU's
    /// Enumeration item and the serde name.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Stuck => "stuck",
            Self::BiasStep => "bias_step",
            Self::Dropout => "dropout",
            Self::NoiseBurst => "noise_burst",
        }
    }
}

/// One fault slot of a link.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(default, deny_unknown_fields)]
pub struct FaultConfig {
    /// The sensor it hits.
    pub sensor: FaultSensor,
    /// What it does.
    pub kind: FaultKind,
    /// Onset, simulation time \[s\] (≥ 0).
    pub time: f64,
    /// Size: the bias step (m/s² or rad/s), or the noise factor of a burst (≥ 0).
    pub size: f64,
    /// Length of a noise burst \[s\] (≥ 0).
    pub duration: f64,
}

/// Sensor temperature `T(t) = mean + amplitude · sin(ω t)` (paper eq. 11: 25 + 25 sin(t/2) °C);
/// held at `mean` when not varying. Not measured: the estimator never sees it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TemperatureConfig {
    /// Time-varying (true) or held at `mean` (false).
    pub varying: bool,
    /// Mean \[°C\].
    pub mean: f64,
    /// Amplitude \[°C\].
    pub amplitude: f64,
    /// Angular frequency ω \[rad/s\].
    pub angular_frequency: f64,
}

impl Default for TemperatureConfig {
    fn default() -> Self {
        Self {
            varying: true,
            mean: 25.0,
            amplitude: 25.0,
            angular_frequency: 0.5,
        }
    }
}

/// Everything the plant needs. `Default`: the Table I arm, every effect on, seed 1.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantConfig {
    /// The arm.
    pub robot: Robot,
    /// Seed of every random source (encoder, torque sensor and accelerometer noise; seeded
    /// bias and drift values), each its own ChaCha8 stream.
    pub seed: u64,
    /// Initial posture per joint \[rad\]; the plant starts at rest in equilibrium there.
    pub initial_q: Vec<f64>,
    /// Initial time `t_0` \[s\]; time is `t_0 + k · internal_step + r` (`Plant::time`).
    pub start_time: f64,
    /// Internal integration step \[s\], from 1e-6 to 1e-4 (default 1e-4).
    pub internal_step: f64,
    /// Integration scheme.
    pub integrator: Integrator,
    /// Joint elasticity.
    pub joint: JointConfig,
    /// Motor friction.
    pub friction: FrictionConfig,
    /// Motor-side joint controller.
    pub controller: ControllerConfig,
    /// Motor encoders.
    pub encoder: EncoderConfig,
    /// Joint torque sensors.
    pub torque_sensor: TorqueSensorConfig,
    /// Link accelerometers.
    pub accelerometer: AccelerometerConfig,
    /// Accelerometer (and gyro) temperature.
    pub temperature: TemperatureConfig,
    /// Link gyroscopes (off by default).
    pub gyro: GyroConfig,
    /// Sensor faults: empty (none, the default) or one slot per link 1..n.
    pub faults: Vec<FaultConfig>,
}

/// Home posture of the Table I arm (equal to `trajectory::HOME`; a test checks it).
pub const DEFAULT_INITIAL_Q: [f64; 7] = [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0];

impl Default for PlantConfig {
    fn default() -> Self {
        Self {
            robot: Robot::Preset(RobotPreset::TableOne),
            seed: 1,
            initial_q: DEFAULT_INITIAL_Q.to_vec(),
            start_time: 0.0,
            internal_step: 1e-4,
            integrator: Integrator::VelocityVerlet,
            joint: JointConfig::default(),
            friction: FrictionConfig::default(),
            controller: ControllerConfig::default(),
            encoder: EncoderConfig::default(),
            torque_sensor: TorqueSensorConfig::default(),
            accelerometer: AccelerometerConfig::default(),
            temperature: TemperatureConfig::default(),
            gyro: GyroConfig::default(),
            faults: Vec::new(),
        }
    }
}

/// The per-joint parameters of a custom robot ([`PlantConfig::for_custom_robot`]), each a
/// vector of the chain's n entries (joint, or link, 1..n). These have no default a plant could
/// derive from the chain: they describe the drives, the controller tuning and the sensor
/// mounting.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotParameters {
    /// Initial posture \[rad\] (the plant starts at rest in equilibrium there).
    pub initial_q: Vec<f64>,
    /// Joint stiffness `K` \[Nm/rad\] (> 0).
    pub stiffness: Vec<f64>,
    /// Viscous motor friction `F_v` \[Nm·s/rad\] (≥ 0).
    pub friction_viscous: Vec<f64>,
    /// Coulomb motor friction `F_c` \[Nm\] (≥ 0).
    pub friction_coulomb: Vec<f64>,
    /// Controller proportional gain on the motor position \[Nm/rad\] (≥ 0).
    pub kp: Vec<f64>,
    /// Controller derivative gain on the motor velocity \[Nm·s/rad\] (≥ 0).
    pub kd: Vec<f64>,
    /// Nominal accelerometer mountings, one per link (paper eq. 7).
    pub nominal_poses: Vec<SensorPose>,
    /// True accelerometer mountings, one per link (what the plant simulates).
    pub true_poses: Vec<SensorPose>,
}

impl PlantConfig {
    /// The configuration of a custom robot: `chain` (any n of 1 to 12; its `rotor_inertia` is
    /// the motor-side `B`, which must be > 0) with the per-joint parameters `joints`, and
    /// everything else as the default configuration has it, validated.
    ///
    /// What the caller supplies and what is derived:
    /// - supplied (per joint, [`RobotParameters`]): `initial_q`, `K`, friction `F_v`, `F_c`,
    ///   controller `kp`, `kd`, the nominal and true sensor mountings; and, in the chain, the
    ///   rotor inertia `B`;
    /// - derived: the joint damping `D_i = 2 ζ √(K_i μ_i)` with `ζ = 0.05`
    ///   ([`Damping::ModalRatio`]; `μ_i` from the mass matrix at `initial_q` and `B_i`), and
    ///   eq. 9's stiffness is the true `K` (`eq9_stiffness: None`); the accelerometers' seeded
    ///   biases and drifts are drawn for the n sensors;
    /// - the defaults, the same for every robot: seed 1, internal step 0.1 ms, velocity Verlet,
    ///   the friction's `v_s`, the controller's inverse-dynamics and friction feed-forward,
    ///   the encoder (16 bit), the torque sensor, the ADXL326's electrical figures, the
    ///   temperature cycle.
    ///
    /// Any field can be changed afterwards (e.g. `joint.damping = Damping::Explicit { d }`);
    /// then [`Self::validate`] again.
    ///
    /// # Errors
    /// As [`Self::validate`]: a vector without n entries ([`PlantError::WrongLength`], naming
    /// the field), a value out of its domain, an invalid chain, an unstable internal step.
    pub fn for_custom_robot(chain: Chain, joints: RobotParameters) -> Result<Self, PlantError> {
        let defaults = Self::default();
        let c = Self {
            robot: Robot::Custom {
                chain: Box::new(chain),
            },
            initial_q: joints.initial_q,
            joint: JointConfig {
                stiffness: joints.stiffness,
                ..defaults.joint
            },
            friction: FrictionConfig {
                viscous: joints.friction_viscous,
                coulomb: joints.friction_coulomb,
                ..defaults.friction
            },
            controller: ControllerConfig {
                kp: joints.kp,
                kd: joints.kd,
                ..defaults.controller
            },
            accelerometer: AccelerometerConfig {
                nominal_poses: joints.nominal_poses,
                true_poses: joints.true_poses,
                ..defaults.accelerometer
            },
            ..defaults
        };
        c.validate()?;
        Ok(c)
    }

    /// The number of joints n of the robot.
    pub fn n(&self) -> usize {
        self.robot.n()
    }

    /// Every switchable sensor effect off (noise, filters, quantisation, saturation, bias,
    /// temperature): the sensors return the true signals. Dynamics unchanged.
    pub fn ideal_sensors(mut self) -> Self {
        let e = &mut self.encoder;
        (e.noise, e.filter, e.quantization, e.saturation) = (false, false, false, false);
        self.torque_sensor.noise = false;
        let a = &mut self.accelerometer;
        (
            a.noise,
            a.filter,
            a.temperature_effects,
            a.bias_enabled,
            a.saturation,
        ) = (false, false, false, false, false);
        let g = &mut self.gyro;
        (
            g.noise,
            g.filter,
            g.bias_enabled,
            g.random_walk,
            g.temperature_effects,
            g.saturation,
        ) = (false, false, false, false, false, false);
        self.temperature.varying = false;
        self
    }

    /// Checks every parameter; the error names the first bad one and why.
    ///
    /// # Errors
    /// [`PlantError::InvalidParameter`] (negative stiffness, non-finite value, step too large,
    /// cut-off above Nyquist …), [`PlantError::WrongLength`] for a per-joint vector without
    /// the robot's n entries, or [`PlantError::Robot`] for an invalid chain (zero mass …).
    pub fn validate(&self) -> Result<(), PlantError> {
        let chain = self.robot.chain();
        chain.validate()?;
        for (i, &b) in chain.rotor_inertia.iter().enumerate() {
            positive(&format!("robot.rotor_inertia[{i}]"), b)?;
        }
        self.check_lengths(chain.n())?;
        finite_all("initial_q", &self.initial_q)?;
        finite("start_time", self.start_time)?;
        let h = self.internal_step;
        positive("internal_step", h)?;
        if h > MAX_INTERNAL_STEP * (1.0 + 1e-12) {
            return Err(invalid("internal_step", h, "must be <= 1e-4 s (0.1 ms)"));
        }
        if h < MIN_INTERNAL_STEP * (1.0 - 1e-12) {
            return Err(invalid(
                "internal_step",
                h,
                "must be >= 1e-6 s (MIN_INTERNAL_STEP, 1 µs: shorter steps take seconds per \
                 communication step)",
            ));
        }
        let nyquist = 0.5 / h;

        for (i, &k) in self.joint.stiffness.iter().enumerate() {
            positive(&format!("joint.stiffness[{i}]"), k)?;
        }
        match &self.joint.damping {
            Damping::ModalRatio { zeta } => non_negative("joint.damping.zeta", *zeta)?,
            Damping::Explicit { d } => non_negative_all("joint.damping.d", d)?,
        }

        let f = &self.friction;
        non_negative_all("friction.viscous", &f.viscous)?;
        non_negative_all("friction.coulomb", &f.coulomb)?;
        positive("friction.coulomb_velocity", f.coulomb_velocity)?;

        let c = &self.controller;
        non_negative_all("controller.kp", &c.kp)?;
        non_negative_all("controller.kd", &c.kd)?;
        if let Some(limit) = &c.torque_limit {
            for (i, &v) in limit.iter().enumerate() {
                positive(&format!("controller.torque_limit[{i}]"), v)?;
            }
        }

        let e = &self.encoder;
        if !(1..=31).contains(&e.bits) {
            return Err(invalid(
                "encoder.bits",
                f64::from(e.bits),
                "must be in 1..=31",
            ));
        }
        non_negative("encoder.noise_lsb", e.noise_lsb)?;
        cutoff("encoder.cutoff_hz", e.cutoff_hz, nyquist)?;
        finite("encoder.range_min", e.range_min)?;
        finite("encoder.range_max", e.range_max)?;
        if e.range_max <= e.range_min {
            return Err(invalid(
                "encoder.range_max",
                e.range_max,
                "must be > range_min",
            ));
        }

        let t = &self.torque_sensor;
        non_negative("torque_sensor.sigma", t.sigma)?;
        if let Some(k) = &t.eq9_stiffness {
            for (i, &v) in k.iter().enumerate() {
                positive(&format!("torque_sensor.eq9_stiffness[{i}]"), v)?;
            }
        }

        let a = &self.accelerometer;
        for (name, poses) in [
            ("accelerometer.nominal_poses", &a.nominal_poses),
            ("accelerometer.true_poses", &a.true_poses),
        ] {
            for (i, p) in poses.iter().enumerate() {
                if !p.is_finite() {
                    return Err(invalid(&format!("{name}[{i}]"), f64::NAN, "must be finite"));
                }
            }
        }
        finite("accelerometer.zero_g_voltage", a.zero_g_voltage)?;
        positive("accelerometer.sensitivity", a.sensitivity)?;
        finite("accelerometer.sensitivity_tempco", a.sensitivity_tempco)?;
        axis_values("accelerometer.offset_drift", &a.offset_drift)?;
        axis_values("accelerometer.bias", &a.bias)?;
        non_negative_all("accelerometer.noise_density", &a.noise_density)?;
        cutoff("accelerometer.cutoff_hz", a.cutoff_hz, nyquist)?;
        positive("accelerometer.range_g", a.range_g)?;

        let tc = &self.temperature;
        finite("temperature.mean", tc.mean)?;
        finite("temperature.amplitude", tc.amplitude)?;
        finite("temperature.angular_frequency", tc.angular_frequency)?;

        let g = &self.gyro;
        non_negative_all("gyro.noise_density", &g.noise_density)?;
        axis_values("gyro.bias", &g.bias)?;
        non_negative("gyro.bias_random_walk", g.bias_random_walk)?;
        axis_values("gyro.offset_drift", &g.offset_drift)?;
        cutoff("gyro.cutoff_hz", g.cutoff_hz, nyquist)?;
        positive("gyro.range", g.range)?;

        for (i, f) in self.faults.iter().enumerate() {
            let name = |field: &str| format!("faults[{i}].{field}");
            non_negative(&name("time"), f.time)?;
            finite(&name("size"), f.size)?;
            non_negative(&name("duration"), f.duration)?;
            if f.kind == FaultKind::NoiseBurst && f.size < 0.0 {
                return Err(invalid(
                    &name("size"),
                    f.size,
                    "must be >= 0 for a noise burst (the noise's factor)",
                ));
            }
            if f.kind != FaultKind::None && f.sensor == FaultSensor::Gyro && !g.enabled {
                return Err(invalid(
                    &name("sensor"),
                    f64::NAN,
                    "is the gyro, but the gyro is disabled (gyro.enabled = false)",
                ));
            }
        }
        self.check_step_stability(&chain)
    }

    /// Every per-joint (per-link) vector has the robot's `n` entries.
    fn check_lengths(&self, n: usize) -> Result<(), PlantError> {
        let mut lengths = vec![
            ("initial_q", self.initial_q.len()),
            ("joint.stiffness", self.joint.stiffness.len()),
            ("friction.viscous", self.friction.viscous.len()),
            ("friction.coulomb", self.friction.coulomb.len()),
            ("controller.kp", self.controller.kp.len()),
            ("controller.kd", self.controller.kd.len()),
            (
                "accelerometer.nominal_poses",
                self.accelerometer.nominal_poses.len(),
            ),
            (
                "accelerometer.true_poses",
                self.accelerometer.true_poses.len(),
            ),
        ];
        if let Damping::Explicit { d } = &self.joint.damping {
            lengths.push(("joint.damping.d", d.len()));
        }
        if let Some(k) = &self.torque_sensor.eq9_stiffness {
            lengths.push(("torque_sensor.eq9_stiffness", k.len()));
        }
        if let Some(l) = &self.controller.torque_limit {
            lengths.push(("controller.torque_limit", l.len()));
        }
        for (name, v) in [
            (
                "accelerometer.offset_drift.values",
                &self.accelerometer.offset_drift,
            ),
            ("accelerometer.bias.values", &self.accelerometer.bias),
            ("gyro.offset_drift.values", &self.gyro.offset_drift),
            ("gyro.bias.values", &self.gyro.bias),
        ] {
            if let AxisValues::Explicit { values } = v {
                lengths.push((name, values.len()));
            }
        }
        if !self.faults.is_empty() {
            lengths.push(("faults", self.faults.len()));
        }
        match lengths.into_iter().find(|&(_, len)| len != n) {
            Some((parameter, len)) => Err(PlantError::WrongLength {
                parameter: parameter.to_owned(),
                len,
                n,
            }),
            None => Ok(()),
        }
    }

    /// Joint damping `D` per joint: explicit, or from the modal ratio at the initial posture.
    pub(crate) fn resolve_damping(&self, chain: &Chain) -> Vec<f64> {
        match &self.joint.damping {
            Damping::Explicit { d } => d.clone(),
            Damping::ModalRatio { zeta } => {
                let mut ws = Workspace::for_chain(chain);
                let m = mass_matrix(chain, &mut ws, &self.initial_q);
                (0..chain.n())
                    .map(|i| {
                        let b = chain.rotor_inertia[i];
                        let mu = b * m[(i, i)] / (b + m[(i, i)]);
                        2.0 * zeta * (self.joint.stiffness[i] * mu).sqrt()
                    })
                    .collect()
            }
        }
    }

    /// Explicit-integration stability on each joint's two-mass elastic mode at the initial
    /// posture: `ω_i² = K_i ((M⁻¹)_ii + 1/B_i)`, damping rates `D_i ((M⁻¹)_ii + 1/B_i)` and
    /// `(Kd_i + F_v,i + F_c,i / v_s) / B_i` (the smooth Coulomb term's slope at rest). Limits on
    /// `h ω` and `h c` are inside the scalar stability regions of each scheme (symplectic Euler
    /// and velocity Verlet: `h ω < 2` undamped, shrinking to `h ω < 1/ζ` when damped; RK4
    /// `h ω < 2.8`), with margin for the posture dependence of M.
    fn check_step_stability(&self, chain: &Chain) -> Result<(), PlantError> {
        let (omega_limit, damping_limit) = match self.integrator {
            Integrator::SymplecticEuler => (1.8, 0.8),
            Integrator::VelocityVerlet => (1.8, 1.0),
            Integrator::Rk4 => (2.5, 2.0),
        };
        let mut ws = Workspace::for_chain(chain);
        let m = mass_matrix(chain, &mut ws, &self.initial_q).clone();
        let Some(chol) = m.cholesky() else {
            return Err(invalid(
                "initial_q",
                f64::NAN,
                "the mass matrix there is not positive definite",
            ));
        };
        let m_inv = chol.inverse();
        let d = self.resolve_damping(chain);
        let h = self.internal_step;
        let f = &self.friction;
        for i in 0..chain.n() {
            let b = chain.rotor_inertia[i];
            let inv_mu = m_inv[(i, i)] + 1.0 / b;
            let omega = (self.joint.stiffness[i] * inv_mu).sqrt();
            let mut motor = if self.controller.enabled {
                self.controller.kd[i]
            } else {
                0.0
            };
            if f.enabled {
                motor += f.viscous[i] + f.coulomb[i] / f.coulomb_velocity;
            }
            let c = (d[i] * inv_mu).max(motor / b);
            if h * omega > omega_limit || h * c > damping_limit {
                return Err(PlantError::UnstableStep {
                    h,
                    joint: i + 1,
                    h_omega: h * omega,
                    omega_limit,
                    h_damping: h * c,
                    damping_limit,
                });
            }
        }
        Ok(())
    }
}

fn invalid(parameter: &str, value: f64, reason: &'static str) -> PlantError {
    PlantError::InvalidParameter {
        parameter: parameter.to_owned(),
        value,
        reason,
    }
}

fn finite(name: &str, v: f64) -> Result<(), PlantError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, v, "must be finite"))
    }
}

fn finite_all(name: &str, v: &[f64]) -> Result<(), PlantError> {
    for (i, &x) in v.iter().enumerate() {
        finite(&format!("{name}[{i}]"), x)?;
    }
    Ok(())
}

fn positive(name: &str, v: f64) -> Result<(), PlantError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(name, v, "must be finite and > 0"))
    }
}

fn non_negative(name: &str, v: f64) -> Result<(), PlantError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(invalid(name, v, "must be finite and >= 0"))
    }
}

fn non_negative_all(name: &str, v: &[f64]) -> Result<(), PlantError> {
    for (i, &x) in v.iter().enumerate() {
        non_negative(&format!("{name}[{i}]"), x)?;
    }
    Ok(())
}

fn cutoff(name: &str, f: f64, nyquist: f64) -> Result<(), PlantError> {
    positive(name, f)?;
    if f >= nyquist {
        return Err(invalid(
            name,
            f,
            "must be below the Nyquist frequency of the internal step",
        ));
    }
    Ok(())
}

fn axis_values(name: &str, v: &AxisValues) -> Result<(), PlantError> {
    match v {
        AxisValues::Explicit { values } => {
            for (i, row) in values.iter().enumerate() {
                finite_all(&format!("{name}.values[{i}]"), row)?;
            }
            Ok(())
        }
        AxisValues::SeededSigns { magnitude } => {
            non_negative(&format!("{name}.magnitude"), *magnitude)
        }
        AxisValues::SeededUniform { max_abs } => non_negative(&format!("{name}.max_abs"), *max_abs),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The robot field reads and writes the JSON it always had: a preset by name, a chain as
    /// `{"custom": {"chain": ..}}`; unknown names are refused with the valid ones.
    #[test]
    fn robot_json_is_a_name_or_a_custom_chain() {
        let json = serde_json::to_value(PlantConfig::default()).unwrap();
        assert_eq!(json["robot"], "table_one");
        for (name, preset) in [
            ("table_one", RobotPreset::TableOne),
            ("panda", RobotPreset::Panda),
        ] {
            let c: PlantConfig =
                serde_json::from_str(&format!(r#"{{"robot": "{name}"}}"#)).unwrap();
            assert_eq!(c.robot, Robot::Preset(preset));
            assert_eq!(
                serde_json::to_string(&c.robot).unwrap(),
                format!("\"{name}\"")
            );
        }
        let mut chain = kinematics::presets::panda();
        chain.rotor_inertia[2] = 0.3;
        let chain_json = serde_json::to_string(&chain).unwrap();
        let text = format!(r#"{{"custom":{{"chain":{chain_json}}}}}"#);
        let custom: Robot = serde_json::from_str(&text).unwrap();
        assert_eq!(custom.chain(), chain);
        assert_eq!(serde_json::to_string(&custom).unwrap(), text);
        let e = serde_json::from_str::<Robot>(r#""lwr""#).unwrap_err();
        assert!(
            e.to_string().starts_with(
                "unknown variant `lwr`, expected one of `table_one`, `panda`, `custom`"
            ),
            "{e}"
        );
        assert!(serde_json::from_str::<Robot>(r#"{"custom": {}}"#).is_err());
        assert!(serde_json::from_str::<Robot>(r#"{"panda": {"chain": 1}}"#).is_err());
    }

    /// An unknown key anywhere in the configuration is refused, naming it (a misspelt key
    /// used to be ignored silently: `{"stifness": 5}` gave the default stiffness); what the
    /// configuration writes parses back.
    #[test]
    fn unknown_keys_are_refused_with_their_names() {
        for (json, key) in [
            (r#"{"stifness": 5}"#, "stifness"),
            (r#"{"joint": {"stifness": [5]}}"#, "stifness"),
            (
                r#"{"joint": {"damping": {"modal_ratio": {"zeta": 0.1, "z": 1}}}}"#,
                "z",
            ),
            (r#"{"friction": {"coulomb_vel": 0.1}}"#, "coulomb_vel"),
            (r#"{"controller": {"kpp": [1]}}"#, "kpp"),
            (r#"{"encoder": {"bit": 12}}"#, "bit"),
            (r#"{"torque_sensor": {"sigma_nm": 0.1}}"#, "sigma_nm"),
            (r#"{"accelerometer": {"cutoff": 100}}"#, "cutoff"),
            (
                r#"{"accelerometer": {"bias": {"seeded_signs": {"magnitude": 1, "m": 2}}}}"#,
                "m",
            ),
            (r#"{"temperature": {"omega": 1}}"#, "omega"),
            (
                r#"{"robot": {"custom": {"gears": 1, "chain": null}}}"#,
                "gears",
            ),
        ] {
            let e = serde_json::from_str::<PlantConfig>(json)
                .unwrap_err()
                .to_string();
            assert!(e.contains(&format!("unknown field `{key}`")), "{json}: {e}");
        }
        let e = serde_json::from_str::<PlantConfig>(r#"{"stifness": 5}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("expected one of `robot`, `seed`"), "{e}");
        let written = serde_json::to_string(&PlantConfig::default()).unwrap();
        let back: PlantConfig = serde_json::from_str(&written).unwrap();
        assert_eq!(back, PlantConfig::default());
        let params = RobotParameters {
            initial_q: vec![0.0],
            stiffness: vec![1.0],
            friction_viscous: vec![0.0],
            friction_coulomb: vec![0.0],
            kp: vec![0.0],
            kd: vec![0.0],
            nominal_poses: vec![],
            true_poses: vec![],
        };
        let mut v = serde_json::to_value(&params).unwrap();
        let back: RobotParameters = serde_json::from_value(v.clone()).unwrap();
        assert_eq!(back, params);
        v["gain"] = 1.0.into();
        let e = serde_json::from_value::<RobotParameters>(v).unwrap_err();
        assert!(e.to_string().contains("unknown field `gain`"), "{e}");
    }

    /// The internal step's bounds, refused naming the value and the bound.
    #[test]
    fn internal_step_bounds_are_named() {
        let at = |h: f64| {
            PlantConfig {
                internal_step: h,
                ..PlantConfig::default()
            }
            .validate()
        };
        let e = at(1e-9).unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid plant parameter `internal_step` = 0.000000001: must be >= 1e-6 s \
             (MIN_INTERNAL_STEP, 1 µs: shorter steps take seconds per communication step)"
        );
        let e = at(2e-4).unwrap_err().to_string();
        assert!(e.contains("= 0.0002: must be <= 1e-4 s"), "{e}");
        at(MIN_INTERNAL_STEP).unwrap();
        at(MAX_INTERNAL_STEP).unwrap();
    }

    /// In postcard (the FMU state) a robot is its variant index, then the chain for `custom`.
    #[test]
    fn robot_postcard_is_the_variant_index_then_the_chain() {
        let bytes = |r: &Robot| postcard::to_allocvec(r).unwrap();
        assert_eq!(bytes(&Robot::Preset(RobotPreset::TableOne)), [0]);
        assert_eq!(bytes(&Robot::Preset(RobotPreset::Panda)), [1]);
        let chain = kinematics::presets::table_one();
        let custom = Robot::Custom {
            chain: Box::new(chain.clone()),
        };
        let encoded = bytes(&custom);
        assert_eq!(encoded[0], 2);
        assert_eq!(encoded[1..], postcard::to_allocvec(&chain).unwrap());
        for r in [
            Robot::Preset(RobotPreset::TableOne),
            Robot::Preset(RobotPreset::Panda),
            custom,
        ] {
            let back: Robot = postcard::from_bytes(&bytes(&r)).unwrap();
            assert_eq!(back, r);
        }
        assert!(postcard::from_bytes::<Robot>(&[3]).is_err());
    }
}
