//! `Master::step` and `Master::record` allocate nothing (own test binary: it installs a
//! counting global allocator).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use harness::{Component, Connection, Master, MasterConfig, Order, StepSchedule};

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

#[test]
fn stepping_and_recording_do_not_allocate() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = harness::fmi::Fmu::from_file(&common::build_c_fmu(dir.path(), &[], |x| x)).unwrap();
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
