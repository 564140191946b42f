//! A lenient reader for FMI 2.0 `modelDescription.xml`.
//!
//! Built on serde + quick-xml with our own structs rather than a schema crate: unknown
//! attributes and elements are ignored (real FMUs carry vendor attributes, `xmlns:xsi`,
//! `<Annotations>` ...), and what we keep is kept faithfully: an absent `dependencies`
//! attribute ("depends on all knowns") stays distinct from `dependencies=""` ("depends on
//! nothing"), String start values are kept, defaults follow the FMI 2.0 standard
//! (`causality="local"`, `variability="continuous"`). Enumeration variables carry the items of
//! their `<TypeDefinitions><SimpleType><Enumeration>` (name ↔ value).

use std::collections::HashMap;

use serde::Deserialize;

/// Why a modelDescription could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ModelDescriptionError {
    /// The XML is malformed or does not have the FMI 2.0 shape.
    #[error("modelDescription.xml: {0}")]
    Xml(#[from] quick_xml::DeError),
    /// An attribute has a value the standard does not allow.
    #[error("modelDescription.xml: variable {variable:?}: {message}")]
    Invalid {
        /// The variable concerned (empty for the root element).
        variable: String,
        /// What is wrong.
        message: String,
    },
}

pub use fmi2_api::{BaseType, Causality, Initial, Variability};

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ScalarVariable {
    /// Its (possibly structured) name, e.g. `acc[3].x`.
    pub name: String,
    /// Its value reference, unique per base type.
    pub value_reference: u32,
    /// Its description, if any.
    pub description: Option<String>,
    /// Causality (default `local`).
    pub causality: Causality,
    /// Variability (default `continuous`).
    pub variability: Variability,
    /// `initial`, if given.
    pub initial: Option<Initial>,
    /// Base type (its type element).
    pub base_type: BaseType,
    /// `start` attribute of the type element, verbatim.
    pub start: Option<String>,
    /// `unit` attribute of a Real, if given.
    pub unit: Option<String>,
    /// `declaredType`, if given.
    pub declared_type: Option<String>,
    /// For an Enumeration: the items of its declared type, `(name, value)` in file order
    /// (empty for other types, or when the type is not declared).
    pub items: Vec<(String, i32)>,
}

impl ScalarVariable {
    /// The value of the Enumeration item `name`.
    pub fn item_value(&self, name: &str) -> Option<i32> {
        self.items.iter().find(|(n, _)| n == name).map(|&(_, v)| v)
    }

    /// The name of the Enumeration item valued `value`.
    pub fn item_name(&self, value: i32) -> Option<&str> {
        self.items
            .iter()
            .find(|&&(_, v)| v == value)
            .map(|(n, _)| n.as_str())
    }

    /// `1 ekf, 2 kf, …`: the items, for messages.
    pub fn item_listing(&self) -> String {
        self.items
            .iter()
            .map(|(n, v)| format!("{v} {n}"))
            .collect::<Vec<_>>()
            .join(", ")
    }

    /// The Integer an Enumeration parameter takes for `text`: an item's name, or its value as
    /// a number. An error listing the items otherwise.
    pub fn enumeration_value(&self, text: &str) -> Result<i32, String> {
        let text = text.trim();
        if let Some(v) = self.item_value(text) {
            return Ok(v);
        }
        match text.parse::<i32>() {
            Ok(v) if self.items.is_empty() || self.item_name(v).is_some() => Ok(v),
            _ => Err(format!(
                "{text:?} is not an item of {} ({})",
                self.declared_type.as_deref().unwrap_or("the enumeration"),
                self.item_listing()
            )),
        }
    }
}

/// One `<TypeDefinitions><SimpleType>` with an `<Enumeration>`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EnumerationType {
    /// The type's name (the `declaredType` of its variables).
    pub name: String,
    /// `(item name, value)`, in file order.
    pub items: Vec<(String, i32)>,
}

/// `<CoSimulation>` capabilities we care about.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct CoSimulation {
    /// Names the shared library `binaries/<platform>/<modelIdentifier>.so`.
    pub model_identifier: String,
    /// `canHandleVariableCommunicationStepSize`.
    pub can_handle_variable_communication_step_size: bool,
    /// `canBeInstantiatedOnlyOncePerProcess`.
    pub can_be_instantiated_only_once_per_process: bool,
    /// `canGetAndSetFMUstate`.
    pub can_get_and_set_fmu_state: bool,
    /// `needsExecutionTool`.
    pub needs_execution_tool: bool,
}

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct DefaultExperiment {
    /// `startTime`.
    pub start_time: Option<f64>,
    /// `stopTime`.
    pub stop_time: Option<f64>,
    /// `tolerance`.
    pub tolerance: Option<f64>,
    /// `stepSize`.
    pub step_size: Option<f64>,
}

/// One `<Unknown>` of `<ModelStructure>`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Unknown {
    /// 1-based index into the variable list.
    pub index: usize,
    /// `None` when the attribute is absent (depends on all knowns); `Some(vec![])` for
    /// `dependencies=""` (depends on nothing).
    pub dependencies: Option<Vec<usize>>,
    /// `dependenciesKind`, verbatim, split at whitespace.
    pub dependencies_kind: Option<Vec<String>>,
}

/// A parsed FMI 2.0 model description.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ModelDescription {
    /// `fmiVersion` (should be `2.0`).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed back to `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `variableNamingConvention` (`flat` when absent).
    pub variable_naming_convention: Option<String>,
    /// `<CoSimulation>`, if the FMU supports CS.
    pub co_simulation: Option<CoSimulation>,
    /// `<DefaultExperiment>`.
    pub default_experiment: Option<DefaultExperiment>,
    /// The names of `<LogCategories><Category>`, in file order.
    pub log_categories: Vec<String>,
    /// The Enumeration types of `<TypeDefinitions>`, in file order.
    pub enumeration_types: Vec<EnumerationType>,
    /// Every `<ScalarVariable>`, in file order (index = position + 1).
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure><Outputs>`.
    pub outputs: Vec<Unknown>,
    /// `<ModelStructure><InitialUnknowns>`.
    pub initial_unknowns: Vec<Unknown>,
    #[serde(skip)]
    by_name: HashMap<String, usize>,
}

impl ModelDescription {
    /// Parses modelDescription.xml text.
    pub fn parse(xml: &str) -> Result<Self, ModelDescriptionError> {
        let raw: RawModelDescription = quick_xml::de::from_str(xml)?;
        raw.into_clean()
    }

    /// The variable called `name`, if any.
    pub fn variable(&self, name: &str) -> Option<&ScalarVariable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// The `modelIdentifier` of the Co-Simulation interface, if declared.
    pub fn cs_model_identifier(&self) -> Option<&str> {
        self.co_simulation
            .as_ref()
            .map(|cs| cs.model_identifier.as_str())
    }
}

// ---- raw serde shapes (private) ------------------------------------------------------------

#[derive(Deserialize)]
struct RawModelDescription {
    #[serde(rename = "@fmiVersion", default)]
    fmi_version: String,
    #[serde(rename = "@modelName", default)]
    model_name: String,
    #[serde(rename = "@guid", default)]
    guid: String,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@generationTool")]
    generation_tool: Option<String>,
    #[serde(rename = "@variableNamingConvention")]
    variable_naming_convention: Option<String>,
    #[serde(rename = "CoSimulation")]
    co_simulation: Option<RawCoSimulation>,
    #[serde(rename = "DefaultExperiment")]
    default_experiment: Option<RawDefaultExperiment>,
    #[serde(rename = "LogCategories")]
    log_categories: Option<RawLogCategories>,
    #[serde(rename = "TypeDefinitions")]
    type_definitions: Option<RawTypeDefinitions>,
    #[serde(rename = "ModelVariables", default)]
    model_variables: RawModelVariables,
    #[serde(rename = "ModelStructure", default)]
    model_structure: RawModelStructure,
}

#[derive(Deserialize)]
struct RawCoSimulation {
    #[serde(rename = "@modelIdentifier", default)]
    model_identifier: String,
    #[serde(rename = "@canHandleVariableCommunicationStepSize")]
    can_handle_variable_communication_step_size: Option<String>,
    #[serde(rename = "@canBeInstantiatedOnlyOncePerProcess")]
    can_be_instantiated_only_once_per_process: Option<String>,
    #[serde(rename = "@canGetAndSetFMUstate")]
    can_get_and_set_fmu_state: Option<String>,
    #[serde(rename = "@needsExecutionTool")]
    needs_execution_tool: Option<String>,
}

#[derive(Deserialize)]
struct RawLogCategories {
    #[serde(rename = "Category", default)]
    categories: Vec<RawCategory>,
}

#[derive(Deserialize)]
struct RawCategory {
    #[serde(rename = "@name")]
    name: String,
}

#[derive(Deserialize)]
struct RawTypeDefinitions {
    #[serde(rename = "SimpleType", default)]
    types: Vec<RawSimpleType>,
}

#[derive(Deserialize)]
struct RawSimpleType {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawEnumeration>,
}

#[derive(Deserialize)]
struct RawEnumeration {
    #[serde(rename = "Item", default)]
    items: Vec<RawItem>,
}

#[derive(Deserialize)]
struct RawItem {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@value")]
    value: String,
}

#[derive(Deserialize)]
struct RawDefaultExperiment {
    #[serde(rename = "@startTime")]
    start_time: Option<String>,
    #[serde(rename = "@stopTime")]
    stop_time: Option<String>,
    #[serde(rename = "@tolerance")]
    tolerance: Option<String>,
    #[serde(rename = "@stepSize")]
    step_size: Option<String>,
}

#[derive(Deserialize, Default)]
struct RawModelVariables {
    #[serde(rename = "ScalarVariable", default)]
    variables: Vec<RawScalarVariable>,
}

#[derive(Deserialize)]
struct RawScalarVariable {
    #[serde(rename = "@name")]
    name: String,
    #[serde(rename = "@valueReference")]
    value_reference: Option<String>,
    #[serde(rename = "@description")]
    description: Option<String>,
    #[serde(rename = "@causality")]
    causality: Option<String>,
    #[serde(rename = "@variability")]
    variability: Option<String>,
    #[serde(rename = "@initial")]
    initial: Option<String>,
    #[serde(rename = "Real")]
    real: Option<RawTypeAttrs>,
    #[serde(rename = "Integer")]
    integer: Option<RawTypeAttrs>,
    #[serde(rename = "Boolean")]
    boolean: Option<RawTypeAttrs>,
    #[serde(rename = "String")]
    string: Option<RawTypeAttrs>,
    #[serde(rename = "Enumeration")]
    enumeration: Option<RawTypeAttrs>,
}

#[derive(Deserialize)]
struct RawTypeAttrs {
    #[serde(rename = "@start")]
    start: Option<String>,
    #[serde(rename = "@unit")]
    unit: Option<String>,
    #[serde(rename = "@declaredType")]
    declared_type: Option<String>,
}

#[derive(Deserialize, Default)]
struct RawModelStructure {
    #[serde(rename = "Outputs")]
    outputs: Option<RawUnknownList>,
    #[serde(rename = "InitialUnknowns")]
    initial_unknowns: Option<RawUnknownList>,
}

#[derive(Deserialize, Default)]
struct RawUnknownList {
    #[serde(rename = "Unknown", default)]
    unknowns: Vec<RawUnknown>,
}

#[derive(Deserialize)]
struct RawUnknown {
    #[serde(rename = "@index")]
    index: String,
    #[serde(rename = "@dependencies")]
    dependencies: Option<String>,
    #[serde(rename = "@dependenciesKind")]
    dependencies_kind: Option<String>,
}

fn invalid(variable: &str, message: impl Into<String>) -> ModelDescriptionError {
    ModelDescriptionError::Invalid {
        variable: variable.to_owned(),
        message: message.into(),
    }
}

fn parse_bool(var: &str, attr: &str, v: Option<&str>) -> Result<bool, ModelDescriptionError> {
    match v.map(str::trim) {
        None | Some("false") | Some("0") => Ok(false),
        Some("true") | Some("1") => Ok(true),
        Some(other) => Err(invalid(
            var,
            format!("{attr}={other:?} is not an xs:boolean"),
        )),
    }
}

fn parse_f64(var: &str, attr: &str, v: Option<&str>) -> Result<Option<f64>, ModelDescriptionError> {
    v.map(|s| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| invalid(var, format!("{attr}={s:?} is not a number")))
    })
    .transpose()
}

fn parse_unknowns(list: Option<RawUnknownList>) -> Result<Vec<Unknown>, ModelDescriptionError> {
    let Some(list) = list else {
        return Ok(Vec::new());
    };
    list.unknowns
        .into_iter()
        .map(|u| {
            let index = u
                .index
                .trim()
                .parse()
                .map_err(|_| invalid("", format!("Unknown index={:?}", u.index)))?;
            let dependencies = u
                .dependencies
                .map(|d| {
                    d.split_whitespace()
                        .map(|x| {
                            x.parse::<usize>()
                                .map_err(|_| invalid("", format!("dependencies={d:?}")))
                        })
                        .collect::<Result<Vec<_>, _>>()
                })
                .transpose()?;
            let dependencies_kind = u
                .dependencies_kind
                .map(|d| d.split_whitespace().map(str::to_owned).collect::<Vec<_>>());
            Ok(Unknown {
                index,
                dependencies,
                dependencies_kind,
            })
        })
        .collect()
}

impl RawModelDescription {
    fn into_clean(self) -> Result<ModelDescription, ModelDescriptionError> {
        let co_simulation = self
            .co_simulation
            .map(|cs| -> Result<CoSimulation, ModelDescriptionError> {
                Ok(CoSimulation {
                    can_handle_variable_communication_step_size: parse_bool(
                        "",
                        "canHandleVariableCommunicationStepSize",
                        cs.can_handle_variable_communication_step_size.as_deref(),
                    )?,
                    can_be_instantiated_only_once_per_process: parse_bool(
                        "",
                        "canBeInstantiatedOnlyOncePerProcess",
                        cs.can_be_instantiated_only_once_per_process.as_deref(),
                    )?,
                    can_get_and_set_fmu_state: parse_bool(
                        "",
                        "canGetAndSetFMUstate",
                        cs.can_get_and_set_fmu_state.as_deref(),
                    )?,
                    needs_execution_tool: parse_bool(
                        "",
                        "needsExecutionTool",
                        cs.needs_execution_tool.as_deref(),
                    )?,
                    model_identifier: cs.model_identifier,
                })
            })
            .transpose()?;
        let default_experiment = self
            .default_experiment
            .map(|d| -> Result<DefaultExperiment, ModelDescriptionError> {
                Ok(DefaultExperiment {
                    start_time: parse_f64("", "startTime", d.start_time.as_deref())?,
                    stop_time: parse_f64("", "stopTime", d.stop_time.as_deref())?,
                    tolerance: parse_f64("", "tolerance", d.tolerance.as_deref())?,
                    step_size: parse_f64("", "stepSize", d.step_size.as_deref())?,
                })
            })
            .transpose()?;

        let mut enumeration_types = Vec::new();
        for t in self.type_definitions.map(|t| t.types).unwrap_or_default() {
            let Some(e) = t.enumeration else { continue };
            let items = e
                .items
                .into_iter()
                .map(|i| {
                    let value = i.value.trim().parse::<i32>().map_err(|_| {
                        invalid(
                            "",
                            format!("type {:?}: item {:?} value={:?}", t.name, i.name, i.value),
                        )
                    })?;
                    Ok((i.name, value))
                })
                .collect::<Result<Vec<_>, ModelDescriptionError>>()?;
            enumeration_types.push(EnumerationType {
                name: t.name,
                items,
            });
        }

        let mut variables = Vec::with_capacity(self.model_variables.variables.len());
        let mut by_name = HashMap::new();
        for raw in self.model_variables.variables {
            let name = raw.name;
            let value_reference = raw
                .value_reference
                .as_deref()
                .ok_or_else(|| invalid(&name, "missing valueReference"))?
                .trim()
                .parse::<u32>()
                .map_err(|_| invalid(&name, "valueReference is not an unsigned int"))?;
            let causality = match raw.causality.as_deref() {
                None => Causality::Local,
                Some(s) => s.parse().map_err(|e| invalid(&name, format!("{e}")))?,
            };
            let variability = match raw.variability.as_deref() {
                None => Variability::Continuous,
                Some(s) => s.parse().map_err(|e| invalid(&name, format!("{e}")))?,
            };
            let initial = raw
                .initial
                .as_deref()
                .map(|s| {
                    s.parse::<Initial>()
                        .map_err(|e| invalid(&name, format!("{e}")))
                })
                .transpose()?;
            let (base_type, attrs) = [
                (BaseType::Real, raw.real),
                (BaseType::Integer, raw.integer),
                (BaseType::Boolean, raw.boolean),
                (BaseType::String, raw.string),
                (BaseType::Enumeration, raw.enumeration),
            ]
            .into_iter()
            .find_map(|(t, a)| a.map(|a| (t, a)))
            .ok_or_else(|| invalid(&name, "no type element (Real/Integer/Boolean/String/...)"))?;
            if by_name.insert(name.clone(), variables.len()).is_some() {
                return Err(invalid(&name, "duplicate variable name"));
            }
            let items = match (base_type, attrs.declared_type.as_deref()) {
                (BaseType::Enumeration, Some(ty)) => enumeration_types
                    .iter()
                    .find(|e| e.name == ty)
                    .map(|e| e.items.clone())
                    .ok_or_else(|| {
                        invalid(&name, format!("declaredType {ty:?} is not a declared type"))
                    })?,
                _ => Vec::new(),
            };
            variables.push(ScalarVariable {
                name,
                value_reference,
                description: raw.description,
                causality,
                variability,
                initial,
                base_type,
                start: attrs.start,
                unit: attrs.unit,
                declared_type: attrs.declared_type,
                items,
            });
        }
        Ok(ModelDescription {
            fmi_version: self.fmi_version,
            model_name: self.model_name,
            guid: self.guid,
            description: self.description,
            generation_tool: self.generation_tool,
            variable_naming_convention: self.variable_naming_convention,
            co_simulation,
            default_experiment,
            log_categories: self
                .log_categories
                .map(|l| l.categories.into_iter().map(|c| c.name).collect())
                .unwrap_or_default(),
            enumeration_types,
            variables,
            outputs: parse_unknowns(self.model_structure.outputs)?,
            initial_unknowns: parse_unknowns(self.model_structure.initial_unknowns)?,
            by_name,
        })
    }
}

/// Turns an absolute path into a `file:` URI (`file:///tmp/x%20y/resources`), percent-encoding
/// every byte outside RFC 3986's unreserved set and `/`.
pub fn path_to_file_uri(path: &std::path::Path) -> String {
    use std::os::unix::ffi::OsStrExt;
    let bytes = path.as_os_str().as_bytes();
    let mut uri = String::with_capacity(bytes.len() + 8);
    uri.push_str("file://");
    if !bytes.starts_with(b"/") {
        uri.push('/');
    }
    for &b in bytes {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" fmiVersion="2.0"
  modelName="M" guid="{abc}" author="me" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="M" canHandleVariableCommunicationStepSize="true" vendorThing="x"/>
  <LogCategories><Category name="logAll"/></LogCategories>
  <TypeDefinitions>
    <SimpleType name="Kind" description="d"><Enumeration><Item name="ekf" value="1"/><Item name="kf" value="2" description="x"/></Enumeration></SimpleType>
    <SimpleType name="Angle"><Real unit="rad"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="2.5" stepSize="1e-3"/>
  <VendorAnnotations><Tool name="t"><x/></Tool></VendorAnnotations>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input" canHandleMultipleSetPerTimeInstant="true">
      <Real start="0" unit="rad"/>
      <Annotations><Tool name="x"/></Annotations>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="2" causality="output" initial="exact"><Real start="1"/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="0" causality="parameter" variability="fixed"><String start="multi sine"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="0" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="kind" valueReference="1" causality="parameter" variability="fixed"><Enumeration declaredType="Kind" start="2"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="2" dependencies=""/><Unknown index="4"/></Outputs>
    <InitialUnknowns><Unknown index="4" dependencies="1" dependenciesKind="dependent"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>"#;

    #[test]
    fn parses_leniently_and_keeps_what_matters() {
        let md = ModelDescription::parse(XML).unwrap();
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.cs_model_identifier(), Some("M"));
        assert!(
            md.co_simulation
                .as_ref()
                .unwrap()
                .can_handle_variable_communication_step_size
        );
        assert_eq!(md.default_experiment.unwrap().stop_time, Some(2.5));
        assert_eq!(md.variables.len(), 5);
        let kind = md.variable("kind").unwrap();
        assert_eq!(kind.base_type, BaseType::Enumeration);
        assert_eq!(kind.items, [("ekf".to_owned(), 1), ("kf".to_owned(), 2)]);
        assert_eq!(kind.item_value("kf"), Some(2));
        assert_eq!(kind.item_name(1), Some("ekf"));
        assert_eq!(kind.enumeration_value("ekf"), Ok(1));
        assert_eq!(kind.enumeration_value(" 2 "), Ok(2));
        assert_eq!(
            kind.enumeration_value("fd"),
            Err("\"fd\" is not an item of Kind (1 ekf, 2 kf)".to_owned())
        );
        assert!(kind.enumeration_value("3").is_err());
        assert_eq!(
            md.enumeration_types.len(),
            1,
            "the Real SimpleType is not kept"
        );
        assert!(md.variable("n").unwrap().items.is_empty());
        assert_eq!(md.log_categories, ["logAll"]);
        let u = md.variable("u").unwrap();
        assert_eq!(
            (u.value_reference, u.causality, u.variability),
            (1, Causality::Input, Variability::Continuous)
        );
        assert_eq!(u.unit.as_deref(), Some("rad"));
        let mode = md.variable("mode").unwrap();
        assert_eq!(mode.base_type, BaseType::String);
        assert_eq!(mode.start.as_deref(), Some("multi sine"));
        assert_eq!(md.variable("n").unwrap().causality, Causality::Output);
        assert_eq!(md.variable("y").unwrap().initial, Some(Initial::Exact));
        // dependencies="" (nothing) differs from an absent attribute (everything).
        assert_eq!(md.outputs[0].dependencies, Some(vec![]));
        assert_eq!(md.outputs[1].dependencies, None);
        assert_eq!(md.initial_unknowns[0].dependencies, Some(vec![1]));
        assert!(md.variable("nope").is_none());
    }

    #[test]
    fn rejects_a_variable_without_value_reference() {
        let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="M" guid="g">
            <ModelVariables><ScalarVariable name="x"><Real/></ScalarVariable></ModelVariables>
            <ModelStructure/></fmiModelDescription>"#;
        let err = ModelDescription::parse(xml).unwrap_err().to_string();
        assert!(err.contains("valueReference"), "{err}");
    }

    #[test]
    fn file_uri_is_percent_encoded() {
        let p = std::path::Path::new("/tmp/a b/{x}/resources");
        assert_eq!(path_to_file_uri(p), "file:///tmp/a%20b/%7Bx%7D/resources");
    }
}
