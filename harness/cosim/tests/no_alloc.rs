//! `Master::step`, `Master::record` and the pipelined run allocate nothing per step (own test
//! binary: it installs a counting global allocator).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use cosim::{Component, Connection, Master, MasterConfig, Order, StepSchedule};

struct Counting;

static ALLOCS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: same contract as the caller's.
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The counter is process-wide: the tests of this binary run one at a time.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn one_at_a_time() -> std::sync::MutexGuard<'static, ()> {
    ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner())
}

#[test]
fn stepping_and_recording_do_not_allocate() {
    let _serial = one_at_a_time();
    let dir = tempfile::tempdir().unwrap();
    let fmu = cosim::fmi::Fmu::from_file(&common::build_c_fmu(dir.path(), &[], |x| x)).unwrap();
    for order in [Order::GaussSeidel, Order::Jacobi] {
        let components = vec![
            Component {
                slave: Box::new(common::Ramp::new("src", 1.0)),
                parameters: vec![],
            },
            Component {
                slave: Box::new(fmu.instantiate("c", false, false).unwrap()),
                parameters: vec![],
            },
            Component {
                slave: Box::new(common::FirstOrder::new("r")),
                parameters: vec![],
            },
        ];
        let c = |a: &str, b: &str| Connection {
            from_instance: a.into(),
            from_variable: "y".into(),
            to_instance: b.into(),
            to_variable: "u".into(),
        };
        let config = MasterConfig {
            start_time: 0.0,
            stop_time: 10.0,
            schedule: StepSchedule::Fixed(1e-3),
            order,
            record: vec!["*".into()], // Reals, Integers and Booleans of the C FMU
            record_nothing: false,
            progress: false,
        };
        let mut m = Master::new(components, &[c("src", "c"), c("c", "r")], config).unwrap();
        let mut results = m.new_results();
        results.reserve_rows(2000);
        m.initialize(&mut results).unwrap();
        let before = ALLOCS.load(Ordering::Relaxed);
        for k in 0..1000 {
            let t = k as f64 * 1e-3;
            m.step(t, 1e-3).unwrap();
            m.record(t + 1e-3, &mut results);
        }
        assert_eq!(ALLOCS.load(Ordering::Relaxed) - before, 0, "{order:?}");
        assert_eq!(results.len(), 1001);
    }
}

/// Counts the rows handed over, allocating nothing.
struct CountRows(usize);

impl cosim::results::RowSink for CountRows {
    fn row(&mut self, _: &[f64]) {
        self.0 += 1;
    }
}

#[test]
fn the_pipelined_run_allocates_nothing_per_step() {
    let _serial = one_at_a_time();
    // The allocations of a whole pipelined run (setting up the stages, the thread, the batch
    // buffers) must not grow with the number of steps: runs of 2 000 and 40 000 steps (31 and
    // 625 batches of 64 steps) allocate the same, up to the channel's timing-dependent few.
    let dir = tempfile::tempdir().unwrap();
    let fmu = cosim::fmi::Fmu::from_file(&common::build_c_fmu(dir.path(), &[], |x| x)).unwrap();
    let run = |stop: f64| -> (usize, usize) {
        let components = vec![
            Component {
                slave: Box::new(common::Ramp::new("src", 1.0)),
                parameters: vec![],
            },
            Component {
                slave: Box::new(fmu.instantiate("c", false, false).unwrap()),
                parameters: vec![],
            },
            Component {
                slave: Box::new(common::FirstOrder::new("r")),
                parameters: vec![],
            },
        ];
        let c = |a: &str, b: &str| Connection {
            from_instance: a.into(),
            from_variable: "y".into(),
            to_instance: b.into(),
            to_variable: "u".into(),
        };
        let config = MasterConfig {
            start_time: 0.0,
            stop_time: stop,
            schedule: StepSchedule::Fixed(1e-3),
            order: Order::GaussSeidel,
            record: vec!["*".into()],
            record_nothing: false,
            progress: false,
        };
        let mut m = Master::new(components, &[c("src", "c"), c("c", "r")], config).unwrap();
        assert_eq!(m.pipeline_split(), Some(2), "src and c feed r");
        let mut rows = CountRows(0);
        let before = ALLOCS.load(Ordering::Relaxed);
        m.run_pipelined(1, &mut rows).unwrap();
        let allocs = ALLOCS.load(Ordering::Relaxed) - before;
        drop(m);
        (allocs, rows.0)
    };
    // A first run warms the per-thread state std keeps (channel wait contexts).
    run(0.5);
    let (short, short_rows) = run(2.0);
    let (long, long_rows) = run(40.0);
    assert_eq!((short_rows, long_rows), (2001, 40001));
    // The channel between the two threads registers a waiting thread in a list the first
    // times it blocks, which depends on timing: a few allocations more or less per run
    // (72–75 measured whatever the length), but none per step or per batch.
    assert!(
        long.abs_diff(short) <= 4,
        "allocations of a 2 000-step ({short}) and a 40 000-step ({long}) pipelined run"
    );
}
