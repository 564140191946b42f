//! `Trajectory::sample` allocates nothing, for n = 2, 7 and 12 and every kind: a counting
//! global allocator counts the allocations made by the test thread while it samples.
//!
//! This test binary is the only place of the crate with `unsafe`: implementing `GlobalAlloc`
//! requires it. The library itself is `#![forbid(unsafe_code)]`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use trajectory::{
    CalibrationConfig, Hold, JointLimits, MinimumJerkConfig, MultiSineConfig, Reference,
    Trajectory, TrajectoryConfig, TrajectorySetup,
};

struct Counting;

thread_local! {
    /// Allocations made by this thread while `ARMED` is set.
    static COUNT: Cell<u64> = const { Cell::new(0) };
    static ARMED: Cell<bool> = const { Cell::new(false) };
}

fn note() {
    // `try_with`: the thread-local may be gone during thread teardown.
    let _ = ARMED.try_with(|a| {
        if a.get() {
            let _ = COUNT.try_with(|c| c.set(c.get() + 1));
        }
    });
}

// SAFETY: every method forwards to `System` with the caller's arguments unchanged, so the
// `GlobalAlloc` contract holds exactly as for `System`; the bookkeeping touches only
// const-initialised thread-locals of `Cell` type, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: forwarded contract (see the impl comment).
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        // SAFETY: forwarded contract.
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        // SAFETY: forwarded contract.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: forwarded contract.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_during(f: impl FnOnce()) -> u64 {
    COUNT.with(|c| c.set(0));
    ARMED.with(|a| a.set(true));
    f();
    ARMED.with(|a| a.set(false));
    COUNT.with(Cell::get)
}

/// The Table I arm for n = 7, else n bounded joints of ±2 rad.
fn setup(n: usize) -> TrajectorySetup {
    if n == 7 {
        return TrajectorySetup::table_one();
    }
    TrajectorySetup::from_limits(JointLimits {
        q_min: vec![-2.0; n],
        q_max: vec![2.0; n],
        qd_max: vec![2.0; n],
        qdd_max: vec![10.0; n],
        qddd_max: Some(vec![5000.0; n]),
    })
    .expect("usable limits")
}

#[test]
fn sampling_allocates_nothing() {
    for n in [2, 7, 12] {
        let s = setup(n);
        for config in [
            TrajectoryConfig::Hold(Hold::for_setup(&s)),
            TrajectoryConfig::MultiSine(MultiSineConfig::for_setup(&s)),
            TrajectoryConfig::MinimumJerk(MinimumJerkConfig::for_setup(&s)),
            TrajectoryConfig::Calibration(CalibrationConfig::for_setup(&s)),
        ] {
            let traj = Trajectory::new(config).unwrap();
            let end = traj.duration().unwrap_or(20.0) + 1.0;
            let mut r = Reference::zeros(n);
            let mut sum = 0.0;
            let count = allocations_during(|| {
                // Before the start, through every segment or window, after the end.
                for k in 0..20_000 {
                    let t = -1.0 + (end + 1.0) * f64::from(k) / 20_000.0;
                    traj.sample(t, &mut r).unwrap();
                    sum += r.q[n - 1] + r.qd[0] + r.qdd[n / 2];
                }
                // The error paths too.
                assert!(traj.sample(f64::NAN, &mut r).is_err());
            });
            assert_eq!(count, 0, "n = {n}, {traj:?}: {count} allocations");
            assert!(sum.is_finite());
            // The counter counts: the allocating convenience is seen.
            let seen = allocations_during(|| {
                let r = traj.reference(0.5).unwrap();
                assert_eq!(r.n(), n);
            });
            assert!(seen >= 3, "n = {n}: {seen}");
        }
    }
}
