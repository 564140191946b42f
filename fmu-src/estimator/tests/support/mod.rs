//! The seeded accuracy study driven step by step, shared by the integration tests: the
//! Table I arm (`PlantConfig::default()`, every sensor effect on) following the default
//! multi-sine of the same seed, 1 kHz; or the Panda (the plant's preset with its default drives
//! and the default sensor mounting, the multi-sine of `TrajectorySetup::from_limits` of its
//! limits, home at mid-range), as `tests/accuracy.rs`'s `full_study`.

#![allow(dead_code)] // each test file uses part of it

use estimator::{ChainSpec, EstimatorConfig};
use kinematics::RobotPreset;
use plant::{JointVector, Plant, PlantConfig, PlantInputs, PlantOutputs};
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

/// The study's step \[s\].
pub const H: f64 = 1e-3;

/// One robot's study of `seed`: the plant and the trajectory.
#[derive(Debug, Clone)]
pub struct Study {
    pub robot: RobotPreset,
    pub plant: PlantConfig,
    pub trajectory: MultiSineConfig,
}

impl Study {
    /// The study of `robot` (Table I or the Panda) with plant and trajectory seed `seed`.
    pub fn new(robot: RobotPreset, seed: u64) -> Self {
        let mut s = Self {
            robot,
            plant: PlantConfig {
                seed,
                ..PlantConfig::default()
            },
            trajectory: MultiSineConfig::default(),
        };
        if robot == RobotPreset::Panda {
            let l = kinematics::presets::joint_limits_panda();
            let setup = trajectory::TrajectorySetup::from_limits(trajectory::JointLimits {
                q_min: l.q_min.to_vec(),
                q_max: l.q_max.to_vec(),
                qd_max: l.qd_max.to_vec(),
                qdd_max: l.qdd_max.to_vec(),
                qddd_max: Some(l.qddd_max.to_vec()),
            })
            .expect("panda setup");
            s.plant.robot = plant::Robot::Preset(robot);
            s.plant.initial_q = setup.home.clone();
            s.trajectory = MultiSineConfig::for_setup(&setup);
        }
        s.trajectory.seed = seed;
        s
    }

    /// The estimator configuration of `kind` for this robot with the plant's true sensor poses
    /// and 25 °C biases.
    pub fn estimator(&self, kind: estimator::EstimatorKind) -> EstimatorConfig {
        let plant = Plant::new(self.plant.clone()).expect("plant config");
        let t = plant.truth();
        EstimatorConfig {
            chain: ChainSpec::Preset(self.robot),
            sensor_poses: t.true_poses.clone(),
            sensor_biases: t.bias.clone(),
            ..EstimatorConfig::with_kind(kind)
        }
    }

    /// Run it for `duration` s; `each(k, &outputs)` after every step.
    pub fn drive(&self, duration: f64, mut each: impl FnMut(usize, &PlantOutputs)) {
        let mut plant = Plant::new(self.plant.clone()).expect("plant config");
        let traj = Trajectory::new(TrajectoryConfig::MultiSine(self.trajectory.clone()))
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
}

/// The Table I study of `seed` driven (`Study::drive`).
pub fn drive(config: PlantConfig, duration: f64, each: impl FnMut(usize, &PlantOutputs)) {
    let mut s = Study::new(RobotPreset::TableOne, config.seed);
    s.plant = config;
    s.drive(duration, each);
}

/// The Table I plant of `seed`'s truth: `(true sensor poses, 25 °C biases)`, for the estimator.
pub fn true_sensors(seed: u64) -> (Vec<kinematics::SensorPose>, Vec<nalgebra::Vector3<f64>>) {
    let c = Study::new(RobotPreset::TableOne, seed).estimator(estimator::EstimatorKind::Ekf);
    (c.sensor_poses, c.sensor_biases)
}
