//! The FMU takes any communication step a master sends (issue "Runs where users run it",
//! item 1): 0.37 ms and 1.7 ms steps, OMSimulator's ~1e-13 s remainder to the stop time, a
//! stop time that is no multiple of the step. Driven through `fmi2::Model` as a master would,
//! its outputs equal the pure plant's stepped the same way, and its motion that of the
//! whole-step run at the common times to the integrator's accuracy.
#![allow(clippy::unwrap_used)] // tests may unwrap

use fmi2::Model;
use plant::{Plant, PlantConfig, PlantInputs};
use plant_fmu::FlexibleJointArm;
use plant_fmu::variables::table;

/// External torques that move the arm (the controller holds home).
const TAU: [f64; 7] = [12.0, -20.0, 8.0, 10.0, -4.0, 3.0, -2.0];

/// The FMU and the pure plant both driven by `steps` (the master's time summed as OMSimulator
/// sums it); after every step their outputs are compared bit for bit. Returns the FMU's link
/// positions and times at the steps' ends.
fn drive(steps: &[f64]) -> Vec<(f64, [f64; 7])> {
    let (interface, h) = table();
    let mut values = interface.start_values().clone();
    for (i, t) in TAU.iter().enumerate() {
        values.set(h.tau_ext.at(i), *t);
    }
    let mut m = FlexibleJointArm::default();
    m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
    let mut direct = Plant::new(PlantConfig::default()).unwrap();
    let mut u = PlantInputs::at_rest(&direct.outputs().q);
    u.tau_ext.as_mut_slice().copy_from_slice(&TAU);
    let mut t = 0.0;
    let mut out = vec![];
    for &dt in steps {
        m.do_step(&mut values, t, dt, &mut fmi2::NoLog).unwrap();
        direct.set_inputs(&u).unwrap();
        direct.step(dt).unwrap();
        t += dt;
        let q: [f64; 7] = values.get_block(h.q);
        let q_meas: [f64; 7] = values.get_block(h.q_meas);
        assert_eq!(q.as_slice(), direct.outputs().q.as_slice(), "t = {t}");
        assert_eq!(q_meas.as_slice(), direct.outputs().q_meas.as_slice());
        for ax in 0..3 {
            for i in 0..7 {
                assert_eq!(values.get(h.acc[ax].at(i)), direct.outputs().acc[i][ax]);
            }
        }
        assert!(
            (direct.time() - t).abs() < 1e-12,
            "{} vs {t}",
            direct.time()
        );
        out.push((t, q));
    }
    out
}

/// 1 ms steps summed into the master's time until the stop time is less than a step away, then
/// the remainder (OMSimulator's last step: a rounding remainder of ~1e-13 s when the stop time
/// is a multiple of the step, a real one otherwise).
fn to_stop(h: f64, stop: f64) -> Vec<f64> {
    let mut steps = vec![];
    let mut t: f64 = 0.0;
    while stop - t > 0.5 * h {
        steps.push(h);
        t += h;
    }
    if stop - t > 0.0 {
        steps.push(stop - t);
    }
    steps
}

#[test]
fn any_step_through_the_fmi_layer() {
    let whole = drive(&vec![1e-3; 200]);
    // The 1 ms run's positions at its times (every 1 ms; the tiny steps put the other runs up
    // to 1e-11 s off them, which moves q by |q̇| 1e-11 s: nothing).
    let at = |t: f64| -> Option<&[f64; 7]> {
        let k = (t / 1e-3).round();
        ((k * 1e-3 - t).abs() < 1e-9 && k >= 1.0 && k as usize <= whole.len())
            .then(|| &whole[k as usize - 1].1)
    };
    let remainder = to_stop(1e-3, 0.1);
    let last = *remainder.last().unwrap();
    assert!(last < 1e-12 || (last - 1e-3).abs() < 1e-12, "{last:e}");
    let stop_between = to_stop(1e-3, 0.123_456_7);
    for (label, steps) in [
        ("0.37 ms", vec![0.37e-3; 540]),
        ("1.7 ms", vec![1.7e-3; 117]),
        ("1 ms, remainder to 0.1 s", remainder),
        ("1 ms, stop 0.1234567 s", stop_between),
        ("tiny steps", [1e-13, 0.37e-3, 1.1e-13, 1.63e-3].repeat(40)),
    ] {
        let run = drive(&steps);
        let mut worst = 0.0_f64;
        let mut common = 0;
        for (t, q) in &run {
            if let Some(qw) = at(*t) {
                common += 1;
                for i in 0..7 {
                    worst = worst.max((q[i] - qw[i]).abs());
                }
            }
        }
        // Same inputs (held constant), another split of the time: the differences are
        // velocity Verlet's local errors of the pieces (~3e-8 rad per internal step on the
        // ringing after the torque step; its global error against RK4 at 10 µs is ~5e-6 rad,
        // `plant/tests/any_step.rs`).
        println!("{label}: {common} common times, max |q − q_1ms| = {worst:.2e} rad");
        assert!(common >= 5, "{label}: {common}");
        assert!(worst < 2e-7, "{label}: {worst:e}");
    }
}

#[test]
fn a_refused_step_names_the_value() {
    let (interface, _) = table();
    let mut values = interface.start_values().clone();
    let mut m = FlexibleJointArm::default();
    m.initialize(&mut values, 0.0, &mut fmi2::NoLog).unwrap();
    let e = m
        .do_step(&mut values, 0.0, -1e-3, &mut fmi2::NoLog)
        .unwrap_err();
    assert!(e.message.contains("-0.001"), "{}", e.message);
    m.do_step(&mut values, 0.0, 0.37e-3, &mut fmi2::NoLog)
        .unwrap();
}
