//! Real-time factor of the plant at 1 kHz communication (internal step 0.1 ms), for the
//! optimised [`Plant::step`] and the straightforward [`Plant::step_reference`] (the code
//! before the speed work) side by side.
//!
//! One iteration simulates 100 ms (100 communication steps, inputs set from the multi-sine
//! each step, the simulation continuing from one iteration to the next). Throughput is
//! reported in simulated milliseconds, so criterion's `Kelem/s` figure *is* the real-time
//! factor (simulated seconds per wall second). Sampling the multi-sine is part of each
//! iteration (≈ 0.45 µs of a communication step: 28 `sin_cos`).
//!
//! After criterion's cases, an interleaved A/B run prints the time per communication step of
//! both steps and their ratio measured in the same rounds (alternating blocks of 100 steps,
//! medians), which a loaded machine disturbs far less than two separate criterion cases.
//!
//! `cargo bench -p plant --bench plant`
#![allow(clippy::unwrap_used, missing_docs)] // set-up may unwrap; criterion macros lack docs

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use plant::{Integrator, Plant, PlantConfig, PlantInputs};
use std::hint::black_box;
use std::time::Instant;
use trajectory::{MultiSineConfig, Reference, Trajectory, TrajectoryConfig};

const COMM_STEPS: usize = 100;

/// The inputs of a trajectory sample, written into `u` (no allocation, as a master's).
fn inputs(u: &mut PlantInputs, r: &Reference) {
    u.q_d.copy_from_slice(&r.q);
    u.qd_d.copy_from_slice(&r.qd);
    u.qdd_d.copy_from_slice(&r.qdd);
}

/// `COMM_STEPS` communication steps of 1 ms along `traj`, by the optimised step or the
/// reference one.
fn run(plant: &mut Plant, traj: &Trajectory, reference: bool) {
    let mut u = PlantInputs::zeros(plant.n());
    for _ in 0..COMM_STEPS {
        let r = traj.reference(plant.time()).unwrap();
        inputs(&mut u, &r);
        plant.set_inputs(&u).unwrap();
        if reference {
            plant.step_reference(1e-3).unwrap();
        } else {
            plant.step(1e-3).unwrap();
        }
    }
    black_box(plant.outputs().acc[6]);
}

fn cases() -> Vec<(&'static str, PlantConfig)> {
    let stiff = {
        let mut c = PlantConfig::default();
        c.joint.stiffness = vec![3e4; 7];
        c
    };
    vec![
        ("default_all_sensors_on", PlantConfig::default()),
        ("ideal_sensors", PlantConfig::default().ideal_sensors()),
        (
            "symplectic_euler",
            PlantConfig {
                integrator: Integrator::SymplecticEuler,
                ..PlantConfig::default()
            },
        ),
        (
            "rk4",
            PlantConfig {
                integrator: Integrator::Rk4,
                ..PlantConfig::default()
            },
        ),
        ("stiffness_3e4", stiff),
    ]
}

fn bench(c: &mut Criterion) {
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();
    let mut group = c.benchmark_group("plant_100ms_at_1kHz");
    group.throughput(Throughput::Elements(COMM_STEPS as u64));
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(6));
    for (name, cfg) in cases() {
        for reference in [false, true] {
            let mut plant = Plant::new(cfg.clone()).unwrap();
            let id = if reference {
                format!("{name}/reference")
            } else {
                name.to_owned()
            };
            group.bench_function(id, |b| b.iter(|| run(&mut plant, &traj, reference)));
        }
    }
    group.finish();
    interleaved(&traj);
}

/// Alternating blocks of the optimised and the reference step on two plants of the same
/// configuration (past the multi-sine's 2 s ramp-in); prints medians per communication step.
fn interleaved(traj: &Trajectory) {
    const ROUNDS: usize = 200;
    println!("\ninterleaved A/B, {ROUNDS} rounds of {COMM_STEPS} communication steps each:");
    for (name, cfg) in cases() {
        let mut fast = Plant::new(cfg.clone()).unwrap();
        let mut reference = Plant::new(cfg).unwrap();
        for _ in 0..20 {
            run(&mut fast, traj, false);
            run(&mut reference, traj, true);
        }
        let (mut a, mut b) = (Vec::with_capacity(ROUNDS), Vec::with_capacity(ROUNDS));
        for _ in 0..ROUNDS {
            let t = Instant::now();
            run(&mut fast, traj, false);
            a.push(t.elapsed().as_secs_f64());
            let t = Instant::now();
            run(&mut reference, traj, true);
            b.push(t.elapsed().as_secs_f64());
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            v[v.len() / 2] / COMM_STEPS as f64 * 1e6
        };
        let (ta, tb) = (median(&mut a), median(&mut b));
        println!(
            "  {name:<24} step {ta:6.2} µs  reference {tb:6.2} µs  per 1 ms step: {:.2}x faster",
            tb / ta
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
