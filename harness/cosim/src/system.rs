//! Loading an SSP system into a [`Master`] and running it to a CSV.
//!
//! Each component's `source` FMU is unpacked once (several components may share one FMU
//! file) and instantiated with the component's name as instance name. The CSV is written
//! also when the run fails: the rows recorded up to the failing communication point are
//! flushed before the error is returned, so nothing is lost.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use crate::fmi::{FmiError, Fmu, LoadError};
use crate::master::{
    Component, Master, MasterConfig, MasterError, Order, ParameterValue, RunStats, StepSchedule,
};
use crate::model_description::BaseType;
use crate::results::{CsvStream, Results};
use crate::ssp::{SspError, SspPackage};

/// Options of [`run_ssp`].
#[derive(Debug)]
pub struct RunOptions {
    /// Start time (default: the SSD's DefaultExperiment, else 0).
    pub start_time: Option<f64>,
    /// Stop time (default: the SSD's DefaultExperiment, else 1 s).
    pub stop_time: Option<f64>,
    /// Step sizes (default fixed 1 ms).
    pub schedule: StepSchedule,
    /// Gauss–Seidel or Jacobi.
    pub order: Order,
    /// Recorded name patterns (empty: every output, unless `record_nothing`).
    pub record: Vec<String>,
    /// Record no variable (rows hold `time` only; `record` must be empty).
    pub record_nothing: bool,
    /// Progress bar after one second of wall time.
    pub progress: bool,
    /// `loggingOn` passed to `fmi2Instantiate`.
    pub fmu_logging: bool,
    /// Parameter overrides `instance.variable=value`, applied after (and winning over) the
    /// SSP's bindings; the value is parsed by the variable's type (Boolean: true/false/1/0).
    pub parameters: Vec<String>,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            start_time: None,
            stop_time: None,
            schedule: StepSchedule::Fixed(1e-3),
            order: Order::GaussSeidel,
            record: Vec::new(),
            record_nothing: false,
            progress: false,
            fmu_logging: false,
            parameters: Vec::new(),
        }
    }
}

/// Why a system could not be run.
#[derive(Debug, thiserror::Error)]
pub enum SystemError {
    /// The SSP could not be read.
    #[error(transparent)]
    Ssp(#[from] SspError),
    /// A component's FMU could not be loaded.
    #[error("component {component:?}: {source}")]
    Load {
        /// The component.
        component: String,
        /// The cause.
        source: LoadError,
    },
    /// `fmi2Instantiate` failed.
    #[error(transparent)]
    Instantiate(#[from] FmiError),
    /// The master rejected the system or a call failed before the loop.
    #[error(transparent)]
    Master(#[from] MasterError),
    /// A call failed during the run; the rows recorded so far are in `csv`.
    #[error("{error} ({rows} rows recorded before the error were written to {})", csv.display())]
    Run {
        /// The failure.
        error: MasterError,
        /// The CSV holding the partial results.
        csv: PathBuf,
        /// Number of rows in it.
        rows: usize,
    },
    /// Writing the CSV failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The CSV.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// A finished run.
#[derive(Debug)]
pub struct RunOutcome {
    /// Everything recorded.
    pub results: Results,
    /// Steps and wall time of the co-simulation (initialization, loop, terminate).
    pub stats: RunStats,
    /// Instance names in step order.
    pub order: Vec<String>,
    /// Wall time of opening the SSP, unpacking and loading its FMUs and instantiating (s).
    pub load_seconds: f64,
    /// Wall time the CSV writer thread was busy (s); it runs beside the co-simulation.
    pub csv_seconds: f64,
}

/// Instantiates every component of `pkg`, with its SSP parameter bindings.
pub fn components_from_ssp(
    pkg: &SspPackage,
    fmu_logging: bool,
) -> Result<Vec<Component>, SystemError> {
    let mut fmus: HashMap<PathBuf, Fmu> = HashMap::new();
    let mut out = Vec::new();
    for c in &pkg.ssd.components {
        if let Some(t) = &c.component_type
            && t != "application/x-fmu-sharedlibrary"
        {
            return Err(SspError::Invalid(format!(
                "component {:?}: type {t:?} is not supported (only FMUs)",
                c.name
            ))
            .into());
        }
        let path = pkg.component_source(c);
        let fmu = match fmus.get(&path) {
            Some(f) => f.clone(),
            None => {
                let f = Fmu::from_file(&path).map_err(|source| SystemError::Load {
                    component: c.name.clone(),
                    source,
                })?;
                fmus.insert(path, f.clone());
                f
            }
        };
        let once = fmu
            .model_description()
            .co_simulation
            .as_ref()
            .is_some_and(|cs| cs.can_be_instantiated_only_once_per_process);
        if once
            && out.iter().any(|k: &Component| {
                pkg.ssd
                    .components
                    .iter()
                    .any(|o| o.name == k.slave.instance_name() && o.source == c.source)
            })
        {
            return Err(SspError::Invalid(format!(
                "component {:?}: {} declares canBeInstantiatedOnlyOncePerProcess and is already instantiated",
                c.name, c.source
            ))
            .into());
        }
        let inst = fmu.instantiate(&c.name, false, fmu_logging)?;
        out.push(Component {
            slave: Box::new(inst),
            parameters: c.parameters.clone(),
        });
    }
    Ok(out)
}

/// Runs the SSP at `path` and writes every recorded communication point to `csv`.
pub fn run_ssp(path: &Path, opts: RunOptions, csv: &Path) -> Result<RunOutcome, SystemError> {
    let started = std::time::Instant::now();
    let (pkg, mut master) = load_ssp(path, opts)?;
    let load_seconds = started.elapsed().as_secs_f64();
    let mut outcome = run_master_to_csv(&mut master, csv)?;
    drop(pkg);
    outcome.load_seconds = load_seconds;
    Ok(outcome)
}

/// Opens the SSP at `path` and builds its master (FMUs unpacked once each, loaded and
/// instantiated, parameter overrides applied). The FMUs live in their own unpacked
/// directories: the master does not need the package's files.
pub fn load_ssp(path: &Path, opts: RunOptions) -> Result<(SspPackage, Master), SystemError> {
    load_ssp_with(path, opts, |c| c)
}

/// [`load_ssp`], passing every component through `wrap` before the master is built (e.g. to
/// time its calls).
pub fn load_ssp_with(
    path: &Path,
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), SystemError> {
    load_package_with(SspPackage::open(path)?, opts, wrap)
}

/// [`load_ssp_with`] on an opened package, whose `ssd` the caller may have edited (components
/// added, parameters rebound) after [`SspPackage::open`].
pub fn load_package_with(
    pkg: SspPackage,
    opts: RunOptions,
    wrap: impl FnMut(Component) -> Component,
) -> Result<(SspPackage, Master), SystemError> {
    let mut components = components_from_ssp(&pkg, opts.fmu_logging)?;
    for p in &opts.parameters {
        apply_override(&mut components, p)?;
    }
    let config = MasterConfig {
        start_time: opts.start_time.or(pkg.ssd.start_time).unwrap_or(0.0),
        stop_time: opts.stop_time.or(pkg.ssd.stop_time).unwrap_or(1.0),
        schedule: opts.schedule,
        order: opts.order,
        record: opts.record,
        record_nothing: opts.record_nothing,
        progress: opts.progress,
    };
    let components = components.into_iter().map(wrap).collect();
    let master = Master::new(components, &pkg.ssd.connections, config)?;
    Ok((pkg, master))
}

/// Applies one `instance.variable=value` override (the instance name is the text before the
/// first dot; the value is parsed according to the variable's FMI type).
pub fn apply_override(components: &mut [Component], spec: &str) -> Result<(), SystemError> {
    let bad =
        |m: String| SystemError::Master(MasterError::Config(format!("--param {spec:?}: {m}")));
    let (target, value) = spec
        .split_once('=')
        .ok_or_else(|| bad("expected instance.variable=value".into()))?;
    let (inst, var) = target
        .split_once('.')
        .ok_or_else(|| bad("expected instance.variable=value".into()))?;
    let comp = components
        .iter_mut()
        .find(|c| c.slave.instance_name() == inst)
        .ok_or_else(|| bad(format!("no instance {inst:?}")))?;
    let v = comp
        .slave
        .variables()
        .iter()
        .find(|v| v.name == var)
        .ok_or_else(|| bad(format!("{inst} has no variable {var:?}")))?;
    let parsed = match v.base_type {
        BaseType::Real => value
            .trim()
            .parse()
            .map(ParameterValue::Real)
            .map_err(|e| bad(e.to_string()))?,
        BaseType::Integer => value
            .trim()
            .parse()
            .map(ParameterValue::Integer)
            .map_err(|e| bad(e.to_string()))?,
        BaseType::Enumeration => v
            .enumeration_value(value)
            .map(ParameterValue::Integer)
            .map_err(bad)?,
        BaseType::Boolean => match value.trim() {
            "true" | "1" => ParameterValue::Boolean(true),
            "false" | "0" => ParameterValue::Boolean(false),
            other => return Err(bad(format!("{other:?} is not a Boolean"))),
        },
        BaseType::String => ParameterValue::String(value.to_owned()),
    };
    comp.parameters.retain(|(n, _)| n != var);
    comp.parameters.push((var.to_owned(), parsed));
    Ok(())
}

/// Runs `master`, writing the CSV whether or not the run succeeds.
pub fn run_master_to_csv(master: &mut Master, csv: &Path) -> Result<RunOutcome, SystemError> {
    let order = master
        .order_names()
        .into_iter()
        .map(str::to_owned)
        .collect();
    log::info!("step order ({:?}): {:?}", master.config().order, order);
    let mut results = master.new_results();
    // The CSV is written on its own thread while the run goes on; `finish` flushes every row
    // recorded, also when the run failed.
    let io = |source| SystemError::Io {
        path: csv.to_owned(),
        source,
    };
    let mut stream = CsvStream::for_results(csv, &results).map_err(io)?;
    // Producers and pure consumers on two threads when the system has both (the same rows).
    let run = master.run_with_sink_pipelined(&mut results, 1, &mut stream);
    let csv_seconds = stream.finish().map_err(io)?.busy_seconds;
    match run {
        Ok(stats) => Ok(RunOutcome {
            results,
            stats,
            order,
            load_seconds: 0.0,
            csv_seconds,
        }),
        Err(error) => Err(SystemError::Run {
            error,
            csv: csv.to_owned(),
            rows: results.len(),
        }),
    }
}
