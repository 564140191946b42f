//! The FMI 2.0 C interface: the project's one declaration (`fmi2-api`), which `tests/abi.rs`
//! checks against the standard's headers as bound by `fmi-sys`.

pub use fmi2_api::*;

/// The C name of a status, for messages (`"<not an fmi2Status>"` for other integers).
pub fn status_name(s: fmi2Status) -> &'static str {
    fmi2_api::status_name(s).unwrap_or("<not an fmi2Status>")
}
