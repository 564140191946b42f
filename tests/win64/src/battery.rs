//! The battery: a representative part of the raw C-API tests (`tests/c_api.rs`,
//! `tests/fmu_state.rs`), written so that one source runs natively and, cross-compiled, under
//! Wine, with an output file that does not name the platform.
//!
//! - [`bad_inputs`], per FMU: the version functions; a wrong GUID gives NULL and an error
//!   message naming the GUID; a step in the wrong state (`Instantiated`), a `get` of an
//!   unknown value reference, `h = 0` and `h < 0` each give `fmi2Error` with a message,
//!   the error state refuses a correct step, `fmi2Reset` recovers;
//! - [`coupled`]: trajectory → plant → estimator (`ekf`) through the C API, 1000 steps of
//!   1 ms, every Real, Integer and Boolean output of the three recorded after each step; the
//!   three FMU states taken (`fmi2GetFMUstate`) and serialized before step 501, then restored
//!   with `fmi2SetFMUstate` and, separately, from the serialized bytes
//!   (`fmi2DeSerializeFMUstate`), each time replaying steps 501..1000 bit for bit; given the
//!   states another run serialized (the other platform's binaries), they are deserialized and
//!   replayed too; terminate and free.

use std::fmt::Write as _;

use anyhow::{Result, bail, ensure};
use fmi2_api::*;

use crate::fmu::{Fmu, LogRecord, callbacks, forget, records};

/// The communication step.
pub const H: f64 = 1e-3;
/// Communication steps of the coupled run.
pub const STEPS: usize = 1000;
/// The step before which the FMU states are saved.
pub const SAVE_AT: usize = 500;

/// The checks' outcomes and the output file's lines.
#[derive(Debug, Default)]
pub struct Report {
    /// The output file's lines (platform-independent).
    pub lines: Vec<String>,
    /// The failed checks, with what was seen.
    pub failures: Vec<String>,
    /// The serialized FMU states of the coupled run (model identifier, bytes).
    pub states: Vec<(String, Vec<u8>)>,
}

impl Report {
    fn check(&mut self, what: &str, ok: bool, seen: impl FnOnce() -> String) {
        self.lines.push(format!(
            "check {what}: {}",
            if ok { "ok" } else { "FAILED" }
        ));
        if !ok {
            self.failures.push(format!("{what}: {}", seen()));
        }
    }

    fn log_lines(&mut self, records: &[LogRecord]) {
        for r in records {
            self.lines.push(format!(
                "log {} {} [{}] {}",
                r.instance,
                status(r.status),
                r.category,
                r.text.replace('\n', "\\n")
            ));
        }
    }
}

/// The C name of a status.
pub fn status(s: fmi2Status) -> &'static str {
    fmi2_api::status_name(s).unwrap_or("<not an fmi2Status>")
}

/// One instance, freed on drop.
#[derive(Debug)]
pub struct Instance<'f> {
    /// Its FMU.
    pub fmu: &'f Fmu,
    /// The component (never NULL).
    pub c: fmi2Component,
    /// The instance name.
    pub name: String,
    env: Box<u64>,
}

fn c_string(s: &str) -> std::ffi::CString {
    std::ffi::CString::new(s).unwrap_or_default()
}

impl<'f> Instance<'f> {
    /// `fmi2Instantiate(name, fmi2CoSimulation, guid, resources, callbacks, visible = false,
    /// loggingOn = false)`; the FMU's log records when it returns NULL.
    pub fn instantiate(fmu: &'f Fmu, name: &str, guid: &str) -> Result<Self, Vec<LogRecord>> {
        let env = Box::new(0x5141_4444_4f54_u64);
        let env_ptr = &*env as *const u64 as *mut std::ffi::c_void;
        let cb = callbacks(env_ptr);
        let (n, g, r) = (c_string(name), c_string(guid), c_string(&fmu.resources_uri));
        // SAFETY: valid NUL-terminated strings and callbacks, alive during the call (the FMU
        // copies what it keeps).
        let c = unsafe {
            (fmu.api.fmi2Instantiate)(
                n.as_ptr(),
                fmi2CoSimulation,
                g.as_ptr(),
                r.as_ptr(),
                &cb,
                fmi2False,
                fmi2False,
            )
        };
        if c.is_null() {
            let log = records(env_ptr as usize);
            forget(env_ptr as usize);
            return Err(log);
        }
        Ok(Instance {
            fmu,
            c,
            name: name.to_owned(),
            env,
        })
    }

    /// The instance with the modelDescription's GUID; an error when it returns NULL.
    pub fn new(fmu: &'f Fmu, name: &str) -> Result<Self> {
        Self::instantiate(fmu, name, &fmu.guid).map_err(|log| {
            anyhow::anyhow!(
                "{}: fmi2Instantiate({name}) returned NULL; log: {log:?}",
                fmu.id
            )
        })
    }

    fn env(&self) -> usize {
        &*self.env as *const u64 as usize
    }

    /// Everything the FMU logged for this instance so far.
    pub fn log(&self) -> Vec<LogRecord> {
        records(self.env())
    }

    /// `fmi2SetupExperiment(no tolerance, start 0, no stop time)`.
    pub fn setup(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2SetupExperiment)(self.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) }
    }
    /// `fmi2EnterInitializationMode`.
    pub fn enter(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2EnterInitializationMode)(self.c) }
    }
    /// `fmi2ExitInitializationMode`.
    pub fn exit(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2ExitInitializationMode)(self.c) }
    }
    /// `fmi2Reset`.
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2Reset)(self.c) }
    }
    /// `fmi2Terminate`.
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2Terminate)(self.c) }
    }
    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = false)`.
    pub fn do_step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: a live instance.
        unsafe { (self.fmu.api.fmi2DoStep)(self.c, t, h, fmi2False) }
    }
    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s =
            unsafe { (self.fmu.api.fmi2GetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        (s, v)
    }
    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], v: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), v.len());
        // SAFETY: both arrays have vrs.len() elements.
        unsafe { (self.fmu.api.fmi2SetReal)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut v = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.fmi2GetInteger)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[u32], v: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), v.len());
        // SAFETY: both arrays have vrs.len() elements.
        unsafe { (self.fmu.api.fmi2SetInteger)(self.c, vrs.as_ptr(), vrs.len(), v.as_ptr()) }
    }
    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[u32]) -> (fmi2Status, Vec<fmi2Boolean>) {
        let mut v = vec![0; vrs.len()];
        // SAFETY: both arrays have vrs.len() elements.
        let s = unsafe {
            (self.fmu.api.fmi2GetBoolean)(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    /// `fmi2GetFMUstate` into a fresh state.
    pub fn get_state(&self) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: a live instance; `s` is NULL, so the FMU allocates a new state.
        let st = unsafe { (self.fmu.api.fmi2GetFMUstate)(self.c, &mut s) };
        (st, s)
    }
    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: fmi2FMUstate) -> fmi2Status {
        // SAFETY: a state this instance returned and has not freed.
        unsafe { (self.fmu.api.fmi2SetFMUstate)(self.c, s) }
    }
    /// `fmi2FreeFMUstate` (sets `s` to NULL).
    pub fn free_state(&self, s: &mut fmi2FMUstate) -> fmi2Status {
        // SAFETY: a state this instance returned and has not freed.
        unsafe { (self.fmu.api.fmi2FreeFMUstate)(self.c, s) }
    }
    /// `fmi2SerializedFMUstateSize` then `fmi2SerializeFMUstate`.
    pub fn serialize(&self, s: fmi2FMUstate) -> Result<Vec<u8>> {
        let mut size = 0usize;
        // SAFETY: a live state of this instance.
        let st = unsafe { (self.fmu.api.fmi2SerializedFMUstateSize)(self.c, s, &mut size) };
        ensure!(
            st == fmi2OK,
            "{}: fmi2SerializedFMUstateSize: {}",
            self.name,
            status(st)
        );
        let mut bytes = vec![0u8; size];
        // SAFETY: the buffer has the size the FMU asked for.
        let st = unsafe {
            (self.fmu.api.fmi2SerializeFMUstate)(self.c, s, bytes.as_mut_ptr().cast(), size)
        };
        ensure!(
            st == fmi2OK,
            "{}: fmi2SerializeFMUstate: {}",
            self.name,
            status(st)
        );
        Ok(bytes)
    }
    /// `fmi2DeSerializeFMUstate` into a fresh state.
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = std::ptr::null_mut();
        // SAFETY: `bytes` is readable for its length; `s` is NULL, so the FMU allocates.
        let st = unsafe {
            (self.fmu.api.fmi2DeSerializeFMUstate)(
                self.c,
                bytes.as_ptr().cast(),
                bytes.len(),
                &mut s,
            )
        };
        (st, s)
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        // SAFETY: a live instance, freed once.
        unsafe { (self.fmu.api.fmi2FreeInstance)(self.c) }
        forget(self.env());
    }
}

fn static_str(p: fmi2String) -> Option<String> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the version functions return static NUL-terminated strings.
        Some(
            unsafe { std::ffi::CStr::from_ptr(p) }
                .to_string_lossy()
                .into_owned(),
        )
    }
}

/// `s` and an error message logged after record `mark` whose text contains every needle.
fn error_logged(i: &Instance<'_>, mark: usize, s: fmi2Status, needles: &[&str]) -> (bool, String) {
    let new: Vec<LogRecord> = i.log().into_iter().skip(mark).collect();
    let logged = new.iter().any(|r| {
        r.status == fmi2Error && r.instance == i.name && needles.iter().all(|n| r.text.contains(n))
    });
    (
        s == fmi2Error && logged,
        format!("returned {}, logged {new:?}", status(s)),
    )
}

/// Reset and initialise again (`fmi2Reset`, setup, enter, exit), every status fmi2OK.
fn reinitialise(i: &Instance<'_>) -> bool {
    i.reset() == fmi2OK && i.setup() == fmi2OK && i.enter() == fmi2OK && i.exit() == fmi2OK
}

/// The bad-input part of the battery for one FMU.
pub fn bad_inputs(fmu: &Fmu, report: &mut Report) -> Result<()> {
    let id = fmu.id.as_str();
    // SAFETY: no arguments; static strings.
    let (platform, version) = unsafe {
        (
            static_str((fmu.api.fmi2GetTypesPlatform)()),
            static_str((fmu.api.fmi2GetVersion)()),
        )
    };
    report.check(
        &format!("{id} fmi2GetTypesPlatform is \"default\", fmi2GetVersion \"2.0\""),
        platform.as_deref() == Some("default") && version.as_deref() == Some("2.0"),
        || format!("{platform:?}, {version:?}"),
    );

    // A wrong GUID: the last hex digit changed.
    let mut wrong = fmu.guid.clone();
    let pos = wrong
        .rfind(|c: char| c.is_ascii_hexdigit())
        .unwrap_or_default();
    let digit = if &wrong[pos..=pos] == "0" { "1" } else { "0" };
    wrong.replace_range(pos..=pos, digit);
    match Instance::instantiate(fmu, "wrong-guid", &wrong) {
        Ok(_) => report.check(&format!("{id} wrong GUID gives NULL"), false, || {
            format!("fmi2Instantiate accepted {wrong}")
        }),
        Err(log) => {
            let named = log.iter().any(|r| {
                r.status == fmi2Error && r.text.contains("GUID") && r.text.contains(&wrong)
            });
            report.check(
                &format!("{id} wrong GUID gives NULL and an error naming it"),
                named,
                || format!("log: {log:?}"),
            );
            report.log_lines(&log);
        }
    }

    let i = Instance::new(fmu, "bad-inputs")?;
    ensure!(i.setup() == fmi2OK, "{id}: fmi2SetupExperiment");

    // The wrong state: a step before initialization.
    let mark = i.log().len();
    let s = i.do_step(0.0, H);
    let (ok, seen) = error_logged(&i, mark, s, &["fmi2DoStep"]);
    report.check(
        &format!("{id} fmi2DoStep in Instantiated gives fmi2Error with a message"),
        ok,
        || seen,
    );
    report.check(
        &format!("{id} fmi2Reset after the error, then initialisation, all fmi2OK"),
        reinitialise(&i),
        || format!("log: {:?}", i.log()),
    );

    // An unknown value reference.
    let unknown = fmu.unknown_vr();
    let mark = i.log().len();
    let (s, _) = i.get_real(&[unknown]);
    let (ok, seen) = error_logged(&i, mark, s, &[&unknown.to_string()]);
    report.check(
        &format!("{id} fmi2GetReal of an unknown value reference gives fmi2Error naming it"),
        ok,
        || seen,
    );
    report.check(
        &format!("{id} fmi2Reset after the unknown value reference"),
        reinitialise(&i),
        || format!("log: {:?}", i.log()),
    );

    // Steps of h = 0 and h < 0; the error state then refuses a correct step.
    for h in [0.0, -H] {
        let mark = i.log().len();
        let s = i.do_step(0.0, h);
        let (ok, seen) = error_logged(&i, mark, s, &["communicationStepSize"]);
        report.check(
            &format!("{id} fmi2DoStep(h = {h:e}) gives fmi2Error naming communicationStepSize"),
            ok,
            || seen,
        );
        let s = i.do_step(0.0, H);
        report.check(
            &format!("{id} fmi2DoStep(h = {H:e}) in the error state gives fmi2Error"),
            s == fmi2Error,
            || status(s).to_owned(),
        );
        report.check(
            &format!("{id} fmi2Reset after h = {h:e}"),
            reinitialise(&i),
            || format!("log: {:?}", i.log()),
        );
    }
    let s = i.do_step(0.0, H);
    report.check(
        &format!("{id} after fmi2Reset a correct step is fmi2OK"),
        s == fmi2OK,
        || status(s).to_owned(),
    );
    let s = i.terminate();
    report.check(&format!("{id} fmi2Terminate"), s == fmi2OK, || {
        status(s).to_owned()
    });
    report.log_lines(&i.log());
    Ok(())
}

/// The Real, Integer and Boolean outputs of one FMU.
#[derive(Debug)]
struct Outputs {
    reals: Vec<u32>,
    integers: Vec<u32>,
    booleans: Vec<u32>,
}

impl Outputs {
    fn of(fmu: &Fmu) -> (Outputs, Vec<String>) {
        let pick = |t| fmu.select(Causality::Output, t);
        let (r, n, b) = (
            pick(BaseType::Real),
            pick(BaseType::Integer),
            pick(BaseType::Boolean),
        );
        let typed = |v: &[&crate::fmu::Variable], t: &str| -> Vec<String> {
            v.iter().map(|v| format!("{}:{t}", v.name)).collect()
        };
        let mut names = typed(&r, "Real");
        names.extend(typed(&n, "Integer"));
        names.extend(typed(&b, "Boolean"));
        let vrs = |v: Vec<&crate::fmu::Variable>| v.iter().map(|v| v.vr).collect();
        (
            Outputs {
                reals: vrs(r),
                integers: vrs(n),
                booleans: vrs(b),
            },
            names,
        )
    }

    /// The bits of every output, appended to `out`.
    fn read(&self, i: &Instance<'_>, out: &mut Vec<u64>) -> Result<()> {
        let (s1, r) = i.get_real(&self.reals);
        let (s2, n) = i.get_integer(&self.integers);
        let (s3, b) = i.get_boolean(&self.booleans);
        ensure!(
            [s1, s2, s3] == [fmi2OK; 3],
            "{}: reading the outputs: {}, {}, {}",
            i.name,
            status(s1),
            status(s2),
            status(s3)
        );
        out.extend(r.iter().map(|x| x.to_bits()));
        out.extend(n.iter().map(|x| u64::from(*x as u32)));
        out.extend(b.iter().map(|x| u64::from(*x as u32)));
        Ok(())
    }
}

/// Producer outputs → consumer inputs with the same name (Real).
fn connections(from: &Fmu, to: &Fmu) -> (Vec<u32>, Vec<u32>) {
    from.select(Causality::Output, BaseType::Real)
        .into_iter()
        .filter_map(|o| {
            to.variables
                .iter()
                .find(|i| {
                    i.name == o.name
                        && i.causality == Causality::Input
                        && i.base_type == BaseType::Real
                })
                .map(|i| (o.vr, i.vr))
        })
        .unzip()
}

fn transfer(
    from: &Instance<'_>,
    to: &Instance<'_>,
    (src, dst): &(Vec<u32>, Vec<u32>),
) -> Result<()> {
    let (s, v) = from.get_real(src);
    ensure!(s == fmi2OK, "{}: fmi2GetReal: {}", from.name, status(s));
    let s = to.set_real(dst, &v);
    ensure!(s == fmi2OK, "{}: fmi2SetReal: {}", to.name, status(s));
    Ok(())
}

fn expect_ok(i: &Instance<'_>, what: &str, s: fmi2Status) -> Result<()> {
    if s != fmi2OK {
        bail!(
            "{}: {what} returned {}; log: {:?}",
            i.name,
            status(s),
            i.log()
        );
    }
    Ok(())
}

struct Coupled<'f> {
    inst: [Instance<'f>; 3],
    traj_to_plant: (Vec<u32>, Vec<u32>),
    plant_to_est: (Vec<u32>, Vec<u32>),
    outputs: [Outputs; 3],
}

impl Coupled<'_> {
    /// Step `k` (from t = k·h), as a Gauss–Seidel master: the trajectory's reference into the
    /// plant, the plant steps, its measurements into the estimator, the estimator steps, the
    /// trajectory steps; the bits of every output after the step.
    fn step(&self, k: usize) -> Result<Vec<u64>> {
        let [traj, plant, est] = &self.inst;
        let t = k as f64 * H;
        transfer(traj, plant, &self.traj_to_plant)?;
        expect_ok(plant, "fmi2DoStep", plant.do_step(t, H))?;
        transfer(plant, est, &self.plant_to_est)?;
        expect_ok(est, "fmi2DoStep", est.do_step(t, H))?;
        expect_ok(traj, "fmi2DoStep", traj.do_step(t, H))?;
        self.read()
    }

    fn read(&self) -> Result<Vec<u64>> {
        let mut bits = Vec::new();
        for (i, o) in self.inst.iter().zip(&self.outputs) {
            o.read(i, &mut bits)?;
        }
        Ok(bits)
    }
}

/// The coupled run with its state checks; `fmus` = [trajectory, plant, estimator].
/// `imported`: the three states at step 500 as serialized by another run (another platform's
/// binaries), deserialized and replayed too (`imported-step` lines).
pub fn coupled(fmus: [&Fmu; 3], imported: Option<&[Vec<u8>]>, report: &mut Report) -> Result<()> {
    let [tf, pf, ef] = fmus;
    let traj = Instance::new(tf, "trajectory")?;
    let plant = Instance::new(pf, "plant")?;
    let est = Instance::new(ef, "estimator")?;
    for i in [&traj, &plant] {
        let vr = i.fmu.variable("seed")?.vr;
        expect_ok(i, "fmi2SetInteger(seed = 3)", i.set_integer(&[vr], &[3]))?;
    }
    let vr = ef.variable("estimator")?.vr;
    // An Enumeration: item 1 is ekf.
    expect_ok(
        &est,
        "fmi2SetInteger(estimator = 1, ekf)",
        est.set_integer(&[vr], &[1]),
    )?;
    for i in [&traj, &plant, &est] {
        expect_ok(i, "fmi2SetupExperiment", i.setup())?;
        expect_ok(i, "fmi2EnterInitializationMode", i.enter())?;
    }
    let traj_to_plant = connections(tf, pf);
    let plant_to_est = connections(pf, ef);
    ensure!(
        traj_to_plant.0.len() == 21 && plant_to_est.0.len() == 49,
        "connections: {} trajectory → plant (q_d, qd_d, qdd_d of 7 joints), {} plant → estimator (q_meas, acc[i].x|y|z, gyro[i].x|y|z of 7 links)",
        traj_to_plant.0.len(),
        plant_to_est.0.len()
    );
    expect_ok(&traj, "fmi2ExitInitializationMode", traj.exit())?;
    transfer(&traj, &plant, &traj_to_plant)?;
    expect_ok(&plant, "fmi2ExitInitializationMode", plant.exit())?;
    transfer(&plant, &est, &plant_to_est)?;
    expect_ok(&est, "fmi2ExitInitializationMode", est.exit())?;

    let mut outputs = Vec::new();
    for f in fmus {
        let (o, names) = Outputs::of(f);
        report
            .lines
            .push(format!("outputs {} {}", f.id, names.join(" ")));
        outputs.push(o);
    }
    let outputs: [Outputs; 3] = outputs
        .try_into()
        .map_err(|_| anyhow::anyhow!("three FMUs"))?;
    let c = Coupled {
        inst: [traj, plant, est],
        traj_to_plant,
        plant_to_est,
        outputs,
    };

    // trace[k] = the outputs at t = k·h.
    let mut trace = vec![c.read()?];
    let mut saved = Vec::new();
    for k in 0..STEPS {
        if k == SAVE_AT {
            for i in &c.inst {
                let (s, state) = i.get_state();
                expect_ok(i, "fmi2GetFMUstate", s)?;
                let bytes = i.serialize(state)?;
                saved.push((state, bytes));
            }
        }
        trace.push(c.step(k)?);
    }

    // Replays from step SAVE_AT: from the kept states, then from the serialized bytes.
    let replay = |states: &[fmi2FMUstate]| -> Result<Vec<Vec<u64>>> {
        for (i, s) in c.inst.iter().zip(states) {
            expect_ok(i, "fmi2SetFMUstate", i.set_state(*s))?;
        }
        let mut rows = vec![c.read()?];
        for k in SAVE_AT..STEPS {
            rows.push(c.step(k)?);
        }
        Ok(rows)
    };
    let first = first_difference(
        &trace[SAVE_AT..],
        &replay(&saved.iter().map(|s| s.0).collect::<Vec<_>>())?,
    );
    report.check(
        "replay of steps 501..1000 after fmi2SetFMUstate is bit for bit",
        first.is_none(),
        || format!("first difference at step {:?}", first.map(|k| k + SAVE_AT)),
    );
    let mut restored = Vec::new();
    for (i, (_, bytes)) in c.inst.iter().zip(&saved) {
        let (s, state) = i.deserialize(bytes);
        expect_ok(i, "fmi2DeSerializeFMUstate", s)?;
        restored.push(state);
    }
    let first = first_difference(&trace[SAVE_AT..], &replay(&restored)?);
    report.check(
        "replay of steps 501..1000 after fmi2DeSerializeFMUstate is bit for bit",
        first.is_none(),
        || format!("first difference at step {:?}", first.map(|k| k + SAVE_AT)),
    );
    // The other run's states: they must load; their replay is compared by the caller (the
    // other platform's arithmetic may differ in the last bits).
    let mut foreign_rows = Vec::new();
    if let Some(imported) = imported {
        let mut foreign = Vec::new();
        for (i, bytes) in c.inst.iter().zip(imported) {
            let (s, state) = i.deserialize(bytes);
            report.check(
                &format!(
                    "{} fmi2DeSerializeFMUstate of the other run's state",
                    i.fmu.id
                ),
                s == fmi2OK,
                || format!("{}; log: {:?}", status(s), i.log()),
            );
            expect_ok(i, "fmi2DeSerializeFMUstate(imported)", s)?;
            foreign.push(state);
        }
        foreign_rows = replay(&foreign)?;
        for (i, mut s) in c.inst.iter().zip(foreign) {
            expect_ok(i, "fmi2FreeFMUstate(imported)", i.free_state(&mut s))?;
        }
    }
    for ((i, (mut kept, bytes)), mut back) in c.inst.iter().zip(saved).zip(restored) {
        let (s1, s2) = (i.free_state(&mut kept), i.free_state(&mut back));
        report.check(
            &format!("{} fmi2FreeFMUstate of both states", i.fmu.id),
            s1 == fmi2OK && s2 == fmi2OK && kept.is_null() && back.is_null(),
            || format!("{}, {}, pointers {kept:?} {back:?}", status(s1), status(s2)),
        );
        // Not in the compared lines: the estimator's state holds the path of its unpacked
        // resources folder, different in every run.
        report.states.push((i.fmu.id.clone(), bytes));
    }
    for i in &c.inst {
        let s = i.terminate();
        report.check(&format!("{} fmi2Terminate", i.fmu.id), s == fmi2OK, || {
            status(s).to_owned()
        });
        let log = i.log();
        report.check(
            &format!("{} logged no error in the coupled run", i.fmu.id),
            log.iter().all(|r| r.status < fmi2Error),
            || format!("{log:?}"),
        );
        report.log_lines(&log);
    }
    let rows = trace.iter().enumerate().map(|(k, r)| ("step", k, r)).chain(
        foreign_rows
            .iter()
            .enumerate()
            .map(|(k, r)| ("imported-step", k + SAVE_AT, r)),
    );
    for (kind, k, row) in rows {
        let mut line = format!("{kind} {k}");
        for b in row {
            let _ = write!(line, " {b:016x}");
        }
        report.lines.push(line);
    }
    Ok(())
}

fn first_difference(a: &[Vec<u64>], b: &[Vec<u64>]) -> Option<usize> {
    if a.len() != b.len() {
        return Some(a.len().min(b.len()));
    }
    a.iter().zip(b).position(|(x, y)| x != y)
}
