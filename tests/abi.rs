//! The project's one declaration of the FMI 2.0 C interface (`fmu-src/fmi2-api`) against the
//! official headers (`fmi2FunctionTypes.h`, `fmi2TypesPlatform.h`, as bound by the `fmi-sys`
//! crate with bindgen): checked here once, for the export layer, the engine's importer and the
//! tests, which all use it.
//!
//! - The 34 function types of `fmi2-api` are compared, parameter by parameter, with the
//!   standard's `fmi2<Name>TYPE`: sizes, alignments, integer signedness, pointer constness and
//!   pointees, return types, variadics. The functions `fmi2::export_fmu!` emits have exactly
//!   those types (the macro checks it at compile time; it is expanded here over a tiny model),
//!   and every FMU crate exports through that macro and nothing else (checked from the sources).
//! - The typedefs, constants and the callbacks struct of `fmi2-api` are compared with the
//!   headers' too.
//! - Each built library exports exactly the 34 symbols (ELF dynamic symbol table, read with
//!   the `object` crate), and runs a short simulation called through the standard's types.
//!
//! One deliberate tolerance: the headers' C enums (`fmi2Status`, `fmi2Type`, `fmi2StatusKind`)
//! come out of bindgen as `unsigned int` (GCC's choice for an enum without negative values);
//! the layer declares them `int`. Both are 4-byte integers passed the same way, so they are
//! treated as equal wherever an enum can appear: directly as a parameter or return value, or
//! behind a mutable pointer (`fmi2Status*`). The only other unsigned int of the API,
//! `fmi2ValueReference`, always travels behind a `const` pointer, where signedness is compared
//! strictly.

use fmi_sys::fmi2 as std_h;
use qddot_tests::{Causality, Kind, Lookup, fmu};
use std::ffi::{c_char, c_int, c_uint, c_void};
use std::mem::{align_of, offset_of, size_of};

// ---------------------------------------------------------------------------------------------
// A structural description of C types.
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Debug, PartialEq, Eq)]
enum Desc {
    Void,
    Opaque,
    Int {
        size: usize,
        signed: bool,
    },
    Float {
        size: usize,
    },
    Ptr {
        mutable: bool,
        to: Box<Desc>,
    },
    Struct {
        size: usize,
        align: usize,
        fields: Vec<(usize, Desc)>,
    },
    Fn {
        params: Vec<Desc>,
        ret: Box<Desc>,
        variadic: bool,
    },
    Nullable(Box<Desc>),
}

trait CType {
    fn desc() -> Desc;
}

macro_rules! int {
    ($($t:ty),*) => {$(
        impl CType for $t {
            fn desc() -> Desc {
                Desc::Int { size: size_of::<$t>(), signed: <$t>::MIN != 0 }
            }
        }
    )*};
}
int!(i8, u8, i16, u16, i32, u32, i64, u64, usize, isize);

impl CType for bool {
    fn desc() -> Desc {
        // A Rust bool is one byte, not C's int.
        Desc::Int {
            size: 1,
            signed: false,
        }
    }
}
impl CType for f64 {
    fn desc() -> Desc {
        Desc::Float { size: 8 }
    }
}
impl CType for () {
    fn desc() -> Desc {
        Desc::Void
    }
}
impl CType for c_void {
    fn desc() -> Desc {
        Desc::Opaque
    }
}
impl<T: CType> CType for *const T {
    fn desc() -> Desc {
        Desc::Ptr {
            mutable: false,
            to: Box::new(T::desc()),
        }
    }
}
impl<T: CType> CType for *mut T {
    fn desc() -> Desc {
        Desc::Ptr {
            mutable: true,
            to: Box::new(T::desc()),
        }
    }
}
impl<F: CType> CType for Option<F> {
    fn desc() -> Desc {
        assert_eq!(
            size_of::<Option<F>>(),
            size_of::<usize>(),
            "a nullable function pointer"
        );
        Desc::Nullable(Box::new(F::desc()))
    }
}

macro_rules! fn_desc {
    ($($a:ident),*) => {
        impl<R: CType, $($a: CType),*> CType for unsafe extern "C" fn($($a),*) -> R {
            fn desc() -> Desc {
                Desc::Fn { params: vec![$($a::desc()),*], ret: Box::new(R::desc()), variadic: false }
            }
        }
        impl<R: CType, $($a: CType),*> CType for extern "C" fn($($a),*) -> R {
            fn desc() -> Desc {
                Desc::Fn { params: vec![$($a::desc()),*], ret: Box::new(R::desc()), variadic: false }
            }
        }
    };
}
fn_desc!();
fn_desc!(A);
fn_desc!(A, B);
fn_desc!(A, B, C);
fn_desc!(A, B, C, D);
fn_desc!(A, B, C, D, E);
fn_desc!(A, B, C, D, E, F);
fn_desc!(A, B, C, D, E, F, G);

/// The logger: `void (*)(env, instanceName, status, category, message, ...)`.
impl<A: CType, B: CType, C: CType, D: CType, E: CType> CType
    for unsafe extern "C" fn(A, B, C, D, E, ...)
{
    fn desc() -> Desc {
        Desc::Fn {
            params: vec![A::desc(), B::desc(), C::desc(), D::desc(), E::desc()],
            ret: Box::new(Desc::Void),
            variadic: true,
        }
    }
}

macro_rules! callbacks_desc {
    ($t:ty) => {
        impl CType for $t {
            fn desc() -> Desc {
                fn field<T: CType>(_: fn(&$t) -> &T) -> Desc {
                    T::desc()
                }
                Desc::Struct {
                    size: size_of::<$t>(),
                    align: align_of::<$t>(),
                    fields: vec![
                        (offset_of!($t, logger), field(|s| &s.logger)),
                        (offset_of!($t, allocateMemory), field(|s| &s.allocateMemory)),
                        (offset_of!($t, freeMemory), field(|s| &s.freeMemory)),
                        (offset_of!($t, stepFinished), field(|s| &s.stepFinished)),
                        (
                            offset_of!($t, componentEnvironment),
                            field(|s| &s.componentEnvironment),
                        ),
                    ],
                }
            }
        }
    };
}
callbacks_desc!(fmi2::ffi::fmi2CallbackFunctions);
callbacks_desc!(std_h::fmi2CallbackFunctions);

fn desc_of<T: CType>(_: &T) -> Desc {
    T::desc()
}

/// Compare `ours` with the standard's `theirs`; `path` names the position for messages.
fn compare(ours: &Desc, theirs: &Desc, under_const: bool, path: &str, out: &mut Vec<String>) {
    use Desc::*;
    match (ours, theirs) {
        (
            Int {
                size: a,
                signed: sa,
            },
            Int {
                size: b,
                signed: sb,
            },
        ) => {
            let enum_position = !under_const && *a == 4 && *b == 4 && !*sb;
            if a != b || (sa != sb && !enum_position) {
                out.push(format!("{path}: ours {ours:?}, the header's {theirs:?}"));
            }
        }
        (
            Ptr {
                mutable: ma,
                to: ta,
            },
            Ptr {
                mutable: mb,
                to: tb,
            },
        ) => {
            if ma != mb {
                out.push(format!(
                    "{path}: ours is a {} pointer, the header's a {} one",
                    if *ma { "mutable" } else { "const" },
                    if *mb { "mutable" } else { "const" }
                ));
            }
            compare(ta, tb, under_const || !*mb, &format!("{path}*"), out);
        }
        (Nullable(a), Nullable(b)) => compare(a, b, under_const, path, out),
        (
            Fn {
                params: pa,
                ret: ra,
                variadic: va,
            },
            Fn {
                params: pb,
                ret: rb,
                variadic: vb,
            },
        ) => {
            if va != vb {
                out.push(format!("{path}: variadic ours {va}, header {vb}"));
            }
            if pa.len() != pb.len() {
                out.push(format!(
                    "{path}: {} parameters, the header has {}",
                    pa.len(),
                    pb.len()
                ));
                return;
            }
            for (k, (a, b)) in pa.iter().zip(pb).enumerate() {
                compare(a, b, false, &format!("{path}(param {k})"), out);
            }
            compare(ra, rb, false, &format!("{path}(return)"), out);
        }
        (
            Struct {
                size: sa,
                align: aa,
                fields: fa,
            },
            Struct {
                size: sb,
                align: ab,
                fields: fb,
            },
        ) => {
            if sa != sb || aa != ab || fa.len() != fb.len() {
                out.push(format!(
                    "{path}: struct size/align/fields {sa}/{aa}/{} vs {sb}/{ab}/{}",
                    fa.len(),
                    fb.len()
                ));
                return;
            }
            for (k, ((oa, da), (ob, db))) in fa.iter().zip(fb).enumerate() {
                if oa != ob {
                    out.push(format!("{path}.field{k}: offset {oa} vs {ob}"));
                }
                compare(da, db, under_const, &format!("{path}.field{k}"), out);
            }
        }
        (a, b) if a == b => {}
        _ => out.push(format!("{path}: ours {ours:?}, the header's {theirs:?}")),
    }
}

// ---------------------------------------------------------------------------------------------
// The macro's output, over a model that only exists here.
// ---------------------------------------------------------------------------------------------

mod probe {
    use fmi2::{
        Context, Interface, InterfaceBuilder, Log, Model, ModelError, StepOutcome, Values, Var,
    };
    use serde::{Deserialize, Serialize};
    use std::sync::OnceLock;

    /// y = t: one output, so that the expansion is a complete FMU.
    #[derive(Clone, Debug, Default, Serialize, Deserialize)]
    pub struct Probe;

    fn table() -> &'static Interface {
        static T: OnceLock<Interface> = OnceLock::new();
        T.get_or_init(|| {
            let mut b = InterfaceBuilder::new("Probe", "ABI probe");
            b.real(Var::real_output("y"));
            b.build()
        })
    }

    impl Model for Probe {
        fn interface(_: &Context) -> Result<&'static Interface, ModelError> {
            Ok(table())
        }
        fn instantiate(_: &Context) -> Result<Self, ModelError> {
            Ok(Probe)
        }
        fn initialize(
            &mut self,
            _: &mut Values,
            _: f64,
            _: &mut dyn Log,
        ) -> Result<(), ModelError> {
            Ok(())
        }
        fn do_step(
            &mut self,
            _: &mut Values,
            _: f64,
            _: f64,
            _: &mut dyn Log,
        ) -> Result<StepOutcome, ModelError> {
            Ok(StepOutcome::Completed)
        }
    }
}

fmi2::export_fmu!(probe::Probe);

/// `(name, the type fmi2-api declares, the standard's TYPE)` for each of the 34 functions,
/// from the one list of `fmi2-api` (the export macro checks at compile time that every function
/// it emits has the declared type: expanding it over the probe above compiles only if so).
fn declared_pairs() -> Vec<(&'static str, Desc, Desc)> {
    macro_rules! pairs {
        ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
            vec![$((
                stringify!($name),
                <fmi2_api::$ty as CType>::desc(),
                <std_h::$ty as CType>::desc(),
            )),*]
        };
    }
    fmi2_api::with_fmi2_functions!(pairs)
}

#[test]
fn declared_function_types_match_the_standard_headers() {
    let pairs = declared_pairs();
    assert_eq!(pairs.len(), 34);
    let names: Vec<&str> = pairs.iter().map(|p| p.0).collect();
    assert_eq!(
        names,
        fmi2_api::FUNCTION_NAMES,
        "the 34 common + Co-Simulation functions"
    );
    let mut problems = Vec::new();
    for (name, ours, theirs) in &pairs {
        let Desc::Nullable(theirs) = theirs else {
            panic!("{name}TYPE is not a function pointer")
        };
        compare(ours, theirs, false, name, &mut problems);
    }
    assert!(
        problems.is_empty(),
        "ABI mismatches:\n{}",
        problems.join("\n")
    );
}

#[test]
fn the_comparison_catches_a_wrong_type() {
    // The checker itself: a Rust bool for fmi2Boolean, a const/mut swap and a signed value
    // reference must all be reported.
    let mut p = Vec::new();
    let wrong_bool: unsafe extern "C" fn(*mut c_void, bool, usize, *const *const c_char) -> c_int =
        bogus_set_debug_logging;
    let std = <std_h::fmi2SetDebugLoggingTYPE as CType>::desc();
    let Desc::Nullable(std) = std else {
        unreachable!()
    };
    compare(&desc_of(&wrong_bool), &std, false, "bool", &mut p);
    assert_eq!(p.len(), 1, "{p:?}");
    let mut p = Vec::new();
    let wrong_vr: unsafe extern "C" fn(*mut c_void, *const c_int, usize, *const f64) -> c_int =
        bogus_get;
    let std = <std_h::fmi2GetRealTYPE as CType>::desc();
    let Desc::Nullable(std) = std else {
        unreachable!()
    };
    compare(&desc_of(&wrong_vr), &std, false, "vr", &mut p);
    assert_eq!(p.len(), 2, "signed VRs and a const output buffer: {p:?}");
}

unsafe extern "C" fn bogus_set_debug_logging(
    _: *mut c_void,
    _: bool,
    _: usize,
    _: *const *const c_char,
) -> c_int {
    0
}
unsafe extern "C" fn bogus_get(_: *mut c_void, _: *const c_int, _: usize, _: *const f64) -> c_int {
    0
}

#[test]
fn ffi_typedefs_constants_and_callbacks_match_the_standard_headers() {
    use fmi2_api as ours;
    let mut p = Vec::new();
    macro_rules! same {
        ($($t:ident),*) => {$(
            compare(&<ours::$t as CType>::desc(), &<std_h::$t as CType>::desc(), false, stringify!($t), &mut p);
        )*};
    }
    same!(
        fmi2Component,
        fmi2ComponentEnvironment,
        fmi2FMUstate,
        fmi2ValueReference,
        fmi2Real,
        fmi2Integer,
        fmi2Boolean,
        fmi2Char,
        fmi2String,
        fmi2Byte,
        fmi2Status,
        fmi2Type,
        fmi2StatusKind,
        fmi2CallbackLogger,
        fmi2CallbackAllocateMemory,
        fmi2CallbackFreeMemory,
        fmi2StepFinished,
        fmi2CallbackFunctions
    );
    assert!(p.is_empty(), "typedef mismatches:\n{}", p.join("\n"));
    // fmi2Boolean is an int, never a Rust bool (FMI 2.0 §2.1.2, fmi2TypesPlatform.h).
    assert_eq!(size_of::<ours::fmi2Boolean>(), 4);
    // The same enum values.
    let statuses = [
        (ours::fmi2OK, std_h::fmi2Status_fmi2OK),
        (ours::fmi2Warning, std_h::fmi2Status_fmi2Warning),
        (ours::fmi2Discard, std_h::fmi2Status_fmi2Discard),
        (ours::fmi2Error, std_h::fmi2Status_fmi2Error),
        (ours::fmi2Fatal, std_h::fmi2Status_fmi2Fatal),
        (ours::fmi2Pending, std_h::fmi2Status_fmi2Pending),
        (ours::fmi2ModelExchange, std_h::fmi2Type_fmi2ModelExchange),
        (ours::fmi2CoSimulation, std_h::fmi2Type_fmi2CoSimulation),
        (
            ours::fmi2DoStepStatus,
            std_h::fmi2StatusKind_fmi2DoStepStatus,
        ),
        (
            ours::fmi2PendingStatus,
            std_h::fmi2StatusKind_fmi2PendingStatus,
        ),
        (
            ours::fmi2LastSuccessfulTime,
            std_h::fmi2StatusKind_fmi2LastSuccessfulTime,
        ),
        (ours::fmi2Terminated, std_h::fmi2StatusKind_fmi2Terminated),
    ];
    for (a, b) in statuses {
        assert_eq!(a as c_uint, b, "enum value");
    }
    assert_eq!(ours::fmi2True as u32, std_h::fmi2True);
    assert_eq!(ours::fmi2False as u32, std_h::fmi2False);
}

// ---------------------------------------------------------------------------------------------
// The built libraries.
// ---------------------------------------------------------------------------------------------

#[test]
fn each_library_exports_exactly_the_34_functions() {
    use object::{Object, ObjectSymbol, SymbolKind};
    for kind in Kind::ALL {
        let path = fmu(kind).path.clone();
        let data = std::fs::read(&path).expect("read the library");
        let file = object::File::parse(&*data).expect("an ELF shared object");
        let mut functions = Vec::new();
        let mut others = Vec::new();
        for sym in file.dynamic_symbols() {
            if sym.is_undefined() || !sym.is_global() {
                continue;
            }
            let name = sym.name().expect("symbol name").to_owned();
            if sym.kind() == SymbolKind::Text {
                assert!(sym.size() > 0, "{}: {name} has size 0", path.display());
                functions.push(name);
            } else {
                others.push(name);
            }
        }
        functions.sort();
        let mut expected: Vec<String> = fmi2_api::FUNCTION_NAMES
            .iter()
            .map(|s| s.to_string())
            .collect();
        expected.sort();
        assert_eq!(
            functions,
            expected,
            "{}: the exported functions must be exactly the 34 common + CS ones (no Model Exchange, no Rust symbols)",
            path.display()
        );
        assert!(
            others.is_empty(),
            "{}: other exported symbols {others:?}",
            path.display()
        );
    }
}

#[test]
fn every_fmu_crate_exports_only_through_the_macro() {
    // Ties the type check above (the macro's expansion) to the three libraries.
    let root = qddot_tests::fmu::repo_root();
    for (dir, model) in [
        ("plant-fmu", "FlexibleJointArm"),
        ("estimator-fmu", "Estimator"),
        ("trajectory-fmu", "JointTrajectory"),
    ] {
        let src = root.join("fmu-src").join(dir).join("src");
        let mut macros = 0;
        for entry in std::fs::read_dir(&src).expect("source directory") {
            let path = entry.expect("entry").path();
            if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("source");
                assert!(
                    !text.contains("no_mangle") && !text.contains("export_name"),
                    "{}: exports a symbol outside fmi2::export_fmu!",
                    path.display()
                );
                macros += text.matches("fmi2::export_fmu!(").count();
            }
        }
        assert_eq!(macros, 1, "{dir}: exactly one fmi2::export_fmu!({model})");
    }
}

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

#[test]
fn a_short_run_through_the_standard_types() {
    for kind in Kind::ALL {
        let f = fmu(kind);
        // SAFETY: our FMU library; the symbols are resolved with the standard's types.
        let lib = unsafe { libloading::Library::new(&f.path) }.expect("load");
        macro_rules! get {
            ($name:ident, $ty:ident) => {{
                // SAFETY: the symbol has this C type (what this test checks by using it).
                let s =
                    unsafe { lib.get::<std_h::$ty>(concat!(stringify!($name), "\0").as_bytes()) }
                        .unwrap_or_else(|e| panic!("{kind:?}: {}: {e}", stringify!($name)));
                (*s).unwrap_or_else(|| panic!("{} resolved to NULL", stringify!($name)))
            }};
        }
        let get_types_platform = get!(fmi2GetTypesPlatform, fmi2GetTypesPlatformTYPE);
        let get_version = get!(fmi2GetVersion, fmi2GetVersionTYPE);
        let instantiate = get!(fmi2Instantiate, fmi2InstantiateTYPE);
        let setup = get!(fmi2SetupExperiment, fmi2SetupExperimentTYPE);
        let enter = get!(fmi2EnterInitializationMode, fmi2EnterInitializationModeTYPE);
        let exit = get!(fmi2ExitInitializationMode, fmi2ExitInitializationModeTYPE);
        let do_step = get!(fmi2DoStep, fmi2DoStepTYPE);
        let get_real = get!(fmi2GetReal, fmi2GetRealTYPE);
        let get_boolean_status = get!(fmi2GetBooleanStatus, fmi2GetBooleanStatusTYPE);
        let terminate = get!(fmi2Terminate, fmi2TerminateTYPE);
        let free_instance = get!(fmi2FreeInstance, fmi2FreeInstanceTYPE);
        // The others resolve too.
        let _ = (
            get!(fmi2SetDebugLogging, fmi2SetDebugLoggingTYPE),
            get!(fmi2Reset, fmi2ResetTYPE),
            get!(fmi2GetInteger, fmi2GetIntegerTYPE),
            get!(fmi2GetBoolean, fmi2GetBooleanTYPE),
            get!(fmi2GetString, fmi2GetStringTYPE),
            get!(fmi2SetReal, fmi2SetRealTYPE),
            get!(fmi2SetInteger, fmi2SetIntegerTYPE),
            get!(fmi2SetBoolean, fmi2SetBooleanTYPE),
            get!(fmi2SetString, fmi2SetStringTYPE),
            get!(fmi2GetFMUstate, fmi2GetFMUstateTYPE),
            get!(fmi2SetFMUstate, fmi2SetFMUstateTYPE),
            get!(fmi2FreeFMUstate, fmi2FreeFMUstateTYPE),
        );
        let _ = (
            get!(fmi2SerializedFMUstateSize, fmi2SerializedFMUstateSizeTYPE),
            get!(fmi2SerializeFMUstate, fmi2SerializeFMUstateTYPE),
            get!(fmi2DeSerializeFMUstate, fmi2DeSerializeFMUstateTYPE),
            get!(
                fmi2GetDirectionalDerivative,
                fmi2GetDirectionalDerivativeTYPE
            ),
            get!(fmi2SetRealInputDerivatives, fmi2SetRealInputDerivativesTYPE),
            get!(
                fmi2GetRealOutputDerivatives,
                fmi2GetRealOutputDerivativesTYPE
            ),
            get!(fmi2CancelStep, fmi2CancelStepTYPE),
            get!(fmi2GetStatus, fmi2GetStatusTYPE),
            get!(fmi2GetRealStatus, fmi2GetRealStatusTYPE),
            get!(fmi2GetIntegerStatus, fmi2GetIntegerStatusTYPE),
            get!(fmi2GetStringStatus, fmi2GetStringStatusTYPE),
        );
        let ok = |s: std_h::fmi2Status| {
            s == std_h::fmi2Status_fmi2OK || s == std_h::fmi2Status_fmi2Warning
        };
        let callbacks = std_h::fmi2CallbackFunctions {
            logger: Some(std_h::logger::callback_logger_handler),
            allocateMemory: Some(calloc),
            freeMemory: Some(free),
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        let name = c"abi-run";
        let guid = qddot_tests::cstr(&f.md.guid);
        let outputs = f.md.vrs(Causality::Output, qddot_tests::BaseType::Real);
        let mut y = vec![f64::NAN; outputs.len()];
        // SAFETY: the standard's calling sequence with valid arguments.
        unsafe {
            assert_eq!(std::ffi::CStr::from_ptr(get_types_platform()), c"default");
            assert_eq!(std::ffi::CStr::from_ptr(get_version()), c"2.0");
            let c = instantiate(
                name.as_ptr(),
                std_h::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &callbacks,
                0,
                0,
            );
            assert!(
                !c.is_null(),
                "{kind:?}: instantiate through the standard's types"
            );
            assert!(ok(setup(c, 0, 0.0, 0.0, 1, 1.0)));
            assert!(ok(enter(c)));
            assert!(ok(exit(c)));
            let h = 1e-3;
            for k in 0..10 {
                assert!(ok(do_step(c, k as f64 * h, h, 1)), "{kind:?}: step {k}");
            }
            assert!(ok(get_real(
                c,
                outputs.as_ptr(),
                outputs.len(),
                y.as_mut_ptr()
            )));
            assert!(y.iter().all(|x| x.is_finite()), "{kind:?}: outputs {y:?}");
            let mut terminated: std_h::fmi2Boolean = -1;
            assert!(ok(get_boolean_status(
                c,
                std_h::fmi2StatusKind_fmi2Terminated,
                &mut terminated
            )));
            assert_eq!(terminated as u32, std_h::fmi2False);
            assert!(ok(terminate(c)));
            free_instance(c);
        }
    }
}
