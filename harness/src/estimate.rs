//! Estimation from a recorded log (`harness estimate`): the packed JointStateEstimator run on
//! measurements read from a CSV instead of a co-simulated plant.
//!
//! **The log.** A CSV with a header row: a `time` column (s, finite, strictly increasing; the
//! steps may vary) and, for each joint i = 1..n of the estimator FMU, the columns `q_meas[i]`,
//! `acc[i].x`, `acc[i].y`, `acc[i].z` (the FMUs' names, in rad and m/s² as the
//! FlexibleJointArm writes them). A column matches its name exactly or with an instance
//! prefix (`plant.q_meas[1]`, as `harness run` writes), so a co-simulation's results file is a
//! log; other columns are ignored; a name matched by two columns is refused (`--source
//! plant` then takes `plant.*` only). Every required
//! value must be a number (`NaN` is one: the estimator skips a non-finite reading, as it does
//! in a co-simulation); an empty or non-numeric field is refused naming its line and column.
//!
//! **The run.** The log becomes a [`Replay`] component named `log`, connected to the
//! estimator FMU (instance `estimator`, with the chosen `estimator`, `calibration_file` and
//! `--param` values) and stepped on the log's own times in Gauss–Seidel order: at each
//! recorded time the estimator receives that row's measurements and steps to it, exactly as
//! it does behind the plant in `harness run` (so a run's results replayed give that run's
//! estimates, to the bit; `tests/estimate.rs`). Row 0 initialises it.
//!
//! **The output.** A CSV with `time` and every estimator output (`q_hat[i]`, `qd_hat[i]`,
//! `qdd_hat[i]`, their `*_std[i]`, `bias_hat[i].*`, the counters), one row per log row,
//! written to a temporary file beside `--out` and renamed onto it when the run succeeded:
//! a refused log or a failed run writes nothing.
//!
//! **Smoothing** (`--smooth`, issue 13). `lag=SECONDS` sets the FMU's `smoother_lag` and
//! adds its `q_smooth[i]`, `qd_smooth[i]`, `qdd_smooth[i]` and their `*_std[i]`: on row k the
//! estimate of the state at `t_k − lag` (delayed; until the log is `lag` long, the first
//! row's). `rts` is the full forward–backward pass over the whole log, which an FMU (bounded
//! memory) cannot do: the estimator crate runs in-process
//! ([`estimator::JointStateEstimator::estimate_and_smooth`]) with the configuration of
//! `--config FILE` (the JSON the FMU's `config_json` takes) or the defaults of `--robot` and
//! `--estimator`, `--calibration` applied; its forward pass is the FMU's (the FMU is a shell
//! over the same crate: equal to the bit for the same configuration, `tests/estimate.rs`).
//! The output has the filtered columns above (`q_hat` … `qdd_std`) and the smoothed ones at
//! the same time (`q_smooth[i]` is the state at `t_k`, not delayed); as in the FMU, row 0 is
//! the measured positions at rest and row 1 initialises the filter. FMU parameters
//! (`--param`) do not exist there: they are refused with `rts`.

use std::path::{Path, PathBuf};

use cosim::fmi::Fmu;
use cosim::model_description::Causality;
use cosim::replay::{Replay, ReplayError};
use cosim::{Component, Connection, Master, MasterConfig, Order, Results};

use crate::fmus::ESTIMATOR;
use crate::systems::{SystemsError, estimator_joint_count, read_model_description};

/// The estimator's instance name in the run.
pub const ESTIMATOR_INSTANCE: &str = "estimator";
/// The log's instance name in the run.
pub const LOG_INSTANCE: &str = "log";

/// What `harness estimate` does.
#[derive(Debug, Clone)]
pub struct EstimateOptions {
    /// The log (CSV).
    pub input: PathBuf,
    /// The estimates (CSV).
    pub out: PathBuf,
    /// Where the packed FMUs are (`JointStateEstimator.fmu`).
    pub fmu_dir: PathBuf,
    /// The `estimator` item (`ekf`, `kf`, …); `None`: the FMU's default.
    pub estimator: Option<String>,
    /// The estimator's `calibration_file`.
    pub calibration: Option<PathBuf>,
    /// Further estimator parameters, `NAME=VALUE`.
    pub parameters: Vec<String>,
    /// Take the measurement columns of this instance only (`plant`: `plant.q_meas[1]`, …),
    /// for logs that record the same name for several instances.
    pub source: Option<String>,
    /// Smoothing, if any (module docs).
    pub smooth: Option<Smooth>,
    /// An estimator configuration (JSON, as the FMU's `config_json`): the FMU's
    /// `config_json`, or the configuration `--smooth rts` runs with.
    pub config: Option<PathBuf>,
    /// The robot the FMUs were packed for (`None`: the default robot), for `--smooth rts`.
    pub robot: Option<robot::RobotModel>,
}

/// `--smooth`: fixed-lag through the FMU, or the offline RTS pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Smooth {
    /// `lag=SECONDS`: the FMU's `smoother_lag`.
    Lag(f64),
    /// `rts`: forward–backward over the whole log (the estimator crate).
    Rts,
}

impl std::str::FromStr for Smooth {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let s = s.trim();
        if s == "rts" {
            return Ok(Self::Rts);
        }
        let bad = || {
            format!(
                "{s:?}: expected `rts` or `lag=SECONDS` (0 < SECONDS <= {})",
                estimator::MAX_SMOOTHER_LAG
            )
        };
        let lag: f64 = s
            .strip_prefix("lag=")
            .ok_or_else(bad)?
            .trim()
            .parse()
            .map_err(|_| bad())?;
        if lag > 0.0 && lag <= estimator::MAX_SMOOTHER_LAG {
            Ok(Self::Lag(lag))
        } else {
            Err(bad())
        }
    }
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct EstimateReport {
    /// Rows estimated (the log's).
    pub rows: usize,
    /// The joint count.
    pub joints: usize,
    /// Output columns written (not counting `time`).
    pub columns: usize,
}

/// Why `estimate` refused or failed.
#[derive(Debug, thiserror::Error)]
pub enum EstimateError {
    /// The log cannot be read.
    #[error("cannot read {path}: {source}")]
    Read {
        /// The log.
        path: PathBuf,
        /// Why.
        source: csv::Error,
    },
    /// The log is not what the estimator needs.
    #[error("{path}: {message}")]
    Log {
        /// The log.
        path: PathBuf,
        /// What is wrong, and where.
        message: String,
    },
    /// The FMU or its modelDescription.
    #[error(transparent)]
    Systems(#[from] SystemsError),
    /// Loading or instantiating the FMU, or a parameter.
    #[error(transparent)]
    System(#[from] cosim::system::SystemError),
    /// The run.
    #[error(transparent)]
    Master(#[from] cosim::MasterError),
    /// The options do not go together, or a configuration file is wrong.
    #[error("{0}")]
    Usage(String),
    /// The in-process estimator refused its configuration (`--smooth rts`).
    #[error("estimator configuration: {0}")]
    Config(#[from] estimator::ConfigError),
    /// Writing the output.
    #[error("cannot write {path}: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
}

/// The measurements of a log, for `n` joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// The estimator's input names, in column order of [`Self::values`].
    pub names: Vec<String>,
    /// The times.
    pub times: Vec<f64>,
    /// Row-major values, `names.len()` per row.
    pub values: Vec<f64>,
}

/// The estimator inputs a log must give for `n` joints.
pub fn required_columns(n: usize) -> Vec<String> {
    (1..=n)
        .flat_map(|i| {
            [
                format!("q_meas[{i}]"),
                format!("acc[{i}].x"),
                format!("acc[{i}].y"),
                format!("acc[{i}].z"),
            ]
        })
        .collect()
}

/// Reads the log at `path` for `n` joints (see the module docs); with `source`, only the
/// columns `<source>.<name>` are taken.
///
/// # Errors
/// The file cannot be read as CSV; a missing or ambiguous column; an empty or non-numeric
/// value, a non-finite or non-increasing time (naming the line and column); fewer than two
/// rows.
pub fn read_log(path: &Path, n: usize, source: Option<&str>) -> Result<Log, EstimateError> {
    let log_err = |message: String| EstimateError::Log {
        path: path.to_owned(),
        message,
    };
    let read_err = |source| EstimateError::Read {
        path: path.to_owned(),
        source,
    };
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(read_err)?;
    let header: Vec<String> = reader
        .headers()
        .map_err(read_err)?
        .iter()
        .map(str::to_owned)
        .collect();
    let find = |name: &str| -> Result<usize, EstimateError> {
        let suffix = format!(".{name}");
        let wanted = source.map(|s| format!("{s}.{name}"));
        let hits: Vec<usize> = header
            .iter()
            .enumerate()
            .filter(|(_, h)| match &wanted {
                Some(w) => h == &w,
                None => h.as_str() == name || h.ends_with(&suffix),
            })
            .map(|(k, _)| k)
            .collect();
        match hits.as_slice() {
            [k] => Ok(*k),
            [] => Err(log_err(match &wanted {
                Some(w) => format!("no column {w:?} for the estimator's {n} joints"),
                None => format!(
                    "no column {name:?} (nor \"<instance>.{name}\") for the estimator's {n} joints"
                ),
            })),
            many => Err(log_err(format!(
                "column {name:?} is ambiguous: {} (choose one instance with --source)",
                many.iter()
                    .map(|&k| format!("{:?} (column {})", header[k], k + 1))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    };
    let time_col = header
        .iter()
        .position(|h| h == "time")
        .ok_or_else(|| log_err("no column \"time\"".into()))?;
    let names = required_columns(n);
    let cols = names
        .iter()
        .map(|c| find(c))
        .collect::<Result<Vec<_>, _>>()?;
    let (mut times, mut values) = (Vec::new(), Vec::new());
    for record in reader.records() {
        let record = record.map_err(read_err)?;
        let line = record.position().map_or(0, csv::Position::line);
        let field = |k: usize| -> Result<f64, EstimateError> {
            let text = record.get(k).unwrap_or("");
            text.parse::<f64>().map_err(|_| {
                log_err(format!(
                    "line {line}, column {} ({:?}): {:?} is not a number",
                    k + 1,
                    header[k],
                    text
                ))
            })
        };
        let t = field(time_col)?;
        if !t.is_finite() {
            return Err(log_err(format!(
                "line {line}, column {} (\"time\"): {t} is not finite",
                time_col + 1
            )));
        }
        if let Some(&previous) = times.last()
            && t <= previous
        {
            return Err(log_err(format!(
                "line {line}, column {} (\"time\"): {t} is not after the previous row's {previous}",
                time_col + 1
            )));
        }
        times.push(t);
        for &k in &cols {
            values.push(field(k)?);
        }
    }
    if times.len() < 2 {
        return Err(log_err(format!(
            "{} data rows; the estimator needs at least two",
            times.len()
        )));
    }
    Ok(Log {
        names,
        times,
        values,
    })
}

/// Runs the estimator FMU of `opts.fmu_dir` on the log `opts.input` and writes
/// `opts.out` (see the module docs).
///
/// # Errors
/// A refused log, FMU or parameter ([`EstimateError`]); a failed run (nothing is written).
pub fn estimate(opts: &EstimateOptions) -> Result<EstimateReport, EstimateError> {
    if opts.smooth == Some(Smooth::Rts) {
        return estimate_rts(opts);
    }
    let fmu_path = opts.fmu_dir.join(ESTIMATOR.file_name());
    let md = read_model_description(&fmu_path)?;
    let n = estimator_joint_count(&md)?;
    let lag = matches!(opts.smooth, Some(Smooth::Lag(_)));
    // Every output but the calibration mode's `cal[i].*` (and the smoothed ones without a lag:
    // then they repeat the filtered ones).
    let record: Vec<String> = md
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Output && !v.name.starts_with("cal["))
        .filter(|v| lag || !v.name.contains("_smooth"))
        .map(|v| format!("{ESTIMATOR_INSTANCE}.{}", v.name))
        .collect();
    let config_json = opts.config.as_deref().map(read_config_text).transpose()?;
    let log = read_log(&opts.input, n, opts.source.as_deref())?;
    let replay = Replay::new(LOG_INSTANCE, &log.names, log.times.clone(), log.values).map_err(
        |e: ReplayError| EstimateError::Log {
            path: opts.input.clone(),
            message: e.to_string(),
        },
    )?;
    let schedule = replay.schedule();

    let fmu = Fmu::from_file(&fmu_path).map_err(|source| cosim::system::SystemError::Load {
        component: ESTIMATOR_INSTANCE.into(),
        source,
    })?;
    let inst = fmu
        .instantiate(ESTIMATOR_INSTANCE, false, false)
        .map_err(cosim::system::SystemError::from)?;
    let mut components = vec![
        Component {
            slave: Box::new(replay),
            parameters: Vec::new(),
        },
        Component {
            slave: Box::new(inst),
            parameters: Vec::new(),
        },
    ];
    let mut overrides = Vec::new();
    if let Some(e) = &opts.estimator {
        overrides.push(format!("estimator={e}"));
    }
    if let Some(c) = &opts.calibration {
        overrides.push(format!("calibration_file={}", c.display()));
    }
    if let Some(Smooth::Lag(l)) = opts.smooth {
        overrides.push(format!("smoother_lag={l:?}"));
    }
    if let Some(text) = &config_json {
        overrides.push(format!("config_json={text}"));
    }
    overrides.extend(opts.parameters.iter().cloned());
    for p in &overrides {
        cosim::system::apply_override(&mut components, &format!("{ESTIMATOR_INSTANCE}.{p}"))?;
    }
    let connections: Vec<Connection> = log
        .names
        .iter()
        .map(|name| Connection {
            from_instance: LOG_INSTANCE.into(),
            from_variable: name.clone(),
            to_instance: ESTIMATOR_INSTANCE.into(),
            to_variable: name.clone(),
        })
        .collect();
    let (start, stop) = (log.times[0], log.times[log.times.len() - 1]);
    let mut master = Master::new(
        components,
        &connections,
        MasterConfig {
            start_time: start,
            stop_time: stop,
            schedule,
            order: Order::GaussSeidel,
            record,
            record_nothing: false,
            progress: false,
        },
    )?;
    let mut results = master.new_results();
    results.reserve_rows(log.times.len());
    master.run(&mut results)?;

    // The FMU's names, without the instance prefix.
    let prefix = format!("{ESTIMATOR_INSTANCE}.");
    let names = results
        .names()
        .iter()
        .map(|n| n.trim_start_matches(&prefix).to_owned())
        .collect();
    let mut out = Results::new(names, results.kinds().to_vec());
    out.reserve_rows(results.len());
    for r in 0..results.len() {
        let row = results.row(r);
        out.push_row(row[0], row[1..].iter().copied());
    }
    write_atomically(&opts.out, &out)?;
    Ok(EstimateReport {
        rows: out.len(),
        joints: n,
        columns: out.names().len(),
    })
}

/// The text of the configuration file `path` (checked to be an estimator configuration).
fn read_config_text(path: &Path) -> Result<String, EstimateError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| EstimateError::Usage(format!("--config {}: {e}", path.display())))?;
    serde_json::from_str::<estimator::EstimatorConfig>(&text).map_err(|e| {
        EstimateError::Usage(format!(
            "--config {}: not an estimator configuration: {e}",
            path.display()
        ))
    })?;
    Ok(text.trim().to_owned())
}

/// The configuration `--smooth rts` runs with (module docs).
fn rts_config(opts: &EstimateOptions) -> Result<estimator::EstimatorConfig, EstimateError> {
    use estimator::{ChainSpec, EstimatorConfig};
    if !opts.parameters.is_empty() {
        return Err(EstimateError::Usage(format!(
            "--smooth rts runs the estimator crate, not the FMU: FMU parameters ({}) do not exist there; give the configuration with --config FILE (the JSON the FMU's config_json takes)",
            opts.parameters.join(", ")
        )));
    }
    let mut c = match (&opts.config, &opts.robot) {
        (Some(path), _) => {
            let text = std::fs::read_to_string(path)
                .map_err(|e| EstimateError::Usage(format!("--config {}: {e}", path.display())))?;
            serde_json::from_str::<EstimatorConfig>(&text).map_err(|e| {
                EstimateError::Usage(format!(
                    "--config {}: not an estimator configuration: {e}",
                    path.display()
                ))
            })?
        }
        (None, Some(m)) => EstimatorConfig {
            gravity: m.chain.gravity,
            ..EstimatorConfig::for_chain(
                ChainSpec::Joints(m.chain.joints.clone()),
                m.sensors.clone(),
            )
        },
        (None, None) => EstimatorConfig::default(),
    };
    if let Some(e) = &opts.estimator {
        c.kind = e.parse().map_err(|e: estimator::ParseNameError| {
            EstimateError::Usage(format!("--estimator: {e}"))
        })?;
    }
    if let Some(path) = &opts.calibration {
        let text = std::fs::read_to_string(path)
            .map_err(|e| EstimateError::Usage(format!("--calibration {}: {e}", path.display())))?;
        let cal = estimator::CalibrationFile::from_json_for(&text, c.joint_count())
            .map_err(|e| EstimateError::Usage(format!("--calibration {}: {e}", path.display())))?;
        for s in &cal.sensors {
            c.sensor_poses[s.link - 1] = s.pose;
            c.sensor_biases[s.link - 1] = nalgebra::Vector3::from(s.bias);
        }
    }
    c.validate()?;
    Ok(c)
}

/// `--smooth rts`: the estimator crate over the log, forward then backward (module docs).
fn estimate_rts(opts: &EstimateOptions) -> Result<EstimateReport, EstimateError> {
    use estimator::{JointStateEstimator, Measurement};
    let config = rts_config(opts)?;
    let n = config.joint_count();
    let log = read_log(&opts.input, n, opts.source.as_deref())?;
    let width = log.names.len();
    let steps: Vec<(f64, Measurement)> = log
        .times
        .iter()
        .enumerate()
        .map(|(k, &t)| {
            let row = &log.values[k * width..(k + 1) * width];
            let mut m = Measurement::zeros(n);
            for i in 0..n {
                m.q_meas[i] = row[4 * i];
                m.acc[i] = nalgebra::Vector3::new(row[4 * i + 1], row[4 * i + 2], row[4 * i + 3]);
            }
            let h = if k == 0 { 0.0 } else { t - log.times[k - 1] };
            (h, m)
        })
        .collect();
    // As the FMU: row 0 gives the measured positions at rest (its initial outputs), the
    // estimator's first step (its initialisation) is row 1's.
    let (first, rest) = steps.split_first().ok_or_else(|| EstimateError::Log {
        path: opts.input.clone(),
        message: "no data rows".into(),
    })?;
    let groups = [
        "q_hat",
        "qd_hat",
        "qdd_hat",
        "q_std",
        "qd_std",
        "qdd_std",
        "q_smooth",
        "qd_smooth",
        "qdd_smooth",
        "q_smooth_std",
        "qd_smooth_std",
        "qdd_smooth_std",
    ];
    let names: Vec<String> = groups
        .iter()
        .flat_map(|g| (1..=n).map(move |i| format!("{g}[{i}]")))
        .collect();
    let kinds = vec![cosim::model_description::BaseType::Real; names.len()];
    let mut out = Results::new(names, kinds);
    out.reserve_rows(steps.len());
    let zeros = vec![0.0; n];
    out.push_row_with(log.times[0], |row| {
        for g in 0..12 {
            row.extend_from_slice(if g % 6 == 0 { &first.1.q_meas } else { &zeros });
        }
    });
    JointStateEstimator::estimate_and_smooth(config, rest, |k, e, s| {
        out.push_row_with(log.times[k + 1], |row| {
            for v in [&e.q, &e.qd, &e.qdd, &e.q_std, &e.qd_std, &e.qdd_std] {
                row.extend_from_slice(v);
            }
            for v in [&s.q, &s.qd, &s.qdd, &s.q_std, &s.qd_std, &s.qdd_std] {
                row.extend_from_slice(v);
            }
        });
    })?;
    write_atomically(&opts.out, &out)?;
    Ok(EstimateReport {
        rows: out.len(),
        joints: n,
        columns: out.names().len(),
    })
}

/// Writes `results` to a temporary file beside `path`, then renames it onto `path`.
fn write_atomically(path: &Path, results: &Results) -> Result<(), EstimateError> {
    let write_err = |source| EstimateError::Write {
        path: path.to_owned(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(write_err)?;
    let tmp = tempfile::NamedTempFile::new_in(&dir).map_err(write_err)?;
    results.write_csv(tmp.path()).map_err(write_err)?;
    tmp.persist(path).map_err(|e| write_err(e.error))?;
    Ok(())
}
