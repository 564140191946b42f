//! SSP 1.0 system structure: read `SystemStructure.ssd` from an `.ssp` zip or a folder, and
//! write one.
//!
//! Supported subset (what our studies, fmpy.ssp and libcosim use): one `ssd:System` with
//! `ssd:Component`s (`name`, `source`, `type`), their `ssd:Connectors`, `ssd:Connections`
//! between components, `ssd:ParameterBindings` with an inline `ssv:ParameterSet` (or a
//! `source` pointing to an `.ssv` file inside the package) holding Real / Integer / Boolean /
//! String values, and `ssd:DefaultExperiment`. Bindings on the system itself apply to
//! `component.variable` names. Nested systems and connections to system connectors are
//! reported as unsupported. Element names are matched by local name, so any namespace prefix
//! works; unknown elements and attributes are ignored.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use tempfile::TempDir;

use crate::master::{Connection, ParameterValue};
use crate::model_description::BaseType;

/// Namespace of `ssd:` elements.
pub const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
/// Namespace of `ssc:` elements.
pub const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
/// Namespace of `ssv:` elements.
pub const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

/// Why an SSP could not be read or written.
#[derive(Debug, thiserror::Error)]
pub enum SspError {
    /// File-system failure.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// Zip failure.
    #[error("{path}: {source}")]
    Zip {
        /// The archive.
        path: PathBuf,
        /// The cause.
        source: zip::result::ZipError,
    },
    /// Malformed XML.
    #[error("{path}: {source}")]
    Xml {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: quick_xml::DeError,
    },
    /// Well-formed but not usable.
    #[error("{0}")]
    Invalid(String),
}

/// `ssd:Connector` `kind`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConnectorKind {
    /// `input`.
    Input,
    /// `output`.
    Output,
    /// `parameter`.
    Parameter,
    /// `calculatedParameter`.
    CalculatedParameter,
    /// `inout` or anything else.
    Other,
}

impl ConnectorKind {
    fn parse(s: &str) -> Self {
        match s {
            "input" => Self::Input,
            "output" => Self::Output,
            "parameter" => Self::Parameter,
            "calculatedParameter" => Self::CalculatedParameter,
            _ => Self::Other,
        }
    }

    fn as_str(self) -> &'static str {
        match self {
            Self::Input => "input",
            Self::Output => "output",
            Self::Parameter => "parameter",
            Self::CalculatedParameter => "calculatedParameter",
            Self::Other => "inout",
        }
    }
}

/// One `ssd:Connector` of a component.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Connector {
    /// Variable name in the FMU.
    pub name: String,
    /// `kind`.
    pub kind: ConnectorKind,
    /// Type, if given.
    pub connector_type: Option<BaseType>,
}

/// One `ssd:Component`.
#[derive(Debug, Clone, PartialEq)]
pub struct SspComponent {
    /// Instance name.
    pub name: String,
    /// `source`, relative to the package root (e.g. `resources/Plant.fmu`).
    pub source: String,
    /// `type` (`application/x-fmu-sharedlibrary` when absent).
    pub component_type: Option<String>,
    /// Declared connectors.
    pub connectors: Vec<Connector>,
    /// Parameter values, in binding order.
    pub parameters: Vec<(String, ParameterValue)>,
}

/// A parsed `SystemStructure.ssd`.
#[derive(Debug, Clone, PartialEq)]
pub struct Ssd {
    /// `name` of the description.
    pub name: String,
    /// `name` of the `ssd:System`.
    pub system_name: String,
    /// Components in declaration order.
    pub components: Vec<SspComponent>,
    /// Connections between components.
    pub connections: Vec<Connection>,
    /// `ssd:DefaultExperiment startTime`.
    pub start_time: Option<f64>,
    /// `ssd:DefaultExperiment stopTime`.
    pub stop_time: Option<f64>,
    /// The communication step the system is meant for. When set, the writer also gives the
    /// `ssd:System` OMSimulator's vendor annotation (`org.openmodelica`:
    /// `oms:FixedStepMaster stepSize`), without which OMSimulator 3.0 cannot tell the system's
    /// kind and refuses it; every other master ignores the annotation, as SSP 1.0 lets it.
    pub step_size: Option<f64>,
}

/// The namespace of OMSimulator's annotations.
pub const NS_OMS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// Whether `name` is an identifier (`[A-Za-z_][A-Za-z0-9_]*`), as OMSimulator requires of the
/// names of the SSD, its systems and elements.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

// ---- raw serde shapes (matched by local name) ------------------------------------------------

#[derive(Deserialize)]
struct RawSsd {
    #[serde(rename = "@name", default)]
    name: String,
    #[serde(rename = "System")]
    system: RawSystem,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<f64>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<f64>,
}

#[derive(Deserialize)]
struct RawSystem {
    #[serde(rename = "@name", default)]
    name: String,
    #[serde(rename = "ParameterBindings")]
    parameter_bindings: Option<RawBindings>,
    #[serde(rename = "Elements", default)]
    elements: RawElements,
    #[serde(rename = "Connections", default)]
    connections: RawConnections,
    #[serde(rename = "Annotations")]
    annotations: Option<RawAnnotations>,
}

/// `ssd:Annotations`: only OMSimulator's `oms:FixedStepMaster stepSize` is read.
#[derive(Deserialize)]
struct RawAnnotations {
    #[serde(rename = "Annotation", default)]
    annotations: Vec<RawAnnotation>,
}

#[derive(Deserialize)]
struct RawAnnotation {
    #[serde(rename = "@type", default)]
    annotation_type: String,
    #[serde(rename = "Annotations")]
    oms: Option<RawOmsAnnotations>,
}

#[derive(Deserialize)]
struct RawOmsAnnotations {
    #[serde(rename = "SimulationInformation")]
    simulation_information: Option<RawSimulationInformation>,
}

#[derive(Deserialize)]
struct RawSimulationInformation {
    #[serde(rename = "FixedStepMaster")]
    fixed_step_master: Option<RawFixedStepMaster>,
}

#[derive(Deserialize)]
struct RawFixedStepMaster {
    #[serde(rename = "@stepSize")]
    step_size: Option<f64>,
}

#[derive(Deserialize, Default)]
struct RawElements {
    #[serde(rename = "Component", default)]
    components: Vec<RawComponent>,
    #[serde(rename = "System", default)]
    subsystems: Vec<serde::de::IgnoredAny>,
}

#[derive(Deserialize)]
struct RawComponent {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@source")]
    source: String,
    #[serde(rename = "@type")]
    component_type: Option<String>,
    #[serde(rename = "Connectors", default)]
    connectors: RawConnectors,
    #[serde(rename = "ParameterBindings")]
    parameter_bindings: Option<RawBindings>,
}

#[derive(Deserialize, Default)]
struct RawConnectors {
    #[serde(rename = "Connector", default)]
    connectors: Vec<RawConnector>,
}

#[derive(Deserialize)]
struct RawConnector {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@kind", default)]
    kind: String,
    #[serde(rename = "Real")]
    real: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Integer")]
    integer: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Boolean")]
    boolean: Option<serde::de::IgnoredAny>,
    #[serde(rename = "String")]
    string: Option<serde::de::IgnoredAny>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<serde::de::IgnoredAny>,
}

#[derive(Deserialize, Default)]
struct RawConnections {
    #[serde(rename = "Connection", default)]
    connections: Vec<RawConnection>,
}

#[derive(Deserialize)]
struct RawConnection {
    #[serde(rename = "@startElement")]
    start_element: Option<String>,
    #[serde(rename = "@startConnector")]
    start_connector: String,
    #[serde(rename = "@endElement")]
    end_element: Option<String>,
    #[serde(rename = "@endConnector")]
    end_connector: String,
}

#[derive(Deserialize, Default)]
struct RawBindings {
    #[serde(rename = "ParameterBinding", default)]
    bindings: Vec<RawBinding>,
}

#[derive(Deserialize)]
struct RawBinding {
    #[serde(rename = "@source")]
    source: Option<String>,
    #[serde(rename = "@prefix")]
    prefix: Option<String>,
    #[serde(rename = "ParameterValues")]
    values: Option<RawParameterValues>,
}

#[derive(Deserialize)]
struct RawParameterValues {
    #[serde(rename = "ParameterSet")]
    set: Option<RawParameterSet>,
}

#[derive(Deserialize, Default)]
struct RawParameterSet {
    #[serde(rename = "Parameters", default)]
    parameters: RawParameters,
}

#[derive(Deserialize, Default)]
struct RawParameters {
    #[serde(rename = "Parameter", default)]
    parameters: Vec<RawParameter>,
}

#[derive(Deserialize)]
struct RawParameter {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Real")]
    real: Option<RawValue>,
    #[serde(rename = "Integer")]
    integer: Option<RawValue>,
    #[serde(rename = "Boolean")]
    boolean: Option<RawValue>,
    #[serde(rename = "String")]
    string: Option<RawValue>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawValue>,
}

#[derive(Deserialize)]
struct RawValue {
    #[serde(rename = "@value")]
    value: String,
}

fn convert_parameter(p: RawParameter) -> Result<(String, ParameterValue), SspError> {
    let bad = |what: &str, v: &str| {
        SspError::Invalid(format!(
            "parameter {:?}: {v:?} is not a valid {what}",
            p.name
        ))
    };
    let value = if let Some(v) = &p.real {
        ParameterValue::Real(v.value.trim().parse().map_err(|_| bad("Real", &v.value))?)
    } else if let Some(v) = &p.integer {
        ParameterValue::Integer(
            v.value
                .trim()
                .parse()
                .map_err(|_| bad("Integer", &v.value))?,
        )
    } else if let Some(v) = &p.boolean {
        ParameterValue::Boolean(match v.value.trim() {
            "true" | "1" => true,
            "false" | "0" => false,
            other => return Err(bad("Boolean", other)),
        })
    } else if let Some(v) = &p.string {
        ParameterValue::String(v.value.clone())
    } else if let Some(v) = &p.enumeration {
        // The item's name; the variable's type maps it to its value when it is set.
        ParameterValue::String(v.value.trim().to_owned())
    } else {
        return Err(SspError::Invalid(format!(
            "parameter {:?}: no Real/Integer/Boolean/String/Enumeration value",
            p.name
        )));
    };
    Ok((p.name, value))
}

/// Reads the parameters of one set of bindings. `root` resolves `source` attributes.
fn read_bindings(
    bindings: Option<RawBindings>,
    root: Option<&Path>,
) -> Result<Vec<(String, ParameterValue)>, SspError> {
    let mut out = Vec::new();
    for b in bindings.unwrap_or_default().bindings {
        let set = match (b.values.and_then(|v| v.set), &b.source) {
            (Some(set), _) => set,
            (None, Some(src)) => {
                let root = root.ok_or_else(|| {
                    SspError::Invalid(format!(
                        "parameter binding source {src:?} needs a package root"
                    ))
                })?;
                let path = root.join(src);
                let xml = std::fs::read_to_string(&path).map_err(|source| SspError::Io {
                    path: path.clone(),
                    source,
                })?;
                quick_xml::de::from_str::<RawParameterSet>(&xml)
                    .map_err(|source| SspError::Xml { path, source })?
            }
            (None, None) => continue,
        };
        for p in set.parameters.parameters {
            let (name, value) = convert_parameter(p)?;
            let name = match &b.prefix {
                Some(prefix) => name
                    .strip_prefix(prefix.as_str())
                    .map(str::to_owned)
                    .unwrap_or(name),
                None => name,
            };
            out.push((name, value));
        }
    }
    Ok(out)
}

impl Ssd {
    /// Parses SSD text. `root` (the package folder) resolves external `.ssv` bindings.
    pub fn parse(xml: &str, root: Option<&Path>) -> Result<Self, SspError> {
        let raw: RawSsd = quick_xml::de::from_str(xml).map_err(|source| SspError::Xml {
            path: root
                .map(|r| r.join("SystemStructure.ssd"))
                .unwrap_or_default(),
            source,
        })?;
        if !raw.system.elements.subsystems.is_empty() {
            return Err(SspError::Invalid(
                "nested ssd:System elements are not supported".into(),
            ));
        }
        let mut components = Vec::new();
        for c in raw.system.elements.components {
            let connectors = c
                .connectors
                .connectors
                .into_iter()
                .map(|k| Connector {
                    connector_type: if k.real.is_some() {
                        Some(BaseType::Real)
                    } else if k.integer.is_some() {
                        Some(BaseType::Integer)
                    } else if k.boolean.is_some() {
                        Some(BaseType::Boolean)
                    } else if k.string.is_some() {
                        Some(BaseType::String)
                    } else if k.enumeration.is_some() {
                        Some(BaseType::Enumeration)
                    } else {
                        None
                    },
                    kind: ConnectorKind::parse(&k.kind),
                    name: k.name,
                })
                .collect();
            components.push(SspComponent {
                parameters: read_bindings(c.parameter_bindings, root)?,
                name: c.name,
                source: c.source,
                component_type: c.component_type,
                connectors,
            });
        }
        // System-level bindings name `component.variable`.
        for (name, value) in read_bindings(raw.system.parameter_bindings, root)? {
            let target = components.iter_mut().find(|c| {
                name.len() > c.name.len()
                    && name.starts_with(c.name.as_str())
                    && name.as_bytes()[c.name.len()] == b'.'
            });
            match target {
                Some(c) => {
                    let var = name[c.name.len() + 1..].to_owned();
                    c.parameters.push((var, value));
                }
                None => {
                    return Err(SspError::Invalid(format!(
                        "system parameter {name:?} does not start with a component name"
                    )));
                }
            }
        }
        let mut connections = Vec::new();
        for c in raw.system.connections.connections {
            let (Some(from), Some(to)) = (c.start_element, c.end_element) else {
                return Err(SspError::Invalid(format!(
                    "connection {} -> {}: connections to system connectors are not supported",
                    c.start_connector, c.end_connector
                )));
            };
            connections.push(Connection {
                from_instance: from,
                from_variable: c.start_connector,
                to_instance: to,
                to_variable: c.end_connector,
            });
        }
        let (start_time, stop_time) = raw
            .default_experiment
            .map_or((None, None), |d| (d.start_time, d.stop_time));
        let step_size = raw.system.annotations.and_then(|a| {
            a.annotations
                .into_iter()
                .filter(|a| a.annotation_type == "org.openmodelica")
                .find_map(|a| a.oms?.simulation_information?.fixed_step_master?.step_size)
        });
        Ok(Self {
            name: raw.name,
            system_name: raw.system.name,
            components,
            connections,
            start_time,
            stop_time,
            step_size,
        })
    }

    /// Renders the SSD as XML (SSP 1.0 element order: Connectors, ParameterBindings per
    /// component; Elements, Connections per system; DefaultExperiment last).
    pub fn to_xml(&self) -> String {
        let mut s = String::new();
        s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let oms = if self.step_size.is_some() {
            format!(" xmlns:oms=\"{NS_OMS}\"")
        } else {
            String::new()
        };
        s.push_str(&format!(
            "<ssd:SystemStructureDescription xmlns:ssc=\"{NS_SSC}\" xmlns:ssd=\"{NS_SSD}\" \
             xmlns:ssv=\"{NS_SSV}\"{oms} version=\"1.0\" name=\"{}\">\n",
            esc(&self.name)
        ));
        s.push_str(&format!(
            "  <ssd:System name=\"{}\">\n",
            esc(&self.system_name)
        ));
        s.push_str("    <ssd:Elements>\n");
        for c in &self.components {
            s.push_str(&format!(
                "      <ssd:Component name=\"{}\" type=\"{}\" source=\"{}\">\n",
                esc(&c.name),
                esc(c
                    .component_type
                    .as_deref()
                    .unwrap_or("application/x-fmu-sharedlibrary")),
                esc(&c.source)
            ));
            if !c.connectors.is_empty() {
                s.push_str("        <ssd:Connectors>\n");
                for k in &c.connectors {
                    // An Enumeration connector is written as an Integer one: `ssc:Enumeration`
                    // needs an `ssd:Enumerations` definition, and libcosim refuses it.
                    let ty = k
                        .connector_type
                        .map(|t| match t {
                            BaseType::Enumeration => "<ssc:Integer/>".to_owned(),
                            t => format!("<ssc:{}/>", t.as_str()),
                        })
                        .unwrap_or_default();
                    s.push_str(&format!(
                        "          <ssd:Connector name=\"{}\" kind=\"{}\">{ty}</ssd:Connector>\n",
                        esc(&k.name),
                        k.kind.as_str()
                    ));
                }
                s.push_str("        </ssd:Connectors>\n");
            }
            if !c.parameters.is_empty() {
                s.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n");
                s.push_str("            <ssd:ParameterValues>\n");
                s.push_str(&format!(
                    "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n",
                    esc(&c.name)
                ));
                s.push_str("                <ssv:Parameters>\n");
                for (name, value) in &c.parameters {
                    let (ty, v) = match value {
                        ParameterValue::Real(x) => ("Real", format!("{x:?}")),
                        ParameterValue::Integer(x) => ("Integer", x.to_string()),
                        ParameterValue::Boolean(x) => ("Boolean", x.to_string()),
                        ParameterValue::String(x) => ("String", x.clone()),
                    };
                    s.push_str(&format!(
                        "                  <ssv:Parameter name=\"{}\"><ssv:{ty} value=\"{}\"/></ssv:Parameter>\n",
                        esc(name),
                        esc(&v)
                    ));
                }
                s.push_str(
                    "                </ssv:Parameters>\n              </ssv:ParameterSet>\n",
                );
                s.push_str("            </ssd:ParameterValues>\n");
                s.push_str("          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
            }
            s.push_str("      </ssd:Component>\n");
        }
        s.push_str("    </ssd:Elements>\n");
        if !self.connections.is_empty() {
            s.push_str("    <ssd:Connections>\n");
            for c in &self.connections {
                s.push_str(&format!(
                    "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                    esc(&c.from_instance),
                    esc(&c.from_variable),
                    esc(&c.to_instance),
                    esc(&c.to_variable)
                ));
            }
            s.push_str("    </ssd:Connections>\n");
        }
        if let Some(h) = self.step_size {
            s.push_str(&format!(
                "    <ssd:Annotations>\n      <ssc:Annotation type=\"org.openmodelica\">\n        \
                 <oms:Annotations>\n          <oms:SimulationInformation>\n            \
                 <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"{h:?}\" \
                 absoluteTolerance=\"0.0001\" relativeTolerance=\"0.0001\"/>\n          \
                 </oms:SimulationInformation>\n        </oms:Annotations>\n      \
                 </ssc:Annotation>\n    </ssd:Annotations>\n"
            ));
        }
        s.push_str("  </ssd:System>\n");
        if self.start_time.is_some() || self.stop_time.is_some() {
            s.push_str("  <ssd:DefaultExperiment");
            if let Some(t) = self.start_time {
                s.push_str(&format!(" startTime=\"{t:?}\""));
            }
            if let Some(t) = self.stop_time {
                s.push_str(&format!(" stopTime=\"{t:?}\""));
            }
            s.push_str("/>\n");
        }
        s.push_str("</ssd:SystemStructureDescription>\n");
        s
    }
}

/// XML attribute escaping.
pub fn esc(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            '\n' => o.push_str("&#10;"),
            c => o.push(c),
        }
    }
    o
}

/// An opened SSP: its parsed SSD and the folder holding its files (a temporary directory
/// for a zip, kept alive as long as this value).
#[derive(Debug)]
pub struct SspPackage {
    /// The system structure.
    pub ssd: Ssd,
    root: PathBuf,
    _tempdir: Option<TempDir>,
}

impl SspPackage {
    /// Opens an `.ssp` zip or a folder containing `SystemStructure.ssd`.
    pub fn open(path: &Path) -> Result<Self, SspError> {
        let io = |source| SspError::Io {
            path: path.to_owned(),
            source,
        };
        let (root, tempdir) = if path.is_dir() {
            (path.to_owned(), None)
        } else {
            let file = std::fs::File::open(path).map_err(io)?;
            let mut zip = zip::ZipArchive::new(file).map_err(|source| SspError::Zip {
                path: path.to_owned(),
                source,
            })?;
            let dir = tempfile::Builder::new()
                .prefix("cosim-ssp-")
                .tempdir()
                .map_err(io)?;
            zip.extract(dir.path()).map_err(|source| SspError::Zip {
                path: path.to_owned(),
                source,
            })?;
            (dir.path().to_owned(), Some(dir))
        };
        // Errors inside an unpacked archive name the file as `<archive>/<entry>`, not the
        // temporary folder it was unpacked to.
        let relocate = |e: SspError| match e {
            SspError::Io { path: p, source } => SspError::Io {
                path: path.join(p.strip_prefix(&root).unwrap_or(&p)),
                source,
            },
            SspError::Xml { path: p, source } => SspError::Xml {
                path: path.join(p.strip_prefix(&root).unwrap_or(&p)),
                source,
            },
            other => other,
        };
        let ssd_path = root.join("SystemStructure.ssd");
        let xml = std::fs::read_to_string(&ssd_path)
            .map_err(|source| SspError::Io {
                path: ssd_path.clone(),
                source,
            })
            .map_err(relocate)?;
        let ssd = Ssd::parse(&xml, Some(&root)).map_err(relocate)?;
        Ok(Self {
            ssd,
            root,
            _tempdir: tempdir,
        })
    }

    /// The package folder (component `source`s are relative to it).
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// Absolute path of a component's source FMU.
    pub fn component_source(&self, c: &SspComponent) -> PathBuf {
        self.root.join(c.source.trim_start_matches("./"))
    }
}

/// Writes an `.ssp` zip: `SystemStructure.ssd` at the root plus each `(name, file)` of
/// `resources` as `resources/<name>` (forward slashes). The SSD is deflated; `.fmu` resources
/// are stored as they are (they are zips already: deflating them again gains nothing and
/// costs a second inflate at every load).
pub fn write_ssp_zip(
    ssd: &Ssd,
    resources: &[(String, PathBuf)],
    out: &Path,
) -> Result<(), SspError> {
    let io = |p: &Path| {
        let p = p.to_owned();
        move |source| SspError::Io { path: p, source }
    };
    if let Some(parent) = out.parent() {
        std::fs::create_dir_all(parent).map_err(io(parent))?;
    }
    let file = std::fs::File::create(out).map_err(io(out))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let zerr = |source| SspError::Zip {
        path: out.to_owned(),
        source,
    };
    zip.start_file("SystemStructure.ssd", opts).map_err(zerr)?;
    zip.write_all(ssd.to_xml().as_bytes()).map_err(io(out))?;
    for (name, path) in resources {
        let bytes = std::fs::read(path).map_err(io(path))?;
        let method = if name.to_ascii_lowercase().ends_with(".fmu") {
            zip::CompressionMethod::Stored
        } else {
            zip::CompressionMethod::Deflated
        };
        zip.start_file(format!("resources/{name}"), opts.compression_method(method))
            .map_err(zerr)?;
        zip.write_all(&bytes).map_err(io(out))?;
    }
    zip.finish().map_err(zerr)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_omsimulator_annotation_is_written_and_read_back() {
        let mut ssd = Ssd {
            name: "my_system".into(),
            system_name: "root".into(),
            components: Vec::new(),
            connections: Vec::new(),
            start_time: Some(0.0),
            stop_time: Some(2.0),
            step_size: Some(2.5e-4),
        };
        let xml = ssd.to_xml();
        assert!(xml.contains(&format!("xmlns:oms=\"{NS_OMS}\"")), "{xml}");
        assert!(xml.contains("<oms:FixedStepMaster description=\"oms-ma\" stepSize=\"0.00025\""));
        // The annotation is the System's last child, after its connections.
        let at = xml.find("<ssd:Annotations>").unwrap();
        assert!(
            at > xml.find("</ssd:Elements>").unwrap() && at < xml.find("</ssd:System>").unwrap()
        );
        let back = Ssd::parse(&xml, None).unwrap();
        assert_eq!(back, ssd);
        ssd.step_size = None;
        let plain = ssd.to_xml();
        assert!(
            !plain.contains("oms") && !plain.contains("Annotations"),
            "{plain}"
        );
        assert_eq!(Ssd::parse(&plain, None).unwrap(), ssd);
    }

    #[test]
    fn identifiers() {
        for ok in ["a", "_x", "qddot_default", "ekf2"] {
            assert!(is_identifier(ok), "{ok}");
        }
        for bad in ["", "2a", "qddot-default", "a b", "é"] {
            assert!(!is_identifier(bad), "{bad}");
        }
    }

    #[test]
    fn reads_a_minimal_ssd_with_any_namespace_prefix() {
        // A minimal SSP 1.0 SystemStructure.ssd (two components, one connection, a
        // DefaultExperiment), with the ssd prefix renamed.
        let xml = r#"<x:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
            xmlns:x="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" name="system">
          <x:System name="root">
            <x:Elements>
              <x:Component name="src" type="application/x-fmu-sharedlibrary" source="resources/A.fmu">
                <x:Connectors><x:Connector name="y" kind="output"><ssc:Real/></x:Connector></x:Connectors>
              </x:Component>
              <x:Component name="dst" source="resources/B.fmu">
                <x:Connectors><x:Connector name="u" kind="input"><ssc:Real/></x:Connector></x:Connectors>
              </x:Component>
            </x:Elements>
            <x:Connections>
              <x:Connection startElement="src" startConnector="y" endElement="dst" endConnector="u"/>
            </x:Connections>
          </x:System>
          <x:DefaultExperiment startTime="0" stopTime="1"/>
        </x:SystemStructureDescription>"#;
        let ssd = Ssd::parse(xml, None).unwrap();
        assert_eq!(ssd.components.len(), 2);
        assert_eq!(ssd.components[0].connectors[0].kind, ConnectorKind::Output);
        assert_eq!(
            ssd.components[1].connectors[0].connector_type,
            Some(BaseType::Real)
        );
        assert_eq!(ssd.connections[0].to_variable, "u");
        assert_eq!(ssd.stop_time, Some(1.0));
    }

    #[test]
    fn system_level_bindings_go_to_components() {
        let xml = r#"<ssd:SystemStructureDescription xmlns:ssd="a" xmlns:ssv="b" version="1.0" name="s">
          <ssd:System name="root">
            <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
                <ssv:Parameter name="c.k"><ssv:Real value="2.5"/></ssv:Parameter>
              </ssv:Parameters></ssv:ParameterSet>
            </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
            <ssd:Elements><ssd:Component name="c" source="resources/C.fmu"/></ssd:Elements>
          </ssd:System>
        </ssd:SystemStructureDescription>"#;
        let ssd = Ssd::parse(xml, None).unwrap();
        assert_eq!(
            ssd.components[0].parameters,
            vec![("k".into(), ParameterValue::Real(2.5))]
        );
    }

    /// `ssv:Enumeration` gives an item's name (resolved by the variable when it is set);
    /// an Enumeration connector is written as `ssc:Integer` and read back as one.
    #[test]
    fn enumeration_bindings_and_connectors() {
        let xml = r#"<ssd:SystemStructureDescription xmlns:ssd="a" xmlns:ssc="c" xmlns:ssv="b" version="1.0" name="s">
          <ssd:System name="root"><ssd:Elements>
            <ssd:Component name="c" source="resources/C.fmu">
              <ssd:Connectors><ssd:Connector name="kind" kind="parameter"><ssc:Enumeration name="Kind"/></ssd:Connector></ssd:Connectors>
              <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
                <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
                  <ssv:Parameter name="kind"><ssv:Enumeration value=" kf "/></ssv:Parameter>
                </ssv:Parameters></ssv:ParameterSet>
              </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
            </ssd:Component>
          </ssd:Elements></ssd:System>
        </ssd:SystemStructureDescription>"#;
        let ssd = Ssd::parse(xml, None).unwrap();
        let c = &ssd.components[0];
        assert_eq!(
            c.parameters,
            vec![("kind".into(), ParameterValue::String("kf".into()))]
        );
        assert_eq!(c.connectors[0].connector_type, Some(BaseType::Enumeration));
        let text = ssd.to_xml();
        assert!(text.contains("<ssc:Integer/>"), "{text}");
        assert!(!text.contains("ssc:Enumeration"), "{text}");
    }
}
