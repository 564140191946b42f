//! The variables table: the one source of truth of an FMU's interface.
//!
//! An FMU crate declares each variable once, with an [`InterfaceBuilder`], and gets typed
//! handles ([`RealVar`], [`RealBlock`], ...) that its model uses to read and write the
//! [`Values`] store. The same table drives the value-reference checks of every `fmi2Get*` /
//! `fmi2Set*`, the start values restored by `fmi2Reset`, the rendered `modelDescription.xml`
//! and the GUID (a hash of the table).

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

pub use fmi2_api::{BaseType, Causality, Initial, Variability};

/// The base type of a variable and its start value (`None` where FMI forbids one).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub enum Start {
    Real(Option<f64>),
    Integer(Option<i32>),
    Boolean(Option<bool>),
    String(Option<String>),
}

impl Start {
    /// The base type.
    pub fn base_type(&self) -> BaseType {
        match self {
            Start::Real(_) => BaseType::Real,
            Start::Integer(_) => BaseType::Integer,
            Start::Boolean(_) => BaseType::Boolean,
            Start::String(_) => BaseType::String,
        }
    }
    fn has_value(&self) -> bool {
        match self {
            Start::Real(v) => v.is_some(),
            Start::Integer(v) => v.is_some(),
            Start::Boolean(v) => v.is_some(),
            Start::String(v) => v.is_some(),
        }
    }
    fn clear(&mut self) {
        match self {
            Start::Real(v) => *v = None,
            Start::Integer(v) => *v = None,
            Start::Boolean(v) => *v = None,
            Start::String(v) => *v = None,
        }
    }
}

/// An FMI enumeration type (`<TypeDefinitions><SimpleType name><Enumeration>`): its items,
/// valued 1, 2, … in order. The FMUs declare their choices (estimator, mode, robot, …) as
/// Enumerations, which every master can bind as Integers.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct EnumType {
    /// The type's name (`declaredType` of its variables).
    pub name: String,
    /// What it chooses.
    pub description: String,
    /// `(item name, description)`, valued 1..=len.
    pub items: Vec<(String, String)>,
}

impl EnumType {
    /// A type of `items` `(name, description)`.
    pub fn new(name: &str, description: &str, items: &[(&str, &str)]) -> Self {
        Self {
            name: name.to_owned(),
            description: description.to_owned(),
            items: items
                .iter()
                .map(|(n, d)| ((*n).to_owned(), (*d).to_owned()))
                .collect(),
        }
    }
    /// The value of the item `name`.
    pub fn value_of(&self, name: &str) -> Option<i32> {
        self.items
            .iter()
            .position(|(n, _)| n == name)
            .map(|i| i as i32 + 1)
    }
    /// The name of the item valued `value`.
    pub fn item(&self, value: i32) -> Option<&str> {
        usize::try_from(value - 1)
            .ok()
            .and_then(|i| self.items.get(i))
            .map(|(n, _)| n.as_str())
    }
    /// The item the Enumeration parameter `parameter` holds as `value`, or an error naming
    /// the parameter, the value and the items (for a model reading its parameters).
    ///
    /// # Errors
    /// `value` is not an item's.
    pub fn parameter_item(&self, parameter: &str, value: i32) -> Result<&str, crate::ModelError> {
        self.item(value).ok_or_else(|| {
            crate::ModelError::error(format!(
                "parameter `{parameter}` = {value} is not an item of {} ({})",
                self.name,
                self.listing()
            ))
        })
    }
    /// `1 ekf, 2 kf, …`, for messages.
    pub fn listing(&self) -> String {
        self.items
            .iter()
            .enumerate()
            .map(|(i, (n, _))| format!("{} {n}", i + 1))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// One `ScalarVariable`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Variable {
    /// Unique name (structured naming: `q_d[1]`, `acc[3].x`).
    pub name: String,
    /// Value reference (unique across all base types in this layer).
    pub value_reference: u32,
    /// Human description.
    pub description: String,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial`, or `None` where FMI forbids it (inputs, independent) or the default applies.
    pub initial: Option<Initial>,
    /// Base type and start value.
    pub start: Start,
    /// Unit name (must be in [`KNOWN_UNITS`]); Real only.
    pub unit: Option<String>,
    /// Minimum (Real only, informative for tools).
    pub min: Option<f64>,
    /// Maximum (Real only).
    pub max: Option<f64>,
    /// For outputs: value references of the inputs this output depends on within a step
    /// (`Some(vec![])` = depends on none). `None` = depends on all knowns (the FMI default).
    pub dependencies: Option<Vec<u32>>,
    /// Inputs: a non-finite value is refused by `fmi2SetReal` (`fmi2Error`, value kept).
    /// Parameters: a non-finite value is refused at initialization, naming the parameter.
    pub finite_only: bool,
    /// Slot in the [`Values`] array of its base type.
    pub slot: usize,
    /// For an Enumeration: its type (the value lives in an Integer slot).
    pub enumeration: Option<EnumType>,
}

impl Variable {
    /// The type FMI declares: [`BaseType::Enumeration`] for an Enumeration (its value lives in
    /// an Integer slot, read and written with `fmi2Get/SetInteger`), else the start's type.
    pub fn declared_type(&self) -> BaseType {
        if self.enumeration.is_some() {
            BaseType::Enumeration
        } else {
            self.start.base_type()
        }
    }

    /// The `initial` that applies (given or the standard's default, §2.2.7 table).
    pub fn effective_initial(&self) -> Option<Initial> {
        if self.initial.is_some() {
            return self.initial;
        }
        use Causality::*;
        use Variability::*;
        match (self.causality, self.variability) {
            (Input, _) | (Independent, _) => None,
            (Parameter, _) | (Output, Constant) | (Local, Constant) => Some(Initial::Exact),
            _ => Some(Initial::Calculated),
        }
    }

    /// May a master set this variable in `state`? (FMI 2.0 §2.2.7 "fmi2SetXXX" rules, plus the
    /// documented leniency: inputs in `Instantiated`.) `Err` says why not.
    pub fn settable_in(&self, state: crate::State) -> Result<(), String> {
        use crate::State as S;
        use Causality::*;
        // Formatted only on refusal: this runs for every value of every fmi2Set* call.
        let kind = || format!("{} {}", self.variability.as_str(), self.causality.as_str());
        match self.causality {
            Output | CalculatedParameter | Independent => {
                return Err(format!(
                    "`{}` is a {} variable and cannot be set",
                    self.name,
                    kind()
                ));
            }
            _ => {}
        }
        if self.variability == Variability::Constant {
            return Err(format!("`{}` is a constant and cannot be set", self.name));
        }
        let exact_or_approx = matches!(
            self.effective_initial(),
            Some(Initial::Exact | Initial::Approx)
        );
        let ok = match state {
            S::Instantiated => exact_or_approx || self.causality == Input,
            S::InitializationMode => {
                self.effective_initial() == Some(Initial::Exact) || self.causality == Input
            }
            S::StepComplete => self.causality == Input || self.variability == Variability::Tunable,
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(format!(
                "`{}` ({}) cannot be set in state {state:?}",
                self.name,
                kind()
            ))
        }
    }
}

/// A unit definition in SI base-unit exponents (kg, m, s, A, K, mol, cd, rad) plus factor and offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseUnit {
    /// Exponents of kg, m, s, A, K, mol, cd, rad.
    pub exponents: [i32; 8],
    /// Factor to SI.
    pub factor: f64,
    /// Offset to SI.
    pub offset: f64,
}

const fn unit(exponents: [i32; 8]) -> BaseUnit {
    BaseUnit {
        exponents,
        factor: 1.0,
        offset: 0.0,
    }
}

/// Units an FMU crate may name; the renderer emits those in use.
pub const KNOWN_UNITS: &[(&str, BaseUnit)] = &[
    //                kg  m   s  A  K mol cd rad
    ("s", unit([0, 0, 1, 0, 0, 0, 0, 0])),
    ("m", unit([0, 1, 0, 0, 0, 0, 0, 0])),
    ("m/s2", unit([0, 1, -2, 0, 0, 0, 0, 0])),
    ("rad", unit([0, 0, 0, 0, 0, 0, 0, 1])),
    ("rad/s", unit([0, 0, -1, 0, 0, 0, 0, 1])),
    ("rad/s2", unit([0, 0, -2, 0, 0, 0, 0, 1])),
    ("rad/s3", unit([0, 0, -3, 0, 0, 0, 0, 1])),
    ("rad2/s7", unit([0, 0, -7, 0, 0, 0, 0, 2])),
    ("m2/s5", unit([0, 2, -5, 0, 0, 0, 0, 0])),
    ("kg", unit([1, 0, 0, 0, 0, 0, 0, 0])),
    ("kg.m2", unit([1, 2, 0, 0, 0, 0, 0, 0])),
    ("N.m", unit([1, 2, -2, 0, 0, 0, 0, 0])),
    ("N.m/rad", unit([1, 2, -2, 0, 0, 0, 0, -1])),
    ("N.m.s/rad", unit([1, 2, -1, 0, 0, 0, 0, -1])),
    ("Hz", unit([0, 0, -1, 0, 0, 0, 0, 0])),
    ("V", unit([1, 2, -3, -1, 0, 0, 0, 0])),
    ("K", unit([0, 0, 0, 0, 1, 0, 0, 0])),
    (
        "degC",
        BaseUnit {
            exponents: [0, 0, 0, 0, 1, 0, 0, 0],
            factor: 1.0,
            offset: 273.15,
        },
    ),
    ("1", unit([0, 0, 0, 0, 0, 0, 0, 0])),
];

/// Look up a unit of [`KNOWN_UNITS`].
pub fn known_unit(name: &str) -> Option<BaseUnit> {
    KNOWN_UNITS
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, u)| *u)
}

/// A variable under construction; finish it with an [`InterfaceBuilder`] method.
#[derive(Clone, Debug)]
pub struct Var(Variable);

impl Var {
    fn new(name: impl Into<String>, c: Causality, v: Variability, start: Start) -> Self {
        Var(Variable {
            name: name.into(),
            value_reference: 0,
            description: String::new(),
            causality: c,
            variability: v,
            initial: None,
            start,
            unit: None,
            min: None,
            max: None,
            dependencies: None,
            finite_only: false,
            slot: 0,
            enumeration: None,
        })
    }
    /// A continuous Real input with its start value (used until the master sets it).
    pub fn real_input(name: impl Into<String>, start: f64) -> Self {
        Self::new(
            name,
            Causality::Input,
            Variability::Continuous,
            Start::Real(Some(start)),
        )
    }
    /// A continuous Real output (initial = calculated, no start).
    pub fn real_output(name: impl Into<String>) -> Self {
        Self::new(
            name,
            Causality::Output,
            Variability::Continuous,
            Start::Real(None),
        )
    }
    /// A fixed Real parameter (initial = exact). It must be finite: a NaN or infinite value
    /// is refused at initialization, naming the parameter (see [`Var::allow_non_finite`]).
    pub fn real_parameter(name: impl Into<String>, start: f64) -> Self {
        let mut v = Self::new(
            name,
            Causality::Parameter,
            Variability::Fixed,
            Start::Real(Some(start)),
        );
        v.0.finite_only = true;
        v
    }
    /// Accept NaN and infinite values (for a parameter where `inf` means "no limit").
    pub fn allow_non_finite(mut self) -> Self {
        self.0.finite_only = false;
        self
    }
    /// A fixed Real calculated parameter (computed at initialization, readable, not settable).
    pub fn real_calculated_parameter(name: impl Into<String>) -> Self {
        Self::new(
            name,
            Causality::CalculatedParameter,
            Variability::Fixed,
            Start::Real(None),
        )
    }
    /// A fixed Integer parameter.
    pub fn integer_parameter(name: impl Into<String>, start: i32) -> Self {
        Self::new(
            name,
            Causality::Parameter,
            Variability::Fixed,
            Start::Integer(Some(start)),
        )
    }
    /// A discrete Integer input with its start value.
    pub fn integer_input(name: impl Into<String>, start: i32) -> Self {
        Self::new(
            name,
            Causality::Input,
            Variability::Discrete,
            Start::Integer(Some(start)),
        )
    }
    /// A discrete Integer output.
    pub fn integer_output(name: impl Into<String>) -> Self {
        Self::new(
            name,
            Causality::Output,
            Variability::Discrete,
            Start::Integer(None),
        )
    }
    /// A fixed Boolean parameter.
    pub fn boolean_parameter(name: impl Into<String>, start: bool) -> Self {
        Self::new(
            name,
            Causality::Parameter,
            Variability::Fixed,
            Start::Boolean(Some(start)),
        )
    }
    /// A discrete Boolean output.
    pub fn boolean_output(name: impl Into<String>) -> Self {
        Self::new(
            name,
            Causality::Output,
            Variability::Discrete,
            Start::Boolean(None),
        )
    }
    /// A fixed Enumeration parameter of type `ty`, starting at the item `start`.
    ///
    /// # Panics
    /// If `start` is not an item of `ty` (a programming error in the FMU crate).
    pub fn enumeration_parameter(name: impl Into<String>, ty: &EnumType, start: &str) -> Self {
        let value = ty
            .value_of(start)
            .unwrap_or_else(|| panic!("`{start}` is not an item of {}", ty.name));
        let mut v = Self::integer_parameter(name, value);
        v.0.enumeration = Some(ty.clone());
        v
    }
    /// A fixed String parameter.
    pub fn string_parameter(name: impl Into<String>, start: impl Into<String>) -> Self {
        Self::new(
            name,
            Causality::Parameter,
            Variability::Fixed,
            Start::String(Some(start.into())),
        )
    }
    /// Make a parameter tunable (settable between steps).
    pub fn tunable(mut self) -> Self {
        self.0.variability = Variability::Tunable;
        self
    }
    /// Make a variable discrete (inputs/outputs).
    pub fn discrete(mut self) -> Self {
        self.0.variability = Variability::Discrete;
        self
    }
    /// Set the description.
    pub fn description(mut self, d: impl Into<String>) -> Self {
        self.0.description = d.into();
        self
    }
    /// Set the unit (a name of [`KNOWN_UNITS`]).
    pub fn unit(mut self, u: &str) -> Self {
        self.0.unit = Some(u.to_owned());
        self
    }
    /// Set min and max.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.0.min = Some(min);
        self.0.max = Some(max);
        self
    }
    /// Declare which inputs this output depends on within a step (by value reference).
    pub fn depends_on(mut self, inputs: Vec<u32>) -> Self {
        self.0.dependencies = Some(inputs);
        self
    }
    /// Refuse non-finite values (inputs: on set; parameters: at initialization).
    pub fn finite(mut self) -> Self {
        self.0.finite_only = true;
        self
    }
}

/// Handle of a Real variable: its slot in [`Values::real`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealVar {
    /// Slot in the Real store.
    pub slot: usize,
    /// Its value reference.
    pub vr: u32,
}
/// Handle of `n` consecutive Real variables (e.g. one per joint).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RealBlock {
    /// First slot.
    pub first: usize,
    /// Number of variables.
    pub len: usize,
    /// Value reference of the first.
    pub first_vr: u32,
}
impl RealBlock {
    /// Handle of element `i` (0-based).
    pub fn at(&self, i: usize) -> RealVar {
        assert!(i < self.len, "index {i} out of block of {}", self.len);
        RealVar {
            slot: self.first + i,
            vr: self.first_vr + i as u32,
        }
    }
}
/// Handle of an Integer variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct IntegerVar {
    /// Slot in the Integer store.
    pub slot: usize,
    /// Value reference.
    pub vr: u32,
}
/// Handle of a Boolean variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BooleanVar {
    /// Slot in the Boolean store.
    pub slot: usize,
    /// Value reference.
    pub vr: u32,
}
/// Handle of a String variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StringVar {
    /// Slot in the String store.
    pub slot: usize,
    /// Value reference.
    pub vr: u32,
}

/// The values of every variable, by base type and slot. Models read inputs and parameters
/// here and write outputs here; the layer serves `fmi2Get*`/`fmi2Set*` from it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Values {
    /// Reals.
    pub real: Vec<f64>,
    /// Integers.
    pub integer: Vec<i32>,
    /// Booleans.
    pub boolean: Vec<bool>,
    /// Strings.
    pub string: Vec<String>,
}

impl Values {
    /// Read a Real.
    #[inline]
    pub fn get(&self, v: RealVar) -> f64 {
        self.real[v.slot]
    }
    /// Write a Real.
    #[inline]
    pub fn set(&mut self, v: RealVar, x: f64) {
        self.real[v.slot] = x;
    }
    /// Read a block into an array.
    #[inline]
    pub fn get_block<const N: usize>(&self, b: RealBlock) -> [f64; N] {
        debug_assert_eq!(b.len, N);
        let mut out = [0.0; N];
        out.copy_from_slice(&self.real[b.first..b.first + N]);
        out
    }
    /// Write a block from a slice.
    #[inline]
    pub fn set_block(&mut self, b: RealBlock, x: &[f64]) {
        debug_assert_eq!(b.len, x.len());
        self.real[b.first..b.first + x.len()].copy_from_slice(x);
    }
    /// Read an Integer.
    #[inline]
    pub fn get_integer(&self, v: IntegerVar) -> i32 {
        self.integer[v.slot]
    }
    /// Write an Integer.
    #[inline]
    pub fn set_integer(&mut self, v: IntegerVar, x: i32) {
        self.integer[v.slot] = x;
    }
    /// Read a Boolean.
    #[inline]
    pub fn get_boolean(&self, v: BooleanVar) -> bool {
        self.boolean[v.slot]
    }
    /// Write a Boolean.
    #[inline]
    pub fn set_boolean(&mut self, v: BooleanVar, x: bool) {
        self.boolean[v.slot] = x;
    }
    /// Read a String.
    #[inline]
    pub fn get_string(&self, v: StringVar) -> &str {
        &self.string[v.slot]
    }
    /// Write a String.
    pub fn set_string(&mut self, v: StringVar, x: &str) {
        x.clone_into(&mut self.string[v.slot]);
    }
}

/// A log category of `<LogCategories>`.
#[derive(Clone, Debug, PartialEq)]
pub struct LogCategory {
    /// Name.
    pub name: &'static str,
    /// Description.
    pub description: &'static str,
}

/// The log categories every qddot FMU declares.
pub const LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory {
        name: "logEvents",
        description: "Model events: re-initialisations, mode changes",
    },
    LogCategory {
        name: "logStatusWarning",
        description: "Calls that returned fmi2Warning",
    },
    LogCategory {
        name: "logStatusDiscard",
        description: "Calls that returned fmi2Discard",
    },
    LogCategory {
        name: "logStatusError",
        description: "Calls that returned fmi2Error",
    },
    LogCategory {
        name: "logStatusFatal",
        description: "Calls that returned fmi2Fatal",
    },
    LogCategory {
        name: "logCalls",
        description: "Every fmi2 function call (verbose)",
    },
    LogCategory {
        name: "logAll",
        description: "All of the above",
    },
];

/// `<DefaultExperiment>`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    /// Start time.
    pub start_time: f64,
    /// Stop time.
    pub stop_time: f64,
    /// Communication step size.
    pub step_size: f64,
}

/// The complete interface of one FMU: metadata plus the variables table.
#[derive(Clone, Debug)]
pub struct Interface {
    /// `modelName` (also used as the `modelIdentifier`).
    pub model_identifier: String,
    /// One-paragraph description.
    pub description: String,
    /// Variables in value-reference order (vr == index).
    pub variables: Vec<Variable>,
    /// Default experiment.
    pub default_experiment: Option<DefaultExperiment>,
    /// Longer documentation (HTML fragment) for `documentation/index.html`.
    pub documentation: String,
    guid: String,
    start_values: Values,
}

impl Interface {
    /// The GUID: a hash of the variables table (and model identifier), `{8-4-4-4-12}`.
    pub fn guid(&self) -> &str {
        &self.guid
    }
    /// The same interface for an FMU whose resources carry `identity` (the data
    /// [`InterfaceBuilder::identity`] describes, e.g. the robot it was packed for): the GUID is
    /// recomputed with it, so that the packer's modelDescription and the instance agree.
    #[must_use]
    pub fn with_identity(mut self, identity: &str) -> Self {
        self.guid = table_guid(&self.model_identifier, &self.variables, identity);
        self
    }
    /// Values at their start (what `fmi2Instantiate` and `fmi2Reset` give).
    pub fn start_values(&self) -> &Values {
        &self.start_values
    }
    /// The variable with this value reference.
    #[inline]
    pub fn variable(&self, vr: u32) -> Option<&Variable> {
        self.variables.get(vr as usize)
    }
    /// The variable with this name.
    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.variables.iter().find(|v| v.name == name)
    }
    /// The distinct Enumeration types of the variables, in order of first use.
    pub fn enumeration_types(&self) -> Vec<&EnumType> {
        let mut out: Vec<&EnumType> = Vec::new();
        for v in &self.variables {
            if let Some(e) = &v.enumeration
                && !out.iter().any(|o| o.name == e.name)
            {
                out.push(e);
            }
        }
        out
    }
}

/// Builds an [`Interface`]; value references are handed out in declaration order.
#[derive(Debug)]
pub struct InterfaceBuilder {
    model_identifier: String,
    description: String,
    documentation: String,
    identity: String,
    variables: Vec<Variable>,
    counts: [usize; 5],
    default_experiment: Option<DefaultExperiment>,
}

impl InterfaceBuilder {
    /// Start a table.
    pub fn new(model_identifier: &str, description: &str) -> Self {
        InterfaceBuilder {
            model_identifier: model_identifier.to_owned(),
            description: description.to_owned(),
            documentation: String::new(),
            identity: String::new(),
            variables: Vec::new(),
            counts: [0; 5],
            default_experiment: None,
        }
    }
    /// Set the default experiment.
    pub fn default_experiment(&mut self, start_time: f64, stop_time: f64, step_size: f64) {
        self.default_experiment = Some(DefaultExperiment {
            start_time,
            stop_time,
            step_size,
        });
    }
    /// Set the HTML documentation fragment.
    pub fn documentation(&mut self, html: &str) {
        html.clone_into(&mut self.documentation);
    }
    /// Data the FMU reads from its resources and that changes what it computes (the robot it
    /// was packed for): mixed into the GUID, so that two FMUs with the same variables but
    /// different data have different GUIDs. Empty (the default) leaves the GUID a hash of the
    /// table alone.
    pub fn identity(&mut self, data: &str) {
        data.clone_into(&mut self.identity);
    }
    /// The value reference the next variable will get.
    pub fn next_vr(&self) -> u32 {
        self.variables.len() as u32
    }
    fn push(&mut self, var: Var, ty: BaseType) -> (usize, u32) {
        let mut v = var.0;
        assert_eq!(
            v.start.base_type(),
            ty,
            "variable `{}` declared with the wrong handle",
            v.name
        );
        let k = ty as usize;
        v.slot = self.counts[k];
        self.counts[k] += 1;
        v.value_reference = self.variables.len() as u32;
        let vr = v.value_reference;
        let slot = v.slot;
        self.variables.push(v);
        (slot, vr)
    }
    /// Add a Real.
    pub fn real(&mut self, var: Var) -> RealVar {
        let (slot, vr) = self.push(var, BaseType::Real);
        RealVar { slot, vr }
    }
    /// Add `n` Reals; `f(i)` gets the 1-based index (joint number).
    pub fn reals(&mut self, n: usize, mut f: impl FnMut(usize) -> Var) -> RealBlock {
        let first = self.counts[BaseType::Real as usize];
        let first_vr = self.next_vr();
        for i in 1..=n {
            self.real(f(i));
        }
        RealBlock {
            first,
            len: n,
            first_vr,
        }
    }
    /// Add an Integer.
    pub fn integer(&mut self, var: Var) -> IntegerVar {
        let (slot, vr) = self.push(var, BaseType::Integer);
        IntegerVar { slot, vr }
    }
    /// Add a Boolean.
    pub fn boolean(&mut self, var: Var) -> BooleanVar {
        let (slot, vr) = self.push(var, BaseType::Boolean);
        BooleanVar { slot, vr }
    }
    /// Add a String.
    pub fn string(&mut self, var: Var) -> StringVar {
        let (slot, vr) = self.push(var, BaseType::String);
        StringVar { slot, vr }
    }

    /// Finish: check the table against the FMI rules and compute the GUID.
    ///
    /// # Panics
    /// On a table that breaks an FMI rule (a programming error in the FMU crate, caught by its
    /// tests): duplicate names, illegal causality/variability/initial, missing or forbidden
    /// start, unknown unit.
    pub fn build(self) -> Interface {
        let mut variables = self.variables;
        for v in &mut variables {
            if let Err(e) = check_variable(v) {
                panic!("variable `{}`: {e}", v.name);
            }
            if v.effective_initial() == Some(Initial::Calculated) {
                v.start.clear();
            }
        }
        let mut names: Vec<&str> = variables.iter().map(|v| v.name.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            panic!("duplicate variable name `{}`", w[0]);
        }
        let mut start_values = Values::default();
        for v in &variables {
            match &v.start {
                Start::Real(x) => start_values.real.push(x.unwrap_or(0.0)),
                Start::Integer(x) => start_values.integer.push(x.unwrap_or(0)),
                Start::Boolean(x) => start_values.boolean.push(x.unwrap_or(false)),
                Start::String(x) => start_values.string.push(x.clone().unwrap_or_default()),
            }
        }
        let guid = table_guid(&self.model_identifier, &variables, &self.identity);
        Interface {
            model_identifier: self.model_identifier,
            description: self.description,
            variables,
            default_experiment: self.default_experiment,
            documentation: self.documentation,
            guid,
            start_values,
        }
    }
}

/// The FMI 2.0 rules of §2.2.7 for one variable.
fn check_variable(v: &Variable) -> Result<(), String> {
    use Causality::*;
    use Variability::*;
    let legal = match v.causality {
        Parameter | CalculatedParameter => matches!(v.variability, Fixed | Tunable),
        Input => matches!(v.variability, Discrete | Continuous),
        Output => matches!(v.variability, Constant | Discrete | Continuous),
        Local => true,
        Independent => v.variability == Continuous,
    };
    if !legal {
        return Err(format!(
            "causality {} with variability {} is illegal",
            v.causality.as_str(),
            v.variability.as_str()
        ));
    }
    if v.variability == Continuous && v.start.base_type() != BaseType::Real {
        return Err("only Real variables may be continuous".into());
    }
    if let Some(i) = v.initial {
        let ok = match (v.causality, v.variability) {
            (Input, _) | (Independent, _) => false,
            (Parameter, _) | (Output, Constant) | (Local, Constant) => i == Initial::Exact,
            (CalculatedParameter, _) | (Local, Fixed | Tunable) => i != Initial::Exact,
            _ => true,
        };
        if !ok {
            return Err(format!("initial={} is not allowed here", i.as_str()));
        }
    }
    let needs_start = matches!(
        v.effective_initial(),
        Some(Initial::Exact | Initial::Approx)
    ) || v.causality == Input;
    if needs_start && !v.start.has_value() {
        return Err("a start value is required".into());
    }
    if v.causality == Independent && v.start.has_value() {
        return Err("the independent variable must not have a start value".into());
    }
    if let Some(u) = &v.unit {
        if v.start.base_type() != BaseType::Real {
            return Err("only Real variables carry a unit".into());
        }
        if known_unit(u).is_none() {
            return Err(format!("unit `{u}` is not in KNOWN_UNITS"));
        }
    }
    if v.name.is_empty() || v.name.contains(['\n', '\r', '\t']) {
        return Err("empty name or control character in name".into());
    }
    Ok(())
}

/// GUID of a table: SHA-256 over a canonical text of every variable, as `{8-4-4-4-12}`.
fn table_guid(model_identifier: &str, variables: &[Variable], identity: &str) -> String {
    let mut h = Sha256::new();
    h.update(model_identifier.as_bytes());
    if !identity.is_empty() {
        h.update(b"\nidentity ");
        h.update(identity.as_bytes());
    }
    for v in variables {
        let line = format!(
            "\n{}|{}|{}|{}|{:?}|{:?}|{:?}|{:?}",
            v.name,
            v.value_reference,
            v.causality.as_str(),
            v.variability.as_str(),
            v.effective_initial(),
            v.start,
            v.unit,
            v.dependencies
        );
        h.update(line.as_bytes());
        if let Some(e) = &v.enumeration {
            h.update(format!("|enumeration {e:?}").as_bytes());
        }
    }
    let d = h.finalize();
    let hex: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> InterfaceBuilder {
        let mut b = InterfaceBuilder::new("Small", "test");
        b.reals(2, |i| Var::real_input(format!("u[{i}]"), 0.0).unit("rad"));
        b.real(Var::real_output("y").unit("rad/s"));
        b.real(Var::real_parameter("k", 2.0));
        b
    }

    #[test]
    fn value_references_are_dense_and_slots_per_type() {
        let mut b = small();
        let s = b.string(Var::string_parameter("mode", "a"));
        let i = InterfaceBuilder::build(b);
        assert_eq!(i.variables.len(), 5);
        for (k, v) in i.variables.iter().enumerate() {
            assert_eq!(v.value_reference as usize, k);
        }
        assert_eq!(s.slot, 0);
        assert_eq!(s.vr, 4);
        assert_eq!(i.start_values().real, vec![0.0, 0.0, 0.0, 2.0]);
    }

    #[test]
    fn guid_changes_with_the_table() {
        let a = small().build();
        let mut b = small();
        b.real(Var::real_output("z"));
        let b = b.build();
        let mut c = InterfaceBuilder::new("Small", "test");
        c.reals(2, |i| Var::real_input(format!("u[{i}]"), 0.0).unit("rad"));
        c.real(Var::real_output("y").unit("rad/s"));
        c.real(Var::real_parameter("k", 3.0)); // a different start value
        let c = c.build();
        assert_ne!(a.guid(), b.guid());
        assert_ne!(a.guid(), c.guid());
        assert_eq!(a.guid(), small().build().guid());
        assert_eq!(a.guid().len(), 38);
        // The same table with resource data of its own: another GUID, the same for the same data.
        let with = |data: &str| {
            let mut b = small();
            b.identity(data);
            b.build().guid().to_owned()
        };
        assert_ne!(with("robot panda"), a.guid());
        assert_ne!(with("robot panda"), with("robot ur5"));
        assert_eq!(with("robot panda"), with("robot panda"));
        assert_eq!(with(""), a.guid(), "no data: the table's GUID");
    }

    #[test]
    #[should_panic(expected = "duplicate variable name")]
    fn duplicate_names_are_refused() {
        let mut b = small();
        b.real(Var::real_output("y"));
        b.build();
    }

    #[test]
    #[should_panic(expected = "not in KNOWN_UNITS")]
    fn unknown_units_are_refused() {
        let mut b = small();
        b.real(Var::real_output("w").unit("furlong"));
        b.build();
    }

    #[test]
    #[should_panic(expected = "only Real variables may be continuous")]
    fn continuous_integer_is_refused() {
        let mut b = small();
        let mut v = Var::integer_output("n");
        v.0.variability = Variability::Continuous;
        b.integer(v);
        b.build();
    }

    #[test]
    fn settable_rules() {
        use crate::State;
        let i = small().build();
        let u = &i.variables[0];
        let y = &i.variables[2];
        let k = &i.variables[3];
        assert!(u.settable_in(State::Instantiated).is_ok());
        assert!(u.settable_in(State::StepComplete).is_ok());
        assert!(y.settable_in(State::InitializationMode).is_err());
        assert!(k.settable_in(State::InitializationMode).is_ok());
        let e = k.settable_in(State::StepComplete).unwrap_err();
        assert!(e.contains("`k`"), "{e}");
        assert!(u.settable_in(State::Terminated).is_err());
    }
}
