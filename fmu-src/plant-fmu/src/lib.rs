//! The `FlexibleJointArm` FMU: the [`plant`] crate behind the FMI 2.0 Co-Simulation interface
//! of [`fmi2`]. Parameters map onto [`plant::PlantConfig`]; see `documentation.html`.
#![deny(missing_docs)]
// Per-joint arrays of the plant and value blocks are indexed in parallel.
#![allow(clippy::needless_range_loop)]

pub mod variables;

use fmi2::{Context, Interface, Log, Model, ModelError, StepOutcome, Values};
use kinematics::{RobotPreset, SensorPose, UnknownRobotPreset};
use plant::{
    AxisValues, Damping, Feedforward, Integrator, N, Plant, PlantConfig, PlantInputs, Robot,
    Vector7,
};
use serde::{Deserialize, Serialize};
use variables::{PoseBlock, Vars, table};

/// The model: the plant, built at initialization.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct FlexibleJointArm {
    plant: Option<Plant>,
}

fn pose_array(values: &Values, p: &PoseBlock) -> [SensorPose; N] {
    let d: [f64; N] = values.get_block(p.d);
    let theta: [f64; N] = values.get_block(p.theta);
    let r: [f64; N] = values.get_block(p.r);
    let alpha: [f64; N] = values.get_block(p.alpha);
    std::array::from_fn(|i| SensorPose {
        d: d[i],
        theta: theta[i],
        r: r[i],
        alpha: alpha[i],
    })
}

/// The plant configuration the parameters describe (`config_json` replaces all when given).
// Field by field from the defaults reads like the variables table it mirrors.
#[allow(clippy::field_reassign_with_default)]
pub fn config_from(values: &Values, h: &Vars) -> Result<PlantConfig, ModelError> {
    let json = values.get_string(h.config_json);
    if !json.trim().is_empty() {
        return serde_json::from_str(json).map_err(|e| {
            ModelError::error(format!(
                "parameter `config_json` is not a valid plant configuration: {e}"
            ))
        });
    }
    let mut c = PlantConfig::default();
    let robot: RobotPreset = values
        .get_string(h.robot)
        .parse()
        .map_err(|e: UnknownRobotPreset| ModelError::error(format!("parameter `robot`: {e}")))?;
    c.robot = Robot::Preset(robot);
    c.seed = values.get_integer(h.seed) as u32 as u64;
    c.internal_step = values.get(h.internal_step);
    c.integrator = match values.get_string(h.integrator) {
        "velocity_verlet" => Integrator::VelocityVerlet,
        "symplectic_euler" => Integrator::SymplecticEuler,
        "rk4" => Integrator::Rk4,
        other => {
            return Err(ModelError::error(format!(
                "parameter `integrator` = \"{other}\" is not one of velocity_verlet | symplectic_euler | rk4"
            )));
        }
    };
    c.initial_q = values.get_block(h.initial_q);
    c.joint.stiffness = values.get_block(h.stiffness);
    c.joint.damping = Damping::ModalRatio {
        zeta: values.get(h.damping_ratio),
    };
    c.friction.enabled = values.get_boolean(h.friction_enabled);
    c.friction.viscous = values.get_block(h.friction_viscous);
    c.friction.coulomb = values.get_block(h.friction_coulomb);
    c.controller.enabled = values.get_boolean(h.controller_enabled);
    c.controller.kp = values.get_block(h.kp);
    c.controller.kd = values.get_block(h.kd);
    c.controller.feedforward = match values.get_string(h.feedforward) {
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
            for i in 0..N {
                values.set(block.at(i), o.acc[i][axis]);
            }
        }
        values.set_block(h.q, o.q.as_slice());
        values.set_block(h.qd, o.qd.as_slice());
        values.set_block(h.qdd, o.qdd.as_slice());
        values.set(h.temperature, o.temperature);
    }

    fn read_inputs(values: &Values, h: &Vars) -> PlantInputs {
        let v = |b| Vector7::from(values.get_block::<N>(b));
        PlantInputs {
            q_d: v(h.q_d),
            qd_d: v(h.qd_d),
            qdd_d: v(h.qdd_d),
            tau_ext: v(h.tau_ext),
        }
    }
}

impl Model for FlexibleJointArm {
    fn interface(_: &Context) -> Result<&'static Interface, ModelError> {
        Ok(&table().0)
    }

    fn instantiate(_ctx: &Context) -> Result<Self, ModelError> {
        Ok(Self::default())
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let h = &table().1;
        let mut config = config_from(values, h)?;
        config.start_time = start_time;
        let from_json = !values.get_string(h.config_json).trim().is_empty();
        let mut plant = Plant::new(config).map_err(|e| config_error(e, from_json))?;
        plant
            .set_inputs(&Self::read_inputs(values, h))
            .map_err(plant_error)?;
        let bias = plant.truth().bias;
        for (axis, block) in h.true_bias.iter().enumerate() {
            for i in 0..N {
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
        let h = &table().1;
        let Some(plant) = self.plant.as_mut() else {
            return Err(ModelError::error("the plant is not initialized"));
        };
        plant
            .set_inputs(&Self::read_inputs(values, h))
            .map_err(plant_error)?;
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
        let c = config_from(i.start_values(), h).unwrap();
        assert_eq!(c, PlantConfig::default());
    }

    /// `robot` selects the preset's chain; an unknown name is refused with the valid ones.
    #[test]
    fn robot_names_a_preset() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_string(h.robot, "panda");
        let c = config_from(&values, h).unwrap();
        assert_eq!(c.robot.chain(), kinematics::presets::panda());
        values.set_string(h.robot, "lwr4");
        let e = config_from(&values, h).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot`: unknown robot \"lwr4\" (expected one of: table_one, panda)"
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
        let q: [f64; N] = values.get_block(h.q_meas);
        assert_eq!(q.as_slice(), direct.outputs().q_meas.as_slice());
        assert_eq!(values.get(h.acc[2].at(3)), direct.outputs().acc[3][2]);
    }
}
