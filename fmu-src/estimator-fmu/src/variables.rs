//! The variables table of `JointStateEstimator` for n joints (`1 ≤ n ≤` [`MAX_JOINTS`]):
//! declared once; the XML, the GUID and every value-reference check come from here. The names
//! are the same for every n (`q_meas[i]`, `acc[i].x`, `q_hat[i]`, … for i = 1..n); [`table`]
//! is the default robot's (n = 7, the committed `modelDescription/JointStateEstimator.xml`).

use estimator::EstimatorKind;
use estimator::calibration::PARAMETERS;
use estimator::{ConfigError, EstimatorConfig, MAX_JOINTS};
use fmi2::{
    BooleanVar, EnumType, IntegerVar, Interface, InterfaceBuilder, RealBlock, RealVar, StringVar,
    Var,
};
use kinematics::RobotPreset;
use kinematics::SensorPose;
use nalgebra::Vector3;
use std::sync::OnceLock;

/// The default robot's joint count (the Table I arm): the n of [`table`].
pub const DEFAULT_JOINTS: usize = 7;
const AXES: [&str; 3] = ["x", "y", "z"];

/// Start values of the per-joint parameters and inputs of a table (each vector one entry per
/// joint).
#[derive(Debug, Clone, PartialEq)]
pub struct JointDefaults {
    /// `acc_pose[i].*`: the nominal sensor mounting.
    pub sensor_poses: Vec<SensorPose>,
    /// `acc_bias[i].*`: the nominal sensor biases.
    pub sensor_biases: Vec<Vector3<f64>>,
    /// `q_meas[i]`: the initial joint positions.
    pub initial_q: Vec<f64>,
    /// `robot`: a preset's name, or `custom` (the chain an FMU packed for a robot carries).
    pub robot: String,
    /// `sensor_mounted[i]`: which links carry a sensor (issue 14).
    pub sensor_mounted: Vec<bool>,
}

impl JointDefaults {
    /// The default robot's: the plant's nominal mounting, the estimator's default nominal
    /// biases and the plant's initial posture.
    pub fn default_robot() -> Self {
        Self {
            sensor_poses: plant::default_nominal_poses().to_vec(),
            sensor_biases: EstimatorConfig::default().sensor_biases,
            initial_q: plant::DEFAULT_INITIAL_Q.to_vec(),
            robot: "table_one".to_owned(),
            sensor_mounted: vec![true; DEFAULT_JOINTS],
        }
    }

    /// Neutral start values for `n` joints: every sensor at its joint's origin with the link's
    /// axes (`d = θ = r = α = 0`), no bias, the joints at 0 (for a robot other than the
    /// default, whose own values come with its description).
    pub fn neutral(n: usize) -> Self {
        Self {
            sensor_poses: vec![
                SensorPose {
                    d: 0.0,
                    theta: 0.0,
                    r: 0.0,
                    alpha: 0.0,
                };
                n
            ],
            sensor_biases: vec![Vector3::zeros(); n],
            initial_q: vec![0.0; n],
            robot: "custom".to_owned(),
            sensor_mounted: vec![true; n],
        }
    }

    /// The joint count n.
    pub fn joint_count(&self) -> usize {
        self.initial_q.len()
    }
}

/// Four Real parameters per sensor: the paper's DH form (d_S, θ_S, r_S, α_S).
#[derive(Debug, Clone, Copy, PartialEq)]
#[allow(missing_docs)]
pub struct PoseBlock {
    pub d: RealBlock,
    pub theta: RealBlock,
    pub r: RealBlock,
    pub alpha: RealBlock,
}

/// The calibration-mode outputs, per sensor.
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
pub struct CalBlock {
    pub d: RealBlock,
    pub theta: RealBlock,
    pub r: RealBlock,
    pub alpha: RealBlock,
    pub bias: [RealBlock; 3],
    /// Standard deviations of [d, θ, r, α, b_x, b_y, b_z].
    pub std: [RealBlock; PARAMETERS],
    pub observable: Vec<IntegerVar>,
    pub converged: Vec<BooleanVar>,
}

/// Handles of every variable of a table for n joints (every block of length n).
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
pub struct Vars {
    /// The joint count n.
    pub n: usize,
    pub estimator: IntegerVar,
    pub mode: IntegerVar,
    pub calibration_output_file: StringVar,
    pub calibration_sensor_cutoff: RealVar,
    pub calibration_method: IntegerVar,
    pub robot: IntegerVar,
    pub config_json: StringVar,
    pub calibration_file: StringVar,
    pub pose: PoseBlock,
    pub bias: [RealBlock; 3],
    pub sigma_q: RealVar,
    pub sigma_a: RealVar,
    pub encoder_lag: RealVar,
    pub snap_density: RealVar,
    pub kf_snap_density: RealVar,
    pub bias_random_walk_density: RealVar,
    pub bias_states: BooleanVar,
    pub initial_std_q: RealVar,
    pub initial_std_qd: RealVar,
    pub initial_std_qdd: RealVar,
    pub initial_std_qddd: RealVar,
    pub initial_std_bias: RealVar,
    pub butterworth_velocity_cutoff: RealVar,
    pub butterworth_acceleration_cutoff: RealVar,
    // inputs
    pub q_meas: RealBlock,
    pub acc: [RealBlock; 3],
    pub q_ref: RealBlock,
    pub qd_ref: RealBlock,
    pub qdd_ref: RealBlock,
    pub calibration_joint: IntegerVar,
    // outputs
    pub q_hat: RealBlock,
    pub qd_hat: RealBlock,
    pub qdd_hat: RealBlock,
    pub q_std: RealBlock,
    pub qd_std: RealBlock,
    pub qdd_std: RealBlock,
    pub bias_hat: [RealBlock; 3],
    pub skipped_updates: IntegerVar,
    pub resets: IntegerVar,
    pub cal: CalBlock,
    // issue 15 (appended: the earlier value references stay)
    pub use_gyro: BooleanVar,
    pub sigma_g: RealVar,
    pub fault_detection: BooleanVar,
    pub false_alarm_rate: RealVar,
    pub recovery_time: RealVar,
    pub gyro: [RealBlock; 3],
    pub sensor_ok: Vec<BooleanVar>,
    pub gyro_ok: Vec<BooleanVar>,
    pub isolated_sensors: IntegerVar,
    /// Issue 13: `smoother_lag` and the smoothed outputs at `t − smoother_lag`.
    pub smoother_lag: RealVar,
    pub q_smooth: RealBlock,
    pub qd_smooth: RealBlock,
    pub qdd_smooth: RealBlock,
    pub q_smooth_std: RealBlock,
    pub qd_smooth_std: RealBlock,
    pub qdd_smooth_std: RealBlock,
    /// Issue 14: `sensor_mounted[i]`, i = 1..n.
    pub sensor_mounted: Vec<BooleanVar>,
    /// Issue 13: self-calibrating standard deviations.
    pub adaptive_std: BooleanVar,
    pub adaptive_std_window: RealVar,
}

const DOC: &str = include_str!("../documentation.html");

/// The item `robot` takes for the chain the FMU was packed for (`resources/robot.json`).
pub const CUSTOM_ROBOT: &str = "custom";

/// `estimator` (Enumeration `EstimatorKind`): 1 ekf, 2 kf, 3 fd, 4 fd_butterworth, 5 ca_kf,
/// 6 savitzky_golay, 7 levant, 8 ekf_full (the order of [`EstimatorKind::ALL`]; the names are
/// [`EstimatorKind::as_str`]).
pub fn estimator_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        let items: Vec<(&str, &str)> = EstimatorKind::ALL
            .iter()
            .map(|k| {
                (
                    k.as_str(),
                    match k {
                        EstimatorKind::Ekf => {
                            "EKF chain on encoder + link accelerometers (the paper's method)"
                        }
                        EstimatorKind::Kf => "constant-jerk Kalman filter on the encoder alone",
                        EstimatorKind::Fd => "backward differences of the encoder",
                        EstimatorKind::FdButterworth => {
                            "backward differences + 2nd-order Butterworth low-pass"
                        }
                        EstimatorKind::CaKf => {
                            "constant-acceleration Kalman filter on the encoder alone"
                        }
                        EstimatorKind::SavitzkyGolay => "causal Savitzky-Golay differentiator",
                        EstimatorKind::Levant => "Levant's robust exact differentiator, order 2",
                        EstimatorKind::EkfFull => {
                            "one EKF over all joints, every encoder and accelerometer axis, exact chain Jacobian"
                        }
                    },
                )
            })
            .collect();
        EnumType::new("EstimatorKind", "The estimator that runs", &items)
    })
}

/// `mode` (Enumeration `EstimatorMode`): 1 estimate, 2 calibrate.
pub fn mode_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "EstimatorMode",
            "What the estimator does",
            &[
                ("estimate", "run the estimator"),
                (
                    "calibrate",
                    "also calibrate each accelerometer's mounting and bias while its joint is excited",
                ),
            ],
        )
    })
}

/// `calibration.method` (Enumeration `CalibrationMethod`): 1 tracked, 2 single_joint.
pub fn calibration_method_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "CalibrationMethod",
            "How calibrate mode models each link's motion",
            &[
                (
                    "tracked",
                    "every link's motion from all joints' references by forward kinematics",
                ),
                (
                    "single_joint",
                    "the paper's: only the excited joint's motion, in its own window",
                ),
            ],
        )
    })
}

/// `robot` (Enumeration `EstimatorRobot`): 1 table_one, 2 panda (the presets, in the order of
/// [`RobotPreset::ALL`]), 3 custom (the chain the FMU was packed for).
pub fn robot_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        let mut items: Vec<(&str, &str)> = RobotPreset::ALL
            .iter()
            .map(|p| {
                (
                    p.as_str(),
                    match p {
                        RobotPreset::TableOne => "the paper's Table I arm (KUKA LWR4+-like)",
                        RobotPreset::Panda => "Franka Emika Panda",
                    },
                )
            })
            .collect();
        items.push((
            CUSTOM_ROBOT,
            "the robot this FMU was packed for (resources/robot.json)",
        ));
        EnumType::new("EstimatorRobot", "The kinematic chain (EKF)", &items)
    })
}

/// The default robot's table (n = 7, [`JointDefaults::default_robot`]), built once.
pub fn table() -> &'static (Interface, Vars) {
    static T: OnceLock<(Interface, Vars)> = OnceLock::new();
    T.get_or_init(|| build(&JointDefaults::default_robot()))
}

/// The table for `n` joints: the default robot's start values for n = 7 (the same table as
/// [`table`]), [`JointDefaults::neutral`] otherwise.
///
/// # Errors
/// [`ConfigError::JointCount`] unless `1 ≤ n ≤` [`MAX_JOINTS`].
pub fn table_for(n: usize) -> Result<(Interface, Vars), ConfigError> {
    if n == DEFAULT_JOINTS {
        table_with(&JointDefaults::default_robot())
    } else {
        table_with(&JointDefaults::neutral(n))
    }
}

/// The table for `defaults.joint_count()` joints with these per-joint start values.
///
/// # Errors
/// [`ConfigError::JointCount`] unless `1 ≤ n ≤` [`MAX_JOINTS`]; [`ConfigError::Length`]
/// unless every vector of `defaults` has n entries.
pub fn table_with(defaults: &JointDefaults) -> Result<(Interface, Vars), ConfigError> {
    let n = defaults.joint_count();
    if !(1..=MAX_JOINTS).contains(&n) {
        return Err(ConfigError::JointCount { field: "robot", n });
    }
    let lengths = [
        ("sensor_poses", defaults.sensor_poses.len()),
        ("sensor_biases", defaults.sensor_biases.len()),
        ("sensor_mounted", defaults.sensor_mounted.len()),
    ];
    for (field, len) in lengths {
        if len != n {
            return Err(ConfigError::Length {
                field,
                len,
                joints: n,
            });
        }
    }
    Ok(build(defaults))
}

fn real_p(
    b: &mut InterfaceBuilder,
    name: &str,
    start: f64,
    unit: Option<&str>,
    what: &str,
) -> RealVar {
    let v = Var::real_parameter(name, start).description(what);
    b.real(match unit {
        Some(u) => v.unit(u),
        None => v,
    })
}

/// The table for the checked `defaults` (n = `defaults.joint_count()`).
fn build(defaults: &JointDefaults) -> (Interface, Vars) {
    let n = defaults.joint_count();
    let c = EstimatorConfig::default();
    let nominal = &defaults.sensor_poses;
    let mut b = InterfaceBuilder::new(
        "JointStateEstimator",
        &format!(
            "Joint position, velocity and acceleration estimation for a {n}-joint arm: the decentralised EKF chain of Birjandi, Kühn, Haddadin (IROS 2019) fusing encoders with one accelerometer per link, its constant-jerk KF, and encoder-only baselines"
        ),
    );
    b.documentation(DOC);
    b.default_experiment(0.0, 20.0, 1e-3);
    let estimator = b.integer(Var::enumeration_parameter("estimator", estimator_type(), c.kind.as_str()).description(
        "Estimator: ekf (encoder + accelerometers, the paper's method) | kf (constant-jerk KF, encoder only) | fd (backward differences) | fd_butterworth | ca_kf | savitzky_golay | levant | ekf_full (one EKF over all joints, every sensor)",
    ));
    let mode = b.integer(Var::enumeration_parameter("mode", mode_type(), "estimate").description(
        "estimate: run the estimator | calibrate: also calibrate each accelerometer's mounting and bias while its joint is excited (inputs q_ref[i], qd_ref[i], qdd_ref[i], calibration_joint; outputs cal[i].*)",
    ));
    let calibration_output_file = b.string(Var::string_parameter("calibration.output_file", "").description(
        "Calibrate mode: path of the calibration file (JSON, format qddot-calibration/1) written each time a sensor is solved and at fmi2Terminate; empty: none",
    ));
    let calibration_sensor_cutoff = b.real(
        Var::real_parameter("calibration.sensor_cutoff", 300.0)
            .unit("Hz")
            .description("Calibrate mode: cut-off of the accelerometer's own 2nd-order low-pass, applied to the modelled readings (0: off)"),
    );
    let calibration_method = b.integer(Var::enumeration_parameter("calibration.method", calibration_method_type(), "tracked").description(
        "Calibrate mode: tracked (every link's motion from all joints' references by forward kinematics; default) | single_joint (the paper's: only the excited joint's motion, in its own window)",
    ));
    let robot = b.integer(
        Var::enumeration_parameter("robot", robot_type(), defaults.robot.as_str()).description(
            "Kinematic chain (EKF): table_one | panda | custom (the robot this FMU was packed for, resources/robot.json); any other chain goes in config_json",
        ),
    );
    let config_json = b.string(Var::string_parameter("config_json", "").description(
        "Complete estimator configuration as JSON (schema: estimator::EstimatorConfig); replaces every other parameter when not empty",
    ));
    let calibration_file = b.string(Var::string_parameter("calibration_file", "").description(
        "Path of a calibration file (JSON written by calibration) whose sensor poses and biases replace acc_pose[i].* and acc_bias[i].*; empty: use the parameters",
    ));
    let sensor = |b: &mut InterfaceBuilder,
                  field: &str,
                  unit: &str,
                  what: &str,
                  f: &dyn Fn(usize) -> f64| {
        b.reals(n, |i| {
            Var::real_parameter(format!("acc_pose[{i}].{field}"), f(i - 1))
                .unit(unit)
                .description(format!(
                    "{what} of the accelerometer on link {i} (paper eq. 7)"
                ))
        })
    };
    let pose = PoseBlock {
        d: sensor(
            &mut b,
            "d",
            "m",
            "Mounting d_S (offset along the sensor z axis)",
            &|i| nominal[i].d,
        ),
        theta: sensor(
            &mut b,
            "theta",
            "rad",
            "Mounting θ_S (rotation about the sensor z axis)",
            &|i| nominal[i].theta,
        ),
        r: sensor(
            &mut b,
            "r",
            "m",
            "Mounting r_S (offset along the link x axis)",
            &|i| nominal[i].r,
        ),
        alpha: sensor(
            &mut b,
            "alpha",
            "rad",
            "Mounting α_S (twist about the link x axis)",
            &|i| nominal[i].alpha,
        ),
    };
    let bias = std::array::from_fn(|axis| {
        b.reals(n, |i| {
            Var::real_parameter(format!("acc_bias[{i}].{}", AXES[axis]), defaults.sensor_biases[i - 1][axis])
                .unit("m/s2")
                .description(format!(
                    "Nominal bias of the {} axis of the accelerometer on link {i} (initial estimate with bias states)",
                    AXES[axis]
                ))
        })
    });
    let sigma_q = real_p(
        &mut b,
        "sigma_q",
        c.sigma_q,
        Some("rad"),
        "Encoder noise standard deviation (R of the q row)",
    );
    let sigma_a = real_p(
        &mut b,
        "sigma_a",
        c.sigma_a,
        Some("m/s2"),
        "Accelerometer noise standard deviation per axis (R of the accelerometer rows)",
    );
    let encoder_lag = real_p(
        &mut b,
        "encoder_lag",
        c.encoder_lag,
        Some("s"),
        "Time constant of the encoder low-pass modelled in the measurement row (0: off)",
    );
    let snap_density = real_p(
        &mut b,
        "snap_density",
        c.snap_density,
        Some("rad2/s7"),
        "White-snap density S of the EKF's constant-jerk model (Q)",
    );
    let kf_snap_density = real_p(
        &mut b,
        "kf_snap_density",
        c.kf_snap_density,
        Some("rad2/s7"),
        "White-snap density S of the constant-jerk KF",
    );
    let bias_random_walk_density = real_p(
        &mut b,
        "bias_random_walk_density",
        c.bias_random_walk_density,
        Some("m2/s5"),
        "Random-walk density of the accelerometer bias states",
    );
    let bias_states = b.boolean(
        Var::boolean_parameter("bias_states", c.bias_states).description(
            "Estimate accelerometer biases online as random walks (tracks the temperature drift)",
        ),
    );
    let s = &c.initial_std;
    let initial_std_q = real_p(
        &mut b,
        "initial_std.q",
        s.q,
        Some("rad"),
        "Initial standard deviation of q",
    );
    let initial_std_qd = real_p(
        &mut b,
        "initial_std.qd",
        s.qd,
        Some("rad/s"),
        "Initial standard deviation of q̇",
    );
    let initial_std_qdd = real_p(
        &mut b,
        "initial_std.qdd",
        s.qdd,
        Some("rad/s2"),
        "Initial standard deviation of q̈",
    );
    let initial_std_qddd = real_p(
        &mut b,
        "initial_std.qddd",
        s.qddd,
        Some("rad/s3"),
        "Initial standard deviation of the jerk",
    );
    let initial_std_bias = real_p(
        &mut b,
        "initial_std.bias",
        s.bias,
        Some("m/s2"),
        "Initial standard deviation of the bias states",
    );
    let butterworth_velocity_cutoff = real_p(
        &mut b,
        "butterworth.velocity_cutoff",
        c.butterworth_velocity_cutoff,
        Some("Hz"),
        "fd_butterworth: cut-off of the velocity filter",
    );
    let butterworth_acceleration_cutoff = real_p(
        &mut b,
        "butterworth.acceleration_cutoff",
        c.butterworth_acceleration_cutoff,
        Some("Hz"),
        "fd_butterworth: cut-off of the acceleration filter",
    );

    let q_meas = b.reals(n, |i| {
        Var::real_input(format!("q_meas[{i}]"), defaults.initial_q[i - 1])
            .unit("rad")
            .description(format!(
                "Measured link position of joint {i} (NaN/Inf: update skipped)"
            ))
    });
    let acc = std::array::from_fn(|axis| {
        b.reals(n, |i| {
            Var::real_input(format!("acc[{i}].{}", AXES[axis]), 0.0)
                .unit("m/s2")
                .description(format!(
                    "Accelerometer on link {i}, {} axis of the sensor frame (NaN/Inf: update skipped)",
                    AXES[axis]
                ))
        })
    });
    let reference = |b: &mut InterfaceBuilder, name: &str, unit: &str, what: &str| {
        b.reals(n, |i| {
            Var::real_input(format!("{name}[{i}]"), 0.0)
                .unit(unit)
                .description(format!("Calibrate mode: {what} of joint {i} (accurately known: external tracking, or the plant's truth)"))
        })
    };
    let q_ref = reference(&mut b, "q_ref", "rad", "link position");
    let qd_ref = reference(&mut b, "qd_ref", "rad/s", "link velocity");
    let qdd_ref = reference(&mut b, "qdd_ref", "rad/s2", "link acceleration");
    let calibration_joint = b.integer(Var::integer_input("calibration_joint", 0).description(
        format!("Calibrate mode: the joint being excited alone (1..{n}; 0: none). Connect JointTrajectory's excited_joint"),
    ));
    let first_input = q_meas.first_vr;
    let inputs: Vec<u32> = (first_input..first_input + 4 * n as u32).collect();
    let out = |b: &mut InterfaceBuilder, name: &str, unit: &str, what: &str| {
        b.reals(n, |i| {
            Var::real_output(format!("{name}[{i}]"))
                .unit(unit)
                .depends_on(inputs.clone())
                .description(format!("{what}, joint {i}"))
        })
    };
    let q_hat = out(&mut b, "q_hat", "rad", "Estimated link position");
    let qd_hat = out(&mut b, "qd_hat", "rad/s", "Estimated link velocity");
    let qdd_hat = out(&mut b, "qdd_hat", "rad/s2", "Estimated link acceleration");
    let q_std = out(
        &mut b,
        "q_std",
        "rad",
        "Standard deviation of the position estimate",
    );
    let qd_std = out(
        &mut b,
        "qd_std",
        "rad/s",
        "Standard deviation of the velocity estimate",
    );
    let qdd_std = out(
        &mut b,
        "qdd_std",
        "rad/s2",
        "Standard deviation of the acceleration estimate",
    );
    let bias_hat = std::array::from_fn(|axis| {
        b.reals(n, |i| {
            Var::real_output(format!("bias_hat[{i}].{}", AXES[axis]))
                .unit("m/s2")
                .depends_on(inputs.clone())
                .description(format!(
                    "Estimated bias of the {} axis of the accelerometer on link {i}",
                    AXES[axis]
                ))
        })
    });
    let skipped_updates = b.integer(
        Var::integer_output("skipped_updates")
            .depends_on(inputs.clone())
            .description(
                "Sensor updates skipped so far because of non-finite readings (all joints)",
            ),
    );
    let resets = b.integer(
        Var::integer_output("resets")
            .depends_on(inputs.clone())
            .description("Joint filters re-initialised so far (divergence or numeric failure)"),
    );
    let cal_real = |b: &mut InterfaceBuilder, field: &str, unit: &str, what: &str| {
        b.reals(n, |i| {
            Var::real_output(format!("cal[{i}].{field}"))
                .unit(unit)
                .depends_on(vec![])
                .description(format!(
                    "Calibrate mode: {what} of the accelerometer on link {i} (nominal until solved)"
                ))
        })
    };
    let cal = CalBlock {
        d: cal_real(&mut b, "d", "m", "estimated mounting d_S"),
        theta: cal_real(&mut b, "theta", "rad", "estimated mounting θ_S"),
        r: cal_real(&mut b, "r", "m", "estimated mounting r_S"),
        alpha: cal_real(&mut b, "alpha", "rad", "estimated mounting α_S"),
        bias: AXES.map(|ax| {
            cal_real(
                &mut b,
                &format!("bias_{ax}"),
                "m/s2",
                &format!("estimated bias ({ax} axis)"),
            )
        }),
        std: [
            ("std_d", "m"),
            ("std_theta", "rad"),
            ("std_r", "m"),
            ("std_alpha", "rad"),
            ("std_bias_x", "m/s2"),
            ("std_bias_y", "m/s2"),
            ("std_bias_z", "m/s2"),
        ]
        .map(|(f, u)| cal_real(&mut b, f, u, &format!("standard deviation {}", &f[4..]))),
        observable: (0..n).map(|i| {
            b.integer(Var::integer_output(format!("cal[{}].observable", i + 1)).depends_on(vec![]).description(format!(
                "Calibrate mode: bit p set when parameter p of [d, θ, r, α, b_x, b_y, b_z] of sensor {} is determined by the excitation (the others stay at the nominal value)",
                i + 1
            )))
        }).collect(),
        converged: (0..n).map(|i| {
            b.boolean(Var::boolean_output(format!("cal[{}].converged", i + 1)).depends_on(vec![]).description(format!(
                "Calibrate mode: sensor {} has been solved (its window closed and the solution converged)",
                i + 1
            )))
        }).collect(),
    };
    // Issue 15, appended after every earlier variable (their value references stay).
    let use_gyro = b.boolean(
        Var::boolean_parameter("use_gyro", c.use_gyro).description(
            "ekf, ekf_full: fuse the link gyros (inputs gyro[i].*, sensor frame of the accelerometer); ekf: each joint's update gains the gyro row along its axis, with a gyro-bias state; ekf_full: every gyro axis through the whole chain, 3 gyro-bias states per link",
        ),
    );
    let sigma_g = real_p(
        &mut b,
        "sigma_g",
        c.sigma_g,
        Some("rad/s"),
        "Gyro noise standard deviation per axis (R of the gyro rows)",
    );
    let fd = &c.fault_detection;
    let fault_detection = b.boolean(
        Var::boolean_parameter("fault_detection", fd.enabled).description(
            "ekf, ekf_full: watch each accelerometer (and gyro) through its normalised innovations (windowed chi-square and stuck tests, with hysteresis); a sensor found faulty is not used (its joint falls back on its encoder-driven model) until it behaves again for fault_detection.recovery_time",
        ),
    );
    let false_alarm_rate = real_p(
        &mut b,
        "fault_detection.false_alarm_rate",
        fd.false_alarm_rate,
        None,
        "Nominal false-alarm probability of one window test of the fault detection (sets the chi-square threshold)",
    );
    let recovery_time = real_p(
        &mut b,
        "fault_detection.recovery_time",
        fd.recovery_time,
        Some("s"),
        "Time a faulty sensor must pass every test before it is used again",
    );
    let gyro = std::array::from_fn(|axis| {
        b.reals(n, |i| {
            Var::real_input(format!("gyro[{i}].{}", AXES[axis]), 0.0)
                .unit("rad/s")
                .description(format!(
                    "Gyro on link {i}, {} axis of the accelerometer's sensor frame (use_gyro; NaN/Inf: not used this step)",
                    AXES[axis]
                ))
        })
    });
    let gyro_blocks: &[RealBlock; 3] = &gyro;
    let mut all_inputs = inputs.clone();
    for g in gyro_blocks {
        all_inputs.extend(g.first_vr..g.first_vr + n as u32);
    }
    let sensor_ok = (1..=n)
        .map(|i| {
            b.boolean(
                Var::boolean_output(format!("sensor_ok[{i}]"))
                    .depends_on(all_inputs.clone())
                    .description(format!(
                        "The accelerometer of link {i} is in use (false: isolated by the fault detection)"
                    )),
            )
        })
        .collect();
    let gyro_ok = (1..=n)
        .map(|i| {
            b.boolean(
                Var::boolean_output(format!("gyro_ok[{i}]"))
                    .depends_on(all_inputs.clone())
                    .description(format!(
                        "The gyro of link {i} is in use (false: isolated by the fault detection; true without gyros)"
                    )),
            )
        })
        .collect();
    let isolated_sensors = b.integer(
        Var::integer_output("isolated_sensors")
            .depends_on(all_inputs.clone())
            .description("Sensors (accelerometers and gyros) isolated by the fault detection now"),
    );
    // Issue 13, appended after every earlier variable.
    let smoother_lag = real_p(
        &mut b,
        "smoother_lag",
        c.smoother_lag,
        Some("s"),
        "Fixed-lag smoothing (kf, ekf, ekf_full; 0 = off, up to 0.1): the *_smooth outputs are the estimate of the state at t - smoother_lag, smoothed by RTS over the last smoother_lag (delayed by it); with 0 they equal the filtered outputs",
    );
    let smooth_out = |b: &mut InterfaceBuilder, name: &str, unit: &str, what: &str| {
        b.reals(n, |i| {
            Var::real_output(format!("{name}[{i}]"))
                .unit(unit)
                .depends_on(all_inputs.clone())
                .description(format!("{what}, joint {i}, at t - smoother_lag (delayed)"))
        })
    };
    let q_smooth = smooth_out(&mut b, "q_smooth", "rad", "Smoothed link position");
    let qd_smooth = smooth_out(&mut b, "qd_smooth", "rad/s", "Smoothed link velocity");
    let qdd_smooth = smooth_out(&mut b, "qdd_smooth", "rad/s2", "Smoothed link acceleration");
    let q_smooth_std = smooth_out(
        &mut b,
        "q_smooth_std",
        "rad",
        "Standard deviation of the smoothed position",
    );
    let qd_smooth_std = smooth_out(
        &mut b,
        "qd_smooth_std",
        "rad/s",
        "Standard deviation of the smoothed velocity",
    );
    let qdd_smooth_std = smooth_out(
        &mut b,
        "qdd_smooth_std",
        "rad/s2",
        "Standard deviation of the smoothed acceleration",
    );
    // Issue 14, appended after every earlier variable.
    let sensor_mounted = (1..=n)
        .map(|i| {
            b.boolean(
                Var::boolean_parameter(format!("sensor_mounted[{i}]"), defaults.sensor_mounted[i - 1])
                    .description(format!(
                        "Link {i} carries a sensor (ekf, ekf_full). false: inputs acc[{i}].* and gyro[{i}].* are ignored (never read, no invalid-reading count, no fault detection); ekf runs joint {i} on its encoder alone (the kf_snap_density model) and hands on a model-based virtual sensor; ekf_full has no rows for the link (sensors further out still see joint {i})"
                    )),
            )
        })
        .collect();
    // Issue 13 (honest standard deviations), appended after every earlier variable.
    let adaptive_std = b.boolean(
        Var::boolean_parameter("adaptive_std", c.adaptive_std).description(
            "Self-calibrating standard deviations (kf, ekf, ekf_full; needs smoother_lag > 0, 0.05 s recommended): per joint, every *_std and *_smooth_std output of q, qd, qdd is scaled by sqrt(mean (x_f - x_s)^2 / mean (P_f - P_s)) of the smoother's corrections over the last adaptive_std_window; the estimates are unchanged; the scale is 1 until the run is one window old",
        ),
    );
    let adaptive_std_window = real_p(
        &mut b,
        "adaptive_std_window",
        c.adaptive_std_window,
        Some("s"),
        "Time constant of adaptive_std's exponentially weighted averages (> 0)",
    );
    let vars = Vars {
        n,
        estimator,
        mode,
        calibration_output_file,
        calibration_sensor_cutoff,
        calibration_method,
        robot,
        config_json,
        calibration_file,
        pose,
        bias,
        sigma_q,
        sigma_a,
        encoder_lag,
        snap_density,
        kf_snap_density,
        bias_random_walk_density,
        bias_states,
        initial_std_q,
        initial_std_qd,
        initial_std_qdd,
        initial_std_qddd,
        initial_std_bias,
        butterworth_velocity_cutoff,
        butterworth_acceleration_cutoff,
        q_meas,
        acc,
        q_ref,
        qd_ref,
        qdd_ref,
        calibration_joint,
        q_hat,
        qd_hat,
        qdd_hat,
        q_std,
        qd_std,
        qdd_std,
        bias_hat,
        skipped_updates,
        resets,
        cal,
        use_gyro,
        sigma_g,
        fault_detection,
        false_alarm_rate,
        recovery_time,
        gyro,
        sensor_ok,
        gyro_ok,
        isolated_sensors,
        smoother_lag,
        q_smooth,
        qd_smooth,
        qdd_smooth,
        q_smooth_std,
        qd_smooth_std,
        qdd_smooth_std,
        sensor_mounted,
        adaptive_std,
        adaptive_std_window,
    };
    (b.build(), vars)
}
