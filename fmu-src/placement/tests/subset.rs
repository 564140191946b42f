//! Sensors on a subset of the links (issue 14 item 3): a joint no sensor sees is predicted as
//! the encoder-only KF (checked against the KF's Riccati solved here), the optimiser places
//! sensors on the listed links only (an unlisted link needs no admissible pose), and the
//! ranking is a greedy forward selection over the placed sensors.

// Per-joint arrays side by side.
#![allow(clippy::needless_range_loop)]

use kinematics::RobotPreset;
use nalgebra::{DMatrix, Vector3};
use placement::{
    Estimator, JointRange, Mounting, Noise, PlacementError, Predictor, Robot, SearchOptions,
    objective, optimise_links, rank_links, riccati, sample_motions,
};

fn preset_robot(p: RobotPreset) -> Robot {
    let c = p.chain();
    let l = p.joint_limits();
    Robot {
        joints: c.joints.clone(),
        ranges: (0..7)
            .map(|i| JointRange {
                lower: l.q_min[i],
                upper: l.q_max[i],
                velocity: l.qd_max[i],
                acceleration: l.qdd_max[i],
            })
            .collect(),
        gravity: c.gravity,
        link_names: (1..=7).map(|i| format!("link{i}")).collect(),
        collision: Vec::new(),
    }
}

fn default_points(p: RobotPreset) -> Vec<Vector3<f64>> {
    robot::model::default_layout(&p.chain())
        .iter()
        .map(|s| s.position())
        .collect()
}

/// The encoder-only KF's steady-state q̈ σ: the DARE of the constant-jerk block with the
/// encoder row alone, at the KF's snap density.
fn kf_sigma(nz: &Noise) -> f64 {
    let f = DMatrix::from_column_slice(4, 4, estimator::discrete::transition::<4>(nz.h).as_slice());
    let q = DMatrix::from_column_slice(
        4,
        4,
        estimator::discrete::process_noise::<4>(nz.h, nz.snap_kf).as_slice(),
    );
    let t = nz.encoder_lag;
    let h = DMatrix::from_row_slice(1, 4, &[1.0, -t, t * t, -t * t * t]);
    let d = riccati::constant_jerk_scaling(1, nz.h);
    let (fs, qs, hs) = riccati::scale(&d, &f, &q, &h);
    let (_, post) = riccati::steady_state(&fs, &qs, &hs, &[nz.sigma_q.powi(2)]).expect("dare");
    (post[(2, 2)] / (d[2] * d[2])).sqrt()
}

fn small_search() -> SearchOptions {
    SearchOptions {
        directions: 16,
        shells: 2,
        sweeps: 2,
        search_motions: 3,
        ..SearchOptions::default()
    }
}

#[test]
fn joints_no_sensor_sees_are_predicted_as_the_kf() {
    let robot = preset_robot(RobotPreset::TableOne);
    let pts = default_points(RobotPreset::TableOne);
    let nz = Noise::default();
    let kf = kf_sigma(&nz);
    // Sensors on links 2, 4, 6.
    let layout: Vec<Option<Vector3<f64>>> =
        (0..7).map(|i| (i % 2 == 1).then_some(pts[i])).collect();
    for est in [Estimator::Ekf, Estimator::EkfFull] {
        let pred = Predictor::new(robot.clone(), nz, est, sample_motions(&robot.ranges, 4, 5))
            .expect("predictor");
        for (j, s) in pred.predict_kf().expect("kf").iter().enumerate() {
            assert!(
                (s / kf - 1.0).abs() < 1e-6,
                "{est} joint {}: {s} vs KF {kf}",
                j + 1
            );
        }
        let sigma = pred.predict_layout(&layout).expect("predict");
        println!("{est}: {sigma:.3?} (KF {kf:.3})");
        // ekf: every joint without a sensor runs encoder-only; ekf_full: only joint 7 (beyond
        // the last sensor) is seen by none, the others by the sensors further out.
        let unseen: &[usize] = match est {
            Estimator::Ekf => &[0, 2, 4, 6],
            Estimator::EkfFull => &[6],
        };
        for j in 0..7 {
            if unseen.contains(&j) {
                assert!(
                    (sigma[j] / kf - 1.0).abs() < 1e-6,
                    "{est} joint {}: {}",
                    j + 1,
                    sigma[j]
                );
            } else {
                assert!(
                    sigma[j] < kf,
                    "{est} joint {}: {} not below the KF",
                    j + 1,
                    sigma[j]
                );
            }
        }
    }
}

#[test]
fn in_the_chain_a_sensor_behind_a_link_without_one_helps_its_joint_less() {
    // ekf leans on its encoder downstream of a link whose reading it does not have (the
    // fallback scale on the upstream variances): joint 3's sensor alone does less for it than
    // with the sensors of links 1 and 2 in place.
    let robot = preset_robot(RobotPreset::TableOne);
    let pts = default_points(RobotPreset::TableOne);
    let pred = Predictor::new(
        robot.clone(),
        Noise::default(),
        Estimator::Ekf,
        sample_motions(&robot.ranges, 4, 6),
    )
    .expect("predictor");
    let alone: Vec<_> = (0..7).map(|i| (i == 2).then_some(pts[i])).collect();
    let behind: Vec<_> = (0..7).map(|i| (i <= 2).then_some(pts[i])).collect();
    let a = pred.predict_layout(&alone).expect("alone")[2];
    let b = pred.predict_layout(&behind).expect("behind")[2];
    assert!(b < 0.5 * a, "joint 3: {b} with links 1-3, {a} alone");
}

#[test]
fn the_optimiser_places_sensors_on_the_listed_links_only() {
    let robot = preset_robot(RobotPreset::Panda);
    let start = default_points(RobotPreset::Panda);
    let mounted = [false, true, false, true, false, true, false];
    for est in [Estimator::Ekf, Estimator::EkfFull] {
        let pred = Predictor::new(
            robot.clone(),
            Noise::default(),
            est,
            sample_motions(&robot.ranges, 4, 7),
        )
        .expect("predictor");
        let pl = optimise_links(
            &pred,
            &Mounting::default(),
            &start,
            &mounted,
            &small_search(),
        )
        .expect("placement");
        for i in 0..7 {
            assert_eq!(pl.points[i].is_some(), mounted[i], "{est} link {}", i + 1);
            assert_eq!(pl.start[i].is_some(), mounted[i], "{est} link {}", i + 1);
            assert_eq!(pl.candidates[i] > 0, mounted[i], "{est} link {}", i + 1);
            if let Some(p) = pl.points[i] {
                assert!(
                    Mounting::default()
                        .check(&robot, i, &Vector3::from(p))
                        .is_ok()
                );
            }
        }
        assert_eq!(pl.mounted, mounted);
        assert!(objective(&pl.predicted) <= objective(&pl.predicted_start) * (1.0 + 1e-9));
        // The ranking: step 0 no sensor, each step one more placed link, the greedy choice
        // (no other remaining link does better at that step), the last step the placement.
        let ranking = rank_links(&pred, &pl).expect("ranking");
        assert_eq!(ranking.len(), 4);
        assert!(ranking[0].links.is_empty());
        assert_eq!(ranking[0].predicted, pl.predicted_kf);
        for k in 1..ranking.len() {
            let (prev, step) = (&ranking[k - 1], &ranking[k]);
            assert_eq!(step.links[..k - 1], prev.links[..]);
            let added = step.links[k - 1];
            assert!(mounted[added - 1] && !prev.links.contains(&added));
            for other in (1..=7).filter(|l| mounted[l - 1] && !step.links.contains(l)) {
                let layout: Vec<Option<Vector3<f64>>> = (1..=7)
                    .map(|l| {
                        (prev.links.contains(&l) || l == other)
                            .then(|| Vector3::from(pl.points[l - 1].expect("placed")))
                    })
                    .collect();
                let alt = objective(&pred.predict_layout(&layout).expect("alt"));
                assert!(
                    step.objective <= alt * (1.0 + 1e-12),
                    "{est} step {k}: link {other}"
                );
            }
        }
        let last = ranking.last().expect("steps");
        assert!((objective(&pl.predicted) / last.objective - 1.0).abs() < 1e-9);
        println!(
            "{est}: ranking {:?}",
            ranking.iter().map(|s| s.links.clone()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn only_the_listed_links_need_an_admissible_pose() {
    let robot = preset_robot(RobotPreset::Panda);
    let pred = Predictor::new(
        robot.clone(),
        Noise::default(),
        Estimator::Ekf,
        sample_motions(&robot.ranges, 2, 1),
    )
    .expect("predictor");
    // Nothing within 2 cm of the origin is 3 cm off the link's own axis: the first *listed*
    // link is the one named.
    let tiny = Mounting {
        reach: 0.02,
        axis_margin: 0.03,
        ..Mounting::default()
    };
    let mounted = [false, false, true, false, true, false, false];
    let err = optimise_links(
        &pred,
        &tiny,
        &default_points(RobotPreset::Panda),
        &mounted,
        &small_search(),
    )
    .expect_err("no admissible pose");
    assert!(
        matches!(err, PlacementError::NoAdmissiblePose { link: 2, .. }),
        "{err:?}"
    );
    let none = optimise_links(
        &pred,
        &Mounting::default(),
        &default_points(RobotPreset::Panda),
        &[false; 7],
        &small_search(),
    )
    .expect_err("no sensor at all");
    assert!(none.to_string().contains("no link"), "{none}");
}
