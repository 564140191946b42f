//! The seeded accuracy study driven step by step, shared by the integration tests: the
//! Table I arm (`PlantConfig::default()`, every sensor effect on) following the default
//! multi-sine of the same seed, 1 kHz.

use plant::{JointVector, Plant, PlantConfig, PlantInputs, PlantOutputs};
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

/// The study's step \[s\].
pub const H: f64 = 1e-3;

/// Run the plant of `config` (its seed also the trajectory's) for `duration` s; `each(k,
/// &outputs)` after every step.
pub fn drive(config: PlantConfig, duration: f64, mut each: impl FnMut(usize, &PlantOutputs)) {
    let seed = config.seed;
    let mut plant = Plant::new(config).expect("plant config");
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig {
        seed,
        ..MultiSineConfig::default()
    }))
    .expect("trajectory");
    let n = plant.outputs().q_meas.len();
    for k in 0..(duration / H).round() as usize {
        let r = traj.reference(k as f64 * H).expect("sample");
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(n),
            })
            .expect("inputs");
        plant.step(H).expect("plant step");
        each(k, plant.outputs());
    }
}

/// The plant of `seed`'s truth: `(true sensor poses, 25 °C biases)`, for the estimator.
pub fn true_sensors(seed: u64) -> (Vec<kinematics::SensorPose>, Vec<nalgebra::Vector3<f64>>) {
    let plant = Plant::new(PlantConfig {
        seed,
        ..PlantConfig::default()
    })
    .expect("plant config");
    let t = plant.truth();
    (t.true_poses.clone(), t.bias.clone())
}
