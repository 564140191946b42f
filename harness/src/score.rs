//! One scored run (`harness score`): run a system of our FMUs once and score every estimator
//! against the plant's truth, as JSON: per estimator and joint the q̇ and q̈ RMSE, maximum
//! error, lag ([`crate::metrics`]) and consistency (RMSE over the RMS of the σ the estimator
//! claims, `qd_std[i]` / `qdd_std[i]`), plus the run's parameters, the FMUs' GUIDs and the
//! wall time. The unit every study is made of (`harness/python`, `python -m qddot_study`).
//!
//! - **System**: an SSP of our FMUs, default `target/fmu/default.ssp` (packed first when
//!   stale, unless `--no-pack`). The truth is the one FlexibleJointArm instance; the scored
//!   estimators are the JointStateEstimator instances; the joints scored are the plant's
//!   (its `q_meas[i]` outputs, [`crate::systems::joint_count`]): 1..n for FMUs packed for any
//!   robot.
//! - **Estimators** (`--estimators a,b`): only these are kept (the others are removed with
//!   their connections: an estimator feeds nothing, so the rest of the run is unchanged); a
//!   name that is no instance of the system but an estimator type (`ekf`, `kf`, `ca_kf`, …) is
//!   added as a copy of the system's first estimator (its connections and sensor bindings)
//!   with `estimator = <name>`; `ekf_nominal` is an `ekf` copy without sensor bindings (the
//!   estimator's nominal mounting, bias 0). The demo's calibrated EKF is not offered: a
//!   calibration holds for one plant seed only (the biases are seeded).
//! - **Parameters**: `--robot NAME` sets `robot` on every instance that has that parameter
//!   (trajectory, plant, estimators); then `--param inst.var=value` ([`apply_override`]).
//! - **True sensors** (default on, `--keep-sensor-bindings` turns it off): an estimator that
//!   the system gives sensor bindings (`acc_pose[1].d` bound, as every estimator of
//!   default.ssp) is rebound to the plant's true sensors *of this run*: `acc_pose[i].*` = the
//!   plant's `acc_true[i].*` (override, binding or start value) and `acc_bias[i].*` = its
//!   calculated 25 °C biases for its parameters (its seed). Without it, a run with another
//!   plant seed would give the estimators seed 1's biases. An explicit `--param` on an
//!   estimator's `acc_pose`/`acc_bias` wins.
//! - **Run**: Gauss–Seidel at a fixed step on ONE thread (a study runs one sample per core;
//!   `--pipeline`: two threads, the same numbers). Nothing but the JSON is written.
//! - **Check** (`--check`): loads, applies every override (each error listed with its
//!   `--param`), builds the master and, when all applied, initializes every instance (which
//!   checks the values, e.g. a robot name); steps nothing. The JSON lists the instances,
//!   estimator types, GUIDs and the problems (exit status 2 when there are any).

use std::collections::{BTreeMap, HashMap};
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use cosim::fmi::Fmu;
use cosim::model_description::{BaseType, Causality, ScalarVariable};
use cosim::ssp::SspPackage;
use cosim::system::{SystemError, apply_override};
use cosim::{Component, Master, MasterConfig, Order, ParameterValue, Results, StepSchedule};
use serde::Serialize;

use crate::fmus::{AXES, ESTIMATOR, PLANT, POSE_FIELDS};
use crate::metrics::{MetricsConfig, SignalMetrics, signal_metrics};
use crate::pack::{PackError, pack};
use crate::systems::{SystemsError, joint_count, values_after_initialization};
use crate::workspace::{Workspace, needs_pack};

/// The `format` field of the score JSON.
pub const FORMAT: &str = "qddot-score/1";

/// The estimator types of JointStateEstimator's `estimator` parameter.
pub const ESTIMATOR_TYPES: [&str; estimator::EstimatorKind::ALL.len()] = {
    let mut names = [""; estimator::EstimatorKind::ALL.len()];
    let mut k = 0;
    while k < names.len() {
        names[k] = estimator::EstimatorKind::ALL[k].as_str();
        k += 1;
    }
    names
};

/// The name of an added `ekf` without sensor bindings.
pub const EKF_NOMINAL: &str = crate::fmus::EKF_NOMINAL;

/// Settings of [`score`].
#[derive(Debug, Clone)]
pub struct ScoreOptions {
    /// The system (default: `target/fmu/default.ssp`).
    pub system: Option<PathBuf>,
    /// `instance.variable=value` overrides, in order.
    pub parameters: Vec<String>,
    /// Sets `robot` on every instance having it, before the overrides.
    pub robot: Option<String>,
    /// The estimator instances to keep and score (default: every estimator of the system).
    pub estimators: Option<Vec<String>>,
    /// Start time (default: the SSD's, else 0).
    pub start_time: Option<f64>,
    /// Stop time (default: the SSD's, else 1).
    pub stop_time: Option<f64>,
    /// Communication step (s).
    pub step: f64,
    /// Metric settings.
    pub metrics: MetricsConfig,
    /// Two threads (producers / estimators) instead of one.
    pub pipeline: bool,
    /// Rebind sensor-given estimators to the run's true sensors (see the module docs).
    pub true_sensors: bool,
    /// Never pack (only matters without `system`).
    pub no_pack: bool,
    /// Load and check only.
    pub check: bool,
    /// Progress bar.
    pub progress: bool,
}

impl Default for ScoreOptions {
    fn default() -> Self {
        Self {
            system: None,
            parameters: Vec::new(),
            robot: None,
            estimators: None,
            start_time: None,
            stop_time: None,
            step: 1e-3,
            metrics: MetricsConfig::default(),
            pipeline: false,
            true_sensors: true,
            no_pack: false,
            check: false,
            progress: false,
        }
    }
}

/// Why a scored run failed.
#[derive(Debug, thiserror::Error)]
pub enum ScoreError {
    /// Packing (for the default system) failed.
    #[error("pack")]
    Pack(#[from] PackError),
    /// The system could not be opened, loaded or run.
    #[error(transparent)]
    System(#[from] SystemError),
    /// Reading the plant's true sensors failed.
    #[error("the plant's true sensors")]
    Systems(#[from] SystemsError),
    /// The system is not one this command can score.
    #[error("{system}: {message}")]
    Invalid {
        /// The system file.
        system: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// An option is wrong.
    #[error("{0}")]
    Option(String),
    /// Writing the JSON failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

/// The errors of one joint's estimate of one quantity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointScore {
    /// RMSE (rad/s or rad/s²).
    pub rmse: f64,
    /// Largest absolute error.
    pub max_error: f64,
    /// Lag of the best cross-correlation with the truth (s), positive = late.
    pub lag: f64,
    /// RMS of the claimed σ over the scored samples; `None` (null) when the estimator claims
    /// none (0 or not finite: `levant`) or did not output it.
    pub claimed_std: Option<f64>,
    /// `rmse / claimed_std` (1 = consistent, > 1 over-confident); null with `claimed_std`.
    pub consistency: Option<f64>,
}

/// One scored estimator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EstimatorScore {
    /// Its `estimator` parameter (`ekf`, `kf`, …).
    pub estimator: String,
    /// q̇, index 0 = joint 1.
    pub qd: Vec<JointScore>,
    /// q̈, index 0 = joint 1.
    pub qdd: Vec<JointScore>,
}

/// Wall time of each stage (s).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ScoreTimes {
    /// Opening the SSP, unpacking and loading the FMUs, the true sensors, instantiating.
    pub load: f64,
    /// The co-simulation (initialization, loop, terminate).
    pub run: f64,
    /// The metrics.
    pub metrics: f64,
    /// Everything, from the command's start to the JSON.
    pub total: f64,
}

/// One FMU of the system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FmuInfo {
    /// `guid` of its modelDescription.
    pub guid: String,
    /// The instances of it, in system order.
    pub instances: Vec<String>,
}

/// A problem found by `--check`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamProblem {
    /// The `--param` (or `--robot`).
    pub param: String,
    /// What is wrong.
    pub error: String,
}

/// What [`score`] reports (the JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScoreReport {
    /// [`FORMAT`].
    pub format: &'static str,
    /// The harness version.
    pub harness_version: &'static str,
    /// The system file.
    pub system: PathBuf,
    /// The overrides, as given.
    pub parameters: Vec<String>,
    /// `--robot`.
    pub robot: Option<String>,
    /// Start time (s).
    pub start_time: f64,
    /// Stop time reached (the requested stop time after `--check`) (s).
    pub stop_time: f64,
    /// Communication step (s).
    pub step: f64,
    /// Steps taken (0 after `--check`).
    pub steps: usize,
    /// Metric settings.
    pub metrics: MetricsConfig,
    /// The truth instance.
    pub truth_instance: String,
    /// Joints scored.
    pub joints: usize,
    /// Estimators rebound to the run's true sensors.
    pub true_sensors: Vec<String>,
    /// Per model identifier.
    pub fmus: BTreeMap<String, FmuInfo>,
    /// Per estimator instance (empty after `--check`).
    pub estimators: BTreeMap<String, EstimatorScore>,
    /// The estimator type of every estimator instance.
    pub estimator_types: BTreeMap<String, String>,
    /// `--check` only: the overrides that cannot be applied (empty: all fine).
    pub problems: Vec<ParamProblem>,
    /// Wall times.
    pub wall_seconds: ScoreTimes,
}

fn option(m: impl Into<String>) -> ScoreError {
    ScoreError::Option(m.into())
}

/// The system file `opts` names, packing target/fmu first for the default one when stale.
fn system_path(ws: &Workspace, opts: &ScoreOptions) -> Result<PathBuf, ScoreError> {
    if let Some(p) = &opts.system {
        return Ok(p.clone());
    }
    if !opts.no_pack && needs_pack(ws) {
        log::info!("target/fmu is missing or stale: packing first");
        pack(ws, true)?;
    }
    Ok(ws.default_ssp())
}

/// The start value or the bound value of `name` in `params`.
fn effective<'a>(params: &'a [(String, ParameterValue)], name: &str) -> Option<&'a ParameterValue> {
    params.iter().rev().find(|(n, _)| n == name).map(|(_, v)| v)
}

fn is_sensor(name: &str) -> bool {
    name.starts_with("acc_pose[") || name.starts_with("acc_bias[")
}

/// Keeps the estimator instances named in `keep` (adding the missing ones, see the module
/// docs) and removes the other estimators of `estimators`.
fn select_estimators(
    pkg: &mut SspPackage,
    system: &Path,
    estimators: &[String],
    keep: &[String],
) -> Result<Vec<String>, ScoreError> {
    let invalid = |message: String| ScoreError::Invalid {
        system: system.to_owned(),
        message,
    };
    let ssd = &mut pkg.ssd;
    let Some(template) = estimators.first().cloned() else {
        return Err(invalid(
            "the system has no JointStateEstimator instance".into(),
        ));
    };
    let Some(template) = ssd.components.iter().find(|c| c.name == template).cloned() else {
        return Err(invalid(format!("no component {template:?}")));
    };
    let mut seen = Vec::new();
    for name in keep {
        if seen.contains(name) {
            return Err(option(format!("--estimators names {name:?} twice")));
        }
        seen.push(name.clone());
        if estimators.contains(name) {
            continue;
        }
        let kind = if name == EKF_NOMINAL {
            "ekf"
        } else if ESTIMATOR_TYPES.contains(&name.as_str()) {
            name.as_str()
        } else {
            return Err(option(format!(
                "--estimators: {name:?} is neither an estimator instance of the system ({}) nor an \
                 estimator type ({}, {EKF_NOMINAL})",
                estimators.join(", "),
                ESTIMATOR_TYPES.join(", ")
            )));
        };
        if ssd.components.iter().any(|c| &c.name == name) {
            return Err(invalid(format!(
                "{name:?} is a component but not a JointStateEstimator"
            )));
        }
        let mut c = template.clone();
        c.name = name.clone();
        if name == EKF_NOMINAL {
            c.parameters.retain(|(n, _)| !is_sensor(n));
            c.connectors.retain(|k| !is_sensor(&k.name));
        }
        c.parameters.retain(|(n, _)| n != "estimator");
        c.parameters
            .push(("estimator".into(), ParameterValue::String(kind.into())));
        let extra: Vec<_> = ssd
            .connections
            .iter()
            .filter(|k| k.to_instance == template.name)
            .map(|k| cosim::Connection {
                to_instance: name.clone(),
                ..k.clone()
            })
            .collect();
        ssd.connections.extend(extra);
        ssd.components.push(c);
    }
    let dropped: Vec<&String> = estimators.iter().filter(|e| !keep.contains(e)).collect();
    ssd.components.retain(|c| !dropped.contains(&&c.name));
    ssd.connections
        .retain(|k| !dropped.contains(&&k.to_instance) && !dropped.contains(&&k.from_instance));
    Ok(keep.to_vec())
}

/// The instances and models of a package: FMUs loaded once per source.
struct Loaded {
    /// Per component (system order): (name, model identifier, loaded FMU).
    components: Vec<(String, String, Fmu)>,
}

fn load_fmus(pkg: &SspPackage) -> Result<Loaded, ScoreError> {
    let mut by_source: HashMap<PathBuf, Fmu> = HashMap::new();
    let mut components = Vec::new();
    for c in &pkg.ssd.components {
        if let Some(t) = &c.component_type
            && t != "application/x-fmu-sharedlibrary"
        {
            return Err(SystemError::Ssp(cosim::ssp::SspError::Invalid(format!(
                "component {:?}: type {t:?} is not supported (only FMUs)",
                c.name
            )))
            .into());
        }
        let path = pkg.component_source(c);
        let fmu = match by_source.get(&path) {
            Some(f) => f.clone(),
            None => {
                let f = Fmu::from_file(&path).map_err(|source| SystemError::Load {
                    component: c.name.clone(),
                    source,
                })?;
                by_source.insert(path, f.clone());
                f
            }
        };
        let md = fmu.model_description();
        let id = md
            .cs_model_identifier()
            .unwrap_or(&md.model_name)
            .to_owned();
        components.push((c.name.clone(), id, fmu));
    }
    Ok(Loaded { components })
}

/// The name of the instance and the variable an override `inst.var=value` sets.
fn override_target(spec: &str) -> Option<(&str, &str)> {
    spec.split_once('=').and_then(|(t, _)| t.split_once('.'))
}

/// The choice `value` makes for the Enumeration (or String) `var`: the item's name.
fn choice_text(var: Option<&ScalarVariable>, value: &ParameterValue) -> Option<String> {
    match value {
        ParameterValue::String(s) => Some(s.clone()),
        ParameterValue::Integer(x) => var?.item_name(*x).map(str::to_owned),
        _ => None,
    }
}

/// The start choice of the Enumeration (or String) `var`: its start item's name.
fn start_choice(var: &ScalarVariable) -> Option<String> {
    let start = var.start.as_deref()?;
    match var.base_type {
        BaseType::Enumeration => var.item_name(start.trim().parse().ok()?).map(str::to_owned),
        _ => Some(start.to_owned()),
    }
}

fn real_of(v: &ParameterValue) -> Option<f64> {
    match v {
        ParameterValue::Real(x) => Some(*x),
        ParameterValue::Integer(x) => Some(f64::from(*x)),
        _ => None,
    }
}

/// The true-sensor bindings for the plant's parameters `plant_params` (see the module docs),
/// for its n joints.
fn true_sensors_for(
    plant: &Fmu,
    plant_path: &Path,
    plant_params: &[(String, ParameterValue)],
    start_time: f64,
) -> Result<Vec<(String, f64)>, ScoreError> {
    let md = plant.model_description();
    let n = joint_count(md)?;
    let mut out = Vec::with_capacity(n * (POSE_FIELDS.len() + AXES.len()));
    for field in POSE_FIELDS {
        for i in 1..=n {
            let name = format!("acc_true[{i}].{field}");
            let value = match effective(plant_params, &name).and_then(real_of) {
                Some(x) => x,
                None => crate::systems::start_value(md, &name)?,
            };
            out.push((format!("acc_pose[{i}].{field}"), value));
        }
    }
    let mut names = Vec::new();
    let mut targets = Vec::new();
    for axis in AXES {
        for i in 1..=n {
            names.push(format!("acc_true[{i}].bias_{axis}"));
            targets.push(format!("acc_bias[{i}].{axis}"));
        }
    }
    let biases = values_after_initialization(plant, plant_path, plant_params, start_time, &names)?;
    out.extend(targets.into_iter().zip(biases));
    Ok(out)
}

/// `RMS(σ)` over `from..` when positive and finite.
fn claimed(std: Option<&[f64]>, from: usize) -> Option<f64> {
    let s = std?.get(from..)?;
    if s.is_empty() {
        return None;
    }
    let ms = s.iter().map(|x| x * x).sum::<f64>() / s.len() as f64;
    let rms = ms.sqrt();
    (rms.is_finite() && rms > 0.0).then_some(rms)
}

fn joint_score(m: SignalMetrics, claimed_std: Option<f64>) -> JointScore {
    JointScore {
        rmse: m.rmse,
        max_error: m.max_error,
        lag: m.lag,
        claimed_std,
        consistency: claimed_std.map(|s| m.rmse / s),
    }
}

/// Runs and scores the system (see the module docs).
pub fn score(ws: &Workspace, opts: &ScoreOptions) -> Result<ScoreReport, ScoreError> {
    let started = Instant::now();
    if !(opts.step.is_finite() && opts.step > 0.0) {
        return Err(option(format!(
            "--step {} is not a positive step",
            opts.step
        )));
    }
    let system = system_path(ws, opts)?;
    let mut pkg = SspPackage::open(&system).map_err(SystemError::from)?;
    // Which components are estimators and which the plant: from the FMUs' model identifiers.
    let loaded = load_fmus(&pkg)?;
    let of_model = |id: &str| -> Vec<String> {
        loaded
            .components
            .iter()
            .filter(|(_, m, _)| m == id)
            .map(|(n, _, _)| n.clone())
            .collect()
    };
    let invalid = |message: String| ScoreError::Invalid {
        system: system.clone(),
        message,
    };
    let plants = of_model(PLANT.model_identifier);
    let [plant_name] = plants.as_slice() else {
        return Err(invalid(format!(
            "needs exactly one {} instance (the truth), has {}",
            PLANT.model_identifier,
            plants.len()
        )));
    };
    let plant_name = plant_name.clone();
    // The joints scored: the plant's (its q_meas[i] outputs).
    let joints = loaded
        .components
        .iter()
        .find(|(n, _, _)| *n == plant_name)
        .map(|(_, _, f)| joint_count(f.model_description()))
        .transpose()?
        .unwrap_or(0);
    let mut estimators = of_model(ESTIMATOR.model_identifier);
    let mut loaded = loaded;
    if let Some(keep) = &opts.estimators {
        if keep.is_empty() {
            return Err(option("--estimators names no estimator"));
        }
        estimators = select_estimators(&mut pkg, &system, &estimators, keep)?;
        // The added instances use the estimator FMU already loaded.
        let Some(est_fmu) = loaded
            .components
            .iter()
            .find(|(_, m, _)| m == ESTIMATOR.model_identifier)
            .map(|(_, _, f)| f.clone())
        else {
            return Err(invalid(
                "the system has no JointStateEstimator instance".into(),
            ));
        };
        let mut components = Vec::new();
        for c in &pkg.ssd.components {
            match loaded.components.iter().find(|(n, _, _)| n == &c.name) {
                Some(found) => components.push(found.clone()),
                None => components.push((
                    c.name.clone(),
                    ESTIMATOR.model_identifier.to_owned(),
                    est_fmu.clone(),
                )),
            }
        }
        loaded.components = components;
    }
    if estimators.is_empty() {
        return Err(invalid(
            "the system has no JointStateEstimator instance".into(),
        ));
    }
    let mut fmus: BTreeMap<String, FmuInfo> = BTreeMap::new();
    for (name, id, fmu) in &loaded.components {
        fmus.entry(id.clone())
            .or_insert_with(|| FmuInfo {
                guid: fmu.model_description().guid.clone(),
                instances: Vec::new(),
            })
            .instances
            .push(name.clone());
    }
    // Instantiate every component with its bindings, then --robot and --param.
    let mut components = Vec::with_capacity(pkg.ssd.components.len());
    for (c, (_, _, fmu)) in pkg.ssd.components.iter().zip(&loaded.components) {
        let inst = fmu
            .instantiate(&c.name, false, false)
            .map_err(SystemError::from)?;
        components.push(Component {
            slave: Box::new(inst),
            parameters: c.parameters.clone(),
        });
    }
    let mut problems = Vec::new();
    let mut fail = |param: String, error: String| -> Result<(), ScoreError> {
        if opts.check {
            problems.push(ParamProblem { param, error });
            Ok(())
        } else {
            Err(option(format!("{param}: {error}")))
        }
    };
    if let Some(robot) = &opts.robot {
        let mut set = 0;
        for c in &mut components {
            let Some(v) = c.slave.variables().iter().find(|v| {
                v.name == "robot"
                    && v.causality == Causality::Parameter
                    && matches!(v.base_type, BaseType::Enumeration | BaseType::String)
            }) else {
                continue;
            };
            // An Enumeration takes the item's value; a String (an older FMU) the name.
            let value = match v.base_type {
                BaseType::Enumeration => v.enumeration_value(robot).map(ParameterValue::Integer),
                _ => Ok(ParameterValue::String(robot.clone())),
            };
            match value {
                Ok(value) => {
                    c.parameters.retain(|(n, _)| n != "robot");
                    c.parameters.push(("robot".into(), value));
                    set += 1;
                }
                Err(e) => {
                    let inst = c.slave.instance_name().to_owned();
                    fail(format!("--robot {robot}"), format!("{inst}.robot: {e}"))?;
                    set += 1;
                }
            }
        }
        if set == 0 {
            fail(
                format!("--robot {robot}"),
                "no instance has a parameter \"robot\"".into(),
            )?;
        }
    }
    for spec in &opts.parameters {
        let not_parameter = override_target(spec).and_then(|(inst, var)| {
            let c = components
                .iter()
                .find(|c| c.slave.instance_name() == inst)?;
            let v = c.slave.variables().iter().find(|v| v.name == var)?;
            (v.causality != Causality::Parameter).then(|| {
                format!(
                    "{inst}.{var} is not a parameter (causality {})",
                    v.causality
                )
            })
        });
        let result = match not_parameter {
            Some(m) => Err(m),
            // Its message names the override already: keep only the reason.
            None => apply_override(&mut components, spec).map_err(|e| {
                let text = e.to_string();
                text.strip_prefix(&format!("--param {spec:?}: "))
                    .map_or(text.clone(), str::to_owned)
            }),
        };
        if let Err(e) = result {
            fail(format!("--param {spec}"), e)?;
        }
    }
    let start_time = opts.start_time.or(pkg.ssd.start_time).unwrap_or(0.0);
    let stop_time = opts.stop_time.or(pkg.ssd.stop_time).unwrap_or(1.0);
    // Every estimator's type, after the overrides.
    let mut estimator_types = BTreeMap::new();
    for e in &estimators {
        let Some(k) = components.iter().position(|c| c.slave.instance_name() == e) else {
            continue;
        };
        let var = loaded.components[k]
            .2
            .model_description()
            .variable("estimator");
        let kind = effective(&components[k].parameters, "estimator")
            .and_then(|value| choice_text(var, value))
            .or_else(|| var.and_then(start_choice))
            .unwrap_or_default();
        estimator_types.insert(e.clone(), kind);
    }
    // The true sensors of this run for the sensor-given estimators.
    let mut rebound = Vec::new();
    if opts.true_sensors {
        let given: Vec<usize> = components
            .iter()
            .enumerate()
            .filter(|(_, c)| {
                estimators.iter().any(|e| e == c.slave.instance_name())
                    && pkg
                        .ssd
                        .components
                        .iter()
                        .find(|s| s.name == c.slave.instance_name())
                        .is_some_and(|s| s.parameters.iter().any(|(n, _)| n == "acc_pose[1].d"))
                    && !opts.parameters.iter().any(|p| {
                        override_target(p)
                            .is_some_and(|(i, v)| i == c.slave.instance_name() && is_sensor(v))
                    })
            })
            .map(|(k, _)| k)
            .collect();
        if !given.is_empty() && (problems.is_empty() || !opts.check) {
            let Some(k) = components
                .iter()
                .position(|c| c.slave.instance_name() == plant_name)
            else {
                return Err(invalid(format!("no component {plant_name:?}")));
            };
            let plant_fmu = &loaded.components[k].2;
            // Messages name the FMU inside the system file, not the unpacked copy.
            let plant_path = system.join(&pkg.ssd.components[k].source);
            let truth = match true_sensors_for(
                plant_fmu,
                &plant_path,
                &components[k].parameters,
                start_time,
            ) {
                Ok(t) => t,
                Err(e) if opts.check => {
                    problems.push(ParamProblem {
                        param: "initialization".into(),
                        error: chain(&e),
                    });
                    Vec::new()
                }
                Err(e) => return Err(e),
            };
            for k in given.into_iter().filter(|_| !truth.is_empty()) {
                let c = &mut components[k];
                c.parameters.retain(|(n, _)| !is_sensor(n));
                c.parameters.extend(
                    truth
                        .iter()
                        .map(|(n, v)| (n.clone(), ParameterValue::Real(*v))),
                );
                rebound.push(c.slave.instance_name().to_owned());
            }
        }
    }
    let mut record = vec![
        format!("{plant_name}.qd[*]"),
        format!("{plant_name}.qdd[*]"),
    ];
    for e in &estimators {
        for v in ["qd_hat", "qdd_hat", "qd_std", "qdd_std"] {
            record.push(format!("{e}.{v}[*]"));
        }
    }
    let config = MasterConfig {
        start_time,
        stop_time,
        schedule: StepSchedule::Fixed(opts.step),
        order: Order::GaussSeidel,
        record,
        record_nothing: false,
        progress: opts.progress,
    };
    let mut master =
        Master::new(components, &pkg.ssd.connections, config).map_err(SystemError::from)?;
    let load = started.elapsed().as_secs_f64();
    let mut report = ScoreReport {
        format: FORMAT,
        harness_version: env!("CARGO_PKG_VERSION"),
        system: system.clone(),
        parameters: opts.parameters.clone(),
        robot: opts.robot.clone(),
        start_time,
        stop_time,
        step: opts.step,
        steps: 0,
        metrics: opts.metrics,
        truth_instance: plant_name.clone(),
        joints,
        true_sensors: rebound,
        fmus,
        estimators: BTreeMap::new(),
        estimator_types,
        problems,
        wall_seconds: ScoreTimes {
            load,
            ..ScoreTimes::default()
        },
    };
    if opts.check {
        // The values themselves (a robot name, a value out of range): every instance through
        // its initialization with the parameters as given (for a repeated override, the last).
        if report.problems.is_empty() {
            let mut results = master.new_results();
            if let Err(e) = master.initialize(&mut results) {
                report.problems.push(ParamProblem {
                    param: "initialization".into(),
                    error: e.to_string(),
                });
            }
        }
        report.wall_seconds.total = started.elapsed().as_secs_f64();
        return Ok(report);
    }
    let mut results: Results = master.new_results();
    let run = if opts.pipeline {
        master.run_with_sink_pipelined(&mut results, 1, &mut cosim::results::NoSink)
    } else {
        master.run(&mut results)
    };
    let stats = run.map_err(SystemError::Master)?;
    report.steps = stats.steps;
    report.stop_time = stats.end_time;
    report.wall_seconds.run = stats.wall_seconds;
    let t = Instant::now();
    let columns = results.columns();
    let time = columns.time();
    let t_min = time.first().copied().unwrap_or(start_time) + opts.metrics.skip_initial;
    let from = time.partition_point(|&x| x < t_min - 1e-12);
    let column = |name: String| {
        columns.get(&name).ok_or_else(|| ScoreError::Invalid {
            system: system.clone(),
            message: format!("column {name:?} was not recorded"),
        })
    };
    for e in &estimators {
        let mut s = EstimatorScore {
            estimator: report.estimator_types.get(e).cloned().unwrap_or_default(),
            qd: Vec::with_capacity(joints),
            qdd: Vec::with_capacity(joints),
        };
        for i in 1..=joints {
            for (truth, hat, std, out) in [
                ("qd", "qd_hat", "qd_std", &mut s.qd),
                ("qdd", "qdd_hat", "qdd_std", &mut s.qdd),
            ] {
                let x = column(format!("{plant_name}.{truth}[{i}]"))?;
                let x_hat = column(format!("{e}.{hat}[{i}]"))?;
                let m = signal_metrics(time, x_hat, x, &opts.metrics);
                let sigma = claimed(columns.get(&format!("{e}.{std}[{i}]")), from);
                out.push(joint_score(m, sigma));
            }
        }
        report.estimators.insert(e.clone(), s);
    }
    report.wall_seconds.metrics = t.elapsed().as_secs_f64();
    report.wall_seconds.total = started.elapsed().as_secs_f64();
    Ok(report)
}

/// An error and its causes as one line, each said once.
fn chain(e: &dyn std::error::Error) -> String {
    let mut line = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let text = c.to_string();
        if !line.contains(&text) {
            line.push_str(": ");
            line.push_str(&text);
        }
        cause = c.source();
    }
    line
}

/// Writes `report` as pretty JSON to `path` through a temporary file in the same folder,
/// renamed into place: a reader never sees half a file.
pub fn write_json(report: &ScoreReport, path: &Path) -> Result<(), ScoreError> {
    let io = |source| ScoreError::Io {
        path: path.to_owned(),
        source,
    };
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_owned(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&dir).map_err(io)?;
    let mut tmp = tempfile::NamedTempFile::new_in(&dir).map_err(io)?;
    let text = serde_json::to_string_pretty(report)
        .map_err(|e| io(std::io::Error::other(e.to_string())))?;
    tmp.write_all(text.as_bytes()).map_err(io)?;
    tmp.write_all(b"\n").map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// A short table of the report: per estimator the q̇ and q̈ RMSE of every joint.
pub fn format_report(r: &ScoreReport) -> String {
    use std::fmt::Write as _;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{}: {} steps to t = {} s, {:.3} s wall (load {:.3}, run {:.3}, metrics {:.3})",
        r.system.display(),
        r.steps,
        r.stop_time,
        r.wall_seconds.total,
        r.wall_seconds.load,
        r.wall_seconds.run,
        r.wall_seconds.metrics
    );
    for (title, pick) in [("q̇ RMSE [rad/s]", 0), ("q̈ RMSE [rad/s²]", 1)] {
        let _ = write!(s, "{title:<18}");
        for j in 1..=r.joints {
            let _ = write!(s, " {:>10}", format!("joint {j}"));
        }
        s.push('\n');
        for (name, e) in &r.estimators {
            let _ = write!(s, "{name:<18}");
            for j in if pick == 0 { &e.qd } else { &e.qdd } {
                let _ = write!(s, " {:>10.4e}", j.rmse);
            }
            s.push('\n');
        }
    }
    s
}

/// `harness score`'s arguments.
#[derive(Debug, clap::Args)]
pub struct ScoreArgs {
    /// The system (default: target/fmu/default.ssp, packed first when stale).
    pub system: Option<PathBuf>,
    /// Override a parameter: `instance.variable=value` (repeatable; wins over the SSP).
    #[arg(long = "param", value_name = "INST.VAR=VALUE")]
    pub param: Vec<String>,
    /// Set `robot` on every instance that has it (table_one, panda).
    #[arg(long)]
    pub robot: Option<String>,
    /// Score only these estimator instances (comma-separated); a name that is an estimator
    /// type or ekf_nominal and no instance is added.
    #[arg(long, value_delimiter = ',')]
    pub estimators: Option<Vec<String>>,
    /// Start time (s) (default: the SSD's).
    #[arg(long)]
    pub start_time: Option<f64>,
    /// Stop time (s) (default: the SSD's).
    #[arg(long)]
    pub stop_time: Option<f64>,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    pub step: f64,
    /// Samples before t0 + this are not scored (s).
    #[arg(long, default_value_t = MetricsConfig::default().skip_initial)]
    pub skip_initial: f64,
    /// Largest lag searched each way (s).
    #[arg(long, default_value_t = MetricsConfig::default().max_lag)]
    pub max_lag: f64,
    /// Write the report as JSON to this file (`-`: standard output).
    #[arg(long)]
    pub json: Option<PathBuf>,
    /// Run the producers and the estimators on two threads (the same numbers).
    #[arg(long)]
    pub pipeline: bool,
    /// Keep the system's sensor bindings instead of the run's true sensors.
    #[arg(long)]
    pub keep_sensor_bindings: bool,
    /// Never pack (without SYSTEM: run target/fmu/default.ssp as it is).
    #[arg(long)]
    pub no_pack: bool,
    /// Check the system and the overrides, run nothing (the JSON lists the problems; the exit
    /// status is 2 when there are any).
    #[arg(long)]
    pub check: bool,
    /// Exit when the parent process goes away (a study's worker that died).
    #[arg(long)]
    pub exit_with_parent: bool,
    /// No table on standard output, warnings and errors only.
    #[arg(long)]
    pub quiet: bool,
}

impl ScoreArgs {
    /// The options these arguments mean.
    pub fn options(&self) -> ScoreOptions {
        ScoreOptions {
            system: self.system.clone(),
            parameters: self.param.clone(),
            robot: self.robot.clone(),
            estimators: self.estimators.clone(),
            start_time: self.start_time,
            stop_time: self.stop_time,
            step: self.step,
            metrics: MetricsConfig {
                skip_initial: self.skip_initial,
                max_lag: self.max_lag,
            },
            pipeline: self.pipeline,
            true_sensors: !self.keep_sensor_bindings,
            no_pack: self.no_pack,
            check: self.check,
            progress: false,
        }
    }
}

/// Exits the process when its parent changes (it died and the process was adopted).
fn exit_with_parent() {
    #[cfg(unix)]
    {
        let parent = std::os::unix::process::parent_id();
        std::thread::spawn(move || {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(200));
                if std::os::unix::process::parent_id() != parent {
                    log::warn!("the parent process {parent} is gone: exiting");
                    std::process::exit(3);
                }
            }
        });
    }
}

/// `harness score`: runs, prints the table unless quiet, writes the JSON; returns whether
/// `--check` found no problem.
pub fn run_cli(ws: &Workspace, args: &ScoreArgs) -> Result<bool, ScoreError> {
    if args.exit_with_parent {
        exit_with_parent();
    }
    let report = score(ws, &args.options())?;
    match &args.json {
        Some(p) if p.as_os_str() == "-" => {
            let text =
                serde_json::to_string_pretty(&report).map_err(|e| option(format!("JSON: {e}")))?;
            println!("{text}");
        }
        Some(p) => write_json(&report, p)?,
        None => {}
    }
    if args.check {
        for p in &report.problems {
            eprintln!("{}: {}", p.param, p.error);
        }
    } else if !args.quiet && args.json.as_deref().is_none_or(|p| p.as_os_str() != "-") {
        print!("{}", format_report(&report));
    }
    Ok(report.problems.is_empty())
}
