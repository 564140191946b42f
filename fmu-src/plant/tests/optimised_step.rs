//! The optimised [`Plant::step`] against the straightforward [`Plant::step_reference`] (the
//! code before the speed work, same model): seeded studies run through both, every output
//! compared after every communication step. They may differ only by rounding (products by
//! `1/v_s` instead of divisions, the inline `tanh` within 3 ulp of the C library's, the
//! voltage formula regrouped, the temperature's sine by angle addition, the sensors' gravity
//! from the forward recursion instead of the base pose), so they must agree to ~1e-9 relative
//! on the whole run, random draws included (a reordered draw would make the noisy outputs
//! differ at the noise level, 1e-3 relative and more). Measured: ≤ 8e-11 (q̈ over 0.1 s
//! steps; the stiff friction slope 1/v_s amplifies the last bits), most cases ≤ 6e-14.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{inputs, multisine};
use plant::{Integrator, JointVector, Plant, PlantConfig, PlantError, PlantInputs, PlantOutputs};

/// The outputs as named lists of numbers (so every field is compared the same way).
fn fields(o: &PlantOutputs) -> Vec<(&'static str, Vec<f64>)> {
    let v = |x: &JointVector| x.iter().copied().collect::<Vec<_>>();
    let acc = |a: &[nalgebra::Vector3<f64>]| a.iter().flat_map(|x| x.iter().copied()).collect();
    vec![
        ("q_meas", v(&o.q_meas)),
        ("theta_meas", v(&o.theta_meas)),
        ("tau_j_meas", v(&o.tau_j_meas)),
        ("acc", acc(&o.acc)),
        ("acc_true", acc(&o.acc_true)),
        ("q", v(&o.q)),
        ("qd", v(&o.qd)),
        ("qdd", v(&o.qdd)),
        ("theta", v(&o.theta)),
        ("theta_dot", v(&o.theta_dot)),
        ("tau_j", v(&o.tau_j)),
        ("tau_m", v(&o.tau_m)),
        ("temperature", vec![o.temperature]),
        ("time", vec![o.time]),
    ]
}

/// Runs `cfg` through both steps for `steps` communication steps of `h`, driven by the default
/// multi-sine plus the external torque `push(t)`; returns, per output field, the largest
/// difference over the run relative to the field's largest magnitude over the run.
fn compare(
    cfg: PlantConfig,
    h: f64,
    steps: usize,
    follow: bool,
    push: impl Fn(f64) -> JointVector,
) -> Vec<(&'static str, f64)> {
    let traj = multisine();
    let q0 = cfg.initial_q.clone();
    compare_with(cfg, h, steps, |t| {
        let mut u = if follow {
            inputs(&traj.reference(t).unwrap())
        } else {
            PlantInputs::at_rest(&q0)
        };
        u.tau_ext = push(t);
        u
    })
}

/// [`compare`] with the inputs `input(t)` at the start of each communication step.
fn compare_with(
    cfg: PlantConfig,
    h: f64,
    steps: usize,
    input: impl Fn(f64) -> PlantInputs,
) -> Vec<(&'static str, f64)> {
    let mut fast = Plant::new(cfg.clone()).unwrap();
    let mut reference = Plant::new(cfg).unwrap();
    let mut worst: Vec<(&'static str, f64, f64)> = fields(fast.outputs())
        .into_iter()
        .map(|(name, _)| (name, 0.0, 0.0))
        .collect();
    for _ in 0..steps {
        let t = fast.time();
        assert_eq!(t, reference.time());
        let u = input(t);
        fast.set_inputs(&u).unwrap();
        reference.set_inputs(&u).unwrap();
        fast.step(h).unwrap();
        reference.step_reference(h).unwrap();
        for (w, ((_, a), (_, b))) in worst.iter_mut().zip(
            fields(fast.outputs())
                .iter()
                .zip(fields(reference.outputs()).iter()),
        ) {
            for (x, y) in a.iter().zip(b) {
                w.1 = f64::max(w.1, (x - y).abs());
                w.2 = f64::max(w.2, y.abs());
            }
        }
    }
    worst
        .into_iter()
        .map(|(name, diff, scale)| (name, if scale > 0.0 { diff / scale } else { diff }))
        .collect()
}

fn assert_agree(label: &str, rel: &[(&'static str, f64)]) {
    let (name, max) = rel
        .iter()
        .copied()
        .fold(("", 0.0), |acc, x| if x.1 > acc.1 { x } else { acc });
    println!("{label}: worst relative difference {max:.1e} ({name})");
    for (field, r) in rel {
        assert!(*r <= 1e-9, "{label}: {field} differs by {r:e} relative");
    }
}

/// A push on joints 2 and 4 for 50 ms every 0.5 s (so the arm also changes direction and the
/// motor velocities cross zero, where the friction's `tanh` is not saturated).
fn pulses(t: f64) -> JointVector {
    let mut tau = JointVector::zeros(7);
    if t % 0.5 < 0.05 {
        tau[1] = 25.0;
        tau[3] = -12.0;
    }
    tau
}

#[test]
fn default_study_agrees_with_the_reference_step() {
    // 2 s of the default configuration (every effect on) on the multi-sine with pushes.
    let rel = compare(PlantConfig::default(), 1e-3, 2000, true, pulses);
    assert_agree("default, 2 s", &rel);
}

#[test]
fn slow_motion_and_rest_agree_with_the_reference_step() {
    // Held at home and pushed lightly: motor velocities around v_s, the unsaturated tanh.
    let rel = compare(PlantConfig::default(), 1e-3, 500, false, |t| {
        JointVector::from_fn(7, |i, _| {
            0.5 * (i as f64 + 1.0) * (7.0 * t + i as f64).sin()
        })
    });
    assert_agree("near rest, 0.5 s", &rel);
}

#[test]
fn other_integrators_and_switched_effects_agree_with_the_reference_step() {
    let mut mixed = PlantConfig::default();
    // Coulomb friction off on two joints (the tanh is skipped there), one noiseless axis,
    // no low-pass on the accelerometer, no temperature effects, a constant temperature.
    mixed.friction.coulomb[2] = 0.0;
    mixed.friction.coulomb[6] = 0.0;
    mixed.accelerometer.noise_density[1] = 0.0;
    mixed.accelerometer.filter = false;
    mixed.seed = 7;
    let mut no_temperature = PlantConfig::default();
    no_temperature.accelerometer.temperature_effects = false;
    no_temperature.temperature.varying = false;
    let mut no_noise = PlantConfig::default();
    no_noise.accelerometer.noise = false;
    no_noise.encoder.filter = false;
    let cases = [
        ("ideal sensors", PlantConfig::default().ideal_sensors()),
        (
            "symplectic Euler",
            PlantConfig {
                integrator: Integrator::SymplecticEuler,
                ..PlantConfig::default()
            },
        ),
        (
            "RK4",
            PlantConfig {
                integrator: Integrator::Rk4,
                ..PlantConfig::default()
            },
        ),
        ("mixed switches", mixed),
        ("no temperature", no_temperature),
        ("no accelerometer noise", no_noise),
        (
            "friction off",
            PlantConfig {
                friction: plant::FrictionConfig {
                    enabled: false,
                    ..Default::default()
                },
                ..PlantConfig::default()
            },
        ),
    ];
    for (label, cfg) in cases {
        let rel = compare(cfg, 1e-3, 400, true, pulses);
        assert_agree(label, &rel);
    }
}

#[test]
fn long_and_single_internal_steps_agree_with_the_reference_step() {
    // 0.1 s communication steps (1000 internal steps: the temperature recurrence is
    // re-anchored along the way), started late in the temperature cycle; then 0.1 ms steps.
    let late = PlantConfig {
        start_time: 37.0,
        ..PlantConfig::default()
    };
    let rel = compare(late.clone(), 0.1, 20, true, pulses);
    assert_agree("0.1 s steps", &rel);
    let rel = compare(late, 1e-4, 3000, true, pulses);
    assert_agree("0.1 ms steps", &rel);
}

/// Custom robots of 1, 3 and 12 joints (DH joints and placements) through both steps, every
/// effect on, with each integrator: the same agreement as the preset's.
#[test]
fn custom_robots_agree_with_the_reference_step() {
    for n in [1, 3, 12] {
        for integrator in [
            Integrator::VelocityVerlet,
            Integrator::SymplecticEuler,
            Integrator::Rk4,
        ] {
            let cfg = PlantConfig {
                integrator,
                ..common::custom_config(n)
            };
            let q0 = cfg.initial_q.clone();
            let rel = compare_with(cfg, 1e-3, 400, |t| {
                let mut u = common::sine_inputs(&q0, t);
                if t % 0.2 < 0.02 {
                    u.tau_ext[n - 1] = 3.0;
                }
                u
            });
            assert_agree(&format!("custom n = {n}, {integrator:?}"), &rel);
        }
    }
}

#[test]
fn divergence_restores_the_state_and_the_random_streams() {
    // Run, then a step whose external torque makes the state overflow: both steps must report
    // the divergence and restore the plant to where it was, so that it continues exactly as
    // an untouched copy does (noise included: the streams are rewound).
    let traj = multisine();
    for use_reference in [false, true] {
        let mut p = Plant::new(PlantConfig::default()).unwrap();
        for _ in 0..50 {
            p.set_inputs(&inputs(&traj.reference(p.time()).unwrap()))
                .unwrap();
            p.step(1e-3).unwrap();
        }
        let mut untouched = p.clone();
        let mut u = inputs(&traj.reference(p.time()).unwrap());
        u.tau_ext[3] = 1e305;
        p.set_inputs(&u).unwrap();
        let err = if use_reference {
            p.step_reference(1e-3)
        } else {
            p.step(1e-3)
        };
        assert!(matches!(err, Err(PlantError::Diverged { .. })), "{err:?}");
        assert_eq!(p.time(), untouched.time());
        assert_eq!(p.state(), untouched.state());
        for _ in 0..30 {
            let u = inputs(&traj.reference(p.time()).unwrap());
            p.set_inputs(&u).unwrap();
            untouched.set_inputs(&u).unwrap();
            p.step(1e-3).unwrap();
            untouched.step(1e-3).unwrap();
            assert_eq!(p.outputs(), untouched.outputs());
        }
    }
}
