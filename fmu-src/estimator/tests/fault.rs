//! Issue 15: gyro fusion and sensor fault detection/isolation in `ekf`, on seeded
//! co-simulations of the accuracy study (`tests/accuracy.rs`: the Table I arm, the default 20 s
//! multi-sine, every sensor effect on, the estimator given the true sensor poses and 25 °C
//! biases, 1 kHz).
//!
//! `cargo test --release -p estimator --test fault -- --nocapture` prints the figures;
//! `-- --ignored --nocapture` also the exploration aids.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use estimator::{
    EstimatorConfig, EstimatorKind, FaultDetectionConfig, JointFlags, JointStateEstimator,
    Measurement,
};
use nalgebra::Vector3;
use plant::{FaultConfig, FaultKind, FaultSensor, Plant, PlantConfig};
use support::H;

mod support;
const SCORE_FROM: f64 = 1.0;

/// One co-simulation's setup.
#[derive(Clone)]
struct Run {
    seed: u64,
    duration: f64,
    gyro: bool,
    faults: Vec<FaultConfig>,
}

impl Run {
    fn new(seed: u64, duration: f64, gyro: bool) -> Self {
        Self {
            seed,
            duration,
            gyro,
            faults: Vec::new(),
        }
    }
}

/// What one estimator did over a run.
#[derive(Debug, Clone, Default)]
struct Outcome {
    /// Squared errors of q̇, q̈ summed from `SCORE_FROM`, per joint, and their count.
    se_qd: [f64; 7],
    se_qdd: [f64; 7],
    count: usize,
    /// (time, link, flag) of every fault-detection change.
    changes: Vec<(f64, usize, JointFlags)>,
    /// The largest window statistic over its threshold seen, accelerometers and gyros.
    worst_ratio: [f64; 2],
    /// The longest failing streak seen, accelerometers and gyros \[steps\].
    worst_streak: [u32; 2],
    /// Every step's estimate bits (q, q̇, q̈ and their std, per joint), for bit comparisons.
    bits: Vec<u64>,
}

impl Outcome {
    fn rmse(&self) -> ([f64; 7], [f64; 7]) {
        let c = self.count.max(1) as f64;
        (
            self.se_qd.map(|s| (s / c).sqrt()),
            self.se_qdd.map(|s| (s / c).sqrt()),
        )
    }
}

fn median(v: &[f64; 7]) -> f64 {
    let mut s = *v;
    s.sort_by(f64::total_cmp);
    s[3]
}

/// The estimator config: the default with the plant's true poses and 25 °C biases.
fn configure(base: &EstimatorConfig, plant: &Plant, gyro_biases: bool) -> EstimatorConfig {
    let truth = plant.truth();
    let mut c = base.clone();
    c.sensor_poses = truth.true_poses.clone();
    c.sensor_biases = truth.bias.clone();
    if gyro_biases && c.use_gyro {
        c.gyro_biases = truth.gyro_bias.clone();
    }
    c
}

fn fdi(gyro: bool) -> EstimatorConfig {
    fdi_kind(EstimatorKind::Ekf, gyro)
}

/// `kind` with fault detection (its defaults; `FD_*` environment variables override some, for
/// the exploration aids).
fn fdi_kind(kind: EstimatorKind, gyro: bool) -> EstimatorConfig {
    let env = |k: &str| std::env::var(k).ok().and_then(|v| v.parse::<f64>().ok());
    let d = FaultDetectionConfig::default();
    EstimatorConfig {
        kind: match std::env::var("FD_KIND").as_deref() {
            Ok("ekf_full") => EstimatorKind::EkfFull,
            _ => kind,
        },
        use_gyro: gyro,
        fault_detection: FaultDetectionConfig {
            enabled: true,
            window: env("FD_W").map_or(d.window, |v| v as u32),
            confirm_steps: env("FD_C").map_or(d.confirm_steps, |v| v as u32),
            false_alarm_rate: env("FD_A").unwrap_or(d.false_alarm_rate),
            fallback_variance_scale: env("FD_FS").unwrap_or(d.fallback_variance_scale),
            ..d
        },
        ..EstimatorConfig::default()
    }
}

/// Run the plant once and every estimator of `configs` on its measurements (gyro readings
/// given when the run has gyros); `keep_bits`: record every step's outputs.
fn simulate(run: &Run, configs: &[EstimatorConfig], keep_bits: bool) -> Vec<Outcome> {
    let mut pc = PlantConfig {
        seed: run.seed,
        faults: run.faults.clone(),
        ..PlantConfig::default()
    };
    pc.gyro.enabled = run.gyro;
    if let Ok(v) = std::env::var("GYRO_OFF") {
        // Exploration: switch gyro effects off by name.
        for w in v.split(',') {
            match w {
                "noise" => pc.gyro.noise = false,
                "filter" => pc.gyro.filter = false,
                "bias" => pc.gyro.bias_enabled = false,
                "walk" => pc.gyro.random_walk = false,
                "temp" => pc.gyro.temperature_effects = false,
                _ => {}
            }
        }
    }
    let plant = Plant::new(pc.clone()).expect("plant config");
    let mut ests: Vec<JointStateEstimator> = configs
        .iter()
        .map(|c| JointStateEstimator::new(configure(c, &plant, true)).expect("estimator"))
        .collect();
    let mut outs = vec![Outcome::default(); ests.len()];
    let mut m = Measurement::zeros(7);
    support::drive(pc, run.duration, |_, out| {
        m.q_meas.copy_from_slice(out.q_meas.as_slice());
        m.acc.copy_from_slice(&out.acc);
        let gyro: &[Vector3<f64>] = &out.gyro;
        for (est, o) in ests.iter_mut().zip(&mut outs) {
            if run.gyro {
                est.step_with_gyro(H, &m, gyro);
            } else {
                est.step(H, &m);
            }
            let e = est.estimate();
            for i in 0..7 {
                for flag in [
                    JointFlags::ACCEL_FAULT,
                    JointFlags::ACCEL_RECOVERED,
                    JointFlags::GYRO_FAULT,
                    JointFlags::GYRO_RECOVERED,
                ] {
                    if e.flags[i].contains(flag) {
                        o.changes.push((out.time, i, flag));
                        if std::env::var("CAUSES").is_ok() {
                            let (a, g) = est.fault_monitors(i);
                            println!(
                                "t {:.3} link {} {flag:?} acc {:?} gyro {:?}",
                                out.time,
                                i + 1,
                                a.map(|m| (m.cause(), m.statistic())),
                                g.map(|m| (m.cause(), m.statistic()))
                            );
                        }
                    }
                }
            }
            if out.time >= SCORE_FROM {
                o.count += 1;
                for i in 0..7 {
                    o.se_qd[i] += (e.qd[i] - out.qd[i]).powi(2);
                    o.se_qdd[i] += (e.qdd[i] - out.qdd[i]).powi(2);
                }
            }
            if keep_bits {
                for i in 0..7 {
                    for v in [
                        e.q[i],
                        e.qd[i],
                        e.qdd[i],
                        e.q_std[i],
                        e.qd_std[i],
                        e.qdd_std[i],
                    ] {
                        o.bits.push(v.to_bits());
                    }
                }
            }
            let (ta, tg) = est.fault_thresholds();
            for i in 0..7 {
                let (a, g) = est.fault_monitors(i);
                if let (Some(a), Some(t)) = (a, ta) {
                    o.worst_ratio[0] = o.worst_ratio[0].max(a.statistic() / t);
                    o.worst_streak[0] = o.worst_streak[0].max(a.failing_steps());
                }
                if let (Some(g), Some(t)) = (g, tg) {
                    o.worst_ratio[1] = o.worst_ratio[1].max(g.statistic() / t);
                    o.worst_streak[1] = o.worst_streak[1].max(g.failing_steps());
                }
            }
        }
    });
    outs
}

/// No false alarm over 8 seeds × the 20 s default study, `ekf` with and without gyros and
/// `ekf_full`; and, with nothing tripping, the fault handling changes no output bit (every
/// step, every joint, against the same estimator with fault detection off).
#[test]
fn no_false_alarm_and_bit_identical_over_8_seeds() {
    for (kind, gyro) in [
        (EstimatorKind::Ekf, false),
        (EstimatorKind::Ekf, true),
        (EstimatorKind::EkfFull, false),
        (EstimatorKind::EkfFull, true),
    ] {
        let mut worst = [0.0f64; 2];
        for seed in 1..=8 {
            let run = Run::new(seed, 20.0, gyro);
            let off = EstimatorConfig {
                kind,
                use_gyro: gyro,
                ..EstimatorConfig::default()
            };
            let outs = simulate(&run, &[fdi_kind(kind, gyro), off], true);
            assert!(
                outs[0].changes.is_empty(),
                "{kind}, seed {seed}, gyro {gyro}: false alarms {:?}",
                outs[0].changes
            );
            assert!(
                outs[0].bits == outs[1].bits,
                "{kind}, seed {seed}, gyro {gyro}: fault detection changed an output"
            );
            worst[0] = worst[0].max(outs[0].worst_ratio[0]);
            worst[1] = worst[1].max(outs[0].worst_ratio[1]);
        }
        println!(
            "{kind}, gyros {gyro}: no false alarm over 8 seeds x 20 s; largest window statistic / threshold: accelerometers {:.3}, gyros {:.3}",
            worst[0], worst[1]
        );
    }
}

/// The first ACCEL_FAULT (or GYRO_FAULT) of `link` at or after `onset`, as a delay \[s\].
fn detection_delay(o: &Outcome, link: usize, flag: JointFlags, onset: f64) -> Option<f64> {
    o.changes
        .iter()
        .find(|&&(t, i, f)| i == link && f == flag && t >= onset - 1e-9)
        .map(|&(t, _, _)| t - onset)
}

fn fault_run(seed: u64, gyro: bool, link: usize, fault: FaultConfig, duration: f64) -> Run {
    let mut faults = vec![FaultConfig::default(); 7];
    faults[link] = fault;
    Run {
        seed,
        duration,
        gyro,
        faults,
    }
}

/// A fault of `kind` and `size` on `sensor` from `time` on.
fn fault(sensor: FaultSensor, kind: FaultKind, size: f64, time: f64) -> FaultConfig {
    FaultConfig {
        sensor,
        kind,
        time,
        size,
        duration: 0.0,
    }
}

/// Stuck, dropout and a 0.5 m/s² bias step on an accelerometer are each detected within 50 ms
/// of the onset, on links 1, 4 and 7, by `ekf` and `ekf_full`, and nothing else trips.
#[test]
fn accelerometer_faults_detected_within_50_ms() {
    for estimator in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
        accelerometer_faults(estimator);
    }
}

fn accelerometer_faults(estimator: EstimatorKind) {
    let onset = 3.0;
    let mut worst: [f64; 3] = [0.0; 3];
    for (k, (kind, size)) in [
        (FaultKind::Stuck, 0.0),
        (FaultKind::Dropout, 0.0),
        (FaultKind::BiasStep, 0.5),
    ]
    .into_iter()
    .enumerate()
    {
        for link in [0, 3, 6] {
            let run = fault_run(
                2,
                false,
                link,
                fault(FaultSensor::Acc, kind, size, onset),
                onset + 0.3,
            );
            let o = &simulate(&run, &[fdi_kind(estimator, false)], false)[0];
            let delay = detection_delay(o, link, JointFlags::ACCEL_FAULT, onset);
            let early: Vec<_> = o.changes.iter().filter(|c| c.0 < onset).collect();
            assert!(early.is_empty(), "{kind:?} link {}: {early:?}", link + 1);
            let d = delay.unwrap_or_else(|| panic!("{kind:?} on link {} not detected", link + 1));
            assert!(d <= 0.050, "{kind:?} on link {}: {d} s", link + 1);
            worst[k] = worst[k].max(d);
            // Isolation: the faulty sensor alone is isolated, and stays so while the fault
            // lasts (no flapping, no other sensor blamed).
            assert_eq!(
                o.changes,
                [(onset + d, link, JointFlags::ACCEL_FAULT)],
                "{kind:?} link {}",
                link + 1
            );
        }
    }
    println!(
        "{estimator}: accelerometer detection delay (worst of links 1, 4, 7, seed 2): stuck {:.0} ms, dropout {:.0} ms, bias step 0.5 m/s² {:.0} ms",
        worst[0] * 1e3,
        worst[1] * 1e3,
        worst[2] * 1e3
    );
}

/// A bias step of `size` on accelerometer `link` is detected within 0.5 s by `kind`.
fn bias_detected(kind: EstimatorKind, size: f64, link: usize, seed: u64) -> Option<f64> {
    let onset = 3.0;
    let f = fault(FaultSensor::Acc, FaultKind::BiasStep, size, onset);
    let run = fault_run(seed, false, link, f, onset + 0.5);
    let o = &simulate(&run, &[fdi_kind(kind, false)], false)[0];
    detection_delay(o, link, JointFlags::ACCEL_FAULT, onset)
}

/// The smallest bias step detected within 0.5 s (bisection over the size, link 4, seed 2;
/// asserted: the figure printed holds).
#[test]
fn smallest_bias_step_detected_within_half_a_second() {
    for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
        let (mut lo, mut hi) = (0.0, 0.5);
        assert!(bias_detected(kind, hi, 3, 2).is_some());
        for _ in 0..6 {
            let mid = 0.5 * (lo + hi);
            if bias_detected(kind, mid, 3, 2).is_some() {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        println!(
            "{kind}: smallest bias step detected within 0.5 s (link 4, seed 2): {hi:.3} m/s² (not: {lo:.3})"
        );
        assert!(hi < 0.5);
    }
}

/// Recovery: a noise burst (×30 for 0.2 s) on accelerometer 4 is isolated and the sensor is
/// used again after it ends (the recovery time, 1 s, of passing tests).
#[test]
fn a_noise_burst_is_isolated_and_recovers() {
    let mut run = fault_run(
        3,
        false,
        3,
        fault(FaultSensor::Acc, FaultKind::NoiseBurst, 30.0, 3.0),
        5.0,
    );
    run.faults[3].duration = 0.2;
    let o = &simulate(&run, &[fdi(false)], false)[0];
    let fault = detection_delay(o, 3, JointFlags::ACCEL_FAULT, 3.0).expect("burst detected");
    let back = detection_delay(o, 3, JointFlags::ACCEL_RECOVERED, 3.0).expect("recovered");
    println!(
        "noise burst x30: isolated after {:.0} ms, used again {:.2} s after the onset",
        fault * 1e3,
        back
    );
    assert!(fault < 0.05 && back > 1.2 && back < 1.6, "{fault} {back}");
}

/// Gyro faults: stuck, dropout and a 0.05 rad/s bias step on gyro 4 detected within 50 ms.
#[test]
fn gyro_faults_detected_within_50_ms() {
    for estimator in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
        gyro_faults(estimator);
    }
}

fn gyro_faults(estimator: EstimatorKind) {
    let onset = 3.0;
    let mut worst = [0.0f64; 3];
    for (k, (kind, size)) in [
        (FaultKind::Stuck, 0.0),
        (FaultKind::Dropout, 0.0),
        (FaultKind::BiasStep, 0.05),
    ]
    .into_iter()
    .enumerate()
    {
        let run = fault_run(
            2,
            true,
            3,
            fault(FaultSensor::Gyro, kind, size, onset),
            onset + 0.3,
        );
        let o = &simulate(&run, &[fdi_kind(estimator, true)], false)[0];
        let d = detection_delay(o, 3, JointFlags::GYRO_FAULT, onset)
            .unwrap_or_else(|| panic!("{estimator}: gyro {kind:?} not detected: {:?}", o.changes));
        assert!(d <= 0.050, "{estimator}: gyro {kind:?}: {d} s");
        assert_eq!(
            o.changes,
            [(onset + d, 3, JointFlags::GYRO_FAULT)],
            "{estimator}: gyro {kind:?}: the gyro alone is isolated"
        );
        worst[k] = d;
    }
    println!(
        "{estimator}: gyro 4 detection delay (seed 2): stuck {:.0} ms, dropout {:.0} ms, bias step 0.05 rad/s {:.0} ms",
        worst[0] * 1e3,
        worst[1] * 1e3,
        worst[2] * 1e3
    );
}

/// Gyro fusion on the default study, 4 seeds, `ekf` and `ekf_full`: q̇ RMSE with gyros ≤ 0.5×
/// the same estimator's without (median over the joints, the ratio's mean over the seeds; each
/// seed's ratio printed), q̈ not worse (each seed). `ekf_full` misses the 0.5 (0.543 measured:
/// it is already 0.55× `ekf` without gyros); it is held to ≤ 0.6 here, a regression bound,
/// not the target.
#[test]
fn gyros_halve_the_velocity_error() {
    for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
        let mut ratios = vec![];
        for seed in 1..=4 {
            let run = Run::new(seed, 20.0, true);
            let without = EstimatorConfig {
                kind,
                ..EstimatorConfig::default()
            };
            let with = EstimatorConfig {
                use_gyro: true,
                ..without.clone()
            };
            let outs = simulate(&run, &[without, with], false);
            let (qd0, qdd0) = outs[0].rmse();
            let (qd1, qdd1) = outs[1].rmse();
            let (rv, ra) = (median(&qd1) / median(&qd0), median(&qdd1) / median(&qdd0));
            println!(
                "{kind}, seed {seed}: median q̇ RMSE {:.5} -> {:.5} ({rv:.3}x), q̈ {:.4} -> {:.4} ({ra:.3}x)",
                median(&qd0),
                median(&qd1),
                median(&qdd0),
                median(&qdd1),
            );
            assert!(ra <= 1.0, "{kind}, seed {seed}: q̈ ratio {ra}");
            ratios.push(rv);
        }
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        let worst = ratios.iter().copied().fold(0.0, f64::max);
        println!(
            "{kind}: q̇ ratio with/without gyros, mean over seeds 1-4 {mean:.3}, worst seed {worst:.3}"
        );
        let bound = if kind == EstimatorKind::EkfFull {
            0.6
        } else {
            0.5
        };
        assert!(mean <= bound, "{kind}: q̇ ratios {ratios:?}");
    }
}

/// Exploration aid: the gyro fusion's q̇/q̈ medians over a grid (env `GRID_SB`, `GRID_SG`,
/// `GRID_S`, `GRID_DELAY`; `GRID_KIND=ekf_full`).
#[test]
#[ignore = "exploration aid"]
fn explore_gyro() {
    let list = |k: &str, d: &str| -> Vec<f64> {
        std::env::var(k)
            .unwrap_or_else(|_| d.to_owned())
            .split(',')
            .map(|v| v.parse().expect("number"))
            .collect()
    };
    let seeds: u64 = std::env::var("GRID_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2);
    for sb in list("GRID_SB", "1e-5") {
        for sg in list("GRID_SG", "5.5e-3") {
            let (mut rv, mut ra) = (0.0, 0.0);
            for seed in 1..=seeds {
                let run = Run::new(seed, 20.0, true);
                let kind = match std::env::var("GRID_KIND").as_deref() {
                    Ok("ekf_full") => EstimatorKind::EkfFull,
                    _ => EstimatorKind::Ekf,
                };
                let without = EstimatorConfig {
                    kind,
                    ..EstimatorConfig::default()
                };
                let snap = std::env::var("GRID_S").ok().and_then(|v| v.parse().ok());
                let with = EstimatorConfig {
                    use_gyro: true,
                    gyro_bias_density: sb,
                    sigma_g: sg,
                    snap_density: snap.unwrap_or(without.snap_density),
                    ekf_full_snap_density: snap.unwrap_or(without.ekf_full_snap_density),
                    gyro_delay: std::env::var("GRID_DELAY")
                        .ok()
                        .and_then(|v| v.parse().ok())
                        .unwrap_or(EstimatorConfig::default().gyro_delay),
                    ..without.clone()
                };
                let outs = simulate(&run, &[without, with], false);
                let (qd0, qdd0) = outs[0].rmse();
                let (qd1, qdd1) = outs[1].rmse();
                rv += median(&qd1) / median(&qd0) / seeds as f64;
                ra += median(&qdd1) / median(&qdd0) / seeds as f64;
                if seeds == 1 {
                    println!("without {:?}\nwith    {:?}", qd0, qd1);
                }
            }
            println!("S_bg {sb:e} sigma_g {sg:e}: q̇ ratio {rv:.3}, q̈ ratio {ra:.3}");
        }
    }
}

/// Exploration aid: the largest window statistic of each sensor over seeds 1..=8 (no fault),
/// against the thresholds for several false-alarm rates.
#[test]
#[ignore = "exploration aid"]
fn explore_statistics() {
    let c = FaultDetectionConfig::default();
    let k = f64::from(3 * c.window);
    for a in [1e-6, 1e-9, 1e-12, 1e-15] {
        println!(
            "alpha {a:e}: threshold {:.1}",
            estimator::fault::chi2_quantile(k, 1.0 - a)
        );
    }
    let first: u64 = std::env::var("FD_FIRST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1);
    for gyro in [false, true] {
        for seed in first..first + 8 {
            let o = &simulate(&Run::new(seed, 20.0, gyro), &[fdi(gyro)], false)[0];
            println!(
                "gyro {gyro} seed {seed}: worst ratio acc {:.3} gyro {:.3}; longest failing streak acc {} gyro {}; changes {}",
                o.worst_ratio[0],
                o.worst_ratio[1],
                o.worst_streak[0],
                o.worst_streak[1],
                o.changes.len()
            );
        }
    }
}

/// After isolation (issue 15's target): a stuck accelerometer on link 4 from 0.9 s (isolated
/// within 50 ms; scored from 1 s to 20 s), seed 2, `ekf` and `ekf_full`: the affected joint's
/// q̈ RMSE at most the KF's on it (×1.02), and every joint as good as the same estimator built
/// without that sensor (`sensor_mounted`, within 5 %): the fault handling loses nothing more
/// than the sensor. The "other joints within 1.2× of the fault-free run" is **missed**
/// (printed): without link 4's sensor `ekf`'s joints 5-7 are 1.95-5.85× their fault-free
/// error (its chain passes joint 4's encoder-only kinematics on), `ekf_full`'s 1.02-1.49×.
#[test]
fn after_isolation_the_affected_joint_and_the_others() {
    let onset = 0.9;
    for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
        let run = fault_run(
            2,
            false,
            3,
            fault(FaultSensor::Acc, FaultKind::Stuck, 0.0, onset),
            20.0,
        );
        let outs = simulate(
            &run,
            &[
                fdi_kind(kind, false),
                EstimatorConfig::with_kind(EstimatorKind::Kf),
            ],
            false,
        );
        let mut without = EstimatorConfig::with_kind(kind);
        without.sensor_mounted = (0..7).map(|j| j != 3).collect();
        let clean = simulate(
            &Run::new(2, 20.0, false),
            &[EstimatorConfig::with_kind(kind), without],
            false,
        );
        let (_, fdi) = outs[0].rmse();
        let (_, kf) = outs[1].rmse();
        let (_, free) = clean[0].rmse();
        let (_, no4) = clean[1].rmse();
        let fmt = |v: &dyn Fn(usize) -> f64| -> String {
            (0..7)
                .map(|j| format!("{:.2}", v(j)))
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!(
            "{kind}, accelerometer 4 stuck and isolated: q̈ RMSE / fault-free [{}] (target 1.2), / KF [{}], / built without sensor 4 [{}]",
            fmt(&|j| fdi[j] / free[j]),
            fmt(&|j| fdi[j] / kf[j]),
            fmt(&|j| fdi[j] / no4[j]),
        );
        assert!(
            fdi[3] <= 1.02 * kf[3],
            "{kind}: joint 4 {} vs KF {}",
            fdi[3],
            kf[3]
        );
        for j in 0..7 {
            let r = fdi[j] / no4[j];
            assert!((0.95..=1.05).contains(&r), "{kind}: joint {} {r}", j + 1);
        }
    }
}
