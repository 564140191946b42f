//! The algorithms allocate nothing once the workspace is sized for the chain: forward
//! kinematics, the specific force, RNEA, ABA, CRBA, `g(q)`, `C q̇ + g`, the energies and every
//! `ChainDynamics` method, on chains of 1, 2, 3, 7 and 12 joints (DH and placements). A
//! counting global allocator around the system allocator counts the allocations made by the
//! test thread.
//!
//! This test binary is the only place of the crate with `unsafe`: implementing `GlobalAlloc`
//! requires it. The library itself is `#![forbid(unsafe_code)]`.
#![allow(clippy::unwrap_used)] // tests may unwrap

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::hint::black_box;

use kinematics::{
    ChainDynamics, SensorPose, Workspace, aba, coriolis_and_gravity, forward_kinematics,
    gravity_torque, kinetic_energy, mass_matrix, potential_energy, rnea, specific_force,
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

#[test]
fn the_algorithms_allocate_nothing_on_a_sized_workspace() {
    // The counter sees an allocation (the checks below can fail).
    assert!(allocations_during(|| drop(black_box(vec![0.0_f64; 7]))) > 0);
    let pose = SensorPose {
        d: 0.1,
        theta: 0.2,
        r: 0.05,
        alpha: -0.3,
    };
    let mut chains = common::chains();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    chains.push(("random n = 7".to_owned(), common::random_chain(&mut rng, 7)));
    for (name, chain) in chains {
        let n = chain.n();
        let [q, qd, qdd, tau] = common::random_state(&mut rng, n);
        let rotations: Vec<[f64; 2]> = q.iter().map(|x| [x.sin(), x.cos()]).collect();
        let mut ws = Workspace::for_chain(&chain);
        let mut bound = ChainDynamics::new(chain.clone());
        let count = allocations_during(|| {
            for _ in 0..3 {
                forward_kinematics(&chain, &mut ws, &q, &qd, &qdd);
                black_box(specific_force(&chain, &ws, n - 1, &pose));
                black_box(rnea(&chain, &mut ws, &q, &qd, &qdd)[0]);
                black_box(aba(&chain, &mut ws, &q, &qd, &tau, true)[0]);
                black_box(mass_matrix(&chain, &mut ws, &q)[(0, 0)]);
                black_box(gravity_torque(&chain, &mut ws, &q)[0]);
                black_box(coriolis_and_gravity(&chain, &mut ws, &q, &qd)[0]);
                black_box(kinetic_energy(&chain, &mut ws, &q, &qd));
                black_box(potential_energy(&chain, &mut ws, &q));
                black_box(bound.aba(&q, &qd, &tau, false)[0]);
                black_box(bound.aba_link_motion(&q, &qd, &tau, false)[0]);
                black_box(bound.aba_link_motion_rotated(&q, &rotations, &qd, &tau, false)[0]);
                black_box(bound.aba_link_motion_keep(&q, &qd, &tau, false)[0]);
                black_box(bound.aba_link_motion_same_q(&q, &qd, &tau, false)[0]);
                black_box(bound.rnea(&q, &qd, &qdd)[0]);
                black_box(bound.gravity_torque(&q)[0]);
            }
        });
        assert_eq!(count, 0, "{name}: {count} allocations");
    }
}
