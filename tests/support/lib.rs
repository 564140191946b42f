//! Shared helpers for the end-to-end tests in `tests/`: they drive the three FMUs through their
//! built shared libraries (`target/release/lib{plant,estimator,trajectory}_fmu.so`, loaded with
//! libloading, never linked), exactly as a C master would.
//!
//! - [`ffi`]: the FMI 2.0 C interface (the project's one declaration, `fmi2-api`);
//! - [`logger`]: the recording logger (on the engine's logger, `cosim::fmi::logger`);
//! - [`md`]: the committed modelDescriptions (read with the engine's reader), where every
//!   expectation about variables comes from;
//! - [`fmu`]: loading a library and calling its 34 functions, counted per thread and in total;
//! - [`instance`]: an owned instance with safe wrappers and drivers into each reachable state;
//! - [`coupled`]: the trajectory → plant → estimator loop;
//! - [`signals`]: deterministic inputs and bit traces of the outputs;
//! - [`child`]: running one test in a child process (environment, watchdog, second process).
//!
//! If a library is missing, the first use panics with the command that builds it:
//! `cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu`.

pub mod child;
pub mod coupled;
pub mod ffi;
pub mod fmu;
pub mod instance;
pub mod logger;
pub mod md;
pub mod signals;

pub use fmu::{Fmu, Kind, fmu, thread_calls, total_calls};
pub use instance::{Instance, Phase, cstr};
pub use md::{ACCESS_TYPES, BaseType, Causality, Lookup, ModelDescription, Rules};

/// Check one logger record against what the standard and the layer promise: the master's
/// `componentEnvironment` handed back unchanged, the instance name given to `fmi2Instantiate`,
/// the format exactly `"%s"` (so that a `%` in a message is never interpreted), a category named
/// in `<LogCategories>`, a status from fmi2OK to fmi2Fatal, and a non-empty text.
pub fn check_record(r: &logger::LogRecord, env: usize, name: &str, md: &ModelDescription) {
    assert_eq!(r.env, env, "componentEnvironment not passed back: {r:?}");
    assert_eq!(r.instance.as_deref(), Some(name), "instance name: {r:?}");
    assert!(
        r.format_is_percent_s(),
        "the message must go out as format \"%s\" plus the text: {r:?}"
    );
    match &r.category {
        Some(c) => assert!(
            md.log_categories.contains(c),
            "category {c} is not in <LogCategories> {:?}",
            md.log_categories
        ),
        None => panic!("NULL category although <LogCategories> is declared: {r:?}"),
    }
    assert!(
        (ffi::fmi2OK..=ffi::fmi2Fatal).contains(&r.status),
        "logger status {}: {r:?}",
        r.status
    );
    assert!(!r.text.is_empty(), "empty log message: {r:?}");
}
