//! The algorithms allocate nothing once the workspace is sized for the chain: forward
//! kinematics, the specific force, RNEA, ABA, CRBA, `g(q)`, `C q̇ + g`, the energies and every
//! `ChainDynamics` method, on chains of 1, 2, 3, 7 and 12 joints (DH and placements). A
//! counting global allocator (`allocation-counter`) counts the allocations made by the
//! test thread.
#![allow(clippy::unwrap_used)] // tests may unwrap

mod common;

use std::hint::black_box;

use kinematics::{
    ChainDynamics, SensorPose, Workspace, aba, coriolis_and_gravity, forward_kinematics,
    gravity_torque, kinetic_energy, mass_matrix, potential_energy, rnea, specific_force,
};

/// Allocations made by this thread while `f` runs: the `allocation-counter` crate's counting
/// global allocator (per thread, so the test harness's own threads do not count).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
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
