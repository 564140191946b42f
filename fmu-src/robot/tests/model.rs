//! The robot model: built from small URDFs written here (expected values worked out by hand,
//! or from the kinematics' mass matrix, never from the builder's own formulas' output), from
//! a preset chain, with joints and layout files; every refusal with its message; the derived
//! defaults on two real arms (skipped when their URDFs are not installed).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use std::f64::consts::{PI, TAU};

use kinematics::{SensorPose, Workspace, mass_matrix, presets};
use robot::model::{
    BRACKET, DEFAULT_CONTROL_DAMPING, DEFAULT_CONTROL_HZ, DEFAULT_MODE_HZ, default_layout,
    true_layout,
};
use robot::urdf::UrdfLimits;
use robot::{JointParams, RobotError, RobotModel};

/// One link: 2 kg, centre of mass 0.1 m out along x, `izz` = 0.02 kg m².
const BOX: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// A 1-joint arm: base → (revolute j1 about z, limits ±2 rad, 50 Nm, 3 rad/s) → l1.
fn one_joint() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="one">
  <link name="base"/>
  <link name="l1">{BOX}</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="3"/>
  </joint>
</robot>"#
    )
}

/// A 2-joint arm: j1 about z (limits [0.5, 2], so home is pushed off 0), then j2 continuous
/// about URDF y, 0.5 m up, no limits at all.
fn two_joint() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="l1">{BOX}</link>
  <link name="l2">{BOX}</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="0.5" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
  </joint>
</robot>"#
    )
}

fn build(
    joints: Option<(&str, &str)>,
    layout: Option<(&str, &str)>,
) -> Result<RobotModel, RobotError> {
    RobotModel::from_urdf(&two_joint(), "two.urdf", None, joints, layout)
}

/// The refusal's message (panics if it was accepted).
fn refusal(joints: Option<(&str, &str)>, layout: Option<(&str, &str)>) -> String {
    match build(joints, layout) {
        Ok(_) => panic!("accepted: {joints:?} {layout:?}"),
        Err(e) => e.to_string(),
    }
}

fn assert_has(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "{message:?} lacks {p:?}");
    }
}

/// `M_ii` at the model's home, from the kinematics' mass matrix.
fn m_diag(m: &RobotModel) -> Vec<f64> {
    let home: Vec<f64> = m.joints.iter().map(|j| j.home).collect();
    let mut ws = Workspace::for_chain(&m.chain);
    let mm = mass_matrix(&m.chain, &mut ws, &home);
    (0..m.n()).map(|i| mm[(i, i)]).collect()
}

/// The two-mass mode \[Hz\] of a spring K between inertias B and M.
fn mode(k: f64, b: f64, m: f64) -> f64 {
    (k * (1.0 / b + 1.0 / m)).sqrt() / TAU
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * a.abs().max(b.abs())
}

// ---- builds ------------------------------------------------------------------------------

#[test]
fn a_one_joint_urdf() {
    let m = RobotModel::from_urdf(&one_joint(), "one.urdf", None, None, None).unwrap();
    assert_eq!(m.n(), 1);
    assert_eq!(m.name, "one");
    assert_eq!(m.joint_names, ["j1"]);
    assert_eq!(m.link_names, ["l1"]);
    assert_eq!(m.source, "urdf one.urdf, tip l1");
    let j = &m.joints[0];
    // Home: 0 is well inside ±2.
    assert_eq!(j.home, 0.0);
    // About z through the base: izz + m r² (parallel axes) = 0.02 + 2 · 0.1².
    let m11 = 0.02 + 2.0 * 0.01;
    assert!(close(m_diag(&m)[0], m11, 1e-12));
    // The documented rotor fraction 0.5 of M_11 = 0.04 is below the documented floor of
    // 0.1 kg m²: B is the floor, and the chain carries the same B.
    assert!(close(j.rotor_inertia, 0.1, 1e-12));
    assert_eq!(m.chain.rotor_inertia, [j.rotor_inertia]);
    assert!(close(
        mode(j.stiffness, j.rotor_inertia, m11),
        DEFAULT_MODE_HZ,
        1e-9
    ));
    // The PD on the rotor: bandwidth √(Kp/B), damping Kd / (2 √(Kp B)).
    let wc = (j.kp / j.rotor_inertia).sqrt();
    assert!(close(wc / TAU, DEFAULT_CONTROL_HZ, 1e-12));
    assert!(close(
        j.kd / (2.0 * (j.kp * j.rotor_inertia).sqrt()),
        DEFAULT_CONTROL_DAMPING,
        1e-12
    ));
    // Limits from the URDF; friction the Table I arm's per Nm of effort.
    assert_eq!(j.limits.position, Some([-2.0, 2.0]));
    assert_eq!((j.limits.velocity, j.limits.effort), (3.0, 50.0));
    assert!(close(j.coulomb_friction, 50.0 * 11.6 / 176.0, 1e-12));
    assert!(close(j.viscous_friction, 50.0 * 14.4 / 176.0, 1e-12));
    // The chain's gravity is the project's.
    assert_eq!(m.chain.gravity, kinematics::GRAVITY);
}

#[test]
fn a_two_joint_urdf() {
    let m = build(None, None).unwrap();
    assert_eq!(m.joint_names, ["j1", "j2"]);
    assert_eq!(m.link_names, ["l1", "l2"]);
    // j1's limits [0.5, 2]: home in the middle.
    assert!(close(m.joints[0].home, 1.25, 1e-12));
    // j2 is continuous: no position limits, home 0, URDF-less limits defaulted, no friction.
    let j2 = &m.joints[1];
    assert_eq!((j2.home, j2.limits.position), (0.0, None));
    assert!(j2.limits.velocity > 0.0 && j2.limits.effort > 0.0);
    assert_eq!((j2.coulomb_friction, j2.viscous_friction), (0.0, 0.0));
    // M_22: link 2 about URDF y through its joint, iyy + m r² = 0.02 + 2 · 0.1²; whatever j1.
    let md = m_diag(&m);
    assert!(close(md[1], 0.02 + 2.0 * 0.01, 1e-12));
    for (j, mii) in m.joints.iter().zip(&md) {
        assert!(close(
            mode(j.stiffness, j.rotor_inertia, *mii),
            DEFAULT_MODE_HZ,
            1e-9
        ));
    }
    // The model's own accessor agrees with the kinematics.
    for (a, b) in m.link_side_inertias().iter().zip(&md) {
        assert!(close(*a, *b, 1e-12));
    }
}

#[test]
fn the_tip_can_be_chosen() {
    let m = RobotModel::from_urdf(&two_joint(), "two.urdf", Some("l1"), None, None).unwrap();
    assert_eq!((m.n(), m.source.as_str()), (1, "urdf two.urdf, tip l1"));
    // l2 is lumped into l1 (at q2 = 0): 4 kg.
    assert!(close(m.chain.links[0].mass, 4.0, 1e-12));
}

#[test]
fn a_refused_urdf_names_its_file() {
    let e = RobotModel::from_urdf(
        "<robot name=\"x\"><link name=\"a\"/></robot>",
        "bad.urdf",
        None,
        None,
        None,
    )
    .unwrap_err();
    assert!(matches!(e, RobotError::Urdf { .. }));
    assert_has(&e.to_string(), &["bad.urdf"]);
}

#[test]
fn round_trip_through_json() {
    let layout = r#"{"format": "qddot-layout/1", "sensors": {"l2": {"d": 0.1, "theta": 0.2, "r": 0.3, "alpha": 0.4}}}"#;
    let m = build(
        Some((
            r#"{"format": "qddot-joints/1", "defaults": {"kd": 3}}"#,
            "j.json",
        )),
        Some((layout, "l.json")),
    )
    .unwrap();
    let back = RobotModel::from_json(&m.to_json()).unwrap();
    assert_eq!(back, m);
    let p = RobotModel::from_chain(
        "panda",
        "preset panda",
        presets::panda(),
        panda_params(),
        None,
    )
    .unwrap();
    assert_eq!(RobotModel::from_json(&p.to_json()).unwrap(), p);
    // from_json validates.
    let mut broken = m.clone();
    broken.joints[0].stiffness = -1.0;
    assert!(RobotModel::from_json(&broken.to_json()).is_err());
    let mut broken = m;
    broken.joints[1].kd = -1.0;
    assert!(RobotModel::from_json(&broken.to_json()).is_err());
}

// ---- the joints file ---------------------------------------------------------------------

#[test]
fn joints_file_overrides_are_applied() {
    let file = r#"{
        "format": "qddot-joints/1",
        "defaults": {"damping_ratio": 0.1, "kd": 7, "acceleration_limit": 4},
        "joints": {
            "j1": {"rotor_inertia": 2e-4, "gear_ratio": 100, "effort_limit": 80, "home": 1.5},
            "j2": {"stiffness": 5000, "kp": 300, "kd": 9, "coulomb_friction": 0.5, "velocity_limit": 1.5}
        }
    }"#;
    let m = build(Some((file, "arm.joints.json")), None).unwrap();
    assert_eq!(m.source, "urdf two.urdf, tip l2, joints arm.joints.json");
    let (j1, j2) = (&m.joints[0], &m.joints[1]);
    // Defaults apply to both; a joint's own value wins.
    assert_eq!((j1.damping_ratio, j2.damping_ratio), (0.1, 0.1));
    assert_eq!((j1.kd, j2.kd), (7.0, 9.0));
    assert_eq!((j1.limits.acceleration, j2.limits.acceleration), (4.0, 4.0));
    // j1: motor-side rotor inertia reflected by N², the chain carries it; home as given.
    assert!(close(j1.rotor_inertia, 2e-4 * 100.0 * 100.0, 1e-12));
    assert_eq!(m.chain.rotor_inertia[0], j1.rotor_inertia);
    assert_eq!(j1.home, 1.5);
    // Its stiffness and Kp follow that B: mode and bandwidth where the defaults put them.
    let md = m_diag(&m);
    assert!(close(
        mode(j1.stiffness, j1.rotor_inertia, md[0]),
        DEFAULT_MODE_HZ,
        1e-9
    ));
    assert!(close(
        (j1.kp / j1.rotor_inertia).sqrt() / TAU,
        DEFAULT_CONTROL_HZ,
        1e-12
    ));
    // The effort limit replaced the URDF's, and the friction defaults follow it.
    assert_eq!(j1.limits.effort, 80.0);
    assert!(close(j1.coulomb_friction, 80.0 * 11.6 / 176.0, 1e-12));
    // j2: as given.
    assert_eq!(
        (j2.stiffness, j2.kp, j2.coulomb_friction, j2.limits.velocity),
        (5000.0, 300.0, 0.5, 1.5)
    );
    // Without the file, j1's B is half its M_11 and differs from the file's.
    let plain = build(None, None).unwrap();
    assert!(!close(
        plain.joints[0].rotor_inertia,
        j1.rotor_inertia,
        1e-3
    ));
}

#[test]
fn the_home_moves_the_link_side_inertia() {
    // j1's M_11 depends on q2 (l2's com swings towards the axis): at q2 = π/2 the second
    // link's com (0.1 m along its x, turned about y) lies on j1's axis.
    let bent = r#"{"format": "qddot-joints/1", "joints": {"j2": {"home": 1.5707963267948966}}}"#;
    let m = build(Some((bent, "bent.json")), None).unwrap();
    let md = m_diag(&m);
    let j1 = &m.joints[0];
    assert!(close(
        mode(j1.stiffness, j1.rotor_inertia, md[0]),
        DEFAULT_MODE_HZ,
        1e-9
    ));
    let straight = build(None, None).unwrap();
    assert!(md[0] < m_diag(&straight)[0] - 0.01);
    // B sits at its floor both ways; the stiffness follows M_11.
    assert!(j1.stiffness < straight.joints[0].stiffness);
}

#[test]
fn a_toml_joints_file() {
    let file =
        "format = \"qddot-joints/1\"\n\n[defaults]\nkd = 2.5\n\n[joints.j2]\nstiffness = 1234.0\n";
    let m = build(Some((file, "arm.toml")), None).unwrap();
    assert_eq!(
        (m.joints[0].kd, m.joints[1].kd, m.joints[1].stiffness),
        (2.5, 2.5, 1234.0)
    );
}

#[test]
fn joints_file_refusals_name_the_file_the_joint_and_the_field() {
    let j = |body: &str| format!("{{\"format\": \"qddot-joints/1\", \"joints\": {{{body}}}}}");
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        (
            j(r#""nope": {"kp": 1}"#),
            "f.json",
            vec!["f.json", "\"nope\"", "j1, j2"],
        ),
        (
            j("\"j1\": {\"kp\": 1,\n \"stifness\": 3}"),
            "f.json",
            vec![
                "f.json",
                "joint \"j1\"",
                "unknown field `stifness`",
                "line 2 column",
            ],
        ),
        (
            j("\n\"j2\": {\"stiffness\": -5}"),
            "f.json",
            vec![
                "f.json",
                "joint \"j2\"",
                "`stiffness`",
                "-5",
                "> 0",
                "line 2",
            ],
        ),
        (
            j(r#""j1": {"rotor_inertia": 0}"#),
            "f.json",
            vec!["joint \"j1\"", "`rotor_inertia`", "> 0"],
        ),
        (
            j(r#""j1": {"coulomb_friction": -0.1}"#),
            "f.json",
            vec!["joint \"j1\"", "`coulomb_friction`", "≥ 0"],
        ),
        (
            j(r#""j1": {"kd": -1}"#),
            "f.json",
            vec!["joint \"j1\"", "`kd`"],
        ),
        (
            j(r#""j1": {"kp": "high"}"#),
            "f.json",
            vec!["joint \"j1\"", "invalid type", "line 1"],
        ),
        (
            j(r#""j1": {"kp": null}"#),
            "f.json",
            vec!["joint \"j1\"", "null"],
        ),
        (
            j(r#""j1": {"kp": 1e999}"#),
            "f.json",
            vec!["f.json", "line 1"],
        ),
        (
            j(r#""j1": {"home": 2.5}"#),
            "f.json",
            vec!["f.json", "joint \"j1\"", "`home`", "2.5", "[0.5, 2]"],
        ),
        (
            j(r#""j1": {"gear_ratio": 50}"#),
            "f.json",
            vec!["f.json", "joint \"j1\"", "`gear_ratio`", "`rotor_inertia`"],
        ),
        (
            j(r#""j1": {"kp": 1}, "j1": {"kd": 1}"#),
            "f.json",
            vec!["f.json", "\"j1\"", "twice"],
        ),
        (
            r#"{"format": "qddot-joints/1", "defaults": {"damping_ratio": -1}}"#.into(),
            "f.json",
            vec!["f.json", "defaults", "`damping_ratio`"],
        ),
        (
            r#"{"format": "qddot-layout/1"}"#.into(),
            "f.json",
            vec!["f.json", "qddot-joints/1"],
        ),
        (
            r#"{"joints": {}}"#.into(),
            "f.json",
            vec!["f.json", "missing field `format`"],
        ),
        (
            r#"{"format": "qddot-joints/1", "extra": 1}"#.into(),
            "f.json",
            vec!["f.json", "unknown field `extra`"],
        ),
        (
            "{\"format\": \"qddot-joints/1\",\n  \"joints\": {".into(),
            "f.json",
            vec!["f.json", "line 2"],
        ),
        (
            "format = \"qddot-joints/1\"\n[joints.j2]\nstiffness = nan\n".into(),
            "f.toml",
            vec!["f.toml", "joint \"j2\"", "`stiffness`", "NaN", "line 2"],
        ),
        (
            "format = \"qddot-joints/1\"\n[joints.j2]\nstiff = 1.0\n".into(),
            "f.toml",
            vec!["f.toml", "joint \"j2\"", "unknown field `stiff`", "line 2"],
        ),
        (
            "format = \"qddot-joints/1\"\n[joints\n".into(),
            "f.toml",
            vec!["f.toml", "line 2"],
        ),
    ];
    for (text, file, parts) in &cases {
        let m = refusal(Some((text, file)), None);
        println!("{m}");
        assert_has(&m, parts);
    }
}

// ---- the layout file ---------------------------------------------------------------------

#[test]
fn layout_by_name_and_by_index() {
    let layout = r#"{
        "format": "qddot-layout/1",
        "sensors": {"l1": {"position": [0.3, 0.1, 0.05], "theta": 0.5}},
        "true": {"2": {"d": 0.1, "theta": 0.2, "r": 0.3, "alpha": 0.4}}
    }"#;
    let m = build(None, Some((layout, "layout.json"))).unwrap();
    assert_eq!(m.source, "urdf two.urdf, tip l2, layout layout.json");
    let defaults = default_layout(&m.chain);
    // l1 by name, in the position form.
    assert!((m.sensors[0].position() - nalgebra::Vector3::new(0.3, 0.1, 0.05)).norm() < 1e-15);
    assert_eq!(m.sensors[0].theta, 0.5);
    // l2 is not given: the default.
    assert_eq!(m.sensors[1], defaults[1]);
    // True: link 1 not in `true`, so the nominal's documented misplacement; link 2 by index.
    assert_eq!(m.true_sensors[0], true_layout(&m.sensors)[0]);
    assert_eq!(
        m.true_sensors[1],
        SensorPose {
            d: 0.1,
            theta: 0.2,
            r: 0.3,
            alpha: 0.4
        }
    );
    // Without a layout file: the defaults and their misplacement.
    let plain = build(None, None).unwrap();
    assert_eq!(plain.sensors, defaults);
    assert_eq!(plain.true_sensors, true_layout(&defaults));
    assert_ne!(plain.true_sensors, plain.sensors);
}

#[test]
fn layout_file_refusals_name_the_file_the_link_and_the_field() {
    let l = |body: &str| format!("{{\"format\": \"qddot-layout/1\", \"sensors\": {{{body}}}}}");
    let cases: Vec<(String, &str, Vec<&str>)> = vec![
        (
            l(r#""l9": {"position": [0, 0, 0]}"#),
            "s.json",
            vec!["s.json", "link \"l9\"", "l1, l2"],
        ),
        (
            l(r#""3": {"position": [0, 0, 0]}"#),
            "s.json",
            vec!["s.json", "link \"3\"", "1 to 2"],
        ),
        (
            l(r#""0": {"position": [0, 0, 0]}"#),
            "s.json",
            vec!["s.json", "link \"0\""],
        ),
        (
            l(r#""l1": {"position": [0, 0, 0]}, "1": {"position": [1, 0, 0]}"#),
            "s.json",
            vec!["s.json", "\"l1\"", "\"1\"", "link 1"],
        ),
        (
            l("\n\"l2\": {\"position\": [0, 0, 0], \"r\": 0.1}"),
            "s.json",
            vec!["s.json", "link \"l2\"", "`position`", "line 2"],
        ),
        (
            l(r#""l2": {"d": 0.1, "r": 0.1, "alpha": 0}"#),
            "s.json",
            vec!["link \"l2\"", "`theta`"],
        ),
        (
            l(r#""l2": {"d": 0.1}"#),
            "s.json",
            vec!["link \"l2\"", "all four"],
        ),
        (
            l(r#""l2": {"position": [0, 0]}"#),
            "s.json",
            vec!["link \"l2\"", "line 1"],
        ),
        (
            l(r#""l2": {"position": [0, 0, 0], "phi": 1}"#),
            "s.json",
            vec!["link \"l2\"", "unknown field `phi`"],
        ),
        (
            l(r#""l2": {"position": [0, 0, 0]}, "l2": {"position": [0, 0, 0]}"#),
            "s.json",
            vec!["\"l2\"", "twice"],
        ),
        (
            r#"{"format": "qddot-layout/1", "true": {"l7": {"position": [0, 0, 0]}}}"#.into(),
            "s.json",
            vec!["s.json", "true", "link \"l7\""],
        ),
        (
            r#"{"format": "qddot-joints/1"}"#.into(),
            "s.json",
            vec!["s.json", "qddot-layout/1"],
        ),
        (
            r#"{"format": "qddot-layout/1", "poses": {}}"#.into(),
            "s.json",
            vec!["unknown field `poses`"],
        ),
        (
            "format = \"qddot-layout/1\"\n[sensors.l1]\nposition = [0.0, inf, 0.0]\n".into(),
            "s.toml",
            vec!["s.toml", "link \"l1\"", "`position`", "inf"],
        ),
    ];
    for (text, file, parts) in &cases {
        let m = refusal(None, Some((text, file)));
        println!("{m}");
        assert_has(&m, parts);
    }
}

#[test]
fn the_default_layout_keeps_each_sensor_a_bracket_from_its_axis() {
    let urdf = build(None, None).unwrap();
    for chain in [presets::panda(), presets::table_one(), urdf.chain.clone()] {
        for (i, s) in default_layout(&chain).iter().enumerate() {
            let p = s.position();
            let lever = (p.x * p.x + p.y * p.y).sqrt();
            assert!(
                lever >= BRACKET - 1e-12,
                "sensor {} is {lever} m from its axis",
                i + 1
            );
            assert!(p.iter().all(|v| v.is_finite()));
        }
    }
}

// ---- presets -----------------------------------------------------------------------------

/// Panda joint parameters made here (a caller's preset defaults).
fn panda_params() -> Vec<JointParams> {
    let lim = presets::joint_limits_panda();
    (0..7)
        .map(|i| {
            let mut p = JointParams::derived(
                1.0,
                &UrdfLimits {
                    position: Some([lim.q_min[i], lim.q_max[i]]),
                    velocity: Some(lim.qd_max[i]),
                    effort: Some(lim.tau_max[i]),
                },
            );
            p.rotor_inertia = 0.3 + 0.01 * i as f64;
            p.home = [0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8][i];
            p
        })
        .collect()
}

#[test]
fn from_chain_on_the_panda() {
    let layout = r#"{"format": "qddot-layout/1", "sensors": {"3": {"position": [0.0, 0.3, 0.0]}, "link5": {"d": 0.1, "theta": 0, "r": 0.25, "alpha": 0.5}}}"#;
    let m = RobotModel::from_chain(
        "panda",
        "preset panda",
        presets::panda(),
        panda_params(),
        Some((layout, "p.json")),
    )
    .unwrap();
    assert_eq!(m.n(), 7);
    assert_eq!(
        (m.name.as_str(), m.source.as_str()),
        ("panda", "preset panda")
    );
    assert_eq!(m.joint_names[0], "joint1");
    assert_eq!(m.link_names[6], "link7");
    let rotor: Vec<f64> = (0..7).map(|i| 0.3 + 0.01 * i as f64).collect();
    assert_eq!(m.chain.rotor_inertia, rotor);
    // Everything else of the chain is the preset's.
    assert_eq!(m.chain.joints, presets::panda().joints);
    let defaults = default_layout(&presets::panda());
    assert!((m.sensors[2].position() - nalgebra::Vector3::new(0.0, 0.3, 0.0)).norm() < 1e-15);
    assert_eq!(
        m.sensors[4],
        SensorPose {
            d: 0.1,
            theta: 0.0,
            r: 0.25,
            alpha: 0.5
        }
    );
    for i in [0, 1, 3, 5, 6] {
        assert_eq!(m.sensors[i], defaults[i]);
    }
    assert_eq!(m.true_sensors, true_layout(&m.sensors));
    // Without a layout.
    let plain = RobotModel::from_chain(
        "panda",
        "preset panda",
        presets::panda(),
        panda_params(),
        None,
    )
    .unwrap();
    assert_eq!(plain.sensors, defaults);
    // A wrong count of joint parameters, and a home outside its limits, are refused.
    let mut six = panda_params();
    six.pop();
    assert!(RobotModel::from_chain("panda", "preset panda", presets::panda(), six, None).is_err());
    let mut far = panda_params();
    far[3].home = 3.0 * PI;
    let e =
        RobotModel::from_chain("panda", "preset panda", presets::panda(), far, None).unwrap_err();
    assert_has(&e.to_string(), &["joint 4", "home"]);
}

// ---- real arms ---------------------------------------------------------------------------

fn robots_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "../../.venv/lib/python3.11/site-packages/cmeel.prefix/share/example-robot-data/robots",
    )
}

/// The derived defaults on the Panda and the UR5 (skipped when example-robot-data is not
/// installed): every joint's two-mass mode below 500 Hz (the Nyquist frequency of a 1 kHz
/// estimator), and the controller's bandwidth at most a third of it. Prints the table
/// (`--nocapture`).
#[test]
fn derived_defaults_on_real_arms() {
    for (file, expect_n) in [
        ("panda_description/urdf/panda.urdf", 7),
        ("ur_description/urdf/ur5_robot.urdf", 6),
    ] {
        let path = robots_dir().join(file);
        let Ok(text) = std::fs::read_to_string(&path) else {
            eprintln!("skipped: {} is not installed", path.display());
            continue;
        };
        let m = RobotModel::from_urdf(&text, file, None, None, None).unwrap();
        assert_eq!(m.n(), expect_n);
        println!("{} ({}):", m.name, m.source);
        println!(
            "  {:<22} {:>7} {:>8} {:>8} {:>10} {:>8} {:>9} {:>8} {:>6}",
            "joint", "home", "M_ii", "B", "K", "mode Hz", "Kp", "Kd", "fc Hz"
        );
        let md = m_diag(&m);
        for ((name, j), mii) in m.joint_names.iter().zip(&m.joints).zip(&md) {
            let f = mode(j.stiffness, j.rotor_inertia, *mii);
            let fc = (j.kp / j.rotor_inertia).sqrt() / TAU;
            println!(
                "  {name:<22} {:>7.3} {mii:>8.4} {:>8.4} {:>10.1} {f:>8.2} {:>9.2} {:>8.3} {fc:>6.2}",
                j.home, j.rotor_inertia, j.stiffness, j.kp, j.kd
            );
            assert!(f > 0.0 && f < 500.0, "{name}: mode {f} Hz");
            assert!(
                3.0 * fc <= f,
                "{name}: controller {fc} Hz against the mode {f} Hz"
            );
            assert!(j.rotor_inertia > 0.0 && j.stiffness > 0.0);
        }
        let back = RobotModel::from_json(&m.to_json()).unwrap();
        assert_eq!(back, m);
    }
}

/// The README's examples parse (its schema and the code agree).
#[test]
fn the_readme_examples_parse() {
    let readme = include_str!("../README.md");
    let blocks = |lang: &str| -> Vec<String> {
        let fence = format!("```{lang}\n");
        readme
            .split(&fence)
            .skip(1)
            .filter_map(|b| b.split("```").next().map(str::to_owned))
            .collect()
    };
    let (json, toml) = (blocks("json"), blocks("toml"));
    assert_eq!((json.len(), toml.len()), (2, 1));
    let j = robot::JointsFile::parse(&json[0], "readme.json").unwrap();
    assert_eq!(j.joints.len(), 2);
    assert_eq!(j.defaults.damping_ratio, Some(0.08));
    let t = robot::JointsFile::parse(&toml[0], "readme.toml").unwrap();
    assert_eq!(t.joints[0].1.gear_ratio, Some(160.0));
    let l = robot::LayoutFile::parse(&json[1], "readme.json").unwrap();
    assert_eq!(
        (l.sensors.len(), l.true_sensors.map(|t| t.len())),
        (2, Some(1))
    );
    // And on the Panda itself, when its URDF is installed.
    if let Ok(text) =
        std::fs::read_to_string(robots_dir().join("panda_description/urdf/panda.urdf"))
    {
        let m = RobotModel::from_urdf(
            &text,
            "panda.urdf",
            None,
            Some((&json[0], "j.json")),
            Some((&json[1], "l.json")),
        )
        .unwrap();
        assert!(close(
            m.joints[0].rotor_inertia,
            3.2e-5 * 160.0 * 160.0,
            1e-12
        ));
        assert_eq!(m.joints[6].home, 0.8);
    }
}
