//! The FFI boundary: loading an FMI 2.0 Co-Simulation shared library and calling it.
//!
//! This module is the ONLY place with `unsafe` in the harness. The C types are declared by
//! hand from `fmi2TypesPlatform.h` / `fmi2FunctionTypes.h` (no bindgen, no libclang):
//! `fmi2Boolean` is a C `int` (never a Rust `bool`), the enums `fmi2Status`, `fmi2Type` and
//! `fmi2StatusKind` are C `int`s (never Rust enums, so an out-of-range value is not UB).
//!
//! Safety rules kept here:
//! - All 34 common + Co-Simulation functions are resolved eagerly when the library is loaded;
//!   a missing symbol is a [`LoadError::MissingSymbol`] naming it.
//! - Every slice length is checked before a pointer and a count are handed to C.
//! - The unpacked FMU (a [`TempDir`]) and the [`Library`] live in an [`Arc`] shared by the
//!   [`Fmu`] and all its [`FmuInstance`]s, so neither is dropped while an instance is alive.
//! - The callbacks struct and the logger environment are boxed and owned by the instance,
//!   so their addresses stay valid for the instance's lifetime (even for an FMU that keeps
//!   the pointer instead of copying the struct).
//! - After `fmi2Fatal` no further call (not even `fmi2FreeInstance`) is made on the instance.
//!
//! Threads: an [`FmuInstance`] is `Send` but not `Sync`. The rule is **one thread at a time
//! per instance** (FMI 2.0 §2.1.4: an instance is not reentrant); `&mut self` on every call
//! enforces it. Different instances may be driven from different threads unless the FMU
//! declares `canBeInstantiatedOnlyOncePerProcess`.

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use libloading::Library;
use tempfile::TempDir;

use crate::model_description::{
    ModelDescription, ModelDescriptionError, ScalarVariable, path_to_file_uri,
};
use crate::slave::{Slave, SlaveError, Status};

// ---- C types (fmi2TypesPlatform.h, fmi2FunctionTypes.h) -----------------------------------

type Fmi2Component = *mut c_void;
type Fmi2ComponentEnvironment = *mut c_void;
type Fmi2FmuState = *mut c_void;
type Fmi2ValueReference = c_uint;
type Fmi2Real = f64;
type Fmi2Integer = c_int;
type Fmi2Boolean = c_int;
type Fmi2String = *const c_char;
type Fmi2Byte = c_char;
type Fmi2Status = c_int;
type Fmi2Type = c_int;
type Fmi2StatusKind = c_int;

const FMI2_TRUE: Fmi2Boolean = 1;
const FMI2_FALSE: Fmi2Boolean = 0;
const FMI2_COSIMULATION: Fmi2Type = 1;
const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
const FMI2_TERMINATED: Fmi2StatusKind = 3;

type LoggerFn = unsafe extern "C" fn(
    Fmi2ComponentEnvironment,
    Fmi2String,
    Fmi2Status,
    Fmi2String,
    Fmi2String,
    ...
);

/// `fmi2CallbackFunctions`.
#[repr(C)]
struct Fmi2CallbackFunctions {
    logger: Option<LoggerFn>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>,
    component_environment: Fmi2ComponentEnvironment,
}

type LogSinkFn = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

/// `qddot_log_env` in logger_shim.c.
#[repr(C)]
struct LogEnv {
    sink: LogSinkFn,
    ctx: *mut c_void,
}

unsafe extern "C" {
    fn qddot_fmi2_logger(
        env: Fmi2ComponentEnvironment,
        instance: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    );
    fn qddot_fmi2_allocate_memory(nobj: usize, size: usize) -> *mut c_void;
    fn qddot_fmi2_free_memory(obj: *mut c_void);
}

type VrPtr = *const Fmi2ValueReference;

/// The 34 common + Co-Simulation entry points, resolved once.
#[allow(dead_code)] // every symbol is resolved (a load check); not all are wrapped yet
struct Api {
    get_types_platform: unsafe extern "C" fn() -> *const c_char,
    get_version: unsafe extern "C" fn() -> *const c_char,
    set_debug_logging:
        unsafe extern "C" fn(Fmi2Component, Fmi2Boolean, usize, *const Fmi2String) -> Fmi2Status,
    instantiate: unsafe extern "C" fn(
        Fmi2String,
        Fmi2Type,
        Fmi2String,
        Fmi2String,
        *const Fmi2CallbackFunctions,
        Fmi2Boolean,
        Fmi2Boolean,
    ) -> Fmi2Component,
    free_instance: unsafe extern "C" fn(Fmi2Component),
    setup_experiment: unsafe extern "C" fn(
        Fmi2Component,
        Fmi2Boolean,
        Fmi2Real,
        Fmi2Real,
        Fmi2Boolean,
        Fmi2Real,
    ) -> Fmi2Status,
    enter_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    exit_initialization_mode: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    terminate: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    reset: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    get_real: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *mut Fmi2Real) -> Fmi2Status,
    get_integer: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *mut Fmi2Integer) -> Fmi2Status,
    get_boolean: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *mut Fmi2Boolean) -> Fmi2Status,
    get_string: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *mut Fmi2String) -> Fmi2Status,
    set_real: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *const Fmi2Real) -> Fmi2Status,
    set_integer:
        unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *const Fmi2Integer) -> Fmi2Status,
    set_boolean:
        unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *const Fmi2Boolean) -> Fmi2Status,
    set_string: unsafe extern "C" fn(Fmi2Component, VrPtr, usize, *const Fmi2String) -> Fmi2Status,
    get_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    set_fmu_state: unsafe extern "C" fn(Fmi2Component, Fmi2FmuState) -> Fmi2Status,
    free_fmu_state: unsafe extern "C" fn(Fmi2Component, *mut Fmi2FmuState) -> Fmi2Status,
    serialized_fmu_state_size:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut usize) -> Fmi2Status,
    serialize_fmu_state:
        unsafe extern "C" fn(Fmi2Component, Fmi2FmuState, *mut Fmi2Byte, usize) -> Fmi2Status,
    de_serialize_fmu_state: unsafe extern "C" fn(
        Fmi2Component,
        *const Fmi2Byte,
        usize,
        *mut Fmi2FmuState,
    ) -> Fmi2Status,
    get_directional_derivative: unsafe extern "C" fn(
        Fmi2Component,
        VrPtr,
        usize,
        VrPtr,
        usize,
        *const Fmi2Real,
        *mut Fmi2Real,
    ) -> Fmi2Status,
    set_real_input_derivatives: unsafe extern "C" fn(
        Fmi2Component,
        VrPtr,
        usize,
        *const Fmi2Integer,
        *const Fmi2Real,
    ) -> Fmi2Status,
    get_real_output_derivatives: unsafe extern "C" fn(
        Fmi2Component,
        VrPtr,
        usize,
        *const Fmi2Integer,
        *mut Fmi2Real,
    ) -> Fmi2Status,
    do_step: unsafe extern "C" fn(Fmi2Component, Fmi2Real, Fmi2Real, Fmi2Boolean) -> Fmi2Status,
    cancel_step: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    get_status: unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Status) -> Fmi2Status,
    get_real_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Real) -> Fmi2Status,
    get_integer_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Integer) -> Fmi2Status,
    get_boolean_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2Boolean) -> Fmi2Status,
    get_string_status:
        unsafe extern "C" fn(Fmi2Component, Fmi2StatusKind, *mut Fmi2String) -> Fmi2Status,
}

/// The exact FMI 2.0 names of the 34 common + Co-Simulation functions, in resolution order.
pub const FMI2_CS_SYMBOLS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

impl Api {
    /// Resolves every symbol.
    ///
    /// # Safety
    /// `lib` must be an FMI 2.0 shared library: each symbol found under an `fmi2*` name is
    /// trusted to have the standard C signature.
    unsafe fn load(lib: &Library) -> Result<Self, LoadError> {
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the caller vouches that the symbol has the FMI 2.0 signature; the
                // function pointer is copied out and `lib` outlives it (both sit in FmuShared).
                match unsafe { lib.get(concat!($name, "\0").as_bytes()) } {
                    Ok(s) => *s,
                    Err(e) => {
                        return Err(LoadError::MissingSymbol {
                            symbol: $name,
                            message: e.to_string(),
                        });
                    }
                }
            }};
        }
        Ok(Self {
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            de_serialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
            set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives"),
            do_step: sym!("fmi2DoStep"),
            cancel_step: sym!("fmi2CancelStep"),
            get_status: sym!("fmi2GetStatus"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_integer_status: sym!("fmi2GetIntegerStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            get_string_status: sym!("fmi2GetStringStatus"),
        })
    }
}

// ---- errors ---------------------------------------------------------------------------------

/// Why an FMU could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// Reading or unpacking the archive failed.
    #[error("{path}: {source}")]
    Io {
        /// The file concerned.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The archive is not a valid zip.
    #[error("{path}: not a valid FMU archive: {source}")]
    Zip {
        /// The FMU.
        path: PathBuf,
        /// The cause.
        source: zip::result::ZipError,
    },
    /// modelDescription.xml is invalid.
    #[error("{path}: {source}")]
    ModelDescription {
        /// The FMU.
        path: PathBuf,
        /// The cause.
        source: ModelDescriptionError,
    },
    /// The FMU does not declare `<CoSimulation>`.
    #[error("{0}: the FMU has no <CoSimulation> element (Model Exchange is not supported)")]
    NotCoSimulation(PathBuf),
    /// `dlopen` failed.
    #[error("cannot load {path}: {message}")]
    Library {
        /// The shared library.
        path: PathBuf,
        /// The loader's message.
        message: String,
    },
    /// One of the 34 required functions is not exported.
    #[error("the FMU library does not export {symbol}: {message}")]
    MissingSymbol {
        /// The missing function.
        symbol: &'static str,
        /// The loader's message.
        message: String,
    },
}

/// A failed FMI call on a loaded FMU.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("FMU instance {instance:?}: {error}")]
pub struct FmiError {
    /// The instance name.
    pub instance: String,
    /// The call, status and message.
    pub error: SlaveError,
}

// ---- logging ---------------------------------------------------------------------------------

/// Per-instance data the logger sink sees (through `componentEnvironment`).
struct LogContext {
    instance: String,
    /// The last message logged with a status other than OK: attached to a failing call.
    last_problem: Mutex<String>,
}

fn c_str_lossy(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the FMU hands us NUL-terminated strings valid for the duration of the call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the C shim with the already formatted message.
extern "C" fn log_sink(
    ctx: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // Never unwind into C.
    let _ = std::panic::catch_unwind(|| {
        let instance = c_str_lossy(instance);
        let category = c_str_lossy(category);
        let message = c_str_lossy(message);
        let status = Status::from_raw(status);
        let level = match status {
            Status::Ok | Status::Pending => log::Level::Info,
            Status::Warning | Status::Discard => log::Level::Warn,
            Status::Error | Status::Fatal | Status::Invalid(_) => log::Level::Error,
        };
        let ours = if ctx.is_null() {
            None
        } else {
            // SAFETY: ctx is the `LogContext` boxed in the FmuInstance, alive until after
            // fmi2FreeInstance returns.
            Some(unsafe { &*(ctx as *const LogContext) })
        };
        let name = match ours {
            Some(c) if instance.is_empty() => c.instance.clone(),
            _ => instance,
        };
        log::log!(target: "fmu", level, "[{name}] [{category}] {message}");
        if status != Status::Ok
            && let Some(c) = ours
            && let Ok(mut last) = c.last_problem.lock()
        {
            *last = message;
        }
    });
}

// ---- the loaded FMU --------------------------------------------------------------------------

/// Everything that must outlive every instance. Field order is drop order: the library is
/// unloaded before the unpacked directory is removed.
struct FmuShared {
    api: Api,
    _lib: Library,
    description: ModelDescription,
    unpacked: PathBuf,
    resource_uri: String,
    _tempdir: Option<TempDir>,
}

/// A loaded FMI 2.0 CS FMU: unpacked, described, its library open and its 34 functions
/// resolved. Cheap to clone (shared).
#[derive(Clone)]
pub struct Fmu {
    shared: Arc<FmuShared>,
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("model_name", &self.shared.description.model_name)
            .field("unpacked", &self.shared.unpacked)
            .finish()
    }
}

/// The platform folder and library suffix under `binaries/` (FMI 2.0 §2.3).
fn platform() -> (&'static str, &'static str) {
    if cfg!(target_os = "windows") {
        ("win64", ".dll")
    } else if cfg!(target_os = "macos") {
        ("darwin64", ".dylib")
    } else {
        ("linux64", ".so")
    }
}

/// `dlopen(path, RTLD_NOW | RTLD_LOCAL)` on Unix: an undefined symbol in the FMU or its
/// dependencies fails here, at load, instead of at the first call that needs it.
#[cfg(unix)]
fn open_library(path: &Path) -> Result<Library, libloading::Error> {
    use libloading::os::unix::{Library as UnixLibrary, RTLD_LOCAL, RTLD_NOW};
    // SAFETY: loading a library runs its initialisers; an FMU is trusted code by design.
    unsafe { UnixLibrary::open(Some(path), RTLD_NOW | RTLD_LOCAL) }.map(Library::from)
}

#[cfg(not(unix))]
fn open_library(path: &Path) -> Result<Library, libloading::Error> {
    // SAFETY: as above.
    unsafe { Library::new(path) }
}

impl Fmu {
    /// Unpacks `path` (an `.fmu` zip) into a temporary directory and loads it.
    pub fn from_file(path: &Path) -> Result<Self, LoadError> {
        let io = |source| LoadError::Io {
            path: path.to_owned(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut archive = zip::ZipArchive::new(file).map_err(|source| LoadError::Zip {
            path: path.to_owned(),
            source,
        })?;
        let dir = tempfile::Builder::new()
            .prefix("qddot-fmu-")
            .tempdir()
            .map_err(io)?;
        archive
            .extract(dir.path())
            .map_err(|source| LoadError::Zip {
                path: path.to_owned(),
                source,
            })?;
        let unpacked = dir.path().to_owned();
        Self::load(unpacked, Some(dir), path)
    }

    /// Loads an FMU that is already unpacked in `dir` (the directory is not removed).
    pub fn from_unpacked_dir(dir: &Path) -> Result<Self, LoadError> {
        Self::load(dir.to_owned(), None, dir)
    }

    fn load(unpacked: PathBuf, tempdir: Option<TempDir>, origin: &Path) -> Result<Self, LoadError> {
        let md_path = unpacked.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path).map_err(|source| LoadError::Io {
            path: md_path.clone(),
            source,
        })?;
        let description =
            ModelDescription::parse(&xml).map_err(|source| LoadError::ModelDescription {
                path: origin.to_owned(),
                source,
            })?;
        let id = description
            .cs_model_identifier()
            .ok_or_else(|| LoadError::NotCoSimulation(origin.to_owned()))?
            .to_owned();
        let (folder, suffix) = platform();
        let lib_path = unpacked
            .join("binaries")
            .join(folder)
            .join(format!("{id}{suffix}"));
        if !lib_path.is_file() {
            return Err(LoadError::Library {
                path: lib_path,
                message: format!(
                    "no binary for this platform (expected binaries/{folder}/{id}{suffix})"
                ),
            });
        }
        let lib = open_library(&lib_path).map_err(|e| LoadError::Library {
            path: lib_path.clone(),
            message: e.to_string(),
        })?;
        // SAFETY: an FMU's fmi2* exports have the standard signatures.
        let api = unsafe { Api::load(&lib) }?;
        let resource_uri = path_to_file_uri(&unpacked.join("resources"));
        Ok(Self {
            shared: Arc::new(FmuShared {
                api,
                _lib: lib,
                description,
                unpacked,
                resource_uri,
                _tempdir: tempdir,
            }),
        })
    }

    /// The parsed modelDescription.xml.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// Where the FMU is unpacked.
    pub fn unpacked_dir(&self) -> &Path {
        &self.shared.unpacked
    }

    /// The `file:` URI of `resources/` passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        &self.shared.resource_uri
    }

    /// `fmi2GetVersion()` (should be `"2.0"`).
    pub fn version(&self) -> String {
        // SAFETY: no arguments; the FMU returns a static NUL-terminated string (or NULL).
        c_str_lossy(unsafe { (self.shared.api.get_version)() })
    }

    /// `fmi2GetTypesPlatform()` (should be `"default"`).
    pub fn types_platform(&self) -> String {
        // SAFETY: as for `version`.
        c_str_lossy(unsafe { (self.shared.api.get_types_platform)() })
    }

    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, resourceUri, callbacks, visible, loggingOn)`.
    pub fn instantiate(
        &self,
        instance_name: &str,
        visible: bool,
        logging_on: bool,
    ) -> Result<FmuInstance, FmiError> {
        let fail = |message: String| FmiError {
            instance: instance_name.to_owned(),
            error: SlaveError::local("fmi2Instantiate", message),
        };
        let name_c =
            CString::new(instance_name).map_err(|_| fail("NUL in instance name".into()))?;
        let guid_c = CString::new(self.shared.description.guid.as_str())
            .map_err(|_| fail("NUL in GUID".into()))?;
        let uri_c = CString::new(self.shared.resource_uri.as_str())
            .map_err(|_| fail("NUL in resource URI".into()))?;
        let log_ctx = Box::new(LogContext {
            instance: instance_name.to_owned(),
            last_problem: Mutex::new(String::new()),
        });
        let mut log_env = Box::new(LogEnv {
            sink: log_sink,
            ctx: &*log_ctx as *const LogContext as *mut c_void,
        });
        let callbacks = Box::new(Fmi2CallbackFunctions {
            logger: Some(qddot_fmi2_logger as LoggerFn),
            allocate_memory: Some(qddot_fmi2_allocate_memory),
            free_memory: Some(qddot_fmi2_free_memory),
            step_finished: None,
            component_environment: &mut *log_env as *mut LogEnv as *mut c_void,
        });
        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and the
        // environment it points to are boxed and kept in the instance until after
        // fmi2FreeInstance.
        let component = unsafe {
            (self.shared.api.instantiate)(
                name_c.as_ptr(),
                FMI2_COSIMULATION,
                guid_c.as_ptr(),
                uri_c.as_ptr(),
                &*callbacks,
                if visible { FMI2_TRUE } else { FMI2_FALSE },
                if logging_on { FMI2_TRUE } else { FMI2_FALSE },
            )
        };
        if component.is_null() {
            let last = log_ctx
                .last_problem
                .lock()
                .map(|s| s.clone())
                .unwrap_or_default();
            return Err(FmiError {
                instance: instance_name.to_owned(),
                error: SlaveError {
                    call: "fmi2Instantiate",
                    status: Status::Error,
                    message: if last.is_empty() {
                        "returned NULL".into()
                    } else {
                        last
                    },
                },
            });
        }
        let can_vary = self
            .shared
            .description
            .co_simulation
            .as_ref()
            .is_some_and(|cs| cs.can_handle_variable_communication_step_size);
        Ok(FmuInstance {
            component,
            name: instance_name.to_owned(),
            fatal: false,
            can_vary,
            bool_scratch: Vec::new(),
            _callbacks: callbacks,
            _log_env: log_env,
            log_ctx,
            fmu: self.clone(),
        })
    }
}

/// One `fmi2Component`, freed with `fmi2FreeInstance` on drop.
pub struct FmuInstance {
    component: Fmi2Component,
    name: String,
    fatal: bool,
    can_vary: bool,
    bool_scratch: Vec<Fmi2Boolean>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    _log_env: Box<LogEnv>,
    log_ctx: Box<LogContext>,
    fmu: Fmu,
}

// SAFETY: the component pointer is only used through `&mut self` (one thread at a time per
// instance, as FMI 2.0 requires); the boxed callback data is owned and immutable; the shared
// library and directory are in an Arc of Send + Sync data.
unsafe impl Send for FmuInstance {}

impl std::fmt::Debug for FmuInstance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FmuInstance")
            .field("name", &self.name)
            .finish()
    }
}

fn check_len(call: &'static str, nvr: usize, nval: usize) -> Result<(), SlaveError> {
    if nvr == nval {
        Ok(())
    } else {
        Err(SlaveError::local(
            call,
            format!("{nvr} value references but {nval} values (lengths must match)"),
        ))
    }
}

impl FmuInstance {
    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    fn api(&self) -> &Api {
        &self.fmu.shared.api
    }

    fn guard(&self, call: &'static str) -> Result<(), SlaveError> {
        if self.fatal {
            Err(SlaveError::local(
                call,
                "instance is in the fatal state; no call allowed",
            ))
        } else {
            Ok(())
        }
    }

    /// Maps a raw status: OK/Warning → Ok, everything else → error naming the call.
    fn status(&mut self, call: &'static str, raw: Fmi2Status) -> Result<Status, SlaveError> {
        let status = Status::from_raw(raw);
        if status.is_success() {
            return Ok(status);
        }
        if status == Status::Fatal {
            self.fatal = true;
        }
        let message = self
            .log_ctx
            .last_problem
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default();
        Err(SlaveError {
            call,
            status,
            message,
        })
    }

    /// `fmi2SetDebugLogging(loggingOn, categories)`; an empty list means all categories.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Status, SlaveError> {
        const CALL: &str = "fmi2SetDebugLogging";
        self.guard(CALL)?;
        let owned = categories
            .iter()
            .map(|c| CString::new(*c).map_err(|_| SlaveError::local(CALL, "NUL in category")))
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let on = if logging_on { FMI2_TRUE } else { FMI2_FALSE };
        let p = if ptrs.is_empty() {
            std::ptr::null()
        } else {
            ptrs.as_ptr()
        };
        // SAFETY: `p` points to `ptrs.len()` valid C strings (or is NULL with 0).
        let raw = unsafe { (self.api().set_debug_logging)(self.component, on, ptrs.len(), p) };
        self.status(CALL, raw)
    }

    /// `fmi2SetupExperiment(toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)`.
    pub fn setup_experiment_full(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Status, SlaveError> {
        const CALL: &str = "fmi2SetupExperiment";
        self.guard(CALL)?;
        let (td, tol) = tolerance.map_or((FMI2_FALSE, 0.0), |t| (FMI2_TRUE, t));
        let (sd, stop) = stop_time.map_or((FMI2_FALSE, 0.0), |t| (FMI2_TRUE, t));
        // SAFETY: plain values.
        let raw =
            unsafe { (self.api().setup_experiment)(self.component, td, tol, start_time, sd, stop) };
        self.status(CALL, raw)
    }

    fn simple(
        &mut self,
        call: &'static str,
        f: unsafe extern "C" fn(Fmi2Component) -> Fmi2Status,
    ) -> Result<Status, SlaveError> {
        self.guard(call)?;
        // SAFETY: `component` is the live instance.
        let raw = unsafe { f(self.component) };
        self.status(call, raw)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Status, SlaveError> {
        self.simple("fmi2Reset", self.api().reset)
    }

    /// `fmi2GetString`: copies the strings (the FMU's pointers die at the next call).
    pub fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, SlaveError> {
        const CALL: &str = "fmi2GetString";
        self.guard(CALL)?;
        let mut ptrs: Vec<Fmi2String> = vec![std::ptr::null(); vr.len()];
        // SAFETY: `ptrs` has exactly `vr.len()` slots.
        let raw = unsafe {
            (self.api().get_string)(self.component, vr.as_ptr(), vr.len(), ptrs.as_mut_ptr())
        };
        self.status(CALL, raw)?;
        Ok(ptrs.into_iter().map(c_str_lossy).collect())
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64, SlaveError> {
        const CALL: &str = "fmi2GetRealStatus";
        self.guard(CALL)?;
        let mut t = f64::NAN;
        // SAFETY: `t` is a valid out-pointer.
        let raw = unsafe {
            (self.api().get_real_status)(self.component, FMI2_LAST_SUCCESSFUL_TIME, &mut t)
        };
        self.status(CALL, raw)?;
        Ok(t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> Result<bool, SlaveError> {
        const CALL: &str = "fmi2GetBooleanStatus";
        self.guard(CALL)?;
        let mut b: Fmi2Boolean = FMI2_FALSE;
        // SAFETY: `b` is a valid out-pointer.
        let raw =
            unsafe { (self.api().get_boolean_status)(self.component, FMI2_TERMINATED, &mut b) };
        self.status(CALL, raw)?;
        Ok(b != FMI2_FALSE)
    }
}

impl Slave for FmuInstance {
    fn instance_name(&self) -> &str {
        &self.name
    }

    fn variables(&self) -> &[ScalarVariable] {
        &self.fmu.shared.description.variables
    }

    fn can_handle_variable_step(&self) -> bool {
        self.can_vary
    }

    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), SlaveError> {
        self.setup_experiment_full(None, start, stop).map(drop)
    }

    fn enter_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.simple(
            "fmi2EnterInitializationMode",
            self.api().enter_initialization_mode,
        )
        .map(drop)
    }

    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.simple(
            "fmi2ExitInitializationMode",
            self.api().exit_initialization_mode,
        )
        .map(drop)
    }

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetReal";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements.
        let raw = unsafe {
            (self.api().set_real)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2GetReal";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements.
        let raw = unsafe {
            (self.api().get_real)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetInteger";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements; i32 is C int.
        let raw = unsafe {
            (self.api().set_integer)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2GetInteger";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements; i32 is C int.
        let raw = unsafe {
            (self.api().get_integer)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetBoolean";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        self.bool_scratch.clear();
        self.bool_scratch.extend(
            values
                .iter()
                .map(|&b| if b { FMI2_TRUE } else { FMI2_FALSE }),
        );
        // SAFETY: both arrays have `vr.len()` elements of the C types.
        let raw = unsafe {
            (self.api().set_boolean)(
                self.component,
                vr.as_ptr(),
                vr.len(),
                self.bool_scratch.as_ptr(),
            )
        };
        self.status(CALL, raw).map(drop)
    }

    fn get_boolean(&mut self, vr: &[u32], values: &mut [bool]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2GetBoolean";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        self.bool_scratch.clear();
        self.bool_scratch.resize(vr.len(), FMI2_FALSE);
        // SAFETY: both arrays have `vr.len()` elements of the C types.
        let raw = unsafe {
            (self.api().get_boolean)(
                self.component,
                vr.as_ptr(),
                vr.len(),
                self.bool_scratch.as_mut_ptr(),
            )
        };
        self.status(CALL, raw)?;
        for (v, &b) in values.iter_mut().zip(&self.bool_scratch) {
            *v = b != FMI2_FALSE;
        }
        Ok(())
    }

    fn set_string(&mut self, vr: &[u32], values: &[&str]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetString";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        let owned = values
            .iter()
            .map(|s| CString::new(*s).map_err(|_| SlaveError::local(CALL, "NUL in string value")))
            .collect::<Result<Vec<_>, _>>()?;
        let ptrs: Vec<Fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have `vr.len()` elements; the strings outlive the call.
        let raw = unsafe {
            (self.api().set_string)(self.component, vr.as_ptr(), vr.len(), ptrs.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2DoStep";
        self.guard(CALL)?;
        // SAFETY: plain values.
        let raw = unsafe { (self.api().do_step)(self.component, t, h, FMI2_TRUE) };
        self.status(CALL, raw).map(drop)
    }

    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.simple("fmi2Terminate", self.api().terminate).map(drop)
    }
}

impl Drop for FmuInstance {
    fn drop(&mut self) {
        if !self.fatal {
            // SAFETY: `component` came from fmi2Instantiate and is freed exactly once; the
            // callback boxes are dropped only after this call returns.
            unsafe { (self.api().free_instance)(self.component) };
        }
    }
}
