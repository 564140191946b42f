//! The URDF's `<collision>` (issue 14): boxes, cylinders and spheres in our joint frames,
//! lumped links' geometry on their chain link, meshes recorded, refusals naming the link;
//! the signed distance to each primitive against hand-computed values; `robot.json` carries
//! the key only when some link has geometry.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use nalgebra::Vector3;
use robot::RobotModel;
use robot::collision::{CollisionShape, Geometry};
use robot::urdf::{UrdfProblem, parse_chain};

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02"/></inertial>"#;

/// base → j1 (about z, 0.3 m up) → l1 (a box 0.1 × 0.2 × 0.3 centred 0.15 m up) → j2 (about
/// URDF y, 0.5 m up) → l2 (a cylinder r 0.05, 0.4 long along URDF x from 0 to 0.4) → fixed
/// flange 0.4 m out along x (a sphere r 0.03 and a mesh).
fn arm(l1_collision: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="boxes">
  <link name="base"/>
  <link name="l1">{INERTIAL}{l1_collision}</link>
  <link name="l2">{INERTIAL}
    <collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>
  </link>
  <link name="flange">
    <collision><origin xyz="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>
    <collision><geometry><mesh filename="package://x/flange.stl"/></geometry></collision>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="fix" type="fixed"><parent link="l2"/><child link="flange"/><origin xyz="0.4 0 0"/></joint>
</robot>"#
    )
}

const BOX: &str = r#"<collision><origin xyz="0 0 0.15"/><geometry><box size="0.1 0.2 0.3"/></geometry></collision>"#;

fn sd(c: &CollisionShape, x: [f64; 3]) -> f64 {
    c.signed_distance(&Vector3::from(x)).unwrap()
}

#[test]
fn boxes_cylinders_spheres_in_our_frames_meshes_recorded() {
    let c = parse_chain(&arm(BOX), None).unwrap();
    assert_eq!(c.collision.len(), 2);
    // Link 1 (axis z: our frame is the URDF's): the box's +x face centre, 2 cm out, its centre.
    let b = &c.collision[0][0];
    assert_eq!(
        b.geometry,
        Geometry::Box {
            size: [0.1, 0.2, 0.3]
        }
    );
    assert!(sd(b, [0.05, 0.0, 0.15]).abs() < 1e-12);
    assert!((sd(b, [0.07, 0.0, 0.15]) - 0.02).abs() < 1e-12);
    assert!((sd(b, [0.0, 0.0, 0.15]) + 0.05).abs() < 1e-12);
    assert!((sd(b, [0.0, 0.0, 0.32]) - 0.02).abs() < 1e-12);
    // Link 2 turns about URDF y: our frame is the URDF's turned by Rx(−90°), a URDF point
    // (x, y, z) is ours (x, −z, y). The cylinder's top at URDF (0.2, 0, 0.05) is ours
    // (0.2, −0.05, 0); its end cap at URDF x = 0.4.
    let l2 = &c.collision[1];
    assert_eq!(l2.len(), 3);
    let cyl = &l2[0];
    assert_eq!(cyl.urdf_link, "l2");
    assert!(sd(cyl, [0.2, -0.05, 0.0]).abs() < 1e-9);
    assert!((sd(cyl, [0.2, -0.08, 0.0]) - 0.03).abs() < 1e-9);
    assert!((sd(cyl, [0.2, 0.0, 0.09]) - 0.04).abs() < 1e-9);
    assert!((sd(cyl, [0.45, 0.0, 0.0]) - 0.05).abs() < 1e-9);
    // The flange's sphere, lumped onto link 2, 0.4 m out along x.
    let sph = &l2[1];
    assert_eq!(sph.urdf_link, "flange");
    assert!((sd(sph, [0.4, 0.0, 0.1]) - 0.07).abs() < 1e-12);
    assert!((sd(sph, [0.4, 0.03, 0.0])).abs() < 1e-12);
    // The mesh: recorded, not read.
    assert_eq!(
        l2[2].geometry,
        Geometry::Mesh {
            filename: "package://x/flange.stl".into(),
            scale: [1.0; 3],
            mesh: None,
        }
    );
    assert!(!l2[2].is_primitive() && l2[2].signed_distance(&Vector3::zeros()).is_none());
}

#[test]
fn robot_json_carries_collision_only_when_some_link_has_it() {
    let m = RobotModel::from_urdf(&arm(BOX), "boxes.urdf", None, None, None).unwrap();
    assert_eq!(m.collision.len(), 2);
    assert_eq!(m.collision_of(1).len(), 3);
    let text = m.to_json();
    assert!(text.contains("\"collision\""));
    assert_eq!(RobotModel::from_json(&text).unwrap(), m);
    // Without any <collision>: no key, the document of before.
    let bare = arm("").replace(
        r#"<collision><origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision>"#,
        "",
    );
    let bare = bare
        .replace(r#"<collision><origin xyz="0 0 0"/><geometry><sphere radius="0.03"/></geometry></collision>"#, "")
        .replace(r#"<collision><geometry><mesh filename="package://x/flange.stl"/></geometry></collision>"#, "");
    let m = RobotModel::from_urdf(&bare, "bare.urdf", None, None, None).unwrap();
    assert!(m.collision.is_empty());
    assert!(!m.to_json().contains("collision"));
}

#[test]
fn malformed_collision_is_refused_naming_the_link() {
    for (bad, says, problem) in [
        (
            r#"<collision><geometry><cylinder radius="abc" length="0.1"/></geometry></collision>"#,
            "<cylinder> radius",
            UrdfProblem::Malformed,
        ),
        (
            r#"<collision><geometry><box size="0.1 -0.2 0.3"/></geometry></collision>"#,
            "must not be negative",
            UrdfProblem::Malformed,
        ),
        (
            r#"<collision><geometry><sphere radius="inf"/></geometry></collision>"#,
            "not finite",
            UrdfProblem::NonFinite,
        ),
        (
            r#"<collision><geometry></geometry></collision>"#,
            "no <box>, <cylinder>, <sphere> or <mesh>",
            UrdfProblem::Malformed,
        ),
        (
            r#"<collision><origin xyz="0 0"/><geometry><sphere radius="0.1"/></geometry></collision>"#,
            "<origin>",
            UrdfProblem::Malformed,
        ),
    ] {
        let e = parse_chain(&arm(bad), None).unwrap_err();
        assert_eq!(e.problem, problem, "{bad}: {e}");
        assert_eq!(e.element.as_deref(), Some(r#"<link name="l1">"#), "{e}");
        assert!(e.to_string().contains(says), "{bad}: {e}");
        assert!(e.to_string().contains("<collision> 1"), "{e}");
    }
}

#[test]
fn signed_distances_by_hand() {
    let at = |geometry: Geometry| CollisionShape {
        urdf_link: "l".into(),
        rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        position: [0.0; 3],
        geometry,
    };
    let b = at(Geometry::Box {
        size: [2.0, 2.0, 2.0],
    });
    assert!((sd(&b, [2.0, 2.0, 2.0]) - 3f64.sqrt()).abs() < 1e-12);
    assert!((sd(&b, [2.0, 0.5, 0.0]) - 1.0).abs() < 1e-12);
    assert!((sd(&b, [0.5, 0.0, 0.0]) + 0.5).abs() < 1e-12);
    let c = at(Geometry::Cylinder {
        radius: 1.0,
        length: 2.0,
    });
    assert!((sd(&c, [2.0, 0.0, 2.0]) - 2f64.sqrt()).abs() < 1e-12);
    assert!((sd(&c, [0.0, 3.0, 0.5]) - 2.0).abs() < 1e-12);
    assert!((sd(&c, [0.0, 0.0, 0.0]) + 1.0).abs() < 1e-12);
    assert!((sd(&c, [0.5, 0.0, 0.8]) + 0.2).abs() < 1e-12);
    let s = at(Geometry::Sphere { radius: 1.0 });
    assert!((sd(&s, [0.0, 3.0, 4.0]) - 4.0).abs() < 1e-12);
    // A box turned a quarter about z and moved: its long x edge lies along frame y.
    let turned = CollisionShape {
        rotation: [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
        position: [1.0, 0.0, 0.0],
        ..at(Geometry::Box {
            size: [4.0, 1.0, 1.0],
        })
    };
    assert!((sd(&turned, [1.0, 2.5, 0.0]) - 0.5).abs() < 1e-12);
    assert!((sd(&turned, [2.0, 0.0, 0.0]) - 0.5).abs() < 1e-12);
    // The closest point of an outside point is on the surface, that far away.
    for g in [&b, &c, &s, &turned] {
        let x = Vector3::new(3.0, -2.0, 1.5);
        let p = g.closest_point(&x).unwrap();
        assert!(g.signed_distance(&p).unwrap().abs() < 1e-12);
        assert!(((x - p).norm() - g.signed_distance(&x).unwrap()).abs() < 1e-12);
    }
}
