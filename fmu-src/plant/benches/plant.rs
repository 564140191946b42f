//! Real-time factor of the plant at 1 kHz communication (internal step 0.1 ms).
//!
//! One iteration simulates 100 ms (100 communication steps, inputs set from the multi-sine
//! each step, the simulation continuing from one iteration to the next). Throughput is reported in simulated milliseconds, so criterion's
//! `Kelem/s` figure *is* the real-time factor (simulated seconds per wall second).
//!
//! `cargo bench -p plant --bench plant`
#![allow(clippy::unwrap_used, missing_docs)] // set-up may unwrap; criterion macros lack docs

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use plant::{Integrator, Plant, PlantConfig, PlantInputs, Vector7};
use std::hint::black_box;
use trajectory::{MultiSineConfig, Reference, Trajectory, TrajectoryConfig};

const COMM_STEPS: usize = 100;

fn inputs(r: &Reference) -> PlantInputs {
    PlantInputs {
        q_d: Vector7::from(r.q),
        qd_d: Vector7::from(r.qd),
        qdd_d: Vector7::from(r.qdd),
        tau_ext: Vector7::zeros(),
    }
}

fn bench(c: &mut Criterion) {
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();
    let mut group = c.benchmark_group("plant_100ms_at_1kHz");
    group.throughput(Throughput::Elements(COMM_STEPS as u64));
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(6));
    let stiff = {
        let mut c = PlantConfig::default();
        c.joint.stiffness = [3e4; 7];
        c
    };
    let cases = [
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
    ];
    for (name, cfg) in cases {
        let mut plant = Plant::new(cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                for _ in 0..COMM_STEPS {
                    // Sampling the reference costs ~1 % of a communication step.
                    let r = traj.sample(plant.time()).unwrap();
                    plant.set_inputs(&inputs(&r)).unwrap();
                    plant.step(1e-3).unwrap();
                }
                black_box(plant.outputs().acc[6]);
            });
        });
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
