//! `FlexibleJointArm::do_step` allocates nothing (the FMI layer's contract), for the default
//! robot and for models of 3 and 12 joints, also with the gyros on and sensor faults active: a counting global allocator
//! (`allocation-counter`) counts the allocations made by the test thread while the model steps.
#![allow(clippy::unwrap_used)] // tests may unwrap

use fmi2::Model;
use plant_fmu::FlexibleJointArm;
use plant_fmu::variables::{Vars, fault_kind_type, fault_sensor_type, table, table_for};

/// Allocations made by this thread while `f` runs: the `allocation-counter` crate's counting
/// global allocator (per thread, so the test harness's own threads do not count).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

/// A custom chain of n joints from the presets' joints and links (Table I, then the Panda).
fn chain(n: usize) -> kinematics::Chain {
    let (t, p) = (
        kinematics::presets::table_one(),
        kinematics::presets::panda(),
    );
    kinematics::Chain {
        joints: t.joints.iter().chain(&p.joints).take(n).copied().collect(),
        links: t.links.iter().chain(&p.links).take(n).copied().collect(),
        rotor_inertia: t
            .rotor_inertia
            .iter()
            .chain(&p.rotor_inertia)
            .take(n)
            .copied()
            .collect(),
        gravity: t.gravity,
    }
}

#[test]
fn do_step_allocates_nothing() {
    assert!(allocations_during(|| drop(std::hint::black_box(vec![0.0_f64; 7]))) > 0);
    for n in [3, 7, 12] {
        let (interface, vars) = if n == 7 {
            table().clone()
        } else {
            table_for(n)
        };
        for faulty in [false, true] {
            let mut values = interface.start_values().clone();
            if faulty {
                // The gyros on, a gyro noise burst on link 1 and a stuck accelerometer on link n.
                values.set_boolean(vars.gyro_enabled, true);
                let (kind, sensor) = (fault_kind_type(), fault_sensor_type());
                values.set_integer(vars.fault_kind[0], kind.value_of("noise_burst").unwrap());
                values.set_integer(vars.fault_sensor[0], sensor.value_of("gyro").unwrap());
                values.set(vars.fault_size.at(0), 4.0);
                values.set(vars.fault_duration.at(0), 0.1);
                values.set(vars.fault_time.at(0), 0.02);
                values.set_integer(vars.fault_kind[n - 1], kind.value_of("stuck").unwrap());
                values.set(vars.fault_time.at(n - 1), 0.05);
            }
            // The placeholder table of another n starts at robot = "custom": a chain of n joints.
            let mut m = if n == 7 {
                FlexibleJointArm::default()
            } else {
                FlexibleJointArm::with_vars(vars.clone(), Some(chain(n)))
            };
            m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
            run(&mut m, &mut values, &vars, n);
            assert_eq!(values.get(vars.gyro[2].at(0)) != 0.0, faulty, "n = {n}");
        }
    }
}

fn run(m: &mut FlexibleJointArm, values: &mut fmi2::Values, vars: &Vars, n: usize) {
    m.do_step(values, 0.0, 1e-3, &mut fmi2::NoLog).unwrap();
    let count = allocations_during(|| {
        for k in 1..200 {
            values.set(vars.tau_ext.at(n - 1), 3.0 * (0.05 * f64::from(k)).sin());
            m.do_step(values, f64::from(k) * 1e-3, 1e-3, &mut fmi2::NoLog)
                .unwrap();
        }
    });
    assert_eq!(count, 0, "n = {n}: {count} allocations");
    assert!(
        values.get(vars.qd.at(n - 1)).abs() > 1e-6,
        "n = {n}: the arm moved"
    );
}
