//! The `JointTrajectory` FMU: reference motions ([`trajectory`]) behind the FMI 2.0
//! Co-Simulation interface of [`fmi2`].
#![deny(missing_docs)]

pub mod variables;

use fmi2::{Context, Interface, Log, Model, ModelError, StepOutcome, Values};
use kinematics::{RobotPreset, UnknownRobotPreset};
use serde::{Deserialize, Serialize};
use trajectory::{
    CalibrationConfig, Hold, MinimumJerkConfig, MultiSineConfig, Reference, Trajectory,
    TrajectoryConfig,
};
use variables::{Vars, table};

/// The model: the validated trajectory, built at initialization.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct JointTrajectory {
    trajectory: Option<Trajectory>,
}

fn count(name: &str, v: i32) -> Result<usize, ModelError> {
    usize::try_from(v)
        .map_err(|_| ModelError::error(format!("parameter `{name}` = {v} must be ≥ 0")))
}

/// The trajectory crate's configuration paths → this FMU's variable names (for messages).
const NAMES: &[(&str, &str)] = &[
    ("multi_sine.home", "home[{i}]"),
    ("multi_sine.f_min_hz", "multisine.f_min"),
    ("multi_sine.f_max_hz", "multisine.f_max"),
    ("multi_sine.sines_per_joint", "multisine.sines_per_joint"),
    ("multi_sine.margin", "multisine.margin"),
    ("multi_sine.ramp_duration", "multisine.ramp_duration"),
    ("calibration.home", "home[{i}]"),
    ("calibration.amplitude", "calibration.amplitude[{i}]"),
    (
        "calibration.quarter_move_duration",
        "calibration.move_duration",
    ),
    ("hold.q", "home[{i}]"),
];

/// The trajectory configuration the parameters describe.
pub fn config_from(values: &Values, h: &Vars) -> Result<TrajectoryConfig, ModelError> {
    let json = values.get_string(h.config_json);
    if !json.trim().is_empty() {
        return serde_json::from_str(json).map_err(|e| {
            ModelError::error(format!(
                "parameter `config_json` is not a valid trajectory configuration: {e}"
            ))
        });
    }
    let home: [f64; trajectory::N] = values.get_block(h.home);
    let robot: RobotPreset = values
        .get_string(h.robot)
        .parse()
        .map_err(|e: UnknownRobotPreset| ModelError::error(format!("parameter `robot`: {e}")))?;
    let limits = robot.joint_limits();
    Ok(match values.get_string(h.mode) {
        "multisine" => TrajectoryConfig::MultiSine(MultiSineConfig {
            home,
            seed: values.get_integer(h.seed) as u32 as u64,
            sines_per_joint: count(
                "multisine.sines_per_joint",
                values.get_integer(h.sines_per_joint),
            )?,
            f_min_hz: values.get(h.f_min),
            f_max_hz: values.get(h.f_max),
            margin: values.get(h.margin),
            ramp_duration: values.get(h.ramp_duration),
            limits,
            ..MultiSineConfig::default()
        }),
        "min_jerk" => TrajectoryConfig::MinimumJerk(MinimumJerkConfig {
            limits: Some(limits),
            ..MinimumJerkConfig::default()
        }),
        "calibration" => TrajectoryConfig::Calibration(CalibrationConfig {
            home,
            amplitude: values.get_block(h.cal_amplitude),
            quarter_move_duration: values.get(h.cal_move_duration),
            still_duration: values.get(h.cal_still_duration),
            cycles: count("calibration.cycles", values.get_integer(h.cal_cycles))?,
            limits,
            ..CalibrationConfig::default()
        }),
        "hold" => TrajectoryConfig::Hold(Hold { q: home }),
        other => {
            return Err(ModelError::error(format!(
                "parameter `mode` = \"{other}\" is not one of multisine | min_jerk | calibration | hold"
            )));
        }
    })
}

impl JointTrajectory {
    fn write(&self, values: &mut Values, t: f64) -> Result<(), ModelError> {
        let h = &table().1;
        let Some(tr) = &self.trajectory else {
            return Err(ModelError::error("the trajectory is not initialized"));
        };
        let r: Reference = tr.sample(t).map_err(|e| ModelError::error(e.to_string()))?;
        values.set_block(h.q_d, &r.q);
        values.set_block(h.qd_d, &r.qd);
        values.set_block(h.qdd_d, &r.qdd);
        let excited = match tr {
            Trajectory::Calibration(c) => c.excited_joint(t).map_or(0, |j| j as i32 + 1),
            _ => 0,
        };
        values.set_integer(h.excited_joint, excited);
        Ok(())
    }
}

impl Model for JointTrajectory {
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
        let config = config_from(values, h)?;
        let from_json = !values.get_string(h.config_json).trim().is_empty();
        let tr = Trajectory::new(config).map_err(|e| {
            let text = e.to_string();
            ModelError::error(if from_json {
                text
            } else {
                fmi2::naming::rename(&text, NAMES)
            })
        })?;
        values.set(h.duration, tr.duration().unwrap_or(0.0));
        self.trajectory = Some(tr);
        self.write(values, start_time)
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _log: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError> {
        self.write(values, t + h)?;
        Ok(StepOutcome::Completed)
    }
}

fmi2::export_fmu!(JointTrajectory);

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn model_description_is_fresh() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/JointTrajectory.xml");
        if let Err(e) = fmi2::check_model_description(&table().0, &path) {
            panic!("{e}");
        }
    }

    #[test]
    fn outputs_follow_the_pure_trajectory() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        let mut m = JointTrajectory::instantiate(&Context::default()).unwrap();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        m.do_step(&mut values, 0.0, 1.5, &mut fmi2::NoLog).unwrap();
        let direct = Trajectory::new(TrajectoryConfig::default())
            .unwrap()
            .sample(1.5)
            .unwrap();
        let q: [f64; 7] = values.get_block(h.q_d);
        assert_eq!(q, direct.q);
    }

    /// `robot` selects the preset's joint limits; an unknown name is refused with the valid
    /// ones.
    #[test]
    fn robot_names_a_preset() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_string(h.robot, "panda");
        let TrajectoryConfig::MultiSine(c) = config_from(&values, h).unwrap() else {
            panic!("the default mode is multisine");
        };
        assert_eq!(c.limits, kinematics::presets::joint_limits_panda());
        values.set_string(h.robot, "");
        let e = config_from(&values, h).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot`: unknown robot \"\" (expected one of: table_one, panda)"
        );
    }

    #[test]
    fn bad_parameters_are_named() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_string(h.mode, "zigzag");
        let mut m = JointTrajectory::default();
        let e = m
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("`mode`"), "{}", e.message);
        let mut values = i.start_values().clone();
        values.set(h.f_max, -1.0);
        let e = m
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("multisine.f_max"), "{}", e.message);
    }

    #[test]
    fn calibration_mode_reports_the_excited_joint() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_string(h.mode, "calibration");
        let mut m = JointTrajectory::default();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let d = values.get(h.duration);
        assert!(d > 0.0);
        m.do_step(&mut values, 0.0, d / 14.0, &mut fmi2::NoLog)
            .unwrap();
        assert_eq!(values.get_integer(h.excited_joint), 1);
    }
}
