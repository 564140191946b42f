//! Calibration mode of the FMU (`mode = "calibrate"`): accumulates each accelerometer's
//! samples while its own joint is excited (input `calibration_joint`, connected to
//! JointTrajectory's `excited_joint`), with the excited joint's accurately known motion on
//! `q_ref[i]`, `qd_ref[i]`, `qdd_ref[i]` (the paper's external tracking; in simulation the
//! plant's truth), and solves for mounting and bias when the window closes (paper eqs. 5–7,
//! [`estimator::calibration`]). Results go to the `cal[i].*` outputs and, when
//! `calibration.output_file` is set, to a calibration file.

use crate::variables::{N, Vars};
use estimator::calibration::{
    CalibrationFile, CalibrationOptions, CalibrationSample, ExcitationGeometry, FeatureFilter,
    SensorCalibration, SensorCalibrator, SensorParameters,
};
use fmi2::{Level, Log, ModelError, Values};
use kinematics::Arm;
use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

/// One calibration run over the seven sensors.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct CalibrationRun {
    chain: Arm,
    /// Prior (nominal) mounting and bias of each sensor.
    nominal: [SensorParameters; N],
    sensor_cutoff: f64,
    output_file: String,
    /// Built at the first step, when the sample period is known.
    calibrators: Option<Vec<SensorCalibrator>>,
    /// The joint (0-based) whose window is open.
    current: Option<usize>,
    results: [Option<SensorCalibration>; N],
}

impl CalibrationRun {
    /// A run with the chain geometry, the nominal sensors, the sensor's low-pass cut-off
    /// (0: off) and an output file (empty: none).
    pub fn new(
        chain: Arm,
        nominal: [SensorParameters; N],
        sensor_cutoff: f64,
        output_file: &str,
    ) -> Result<Self, ModelError> {
        if !(sensor_cutoff.is_finite() && sensor_cutoff >= 0.0) {
            return Err(ModelError::error(format!(
                "parameter `calibration.sensor_cutoff` = {sensor_cutoff} must be finite and ≥ 0"
            )));
        }
        Ok(Self {
            chain,
            nominal,
            sensor_cutoff,
            output_file: output_file.trim().to_owned(),
            calibrators: None,
            current: None,
            results: [None; N],
        })
    }

    /// Write the `cal[i].*` outputs (nominal values and prior-free std 0 before a result).
    pub fn write_outputs(&self, values: &mut Values, h: &Vars) {
        for i in 0..N {
            let (pose, bias, std, observable, converged) = match &self.results[i] {
                Some(r) => (r.pose, r.bias, r.std, r.observable, true),
                None => (
                    self.nominal[i].pose,
                    self.nominal[i].bias,
                    [0.0; 7],
                    [false; 7],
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

    fn close_window(&mut self, values: &mut Values, h: &Vars, t: f64, log: &mut dyn Log) {
        let (Some(k), Some(cals)) = (self.current.take(), self.calibrators.as_ref()) else {
            return;
        };
        match cals[k].solve(&self.nominal[k]) {
            Ok(r) => {
                if log.info_enabled() {
                    log.log(Level::Info, &format!(
                        "t = {t}: sensor {} calibrated from {} samples: residual {:.4} m/s², observable {:?}",
                        k + 1, r.samples, r.residual_rms, r.observable
                    ));
                }
                self.results[k] = Some(r);
            }
            Err(e) => log.log(
                Level::Warning,
                &format!("t = {t}: calibration of sensor {} failed: {e}", k + 1),
            ),
        }
        self.write_outputs(values, h);
        if let Err(e) = self.write_file() {
            log.log(Level::Warning, &e);
        }
    }

    /// Write the calibration file with every sensor solved so far (unsolved ones are left
    /// out: a reader keeps its own values for them).
    fn write_file(&self) -> Result<(), String> {
        if self.output_file.is_empty() {
            return Ok(());
        }
        let sensors = (0..N)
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
        acc: &[Vector3<f64>; N],
        log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        if self.calibrators.is_none() {
            let feature_filter = (self.sensor_cutoff > 0.0).then_some(FeatureFilter {
                cutoff_hz: self.sensor_cutoff,
                sample_period: dt,
            });
            let options = CalibrationOptions {
                feature_filter,
                ..CalibrationOptions::default()
            };
            let mut v = Vec::with_capacity(N);
            for _ in 0..N {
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
            .filter(|j| (1..=N).contains(j))
            .map(|j| j - 1);
        if wanted != self.current {
            self.close_window(values, h, t_end, log);
            if let Some(k) = wanted {
                let q: [f64; N] = values.get_block(h.q_ref);
                let geometry = ExcitationGeometry::from_chain(&self.chain, &SVector::from(q), k, k)
                    .map_err(|e| {
                        ModelError::error(format!("calibration of sensor {}: {e}", k + 1))
                    })?;
                if let Some(cals) = self.calibrators.as_mut() {
                    cals[k]
                        .begin_window(geometry)
                        .map_err(|e| ModelError::error(format!("calibration: {e}")))?;
                }
                self.current = Some(k);
            }
        }
        if let (Some(k), Some(cals)) = (self.current, self.calibrators.as_mut()) {
            let sample = CalibrationSample {
                q: values.get(h.q_ref.at(k)),
                qd: values.get(h.qd_ref.at(k)),
                qdd: values.get(h.qdd_ref.at(k)),
                acc: acc[k],
            };
            // A non-finite sample is skipped (the calibrator refuses it, nothing is accumulated).
            let _ = cals[k].push(&sample);
        }
        Ok(())
    }

    /// At `fmi2Terminate`: solve an open window and write the file.
    pub fn finish(&mut self, values: &mut Values, h: &Vars, t: f64, log: &mut dyn Log) {
        self.close_window(values, h, t, log);
    }
}
