//! Packaging our FMUs and writing the default system.
//!
//! `harness pack` runs `cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu`,
//! then for each FMU crate writes `target/fmu/<modelIdentifier>.fmu` with, at the zip root
//! (deflate, forward slashes):
//! - `modelDescription.xml`, copied from `modelDescription/<modelIdentifier>.xml`;
//! - `binaries/linux64/<modelIdentifier>.so`, `target/release/lib<libname>.so` without its
//!   debug info (`strip --strip-debug`, else `objcopy --strip-debug`, else as built), after
//!   checking with `nm -D --defined-only` (when `nm` is installed) that it exports exactly the
//!   34 FMI 2.0 Co-Simulation functions;
//! - `documentation/index.html`, generated from the model description.
//!
//! Then every packed FMU is loaded and instantiated once with the GUID of its
//! modelDescription ([`load_fresh`]): a binary that refuses it means
//! `modelDescription/<modelIdentifier>.xml` is stale ([`PackError::Stale`]).
//!
//! Finally `target/fmu/default.ssp` (see [`default_ssd`]), where every estimator is given the
//! plant's TRUE sensor mountings and 25 °C biases ([`true_sensor_bindings`]), and
//! `target/fmu/calibration.ssp`, the accelerometer calibration system
//! ([`crate::calibrate::calibration_ssd`]).

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

use crate::fmi::{FMI2_CS_SYMBOLS, Fmu, LoadError};
use crate::master::{Connection, ParameterValue, set_parameter};
use crate::model_description::{Causality, ModelDescription, VarType};
use crate::slave::Slave as _;
use crate::ssp::{Connector, ConnectorKind, ConnectorType, Ssd, SspComponent, write_ssp_zip};

/// One FMU crate of the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuCrate {
    /// Cargo package name.
    pub package: &'static str,
    /// `[lib] name` (the library is `lib<lib_name>.so`).
    pub lib_name: &'static str,
    /// `modelIdentifier` (the FMU and its binary are named after it).
    pub model_identifier: &'static str,
}

/// The trajectory generator FMU.
pub const TRAJECTORY: FmuCrate = FmuCrate {
    package: "trajectory-fmu",
    lib_name: "trajectory_fmu",
    model_identifier: "JointTrajectory",
};
/// The plant FMU.
pub const PLANT: FmuCrate = FmuCrate {
    package: "plant-fmu",
    lib_name: "plant_fmu",
    model_identifier: "FlexibleJointArm",
};
/// The estimator FMU.
pub const ESTIMATOR: FmuCrate = FmuCrate {
    package: "estimator-fmu",
    lib_name: "estimator_fmu",
    model_identifier: "JointStateEstimator",
};
/// All three, in build order.
pub const OUR_FMUS: [FmuCrate; 3] = [TRAJECTORY, PLANT, ESTIMATOR];

/// The estimator instances of the default system; each instance is named after the value of
/// its `estimator` parameter.
pub const ESTIMATORS: [&str; 4] = ["ekf", "kf", "fd_butterworth", "fd"];
/// Joints of the arm.
pub const JOINTS: usize = 7;
/// Instance names of the default system.
pub const TRAJECTORY_INSTANCE: &str = "trajectory";
/// Instance name of the plant in the default system.
pub const PLANT_INSTANCE: &str = "plant";

/// The SSP component type of an FMU.
const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";

/// Why packing failed.
#[derive(Debug, thiserror::Error)]
pub enum PackError {
    /// File-system failure.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// `cargo build` failed.
    #[error("{0}")]
    Build(String),
    /// A required input file is missing.
    #[error("{what} not found at {} ({hint})", path.display())]
    Missing {
        /// What is missing.
        what: String,
        /// Where it was expected.
        path: PathBuf,
        /// How to make it.
        hint: String,
    },
    /// The model description is unusable.
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// Zip failure.
    #[error("{}: {source}", path.display())]
    Zip {
        /// The archive.
        path: PathBuf,
        /// The cause.
        source: zip::result::ZipError,
    },
    /// SSP writing failed.
    #[error(transparent)]
    Ssp(#[from] crate::ssp::SspError),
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
    /// A packed FMU could not be loaded.
    #[error("{}: {source}", fmu.display())]
    Load {
        /// The packed FMU.
        fmu: PathBuf,
        /// The cause.
        source: LoadError,
    },
    /// A call on a packed FMU failed (reading the plant's true sensor parameters).
    #[error("{}: {message}", fmu.display())]
    Fmi {
        /// The packed FMU.
        fmu: PathBuf,
        /// The failing call and its message.
        message: String,
    },
    /// The library does not export exactly the 34 FMI 2.0 CS functions.
    #[error("{}: {message}", library.display())]
    Exports {
        /// The shared library.
        library: PathBuf,
        /// Missing and extra symbols.
        message: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackError + '_ {
    move |source| PackError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Where the workspace and its target directory are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Workspace {
    /// The workspace root (holding the root Cargo.toml).
    pub root: PathBuf,
    /// The cargo target directory.
    pub target: PathBuf,
}

impl Workspace {
    /// The workspace this harness was built in (`harness/..`), with `CARGO_TARGET_DIR` if set.
    pub fn locate() -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        Self::at(root)
    }

    /// A workspace at `root` (target from `CARGO_TARGET_DIR`, else `root/target`).
    pub fn at(root: PathBuf) -> Self {
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(t) => {
                let t = PathBuf::from(t);
                if t.is_absolute() { t } else { root.join(t) }
            }
            None => root.join("target"),
        };
        Self { root, target }
    }

    /// `target/fmu`.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target.join("fmu")
    }

    /// `target/fmu/default.ssp`.
    pub fn default_ssp(&self) -> PathBuf {
        self.fmu_dir().join("default.ssp")
    }
}

/// `cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu`.
pub fn cargo_build_release(ws: &Workspace) -> Result<(), PackError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&ws.root).args(["build", "--release"]);
    for c in [PLANT, ESTIMATOR, TRAJECTORY] {
        cmd.args(["-p", c.package]);
    }
    log::info!("running {cmd:?}");
    let status = cmd.status().map_err(io(&ws.root))?;
    if status.success() {
        Ok(())
    } else {
        Err(PackError::Build(format!(
            "cargo build --release of the FMU crates failed ({status})"
        )))
    }
}

fn html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// `documentation/index.html`: the model description and every variable (name, causality,
/// variability, type, start, unit, description).
pub fn documentation_html(md: &ModelDescription) -> String {
    let mut s = String::new();
    s.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">\n");
    s.push_str(&format!("<title>{}</title>\n", html(&md.model_name)));
    s.push_str(
        "<style>body{font-family:sans-serif}table{border-collapse:collapse}\
         td,th{border:1px solid #aaa;padding:2px 6px;text-align:left}</style>\n</head>\n<body>\n",
    );
    s.push_str(&format!("<h1>{}</h1>\n", html(&md.model_name)));
    if let Some(d) = &md.description {
        s.push_str(&format!("<p>{}</p>\n", html(d)));
    }
    s.push_str("<ul>\n");
    s.push_str(&format!(
        "<li>FMI version: {}</li>\n",
        html(&md.fmi_version)
    ));
    s.push_str(&format!("<li>GUID: <code>{}</code></li>\n", html(&md.guid)));
    if let Some(id) = md.cs_model_identifier() {
        s.push_str(&format!(
            "<li>Co-Simulation, modelIdentifier <code>{}</code></li>\n",
            html(id)
        ));
    }
    if let Some(tool) = &md.generation_tool {
        s.push_str(&format!("<li>Generated by {}</li>\n", html(tool)));
    }
    s.push_str("</ul>\n<h2>Variables</h2>\n<table>\n");
    s.push_str(
        "<tr><th>name</th><th>causality</th><th>variability</th><th>type</th><th>start</th>\
         <th>unit</th><th>description</th></tr>\n",
    );
    for v in &md.variables {
        s.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            html(&v.name),
            v.causality,
            v.variability,
            v.var_type,
            html(v.start.as_deref().unwrap_or("")),
            html(v.unit.as_deref().unwrap_or("")),
            html(v.description.as_deref().unwrap_or("")),
        ));
    }
    s.push_str("</table>\n</body>\n</html>\n");
    s
}

/// Writes one `.fmu` from a modelDescription.xml and a shared library; returns the parsed
/// description. The binary goes to `binaries/linux64/<modelIdentifier>.so`.
pub fn package_fmu(
    model_description: &Path,
    library: &Path,
    out: &Path,
) -> Result<ModelDescription, PackError> {
    let xml = std::fs::read_to_string(model_description).map_err(io(model_description))?;
    let md = ModelDescription::parse(&xml).map_err(|e| PackError::Invalid {
        path: model_description.to_owned(),
        message: e.to_string(),
    })?;
    let id = md
        .cs_model_identifier()
        .ok_or_else(|| PackError::Invalid {
            path: model_description.to_owned(),
            message: "no <CoSimulation modelIdentifier=...>".into(),
        })?
        .to_owned();
    let so = std::fs::read(library).map_err(io(library))?;
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let file = std::fs::File::create(out).map_err(io(out))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let zerr = |source| PackError::Zip {
        path: out.to_owned(),
        source,
    };
    let doc = documentation_html(&md);
    let entries: [(String, &[u8], u32); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
        (format!("binaries/linux64/{id}.so"), &so, 0o755),
        ("documentation/index.html".into(), doc.as_bytes(), 0o644),
    ];
    for (name, bytes, mode) in entries.iter() {
        zip.start_file(name.as_str(), opts.unix_permissions(*mode))
            .map_err(zerr)?;
        zip.write_all(bytes).map_err(io(out))?;
    }
    zip.finish().map_err(zerr)?;
    Ok(md)
}

fn check_var(
    md: &ModelDescription,
    inst: &str,
    name: &str,
    causality: Causality,
) -> Result<(), PackError> {
    match md.variable(name) {
        Some(v) if v.causality == causality => Ok(()),
        Some(v) => Err(PackError::Invalid {
            path: PathBuf::from(&md.model_name),
            message: format!(
                "{inst}.{name} has causality {} (expected {causality})",
                v.causality
            ),
        }),
        None => Err(PackError::Invalid {
            path: PathBuf::from(&md.model_name),
            message: format!("{inst}: {} has no variable {name:?}", md.model_name),
        }),
    }
}

fn param(
    md: &ModelDescription,
    inst: &str,
    name: &str,
    value: ParameterValue,
) -> Option<(String, ParameterValue)> {
    match md.variable(name) {
        Some(v) if v.causality == Causality::Parameter => {
            let value = match (v.var_type, value) {
                (VarType::Real, ParameterValue::Integer(x)) => ParameterValue::Real(f64::from(x)),
                (_, value) => value,
            };
            Some((name.to_owned(), value))
        }
        _ => {
            log::warn!(
                "{inst}: {} has no parameter {name:?}; not bound in default.ssp",
                md.model_name
            );
            None
        }
    }
}

/// The default study's system: `trajectory` (JointTrajectory) → `plant` (FlexibleJointArm) →
/// one JointStateEstimator per entry of [`ESTIMATORS`], all reading the same plant outputs.
///
/// Connections, for i = 1..7: `trajectory.{q_d,qd_d,qdd_d}[i] → plant.{q_d,qd_d,qdd_d}[i]`;
/// `plant.q_meas[i] → <est>.q_meas[i]` and `plant.acc[i].{x,y,z} → <est>.acc[i].{x,y,z}`.
/// Parameters: trajectory `mode="multisine"`, `seed=1`; plant `seed=1`, `robot="table_one"`;
/// each estimator `estimator="<its name>"` (a parameter the FMU lacks is skipped with a
/// warning). DefaultExperiment 0 to 20 s. Every connected variable must exist with the right
/// causality, otherwise this is an error.
pub fn default_ssd(
    trajectory: &ModelDescription,
    plant: &ModelDescription,
    estimator: &ModelDescription,
) -> Result<Ssd, PackError> {
    let mut connections = Vec::new();
    let mut connect = |from: &str, fv: String, to: &str, tv: String| {
        connections.push(Connection {
            from_instance: from.into(),
            from_variable: fv,
            to_instance: to.into(),
            to_variable: tv,
        });
    };
    for i in 1..=JOINTS {
        for base in ["q_d", "qd_d", "qdd_d"] {
            connect(
                TRAJECTORY_INSTANCE,
                format!("{base}[{i}]"),
                PLANT_INSTANCE,
                format!("{base}[{i}]"),
            );
        }
    }
    for est in ESTIMATORS {
        for i in 1..=JOINTS {
            connect(
                PLANT_INSTANCE,
                format!("q_meas[{i}]"),
                est,
                format!("q_meas[{i}]"),
            );
            for axis in ["x", "y", "z"] {
                connect(
                    PLANT_INSTANCE,
                    format!("acc[{i}].{axis}"),
                    est,
                    format!("acc[{i}].{axis}"),
                );
            }
        }
    }
    let mut components = vec![
        SspComponent {
            name: TRAJECTORY_INSTANCE.into(),
            source: format!("resources/{}.fmu", TRAJECTORY.model_identifier),
            component_type: Some(FMU_TYPE.into()),
            connectors: Vec::new(),
            parameters: [
                param(
                    trajectory,
                    TRAJECTORY_INSTANCE,
                    "mode",
                    ParameterValue::String("multisine".into()),
                ),
                param(
                    trajectory,
                    TRAJECTORY_INSTANCE,
                    "seed",
                    ParameterValue::Integer(1),
                ),
            ]
            .into_iter()
            .flatten()
            .collect(),
        },
        SspComponent {
            name: PLANT_INSTANCE.into(),
            source: format!("resources/{}.fmu", PLANT.model_identifier),
            component_type: Some(FMU_TYPE.into()),
            connectors: Vec::new(),
            parameters: [
                param(plant, PLANT_INSTANCE, "seed", ParameterValue::Integer(1)),
                param(
                    plant,
                    PLANT_INSTANCE,
                    "robot",
                    ParameterValue::String("table_one".into()),
                ),
            ]
            .into_iter()
            .flatten()
            .collect(),
        },
    ];
    for est in ESTIMATORS {
        components.push(SspComponent {
            name: est.into(),
            source: format!("resources/{}.fmu", ESTIMATOR.model_identifier),
            component_type: Some(FMU_TYPE.into()),
            connectors: Vec::new(),
            parameters: param(
                estimator,
                est,
                "estimator",
                ParameterValue::String(est.into()),
            )
            .into_iter()
            .collect(),
        });
    }
    let md_of = |inst: &str| match inst {
        TRAJECTORY_INSTANCE => trajectory,
        PLANT_INSTANCE => plant,
        _ => estimator,
    };
    // Declare every connected variable as a connector (kind and type), then parameters.
    for c in &connections {
        check_var(
            md_of(&c.from_instance),
            &c.from_instance,
            &c.from_variable,
            Causality::Output,
        )?;
        check_var(
            md_of(&c.to_instance),
            &c.to_instance,
            &c.to_variable,
            Causality::Input,
        )?;
        for (inst, var, kind) in [
            (&c.from_instance, &c.from_variable, ConnectorKind::Output),
            (&c.to_instance, &c.to_variable, ConnectorKind::Input),
        ] {
            if let Some(comp) = components.iter_mut().find(|k| &k.name == inst)
                && !comp.connectors.iter().any(|k| &k.name == var)
            {
                comp.connectors.push(Connector {
                    name: var.clone(),
                    kind,
                    connector_type: Some(ConnectorType::Real),
                });
            }
        }
    }
    for comp in &mut components {
        let md = md_of(&comp.name);
        for (name, _) in &comp.parameters {
            let connector_type = md.variable(name).map(|v| match v.var_type {
                VarType::Real => ConnectorType::Real,
                VarType::Integer | VarType::Enumeration => ConnectorType::Integer,
                VarType::Boolean => ConnectorType::Boolean,
                VarType::String => ConnectorType::String,
            });
            comp.connectors.push(Connector {
                name: name.clone(),
                kind: ConnectorKind::Parameter,
                connector_type,
            });
        }
    }
    Ok(Ssd {
        name: "qddot-default".into(),
        system_name: "arm_with_estimators".into(),
        components,
        connections,
        start_time: Some(0.0),
        stop_time: Some(20.0),
    })
}

/// Reads `modelDescription.xml` from an `.fmu` without loading its binary.
pub fn read_model_description(fmu: &Path) -> Result<ModelDescription, PackError> {
    let file = std::fs::File::open(fmu).map_err(io(fmu))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|source| PackError::Zip {
        path: fmu.to_owned(),
        source,
    })?;
    let mut entry = zip
        .by_name("modelDescription.xml")
        .map_err(|source| PackError::Zip {
            path: fmu.to_owned(),
            source,
        })?;
    let mut xml = String::new();
    std::io::Read::read_to_string(&mut entry, &mut xml).map_err(io(fmu))?;
    ModelDescription::parse(&xml).map_err(|e| PackError::Invalid {
        path: fmu.to_owned(),
        message: e.to_string(),
    })
}

/// Loads the packed FMU at `fmu` (unpacking it once) and instantiates it once with the GUID
/// of its modelDescription, then frees the instance. A refusal that names the GUID means the
/// modelDescription is stale: [`PackError::Stale`] names `modelDescription/<id>.xml`.
pub fn load_fresh(fmu: &Path) -> Result<Fmu, PackError> {
    let loaded = Fmu::from_file(fmu).map_err(|source| PackError::Load {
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
            return Err(PackError::Stale {
                xml: format!("modelDescription/{id}.xml"),
                fmu: fmu.to_owned(),
                guid: md.guid.clone(),
                message: e.error.message,
            });
        }
        Err(e) => {
            return Err(PackError::Fmi {
                fmu: fmu.to_owned(),
                message: e.to_string(),
            });
        }
    }
    Ok(loaded)
}

/// The DH fields of a sensor mounting, in the names both FMUs use (paper eq. 7).
pub const POSE_FIELDS: [&str; 4] = ["d", "theta", "r", "alpha"];
/// Sensor axes.
pub const AXES: [&str; 3] = ["x", "y", "z"];

/// The estimator parameters that give every estimator the plant's TRUE sensors, as
/// `(estimator parameter, value)`, for i = 1..7:
/// - `acc_pose[i].{d,theta,r,alpha}` = the start values of the plant's parameters
///   `acc_true[i].{d,theta,r,alpha}` in its modelDescription;
/// - `acc_bias[i].{x,y,z}` = the plant's calculated parameters `acc_true[i].bias_{x,y,z}` (the
///   seeded 25 °C biases), read from `plant` after initialization with `plant_parameters`
///   (instantiate → setupExperiment(start_time) → parameters → enter/exit initialization →
///   getReal → free).
///
/// A missing plant variable or an unparsable start value is an error naming it.
pub fn true_sensor_bindings(
    plant: &Fmu,
    fmu_path: &Path,
    plant_parameters: &[(String, ParameterValue)],
    start_time: f64,
) -> Result<Vec<(String, f64)>, PackError> {
    let md = plant.model_description();
    let invalid = |message: String| PackError::Invalid {
        path: fmu_path.to_owned(),
        message,
    };
    let mut out = Vec::with_capacity(JOINTS * (POSE_FIELDS.len() + AXES.len()));
    for field in POSE_FIELDS {
        for i in 1..=JOINTS {
            let name = format!("acc_true[{i}].{field}");
            let v = md
                .variable(&name)
                .filter(|v| v.causality == Causality::Parameter && v.var_type == VarType::Real)
                .ok_or_else(|| {
                    invalid(format!(
                        "{} has no Real parameter {name:?} (the true sensor mounting the \
                         estimators are given)",
                        md.model_name
                    ))
                })?;
            let start = v
                .start
                .as_deref()
                .and_then(|s| s.trim().parse::<f64>().ok())
                .ok_or_else(|| {
                    invalid(format!(
                        "{}.{name} has no numeric start value ({:?})",
                        md.model_name, v.start
                    ))
                })?;
            out.push((format!("acc_pose[{i}].{field}"), start));
        }
    }
    let mut vrs = Vec::with_capacity(JOINTS * AXES.len());
    let mut names = Vec::with_capacity(JOINTS * AXES.len());
    for axis in AXES {
        for i in 1..=JOINTS {
            let name = format!("acc_true[{i}].bias_{axis}");
            let v = md
                .variable(&name)
                .filter(|v| v.var_type == VarType::Real)
                .ok_or_else(|| {
                    invalid(format!(
                        "{} has no Real variable {name:?} (the true 25 °C bias the estimators \
                         are given)",
                        md.model_name
                    ))
                })?;
            vrs.push(v.value_reference);
            names.push(format!("acc_bias[{i}].{axis}"));
        }
    }
    let fail = |e: String| PackError::Fmi {
        fmu: fmu_path.to_owned(),
        message: e,
    };
    let mut inst = plant
        .instantiate("pack_true_sensors", false, false)
        .map_err(|e| fail(e.to_string()))?;
    let call = |e: crate::slave::SlaveError| fail(format!("instance pack_true_sensors: {e}"));
    inst.setup_experiment(start_time, None).map_err(call)?;
    for (name, value) in plant_parameters {
        set_parameter(&mut inst, name, value, start_time).map_err(|e| fail(e.to_string()))?;
    }
    inst.enter_initialization_mode().map_err(call)?;
    inst.exit_initialization_mode().map_err(call)?;
    let mut biases = vec![f64::NAN; vrs.len()];
    inst.get_real(&vrs, &mut biases).map_err(call)?;
    drop(inst);
    if let Some(k) = biases.iter().position(|b| !b.is_finite()) {
        return Err(fail(format!(
            "the plant's {} is {} (not finite)",
            names[k]
                .replace("acc_bias", "acc_true")
                .replace("].", "].bias_"),
            biases[k]
        )));
    }
    out.extend(names.into_iter().zip(biases));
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
) -> Result<(), PackError> {
    for (name, _) in bindings {
        match estimator.variable(name) {
            Some(v) if v.causality == Causality::Parameter && v.var_type == VarType::Real => {}
            _ => {
                return Err(PackError::Invalid {
                    path: PathBuf::from(&estimator.model_name),
                    message: format!(
                        "{} has no Real parameter {name:?} to take the plant's true sensor value",
                        estimator.model_name
                    ),
                });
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
                    connector_type: Some(ConnectorType::Real),
                });
            }
        }
    }
    Ok(())
}

/// Writes `<fmu_dir>/default.ssp` from the three FMUs in `fmu_dir`: each is loaded and checked
/// for freshness ([`load_fresh`]), the plant's true sensors are read
/// ([`true_sensor_bindings`]) and bound to every estimator.
pub fn write_default_ssp(fmu_dir: &Path) -> Result<PathBuf, PackError> {
    let path_of = |c: FmuCrate| fmu_dir.join(format!("{}.fmu", c.model_identifier));
    let loaded = OUR_FMUS
        .iter()
        .map(|&c| load_fresh(&path_of(c)))
        .collect::<Result<Vec<_>, _>>()?;
    let [trajectory, plant, estimator] = [&loaded[0], &loaded[1], &loaded[2]];
    let mut ssd = default_ssd(
        trajectory.model_description(),
        plant.model_description(),
        estimator.model_description(),
    )?;
    let plant_parameters = ssd
        .components
        .iter()
        .find(|c| c.name == PLANT_INSTANCE)
        .map(|c| c.parameters.clone())
        .unwrap_or_default();
    let truth = true_sensor_bindings(
        plant,
        &path_of(PLANT),
        &plant_parameters,
        ssd.start_time.unwrap_or(0.0),
    )?;
    bind_estimator_parameters(&mut ssd, estimator.model_description(), &truth)?;
    let resources: Vec<(String, PathBuf)> = OUR_FMUS
        .iter()
        .map(|&c| (format!("{}.fmu", c.model_identifier), path_of(c)))
        .collect();
    let out = fmu_dir.join("default.ssp");
    write_ssp_zip(&ssd, &resources, &out)?;
    Ok(out)
}

/// Copies `library` to `dir` without its debug info: `strip --strip-debug -o`, else
/// `objcopy --strip-debug`. Returns `None` (and the caller packs the library as built) when
/// neither tool is installed or both fail.
pub fn strip_debug(library: &Path, dir: &Path) -> Option<PathBuf> {
    let name = library.file_name()?;
    let out = dir.join(name);
    let attempts: [(&str, Vec<&std::ffi::OsStr>); 2] = [
        (
            "strip",
            vec![
                "--strip-debug".as_ref(),
                "-o".as_ref(),
                out.as_os_str(),
                library.as_os_str(),
            ],
        ),
        (
            "objcopy",
            vec![
                "--strip-debug".as_ref(),
                library.as_os_str(),
                out.as_os_str(),
            ],
        ),
    ];
    for (tool, args) in attempts {
        match Command::new(tool).args(&args).output() {
            Ok(o) if o.status.success() && out.is_file() => return Some(out.clone()),
            Ok(o) => log::warn!(
                "{tool} --strip-debug {} failed ({}): {}",
                library.display(),
                o.status,
                String::from_utf8_lossy(&o.stderr).trim()
            ),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                log::debug!("{tool} is not installed");
            }
            Err(e) => log::warn!("cannot run {tool}: {e}"),
        }
    }
    log::info!(
        "packing {} with its debug info (neither strip nor objcopy worked)",
        library.display()
    );
    None
}

/// The defined dynamic symbols of `library` (`nm -D --defined-only`), or `None` when `nm` is
/// not installed.
pub fn defined_dynamic_symbols(library: &Path) -> Result<Option<Vec<String>>, PackError> {
    let out = match Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(library)
        .output()
    {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(library)(e)),
    };
    if !out.status.success() {
        return Err(PackError::Exports {
            library: library.to_owned(),
            message: format!(
                "nm -D --defined-only failed ({}): {}",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        });
    }
    // Lines are `ADDRESS TYPE NAME` (the address is absent for some types).
    Ok(Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().last())
            .map(|n| n.split('@').next().unwrap_or(n).to_owned())
            .collect(),
    ))
}

/// Checks that `library` exports exactly the 34 FMI 2.0 CS functions ([`FMI2_CS_SYMBOLS`]);
/// skipped (Ok) when `nm` is not installed.
pub fn check_exports(library: &Path) -> Result<(), PackError> {
    let Some(symbols) = defined_dynamic_symbols(library)? else {
        log::info!("nm is not installed: export check skipped");
        return Ok(());
    };
    let missing: Vec<&str> = FMI2_CS_SYMBOLS
        .iter()
        .copied()
        .filter(|s| !symbols.iter().any(|x| x == s))
        .collect();
    let extra: Vec<&str> = symbols
        .iter()
        .map(String::as_str)
        .filter(|s| !FMI2_CS_SYMBOLS.contains(s))
        .collect();
    if missing.is_empty() && extra.is_empty() {
        Ok(())
    } else {
        Err(PackError::Exports {
            library: library.to_owned(),
            message: format!(
                "must export exactly the 34 FMI 2.0 CS functions; missing {missing:?}, extra {extra:?}"
            ),
        })
    }
}

/// What `pack` wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PackReport {
    /// The `.fmu` files.
    pub fmus: Vec<PathBuf>,
    /// `default.ssp`.
    pub ssp: PathBuf,
    /// `calibration.ssp` (see [`crate::calibrate`]).
    pub calibration_ssp: PathBuf,
}

/// Builds (when `build`) and packs every FMU crate (debug info stripped, exports checked),
/// checks that every packed binary accepts its modelDescription's GUID, then writes
/// default.ssp with the plant's true sensors bound to the estimators and calibration.ssp
/// ([`crate::calibrate::write_calibration_ssp`]).
pub fn pack(ws: &Workspace, build: bool) -> Result<PackReport, PackError> {
    if build {
        cargo_build_release(ws)?;
    }
    let dir = ws.fmu_dir();
    let scratch = tempfile::Builder::new()
        .prefix("qddot-pack-")
        .tempdir()
        .map_err(io(&dir))?;
    let mut fmus = Vec::new();
    for c in OUR_FMUS {
        let md = ws
            .root
            .join("modelDescription")
            .join(format!("{}.xml", c.model_identifier));
        if !md.is_file() {
            return Err(PackError::Missing {
                what: format!("modelDescription of {}", c.package),
                path: md,
                hint: format!("it is generated from {}'s variables table", c.package),
            });
        }
        let lib = ws
            .target
            .join("release")
            .join(format!("lib{}.so", c.lib_name));
        if !lib.is_file() {
            return Err(PackError::Missing {
                what: format!("shared library of {}", c.package),
                path: lib,
                hint: format!("cargo build --release -p {}", c.package),
            });
        }
        let packed_lib = strip_debug(&lib, scratch.path()).unwrap_or(lib);
        check_exports(&packed_lib)?;
        let out = dir.join(format!("{}.fmu", c.model_identifier));
        package_fmu(&md, &packed_lib, &out)?;
        log::info!("wrote {}", out.display());
        fmus.push(out);
    }
    let ssp = write_default_ssp(&dir)?;
    log::info!("wrote {}", ssp.display());
    let calibration_ssp = crate::calibrate::write_calibration_ssp(&dir)?;
    log::info!("wrote {}", calibration_ssp.display());
    Ok(PackReport {
        fmus,
        ssp,
        calibration_ssp,
    })
}

fn newest_mtime(path: &Path, newest: &mut SystemTime) {
    let Ok(meta) = std::fs::metadata(path) else {
        return;
    };
    if meta.is_dir() {
        if path
            .file_name()
            .is_some_and(|n| n == "target" || n == ".git")
        {
            return;
        }
        if let Ok(rd) = std::fs::read_dir(path) {
            for e in rd.flatten() {
                newest_mtime(&e.path(), newest);
            }
        }
    } else if let Ok(m) = meta.modified()
        && m > *newest
    {
        *newest = m;
    }
}

/// True when `target/fmu/default.ssp` is missing or older than any file under `fmu-src/`,
/// `modelDescription/`, or the root `Cargo.toml` / `Cargo.lock`.
pub fn needs_pack(ws: &Workspace) -> bool {
    let Ok(packed) = std::fs::metadata(ws.default_ssp()).and_then(|m| m.modified()) else {
        return true;
    };
    let mut newest = SystemTime::UNIX_EPOCH;
    for p in ["fmu-src", "modelDescription", "Cargo.toml", "Cargo.lock"] {
        newest_mtime(&ws.root.join(p), &mut newest);
    }
    newest > packed
}
