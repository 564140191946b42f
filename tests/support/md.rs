//! The committed `modelDescription/<id>.xml`, read with the engine's reader
//! (`cosim::model_description`, the project's one modelDescription reader; it is checked
//! against rust-fmi's `fmi-schema` in `tests/model_description_reader.rs`). The tests take
//! every expectation about variables from here (the XML the masters read), never from the FMU
//! crates. This module adds the lookups and the FMI 2.0 rules the tests need.

use std::path::Path;

pub use cosim::model_description::{
    BaseType, Causality, Initial, ModelDescription, ScalarVariable as Variable, Variability,
};

/// The four types the C API reads and writes (`fmi2Get/Set{Real,Integer,Boolean,String}`),
/// in the standard's order; an Enumeration travels as an Integer.
pub const ACCESS_TYPES: [BaseType; 4] = [
    BaseType::Real,
    BaseType::Integer,
    BaseType::Boolean,
    BaseType::String,
];

/// The type of the `fmi2Get/Set` calls that access a variable of type `t`: an Enumeration's
/// are the Integer ones.
pub fn access_type(t: BaseType) -> BaseType {
    match t {
        BaseType::Enumeration => BaseType::Integer,
        t => t,
    }
}

/// Reads and parses a modelDescription file.
pub fn load(path: &Path) -> Result<ModelDescription, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    ModelDescription::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Lookups over the variables.
pub trait Lookup {
    /// The variable called `name`.
    fn by_name(&self, name: &str) -> Option<&Variable>;
    /// The variable with value reference `vr` (this layer's VRs are unique across types).
    fn by_vr(&self, vr: u32) -> Option<&Variable>;
    /// Variables matching a predicate.
    fn filter<'a>(
        &'a self,
        pred: impl Fn(&Variable) -> bool + 'a,
    ) -> impl Iterator<Item = &'a Variable> + 'a;
    /// Value references of the variables with this causality and type.
    fn vrs(&self, causality: Causality, ty: BaseType) -> Vec<u32>;
    /// A value reference used by no variable (one past the largest).
    fn unused_vr(&self) -> u32;
}

impl Lookup for ModelDescription {
    fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variable(name)
    }
    fn by_vr(&self, vr: u32) -> Option<&Variable> {
        self.variables.iter().find(|v| v.value_reference == vr)
    }
    fn filter<'a>(
        &'a self,
        pred: impl Fn(&Variable) -> bool + 'a,
    ) -> impl Iterator<Item = &'a Variable> + 'a {
        self.variables.iter().filter(move |v| pred(v))
    }
    fn vrs(&self, causality: Causality, ty: BaseType) -> Vec<u32> {
        self.filter(|v| v.causality == causality && v.base_type == ty)
            .map(|v| v.value_reference)
            .collect()
    }
    fn unused_vr(&self) -> u32 {
        self.variables
            .iter()
            .map(|v| v.value_reference)
            .max()
            .map_or(0, |m| m + 1)
    }
}

/// The FMI 2.0 rules of a variable the tests check the FMUs against.
pub trait Rules {
    /// `initial` with the standard's defaults (FMI 2.0 §2.2.7, the table of (causality,
    /// variability) → default initial): parameters and constants `exact`; calculated
    /// parameters, outputs and locals `calculated`; inputs and the independent variable none.
    fn effective_initial(&self) -> Option<Initial>;
    /// Whether the standard allows `fmi2Set<T>` on this variable in `state`, plus the one
    /// leniency the export layer documents (inputs may be set in Instantiated, before
    /// `fmi2SetupExperiment`). FMI 2.0 §2.2.7 (`causality`/`initial` rules) and §4.2.4:
    /// - Instantiated: non-constant variables with initial = exact or approx (and inputs);
    /// - Initialization Mode: initial = exact, and inputs;
    /// - stepComplete: inputs and tunable parameters;
    /// - anywhere else: nothing.
    fn settable_in(&self, state: &str) -> bool;
}

impl Rules for Variable {
    fn effective_initial(&self) -> Option<Initial> {
        if let Some(i) = self.initial {
            return Some(i);
        }
        match (self.causality, self.variability) {
            (Causality::Input | Causality::Independent, _) => None,
            (Causality::Parameter, _) | (_, Variability::Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    fn settable_in(&self, state: &str) -> bool {
        if matches!(
            self.causality,
            Causality::Output | Causality::CalculatedParameter | Causality::Independent
        ) || self.variability == Variability::Constant
        {
            return false;
        }
        let input = self.causality == Causality::Input;
        let init = self.effective_initial();
        match state {
            "Instantiated" => input || matches!(init, Some(Initial::Exact | Initial::Approx)),
            "InitializationMode" => input || init == Some(Initial::Exact),
            "StepComplete" => input || self.variability == Variability::Tunable,
            _ => false,
        }
    }
}
