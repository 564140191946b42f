//! Accelerometer pose and bias calibration (paper eqs. 5–7) against independent references:
//! `kinematics::specific_force` for the measurement model, synthetic records with a known
//! truth (noise-free recovery, Monte Carlo spread against the reported std, the plant's own
//! Butterworth filter), and the default flexible-joint plant driven through the calibration
//! sequence, scored against the plant's true mounting and bias.
#![allow(clippy::unwrap_used)] // tests may unwrap (house rule); helpers outside #[test] fns too

use std::f64::consts::{FRAC_PI_2, PI};
use std::time::Instant;

use estimator::calibration::{
    CALIBRATION_FORMAT, CalibratedSensor, CalibrationError, CalibrationFile, CalibrationOptions,
    CalibrationSample, ExcitationGeometry, FeatureFilter, LinkSample, PARAMETER_NAMES,
    SensorCalibration, SensorCalibrator, SensorParameters,
};
use kinematics::{
    Chain, DhJoint, GRAVITY, JointFrame, LinkInertia, SensorPose, Workspace, forward_kinematics,
    presets, specific_force,
};
use nalgebra::{Matrix3, SVector, Vector3};
use plant::{Butterworth2, JointVector, Plant, PlantConfig, PlantInputs, SensorTruth};
use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use trajectory::{CalibrationConfig, HOME, Trajectory, TrajectoryConfig};

/// 1 mg in m/s².
const MG: f64 = 9.81e-3;
const DEG: f64 = PI / 180.0;

fn random_pose(rng: &mut ChaCha8Rng) -> SensorPose {
    SensorPose {
        d: rng.random_range(-0.2..0.2),
        theta: rng.random_range(-3.1..3.1),
        r: rng.random_range(-0.2..0.2),
        alpha: rng.random_range(-3.1..3.1),
    }
}

fn random_vec(rng: &mut ChaCha8Rng, s: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-s..s),
        rng.random_range(-s..s),
        rng.random_range(-s..s),
    )
}

fn gaussian(rng: &mut ChaCha8Rng, sigma: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| sigma * rng.sample::<f64, _>(StandardNormal))
}

/// Specific force of a sensor on link `i` (0-based) plus bias, by the kinematics crate, when
/// only joint `j` moves (at `q_j`, `q̇_j`, `q̈_j`) from the posture `q`.
fn reading_by_kinematics(
    arm: &Chain,
    ws: &mut Workspace,
    q: &SVector<f64, 7>,
    j: usize,
    s: (f64, f64, f64),
    i: usize,
    truth: &SensorParameters,
) -> Vector3<f64> {
    let mut qv = *q;
    qv[j] = s.0;
    let mut qd = SVector::<f64, 7>::zeros();
    let mut qdd = SVector::<f64, 7>::zeros();
    qd[j] = s.1;
    qdd[j] = s.2;
    forward_kinematics(arm, ws, &qv, &qd, &qdd);
    specific_force(arm, ws, i, &truth.pose) + truth.bias
}

/// Eq. 5 in the single-joint form (gravity through the still upstream joints, link pose in
/// the excited joint's frame) against the full forward kinematics, for every pair j ≤ i.
#[test]
fn single_joint_model_matches_kinematics_specific_force() {
    let arm = presets::table_one();
    let mut ws = Workspace::new(7);
    let mut rng = ChaCha8Rng::seed_from_u64(0xca1_0001);
    let mut worst: f64 = 0.0;
    for _ in 0..200 {
        let q = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-2.5..2.5));
        let truth = SensorParameters {
            pose: random_pose(&mut rng),
            bias: random_vec(&mut rng, 0.5),
        };
        for i in 0..7 {
            for j in 0..=i {
                let g =
                    ExcitationGeometry::from_chain(&arm.joints, &arm.gravity, q.as_slice(), j, i)
                        .unwrap();
                let s = CalibrationSample {
                    q: rng.random_range(-3.0..3.0),
                    qd: rng.random_range(-3.0..3.0),
                    qdd: rng.random_range(-20.0..20.0),
                    acc: Vector3::zeros(),
                };
                let expected =
                    reading_by_kinematics(&arm, &mut ws, &q, j, (s.q, s.qd, s.qdd), i, &truth);
                worst = worst.max((truth.predict(&g, &s) - expected).amax());
            }
        }
    }
    assert!(worst < 1e-11, "worst difference {worst:e} m/s²");
}

/// The fully tracked form against the kinematics crate for arbitrary motions of all joints.
#[test]
fn link_model_matches_kinematics_specific_force() {
    let arm = presets::table_one();
    let mut ws = Workspace::new(7);
    let mut rng = ChaCha8Rng::seed_from_u64(0xca1_0002);
    let mut worst: f64 = 0.0;
    for _ in 0..500 {
        let q = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-2.5..2.5));
        let qd = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-2.0..2.0));
        let qdd = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-10.0..10.0));
        forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
        for i in 0..7 {
            let truth = SensorParameters {
                pose: random_pose(&mut rng),
                bias: random_vec(&mut rng, 0.5),
            };
            let s = LinkSample::from_motion(ws.link(i), &arm.gravity, Vector3::zeros());
            let expected = specific_force(&arm, &ws, i, &truth.pose) + truth.bias;
            worst = worst.max((truth.predict_link(&s) - expected).amax());
        }
    }
    assert!(worst < 1e-11, "worst difference {worst:e} m/s²");
}

/// Calibration-like motion of one joint: `q = q_home + A sin(ω t)` with a still phase.
fn motion(t: f64, home: f64, amp: f64) -> (f64, f64, f64) {
    let w = 2.0;
    if t < 1.0 {
        return (home, 0.0, 0.0);
    }
    let u = t - 1.0;
    (
        home + amp * (w * u).sin(),
        amp * w * (w * u).cos(),
        -amp * w * w * (w * u).sin(),
    )
}

/// Feeds `cal` with the windows `joints` (0-based) for a sensor on link `i`, readings by the
/// kinematics crate plus Gaussian noise `sigma`, `n` samples at 1 kHz per window.
#[allow(clippy::too_many_arguments)]
fn feed_synthetic(
    cal: &mut SensorCalibrator,
    arm: &Chain,
    joints: &[usize],
    i: usize,
    truth: &SensorParameters,
    n: usize,
    sigma: f64,
    rng: &mut ChaCha8Rng,
) {
    let mut ws = Workspace::new(7);
    let home = SVector::<f64, 7>::from(HOME);
    for &j in joints {
        cal.begin_window(
            ExcitationGeometry::from_chain(&arm.joints, &arm.gravity, home.as_slice(), j, i)
                .unwrap(),
        )
        .unwrap();
        for k in 0..n {
            let (q, qd, qdd) = motion(k as f64 * 1e-3, HOME[j], 1.0);
            let acc = reading_by_kinematics(arm, &mut ws, &home, j, (q, qd, qdd), i, truth)
                + gaussian(rng, sigma);
            cal.push(&CalibrationSample { q, qd, qdd, acc }).unwrap();
        }
    }
}

fn nominal_of(truth: &SensorParameters) -> SensorParameters {
    SensorParameters {
        pose: SensorPose {
            d: truth.pose.d - 0.003,
            theta: truth.pose.theta + 2.0 * DEG,
            r: truth.pose.r + 0.004,
            alpha: truth.pose.alpha - 1.5 * DEG,
        },
        bias: Vector3::zeros(),
    }
}

/// Noise-free readings from the kinematics crate: starting from a nominal pose a few mm and
/// degrees off, every parameter comes back to round-off.
#[test]
fn noise_free_record_recovers_the_truth_from_the_nominal_pose() {
    let arm = presets::table_one();
    let mut rng = ChaCha8Rng::seed_from_u64(0xca1_0003);
    for (i, pose) in [
        (
            1,
            SensorPose {
                d: 0.12,
                theta: FRAC_PI_2 + 0.03,
                r: 0.05,
                alpha: -FRAC_PI_2 + 0.02,
            },
        ),
        (
            3,
            SensorPose {
                d: 0.15,
                theta: -FRAC_PI_2 + 0.04,
                r: 0.04,
                alpha: FRAC_PI_2 - 0.01,
            },
        ),
        (
            5,
            SensorPose {
                d: 0.05,
                theta: 0.01,
                r: 0.06,
                alpha: -FRAC_PI_2 - 0.03,
            },
        ),
    ] {
        let truth = SensorParameters {
            pose,
            bias: Vector3::new(0.02, -0.03, 0.01),
        };
        let mut cal = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
        feed_synthetic(&mut cal, &arm, &[i], i, &truth, 8000, 0.0, &mut rng);
        let c = cal.solve(&nominal_of(&truth)).unwrap();
        let err = c.parameters().to_vector() - truth.to_vector();
        assert!(err.amax() < 1e-8, "link {}: error {err}", i + 1);
        assert_eq!(c.observable, [true; 7], "link {}", i + 1);
        assert!(c.residual_rms < 1e-6, "rms {}", c.residual_rms);
    }
}

/// A sensor offset along its joint axis (α_S = 0): `d_S` never enters the model of its own
/// joint's excitation, so it is reported unobservable and left exactly at the prior while the
/// other six parameters are recovered; the upstream joint's window (perpendicular axis) makes
/// it observable.
#[test]
fn offset_along_the_joint_axis_needs_the_upstream_window() {
    let arm = presets::table_one();
    let mut rng = ChaCha8Rng::seed_from_u64(0xca1_0004);
    let truth = SensorParameters {
        pose: SensorPose {
            d: -0.096,
            theta: 0.02,
            r: 0.062,
            alpha: 0.0,
        },
        bias: Vector3::new(0.01, 0.02, -0.015),
    };
    let mut nominal = nominal_of(&truth);
    nominal.pose.alpha = 0.0;
    let link = 2;
    let mut own = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
    feed_synthetic(&mut own, &arm, &[link], link, &truth, 8000, 0.0, &mut rng);
    let c = own.solve(&nominal).unwrap();
    assert_eq!(c.observable, [false, true, true, true, true, true, true]);
    assert_eq!(c.pose.d, nominal.pose.d, "left at the prior");
    let err = c.parameters().to_vector() - truth.to_vector();
    assert!(err.remove_row(0).amax() < 1e-8, "{err}");
    let mut both = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
    feed_synthetic(
        &mut both,
        &arm,
        &[link - 1, link],
        link,
        &truth,
        8000,
        0.0,
        &mut rng,
    );
    let c = both.solve(&nominal).unwrap();
    assert_eq!(c.observable, [true; 7]);
    let err = c.parameters().to_vector() - truth.to_vector();
    assert!(err.amax() < 1e-8, "{err}");
}

/// Over 300 seeded noise realisations (white, σ = 0.05 m/s², the model's own assumption; two
/// windows of 3 s at 200 Hz) the spread of each estimate matches the std the solver reports.
#[test]
fn reported_std_matches_monte_carlo_spread() {
    let arm = presets::table_one();
    let mut rng = ChaCha8Rng::seed_from_u64(0xca1_0005);
    let truth = SensorParameters {
        pose: SensorPose {
            d: 0.12,
            theta: FRAC_PI_2 + 0.03,
            r: 0.05,
            alpha: -FRAC_PI_2 + 0.02,
        },
        bias: Vector3::new(0.02, -0.03, 0.01),
    };
    // Noise-free readings once (kinematics crate), fresh noise per trial.
    let home = SVector::<f64, 7>::from(HOME);
    let mut ws = Workspace::new(7);
    let record: Vec<(ExcitationGeometry, Vec<CalibrationSample>)> = [0, 1]
        .iter()
        .map(|&j| {
            let g =
                ExcitationGeometry::from_chain(&arm.joints, &arm.gravity, home.as_slice(), j, 1)
                    .unwrap();
            let samples = (0..600)
                .map(|k| {
                    let (q, qd, qdd) = motion(k as f64 * 5e-3, HOME[j], 1.0);
                    let acc =
                        reading_by_kinematics(&arm, &mut ws, &home, j, (q, qd, qdd), 1, &truth);
                    CalibrationSample { q, qd, qdd, acc }
                })
                .collect();
            (g, samples)
        })
        .collect();
    let trials = 300;
    let mut sum_sq = [0.0; 7];
    let mut mean_std = [0.0; 7];
    // A vague prior, so that the reported std is the data's alone (frequentist comparison).
    let options = CalibrationOptions {
        prior_std: [1.0; 7],
        ..Default::default()
    };
    for _ in 0..trials {
        let mut cal = SensorCalibrator::new(options).unwrap();
        for (g, samples) in &record {
            cal.begin_window(*g).unwrap();
            for s in samples {
                let noisy = CalibrationSample {
                    acc: s.acc + gaussian(&mut rng, 0.05),
                    ..*s
                };
                cal.push(&noisy).unwrap();
            }
        }
        let c = cal.solve(&nominal_of(&truth)).unwrap();
        assert_eq!(c.observable, [true; 7]);
        let err = c.parameters().to_vector() - truth.to_vector();
        for p in 0..7 {
            sum_sq[p] += err[p] * err[p];
            mean_std[p] += c.std[p] / trials as f64;
        }
    }
    for p in 0..7 {
        let spread = (sum_sq[p] / trials as f64).sqrt();
        let ratio = spread / mean_std[p];
        println!(
            "{:>5}: Monte Carlo RMS error / reported std = {ratio:.3}",
            PARAMETER_NAMES[p]
        );
        // The RMS of 300 draws is within ±12 % of the true std at about 3 sigma.
        assert!(
            (0.85..1.15).contains(&ratio),
            "{}: Monte Carlo RMS error {spread:e} vs reported std {:e} (ratio {ratio:.3})",
            PARAMETER_NAMES[p],
            mean_std[p]
        );
    }
}

/// A reading filtered by the plant's own Butterworth (an independent implementation) is
/// matched exactly by filtering the features; without the matched filter a fast motion (here
/// with a 120 Hz component, like a ringing joint) biases the lever arm.
#[test]
fn feature_filter_matches_the_sensor_low_pass() {
    let arm = presets::table_one();
    let mut ws = Workspace::new(7);
    let home = SVector::<f64, 7>::from(HOME);
    let truth = SensorParameters {
        pose: SensorPose {
            d: 0.15,
            theta: -FRAC_PI_2 + 0.04,
            r: 0.04,
            alpha: FRAC_PI_2 - 0.01,
        },
        bias: Vector3::new(0.01, -0.02, 0.03),
    };
    let h = 1e-4;
    let lpf = Butterworth2::new(300.0, h);
    let options = |filter: bool| CalibrationOptions {
        feature_filter: filter.then_some(FeatureFilter {
            cutoff_hz: 300.0,
            sample_period: h,
        }),
        decimation: 10,
        ..Default::default()
    };
    let mut matched = SensorCalibrator::new(options(true)).unwrap();
    let mut unmatched = SensorCalibrator::new(options(false)).unwrap();
    for j in [2, 3] {
        let g = ExcitationGeometry::from_chain(&arm.joints, &arm.gravity, home.as_slice(), j, 3)
            .unwrap();
        matched.begin_window(g).unwrap();
        unmatched.begin_window(g).unwrap();
        let mut state = [[0.0; 2]; 3];
        for k in 0..60_000 {
            let t = k as f64 * h;
            let (mut q, mut qd, mut qdd) = motion(t, HOME[j], 0.8);
            let wr = 2.0 * PI * 120.0;
            q += 2e-5 * (wr * t).sin();
            qd += 2e-5 * wr * (wr * t).cos();
            qdd -= 2e-5 * wr * wr * (wr * t).sin();
            let a = reading_by_kinematics(&arm, &mut ws, &home, j, (q, qd, qdd), 3, &truth);
            if k == 0 {
                for ax in 0..3 {
                    state[ax] = lpf.steady_state(a[ax]);
                }
            }
            let acc = Vector3::from_fn(|ax, _| lpf.step(&mut state[ax], a[ax]));
            let s = CalibrationSample { q, qd, qdd, acc };
            matched.push(&s).unwrap();
            unmatched.push(&s).unwrap();
        }
    }
    let nominal = nominal_of(&truth);
    let c = matched.solve(&nominal).unwrap();
    let err = (c.pose.position() - truth.pose.position()).norm();
    assert!(err < 1e-6, "matched filter: position error {err:e} m");
    let c = unmatched.solve(&nominal).unwrap();
    let err = (c.pose.position() - truth.pose.position()).norm();
    assert!(
        err > 1e-4,
        "unmatched filter: position error only {err:e} m"
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let mut cal = SensorCalibrator::new(CalibrationOptions::default()).unwrap();
    let s = CalibrationSample {
        q: 0.1,
        qd: 0.2,
        qdd: 0.3,
        acc: Vector3::new(0.0, 0.0, 9.81),
    };
    assert_eq!(cal.push(&s), Err(CalibrationError::NoWindow));
    cal.begin_window(ExcitationGeometry::default()).unwrap();
    let bad = CalibrationSample { qd: f64::NAN, ..s };
    assert!(matches!(
        cal.push(&bad),
        Err(CalibrationError::NonFinite { .. })
    ));
    assert_eq!(cal.samples(), 0, "a rejected sample is not counted");
    cal.push(&s).unwrap();
    let nominal = SensorParameters {
        pose: SensorPose {
            d: 0.0,
            theta: 0.0,
            r: 0.05,
            alpha: 0.0,
        },
        bias: Vector3::zeros(),
    };
    assert_eq!(
        cal.solve(&nominal),
        Err(CalibrationError::TooFewSamples {
            samples: 1,
            needed: 3
        })
    );
    let arm = presets::table_one();
    let q = SVector::<f64, 7>::from(HOME);
    assert!(matches!(
        ExcitationGeometry::from_chain(&arm.joints, &arm.gravity, q.as_slice(), 3, 2),
        Err(CalibrationError::InvalidJoint {
            joint: 3,
            link: 2,
            n: 7
        })
    ));
    let mut o = CalibrationOptions::default();
    o.prior_std[2] = 0.0;
    assert!(matches!(
        SensorCalibrator::new(o),
        Err(CalibrationError::InvalidOption {
            option: "prior_std",
            ..
        })
    ));
    let o = CalibrationOptions {
        feature_filter: Some(FeatureFilter {
            cutoff_hz: 600.0,
            sample_period: 1e-3,
        }),
        ..Default::default()
    };
    assert!(matches!(
        SensorCalibrator::new(o),
        Err(CalibrationError::InvalidOption {
            option: "feature_filter.cutoff_hz",
            ..
        })
    ));
}

/// The file has exactly the agreed shape (the estimator FMU reads `link`, `pose.{d, theta,
/// r, alpha}`, `bias`) and survives a round trip; bad files are rejected.
#[test]
fn calibration_file_has_the_agreed_json_shape() {
    let sensors: Vec<CalibratedSensor> = (1..=7)
        .map(|link| CalibratedSensor {
            link,
            pose: SensorPose {
                d: 0.01 * link as f64,
                theta: 0.1,
                r: 0.05,
                alpha: -0.2,
            },
            bias: [0.01, -0.02, 0.03],
            std: [1e-4, 1e-3, 1e-4, 1e-3, 1e-4, 1e-4, 1e-4],
            observable: [true, true, true, true, false, true, true],
            residual_rms: 0.056,
        })
        .collect();
    let file = CalibrationFile::new(sensors);
    let text = file.to_json().unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], CALIBRATION_FORMAT);
    assert_eq!(CALIBRATION_FORMAT, "qddot-calibration/1");
    let s = &v["sensors"];
    assert_eq!(s.as_array().unwrap().len(), 7);
    assert_eq!(s[2]["link"], 3);
    let pose = s[2]["pose"].as_object().unwrap();
    let mut keys: Vec<&str> = pose.keys().map(String::as_str).collect();
    keys.sort_unstable();
    assert_eq!(keys, ["alpha", "d", "r", "theta"]);
    assert_eq!(s[2]["pose"]["d"], 0.03);
    assert_eq!(s[2]["bias"], serde_json::json!([0.01, -0.02, 0.03]));
    assert_eq!(s[2]["std"].as_array().unwrap().len(), 7);
    assert_eq!(s[2]["observable"][4], false);
    assert_eq!(s[2]["residual_rms"], 0.056);
    assert_eq!(CalibrationFile::from_json(&text).unwrap(), file);
    let wrong = text.replace("qddot-calibration/1", "qddot-calibration/2");
    assert!(CalibrationFile::from_json(&wrong).is_err());
    let mut dup = file.clone();
    dup.sensors[1].link = 1;
    assert!(dup.validate().is_err());
}

/// The link numbers of a calibration file are checked against the reader's joint count n:
/// 1..=n, each at most once; without n, against 1..=12.
#[test]
fn calibration_file_links_are_checked_against_the_joint_count() {
    let sensor = |link| CalibratedSensor {
        link,
        pose: SensorPose::from_position([0.0, 0.2, 0.0], 0.0),
        bias: [0.0; 3],
        std: [1e-3; 7],
        observable: [true; 7],
        residual_rms: 0.05,
    };
    let twelve = CalibrationFile::new((1..=12).map(sensor).collect());
    let text = twelve.to_json().unwrap();
    assert_eq!(CalibrationFile::from_json(&text).unwrap(), twelve);
    assert_eq!(CalibrationFile::from_json_for(&text, 12).unwrap(), twelve);
    let e = CalibrationFile::from_json_for(&text, 7).unwrap_err();
    assert_eq!(e.to_string(), "sensor link 8 is out of 1..=7 or repeated");
    // A three-joint reader takes links 1..3 in any order, and no link 0.
    let three = CalibrationFile::new(vec![sensor(3), sensor(1)]);
    three.validate_for(3).unwrap();
    let e = CalibrationFile::new(vec![sensor(0)])
        .validate_for(3)
        .unwrap_err();
    assert_eq!(e.to_string(), "sensor link 0 is out of 1..=3 or repeated");
    let e = CalibrationFile::new(vec![sensor(13)])
        .validate()
        .unwrap_err();
    assert_eq!(e.to_string(), "sensor link 13 is out of 1..=12 or repeated");
}

/// A random N-joint DH chain with offsets (the inertias do not enter the kinematics).
fn random_chain<const N: usize>(rng: &mut ChaCha8Rng) -> Chain {
    Chain {
        joints: (0..N)
            .map(|_| {
                JointFrame::Dh(DhJoint {
                    a: rng.random_range(-0.3..0.3),
                    alpha: rng.random_range(-3.1..3.1),
                    d: rng.random_range(-0.4..0.4),
                    theta_offset: rng.random_range(-3.1..3.1),
                })
            })
            .collect(),
        links: vec![
            LinkInertia {
                mass: 1.0,
                com: Vector3::zeros(),
                inertia_com: Matrix3::identity() * 0.01,
            };
            N
        ],
        rotor_inertia: vec![0.0; N],
        gravity: GRAVITY,
    }
}

/// `ExcitationGeometry::from_chain` against forward kinematics on random chains of N joints:
/// with the excited joint j at `θ_j = 0`, `g_j = ^0R_jᵀ g`, `^jR_i = ^0R_jᵀ ^0R_i` and
/// `^jp_i = ^0R_jᵀ (^0p_i − ^0p_j)`.
fn excitation_geometry_matches_forward_kinematics<const N: usize>(rng: &mut ChaCha8Rng) {
    let dh_chain = random_chain::<N>(rng);
    let q: Vec<f64> = (0..N).map(|_| rng.random_range(-3.0..3.0)).collect();
    let zero = vec![0.0; N];
    let mut ws = Workspace::new(N);
    // The same chain as DH joints and as placements (what a URDF gives).
    for chain in [dh_chain.clone(), dh_chain.to_placements()] {
        for j in 0..N {
            let mut at_zero = q.clone();
            at_zero[j] = -chain.joints[j].theta_offset();
            forward_kinematics(&chain, &mut ws, &at_zero, &zero, &zero);
            let frame_j = ws.link(j);
            let r_j = frame_j.rotation_to_base.matrix();
            for i in j..N {
                let g = ExcitationGeometry::from_chain(&chain.joints, &chain.gravity, &q, j, i)
                    .unwrap();
                let link = ws.link(i);
                let gravity = r_j.transpose() * chain.gravity;
                let rotation = r_j.transpose() * link.rotation_to_base.matrix();
                let origin = r_j.transpose() * (link.position - frame_j.position);
                assert!(
                    (g.gravity - gravity).norm() < 1e-12,
                    "n = {N}, j = {j}, i = {i}"
                );
                assert!(
                    (g.link_rotation - rotation).norm() < 1e-12,
                    "n = {N}, j = {j}, i = {i}"
                );
                assert!(
                    (g.link_origin - origin).norm() < 1e-12,
                    "n = {N}, j = {j}, i = {i}"
                );
                assert_eq!(g.theta_offset, chain.joints[j].theta_offset());
            }
        }
    }
    let chain = dh_chain;
    // A posture of another length is refused.
    assert_eq!(
        ExcitationGeometry::from_chain(&chain.joints, &chain.gravity, &q[1..], 0, 0),
        Err(CalibrationError::PostureLength { len: N - 1, n: N })
    );
}

#[test]
fn excitation_geometry_of_3_and_12_joint_chains() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_00c3);
    for _ in 0..20 {
        excitation_geometry_matches_forward_kinematics::<3>(&mut rng);
        excitation_geometry_matches_forward_kinematics::<12>(&mut rng);
    }
}

// ------------------------------------------------------------------ the plant

/// Calibrators of the seven sensors fed in three ways from one plant run.
struct PlantRun {
    /// The paper's procedure: each sensor's own joint, samples `(q_j, q̇_j, q̈_j)`.
    own: Vec<SensorCalibration>,
    /// Own joint plus the upstream joint's window (makes `d_S` observable when `α_S ≈ 0`).
    own_and_upstream: Vec<SensorCalibration>,
    /// Every joint tracked (link motion by forward kinematics of the plant's true q, q̇, q̈),
    /// over the windows of joints 1..i.
    tracked: Vec<SensorCalibration>,
    truth: SensorTruth,
    duration: f64,
    wall: f64,
}

/// The calibration sequence used for the assertions: faster quarter moves (1.5 s instead of
/// 2 s), three cycles instead of two and amplitudes at the excursion limits where velocity
/// allows, 217 s in all (the default, 175 s, leaves link 4 at about 1.4 mm in the tracked
/// mode and 2 mm in the paper's; see the report printed by the tests).
fn assertion_sequence() -> CalibrationConfig {
    CalibrationConfig {
        amplitude: vec![0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0],
        quarter_move_duration: 1.5,
        cycles: 3,
        ..CalibrationConfig::default()
    }
}

/// Drives the plant through the calibration sequence: references at 1 kHz (held over each
/// millisecond, as a 1 kHz master does), the plant sampled at its internal 10 kHz, the
/// features filtered by the sensor's 300 Hz low-pass and decimated to 1 kHz.
fn run_plant(pc: PlantConfig, cc: CalibrationConfig) -> PlantRun {
    let wall = Instant::now();
    let mut plant = Plant::new(pc).unwrap();
    let traj = Trajectory::new(TrajectoryConfig::Calibration(cc)).unwrap();
    let schedule = traj.calibration_schedule().unwrap().to_vec();
    let duration = traj.duration().unwrap();
    let h = 1e-4;
    let per_input = 10;
    let options = CalibrationOptions {
        feature_filter: Some(FeatureFilter {
            cutoff_hz: 300.0,
            sample_period: h,
        }),
        decimation: per_input,
        ..Default::default()
    };
    let new = || -> [SensorCalibrator; 7] {
        std::array::from_fn(|_| SensorCalibrator::new(options).unwrap())
    };
    let (mut own, mut both, mut tracked) = (new(), new(), new());
    let chain = plant.chain().clone();
    let mut ws = Workspace::new(7);
    let mut window = None;
    let steps = (duration / h).round() as usize;
    for k in 0..steps {
        if k % per_input == 0 {
            let r = traj.reference(plant.time()).unwrap();
            plant
                .set_inputs(&PlantInputs {
                    q_d: JointVector::from_column_slice(&r.q),
                    qd_d: JointVector::from_column_slice(&r.qd),
                    qdd_d: JointVector::from_column_slice(&r.qdd),
                    tau_ext: JointVector::zeros(7),
                })
                .unwrap();
        }
        plant.step(h).unwrap();
        let o = plant.outputs();
        let Some(j) = schedule
            .iter()
            .find(|w| o.time >= w.start && o.time < w.end)
            .map(|w| w.joint)
        else {
            continue;
        };
        let begins = window != Some(j);
        window = Some(j);
        let sample = |i: usize| CalibrationSample {
            q: o.q[j],
            qd: o.qd[j],
            qdd: o.qdd[j],
            acc: o.acc[i],
        };
        if begins {
            // The still posture at the start of the window fixes the geometry (eq. 5).
            let g = |i| {
                ExcitationGeometry::from_chain(&chain.joints, &chain.gravity, o.q.as_slice(), j, i)
                    .unwrap()
            };
            own[j].begin_window(g(j)).unwrap();
            both[j].begin_window(g(j)).unwrap();
            if j + 1 < 7 {
                both[j + 1].begin_window(g(j + 1)).unwrap();
            }
        }
        own[j].push(&sample(j)).unwrap();
        both[j].push(&sample(j)).unwrap();
        if j + 1 < 7 {
            both[j + 1].push(&sample(j + 1)).unwrap();
        }
        forward_kinematics(&chain, &mut ws, &o.q, &o.qd, &o.qdd);
        for (i, cal) in tracked.iter_mut().enumerate().skip(j) {
            if begins {
                cal.restart_filter();
            }
            let s = LinkSample::from_motion(ws.link(i), &chain.gravity, o.acc[i]);
            cal.push_link(&s).unwrap();
        }
    }
    let truth = plant.truth().clone();
    let solve = |cals: &[SensorCalibrator; 7]| -> Vec<SensorCalibration> {
        (0..7)
            .map(|i| {
                let nominal = SensorParameters {
                    pose: truth.nominal_poses[i],
                    bias: Vector3::zeros(),
                };
                cals[i].solve(&nominal).unwrap()
            })
            .collect()
    };
    PlantRun {
        own: solve(&own),
        own_and_upstream: solve(&both),
        tracked: solve(&tracked),
        truth: truth.clone(),
        duration,
        wall: wall.elapsed().as_secs_f64(),
    }
}

/// Position \[m\], orientation \[rad\] and bias (largest axis) \[m/s²\] errors.
fn errors(c: &SensorCalibration, truth: &SensorTruth, i: usize) -> (f64, f64, f64) {
    let t = &truth.true_poses[i];
    let position = (c.pose.position() - t.position()).norm();
    let angle = (t.rotation().inverse() * c.pose.rotation()).angle();
    let bias = (c.bias - truth.bias[i]).amax();
    (position, angle, bias)
}

fn print_table(title: &str, results: &[SensorCalibration], truth: &SensorTruth) {
    println!("{title}");
    println!(
        "  link | pos err [mm] | ang err [deg] | bias err [mg] | rms [m/s2] | observable (d th r al bx by bz) | std d,r [mm] th,al [deg] b [mg]"
    );
    for (i, c) in results.iter().enumerate() {
        let (p, a, b) = errors(c, truth, i);
        let obs: String = c
            .observable
            .iter()
            .map(|&o| if o { '1' } else { '0' })
            .collect();
        println!(
            "  {:>4} | {:>12.3} | {:>13.3} | {:>13.3} | {:>10.4} | {:>31} | {:.2},{:.2} {:.3},{:.3} {:.2},{:.2},{:.2}",
            i + 1,
            p * 1e3,
            a / DEG,
            b / MG,
            c.residual_rms,
            obs,
            c.std[0] * 1e3,
            c.std[2] * 1e3,
            c.std[1] / DEG,
            c.std[3] / DEG,
            c.std[4] / MG,
            c.std[5] / MG,
            c.std[6] / MG,
        );
    }
}

/// The default plant (true poses off nominal, noise on) with the temperature held at 25 °C:
/// every sensor within 1 mm, 0.2° and 2 mg of the truth when every joint is tracked, the
/// structural limits of the paper's single-joint procedure reported as such.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "simulates 217 s of the plant at 10 kHz (≈ 20 s in release, far longer in debug): cargo test --release"
)]
fn default_plant_calibration_meets_the_accuracy_targets() {
    let mut pc = PlantConfig::default();
    pc.temperature.varying = false;
    let run = run_plant(pc, assertion_sequence());
    println!(
        "calibration sequence {:.0} s simulated (default sequence: {:.0} s), wall {:.1} s",
        run.duration,
        Trajectory::new(TrajectoryConfig::Calibration(CalibrationConfig::default()))
            .unwrap()
            .duration()
            .unwrap(),
        run.wall
    );
    print_table("paper, own joint only:", &run.own, &run.truth);
    print_table(
        "paper, own + upstream joint:",
        &run.own_and_upstream,
        &run.truth,
    );
    print_table("every joint tracked:", &run.tracked, &run.truth);
    let truth = &run.truth;
    for i in 0..7 {
        let link = i + 1;
        // Tracked: the brief's targets. Link 1 turns about the vertical: gravity is constant in
        // its frame, so its tilt (θ_S, α_S, both tilts at α_S = π/2) and the two horizontal
        // bias components are told apart only by the weak motion terms; those biases must be
        // reported unobservable and left at the prior (0), the tilt then follows from it.
        let c = &run.tracked[i];
        let (p, a, b) = errors(c, truth, i);
        assert!(
            p < 1e-3,
            "tracked, link {link}: position error {:.3} mm",
            p * 1e3
        );
        assert!(
            a < 0.2 * DEG,
            "tracked, link {link}: angle error {:.3} deg",
            a / DEG
        );
        if i == 0 {
            assert_eq!(c.observable, [true, true, true, true, false, true, false]);
            assert_eq!((c.bias.x, c.bias.z), (0.0, 0.0), "left at the prior");
            let by = (c.bias.y - truth.bias[0].y).abs();
            assert!(
                by < 2.0 * MG,
                "tracked, link 1: b_y error {:.3} mg",
                by / MG
            );
        } else {
            assert_eq!(c.observable, [true; 7], "tracked, link {link}");
            assert!(
                b < 2.0 * MG,
                "tracked, link {link}: bias error {:.3} mg",
                b / MG
            );
        }
        // Own joint only: the offset along the joint axis is unobservable when α_S ≈ 0
        // (links 3, 5, 7) and stays at the nominal value.
        let c = &run.own[i];
        let along_axis = truth.nominal_poses[i].alpha.abs() < 0.1;
        assert_eq!(c.observable[0], !along_axis, "own joint, link {link}: d_S");
        if along_axis {
            assert_eq!(c.pose.d, truth.nominal_poses[i].d);
        }
        // Own + upstream: everything but link 1's degenerate pair observable; the "still"
        // joints of the flexible arm move by up to 4e-4 rad, which the single-joint model
        // ignores: 2 mm instead of 1 mm.
        let c = &run.own_and_upstream[i];
        let (p, a, b) = errors(c, truth, i);
        assert!(
            p < 2e-3,
            "own + upstream, link {link}: position error {:.3} mm",
            p * 1e3
        );
        assert!(
            a < 0.2 * DEG,
            "own + upstream, link {link}: angle error {:.3} deg",
            a / DEG
        );
        if i > 0 {
            assert!(
                b < 2.0 * MG,
                "own + upstream, link {link}: bias error {:.3} mg",
                b / MG
            );
        }
    }
}

/// With the paper's temperature cycle (25 ± 25 °C, period 12.6 s) the 0 g offset drifts by
/// ±25 mg during every window: the constant-bias model does not hold. Printed, not asserted
/// tight; asserted: the misfit shows in the residual, and the bias estimate stays inside the
/// drift envelope.
#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "simulates 217 s of the plant at 10 kHz (≈ 20 s in release, far longer in debug): cargo test --release"
)]
fn temperature_cycle_shows_in_the_residual() {
    let run = run_plant(PlantConfig::default(), assertion_sequence());
    print_table(
        "temperature cycle on, every joint tracked:",
        &run.tracked,
        &run.truth,
    );
    print_table(
        "temperature cycle on, paper own + upstream:",
        &run.own_and_upstream,
        &run.truth,
    );
    for (i, c) in run.tracked.iter().enumerate() {
        // Noise alone gives 0.057 m/s² (held temperature).
        assert!(
            c.residual_rms > 0.08,
            "link {}: rms {}",
            i + 1,
            c.residual_rms
        );
        let (_, _, b) = errors(c, &run.truth, i);
        assert!(b < 27.0 * MG, "link {}: bias error {:.1} mg", i + 1, b / MG);
    }
}
