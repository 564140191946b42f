//! `JointStateEstimator::step` allocates nothing: a counting global allocator around the
//! system allocator counts the allocations made by the test thread while it steps.
//!
//! This test binary is the only place of the crate with `unsafe`: implementing `GlobalAlloc`
//! requires it. The library itself is `#![forbid(unsafe_code)]`.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use estimator::{EstimatorConfig, EstimatorKind, JointStateEstimator, Measurement};
use nalgebra::Vector3;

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

fn measurement(k: usize) -> Measurement {
    let t = k as f64 * 1e-3;
    let mut m = Measurement::default();
    for i in 0..7 {
        m.q_meas[i] = 0.3 * (t * (1.0 + i as f64)).sin();
        m.acc[i] = Vector3::new(0.1 * t.cos(), 9.81 * (0.2 * t).cos(), 0.3);
    }
    // Exercise the skip paths as well.
    if k % 97 == 5 {
        m.q_meas[2] = f64::NAN;
        m.acc[4].x = f64::INFINITY;
    }
    m
}

#[test]
fn counting_allocator_sees_allocations() {
    // The counter works: a Vec allocates.
    let n = allocations_during(|| {
        let v: Vec<u8> = Vec::with_capacity(std::hint::black_box(64));
        std::hint::black_box(v);
    });
    assert!(n >= 1);
}

#[test]
fn seven_joint_ekf_step_allocates_nothing() {
    for bias_states in [true, false] {
        let config = EstimatorConfig {
            bias_states,
            ..EstimatorConfig::default()
        };
        let mut est = JointStateEstimator::new(config).expect("valid");
        // The first steps initialise and fill the F/Q caches; the step size then changes once.
        est.step(1e-3, &measurement(0));
        let n = allocations_during(|| {
            for k in 1..3000 {
                let h = if k < 1500 { 1e-3 } else { 5e-4 };
                std::hint::black_box(est.step(h, &measurement(k)));
            }
        });
        assert_eq!(
            n, 0,
            "EKF (bias states {bias_states}): {n} allocations in 2999 steps"
        );
    }
}

#[test]
fn every_kind_steps_without_allocating() {
    for kind in EstimatorKind::ALL {
        let mut est = JointStateEstimator::new(EstimatorConfig::with_kind(kind)).expect("valid");
        est.step(1e-3, &measurement(0));
        let n = allocations_during(|| {
            for k in 1..1000 {
                std::hint::black_box(est.step(1e-3, &measurement(k)));
            }
        });
        assert_eq!(n, 0, "{kind}: {n} allocations");
    }
}
