//! Issue 13, item 2: are the standard deviations honest? Per joint, the actual RMSE of q̇ and
//! q̈ over the RMS of the claimed σ (`qd_std`, `qdd_std`), for `ekf` and `ekf_full`, on the
//! seeded studies of `tests/support` (Table I and the Panda, seeds 1–4, true sensor poses and
//! 25 °C biases, 1 kHz, 15 s, scored from 1 s). Target: every ratio within [0.75, 1.33].
//!
//! `cargo test --release -p estimator --test consistency -- --nocapture` prints the figures.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod support;

use estimator::{EstimatorConfig, EstimatorKind, JointStateEstimator, Measurement};
use kinematics::RobotPreset;
use support::{H, Study};

const SCORE_FROM: f64 = 1.0;
const DURATION: f64 = 15.0;

/// Per joint: summed squared errors and claimed variances of q̇ (0) and q̈ (1).
#[derive(Debug, Clone, Default)]
struct Sums {
    se: [[f64; 7]; 2],
    var: [[f64; 7]; 2],
    count: usize,
    /// Every step's estimates (bits), to compare runs.
    bits: Vec<u64>,
}

impl Sums {
    /// RMSE / RMS σ per joint of q̇ (0) or q̈ (1).
    fn ratio(&self, which: usize) -> [f64; 7] {
        std::array::from_fn(|i| (self.se[which][i] / self.var[which][i]).sqrt())
    }
    fn rmse(&self, which: usize) -> [f64; 7] {
        std::array::from_fn(|i| (self.se[which][i] / self.count.max(1) as f64).sqrt())
    }
}

fn simulate(study: &Study, configs: &[EstimatorConfig]) -> Vec<Sums> {
    let mut ests: Vec<JointStateEstimator> = configs
        .iter()
        .map(|c| JointStateEstimator::new(c.clone()).expect("estimator"))
        .collect();
    let mut sums = vec![Sums::default(); configs.len()];
    study.drive(DURATION, |k, out| {
        let m = Measurement {
            q_meas: out.q_meas.as_slice().to_vec(),
            acc: out.acc.clone(),
        };
        let score = (k + 1) as f64 * H >= SCORE_FROM;
        for (e, s) in ests.iter_mut().zip(sums.iter_mut()) {
            let est = e.step(H, &m);
            for i in 0..7 {
                s.bits
                    .extend([est.q[i], est.qd[i], est.qdd[i]].map(f64::to_bits));
            }
            if !score {
                continue;
            }
            for i in 0..7 {
                s.se[0][i] += (est.qd[i] - out.qd[i]).powi(2);
                s.se[1][i] += (est.qdd[i] - out.qdd[i]).powi(2);
                s.var[0][i] += est.qd_std[i].powi(2);
                s.var[1][i] += est.qdd_std[i].powi(2);
            }
            s.count += 1;
        }
    });
    sums
}

fn fmt(v: &[f64; 7]) -> String {
    v.iter()
        .map(|x| format!("{x:5.2}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The number in the environment variable `name`, else `default` (the tests' knobs).
fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// The ratio range of issue 13's target.
const HONEST: std::ops::RangeInclusive<f64> = 0.75..=1.33;

/// `adaptive_std` (smoother lag 50 ms, window 2 s; `CONS_SLAG`, `CONS_WINDOW` \[s\] change
/// them for METHOD.md §14.1's alternatives) against the filters' own σ, on the eight
/// studies: prints RMSE / RMS σ per joint of q̇ and q̈ for `ekf` and `ekf_full`, each without
/// and with it, and how many of the 28 ratios per study lie in [0.75, 1.33]. Asserted: with
/// `adaptive_std` the estimates are bit-identical to those without, and across all studies
/// more ratios lie in the range than without, the worst ratio's distance from 1 (in log) is
/// smaller than without.
#[test]
fn adaptive_std_makes_the_standard_deviations_honest() {
    let (mut inside, mut worst) = ([0usize; 2], [0.0f64; 2]);
    let mut total = 0usize;
    for robot in [RobotPreset::TableOne, RobotPreset::Panda] {
        for seed in 1..=4 {
            let study = Study::new(robot, seed);
            let mut configs = Vec::new();
            for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
                let base = EstimatorConfig {
                    smoother_lag: env_or("CONS_SLAG", 0.05),
                    ..study.estimator(kind)
                };
                configs.push(base.clone());
                configs.push(EstimatorConfig {
                    adaptive_std: true,
                    adaptive_std_window: env_or("CONS_WINDOW", 2.0),
                    ..base
                });
            }
            let s = simulate(&study, &configs);
            for (c, pair) in s.chunks(2).enumerate() {
                let name = ["ekf", "ekf_full"][c];
                assert_eq!(
                    pair[0].bits, pair[1].bits,
                    "{robot} {seed} {name}: adaptive_std changed an estimate"
                );
                for (a, sums) in pair.iter().enumerate() {
                    let r = [sums.ratio(0), sums.ratio(1)];
                    println!(
                        "{robot:<9} {seed} {name:<8} {:<12} q̇ {} | q̈ {}",
                        ["filter σ", "adaptive_std"][a],
                        fmt(&r[0]),
                        fmt(&r[1])
                    );
                    for (w, v) in r
                        .iter()
                        .enumerate()
                        .flat_map(|(w, r)| r.iter().map(move |v| (w, v)))
                    {
                        if a == 1 && !HONEST.contains(v) {
                            println!(
                                "    outside: {robot} {seed} {name} {} {v:.2}",
                                ["q̇", "q̈"][w]
                            );
                        }
                        inside[a] += usize::from(HONEST.contains(v));
                        worst[a] = worst[a].max(v.ln().abs());
                    }
                }
                total += 14;
            }
        }
    }
    println!(
        "ratios in [0.75, 1.33]: filter σ {}/{total}, adaptive_std {}/{total}; worst ratio \
         e^±{:.2} / e^±{:.2}",
        inside[0], inside[1], worst[0], worst[1]
    );
    assert!(
        inside[1] > inside[0] && worst[1] < worst[0],
        "{inside:?} {worst:?}"
    );
}

/// Diagnostic: prints the ratios; `CONS_RIGID=1` makes the joints stiff (3e5 Nm/rad),
/// `CONS_OFF=acc_filter,acc_temp,acc_sat,enc_filter,enc_quant,enc_noise,acc_noise,temp` turns
/// those plant effects off.
#[test]
#[ignore = "diagnostic, prints a table"]
fn diagnose_consistency() {
    for robot in [RobotPreset::TableOne, RobotPreset::Panda] {
        for seed in 1..=4 {
            let mut study = Study::new(robot, seed);
            if std::env::var("CONS_RIGID").is_ok() {
                study
                    .plant
                    .joint
                    .stiffness
                    .iter_mut()
                    .for_each(|k| *k = 3e5);
            }
            let off = std::env::var("CONS_OFF").unwrap_or_default();
            for what in off.split(',').filter(|w| !w.is_empty()) {
                let (a, e) = (&mut study.plant.accelerometer, &mut study.plant.encoder);
                match what {
                    "acc_filter" => a.filter = false,
                    "acc_temp" => a.temperature_effects = false,
                    "acc_sat" => a.saturation = false,
                    "enc_filter" => e.filter = false,
                    "enc_quant" => e.quantization = false,
                    "enc_noise" => e.noise = false,
                    "acc_noise" => a.noise = false,
                    "temp" => study.plant.temperature.varying = false,
                    other => panic!("CONS_OFF: unknown {other}"),
                }
            }
            let configs = [
                EstimatorKind::Ekf,
                EstimatorKind::EkfFull,
                EstimatorKind::Kf,
            ]
            .map(|k| study.estimator(k));
            let s = simulate(&study, &configs);
            for (name, s) in ["ekf", "ekf_full", "kf"].iter().zip(&s) {
                println!(
                    "{robot:<8} {seed} {name:<8} q̇ {} | q̈ {} | q̈ rmse {}",
                    fmt(&s.ratio(0)),
                    fmt(&s.ratio(1)),
                    fmt(&s.rmse(1))
                );
            }
        }
    }
}

/// Experiment: does the fixed-lag smoother's correction reveal the over-confidence? Per joint,
/// `α² = Σ (x_f(t−L) − x_s(t−L))² / Σ (σ_f²(t−L) − σ_s²(t−L))` (1 if the model is right)
/// printed next to the actual RMSE / RMS σ. `CONS_LAG` the lag in steps (default 50).
#[test]
#[ignore = "diagnostic, prints a table"]
fn diagnose_smoother_residuals() {
    let lag: usize = env_or("CONS_LAG", 50);
    for robot in [RobotPreset::TableOne, RobotPreset::Panda] {
        for seed in 1..=4 {
            let study = Study::new(robot, seed);
            for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
                let mut est = JointStateEstimator::new(EstimatorConfig {
                    smoother_lag: lag as f64 * H,
                    ..study.estimator(kind)
                })
                .expect("estimator");
                let mut hist: Vec<[[f64; 7]; 4]> = Vec::new();
                let (mut se, mut var, mut d, mut v) =
                    ([[0.0; 7]; 2], [[0.0; 7]; 2], [[0.0; 7]; 2], [[0.0; 7]; 2]);
                study.drive(DURATION, |k, out| {
                    let m = Measurement {
                        q_meas: out.q_meas.as_slice().to_vec(),
                        acc: out.acc.clone(),
                    };
                    let e = est.step(H, &m);
                    hist.push([
                        std::array::from_fn(|i| e.qd[i]),
                        std::array::from_fn(|i| e.qdd[i]),
                        std::array::from_fn(|i| e.qd_std[i]),
                        std::array::from_fn(|i| e.qdd_std[i]),
                    ]);
                    if (k + 1) as f64 * H < SCORE_FROM || k < lag {
                        return;
                    }
                    let f = &hist[k - lag];
                    let s = &e.smoothed;
                    for i in 0..7 {
                        se[0][i] += (e.qd[i] - out.qd[i]).powi(2);
                        se[1][i] += (e.qdd[i] - out.qdd[i]).powi(2);
                        var[0][i] += e.qd_std[i].powi(2);
                        var[1][i] += e.qdd_std[i].powi(2);
                        d[0][i] += (f[0][i] - s.qd[i]).powi(2);
                        d[1][i] += (f[1][i] - s.qdd[i]).powi(2);
                        v[0][i] += f[2][i].powi(2) - s.qd_std[i].powi(2);
                        v[1][i] += f[3][i].powi(2) - s.qdd_std[i].powi(2);
                    }
                });
                let r = |a: &[[f64; 7]; 2], b: &[[f64; 7]; 2], w: usize| -> [f64; 7] {
                    std::array::from_fn(|i| (a[w][i] / b[w][i]).sqrt())
                };
                println!(
                    "{robot:<8} {seed} {kind:?} q̈ actual {} | α {}",
                    fmt(&r(&se, &var, 1)),
                    fmt(&r(&d, &v, 1))
                );
                println!(
                    "{:<10} {:<7} q̇ actual {} | α {}",
                    "",
                    "",
                    fmt(&r(&se, &var, 0)),
                    fmt(&r(&d, &v, 0))
                );
            }
        }
    }
}

/// `adaptive_std` needs the fixed-lag smoother online: refused without it, naming the field.
#[test]
fn adaptive_std_without_a_lag_is_refused() {
    let c = EstimatorConfig {
        adaptive_std: true,
        ..EstimatorConfig::default()
    };
    let e = JointStateEstimator::new(c.clone()).expect_err("refused");
    assert!(
        e.to_string().contains("adaptive_std needs smoother_lag"),
        "{e}"
    );
    let e = JointStateEstimator::new(EstimatorConfig {
        smoother_lag: 0.05,
        adaptive_std_window: 0.0,
        ..c
    })
    .expect_err("refused");
    assert!(e.to_string().contains("adaptive_std_window"), "{e}");
}

/// Offline (`estimate_and_smooth`, the RTS over the record): `adaptive_std` scales the
/// filtered and smoothed σ by the whole record's corrections. On Table I seed 4 and the Panda
/// seed 1 (15 s), for `ekf` and `ekf_full`: the estimates are the same bits, and more of the
/// 28 ratios (filtered and smoothed q̇, q̈) lie in [0.75, 1.33] than without.
#[test]
fn adaptive_std_offline_over_the_record() {
    for (robot, seed) in [(RobotPreset::TableOne, 4), (RobotPreset::Panda, 1)] {
        let study = Study::new(robot, seed);
        let mut steps = Vec::new();
        let mut truth = Vec::new();
        study.drive(DURATION, |_, out| {
            steps.push((
                H,
                Measurement {
                    q_meas: out.q_meas.as_slice().to_vec(),
                    acc: out.acc.clone(),
                },
            ));
            truth.push((out.qd.as_slice().to_vec(), out.qdd.as_slice().to_vec()));
        });
        for kind in [EstimatorKind::Ekf, EstimatorKind::EkfFull] {
            let mut inside = [0usize; 2];
            let mut bits = [Vec::new(), Vec::new()];
            for (a, adaptive) in [false, true].into_iter().enumerate() {
                let c = EstimatorConfig {
                    adaptive_std: adaptive,
                    ..study.estimator(kind)
                };
                // [filtered, smoothed] × [q̇, q̈]: (Σ e², Σ σ²) per joint.
                let mut sums = [[[(0.0f64, 0.0f64); 7]; 2]; 2];
                JointStateEstimator::estimate_and_smooth(c, &steps, |k, f, s| {
                    bits[a].extend((0..7).flat_map(|i| [f.qdd[i], s.qdd[i]].map(f64::to_bits)));
                    if (k + 1) as f64 * H < SCORE_FROM {
                        return;
                    }
                    let (qd, qdd) = &truth[k];
                    for i in 0..7 {
                        let rows = [
                            [
                                (f.qd[i] - qd[i], f.qd_std[i]),
                                (f.qdd[i] - qdd[i], f.qdd_std[i]),
                            ],
                            [
                                (s.qd[i] - qd[i], s.qd_std[i]),
                                (s.qdd[i] - qdd[i], s.qdd_std[i]),
                            ],
                        ];
                        for (w, row) in rows.iter().enumerate() {
                            for (d, (e, sd)) in row.iter().enumerate() {
                                sums[w][d][i].0 += e * e;
                                sums[w][d][i].1 += sd * sd;
                            }
                        }
                    }
                })
                .expect("estimate");
                for (w, which) in ["filtered", "smoothed"].iter().enumerate() {
                    let r: Vec<[f64; 7]> = (0..2)
                        .map(|d| {
                            std::array::from_fn(|i| (sums[w][d][i].0 / sums[w][d][i].1).sqrt())
                        })
                        .collect();
                    println!(
                        "{robot:<9} {seed} {kind:?} {which} adaptive_std={adaptive}: q̇ {} | q̈ {}",
                        fmt(&r[0]),
                        fmt(&r[1])
                    );
                    inside[a] += r.iter().flatten().filter(|v| HONEST.contains(v)).count();
                }
            }
            assert_eq!(bits[0], bits[1], "{robot} {kind:?}: the estimates changed");
            println!("  in range: {} without, {} with", inside[0], inside[1]);
            assert!(inside[1] > inside[0], "{robot} {kind:?}: {inside:?}");
        }
    }
}

/// A filter whose model is right keeps its σ: seven joints driven by exactly the `kf`'s
/// constant-jerk model (white snap of density `kf_snap_density`, the encoder row with its lag,
/// noise `σ_q`; seeded), 30 s at 1 kHz, `kf` with a 50 ms smoother. The filter's own σ is
/// honest there (RMSE / σ within [0.85, 1.15] for q̇ and q̈), and `adaptive_std`'s scale at the
/// end stays within [0.85, 1.15] on every joint.
#[test]
fn adaptive_std_leaves_a_right_model_alone() {
    use nalgebra::{Cholesky, SVector};
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let base = EstimatorConfig {
        smoother_lag: 0.05,
        ..EstimatorConfig::with_kind(EstimatorKind::Kf)
    };
    let f = estimator::discrete::transition::<4>(H);
    let q = estimator::discrete::process_noise::<4>(H, base.kf_snap_density);
    let l = Cholesky::new(q).expect("Q positive definite").l();
    let tau = base.encoder_lag;
    let enc = SVector::<f64, 4>::new(1.0, -tau, tau * tau, -tau * tau * tau);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(13);
    let mut x = [SVector::<f64, 4>::zeros(); 7];
    let mut plain = JointStateEstimator::new(base.clone()).expect("kf");
    let mut adaptive = JointStateEstimator::new(EstimatorConfig {
        adaptive_std: true,
        ..base.clone()
    })
    .expect("kf adaptive");
    let mut m = Measurement::zeros(7);
    let (mut se, mut var) = ([[0.0; 7]; 2], [[0.0; 7]; 2]);
    let mut last = (Vec::new(), Vec::new());
    for k in 0..30_000 {
        for i in 0..7 {
            let w = SVector::<f64, 4>::from_fn(|_, _| StandardNormal.sample(&mut rng));
            x[i] = f * x[i] + l * w;
            let v: f64 = StandardNormal.sample(&mut rng);
            m.q_meas[i] = enc.dot(&x[i]) + base.sigma_q * v;
        }
        let e = plain.step(H, &m).clone();
        let a = adaptive.step(H, &m);
        if k >= 2000 {
            for i in 0..7 {
                se[0][i] += (e.qd[i] - x[i][1]).powi(2);
                se[1][i] += (e.qdd[i] - x[i][2]).powi(2);
                var[0][i] += e.qd_std[i].powi(2);
                var[1][i] += e.qdd_std[i].powi(2);
            }
        }
        last = (
            (0..7).map(|i| a.qd_std[i] / e.qd_std[i]).collect(),
            (0..7).map(|i| a.qdd_std[i] / e.qdd_std[i]).collect(),
        );
    }
    let honest: [[f64; 7]; 2] =
        std::array::from_fn(|w| std::array::from_fn(|i| (se[w][i] / var[w][i]).sqrt()));
    println!("kf RMSE / σ: q̇ {} | q̈ {}", fmt(&honest[0]), fmt(&honest[1]));
    println!("adaptive_std scale: q̇ {:.3?} | q̈ {:.3?}", last.0, last.1);
    for v in honest.iter().flatten() {
        assert!((0.85..=1.15).contains(v), "the right model's σ: {honest:?}");
    }
    for v in last.0.iter().chain(&last.1) {
        assert!((0.85..=1.15).contains(v), "scale {last:?}");
    }
}
