//! The `JointStateEstimator` FMU: the [`estimator`] crate behind the FMI 2.0 Co-Simulation
//! interface of [`fmi2`]. See `documentation.html` for the behaviour and the bad-input policy.
#![deny(missing_docs)]
// Per-joint arrays of the estimate and value blocks are indexed in parallel.
#![allow(clippy::needless_range_loop)]

pub mod calibration_mode;
pub mod variables;

use estimator::calibration::CalibrationFile;
use estimator::{
    ChainSpec, EstimatorConfig, EstimatorKind, InitialStd, JointFlags, JointStateEstimator,
    Measurement,
};
use fmi2::{Context, Interface, Level, Log, Model, ModelError, StepOutcome, Values};
use kinematics::{RobotPreset, SensorPose, UnknownRobotPreset};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use variables::{N, Vars, table};

/// The model: the estimator, built at initialization.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Estimator {
    est: Option<JointStateEstimator>,
    resource_dir: Option<PathBuf>,
    calibration: Option<calibration_mode::CalibrationRun>,
}

fn read_calibration(path: &Path) -> Result<CalibrationFile, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelError::error(format!(
            "parameter `calibration_file`: cannot read {}: {e}",
            path.display()
        ))
    })?;
    CalibrationFile::from_json(&text).map_err(|e| {
        ModelError::error(format!(
            "parameter `calibration_file`: {}: {e}",
            path.display()
        ))
    })
}

/// The estimator crate's configuration paths → this FMU's variable names (for messages).
const NAMES: &[(&str, &str)] = &[
    ("sensor_poses.d", "acc_pose[{i}].d"),
    ("sensor_poses.theta", "acc_pose[{i}].theta"),
    ("sensor_poses.r", "acc_pose[{i}].r"),
    ("sensor_poses.alpha", "acc_pose[{i}].alpha"),
    ("sensor_biases", "acc_bias[{i}]"),
    ("butterworth_velocity_cutoff", "butterworth.velocity_cutoff"),
    (
        "butterworth_acceleration_cutoff",
        "butterworth.acceleration_cutoff",
    ),
    ("chain.dh.a", "robot (DH a of joint {i})"),
    ("chain.dh.alpha", "robot (DH α of joint {i})"),
    ("chain.dh.d", "robot (DH d of joint {i})"),
    ("chain.dh.theta_offset", "robot (DH θ offset of joint {i})"),
];

/// The estimator configuration the parameters describe.
pub fn config_from(values: &Values, h: &Vars) -> Result<EstimatorConfig, ModelError> {
    let json = values.get_string(h.config_json);
    if !json.trim().is_empty() {
        return serde_json::from_str(json).map_err(|e| {
            ModelError::error(format!(
                "parameter `config_json` is not a valid estimator configuration: {e}"
            ))
        });
    }
    let name = values.get_string(h.estimator);
    let kind: EstimatorKind = name.parse().map_err(|e: estimator::ParseNameError| {
        ModelError::error(format!("parameter `estimator`: {e}"))
    })?;
    let mut c = EstimatorConfig::with_kind(kind);
    let robot: RobotPreset = values
        .get_string(h.robot)
        .parse()
        .map_err(|e: UnknownRobotPreset| ModelError::error(format!("parameter `robot`: {e}")))?;
    c.chain = ChainSpec::Preset(robot);
    let d: [f64; N] = values.get_block(h.pose.d);
    let theta: [f64; N] = values.get_block(h.pose.theta);
    let r: [f64; N] = values.get_block(h.pose.r);
    let alpha: [f64; N] = values.get_block(h.pose.alpha);
    c.sensor_poses = std::array::from_fn(|i| SensorPose {
        d: d[i],
        theta: theta[i],
        r: r[i],
        alpha: alpha[i],
    });
    let [bx, by, bz] = h.bias.map(|b| values.get_block::<N>(b));
    c.sensor_biases = std::array::from_fn(|i| Vector3::new(bx[i], by[i], bz[i]));
    c.sigma_q = values.get(h.sigma_q);
    c.sigma_a = values.get(h.sigma_a);
    c.encoder_lag = values.get(h.encoder_lag);
    c.snap_density = values.get(h.snap_density);
    c.kf_snap_density = values.get(h.kf_snap_density);
    c.bias_random_walk_density = values.get(h.bias_random_walk_density);
    c.bias_states = values.get_boolean(h.bias_states);
    c.initial_std = InitialStd {
        q: values.get(h.initial_std_q),
        qd: values.get(h.initial_std_qd),
        qdd: values.get(h.initial_std_qdd),
        qddd: values.get(h.initial_std_qddd),
        bias: values.get(h.initial_std_bias),
    };
    c.butterworth_velocity_cutoff = values.get(h.butterworth_velocity_cutoff);
    c.butterworth_acceleration_cutoff = values.get(h.butterworth_acceleration_cutoff);
    Ok(c)
}

/// The configuration the estimator runs with: [`config_from`] the parameters, then the
/// sensors of `calibration_file` (when given) in place of `acc_pose[i].*`, `acc_bias[i].*`.
pub fn configured(values: &Values, h: &Vars) -> Result<EstimatorConfig, ModelError> {
    let mut config = config_from(values, h)?;
    let file = values.get_string(h.calibration_file);
    if !file.trim().is_empty() {
        let cal = read_calibration(Path::new(file.trim()))?;
        for s in &cal.sensors {
            config.sensor_poses[s.link - 1] = s.pose;
            config.sensor_biases[s.link - 1] = Vector3::from(s.bias);
        }
    }
    Ok(config)
}

impl Estimator {
    fn measurement(values: &Values, h: &Vars) -> Measurement {
        let [x, y, z] = h.acc.map(|b| values.get_block::<N>(b));
        Measurement {
            q_meas: values.get_block(h.q_meas),
            acc: std::array::from_fn(|i| Vector3::new(x[i], y[i], z[i])),
        }
    }

    fn write(e: &estimator::Estimate, values: &mut Values, h: &Vars) {
        values.set_block(h.q_hat, &e.q);
        values.set_block(h.qd_hat, &e.qd);
        values.set_block(h.qdd_hat, &e.qdd);
        values.set_block(h.q_std, &e.q_std);
        values.set_block(h.qd_std, &e.qd_std);
        values.set_block(h.qdd_std, &e.qdd_std);
        for (axis, block) in h.bias_hat.iter().enumerate() {
            for i in 0..N {
                values.set(block.at(i), e.bias[i][axis]);
            }
        }
        let c = &e.counters;
        let skipped: u64 = c.encoder_invalid.iter().chain(&c.accel_invalid).sum();
        let resets: u32 = c.divergence_resets.iter().chain(&c.numeric_resets).sum();
        values.set_integer(h.skipped_updates, skipped.min(i32::MAX as u64) as i32);
        values.set_integer(h.resets, resets.min(i32::MAX as u32) as i32);
    }
}

fn log_flags(e: &estimator::Estimate, t: f64, log: &mut dyn Log) -> bool {
    let mut warned = false;
    for (i, f) in e.flags.iter().enumerate() {
        let j = i + 1;
        let mut warn = |msg: String| {
            warned = true;
            log.log(Level::Warning, &msg);
        };
        if f.contains(JointFlags::ENCODER_STREAK_START) {
            warn(format!(
                "t = {t}: q_meas[{j}] is not finite; its update is skipped until a finite value arrives"
            ));
        }
        if f.contains(JointFlags::ACCEL_STREAK_START) {
            warn(format!(
                "t = {t}: acc[{j}] is not finite; its update is skipped until a finite value arrives"
            ));
        }
        if f.contains(JointFlags::DIVERGENCE_RESET) {
            warn(format!(
                "t = {t}: joint {j} filter diverged (innovation test); re-initialised from the measurement"
            ));
        }
        if f.contains(JointFlags::NUMERIC_RESET) {
            warn(format!(
                "t = {t}: joint {j} filter produced a non-finite value; re-initialised"
            ));
        }
        if log.info_enabled() {
            if f.contains(JointFlags::ENCODER_STREAK_END) {
                log.log(
                    Level::Info,
                    &format!("t = {t}: q_meas[{j}] is finite again"),
                );
            }
            if f.contains(JointFlags::ACCEL_STREAK_END) {
                log.log(Level::Info, &format!("t = {t}: acc[{j}] is finite again"));
            }
        }
    }
    warned
}

impl Model for Estimator {
    fn interface() -> &'static Interface {
        &table().0
    }

    fn instantiate(ctx: &Context) -> Result<Self, ModelError> {
        Ok(Self {
            est: None,
            resource_dir: ctx.resource_dir.clone(),
            calibration: None,
        })
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        _start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let h = &table().1;
        let config = configured(values, h)?;
        if log.info_enabled() && !values.get_string(h.calibration_file).trim().is_empty() {
            let file = values.get_string(h.calibration_file);
            log.log(Level::Info, &format!("calibration applied from {file}"));
        }
        self.calibration = match values.get_string(h.mode) {
            "estimate" => None,
            "calibrate" => {
                let mut chain = kinematics::presets::table_one();
                chain.joints = config
                    .chain
                    .joints()
                    .map(kinematics::JointFrame::Dh)
                    .to_vec();
                chain.gravity = config.gravity;
                let nominal = std::array::from_fn(|i| estimator::calibration::SensorParameters {
                    pose: config.sensor_poses[i],
                    bias: config.sensor_biases[i],
                });
                let run = calibration_mode::CalibrationRun::new(
                    chain,
                    calibration_mode::Method::parse(values.get_string(h.calibration_method))?,
                    nominal,
                    values.get(h.calibration_sensor_cutoff),
                    values.get_string(h.calibration_output_file),
                )?;
                run.write_outputs(values, h);
                Some(run)
            }
            other => {
                return Err(ModelError::error(format!(
                    "parameter `mode` = \"{other}\" is not one of estimate | calibrate"
                )));
            }
        };
        if self.calibration.is_none() {
            // Outputs of the calibration mode are defined in every mode: nominal, not solved.
            let nominal = std::array::from_fn(|i| estimator::calibration::SensorParameters {
                pose: config.sensor_poses[i],
                bias: config.sensor_biases[i],
            });
            calibration_mode::CalibrationRun::new(
                kinematics::presets::table_one(),
                calibration_mode::Method::Tracked,
                nominal,
                0.0,
                "",
            )?
            .write_outputs(values, h);
        }
        let est = JointStateEstimator::new(config).map_err(|e| {
            let text = e.to_string();
            let text = if values.get_string(h.config_json).trim().is_empty() {
                fmi2::naming::rename(&text, NAMES)
            } else {
                text
            };
            ModelError::error(format!("invalid parameter: {text}"))
        })?;
        // Initial outputs: the measured positions, at rest, until the first step.
        let mut e = *est.estimate();
        e.q = values.get_block(h.q_meas);
        Self::write(&e, values, h);
        self.est = Some(est);
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        dt: f64,
        log: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError> {
        let h = &table().1;
        let m = Self::measurement(values, h);
        let Some(est) = self.est.as_mut() else {
            return Err(ModelError::error("the estimator is not initialized"));
        };
        let e = est.step(dt, &m);
        let warned = log_flags(e, t + dt, log);
        Self::write(e, values, h);
        if let Some(run) = self.calibration.as_mut() {
            run.step(values, h, t + dt, dt, &m.acc, log)?;
        }
        Ok(if warned {
            StepOutcome::CompletedWithWarning
        } else {
            StepOutcome::Completed
        })
    }

    fn terminate(&mut self, values: &mut Values, log: &mut dyn Log) -> Result<(), ModelError> {
        if let Some(run) = self.calibration.as_mut() {
            run.finish(values, &table().1, f64::NAN, log);
        }
        Ok(())
    }
}

fmi2::export_fmu!(Estimator);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_description_is_fresh() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../modelDescription/JointStateEstimator.xml");
        if let Err(e) = fmi2::check_model_description(&table().0, &path) {
            panic!("{e}");
        }
    }

    #[test]
    fn default_poses_are_the_plant_nominal_ones() {
        let (i, h) = table();
        let c = config_from(i.start_values(), h).unwrap();
        assert_eq!(c.sensor_poses, plant::default_nominal_poses());
        assert_eq!(c.kind, EstimatorKind::Ekf);
    }

    /// `robot` selects the preset's DH joints; an unknown name is refused with the valid ones.
    #[test]
    fn robot_names_a_preset() {
        let (i, h) = table();
        let mut v = i.start_values().clone();
        v.set_string(h.robot, "panda");
        let c = config_from(&v, h).unwrap();
        assert_eq!(c.chain.joints(), kinematics::RobotPreset::Panda.dh_joints());
        v.set_string(h.robot, "Panda");
        let e = config_from(&v, h).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot`: unknown robot \"Panda\" (expected one of: table_one, panda)"
        );
    }

    #[test]
    fn unknown_estimator_is_named() {
        let (i, h) = table();
        let mut v = i.start_values().clone();
        v.set_string(h.estimator, "magic");
        let e = Estimator::default()
            .initialize(&mut v, 0.0, &mut fmi2::NoLog)
            .unwrap_err();
        assert!(e.message.contains("estimator"), "{}", e.message);
    }

    #[test]
    fn non_finite_input_warns_once_per_streak_and_outputs_stay_finite() {
        struct Count(usize);
        impl Log for Count {
            fn log(&mut self, l: Level, _: &str) {
                if l == Level::Warning {
                    self.0 += 1;
                }
            }
            fn info_enabled(&self) -> bool {
                false
            }
        }
        let (i, h) = table();
        let mut v = i.start_values().clone();
        let mut m = Estimator::default();
        m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap();
        let mut log = Count(0);
        for k in 0..10 {
            v.set(
                h.q_meas.at(2),
                if (3..7).contains(&k) { f64::NAN } else { 0.0 },
            );
            m.do_step(&mut v, k as f64 * 1e-3, 1e-3, &mut log).unwrap();
            for b in [h.q_hat, h.qd_hat, h.qdd_hat] {
                let x: [f64; N] = v.get_block(b);
                assert!(x.iter().all(|x| x.is_finite()), "step {k}: {x:?}");
            }
        }
        assert_eq!(log.0, 1, "one warning for one streak");
        assert_eq!(v.get_integer(h.skipped_updates), 4);
    }
}
