//! The simulated plant: flexible-joint dynamics, controller, integrator and sensors.

#[cfg(feature = "reference")]
mod reference;

use kinematics::{
    Arm, ChainDynamics, SensorPose, Workspace, angle_addition_max_step, kinetic_energy,
    potential_energy, sin_cos_by_angle_addition, sin_cos_of_sum,
};
use nalgebra::{Rotation3, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use crate::PlantError;
use crate::config::{
    AxisValues, Feedforward, Integrator, N, PlantConfig, REFERENCE_TEMPERATURE, STANDARD_GRAVITY,
};
use crate::filters::{Butterworth2, FirstOrderLowPass};
use crate::tanh::tanh_lanes;

/// The most internal steps one [`Plant::step`] takes (1e8: 10⁴ s at 0.1 ms, minutes of
/// computing); a longer step is refused instead of running for hours.
pub const MAX_STEPS_PER_CALL: f64 = 1e8;

/// A joint-space vector (joint 1..7).
pub type Vector7 = SVector<f64, N>;

/// Inputs held over one communication step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantInputs {
    /// Desired link position `q_d` \[rad\].
    pub q_d: Vector7,
    /// Desired link velocity `q̇_d` \[rad/s\].
    pub qd_d: Vector7,
    /// Desired link acceleration `q̈_d` \[rad/s²\].
    pub qdd_d: Vector7,
    /// External torque on the link side `τ_ext` \[Nm\].
    pub tau_ext: Vector7,
}

impl PlantInputs {
    /// At rest at posture `q`, no external torque.
    pub fn at_rest(q: Vector7) -> Self {
        Self {
            q_d: q,
            qd_d: Vector7::zeros(),
            qdd_d: Vector7::zeros(),
            tau_ext: Vector7::zeros(),
        }
    }
}

/// What the plant shows after each communication step (sensors sampled at its end) and the
/// truth behind it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantOutputs {
    /// Measured link position `q_meas = θ_meas − τ_J,meas / K` (paper eq. 9) \[rad\].
    pub q_meas: Vector7,
    /// Measured motor position (encoder) \[rad\].
    pub theta_meas: Vector7,
    /// Measured joint torque \[Nm\].
    pub tau_j_meas: Vector7,
    /// Accelerometer readings, link 1..7, in sensor axes \[m/s²\].
    pub acc: [Vector3<f64>; N],
    /// True specific force at the true sensor poses, in sensor axes \[m/s²\].
    pub acc_true: [Vector3<f64>; N],
    /// True link position `q` \[rad\].
    pub q: Vector7,
    /// True link velocity `q̇` \[rad/s\].
    pub qd: Vector7,
    /// True link acceleration `q̈` \[rad/s²\].
    pub qdd: Vector7,
    /// True motor position `θ` \[rad\].
    pub theta: Vector7,
    /// True motor velocity `θ̇` \[rad/s\].
    pub theta_dot: Vector7,
    /// True joint torque `τ_J` \[Nm\].
    pub tau_j: Vector7,
    /// Motor torque `τ_m` \[Nm\].
    pub tau_m: Vector7,
    /// Accelerometer temperature \[°C\].
    pub temperature: f64,
    /// Time \[s\].
    pub time: f64,
}

/// Mechanical state (link and motor side).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantState {
    /// Link position `q` \[rad\].
    pub q: Vector7,
    /// Link velocity `q̇` \[rad/s\].
    pub qd: Vector7,
    /// Motor position `θ` \[rad\].
    pub theta: Vector7,
    /// Motor velocity `θ̇` \[rad/s\].
    pub theta_dot: Vector7,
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

/// The sensor parameters the plant simulates, for scoring calibration and estimation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorTruth {
    /// Nominal accelerometer mountings.
    pub nominal_poses: [SensorPose; N],
    /// True accelerometer mountings.
    pub true_poses: [SensorPose; N],
    /// Bias at 25 °C per sensor, sensor axes, as read back \[m/s²\] (zero if disabled).
    pub bias: [Vector3<f64>; N],
    /// Offset drift per sensor, sensor axes, as read back \[m/s² per °C\] (zero if disabled).
    pub offset_drift: [Vector3<f64>; N],
    /// Joint stiffness `K` \[Nm/rad\].
    pub stiffness: Vector7,
    /// Joint damping `D` actually used \[Nm·s/rad\].
    pub damping: Vector7,
    /// Rotor inertia `B` \[kg m²\].
    pub rotor_inertia: Vector7,
}

/// Rates of the state and the torques behind them, at one state.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Derivative {
    qdd: Vector7,
    theta_ddot: Vector7,
    tau_j: Vector7,
    tau_m: Vector7,
}

impl Derivative {
    fn zeros() -> Self {
        Self {
            qdd: Vector7::zeros(),
            theta_ddot: Vector7::zeros(),
            tau_j: Vector7::zeros(),
            tau_m: Vector7::zeros(),
        }
    }
}

/// Controller set-points computed from the inputs once per `set_inputs`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Targets {
    theta_d: Vector7,
    theta_dot_d: Vector7,
    tau_ff: Vector7,
}

/// Resolved, immutable parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Params {
    h: f64,
    k: Vector7,
    d: Vector7,
    b_inv: Vector7,
    b: Vector7,
    fv: Vector7,
    fc: Vector7,
    vs: f64,
    kp: Vector7,
    kd: Vector7,
    controller: bool,
    eq9_k_inv: Vector7,
    lsb: f64,
    encoder_sigma: f64,
    torque_sigma: f64,
    /// Per-sample σ of the accelerometer white noise at the internal rate \[g\], per axis.
    accel_sigma: [f64; 3],
    encoder_lpf: FirstOrderLowPass,
    accel_lpf: Butterworth2,
    /// Bias per sensor and axis \[g\].
    bias_g: [[f64; 3]; N],
    /// Offset drift per sensor and axis \[g/°C\].
    drift_g: [[f64; 3]; N],
    /// True sensor points `^iX_S` (paper eq. 7), precomputed from the poses.
    sensor_x: [Vector3<f64>; N],
    /// True sensor axes `^iR_S`, precomputed from the poses.
    sensor_r: [Rotation3<f64>; N],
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
    acc_offset: [[f64; 3]; N],
    /// Voltage offset drift per sensor and axis, `S δ` (0 without temperature effects)
    /// \[V/°C\].
    acc_offset_drift: [[f64; 3]; N],
    /// Voltage noise per unit Gaussian sample per axis, `S σ` \[V\].
    acc_noise: [f64; 3],
    /// Whether any accelerometer axis draws noise.
    acc_noise_any: bool,
    /// `(sin ω h, cos ω h)` of the temperature cycle over one internal step.
    temp_step: (f64, f64),
}

/// Sensor filter states and random streams.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct Sensors {
    /// Encoder low-pass output (filtered θ) \[rad\].
    encoder: Vector7,
    /// Accelerometer low-pass states, per sensor and axis.
    accel_state: [[[f64; 2]; 3]; N],
    /// Accelerometer voltages after the low-pass \[V\].
    accel_voltage: [[f64; 3]; N],
    /// True specific force at the last internal step \[m/s²\].
    accel_true: [Vector3<f64>; N],
    rng_encoder: ChaCha8Rng,
    rng_torque: ChaCha8Rng,
    rng_accel: ChaCha8Rng,
}

/// The flexible-joint arm with its sensors (see the crate docs for the model).
///
/// `Clone + Serialize + Deserialize`: the whole simulation state, random streams included, is
/// saved by value; the kinematics workspace is scratch space and is rebuilt on deserialise
/// (the chain and its workspace are one [`ChainDynamics`], serialised as the chain).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Plant {
    config: PlantConfig,
    dynamics: ChainDynamics<N>,
    params: Params,
    truth: SensorTruth,
    inputs: PlantInputs,
    targets: Targets,
    state: PlantState,
    /// Rates at `state` with the current inputs (valid unless `dirty`).
    deriv: Derivative,
    dirty: bool,
    /// Internal steps taken since `start_time`.
    steps: u64,
    sensors: Sensors,
    outputs: PlantOutputs,
    /// The joint rotations of the last rate evaluation: `[sin θ_i, cos θ_i]` of
    /// `θ_i = q_i + θ_offset,i` for the angles `rotation_angles` (saved with the state, so
    /// that a restored plant continues bit for bit).
    rotations: [[f64; 2]; N],
    /// The angles `θ_i` of `rotations`.
    rotation_angles: [f64; N],
}

impl Plant {
    /// Validates `config` and builds the plant at rest in equilibrium at `config.initial_q`:
    /// `q = q_0`, `θ = q_0 + K⁻¹ g(q_0)`, all rates zero, sensor filters at their steady state,
    /// inputs `q_d = q_0` at rest. The outputs at `t_0` are available at once.
    ///
    /// # Errors
    /// As [`PlantConfig::validate`].
    pub fn new(config: PlantConfig) -> Result<Self, PlantError> {
        config.validate()?;
        let chain = config.robot.chain();
        let mut ws = Workspace::<N>::new();
        let h = config.internal_step;
        let q0 = Vector7::from(config.initial_q);
        let k = Vector7::from(config.joint.stiffness);
        let b = Vector7::from(chain.rotor_inertia);

        let d = Vector7::from(config.resolve_damping(&chain));
        let f = &config.friction;
        let (fv, fc) = if f.enabled {
            (Vector7::from(f.viscous), Vector7::from(f.coulomb))
        } else {
            (Vector7::zeros(), Vector7::zeros())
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
        let mut resolve = |v: &AxisValues| -> [[f64; 3]; N] {
            match v {
                AxisValues::Explicit { values } => *values,
                AxisValues::SeededSigns { magnitude } => std::array::from_fn(|_| {
                    std::array::from_fn(|_| {
                        if rng_params.random::<bool>() {
                            *magnitude
                        } else {
                            -*magnitude
                        }
                    })
                }),
                AxisValues::SeededUniform { max_abs } => std::array::from_fn(|_| {
                    std::array::from_fn(|_| max_abs * (2.0 * rng_params.random::<f64>() - 1.0))
                }),
            }
        };
        let drift_g = if a.temperature_effects {
            resolve(&a.offset_drift)
        } else {
            [[0.0; 3]; N]
        };
        let bias_g = if a.bias_enabled {
            resolve(&a.bias)
        } else {
            [[0.0; 3]; N]
        };
        let to_ms2 = |v: &[[f64; 3]; N]| v.map(|r| Vector3::from(r) * STANDARD_GRAVITY);
        // White noise of one-sided density N [g/√Hz] sampled at f_s: σ = N √(f_s / 2).
        let accel_sigma = if a.noise {
            a.noise_density.map(|n| n * (0.5 / h).sqrt())
        } else {
            [0.0; 3]
        };

        let params = Params {
            h,
            k,
            d,
            b_inv: b.map(|x| 1.0 / x),
            b,
            fv,
            fc,
            vs: f.coulomb_velocity,
            kp: Vector7::from(config.controller.kp),
            kd: Vector7::from(config.controller.kd),
            controller: config.controller.enabled,
            eq9_k_inv: config
                .torque_sensor
                .eq9_stiffness
                .map_or(k, Vector7::from)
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
            bias_g,
            drift_g,
            sensor_x: a.true_poses.map(|p| p.position()),
            sensor_r: a.true_poses.map(|p| p.rotation()),
            inv_vs: 1.0 / f.coulomb_velocity,
            friction: f.enabled,
            acc_gain: a.sensitivity / STANDARD_GRAVITY,
            acc_tempco: if a.temperature_effects {
                a.sensitivity_tempco
            } else {
                0.0
            },
            acc_offset: bias_g.map(|r| r.map(|b| a.zero_g_voltage + a.sensitivity * b)),
            acc_offset_drift: drift_g.map(|r| r.map(|d| a.sensitivity * d)),
            acc_noise: accel_sigma.map(|s| a.sensitivity * s),
            acc_noise_any: accel_sigma.iter().any(|&s| s > 0.0),
            temp_step: (config.temperature.angular_frequency * h).sin_cos(),
        };
        let truth = SensorTruth {
            nominal_poses: a.nominal_poses,
            true_poses: a.true_poses,
            bias: to_ms2(&bias_g),
            offset_drift: to_ms2(&drift_g),
            stiffness: k,
            damping: d,
            rotor_inertia: b,
        };

        // Equilibrium: g(q0) = τ_J = K (θ − q0).
        let g0 = kinematics::gravity_torque(&chain, &mut ws, &q0);
        let state = PlantState {
            q: q0,
            qd: Vector7::zeros(),
            theta: q0 + g0.component_div(&k),
            theta_dot: Vector7::zeros(),
        };
        let sensors = Sensors {
            encoder: state.theta,
            accel_state: [[[0.0; 2]; 3]; N],
            accel_voltage: [[0.0; 3]; N],
            accel_true: [Vector3::zeros(); N],
            rng_encoder: stream(1),
            rng_torque: stream(2),
            rng_accel: stream(3),
        };
        let mut plant = Self {
            outputs: PlantOutputs {
                q_meas: q0,
                theta_meas: state.theta,
                tau_j_meas: g0,
                acc: [Vector3::zeros(); N],
                acc_true: [Vector3::zeros(); N],
                q: q0,
                qd: Vector7::zeros(),
                qdd: Vector7::zeros(),
                theta: state.theta,
                theta_dot: Vector7::zeros(),
                tau_j: g0,
                tau_m: Vector7::zeros(),
                temperature: 0.0,
                time: config.start_time,
            },
            dynamics: ChainDynamics::new(chain),
            params,
            truth,
            inputs: PlantInputs::at_rest(q0),
            targets: Targets {
                theta_d: state.theta,
                theta_dot_d: Vector7::zeros(),
                tau_ff: Vector7::zeros(),
            },
            state,
            deriv: Derivative::zeros(),
            dirty: true,
            steps: 0,
            sensors,
            config,
            rotations: [[0.0, 1.0]; N],
            rotation_angles: [0.0; N],
        };
        plant.update_targets();
        plant.refresh_derivative();
        // Accelerometer filters start at rest at the noise-free voltage of t0 (nothing jumps).
        let t0 = plant.time();
        let temp = plant.temperature_at(t0);
        for i in 0..N {
            let f = plant.specific_force(i);
            plant.sensors.accel_true[i] = f;
            for ax in 0..3 {
                let v = plant.voltage(i, ax, f[ax], temp - REFERENCE_TEMPERATURE);
                plant.sensors.accel_state[i][ax] = plant.params.accel_lpf.steady_state(v);
                plant.sensors.accel_voltage[i][ax] = v;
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
    pub fn chain(&self) -> &Arm {
        self.dynamics.chain()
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
        &self.inputs
    }

    /// Current time `t_0 + n · h_internal` \[s\].
    pub fn time(&self) -> f64 {
        self.config.start_time + self.steps as f64 * self.params.h
    }

    /// Outputs sampled at the end of the last communication step (or at `t_0`).
    pub fn outputs(&self) -> &PlantOutputs {
        &self.outputs
    }

    /// Sets the inputs held over the following steps.
    ///
    /// # Errors
    /// [`PlantError::NonFiniteInput`] naming the first NaN / infinite entry; the previous
    /// inputs and the state are kept.
    pub fn set_inputs(&mut self, inputs: &PlantInputs) -> Result<(), PlantError> {
        for (name, v) in [
            ("q_d", &inputs.q_d),
            ("qd_d", &inputs.qd_d),
            ("qdd_d", &inputs.qdd_d),
            ("tau_ext", &inputs.tau_ext),
        ] {
            if let Some(j) = v.iter().position(|x| !x.is_finite()) {
                return Err(PlantError::NonFiniteInput {
                    input: name,
                    joint: j,
                    value: v[j],
                });
            }
        }
        self.inputs = *inputs;
        self.update_targets();
        self.dirty = true;
        Ok(())
    }

    /// Advances by the communication step `h`, a whole number of internal steps, then samples
    /// the sensors. Allocates nothing.
    ///
    /// # Errors
    /// [`PlantError::InvalidStep`] if `h` is not a positive multiple of the internal step (the
    /// state is untouched); [`PlantError::Diverged`] if the state became non-finite (the state
    /// at the start of the step is restored).
    pub fn step(&mut self, h: f64) -> Result<(), PlantError> {
        let n = self.checked_substeps(h)?;
        let saved = self.snapshot();
        if self.dirty {
            // New inputs, same state: the ABA at the positions of the last step's final one.
            self.refresh_derivative_with(Aba::SameQ);
        }
        let mut clock = TemperatureClock::new(self);
        for k in 0..n {
            // The last rate evaluation keeps the ABA's position-only intermediates for the
            // refresh after the next `set_inputs`.
            let aba = if k + 1 == n { Aba::Keep } else { Aba::Plain };
            match self.config.integrator {
                Integrator::SymplecticEuler => {
                    self.step_symplectic();
                    self.refresh_derivative_with(aba);
                }
                Integrator::VelocityVerlet => self.step_verlet(aba),
                Integrator::Rk4 => {
                    self.step_rk4();
                    self.refresh_derivative_with(aba);
                }
            }
            self.steps += 1;
            let temp = clock.advance(self);
            self.update_sensor_filters(temp);
        }
        let s = &self.state;
        let finite = |v: &Vector7| v.iter().all(|x| x.is_finite());
        if !(finite(&s.q) && finite(&s.qd) && finite(&s.theta) && finite(&s.theta_dot)) {
            let time = self.time();
            self.restore(&saved);
            return Err(PlantError::Diverged {
                time,
                restored: self.time(),
            });
        }
        self.sample_outputs();
        Ok(())
    }

    /// The number of internal steps in the communication step `h`.
    ///
    /// # Errors
    /// [`PlantError::InvalidStep`] as documented on [`Plant::step`].
    fn checked_substeps(&self, h: f64) -> Result<u64, PlantError> {
        let hi = self.params.h;
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason: "must be finite and > 0",
            });
        }
        let n = (h / hi).round();
        if n > MAX_STEPS_PER_CALL {
            return Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason: "is longer than 1e8 internal steps: split it into shorter steps",
            });
        }
        if n < 1.0 || (n * hi - h).abs() > 1e-6 * hi {
            return Err(PlantError::InvalidStep {
                h,
                internal_step: hi,
                reason: "must be a whole multiple of the internal step",
            });
        }
        Ok(n as u64)
    }

    /// What [`Plant::step`] restores on divergence: the state, the filters and the positions
    /// of the random streams (a word offset restores a ChaCha stream exactly; cloning the
    /// streams would copy their 256-byte buffers).
    fn snapshot(&self) -> Snapshot {
        let s = &self.sensors;
        Snapshot {
            state: self.state,
            deriv: self.deriv,
            steps: self.steps,
            encoder: s.encoder,
            accel_state: s.accel_state,
            accel_voltage: s.accel_voltage,
            accel_true: s.accel_true,
            rotations: self.rotations,
            rotation_angles: self.rotation_angles,
            words: [
                s.rng_encoder.get_word_pos(),
                s.rng_torque.get_word_pos(),
                s.rng_accel.get_word_pos(),
            ],
        }
    }

    fn restore(&mut self, saved: &Snapshot) {
        (self.state, self.deriv, self.steps) = (saved.state, saved.deriv, saved.steps);
        let s = &mut self.sensors;
        s.encoder = saved.encoder;
        s.accel_state = saved.accel_state;
        s.accel_voltage = saved.accel_voltage;
        s.accel_true = saved.accel_true;
        self.rotations = saved.rotations;
        self.rotation_angles = saved.rotation_angles;
        s.rng_encoder.set_word_pos(saved.words[0]);
        s.rng_torque.set_word_pos(saved.words[1]);
        s.rng_accel.set_word_pos(saved.words[2]);
    }

    /// Total energy and its parts at the current state (for tests and diagnostics).
    pub fn energy(&self) -> Energy {
        let mut ws = Workspace::<N>::new();
        let s = &self.state;
        let stretch = s.theta - s.q;
        Energy {
            link_kinetic: kinetic_energy(self.chain(), &mut ws, &s.q, &s.qd),
            link_potential: potential_energy(self.chain(), &mut ws, &s.q),
            motor_kinetic: 0.5 * s.theta_dot.dot(&self.params.b.component_mul(&s.theta_dot)),
            spring: 0.5 * stretch.dot(&self.params.k.component_mul(&stretch)),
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
        let p = &self.params;
        let u = &self.inputs;
        let ff = self.config.controller.feedforward;
        let tau_jd = match ff {
            Feedforward::None => Vector7::zeros(),
            Feedforward::Gravity => self.dynamics.gravity_torque(&u.q_d),
            Feedforward::InverseDynamics => self.dynamics.rnea(&u.q_d, &u.qd_d, &u.qdd_d),
        };
        let mut tau_ff = tau_jd;
        if ff == Feedforward::InverseDynamics {
            tau_ff += p.b.component_mul(&u.qdd_d);
        }
        if self.config.controller.friction_feedforward {
            tau_ff += friction(p, &u.qd_d);
        }
        self.targets = Targets {
            theta_d: u.q_d + tau_jd.component_mul(&p.k.map(|x| 1.0 / x)),
            theta_dot_d: u.qd_d,
            tau_ff,
        };
    }

    /// Rates at `s`; leaves the workspace holding the link motion of `(q, q̇, q̈)`.
    fn derivative(&mut self, s: &PlantState, aba: Aba) -> Derivative {
        let p = &self.params;
        // τ_J = K (θ − q) + D (θ̇ − q̇)
        let tau_j = p.k.component_mul(&(s.theta - s.q)) + p.d.component_mul(&(s.theta_dot - s.qd));
        let tau_m = if p.controller {
            let t = &self.targets;
            p.kp.component_mul(&(t.theta_d - s.theta))
                + p.kd.component_mul(&(t.theta_dot_d - s.theta_dot))
                + t.tau_ff
        } else {
            Vector7::zeros()
        };
        // Link side: M(q) q̈ + C q̇ + g = τ_J + τ_ext (ABA; the sensors need the links' motion,
        // not their base poses).
        let tau = tau_j + self.inputs.tau_ext;
        let qdd = match aba {
            Aba::Plain => {
                let added = if self.steps.is_multiple_of(Self::ROTATION_ANCHOR_EVERY) {
                    None
                } else {
                    self.rotations_by_angle_addition(&s.q)
                };
                if let Some(rotations) = added {
                    self.dynamics
                        .aba_link_motion_rotated(&s.q, &rotations, &s.qd, &tau, false)
                } else {
                    let qdd = self.dynamics.aba_link_motion(&s.q, &s.qd, &tau, false);
                    self.keep_rotations(&s.q);
                    qdd
                }
            }
            Aba::Keep => {
                let qdd = self.dynamics.aba_link_motion_keep(&s.q, &s.qd, &tau, false);
                self.keep_rotations(&s.q);
                qdd
            }
            Aba::SameQ => {
                let qdd = self
                    .dynamics
                    .aba_link_motion_same_q(&s.q, &s.qd, &tau, false);
                self.keep_rotations(&s.q);
                qdd
            }
        };
        let p = &self.params;
        // Motor side: B θ̈ = τ_m − τ_J − τ_f(θ̇).
        let theta_ddot = (tau_m - tau_j - friction(p, &s.theta_dot)).component_mul(&p.b_inv);
        Derivative {
            qdd,
            theta_ddot,
            tau_j,
            tau_m,
        }
    }

    fn refresh_derivative(&mut self) {
        self.refresh_derivative_with(Aba::Plain);
    }

    /// Internal steps between exact joint rotations at most (see
    /// [`Self::rotations_by_angle_addition`]).
    const ROTATION_ANCHOR_EVERY: u64 = 64;

    /// Degree of the series of [`Self::rotations_by_angle_addition`]
    /// ([`sin_cos_by_angle_addition`]: steps up to 0.01 rad).
    const ROTATION_SERIES_DEGREE: usize = 6;

    /// The joint rotations at `q` from the last ones by angle addition
    /// ([`sin_cos_by_angle_addition`] of degree [`Self::ROTATION_SERIES_DEGREE`]); stores them
    /// as the last ones. `None` if a joint moved further than the series' step (0.01 rad), or
    /// the last ones are not finite: then the ABA computes them. Each addition drifts by about
    /// half an ulp; the ABA computes them exactly at the last internal step of every
    /// [`Plant::step`] (the `Keep` ABA) and every [`Self::ROTATION_ANCHOR_EVERY`] internal
    /// steps, so they stay within 5e-15 of `sin_cos(θ)`.
    fn rotations_by_angle_addition(&mut self, q: &Vector7) -> Option<[[f64; 2]; N]> {
        const DEGREE: usize = Plant::ROTATION_SERIES_DEGREE;
        const MAX_STEP: f64 = angle_addition_max_step(DEGREE);
        let chain = self.dynamics.chain();
        let mut delta = [0.0; N];
        let mut theta = [0.0; N];
        let mut near = true;
        for i in 0..N {
            theta[i] = q[i] + chain.joints[i].theta_offset;
            delta[i] = theta[i] - self.rotation_angles[i];
            near &= delta[i].abs() <= MAX_STEP;
        }
        if !near {
            return None;
        }
        let mut out = [[0.0; 2]; N];
        for i in 0..N {
            let [s, c] = self.rotations[i];
            let (s, c) = sin_cos_by_angle_addition::<DEGREE>((s, c), delta[i]);
            out[i] = [s, c];
        }
        self.rotations = out;
        self.rotation_angles = theta;
        Some(out)
    }

    /// Takes the rotations the ABA just computed at `q` as the last ones.
    fn keep_rotations(&mut self, q: &Vector7) {
        let chain = self.dynamics.chain();
        let ws = self.dynamics.workspace();
        for i in 0..N {
            self.rotation_angles[i] = q[i] + chain.joints[i].theta_offset;
            self.rotations[i] = ws.joint_rotation(i);
        }
    }

    fn refresh_derivative_with(&mut self, aba: Aba) {
        let s = self.state;
        self.deriv = self.derivative(&s, aba);
        self.dirty = false;
    }

    /// Symplectic Euler with the rates at the current state (`self.deriv`).
    fn step_symplectic(&mut self) {
        let h = self.params.h;
        let (s, d) = (&mut self.state, &self.deriv);
        s.qd += d.qdd * h;
        s.theta_dot += d.theta_ddot * h;
        s.q += s.qd * h;
        s.theta += s.theta_dot * h;
    }

    /// Velocity Verlet with a velocity predictor; leaves `self.deriv` at the new positions and
    /// the predicted velocities (its error against the final velocities is O(h²)).
    fn step_verlet(&mut self, aba: Aba) {
        let h = self.params.h;
        let s0 = self.state;
        let a0 = self.deriv;
        let predicted = PlantState {
            q: s0.q + s0.qd * h + a0.qdd * (0.5 * h * h),
            qd: s0.qd + a0.qdd * h,
            theta: s0.theta + s0.theta_dot * h + a0.theta_ddot * (0.5 * h * h),
            theta_dot: s0.theta_dot + a0.theta_ddot * h,
        };
        let a1 = self.derivative(&predicted, aba);
        self.state = PlantState {
            qd: s0.qd + (a0.qdd + a1.qdd) * (0.5 * h),
            theta_dot: s0.theta_dot + (a0.theta_ddot + a1.theta_ddot) * (0.5 * h),
            ..predicted
        };
        self.deriv = a1;
        self.dirty = false;
    }

    /// Classical RK4; stage 1 is `self.deriv`.
    fn step_rk4(&mut self) {
        let h = self.params.h;
        let s0 = self.state;
        let k1 = self.deriv;
        let at = |d: &Derivative, v: &PlantState, c: f64| PlantState {
            q: s0.q + v.qd * c,
            qd: s0.qd + d.qdd * c,
            theta: s0.theta + v.theta_dot * c,
            theta_dot: s0.theta_dot + d.theta_ddot * c,
        };
        let s2 = at(&k1, &s0, 0.5 * h);
        let k2 = self.derivative(&s2, Aba::Plain);
        let s3 = at(&k2, &s2, 0.5 * h);
        let k3 = self.derivative(&s3, Aba::Plain);
        let s4 = at(&k3, &s3, h);
        let k4 = self.derivative(&s4, Aba::Plain);
        let w = h / 6.0;
        self.state = PlantState {
            q: s0.q + (s0.qd + 2.0 * s2.qd + 2.0 * s3.qd + s4.qd) * w,
            qd: s0.qd + (k1.qdd + 2.0 * k2.qdd + 2.0 * k3.qdd + k4.qdd) * w,
            theta: s0.theta
                + (s0.theta_dot + 2.0 * s2.theta_dot + 2.0 * s3.theta_dot + s4.theta_dot) * w,
            theta_dot: s0.theta_dot
                + (k1.theta_ddot + 2.0 * k2.theta_ddot + 2.0 * k3.theta_ddot + k4.theta_ddot) * w,
        };
    }

    // ---------------------------------------------------------------- sensors

    /// Specific force at true sensor `i` from the workspace: what [`kinematics::specific_force`]
    /// computes (paper eq. 3: `^i a_i + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S) − ^iR_0 g`, then
    /// `^S R_i`), with the pose's sines and cosines precomputed (saves ~15 % of a step) and
    /// `^iR_0 g` the one the ABA's forward recursion carried (no base pose needed).
    #[inline(always)]
    fn specific_force(&self, i: usize) -> Vector3<f64> {
        let link = self.dynamics.workspace().link(i);
        let x = &self.params.sensor_x[i];
        let a = (link.accel - link.gravity)
            + link.omega_dot.cross(x)
            + link.omega.cross(&link.omega.cross(x));
        self.params.sensor_r[i].inverse_transform_vector(&a)
    }

    /// Noise-free accelerometer voltage of sensor `i`, axis `ax` for specific force `f`
    /// \[m/s²\] at `ΔT = T − 25 °C`, as [`Self::update_sensor_filters`] computes it.
    fn voltage(&self, i: usize, ax: usize, f: f64, dt: f64) -> f64 {
        let p = &self.params;
        let gain = p.acc_gain * (1.0 + p.acc_tempco * dt);
        gain * f + (p.acc_offset[i][ax] + p.acc_offset_drift[i][ax] * dt)
    }

    /// One internal step of every sensor filter at temperature `temp`, from the workspace of
    /// the new state. The accelerometer voltage is
    /// `V = V_0 + S (1 + TC_S ΔT) a + S (b + δ ΔT) + S n` (`ΔT = T − 25 °C`; a, b, δ, n in g),
    /// here `(S/g₀)(1 + TC_S ΔT) a + (V_0 + S b) + (S δ) ΔT + (S σ) z` with the constants
    /// precomputed; the 21 Gaussian samples `z` are drawn first, in the order of the reference
    /// implementation (sensor by sensor, axes x, y, z; an axis without noise draws nothing).
    fn update_sensor_filters(&mut self, temp: f64) {
        let filter_enc = self.config.encoder.filter;
        let filter_acc = self.config.accelerometer.filter;
        let mut f = [Vector3::zeros(); N];
        for (i, fi) in f.iter_mut().enumerate() {
            *fi = self.specific_force(i);
        }
        let p = &self.params;
        let s = &mut self.sensors;
        if filter_enc {
            for j in 0..N {
                p.encoder_lpf.step(&mut s.encoder[j], self.state.theta[j]);
            }
        } else {
            s.encoder = self.state.theta;
        }
        let mut z = [[0.0; 3]; N];
        if p.acc_noise_any {
            for zi in &mut z {
                for ax in 0..3 {
                    if p.accel_sigma[ax] > 0.0 {
                        zi[ax] = s.rng_accel.sample::<f64, _>(StandardNormal);
                    }
                }
            }
        }
        let dt = temp - REFERENCE_TEMPERATURE;
        let gain = p.acc_gain * (1.0 + p.acc_tempco * dt);
        for i in 0..N {
            s.accel_true[i] = f[i];
            for ax in 0..3 {
                let v = gain * f[i][ax]
                    + (p.acc_offset[i][ax] + p.acc_offset_drift[i][ax] * dt)
                    + p.acc_noise[ax] * z[i][ax];
                s.accel_voltage[i][ax] = if filter_acc {
                    p.accel_lpf.step(&mut s.accel_state[i][ax], v)
                } else {
                    v
                };
            }
        }
    }

    /// Samples every sensor at the current time into `self.outputs`.
    fn sample_outputs(&mut self) {
        let time = self.time();
        let temperature = self.temperature_at(time);
        let p = &self.params;
        let e = &self.config.encoder;
        let a = &self.config.accelerometer;
        let sensors = &mut self.sensors;
        let o = &mut self.outputs;
        for j in 0..N {
            // Encoder: filter (already run), noise, quantise, saturate.
            let mut th = sensors.encoder[j];
            if p.encoder_sigma > 0.0 {
                th += p.encoder_sigma * sensors.rng_encoder.sample::<f64, _>(StandardNormal);
            }
            if e.quantization {
                th = (th / p.lsb).round() * p.lsb;
            }
            if e.saturation {
                th = th.clamp(e.range_min, e.range_max);
            }
            o.theta_meas[j] = th;
            let mut tau = self.deriv.tau_j[j];
            if p.torque_sigma > 0.0 {
                tau += p.torque_sigma * sensors.rng_torque.sample::<f64, _>(StandardNormal);
            }
            o.tau_j_meas[j] = tau;
            // Paper eq. 9: q = θ − K⁻¹ τ_J.
            o.q_meas[j] = th - tau * p.eq9_k_inv[j];
        }
        let (v_lo, v_hi) = (
            a.zero_g_voltage - a.range_g * a.sensitivity,
            a.zero_g_voltage + a.range_g * a.sensitivity,
        );
        for i in 0..N {
            for ax in 0..3 {
                let mut v = sensors.accel_voltage[i][ax];
                if a.saturation {
                    v = v.clamp(v_lo, v_hi);
                }
                // Read back with the nominal sensitivity and 0 g level.
                o.acc[i][ax] = (v - a.zero_g_voltage) / a.sensitivity * STANDARD_GRAVITY;
            }
        }
        o.acc_true = sensors.accel_true;
        let s = &self.state;
        o.q = s.q;
        o.qd = s.qd;
        o.qdd = self.deriv.qdd;
        o.theta = s.theta;
        o.theta_dot = s.theta_dot;
        o.tau_j = self.deriv.tau_j;
        o.tau_m = self.deriv.tau_m;
        o.temperature = temperature;
        o.time = time;
    }
}

/// `τ_f(θ̇) = F_v θ̇ + F_c tanh(θ̇ / v_s)`; zero without friction (`F_v = F_c = 0`, skipped).
/// The seven `tanh` run side by side ([`tanh_lanes`], eight lanes, the last one idle).
#[inline]
fn friction(p: &Params, v: &Vector7) -> Vector7 {
    if !p.friction {
        return Vector7::zeros();
    }
    let mut x = [0.0; 8];
    for i in 0..N {
        x[i] = v[i] * p.inv_vs;
    }
    let t = tanh_lanes(&x);
    Vector7::from_fn(|i, _| p.fv[i] * v[i] + p.fc[i] * t[i])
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
            self.phase = sin_cos_of_sum(self.phase, plant.params.temp_step);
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

/// What [`Plant::step`] restores when the state diverges.
struct Snapshot {
    state: PlantState,
    deriv: Derivative,
    steps: u64,
    encoder: Vector7,
    accel_state: [[[f64; 2]; 3]; N],
    accel_voltage: [[f64; 3]; N],
    accel_true: [Vector3<f64>; N],
    rotations: [[f64; 2]; N],
    rotation_angles: [f64; N],
    /// Word positions of the encoder, torque and accelerometer streams.
    words: [u128; 3],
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
    /// to the ABA's own.
    #[test]
    fn rotations_by_angle_addition_follow_sin_cos() {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        let q0 = p.state.q;
        let offsets: Vector7 = Vector7::from_fn(|i, _| p.chain().joints[i].theta_offset);
        let mut worst: f64 = 0.0;
        for k in 1..=Plant::ROTATION_ANCHOR_EVERY {
            // 2 rad/s on every joint, h = 0.1 ms: δ = 2e-4 rad per call.
            let q = q0 + Vector7::from_fn(|i, _| 2e-4 * k as f64 * (1.0 + 0.1 * i as f64));
            let rot = p.rotations_by_angle_addition(&q).unwrap();
            for i in 0..N {
                let (s, c) = (q[i] + offsets[i]).sin_cos();
                worst = worst.max((rot[i][0] - s).abs()).max((rot[i][1] - c).abs());
            }
        }
        assert!(worst < 5e-15, "{worst:e}");
        let far = p.state.q + Vector7::repeat(0.05);
        assert!(p.rotations_by_angle_addition(&far).is_none());
        let nan = Vector7::repeat(f64::NAN);
        assert!(p.rotations_by_angle_addition(&nan).is_none());
    }

    /// The sensors' specific force from the ABA's link motion (no base poses) equals
    /// `kinematics::specific_force` after plain forward kinematics of the same `(q, q̇, q̈)`.
    #[test]
    fn precomputed_specific_force_equals_the_kinematics_one() {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        let mut u = PlantInputs::at_rest(p.outputs().q);
        u.tau_ext[1] = 15.0; // get the arm moving
        p.set_inputs(&u).unwrap();
        p.step(5e-3).unwrap();
        assert!(p.outputs().qd.amax() > 1e-3);
        p.refresh_derivative(); // the workspace at the state itself
        let mut ws = Workspace::<N>::new();
        let s = p.state;
        kinematics::forward_kinematics(p.chain(), &mut ws, &s.q, &s.qd, &p.deriv.qdd);
        for i in 0..N {
            let ours = p.specific_force(i);
            let theirs = kinematics::specific_force(p.chain(), &ws, i, &p.truth.true_poses[i]);
            assert!((ours - theirs).amax() < 1e-12, "link {}", i + 1);
        }
    }
}
