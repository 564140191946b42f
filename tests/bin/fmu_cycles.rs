//! A small program for `valgrind` (run by `tests/concurrency.rs`): instantiate/free cycles of
//! the three FMUs through their shared libraries, a full life cycle with errors, a reset and
//! FMU states, and a short coupled loop. Exits non-zero if any call misbehaves.
//!
//! Usage: `qddot-fmu-cycles [cycles per FMU] [coupled steps]` (defaults 20 and 300).

use qddot_tests::ffi::*;
use qddot_tests::{Instance, Kind, Phase};

fn main() {
    let mut args = std::env::args().skip(1);
    let cycles: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(20);
    let steps: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(300);
    for kind in Kind::ALL {
        for k in 0..cycles {
            let mut i = Instance::new(kind, &format!("cycle-{k}"));
            if k % 5 == 0 {
                i.drive(Phase::StepComplete);
            }
            i.free();
        }
        // A life cycle touching every kind of allocation the layer makes.
        let mut i = Instance::in_phase(kind, "life-cycle", Phase::StepComplete);
        let strings = i.vrs(Causality::Parameter, qddot_tests::BaseType::String);
        let (s, _) = i.get_string(&strings);
        i.expect_ok("fmi2GetString", s);
        let mut state: fmi2FMUstate = std::ptr::null_mut();
        let s = i.get_state(&mut state);
        i.expect("fmi2GetFMUstate", s, &[fmi2OK]);
        let s = i.get_state(&mut state);
        i.expect("fmi2GetFMUstate (reuse)", s, &[fmi2OK]);
        // SAFETY: a live state of this FMU.
        let (s, bytes) = unsafe { i.serialize(state) };
        i.expect("fmi2SerializeFMUstate", s, &[fmi2OK]);
        let mut copy: fmi2FMUstate = std::ptr::null_mut();
        let s = i.deserialize(&bytes, &mut copy);
        i.expect("fmi2DeSerializeFMUstate", s, &[fmi2OK]);
        let s = i.deserialize(&bytes[..bytes.len() / 2], &mut std::ptr::null_mut());
        i.expect("a truncated state", s, &[fmi2Error]);
        // SAFETY: as above.
        let s = unsafe { i.set_state(copy) };
        i.expect("fmi2SetFMUstate", s, &[fmi2OK]);
        for st in [&mut state, &mut copy] {
            let s = i.free_state(st);
            i.expect("fmi2FreeFMUstate", s, &[fmi2OK]);
        }
        let s = i.do_step(-1.0, i.h);
        i.expect("a wrong communication point", s, &[fmi2Error]);
        let s = i.reset();
        i.expect("fmi2Reset", s, &[fmi2OK]);
        i.assert_usable(3);
        let s = i.terminate();
        i.expect_ok("fmi2Terminate", s);
        i.free();
        // GUID mismatch: NULL, nothing leaked.
        assert!(Instance::try_new(kind, "", false).is_err());
    }
    let trace = qddot_tests::coupled::run("valgrind", 1, steps);
    println!(
        "qddot-fmu-cycles: {cycles} cycles per FMU, {steps} coupled steps, {} values traced, {} C-API calls",
        trace.len(),
        qddot_tests::total_calls()
    );
}
