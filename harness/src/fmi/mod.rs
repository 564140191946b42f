//! Importing FMI 2.0 Co-Simulation FMUs.
//!
//! [`Fmu`] unpacks an `.fmu`, parses its modelDescription.xml and resolves the 34 common and
//! Co-Simulation functions; [`FmuInstance`] is one `fmi2Component` and implements
//! [`crate::Slave`]. All `unsafe` code of the harness lives in the private `import` module.

#[allow(unsafe_code)]
mod import;

pub use import::{FMI2_CS_SYMBOLS, FmiError, Fmu, FmuInstance, LoadError};
