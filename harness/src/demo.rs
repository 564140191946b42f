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
//! `ekf_true`, `ekf_full` and `kf` also run their fixed-lag smoother (`smoother_lag` =
//! [`STUDY_SMOOTHER_LAG`], which changes none of their filtered outputs): the table adds
//! their smoothed q̈ RMSE against the truth at t − lag, and the q̈ figures `ekf_true`'s smoothed
//! estimate, drawn at the time it estimates.
//!
//! Writes to the output folder (default `out/demo`): `results.csv`, `metrics.json`,
//! `qd_joint<i>.png` / `qdd_joint<i>.png` for i = 1..n (truth and every estimate, whole run
//! plus a zoomed 0.5 s window in the middle) and `error_qd.png` / `error_qdd.png` (estimate −
//! truth per estimator, one panel each, all joints).
//!
//! **Robots.** The FMUs come from [`DemoOptions::fmu_dir`] (default the workspace's
//! target/fmu, the default robot's, packed here when stale); the joint count n is the packed
//! FMUs' ([`fmu_dir_joint_count`]): tables, metrics and figures cover joints 1..n. FMUs in
//! another folder (`harness pack --robot ROBOT --out DIR`) are never packed by the demo.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cosim::jobs::{Job, job_threads, run_jobs};
use cosim::results::{CsvStream, Results};
use cosim::ssp::SspPackage;
use cosim::system::{RunOptions, SystemError, load_package_with};
use cosim::{Component, Master, Order, StepSchedule};

use crate::calibrate::{
    CalibrateError, CalibrateOptions, CalibrationReport, read_calibration_file,
};
use crate::fault::{FaultError, FaultSpec, bind_faults, check_faults};
use crate::fmus::{
    EKF_CALIBRATED, EKF_FDI, EKF_FULL, EKF_NOMINAL, EKF_TRUE, ESTIMATOR, OUR_FMUS, PLANT_INSTANCE,
    STUDY_ESTIMATORS, STUDY_SMOOTHED, STUDY_SMOOTHER_LAG,
};
use crate::metrics::{
    EstimatorMetrics, MetricsConfig, MetricsError, StudyMetrics, estimator_metrics,
    smoothed_metrics,
};
use crate::pack::{PackError, pack};
use crate::plot::{Marker, Panel, PlotError, Series, YAxis, plot_panels_marked};
use crate::systems::{SystemsError, fmu_dir_joint_count, read_model_description, study_ssd};
use crate::workspace::{Workspace, needs_pack};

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
    /// Step the producers (trajectory, plant) and the estimators on two threads
    /// ([`Master::run_pipelined`]: the same rows); `false`: one thread
    /// ([`Master::run_streaming`]).
    pub pipeline: bool,
    /// The folder of the packed FMUs and their default.ssp / calibration.ssp (`None`: the
    /// workspace's target/fmu, the default robot's, packed first when stale; another folder,
    /// e.g. `target/fmu/<robot>` of `harness pack --robot`, is used as it is).
    pub fmu_dir: Option<PathBuf>,
    /// Sensor faults injected by the plant (`--fault`, [`crate::fault`]); none by default.
    pub faults: Vec<FaultSpec>,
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
            pipeline: true,
            fmu_dir: None,
            faults: Vec::new(),
        }
    }
}

impl DemoOptions {
    /// The folder of the FMUs the demo runs ([`DemoOptions::fmu_dir`], else the workspace's
    /// target/fmu).
    pub fn fmus(&self, ws: &Workspace) -> PathBuf {
        self.fmu_dir.clone().unwrap_or_else(|| ws.fmu_dir())
    }

    /// Whether the FMUs are the workspace's target/fmu (which the demo may pack).
    pub fn workspace_fmus(&self, ws: &Workspace) -> bool {
        self.fmu_dir
            .as_deref()
            .is_none_or(|d| d == ws.fmu_dir().as_path())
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
    #[error(transparent)]
    Study(#[from] SystemsError),
    /// A step of the study broke one of its own invariants (a bug).
    #[error("internal error: {0}")]
    Internal(&'static str),
    /// The run failed.
    #[error("run")]
    System(#[from] SystemError),
    /// A needed column is missing.
    #[error("metrics")]
    Metrics(#[from] MetricsError),
    /// A figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The FMU folder has no default.ssp (and is not the workspace's target/fmu, which
    /// would be packed).
    #[error(
        "{} not found: pack the FMUs for this robot first (`harness pack --robot ROBOT --out {}`)",
        ssp.display(),
        ssp.parent().map(Path::display).map(|d| d.to_string()).unwrap_or_default()
    )]
    NotPacked {
        /// The missing default.ssp.
        ssp: PathBuf,
    },
    /// A fault the study cannot inject.
    #[error(transparent)]
    Fault(#[from] FaultError),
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
    /// Rows recorded (the row at t0 included).
    pub rows: usize,
    /// The calibration file the `ekf` instance used.
    pub calibration_file: PathBuf,
    /// The calibration run, when the cached file was not fresh.
    pub calibration: Option<CalibrationReport>,
}

/// Wall time of each stage of [`demo`] (s). The CSV is written on its own thread while the
/// co-simulation runs; after it, the metrics (one job per estimator) and the figures (one job
/// per PNG) run as jobs on every core, so `total` is less than the sum of the stages.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize)]
pub struct DemoTimings {
    /// Packing (0 when target/fmu was fresh).
    pub pack: f64,
    /// Calibrating (0 when the cached calibration file was fresh).
    pub calibrate: f64,
    /// Opening the SSP, unpacking and loading the FMUs, instantiating.
    pub load: f64,
    /// The co-simulation: initialization, loop, terminate (recording included); pipelined on
    /// two threads unless [`DemoOptions::pipeline`] is off.
    pub cosim: f64,
    /// Busy time of the CSV writer thread (formatting and writing results.csv), beside the
    /// co-simulation.
    pub csv: f64,
    /// Wait for the CSV writer after the co-simulation (its last rows and the flush; it also
    /// hands over the rows as columns for the metrics and figures).
    pub csv_finish: f64,
    /// metrics.json: the metric jobs' wall time, added up.
    pub metrics: f64,
    /// The PNG figures: the figure jobs' wall time, added up.
    pub plots: f64,
    /// Everything after the co-simulation: the CSV writer's end, metrics and figures on every
    /// core, metrics.json.
    pub post: f64,
    /// Everything after packing and calibrating (load, co-simulation, post).
    pub total: f64,
    /// Threads the metric and figure jobs ran on.
    pub threads: usize,
    /// The co-simulation was pipelined on two threads ([`DemoOptions::pipeline`] and a
    /// system with producers and pure consumers, [`Master::pipeline_split`]).
    pub pipelined: bool,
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
        "*.qdd_smooth[*]",
    ]
    .into_iter()
    .map(String::from)
    .collect()
}

/// True when `file` exists, reads as a complete calibration file and is newer than every
/// packed FMU in target/fmu (a missing FMU makes it stale): [`calibration_is_fresh_in`] of
/// the workspace's target/fmu.
pub fn calibration_is_fresh(ws: &Workspace, file: &Path) -> bool {
    calibration_is_fresh_in(&ws.fmu_dir(), file)
}

/// True when `file` exists, is newer than every packed FMU in `fmu_dir` (a missing FMU makes
/// it stale) and reads as a complete calibration file for their n joints (an entry per link
/// 1..n).
pub fn calibration_is_fresh_in(fmu_dir: &Path, file: &Path) -> bool {
    let Ok(written) = std::fs::metadata(file).and_then(|m| m.modified()) else {
        return false;
    };
    let fmus_older = OUR_FMUS.iter().all(|c| {
        std::fs::metadata(fmu_dir.join(format!("{}.fmu", c.model_identifier)))
            .and_then(|m| m.modified())
            .is_ok_and(|packed| packed < written)
    });
    fmus_older && fmu_dir_joint_count(fmu_dir).is_ok_and(|n| read_calibration_file(file, n).is_ok())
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
    if !opts.recalibrate && calibration_is_fresh_in(&opts.fmus(ws), &file) {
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
            fmu_dir: opts.fmu_dir.clone(),
            ..CalibrateOptions::default()
        },
    )?;
    Ok((file, Some(report)))
}

/// Opens the workspace's target/fmu/default.ssp, turns it into the study system
/// ([`study_ssd`]) and builds its master, passing every component through `wrap`
/// ([`load_study_in`] of target/fmu).
pub fn load_study_with(
    ws: &Workspace,
    calibration_file: &Path,
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), DemoError> {
    load_study_in(&ws.fmu_dir(), calibration_file, opts, wrap)
}

/// Adds [`EKF_FDI`] to the study system: a copy of [`EKF_TRUE`] (its sensors and inputs)
/// with `fault_detection = true`.
fn add_fault_isolating_ekf(ssd: &mut cosim::ssp::Ssd) -> Result<(), DemoError> {
    let Some(k) = ssd.components.iter().position(|c| c.name == EKF_TRUE) else {
        return Err(DemoError::Internal("the study system has no ekf_true"));
    };
    let mut fdi = ssd.components[k].clone();
    fdi.name = EKF_FDI.into();
    fdi.parameters.push((
        "fault_detection".into(),
        cosim::ParameterValue::Boolean(true),
    ));
    fdi.connectors.push(cosim::ssp::Connector {
        name: "fault_detection".into(),
        kind: cosim::ssp::ConnectorKind::Parameter,
        connector_type: Some(cosim::model_description::BaseType::Boolean),
    });
    let inputs: Vec<_> = ssd
        .connections
        .iter()
        .filter(|c| c.to_instance == EKF_TRUE)
        .map(|c| cosim::Connection {
            to_instance: EKF_FDI.into(),
            ..c.clone()
        })
        .collect();
    ssd.components.insert(k + 1, fdi);
    ssd.connections.extend(inputs);
    Ok(())
}

/// When each of `faults` was first reported by an estimator's `sensor_ok[link]` (recorded in
/// `columns`) at or after its start: `(fault, instance, time)`, in fault then column order.
pub fn isolations<'c>(
    columns: &'c cosim::results::Columns,
    faults: &[FaultSpec],
) -> Vec<(FaultSpec, &'c str, f64)> {
    let time = columns.time();
    let mut out = Vec::new();
    for f in faults {
        for name in columns.names() {
            let Some(inst) = name.strip_suffix(&format!(".sensor_ok[{}]", f.link)) else {
                continue;
            };
            let Some(ok) = columns.get(name) else {
                continue;
            };
            let from = time.partition_point(|&t| t < f.fault.time - 1e-12);
            if let Some(k) = (from..ok.len()).find(|&k| ok[k] == 0.0) {
                out.push((*f, inst, time[k]));
            }
        }
    }
    out
}

/// [`load_study_in`] with `faults` bound to the plant's fault slots ([`bind_faults`]) and,
/// with any, the fault-isolating EKF [`EKF_FDI`] added.
pub fn load_faulted_study_in(
    fmu_dir: &Path,
    calibration_file: &Path,
    faults: &[FaultSpec],
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), DemoError> {
    let mut pkg = SspPackage::open(&fmu_dir.join("default.ssp")).map_err(SystemError::from)?;
    pkg.ssd = study_ssd(&pkg.ssd, calibration_file)?;
    if !faults.is_empty() {
        bind_faults(&mut pkg.ssd, faults, fmu_dir_joint_count(fmu_dir)?)?;
        add_fault_isolating_ekf(&mut pkg.ssd)?;
    }
    Ok(load_package_with(pkg, opts, wrap)?)
}

/// Opens `<fmu_dir>/default.ssp`, turns it into the study system ([`study_ssd`]) and builds
/// its master, passing every component through `wrap`.
pub fn load_study_in(
    fmu_dir: &Path,
    calibration_file: &Path,
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), DemoError> {
    load_faulted_study_in(fmu_dir, calibration_file, &[], opts, wrap)
}

/// Runs the default study on the FMUs of [`DemoOptions::fmu_dir`] (see the module docs).
pub fn demo(ws: &Workspace, opts: &DemoOptions) -> Result<DemoReport, DemoError> {
    let mut timings = DemoTimings::default();
    let started = Instant::now();
    let fmu_dir = opts.fmus(ws);
    if opts.workspace_fmus(ws) {
        if !opts.no_pack && (opts.force_pack || needs_pack(ws)) {
            log::info!("target/fmu is missing or stale: packing first");
            pack(ws, true)?;
        }
    } else if !fmu_dir.join("default.ssp").is_file() {
        return Err(DemoError::NotPacked {
            ssp: fmu_dir.join("default.ssp"),
        });
    }
    timings.pack = started.elapsed().as_secs_f64();
    let joints = fmu_dir_joint_count(&fmu_dir)?;
    check_faults(&opts.faults, joints)?;
    let started = Instant::now();
    let (calibration_file, calibration) = ensure_calibration(ws, opts)?;
    timings.calibrate = started.elapsed().as_secs_f64();
    let started = Instant::now();
    let csv = opts.out_dir.join("results.csv");
    let (_pkg, mut master) = load_faulted_study_in(
        &fmu_dir,
        &calibration_file,
        &opts.faults,
        RunOptions {
            start_time: Some(0.0),
            stop_time: Some(opts.stop_time),
            schedule: StepSchedule::Fixed(opts.step),
            order: opts.order,
            record: {
                let mut r = recorded_patterns();
                // The estimators' fault isolation, where the FMU has it (marked on the plots).
                if !opts.faults.is_empty()
                    && read_model_description(&fmu_dir.join(ESTIMATOR.file_name()))?
                        .variable("sensor_ok[1]")
                        .is_some()
                {
                    r.push("*.sensor_ok[*]".into());
                }
                r
            },
            record_nothing: false,
            progress: !opts.quiet,
            fmu_logging: false,
            parameters: Vec::new(),
        },
        |c| c,
    )?;
    timings.load = started.elapsed().as_secs_f64();
    let results = master.new_results();
    std::fs::create_dir_all(&opts.out_dir).map_err(|source| DemoError::Io {
        path: opts.out_dir.clone(),
        source,
    })?;
    // results.csv is written on its own thread while the co-simulation runs.
    let io = |source| DemoError::Io {
        path: csv.clone(),
        source,
    };
    // Its writer thread also copies the rows into columns for the metrics and figures.
    let rows = (opts.stop_time / opts.step).ceil() as usize + 2;
    let mut stream =
        CsvStream::create_keeping_columns(&csv, results.names(), results.kinds(), rows)
            .map_err(io)?;
    // The rows go to the writer only (it keeps them as columns): no table on this thread.
    // Pipelined, the producers (trajectory, plant) step on a helper thread and the estimators
    // here, with the rows of the sequential Gauss–Seidel run.
    timings.pipelined = opts.pipeline && master.pipeline_split().is_some();
    let run = if opts.pipeline {
        master.run_pipelined(1, &mut stream)
    } else {
        master.run_streaming(1, &mut stream)
    };
    let stats = match run {
        Ok(stats) => stats,
        Err(error) => {
            // Keep what was recorded before the failure.
            let rows = stream.finish().map_err(io)?.rows;
            return Err(SystemError::Run { error, csv, rows }.into());
        }
    };
    timings.cosim = stats.wall_seconds;
    let post = Instant::now();
    let t = Instant::now();
    let (csv_stats, columns) = stream.finish_with_columns().map_err(io)?;
    timings.csv_finish = t.elapsed().as_secs_f64();
    timings.csv = csv_stats.busy_seconds;
    let Some(columns) = columns else {
        return Err(DemoError::Internal("the CSV writer kept no columns"));
    };
    // The metrics (one job per estimator) and the figures (one job per PNG), on every core.
    let isolated = isolations(&columns, &opts.faults);
    let plots = PlotSetup::for_joints(
        &columns,
        &opts.out_dir,
        opts.stop_time,
        opts.metrics.skip_initial,
        joints,
    )
    .with_faults(&opts.faults, &isolated);
    let metric_jobs: Vec<Job<'_, JobOutput>> = STUDY_ESTIMATORS
        .iter()
        .filter(|e| columns.get(&format!("{e}.qd_hat[1]")).is_some())
        .map(|&e| {
            let (columns, cfg) = (&columns, &opts.metrics);
            Box::new(move || {
                let m = estimator_metrics(columns, PLANT_INSTANCE, e, joints, cfg).map(|mut m| {
                    if STUDY_SMOOTHED.contains(&e) {
                        m.qdd_smooth = smoothed_metrics(
                            columns,
                            PLANT_INSTANCE,
                            e,
                            joints,
                            STUDY_SMOOTHER_LAG,
                            cfg,
                        )
                        .unwrap_or_default();
                    }
                    m
                });
                JobOutput::Metrics(e, m)
            }) as Job<'_, JobOutput>
        })
        .collect();
    // Heaviest first (the error figures), the short metric jobs last to fill the gaps; the
    // files are listed in the figures' order.
    let mut figure_order: Vec<(usize, Figure)> = plots.figures().into_iter().enumerate().collect();
    figure_order.sort_by_key(|(_, f)| !matches!(f, Figure::Error { .. }));
    let mut jobs: Vec<Job<'_, JobOutput>> = figure_order
        .iter()
        .map(|&(rank, f)| {
            let plots = &plots;
            Box::new(move || JobOutput::Figure(rank, plots.draw(f))) as Job<'_, JobOutput>
        })
        .collect();
    jobs.extend(metric_jobs);
    let threads = job_threads();
    timings.threads = threads;
    let outputs = run_jobs(jobs, threads);
    let mut estimators = std::collections::BTreeMap::new();
    let mut figures = Vec::new();
    for (output, seconds) in outputs {
        match output {
            JobOutput::Metrics(e, m) => {
                timings.metrics += seconds;
                estimators.insert(e.to_owned(), m?);
            }
            JobOutput::Figure(rank, f) => {
                timings.plots += seconds;
                if let Some(path) = f? {
                    figures.push((rank, path));
                }
            }
        }
    }
    let metrics = StudyMetrics {
        config: opts.metrics,
        truth_instance: PLANT_INSTANCE.to_owned(),
        joints,
        estimators,
    };
    let mut files = vec![csv];
    let json_path = opts.out_dir.join("metrics.json");
    let json = serde_json::to_string_pretty(&metrics).unwrap_or_default();
    std::fs::write(&json_path, json).map_err(|source| DemoError::Io {
        path: json_path.clone(),
        source,
    })?;
    files.push(json_path);
    figures.sort_by_key(|(rank, _)| *rank);
    files.extend(figures.into_iter().map(|(_, path)| path));
    timings.post = post.elapsed().as_secs_f64();
    timings.total = started.elapsed().as_secs_f64();
    Ok(DemoReport {
        table: {
            let mut t = format_table(&metrics);
            for f in &opts.faults {
                let found: Vec<String> = isolated
                    .iter()
                    .filter(|(g, _, _)| g == f)
                    .map(|(_, inst, at)| {
                        format!(
                            "{inst} isolated it at {at:.3} s (+{:.0} ms)",
                            1e3 * (at - f.fault.time)
                        )
                    })
                    .collect();
                let _ = writeln!(
                    t,
                    "fault {f}: {}",
                    if found.is_empty() {
                        "no estimator isolated it".to_owned()
                    } else {
                        found.join(", ")
                    }
                );
            }
            t
        },
        metrics,
        files,
        wall_seconds: stats.wall_seconds,
        timings,
        simulated_seconds: stats.end_time - columns.time().first().copied().unwrap_or(0.0),
        rows: csv_stats.rows,
        calibration_file,
        calibration,
    })
}

/// What a post-processing job of [`demo`] produced.
enum JobOutput {
    Metrics(&'static str, Result<EstimatorMetrics, MetricsError>),
    Figure(usize, Result<Option<PathBuf>, DemoError>),
}

/// Per-joint RMSE table of q̇ and q̈ for every estimator, with the ratios EKF/KF,
/// EKF/best baseline (the best of kf, fd_butterworth and fd for that joint) and the
/// full-chain EKF's over the KF (`full/KF`).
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
        let _ = writeln!(
            s,
            " {:>8} {:>14} {:>8}",
            "EKF/KF", "EKF/best base", "full/KF"
        );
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
            let _ = writeln!(
                s,
                " {:>8.3} {:>14.3} {:>8.3}",
                ekf / val("kf"),
                ekf / best,
                val(EKF_FULL) / val("kf")
            );
        }
        s.push('\n');
    }
    s.push_str(&format_smoothing(m));
    s.push_str(&format_ekf_comparison(m));
    s
}

/// The fixed-lag smoothers of the study ([`STUDY_SMOOTHED`], lag [`STUDY_SMOOTHER_LAG`]): per
/// joint the smoothed q̈ RMSE (against the truth at t − lag) and its ratio to the same
/// instance's filtered q̈ RMSE (empty when none was smoothed).
pub fn format_smoothing(m: &StudyMetrics) -> String {
    let mut s = String::new();
    let smoothed: Vec<(&str, &EstimatorMetrics)> = STUDY_SMOOTHED
        .iter()
        .filter_map(|&e| m.estimators.get(e).map(|x| (e, x)))
        .filter(|(_, x)| x.qdd_smooth.len() == m.joints)
        .collect();
    if smoothed.is_empty() {
        return s;
    }
    let _ = writeln!(
        s,
        "q̈ RMSE with a {:.0} ms fixed-lag smoother (the estimate of t − {:.0} ms) [rad/s²], and / the same filter's",
        STUDY_SMOOTHER_LAG * 1e3,
        STUDY_SMOOTHER_LAG * 1e3
    );
    let _ = write!(s, "{:>5}", "joint");
    for (e, _) in &smoothed {
        let _ = write!(s, " {:>14} {:>8}", format!("{e} smoothed"), "/ filter");
    }
    s.push('\n');
    for j in 0..m.joints {
        let _ = write!(s, "{:>5}", j + 1);
        for (_, x) in &smoothed {
            let _ = write!(
                s,
                " {:>14.6e} {:>8.3}",
                x.qdd_smooth[j].rmse,
                x.qdd_smooth[j].rmse / x.qdd[j].rmse
            );
        }
        s.push('\n');
    }
    s.push('\n');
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

/// The figures described in the module docs, for the joints recorded (`plant.qd[i]`,
/// [`PlotSetup::new`]); returns the files written (per quantity q̇ then q̈: the joints'
/// figures, then the error figure). One job per figure on every core.
pub fn write_plots(
    results: &Results,
    dir: &Path,
    stop_time: f64,
    skip_initial: f64,
) -> Result<Vec<PathBuf>, DemoError> {
    let columns = results.columns();
    let setup = PlotSetup::new(&columns, dir, stop_time, skip_initial);
    let jobs: Vec<Job<'_, Result<Option<PathBuf>, DemoError>>> = setup
        .figures()
        .into_iter()
        .map(|f| {
            let setup = &setup;
            Box::new(move || setup.draw(f)) as Job<'_, _>
        })
        .collect();
    let mut files = Vec::new();
    for (file, _) in run_jobs(jobs, job_threads()) {
        files.extend(file?);
    }
    Ok(files)
}

/// The quantities plotted: (truth variable, estimate variable, symbol, unit).
const QUANTITIES: [(&str, &str, &str, &str); 2] = [
    ("qd", "qd_hat", "dq/dt", "rad/s"),
    ("qdd", "qdd_hat", "d²q/dt²", "rad/s²"),
];

/// One PNG of [`write_plots`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Figure {
    /// `<q>_joint<joint>.png`: truth and estimates, whole run and zoom (`quantity` indexes
    /// q̇, q̈).
    Joint {
        /// 0: q̇, 1: q̈.
        quantity: usize,
        /// 1-based joint.
        joint: usize,
    },
    /// `error_<q>.png`: moving RMS error of every estimator, one panel per joint.
    Error {
        /// 0: q̇, 1: q̈.
        quantity: usize,
    },
}

/// What every figure of [`write_plots`] shares: the columns, the time grid, the zoom window,
/// the scored part, the joints and the estimators present.
pub struct PlotSetup<'a> {
    columns: &'a cosim::results::Columns,
    joints: usize,
    dir: PathBuf,
    t_start: f64,
    skip_initial: f64,
    zoom: (f64, f64),
    scored: usize,
    dt: f64,
    window: usize,
    estimators: Vec<&'static str>,
    markers: Vec<Marker>,
}

impl<'a> PlotSetup<'a> {
    /// The figures' common settings from the recorded columns, for the joints whose truth
    /// `plant.qd[i]` was recorded (i = 1, 2, … while there is a column).
    pub fn new(
        columns: &'a cosim::results::Columns,
        dir: &Path,
        stop_time: f64,
        skip_initial: f64,
    ) -> Self {
        let joints = (1..)
            .take_while(|i| columns.get(&format!("{PLANT_INSTANCE}.qd[{i}]")).is_some())
            .count();
        Self::for_joints(columns, dir, stop_time, skip_initial, joints)
    }

    /// The figures' common settings from the recorded columns, for joints 1..=`joints`.
    pub fn for_joints(
        columns: &'a cosim::results::Columns,
        dir: &Path,
        stop_time: f64,
        skip_initial: f64,
        joints: usize,
    ) -> Self {
        let time = columns.time();
        let t_end = time.last().copied().unwrap_or(stop_time);
        let t_start = time.first().copied().unwrap_or(0.0);
        let mid = 0.5 * (t_start + t_end);
        let dt = if time.len() > 1 {
            (t_end - t_start) / (time.len() - 1) as f64
        } else {
            1.0
        };
        Self {
            columns,
            joints,
            dir: dir.to_owned(),
            t_start,
            skip_initial,
            zoom: (mid, (mid + 0.5).min(t_end)),
            scored: time.partition_point(|&t| t < t_start + skip_initial - 1e-12),
            dt,
            window: ((ERROR_WINDOW / dt).round() as usize).max(1),
            estimators: STUDY_ESTIMATORS
                .iter()
                .copied()
                .filter(|e| columns.get(&format!("{e}.qd_hat[1]")).is_some())
                .collect(),
            markers: Vec::new(),
        }
    }

    /// Marks on every figure when each of `faults` started and when an estimator isolated it
    /// (`isolated`, from [`isolations`]).
    #[must_use]
    pub fn with_faults(
        mut self,
        faults: &[FaultSpec],
        isolated: &[(FaultSpec, &str, f64)],
    ) -> Self {
        for f in faults {
            self.markers.push(Marker {
                time: f.fault.time,
                label: format!("fault: {f}"),
                rgb: (200, 0, 0),
            });
        }
        for &(f, inst, t) in isolated {
            self.markers.push(Marker {
                time: t,
                label: format!(
                    "{inst}: sensor {} isolated at {t:.3} s (+{:.0} ms)",
                    f.link,
                    1e3 * (t - f.fault.time)
                ),
                rgb: (120, 0, 160),
            });
        }
        self
    }

    /// Every figure, in the order of [`write_plots`]' file list.
    pub fn figures(&self) -> Vec<Figure> {
        let joints = self.joints;
        (0..QUANTITIES.len())
            .flat_map(|quantity| {
                (1..=joints)
                    .map(move |joint| Figure::Joint { quantity, joint })
                    .chain([Figure::Error { quantity }])
            })
            .collect()
    }

    /// Draws one figure; `None` when its columns were not recorded.
    pub fn draw(&self, figure: Figure) -> Result<Option<PathBuf>, DemoError> {
        match figure {
            Figure::Joint { quantity, joint } => self.joint_figure(quantity, joint),
            Figure::Error { quantity } => self.error_figure(quantity),
        }
    }

    fn truth(&self, q: &str, i: usize) -> Option<&'a [f64]> {
        self.columns.get(&format!("{PLANT_INSTANCE}.{q}[{i}]"))
    }

    fn joint_figure(&self, quantity: usize, i: usize) -> Result<Option<PathBuf>, DemoError> {
        let (q, est_suffix, sym, unit) = QUANTITIES[quantity];
        let Some(truth) = self.truth(q, i) else {
            return Ok(None);
        };
        let scored = self.scored;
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
            values: truth.to_vec(),
        }];
        let mut notes = Vec::new();
        let mut candidates = Vec::new();
        for e in &self.estimators {
            let Some(v) = self.columns.get(&format!("{e}.{est_suffix}[{i}]")) else {
                continue;
            };
            let rms = crate::metrics::rmse(
                v.get(scored..).unwrap_or(&[]),
                truth.get(scored..).unwrap_or(&[]),
            );
            candidates.push((*e, v, rms));
        }
        let best = candidates
            .iter()
            .map(|c| c.2)
            .filter(|r| r.is_finite())
            .fold(f64::INFINITY, f64::min);
        for (e, v, rms) in candidates {
            if rms > OMIT_ABOVE_RANGE_FRACTION * range || rms > OMIT_ABOVE_BEST_FACTOR * best {
                notes.push(format!(
                    "{e}: left out (RMS error {rms:.2e} {unit}), see error_{q}.png"
                ));
            } else {
                series.push(Series {
                    label: e.into(),
                    values: v.to_vec(),
                });
            }
        }
        // The true-sensor EKF's fixed-lag smoothed q̈, moved back by its lag onto the time of
        // the state it estimates.
        if q == "qdd"
            && let Some(v) = self.columns.get(&format!("{EKF_TRUE}.qdd_smooth[{i}]"))
        {
            let time = self.columns.time();
            let dt = if time.len() > 1 {
                time[1] - time[0]
            } else {
                1.0
            };
            let rows = ((STUDY_SMOOTHER_LAG / dt).round() as usize).min(v.len());
            let mut values = v[rows..].to_vec();
            values.resize(v.len(), f64::NAN);
            series.push(Series {
                label: format!(
                    "{EKF_TRUE} smoothed ({:.0} ms lag, shown at its time)",
                    STUDY_SMOOTHER_LAG * 1e3
                ),
                values,
            });
        }
        let y_label = format!("{sym} joint {i} [{unit}]");
        let zoom = self.zoom;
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
                scale_from: Some(self.t_start + self.skip_initial),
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
        let path = self.dir.join(format!("{q}_joint{i}.png"));
        plot_panels_marked(
            &path,
            self.columns.time(),
            &panels,
            &self.markers,
            1200,
            420,
        )?;
        Ok(Some(path))
    }

    fn error_figure(&self, quantity: usize) -> Result<Option<PathBuf>, DemoError> {
        let (q, est_suffix, sym, unit) = QUANTITIES[quantity];
        let mut panels = Vec::new();
        let mut err = Vec::new();
        for i in 1..=self.joints {
            let Some(truth) = self.truth(q, i) else {
                continue;
            };
            let mut errors = Vec::new();
            for e in &self.estimators {
                let Some(v) = self.columns.get(&format!("{e}.{est_suffix}[{i}]")) else {
                    continue;
                };
                err.clear();
                err.extend(v.iter().zip(truth).map(|(a, b)| a - b));
                errors.push(Series {
                    label: (*e).into(),
                    values: crate::metrics::moving_rms(&err, self.window),
                });
            }
            panels.push(Panel {
                title: format!(
                    "joint {i}: moving RMS of {sym} estimate − truth ({:.0} ms window)",
                    1e3 * self.window as f64 * self.dt
                ),
                y_label: format!("RMS error [{unit}]"),
                window: None,
                series: errors,
                first_is_reference: false,
                y_axis: YAxis::Log,
                notes: Vec::new(),
                scale_from: Some(self.t_start + self.skip_initial),
            });
        }
        if panels.is_empty() {
            return Ok(None);
        }
        let path = self.dir.join(format!("error_{q}.png"));
        plot_panels_marked(
            &path,
            self.columns.time(),
            &panels,
            &self.markers,
            1200,
            300,
        )?;
        Ok(Some(path))
    }
}
