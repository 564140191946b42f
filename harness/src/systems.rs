//! The three systems qddot's studies run, built in one place from the FMUs' modelDescriptions:
//!
//! - **default** (`target/fmu/default.ssp`, [`default_ssd`]): `trajectory` (JointTrajectory,
//!   `mode="multisine"`, `seed=1`) → `plant` (FlexibleJointArm, `seed=1`,
//!   `robot="table_one"`) → one JointStateEstimator per entry of [`ESTIMATORS`] (instance named
//!   after its `estimator` parameter), every estimator reading the same `plant.q_meas[i]` and
//!   `plant.acc[i].{x,y,z}`; 0–20 s. Every estimator is given the plant's TRUE sensors
//!   ([`true_sensor_bindings`]), the estimator study's condition.
//! - **calibration** (`target/fmu/calibration.ssp`, [`calibration_ssd`]): `trajectory`
//!   (`mode="calibration"`: joints 1..n one at a time) → `plant` (`seed=1`,
//!   `temperature.varying=false`: 25 °C) → `calibrator` (JointStateEstimator,
//!   `mode="calibrate"`, `calibration.method="tracked"`, `estimator="kf"`). The calibrator
//!   reads the plant's measurements, its truth `q`, `qd`, `qdd` as `q_ref`, `qd_ref`, `qdd_ref`
//!   (the paper's external tracking) and `trajectory.excited_joint` as `calibration_joint`;
//!   `calibration.sensor_cutoff` is the plant's `acc.cutoff` (0 when `acc.filter` is off); it
//!   ends at the trajectory's calculated `duration` plus [`EXTRA_STEPS`] steps of [`STEP`].
//!   It binds no String: the calibration is the calibrator's `cal[i].*` outputs; a runner
//!   that wants the file sets `calibration.output_file` (`harness calibrate` does, `--out`).
//! - **study** ([`study_ssd`], built from default.ssp by `demo`): default.ssp with `ekf` given
//!   a calibration file instead of the true sensors, which go to a copy `ekf_true`,
//!   `ekf_nominal`, an `ekf` with the estimator's default (nominal) sensors, and `ekf_full`,
//!   the full-chain EKF (`estimator = ekf_full`) with the true sensors.
//!
//! Every connected or bound variable must exist in the modelDescription with the right
//! causality and a type that can take the value, else the system is refused naming it
//! ([`SystemBuilder`]).
//!
//! **Joints.** The systems are built for the joint count n of the FMUs (1 ≤ n ≤
//! [`MAX_JOINTS`]): the plant's number of `q_meas[i]` outputs ([`joint_count`]), which the
//! trajectory (`q_d[i]` outputs) and the estimator (`q_meas[i]` inputs) must share
//! ([`check_joint_counts`]); every per-joint loop runs over i = 1..n. The plant's `robot`
//! binding is its modelDescription's start value (`table_one` for the default robot,
//! `custom` for an FMU packed for another robot).

use std::path::{Path, PathBuf};

use cosim::fmi::Fmu;
use cosim::master::set_parameter;
use cosim::model_description::{BaseType, Causality, ModelDescription};
use cosim::ssp::{Connector, ConnectorKind, Ssd, SspComponent, write_ssp_zip};
use cosim::{Connection, ParameterValue, Slave as _, SlaveError};
use serde::Serialize;

use crate::fmus::{
    AXES, CALIBRATOR_INSTANCE, EKF_CALIBRATED, EKF_FULL, EKF_NOMINAL, EKF_TRUE, ESTIMATOR,
    ESTIMATORS, FmuCrate, JOINTS, OUR_FMUS, PLANT, PLANT_INSTANCE, POSE_FIELDS, STUDY_SMOOTHED,
    STUDY_SMOOTHER_LAG, TRAJECTORY, TRAJECTORY_INSTANCE,
};

/// The largest joint count the FMUs support (`kinematics::MAX_JOINTS`).
pub const MAX_JOINTS: usize = kinematics::MAX_JOINTS;

/// Communication step of the calibration run (s).
pub const STEP: f64 = 1e-3;
/// Steps simulated after the calibration trajectory's `duration`, so that the last window
/// closes.
pub const EXTRA_STEPS: usize = 5;

/// The SSP component type of an FMU.
const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";

/// Why a system could not be built or written.
#[derive(Debug, thiserror::Error)]
pub enum SystemsError {
    /// A variable the system needs is missing or has the wrong causality or type.
    #[error("{model}: {message}")]
    Invalid {
        /// The model (modelName) concerned.
        model: String,
        /// What is wrong.
        message: String,
    },
    /// A packed FMU could not be loaded.
    #[error("{}: {source}", fmu.display())]
    Load {
        /// The packed FMU.
        fmu: PathBuf,
        /// The cause.
        #[source]
        source: cosim::fmi::LoadError,
    },
    /// The binary refuses the GUID of the modelDescription packed with it.
    #[error(
        "{xml} is stale: run `QDDOT_BLESS=1 cargo test --workspace model_description` and commit it \
         (the binary in {} refused GUID {guid}: {message})",
        fmu.display()
    )]
    Stale {
        /// `modelDescription/<modelIdentifier>.xml`.
        xml: String,
        /// The packed FMU.
        fmu: PathBuf,
        /// The GUID of the modelDescription.
        guid: String,
        /// What the FMU logged.
        message: String,
    },
    /// A call on a packed FMU failed (reading calculated parameters).
    #[error("{}: {message}", fmu.display())]
    Fmi {
        /// The packed FMU.
        fmu: PathBuf,
        /// The failing call and its message.
        message: String,
    },
    /// The SSP could not be written.
    #[error(transparent)]
    Ssp(#[from] cosim::ssp::SspError),
}

fn invalid(md: &ModelDescription, message: String) -> SystemsError {
    SystemsError::Invalid {
        model: md.model_name.clone(),
        message,
    }
}

/// The start value of a Real variable of `md`.
pub fn start_value(md: &ModelDescription, name: &str) -> Result<f64, SystemsError> {
    md.variable(name)
        .and_then(|v| v.start.as_deref())
        .and_then(|s| s.trim().parse::<f64>().ok())
        .ok_or_else(|| invalid(md, format!("no numeric start value for {name:?}")))
}

/// The start value of a Boolean variable of `md`.
pub fn start_bool(md: &ModelDescription, name: &str) -> Result<bool, SystemsError> {
    match md.variable(name).and_then(|v| v.start.as_deref()) {
        Some("true" | "1") => Ok(true),
        Some("false" | "0") => Ok(false),
        other => Err(invalid(
            md,
            format!("no Boolean start value for {name:?} ({other:?})"),
        )),
    }
}

/// The start value of a choice of `md`: the name of an Enumeration's start item (or a String
/// variable's start value).
pub fn start_item(md: &ModelDescription, name: &str) -> Result<String, SystemsError> {
    let v = md.variable(name);
    match v.map(|v| (v, v.base_type)) {
        Some((v, BaseType::String)) => v.start.clone(),
        Some((v, BaseType::Enumeration)) => v
            .start
            .as_deref()
            .and_then(|s| s.trim().parse().ok())
            .and_then(|x| v.item_name(x))
            .map(str::to_owned),
        _ => None,
    }
    .ok_or_else(|| invalid(md, format!("no Enumeration start item for {name:?}")))
}

/// The indices i of the variables `base[i]` of `md` with `causality` that are 1..=n, n their
/// count; an error naming `what` when there are none, more than [`MAX_JOINTS`], or a gap.
fn indexed_count(
    md: &ModelDescription,
    base: &str,
    causality: Causality,
    what: &str,
) -> Result<usize, SystemsError> {
    let prefix = format!("{base}[");
    let mut indices: Vec<usize> = md
        .variables
        .iter()
        .filter(|v| v.causality == causality)
        .filter_map(|v| {
            v.name
                .strip_prefix(&prefix)?
                .strip_suffix(']')?
                .parse()
                .ok()
        })
        .collect();
    indices.sort_unstable();
    let n = indices.len();
    if n == 0 || n > MAX_JOINTS || indices.iter().enumerate().any(|(k, &i)| i != k + 1) {
        return Err(invalid(
            md,
            format!(
                "{what}: expected {causality} variables {base}[1]..{base}[n] with 1 <= n <= \
                 {MAX_JOINTS}, found the indices {indices:?}"
            ),
        ));
    }
    Ok(n)
}

/// The joint count n of the robot a FlexibleJointArm modelDescription is for: the number of
/// its `q_meas[i]` outputs (i = 1..n, 1 ≤ n ≤ [`MAX_JOINTS`]).
pub fn joint_count(md: &ModelDescription) -> Result<usize, SystemsError> {
    indexed_count(md, "q_meas", Causality::Output, "the plant's joint count")
}

/// The joint count of a JointTrajectory modelDescription: its `q_d[i]` outputs.
pub fn trajectory_joint_count(md: &ModelDescription) -> Result<usize, SystemsError> {
    indexed_count(md, "q_d", Causality::Output, "the trajectory's joint count")
}

/// The joint count of a JointStateEstimator modelDescription: its `q_meas[i]` inputs.
pub fn estimator_joint_count(md: &ModelDescription) -> Result<usize, SystemsError> {
    indexed_count(
        md,
        "q_meas",
        Causality::Input,
        "the estimator's joint count",
    )
}

/// The joint count n the three FMUs agree on ([`joint_count`] of the plant, the trajectory's
/// `q_d[i]` outputs, the estimator's `q_meas[i]` inputs); an error naming the FMUs and their
/// counts when they differ (FMUs packed for different robots).
pub fn check_joint_counts(
    trajectory: &ModelDescription,
    plant: &ModelDescription,
    estimator: &ModelDescription,
) -> Result<usize, SystemsError> {
    let n = joint_count(plant)?;
    let counts = [
        (
            TRAJECTORY,
            trajectory_joint_count(trajectory)?,
            "q_d[i] outputs",
        ),
        (PLANT, n, "q_meas[i] outputs"),
        (
            ESTIMATOR,
            estimator_joint_count(estimator)?,
            "q_meas[i] inputs",
        ),
    ];
    if counts.iter().any(|&(_, k, _)| k != n) {
        let list: Vec<String> = counts
            .iter()
            .map(|(c, k, what)| {
                let joints = if *k == 1 { "joint" } else { "joints" };
                format!("{} has {k} {joints} ({what})", c.file_name())
            })
            .collect();
        return Err(SystemsError::Invalid {
            model: "the FMUs".into(),
            message: format!(
                "they are packed for different robots: {}; pack all three for the same robot",
                list.join(", ")
            ),
        });
    }
    Ok(n)
}

/// The joint count of the three packed FMUs in `fmu_dir` ([`check_joint_counts`] of their
/// modelDescriptions, read without loading the binaries).
pub fn fmu_dir_joint_count(fmu_dir: &Path) -> Result<usize, SystemsError> {
    let [t, p, e] = OUR_FMUS.map(|c| fmu_dir.join(c.file_name()));
    check_joint_counts(
        &read_model_description(&t)?,
        &read_model_description(&p)?,
        &read_model_description(&e)?,
    )
}

/// The SSP connector type of a variable of type `t`: an Enumeration's is `ssc:Integer`
/// (`ssc:Enumeration` needs an `ssd:Enumerations` definition, and libcosim refuses it).
fn connector_type(t: BaseType) -> BaseType {
    match t {
        BaseType::Enumeration => BaseType::Integer,
        t => t,
    }
}

/// Builds an SSD of our FMUs, checking every binding and connection against the
/// modelDescriptions: a parameter must exist as a `parameter` whose type can take the value
/// (an Integer value is taken as a Real by a Real parameter, an item's name as its value by
/// an Enumeration, bound as `ssv:Integer`), a connection must go from an
/// output to an input. Connectors are declared for every connected variable (in connection
/// order, the producer's first) and then for every bound parameter, typed from the
/// modelDescription.
pub struct SystemBuilder<'a> {
    components: Vec<(SspComponent, &'a ModelDescription)>,
    connections: Vec<Connection>,
}

impl<'a> SystemBuilder<'a> {
    /// An empty system.
    pub fn new() -> Self {
        Self {
            components: Vec::new(),
            connections: Vec::new(),
        }
    }

    /// Adds the instance `name` (an identifier: OMSimulator requires one) of `fmu` (its SSP
    /// source `resources/<id>.fmu`).
    pub fn component(&mut self, name: &str, fmu: FmuCrate, md: &'a ModelDescription) {
        debug_assert!(cosim::ssp::is_identifier(name), "instance name {name:?}");
        self.components.push((
            SspComponent {
                name: name.into(),
                source: format!("resources/{}", fmu.file_name()),
                component_type: Some(FMU_TYPE.into()),
                connectors: Vec::new(),
                parameters: Vec::new(),
            },
            md,
        ));
    }

    fn find(
        &mut self,
        instance: &str,
    ) -> Result<&mut (SspComponent, &'a ModelDescription), SystemsError> {
        self.components
            .iter_mut()
            .find(|(c, _)| c.name == instance)
            .ok_or_else(|| SystemsError::Invalid {
                model: instance.into(),
                message: format!("the system has no instance {instance:?}"),
            })
    }

    /// Binds the parameter `name` of `instance` to `value` (replacing an earlier binding).
    pub fn bind(
        &mut self,
        instance: &str,
        name: &str,
        value: ParameterValue,
    ) -> Result<(), SystemsError> {
        let (component, md) = self.find(instance)?;
        let v = md
            .variable(name)
            .filter(|v| v.causality == Causality::Parameter)
            .ok_or_else(|| invalid(md, format!("{instance}: no parameter {name:?}")))?;
        let value = match (v.base_type, value) {
            (BaseType::Real, ParameterValue::Integer(x)) => ParameterValue::Real(f64::from(x)),
            // An item's name binds as its value: `ssv:Integer`, which every master reads
            // (libcosim refuses `ssv:Enumeration`, fmpy.ssp sets it with int(value)).
            (BaseType::Enumeration, ParameterValue::String(item)) => ParameterValue::Integer(
                v.enumeration_value(&item)
                    .map_err(|e| invalid(md, format!("{instance}.{name}: {e}")))?,
            ),
            (BaseType::Real, v @ ParameterValue::Real(_))
            | (BaseType::Integer | BaseType::Enumeration, v @ ParameterValue::Integer(_))
            | (BaseType::Boolean, v @ ParameterValue::Boolean(_))
            | (BaseType::String, v @ ParameterValue::String(_)) => v,
            (t, v) => {
                return Err(invalid(
                    md,
                    format!("{instance}.{name} is {t}, cannot take {v:?}"),
                ));
            }
        };
        component.parameters.retain(|(n, _)| n != name);
        component.parameters.push((name.to_owned(), value));
        Ok(())
    }

    /// Connects the output `from.from_variable` to the input `to.to_variable`.
    pub fn connect(
        &mut self,
        from: &str,
        from_variable: String,
        to: &str,
        to_variable: String,
    ) -> Result<(), SystemsError> {
        for (instance, var, causality) in [
            (from, &from_variable, Causality::Output),
            (to, &to_variable, Causality::Input),
        ] {
            let (_, md) = self.find(instance)?;
            match md.variable(var) {
                Some(v) if v.causality == causality => {}
                Some(v) => {
                    return Err(invalid(
                        md,
                        format!(
                            "{instance}.{var} has causality {} (expected {causality})",
                            v.causality
                        ),
                    ));
                }
                None => return Err(invalid(md, format!("{instance}: no variable {var:?}"))),
            }
        }
        self.connections.push(Connection {
            from_instance: from.into(),
            from_variable,
            to_instance: to.into(),
            to_variable,
        });
        Ok(())
    }

    /// The SSD, its connectors declared (see the type's docs), meant for the communication
    /// step [`STEP`] (written as OMSimulator's system annotation). `name` and `system_name`
    /// are identifiers.
    pub fn finish(
        mut self,
        name: &str,
        system_name: &str,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Ssd {
        let declare = |c: &mut (SspComponent, &ModelDescription), var: &str, kind| {
            if !c.0.connectors.iter().any(|k| k.name == var) {
                c.0.connectors.push(Connector {
                    name: var.to_owned(),
                    kind,
                    connector_type: c.1.variable(var).map(|v| connector_type(v.base_type)),
                });
            }
        };
        for conn in &self.connections {
            for (instance, var, kind) in [
                (
                    &conn.from_instance,
                    &conn.from_variable,
                    ConnectorKind::Output,
                ),
                (&conn.to_instance, &conn.to_variable, ConnectorKind::Input),
            ] {
                if let Some(c) = self
                    .components
                    .iter_mut()
                    .find(|(c, _)| &c.name == instance)
                {
                    declare(c, var, kind);
                }
            }
        }
        for c in &mut self.components {
            let names: Vec<String> = c.0.parameters.iter().map(|(n, _)| n.clone()).collect();
            for n in names {
                c.0.connectors.push(Connector {
                    name: n.clone(),
                    kind: ConnectorKind::Parameter,
                    connector_type: c.1.variable(&n).map(|v| connector_type(v.base_type)),
                });
            }
        }
        Ssd {
            name: name.into(),
            system_name: system_name.into(),
            components: self.components.into_iter().map(|(c, _)| c).collect(),
            connections: self.connections,
            start_time: Some(start_time),
            stop_time,
            step_size: Some(STEP),
        }
    }
}

impl Default for SystemBuilder<'_> {
    fn default() -> Self {
        Self::new()
    }
}

/// `trajectory.{q_d,qd_d,qdd_d}[i] → plant.{q_d,qd_d,qdd_d}[i]` for i = 1..n.
fn connect_trajectory_to_plant(b: &mut SystemBuilder<'_>, n: usize) -> Result<(), SystemsError> {
    for i in 1..=n {
        for base in ["q_d", "qd_d", "qdd_d"] {
            b.connect(
                TRAJECTORY_INSTANCE,
                format!("{base}[{i}]"),
                PLANT_INSTANCE,
                format!("{base}[{i}]"),
            )?;
        }
    }
    Ok(())
}

/// `plant.q_meas[i] → est.q_meas[i]`, `plant.acc[i].{x,y,z} → est.acc[i].{x,y,z}`.
fn connect_measurements(
    b: &mut SystemBuilder<'_>,
    est: &str,
    i: usize,
) -> Result<(), SystemsError> {
    b.connect(
        PLANT_INSTANCE,
        format!("q_meas[{i}]"),
        est,
        format!("q_meas[{i}]"),
    )?;
    for axis in AXES {
        b.connect(
            PLANT_INSTANCE,
            format!("acc[{i}].{axis}"),
            est,
            format!("acc[{i}].{axis}"),
        )?;
    }
    Ok(())
}

/// The default system (see the module docs) without the true-sensor bindings, which
/// [`write_default_ssp`] adds from the packed plant; for the n joints of the FMUs
/// ([`check_joint_counts`]).
pub fn default_ssd(
    trajectory: &ModelDescription,
    plant: &ModelDescription,
    estimator: &ModelDescription,
) -> Result<Ssd, SystemsError> {
    use ParameterValue::{Integer, String as Text};
    let n = check_joint_counts(trajectory, plant, estimator)?;
    let robot = start_item(plant, "robot")?;
    let mut b = SystemBuilder::new();
    b.component(TRAJECTORY_INSTANCE, TRAJECTORY, trajectory);
    b.component(PLANT_INSTANCE, PLANT, plant);
    for est in ESTIMATORS {
        b.component(est, ESTIMATOR, estimator);
    }
    connect_trajectory_to_plant(&mut b, n)?;
    for est in ESTIMATORS {
        for i in 1..=n {
            connect_measurements(&mut b, est, i)?;
        }
    }
    b.bind(TRAJECTORY_INSTANCE, "mode", Text("multisine".into()))?;
    b.bind(TRAJECTORY_INSTANCE, "seed", Integer(1))?;
    b.bind(PLANT_INSTANCE, "seed", Integer(1))?;
    b.bind(PLANT_INSTANCE, "robot", Text(robot))?;
    for est in ESTIMATORS {
        b.bind(est, "estimator", Text(est.into()))?;
    }
    Ok(b.finish("qddot_default", "arm_with_estimators", 0.0, Some(20.0)))
}

/// The calibration sequence of JointTrajectory (`mode = "calibration"`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CalibrationSequence {
    /// `calibration.amplitude[i]` \[rad\], one per joint (n entries).
    pub amplitude: Vec<f64>,
    /// `calibration.move_duration`: each quarter-period move \[s\].
    pub move_duration: f64,
    /// `calibration.still_duration`: each still phase \[s\].
    pub still_duration: f64,
    /// `calibration.cycles`: full sine periods per joint.
    pub cycles: i32,
}

impl Default for CalibrationSequence {
    /// The default robot's ([`JOINTS`] = 7 joints): quarter moves of 1.5 s, still phases of
    /// 1 s, 3 cycles, amplitudes `[0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0]`: 31 s per joint, 217 s
    /// in all (the values the calibration engineer found to reach the targets).
    fn default() -> Self {
        Self {
            amplitude: vec![0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0],
            move_duration: 1.5,
            still_duration: 1.0,
            cycles: 3,
        }
    }
}

impl CalibrationSequence {
    /// The sequence for the robot of `trajectory` (a JointTrajectory modelDescription): for
    /// the default robot (`robot` starting at `table_one`, [`JOINTS`] joints)
    /// [`CalibrationSequence::default`]; for any other robot the FMU's own quarter-move and
    /// still durations and the default cycles, with the amplitudes the FMU was packed with
    /// (sized for those durations), the start values of
    /// its `calibration.amplitude[i]`, i = 1..n.
    pub fn for_trajectory(trajectory: &ModelDescription) -> Result<Self, SystemsError> {
        let n = trajectory_joint_count(trajectory)?;
        let default = Self::default();
        let robot = start_item(trajectory, "robot").unwrap_or_default();
        if n == JOINTS && robot == "table_one" {
            return Ok(default);
        }
        Self::from_start_values(trajectory)
    }

    /// The sequence a JointTrajectory modelDescription carries: its own quarter-move and
    /// still durations and `calibration.amplitude[i]` start values (sized for those durations
    /// and for its robot's limits around its home), with the default cycles. A trajectory
    /// packed with `robot.json` (`pack --robot`, the presets too) takes this one, since its
    /// home and limits may differ from the default robot's.
    pub fn from_start_values(trajectory: &ModelDescription) -> Result<Self, SystemsError> {
        let n = trajectory_joint_count(trajectory)?;
        let default = Self::default();
        let amplitude = (1..=n)
            .map(|i| start_value(trajectory, &format!("calibration.amplitude[{i}]")))
            .collect::<Result<Vec<f64>, _>>()?;
        // The amplitudes were sized for the FMU's own quarter-move and still durations
        // (`TrajectorySetup::from_limits`): keep them with the amplitudes.
        Ok(Self {
            amplitude,
            move_duration: start_value(trajectory, "calibration.move_duration")?,
            still_duration: start_value(trajectory, "calibration.still_duration")?,
            ..default
        })
    }

    /// The joints the sequence excites (one amplitude each).
    pub fn joints(&self) -> usize {
        self.amplitude.len()
    }

    /// Per joint `T_s + 4·cycles·(T_m + T_s)`, times the joints (JointTrajectory's documented
    /// duration; the run itself uses the FMU's calculated `duration`).
    pub fn documented_duration(&self) -> f64 {
        self.joints() as f64
            * (self.still_duration
                + 4.0 * f64::from(self.cycles) * (self.move_duration + self.still_duration))
    }

    /// The trajectory parameters that set this sequence.
    pub fn bindings(&self) -> Vec<(String, ParameterValue)> {
        let mut out = vec![
            (
                "calibration.move_duration".to_owned(),
                ParameterValue::Real(self.move_duration),
            ),
            (
                "calibration.still_duration".to_owned(),
                ParameterValue::Real(self.still_duration),
            ),
            (
                "calibration.cycles".to_owned(),
                ParameterValue::Integer(self.cycles),
            ),
        ];
        for (i, a) in self.amplitude.iter().enumerate() {
            out.push((
                format!("calibration.amplitude[{}]", i + 1),
                ParameterValue::Real(*a),
            ));
        }
        out
    }
}

/// The calibration system (see the module docs) without its stop time (`duration` +
/// [`EXTRA_STEPS`]·[`STEP`], set by [`write_calibration_ssp`], which knows the trajectory's
/// calculated `duration`); for the n joints of the FMUs ([`check_joint_counts`]), `sequence`
/// having one amplitude per joint.
pub fn calibration_ssd(
    trajectory: &ModelDescription,
    plant: &ModelDescription,
    estimator: &ModelDescription,
    sequence: &CalibrationSequence,
) -> Result<Ssd, SystemsError> {
    use ParameterValue::{Boolean, Integer, Real, String as Text};
    let n = check_joint_counts(trajectory, plant, estimator)?;
    if sequence.joints() != n {
        return Err(invalid(
            trajectory,
            format!(
                "the calibration sequence has {} amplitudes, the FMUs {n} joints",
                sequence.joints()
            ),
        ));
    }
    let robot = start_item(plant, "robot")?;
    let mut b = SystemBuilder::new();
    b.component(TRAJECTORY_INSTANCE, TRAJECTORY, trajectory);
    b.component(PLANT_INSTANCE, PLANT, plant);
    b.component(CALIBRATOR_INSTANCE, ESTIMATOR, estimator);
    b.bind(TRAJECTORY_INSTANCE, "mode", Text("calibration".into()))?;
    for (name, value) in sequence.bindings() {
        b.bind(TRAJECTORY_INSTANCE, &name, value)?;
    }
    b.bind(PLANT_INSTANCE, "seed", Integer(1))?;
    b.bind(PLANT_INSTANCE, "robot", Text(robot))?;
    b.bind(PLANT_INSTANCE, "temperature.varying", Boolean(false))?;
    let cutoff = if start_bool(plant, "acc.filter")? {
        start_value(plant, "acc.cutoff")?
    } else {
        0.0
    };
    b.bind(CALIBRATOR_INSTANCE, "estimator", Text("kf".into()))?;
    b.bind(CALIBRATOR_INSTANCE, "mode", Text("calibrate".into()))?;
    b.bind(
        CALIBRATOR_INSTANCE,
        "calibration.method",
        Text("tracked".into()),
    )?;
    b.bind(
        CALIBRATOR_INSTANCE,
        "calibration.sensor_cutoff",
        Real(cutoff),
    )?;
    connect_trajectory_to_plant(&mut b, n)?;
    for i in 1..=n {
        connect_measurements(&mut b, CALIBRATOR_INSTANCE, i)?;
        for (truth, reference) in [("q", "q_ref"), ("qd", "qd_ref"), ("qdd", "qdd_ref")] {
            b.connect(
                PLANT_INSTANCE,
                format!("{truth}[{i}]"),
                CALIBRATOR_INSTANCE,
                format!("{reference}[{i}]"),
            )?;
        }
    }
    b.connect(
        TRAJECTORY_INSTANCE,
        "excited_joint".into(),
        CALIBRATOR_INSTANCE,
        "calibration_joint".into(),
    )?;
    Ok(b.finish("qddot_calibration", "accelerometer_calibration", 0.0, None))
}

/// The study system from default.ssp's SSD (see the module docs): `ekf` gets
/// `calibration_file` instead of the true-sensor bindings, which go to a copy named
/// `ekf_true`; `ekf_nominal` is an `ekf` without sensor bindings; `ekf_full` is `ekf_true`
/// with `estimator = ekf_full`; the copies receive the same plant outputs as `ekf`.
pub fn study_ssd(default: &Ssd, calibration_file: &Path) -> Result<Ssd, SystemsError> {
    let refuse = |message: String| SystemsError::Invalid {
        model: default.name.clone(),
        message,
    };
    let mut ssd = default.clone();
    let Some(k) = ssd.components.iter().position(|c| c.name == EKF_CALIBRATED) else {
        return Err(refuse(format!("no component {EKF_CALIBRATED:?}")));
    };
    let file = calibration_file.to_str().ok_or_else(|| {
        refuse(format!(
            "the calibration file {} is not valid UTF-8",
            calibration_file.display()
        ))
    })?;
    let ekf = ssd.components[k].clone();
    let is_sensor = |n: &str| n.starts_with("acc_pose[") || n.starts_with("acc_bias[");
    let mut truth = ekf.clone();
    truth.name = EKF_TRUE.into();
    let mut full = ekf.clone();
    full.name = EKF_FULL.into();
    full.parameters.retain(|(n, _)| n != "estimator");
    full.parameters
        .push(("estimator".into(), ParameterValue::String(EKF_FULL.into())));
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
    calibrated.connectors.push(Connector {
        name: "calibration_file".into(),
        kind: ConnectorKind::Parameter,
        connector_type: Some(BaseType::String),
    });
    ssd.components.insert(k + 1, truth);
    ssd.components.insert(k + 2, nominal);
    ssd.components.insert(k + 3, full);
    let extra: Vec<_> = ssd
        .connections
        .iter()
        .filter(|c| c.to_instance == EKF_CALIBRATED)
        .flat_map(|c| {
            [EKF_TRUE, EKF_NOMINAL, EKF_FULL].map(|to| Connection {
                to_instance: to.into(),
                ..c.clone()
            })
        })
        .collect();
    ssd.connections.extend(extra);
    for c in &mut ssd.components {
        if STUDY_SMOOTHED.contains(&c.name.as_str()) {
            c.parameters.retain(|(n, _)| n != "smoother_lag");
            c.parameters.push((
                "smoother_lag".into(),
                ParameterValue::Real(STUDY_SMOOTHER_LAG),
            ));
            if !c.connectors.iter().any(|k| k.name == "smoother_lag") {
                c.connectors.push(Connector {
                    name: "smoother_lag".into(),
                    kind: ConnectorKind::Parameter,
                    connector_type: Some(BaseType::Real),
                });
            }
        }
    }
    ssd.name = "qddot_study".into();
    Ok(ssd)
}

/// Reads `modelDescription.xml` from an `.fmu` without loading its binary.
pub fn read_model_description(fmu: &Path) -> Result<ModelDescription, SystemsError> {
    let fail = |message: String| SystemsError::Fmi {
        fmu: fmu.to_owned(),
        message,
    };
    let file = std::fs::File::open(fmu).map_err(|e| fail(e.to_string()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| fail(e.to_string()))?;
    let mut entry = zip
        .by_name("modelDescription.xml")
        .map_err(|e| fail(format!("modelDescription.xml: {e}")))?;
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut entry, &mut xml).map_err(|e| fail(e.to_string()))?;
    ModelDescription::parse(&xml).map_err(|e| fail(e.to_string()))
}

/// Loads the packed FMU at `fmu` (unpacking it once) and instantiates it once with the GUID
/// of its modelDescription, then frees the instance. A refusal that names the GUID means the
/// modelDescription is stale: [`SystemsError::Stale`] names `modelDescription/<id>.xml`.
pub fn load_fresh(fmu: &Path) -> Result<Fmu, SystemsError> {
    let loaded = Fmu::from_file(fmu).map_err(|source| SystemsError::Load {
        fmu: fmu.to_owned(),
        source,
    })?;
    let md = loaded.model_description();
    let id = md
        .cs_model_identifier()
        .unwrap_or(&md.model_name)
        .to_owned();
    match loaded.instantiate("pack_freshness_check", false, false) {
        Ok(instance) => drop(instance),
        Err(e) if e.error.message.to_ascii_lowercase().contains("guid") => {
            return Err(SystemsError::Stale {
                xml: format!("modelDescription/{id}.xml"),
                fmu: fmu.to_owned(),
                guid: md.guid.clone(),
                message: e.error.message,
            });
        }
        Err(e) => {
            return Err(SystemsError::Fmi {
                fmu: fmu.to_owned(),
                message: e.to_string(),
            });
        }
    }
    Ok(loaded)
}

/// Reads Real variables of `fmu` after initialization with `parameters` (instantiate →
/// setupExperiment(t0) → parameters → enter/exit initialization → getReal → free): the
/// calculated parameters of a configuration.
pub fn values_after_initialization(
    fmu: &Fmu,
    fmu_path: &Path,
    parameters: &[(String, ParameterValue)],
    start_time: f64,
    names: &[String],
) -> Result<Vec<f64>, SystemsError> {
    let md = fmu.model_description();
    let fail = |message: String| SystemsError::Fmi {
        fmu: fmu_path.to_owned(),
        message,
    };
    let vrs = names
        .iter()
        .map(|n| {
            md.variable(n)
                .filter(|v| v.base_type == BaseType::Real)
                .map(|v| v.value_reference)
                .ok_or_else(|| invalid(md, format!("no Real variable {n:?}")))
        })
        .collect::<Result<Vec<u32>, _>>()?;
    const INSTANCE: &str = "calculated_parameters";
    let mut inst = fmu
        .instantiate(INSTANCE, false, false)
        .map_err(|e| fail(e.to_string()))?;
    let call = |e: SlaveError| fail(format!("instance {INSTANCE}: {e}"));
    inst.setup_experiment(start_time, None).map_err(call)?;
    for (name, value) in parameters {
        set_parameter(&mut inst, name, value, start_time).map_err(|e| fail(e.to_string()))?;
    }
    inst.enter_initialization_mode().map_err(call)?;
    inst.exit_initialization_mode().map_err(call)?;
    let mut out = vec![f64::NAN; vrs.len()];
    inst.get_real(&vrs, &mut out).map_err(call)?;
    if let Some(k) = out.iter().position(|v| !v.is_finite()) {
        return Err(fail(format!("{} is {} (not finite)", names[k], out[k])));
    }
    Ok(out)
}

/// The estimator parameters that give every estimator the plant's TRUE sensors, as
/// `(estimator parameter, value)`, for i = 1..n (the plant's [`joint_count`]):
/// - `acc_pose[i].{d,theta,r,alpha}` = the start values of the plant's parameters
///   `acc_true[i].{d,theta,r,alpha}` in its modelDescription;
/// - `acc_bias[i].{x,y,z}` = the plant's calculated parameters `acc_true[i].bias_{x,y,z}` (the
///   seeded 25 °C biases), read from `plant` after initialization with `plant_parameters`
///   ([`values_after_initialization`]).
///
/// A missing plant variable or an unparsable start value is an error naming it.
pub fn true_sensor_bindings(
    plant: &Fmu,
    fmu_path: &Path,
    plant_parameters: &[(String, ParameterValue)],
    start_time: f64,
) -> Result<Vec<(String, f64)>, SystemsError> {
    let md = plant.model_description();
    let n = joint_count(md)?;
    let mut out = Vec::with_capacity(n * (POSE_FIELDS.len() + AXES.len()));
    for field in POSE_FIELDS {
        for i in 1..=n {
            let name = format!("acc_true[{i}].{field}");
            md.variable(&name)
                .filter(|v| v.causality == Causality::Parameter && v.base_type == BaseType::Real)
                .ok_or_else(|| {
                    invalid(
                        md,
                        format!(
                            "no Real parameter {name:?} (the true sensor mounting the \
                             estimators are given)"
                        ),
                    )
                })?;
            out.push((format!("acc_pose[{i}].{field}"), start_value(md, &name)?));
        }
    }
    let mut names = Vec::with_capacity(n * AXES.len());
    let mut bindings = Vec::with_capacity(n * AXES.len());
    for axis in AXES {
        for i in 1..=n {
            names.push(format!("acc_true[{i}].bias_{axis}"));
            bindings.push(format!("acc_bias[{i}].{axis}"));
        }
    }
    let biases =
        values_after_initialization(plant, fmu_path, plant_parameters, start_time, &names)?;
    out.extend(bindings.into_iter().zip(biases));
    Ok(out)
}

/// Adds `bindings` (estimator parameter, value) to every estimator component of `ssd`
/// (instances named in [`ESTIMATORS`]) as Real parameter bindings with their connectors,
/// replacing earlier bindings of the same names. A name the estimator's modelDescription does
/// not declare as a Real parameter is an error naming it.
pub fn bind_estimator_parameters(
    ssd: &mut Ssd,
    estimator: &ModelDescription,
    bindings: &[(String, f64)],
) -> Result<(), SystemsError> {
    for (name, _) in bindings {
        match estimator.variable(name) {
            Some(v) if v.causality == Causality::Parameter && v.base_type == BaseType::Real => {}
            _ => {
                return Err(invalid(
                    estimator,
                    format!("no Real parameter {name:?} to take the plant's true sensor value"),
                ));
            }
        }
    }
    for comp in ssd
        .components
        .iter_mut()
        .filter(|c| ESTIMATORS.contains(&c.name.as_str()))
    {
        for (name, value) in bindings {
            comp.parameters.retain(|(n, _)| n != name);
            comp.parameters
                .push((name.clone(), ParameterValue::Real(*value)));
            if !comp.connectors.iter().any(|k| &k.name == name) {
                comp.connectors.push(Connector {
                    name: name.clone(),
                    kind: ConnectorKind::Parameter,
                    connector_type: Some(BaseType::Real),
                });
            }
        }
    }
    Ok(())
}

/// The bindings of `instance` in `ssd`.
pub fn component_parameters(ssd: &Ssd, instance: &str) -> Vec<(String, ParameterValue)> {
    ssd.components
        .iter()
        .find(|c| c.name == instance)
        .map(|c| c.parameters.clone())
        .unwrap_or_default()
}

/// Sets (or replaces) the binding `name` of `instance` in `ssd`; nothing if there is no such
/// instance.
pub fn set_binding(ssd: &mut Ssd, instance: &str, name: &str, value: ParameterValue) {
    if let Some(c) = ssd.components.iter_mut().find(|c| c.name == instance) {
        c.parameters.retain(|(n, _)| n != name);
        c.parameters.push((name.to_owned(), value));
    }
}

/// The trajectory's calculated parameter `duration` for the bindings of `ssd`'s `trajectory`.
pub fn sequence_duration(ssd: &Ssd, trajectory: &Fmu, path: &Path) -> Result<f64, SystemsError> {
    let params = component_parameters(ssd, TRAJECTORY_INSTANCE);
    let d = values_after_initialization(trajectory, path, &params, 0.0, &["duration".into()])?;
    match d.first() {
        Some(&d) if d > 0.0 => Ok(d),
        other => Err(SystemsError::Fmi {
            fmu: path.to_owned(),
            message: format!("JointTrajectory's duration is {other:?}"),
        }),
    }
}

fn load_ours(fmu_dir: &Path) -> Result<[Fmu; 3], SystemsError> {
    let [t, p, e] = OUR_FMUS.map(|c| fmu_dir.join(c.file_name()));
    Ok([load_fresh(&t)?, load_fresh(&p)?, load_fresh(&e)?])
}

fn resources(fmu_dir: &Path) -> Vec<(String, PathBuf)> {
    OUR_FMUS
        .iter()
        .map(|c| (c.file_name(), fmu_dir.join(c.file_name())))
        .collect()
}

/// Writes `<fmu_dir>/default.ssp` from the three FMUs in `fmu_dir`: each is loaded and checked
/// for freshness ([`load_fresh`]), the plant's true sensors are read
/// ([`true_sensor_bindings`]) and bound to every estimator.
pub fn write_default_ssp(fmu_dir: &Path) -> Result<PathBuf, SystemsError> {
    let [trajectory, plant, estimator] = load_ours(fmu_dir)?;
    let mut ssd = default_ssd(
        trajectory.model_description(),
        plant.model_description(),
        estimator.model_description(),
    )?;
    let truth = true_sensor_bindings(
        &plant,
        &fmu_dir.join(PLANT.file_name()),
        &component_parameters(&ssd, PLANT_INSTANCE),
        ssd.start_time.unwrap_or(0.0),
    )?;
    bind_estimator_parameters(&mut ssd, estimator.model_description(), &truth)?;
    let out = fmu_dir.join("default.ssp");
    write_ssp_zip(&ssd, &resources(fmu_dir), &out)?;
    Ok(out)
}

/// Writes `<fmu_dir>/calibration.ssp` ([`calibration_ssd`] with the sequence of the packed
/// trajectory's robot: [`CalibrationSequence::from_start_values`] when it carries
/// `robot.json`, else [`CalibrationSequence::for_trajectory`]) from the three FMUs in
/// `fmu_dir`; its DefaultExperiment ends at the trajectory's calculated `duration` +
/// [`EXTRA_STEPS`]·[`STEP`].
pub fn write_calibration_ssp(fmu_dir: &Path) -> Result<PathBuf, SystemsError> {
    let [trajectory, plant, estimator] = load_ours(fmu_dir)?;
    let carries_robot = trajectory
        .unpacked_dir()
        .join("resources")
        .join(robot::resources::ROBOT_FILE)
        .is_file();
    let sequence = if carries_robot {
        CalibrationSequence::from_start_values(trajectory.model_description())?
    } else {
        CalibrationSequence::for_trajectory(trajectory.model_description())?
    };
    let mut ssd = calibration_ssd(
        trajectory.model_description(),
        plant.model_description(),
        estimator.model_description(),
        &sequence,
    )?;
    let duration = sequence_duration(&ssd, &trajectory, &fmu_dir.join(TRAJECTORY.file_name()))?;
    ssd.stop_time = Some(duration + EXTRA_STEPS as f64 * STEP);
    let out = fmu_dir.join("calibration.ssp");
    write_ssp_zip(&ssd, &resources(fmu_dir), &out)?;
    Ok(out)
}
