//! `harness placement` on a URDF with collision geometry (issue 14): every optimised point
//! outside every primitive of its link, within the bracket of a surface, within the reach and
//! off the axes; placement.md / placement.json say per link which rule applied; a bad
//! `--bracket` is refused naming the option before anything is written.

use harness::placement::{PlacementOptions, run};
use harness::robots::RobotRequest;
use harness::workspace::Workspace;
use nalgebra::Vector3;
use placement::{Mounting, SurfaceRule};

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02"/></inertial>"#;

/// A 3-joint arm: a cylinder around joint 1, a box along link 2, a mesh only on link 3.
fn urdf() -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="boxy">
  <link name="base"/>
  <link name="l1">{INERTIAL}<collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision></link>
  <link name="l2">{INERTIAL}<collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.08 0.08"/></geometry></collision></link>
  <link name="l3">{INERTIAL}<collision><geometry><mesh filename="l3.stl"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
</robot>"#
    )
}

#[test]
fn optimised_points_keep_to_the_collision_surfaces_and_the_report_says_so() {
    let ws = Workspace::locate();
    let dir = tempfile::tempdir().expect("tempdir");
    let file = dir.path().join("boxy.urdf");
    std::fs::write(&file, urdf()).expect("urdf");
    let out = dir.path().join("out");
    let mounting = Mounting {
        bracket: 0.02,
        ..Mounting::default()
    };
    let report = run(
        &ws,
        &PlacementOptions {
            robot: RobotRequest {
                robot: Some(file.display().to_string()),
                ..RobotRequest::default()
            },
            mounting,
            out: out.clone(),
            motions: 6,
            ..PlacementOptions::default()
        },
    )
    .expect("placement");
    assert!(matches!(report.surface[0], SurfaceRule::Primitives { .. }));
    assert!(matches!(report.surface[1], SurfaceRule::Primitives { .. }));
    assert_eq!(report.surface[2], SurfaceRule::MeshOnly { meshes: 1 });
    let model = harness::robots::robot_model(&RobotRequest {
        robot: Some(file.display().to_string()),
        ..RobotRequest::default()
    })
    .expect("robot")
    .expect("a model");
    for (i, p) in report.placement.points.iter().enumerate() {
        let x = Vector3::from(p.expect("a sensor on every link"));
        assert!(x.norm() <= mounting.reach + 1e-12);
        assert!(x.xy().norm() >= mounting.axis_margin - 1e-12);
        let d: Vec<f64> = model
            .collision_of(i)
            .iter()
            .filter_map(|c| c.signed_distance(&x))
            .collect();
        assert!(d.iter().all(|&d| d >= -1e-9), "link {i}: inside {d:?}");
        if !d.is_empty() {
            let nearest = d.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= mounting.bracket + 1e-9,
                "link {i}: {nearest} m off"
            );
        }
    }
    let md = std::fs::read_to_string(out.join("placement.md")).expect("placement.md");
    assert!(md.contains("collision primitive"), "{md}");
    assert!(md.contains("mesh(es) only (not read)"), "{md}");
    let json = std::fs::read_to_string(out.join("placement.json")).expect("placement.json");
    assert!(
        json.contains("\"mesh_only\"") && json.contains("\"primitives\""),
        "{json}"
    );
}

#[test]
fn a_bad_bracket_is_refused_before_anything_is_written() {
    let ws = Workspace::locate();
    let dir = tempfile::tempdir().expect("tempdir");
    for bad in [-0.01, f64::NAN, f64::INFINITY] {
        let out = dir.path().join("out");
        let err = run(
            &ws,
            &PlacementOptions {
                mounting: Mounting {
                    bracket: bad,
                    ..Mounting::default()
                },
                out: out.clone(),
                motions: 2,
                ..PlacementOptions::default()
            },
        )
        .expect_err("refused");
        assert!(err.to_string().contains("--bracket"), "{err}");
        assert!(!out.exists(), "{bad}: something was written");
    }
}
