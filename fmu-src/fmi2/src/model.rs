//! The safe side: the [`Model`] trait an FMU crate implements, and what it is handed.

use crate::variables::{Interface, Values};
use serde::{Serialize, de::DeserializeOwned};
use std::path::PathBuf;

/// How bad a model error is; maps onto `fmi2Warning`, `fmi2Discard`, `fmi2Error`, `fmi2Fatal`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// `fmi2Warning`: the call did its work; something is worth telling.
    Warning,
    /// `fmi2Discard`: the step was not completed (the model asks to stop).
    Discard,
    /// `fmi2Error`: the call failed; the instance may be reset or restored.
    Error,
    /// `fmi2Fatal`: the instance is unusable.
    Fatal,
}

/// An error from model code, with the message the layer logs.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ModelError {
    /// How bad.
    pub severity: Severity,
    /// What went wrong, saying which variable or parameter and why.
    pub message: String,
}

impl ModelError {
    /// An `fmi2Error` with this message.
    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            severity: Severity::Error,
            message: message.into(),
        }
    }
    /// An `fmi2Discard` with this message.
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            severity: Severity::Discard,
            message: message.into(),
        }
    }
}

/// Message levels a model may log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Level {
    /// Informational (category `logEvents`, shown only with debug logging on).
    Info,
    /// A warning (category `logStatusWarning`, always shown).
    Warning,
    /// An error (category `logStatusError`, always shown).
    Error,
}

/// Where a model sends messages; the layer forwards them to the master's logger.
pub trait Log {
    /// Send one message.
    fn log(&mut self, level: Level, message: &str);
    /// Whether info messages would be shown (lets a model skip formatting them).
    fn info_enabled(&self) -> bool;
}

/// A [`Log`] that drops everything (for in-process use of a model).
#[derive(Debug, Default)]
pub struct NoLog;
impl Log for NoLog {
    fn log(&mut self, _: Level, _: &str) {}
    fn info_enabled(&self) -> bool {
        false
    }
}

/// What the master told `fmi2Instantiate` that a model may need.
#[derive(Clone, Debug, Default)]
pub struct Context {
    /// The instance name (copied).
    pub instance_name: String,
    /// The decoded `fmuResourceLocation`, if one was given and could be decoded.
    pub resource_dir: Option<PathBuf>,
}

/// What `do_step` reports when it did not fail.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepOutcome {
    /// Step completed.
    Completed,
    /// Step completed, with warnings logged (`fmi2Warning`).
    CompletedWithWarning,
}

/// An FMU's model, in safe Rust. The layer owns the [`Values`] store, checks every value
/// reference, type and call order against the variables table, and calls these methods only
/// in legal states. A model therefore deals only with its physics.
///
/// The whole model is serialised by value for `fmi2GetFMUstate`/`fmi2SerializeFMUstate`, so it
/// must be `Serialize + DeserializeOwned` and hold no pointers.
pub trait Model: Sized + Serialize + DeserializeOwned + 'static {
    /// The variables table and metadata of an instance made with `ctx`, checked against the
    /// GUID the master passes to `fmi2Instantiate`. An FMU whose table depends on its
    /// resources (the robot it was packed for) reads them here; build each distinct table
    /// once and keep it for the process (`&'static`).
    ///
    /// # Errors
    /// Resources that cannot be read: `fmi2Instantiate` then returns NULL, logging the message.
    fn interface(ctx: &Context) -> Result<&'static Interface, ModelError>;

    /// A fresh model for `fmi2Instantiate` and `fmi2Reset` (cheap: real set-up happens in
    /// [`Model::initialize`], once parameters are known).
    fn instantiate(ctx: &Context) -> Result<Self, ModelError>;

    /// Read the parameters and start values from `values`, validate them (saying which and
    /// why when one is out of range), set up the model at `start_time`, and write the initial
    /// outputs and calculated parameters into `values`. Called at `fmi2ExitInitializationMode`,
    /// and when a variable is read during initialization after something was set.
    fn initialize(
        &mut self,
        values: &mut Values,
        start_time: f64,
        log: &mut dyn Log,
    ) -> Result<(), ModelError>;

    /// Advance from `t` to `t + h` with the inputs in `values`, then write the outputs.
    /// Must not allocate on the success path.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError>;

    /// `fmi2Terminate`: the last chance to finish work (e.g. write a result file); the
    /// outputs stay readable afterwards (default: nothing to do).
    fn terminate(&mut self, _values: &mut Values, _log: &mut dyn Log) -> Result<(), ModelError> {
        Ok(())
    }

    /// A tunable parameter was set between steps (default: nothing to do).
    fn parameters_changed(
        &mut self,
        _values: &mut Values,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        Ok(())
    }
}

/// The interfaces (or any per-resources data) a process has built, each once, keyed by the
/// resource text they were built from: what [`Model::interface`] returns as `&'static` for an
/// FMU whose table depends on its resources. Entries live for the process (a handful of
/// robots per process at most).
pub struct Cache<T: 'static> {
    entries: std::sync::Mutex<Vec<(String, &'static T)>>,
}

impl<T: 'static> Cache<T> {
    /// An empty cache (for a `static`).
    pub const fn new() -> Self {
        Self {
            entries: std::sync::Mutex::new(Vec::new()),
        }
    }

    /// The entry built from `key`, building it with `build` the first time.
    ///
    /// # Errors
    /// `build`'s error (nothing is cached then).
    pub fn get_or_try_insert<E>(
        &self,
        key: &str,
        build: impl FnOnce() -> Result<T, E>,
    ) -> Result<&'static T, E> {
        let mut entries = self
            .entries
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, v)) = entries.iter().find(|(k, _)| k == key) {
            return Ok(v);
        }
        let v: &'static T = Box::leak(Box::new(build()?));
        entries.push((key.to_owned(), v));
        Ok(v)
    }
}

impl<T: 'static> Default for Cache<T> {
    fn default() -> Self {
        Self::new()
    }
}
