//! Sensor models against independently derived expectations.
//!
//! Run with `--nocapture` to see the measured figures quoted in the crate docs.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{drive, multisine, std_dev};
use kinematics::{Workspace, forward_kinematics, specific_force};
use plant::{Damping, Plant, PlantConfig, STANDARD_GRAVITY};

const LSB: f64 = std::f64::consts::TAU / 65536.0;

/// Specific force at the true poses recomputed from the plant's (q, q̇, q̈) by plain forward
/// kinematics (the plant itself reads it from the ABA's workspace).
fn specific_forces(p: &Plant) -> [nalgebra::Vector3<f64>; 7] {
    let o = p.outputs();
    let mut ws = Workspace::new(7);
    forward_kinematics(p.chain(), &mut ws, &o.q, &o.qd, &o.qdd);
    std::array::from_fn(|i| specific_force(p.chain(), &ws, i, &p.truth().true_poses[i]))
}

#[test]
fn accelerometer_without_effects_reads_the_specific_force_at_the_true_pose() {
    let mut p = Plant::new(PlantConfig::default().ideal_sensors()).unwrap();
    let traj = multisine();
    let mut max_err = 0.0_f64;
    let mut max_signal = 0.0_f64;
    let mut max_nominal_gap = 0.0_f64;
    drive(&mut p, &traj, 1e-3, 2000, |p, _| {
        let f = specific_forces(p);
        let o = p.outputs();
        let mut ws = Workspace::new(7);
        forward_kinematics(p.chain(), &mut ws, &o.q, &o.qd, &o.qdd);
        for i in 0..7 {
            max_err = max_err.max((o.acc[i] - f[i]).amax());
            max_signal = max_signal.max(f[i].amax());
            let nominal = specific_force(p.chain(), &ws, i, &p.truth().nominal_poses[i]);
            max_nominal_gap = max_nominal_gap.max((o.acc[i] - nominal).amax());
        }
    });
    println!(
        "ideal accelerometer: max |acc − a_S(true pose)| = {max_err:.2e} m/s² (signal up to {max_signal:.2} m/s²)"
    );
    println!("  and max |acc − a_S(nominal pose)| = {max_nominal_gap:.3} m/s² (the misplacement)");
    // Not bit-exact: velocity Verlet evaluates the rates (and so the sensors) at the predicted
    // velocity v + h a, O(h²) from the final one (measured 5e-6 m/s², 1e-4 of the noise floor).
    assert!(max_err < 2e-5, "{max_err}");
    // The true pose is measurably off the nominal one (a few degrees of 9.81 m/s²).
    assert!(max_nominal_gap > 0.1, "{max_nominal_gap}");
}

/// The analogue 2nd-order Butterworth `ÿ + √2 ω_c ẏ + ω_c² y = ω_c² x`, integrated by RK4 on
/// ten sub-steps per sample with the input interpolated linearly: an independent reference
/// for the plant's bilinear-transform filter.
struct AnalogueButterworth {
    y: f64,
    yd: f64,
}

impl AnalogueButterworth {
    fn step(&mut self, x0: f64, x1: f64, h: f64) -> f64 {
        let wc = std::f64::consts::TAU * 300.0;
        let f =
            |y: f64, yd: f64, x: f64| (yd, wc * wc * (x - y) - std::f64::consts::SQRT_2 * wc * yd);
        let n = 10;
        let dt = h / f64::from(n);
        for k in 0..n {
            let xa = x0 + (x1 - x0) * f64::from(k) / f64::from(n);
            let xm = x0 + (x1 - x0) * (f64::from(k) + 0.5) / f64::from(n);
            let xb = x0 + (x1 - x0) * f64::from(k + 1) / f64::from(n);
            let (y, yd) = (self.y, self.yd);
            let k1 = f(y, yd, xa);
            let k2 = f(y + 0.5 * dt * k1.0, yd + 0.5 * dt * k1.1, xm);
            let k3 = f(y + 0.5 * dt * k2.0, yd + 0.5 * dt * k2.1, xm);
            let k4 = f(y + dt * k3.0, yd + dt * k3.1, xb);
            self.y += dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            self.yd += dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
        self.y
    }
}

#[test]
fn accelerometer_low_pass_matches_an_analogue_300_hz_butterworth() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.accelerometer.filter = true;
    let mut p = Plant::new(cfg).unwrap();
    let traj = multisine();
    // Communication step = internal step: the truth is seen at every filter update.
    let h = p.config().internal_step;
    let start = p.outputs().acc_true.clone();
    let mut analogue: Vec<AnalogueButterworth> = (0..21)
        .map(|k| AnalogueButterworth {
            y: start[k / 3][k % 3],
            yd: 0.0,
        })
        .collect();
    let mut prev = start;
    let (mut effect, mut mismatch) = (0.0_f64, 0.0_f64);
    drive(&mut p, &traj, h, 10_000, |p, _| {
        let o = p.outputs();
        for k in 0..21 {
            let (i, ax) = (k / 3, k % 3);
            let y = analogue[k].step(prev[i][ax], o.acc_true[i][ax], h);
            effect = effect.max((o.acc[i][ax] - o.acc_true[i][ax]).abs());
            mismatch = mismatch.max((o.acc[i][ax] - y).abs());
        }
        prev = o.acc_true.clone();
    });
    println!(
        "filtered accelerometer over 1 s: max |acc − a_S| = {effect:.3e} m/s² (what the filter \
         removes), max |acc − analogue Butterworth(a_S)| = {mismatch:.3e} m/s²"
    );
    assert!(effect > 1e-2, "the filter must have an effect: {effect}");
    assert!(mismatch < 0.1 * effect, "{mismatch} vs {effect}");
}

#[test]
fn bias_and_temperature_follow_the_data_sheet_model() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    let a = &mut cfg.accelerometer;
    (a.temperature_effects, a.bias_enabled) = (true, true);
    cfg.temperature.varying = true;
    let mut p = Plant::new(cfg).unwrap();
    let truth = p.truth().clone();
    // Data-sheet figures: offset drift ±1 mg/°C, bias within ±3 mg (configured default).
    for i in 0..7 {
        for ax in 0..3 {
            assert!((truth.offset_drift[i][ax].abs() - 1e-3 * STANDARD_GRAVITY).abs() < 1e-15);
            assert!(truth.bias[i][ax].abs() <= 3e-3 * STANDARD_GRAVITY);
        }
    }
    let traj = multisine();
    let mut seen_temps = (f64::MAX, f64::MIN);
    // 3.3 s covers T from 25 °C through its peak 50 °C (t = π s).
    drive(&mut p, &traj, 1e-3, 3300, |p, _| {
        let o = p.outputs();
        let temp = 25.0 + 25.0 * (o.time / 2.0).sin(); // paper eq. 11
        assert!((o.temperature - temp).abs() < 1e-12);
        seen_temps = (seen_temps.0.min(temp), seen_temps.1.max(temp));
        let dt = temp - 25.0;
        for i in 0..7 {
            let expected =
                o.acc_true[i] * (1.0 + 1e-4 * dt) + truth.bias[i] + truth.offset_drift[i] * dt;
            assert!(
                (o.acc[i] - expected).amax() < 1e-10,
                "t={} link {}",
                o.time,
                i + 1
            );
        }
    });
    assert!(seen_temps.1 > 49.9, "{seen_temps:?}");
}

#[test]
fn accelerometer_saturates_at_its_range() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.accelerometer.saturation = true;
    cfg.accelerometer.range_g = 0.5;
    let p = Plant::new(cfg).unwrap();
    let o = p.outputs();
    let limit = 0.5 * STANDARD_GRAVITY;
    let mut clipped = 0;
    for i in 0..7 {
        for ax in 0..3 {
            let t = o.acc_true[i][ax];
            assert!((o.acc[i][ax] - t.clamp(-limit, limit)).abs() < 1e-12);
            clipped += usize::from(t.abs() > limit);
        }
    }
    assert!(
        clipped >= 7,
        "gravity (1 g) must exceed a 0.5 g range on most sensors"
    );
}

#[test]
fn measured_link_position_equals_q_to_the_quantisation_step() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.encoder.quantization = true;
    cfg.joint.damping = Damping::Explicit { d: vec![0.0; 7] };
    let mut p = Plant::new(cfg.clone()).unwrap();
    let traj = multisine();
    let mut max_err = 0.0_f64;
    drive(&mut p, &traj, 1e-3, 1500, |p, _| {
        let o = p.outputs();
        max_err = max_err.max((&o.q_meas - &o.q).amax());
    });
    println!(
        "q_meas − q, filter and damping off: {:.3} LSB",
        max_err / LSB
    );
    assert!(max_err <= 0.5 * LSB * (1.0 + 1e-9), "{} LSB", max_err / LSB);

    // How far the encoder filter and the joint damping move it (reported, bounded loosely).
    for (filter, damping) in [(true, false), (false, true), (true, true)] {
        let mut c = cfg.clone();
        c.encoder.filter = filter;
        if damping {
            c.joint.damping = PlantConfig::default().joint.damping;
        }
        let mut p = Plant::new(c).unwrap();
        let (mut max_err, mut max_lag_bound) = (0.0_f64, 0.0_f64);
        drive(&mut p, &traj, 1e-3, 1500, |p, _| {
            let o = p.outputs();
            max_err = max_err.max((&o.q_meas - &o.q).amax());
            // First-order lag 1/ω_c times the motor speed.
            max_lag_bound = max_lag_bound.max(o.theta_dot.amax() / (std::f64::consts::TAU * 300.0));
        });
        println!(
            "q_meas − q with filter={filter} damping={damping}: max {max_err:.3e} rad ({:.1} LSB); \
             filter lag bound {max_lag_bound:.3e} rad",
            max_err / LSB
        );
        assert!(max_err < 5e-3, "{max_err}");
    }
}

/// Runs two plants that differ only in the noise switches and returns the per-sample
/// differences of (θ_meas, τ_J,meas, q_meas, acc x, acc y, acc z) over all joints / links.
fn noise_samples(filter: bool) -> [Vec<f64>; 6] {
    let mut noisy = PlantConfig::default().ideal_sensors();
    noisy.encoder.noise = true;
    noisy.torque_sensor.noise = true;
    noisy.accelerometer.noise = true;
    noisy.encoder.filter = filter;
    noisy.accelerometer.filter = filter;
    let mut clean = noisy.clone();
    clean.encoder.noise = false;
    clean.torque_sensor.noise = false;
    clean.accelerometer.noise = false;
    let mut a = Plant::new(noisy).unwrap();
    let mut b = Plant::new(clean).unwrap();
    let traj = multisine();
    let mut out: [Vec<f64>; 6] = Default::default();
    for _ in 0..1500 {
        let r = traj.reference(a.time()).unwrap();
        let u = common::inputs(&r);
        a.set_inputs(&u).unwrap();
        b.set_inputs(&u).unwrap();
        a.step(1e-3).unwrap();
        b.step(1e-3).unwrap();
        let (oa, ob) = (a.outputs(), b.outputs());
        // Sensor noise does not feed back into the dynamics: the trajectories are identical.
        assert_eq!(oa.q, ob.q);
        for j in 0..7 {
            out[0].push(oa.theta_meas[j] - ob.theta_meas[j]);
            out[1].push(oa.tau_j_meas[j] - ob.tau_j_meas[j]);
            out[2].push(oa.q_meas[j] - ob.q_meas[j]);
            for ax in 0..3 {
                out[3 + ax].push(oa.acc[j][ax] - ob.acc[j][ax]);
            }
        }
    }
    out
}

#[test]
fn noise_levels_match_configuration_within_ten_percent() {
    let c = PlantConfig::default();
    let k = c.joint.stiffness[0];
    let sigma_theta = 3.0 * LSB;
    let sigma_tau = c.torque_sensor.sigma;
    let density = c.accelerometer.noise_density;
    for filter in [false, true] {
        let s = noise_samples(filter);
        // Encoder noise is added after its filter, so σ is 3 LSB either way.
        let expected_acc = density.map(|n| {
            if filter {
                // Noise bandwidth of a 2nd-order Butterworth: (π/4)/sin(π/4) · f_c.
                let enbw = std::f64::consts::FRAC_PI_4 / std::f64::consts::FRAC_PI_4.sin() * 300.0;
                n * enbw.sqrt() * STANDARD_GRAVITY
            } else {
                // White noise of one-sided density N sampled at f_s = 10 kHz: σ = N √(f_s/2).
                n * (0.5e4_f64).sqrt() * STANDARD_GRAVITY
            }
        });
        let expected = [
            sigma_theta,
            sigma_tau,
            (sigma_theta.powi(2) + (sigma_tau / k).powi(2)).sqrt(),
            expected_acc[0],
            expected_acc[1],
            expected_acc[2],
        ];
        let names = [
            "theta_meas",
            "tau_j_meas",
            "q_meas",
            "acc x",
            "acc y",
            "acc z",
        ];
        for ((x, e), name) in s.iter().zip(expected).zip(names) {
            let sd = std_dev(x);
            println!(
                "filter={filter} {name}: σ = {sd:.4e}, configured {e:.4e} ({:+.1} %)",
                100.0 * (sd / e - 1.0)
            );
            assert!((sd / e - 1.0).abs() < 0.1, "{name}: {sd} vs {e}");
        }
    }
}

#[test]
fn encoder_quantises_to_whole_lsb_and_saturates() {
    let mut cfg = PlantConfig::default();
    cfg.encoder.range_max = 0.5; // joint 6 rests at 0.9 + K⁻¹g: beyond the range
    let p = Plant::new(cfg).unwrap();
    let o = p.outputs();
    for j in 0..7 {
        let counts = o.theta_meas[j] / LSB;
        if o.theta_meas[j] < 0.5 {
            assert!((counts - counts.round()).abs() < 1e-6, "joint {}", j + 1);
        }
    }
    assert_eq!(o.theta_meas[5], 0.5);
}
