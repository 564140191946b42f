//! The `FlexibleJointArm` FMU: the [`plant`] crate behind the FMI 2.0 Co-Simulation interface
//! of [`fmi2`]. Parameters map onto [`plant::PlantConfig`]; see `documentation.html`.
//!
//! The model works with the variables of any joint count n ([`variables::table_for`],
//! [`variables::table_with`]): an instance holds its [`Vars`] (and, for a custom robot, the
//! chain the `robot = "custom"` parameter selects); [`FlexibleJointArm::default`] is the
//! default robot's, whose table ([`variables::table`]) is the FMU's interface.
#![deny(missing_docs)]
// Per-joint arrays of the plant and value blocks are indexed in parallel.
#![allow(clippy::needless_range_loop)]

pub mod packed;
pub mod variables;

use fmi2::{Context, Interface, Log, Model, ModelError, RealBlock, StepOutcome, Values};
use kinematics::{Chain, RobotPreset, SensorPose, UnknownRobotPreset};
use plant::{
    AxisValues, Damping, FaultConfig, Feedforward, Integrator, Plant, PlantConfig, PlantInputs,
    Robot,
};
use serde::{Deserialize, Serialize};
use variables::{PoseBlock, Vars, table, vars_for};

/// The model: its variables (n joints), the custom chain if it has one, the plant (built at
/// initialization) and the inputs' buffer.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FlexibleJointArm {
    /// The handles of the instance's variables (serialised as their n).
    #[serde(with = "vars_as_n")]
    vars: Vars,
    /// The chain `robot = "custom"` selects (none: the presets only).
    custom: Option<Box<Chain>>,
    plant: Option<Plant>,
    /// The inputs of the step being taken, read from the values without allocating.
    inputs: PlantInputs,
}

impl Default for FlexibleJointArm {
    /// The default robot's model: the 7 joints of [`table`], no custom chain.
    fn default() -> Self {
        Self::with_vars(table().1.clone(), None)
    }
}

impl FlexibleJointArm {
    /// A model on the variables `vars` (of [`variables::table_for`] or
    /// [`variables::table_with`]), with the chain `robot = "custom"` selects, if any.
    pub fn with_vars(vars: Vars, custom: Option<Chain>) -> Self {
        Self {
            inputs: PlantInputs::zeros(vars.n),
            vars,
            custom: custom.map(Box::new),
            plant: None,
        }
    }

    /// The model of `robot` on the variables of its n joints: a preset's (with no custom
    /// chain), or a custom chain's (`robot = "custom"` selects it); `None` unless the chain has
    /// 1 to 12 joints.
    pub fn for_robot(robot: &Robot) -> Option<Self> {
        let vars = vars_for(robot.n())?.clone();
        Some(match robot {
            Robot::Preset(_) => Self::with_vars(vars, None),
            Robot::Custom { chain } => Self::with_vars(vars, Some((**chain).clone())),
        })
    }

    /// The instance's variables.
    pub fn vars(&self) -> &Vars {
        &self.vars
    }
}

/// Serde of the model's [`Vars`]: as their joint count, back through [`vars_for`].
mod vars_as_n {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use crate::variables::{Vars, vars_for};

    pub(super) fn serialize<S: Serializer>(v: &Vars, s: S) -> Result<S::Ok, S::Error> {
        (v.n as u64).serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vars, D::Error> {
        let n = u64::deserialize(d)?;
        usize::try_from(n)
            .ok()
            .and_then(vars_for)
            .cloned()
            .ok_or_else(|| serde::de::Error::custom(format!("no FlexibleJointArm of {n} joints")))
    }
}

/// The values of a block.
fn block(values: &Values, b: RealBlock) -> &[f64] {
    &values.real[b.first..b.first + b.len]
}

fn pose_array(values: &Values, p: &PoseBlock) -> Vec<SensorPose> {
    let (d, theta, r, alpha) = (
        block(values, p.d),
        block(values, p.theta),
        block(values, p.r),
        block(values, p.alpha),
    );
    (0..d.len())
        .map(|i| SensorPose {
            d: d[i],
            theta: theta[i],
            r: r[i],
            alpha: alpha[i],
        })
        .collect()
}

/// The plant configuration the parameters describe (`config_json` replaces all when given);
/// `robot = "custom"` selects `custom` when there is one.
// Field by field from the defaults reads like the variables table it mirrors.
#[allow(clippy::field_reassign_with_default)]
pub fn config_from(
    values: &Values,
    h: &Vars,
    custom: Option<&Chain>,
) -> Result<PlantConfig, ModelError> {
    let json = values.get_string(h.config_json);
    if !json.trim().is_empty() {
        return serde_json::from_str(json).map_err(|e| {
            ModelError::error(format!(
                "parameter `config_json` is not a valid plant configuration: {e}"
            ))
        });
    }
    let mut c = PlantConfig::default();
    let name = variables::robot_type().parameter_item("robot", values.get_integer(h.robot))?;
    c.robot = match custom {
        Some(chain) if name == variables::CUSTOM_ROBOT => Robot::Custom {
            chain: Box::new(chain.clone()),
        },
        _ => {
            let preset: RobotPreset = name.parse().map_err(|e: UnknownRobotPreset| {
                ModelError::error(format!("parameter `robot`: {e}"))
            })?;
            Robot::Preset(preset)
        }
    };
    c.seed = values.get_integer(h.seed) as u32 as u64;
    c.internal_step = values.get(h.internal_step);
    let integrator = variables::integrator_type()
        .parameter_item("integrator", values.get_integer(h.integrator))?;
    c.integrator = match integrator {
        "velocity_verlet" => Integrator::VelocityVerlet,
        "symplectic_euler" => Integrator::SymplecticEuler,
        "rk4" => Integrator::Rk4,
        other => {
            return Err(ModelError::error(format!(
                "parameter `integrator` = \"{other}\" is not one of velocity_verlet | symplectic_euler | rk4"
            )));
        }
    };
    c.initial_q = block(values, h.initial_q).to_vec();
    c.joint.stiffness = block(values, h.stiffness).to_vec();
    c.joint.damping = Damping::ModalRatio {
        zeta: values.get(h.damping_ratio),
    };
    c.friction.enabled = values.get_boolean(h.friction_enabled);
    c.friction.viscous = block(values, h.friction_viscous).to_vec();
    c.friction.coulomb = block(values, h.friction_coulomb).to_vec();
    c.controller.enabled = values.get_boolean(h.controller_enabled);
    c.controller.kp = block(values, h.kp).to_vec();
    c.controller.kd = block(values, h.kd).to_vec();
    let feedforward = variables::feedforward_type()
        .parameter_item("controller.feedforward", values.get_integer(h.feedforward))?;
    c.controller.feedforward = match feedforward {
        "none" => Feedforward::None,
        "gravity" => Feedforward::Gravity,
        "inverse_dynamics" => Feedforward::InverseDynamics,
        other => {
            return Err(ModelError::error(format!(
                "parameter `controller.feedforward` = \"{other}\" is not one of none | gravity | inverse_dynamics"
            )));
        }
    };
    let bits = values.get_integer(h.encoder_bits);
    c.encoder.bits = u32::try_from(bits)
        .ok()
        .filter(|b| (1..=32).contains(b))
        .ok_or_else(|| {
            ModelError::error(format!(
                "parameter `encoder.bits` = {bits} must be in 1..=32"
            ))
        })?;
    c.encoder.noise_lsb = values.get(h.encoder_noise_lsb);
    c.encoder.cutoff_hz = values.get(h.encoder_cutoff);
    c.encoder.noise = values.get_boolean(h.encoder_noise);
    c.encoder.filter = values.get_boolean(h.encoder_filter);
    c.encoder.quantization = values.get_boolean(h.encoder_quantization);
    c.encoder.saturation = values.get_boolean(h.encoder_saturation);
    c.torque_sensor.sigma = values.get(h.torque_sigma);
    c.torque_sensor.noise = values.get_boolean(h.torque_noise);
    let a = &mut c.accelerometer;
    a.nominal_poses = pose_array(values, &h.nominal);
    a.true_poses = pose_array(values, &h.true_pose);
    a.zero_g_voltage = values.get(h.acc_zero_g);
    a.sensitivity = values.get(h.acc_sensitivity);
    a.sensitivity_tempco = values.get(h.acc_tempco);
    a.offset_drift = AxisValues::SeededSigns {
        magnitude: values.get(h.acc_offset_drift),
    };
    a.bias = AxisValues::SeededUniform {
        max_abs: values.get(h.acc_bias_max),
    };
    a.noise_density = values.get_block(h.acc_noise_density);
    a.cutoff_hz = values.get(h.acc_cutoff);
    a.range_g = values.get(h.acc_range);
    a.noise = values.get_boolean(h.acc_noise);
    a.filter = values.get_boolean(h.acc_filter);
    a.temperature_effects = values.get_boolean(h.acc_temperature_effects);
    a.bias_enabled = values.get_boolean(h.acc_bias);
    a.saturation = values.get_boolean(h.acc_saturation);
    c.temperature.varying = values.get_boolean(h.temperature_varying);
    c.temperature.mean = values.get(h.temperature_mean);
    c.temperature.amplitude = values.get(h.temperature_amplitude);
    c.temperature.angular_frequency = values.get(h.temperature_frequency);
    let g = &mut c.gyro;
    g.enabled = values.get_boolean(h.gyro_enabled);
    g.noise_density = values.get_block(h.gyro_noise_density);
    g.bias = AxisValues::SeededUniform {
        max_abs: values.get(h.gyro_bias_max),
    };
    g.bias_random_walk = values.get(h.gyro_bias_random_walk);
    g.offset_drift = AxisValues::SeededSigns {
        magnitude: values.get(h.gyro_offset_drift),
    };
    g.cutoff_hz = values.get(h.gyro_cutoff);
    g.range = values.get(h.gyro_range);
    g.noise = values.get_boolean(h.gyro_noise);
    g.filter = values.get_boolean(h.gyro_filter);
    g.bias_enabled = values.get_boolean(h.gyro_bias);
    g.random_walk = values.get_boolean(h.gyro_random_walk);
    g.temperature_effects = values.get_boolean(h.gyro_temperature_effects);
    g.saturation = values.get_boolean(h.gyro_saturation);
    let mut faults = Vec::with_capacity(h.n);
    for i in 0..h.n {
        let sensor = variables::fault_sensor_type().parameter_item(
            &format!("fault[{}].sensor", i + 1),
            values.get_integer(h.fault_sensor[i]),
        )?;
        let kind = variables::fault_kind_type().parameter_item(
            &format!("fault[{}].kind", i + 1),
            values.get_integer(h.fault_kind[i]),
        )?;
        let item = |name: &str, items: &[&str]| items.iter().position(|n| *n == name);
        let sensor_names = variables::FAULT_SENSORS.map(plant::FaultSensor::as_str);
        let kind_names = variables::FAULT_KINDS.map(plant::FaultKind::as_str);
        let (Some(s), Some(k)) = (item(sensor, &sensor_names), item(kind, &kind_names)) else {
            return Err(ModelError::error(format!(
                "parameter `fault[{}]`: unknown item {sensor:?} or {kind:?}",
                i + 1
            )));
        };
        faults.push(FaultConfig {
            sensor: variables::FAULT_SENSORS[s],
            kind: variables::FAULT_KINDS[k],
            time: values.get(h.fault_time.at(i)),
            size: values.get(h.fault_size.at(i)),
            duration: values.get(h.fault_duration.at(i)),
        });
    }
    // Untouched slots are no fault list at all (the default configuration's).
    if faults.iter().any(|f| *f != FaultConfig::default()) {
        c.faults = faults;
    }
    Ok(c)
}

fn plant_error(e: plant::PlantError) -> ModelError {
    ModelError::error(e.to_string())
}

/// The plant crate's configuration paths → this FMU's variable names (for messages).
const NAMES: &[(&str, &str)] = &[
    ("joint.stiffness", "K[{i}]"),
    ("joint.damping.zeta", "damping_ratio"),
    ("friction.viscous", "friction.viscous[{i}]"),
    ("friction.coulomb", "friction.coulomb[{i}]"),
    ("controller.kp", "controller.kp[{i}]"),
    ("controller.kd", "controller.kd[{i}]"),
    ("encoder.cutoff_hz", "encoder.cutoff"),
    ("accelerometer.nominal_poses", "acc_nominal[{i}]"),
    ("accelerometer.true_poses", "acc_true[{i}]"),
    ("accelerometer.zero_g_voltage", "acc.zero_g_voltage"),
    ("accelerometer.sensitivity_tempco", "acc.sensitivity_tempco"),
    ("accelerometer.sensitivity", "acc.sensitivity"),
    ("accelerometer.offset_drift.magnitude", "acc.offset_drift"),
    ("accelerometer.bias.max_abs", "acc.bias_max"),
    ("accelerometer.noise_density", "acc.noise_density.{axis}"),
    ("accelerometer.cutoff_hz", "acc.cutoff"),
    ("accelerometer.range_g", "acc.range"),
    ("initial_q", "initial_q[{i}]"),
    ("robot.rotor_inertia", "robot (rotor inertia of joint {i})"),
    ("gyro.noise_density", "gyro.noise_density.{axis}"),
    ("gyro.bias.max_abs", "gyro.bias_max"),
    ("gyro.offset_drift.magnitude", "gyro.offset_drift"),
    ("gyro.cutoff_hz", "gyro.cutoff"),
    ("faults", "fault[{i}]"),
];

/// A configuration error in the parameters' names (unless the configuration came as JSON,
/// whose paths the user wrote).
fn config_error(e: plant::PlantError, from_json: bool) -> ModelError {
    let text = e.to_string();
    ModelError::error(if from_json {
        text
    } else {
        fmi2::naming::rename(&text, NAMES)
    })
}

impl FlexibleJointArm {
    fn write_outputs(plant: &Plant, values: &mut Values, h: &Vars) {
        let o = plant.outputs();
        values.set_block(h.q_meas, o.q_meas.as_slice());
        values.set_block(h.theta_meas, o.theta_meas.as_slice());
        values.set_block(h.tau_j_meas, o.tau_j_meas.as_slice());
        for (axis, block) in h.acc.iter().enumerate() {
            for i in 0..h.n {
                values.set(block.at(i), o.acc[i][axis]);
            }
        }
        values.set_block(h.q, o.q.as_slice());
        values.set_block(h.qd, o.qd.as_slice());
        values.set_block(h.qdd, o.qdd.as_slice());
        values.set(h.temperature, o.temperature);
        for (axis, block) in h.gyro.iter().enumerate() {
            for i in 0..h.n {
                values.set(block.at(i), o.gyro[i][axis]);
            }
        }
    }

    /// The inputs in `values` into `inputs` (no allocation).
    fn read_inputs(values: &Values, h: &Vars, inputs: &mut PlantInputs) {
        inputs.q_d.copy_from_slice(block(values, h.q_d));
        inputs.qd_d.copy_from_slice(block(values, h.qd_d));
        inputs.qdd_d.copy_from_slice(block(values, h.qdd_d));
        inputs.tau_ext.copy_from_slice(block(values, h.tau_ext));
    }
}

impl Model for FlexibleJointArm {
    fn interface(ctx: &Context) -> Result<&'static Interface, ModelError> {
        Ok(match packed::packed(ctx)? {
            Some(p) => &p.interface,
            None => &table().0,
        })
    }

    fn instantiate(ctx: &Context) -> Result<Self, ModelError> {
        Ok(match packed::packed(ctx)? {
            Some(p) => Self::with_vars(p.vars.clone(), Some(p.chain.clone())),
            None => Self::default(),
        })
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let h = &self.vars;
        let mut config = config_from(values, h, self.custom.as_deref())?;
        config.start_time = start_time;
        let from_json = !values.get_string(h.config_json).trim().is_empty();
        if config.n() != h.n {
            let source = if from_json {
                "the plant configuration of `config_json`"
            } else {
                "parameter `robot`"
            };
            return Err(ModelError::error(format!(
                "{source} describes a robot of {} joints; this FMU's variables are for {}",
                config.n(),
                h.n
            )));
        }
        let mut plant = Plant::new(config).map_err(|e| config_error(e, from_json))?;
        Self::read_inputs(values, h, &mut self.inputs);
        plant.set_inputs(&self.inputs).map_err(plant_error)?;
        let bias = &plant.truth().bias;
        for (axis, block) in h.true_bias.iter().enumerate() {
            for i in 0..h.n {
                values.set(block.at(i), bias[i][axis]);
            }
        }
        Self::write_outputs(&plant, values, h);
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        _t: f64,
        dt: f64,
        _log: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError> {
        let h = &self.vars;
        let Some(plant) = self.plant.as_mut() else {
            return Err(ModelError::error("the plant is not initialized"));
        };
        Self::read_inputs(values, h, &mut self.inputs);
        plant.set_inputs(&self.inputs).map_err(plant_error)?;
        plant.step(dt).map_err(plant_error)?;
        Self::write_outputs(plant, values, h);
        Ok(StepOutcome::Completed)
    }
}

fmi2::export_fmu!(FlexibleJointArm);

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn model_description_is_fresh() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/FlexibleJointArm.xml");
        if let Err(e) = fmi2::check_model_description(&table().0, &path) {
            panic!("{e}");
        }
    }

    #[test]
    fn start_values_give_the_default_configuration() {
        let (i, h) = table();
        let c = config_from(i.start_values(), h, None).unwrap();
        assert_eq!(c, PlantConfig::default());
    }

    /// `robot` selects the preset's chain; an unknown name is refused with the valid ones.
    #[test]
    fn robot_names_a_preset() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_integer(h.robot, variables::robot_type().value_of("panda").unwrap());
        let c = config_from(&values, h, None).unwrap();
        assert_eq!(c.robot.chain(), kinematics::presets::panda());
        values.set_integer(h.robot, 4);
        let e = config_from(&values, h, None).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot` = 4 is not an item of PlantRobot (1 table_one, 2 panda, 3 custom)"
        );
    }

    #[test]
    fn a_negative_stiffness_is_refused_with_its_name() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set(h.stiffness.at(2), -5.0);
        let e = FlexibleJointArm::default()
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("`K[3]`"), "{}", e.message);
    }

    #[test]
    fn outputs_equal_the_pure_plant() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        let mut m = FlexibleJointArm::default();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let mut direct = Plant::new(PlantConfig::default()).unwrap();
        for k in 0..20 {
            m.do_step(&mut values, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                .unwrap();
            direct.step(1e-3).unwrap();
        }
        let q: [f64; 7] = values.get_block(h.q_meas);
        assert_eq!(q.as_slice(), direct.outputs().q_meas.as_slice());
        assert_eq!(values.get(h.acc[2].at(3)), direct.outputs().acc[3][2]);
    }

    /// The gyro and fault variables: Boolean and Real parameters with the plant's defaults,
    /// the per-link fault slots as Enumerations starting at acc / none, the gyro outputs in
    /// rad/s; every one declared after the variables that were there before (whose value
    /// references they keep).
    #[test]
    fn gyro_and_fault_variables_are_declared() {
        let (i, h) = table();
        // The gyro's and the faults' value references come after every earlier variable's.
        let temperature = i.by_name("temperature").unwrap().value_reference;
        assert!(
            i.variables
                .iter()
                .filter(|v| v.name.starts_with("gyro") || v.name.starts_with("fault"))
                .all(|v| v.value_reference > temperature)
        );
        assert_eq!(h.fault_kind.len(), 7);
        let var = |name: &str| {
            i.by_name(name)
                .unwrap_or_else(|| panic!("no variable `{name}`"))
        };
        let g = plant::GyroConfig::default();
        let enabled = var("gyro.enabled");
        assert_eq!(enabled.causality, fmi2::Causality::Parameter);
        assert_eq!(format!("{:?}", enabled.start), "Boolean(Some(false))");
        for (name, start, unit) in [
            ("gyro.noise_density.y", g.noise_density[1], None),
            ("gyro.bias_max", std::f64::consts::PI / 180.0, Some("rad/s")),
            ("gyro.bias_random_walk", g.bias_random_walk, None),
            ("gyro.cutoff", 230.0, Some("Hz")),
            (
                "gyro.range",
                2000.0 * (std::f64::consts::PI / 180.0),
                Some("rad/s"),
            ),
            ("fault[7].time", 0.0, Some("s")),
            ("fault[1].size", 0.0, None),
            ("fault[4].duration", 0.0, Some("s")),
        ] {
            let v = var(name);
            assert_eq!(v.causality, fmi2::Causality::Parameter, "{name}");
            assert_eq!(
                format!("{:?}", v.start),
                format!("Real(Some({start:?}))"),
                "{name}"
            );
            assert_eq!(v.unit.as_deref(), unit, "{name}");
        }
        for k in 1..=7 {
            for (field, ty, start) in [
                ("sensor", "FaultSensor", "acc"),
                ("kind", "FaultKind", "none"),
            ] {
                let v = var(&format!("fault[{k}].{field}"));
                let e = v.enumeration.as_ref().unwrap();
                assert_eq!(e.name, ty);
                assert_eq!(
                    format!("{:?}", v.start),
                    format!("Integer(Some({}))", e.value_of(start).unwrap())
                );
            }
            for ax in ["x", "y", "z"] {
                let v = var(&format!("gyro[{k}].{ax}"));
                assert_eq!(v.causality, fmi2::Causality::Output);
                assert_eq!(v.unit.as_deref(), Some("rad/s"));
            }
        }
        assert!(i.by_name("fault[8].kind").is_none(), "no eighth slot");
    }

    /// With `gyro.enabled` and a gyro dropout on link 2 the model's outputs are the pure
    /// plant's: the gyro readings, NaN on link 2 from the fault's time, every step completed
    /// and every other output finite.
    #[test]
    fn gyro_outputs_and_a_dropout_equal_the_pure_plant() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_boolean(h.gyro_enabled, true);
        let kind = variables::fault_kind_type();
        let sensor = variables::fault_sensor_type();
        values.set_integer(h.fault_kind[1], kind.value_of("dropout").unwrap());
        values.set_integer(h.fault_sensor[1], sensor.value_of("gyro").unwrap());
        values.set(h.fault_time.at(1), 0.0105);
        let mut m = FlexibleJointArm::default();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let mut config = PlantConfig::default();
        config.gyro.enabled = true;
        config.faults = vec![plant::FaultConfig::default(); 7];
        config.faults[1] = plant::FaultConfig {
            sensor: plant::FaultSensor::Gyro,
            kind: plant::FaultKind::Dropout,
            time: 0.0105,
            ..plant::FaultConfig::default()
        };
        assert_eq!(config_from(&values, h, None).unwrap(), config);
        let mut direct = Plant::new(config).unwrap();
        for k in 0..30 {
            let mut u = PlantInputs::at_rest(plant::DEFAULT_INITIAL_Q);
            u.tau_ext[0] = 20.0;
            values.set_block(h.tau_ext, u.tau_ext.as_slice());
            let outcome = m
                .do_step(&mut values, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                .unwrap();
            assert!(matches!(outcome, StepOutcome::Completed));
            direct.set_inputs(&u).unwrap();
            direct.step(1e-3).unwrap();
            let o = direct.outputs();
            for link in 0..7 {
                for ax in 0..3 {
                    let fmu = values.get(h.gyro[ax].at(link));
                    assert_eq!(fmu.to_bits(), o.gyro[link][ax].to_bits());
                    assert_eq!(
                        fmu.is_nan(),
                        link == 1 && o.time >= 0.0105,
                        "t = {}",
                        o.time
                    );
                    assert!(values.get(h.acc[ax].at(link)).is_finite());
                }
                assert!(values.get(h.q_meas.at(link)).is_finite());
            }
        }
        assert!(values.get(h.gyro[2].at(0)).abs() > 1e-3, "link 1 turns");
    }

    /// Bad gyro and fault parameters are refused at initialization with the parameter's FMI
    /// name.
    #[test]
    fn bad_gyro_and_fault_parameters_are_refused_by_name() {
        let (i, h) = table();
        let refused = |set: &dyn Fn(&mut Values)| {
            let mut values = i.start_values().clone();
            set(&mut values);
            FlexibleJointArm::default()
                .initialize(&mut values, 0.0, &mut fmi2::NoLog)
                .unwrap_err()
                .message
        };
        let kind = variables::fault_kind_type();
        let e = refused(&|v| {
            v.set_integer(h.fault_kind[2], kind.value_of("bias_step").unwrap());
            v.set(h.fault_time.at(2), -1.0);
        });
        assert_eq!(
            e,
            "invalid plant parameter `fault[3].time` = -1: must be finite and >= 0"
        );
        let e = refused(&|v| v.set(h.fault_duration.at(6), -0.1));
        assert!(e.contains("`fault[7].duration` = -0.1"), "{e}");
        let e = refused(&|v| v.set(h.fault_size.at(0), f64::INFINITY));
        assert!(e.contains("`fault[1].size` = inf: must be finite"), "{e}");
        let e = refused(&|v| v.set_integer(h.fault_kind[1], 9));
        assert_eq!(
            e,
            "parameter `fault[2].kind` = 9 is not an item of FaultKind (1 none, 2 stuck, 3 \
             bias_step, 4 dropout, 5 noise_burst)"
        );
        let e = refused(&|v| v.set_integer(h.fault_sensor[4], 0));
        assert!(
            e.starts_with("parameter `fault[5].sensor` = 0 is not an item"),
            "{e}"
        );
        let e = refused(&|v| {
            v.set_integer(h.fault_kind[0], kind.value_of("stuck").unwrap());
            v.set_integer(
                h.fault_sensor[0],
                variables::fault_sensor_type().value_of("gyro").unwrap(),
            );
        });
        assert!(
            e.contains("`fault[1].sensor`") && e.contains("gyro.enabled"),
            "{e}"
        );
        let e = refused(&|v| {
            v.set_integer(h.fault_kind[3], kind.value_of("noise_burst").unwrap());
            v.set(h.fault_size.at(3), -2.0);
        });
        assert!(e.contains("`fault[4].size` = -2"), "{e}");
        let e = refused(&|v| v.set(h.gyro_cutoff, 6000.0));
        assert!(e.contains("`gyro.cutoff` = 6000"), "{e}");
        let e = refused(&|v| v.set(h.gyro_noise_density.at(1), -1.0));
        assert!(e.contains("`gyro.noise_density.y` = -1"), "{e}");
        let e = refused(&|v| v.set(h.gyro_range, 0.0));
        assert!(e.contains("`gyro.range` = 0"), "{e}");
        let e = refused(&|v| v.set(h.gyro_bias_max, -1.0));
        assert!(e.contains("`gyro.bias_max` = -1"), "{e}");
    }

    /// A custom chain of n joints from the presets' joints and links (Table I, then the
    /// Panda; every other joint a placement) with per-joint parameters, validated.
    fn custom_config(n: usize) -> PlantConfig {
        let (t, p) = (
            kinematics::presets::table_one(),
            kinematics::presets::panda(),
        );
        let mut chain = Chain {
            joints: t.joints.iter().chain(&p.joints).take(n).copied().collect(),
            links: t.links.iter().chain(&p.links).take(n).copied().collect(),
            rotor_inertia: t
                .rotor_inertia
                .iter()
                .chain(&p.rotor_inertia)
                .take(n)
                .copied()
                .collect(),
            gravity: t.gravity,
        };
        for j in chain.joints.iter_mut().skip(1).step_by(2) {
            *j = j.to_placement();
        }
        let scale = |i: usize| 1.0 / (1.0 + 0.15 * i as f64);
        let per_joint = |f: &dyn Fn(usize) -> f64| (0..n).map(f).collect::<Vec<f64>>();
        let poses: Vec<SensorPose> = (0..n)
            .map(|i| SensorPose::from_position([0.05, 0.15, 0.01 * i as f64], 0.0))
            .collect();
        PlantConfig::for_custom_robot(
            chain,
            plant::RobotParameters {
                initial_q: per_joint(&|i| 0.2 + 0.1 * i as f64),
                stiffness: vec![1e4; n],
                friction_viscous: per_joint(&|i| 14.4 * scale(i)),
                friction_coulomb: per_joint(&|i| 11.6 * scale(i)),
                kp: per_joint(&|i| 3000.0 * scale(i)),
                kd: per_joint(&|i| 120.0 * scale(i)),
                nominal_poses: poses.clone(),
                true_poses: poses,
            },
        )
        .unwrap()
    }

    /// The tables of n joints name joints 1..n and nothing beyond, with the same variables per
    /// joint as the default table; n = 7 is the default table (its XML is the committed one).
    #[test]
    fn tables_of_n_joints_name_joints_one_to_n() {
        let default = &table().0;
        let per_joint = default
            .variables
            .iter()
            .filter(|v| v.name.contains("[7]"))
            .count();
        let global = default.variables.len() - 7 * per_joint;
        assert!(per_joint > 20, "{per_joint}");
        for n in [1, 3, 7, 12] {
            let (i, h) = variables::table_for(n);
            assert_eq!(h.n, n);
            assert_eq!(i.variables.len(), global + n * per_joint, "n = {n}");
            for name in ["q_meas", "K", "tau_ext", "acc_true"] {
                let first = format!("{name}[1]");
                assert!(
                    i.variables.iter().any(|v| v.name.starts_with(&first)),
                    "{first}"
                );
                let last = format!("{name}[{n}]");
                assert!(
                    i.variables.iter().any(|v| v.name.starts_with(&last)),
                    "{last}"
                );
                let beyond = format!("{name}[{}]", n + 1);
                assert!(
                    !i.variables.iter().any(|v| v.name.starts_with(&beyond)),
                    "{beyond}"
                );
            }
            assert!(i.description.starts_with(&format!("{n}-DoF")));
            assert_eq!(h.q_meas.len, n);
            assert_eq!(h.acc[2].len, n);
            // The cached handles are the table's.
            let cached = vars_for(n).unwrap();
            assert_eq!(
                (cached.q_meas, cached.tau_ext, cached.temperature),
                (h.q_meas, h.tau_ext, h.temperature)
            );
        }
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/FlexibleJointArm.xml");
        if let Err(e) = fmi2::check_model_description(&variables::table_for(7).0, &path) {
            panic!("{e}");
        }
        assert_eq!(variables::table_for(7).0.guid(), default.guid());
        assert!(vars_for(0).is_none() && vars_for(13).is_none());
    }

    /// A custom robot's FMU model (its own table and start values, `robot = "custom"`)
    /// integrates as the pure plant of its configuration, and its serialised state continues
    /// identically.
    #[test]
    fn a_custom_robot_model_equals_the_pure_plant() {
        for n in [1, 3, 12] {
            let config = custom_config(n);
            let (i, h) = variables::table_with(&config).unwrap();
            assert_eq!(h.n, n);
            let mut values = i.start_values().clone();
            assert_eq!(
                variables::robot_type().item(values.get_integer(h.robot)),
                Some("custom")
            );
            let mut m = FlexibleJointArm::for_robot(&config.robot).unwrap();
            assert_eq!(m.vars().n, n);
            assert_eq!(
                config_from(&values, m.vars(), m.custom.as_deref()).unwrap(),
                config
            );
            m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
            let mut direct = Plant::new(config.clone()).unwrap();
            let q0 = config.initial_q.clone();
            let mut saved = None;
            for k in 0..40 {
                let mut u = PlantInputs::at_rest(&q0);
                u.tau_ext[n - 1] = 2.0 * (0.1 * k as f64).sin();
                values.set_block(h.tau_ext, u.tau_ext.as_slice());
                m.do_step(&mut values, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                    .unwrap();
                direct.set_inputs(&u).unwrap();
                direct.step(1e-3).unwrap();
                assert_eq!(block(&values, h.q_meas), direct.outputs().q_meas.as_slice());
                assert_eq!(
                    values.get(h.acc[1].at(n - 1)),
                    direct.outputs().acc[n - 1][1]
                );
                if k == 20 {
                    saved = Some((postcard::to_allocvec(&m).unwrap(), values.clone()));
                }
            }
            let (bytes, mut v2) = saved.unwrap();
            let mut restored: FlexibleJointArm = postcard::from_bytes(&bytes).unwrap();
            assert_eq!(restored.vars().n, n);
            let mut again = Plant::new(config.clone()).unwrap();
            for k in 0..40 {
                let mut u = PlantInputs::at_rest(&q0);
                u.tau_ext[n - 1] = 2.0 * (0.1 * k as f64).sin();
                again.set_inputs(&u).unwrap();
                again.step(1e-3).unwrap();
                if k > 20 {
                    v2.set_block(h.tau_ext, u.tau_ext.as_slice());
                    restored
                        .do_step(&mut v2, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                        .unwrap();
                    assert_eq!(block(&v2, h.q_meas), again.outputs().q_meas.as_slice());
                }
            }
        }
    }

    /// A configuration whose robot has another n than the FMU's variables is refused, naming
    /// both; `robot = "custom"` without a custom chain is an unknown robot.
    #[test]
    fn a_robot_of_another_joint_count_is_refused() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        let json = serde_json::to_string(&custom_config(12)).unwrap();
        values.set_string(h.config_json, &json);
        let e = FlexibleJointArm::default()
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert_eq!(
            e.message,
            "the plant configuration of `config_json` describes a robot of 12 joints; this \
             FMU's variables are for 7"
        );
        let (i3, h3) = variables::table_for(3);
        let mut values = i3.start_values().clone();
        values.set_integer(h3.robot, variables::robot_type().value_of("panda").unwrap());
        let e = FlexibleJointArm::with_vars(h3.clone(), None)
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(
            e.message
                .contains("robot of 7 joints; this FMU's variables are for 3"),
            "{}",
            e.message
        );
        let mut values = i.start_values().clone();
        values.set_integer(h.robot, variables::robot_type().value_of("custom").unwrap());
        let e = config_from(&values, h, None).unwrap_err();
        assert!(
            e.message
                .starts_with("parameter `robot`: unknown robot \"custom\""),
            "{}",
            e.message
        );
    }
}
