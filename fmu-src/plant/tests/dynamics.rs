//! Flexible-joint dynamics: equilibrium, energy, rigid limit, stability, tracking.
//!
//! Run with `--nocapture` to see the measured figures quoted in the crate docs.
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{drive, multisine};
use kinematics::{Workspace, aba, gravity_torque, presets};
use plant::{Damping, JointVector, Plant, PlantConfig, PlantInputs};

#[test]
fn starts_at_rest_in_equilibrium_and_stays_there() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.initial_q = vec![0.3, 0.8, -0.4, -1.1, 0.5, 1.2, -0.2];
    let mut p = Plant::new(cfg.clone()).unwrap();
    let q0 = JointVector::from_column_slice(&cfg.initial_q);
    let mut ws = Workspace::new(7);
    let g = JointVector::from_column_slice(gravity_torque(&presets::table_one(), &mut ws, &q0));
    let o = p.outputs();
    assert!((&o.tau_j - &g).amax() < 1e-9);
    assert!((&o.theta - (&q0 + &g / 1e4)).amax() < 1e-12);
    assert!(o.qdd.amax() < 1e-9 && o.qd.amax() == 0.0);
    p.set_inputs(&PlantInputs::at_rest(&q0)).unwrap();
    for _ in 0..2000 {
        p.step(1e-3).unwrap();
    }
    let o = p.outputs();
    assert!((&o.q - &q0).amax() < 1e-9, "{}", (&o.q - &q0).amax());
    assert!(o.qd.amax() < 1e-8 && o.qdd.amax() < 1e-6);
    assert!((o.time - 2.0).abs() < 1e-12);
}

#[test]
fn total_energy_is_conserved_without_controller_friction_and_damping() {
    let mut cfg = PlantConfig::default().ideal_sensors();
    cfg.controller.enabled = false;
    cfg.friction.enabled = false;
    cfg.joint.damping = Damping::Explicit { d: vec![0.0; 7] };
    let mut p = Plant::new(cfg).unwrap();
    let e0 = p.energy();
    let (mut max_dev, mut max_kinetic) = (0.0_f64, 0.0_f64);
    // Motors unactuated: the arm falls and swings for 10 s.
    for _ in 0..2_000 {
        p.step(5e-3).unwrap();
        let e = p.energy();
        max_dev = max_dev.max((e.total() - e0.total()).abs());
        max_kinetic = max_kinetic.max(e.link_kinetic + e.motor_kinetic);
    }
    let rel = max_dev / max_kinetic;
    println!(
        "energy over 10 s (velocity Verlet, h = 0.1 ms): max |E − E0| = {max_dev:.3e} J, \
         peak kinetic {max_kinetic:.2} J, ratio {rel:.2e}"
    );
    assert!(
        max_kinetic > 10.0,
        "the arm must actually move: {max_kinetic}"
    );
    // Documented tolerance: 1e-4 of the peak kinetic energy (measured 2.6e-5; the first-order
    // symplectic Euler scheme would fail it at 2.6e-3).
    assert!(rel < 1e-4, "{rel}");
}

/// Rigid-joint model `(M + B) q̈ + C q̇ + g = τ_m`, RK4 at 0.1 ms, motors unactuated (τ_m = 0).
fn rigid_free_fall(q0: JointVector, seconds: f64) -> JointVector {
    let chain = presets::table_one();
    let mut ws = Workspace::new(7);
    let zero = JointVector::zeros(7);
    let mut f = |q: &JointVector, v: &JointVector| {
        JointVector::from_column_slice(aba(&chain, &mut ws, q, v, &zero, true))
    };
    let h = 1e-4;
    let (mut q, mut v) = (q0, JointVector::zeros(7));
    for _ in 0..(seconds / h).round() as usize {
        let a1 = f(&q, &v);
        let (q2, v2) = (&q + &v * (h / 2.0), &v + &a1 * (h / 2.0));
        let a2 = f(&q2, &v2);
        let (q3, v3) = (&q + &v2 * (h / 2.0), &v + &a2 * (h / 2.0));
        let a3 = f(&q3, &v3);
        let (q4, v4) = (&q + &v3 * h, &v + &a3 * h);
        let a4 = f(&q4, &v4);
        q += (&v + &v2 * 2.0 + &v3 * 2.0 + &v4) * (h / 6.0);
        v += (&a1 + &a2 * 2.0 + &a3 * 2.0 + &a4) * (h / 6.0);
    }
    q
}

#[test]
fn stiff_joints_approach_the_rigid_model() {
    let seconds = 0.3;
    let q0 = JointVector::from_column_slice(&plant::DEFAULT_INITIAL_Q);
    let rigid = rigid_free_fall(q0.clone(), seconds);
    assert!((&rigid - &q0).amax() > 0.1, "the arm must fall noticeably");
    let mut gaps = vec![];
    // Internal step shrinks with K so h·ω stays ≈ 0.5 on the stiffest (wrist) mode.
    for (k, h) in [(1e4, 1e-4), (1e5, 2.5e-5), (1e6, 1e-5)] {
        let mut cfg = PlantConfig::default().ideal_sensors();
        cfg.controller.enabled = false;
        cfg.friction.enabled = false;
        cfg.joint.stiffness = vec![k; 7];
        cfg.internal_step = h;
        let mut p = Plant::new(cfg).unwrap();
        for _ in 0..(seconds / 1e-3).round() as usize {
            p.step(1e-3).unwrap();
        }
        let gap = (&p.outputs().q - &rigid).amax();
        println!("K = {k:e}: max |q_flexible − q_rigid| after {seconds} s = {gap:.3e} rad");
        gaps.push(gap);
    }
    // Converges roughly like 1/K.
    assert!(
        gaps[1] < 0.3 * gaps[0] && gaps[2] < 0.3 * gaps[1],
        "{gaps:?}"
    );
    assert!(gaps[2] < 1e-3, "{gaps:?}");
}

/// Follows the default multi-sine for `seconds` at stiffness `k`; returns the max tracking
/// error and the max joint deflection |θ − q|.
fn track(k: f64, seconds: f64) -> (f64, f64) {
    let mut cfg = PlantConfig::default();
    cfg.joint.stiffness = vec![k; 7];
    let mut p = Plant::new(cfg).unwrap();
    let (mut err, mut defl) = (0.0_f64, 0.0_f64);
    drive(
        &mut p,
        &multisine(),
        1e-3,
        (seconds * 1e3) as usize,
        |p, r| {
            let o = p.outputs();
            err = err.max((&o.q - JointVector::from_column_slice(&r.q)).amax());
            defl = defl.max((&o.theta - &o.q).amax());
        },
    );
    (err, defl)
}

#[test]
fn tracks_the_multisine_at_default_stiffness() {
    let (err, defl) = track(1e4, 4.0);
    println!("K = 1e4: max |q − q_d| = {err:.3e} rad, max |θ − q| = {defl:.3e} rad");
    assert!(err < 2e-3, "{err}");
}

#[test]
fn stable_at_the_ends_of_the_stiffness_range() {
    for k in [3e3, 3e4] {
        let (err, defl) = track(k, 3.0);
        println!("K = {k:e}: max |q − q_d| = {err:.3e} rad, max |θ − q| = {defl:.3e} rad");
        // Bounded tracking (measured on the 1–6 Hz multi-sine: 9.1e-3 rad at K = 3e3, the soft
        // end, 7e-4 at 3e4); a diverging integrator would leave this by orders of magnitude.
        assert!(err < 1.5e-2, "K = {k}: {err}");
        // Deflection stays at the static level τ/K (no growing oscillation).
        assert!(defl < 100.0 / k, "K = {k}: {defl}");
    }
}
