//! The variables table of `JointTrajectory`: declared once; the XML, the GUID and every
//! value-reference check come from here.

use fmi2::{IntegerVar, Interface, InterfaceBuilder, RealBlock, RealVar, StringVar, Var};
use std::sync::OnceLock;
use trajectory::{CalibrationConfig, HOME, MultiSineConfig, N};

/// Handles of every variable.
#[derive(Debug)]
pub struct Vars {
    /// `mode`.
    pub mode: StringVar,
    /// `robot` (whose joint limits bound the motion).
    pub robot: StringVar,
    /// `seed`.
    pub seed: IntegerVar,
    /// `config_json`.
    pub config_json: StringVar,
    /// `home[i]`.
    pub home: RealBlock,
    /// `multisine.f_min`.
    pub f_min: RealVar,
    /// `multisine.f_max`.
    pub f_max: RealVar,
    /// `multisine.sines_per_joint`.
    pub sines_per_joint: IntegerVar,
    /// `multisine.margin`.
    pub margin: RealVar,
    /// `multisine.ramp_duration`.
    pub ramp_duration: RealVar,
    /// `calibration.amplitude[i]`.
    pub cal_amplitude: RealBlock,
    /// `calibration.move_duration`.
    pub cal_move_duration: RealVar,
    /// `calibration.still_duration`.
    pub cal_still_duration: RealVar,
    /// `calibration.cycles`.
    pub cal_cycles: IntegerVar,
    /// `duration` (calculated).
    pub duration: RealVar,
    /// `q_d[i]`.
    pub q_d: RealBlock,
    /// `qd_d[i]`.
    pub qd_d: RealBlock,
    /// `qdd_d[i]`.
    pub qdd_d: RealBlock,
    /// `excited_joint`.
    pub excited_joint: IntegerVar,
}

const DOC: &str = include_str!("../documentation.html");

/// The table, built once.
pub fn table() -> &'static (Interface, Vars) {
    static T: OnceLock<(Interface, Vars)> = OnceLock::new();
    T.get_or_init(build)
}

fn build() -> (Interface, Vars) {
    let ms = MultiSineConfig::default();
    let cal = CalibrationConfig::default();
    let mut b = InterfaceBuilder::new(
        "JointTrajectory",
        "Reference motions for a 7-joint arm: multi-sine excitation, minimum-jerk moves, and the one-joint-at-a-time accelerometer calibration sequence",
    );
    b.documentation(DOC);
    b.default_experiment(0.0, 20.0, 1e-3);
    let mode = b.string(
        Var::string_parameter("mode", "multisine")
            .description("Motion: multisine | min_jerk | calibration | hold"),
    );
    let robot = b.string(
        Var::string_parameter("robot", "table_one")
            .description("Robot whose joint limits bound the motion: table_one | panda"),
    );
    let seed = b.integer(
        Var::integer_parameter("seed", ms.seed as i32)
            .description("Seed of the multi-sine frequencies, phases and amplitudes"),
    );
    let config_json = b.string(Var::string_parameter("config_json", "").description(
        "Complete trajectory configuration as JSON; replaces every other parameter when not empty",
    ));
    let home = b.reals(N, |i| {
        Var::real_parameter(format!("home[{i}]"), HOME[i - 1])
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
    let cal_amplitude = b.reals(N, |i| {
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
    let q_d = b.reals(N, |i| {
        Var::real_output(format!("q_d[{i}]"))
            .unit("rad")
            .depends_on(vec![])
            .description(format!("Desired link position of joint {i}"))
    });
    let qd_d = b.reals(N, |i| {
        Var::real_output(format!("qd_d[{i}]"))
            .unit("rad/s")
            .depends_on(vec![])
            .description(format!("Desired link velocity of joint {i}"))
    });
    let qdd_d = b.reals(N, |i| {
        Var::real_output(format!("qdd_d[{i}]"))
            .unit("rad/s2")
            .depends_on(vec![])
            .description(format!("Desired link acceleration of joint {i}"))
    });
    let excited_joint = b.integer(
        Var::integer_output("excited_joint")
            .depends_on(vec![])
            .description("Calibration mode: the joint being excited (1..7), 0 when none"),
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
