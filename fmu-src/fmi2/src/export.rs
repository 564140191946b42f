//! The C boundary: generic `unsafe` functions behind the 34 exported symbols.
//!
//! Each function checks its pointers (NULL instance → `fmi2Error`, NULL arrays with n > 0 →
//! `fmi2Error`, `fmi2FreeInstance(NULL)` a no-op), converts them into slices, and runs the safe
//! [`Instance`] method inside `catch_unwind`: a panic becomes `fmi2Error` (NULL from
//! `fmi2Instantiate`) plus a log line naming the function and the panic message, and never
//! unwinds across `extern "C"`. [`export_fmu!`](crate::export_fmu) emits the one-line shells.

use crate::ffi::*;
use crate::instance::Instance;
use crate::logger::Logger;
use crate::model::{Context, Model, ModelError};
use crate::state::Func;
use std::cell::RefCell;
use std::ffi::CStr;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Once;

const INSTANCE_MAGIC: u64 = 0x7164_646f_745f_6932; // "qddot_i2"

/// What `fmi2Component` points at: a tag, then the instance.
pub struct Component<M: Model> {
    magic: u64,
    /// The instance.
    pub inst: Instance<M>,
}

/// What `fmi2FMUstate` points at: a tag and the serialised state.
pub struct SavedState {
    magic: u64,
    bytes: Vec<u8>,
}
const STATE_MAGIC: u64 = 0x7164_646f_745f_7332; // "qddot_s2"

thread_local! {
    static IN_GUARD: RefCell<u32> = const { RefCell::new(0) };
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}
static HOOK: Once = Once::new();

/// Install (once) a panic hook that records the message of panics inside our guards instead
/// of printing them, and defers to the previous hook for every other panic of this library.
fn install_hook() {
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_GUARD.with(|g| *g.borrow()) > 0 {
                let msg = if let Some(s) = info.payload().downcast_ref::<&str>() {
                    (*s).to_owned()
                } else if let Some(s) = info.payload().downcast_ref::<String>() {
                    s.clone()
                } else {
                    "non-string panic payload".to_owned()
                };
                let at = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()));
                LAST_PANIC
                    .with(|p| *p.borrow_mut() = Some(format!("{msg}{}", at.unwrap_or_default())));
            } else {
                previous(info);
            }
        }));
    });
}

/// Run `f`, catching a panic; `Err(message)` if it panicked.
pub fn guard<R>(f: impl FnOnce() -> R) -> Result<R, String> {
    install_hook();
    IN_GUARD.with(|g| *g.borrow_mut() += 1);
    let r = catch_unwind(AssertUnwindSafe(f));
    IN_GUARD.with(|g| *g.borrow_mut() -= 1);
    r.map_err(|_| {
        LAST_PANIC
            .with(|p| p.borrow_mut().take())
            .unwrap_or_else(|| "unknown panic".to_owned())
    })
}

/// A slice from a C array; `None` if the pointer is NULL while `n > 0`.
///
/// # Safety
/// If non-NULL, `p` must point to `n` valid, initialised `T`.
pub unsafe fn in_slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: non-NULL with n elements, by the caller's contract (the FMI API's).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a C array; `None` if the pointer is NULL while `n > 0`.
///
/// # Safety
/// If non-NULL, `p` must point to `n` writable `T`.
pub unsafe fn out_slice<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() {
        None
    } else {
        // SAFETY: as for in_slice, writable.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A C string copied into Rust; `None` for NULL or invalid UTF-8.
///
/// # Safety
/// If non-NULL, `s` must be NUL-terminated.
pub unsafe fn c_str(s: fmi2String) -> Option<String> {
    if s.is_null() {
        return None;
    }
    // SAFETY: NUL-terminated by contract.
    unsafe { CStr::from_ptr(s) }
        .to_str()
        .ok()
        .map(str::to_owned)
}

/// Resolve a component pointer. `None` for NULL or for a pointer that is not one of ours.
///
/// # Safety
/// `c` must be NULL or a pointer returned by [`instantiate`] for the same `M` and not freed.
unsafe fn component<'a, M: Model>(c: fmi2Component) -> Option<&'a mut Component<M>> {
    if c.is_null() {
        return None;
    }
    // SAFETY: by contract a live Component<M>; the tag rejects some stray pointers.
    let comp = unsafe { &mut *(c as *mut Component<M>) };
    (comp.magic == INSTANCE_MAGIC).then_some(comp)
}

/// The shape of every instance function: resolve, guard, finish.
///
/// # Safety
/// As for [`component`].
pub unsafe fn call<M: Model>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Instance<M>) -> Result<fmi2Status, ModelError>,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M>(c) }) else {
        return fmi2Error;
    };
    let p: *mut Instance<M> = &mut comp.inst;
    // SAFETY: `p` is valid for the whole call; the closure's borrow ends before the reborrows below.
    match guard(|| f(unsafe { &mut *p })) {
        Ok(r) => unsafe { &mut *p }.finish(func, r),
        Err(msg) => {
            let inst = unsafe { &mut *p };
            inst.finish(
                func,
                Err(ModelError::error(format!("panic in model code: {msg}"))),
            )
        }
    }
}

fn null_arg(what: &str) -> ModelError {
    ModelError::error(format!("{what} is NULL while its length is > 0"))
}

/// `fmi2Instantiate`.
///
/// # Safety
/// Pointers as the FMI 2.0 standard specifies (strings NUL-terminated or NULL; `functions`
/// valid or NULL).
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    let r = guard(|| {
        // Copy everything: the pointers are only valid during this call.
        // SAFETY: `functions` is valid or NULL by contract.
        let callbacks = unsafe { functions.as_ref() }.copied();
        let (logger_cb, env) = callbacks.map_or((None, std::ptr::null_mut()), |f| {
            (f.logger, f.componentEnvironment)
        });
        // SAFETY: NUL-terminated or NULL by contract.
        let name = unsafe { c_str(instance_name) };
        let logger = Logger::new(
            logger_cb,
            env,
            name.as_deref().unwrap_or(""),
            logging_on != 0,
        );
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            logger.error("fmi2Instantiate: instanceName must be a non-empty string");
            return std::ptr::null_mut();
        };
        if fmu_type != fmi2CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: fmuType {fmu_type} requested, but this FMU implements only Co-Simulation (fmi2CoSimulation = 1)"
            ));
            return std::ptr::null_mut();
        }
        // SAFETY: as above.
        let resource_dir =
            unsafe { c_str(resource_location) }.and_then(|u| crate::uri::uri_to_path(&u));
        let ctx = Context {
            instance_name: name,
            resource_dir,
        };
        let interface = match M::interface(&ctx) {
            Ok(i) => i,
            Err(e) => {
                logger.error(&format!("fmi2Instantiate: {}", e.message));
                return std::ptr::null_mut();
            }
        };
        let expected = interface.guid();
        // SAFETY: as above.
        match unsafe { c_str(guid) } {
            Some(g) if g == expected => {}
            g => {
                logger.error(&format!(
                    "fmi2Instantiate: GUID mismatch: the binary is {expected}, the master passed {}",
                    g.as_deref().unwrap_or("NULL")
                ));
                return std::ptr::null_mut();
            }
        }
        match Instance::<M>::new(ctx, logger, interface) {
            Ok(inst) => Box::into_raw(Box::new(Component {
                magic: INSTANCE_MAGIC,
                inst,
            })) as fmi2Component,
            Err(e) => {
                // The logger moved into the failed constructor; make a fresh one to report.
                let l = Logger::new(logger_cb, env, "", true);
                l.error(&format!("fmi2Instantiate: {}", e.message));
                std::ptr::null_mut()
            }
        }
    });
    r.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance` (NULL is a no-op).
///
/// # Safety
/// `c` is NULL or a live instance of `M`; it must not be used afterwards.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: forwarded contract.
    let Some(comp) = (unsafe { component::<M>(c) }) else {
        return;
    };
    comp.magic = 0;
    let _ = guard(|| {
        // SAFETY: allocated by `instantiate` with Box::into_raw.
        drop(unsafe { Box::from_raw(c as *mut Component<M>) });
    });
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SetDebugLogging", |inst| {
            let cats = in_slice(categories, n).ok_or_else(|| null_arg("categories"))?;
            let mut names = Vec::with_capacity(n);
            for p in cats {
                names.push(
                    c_str(*p)
                        .ok_or_else(|| ModelError::error("a category is NULL or not UTF-8"))?,
                );
            }
            let refs: Vec<&str> = names.iter().map(String::as_str).collect();
            inst.set_debug_logging(on != 0, &refs)
        })
    }
}

macro_rules! getter {
    ($(#[$m:meta])* $name:ident, $cname:literal, $t:ty, $method:ident) => {
        $(#[$m])*
        /// # Safety
        /// FMI 2.0 contract (arrays of `nvr` elements or NULL with `nvr == 0`).
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(c, $cname, |inst| {
                    let vrs = in_slice(vr, nvr).ok_or_else(|| null_arg("vr"))?;
                    let out = out_slice(value, nvr).ok_or_else(|| null_arg("value"))?;
                    inst.$method(vrs, out)
                })
            }
        }
    };
}
getter!(
    /// `fmi2GetReal`.
    get_real, "fmi2GetReal", fmi2Real, get_real);
getter!(
    /// `fmi2GetInteger`.
    get_integer, "fmi2GetInteger", fmi2Integer, get_integer);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, "fmi2GetBoolean", fmi2Boolean, get_boolean);

macro_rules! setter {
    ($(#[$m:meta])* $name:ident, $cname:literal, $t:ty, $method:ident) => {
        $(#[$m])*
        /// # Safety
        /// FMI 2.0 contract.
        pub unsafe fn $name<M: Model>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe {
                call::<M>(c, $cname, |inst| {
                    let vrs = in_slice(vr, nvr).ok_or_else(|| null_arg("vr"))?;
                    let vals = in_slice(value, nvr).ok_or_else(|| null_arg("value"))?;
                    inst.$method(vrs, vals)
                })
            }
        }
    };
}
setter!(
    /// `fmi2SetReal`.
    set_real, "fmi2SetReal", fmi2Real, set_real);
setter!(
    /// `fmi2SetInteger`.
    set_integer, "fmi2SetInteger", fmi2Integer, set_integer);
setter!(
    /// `fmi2SetBoolean`.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, set_boolean);

/// `fmi2GetString`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetString", |inst| {
            let vrs = in_slice(vr, nvr).ok_or_else(|| null_arg("vr"))?;
            let out = out_slice(value, nvr).ok_or_else(|| null_arg("value"))?;
            let strings = inst.get_string(vrs)?;
            for (o, s) in out.iter_mut().zip(strings) {
                *o = s.as_ptr();
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetString` (copies every string).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SetString", |inst| {
            let vrs = in_slice(vr, nvr).ok_or_else(|| null_arg("vr"))?;
            let vals = in_slice(value, nvr).ok_or_else(|| null_arg("value"))?;
            let mut copied = Vec::with_capacity(nvr);
            for p in vals {
                copied.push(c_str(*p).ok_or_else(|| {
                    ModelError::error("fmi2SetString: a value is NULL or not UTF-8")
                })?);
            }
            inst.set_string(vrs, &copied)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    _tolerance_defined: fmi2Boolean,
    _tolerance: fmi2Real,
    start: fmi2Real,
    stop_defined: fmi2Boolean,
    stop: fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", |inst| {
            inst.setup_experiment(start, (stop_defined != 0).then_some(stop))
        })
    }
}

macro_rules! simple {
    ($(#[$m:meta])* $name:ident, $cname:literal, $method:ident) => {
        $(#[$m])*
        /// # Safety
        /// FMI 2.0 contract.
        pub unsafe fn $name<M: Model>(c: fmi2Component) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { call::<M>(c, $cname, |inst| inst.$method()) }
        }
    };
}
simple!(
    /// `fmi2EnterInitializationMode`.
    enter_initialization_mode, "fmi2EnterInitializationMode", enter_initialization_mode);
simple!(
    /// `fmi2ExitInitializationMode`.
    exit_initialization_mode, "fmi2ExitInitializationMode", exit_initialization_mode);
simple!(
    /// `fmi2Terminate`.
    terminate, "fmi2Terminate", terminate);
simple!(
    /// `fmi2Reset`.
    reset, "fmi2Reset", reset);

/// `fmi2DoStep`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    t: fmi2Real,
    h: fmi2Real,
    _no_set_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call::<M>(c, "fmi2DoStep", |inst| inst.do_step(t, h)) }
}

/// `fmi2CancelStep`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2CancelStep", |inst| {
            inst.unsupported(
                Func::CancelStep,
                "fmi2CancelStep",
                "this FMU never runs a step asynchronously",
            )
        })
    }
}

/// `fmi2GetDirectionalDerivative` (not provided).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_directional_derivative<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetDirectionalDerivative", |inst| {
            inst.unsupported(
                Func::GetDirectionalDerivative,
                "fmi2GetDirectionalDerivative",
                "providesDirectionalDerivative=\"false\"",
            )
        })
    }
}

/// `fmi2SetRealInputDerivatives` (not provided).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_real_input_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SetRealInputDerivatives", |inst| {
            inst.unsupported(
                Func::SetRealInputDerivatives,
                "fmi2SetRealInputDerivatives",
                "canInterpolateInputs=\"false\"",
            )
        })
    }
}

/// `fmi2GetRealOutputDerivatives` (not provided).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_output_derivatives<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetRealOutputDerivatives", |inst| {
            inst.unsupported(
                Func::GetRealOutputDerivatives,
                "fmi2GetRealOutputDerivatives",
                "maxOutputDerivativeOrder=\"0\"",
            )
        })
    }
}

/// `fmi2GetStatus` / `fmi2GetIntegerStatus` / `fmi2GetStringStatus`: nothing to report.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    name: &'static str,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe { call::<M>(c, name, |inst| inst.get_status(kind, name).map(|()| fmi2OK)) }
}

/// `fmi2GetRealStatus`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetRealStatus", |inst| {
            let out = value
                .as_mut()
                .ok_or_else(|| ModelError::error("value is NULL"))?;
            *out = inst.get_real_status(kind)?;
            Ok(fmi2OK)
        })
    }
}

/// `fmi2GetBooleanStatus`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetBooleanStatus", |inst| {
            let out = value
                .as_mut()
                .ok_or_else(|| ModelError::error("value is NULL"))?;
            *out = fmi2Boolean::from(inst.get_boolean_status(kind)?);
            Ok(fmi2OK)
        })
    }
}

/// # Safety
/// `s` is NULL or was made by this module.
unsafe fn saved<'a>(s: fmi2FMUstate) -> Result<&'a mut SavedState, ModelError> {
    if s.is_null() {
        return Err(ModelError::error("FMUstate is NULL"));
    }
    // SAFETY: by contract one of ours; the tag rejects some stray pointers.
    let st = unsafe { &mut *(s as *mut SavedState) };
    if st.magic != STATE_MAGIC {
        return Err(ModelError::error(
            "FMUstate was not made by this FMU (or was freed)",
        ));
    }
    Ok(st)
}

/// `fmi2GetFMUstate`: allocates if `*state` is NULL, otherwise reuses it.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2GetFMUstate", |inst| {
            let slot = state
                .as_mut()
                .ok_or_else(|| ModelError::error("FMUstate* is NULL"))?;
            if slot.is_null() {
                let mut bytes = Vec::new();
                inst.save(&mut bytes)?;
                *slot = Box::into_raw(Box::new(SavedState {
                    magic: STATE_MAGIC,
                    bytes,
                })) as fmi2FMUstate;
            } else {
                let st = saved(*slot)?;
                inst.save(&mut st.bytes)?;
            }
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SetFMUstate", |inst| {
            let st = saved(state)?;
            inst.restore(&st.bytes)
        })
    }
}

/// `fmi2FreeFMUstate` (`*state == NULL` is ignored; `*state` is set to NULL).
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2FreeFMUstate", |inst| {
            inst.check_state_call(Func::FreeFmuState, "fmi2FreeFMUstate")?;
            let Some(slot) = state.as_mut() else {
                return Ok(fmi2OK);
            };
            if slot.is_null() {
                return Ok(fmi2OK);
            }
            let st = saved(*slot)?;
            st.magic = 0;
            drop(Box::from_raw(*slot as *mut SavedState));
            *slot = std::ptr::null_mut();
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SerializedFMUstateSize", |inst| {
            inst.check_state_call(Func::SerializedFmuStateSize, "fmi2SerializedFMUstateSize")?;
            let st = saved(state)?;
            *size
                .as_mut()
                .ok_or_else(|| ModelError::error("size is NULL"))? = st.bytes.len();
            Ok(fmi2OK)
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    bytes: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2SerializeFMUstate", |inst| {
            inst.check_state_call(Func::SerializeFmuState, "fmi2SerializeFMUstate")?;
            let st = saved(state)?;
            if size < st.bytes.len() {
                return Err(ModelError::error(format!(
                    "buffer of {size} bytes is too small for the state's {} bytes (ask fmi2SerializedFMUstateSize)",
                    st.bytes.len()
                )));
            }
            let out = out_slice(bytes as *mut u8, st.bytes.len())
                .ok_or_else(|| null_arg("serializedState"))?;
            out.copy_from_slice(&st.bytes);
            Ok(fmi2OK)
        })
    }
}

/// `fmi2DeSerializeFMUstate`: checks the bytes (format, GUID, size, checksum) before trusting them.
///
/// # Safety
/// FMI 2.0 contract.
pub unsafe fn deserialize_fmu_state<M: Model>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        call::<M>(c, "fmi2DeSerializeFMUstate", |inst| {
            inst.check_state_call(Func::DeSerializeFmuState, "fmi2DeSerializeFMUstate")?;
            let data =
                in_slice(bytes as *const u8, size).ok_or_else(|| null_arg("serializedState"))?;
            crate::saved::check(inst.interface().guid(), data)?;
            let slot = state
                .as_mut()
                .ok_or_else(|| ModelError::error("FMUstate* is NULL"))?;
            if slot.is_null() {
                *slot = Box::into_raw(Box::new(SavedState {
                    magic: STATE_MAGIC,
                    bytes: data.to_vec(),
                })) as fmi2FMUstate;
            } else {
                let st = saved(*slot)?;
                st.bytes.clear();
                st.bytes.extend_from_slice(data);
            }
            Ok(fmi2OK)
        })
    }
}

/// Emit the 34 `fmi2*` functions of a Co-Simulation FMU for the model type `$model`.
///
/// Each is a one-line shell over the generic function of [`crate::export`] with the same name.
/// Use once per `cdylib`.
#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        mod __fmi2_exports {
            #![allow(non_snake_case, clippy::missing_safety_doc, missing_docs)]
            use super::*;
            use $crate::export as x;
            use $crate::ffi::*;
            type M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> fmi2String {
                c"default".as_ptr()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> fmi2String {
                c"2.0".as_ptr()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                on: fmi2Boolean,
                n: usize,
                cats: *const fmi2String,
            ) -> fmi2Status {
                unsafe { x::set_debug_logging::<M>(c, on, n, cats) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                name: fmi2String,
                ty: fmi2Type,
                guid: fmi2String,
                res: fmi2String,
                f: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                logging: fmi2Boolean,
            ) -> fmi2Component {
                unsafe { x::instantiate::<M>(name, ty, guid, res, f, visible, logging) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { x::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                td: fmi2Boolean,
                tol: fmi2Real,
                start: fmi2Real,
                sd: fmi2Boolean,
                stop: fmi2Real,
            ) -> fmi2Status {
                unsafe { x::setup_experiment::<M>(c, td, tol, start, sd, stop) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { x::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { x::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { x::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { x::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { x::get_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { x::get_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { x::get_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { x::get_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { x::set_real::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { x::set_integer::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { x::set_boolean::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                n: usize,
                v: *const fmi2String,
            ) -> fmi2Status {
                unsafe { x::set_string::<M>(c, vr, n, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { x::get_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { x::set_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { x::free_fmu_state::<M>(c, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                s: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { x::serialized_fmu_state_size::<M>(c, s, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                s: fmi2FMUstate,
                b: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { x::serialize_fmu_state::<M>(c, s, b, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                b: *const fmi2Byte,
                size: usize,
                s: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { x::deserialize_fmu_state::<M>(c, b, size, s) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _u: *const fmi2ValueReference,
                _nu: usize,
                _k: *const fmi2ValueReference,
                _nk: usize,
                _dk: *const fmi2Real,
                _du: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { x::get_directional_derivative::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { x::set_real_input_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _n: usize,
                _o: *const fmi2Integer,
                _v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { x::get_real_output_derivatives::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                t: fmi2Real,
                h: fmi2Real,
                p: fmi2Boolean,
            ) -> fmi2Status {
                unsafe { x::do_step::<M>(c, t, h, p) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { x::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                _v: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { x::get_status::<M>(c, k, "fmi2GetStatus") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { x::get_real_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                _v: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { x::get_status::<M>(c, k, "fmi2GetIntegerStatus") }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                v: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { x::get_boolean_status::<M>(c, k, v) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                k: fmi2StatusKind,
                _v: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { x::get_status::<M>(c, k, "fmi2GetStringStatus") }
            }

            // Every function above has the type `fmi2-api` declares for it, and none is
            // missing: a compile-time check against the project's one declaration.
            $crate::ffi::with_fmi2_functions!($crate::__check_exported_types);
        }
    };
}

/// Used by [`export_fmu!`]: builds a [`crate::ffi::Fmi2Functions`] from the exported
/// functions, which compiles only if each has its declared type.
#[doc(hidden)]
#[macro_export]
macro_rules! __check_exported_types {
    ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
        const _: $crate::ffi::Fmi2Functions = $crate::ffi::Fmi2Functions { $($name),* };
    };
}
