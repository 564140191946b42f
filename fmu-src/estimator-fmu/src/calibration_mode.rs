//! Calibration mode of the FMU (`mode = "calibrate"`), paper eqs. 5–7
//! ([`estimator::calibration`]). The joints are excited one at a time (input
//! `calibration_joint`, connected to JointTrajectory's `excited_joint`) while their motion is
//! accurately known on `q_ref[i]`, `qd_ref[i]`, `qdd_ref[i]` (the paper's external tracking;
//! in simulation the plant's truth). Two methods (`calibration.method`):
//!
//! - `tracked` (default): every link's motion follows from all joints' references through
//!   forward kinematics, so every sample of the sequence informs every sensor, and the small
//!   motion of the "still" joints of a flexible arm is accounted for;
//! - `single_joint`: the paper's procedure as written: sensor i sees only the samples of its
//!   own joint's window, with only that joint's q, q̇, q̈ (the world frame on the actuated
//!   joint; gravity's direction from the still upstream joints).
//!
//! Sensor i is solved when joint i's window closes, and every sensor again when the sequence
//! ends (`calibration_joint` back to 0 after the last window) or at `fmi2Terminate`. Results
//! go to the `cal[i].*` outputs and, when `calibration.output_file` is set, to a calibration
//! file.

use crate::block;
use crate::variables::Vars;
use estimator::calibration::LinkSample;
use estimator::calibration::{
    CalibrationFile, CalibrationOptions, CalibrationSample, ExcitationGeometry, FeatureFilter,
    PARAMETERS, SensorCalibration, SensorCalibrator, SensorParameters,
};
use fmi2::{Level, Log, ModelError, Values};
use kinematics::{Chain, JointFrame, LinkInertia, Workspace, forward_kinematics};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// How samples reach the calibrators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Method {
    /// Every link's motion from all joints' references (forward kinematics).
    Tracked,
    /// The paper's: the excited joint's motion only, in its own window.
    SingleJoint,
}

impl Method {
    /// From the parameter string.
    pub fn parse(s: &str) -> Result<Self, ModelError> {
        match s {
            "tracked" => Ok(Self::Tracked),
            "single_joint" => Ok(Self::SingleJoint),
            other => Err(ModelError::error(format!(
                "parameter `calibration.method` = \"{other}\" is not one of tracked | single_joint"
            ))),
        }
    }
}

/// One calibration run over the n sensors of an n-joint chain.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CalibrationRun {
    /// The chain's joints 1..n.
    joints: Vec<JointFrame>,
    /// Gravity in the base frame.
    gravity: Vector3<f64>,
    method: Method,
    /// Some window was seen (so that the return to 0 ends the sequence).
    started: bool,
    /// Prior (nominal) mounting and bias of each sensor 1..n.
    nominal: Vec<SensorParameters>,
    sensor_cutoff: f64,
    output_file: String,
    /// Built at the first step, when the sample period is known.
    calibrators: Option<Vec<SensorCalibrator>>,
    /// The joint (0-based) whose window is open.
    current: Option<usize>,
    results: Vec<Option<SensorCalibration>>,
    /// The tracked method's forward pass, built with the calibrators (not part of a saved
    /// state: rebuilt from the joints when needed).
    #[serde(skip)]
    forward: Option<ForwardPass>,
}

impl CalibrationRun {
    /// A run with the chain geometry (joints 1..n, base gravity), the nominal sensors (one per
    /// link), the sensor's low-pass cut-off (0: off) and an output file (empty: none).
    pub fn new(
        joints: Vec<JointFrame>,
        gravity: Vector3<f64>,
        method: Method,
        nominal: Vec<SensorParameters>,
        sensor_cutoff: f64,
        output_file: &str,
    ) -> Result<Self, ModelError> {
        if !(sensor_cutoff.is_finite() && sensor_cutoff >= 0.0) {
            return Err(ModelError::error(format!(
                "parameter `calibration.sensor_cutoff` = {sensor_cutoff} must be finite and ≥ 0"
            )));
        }
        let n = joints.len();
        if nominal.len() != n {
            return Err(ModelError::error(format!(
                "calibration: {} nominal sensors for {n} joints",
                nominal.len()
            )));
        }
        Ok(Self {
            joints,
            gravity,
            method,
            started: false,
            nominal,
            sensor_cutoff,
            output_file: output_file.trim().to_owned(),
            calibrators: None,
            current: None,
            results: vec![None; n],
            forward: None,
        })
    }

    /// Write the `cal[i].*` outputs (nominal values and prior-free std 0 before a result).
    pub fn write_outputs(&self, values: &mut Values, h: &Vars) {
        for i in 0..self.joints.len() {
            let (pose, bias, std, observable, converged) = match &self.results[i] {
                Some(r) => (r.pose, r.bias, r.std, r.observable, true),
                None => (
                    self.nominal[i].pose,
                    self.nominal[i].bias,
                    [0.0; PARAMETERS],
                    [false; PARAMETERS],
                    false,
                ),
            };
            let c = &h.cal;
            values.set(c.d.at(i), pose.d);
            values.set(c.theta.at(i), pose.theta);
            values.set(c.r.at(i), pose.r);
            values.set(c.alpha.at(i), pose.alpha);
            for axis in 0..3 {
                values.set(c.bias[axis].at(i), bias[axis]);
            }
            for (p, block) in c.std.iter().enumerate() {
                values.set(block.at(i), std[p]);
            }
            let mask = observable
                .iter()
                .enumerate()
                .fold(0, |m, (p, o)| if *o { m | (1 << p) } else { m });
            values.set_integer(c.observable[i], mask);
            values.set_boolean(c.converged[i], converged);
        }
    }

    fn solve(&mut self, k: usize, t: f64, log: &mut dyn Log) {
        let Some(cals) = self.calibrators.as_ref() else {
            return;
        };
        if cals[k].samples() == 0 {
            return;
        }
        match cals[k].solve(&self.nominal[k]) {
            Ok(r) => {
                if log.info_enabled() {
                    log.log(
                        Level::Info,
                        &format!(
                            "t = {t}: sensor {} calibrated from {} samples: residual {:.4} m/s², observable {:?}",
                            k + 1,
                            r.samples,
                            r.residual_rms,
                            r.observable
                        ),
                    );
                }
                self.results[k] = Some(r);
            }
            Err(e) => log.log(
                Level::Warning,
                &format!("t = {t}: calibration of sensor {} failed: {e}", k + 1),
            ),
        }
    }

    fn publish(&self, values: &mut Values, h: &Vars, log: &mut dyn Log) {
        self.write_outputs(values, h);
        if let Err(e) = self.write_file() {
            log.log(Level::Warning, &e);
        }
    }

    /// The window of joint `current` closed: solve its sensor (single joint: only it has
    /// new data; tracked: it is the one that just became observable).
    fn close_window(&mut self, values: &mut Values, h: &Vars, t: f64, log: &mut dyn Log) {
        let Some(k) = self.current.take() else { return };
        self.solve(k, t, log);
        self.publish(values, h, log);
    }

    /// The sequence ended: solve every sensor with all its data.
    fn close_all(&mut self, values: &mut Values, h: &Vars, t: f64, log: &mut dyn Log) {
        self.current = None;
        for k in 0..self.joints.len() {
            self.solve(k, t, log);
        }
        self.publish(values, h, log);
    }

    /// Write the calibration file with every sensor solved so far (unsolved ones are left
    /// out: a reader keeps its own values for them).
    fn write_file(&self) -> Result<(), String> {
        if self.output_file.is_empty() {
            return Ok(());
        }
        let sensors = (0..self.joints.len())
            .filter_map(|i| self.results[i].as_ref().map(|r| r.entry(i + 1)))
            .collect();
        let file = CalibrationFile::new(sensors);
        let text = file
            .to_json()
            .map_err(|e| format!("cannot encode the calibration file: {e}"))?;
        std::fs::write(&self.output_file, text).map_err(|e| {
            format!(
                "parameter `calibration.output_file`: cannot write {}: {e}",
                self.output_file
            )
        })
    }

    /// One communication step: follow `calibration_joint`, push a sample into the open window.
    pub fn step(
        &mut self,
        values: &mut Values,
        h: &Vars,
        t_end: f64,
        dt: f64,
        acc: &[Vector3<f64>],
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let n = self.joints.len();
        if self.calibrators.is_none() {
            let feature_filter = (self.sensor_cutoff > 0.0).then_some(FeatureFilter {
                cutoff_hz: self.sensor_cutoff,
                sample_period: dt,
            });
            let options = CalibrationOptions {
                feature_filter,
                ..CalibrationOptions::default()
            };
            let mut v = Vec::with_capacity(n);
            for _ in 0..n {
                v.push(
                    SensorCalibrator::new(options)
                        .map_err(|e| ModelError::error(format!("calibration: {e}")))?,
                );
            }
            self.calibrators = Some(v);
        }
        let joint = values.get_integer(h.calibration_joint);
        let wanted = usize::try_from(joint)
            .ok()
            .filter(|j| (1..=n).contains(j))
            .map(|j| j - 1);
        if wanted != self.current {
            self.close_window(values, h, t_end, log);
            if let Some(k) = wanted {
                self.started = true;
                if self.method == Method::SingleJoint {
                    let q = block(values, h.q_ref);
                    let geometry =
                        ExcitationGeometry::from_chain(&self.joints, &self.gravity, q, k, k)
                            .map_err(|e| {
                                ModelError::error(format!("calibration of sensor {}: {e}", k + 1))
                            })?;
                    if let Some(cals) = self.calibrators.as_mut() {
                        cals[k]
                            .begin_window(geometry)
                            .map_err(|e| ModelError::error(format!("calibration: {e}")))?;
                    }
                }
                self.current = Some(k);
            } else if self.started {
                self.started = false;
                self.close_all(values, h, t_end, log);
            }
        }
        let Some(cals) = self.calibrators.as_mut() else {
            return Ok(());
        };
        // A non-finite sample is refused by the calibrator (nothing accumulated): skipped.
        match self.method {
            Method::SingleJoint => {
                if let Some(k) = self.current {
                    let sample = CalibrationSample {
                        q: values.get(h.q_ref.at(k)),
                        qd: values.get(h.qd_ref.at(k)),
                        qdd: values.get(h.qdd_ref.at(k)),
                        acc: acc[k],
                    };
                    let _ = cals[k].push(&sample);
                }
            }
            Method::Tracked => {
                if self.current.is_some() {
                    let motion = TrackedMotion {
                        q: block(values, h.q_ref),
                        qd: block(values, h.qd_ref),
                        qdd: block(values, h.qdd_ref),
                        acc,
                    };
                    let joints = &self.joints;
                    let gravity = &self.gravity;
                    self.forward
                        .get_or_insert_with(|| ForwardPass::new(joints, gravity))
                        .push(&motion, cals);
                }
            }
        }
        Ok(())
    }

    /// At `fmi2Terminate`: a sequence still open is ended (every sensor solved, file written).
    pub fn finish(&mut self, values: &mut Values, h: &Vars, t: f64, log: &mut dyn Log) {
        if self.started || self.current.is_some() {
            self.started = false;
            self.close_all(values, h, t, log);
        }
    }
}

/// One step of the tracked references (n entries each) and the readings.
struct TrackedMotion<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
    acc: &'a [Vector3<f64>],
}

/// The forward pass of the tracked method: the chain (its joints and gravity; inertias do not
/// enter the forward pass, so unit bodies stand in) and its workspace, both sized once.
#[derive(Clone, Debug)]
struct ForwardPass {
    chain: Chain,
    ws: Workspace,
}

impl ForwardPass {
    fn new(joints: &[JointFrame], gravity: &Vector3<f64>) -> Self {
        let n = joints.len();
        let body = LinkInertia {
            mass: 1.0,
            com: Vector3::zeros(),
            inertia_com: Matrix3::identity(),
        };
        let chain = Chain {
            joints: joints.to_vec(),
            links: vec![body; n],
            rotor_inertia: vec![0.0; n],
            gravity: *gravity,
        };
        let ws = Workspace::for_chain(&chain);
        Self { chain, ws }
    }

    /// Pushes every link's sample (its `ω_i`, `ω̇_i`, specific force and reading) from all
    /// joints' references into its calibrator, through `kinematics::forward_kinematics`.
    fn push(&mut self, m: &TrackedMotion<'_>, cals: &mut [SensorCalibrator]) {
        let n = self.chain.n();
        forward_kinematics(
            &self.chain,
            &mut self.ws,
            &m.q[..n],
            &m.qd[..n],
            &m.qdd[..n],
        );
        for (i, cal) in cals.iter_mut().enumerate().take(n) {
            let sample = LinkSample::from_motion(self.ws.link(i), &self.chain.gravity, m.acc[i]);
            // A non-finite sample is refused by the calibrator (nothing accumulated): skipped.
            let _ = cal.push_link(&sample);
        }
    }
}
