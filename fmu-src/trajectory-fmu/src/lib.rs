//! The `JointTrajectory` FMU: reference motions ([`trajectory`]) behind the FMI 2.0
//! Co-Simulation interface of [`fmi2`].
#![deny(missing_docs)]

pub mod packed;
pub mod variables;

use fmi2::{Context, Interface, Log, Model, ModelError, RealBlock, StepOutcome, Values};
use kinematics::{RobotPreset, UnknownRobotPreset};
use serde::{Deserialize, Serialize};
use trajectory::{
    CalibrationConfig, Hold, JointLimits, MinimumJerkConfig, MultiSineConfig, Reference,
    Trajectory, TrajectoryConfig,
};
use variables::{Robot, Vars, table};

/// The model: the robot it is made for, its variables table's handles, and the validated
/// trajectory, built at initialization, with the buffer it is sampled into.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct JointTrajectory {
    robot: Robot,
    vars: Vars,
    trajectory: Option<Trajectory>,
    reference: Reference,
}

impl Default for JointTrajectory {
    /// For the default robot ([`Robot::table_one`]) with [`table`]'s handles.
    fn default() -> Self {
        Self {
            robot: Robot::table_one(),
            vars: table().1.clone(),
            trajectory: None,
            reference: Reference::zeros(7),
        }
    }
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

/// A block's values (n Reals).
fn block(values: &Values, b: RealBlock) -> Vec<f64> {
    values.real[b.first..b.first + b.len].to_vec()
}

/// A preset's limits as the trajectory takes them.
fn preset_limits(preset: RobotPreset) -> JointLimits {
    let l = preset.joint_limits();
    JointLimits {
        q_min: l.q_min.to_vec(),
        q_max: l.q_max.to_vec(),
        qd_max: l.qd_max.to_vec(),
        qdd_max: l.qdd_max.to_vec(),
        qddd_max: Some(l.qddd_max.to_vec()),
    }
}

impl JointTrajectory {
    /// A model for `robot` working with the handles `vars` of its table
    /// ([`variables::table_for`]`(&robot)`).
    ///
    /// # Errors
    /// The robot's setup is unusable ([`trajectory::TrajectorySetup::check`]), or `vars` is of
    /// another joint count.
    pub fn new(robot: Robot, vars: Vars) -> Result<Self, ModelError> {
        robot
            .setup
            .check()
            .map_err(|e| ModelError::error(format!("robot `{}`: {e}", robot.name)))?;
        let n = robot.setup.n();
        if vars.n() != n {
            return Err(ModelError::error(format!(
                "robot `{}` has {n} joints, the variables table {}",
                robot.name,
                vars.n()
            )));
        }
        Ok(Self {
            robot,
            vars,
            trajectory: None,
            reference: Reference::zeros(n),
        })
    }

    /// The robot the model is made for.
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The joint limits the parameter `robot` names: the model's own robot's, or a preset's
    /// of the same joint count.
    fn limits(&self, name: &str) -> Result<JointLimits, ModelError> {
        if name == variables::CUSTOM_ROBOT || name == self.robot.name {
            return Ok(self.robot.setup.limits.clone());
        }
        let preset: RobotPreset = name.parse().map_err(|e: UnknownRobotPreset| {
            let also = if self.robot.name.parse::<RobotPreset>().is_ok() {
                String::new()
            } else {
                format!(", or this FMU's robot {:?}", self.robot.name)
            };
            ModelError::error(format!("parameter `robot`: {e}{also}"))
        })?;
        let limits = preset_limits(preset);
        if limits.n() != self.robot.setup.n() {
            return Err(ModelError::error(format!(
                "parameter `robot` = \"{name}\": a robot of {} joints, this FMU's has {}",
                limits.n(),
                self.robot.setup.n()
            )));
        }
        Ok(limits)
    }

    /// The trajectory configuration the parameters describe.
    ///
    /// # Errors
    /// A parameter out of its domain (`mode`, `robot`, a negative count, an invalid
    /// `config_json`), named.
    pub fn config_from(&self, values: &Values) -> Result<TrajectoryConfig, ModelError> {
        let h = &self.vars;
        let setup = &self.robot.setup;
        let json = values.get_string(h.config_json);
        if !json.trim().is_empty() {
            return serde_json::from_str(json).map_err(|e| {
                ModelError::error(format!(
                    "parameter `config_json` is not a valid trajectory configuration: {e}"
                ))
            });
        }
        let home = block(values, h.home);
        let robot = variables::robot_type().parameter_item("robot", values.get_integer(h.robot))?;
        let limits = self.limits(robot)?;
        let mode = variables::mode_type().parameter_item("mode", values.get_integer(h.mode))?;
        Ok(match mode {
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
                ..MultiSineConfig::for_setup(setup)
            }),
            "min_jerk" => TrajectoryConfig::MinimumJerk(MinimumJerkConfig {
                limits: Some(limits),
                ..MinimumJerkConfig::for_setup(setup)
            }),
            "calibration" => TrajectoryConfig::Calibration(CalibrationConfig {
                home,
                amplitude: block(values, h.cal_amplitude),
                quarter_move_duration: values.get(h.cal_move_duration),
                still_duration: values.get(h.cal_still_duration),
                cycles: count("calibration.cycles", values.get_integer(h.cal_cycles))?,
                limits,
                ..CalibrationConfig::for_setup(setup)
            }),
            "hold" => TrajectoryConfig::Hold(Hold { q: home }),
            other => {
                return Err(ModelError::error(format!(
                    "parameter `mode` = \"{other}\" is not one of multisine | min_jerk | calibration | hold"
                )));
            }
        })
    }

    /// Samples the trajectory at `t` into the outputs (allocates nothing).
    fn write(&mut self, values: &mut Values, t: f64) -> Result<(), ModelError> {
        let h = &self.vars;
        let Some(tr) = &self.trajectory else {
            return Err(ModelError::error("the trajectory is not initialized"));
        };
        let r = &mut self.reference;
        tr.sample(t, r)
            .map_err(|e| ModelError::error(e.to_string()))?;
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
    fn interface(ctx: &Context) -> Result<&'static Interface, ModelError> {
        Ok(match packed::packed(ctx)? {
            Some(p) => &p.interface,
            None => &table().0,
        })
    }

    fn instantiate(ctx: &Context) -> Result<Self, ModelError> {
        match packed::packed(ctx)? {
            Some(p) => Self::new(p.robot.clone(), p.vars.clone()),
            None => Ok(Self::default()),
        }
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let config = self.config_from(values)?;
        let h = &self.vars;
        let from_json = !values.get_string(h.config_json).trim().is_empty();
        let tr = Trajectory::new(config).map_err(|e| {
            let text = e.to_string();
            ModelError::error(if from_json {
                text
            } else {
                fmi2::naming::rename(&text, NAMES)
            })
        })?;
        let n = self.robot.setup.n();
        if tr.n() != n {
            return Err(ModelError::error(format!(
                "parameter `config_json`: a trajectory of {} joints, this FMU's robot has {n}",
                tr.n()
            )));
        }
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
    use trajectory::TrajectorySetup;
    use variables::table_for;

    #[test]
    fn model_description_is_fresh() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/JointTrajectory.xml");
        if let Err(e) = fmi2::check_model_description(&table().0, &path) {
            panic!("{e}");
        }
        // The table for the default robot, built anew, is the same.
        let (i, _) = table_for(&Robot::table_one()).unwrap();
        if let Err(e) = fmi2::check_model_description(&i, &path) {
            panic!("{e}");
        }
    }

    /// The trajectory crate's copy of the Table I limits is the kinematics preset's.
    #[test]
    fn table_one_limits_are_the_presets() {
        let ours = JointLimits::table_one();
        let preset = kinematics::presets::joint_limits_table_one();
        assert_eq!(ours.q_min, preset.q_min);
        assert_eq!(ours.q_max, preset.q_max);
        assert_eq!(ours.qd_max, preset.qd_max);
        assert_eq!(ours.qdd_max, preset.qdd_max);
        assert_eq!(ours.qddd_max.as_deref(), Some(&preset.qddd_max[..]));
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
            .reference(1.5)
            .unwrap();
        assert_eq!(block(&values, h.q_d), direct.q);
        assert_eq!(block(&values, h.qdd_d), direct.qdd);
    }

    /// `robot` selects the preset's joint limits; an unknown name is refused with the valid
    /// ones.
    #[test]
    fn robot_names_a_preset() {
        let (i, h) = table();
        let m = JointTrajectory::default();
        let mut values = i.start_values().clone();
        values.set_integer(h.robot, variables::robot_type().value_of("panda").unwrap());
        let TrajectoryConfig::MultiSine(c) = m.config_from(&values).unwrap() else {
            panic!("the default mode is multisine");
        };
        let panda = kinematics::presets::joint_limits_panda();
        assert_eq!(c.limits.q_min, panda.q_min);
        assert_eq!(c.limits.q_max, panda.q_max);
        assert_eq!(c.limits.qdd_max, panda.qdd_max);
        values.set_integer(h.robot, 0);
        let e = m.config_from(&values).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot` = 0 is not an item of TrajectoryRobot (1 table_one, 2 panda, 3 custom)"
        );
        // `custom` is the FMU's own robot (here the default's, table_one).
        values.set_integer(h.robot, variables::robot_type().value_of("custom").unwrap());
        let TrajectoryConfig::MultiSine(c) = m.config_from(&values).unwrap() else {
            panic!("the default mode is multisine");
        };
        assert_eq!(
            c.limits.q_max,
            kinematics::presets::joint_limits_table_one().q_max
        );
    }

    #[test]
    fn bad_parameters_are_named() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_integer(h.mode, 5);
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
        let mut values = i.start_values().clone();
        values.set(h.cal_amplitude.at(3), 2.0);
        values.set_integer(
            h.mode,
            variables::mode_type().value_of("calibration").unwrap(),
        );
        let e = m
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("joint 4"), "{}", e.message);
    }

    #[test]
    fn calibration_mode_reports_the_excited_joint() {
        let (i, h) = table();
        let mut values = i.start_values().clone();
        values.set_integer(
            h.mode,
            variables::mode_type().value_of("calibration").unwrap(),
        );
        let mut m = JointTrajectory::default();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let d = values.get(h.duration);
        assert!(d > 0.0);
        m.do_step(&mut values, 0.0, d / 14.0, &mut fmi2::NoLog)
            .unwrap();
        assert_eq!(values.get_integer(h.excited_joint), 1);
    }

    /// A robot of 3 joints: joint 1 bounded, joint 2 continuous, joint 3 bounded.
    fn three_joints() -> Robot {
        let limits = JointLimits {
            q_min: vec![-1.0, f64::NEG_INFINITY, 0.0],
            q_max: vec![2.0, f64::INFINITY, 1.5],
            qd_max: vec![1.5, 2.0, 2.5],
            qdd_max: vec![8.0, 12.0, 6.0],
            qddd_max: None,
        };
        Robot {
            name: "three".into(),
            setup: TrajectorySetup::from_limits(limits).unwrap(),
        }
    }

    #[test]
    fn table_for_three_joints() {
        let robot = three_joints();
        let (i, h) = table_for(&robot).unwrap();
        assert_eq!(h.n(), 3);
        for name in [
            "home[3]",
            "calibration.amplitude[3]",
            "q_d[3]",
            "qd_d[3]",
            "qdd_d[3]",
        ] {
            assert!(i.by_name(name).is_some(), "{name}");
        }
        for name in ["home[4]", "calibration.amplitude[4]", "q_d[4]", "qdd_d[4]"] {
            assert!(i.by_name(name).is_none(), "{name}");
        }
        let v = i.start_values();
        assert_eq!(block(v, h.home), robot.setup.home);
        assert_eq!(block(v, h.cal_amplitude), robot.setup.calibration_amplitude);
        assert_eq!(
            variables::robot_type().item(v.get_integer(h.robot)),
            Some("custom")
        );
        assert!(
            i.description
                .starts_with("Reference motions for a 3-joint arm")
        );
        assert_ne!(i.guid(), table().0.guid());
        // A setup of the wrong shape is refused, naming the field.
        let mut bad = robot.clone();
        bad.setup.excursion.pop();
        let e = table_for(&bad).unwrap_err();
        assert!(e.to_string().contains("setup.excursion"), "{e}");
        // A model needs its own table's handles.
        let e = JointTrajectory::new(robot, table().1.clone()).unwrap_err();
        assert!(e.message.contains("3 joints"), "{}", e.message);
    }

    #[test]
    fn a_three_joint_model_runs_every_mode() {
        let robot = three_joints();
        let (i, h) = table_for(&robot).unwrap();
        let setup = robot.setup.clone();
        let mut m = JointTrajectory::new(robot, h.clone()).unwrap();
        // Multi-sine (the default mode) about the setup's home, as the pure trajectory.
        let mut values = i.start_values().clone();
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        m.do_step(&mut values, 0.0, 2.5, &mut fmi2::NoLog).unwrap();
        let direct = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::for_setup(
            &setup,
        )))
        .unwrap()
        .reference(2.5)
        .unwrap();
        assert_eq!(block(&values, h.q_d), direct.q);
        assert_eq!(block(&values, h.qd_d), direct.qd);
        // A saved state carries the robot and the handles.
        let mut bytes = Vec::new();
        fmi2::saved::encode(i.guid(), &m, &mut bytes).unwrap();
        let mut back: JointTrajectory = fmi2::saved::decode(i.guid(), &bytes).unwrap();
        assert_eq!(back.robot(), m.robot());
        let mut other = values.clone();
        m.do_step(&mut values, 2.5, 0.1, &mut fmi2::NoLog).unwrap();
        back.do_step(&mut other, 2.5, 0.1, &mut fmi2::NoLog)
            .unwrap();
        assert_eq!(values, other);
        // Calibration: 3 windows, the last joint excited in the last.
        let mut values = i.start_values().clone();
        values.set_integer(
            h.mode,
            variables::mode_type().value_of("calibration").unwrap(),
        );
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let d = values.get(h.duration);
        assert!((d - 75.0).abs() < 1e-9, "{d}");
        m.do_step(&mut values, 0.0, d * 5.0 / 6.0, &mut fmi2::NoLog)
            .unwrap();
        assert_eq!(values.get_integer(h.excited_joint), 3);
        // Minimum-jerk and hold end at home.
        for mode in ["min_jerk", "hold"] {
            let mut values = i.start_values().clone();
            values.set_integer(h.mode, variables::mode_type().value_of(mode).unwrap());
            m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
            let d = values.get(h.duration);
            m.do_step(&mut values, 0.0, d + 1.0, &mut fmi2::NoLog)
                .unwrap();
            assert_eq!(block(&values, h.q_d), setup.home, "{mode}");
        }
        // A preset of another joint count and a configuration of another are refused.
        let mut values = i.start_values().clone();
        values.set_integer(h.robot, variables::robot_type().value_of("panda").unwrap());
        let e = m
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot` = \"panda\": a robot of 7 joints, this FMU's has 3"
        );
        let mut values = i.start_values().clone();
        values.set_integer(h.robot, variables::robot_type().value_of("custom").unwrap());
        m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
        let mut values = i.start_values().clone();
        values.set_string(h.config_json, r#"{"hold": {"q": [0.0, 0.0]}}"#);
        let e = m
            .initialize(&mut values, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("2 joints"), "{}", e.message);
    }
}
