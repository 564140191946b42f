//! `harness score`: the scores of a run equal an independent scoring of the same run's CSV
//! (`harness run`), the GUIDs are the committed modelDescriptions', selecting or adding
//! estimators leaves the others' numbers alone, the true sensors follow the plant's seed, and
//! bad input is refused before anything is written.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

mod packed;

use std::path::Path;

use cosim::Results;
use cosim::model_description::ModelDescription;
use packed::{harness, packed};
use serde_json::Value;

const STOP: &str = "2";
const SKIP: f64 = 0.5;

fn score(ssp: &Path, dir: &Path, name: &str, extra: &[&str]) -> Value {
    let json = dir.join(format!("{name}.json"));
    let mut args = vec![
        "score",
        ssp.to_str().unwrap(),
        "--no-pack",
        "--quiet",
        "--stop-time",
        STOP,
        "--json",
        json.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let out = harness(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs())
}

#[test]
fn the_scores_equal_an_independent_scoring_of_the_same_run() {
    let ws = packed();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = ws.default_ssp();
    let report = score(&ssp, tmp.path(), "all", &[]);
    // The same system through `harness run`, recorded to CSV and scored here.
    let out_dir = tmp.path().join("run");
    let mut args = vec![
        "run",
        ssp.to_str().unwrap(),
        "--stop-time",
        STOP,
        "--quiet",
        "--out",
        out_dir.to_str().unwrap(),
    ];
    for p in [
        "plant.qd[*]",
        "plant.qdd[*]",
        "*.qd_hat[*]",
        "*.qdd_hat[*]",
        "*.qd_std[*]",
        "*.qdd_std[*]",
    ] {
        args.extend(["--record", p]);
    }
    let out = harness(&args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = Results::read_csv(&out_dir.join("results.csv")).unwrap();
    let cols = csv.columns();
    let time = cols.time();
    let from = time.iter().position(|&t| t >= SKIP - 1e-12).unwrap();
    let estimators = report["estimators"].as_object().unwrap();
    let names: Vec<&str> = estimators.keys().map(String::as_str).collect();
    assert_eq!(names, ["ekf", "fd", "fd_butterworth", "kf"]);
    assert_eq!(report["steps"], 2000);
    for (name, e) in estimators {
        assert_eq!(
            e["estimator"],
            name.as_str(),
            "default.ssp names each after its type"
        );
        for (q, hat, std) in [("qd", "qd_hat", "qd_std"), ("qdd", "qdd_hat", "qdd_std")] {
            let joints = e[q].as_array().unwrap();
            assert_eq!(joints.len(), 7);
            for (j, s) in joints.iter().enumerate() {
                let i = j + 1;
                let x = &cols.get(&format!("plant.{q}[{i}]")).unwrap()[from..];
                let x_hat = &cols.get(&format!("{name}.{hat}[{i}]")).unwrap()[from..];
                let sigma = &cols.get(&format!("{name}.{std}[{i}]")).unwrap()[from..];
                let n = x.len() as f64;
                let err: Vec<f64> = x_hat.iter().zip(x).map(|(a, b)| a - b).collect();
                let rmse = (err.iter().map(|e| e * e).sum::<f64>() / n).sqrt();
                let max = err.iter().fold(0.0f64, |m, e| m.max(e.abs()));
                let claimed = (sigma.iter().map(|s| s * s).sum::<f64>() / n).sqrt();
                let what = format!("{name} {q} joint {i}");
                assert!(
                    close(f(&s["rmse"]), rmse),
                    "{what}: {} vs {rmse}",
                    s["rmse"]
                );
                assert!(close(f(&s["max_error"]), max), "{what}: max error");
                assert!(close(f(&s["claimed_std"]), claimed), "{what}: claimed σ");
                assert!(
                    close(f(&s["consistency"]), rmse / claimed),
                    "{what}: consistency"
                );
                assert!(f(&s["lag"]).abs() <= 0.1 + 1e-9, "{what}: lag {}", s["lag"]);
            }
        }
    }
    // The σ the KFs claim is of the size of their errors (consistency between 0.5 and 2 on
    // q̇ for the median joint): the claimed σ is the estimator's, not a placeholder.
    for name in ["ekf", "kf"] {
        let mut c: Vec<f64> = estimators[name]["qd"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| f(&s["consistency"]))
            .collect();
        c.sort_by(f64::total_cmp);
        assert!((0.5..2.0).contains(&c[3]), "{name}: consistency {c:?}");
    }
    // The GUIDs are the committed modelDescriptions'.
    for (id, instances) in [
        ("FlexibleJointArm", vec!["plant"]),
        ("JointTrajectory", vec!["trajectory"]),
        (
            "JointStateEstimator",
            vec!["ekf", "kf", "fd_butterworth", "fd"],
        ),
    ] {
        let xml = ws.root.join(format!("modelDescription/{id}.xml"));
        let md = ModelDescription::parse(&std::fs::read_to_string(xml).unwrap()).unwrap();
        assert_eq!(report["fmus"][id]["guid"], md.guid.as_str(), "{id}");
        assert_eq!(
            report["fmus"][id]["instances"],
            serde_json::json!(instances)
        );
    }
    assert!(f(&report["wall_seconds"]["total"]) > f(&report["wall_seconds"]["run"]));
}

#[test]
fn selected_and_added_estimators_leave_the_others_unchanged() {
    let ws = packed();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = ws.default_ssp();
    let all = score(&ssp, tmp.path(), "all", &[]);
    let some = score(
        &ssp,
        tmp.path(),
        "some",
        &["--estimators", "kf,ekf_nominal,levant"],
    );
    let e = some["estimators"].as_object().unwrap();
    assert_eq!(
        e.keys().map(String::as_str).collect::<Vec<_>>(),
        ["ekf_nominal", "kf", "levant"]
    );
    assert_eq!(e["kf"], all["estimators"]["kf"], "kf alone = kf among all");
    // Two threads give the same numbers as one.
    let piped = score(&ssp, tmp.path(), "piped", &["--pipeline"]);
    assert_eq!(piped["estimators"], all["estimators"]);
    assert_eq!(e["ekf_nominal"]["estimator"], "ekf");
    assert_eq!(e["levant"]["estimator"], "levant");
    // Levant claims no σ: null, not a number.
    assert!(e["levant"]["qd"][0]["claimed_std"].is_null());
    assert!(e["levant"]["qd"][0]["consistency"].is_null());
    // The nominal-sensor EKF is not the true-sensor one and is worse on q̈ summed over joints.
    let sum = |v: &Value| -> f64 { v.as_array().unwrap().iter().map(|s| f(&s["rmse"])).sum() };
    let nominal = sum(&e["ekf_nominal"]["qdd"]);
    let truth = sum(&all["estimators"]["ekf"]["qdd"]);
    assert!(nominal > truth, "nominal {nominal} vs true sensors {truth}");
    assert_eq!(some["true_sensors"], serde_json::json!(["kf", "levant"]));
}

#[test]
fn the_true_sensors_follow_the_plant_seed() {
    let ws = packed();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = ws.default_ssp();
    // default.ssp was bound to seed 1's true sensors: rebinding for seed 1 changes nothing.
    let a = score(&ssp, tmp.path(), "a", &[]);
    let b = score(&ssp, tmp.path(), "b", &["--keep-sensor-bindings"]);
    assert_eq!(a["estimators"], b["estimators"]);
    assert_eq!(b["true_sensors"], serde_json::json!([]));
    // Seed 5 has other biases: the EKF (which reads the accelerometers) changes, the KF not.
    let seed = ["--param", "plant.seed=5"];
    let c = score(&ssp, tmp.path(), "c", &seed);
    let d = score(
        &ssp,
        tmp.path(),
        "d",
        &["--param", "plant.seed=5", "--keep-sensor-bindings"],
    );
    assert_ne!(c["estimators"]["ekf"], d["estimators"]["ekf"]);
    assert_eq!(c["estimators"]["kf"], d["estimators"]["kf"]);
    assert_ne!(
        c["estimators"]["kf"], a["estimators"]["kf"],
        "the seed reaches the plant"
    );
    assert_eq!(c["parameters"], serde_json::json!(["plant.seed=5"]));
    // An explicit binding on an estimator's sensor wins over the rebinding.
    let e = score(
        &ssp,
        tmp.path(),
        "e",
        &[
            "--param",
            "plant.seed=5",
            "--param",
            "ekf.acc_bias[3].x=0.5",
        ],
    );
    assert_eq!(
        e["true_sensors"],
        serde_json::json!(["kf", "fd_butterworth", "fd"])
    );
}

#[test]
fn bad_input_is_refused_before_anything_is_written() {
    let ws = packed();
    let tmp = tempfile::tempdir().unwrap();
    let ssp = ws.default_ssp();
    let json = tmp.path().join("out.json");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "score",
            ssp.to_str().unwrap(),
            "--no-pack",
            "--stop-time",
            "1",
            "--json",
            json.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        harness(&args)
    };
    for (extra, message) in [
        (
            &["--param", "plant.stiffness=3"][..],
            "plant has no variable \"stiffness\"",
        ),
        (&["--param", "plant.seed=1.5"], "plant.seed=1.5"),
        (&["--param", "plant.q[1]=1"], "not a parameter"),
        (&["--estimators", "ekf,kalman"], "\"kalman\" is neither"),
        (&["--robot", "ur5e"], "\"ur5e\" is not an item of"),
        (&["--step", "0"], "--step 0"),
    ] {
        let out = run(extra);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{extra:?} was accepted");
        assert!(stderr.contains(message), "{extra:?}: {stderr}");
        assert!(!json.exists(), "{extra:?}: a JSON was written");
    }
    let missing = tmp.path().join("missing.ssp");
    let out = harness(&[
        "score",
        missing.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing.ssp"));
    assert!(!json.exists());
    // --check lists every problem with its override and exits 2; nothing runs.
    let out = harness(&[
        "score",
        ssp.to_str().unwrap(),
        "--check",
        "--json",
        "-",
        "--param",
        "plant.stiffness=3",
        "--param",
        "plant.K[1]=abc",
        "--param",
        "plant.K[2]=5000",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let report: Value = serde_json::from_slice(&out.stdout).unwrap();
    let params: Vec<&str> = report["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["param"].as_str().unwrap())
        .collect();
    assert_eq!(
        params,
        ["--param plant.stiffness=3", "--param plant.K[1]=abc"]
    );
    assert_eq!(report["steps"], 0);
    assert!(report["estimators"].as_object().unwrap().is_empty());
}
