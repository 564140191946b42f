//! FMU state: `fmi2GetFMUstate` / `fmi2SetFMUstate` / serialisation round trips, bit-exact,
//! mid-run, for the three FMUs (FMI 2.0 §2.1.8; the layer serialises by value, so a state
//! survives another instance and another process: Reference-FMUs#635); and bytes that are not
//! a state of this FMU (wrong size, corrupted, another FMU's) refused with fmi2Error, never
//! trusted.
//!
//! The serialised layout documented in `fmu-src/fmi2/src/saved.rs` (magic, version, GUID,
//! payload length, CRC-32, payload) is used to forge states whose checksum is right but whose
//! payload is not; the CRC-32 here is an independent implementation of the IEEE polynomial.

use qddot_tests::child::{only_as_child, run_child};
use qddot_tests::ffi::*;
use qddot_tests::md::{Causality, Lookup};
use qddot_tests::signals::{output_bits, run, set_inputs};
use qddot_tests::{Instance, Kind, Phase, thread_calls, total_calls};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

fn report(test: &str) {
    println!(
        "{test}: {} C-API calls ({} in this process so far)",
        thread_calls(),
        total_calls()
    );
}

fn get_state(i: &mut Instance) -> fmi2FMUstate {
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let st = i.get_state(&mut s);
    i.expect("fmi2GetFMUstate", st, &[fmi2OK]);
    assert!(!s.is_null());
    s
}

fn free_state(i: &mut Instance, mut s: fmi2FMUstate) {
    let st = i.free_state(&mut s);
    i.expect("fmi2FreeFMUstate", st, &[fmi2OK]);
    assert!(s.is_null(), "fmi2FreeFMUstate must set *FMUstate = NULL");
}

fn serialize(i: &mut Instance, s: fmi2FMUstate) -> Vec<u8> {
    // SAFETY: a live state of this FMU.
    let (st, bytes) = unsafe { i.serialize(s) };
    i.expect("fmi2SerializeFMUstate", st, &[fmi2OK]);
    assert!(!bytes.is_empty());
    bytes
}

fn set_state(i: &mut Instance, s: fmi2FMUstate, time: f64) {
    // SAFETY: a live state of this FMU (the caller's).
    let st = unsafe { i.set_state(s) };
    i.expect("fmi2SetFMUstate", st, &[fmi2OK]);
    i.time = time;
}

/// An instance of `kind` in StepComplete after `steps` steps of the test signals; the plant's
/// and the trajectory's `seed` set to `seed` first.
fn mid_run(kind: Kind, name: &str, seed: i32, steps: usize) -> Instance {
    let mut i = Instance::new(kind, name);
    if let Some(v) = i.fmu.md.by_name("seed").map(|v| v.value_reference) {
        let s = i.set_integer(&[v], &[seed]);
        i.expect_ok("fmi2SetInteger(seed)", s);
    }
    i.drive(Phase::InitializationMode);
    set_inputs(&mut i, 0.0);
    let s = i.exit();
    i.expect_ok("fmi2ExitInitializationMode", s);
    run(&mut i, steps);
    i
}

fn first_difference(a: &[u64], b: &[u64]) -> Option<usize> {
    if a.len() != b.len() {
        return Some(a.len().min(b.len()));
    }
    a.iter().zip(b).position(|(x, y)| x != y)
}

#[test]
fn get_set_and_serialize_round_trips_are_bit_exact_mid_run() {
    const BEFORE: usize = 60;
    const AFTER: usize = 80;
    for kind in Kind::ALL {
        let mut a = mid_run(kind, "state-a", 7, BEFORE);
        let t_mid = a.time;
        let s = get_state(&mut a);
        let bytes = serialize(&mut a, s);
        let reference = run(&mut a, AFTER);
        assert_ne!(
            reference[..10],
            reference[reference.len() - 10..],
            "{kind:?}: outputs move"
        );

        // 1. The same instance, back to the middle.
        set_state(&mut a, s, t_mid);
        let (st, t) = a.get_real_status(fmi2LastSuccessfulTime);
        assert_eq!(
            (st, t),
            (fmi2OK, t_mid),
            "{kind:?}: time after fmi2SetFMUstate"
        );
        let again = run(&mut a, AFTER);
        assert_eq!(
            first_difference(&reference, &again),
            None,
            "{kind:?}: same instance"
        );

        // 2. Another instance with other parameters (another seed) and at another time: the state
        //    carries everything, parameters and random-generator states included.
        let mut b = mid_run(kind, "state-b", 99, 13);
        set_state(&mut b, s, t_mid);
        let other = run(&mut b, AFTER);
        assert_eq!(
            first_difference(&reference, &other),
            None,
            "{kind:?}: another instance"
        );

        // 3. Through the bytes, into a third instance that never initialised.
        let mut c = Instance::new(kind, "state-c");
        let mut s3: fmi2FMUstate = std::ptr::null_mut();
        let st = c.deserialize(&bytes, &mut s3);
        c.expect("fmi2DeSerializeFMUstate", st, &[fmi2OK]);
        assert!(!s3.is_null());
        assert_eq!(
            serialize(&mut c, s3),
            bytes,
            "{kind:?}: re-serialising changes the bytes"
        );
        set_state(&mut c, s3, t_mid);
        let from_bytes = run(&mut c, AFTER);
        assert_eq!(
            first_difference(&reference, &from_bytes),
            None,
            "{kind:?}: from bytes"
        );

        // 4. fmi2GetFMUstate into an existing state overwrites it (no new allocation).
        let mut s_reused = s3;
        let st = c.get_state(&mut s_reused);
        c.expect("fmi2GetFMUstate (reuse)", st, &[fmi2OK]);
        assert_eq!(s_reused, s3, "{kind:?}: a non-NULL FMUstate must be reused");
        let t_end = c.time;
        let tail = run(&mut c, 10);
        set_state(&mut c, s_reused, t_end);
        assert_eq!(
            first_difference(&tail, &run(&mut c, 10)),
            None,
            "{kind:?}: reused state"
        );

        // 5. DeSerialize into an existing state replaces its contents.
        let mut s_over = s_reused;
        let st = c.deserialize(&bytes, &mut s_over);
        c.expect(
            "fmi2DeSerializeFMUstate into an existing state",
            st,
            &[fmi2OK],
        );
        assert_eq!(s_over, s_reused);
        set_state(&mut c, s_over, t_mid);
        assert_eq!(
            first_difference(&reference, &run(&mut c, AFTER)),
            None,
            "{kind:?}: overwritten"
        );

        free_state(&mut c, s_over);
        free_state(&mut a, s);
    }
    report("get_set_and_serialize_round_trips_are_bit_exact_mid_run");
}

#[test]
fn a_state_restores_the_state_machine_too() {
    for kind in Kind::ALL {
        let mut i = Instance::new(kind, "state-phase");
        let fresh = get_state(&mut i);
        i.drive(Phase::StepComplete);
        // Back to Instantiated: fmi2SetupExperiment is legal again, fmi2DoStep is not.
        set_state(&mut i, fresh, 0.0);
        let s = i.do_step(0.0, i.h);
        assert_eq!(
            s, fmi2Error,
            "{kind:?}: fmi2DoStep right after restoring an Instantiated state"
        );
        set_state(&mut i, fresh, 0.0);
        i.drive(Phase::StepComplete);
        let terminated = {
            let s = i.terminate();
            i.expect_ok("terminate", s);
            get_state(&mut i)
        };
        set_state(&mut i, fresh, 0.0);
        i.assert_usable(3);
        set_state(&mut i, terminated, 0.0);
        assert_eq!(
            i.step(),
            fmi2Error,
            "{kind:?}: fmi2DoStep in a restored Terminated state"
        );
        free_state(&mut i, fresh);
        free_state(&mut i, terminated);
    }
    report("a_state_restores_the_state_machine_too");
}

// ---------------------------------------------------------------------------------------------
// Bytes that are not a state of this FMU.
// ---------------------------------------------------------------------------------------------

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320), bit by bit.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = !0u32;
    for b in data {
        crc ^= u32::from(*b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

/// Offsets of the documented layout: (payload length field, CRC field, payload start).
fn layout(bytes: &[u8]) -> (usize, usize, usize) {
    let glen = u32::from_le_bytes(bytes[12..16].try_into().expect("4 bytes")) as usize;
    let plen_at = 16 + glen;
    (plen_at, plen_at + 8, plen_at + 12)
}

/// Expect `bytes` to be refused by fmi2DeSerializeFMUstate; restores `good` afterwards.
fn expect_refused(i: &mut Instance, bytes: &[u8], good: fmi2FMUstate, t: f64, what: &str) {
    let mut out: fmi2FMUstate = std::ptr::null_mut();
    let mark = i.mark();
    let st = i.deserialize(bytes, &mut out);
    assert_eq!(
        st,
        fmi2Error,
        "{:?}: {what}: fmi2DeSerializeFMUstate returned {}",
        i.fmu.kind,
        status_name(st)
    );
    assert!(
        out.is_null(),
        "{what}: a refused state must not be allocated"
    );
    assert!(
        i.records_since(mark)
            .iter()
            .any(|r| r.status == fmi2Error && r.text.contains("FMU state")),
        "{what}: refused without a message"
    );
    set_state(i, good, t);
}

#[test]
fn wrong_sizes_and_corrupted_bytes_are_refused() {
    let mut refused = 0usize;
    for kind in Kind::ALL {
        let mut i = mid_run(kind, "corrupt", 3, 20);
        let t = i.time;
        let good = get_state(&mut i);
        let bytes = serialize(&mut i, good);
        let n = bytes.len();
        let expected = run(&mut i, 5);
        set_state(&mut i, good, t);
        // Wrong sizes: every prefix up to 64 bytes and a stride through the rest, and longer.
        let mut lengths: Vec<usize> = (0..64.min(n)).collect();
        lengths.extend((64..n).step_by(97));
        lengths.push(n - 1);
        for len in lengths {
            expect_refused(
                &mut i,
                &bytes[..len],
                good,
                t,
                &format!("{len} of {n} bytes"),
            );
            refused += 1;
        }
        for extra in [1usize, 7, 4096] {
            let mut longer = bytes.clone();
            longer.extend(std::iter::repeat_n(0u8, extra));
            expect_refused(&mut i, &longer, good, t, &format!("{extra} extra bytes"));
            refused += 1;
        }
        // One flipped bit: in every header byte, and at a seeded sample of payload bytes.
        let (_, _, payload) = layout(&bytes);
        let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0001);
        let mut positions: Vec<usize> = (0..payload).collect();
        positions.extend((0..600).map(|_| rng.random_range(payload..n)));
        for pos in positions {
            let mut bad = bytes.clone();
            bad[pos] ^= 1 << rng.random_range(0..8);
            expect_refused(
                &mut i,
                &bad,
                good,
                t,
                &format!("a bit flipped at byte {pos} of {n}"),
            );
            refused += 1;
        }
        // Random bytes of the right size; the magic followed by noise.
        let noise: Vec<u8> = (0..n).map(|_| rng.random()).collect();
        expect_refused(&mut i, &noise, good, t, "random bytes");
        let mut magic = noise.clone();
        magic[..8].copy_from_slice(&bytes[..8]);
        expect_refused(&mut i, &magic, good, t, "the magic and noise");
        refused += 2;
        // After all that, the instance and the good state still work bit-exactly.
        assert_eq!(
            first_difference(&expected, &run(&mut i, 5)),
            None,
            "{kind:?}: after the refusals"
        );
        free_state(&mut i, good);
    }
    println!("{refused} bad states refused");
    report("wrong_sizes_and_corrupted_bytes_are_refused");
}

#[test]
fn another_fmus_state_is_refused() {
    let mut states = Vec::new();
    for kind in Kind::ALL {
        let mut i = mid_run(kind, "donor", 5, 10);
        let s = get_state(&mut i);
        let bytes = serialize(&mut i, s);
        states.push((kind, i, s, bytes));
    }
    for k in 0..3 {
        for d in 0..3 {
            if k == d {
                continue;
            }
            let donor_kind = states[d].0;
            let bytes = states[d].3.clone();
            let ptr = states[d].2;
            let (kind, inst, own, _) = &mut states[k];
            let t = inst.time;
            // As bytes.
            let mut out: fmi2FMUstate = std::ptr::null_mut();
            let mark = inst.mark();
            let st = inst.deserialize(&bytes, &mut out);
            assert_eq!(
                st, fmi2Error,
                "{kind:?} accepted a serialized {donor_kind:?} state"
            );
            assert!(out.is_null());
            assert!(
                inst.records_since(mark)
                    .iter()
                    .any(|r| r.text.contains("GUID")),
                "{kind:?}: the refusal should say the state belongs to another FMU (GUID)"
            );
            set_state(inst, *own, t);
            // As a pointer made by the other library (same layer code, different GUID).
            let mark = inst.mark();
            // SAFETY: a live state of another of our libraries; the layer must refuse it.
            let st = unsafe { inst.set_state(ptr) };
            assert_eq!(
                st, fmi2Error,
                "{kind:?} accepted a {donor_kind:?} FMUstate pointer"
            );
            assert!(
                inst.records_since(mark)
                    .iter()
                    .any(|r| r.text.contains("GUID"))
            );
            set_state(inst, *own, t);
        }
    }
    for (_, mut i, s, _) in states {
        free_state(&mut i, s);
    }
    report("another_fmus_state_is_refused");
}

#[test]
fn null_states_and_short_buffers_are_refused() {
    for kind in Kind::ALL {
        let mut i = mid_run(kind, "null-state", 1, 3);
        let t = i.time;
        let good = get_state(&mut i);
        // SAFETY: NULL states, which the FMU must refuse (or ignore, for FreeFMUstate).
        unsafe {
            assert_eq!(
                i.set_state(std::ptr::null_mut()),
                fmi2Error,
                "{kind:?}: SetFMUstate(NULL)"
            );
            set_state(&mut i, good, t);
            let mut size = 0;
            let st = i
                .fmu
                .serialized_fmu_state_size(i.c, std::ptr::null_mut(), &mut size);
            assert_eq!(
                st, fmi2Error,
                "{kind:?}: SerializedFMUstateSize(NULL state)"
            );
            set_state(&mut i, good, t);
            let mut null: fmi2FMUstate = std::ptr::null_mut();
            assert_eq!(
                i.free_state(&mut null),
                fmi2OK,
                "FreeFMUstate(&NULL) is ignored"
            );
            assert_eq!(
                i.fmu.free_fmu_state(i.c, std::ptr::null_mut()),
                fmi2OK,
                "FreeFMUstate(NULL)"
            );
            // A buffer one byte short.
            let mut size = 0;
            assert_eq!(
                i.fmu.serialized_fmu_state_size(i.c, good, &mut size),
                fmi2OK
            );
            let mut buf = vec![0x5au8; size];
            let mark = i.mark();
            let st = i
                .fmu
                .serialize_fmu_state(i.c, good, buf.as_mut_ptr().cast(), size - 1);
            assert_eq!(
                st, fmi2Error,
                "{kind:?}: SerializeFMUstate into a short buffer"
            );
            assert!(
                i.records_since(mark)
                    .iter()
                    .any(|r| r.text.contains("small"))
            );
            assert!(
                buf.iter().all(|b| *b == 0x5a),
                "a refused serialisation wrote into the buffer"
            );
        }
        set_state(&mut i, good, t);
        let st = i.step();
        i.expect_ok("step after the refusals", st);
        free_state(&mut i, good);
    }
    report("null_states_and_short_buffers_are_refused");
}

#[test]
fn forged_states_with_a_valid_checksum_never_crash() {
    // A payload changed behind a recomputed checksum passes the header check; what is left to
    // require is robustness: fmi2SetFMUstate either refuses it or accepts it, and whatever
    // follows returns documented statuses, no crash, no fmi2Fatal.
    let documented = [fmi2OK, fmi2Warning, fmi2Discard, fmi2Error];
    let mut outcomes = [0usize; 2];
    for kind in Kind::ALL {
        let mut i = mid_run(kind, "forged", 2, 10);
        let t = i.time;
        let good = get_state(&mut i);
        let bytes = serialize(&mut i, good);
        let (plen_at, crc_at, payload) = layout(&bytes);
        let mut rng = ChaCha8Rng::seed_from_u64(0xf0_59ed);
        for case in 0..300 {
            let mut forged = bytes.clone();
            // Flip 1–3 payload bytes, or truncate/extend the payload, with a consistent header.
            if case % 5 == 4 {
                let new_len = rng.random_range(0..(forged.len() - payload) * 2);
                forged.resize(payload + new_len, rng.random());
            } else {
                for _ in 0..rng.random_range(1..=3) {
                    let pos = rng.random_range(payload..forged.len());
                    forged[pos] = rng.random();
                }
            }
            let plen = (forged.len() - payload) as u64;
            forged[plen_at..plen_at + 8].copy_from_slice(&plen.to_le_bytes());
            let crc = crc32(&forged[payload..]);
            forged[crc_at..crc_at + 4].copy_from_slice(&crc.to_le_bytes());
            let mut s: fmi2FMUstate = std::ptr::null_mut();
            let st = i.deserialize(&forged, &mut s);
            assert_eq!(
                st, fmi2OK,
                "{kind:?}: a well-formed header and checksum (case {case})"
            );
            // SAFETY: a state this FMU allocated from (forged) bytes.
            let st = unsafe { i.set_state(s) };
            assert!(
                documented.contains(&st),
                "{kind:?}: SetFMUstate(forged) → {}",
                status_name(st)
            );
            outcomes[usize::from(st == fmi2OK)] += 1;
            if st == fmi2OK {
                // Whatever state it claims to be in, a few calls must behave.
                for _ in 0..3 {
                    let s1 = i.do_step(i.time, i.h);
                    let (s2, _) =
                        i.get_real(&i.vrs(Causality::Output, qddot_tests::BaseType::Real));
                    let s3 = i.terminate();
                    for x in [s1, s2, s3] {
                        assert!(
                            documented.contains(&x),
                            "{kind:?}: after a forged state: {}",
                            status_name(x)
                        );
                    }
                }
            }
            free_state(&mut i, s);
            let _ = i.reset();
            set_state(&mut i, good, t);
        }
        let st = i.step();
        i.expect_ok("step after forged states", st);
        free_state(&mut i, good);
    }
    println!(
        "forged states: {} refused by fmi2SetFMUstate, {} accepted",
        outcomes[0], outcomes[1]
    );
    report("forged_states_with_a_valid_checksum_never_crash");
}

// ---------------------------------------------------------------------------------------------
// Another process.
// ---------------------------------------------------------------------------------------------

fn kind_from(s: &str) -> Kind {
    match s {
        "Plant" => Kind::Plant,
        "Estimator" => Kind::Estimator,
        _ => Kind::Trajectory,
    }
}

/// The child of `a_serialized_state_continues_in_another_process`.
#[test]
#[ignore = "run as a child process by a_serialized_state_continues_in_another_process"]
fn state_child() {
    only_as_child("state_child");
    let kind = kind_from(&std::env::var("QDDOT_STATE_FMU").expect("QDDOT_STATE_FMU"));
    let bytes = std::fs::read(std::env::var("QDDOT_STATE_FILE").expect("QDDOT_STATE_FILE"))
        .expect("state file");
    let t: f64 = std::env::var("QDDOT_STATE_TIME")
        .expect("time")
        .parse()
        .expect("a number");
    let mut i = Instance::new(kind, "state-in-another-process");
    let mut s: fmi2FMUstate = std::ptr::null_mut();
    let st = i.deserialize(&bytes, &mut s);
    i.expect("fmi2DeSerializeFMUstate in the child", st, &[fmi2OK]);
    set_state(&mut i, s, t);
    let trace = run(&mut i, 40);
    let out: Vec<u8> = trace.iter().flat_map(|x| x.to_le_bytes()).collect();
    std::fs::write(std::env::var("QDDOT_TRACE_FILE").expect("trace file"), out).expect("write");
    free_state(&mut i, s);
}

#[test]
fn a_serialized_state_continues_in_another_process() {
    for kind in Kind::ALL {
        let mut i = mid_run(kind, "state-parent", 11, 30);
        let t = i.time;
        let s = get_state(&mut i);
        let bytes = serialize(&mut i, s);
        let expected = run(&mut i, 40);
        let dir = std::env::temp_dir();
        let tag = format!("{}-{kind:?}", std::process::id());
        let state_file = dir.join(format!("qddot-state-{tag}.bin"));
        let trace_file = dir.join(format!("qddot-trace-{tag}.bin"));
        std::fs::write(&state_file, &bytes).expect("write the state");
        let r = run_child(
            "state_child",
            &[
                ("QDDOT_STATE_FMU", &format!("{kind:?}")),
                ("QDDOT_STATE_FILE", &state_file.display().to_string()),
                ("QDDOT_TRACE_FILE", &trace_file.display().to_string()),
                ("QDDOT_STATE_TIME", &format!("{t:?}")),
            ],
            Duration::from_secs(120),
        );
        let got = std::fs::read(&trace_file);
        let _ = std::fs::remove_file(&state_file);
        let _ = std::fs::remove_file(&trace_file);
        if let Err(e) = r {
            panic!("{kind:?}: {e}");
        }
        let got: Vec<u64> = got
            .expect("the child's trace")
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
            .collect();
        assert_eq!(
            first_difference(&expected, &got),
            None,
            "{kind:?}: the other process diverged"
        );
        free_state(&mut i, s);
        let _ = output_bits(&mut i);
    }
    report("a_serialized_state_continues_in_another_process");
}
