//! Accelerometer pose and bias calibration (`harness calibrate`), paper Section III.C,
//! eqs. 5–7.
//!
//! # The system (`target/fmu/calibration.ssp`, written by `pack`)
//! `trajectory` (JointTrajectory, `mode = "calibration"`: joints 1..n one at a time, a sine
//! with still phases) → `plant` (FlexibleJointArm, `seed = 1`, `temperature.varying = false`:
//! 25 °C, the issue's condition) → `calibrator` (JointStateEstimator, `mode = "calibrate"`,
//! `calibration.method = "tracked"`). The calibrator reads the plant's measured `q_meas[i]` and
//! `acc[i].{x,y,z}`, its truth `q[i]`, `qd[i]`, `qdd[i]` as the accurately known motion
//! (`q_ref[i]`, `qd_ref[i]`, `qdd_ref[i]`; the paper's external tracking), and the
//! trajectory's `excited_joint` (`calibration_joint`). Its `calibration.sensor_cutoff` is the
//! plant's `acc.cutoff` (0 when the plant's `acc.filter` is off): the calibrator runs the
//! sensor's own low-pass on its motion features. The SSP binds no String
//! (masters such as OMSimulator refuse String bindings): its calibration is the calibrator's
//! `cal[i].*` outputs, and `harness calibrate` adds `calibration.output_file` = `--out`. The calibrator's estimator is `kf` (encoder only: its estimates are not
//! used here and it does not need the sensor model being calibrated).
//!
//! The sequence ([`CalibrationSequence::default`], the values the calibration engineer found
//! to reach the targets): quarter moves of 1.5 s, still phases of 1 s, 3 cycles, amplitudes
//! `[0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0]` rad; 31 s per joint, **217 s simulated**. For FMUs
//! packed for another robot (n joints, [`CalibrateOptions::fmu_dir`]) the same timing with the
//! robot's amplitudes ([`CalibrationSequence::for_trajectory`]): 31 s per joint, n sensors. The run
//! stops at the trajectory's calculated parameter `duration` plus [`EXTRA_STEPS`]
//! communication steps (the last window closes when `excited_joint` returns to 0; the FMU
//! also writes the file at `fmi2Terminate`). Gauss–Seidel at 1 ms.
//!
//! # Scoring (per sensor i)
//! - truth: the plant's parameters `acc_true[i].{d,theta,r,alpha}` (start values of its
//!   modelDescription) and calculated parameters `acc_true[i].bias_{x,y,z}` (its seeded
//!   25 °C biases, read after initialization with the system's plant parameters);
//! - nominal: the calibrator's prior, the estimator's default `acc_pose[i].*`,
//!   `acc_bias[i].*` (= the plant's nominal mounting `acc_nominal[i].*`, bias 0);
//! - position error: `|^iX_S,true − ^iX_S,est|` with `^iX_S = [r, −d sin α, d cos α]` (eq. 7);
//! - orientation error: the angle of `R_trueᵀ R_est`, `R = Rx(α) Rz(θ)`;
//! - bias error: the norm of `b_true − b_est` over the **observable** axes (an unobservable
//!   axis is pinned to the nominal value by the calibrator and flagged; link 1's `b_x`, `b_z`
//!   are, its axis being vertical);
//! - PASS when position ≤ 1 mm, orientation ≤ 0.2°, bias ≤ 2 mg ([`TARGETS`]).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cosim::fmi::Fmu;
use cosim::model_description::ModelDescription;
use cosim::results::NoSink;
use cosim::ssp::SspPackage;
use cosim::system::{SystemError, components_from_ssp};
use cosim::{Master, MasterConfig, Order, ParameterValue, StepSchedule};
use estimator::calibration::{CalibrationFile, CalibrationFileError};
use kinematics::SensorPose;
use serde::{Deserialize, Serialize};

use crate::fmus::{AXES, CALIBRATOR_INSTANCE, PLANT_INSTANCE, POSE_FIELDS, TRAJECTORY_INSTANCE};
use crate::pack::{PackError, pack};
use crate::systems::{
    CalibrationSequence, EXTRA_STEPS, STEP, SystemsError, component_parameters, joint_count,
    read_model_description, sequence_duration, set_binding, start_value, true_sensor_bindings,
};
use crate::workspace::{Workspace, needs_pack};

/// 1 mg in m/s² (g = 9.81 m/s², the plant's convention).
pub const MG: f64 = 9.81e-3;

/// The accuracy targets of the issue.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Targets {
    /// Sensor position error \[mm\].
    pub position_mm: f64,
    /// Sensor orientation error \[°\].
    pub orientation_deg: f64,
    /// Bias error over the observable axes \[mg\].
    pub bias_mg: f64,
}

/// Position ≤ 1 mm, orientation ≤ 0.2°, bias ≤ 2 mg per sensor.
pub const TARGETS: Targets = Targets {
    position_mm: 1.0,
    orientation_deg: 0.2,
    bias_mg: 2.0,
};

/// Settings of [`calibrate`].
#[derive(Debug, Clone)]
pub struct CalibrateOptions {
    /// Where the calibration file goes.
    pub out: PathBuf,
    /// The plant's temperature cycle on (`temperature.varying = true`) instead of 25 °C.
    pub temperature_cycle: bool,
    /// The sequence; `None`: the one bound in `calibration.ssp` ([`CalibrationSequence::default`]).
    pub sequence: Option<CalibrationSequence>,
    /// `calibration.method` (`None`: the SSP's, `tracked`).
    pub method: Option<String>,
    /// Plant parameter overrides `(name, value)`, applied after the SSP's.
    pub plant_parameters: Vec<(String, ParameterValue)>,
    /// No progress bar.
    pub quiet: bool,
    /// Pack first when target/fmu is missing or stale (only for the workspace's target/fmu:
    /// FMUs in another `fmu_dir` are never packed here).
    pub pack_if_needed: bool,
    /// The folder of the packed FMUs and their `calibration.ssp` (`None`: the workspace's
    /// target/fmu, the default robot's; e.g. `target/fmu/<robot>` written by
    /// `harness pack --robot`).
    pub fmu_dir: Option<PathBuf>,
}

impl Default for CalibrateOptions {
    fn default() -> Self {
        Self {
            out: PathBuf::from("out/calibration.json"),
            temperature_cycle: false,
            sequence: None,
            method: None,
            plant_parameters: Vec::new(),
            quiet: false,
            pack_if_needed: true,
            fmu_dir: None,
        }
    }
}

/// Why the calibration failed.
#[derive(Debug, thiserror::Error)]
pub enum CalibrateError {
    /// Packing failed.
    #[error(transparent)]
    Pack(#[from] PackError),
    /// The calibration system or a packed FMU is unusable.
    #[error(transparent)]
    Systems(#[from] SystemsError),
    /// Loading or running the system failed.
    #[error(transparent)]
    System(#[from] SystemError),
    /// The SSP could not be read.
    #[error(transparent)]
    Ssp(#[from] cosim::ssp::SspError),
    /// The run failed.
    #[error(transparent)]
    Master(#[from] cosim::MasterError),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The calibration file is missing, malformed or incomplete.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The system lacks something the calibration needs.
    #[error("{0}")]
    Invalid(String),
    /// The FMU folder has no calibration.ssp (and is not the workspace's target/fmu, which
    /// would be packed).
    #[error(
        "{} not found: pack the FMUs for this robot first (`harness pack --robot ROBOT --out {}`)",
        ssp.display(),
        ssp.parent().map(Path::display).map(|d| d.to_string()).unwrap_or_default()
    )]
    NotPacked {
        /// The missing calibration.ssp.
        ssp: PathBuf,
    },
}

/// A sensor mounting (paper eq. 7; JSON fields `d`, `theta`, `r`, `alpha`) and its bias.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mounting {
    /// The pose `(d_S, θ_S, r_S, α_S)`.
    #[serde(flatten)]
    pub pose: SensorPose,
    /// Bias `[b_x, b_y, b_z]`, sensor axes \[m/s²\].
    pub bias: [f64; 3],
}

/// Errors of an estimate against the truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MountingError {
    /// `|^iX_S,true − ^iX_S,est|` \[mm\].
    pub position_mm: f64,
    /// Angle of `R_trueᵀ R_est` \[°\].
    pub orientation_deg: f64,
    /// Per axis `|b_true − b_est|` \[mg\].
    pub bias_axes_mg: [f64; 3],
    /// Norm of the bias error over the observable axes \[mg\].
    pub bias_mg: f64,
}

impl MountingError {
    /// `est` against `truth`; `bias_observable[a]` selects the axes of the bias norm.
    pub fn of(est: &Mounting, truth: &Mounting, bias_observable: [bool; 3]) -> Self {
        let position_mm = 1e3 * (truth.pose.position() - est.pose.position()).norm();
        let orientation_deg = (truth.pose.rotation().inverse() * est.pose.rotation())
            .angle()
            .to_degrees();
        let bias_axes_mg = std::array::from_fn(|a| (truth.bias[a] - est.bias[a]).abs() / MG);
        let bias_mg = (0..3)
            .filter(|&a| bias_observable[a])
            .map(|a| bias_axes_mg[a].powi(2))
            .sum::<f64>()
            .sqrt();
        Self {
            position_mm,
            orientation_deg,
            bias_axes_mg,
            bias_mg,
        }
    }

    /// Position, orientation and bias within `t`.
    pub fn passes(&self, t: &Targets) -> [bool; 3] {
        [
            self.position_mm <= t.position_mm,
            self.orientation_deg <= t.orientation_deg,
            self.bias_mg <= t.bias_mg,
        ]
    }
}

/// One sensor's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensorReport {
    /// Link 1..n.
    pub link: usize,
    /// The calibration's estimate.
    pub estimated: Mounting,
    /// The plant's truth.
    pub truth: Mounting,
    /// The prior (nominal mounting, nominal bias).
    pub nominal: Mounting,
    /// Posterior std of `[d, theta, r, alpha, b_x, b_y, b_z]`.
    pub std: [f64; 7],
    /// Observability of `[d, theta, r, alpha, b_x, b_y, b_z]`.
    pub observable: [bool; 7],
    /// RMS residual \[m/s²\].
    pub residual_rms: f64,
    /// The estimate's errors.
    pub error: MountingError,
    /// The nominal mounting's errors (what calibration improves on).
    pub nominal_error: MountingError,
    /// Position, orientation, bias within [`TARGETS`].
    pub pass: [bool; 3],
}

/// What [`calibrate`] produced.
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// The calibration file written.
    pub file: PathBuf,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// The trajectory's `duration` (s).
    pub sequence_duration: f64,
    /// Wall time of the co-simulation (s).
    pub wall_seconds: f64,
    /// The plant's temperature cycle was on.
    pub temperature_cycle: bool,
    /// Range of the plant's sensor temperature over the run (°C).
    pub temperature_range: (f64, f64),
    /// Whether the calibrator reported each sensor solved (`cal[i].converged`) at the end, one
    /// entry per link 1..n.
    pub converged: Vec<bool>,
    /// Per sensor.
    pub sensors: Vec<SensorReport>,
}

impl CalibrationReport {
    /// Every sensor within every target.
    pub fn all_pass(&self) -> bool {
        self.sensors.iter().all(|s| s.pass.iter().all(|p| *p))
    }

    /// The printed table.
    pub fn format(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "calibration: {:.3} s simulated (sequence {:.3} s) in {:.2} s wall ({:.1}x real time), \
             sensor temperature {:.1}..{:.1} °C{}",
            self.simulated_seconds,
            self.sequence_duration,
            self.wall_seconds,
            self.simulated_seconds / self.wall_seconds.max(1e-9),
            self.temperature_range.0,
            self.temperature_range.1,
            if self.temperature_cycle {
                " (temperature cycle ON)"
            } else {
                ""
            }
        );
        let _ = writeln!(
            s,
            "targets: position <= {} mm, orientation <= {}°, bias <= {} mg (observable axes)",
            TARGETS.position_mm, TARGETS.orientation_deg, TARGETS.bias_mg
        );
        for r in &self.sensors {
            let _ = writeln!(
                s,
                "\nsensor {} (residual {:.4} m/s², {}):",
                r.link,
                r.residual_rms,
                if self.converged.get(r.link - 1).copied().unwrap_or(false) {
                    "converged"
                } else {
                    "NOT converged"
                }
            );
            let _ = writeln!(
                s,
                "  {:<9} {:>10} {:>10} {:>10} {:>10} {:>9} {:>9} {:>9}",
                "", "d [mm]", "θ [°]", "r [mm]", "α [°]", "b_x [mg]", "b_y [mg]", "b_z [mg]"
            );
            for (name, m) in [
                ("estimated", &r.estimated),
                ("true", &r.truth),
                ("nominal", &r.nominal),
            ] {
                let _ = writeln!(
                    s,
                    "  {:<9} {:>10.3} {:>10.4} {:>10.3} {:>10.4} {:>9.3} {:>9.3} {:>9.3}",
                    name,
                    1e3 * m.pose.d,
                    m.pose.theta.to_degrees(),
                    1e3 * m.pose.r,
                    m.pose.alpha.to_degrees(),
                    m.bias[0] / MG,
                    m.bias[1] / MG,
                    m.bias[2] / MG
                );
            }
            let _ = writeln!(
                s,
                "  {:<9} {:>10.3} {:>10.4} {:>10.3} {:>10.4} {:>9.3} {:>9.3} {:>9.3}",
                "± std",
                1e3 * r.std[0],
                r.std[1].to_degrees(),
                1e3 * r.std[2],
                r.std[3].to_degrees(),
                r.std[4] / MG,
                r.std[5] / MG,
                r.std[6] / MG
            );
            let flags: Vec<&str> = ["d", "θ", "r", "α", "b_x", "b_y", "b_z"]
                .iter()
                .zip(r.observable)
                .filter(|(_, o)| !o)
                .map(|(n, _)| *n)
                .collect();
            let _ = writeln!(
                s,
                "  observable: {}",
                if flags.is_empty() {
                    "all".to_owned()
                } else {
                    format!(
                        "all but {} (pinned to nominal{})",
                        flags.join(", "),
                        if flags.iter().any(|f| f.starts_with("b_")) {
                            "; unobservable bias axes are left out of the bias error"
                        } else {
                            ""
                        }
                    )
                }
            );
            let verdict = |ok: bool| if ok { "PASS" } else { "FAIL" };
            let e = &r.error;
            let _ = writeln!(
                s,
                "  error: position {:.3} mm {}, orientation {:.3}° {}, bias {:.3} mg {} \
                 (axes {:.3} {:.3} {:.3}); nominal was {:.3} mm, {:.3}°, {:.3} mg",
                e.position_mm,
                verdict(r.pass[0]),
                e.orientation_deg,
                verdict(r.pass[1]),
                e.bias_mg,
                verdict(r.pass[2]),
                e.bias_axes_mg[0],
                e.bias_axes_mg[1],
                e.bias_axes_mg[2],
                r.nominal_error.position_mm,
                r.nominal_error.orientation_deg,
                r.nominal_error.bias_mg,
            );
        }
        let failed: Vec<String> = self
            .sensors
            .iter()
            .filter(|r| !r.pass.iter().all(|p| *p))
            .map(|r| r.link.to_string())
            .collect();
        let _ = writeln!(
            s,
            "\n{}",
            if failed.is_empty() {
                "every sensor PASSES".to_owned()
            } else {
                format!("sensors FAILING a target: {}", failed.join(", "))
            }
        );
        s
    }
}

/// The estimator's default sensors (`acc_pose[i].*`, `acc_bias[i].*` start values, i = 1..n):
/// the calibrator's prior.
fn nominal_sensors(estimator: &ModelDescription, n: usize) -> Result<Vec<Mounting>, SystemsError> {
    (1..=n)
        .map(|i| {
            let p = |f: &str| start_value(estimator, &format!("acc_pose[{i}].{f}"));
            let b = |a: &str| start_value(estimator, &format!("acc_bias[{i}].{a}"));
            Ok(Mounting {
                pose: SensorPose {
                    d: p("d")?,
                    theta: p("theta")?,
                    r: p("r")?,
                    alpha: p("alpha")?,
                },
                bias: [b("x")?, b("y")?, b("z")?],
            })
        })
        .collect()
}

/// The plant's true sensors for its parameters `plant_parameters` (see the module docs), one
/// per joint of the plant.
fn true_sensors(
    plant: &Fmu,
    path: &Path,
    plant_parameters: &[(String, ParameterValue)],
) -> Result<Vec<Mounting>, SystemsError> {
    let n = joint_count(plant.model_description())?;
    let bindings = true_sensor_bindings(plant, path, plant_parameters, 0.0)?;
    let get = |name: String| {
        bindings
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
            .ok_or_else(|| SystemsError::Invalid {
                model: plant.model_description().model_name.clone(),
                message: format!("no {name}"),
            })
    };
    (1..=n)
        .map(|i| {
            let [d, theta, r, alpha] = POSE_FIELDS.map(|f| get(format!("acc_pose[{i}].{f}")));
            let [x, y, z] = AXES.map(|a| get(format!("acc_bias[{i}].{a}")));
            Ok(Mounting {
                pose: SensorPose {
                    d: d?,
                    theta: theta?,
                    r: r?,
                    alpha: alpha?,
                },
                bias: [x?, y?, z?],
            })
        })
        .collect()
}

/// Scores `file` against `truth` and `nominal` (one entry per link, in link order: links
/// 1..n, n = `truth.len()`).
pub fn score(
    file: &CalibrationFile,
    truth: &[Mounting],
    nominal: &[Mounting],
) -> Vec<SensorReport> {
    (1..=truth.len())
        .filter_map(|link| {
            let s = file.sensors.iter().find(|s| s.link == link)?;
            let estimated = Mounting {
                pose: s.pose,
                bias: s.bias,
            };
            let (truth, nominal) = (truth.get(link - 1)?, nominal.get(link - 1)?);
            let bias_observable = [s.observable[4], s.observable[5], s.observable[6]];
            let error = MountingError::of(&estimated, truth, bias_observable);
            Some(SensorReport {
                link,
                estimated,
                truth: *truth,
                nominal: *nominal,
                std: s.std,
                observable: s.observable,
                residual_rms: s.residual_rms,
                error,
                nominal_error: MountingError::of(nominal, truth, bias_observable),
                pass: error.passes(&TARGETS),
            })
        })
        .collect()
}

/// Runs the calibration system (`<fmu_dir>/calibration.ssp`, default target/fmu; packing
/// target/fmu first when `pack_if_needed` and it is missing or stale) to the trajectory's
/// `duration` + [`EXTRA_STEPS`] steps, checks that the calibration file was written with an
/// entry for each of the n sensors, and scores it.
pub fn calibrate(
    ws: &Workspace,
    opts: &CalibrateOptions,
) -> Result<CalibrationReport, CalibrateError> {
    let workspace_fmus = opts
        .fmu_dir
        .as_deref()
        .is_none_or(|d| d == ws.fmu_dir().as_path());
    let ssp = match &opts.fmu_dir {
        Some(dir) => dir.join("calibration.ssp"),
        None => ws.calibration_ssp(),
    };
    if workspace_fmus && opts.pack_if_needed && (needs_pack(ws) || !ssp.is_file()) {
        log::info!("target/fmu is missing or stale: packing first");
        pack(ws, true)?;
    }
    if !workspace_fmus && !ssp.is_file() {
        return Err(CalibrateError::NotPacked { ssp });
    }
    let mut pkg = SspPackage::open(&ssp)?;
    let out = std::path::absolute(&opts.out).map_err(|source| CalibrateError::Io {
        path: opts.out.clone(),
        source,
    })?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(|source| CalibrateError::Io {
            path: dir.to_owned(),
            source,
        })?;
    }
    match std::fs::remove_file(&out) {
        Ok(()) => {}
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(source) => {
            return Err(CalibrateError::Io {
                path: out.clone(),
                source,
            });
        }
    }
    let out_text = out
        .to_str()
        .ok_or_else(|| CalibrateError::Invalid(format!("{} is not valid UTF-8", out.display())))?;
    {
        let ssd = &mut pkg.ssd;
        set_binding(
            ssd,
            CALIBRATOR_INSTANCE,
            "calibration.output_file",
            ParameterValue::String(out_text.to_owned()),
        );
        if opts.temperature_cycle {
            set_binding(
                ssd,
                PLANT_INSTANCE,
                "temperature.varying",
                ParameterValue::Boolean(true),
            );
        }
        if let Some(m) = &opts.method {
            set_binding(
                ssd,
                CALIBRATOR_INSTANCE,
                "calibration.method",
                ParameterValue::String(m.clone()),
            );
        }
        for (n, v) in &opts.plant_parameters {
            set_binding(ssd, PLANT_INSTANCE, n, v.clone());
        }
        if let Some(seq) = &opts.sequence {
            set_binding(
                ssd,
                TRAJECTORY_INSTANCE,
                "calibration.move_duration",
                ParameterValue::Real(seq.move_duration),
            );
            set_binding(
                ssd,
                TRAJECTORY_INSTANCE,
                "calibration.still_duration",
                ParameterValue::Real(seq.still_duration),
            );
            set_binding(
                ssd,
                TRAJECTORY_INSTANCE,
                "calibration.cycles",
                ParameterValue::Integer(seq.cycles),
            );
            for (i, a) in seq.amplitude.iter().enumerate() {
                set_binding(
                    ssd,
                    TRAJECTORY_INSTANCE,
                    &format!("calibration.amplitude[{}]", i + 1),
                    ParameterValue::Real(*a),
                );
            }
        }
    }
    let source = |inst: &str| -> Result<PathBuf, CalibrateError> {
        pkg.ssd
            .components
            .iter()
            .find(|c| c.name == inst)
            .map(|c| pkg.component_source(c))
            .ok_or_else(|| {
                CalibrateError::Invalid(format!("{} has no component {inst:?}", ssp.display()))
            })
    };
    let (traj_path, plant_path, est_path) = (
        source(TRAJECTORY_INSTANCE)?,
        source(PLANT_INSTANCE)?,
        source(CALIBRATOR_INSTANCE)?,
    );
    let load = |path: &Path| {
        Fmu::from_file(path).map_err(|source| SystemsError::Load {
            fmu: path.to_owned(),
            source,
        })
    };
    let trajectory = load(&traj_path)?;
    let plant = load(&plant_path)?;
    let estimator_md = read_model_description(&est_path)?;
    let n = crate::systems::check_joint_counts(
        trajectory.model_description(),
        plant.model_description(),
        &estimator_md,
    )?;
    if let Some(seq) = &opts.sequence
        && seq.joints() != n
    {
        return Err(CalibrateError::Invalid(format!(
            "the calibration sequence has {} amplitudes, the FMUs of {} have {n} joints",
            seq.joints(),
            ssp.display()
        )));
    }
    let duration = sequence_duration(&pkg.ssd, &trajectory, &traj_path)?;
    let plant_params = component_parameters(&pkg.ssd, PLANT_INSTANCE);
    let truth = true_sensors(&plant, &plant_path, &plant_params)?;
    let nominal = nominal_sensors(&estimator_md, n)?;
    for (i, n) in nominal.iter().enumerate() {
        let md = plant.model_description();
        let plant_nominal =
            POSE_FIELDS.map(|f| start_value(md, &format!("acc_nominal[{}].{f}", i + 1)).ok());
        let mine = [n.pose.d, n.pose.theta, n.pose.r, n.pose.alpha];
        if plant_nominal
            .iter()
            .zip(mine)
            .any(|(p, m)| p.is_some_and(|p| (p - m).abs() > 1e-12))
        {
            log::warn!(
                "sensor {}: the estimator's default mounting {mine:?} is not the plant's nominal \
                 {plant_nominal:?}",
                i + 1
            );
        }
    }
    drop(trajectory);
    drop(plant);

    let stop = duration + EXTRA_STEPS as f64 * STEP;
    let components = components_from_ssp(&pkg, false)?;
    let mut master = Master::new(
        components,
        &pkg.ssd.connections,
        MasterConfig {
            start_time: 0.0,
            stop_time: stop,
            schedule: StepSchedule::Fixed(STEP),
            order: Order::GaussSeidel,
            record: vec![
                format!("{PLANT_INSTANCE}.temperature"),
                format!("{TRAJECTORY_INSTANCE}.excited_joint"),
                format!("{CALIBRATOR_INSTANCE}.cal[*].converged"),
            ],
            record_nothing: false,
            progress: !opts.quiet,
        },
    )?;
    let mut results = master.new_results();
    let started = Instant::now();
    // One row per simulated second is enough: only the last one and the temperature's range
    // are used.
    // Producers and pure consumers on two threads when the system has both (the same rows).
    let every = (1.0 / STEP).round() as usize;
    let stats = master.run_with_sink_pipelined(&mut results, every, &mut NoSink)?;
    let wall_seconds = started.elapsed().as_secs_f64();
    drop(master);
    let temperature = results
        .column(&format!("{PLANT_INSTANCE}.temperature"))
        .unwrap_or_default();
    let temperature_range = temperature
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
            (a.min(t), b.max(t))
        });
    let converged = (1..=n)
        .map(|i| {
            results
                .column(&format!("{CALIBRATOR_INSTANCE}.cal[{i}].converged"))
                .and_then(|c| c.last().copied())
                .is_some_and(|v| v == 1.0)
        })
        .collect();
    if !out.is_file() {
        return Err(CalibrateError::File {
            path: out,
            message: "the calibrator did not write the calibration file".into(),
        });
    }
    let file = read_calibration_file(&out, n)?;
    let sensors = score(&file, &truth, &nominal);
    Ok(CalibrationReport {
        file: out,
        simulated_seconds: stats.end_time,
        sequence_duration: duration,
        wall_seconds,
        temperature_cycle: opts.temperature_cycle,
        temperature_range,
        converged,
        sensors,
    })
}

/// Reads the calibration file at `path` (format of [`estimator::calibration`]) for a robot of
/// `n` joints and checks that it has an entry for every link 1..n (the demo's EKF needs all of
/// them) and none beyond.
pub fn read_calibration_file(path: &Path, n: usize) -> Result<CalibrationFile, CalibrateError> {
    let bad = |message: String| CalibrateError::File {
        path: path.to_owned(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|source| CalibrateError::Io {
        path: path.to_owned(),
        source,
    })?;
    let file = CalibrationFile::from_json_for(&text, n)
        .map_err(|e: CalibrationFileError| bad(e.to_string()))?;
    let missing: Vec<usize> = (1..=n)
        .filter(|&link| !file.sensors.iter().any(|s| s.link == link))
        .collect();
    if !missing.is_empty() {
        return Err(bad(format!(
            "no entry for link(s) {missing:?} (one per link 1..{n} expected)"
        )));
    }
    Ok(file)
}
