//! `Instance<M>`: one FMU instance: the state machine, the argument checks and the
//! [`Values`] store around a [`Model`]. Everything here is safe Rust on Rust slices; the
//! `export` module turns C pointers into those slices.

use crate::ffi::*;
use crate::logger::{Category, Logger, ModelLog};
use crate::model::{Context, Model, ModelError, Severity, StepOutcome};
use crate::state::{Func, State, allowed};
use crate::variables::{BaseType, Causality, Interface, Values, Variable};
use serde::{Deserialize, Serialize};
use std::ffi::CString;

/// Relative tolerance of time comparisons (communication points, stop time).
pub const TIME_TOLERANCE: f64 = 1e-9;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TIME_TOLERANCE * a.abs().max(b.abs()).max(1.0)
}

/// The part of an instance that an FMU state captures, serialised by value.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Snapshot<M> {
    state: State,
    setup_done: bool,
    start_time: f64,
    stop_time: Option<f64>,
    time: f64,
    initialized: bool,
    init_dirty: bool,
    terminate_requested: bool,
    values: Values,
    model: M,
}

/// One instance of the FMU whose model is `M`.
pub struct Instance<M: Model> {
    interface: &'static Interface,
    /// What `fmi2Instantiate` was told.
    pub ctx: Context,
    /// The master's logger.
    pub logger: Logger,
    snap: Snapshot<M>,
    string_out: Vec<CString>,
    force_panic: bool,
}

/// Status of a call, before it is turned into an `fmi2Status`.
pub type CallResult = Result<fmi2Status, ModelError>;

fn err(msg: impl Into<String>) -> ModelError {
    ModelError::error(msg)
}

impl<M: Model> Instance<M> {
    /// The instance's variables table.
    pub fn interface(&self) -> &'static Interface {
        self.interface
    }

    /// `fmi2Instantiate` after the C arguments were checked and copied, with the instance's
    /// variables table ([`Model::interface`]).
    pub fn new(
        ctx: Context,
        logger: Logger,
        interface: &'static Interface,
    ) -> Result<Self, ModelError> {
        let model = M::instantiate(&ctx)?;
        let force_panic = std::env::var("QDDOT_FORCE_PANIC").is_ok_and(|v| v == ctx.instance_name);
        Ok(Instance {
            interface,
            ctx,
            logger,
            snap: Snapshot {
                state: State::Instantiated,
                setup_done: false,
                start_time: 0.0,
                stop_time: None,
                time: 0.0,
                initialized: false,
                init_dirty: true,
                terminate_requested: false,
                values: interface.start_values().clone(),
                model,
            },
            string_out: Vec::new(),
            force_panic,
        })
    }

    /// The current state.
    pub fn state(&self) -> State {
        self.snap.state
    }
    /// The current simulation time.
    pub fn time(&self) -> f64 {
        self.snap.time
    }
    /// The values store (read-only).
    pub fn values(&self) -> &Values {
        &self.snap.values
    }
    /// The model (read-only).
    pub fn model(&self) -> &M {
        &self.snap.model
    }

    /// Turn a call's result into a status, logging and moving the state machine: an error
    /// moves to `Error`, a fatal error to `Fatal` (the "worst status wins" rule).
    pub fn finish(&mut self, func: &str, r: CallResult) -> fmi2Status {
        match r {
            Ok(s) => {
                if self.logger.enabled(Category::Calls) {
                    self.logger
                        .emit(fmi2OK, Category::Calls, &format!("{func}: status {s}"));
                }
                s
            }
            Err(e) => {
                let (status, cat) = match e.severity {
                    Severity::Warning => (fmi2Warning, Category::StatusWarning),
                    Severity::Discard => (fmi2Discard, Category::StatusDiscard),
                    Severity::Error => (fmi2Error, Category::StatusError),
                    Severity::Fatal => (fmi2Fatal, Category::StatusFatal),
                };
                // The message names the function once (some are written with its name).
                let text =
                    if e.message.starts_with(func) && e.message[func.len()..].starts_with(": ") {
                        e.message.clone()
                    } else {
                        format!("{func}: {}", e.message)
                    };
                self.logger.emit(status, cat, &text);
                match e.severity {
                    Severity::Error => self.snap.state = State::Error,
                    Severity::Fatal => self.snap.state = State::Fatal,
                    _ => {}
                }
                status
            }
        }
    }

    fn check(&self, func: Func, name: &str) -> Result<(), ModelError> {
        if allowed(func, self.snap.state) {
            Ok(())
        } else {
            Err(err(format!(
                "illegal call sequence: {name} is not allowed in state {:?}",
                self.snap.state
            )))
        }
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.check(Func::SetDebugLogging, "fmi2SetDebugLogging")?;
        let mut mask = 0;
        for c in categories {
            mask |= Category::mask_of(c)
                .ok_or_else(|| err(format!("unknown log category `{c}` (see <LogCategories>)")))?;
        }
        self.logger.logging_on = on;
        self.logger.categories = if categories.is_empty() {
            crate::logger::ALL_CATEGORIES
        } else {
            mask
        };
        Ok(fmi2OK)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> CallResult {
        self.check(Func::SetupExperiment, "fmi2SetupExperiment")?;
        if !start.is_finite() {
            return Err(err(format!("startTime must be finite, got {start}")));
        }
        if let Some(stop) = stop
            && (stop.is_nan() || stop < start)
        {
            return Err(err(format!("stopTime {stop} must be ≥ startTime {start}")));
        }
        self.snap.setup_done = true;
        self.snap.start_time = start;
        self.snap.stop_time = stop;
        self.snap.time = start;
        Ok(fmi2OK)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.check(Func::EnterInitializationMode, "fmi2EnterInitializationMode")?;
        if !self.snap.setup_done {
            return Err(err(
                "fmi2SetupExperiment must be called before fmi2EnterInitializationMode",
            ));
        }
        self.snap.state = State::InitializationMode;
        self.snap.init_dirty = true;
        Ok(fmi2OK)
    }

    fn run_initialize(&mut self) -> Result<bool, ModelError> {
        // Parameters that must be finite, checked here by their modelDescription names.
        for v in &self.interface.variables {
            if v.finite_only
                && v.causality == Causality::Parameter
                && v.start.base_type() == BaseType::Real
            {
                let x = self.snap.values.real[v.slot];
                if !x.is_finite() {
                    return Err(err(format!("parameter `{}` = {x} must be finite", v.name)));
                }
            }
        }
        let mut log = ModelLog::new(&self.logger);
        let s = &mut self.snap;
        s.model.initialize(&mut s.values, s.start_time, &mut log)?;
        s.initialized = true;
        s.init_dirty = false;
        Ok(log.warned)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.check(Func::ExitInitializationMode, "fmi2ExitInitializationMode")?;
        let warned = if self.snap.init_dirty || !self.snap.initialized {
            self.run_initialize()?
        } else {
            false
        };
        self.snap.state = State::StepComplete;
        Ok(if warned { fmi2Warning } else { fmi2OK })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> CallResult {
        self.check(Func::Terminate, "fmi2Terminate")?;
        let was = self.snap.state;
        self.snap.state = State::Terminated;
        if was == State::StepComplete || was == State::StepFailed {
            let mut log = ModelLog::new(&self.logger);
            let s = &mut self.snap;
            s.model.terminate(&mut s.values, &mut log)?;
            if log.warned {
                return Ok(fmi2Warning);
            }
        }
        Ok(fmi2OK)
    }

    /// `fmi2Reset`: back to just after `fmi2Instantiate`, start values restored.
    pub fn reset(&mut self) -> CallResult {
        self.check(Func::Reset, "fmi2Reset")?;
        let model = M::instantiate(&self.ctx)?;
        self.snap = Snapshot {
            state: State::Instantiated,
            setup_done: false,
            start_time: 0.0,
            stop_time: None,
            time: 0.0,
            initialized: false,
            init_dirty: true,
            terminate_requested: false,
            values: self.interface.start_values().clone(),
            model,
        };
        self.string_out.clear();
        Ok(fmi2OK)
    }

    fn lookup(&self, vr: u32, ty: BaseType, func: &str) -> Result<&'static Variable, ModelError> {
        let v = self
            .interface
            .variable(vr)
            .ok_or_else(|| err(format!("{func}: unknown value reference {vr}")))?;
        if v.start.base_type() != ty {
            return Err(err(format!(
                "{func}: value reference {vr} (`{}`) is a {}, not a {}",
                v.name,
                v.start.base_type().as_str(),
                ty.as_str()
            )));
        }
        Ok(v)
    }

    fn before_get(&mut self, func: &str) -> Result<bool, ModelError> {
        self.check(Func::GetValue, func)?;
        if self.snap.state == State::InitializationMode && self.snap.init_dirty {
            return self.run_initialize();
        }
        Ok(false)
    }

    fn get_generic<T>(
        &mut self,
        func: &str,
        ty: BaseType,
        vrs: &[u32],
        out: &mut [T],
        read: impl Fn(&Values, usize) -> T,
    ) -> CallResult {
        let warned = self.before_get(func)?;
        for (vr, o) in vrs.iter().zip(out.iter_mut()) {
            let v = self.lookup(*vr, ty, func)?;
            *o = read(&self.snap.values, v.slot);
        }
        Ok(if warned { fmi2Warning } else { fmi2OK })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        self.get_generic("fmi2GetReal", BaseType::Real, vrs, out, |v, s| v.real[s])
    }
    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.get_generic("fmi2GetInteger", BaseType::Integer, vrs, out, |v, s| {
            v.integer[s]
        })
    }
    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [fmi2Boolean]) -> CallResult {
        self.get_generic("fmi2GetBoolean", BaseType::Boolean, vrs, out, |v, s| {
            fmi2Boolean::from(v.boolean[s])
        })
    }
    /// `fmi2GetString`: the returned pointers stay valid until the next call on this instance.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<&[CString], ModelError> {
        self.before_get("fmi2GetString")?;
        self.string_out.clear();
        for vr in vrs {
            let v = self.lookup(*vr, BaseType::String, "fmi2GetString")?;
            let s = crate::logger::to_cstring(&self.snap.values.string[v.slot]);
            self.string_out.push(s);
        }
        Ok(&self.string_out)
    }

    /// Check every element of a set before changing anything (all or nothing).
    fn check_set(&self, func: &str, ty: BaseType, vrs: &[u32]) -> Result<bool, ModelError> {
        self.check(Func::SetValue, func)?;
        let mut tunable = false;
        for vr in vrs {
            let v = self.lookup(*vr, ty, func)?;
            v.settable_in(self.snap.state)
                .map_err(|e| err(format!("{func}: {e}")))?;
            tunable |=
                self.snap.state == State::StepComplete && v.causality == Causality::Parameter;
        }
        Ok(tunable)
    }

    fn after_set(&mut self, tunable: bool) -> CallResult {
        if self.snap.state == State::InitializationMode {
            self.snap.init_dirty = true;
        }
        if tunable {
            let mut log = ModelLog::new(&self.logger);
            let s = &mut self.snap;
            s.model.parameters_changed(&mut s.values, &mut log)?;
        }
        Ok(fmi2OK)
    }

    /// `fmi2SetReal`: all or nothing; a non-finite value for a `finite` variable is refused.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let tunable = self.check_set("fmi2SetReal", BaseType::Real, vrs)?;
        for (vr, x) in vrs.iter().zip(values) {
            let v = &self.interface.variables[*vr as usize];
            if v.finite_only && v.causality == Causality::Input && !x.is_finite() {
                return Err(err(format!(
                    "fmi2SetReal: `{}` must be finite, got {x}; the value is not changed",
                    v.name
                )));
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            let slot = self.interface.variables[*vr as usize].slot;
            self.snap.values.real[slot] = *x;
        }
        self.after_set(tunable)
    }
    /// `fmi2SetInteger`: all or nothing; an Enumeration takes only its items' values.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let tunable = self.check_set("fmi2SetInteger", BaseType::Integer, vrs)?;
        for (vr, x) in vrs.iter().zip(values) {
            let v = &self.interface.variables[*vr as usize];
            if let Some(e) = &v.enumeration
                && e.item(*x).is_none()
            {
                return Err(err(format!(
                    "fmi2SetInteger: `{}` = {x} is not an item of {} ({}); the value is not changed",
                    v.name,
                    e.name,
                    e.listing()
                )));
            }
        }
        for (vr, x) in vrs.iter().zip(values) {
            let slot = self.interface.variables[*vr as usize].slot;
            self.snap.values.integer[slot] = *x;
        }
        self.after_set(tunable)
    }
    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> CallResult {
        let tunable = self.check_set("fmi2SetBoolean", BaseType::Boolean, vrs)?;
        for (vr, x) in vrs.iter().zip(values) {
            let slot = self.interface.variables[*vr as usize].slot;
            self.snap.values.boolean[slot] = *x != fmi2False;
        }
        self.after_set(tunable)
    }
    /// `fmi2SetString` (values already copied from C).
    pub fn set_string(&mut self, vrs: &[u32], values: &[String]) -> CallResult {
        let tunable = self.check_set("fmi2SetString", BaseType::String, vrs)?;
        for (vr, x) in vrs.iter().zip(values) {
            let slot = self.interface.variables[*vr as usize].slot;
            x.clone_into(&mut self.snap.values.string[slot]);
        }
        self.after_set(tunable)
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        self.check(Func::DoStep, "fmi2DoStep")?;
        if !t.is_finite() || !h.is_finite() {
            return Err(err(format!(
                "currentCommunicationPoint ({t}) and communicationStepSize ({h}) must be finite"
            )));
        }
        if h <= 0.0 {
            return Err(err(format!("communicationStepSize must be > 0, got {h}")));
        }
        if !close(t, self.snap.time) {
            return Err(err(format!(
                "expected currentCommunicationPoint = {} but was {t}",
                self.snap.time
            )));
        }
        if let Some(stop) = self.snap.stop_time
            && t + h > stop
            && !close(t + h, stop)
        {
            return Err(err(format!(
                "a step from {t} by {h} ends past stopTime = {stop}"
            )));
        }
        if self.force_panic {
            panic!(
                "forced panic inside model code (QDDOT_FORCE_PANIC={})",
                self.ctx.instance_name
            );
        }
        let mut log = ModelLog::new(&self.logger);
        let s = &mut self.snap;
        match s.model.do_step(&mut s.values, t, h, &mut log) {
            Ok(outcome) => {
                s.time = t + h;
                let warned = log.warned || outcome == StepOutcome::CompletedWithWarning;
                Ok(if warned { fmi2Warning } else { fmi2OK })
            }
            Err(e) if e.severity == Severity::Discard => {
                s.state = State::StepFailed;
                s.terminate_requested = true;
                Err(e)
            }
            Err(e) => Err(e),
        }
    }

    /// A function this FMU does not support (directional derivatives, input derivatives,
    /// output derivatives, cancel step): checked against the table, then refused.
    pub fn unsupported(&mut self, func: Func, name: &str, why: &str) -> CallResult {
        self.check(func, name)?;
        Err(err(format!("{name} is not supported: {why}")))
    }

    /// `fmi2GetStatus` (no asynchronous steps: nothing to report → Discard).
    pub fn get_status(&mut self, kind: fmi2StatusKind, name: &str) -> Result<(), ModelError> {
        self.check(Func::GetStatus, name)?;
        Err(ModelError::discard(format!(
            "{name}: status kind {kind} is not provided by this FMU"
        )))
    }
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> Result<f64, ModelError> {
        self.check(Func::GetStatus, "fmi2GetRealStatus")?;
        if kind == fmi2LastSuccessfulTime {
            Ok(self.snap.time)
        } else {
            Err(ModelError::discard(format!(
                "fmi2GetRealStatus: status kind {kind} is not provided"
            )))
        }
    }
    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> Result<bool, ModelError> {
        self.check(Func::GetStatus, "fmi2GetBooleanStatus")?;
        if kind == fmi2Terminated {
            Ok(self.snap.terminate_requested)
        } else {
            Err(ModelError::discard(format!(
                "fmi2GetBooleanStatus: status kind {kind} is not provided"
            )))
        }
    }

    /// Serialise the current state by value (what `fmi2GetFMUstate` stores).
    pub fn save(&self, out: &mut Vec<u8>) -> Result<(), ModelError> {
        self.check(Func::GetFmuState, "fmi2GetFMUstate")?;
        crate::saved::encode(self.interface.guid(), &self.snap, out)
    }

    /// Restore a state produced by [`Instance::save`] (of any instance of this FMU).
    pub fn restore(&mut self, bytes: &[u8]) -> CallResult {
        self.check(Func::SetFmuState, "fmi2SetFMUstate")?;
        let snap: Snapshot<M> = crate::saved::decode(self.interface.guid(), bytes)?;
        self.snap = snap;
        self.string_out.clear();
        Ok(fmi2OK)
    }

    /// Check a state function is legal now.
    pub fn check_state_call(&self, func: Func, name: &str) -> Result<(), ModelError> {
        self.check(func, name)
    }
}
