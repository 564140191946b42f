//! The raw C API of the three FMUs, through their shared libraries, as a C master sees it.
//!
//! Expectations come from the FMI 2.0 standard (the Co-Simulation state table, §4.2.4, and the
//! common rules of §2.1) as summarised in `/work/shared/docs/fmi2-checklist.md` §1–§2, plus the
//! leniencies the export layer documents (`fmu-src/fmi2/src/state.rs`): inputs may be set in
//! Instantiated, every variable may be read in Initialization Mode, `fmi2Terminate` is accepted
//! after an error. They are written out here independently of the layer's own table.
//!
//! Every test prints the number of C-API calls it made (`--nocapture` shows them).

use qddot_tests::ffi::*;
use qddot_tests::md::Variable;
use qddot_tests::{BaseType, Instance, Kind, Phase, fmu, thread_calls, total_calls};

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
    fn c_name(self) -> &'static str {
        use Func::*;
        match self {
            GetTypesPlatform => "fmi2GetTypesPlatform",
            GetVersion => "fmi2GetVersion",
            SetDebugLogging => "fmi2SetDebugLogging",
            SetupExperiment => "fmi2SetupExperiment",
            EnterInitializationMode => "fmi2EnterInitializationMode",
            ExitInitializationMode => "fmi2ExitInitializationMode",
            Terminate => "fmi2Terminate",
            Reset => "fmi2Reset",
            GetReal => "fmi2GetReal",
            GetInteger => "fmi2GetInteger",
            GetBoolean => "fmi2GetBoolean",
            GetString => "fmi2GetString",
            SetReal => "fmi2SetReal",
            SetInteger => "fmi2SetInteger",
            SetBoolean => "fmi2SetBoolean",
            SetString => "fmi2SetString",
            GetFmuState => "fmi2GetFMUstate",
            SetFmuState => "fmi2SetFMUstate",
            FreeFmuState => "fmi2FreeFMUstate",
            SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            SerializeFmuState => "fmi2SerializeFMUstate",
            DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            DoStep => "fmi2DoStep",
            CancelStep => "fmi2CancelStep",
            GetStatus => "fmi2GetStatus",
            GetRealStatus => "fmi2GetRealStatus",
            GetIntegerStatus => "fmi2GetIntegerStatus",
            GetBooleanStatus => "fmi2GetBooleanStatus",
            GetStringStatus => "fmi2GetStringStatus",
            FreeInstance => "fmi2FreeInstance",
        }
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
    md.filter(|v| v.ty == ty && v.causality == "input")
        .next()
        .or_else(|| {
            md.filter(|v| v.ty == ty && v.causality == "parameter")
                .next()
        })
        .cloned()
}

/// The variable a cell reads for `fmi2Get<T>`: an output if there is one, else any variable.
fn get_target(kind: Kind, ty: BaseType) -> Option<Variable> {
    let md = &fmu(kind).md;
    md.filter(|v| v.ty == ty && v.causality == "output")
        .next()
        .or_else(|| md.filter(|v| v.ty == ty).next())
        .cloned()
}

/// The expected outcome of `f` in `phase`, from the standard's CS state table (FMI 2.0.5 §4.2.4;
/// checklist §1 "Legal in (CS)") and the capability flags in the modelDescriptions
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
        // fmi2SetupExperiment is required before fmi2EnterInitializationMode (§4.2.4, checklist §2).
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
        // No status can be provided without asynchronous steps → Discard (4_2 l.162).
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
            let vrs: Vec<u32> = get_target(kind, ty).map(|v| v.vr).into_iter().collect();
            match ty {
                BaseType::Real => i.get_real(&vrs).0,
                BaseType::Integer => i.get_integer(&vrs).0,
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
                    BaseType::Integer => i.set_integer(&[], &[]),
                    BaseType::Boolean => i.set_boolean(&[], &[]),
                    BaseType::String => i.set_string(&[], &[]),
                },
                Some(v) => {
                    let start = v.start.clone().unwrap_or_default();
                    match ty {
                        BaseType::Real => i.set_real(&[v.vr], &[start_real(&v)]),
                        BaseType::Integer => i.set_integer(&[v.vr], &[start.parse().unwrap_or(0)]),
                        BaseType::Boolean => {
                            i.set_boolean(&[v.vr], &[fmi2Boolean::from(start == "true")])
                        }
                        BaseType::String => i.set_string(&[v.vr], &[&start]),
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
            let unknown = [md.vrs("output", BaseType::Real)[0]];
            let known = [md.vrs("parameter", BaseType::Real)[0]];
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
                .vrs("input", BaseType::Real)
                .first()
                .copied()
                .unwrap_or(md.vrs("parameter", BaseType::Real)[0]);
            let order = [1];
            let value = [0.0];
            // SAFETY: arrays of one element.
            unsafe { fm.set_real_input_derivatives(c, &vr, 1, order.as_ptr(), value.as_ptr()) }
        }
        GetRealOutputDerivatives => {
            let vr = fm.md.vrs("output", BaseType::Real)[0];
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
