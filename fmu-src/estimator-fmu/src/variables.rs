//! The variables table of `JointStateEstimator`: declared once; the XML, the GUID and every
//! value-reference check come from here.

use estimator::EstimatorConfig;
use fmi2::{
    BooleanVar, IntegerVar, Interface, InterfaceBuilder, RealBlock, RealVar, StringVar, Var,
};
use std::sync::OnceLock;

/// Joints.
pub const N: usize = 7;
const AXES: [&str; 3] = ["x", "y", "z"];

/// Four Real parameters per sensor: the paper's DH form (d_S, θ_S, r_S, α_S).
#[derive(Debug, Clone, Copy)]
#[allow(missing_docs)]
pub struct PoseBlock {
    pub d: RealBlock,
    pub theta: RealBlock,
    pub r: RealBlock,
    pub alpha: RealBlock,
}

/// Handles of every variable.
#[derive(Debug)]
#[allow(missing_docs)]
pub struct Vars {
    pub estimator: StringVar,
    pub robot: StringVar,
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
}

const DOC: &str = include_str!("../documentation.html");

/// The table, built once.
pub fn table() -> &'static (Interface, Vars) {
    static T: OnceLock<(Interface, Vars)> = OnceLock::new();
    T.get_or_init(build)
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

fn build() -> (Interface, Vars) {
    let c = EstimatorConfig::default();
    let nominal = plant::default_nominal_poses();
    let mut b = InterfaceBuilder::new(
        "JointStateEstimator",
        "Joint position, velocity and acceleration estimation for a 7-joint arm: the decentralised EKF chain of Birjandi, Kühn, Haddadin (IROS 2019) fusing encoders with one accelerometer per link, its constant-jerk KF, and encoder-only baselines",
    );
    b.documentation(DOC);
    b.default_experiment(0.0, 20.0, 1e-3);
    let estimator = b.string(Var::string_parameter("estimator", c.kind.as_str()).description(
        "Estimator: ekf (encoder + accelerometers, the paper's method) | kf (constant-jerk KF, encoder only) | fd (backward differences) | fd_butterworth | ca_kf | savitzky_golay | levant",
    ));
    let robot = b.string(Var::string_parameter("robot", "table_one").description(
        "Kinematic chain (EKF): table_one | panda; a custom DH table goes in config_json",
    ));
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
        b.reals(N, |i| {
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
        b.reals(N, |i| {
            Var::real_parameter(format!("acc_bias[{i}].{}", AXES[axis]), c.sensor_biases[i - 1][axis])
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

    let q_meas = b.reals(N, |i| {
        Var::real_input(format!("q_meas[{i}]"), plant::DEFAULT_INITIAL_Q[i - 1])
            .unit("rad")
            .description(format!(
                "Measured link position of joint {i} (NaN/Inf: update skipped)"
            ))
    });
    let acc = std::array::from_fn(|axis| {
        b.reals(N, |i| {
            Var::real_input(format!("acc[{i}].{}", AXES[axis]), 0.0)
                .unit("m/s2")
                .description(format!(
                    "Accelerometer on link {i}, {} axis of the sensor frame (NaN/Inf: update skipped)",
                    AXES[axis]
                ))
        })
    });
    let first_input = q_meas.first_vr;
    let inputs: Vec<u32> = (first_input..first_input + 4 * N as u32).collect();
    let out = |b: &mut InterfaceBuilder, name: &str, unit: &str, what: &str| {
        b.reals(N, |i| {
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
        b.reals(N, |i| {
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
    let vars = Vars {
        estimator,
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
        q_hat,
        qd_hat,
        qdd_hat,
        q_std,
        qd_std,
        qdd_std,
        bias_hat,
        skipped_updates,
        resets,
    };
    (b.build(), vars)
}
