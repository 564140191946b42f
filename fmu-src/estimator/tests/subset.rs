//! Issue 14: sensors on a subset of the links (`sensor_mounted`), on the seeded accuracy study
//! (`tests/support`): the readings of a link without a sensor are never used, and no joint
//! without one is estimated worse than by the encoder-only KF.
//!
//! `cargo test --release -p estimator --test subset -- --nocapture` prints the figures.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod support;

use estimator::{EstimatorConfig, EstimatorKind, JointStateEstimator, Measurement};
use nalgebra::Vector3;
use plant::PlantConfig;
use support::H;

const SCORE_FROM: f64 = 1.0;

/// Links 2, 4, 6 (1-based) carry a sensor.
const MOUNTED: [bool; 7] = [false, true, false, true, false, true, false];

/// q̈ RMSE per joint of each config; the unmounted links' accelerometer (and gyro) inputs are
/// replaced by `junk` (a value per step) when given.
fn qdd_rmse(
    seed: u64,
    configs: &[EstimatorConfig],
    junk: Option<fn(usize) -> f64>,
) -> Vec<[f64; 7]> {
    let (poses, biases) = support::true_sensors(seed);
    let mut ests: Vec<JointStateEstimator> = configs
        .iter()
        .map(|c| {
            JointStateEstimator::new(EstimatorConfig {
                sensor_poses: poses.clone(),
                sensor_biases: biases.clone(),
                ..c.clone()
            })
            .expect("estimator")
        })
        .collect();
    let mut se = vec![[0.0; 7]; ests.len()];
    let mut count = 0usize;
    let mut m = Measurement::zeros(7);
    let config = PlantConfig {
        seed,
        ..PlantConfig::default()
    };
    let mut gyro = vec![Vector3::zeros(); 7];
    support::drive(config, 20.0, |k, out| {
        m.q_meas.copy_from_slice(out.q_meas.as_slice());
        m.acc.copy_from_slice(&out.acc);
        if let Some(junk) = junk {
            for i in (0..7).filter(|&i| !MOUNTED[i]) {
                m.acc[i] = Vector3::repeat(junk(k));
                gyro[i] = Vector3::repeat(junk(k));
            }
        }
        let scored = out.time >= SCORE_FROM;
        count += usize::from(scored);
        for (est, se) in ests.iter_mut().zip(&mut se) {
            let e = if est.uses_gyro() {
                est.step_with_gyro(H, &m, &gyro)
            } else {
                est.step(H, &m)
            };
            if scored {
                for i in 0..7 {
                    se[i] += (e.qdd[i] - out.qdd[i]).powi(2);
                }
            }
        }
    });
    se.iter()
        .map(|s| s.map(|v| (v / count as f64).sqrt()))
        .collect()
}

/// `ekf` and `ekf_full` with sensors on links 2, 4, 6 only, 4 seeds: every joint without a
/// sensor at most the KF's q̈ RMSE; the unmounted links' inputs change no output (constant
/// zeros, NaN and a ramp give the same RMSE to the bit).
#[test]
fn sensors_on_a_subset_of_the_links() {
    for seed in 1..=4 {
        let kf = EstimatorConfig::with_kind(EstimatorKind::Kf);
        let subset = |kind| EstimatorConfig {
            sensor_mounted: MOUNTED.to_vec(),
            snap_density: std::env::var("S")
                .ok()
                .and_then(|v| v.parse().ok())
                .unwrap_or(1e6),
            ..EstimatorConfig::with_kind(kind)
        };
        let configs = [
            kf,
            subset(EstimatorKind::Ekf),
            subset(EstimatorKind::EkfFull),
        ];
        let r = qdd_rmse(seed, &configs, Some(|_| 0.0));
        for (c, name) in [(1, "ekf"), (2, "ekf_full")] {
            let ratio: Vec<String> = (0..7)
                .map(|i| format!("{:.2}", r[c][i] / r[0][i]))
                .collect();
            println!(
                "seed {seed}, {name}, sensors on links 2, 4, 6: q̈ RMSE / KF's per joint [{}]",
                ratio.join(" ")
            );
            for i in (0..7).filter(|&i| !MOUNTED[i]) {
                // (Equal to the KF's within rounding: an encoder-only joint of the chain is
                // that KF.)
                assert!(
                    r[c][i] <= r[0][i] * (1.0 + 1e-9),
                    "seed {seed}, {name}: joint {} (no sensor) {} > KF {}",
                    i + 1,
                    r[c][i],
                    r[0][i]
                );
            }
        }
        if seed == 1 {
            let subset_only = [subset(EstimatorKind::Ekf), subset(EstimatorKind::EkfFull)];
            let zeros = qdd_rmse(seed, &subset_only, Some(|_| 0.0));
            let nan = qdd_rmse(seed, &subset_only, Some(|_| f64::NAN));
            let ramp = qdd_rmse(seed, &subset_only, Some(|k| k as f64 * 1e-3));
            let real = qdd_rmse(seed, &subset_only, None);
            for other in [&nan, &ramp, &real] {
                assert_eq!(
                    zeros
                        .iter()
                        .flatten()
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>(),
                    other
                        .iter()
                        .flatten()
                        .map(|v| v.to_bits())
                        .collect::<Vec<_>>(),
                    "an unmounted link's reading changed an estimate"
                );
            }
        }
    }
}
