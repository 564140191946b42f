//! The URDF reader: what it extracts from small robots written here, and every refusal with
//! its message, element and line.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use nalgebra::{Rotation3, Vector3};
use robot::urdf::{UrdfProblem, parse_chain};

const BOX_INERTIA: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>"#;

/// A 2-joint arm: base → (revolute j1 about z) → l1 → (revolute j2 about y, 0.5 m up) → l2,
/// a fixed flange on l2 and a prismatic finger on the flange.
fn two_link() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="two">
  <link name="base"/>
  <link name="l1">{BOX_INERTIA}</link>
  <link name="l2">{BOX_INERTIA}</link>
  <link name="flange"><inertial><mass value="0.5"/><inertia ixx="1e-3" iyy="1e-3" izz="1e-3"/></inertial></link>
  <link name="finger"><inertial><mass value="0.1"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5"/></inertial></link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="flange"/><origin xyz="0.4 0 0"/></joint>
  <joint name="slide" type="prismatic"><parent link="flange"/><child link="finger"/><origin xyz="0.05 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="10" velocity="0.1"/></joint>
</robot>"#
    )
}

#[test]
fn a_two_link_arm_with_a_flange_and_a_finger() {
    let c = parse_chain(&two_link(), None).unwrap();
    assert_eq!((c.root.as_str(), c.tip.as_str()), ("base", "l2"));
    assert_eq!(c.joints.len(), 2);
    assert_eq!(c.joints[0].limits.position, Some([-2.0, 2.0]));
    assert_eq!(c.joints[0].limits.effort, Some(50.0));
    assert!(c.joints[1].continuous && c.joints[1].limits.position.is_none());
    // j1 turns about z: no re-alignment; its origin is 0.3 m up.
    assert!((c.joints[0].translation - Vector3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
    assert!(c.joints[0].rotation.angle() < 1e-15);
    // j2 turns about URDF y: our frame 2's z is URDF y.
    let z_in_urdf = c.joints[1].to_urdf_frame * Vector3::z();
    assert!((z_in_urdf - Vector3::y()).norm() < 1e-12);
    // Its joint frame's z axis in frame 1 is y (frame 1 = URDF l1, axis z).
    let z_in_1 = c.joints[1].rotation * Vector3::z();
    assert!((z_in_1 - Vector3::y()).norm() < 1e-12);
    // Link 1 is l1 alone: 2 kg, com 0.1 m along x.
    assert!((c.links[0].mass - 2.0).abs() < 1e-15);
    assert!((c.links[0].com - Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-15);
    // Link 2 carries the flange (0.4 m out along URDF x) and the finger at q = 0.
    assert_eq!(c.lumped[1], ["l2", "flange", "finger"]);
    let m = 2.0 + 0.5 + 0.1;
    assert!((c.links[1].mass - m).abs() < 1e-12);
    let com_urdf = Vector3::new((2.0 * 0.1 + 0.5 * 0.4 + 0.1 * 0.45) / m, 0.0, 0.0);
    let com_ours = c.joints[1].to_urdf_frame.inverse() * com_urdf;
    assert!((c.links[1].com - com_ours).norm() < 1e-12);
}

#[test]
fn frames_follow_the_urdf_kinematics() {
    // The tip's origin at q = (0.3, −0.7) from our chain equals the URDF's own composition.
    let c = parse_chain(&two_link(), None).unwrap();
    let q = [0.3, -0.7];
    let mut r = Rotation3::identity();
    let mut p = Vector3::zeros();
    for (j, qi) in c.joints.iter().zip(q) {
        p += r * j.translation;
        r = r * j.rotation * Rotation3::from_axis_angle(&Vector3::z_axis(), qi);
    }
    // URDF: base → Tz(0.3) Rz(q1) → Tz(0.5) Ry(q2) → flange at x = 0.4.
    let r1 = Rotation3::from_axis_angle(&Vector3::z_axis(), q[0]);
    let r2 = r1 * Rotation3::from_axis_angle(&Vector3::y_axis(), q[1]);
    let p2 = Vector3::new(0.0, 0.0, 0.3) + r1 * Vector3::new(0.0, 0.0, 0.5);
    assert!((p - p2).norm() < 1e-12);
    let flange_ours = p + r * (c.joints[1].to_urdf_frame.inverse() * Vector3::new(0.4, 0.0, 0.0));
    let flange_urdf = p2 + r2 * Vector3::new(0.4, 0.0, 0.0);
    assert!((flange_ours - flange_urdf).norm() < 1e-12);
}

fn refusal(text: &str, tip: Option<&str>) -> robot::UrdfError {
    match parse_chain(text, tip) {
        Ok(c) => panic!("accepted: {c:?}"),
        Err(e) => e,
    }
}

#[test]
fn a_prismatic_joint_on_the_chain_is_refused_naming_it_and_its_line() {
    let e = refusal(&two_link(), Some("finger"));
    assert_eq!(e.problem, UrdfProblem::JointType);
    assert_eq!(e.element.as_deref(), Some("<joint name=\"slide\">"));
    assert_eq!(e.line, Some(16));
    assert!(e.to_string().contains("prismatic"), "{e}");
    for kind in ["floating", "planar"] {
        let t = two_link().replace(
            r#"name="j2" type="continuous""#,
            &format!(r#"name="j2" type="{kind}""#),
        );
        let e = refusal(&t, Some("l2"));
        assert_eq!(e.problem, UrdfProblem::JointType, "{kind}: {e}");
        assert!(e.to_string().contains(kind), "{e}");
    }
}

#[test]
fn a_zero_axis_is_refused() {
    let t = two_link().replace(r#"<axis xyz="0 1 0"/>"#, r#"<axis xyz="0 0 0"/>"#);
    let e = refusal(&t, None);
    assert_eq!(e.problem, UrdfProblem::ZeroAxis);
    assert_eq!(e.element.as_deref(), Some("<joint name=\"j2\">"));
    assert_eq!(e.line, Some(12));
}

#[test]
fn non_finite_numbers_are_refused() {
    for (from, to, element) in [
        (
            r#"<origin xyz="0 0 0.5""#,
            r#"<origin xyz="0 nan 0.5""#,
            "<joint name=\"j2\">",
        ),
        (
            r#"<mass value="0.5"/>"#,
            r#"<mass value="inf"/>"#,
            "<link name=\"flange\">",
        ),
        (
            r#"<axis xyz="0 0 1"/>"#,
            r#"<axis xyz="0 0 NaN"/>"#,
            "<joint name=\"j1\">",
        ),
    ] {
        let t = two_link().replacen(from, to, 1);
        let e = refusal(&t, None);
        assert_eq!(e.problem, UrdfProblem::NonFinite, "{to}: {e}");
        assert_eq!(e.element.as_deref(), Some(element), "{e}");
        assert!(e.line.is_some(), "{e}");
    }
}

#[test]
fn a_moving_link_without_inertial_is_refused() {
    let t = two_link().replace(
        &format!(r#"<link name="l1">{BOX_INERTIA}</link>"#),
        r#"<link name="l1"/>"#,
    );
    let e = refusal(&t, None);
    assert_eq!(e.problem, UrdfProblem::NoInertial);
    assert_eq!(e.element.as_deref(), Some("<link name=\"l1\">"));
    assert_eq!(e.line, Some(4));
    // A massless link is fine when something fixed to it has mass.
    let t = two_link().replace(
        &format!(r#"<link name="l2">{BOX_INERTIA}</link>"#),
        r#"<link name="l2"/>"#,
    );
    let c = parse_chain(&t, None).unwrap();
    assert!((c.links[1].mass - 0.6).abs() < 1e-12);
}

#[test]
fn impossible_inertias_are_refused_and_rounded_ones_accepted() {
    let bad = two_link().replacen(
        r#"ixx="0.01" iyy="0.02" izz="0.02""#,
        r#"ixx="0.01" iyy="0.02" izz="0.05""#,
        1,
    );
    let e = refusal(&bad, None);
    assert_eq!(e.problem, UrdfProblem::Inertia);
    assert!(e.to_string().contains("triangle inequality"), "{e}");
    let not_pd = two_link().replacen(r#"ixy="0""#, r#"ixy="0.05""#, 1);
    let e = refusal(&not_pd, None);
    assert_eq!(e.problem, UrdfProblem::Inertia);
    assert!(e.to_string().contains("not positive definite"), "{e}");
    let negative = two_link().replacen(r#"<mass value="2"/>"#, r#"<mass value="-2"/>"#, 1);
    assert_eq!(refusal(&negative, None).problem, UrdfProblem::Inertia);
    // Finite but absurd: the dynamics would overflow (found by the fuzz test).
    let huge = two_link().replacen(r#"<mass value="2"/>"#, r#"<mass value="1e308"/>"#, 1);
    let e = refusal(&huge, None);
    assert_eq!(e.problem, UrdfProblem::Inertia);
    assert!(e.to_string().contains("1e308"), "{e}");
    // A CAD-rounded tensor (triangle inequality off by 1e-12 of the largest moment).
    let rounded = two_link().replacen(
        r#"ixx="0.01" iyy="0.02" izz="0.02""#,
        r#"ixx="0.01" iyy="0.01" izz="0.02000000000002""#,
        1,
    );
    assert!(parse_chain(&rounded, None).is_ok());
}

#[test]
fn tips_unknown_ambiguous_or_too_deep_are_refused() {
    let e = refusal(&two_link(), Some("nope"));
    assert_eq!(e.problem, UrdfProblem::UnknownTip);
    assert!(
        e.to_string().contains("\"nope\"") && e.to_string().contains("flange"),
        "{e}"
    );
    // A second branch as deep as l2: ambiguous, both candidates named.
    let t = two_link().replace(
        "</robot>",
        &format!(
            r#"<link name="other">{BOX_INERTIA}</link>
<joint name="j2b" type="revolute"><parent link="l1"/><child link="other"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>"#
        ),
    );
    let e = refusal(&t, None);
    assert_eq!(e.problem, UrdfProblem::AmbiguousTip);
    assert!(
        e.to_string().contains("l2") && e.to_string().contains("other"),
        "{e}"
    );
    // Naming one resolves it; the other branch is lumped into l1.
    let c = parse_chain(&t, Some("other")).unwrap();
    assert_eq!(c.tip, "other");
    assert!(c.lumped[0].contains(&"l2".to_string()));
    // 13 joints.
    let mut long = String::from(r#"<robot name="long"><link name="b"/>"#);
    for i in 0..13 {
        let parent = if i == 0 {
            "b".to_string()
        } else {
            format!("l{}", i - 1)
        };
        long += &format!(
            r#"<link name="l{i}">{BOX_INERTIA}</link><joint name="j{i}" type="continuous"><parent link="{parent}"/><child link="l{i}"/><axis xyz="0 0 1"/></joint>"#
        );
    }
    long += "</robot>";
    let e = refusal(&long, None);
    assert_eq!(e.problem, UrdfProblem::JointCount);
    assert!(e.to_string().contains("13"), "{e}");
    let c = parse_chain(&long, Some("l11")).unwrap();
    assert_eq!(c.joints.len(), 12);
}

#[test]
fn malformed_xml_and_closed_loops_are_refused() {
    let e = refusal("<robot name=\"x\"><link name=\"a\"></robot>", None);
    assert_eq!(e.problem, UrdfProblem::Malformed);
    assert!(e.line.is_some(), "{e}");
    let e = refusal("not xml at all <", None);
    assert_eq!(e.problem, UrdfProblem::Malformed);
    let lo = two_link().replace(
        "</robot>",
        r#"<joint name="back" type="fixed"><parent link="l2"/><child link="l1"/></joint></robot>"#,
    );
    let e = refusal(&lo, None);
    assert_eq!(e.problem, UrdfProblem::Tree);
    assert!(e.to_string().contains("closed loop"), "{e}");
    let unknown = two_link().replace(r#"<child link="l2"/>"#, r#"<child link="l9"/>"#);
    let e = refusal(&unknown, None);
    assert_eq!(e.problem, UrdfProblem::Tree);
    assert!(e.to_string().contains("l9"), "{e}");
}
