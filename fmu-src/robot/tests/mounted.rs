//! The layout file's `mounted` list (issue 14: sensors on a subset of the links): by name and
//! by index, in JSON and TOML, every refusal naming the file and the entry, and `robot.json`
//! with and without it (a document from before the key loads with a sensor on every link).

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use robot::RobotModel;

/// One link: 2 kg, centre of mass 0.1 m out along x.
const BOX: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// A 3-joint arm, links `l1`, `l2`, `l3`.
fn three_joint() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="three">
  <link name="base"/>
  <link name="l1">{BOX}</link>
  <link name="l2">{BOX}</link>
  <link name="l3">{BOX}</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="l2"/><child link="l3"/><origin xyz="0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
</robot>"#
    )
}

fn build(layout: &str, file: &str) -> Result<RobotModel, robot::RobotError> {
    RobotModel::from_urdf(
        &three_joint(),
        "three.urdf",
        None,
        None,
        Some((layout, file)),
    )
}

#[test]
fn mounted_names_links_by_name_or_index_and_defaults_to_every_link() {
    let json = r#"{"format": "qddot-layout/1", "mounted": ["l3", 1]}"#;
    let m = build(json, "l.json").unwrap();
    assert_eq!(m.mounted, vec![true, false, true]);
    assert!(!m.every_link_mounted());
    // The same as TOML, the index as a string.
    let toml = "format = \"qddot-layout/1\"\nmounted = [\"1\", \"l3\"]\n";
    assert_eq!(build(toml, "l.toml").unwrap().mounted, m.mounted);
    let mixed = "format = \"qddot-layout/1\"\nmounted = [\"l3\", 1]\n";
    assert_eq!(build(mixed, "l.toml").unwrap().mounted, m.mounted);
    // Without the key, or without a layout file: every link.
    let all = build(r#"{"format": "qddot-layout/1"}"#, "l.json").unwrap();
    assert_eq!(all.mounted, vec![true; 3]);
    let none = RobotModel::from_urdf(&three_joint(), "three.urdf", None, None, None).unwrap();
    assert_eq!(none.mounted, vec![true; 3]);
    // An unmounted link keeps its pose (the plant simulates a sensor there).
    let with_pose = build(
        r#"{"format": "qddot-layout/1", "mounted": ["l1"], "sensors": {"l2": {"position": [0.1, 0.2, 0.0]}}}"#,
        "l.json",
    )
    .unwrap();
    assert_eq!(with_pose.mounted, vec![true, false, false]);
    assert!(
        (with_pose.sensors[1].position() - nalgebra::Vector3::new(0.1, 0.2, 0.0)).norm() < 1e-12
    );
}

#[test]
fn bad_mounted_lists_are_refused_naming_the_file_and_the_entry() {
    let l = |list: &str| format!(r#"{{"format": "qddot-layout/1", "mounted": {list}}}"#);
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            l(r#"["l9"]"#),
            vec!["m.json", "mounted", "link \"l9\"", "l1, l2, l3"],
        ),
        (l("[4]"), vec!["m.json", "mounted", "link \"4\"", "1 to 3"]),
        (l("[0]"), vec!["m.json", "mounted", "link \"0\""]),
        (
            l(r#"["l2", "l2"]"#),
            vec!["m.json", "mounted", "\"l2\"", "twice"],
        ),
        (
            l(r#"["l2", 2]"#),
            vec!["m.json", "mounted", "\"l2\"", "\"2\"", "link 2"],
        ),
        (l("[]"), vec!["m.json", "mounted", "empty"]),
        (
            l("[1.5]"),
            vec!["m.json", "mounted", "link name or a 1-based link index"],
        ),
        (l(r#""l1""#), vec!["m.json", "mounted"]),
    ];
    for (text, parts) in &cases {
        let e = match build(text, "m.json") {
            Ok(m) => panic!("accepted {text}: {:?}", m.mounted),
            Err(e) => e.to_string(),
        };
        println!("{e}");
        for p in parts {
            assert!(e.contains(p), "{e:?} lacks {p:?} ({text})");
        }
    }
}

#[test]
fn robot_json_carries_mounted_only_when_a_link_has_no_sensor() {
    let sub = build(r#"{"format": "qddot-layout/1", "mounted": [2]}"#, "l.json").unwrap();
    let text = sub.to_json();
    assert!(text.contains("\"mounted\""), "{text}");
    let back = RobotModel::from_json(&text).unwrap();
    assert_eq!(back.mounted, vec![false, true, false]);
    assert_eq!(back, sub);
    // Every link mounted: no key, so the robot.json of such a robot is what it was before
    // `mounted` existed; and a document without the key reads as every link mounted.
    let all = build(r#"{"format": "qddot-layout/1"}"#, "l.json").unwrap();
    let text = all.to_json();
    assert!(!text.contains("mounted"), "{text}");
    assert_eq!(RobotModel::from_json(&text).unwrap().mounted, vec![true; 3]);
    // A list of another length is refused.
    let mut v: serde_json::Value = serde_json::from_str(&sub.to_json()).unwrap();
    v["mounted"] = serde_json::json!([true, false]);
    let e = RobotModel::from_json(&v.to_string())
        .unwrap_err()
        .to_string();
    assert!(e.contains("mounted has 2 entries for 3 joints"), "{e}");
}
