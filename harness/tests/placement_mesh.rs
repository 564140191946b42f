//! `harness placement` with STL collision meshes: a 3-joint arm whose links are a unit cube
//! mesh (`package://pkg/meshes/cube.stl`, scaled per link) found through `--package-path`
//! and through ROS_PACKAGE_PATH: every optimised point outside its link's mesh and within the
//! bracket of its surface; the Panda of example-robot-data (when its package is installed in
//! the repo's venv): the meshes of links 1–7 read, the runtime printed (the issue's ≤ 60 s is a figure of the
//! README's "Measured" table, not an assertion).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use harness::placement::{PlacementOptions, run};
use harness::robots::RobotRequest;
use harness::workspace::Workspace;
use nalgebra::Vector3;
use placement::{Mounting, SurfaceRule};

const INERTIAL: &str = r#"<inertial><origin xyz="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" iyy="0.02" izz="0.02"/></inertial>"#;

/// A binary STL of the unit cube [-0.5, 0.5]³ (12 triangles, wound outward).
fn cube_stl() -> Vec<u8> {
    let v = |i: usize| {
        [
            if i & 1 == 0 { -0.5f32 } else { 0.5 },
            if i & 2 == 0 { -0.5 } else { 0.5 },
            if i & 4 == 0 { -0.5 } else { 0.5 },
        ]
    };
    let quads = [
        [0, 2, 3, 1],
        [4, 5, 7, 6],
        [0, 1, 5, 4],
        [2, 6, 7, 3],
        [0, 4, 6, 2],
        [1, 3, 7, 5],
    ];
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&12u32.to_le_bytes());
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            b.extend_from_slice(&[0u8; 12]);
            for i in t {
                for x in v(i) {
                    b.extend_from_slice(&x.to_le_bytes());
                }
            }
            b.extend_from_slice(&[0u8; 2]);
        }
    }
    b
}

/// A 3-joint arm, each link a scaled cube mesh (a column, a beam along x, a short beam).
fn urdf() -> String {
    let mesh = |xyz: &str, scale: &str| {
        format!(
            r#"<collision><origin xyz="{xyz}"/><geometry><mesh filename="package://pkg/meshes/cube.stl" scale="{scale}"/></geometry></collision>"#
        )
    };
    format!(
        r#"<?xml version="1.0"?>
<robot name="meshy">
  <link name="base"/>
  <link name="l1">{INERTIAL}{}</link>
  <link name="l2">{INERTIAL}{}</link>
  <link name="l3">{INERTIAL}{}</link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
</robot>"#,
        mesh("0 0 0.15", "0.12 0.12 0.3"),
        mesh("0.15 0 0", "0.3 0.08 0.08"),
        mesh("0.125 0 0", "0.25 0.08 0.08"),
    )
}

/// The folder with pkg/meshes/cube.stl and the URDF in it.
fn setup(dir: &Path) -> (PathBuf, PathBuf) {
    let share = dir.join("share");
    std::fs::create_dir_all(share.join("pkg/meshes")).expect("mkdir");
    std::fs::write(share.join("pkg/meshes/cube.stl"), cube_stl()).expect("stl");
    let file = dir.join("meshy.urdf");
    std::fs::write(&file, urdf()).expect("urdf");
    (share, file)
}

#[test]
fn optimised_points_keep_to_the_mesh_surfaces() {
    let ws = Workspace::locate();
    let dir = tempfile::tempdir().expect("tempdir");
    let (share, file) = setup(dir.path());
    let out = dir.path().join("out");
    let mounting = Mounting {
        bracket: 0.02,
        ..Mounting::default()
    };
    let req = RobotRequest {
        robot: Some(file.display().to_string()),
        package_path: vec![dir.path().join("elsewhere"), share],
        ..RobotRequest::default()
    };
    let report = run(
        &ws,
        &PlacementOptions {
            robot: req.clone(),
            mounting,
            out: out.clone(),
            motions: 6,
            ..PlacementOptions::default()
        },
    )
    .expect("placement");
    for rule in &report.surface {
        assert_eq!(
            *rule,
            SurfaceRule::Primitives {
                primitives: 0,
                read: 1,
                meshes: 0
            }
        );
    }
    assert_eq!(report.meshes.len(), 3);
    assert!(
        report.meshes.iter().all(|m| m.contains("mesh read:")),
        "{:?}",
        report.meshes
    );
    let mut model = harness::robots::robot_model(&req)
        .expect("robot")
        .expect("a model");
    harness::robots::load_meshes(&req, &mut model);
    for (i, p) in report.placement.points.iter().enumerate() {
        let x = Vector3::from(p.expect("a sensor on every link"));
        let c = &model.collision_of(i)[0];
        let d = c.signed_distance(&x).expect("a read mesh");
        assert!(d >= -1e-9, "link {i}: inside by {d}");
        assert!(d <= mounting.bracket + 1e-9, "link {i}: {d} m off");
        assert!(x.norm() <= mounting.reach + 1e-12);
    }
    let md = std::fs::read_to_string(out.join("placement.md")).expect("placement.md");
    assert!(
        md.contains("mesh read: package://pkg/meshes/cube.stl"),
        "{md}"
    );
}

#[test]
fn ros_package_path_is_searched_and_a_missing_mesh_is_reported() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (share, file) = setup(dir.path());
    let out = dir.path().join("out");
    let env = std::env::join_paths([dir.path().join("nowhere"), share]).expect("paths");
    // The command's stdout, once it succeeded.
    let run = |env: &std::ffi::OsStr| {
        let o = Command::new(env!("CARGO_BIN_EXE_harness"))
            .args(["placement", "--robot"])
            .arg(&file)
            .arg("--out")
            .arg(&out)
            .env("ROS_PACKAGE_PATH", env)
            .output()
            .expect("harness");
        let stdout = String::from_utf8_lossy(&o.stdout).into_owned();
        assert!(
            o.status.success(),
            "{stdout}{}",
            String::from_utf8_lossy(&o.stderr)
        );
        stdout
    };
    let stdout = run(&env);
    assert_eq!(
        stdout
            .matches("mesh read: package://pkg/meshes/cube.stl")
            .count(),
        3,
        "{stdout}"
    );
    let stdout = run(dir.path().join("nowhere").as_os_str());
    assert_eq!(
        stdout
            .matches("mesh not found: package://pkg/meshes/cube.stl")
            .count(),
        3,
        "{stdout}"
    );
    assert!(stdout.contains("mesh(es) only (not read)"), "{stdout}");
}

#[test]
fn panda_of_example_robot_data_reads_its_meshes() {
    let share = Workspace::locate()
        .root
        .join(".venv/lib/python3.11/site-packages/cmeel.prefix/share");
    let urdf = share.join("example-robot-data/robots/panda_description/urdf/panda.urdf");
    if !urdf.is_file() {
        println!("skipped: {} not installed", urdf.display());
        return;
    }
    let dir = tempfile::tempdir().expect("tempdir");
    let t0 = Instant::now();
    let report = run(
        &Workspace::locate(),
        &PlacementOptions {
            robot: RobotRequest {
                robot: Some(urdf.display().to_string()),
                package_path: vec![share.join("example-robot-data")],
                ..RobotRequest::default()
            },
            out: dir.path().join("out"),
            ..PlacementOptions::default()
        },
    )
    .expect("placement");
    // The runtime is printed, not asserted (the command prints it too; README "Measured").
    println!(
        "panda placement with its meshes: {:.1} s",
        t0.elapsed().as_secs_f64()
    );
    for i in 1..=7 {
        let want = format!(
            "link {i} (panda_link{i}): mesh read: package://example-robot-data/robots/panda_description/meshes/collision/link{i}.stl"
        );
        assert!(
            report.meshes.iter().any(|m| m.starts_with(&want)),
            "{:?}",
            report.meshes
        );
    }
}
