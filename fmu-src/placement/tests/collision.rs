//! The surface rule (issue 14): on a URDF arm with collision boxes, cylinders and a sphere,
//! every optimised point is outside every primitive of its link, within the bracket of the
//! nearest surface, within the reach and off the axes (checked here from the geometry); the
//! rule's refusals; a link whose geometry is beyond the reach is an error naming it; a
//! mesh-only link keeps the reach and axis rule.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use nalgebra::Vector3;
use placement::{
    Estimator, Inadmissible, JointRange, Mounting, Noise, PlacementError, Predictor, Robot,
    SearchOptions, SurfaceRule, optimise,
};
use robot::RobotModel;

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02"/></inertial>"#;

/// A 3-joint arm: j1 about z (a cylinder around its axis), j2 about y 0.3 m up (a box along
/// x), j3 about y 0.3 m out (a cylinder along x and a sphere at its end; `l3_extra` more).
fn arm(l3_extra: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="three">
  <link name="base"/>
  <link name="l1">{INERTIAL}
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision>
  </link>
  <link name="l2">{INERTIAL}
    <collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.08 0.08"/></geometry></collision>
  </link>
  <link name="l3">{INERTIAL}
    <collision><origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.25"/></geometry></collision>
    <collision><origin xyz="0.25 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>
    {l3_extra}
  </link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
</robot>"#
    )
}

fn placement_robot(m: &RobotModel) -> Robot {
    Robot {
        joints: m.chain.joints.clone(),
        ranges: m
            .joints
            .iter()
            .map(|j| {
                let [lower, upper] = j.limits.position.unwrap();
                JointRange {
                    lower,
                    upper,
                    velocity: j.limits.velocity,
                    acceleration: j.limits.acceleration,
                }
            })
            .collect(),
        gravity: m.chain.gravity,
        link_names: m.link_names.clone(),
        collision: m.collision.clone(),
    }
}

fn small() -> SearchOptions {
    SearchOptions {
        directions: 16,
        shells: 4,
        sweeps: 2,
        search_motions: 4,
        seed: 5,
    }
}

fn model(extra: &str) -> RobotModel {
    RobotModel::from_urdf(&arm(extra), "three.urdf", None, None, None).unwrap()
}

fn start(m: &RobotModel) -> Vec<Vector3<f64>> {
    m.sensors.iter().map(|s| s.position()).collect()
}

#[test]
fn every_optimised_point_is_on_or_near_a_surface_outside_every_primitive() {
    let m = model("");
    let robot = placement_robot(&m);
    for i in 0..3 {
        assert!(matches!(
            robot.surface_rule(i),
            SurfaceRule::Primitives { meshes: 0, .. }
        ));
    }
    for (est, mounting) in [
        (Estimator::Ekf, Mounting::default()),
        (
            Estimator::EkfFull,
            Mounting {
                bracket: 0.0,
                ..Mounting::default()
            },
        ),
    ] {
        let motions = placement::sample_motions(&robot.ranges, 6, 2);
        let pred = Predictor::new(robot.clone(), Noise::default(), est, motions).unwrap();
        let pl = optimise(&pred, &mounting, &start(&m), &small()).unwrap();
        for (i, p) in pl.points.iter().enumerate() {
            let x = Vector3::from(p.unwrap());
            let d: Vec<f64> = m.collision[i]
                .iter()
                .map(|c| c.signed_distance(&x).unwrap())
                .collect();
            assert!(
                d.iter().all(|&d| d >= -1e-9),
                "link {i}: {x:?} inside: {d:?}"
            );
            let nearest = d.iter().copied().fold(f64::INFINITY, f64::min);
            assert!(
                nearest <= mounting.bracket + 1e-9,
                "link {i}: {x:?} {nearest} m from the surface"
            );
            assert!(x.norm() <= mounting.reach + 1e-12);
            assert!(x.xy().norm() >= mounting.axis_margin - 1e-12);
            if let Some(next) = m.chain.joints.get(i + 1) {
                let t = next.isometry(0.0);
                let u = t.rotation * Vector3::z();
                let v = x - t.translation.vector;
                assert!((v - u * v.dot(&u)).norm() >= mounting.axis_margin - 1e-12);
            }
        }
        assert!(pl.predicted.iter().all(|s| s.is_finite()));
    }
}

#[test]
fn the_rule_refuses_points_inside_and_beyond_the_bracket() {
    let robot = placement_robot(&model(""));
    let mt = Mounting::default();
    // Link 2's box spans x 0 … 0.3, y and z ±0.04.
    assert!(matches!(
        mt.check(&robot, 1, &Vector3::new(0.15, 0.0, 0.0)),
        Err(Inadmissible::InsideCollision { shape: 0, .. })
    ));
    match mt.check(&robot, 1, &Vector3::new(0.15, 0.2, 0.0)) {
        Err(Inadmissible::BeyondBracket { shape: 0, distance }) => {
            assert!((distance - 0.16).abs() < 1e-12);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(mt.check(&robot, 1, &Vector3::new(0.15, 0.07, 0.0)), Ok(()));
    // Link 3: the sphere (0.25 m out) is the nearest primitive, 0.15 m off.
    assert!(matches!(
        mt.check(&robot, 2, &Vector3::new(0.25, 0.0, 0.2)),
        Err(Inadmissible::BeyondBracket { shape: 1, .. })
    ));
}

#[test]
fn geometry_beyond_the_reach_is_an_error_naming_the_link() {
    // Link 3's only collision geometry: a box 2 m out, beyond the 0.4 m reach.
    let text = arm("")
        .replace(
            r#"<collision><origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.04" length="0.25"/></geometry></collision>"#,
            r#"<collision><origin xyz="2 0 0"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision>"#,
        )
        .replace(
            r#"<collision><origin xyz="0.25 0 0"/><geometry><sphere radius="0.05"/></geometry></collision>"#,
            "",
        );
    let m = RobotModel::from_urdf(&text, "far.urdf", None, None, None).unwrap();
    assert_eq!(m.collision[2].len(), 1);
    let robot = placement_robot(&m);
    let motions = placement::sample_motions(&robot.ranges, 2, 1);
    let pred = Predictor::new(robot, Noise::default(), Estimator::Ekf, motions).unwrap();
    let err = optimise(&pred, &Mounting::default(), &start(&m), &small()).unwrap_err();
    assert!(
        matches!(
            err,
            PlacementError::NoAdmissiblePose {
                link: 2,
                bracket: Some(_),
                ..
            }
        ),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(text.contains("link 3 (l3)"), "{text}");
    assert!(
        text.contains("collision primitives") && text.contains("--bracket"),
        "{text}"
    );
}

#[test]
fn a_mesh_only_link_keeps_the_reach_and_axis_rule() {
    let text = arm("").replace(
        r#"<collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.08 0.08"/></geometry></collision>"#,
        r#"<collision><geometry><mesh filename="l2.stl"/></geometry></collision>"#,
    );
    let m = RobotModel::from_urdf(&text, "mesh.urdf", None, None, None).unwrap();
    let robot = placement_robot(&m);
    assert_eq!(robot.surface_rule(1), SurfaceRule::MeshOnly { meshes: 1 });
    // Far from any surface, fine on the mesh-only link.
    assert_eq!(
        Mounting::default().check(&robot, 1, &Vector3::new(0.15, 0.2, 0.0)),
        Ok(())
    );
    assert!(
        placement::candidates(&robot, &Mounting::default(), 1, &small())
            .unwrap()
            .iter()
            .any(|x| x.norm() > 0.3)
    );
}
