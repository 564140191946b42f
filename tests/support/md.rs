//! A small reader of the committed `modelDescription/<id>.xml`: the GUID, the value references
//! with causality, variability, initial, base type and start, the log categories and the default
//! experiment. The tests take every expectation about variables from here (the XML the masters
//! read), never from the FMU crates.

use quick_xml::Reader;
use quick_xml::events::{BytesStart, Event};
use std::collections::HashMap;
use std::path::Path;

/// The four FMI base types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `Real`.
    Real,
    /// `Integer`.
    Integer,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
}

impl BaseType {
    /// All four, in the standard's order.
    pub const ALL: [BaseType; 4] = [
        BaseType::Real,
        BaseType::Integer,
        BaseType::Boolean,
        BaseType::String,
    ];
}

/// One `ScalarVariable`.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `causality` (default `local`).
    pub causality: String,
    /// `variability` (default `continuous`).
    pub variability: String,
    /// `initial` as written, if written.
    pub initial: Option<String>,
    /// The type element.
    pub ty: BaseType,
    /// The `start` attribute, as written.
    pub start: Option<String>,
}

impl Variable {
    /// `initial` with the standard's defaults (FMI 2.0 §2.2.7, the table of (causality,
    /// variability) → default initial): parameters and constants `exact`; calculated parameters,
    /// outputs and locals `calculated`; inputs and the independent variable have none.
    pub fn effective_initial(&self) -> Option<&str> {
        if let Some(i) = &self.initial {
            return Some(i);
        }
        match (self.causality.as_str(), self.variability.as_str()) {
            ("input", _) | ("independent", _) => None,
            ("parameter", _) | (_, "constant") => Some("exact"),
            _ => Some("calculated"),
        }
    }

    /// Whether the standard allows `fmi2Set<T>` on this variable in `state`, plus the one
    /// leniency the export layer documents (inputs may be set in Instantiated, before
    /// `fmi2SetupExperiment`). FMI 2.0 §2.2.7 (`causality`/`initial` rules) and §4.2.4:
    /// - Instantiated: non-constant variables with initial = exact or approx (and inputs);
    /// - Initialization Mode: initial = exact, and inputs;
    /// - stepComplete: inputs and tunable parameters;
    /// - anywhere else: nothing.
    pub fn settable_in(&self, state: &str) -> bool {
        if matches!(
            self.causality.as_str(),
            "output" | "calculatedParameter" | "independent"
        ) || self.variability == "constant"
        {
            return false;
        }
        let input = self.causality == "input";
        let init = self.effective_initial();
        match state {
            "Instantiated" => input || matches!(init, Some("exact" | "approx")),
            "InitializationMode" => input || init == Some("exact"),
            "StepComplete" => input || self.variability == "tunable",
            _ => false,
        }
    }
}

/// `DefaultExperiment`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// `startTime`.
    pub start_time: f64,
    /// `stopTime`.
    pub stop_time: f64,
    /// `stepSize`.
    pub step_size: f64,
}

/// What the tests need of a `modelDescription.xml`.
#[derive(Clone, Debug)]
pub struct ModelDescription {
    /// `modelName`.
    pub model_name: String,
    /// `guid`.
    pub guid: String,
    /// `CoSimulation/@modelIdentifier`.
    pub model_identifier: String,
    /// The attributes of `<CoSimulation>`.
    pub cs_flags: HashMap<String, String>,
    /// Every variable, in document order.
    pub variables: Vec<Variable>,
    /// `LogCategories/Category/@name`.
    pub log_categories: Vec<String>,
    /// `DefaultExperiment`, if present.
    pub default_experiment: Option<DefaultExperiment>,
}

fn attrs(e: &BytesStart<'_>) -> Result<HashMap<String, String>, String> {
    let mut m = HashMap::new();
    for a in e.attributes() {
        let a = a.map_err(|err| format!("bad attribute: {err}"))?;
        let k = String::from_utf8_lossy(a.key.as_ref()).into_owned();
        let v = a
            .unescape_value()
            .map_err(|err| format!("bad attribute value: {err}"))?
            .into_owned();
        m.insert(k, v);
    }
    Ok(m)
}

fn number(m: &HashMap<String, String>, key: &str) -> Result<f64, String> {
    m.get(key)
        .ok_or_else(|| format!("DefaultExperiment has no {key}"))?
        .parse()
        .map_err(|e| format!("DefaultExperiment/@{key}: {e}"))
}

impl ModelDescription {
    /// Parse the XML text.
    pub fn parse(xml: &str) -> Result<Self, String> {
        let mut r = Reader::from_str(xml);
        let mut md = ModelDescription {
            model_name: String::new(),
            guid: String::new(),
            model_identifier: String::new(),
            cs_flags: HashMap::new(),
            variables: Vec::new(),
            log_categories: Vec::new(),
            default_experiment: None,
        };
        let mut current: Option<HashMap<String, String>> = None;
        loop {
            let ev = r.read_event().map_err(|e| format!("XML error: {e}"))?;
            let (e, empty) = match &ev {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                    current = None;
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            let name = e.name().as_ref().to_vec();
            match name.as_slice() {
                b"fmiModelDescription" => {
                    let a = attrs(e)?;
                    md.model_name = a.get("modelName").cloned().unwrap_or_default();
                    md.guid = a.get("guid").cloned().ok_or("no guid")?;
                }
                b"CoSimulation" => {
                    md.cs_flags = attrs(e)?;
                    md.model_identifier = md
                        .cs_flags
                        .get("modelIdentifier")
                        .cloned()
                        .ok_or("no modelIdentifier")?;
                }
                b"Category" => {
                    if let Some(n) = attrs(e)?.get("name") {
                        md.log_categories.push(n.clone());
                    }
                }
                b"DefaultExperiment" => {
                    let a = attrs(e)?;
                    md.default_experiment = Some(DefaultExperiment {
                        start_time: number(&a, "startTime")?,
                        stop_time: number(&a, "stopTime")?,
                        step_size: number(&a, "stepSize")?,
                    });
                }
                b"ScalarVariable" => {
                    current = if empty { None } else { Some(attrs(e)?) };
                }
                b"Real" | b"Integer" | b"Boolean" | b"String" => {
                    let Some(sv) = current.take() else { continue };
                    let ty = match name.as_slice() {
                        b"Real" => BaseType::Real,
                        b"Integer" => BaseType::Integer,
                        b"Boolean" => BaseType::Boolean,
                        _ => BaseType::String,
                    };
                    let t = attrs(e)?;
                    let vname = sv.get("name").cloned().ok_or("variable without name")?;
                    let vr = sv
                        .get("valueReference")
                        .ok_or_else(|| format!("{vname}: no valueReference"))?
                        .parse()
                        .map_err(|e| format!("{vname}: valueReference: {e}"))?;
                    md.variables.push(Variable {
                        name: vname,
                        vr,
                        causality: sv.get("causality").cloned().unwrap_or("local".into()),
                        variability: sv
                            .get("variability")
                            .cloned()
                            .unwrap_or("continuous".into()),
                        initial: sv.get("initial").cloned(),
                        ty,
                        start: t.get("start").cloned(),
                    });
                }
                _ => {}
            }
        }
        if md.guid.is_empty() || md.model_identifier.is_empty() {
            return Err("not an FMI 2.0 CS modelDescription".into());
        }
        Ok(md)
    }

    /// Read and parse a file.
    pub fn load(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Self::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// The variable called `name`.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The variable with value reference `vr` (this layer's VRs are unique across types).
    pub fn by_vr(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.vr == vr)
    }

    /// Variables matching a predicate.
    pub fn filter<'a>(
        &'a self,
        pred: impl Fn(&Variable) -> bool + 'a,
    ) -> impl Iterator<Item = &'a Variable> + 'a {
        self.variables.iter().filter(move |v| pred(v))
    }

    /// Value references of the variables with this causality and type.
    pub fn vrs(&self, causality: &str, ty: BaseType) -> Vec<u32> {
        self.filter(|v| v.causality == causality && v.ty == ty)
            .map(|v| v.vr)
            .collect()
    }

    /// A value reference used by no variable (one past the largest).
    pub fn unused_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.vr)
            .max()
            .map_or(0, |m| m + 1)
    }
}
