//! The FMI 2.0 Co-Simulation interface, declared once for the whole project.
//!
//! The export layer (`fmi2`), the co-simulation engine's importer (`cosim::fmi`) and the
//! end-to-end tests (`tests/support`) all use these declarations; `tests/abi.rs` checks them
//! against the standard's own headers (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`, as bound
//! by the `fmi-sys` crate), and the export macro checks at compile time that each exported
//! function has the type declared here.
//!
//! - [C types](#c-types): every type with its C width. `fmi2Boolean` is a C `int` (never a
//!   Rust `bool`); the C enums `fmi2Status`, `fmi2Type` and `fmi2StatusKind` cross the boundary
//!   as plain integers, so they are `c_int` with named constants (a Rust enum would be
//!   undefined behaviour on an out-of-range value).
//! - [`fmi2CallbackFunctions`], the struct the master passes to `fmi2Instantiate`.
//! - The 34 common + Co-Simulation functions: one `fmi2<Name>TYPE` per function, the table
//!   [`Fmi2Functions`] of all 34, their names [`FUNCTION_NAMES`], and
//!   [`with_fmi2_functions!`], which hands `name: TYPE` of each function to another macro
//!   (how a loader resolves the table and the export macro checks its functions).
//! - The modelDescription's vocabulary: [`BaseType`], [`Causality`], [`Variability`],
//!   [`Initial`], with their XML spellings.
//!
//! This crate declares; it calls nothing (`#![forbid(unsafe_code)]`).
#![forbid(unsafe_code)]
#![allow(non_camel_case_types, non_upper_case_globals, non_snake_case)]

use std::ffi::{c_char, c_double, c_int, c_uint, c_void};
use std::fmt;
use std::str::FromStr;

// ---- C types -------------------------------------------------------------------------------

/// `fmi2Component`: the opaque instance pointer.
pub type fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the master's opaque pointer, handed back to the logger.
pub type fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque saved-state pointer.
pub type fmi2FMUstate = *mut c_void;
/// `fmi2ValueReference` (`unsigned int`).
pub type fmi2ValueReference = c_uint;
/// `fmi2Real` (`double`).
pub type fmi2Real = c_double;
/// `fmi2Integer` (`int`).
pub type fmi2Integer = c_int;
/// `fmi2Boolean` (`int`: 0 or 1).
pub type fmi2Boolean = c_int;
/// `fmi2Char`.
pub type fmi2Char = c_char;
/// `fmi2String` (`const char*`).
pub type fmi2String = *const fmi2Char;
/// `fmi2Byte`.
pub type fmi2Byte = c_char;

/// `fmi2True`.
pub const fmi2True: fmi2Boolean = 1;
/// `fmi2False`.
pub const fmi2False: fmi2Boolean = 0;

/// `fmi2Status` as it crosses the boundary.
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

/// The C name of a status (`"fmi2OK"` …), or `None` for an integer outside the enum.
pub fn status_name(status: fmi2Status) -> Option<&'static str> {
    Some(match status {
        fmi2OK => "fmi2OK",
        fmi2Warning => "fmi2Warning",
        fmi2Discard => "fmi2Discard",
        fmi2Error => "fmi2Error",
        fmi2Fatal => "fmi2Fatal",
        fmi2Pending => "fmi2Pending",
        _ => return None,
    })
}

// ---- callbacks -----------------------------------------------------------------------------

/// `fmi2CallbackLogger`: `logger(env, instanceName, status, category, message, ...)`, variadic,
/// `message` being a printf format.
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
/// `fmi2CallbackAllocateMemory` (`calloc`-like).
pub type fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished` (asynchronous `fmi2DoStep` only).
pub type fmi2StepFinished = Option<unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2Status)>;

/// `fmi2CallbackFunctions`: what the master passes to `fmi2Instantiate`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct fmi2CallbackFunctions {
    /// The logger.
    pub logger: fmi2CallbackLogger,
    /// `allocateMemory`.
    pub allocateMemory: fmi2CallbackAllocateMemory,
    /// `freeMemory`.
    pub freeMemory: fmi2CallbackFreeMemory,
    /// `stepFinished` (NULL: no asynchronous steps).
    pub stepFinished: fmi2StepFinished,
    /// Handed back to every logger call.
    pub componentEnvironment: fmi2ComponentEnvironment,
}

// ---- the 34 functions ----------------------------------------------------------------------

/// The list of the 34 common + Co-Simulation functions, in the standard's order, handed to
/// the macro at the path given: `m! { fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = fn()
/// -> fmi2String; … }`, one `name: TYPE = fn(arguments) -> result;` per function. This list is
/// the one place the functions are written down: this crate builds the `fmi2<Name>TYPE`
/// aliases, [`Fmi2Functions`] and [`FUNCTION_NAMES`] from it, an importer resolves the table
/// with it, and the export macro checks its functions' types with it. A consumer's matcher:
/// `($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*)`.
#[macro_export]
macro_rules! with_fmi2_functions {
    ($($m:tt)+) => {
        $($m)+ ! {
    fmi2GetTypesPlatform: fmi2GetTypesPlatformTYPE = fn() -> fmi2String;
    fmi2GetVersion: fmi2GetVersionTYPE = fn() -> fmi2String;
    fmi2SetDebugLogging: fmi2SetDebugLoggingTYPE =
        fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> fmi2Status;
    fmi2Instantiate: fmi2InstantiateTYPE = fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component;
    fmi2FreeInstance: fmi2FreeInstanceTYPE = fn(fmi2Component);
    fmi2SetupExperiment: fmi2SetupExperimentTYPE = fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status;
    fmi2EnterInitializationMode: fmi2EnterInitializationModeTYPE = fn(fmi2Component) -> fmi2Status;
    fmi2ExitInitializationMode: fmi2ExitInitializationModeTYPE = fn(fmi2Component) -> fmi2Status;
    fmi2Terminate: fmi2TerminateTYPE = fn(fmi2Component) -> fmi2Status;
    fmi2Reset: fmi2ResetTYPE = fn(fmi2Component) -> fmi2Status;
    fmi2GetReal: fmi2GetRealTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status;
    fmi2GetInteger: fmi2GetIntegerTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBoolean: fmi2GetBooleanTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetString: fmi2GetStringTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2String) -> fmi2Status;
    fmi2SetReal: fmi2SetRealTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status;
    fmi2SetInteger: fmi2SetIntegerTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Integer) -> fmi2Status;
    fmi2SetBoolean: fmi2SetBooleanTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Boolean) -> fmi2Status;
    fmi2SetString: fmi2SetStringTYPE =
        fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2String) -> fmi2Status;
    fmi2GetFMUstate: fmi2GetFMUstateTYPE = fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SetFMUstate: fmi2SetFMUstateTYPE = fn(fmi2Component, fmi2FMUstate) -> fmi2Status;
    fmi2FreeFMUstate: fmi2FreeFMUstateTYPE = fn(fmi2Component, *mut fmi2FMUstate) -> fmi2Status;
    fmi2SerializedFMUstateSize: fmi2SerializedFMUstateSizeTYPE =
        fn(fmi2Component, fmi2FMUstate, *mut usize) -> fmi2Status;
    fmi2SerializeFMUstate: fmi2SerializeFMUstateTYPE =
        fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> fmi2Status;
    fmi2DeSerializeFMUstate: fmi2DeSerializeFMUstateTYPE =
        fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> fmi2Status;
    fmi2GetDirectionalDerivative: fmi2GetDirectionalDerivativeTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> fmi2Status;
    fmi2SetRealInputDerivatives: fmi2SetRealInputDerivativesTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> fmi2Status;
    fmi2GetRealOutputDerivatives: fmi2GetRealOutputDerivativesTYPE = fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> fmi2Status;
    fmi2DoStep: fmi2DoStepTYPE =
        fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status;
    fmi2CancelStep: fmi2CancelStepTYPE = fn(fmi2Component) -> fmi2Status;
    fmi2GetStatus: fmi2GetStatusTYPE =
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Status) -> fmi2Status;
    fmi2GetRealStatus: fmi2GetRealStatusTYPE =
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> fmi2Status;
    fmi2GetIntegerStatus: fmi2GetIntegerStatusTYPE =
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> fmi2Status;
    fmi2GetBooleanStatus: fmi2GetBooleanStatusTYPE =
        fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> fmi2Status;
    fmi2GetStringStatus: fmi2GetStringStatusTYPE =
        fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> fmi2Status;
        }
    };
}

/// Builds the types, the table and the names from [`with_fmi2_functions!`].
macro_rules! declare_functions {
    ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
        $(
            #[doc = concat!("The type of `", stringify!($name), "` (`", stringify!($ty), "` of `fmi2FunctionTypes.h`).")]
            pub type $ty = unsafe extern "C" fn($($arg),*) $(-> $ret)?;
        )*

        /// The 34 common + Co-Simulation functions of an FMU, as resolved by an importer.
        #[derive(Clone, Copy, Debug)]
        pub struct Fmi2Functions {
            $(
                #[doc = concat!("`", stringify!($name), "`.")]
                pub $name: $ty,
            )*
        }

        /// The exact names of the 34 common + Co-Simulation functions, in the standard's order.
        pub const FUNCTION_NAMES: [&str; 34] = [$(stringify!($name)),*];
    };
}

with_fmi2_functions!(declare_functions);

// ---- modelDescription vocabulary -----------------------------------------------------------

/// Error of parsing one of the modelDescription enumerations from its XML spelling.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownValue {
    /// The attribute or element (`causality`, `variability`, `initial`, `type`).
    pub what: &'static str,
    /// The text found.
    pub found: String,
}

impl fmt::Display for UnknownValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "unknown {} {:?}", self.what, self.found)
    }
}

impl std::error::Error for UnknownValue {}

macro_rules! xml_enum {
    ($(#[$m:meta])* $name:ident ($what:literal) { $($(#[$vm:meta])* $var:ident = $s:literal),+ $(,)? }) => {
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
        pub enum $name { $($(#[$vm])* $var),+ }
        impl $name {
            /// Every value, in the standard's order.
            pub const ALL: &[$name] = &[$(Self::$var),+];
            /// The spelling in modelDescription.xml.
            pub fn as_str(self) -> &'static str { match self { $(Self::$var => $s),+ } }
        }
        impl FromStr for $name {
            type Err = UnknownValue;
            fn from_str(s: &str) -> Result<Self, UnknownValue> {
                match s {
                    $($s => Ok(Self::$var),)+
                    other => Err(UnknownValue { what: $what, found: other.to_owned() }),
                }
            }
        }
        impl fmt::Display for $name {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result { f.write_str(self.as_str()) }
        }
    };
}

xml_enum!(
    /// The base type of a ScalarVariable (its type element).
    BaseType("type") {
        /// `fmi2Real` (C `double`).
        Real = "Real",
        /// `fmi2Integer` (C `int`).
        Integer = "Integer",
        /// `fmi2Boolean` (C `int`, 0 or 1).
        Boolean = "Boolean",
        /// `fmi2String` (C `const char*`).
        String = "String",
        /// An enumeration, read and written as `fmi2Integer`.
        Enumeration = "Enumeration",
    }
);

impl BaseType {
    /// The type its values travel as through `fmi2Get*`/`fmi2Set*`: an Enumeration as an
    /// Integer, every other type as itself.
    pub fn access_type(self) -> BaseType {
        match self {
            BaseType::Enumeration => BaseType::Integer,
            other => other,
        }
    }
}

xml_enum!(
    /// `causality` of a ScalarVariable (FMI 2.0 §2.2.7).
    Causality("causality") {
        /// A parameter set by the master.
        Parameter = "parameter",
        /// Computed from parameters.
        CalculatedParameter = "calculatedParameter",
        /// Set by the master at communication points.
        Input = "input",
        /// Read by the master.
        Output = "output",
        /// Internal (the default).
        Local = "local",
        /// The independent variable (time).
        Independent = "independent",
    }
);

xml_enum!(
    /// `variability` of a ScalarVariable (FMI 2.0 §2.2.7).
    Variability("variability") {
        /// Never changes.
        Constant = "constant",
        /// Fixed after initialization.
        Fixed = "fixed",
        /// Changes only at events (tunable parameters).
        Tunable = "tunable",
        /// Changes only at communication points or events.
        Discrete = "discrete",
        /// Changes continuously (the default; Real only).
        Continuous = "continuous",
    }
);

xml_enum!(
    /// `initial` of a ScalarVariable (FMI 2.0 §2.2.7).
    Initial("initial") {
        /// The start value is used as is.
        Exact = "exact",
        /// The start value is a guess.
        Approx = "approx",
        /// Computed by the FMU.
        Calculated = "calculated",
    }
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_follow_the_table() {
        assert_eq!(FUNCTION_NAMES.len(), 34);
        assert_eq!(FUNCTION_NAMES[0], "fmi2GetTypesPlatform");
        assert_eq!(FUNCTION_NAMES[27], "fmi2DoStep");
        assert_eq!(FUNCTION_NAMES[33], "fmi2GetStringStatus");
        let mut sorted = FUNCTION_NAMES.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 34, "names are unique");
    }

    #[test]
    fn the_callback_macro_lists_every_function_with_its_type() {
        macro_rules! count {
            ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {{
                let names: &[&str] = &[$(stringify!($name)),*];
                let types: &[&str] = &[$(stringify!($ty)),*];
                (names.to_vec(), types.to_vec())
            }};
        }
        let (names, types) = with_fmi2_functions!(count);
        assert_eq!(names, FUNCTION_NAMES.to_vec());
        for (n, t) in names.iter().zip(&types) {
            assert_eq!(format!("{n}TYPE"), *t);
        }
    }

    #[test]
    fn xml_spellings_round_trip() {
        for &c in Causality::ALL {
            assert_eq!(c.as_str().parse::<Causality>(), Ok(c));
        }
        for &v in Variability::ALL {
            assert_eq!(v.as_str().parse::<Variability>(), Ok(v));
        }
        for &i in Initial::ALL {
            assert_eq!(i.as_str().parse::<Initial>(), Ok(i));
        }
        for &t in BaseType::ALL {
            assert_eq!(t.as_str().parse::<BaseType>(), Ok(t));
        }
        let e = "Parameter".parse::<Causality>().unwrap_err();
        assert_eq!(e.to_string(), "unknown causality \"Parameter\"");
        assert_eq!(BaseType::Enumeration.access_type(), BaseType::Integer);
        assert_eq!(status_name(fmi2Discard), Some("fmi2Discard"));
        assert_eq!(status_name(9), None);
    }
}
