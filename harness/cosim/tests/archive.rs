//! `cosim::archive::write_fmu`: the FMI 2.0 layout of an `.fmu`, and refusals that write
//! nothing.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use std::io::Read as _;

use cosim::archive::{ArchiveError, FmuContents, Platform, write_fmu};

const XML: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M"/>
  <ModelVariables><ScalarVariable name="y" valueReference="0" causality="output"><Real/></ScalarVariable></ModelVariables>
  <ModelStructure><Outputs><Unknown index="1"/></Outputs></ModelStructure>
</fmiModelDescription>"#;

#[test]
fn the_layout_of_an_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("sub/M.fmu");
    let md = write_fmu(
        &FmuContents {
            model_description: XML,
            binaries: vec![(Platform::Linux64, b"elf"), (Platform::Win64, b"MZ")],
            documentation: Some("<html>doc</html>"),
            resources: vec![("robot/arm.json".into(), b"{}")],
        },
        &out,
    )
    .unwrap();
    assert_eq!(md.cs_model_identifier(), Some("M"));
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&out).unwrap()).unwrap();
    let names: Vec<String> = zip.file_names().map(str::to_owned).collect();
    assert_eq!(
        names,
        [
            "modelDescription.xml",
            "binaries/linux64/M.so",
            "binaries/win64/M.dll",
            "documentation/index.html",
            "resources/robot/arm.json"
        ]
    );
    for i in 0..zip.len() {
        let f = zip.by_index(i).unwrap();
        assert_eq!(f.compression(), zip::CompressionMethod::Deflated);
        let exec = f.name().starts_with("binaries/");
        assert_eq!(
            f.unix_mode().map(|m| m & 0o111 != 0),
            Some(exec),
            "{}",
            f.name()
        );
    }
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    assert_eq!(xml, XML, "copied verbatim");
    let mut bin = Vec::new();
    zip.by_name("binaries/win64/M.dll")
        .unwrap()
        .read_to_end(&mut bin)
        .unwrap();
    assert_eq!(bin, b"MZ");
    let names_left: Vec<_> = std::fs::read_dir(dir.path().join("sub"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names_left, ["M.fmu"], "no temporary file left beside it");
}

#[test]
fn a_refused_fmu_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("M.fmu");
    for bad in ["../escape", "/abs", "a//b", "a\\b", ""] {
        let e = write_fmu(
            &FmuContents {
                model_description: XML,
                resources: vec![(bad.into(), b"x")],
                ..FmuContents::default()
            },
            &out,
        )
        .unwrap_err();
        assert!(
            matches!(e, ArchiveError::ResourcePath(ref p) if p == bad),
            "{bad}: {e}"
        );
    }
    let e = write_fmu(
        &FmuContents {
            model_description: "<fmiModelDescription",
            ..FmuContents::default()
        },
        &out,
    )
    .unwrap_err();
    assert!(matches!(e, ArchiveError::ModelDescription(_)), "{e}");
    let me = XML.replace(r#"<CoSimulation modelIdentifier="M"/>"#, "");
    let e = write_fmu(
        &FmuContents {
            model_description: &me,
            ..FmuContents::default()
        },
        &out,
    )
    .unwrap_err();
    assert!(matches!(e, ArchiveError::NotCoSimulation), "{e}");
    assert_eq!(
        std::fs::read_dir(dir.path()).unwrap().count(),
        0,
        "nothing written"
    );
}
