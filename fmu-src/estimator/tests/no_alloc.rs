//! `JointStateEstimator::step` allocates nothing, for 2, 3, 7 and 12 joints: a counting global
//! allocator (`allocation-counter`) counts the allocations made by the test thread while
//! it steps.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use std::f64::consts::FRAC_PI_2;

use estimator::{ChainSpec, EstimatorConfig, EstimatorKind, JointStateEstimator, Measurement};
use kinematics::{DhJoint, SensorPose};
use nalgebra::Vector3;

/// Allocations made by this thread while `f` runs: the `allocation-counter` crate's counting
/// global allocator (per thread, so the test harness's own threads do not count).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

fn measurement(k: usize, n: usize) -> Measurement {
    let t = k as f64 * 1e-3;
    let mut m = Measurement::zeros(n);
    for i in 0..n {
        m.q_meas[i] = 0.3 * (t * (1.0 + i as f64)).sin();
        m.acc[i] = Vector3::new(0.1 * t.cos(), 9.81 * (0.2 * t).cos(), 0.3);
    }
    // Exercise the skip paths as well.
    if k % 97 == 5 {
        m.q_meas[2 % n] = f64::NAN;
        m.acc[4 % n].x = f64::INFINITY;
    }
    m
}

/// The default configuration of `kind` for the Table I arm (n = 7), or for an n-joint DH
/// chain alternating twists of ±90° with sensors 0.2 m off each joint axis.
fn config(kind: EstimatorKind, n: usize) -> EstimatorConfig {
    if n == 7 {
        return EstimatorConfig::with_kind(kind);
    }
    let joints = (0..n)
        .map(|i| {
            let alpha = if i % 2 == 0 { 0.0 } else { FRAC_PI_2 };
            DhJoint::new(0.05 * i as f64, alpha, 0.1)
        })
        .collect();
    let poses = (0..n)
        .map(|_| SensorPose::from_position([0.0, 0.2, 0.05], 0.0))
        .collect();
    EstimatorConfig {
        kind,
        ..EstimatorConfig::for_chain(ChainSpec::Dh(joints), poses)
    }
}

#[test]
fn counting_allocator_sees_allocations() {
    // The counter works: a Vec allocates.
    let n = allocations_during(|| {
        let v: Vec<u8> = Vec::with_capacity(std::hint::black_box(64));
        std::hint::black_box(v);
    });
    assert!(n >= 1);
}

#[test]
fn ekf_step_allocates_nothing_for_2_3_7_and_12_joints() {
    for n in [2, 3, 7, 12] {
        for bias_states in [true, false] {
            let config = EstimatorConfig {
                bias_states,
                ..config(EstimatorKind::Ekf, n)
            };
            let mut est = JointStateEstimator::new(config).expect("valid");
            assert_eq!(est.joint_count(), n);
            // The first steps initialise and fill the F/Q caches; the step size then changes
            // once.
            let data: Vec<Measurement> = (0..3000).map(|k| measurement(k, n)).collect();
            est.step(1e-3, &data[0]);
            let count = allocations_during(|| {
                for k in 1..3000 {
                    let h = if k < 1500 { 1e-3 } else { 5e-4 };
                    std::hint::black_box(est.step(h, &data[k]));
                }
            });
            assert_eq!(
                count, 0,
                "EKF, {n} joints (bias states {bias_states}): {count} allocations in 2999 steps"
            );
            let e = est.estimate();
            assert!(e.qd.iter().chain(&e.qdd).all(|v| v.is_finite()));
            assert!(
                e.qd.iter().any(|v| v.abs() > 1e-3),
                "{n} joints: the estimates move"
            );
        }
    }
}

#[test]
fn ekf_full_step_allocates_nothing_for_1_2_3_7_and_12_joints() {
    for n in [1, 2, 3, 7, 12] {
        for bias_states in [true, false] {
            let config = EstimatorConfig {
                bias_states,
                ..config(EstimatorKind::EkfFull, n)
            };
            let mut est = JointStateEstimator::new(config).expect("valid");
            let data: Vec<Measurement> = (0..3000).map(|k| measurement(k, n)).collect();
            est.step(1e-3, &data[0]);
            let count = allocations_during(|| {
                for k in 1..3000 {
                    let h = if k < 1500 { 1e-3 } else { 5e-4 };
                    std::hint::black_box(est.step(h, &data[k]));
                }
            });
            assert_eq!(
                count, 0,
                "ekf_full, {n} joints (bias states {bias_states}): {count} allocations"
            );
            let e = est.estimate();
            assert!(e.qd.iter().chain(&e.qdd).all(|v| v.is_finite()));
            assert!(
                e.qd.iter().any(|v| v.abs() > 1e-3),
                "{n} joints: the estimates move"
            );
        }
    }
}

#[test]
fn every_kind_steps_without_allocating() {
    for n in [2, 3, 7, 12] {
        let data: Vec<Measurement> = (0..1000).map(|k| measurement(k, n)).collect();
        for kind in EstimatorKind::ALL {
            let mut est = JointStateEstimator::new(config(kind, n)).expect("valid");
            est.step(1e-3, &data[0]);
            let count = allocations_during(|| {
                for m in &data[1..] {
                    std::hint::black_box(est.step(1e-3, m));
                }
            });
            assert_eq!(count, 0, "{kind}, {n} joints: {count} allocations");
        }
    }
}

/// With fault detection and gyros (issue 15) the EKF's step (and `ekf_full`'s with fault
/// detection) allocates nothing either, also
/// while sensors are isolated and watched (a stuck and a biased accelerometer, a gyro gone
/// non-finite); and with fixed-lag smoothing and `adaptive_std` (issue 13) on.
#[test]
fn ekf_with_fault_detection_and_gyros_allocates_nothing() {
    for n in [2, 7, 12] {
        for (kind, bias_states, use_gyro, smoother_lag) in [
            (EstimatorKind::Ekf, true, false, 0.0),
            (EstimatorKind::Ekf, true, true, 0.02),
            (EstimatorKind::Ekf, false, true, 0.0),
            (EstimatorKind::EkfFull, true, false, 0.0),
            (EstimatorKind::EkfFull, true, true, 0.0),
            (EstimatorKind::EkfFull, false, true, 0.02),
        ] {
            let config = EstimatorConfig {
                bias_states,
                use_gyro,
                smoother_lag,
                // With the smoother, its self-calibrating σ too (active after 1 s of 3).
                adaptive_std: smoother_lag > 0.0,
                adaptive_std_window: 1.0,
                fault_detection: estimator::FaultDetectionConfig {
                    enabled: true,
                    recovery_time: 0.2,
                    ..estimator::FaultDetectionConfig::default()
                },
                ..config(kind, n)
            };
            let mut est = JointStateEstimator::new(config).expect("valid");
            let mut data: Vec<Measurement> = (0..3000).map(|k| measurement(k, n)).collect();
            let gyro: Vec<Vec<Vector3<f64>>> = (0..3000)
                .map(|k| {
                    (0..n)
                        .map(|i| {
                            let t = k as f64 * 1e-3;
                            let w = Vector3::new(
                                0.0,
                                0.0,
                                0.3 * (1.0 + i as f64) * (t * (1.0 + i as f64)).cos(),
                            );
                            if i == n - 1 && (1000..1100).contains(&k) {
                                Vector3::new(f64::NAN, 0.0, 0.0)
                            } else {
                                w
                            }
                        })
                        .collect()
                })
                .collect();
            for (k, m) in data.iter_mut().enumerate() {
                if (500..900).contains(&k) {
                    m.acc[0] = Vector3::new(1.0, 2.0, 3.0);
                }
                if k >= 1500 {
                    m.acc[1 % n].x += 5.0;
                }
            }
            est.step_with_gyro(1e-3, &data[0], &gyro[0]);
            let mut isolated = 0;
            let count = allocations_during(|| {
                for k in 1..3000 {
                    let e = est.step_with_gyro(1e-3, &data[k], &gyro[k]);
                    isolated = isolated.max(e.isolated_sensors);
                    std::hint::black_box(e);
                }
            });
            assert_eq!(
                count, 0,
                "{kind}, {n} joints (bias states {bias_states}, gyros {use_gyro}, smoother lag {smoother_lag}): {count} allocations"
            );
            assert!(isolated > 0, "{n} joints: some sensor isolated");
            let e = est.estimate();
            assert!(e.qd.iter().chain(&e.qdd).all(|v| v.is_finite()));
        }
    }
}
