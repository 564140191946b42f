//! Time per step of the 7-joint EKF (target ≤ 1 µs), of `ekf` with fault detection (issue 15:
//! target ≤ 1.2 µs, printed next to the EKF's, in the same run) and with gyros, of `ekf_full`
//! (issue 13: target ≤ 10 µs, printed next to the EKF's) and of the other estimators, and — if
//! `QDDOT_PYTHON` names a Python with filterpy — filterpy's EKF on the same 4-state problem,
//! printed in the same run.
//!
//! `cargo bench -p estimator --bench ekf` (filterpy from `.venv`, made by `.ci/setup`, or the
//! python named by `QDDOT_PYTHON`).

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use std::hint::black_box;
use std::time::Instant;

use criterion::{BenchmarkId, Criterion};
use estimator::{
    EstimatorConfig, EstimatorKind, FaultDetectionConfig, JointStateEstimator, Measurement,
};
use kinematics::{Workspace, forward_kinematics, specific_force};
use nalgebra::{SVector, Vector3};

/// One step's readings: the encoders and accelerometers, and the gyros (sensor axes).
type Sample = (Measurement, Vec<Vector3<f64>>);

/// 2000 noise-free measurements (with gyro readings) of a multi-joint sine motion on the
/// Table I arm.
fn measurements() -> Vec<Sample> {
    let arm = kinematics::presets::table_one();
    let poses = EstimatorConfig::default().sensor_poses;
    let mut ws = Workspace::new(7);
    (0..2000)
        .map(|k| {
            let t = k as f64 * 1e-3;
            let w: [f64; 7] = std::array::from_fn(|i| 2.0 + 0.7 * i as f64);
            let q = SVector::<f64, 7>::from_fn(|i, _| 0.4 * (w[i] * t).sin());
            let qd = SVector::<f64, 7>::from_fn(|i, _| 0.4 * w[i] * (w[i] * t).cos());
            let qdd = SVector::<f64, 7>::from_fn(|i, _| -0.4 * w[i] * w[i] * (w[i] * t).sin());
            forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
            let m = Measurement {
                q_meas: q.as_slice().to_vec(),
                acc: (0..7)
                    .map(|i| specific_force(&arm, &ws, i, &poses[i]))
                    .collect(),
            };
            let gyro = (0..7)
                .map(|i| poses[i].rotation().inverse() * ws.link(i).omega)
                .collect();
            (m, gyro)
        })
        .collect()
}

/// The configurations timed besides the kinds' defaults: fault detection on, gyros on.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Extra {
    None,
    FaultDetection,
    Gyro,
    /// Fixed-lag smoothing, 20 ms (issue 13).
    Smooth,
}

fn config(kind: EstimatorKind, bias_states: bool, extra: Extra) -> EstimatorConfig {
    EstimatorConfig {
        bias_states,
        use_gyro: extra == Extra::Gyro,
        smoother_lag: if extra == Extra::Smooth { 0.02 } else { 0.0 },
        fault_detection: FaultDetectionConfig {
            enabled: extra == Extra::FaultDetection,
            ..FaultDetectionConfig::default()
        },
        ..EstimatorConfig::with_kind(kind)
    }
}

fn step(est: &mut JointStateEstimator, (m, gyro): &Sample) -> f64 {
    if est.uses_gyro() {
        est.step_with_gyro(1e-3, m, gyro).qdd[6]
    } else {
        est.step(1e-3, m).qdd[6]
    }
}

fn warmed(config: EstimatorConfig, data: &[Sample]) -> JointStateEstimator {
    let mut est = JointStateEstimator::new(config).expect("valid config");
    for s in data.iter().take(100) {
        step(&mut est, s);
    }
    est
}

fn bench(c: &mut Criterion, data: &[Sample]) {
    let mut g = c.benchmark_group("step_7_joints");
    for (name, kind, bias, extra) in [
        ("ekf", EstimatorKind::Ekf, true, Extra::None),
        (
            "ekf_fault_detection",
            EstimatorKind::Ekf,
            true,
            Extra::FaultDetection,
        ),
        ("ekf_gyro", EstimatorKind::Ekf, true, Extra::Gyro),
        ("ekf_no_bias_states", EstimatorKind::Ekf, false, Extra::None),
        ("ekf_full", EstimatorKind::EkfFull, true, Extra::None),
        ("kf", EstimatorKind::Kf, true, Extra::None),
        ("ca_kf", EstimatorKind::CaKf, true, Extra::None),
        ("fd", EstimatorKind::Fd, true, Extra::None),
        (
            "fd_butterworth",
            EstimatorKind::FdButterworth,
            true,
            Extra::None,
        ),
        (
            "savitzky_golay",
            EstimatorKind::SavitzkyGolay,
            true,
            Extra::None,
        ),
        ("levant", EstimatorKind::Levant, true, Extra::None),
    ] {
        let mut est = warmed(config(kind, bias, extra), data);
        let mut k = 0usize;
        g.bench_function(BenchmarkId::from_parameter(name), |b| {
            b.iter(|| {
                k = (k + 1) % data.len();
                black_box(step(&mut est, black_box(&data[k])))
            });
        });
    }
    g.finish();
}

/// Wall-clock time per step over many short batches: `(minimum, median)` of the batch means.
/// On a shared machine the minimum is the undisturbed figure (a 200-step batch usually runs
/// within one scheduler slice); the median shows the load.
fn step_us(kind: EstimatorKind, extra: Extra, data: &[Sample]) -> (f64, f64) {
    let mut est = warmed(config(kind, true, extra), data);
    let (batches, per) = (2000, 200);
    let mut t: Vec<f64> = Vec::with_capacity(batches);
    let mut k = 0;
    for _ in 0..batches {
        let t0 = Instant::now();
        for _ in 0..per {
            k = (k + 1) % data.len();
            black_box(step(&mut est, black_box(&data[k])));
        }
        t.push(t0.elapsed().as_secs_f64() * 1e6 / per as f64);
    }
    t.sort_by(f64::total_cmp);
    (t[0], t[batches / 2])
}

/// `ekf_full` with gyros, and the 20 ms fixed-lag smoother's overhead on `kf`, `ekf`,
/// `ekf_full` (each next to the same estimator without it, in this run).
fn smoothing_and_gyro_lines(data: &[Sample]) {
    let (min, med) = step_us(EstimatorKind::EkfFull, Extra::Gyro, data);
    println!(
        "qddot ekf_full with gyros (7 joints, 70 states, 49 rows): {min:.3} µs per step (min of batches; median {med:.3})"
    );
    for kind in [
        EstimatorKind::Kf,
        EstimatorKind::Ekf,
        EstimatorKind::EkfFull,
    ] {
        let (off, _) = step_us(kind, Extra::None, data);
        let (on, med) = step_us(kind, Extra::Smooth, data);
        println!(
            "qddot {kind} with a 20 ms fixed-lag smoother: {on:.3} µs per step (median {med:.3}), without {off:.3}: overhead {:.3} µs",
            on - off
        );
    }
}

fn main() {
    let data = measurements();
    if let Ok(n) = std::env::var("QDDOT_BENCH_ONLY_WALLCLOCK") {
        // For `perf stat`: only the plain loop, n × 100k steps.
        let reps: usize = n.parse().unwrap_or(1);
        for _ in 0..reps {
            let (min, med) = step_us(EstimatorKind::Ekf, Extra::None, &data);
            println!(
                "qddot EKF (7 joints): {min:.3} µs per step (min of batches; median {med:.3})"
            );
            let (min, med) = step_us(EstimatorKind::Ekf, Extra::FaultDetection, &data);
            println!(
                "qddot EKF with fault detection (7 joints): {min:.3} µs per step (min of batches; median {med:.3})"
            );
            let (min, med) = step_us(EstimatorKind::Ekf, Extra::Gyro, &data);
            println!(
                "qddot EKF with gyros (7 joints): {min:.3} µs per step (min of batches; median {med:.3})"
            );
            let (min, med) = step_us(EstimatorKind::EkfFull, Extra::None, &data);
            println!(
                "qddot ekf_full (7 joints): {min:.3} µs per step (min of batches; median {med:.3})"
            );
            smoothing_and_gyro_lines(&data);
        }
        return;
    }
    let mut c = Criterion::default().configure_from_args();
    bench(&mut c, &data);
    c.final_summary();

    let (min, med) = step_us(EstimatorKind::Ekf, Extra::None, &data);
    println!(
        "qddot EKF (7 joints, 7 states each incl. bias): {min:.3} µs per step \
         (minimum over 2000 batches of 200 steps; median batch {med:.3} µs)"
    );
    let (min, med) = step_us(EstimatorKind::Ekf, Extra::FaultDetection, &data);
    println!(
        "qddot EKF with fault detection (accelerometers; issue 15, target ≤ 1.2): {min:.3} µs \
         per step (minimum over 2000 batches of 200 steps; median batch {med:.3} µs)"
    );
    let (min, med) = step_us(EstimatorKind::Ekf, Extra::Gyro, &data);
    println!(
        "qddot EKF with gyros (8 states each): {min:.3} µs per step (minimum over 2000 \
         batches of 200 steps; median batch {med:.3} µs)"
    );
    let (min, med) = step_us(EstimatorKind::EkfFull, Extra::None, &data);
    println!(
        "qddot ekf_full (7 joints, one filter of 49 states, 28 measurement rows): {min:.3} µs \
         per step (minimum over 2000 batches of 200 steps; median batch {med:.3} µs; target ≤ 10)"
    );
    smoothing_and_gyro_lines(&data);
    // QDDOT_PYTHON, else the project's venv (made by .ci/setup, with filterpy pinned in
    // tests/python/requirements.txt).
    let py = std::env::var("QDDOT_PYTHON").ok().or_else(|| {
        let venv = concat!(env!("CARGO_MANIFEST_DIR"), "/../../.venv/bin/python");
        std::path::Path::new(venv)
            .exists()
            .then(|| venv.to_string())
    });
    match py {
        Some(py) => {
            let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/filterpy_ekf.py");
            match std::process::Command::new(&py).arg(script).output() {
                Ok(out) if out.status.success() => {
                    print!("{}", String::from_utf8_lossy(&out.stdout));
                }
                Ok(out) => {
                    println!(
                        "filterpy comparison failed ({}): {}",
                        out.status,
                        String::from_utf8_lossy(&out.stderr)
                    );
                }
                Err(e) => println!("filterpy comparison: cannot run {py}: {e}"),
            }
        }
        None => println!(
            "filterpy comparison skipped: run `bash .ci/setup` (makes .venv with filterpy) or set \
             QDDOT_PYTHON to a python with filterpy"
        ),
    }
}
