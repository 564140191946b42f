//! The link gyroscopes and the sensor faults (issue 15): against the link angular velocity of
//! plain forward kinematics, the configured noise figures, and unfaulted runs of the same
//! plant.
//!
//! Run with `--nocapture` to see the measured noise figures.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-link indexing

mod common;

use common::{drive, multisine, std_dev};
use kinematics::{Workspace, forward_kinematics};
use nalgebra::Vector3;
use plant::{
    FaultConfig, FaultKind, FaultSensor, Integrator, Plant, PlantConfig, PlantError, PlantOutputs,
    STANDARD_GRAVITY,
};

const DEG: f64 = std::f64::consts::PI / 180.0;

/// `^SR_i ω_i` of every link, recomputed from the plant's (q, q̇) by plain forward kinematics
/// at the true sensor poses.
fn angular_rates(p: &Plant) -> Vec<Vector3<f64>> {
    let o = p.outputs();
    let mut ws = Workspace::for_chain(p.chain());
    forward_kinematics(p.chain(), &mut ws, &o.q, &o.qd, &o.qdd);
    (0..p.n())
        .map(|i| {
            p.truth().true_poses[i]
                .rotation()
                .inverse_transform_vector(&ws.link(i).omega)
        })
        .collect()
}

/// The default configuration (every effect on) with the gyro on, every gyro effect on.
fn with_gyro() -> PlantConfig {
    let mut c = PlantConfig::default();
    c.gyro.enabled = true;
    c
}

/// Every output of `a` and `b` but the ones `except` names is the same, bit for bit.
fn same_outputs_except(a: &PlantOutputs, b: &PlantOutputs, except: &[&str], what: &str) {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    let joint = [
        ("q_meas", &a.q_meas, &b.q_meas),
        ("theta_meas", &a.theta_meas, &b.theta_meas),
        ("tau_j_meas", &a.tau_j_meas, &b.tau_j_meas),
        ("q", &a.q, &b.q),
        ("qd", &a.qd, &b.qd),
        ("qdd", &a.qdd, &b.qdd),
        ("theta", &a.theta, &b.theta),
        ("tau_j", &a.tau_j, &b.tau_j),
        ("tau_m", &a.tau_m, &b.tau_m),
    ];
    for (name, x, y) in joint {
        assert_eq!(bits(x.as_slice()), bits(y.as_slice()), "{what}: {name}");
    }
    let links = [
        ("acc", &a.acc, &b.acc),
        ("acc_true", &a.acc_true, &b.acc_true),
        ("gyro", &a.gyro, &b.gyro),
        ("gyro_true", &a.gyro_true, &b.gyro_true),
    ];
    for (name, x, y) in links {
        for i in 0..x.len() {
            if except.contains(&format!("{name}[{i}]").as_str()) {
                continue;
            }
            assert_eq!(
                bits(x[i].as_slice()),
                bits(y[i].as_slice()),
                "{what}: {name}[{i}] at t = {}",
                a.time
            );
        }
    }
    assert_eq!(a.temperature.to_bits(), b.temperature.to_bits());
    assert_eq!(a.time.to_bits(), b.time.to_bits());
}

/// Steps `a` and `b` side by side along the default multi-sine (1 ms steps; with `odd`, a
/// 0.37 ms step every 50 so that later samples fall between internal steps), calling `each`
/// after every step.
fn lockstep(
    a: &mut Plant,
    b: &mut Plant,
    steps: usize,
    odd: bool,
    mut each: impl FnMut(&Plant, &Plant),
) {
    let traj = multisine();
    for k in 0..steps {
        let r = traj.reference(a.time()).unwrap();
        let u = common::inputs(&r);
        a.set_inputs(&u).unwrap();
        b.set_inputs(&u).unwrap();
        let h = if odd && k % 50 == 49 { 3.7e-4 } else { 1e-3 };
        a.step(h).unwrap();
        b.step(h).unwrap();
        each(a, b);
    }
}

/// Without a gyro the plant is what it always was; with one, every other output and the drawn
/// accelerometer values stay bit for bit the same (the gyro draws from streams of its own);
/// a fault list of `none` slots changes nothing either.
#[test]
fn the_gyro_and_empty_fault_slots_change_no_other_output() {
    let mut explicit = PlantConfig::default();
    explicit.gyro.enabled = false;
    assert_eq!(explicit, PlantConfig::default());
    for integrator in [Integrator::VelocityVerlet, Integrator::Rk4] {
        let base = PlantConfig {
            integrator,
            ..PlantConfig::default()
        };
        let mut plain = Plant::new(base.clone()).unwrap();
        let mut gyro = Plant::new(PlantConfig {
            gyro: with_gyro().gyro,
            ..base.clone()
        })
        .unwrap();
        let mut slots = Plant::new(PlantConfig {
            faults: vec![FaultConfig::default(); 7],
            ..base.clone()
        })
        .unwrap();
        assert_eq!(plain.truth().bias, gyro.truth().bias);
        assert_eq!(plain.truth().offset_drift, gyro.truth().offset_drift);
        let traj = multisine();
        let mut moved = 0.0_f64;
        for k in 0..600 {
            let u = common::inputs(&traj.reference(plain.time()).unwrap());
            let h = if k % 7 == 3 { 3.7e-4 } else { 1e-3 };
            for p in [&mut plain, &mut gyro, &mut slots] {
                p.set_inputs(&u).unwrap();
                p.step(h).unwrap();
            }
            let except: Vec<String> = (0..7)
                .flat_map(|i| [format!("gyro[{i}]"), format!("gyro_true[{i}]")])
                .collect();
            let except: Vec<&str> = except.iter().map(String::as_str).collect();
            same_outputs_except(plain.outputs(), gyro.outputs(), &except, "gyro on");
            same_outputs_except(plain.outputs(), slots.outputs(), &[], "none slots");
            for i in 0..7 {
                assert_eq!(plain.outputs().gyro[i], Vector3::zeros());
                assert_eq!(plain.outputs().gyro_true[i], Vector3::zeros());
                moved = moved.max(gyro.outputs().gyro[i].amax());
            }
        }
        assert!(moved > 0.05, "the gyros saw the motion: {moved}");
    }
}

/// With every effect off the gyro reads the link's angular velocity in the sensor axes,
/// `^SR_i ω_i`, as plain forward kinematics computes it from the plant's (q, q̇): on the
/// Table I arm along the multi-sine and on custom arms of 1, 3 and 12 joints, with every
/// integrator; and between internal steps `gyro_true` is the truth at the step's end.
#[test]
fn an_ideal_gyro_reads_the_link_angular_velocity() {
    for integrator in [
        Integrator::VelocityVerlet,
        Integrator::SymplecticEuler,
        Integrator::Rk4,
    ] {
        let mut c = PlantConfig::default().ideal_sensors();
        c.gyro.enabled = true;
        c.integrator = integrator;
        let mut p = Plant::new(c).unwrap();
        let (mut worst, mut signal) = (0.0_f64, 0.0_f64);
        drive(&mut p, &multisine(), 1e-3, 1500, |p, _| {
            let expected = angular_rates(p);
            for i in 0..7 {
                worst = worst.max((p.outputs().gyro[i] - expected[i]).amax());
                worst = worst.max((p.outputs().gyro_true[i] - expected[i]).amax());
                signal = signal.max(expected[i].amax());
            }
        });
        println!("{integrator:?}: max |gyro − ^SR ω| = {worst:.2e} rad/s (signal {signal:.2})");
        assert!(worst <= 1e-9, "{integrator:?}: {worst:e}");
        assert!(signal > 0.3, "{signal}");
    }
    for n in [1, 3, 12] {
        let mut c = common::custom_config(n).ideal_sensors();
        c.gyro.enabled = true;
        let q0 = c.initial_q.clone();
        let mut p = Plant::new(c).unwrap();
        let (mut worst, mut between, mut signal) = (0.0_f64, 0.0_f64, 0.0_f64);
        let mut ticks = 0;
        for k in 0..400 {
            p.set_inputs(&common::sine_inputs(&q0, p.time())).unwrap();
            // From the 0.37 ms step on the steps end between internal steps: the reading holds
            // its last tick, the truth is the step's end; 0.63 ms later they are back on the
            // grid.
            let h = match k % 100 {
                50 => 3.7e-4,
                51 => 6.3e-4,
                _ => 1e-3,
            };
            p.step(h).unwrap();
            let expected = angular_rates(&p);
            let o = p.outputs();
            let on_tick = ((o.time / 1e-4).round() * 1e-4 - o.time).abs() < 1e-12;
            ticks += usize::from(on_tick);
            for i in 0..n {
                between = between.max((o.gyro_true[i] - expected[i]).amax());
                if on_tick {
                    worst = worst.max((o.gyro[i] - expected[i]).amax());
                }
                signal = signal.max(expected[i].amax());
            }
        }
        assert!(worst <= 1e-9, "n = {n}: {worst:e}");
        assert!(between <= 1e-9, "n = {n}: {between:e}");
        assert!(ticks > 50 && ticks < 400, "{ticks}");
        assert!(signal > 0.05, "n = {n}: {signal}");
    }
}

/// The still arm's gyro noise has the configured density: σ = N √(f_s/2) per internal sample
/// unfiltered, N √(ENBW) after the 2nd-order Butterworth (ENBW = (π/4)/sin(π/4) f_c), within
/// 10 %; the same seed gives the same readings, another seed others.
#[test]
fn gyro_noise_matches_its_density_and_is_seeded() {
    let density = PlantConfig::default().gyro.noise_density;
    assert!((density[0] - 0.014 * DEG).abs() < 1e-15);
    for filter in [false, true] {
        let mut c = PlantConfig::default().ideal_sensors();
        c.gyro.enabled = true;
        c.gyro.noise = true;
        c.gyro.filter = filter;
        let mut p = Plant::new(c.clone()).unwrap();
        let mut samples: [Vec<f64>; 3] = Default::default();
        for _ in 0..2000 {
            p.step(1e-3).unwrap();
            let o = p.outputs();
            for i in 0..7 {
                for ax in 0..3 {
                    samples[ax].push(o.gyro[i][ax] - o.gyro_true[i][ax]);
                }
            }
        }
        assert!(p.outputs().qd.amax() < 1e-6, "the arm is still");
        let fc = c.gyro.cutoff_hz;
        let enbw = std::f64::consts::FRAC_PI_4 / std::f64::consts::FRAC_PI_4.sin() * fc;
        for ax in 0..3 {
            let expected = if filter {
                density[ax] * enbw.sqrt()
            } else {
                density[ax] * (0.5 / c.internal_step).sqrt()
            };
            let sd = std_dev(&samples[ax]);
            println!(
                "gyro noise, filter={filter}, axis {ax}: σ = {sd:.4e} rad/s, configured {expected:.4e} ({:+.1} %)",
                100.0 * (sd / expected - 1.0)
            );
            assert!((sd / expected - 1.0).abs() < 0.1, "{sd} vs {expected}");
        }
    }
    let run = |seed: u64| {
        let mut p = Plant::new(PlantConfig {
            seed,
            ..with_gyro()
        })
        .unwrap();
        let mut out = vec![];
        drive(&mut p, &multisine(), 1e-3, 200, |p, _| {
            out.extend(p.outputs().gyro.iter().flat_map(|v| v.iter().copied()));
        });
        (out, p.truth().gyro_bias.clone())
    };
    let (a, bias_a) = run(7);
    let (b, bias_b) = run(7);
    let (c, bias_c) = run(8);
    assert_eq!(a, b);
    assert_eq!(bias_a, bias_b);
    assert_ne!(a, c);
    assert_ne!(bias_a, bias_c);
}

/// Zero-rate offset and its temperature drift: `gyro − ^SR ω = b + δ (T − 25)` with the drawn
/// values within the data-sheet bounds (|b| ≤ 1 °/s, |δ| = 0.015 °/s/K).
#[test]
fn gyro_offset_and_temperature_drift() {
    let mut c = PlantConfig::default().ideal_sensors();
    c.gyro.enabled = true;
    (c.gyro.bias_enabled, c.gyro.temperature_effects) = (true, true);
    c.temperature.varying = true;
    let mut p = Plant::new(c).unwrap();
    let truth = p.truth().clone();
    for i in 0..7 {
        for ax in 0..3 {
            assert!(truth.gyro_bias[i][ax].abs() <= DEG);
            assert!((truth.gyro_offset_drift[i][ax].abs() - 0.015 * DEG).abs() < 1e-15);
        }
    }
    assert!(truth.gyro_bias.iter().any(|b| b.amax() > 0.3 * DEG));
    drive(&mut p, &multisine(), 1e-3, 3300, |p, _| {
        let o = p.outputs();
        let dt = 25.0 * (o.time / 2.0).sin(); // paper eq. 11 about 25 °C
        for i in 0..7 {
            let expected = o.gyro_true[i] + truth.gyro_bias[i] + truth.gyro_offset_drift[i] * dt;
            assert!((o.gyro[i] - expected).amax() < 1e-12, "t = {}", o.time);
        }
    });
}

/// The bias random walk: after t seconds its spread over sensors, axes and seeds is
/// `K √t` (K = `bias_random_walk`), within 15 %, and it starts at 0.
#[test]
fn gyro_bias_walks_at_its_rate() {
    let k = PlantConfig::default().gyro.bias_random_walk;
    // 2 °/h bias instability as the random walk whose Allan deviation reaches it at 100 s.
    assert!((k * (100.0_f64 / 3.0).sqrt() - 2.0 / 3600.0 * DEG).abs() < 1e-12 * DEG);
    let mut values = vec![];
    for seed in 0..20 {
        let mut c = PlantConfig::default().ideal_sensors();
        c.seed = seed;
        c.gyro.enabled = true;
        c.gyro.random_walk = true;
        let mut p = Plant::new(c).unwrap();
        assert!(p.outputs().gyro.iter().all(|g| g.amax() == 0.0));
        p.step(1.0).unwrap();
        let o = p.outputs();
        for i in 0..7 {
            values.extend((o.gyro[i] - o.gyro_true[i]).iter().copied());
        }
    }
    let rms = (values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64).sqrt();
    println!("bias walk after 1 s: rms {rms:.3e} rad/s, K √t = {k:.3e}");
    assert!((rms / k - 1.0).abs() < 0.15, "{rms} vs {k}");
}

#[test]
fn gyro_saturates_at_its_range() {
    let mut c = PlantConfig::default().ideal_sensors();
    c.gyro.enabled = true;
    c.gyro.saturation = true;
    c.gyro.range = 0.05;
    let mut p = Plant::new(c).unwrap();
    let mut clipped = 0;
    drive(&mut p, &multisine(), 1e-3, 1000, |p, _| {
        let o = p.outputs();
        for i in 0..7 {
            for ax in 0..3 {
                let t = o.gyro_true[i][ax];
                assert_eq!(o.gyro[i][ax], t.clamp(-0.05, 0.05));
                clipped += usize::from(t.abs() > 0.05);
            }
        }
    });
    assert!(clipped > 100, "{clipped}");
    assert!((PlantConfig::default().gyro.range - 2000.0 * DEG).abs() < 1e-12);
}

/// A plant with a fault on link 3's `sensor` of `kind` at 0.20005 s (between internal steps)
/// of `size` and a duration of 0.1 s, on the default configuration with the gyro.
fn faulted(base: &PlantConfig, sensor: FaultSensor, kind: FaultKind, size: f64) -> Plant {
    let mut faults = vec![FaultConfig::default(); 7];
    faults[2] = FaultConfig {
        sensor,
        kind,
        time: 0.20005,
        size,
        duration: 0.1,
    };
    Plant::new(PlantConfig {
        faults,
        ..base.clone()
    })
    .unwrap()
}

/// The reading of `sensor` on link `i`.
fn reading(o: &PlantOutputs, sensor: FaultSensor, i: usize) -> Vector3<f64> {
    match sensor {
        FaultSensor::Acc => o.acc[i],
        FaultSensor::Gyro => o.gyro[i],
    }
}

fn name(sensor: FaultSensor) -> &'static str {
    match sensor {
        FaultSensor::Acc => "acc",
        FaultSensor::Gyro => "gyro",
    }
}

/// A bias step adds exactly `size` (m/s² on the accelerometer, rad/s on the gyro) to every
/// reading from its time on, and nothing before; nothing else changes.
#[test]
fn a_bias_step_adds_its_size_from_its_time_on() {
    for (sensor, size) in [(FaultSensor::Acc, 0.7), (FaultSensor::Gyro, -0.05)] {
        let mut clean = Plant::new(with_gyro()).unwrap();
        let mut bad = faulted(&with_gyro(), sensor, FaultKind::BiasStep, size);
        let mut after = 0;
        lockstep(&mut clean, &mut bad, 500, true, |clean, bad| {
            let (a, b) = (clean.outputs(), bad.outputs());
            let except = format!("{}[2]", name(sensor));
            same_outputs_except(a, b, &[&except], "bias step");
            let d = reading(b, sensor, 2) - reading(a, sensor, 2);
            if a.time >= 0.20005 {
                after += 1;
                assert!((d.add_scalar(-size)).amax() < 1e-12, "t = {}: {d}", a.time);
            } else {
                assert_eq!(d, Vector3::zeros(), "t = {}", a.time);
            }
        });
        assert!(after > 250);
    }
}

/// A stuck sensor holds the sample of the last internal step at or before its time (here the
/// one at 0.2 s, a communication point) from then on; nothing else changes.
#[test]
fn a_stuck_sensor_holds_its_last_value() {
    for sensor in [FaultSensor::Acc, FaultSensor::Gyro] {
        let mut clean = Plant::new(with_gyro()).unwrap();
        let mut bad = faulted(&with_gyro(), sensor, FaultKind::Stuck, 0.0);
        let mut held = None;
        let mut changed = 0.0_f64;
        lockstep(&mut clean, &mut bad, 500, false, |clean, bad| {
            let (a, b) = (clean.outputs(), bad.outputs());
            let except = format!("{}[2]", name(sensor));
            same_outputs_except(a, b, &[&except], "stuck");
            if (a.time - 0.2).abs() < 1e-9 {
                held = Some(reading(a, sensor, 2));
            }
            match held {
                Some(h) if a.time >= 0.2 - 1e-9 => {
                    assert_eq!(reading(b, sensor, 2), h, "t = {}", a.time);
                    changed = changed.max((reading(a, sensor, 2) - h).amax());
                }
                _ => assert_eq!(reading(a, sensor, 2), reading(b, sensor, 2)),
            }
        });
        assert!(held.is_some());
        assert!(changed > 1e-2, "the unfaulted reading moved on: {changed}");
    }
}

/// A dropout gives NaN from its time on; every other output stays as it was (finite).
#[test]
fn a_dropout_gives_nan_from_its_time_on() {
    for sensor in [FaultSensor::Acc, FaultSensor::Gyro] {
        let mut clean = Plant::new(with_gyro()).unwrap();
        let mut bad = faulted(&with_gyro(), sensor, FaultKind::Dropout, 0.0);
        lockstep(&mut clean, &mut bad, 400, true, |clean, bad| {
            let (a, b) = (clean.outputs(), bad.outputs());
            let except = format!("{}[2]", name(sensor));
            same_outputs_except(a, b, &[&except], "dropout");
            let r = reading(b, sensor, 2);
            if a.time >= 0.20005 {
                assert!(r.iter().all(|x| x.is_nan()), "t = {}", a.time);
            } else {
                assert_eq!(r, reading(a, sensor, 2));
            }
            for i in 0..7 {
                assert!(b.q_meas[i].is_finite() && b.acc_true[i].amax().is_finite());
                if i != 2 {
                    assert!(b.acc[i].amax().is_finite() && b.gyro[i].amax().is_finite());
                }
            }
        });
    }
}

/// A noise burst multiplies the sensor's white noise by `size` on the internal steps in
/// `[time, time + duration)` and leaves it alone before and after (filters off, so that the
/// noise of each reading is that of its own internal step).
#[test]
fn a_noise_burst_scales_the_noise_within_its_window() {
    for sensor in [FaultSensor::Acc, FaultSensor::Gyro] {
        let mut base = PlantConfig::default().ideal_sensors();
        base.gyro.enabled = true;
        (base.accelerometer.noise, base.gyro.noise) = (true, true);
        let mut silent = base.clone();
        (silent.accelerometer.noise, silent.gyro.noise) = (false, false);
        let mut noisy = Plant::new(base.clone()).unwrap();
        let mut bad = faulted(&base, sensor, FaultKind::NoiseBurst, 5.0);
        let mut quiet = Plant::new(silent).unwrap();
        let traj = multisine();
        let (mut inside, mut outside) = (0, 0);
        for _ in 0..450 {
            let u = common::inputs(&traj.reference(noisy.time()).unwrap());
            for p in [&mut noisy, &mut bad, &mut quiet] {
                p.set_inputs(&u).unwrap();
                p.step(1e-3).unwrap();
            }
            let (a, b, q) = (noisy.outputs(), bad.outputs(), quiet.outputs());
            let except = format!("{}[2]", name(sensor));
            same_outputs_except(a, b, &[&except], "noise burst");
            let (na, nb) = (
                reading(a, sensor, 2) - reading(q, sensor, 2),
                reading(b, sensor, 2) - reading(q, sensor, 2),
            );
            if a.time >= 0.20005 && a.time < 0.30005 {
                inside += 1;
                assert!(
                    (nb - na * 5.0).amax() < 1e-9 * (1.0 + na.amax()),
                    "t = {}",
                    a.time
                );
            } else {
                outside += 1;
                assert_eq!(nb, na, "t = {}", a.time);
            }
        }
        assert_eq!(inside, 100);
        assert!(outside > 300);
    }
}

/// Faults are checked with the parameter's name: a time or duration below 0, a size not
/// finite, a burst's negative factor, a gyro fault without a gyro, a fault list without one
/// slot per link; and the gyro's own figures.
#[test]
fn bad_faults_and_gyro_figures_are_refused_by_name() {
    let fault = |i: usize, f: FaultConfig, gyro: bool| {
        let mut faults = vec![FaultConfig::default(); 7];
        faults[i] = f;
        let mut c = PlantConfig {
            faults,
            ..PlantConfig::default()
        };
        c.gyro.enabled = gyro;
        c.validate().unwrap_err().to_string()
    };
    let bias = |time, size, duration| FaultConfig {
        sensor: FaultSensor::Acc,
        kind: FaultKind::BiasStep,
        time,
        size,
        duration,
    };
    let e = fault(2, bias(-1.0, 1.0, 0.0), false);
    assert_eq!(
        e,
        "invalid plant parameter `faults[2].time` = -1: must be finite and >= 0"
    );
    let e = fault(0, bias(1.0, f64::NAN, 0.0), false);
    assert!(e.contains("`faults[0].size` = NaN: must be finite"), "{e}");
    let e = fault(6, bias(1.0, 1.0, -0.5), false);
    assert!(e.contains("`faults[6].duration` = -0.5"), "{e}");
    let burst = FaultConfig {
        kind: FaultKind::NoiseBurst,
        ..bias(1.0, -2.0, 0.1)
    };
    let e = fault(3, burst, false);
    assert!(
        e.contains("`faults[3].size` = -2: must be >= 0 for a noise burst"),
        "{e}"
    );
    let on_gyro = FaultConfig {
        sensor: FaultSensor::Gyro,
        ..bias(1.0, 1.0, 0.0)
    };
    let e = fault(1, on_gyro, false);
    assert!(
        e.contains("`faults[1].sensor`") && e.contains("gyro.enabled"),
        "{e}"
    );
    fault_ok(1, on_gyro);
    let c = PlantConfig {
        faults: vec![FaultConfig::default(); 3],
        ..PlantConfig::default()
    };
    assert_eq!(
        c.validate().unwrap_err(),
        PlantError::WrongLength {
            parameter: "faults".into(),
            len: 3,
            n: 7
        }
    );
    let gyro = |f: &dyn Fn(&mut PlantConfig)| {
        let mut c = with_gyro();
        f(&mut c);
        c.validate().unwrap_err().to_string()
    };
    let e = gyro(&|c| c.gyro.noise_density[1] = -1e-4);
    assert!(e.contains("`gyro.noise_density[1]`"), "{e}");
    let e = gyro(&|c| c.gyro.cutoff_hz = 6000.0);
    assert!(
        e.contains("`gyro.cutoff_hz` = 6000: must be below the Nyquist"),
        "{e}"
    );
    let e = gyro(&|c| c.gyro.range = 0.0);
    assert!(e.contains("`gyro.range` = 0"), "{e}");
    let e = gyro(&|c| c.gyro.bias_random_walk = f64::INFINITY);
    assert!(e.contains("`gyro.bias_random_walk`"), "{e}");
    let e = serde_json::from_str::<PlantConfig>(r#"{"gyro": {"enable": true}}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown field `enable`"), "{e}");
    let e = serde_json::from_str::<PlantConfig>(r#"{"faults": [{"kind": "stuk"}]}"#)
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown variant `stuk`"), "{e}");
}

fn fault_ok(i: usize, f: FaultConfig) {
    let mut faults = vec![FaultConfig::default(); 7];
    faults[i] = f;
    let c = PlantConfig {
        faults,
        ..with_gyro()
    };
    c.validate().unwrap();
}

/// The accelerometer's bias-step size is in m/s² whatever the sensor's internal unit (volts,
/// g): a step of one standard g reads as 9.80665 m/s² more.
#[test]
fn an_accelerometer_bias_step_is_in_metres_per_second_squared() {
    let base = PlantConfig::default().ideal_sensors();
    let mut clean = Plant::new(base.clone()).unwrap();
    let mut bad = faulted(
        &base,
        FaultSensor::Acc,
        FaultKind::BiasStep,
        STANDARD_GRAVITY,
    );
    clean.step(0.3).unwrap();
    bad.step(0.3).unwrap();
    let d = bad.outputs().acc[2] - clean.outputs().acc[2];
    assert!((d.add_scalar(-STANDARD_GRAVITY)).amax() < 1e-12, "{d}");
}

/// A plant with gyros and an active fault saved mid-run (postcard and JSON) continues bit for
/// bit: the gyro filters, the bias walk and the two new random streams are part of the state.
#[test]
fn a_saved_plant_with_gyros_and_faults_continues_identically() {
    let mut p = faulted(&with_gyro(), FaultSensor::Gyro, FaultKind::NoiseBurst, 3.0);
    let traj = multisine();
    drive(&mut p, &traj, 1e-3, 230, |_, _| {});
    let mut from_postcard: Plant =
        postcard::from_bytes(&postcard::to_allocvec(&p).unwrap()).unwrap();
    let mut from_json: Plant = serde_json::from_str(&serde_json::to_string(&p).unwrap()).unwrap();
    for _ in 0..100 {
        let u = common::inputs(&traj.reference(p.time()).unwrap());
        for q in [&mut p, &mut from_postcard, &mut from_json] {
            q.set_inputs(&u).unwrap();
            q.step(1e-3).unwrap();
        }
        same_outputs_except(p.outputs(), from_postcard.outputs(), &[], "postcard");
        same_outputs_except(p.outputs(), from_json.outputs(), &[], "json");
    }
}
