//! Forward kinematics and the sensor specific force against finite differences of positions,
//! and the joint transforms against products of elementary nalgebra transforms; on the presets,
//! the Panda written as placements and random chains of 1, 2, 3 and 12 joints
//! (`common::chains`).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{chains, random_rotation};
use kinematics::presets::{panda, table_one};
use kinematics::{
    DhJoint, JointFrame, LinkMotion, SensorPose, Workspace, aba, forward_kinematics, rnea,
    sensor_position, specific_force,
};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A smooth joint trajectory with non-trivial velocity and acceleration on every one of n
/// joints.
fn trajectory(n: usize, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let amp = [0.8, 0.6, 0.9, 0.7, 1.0, 0.8, 1.2];
    let w = [1.1, 1.7, 2.3, 1.3, 2.9, 3.1, 3.7];
    let phase = [0.1, -0.4, 0.7, -1.9, 0.3, 1.2, -0.6];
    let off = [0.2, 0.3, -0.1, -1.5, 0.4, 1.6, 0.0];
    // Joints beyond the seventh reuse the figures, a little faster.
    let f = |i: usize| {
        let k = i % 7;
        (
            amp[k],
            w[k] * (1.0 + 0.1 * (i / 7) as f64),
            phase[k],
            off[k],
        )
    };
    let q = (0..n)
        .map(|i| {
            let (a, w, p, o) = f(i);
            o + a * (w * t + p).sin()
        })
        .collect();
    let qd = (0..n)
        .map(|i| {
            let (a, w, p, _) = f(i);
            a * w * (w * t + p).cos()
        })
        .collect();
    let qdd = (0..n)
        .map(|i| {
            let (a, w, p, _) = f(i);
            -a * w * w * (w * t + p).sin()
        })
        .collect();
    (q, qd, qdd)
}

const SENSOR: SensorPose = SensorPose {
    d: 0.07,
    theta: 0.4,
    r: 0.05,
    alpha: -0.9,
};

#[test]
fn dh_transform_is_rx_tx_rz_tz() {
    let joint = DhJoint {
        a: 0.12,
        alpha: -0.7,
        d: 0.31,
        theta_offset: 0.25,
    };
    let q = 1.3;
    let expected = Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), joint.alpha),
    ) * Isometry3::translation(joint.a, 0.0, 0.0)
        * Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q + joint.theta_offset),
        )
        * Isometry3::translation(0.0, 0.0, joint.d);
    let got = joint.isometry(q);
    assert!((got.to_homogeneous() - expected.to_homogeneous()).norm() < 1e-14);
    assert!(
        (joint.rotation(q).matrix() - expected.rotation.to_rotation_matrix().matrix()).norm()
            < 1e-14
    );
    assert!((joint.origin() - expected.translation.vector).norm() < 1e-14);
}

#[test]
fn sensor_pose_is_a_dh_frame_eq7() {
    // Eq. 7's (d, θ, r, α) is the frame Rx(α) Tx(r) Rz(θ) Tz(d) on the link.
    let frame = DhJoint {
        a: SENSOR.r,
        alpha: SENSOR.alpha,
        d: SENSOR.d,
        theta_offset: SENSOR.theta,
    }
    .isometry(0.0);
    assert!((SENSOR.position() - frame.translation.vector).norm() < 1e-15);
    let r_expected = Rotation3::from_axis_angle(&Vector3::x_axis(), SENSOR.alpha)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), SENSOR.theta);
    assert!((SENSOR.rotation().matrix() - r_expected.matrix()).norm() < 1e-15);
}

/// `from_position` solves eq. 7 for the parameters: the pose's point is the given one, its
/// spin the given one, and its z axis points from the link's x axis to the point.
#[test]
fn sensor_pose_from_its_point_inverts_eq7() {
    for (point, theta) in [
        ([-0.105, 0.2, 0.0], 0.0),
        ([0.0, 0.185, -0.2], 0.3),
        ([0.2, 0.0, 0.08], -1.2),
        ([0.03, -0.07, -0.01], 2.9),
        ([0.1, 0.0, -0.05], 0.0),
    ] {
        let pose = SensorPose::from_position(point, theta);
        let p = Vector3::from(point);
        assert!((pose.position() - p).amax() < 1e-16, "{point:?}");
        assert_eq!(pose.theta, theta);
        let off_axis = Vector3::new(0.0, p.y, p.z);
        let z_axis = pose.rotation() * Vector3::z();
        assert!(
            (z_axis - off_axis / off_axis.norm()).amax() < 1e-15,
            "{point:?}"
        );
    }
}

/// The derivatives of eq. 7 equal central differences of `position` and `rotation`.
#[test]
fn sensor_pose_derivatives_match_central_differences() {
    let h = 1e-6;
    for pose in [
        SENSOR,
        SensorPose::from_position([0.0, 0.185, -0.2], 0.0),
        SensorPose {
            d: 0.2,
            theta: -2.5,
            r: -0.1,
            alpha: 2.8,
        },
    ] {
        let dp = pose.derivatives();
        let moved = |k: usize, by: f64| {
            let mut p = pose;
            match k {
                0 => p.d += by,
                1 => p.theta += by,
                2 => p.r += by,
                _ => p.alpha += by,
            }
            p
        };
        let dx = |k| (moved(k, h).position() - moved(k, -h).position()) / (2.0 * h);
        let dr =
            |k| (moved(k, h).rotation().matrix() - moved(k, -h).rotation().matrix()) / (2.0 * h);
        assert!((dp.position_by_d - dx(0)).amax() < 1e-9);
        assert!(dx(1).amax() < 1e-9, "the point does not depend on θ_S");
        assert!((dp.position_by_r - dx(2)).amax() < 1e-9);
        assert!((dp.position_by_alpha - dx(3)).amax() < 1e-9);
        assert!(
            dr(0).amax() < 1e-9 && dr(2).amax() < 1e-9,
            "nor the axes on d_S, r_S"
        );
        assert!((dp.rotation_by_theta - dr(1)).amax() < 1e-9);
        assert!((dp.rotation_by_alpha - dr(3)).amax() < 1e-9);
    }
}

/// A placement is `(rotation, translation) · Rz(q)`; for both kinds of joint
/// `rotation(q) = fixed_rotation() · Rz(q + theta_offset())`, and `to_placement` keeps the pose.
#[test]
fn placement_transform_is_the_fixed_pose_then_rz() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for _ in 0..50 {
        let rotation = random_rotation(&mut rng);
        let translation = Vector3::new(0.1, -0.25, 0.4);
        let joint = JointFrame::Placement {
            rotation,
            translation,
        };
        let q: f64 = rng.random_range(-3.0..3.0);
        let expected = Isometry3::from_parts(
            Translation3::from(translation),
            UnitQuaternion::from_rotation_matrix(&rotation),
        ) * Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), q),
        );
        let got = joint.isometry(q);
        assert!((got.to_homogeneous() - expected.to_homogeneous()).norm() < 1e-14);
        assert_eq!(joint.theta_offset(), 0.0);
        assert_eq!(joint.origin(), translation);
        let dh = JointFrame::Dh(DhJoint {
            a: 0.12,
            alpha: rng.random_range(-3.0..3.0),
            d: -0.31,
            theta_offset: rng.random_range(-3.0..3.0),
        });
        for j in [joint, dh] {
            let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), q + j.theta_offset());
            let composed = j.fixed_rotation() * rz;
            assert!((composed.matrix() - j.rotation(q).matrix()).amax() < 1e-15);
            let p = j.to_placement();
            assert!(p.as_dh().is_none());
            let d = p.isometry(q).to_homogeneous() - j.isometry(q).to_homogeneous();
            assert!(d.amax() < 1e-15, "{d}");
        }
    }
}

#[test]
fn link_poses_are_products_of_joint_isometries() {
    let mut ws = Workspace::default();
    for (name, arm) in chains() {
        let (q, qd, qdd) = trajectory(arm.n(), 0.37);
        forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
        let mut pose = Isometry3::identity();
        for i in 0..arm.n() {
            pose *= arm.joints[i].isometry(q[i]);
            let link = ws.link(i);
            assert!(
                (link.position - pose.translation.vector).norm() < 1e-13,
                "{name} link {i}"
            );
            let r = pose.rotation.to_rotation_matrix();
            assert!(
                (link.rotation_to_base.matrix() - r.matrix()).norm() < 1e-13,
                "{name} link {i}"
            );
        }
    }
}

/// Central differences along the trajectory: d/dt ^0p_i = ^0R_i v_i, d/dt(^0R_i v_i) = ^0R_i a_i,
/// d/dt(^0R_i ω_i) = ^0R_i ω̇_i, and the angular velocity from dR/dt · Rᵀ.
#[test]
fn fk_velocities_and_accelerations_match_finite_differences() {
    let mut ws = Workspace::default();
    let h = 1e-5;
    for (name, arm) in chains() {
        let n = arm.n();
        for k in 0..20 {
            let t = 0.13 * k as f64;
            let snap = |ws: &mut Workspace, t: f64| -> Vec<LinkMotion> {
                let (q, qd, qdd) = trajectory(n, t);
                forward_kinematics(&arm, ws, &q, &qd, &qdd);
                ws.links().to_vec()
            };
            let now = snap(&mut ws, t);
            let plus = snap(&mut ws, t + h);
            let minus = snap(&mut ws, t - h);
            for i in 0..n {
                let r = now[i].rotation_to_base;
                let dp = (plus[i].position - minus[i].position) / (2.0 * h);
                assert!(
                    (dp - r * now[i].velocity).norm() < 1e-7,
                    "{name} link {i} velocity"
                );
                let dv = (plus[i].rotation_to_base * plus[i].velocity
                    - minus[i].rotation_to_base * minus[i].velocity)
                    / (2.0 * h);
                assert!(
                    (dv - r * now[i].accel).norm() < 1e-5,
                    "{name} link {i} accel: {dv} vs {}",
                    r * now[i].accel
                );
                let dw = (plus[i].rotation_to_base * plus[i].omega
                    - minus[i].rotation_to_base * minus[i].omega)
                    / (2.0 * h);
                assert!(
                    (dw - r * now[i].omega_dot).norm() < 1e-5,
                    "{name} link {i} omega_dot"
                );
                // ω× = Ṙ Rᵀ (skew part), independent of the recursion for ω.
                let rdot = (plus[i].rotation_to_base.matrix() - minus[i].rotation_to_base.matrix())
                    / (2.0 * h);
                let wx = rdot * r.matrix().transpose();
                let w_fd = Vector3::new(wx[(2, 1)], wx[(0, 2)], wx[(1, 0)]);
                assert!(
                    (w_fd - r * now[i].omega).norm() < 1e-7,
                    "{name} link {i} omega"
                );
            }
        }
    }
}

/// Specific force = R_Sᵀ (p̈_S − g) with p̈_S the second central difference of the sensor point.
#[test]
fn specific_force_matches_second_difference_of_sensor_position() {
    let mut ws = Workspace::default();
    let h = 1e-4;
    for (name, arm) in chains() {
        let n = arm.n();
        for k in 0..10 {
            let t = 0.29 * k as f64;
            for i in 0..n {
                let p = |ws: &mut Workspace, t: f64| {
                    let (q, qd, qdd) = trajectory(n, t);
                    forward_kinematics(&arm, ws, &q, &qd, &qdd);
                    sensor_position(ws, i, &SENSOR)
                };
                let acc = (p(&mut ws, t + h) - 2.0 * p(&mut ws, t) + p(&mut ws, t - h)) / (h * h);
                let (q, qd, qdd) = trajectory(n, t);
                forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
                let r_sensor = ws.link(i).rotation_to_base * SENSOR.rotation();
                let expected = r_sensor.inverse() * (acc - arm.gravity);
                let got = specific_force(&arm, &ws, i, &SENSOR);
                // Truncation ~h² p''''/12, round-off ~4 eps |p| / h² ≈ 1e-8.
                assert!(
                    (got - expected).norm() < 1e-4,
                    "{name} link {i}: {got} vs {expected}"
                );
            }
        }
    }
}

#[test]
fn sensor_at_rest_reads_plus_g_upward() {
    // Arm at q = 0 at rest: link 1 is aligned with the base, so a sensor with identity axes
    // reads +9.81 along z.
    let arm = table_one();
    let mut ws = Workspace::for_chain(&arm);
    forward_kinematics(&arm, &mut ws, &[0.0; 7], &[0.0; 7], &[0.0; 7]);
    let flat = SensorPose {
        d: 0.0,
        theta: 0.0,
        r: 0.1,
        alpha: 0.0,
    };
    let f = specific_force(&arm, &ws, 0, &flat);
    assert!((f - Vector3::new(0.0, 0.0, 9.81)).norm() < 1e-12);
    // Any chain, any link, any pose: the magnitude at rest is g.
    for (name, arm) in chains() {
        let n = arm.n();
        let (q, _, _) = trajectory(n, 0.8);
        forward_kinematics(&arm, &mut ws, &q, &vec![0.0; n], &vec![0.0; n]);
        for i in 0..n {
            let f = specific_force(&arm, &ws, i, &SENSOR).norm();
            assert!((f - 9.81).abs() < 1e-12, "{name} link {i}: {f}");
        }
    }
}

#[test]
fn aba_and_rnea_leave_the_forward_kinematics_of_their_result() {
    let mut ws = Workspace::default();
    let mut ws_fk = Workspace::default();
    for (name, arm) in chains() {
        let n = arm.n();
        let (q, qd, qdd) = trajectory(n, 1.9);
        let tau = rnea(&arm, &mut ws, &q, &qd, &qdd).to_vec();
        forward_kinematics(&arm, &mut ws_fk, &q, &qd, &qdd);
        for i in 0..n {
            assert_eq!(ws.link(i), ws_fk.link(i), "{name} rnea link {i}");
        }
        let qdd_back = aba(&arm, &mut ws, &q, &qd, &tau, false).to_vec();
        forward_kinematics(&arm, &mut ws_fk, &q, &qd, &qdd_back);
        for i in 0..n {
            let (a, b) = (ws.link(i), ws_fk.link(i));
            assert!((a.rotation_to_base.matrix() - b.rotation_to_base.matrix()).norm() < 1e-14);
            assert!((a.position - b.position).norm() < 1e-14);
            assert!((a.omega - b.omega).norm() < 1e-12);
            assert!((a.velocity - b.velocity).norm() < 1e-12);
            assert!(
                (a.omega_dot - b.omega_dot).norm() < 1e-9,
                "{name} aba link {i}"
            );
            assert!((a.accel - b.accel).norm() < 1e-9, "{name} aba link {i}");
            let (fa, fb) = (
                specific_force(&arm, &ws, i, &SENSOR),
                specific_force(&arm, &ws_fk, i, &SENSOR),
            );
            assert!((fa - fb).norm() < 1e-9);
        }
    }
}

#[test]
fn workspace_follows_a_changed_chain() {
    // The workspace caches per-joint constants; a chain edited between calls must be honoured.
    let mut arm = panda();
    let mut ws = Workspace::for_chain(&arm);
    let (q, qd, qdd) = trajectory(7, 0.5);
    forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
    let mut before = ws.link(6).position;
    let edits: [fn(&mut kinematics::Chain); 3] = [
        |c| {
            if let JointFrame::Dh(j) = &mut c.joints[2] {
                j.d += 0.1;
            }
        },
        |c| {
            if let JointFrame::Dh(j) = &mut c.joints[3] {
                j.alpha = -j.alpha;
            }
        },
        |c| {
            c.joints[1] = JointFrame::Placement {
                rotation: Rotation3::from_euler_angles(0.2, -0.4, 0.9),
                translation: Vector3::new(0.02, 0.1, -0.05),
            }
        },
    ];
    for edit in edits {
        edit(&mut arm);
        forward_kinematics(&arm, &mut ws, &q, &qd, &qdd);
        let mut pose = Isometry3::identity();
        for i in 0..7 {
            pose *= arm.joints[i].isometry(q[i]);
        }
        assert!((ws.link(6).position - pose.translation.vector).norm() < 1e-13);
        assert!((ws.link(6).position - before).norm() > 1e-3);
        before = ws.link(6).position;
    }
}
