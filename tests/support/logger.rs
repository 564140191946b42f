//! The tests' side of the FMI logger: every message an FMU sends is recorded, per instance,
//! with the `componentEnvironment`, instance name, status, category and format it came with.
//!
//! Built on the engine's logger (`cosim::fmi::logger`: one C shim for the variadic callback,
//! messages routed by `componentEnvironment`). Each [`LogHandle`] registers a distinct
//! environment; a message with an environment nobody registered (NULL, or a pointer the FMU
//! made up) is kept among the [`orphans`] instead of being dereferenced, so a wrong
//! `componentEnvironment` fails a test rather than crashing it.

use crate::ffi::*;
use std::sync::{Arc, Mutex, MutexGuard};

use cosim::fmi::logger::LogEnvironment;
pub use cosim::fmi::logger::LogRecord;

/// The records of one environment.
#[derive(Debug, Default)]
pub struct LogSink {
    records: Mutex<Vec<LogRecord>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

impl LogSink {
    /// A copy of every record so far.
    pub fn records(&self) -> Vec<LogRecord> {
        lock(&self.records).clone()
    }
    /// The number of records so far.
    pub fn len(&self) -> usize {
        lock(&self.records).len()
    }
    /// Whether nothing was logged.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// The records after the first `n`.
    pub fn since(&self, n: usize) -> Vec<LogRecord> {
        lock(&self.records).iter().skip(n).cloned().collect()
    }
}

/// Messages whose `componentEnvironment` matched no live [`LogHandle`].
pub fn orphans() -> Vec<LogRecord> {
    cosim::fmi::logger::orphans()
}

/// A registered `componentEnvironment` and its records; unregistered on drop.
#[derive(Debug)]
pub struct LogHandle {
    environment: LogEnvironment,
    /// The records.
    pub sink: Arc<LogSink>,
}

impl Default for LogHandle {
    fn default() -> Self {
        Self::new()
    }
}

impl LogHandle {
    /// A fresh environment with an empty record list.
    pub fn new() -> Self {
        let sink = Arc::new(LogSink::default());
        let records = sink.clone();
        let environment = LogEnvironment::new(move |r| lock(&records.records).push(r.clone()));
        LogHandle { environment, sink }
    }
    /// The `componentEnvironment` to pass.
    pub fn env(&self) -> fmi2ComponentEnvironment {
        self.environment.env()
    }
    /// The callbacks struct: this environment, the recording logger, the memory callbacks
    /// left NULL (the FMUs declare `canNotUseMemoryManagementFunctions`), no `stepFinished`.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            allocateMemory: None,
            freeMemory: None,
            ..self.environment.callbacks()
        }
    }
}
