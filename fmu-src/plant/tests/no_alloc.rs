//! `Plant::set_inputs` and `Plant::step` allocate nothing, for 1, 3, 7 and 12 joints and every
//! integrator, and with the gyros on and sensor faults active: a counting global allocator
//! (`allocation-counter`) counts the allocations made by the test thread while the plant steps.
#![allow(clippy::unwrap_used)] // tests may unwrap

mod common;

use plant::{FaultKind, FaultSensor, Integrator, Plant, PlantConfig, PlantInputs};

/// Allocations made by this thread while `f` runs: the `allocation-counter` crate's counting
/// global allocator (per thread, so the test harness's own threads do not count).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

/// Every feed-forward kind and the friction feed-forward, with every sensor effect on.
fn configs(n: usize) -> Vec<PlantConfig> {
    let base = if n == 7 {
        PlantConfig::default()
    } else {
        common::custom_config(n)
    };
    let mut out = vec![];
    for integrator in [
        Integrator::VelocityVerlet,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
    ] {
        for feedforward in [
            plant::Feedforward::InverseDynamics,
            plant::Feedforward::Gravity,
            plant::Feedforward::None,
        ] {
            let mut c = PlantConfig {
                integrator,
                ..base.clone()
            };
            c.controller.feedforward = feedforward;
            out.push(c);
        }
    }
    // The gyros on with every effect, and a fault active on each of up to four links.
    let mut c = base.clone();
    c.gyro.enabled = true;
    c.faults = vec![plant::FaultConfig::default(); n];
    let kinds = [
        (FaultSensor::Gyro, FaultKind::NoiseBurst),
        (FaultSensor::Acc, FaultKind::Stuck),
        (FaultSensor::Gyro, FaultKind::BiasStep),
        (FaultSensor::Acc, FaultKind::Dropout),
    ];
    for (slot, (sensor, kind)) in c.faults.iter_mut().zip(kinds) {
        *slot = plant::FaultConfig {
            sensor,
            kind,
            time: 0.05,
            size: 3.0,
            duration: 0.2,
        };
    }
    out.push(c);
    out
}

#[test]
fn set_inputs_and_step_allocate_nothing() {
    // The counter sees an allocation (the check below can fail).
    assert!(allocations_during(|| drop(std::hint::black_box(vec![0.0_f64; 7]))) > 0);
    for n in [1, 3, 7, 12] {
        for cfg in configs(n) {
            let label = format!(
                "n = {n}, {:?}, {:?}, gyro {}",
                cfg.integrator, cfg.controller.feedforward, cfg.gyro.enabled
            );
            let q0 = cfg.initial_q.clone();
            let mut p = Plant::new(cfg).unwrap();
            // Inputs built outside the counted region (building them allocates).
            let inputs: Vec<PlantInputs> = (0..300)
                .map(|k| common::sine_inputs(&q0, f64::from(k) * 1e-3))
                .collect();
            p.set_inputs(&inputs[0]).unwrap();
            p.step(1e-3).unwrap();
            let count = allocations_during(|| {
                for u in &inputs {
                    p.set_inputs(u).unwrap();
                    p.step(1e-3).unwrap();
                }
                // A longer step (re-anchored rotations and temperature), steps that end
                // between internal steps (the pieces of `Plant::step`) and a refused one.
                p.step(0.02).unwrap();
                for h in [1.5e-4, 1e-13, 3.7e-4, 1.7e-3, 5e-5] {
                    p.step(h).unwrap();
                }
                assert!(p.step(-1e-3).is_err());
            });
            assert_eq!(count, 0, "{label}: {count} allocations");
            assert!(p.outputs().qd.amax() > 1e-3, "{label}: the arm moved");
        }
    }
}

/// A restored plant (postcard) steps without allocating from its first step on: its buffers
/// are rebuilt on deserialisation, not on first use.
#[test]
fn a_restored_plant_steps_without_allocating() {
    for n in [3, 12] {
        let cfg = common::custom_config(n);
        let q0 = cfg.initial_q.clone();
        let mut p = Plant::new(cfg).unwrap();
        p.set_inputs(&common::sine_inputs(&q0, 0.0)).unwrap();
        p.step(1e-3).unwrap();
        let bytes = postcard::to_allocvec(&p).unwrap();
        let mut restored: Plant = postcard::from_bytes(&bytes).unwrap();
        let u = common::sine_inputs(&q0, 1e-3);
        let count = allocations_during(|| {
            restored.set_inputs(&u).unwrap();
            restored.step(1e-3).unwrap();
        });
        assert_eq!(count, 0, "n = {n}");
        p.set_inputs(&u).unwrap();
        p.step(1e-3).unwrap();
        assert_eq!(p.outputs(), restored.outputs());
    }
}
