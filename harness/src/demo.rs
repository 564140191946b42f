//! The default study (`harness demo`): pack if needed, calibrate if needed, run the study
//! system for 20 s at 1 ms, and report q̇/q̈ errors of every estimator against the plant's
//! truth.
//!
//! Calibration: `out/calibration.json` ([`DemoOptions::calibration_file`]) is reused when it
//! is newer than every packed FMU in target/fmu (and reads as a complete calibration file);
//! otherwise [`crate::calibrate::calibrate`] runs first (217 s simulated, ~3 s wall).
//!
//! The study system ([`study_ssd`]) is `target/fmu/default.ssp` with two more EKFs, six
//! estimators reading the same plant outputs in one run ([`STUDY_ESTIMATORS`]):
//! - `ekf`: the calibrated sensors (`calibration_file` = the calibration file; the estimator's
//!   nominal defaults for anything the file lacks);
//! - `ekf_true`: the plant's true mounting and 25 °C biases (default.ssp's `ekf` bindings);
//! - `ekf_nominal`: the estimator's defaults, the plant's nominal mounting, bias 0;
//! - `kf`, `fd_butterworth`, `fd` as in default.ssp.
//!
//! Writes to the output folder (default `out/demo`): `results.csv`, `metrics.json`,
//! `qd_joint<i>.png` / `qdd_joint<i>.png` (truth and every estimate, whole run plus a zoomed
//! 0.5 s window in the middle) and `error_qd.png` / `error_qdd.png` (estimate − truth per
//! estimator, one panel each, all joints).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::calibrate::{CalibrateError, CalibrateOptions, CalibrationFile, CalibrationReport};
use crate::master::{Component, Master, Order, ParameterValue, StepSchedule};
use crate::metrics::{MetricsConfig, MetricsError, StudyMetrics, study_metrics};
use crate::pack::{JOINTS, OUR_FMUS, PLANT_INSTANCE, PackError, Workspace, needs_pack, pack};
use crate::plot::{Panel, PlotError, Series, YAxis, plot_panels};
use crate::results::Results;
use crate::ssp::{Ssd, SspPackage};
use crate::system::{RunOptions, SystemError, load_package_with};

/// The estimator instances of the study system, in table order (see the module docs).
pub const STUDY_ESTIMATORS: [&str; 6] = [
    "ekf",
    "ekf_true",
    "ekf_nominal",
    "kf",
    "fd_butterworth",
    "fd",
];

/// The EKF with the calibrated sensors.
pub const EKF_CALIBRATED: &str = "ekf";
/// The EKF with the plant's true sensors.
pub const EKF_TRUE: &str = "ekf_true";
/// The EKF with the nominal sensors.
pub const EKF_NOMINAL: &str = "ekf_nominal";

/// Settings of the default study.
#[derive(Debug, Clone)]
pub struct DemoOptions {
    /// Stop time (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step: f64,
    /// Output folder.
    pub out_dir: PathBuf,
    /// Step order.
    pub order: Order,
    /// No progress bar.
    pub quiet: bool,
    /// Pack even if target/fmu looks fresh.
    pub force_pack: bool,
    /// Never pack: run target/fmu/default.ssp as it is (wins over `force_pack`).
    pub no_pack: bool,
    /// Metric settings.
    pub metrics: MetricsConfig,
    /// The calibration file: reused when newer than the packed FMUs, else written by a
    /// calibration run first.
    pub calibration_file: PathBuf,
    /// Calibrate even if the calibration file looks fresh.
    pub recalibrate: bool,
}

impl Default for DemoOptions {
    fn default() -> Self {
        Self {
            stop_time: 20.0,
            step: 1e-3,
            out_dir: PathBuf::from("out/demo"),
            order: Order::GaussSeidel,
            quiet: false,
            force_pack: false,
            no_pack: false,
            metrics: MetricsConfig::default(),
            calibration_file: PathBuf::from("out/calibration.json"),
            recalibrate: false,
        }
    }
}

/// Why the study failed.
#[derive(Debug, thiserror::Error)]
pub enum DemoError {
    /// Packing failed.
    #[error("pack")]
    Pack(#[from] PackError),
    /// The calibration failed.
    #[error("calibration")]
    Calibrate(#[from] CalibrateError),
    /// The study system could not be built from default.ssp.
    #[error("{0}")]
    Study(String),
    /// The run failed.
    #[error("run")]
    System(#[from] SystemError),
    /// A needed column is missing.
    #[error("metrics")]
    Metrics(#[from] MetricsError),
    /// A figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// Writing an output failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// What the study produced.
#[derive(Debug)]
pub struct DemoReport {
    /// The error figures.
    pub metrics: StudyMetrics,
    /// The printed table.
    pub table: String,
    /// Every file written.
    pub files: Vec<PathBuf>,
    /// Wall time of the co-simulation (s).
    pub wall_seconds: f64,
    /// Wall time of every stage.
    pub timings: DemoTimings,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// The calibration file the `ekf` instance used.
    pub calibration_file: PathBuf,
    /// The calibration run, when the cached file was not fresh.
    pub calibration: Option<CalibrationReport>,
}

/// Wall time of each stage of [`demo`] (s). The CSV, the metrics and the figures (q̇ and q̈
/// apart) are produced on parallel threads, so `total` is less than the sum of the stages.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct DemoTimings {
    /// Packing (0 when target/fmu was fresh).
    pub pack: f64,
    /// Calibrating (0 when the cached calibration file was fresh).
    pub calibrate: f64,
    /// Opening the SSP, unpacking and loading the FMUs, instantiating.
    pub load: f64,
    /// The co-simulation: initialization, loop, terminate.
    pub cosim: f64,
    /// Writing results.csv.
    pub csv: f64,
    /// metrics.json.
    pub metrics: f64,
    /// The PNG figures.
    pub plots: f64,
    /// CSV, metrics and figures together (they run in parallel).
    pub post: f64,
    /// Everything after packing and calibrating.
    pub total: f64,
}

/// Variables the study records.
pub fn recorded_patterns() -> Vec<String> {
    [
        "plant.q[*]",
        "plant.qd[*]",
        "plant.qdd[*]",
        "*.q_hat[*]",
        "*.qd_hat[*]",
        "*.qdd_hat[*]",
    ]
    .into_iter()
    .map(String::from)
    .collect()
}

/// True when `file` exists, reads as a complete calibration file and is newer than every
/// packed FMU in target/fmu (a missing FMU makes it stale).
pub fn calibration_is_fresh(ws: &Workspace, file: &Path) -> bool {
    let Ok(written) = std::fs::metadata(file).and_then(|m| m.modified()) else {
        return false;
    };
    let fmus_older = OUR_FMUS.iter().all(|c| {
        std::fs::metadata(ws.fmu_dir().join(format!("{}.fmu", c.model_identifier)))
            .and_then(|m| m.modified())
            .is_ok_and(|packed| packed < written)
    });
    fmus_older && CalibrationFile::read(file).is_ok()
}

/// Makes sure the calibration file is there and fresh ([`calibration_is_fresh`]), running the
/// calibration otherwise (or when `opts.recalibrate`). Returns the file (absolute) and the
/// calibration report when it ran.
pub fn ensure_calibration(
    ws: &Workspace,
    opts: &DemoOptions,
) -> Result<(PathBuf, Option<CalibrationReport>), DemoError> {
    let file = std::path::absolute(&opts.calibration_file).map_err(|source| DemoError::Io {
        path: opts.calibration_file.clone(),
        source,
    })?;
    if !opts.recalibrate && calibration_is_fresh(ws, &file) {
        log::info!("reusing {} (newer than the packed FMUs)", file.display());
        return Ok((file, None));
    }
    log::info!(
        "{} is missing or older than the packed FMUs: calibrating first",
        file.display()
    );
    let report = crate::calibrate::calibrate(
        ws,
        &CalibrateOptions {
            out: file.clone(),
            quiet: opts.quiet,
            pack_if_needed: !opts.no_pack,
            ..CalibrateOptions::default()
        },
    )?;
    Ok((file, Some(report)))
}

/// The study system from default.ssp's SSD (see the module docs): `ekf` gets
/// `calibration_file` instead of the true-sensor bindings, which go to a copy named
/// `ekf_true`; `ekf_nominal` is an `ekf` without sensor bindings; both copies receive the
/// same plant outputs as `ekf`.
pub fn study_ssd(default: &Ssd, calibration_file: &Path) -> Result<Ssd, DemoError> {
    let mut ssd = default.clone();
    let Some(k) = ssd.components.iter().position(|c| c.name == EKF_CALIBRATED) else {
        return Err(DemoError::Study(
            "default.ssp has no component \"ekf\"".into(),
        ));
    };
    let file = calibration_file.to_str().ok_or_else(|| {
        DemoError::Study(format!("{} is not valid UTF-8", calibration_file.display()))
    })?;
    let ekf = ssd.components[k].clone();
    let is_sensor = |n: &str| n.starts_with("acc_pose[") || n.starts_with("acc_bias[");
    let mut truth = ekf.clone();
    truth.name = EKF_TRUE.into();
    let mut nominal = ekf.clone();
    nominal.name = EKF_NOMINAL.into();
    nominal.parameters.retain(|(n, _)| !is_sensor(n));
    nominal.connectors.retain(|c| !is_sensor(&c.name));
    let calibrated = &mut ssd.components[k];
    calibrated.parameters.retain(|(n, _)| !is_sensor(n));
    calibrated.connectors.retain(|c| !is_sensor(&c.name));
    calibrated.parameters.push((
        "calibration_file".into(),
        ParameterValue::String(file.to_owned()),
    ));
    calibrated.connectors.push(crate::ssp::Connector {
        name: "calibration_file".into(),
        kind: crate::ssp::ConnectorKind::Parameter,
        connector_type: Some(crate::ssp::ConnectorType::String),
    });
    ssd.components.insert(k + 1, truth);
    ssd.components.insert(k + 2, nominal);
    let extra: Vec<_> = ssd
        .connections
        .iter()
        .filter(|c| c.to_instance == EKF_CALIBRATED)
        .flat_map(|c| {
            [EKF_TRUE, EKF_NOMINAL].map(|to| crate::master::Connection {
                to_instance: to.into(),
                ..c.clone()
            })
        })
        .collect();
    ssd.connections.extend(extra);
    ssd.name = "qddot-study".into();
    Ok(ssd)
}

/// Opens default.ssp, turns it into the study system ([`study_ssd`]) and builds its master,
/// passing every component through `wrap`.
pub fn load_study_with(
    ws: &Workspace,
    calibration_file: &Path,
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), DemoError> {
    let mut pkg = SspPackage::open(&ws.default_ssp()).map_err(SystemError::from)?;
    pkg.ssd = study_ssd(&pkg.ssd, calibration_file)?;
    Ok(load_package_with(pkg, opts, wrap)?)
}

/// Runs the default study.
pub fn demo(ws: &Workspace, opts: &DemoOptions) -> Result<DemoReport, DemoError> {
    let mut timings = DemoTimings::default();
    let started = Instant::now();
    if !opts.no_pack && (opts.force_pack || needs_pack(ws)) {
        log::info!("target/fmu is missing or stale: packing first");
        pack(ws, true)?;
    }
    timings.pack = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let (calibration_file, calibration) = ensure_calibration(ws, opts)?;
    timings.calibrate = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let csv = opts.out_dir.join("results.csv");
    let (_pkg, mut master) = load_study_with(
        ws,
        &calibration_file,
        RunOptions {
            start_time: Some(0.0),
            stop_time: Some(opts.stop_time),
            schedule: StepSchedule::Fixed(opts.step),
            order: opts.order,
            record: recorded_patterns(),
            progress: !opts.quiet,
            fmu_logging: false,
            parameters: Vec::new(),
        },
        |c| c,
    )?;
    timings.load = started.elapsed().as_secs_f64();
    let mut results = master.new_results();
    let stats = match master.run(&mut results) {
        Ok(stats) => stats,
        Err(error) => {
            // Keep what was recorded before the failure.
            write_csv(&results, &csv)?;
            return Err(SystemError::Run {
                error,
                csv,
                rows: results.len(),
            }
            .into());
        }
    };
    timings.cosim = stats.wall_seconds;
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| DemoError::Io {
        path: opts.out_dir.clone(),
        source,
    })?;
    // The CSV, the metrics and the figures are produced on their own threads (they only read
    // the results).
    let post = Instant::now();
    let (csv_done, metrics, plots) = std::thread::scope(|scope| {
        let writer = scope.spawn(|| {
            let t = Instant::now();
            write_csv(&results, &csv).map(|()| t.elapsed().as_secs_f64())
        });
        let metrics = scope.spawn(|| {
            let t = Instant::now();
            study_metrics(
                &results,
                PLANT_INSTANCE,
                &STUDY_ESTIMATORS,
                JOINTS,
                &opts.metrics,
            )
            .map(|m| (m, t.elapsed().as_secs_f64()))
        });
        let t = Instant::now();
        let plots = write_plots(
            &results,
            &opts.out_dir,
            opts.stop_time,
            opts.metrics.skip_initial,
        )
        .map(|f| (f, t.elapsed().as_secs_f64()));
        let csv_done = writer.join().unwrap_or_else(|_| {
            Err(DemoError::Io {
                path: csv.clone(),
                source: std::io::Error::other("the CSV writer panicked"),
            })
        });
        let metrics = metrics.join().unwrap_or_else(|_| {
            Err(MetricsError::MissingColumn(
                "(the metrics thread panicked)".into(),
            ))
        });
        (csv_done, metrics, plots)
    });
    timings.post = post.elapsed().as_secs_f64();
    timings.csv = csv_done?;
    let (metrics, metrics_seconds) = metrics?;
    let mut files = vec![csv];
    let json_path = opts.out_dir.join("metrics.json");
    let json = serde_json::to_string_pretty(&metrics).unwrap_or_default();
    std::fs::write(&json_path, json).map_err(|source| DemoError::Io {
        path: json_path.clone(),
        source,
    })?;
    files.push(json_path);
    timings.metrics = metrics_seconds;
    let (figures, plot_seconds) = plots?;
    files.extend(figures);
    timings.plots = plot_seconds;
    timings.total = started.elapsed().as_secs_f64();
    Ok(DemoReport {
        table: format_table(&metrics),
        metrics,
        files,
        wall_seconds: stats.wall_seconds,
        timings,
        simulated_seconds: stats.end_time - results.time().first().copied().unwrap_or(0.0),
        calibration_file,
        calibration,
    })
}

fn write_csv(results: &Results, csv: &Path) -> Result<(), DemoError> {
    results.write_csv(csv).map_err(|source| DemoError::Io {
        path: csv.to_owned(),
        source,
    })
}

/// Per-joint RMSE table of q̇ and q̈ for every estimator, with the ratios EKF/KF and
/// EKF/best baseline (the best of kf, fd_butterworth and fd for that joint).
pub fn format_table(m: &StudyMetrics) -> String {
    let mut s = String::new();
    let names: Vec<&String> = m.estimators.keys().collect();
    let order: Vec<&str> = STUDY_ESTIMATORS
        .iter()
        .copied()
        .filter(|e| names.iter().any(|n| n == e))
        .collect();
    for (title, unit, pick) in [("q̇ RMSE", "rad/s", 0usize), ("q̈ RMSE", "rad/s²", 1usize)] {
        let _ = writeln!(s, "{title} [{unit}]");
        let _ = write!(s, "{:>5}", "joint");
        for e in &order {
            let _ = write!(s, " {e:>14}");
        }
        let _ = writeln!(s, " {:>8} {:>14}", "EKF/KF", "EKF/best base");
        for j in 0..m.joints {
            let val = |e: &str| {
                m.estimators.get(e).map_or(f64::NAN, |x| {
                    if pick == 0 {
                        x.qd[j].rmse
                    } else {
                        x.qdd[j].rmse
                    }
                })
            };
            let _ = write!(s, "{:>5}", j + 1);
            for e in &order {
                let _ = write!(s, " {:>14.6e}", val(e));
            }
            let ekf = val("ekf");
            let best = ["kf", "fd_butterworth", "fd"]
                .iter()
                .map(|e| val(e))
                .filter(|v| v.is_finite())
                .fold(f64::INFINITY, f64::min);
            let _ = writeln!(s, " {:>8.3} {:>14.3}", ekf / val("kf"), ekf / best);
        }
        s.push('\n');
    }
    s.push_str(&format_ekf_comparison(m));
    s
}

/// Calibrated, true and nominal sensors compared: per joint the q̇ and q̈ RMSE of `ekf`,
/// `ekf_true` and `ekf_nominal` with the ratios ekf/ekf_true and ekf_nominal/ekf_true, then
/// the RMS over the joints (empty when the three are not all in `m`).
pub fn format_ekf_comparison(m: &StudyMetrics) -> String {
    let mut s = String::new();
    let (Some(cal), Some(truth), Some(nominal)) = (
        m.estimators.get(EKF_CALIBRATED),
        m.estimators.get(EKF_TRUE),
        m.estimators.get(EKF_NOMINAL),
    ) else {
        return s;
    };
    let _ = writeln!(
        s,
        "EKF with calibrated ({EKF_CALIBRATED}), true ({EKF_TRUE}) and nominal ({EKF_NOMINAL}) sensors"
    );
    for (title, unit, pick) in [("q̇ RMSE", "rad/s", 0usize), ("q̈ RMSE", "rad/s²", 1usize)] {
        let val = |e: &crate::metrics::EstimatorMetrics, j: usize| {
            if pick == 0 {
                e.qd[j].rmse
            } else {
                e.qdd[j].rmse
            }
        };
        let _ = writeln!(s, "{title} [{unit}]");
        let _ = writeln!(
            s,
            "{:>5} {:>14} {:>14} {:>14} {:>10} {:>14}",
            "joint", EKF_CALIBRATED, EKF_TRUE, EKF_NOMINAL, "cal/true", "nominal/true"
        );
        let mut sums = [0.0f64; 3];
        let mut log_ratios = [0.0f64; 2];
        let mut within = 0;
        for j in 0..m.joints {
            let v = [val(cal, j), val(truth, j), val(nominal, j)];
            for (a, x) in sums.iter_mut().zip(v) {
                *a += x * x;
            }
            log_ratios[0] += (v[0] / v[1]).ln();
            log_ratios[1] += (v[2] / v[1]).ln();
            if v[0] <= 1.1 * v[1] {
                within += 1;
            }
            let _ = writeln!(
                s,
                "{:>5} {:>14.6e} {:>14.6e} {:>14.6e} {:>10.3} {:>14.3}",
                j + 1,
                v[0],
                v[1],
                v[2],
                v[0] / v[1],
                v[2] / v[1]
            );
        }
        let n = m.joints.max(1) as f64;
        let rms = sums.map(|x| (x / n).sqrt());
        let _ = writeln!(
            s,
            "{:>5} {:>14.6e} {:>14.6e} {:>14.6e} {:>10.3} {:>14.3}",
            "all",
            rms[0],
            rms[1],
            rms[2],
            rms[0] / rms[1],
            rms[2] / rms[1]
        );
        let geo = log_ratios.map(|x| (x / n).exp());
        let _ = writeln!(
            s,
            "{:>5} {:>14} {:>14} {:>14} {:>10.3} {:>14.3}",
            "geo", "", "", "", geo[0], geo[1]
        );
        let _ = writeln!(
            s,
            "(all: RMS over the joints; geo: geometric mean of the per-joint ratios)\n\
             calibrated within 10 % of true on {within} of {} joints\n",
            m.joints
        );
    }
    s
}

/// An estimate whose RMS error (over the scored part of the run) exceeds this fraction of
/// the truth's range, or [`OMIT_ABOVE_BEST_FACTOR`] times the best estimate's, is left out of
/// the estimate-vs-truth panels (it would only paint them: a raw finite-difference q̈ is
/// ±2000 rad/s² against a truth of a few rad/s²) and named in their legend instead; it stays
/// in the error figure.
pub const OMIT_ABOVE_RANGE_FRACTION: f64 = 0.5;

/// See [`OMIT_ABOVE_RANGE_FRACTION`].
pub const OMIT_ABOVE_BEST_FACTOR: f64 = 10.0;

/// Window of the moving RMS error in the error figures (s).
pub const ERROR_WINDOW: f64 = 0.1;

/// The figures described in the module docs; returns the files written.
pub fn write_plots(
    results: &Results,
    dir: &Path,
    stop_time: f64,
    skip_initial: f64,
) -> Result<Vec<PathBuf>, DemoError> {
    let time = results.time();
    let t_end = time.last().copied().unwrap_or(stop_time);
    let t_start = time.first().copied().unwrap_or(0.0);
    let mid = 0.5 * (t_start + t_end);
    let zoom = (mid, (mid + 0.5).min(t_end));
    let scored = time.partition_point(|&t| t < t_start + skip_initial - 1e-12);
    let dt = if time.len() > 1 {
        (t_end - t_start) / (time.len() - 1) as f64
    } else {
        1.0
    };
    let window = ((ERROR_WINDOW / dt).round() as usize).max(1);
    let estimators: Vec<&str> = STUDY_ESTIMATORS
        .iter()
        .copied()
        .filter(|e| results.column_index(&format!("{e}.qd_hat[1]")).is_some())
        .collect();
    // q̇ and q̈ figures on two threads (PNG encoding dominates).
    let quantity =
        |(q, est_suffix, sym, unit): (&str, &str, &str, &str)| -> Result<Vec<PathBuf>, DemoError> {
            let mut files = Vec::new();
            let mut error_panels = Vec::new();
            for i in 1..=JOINTS {
                let Some(truth) = results.column(&format!("{PLANT_INSTANCE}.{q}[{i}]")) else {
                    continue;
                };
                let scored_truth = truth.get(scored..).unwrap_or(&[]);
                let (lo, hi) = scored_truth
                    .iter()
                    .filter(|v| v.is_finite())
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                        (a.min(v), b.max(v))
                    });
                let range = hi - lo;
                let mut series = vec![Series {
                    label: "truth".into(),
                    values: truth.clone(),
                }];
                let mut notes = Vec::new();
                let mut errors = Vec::new();
                let mut candidates = Vec::new();
                for e in &estimators {
                    let Some(v) = results.column(&format!("{e}.{est_suffix}[{i}]")) else {
                        continue;
                    };
                    let err: Vec<f64> = v.iter().zip(&truth).map(|(a, b)| a - b).collect();
                    let rms = crate::metrics::rmse(
                        v.get(scored..).unwrap_or(&[]),
                        truth.get(scored..).unwrap_or(&[]),
                    );
                    errors.push(Series {
                        label: (*e).into(),
                        values: crate::metrics::moving_rms(&err, window),
                    });
                    candidates.push((*e, v, rms));
                }
                let best = candidates
                    .iter()
                    .map(|c| c.2)
                    .filter(|r| r.is_finite())
                    .fold(f64::INFINITY, f64::min);
                for (e, v, rms) in candidates {
                    if rms > OMIT_ABOVE_RANGE_FRACTION * range
                        || rms > OMIT_ABOVE_BEST_FACTOR * best
                    {
                        notes.push(format!(
                            "{e}: left out (RMS error {rms:.2e} {unit}), see error_{q}.png"
                        ));
                    } else {
                        series.push(Series {
                            label: e.into(),
                            values: v,
                        });
                    }
                }
                let y_label = format!("{sym} joint {i} [{unit}]");
                let panels = [
                    Panel {
                        title: format!("joint {i}: {sym} estimates vs truth"),
                        y_label: y_label.clone(),
                        window: None,
                        series: series.clone(),
                        first_is_reference: true,
                        y_axis: YAxis::Reference {
                            below: 0.15,
                            above: 0.65,
                        },
                        notes: notes.clone(),
                        scale_from: Some(t_start + skip_initial),
                    },
                    Panel {
                        title: format!("joint {i}: {sym}, zoom {:.2} to {:.2} s", zoom.0, zoom.1),
                        y_label,
                        window: Some(zoom),
                        series,
                        first_is_reference: true,
                        y_axis: YAxis::Reference {
                            below: 0.15,
                            above: 0.65,
                        },
                        notes,
                        scale_from: None,
                    },
                ];
                let path = dir.join(format!("{q}_joint{i}.png"));
                plot_panels(&path, &time, &panels, 1200, 420)?;
                files.push(path);
                error_panels.push(Panel {
                    title: format!(
                        "joint {i}: moving RMS of {sym} estimate − truth ({:.0} ms window)",
                        1e3 * window as f64 * dt
                    ),
                    y_label: format!("RMS error [{unit}]"),
                    window: None,
                    series: errors,
                    first_is_reference: false,
                    y_axis: YAxis::Log,
                    notes: Vec::new(),
                    scale_from: Some(t_start + skip_initial),
                });
            }
            if !error_panels.is_empty() {
                let path = dir.join(format!("error_{q}.png"));
                plot_panels(&path, &time, &error_panels, 1200, 300)?;
                files.push(path);
            }
            Ok(files)
        };
    let (qd, qdd) = std::thread::scope(|scope| {
        let qd = scope.spawn(|| quantity(("qd", "qd_hat", "dq/dt", "rad/s")));
        let qdd = quantity(("qdd", "qdd_hat", "d²q/dt²", "rad/s²"));
        (qd.join(), qdd)
    });
    let mut files = qd.unwrap_or_else(|_| {
        Err(DemoError::Plot(PlotError {
            path: dir.display().to_string(),
            message: "the q̇ figure thread panicked".into(),
        }))
    })?;
    files.extend(qdd?);
    Ok(files)
}
