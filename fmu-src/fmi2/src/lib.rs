//! qddot's FMI 2.0 Co-Simulation export layer.
//!
//! The only crate on the export side with `unsafe`. An FMU crate:
//! 1. declares its variables once with an [`InterfaceBuilder`] (name, causality, variability,
//!    initial, start, unit, description) and gets typed handles;
//! 2. implements the safe [`Model`] trait (initialize from parameters, step, read/write the
//!    [`Values`] store through the handles);
//! 3. calls [`export_fmu!`] once, which emits all 34 common + Co-Simulation functions as
//!    one-line shells over [`export`], each inside `catch_unwind`.
//!
//! The layer then owns everything FMI: the state machine ([`state::TABLE`]), value-reference
//! and type checks, start values and `fmi2Reset`, the logger (`"%s"` format, copied instance
//! name, the master's `componentEnvironment`), the resource URI, the GUID (a hash of the
//! variables table, checked at instantiation), FMU state get/set/serialise (by value, with a
//! checksum), and the rendered `modelDescription.xml` ([`xml::render`]).
//!
//! Strict where the standard gives a status (unknown or wrong-type value reference, a step
//! past stopTime, a `currentCommunicationPoint` off the FMU's time by more than a relative
//! 1e-9, h ≤ 0 or non-finite, NULL arrays with n > 0, NULL instance → `fmi2Error`;
//! `fmi2FreeInstance(NULL)` is a no-op); lenient where real masters break the table (see
//! [`state`]).

pub mod doc;
pub mod export;
/// The FMI 2.0 C interface: the project's one declaration, in the `fmi2-api` crate.
pub use fmi2_api as ffi;
pub mod instance;
pub mod logger;
pub mod model;
pub mod naming;
pub mod saved;
pub mod state;
pub mod uri;
pub mod variables;
pub mod xml;

pub use instance::Instance;
pub use model::{Cache, Context, Level, Log, Model, ModelError, NoLog, Severity, StepOutcome};
pub use state::State;
pub use variables::{
    BooleanVar, Causality, EnumType, Initial, IntegerVar, Interface, InterfaceBuilder, RealBlock,
    RealVar, StringVar, Values, Var, Variability,
};

/// Compare the committed `modelDescription/<id>.xml` with a fresh rendering of `interface`.
///
/// With the environment variable `QDDOT_BLESS=1` the file is (re)written instead. Meant for
/// one test per FMU crate; the error names the command that regenerates the file.
pub fn check_model_description(
    interface: &Interface,
    path: &std::path::Path,
) -> Result<(), String> {
    let fresh = xml::render(interface);
    if std::env::var("QDDOT_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(path, &fresh)
            .map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        return Ok(());
    }
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    if committed == fresh {
        Ok(())
    } else {
        Err(format!(
            "{} is stale (or missing): the variables table changed. Regenerate it with\n    \
             QDDOT_BLESS=1 cargo test --workspace model_description\nand commit the result.",
            path.display()
        ))
    }
}

#[cfg(test)]
mod tests;
