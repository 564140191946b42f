//! Layer tests with a small model that lives here (not shipped): the generic entry points are
//! called in-process through their C signatures, so the unsafe code runs without a .so.

use crate::export as x;
use crate::ffi::*;
use crate::variables::*;
use crate::{Context, Log, Model, ModelError, StepOutcome};
use serde::{Deserialize, Serialize};
use std::ffi::{CStr, CString, c_char, c_void};
use std::sync::{Mutex, OnceLock};

/// dx/dt = k·(u − x), y = x; `boom` panics in do_step; `warn` logs a warning each step.
#[derive(Serialize, Deserialize, Debug, Clone)]
struct Lag {
    x: f64,
}

struct H {
    u: RealVar,
    y: RealVar,
    k: RealVar,
    k2: RealVar,
    n: IntegerVar,
    boom: BooleanVar,
    label: StringVar,
    shape: IntegerVar,
}

fn table() -> &'static (Interface, H) {
    static T: OnceLock<(Interface, H)> = OnceLock::new();
    T.get_or_init(|| {
        let mut b = InterfaceBuilder::new("Lag", "first-order lag");
        let u = b.real(Var::real_input("u", 0.0).finite().unit("rad"));
        let y = b.real(Var::real_output("y").unit("rad"));
        let k = b.real(Var::real_parameter("k", 2.0).tunable().unit("Hz"));
        let k2 = b.real(Var::real_calculated_parameter("k2"));
        let n = b.integer(Var::integer_output("steps"));
        let boom = b.boolean(Var::boolean_parameter("boom", false));
        let label = b.string(Var::string_parameter("label", "lag"));
        let shape_type = EnumType::new(
            "Shape",
            "the lag's shape",
            &[("first_order", "one pole"), ("second_order", "two poles")],
        );
        let shape = b.integer(Var::enumeration_parameter(
            "shape",
            &shape_type,
            "first_order",
        ));
        b.default_experiment(0.0, 1.0, 0.01);
        (
            b.build(),
            H {
                u,
                y,
                k,
                k2,
                n,
                boom,
                label,
                shape,
            },
        )
    })
}

impl Model for Lag {
    fn interface(_: &Context) -> Result<&'static Interface, ModelError> {
        Ok(&table().0)
    }
    fn instantiate(_: &Context) -> Result<Self, ModelError> {
        Ok(Lag { x: 0.0 })
    }
    fn initialize(
        &mut self,
        v: &mut Values,
        _t0: f64,
        _log: &mut dyn Log,
    ) -> Result<(), ModelError> {
        let h = &table().1;
        if v.get(h.k) < 0.0 {
            return Err(ModelError::error(format!(
                "parameter k = {} must be ≥ 0",
                v.get(h.k)
            )));
        }
        v.set(h.k2, 2.0 * v.get(h.k));
        v.set(h.y, self.x);
        Ok(())
    }
    fn do_step(
        &mut self,
        v: &mut Values,
        _t: f64,
        dt: f64,
        log: &mut dyn Log,
    ) -> Result<StepOutcome, ModelError> {
        let h = &table().1;
        if v.get_boolean(h.boom) {
            panic!("boom requested");
        }
        if v.get_string(h.label) == "warn" {
            log.log(crate::Level::Warning, "label says warn");
        }
        let k = v.get(h.k);
        self.x += (v.get(h.u) - self.x) * (1.0 - (-k * dt).exp());
        v.set(h.y, self.x);
        v.set_integer(h.n, v.get_integer(h.n) + 1);
        Ok(StepOutcome::Completed)
    }
}

// --- a logger that records messages: the variadic callback is defined in C in real masters;
// here a Rust fn with the non-variadic prefix is enough because the layer always passes
// exactly one variadic argument (the message) with the format "%s".
/// (componentEnvironment, instance name, status, category, message)
type Record = (usize, String, i32, String, String);
static LOG: Mutex<Vec<Record>> = Mutex::new(Vec::new());

unsafe extern "C" fn record(
    env: *mut c_void,
    name: fmi2String,
    status: fmi2Status,
    cat: fmi2String,
    fmt: fmi2String,
    msg: fmi2String,
) {
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    assert_eq!(s(fmt), "%s");
    LOG.lock()
        .unwrap()
        .push((env as usize, s(name), status, s(cat), s(msg)));
}

fn callbacks(env: usize) -> fmi2CallbackFunctions {
    // SAFETY (test only): `record` takes exactly the arguments the layer passes.
    let logger: fmi2CallbackLogger = Some(unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(
                *mut c_void,
                fmi2String,
                fmi2Status,
                fmi2String,
                fmi2String,
                fmi2String,
            ),
            unsafe extern "C" fn(*mut c_void, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(record)
    });
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env as *mut c_void,
    }
}

fn messages_for(name: &str) -> Vec<(usize, i32, String, String)> {
    LOG.lock()
        .unwrap()
        .iter()
        .filter(|m| m.1 == name)
        .map(|m| (m.0, m.2, m.3.clone(), m.4.clone()))
        .collect()
}

fn instantiate(name: &str) -> fmi2Component {
    let n = CString::new(name).unwrap();
    let g = CString::new(table().0.guid()).unwrap();
    let cb = callbacks(0xabc);
    unsafe {
        x::instantiate::<Lag>(
            n.as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            c"file:///tmp/r%20x".as_ptr(),
            &cb,
            0,
            0,
        )
    }
}

fn initialized(name: &str, stop: Option<f64>) -> fmi2Component {
    let c = instantiate(name);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(
            x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, stop.is_some() as i32, stop.unwrap_or(0.0)),
            fmi2OK
        );
        assert_eq!(x::enter_initialization_mode::<Lag>(c), fmi2OK);
        assert_eq!(x::exit_initialization_mode::<Lag>(c), fmi2OK);
    }
    c
}

fn vr(v: RealVar) -> u32 {
    v.vr
}

#[test]
fn a_run_gives_the_closed_form() {
    let h = &table().1;
    let c = initialized("run", Some(1.0));
    let (k, u) = (2.0, 1.5);
    unsafe {
        assert_eq!(x::set_real::<Lag>(c, &vr(h.u), 1, &u), fmi2OK);
        let dt = 0.01;
        for i in 0..100 {
            assert_eq!(
                x::do_step::<Lag>(c, i as f64 * dt, dt, 1),
                fmi2OK,
                "step {i}"
            );
        }
        let mut y = 0.0;
        assert_eq!(x::get_real::<Lag>(c, &vr(h.y), 1, &mut y), fmi2OK);
        let exact = u * (1.0 - (-k * 1.0f64).exp());
        assert!((y - exact).abs() < 1e-12, "{y} vs {exact}");
        let mut n = 0;
        assert_eq!(x::get_integer::<Lag>(c, &h.n.vr, 1, &mut n), fmi2OK);
        assert_eq!(n, 100);
        assert_eq!(x::terminate::<Lag>(c), fmi2OK);
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_log_line() {
    let g = CString::new(table().0.guid()).unwrap();
    let cb = callbacks(7);
    unsafe {
        let c = x::instantiate::<Lag>(
            c"badguid".as_ptr(),
            fmi2CoSimulation,
            c"{nope}".as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        let c = x::instantiate::<Lag>(
            c"badtype".as_ptr(),
            fmi2ModelExchange,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        let c = x::instantiate::<Lag>(
            c"".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        let c = x::instantiate::<Lag>(
            std::ptr::null(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            0,
        );
        assert!(c.is_null());
        // NULL callbacks are tolerated
        let c = x::instantiate::<Lag>(
            c"nocb".as_ptr(),
            fmi2CoSimulation,
            g.as_ptr(),
            std::ptr::null(),
            std::ptr::null(),
            0,
            0,
        );
        assert!(!c.is_null());
        x::free_instance::<Lag>(c);
    }
    let m = messages_for("badguid");
    assert!(
        m.iter()
            .any(|m| m.0 == 7 && m.1 == fmi2Error && m.3.contains("GUID mismatch")),
        "{m:?}"
    );
    assert!(
        messages_for("badtype")
            .iter()
            .any(|m| m.3.contains("Co-Simulation"))
    );
}

#[test]
fn an_enumeration_takes_only_its_items() {
    let h = &table().1;
    let c = instantiate("enum");
    unsafe {
        assert_eq!(x::set_integer::<Lag>(c, &h.shape.vr, 1, &2), fmi2OK);
        for bad in [0, 3, -1] {
            assert_eq!(
                x::set_integer::<Lag>(c, &h.shape.vr, 1, &bad),
                fmi2Error,
                "{bad}"
            );
            assert_eq!(x::reset::<Lag>(c), fmi2OK);
            assert_eq!(x::set_integer::<Lag>(c, &h.shape.vr, 1, &2), fmi2OK);
        }
        assert_eq!(x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0), fmi2OK);
        assert_eq!(x::enter_initialization_mode::<Lag>(c), fmi2OK);
        let mut v = 0;
        assert_eq!(x::get_integer::<Lag>(c, &h.shape.vr, 1, &mut v), fmi2OK);
        assert_eq!(v, 2, "the refused values changed nothing");
        assert!(
            LOG.lock().unwrap().iter().any(|m| m
                .4
                .contains("`shape` = 3 is not an item of Shape (1 first_order, 2 second_order)")),
            "the refusal names the variable, the value and the items"
        );
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn null_instance_and_null_arrays() {
    let h = &table().1;
    unsafe {
        let null = std::ptr::null_mut();
        x::free_instance::<Lag>(null); // no-op
        assert_eq!(x::do_step::<Lag>(null, 0.0, 0.1, 1), fmi2Error);
        assert_eq!(x::terminate::<Lag>(null), fmi2Error);
        assert_eq!(x::get_real::<Lag>(null, &vr(h.y), 1, &mut 0.0), fmi2Error);
        let c = initialized("nulls", None);
        assert_eq!(
            x::get_real::<Lag>(c, std::ptr::null(), 1, &mut 0.0),
            fmi2Error
        );
        assert!(
            messages_for("nulls")
                .iter()
                .any(|m| m.3.contains("vr is NULL"))
        );
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        // n = 0 with NULL arrays is fine
        let c2 = initialized("nulls0", None);
        assert_eq!(
            x::get_real::<Lag>(c2, std::ptr::null(), 0, std::ptr::null_mut()),
            fmi2OK
        );
        assert_eq!(
            x::set_real::<Lag>(c2, std::ptr::null(), 0, std::ptr::null()),
            fmi2OK
        );
        x::free_instance::<Lag>(c);
        x::free_instance::<Lag>(c2);
    }
}

#[test]
fn bad_value_references_and_types() {
    let h = &table().1;
    unsafe {
        let c = initialized("vrs", None);
        assert_eq!(x::get_real::<Lag>(c, &999, 1, &mut 0.0), fmi2Error);
        let m = messages_for("vrs");
        assert!(
            m.iter()
                .any(|m| m.3.contains("unknown value reference 999")),
            "{m:?}"
        );
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        let c = {
            x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0);
            x::enter_initialization_mode::<Lag>(c);
            x::exit_initialization_mode::<Lag>(c);
            c
        };
        let mut i = 0;
        assert_eq!(x::get_integer::<Lag>(c, &vr(h.y), 1, &mut i), fmi2Error);
        assert!(
            messages_for("vrs")
                .iter()
                .any(|m| m.3.contains("is a Real, not a Integer"))
        );
        x::free_instance::<Lag>(c);
        let c = initialized("vrs2", None);
        // outputs, calculated parameters and fixed parameters after init cannot be set
        assert_eq!(x::set_real::<Lag>(c, &vr(h.y), 1, &1.0), fmi2Error);
        x::reset::<Lag>(c);
        x::free_instance::<Lag>(c);
        let c = initialized("vrs3", None);
        assert_eq!(x::set_real::<Lag>(c, &vr(h.k2), 1, &1.0), fmi2Error);
        x::free_instance::<Lag>(c);
        let c = initialized("vrs4", None);
        assert_eq!(
            x::set_boolean::<Lag>(c, &h.boom.vr, 1, &1),
            fmi2Error,
            "fixed parameter after init"
        );
        x::free_instance::<Lag>(c);
        // a tunable parameter may be set between steps
        let c = initialized("vrs5", None);
        assert_eq!(x::set_real::<Lag>(c, &vr(h.k), 1, &3.0), fmi2OK);
        // a finite-only input refuses NaN and keeps its value
        assert_eq!(x::set_real::<Lag>(c, &vr(h.u), 1, &1.0), fmi2OK);
        assert_eq!(x::set_real::<Lag>(c, &vr(h.u), 1, &f64::NAN), fmi2Error);
        let comp = &*(c as *mut x::Component<Lag>);
        assert_eq!(comp.inst.values().get(h.u), 1.0);
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn illegal_sequences_and_time_checks() {
    unsafe {
        let c = instantiate("seq");
        assert_eq!(
            x::do_step::<Lag>(c, 0.0, 0.1, 1),
            fmi2Error,
            "DoStep in Instantiated"
        );
        assert!(
            messages_for("seq")
                .iter()
                .any(|m| m.3.contains("illegal call sequence"))
        );
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        assert_eq!(
            x::enter_initialization_mode::<Lag>(c),
            fmi2Error,
            "no SetupExperiment"
        );
        x::free_instance::<Lag>(c);

        let c = initialized("time", Some(1.0));
        assert_eq!(x::do_step::<Lag>(c, 0.5, 0.1, 1), fmi2Error);
        assert!(messages_for("time").iter().any(|m| {
            m.3.contains("expected currentCommunicationPoint = 0 but was 0.5")
        }));
        x::free_instance::<Lag>(c);
        for (name, h) in [("h0", 0.0), ("hneg", -0.1), ("hnan", f64::NAN)] {
            let c = initialized(name, Some(1.0));
            assert_eq!(x::do_step::<Lag>(c, 0.0, h, 1), fmi2Error, "{name}");
            x::free_instance::<Lag>(c);
        }
        let c = initialized("past", Some(1.0));
        assert_eq!(x::do_step::<Lag>(c, 0.0, 0.6, 1), fmi2OK);
        assert_eq!(x::do_step::<Lag>(c, 0.6, 0.5, 1), fmi2Error);
        assert!(
            messages_for("past")
                .iter()
                .any(|m| m.3.contains("past stopTime"))
        );
        // Terminate after Error is tolerated (FMUChecker), then Reset makes it usable again
        assert_eq!(x::terminate::<Lag>(c), fmi2OK);
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        assert_eq!(x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 1, 1.0), fmi2OK);
        x::free_instance::<Lag>(c);
        // fmpy's last step lands 4e-17 past stopTime: accepted
        let c = initialized("ulp", Some(0.2));
        assert_eq!(x::do_step::<Lag>(c, 0.0, 0.1, 1), fmi2OK);
        assert_eq!(x::do_step::<Lag>(c, 0.1, 0.10000000000000003, 1), fmi2OK);
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn a_panic_in_model_code_becomes_an_error() {
    let h = &table().1;
    unsafe {
        let c = instantiate("panic");
        x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0);
        x::enter_initialization_mode::<Lag>(c);
        assert_eq!(x::set_boolean::<Lag>(c, &h.boom.vr, 1, &1), fmi2OK);
        x::exit_initialization_mode::<Lag>(c);
        assert_eq!(x::do_step::<Lag>(c, 0.0, 0.1, 1), fmi2Error);
        let m = messages_for("panic");
        assert!(
            m.iter()
                .any(|m| m.1 == fmi2Error && m.3.contains("panic in model code: boom requested")),
            "{m:?}"
        );
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn get_during_initialization_computes_initial_unknowns() {
    let h = &table().1;
    unsafe {
        let c = instantiate("init");
        x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0);
        x::enter_initialization_mode::<Lag>(c);
        x::set_real::<Lag>(c, &vr(h.k), 1, &4.0);
        let mut k2 = 0.0;
        assert_eq!(x::get_real::<Lag>(c, &vr(h.k2), 1, &mut k2), fmi2OK);
        assert_eq!(k2, 8.0);
        // a bad parameter is refused with a message naming it
        x::set_real::<Lag>(c, &vr(h.k), 1, &-1.0);
        assert_eq!(x::exit_initialization_mode::<Lag>(c), fmi2Error);
        assert!(
            messages_for("init")
                .iter()
                .any(|m| m.3.contains("parameter k = -1"))
        );
        x::free_instance::<Lag>(c);
        // a non-finite Real parameter is refused by the layer at initialization, by name
        let c = instantiate("init-nan");
        x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0);
        assert_eq!(x::set_real::<Lag>(c, &vr(h.k), 1, &f64::INFINITY), fmi2OK);
        x::enter_initialization_mode::<Lag>(c);
        assert_eq!(x::exit_initialization_mode::<Lag>(c), fmi2Error);
        assert!(
            messages_for("init-nan")
                .iter()
                .any(|m| m.3.contains("parameter `k` = inf must be finite"))
        );
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn strings_logging_and_warnings() {
    let h = &table().1;
    unsafe {
        let c = instantiate("str");
        let w = c"warn".as_ptr();
        assert_eq!(x::set_string::<Lag>(c, &h.label.vr, 1, &w), fmi2OK);
        x::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0);
        x::enter_initialization_mode::<Lag>(c);
        x::exit_initialization_mode::<Lag>(c);
        let mut out: fmi2String = std::ptr::null();
        assert_eq!(x::get_string::<Lag>(c, &h.label.vr, 1, &mut out), fmi2OK);
        assert_eq!(CStr::from_ptr(out).to_str().unwrap(), "warn");
        assert_eq!(x::do_step::<Lag>(c, 0.0, 0.1, 1), fmi2Warning);
        let m = messages_for("str");
        assert!(
            m.iter()
                .any(|m| m.0 == 0xabc && m.1 == fmi2Warning && m.2 == "logStatusWarning")
        );
        let cats = [c"logEvents".as_ptr(), c"bogus".as_ptr()];
        assert_eq!(
            x::set_debug_logging::<Lag>(c, 1, 2, cats.as_ptr()),
            fmi2Error
        );
        x::free_instance::<Lag>(c);
        let c = initialized("cats", None);
        let cats = [c"logCalls".as_ptr()];
        assert_eq!(x::set_debug_logging::<Lag>(c, 1, 1, cats.as_ptr()), fmi2OK);
        x::do_step::<Lag>(c, 0.0, 0.1, 1);
        assert!(
            messages_for("cats")
                .iter()
                .any(|m| m.2 == "logCalls" && m.3.contains("fmi2DoStep"))
        );
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn fmu_state_round_trips_bit_exactly_and_refuses_corruption() {
    let h = &table().1;
    unsafe {
        let c = initialized("state", None);
        x::set_real::<Lag>(c, &vr(h.u), 1, &1.0);
        for i in 0..10 {
            x::do_step::<Lag>(c, i as f64 * 0.01, 0.01, 1);
        }
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(x::get_fmu_state::<Lag>(c, &mut s), fmi2OK);
        let run = |c| {
            let mut ys = Vec::new();
            for i in 10..20 {
                x::do_step::<Lag>(c, i as f64 * 0.01, 0.01, 1);
                let mut y = 0.0;
                x::get_real::<Lag>(c, &vr(h.y), 1, &mut y);
                ys.push(y.to_bits());
            }
            ys
        };
        let a = run(c);
        assert_eq!(x::set_fmu_state::<Lag>(c, s), fmi2OK);
        let b = run(c);
        assert_eq!(a, b);
        // serialize, deserialize into another instance
        let mut size = 0;
        assert_eq!(x::serialized_fmu_state_size::<Lag>(c, s, &mut size), fmi2OK);
        let mut buf = vec![0 as c_char; size];
        assert_eq!(
            x::serialize_fmu_state::<Lag>(c, s, buf.as_mut_ptr(), size),
            fmi2OK
        );
        assert_eq!(
            x::serialize_fmu_state::<Lag>(c, s, buf.as_mut_ptr(), size - 1),
            fmi2Error
        );
        x::reset::<Lag>(c);
        let d = initialized("state2", None);
        let mut s2: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            x::deserialize_fmu_state::<Lag>(d, buf.as_ptr(), size, &mut s2),
            fmi2OK
        );
        assert_eq!(x::set_fmu_state::<Lag>(d, s2), fmi2OK);
        assert_eq!(run(d), a);
        // corrupted bytes and a wrong size are refused
        let mut bad = buf.clone();
        bad[size / 2] ^= 0x11;
        let mut s3: fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(
            x::deserialize_fmu_state::<Lag>(d, bad.as_ptr(), size, &mut s3),
            fmi2Error
        );
        assert!(s3.is_null());
        let e = initialized("state3", None);
        assert_eq!(
            x::deserialize_fmu_state::<Lag>(e, buf.as_ptr(), size - 3, &mut s3),
            fmi2Error
        );
        assert!(
            messages_for("state3")
                .iter()
                .any(|m| m.3.contains("refused FMU state"))
        );
        assert_eq!(x::free_fmu_state::<Lag>(c, &mut s), fmi2OK);
        assert!(s.is_null());
        assert_eq!(
            x::free_fmu_state::<Lag>(c, &mut s),
            fmi2OK,
            "freeing NULL is ignored"
        );
        x::free_fmu_state::<Lag>(d, &mut s2);
        for i in [c, d, e] {
            x::free_instance::<Lag>(i);
        }
    }
}

#[test]
fn status_functions() {
    unsafe {
        let c = initialized("status", None);
        let mut st = 0;
        assert_eq!(
            x::get_status::<Lag>(c, fmi2DoStepStatus, "fmi2GetStatus"),
            fmi2Discard
        );
        let mut t = -1.0;
        x::do_step::<Lag>(c, 0.0, 0.25, 1);
        assert_eq!(
            x::get_real_status::<Lag>(c, fmi2LastSuccessfulTime, &mut t),
            fmi2OK
        );
        assert_eq!(t, 0.25);
        assert_eq!(
            x::get_boolean_status::<Lag>(c, fmi2Terminated, &mut st),
            fmi2OK
        );
        assert_eq!(st, 0);
        assert_eq!(x::cancel_step::<Lag>(c), fmi2Error);
        x::free_instance::<Lag>(c);
        let c = initialized("status2", None);
        assert_eq!(x::get_directional_derivative::<Lag>(c), fmi2Error);
        assert!(
            messages_for("status2")
                .iter()
                .any(|m| m.3.contains("providesDirectionalDerivative"))
        );
        x::free_instance::<Lag>(c);
    }
}

#[test]
fn reset_restores_start_values() {
    let h = &table().1;
    unsafe {
        let c = initialized("reset", None);
        x::set_real::<Lag>(c, &vr(h.u), 1, &5.0);
        x::do_step::<Lag>(c, 0.0, 0.1, 1);
        assert_eq!(x::reset::<Lag>(c), fmi2OK);
        let comp = &*(c as *mut x::Component<Lag>);
        assert_eq!(comp.inst.values(), table().0.start_values());
        assert_eq!(comp.inst.model().x, 0.0);
        assert_eq!(
            comp.inst.ctx.resource_dir.as_deref(),
            Some(std::path::Path::new("/tmp/r x"))
        );
        x::free_instance::<Lag>(c);
    }
}
