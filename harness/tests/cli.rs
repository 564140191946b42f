//! The `harness` binary: `run` on an SSP of C FMUs, error exit, `calibrate` without a packed system.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

#[path = "../cosim/tests/common/mod.rs"]
mod common;

use std::process::Command;

use cosim::Results;
use cosim::master::ParameterValue;
use cosim::model_description::BaseType;
use cosim::ssp::{Connector, ConnectorKind, Ssd, SspComponent, write_ssp_zip};

fn ssp(dir: &std::path::Path, fail_time: Option<f64>) -> std::path::PathBuf {
    let fmu = common::build_c_fmu(dir, &[], |x| x);
    let comp = |name: &str, params: Vec<(String, ParameterValue)>| SspComponent {
        name: name.into(),
        source: "resources/FirstOrder.fmu".into(),
        component_type: Some("application/x-fmu-sharedlibrary".into()),
        connectors: vec![Connector {
            name: "y".into(),
            kind: ConnectorKind::Output,
            connector_type: Some(BaseType::Real),
        }],
        parameters: params,
    };
    let mut second = vec![];
    if let Some(t) = fail_time {
        second.push(("fail_time".to_string(), ParameterValue::Real(t)));
    }
    let ssd = Ssd {
        name: "cli".into(),
        system_name: "root".into(),
        components: vec![
            comp("one", vec![("y0".into(), ParameterValue::Real(1.0))]),
            comp("two", second),
        ],
        connections: vec![cosim::Connection {
            from_instance: "one".into(),
            from_variable: "y".into(),
            to_instance: "two".into(),
            to_variable: "u".into(),
        }],
        start_time: Some(0.0),
        stop_time: Some(1.0),
        step_size: None,
    };
    let path = dir.join("cli.ssp");
    write_ssp_zip(&ssd, &[("FirstOrder.fmu".into(), fmu)], &path).unwrap();
    path
}

fn harness() -> Command {
    Command::new(env!("CARGO_BIN_EXE_harness"))
}

#[test]
fn run_writes_the_csv_and_reports() {
    let dir = tempfile::tempdir().unwrap();
    let system = ssp(dir.path(), None);
    let out = dir.path().join("out");
    let o = harness()
        .arg("run")
        .arg(&system)
        .args([
            "--stop-time",
            "0.5",
            "--step",
            "0.1",
            "--record",
            "*.y",
            "--jacobi",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("5 steps to t = 0.5 s"), "{stdout}");
    let r = Results::read_csv(&out.join("results.csv")).unwrap();
    assert_eq!(r.names(), ["one.y", "two.y"]);
    assert_eq!(r.len(), 6);
    // Jacobi: two's first step uses one's output at t = 0, which is y0 = 1.
    let f = (-0.1f64).exp();
    assert!((r.column("two.y").unwrap()[1] - (1.0 - f)).abs() < 1e-15);
}

#[test]
fn a_failing_run_exits_non_zero_with_the_reason_and_keeps_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let system = ssp(dir.path(), Some(0.3));
    let out = dir.path().join("out");
    let o = harness()
        .arg("run")
        .arg(&system)
        .args(["--step", "0.1", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    let stderr = String::from_utf8_lossy(&o.stderr);
    for needle in [
        "\"two\"",
        "fmi2DoStep",
        "fmi2Error",
        "t = 0.30000000000000004",
        "results.csv",
    ] {
        assert!(stderr.contains(needle), "{needle:?} missing in {stderr}");
    }
    assert_eq!(
        Results::read_csv(&out.join("results.csv")).unwrap().len(),
        4
    );
}

#[test]
fn calibrate_without_a_packed_calibration_system_names_it() {
    // An empty target directory and --no-pack: nothing to run, and the error says what.
    let dir = tempfile::tempdir().unwrap();
    let o = harness()
        .env("CARGO_TARGET_DIR", dir.path())
        .args(["calibrate", "--no-pack", "--quiet", "--out"])
        .arg(dir.path().join("cal.json"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(
        stderr.contains(&format!(
            "{}",
            dir.path().join("fmu").join("calibration.ssp").display()
        )),
        "{stderr}"
    );
    assert!(!dir.path().join("cal.json").exists());
}

#[test]
fn param_overrides_win_over_the_ssp_and_are_typed() {
    let dir = tempfile::tempdir().unwrap();
    let system = ssp(dir.path(), None);
    let out = dir.path().join("out");
    let o = harness()
        .arg("run")
        .arg(&system)
        .args([
            "--stop-time",
            "0.1",
            "--step",
            "0.1",
            "--quiet",
            "--record",
            "*y*",
        ])
        .args([
            "--param",
            "one.y0=2",
            "--param",
            "two.gain=3",
            "--param",
            "two.label=four",
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let r = Results::read_csv(&out.join("results.csv")).unwrap();
    let f = (-0.1f64).exp();
    let one = 2.0 * f; // y0 = 2 (the SSP binds 1), u = 0
    let two = one * (1.0 - f); // Gauss–Seidel: two steps with one's new output
    assert!((r.column("one.y").unwrap()[1] - one).abs() < 1e-15);
    assert!((r.column("two.y").unwrap()[1] - two).abs() < 1e-15);
    assert!((r.column("two.y_out").unwrap()[1] - 3.0 * two).abs() < 1e-15);

    let o = harness()
        .arg("run")
        .arg(&system)
        .args(["--quiet", "--param", "two.gain=abc", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("two.gain=abc"));
}
