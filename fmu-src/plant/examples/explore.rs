//! Exploration: tracking, speed and integrator accuracy (development aid; see the crate docs
//! for the figures it produced). `cargo run --release -p plant --example explore`
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing
use plant::{Damping, Integrator, JointVector, Plant, PlantConfig, PlantInputs};
use std::time::Instant;
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

fn run(cfg: PlantConfig, secs: f64, traj: &Trajectory) -> (Plant, f64, f64) {
    let mut p = Plant::new(cfg).unwrap();
    let n = (secs * 1000.0).round() as usize;
    let t0 = Instant::now();
    let mut max_err: f64 = 0.0;
    for k in 0..n {
        let r = traj.reference(k as f64 * 1e-3).unwrap();
        let inputs = PlantInputs {
            q_d: JointVector::from_column_slice(&r.q),
            qd_d: JointVector::from_column_slice(&r.qd),
            qdd_d: JointVector::from_column_slice(&r.qdd),
            tau_ext: JointVector::zeros(r.q.len()),
        };
        p.set_inputs(&inputs).unwrap();
        p.step(1e-3).unwrap();
        let r1 = traj.reference((k + 1) as f64 * 1e-3).unwrap();
        max_err = max_err.max((&p.outputs().q - JointVector::from_column_slice(&r1.q)).amax());
    }
    let wall = t0.elapsed().as_secs_f64();
    (p, secs / wall, max_err)
}

fn main() {
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();
    for k in [3e3, 1e4, 3e4] {
        let mut cfg = PlantConfig::default();
        cfg.joint.stiffness = vec![k; 7];
        let (p, rtf, err) = run(cfg, 10.0, &traj);
        println!(
            "K={k:e}: RTF {rtf:.1}, max tracking error {err:.2e} rad, D = {:?}",
            p.truth().damping.as_slice()
        );
    }
    // Integrator accuracy vs a fine RK4 reference (h = 1e-5), 2 s of the multi-sine.
    let mut reference = PlantConfig::default().ideal_sensors();
    reference.integrator = Integrator::Rk4;
    reference.internal_step = 1e-5;
    for k in [1e4, 3e4] {
        reference.joint.stiffness = vec![k; 7];
        let (pr, _, _) = run(reference.clone(), 2.0, &traj);
        for integ in [
            Integrator::SymplecticEuler,
            Integrator::VelocityVerlet,
            Integrator::Rk4,
        ] {
            let mut c = reference.clone();
            c.integrator = integ;
            c.internal_step = 1e-4;
            let (p, rtf, _) = run(c, 2.0, &traj);
            let eq = (&p.outputs().q - &pr.outputs().q).amax();
            let eqdd = (&p.outputs().qdd - &pr.outputs().qdd).amax();
            let etau = (&p.outputs().tau_j - &pr.outputs().tau_j).amax();
            println!(
                "K={k:e} {integ:?}: |dq| {eq:.2e} rad, |dqdd| {eqdd:.2e} rad/s2, |dtau_J| {etau:.2e} Nm, RTF {rtf:.1}"
            );
        }
    }
    // Energy drift: controller, friction and damping off, the arm falls for 10 s.
    for (integ, h) in [
        (Integrator::SymplecticEuler, 1e-4),
        (Integrator::VelocityVerlet, 1e-4),
        (Integrator::Rk4, 1e-4),
    ] {
        let mut cfg = PlantConfig::default().ideal_sensors();
        cfg.controller.enabled = false;
        cfg.friction.enabled = false;
        cfg.joint.damping = Damping::Explicit { d: vec![0.0; 7] };
        cfg.integrator = integ;
        cfg.internal_step = h;
        let mut p = Plant::new(cfg).unwrap();
        let e0 = p.energy().total();
        let mut max_de = 0.0_f64;
        for _ in 0..10_000 {
            p.step(1e-3).unwrap();
            max_de = max_de.max((p.energy().total() - e0).abs());
        }
        println!("{integ:?} h={h:e}: max |E - E0| over 10 s = {max_de:.2e} J");
    }
}
