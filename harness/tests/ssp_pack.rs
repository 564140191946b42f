//! SSP write → read round trip, the default system, and FMU packaging.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::io::Read as _;
use std::path::Path;

use cosim::Connection;
use cosim::master::ParameterValue;
use cosim::model_description::BaseType;
use cosim::model_description::ModelDescription;
use cosim::ssp::{Connector, ConnectorKind, Ssd, SspComponent, SspPackage, write_ssp_zip};
use harness::fmus::{CALIBRATOR_INSTANCE, ESTIMATORS, JOINTS};
use harness::pack::{self};
use harness::systems::{
    CalibrationSequence, calibration_ssd, check_joint_counts, default_ssd, joint_count, study_ssd,
};
use harness::workspace::{Workspace, needs_pack};

fn sample_ssd() -> Ssd {
    Ssd {
        name: "round & \"trip\"".into(),
        system_name: "root".into(),
        components: vec![
            SspComponent {
                name: "src".into(),
                source: "resources/A.fmu".into(),
                component_type: Some("application/x-fmu-sharedlibrary".into()),
                connectors: vec![Connector {
                    name: "acc[1].x".into(),
                    kind: ConnectorKind::Output,
                    connector_type: Some(BaseType::Real),
                }],
                parameters: vec![
                    ("k".into(), ParameterValue::Real(0.1 + 0.2)),
                    ("n".into(), ParameterValue::Integer(-3)),
                    ("on".into(), ParameterValue::Boolean(true)),
                    ("mode".into(), ParameterValue::String("a <b> & 'c'".into())),
                ],
            },
            SspComponent {
                name: "dst".into(),
                source: "resources/B.fmu".into(),
                component_type: Some("application/x-fmu-sharedlibrary".into()),
                connectors: vec![
                    Connector {
                        name: "u".into(),
                        kind: ConnectorKind::Input,
                        connector_type: Some(BaseType::Real),
                    },
                    Connector {
                        name: "seed".into(),
                        kind: ConnectorKind::Parameter,
                        connector_type: Some(BaseType::Integer),
                    },
                ],
                parameters: vec![],
            },
        ],
        connections: vec![Connection {
            from_instance: "src".into(),
            from_variable: "acc[1].x".into(),
            to_instance: "dst".into(),
            to_variable: "u".into(),
        }],
        start_time: Some(0.0),
        stop_time: Some(20.0),
        step_size: Some(1e-3),
    }
}

#[test]
fn ssp_zip_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let res = dir.path().join("A.fmu");
    std::fs::write(&res, b"not really an fmu").unwrap();
    let ssp = dir.path().join("x.ssp");
    let ssd = sample_ssd();
    write_ssp_zip(&ssd, &[("A.fmu".into(), res)], &ssp).unwrap();
    let pkg = SspPackage::open(&ssp).unwrap();
    assert_eq!(pkg.ssd, ssd);
    let src = pkg.component_source(&pkg.ssd.components[0]);
    assert_eq!(std::fs::read(src).unwrap(), b"not really an fmu");

    let mut zip = zip::ZipArchive::new(std::fs::File::open(&ssp).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    assert_eq!(names, ["SystemStructure.ssd", "resources/A.fmu"]);
    let mut text = String::new();
    zip.by_name("SystemStructure.ssd")
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    for ns in [cosim::ssp::NS_SSD, cosim::ssp::NS_SSC, cosim::ssp::NS_SSV] {
        assert!(text.contains(ns), "namespace {ns}");
    }
}

#[test]
fn ssp_folder_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let ssd = sample_ssd();
    std::fs::write(dir.path().join("SystemStructure.ssd"), ssd.to_xml()).unwrap();
    assert_eq!(SspPackage::open(dir.path()).unwrap().ssd, ssd);
}

#[test]
fn external_ssv_bindings_are_read() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::create_dir_all(dir.path().join("resources")).unwrap();
    std::fs::write(
        dir.path().join("resources/p.ssv"),
        r#"<ssv:ParameterSet xmlns:ssv="x" version="1.0" name="p"><ssv:Parameters>
           <ssv:Parameter name="gain"><ssv:Real value="4"/></ssv:Parameter></ssv:Parameters></ssv:ParameterSet>"#,
    )
    .unwrap();
    std::fs::write(
        dir.path().join("SystemStructure.ssd"),
        r#"<ssd:SystemStructureDescription xmlns:ssd="y" version="1.0" name="s"><ssd:System name="r">
           <ssd:Elements><ssd:Component name="c" source="resources/C.fmu">
             <ssd:ParameterBindings><ssd:ParameterBinding source="resources/p.ssv"/></ssd:ParameterBindings>
           </ssd:Component></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#,
    )
    .unwrap();
    let pkg = SspPackage::open(dir.path()).unwrap();
    assert_eq!(
        pkg.ssd.components[0].parameters,
        [("gain".to_string(), ParameterValue::Real(4.0))]
    );
}

fn workspace_md(id: &str) -> ModelDescription {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../modelDescription/{id}.xml"));
    ModelDescription::parse(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

#[test]
fn default_system_connects_every_estimator_to_the_same_plant_outputs() {
    let ssd = default_ssd(
        &workspace_md("JointTrajectory"),
        &workspace_md("FlexibleJointArm"),
        &workspace_md("JointStateEstimator"),
    )
    .unwrap();
    let names: Vec<&str> = ssd.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        ["trajectory", "plant", "ekf", "kf", "fd_butterworth", "fd"]
    );
    assert_eq!(
        ssd.connections.len(),
        3 * JOINTS + ESTIMATORS.len() * 4 * JOINTS
    );
    for est in ESTIMATORS {
        let into: Vec<&Connection> = ssd
            .connections
            .iter()
            .filter(|c| c.to_instance == est)
            .collect();
        assert_eq!(into.len(), 4 * JOINTS);
        assert!(
            into.iter()
                .all(|c| c.from_instance == "plant" && c.from_variable == c.to_variable)
        );
        let comp = ssd.components.iter().find(|c| c.name == est).unwrap();
        // The item's value (an Enumeration binds as ssv:Integer).
        let value = workspace_md("JointStateEstimator")
            .variable("estimator")
            .unwrap()
            .item_value(est)
            .unwrap();
        assert_eq!(
            comp.parameters,
            [("estimator".to_string(), ParameterValue::Integer(value))]
        );
    }
    assert!(
        ssd.connections
            .iter()
            .any(|c| c.from_variable == "acc[7].z" && c.to_instance == "fd")
    );
    assert!(
        ssd.connections
            .iter()
            .any(|c| c.from_instance == "trajectory" && c.to_variable == "qdd_d[7]")
    );
    // What we write, we read back.
    assert!(
        Ssd::parse(&ssd.to_xml(), None).unwrap() == ssd,
        "SSD round trip"
    );
}

/// The committed (default robot, 7-joint) modelDescription of `id` cut to `n` joints: every
/// per-joint variable `name[i]…` with i > n removed (and the ModelStructure, whose indices no
/// longer hold, emptied); for n ≠ 7 the `robot` parameters start at `custom`, as in FMUs
/// packed for another robot. What an n-joint FMU declares, as far as the systems look.
fn md_for_joints(id: &str, n: usize) -> ModelDescription {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../modelDescription/{id}.xml"));
    let xml = std::fs::read_to_string(&p).unwrap();
    let mut out = String::new();
    let mut skipping = false;
    let mut in_structure = false;
    for line in xml.lines() {
        let t = line.trim_start();
        if t.starts_with("<ModelStructure") {
            in_structure = true;
            out.push_str("  <ModelStructure/>\n");
            continue;
        }
        if in_structure {
            in_structure = !t.starts_with("</ModelStructure>");
            continue;
        }
        if let Some(rest) = t.strip_prefix("<ScalarVariable name=\"") {
            let name = &rest[..rest.find('"').unwrap()];
            let index = name
                .split_once('[')
                .and_then(|(_, r)| r.split_once(']'))
                .map(|(i, _)| i.parse::<usize>().unwrap());
            skipping = index.is_some_and(|i| i > n);
        }
        if !skipping {
            // A packed robot's `robot` starts at the item custom (3, after the presets).
            let line = if n != 7 && line.contains("Robot\" start=\"1\"") {
                line.replace("start=\"1\"", "start=\"3\"")
            } else {
                line.to_owned()
            };
            out.push_str(&line);
            out.push('\n');
        }
        if t.starts_with("</ScalarVariable>") {
            skipping = false;
        }
    }
    ModelDescription::parse(&out).unwrap()
}

fn mds_for_joints(n: usize) -> [ModelDescription; 3] {
    ["JointTrajectory", "FlexibleJointArm", "JointStateEstimator"].map(|id| md_for_joints(id, n))
}

/// The index i of a per-joint variable `name[i]…`.
fn joint_index(name: &str) -> Option<usize> {
    let (_, rest) = name.split_once('[')?;
    rest.split_once(']')?.0.parse().ok()
}

#[test]
fn the_joint_count_is_the_plants_q_meas_outputs() {
    let [traj, plant, est] = mds_for_joints(7);
    assert_eq!(joint_count(&plant).unwrap(), JOINTS);
    assert_eq!(check_joint_counts(&traj, &plant, &est).unwrap(), JOINTS);
    assert_eq!(
        CalibrationSequence::for_trajectory(&traj).unwrap(),
        CalibrationSequence::default(),
        "the default robot keeps the tuned sequence"
    );
    for n in 1..=7 {
        let [traj, plant, est] = mds_for_joints(n);
        assert_eq!(joint_count(&plant).unwrap(), n);
        assert_eq!(check_joint_counts(&traj, &plant, &est).unwrap(), n);
    }
    // Not a plant (no q_meas[i] outputs): refused, naming the variable looked for.
    let err = joint_count(&traj).unwrap_err().to_string();
    assert!(err.contains("q_meas[1]"), "{err}");
    // FMUs packed for different robots: refused, naming the FMUs and their counts.
    let [traj3, plant3, _] = mds_for_joints(3);
    let [_, _, est7] = mds_for_joints(7);
    let err = check_joint_counts(&traj3, &plant3, &est7)
        .unwrap_err()
        .to_string();
    for want in [
        "JointTrajectory.fmu has 3",
        "FlexibleJointArm.fmu has 3",
        "JointStateEstimator.fmu has 7",
    ] {
        assert!(err.contains(want), "{want:?} in {err}");
    }
    let err = default_ssd(&traj3, &plant3, &est7).unwrap_err().to_string();
    assert!(err.contains("JointStateEstimator.fmu has 7"), "{err}");
}

/// The systems of a 3-joint robot: every per-joint connection for joints 1..3 and none
/// beyond; the plant's `robot` is its start value (`custom`); the calibration sequence takes
/// the trajectory's amplitudes, one per joint.
#[test]
fn the_systems_of_a_three_joint_robot_cover_joints_one_to_three() {
    let n = 3;
    let [traj, plant, est] = mds_for_joints(n);
    let ssd = default_ssd(&traj, &plant, &est).unwrap();
    assert_eq!(ssd.connections.len(), 3 * n + ESTIMATORS.len() * 4 * n);
    let has = |ssd: &Ssd, a: &str, av: &str, b: &str, bv: &str| {
        ssd.connections.iter().any(|c| {
            c.from_instance == a
                && c.from_variable == av
                && c.to_instance == b
                && c.to_variable == bv
        })
    };
    for i in 1..=n {
        for base in ["q_d", "qd_d", "qdd_d"] {
            let v = format!("{base}[{i}]");
            assert!(has(&ssd, "trajectory", &v, "plant", &v), "{v}");
        }
        for est in ESTIMATORS {
            for v in [
                format!("q_meas[{i}]"),
                format!("acc[{i}].x"),
                format!("acc[{i}].y"),
                format!("acc[{i}].z"),
            ] {
                assert!(has(&ssd, "plant", &v, est, &v), "{est}.{v}");
            }
        }
    }
    let beyond = |ssd: &Ssd| {
        ssd.connections
            .iter()
            .flat_map(|c| [&c.from_variable, &c.to_variable])
            .filter(|v| joint_index(v).is_some_and(|i| i > n))
            .cloned()
            .collect::<Vec<String>>()
    };
    assert_eq!(beyond(&ssd), Vec::<String>::new());
    let plant_c = ssd.components.iter().find(|c| c.name == "plant").unwrap();
    assert!(
        plant_c
            .parameters
            .contains(&("robot".into(), ParameterValue::Integer(3))),
        "robot = 3: custom"
    );

    // The study system copies the ekf's n-joint inputs.
    let study = study_ssd(&ssd, Path::new("/x/calibration.json")).unwrap();
    for e in ["ekf_true", "ekf_nominal", "ekf_full"] {
        assert_eq!(
            study
                .connections
                .iter()
                .filter(|c| c.to_instance == e)
                .count(),
            4 * n
        );
    }

    // Calibration: the trajectory's own amplitudes and durations (start values).
    let seq = CalibrationSequence::for_trajectory(&traj).unwrap();
    let starts: Vec<f64> = (1..=n)
        .map(|i| {
            traj.variable(&format!("calibration.amplitude[{i}]"))
                .and_then(|v| v.start.as_deref())
                .unwrap()
                .parse()
                .unwrap()
        })
        .collect();
    assert_eq!(seq.amplitude, starts);
    // The durations the amplitudes were sized for: the FMU's own start values.
    let start = |name: &str| -> f64 {
        traj.variable(name)
            .and_then(|v| v.start.as_deref())
            .unwrap()
            .parse()
            .unwrap()
    };
    let (tm, ts) = (
        start("calibration.move_duration"),
        start("calibration.still_duration"),
    );
    let default = CalibrationSequence::default();
    assert_eq!(
        (seq.move_duration, seq.still_duration, seq.cycles),
        (tm, ts, default.cycles)
    );
    let cycles = f64::from(default.cycles);
    assert_eq!(
        seq.documented_duration(),
        n as f64 * (ts + 4.0 * cycles * (tm + ts))
    );
    let cal = calibration_ssd(&traj, &plant, &est, &seq).unwrap();
    // 3n reference lines, n × (1 encoder + 3 axes + 3 references), the excited joint.
    assert_eq!(cal.connections.len(), 3 * n + 7 * n + 1);
    for i in 1..=n {
        for (truth, reference) in [("q", "q_ref"), ("qd", "qd_ref"), ("qdd", "qdd_ref")] {
            assert!(has(
                &cal,
                "plant",
                &format!("{truth}[{i}]"),
                CALIBRATOR_INSTANCE,
                &format!("{reference}[{i}]")
            ));
        }
    }
    assert_eq!(beyond(&cal), Vec::<String>::new());
    let traj_c = &cal.components[0];
    let bound: Vec<&str> = traj_c
        .parameters
        .iter()
        .map(|(name, _)| name.as_str())
        .filter(|name| name.starts_with("calibration.amplitude["))
        .collect();
    assert_eq!(
        bound,
        [
            "calibration.amplitude[1]",
            "calibration.amplitude[2]",
            "calibration.amplitude[3]"
        ]
    );
    // A sequence for another joint count is refused.
    let err = calibration_ssd(&traj, &plant, &est, &CalibrationSequence::default())
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("7 amplitudes") && err.contains("3 joints"),
        "{err}"
    );
}

#[test]
fn default_system_refuses_a_missing_variable() {
    let xml = r#"<fmiModelDescription fmiVersion="2.0" modelName="Empty" guid="g">
        <CoSimulation modelIdentifier="Empty"/><ModelVariables/><ModelStructure/></fmiModelDescription>"#;
    let empty = ModelDescription::parse(xml).unwrap();
    let err = default_ssd(
        &empty,
        &workspace_md("FlexibleJointArm"),
        &workspace_md("JointStateEstimator"),
    )
    .unwrap_err()
    .to_string();
    assert!(err.contains("q_d[1]"), "{err}");
}

#[test]
fn every_packed_fmu_carries_its_documentation() {
    let ws = Workspace::locate();
    if needs_pack(&ws) {
        pack::pack(&ws, true).unwrap();
    }
    for c in harness::fmus::OUR_FMUS {
        let fmu = ws.packed(c);
        let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).unwrap()).unwrap();
        let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
        let so = format!("binaries/linux64/{}.so", c.model_identifier);
        for want in [
            "modelDescription.xml",
            so.as_str(),
            "documentation/index.html",
        ] {
            assert!(
                names.iter().any(|n| n == want),
                "{}: no {want} in {names:?}",
                fmu.display()
            );
        }
        let read = |zip: &mut zip::ZipArchive<std::fs::File>, name: &str| {
            let mut s = String::new();
            zip.by_name(name).unwrap().read_to_string(&mut s).unwrap();
            s
        };
        let xml = read(&mut zip, "modelDescription.xml");
        let committed = std::fs::read_to_string(
            ws.root
                .join("modelDescription")
                .join(format!("{}.xml", c.model_identifier)),
        )
        .unwrap();
        assert_eq!(
            xml, committed,
            "{}: the committed modelDescription, verbatim",
            c.model_identifier
        );
        let html = read(&mut zip, "documentation/index.html");
        let md = cosim::model_description::ModelDescription::parse(&xml).unwrap();
        for v in &md.variables {
            assert_eq!(
                html.matches(&format!("<td><code>{}</code></td>", html_escape(&v.name)))
                    .count(),
                1,
                "{}: {} listed once in documentation/index.html",
                c.model_identifier,
                v.name
            );
        }
        for section in ["What it does", "Bad input", "How to couple it"] {
            assert!(
                html.contains(&format!("<h2>{section}</h2>")),
                "{}: documentation lacks the section {section:?}",
                c.model_identifier
            );
        }
        assert!(
            html.contains(&md.guid),
            "{}: GUID in the documentation",
            c.model_identifier
        );
    }
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[test]
fn staleness_follows_source_times() {
    let dir = tempfile::tempdir().unwrap();
    let ws = Workspace {
        root: dir.path().to_owned(),
        target: dir.path().join("target"),
    };
    std::fs::create_dir_all(dir.path().join("fmu-src/x/src")).unwrap();
    std::fs::write(dir.path().join("fmu-src/x/src/lib.rs"), "").unwrap();
    assert!(needs_pack(&ws), "nothing packed yet");
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::create_dir_all(ws.fmu_dir()).unwrap();
    std::fs::write(ws.default_ssp(), b"").unwrap();
    assert!(!needs_pack(&ws));
    std::thread::sleep(std::time::Duration::from_millis(20));
    std::fs::write(dir.path().join("fmu-src/x/src/lib.rs"), "// edited").unwrap();
    assert!(needs_pack(&ws), "a source newer than default.ssp");
}
