//! The tests' side of the FMI logger: every message an FMU sends is recorded, per instance,
//! with the `componentEnvironment`, instance name, status, category and format it came with.
//!
//! Each [`LogHandle`] owns a distinct `componentEnvironment` (the address of a small heap
//! allocation); the C shim (`logger_shim.c`) hands every call to [`sink`], which finds the
//! handle's records by that address. A message with an environment nobody registered (NULL, or
//! a pointer the FMU made up) is kept in [`orphans`] instead of being dereferenced, so a wrong
//! `componentEnvironment` fails a test rather than crashing it.

use crate::ffi::*;
use std::collections::HashMap;
use std::ffi::{CStr, c_char, c_int, c_long, c_void};
use std::sync::{Arc, Mutex, MutexGuard, Once, OnceLock};

/// One logger call.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    /// `componentEnvironment` as received.
    pub env: usize,
    /// `instanceName` as received (`None` for NULL).
    pub instance: Option<String>,
    /// `status`.
    pub status: fmi2Status,
    /// `category` (`None` for NULL).
    pub category: Option<String>,
    /// The `message` argument, i.e. the printf format (`None` for NULL).
    pub format: Option<String>,
    /// The format was exactly `"%s"` and `text` is its one variadic argument.
    pub format_is_percent_s: bool,
    /// The message text (the variadic argument for `"%s"`; otherwise the raw format).
    pub text: String,
    /// The address of the `instanceName` pointer (to check the FMU passes its own copy).
    pub instance_ptr: usize,
}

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
    fn push(&self, r: LogRecord) {
        lock(&self.records).push(r);
    }
}

fn registry() -> &'static Mutex<HashMap<usize, Arc<LogSink>>> {
    static R: OnceLock<Mutex<HashMap<usize, Arc<LogSink>>>> = OnceLock::new();
    R.get_or_init(|| Mutex::new(HashMap::new()))
}

fn orphan_sink() -> &'static LogSink {
    static O: OnceLock<LogSink> = OnceLock::new();
    O.get_or_init(LogSink::default)
}

/// Messages whose `componentEnvironment` matched no live [`LogHandle`].
pub fn orphans() -> Vec<LogRecord> {
    orphan_sink().records()
}

/// # Safety
/// `p` is NULL or a NUL-terminated string.
unsafe fn opt_str(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

/// Called by the C shim for every logger call. Never panics (it runs inside an FMU's call).
extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
    format_is_percent_s: c_int,
) {
    // SAFETY: the FMI logger contract: every string argument is NULL or NUL-terminated, alive
    // for the duration of this call (the shim forwards them unchanged).
    let (instance_s, category, format_s, text_s) = unsafe {
        (
            opt_str(instance),
            opt_str(category),
            opt_str(format),
            opt_str(text),
        )
    };
    let rec = LogRecord {
        env: env as usize,
        instance: instance_s,
        status,
        category,
        format: format_s,
        format_is_percent_s: format_is_percent_s != 0,
        text: text_s.unwrap_or_default(),
        instance_ptr: instance as usize,
    };
    let target = lock(registry()).get(&(env as usize)).cloned();
    match target {
        Some(s) => s.push(rec),
        None => orphan_sink().push(rec),
    }
}

unsafe extern "C" {
    fn qddot_tests_set_sink(
        sink: extern "C" fn(
            *mut c_void,
            *const c_char,
            c_int,
            *const c_char,
            *const c_char,
            *const c_char,
            c_int,
        ),
    );
    fn qddot_tests_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn qddot_tests_poison_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn qddot_tests_poison_count() -> c_long;
}

fn install() {
    static ONCE: Once = Once::new();
    // SAFETY: sets a function pointer read by the shim; done once, before any logger pointer is
    // handed out (every handout goes through this Once, which orders it before the FMU's calls).
    ONCE.call_once(|| unsafe { qddot_tests_set_sink(sink) });
}

/// The recording logger (the C shim).
pub fn logger() -> fmi2CallbackLogger {
    install();
    Some(qddot_tests_logger)
}

/// A logger that only counts its calls: see [`poison_calls`].
pub fn poison_logger() -> fmi2CallbackLogger {
    Some(qddot_tests_poison_logger)
}

/// How often [`poison_logger`] was called, process-wide.
pub fn poison_calls() -> c_long {
    // SAFETY: reads a counter.
    unsafe { qddot_tests_poison_count() }
}

/// A registered `componentEnvironment` and its records; unregistered on drop.
#[derive(Debug)]
pub struct LogHandle {
    token: Box<u64>,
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
        install();
        let token = Box::new(0x5144_444f_545f_454e_u64);
        let sink = Arc::new(LogSink::default());
        lock(registry()).insert(&*token as *const u64 as usize, sink.clone());
        LogHandle { token, sink }
    }
    /// The `componentEnvironment` to pass.
    pub fn env(&self) -> fmi2ComponentEnvironment {
        &*self.token as *const u64 as *mut c_void
    }
    /// The callbacks struct: this environment, the recording logger, `calloc`-like memory
    /// callbacks left NULL (the FMUs declare `canNotUseMemoryManagementFunctions`), no
    /// `stepFinished`.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: logger(),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self.env(),
        }
    }
}

impl Drop for LogHandle {
    fn drop(&mut self) {
        lock(registry()).remove(&(&*self.token as *const u64 as usize));
    }
}
