//! The placement optimiser: every returned pose admissible (checked here from the geometry,
//! not through `Mounting::check`), the too-short-links error, the doubling Riccati solver
//! against the plain recursion, and the prediction's physics (a longer lever, less q̈ error).

use kinematics::{DhJoint, JointFrame, RobotPreset};
use nalgebra::{DMatrix, Vector3};
use placement::{
    Estimator, JointRange, Mounting, Noise, PlacementError, Predictor, Robot, SearchOptions,
    objective, optimise, riccati, sample_motions,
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

/// Distance of `x` from the z axis of joint frame `next` (in the previous frame), from the
/// joint's own homogeneous transform at two joint angles (the axis is the fixed line).
fn distance_to_next_axis(next: &JointFrame, x: &Vector3<f64>) -> f64 {
    let t = next.isometry(0.7);
    let p = t.translation.vector;
    let u = t.rotation * Vector3::z();
    let v = x - p;
    (v - u * v.dot(&u)).norm()
}

#[test]
fn every_returned_pose_is_within_reach_and_off_the_axes() {
    for preset in [RobotPreset::TableOne, RobotPreset::Panda] {
        for mounting in [
            Mounting::default(),
            Mounting {
                reach: 0.15,
                axis_margin: 0.05,
                ..Mounting::default()
            },
        ] {
            let robot = preset_robot(preset);
            let motions = sample_motions(&robot.ranges, 8, 3);
            let pred = Predictor::new(robot.clone(), Noise::default(), Estimator::Ekf, motions)
                .expect("predictor");
            let opts = SearchOptions {
                directions: 24,
                shells: 3,
                search_motions: 4,
                ..SearchOptions::default()
            };
            let pl = optimise(&pred, &mounting, &default_points(preset), &opts).expect("placement");
            assert_eq!(pl.points.len(), 7);
            for (i, p) in pl.points.iter().enumerate() {
                let x = Vector3::from(p.expect("every link carries a sensor"));
                assert!(
                    x.norm() <= mounting.reach + 1e-12,
                    "{preset:?} link {}: |x| = {} > reach {}",
                    i + 1,
                    x.norm(),
                    mounting.reach
                );
                let own = x.x.hypot(x.y);
                assert!(
                    own >= mounting.axis_margin,
                    "{preset:?} link {}: {own} from its own axis",
                    i + 1
                );
                if i + 1 < 7 {
                    let d = distance_to_next_axis(&robot.joints[i + 1], &x);
                    assert!(
                        d >= mounting.axis_margin,
                        "{preset:?} link {}: {d} m from joint {}'s axis",
                        i + 1,
                        i + 2
                    );
                }
            }
            // The search never ends worse than where it started.
            assert!(objective(&pl.predicted) <= objective(&pl.predicted_start) * (1.0 + 1e-9));
        }
    }
}

#[test]
fn links_too_short_for_any_admissible_pose_are_an_error() {
    let robot = preset_robot(RobotPreset::Panda);
    let motions = sample_motions(&robot.ranges, 2, 1);
    let pred = Predictor::new(robot, Noise::default(), Estimator::Ekf, motions).expect("predictor");
    // Every point within 2 cm of the origin is within 3 cm of the link's own axis.
    let mounting = Mounting {
        reach: 0.02,
        axis_margin: 0.03,
        ..Mounting::default()
    };
    let err = optimise(
        &pred,
        &mounting,
        &default_points(RobotPreset::Panda),
        &SearchOptions::default(),
    )
    .expect_err("no admissible pose");
    assert!(
        matches!(err, PlacementError::NoAdmissiblePose { link: 0, .. }),
        "{err:?}"
    );
    let text = err.to_string();
    assert!(text.contains("link 1 (link1)"), "{text}");
    assert!(text.contains("no admissible sensor pose"), "{text}");
}

#[test]
fn doubling_matches_the_plain_riccati_recursion() {
    let h = 1e-3;
    let f = DMatrix::from_column_slice(4, 4, estimator::discrete::transition::<4>(h).as_slice());
    let q = DMatrix::from_column_slice(
        4,
        4,
        estimator::discrete::process_noise::<4>(h, 1e6).as_slice(),
    );
    let mut hm = DMatrix::zeros(2, 4);
    hm[(0, 0)] = 1.0;
    hm[(1, 2)] = 0.2;
    hm[(1, 1)] = 0.05;
    let r = [
        (3.0 * 2.0 * std::f64::consts::PI / 65536.0_f64).powi(2),
        0.066_f64.powi(2),
    ];
    let d = riccati::constant_jerk_scaling(1, h);
    let (fs, qs, hs) = riccati::scale(&d, &f, &q, &hm);
    let (p, _) = riccati::steady_state(&fs, &qs, &hs, &r).expect("sda");
    let p = riccati::unscale(&d, &p);
    let p0 = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![1e-6, 1.0, 100.0, 1e5]));
    let it = riccati::iterate(&f, &q, &hm, &r, &p0, 20_000).expect("iterate");
    for k in 0..4 {
        let rel = (p[(k, k)] - it[(k, k)]).abs() / it[(k, k)];
        assert!(
            rel < 1e-6,
            "state {k}: doubling {} vs recursion {}",
            p[(k, k)],
            it[(k, k)]
        );
    }
}

#[test]
fn a_longer_lever_predicts_less_acceleration_error() {
    // One joint about a vertical axis: the accelerometer's q̈ signal grows with its lever.
    let robot = Robot {
        joints: vec![JointFrame::Dh(DhJoint::new(0.0, 0.0, 0.3))],
        ranges: vec![JointRange {
            lower: -2.0,
            upper: 2.0,
            velocity: 2.0,
            acceleration: 10.0,
        }],
        gravity: kinematics::GRAVITY,
        link_names: vec!["l".into()],
        collision: Vec::new(),
    };
    for est in [Estimator::Ekf, Estimator::EkfFull] {
        let pred = Predictor::new(
            robot.clone(),
            Noise::default(),
            est,
            sample_motions(&robot.ranges, 4, 9),
        )
        .expect("predictor");
        let s: Vec<f64> = [0.05, 0.1, 0.2, 0.4]
            .iter()
            .map(|r| {
                pred.predict(&[Vector3::new(*r, 0.0, 0.0)])
                    .expect("predict")[0]
            })
            .collect();
        for w in s.windows(2) {
            assert!(w[1] < w[0], "{est}: {s:?}");
        }
    }
}
