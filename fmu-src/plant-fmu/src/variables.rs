//! The variables table of `FlexibleJointArm` for a robot of n joints (1 ≤ n ≤ 12): declared
//! once; the XML, the GUID and every value-reference check come from here. The per-joint
//! variables are `name[i]`, i = 1..n; the table of the default robot (the Table I arm, n = 7,
//! [`table`]) is the one of `modelDescription/FlexibleJointArm.xml`.

use fmi2::{
    BooleanVar, EnumType, IntegerVar, Interface, InterfaceBuilder, RealBlock, RealVar, StringVar,
    Var,
};
use kinematics::{MAX_JOINTS, RobotPreset};
use plant::{
    AccelerometerConfig, ControllerConfig, EncoderConfig, FaultConfig, FaultKind, FaultSensor,
    FrictionConfig, GyroConfig, JointConfig, PlantConfig, PlantError, Robot, TemperatureConfig,
    TorqueSensorConfig,
};
use std::sync::OnceLock;

/// Four Real parameters per sensor: the paper's DH form (d_S, θ_S, r_S, α_S).
#[derive(Debug, Clone, Copy)]
pub struct PoseBlock {
    /// d_S [m] per link.
    pub d: RealBlock,
    /// θ_S [rad] per link.
    pub theta: RealBlock,
    /// r_S [m] per link.
    pub r: RealBlock,
    /// α_S [rad] per link.
    pub alpha: RealBlock,
}

/// Handles of every variable (they depend on n alone, not on the start values).
#[derive(Debug, Clone)]
#[allow(missing_docs)]
pub struct Vars {
    /// The number of joints n: every per-joint block has n entries.
    pub n: usize,
    // general
    pub robot: IntegerVar,
    pub seed: IntegerVar,
    pub config_json: StringVar,
    pub internal_step: RealVar,
    pub integrator: IntegerVar,
    pub initial_q: RealBlock,
    // joints
    pub stiffness: RealBlock,
    pub damping_ratio: RealVar,
    pub friction_enabled: BooleanVar,
    pub friction_viscous: RealBlock,
    pub friction_coulomb: RealBlock,
    // controller
    pub controller_enabled: BooleanVar,
    pub kp: RealBlock,
    pub kd: RealBlock,
    pub feedforward: IntegerVar,
    // encoder and torque sensor
    pub encoder_bits: IntegerVar,
    pub encoder_noise_lsb: RealVar,
    pub encoder_cutoff: RealVar,
    pub encoder_noise: BooleanVar,
    pub encoder_filter: BooleanVar,
    pub encoder_quantization: BooleanVar,
    pub encoder_saturation: BooleanVar,
    pub torque_sigma: RealVar,
    pub torque_noise: BooleanVar,
    // accelerometers
    pub nominal: PoseBlock,
    pub true_pose: PoseBlock,
    pub acc_zero_g: RealVar,
    pub acc_sensitivity: RealVar,
    pub acc_tempco: RealVar,
    pub acc_offset_drift: RealVar,
    pub acc_bias_max: RealVar,
    pub acc_noise_density: RealBlock,
    pub acc_cutoff: RealVar,
    pub acc_range: RealVar,
    pub acc_noise: BooleanVar,
    pub acc_filter: BooleanVar,
    pub acc_temperature_effects: BooleanVar,
    pub acc_bias: BooleanVar,
    pub acc_saturation: BooleanVar,
    pub temperature_varying: BooleanVar,
    pub temperature_mean: RealVar,
    pub temperature_amplitude: RealVar,
    pub temperature_frequency: RealVar,
    // calculated parameters (truth for scoring calibration)
    pub true_bias: [RealBlock; 3],
    // inputs
    pub q_d: RealBlock,
    pub qd_d: RealBlock,
    pub qdd_d: RealBlock,
    pub tau_ext: RealBlock,
    // outputs
    pub q_meas: RealBlock,
    pub theta_meas: RealBlock,
    pub tau_j_meas: RealBlock,
    pub acc: [RealBlock; 3],
    pub q: RealBlock,
    pub qd: RealBlock,
    pub qdd: RealBlock,
    pub temperature: RealVar,
    // gyroscopes (declared after the variables above, whose value references they keep)
    pub gyro_enabled: BooleanVar,
    pub gyro_noise_density: RealBlock,
    pub gyro_bias_max: RealVar,
    pub gyro_bias_random_walk: RealVar,
    pub gyro_offset_drift: RealVar,
    pub gyro_cutoff: RealVar,
    pub gyro_range: RealVar,
    pub gyro_noise: BooleanVar,
    pub gyro_filter: BooleanVar,
    pub gyro_bias: BooleanVar,
    pub gyro_random_walk: BooleanVar,
    pub gyro_temperature_effects: BooleanVar,
    pub gyro_saturation: BooleanVar,
    // faults, one slot per link
    pub fault_sensor: Vec<IntegerVar>,
    pub fault_kind: Vec<IntegerVar>,
    pub fault_time: RealBlock,
    pub fault_size: RealBlock,
    pub fault_duration: RealBlock,
    // gyro outputs
    pub gyro: [RealBlock; 3],
}

const DOC: &str = include_str!("../documentation.html");

/// The table of the default robot (the Table I arm, 7 joints, the start values of
/// `PlantConfig::default()`), built once: the FMU's interface
/// (`modelDescription/FlexibleJointArm.xml`).
pub fn table() -> &'static (Interface, Vars) {
    static T: OnceLock<(Interface, Vars)> = OnceLock::new();
    T.get_or_init(|| build(&PlantConfig::default()))
}

/// The table of a robot whose configuration defaults are `defaults` (n from its robot; the
/// parameters' start values from its fields): for `PlantConfig::default()` the table of
/// [`table`]. For a custom robot the `robot` parameter's start value is `"custom"`.
///
/// # Errors
/// As [`PlantConfig::validate`] (in particular a per-joint vector without n entries).
pub fn table_with(defaults: &PlantConfig) -> Result<(Interface, Vars), PlantError> {
    defaults.validate()?;
    Ok(build(defaults))
}

/// The table of n joints: the variables of [`table_with`] for an n-joint robot, with
/// placeholder start values: the default configuration's, joint by joint, the seventh joint's
/// for joints beyond it (so for n = 7 exactly [`table`]'s); `robot` starts at `"table_one"`
/// for n = 7, at `"custom"` otherwise. A robot's own table, with its own start values, is
/// [`table_with`]'s.
///
/// # Panics
/// Unless 1 ≤ n ≤ 12 (`kinematics::MAX_JOINTS`).
pub fn table_for(n: usize) -> (Interface, Vars) {
    assert!(
        (1..=MAX_JOINTS).contains(&n),
        "a FlexibleJointArm has 1 to {MAX_JOINTS} joints, not {n}"
    );
    if n == 7 {
        return build(&PlantConfig::default());
    }
    let mut c = PlantConfig::default();
    let fit = |v: &mut Vec<f64>| {
        let last = v[v.len() - 1];
        v.resize(n, last);
    };
    fit(&mut c.initial_q);
    fit(&mut c.joint.stiffness);
    fit(&mut c.friction.viscous);
    fit(&mut c.friction.coulomb);
    fit(&mut c.controller.kp);
    fit(&mut c.controller.kd);
    let a = &mut c.accelerometer;
    for poses in [&mut a.nominal_poses, &mut a.true_poses] {
        let last = poses[poses.len() - 1];
        poses.resize(n, last);
    }
    build_n(&c, n, "custom")
}

/// The handles of the table of n joints ([`table_for`]'s `Vars`, which depend on n alone),
/// built once per n; `None` unless 1 ≤ n ≤ 12.
pub fn vars_for(n: usize) -> Option<&'static Vars> {
    static V: [OnceLock<Vars>; MAX_JOINTS] = [const { OnceLock::new() }; MAX_JOINTS];
    let cell = V.get(n.checked_sub(1)?)?;
    Some(cell.get_or_init(|| {
        if n == 7 {
            table().1.clone()
        } else {
            table_for(n).1
        }
    }))
}

const AXES: [&str; 3] = ["x", "y", "z"];

fn joint_reals(
    b: &mut InterfaceBuilder,
    name: &str,
    start: &[f64],
    unit: &str,
    what: &str,
) -> RealBlock {
    b.reals(start.len(), |i| {
        Var::real_parameter(format!("{name}[{i}]"), start[i - 1])
            .unit(unit)
            .description(format!("{what}, joint {i}"))
    })
}

fn poses(
    b: &mut InterfaceBuilder,
    prefix: &str,
    p: &[kinematics::SensorPose],
    what: &str,
) -> PoseBlock {
    let d: Vec<f64> = p.iter().map(|p| p.d).collect();
    let theta: Vec<f64> = p.iter().map(|p| p.theta).collect();
    let r: Vec<f64> = p.iter().map(|p| p.r).collect();
    let alpha: Vec<f64> = p.iter().map(|p| p.alpha).collect();
    PoseBlock {
        d: sensor_reals(
            b,
            prefix,
            "d",
            &d,
            "m",
            &format!("{what} d_S (offset along the sensor z axis, paper eq. 7)"),
        ),
        theta: sensor_reals(
            b,
            prefix,
            "theta",
            &theta,
            "rad",
            &format!("{what} θ_S (rotation about the sensor z axis)"),
        ),
        r: sensor_reals(
            b,
            prefix,
            "r",
            &r,
            "m",
            &format!("{what} r_S (offset along the link x axis)"),
        ),
        alpha: sensor_reals(
            b,
            prefix,
            "alpha",
            &alpha,
            "rad",
            &format!("{what} α_S (twist about the link x axis)"),
        ),
    }
}

fn sensor_reals(
    b: &mut InterfaceBuilder,
    prefix: &str,
    field: &str,
    start: &[f64],
    unit: &str,
    what: &str,
) -> RealBlock {
    b.reals(start.len(), |i| {
        Var::real_parameter(format!("{prefix}[{i}].{field}"), start[i - 1])
            .unit(unit)
            .description(format!("{what}, accelerometer on link {i}"))
    })
}

fn real_p(b: &mut InterfaceBuilder, name: &str, start: f64, unit: &str, what: &str) -> RealVar {
    b.real(
        Var::real_parameter(name, start)
            .unit(unit)
            .description(what),
    )
}

/// A Real parameter in a unit FMI cannot express (g-based figures): no unit attribute.
fn real_q(b: &mut InterfaceBuilder, name: &str, start: f64, what: &str) -> RealVar {
    b.real(Var::real_parameter(name, start).description(what))
}

fn bool_p(b: &mut InterfaceBuilder, name: &str, start: bool, what: &str) -> BooleanVar {
    b.boolean(Var::boolean_parameter(name, start).description(what))
}

fn outputs(b: &mut InterfaceBuilder, n: usize, name: &str, unit: &str, what: &str) -> RealBlock {
    b.reals(n, |i| {
        Var::real_output(format!("{name}[{i}]"))
            .unit(unit)
            .depends_on(vec![])
            .description(format!("{what}, joint {i}"))
    })
}

/// The item `robot` takes for the instance's own robot (a packed or custom chain).
pub const CUSTOM_ROBOT: &str = "custom";

/// `robot` (Enumeration `PlantRobot`): 1 table_one, 2 panda (the presets, in the order of
/// [`RobotPreset::ALL`]), 3 custom (the instance's own robot, when it has one).
pub fn robot_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        let mut items: Vec<(&str, &str)> = RobotPreset::ALL
            .iter()
            .map(|p| {
                (
                    p.as_str(),
                    match p {
                        RobotPreset::TableOne => "the paper's Table I arm (LWR4+-like)",
                        RobotPreset::Panda => "Franka Emika Panda (Gaz et al. 2019)",
                    },
                )
            })
            .collect();
        items.push((
            CUSTOM_ROBOT,
            "the instance's own robot (the one this FMU was packed for)",
        ));
        EnumType::new("PlantRobot", "The arm", &items)
    })
}

/// `integrator` (Enumeration `Integrator`): 1 velocity_verlet, 2 symplectic_euler, 3 rk4.
pub fn integrator_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "Integrator",
            "The internal integrator",
            &[
                (
                    "velocity_verlet",
                    "velocity Verlet with a velocity predictor: second order, one ABA per step",
                ),
                (
                    "symplectic_euler",
                    "semi-implicit Euler: first order, one ABA per step",
                ),
                (
                    "rk4",
                    "classical fourth-order Runge-Kutta: four ABAs per step",
                ),
            ],
        )
    })
}

/// `controller.feedforward` (Enumeration `Feedforward`): 1 none, 2 gravity,
/// 3 inverse_dynamics.
pub fn feedforward_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "Feedforward",
            "The joint controller's feed-forward",
            &[
                ("none", "no feed-forward: the desired joint torque is 0"),
                ("gravity", "gravity compensation g(q_d)"),
                (
                    "inverse_dynamics",
                    "rigid inverse dynamics M(q_d) qdd_d + C qd_d + g(q_d), plus B qdd_d on the motor",
                ),
            ],
        )
    })
}

/// `fault[i].sensor` (Enumeration `FaultSensor`): 1 acc, 2 gyro, in the order of
/// [`FAULT_SENSORS`].
pub fn fault_sensor_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "FaultSensor",
            "The sensor of a link a fault hits",
            &[
                ("acc", "the accelerometer (all three axes)"),
                (
                    "gyro",
                    "the gyroscope (all three axes; needs gyro.enabled = true)",
                ),
            ],
        )
    })
}

/// The items of [`fault_sensor_type`], in order.
pub const FAULT_SENSORS: [FaultSensor; 2] = [FaultSensor::Acc, FaultSensor::Gyro];

/// `fault[i].kind` (Enumeration `FaultKind`): 1 none, 2 stuck, 3 bias_step, 4 dropout,
/// 5 noise_burst, in the order of [`FAULT_KINDS`].
pub fn fault_kind_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "FaultKind",
            "What a sensor fault does",
            &[
                ("none", "no fault"),
                (
                    "stuck",
                    "the reading holds its value of the fault's time from then on",
                ),
                (
                    "bias_step",
                    "size (m/s2 on the accelerometer, rad/s on the gyro) is added from the fault's time on",
                ),
                ("dropout", "the reading is NaN from the fault's time on"),
                (
                    "noise_burst",
                    "the white noise is multiplied by size from the fault's time for its duration",
                ),
            ],
        )
    })
}

/// The items of [`fault_kind_type`], in order.
pub const FAULT_KINDS: [FaultKind; 5] = [
    FaultKind::None,
    FaultKind::Stuck,
    FaultKind::BiasStep,
    FaultKind::Dropout,
    FaultKind::NoiseBurst,
];

/// The table of `c` (valid: every per-joint vector has n entries).
fn build(c: &PlantConfig) -> (Interface, Vars) {
    let robot = match &c.robot {
        Robot::Preset(p) => p.as_str(),
        Robot::Custom { .. } => CUSTOM_ROBOT,
    };
    build_n(c, c.n(), robot)
}

/// The table of n joints with the start values of `c` (whose per-joint vectors have n
/// entries) and `robot` the `robot` parameter's start value.
fn build_n(c: &PlantConfig, n: usize, robot: &str) -> (Interface, Vars) {
    let (j, f, ctl, enc, tq, acc, temp): (
        JointConfig,
        FrictionConfig,
        ControllerConfig,
        EncoderConfig,
        TorqueSensorConfig,
        AccelerometerConfig,
        TemperatureConfig,
    ) = (
        c.joint.clone(),
        c.friction.clone(),
        c.controller.clone(),
        c.encoder.clone(),
        c.torque_sensor.clone(),
        c.accelerometer.clone(),
        c.temperature.clone(),
    );
    let zeta = match j.damping {
        plant::Damping::ModalRatio { zeta } => zeta,
        plant::Damping::Explicit { .. } => 0.05,
    };
    let offset_drift = match acc.offset_drift {
        plant::AxisValues::SeededSigns { magnitude } => magnitude,
        _ => 1e-3,
    };
    let bias_max = match acc.bias {
        plant::AxisValues::SeededUniform { max_abs } => max_abs,
        _ => 3e-3,
    };
    let mut b = InterfaceBuilder::new(
        "FlexibleJointArm",
        &format!(
            "{n}-DoF flexible-joint arm (Spong's model) with motor-side joint control, motor encoders, joint torque sensors and one ADXL326 accelerometer per link"
        ),
    );
    b.documentation(DOC);
    b.default_experiment(0.0, 20.0, 1e-3);

    let presets =
        "table_one (the paper's Table I, LWR4+-like) | panda (Franka Emika Panda, Gaz et al. 2019)";
    let robot_description = if robot == CUSTOM_ROBOT {
        format!("Arm: custom (the instance's own robot) | {presets}")
    } else {
        format!("Arm: {presets}")
    };
    let robot = b.integer(
        Var::enumeration_parameter("robot", robot_type(), robot).description(robot_description),
    );
    let seed = b.integer(
        Var::integer_parameter("seed", c.seed as i32)
            .description("Seed of every random source (sensor noise, seeded biases and drifts)"),
    );
    let config_json = b.string(Var::string_parameter("config_json", "").description("Complete plant configuration as JSON (schema: plant::PlantConfig); replaces every other parameter when not empty"));
    let internal_step = real_p(
        &mut b,
        "internal_step",
        c.internal_step,
        "s",
        "Internal integration step (1e-6 s ≤ h ≤ 1e-4 s); a communication step of any length is integrated in internal steps on the grid t0 + k·h, with shorter pieces where it starts or ends between grid points",
    );
    let integrator = b.integer(
        Var::enumeration_parameter("integrator", integrator_type(), "velocity_verlet")
            .description("Internal integrator: velocity_verlet (default) | symplectic_euler | rk4"),
    );
    let initial_q = joint_reals(
        &mut b,
        "initial_q",
        &c.initial_q,
        "rad",
        "Initial link position (the arm starts at rest in equilibrium there)",
    );

    let stiffness = joint_reals(&mut b, "K", &j.stiffness, "N.m/rad", "Joint stiffness K");
    let damping_ratio = real_p(
        &mut b,
        "damping_ratio",
        zeta,
        "1",
        "Modal damping ratio ζ of the joints: D = 2ζ√(K μ), μ the reduced motor/link inertia",
    );
    let friction_enabled = bool_p(&mut b, "friction.enabled", f.enabled, "Motor friction on");
    let friction_viscous = joint_reals(
        &mut b,
        "friction.viscous",
        &f.viscous,
        "N.m.s/rad",
        "Viscous motor friction",
    );
    let friction_coulomb = joint_reals(
        &mut b,
        "friction.coulomb",
        &f.coulomb,
        "N.m",
        "Coulomb motor friction",
    );

    let controller_enabled = bool_p(
        &mut b,
        "controller.enabled",
        ctl.enabled,
        "Motor-side joint controller on (off: τ_m = 0)",
    );
    let kp = joint_reals(
        &mut b,
        "controller.kp",
        &ctl.kp,
        "N.m/rad",
        "Proportional gain on the motor position",
    );
    let kd = joint_reals(
        &mut b,
        "controller.kd",
        &ctl.kd,
        "N.m.s/rad",
        "Derivative gain on the motor velocity",
    );
    let feedforward = b.integer(
        Var::enumeration_parameter(
            "controller.feedforward",
            feedforward_type(),
            "inverse_dynamics",
        )
        .description("Controller feed-forward: none | gravity | inverse_dynamics"),
    );

    let encoder_bits = b.integer(
        Var::integer_parameter("encoder.bits", enc.bits as i32)
            .description("Motor encoder resolution in bits over 2π"),
    );
    let encoder_noise_lsb = real_p(
        &mut b,
        "encoder.noise_lsb",
        enc.noise_lsb,
        "1",
        "Encoder noise standard deviation in LSB",
    );
    let encoder_cutoff = real_p(
        &mut b,
        "encoder.cutoff",
        enc.cutoff_hz,
        "Hz",
        "Encoder first-order low-pass cut-off",
    );
    let encoder_noise = bool_p(&mut b, "encoder.noise", enc.noise, "Encoder noise on");
    let encoder_filter = bool_p(&mut b, "encoder.filter", enc.filter, "Encoder low-pass on");
    let encoder_quantization = bool_p(
        &mut b,
        "encoder.quantization",
        enc.quantization,
        "Encoder quantisation on",
    );
    let encoder_saturation = bool_p(
        &mut b,
        "encoder.saturation",
        enc.saturation,
        "Encoder saturation to ±π on",
    );
    let torque_sigma = real_p(
        &mut b,
        "torque_sensor.sigma",
        tq.sigma,
        "N.m",
        "Joint torque sensor noise standard deviation",
    );
    let torque_noise = bool_p(
        &mut b,
        "torque_sensor.noise",
        tq.noise,
        "Joint torque sensor noise on",
    );

    let nominal = poses(
        &mut b,
        "acc_nominal",
        &acc.nominal_poses,
        "Nominal mounting",
    );
    let true_pose = poses(&mut b, "acc_true", &acc.true_poses, "True mounting");
    let acc_zero_g = real_p(
        &mut b,
        "acc.zero_g_voltage",
        acc.zero_g_voltage,
        "V",
        "ADXL326 0 g output level",
    );
    let acc_sensitivity = real_q(
        &mut b,
        "acc.sensitivity",
        acc.sensitivity,
        "ADXL326 sensitivity in V/g",
    );
    let acc_tempco = real_p(
        &mut b,
        "acc.sensitivity_tempco",
        acc.sensitivity_tempco,
        "1",
        "Sensitivity temperature coefficient per °C (1e-4 = 0.01 %/°C)",
    );
    let acc_offset_drift = real_q(
        &mut b,
        "acc.offset_drift",
        offset_drift,
        "0 g offset drift magnitude in g per °C (1e-3 = 1 mg/°C), signs per axis drawn from the seed",
    );
    let acc_bias_max = real_q(
        &mut b,
        "acc.bias_max",
        bias_max,
        "Bound of the constant 25 °C bias in g, values per axis drawn uniformly from the seed",
    );
    let acc_noise_density = b.reals(3, |i| {
        Var::real_parameter(
            format!("acc.noise_density.{}", AXES[i - 1]),
            acc.noise_density[i - 1],
        )
        .description(format!(
            "Noise density of the {} axis in g/√Hz",
            AXES[i - 1]
        ))
    });
    let acc_cutoff = real_p(
        &mut b,
        "acc.cutoff",
        acc.cutoff_hz,
        "Hz",
        "Second-order low-pass cut-off of the accelerometer",
    );
    let acc_range = real_q(&mut b, "acc.range", acc.range_g, "Measurement range ± in g");
    let acc_noise = bool_p(
        &mut b,
        "acc.noise",
        acc.noise,
        "Accelerometer white noise on",
    );
    let acc_filter = bool_p(
        &mut b,
        "acc.filter",
        acc.filter,
        "Accelerometer low-pass on",
    );
    let acc_temperature_effects = bool_p(
        &mut b,
        "acc.temperature_effects",
        acc.temperature_effects,
        "Accelerometer temperature effects (sensitivity change, offset drift) on",
    );
    let acc_bias = bool_p(
        &mut b,
        "acc.bias",
        acc.bias_enabled,
        "Accelerometer constant bias on",
    );
    let acc_saturation = bool_p(
        &mut b,
        "acc.saturation",
        acc.saturation,
        "Accelerometer saturation to the range on",
    );
    let temperature_varying = bool_p(
        &mut b,
        "temperature.varying",
        temp.varying,
        "Sensor temperature varies as mean + amplitude·sin(ω t) (paper eq. 11); held at the mean when false",
    );
    let temperature_mean = real_p(
        &mut b,
        "temperature.mean",
        temp.mean,
        "degC",
        "Mean sensor temperature",
    );
    let temperature_amplitude = real_p(
        &mut b,
        "temperature.amplitude",
        temp.amplitude,
        "K",
        "Amplitude of the temperature cycle",
    );
    let temperature_frequency = real_p(
        &mut b,
        "temperature.angular_frequency",
        temp.angular_frequency,
        "rad/s",
        "Angular frequency ω of the temperature cycle",
    );

    let true_bias = AXES.map(|ax| {
        b.reals(n, |i| {
            Var::real_calculated_parameter(format!("acc_true[{i}].bias_{ax}"))
                .unit("m/s2")
                .description(format!("True 25 °C bias of the {ax} axis of the accelerometer on link {i} (what calibration should find)"))
        })
    });

    let input = |b: &mut InterfaceBuilder, name: &str, start: &[f64], unit: &str, what: &str| {
        b.reals(start.len(), |i| {
            Var::real_input(format!("{name}[{i}]"), start[i - 1])
                .unit(unit)
                .finite()
                .description(format!("{what}, joint {i}"))
        })
    };
    let q_d = input(&mut b, "q_d", &c.initial_q, "rad", "Desired link position");
    let qd_d = input(
        &mut b,
        "qd_d",
        &vec![0.0; n],
        "rad/s",
        "Desired link velocity (controller feed-forward)",
    );
    let qdd_d = input(
        &mut b,
        "qdd_d",
        &vec![0.0; n],
        "rad/s2",
        "Desired link acceleration (controller feed-forward)",
    );
    let tau_ext = input(
        &mut b,
        "tau_ext",
        &vec![0.0; n],
        "N.m",
        "External joint torque on the link side",
    );

    let q_meas = outputs(
        &mut b,
        n,
        "q_meas",
        "rad",
        "Measured link position q_meas = θ_meas − τ_J,meas/K (paper eq. 9)",
    );
    let theta_meas = outputs(
        &mut b,
        n,
        "theta_meas",
        "rad",
        "Measured motor position (encoder)",
    );
    let tau_j_meas = outputs(&mut b, n, "tau_J_meas", "N.m", "Measured joint torque");
    let acc_out = AXES.map(|ax| {
        b.reals(n, |i| {
            Var::real_output(format!("acc[{i}].{ax}"))
                .unit("m/s2")
                .depends_on(vec![])
                .description(format!("Accelerometer on link {i}, {ax} axis of the sensor frame: specific force read back with the nominal figures"))
        })
    });
    let q = outputs(&mut b, n, "q", "rad", "True link position (for scoring)");
    let qd = outputs(&mut b, n, "qd", "rad/s", "True link velocity (for scoring)");
    let qdd = outputs(
        &mut b,
        n,
        "qdd",
        "rad/s2",
        "True link acceleration (for scoring)",
    );
    let temperature = b.real(
        Var::real_output("temperature")
            .unit("degC")
            .depends_on(vec![])
            .description("Sensor temperature (not measured by the estimator; for scoring)"),
    );
    let (gyro_enabled, gyro_params, gyro_switches) = gyro_parameters(&mut b, &c.gyro);
    let faults = if c.faults.is_empty() {
        vec![FaultConfig::default(); n]
    } else {
        c.faults.clone()
    };
    let fault_sensor: Vec<IntegerVar> = (1..=n)
        .map(|i| {
            b.integer(
                Var::enumeration_parameter(
                    format!("fault[{i}].sensor"),
                    fault_sensor_type(),
                    faults[i - 1].sensor.as_str(),
                )
                .description(format!(
                    "The sensor of link {i} its fault slot hits: acc | gyro"
                )),
            )
        })
        .collect();
    let fault_kind: Vec<IntegerVar> = (1..=n)
        .map(|i| {
            b.integer(
                Var::enumeration_parameter(
                    format!("fault[{i}].kind"),
                    fault_kind_type(),
                    faults[i - 1].kind.as_str(),
                )
                .description(format!(
                    "Fault of link {i}'s sensor: none | stuck | bias_step | dropout | noise_burst"
                )),
            )
        })
        .collect();
    let fault_time = b.reals(n, |i| {
        Var::real_parameter(format!("fault[{i}].time"), faults[i - 1].time)
            .unit("s")
            .description(format!("Onset of link {i}'s fault, simulation time (>= 0)"))
    });
    let fault_size = b.reals(n, |i| {
        Var::real_parameter(format!("fault[{i}].size"), faults[i - 1].size).description(format!(
            "Size of link {i}'s fault: the bias step in m/s2 (acc) or rad/s (gyro), or the noise factor of a burst (>= 0)"
        ))
    });
    let fault_duration = b.reals(n, |i| {
        Var::real_parameter(format!("fault[{i}].duration"), faults[i - 1].duration)
            .unit("s")
            .description(format!("Length of link {i}'s noise burst (>= 0)"))
    });
    let gyro_out = AXES.map(|ax| {
        b.reals(n, |i| {
            Var::real_output(format!("gyro[{i}].{ax}"))
                .unit("rad/s")
                .depends_on(vec![])
                .description(format!("Gyroscope on link {i}, {ax} axis of the sensor frame (the accelerometer's): angular velocity of the link with the gyro's errors (0 when gyro.enabled is false)"))
        })
    });
    let [
        gyro_bias_max,
        gyro_bias_random_walk,
        gyro_offset_drift,
        gyro_cutoff,
        gyro_range,
    ] = gyro_params.1;
    let [
        gyro_noise,
        gyro_filter,
        gyro_bias,
        gyro_random_walk,
        gyro_temperature_effects,
        gyro_saturation,
    ] = gyro_switches;
    let vars = Vars {
        n,
        robot,
        seed,
        config_json,
        internal_step,
        integrator,
        initial_q,
        stiffness,
        damping_ratio,
        friction_enabled,
        friction_viscous,
        friction_coulomb,
        controller_enabled,
        kp,
        kd,
        feedforward,
        encoder_bits,
        encoder_noise_lsb,
        encoder_cutoff,
        encoder_noise,
        encoder_filter,
        encoder_quantization,
        encoder_saturation,
        torque_sigma,
        torque_noise,
        nominal,
        true_pose,
        acc_zero_g,
        acc_sensitivity,
        acc_tempco,
        acc_offset_drift,
        acc_bias_max,
        acc_noise_density,
        acc_cutoff,
        acc_range,
        acc_noise,
        acc_filter,
        acc_temperature_effects,
        acc_bias,
        acc_saturation,
        temperature_varying,
        temperature_mean,
        temperature_amplitude,
        temperature_frequency,
        true_bias,
        q_d,
        qd_d,
        qdd_d,
        tau_ext,
        q_meas,
        theta_meas,
        tau_j_meas,
        acc: acc_out,
        q,
        qd,
        qdd,
        temperature,
        gyro_enabled,
        gyro_noise_density: gyro_params.0,
        gyro_bias_max,
        gyro_bias_random_walk,
        gyro_offset_drift,
        gyro_cutoff,
        gyro_range,
        gyro_noise,
        gyro_filter,
        gyro_bias,
        gyro_random_walk,
        gyro_temperature_effects,
        gyro_saturation,
        fault_sensor,
        fault_kind,
        fault_time,
        fault_size,
        fault_duration,
        gyro: gyro_out,
    };
    (b.build(), vars)
}

/// The gyro's parameters with the start values of `g`: `gyro.enabled`; the noise densities
/// and `[bias_max, bias_random_walk, offset_drift, cutoff, range]`; the six switches.
#[allow(clippy::type_complexity)]
fn gyro_parameters(
    b: &mut InterfaceBuilder,
    g: &GyroConfig,
) -> (BooleanVar, (RealBlock, [RealVar; 5]), [BooleanVar; 6]) {
    let defaults = GyroConfig::default();
    let bias_max = match (&g.bias, &defaults.bias) {
        (plant::AxisValues::SeededUniform { max_abs }, _)
        | (_, plant::AxisValues::SeededUniform { max_abs }) => *max_abs,
        _ => 0.0,
    };
    let drift = match (&g.offset_drift, &defaults.offset_drift) {
        (plant::AxisValues::SeededSigns { magnitude }, _)
        | (_, plant::AxisValues::SeededSigns { magnitude }) => *magnitude,
        _ => 0.0,
    };
    let enabled = bool_p(
        b,
        "gyro.enabled",
        g.enabled,
        "Gyroscopes on (one per link, Bosch BMI088-class, in the accelerometer's sensor frame); off: the gyro outputs are 0 and nothing else changes",
    );
    let density = b.reals(3, |i| {
        Var::real_parameter(
            format!("gyro.noise_density.{}", AXES[i - 1]),
            g.noise_density[i - 1],
        )
        .description(format!(
            "Gyro rate noise density of the {} axis in (rad/s)/√Hz (0.014 °/s/√Hz = 2.44e-4)",
            AXES[i - 1]
        ))
    });
    let reals = [
        real_p(
            b,
            "gyro.bias_max",
            bias_max,
            "rad/s",
            "Bound of the gyro's constant 25 °C zero-rate offset, values per axis drawn uniformly from the seed (1 °/s = 0.01745 rad/s)",
        ),
        real_q(
            b,
            "gyro.bias_random_walk",
            g.bias_random_walk,
            "Rate random walk of the gyro bias in (rad/s)/√s (the bias instability; 1.68e-6 from 2 °/h)",
        ),
        real_q(
            b,
            "gyro.offset_drift",
            drift,
            "Gyro zero-rate offset drift magnitude in rad/s per °C (0.015 °/s/K = 2.62e-4), signs per axis drawn from the seed",
        ),
        real_p(
            b,
            "gyro.cutoff",
            g.cutoff_hz,
            "Hz",
            "Second-order low-pass cut-off of the gyro",
        ),
        real_p(
            b,
            "gyro.range",
            g.range,
            "rad/s",
            "Gyro measurement range ± (2000 °/s = 34.9 rad/s)",
        ),
    ];
    let switches = [
        bool_p(b, "gyro.noise", g.noise, "Gyro white noise on"),
        bool_p(b, "gyro.filter", g.filter, "Gyro low-pass on"),
        bool_p(
            b,
            "gyro.bias",
            g.bias_enabled,
            "Gyro constant zero-rate offset on",
        ),
        bool_p(
            b,
            "gyro.random_walk",
            g.random_walk,
            "Gyro bias random walk (bias instability) on",
        ),
        bool_p(
            b,
            "gyro.temperature_effects",
            g.temperature_effects,
            "Gyro zero-rate offset temperature drift on",
        ),
        bool_p(
            b,
            "gyro.saturation",
            g.saturation,
            "Gyro saturation to the range on",
        ),
    ];
    (enabled, (density, reals), switches)
}
