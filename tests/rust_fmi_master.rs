//! rust-fmi (the `fmi` crate 0.8, an FMI importer written outside this project) as a second,
//! independent master of the three packed FMUs `target/fmu/<modelIdentifier>.fmu`.
//!
//! # What is compared with what
//! [`same_results_as_the_raw_c_api_master`] runs trajectory → plant → two estimators
//! (`estimator = "ekf"` and `estimator = "kf"`, every other parameter default) for 2 s at
//! h = 1 ms twice, in lockstep: once through rust-fmi, once through the tests' own raw C-API
//! master ([`qddot_tests::Instance`], the building block of `tests/support/coupled.rs`), and
//! compares every output of every instance (Real, Integer and Boolean; the estimators'
//! `q_hat[i]`, `qd_hat[i]`, `qdd_hat[i]`, `*_std[i]`, `bias_hat[i].*`, counters, `cal[i].*`) and
//! every `fmi2DoStep` status bit for bit, after the initialization and after every step. So
//! that equality is not vacuous it also checks that the arm moves, that ekf and kf differ, and
//! that both estimates follow the plant's true `qd[i]` (RMS error below half the RMS velocity).
//!
//! The reference is the tests' raw C-API loop, not the harness binary: the harness's master,
//! its modelDescription reader and its CSV writer are code under test, so agreeing with them
//! would not say which of two masters is right, whereas the support library shares no code with
//! the export layer or the harness (it loads `target/release/lib*_fmu.so` with libloading and
//! reads the committed `modelDescription/*.xml` with its own quick-xml reader).
//! rust-fmi brings everything else of its own: it unzips the `.fmu`, parses the packed
//! `modelDescription.xml` (fmi-schema), loads the packed (debug-stripped) binary from its
//! temporary directory, and passes its own callbacks (its C logger shim, `calloc`/`free`),
//! resource URI and calling sequence. So the comparison also covers "the packed FMU behaves
//! like the built library with the committed modelDescription".
//!
//! Both masters build their connections by variable NAME from their own parse of the
//! modelDescription, with coupled.rs's rule (every Real output of the producer whose name is a
//! Real input of the consumer: `q_d[i]`, `qd_d[i]`, `qdd_d[i]` into the plant; `q_meas[i]`,
//! `acc[i].x|y|z` into each estimator), and set coupled.rs's parameters (`seed` of the
//! trajectory and of the plant) plus `estimator`. The reference sets them right after
//! `fmi2Instantiate` as coupled.rs does, rust-fmi after `fmi2SetupExperiment` (as the harness
//! does) and with a stop time (the reference has none): the FMUs must not care.
//!
//! Initialization is coupled.rs's: enter all; exit the trajectory, its outputs to the plant;
//! exit the plant, its outputs to the estimators; exit the estimators. The step order is
//! Gauss–Seidel as the harness's master runs it (harness/src/master.rs): at `t_k = k·h` the
//! trajectory steps, its new outputs go to the plant, the plant steps, its new outputs go to
//! each estimator, each estimator steps. That is NOT `coupled::Coupled::step`'s order (there the
//! plant is fed the trajectory's outputs at `t_k` and the trajectory steps last), which is why
//! this file drives `Instance`s itself instead of calling `Coupled::step`.
//!
//! [`fmu_state_through_rust_fmi`] gets and serializes both estimators' FMU states mid-run,
//! continues, then restores them three ways (set_fmu_state; deserialize + set; deserialize
//! into a fresh instance) and replays the recorded inputs: outputs equal bit for bit.
//!
//! [`bad_calls_are_refused_through_rust_fmi`]: `fmi2DoStep` with h = 0 and h < 0, and a
//! Real access to an Integer variable, each returns fmi2Error through rust-fmi with an Error
//! message through rust-fmi's logger; the instance can be reset and used again, or freed.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::fmi2::schema::{Causality, Fmi2ModelDescription, ScalarVariableElement};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiStatus};
use qddot_tests::ffi::fmi2Status;
use qddot_tests::fmu::{library_path, target_dir};
use qddot_tests::md::Causality as Causes;
use qddot_tests::{BaseType, Instance, Kind, Lookup};

/// The value of the estimator `name` (an item of the Enumeration `estimator`).
fn estimator_item(name: &str) -> i32 {
    qddot_tests::fmu(Kind::Estimator)
        .md
        .by_name("estimator")
        .and_then(|v| v.item_value(name))
        .unwrap_or_else(|| panic!("{name:?} is not an item of `estimator`"))
}
use std::path::PathBuf;
use std::sync::{Mutex, Once};
use std::time::Instant;

/// The command that writes `target/fmu/*.fmu`.
const PACK_COMMAND: &str = "cargo run --release -p harness -- pack";
/// Communication step.
const H: f64 = 1e-3;
/// Simulated time of the lockstep comparison.
const DURATION: f64 = 2.0;
/// `seed` of the trajectory and of the plant (the plant's sensor noise).
const SEED: i32 = 17;
/// The two estimators run side by side.
const ESTIMATORS: [&str; 2] = ["ekf", "kf"];

// ---------------------------------------------------------------------------------------------
// The FMU messages rust-fmi hands to the `log` crate (target = instance name).

/// One message an FMU sent through rust-fmi's logger callback.
#[derive(Clone, Debug)]
struct Message {
    instance: String,
    level: log::Level,
    text: String,
}

static MESSAGES: Mutex<Vec<Message>> = Mutex::new(Vec::new());

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, metadata: &log::Metadata<'_>) -> bool {
        metadata.level() <= log::Level::Info
    }
    fn log(&self, record: &log::Record<'_>) {
        // rust-fmi's callback: module path "logger", target the instance name.
        if record.module_path() == Some("logger") {
            let m = Message {
                instance: record.target().to_owned(),
                level: record.level(),
                text: record.args().to_string(),
            };
            MESSAGES.lock().unwrap_or_else(|e| e.into_inner()).push(m);
        }
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;

fn capture_fmu_messages() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        log::set_logger(&CAPTURE).expect("no other logger in this test binary");
        log::set_max_level(log::LevelFilter::Info);
    });
}

/// The messages of `instance` so far.
fn messages(instance: &str) -> Vec<Message> {
    MESSAGES
        .lock()
        .unwrap_or_else(|e| e.into_inner())
        .iter()
        .filter(|m| m.instance == instance)
        .cloned()
        .collect()
}

// ---------------------------------------------------------------------------------------------
// Importing with rust-fmi.

fn packed_fmu(kind: Kind) -> PathBuf {
    let p = target_dir()
        .join("fmu")
        .join(format!("{}.fmu", kind.model_identifier()));
    if !p.is_file() {
        panic!(
            "{} is missing: this test runs the packed FMUs through rust-fmi. Pack them with\n    {PACK_COMMAND}",
            p.display()
        );
    }
    p
}

fn import(kind: Kind) -> Fmi2Import {
    let p = packed_fmu(kind);
    match fmi::import::from_path::<Fmi2Import>(&p) {
        Ok(i) => i,
        Err(e) => panic!("rust-fmi cannot import {}: {e:?}", p.display()),
    }
}

/// A note for a mismatch: the reference loads `target/release/lib*.so`, rust-fmi the packed
/// copy, so a library rebuilt after packing makes the two sides differ.
fn staleness_note() -> String {
    let mut notes = Vec::new();
    for kind in Kind::ALL {
        let lib = library_path(kind);
        let fmu = target_dir()
            .join("fmu")
            .join(format!("{}.fmu", kind.model_identifier()));
        let mtime = |p: &PathBuf| std::fs::metadata(p).and_then(|m| m.modified()).ok();
        if let (Some(l), Some(f)) = (mtime(&lib), mtime(&fmu))
            && l > f
        {
            notes.push(format!(
                "{} is newer than {}: re-run {PACK_COMMAND}",
                lib.display(),
                fmu.display()
            ));
        }
    }
    notes.join("\n")
}

/// The three imports. Declared before the instances made from them, so dropped after them.
struct Imports {
    traj: Fmi2Import,
    plant: Fmi2Import,
    est: Fmi2Import,
}

impl Imports {
    fn new() -> Imports {
        let imports = Imports {
            traj: import(Kind::Trajectory),
            plant: import(Kind::Plant),
            est: import(Kind::Estimator),
        };
        for (imp, kind) in [
            (&imports.traj, Kind::Trajectory),
            (&imports.plant, Kind::Plant),
            (&imports.est, Kind::Estimator),
        ] {
            let id = imp
                .model_description()
                .co_simulation
                .as_ref()
                .map(|cs| cs.model_identifier.as_str());
            assert_eq!(
                id,
                Some(kind.model_identifier()),
                "rust-fmi's parse of the packed modelDescription"
            );
        }
        imports
    }
}

fn is_type(v: &fmi::fmi2::schema::ScalarVariable, ty: BaseType) -> bool {
    matches!(
        (&v.elem, ty),
        (ScalarVariableElement::Real(_), BaseType::Real)
            | (ScalarVariableElement::Integer(_), BaseType::Integer)
            | (ScalarVariableElement::Boolean(_), BaseType::Boolean)
            | (ScalarVariableElement::String, BaseType::String)
    )
}

fn fmi_vr(md: &Fmi2ModelDescription, name: &str) -> u32 {
    match md.model_variable_by_name(name) {
        Ok(v) => v.value_reference,
        Err(e) => panic!("{}: {e:?}", md.model_name),
    }
}

/// coupled.rs's connection rule on rust-fmi's parse: every Real output of `from` whose name is
/// a Real input of `to`. Returns (output VRs of `from`, input VRs of `to`).
fn fmi_connections(from: &Fmi2ModelDescription, to: &Fmi2ModelDescription) -> Link {
    let mut link = Link::default();
    for o in from
        .get_model_variables()
        .filter(|v| v.causality == Causality::Output && is_type(v, BaseType::Real))
    {
        if let Ok(i) = to.model_variable_by_name(&o.name)
            && i.causality == Causality::Input
            && is_type(i, BaseType::Real)
        {
            link.src.push(o.value_reference);
            link.dst.push(i.value_reference);
        }
    }
    link
}

/// Output VRs by type, with the names in the order they are sampled (Real, Integer, Boolean,
/// each in document order).
#[derive(Debug, Default)]
struct Outputs {
    names: Vec<String>,
    real: Vec<u32>,
    integer: Vec<u32>,
    boolean: Vec<u32>,
}

fn fmi_outputs(md: &Fmi2ModelDescription, instance: &str) -> Outputs {
    let mut out = Outputs::default();
    for ty in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        for v in md
            .get_model_variables()
            .filter(|v| v.causality == Causality::Output && is_type(v, ty))
        {
            out.names.push(format!("{instance}.{}", v.name));
            match ty {
                BaseType::Real => out.real.push(v.value_reference),
                BaseType::Integer => out.integer.push(v.value_reference),
                _ => out.boolean.push(v.value_reference),
            }
        }
    }
    out
}

/// A connection: values of `src` (producer's VRs) go to `dst` (consumer's VRs).
#[derive(Debug, Default, Clone)]
struct Link {
    src: Vec<u32>,
    dst: Vec<u32>,
}

/// The status of a rust-fmi call as the C status code (so both masters' statuses compare).
fn code(r: &Result<Fmi2Res, Fmi2Error>) -> fmi2Status {
    match r {
        Ok(Fmi2Res::OK) => 0,
        Ok(Fmi2Res::Warning) => 1,
        Err(Fmi2Error::Discard) => 2,
        Err(Fmi2Error::Error) => 3,
        Err(Fmi2Error::Fatal) => 4,
        Ok(Fmi2Res::Pending) => 5,
        Err(Fmi2Error::TypesPlatformMismatch(_)) => -1,
    }
}

/// One rust-fmi instance with its output set.
struct FmiSlave {
    name: String,
    inst: InstanceCS,
    outputs: Outputs,
}

impl FmiSlave {
    fn new(imp: &Fmi2Import, name: &str) -> FmiSlave {
        let inst = match imp.instantiate_cs(name, false, false) {
            Ok(i) => i,
            Err(e) => panic!(
                "rust-fmi: instantiate_cs({name}): {e:?}; log {:#?}",
                messages(name)
            ),
        };
        FmiSlave {
            name: name.to_owned(),
            inst,
            outputs: fmi_outputs(imp.model_description(), name),
        }
    }

    /// Panic with the instance's messages unless `r` is Ok.
    fn check<T, E: std::fmt::Debug>(&self, what: &str, r: Result<T, E>) -> T {
        match r {
            Ok(v) => v,
            Err(e) => panic!(
                "rust-fmi: {}: {what} failed: {e:?}; FMU messages: {:#?}",
                self.name,
                messages(&self.name)
            ),
        }
    }

    /// Append the bits of every output (Real, Integer, Boolean) to `out`.
    fn sample(&mut self, out: &mut Vec<u64>) {
        let mut r = vec![f64::NAN; self.outputs.real.len()];
        let res = self.inst.get_real(&self.outputs.real, &mut r);
        self.check("get_real(outputs)", res);
        out.extend(r.iter().map(|x| x.to_bits()));
        // rust-fmi does not check these lengths: equal by construction.
        let mut n = vec![i32::MIN + 7; self.outputs.integer.len()];
        let res = self.inst.get_integer(&self.outputs.integer, &mut n);
        self.check("get_integer(outputs)", res);
        out.extend(n.iter().map(|x| u64::from(*x as u32)));
        let mut b = vec![-7; self.outputs.boolean.len()];
        let res = self.inst.get_boolean(&self.outputs.boolean, &mut b);
        self.check("get_boolean(outputs)", res);
        out.extend(b.iter().map(|x| u64::from(*x as u32)));
    }
}

fn fmi_get(from: &mut FmiSlave, vrs: &[u32]) -> Vec<f64> {
    let mut v = vec![f64::NAN; vrs.len()];
    let r = from.inst.get_real(vrs, &mut v);
    from.check("get_real(connected outputs)", r);
    v
}

fn fmi_set(to: &mut FmiSlave, vrs: &[u32], v: &[f64]) {
    let r = to.inst.set_real(vrs, v);
    to.check("set_real(connected inputs)", r);
}

/// trajectory → plant → estimators through rust-fmi.
struct FmiSystem {
    traj: FmiSlave,
    plant: FmiSlave,
    ests: Vec<FmiSlave>,
    traj_to_plant: Link,
    plant_to_est: Link,
    /// The estimators' inputs of the last step (what `plant_to_est` carried).
    last_est_inputs: Vec<f64>,
}

impl FmiSystem {
    fn new(imps: &Imports, prefix: &str, estimators: &[&str], stop: f64) -> FmiSystem {
        let mut traj = FmiSlave::new(&imps.traj, &format!("{prefix}-traj"));
        let mut plant = FmiSlave::new(&imps.plant, &format!("{prefix}-plant"));
        let mut ests: Vec<FmiSlave> = estimators
            .iter()
            .map(|e| FmiSlave::new(&imps.est, &format!("{prefix}-est-{e}")))
            .collect();
        for s in [&mut traj, &mut plant].into_iter().chain(ests.iter_mut()) {
            let r = Common::setup_experiment(&mut s.inst, None, 0.0, Some(stop));
            s.check("setup_experiment", r);
        }
        for (s, imp) in [(&mut traj, &imps.traj), (&mut plant, &imps.plant)] {
            let vr = fmi_vr(imp.model_description(), "seed");
            let r = s.inst.set_integer(&[vr], &[SEED]);
            s.check("set_integer(seed)", r);
        }
        let estimator_vr = fmi_vr(imps.est.model_description(), "estimator");
        for (s, e) in ests.iter_mut().zip(estimators) {
            let r = s.inst.set_integer(&[estimator_vr], &[estimator_item(e)]);
            s.check("set_integer(estimator)", r);
        }
        for s in [&mut traj, &mut plant].into_iter().chain(ests.iter_mut()) {
            let r = Common::enter_initialization_mode(&mut s.inst);
            s.check("enter_initialization_mode", r);
        }
        let traj_to_plant = fmi_connections(
            imps.traj.model_description(),
            imps.plant.model_description(),
        );
        let plant_to_est =
            fmi_connections(imps.plant.model_description(), imps.est.model_description());
        assert_eq!(traj_to_plant.src.len(), 21, "q_d, qd_d, qdd_d of 7 joints");
        assert_eq!(
            plant_to_est.src.len(),
            49,
            "q_meas, acc x/y/z, gyro x/y/z of 7 links"
        );

        let r = Common::exit_initialization_mode(&mut traj.inst);
        traj.check("exit_initialization_mode", r);
        let v = fmi_get(&mut traj, &traj_to_plant.src);
        fmi_set(&mut plant, &traj_to_plant.dst, &v);
        let r = Common::exit_initialization_mode(&mut plant.inst);
        plant.check("exit_initialization_mode", r);
        let v = fmi_get(&mut plant, &plant_to_est.src);
        for e in &mut ests {
            fmi_set(e, &plant_to_est.dst, &v);
            let r = Common::exit_initialization_mode(&mut e.inst);
            e.check("exit_initialization_mode", r);
        }
        FmiSystem {
            traj,
            plant,
            ests,
            traj_to_plant,
            plant_to_est,
            last_est_inputs: v,
        }
    }

    fn names(&self) -> Vec<String> {
        self.slaves()
            .flat_map(|s| s.outputs.names.iter().cloned())
            .collect()
    }

    fn slaves(&self) -> impl Iterator<Item = &FmiSlave> {
        [&self.traj, &self.plant].into_iter().chain(&self.ests)
    }

    fn sample(&mut self, out: &mut Vec<u64>) {
        self.traj.sample(out);
        self.plant.sample(out);
        for e in &mut self.ests {
            e.sample(out);
        }
    }

    /// Communication step k (Gauss–Seidel); `no_prior`: noSetFMUStatePriorToCurrentPoint.
    /// Returns the statuses (trajectory, plant, estimators).
    fn step(&mut self, k: usize, no_prior: bool) -> Vec<fmi2Status> {
        let t = k as f64 * H;
        let mut statuses = Vec::with_capacity(2 + self.ests.len());
        let r = self.traj.inst.do_step(t, H, no_prior);
        statuses.push(code(&r));
        self.traj.check(&format!("do_step({t})"), r);
        let v = fmi_get(&mut self.traj, &self.traj_to_plant.src);
        fmi_set(&mut self.plant, &self.traj_to_plant.dst, &v);
        let r = self.plant.inst.do_step(t, H, no_prior);
        statuses.push(code(&r));
        self.plant.check(&format!("do_step({t})"), r);
        let v = fmi_get(&mut self.plant, &self.plant_to_est.src);
        for e in &mut self.ests {
            fmi_set(e, &self.plant_to_est.dst, &v);
            let r = e.inst.do_step(t, H, no_prior);
            statuses.push(code(&r));
            e.check(&format!("do_step({t})"), r);
        }
        self.last_est_inputs = v;
        statuses
    }

    fn terminate(&mut self) {
        for s in [&mut self.traj, &mut self.plant]
            .into_iter()
            .chain(self.ests.iter_mut())
        {
            let r = Common::terminate(&mut s.inst);
            s.check("terminate", r);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The reference: the tests' raw C-API master (qddot_tests::Instance), same loop.

/// coupled.rs's connection rule on the support library's parse of the committed XML.
fn ref_connections(from: &Instance, to: &Instance) -> Link {
    let mut link = Link::default();
    for o in from
        .fmu
        .md
        .filter(|v| v.causality == Causes::Output && v.base_type == BaseType::Real)
    {
        if let Some(i) = to.fmu.md.by_name(&o.name)
            && i.causality == Causes::Input
            && i.base_type == BaseType::Real
        {
            link.src.push(o.value_reference);
            link.dst.push(i.value_reference);
        }
    }
    link
}

fn ref_outputs(i: &Instance) -> Outputs {
    let mut out = Outputs::default();
    for ty in [BaseType::Real, BaseType::Integer, BaseType::Boolean] {
        for v in i
            .fmu
            .md
            .filter(|v| v.causality == Causes::Output && v.base_type == ty)
        {
            out.names.push(format!("{}.{}", i.name, v.name));
            match ty {
                BaseType::Real => out.real.push(v.value_reference),
                BaseType::Integer => out.integer.push(v.value_reference),
                _ => out.boolean.push(v.value_reference),
            }
        }
    }
    out
}

fn ref_transfer(from: &mut Instance, to: &mut Instance, link: &Link) {
    let (s, v) = from.get_real(&link.src);
    from.expect_ok("fmi2GetReal(connected outputs)", s);
    let s = to.set_real(&link.dst, &v);
    to.expect_ok("fmi2SetReal(connected inputs)", s);
}

struct RefSystem {
    slaves: Vec<(Instance, Outputs)>,
    traj_to_plant: Link,
    plant_to_est: Link,
}

impl RefSystem {
    /// Slaves 0 = trajectory, 1 = plant, 2.. = estimators.
    fn new(prefix: &str, estimators: &[&str]) -> RefSystem {
        let mut traj = Instance::new(Kind::Trajectory, &format!("{prefix}-traj"));
        let mut plant = Instance::new(Kind::Plant, &format!("{prefix}-plant"));
        let mut ests: Vec<Instance> = estimators
            .iter()
            .map(|e| Instance::new(Kind::Estimator, &format!("{prefix}-est-{e}")))
            .collect();
        for i in [&mut traj, &mut plant] {
            let vr = i.vr("seed");
            let s = i.set_integer(&[vr], &[SEED]);
            i.expect_ok("fmi2SetInteger(seed)", s);
        }
        for (i, e) in ests.iter_mut().zip(estimators) {
            let vr = i.vr("estimator");
            let s = i.set_integer(&[vr], &[estimator_item(e)]);
            i.expect_ok("fmi2SetInteger(estimator)", s);
        }
        for i in [&mut traj, &mut plant].into_iter().chain(ests.iter_mut()) {
            let s = i.setup(0.0, None);
            i.expect_ok("fmi2SetupExperiment", s);
            let s = i.enter();
            i.expect_ok("fmi2EnterInitializationMode", s);
        }
        let traj_to_plant = ref_connections(&traj, &plant);
        let plant_to_est = ref_connections(&plant, &ests[0]);
        let s = traj.exit();
        traj.expect_ok("fmi2ExitInitializationMode", s);
        ref_transfer(&mut traj, &mut plant, &traj_to_plant);
        let s = plant.exit();
        plant.expect_ok("fmi2ExitInitializationMode", s);
        for e in &mut ests {
            ref_transfer(&mut plant, e, &plant_to_est);
            let s = e.exit();
            e.expect_ok("fmi2ExitInitializationMode", s);
        }
        let slaves = [traj, plant]
            .into_iter()
            .chain(ests)
            .map(|i| {
                let o = ref_outputs(&i);
                (i, o)
            })
            .collect();
        RefSystem {
            slaves,
            traj_to_plant,
            plant_to_est,
        }
    }

    fn names(&self) -> Vec<String> {
        self.slaves
            .iter()
            .flat_map(|(_, o)| o.names.iter().cloned())
            .collect()
    }

    fn sample(&mut self, out: &mut Vec<u64>) {
        for (i, o) in &mut self.slaves {
            let (s, r) = i.get_real(&o.real);
            i.expect_ok("fmi2GetReal(outputs)", s);
            out.extend(r.iter().map(|x| x.to_bits()));
            let (s, n) = i.get_integer(&o.integer);
            i.expect_ok("fmi2GetInteger(outputs)", s);
            out.extend(n.iter().map(|x| u64::from(*x as u32)));
            let (s, b) = i.get_boolean(&o.boolean);
            i.expect_ok("fmi2GetBoolean(outputs)", s);
            out.extend(b.iter().map(|x| u64::from(*x as u32)));
        }
    }

    fn step(&mut self, k: usize) -> Vec<fmi2Status> {
        let t = k as f64 * H;
        let mut statuses = Vec::with_capacity(self.slaves.len());
        let (head, ests) = self.slaves.split_at_mut(2);
        let [(traj, _), (plant, _)] = head else {
            unreachable!("two slaves before the estimators")
        };
        let s = traj.do_step(t, H);
        traj.expect_ok("fmi2DoStep", s);
        statuses.push(s);
        ref_transfer(traj, plant, &self.traj_to_plant);
        let s = plant.do_step(t, H);
        plant.expect_ok("fmi2DoStep", s);
        statuses.push(s);
        for (e, _) in ests {
            ref_transfer(plant, e, &self.plant_to_est);
            let s = e.do_step(t, H);
            e.expect_ok("fmi2DoStep", s);
            statuses.push(s);
        }
        statuses
    }

    fn terminate(&mut self) {
        for (i, _) in &mut self.slaves {
            let s = i.terminate();
            i.expect_ok("fmi2Terminate", s);
        }
    }
}

/// Panic at the first output whose bits differ.
fn assert_same_bits(names: &[String], fmi: &[u64], reference: &[u64], when: &str) {
    assert_eq!(fmi.len(), names.len());
    assert_eq!(reference.len(), names.len());
    if let Some(j) = (0..names.len()).find(|&j| fmi[j] != reference[j]) {
        let differing = (0..names.len()).filter(|&j| fmi[j] != reference[j]).count();
        panic!(
            "{when}: {} differs: rust-fmi {:?} (bits {:#018x}), raw C-API master {:?} (bits {:#018x}); {differing} of {} outputs differ\n{}",
            names[j],
            f64::from_bits(fmi[j]),
            fmi[j],
            f64::from_bits(reference[j]),
            reference[j],
            names.len(),
            staleness_note()
        );
    }
}

fn index_of(names: &[String], name: &str) -> usize {
    match names.iter().position(|n| n == name) {
        Some(j) => j,
        None => panic!("no output {name}"),
    }
}

/// Root mean square.
fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn same_results_as_the_raw_c_api_master() {
    capture_fmu_messages();
    let started = Instant::now();
    let imps = Imports::new();
    assert_eq!(
        imps.traj
            .model_description()
            .default_experiment
            .as_ref()
            .and_then(|d| d.step_size),
        Some(H),
        "the trajectory's DefaultExperiment stepSize (coupled.rs's h)"
    );
    let steps = (DURATION / H).round() as usize;
    let mut fmi = FmiSystem::new(&imps, "gs", &ESTIMATORS, DURATION);
    let mut reference = RefSystem::new("gs-ref", &ESTIMATORS);

    // Same outputs, by name (the reference's names carry its "-ref" prefix).
    let names = fmi.names();
    let ref_names: Vec<String> = reference
        .names()
        .into_iter()
        .map(|n| n.replacen("gs-ref-", "gs-", 1))
        .collect();
    assert_eq!(
        names, ref_names,
        "the packed and the committed modelDescriptions list the same outputs"
    );
    let n_est_outputs = fmi.ests[0].outputs.names.len();
    assert!(n_est_outputs > 100, "{n_est_outputs} estimator outputs");

    let mut a = Vec::with_capacity(names.len());
    let mut b = Vec::with_capacity(names.len());
    fmi.sample(&mut a);
    reference.sample(&mut b);
    assert_same_bits(&names, &a, &b, "after the initialization");

    // Channels for the checks that the comparison is not vacuous.
    let q_d1 = index_of(&names, "gs-traj.q_d[1]");
    let qd_true: Vec<usize> = (1..=7)
        .map(|i| index_of(&names, &format!("gs-plant.qd[{i}]")))
        .collect();
    let qd_hat: Vec<Vec<usize>> = ESTIMATORS
        .iter()
        .map(|e| {
            (1..=7)
                .map(|i| index_of(&names, &format!("gs-est-{e}.qd_hat[{i}]")))
                .collect()
        })
        .collect();
    let q_d1_start = f64::from_bits(a[q_d1]);
    let mut ekf_kf_differ = 0usize;
    // Second half of the run: (true qd, qd_hat error) per estimator.
    let mut truth = Vec::new();
    let mut error: Vec<Vec<f64>> = vec![Vec::new(); ESTIMATORS.len()];

    for k in 0..steps {
        let sa = fmi.step(k, true);
        let sb = reference.step(k);
        let when = format!("step {k} (t = {} s)", k as f64 * H);
        assert_eq!(sa, sb, "{when}: fmi2DoStep statuses, rust-fmi vs raw C-API");
        a.clear();
        b.clear();
        fmi.sample(&mut a);
        reference.sample(&mut b);
        assert_same_bits(&names, &a, &b, &when);

        let x = |j: usize| f64::from_bits(a[j]);
        if qd_hat[0]
            .iter()
            .zip(&qd_hat[1])
            .any(|(&p, &q)| a[p] != a[q])
        {
            ekf_kf_differ += 1;
        }
        if k >= steps / 2 {
            truth.extend(qd_true.iter().map(|&j| x(j)));
            for (err, idx) in error.iter_mut().zip(&qd_hat) {
                err.extend(idx.iter().zip(&qd_true).map(|(&h, &t)| x(h) - x(t)));
            }
        }
    }
    fmi.terminate();
    reference.terminate();

    // The comparison is not vacuous: the arm moves, the two estimators differ, and each
    // estimate follows the plant's true joint velocity (RMS error below half the RMS velocity
    // over the second second).
    let q_d1_end = f64::from_bits(a[q_d1]);
    assert_ne!(q_d1_start, q_d1_end, "the trajectory does not move");
    assert!(
        ekf_kf_differ > steps / 2,
        "ekf and kf agree bit for bit at {} of {steps} steps: is `estimator` set?",
        steps - ekf_kf_differ
    );
    let signal = rms(&truth);
    assert!(
        signal > 1e-3,
        "RMS joint velocity {signal} rad/s: no motion"
    );
    for (e, err) in ESTIMATORS.iter().zip(&error) {
        let r = rms(err);
        println!("{e}: RMS qd_hat error {r:.3e} rad/s vs RMS qd {signal:.3e} rad/s");
        assert!(
            r < 0.5 * signal,
            "{e}: RMS velocity error {r} is not below half the RMS velocity {signal}"
        );
    }
    for s in fmi.slaves() {
        let bad: Vec<Message> = messages(&s.name)
            .into_iter()
            .filter(|m| m.level <= log::Level::Warn)
            .collect();
        assert!(bad.is_empty(), "{}: {bad:#?}", s.name);
    }
    println!(
        "{steps} steps x {} instances, {} outputs each step, bit-identical ({:.2} s)",
        2 + ESTIMATORS.len(),
        names.len(),
        started.elapsed().as_secs_f64()
    );
}

/// Outputs (bits) of one rust-fmi instance.
fn outputs_of(s: &mut FmiSlave) -> Vec<u64> {
    let mut v = Vec::new();
    s.sample(&mut v);
    v
}

/// Feed `inputs[j]` and step from `t = (first + j)·h`, returning the outputs after each step.
fn replay(s: &mut FmiSlave, link: &Link, first: usize, inputs: &[Vec<f64>]) -> Vec<Vec<u64>> {
    inputs
        .iter()
        .enumerate()
        .map(|(j, u)| {
            fmi_set(s, &link.dst, u);
            let t = (first + j) as f64 * H;
            let r = s.inst.do_step(t, H, false);
            s.check(&format!("do_step({t}) in the replay"), r);
            outputs_of(s)
        })
        .collect()
}

fn assert_replay(names: &[String], what: &str, got: &[Vec<u64>], want: &[Vec<u64>]) {
    assert_eq!(got.len(), want.len());
    for (j, (g, w)) in got.iter().zip(want).enumerate() {
        if let Some(i) = (0..g.len()).find(|&i| g[i] != w[i]) {
            panic!(
                "{what}: replayed step {j}: {} is {:?}, was {:?} in the original run",
                names[i],
                f64::from_bits(g[i]),
                f64::from_bits(w[i])
            );
        }
    }
}

#[test]
fn fmu_state_through_rust_fmi() {
    capture_fmu_messages();
    let imps = Imports::new();
    const SAVE_AT: usize = 700;
    const MORE: usize = 300;
    let mut sys = FmiSystem::new(&imps, "st", &ESTIMATORS, DURATION);
    for k in 0..SAVE_AT {
        sys.step(k, true);
    }
    // Save both estimators, as a handle and as bytes.
    let mut saved = Vec::new();
    for e in &mut sys.ests {
        let r = e.inst.get_fmu_state();
        let state = e.check("get_fmu_state", r);
        let r = e.inst.serialize_fmu_state(&state);
        let bytes = e.check("serialize_fmu_state", r);
        assert!(!bytes.is_empty(), "{}: empty serialized state", e.name);
        saved.push((state, bytes, outputs_of(e)));
    }
    // Continue, recording what the estimators were given and what they answered.
    let mut inputs = Vec::new();
    let mut answers: Vec<Vec<Vec<u64>>> = vec![Vec::new(); ESTIMATORS.len()];
    for k in SAVE_AT..SAVE_AT + MORE {
        sys.step(k, false);
        inputs.push(sys.last_est_inputs.clone());
        for (e, ans) in sys.ests.iter_mut().zip(&mut answers) {
            ans.push(outputs_of(e));
        }
    }
    let link = sys.plant_to_est.clone();

    for ((e, (state, bytes, at_save)), want) in sys.ests.iter_mut().zip(&saved).zip(&answers) {
        let names = e.outputs.names.clone();
        let at_end = want.last().expect("MORE > 0").clone();
        assert_ne!(
            at_save, &at_end,
            "{}: outputs did not change after the save point",
            e.name
        );

        // 1. set_fmu_state on the same instance.
        let r = e.inst.set_fmu_state(state).ok();
        e.check("set_fmu_state", r);
        assert_eq!(
            &outputs_of(e),
            at_save,
            "{}: outputs right after set_fmu_state are not those at the save point",
            e.name
        );
        let got = replay(e, &link, SAVE_AT, &inputs);
        assert_replay(
            &names,
            &format!("{} after set_fmu_state", e.name),
            &got,
            want,
        );

        // 2. deserialize_fmu_state + set_fmu_state on the same instance.
        let r = e.inst.deserialize_fmu_state(bytes);
        let restored = e.check("deserialize_fmu_state", r);
        let r = e.inst.set_fmu_state(&restored).ok();
        e.check("set_fmu_state(deserialized)", r);
        let got = replay(e, &link, SAVE_AT, &inputs);
        assert_replay(&names, &format!("{} after deserialize", e.name), &got, want);

        // 3. The bytes into a fresh instance that was only instantiated (no parameters set: the
        //    state carries `estimator` and everything else).
        let mut fresh = FmiSlave::new(&imps.est, &format!("{}-fresh", e.name));
        let r = fresh.inst.deserialize_fmu_state(bytes);
        let restored = fresh.check("deserialize_fmu_state", r);
        let r = fresh.inst.set_fmu_state(&restored).ok();
        fresh.check("set_fmu_state(deserialized)", r);
        let got = replay(&mut fresh, &link, SAVE_AT, &inputs);
        assert_replay(
            &names,
            &format!("{} (fresh instance)", fresh.name),
            &got,
            want,
        );
        let r = Common::terminate(&mut fresh.inst);
        fresh.check("terminate", r);
    }
    sys.terminate();
}

/// One instance of `imp` in stepComplete after one step.
fn stepped(imp: &Fmi2Import, name: &str) -> FmiSlave {
    let mut s = FmiSlave::new(imp, name);
    let r = Common::setup_experiment(&mut s.inst, None, 0.0, None);
    s.check("setup_experiment", r);
    let r = Common::enter_initialization_mode(&mut s.inst);
    s.check("enter_initialization_mode", r);
    let r = Common::exit_initialization_mode(&mut s.inst);
    s.check("exit_initialization_mode", r);
    let r = s.inst.do_step(0.0, H, true);
    s.check("do_step(0)", r);
    s
}

/// The call returned fmi2Error and the FMU said why, at Error level, through rust-fmi.
fn assert_refused(s: &FmiSlave, what: &str, r: Result<Fmi2Res, Fmi2Error>, mark: usize, why: &str) {
    assert!(
        matches!(r, Err(Fmi2Error::Error)),
        "{}: {what} returned {r:?}, expected Err(Error)",
        s.name
    );
    let new = &messages(&s.name)[mark..];
    assert!(
        new.iter()
            .any(|m| m.level == log::Level::Error && m.text.contains(why)),
        "{}: {what}: no Error message containing {why:?} through rust-fmi's logger: {new:#?}",
        s.name
    );
}

#[test]
fn bad_calls_are_refused_through_rust_fmi() {
    capture_fmu_messages();
    let imps = Imports::new();
    for (imp, kind) in [
        (&imps.traj, "traj"),
        (&imps.plant, "plant"),
        (&imps.est, "est"),
    ] {
        // h = 0: refused, the instance in Error (the next step is refused too), reset, usable.
        let mut s = stepped(imp, &format!("bad-h-{kind}"));
        let mark = messages(&s.name).len();
        let r = s.inst.do_step(H, 0.0, true);
        assert_refused(&s, "do_step(h = 0)", r, mark, "communicationStepSize");
        let mark = messages(&s.name).len();
        let r = s.inst.do_step(H, H, true);
        assert_refused(&s, "do_step after an error", r, mark, "fmi2DoStep");
        let r = Common::reset(&mut s.inst);
        s.check("reset after the refused step", r);
        for (what, r) in [
            (
                "setup_experiment",
                Common::setup_experiment(&mut s.inst, None, 0.0, None),
            ),
            (
                "enter_initialization_mode",
                Common::enter_initialization_mode(&mut s.inst),
            ),
            (
                "exit_initialization_mode",
                Common::exit_initialization_mode(&mut s.inst),
            ),
        ] {
            s.check(what, r);
        }
        let r = s.inst.do_step(0.0, H, true);
        s.check("do_step after reset", r);
        // h < 0, then freed in the Error state (drop: fmi2FreeInstance).
        let mark = messages(&s.name).len();
        let r = s.inst.do_step(H, -H, true);
        assert_refused(&s, "do_step(h < 0)", r, mark, "communicationStepSize");
        drop(s);

        // A Real access to an Integer variable, then freed in the Error state.
        let md = imp.model_description();
        let int_var = md
            .get_model_variables()
            .find(|v| is_type(v, BaseType::Integer))
            .expect("every FMU has an Integer variable");
        let mut s = stepped(imp, &format!("bad-type-{kind}"));
        let mark = messages(&s.name).len();
        let mut x = [f64::NAN];
        let r = s.inst.get_real(&[int_var.value_reference], &mut x);
        assert_refused(&s, "get_real(Integer variable)", r, mark, &int_var.name);
        drop(s);

        // The library is still fine after those frees.
        let mut s = stepped(imp, &format!("after-{kind}"));
        let r = s.inst.do_step(H, H, true);
        s.check("do_step in a new instance after the frees", r);
        let r = Common::terminate(&mut s.inst);
        s.check("terminate", r);
    }
}
