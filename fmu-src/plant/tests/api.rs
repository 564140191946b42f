//! Configuration validation, input/step errors, time keeping, save/restore, reproducibility.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{drive, multisine};
use kinematics::{KinematicsError, presets};
use plant::{JointVector, Plant, PlantConfig, PlantError, PlantInputs, Robot};

fn err_of(cfg: PlantConfig) -> PlantError {
    let e = cfg.validate().unwrap_err();
    // (compared as text: NaN values are not equal to themselves)
    assert_eq!(Plant::new(cfg).unwrap_err().to_string(), e.to_string());
    e
}

#[test]
fn default_config_is_valid_and_starts_at_trajectory_home() {
    PlantConfig::default().validate().unwrap();
    assert_eq!(PlantConfig::default().initial_q, trajectory::HOME);
    assert_eq!(PlantConfig::default().seed, 1);
}

#[test]
fn validation_names_the_bad_parameter() {
    let cases: Vec<(PlantConfig, &str)> = vec![
        {
            let mut c = PlantConfig::default();
            c.joint.stiffness[2] = -5.0;
            (c, "joint.stiffness[2]")
        },
        {
            let mut c = PlantConfig::default();
            c.initial_q[4] = f64::NAN;
            (c, "initial_q[4]")
        },
        (
            PlantConfig {
                internal_step: 2e-4,
                ..PlantConfig::default()
            },
            "internal_step",
        ),
        {
            let mut c = PlantConfig::default();
            c.accelerometer.cutoff_hz = 6000.0;
            (c, "accelerometer.cutoff_hz")
        },
        {
            let mut c = PlantConfig::default();
            c.friction.coulomb_velocity = 0.0;
            (c, "friction.coulomb_velocity")
        },
        {
            let mut c = PlantConfig::default();
            c.controller.kd[6] = f64::INFINITY;
            (c, "controller.kd[6]")
        },
        {
            let mut c = PlantConfig::default();
            c.accelerometer.true_poses[3].r = f64::NAN;
            (c, "accelerometer.true_poses[3]")
        },
        {
            let mut c = PlantConfig::default();
            c.encoder.range_max = -4.0;
            (c, "encoder.range_max")
        },
        {
            let mut c = PlantConfig::default();
            let mut chain = presets::table_one();
            chain.rotor_inertia[1] = 0.0;
            c.robot = Robot::Custom {
                chain: Box::new(chain),
            };
            (c, "robot.rotor_inertia[1]")
        },
    ];
    for (cfg, name) in cases {
        let e = err_of(cfg);
        assert!(e.to_string().contains(name), "`{e}` should name {name}");
        assert!(matches!(e, PlantError::InvalidParameter { .. }));
    }
    // Zero mass is reported by the chain model.
    let mut chain = presets::table_one();
    chain.links[3].mass = 0.0;
    let e = err_of(PlantConfig {
        robot: Robot::Custom {
            chain: Box::new(chain),
        },
        ..PlantConfig::default()
    });
    assert!(
        matches!(
            e,
            PlantError::Robot(KinematicsError::NonPositiveMass { link: 3, .. })
        ),
        "{e}"
    );
}

#[test]
fn steps_too_large_for_the_stiffness_or_damping_are_rejected() {
    // The defaults span the stiffness range at 0.1 ms.
    for k in [3e3, 1e4, 3e4] {
        let mut c = PlantConfig::default();
        c.joint.stiffness = vec![k; 7];
        c.validate().unwrap();
    }
    // K = 1e6 puts the wrist mode (link 7 with its 0.5 kg tool) far above what 0.1 ms resolves.
    let mut c = PlantConfig::default();
    c.joint.stiffness = vec![1e6; 7];
    let e = c.validate().unwrap_err();
    assert!(
        matches!(e, PlantError::UnstableStep { joint: 7, .. }),
        "{e}"
    );
    c.internal_step = 1e-5;
    c.validate().unwrap();
    // Over-critical modal damping at K = 3e4: the damping rate D/μ exceeds what an explicit
    // 0.1 ms step can take (ζ = 2: h·c ≈ 1.07 at joint 5; ζ = 1 became stable once the tool
    // lowered the wrist mode).
    let mut c = PlantConfig::default();
    c.joint.stiffness = vec![3e4; 7];
    c.joint.damping = plant::Damping::ModalRatio { zeta: 2.0 };
    let e = c.validate().unwrap_err();
    assert!(matches!(e, PlantError::UnstableStep { .. }), "{e}");
}

#[test]
fn non_finite_inputs_are_rejected_and_nothing_changes() {
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let good = p.inputs().clone();
    let mut bad = good.clone();
    bad.qdd_d[3] = f64::NAN;
    let e = p.set_inputs(&bad).unwrap_err();
    assert!(
        matches!(
            e,
            PlantError::NonFiniteInput {
                input: "qdd_d",
                joint: 3,
                ..
            }
        ),
        "{e}"
    );
    assert_eq!(*p.inputs(), good);
    let mut twin = p.clone();
    p.step(1e-3).unwrap();
    twin.step(1e-3).unwrap();
    assert_eq!(p.outputs(), twin.outputs());
}

#[test]
fn steps_must_be_finite_positive_and_not_too_long() {
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let before = p.outputs().clone();
    // 1e300 (and anything over 1e8 internal steps) is refused at once instead of looping for ages.
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY, 1e300, 1e5] {
        let e = p.step(h).unwrap_err();
        assert!(matches!(e, PlantError::InvalidStep { .. }), "{h}: {e}");
    }
    assert_eq!(*p.outputs(), before);
    let e = p.step(-1e-3).unwrap_err().to_string();
    assert_eq!(
        e,
        "communication step -0.001 s (internal step 0.0001 s) must be finite and > 0"
    );
    // Any other step is taken (whole internal steps and shorter pieces: tests/any_step.rs).
    p.step(2e-3).unwrap();
    p.step(1e-4).unwrap();
    assert!((p.time() - 2.1e-3).abs() < 1e-15);
    p.step(1.5e-4).unwrap();
    p.step(5e-5).unwrap();
    assert!((p.time() - 2.3e-3).abs() < 1e-15);
}

#[test]
fn time_is_start_plus_steps_times_internal_step() {
    let cfg = PlantConfig {
        start_time: 0.1,
        ..PlantConfig::default()
    };
    let mut p = Plant::new(cfg).unwrap();
    for _ in 0..300 {
        p.step(1e-2).unwrap();
    }
    // Exactly t0 + n·h (no running sum): n = 30000 internal steps.
    assert_eq!(p.outputs().time, 0.1 + 30000.0 * 1e-4);
}

#[test]
fn clone_and_serde_restore_continue_identically() {
    let mut p = Plant::new(PlantConfig::default()).unwrap();
    let traj = multisine();
    drive(&mut p, &traj, 1e-3, 500, |_, _| {});
    let saved = postcard::to_allocvec(&p).unwrap();
    let json = serde_json::to_string(&p).unwrap();
    let mut restored: Plant = postcard::from_bytes(&saved).unwrap();
    let mut from_json: Plant = serde_json::from_str(&json).unwrap();
    let mut cloned = p.clone();
    let mut a = vec![];
    drive(&mut p, &traj, 1e-3, 200, |p, _| a.push(p.outputs().clone()));
    for (other, exact) in [
        (&mut restored, true),
        (&mut cloned, true),
        (&mut from_json, false),
    ] {
        let mut b = vec![];
        drive(other, &traj, 1e-3, 200, |p, _| b.push(p.outputs().clone()));
        for (x, y) in a.iter().zip(&b) {
            if exact {
                assert_eq!(x, y);
            } else {
                // JSON may round the last bit of a float; the random streams are exact, so the
                // noisy readings agree to rounding too.
                assert!((&x.q - &y.q).amax() < 1e-9 && (x.acc[3] - y.acc[3]).amax() < 1e-6);
                assert!((&x.theta_meas - &y.theta_meas).amax() < 1e-12);
            }
        }
    }
}

#[test]
fn same_seed_same_noise_other_seed_other_noise() {
    let run = |seed| {
        let mut p = Plant::new(PlantConfig {
            seed,
            ..PlantConfig::default()
        })
        .unwrap();
        let mut acc = vec![];
        drive(&mut p, &multisine(), 1e-3, 100, |p, _| {
            acc.push(p.outputs().acc[2][0])
        });
        (acc, p.truth().bias[0])
    };
    let (a1, b1) = run(1);
    let (a1b, b1b) = run(1);
    let (a2, b2) = run(2);
    assert_eq!(a1, a1b);
    assert_eq!(b1, b1b);
    assert_ne!(a1, a2);
    assert_ne!(b1, b2);
}

#[test]
fn external_torque_moves_the_arm() {
    let mut p = Plant::new(PlantConfig::default().ideal_sensors()).unwrap();
    let q0 = p.outputs().q.clone();
    let mut u = PlantInputs::at_rest(&q0);
    u.tau_ext[0] = 20.0;
    p.set_inputs(&u).unwrap();
    for _ in 0..100 {
        p.step(1e-3).unwrap();
    }
    // Pushed away, then held back by the stiff PD: deflected in the push direction.
    assert!(
        p.outputs().q[0] - q0[0] > 1e-4,
        "{}",
        p.outputs().q[0] - q0[0]
    );
    assert!(JointVector::from(&p.outputs().q - &q0).amax() < 0.1);
}
