//! Shared helpers of the plant's integration tests.
// Each test binary compiles this module and uses some of the helpers: the others are dead there.
#![allow(dead_code, clippy::unwrap_used)]

use kinematics::{Chain, JointFrame, SensorPose, presets};
use plant::{JointVector, Plant, PlantConfig, PlantInputs, RobotParameters};
use trajectory::{MultiSineConfig, Reference, Trajectory, TrajectoryConfig};

/// The default multi-sine excitation around the home posture.
pub fn multisine() -> Trajectory {
    Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap()
}

/// Plant inputs from a trajectory sample.
pub fn inputs(r: &Reference) -> PlantInputs {
    PlantInputs {
        q_d: JointVector::from_column_slice(&r.q),
        qd_d: JointVector::from_column_slice(&r.qd),
        qdd_d: JointVector::from_column_slice(&r.qdd),
        tau_ext: JointVector::zeros(r.q.len()),
    }
}

/// Drives `plant` along `traj` at communication step `h` for `steps` steps, calling `each`
/// after every step with the reference at the end of the step.
pub fn drive(
    plant: &mut Plant,
    traj: &Trajectory,
    h: f64,
    steps: usize,
    mut each: impl FnMut(&Plant, &Reference),
) {
    for _ in 0..steps {
        let t = plant.time();
        let r = traj.reference(t).unwrap();
        plant.set_inputs(&inputs(&r)).unwrap();
        plant.step(h).unwrap();
        let r1 = traj.reference(plant.time()).unwrap();
        each(plant, &r1);
    }
}

/// Sample standard deviation.
pub fn std_dev(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}

/// A custom chain of `n` joints (1 ≤ n ≤ 14) from the presets' joints and links: the Table I
/// arm's, then the Panda's; every other joint written as a placement (so both joint kinds are
/// in every chain of two or more joints).
pub fn custom_chain(n: usize) -> Chain {
    let (t, p) = (presets::table_one(), presets::panda());
    let mut chain = Chain {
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
    };
    for (i, j) in chain.joints.iter_mut().enumerate() {
        if i % 2 == 1 {
            *j = j.to_placement();
        }
    }
    assert!(
        n < 2
            || chain
                .joints
                .iter()
                .any(|j| matches!(j, JointFrame::Placement { .. }))
    );
    chain
}

/// The per-joint parameters of [`custom_chain`]`(n)`: a posture away from singular, the
/// default stiffness, friction and gains scaled down the chain, one sensor per link 0.15 m off
/// its joint axis, misplaced by a few mm and degrees.
pub fn custom_parameters(n: usize) -> RobotParameters {
    let per_joint = |f: &dyn Fn(usize) -> f64| (0..n).map(f).collect::<Vec<f64>>();
    let scale = |i: usize| 1.0 / (1.0 + 0.15 * i as f64);
    let nominal: Vec<SensorPose> = (0..n)
        .map(|i| SensorPose::from_position([0.05, 0.15, 0.02 * i as f64 - 0.05], 0.1 * i as f64))
        .collect();
    let true_poses = nominal
        .iter()
        .map(|p| SensorPose {
            d: p.d + 0.002,
            theta: p.theta + 0.01,
            r: p.r - 0.003,
            alpha: p.alpha + 0.015,
        })
        .collect();
    RobotParameters {
        initial_q: per_joint(&|i| 0.3 * (1.3 * i as f64).sin() + 0.2),
        stiffness: vec![1e4; n],
        friction_viscous: per_joint(&|i| 14.4 * scale(i)),
        friction_coulomb: per_joint(&|i| 11.6 * scale(i)),
        kp: per_joint(&|i| 3000.0 * scale(i)),
        kd: per_joint(&|i| 120.0 * scale(i)),
        nominal_poses: nominal,
        true_poses,
    }
}

/// The configuration of the custom robot of n joints ([`custom_chain`], [`custom_parameters`]).
pub fn custom_config(n: usize) -> PlantConfig {
    PlantConfig::for_custom_robot(custom_chain(n), custom_parameters(n)).unwrap()
}

/// Inputs for n joints at time t: a smooth motion of a few degrees around `q0` on every joint,
/// with its velocity and acceleration, no external torque.
pub fn sine_inputs(q0: &[f64], t: f64) -> PlantInputs {
    let n = q0.len();
    let w = |i: usize| 2.0 + 0.7 * i as f64;
    let amp = 0.05;
    PlantInputs {
        q_d: JointVector::from_fn(n, |i, _| q0[i] + amp * (w(i) * t).sin()),
        qd_d: JointVector::from_fn(n, |i, _| amp * w(i) * (w(i) * t).cos()),
        qdd_d: JointVector::from_fn(n, |i, _| -amp * w(i) * w(i) * (w(i) * t).sin()),
        tau_ext: JointVector::zeros(n),
    }
}
