//! SSP write → read round trip, the default system, and FMU packaging.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::io::Read as _;
use std::path::Path;

use harness::Connection;
use harness::master::ParameterValue;
use harness::model_description::ModelDescription;
use harness::pack::{self, ESTIMATORS, JOINTS, Workspace, default_ssd, needs_pack, package_fmu};
use harness::ssp::{
    Connector, ConnectorKind, ConnectorType, Ssd, SspComponent, SspPackage, write_ssp_zip,
};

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
                    connector_type: Some(ConnectorType::Real),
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
                        connector_type: Some(ConnectorType::Real),
                    },
                    Connector {
                        name: "seed".into(),
                        kind: ConnectorKind::Parameter,
                        connector_type: Some(ConnectorType::Integer),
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
    for ns in [
        harness::ssp::NS_SSD,
        harness::ssp::NS_SSC,
        harness::ssp::NS_SSV,
    ] {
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
fn packaged_fmu_layout() {
    let dir = tempfile::tempdir().unwrap();
    let so = dir.path().join("libfake.so");
    std::fs::write(&so, b"\x7fELF fake").unwrap();
    let md =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/JointStateEstimator.xml");
    let out = dir.path().join("fmu/JointStateEstimator.fmu");
    let parsed = package_fmu(&md, &so, &out).unwrap();
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/JointStateEstimator.so",
            "documentation/index.html"
        ]
    );
    for i in 0..zip.len() {
        let f = zip.by_index(i).unwrap();
        assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
        assert!(!f.name().contains('\\'));
    }
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert_eq!(
        xml,
        std::fs::read_to_string(&md).unwrap(),
        "copied verbatim"
    );
    let mut html = String::new();
    zip.by_name("documentation/index.html")
        .unwrap()
        .read_to_string(&mut html)
        .unwrap();
    assert!(html.contains("<th>causality</th><th>variability</th><th>type</th><th>start</th>"));
    for v in &parsed.variables {
        assert!(
            html.contains(&format!("<code>{}</code>", v.name)),
            "{} documented",
            v.name
        );
    }
    let mut bin = Vec::new();
    zip.by_name("binaries/linux64/JointStateEstimator.so")
        .unwrap()
        .read_to_end(&mut bin)
        .unwrap();
    assert_eq!(bin, b"\x7fELF fake");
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
    let _ = pack::OUR_FMUS;
}
