//! qddot's three FMUs and the names the studies give them: crates, model identifiers,
//! instance names, the default robot's joint count, the sensor fields.

/// One FMU crate of the workspace.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FmuCrate {
    /// Cargo package name.
    pub package: &'static str,
    /// `[lib] name` (the library is `lib<lib_name>.so`).
    pub lib_name: &'static str,
    /// `modelIdentifier` (the FMU and its binary are named after it).
    pub model_identifier: &'static str,
}

impl FmuCrate {
    /// `<model identifier>.fmu`, the name of the packed FMU.
    pub fn file_name(self) -> String {
        format!("{}.fmu", self.model_identifier)
    }
}

/// The trajectory generator FMU.
pub const TRAJECTORY: FmuCrate = FmuCrate {
    package: "trajectory-fmu",
    lib_name: "trajectory_fmu",
    model_identifier: "JointTrajectory",
};
/// The plant FMU.
pub const PLANT: FmuCrate = FmuCrate {
    package: "plant-fmu",
    lib_name: "plant_fmu",
    model_identifier: "FlexibleJointArm",
};
/// The estimator FMU.
pub const ESTIMATOR: FmuCrate = FmuCrate {
    package: "estimator-fmu",
    lib_name: "estimator_fmu",
    model_identifier: "JointStateEstimator",
};
/// All three, in build order.
pub const OUR_FMUS: [FmuCrate; 3] = [TRAJECTORY, PLANT, ESTIMATOR];

/// Joints of the DEFAULT robot (the Table I arm the committed `modelDescription/` describe).
/// The systems, the demo, the calibration and the scoring take the joint count of the packed
/// FMUs instead ([`crate::systems::joint_count`]): FMUs packed for another robot have 1 to 12.
pub const JOINTS: usize = 7;

/// Instance name of the trajectory in every system.
pub const TRAJECTORY_INSTANCE: &str = "trajectory";
/// Instance name of the plant in every system.
pub const PLANT_INSTANCE: &str = "plant";
/// Instance name of the calibrating estimator in `calibration.ssp`.
pub const CALIBRATOR_INSTANCE: &str = "calibrator";

/// The estimator instances of the default system; each instance is named after the value of
/// its `estimator` parameter.
pub const ESTIMATORS: [&str; 4] = ["ekf", "kf", "fd_butterworth", "fd"];

/// The EKF of the study system with the calibrated sensors (default.ssp's `ekf`).
pub const EKF_CALIBRATED: &str = "ekf";
/// The EKF of the study system with the plant's true sensors.
pub const EKF_TRUE: &str = "ekf_true";
/// The EKF of the study system with the nominal sensors.
pub const EKF_NOMINAL: &str = "ekf_nominal";
/// The full-chain EKF of the study system (`estimator = ekf_full`), with the plant's true
/// sensors.
pub const EKF_FULL: &str = "ekf_full";
/// The study's chain EKF with fault detection and isolation (`fault_detection = true`, the
/// true sensors), added when the demo injects faults (`demo --fault`).
pub const EKF_FDI: &str = "ekf_fdi";
/// The fixed lag of the study's smoothed estimators \[s\] (their `smoother_lag`).
pub const STUDY_SMOOTHER_LAG: f64 = 0.02;
/// The study instances whose fixed-lag smoother runs ([`STUDY_SMOOTHER_LAG`]): the outputs
/// they share with the others are unchanged by it.
pub const STUDY_SMOOTHED: [&str; 3] = [EKF_TRUE, EKF_FULL, "kf"];
/// The estimator instances of the study system, in table order (`ekf_fdi` only with faults).
pub const STUDY_ESTIMATORS: [&str; 8] = [
    EKF_CALIBRATED,
    EKF_TRUE,
    EKF_NOMINAL,
    EKF_FULL,
    EKF_FDI,
    "kf",
    "fd_butterworth",
    "fd",
];

/// The DH fields of a sensor mounting, in the names both FMUs use (paper eq. 7).
pub const POSE_FIELDS: [&str; 4] = ["d", "theta", "r", "alpha"];
/// Sensor axes.
pub const AXES: [&str; 3] = ["x", "y", "z"];
