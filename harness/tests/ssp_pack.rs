//! SSP write → read round trip, the default system, and FMU packaging.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::io::Read as _;
use std::path::Path;

use cosim::Connection;
use cosim::master::ParameterValue;
use cosim::model_description::BaseType;
use cosim::model_description::ModelDescription;
use cosim::ssp::{Connector, ConnectorKind, Ssd, SspComponent, SspPackage, write_ssp_zip};
use harness::fmus::{ESTIMATORS, JOINTS};
use harness::pack::{self};
use harness::systems::default_ssd;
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
        assert_eq!(
            comp.parameters,
            [("estimator".to_string(), ParameterValue::String(est.into()))]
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
