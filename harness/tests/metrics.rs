//! Metrics on signals with known answers.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::f64::consts::PI;

use cosim::Results;
use cosim::model_description::BaseType;
use harness::metrics::{
    MetricsConfig, best_lag_samples, max_error, rmse, signal_metrics, study_metrics,
};

fn grid(n: usize, h: f64) -> Vec<f64> {
    (0..n).map(|k| k as f64 * h).collect()
}

#[test]
fn rmse_and_max_error_of_known_signals() {
    let t = grid(10_001, 1e-3);
    let truth: Vec<f64> = t.iter().map(|t| (2.0 * PI * t).sin()).collect();
    // A constant offset c: RMSE = max = |c|.
    let off: Vec<f64> = truth.iter().map(|x| x - 0.25).collect();
    assert!((rmse(&off, &truth) - 0.25).abs() < 1e-12);
    assert!((max_error(&off, &truth) - 0.25).abs() < 1e-12);
    // An added sine of amplitude A over whole periods: RMSE = A/√2, max = A.
    let a = 0.3;
    let noisy: Vec<f64> = truth
        .iter()
        .zip(&t)
        .map(|(x, t)| x + a * (2.0 * PI * 5.0 * t).sin())
        .collect();
    let n = 10_000; // exactly 10 s of the 5 Hz error (drop the duplicate end point)
    assert!((rmse(&noisy[..n], &truth[..n]) - a / 2f64.sqrt()).abs() < 1e-9);
    assert!((max_error(&noisy, &truth) - a).abs() < 1e-6);
}

#[test]
fn lag_of_a_shifted_sine() {
    let h = 1e-3;
    let t = grid(5000, h);
    let f = 1.7;
    let truth: Vec<f64> = t.iter().map(|t| (2.0 * PI * f * t).sin()).collect();
    // Whole-sample shifts come out within 1e-3 sample (the parabola refinement), half-sample
    // shifts within 0.2 sample.
    for (tau, tol) in [(0.007, 1e-6), (-0.004, 1e-6), (0.0075, 2e-4), (0.0, 1e-6)] {
        let late: Vec<f64> = t.iter().map(|t| (2.0 * PI * f * (t - tau)).sin()).collect();
        let lag = best_lag_samples(&late, &truth, 50) * h;
        assert!((lag - tau).abs() < tol, "tau {tau}: lag {lag}");
    }
    // Through signal_metrics, with the start-up window skipped.
    let late: Vec<f64> = t
        .iter()
        .map(|t| 2.0 * (2.0 * PI * f * (t - 0.012)).sin())
        .collect();
    let m = signal_metrics(
        &t,
        &late,
        &truth,
        &MetricsConfig {
            skip_initial: 0.5,
            max_lag: 0.05,
        },
    );
    assert!((m.lag - 0.012).abs() < 1e-6, "{m:?}");
}

#[test]
fn skip_initial_drops_the_transient() {
    let t = grid(2001, 1e-3);
    let truth = vec![0.0; t.len()];
    let est: Vec<f64> = t
        .iter()
        .map(|&t| if t < 0.5 { 100.0 } else { 1.0 })
        .collect();
    let m = signal_metrics(&t, &est, &truth, &MetricsConfig::default());
    assert_eq!(m.rmse, 1.0);
    assert_eq!(m.max_error, 1.0);
}

#[test]
fn study_metrics_reads_the_master_column_names() {
    let names = [
        "plant.qd[1]",
        "plant.qdd[1]",
        "ekf.qd_hat[1]",
        "ekf.qdd_hat[1]",
    ];
    let mut r = Results::new(
        names.iter().map(|s| s.to_string()).collect(),
        vec![BaseType::Real; 4],
    );
    for k in 0..2000 {
        let t = k as f64 * 1e-3;
        r.push_row(t, [t.sin(), t.cos(), t.sin() + 0.01, t.cos() - 0.5]);
    }
    let m = study_metrics(&r, "plant", &["ekf"], 1, &MetricsConfig::default()).unwrap();
    let e = &m.estimators["ekf"];
    assert!((e.qd[0].rmse - 0.01).abs() < 1e-12);
    assert!((e.qdd[0].rmse - 0.5).abs() < 1e-12);
    let err = study_metrics(&r, "plant", &["kf"], 1, &MetricsConfig::default()).unwrap_err();
    assert!(err.to_string().contains("kf.qd_hat[1]"));
    let json = serde_json::to_string(&m).unwrap();
    assert!(json.contains("\"ekf\"") && json.contains("\"rmse\""));
}

#[test]
fn moving_rms_of_a_constant_and_of_a_sine_over_whole_periods() {
    use harness::metrics::moving_rms;
    let c = vec![-3.0; 50];
    assert!(moving_rms(&c, 10).iter().all(|&v| (v - 3.0).abs() < 1e-12));
    // A sine of amplitude A sampled 100 times per period: RMS over a whole period is A/√2.
    let a = 2.5;
    let x: Vec<f64> = (0..1000)
        .map(|k| a * (2.0 * std::f64::consts::PI * k as f64 / 100.0 + 0.3).sin())
        .collect();
    let m = moving_rms(&x, 100);
    for &v in &m[99..] {
        assert!((v - a / 2f64.sqrt()).abs() < 1e-9, "{v}");
    }
    // The start uses the samples available: element 0 is |x0|.
    assert!((m[0] - x[0].abs()).abs() < 1e-15);
    // A step in the error shows after the window has passed over it.
    let mut s = vec![0.0; 30];
    s.extend(vec![1.0; 30]);
    let m = moving_rms(&s, 10);
    assert_eq!(m[29], 0.0);
    assert!(
        (m[34] - 0.5f64.sqrt()).abs() < 1e-12,
        "5 of 10 samples are 1"
    );
    assert!((m[39] - 1.0).abs() < 1e-12);
}
