//! The variables table of `JointTrajectory`: declared once; the XML, the GUID and every
//! value-reference check come from here.

use fmi2::{EnumType, IntegerVar, Interface, InterfaceBuilder, RealBlock, RealVar, StringVar, Var};
use kinematics::RobotPreset;
use serde::{Deserialize, Serialize};
use std::sync::OnceLock;
use trajectory::{CalibrationConfig, MultiSineConfig, TrajectoryError, TrajectorySetup};

/// The robot a JointTrajectory instance is made for: its name (the `robot` parameter's start
/// value) and what its trajectories need ([`TrajectorySetup`]: limits, home, excursion,
/// calibration amplitudes, waypoints). The FMU's default is [`Robot::table_one`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// The robot's name.
    pub name: String,
    /// Its limits and default postures; n = `setup.n()`.
    pub setup: TrajectorySetup,
}

impl Robot {
    /// The Table I arm: `table_one` with [`TrajectorySetup::table_one`].
    pub fn table_one() -> Self {
        Self {
            name: RobotPreset::TableOne.as_str().to_owned(),
            setup: TrajectorySetup::table_one(),
        }
    }
}

/// Handles of every variable; the per-joint blocks have n entries. Serialisable, so that a
/// model can keep its own (a saved FMU state carries it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vars {
    /// `mode` (Enumeration [`mode_type`]).
    #[serde(with = "IntegerVarDef")]
    pub mode: IntegerVar,
    /// `robot` (Enumeration [`robot_type`]: whose joint limits bound the motion).
    #[serde(with = "IntegerVarDef")]
    pub robot: IntegerVar,
    /// `seed`.
    #[serde(with = "IntegerVarDef")]
    pub seed: IntegerVar,
    /// `config_json`.
    #[serde(with = "StringVarDef")]
    pub config_json: StringVar,
    /// `home[i]`.
    #[serde(with = "RealBlockDef")]
    pub home: RealBlock,
    /// `multisine.f_min`.
    #[serde(with = "RealVarDef")]
    pub f_min: RealVar,
    /// `multisine.f_max`.
    #[serde(with = "RealVarDef")]
    pub f_max: RealVar,
    /// `multisine.sines_per_joint`.
    #[serde(with = "IntegerVarDef")]
    pub sines_per_joint: IntegerVar,
    /// `multisine.margin`.
    #[serde(with = "RealVarDef")]
    pub margin: RealVar,
    /// `multisine.ramp_duration`.
    #[serde(with = "RealVarDef")]
    pub ramp_duration: RealVar,
    /// `calibration.amplitude[i]`.
    #[serde(with = "RealBlockDef")]
    pub cal_amplitude: RealBlock,
    /// `calibration.move_duration`.
    #[serde(with = "RealVarDef")]
    pub cal_move_duration: RealVar,
    /// `calibration.still_duration`.
    #[serde(with = "RealVarDef")]
    pub cal_still_duration: RealVar,
    /// `calibration.cycles`.
    #[serde(with = "IntegerVarDef")]
    pub cal_cycles: IntegerVar,
    /// `duration` (calculated).
    #[serde(with = "RealVarDef")]
    pub duration: RealVar,
    /// `q_d[i]`.
    #[serde(with = "RealBlockDef")]
    pub q_d: RealBlock,
    /// `qd_d[i]`.
    #[serde(with = "RealBlockDef")]
    pub qd_d: RealBlock,
    /// `qdd_d[i]`.
    #[serde(with = "RealBlockDef")]
    pub qdd_d: RealBlock,
    /// `excited_joint`.
    #[serde(with = "IntegerVarDef")]
    pub excited_joint: IntegerVar,
}

impl Vars {
    /// Number of joints (the length of the `q_d[i]` block).
    pub fn n(&self) -> usize {
        self.q_d.len
    }
}

// The serde forms of fmi2's handles (plain fields), for `Vars`.
#[derive(Serialize, Deserialize)]
#[serde(remote = "RealVar")]
struct RealVarDef {
    slot: usize,
    vr: u32,
}
#[derive(Serialize, Deserialize)]
#[serde(remote = "RealBlock")]
struct RealBlockDef {
    first: usize,
    len: usize,
    first_vr: u32,
}
#[derive(Serialize, Deserialize)]
#[serde(remote = "IntegerVar")]
struct IntegerVarDef {
    slot: usize,
    vr: u32,
}
#[derive(Serialize, Deserialize)]
#[serde(remote = "StringVar")]
struct StringVarDef {
    slot: usize,
    vr: u32,
}

const DOC: &str = include_str!("../documentation.html");

/// The item `robot` takes for the FMU's own robot (the one it was packed for, or the
/// default's, whatever its name).
pub const CUSTOM_ROBOT: &str = "custom";

/// `mode` (Enumeration `TrajectoryMode`): 1 multisine, 2 min_jerk, 3 calibration, 4 hold.
pub fn mode_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        EnumType::new(
            "TrajectoryMode",
            "The reference motion",
            &[
                (
                    "multisine",
                    "multi-sine excitation of every joint about home",
                ),
                (
                    "min_jerk",
                    "minimum-jerk moves through the robot's waypoints",
                ),
                (
                    "calibration",
                    "the one-joint-at-a-time accelerometer calibration sequence",
                ),
                ("hold", "stay at home"),
            ],
        )
    })
}

/// `robot` (Enumeration `TrajectoryRobot`): 1 table_one, 2 panda (the presets, in the order
/// of [`RobotPreset::ALL`]), 3 custom (this FMU's own robot).
pub fn robot_type() -> &'static EnumType {
    static T: OnceLock<EnumType> = OnceLock::new();
    T.get_or_init(|| {
        let mut items: Vec<(&str, &str)> = RobotPreset::ALL
            .iter()
            .map(|p| {
                (
                    p.as_str(),
                    match p {
                        RobotPreset::TableOne => "the paper's Table I arm's joint limits",
                        RobotPreset::Panda => "the Franka Emika Panda's joint limits",
                    },
                )
            })
            .collect();
        items.push((
            CUSTOM_ROBOT,
            "the joint limits of this FMU's own robot (the one it was packed for)",
        ));
        EnumType::new(
            "TrajectoryRobot",
            "The robot whose joint limits bound the motion",
            &items,
        )
    })
}

/// The `robot` item a table for `robot` starts at: its name when that is a preset's,
/// `custom` otherwise.
pub fn robot_start(robot: &Robot) -> &'static str {
    robot
        .name
        .parse::<RobotPreset>()
        .map_or(CUSTOM_ROBOT, RobotPreset::as_str)
}

/// The table of the default robot ([`Robot::table_one`], 7 joints), built once: the one of
/// `modelDescription/JointTrajectory.xml`.
pub fn table() -> &'static (Interface, Vars) {
    static T: OnceLock<(Interface, Vars)> = OnceLock::new();
    T.get_or_init(|| build(&Robot::table_one()))
}

/// The table for `robot`, n = `robot.setup.n()` joints: the per-joint variables `home[i]`,
/// `calibration.amplitude[i]`, `q_d[i]`, `qd_d[i]`, `qdd_d[i]` for i = 1..n, the start values
/// of `home[i]` and `calibration.amplitude[i]` from the setup's `home` and
/// `calibration_amplitude`, `robot`'s start value its name. For [`Robot::table_one`] it is
/// [`table`]'s, byte for byte.
///
/// # Errors
/// The setup's [`TrajectorySetup::check`] error (no or more than 12 joints, a vector of the
/// wrong length, …).
pub fn table_for(robot: &Robot) -> Result<(Interface, Vars), TrajectoryError> {
    robot.setup.check()?;
    Ok(build(robot))
}

/// `robot`'s table; its setup is checked.
fn build(robot: &Robot) -> (Interface, Vars) {
    let setup = &robot.setup;
    let n = setup.n();
    let ms = MultiSineConfig::for_setup(setup);
    let cal = CalibrationConfig::for_setup(setup);
    let mut b = InterfaceBuilder::new(
        "JointTrajectory",
        &format!(
            "Reference motions for a {n}-joint arm: multi-sine excitation, minimum-jerk moves, and the one-joint-at-a-time accelerometer calibration sequence"
        ),
    );
    b.documentation(DOC);
    b.default_experiment(0.0, 20.0, 1e-3);
    let mode = b.integer(
        Var::enumeration_parameter("mode", mode_type(), "multisine")
            .description("Motion: multisine | min_jerk | calibration | hold"),
    );
    let robot = b.integer(
        Var::enumeration_parameter("robot", robot_type(), robot_start(robot)).description(format!(
            "Robot whose joint limits bound the motion: {}",
            robot_names(&robot.name, n)
        )),
    );
    let seed = b.integer(
        Var::integer_parameter("seed", ms.seed as i32)
            .description("Seed of the multi-sine frequencies, phases and amplitudes"),
    );
    let config_json = b.string(Var::string_parameter("config_json", "").description(
        "Complete trajectory configuration as JSON; replaces every other parameter when not empty",
    ));
    let home = b.reals(n, |i| {
        Var::real_parameter(format!("home[{i}]"), setup.home[i - 1])
            .unit("rad")
            .description(format!(
                "Rest posture of joint {i} (centre of the excitation)"
            ))
    });
    let f_min = b.real(
        Var::real_parameter("multisine.f_min", ms.f_min_hz)
            .unit("Hz")
            .description("Lower edge of the multi-sine frequency band"),
    );
    let f_max = b.real(
        Var::real_parameter("multisine.f_max", ms.f_max_hz)
            .unit("Hz")
            .description("Upper edge of the multi-sine frequency band"),
    );
    let sines_per_joint = b.integer(
        Var::integer_parameter("multisine.sines_per_joint", ms.sines_per_joint as i32)
            .description("Sine components per joint (1..16)"),
    );
    let margin = b.real(
        Var::real_parameter("multisine.margin", ms.margin)
            .unit("1")
            .description("Fraction of each joint limit the multi-sine may reach, in (0, 1]"),
    );
    let ramp_duration = b.real(
        Var::real_parameter("multisine.ramp_duration", ms.ramp_duration)
            .unit("s")
            .description("Duration of the smooth ramp-in of the multi-sine"),
    );
    let cal_amplitude = b.reals(n, |i| {
        Var::real_parameter(format!("calibration.amplitude[{i}]"), cal.amplitude[i - 1])
            .unit("rad")
            .description(format!("Calibration sine amplitude of joint {i}"))
    });
    let cal_move_duration = b.real(
        Var::real_parameter("calibration.move_duration", cal.quarter_move_duration)
            .unit("s")
            .description("Duration of each quarter-period move of the calibration sine"),
    );
    let cal_still_duration = b.real(
        Var::real_parameter("calibration.still_duration", cal.still_duration)
            .unit("s")
            .description("Duration of each still phase (stagnation) of the calibration sequence"),
    );
    let cal_cycles = b.integer(
        Var::integer_parameter("calibration.cycles", cal.cycles as i32)
            .description("Full sine periods per joint in the calibration sequence"),
    );
    let duration = b.real(
        Var::real_calculated_parameter("duration")
            .unit("s")
            .description("Time after which the reference stays constant (end of the sequence); 0 for the unbounded multi-sine"),
    );
    let q_d = b.reals(n, |i| {
        Var::real_output(format!("q_d[{i}]"))
            .unit("rad")
            .depends_on(vec![])
            .description(format!("Desired link position of joint {i}"))
    });
    let qd_d = b.reals(n, |i| {
        Var::real_output(format!("qd_d[{i}]"))
            .unit("rad/s")
            .depends_on(vec![])
            .description(format!("Desired link velocity of joint {i}"))
    });
    let qdd_d = b.reals(n, |i| {
        Var::real_output(format!("qdd_d[{i}]"))
            .unit("rad/s2")
            .depends_on(vec![])
            .description(format!("Desired link acceleration of joint {i}"))
    });
    let excited_joint = b.integer(
        Var::integer_output("excited_joint")
            .depends_on(vec![])
            .description(format!(
                "Calibration mode: the joint being excited (1..{n}), 0 when none"
            )),
    );
    let vars = Vars {
        mode,
        robot,
        seed,
        config_json,
        home,
        f_min,
        f_max,
        sines_per_joint,
        margin,
        ramp_duration,
        cal_amplitude,
        cal_move_duration,
        cal_still_duration,
        cal_cycles,
        duration,
        q_d,
        qd_d,
        qdd_d,
        excited_joint,
    };
    (b.build(), vars)
}

/// The items `robot` accepts, as its description lists them: the FMU's own robot, then the
/// presets of the same joint count, then `custom` (the own robot, named).
fn robot_names(own: &str, n: usize) -> String {
    let mut names: Vec<String> = RobotPreset::ALL
        .iter()
        .filter(|p| p.joint_limits().qd_max.len() == n)
        .map(|p| p.as_str().to_owned())
        .collect();
    names.push(format!("{CUSTOM_ROBOT} (this FMU's own robot, {own})"));
    names.join(" | ")
}
