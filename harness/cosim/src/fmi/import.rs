//! The FFI boundary: loading an FMI 2.0 Co-Simulation shared library and calling it.
//!
//! With [`super::logger`], the only place with `unsafe` in the engine. The C types, the
//! function table and its 34 names are the project's one declaration, the `fmi2-api` crate
//! (`fmi2Boolean` is a C `int`, never a Rust `bool`; the enums are C `int`s, never Rust enums,
//! so an out-of-range status is not undefined behaviour).
//!
//! Safety rules kept here:
//! - All 34 common + Co-Simulation functions are resolved eagerly when the library is loaded;
//!   a missing symbol is a [`LoadError::MissingSymbol`] naming it.
//! - Every slice length is checked before a pointer and a count are handed to C.
//! - The unpacked FMU (a [`TempDir`]) and the [`Library`] live in an [`Arc`] shared by the
//!   [`Fmu`] and all its [`FmuInstance`]s, so neither is dropped while an instance is alive.
//! - The callbacks struct is boxed and, with its registered logger environment, owned by the
//!   instance, so both stay valid for the instance's lifetime (even for an FMU that keeps the
//!   pointer instead of copying the struct).
//! - After `fmi2Fatal` no further call (not even `fmi2FreeInstance`) is made on the instance.
//!
//! Threads: an [`FmuInstance`] is `Send` but not `Sync`. The rule is **one thread at a time
//! per instance** (FMI 2.0 §2.1.4: an instance is not reentrant); `&mut self` on every call
//! enforces it. Different instances may be driven from different threads unless the FMU
//! declares `canBeInstantiatedOnlyOncePerProcess`.

use std::ffi::{CStr, CString, c_char};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use fmi2_api::*;
use libloading::Library;
use tempfile::TempDir;

use super::logger::{LogEnvironment, LogRecord};
use crate::model_description::{
    ModelDescription, ModelDescriptionError, ScalarVariable, path_to_file_uri,
};
use crate::slave::{Slave, SlaveError, Status};

/// Resolves one symbol of `lib` as the function type of its table field.
///
/// # Safety
/// `lib` must be an FMI 2.0 shared library: the symbol found under `name` is trusted to have
/// the standard's C signature `T`.
unsafe fn symbol<T: Copy>(lib: &Library, name: &'static str) -> Result<T, LoadError> {
    let mut c_name = Vec::with_capacity(name.len() + 1);
    c_name.extend_from_slice(name.as_bytes());
    c_name.push(0);
    // SAFETY: the caller vouches for the signature; the pointer is copied out and `lib`
    // outlives it (both sit in FmuShared).
    match unsafe { lib.get::<T>(&c_name) } {
        Ok(s) => Ok(*s),
        Err(e) => Err(LoadError::MissingSymbol {
            symbol: name,
            message: e.to_string(),
        }),
    }
}

/// Resolves all 34 functions of the table declared by `fmi2-api`.
///
/// # Safety
/// As for [`symbol`], for every function.
unsafe fn load_functions(lib: &Library) -> Result<Fmi2Functions, LoadError> {
    macro_rules! resolve {
        ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
            Fmi2Functions {
                // SAFETY: the caller's contract.
                $($name: unsafe { symbol::<$ty>(lib, stringify!($name)) }?,)*
            }
        };
    }
    Ok(fmi2_api::with_fmi2_functions!(resolve))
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

/// What the logger of one instance keeps: the last message logged with a status other than
/// OK, attached to the error of a failing call.
#[derive(Default)]
struct LastProblem(Mutex<String>);

impl LastProblem {
    fn take(&self) -> String {
        self.0
            .lock()
            .map(|mut s| std::mem::take(&mut *s))
            .unwrap_or_default()
    }
}

/// The handler of one instance's messages: forwards them to `log` (target `fmu`, the level
/// from the status) and keeps the last problem.
fn instance_handler(name: String, last: Arc<LastProblem>) -> impl Fn(&LogRecord) + Send + Sync {
    move |r| {
        let status = Status::from_raw(r.status);
        let level = match status {
            Status::Ok | Status::Pending => log::Level::Info,
            Status::Warning | Status::Discard => log::Level::Warn,
            Status::Error | Status::Fatal | Status::Invalid(_) => log::Level::Error,
        };
        let instance = match r.instance.as_deref() {
            Some(i) if !i.is_empty() => i,
            _ => &name,
        };
        let category = r.category.as_deref().unwrap_or("");
        log::log!(target: "fmu", level, "[{instance}] [{category}] {}", r.text);
        if status != Status::Ok
            && let Ok(mut l) = last.0.lock()
        {
            l.clone_from(&r.text);
        }
    }
}

fn c_str_lossy(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: the FMU hands us NUL-terminated strings valid until its next call.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

// ---- the loaded FMU --------------------------------------------------------------------------

/// Everything that must outlive every instance. Field order is drop order: the library is
/// unloaded before the unpacked directory is removed.
struct FmuShared {
    api: Fmi2Functions,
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
            .prefix("cosim-fmu-")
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
        let api = unsafe { load_functions(&lib) }?;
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
        c_str_lossy(unsafe { (self.shared.api.fmi2GetVersion)() })
    }

    /// `fmi2GetTypesPlatform()` (should be `"default"`).
    pub fn types_platform(&self) -> String {
        // SAFETY: as for `version`.
        c_str_lossy(unsafe { (self.shared.api.fmi2GetTypesPlatform)() })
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
        let last_problem = Arc::new(LastProblem::default());
        let log_env = LogEnvironment::new(instance_handler(
            instance_name.to_owned(),
            last_problem.clone(),
        ));
        let callbacks = Box::new(log_env.callbacks());
        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and the
        // environment it points to are boxed and kept in the instance until after
        // fmi2FreeInstance.
        let component = unsafe {
            (self.shared.api.fmi2Instantiate)(
                name_c.as_ptr(),
                fmi2CoSimulation,
                guid_c.as_ptr(),
                uri_c.as_ptr(),
                &*callbacks,
                if visible { fmi2True } else { fmi2False },
                if logging_on { fmi2True } else { fmi2False },
            )
        };
        if component.is_null() {
            let last = last_problem.take();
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
            last_problem,
            fmu: self.clone(),
        })
    }
}

/// One `fmi2Component`, freed with `fmi2FreeInstance` on drop.
pub struct FmuInstance {
    component: fmi2Component,
    name: String,
    fatal: bool,
    can_vary: bool,
    bool_scratch: Vec<fmi2Boolean>,
    _callbacks: Box<fmi2CallbackFunctions>,
    _log_env: LogEnvironment,
    last_problem: Arc<LastProblem>,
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

    fn api(&self) -> &Fmi2Functions {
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
    fn status(&mut self, call: &'static str, raw: fmi2Status) -> Result<Status, SlaveError> {
        let status = Status::from_raw(raw);
        if status.is_success() {
            return Ok(status);
        }
        if status == Status::Fatal {
            self.fatal = true;
        }
        let message = self.last_problem.take();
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
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let on = if logging_on { fmi2True } else { fmi2False };
        let p = if ptrs.is_empty() {
            std::ptr::null()
        } else {
            ptrs.as_ptr()
        };
        // SAFETY: `p` points to `ptrs.len()` valid C strings (or is NULL with 0).
        let raw = unsafe { (self.api().fmi2SetDebugLogging)(self.component, on, ptrs.len(), p) };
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
        let (td, tol) = tolerance.map_or((fmi2False, 0.0), |t| (fmi2True, t));
        let (sd, stop) = stop_time.map_or((fmi2False, 0.0), |t| (fmi2True, t));
        // SAFETY: plain values.
        let raw = unsafe {
            (self.api().fmi2SetupExperiment)(self.component, td, tol, start_time, sd, stop)
        };
        self.status(CALL, raw)
    }

    fn simple(
        &mut self,
        call: &'static str,
        f: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    ) -> Result<Status, SlaveError> {
        self.guard(call)?;
        // SAFETY: `component` is the live instance.
        let raw = unsafe { f(self.component) };
        self.status(call, raw)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Status, SlaveError> {
        self.simple("fmi2Reset", self.api().fmi2Reset)
    }

    /// `fmi2GetString`: copies the strings (the FMU's pointers die at the next call).
    pub fn get_string(&mut self, vr: &[u32]) -> Result<Vec<String>, SlaveError> {
        const CALL: &str = "fmi2GetString";
        self.guard(CALL)?;
        let mut ptrs: Vec<fmi2String> = vec![std::ptr::null(); vr.len()];
        // SAFETY: `ptrs` has exactly `vr.len()` slots.
        let raw = unsafe {
            (self.api().fmi2GetString)(self.component, vr.as_ptr(), vr.len(), ptrs.as_mut_ptr())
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
            (self.api().fmi2GetRealStatus)(self.component, fmi2LastSuccessfulTime, &mut t)
        };
        self.status(CALL, raw)?;
        Ok(t)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> Result<bool, SlaveError> {
        const CALL: &str = "fmi2GetBooleanStatus";
        self.guard(CALL)?;
        let mut b: fmi2Boolean = fmi2False;
        // SAFETY: `b` is a valid out-pointer.
        let raw =
            unsafe { (self.api().fmi2GetBooleanStatus)(self.component, fmi2Terminated, &mut b) };
        self.status(CALL, raw)?;
        Ok(b != fmi2False)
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
            self.api().fmi2EnterInitializationMode,
        )
        .map(drop)
    }

    fn exit_initialization_mode(&mut self) -> Result<(), SlaveError> {
        self.simple(
            "fmi2ExitInitializationMode",
            self.api().fmi2ExitInitializationMode,
        )
        .map(drop)
    }

    fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetReal";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements.
        let raw = unsafe {
            (self.api().fmi2SetReal)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn get_real(&mut self, vr: &[u32], values: &mut [f64]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2GetReal";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements.
        let raw = unsafe {
            (self.api().fmi2GetReal)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn set_integer(&mut self, vr: &[u32], values: &[i32]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetInteger";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements; i32 is C int.
        let raw = unsafe {
            (self.api().fmi2SetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn get_integer(&mut self, vr: &[u32], values: &mut [i32]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2GetInteger";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        // SAFETY: both arrays have `vr.len()` elements; i32 is C int.
        let raw = unsafe {
            (self.api().fmi2GetInteger)(self.component, vr.as_ptr(), vr.len(), values.as_mut_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn set_boolean(&mut self, vr: &[u32], values: &[bool]) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2SetBoolean";
        self.guard(CALL)?;
        check_len(CALL, vr.len(), values.len())?;
        self.bool_scratch.clear();
        self.bool_scratch
            .extend(values.iter().map(|&b| if b { fmi2True } else { fmi2False }));
        // SAFETY: both arrays have `vr.len()` elements of the C types.
        let raw = unsafe {
            (self.api().fmi2SetBoolean)(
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
        self.bool_scratch.resize(vr.len(), fmi2False);
        // SAFETY: both arrays have `vr.len()` elements of the C types.
        let raw = unsafe {
            (self.api().fmi2GetBoolean)(
                self.component,
                vr.as_ptr(),
                vr.len(),
                self.bool_scratch.as_mut_ptr(),
            )
        };
        self.status(CALL, raw)?;
        for (v, &b) in values.iter_mut().zip(&self.bool_scratch) {
            *v = b != fmi2False;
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
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: both arrays have `vr.len()` elements; the strings outlive the call.
        let raw = unsafe {
            (self.api().fmi2SetString)(self.component, vr.as_ptr(), vr.len(), ptrs.as_ptr())
        };
        self.status(CALL, raw).map(drop)
    }

    fn do_step(&mut self, t: f64, h: f64) -> Result<(), SlaveError> {
        const CALL: &str = "fmi2DoStep";
        self.guard(CALL)?;
        // SAFETY: plain values.
        let raw = unsafe { (self.api().fmi2DoStep)(self.component, t, h, fmi2True) };
        self.status(CALL, raw).map(drop)
    }

    fn terminate(&mut self) -> Result<(), SlaveError> {
        self.simple("fmi2Terminate", self.api().fmi2Terminate)
            .map(drop)
    }
}

impl Drop for FmuInstance {
    fn drop(&mut self) {
        if !self.fatal {
            // SAFETY: `component` came from fmi2Instantiate and is freed exactly once; the
            // callback boxes are dropped only after this call returns.
            unsafe { (self.api().fmi2FreeInstance)(self.component) };
        }
    }
}
