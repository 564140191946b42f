//! The [`Slave`] trait: what the master needs from a co-simulation component.
//!
//! Both the FMU wrapper ([`crate::fmi::FmuInstance`]) and in-process models (tests,
//! benchmarks) implement it, so the master loop is testable without any shared library.
//! The calls mirror FMI 2.0 Co-Simulation (`fmi2SetupExperiment`, `fmi2DoStep`, ...); value
//! references are per base type, as in FMI.

use std::fmt;

use crate::model_description::ScalarVariable;

/// An FMI 2.0 status (`fmi2Status`), or an integer outside the enum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Status {
    /// `fmi2OK`.
    Ok,
    /// `fmi2Warning`.
    Warning,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`.
    Error,
    /// `fmi2Fatal`.
    Fatal,
    /// `fmi2Pending`.
    Pending,
    /// Any other value returned by a misbehaving FMU.
    Invalid(i32),
}

impl Status {
    /// Maps the C `int` returned by an `fmi2*` function.
    pub fn from_raw(v: fmi2_api::fmi2Status) -> Self {
        match v {
            fmi2_api::fmi2OK => Self::Ok,
            fmi2_api::fmi2Warning => Self::Warning,
            fmi2_api::fmi2Discard => Self::Discard,
            fmi2_api::fmi2Error => Self::Error,
            fmi2_api::fmi2Fatal => Self::Fatal,
            fmi2_api::fmi2Pending => Self::Pending,
            other => Self::Invalid(other),
        }
    }

    /// The C value.
    pub fn raw(self) -> fmi2_api::fmi2Status {
        match self {
            Self::Ok => fmi2_api::fmi2OK,
            Self::Warning => fmi2_api::fmi2Warning,
            Self::Discard => fmi2_api::fmi2Discard,
            Self::Error => fmi2_api::fmi2Error,
            Self::Fatal => fmi2_api::fmi2Fatal,
            Self::Pending => fmi2_api::fmi2Pending,
            Self::Invalid(v) => v,
        }
    }

    /// OK and Warning let the simulation go on; everything else is an error for this master.
    pub fn is_success(self) -> bool {
        matches!(self, Self::Ok | Self::Warning)
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match fmi2_api::status_name(self.raw()) {
            Some(name) => f.write_str(name),
            None => write!(f, "invalid status {}", self.raw()),
        }
    }
}

/// A failed call on a slave. The master adds the instance name and the time.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{call} returned {status}{}", if message.is_empty() { String::new() } else { format!(": {message}") })]
pub struct SlaveError {
    /// The FMI function, e.g. `fmi2DoStep`.
    pub call: &'static str,
    /// The status it returned (`Error` also for errors detected before the call).
    pub status: Status,
    /// The last message the FMU logged with a non-OK status, or what the wrapper detected.
    pub message: String,
}

impl SlaveError {
    /// An error detected on our side of the call (bad lengths, unsupported type, ...).
    pub fn local(call: &'static str, message: impl Into<String>) -> Self {
        Self {
            call,
            status: Status::Error,
            message: message.into(),
        }
    }
}

/// A co-simulation component as the master drives it (FMI 2.0 CS semantics).
///
/// The master calls, in this order: `setup_experiment`, parameter `set_*`,
/// `enter_initialization_mode`, input `set_*` / output `get_*`, `exit_initialization_mode`, then
/// per communication step `set_*` (inputs), `do_step`, `get_*` (outputs), and `terminate`.
/// Slices passed to `get_*`/`set_*` have equal lengths (implementations may still check).
pub trait Slave {
    /// The instance name (used in errors, logs and CSV headers).
    fn instance_name(&self) -> &str;
    /// The variables, as in modelDescription.xml.
    fn variables(&self) -> &[ScalarVariable];
    /// `canHandleVariableCommunicationStepSize`.
    fn can_handle_variable_step(&self) -> bool {
        true
    }
    /// `fmi2SetupExperiment` (no tolerance).
    fn setup_experiment(
        &mut self,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), SlaveError>;
    /// `fmi2EnterInitializationMode`.
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError>;
    /// `fmi2ExitInitializationMode`.
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError>;
    /// `fmi2SetReal`.
    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError>;
    /// `fmi2GetReal`.
    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError>;
    /// `fmi2SetInteger`.
    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        let _ = (vr, values);
        Err(SlaveError::local(
            "fmi2SetInteger",
            "this slave has no Integer variables",
        ))
    }
    /// `fmi2GetInteger`.
    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        let _ = (vr, values);
        Err(SlaveError::local(
            "fmi2GetInteger",
            "this slave has no Integer variables",
        ))
    }
    /// `fmi2SetBoolean`.
    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        let _ = (vr, values);
        Err(SlaveError::local(
            "fmi2SetBoolean",
            "this slave has no Boolean variables",
        ))
    }
    /// `fmi2GetBoolean`.
    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        let _ = (vr, values);
        Err(SlaveError::local(
            "fmi2GetBoolean",
            "this slave has no Boolean variables",
        ))
    }
    /// `fmi2SetString`.
    fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<(), SlaveError> {
        let _ = (vr, values);
        Err(SlaveError::local(
            "fmi2SetString",
            "this slave has no String variables",
        ))
    }
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError>;
    /// `fmi2Terminate`.
    fn terminate(&mut self) -> Result<(), SlaveError>;
}

impl<S: Slave + ?Sized> Slave for Box<S> {
    fn instance_name(&self) -> &str {
        (**self).instance_name()
    }
    fn variables(&self) -> &[ScalarVariable] {
        (**self).variables()
    }
    fn can_handle_variable_step(&self) -> bool {
        (**self).can_handle_variable_step()
    }
    fn setup_experiment(&mut self, s: f64, e: Option<f64>) -> Result<(), SlaveError> {
        (**self).setup_experiment(s, e)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        (**self).enter_initialization_mode()
    }
    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        (**self).exit_initialization_mode()
    }
    fn set_real(&mut self, vr: &[u32], v: &[f64]) -> Result<(), SlaveError> {
        (**self).set_real(vr, v)
    }
    fn get_real(&mut self, vr: &[u32], v: &mut [f64]) -> Result<(), SlaveError> {
        (**self).get_real(vr, v)
    }
    fn set_integer(&mut self, vr: &[u32], v: &[i32]) -> Result<(), SlaveError> {
        (**self).set_integer(vr, v)
    }
    fn get_integer(&mut self, vr: &[u32], v: &mut [i32]) -> Result<(), SlaveError> {
        (**self).get_integer(vr, v)
    }
    fn set_boolean(&mut self, vr: &[u32], v: &[bool]) -> Result<(), SlaveError> {
        (**self).set_boolean(vr, v)
    }
    fn get_boolean(&mut self, vr: &[u32], v: &mut [bool]) -> Result<(), SlaveError> {
        (**self).get_boolean(vr, v)
    }
    fn set_string(&mut self, vr: &[u32], v: &[&str]) -> Result<(), SlaveError> {
        (**self).set_string(vr, v)
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        (**self).do_step(t, h)
    }
    fn terminate(&mut self) -> Result<(), SlaveError> {
        (**self).terminate()
    }
}
