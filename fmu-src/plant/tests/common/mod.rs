//! Shared helpers of the plant's integration tests.
// Each test binary compiles this module and uses some of the helpers: the others are dead there.
#![allow(dead_code, clippy::unwrap_used)]

use plant::{JointVector, Plant, PlantInputs};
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
        let r = traj.sample(t).unwrap();
        plant.set_inputs(&inputs(&r)).unwrap();
        plant.step(h).unwrap();
        let r1 = traj.sample(plant.time()).unwrap();
        each(plant, &r1);
    }
}

/// Sample standard deviation.
pub fn std_dev(x: &[f64]) -> f64 {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
}
