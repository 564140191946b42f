//! Loading the three FMUs' shared libraries (never linking them: they export the same symbols)
//! and calling their 34 functions through typed pointers, counting every call.

use crate::ffi::*;
use crate::md::ModelDescription;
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

/// The 34 functions of the common and Co-Simulation API, in the standard's order.
pub const FUNCTIONS: [&str; 34] = [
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

/// Typed pointers to the 34 functions.
#[allow(missing_docs)]
#[derive(Clone, Copy, Debug)]
pub struct Api {
    pub get_types_platform: GetTypesPlatform,
    pub get_version: GetVersion,
    pub set_debug_logging: SetDebugLogging,
    pub instantiate: Instantiate,
    pub free_instance: FreeInstance,
    pub setup_experiment: SetupExperiment,
    pub enter_initialization_mode: Simple,
    pub exit_initialization_mode: Simple,
    pub terminate: Simple,
    pub reset: Simple,
    pub get_real: GetT<fmi2Real>,
    pub get_integer: GetT<fmi2Integer>,
    pub get_boolean: GetT<fmi2Boolean>,
    pub get_string: GetT<fmi2String>,
    pub set_real: SetT<fmi2Real>,
    pub set_integer: SetT<fmi2Integer>,
    pub set_boolean: SetT<fmi2Boolean>,
    pub set_string: SetT<fmi2String>,
    pub get_fmu_state: StatePtr,
    pub set_fmu_state: SetFmuState,
    pub free_fmu_state: StatePtr,
    pub serialized_fmu_state_size: SerializedSize,
    pub serialize_fmu_state: Serialize,
    pub deserialize_fmu_state: DeSerialize,
    pub get_directional_derivative: GetDirectionalDerivative,
    pub set_real_input_derivatives: SetRealInputDerivatives,
    pub get_real_output_derivatives: GetRealOutputDerivatives,
    pub do_step: DoStep,
    pub cancel_step: Simple,
    pub get_status: GetStatusT<fmi2Status>,
    pub get_real_status: GetStatusT<fmi2Real>,
    pub get_integer_status: GetStatusT<fmi2Integer>,
    pub get_boolean_status: GetStatusT<fmi2Boolean>,
    pub get_string_status: GetStatusT<fmi2String>,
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
    pub api: Api,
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
    let md = match ModelDescription::load(&model_description_path(kind)) {
        Ok(md) => md,
        Err(e) => panic!("{e}"),
    };
    // SAFETY: loading our own FMU library runs no initialisers beyond Rust's std set-up.
    let lib = match unsafe { Library::new(&path) } {
        Ok(l) => l,
        Err(e) => panic!("cannot load {}: {e}", path.display()),
    };
    let p = path.as_path();
    let api = Api {
        get_types_platform: resolve(&lib, p, "fmi2GetTypesPlatform"),
        get_version: resolve(&lib, p, "fmi2GetVersion"),
        set_debug_logging: resolve(&lib, p, "fmi2SetDebugLogging"),
        instantiate: resolve(&lib, p, "fmi2Instantiate"),
        free_instance: resolve(&lib, p, "fmi2FreeInstance"),
        setup_experiment: resolve(&lib, p, "fmi2SetupExperiment"),
        enter_initialization_mode: resolve(&lib, p, "fmi2EnterInitializationMode"),
        exit_initialization_mode: resolve(&lib, p, "fmi2ExitInitializationMode"),
        terminate: resolve(&lib, p, "fmi2Terminate"),
        reset: resolve(&lib, p, "fmi2Reset"),
        get_real: resolve(&lib, p, "fmi2GetReal"),
        get_integer: resolve(&lib, p, "fmi2GetInteger"),
        get_boolean: resolve(&lib, p, "fmi2GetBoolean"),
        get_string: resolve(&lib, p, "fmi2GetString"),
        set_real: resolve(&lib, p, "fmi2SetReal"),
        set_integer: resolve(&lib, p, "fmi2SetInteger"),
        set_boolean: resolve(&lib, p, "fmi2SetBoolean"),
        set_string: resolve(&lib, p, "fmi2SetString"),
        get_fmu_state: resolve(&lib, p, "fmi2GetFMUstate"),
        set_fmu_state: resolve(&lib, p, "fmi2SetFMUstate"),
        free_fmu_state: resolve(&lib, p, "fmi2FreeFMUstate"),
        serialized_fmu_state_size: resolve(&lib, p, "fmi2SerializedFMUstateSize"),
        serialize_fmu_state: resolve(&lib, p, "fmi2SerializeFMUstate"),
        deserialize_fmu_state: resolve(&lib, p, "fmi2DeSerializeFMUstate"),
        get_directional_derivative: resolve(&lib, p, "fmi2GetDirectionalDerivative"),
        set_real_input_derivatives: resolve(&lib, p, "fmi2SetRealInputDerivatives"),
        get_real_output_derivatives: resolve(&lib, p, "fmi2GetRealOutputDerivatives"),
        do_step: resolve(&lib, p, "fmi2DoStep"),
        cancel_step: resolve(&lib, p, "fmi2CancelStep"),
        get_status: resolve(&lib, p, "fmi2GetStatus"),
        get_real_status: resolve(&lib, p, "fmi2GetRealStatus"),
        get_integer_status: resolve(&lib, p, "fmi2GetIntegerStatus"),
        get_boolean_status: resolve(&lib, p, "fmi2GetBooleanStatus"),
        get_string_status: resolve(&lib, p, "fmi2GetStringStatus"),
    };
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
        static_str(unsafe { (self.api.get_types_platform)() })
    }
    pub fn get_version(&self) -> Option<String> {
        count_call();
        // SAFETY: as above.
        static_str(unsafe { (self.api.get_version)() })
    }
    pub unsafe fn set_debug_logging(
        &self,
        c: fmi2Component,
        on: fmi2Boolean,
        n: usize,
        cats: *const fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_debug_logging)(c, on, n, cats) }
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
        unsafe { (self.api.instantiate)(name, ty, guid, resources, functions, visible, logging_on) }
    }
    pub unsafe fn free_instance(&self, c: fmi2Component) {
        count_call();
        unsafe { (self.api.free_instance)(c) }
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
            (self.api.setup_experiment)(c, tolerance_defined, tolerance, start, stop_defined, stop)
        }
    }
    pub unsafe fn enter_initialization_mode(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.enter_initialization_mode)(c) }
    }
    pub unsafe fn exit_initialization_mode(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.exit_initialization_mode)(c) }
    }
    pub unsafe fn terminate(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.terminate)(c) }
    }
    pub unsafe fn reset(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.reset)(c) }
    }
    pub unsafe fn cancel_step(&self, c: fmi2Component) -> fmi2Status {
        count_call();
        unsafe { (self.api.cancel_step)(c) }
    }
    pub unsafe fn get_real(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_real)(c, vr, n, v) }
    }
    pub unsafe fn get_integer(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_integer)(c, vr, n, v) }
    }
    pub unsafe fn get_boolean(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_boolean)(c, vr, n, v) }
    }
    pub unsafe fn get_string(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *mut fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_string)(c, vr, n, v) }
    }
    pub unsafe fn set_real(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_real)(c, vr, n, v) }
    }
    pub unsafe fn set_integer(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_integer)(c, vr, n, v) }
    }
    pub unsafe fn set_boolean(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_boolean)(c, vr, n, v) }
    }
    pub unsafe fn set_string(
        &self,
        c: fmi2Component,
        vr: *const u32,
        n: usize,
        v: *const fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_string)(c, vr, n, v) }
    }
    pub unsafe fn get_fmu_state(&self, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_fmu_state)(c, s) }
    }
    pub unsafe fn set_fmu_state(&self, c: fmi2Component, s: fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.set_fmu_state)(c, s) }
    }
    pub unsafe fn free_fmu_state(&self, c: fmi2Component, s: *mut fmi2FMUstate) -> fmi2Status {
        count_call();
        unsafe { (self.api.free_fmu_state)(c, s) }
    }
    pub unsafe fn serialized_fmu_state_size(
        &self,
        c: fmi2Component,
        s: fmi2FMUstate,
        size: *mut usize,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.serialized_fmu_state_size)(c, s, size) }
    }
    pub unsafe fn serialize_fmu_state(
        &self,
        c: fmi2Component,
        s: fmi2FMUstate,
        b: *mut fmi2Byte,
        size: usize,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.serialize_fmu_state)(c, s, b, size) }
    }
    pub unsafe fn deserialize_fmu_state(
        &self,
        c: fmi2Component,
        b: *const fmi2Byte,
        size: usize,
        s: *mut fmi2FMUstate,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.deserialize_fmu_state)(c, b, size, s) }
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
            (self.api.get_directional_derivative)(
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
        unsafe { (self.api.set_real_input_derivatives)(c, vr, n, order, v) }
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
        unsafe { (self.api.get_real_output_derivatives)(c, vr, n, order, v) }
    }
    pub unsafe fn do_step(
        &self,
        c: fmi2Component,
        t: f64,
        h: f64,
        no_set_prior: fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.do_step)(c, t, h, no_set_prior) }
    }
    pub unsafe fn get_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2Status,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_status)(c, k, v) }
    }
    pub unsafe fn get_real_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut f64,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_real_status)(c, k, v) }
    }
    pub unsafe fn get_integer_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut i32,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_integer_status)(c, k, v) }
    }
    pub unsafe fn get_boolean_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2Boolean,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_boolean_status)(c, k, v) }
    }
    pub unsafe fn get_string_status(
        &self,
        c: fmi2Component,
        k: fmi2StatusKind,
        v: *mut fmi2String,
    ) -> fmi2Status {
        count_call();
        unsafe { (self.api.get_string_status)(c, k, v) }
    }
}
