//! Loading the three FMUs' shared libraries (never linking them: they export the same symbols)
//! and calling their 34 functions through typed pointers, counting every call.

use crate::ffi::*;
use crate::md::{ModelDescription, load as load_md};
use libloading::Library;
use std::cell::Cell;
use std::ffi::{CStr, c_char};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;
use std::sync::atomic::{AtomicU64, Ordering};

/// The three FMUs of qddot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// `FlexibleJointArm` (crate `plant-fmu`, library `plant_fmu`).
    Plant,
    /// `JointStateEstimator` (crate `estimator-fmu`, library `estimator_fmu`).
    Estimator,
    /// `JointTrajectory` (crate `trajectory-fmu`, library `trajectory_fmu`).
    Trajectory,
}

impl Kind {
    /// All three.
    pub const ALL: [Kind; 3] = [Kind::Plant, Kind::Estimator, Kind::Trajectory];

    /// The `[lib] name` of the crate.
    pub fn lib_name(self) -> &'static str {
        match self {
            Kind::Plant => "plant_fmu",
            Kind::Estimator => "estimator_fmu",
            Kind::Trajectory => "trajectory_fmu",
        }
    }
    /// The modelIdentifier.
    pub fn model_identifier(self) -> &'static str {
        match self {
            Kind::Plant => "FlexibleJointArm",
            Kind::Estimator => "JointStateEstimator",
            Kind::Trajectory => "JointTrajectory",
        }
    }
}

/// The command that builds the libraries the tests load.
pub const BUILD_COMMAND: &str =
    "cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu";

/// The repository root (this package's manifest directory).
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Cargo's target directory: `CARGO_TARGET_DIR` (relative to the repository root if relative)
/// or `<repo>/target`.
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) if !d.is_empty() => {
            let p = PathBuf::from(d);
            if p.is_absolute() {
                p
            } else {
                repo_root().join(p)
            }
        }
        _ => repo_root().join("target"),
    }
}

/// Where the shared library of `kind` is: `$QDDOT_FMU_LIB_DIR/lib<name>.so` if that variable is
/// set, otherwise `<target>/release/lib<name>.so`.
pub fn library_path(kind: Kind) -> PathBuf {
    let file = format!("lib{}.so", kind.lib_name());
    match std::env::var_os("QDDOT_FMU_LIB_DIR") {
        Some(d) if !d.is_empty() => PathBuf::from(d).join(file),
        _ => target_dir().join("release").join(file),
    }
}

/// The committed modelDescription of `kind`.
pub fn model_description_path(kind: Kind) -> PathBuf {
    repo_root()
        .join("modelDescription")
        .join(format!("{}.xml", kind.model_identifier()))
}

/// A loaded FMU: its library (kept loaded for the whole process), functions and description.
#[derive(Debug)]
pub struct Fmu {
    /// Which one.
    pub kind: Kind,
    /// The library file.
    pub path: PathBuf,
    /// Its committed modelDescription.
    pub md: ModelDescription,
    /// The functions.
    pub api: Fmi2Functions,
    _lib: Library,
}

thread_local! {
    static THREAD_CALLS: Cell<u64> = const { Cell::new(0) };
}
static TOTAL_CALLS: AtomicU64 = AtomicU64::new(0);

/// Count one C-API call.
#[inline]
pub fn count_call() {
    THREAD_CALLS.with(|c| c.set(c.get() + 1));
    TOTAL_CALLS.fetch_add(1, Ordering::Relaxed);
}

/// C-API calls made by this thread so far.
pub fn thread_calls() -> u64 {
    THREAD_CALLS.with(Cell::get)
}

/// C-API calls made by the whole process so far.
pub fn total_calls() -> u64 {
    TOTAL_CALLS.load(Ordering::Relaxed)
}

fn resolve<T: Copy>(lib: &Library, path: &Path, name: &str) -> T {
    let sym = format!("{name}\0");
    // SAFETY: the symbol is an FMI 2.0 function whose C type is T (the ABI test checks the
    // types against the standard's headers); the library stays loaded for the whole process.
    match unsafe { lib.get::<T>(sym.as_bytes()) } {
        Ok(f) => *f,
        Err(e) => panic!("{} does not export {name}: {e}", path.display()),
    }
}

fn load(kind: Kind) -> Fmu {
    let path = library_path(kind);
    if !path.is_file() {
        panic!(
            "{} is missing: the end-to-end tests load the FMUs' shared libraries. Build them with\n    {BUILD_COMMAND}\n(or set QDDOT_FMU_LIB_DIR to the directory that holds lib{}.so)",
            path.display(),
            kind.lib_name()
        );
    }
    let md = match load_md(&model_description_path(kind)) {
        Ok(md) => md,
        Err(e) => panic!("{e}"),
    };
    // SAFETY: loading our own FMU library runs no initialisers beyond Rust's std set-up.
    let lib = match unsafe { Library::new(&path) } {
        Ok(l) => l,
        Err(e) => panic!("cannot load {}: {e}", path.display()),
    };
    let p = path.as_path();
    macro_rules! resolve_all {
        ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
            Fmi2Functions { $($name: resolve::<$ty>(&lib, p, stringify!($name)),)* }
        };
    }
    let api = fmi2_api::with_fmi2_functions!(resolve_all);
    Fmu {
        kind,
        path,
        md,
        api,
        _lib: lib,
    }
}

/// The FMU of `kind`, loaded once per process. Panics, naming the build command, if its
/// library is missing.
pub fn fmu(kind: Kind) -> &'static Fmu {
    static CELLS: [OnceLock<Fmu>; 3] = [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    let i = match kind {
        Kind::Plant => 0,
        Kind::Estimator => 1,
        Kind::Trajectory => 2,
    };
    CELLS[i].get_or_init(|| load(kind))
}

fn static_str(p: fmi2String) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the two version functions return static NUL-terminated strings.
        Some(
            unsafe { CStr::from_ptr(p as *const c_char) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// Every function as a counted `unsafe` method with the C signature: the caller supplies the
/// pointers and answers for them exactly as a master would (NULL is allowed wherever the
/// standard lets a master pass it, and wherever a test checks that the FMU refuses it).
#[allow(missing_docs, clippy::missing_safety_doc, clippy::too_many_arguments)]
impl Fmu {
    pub fn get_types_platform(&self) -> Option<String> {
        count_call();
        // SAFETY: no arguments; returns a static string.
        static_str(unsafe { (self.api.fmi2GetTypesPlatform)() })
    }
    pub fn get_version(&self) -> Option<String> {
        count_call();
        // SAFETY: as above.
        static_str(unsafe { (self.api.fmi2GetVersion)() })
    }
    pub unsafe fn set_debug_logging(
        &self,
        c: fmi2Component,
        on: fmi2Boolean,
        n: usize,
        cats: *const fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetDebugLogging)(c, on, n, cats) }
    }
    pub unsafe fn instantiate(
        &self,
        name: fmi2String,
        ty: fmi2Type,
        guid: fmi2String,
        resources: fmi2String,
        functions: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> fmi2Component {
        count_call();
        unsafe {
            (self.api.fmi2Instantiate)(name, ty, guid, resources, functions, visible, logging_on)
        }
    }
    pub unsafe fn free_instance(&self, c: fmi2Component) {
        count_call();
        unsafe { (self.api.fmi2FreeInstance)(c) }
    }
    pub unsafe fn setup_experiment(
        &self,
        c: fmi2Component,
        tolerance_defined: fmi2Boolean,
        tolerance: f64,
        start: f64,
        stop_defined: fmi2Boolean,
        stop: f64,
    ) -> fmi2Status {
        count_call();
        unsafe {
            (self.api.fmi2SetupExperiment)(
                c,
                tolerance_defined,
                tolerance,
                start,
                stop_defined,
                stop,
            )
        }
    }
    pub unsafe fn enter_initialization_mode(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2EnterInitializationMode)(c) }
    }
    pub unsafe fn exit_initialization_mode(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2ExitInitializationMode)(c) }
    }
    pub unsafe fn terminate(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2Terminate)(c) }
    }
    pub unsafe fn reset(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2Reset)(c) }
    }
    pub unsafe fn cancel_step(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2CancelStep)(c) }
    }
    pub unsafe fn get_real(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetReal)(c, vr, n, v) }
    }
    pub unsafe fn get_integer(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetInteger)(c, vr, n, v) }
    }
    pub unsafe fn get_boolean(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetBoolean)(c, vr, n, v) }
    }
    pub unsafe fn get_string(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetString)(c, vr, n, v) }
    }
    pub unsafe fn set_real(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetReal)(c, vr, n, v) }
    }
    pub unsafe fn set_integer(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetInteger)(c, vr, n, v) }
    }
    pub unsafe fn set_boolean(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetBoolean)(c, vr, n, v) }
    }
    pub unsafe fn set_string(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetString)(c, vr, n, v) }
    }
    pub unsafe fn get_fmu_state(&self, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetFMUstate)(c, s) }
    }
    pub unsafe fn set_fmu_state(&self, c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetFMUstate)(c, s) }
    }
    pub unsafe fn free_fmu_state(&self, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2FreeFMUstate)(c, s) }
    }
    pub unsafe fn serialized_fmu_state_size(
        &self,
        c: fmi2Component,
        s: fmi2FMUstate,
        size: *mut usize,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SerializedFMUstateSize)(c, s, size) }
    }
    pub unsafe fn serialize_fmu_state(
        &self,
        c: fmi2Component,
        s: fmi2FMUstate,
        b: *mut fmi2Byte,
        size: usize,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SerializeFMUstate)(c, s, b, size) }
    }
    pub unsafe fn deserialize_fmu_state(
        &self,
        c: fmi2Component,
        b: *const fmi2Byte,
        size: usize,
        s: *mut fmi2FMUstate,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2DeSerializeFMUstate)(c, b, size, s) }
    }
    pub unsafe fn get_directional_derivative(
        &self,
        c: fmi2Component,
        unknown: *const u32,
        n_unknown: usize,
        known: *const u32,
        n_known: usize,
        dv_known: *const f64,
        dv_unknown: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe {
            (self.api.fmi2GetDirectionalDerivative)(
                c, unknown, n_unknown, known, n_known, dv_known, dv_unknown,
            )
        }
    }
    pub unsafe fn set_real_input_derivatives(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        order: *const i32,
        v: *const f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2SetRealInputDerivatives)(c, vr, n, order, v) }
    }
    pub unsafe fn get_real_output_derivatives(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        order: *const i32,
        v: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetRealOutputDerivatives)(c, vr, n, order, v) }
    }
    pub unsafe fn do_step(
        &self,
        c: fmi2Component,
        t: f64,
        h: f64,
        no_set_prior: fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2DoStep)(c, t, h, no_set_prior) }
    }
    pub unsafe fn get_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2Status,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetStatus)(c, k, v) }
    }
    pub unsafe fn get_real_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetRealStatus)(c, k, v) }
    }
    pub unsafe fn get_integer_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetIntegerStatus)(c, k, v) }
    }
    pub unsafe fn get_boolean_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetBooleanStatus)(c, k, v) }
    }
    pub unsafe fn get_string_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.fmi2GetStringStatus)(c, k, v) }
    }
}
