//! What `pack` checks and binds: GUID freshness, exports, debug info, and the true sensor
//! parameters every estimator of default.ssp is given.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

#[path = "../cosim/tests/common/mod.rs"]
mod common;

use std::path::Path;
use std::process::Command;

use cosim::master::ParameterValue;
use cosim::model_description::ModelDescription;
use cosim::ssp::{ConnectorKind, SspPackage};
use harness::fmus::{ESTIMATORS, JOINTS};
use harness::pack::{check_exports, pack, strip_debug};
use harness::systems::SystemsError;
use harness::systems::{bind_estimator_parameters, default_ssd, load_fresh, true_sensor_bindings};
use harness::workspace::{Workspace, needs_pack};

fn workspace_md(id: &str) -> ModelDescription {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../modelDescription/{id}.xml"));
    ModelDescription::parse(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn tool_exists(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok()
}

#[test]
fn a_binary_refusing_its_guid_means_the_model_description_is_stale() {
    let dir = tempfile::tempdir().unwrap();
    let fresh = common::build_c_fmu(dir.path(), &[], |x| x);
    load_fresh(&fresh).unwrap();
    let stale_dir = dir.path().join("stale");
    std::fs::create_dir_all(&stale_dir).unwrap();
    let stale = common::build_c_fmu(&stale_dir, &[], |x| {
        x.replace(
            "{6f1e3a52-qddot-c-fmu-first-order}",
            "{00000000-regenerated-guid}",
        )
    });
    let err = load_fresh(&stale).unwrap_err();
    assert!(matches!(err, SystemsError::Stale { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(
        msg.starts_with("modelDescription/FirstOrder.xml is stale: run `QDDOT_BLESS=1 cargo test --workspace model_description` and commit it"),
        "{msg}"
    );
    assert!(msg.contains("{00000000-regenerated-guid}"), "{msg}");
}

#[test]
fn exports_must_be_exactly_the_34_fmi2_functions() {
    if !tool_exists("nm") {
        eprintln!("nm is not installed: skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    common::build_c_fmu(dir.path(), &[], |x| x);
    check_exports(&dir.path().join("FirstOrder.so")).unwrap();

    let extra_dir = dir.path().join("extra");
    std::fs::create_dir_all(&extra_dir).unwrap();
    let extra_c = extra_dir.join("extra.c");
    std::fs::write(&extra_c, "int qddot_extra_export(void) { return 1; }\n").unwrap();
    common::build_c_fmu(&extra_dir, &[extra_c.to_str().unwrap()], |x| x);
    let msg = check_exports(&extra_dir.join("FirstOrder.so"))
        .unwrap_err()
        .to_string();
    assert!(msg.contains("extra [\"qddot_extra_export\"]"), "{msg}");
    assert!(msg.contains("missing []"), "{msg}");
}

fn has_debug_info(lib: &Path) -> bool {
    let out = Command::new("readelf").arg("-S").arg(lib).output().unwrap();
    String::from_utf8_lossy(&out.stdout).contains(".debug_info")
}

#[test]
fn packed_libraries_lose_their_debug_info_but_keep_their_exports() {
    if !(tool_exists("strip") || tool_exists("objcopy")) || !tool_exists("readelf") {
        eprintln!("strip/objcopy or readelf missing: skipped");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    common::build_c_fmu(dir.path(), &["-g"], |x| x);
    let lib = dir.path().join("FirstOrder.so");
    assert!(has_debug_info(&lib), "built with -g");
    let out_dir = dir.path().join("stripped");
    std::fs::create_dir_all(&out_dir).unwrap();
    let stripped = strip_debug(&lib, &out_dir).unwrap();
    assert_ne!(stripped, lib, "a copy: the built library is left as it is");
    assert!(!has_debug_info(&stripped));
    assert!(has_debug_info(&lib));
    if tool_exists("nm") {
        check_exports(&stripped).unwrap();
    }
    // Something that is not an ELF file cannot be stripped: packed as it is.
    let fake = dir.path().join("libfake.so");
    std::fs::write(&fake, b"not an elf").unwrap();
    assert_eq!(strip_debug(&fake, &out_dir), None);
}

#[test]
fn estimator_bindings_go_to_every_estimator_and_unknown_names_are_refused() {
    let est = workspace_md("JointStateEstimator");
    let mut ssd = default_ssd(
        &workspace_md("JointTrajectory"),
        &workspace_md("FlexibleJointArm"),
        &est,
    )
    .unwrap();
    let bindings = vec![
        ("acc_pose[3].d".to_string(), -0.096),
        ("acc_bias[7].z".to_string(), 0.0125),
    ];
    bind_estimator_parameters(&mut ssd, &est, &bindings).unwrap();
    // Twice: replaced, not duplicated.
    bind_estimator_parameters(&mut ssd, &est, &bindings).unwrap();
    for name in ESTIMATORS {
        let c = ssd.components.iter().find(|c| c.name == name).unwrap();
        assert_eq!(
            c.parameters,
            [
                (
                    "estimator".to_string(),
                    ParameterValue::Integer(
                        est.variable("estimator").unwrap().item_value(name).unwrap()
                    )
                ),
                ("acc_pose[3].d".to_string(), ParameterValue::Real(-0.096)),
                ("acc_bias[7].z".to_string(), ParameterValue::Real(0.0125)),
            ]
        );
        let params: Vec<&str> = c
            .connectors
            .iter()
            .filter(|k| k.kind == ConnectorKind::Parameter)
            .map(|k| k.name.as_str())
            .collect();
        assert_eq!(params, ["estimator", "acc_pose[3].d", "acc_bias[7].z"]);
    }
    for other in ["trajectory", "plant"] {
        let c = ssd.components.iter().find(|c| c.name == other).unwrap();
        assert!(c.parameters.iter().all(|(n, _)| !n.starts_with("acc_")));
    }
    let err = bind_estimator_parameters(&mut ssd, &est, &[("acc_pose[8].d".into(), 1.0)])
        .unwrap_err()
        .to_string();
    assert!(err.contains("acc_pose[8].d"), "{err}");
}

#[test]
fn a_plant_without_true_sensor_parameters_is_named() {
    let dir = tempfile::tempdir().unwrap();
    // A one-joint "plant" (its one output renamed q_meas[1]) without acc_true[i].*.
    let fmu_path = common::build_c_fmu(dir.path(), &[], |x| {
        x.replace("name=\"y_out\"", "name=\"q_meas[1]\"")
    });
    let fmu = cosim::fmi::Fmu::from_file(&fmu_path).unwrap();
    let err = true_sensor_bindings(&fmu, &fmu_path, &[], 0.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("\"acc_true[1].d\""), "{err}");
    // Without q_meas[i] outputs it has no joint count: named.
    let other = tempfile::tempdir().unwrap();
    let fmu_path = common::build_c_fmu(other.path(), &[], |x| x);
    let fmu = cosim::fmi::Fmu::from_file(&fmu_path).unwrap();
    let err = true_sensor_bindings(&fmu, &fmu_path, &[], 0.0)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("joint count") && err.contains("q_meas[1]"),
        "{err}"
    );
}

/// The packed default.ssp gives every estimator the pure plant's true poses and its seeded
/// 25 °C biases, exactly (derived here from the `plant` crate, not from the FMU).
#[test]
fn default_ssp_binds_the_plant_truth_to_every_estimator() {
    let ws = Workspace::locate();
    if needs_pack(&ws) {
        pack(&ws, true).unwrap();
    }
    assert_eq!(
        harness::systems::fmu_dir_joint_count(&ws.fmu_dir()).unwrap(),
        JOINTS,
        "the default robot's FMUs"
    );
    let pkg = SspPackage::open(&ws.default_ssp()).unwrap();
    let config = plant::PlantConfig {
        seed: 1,
        ..plant::PlantConfig::default()
    };
    let poses = config.accelerometer.true_poses.clone();
    let biases = plant::Plant::new(config).unwrap().truth().bias.clone();
    let plant_seed = pkg
        .ssd
        .components
        .iter()
        .find(|c| c.name == "plant")
        .unwrap()
        .parameters
        .iter()
        .find(|(n, _)| n == "seed")
        .map(|(_, v)| v.clone());
    assert_eq!(plant_seed, Some(ParameterValue::Integer(1)));
    for name in ESTIMATORS {
        let c = pkg.ssd.components.iter().find(|c| c.name == name).unwrap();
        let get = |n: String| match c.parameters.iter().find(|(m, _)| *m == n) {
            Some((_, ParameterValue::Real(x))) => *x,
            other => panic!("{name}.{n}: {other:?}"),
        };
        for i in 0..JOINTS {
            let j = i + 1;
            let p = poses[i];
            for (field, want) in [
                ("d", p.d),
                ("theta", p.theta),
                ("r", p.r),
                ("alpha", p.alpha),
            ] {
                assert_eq!(
                    get(format!("acc_pose[{j}].{field}")).to_bits(),
                    want.to_bits(),
                    "{name} acc_pose[{j}].{field}"
                );
            }
            for (a, axis) in ["x", "y", "z"].iter().enumerate() {
                let got = get(format!("acc_bias[{j}].{axis}"));
                assert_eq!(
                    got.to_bits(),
                    biases[i][a].to_bits(),
                    "{name} acc_bias[{j}].{axis}"
                );
            }
        }
        // 1 + 28 poses + 21 biases.
        assert_eq!(c.parameters.len(), 1 + 7 * JOINTS);
    }
    // The biases are real: seeded, not all zero, within the configured bound (3 mg).
    let max = biases
        .iter()
        .flat_map(|b| b.iter().copied())
        .fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(max > 0.0 && max <= 0.003 * 9.81 * 1.01, "{max}");
    // The FMUs in the SSP are stored, not deflated a second time.
    let mut zip = zip::ZipArchive::new(std::fs::File::open(ws.default_ssp()).unwrap()).unwrap();
    for i in 0..zip.len() {
        let f = zip.by_index(i).unwrap();
        if f.name().ends_with(".fmu") {
            assert_eq!(
                f.compression(),
                zip::CompressionMethod::Stored,
                "{}",
                f.name()
            );
        }
    }
}
