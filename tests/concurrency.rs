//! Concurrency and lifetime: eight threads, each with its own instances of the three FMUs in a
//! coupled loop, give results bit-identical to a sequential run (and to an interleaved one);
//! long instantiate/free cycles do not grow the process; and, when valgrind is installed, a
//! small program through the same libraries has no leaks and no invalid accesses.

use qddot_tests::child::{only_as_child, run_child};
use qddot_tests::coupled::{self, Coupled};
use qddot_tests::{Instance, Kind, Phase, thread_calls, total_calls};
use std::sync::{Arc, Barrier};
use std::time::Duration;

const STEPS: usize = 300;
const THREADS: i32 = 8;

#[test]
fn eight_threads_give_bit_identical_results_to_a_sequential_run() {
    let sequential: Vec<Vec<u64>> = (1..=THREADS)
        .map(|seed| coupled::run(&format!("seq-{seed}"), seed, STEPS))
        .collect();
    // Seeds change the plant's noise: the comparison below is between different runs.
    assert_ne!(
        sequential[0], sequential[1],
        "two seeds gave identical traces"
    );
    let start = Arc::new(Barrier::new(THREADS as usize));
    let handles: Vec<_> = (1..=THREADS)
        .map(|seed| {
            let start = start.clone();
            std::thread::spawn(move || {
                start.wait();
                let trace = coupled::run(&format!("thread-{seed}"), seed, STEPS);
                (trace, thread_calls())
            })
        })
        .collect();
    let mut calls = 0;
    for (k, h) in handles.into_iter().enumerate() {
        let (trace, n) = h.join().expect("a worker thread panicked");
        calls += n;
        assert_eq!(trace.len(), sequential[k].len());
        let diff = trace.iter().zip(&sequential[k]).position(|(a, b)| a != b);
        assert_eq!(
            diff,
            None,
            "seed {}: the threaded run differs from the sequential one",
            k + 1
        );
    }
    println!(
        "{THREADS} threads x {STEPS} coupled steps: {calls} C-API calls in the threads, {} on this one ({} in the process)",
        thread_calls(),
        total_calls()
    );
}

#[test]
fn interleaved_instances_do_not_share_state() {
    // All eight coupled loops alive at once on one thread, stepped in turn: any state shared
    // between instances (a global, a cache keyed on the wrong thing) would show.
    let mut loops: Vec<Coupled> = (1..=THREADS)
        .map(|seed| Coupled::new(&format!("inter-{seed}"), seed))
        .collect();
    let mut traces = vec![Vec::new(); loops.len()];
    for _ in 0..STEPS {
        for (c, t) in loops.iter_mut().zip(&mut traces) {
            c.step(t);
        }
    }
    for c in &mut loops {
        c.terminate();
    }
    for (k, t) in traces.iter().enumerate() {
        let alone = coupled::run(&format!("alone-{k}"), k as i32 + 1, STEPS);
        assert!(
            t == &alone,
            "seed {}: interleaving changed the results",
            k + 1
        );
    }
    println!("interleaved: {} C-API calls", thread_calls());
}

fn resident_bytes() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("/proc/self/statm");
    let pages: usize = statm
        .split_whitespace()
        .nth(1)
        .and_then(|p| p.parse().ok())
        .expect("RSS");
    pages * 4096
}

/// The child of `instantiate_free_cycles_do_not_grow_the_process` (its own process, so that the
/// resident size is not disturbed by the other tests).
#[test]
#[ignore = "run as a child process by instantiate_free_cycles_do_not_grow_the_process"]
fn cycles_child() {
    only_as_child("cycles_child");
    let plan = [
        (Kind::Trajectory, 100_000),
        (Kind::Plant, 3_000),
        (Kind::Estimator, 3_000),
    ];
    for (kind, n) in plan {
        let mut warm = 0;
        let mut rss_after_warm_up = 0;
        for k in 0..n {
            let mut i = Instance::new(kind, "cycle");
            if k % 100 == 0 {
                i.drive(Phase::StepComplete);
            }
            i.free();
            warm += 1;
            if warm == n / 10 {
                rss_after_warm_up = resident_bytes();
            }
        }
        let rss_end = resident_bytes();
        let growth = rss_end.saturating_sub(rss_after_warm_up);
        println!(
            "{kind:?}: {n} instantiate/free cycles, resident size grew by {} KiB after warm-up",
            growth / 1024
        );
        assert!(
            growth < 8 << 20,
            "{kind:?}: the resident size grew by {} KiB over {} cycles: a leak per instance",
            growth / 1024,
            n - n / 10
        );
    }
    println!("CYCLES-OK {} C-API calls", total_calls());
}

#[test]
fn instantiate_free_cycles_do_not_grow_the_process() {
    match run_child("cycles_child", &[], Duration::from_secs(600)) {
        Ok(out) => {
            for l in out
                .lines()
                .filter(|l| l.contains("cycles") || l.contains("CYCLES-OK"))
            {
                println!("child: {l}");
            }
            assert!(out.contains("CYCLES-OK"));
        }
        Err(e) => panic!("{e}"),
    }
}

#[test]
fn no_leaks_and_no_invalid_accesses_under_valgrind() {
    let found = std::process::Command::new("valgrind")
        .arg("--version")
        .output();
    let Ok(version) = found else {
        println!("valgrind is not installed: skipped (.ci/setup installs it)");
        return;
    };
    println!("{}", String::from_utf8_lossy(&version.stdout).trim());
    let exe = env!("CARGO_BIN_EXE_qddot-fmu-cycles");
    let out = std::process::Command::new("valgrind")
        .args([
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--error-exitcode=99",
            "--track-origins=no",
            exe,
            "10",
            "200",
        ])
        .env("CARGO_TARGET_DIR", qddot_tests::fmu::target_dir())
        .output()
        .expect("run valgrind");
    let stderr = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    let summary: Vec<&str> = stderr
        .lines()
        .filter(|l| {
            l.contains("definitely lost")
                || l.contains("ERROR SUMMARY")
                || l.contains("All heap blocks")
        })
        .collect();
    println!("{}\n{}", stdout.trim(), summary.join("\n"));
    assert!(
        out.status.success(),
        "valgrind reported errors or the program failed ({:?}):\n{stdout}\n{stderr}",
        out.status
    );
    assert!(stderr.contains("ERROR SUMMARY: 0 errors"), "{stderr}");
    assert!(
        stderr.contains("definitely lost: 0 bytes")
            || stderr.contains("All heap blocks were freed"),
        "memory definitely lost:\n{stderr}"
    );
    assert!(
        stdout.contains("qddot-fmu-cycles:"),
        "the program did not finish:\n{stdout}"
    );
}
