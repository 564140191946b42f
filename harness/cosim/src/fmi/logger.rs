//! The master's side of the FMI logger: `fmi2CallbackFunctions` whose logger routes every
//! message, by its `componentEnvironment`, to the handler registered for it.
//!
//! The variadic logger itself is the C shim `logger_shim.c` (it formats the message with
//! `vsnprintf`); it hands each call, with the environment pointer untouched, to [`sink`], which
//! looks the pointer up among the live [`LogEnvironment`]s. The pointer is never dereferenced:
//! a message with an environment nobody registered (NULL, or a pointer an FMU made up) is kept
//! among the [`orphans`] and logged as a warning, so a wrong `componentEnvironment` is reported
//! instead of crashing the master.

use std::collections::HashMap;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::sync::{Arc, Mutex, MutexGuard, Once, OnceLock};

use fmi2_api::{
    fmi2CallbackFunctions, fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, status_name,
};

/// One logger call, as received.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    /// `componentEnvironment` (its address).
    pub env: usize,
    /// `instanceName` (`None` for NULL).
    pub instance: Option<String>,
    /// The address of the `instanceName` string (to check that an FMU passes its own copy).
    pub instance_ptr: usize,
    /// `status`.
    pub status: fmi2Status,
    /// `category` (`None` for NULL).
    pub category: Option<String>,
    /// The `message` argument, i.e. the printf format (`None` for NULL).
    pub format: Option<String>,
    /// The message formatted with its arguments.
    pub text: String,
}

impl LogRecord {
    /// Whether the FMU sent the message as format `"%s"` plus the text (so that a `%` in the
    /// text is never interpreted).
    pub fn format_is_percent_s(&self) -> bool {
        self.format.as_deref() == Some("%s")
    }
}

type Handler = Arc<dyn Fn(&LogRecord) + Send + Sync>;

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn registry() -> &'static Mutex<HashMap<usize, Handler>> {
    static R: OnceLock<Mutex<HashMap<usize, Handler>>> = OnceLock::new();
    R.get_or_init(|| Mutex::new(HashMap::new()))
}

/// Orphan records kept (the oldest are dropped beyond this).
const ORPHANS_KEPT: usize = 1000;

fn orphan_list() -> &'static Mutex<Vec<LogRecord>> {
    static O: OnceLock<Mutex<Vec<LogRecord>>> = OnceLock::new();
    O.get_or_init(|| Mutex::new(Vec::new()))
}

/// Messages whose `componentEnvironment` matched no live [`LogEnvironment`] (the last 1000).
pub fn orphans() -> Vec<LogRecord> {
    lock(orphan_list()).clone()
}

/// # Safety
/// `p` is NULL or a NUL-terminated string alive for the duration of the call.
unsafe fn opt_str(p: *const c_char) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: NUL-terminated by the caller's contract.
        Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }
}

/// Called by the C shim for every logger call, inside the FMU's call: never unwinds.
extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    format: *const c_char,
    text: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the FMI logger contract: every string argument is NULL or NUL-terminated and
        // alive during this call (the shim forwards the FMU's pointers, and its own buffer).
        let (instance_s, category, format, text) = unsafe {
            (
                opt_str(instance),
                opt_str(category),
                opt_str(format),
                opt_str(text),
            )
        };
        let record = LogRecord {
            env: env as usize,
            instance: instance_s,
            instance_ptr: instance as usize,
            status,
            category,
            format,
            text: text.unwrap_or_default(),
        };
        let handler = lock(registry()).get(&record.env).cloned();
        match handler {
            Some(h) => h(&record),
            None => {
                log::warn!(
                    target: "fmu",
                    "[{}] [{}] {} ({}, sent with a componentEnvironment no instance was given)",
                    record.instance.as_deref().unwrap_or("?"),
                    record.category.as_deref().unwrap_or(""),
                    record.text,
                    status_name(status).unwrap_or("invalid status"),
                );
                let mut list = lock(orphan_list());
                if list.len() >= ORPHANS_KEPT {
                    list.remove(0);
                }
                list.push(record);
            }
        }
    });
}

type SinkFn =
    extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char, *const c_char);

unsafe extern "C" {
    fn cosim_fmi2_set_sink(sink: SinkFn);
    fn cosim_fmi2_logger(
        env: fmi2ComponentEnvironment,
        instance: *const c_char,
        status: fmi2Status,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    fn cosim_fmi2_allocate_memory(nobj: usize, size: usize) -> *mut c_void;
    fn cosim_fmi2_free_memory(obj: *mut c_void);
}

/// The variadic logger (the C shim), its sink installed.
pub fn logger() -> fmi2CallbackLogger {
    static ONCE: Once = Once::new();
    // SAFETY: sets the function pointer the shim reads; done once, before any logger pointer
    // is handed out (every handout goes through this Once, which orders it before the FMU's
    // calls).
    ONCE.call_once(|| unsafe { cosim_fmi2_set_sink(sink) });
    Some(cosim_fmi2_logger)
}

/// A registered `componentEnvironment` (the address of a small allocation of its own) and the
/// handler its messages go to; unregistered on drop. Keep it alive as long as the FMU
/// instance it was given to.
pub struct LogEnvironment {
    token: Box<u64>,
}

impl std::fmt::Debug for LogEnvironment {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LogEnvironment")
            .field("env", &self.env())
            .finish()
    }
}

impl LogEnvironment {
    /// A fresh environment whose messages go to `handler` (called inside the FMU's call, on
    /// the FMU's thread; it must not call the FMU).
    pub fn new(handler: impl Fn(&LogRecord) + Send + Sync + 'static) -> Self {
        let token = Box::new(0x434f_5349_4d5f_454e_u64);
        let env = &*token as *const u64 as usize;
        lock(registry()).insert(env, Arc::new(handler));
        Self { token }
    }

    /// The `componentEnvironment` to pass.
    pub fn env(&self) -> fmi2ComponentEnvironment {
        &*self.token as *const u64 as *mut c_void
    }

    /// The callbacks struct: this environment, the routing logger, `calloc`/`free` memory
    /// callbacks, no `stepFinished`.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: logger(),
            allocateMemory: Some(cosim_fmi2_allocate_memory),
            freeMemory: Some(cosim_fmi2_free_memory),
            stepFinished: None,
            componentEnvironment: self.env(),
        }
    }
}

impl Drop for LogEnvironment {
    fn drop(&mut self) {
        lock(registry()).remove(&(&*self.token as *const u64 as usize));
    }
}
