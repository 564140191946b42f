//! The raw C API of the three FMUs, through their shared libraries, as a C master sees it.
//!
//! Expectations come from the FMI 2.0 standard (version 2.0.5; section numbers of its text):
//! - the Co-Simulation state machine (§4.2.4): which function is legal in which state, e.g.
//!   `fmi2DoStep` only in stepComplete, `fmi2SetupExperiment` only in Instantiated; and
//!   `fmi2SetupExperiment` comes before `fmi2EnterInitializationMode` (§2.1.6);
//! - status codes (§2.1.3): after `fmi2Error` the instance cannot go on until `fmi2Reset` or
//!   `fmi2SetFMUstate`; a status kind that cannot be provided gets `fmi2Discard` (§4.2.3);
//! - instances (§2.1.5): the string and callback arguments of `fmi2Instantiate` are valid only
//!   during the call (so they are copied); `fmi2FreeInstance(NULL)` does nothing;
//! - values (§2.1): an unknown value reference, or one of another base type, gets `fmi2Error`;
//!   what may be set in which state follows the variable's causality, variability and initial;
//! - steps (§4.2.2): `communicationStepSize > 0`, the first step starts at startTime and each
//!   next one where the previous ended; with a stop time defined, a step past it is an error
//!   (§2.1.6).
//!
//! The standard has no dedicated status for a call outside its states; these tests expect
//! `fmi2Error` with a log message naming the function, as the Reference FMUs do. On top come
//! the leniencies the export layer documents (`fmu-src/fmi2/src/state.rs`): inputs may be set
//! in Instantiated, every variable may be read in Initialization Mode, `fmi2Terminate` is
//! accepted after an error. All of it is written out here independently of the layer's own
//! table.
//!
//! Every test prints the number of C-API calls it made (`--nocapture` shows them).

use qddot_tests::child::{only_as_child, run_child};
use qddot_tests::ffi::*;
use qddot_tests::md::Variable;
use qddot_tests::md::{ACCESS_TYPES, Causality, Lookup, Rules};
use qddot_tests::{BaseType, Instance, Kind, Phase, cstr, fmu, thread_calls, total_calls};

fn report(test: &str) {
    println!(
        "{test}: {} C-API calls in this test ({} so far in this process)",
        thread_calls(),
        total_calls()
    );
}

// ---------------------------------------------------------------------------------------------
// The state matrix: every function in every reachable state.
// ---------------------------------------------------------------------------------------------

/// Every function that takes an instance, plus the two version functions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Func {
    GetTypesPlatform,
    GetVersion,
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    FreeInstance,
}

const FUNCS: [Func; 33] = {
    use Func::*;
    [
        GetTypesPlatform,
        GetVersion,
        SetDebugLogging,
        SetupExperiment,
        EnterInitializationMode,
        ExitInitializationMode,
        Terminate,
        Reset,
        GetReal,
        GetInteger,
        GetBoolean,
        GetString,
        SetReal,
        SetInteger,
        SetBoolean,
        SetString,
        GetFmuState,
        SetFmuState,
        FreeFmuState,
        SerializedFmuStateSize,
        SerializeFmuState,
        DeSerializeFmuState,
        GetDirectionalDerivative,
        SetRealInputDerivatives,
        GetRealOutputDerivatives,
        DoStep,
        CancelStep,
        GetStatus,
        GetRealStatus,
        GetIntegerStatus,
        GetBooleanStatus,
        GetStringStatus,
        FreeInstance,
    ]
};

impl Func {
    /// The C name, from the project's one list of the 34 functions (`fmi2-api`): the variant's
    /// name is the C name without `fmi2`, compared without case (`GetFmuState` is
    /// `fmi2GetFMUstate`).
    fn c_name(self) -> &'static str {
        let ours = format!("fmi2{self:?}");
        FUNCTION_NAMES
            .iter()
            .copied()
            .find(|n| n.eq_ignore_ascii_case(&ours))
            .unwrap_or("<not an FMI 2.0 function>")
    }
    fn set_type(self) -> Option<BaseType> {
        match self {
            Func::SetReal => Some(BaseType::Real),
            Func::SetInteger => Some(BaseType::Integer),
            Func::SetBoolean => Some(BaseType::Boolean),
            Func::SetString => Some(BaseType::String),
            _ => None,
        }
    }
    fn get_type(self) -> Option<BaseType> {
        match self {
            Func::GetReal => Some(BaseType::Real),
            Func::GetInteger => Some(BaseType::Integer),
            Func::GetBoolean => Some(BaseType::Boolean),
            Func::GetString => Some(BaseType::String),
            _ => None,
        }
    }
}

/// What the standard (plus the documented leniencies) says a call returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Expect {
    /// `fmi2OK` (or `fmi2Warning`, which is also success).
    Ok,
    /// `fmi2Discard`.
    Discard,
    /// `fmi2Error`, with a log message naming the function.
    Error,
    /// The function returns no status.
    Nothing,
}

/// The variable a matrix cell sets for `fmi2Set<T>`: an input if the FMU has one of that type
/// (settable in the most states), else a parameter; `None` → the call passes nvr = 0.
fn set_target(kind: Kind, ty: BaseType) -> Option<Variable> {
    let md = &fmu(kind).md;
    md.filter(|v| v.base_type == ty && v.causality == Causality::Input)
        .next()
        .or_else(|| {
            md.filter(|v| v.base_type == ty && v.causality == Causality::Parameter)
                .next()
        })
        .cloned()
}

/// The variable a cell reads for `fmi2Get<T>`: an output if there is one, else any variable.
fn get_target(kind: Kind, ty: BaseType) -> Option<Variable> {
    let md = &fmu(kind).md;
    md.filter(|v| v.base_type == ty && v.causality == Causality::Output)
        .next()
        .or_else(|| md.filter(|v| v.base_type == ty).next())
        .cloned()
}

/// The expected outcome of `f` in `phase`, from the standard's CS state table (FMI 2.0.5 §4.2.4)
/// and the capability flags in the modelDescriptions
/// (providesDirectionalDerivative, canInterpolateInputs and maxOutputDerivativeOrder are all
/// false/0, there are no asynchronous steps).
fn expected(kind: Kind, f: Func, phase: Phase) -> Expect {
    use Expect::*;
    use Func::*;
    let st = phase.state_name();
    let is = |states: &[&str]| states.contains(&st);
    match f {
        GetTypesPlatform | GetVersion | FreeInstance => Nothing,
        // Legal in every state but Fatal.
        SetDebugLogging
        | Reset
        | GetFmuState
        | SetFmuState
        | FreeFmuState
        | SerializedFmuStateSize
        | SerializeFmuState
        | DeSerializeFmuState => Ok,
        SetupExperiment if is(&["Instantiated"]) => Ok,
        // fmi2SetupExperiment is required before fmi2EnterInitializationMode (§2.1.6, §4.2.4).
        EnterInitializationMode if phase == Phase::Instantiated => Ok,
        ExitInitializationMode if is(&["InitializationMode"]) => Ok,
        // stepComplete (and stepFailed); after Error: the documented leniency (FMUChecker).
        Terminate if is(&["StepComplete", "Error"]) => Ok,
        // Init: the leniency "every variable may be read"; Error: debug values.
        GetReal | GetInteger | GetBoolean | GetString
            if is(&["InitializationMode", "StepComplete", "Terminated", "Error"]) =>
        {
            Ok
        }
        SetReal | SetInteger | SetBoolean | SetString => {
            let ty = f.set_type().expect("a setter");
            let legal = match set_target(kind, ty) {
                Some(v) => v.settable_in(st),
                None => is(&["Instantiated", "InitializationMode", "StepComplete"]),
            };
            if legal { Ok } else { Error }
        }
        DoStep if is(&["StepComplete"]) => Ok,
        // No status can be provided without asynchronous steps → Discard (§4.2.3).
        GetStatus | GetIntegerStatus | GetStringStatus if is(&["StepComplete", "Terminated"]) => {
            Discard
        }
        GetRealStatus | GetBooleanStatus if is(&["StepComplete", "Terminated"]) => Ok,
        // Unsupported capabilities, and everything else out of its states.
        _ => Error,
    }
}

fn start_real(v: &Variable) -> f64 {
    v.start
        .as_deref()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.0)
}

/// Get an FMU state, checking the call succeeds.
fn saved_state(i: &mut Instance) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let st = i.get_state(&mut s);
    i.expect("fmi2GetFMUstate (preparing a cell)", st, &[fmi2OK]);
    assert!(!s.is_null());
    s
}

fn release(i: &mut Instance, mut s: fmi2FMUstate) {
    let st = i.free_state(&mut s);
    i.expect("fmi2FreeFMUstate", st, &[fmi2OK]);
    assert!(s.is_null(), "fmi2FreeFMUstate must set the pointer to NULL");
}

/// Make the call of one matrix cell with valid arguments; `None` for functions without status.
fn call(i: &mut Instance, f: Func, problems: &mut Vec<String>) -> Option<fmi2Status> {
    use Func::*;
    let kind = i.fmu.kind;
    let c = i.c;
    let fm = i.fmu;
    Some(match f {
        GetTypesPlatform => {
            let s = fm.get_types_platform();
            if s.as_deref() != Some("default") {
                problems.push(format!("fmi2GetTypesPlatform returned {s:?}"));
            }
            return None;
        }
        GetVersion => {
            let s = fm.get_version();
            if s.as_deref() != Some("2.0") {
                problems.push(format!("fmi2GetVersion returned {s:?}"));
            }
            return None;
        }
        FreeInstance => unreachable!("handled by the caller"),
        SetDebugLogging => i.set_debug_logging(true, &["logStatusWarning", "logStatusError"]),
        SetupExperiment => i.setup(0.0, None),
        EnterInitializationMode => i.enter(),
        ExitInitializationMode => i.exit(),
        Terminate => i.terminate(),
        Reset => i.reset(),
        GetReal | GetInteger | GetBoolean | GetString => {
            let ty = f.get_type().expect("a getter");
            let vrs: Vec<u32> = get_target(kind, ty)
                .map(|v| v.value_reference)
                .into_iter()
                .collect();
            match ty {
                BaseType::Real => i.get_real(&vrs).0,
                BaseType::Integer | BaseType::Enumeration => i.get_integer(&vrs).0,
                BaseType::Boolean => i.get_boolean(&vrs).0,
                BaseType::String => {
                    let (s, v) = i.get_string(&vrs);
                    if s == fmi2OK && v.iter().any(Option::is_none) {
                        problems.push("fmi2GetString returned OK with a NULL string".into());
                    }
                    s
                }
            }
        }
        SetReal | SetInteger | SetBoolean | SetString => {
            let ty = f.set_type().expect("a setter");
            match set_target(kind, ty) {
                None => match ty {
                    BaseType::Real => i.set_real(&[], &[]),
                    BaseType::Integer | BaseType::Enumeration => i.set_integer(&[], &[]),
                    BaseType::Boolean => i.set_boolean(&[], &[]),
                    BaseType::String => i.set_string(&[], &[]),
                },
                Some(v) => {
                    let start = v.start.clone().unwrap_or_default();
                    match ty {
                        BaseType::Real => i.set_real(&[v.value_reference], &[start_real(&v)]),
                        BaseType::Integer | BaseType::Enumeration => {
                            i.set_integer(&[v.value_reference], &[start.parse().unwrap_or(0)])
                        }
                        BaseType::Boolean => i.set_boolean(
                            &[v.value_reference],
                            &[fmi2Boolean::from(start == "true")],
                        ),
                        BaseType::String => i.set_string(&[v.value_reference], &[&start]),
                    }
                }
            }
        }
        GetFmuState => {
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            let st = i.get_state(&mut s);
            if st == fmi2OK {
                release(i, s);
            }
            st
        }
        SetFmuState => {
            let s = saved_state(i);
            // SAFETY: a live state of this FMU.
            let st = unsafe { i.set_state(s) };
            release(i, s);
            st
        }
        FreeFmuState => {
            let mut s = saved_state(i);
            let st = i.free_state(&mut s);
            if !s.is_null() {
                problems.push("fmi2FreeFMUstate left the pointer non-NULL".into());
            }
            st
        }
        SerializedFmuStateSize => {
            let s = saved_state(i);
            let mut size = 0usize;
            // SAFETY: live component, a state of it, a valid out pointer.
            let st = unsafe { fm.serialized_fmu_state_size(c, s, &mut size) };
            if st == fmi2OK && size == 0 {
                problems.push("fmi2SerializedFMUstateSize gave 0 bytes".into());
            }
            release(i, s);
            st
        }
        SerializeFmuState => {
            let s = saved_state(i);
            // SAFETY: a live state of this FMU.
            let (st, bytes) = unsafe { i.serialize(s) };
            if st == fmi2OK && bytes.is_empty() {
                problems.push("fmi2SerializeFMUstate wrote nothing".into());
            }
            release(i, s);
            st
        }
        DeSerializeFmuState => {
            let s = saved_state(i);
            // SAFETY: a live state of this FMU.
            let (st, bytes) = unsafe { i.serialize(s) };
            i.expect("fmi2SerializeFMUstate (preparing a cell)", st, &[fmi2OK]);
            release(i, s);
            let mut s2: fmi2FMUstate = std::ptr::null_mut();
            let st = i.deserialize(&bytes, &mut s2);
            if !s2.is_null() {
                release(i, s2);
            }
            st
        }
        GetDirectionalDerivative => {
            let md = &fm.md;
            let unknown = [md.vrs(Causality::Output, BaseType::Real)[0]];
            let known = [md.vrs(Causality::Parameter, BaseType::Real)[0]];
            let dv_known = [1.0];
            let mut dv_unknown = [0.0];
            // SAFETY: arrays of the lengths passed.
            unsafe {
                fm.get_directional_derivative(
                    c,
                    unknown.as_ptr(),
                    1,
                    known.as_ptr(),
                    1,
                    dv_known.as_ptr(),
                    dv_unknown.as_mut_ptr(),
                )
            }
        }
        SetRealInputDerivatives => {
            let md = &fm.md;
            let vr = md
                .vrs(Causality::Input, BaseType::Real)
                .first()
                .copied()
                .unwrap_or(md.vrs(Causality::Parameter, BaseType::Real)[0]);
            let order = [1];
            let value = [0.0];
            // SAFETY: arrays of one element.
            unsafe { fm.set_real_input_derivatives(c, &vr, 1, order.as_ptr(), value.as_ptr()) }
        }
        GetRealOutputDerivatives => {
            let vr = fm.md.vrs(Causality::Output, BaseType::Real)[0];
            let order = [1];
            let mut value = [0.0];
            // SAFETY: arrays of one element.
            unsafe { fm.get_real_output_derivatives(c, &vr, 1, order.as_ptr(), value.as_mut_ptr()) }
        }
        DoStep => i.do_step(i.time, i.h),
        // SAFETY: live component.
        CancelStep => unsafe { fm.cancel_step(c) },
        GetStatus => {
            let mut v = -1;
            // SAFETY: valid out pointer.
            unsafe { fm.get_status(c, fmi2DoStepStatus, &mut v) }
        }
        GetRealStatus => {
            let (st, t) = i.get_real_status(fmi2LastSuccessfulTime);
            if st == fmi2OK && t != i.time {
                problems.push(format!(
                    "fmi2GetRealStatus(fmi2LastSuccessfulTime) = {t}, the last step ended at {}",
                    i.time
                ));
            }
            st
        }
        GetIntegerStatus => {
            let mut v = -1;
            // SAFETY: valid out pointer.
            unsafe { fm.get_integer_status(c, fmi2DoStepStatus, &mut v) }
        }
        GetBooleanStatus => {
            let (st, v) = i.get_boolean_status(fmi2Terminated);
            if st == fmi2OK && v != fmi2False {
                problems.push(format!(
                    "fmi2GetBooleanStatus(fmi2Terminated) = {v} although no step was discarded"
                ));
            }
            st
        }
        GetStringStatus => {
            let mut v: fmi2String = std::ptr::null();
            // SAFETY: valid out pointer.
            unsafe { fm.get_string_status(c, fmi2PendingStatus, &mut v) }
        }
    })
}

fn matches(e: Expect, s: fmi2Status) -> bool {
    match e {
        Expect::Ok => s == fmi2OK || s == fmi2Warning,
        Expect::Discard => s == fmi2Discard,
        Expect::Error => s == fmi2Error,
        Expect::Nothing => true,
    }
}

fn state_matrix(kind: Kind) {
    let mut problems = Vec::new();
    let mut cells = 0;
    for phase in Phase::ALL {
        for f in FUNCS {
            cells += 1;
            let name = format!("matrix-{}-{phase:?}", f.c_name());
            let mut i = Instance::in_phase(kind, &name, phase);
            let mark = i.mark();
            if f == Func::FreeInstance {
                i.free();
                continue;
            }
            let exp = expected(kind, f, phase);
            let Some(status) = call(&mut i, f, &mut problems) else {
                continue;
            };
            let new = i.records_since(mark);
            if !matches(exp, status) {
                problems.push(format!(
                    "{} in {phase:?}: returned {}, the standard says {exp:?}; log {:?}",
                    f.c_name(),
                    status_name(status),
                    new.iter().map(|r| &r.text).collect::<Vec<_>>()
                ));
            }
            if status == fmi2Error {
                if !new.iter().any(|r| {
                    r.status == fmi2Error
                        && r.category.as_deref() == Some("logStatusError")
                        && r.text.contains(f.c_name())
                }) {
                    problems.push(format!(
                        "{} in {phase:?} returned fmi2Error without an error message naming the function; log {new:?}",
                        f.c_name()
                    ));
                }
                // After an error, fmi2Reset makes the instance usable again.
                let s = i.reset();
                i.expect("fmi2Reset after an error", s, &[fmi2OK]);
                i.assert_usable(2);
            }
            i.assert_log_well_formed(None);
        }
    }
    assert!(
        problems.is_empty(),
        "{kind:?}: {} of {cells} cells disagree with the standard:\n{}",
        problems.len(),
        problems.join("\n")
    );
    println!(
        "{kind:?}: {cells} cells (33 functions x {} states)",
        Phase::ALL.len()
    );
}

#[test]
fn state_matrix_flexible_joint_arm() {
    state_matrix(Kind::Plant);
    report("state_matrix_flexible_joint_arm");
}

#[test]
fn state_matrix_joint_state_estimator() {
    state_matrix(Kind::Estimator);
    report("state_matrix_joint_state_estimator");
}

#[test]
fn state_matrix_joint_trajectory() {
    state_matrix(Kind::Trajectory);
    report("state_matrix_joint_trajectory");
}

// ---------------------------------------------------------------------------------------------
// NULL instance, NULL arrays, stray pointers.
// ---------------------------------------------------------------------------------------------

/// Call every instance function with `c` and otherwise valid arguments; return (name, status).
///
/// # Safety
/// `c` is NULL, a live component of `kind`, or a pointer to readable memory that the FMU is
/// expected to reject by its tag.
unsafe fn every_function(kind: Kind, c: fmi2Component) -> Vec<(&'static str, fmi2Status)> {
    let f = fmu(kind);
    let md = &f.md;
    let real = [md.vrs(Causality::Output, BaseType::Real)[0]];
    let int = [get_target(kind, BaseType::Integer).map_or(0, |v| v.value_reference)];
    let string = [get_target(kind, BaseType::String).map_or(0, |v| v.value_reference)];
    let mut r = [0.0];
    let mut n = [0];
    let mut b = [0];
    let mut s: [fmi2String; 1] = [std::ptr::null()];
    let text = cstr("x");
    let strs = [text.as_ptr()];
    let cats = [c"logAll".as_ptr()];
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    let mut size = 0usize;
    let mut bytes = [0 as fmi2Byte; 64];
    let order = [1];
    let mut st = 0;
    let mut t = 0.0;
    let mut flag = 0;
    let mut pending: fmi2String = std::ptr::null();
    // SAFETY: every array has the length passed; `c` by the caller's contract.
    unsafe {
        vec![
            (
                Func::SetDebugLogging.c_name(),
                f.set_debug_logging(c, 1, 1, cats.as_ptr()),
            ),
            (
                Func::SetupExperiment.c_name(),
                f.setup_experiment(c, 0, 0.0, 0.0, 0, 0.0),
            ),
            (
                Func::EnterInitializationMode.c_name(),
                f.enter_initialization_mode(c),
            ),
            (
                Func::ExitInitializationMode.c_name(),
                f.exit_initialization_mode(c),
            ),
            (Func::Terminate.c_name(), f.terminate(c)),
            (Func::Reset.c_name(), f.reset(c)),
            (
                Func::GetReal.c_name(),
                f.get_real(c, real.as_ptr(), 1, r.as_mut_ptr()),
            ),
            (
                Func::GetInteger.c_name(),
                f.get_integer(c, int.as_ptr(), 1, n.as_mut_ptr()),
            ),
            (
                Func::GetBoolean.c_name(),
                f.get_boolean(c, int.as_ptr(), 1, b.as_mut_ptr()),
            ),
            (
                Func::GetString.c_name(),
                f.get_string(c, string.as_ptr(), 1, s.as_mut_ptr()),
            ),
            (
                Func::SetReal.c_name(),
                f.set_real(c, real.as_ptr(), 1, r.as_ptr()),
            ),
            (
                Func::SetInteger.c_name(),
                f.set_integer(c, int.as_ptr(), 1, n.as_ptr()),
            ),
            (
                Func::SetBoolean.c_name(),
                f.set_boolean(c, int.as_ptr(), 1, b.as_ptr()),
            ),
            (
                Func::SetString.c_name(),
                f.set_string(c, string.as_ptr(), 1, strs.as_ptr()),
            ),
            (Func::GetFmuState.c_name(), f.get_fmu_state(c, &mut state)),
            (Func::SetFmuState.c_name(), f.set_fmu_state(c, state)),
            (Func::FreeFmuState.c_name(), f.free_fmu_state(c, &mut state)),
            (
                Func::SerializedFmuStateSize.c_name(),
                f.serialized_fmu_state_size(c, state, &mut size),
            ),
            (
                Func::SerializeFmuState.c_name(),
                f.serialize_fmu_state(c, state, bytes.as_mut_ptr(), 64),
            ),
            (
                Func::DeSerializeFmuState.c_name(),
                f.deserialize_fmu_state(c, bytes.as_ptr(), 64, &mut state),
            ),
            (
                Func::GetDirectionalDerivative.c_name(),
                f.get_directional_derivative(
                    c,
                    real.as_ptr(),
                    1,
                    real.as_ptr(),
                    1,
                    r.as_ptr(),
                    r.as_mut_ptr(),
                ),
            ),
            (
                Func::SetRealInputDerivatives.c_name(),
                f.set_real_input_derivatives(c, real.as_ptr(), 1, order.as_ptr(), r.as_ptr()),
            ),
            (
                Func::GetRealOutputDerivatives.c_name(),
                f.get_real_output_derivatives(c, real.as_ptr(), 1, order.as_ptr(), r.as_mut_ptr()),
            ),
            (Func::DoStep.c_name(), f.do_step(c, 0.0, 1e-3, 1)),
            (Func::CancelStep.c_name(), f.cancel_step(c)),
            (
                Func::GetStatus.c_name(),
                f.get_status(c, fmi2DoStepStatus, &mut st),
            ),
            (
                Func::GetRealStatus.c_name(),
                f.get_real_status(c, fmi2LastSuccessfulTime, &mut t),
            ),
            (
                Func::GetIntegerStatus.c_name(),
                f.get_integer_status(c, fmi2DoStepStatus, &mut n[0]),
            ),
            (
                Func::GetBooleanStatus.c_name(),
                f.get_boolean_status(c, fmi2Terminated, &mut flag),
            ),
            (
                Func::GetStringStatus.c_name(),
                f.get_string_status(c, fmi2PendingStatus, &mut pending),
            ),
        ]
    }
}

#[test]
fn null_instance_every_function_returns_error_and_free_is_a_no_op() {
    for kind in Kind::ALL {
        // SAFETY: NULL is what is being tested.
        let results = unsafe { every_function(kind, std::ptr::null_mut()) };
        assert_eq!(
            results.len(),
            30,
            "every instance function but Instantiate and FreeInstance"
        );
        for (name, s) in results {
            assert_eq!(
                s,
                fmi2Error,
                "{kind:?}: {name}(NULL) returned {}",
                status_name(s)
            );
        }
        // SAFETY: fmi2FreeInstance(NULL) must be a no-op (§2.1.5).
        unsafe { fmu(kind).free_instance(std::ptr::null_mut()) };
    }
    report("null_instance_every_function_returns_error_and_free_is_a_no_op");
}

#[test]
fn stray_component_pointer_is_rejected_by_its_tag() {
    // Not required by the standard (a stray pointer is the master's bug), but the layer
    // documents a tag check on every component pointer: zeroed memory must be refused.
    let zeros = vec![0u64; 1 << 17]; // 1 MiB, larger than any instance
    for kind in Kind::ALL {
        let c = zeros.as_ptr() as fmi2Component;
        // SAFETY: `c` points to 1 MiB of readable zeros; the FMU must reject it by its tag.
        for (name, s) in unsafe { every_function(kind, c) } {
            assert_eq!(
                s,
                fmi2Error,
                "{kind:?}: {name}(stray pointer) returned {}",
                status_name(s)
            );
        }
        // SAFETY: as above; a rejected pointer must not be freed.
        unsafe { fmu(kind).free_instance(c) };
        assert!(
            zeros.iter().all(|z| *z == 0),
            "the FMU wrote into memory it does not own"
        );
    }
    report("stray_component_pointer_is_rejected_by_its_tag");
}

/// After an error: `fmi2Reset` → OK, the instance is usable, and then back into StepComplete.
fn recover(i: &mut Instance, what: &str) {
    let s = i.reset();
    i.expect(&format!("fmi2Reset after {what}"), s, &[fmi2OK]);
    i.assert_usable(1);
}

fn expect_error_logged(i: &Instance, mark: usize, what: &str, s: fmi2Status, needles: &[&str]) {
    assert_eq!(
        s,
        fmi2Error,
        "{:?}: {what} returned {}",
        i.fmu.kind,
        status_name(s)
    );
    let new = i.records_since(mark);
    assert!(
        new.iter()
            .any(|r| r.status == fmi2Error && needles.iter().all(|n| r.text.contains(n))),
        "{:?}: {what}: no error message containing {needles:?}; log {:?}",
        i.fmu.kind,
        new.iter().map(|r| &r.text).collect::<Vec<_>>()
    );
}

#[test]
fn null_arrays_with_positive_length_are_refused() {
    for kind in Kind::ALL {
        let mut i = Instance::in_phase(kind, "null-arrays", Phase::StepComplete);
        let f = i.fmu;
        let real = [f.md.vrs(Causality::Output, BaseType::Real)[0]];
        let input = get_target(kind, BaseType::Real).map_or(real[0], |v| v.value_reference);
        let int = [get_target(kind, BaseType::Integer).map_or(0, |v| v.value_reference)];
        let string = [get_target(kind, BaseType::String).map_or(0, |v| v.value_reference)];
        let mut r = [0.0];
        let mut n = [0];
        let mut b = [0];
        let mut s: [fmi2String; 1] = [std::ptr::null()];
        let nul = std::ptr::null_mut::<std::ffi::c_void>();
        let (rp, np, bp, sp) = (
            r.as_mut_ptr(),
            n.as_mut_ptr(),
            b.as_mut_ptr(),
            s.as_mut_ptr(),
        );
        let c = i.c;
        type Case<'a> = (&'a str, &'a str, Box<dyn Fn() -> fmi2Status + 'a>);
        // SAFETY (every closure): one of the pointers is NULL with n = 1, which the FMU must
        // refuse without touching it; the other pointers are valid arrays of one element.
        let cases: Vec<Case<'_>> = vec![
            (
                "fmi2GetReal",
                "vr",
                Box::new(|| unsafe { f.get_real(c, nul.cast(), 1, rp) }),
            ),
            (
                "fmi2GetReal",
                "value",
                Box::new(|| unsafe { f.get_real(c, real.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2GetInteger",
                "vr",
                Box::new(|| unsafe { f.get_integer(c, nul.cast(), 1, np) }),
            ),
            (
                "fmi2GetInteger",
                "value",
                Box::new(|| unsafe { f.get_integer(c, int.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2GetBoolean",
                "vr",
                Box::new(|| unsafe { f.get_boolean(c, nul.cast(), 1, bp) }),
            ),
            (
                "fmi2GetBoolean",
                "value",
                Box::new(|| unsafe { f.get_boolean(c, int.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2GetString",
                "vr",
                Box::new(|| unsafe { f.get_string(c, nul.cast(), 1, sp) }),
            ),
            (
                "fmi2GetString",
                "value",
                Box::new(|| unsafe { f.get_string(c, string.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2SetReal",
                "vr",
                Box::new(|| unsafe { f.set_real(c, nul.cast(), 1, rp) }),
            ),
            (
                "fmi2SetReal",
                "value",
                Box::new(|| unsafe { f.set_real(c, &input, 1, nul.cast()) }),
            ),
            (
                "fmi2SetInteger",
                "vr",
                Box::new(|| unsafe { f.set_integer(c, nul.cast(), 1, np) }),
            ),
            (
                "fmi2SetInteger",
                "value",
                Box::new(|| unsafe { f.set_integer(c, int.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2SetBoolean",
                "vr",
                Box::new(|| unsafe { f.set_boolean(c, nul.cast(), 1, bp) }),
            ),
            (
                "fmi2SetBoolean",
                "value",
                Box::new(|| unsafe { f.set_boolean(c, int.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2SetString",
                "vr",
                Box::new(|| unsafe { f.set_string(c, nul.cast(), 1, sp.cast_const()) }),
            ),
            (
                "fmi2SetString",
                "value",
                Box::new(|| unsafe { f.set_string(c, string.as_ptr(), 1, nul.cast()) }),
            ),
            (
                "fmi2SetDebugLogging",
                "categories",
                Box::new(|| unsafe { f.set_debug_logging(c, 1, 1, nul.cast()) }),
            ),
            (
                "fmi2GetFMUstate",
                "NULL",
                Box::new(|| unsafe { f.get_fmu_state(c, nul.cast()) }),
            ),
            (
                Func::GetRealStatus.c_name(),
                "NULL",
                Box::new(|| unsafe { f.get_real_status(c, fmi2LastSuccessfulTime, nul.cast()) }),
            ),
            (
                Func::GetBooleanStatus.c_name(),
                "NULL",
                Box::new(|| unsafe { f.get_boolean_status(c, fmi2Terminated, nul.cast()) }),
            ),
        ];
        let mut reference = saved_state(&mut i);
        for (name, arg, call) in &cases {
            let mark = i.mark();
            let s = call();
            expect_error_logged(
                &i,
                mark,
                &format!("{name} with NULL {arg}"),
                s,
                &[name, "NULL"],
            );
            // SAFETY: a live state of this FMU; restoring it returns to StepComplete.
            let back = unsafe { i.set_state(reference) };
            i.expect("fmi2SetFMUstate after an error", back, &[fmi2OK]);
        }
        // The FMU-state functions with NULL buffers.
        let mark = i.mark();
        // SAFETY: NULL size pointer, which must be refused.
        let s = unsafe { f.serialized_fmu_state_size(c, reference, std::ptr::null_mut()) };
        expect_error_logged(
            &i,
            mark,
            "fmi2SerializedFMUstateSize(size = NULL)",
            s,
            &["NULL"],
        );
        let mark = i.mark();
        // SAFETY: NULL buffer with size > 0, which must be refused.
        let s = unsafe { f.serialize_fmu_state(c, reference, std::ptr::null_mut(), 1 << 20) };
        expect_error_logged(&i, mark, "fmi2SerializeFMUstate(NULL, 1 MiB)", s, &["NULL"]);
        let mark = i.mark();
        let mut out: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: NULL bytes with size > 0, which must be refused.
        let s = unsafe { f.deserialize_fmu_state(c, std::ptr::null(), 100, &mut out) };
        expect_error_logged(&i, mark, "fmi2DeSerializeFMUstate(NULL, 100)", s, &["NULL"]);
        assert!(
            out.is_null(),
            "a refused deserialisation must not allocate a state"
        );
        let (st, bytes) = unsafe { i.serialize(reference) };
        i.expect("fmi2SerializeFMUstate", st, &[fmi2OK]);
        let mark = i.mark();
        // SAFETY: valid bytes, NULL out slot, which must be refused.
        let s = unsafe {
            f.deserialize_fmu_state(c, bytes.as_ptr().cast(), bytes.len(), std::ptr::null_mut())
        };
        expect_error_logged(
            &i,
            mark,
            "fmi2DeSerializeFMUstate(FMUstate* = NULL)",
            s,
            &["NULL"],
        );
        // NULL arrays with n = 0 are legal (masters pass them) and change nothing.
        // SAFETY: NULL with 0 elements, allowed by the standard.
        unsafe {
            let back = i.set_state(reference);
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
            for (name, s) in [
                (
                    "fmi2GetReal",
                    f.get_real(c, std::ptr::null(), 0, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetInteger",
                    f.get_integer(c, std::ptr::null(), 0, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetBoolean",
                    f.get_boolean(c, std::ptr::null(), 0, std::ptr::null_mut()),
                ),
                (
                    "fmi2GetString",
                    f.get_string(c, std::ptr::null(), 0, std::ptr::null_mut()),
                ),
                (
                    "fmi2SetReal",
                    f.set_real(c, std::ptr::null(), 0, std::ptr::null()),
                ),
                (
                    "fmi2SetInteger",
                    f.set_integer(c, std::ptr::null(), 0, std::ptr::null()),
                ),
                (
                    "fmi2SetBoolean",
                    f.set_boolean(c, std::ptr::null(), 0, std::ptr::null()),
                ),
                (
                    "fmi2SetString",
                    f.set_string(c, std::ptr::null(), 0, std::ptr::null()),
                ),
                (
                    "fmi2SetDebugLogging",
                    f.set_debug_logging(c, 0, 0, std::ptr::null()),
                ),
            ] {
                assert_eq!(
                    s,
                    fmi2OK,
                    "{kind:?}: {name}(NULL, 0) returned {}",
                    status_name(s)
                );
            }
        }
        let s = i.step();
        i.expect_ok("fmi2DoStep after the NULL-array calls", s);
        release(&mut i, reference);
        reference = std::ptr::null_mut();
        assert!(reference.is_null());
        recover(&mut i, "the NULL-array calls");
        i.assert_log_well_formed(None);
    }
    report("null_arrays_with_positive_length_are_refused");
}

// ---------------------------------------------------------------------------------------------
// Value references: unknown, wrong type, all-or-nothing sets.
// ---------------------------------------------------------------------------------------------

fn get_status_of(i: &mut Instance, ty: BaseType, vrs: &[u32]) -> fmi2Status {
    match ty {
        BaseType::Real => i.get_real(vrs).0,
        BaseType::Integer | BaseType::Enumeration => i.get_integer(vrs).0,
        BaseType::Boolean => i.get_boolean(vrs).0,
        BaseType::String => i.get_string(vrs).0,
    }
}

fn set_status_of(i: &mut Instance, ty: BaseType, vrs: &[u32]) -> fmi2Status {
    match ty {
        BaseType::Real => i.set_real(vrs, &vec![0.5; vrs.len()]),
        BaseType::Integer | BaseType::Enumeration => i.set_integer(vrs, &vec![1; vrs.len()]),
        BaseType::Boolean => i.set_boolean(vrs, &vec![fmi2True; vrs.len()]),
        BaseType::String => i.set_string(vrs, &vec!["x"; vrs.len()]),
    }
}

#[test]
fn unknown_value_references_are_refused_with_a_message_naming_them() {
    // FMI 2.0 §2.1.3: a wrong value reference gets fmi2Error.
    for kind in Kind::ALL {
        let mut i = Instance::in_phase(kind, "unknown-vr", Phase::StepComplete);
        let reference = saved_state(&mut i);
        let unused = i.fmu.md.unused_vr();
        for vr in [unused, unused + 1000, u32::MAX] {
            for ty in ACCESS_TYPES {
                for (what, set) in [("get", false), ("set", true)] {
                    let mark = i.mark();
                    let s = if set {
                        set_status_of(&mut i, ty, &[vr])
                    } else {
                        get_status_of(&mut i, ty, &[vr])
                    };
                    expect_error_logged(
                        &i,
                        mark,
                        &format!("{what} {ty:?} vr {vr}"),
                        s,
                        &[&vr.to_string()],
                    );
                    // SAFETY: a live state of this FMU.
                    let back = unsafe { i.set_state(reference) };
                    i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
                }
            }
        }
        release(&mut i, reference);
        recover(&mut i, "unknown value references");
        i.assert_log_well_formed(None);
    }
    report("unknown_value_references_are_refused_with_a_message_naming_them");
}

#[test]
fn value_references_of_another_type_are_refused() {
    for kind in Kind::ALL {
        let mut i = Instance::in_phase(kind, "wrong-type", Phase::StepComplete);
        let reference = saved_state(&mut i);
        let mut checked = 0;
        for var_ty in ACCESS_TYPES {
            // A variable of each type that the call could otherwise legally get/set.
            let Some(get_v) = get_target(kind, var_ty) else {
                continue;
            };
            let set_v = set_target(kind, var_ty).filter(|v| v.settable_in("StepComplete"));
            for call_ty in ACCESS_TYPES.into_iter().filter(|t| *t != var_ty) {
                let mark = i.mark();
                let s = get_status_of(&mut i, call_ty, &[get_v.value_reference]);
                expect_error_logged(
                    &i,
                    mark,
                    &format!("fmi2Get{call_ty:?} on {var_ty:?} `{}`", get_v.name),
                    s,
                    &[&get_v.value_reference.to_string()],
                );
                // SAFETY: a live state of this FMU.
                let back = unsafe { i.set_state(reference) };
                i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
                if let Some(v) = &set_v {
                    let mark = i.mark();
                    let s = set_status_of(&mut i, call_ty, &[v.value_reference]);
                    expect_error_logged(
                        &i,
                        mark,
                        &format!("fmi2Set{call_ty:?} on {var_ty:?} `{}`", v.name),
                        s,
                        &[&v.value_reference.to_string()],
                    );
                    // SAFETY: as above.
                    let back = unsafe { i.set_state(reference) };
                    i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
                }
                checked += 1;
            }
        }
        assert!(
            checked >= 6,
            "{kind:?}: only {checked} type pairs exercised"
        );
        release(&mut i, reference);
        recover(&mut i, "wrong-type value references");
    }
    report("value_references_of_another_type_are_refused");
}

#[test]
fn a_set_with_one_bad_element_changes_nothing() {
    // The layer documents fmi2Set<T> as all-or-nothing.
    for kind in [Kind::Plant, Kind::Estimator] {
        let mut i = Instance::in_phase(kind, "all-or-nothing", Phase::StepComplete);
        let inputs = i.vrs(Causality::Input, BaseType::Real);
        let (s, before) = i.get_real(&inputs[..2]);
        i.expect_ok("fmi2GetReal(inputs)", s);
        let bad = i.fmu.md.unused_vr();
        let mark = i.mark();
        let s = i.set_real(
            &[inputs[0], inputs[1], bad],
            &[before[0] + 0.25, before[1] - 0.25, 1.0],
        );
        expect_error_logged(
            &i,
            mark,
            "fmi2SetReal([input, input, unknown])",
            s,
            &[&bad.to_string()],
        );
        let (s, after) = i.get_real(&inputs[..2]);
        i.expect_ok("fmi2GetReal in Error (debug values)", s);
        assert_eq!(
            after, before,
            "{kind:?}: a refused fmi2SetReal changed the valid elements"
        );
        recover(&mut i, "a refused set");
    }
    report("a_set_with_one_bad_element_changes_nothing");
}

// ---------------------------------------------------------------------------------------------
// Variables that must not be set: outputs, calculated parameters, fixed parameters after init.
// ---------------------------------------------------------------------------------------------

fn read_value(i: &mut Instance, v: &Variable) -> (fmi2Status, String) {
    match v.base_type {
        BaseType::Real => {
            let (s, x) = i.get_real(&[v.value_reference]);
            (s, format!("{:?}", x[0].to_bits()))
        }
        BaseType::Integer | BaseType::Enumeration => {
            let (s, x) = i.get_integer(&[v.value_reference]);
            (s, x[0].to_string())
        }
        BaseType::Boolean => {
            let (s, x) = i.get_boolean(&[v.value_reference]);
            (s, x[0].to_string())
        }
        BaseType::String => {
            let (s, x) = i.get_string(&[v.value_reference]);
            (s, format!("{:?}", x[0]))
        }
    }
}

/// A value different from the variable's start, of its type.
fn write_other(i: &mut Instance, v: &Variable) -> fmi2Status {
    match v.base_type {
        BaseType::Real => i.set_real(&[v.value_reference], &[start_real(v) + 1.5]),
        BaseType::Integer => {
            let n: i32 = v.start.as_deref().and_then(|s| s.parse().ok()).unwrap_or(0);
            i.set_integer(&[v.value_reference], &[n.wrapping_add(3)])
        }
        // Another item (the first or the last): an Enumeration refuses a non-item value.
        BaseType::Enumeration => {
            let n: i32 = v.start.as_deref().and_then(|s| s.parse().ok()).unwrap_or(1);
            let first = v.items.first().map_or(1, |&(_, x)| x);
            let last = v.items.last().map_or(1, |&(_, x)| x);
            i.set_integer(
                &[v.value_reference],
                &[if n == first { last } else { first }],
            )
        }
        BaseType::Boolean => i.set_boolean(
            &[v.value_reference],
            &[fmi2Boolean::from(v.start.as_deref() != Some("true"))],
        ),
        BaseType::String => i.set_string(&[v.value_reference], &["not-a-valid-choice"]),
    }
}

#[test]
fn outputs_calculated_and_fixed_parameters_cannot_be_set_where_the_standard_forbids() {
    let mut refused = 0;
    for kind in Kind::ALL {
        let md = &fmu(kind).md;
        let mut problems = Vec::new();
        let candidates: Vec<Variable> = md
            .filter(|v| {
                matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter | Causality::Parameter
                )
            })
            .cloned()
            .collect();
        for phase in [
            Phase::Fresh,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::Terminated,
        ] {
            let mut i = Instance::in_phase(kind, "forbidden-sets", phase);
            let reference = saved_state(&mut i);
            for v in &candidates {
                let legal = v.settable_in(phase.state_name());
                let readable = phase != Phase::Fresh;
                let before = readable.then(|| read_value(&mut i, v));
                let mark = i.mark();
                let s = write_other(&mut i, v);
                if legal {
                    if s != fmi2OK && s != fmi2Warning {
                        problems.push(format!(
                            "{phase:?}: setting {} `{}` is legal but returned {}",
                            v.causality,
                            v.name,
                            status_name(s)
                        ));
                    }
                } else {
                    refused += 1;
                    let new = i.records_since(mark);
                    // Where the whole function is illegal (Terminated), naming the function is
                    // enough; elsewhere the message must name the variable.
                    let function_illegal = phase == Phase::Terminated;
                    let needle = if function_illegal {
                        "fmi2Set"
                    } else {
                        v.name.as_str()
                    };
                    if s != fmi2Error || !new.iter().any(|r| r.text.contains(needle)) {
                        problems.push(format!(
                            "{phase:?}: setting {} {} `{}` returned {} (expected fmi2Error naming it); log {:?}",
                            v.variability,
                            v.causality,
                            v.name,
                            status_name(s),
                            new.iter().map(|r| &r.text).collect::<Vec<_>>()
                        ));
                    }
                    if let Some((_, b)) = &before {
                        let (_, after) = read_value(&mut i, v);
                        if &after != b {
                            problems.push(format!(
                                "{phase:?}: a refused set of `{}` changed it from {b} to {after}",
                                v.name
                            ));
                        }
                    }
                }
                // SAFETY: a live state of this FMU; back to `phase` for the next variable.
                let back = unsafe { i.set_state(reference) };
                i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
            }
            release(&mut i, reference);
        }
        assert!(problems.is_empty(), "{kind:?}:\n{}", problems.join("\n"));
    }
    println!("{refused} forbidden sets refused");
    report("outputs_calculated_and_fixed_parameters_cannot_be_set_where_the_standard_forbids");
}

// ---------------------------------------------------------------------------------------------
// fmi2Instantiate: GUID, fmuType, instance name, copying of the name and the callbacks.
// ---------------------------------------------------------------------------------------------

/// Instantiate `kind` with raw arguments and a fresh log; returns the component and records.
fn instantiate_raw(
    kind: Kind,
    name: Option<&str>,
    ty: fmi2Type,
    guid: Option<&str>,
) -> (fmi2Component, qddot_tests::logger::LogHandle) {
    let f = fmu(kind);
    let log = qddot_tests::logger::LogHandle::new();
    let cb = log.callbacks();
    let name_c = name.map(cstr);
    let guid_c = guid.map(cstr);
    // SAFETY: valid or NULL strings and a valid callbacks struct, alive during the call.
    let c = unsafe {
        f.instantiate(
            name_c.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
            ty,
            guid_c.as_ref().map_or(std::ptr::null(), |s| s.as_ptr()),
            std::ptr::null(),
            &cb,
            fmi2False,
            fmi2False,
        )
    };
    (c, log)
}

#[test]
fn guid_mismatch_returns_null_with_a_message() {
    for kind in Kind::ALL {
        let good = fmu(kind).md.guid.clone();
        let other = Kind::ALL
            .into_iter()
            .find(|k| *k != kind)
            .map(|k| fmu(k).md.guid.clone())
            .expect("three FMUs");
        let upper = good.to_uppercase();
        let bad: Vec<Option<&str>> = vec![
            Some(&other),
            Some(&upper),
            Some(""),
            Some("{00000000-%s%n%x-0000}"),
            None,
        ];
        for g in bad {
            if g == Some(good.as_str()) {
                continue;
            }
            let (c, log) = instantiate_raw(kind, Some("guid-test"), fmi2CoSimulation, g);
            if !c.is_null() {
                // SAFETY: a live instance we must not leak.
                unsafe { fmu(kind).free_instance(c) };
                panic!("{kind:?}: fmi2Instantiate accepted GUID {g:?}");
            }
            let recs = log.sink.records();
            assert!(
                recs.iter()
                    .any(|r| r.status == fmi2Error && r.text.contains("GUID")),
                "{kind:?}: GUID {g:?} refused without a message naming the GUID: {recs:?}"
            );
            if let Some(g) = g.filter(|g| !g.is_empty()) {
                assert!(
                    recs.iter().any(|r| r.text.contains(g)),
                    "{kind:?}: the message should quote the GUID passed ({g}), verbatim: {recs:?}"
                );
            }
            for r in &recs {
                qddot_tests::check_record(r, log.env() as usize, "guid-test", &fmu(kind).md);
            }
        }
        let (c, _log) = instantiate_raw(kind, Some("guid-ok"), fmi2CoSimulation, Some(&good));
        assert!(
            !c.is_null(),
            "{kind:?}: the modelDescription's GUID was refused"
        );
        // SAFETY: live instance.
        unsafe { fmu(kind).free_instance(c) };
    }
    report("guid_mismatch_returns_null_with_a_message");
}

#[test]
fn wrong_fmu_type_returns_null_with_a_message() {
    for kind in Kind::ALL {
        let guid = fmu(kind).md.guid.clone();
        for ty in [fmi2ModelExchange, 2, -1, 1 << 20] {
            let (c, log) = instantiate_raw(kind, Some("type-test"), ty, Some(&guid));
            if !c.is_null() {
                // SAFETY: live instance.
                unsafe { fmu(kind).free_instance(c) };
                panic!(
                    "{kind:?}: fmi2Instantiate accepted fmuType {ty} (only Co-Simulation is declared)"
                );
            }
            let recs = log.sink.records();
            assert!(
                recs.iter()
                    .any(|r| r.status == fmi2Error && r.text.contains("fmuType")),
                "{kind:?}: fmuType {ty} refused without a message: {recs:?}"
            );
        }
    }
    report("wrong_fmu_type_returns_null_with_a_message");
}

#[test]
fn empty_and_null_instance_names_return_null_with_a_message() {
    for kind in Kind::ALL {
        let guid = fmu(kind).md.guid.clone();
        for name in [Some(""), None] {
            let (c, log) = instantiate_raw(kind, name, fmi2CoSimulation, Some(&guid));
            if !c.is_null() {
                // SAFETY: live instance.
                unsafe { fmu(kind).free_instance(c) };
                panic!("{kind:?}: fmi2Instantiate accepted instanceName {name:?}");
            }
            let recs = log.sink.records();
            assert!(
                recs.iter().any(|r| r.status == fmi2Error
                    && r.text.contains("instanceName")
                    && r.env == log.env() as usize),
                "{kind:?}: instanceName {name:?} refused without a message: {recs:?}"
            );
        }
    }
    report("empty_and_null_instance_names_return_null_with_a_message");
}

#[test]
fn instance_name_and_callbacks_are_copied_at_instantiation() {
    // §2.1.5: the pointers are only valid during fmi2Instantiate.
    for kind in Kind::ALL {
        let f = fmu(kind);
        let log = qddot_tests::logger::LogHandle::new();
        let decoy = qddot_tests::logger::LogHandle::new();
        let mut cb = Box::new(log.callbacks());
        let name = "copied-name-%s-100%".to_string();
        let mut name_c = cstr(&name).into_bytes_with_nul();
        let guid = cstr(&f.md.guid);
        // SAFETY: valid strings and callbacks during the call.
        let c = unsafe {
            f.instantiate(
                name_c.as_ptr().cast(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &*cb,
                fmi2False,
                fmi2False,
            )
        };
        assert!(!c.is_null());
        let name_ptr = name_c.as_ptr() as usize;
        // Scribble over what the master passed: the FMU must not look at it again.
        name_c.iter_mut().for_each(|b| *b = b'#');
        *name_c.last_mut().expect("NUL") = 0;
        // A master's struct may be gone after the call: no logger, another environment. An FMU
        // that read it again would log nowhere (no record below) or to the decoy.
        cb.logger = None;
        cb.componentEnvironment = decoy.env();
        let mut i = qddot_tests::Instance::adopt(f, c, log, &name);
        // Provoke an error message.
        let s = i.do_step(0.0, 1e-3);
        assert_eq!(s, fmi2Error, "fmi2DoStep in Instantiated");
        let recs = i.records();
        assert!(
            !recs.is_empty(),
            "{kind:?}: no message reached the logger passed at instantiation"
        );
        i.assert_log_well_formed(Some(name_ptr));
        assert!(
            decoy.sink.is_empty(),
            "{kind:?}: the FMU read the callbacks struct again"
        );
        drop(name_c);
        drop(cb);
    }
    report("instance_name_and_callbacks_are_copied_at_instantiation");
}

#[test]
fn percent_signs_in_names_and_values_are_never_interpreted() {
    // Checklist §7.1/§8.8: `message` is a printf format; the layer must send "%s" + the text.
    for kind in Kind::ALL {
        let name = "inst-%s%n%x%%-100%";
        let mut i = Instance::new(kind, name);
        i.drive(Phase::StepComplete);
        let mark = i.mark();
        let s = i.do_step(i.time + 1.0, i.h);
        expect_error_logged(
            &i,
            mark,
            "fmi2DoStep at a wrong time",
            s,
            &["currentCommunicationPoint"],
        );
        i.assert_log_well_formed(None);
        assert!(
            i.records()
                .iter()
                .all(|r| r.instance.as_deref() == Some(name))
        );
        recover(&mut i, "a wrong communication point");
    }
    report("percent_signs_in_names_and_values_are_never_interpreted");
}

#[test]
fn null_callbacks_and_null_logger_do_not_crash() {
    for kind in Kind::ALL {
        let f = fmu(kind);
        let guid = cstr(&f.md.guid);
        let name = cstr("no-callbacks");
        let empty = qddot_tests::ffi::fmi2CallbackFunctions {
            logger: None,
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: std::ptr::null_mut(),
        };
        for functions in [std::ptr::null(), &empty as *const _] {
            // SAFETY: valid strings; NULL or an all-NULL callbacks struct.
            let c = unsafe {
                f.instantiate(
                    name.as_ptr(),
                    fmi2CoSimulation,
                    guid.as_ptr(),
                    std::ptr::null(),
                    functions,
                    0,
                    1,
                )
            };
            if c.is_null() {
                continue; // refusing is acceptable: the standard requires the callbacks.
            }
            // A usable instance that logs nowhere, also on errors.
            // SAFETY: live instance, then freed.
            unsafe {
                assert_eq!(f.do_step(c, 0.0, 1e-3, 1), fmi2Error);
                assert_eq!(f.reset(c), fmi2OK);
                assert_eq!(f.setup_experiment(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
                assert_eq!(f.enter_initialization_mode(c), fmi2OK);
                let s = f.exit_initialization_mode(c);
                assert!(s == fmi2OK || s == fmi2Warning);
                let s = f.do_step(c, 0.0, 1e-3, 1);
                assert!(s == fmi2OK || s == fmi2Warning);
                f.free_instance(c);
            }
        }
    }
    report("null_callbacks_and_null_logger_do_not_crash");
}

#[test]
fn debug_logging_categories() {
    for kind in Kind::ALL {
        let mut i = Instance::try_new(kind, "debug-logging", true).expect("instantiate");
        i.drive(Phase::StepComplete);
        let traced = i
            .records()
            .iter()
            .filter(|r| r.category.as_deref() == Some("logCalls"))
            .count();
        assert!(
            traced >= 4,
            "{kind:?}: loggingOn = true but only {traced} logCalls messages"
        );
        let s = i.set_debug_logging(false, &[]);
        assert_eq!(s, fmi2OK);
        let mark = i.mark();
        let s = i.step();
        i.expect_ok("fmi2DoStep", s);
        assert!(
            i.records_since(mark)
                .iter()
                .all(|r| r.category.as_deref() != Some("logCalls")),
            "{kind:?}: call traces after fmi2SetDebugLogging(false)"
        );
        // Categories must be names from <LogCategories> (the Reference FMUs return Error).
        let mark = i.mark();
        let s = i.set_debug_logging(true, &["logNoSuchCategory"]);
        expect_error_logged(
            &i,
            mark,
            "fmi2SetDebugLogging(unknown category)",
            s,
            &["logNoSuchCategory"],
        );
        recover(&mut i, "an unknown log category");
        for cat in fmu(kind).md.log_categories.clone() {
            let s = i.set_debug_logging(true, &[&cat]);
            assert_eq!(
                s, fmi2OK,
                "{kind:?}: category {cat} from <LogCategories> refused"
            );
        }
        i.assert_log_well_formed(None);
    }
    report("debug_logging_categories");
}

// ---------------------------------------------------------------------------------------------
// fmi2DoStep: step sizes, communication points, stop time.
// ---------------------------------------------------------------------------------------------

#[test]
fn invalid_step_sizes_are_refused() {
    // 4_2: communicationStepSize must be > 0; NaN and infinities are not step sizes.
    for kind in Kind::ALL {
        let mut i = Instance::in_phase(kind, "bad-h", Phase::StepComplete);
        let reference = saved_state(&mut i);
        for h in [
            0.0,
            -0.0,
            -1e-3,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let t = i.time;
            let mark = i.mark();
            let s = i.do_step(t, h);
            expect_error_logged(
                &i,
                mark,
                &format!("fmi2DoStep(h = {h})"),
                s,
                &["communicationStepSize"],
            );
            // In the error state a correct step is refused too, until Reset or SetFMUstate.
            let mark = i.mark();
            let s = i.do_step(t, i.h);
            expect_error_logged(
                &i,
                mark,
                "fmi2DoStep in the error state",
                s,
                &["fmi2DoStep"],
            );
            // SAFETY: a live state of this FMU.
            let back = unsafe { i.set_state(reference) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
        }
        for t in [f64::NAN, f64::INFINITY] {
            let mark = i.mark();
            let s = i.do_step(t, i.h);
            expect_error_logged(
                &i,
                mark,
                &format!("fmi2DoStep(t = {t})"),
                s,
                &["currentCommunicationPoint"],
            );
            // SAFETY: as above.
            let back = unsafe { i.set_state(reference) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
        }
        release(&mut i, reference);
        recover(&mut i, "invalid step sizes");
    }
    report("invalid_step_sizes_are_refused");
}

#[test]
fn steps_must_start_at_the_fmus_time() {
    // §4.2.2: the first step starts at startTime; each next one where the last ended,
    // "up to numerical accuracy" (fmi-standard#1924).
    for kind in Kind::ALL {
        let mut i = Instance::new(kind, "comm-points");
        let s = i.setup(5.0, None);
        assert_eq!(s, fmi2OK);
        let st = i.enter();
        i.expect_ok("enter", st);
        let st = i.exit();
        i.expect_ok("exit", st);
        let h = i.h;
        let reference = saved_state(&mut i);
        for t in [0.0, 5.0 + h, 5.0 - h, 5.0 + 1e-6, -5.0, 1e300] {
            let mark = i.mark();
            let s = i.do_step(t, h);
            expect_error_logged(
                &i,
                mark,
                &format!("first fmi2DoStep at t = {t}, startTime 5"),
                s,
                &["currentCommunicationPoint", "5"],
            );
            // SAFETY: a live state of this FMU.
            let back = unsafe { i.set_state(reference) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
        }
        // Off by rounding only: accepted.
        let s = i.do_step(5.0 * (1.0 + 1e-14), h);
        i.expect_ok("fmi2DoStep at startTime·(1 + 1e-14)", s);
        // fmpy's points: start + (n + 1)·interval, computed from n, so steps jitter by an ulp.
        let mut t = 5.0 + h;
        for n in 1..200 {
            let next = 5.0 + (n + 1) as f64 * h;
            let s = i.do_step(t, next - t);
            i.expect_ok(&format!("fmpy-style step {n} ({t} → {next})"), s);
            t = next;
        }
        // Behind or ahead of the FMU's time: refused, with the expected time in the message.
        let here = saved_state(&mut i);
        for wrong in [t - h, t + h, t + 0.5 * h, t * (1.0 + 1e-6)] {
            let mark = i.mark();
            let s = i.do_step(wrong, h);
            expect_error_logged(
                &i,
                mark,
                &format!("fmi2DoStep at {wrong}, FMU time {t}"),
                s,
                &["currentCommunicationPoint"],
            );
            // SAFETY: a live state of this FMU.
            let back = unsafe { i.set_state(here) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
            i.time = t;
            let s = i.step();
            i.expect_ok("the right step after a restore", s);
            // SAFETY: as above.
            let back = unsafe { i.set_state(here) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
            i.time = t;
        }
        release(&mut i, here);
        recover(&mut i, "wrong communication points");
        release(&mut i, reference);
    }
    report("steps_must_start_at_the_fmus_time");
}

#[test]
fn steps_past_stop_time_are_refused() {
    // §2.1.6: with stopTimeDefined, a step past stopTime has to return fmi2Error.
    for kind in Kind::ALL {
        let mut i = Instance::new(kind, "stop-time");
        let h = i.h;
        let stop = 10.0 * h;
        assert_eq!(i.setup(0.0, Some(stop)), fmi2OK);
        let st = i.enter();
        i.expect_ok("enter", st);
        let st = i.exit();
        i.expect_ok("exit", st);
        for _ in 0..9 {
            let s = i.step();
            i.expect_ok("a step inside [start, stop]", s);
        }
        let reference = saved_state(&mut i);
        // The last step may end on stopTime up to rounding (fmpy: 4e-17 past it).
        let t = i.time;
        let s = i.do_step(t, stop - t + 4e-17);
        i.expect_ok("the last step ending at stopTime + 4e-17", s);
        let mark = i.mark();
        let s = i.do_step(i.time, h);
        expect_error_logged(&i, mark, "a step beyond stopTime", s, &["stopTime"]);
        // SAFETY: a live state of this FMU.
        let back = unsafe { i.set_state(reference) };
        i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
        i.time = t;
        let mark = i.mark();
        let s = i.do_step(t, 2.0 * h);
        expect_error_logged(&i, mark, "a step across stopTime", s, &["stopTime"]);
        release(&mut i, reference);
        recover(&mut i, "a step past stopTime");
        // stopTime before startTime is refused by fmi2SetupExperiment.
        let _ = i.reset();
        let mark = i.mark();
        let s = i.setup(1.0, Some(0.5));
        expect_error_logged(
            &i,
            mark,
            "fmi2SetupExperiment(start 1, stop 0.5)",
            s,
            &["stopTime"],
        );
        recover(&mut i, "stopTime < startTime");
    }
    report("steps_past_stop_time_are_refused");
}

// ---------------------------------------------------------------------------------------------
// Non-finite and huge inputs and parameters.
// ---------------------------------------------------------------------------------------------

#[test]
fn plant_refuses_non_finite_inputs_and_keeps_the_value() {
    // plant-fmu/documentation.html: a non-finite input is refused by fmi2SetReal with fmi2Error;
    // the previous value and the plant state are kept.
    let mut i = Instance::in_phase(Kind::Plant, "plant-nan", Phase::StepComplete);
    let inputs: Vec<Variable> = i
        .fmu
        .md
        .filter(|v| v.causality == Causality::Input)
        .cloned()
        .collect();
    assert_eq!(inputs.len(), 28);
    let outputs = i.vrs(Causality::Output, BaseType::Real);
    for _ in 0..5 {
        let st = i.step();
        i.expect_ok("step", st);
    }
    let reference = saved_state(&mut i);
    let (_, outs_before) = i.get_real(&outputs);
    for v in &inputs {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (_, before) = i.get_real(&[v.value_reference]);
            let mark = i.mark();
            let s = i.set_real(&[v.value_reference], &[bad]);
            expect_error_logged(
                &i,
                mark,
                &format!("fmi2SetReal(`{}` = {bad})", v.name),
                s,
                &[&v.name],
            );
            let (s, after) = i.get_real(&[v.value_reference]);
            i.expect_ok("fmi2GetReal in Error (debug values)", s);
            assert_eq!(
                after[0].to_bits(),
                before[0].to_bits(),
                "`{}` changed to {}",
                v.name,
                after[0]
            );
            let (_, outs) = i.get_real(&outputs);
            assert_eq!(
                outs.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                outs_before.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                "outputs changed after a refused input"
            );
            // SAFETY: a live state of this FMU.
            let back = unsafe { i.set_state(reference) };
            i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
        }
    }
    // The same in Instantiated and Initialization Mode, where inputs may be set too.
    for phase in [Phase::Fresh, Phase::InitializationMode] {
        let mut j = Instance::in_phase(Kind::Plant, "plant-nan-early", phase);
        let mark = j.mark();
        let s = j.set_real(&[inputs[3].value_reference], &[f64::NAN]);
        expect_error_logged(
            &j,
            mark,
            &format!("fmi2SetReal(NaN) in {phase:?}"),
            s,
            &[&inputs[3].name],
        );
        recover(&mut j, "a refused NaN input");
    }
    release(&mut i, reference);
    recover(&mut i, "refused non-finite inputs");
    report("plant_refuses_non_finite_inputs_and_keeps_the_value");
}

#[test]
fn estimator_accepts_non_finite_measurements_warns_once_per_streak_and_stays_finite() {
    // estimator-fmu/documentation.html: a NaN or infinite measurement skips that sensor's
    // update for the step, no output becomes NaN, and a warning is logged once per streak.
    let mut c = qddot_tests::coupled::Coupled::new("est-nan", 1);
    let outputs = c.est.vrs(Causality::Output, BaseType::Real);
    let q3 = c.est.vr("q_meas[3]");
    let a5 = c.est.vr("acc[5].y");
    let q1 = c.est.vr("q_meas[1]");
    // (input, value, first step, last step): two separate streaks on q_meas[3].
    let streaks = [
        (q3, f64::NAN, 100, 109),
        (a5, f64::INFINITY, 150, 154),
        (q1, f64::NEG_INFINITY, 200, 200),
        (q3, f64::NAN, 250, 259),
    ];
    let mut trace = Vec::new();
    let mut est_statuses = Vec::new();
    let mark = c.est.mark();
    for k in 0..320 {
        // The plant's values reach the estimator inside `step`; override them afterwards by
        // stepping the pieces by hand: plant, then the measurements, then the estimator.
        let injected: Vec<(u32, f64)> = streaks
            .iter()
            .filter(|(_, _, a, b)| (*a..=*b).contains(&k))
            .map(|(vr, v, _, _)| (*vr, *v))
            .collect();
        if injected.is_empty() {
            let [_, _, se] = c.step(&mut trace);
            est_statuses.push(se);
        } else {
            let t = c.steps as f64 * c.h;
            let q_d: Vec<u32> = c.plant.vrs(Causality::Input, BaseType::Real);
            let (src, dst): (Vec<u32>, Vec<u32>) = q_d
                .iter()
                .filter_map(|vr| {
                    let name = &c.plant.fmu.md.by_vr(*vr)?.name;
                    Some((c.traj.fmu.md.by_name(name)?.value_reference, *vr))
                })
                .unzip();
            let (_, v) = c.traj.get_real(&src);
            let st = c.plant.set_real(&dst, &v);
            c.plant.expect_ok("set plant inputs", st);
            let st = c.plant.do_step(t, c.h);
            c.plant.expect_ok("plant step", st);
            // The estimator inputs the plant feeds (same names).
            let (pvrs, meas): (Vec<u32>, Vec<u32>) = c
                .est
                .vrs(Causality::Input, BaseType::Real)
                .into_iter()
                .filter_map(|vr| {
                    let name = &c.est.fmu.md.by_vr(vr)?.name;
                    Some((c.plant.fmu.md.by_name(name)?.value_reference, vr))
                })
                .unzip();
            assert_eq!(meas.len(), 49, "q_meas, acc and gyro x/y/z of 7 links");
            let (_, mut values) = c.plant.get_real(&pvrs);
            for (vr, bad) in &injected {
                let pos = meas.iter().position(|m| m == vr).expect("an input");
                values[pos] = *bad;
            }
            let s = c.est.set_real(&meas, &values);
            assert_eq!(
                s, fmi2OK,
                "the estimator must accept non-finite measurements (step {k})"
            );
            let se = c.est.do_step(t, c.h);
            c.est
                .expect_ok("estimator step with a non-finite measurement", se);
            est_statuses.push(se);
            let st = c.traj.do_step(t, c.h);
            c.traj.expect_ok("trajectory step", st);
            c.steps += 1;
        }
        let (s, out) = c.est.get_real(&outputs);
        c.est.expect_ok("fmi2GetReal(outputs)", s);
        if let Some((vr, x)) = outputs.iter().zip(&out).find(|(_, x)| !x.is_finite()) {
            panic!("step {k}: estimator output vr {vr} = {x}");
        }
    }
    let warnings: Vec<String> = c
        .est
        .records_since(mark)
        .into_iter()
        .filter(|r| r.status == fmi2Warning)
        .map(|r| r.text)
        .collect();
    let count = |needle: &str| {
        warnings
            .iter()
            .filter(|w| w.contains(needle) && w.contains("not finite"))
            .count()
    };
    assert_eq!(
        count("q_meas[3]"),
        2,
        "two streaks on q_meas[3]: {warnings:#?}"
    );
    assert_eq!(count("acc[5]"), 1, "one streak on acc[5]: {warnings:#?}");
    assert_eq!(
        count("q_meas[1]"),
        1,
        "one streak on q_meas[1]: {warnings:#?}"
    );
    for (_, _, first, _) in streaks {
        assert_eq!(
            est_statuses[first], fmi2Warning,
            "the step starting a streak (step {first}) returns fmi2Warning"
        );
    }
    c.est.assert_log_well_formed(None);
    report("estimator_accepts_non_finite_measurements_warns_once_per_streak_and_stays_finite");
}

/// Set a Real parameter in Instantiated, then run the initialization; returns the statuses of
/// the set and of fmi2ExitInitializationMode and the messages logged.
fn init_with(i: &mut Instance, v: &Variable, x: f64) -> (fmi2Status, fmi2Status, Vec<String>) {
    let s = i.reset();
    i.expect("fmi2Reset", s, &[fmi2OK]);
    let st = i.setup(0.0, None);
    i.expect_ok("setup", st);
    let mark = i.mark();
    let set = i.set_real(&[v.value_reference], &[x]);
    if set == fmi2Error {
        return (
            set,
            fmi2Error,
            i.records_since(mark).into_iter().map(|r| r.text).collect(),
        );
    }
    let st = i.enter();
    i.expect_ok("enter", st);
    let exit = i.exit();
    (
        set,
        exit,
        i.records_since(mark).into_iter().map(|r| r.text).collect(),
    )
}

fn real_parameters(kind: Kind) -> Vec<Variable> {
    fmu(kind)
        .md
        .filter(|v| v.causality == Causality::Parameter && v.base_type == BaseType::Real)
        .cloned()
        .collect()
}

#[test]
fn non_finite_parameters_are_refused_at_exit_initialization_mode() {
    // The FMUs' documentation: a parameter out of range is refused at
    // fmi2ExitInitializationMode with fmi2Error. A NaN or infinite parameter is never in range.
    let mut problems = Vec::new();
    let mut cases = 0;
    for kind in Kind::ALL {
        let mut i = Instance::new(kind, "nan-parameter");
        for v in real_parameters(kind) {
            for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                cases += 1;
                let (set, exit, log) = init_with(&mut i, &v, x);
                if exit != fmi2Error {
                    problems.push(format!(
                        "{kind:?} `{}` = {x}: fmi2SetReal {}, fmi2ExitInitializationMode {} (expected fmi2Error)",
                        v.name,
                        status_name(set),
                        status_name(exit)
                    ));
                }
                let _ = log;
            }
        }
        recover(&mut i, "refused parameters");
    }
    assert!(
        problems.is_empty(),
        "{} of {cases} non-finite parameter values were not refused:\n{}",
        problems.len(),
        problems.join("\n")
    );
    report("non_finite_parameters_are_refused_at_exit_initialization_mode");
}

#[test]
fn parameter_refusals_name_the_parameter() {
    // The FMUs' documentation promises "a message naming it"; a master only knows the names in
    // the modelDescription, so that is the name the message must contain.
    let mut problems = Vec::new();
    let mut cases = 0;
    for kind in Kind::ALL {
        let mut i = Instance::new(kind, "named-parameter");
        for v in real_parameters(kind) {
            cases += 1;
            let (_, exit, log) = init_with(&mut i, &v, f64::NAN);
            if exit == fmi2Error && !log.iter().any(|m| m.contains(&v.name)) {
                problems.push(format!("{kind:?} `{}` = NaN: refused with {log:?}", v.name));
            }
        }
    }
    assert!(
        problems.is_empty(),
        "{} of {cases} refusals do not name the modelDescription variable:\n{}",
        problems.len(),
        problems.join("\n")
    );
    report("parameter_refusals_name_the_parameter");
}

fn outputs_finite(i: &mut Instance) -> Result<(), String> {
    let outs = i.vrs(Causality::Output, BaseType::Real);
    let (s, v) = i.get_real(&outs);
    if s != fmi2OK && s != fmi2Warning {
        return Err(format!("fmi2GetReal(outputs) returned {}", status_name(s)));
    }
    match outs.iter().zip(&v).find(|(_, x)| !x.is_finite()) {
        Some((vr, x)) => Err(format!(
            "output `{}` = {x}",
            i.fmu.md.by_vr(*vr).map_or("?", |v| &v.name)
        )),
        None => Ok(()),
    }
}

const DOCUMENTED: [fmi2Status; 4] = [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error];

#[test]
fn huge_values_give_documented_statuses_and_never_non_finite_outputs() {
    // No status is prescribed for 1e300; what is required: no crash, no fmi2Fatal, a message
    // with every fmi2Error, and a call that reports success leaves every output finite.
    let mut problems = Vec::new();
    let mut counts = [0usize; 4];
    let mut tally = |s: fmi2Status| {
        if let Some(k) = DOCUMENTED.iter().position(|d| *d == s) {
            counts[k] += 1;
        }
    };
    for kind in Kind::ALL {
        // Inputs, each set to ±1e300 in StepComplete, then a few steps.
        let mut i = Instance::in_phase(kind, "huge", Phase::StepComplete);
        let reference = saved_state(&mut i);
        let t0 = i.time;
        for vr in i.vrs(Causality::Input, BaseType::Real) {
            for x in [1e300, -1e300] {
                let s = i.set_real(&[vr], &[x]);
                tally(s);
                if s != fmi2OK {
                    problems.push(format!(
                        "{kind:?}: fmi2SetReal(vr {vr} = {x:e}) returned {} for a finite value",
                        status_name(s)
                    ));
                }
                for _ in 0..3 {
                    let mark = i.mark();
                    let s = i.step();
                    tally(s);
                    if !DOCUMENTED.contains(&s) {
                        problems.push(format!(
                            "{kind:?}: vr {vr} = {x:e}: fmi2DoStep returned {}",
                            status_name(s)
                        ));
                    }
                    if s == fmi2Error {
                        if i.records_since(mark).is_empty() {
                            problems.push(format!(
                                "{kind:?}: vr {vr} = {x:e}: fmi2Error without a message"
                            ));
                        }
                        break;
                    }
                    if let Err(e) = outputs_finite(&mut i) {
                        problems.push(format!(
                            "{kind:?}: input vr {vr} = {x:e}: fmi2DoStep returned {} but {e}",
                            status_name(s)
                        ));
                        break;
                    }
                }
                // SAFETY: a live state of this FMU.
                let back = unsafe { i.set_state(reference) };
                i.expect("fmi2SetFMUstate", back, &[fmi2OK]);
                i.time = t0;
            }
        }
        release(&mut i, reference);
        // Parameters, each set to 1e300 (and -1e300), then initialization and a few steps.
        for v in real_parameters(kind) {
            for x in [1e300, -1e300] {
                let (set, exit, log) = init_with(&mut i, &v, x);
                tally(set);
                tally(exit);
                if exit == fmi2Error {
                    if log.is_empty() {
                        problems.push(format!(
                            "{kind:?} `{}` = {x:e}: refused without a message",
                            v.name
                        ));
                    }
                    continue;
                }
                if !DOCUMENTED.contains(&exit) {
                    problems.push(format!(
                        "{kind:?} `{}` = {x:e}: fmi2ExitInitializationMode returned {}",
                        v.name,
                        status_name(exit)
                    ));
                    continue;
                }
                if let Err(e) = outputs_finite(&mut i) {
                    problems.push(format!(
                        "{kind:?} `{}` = {x:e}: initialization accepted it but {e}",
                        v.name
                    ));
                    continue;
                }
                for _ in 0..3 {
                    let mark = i.mark();
                    let s = i.step();
                    tally(s);
                    if s == fmi2Error {
                        if i.records_since(mark).is_empty() {
                            problems.push(format!(
                                "{kind:?} `{}` = {x:e}: fmi2Error without a message",
                                v.name
                            ));
                        }
                        break;
                    }
                    if !DOCUMENTED.contains(&s) {
                        problems.push(format!(
                            "{kind:?} `{}` = {x:e}: fmi2DoStep returned {}",
                            v.name,
                            status_name(s)
                        ));
                        break;
                    }
                    if let Err(e) = outputs_finite(&mut i) {
                        problems.push(format!(
                            "{kind:?} `{}` = {x:e}: fmi2DoStep returned {} but {e}",
                            v.name,
                            status_name(s)
                        ));
                        break;
                    }
                }
            }
        }
        recover(&mut i, "huge values");
    }
    println!("statuses seen (OK, Warning, Discard, Error): {counts:?}");
    assert!(
        problems.is_empty(),
        "{} problems with huge values:\n{}",
        problems.len(),
        problems.join("\n")
    );
    report("huge_values_give_documented_statuses_and_never_non_finite_outputs");
}

/// The child of `a_huge_communication_step_returns`: one fmi2DoStep(h = 1e300) per FMU.
#[test]
#[ignore = "run as a child process by a_huge_communication_step_returns"]
fn huge_step_child() {
    only_as_child("huge_step_child");
    let kinds: Vec<Kind> = match std::env::var("QDDOT_HUGE_STEP_FMU").as_deref() {
        Ok("Plant") => vec![Kind::Plant],
        Ok("Estimator") => vec![Kind::Estimator],
        _ => vec![Kind::Trajectory],
    };
    for kind in kinds {
        let mut i = Instance::in_phase(kind, "huge-step", Phase::StepComplete);
        let mark = i.mark();
        let s = i.do_step(i.time, 1e300);
        println!(
            "{kind:?}: fmi2DoStep(h = 1e300) returned {}",
            status_name(s)
        );
        assert!(DOCUMENTED.contains(&s), "{kind:?}: {}", status_name(s));
        if s == fmi2Error {
            assert!(
                !i.records_since(mark).is_empty(),
                "{kind:?}: fmi2Error without a message"
            );
        } else if (s == fmi2OK || s == fmi2Warning)
            && let Err(e) = outputs_finite(&mut i)
        {
            panic!(
                "{kind:?}: fmi2DoStep(h = 1e300) returned {} but {e}",
                status_name(s)
            );
        }
        recover(&mut i, "a huge step");
    }
}

#[test]
fn a_huge_communication_step_returns() {
    // canHandleVariableCommunicationStepSize = true, and no upper bound on h is declared, so a
    // master may pass any h > 0. h = 1e300 cannot be integrated; the FMU must still return
    // (refusing it with fmi2Error, or discarding it), not loop for ~1e304 internal steps.
    let mut failures = Vec::new();
    for kind in ["Trajectory", "Estimator", "Plant"] {
        match run_child(
            "huge_step_child",
            &[("QDDOT_HUGE_STEP_FMU", kind)],
            std::time::Duration::from_secs(30),
        ) {
            Ok(out) => {
                for l in out.lines().filter(|l| l.contains("returned")) {
                    println!("{l}");
                }
            }
            Err(e) => failures.push(format!("{kind}: {e}")),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    report("a_huge_communication_step_returns");
}

// ---------------------------------------------------------------------------------------------
// A panic inside model code.
// ---------------------------------------------------------------------------------------------

const PANIC_VICTIM: &str = "qddot-panic-victim";

/// Runs only as the child process of `a_panic_in_model_code_is_caught` (it needs
/// `QDDOT_FORCE_PANIC` set before the process starts, because changing the environment of a
/// multi-threaded test process is a data race).
#[test]
#[ignore = "run as a child process by a_panic_in_model_code_is_caught"]
fn panic_child() {
    only_as_child("panic_child");
    assert_eq!(
        std::env::var("QDDOT_FORCE_PANIC").as_deref(),
        Ok(PANIC_VICTIM),
        "run through a_panic_in_model_code_is_caught"
    );
    for kind in Kind::ALL {
        let mut bystander = Instance::in_phase(kind, "bystander", Phase::StepComplete);
        let mut i = Instance::in_phase(kind, PANIC_VICTIM, Phase::InitializationMode);
        let st = i.exit();
        i.expect_ok("exit", st);
        let mark = i.mark();
        let s = i.step();
        expect_error_logged(
            &i,
            mark,
            "fmi2DoStep that panics",
            s,
            &["panic in model code", "fmi2DoStep"],
        );
        i.assert_log_well_formed(None);
        // The instance is in the error state: debug reads work, steps are refused.
        let (s, _) = i.get_real(&i.vrs(Causality::Output, BaseType::Real));
        assert_eq!(s, fmi2OK, "{kind:?}: fmi2GetReal after the panic");
        assert_eq!(i.do_step(i.time, i.h), fmi2Error);
        // Reset makes it usable again (it panics again at its next step: same name).
        assert_eq!(i.reset(), fmi2OK, "{kind:?}: fmi2Reset after the panic");
        i.drive(Phase::InitializationMode);
        let st = i.exit();
        i.expect_ok("exit after reset", st);
        let mark = i.mark();
        let s = i.step();
        expect_error_logged(
            &i,
            mark,
            "the next panicking fmi2DoStep",
            s,
            &["panic in model code"],
        );
        // Other instances in the same process are unaffected.
        for _ in 0..5 {
            let st = bystander.step();
            bystander.expect_ok("bystander step", st);
        }
        assert!(
            bystander
                .records()
                .iter()
                .all(|r| !r.text.contains("panic"))
        );
    }
    println!("PANIC-CHILD-OK {} calls", thread_calls());
}

#[test]
fn a_panic_in_model_code_is_caught() {
    // The layer panics inside fmi2DoStep when QDDOT_FORCE_PANIC equals the instance name; the
    // process must survive and the call return fmi2Error with a log line.
    match run_child(
        "panic_child",
        &[("QDDOT_FORCE_PANIC", PANIC_VICTIM)],
        std::time::Duration::from_secs(120),
    ) {
        Ok(out) => {
            assert!(out.contains("PANIC-CHILD-OK"), "{out}");
            let line = out
                .lines()
                .find(|l| l.contains("PANIC-CHILD-OK"))
                .unwrap_or_default();
            println!("child: {line}");
        }
        Err(e) => panic!("the process did not survive the panics in model code: {e}"),
    }
    report("a_panic_in_model_code_is_caught");
}
