//! One FMU instance owned by a test: instantiated with the recording logger, freed on drop,
//! with safe wrappers (slices in, vectors out) over the raw calls and drivers into each
//! reachable state of the Co-Simulation state machine.

use crate::ffi::*;
use crate::fmu::{Fmu, Kind, fmu};
use crate::logger::{LogHandle, LogRecord};
use crate::md::{BaseType, Causality, Lookup};
use std::ffi::{CStr, CString, c_void};

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn allocate_memory(n: usize, size: usize) -> *mut c_void {
    // SAFETY: libc calloc.
    unsafe { calloc(n, size) }
}
unsafe extern "C" fn free_memory(p: *mut c_void) {
    // SAFETY: libc free of a pointer from allocate_memory (or NULL).
    unsafe { free(p) }
}

/// The memory callbacks real masters pass (fmpy, FMUChecker: `calloc`/`free`).
pub fn memory_callbacks() -> (fmi2CallbackAllocateMemory, fmi2CallbackFreeMemory) {
    (Some(allocate_memory), Some(free_memory))
}

/// A C string from test text (panics on an interior NUL: test data never has one).
pub fn cstr(s: &str) -> CString {
    CString::new(s).expect("test strings have no interior NUL")
}

/// The reachable states of the CS state machine a test can drive an instance into. `Fresh`
/// and `Instantiated` are both the standard's *Instantiated*; `Instantiated` has had
/// `fmi2SetupExperiment`, which the standard requires before `fmi2EnterInitializationMode`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Just after `fmi2Instantiate`.
    Fresh,
    /// After `fmi2SetupExperiment(start = 0, no stop time)`.
    Instantiated,
    /// After `fmi2EnterInitializationMode`.
    InitializationMode,
    /// After `fmi2ExitInitializationMode` and one `fmi2DoStep`.
    StepComplete,
    /// After `fmi2Terminate`.
    Terminated,
    /// After a `fmi2DoStep` at the wrong communication point returned `fmi2Error`.
    Error,
}

impl Phase {
    /// Every phase, in the order the drivers pass through them.
    pub const ALL: [Phase; 6] = [
        Phase::Fresh,
        Phase::Instantiated,
        Phase::InitializationMode,
        Phase::StepComplete,
        Phase::Terminated,
        Phase::Error,
    ];
    /// The standard's name of the state.
    pub fn state_name(self) -> &'static str {
        match self {
            Phase::Fresh | Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::Terminated => "Terminated",
            Phase::Error => "Error",
        }
    }
}

/// A live instance.
#[derive(Debug)]
pub struct Instance {
    /// Its FMU.
    pub fmu: &'static Fmu,
    /// The component pointer (never NULL while the instance lives).
    pub c: fmi2Component,
    /// Its logger environment and records.
    pub log: LogHandle,
    /// The instance name given to `fmi2Instantiate`.
    pub name: String,
    /// The communication step the drivers use (the DefaultExperiment's stepSize).
    pub h: f64,
    /// The FMU's time as far as the drivers know it (start time + completed steps).
    pub time: f64,
    freed: bool,
}

fn ok_or_warning(s: fmi2Status) -> bool {
    s == fmi2OK || s == fmi2Warning
}

impl Instance {
    /// Instantiate `kind` as a Co-Simulation slave named `name`, with its own GUID, the
    /// recording logger, `calloc`/`free` and `loggingOn = false`. Panics (showing the log) if
    /// the FMU returns NULL.
    pub fn new(kind: Kind, name: &str) -> Instance {
        match Self::try_new(kind, name, false) {
            Ok(i) => i,
            Err(log) => panic!("fmi2Instantiate({name}) of {kind:?} returned NULL; log: {log:#?}"),
        }
    }

    /// As [`Instance::new`], returning the log records instead of panicking on NULL.
    pub fn try_new(kind: Kind, name: &str, logging_on: bool) -> Result<Instance, Vec<LogRecord>> {
        let f = fmu(kind);
        let log = LogHandle::new();
        let mut cb = log.callbacks();
        (cb.allocateMemory, cb.freeMemory) = memory_callbacks();
        let cname = cstr(name);
        let guid = cstr(&f.md.guid);
        let res = cstr(&format!("file://{}", std::env::temp_dir().display()));
        // SAFETY: every pointer is valid for the duration of the call, as the standard requires.
        let c = unsafe {
            f.instantiate(
                cname.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                res.as_ptr(),
                &cb,
                fmi2False,
                fmi2Boolean::from(logging_on),
            )
        };
        if c.is_null() {
            return Err(log.sink.records());
        }
        let h =
            f.md.default_experiment
                .map_or(1e-3, |d| d.step_size.unwrap_or(1e-3));
        Ok(Instance {
            fmu: f,
            c,
            log,
            name: name.to_owned(),
            h,
            time: 0.0,
            freed: false,
        })
    }

    /// Wrap a component the caller instantiated with `log`'s callbacks.
    pub fn adopt(f: &'static Fmu, c: fmi2Component, log: LogHandle, name: &str) -> Instance {
        assert!(!c.is_null(), "adopt: NULL component");
        let h =
            f.md.default_experiment
                .map_or(1e-3, |d| d.step_size.unwrap_or(1e-3));
        Instance {
            fmu: f,
            c,
            log,
            name: name.to_owned(),
            h,
            time: 0.0,
            freed: false,
        }
    }

    /// All records so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.log.sink.records()
    }
    /// The number of records so far (a mark for [`Instance::records_since`]).
    pub fn mark(&self) -> usize {
        self.log.sink.len()
    }
    /// The records after a mark.
    pub fn records_since(&self, mark: usize) -> Vec<LogRecord> {
        self.log.sink.since(mark)
    }

    /// `fmi2FreeInstance`, now.
    pub fn free(mut self) {
        self.free_now();
    }
    fn free_now(&mut self) {
        if !self.freed {
            self.freed = true;
            // SAFETY: a live component of this FMU, not used afterwards.
            unsafe { self.fmu.free_instance(self.c) }
        }
    }

    /// `fmi2SetupExperiment(c, toleranceDefined = false, 0, start, stop.is_some(), stop)`.
    pub fn setup(&mut self, start: f64, stop: Option<f64>) -> fmi2Status {
        // SAFETY: live component.
        let s = unsafe {
            self.fmu.setup_experiment(
                self.c,
                fmi2False,
                0.0,
                start,
                fmi2Boolean::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        if s == fmi2OK {
            self.time = start;
        }
        s
    }
    /// `fmi2EnterInitializationMode`.
    pub fn enter(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { self.fmu.enter_initialization_mode(self.c) }
    }
    /// `fmi2ExitInitializationMode`.
    pub fn exit(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { self.fmu.exit_initialization_mode(self.c) }
    }
    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> fmi2Status {
        // SAFETY: live component.
        unsafe { self.fmu.terminate(self.c) }
    }
    /// `fmi2Reset` (the drivers' time goes back to 0 on success).
    pub fn reset(&mut self) -> fmi2Status {
        // SAFETY: live component.
        let s = unsafe { self.fmu.reset(self.c) };
        if s == fmi2OK {
            self.time = 0.0;
        }
        s
    }
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    pub fn do_step(&mut self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live component.
        let s = unsafe { self.fmu.do_step(self.c, t, h, fmi2True) };
        if ok_or_warning(s) {
            self.time = t + h;
        }
        s
    }
    /// One step of [`Instance::h`] from [`Instance::time`].
    pub fn step(&mut self) -> fmi2Status {
        self.do_step(self.time, self.h)
    }
    /// `fmi2SetDebugLogging(on, categories)`.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> fmi2Status {
        let owned: Vec<CString> = categories.iter().map(|c| cstr(c)).collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `len` valid strings.
        unsafe {
            self.fmu
                .set_debug_logging(self.c, fmi2Boolean::from(on), ptrs.len(), ptrs.as_ptr())
        }
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::from_bits(0x7ff8_dead_beef_0000); vrs.len()];
        // SAFETY: arrays of `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .get_real(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }
    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN + 7; vrs.len()];
        // SAFETY: arrays of `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .get_integer(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }
    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: arrays of `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .get_boolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        (s, out)
    }
    /// `fmi2GetString` (copied out at once: the pointers are only valid until the next call).
    pub fn get_string(&mut self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![std::ptr::null(); vrs.len()];
        // SAFETY: arrays of `vrs.len()` elements.
        let s = unsafe {
            self.fmu
                .get_string(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        let strings = out
            .iter()
            .map(|p| {
                (!p.is_null()).then(|| {
                    // SAFETY: non-NULL pointers the FMU returned, valid until our next call.
                    unsafe { CStr::from_ptr(*p) }.to_string_lossy().into_owned()
                })
            })
            .collect();
        (s, strings)
    }
    /// `fmi2SetReal`.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe {
            self.fmu
                .set_real(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    /// `fmi2SetInteger`.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe {
            self.fmu
                .set_integer(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    /// `fmi2SetBoolean`.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[fmi2Boolean]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe {
            self.fmu
                .set_boolean(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    /// `fmi2SetString`.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> fmi2Status {
        assert_eq!(vrs.len(), values.len());
        let owned: Vec<CString> = values.iter().map(|v| cstr(v)).collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: arrays of `vrs.len()` elements; the strings live across the call.
        unsafe {
            self.fmu
                .set_string(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr())
        }
    }

    /// `fmi2GetFMUstate` into `state` (allocates if `*state` is NULL, reuses otherwise).
    pub fn get_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `state` is a valid slot.
        unsafe { self.fmu.get_fmu_state(self.c, state) }
    }
    /// `fmi2SetFMUstate`.
    ///
    /// # Safety
    /// `state` is NULL or an FMU state made by this FMU's library and not freed.
    pub unsafe fn set_state(&mut self, state: fmi2FMUstate) -> fmi2Status {
        // SAFETY: forwarded contract.
        unsafe { self.fmu.set_fmu_state(self.c, state) }
    }
    /// `fmi2FreeFMUstate` (sets the slot to NULL).
    pub fn free_state(&mut self, state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `state` is a valid slot.
        unsafe { self.fmu.free_fmu_state(self.c, state) }
    }
    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    ///
    /// # Safety
    /// As for [`Instance::set_state`].
    pub unsafe fn serialize(&mut self, state: fmi2FMUstate) -> (fmi2Status, Vec<u8>) {
        let mut size = usize::MAX;
        // SAFETY: valid out pointer; `state` by the caller's contract.
        let s = unsafe { self.fmu.serialized_fmu_state_size(self.c, state, &mut size) };
        if s != fmi2OK {
            return (s, Vec::new());
        }
        assert!(size < 1 << 30, "implausible serialized size {size}");
        let mut buf = vec![0u8; size];
        // SAFETY: a buffer of `size` bytes.
        let s = unsafe {
            self.fmu
                .serialize_fmu_state(self.c, state, buf.as_mut_ptr() as *mut fmi2Byte, size)
        };
        (s, buf)
    }
    /// `fmi2DeSerializeFMUstate` into `state`.
    pub fn deserialize(&mut self, bytes: &[u8], state: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: `bytes.len()` readable bytes; `state` a valid slot.
        unsafe {
            self.fmu.deserialize_fmu_state(
                self.c,
                bytes.as_ptr() as *const fmi2Byte,
                bytes.len(),
                state,
            )
        }
    }
    /// `fmi2GetRealStatus`.
    pub fn get_real_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, f64) {
        let mut v = f64::NAN;
        // SAFETY: valid out pointer.
        let s = unsafe { self.fmu.get_real_status(self.c, kind, &mut v) };
        (s, v)
    }
    /// `fmi2GetBooleanStatus`.
    pub fn get_boolean_status(&mut self, kind: fmi2StatusKind) -> (fmi2Status, fmi2Boolean) {
        let mut v = -7;
        // SAFETY: valid out pointer.
        let s = unsafe { self.fmu.get_boolean_status(self.c, kind, &mut v) };
        (s, v)
    }

    /// Value references of this FMU's variables with `causality` and `ty`.
    pub fn vrs(&self, causality: Causality, ty: BaseType) -> Vec<u32> {
        self.fmu.md.vrs(causality, ty)
    }
    /// The value reference of the variable `name` (panics if there is none).
    pub fn vr(&self, name: &str) -> u32 {
        match self.fmu.md.by_name(name) {
            Some(v) => v.value_reference,
            None => panic!("{:?} has no variable `{name}`", self.fmu.kind),
        }
    }

    /// Panic with the instance's log unless `s` is one of `allowed`.
    pub fn expect(&self, what: &str, s: fmi2Status, allowed: &[fmi2Status]) {
        if !allowed.contains(&s) {
            panic!(
                "{:?}/{}: {what} returned {}, expected one of {:?}; log:\n{:#?}",
                self.fmu.kind,
                self.name,
                status_name(s),
                allowed.iter().map(|a| status_name(*a)).collect::<Vec<_>>(),
                self.records()
            );
        }
    }
    /// [`Instance::expect`] with `fmi2OK` or `fmi2Warning`.
    pub fn expect_ok(&self, what: &str, s: fmi2Status) {
        self.expect(what, s, &[fmi2OK, fmi2Warning]);
    }

    /// Drive a *fresh* instance into `phase`, checking every call on the way.
    pub fn drive(&mut self, phase: Phase) {
        if phase == Phase::Fresh {
            return;
        }
        let s = self.setup(0.0, None);
        self.expect_ok("fmi2SetupExperiment", s);
        if phase == Phase::Instantiated {
            return;
        }
        let s = self.enter();
        self.expect_ok("fmi2EnterInitializationMode", s);
        if phase == Phase::InitializationMode {
            return;
        }
        let s = self.exit();
        self.expect_ok("fmi2ExitInitializationMode", s);
        let s = self.step();
        self.expect_ok("fmi2DoStep", s);
        match phase {
            Phase::Terminated => {
                let s = self.terminate();
                self.expect_ok("fmi2Terminate", s);
            }
            Phase::Error => {
                let t = self.time + 10.0 * self.h;
                let s = self.do_step(t, self.h);
                self.expect("fmi2DoStep at a wrong communication point", s, &[fmi2Error]);
            }
            _ => {}
        }
    }

    /// Instantiate and drive into `phase`.
    pub fn in_phase(kind: Kind, name: &str, phase: Phase) -> Instance {
        let mut i = Instance::new(kind, name);
        i.drive(phase);
        i
    }

    /// Check the instance is usable: from a fresh (or just reset) instance, run setup, init and
    /// `steps` steps, each OK or Warning, with every Real output finite afterwards.
    pub fn assert_usable(&mut self, steps: usize) {
        self.drive(Phase::InitializationMode);
        let s = self.exit();
        self.expect_ok("fmi2ExitInitializationMode (usable?)", s);
        for _ in 0..steps {
            let s = self.step();
            self.expect_ok("fmi2DoStep (usable?)", s);
        }
        let outs = self.vrs(Causality::Output, crate::md::BaseType::Real);
        let (s, v) = self.get_real(&outs);
        self.expect_ok("fmi2GetReal(outputs)", s);
        for (vr, x) in outs.iter().zip(&v) {
            assert!(
                x.is_finite(),
                "{:?}: output vr {vr} = {x} after a usable run",
                self.fmu.kind
            );
        }
    }

    /// Check every record of this instance is well formed: the environment and instance name
    /// it was created with, format exactly `"%s"`, a category from `<LogCategories>`, a valid
    /// status, and an instance-name pointer that is the FMU's own copy.
    pub fn assert_log_well_formed(&self, our_name_ptr: Option<usize>) {
        for r in self.records() {
            crate::check_record(&r, self.log.env() as usize, &self.name, &self.fmu.md);
            if let Some(p) = our_name_ptr {
                assert_ne!(
                    r.instance_ptr, p,
                    "the FMU logs with the master's name pointer: {r:?}"
                );
            }
        }
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        self.free_now();
    }
}
