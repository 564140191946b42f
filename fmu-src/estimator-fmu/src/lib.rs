//! The `JointStateEstimator` FMU: the [`estimator`] crate behind the FMI 2.0 Co-Simulation
//! interface of [`fmi2`]. See `documentation.html` for the behaviour and the bad-input policy.
//!
//! A model instance works on the variables table it holds ([`Estimator::with_vars`], any
//! joint count n of [`variables::table_for`]); the exported FMU's interface is the default
//! robot's [`variables::table`] (n = 7), or, for an FMU packed for a robot
//! (`resources/robot.json`), that robot's ([`packed`]), which [`Estimator::instantiate`] uses.
#![deny(missing_docs)]
// Per-joint arrays of the estimate and value blocks are indexed in parallel.
#![allow(clippy::needless_range_loop)]

pub mod calibration_mode;
pub mod packed;
pub mod variables;

use estimator::calibration::CalibrationFile;
use estimator::{
    ChainSpec, EstimatorConfig, EstimatorKind, InitialStd, JointFlags, JointStateEstimator,
    Measurement,
};
use fmi2::{Context, Interface, Level, Log, Model, ModelError, RealBlock, StepOutcome, Values};
use kinematics::{Chain, RobotPreset, SensorPose, UnknownRobotPreset};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use variables::{Vars, table};

/// The model: the estimator, built at initialization, on the variables of n joints it holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Estimator {
    /// This instance's variables (serialised as their joint count n).
    #[serde(with = "vars_by_joint_count")]
    vars: Vars,
    est: Option<JointStateEstimator>,
    /// This step's readings (sized n at initialization, overwritten each step).
    measurement: Measurement,
    /// This step's gyro readings (as `measurement`).
    #[serde(default)]
    gyro: Vec<Vector3<f64>>,
    resource_dir: Option<PathBuf>,
    calibration: Option<calibration_mode::CalibrationRun>,
    /// The chain `robot = "custom"` selects: the packed robot's (none: the presets only).
    chain: Option<Box<Chain>>,
}

impl Default for Estimator {
    /// An instance of the default robot's table, not initialised.
    fn default() -> Self {
        Self::with_vars(table().1.clone())
    }
}

impl Estimator {
    /// An instance on the variables `vars` (of [`variables::table_for`] some n), not
    /// initialised.
    pub fn with_vars(vars: Vars) -> Self {
        Self {
            measurement: Measurement::zeros(vars.n),
            gyro: vec![Vector3::zeros(); vars.n],
            vars,
            est: None,
            resource_dir: None,
            calibration: None,
            chain: None,
        }
    }

    /// An instance on `vars` whose `robot = "custom"` is `chain`.
    pub fn with_chain(vars: Vars, chain: Chain) -> Self {
        Self {
            chain: Some(Box::new(chain)),
            ..Self::with_vars(vars)
        }
    }

    /// The variables this instance works on.
    pub fn vars(&self) -> &Vars {
        &self.vars
    }
}

/// [`Vars`] in a saved state: the joint count n, from which [`variables::table_for`] rebuilds
/// them.
mod vars_by_joint_count {
    use super::Vars;
    use serde::{Deserialize, Deserializer, Serializer, de::Error as _};

    pub fn serialize<S: Serializer>(vars: &Vars, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(vars.n as u64)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vars, D::Error> {
        let n = u64::deserialize(d)?;
        let n = usize::try_from(n).map_err(D::Error::custom)?;
        crate::variables::table_for(n)
            .map(|(_, vars)| vars)
            .map_err(D::Error::custom)
    }
}

/// The Reals of block `b`.
fn block(values: &Values, b: RealBlock) -> &[f64] {
    &values.real[b.first..b.first + b.len]
}

fn read_calibration(path: &Path, n: usize) -> Result<CalibrationFile, ModelError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        ModelError::error(format!(
            "parameter `calibration_file`: cannot read {}: {e}",
            path.display()
        ))
    })?;
    CalibrationFile::from_json_for(&text, n).map_err(|e| {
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
    (
        "fault_detection.false_alarm_rate",
        "fault_detection.false_alarm_rate",
    ),
];

/// The estimator configuration the parameters describe (for the n joints of `h`), for an FMU
/// without a packed robot.
pub fn config_from(values: &Values, h: &Vars) -> Result<EstimatorConfig, ModelError> {
    config_for(values, h, None)
}

/// The estimator configuration the parameters describe (for the n joints of `h`);
/// `robot = "custom"` selects `packed`, the chain of the robot the FMU was packed for.
pub fn config_for(
    values: &Values,
    h: &Vars,
    packed: Option<&Chain>,
) -> Result<EstimatorConfig, ModelError> {
    let n = h.n;
    let json = values.get_string(h.config_json);
    if !json.trim().is_empty() {
        let c: EstimatorConfig = serde_json::from_str(json).map_err(|e| {
            ModelError::error(format!(
                "parameter `config_json` is not a valid estimator configuration: {e}"
            ))
        })?;
        if c.joint_count() != n {
            return Err(ModelError::error(format!(
                "parameter `config_json`: its chain has {} joints, this FMU has {n}",
                c.joint_count()
            )));
        }
        return Ok(c);
    }
    let name =
        variables::estimator_type().parameter_item("estimator", values.get_integer(h.estimator))?;
    let kind: EstimatorKind = name.parse().map_err(|e: estimator::ParseNameError| {
        ModelError::error(format!("parameter `estimator`: {e}"))
    })?;
    let mut c = EstimatorConfig::with_kind(kind);
    let robot = variables::robot_type().parameter_item("robot", values.get_integer(h.robot))?;
    if robot == variables::CUSTOM_ROBOT {
        let Some(chain) = packed else {
            return Err(ModelError::error(
                "parameter `robot` = \"custom\": this FMU carries no robot (pack one with `harness pack --robot`); give the chain in config_json",
            ));
        };
        c.chain = ChainSpec::Joints(chain.joints.clone());
        c.gravity = chain.gravity;
    } else {
        let preset: RobotPreset = robot.parse().map_err(|e: UnknownRobotPreset| {
            ModelError::error(format!("parameter `robot`: {e}"))
        })?;
        c.chain = ChainSpec::Preset(preset);
    }
    if c.joint_count() != n {
        return Err(ModelError::error(format!(
            "parameter `robot` = {robot} has {} joints, this FMU has {n} (give the chain in config_json)",
            c.joint_count()
        )));
    }
    let [d, theta, r, alpha] =
        [h.pose.d, h.pose.theta, h.pose.r, h.pose.alpha].map(|b| block(values, b));
    c.sensor_poses = (0..n)
        .map(|i| SensorPose {
            d: d[i],
            theta: theta[i],
            r: r[i],
            alpha: alpha[i],
        })
        .collect();
    let [bx, by, bz] = h.bias.map(|b| block(values, b));
    c.sensor_biases = (0..n).map(|i| Vector3::new(bx[i], by[i], bz[i])).collect();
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
        ..InitialStd::default()
    };
    c.butterworth_velocity_cutoff = values.get(h.butterworth_velocity_cutoff);
    c.butterworth_acceleration_cutoff = values.get(h.butterworth_acceleration_cutoff);
    c.use_gyro = values.get_boolean(h.use_gyro);
    c.sigma_g = values.get(h.sigma_g);
    c.fault_detection.enabled = values.get_boolean(h.fault_detection);
    c.fault_detection.false_alarm_rate = values.get(h.false_alarm_rate);
    c.fault_detection.recovery_time = values.get(h.recovery_time);
    c.smoother_lag = values.get(h.smoother_lag);
    c.adaptive_std = values.get_boolean(h.adaptive_std);
    c.adaptive_std_window = values.get(h.adaptive_std_window);
    let mounted: Vec<bool> = h
        .sensor_mounted
        .iter()
        .map(|&v| values.get_boolean(v))
        .collect();
    // Every link mounted: the empty list (the default configuration, unchanged).
    c.sensor_mounted = if mounted.iter().all(|&m| m) {
        Vec::new()
    } else {
        mounted
    };
    Ok(c)
}

/// The configuration the estimator runs with: [`config_from`] the parameters, then the
/// sensors of `calibration_file` (when given) in place of `acc_pose[i].*`, `acc_bias[i].*`.
pub fn configured(values: &Values, h: &Vars) -> Result<EstimatorConfig, ModelError> {
    configured_for(values, h, None)
}

/// [`configured`] for an FMU packed for a robot whose chain is `packed` ([`config_for`]).
pub fn configured_for(
    values: &Values,
    h: &Vars,
    packed: Option<&Chain>,
) -> Result<EstimatorConfig, ModelError> {
    let mut config = config_for(values, h, packed)?;
    let file = values.get_string(h.calibration_file);
    if !file.trim().is_empty() {
        let cal = read_calibration(Path::new(file.trim()), h.n)?;
        for s in &cal.sensors {
            config.sensor_poses[s.link - 1] = s.pose;
            config.sensor_biases[s.link - 1] = Vector3::from(s.bias);
        }
    }
    Ok(config)
}

impl Estimator {
    /// This step's inputs into `m` (n joints), in place.
    fn read_measurement(values: &Values, h: &Vars, m: &mut Measurement) {
        m.q_meas.copy_from_slice(block(values, h.q_meas));
        let [x, y, z] = h.acc.map(|b| block(values, b));
        for (i, a) in m.acc.iter_mut().enumerate() {
            *a = Vector3::new(x[i], y[i], z[i]);
        }
    }

    /// This step's gyro inputs into `g` (n joints), in place.
    fn read_gyro(values: &Values, h: &Vars, g: &mut [Vector3<f64>]) {
        let [x, y, z] = h.gyro.map(|b| block(values, b));
        for (i, w) in g.iter_mut().enumerate() {
            *w = Vector3::new(x[i], y[i], z[i]);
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
            for i in 0..h.n {
                values.set(block.at(i), e.bias[i][axis]);
            }
        }
        let c = &e.counters;
        let skipped: u64 = c.encoder_invalid.iter().chain(&c.accel_invalid).sum();
        let resets: u32 = c.divergence_resets.iter().chain(&c.numeric_resets).sum();
        values.set_integer(h.skipped_updates, skipped.min(i32::MAX as u64) as i32);
        values.set_integer(h.resets, resets.min(i32::MAX as u32) as i32);
        for i in 0..h.n {
            values.set_boolean(h.sensor_ok[i], e.sensor_ok[i]);
            values.set_boolean(h.gyro_ok[i], e.gyro_ok[i]);
        }
        values.set_integer(
            h.isolated_sensors,
            e.isolated_sensors.min(i32::MAX as u32) as i32,
        );
        let s = &e.smoothed;
        values.set_block(h.q_smooth, &s.q);
        values.set_block(h.qd_smooth, &s.qd);
        values.set_block(h.qdd_smooth, &s.qdd);
        values.set_block(h.q_smooth_std, &s.q_std);
        values.set_block(h.qd_smooth_std, &s.qd_std);
        values.set_block(h.qdd_smooth_std, &s.qdd_std);
    }
}

/// The configured sensors as the calibration's nominal (prior) parameters, link 1..n.
fn nominal_sensors(config: &EstimatorConfig) -> Vec<estimator::calibration::SensorParameters> {
    config
        .sensor_poses
        .iter()
        .zip(&config.sensor_biases)
        .map(|(pose, bias)| estimator::calibration::SensorParameters {
            pose: *pose,
            bias: *bias,
        })
        .collect()
}

/// One log line per fault-detection change (issue 15): a sensor isolated (a warning, with the
/// test that failed), a sensor used again (info).
fn log_fault_changes(est: &JointStateEstimator, t: f64, log: &mut dyn Log) -> bool {
    let e = est.estimate();
    let (acc_threshold, gyro_threshold) = est.fault_thresholds();
    let mut warned = false;
    for (i, f) in e.flags.iter().enumerate() {
        let j = i + 1;
        let (acc, gyro) = est.fault_monitors(i);
        for (fault, recovered, name, monitor, threshold) in [
            (
                JointFlags::ACCEL_FAULT,
                JointFlags::ACCEL_RECOVERED,
                "acc",
                acc,
                acc_threshold,
            ),
            (
                JointFlags::GYRO_FAULT,
                JointFlags::GYRO_RECOVERED,
                "gyro",
                gyro,
                gyro_threshold,
            ),
        ] {
            if f.contains(fault) {
                warned = true;
                let why = match monitor.map(estimator::fault::SensorMonitor::cause) {
                    Some(estimator::fault::Cause::Chi2) => format!(
                        "innovation test: windowed NIS {:.1} > {:.1}",
                        monitor.map_or(f64::NAN, estimator::fault::SensorMonitor::statistic),
                        threshold.unwrap_or(f64::NAN)
                    ),
                    Some(c) => c.as_str().to_owned(),
                    None => "?".to_owned(),
                };
                log.log(
                    Level::Warning,
                    &format!(
                        "t = {t}: {name}[{j}] found faulty ({why}); isolated, joint {j} falls back on its encoder-driven model ({} sensors isolated)",
                        e.isolated_sensors
                    ),
                );
            }
            if f.contains(recovered) {
                log.log(
                    Level::Info,
                    &format!(
                        "t = {t}: {name}[{j}] behaved for the recovery time; used again ({} sensors isolated)",
                        e.isolated_sensors
                    ),
                );
            }
        }
    }
    warned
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
    fn interface(ctx: &Context) -> Result<&'static Interface, ModelError> {
        Ok(match packed::packed(ctx)? {
            Some(p) => &p.interface,
            None => &table().0,
        })
    }

    fn instantiate(ctx: &Context) -> Result<Self, ModelError> {
        let model = match packed::packed(ctx)? {
            Some(p) => Self::with_chain(p.vars.clone(), p.chain.clone()),
            None => Self::with_vars(table().1.clone()),
        };
        Ok(Self {
            resource_dir: ctx.resource_dir.clone(),
            ..model
        })
    }

    fn initialize(
        &mut self,
        values: &mut Values,
        _start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let h = &self.vars;
        let config = configured_for(values, h, self.chain.as_deref())?;
        if log.info_enabled() && !values.get_string(h.calibration_file).trim().is_empty() {
            let file = values.get_string(h.calibration_file);
            log.log(Level::Info, &format!("calibration applied from {file}"));
        }
        let mode = variables::mode_type().parameter_item("mode", values.get_integer(h.mode))?;
        self.calibration = match mode {
            "estimate" => None,
            "calibrate" => {
                let method = variables::calibration_method_type().parameter_item(
                    "calibration.method",
                    values.get_integer(h.calibration_method),
                )?;
                let run = calibration_mode::CalibrationRun::new(
                    config.chain.joints(),
                    config.gravity,
                    calibration_mode::Method::parse(method)?,
                    nominal_sensors(&config),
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
            calibration_mode::CalibrationRun::new(
                config.chain.joints(),
                config.gravity,
                calibration_mode::Method::Tracked,
                nominal_sensors(&config),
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
        let mut e = est.estimate().clone();
        e.q = block(values, h.q_meas).to_vec();
        Self::write(&e, values, h);
        self.measurement = Measurement::zeros(h.n);
        self.gyro = vec![Vector3::zeros(); h.n];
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
        let h = &self.vars;
        let Some(est) = self.est.as_mut() else {
            return Err(ModelError::error("the estimator is not initialized"));
        };
        let m = &mut self.measurement;
        Self::read_measurement(values, h, m);
        if est.uses_gyro() {
            Self::read_gyro(values, h, &mut self.gyro);
            est.step_with_gyro(dt, m, &self.gyro);
        } else {
            est.step(dt, m);
        }
        let e = est.estimate();
        let mut warned = log_flags(e, t + dt, log);
        const CHANGES: u16 = JointFlags::ACCEL_FAULT.0
            | JointFlags::ACCEL_RECOVERED.0
            | JointFlags::GYRO_FAULT.0
            | JointFlags::GYRO_RECOVERED.0;
        if e.flags.iter().any(|f| f.0 & CHANGES != 0) {
            warned |= log_fault_changes(est, t + dt, log);
        }
        let e = est.estimate();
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
            run.finish(values, &self.vars, f64::NAN, log);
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
        // The table for n = 7 is the default robot's, to the byte.
        let (seven, vars) = variables::table_for(7).unwrap();
        if let Err(e) = fmi2::check_model_description(&seven, &path) {
            panic!("table_for(7): {e}");
        }
        assert_eq!(&vars, &table().1);
    }

    /// The names of the per-joint variables of an n-joint table (i = 1..n).
    fn per_joint_names(n: usize) -> Vec<String> {
        let mut names = Vec::new();
        for i in 1..=n {
            for f in ["d", "theta", "r", "alpha"] {
                names.push(format!("acc_pose[{i}].{f}"));
            }
            for a in ["x", "y", "z"] {
                names.push(format!("acc_bias[{i}].{a}"));
                names.push(format!("acc[{i}].{a}"));
                names.push(format!("bias_hat[{i}].{a}"));
            }
            for v in [
                "q_meas", "q_ref", "qd_ref", "qdd_ref", "q_hat", "qd_hat", "qdd_hat", "q_std",
                "qd_std", "qdd_std",
            ] {
                names.push(format!("{v}[{i}]"));
            }
            names.push(format!("cal[{i}].converged"));
            names.push(format!("cal[{i}].observable"));
        }
        names
    }

    /// A table for n joints declares every per-joint variable for joints 1..n and none for
    /// n + 1; the value references of a block follow each other; n outside 1..=12 is refused.
    #[test]
    fn tables_for_n_joints() {
        for n in [1, 3, 12] {
            let (i, h) = variables::table_for(n).unwrap();
            assert_eq!(h.n, n);
            for name in per_joint_names(n) {
                assert!(i.by_name(&name).is_some(), "n = {n}: {name} missing");
            }
            for name in per_joint_names(n + 1).iter().skip(per_joint_names(n).len()) {
                assert!(i.by_name(name).is_none(), "n = {n}: {name} declared");
            }
            for (b, name) in [(h.q_meas, "q_meas"), (h.qdd_hat, "qdd_hat")] {
                assert_eq!(b.len, n);
                for k in 0..n {
                    let v = i.by_name(&format!("{name}[{}]", k + 1)).unwrap();
                    assert_eq!(v.value_reference, b.first_vr + k as u32);
                }
            }
            assert_eq!(h.cal.observable.len(), n);
            assert!(i.description.contains(&format!("for a {n}-joint arm")));
            let joint = i.by_name("calibration_joint").unwrap();
            assert!(joint.description.contains(&format!("(1..{n}; 0: none)")));
        }
        // Another n, another GUID.
        let guid = |n| variables::table_for(n).unwrap().0.guid().to_owned();
        assert_ne!(guid(3), guid(7));
        for n in [0, 13] {
            let e = variables::table_for(n).unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("robot has {n} joints (expected 1 ..= 12)")
            );
        }
    }

    /// A three-joint DH chain (two twists of ±90°) in `config_json`, for `kind`.
    fn three_joint_config(kind: &str) -> String {
        format!(
            r#"{{"kind": "{kind}", "chain": {{"dh": [
                {{"a": 0.0, "alpha": 0.0, "d": 0.3, "theta_offset": 0.0}},
                {{"a": 0.0, "alpha": -1.5707963267948966, "d": 0.0, "theta_offset": 0.0}},
                {{"a": 0.4, "alpha": 1.5707963267948966, "d": 0.0, "theta_offset": 0.1}}]}},
              "sensor_poses": [{{"d": 0.0, "theta": 0.0, "r": 0.1, "alpha": 0.0}},
                               {{"d": 0.0, "theta": 0.0, "r": 0.2, "alpha": 0.0}},
                               {{"d": 0.0, "theta": 0.0, "r": 0.2, "alpha": 0.0}}],
              "sensor_biases": [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}}"#
        )
    }

    /// An instance on a three-joint table runs the chain of `config_json`: its outputs follow a
    /// ramp of the encoders (q̇ ≈ the slopes); `robot = custom` without a packed robot, a chain
    /// of another length, or the 7-joint `robot` preset without `config_json`, is refused.
    #[test]
    fn a_three_joint_instance_follows_its_encoders() {
        let (i, h) = variables::table_for(3).unwrap();
        let mut m = Estimator::with_vars(h.clone());
        let mut v = i.start_values().clone();
        // A table for n joints starts at `robot = custom`, which needs a packed robot.
        let e = m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap_err();
        assert!(
            e.message
                .starts_with("parameter `robot` = \"custom\": this FMU carries no robot"),
            "{}",
            e.message
        );
        v.set_integer(
            h.robot,
            variables::robot_type().value_of("table_one").unwrap(),
        );
        let e = m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot` = table_one has 7 joints, this FMU has 3 (give the chain in config_json)"
        );
        v.set_string(
            h.config_json,
            &serde_json::to_string(&EstimatorConfig::default()).unwrap(),
        );
        let e = m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `config_json`: its chain has 7 joints, this FMU has 3"
        );
        v.set_string(h.config_json, &three_joint_config("kf"));
        m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap();
        let slope = [0.2, -0.5, 1.0];
        let dt = 1e-3;
        for k in 1..=2000 {
            let t = k as f64 * dt;
            for j in 0..3 {
                v.set(h.q_meas.at(j), slope[j] * t);
            }
            m.do_step(&mut v, t - dt, dt, &mut fmi2::NoLog).unwrap();
        }
        let qd = block(&v, h.qd_hat);
        assert_eq!(qd.len(), 3);
        for j in 0..3 {
            assert!((qd[j] - slope[j]).abs() < 1e-3, "joint {j}: q̇ {}", qd[j]);
        }
        // The saved state brings its table back.
        let mut bytes = Vec::new();
        fmi2::saved::encode("guid", &m, &mut bytes).unwrap();
        let back: Estimator = fmi2::saved::decode("guid", &bytes).unwrap();
        assert_eq!(back.vars(), &h);
        assert_eq!(back.measurement.q_meas.len(), 3);
    }

    /// The EKF runs on a three-joint instance too (readings of a still arm).
    #[test]
    fn a_three_joint_ekf_instance_steps() {
        let (i, h) = variables::table_for(3).unwrap();
        let mut m = Estimator::with_vars(h.clone());
        let mut v = i.start_values().clone();
        v.set_string(h.config_json, &three_joint_config("ekf"));
        m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap();
        for k in 0..100 {
            // Joint 1 turns about the vertical: its sensor reads −g along its z axis.
            for j in 0..3 {
                v.set(h.acc[2].at(j), if j == 0 { 9.81 } else { 0.0 });
            }
            m.do_step(&mut v, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                .unwrap();
        }
        for b in [h.q_hat, h.qd_hat, h.qdd_hat, h.q_std] {
            let x = block(&v, b);
            assert!(x.iter().all(|x| x.is_finite()), "{x:?}");
        }
        assert!(block(&v, h.q_std).iter().all(|&s| s > 0.0));
    }

    /// `adaptive_std`, `adaptive_std_window` (issue 13): the last two variables, off and 2 s by
    /// default, read into the configuration; `adaptive_std` without `smoother_lag` is refused
    /// with the reason.
    #[test]
    fn adaptive_std_parameters() {
        let (i, h) = table();
        let last = i.variables.len();
        assert_eq!(h.adaptive_std.vr as usize, last - 2);
        assert_eq!(h.adaptive_std_window.vr as usize, last - 1);
        assert_eq!(
            i.by_name("adaptive_std").unwrap().value_reference,
            h.adaptive_std.vr
        );
        let c = config_from(i.start_values(), h).unwrap();
        assert!(!c.adaptive_std);
        assert_eq!(c.adaptive_std_window, 2.0);
        let mut v = i.start_values().clone();
        v.set_boolean(h.adaptive_std, true);
        v.set(h.adaptive_std_window, 3.5);
        let c = config_from(&v, h).unwrap();
        assert!(c.adaptive_std);
        assert_eq!(c.adaptive_std_window, 3.5);
        let e = estimator::JointStateEstimator::new(c).expect_err("needs a lag");
        assert!(e.to_string().contains("smoother_lag"), "{e}");
        v.set(h.smoother_lag, 0.05);
        let c = config_from(&v, h).unwrap();
        assert!(estimator::JointStateEstimator::new(c).is_ok());
    }

    /// `sensor_mounted[i]` (issue 14): appended after every earlier variable, true by
    /// default (the configuration's list then stays empty), read into `sensor_mounted`; an
    /// unmounted link's accelerometer inputs change no output bit of the EKF, a mounted
    /// link's do.
    #[test]
    fn sensor_mounted_parameters_select_the_links_read() {
        let (i, h) = table();
        // The seven variables before the two of `adaptive_std` (value reference = index in
        // the table).
        let first = i.variables.len() - 9;
        assert_eq!(h.sensor_mounted.len(), 7);
        for (k, var) in h.sensor_mounted.iter().enumerate() {
            let v = i.by_name(&format!("sensor_mounted[{}]", k + 1)).unwrap();
            assert_eq!(v.value_reference, var.vr);
            assert_eq!(var.vr as usize, first + k);
            assert!(v.description.contains("ignored"), "{}", v.description);
        }
        let c = config_from(i.start_values(), h).unwrap();
        assert!(c.sensor_mounted.is_empty());
        let mut v = i.start_values().clone();
        v.set_boolean(h.sensor_mounted[2], false);
        let c = config_from(&v, h).unwrap();
        assert_eq!(
            c.sensor_mounted,
            vec![true, true, false, true, true, true, true]
        );
        // Link 3 unmounted: garbage on its accelerometer changes nothing; on link 4 it does.
        let run = |garbage_on: Option<usize>| -> Vec<f64> {
            let mut m = Estimator::default();
            let mut v = v.clone();
            m.initialize(&mut v, 0.0, &mut fmi2::NoLog).unwrap();
            for k in 0..200 {
                for j in 0..7 {
                    v.set(h.acc[2].at(j), 9.81);
                }
                if let Some(l) = garbage_on {
                    for ax in 0..3 {
                        v.set(h.acc[ax].at(l), 50.0 * ((k * (ax + 1)) as f64).sin());
                    }
                }
                m.do_step(&mut v, k as f64 * 1e-3, 1e-3, &mut fmi2::NoLog)
                    .unwrap();
            }
            block(&v, h.qdd_hat).to_vec()
        };
        let clean = run(None);
        assert_eq!(
            run(Some(2)),
            clean,
            "an unmounted link's readings were used"
        );
        assert_ne!(
            run(Some(3)),
            clean,
            "a mounted link's readings were ignored"
        );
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
        v.set_integer(h.robot, variables::robot_type().value_of("panda").unwrap());
        let c = config_from(&v, h).unwrap();
        assert_eq!(c.chain.joints(), kinematics::presets::panda().joints);
        v.set_integer(h.robot, 4);
        let e = config_from(&v, h).unwrap_err();
        assert_eq!(
            e.message,
            "parameter `robot` = 4 is not an item of EstimatorRobot (1 table_one, 2 panda, 3 custom)"
        );
    }

    #[test]
    fn unknown_estimator_is_named() {
        let (i, h) = table();
        let mut v = i.start_values().clone();
        v.set_integer(h.estimator, 0);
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
                let x = block(&v, b);
                assert_eq!(x.len(), 7);
                assert!(x.iter().all(|x| x.is_finite()), "step {k}: {x:?}");
            }
        }
        assert_eq!(log.0, 1, "one warning for one streak");
        assert_eq!(v.get_integer(h.skipped_updates), 4);
    }
}
