//! Importing FMI 2.0 Co-Simulation FMUs: the engine's only `unsafe` code.
//!
//! [`Fmu`] unpacks an `.fmu`, parses its modelDescription.xml and resolves the 34 common and
//! Co-Simulation functions of the `fmi2-api` table; [`FmuInstance`] is one `fmi2Component` and
//! implements [`crate::Slave`]. [`logger`] is the master's side of the FMI logger (a C shim for
//! the variadic callback, messages routed by `componentEnvironment`), usable by any importer
//! of this process (the end-to-end tests use it too).

#[allow(unsafe_code)]
mod import;
#[allow(unsafe_code)]
pub mod logger;

pub use fmi2_api::FUNCTION_NAMES;
pub use import::{FmiError, Fmu, FmuInstance, LoadError};
