//! `harness calibrate` and the calibrated study.
//!
//! The calibration runs through the packed FMUs (target/fmu/calibration.ssp; packs first when
//! target/fmu is stale): the full 217 s sequence, ~3 s wall (the FMUs are release builds
//! whatever the test profile). Expectations are derived independently of the harness:
//! - truth from the `plant` crate (`PlantConfig { seed: 1, .. }`: `true_poses`, and
//!   `Plant::truth().bias`), the calibration file parsed by the `estimator` crate's reader,
//!   poses turned into points and rotations by `kinematics::SensorPose` (eq. 7), and the
//!   rotation angle from the trace;
//! - the accuracy bounds are what the method was MEASURED to reach with this sequence
//!   (numbers in the tests), not the code's own output;
//! - the residual floor is the sensor noise through its filter: density × √(ENBW) with the
//!   2nd-order Butterworth's ENBW = (π/(2√2))·f_c ≈ 1.11·f_c; the temperature cycle adds a
//!   ±25 mg sine (1 mg/°C × 25 °C) per axis, RMS 25/√2 mg.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::path::Path;
use std::sync::Mutex;

use cosim::master::ParameterValue;
use cosim::model_description::BaseType;
use cosim::model_description::ModelDescription;
use harness::calibrate::{
    CalibrateOptions, CalibrationReport, MG, Mounting, MountingError, TARGETS, calibrate,
};
use harness::demo::{DemoOptions, calibration_is_fresh, demo};
use harness::fmus::{CALIBRATOR_INSTANCE, EKF_CALIBRATED, EKF_NOMINAL, EKF_TRUE, STUDY_ESTIMATORS};
use harness::pack::pack;
use harness::systems::{CalibrationSequence, calibration_ssd, study_ssd};
use harness::systems::{bind_estimator_parameters, default_ssd};
use harness::workspace::{Workspace, needs_pack};
use kinematics::SensorPose;

/// Tests of this file that need packed FMUs pack one at a time.
static PACK: Mutex<()> = Mutex::new(());

fn packed_workspace() -> Workspace {
    let ws = Workspace::locate();
    let _guard = PACK.lock().unwrap_or_else(|e| e.into_inner());
    if needs_pack(&ws) || !ws.calibration_ssp().is_file() {
        pack(&ws, true).unwrap();
    }
    ws
}

fn workspace_md(id: &str) -> ModelDescription {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("../modelDescription/{id}.xml"));
    ModelDescription::parse(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

/// The plant's true sensors (seed 1) from the `plant` crate: poses and 25 °C biases.
fn plant_truth() -> (Vec<SensorPose>, Vec<[f64; 3]>) {
    let config = plant::PlantConfig {
        seed: 1,
        ..plant::PlantConfig::default()
    };
    let poses = config.accelerometer.true_poses.to_vec();
    let plant = plant::Plant::new(config).unwrap();
    let biases = plant
        .truth()
        .bias
        .iter()
        .map(|b| [b[0], b[1], b[2]])
        .collect();
    (poses, biases)
}

/// Angle of a rotation matrix from its trace.
fn angle_deg(r: &nalgebra::Matrix3<f64>) -> f64 {
    ((r.trace() - 1.0) / 2.0)
        .clamp(-1.0, 1.0)
        .acos()
        .to_degrees()
}

/// Errors of the calibration file at `path` against the plant crate, per link:
/// (position mm, orientation °, bias over the observable axes mg, std-normalised errors of
/// the observable parameters).
fn independent_errors(path: &Path) -> Vec<(f64, f64, f64, Vec<f64>)> {
    let (poses, biases) = plant_truth();
    let text = std::fs::read_to_string(path).unwrap();
    let file = estimator::calibration::CalibrationFile::from_json(&text).unwrap();
    assert_eq!(file.sensors.len(), 7);
    let mut out = vec![(f64::NAN, f64::NAN, f64::NAN, Vec::new()); 7];
    for s in &file.sensors {
        let i = s.link - 1;
        let (t, e) = (&poses[i], &s.pose);
        let position = 1e3 * (t.position() - e.position()).norm();
        let rel = t.rotation().matrix().transpose() * e.rotation().matrix();
        let orientation = angle_deg(&rel);
        let bias = (0..3)
            .filter(|&a| s.observable[4 + a])
            .map(|a| ((biases[i][a] - s.bias[a]) / MG).powi(2))
            .sum::<f64>()
            .sqrt();
        let est = [e.d, e.theta, e.r, e.alpha, s.bias[0], s.bias[1], s.bias[2]];
        let tru = [
            t.d,
            t.theta,
            t.r,
            t.alpha,
            biases[i][0],
            biases[i][1],
            biases[i][2],
        ];
        let z = (0..7)
            .filter(|&p| s.observable[p])
            .map(|p| (est[p] - tru[p]) / s.std[p])
            .collect();
        out[i] = (position, orientation, bias, z);
    }
    out
}

/// The noise floor of the residual: per-axis σ = density·√(1.11·f_c), RMS over the axes.
fn noise_floor() -> f64 {
    let a = plant::PlantConfig::default().accelerometer;
    let enbw = std::f64::consts::PI / (2.0 * std::f64::consts::SQRT_2) * a.cutoff_hz;
    let var: f64 = a
        .noise_density
        .iter()
        .map(|d| (d * 9.81).powi(2) * enbw)
        .sum::<f64>()
        / 3.0;
    var.sqrt()
}

fn run(ws: &Workspace, out: &Path, temperature_cycle: bool) -> CalibrationReport {
    let report = calibrate(
        ws,
        &CalibrateOptions {
            out: out.to_owned(),
            temperature_cycle,
            quiet: true,
            pack_if_needed: false,
            ..CalibrateOptions::default()
        },
    )
    .unwrap();
    println!("{}", report.format());
    report
}

/// At 25 °C (the condition). Measured with this sequence (217 s, tracked method,
/// plant read at 1 kHz, Table I link 7 with its 0.5 kg tool: wrist mode ~280 Hz), position /
/// orientation / bias error per link:
/// 1: 0.11 mm / 0.025° / 0.004 mg (b_y; b_x, b_z unobservable), 2: 0.19 / 0.005 / 0.11,
/// 3: 0.27 / 0.006 / 0.05, 4: 0.28 / 0.004 / 0.05, 5: 0.04 / 0.001 / 0.01,
/// 6: 0.15 / 0.005 / 0.06, 7: 0.19 / 0.004 / 0.09; observable parameters within 3.2 reported
/// σ; residual 0.0566–0.0568 m/s². (Before the tool was added, link 7's ~1 kHz mode aliased
/// at 1 kHz and its position was 11 mm off.)
/// Asserted: every link within the targets (1 mm, 0.2°, 2 mg) and its observable
/// parameters within 5 reported σ; link 1's b_x, b_z and nothing else flagged unobservable,
/// pinned to the nominal 0; calibrated closer to the truth than nominal (position and
/// orientation); the residual within 5 % of the noise floor.
#[test]
fn calibration_at_25_degrees_reaches_the_measured_accuracy() {
    let ws = packed_workspace();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("calibration.json");
    let report = run(&ws, &file, false);
    assert_eq!(report.file, file);
    assert!(
        (report.sequence_duration - CalibrationSequence::default().documented_duration()).abs()
            < 1e-9,
        "{} s",
        report.sequence_duration
    );
    assert!((report.sequence_duration - 217.0).abs() < 1e-9);
    assert!((report.simulated_seconds - 217.005).abs() < 1e-9);
    assert_eq!(report.temperature_range, (25.0, 25.0));
    assert_eq!(report.converged, [true; 7]);

    // The report's truth and nominal are the plant crate's, bit for bit.
    let (poses, biases) = plant_truth();
    let nominal = plant::PlantConfig::default().accelerometer.nominal_poses;
    for s in &report.sensors {
        let i = s.link - 1;
        let t = poses[i];
        assert_eq!(
            [
                s.truth.pose.d,
                s.truth.pose.theta,
                s.truth.pose.r,
                s.truth.pose.alpha
            ]
            .map(f64::to_bits),
            [t.d, t.theta, t.r, t.alpha].map(f64::to_bits),
            "link {}",
            s.link
        );
        assert_eq!(s.truth.bias.map(f64::to_bits), biases[i].map(f64::to_bits));
        let n = nominal[i];
        assert_eq!(
            [
                s.nominal.pose.d,
                s.nominal.pose.theta,
                s.nominal.pose.r,
                s.nominal.pose.alpha
            ],
            [n.d, n.theta, n.r, n.alpha]
        );
        assert_eq!(s.nominal.bias, [0.0; 3]);
    }

    let mine = independent_errors(&file);
    for s in &report.sensors {
        let (position, orientation, bias, z) = &mine[s.link - 1];
        // The harness's scoring agrees with the independent one.
        assert!(
            (s.error.position_mm - position).abs() < 1e-9,
            "link {}",
            s.link
        );
        assert!(
            (s.error.orientation_deg - orientation).abs() < 1e-6,
            "link {}",
            s.link
        );
        assert!((s.error.bias_mg - bias).abs() < 1e-9, "link {}", s.link);
        let expect_observable = if s.link == 1 {
            [true, true, true, true, false, true, false]
        } else {
            [true; 7]
        };
        assert_eq!(s.observable, expect_observable, "link {}", s.link);
        for (p, o) in s.observable.iter().enumerate() {
            if !o {
                assert_eq!(s.estimated.bias[p - 4], 0.0, "pinned to nominal");
            }
        }
        let floor = noise_floor();
        assert!(
            (s.residual_rms / floor - 1.0).abs() < 0.05,
            "link {}: residual {} vs noise floor {floor}",
            s.link,
            s.residual_rms
        );
        assert!(
            *position <= TARGETS.position_mm
                && *orientation <= TARGETS.orientation_deg
                && *bias <= TARGETS.bias_mg,
            "link {}: {position} mm, {orientation}°, {bias} mg",
            s.link
        );
        assert_eq!(s.pass, [true; 3]);
        assert!(z.iter().all(|z| z.abs() <= 5.0), "link {}: {z:?}", s.link);
        assert!(s.error.position_mm < s.nominal_error.position_mm);
        assert!(s.error.orientation_deg < s.nominal_error.orientation_deg);
    }
    assert!(report.all_pass());

    // The demo reuses this file (fresh: newer than the packed FMUs) and its calibrated EKF is
    // within 10 % of the true-sensor EKF on every joint, while the nominal one is visibly
    // worse. Measured (20 s): calibrated/true q̇ 0.993–1.009, q̈ 0.995–1.002; nominal/true q̈
    // 1.15–4.38, geometric mean 2.54 (the sensors sit on 0.2 m brackets: millimetres and
    // degrees of mounting error are a large error of the modelled acceleration).
    assert!(calibration_is_fresh(&ws, &file));
    let out = dir.path().join("demo");
    let d = demo(
        &ws,
        &DemoOptions {
            out_dir: out,
            quiet: true,
            no_pack: true,
            calibration_file: file.clone(),
            ..DemoOptions::default()
        },
    )
    .unwrap();
    assert!(d.calibration.is_none(), "the fresh file was reused");
    assert_eq!(d.calibration_file, file);
    let m = &d.metrics;
    for e in STUDY_ESTIMATORS {
        // ekf_fdi joins the study only with faults.
        assert_eq!(m.estimators.contains_key(e), e != "ekf_fdi", "{e}");
    }
    let (cal, truth, nominal) = (
        &m.estimators[EKF_CALIBRATED],
        &m.estimators[EKF_TRUE],
        &m.estimators[EKF_NOMINAL],
    );
    let mut geo_nominal = 0.0;
    let mut worst_nominal_over_cal: f64 = 0.0;
    for j in 0..7 {
        for (what, c, t) in [
            ("q̇", cal.qd[j].rmse, truth.qd[j].rmse),
            ("q̈", cal.qdd[j].rmse, truth.qdd[j].rmse),
        ] {
            assert!(
                c <= 1.1 * t,
                "joint {}: {what} calibrated {c} vs true {t}",
                j + 1
            );
        }
        geo_nominal += (nominal.qdd[j].rmse / truth.qdd[j].rmse).ln() / 7.0;
        worst_nominal_over_cal = worst_nominal_over_cal.max(nominal.qdd[j].rmse / cal.qdd[j].rmse);
    }
    let geo_nominal = geo_nominal.exp();
    println!(
        "q̈ nominal/true geometric mean {geo_nominal:.3}, worst nominal/calibrated {worst_nominal_over_cal:.3}"
    );
    assert!(geo_nominal > 1.3, "{geo_nominal}");
    assert!(worst_nominal_over_cal > 1.5, "{worst_nominal_over_cal}");
    assert!(
        d.table
            .contains("calibrated within 10 % of true on 7 of 7 joints")
    );
    // The study's fixed-lag smoothers (20 ms): every joint's smoothed q̈ closer to the truth
    // at t − 20 ms than the same filter at t (measured: ekf_true 0.49–0.70, ekf_full 0.51–0.67,
    // kf 0.24–0.31), the others not smoothed, and the table says so.
    for e in STUDY_ESTIMATORS {
        let x = &m.estimators.get(e);
        let smoothed = harness::fmus::STUDY_SMOOTHED.contains(&e);
        if let Some(x) = x {
            assert_eq!(x.qdd_smooth.len(), if smoothed { 7 } else { 0 }, "{e}");
            for j in 0..x.qdd_smooth.len() {
                let r = x.qdd_smooth[j].rmse / x.qdd[j].rmse;
                assert!(r < 0.8, "{e} joint {}: smoothed / filtered q̈ {r}", j + 1);
            }
        }
    }
    assert!(d.table.contains("fixed-lag smoother"));

    // The fault scenario (`demo --fault 4:acc:stuck:3`), 6 s against the same 6 s without:
    // the chain EKF's joints 1–3 do not see link 4's accelerometer (bit-identical errors),
    // joint 4 does (a stuck reading: several times the error); the KF uses no accelerometer.
    let short = |faults: Vec<harness::fault::FaultSpec>, name: &str| {
        demo(
            &ws,
            &DemoOptions {
                out_dir: dir.path().join(name),
                quiet: true,
                no_pack: true,
                calibration_file: file.clone(),
                stop_time: 6.0,
                faults,
                ..DemoOptions::default()
            },
        )
        .unwrap()
    };
    let clean = short(Vec::new(), "clean").metrics;
    let report = short(vec!["4:acc:stuck:3".parse().unwrap()], "faulted");
    // `fault 4:acc:stuck:3: ekf_fdi isolated it at 3.037 s (+37 ms)`: within 50 ms.
    let line = report
        .table
        .lines()
        .find(|l| l.starts_with("fault 4:acc:stuck:3: ekf_fdi isolated it at "))
        .unwrap_or_else(|| panic!("no isolation line in\n{}", report.table));
    let at: f64 = line
        .split("isolated it at ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .unwrap()
        .parse()
        .unwrap();
    assert!((3.0..=3.05).contains(&at), "{line}");
    let faulted = report.metrics;
    for e in [EKF_CALIBRATED, EKF_TRUE] {
        for j in 0..3 {
            assert_eq!(
                faulted.estimators[e].qdd[j].rmse,
                clean.estimators[e].qdd[j].rmse,
                "{e} joint {}",
                j + 1
            );
        }
        let (f, c) = (
            faulted.estimators[e].qdd[3].rmse,
            clean.estimators[e].qdd[3].rmse,
        );
        assert!(f > 3.0 * c, "{e} joint 4: {f} vs {c}");
    }
    for j in 0..7 {
        assert_eq!(
            faulted.estimators["kf"].qdd[j].rmse,
            clean.estimators["kf"].qdd[j].rmse
        );
    }
    assert!(dir.path().join("faulted").join("qdd_joint4.png").is_file());
    // With faults the study adds ekf_fdi (ekf_true with fault detection): it isolates link 4's
    // accelerometer: joint 4 falls back to its encoder-only model and joints 5-7 take its
    // kinematics from it: measured on 6 s 0.73-2.25x the KF (joint 6 the worst, 4.3 rad/s²;
    // 0.85-0.91x on the 20 s study), where ekf_true is at 1.5-11x.
    assert!(!clean.estimators.contains_key("ekf_fdi"));
    for j in 3..7 {
        let (fdi, kf, plain) = (
            faulted.estimators["ekf_fdi"].qdd[j].rmse,
            faulted.estimators["kf"].qdd[j].rmse,
            faulted.estimators[EKF_TRUE].qdd[j].rmse,
        );
        println!(
            "joint {}: ekf_fdi {fdi:.3}, kf {kf:.3}, ekf_true {plain:.3}",
            j + 1
        );
        assert!(
            fdi < 0.5 * plain,
            "joint {}: fdi {fdi}, ekf_true {plain}",
            j + 1
        );
    }
}

/// With the plant's temperature cycle (25 ± 25 °C, period 4π s ≈ 12.6 s) the bias drifts
/// ±25 mg during every 31 s window while the model holds it constant: the residual rises from
/// the noise floor to about √(floor² + (25 mg)²/2) (less what the fit absorbs into the pose
/// and bias), and the errors leave the targets. Measured: residual 0.173–0.190 m/s² (floor
/// 0.057, expected 0.183), every sensor fails a target; worst bias 19 mg, orientation 1.1°,
/// position 5.0 mm.
#[test]
fn the_temperature_cycle_leaves_the_drift_in_the_residual_and_the_errors_grow() {
    let ws = packed_workspace();
    let dir = tempfile::tempdir().unwrap();
    let report = run(&ws, &dir.path().join("calibration.json"), true);
    assert!(report.temperature_cycle);
    let (lo, hi) = report.temperature_range;
    assert!(lo < 0.5 && hi > 49.5, "{lo}..{hi} °C");
    let drift_rms = 25.0 * MG / std::f64::consts::SQRT_2;
    let expected = (noise_floor().powi(2) + drift_rms.powi(2)).sqrt();
    for s in &report.sensors {
        let ratio = s.residual_rms / expected;
        assert!(
            (0.8..1.1).contains(&ratio),
            "link {}: residual {} vs {expected}",
            s.link,
            s.residual_rms
        );
    }
    let worst = |f: fn(&MountingError) -> f64| {
        report
            .sensors
            .iter()
            .map(|s| f(&s.error))
            .fold(0.0, f64::max)
    };
    assert!(worst(|e| e.bias_mg) > 2.0 * TARGETS.bias_mg);
    assert!(worst(|e| e.orientation_deg) > 2.0 * TARGETS.orientation_deg);
    assert!(!report.all_pass());
}

/// The scoring's geometry against closed forms (no FMU).
#[test]
fn mounting_errors_follow_eq_7_and_the_rotation_angle() {
    let pose = SensorPose {
        d: 0.1,
        theta: 0.3,
        r: 0.05,
        alpha: 1.2,
    };
    let base = Mounting {
        pose,
        bias: [0.01, -0.02, 0.03],
    };
    let with = |pose: SensorPose| Mounting { pose, ..base };
    let err = |m: Mounting, obs| MountingError::of(&m, &base, obs);
    // r moves the point along x only: 1 mm.
    let e = err(with(SensorPose { r: 0.051, ..pose }), [true; 3]);
    assert!((e.position_mm - 1.0).abs() < 1e-9 && e.orientation_deg < 1e-9);
    // d moves it along [0, −sin α, cos α]: 2 mm.
    let e = err(with(SensorPose { d: 0.102, ..pose }), [true; 3]);
    assert!((e.position_mm - 2.0).abs() < 1e-9);
    // θ turns about the sensor z axis only: 0.1°, the point does not move.
    let e = err(
        with(SensorPose {
            theta: 0.3 + 0.1f64.to_radians(),
            ..pose
        }),
        [true; 3],
    );
    assert!((e.orientation_deg - 0.1).abs() < 1e-9 && e.position_mm < 1e-12);
    // α turns about the link x axis: the angle is Δα and the point moves by the chord
    // 2 d sin(Δα/2).
    let da = 0.5f64.to_radians();
    let e = err(
        with(SensorPose {
            alpha: 1.2 + da,
            ..pose
        }),
        [true; 3],
    );
    assert!((e.orientation_deg - 0.5).abs() < 1e-9);
    assert!((e.position_mm - 1e3 * 2.0 * 0.1 * (da / 2.0).sin()).abs() < 1e-9);
    // Bias: the norm over the observable axes only, in mg.
    let b = Mounting {
        bias: [0.01 + 3.0 * MG, -0.02 + 4.0 * MG, 0.03 + 12.0 * MG],
        ..base
    };
    assert!((err(b, [true, true, false]).bias_mg - 5.0).abs() < 1e-9);
    assert!((err(b, [true; 3]).bias_mg - 13.0).abs() < 1e-9);
    assert_eq!(err(b, [false; 3]).bias_mg, 0.0);
    let e = err(b, [true; 3]);
    for (a, want) in [3.0, 4.0, 12.0].iter().enumerate() {
        assert!((e.bias_axes_mg[a] - want).abs() < 1e-9);
    }
    assert_eq!(e.passes(&TARGETS), [true, true, false]);
}

/// calibration.ssp's structure from the committed model descriptions (no FMU).
#[test]
fn the_calibration_system_connects_truth_references_and_the_excited_joint() {
    let (traj, plant, est) = (
        workspace_md("JointTrajectory"),
        workspace_md("FlexibleJointArm"),
        workspace_md("JointStateEstimator"),
    );
    let ssd = calibration_ssd(&traj, &plant, &est, &CalibrationSequence::default()).unwrap();
    let names: Vec<&str> = ssd.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(names, ["trajectory", "plant", CALIBRATOR_INSTANCE]);
    // 21 reference lines, 7 × (1 encoder + 3 accelerometer axes + 3 references), the joint.
    assert_eq!(ssd.connections.len(), 21 + 7 * 7 + 1);
    let has = |a: &str, av: &str, b: &str, bv: &str| {
        ssd.connections.iter().any(|c| {
            c.from_instance == a
                && c.from_variable == av
                && c.to_instance == b
                && c.to_variable == bv
        })
    };
    for i in 1..=7 {
        assert!(has(
            "plant",
            &format!("q[{i}]"),
            CALIBRATOR_INSTANCE,
            &format!("q_ref[{i}]")
        ));
        assert!(has(
            "plant",
            &format!("qd[{i}]"),
            CALIBRATOR_INSTANCE,
            &format!("qd_ref[{i}]")
        ));
        assert!(has(
            "plant",
            &format!("qdd[{i}]"),
            CALIBRATOR_INSTANCE,
            &format!("qdd_ref[{i}]")
        ));
        assert!(has(
            "plant",
            &format!("acc[{i}].z"),
            CALIBRATOR_INSTANCE,
            &format!("acc[{i}].z")
        ));
    }
    assert!(has(
        "trajectory",
        "excited_joint",
        CALIBRATOR_INSTANCE,
        "calibration_joint"
    ));
    let cal = &ssd.components[2];
    let joint = cal
        .connectors
        .iter()
        .find(|c| c.name == "calibration_joint")
        .unwrap();
    assert_eq!(joint.connector_type, Some(BaseType::Integer));
    let param = |c: usize, n: &str| {
        ssd.components[c]
            .parameters
            .iter()
            .find(|(m, _)| m == n)
            .map(|(_, v)| v.clone())
    };
    // Enumerations bind as their items' values (`ssv:Integer`): JointTrajectory's mode 3
    // calibration, JointStateEstimator's mode 2 calibrate, calibration.method 1 tracked.
    assert_eq!(param(0, "mode"), Some(ParameterValue::Integer(3)));
    assert_eq!(
        param(0, "calibration.cycles"),
        Some(ParameterValue::Integer(3))
    );
    assert_eq!(
        param(0, "calibration.move_duration"),
        Some(ParameterValue::Real(1.5))
    );
    assert_eq!(
        param(0, "calibration.amplitude[2]"),
        Some(ParameterValue::Real(0.45))
    );
    assert_eq!(
        param(1, "temperature.varying"),
        Some(ParameterValue::Boolean(false))
    );
    assert_eq!(param(1, "seed"), Some(ParameterValue::Integer(1)));
    assert_eq!(param(2, "mode"), Some(ParameterValue::Integer(2)));
    assert_eq!(
        param(2, "calibration.method"),
        Some(ParameterValue::Integer(1))
    );
    // The calibrator's matched filter is the plant's sensor low-pass.
    let cutoff = plant::PlantConfig::default().accelerometer.cutoff_hz;
    assert_eq!(
        param(2, "calibration.sensor_cutoff"),
        Some(ParameterValue::Real(cutoff))
    );
    // 7 × 31 s.
    assert_eq!(CalibrationSequence::default().documented_duration(), 217.0);

    // A model description without a needed variable is named.
    let xml = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../modelDescription/JointStateEstimator.xml"),
    )
    .unwrap()
    .replace("name=\"qdd_ref[4]\"", "name=\"qdd_ref_4\"");
    let broken = ModelDescription::parse(&xml).unwrap();
    let err = calibration_ssd(&traj, &plant, &broken, &CalibrationSequence::default())
        .unwrap_err()
        .to_string();
    assert!(err.contains("qdd_ref[4]"), "{err}");
}

/// The study system from default.ssp (no FMU): the calibrated ekf, a true-sensor and a nominal
/// copy, all fed like the ekf.
#[test]
fn the_study_system_adds_true_and_nominal_ekfs_to_the_default_one() {
    let est = workspace_md("JointStateEstimator");
    let mut default = default_ssd(
        &workspace_md("JointTrajectory"),
        &workspace_md("FlexibleJointArm"),
        &est,
    )
    .unwrap();
    let truth: Vec<(String, f64)> = (1..=7)
        .flat_map(|i| {
            [
                (format!("acc_pose[{i}].d"), 0.01 * i as f64),
                (format!("acc_bias[{i}].y"), 1e-3 * i as f64),
            ]
        })
        .collect();
    bind_estimator_parameters(&mut default, &est, &truth).unwrap();
    let file = Path::new("/some/where/calibration.json");
    let study = study_ssd(&default, file).unwrap();
    let names: Vec<&str> = study.components.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "trajectory",
            "plant",
            "ekf",
            "ekf_true",
            "ekf_nominal",
            "ekf_full",
            "kf",
            "fd_butterworth",
            "fd"
        ]
    );
    let params = |n: &str| {
        study
            .components
            .iter()
            .find(|c| c.name == n)
            .unwrap()
            .parameters
            .clone()
    };
    let ekf_default = default
        .components
        .iter()
        .find(|c| c.name == "ekf")
        .unwrap()
        .parameters
        .clone();
    // The smoothed instances gain `smoother_lag` (and nothing else).
    let smoother = (
        "smoother_lag".to_string(),
        ParameterValue::Real(harness::fmus::STUDY_SMOOTHER_LAG),
    );
    let with_smoother = |p: &[(String, ParameterValue)]| {
        let mut p = p.to_vec();
        p.push(smoother.clone());
        p
    };
    assert_eq!(params("ekf_true"), with_smoother(&ekf_default));
    assert_eq!(
        params("ekf"),
        [
            // estimator = 1: ekf
            ("estimator".to_string(), ParameterValue::Integer(1)),
            (
                "calibration_file".to_string(),
                ParameterValue::String("/some/where/calibration.json".into())
            ),
        ]
    );
    assert_eq!(
        params("ekf_nominal"),
        [("estimator".to_string(), ParameterValue::Integer(1))]
    );
    assert_eq!(
        params("kf"),
        with_smoother(&default.components[3].parameters)
    );
    let inputs = |n: &str| {
        let mut v: Vec<(String, String, String)> = study
            .connections
            .iter()
            .filter(|c| c.to_instance == n)
            .map(|c| {
                (
                    c.from_instance.clone(),
                    c.from_variable.clone(),
                    c.to_variable.clone(),
                )
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(inputs("ekf").len(), 28);
    assert_eq!(inputs("ekf_true"), inputs("ekf"));
    assert_eq!(inputs("ekf_nominal"), inputs("ekf"));
    assert_eq!(inputs("ekf_full"), inputs("ekf"));
    assert_eq!(study.connections.len(), default.connections.len() + 3 * 28);
    // ekf_full: ekf_true's sensors, the full-chain estimator.
    let mut full = params("ekf_full");
    let mut truth = params("ekf_true");
    let kind = |p: &mut Vec<(String, ParameterValue)>| {
        let k = p.iter().position(|(n, _)| n == "estimator").unwrap();
        p.remove(k).1
    };
    assert_eq!(kind(&mut full), ParameterValue::String("ekf_full".into()));
    assert_eq!(kind(&mut truth), ParameterValue::Integer(1));
    assert_eq!(full, truth);
}

/// The cache rule of the demo: a missing, unreadable or older-than-the-FMUs file is stale.
#[test]
fn a_calibration_file_older_than_the_packed_fmus_is_stale() {
    let ws = packed_workspace();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calibration.json");
    assert!(!calibration_is_fresh(&ws, &path), "missing");
    std::fs::write(
        &path,
        "{\"format\": \"qddot-calibration/1\", \"sensors\": []}",
    )
    .unwrap();
    assert!(!calibration_is_fresh(&ws, &path), "incomplete");
    let sensors: Vec<String> = (1..=7)
        .map(|l| {
            format!(
                "{{\"link\": {l}, \"pose\": {{\"d\": 0.1, \"theta\": 0.0, \"r\": 0.0, \"alpha\": 0.0}}, \
                 \"bias\": [0, 0, 0], \"std\": [0, 0, 0, 0, 0, 0, 0], \
                 \"observable\": [true, true, true, true, true, true, true], \"residual_rms\": 0.05}}"
            )
        })
        .collect();
    std::fs::write(
        &path,
        format!(
            "{{\"format\": \"qddot-calibration/1\", \"sensors\": [{}]}}",
            sensors.join(", ")
        ),
    )
    .unwrap();
    assert!(calibration_is_fresh(&ws, &path), "complete and newer");
    let f = std::fs::File::options().write(true).open(&path).unwrap();
    f.set_modified(std::time::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000))
        .unwrap();
    drop(f);
    assert!(!calibration_is_fresh(&ws, &path), "older than the FMUs");
}
