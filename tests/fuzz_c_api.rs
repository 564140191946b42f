//! A seeded random call-sequence fuzzer of the C API of each FMU.
//!
//! Each execution instantiates one FMU and makes 20–200 calls chosen at random among the 33
//! instance functions, with random value references (valid, of another type, unknown), random
//! values (NaN, ±Inf, ±1e300, subnormals, extremes, strings with `%`), random communication
//! points and step sizes, NULL arrays, FMU states from a pool (including truncated and
//! bit-flipped serialisations). Checked after every call:
//! - the status is one of fmi2OK/Warning/Discard/Error (never Fatal, never Pending, never an
//!   out-of-range integer) and the process survives;
//! - a NULL array with n > 0 and an unknown value reference give fmi2Error;
//! - after an fmi2Error (the error state) fmi2DoStep gives fmi2Error until fmi2Reset or a
//!   successful fmi2SetFMUstate;
//! - every log record is well formed (environment, instance name, "%s", category).
//!
//! At the end of each execution fmi2Reset must return fmi2OK and the instance must run an
//! ordinary initialisation and steps with finite outputs.
//!
//! Bounded by time: `QDDOT_FUZZ_SECONDS` (default 20) in total, shared by the three FMUs.
//! Execution `k` uses seed `QDDOT_FUZZ_SEED + k` (default base 0x9dd0_7000); a failure prints
//! its seed, and `QDDOT_FUZZ_REPLAY=<seed>` runs exactly that execution.
//!
//! Two exclusions, both reported as defects: the plant is never given h > 0.05 s (its
//! fmi2DoStep(h = 1e300) does not return, see c_api.rs `a_huge_communication_step_returns`),
//! and String parameters whose name contains "file" only get "" or a path in a directory that
//! does not exist (the estimator writes calibration files).

use qddot_tests::ffi::*;
use qddot_tests::md::{ACCESS_TYPES, Lookup, access_type};
use qddot_tests::md::{BaseType, Variable};
use qddot_tests::{Instance, Kind, Phase, cstr, fmu, thread_calls};
use rand::seq::IndexedRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::ffi::CStr;
use std::time::{Duration, Instant};

const DOCUMENTED: [fmi2Status; 4] = [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error];

struct Fuzz {
    rng: ChaCha8Rng,
    i: Instance,
    states: Vec<fmi2FMUstate>,
    blobs: Vec<Vec<u8>>,
    /// The instance is in the error state (an fmi2Error was returned since the last fmi2Reset or
    /// successful fmi2SetFMUstate).
    in_error: bool,
    history: Vec<String>,
    /// Statuses seen: OK, Warning, Discard, Error; and successful steps.
    seen: [usize; 5],
}

fn real_value(rng: &mut ChaCha8Rng, start: f64) -> f64 {
    match rng.random_range(0..14) {
        0..=3 => start,
        4 => start * rng.random_range(0.5..2.0),
        5 => rng.random_range(-10.0..10.0),
        6 => f64::NAN,
        7 => f64::INFINITY,
        8 => f64::NEG_INFINITY,
        9 => 1e300,
        10 => -1e300,
        11 => 5e-324,
        12 => -0.0,
        _ => f64::MAX,
    }
}

fn int_value(rng: &mut ChaCha8Rng, start: i32) -> i32 {
    match rng.random_range(0..8) {
        0..=2 => start,
        3 => rng.random(),
        4 => i32::MIN,
        5 => i32::MAX,
        6 => -1,
        _ => rng.random_range(0..40),
    }
}

const STRINGS: [&str; 20] = [
    "multisine",
    "min_jerk",
    "calibration",
    "hold",
    "table_one",
    "panda",
    "rk4",
    "symplectic_euler",
    "none",
    "gravity",
    "inverse_dynamics",
    "ekf",
    "kf",
    "fd",
    "estimate",
    "calibrate",
    "{}",
    "{\"kind\": \"hold\"}",
    "%s%n%x%%",
    "",
];

fn string_value(rng: &mut ChaCha8Rng, v: &Variable) -> String {
    if v.name.contains("file") {
        return if rng.random_bool(0.5) {
            String::new()
        } else {
            "/nonexistent/qddot-fuzz/cal.json".into()
        };
    }
    match rng.random_range(0..6) {
        0..=1 => v.start.clone().unwrap_or_default(),
        2..=3 => STRINGS.choose(rng).copied().unwrap_or("").to_owned(),
        4 => (0..rng.random_range(0..40))
            .map(|_| rng.random_range(b' '..=b'~') as char)
            .collect(),
        _ => "x".repeat(rng.random_range(1000..20_000)),
    }
}

impl Fuzz {
    fn log(&mut self, what: String) {
        self.history.push(what);
    }

    fn check(&mut self, name: &str, s: fmi2Status) -> fmi2Status {
        assert!(
            DOCUMENTED.contains(&s),
            "{name} returned {} ({s}): not a documented status\nhistory: {:#?}",
            status_name(s),
            self.history
        );
        if s == fmi2Error {
            self.in_error = true;
        }
        self.seen[s as usize] += 1;
        if name == "fmi2DoStep" && (s == fmi2OK || s == fmi2Warning) {
            self.seen[4] += 1;
        }
        self.log(format!("{name} -> {}", status_name(s)));
        s
    }

    fn expect_error(&mut self, name: &str, s: fmi2Status, why: &str) {
        assert_eq!(
            s,
            fmi2Error,
            "{name} ({why}) returned {}\nhistory: {:#?}",
            status_name(s),
            self.history
        );
    }

    /// Random value references for a call of type `ty`: (vrs, whether one is invalid for `ty`).
    fn vrs(&mut self, ty: BaseType) -> (Vec<u32>, bool) {
        let md = &self.i.fmu.md;
        let n = *[0usize, 1, 1, 1, 2, 3, 5]
            .choose(&mut self.rng)
            .unwrap_or(&1);
        let mut out = Vec::with_capacity(n);
        let mut invalid = false;
        for _ in 0..n {
            let r = self.rng.random_range(0..10);
            let same: Vec<u32> = md
                .filter(|v| access_type(v.base_type) == ty)
                .map(|v| v.value_reference)
                .collect();
            let vr = if r < 7 && !same.is_empty() {
                *same.choose(&mut self.rng).unwrap_or(&0)
            } else if r < 8 {
                let v = md
                    .variables
                    .choose(&mut self.rng)
                    .map_or(0, |v| v.value_reference);
                invalid |= md.by_vr(v).is_none_or(|v| access_type(v.base_type) != ty);
                v
            } else if r < 9 {
                invalid = true;
                md.unused_vr() + self.rng.random_range(0..1000)
            } else {
                let v: u32 = self.rng.random();
                invalid |= md.by_vr(v).is_none_or(|v| access_type(v.base_type) != ty);
                v
            };
            out.push(vr);
        }
        (out, invalid)
    }

    fn var(&self, vr: u32) -> Option<Variable> {
        self.i.fmu.md.by_vr(vr).cloned()
    }

    fn one_call(&mut self) {
        // A master that recovers: after an error, often reset (and re-initialise) first.
        if self.in_error && self.rng.random_bool(0.3) {
            let s = self.i.reset();
            let s = self.check("fmi2Reset", s);
            assert_eq!(
                s, fmi2OK,
                "fmi2Reset must succeed\nhistory: {:#?}",
                self.history
            );
            self.in_error = false;
            if self.rng.random_bool(0.7) {
                self.i.drive(Phase::StepComplete);
                self.log("re-initialised".into());
            }
            return;
        }
        let f = self.i.fmu;
        let c = self.i.c;
        let op = self.rng.random_range(0..30);
        let null_arrays = self.rng.random_bool(0.05);
        match op {
            0 => {
                let cats: Vec<&str> = f.md.log_categories.iter().map(String::as_str).collect();
                let mut chosen: Vec<String> = Vec::new();
                for _ in 0..self.rng.random_range(0..3) {
                    if self.rng.random_bool(0.8) {
                        chosen.push(
                            cats.choose(&mut self.rng)
                                .copied()
                                .unwrap_or("logAll")
                                .to_owned(),
                        );
                    } else {
                        chosen.push("logNoSuch%s".to_owned());
                    }
                }
                let refs: Vec<&str> = chosen.iter().map(String::as_str).collect();
                let on = self.rng.random_bool(0.3);
                let s = self.i.set_debug_logging(on, &refs);
                self.check("fmi2SetDebugLogging", s);
            }
            1 => {
                let start = if self.rng.random_bool(0.9) {
                    0.0
                } else {
                    real_value(&mut self.rng, 1.0)
                };
                let stop = self
                    .rng
                    .random_bool(0.3)
                    .then(|| start + real_value(&mut self.rng, 1.0).abs());
                let s = self.i.setup(start, stop);
                self.check("fmi2SetupExperiment", s);
            }
            2 => {
                let s = self.i.enter();
                self.check("fmi2EnterInitializationMode", s);
            }
            3 | 4 => {
                let s = self.i.exit();
                self.check("fmi2ExitInitializationMode", s);
            }
            5 => {
                let s = self.i.terminate();
                self.check("fmi2Terminate", s);
            }
            6 => {
                let s = self.i.reset();
                let s = self.check("fmi2Reset", s);
                assert_eq!(
                    s, fmi2OK,
                    "fmi2Reset must succeed\nhistory: {:#?}",
                    self.history
                );
                self.in_error = false;
            }
            7..=10 => {
                let ty = ACCESS_TYPES[op - 7];
                let (vrs, invalid) = self.vrs(ty);
                let n = vrs.len();
                let s = if null_arrays && n > 0 {
                    // SAFETY: NULL with n > 0, which must be refused untouched.
                    let s = unsafe {
                        match ty {
                            BaseType::Real => f.get_real(c, vrs.as_ptr(), n, std::ptr::null_mut()),
                            BaseType::Integer | BaseType::Enumeration => {
                                f.get_integer(c, std::ptr::null(), n, std::ptr::null_mut())
                            }
                            BaseType::Boolean => {
                                f.get_boolean(c, vrs.as_ptr(), n, std::ptr::null_mut())
                            }
                            BaseType::String => {
                                f.get_string(c, std::ptr::null(), n, std::ptr::null_mut())
                            }
                        }
                    };
                    self.expect_error("fmi2Get<T>", s, "NULL array with n > 0");
                    s
                } else {
                    let s = match ty {
                        BaseType::Real => self.i.get_real(&vrs).0,
                        BaseType::Integer | BaseType::Enumeration => self.i.get_integer(&vrs).0,
                        BaseType::Boolean => self.i.get_boolean(&vrs).0,
                        BaseType::String => {
                            let (s, strings) = self.i.get_string(&vrs);
                            if s == fmi2OK || s == fmi2Warning {
                                assert!(
                                    strings.iter().all(Option::is_some),
                                    "NULL string returned with OK"
                                );
                            }
                            s
                        }
                    };
                    if invalid {
                        self.expect_error("fmi2Get<T>", s, "an invalid value reference");
                    }
                    s
                };
                self.check(&format!("fmi2Get{ty:?}({vrs:?})"), s);
            }
            11..=15 => {
                let ty = ACCESS_TYPES[(op - 11).min(3)];
                let (vrs, invalid) = self.vrs(ty);
                let n = vrs.len();
                let vars: Vec<Option<Variable>> = vrs.iter().map(|v| self.var(*v)).collect();
                let s = if null_arrays && n > 0 {
                    // SAFETY: NULL with n > 0, which must be refused untouched.
                    let s = unsafe {
                        match ty {
                            BaseType::Real => f.set_real(c, vrs.as_ptr(), n, std::ptr::null()),
                            BaseType::Integer | BaseType::Enumeration => {
                                f.set_integer(c, std::ptr::null(), n, std::ptr::null())
                            }
                            BaseType::Boolean => {
                                f.set_boolean(c, vrs.as_ptr(), n, std::ptr::null())
                            }
                            BaseType::String => f.set_string(c, vrs.as_ptr(), n, std::ptr::null()),
                        }
                    };
                    self.expect_error("fmi2Set<T>", s, "NULL array with n > 0");
                    s
                } else {
                    let s = match ty {
                        BaseType::Real => {
                            let x: Vec<f64> = vars
                                .iter()
                                .map(|v| {
                                    let start = v
                                        .as_ref()
                                        .and_then(|v| v.start.as_deref()?.parse().ok())
                                        .unwrap_or(0.0);
                                    real_value(&mut self.rng, start)
                                })
                                .collect();
                            self.log(format!("  values {x:?}"));
                            self.i.set_real(&vrs, &x)
                        }
                        BaseType::Integer | BaseType::Enumeration => {
                            let x: Vec<i32> = vars
                                .iter()
                                .map(|v| {
                                    let start = v
                                        .as_ref()
                                        .and_then(|v| v.start.as_deref()?.parse().ok())
                                        .unwrap_or(0);
                                    int_value(&mut self.rng, start)
                                })
                                .collect();
                            self.log(format!("  values {x:?}"));
                            self.i.set_integer(&vrs, &x)
                        }
                        BaseType::Boolean => {
                            let x: Vec<fmi2Boolean> = vrs
                                .iter()
                                .map(|_| *[0, 1, 1, 7, -1].choose(&mut self.rng).unwrap_or(&1))
                                .collect();
                            self.i.set_boolean(&vrs, &x)
                        }
                        BaseType::String => {
                            let x: Vec<String> = vars
                                .iter()
                                .map(|v| match v {
                                    Some(v) => string_value(&mut self.rng, v),
                                    None => "%n%s".into(),
                                })
                                .collect();
                            self.log(format!(
                                "  values {:?}",
                                x.iter()
                                    .map(|s| s.chars().take(40).collect::<String>())
                                    .collect::<Vec<_>>()
                            ));
                            let refs: Vec<&str> = x.iter().map(String::as_str).collect();
                            self.i.set_string(&vrs, &refs)
                        }
                    };
                    if invalid {
                        self.expect_error("fmi2Set<T>", s, "an invalid value reference");
                    }
                    s
                };
                self.check(&format!("fmi2Set{ty:?}({vrs:?})"), s);
            }
            16..=19 => {
                let expected_error = self.in_error;
                let t = if self.rng.random_bool(0.85) {
                    self.i.time
                } else {
                    real_value(&mut self.rng, self.i.time)
                };
                let h = match self.rng.random_range(0..10) {
                    0..=5 => self.i.h,
                    6 => self.rng.random_range(1e-4..0.01),
                    7 => *[0.0, -1e-3, f64::NAN, f64::INFINITY]
                        .choose(&mut self.rng)
                        .unwrap_or(&0.0),
                    8 => *[0.05, 10.0, 1e300].choose(&mut self.rng).unwrap_or(&0.05),
                    _ => self.i.h * (1.0 + 1e-15),
                };
                // The plant's huge-step hang is reported separately (see the module doc).
                let h = if f.kind == Kind::Plant && h > 0.05 {
                    0.05
                } else {
                    h
                };
                self.log(format!(
                    "  fmi2DoStep(t = {t:e}, h = {h:e}), FMU time {}",
                    self.i.time
                ));
                let s = self.i.do_step(t, h);
                if expected_error {
                    self.expect_error("fmi2DoStep", s, "in the error state");
                }
                self.check("fmi2DoStep", s);
            }
            20 => {
                let mut s: fmi2FMUstate = if self.rng.random_bool(0.3) && !self.states.is_empty() {
                    self.states
                        .swap_remove(self.rng.random_range(0..self.states.len()))
                } else {
                    std::ptr::null_mut()
                };
                let st = self.i.get_state(&mut s);
                self.check("fmi2GetFMUstate", st);
                if !s.is_null() {
                    self.states.push(s);
                }
            }
            21 => {
                let pick = if self.states.is_empty() || self.rng.random_bool(0.05) {
                    std::ptr::null_mut()
                } else {
                    *self
                        .states
                        .choose(&mut self.rng)
                        .unwrap_or(&std::ptr::null_mut())
                };
                // SAFETY: NULL or a live state of this FMU from the pool.
                let st = unsafe { self.i.set_state(pick) };
                let st = self.check("fmi2SetFMUstate", st);
                if pick.is_null() {
                    self.expect_error("fmi2SetFMUstate", st, "NULL state");
                }
                if st == fmi2OK {
                    // The restored state decides; assume "not in error" unless the next step says so.
                    self.in_error = false;
                    let (s, t) = self.i.get_real_status(fmi2LastSuccessfulTime);
                    if s == fmi2OK {
                        self.i.time = t;
                    } else {
                        // Not in a state that reports time (Instantiated/Init/Error): be lenient.
                        self.in_error = false;
                    }
                    self.log(format!("  restored, status query {}", status_name(s)));
                    if s == fmi2Error {
                        self.in_error = true;
                    }
                }
            }
            22 => {
                if !self.states.is_empty() {
                    let mut s = self
                        .states
                        .swap_remove(self.rng.random_range(0..self.states.len()));
                    let st = self.i.free_state(&mut s);
                    self.check("fmi2FreeFMUstate", st);
                    assert!(
                        s.is_null() || st == fmi2Error,
                        "FreeFMUstate left the pointer"
                    );
                    if !s.is_null() {
                        self.states.push(s);
                    }
                }
            }
            23 => {
                if let Some(&s) = self.states.choose(&mut self.rng) {
                    // SAFETY: a live state of this FMU.
                    let (st, bytes) = unsafe { self.i.serialize(s) };
                    self.check("fmi2SerializeFMUstate", st);
                    if st == fmi2OK {
                        self.blobs.push(bytes);
                    }
                }
            }
            24 => {
                if let Some(b) = self.blobs.choose(&mut self.rng).cloned() {
                    let mut b = b;
                    match self.rng.random_range(0..4) {
                        0 => b.truncate(self.rng.random_range(0..b.len())),
                        1 => {
                            let k = self.rng.random_range(0..b.len());
                            b[k] ^= 1 << self.rng.random_range(0..8);
                        }
                        _ => {}
                    }
                    let mut s: fmi2FMUstate = std::ptr::null_mut();
                    let st = self.i.deserialize(&b, &mut s);
                    self.check("fmi2DeSerializeFMUstate", st);
                    if !s.is_null() {
                        self.states.push(s);
                    }
                }
            }
            25 => {
                let unknown = [self.rng.random_range(0..f.md.unused_vr() + 2)];
                let known = [self.rng.random_range(0..f.md.unused_vr() + 2)];
                let dv = [1.0];
                let mut out = [0.0];
                // SAFETY: arrays of one element.
                let s = unsafe {
                    f.get_directional_derivative(
                        c,
                        unknown.as_ptr(),
                        1,
                        known.as_ptr(),
                        1,
                        dv.as_ptr(),
                        out.as_mut_ptr(),
                    )
                };
                self.check("fmi2GetDirectionalDerivative", s);
            }
            26 => {
                let vr = [self.rng.random_range(0..f.md.unused_vr() + 2)];
                let order = [self.rng.random_range(-1..3)];
                let mut v = [0.0];
                // SAFETY: arrays of one element.
                let s = unsafe {
                    if self.rng.random_bool(0.5) {
                        f.set_real_input_derivatives(c, vr.as_ptr(), 1, order.as_ptr(), v.as_ptr())
                    } else {
                        f.get_real_output_derivatives(
                            c,
                            vr.as_ptr(),
                            1,
                            order.as_ptr(),
                            v.as_mut_ptr(),
                        )
                    }
                };
                self.check("fmi2{Set,Get}Real{Input,Output}Derivatives", s);
            }
            27 => {
                // SAFETY: live component.
                let s = unsafe { f.cancel_step(c) };
                self.check("fmi2CancelStep", s);
            }
            _ => {
                let kind: fmi2StatusKind = *[0, 1, 2, 3, 4, -1, 1000]
                    .choose(&mut self.rng)
                    .unwrap_or(&0);
                let which = self.rng.random_range(0..5);
                let null = self.rng.random_bool(0.1);
                let mut st_v = 0;
                let mut r = 0.0;
                let mut n = 0;
                let mut b = 0;
                let mut str_v: fmi2String = std::ptr::null();
                // SAFETY: valid out pointers, or NULL (which must not be written).
                let s = unsafe {
                    match which {
                        0 => f.get_status(
                            c,
                            kind,
                            if null {
                                std::ptr::null_mut()
                            } else {
                                &mut st_v
                            },
                        ),
                        1 => f.get_real_status(
                            c,
                            kind,
                            if null { std::ptr::null_mut() } else { &mut r },
                        ),
                        2 => f.get_integer_status(
                            c,
                            kind,
                            if null { std::ptr::null_mut() } else { &mut n },
                        ),
                        3 => f.get_boolean_status(
                            c,
                            kind,
                            if null { std::ptr::null_mut() } else { &mut b },
                        ),
                        _ => f.get_string_status(
                            c,
                            kind,
                            if null {
                                std::ptr::null_mut()
                            } else {
                                &mut str_v
                            },
                        ),
                    }
                };
                if !str_v.is_null() {
                    // SAFETY: a string the FMU returned.
                    let _ = unsafe { CStr::from_ptr(str_v) };
                }
                self.check(&format!("fmi2Get*Status(kind {kind}, which {which})"), s);
            }
        }
    }

    fn finish(mut self) -> [usize; 5] {
        let s = self.i.reset();
        assert_eq!(
            s, fmi2OK,
            "fmi2Reset at the end\nhistory: {:#?}",
            self.history
        );
        self.i.assert_usable(3);
        for s in std::mem::take(&mut self.states) {
            let mut s = s;
            let st = self.i.free_state(&mut s);
            assert_eq!(st, fmi2OK);
        }
        self.i.assert_log_well_formed(None);
        self.seen
    }
}

fn budget() -> Duration {
    let total: f64 = std::env::var("QDDOT_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(20.0);
    Duration::from_secs_f64(total / 3.0)
}

fn base_seed() -> u64 {
    std::env::var("QDDOT_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x9dd0_7000)
}

fn execution(kind: Kind, seed: u64) -> (usize, [usize; 5]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // Sometimes start with a refused instantiation (wrong GUID, empty name).
    if rng.random_bool(0.1) {
        let f = fmu(kind);
        let log = qddot_tests::logger::LogHandle::new();
        let cb = log.callbacks();
        let name = cstr(if rng.random_bool(0.5) { "" } else { "fuzz" });
        let guid = cstr(if rng.random_bool(0.5) {
            "{not-the-guid}"
        } else {
            &f.md.guid
        });
        // SAFETY: valid strings and callbacks.
        let c = unsafe {
            f.instantiate(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &cb,
                0,
                0,
            )
        };
        if !c.is_null() {
            // SAFETY: live instance.
            unsafe { f.free_instance(c) };
        }
    }
    let logging = rng.random_bool(0.2);
    let i = Instance::try_new(kind, "fuzz", logging).expect("instantiate");
    let mut fz = Fuzz {
        rng,
        i,
        states: Vec::new(),
        blobs: Vec::new(),
        in_error: false,
        history: Vec::new(),
        seen: [0; 5],
    };
    // Half of the executions start from a running instance, the rest from scratch.
    if fz.rng.random_bool(0.5) {
        let phase = *[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
        ]
        .choose(&mut fz.rng)
        .unwrap_or(&Phase::StepComplete);
        fz.i.drive(phase);
        fz.log(format!("driven to {phase:?}"));
    }
    let n = fz.rng.random_range(20..200);
    for _ in 0..n {
        fz.one_call();
    }
    (n, fz.finish())
}

fn fuzz(kind: Kind) {
    if let Ok(replay) = std::env::var("QDDOT_FUZZ_REPLAY") {
        let seed: u64 = replay.parse().expect("QDDOT_FUZZ_REPLAY=<seed>");
        execution(kind, seed);
        return;
    }
    let start = Instant::now();
    let limit = budget();
    let base = base_seed();
    let mut executions = 0u64;
    let mut calls = 0usize;
    let mut seen = [0usize; 5];
    while start.elapsed() < limit || executions < 20 {
        let seed = base.wrapping_add(executions);
        let r = std::panic::catch_unwind(|| execution(kind, seed));
        match r {
            Ok((n, s)) => {
                calls += n;
                for (a, b) in seen.iter_mut().zip(s) {
                    *a += b;
                }
            }
            Err(e) => {
                let msg = e
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| e.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                panic!(
                    "{kind:?}: fuzz execution with seed {seed} failed (replay: QDDOT_FUZZ_REPLAY={seed}):\n{msg}"
                );
            }
        }
        executions += 1;
    }
    println!(
        "{kind:?}: {executions} executions, {calls} random calls, {} C-API calls in all, in {:.1} s (seeds {base}..{}); statuses OK {} / Warning {} / Discard {} / Error {}, {} successful steps",
        thread_calls(),
        start.elapsed().as_secs_f64(),
        base.wrapping_add(executions),
        seen[0],
        seen[1],
        seen[2],
        seen[3],
        seen[4]
    );
    assert!(seen[4] > 0, "{kind:?}: the fuzzer never completed a step");
}

#[test]
fn fuzz_flexible_joint_arm() {
    fuzz(Kind::Plant);
}

#[test]
fn fuzz_joint_state_estimator() {
    fuzz(Kind::Estimator);
}

#[test]
fn fuzz_joint_trajectory() {
    fuzz(Kind::Trajectory);
}
