//! `harness estimate`: a co-simulated run's results, replayed as a log, give that run's
//! estimates to the bit, for every estimator of default.ssp, on fixed and on variable steps;
//! bad logs are refused naming the line and the column, and nothing is written.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

mod packed;

use std::path::Path;
use std::process::Output;

use cosim::Results;
use cosim::master::ParameterValue;
use cosim::ssp::SspPackage;
use harness::fmus::ESTIMATORS;
use harness::systems::component_parameters;
use packed::{harness, packed};

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `NAME=VALUE` for each binding of `instance` in default.ssp.
fn bindings(ssp: &Path, instance: &str) -> Vec<String> {
    let pkg = SspPackage::open(ssp).unwrap();
    component_parameters(&pkg.ssd, instance)
        .into_iter()
        .map(|(n, v)| match v {
            ParameterValue::Real(x) => format!("{n}={x:?}"),
            ParameterValue::Integer(i) => format!("{n}={i}"),
            ParameterValue::Boolean(b) => format!("{n}={b}"),
            ParameterValue::String(s) => format!("{n}={s}"),
        })
        .collect()
}

/// Runs default.ssp with `steps` (`--step-sizes`), replays its results through `estimate`
/// for each estimator instance with that instance's bindings, and compares every output the
/// run recorded for the instance with the estimate's column of the same name.
fn replay_equals_run(steps: &str) {
    let ws = packed();
    let ssp = ws.default_ssp();
    let dir = tempfile::tempdir().unwrap();
    let run_dir = dir.path().join("run");
    ok(&harness(&[
        "run",
        ssp.to_str().unwrap(),
        "--stop-time",
        "1.5",
        "--step-sizes",
        steps,
        "--quiet",
        "--record",
        "plant.q_meas*",
        "--record",
        "plant.acc*",
        "--record",
        "*hat*",
        "--record",
        "*_std*",
        "--out",
        run_dir.to_str().unwrap(),
    ]));
    let log = run_dir.join("results.csv");
    let run = Results::read_csv(&log).unwrap();
    for inst in ESTIMATORS {
        let out = dir.path().join(format!("{inst}.csv"));
        let mut args = vec![
            "estimate".to_string(),
            "--input".into(),
            log.to_str().unwrap().into(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--source".into(),
            "plant".into(),
            "--no-pack".into(),
            "--quiet".into(),
        ];
        for b in bindings(&ssp, inst) {
            args.push("--param".into());
            args.push(b);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        ok(&harness(&args));
        let est = Results::read_csv(&out).unwrap();
        assert_eq!(est.time(), run.time(), "{inst}: the log's rows");
        let mut compared = 0;
        for name in est.names() {
            if let Some(recorded) = run.column(&format!("{inst}.{name}")) {
                assert_eq!(
                    est.column(name).unwrap(),
                    recorded,
                    "{inst}.{name} (steps {steps})"
                );
                compared += 1;
            }
        }
        // q_hat, qd_hat, qdd_hat and their std for 7 joints, and bias_hat.
        assert!(compared >= 6 * 7, "{inst}: {compared} columns compared");
    }
}

#[test]
fn a_runs_results_replayed_give_its_estimates() {
    replay_equals_run("0.001");
}

#[test]
fn a_variable_step_log_replays_too() {
    replay_equals_run("0.001,0.0007,0.0013,0.0004,0.002,0.001");
}

/// A log with the header `time,q_meas[i],acc[i].x/y/z` (7 joints) and `rows` rows from
/// `value(row, column)`.
fn write_log(path: &Path, rows: usize, value: impl Fn(usize, usize) -> String) {
    let mut header = vec!["time".to_string()];
    for i in 1..=7 {
        header.push(format!("q_meas[{i}]"));
        for a in ["x", "y", "z"] {
            header.push(format!("acc[{i}].{a}"));
        }
    }
    header.push("comment".into());
    let mut text = header.join(",") + "\n";
    for r in 0..rows {
        let mut fields = vec![format!("{}", r as f64 * 1e-3)];
        fields.extend((1..=28).map(|c| value(r, c)));
        fields.push("ignored text".into());
        text += &(fields.join(",") + "\n");
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn bad_logs_are_refused_naming_line_and_column_and_nothing_is_written() {
    packed();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("est.csv");
    std::fs::write(&out, "keep me").unwrap();
    let estimate = |log: &Path| {
        harness(&[
            "estimate",
            "--input",
            log.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--no-pack",
            "--quiet",
        ])
    };
    let refused = |log: &Path, expect: &[&str]| {
        let o = estimate(log);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        for e in expect {
            assert!(err.contains(e), "{e:?} not in {err}");
        }
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    };
    // A good log (other columns ignored, NaN readings allowed) is estimated.
    let good = dir.path().join("good.csv");
    write_log(&good, 50, |r, c| {
        if r == 20 && c == 3 {
            "NaN".into()
        } else {
            "0.5".into()
        }
    });
    ok(&estimate(&good));
    let est = Results::read_csv(&out).unwrap();
    assert_eq!(est.len(), 50);
    assert!(
        est.column("qdd_hat[7]")
            .unwrap()
            .iter()
            .all(|v| v.is_finite())
    );
    std::fs::write(&out, "keep me").unwrap();

    let bad = dir.path().join("bad.csv");
    // Non-numeric value: data row 11 is line 12; column 9 is acc[2].z.
    write_log(&bad, 30, |r, c| {
        if r == 10 && c == 8 {
            "abc".into()
        } else {
            "0.1".into()
        }
    });
    refused(&bad, &["line 12", "column 9", "acc[2].z", "\"abc\""]);
    // Empty value.
    write_log(&bad, 30, |r, c| {
        if r == 5 && c == 1 {
            String::new()
        } else {
            "0.1".into()
        }
    });
    refused(&bad, &["line 7", "q_meas[1]", "not a number"]);
    // Non-increasing time.
    let text = std::fs::read_to_string(&good).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    lines[4] = lines[4].replacen("0.003", "0.001", 1);
    std::fs::write(&bad, lines.join("\n") + "\n").unwrap();
    refused(&bad, &["line 5", "time", "not after"]);
    // A missing column.
    let text = std::fs::read_to_string(&good).unwrap();
    std::fs::write(&bad, text.replacen("acc[3].y", "acc[3].w", 1)).unwrap();
    refused(&bad, &["no column \"acc[3].y\""]);
    // An ambiguous one.
    std::fs::write(
        &bad,
        text.replacen("comment", "ekf.q_meas[1]", 1)
            .replacen("q_meas[1],", "plant.q_meas[1],", 1),
    )
    .unwrap();
    refused(&bad, &["ambiguous", "--source"]);
    // One data row.
    write_log(&bad, 1, |_, _| "0.1".into());
    refused(&bad, &["at least two"]);
    // An unknown estimator.
    let o = harness(&[
        "estimate",
        "--input",
        good.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--estimator",
        "magic",
        "--no-pack",
    ]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("magic"));
    assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
}

/// The q̈ RMSE of the estimate column `qdd_hat[i]`-like `column` against the plant's true
/// `plant.qdd[i]` shifted back by `lag_rows` rows, over the rows from 0.5 s on (median over the
/// joints).
fn median_qdd_rmse(est: &Results, run: &Results, column: &str, lag_rows: usize) -> f64 {
    let time = est.time();
    let mut rmse: Vec<f64> = (1..=7)
        .map(|i| {
            let e = est.column(&format!("{column}[{i}]")).unwrap();
            let truth = run.column(&format!("plant.qdd[{i}]")).unwrap();
            let (mut se, mut count) = (0.0, 0usize);
            for k in lag_rows..e.len() {
                if time[k] - lag_rows as f64 * 1e-3 >= 0.5 {
                    se += (e[k] - truth[k - lag_rows]).powi(2);
                    count += 1;
                }
            }
            (se / count as f64).sqrt()
        })
        .collect();
    rmse.sort_by(f64::total_cmp);
    rmse[3]
}

/// `--smooth rts` (the estimator crate in-process): its forward pass equals the FMU's to the
/// bit on the same log (the default configuration, `ekf` and `kf`), and its smoothed q̈ is
/// closer to the truth than the filtered one; `--smooth lag=0.02` (the FMU's smoother) adds
/// the delayed `*_smooth` columns, closer to the truth at t − 20 ms than the filter at t.
#[test]
fn smoothing_a_log_offline_and_with_a_fixed_lag() {
    let ws = packed();
    let dir = tempfile::tempdir().unwrap();
    let run_dir = dir.path().join("run");
    ok(&harness(&[
        "run",
        ws.default_ssp().to_str().unwrap(),
        "--stop-time",
        "3",
        "--quiet",
        "--record",
        "plant.q_meas*",
        "--record",
        "plant.acc*",
        "--record",
        "plant.qdd*",
        "--out",
        run_dir.to_str().unwrap(),
    ]));
    let log = run_dir.join("results.csv");
    let run = Results::read_csv(&log).unwrap();
    let estimate = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "estimate",
            "--input",
            log.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--source",
            "plant",
            "--no-pack",
            "--quiet",
        ];
        args.extend_from_slice(extra);
        harness(&args)
    };
    for kind in ["ekf", "kf"] {
        let (fmu_out, rts_out) = (
            dir.path().join(format!("{kind}-fmu.csv")),
            dir.path().join(format!("{kind}-rts.csv")),
        );
        ok(&estimate(&fmu_out, &["--estimator", kind]));
        ok(&estimate(
            &rts_out,
            &["--estimator", kind, "--smooth", "rts"],
        ));
        let (fmu, rts) = (
            Results::read_csv(&fmu_out).unwrap(),
            Results::read_csv(&rts_out).unwrap(),
        );
        assert_eq!(fmu.time(), rts.time());
        for g in ["q_hat", "qd_hat", "qdd_hat", "q_std", "qd_std", "qdd_std"] {
            for i in 1..=7 {
                let name = format!("{g}[{i}]");
                assert_eq!(fmu.column(&name), rts.column(&name), "{kind}: {name}");
            }
        }
        assert!(
            fmu.column("q_smooth[1]").is_none(),
            "no smoothed columns without --smooth"
        );
        let (filtered, smoothed) = (
            median_qdd_rmse(&rts, &run, "qdd_hat", 0),
            median_qdd_rmse(&rts, &run, "qdd_smooth", 0),
        );
        println!("{kind}: median q̈ RMSE filtered {filtered:.4}, RTS {smoothed:.4}");
        assert!(
            smoothed < 0.8 * filtered,
            "{kind}: RTS {smoothed} vs {filtered}"
        );
    }
    let lag_out = dir.path().join("lag.csv");
    ok(&estimate(&lag_out, &["--smooth", "lag=0.02"]));
    let lag = Results::read_csv(&lag_out).unwrap();
    let (filtered, smoothed) = (
        median_qdd_rmse(&lag, &run, "qdd_hat", 0),
        median_qdd_rmse(&lag, &run, "qdd_smooth", 20),
    );
    println!("ekf, lag 20 ms: median q̈ RMSE filtered {filtered:.4}, smoothed {smoothed:.4}");
    assert!(smoothed < 0.8 * filtered, "lag: {smoothed} vs {filtered}");
    // `adaptive_std` (issue 13) through the FMU's parameters: the estimates are the ones
    // without it, the σ the same for the first window (1 s here) and scaled after it; offline
    // (`--smooth rts`) from `--config`: the same filtered estimates again, σ scaled.
    let adaptive_out = dir.path().join("adaptive.csv");
    ok(&estimate(
        &adaptive_out,
        &[
            "--smooth",
            "lag=0.02",
            "--param",
            "adaptive_std=true",
            "--param",
            "adaptive_std_window=1",
        ],
    ));
    let config = dir.path().join("adaptive.json");
    std::fs::write(
        &config,
        r#"{"adaptive_std": true, "adaptive_std_window": 1.0}"#,
    )
    .unwrap();
    let adaptive_rts_out = dir.path().join("adaptive-rts.csv");
    ok(&estimate(
        &adaptive_rts_out,
        &["--smooth", "rts", "--config", config.to_str().unwrap()],
    ));
    let (adaptive, adaptive_rts) = (
        Results::read_csv(&adaptive_out).unwrap(),
        Results::read_csv(&adaptive_rts_out).unwrap(),
    );
    let one_second = lag.time().iter().filter(|&&t| t < 1.0).count();
    for i in 1..=7 {
        for g in ["q_hat", "qd_hat", "qdd_hat", "qdd_smooth"] {
            let name = format!("{g}[{i}]");
            assert_eq!(
                lag.column(&name),
                adaptive.column(&name),
                "adaptive_std: {name}"
            );
        }
        let name = format!("qdd_hat[{i}]");
        assert_eq!(lag.column(&name), adaptive_rts.column(&name), "rts: {name}");
        let name = format!("qdd_std[{i}]");
        let (plain, scaled, scaled_rts) = (
            lag.column(&name).unwrap(),
            adaptive.column(&name).unwrap(),
            adaptive_rts.column(&name).unwrap(),
        );
        assert_eq!(
            plain[..one_second],
            scaled[..one_second],
            "{name} before 1 s"
        );
        let last = plain.len() - 1;
        assert_ne!(plain[last], scaled[last], "{name}: not scaled");
        assert_ne!(plain[last], scaled_rts[last], "{name}: not scaled offline");
        // One scale per joint offline: the ratio is the same on every row after the first.
        let ratio = |k: usize| scaled_rts[k] / plain[k];
        assert!(
            (ratio(last) / ratio(one_second) - 1.0).abs() < 1e-9,
            "{name}"
        );
    }
    // Refused before anything is written.
    let out = dir.path().join("refused.csv");
    std::fs::write(&out, "keep me").unwrap();
    for (extra, expect) in [
        (&["--smooth", "lag=0.5"][..], "lag=SECONDS"),
        (&["--smooth", "spline"][..], "rts"),
        (
            &["--smooth", "rts", "--param", "sigma_a=0.1"][..],
            "--config",
        ),
    ] {
        let o = estimate(&out, extra);
        assert!(!o.status.success(), "{extra:?} accepted");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(expect), "{extra:?}: {expect:?} not in {err}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "keep me");
    }
}
