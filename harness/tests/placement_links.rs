//! `harness placement --links` (issue 14 item 3): sensors on a subset of the links, end to
//! end. The layout file lists the links as `mounted` and round-trips through the robot a
//! `pack --sensors` builds; the packed system with those links mounted runs the study, and no
//! joint without a sensor is worse than the KF on it; a bad `--links` is refused before
//! anything is written.

// Per-link arrays side by side.
#![allow(clippy::needless_range_loop)]

use harness::placement::{PlacementOptions, run};
use harness::robots::{RobotRequest, robot_model};
use harness::systems::{read_model_description, start_bool};
use harness::workspace::Workspace;
use nalgebra::Vector3;

const MOUNTED: [bool; 7] = [false, true, false, true, false, true, false];

fn panda() -> RobotRequest {
    RobotRequest {
        robot: Some("panda".into()),
        ..RobotRequest::default()
    }
}

/// Panda, sensors on links 2, 4, 6 (one by name, two by index), verified on one short study:
/// both layouts packed (DIR/fmu-default, DIR/fmu) and co-simulated.
#[test]
fn a_subset_of_the_links_packs_runs_and_no_unequipped_joint_is_worse_than_the_kf() {
    let ws = Workspace::locate();
    let dir = tempfile::tempdir().expect("tempdir");
    let report = run(
        &ws,
        &PlacementOptions {
            robot: panda(),
            links: Some(vec!["link2".into(), "4".into(), "6".into()]),
            out: dir.path().to_path_buf(),
            motions: 8,
            verify: true,
            verify_seeds: vec![4242],
            stop_time: 6.0,
            build: false,
            ..PlacementOptions::default()
        },
    )
    .expect("placement --links 2,4,6 --verify");
    let p = &report.placement;
    for i in 0..7 {
        assert_eq!(p.points[i].is_some(), MOUNTED[i], "link {}", i + 1);
    }
    // layout.json: `mounted` and a pose for those links only; read back as `pack --sensors`
    // reads it, the listed links keep their optimised points, the others the default layout.
    let layout = dir.path().join("layout.json");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&layout).expect("layout.json"))
            .expect("json");
    assert_eq!(
        doc["mounted"],
        serde_json::json!(["link2", "link4", "link6"])
    );
    let keys: Vec<&String> = doc["sensors"]
        .as_object()
        .expect("sensors")
        .keys()
        .collect();
    assert_eq!(keys, ["link2", "link4", "link6"]);
    let plain = robot_model(&panda()).expect("panda").expect("model");
    let model = robot_model(&RobotRequest {
        sensors: Some(layout),
        ..panda()
    })
    .expect("layout accepted")
    .expect("model");
    assert_eq!(model.mounted, MOUNTED);
    for i in 0..7 {
        let x = model.sensors[i].position();
        match p.points[i] {
            Some(q) => assert!((x - Vector3::from(q)).norm() < 1e-12, "link {}", i + 1),
            None => assert_eq!(model.sensors[i], plain.sensors[i], "link {}", i + 1),
        }
    }
    // The packed estimators start with those links mounted.
    for fmu in ["fmu", "fmu-default"] {
        let md = read_model_description(&dir.path().join(fmu).join("JointStateEstimator.fmu"))
            .expect("modelDescription");
        for i in 0..7 {
            let name = format!("sensor_mounted[{}]", i + 1);
            assert_eq!(
                start_bool(&md, &name).expect(&name),
                MOUNTED[i],
                "{fmu}: {name}"
            );
        }
    }
    // The study: an unequipped joint's EKF is its KF; the sensors help where they sit.
    let m = report.measured.as_ref().expect("measured");
    let (ekf, kf) = (&m.ekf[0], &m.kf[0]);
    println!("ekf {ekf:.3?}\nkf  {kf:.3?}");
    let off: Vec<f64> = (0..7).map(|j| ekf[j] / p.predicted[j] - 1.0).collect();
    println!("measured / predicted − 1: {off:.3?}");
    for j in 0..7 {
        if !MOUNTED[j] {
            assert!(
                ekf[j] <= kf[j] * (1.0 + 1e-6),
                "joint {} (no sensor): EKF {} vs KF {}",
                j + 1,
                ekf[j],
                kf[j]
            );
        }
    }
    assert!(
        ekf[1] < 0.8 * kf[1],
        "joint 2: EKF {} vs KF {}",
        ekf[1],
        kf[1]
    );
    let md = std::fs::read_to_string(dir.path().join("placement.md")).expect("placement.md");
    assert!(md.contains("Which sensors matter most"), "{md}");
    assert_eq!(report.ranking.len(), 4);
    let mut all = report.ranking[3].links.clone();
    all.sort_unstable();
    assert_eq!(all, [2, 4, 6]);
    for k in 0..4 {
        assert!(
            md.contains(&format!("\n| {k} | ")),
            "no ranking row {k}:\n{md}"
        );
    }
}

/// Bad lists are refused naming what is wrong, and nothing is written.
#[test]
fn a_bad_links_list_is_refused_before_anything_is_written() {
    let ws = Workspace::locate();
    let cases: [(&[&str], &str); 5] = [
        (&["2", "9"], "link \"9\": is neither a link of the chain"),
        (&["link3", "elbow"], "link \"elbow\""),
        (&["4", "4"], "link \"4\" is given twice"),
        (&["2", "link2"], "both name link 2"),
        (&[], "no link is named"),
    ];
    for (links, want) in cases {
        let dir = tempfile::tempdir().expect("tempdir");
        let out = dir.path().join("out");
        let err = run(
            &ws,
            &PlacementOptions {
                robot: panda(),
                links: Some(links.iter().map(|s| (*s).to_owned()).collect()),
                out: out.clone(),
                motions: 2,
                ..PlacementOptions::default()
            },
        )
        .expect_err("refused");
        let text = format!("{err:#}");
        assert!(text.contains("--links"), "{text}");
        assert!(text.contains(want), "{links:?}: {text}");
        assert!(!out.exists(), "{links:?}: something was written");
    }
}
