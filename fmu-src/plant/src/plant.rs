//! The simulated plant: flexible-joint dynamics, controller, integrator and sensors, for a
//! robot of any joint count n (every per-joint buffer sized once, in [`Plant::new`]).

#[cfg(feature = "reference")]
mod reference;

use kinematics::{
    Chain, ChainDynamics, MAX_JOINTS, SensorPose, Workspace, angle_addition_max_step,
    kinetic_energy, potential_energy, sin_cos_by_angle_addition, sin_cos_of_sum,
};
use nalgebra::{DVector, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::PlantError;
use crate::config::{
    AxisValues, FaultKind, FaultSensor, Feedforward, Integrator, PlantConfig,
    REFERENCE_TEMPERATURE, STANDARD_GRAVITY,
};
use crate::filters::{Butterworth2, FirstOrderLowPass};
use crate::tanh::tanh_lanes;

/// The most internal steps one [`Plant::step`] takes (1e8: 10⁴ s at 0.1 ms, minutes of
/// computing); a longer step is refused instead of running for hours.
pub const MAX_STEPS_PER_CALL: f64 = 1e8;

/// A communication step ending within this fraction of the internal step of a tick of the
/// internal grid `t_0 + k h` ends on that tick (1e-9: 1e-13 s at 0.1 ms). The difference is the
/// rounding of the master's time arithmetic (`10 · 1e-4 ≠ 1e-3` in floating point), not time
/// to simulate: the clock stays on the grid, so that steps which are whole multiples of the
/// internal step take exactly those whole steps. The tolerance is also at least 4 ulps of the
/// time itself (what a master's `t_{k+1} − t_k` can be off by late in a long run).
pub const GRID_SNAP: f64 = 1e-9;

/// A joint-space vector (joint 1..n).
pub type JointVector = DVector<f64>;

/// Inputs held over one communication step (each a vector of the robot's n entries).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// Desired link position `q_d` \[rad\].
    pub q_d: JointVector,
    /// Desired link velocity `q̇_d` \[rad/s\].
    pub qd_d: JointVector,
    /// Desired link acceleration `q̈_d` \[rad/s²\].
    pub qdd_d: JointVector,
    /// External torque on the link side `τ_ext` \[Nm\].
    pub tau_ext: JointVector,
}

impl PlantInputs {
    /// At rest at posture `q` (its length is the joint count), no external torque.
    pub fn at_rest(q: impl AsRef<[f64]>) -> Self {
        let q = q.as_ref();
        let n = q.len();
        Self {
            q_d: JointVector::from_column_slice(q),
            qd_d: JointVector::zeros(n),
            qdd_d: JointVector::zeros(n),
            tau_ext: JointVector::zeros(n),
        }
    }

    /// All zero, for n joints.
    pub fn zeros(n: usize) -> Self {
        Self::at_rest(vec![0.0; n])
    }
}

/// What the plant shows after each communication step (sensors sampled at its end) and the
/// truth behind it; joint vectors of n entries, one accelerometer per link.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// Measured link position `q_meas = θ_meas − τ_J,meas / K` (paper eq. 9) \[rad\].
    pub q_meas: JointVector,
    /// Measured motor position (encoder) \[rad\].
    pub theta_meas: JointVector,
    /// Measured joint torque \[Nm\].
    pub tau_j_meas: JointVector,
    /// Accelerometer readings, link 1..n, in sensor axes \[m/s²\].
    pub acc: Vec<Vector3<f64>>,
    /// True specific force at the true sensor poses, in sensor axes \[m/s²\].
    pub acc_true: Vec<Vector3<f64>>,
    /// Gyroscope readings, link 1..n, in the accelerometer's sensor axes \[rad/s\] (0 with
    /// the gyro disabled).
    pub gyro: Vec<Vector3<f64>>,
    /// True angular velocity of each link in its sensor axes, `^SR_i ω_i` \[rad/s\] (0 with
    /// the gyro disabled).
    pub gyro_true: Vec<Vector3<f64>>,
    /// True link position `q` \[rad\].
    pub q: JointVector,
    /// True link velocity `q̇` \[rad/s\].
    pub qd: JointVector,
    /// True link acceleration `q̈` \[rad/s²\].
    pub qdd: JointVector,
    /// True motor position `θ` \[rad\].
    pub theta: JointVector,
    /// True motor velocity `θ̇` \[rad/s\].
    pub theta_dot: JointVector,
    /// True joint torque `τ_J` \[Nm\].
    pub tau_j: JointVector,
    /// Motor torque `τ_m` \[Nm\].
    pub tau_m: JointVector,
    /// Accelerometer temperature \[°C\].
    pub temperature: f64,
    /// Time \[s\].
    pub time: f64,
}

/// Mechanical state (link and motor side), joint vectors of n entries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Link position `q` \[rad\].
    pub q: JointVector,
    /// Link velocity `q̇` \[rad/s\].
    pub qd: JointVector,
    /// Motor position `θ` \[rad\].
    pub theta: JointVector,
    /// Motor velocity `θ̇` \[rad/s\].
    pub theta_dot: JointVector,
}

/// `dst ← src` for two joint vectors of the same length, as slices (no allocation; a panic for
/// another length).
#[inline(always)]
fn copy(dst: &mut JointVector, src: &JointVector) {
    dst.as_mut_slice().copy_from_slice(src.as_slice());
}

/// Re-slices each slice to its first `n` entries (a panic if one is shorter), so that the
/// loops over `0..n` that follow index without bounds checks.
macro_rules! first {
    (mut $n:expr; $($v:ident),+ $(,)?) => {
        $(let $v = &mut $v[..$n];)+
    };
    ($n:expr; $($v:ident),+ $(,)?) => {
        $(let $v = &$v[..$n];)+
    };
}

/// The number of joints a step's loops run over: a constant ([`Fixed`], for the 7 joints of
/// the default robot: the loops compile to straight-line code, as they did with `N = 7`) or the
/// robot's n at run time ([`Dynamic`]). Both run the same operations on the same numbers.
trait Length: Copy {
    /// The number of joints.
    fn get(self) -> usize;
}

/// A number of joints known at compile time.
#[derive(Clone, Copy)]
struct Fixed<const N: usize>;

impl<const N: usize> Length for Fixed<N> {
    #[inline(always)]
    fn get(self) -> usize {
        N
    }
}

/// A number of joints known at run time.
#[derive(Clone, Copy)]
struct Dynamic(usize);

impl Length for Dynamic {
    #[inline(always)]
    fn get(self) -> usize {
        self.0
    }
}

impl PlantState {
    /// `[q, q̇, θ, θ̇]` as slices.
    #[inline(always)]
    fn slices(&self) -> [&[f64]; 4] {
        [
            self.q.as_slice(),
            self.qd.as_slice(),
            self.theta.as_slice(),
            self.theta_dot.as_slice(),
        ]
    }

    /// `[q, q̇, θ, θ̇]` as mutable slices.
    #[inline(always)]
    fn slices_mut(&mut self) -> [&mut [f64]; 4] {
        [
            self.q.as_mut_slice(),
            self.qd.as_mut_slice(),
            self.theta.as_mut_slice(),
            self.theta_dot.as_mut_slice(),
        ]
    }

    fn zeros(n: usize) -> Self {
        Self {
            q: JointVector::zeros(n),
            qd: JointVector::zeros(n),
            theta: JointVector::zeros(n),
            theta_dot: JointVector::zeros(n),
        }
    }

    /// `self ← other` without allocating (same n).
    fn copy_from(&mut self, other: &Self) {
        copy(&mut self.q, &other.q);
        copy(&mut self.qd, &other.qd);
        copy(&mut self.theta, &other.theta);
        copy(&mut self.theta_dot, &other.theta_dot);
    }

    fn is_finite(&self) -> bool {
        let finite = |v: &JointVector| v.as_slice().iter().all(|x| x.is_finite());
        finite(&self.q) && finite(&self.qd) && finite(&self.theta) && finite(&self.theta_dot)
    }
}

/// The parts of the total energy \[J\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Energy {
    /// `½ q̇ᵀ M(q) q̇`.
    pub link_kinetic: f64,
    /// Link potential energy in gravity.
    pub link_potential: f64,
    /// `½ θ̇ᵀ B θ̇`.
    pub motor_kinetic: f64,
    /// `½ Σ K_i (θ_i − q_i)²`.
    pub spring: f64,
}

impl Energy {
    /// Sum of the parts.
    pub fn total(&self) -> f64 {
        self.link_kinetic + self.link_potential + self.motor_kinetic + self.spring
    }
}

/// The sensor parameters the plant simulates, for scoring calibration and estimation (one
/// entry per joint or link).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorTruth {
    /// Nominal accelerometer mountings.
    pub nominal_poses: Vec<SensorPose>,
    /// True accelerometer mountings.
    pub true_poses: Vec<SensorPose>,
    /// Bias at 25 °C per sensor, sensor axes, as read back \[m/s²\] (zero if disabled).
    pub bias: Vec<Vector3<f64>>,
    /// Offset drift per sensor, sensor axes, as read back \[m/s² per °C\] (zero if disabled).
    pub offset_drift: Vec<Vector3<f64>>,
    /// Gyro zero-rate offset at 25 °C per sensor, sensor axes \[rad/s\] (zero if disabled).
    pub gyro_bias: Vec<Vector3<f64>>,
    /// Gyro offset drift per sensor, sensor axes \[rad/s per °C\] (zero if disabled).
    pub gyro_offset_drift: Vec<Vector3<f64>>,
    /// Joint stiffness `K` \[Nm/rad\].
    pub stiffness: JointVector,
    /// Joint damping `D` actually used \[Nm·s/rad\].
    pub damping: JointVector,
    /// Rotor inertia `B` \[kg m²\].
    pub rotor_inertia: JointVector,
}

/// Rates of the state and the torques behind them, at one state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Derivative {
    qdd: JointVector,
    theta_ddot: JointVector,
    tau_j: JointVector,
    tau_m: JointVector,
}

impl Derivative {
    /// `[q̈, θ̈, τ_J, τ_m]` as slices.
    #[inline(always)]
    fn slices(&self) -> [&[f64]; 4] {
        [
            self.qdd.as_slice(),
            self.theta_ddot.as_slice(),
            self.tau_j.as_slice(),
            self.tau_m.as_slice(),
        ]
    }

    /// `[q̈, θ̈, τ_J, τ_m]` as mutable slices.
    #[inline(always)]
    fn slices_mut(&mut self) -> [&mut [f64]; 4] {
        [
            self.qdd.as_mut_slice(),
            self.theta_ddot.as_mut_slice(),
            self.tau_j.as_mut_slice(),
            self.tau_m.as_mut_slice(),
        ]
    }

    fn zeros(n: usize) -> Self {
        Self {
            qdd: JointVector::zeros(n),
            theta_ddot: JointVector::zeros(n),
            tau_j: JointVector::zeros(n),
            tau_m: JointVector::zeros(n),
        }
    }

    /// `self ← other` without allocating (same n).
    fn copy_from(&mut self, other: &Self) {
        copy(&mut self.qdd, &other.qdd);
        copy(&mut self.theta_ddot, &other.theta_ddot);
        copy(&mut self.tau_j, &other.tau_j);
        copy(&mut self.tau_m, &other.tau_m);
    }
}

/// Controller set-points computed from the inputs once per `set_inputs`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Targets {
    theta_d: JointVector,
    theta_dot_d: JointVector,
    tau_ff: JointVector,
}

/// Resolved, immutable parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Params {
    h: f64,
    k: JointVector,
    d: JointVector,
    b_inv: JointVector,
    b: JointVector,
    fv: JointVector,
    fc: JointVector,
    vs: f64,
    kp: JointVector,
    kd: JointVector,
    /// `|τ_m|` bound per joint (`f64::MAX` without `controller.torque_limit`: finite, so that
    /// the state's JSON form keeps it).
    tau_m_max: JointVector,
    controller: bool,
    eq9_k_inv: JointVector,
    lsb: f64,
    encoder_sigma: f64,
    torque_sigma: f64,
    /// Per-sample σ of the accelerometer white noise at the internal rate \[g\], per axis.
    accel_sigma: [f64; 3],
    encoder_lpf: FirstOrderLowPass,
    accel_lpf: Butterworth2,
    /// Bias per sensor and axis \[g\].
    bias_g: Vec<[f64; 3]>,
    /// Offset drift per sensor and axis \[g/°C\].
    drift_g: Vec<[f64; 3]>,
    /// True sensor points `^iX_S` (paper eq. 7), precomputed from the poses.
    sensor_x: Vec<Vector3<f64>>,
    /// True sensor axes `^iR_S`, precomputed from the poses.
    sensor_r: Vec<Rotation3<f64>>,
    /// `1 / v_s` of the friction model \[s/rad\].
    inv_vs: f64,
    /// Friction enabled.
    friction: bool,
    /// Accelerometer gain at 25 °C, `S / g₀` \[V per m/s²\].
    acc_gain: f64,
    /// Sensitivity temperature coefficient `TC_S` actually used (0 without temperature
    /// effects) \[1/°C\].
    acc_tempco: f64,
    /// Voltage offset per sensor and axis at 25 °C, `V_0 + S b` \[V\].
    acc_offset: Vec<[f64; 3]>,
    /// Voltage offset drift per sensor and axis, `S δ` (0 without temperature effects)
    /// \[V/°C\].
    acc_offset_drift: Vec<[f64; 3]>,
    /// Voltage noise per unit Gaussian sample per axis, `S σ` \[V\].
    acc_noise: [f64; 3],
    /// Whether any accelerometer axis draws noise.
    acc_noise_any: bool,
    /// `(sin ω h, cos ω h)` of the temperature cycle over one internal step.
    temp_step: (f64, f64),
    /// Gyroscopes simulated.
    gyro: bool,
    /// Per-sample σ of the gyro white noise at the internal rate per axis \[rad/s\].
    gyro_sigma: [f64; 3],
    /// Whether any gyro axis draws noise.
    gyro_noise_any: bool,
    /// σ of the bias random walk's move per internal step \[rad/s\] (0: off).
    gyro_walk_sigma: f64,
    /// Gyro low-pass (used with `gyro.filter`).
    gyro_lpf: Butterworth2,
    /// Gyro zero-rate offset per sensor and axis \[rad/s\].
    gyro_bias: Vec<[f64; 3]>,
    /// Gyro offset drift per sensor and axis \[rad/s per °C\].
    gyro_drift: Vec<[f64; 3]>,
    /// The fixed part `F_i` of each joint's rotation `^{i−1}R_i = F_i Rz(θ_i)` (the gyros'
    /// angular-velocity recursion).
    joint_fixed: Vec<Rotation3<f64>>,
    /// One fault per link (`FaultKind::None` without one).
    faults: Vec<Fault>,
    /// Whether any link has a fault.
    faults_any: bool,
}

/// A link's fault as the sensors apply it (`MODEL.md` §4.7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Fault {
    /// On the gyro (else the accelerometer).
    gyro: bool,
    kind: FaultKind,
    /// Onset \[s\].
    time: f64,
    /// End of a noise burst, `time + duration` \[s\].
    end: f64,
    /// A bias step in the sensor's internal unit (V for the accelerometer, rad/s for the
    /// gyro), or a noise burst's factor.
    size: f64,
}

impl Fault {
    const NONE: Self = Self {
        gyro: false,
        kind: FaultKind::None,
        time: 0.0,
        end: 0.0,
        size: 0.0,
    };

    #[inline(always)]
    fn is(&self, gyro: bool, kind: FaultKind) -> bool {
        self.kind == kind && self.gyro == gyro
    }

    /// The white noise's factor at the internal step ending at `t`.
    #[inline(always)]
    fn noise_factor(&self, gyro: bool, t: f64) -> f64 {
        if self.is(gyro, FaultKind::NoiseBurst) && t >= self.time && t < self.end {
            self.size
        } else {
            1.0
        }
    }

    /// Whether the sensor's held sample stays as it is at the internal step ending at `t`.
    #[inline(always)]
    fn holds(&self, gyro: bool, t: f64) -> bool {
        self.is(gyro, FaultKind::Stuck) && t > self.time
    }

    /// The bias step added to a reading sampled at `t` (0 before the onset).
    #[inline(always)]
    fn step_at(&self, gyro: bool, t: f64) -> f64 {
        if self.is(gyro, FaultKind::BiasStep) && t >= self.time {
            self.size
        } else {
            0.0
        }
    }

    /// Whether a reading sampled at `t` is lost (NaN).
    #[inline(always)]
    fn drops(&self, gyro: bool, t: f64) -> bool {
        self.is(gyro, FaultKind::Dropout) && t >= self.time
    }
}

/// Sensor filter states and random streams.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Sensors {
    /// Encoder low-pass output (filtered θ) \[rad\].
    encoder: JointVector,
    /// Accelerometer low-pass states, per sensor and axis.
    accel_state: Vec<[[f64; 2]; 3]>,
    /// Accelerometer voltages after the low-pass \[V\].
    accel_voltage: Vec<[f64; 3]>,
    /// True specific force at the end of the last internal step or piece \[m/s²\].
    accel_true: Vec<Vector3<f64>>,
    rng_encoder: ChaCha8Rng,
    rng_torque: ChaCha8Rng,
    rng_accel: ChaCha8Rng,
    /// Gyro low-pass states, per sensor and axis.
    gyro_state: Vec<[[f64; 2]; 3]>,
    /// Gyro rates after the low-pass (the held samples) \[rad/s\].
    gyro_rate: Vec<[f64; 3]>,
    /// True angular velocity in sensor axes at the end of the last internal step or piece
    /// \[rad/s\].
    gyro_true: Vec<Vector3<f64>>,
    /// The gyros' bias random walk \[rad/s\].
    gyro_walk: Vec<[f64; 3]>,
    /// Stream 5: gyro white noise.
    rng_gyro: ChaCha8Rng,
    /// Stream 6: the gyro bias random walk.
    rng_gyro_walk: ChaCha8Rng,
}

/// What a rate evaluation reads and writes besides the state it evaluates at and its result:
/// the bound chain, the parameters, the inputs and set-points, the joint rotations carried by
/// angle addition, and scratch space.
#[derive(Clone, Debug, Serialize, Deserialize)]
struct Rates {
    dynamics: ChainDynamics,
    params: Params,
    inputs: PlantInputs,
    targets: Targets,
    /// The joint rotations of the last rate evaluation: `[sin θ_i, cos θ_i]` of
    /// `θ_i = q_i + θ_offset,i` for the angles `rotation_angles` (saved with the state, so
    /// that a restored plant continues bit for bit).
    rotations: Vec<[f64; 2]>,
    /// The angles `θ_i` of `rotations`.
    rotation_angles: Vec<f64>,
    scratch: RateScratch,
}

/// Scratch space of a rate evaluation (serialised as its size, rebuilt on deserialisation).
#[derive(Clone, Debug)]
struct RateScratch {
    /// `τ_J + τ_ext`, the ABA's torques.
    tau: Vec<f64>,
    /// The friction torques.
    friction: Vec<f64>,
    /// Angle addition: the new angles and their steps.
    theta: Vec<f64>,
    delta: Vec<f64>,
    /// n zeros (the feed-forward `τ_J,d` without feed-forward).
    zeros: Vec<f64>,
}

impl RateScratch {
    fn new(n: usize) -> Self {
        Self {
            tau: vec![0.0; n],
            friction: vec![0.0; n],
            theta: vec![0.0; n],
            delta: vec![0.0; n],
            zeros: vec![0.0; n],
        }
    }
}

/// Buffers of the integrators, the sensors and the divergence snapshot (serialised as their
/// size, rebuilt on deserialisation): what [`Plant::step`] works in without allocating.
#[derive(Clone, Debug)]
struct Work {
    /// Velocity Verlet's predicted state; RK4's stage states.
    s2: PlantState,
    s3: PlantState,
    s4: PlantState,
    /// Velocity Verlet's rates at the predicted state; RK4's stage rates.
    k2: Derivative,
    k3: Derivative,
    k4: Derivative,
    /// The accelerometers' Gaussian samples of one internal step.
    noise: Vec<[f64; 3]>,
    /// The gyros' Gaussian samples of one internal step.
    gyro_noise: Vec<[f64; 3]>,
    /// What [`Plant::step`] restores when the state diverges.
    snapshot: Snapshot,
}

impl Work {
    fn new(n: usize) -> Self {
        Self {
            s2: PlantState::zeros(n),
            s3: PlantState::zeros(n),
            s4: PlantState::zeros(n),
            k2: Derivative::zeros(n),
            k3: Derivative::zeros(n),
            k4: Derivative::zeros(n),
            noise: vec![[0.0; 3]; n],
            gyro_noise: vec![[0.0; 3]; n],
            snapshot: Snapshot::new(n),
        }
    }
}

/// Serialises scratch space as its size `n` and deserialises it as fresh space of that size.
macro_rules! serde_as_size {
    ($t:ty, $len:expr) => {
        impl Serialize for $t {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let len: fn(&$t) -> usize = $len;
                (len(self) as u64).serialize(s)
            }
        }

        impl<'de> Deserialize<'de> for $t {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                let n = u64::deserialize(d)?;
                match usize::try_from(n) {
                    Ok(n) if n <= MAX_JOINTS => Ok(Self::new(n)),
                    _ => Err(serde::de::Error::custom(format!(
                        "a plant has at most {MAX_JOINTS} joints, not {n}"
                    ))),
                }
            }
        }
    };
}

serde_as_size!(RateScratch, |s| s.tau.len());
serde_as_size!(Work, |w| w.noise.len());

/// The flexible-joint arm with its sensors (see the crate docs for the model).
///
/// `Clone + Serialize + Deserialize`: the whole simulation state, random streams included, is
/// saved by value; the kinematics workspace is scratch space and is rebuilt on deserialise
/// (the chain and its workspace are one [`ChainDynamics`], serialised as the chain), as are the
/// integrators' and sensors' buffers.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    config: PlantConfig,
    rates: Rates,
    truth: SensorTruth,
    state: PlantState,
    /// Rates at `state` with the current inputs (valid unless `dirty`).
    deriv: Derivative,
    dirty: bool,
    /// Ticks of the internal grid `t_0 + k h` passed since `start_time` (whole internal steps,
    /// and the shorter pieces that completed one).
    steps: u64,
    /// Seconds integrated past the last tick (`0 ≤ partial < h`): nonzero after a
    /// communication step that ended between ticks.
    #[serde(default)]
    partial: f64,
    sensors: Sensors,
    outputs: PlantOutputs,
    work: Work,
}

impl Plant {
    /// Validates `config` and builds the plant at rest in equilibrium at `config.initial_q`:
    /// `q = q_0`, `θ = q_0 + K⁻¹ g(q_0)`, all rates zero, sensor filters at their steady state,
    /// inputs `q_d = q_0` at rest. The outputs at `t_0` are available at once. Every buffer a
    /// step needs is allocated here, for the robot's n joints.
    ///
    /// # Errors
    /// As [`PlantConfig::validate`].
    pub fn new(config: PlantConfig) -> Result<Self, PlantError> {
        config.validate()?;
        let chain = config.robot.chain();
        let n = chain.n();
        let mut ws = Workspace::for_chain(&chain);
        let h = config.internal_step;
        let q0 = JointVector::from_column_slice(&config.initial_q);
        let k = JointVector::from_column_slice(&config.joint.stiffness);
        let b = JointVector::from_column_slice(&chain.rotor_inertia);

        let d = JointVector::from_vec(config.resolve_damping(&chain));
        let f = &config.friction;
        let (fv, fc) = if f.enabled {
            (
                JointVector::from_column_slice(&f.viscous),
                JointVector::from_column_slice(&f.coulomb),
            )
        } else {
            (JointVector::zeros(n), JointVector::zeros(n))
        };
        let e = &config.encoder;
        let lsb = std::f64::consts::TAU / f64::from(1_u32 << e.bits);
        let a = &config.accelerometer;

        // Independent ChaCha8 streams of one seed: each effect's randomness is reproducible
        // and unaffected by switching the others.
        let stream = |s: u64| {
            let mut r = ChaCha8Rng::seed_from_u64(config.seed);
            r.set_stream(s);
            r
        };
        let mut rng_params = stream(4);
        let drift_g = if a.temperature_effects {
            resolve_axis_values(&a.offset_drift, n, &mut rng_params)
        } else {
            vec![[0.0; 3]; n]
        };
        let bias_g = if a.bias_enabled {
            resolve_axis_values(&a.bias, n, &mut rng_params)
        } else {
            vec![[0.0; 3]; n]
        };
        // The gyros' seeded values on a stream of their own (7), drawn only with the gyro on.
        let g = &config.gyro;
        let mut rng_gyro_params = stream(7);
        let gyro_drift = if g.enabled && g.temperature_effects {
            resolve_axis_values(&g.offset_drift, n, &mut rng_gyro_params)
        } else {
            vec![[0.0; 3]; n]
        };
        let gyro_bias = if g.enabled && g.bias_enabled {
            resolve_axis_values(&g.bias, n, &mut rng_gyro_params)
        } else {
            vec![[0.0; 3]; n]
        };
        let gyro_sigma = if g.enabled && g.noise {
            g.noise_density.map(|d| d * (0.5 / h).sqrt())
        } else {
            [0.0; 3]
        };
        let faults: Vec<Fault> = if config.faults.is_empty() {
            vec![Fault::NONE; n]
        } else {
            config
                .faults
                .iter()
                .map(|f| {
                    let gyro = f.sensor == FaultSensor::Gyro;
                    Fault {
                        gyro,
                        kind: f.kind,
                        time: f.time,
                        end: f.time + f.duration,
                        // A bias step on the accelerometer in volts, read back as `size` m/s².
                        size: if f.kind == FaultKind::BiasStep && !gyro {
                            f.size * a.sensitivity / STANDARD_GRAVITY
                        } else {
                            f.size
                        },
                    }
                })
                .collect()
        };
        let to_ms2 = |v: &[[f64; 3]]| -> Vec<Vector3<f64>> {
            v.iter()
                .map(|r| Vector3::from(*r) * STANDARD_GRAVITY)
                .collect()
        };
        // White noise of one-sided density N [g/√Hz] sampled at f_s: σ = N √(f_s / 2).
        let accel_sigma = if a.noise {
            a.noise_density.map(|n| n * (0.5 / h).sqrt())
        } else {
            [0.0; 3]
        };

        let params = Params {
            h,
            k: k.clone(),
            d: d.clone(),
            b_inv: b.map(|x| 1.0 / x),
            b: b.clone(),
            fv,
            fc,
            vs: f.coulomb_velocity,
            kp: JointVector::from_column_slice(&config.controller.kp),
            kd: JointVector::from_column_slice(&config.controller.kd),
            tau_m_max: match &config.controller.torque_limit {
                Some(l) => JointVector::from_column_slice(l),
                None => JointVector::from_element(n, f64::MAX),
            },
            controller: config.controller.enabled,
            eq9_k_inv: match &config.torque_sensor.eq9_stiffness {
                Some(k9) => JointVector::from_column_slice(k9),
                None => k.clone(),
            }
            .map(|x| 1.0 / x),
            lsb,
            encoder_sigma: if e.noise { e.noise_lsb * lsb } else { 0.0 },
            torque_sigma: if config.torque_sensor.noise {
                config.torque_sensor.sigma
            } else {
                0.0
            },
            accel_sigma,
            encoder_lpf: FirstOrderLowPass::new(e.cutoff_hz, h),
            accel_lpf: Butterworth2::new(a.cutoff_hz, h),
            bias_g: bias_g.clone(),
            drift_g: drift_g.clone(),
            sensor_x: a.true_poses.iter().map(SensorPose::position).collect(),
            sensor_r: a.true_poses.iter().map(SensorPose::rotation).collect(),
            inv_vs: 1.0 / f.coulomb_velocity,
            friction: f.enabled,
            acc_gain: a.sensitivity / STANDARD_GRAVITY,
            acc_tempco: if a.temperature_effects {
                a.sensitivity_tempco
            } else {
                0.0
            },
            acc_offset: bias_g
                .iter()
                .map(|r| r.map(|b| a.zero_g_voltage + a.sensitivity * b))
                .collect(),
            acc_offset_drift: drift_g
                .iter()
                .map(|r| r.map(|d| a.sensitivity * d))
                .collect(),
            acc_noise: accel_sigma.map(|s| a.sensitivity * s),
            acc_noise_any: accel_sigma.iter().any(|&s| s > 0.0),
            temp_step: (config.temperature.angular_frequency * h).sin_cos(),
            gyro: g.enabled,
            gyro_sigma,
            gyro_noise_any: gyro_sigma.iter().any(|&s| s > 0.0),
            gyro_walk_sigma: if g.enabled && g.random_walk {
                g.bias_random_walk * h.sqrt()
            } else {
                0.0
            },
            gyro_lpf: Butterworth2::new(g.cutoff_hz, h),
            gyro_bias: gyro_bias.clone(),
            gyro_drift: gyro_drift.clone(),
            joint_fixed: chain.joints.iter().map(|j| j.fixed_rotation()).collect(),
            faults_any: faults.iter().any(|f| f.kind != FaultKind::None),
            faults,
        };
        let truth = SensorTruth {
            nominal_poses: a.nominal_poses.clone(),
            true_poses: a.true_poses.clone(),
            bias: to_ms2(&bias_g),
            offset_drift: to_ms2(&drift_g),
            gyro_bias: gyro_bias.iter().map(|r| Vector3::from(*r)).collect(),
            gyro_offset_drift: gyro_drift.iter().map(|r| Vector3::from(*r)).collect(),
            stiffness: k.clone(),
            damping: d,
            rotor_inertia: b,
        };

        // Equilibrium: g(q0) = τ_J = K (θ − q0).
        let g0 = JointVector::from_column_slice(kinematics::gravity_torque(&chain, &mut ws, &q0));
        let theta0 = JointVector::from_fn(n, |i, _| q0[i] + g0[i] / k[i]);
        let state = PlantState {
            q: q0.clone(),
            qd: JointVector::zeros(n),
            theta: theta0.clone(),
            theta_dot: JointVector::zeros(n),
        };
        let sensors = Sensors {
            encoder: theta0.clone(),
            accel_state: vec![[[0.0; 2]; 3]; n],
            accel_voltage: vec![[0.0; 3]; n],
            accel_true: vec![Vector3::zeros(); n],
            rng_encoder: stream(1),
            rng_torque: stream(2),
            rng_accel: stream(3),
            gyro_state: vec![[[0.0; 2]; 3]; n],
            gyro_rate: vec![[0.0; 3]; n],
            gyro_true: vec![Vector3::zeros(); n],
            gyro_walk: vec![[0.0; 3]; n],
            rng_gyro: stream(5),
            rng_gyro_walk: stream(6),
        };
        let rates = Rates {
            dynamics: ChainDynamics::new(chain),
            params,
            inputs: PlantInputs::at_rest(&q0),
            targets: Targets {
                theta_d: theta0.clone(),
                theta_dot_d: JointVector::zeros(n),
                tau_ff: JointVector::zeros(n),
            },
            rotations: vec![[0.0, 1.0]; n],
            rotation_angles: vec![0.0; n],
            scratch: RateScratch::new(n),
        };
        let mut plant = Self {
            outputs: PlantOutputs {
                q_meas: q0.clone(),
                theta_meas: theta0.clone(),
                tau_j_meas: g0.clone(),
                acc: vec![Vector3::zeros(); n],
                acc_true: vec![Vector3::zeros(); n],
                gyro: vec![Vector3::zeros(); n],
                gyro_true: vec![Vector3::zeros(); n],
                q: q0,
                qd: JointVector::zeros(n),
                qdd: JointVector::zeros(n),
                theta: theta0,
                theta_dot: JointVector::zeros(n),
                tau_j: g0,
                tau_m: JointVector::zeros(n),
                temperature: 0.0,
                time: config.start_time,
            },
            rates,
            truth,
            state,
            deriv: Derivative::zeros(n),
            dirty: true,
            steps: 0,
            partial: 0.0,
            sensors,
            config,
            work: Work::new(n),
        };
        plant.update_targets();
        plant.refresh_derivative();
        // Accelerometer filters start at rest at the noise-free voltage of t0 (nothing jumps).
        let t0 = plant.time();
        let temp = plant.temperature_at(t0);
        for i in 0..n {
            let f = plant.specific_force(i);
            plant.sensors.accel_true[i] = f;
            for ax in 0..3 {
                let v = plant.voltage(i, ax, f[ax], temp - REFERENCE_TEMPERATURE);
                plant.sensors.accel_state[i][ax] = plant.rates.params.accel_lpf.steady_state(v);
                plant.sensors.accel_voltage[i][ax] = v;
            }
        }
        // The gyro filters likewise, at the noise-free rate of t0 (the bias walk starts at 0).
        if plant.rates.params.gyro {
            plant.true_angular_rates(Dynamic(n));
            let p = &plant.rates.params;
            let s = &mut plant.sensors;
            for i in 0..n {
                for ax in 0..3 {
                    let y = s.gyro_true[i][ax]
                        + p.gyro_bias[i][ax]
                        + p.gyro_drift[i][ax] * (temp - REFERENCE_TEMPERATURE);
                    s.gyro_state[i][ax] = p.gyro_lpf.steady_state(y);
                    s.gyro_rate[i][ax] = y;
                }
            }
        }
        plant.sample_outputs();
        Ok(plant)
    }

    /// The validated configuration.
    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The chain model.
    pub fn chain(&self) -> &Chain {
        self.rates.dynamics.chain()
    }

    /// The number of joints n.
    pub fn n(&self) -> usize {
        self.state.q.len()
    }

    /// Sensor mountings, biases, drifts and joint parameters actually simulated.
    pub fn truth(&self) -> &SensorTruth {
        &self.truth
    }

    /// The mechanical state.
    pub fn state(&self) -> &PlantState {
        &self.state
    }

    /// Current inputs.
    pub fn inputs(&self) -> &PlantInputs {
        &self.rates.inputs
    }

    /// Current time `t_0 + k · h_internal + r` \[s\]: `k` ticks of the internal grid passed,
    /// `r` seconds past the last one (0 unless the last communication step ended between
    /// ticks; see [`Plant::step`]).
    pub fn time(&self) -> f64 {
        self.config.start_time + self.steps as f64 * self.rates.params.h + self.partial
    }

    /// Outputs sampled at the end of the last communication step (or at `t_0`).
    pub fn outputs(&self) -> &PlantOutputs {
        &self.outputs
    }

    /// Sets the inputs held over the following steps (copied: allocates nothing).
    ///
    /// # Errors
    /// [`PlantError::InputLength`] naming the first input without n entries, then
    /// [`PlantError::NonFiniteInput`] naming the first NaN / infinite entry; the previous
    /// inputs and the state are kept.
    pub fn set_inputs(&mut self, inputs: &PlantInputs) -> Result<(), PlantError> {
        let n = self.n();
        let named = [
            ("q_d", &inputs.q_d),
            ("qd_d", &inputs.qd_d),
            ("qdd_d", &inputs.qdd_d),
            ("tau_ext", &inputs.tau_ext),
        ];
        for (name, v) in named {
            if v.len() != n {
                return Err(PlantError::InputLength {
                    input: name,
                    len: v.len(),
                    n,
                });
            }
        }
        for (name, v) in named {
            if let Some(j) = v.as_slice().iter().position(|x| !x.is_finite()) {
                return Err(PlantError::NonFiniteInput {
                    input: name,
                    joint: j,
                    value: v[j],
                });
            }
        }
        let u = &mut self.rates.inputs;
        copy(&mut u.q_d, &inputs.q_d);
        copy(&mut u.qd_d, &inputs.qd_d);
        copy(&mut u.qdd_d, &inputs.qdd_d);
        copy(&mut u.tau_ext, &inputs.tau_ext);
        self.update_targets();
        self.dirty = true;
        Ok(())
    }

    /// Advances by the communication step `h` (any finite `h > 0`), then samples the sensors.
    /// Allocates nothing.
    ///
    /// The state is integrated on the fixed grid of internal steps `t_0 + k h_i`: whole
    /// internal steps from tick to tick, and where the step begins or ends between ticks,
    /// shorter pieces (the same integrator with the shorter step) up to the next tick and from
    /// the last tick to the end. A step of `m h_i` from a tick is exactly `m` internal steps (as
    /// the plant always did); an end within [`GRID_SNAP`] `h_i` of a tick is that tick.
    ///
    /// The sensors sample on the ticks only (their filters, and the accelerometer noise, run at
    /// the internal rate, unchanged): at an end between ticks the encoder and accelerometer
    /// readings are the samples of the last tick (sample and hold, at most one internal step
    /// old), with the encoder's read noise, quantisation and saturation applied as at any
    /// sample; the torque sensor, the truth outputs (`q`, `q̇`, `q̈`, `τ_J`, `acc_true` …) and
    /// the temperature are those at the end of the step itself.
    ///
    /// # Errors
    /// [`PlantError::InvalidStep`] if `h` is not finite and > 0, or spans more than
    /// [`MAX_STEPS_PER_CALL`] internal steps (the state is untouched);
    /// [`PlantError::Diverged`] if the state became non-finite (the state at the start of the
    /// step is restored).
    pub fn step(&mut self, h: f64) -> Result<(), PlantError> {
        let plan = self.plan_step(h)?;
        self.save_snapshot();
        match self.n() {
            7 => self.advance(Fixed::<7>, plan),
            joints => self.advance(Dynamic(joints), plan),
        }
        if !self.state.is_finite() {
            let time = self.time();
            self.restore_snapshot();
            return Err(PlantError::Diverged {
                time,
                restored: self.time(),
            });
        }
        self.sample_outputs();
        Ok(())
    }

    /// The pieces of [`Plant::step`], for `len` (the robot's n) joints: completes the internal
    /// step begun by the last communication step (if it ended between ticks and this one
    /// reaches the next tick), takes the whole internal steps, then the piece past the last
    /// tick.
    #[inline(always)]
    fn advance(&mut self, len: impl Length, plan: StepPlan) {
        if self.dirty {
            // New inputs, same state: the ABA at the positions of the last step's final one.
            self.refresh_derivative_with(len, Aba::SameQ);
        }
        let mut ticks = plan.ticks;
        if ticks > 0 && self.partial > 0.0 {
            let last = ticks == 1 && plan.rem == 0.0;
            let aba = if last { Aba::Keep } else { Aba::Plain };
            self.piece(len, self.rates.params.h - self.partial, aba);
            self.steps += 1;
            self.partial = 0.0;
            let temp = self.temperature_at(self.time());
            self.update_sensor_filters(len, temp);
            ticks -= 1;
        }
        if ticks > 0 {
            self.whole_steps(len, ticks, plan.rem == 0.0);
        }
        if plan.rem > self.partial {
            self.piece(len, plan.rem - self.partial, Aba::Keep);
            self.partial = plan.rem;
            // The truth at the end of the step (the sensors hold their last tick's samples).
            self.true_specific_forces(len);
            if self.rates.params.gyro {
                self.true_angular_rates(len);
            }
        }
    }

    /// `n` whole internal steps from a tick, each followed by the sensors' sample; the last
    /// rate evaluation keeps the ABA's position-only intermediates if `keep_last`.
    #[inline(always)]
    fn whole_steps(&mut self, len: impl Length, n: u64, keep_last: bool) {
        let h = self.rates.params.h;
        let mut clock = TemperatureClock::new(self);
        for k in 0..n {
            // The last rate evaluation of the step keeps the ABA's position-only intermediates
            // for the refresh after the next `set_inputs`.
            let aba = if keep_last && k + 1 == n {
                Aba::Keep
            } else {
                Aba::Plain
            };
            self.integrate(len, h, aba);
            self.steps += 1;
            let temp = clock.advance(self);
            self.update_sensor_filters(len, temp);
        }
    }

    /// One integrator step of `dt` (an internal step or a shorter piece) and the rates at the
    /// new state; the sensors are not sampled.
    #[inline(always)]
    fn integrate(&mut self, len: impl Length, dt: f64, aba: Aba) {
        match self.config.integrator {
            Integrator::SymplecticEuler => {
                self.step_symplectic(len, dt);
                self.refresh_derivative_with(len, aba);
            }
            Integrator::VelocityVerlet => self.step_verlet(len, dt, aba),
            Integrator::Rk4 => {
                self.step_rk4(len, dt);
                self.refresh_derivative_with(len, aba);
            }
        }
    }

    /// A piece `0 < dt < h` of an internal step (out of line: at most two per communication
    /// step, none at whole multiples of the internal step).
    #[inline(never)]
    fn piece(&mut self, len: impl Length, dt: f64, aba: Aba) {
        self.integrate(len, dt, aba);
    }

    /// Where the communication step `h` ends: the ticks of the internal grid it passes and
    /// the seconds past the last of them.
    ///
    /// # Errors
    /// [`PlantError::InvalidStep`] as documented on [`Plant::step`].
    fn plan_step(&self, h: f64) -> Result<StepPlan, PlantError> {
        let hi = self.rates.params.h;
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason: "must be finite and > 0",
            });
        }
        // The end, in seconds and in internal steps past the last tick.
        let end = self.partial + h;
        let x = end / hi;
        if x > MAX_STEPS_PER_CALL {
            return Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason: "is longer than 1e8 internal steps: split it into shorter steps",
            });
        }
        let tol = (GRID_SNAP * hi).max(4.0 * f64::EPSILON * (self.time() + h).abs());
        let m = x.round();
        if (m * hi - end).abs() <= tol {
            return Ok(StepPlan {
                ticks: m as u64,
                rem: 0.0,
            });
        }
        let whole = x.floor();
        Ok(StepPlan {
            ticks: whole as u64,
            rem: (end - whole * hi).clamp(0.0, hi),
        })
    }

    /// Saves what [`Plant::step`] restores on divergence into the snapshot buffer: the state,
    /// the filters and the positions of the random streams (a word offset restores a ChaCha
    /// stream exactly; cloning the streams would copy their 256-byte buffers).
    fn save_snapshot(&mut self) {
        let (w, s, r) = (&mut self.work.snapshot, &self.sensors, &self.rates);
        w.state.copy_from(&self.state);
        w.deriv.copy_from(&self.deriv);
        w.steps = self.steps;
        w.partial = self.partial;
        copy(&mut w.encoder, &s.encoder);
        w.accel_state.copy_from_slice(&s.accel_state);
        w.accel_voltage.copy_from_slice(&s.accel_voltage);
        w.accel_true.copy_from_slice(&s.accel_true);
        w.rotations.copy_from_slice(&r.rotations);
        w.rotation_angles.copy_from_slice(&r.rotation_angles);
        w.gyro_state.copy_from_slice(&s.gyro_state);
        w.gyro_rate.copy_from_slice(&s.gyro_rate);
        w.gyro_true.copy_from_slice(&s.gyro_true);
        w.gyro_walk.copy_from_slice(&s.gyro_walk);
        w.words = [
            s.rng_encoder.get_word_pos(),
            s.rng_torque.get_word_pos(),
            s.rng_accel.get_word_pos(),
            s.rng_gyro.get_word_pos(),
            s.rng_gyro_walk.get_word_pos(),
        ];
    }

    fn restore_snapshot(&mut self) {
        let (w, s, r) = (&self.work.snapshot, &mut self.sensors, &mut self.rates);
        self.state.copy_from(&w.state);
        self.deriv.copy_from(&w.deriv);
        self.steps = w.steps;
        self.partial = w.partial;
        copy(&mut s.encoder, &w.encoder);
        s.accel_state.copy_from_slice(&w.accel_state);
        s.accel_voltage.copy_from_slice(&w.accel_voltage);
        s.accel_true.copy_from_slice(&w.accel_true);
        r.rotations.copy_from_slice(&w.rotations);
        r.rotation_angles.copy_from_slice(&w.rotation_angles);
        s.gyro_state.copy_from_slice(&w.gyro_state);
        s.gyro_rate.copy_from_slice(&w.gyro_rate);
        s.gyro_true.copy_from_slice(&w.gyro_true);
        s.gyro_walk.copy_from_slice(&w.gyro_walk);
        s.rng_encoder.set_word_pos(w.words[0]);
        s.rng_torque.set_word_pos(w.words[1]);
        s.rng_accel.set_word_pos(w.words[2]);
        s.rng_gyro.set_word_pos(w.words[3]);
        s.rng_gyro_walk.set_word_pos(w.words[4]);
    }

    /// Total energy and its parts at the current state (for tests and diagnostics; allocates).
    pub fn energy(&self) -> Energy {
        let mut ws = Workspace::for_chain(self.chain());
        let s = &self.state;
        let p = &self.rates.params;
        let stretch = &s.theta - &s.q;
        Energy {
            link_kinetic: kinetic_energy(self.chain(), &mut ws, &s.q, &s.qd),
            link_potential: potential_energy(self.chain(), &mut ws, &s.q),
            motor_kinetic: 0.5 * s.theta_dot.dot(&p.b.component_mul(&s.theta_dot)),
            spring: 0.5 * stretch.dot(&p.k.component_mul(&stretch)),
        }
    }

    /// Sensor temperature at time `t` \[°C\].
    pub fn temperature_at(&self, t: f64) -> f64 {
        let c = &self.config.temperature;
        if c.varying {
            c.mean + c.amplitude * (c.angular_frequency * t).sin()
        } else {
            c.mean
        }
    }

    // ---------------------------------------------------------------- dynamics

    /// Recomputes the controller set-points from the inputs.
    fn update_targets(&mut self) {
        let c = &self.config.controller;
        self.rates
            .update_targets(c.feedforward, c.friction_feedforward);
    }

    fn refresh_derivative(&mut self) {
        self.refresh_derivative_with(Dynamic(self.n()), Aba::Plain);
    }

    #[inline(always)]
    fn refresh_derivative_with(&mut self, len: impl Length, aba: Aba) {
        self.rates
            .derivative(len, &self.state, self.steps, aba, &mut self.deriv);
        self.dirty = false;
    }

    /// Symplectic Euler over `h` with the rates at the current state (`self.deriv`).
    #[inline(always)]
    fn step_symplectic(&mut self, len: impl Length, h: f64) {
        let [q, qd, th, thd] = self.state.slices_mut();
        let [qdd, thdd, ..] = self.deriv.slices();
        let n = len.get();
        first!(mut n; q);
        first!(mut n; qd, th, thd);
        first!(n; qdd, thdd);
        for i in 0..n {
            qd[i] += qdd[i] * h;
            thd[i] += thdd[i] * h;
            q[i] += qd[i] * h;
            th[i] += thd[i] * h;
        }
    }

    /// Velocity Verlet over `h` with a velocity predictor; leaves `self.deriv` at the new
    /// positions and the predicted velocities (its error against the final velocities is O(h²)).
    #[inline(always)]
    fn step_verlet(&mut self, len: impl Length, h: f64, aba: Aba) {
        let hh = 0.5 * h * h;
        {
            let [q, qd, th, thd] = self.state.slices();
            let [qdd, thdd, ..] = self.deriv.slices();
            let [pq, pqd, pth, pthd] = self.work.s2.slices_mut();
            let n = len.get();
            first!(n; q, qd, th, thd, qdd, thdd);
            first!(mut n; pq, pqd, pth, pthd);
            for i in 0..n {
                pq[i] = q[i] + qd[i] * h + qdd[i] * hh;
                pqd[i] = qd[i] + qdd[i] * h;
                pth[i] = th[i] + thd[i] * h + thdd[i] * hh;
                pthd[i] = thd[i] + thdd[i] * h;
            }
        }
        self.rates
            .derivative(len, &self.work.s2, self.steps, aba, &mut self.work.k2);
        {
            let [q, qd, th, thd] = self.state.slices_mut();
            let [qdd0, thdd0, ..] = self.deriv.slices();
            let [qdd1, thdd1, ..] = self.work.k2.slices();
            let [pq, _, pth, _] = self.work.s2.slices();
            let half = 0.5 * h;
            let n = len.get();
            first!(mut n; q, qd, th, thd);
            first!(n; qdd0, thdd0, qdd1, thdd1, pq, pth);
            for i in 0..n {
                qd[i] += (qdd0[i] + qdd1[i]) * half;
                thd[i] += (thdd0[i] + thdd1[i]) * half;
            }
            q.copy_from_slice(pq);
            th.copy_from_slice(pth);
        }
        std::mem::swap(&mut self.deriv, &mut self.work.k2);
        self.dirty = false;
    }

    /// Classical RK4 over `h`; stage 1 is `self.deriv`.
    fn step_rk4(&mut self, len: impl Length, h: f64) {
        // Stage state `s0 + c (v_q̇, k_q̈)` from the velocities of `v` and the rates `k`.
        let stage =
            |s0: &PlantState, k: &Derivative, v: &PlantState, c: f64, out: &mut PlantState| {
                let [q, qd, th, thd] = s0.slices();
                let [qdd, thdd, ..] = k.slices();
                let [_, vqd, _, vthd] = v.slices();
                let [oq, oqd, oth, othd] = out.slices_mut();
                let n = len.get();
                first!(n; q, qd, th, thd, qdd, thdd, vqd, vthd);
                first!(mut n; oq, oqd, oth, othd);
                for i in 0..n {
                    oq[i] = q[i] + vqd[i] * c;
                    oqd[i] = qd[i] + qdd[i] * c;
                    oth[i] = th[i] + vthd[i] * c;
                    othd[i] = thd[i] + thdd[i] * c;
                }
            };
        let w = &mut self.work;
        stage(&self.state, &self.deriv, &self.state, 0.5 * h, &mut w.s2);
        self.rates
            .derivative(len, &w.s2, self.steps, Aba::Plain, &mut w.k2);
        stage(&self.state, &w.k2, &w.s2, 0.5 * h, &mut w.s3);
        self.rates
            .derivative(len, &w.s3, self.steps, Aba::Plain, &mut w.k3);
        stage(&self.state, &w.k3, &w.s3, h, &mut w.s4);
        self.rates
            .derivative(len, &w.s4, self.steps, Aba::Plain, &mut w.k4);
        let wt = h / 6.0;
        let [q, qd, th, thd] = self.state.slices_mut();
        let [k1q, k1th, ..] = self.deriv.slices();
        let ([_, s2qd, _, s2thd], [_, s3qd, _, s3thd], [_, s4qd, _, s4thd]) =
            (w.s2.slices(), w.s3.slices(), w.s4.slices());
        let ([k2q, k2th, ..], [k3q, k3th, ..], [k4q, k4th, ..]) =
            (w.k2.slices(), w.k3.slices(), w.k4.slices());
        let n = len.get();
        first!(mut n; q, qd, th, thd);
        first!(n; k1q, k1th, s2qd, s2thd, s3qd, s3thd, s4qd, s4thd, k2q, k2th, k3q, k3th, k4q, k4th);
        for i in 0..n {
            let (q0, qd0, th0, thd0) = (q[i], qd[i], th[i], thd[i]);
            q[i] = q0 + (qd0 + 2.0 * s2qd[i] + 2.0 * s3qd[i] + s4qd[i]) * wt;
            qd[i] = qd0 + (k1q[i] + 2.0 * k2q[i] + 2.0 * k3q[i] + k4q[i]) * wt;
            th[i] = th0 + (thd0 + 2.0 * s2thd[i] + 2.0 * s3thd[i] + s4thd[i]) * wt;
            thd[i] = thd0 + (k1th[i] + 2.0 * k2th[i] + 2.0 * k3th[i] + k4th[i]) * wt;
        }
    }

    // ---------------------------------------------------------------- sensors

    /// Specific force at true sensor `i` from the workspace: what [`kinematics::specific_force`]
    /// computes (paper eq. 3: `^i a_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g`, then
    /// `^S R_i`), with the pose's sines and cosines precomputed (saves ~15 % of a step) and
    /// `^iR_0 g` the one the ABA's forward recursion carried (no base pose needed).
    #[inline(always)]
    fn specific_force(&self, i: usize) -> Vector3<f64> {
        let p = &self.rates.params;
        sensor_specific_force(
            self.rates.dynamics.workspace().link(i),
            &p.sensor_x[i],
            &p.sensor_r[i],
        )
    }

    /// Noise-free accelerometer voltage of sensor `i`, axis `ax` for specific force `f`
    /// \[m/s²\] at `ΔT = T − 25 °C`, as [`Self::update_sensor_filters`] computes it.
    fn voltage(&self, i: usize, ax: usize, f: f64, dt: f64) -> f64 {
        let p = &self.rates.params;
        let gain = p.acc_gain * (1.0 + p.acc_tempco * dt);
        gain * f + (p.acc_offset[i][ax] + p.acc_offset_drift[i][ax] * dt)
    }

    /// One internal step of every sensor filter at temperature `temp`, from the workspace of
    /// the new state. The accelerometer voltage is
    /// `V = V_0 + S (1 + TC_S ΔT) a + S (b + δ ΔT) + S n` (`ΔT = T − 25 °C`; a, b, δ, n in g),
    /// here `(S/g₀)(1 + TC_S ΔT) a + (V_0 + S b) + (S δ) ΔT + (S σ) z` with the constants
    /// precomputed; the 3n Gaussian samples `z` are drawn first, in the order of the reference
    /// implementation (sensor by sensor, axes x, y, z; an axis without noise draws nothing).
    #[inline(always)]
    fn update_sensor_filters(&mut self, len: impl Length, temp: f64) {
        self.true_specific_forces(len);
        // The time of this internal step, for the faults' windows.
        let t = if self.rates.params.faults_any {
            self.time()
        } else {
            0.0
        };
        let filter_enc = self.config.encoder.filter;
        let filter_acc = self.config.accelerometer.filter;
        let p = &self.rates.params;
        let s = &mut self.sensors;
        let n = len.get();
        if filter_enc {
            let (encoder, theta) = (s.encoder.as_mut_slice(), self.state.theta.as_slice());
            first!(mut n; encoder);
            first!(n; theta);
            for j in 0..n {
                p.encoder_lpf.step(&mut encoder[j], theta[j]);
            }
        } else {
            copy(&mut s.encoder, &self.state.theta);
        }
        // Axes without noise keep their 0 (the buffer starts at 0 and they are never drawn).
        let z = &mut self.work.noise;
        if p.acc_noise_any {
            for zi in z.iter_mut() {
                for ax in 0..3 {
                    if p.accel_sigma[ax] > 0.0 {
                        zi[ax] = s.rng_accel.sample::<f64, _>(StandardNormal);
                    }
                }
            }
        }
        let dt = temp - REFERENCE_TEMPERATURE;
        let gain = p.acc_gain * (1.0 + p.acc_tempco * dt);
        let (accel_true, voltage, state) = (
            s.accel_true.as_slice(),
            s.accel_voltage.as_mut_slice(),
            s.accel_state.as_mut_slice(),
        );
        let (offset, drift, z) = (
            p.acc_offset.as_slice(),
            p.acc_offset_drift.as_slice(),
            z.as_slice(),
        );
        first!(n; accel_true, offset, drift, z);
        first!(mut n; voltage, state);
        for i in 0..n {
            let f = accel_true[i];
            // A noise burst scales the noise (a factor 1 changes no bit); a stuck sensor keeps
            // its held sample while its filter runs on.
            let (burst, hold) = if p.faults_any {
                let fault = &p.faults[i];
                (fault.noise_factor(false, t), fault.holds(false, t))
            } else {
                (1.0, false)
            };
            for ax in 0..3 {
                let v = gain * f[ax]
                    + (offset[i][ax] + drift[i][ax] * dt)
                    + p.acc_noise[ax] * z[i][ax] * burst;
                let out = if filter_acc {
                    p.accel_lpf.step(&mut state[i][ax], v)
                } else {
                    v
                };
                if !hold {
                    voltage[i][ax] = out;
                }
            }
        }
        if p.gyro {
            self.update_gyros(len, temp, t);
        }
    }

    /// One internal step of every gyro at temperature `temp`, the step ending at `t` (used by
    /// the faults only): the true angular velocity from the new state, then per axis
    /// `y = ω_S + b + w + δ ΔT + σ n`, the low-pass, and the bias walk's move. The 3n noise
    /// samples (stream 5) are drawn first, sensor by sensor, axes x, y, z (an axis without
    /// noise draws nothing); the walk's 3n (stream 6) after each sensor's use.
    #[inline(always)]
    fn update_gyros(&mut self, len: impl Length, temp: f64, t: f64) {
        self.true_angular_rates(len);
        let filter = self.config.gyro.filter;
        let p = &self.rates.params;
        let s = &mut self.sensors;
        let z = &mut self.work.gyro_noise;
        if p.gyro_noise_any {
            for zi in z.iter_mut() {
                for ax in 0..3 {
                    if p.gyro_sigma[ax] > 0.0 {
                        zi[ax] = s.rng_gyro.sample::<f64, _>(StandardNormal);
                    }
                }
            }
        }
        let dt = temp - REFERENCE_TEMPERATURE;
        let n = len.get();
        for i in 0..n {
            let fault = &p.faults[i];
            let (burst, hold) = (fault.noise_factor(true, t), fault.holds(true, t));
            for ax in 0..3 {
                let y = s.gyro_true[i][ax]
                    + p.gyro_bias[i][ax]
                    + s.gyro_walk[i][ax]
                    + p.gyro_drift[i][ax] * dt
                    + p.gyro_sigma[ax] * z[i][ax] * burst;
                let out = if filter {
                    p.gyro_lpf.step(&mut s.gyro_state[i][ax], y)
                } else {
                    y
                };
                if !hold {
                    s.gyro_rate[i][ax] = out;
                }
            }
            if p.gyro_walk_sigma > 0.0 {
                for ax in 0..3 {
                    s.gyro_walk[i][ax] +=
                        p.gyro_walk_sigma * s.rng_gyro_walk.sample::<f64, _>(StandardNormal);
                }
            }
        }
    }

    /// The true angular velocity of every link in its sensor's axes, `^SR_i ω_i`, at the
    /// current state, into `self.sensors.gyro_true`: `ω_i = Rz(θ_i)ᵀ F_iᵀ ω_{i−1} + q̇_i z_i`
    /// (paper eq. 3b; fixed base, `ω_0 = 0`) with the joint rotations of the last rate
    /// evaluation (at the current positions) and the current, final `q̇` (the workspace's own
    /// `ω_i` is at velocity Verlet's predicted velocity).
    #[inline(always)]
    fn true_angular_rates(&mut self, len: impl Length) {
        let p = &self.rates.params;
        let ws = self.rates.dynamics.workspace();
        let (qd, fixed, sensor_r, out) = (
            self.state.qd.as_slice(),
            p.joint_fixed.as_slice(),
            p.sensor_r.as_slice(),
            self.sensors.gyro_true.as_mut_slice(),
        );
        let n = len.get();
        first!(n; qd, fixed, sensor_r);
        first!(mut n; out);
        let mut w = Vector3::zeros();
        for i in 0..n {
            let v = fixed[i].inverse_transform_vector(&w);
            let [sn, c] = ws.joint_rotation(i);
            w = Vector3::new(c * v.x + sn * v.y, c * v.y - sn * v.x, v.z + qd[i]);
            out[i] = sensor_r[i].inverse_transform_vector(&w);
        }
    }

    /// The true specific force at every sensor, from the workspace of the new state, into
    /// `self.sensors.accel_true`.
    #[inline(always)]
    fn true_specific_forces(&mut self, len: impl Length) {
        let p = &self.rates.params;
        let links = self.rates.dynamics.workspace().links();
        let (accel_true, sensor_x, sensor_r) = (
            self.sensors.accel_true.as_mut_slice(),
            p.sensor_x.as_slice(),
            p.sensor_r.as_slice(),
        );
        let n = len.get();
        first!(mut n; accel_true);
        first!(n; links, sensor_x, sensor_r);
        for i in 0..n {
            accel_true[i] = sensor_specific_force(&links[i], &sensor_x[i], &sensor_r[i]);
        }
    }

    /// Samples every sensor at the current time into `self.outputs`.
    fn sample_outputs(&mut self) {
        let time = self.time();
        let temperature = self.temperature_at(time);
        let p = &self.rates.params;
        let e = &self.config.encoder;
        let a = &self.config.accelerometer;
        let sensors = &mut self.sensors;
        let o = &mut self.outputs;
        let (theta_meas, tau_j_meas, q_meas) = (
            o.theta_meas.as_mut_slice(),
            o.tau_j_meas.as_mut_slice(),
            o.q_meas.as_mut_slice(),
        );
        let (encoder, tau_j, eq9_k_inv) = (
            sensors.encoder.as_slice(),
            self.deriv.tau_j.as_slice(),
            p.eq9_k_inv.as_slice(),
        );
        let n = encoder.len();
        first!(mut n; theta_meas, tau_j_meas, q_meas);
        first!(n; tau_j, eq9_k_inv);
        for j in 0..n {
            // Encoder: filter (already run), noise, quantise, saturate.
            let mut th = encoder[j];
            if p.encoder_sigma > 0.0 {
                th += p.encoder_sigma * sensors.rng_encoder.sample::<f64, _>(StandardNormal);
            }
            if e.quantization {
                th = (th / p.lsb).round() * p.lsb;
            }
            if e.saturation {
                th = th.clamp(e.range_min, e.range_max);
            }
            theta_meas[j] = th;
            let mut tau = tau_j[j];
            if p.torque_sigma > 0.0 {
                tau += p.torque_sigma * sensors.rng_torque.sample::<f64, _>(StandardNormal);
            }
            tau_j_meas[j] = tau;
            // Paper eq. 9: q = θ − K⁻¹ τ_J.
            q_meas[j] = th - tau * eq9_k_inv[j];
        }
        let (v_lo, v_hi) = (
            a.zero_g_voltage - a.range_g * a.sensitivity,
            a.zero_g_voltage + a.range_g * a.sensitivity,
        );
        for (i, (acc, voltage)) in o.acc.iter_mut().zip(&sensors.accel_voltage).enumerate() {
            let (step, drop) = if p.faults_any {
                let f = &p.faults[i];
                (f.step_at(false, time), f.drops(false, time))
            } else {
                (0.0, false)
            };
            for ax in 0..3 {
                let mut v = voltage[ax];
                if p.faults_any {
                    v += step;
                }
                if a.saturation {
                    v = v.clamp(v_lo, v_hi);
                }
                // Read back with the nominal sensitivity and 0 g level.
                acc[ax] = if drop {
                    f64::NAN
                } else {
                    (v - a.zero_g_voltage) / a.sensitivity * STANDARD_GRAVITY
                };
            }
        }
        o.acc_true.copy_from_slice(&sensors.accel_true);
        if p.gyro {
            let g = &self.config.gyro;
            for (i, (out, rate)) in o.gyro.iter_mut().zip(&sensors.gyro_rate).enumerate() {
                let f = &p.faults[i];
                let (step, drop) = (f.step_at(true, time), f.drops(true, time));
                for ax in 0..3 {
                    let mut y = rate[ax] + step;
                    if g.saturation {
                        y = y.clamp(-g.range, g.range);
                    }
                    out[ax] = if drop { f64::NAN } else { y };
                }
            }
            o.gyro_true.copy_from_slice(&sensors.gyro_true);
        }
        let s = &self.state;
        copy(&mut o.q, &s.q);
        copy(&mut o.qd, &s.qd);
        copy(&mut o.qdd, &self.deriv.qdd);
        copy(&mut o.theta, &s.theta);
        copy(&mut o.theta_dot, &s.theta_dot);
        copy(&mut o.tau_j, &self.deriv.tau_j);
        copy(&mut o.tau_m, &self.deriv.tau_m);
        o.temperature = temperature;
        o.time = time;
    }
}

impl Rates {
    /// Recomputes the controller set-points from the inputs.
    fn update_targets(&mut self, ff: Feedforward, friction_feedforward: bool) {
        let u = &self.inputs;
        let tau_jd: &[f64] = match ff {
            Feedforward::None => &self.scratch.zeros,
            Feedforward::Gravity => self.dynamics.gravity_torque(&u.q_d),
            Feedforward::InverseDynamics => self.dynamics.rnea(&u.q_d, &u.qd_d, &u.qdd_d),
        };
        let p = &self.params;
        if friction_feedforward {
            friction(
                Dynamic(tau_jd.len()),
                p,
                u.qd_d.as_slice(),
                &mut self.scratch.friction,
            );
        }
        let t = &mut self.targets;
        let (tau_ff, theta_d) = (t.tau_ff.as_mut_slice(), t.theta_d.as_mut_slice());
        let (b, k, fr) = (
            p.b.as_slice(),
            p.k.as_slice(),
            self.scratch.friction.as_slice(),
        );
        let (q_d, qdd_d) = (u.q_d.as_slice(), u.qdd_d.as_slice());
        let n = tau_jd.len();
        first!(mut n; tau_ff, theta_d);
        first!(n; b, k, fr, q_d, qdd_d);
        for i in 0..n {
            let mut ff_i = tau_jd[i];
            if ff == Feedforward::InverseDynamics {
                ff_i += b[i] * qdd_d[i];
            }
            if friction_feedforward {
                ff_i += fr[i];
            }
            tau_ff[i] = ff_i;
            theta_d[i] = q_d[i] + tau_jd[i] * (1.0 / k[i]);
        }
        copy(&mut t.theta_dot_d, &u.qd_d);
    }

    /// Rates at `s` (after `steps` internal steps) into `out`; leaves the workspace holding the
    /// link motion of `(q, q̇, q̈)`.
    #[inline(always)]
    fn derivative(
        &mut self,
        len: impl Length,
        s: &PlantState,
        steps: u64,
        aba: Aba,
        out: &mut Derivative,
    ) {
        {
            let p = &self.params;
            let t = &self.targets;
            let [q, qd, th, thd] = s.slices();
            let [_, _, out_tau_j, out_tau_m] = out.slices_mut();
            let (k, d, kp, kd, tau_m_max) = (
                p.k.as_slice(),
                p.d.as_slice(),
                p.kp.as_slice(),
                p.kd.as_slice(),
                p.tau_m_max.as_slice(),
            );
            let (theta_d, theta_dot_d, tau_ff) = (
                t.theta_d.as_slice(),
                t.theta_dot_d.as_slice(),
                t.tau_ff.as_slice(),
            );
            let (tau, tau_ext) = (
                self.scratch.tau.as_mut_slice(),
                self.inputs.tau_ext.as_slice(),
            );
            let n = len.get();
            first!(n; q, qd, th, thd, k, d, kp, kd, tau_m_max, theta_d, theta_dot_d, tau_ff, tau_ext);
            first!(mut n; out_tau_j, out_tau_m, tau);
            for i in 0..n {
                // τ_J = K (θ − q) + D (θ̇ − q̇)
                let tau_j = k[i] * (th[i] - q[i]) + d[i] * (thd[i] - qd[i]);
                out_tau_j[i] = tau_j;
                out_tau_m[i] = if p.controller {
                    let tau_m = kp[i] * (theta_d[i] - th[i])
                        + kd[i] * (theta_dot_d[i] - thd[i])
                        + tau_ff[i];
                    // Drive saturation; `clamp` at ±f64::MAX returns a finite τ_m unchanged
                    // (bit-identical without a limit).
                    tau_m.clamp(-tau_m_max[i], tau_m_max[i])
                } else {
                    0.0
                };
                tau[i] = tau_j + tau_ext[i];
            }
        }
        // Link side: M(q) q̈ + C q̇ + g = τ_J + τ_ext (ABA; the sensors need the links' motion,
        // not their base poses).
        let rotated = matches!(aba, Aba::Plain)
            && !steps.is_multiple_of(Plant::ROTATION_ANCHOR_EVERY)
            && self.rotations_by_angle_addition(len, s.q.as_slice());
        let (q, qd, tau) = (s.q.as_slice(), s.qd.as_slice(), self.scratch.tau.as_slice());
        let d = &mut self.dynamics;
        let qdd = match aba {
            Aba::Plain if rotated => d.aba_link_motion_rotated(q, &self.rotations, qd, tau, false),
            Aba::Plain => d.aba_link_motion(q, qd, tau, false),
            Aba::Keep => d.aba_link_motion_keep(q, qd, tau, false),
            Aba::SameQ => d.aba_link_motion_same_q(q, qd, tau, false),
        };
        out.qdd.copy_from_slice(qdd);
        if !rotated {
            self.keep_rotations(len, q);
        }
        // Motor side: B θ̈ = τ_m − τ_J − τ_f(θ̇).
        friction(
            len,
            &self.params,
            s.theta_dot.as_slice(),
            &mut self.scratch.friction,
        );
        let [_, theta_ddot, tau_j, tau_m] = out.slices_mut();
        let (friction, b_inv) = (
            self.scratch.friction.as_slice(),
            self.params.b_inv.as_slice(),
        );
        let n = len.get();
        first!(mut n; theta_ddot);
        first!(n; tau_j, tau_m, friction, b_inv);
        for i in 0..n {
            theta_ddot[i] = (tau_m[i] - tau_j[i] - friction[i]) * b_inv[i];
        }
    }

    /// Replaces the joint rotations by those at `q`, from the last ones by angle addition
    /// ([`sin_cos_by_angle_addition`] of degree [`Plant::ROTATION_SERIES_DEGREE`]); `false`
    /// (nothing changed) if a joint moved further than the series' step (0.01 rad), or the last
    /// ones are not finite: then the ABA computes them. Each addition drifts by about half an
    /// ulp; the ABA computes them exactly at the last internal step of every [`Plant::step`]
    /// (the `Keep` ABA) and every [`Plant::ROTATION_ANCHOR_EVERY`] internal steps, so they stay
    /// within 5e-15 of `sin_cos(θ)`.
    #[inline(always)]
    fn rotations_by_angle_addition(&mut self, len: impl Length, q: &[f64]) -> bool {
        const DEGREE: usize = Plant::ROTATION_SERIES_DEGREE;
        const MAX_STEP: f64 = angle_addition_max_step(DEGREE);
        let chain = self.dynamics.chain();
        let (theta, delta) = (
            self.scratch.theta.as_mut_slice(),
            self.scratch.delta.as_mut_slice(),
        );
        let (joints, angles) = (chain.joints.as_slice(), self.rotation_angles.as_slice());
        let n = len.get();
        first!(mut n; theta, delta);
        first!(n; q, joints, angles);
        let mut near = true;
        for i in 0..n {
            theta[i] = q[i] + joints[i].theta_offset();
            delta[i] = theta[i] - angles[i];
            near &= delta[i].abs() <= MAX_STEP;
        }
        if !near {
            return false;
        }
        for (r, &d) in self.rotations.iter_mut().zip(delta.iter()) {
            let (s, c) = sin_cos_by_angle_addition::<DEGREE>((r[0], r[1]), d);
            *r = [s, c];
        }
        self.rotation_angles.copy_from_slice(theta);
        true
    }

    /// Takes the rotations the ABA just computed at `q` as the last ones.
    #[inline(always)]
    fn keep_rotations(&mut self, len: impl Length, q: &[f64]) {
        let joints = self.dynamics.chain().joints.as_slice();
        let ws = self.dynamics.workspace();
        let (angles, rotations) = (
            self.rotation_angles.as_mut_slice(),
            self.rotations.as_mut_slice(),
        );
        let n = len.get();
        first!(n; q, joints);
        first!(mut n; angles, rotations);
        for i in 0..n {
            angles[i] = q[i] + joints[i].theta_offset();
            rotations[i] = ws.joint_rotation(i);
        }
    }
}

impl Plant {
    /// Internal steps between exact joint rotations at most (see
    /// [`Rates::rotations_by_angle_addition`]).
    const ROTATION_ANCHOR_EVERY: u64 = 64;

    /// Degree of the series of [`Rates::rotations_by_angle_addition`]
    /// ([`sin_cos_by_angle_addition`]: steps up to 0.01 rad).
    const ROTATION_SERIES_DEGREE: usize = 6;
}

/// Specific force at a sensor at `x` with axes `r` on a link moving as `link`: what
/// [`kinematics::specific_force`] computes (paper eq. 3: `^i a_i + ω̇_i × ^iX_S +
/// ω_i × (ω_i × ^iX_S) − ^iR_0 g`, then `^S R_i`), with `^iR_0 g` the one the ABA's forward
/// recursion carried (no base pose needed).
#[inline(always)]
fn sensor_specific_force(
    link: &kinematics::LinkMotion,
    x: &Vector3<f64>,
    r: &Rotation3<f64>,
) -> Vector3<f64> {
    let a = (link.accel - link.gravity)
        + link.omega_dot.cross(x)
        + link.omega.cross(&link.omega.cross(x));
    r.inverse_transform_vector(&a)
}

/// Per-sensor, per-axis values for n sensors: explicit, or drawn from `rng` sensor by sensor,
/// axes x, y, z.
fn resolve_axis_values(v: &AxisValues, n: usize, rng: &mut ChaCha8Rng) -> Vec<[f64; 3]> {
    match v {
        AxisValues::Explicit { values } => values.clone(),
        AxisValues::SeededSigns { magnitude } => (0..n)
            .map(|_| {
                std::array::from_fn(|_| {
                    if rng.random::<bool>() {
                        *magnitude
                    } else {
                        -*magnitude
                    }
                })
            })
            .collect(),
        AxisValues::SeededUniform { max_abs } => (0..n)
            .map(|_| std::array::from_fn(|_| max_abs * (2.0 * rng.random::<f64>() - 1.0)))
            .collect(),
    }
}

/// `τ_f(θ̇) = F_v θ̇ + F_c tanh(θ̇ / v_s)` into `out`; zero without friction (`F_v = F_c = 0`,
/// skipped). The `tanh` run side by side, eight joints at a time ([`tanh_lanes`]; idle lanes
/// beyond n).
#[inline]
fn friction(len: impl Length, p: &Params, v: &[f64], out: &mut [f64]) {
    if !p.friction {
        out.fill(0.0);
        return;
    }
    const LANES: usize = 8;
    let (fv, fc) = (p.fv.as_slice(), p.fc.as_slice());
    let n = len.get();
    let mut start = 0;
    while start < n {
        let end = (start + LANES).min(n);
        let (v, out, fv, fc) = (
            &v[start..end],
            &mut out[start..end],
            &fv[start..end],
            &fc[start..end],
        );
        let m = v.len();
        first!(mut m; out);
        first!(m; fv, fc);
        let mut x = [0.0; LANES];
        for k in 0..m {
            x[k] = v[k] * p.inv_vs;
        }
        let t = tanh_lanes(&x);
        for k in 0..m {
            out[k] = fv[k] * v[k] + fc[k] * t[k];
        }
        start = end;
    }
}

/// The temperature cycle `sin(ω t)` along the internal steps of one communication step, by
/// angle addition from an exact `sin_cos` at its start (re-anchored every 64 steps: the
/// recurrence drifts by about an ulp per step, so the temperature stays within ~1e-13 °C of
/// `Plant::temperature_at`).
struct TemperatureClock {
    /// `(sin ω t, cos ω t)` at the current internal step.
    phase: (f64, f64),
    /// Internal steps since the last anchor.
    since_anchor: u32,
}

impl TemperatureClock {
    const ANCHOR_EVERY: u32 = 64;

    fn new(plant: &Plant) -> Self {
        Self {
            phase: Self::exact(plant),
            since_anchor: 0,
        }
    }

    fn exact(plant: &Plant) -> (f64, f64) {
        (plant.config.temperature.angular_frequency * plant.time()).sin_cos()
    }

    /// The temperature after the internal step just taken (`plant.time()` already advanced).
    #[inline]
    fn advance(&mut self, plant: &Plant) -> f64 {
        let c = &plant.config.temperature;
        if !c.varying {
            return c.mean;
        }
        self.since_anchor += 1;
        if self.since_anchor == Self::ANCHOR_EVERY {
            self.phase = Self::exact(plant);
            self.since_anchor = 0;
        } else {
            // (sin(φ + ω h), cos(φ + ω h)).
            self.phase = sin_cos_of_sum(self.phase, plant.rates.params.temp_step);
        }
        c.mean + c.amplitude * self.phase.0
    }
}

/// Which of the bound chain's link-motion ABAs a rate evaluation runs (all give the same
/// result bit for bit; see [`ChainDynamics::aba_link_motion_same_q`]).
#[derive(Clone, Copy, Debug)]
enum Aba {
    /// Computes everything.
    Plain,
    /// Computes everything and keeps the position-only intermediates.
    Keep,
    /// Reuses them if the positions are those of the last `Keep`.
    SameQ,
}

/// Where a communication step ends ([`Plant::plan_step`]).
#[derive(Clone, Copy, Debug)]
struct StepPlan {
    /// Ticks of the internal grid passed.
    ticks: u64,
    /// Seconds past the last of them (`0 ≤ rem < h`; 0 on a tick).
    rem: f64,
}

/// What [`Plant::step`] restores when the state diverges (a buffer of [`Work`]).
#[derive(Clone, Debug)]
struct Snapshot {
    state: PlantState,
    deriv: Derivative,
    steps: u64,
    partial: f64,
    encoder: JointVector,
    accel_state: Vec<[[f64; 2]; 3]>,
    accel_voltage: Vec<[f64; 3]>,
    accel_true: Vec<Vector3<f64>>,
    rotations: Vec<[f64; 2]>,
    rotation_angles: Vec<f64>,
    gyro_state: Vec<[[f64; 2]; 3]>,
    gyro_rate: Vec<[f64; 3]>,
    gyro_true: Vec<Vector3<f64>>,
    gyro_walk: Vec<[f64; 3]>,
    /// Word positions of the encoder, torque, accelerometer, gyro noise and gyro walk
    /// streams.
    words: [u128; 5],
}

impl Snapshot {
    fn new(n: usize) -> Self {
        Self {
            state: PlantState::zeros(n),
            deriv: Derivative::zeros(n),
            steps: 0,
            partial: 0.0,
            encoder: JointVector::zeros(n),
            accel_state: vec![[[0.0; 2]; 3]; n],
            accel_voltage: vec![[0.0; 3]; n],
            accel_true: vec![Vector3::zeros(); n],
            rotations: vec![[0.0, 1.0]; n],
            rotation_angles: vec![0.0; n],
            gyro_state: vec![[[0.0; 2]; 3]; n],
            gyro_rate: vec![[0.0; 3]; n],
            gyro_true: vec![Vector3::zeros(); n],
            gyro_walk: vec![[0.0; 3]; n],
            words: [0; 5],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The temperature along the internal steps (angle addition, re-anchored) stays within
    /// 1e-12 °C of the direct `temperature_at`, over 1000-step communication steps late in
    /// the cycle.
    #[test]
    fn temperature_clock_follows_the_direct_formula() {
        let mut p = Plant::new(PlantConfig {
            start_time: 1234.5,
            ..PlantConfig::default()
        })
        .unwrap();
        let mut worst: f64 = 0.0;
        for _ in 0..5 {
            let mut clock = TemperatureClock::new(&p);
            for _ in 0..1000 {
                p.steps += 1;
                let t = clock.advance(&p);
                worst = worst.max((t - p.temperature_at(p.time())).abs());
            }
        }
        assert!(worst < 1e-12, "{worst:e}");
    }

    /// The joint rotations by angle addition stay within 5e-15 of `sin_cos(θ)` over the 64
    /// additions between exact ones in fast motion, and a jump beyond the series' step falls back
    /// to the ABA's own (leaving the last rotations as they were).
    #[test]
    fn rotations_by_angle_addition_follow_sin_cos() {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        let n = p.n();
        let q0 = p.state.q.clone();
        let offsets: Vec<f64> = p.chain().joints.iter().map(|j| j.theta_offset()).collect();
        let mut worst: f64 = 0.0;
        for k in 1..=Plant::ROTATION_ANCHOR_EVERY {
            // 2 rad/s on every joint, h = 0.1 ms: δ = 2e-4 rad per call.
            let q: Vec<f64> = (0..n)
                .map(|i| q0[i] + 2e-4 * k as f64 * (1.0 + 0.1 * i as f64))
                .collect();
            assert!(p.rates.rotations_by_angle_addition(Dynamic(n), &q));
            for i in 0..n {
                let (s, c) = (q[i] + offsets[i]).sin_cos();
                let rot = p.rates.rotations[i];
                worst = worst.max((rot[0] - s).abs()).max((rot[1] - c).abs());
            }
        }
        assert!(worst < 5e-15, "{worst:e}");
        let before = p.rates.rotations.clone();
        let far: Vec<f64> = p.state.q.iter().map(|q| q + 0.05).collect();
        assert!(!p.rates.rotations_by_angle_addition(Dynamic(n), &far));
        assert!(
            !p.rates
                .rotations_by_angle_addition(Dynamic(n), &vec![f64::NAN; n])
        );
        assert_eq!(p.rates.rotations, before);
    }

    /// The sensors' specific force from the ABA's link motion (no base poses) equals
    /// `kinematics::specific_force` after plain forward kinematics of the same `(q, q̇, q̈)`.
    #[test]
    fn precomputed_specific_force_equals_the_kinematics_one() {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        let mut u = PlantInputs::at_rest(&p.outputs().q);
        u.tau_ext[1] = 15.0; // get the arm moving
        p.set_inputs(&u).unwrap();
        p.step(5e-3).unwrap();
        assert!(p.outputs().qd.amax() > 1e-3);
        p.refresh_derivative(); // the workspace at the state itself
        let mut ws = Workspace::for_chain(p.chain());
        let s = &p.state;
        kinematics::forward_kinematics(p.chain(), &mut ws, &s.q, &s.qd, &p.deriv.qdd);
        for i in 0..p.n() {
            let ours = p.specific_force(i);
            let theirs = kinematics::specific_force(p.chain(), &ws, i, &p.truth.true_poses[i]);
            assert!((ours - theirs).amax() < 1e-12, "link {}", i + 1);
        }
    }

    /// The internal steps over the compile-time 7 joints and over the run-time 7 give the same
    /// plant bit for bit, with every integrator.
    #[test]
    fn fixed_and_dynamic_lengths_give_the_same_bits() {
        for integrator in [
            Integrator::VelocityVerlet,
            Integrator::SymplecticEuler,
            Integrator::Rk4,
        ] {
            let mut a = Plant::new(PlantConfig {
                integrator,
                ..PlantConfig::default()
            })
            .unwrap();
            let mut b = a.clone();
            let mut u = PlantInputs::at_rest(&a.outputs().q);
            for k in 0..30 {
                u.tau_ext[k % 7] = 10.0 * (0.3 * k as f64).sin();
                a.set_inputs(&u).unwrap();
                b.set_inputs(&u).unwrap();
                let plan = StepPlan {
                    ticks: 10,
                    rem: 0.0,
                };
                a.advance(Fixed::<7>, plan);
                b.advance(Dynamic(7), plan);
                a.sample_outputs();
                b.sample_outputs();
                assert_eq!(a.outputs(), b.outputs(), "{integrator:?} step {k}");
            }
            assert!(a.outputs().qd.amax() > 1e-3);
        }
    }

    /// The scratch space serialises as its size and comes back as fresh space of that size; a
    /// size beyond the joint limit is refused.
    #[test]
    fn scratch_space_serialises_as_its_size() {
        let work = Work::new(5);
        let json = serde_json::to_string(&work).unwrap();
        assert_eq!(json, "5");
        let back: Work = serde_json::from_str(&json).unwrap();
        assert_eq!(back.noise.len(), 5);
        assert_eq!(back.snapshot.rotations.len(), 5);
        assert!(serde_json::from_str::<Work>("13").is_err());
        assert!(serde_json::from_str::<RateScratch>("1000000000000").is_err());
    }
}
