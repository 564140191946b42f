//! STL collision meshes: a unit cube written by the test as binary and as ASCII STL (12
//! triangles) → signed distances and closest points by hand; a URDF's `package://` mesh
//! resolved through the package folders (explicit, then ROS_PACKAGE_PATH-style), its scale
//! honoured; a mesh not found stays unread.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use std::ffi::OsStr;
use std::path::PathBuf;

use nalgebra::Vector3;
use robot::RobotModel;
use robot::mesh::{MeshOutcome, TriMesh, load_meshes, package_dirs, parse_stl, resolve};

/// The unit cube [-0.5, 0.5]³, 12 triangles wound outward.
pub fn cube() -> Vec<[[f32; 3]; 3]> {
    let v = |i: usize| {
        [
            if i & 1 == 0 { -0.5 } else { 0.5 },
            if i & 2 == 0 { -0.5 } else { 0.5 },
            if i & 4 == 0 { -0.5 } else { 0.5 },
        ]
    };
    // Quads (counter-clockwise seen from outside).
    let quads = [
        [0, 2, 3, 1], // z = -0.5
        [4, 5, 7, 6], // z = +0.5
        [0, 1, 5, 4], // y = -0.5
        [2, 6, 7, 3], // y = +0.5
        [0, 4, 6, 2], // x = -0.5
        [1, 3, 7, 5], // x = +0.5
    ];
    let mut t = Vec::new();
    for q in quads {
        t.push([v(q[0]), v(q[1]), v(q[2])]);
        t.push([v(q[0]), v(q[2]), v(q[3])]);
    }
    t
}

fn binary(t: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut b = vec![0u8; 80];
    b.extend_from_slice(&(t.len() as u32).to_le_bytes());
    for tri in t {
        b.extend_from_slice(&[0u8; 12]);
        for p in tri {
            for x in p {
                b.extend_from_slice(&x.to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
    }
    b
}

fn ascii(t: &[[[f32; 3]; 3]]) -> String {
    let mut s = String::from("solid cube\n");
    for tri in t {
        s.push_str("  facet normal 0 0 0\n    outer loop\n");
        for p in tri {
            s.push_str(&format!("      vertex {} {} {}\n", p[0], p[1], p[2]));
        }
        s.push_str("    endloop\n  endfacet\n");
    }
    s.push_str("endsolid cube\n");
    s
}

fn check_cube(m: &TriMesh, k: f64) {
    assert_eq!(m.triangles.len(), 12);
    assert!(m.closed);
    let sd = |x: f64, y: f64, z: f64| m.signed_distance(&Vector3::new(x, y, z));
    // Inside: minus the depth to the nearest face.
    assert!((sd(0.0, 0.0, 0.0) + 0.5 * k).abs() < 1e-9);
    assert!((sd(0.3 * k, 0.0, 0.0) + 0.2 * k).abs() < 1e-9);
    // Outside: the distance to a face, an edge, a corner.
    assert!((sd(1.0 * k, 0.0, 0.0) - 0.5 * k).abs() < 1e-9);
    assert!((sd(0.6 * k, 0.6 * k, 0.0) - 0.1 * k * 2f64.sqrt()).abs() < 1e-9);
    assert!((sd(0.6 * k, 0.6 * k, 0.6 * k) - 0.1 * k * 3f64.sqrt()).abs() < 1e-9);
    let (c, d) = m.closest(&Vector3::new(2.0 * k, 0.1 * k, -0.2 * k));
    assert!((c - Vector3::new(0.5 * k, 0.1 * k, -0.2 * k)).norm() < 1e-9);
    assert!((d - 1.5 * k).abs() < 1e-9);
    let (c, _) = m.closest(&Vector3::new(1.0 * k, 1.0 * k, 0.0));
    assert!((c - Vector3::new(0.5 * k, 0.5 * k, 0.0)).norm() < 1e-9);
    assert!((m.bounding_radius() - 0.5 * k * 3f64.sqrt()).abs() < 1e-6);
}

#[test]
fn binary_and_ascii_cubes_give_hand_distances() {
    let b = parse_stl(&binary(&cube())).unwrap();
    let a = parse_stl(ascii(&cube()).as_bytes()).unwrap();
    assert_eq!(a, b);
    check_cube(&TriMesh::new(&b, [1.0; 3]).unwrap(), 1.0);
    check_cube(&TriMesh::new(&a, [2.0; 3]).unwrap(), 2.0);
    // Not STL.
    assert!(parse_stl(b"hello").is_err());
    assert!(parse_stl(b"solid x\n vertex 1 2 3\n").is_err());
    // An open mesh (one face missing): unsigned, the centre counts as outside.
    let open = TriMesh::new(&cube()[..10], [1.0; 3]).unwrap();
    assert!(!open.closed);
    assert!((open.signed_distance(&Vector3::zeros()) - 0.5).abs() < 1e-9);
}

/// A 1-joint URDF whose link has `mesh` as its collision geometry.
fn urdf(mesh: &str) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="m">
  <link name="base"/>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial>
    <collision><origin xyz="0.2 0 0"/><geometry>{mesh}</geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-2" upper="2" effort="50" velocity="2"/></joint>
</robot>"#
    )
}

/// A scratch folder removed on drop.
struct Dir(PathBuf);

impl Dir {
    fn path(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

#[test]
fn package_uri_resolves_through_the_package_folders_with_its_scale() {
    let dir = Dir(std::env::temp_dir().join(format!("qddot-mesh-{}", std::process::id())));
    let share = dir.path().join("share");
    std::fs::create_dir_all(share.join("pkg/meshes")).unwrap();
    std::fs::write(share.join("pkg/meshes/cube.stl"), binary(&cube())).unwrap();
    let uri = "package://pkg/meshes/cube.stl";
    let want = share.join("pkg/meshes/cube.stl");
    // DIR/NAME/rest, and DIR/rest when DIR ends in NAME; explicit before the environment's.
    assert_eq!(
        resolve(uri, None, std::slice::from_ref(&share)),
        Some(want.clone())
    );
    assert_eq!(resolve(uri, None, &[share.join("pkg")]), Some(want.clone()));
    let env = std::env::join_paths([dir.path().join("nowhere"), share.clone()]).unwrap();
    let dirs = package_dirs(&[dir.path().join("none")], Some(env.as_os_str()));
    assert_eq!(dirs.len(), 3);
    assert_eq!(resolve(uri, None, &dirs), Some(want.clone()));
    assert_eq!(
        resolve(uri, None, &package_dirs(&[], Some(OsStr::new("")))),
        None
    );
    // Relative to the URDF's folder; file://.
    assert_eq!(
        resolve("pkg/meshes/cube.stl", Some(&share), &[]),
        Some(want.clone())
    );
    let file_uri = format!("file://{}", want.display());
    assert_eq!(resolve(&file_uri, None, &[]), Some(want.clone()));

    let text = urdf(&format!(r#"<mesh filename="{uri}" scale="0.1 0.2 0.3"/>"#));
    let mut m = RobotModel::from_urdf(&text, "m.urdf", None, None, None).unwrap();
    // robot.json records the filename and the scale, never the triangles.
    let json = serde_json::to_string(&m).unwrap();
    assert!(json.contains(uri) && json.contains("scale") && !json.contains("triangles"));
    let loads = load_meshes(&mut m.collision, None, std::slice::from_ref(&share));
    assert_eq!(loads.len(), 1);
    assert!(matches!(
        loads[0].outcome,
        MeshOutcome::Read {
            triangles: 12,
            closed: true,
            ..
        }
    ));
    assert!(
        loads[0]
            .to_string()
            .starts_with("mesh read: package://pkg/meshes/cube.stl")
    );
    assert_eq!(serde_json::to_string(&m).unwrap(), json);
    let c = &m.collision[0][0];
    assert!(c.has_surface() && !c.is_primitive());
    // The cube scaled to 0.1 × 0.2 × 0.3 at x = 0.2 (frame 1).
    let sd = |x: f64, y: f64, z: f64| c.signed_distance(&Vector3::new(x, y, z)).unwrap();
    assert!((sd(0.2, 0.0, 0.0) + 0.05).abs() < 1e-6);
    assert!((sd(0.2, 0.0, 0.25) - 0.1).abs() < 1e-6);
    assert!((sd(0.2, 0.3, 0.0) - 0.2).abs() < 1e-6);
    assert!((sd(0.4, 0.0, 0.0) - 0.15).abs() < 1e-6);
    let p = c.closest_point(&Vector3::new(0.2, 0.0, 1.0)).unwrap();
    assert!((p - Vector3::new(0.2, 0.0, 0.15)).norm() < 1e-6);

    // Not found: stays unread, said so.
    let mut m = RobotModel::from_urdf(
        &urdf(r#"<mesh filename="package://nope/x.stl"/>"#),
        "m.urdf",
        None,
        None,
        None,
    )
    .unwrap();
    let loads = load_meshes(&mut m.collision, None, &[share]);
    assert_eq!(loads[0].outcome, MeshOutcome::NotFound);
    assert_eq!(loads[0].to_string(), "mesh not found: package://nope/x.stl");
    assert!(!m.collision[0][0].has_surface());
}
