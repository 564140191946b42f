//! The C types of the FMI 2.0 API that the tests need, copied from the standard's
//! `fmi2TypesPlatform.h` and `fmi2FunctionTypes.h` (not from the export layer: these tests check
//! it). Widths as in C: `fmi2Boolean` is an `int`, the enums travel as `int`.
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_double, c_int, c_uint, c_void};

/// `fmi2Component`: an opaque instance pointer.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the master's opaque pointer handed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque FMU state pointer.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference`.
pub type fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type fmi2Real = c_double;
/// `fmi2Integer`.
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (a C `int`).
pub type fmi2Boolean = c_int;
/// `fmi2String`.
pub type fmi2String = *const c_char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status` (an enum in C, an `int` on the wire).
pub type fmi2Status = c_int;
/// `fmi2OK`.
pub const fmi2OK: fmi2Status = 0;
/// `fmi2Warning`.
pub const fmi2Warning: fmi2Status = 1;
/// `fmi2Discard`.
pub const fmi2Discard: fmi2Status = 2;
/// `fmi2Error`.
pub const fmi2Error: fmi2Status = 3;
/// `fmi2Fatal`.
pub const fmi2Fatal: fmi2Status = 4;
/// `fmi2Pending`.
pub const fmi2Pending: fmi2Status = 5;

/// `fmi2Type`.
pub type fmi2Type = c_int;
/// `fmi2ModelExchange`.
pub const fmi2ModelExchange: fmi2Type = 0;
/// `fmi2CoSimulation`.
pub const fmi2CoSimulation: fmi2Type = 1;

/// `fmi2StatusKind`.
pub type fmi2StatusKind = c_int;
/// `fmi2DoStepStatus`.
pub const fmi2DoStepStatus: fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const fmi2PendingStatus: fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const fmi2LastSuccessfulTime: fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const fmi2Terminated: fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: variadic, `message` is a printf format.
pub type fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// The logger.
    pub logger: fmi2CallbackLogger,
    /// `allocateMemory` (the FMUs declare `canNotUseMemoryManagementFunctions`).
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// `freeMemory`.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// `stepFinished` (NULL: no asynchronous steps).
    pub stepFinished: fmi2StepFinished,
    /// Handed back to every logger call.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

/// `fmi2GetTypesPlatform`.
pub type GetTypesPlatform = unsafe extern "C" fn() -> fmi2String;
/// `fmi2GetVersion`.
pub type GetVersion = unsafe extern "C" fn() -> fmi2String;
/// `fmi2SetDebugLogging`.
pub type SetDebugLogging =
    unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
/// `fmi2Instantiate`.
pub type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;
/// `fmi2FreeInstance`.
pub type FreeInstance = unsafe extern "C" fn(fmi2Component);
/// `fmi2SetupExperiment`.
pub type SetupExperiment = unsafe extern "C" fn(
    fmi2Component,
    fmi2Boolean,
    fmi2Real,
    fmi2Real,
    fmi2Boolean,
    fmi2Real,
) -> fmi2Status;
/// `fmi2EnterInitializationMode`, `fmi2ExitInitializationMode`, `fmi2Terminate`, `fmi2Reset`,
/// `fmi2CancelStep`.
pub type Simple = unsafe extern "C" fn(fmi2Component) -> fmi2Status;
/// `fmi2Get<T>`.
pub type GetT<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut T) -> fmi2Status;
/// `fmi2Set<T>`.
pub type SetT<T> =
    unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const T) -> fmi2Status;
/// `fmi2GetFMUstate`, `fmi2FreeFMUstate`.
pub type StatePtr = unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2SetFMUstate`.
pub type SetFmuState = unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
/// `fmi2SerializedFMUstateSize`.
pub type SerializedSize =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
/// `fmi2SerializeFMUstate`.
pub type Serialize =
    unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
/// `fmi2DeSerializeFMUstate`.
pub type DeSerialize =
    unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
/// `fmi2GetDirectionalDerivative`.
pub type GetDirectionalDerivative = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2ValueReference,
    usize,
    *const fmi2Real,
    *mut fmi2Real,
) -> fmi2Status;
/// `fmi2SetRealInputDerivatives`.
pub type SetRealInputDerivatives = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *const fmi2Real,
) -> fmi2Status;
/// `fmi2GetRealOutputDerivatives`.
pub type GetRealOutputDerivatives = unsafe extern "C" fn(
    fmi2Component,
    *const fmi2ValueReference,
    usize,
    *const fmi2Integer,
    *mut fmi2Real,
) -> fmi2Status;
/// `fmi2DoStep`.
pub type DoStep =
    unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
/// `fmi2Get<T>Status`.
pub type GetStatusT<T> = unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut T) -> fmi2Status;

/// The name of a status, for messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => "<not an fmi2Status>",
    }
}
