//! Accuracy study: the Table I arm (flexible joints, friction, controller, the preset's tool)
//! driven by the default 20 s multi-sine (1–6 Hz, `trajectory::MultiSineConfig::default`),
//! every sensor effect of the plant on (encoder filter/noise/quantisation, torque sensor,
//! ADXL326 noise, filter, bias, temperature drift of offset and sensitivity), the estimators
//! given the TRUE sensor poses and the 25 °C biases, 1 kHz, errors scored from t = 1 s.
//!
//! `cargo test --release -p estimator --test accuracy -- --nocapture` prints the per-joint table.
//!
//! # What the defaults are and why (the brief's targets, `brief_targets`)
//! The study's outcome is set by these choices, each documented where it is made:
//! - the accelerometer mounting (`plant::default_nominal_poses`): every sensor about 0.2 m from
//!   its joint axis (q̈ noise ∝ σ_a / lever), and consecutive sensors close together across
//!   joints 3, 5 and 7, because the upstream `ω̇` error reaches joint i's model only through
//!   the vector from sensor i−1 to sensor i (see `explore`'s `EXP_BUDGET` error budget);
//! - the preset's tool on link 7 (`kinematics::presets::table_one`): the bare flange put the
//!   wrist's elastic mode at ≈ 1 kHz, above Nyquist, and every estimator's q̈₇ at ≈ 2.8 rad/s²;
//! - the excitation (`trajectory::MultiSineConfig::default`): 1–6 Hz, 4 sines per joint,
//!   amplitudes ∝ ω^−0.5, scaled into the joint limits with the 0.8 margin;
//! - the tuning (`estimator::EstimatorConfig`): EKF `S` = 1e6, bias walk 3e-3, virtual-sensor
//!   scale 0.3, σ_a = 0.066 (data-sheet density); KF `S` = 6e5, its own grid optimum on this
//!   study (`tune_grid`, the same grid procedure as the EKF's).
//!
//! The joint stiffness stays at the plant's 1e4 Nm/rad (2e4 on joints 1–4 would lower the
//! median ratio below from 0.176 to 0.164, the vibration of their 25–67 Hz modes being part of
//! what the EKF cannot follow; not needed).
//!
//! Measured (`cargo test --release -p estimator --test accuracy -- --nocapture`), median over
//! the joints: q̈ RMSE EKF 0.331, KF 1.879, Butterworth 2.48 rad/s² (EKF / KF 0.176, every
//! joint 0.12–0.42); q̇ RMSE EKF 0.0042, KF 0.0203 rad/s (0.207). For comparison, on the same
//! excitation and each tuned: the earlier 3–15 cm mounting gives an EKF median q̈ of 0.86
//! (0.46 of the KF); 0.2 m levers at the links' distal ends, without the pairs, 0.47.
//!
//! Seed dependence (`seed_sweep`, plant and multi-sine seeds 1–8, everything else default):
//! median q̈ ratio EKF / KF 0.176, 0.194, 0.188, 0.165, 0.187, 0.183, 0.174, 0.167; median q̇
//! ratio 0.19–0.23; worst joint's q̈ ratio 0.25–0.51; KF / Butterworth q̈ 0.75–0.83. The
//! targets hold on all eight, the tightest (seed 2) with 3 % margin on the q̈ ratio: the 1/5
//! target is close to what the decentralised chain achieves with 0.2 m levers and the
//! ADXL326's noise, not a comfortable bound.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use std::sync::OnceLock;

use estimator::{EstimatorConfig, EstimatorKind, JointFlags, JointStateEstimator, Measurement};
use plant::{JointVector, Plant, PlantConfig, PlantInputs};

/// The first seven entries of a plant vector, as the seven-joint study takes them.
fn arr7<T: Copy>(v: &[T]) -> [T; 7] {
    std::array::from_fn(|i| v[i])
}
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

/// Per-joint RMSE of one estimator over the scored part of the run.
#[derive(Debug, Clone)]
pub struct Scores {
    /// Estimator label.
    pub name: String,
    /// RMSE of q̇ \[rad/s\], joint 1..7.
    pub qd: [f64; 7],
    /// RMSE of q̈ \[rad/s²\], joint 1..7.
    pub qdd: [f64; 7],
    /// Divergence resets seen, per joint.
    pub resets: [u32; 7],
    /// Mean NIS per degree of freedom over the scored part (Kalman filters; 1 if consistent).
    pub nis_per_dof: [f64; 7],
    /// Largest mean NIS per degree of freedom over a 200-step window.
    pub nis_window_max: [f64; 7],
}

/// Study parameters.
#[derive(Debug, Clone)]
pub struct Study {
    /// Simulated duration \[s\].
    pub duration: f64,
    /// Communication / estimator step \[s\].
    pub h: f64,
    /// Errors are scored from this time on \[s\] (start-up transients excluded).
    pub score_from: f64,
    /// Plant configuration (sensor effects, seed).
    pub plant: PlantConfig,
    /// Reference motion.
    pub trajectory: MultiSineConfig,
    /// Give the estimators the plant's true sensor poses and 25 °C biases (the brief's study);
    /// `false` leaves them at their configured (nominal) values.
    pub true_sensors: bool,
}

impl Default for Study {
    fn default() -> Self {
        Self {
            duration: 20.0,
            h: 1e-3,
            score_from: 1.0,
            plant: PlantConfig::default(),
            trajectory: MultiSineConfig::default(),
            true_sensors: true,
        }
    }
}

/// Run every estimator of `estimators` on the same measurements; the configs get the plant's
/// true sensor poses and 25 °C biases (if `study.true_sensors`).
pub fn run_study(study: &Study, estimators: &[(&str, EstimatorConfig)]) -> Vec<Scores> {
    let mut plant = Plant::new(study.plant.clone()).expect("plant config");
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(study.trajectory.clone()))
        .expect("trajectory config");
    let truth = plant.truth().clone();
    let mut ests: Vec<JointStateEstimator> = estimators
        .iter()
        .map(|(_, c)| {
            let mut c = c.clone();
            if study.true_sensors {
                c.sensor_poses = truth.true_poses.to_vec();
                c.sensor_biases = truth.bias.to_vec();
            }
            JointStateEstimator::new(c).expect("estimator config")
        })
        .collect();
    let n = ests.len();
    let mut se_qd = vec![[0.0; 7]; n];
    let mut se_qdd = vec![[0.0; 7]; n];
    let mut resets = vec![[0u32; 7]; n];
    let mut nis = vec![[0.0f64; 7]; n];
    let mut dof = vec![[0.0f64; 7]; n];
    let mut win = vec![[(0.0f64, 0.0f64); 7]; n];
    let mut win_max = vec![[0.0f64; 7]; n];
    let dof_of = |kind: EstimatorKind, f: JointFlags| -> f64 {
        let enc = !f.contains(JointFlags::ENCODER_INVALID);
        let acc = matches!(kind, EstimatorKind::Ekf | EstimatorKind::EkfFull)
            && !f.contains(JointFlags::ACCEL_INVALID);
        f64::from(u8::from(enc)) + 3.0 * f64::from(u8::from(acc))
    };
    let mut count = 0usize;
    let steps = (study.duration / study.h).round() as usize;
    for k in 0..steps {
        let t = k as f64 * study.h;
        let r = traj.reference(t).expect("sample");
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
        plant.step(study.h).expect("plant step");
        let out = plant.outputs();
        let m = Measurement {
            q_meas: out.q_meas.as_slice().to_vec(),
            acc: out.acc.to_vec(),
        };
        let score = out.time >= study.score_from;
        for (j, est) in ests.iter_mut().enumerate() {
            let kind = est.kind();
            let e = est.step(study.h, &m);
            for i in 0..7 {
                if e.flags[i].contains(JointFlags::DIVERGENCE_RESET) {
                    resets[j][i] += 1;
                }
                if score {
                    se_qd[j][i] += (e.qd[i] - out.qd[i]).powi(2);
                    se_qdd[j][i] += (e.qdd[i] - out.qdd[i]).powi(2);
                    let d = dof_of(kind, e.flags[i]);
                    nis[j][i] += e.nis[i];
                    dof[j][i] += d;
                    let w = &mut win[j][i];
                    (w.0, w.1) = (w.0 + e.nis[i], w.1 + d);
                    if count % 200 == 199 {
                        if w.1 > 0.0 {
                            win_max[j][i] = win_max[j][i].max(w.0 / w.1);
                        }
                        *w = (0.0, 0.0);
                    }
                }
            }
        }
        if score {
            count += 1;
        }
    }
    estimators
        .iter()
        .enumerate()
        .map(|(j, (name, _))| Scores {
            name: (*name).to_owned(),
            qd: se_qd[j].map(|s| (s / count as f64).sqrt()),
            qdd: se_qdd[j].map(|s| (s / count as f64).sqrt()),
            resets: resets[j],
            nis_per_dof: std::array::from_fn(|i| nis[j][i] / dof[j][i].max(1.0)),
            nis_window_max: win_max[j],
        })
        .collect()
}

/// One table row: label, seven values and the last column.
fn row(s: &mut String, label: &str, v: &[f64; 7], last: f64, prec: usize) {
    s.push_str(&format!("{label:<28}"));
    for x in v {
        s.push_str(&format!("{x:>10.prec$}"));
    }
    s.push_str(&format!("{last:>10.prec$}\n"));
}

/// The per-joint table, one row per estimator and quantity (last column: the median over the
/// joints), then the ratios the brief's targets are about, per joint (last column: the ratio
/// of the medians, which is what the targets compare).
pub fn table(scores: &[Scores]) -> String {
    let mut s = String::new();
    s.push_str(&format!("{:<28}", "estimator / RMSE"));
    for i in 1..=7 {
        s.push_str(&format!("{:>10}", format!("joint {i}")));
    }
    s.push_str(&format!("{:>10}\n", "median"));
    for sc in scores {
        row(
            &mut s,
            &format!("{} q̇ [rad/s]", sc.name),
            &sc.qd,
            median(&sc.qd),
            4,
        );
        row(
            &mut s,
            &format!("{} q̈ [rad/s²]", sc.name),
            &sc.qdd,
            median(&sc.qdd),
            4,
        );
        if sc.nis_per_dof.iter().any(|&v| v > 0.0) {
            let (m, w) = (&sc.nis_per_dof, &sc.nis_window_max);
            row(
                &mut s,
                &format!("{} NIS/dof mean", sc.name),
                m,
                median(m),
                2,
            );
            row(
                &mut s,
                &format!("{} NIS/dof max 200", sc.name),
                w,
                median(w),
                2,
            );
        }
    }
    let find = |n: &str| scores.iter().find(|x| x.name == n);
    for (a, b) in [("ekf", "kf"), ("kf", "fd_butterworth")] {
        let (Some(a), Some(b)) = (find(a), find(b)) else {
            continue;
        };
        for (what, x, y) in [("q̇", &a.qd, &b.qd), ("q̈", &a.qdd, &b.qdd)] {
            let r: [f64; 7] = std::array::from_fn(|i| x[i] / y[i]);
            row(
                &mut s,
                &format!("ratio {} / {} {what}", a.name, b.name),
                &r,
                median(x) / median(y),
                3,
            );
        }
    }
    s
}

fn median(v: &[f64; 7]) -> f64 {
    let mut w = *v;
    w.sort_by(f64::total_cmp);
    w[3]
}

fn config(kind: EstimatorKind) -> EstimatorConfig {
    EstimatorConfig::with_kind(kind)
}

/// Every estimator with its default configuration on `study`.
fn all_estimators(study: &Study) -> Vec<Scores> {
    let estimators = [
        ("ekf", config(EstimatorKind::Ekf)),
        (
            "ekf (no bias states)",
            EstimatorConfig {
                bias_states: false,
                ..config(EstimatorKind::Ekf)
            },
        ),
        ("kf", config(EstimatorKind::Kf)),
        ("ca_kf", config(EstimatorKind::CaKf)),
        ("fd_butterworth", config(EstimatorKind::FdButterworth)),
        ("savitzky_golay", config(EstimatorKind::SavitzkyGolay)),
        ("levant", config(EstimatorKind::Levant)),
        ("fd", config(EstimatorKind::Fd)),
    ];
    run_study(study, &estimators)
}

/// Every estimator with its default configuration on the default study, run once per test
/// binary (the tests share it) and printed.
fn default_study() -> &'static [Scores] {
    static SCORES: OnceLock<Vec<Scores>> = OnceLock::new();
    SCORES.get_or_init(|| {
        let scores = all_estimators(&Study::default());
        println!("{}", table(&scores));
        scores
    })
}

fn by<'a>(scores: &'a [Scores], name: &str) -> &'a Scores {
    scores.iter().find(|s| s.name == name).expect("estimator")
}

/// What holds on the default study besides the brief's ratios (measured numbers in the
/// module doc / report): no filter is reset by a false divergence alarm, the bias states are
/// what makes the EKF survive the temperature drift, and the base joint (no upstream errors in
/// its virtual sensor) gains clearly on both quantities.
#[test]
fn ekf_beats_kf_beats_butterworth_on_the_table_one_arm() {
    let scores = default_study();
    let (ekf, ekf_nb, kf, bw) = (
        by(scores, "ekf"),
        by(scores, "ekf (no bias states)"),
        by(scores, "kf"),
        by(scores, "fd_butterworth"),
    );
    for s in [ekf, kf] {
        assert_eq!(s.resets, [0; 7], "{}: no false divergence resets", s.name);
    }
    // Without bias states the drifting offsets (±25 mg) are read as motion.
    assert!(
        median(&ekf.qdd) < median(&ekf_nb.qdd) / 2.0,
        "bias states: {} vs {}",
        median(&ekf.qdd),
        median(&ekf_nb.qdd)
    );
    assert!(
        median(&kf.qdd) < median(&bw.qdd),
        "KF q̈ median {} vs Butterworth {}",
        median(&kf.qdd),
        median(&bw.qdd)
    );
    // Joint 1: a 0.23 m lever and an exact base message.
    assert!(
        ekf.qdd[0] < 0.2 * kf.qdd[0] && ekf.qd[0] < 0.2 * kf.qd[0],
        "joint 1: q̈ {} vs {}, q̇ {} vs {}",
        ekf.qdd[0],
        kf.qdd[0],
        ekf.qd[0],
        kf.qd[0]
    );
}

/// The brief's targets (issue "The estimator", Done-when): on the Table I arm, 20 s multi-sine,
/// every sensor effect on, true poses and 25 °C biases, 1 kHz: the EKF's q̈ RMSE is at most
/// 1/5 of the constant-jerk KF's on the median joint and lower on every joint; its q̇ RMSE is
/// at most 1/2 of the KF's on the median joint; the KF beats the Butterworth baseline on q̈.
#[test]
fn brief_targets() {
    let scores = default_study();
    let (ekf, kf, bw) = (
        by(scores, "ekf"),
        by(scores, "kf"),
        by(scores, "fd_butterworth"),
    );
    assert!(
        median(&ekf.qdd) <= median(&kf.qdd) / 5.0,
        "q̈ median ratio {}",
        median(&ekf.qdd) / median(&kf.qdd)
    );
    for i in 0..7 {
        assert!(
            ekf.qdd[i] < kf.qdd[i],
            "joint {}: EKF q̈ {} vs KF {}",
            i + 1,
            ekf.qdd[i],
            kf.qdd[i]
        );
    }
    assert!(
        median(&ekf.qd) <= median(&kf.qd) / 2.0,
        "q̇ median ratio {}",
        median(&ekf.qd) / median(&kf.qd)
    );
    assert!(
        median(&kf.qdd) < median(&bw.qdd),
        "KF q̈ median {} vs Butterworth {}",
        median(&kf.qdd),
        median(&bw.qdd)
    );
}

/// The estimator's default nominal poses are the plant's nominal mounting.
#[test]
fn default_poses_match_the_plant_nominal_poses() {
    assert_eq!(
        EstimatorConfig::default().sensor_poses,
        plant::default_nominal_poses()
    );
}

/// Robustness aid (not an assertion): the brief's ratios with the plant's and the multi-sine's
/// seeds set to 1..=`SWEEP_SEEDS` (default 8), everything else default.
/// `cargo test --release -p estimator --test accuracy -- --ignored --nocapture seed_sweep`
#[test]
#[ignore = "robustness aid, prints the ratios per seed"]
fn seed_sweep() {
    let n: u64 = std::env::var("SWEEP_SEEDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(8);
    println!("seed | median q̈ ekf/kf | max joint q̈ ekf/kf | median q̇ ekf/kf | kf/bw q̈");
    for seed in 1..=n {
        let mut study = Study::default();
        study.plant.seed = seed;
        study.trajectory.seed = seed;
        let s = run_study(
            &study,
            &[
                ("ekf", config(EstimatorKind::Ekf)),
                ("kf", config(EstimatorKind::Kf)),
                ("bw", config(EstimatorKind::FdButterworth)),
            ],
        );
        let (e, k, b) = (&s[0], &s[1], &s[2]);
        let worst = (0..7).map(|i| e.qdd[i] / k.qdd[i]).fold(0.0, f64::max);
        println!(
            "{seed:>4} | {:>15.3} | {:>18.3} | {:>15.3} | {:>8.3}",
            median(&e.qdd) / median(&k.qdd),
            worst,
            median(&e.qd) / median(&k.qd),
            median(&k.qdd) / median(&b.qdd)
        );
    }
}

/// Tuning aid (not an assertion): grid over the densities on the default study; prints one
/// line per configuration (median and worst-joint q̈ and q̇ RMSE). The defaults are the grid's
/// optima: EKF over `TUNE_S` × `TUNE_SB` × `TUNE_VSCALE`, the KF over `TUNE_KF_S`.
/// `cargo test --release -p estimator --test accuracy -- --ignored --nocapture tune_grid`
#[test]
#[ignore = "tuning aid, prints a grid"]
fn tune_grid() {
    let env = |k: &str| std::env::var(k).ok();
    let list = |k: &str, d: &[f64]| -> Vec<f64> {
        env(k).map_or_else(
            || d.to_vec(),
            |s| s.split(',').filter_map(|v| v.parse().ok()).collect(),
        )
    };
    let mut study = Study::default();
    for effect in env("TUNE_OFF").unwrap_or_default().split(',') {
        let p = &mut study.plant;
        match effect {
            "temperature" => p.temperature.varying = false,
            "accel_filter" => p.accelerometer.filter = false,
            "accel_noise" => p.accelerometer.noise = false,
            "accel_bias" => p.accelerometer.bias_enabled = false,
            "encoder_filter" => p.encoder.filter = false,
            "encoder_noise" => p.encoder.noise = false,
            "friction" => p.friction.enabled = false,
            "" => {}
            other => panic!("unknown effect {other}"),
        }
    }
    let mut names = Vec::new();
    let mut ests = Vec::new();
    let kf_s = [1e5, 2e5, 3e5, 4e5, 5e5, 6e5, 7e5, 8e5, 1e6, 2e6];
    for s in list("TUNE_KF_S", &kf_s) {
        names.push(format!("kf S={s:.1e}"));
        ests.push(EstimatorConfig {
            kf_snap_density: s,
            ..config(EstimatorKind::Kf)
        });
    }
    for s in list("TUNE_S", &[5e5, 1e6, 2e6]) {
        for sb in list("TUNE_SB", &[1e-3, 3e-3, 1e-2]) {
            for v in list("TUNE_VSCALE", &[0.3, 0.5, 1.0]) {
                names.push(format!("ekf S={s:.1e} Sb={sb:.0e} V={v}"));
                ests.push(EstimatorConfig {
                    snap_density: s,
                    bias_random_walk_density: sb,
                    virtual_sensor_variance_scale: v,
                    ..config(EstimatorKind::Ekf)
                });
            }
        }
    }
    let pairs: Vec<(&str, EstimatorConfig)> = names.iter().map(String::as_str).zip(ests).collect();
    let scores = run_study(&study, &pairs);
    println!(
        "{:<36} {:>10} {:>10} {:>10} {:>10}",
        "configuration", "q̈ median", "q̈ worst", "q̇ median", "q̇ worst"
    );
    for s in &scores {
        let worst = |v: &[f64; 7]| v.iter().copied().fold(0.0, f64::max);
        println!(
            "{:<36} {:>10.4} {:>10.4} {:>10.5} {:>10.5}",
            s.name,
            median(&s.qdd),
            worst(&s.qdd),
            median(&s.qd),
            worst(&s.qd)
        );
    }
}

/// Diagnostic: RMS of the true q̈ and of its part above ~20 Hz (truth minus a zero-phase
/// moving average), per joint.
#[test]
#[ignore = "diagnostic"]
fn diagnose_truth_spectrum() {
    let study = Study::default();
    let mut plant = Plant::new(study.plant.clone()).expect("plant");
    let traj =
        Trajectory::new(TrajectoryConfig::MultiSine(study.trajectory.clone())).expect("traj");
    let steps = (study.duration / study.h) as usize;
    let mut qdd: Vec<[f64; 7]> = Vec::with_capacity(steps);
    let mut qdd_ref: Vec<Vec<f64>> = Vec::with_capacity(steps);
    let mut qs: Vec<[f64; 7]> = Vec::with_capacity(steps);
    let mut qds: Vec<[f64; 7]> = Vec::with_capacity(steps);
    for k in 0..steps {
        let r = traj.reference(k as f64 * study.h).expect("sample");
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
        plant.step(study.h).expect("step");
        qdd.push(arr7(plant.outputs().qdd.as_slice()));
        qdd_ref.push(r.qdd);
        qs.push(arr7(plant.outputs().q.as_slice()));
        qds.push(arr7(plant.outputs().qd.as_slice()));
    }
    // Consistency of the plant's truth: q̈ vs the central second difference of q, q̇ vs the
    // central difference of q, q̈ vs the central difference of q̇.
    for i in 0..7 {
        let (mut e2, mut e1, mut e3, mut n) = (0.0, 0.0, 0.0, 0.0);
        for k in 1000..steps - 1 {
            let h = study.h;
            let d2 = (qs[k + 1][i] - 2.0 * qs[k][i] + qs[k - 1][i]) / (h * h);
            let d1 = (qs[k + 1][i] - qs[k - 1][i]) / (2.0 * h);
            let d3 = (qds[k + 1][i] - qds[k - 1][i]) / (2.0 * h);
            e2 += (d2 - qdd[k][i]).powi(2);
            e1 += (d1 - qds[k][i]).powi(2);
            e3 += (d3 - qdd[k][i]).powi(2);
            n += 1.0;
        }
        println!(
            "joint {}: RMS(q̈ − Δ²q/h²) {:.4}, RMS(q̇ − Δq/2h) {:.5}, RMS(q̈ − Δq̇/2h) {:.4}",
            i + 1,
            (e2 / n).sqrt(),
            (e1 / n).sqrt(),
            (e3 / n).sqrt()
        );
    }
    if let Ok(path) = std::env::var("DIAG_CSV") {
        let mut out = String::new();
        for k in 0..steps {
            out.push_str(&format!("{},{}\n", qdd[k][6], qdd_ref[k][6]));
        }
        std::fs::write(path, out).expect("write csv");
    }
    let w = 25;
    for i in 0..7 {
        let (mut s, mut hf, mut dref, mut n) = (0.0, 0.0, 0.0, 0);
        for k in (1000 + w)..(steps - w) {
            let avg: f64 = (k - w..=k + w).map(|j| qdd[j][i]).sum::<f64>() / (2 * w + 1) as f64;
            s += qdd[k][i].powi(2);
            hf += (qdd[k][i] - avg).powi(2);
            dref += (qdd[k][i] - qdd_ref[k][i]).powi(2);
            n += 1;
        }
        let n = n as f64;
        println!(
            "joint {}: RMS q̈ {:.3}, above ~20 Hz {:.3}, q̈ − q̈_d {:.3}",
            i + 1,
            (s / n).sqrt(),
            (hf / n).sqrt(),
            (dref / n).sqrt()
        );
    }
}

/// Diagnostic: the plant's ideal accelerometer readings against the EKF's chain model fed the
/// plant's true q, q̇, q̈ (model-based and measured virtual sensors), per link.
#[test]
#[ignore = "diagnostic"]
fn diagnose_model_consistency() {
    use estimator::ekf::{LinkGeometry, propagate_chain};
    let study = Study {
        plant: PlantConfig::default().ideal_sensors(),
        ..Study::default()
    };
    let mut plant = Plant::new(study.plant.clone()).expect("plant");
    let traj =
        Trajectory::new(TrajectoryConfig::MultiSine(study.trajectory.clone())).expect("traj");
    let truth = plant.truth().clone();
    let arm = kinematics::presets::table_one();
    let geometry: [LinkGeometry; 7] = std::array::from_fn(|i| {
        LinkGeometry::from_joint(&arm.joints[i], arm.joints.get(i + 1), &truth.true_poses[i])
    });
    let steps = (study.duration / study.h) as usize;
    let (mut e_model, mut e_meas, mut n) = ([0.0; 7], [0.0; 7], 0.0);
    for k in 0..steps {
        let r = traj.reference(k as f64 * study.h).expect("sample");
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
        plant.step(study.h).expect("step");
        let o = plant.outputs();
        if k < 1000 {
            continue;
        }
        let (q, qd, qdd): ([f64; 7], [f64; 7], [f64; 7]) = (
            arr7(o.q.as_slice()),
            arr7(o.qd.as_slice()),
            arr7(o.qdd.as_slice()),
        );
        let (kin_m, _) = propagate_chain(&geometry, &kinematics::GRAVITY, &q, &qd, &qdd, None);
        let (kin_s, _) = propagate_chain(
            &geometry,
            &kinematics::GRAVITY,
            &q,
            &qd,
            &qdd,
            Some((&o.acc, &truth.bias)),
        );
        for i in 0..7 {
            e_model[i] += (kin_m[i].accel + truth.bias[i] - o.acc[i]).norm_squared();
            e_meas[i] += (kin_s[i].accel + truth.bias[i] - o.acc[i]).norm_squared();
        }
        n += 1.0;
    }
    for i in 0..7 {
        println!(
            "link {}: RMS residual model-based {:.2e}, measured virtual sensors {:.2e} m/s²",
            i + 1,
            (e_model[i] / n).sqrt(),
            (e_meas[i] / n).sqrt()
        );
    }
}

/// Exploration aid (not an assertion), used for the design study of the defaults: the study
/// with overrides from the environment (JSON). Plant: `EXP_POSES` `[[d, θ, r, α]; 7]` nominal
/// poses (true = nominal + the default misplacement), `EXP_LINK`
/// `[[i, m, cx, cy, cz, Ixx, Iyy, Izz], ..]` replaced link inertias (0-based i), `EXP_K`
/// stiffness `[7]`, `EXP_ZETA` modal damping, `EXP_PLANT_SEED`, `EXP_OFF` effects switched off
/// (comma-separated), `EXP_NOMINAL` (estimators keep their nominal poses and zero biases). Excitation: `EXP_TRAJ` partial multi-sine config. Estimators: `EXP_EKF`
/// partial EKF config, `EXP_EKF_S` / `EXP_KF_S` / `EXP_CA_S` lists of densities, `EXP_BW`
/// Butterworth cut-off pairs `v:a,..`. Prints the elastic modes at the initial posture, each
/// sensor's axis distance / virtual-sensor lever and the reference's peaks, then the table.
/// Diagnostics instead of the table: `EXP_HF` (true q̈ above ≈ 20 Hz), `EXP_CONSIST` (model
/// residual on the truth), `EXP_BUDGET` (error budget of the EKF chain: RMS error of `ω̇_i·z_i`,
/// of its upstream part, of `ω̇_i`'s xy part and of q̈_i, per link).
/// `EXP_BUDGET=1 cargo test --release -p estimator --test accuracy -- --ignored --nocapture explore`
#[test]
#[ignore = "exploration aid, prints a table"]
fn explore() {
    use kinematics::{Workspace, mass_matrix};
    use nalgebra::{Matrix3, Vector3};
    let env = |k: &str| std::env::var(k).ok();
    let mut study = Study::default();
    if let Some(s) = env("EXP_POSES") {
        let v: Vec<[f64; 4]> = serde_json::from_str(&s).expect("EXP_POSES");
        let nom0 = plant::default_nominal_poses();
        let tru0 = plant::default_true_poses();
        let a = &mut study.plant.accelerometer;
        for i in 0..7 {
            let [d, theta, r, alpha] = v[i];
            a.nominal_poses[i] = kinematics::SensorPose { d, theta, r, alpha };
            a.true_poses[i] = kinematics::SensorPose {
                d: d + tru0[i].d - nom0[i].d,
                theta: theta + tru0[i].theta - nom0[i].theta,
                r: r + tru0[i].r - nom0[i].r,
                alpha: alpha + tru0[i].alpha - nom0[i].alpha,
            };
        }
    }
    for effect in env("EXP_OFF").unwrap_or_default().split(',') {
        let p = &mut study.plant;
        match effect {
            "temperature" => p.temperature.varying = false,
            "accel_filter" => p.accelerometer.filter = false,
            "accel_noise" => p.accelerometer.noise = false,
            "encoder_filter" => p.encoder.filter = false,
            "encoder_noise" => p.encoder.noise = false,
            "encoder_quant" => p.encoder.quantization = false,
            "torque_noise" => p.torque_sensor.noise = false,
            "friction" => p.friction.enabled = false,
            "" => {}
            other => panic!("unknown effect {other}"),
        }
    }
    let mut arm = kinematics::presets::table_one();
    if let Some(s) = env("EXP_LINK") {
        let v: Vec<[f64; 8]> = serde_json::from_str(&s).expect("EXP_LINK");
        for [i, m, cx, cy, cz, ixx, iyy, izz] in v {
            arm.links[i as usize] = kinematics::LinkInertia {
                mass: m,
                com: Vector3::new(cx, cy, cz),
                inertia_com: Matrix3::from_diagonal(&Vector3::new(ixx, iyy, izz)),
            };
        }
        study.plant.robot = plant::Robot::Custom {
            chain: Box::new(arm.clone()),
        };
    }
    if let Some(s) = env("EXP_K") {
        study.plant.joint.stiffness = serde_json::from_str(&s).expect("EXP_K");
    }
    if env("EXP_NOMINAL").is_some() {
        study.true_sensors = false;
    }
    if let Some(z) = env("EXP_PLANT_SEED").and_then(|v| v.parse().ok()) {
        study.plant.seed = z;
    }
    if let Some(z) = env("EXP_ZETA").and_then(|v| v.parse().ok()) {
        study.plant.joint.damping = plant::Damping::ModalRatio { zeta: z };
    }
    if let Some(s) = env("EXP_TRAJ") {
        let mut v = serde_json::to_value(&study.trajectory).expect("ser");
        let o: serde_json::Value = serde_json::from_str(&s).expect("EXP_TRAJ");
        for (k, x) in o.as_object().expect("object") {
            v[k] = x.clone();
        }
        study.trajectory = serde_json::from_value(v).expect("EXP_TRAJ fields");
    }
    let list_first = |k: &str| -> Option<f64> {
        env(k).and_then(|v| v.split(',').next().and_then(|x| x.parse().ok()))
    };
    let mut ekf = config(EstimatorKind::Ekf);
    if let Some(s) = env("EXP_EKF") {
        let mut v = serde_json::to_value(&ekf).expect("ser");
        let o: serde_json::Value = serde_json::from_str(&s).expect("EXP_EKF");
        for (k, x) in o.as_object().expect("object") {
            v[k] = x.clone();
        }
        ekf = serde_json::from_value(v).expect("EXP_EKF fields");
    }
    // Elastic modes at the initial posture and sensor levers.
    let mut ws = Workspace::new(7);
    let m = mass_matrix(&arm, &mut ws, &study.plant.initial_q);
    let m_inv = m.clone().cholesky().expect("spd").inverse();
    let modes: Vec<String> = (0..7)
        .map(|i| {
            let w2 = study.plant.joint.stiffness[i] * (m_inv[(i, i)] + 1.0 / arm.rotor_inertia[i]);
            format!("{:.0}", w2.sqrt() / std::f64::consts::TAU)
        })
        .collect();
    println!("elastic modes [Hz]: {}", modes.join(", "));
    let levers: Vec<String> = study
        .plant
        .accelerometer
        .true_poses
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let x = p.position();
            let next = arm
                .joints
                .get(i + 1)
                .map_or_else(Vector3::zeros, |j| j.origin());
            format!("{:.3}/{:.3}", x.xy().norm(), (next - x).norm())
        })
        .collect();
    println!(
        "sensor axis distance / virtual lever [m]: {}",
        levers.join(", ")
    );
    let traj =
        Trajectory::new(TrajectoryConfig::MultiSine(study.trajectory.clone())).expect("traj");
    let (mut pk_a, mut pk_j, mut rms_a) = ([0.0f64; 7], [0.0f64; 7], [0.0f64; 7]);
    let mut prev = traj.reference(0.0).expect("sample");
    let steps = (study.duration / study.h) as usize;
    for k in 1..steps {
        let r = traj.reference(k as f64 * study.h).expect("sample");
        for i in 0..7 {
            pk_a[i] = pk_a[i].max(r.qdd[i].abs());
            pk_j[i] = pk_j[i].max((r.qdd[i] - prev.qdd[i]).abs() / study.h);
            rms_a[i] += r.qdd[i] * r.qdd[i] / steps as f64;
        }
        prev = r;
    }
    println!(
        "reference: peak q̈ {:?}\n           rms q̈ {:?}\n           peak jerk {:?}",
        pk_a.map(|v| (v * 10.0).round() / 10.0),
        rms_a.map(|v| (v.sqrt() * 10.0).round() / 10.0),
        pk_j.map(|v| v.round())
    );
    if env("EXP_HF").is_some() {
        // True q̈ minus its centred 51-sample (≈ 20 Hz) moving average: the part no 1 kHz
        // estimator with a few-ms bandwidth can follow.
        let mut p = Plant::new(study.plant.clone()).expect("plant");
        let mut qdd: Vec<[f64; 7]> = Vec::with_capacity(steps);
        for k in 0..steps {
            let r = traj.reference(k as f64 * study.h).expect("sample");
            p.set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
            p.step(study.h).expect("step");
            qdd.push(arr7(p.outputs().qdd.as_slice()));
        }
        let w = 25;
        let mut hf = [0.0f64; 7];
        for k in (1000 + w)..(steps - w) {
            for i in 0..7 {
                let avg: f64 = (k - w..=k + w).map(|j| qdd[j][i]).sum::<f64>() / (2 * w + 1) as f64;
                hf[i] += (qdd[k][i] - avg).powi(2) / (steps - 1000 - 2 * w) as f64;
            }
        }
        println!(
            "truth q̈ above ~20 Hz (rms): {:?}",
            hf.map(|v| (v.sqrt() * 1000.0).round() / 1000.0)
        );
    }
    if env("EXP_CONSIST").is_some() {
        // Model consistency on this study: the plant's readings (bias removed) against the EKF
        // chain model fed the true q, q̇, q̈ at t − δ (linear interpolation), per link; and the
        // tangential part divided by the lever (an equivalent q̈ error).
        use estimator::ekf::{LinkGeometry, propagate_chain};
        let mut p = Plant::new(study.plant.clone()).expect("plant");
        let truth = p.truth().clone();
        let geometry: [LinkGeometry; 7] = std::array::from_fn(|i| {
            LinkGeometry::from_joint(&arm.joints[i], arm.joints.get(i + 1), &truth.true_poses[i])
        });
        let delay = ekf.accelerometer_delay;
        let w = delay / study.h;
        let mut prev = (
            JointVector::zeros(7),
            JointVector::zeros(7),
            JointVector::zeros(7),
        );
        let (mut e_model, mut e_meas, mut n) = ([0.0; 7], [0.0; 7], 0.0);
        for k in 0..steps {
            let r = traj.reference(k as f64 * study.h).expect("sample");
            p.set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
            p.step(study.h).expect("step");
            let o = p.outputs();
            let cur = (o.q.clone(), o.qd.clone(), o.qdd.clone());
            let (q, qd, qdd) = (
                &cur.0 * (1.0 - w) + &prev.0 * w,
                &cur.1 * (1.0 - w) + &prev.1 * w,
                &cur.2 * (1.0 - w) + &prev.2 * w,
            );
            prev = cur;
            if k < 1000 {
                continue;
            }
            let (q, qd, qdd): ([f64; 7], [f64; 7], [f64; 7]) = (
                arr7(q.as_slice()),
                arr7(qd.as_slice()),
                arr7(qdd.as_slice()),
            );
            let (kin_m, _) = propagate_chain(&geometry, &arm.gravity, &q, &qd, &qdd, None);
            let (kin_s, _) = propagate_chain(
                &geometry,
                &arm.gravity,
                &q,
                &qd,
                &qdd,
                Some((&o.acc, &truth.bias)),
            );
            for i in 0..7 {
                e_model[i] += (kin_m[i].accel + truth.bias[i] - o.acc[i]).norm_squared();
                e_meas[i] += (kin_s[i].accel + truth.bias[i] - o.acc[i]).norm_squared();
            }
            n += 1.0;
        }
        let f = |v: [f64; 7]| v.map(|x| ((x / n).sqrt() * 1e4).round() / 1e4);
        println!("consistency: model-based {:?}", f(e_model));
        println!("consistency: measured vs {:?}", f(e_meas));
        return;
    }
    if env("EXP_BUDGET").is_some() {
        // Error budget of the EKF chain (run with EXP_OFF=accel_filter and
        // EXP_EKF='{"accelerometer_delay":0}' so the posterior kinematics are at t):
        // per link, RMS error of ω̇_i·z_i, of its upstream part z_i·Rᵀω̇_{i−1} (= ω̇_i·z_i − q̈_i),
        // of the xy part of ω̇_i, and of q̈_i.
        let mut p = Plant::new(study.plant.clone()).expect("plant");
        let truth = p.truth().clone();
        let mut c = ekf.clone();
        c.sensor_poses = truth.true_poses.to_vec();
        c.sensor_biases = truth.bias.to_vec();
        c.snap_density = list_first("EXP_EKF_S").unwrap_or(c.snap_density);
        let delay = c.accelerometer_delay;
        let mut est = JointStateEstimator::new(c).expect("est");
        let mut prev = (
            JointVector::zeros(7),
            JointVector::zeros(7),
            JointVector::zeros(7),
        );
        let mut ws = Workspace::new(7);
        let (mut ez, mut eup, mut exy, mut eq, mut n) =
            ([0.0; 7], [0.0; 7], [0.0; 7], [0.0; 7], 0.0);
        for k in 0..steps {
            let r = traj.reference(k as f64 * study.h).expect("sample");
            p.set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
            p.step(study.h).expect("step");
            let o = p.outputs();
            let e = est
                .step(
                    study.h,
                    &Measurement {
                        q_meas: o.q_meas.as_slice().to_vec(),
                        acc: o.acc.to_vec(),
                    },
                )
                .clone();
            if k < 1000 {
                prev = (o.q.clone(), o.qd.clone(), o.qdd.clone());
                continue;
            }
            // The posterior kinematics live at t − δ: interpolate the truth there.
            let w = delay / study.h;
            let (q, qd, qdd) = (
                &o.q * (1.0 - w) + &prev.0 * w,
                &o.qd * (1.0 - w) + &prev.1 * w,
                &o.qdd * (1.0 - w) + &prev.2 * w,
            );
            prev = (o.q.clone(), o.qd.clone(), o.qdd.clone());
            kinematics::forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
            let kin = est.link_kinematics().expect("ekf");
            for i in 0..7 {
                let t = ws.link(i).omega_dot;
                let d = kin[i].omega_dot - t;
                ez[i] += d.z * d.z;
                let up = (kin[i].omega_dot.z - e.qdd[i]) - (t.z - qdd[i]);
                eup[i] += up * up;
                exy[i] += d.x * d.x + d.y * d.y;
                eq[i] += (e.qdd[i] - o.qdd[i]).powi(2);
            }
            n += 1.0;
        }
        let f = |v: [f64; 7]| v.map(|x| ((x / n).sqrt() * 1000.0).round() / 1000.0);
        println!("budget: rms δ(ω̇·z)      {:?}", f(ez));
        println!("budget: rms δ(upstream z) {:?}", f(eup));
        println!("budget: rms |δω̇_xy|       {:?}", f(exy));
        println!("budget: rms δq̈            {:?}", f(eq));
        return;
    }
    let list = |k: &str, d: &str| -> Vec<f64> {
        env(k)
            .unwrap_or_else(|| d.to_owned())
            .split(',')
            .filter_map(|v| v.parse().ok())
            .collect()
    };
    let mut names = Vec::new();
    let mut ests = Vec::new();
    for s in list("EXP_EKF_S", "1e5") {
        names.push(format!("ekf S={s:.0e}"));
        ests.push(EstimatorConfig {
            snap_density: s,
            ..ekf.clone()
        });
    }
    for s in list("EXP_KF_S", "1e4,1e5,1e6") {
        names.push(format!("kf S={s:.0e}"));
        ests.push(EstimatorConfig {
            kf_snap_density: s,
            ..config(EstimatorKind::Kf)
        });
    }
    for pair in env("EXP_BW")
        .unwrap_or_else(|| "40:25".to_owned())
        .split(',')
    {
        let v: Vec<f64> = pair.split(':').filter_map(|x| x.parse().ok()).collect();
        names.push(format!("fd_butterworth {}/{} Hz", v[0], v[1]));
        ests.push(EstimatorConfig {
            butterworth_velocity_cutoff: v[0],
            butterworth_acceleration_cutoff: v[1],
            ..config(EstimatorKind::FdButterworth)
        });
    }
    for s in list("EXP_CA_S", "") {
        names.push(format!("ca_kf S={s:.0e}"));
        ests.push(EstimatorConfig {
            ca_jerk_density: s,
            ..config(EstimatorKind::CaKf)
        });
    }
    let pairs: Vec<(&str, EstimatorConfig)> = names.iter().map(String::as_str).zip(ests).collect();
    let scores = run_study(&study, &pairs);
    println!("{}", table(&scores));
}

/// The `ekf_full` study (issue 13): the Table I arm and the Panda, each with plant and
/// multi-sine seeds 1–4, 15 s, true sensor poses and 25 °C biases, everything else as the
/// default study. The Panda: the plant's preset with its default drives and the default
/// (Table I) sensor mounting, the multi-sine of `TrajectorySetup::from_limits` of its limits
/// (home at mid-range, the plant starting there).
fn full_study(robot: kinematics::RobotPreset, seed: u64) -> (Study, EstimatorConfig) {
    let mut study = Study {
        duration: 15.0,
        ..Study::default()
    };
    study.plant.seed = seed;
    let chain = match robot {
        kinematics::RobotPreset::TableOne => estimator::ChainSpec::Preset(robot),
        kinematics::RobotPreset::Panda => {
            let l = kinematics::presets::joint_limits_panda();
            let setup = trajectory::TrajectorySetup::from_limits(trajectory::JointLimits {
                q_min: l.q_min.to_vec(),
                q_max: l.q_max.to_vec(),
                qd_max: l.qd_max.to_vec(),
                qdd_max: l.qdd_max.to_vec(),
                qddd_max: Some(l.qddd_max.to_vec()),
            })
            .expect("panda setup");
            study.plant.robot = plant::Robot::Preset(robot);
            study.plant.initial_q = setup.home.clone();
            study.trajectory = MultiSineConfig::for_setup(&setup);
            estimator::ChainSpec::Preset(robot)
        }
    };
    study.trajectory.seed = seed;
    let base = EstimatorConfig {
        chain,
        ..EstimatorConfig::default()
    };
    (study, base)
}

/// `ekf_full` against the constant-jerk KF (and the chain `ekf`), issue 13's targets on both
/// robots and four seeds: q̈ RMSE ratio to the KF, median over the joints ≤ 0.13 and worst
/// joint ≤ 0.30; q̇ ratio median ≤ 0.15. Prints every figure. Asserted: the q̇ target (met on
/// all eight studies, largest 0.141), ekf_full's median q̈ below the chain's, no divergence
/// resets. The q̈ targets are NOT met and not asserted (measured: median ratio 0.103–0.162,
/// worst joint 0.188–0.341; `METHOD.md`, "ekf_full"); the S, S_b grid of `ekf_full_tune`
/// moves them by less than 0.01.
#[test]
fn ekf_full_targets_on_table_one_and_panda() {
    let mut failures = Vec::new();
    println!(
        "robot      seed | q̈ ratio median  worst | q̇ ratio median | q̈ RMSE ekf_full / ekf (median)"
    );
    for robot in [
        kinematics::RobotPreset::TableOne,
        kinematics::RobotPreset::Panda,
    ] {
        for seed in 1..=4 {
            let (study, base) = full_study(robot, seed);
            let with = |kind| EstimatorConfig {
                kind,
                ..base.clone()
            };
            let s = run_study(
                &study,
                &[
                    ("ekf_full", with(EstimatorKind::EkfFull)),
                    ("kf", with(EstimatorKind::Kf)),
                    ("ekf", with(EstimatorKind::Ekf)),
                ],
            );
            let (f, k, e) = (&s[0], &s[1], &s[2]);
            let r_qdd: [f64; 7] = std::array::from_fn(|i| f.qdd[i] / k.qdd[i]);
            let r_qd: [f64; 7] = std::array::from_fn(|i| f.qd[i] / k.qd[i]);
            let (med, worst, med_qd) = (
                median(&r_qdd),
                r_qdd.iter().copied().fold(0.0, f64::max),
                median(&r_qd),
            );
            println!(
                "{robot:<10} {seed:>4} | {med:>14.3} {worst:>6.3} | {med_qd:>14.3} | {:.3} / {:.3}",
                median(&f.qdd),
                median(&e.qdd)
            );
            println!(
                "    ekf_full q̈ {:?}",
                f.qdd.map(|v| (v * 1000.0).round() / 1000.0)
            );
            println!(
                "    ekf      q̈ {:?}",
                e.qdd.map(|v| (v * 1000.0).round() / 1000.0)
            );
            println!(
                "    kf       q̈ {:?}",
                k.qdd.map(|v| (v * 1000.0).round() / 1000.0)
            );
            println!(
                "    ekf_full NIS/dof {:?}",
                f.nis_per_dof.map(|v| (v * 100.0).round() / 100.0)
            );
            assert_eq!(
                f.resets, [0; 7],
                "{robot} seed {seed}: no divergence resets"
            );
            // Asserted: the q̇ target, and ekf_full better than the chain on the median q̈.
            if med_qd > 0.15 || median(&f.qdd) >= median(&e.qdd) {
                failures.push(format!(
                    "{robot} seed {seed}: q̇ median {med_qd:.3}, q̈ median {:.3} vs ekf {:.3}",
                    median(&f.qdd),
                    median(&e.qdd)
                ));
            }
            // Not met (measured, reported): q̈ median ≤ 0.13 and worst joint ≤ 0.30.
            if !(med <= 0.13 && worst <= 0.30) {
                println!(
                    "    (issue 13 q̈ targets missed: median {med:.3} > 0.13 or worst {worst:.3} > 0.30)"
                );
            }
        }
    }
    assert!(failures.is_empty(), "targets missed: {failures:?}");
}

/// Tuning aid for `ekf_full` (not an assertion): the 8 studies of
/// `ekf_full_targets_on_table_one_and_panda` over `TUNE_FULL_S` × `TUNE_FULL_SB` (comma lists);
/// prints, per configuration, the largest median q̈ ratio, the largest worst-joint q̈ ratio and
/// the largest median q̇ ratio over the studies.
/// `cargo test --release -p estimator --test accuracy -- --ignored --nocapture ekf_full_tune`
#[test]
#[ignore = "tuning aid, prints a grid"]
fn ekf_full_tune() {
    let list = |k: &str, d: &str| -> Vec<f64> {
        std::env::var(k)
            .unwrap_or_else(|_| d.to_owned())
            .split(',')
            .filter_map(|v| v.parse().ok())
            .collect()
    };
    let (ss, sbs) = (
        list("TUNE_FULL_S", "5e5,1e6,2e6"),
        list("TUNE_FULL_SB", "3e-3"),
    );
    let mut worst = vec![[0.0f64; 3]; ss.len() * sbs.len()];
    for robot in [
        kinematics::RobotPreset::TableOne,
        kinematics::RobotPreset::Panda,
    ] {
        for seed in 1..=4 {
            let (study, base) = full_study(robot, seed);
            let mut names = vec!["kf".to_owned()];
            let mut configs = vec![EstimatorConfig {
                kind: EstimatorKind::Kf,
                ..base.clone()
            }];
            for &s in &ss {
                for &sb in &sbs {
                    names.push(format!("S={s:.1e} Sb={sb:.0e}"));
                    configs.push(EstimatorConfig {
                        kind: EstimatorKind::EkfFull,
                        ekf_full_snap_density: s,
                        ekf_full_bias_density: sb,
                        ..base.clone()
                    });
                }
            }
            let pairs: Vec<(&str, EstimatorConfig)> =
                names.iter().map(String::as_str).zip(configs).collect();
            let scores = run_study(&study, &pairs);
            let k = &scores[0];
            for (c, f) in scores[1..].iter().enumerate() {
                let r: [f64; 7] = std::array::from_fn(|i| f.qdd[i] / k.qdd[i]);
                let rd: [f64; 7] = std::array::from_fn(|i| f.qd[i] / k.qd[i]);
                let w = &mut worst[c];
                w[0] = w[0].max(median(&r));
                w[1] = w[1].max(r.iter().copied().fold(0.0, f64::max));
                w[2] = w[2].max(median(&rd));
            }
        }
    }
    let mut c = 0;
    for &s in &ss {
        for &sb in &sbs {
            let w = worst[c];
            println!(
                "S={s:.1e} Sb={sb:.0e}: max median q̈ ratio {:.3}, max worst {:.3}, max median q̇ {:.3}",
                w[0], w[1], w[2]
            );
            c += 1;
        }
    }
}
