//! The plant for robots of any joint count: custom chains of 1, 3 and 12 joints (DH joints and
//! placements, `common::custom_chain`) with their per-joint parameters, end to end: the
//! configuration (lengths validated, defaults derived), equilibrium, energy, sensors, inputs,
//! save/restore; and the custom path on the Table I chain equal to the preset.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{custom_chain, custom_config, custom_parameters, sine_inputs};
use kinematics::{Workspace, forward_kinematics, gravity_torque, mass_matrix, specific_force};
use plant::{
    Damping, JointVector, Plant, PlantConfig, PlantError, PlantInputs, Robot, RobotParameters,
};

/// Drives `p` along the sine inputs around its start for `steps` steps of 1 ms.
fn drive_sine(p: &mut Plant, steps: usize, mut each: impl FnMut(&Plant)) {
    let q0 = p.config().initial_q.clone();
    for _ in 0..steps {
        let t = p.time();
        p.set_inputs(&sine_inputs(&q0, t + 1e-3)).unwrap();
        p.step(1e-3).unwrap();
        each(p);
    }
}

#[test]
fn custom_robots_start_in_equilibrium_and_stay_there() {
    for n in [1, 3, 12] {
        let cfg = custom_config(n).ideal_sensors();
        let chain = custom_chain(n);
        let mut p = Plant::new(cfg.clone()).unwrap();
        assert_eq!(p.n(), n);
        let q0 = JointVector::from_column_slice(&cfg.initial_q);
        let mut ws = Workspace::for_chain(&chain);
        let g = JointVector::from_column_slice(gravity_torque(&chain, &mut ws, &q0));
        let o = p.outputs();
        assert_eq!((o.q.len(), o.acc.len(), o.tau_m.len()), (n, n, n));
        assert!((&o.tau_j - &g).amax() < 1e-9, "n = {n}");
        assert!((&o.theta - (&q0 + &g / 1e4)).amax() < 1e-12, "n = {n}");
        p.set_inputs(&PlantInputs::at_rest(&q0)).unwrap();
        for _ in 0..1000 {
            p.step(1e-3).unwrap();
        }
        let o = p.outputs();
        assert!(
            (&o.q - &q0).amax() < 1e-9,
            "n = {n}: {}",
            (&o.q - &q0).amax()
        );
        assert!(o.qd.amax() < 1e-8 && o.qdd.amax() < 1e-6, "n = {n}");
    }
}

/// Motors unactuated, no friction or joint damping: the arm falls and swings; the total
/// energy drifts only by velocity Verlet's error: second order (a quarter at half the internal
/// step), within 1e-4 of the peak kinetic energy for 3 joints (the preset's tolerance,
/// `tests/dynamics.rs`) and 2e-3 for the 12-joint arm, whose light distal links fold at
/// 400 J (measured 2.4e-8 and 1.2e-3).
#[test]
fn custom_robots_conserve_energy_without_controller_friction_and_damping() {
    let drift = |n: usize, h: f64| {
        let mut cfg = custom_config(n).ideal_sensors();
        cfg.controller.enabled = false;
        cfg.friction.enabled = false;
        cfg.joint.damping = Damping::Explicit { d: vec![0.0; n] };
        cfg.internal_step = h;
        let mut p = Plant::new(cfg).unwrap();
        let e0 = p.energy().total();
        let (mut max_dev, mut max_kinetic) = (0.0_f64, 0.0_f64);
        for _ in 0..400 {
            p.step(5e-3).unwrap();
            let e = p.energy();
            max_dev = max_dev.max((e.total() - e0).abs());
            max_kinetic = max_kinetic.max(e.link_kinetic + e.motor_kinetic);
        }
        (max_dev, max_kinetic)
    };
    for (n, tolerance) in [(3, 1e-4), (12, 2e-3)] {
        let (dev, kinetic) = drift(n, 1e-4);
        let (dev_half, _) = drift(n, 5e-5);
        println!(
            "n = {n}: max |E − E0| = {dev:.3e} J (at h/2 {dev_half:.3e} J), peak kinetic \
             {kinetic:.2} J"
        );
        assert!(kinetic > 1.0, "n = {n}: the arm must move ({kinetic} J)");
        assert!(dev < tolerance * kinetic, "n = {n}: {dev} vs {kinetic}");
        let order = (dev / dev_half).log2();
        assert!((1.7..2.3).contains(&order), "n = {n}: order {order}");
    }
}

/// Ideal accelerometers read the specific force at their true poses (recomputed here by
/// plain forward kinematics of the outputs' `q`, `q̇`, `q̈`): to rounding with symplectic Euler
/// (its rates are at the state itself), within velocity Verlet's O(h²) predictor error
/// otherwise (1e-5 of the signal: measured 3e-6); they are on the true, not the nominal, poses;
/// the arm follows its inputs.
#[test]
fn custom_robots_sensors_read_the_specific_force_at_the_true_poses() {
    for n in [1, 3, 12] {
        for (integrator, bound) in [
            (plant::Integrator::SymplecticEuler, 1e-12),
            (plant::Integrator::VelocityVerlet, 1e-5),
        ] {
            let mut cfg = custom_config(n).ideal_sensors();
            cfg.integrator = integrator;
            let mut p = Plant::new(cfg).unwrap();
            let (mut err, mut signal, mut gap, mut track) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
            let mut ws = Workspace::new(n);
            drive_sine(&mut p, 500, |p| {
                let o = p.outputs();
                forward_kinematics(p.chain(), &mut ws, &o.q, &o.qd, &o.qdd);
                for i in 0..n {
                    let truth = specific_force(p.chain(), &ws, i, &p.truth().true_poses[i]);
                    let nominal = specific_force(p.chain(), &ws, i, &p.truth().nominal_poses[i]);
                    err = err.max((o.acc[i] - truth).amax());
                    signal = signal.max(truth.amax());
                    gap = gap.max((o.acc[i] - nominal).amax());
                }
                track = track.max((&o.q - &p.inputs().q_d).amax());
            });
            println!(
                "n = {n}, {integrator:?}: max |acc − a_S| = {err:.2e} (signal {signal:.2}), \
                 tracking {track:.2e}"
            );
            assert!(err < bound * signal, "n = {n} {integrator:?}: {err}");
            assert!(gap > 0.01, "n = {n}: {gap}");
            assert!(track < 0.01, "n = {n}: {track}");
        }
    }
}

/// The derived joint damping is the documented modal rule `D_i = 2 ζ √(K_i μ_i)`,
/// `μ_i = B_i M_ii / (B_i + M_ii)` at the initial posture, ζ = 0.05; the supplied parameters
/// are the plant's.
#[test]
fn custom_robots_derive_the_modal_damping() {
    for n in [1, 3, 12] {
        let chain = custom_chain(n);
        let params = custom_parameters(n);
        let cfg = PlantConfig::for_custom_robot(chain.clone(), params.clone()).unwrap();
        assert_eq!(cfg.joint.damping, Damping::ModalRatio { zeta: 0.05 });
        let p = Plant::new(cfg).unwrap();
        let mut ws = Workspace::for_chain(&chain);
        let m = mass_matrix(&chain, &mut ws, &params.initial_q);
        for i in 0..n {
            let (b, mii) = (chain.rotor_inertia[i], m[(i, i)]);
            let expected = 2.0 * 0.05 * (1e4 * b * mii / (b + mii)).sqrt();
            let d = p.truth().damping[i];
            assert!((d - expected).abs() < 1e-12 * expected, "n = {n} joint {i}");
            assert_eq!(p.truth().stiffness[i], params.stiffness[i]);
            assert_eq!(p.truth().rotor_inertia[i], chain.rotor_inertia[i]);
        }
        assert_eq!(p.truth().true_poses, params.true_poses);
        assert_eq!(p.truth().nominal_poses, params.nominal_poses);
        assert_eq!(p.truth().bias.len(), n);
    }
}

/// Every per-joint vector must have n entries: the error names the field; a wrong-length
/// input is refused naming it, the inputs kept.
#[test]
fn wrong_lengths_are_refused_naming_the_field() {
    let n = 3;
    type Edit = fn(&mut RobotParameters);
    let cases: [(Edit, &str); 8] = [
        (|p| p.initial_q.push(0.0), "initial_q"),
        (|p| _ = p.stiffness.pop(), "joint.stiffness"),
        (|p| p.friction_viscous.push(1.0), "friction.viscous"),
        (|p| p.friction_coulomb.clear(), "friction.coulomb"),
        (|p| p.kp.push(1.0), "controller.kp"),
        (|p| _ = p.kd.pop(), "controller.kd"),
        (|p| _ = p.nominal_poses.pop(), "accelerometer.nominal_poses"),
        (
            |p| p.true_poses.push(p.true_poses[0]),
            "accelerometer.true_poses",
        ),
    ];
    for (edit, field) in cases {
        let mut params = custom_parameters(n);
        edit(&mut params);
        let e = PlantConfig::for_custom_robot(custom_chain(n), params).unwrap_err();
        assert!(
            matches!(&e, PlantError::WrongLength { parameter, n: 3, .. } if parameter == field),
            "{e}"
        );
        assert!(e.to_string().contains(&format!("`{field}`")), "{e}");
    }
    let mut cfg = custom_config(n);
    cfg.joint.damping = Damping::Explicit { d: vec![1.0; 7] };
    assert_eq!(
        cfg.validate(),
        Err(PlantError::WrongLength {
            parameter: "joint.damping.d".into(),
            len: 7,
            n: 3
        })
    );
    let mut cfg = custom_config(n);
    cfg.torque_sensor.eq9_stiffness = Some(vec![1e4; 2]);
    assert!(matches!(
        cfg.validate(),
        Err(PlantError::WrongLength { len: 2, .. })
    ));
    // The Table I defaults (7 entries) on a 3-joint chain: refused, not truncated.
    let cfg = PlantConfig {
        robot: Robot::Custom {
            chain: Box::new(custom_chain(n)),
        },
        ..PlantConfig::default()
    };
    assert!(matches!(
        Plant::new(cfg).unwrap_err(),
        PlantError::WrongLength { len: 7, n: 3, .. }
    ));
    // Inputs.
    let mut p = Plant::new(custom_config(n)).unwrap();
    let good = p.inputs().clone();
    let mut bad = PlantInputs::at_rest(&p.outputs().q);
    bad.qdd_d = JointVector::zeros(4);
    let e = p.set_inputs(&bad).unwrap_err();
    assert_eq!(
        e,
        PlantError::InputLength {
            input: "qdd_d",
            len: 4,
            n: 3
        }
    );
    assert_eq!(p.inputs(), &good);
}

/// The custom path with the Table I chain and the default per-joint parameters is the default
/// preset plant, output for output, bit for bit.
#[test]
fn the_table_one_chain_as_a_custom_robot_is_the_preset() {
    let d = PlantConfig::default();
    let params = RobotParameters {
        initial_q: d.initial_q.clone(),
        stiffness: d.joint.stiffness.clone(),
        friction_viscous: d.friction.viscous.clone(),
        friction_coulomb: d.friction.coulomb.clone(),
        kp: d.controller.kp.clone(),
        kd: d.controller.kd.clone(),
        nominal_poses: d.accelerometer.nominal_poses.clone(),
        true_poses: d.accelerometer.true_poses.clone(),
    };
    let custom = PlantConfig::for_custom_robot(kinematics::presets::table_one(), params).unwrap();
    assert_eq!(
        PlantConfig {
            robot: d.robot.clone(),
            ..custom.clone()
        },
        d
    );
    let (mut a, mut b) = (Plant::new(custom).unwrap(), Plant::new(d).unwrap());
    let traj = common::multisine();
    for _ in 0..300 {
        let u = common::inputs(&traj.reference(a.time() + 1e-3).unwrap());
        a.set_inputs(&u).unwrap();
        b.set_inputs(&u).unwrap();
        a.step(1e-3).unwrap();
        b.step(1e-3).unwrap();
        assert_eq!(a.outputs(), b.outputs());
    }
}

/// A custom robot's plant, saved mid-run (postcard and JSON) and cloned, continues as the
/// original: exactly from postcard and the clone, to rounding from JSON; its configuration
/// reads back from its JSON.
#[test]
fn custom_robots_save_and_restore() {
    for n in [3, 12] {
        let cfg = custom_config(n);
        let text = serde_json::to_string(&cfg).unwrap();
        assert_eq!(serde_json::from_str::<PlantConfig>(&text).unwrap(), cfg);
        let mut p = Plant::new(cfg).unwrap();
        drive_sine(&mut p, 100, |_| {});
        let bytes = postcard::to_allocvec(&p).unwrap();
        let json = serde_json::to_string(&p).unwrap();
        let mut restored: Plant = postcard::from_bytes(&bytes).unwrap();
        let mut from_json: Plant = serde_json::from_str(&json).unwrap();
        let mut cloned = p.clone();
        let mut a = vec![];
        drive_sine(&mut p, 100, |p| a.push(p.outputs().clone()));
        let mut b = vec![];
        drive_sine(&mut restored, 100, |p| b.push(p.outputs().clone()));
        assert_eq!(a, b, "n = {n}");
        let mut c = vec![];
        drive_sine(&mut cloned, 100, |p| c.push(p.outputs().clone()));
        assert_eq!(a, c, "n = {n}");
        let mut d = vec![];
        drive_sine(&mut from_json, 100, |p| d.push(p.outputs().clone()));
        // JSON may round a float's last bit; the random streams are exact.
        for (x, y) in a.iter().zip(&d) {
            assert!((&x.q - &y.q).amax() < 1e-9, "n = {n}");
            assert!((&x.theta_meas - &y.theta_meas).amax() < 1e-12, "n = {n}");
        }
    }
}

/// `controller.torque_limit` (a URDF's `<limit effort>` for packed robots) clips the motor
/// torque: never beyond the bound, at the bound while the unclipped drive asked for more, and
/// tracking suffers; a bound nothing reaches changes no bit of the run; a bound of the wrong
/// length or not positive is refused, naming it.
#[test]
fn motor_torque_limit_saturates_the_drive() {
    let n = 3;
    let base = custom_config(n).ideal_sensors();
    let run = |cfg: &PlantConfig| {
        let mut p = Plant::new(cfg.clone()).unwrap();
        let mut tau_m = Vec::new();
        let mut q = Vec::new();
        drive_sine(&mut p, 800, |p| {
            tau_m.push(p.outputs().tau_m.clone());
            q.push(p.outputs().q.clone());
        });
        (tau_m, q)
    };
    let (free_tau, free_q) = run(&base);
    let peak: Vec<f64> = (0..n)
        .map(|i| free_tau.iter().map(|t| t[i].abs()).fold(0.0, f64::max))
        .collect();
    assert!(peak.iter().all(|&m| m > 0.0), "{peak:?}");

    let mut unreached = base.clone();
    unreached.controller.torque_limit = Some(peak.iter().map(|m| 2.0 * m).collect());
    assert_eq!(run(&unreached), (free_tau.clone(), free_q.clone()));

    let limit: Vec<f64> = peak.iter().map(|m| 0.6 * m).collect();
    let mut clipped = base.clone();
    clipped.controller.torque_limit = Some(limit.clone());
    let (tau, q) = run(&clipped);
    for i in 0..n {
        assert!(tau.iter().all(|t| t[i].abs() <= limit[i]), "joint {i}");
        assert!(
            tau.iter().any(|t| t[i].abs() == limit[i]),
            "joint {i} never saturated"
        );
    }
    let deviation = |a: &[JointVector], b: &[JointVector]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max)
    };
    assert!(deviation(&q, &free_q) > 1e-4, "{}", deviation(&q, &free_q));

    let mut short = base.clone();
    short.controller.torque_limit = Some(vec![1.0; n - 1]);
    assert!(matches!(
        short.validate(),
        Err(PlantError::WrongLength { ref parameter, len: 2, n: 3 }) if parameter == "controller.torque_limit"
    ));
    let mut zero = base;
    zero.controller.torque_limit = Some(vec![1.0, 0.0, 1.0]);
    let e = zero.validate().unwrap_err();
    assert!(e.to_string().contains("controller.torque_limit[1]"), "{e}");
}
