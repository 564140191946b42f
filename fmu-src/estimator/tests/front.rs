//! The common front: initialisation, input checks and streak reporting, divergence handling,
//! state by value, and the reported uncertainties against Monte-Carlo errors.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use estimator::{
    Estimate, EstimatorConfig, EstimatorKind, JointFlags, JointStateEstimator, Measurement,
    StepFlags,
};
use kinematics::{SensorPose, Workspace, forward_kinematics, specific_force};
use nalgebra::{SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

const H: f64 = 1e-3;

/// Smooth reference motion of joint i.
fn motion(i: usize, t: f64) -> (f64, f64, f64) {
    let a = 0.3 + 0.05 * i as f64;
    let w = 2.0 * std::f64::consts::PI * (0.4 + 0.1 * i as f64);
    (
        a * (w * t).sin(),
        a * w * (w * t).cos(),
        -a * w * w * (w * t).sin(),
    )
}

/// Noisy measurements of `motion` (encoder σ_q, accelerometer σ_a, true = nominal poses).
struct Sim {
    arm: kinematics::Chain,
    poses: Vec<SensorPose>,
    ws: Workspace,
    rng: ChaCha8Rng,
    nq: Normal<f64>,
    na: Normal<f64>,
}

impl Sim {
    fn new(config: &EstimatorConfig, seed: u64) -> Self {
        Self {
            arm: kinematics::presets::table_one(),
            poses: config.sensor_poses.clone(),
            ws: Workspace::new(7),
            rng: ChaCha8Rng::seed_from_u64(seed),
            nq: Normal::new(0.0, config.sigma_q).expect("normal"),
            na: Normal::new(0.0, config.sigma_a).expect("normal"),
        }
    }

    fn truth(t: f64) -> ([f64; 7], [f64; 7], [f64; 7]) {
        let mut q = [0.0; 7];
        let mut qd = [0.0; 7];
        let mut qdd = [0.0; 7];
        for i in 0..7 {
            (q[i], qd[i], qdd[i]) = motion(i, t);
        }
        (q, qd, qdd)
    }

    fn measure(&mut self, t: f64) -> Measurement {
        let (q, qd, qdd) = Self::truth(t);
        forward_kinematics(
            &self.arm,
            &mut self.ws,
            &SVector::from(q),
            &SVector::from(qd),
            &SVector::from(qdd),
        );
        let mut m = Measurement::zeros(7);
        for i in 0..7 {
            m.q_meas[i] = q[i] + self.nq.sample(&mut self.rng);
            let n = Vector3::new(
                self.na.sample(&mut self.rng),
                self.na.sample(&mut self.rng),
                self.na.sample(&mut self.rng),
            );
            m.acc[i] = specific_force(&self.arm, &self.ws, i, &self.poses[i]) + n;
        }
        m
    }
}

fn config(kind: EstimatorKind) -> EstimatorConfig {
    EstimatorConfig {
        encoder_lag: 0.0, // the simulated encoder here has no low-pass
        ..EstimatorConfig::with_kind(kind)
    }
}

fn all_finite(e: &Estimate) -> bool {
    (0..7).all(|i| {
        [
            e.q[i],
            e.qd[i],
            e.qdd[i],
            e.q_std[i],
            e.qd_std[i],
            e.qdd_std[i],
            e.nis[i],
        ]
        .iter()
        .chain(e.bias[i].iter())
        .all(|v| v.is_finite())
    })
}

#[test]
fn first_step_initialises_from_the_measurement() {
    for kind in EstimatorKind::ALL {
        let c = config(kind);
        let mut sim = Sim::new(&c, 1);
        let mut est = JointStateEstimator::new(c).expect("valid");
        let m = sim.measure(0.3);
        let e = est.step(H, &m).clone();
        assert!(e.step_flags.contains(StepFlags::INITIALISED), "{kind}");
        for i in 0..7 {
            assert_eq!(e.q[i], m.q_meas[i], "{kind} joint {i}");
            assert_eq!(e.qd[i], 0.0);
            assert_eq!(e.qdd[i], 0.0);
        }
        let e2 = est.step(H, &sim.measure(0.3 + H)).clone();
        assert!(!e2.step_flags.contains(StepFlags::INITIALISED));
    }
}

#[test]
fn every_kind_tracks_a_smooth_motion() {
    // Loose, kind-specific bounds on the q̇ RMSE after the start-up (`fmu-src/estimator/METHOD.md`
    // §9: the encoder-only filters land near 0.02 rad/s, backward differences near 0.4 rad/s).
    for (kind, bound) in [
        (EstimatorKind::Ekf, 0.02),
        (EstimatorKind::Kf, 0.05),
        (EstimatorKind::CaKf, 0.06),
        (EstimatorKind::Fd, 0.6),
        (EstimatorKind::FdButterworth, 0.15),
        (EstimatorKind::SavitzkyGolay, 0.08),
        (EstimatorKind::Levant, 0.1),
    ] {
        let c = config(kind);
        let mut sim = Sim::new(&c, 2);
        let mut est = JointStateEstimator::new(c).expect("valid");
        let (mut se, mut n) = (0.0, 0);
        for k in 0..4000 {
            let t = k as f64 * H;
            let e = est.step(H, &sim.measure(t));
            assert!(all_finite(e));
            if k > 1000 {
                let (_, qd, _) = Sim::truth(t);
                for i in 0..7 {
                    se += (e.qd[i] - qd[i]).powi(2);
                    n += 1;
                }
            }
        }
        let rmse = (se / n as f64).sqrt();
        eprintln!("{kind}: q̇ RMSE {rmse:.4} rad/s");
        assert!(rmse < bound, "{kind}: q̇ RMSE {rmse}");
    }
}

/// NaN and ±∞ readings skip the update, outputs stay finite, and each streak is reported once
/// at its start and once at its end.
#[test]
fn invalid_readings_are_skipped_and_streaks_reported_once() {
    for kind in [
        EstimatorKind::Ekf,
        EstimatorKind::Kf,
        EstimatorKind::FdButterworth,
        EstimatorKind::SavitzkyGolay,
    ] {
        let c = config(kind);
        let mut sim = Sim::new(&c, 3);
        let mut est = JointStateEstimator::new(c).expect("valid");
        let (mut starts, mut ends, mut acc_starts, mut acc_ends) = (0, 0, 0, 0);
        for k in 0..3000 {
            let t = k as f64 * H;
            let mut m = sim.measure(t);
            if (1000..1050).contains(&k) {
                m.q_meas[2] = f64::NAN;
            }
            if (1500..1510).contains(&k) {
                m.q_meas[5] = if k % 2 == 0 {
                    f64::INFINITY
                } else {
                    f64::NEG_INFINITY
                };
            }
            if (2000..2300).contains(&k) {
                m.acc[4].y = f64::NAN;
                m.acc[0].x = f64::INFINITY;
            }
            let e = est.step(H, &m);
            assert!(all_finite(e), "{kind} step {k}");
            let f = e.flags.clone();
            starts += (0..7)
                .filter(|&i| f[i].contains(JointFlags::ENCODER_STREAK_START))
                .count();
            ends += (0..7)
                .filter(|&i| f[i].contains(JointFlags::ENCODER_STREAK_END))
                .count();
            acc_starts += (0..7)
                .filter(|&i| f[i].contains(JointFlags::ACCEL_STREAK_START))
                .count();
            acc_ends += (0..7)
                .filter(|&i| f[i].contains(JointFlags::ACCEL_STREAK_END))
                .count();
            if (1000..1050).contains(&k) {
                assert!(f[2].contains(JointFlags::ENCODER_INVALID));
            }
            assert!(
                !f[2].contains(JointFlags::DIVERGENCE_RESET),
                "{kind}: no false divergence"
            );
            // The estimate keeps tracking through the gap (prediction goes on).
            if k == 1049 && kind != EstimatorKind::FdButterworth {
                let (q, _, _) = Sim::truth(t);
                assert!(
                    (e.q[2] - q[2]).abs() < 0.05,
                    "{kind}: q drifted {}",
                    e.q[2] - q[2]
                );
            }
        }
        assert_eq!((starts, ends), (2, 2), "{kind} encoder streaks");
        let expect_acc = if kind == EstimatorKind::Ekf {
            (2, 2)
        } else {
            (0, 0)
        };
        assert_eq!(
            (acc_starts, acc_ends),
            expect_acc,
            "{kind} accelerometer streaks"
        );
        let cnt = est.estimate().counters.clone();
        assert_eq!(cnt.encoder_invalid[2], 50);
        assert_eq!(cnt.encoder_invalid[5], 10);
        assert_eq!(cnt.encoder_streaks[2], 1);
        if kind == EstimatorKind::Ekf {
            assert_eq!(cnt.accel_invalid[4], 300);
            assert_eq!(cnt.accel_streaks[0], 1);
        }
    }
}

#[test]
fn invalid_step_is_ignored() {
    let c = config(EstimatorKind::Ekf);
    let mut sim = Sim::new(&c, 4);
    let mut est = JointStateEstimator::new(c).expect("valid");
    for k in 0..100 {
        est.step(H, &sim.measure(k as f64 * H));
    }
    let before = est.estimate().q.clone();
    for h in [0.0, -1e-3, f64::NAN, f64::INFINITY] {
        let e = est.step(h, &sim.measure(0.2));
        assert!(e.step_flags.contains(StepFlags::INVALID_STEP));
        assert_eq!(e.q, before);
    }
    assert_eq!(est.estimate().counters.invalid_steps, 4);
}

/// A filter whose state no longer explains the data (here: a 30 ms glitch of +0.5 rad on
/// the encoder of joint 3 drags it away) fails the NIS test, is re-initialised from the
/// measurement and flagged; the upstream joints are not reset, and every joint tracks again
/// afterwards. (Downstream EKF joints may be reset too: joint 3's wrong state reaches them
/// through the link messages during the glitch.)
#[test]
fn divergence_is_detected_and_the_joint_reinitialised() {
    for kind in [EstimatorKind::Ekf, EstimatorKind::Kf] {
        let c = config(kind);
        let window = c.divergence_window as usize;
        let mut sim = Sim::new(&c, 5);
        let mut est = JointStateEstimator::new(c).expect("valid");
        let mut reset_at = None;
        for k in 0..3500 {
            let mut m = sim.measure(k as f64 * H);
            if (1500..1530).contains(&k) {
                m.q_meas[3] += 0.5;
            }
            let e = est.step(H, &m);
            for i in 0..7 {
                if e.flags[i].contains(JointFlags::DIVERGENCE_RESET) {
                    assert!(i >= 3, "{kind}: upstream joint {i} reset at step {k}");
                    if kind == EstimatorKind::Kf {
                        assert_eq!(i, 3, "{kind}: independent joints");
                    }
                    if i == 3 {
                        reset_at.get_or_insert(k);
                    }
                }
            }
        }
        let k = reset_at.expect("divergence detected");
        assert!(
            (1500..1500 + 2 * window).contains(&k),
            "{kind}: detected at {k}"
        );
        let e = est.estimate();
        let (q, qd, _) = Sim::truth(3499.0 * H);
        for i in 0..7 {
            assert!(
                (e.q[i] - q[i]).abs() < 0.01,
                "{kind} joint {i}: q after reset"
            );
            assert!(
                (e.qd[i] - qd[i]).abs() < 0.1,
                "{kind} joint {i}: q̇ after reset"
            );
        }
        assert!(e.counters.divergence_resets[3] >= 1, "{kind}");
    }
}

/// The estimator's state by value: a serialised copy, restored and fed the same data, gives
/// bit-identical estimates (as does a clone).
#[test]
fn state_round_trips_by_value() {
    for kind in EstimatorKind::ALL {
        let c = config(kind);
        let mut sim = Sim::new(&c, 6);
        let mut est = JointStateEstimator::new(c).expect("valid");
        for k in 0..700 {
            est.step(H, &sim.measure(k as f64 * H));
        }
        // Binary (postcard), as the FMU stores it: exact for every f64.
        let bytes = postcard::to_stdvec(&est).expect("serialise");
        let mut restored: JointStateEstimator = postcard::from_bytes(&bytes).expect("deserialise");
        let mut cloned = est.clone();
        for k in 700..1200 {
            let m = sim.measure(k as f64 * H);
            let a = est.step(H, &m).clone();
            let b = restored.step(H, &m).clone();
            let c = cloned.step(H, &m).clone();
            assert_eq!(a, b, "{kind} step {k}: restored differs");
            assert_eq!(a, c, "{kind} step {k}: clone differs");
        }
    }
}

/// Reported standard deviations against the actual errors over a long run: for the Kalman
/// filters the q̇ error std lies within [0.5, 2] × the mean reported std (a consistency check);
/// for backward differences on a ramp the reported σ_q √2/T is the measured noise std to 5 %.
#[test]
fn reported_uncertainty_matches_monte_carlo() {
    for kind in [EstimatorKind::Kf, EstimatorKind::Ekf] {
        let c = config(kind);
        let mut sim = Sim::new(&c, 7);
        let mut est = JointStateEstimator::new(c).expect("valid");
        let (mut se, mut sv, mut n) = ([0.0; 7], [0.0; 7], 0);
        for k in 0..20000 {
            let t = k as f64 * H;
            let e = est.step(H, &sim.measure(t));
            if k > 2000 {
                let (_, qd, _) = Sim::truth(t);
                for i in 0..7 {
                    se[i] += (e.qd[i] - qd[i]).powi(2);
                    sv[i] += e.qd_std[i].powi(2);
                }
                n += 1;
            }
        }
        for i in 0..7 {
            let ratio = (se[i] / sv[i]).sqrt();
            eprintln!("{kind} joint {i}: actual/reported q̇ std = {ratio:.2}");
            assert!(
                (0.5..2.0).contains(&ratio),
                "{kind} joint {i}: ratio {ratio}"
            );
        }
        let _ = n;
    }
    let c = config(EstimatorKind::Fd);
    let sigma_q = c.sigma_q;
    let mut est = JointStateEstimator::new(c).expect("valid");
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let noise = Normal::new(0.0, sigma_q).expect("normal");
    let (mut s2, mut n, mut reported) = (0.0, 0, 0.0);
    for k in 0..50000 {
        let mut m = Measurement::zeros(7);
        for i in 0..7 {
            m.q_meas[i] = 0.5 * k as f64 * H + noise.sample(&mut rng);
        }
        let e = est.step(H, &m);
        if k > 10 {
            s2 += (e.qd[0] - 0.5).powi(2);
            n += 1;
            reported = e.qd_std[0];
        }
    }
    let actual = (s2 / n as f64).sqrt();
    assert!((reported - sigma_q * 2f64.sqrt() / H).abs() < 1e-9);
    assert!(
        (actual / reported - 1.0).abs() < 0.05,
        "FD: {actual} vs {reported}"
    );
}
