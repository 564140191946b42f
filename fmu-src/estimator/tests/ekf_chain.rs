//! EKF chain against independent references: central finite differences for the measurement
//! Jacobian, `kinematics::forward_kinematics` + `specific_force` for the chain recursion.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use estimator::ekf::{
    EkfChain, EkfChainParams, JointReport, LinkGeometry, LinkMessage, SensorValidity,
    link_kinematics, link_kinematics_jacobian, propagate_chain,
};
use kinematics::{
    Chain, DhJoint, GRAVITY, SensorPose, Workspace, forward_kinematics, specific_force,
};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use rand::{Rng as _, SeedableRng};
use rand_chacha::ChaCha8Rng;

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

fn geometry_of(arm: &Chain, poses: &[SensorPose; 7]) -> [LinkGeometry; 7] {
    std::array::from_fn(|i| {
        LinkGeometry::new(
            arm.joints[i].as_dh().expect("DH preset"),
            arm.joints.get(i + 1).and_then(|j| j.as_dh()),
            &poses[i],
        )
    })
}

/// ∂(^S a)/∂(q, q̇, q̈) analytic vs central differences, 1e-6 relative, on 2000 random
/// joints, sensor poses, upstream messages and states.
#[test]
fn measurement_jacobian_matches_central_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0001);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let joint = DhJoint {
            a: rng.random_range(-0.3..0.3),
            alpha: rng.random_range(-3.1..3.1),
            d: rng.random_range(-0.5..0.5),
            theta_offset: rng.random_range(-3.1..3.1),
        };
        let next = DhJoint::new(
            rng.random_range(-0.3..0.3),
            rng.random_range(-3.1..3.1),
            0.3,
        );
        let geom = LinkGeometry::new(&joint, Some(&next), &random_pose(&mut rng));
        let msg = LinkMessage {
            omega: random_vec(&mut rng, 3.0),
            omega_dot: random_vec(&mut rng, 20.0),
            a_v: random_vec(&mut rng, 15.0),
            ..LinkMessage::base(&GRAVITY)
        };
        let s = [
            rng.random_range(-3.1..3.1),
            rng.random_range(-3.0..3.0),
            rng.random_range(-20.0..20.0),
        ];
        let (kin, jac) = link_kinematics_jacobian(&geom, &msg, s[0], s[1], s[2]);
        // The Jacobian variant evaluates the same model.
        let plain = link_kinematics(&geom, &msg, s[0], s[1], s[2]);
        assert!((kin.accel - plain.accel).norm() < 1e-12);
        let mut fd = Matrix3::zeros();
        for c in 0..3 {
            let eps = 1e-5 * (1.0 + s[c].abs());
            let (mut sp, mut sm) = (s, s);
            sp[c] += eps;
            sm[c] -= eps;
            let ap = link_kinematics(&geom, &msg, sp[0], sp[1], sp[2]).accel;
            let am = link_kinematics(&geom, &msg, sm[0], sm[1], sm[2]).accel;
            fd.set_column(c, &((ap - am) / (2.0 * eps)));
        }
        let scale = jac.abs().max().max(1.0);
        let rel = (jac - fd).abs().max() / scale;
        worst = worst.max(rel);
        assert!(
            rel < 1e-6,
            "relative Jacobian error {rel}\nanalytic {jac}\nfd {fd}"
        );
    }
    eprintln!("worst relative Jacobian error {worst:.2e}");
}

fn random_state(rng: &mut ChaCha8Rng) -> ([f64; 7], [f64; 7], [f64; 7]) {
    (
        std::array::from_fn(|_| rng.random_range(-2.5..2.5)),
        std::array::from_fn(|_| rng.random_range(-2.0..2.0)),
        std::array::from_fn(|_| rng.random_range(-15.0..15.0)),
    )
}

fn truth(
    arm: &Chain,
    poses: &[SensorPose; 7],
    q: &[f64; 7],
    qd: &[f64; 7],
    qdd: &[f64; 7],
) -> (Workspace, [Vector3<f64>; 7]) {
    let mut ws = Workspace::new(7);
    forward_kinematics(
        arm,
        &mut ws,
        &SVector::from(*q),
        &SVector::from(*qd),
        &SVector::from(*qdd),
    );
    let acc = std::array::from_fn(|i| specific_force(arm, &ws, i, &poses[i]));
    (ws, acc)
}

/// Fed the true q, q̇, q̈ and noise-free readings, the chain's ω_i, ω̇_i and predicted readings
/// equal the kinematics crate's truth to 1e-9, both with measured and with model-based
/// virtual sensors; for both presets and random sensor poses.
#[test]
fn chain_recursion_equals_kinematics_truth() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0002);
    for arm in [
        kinematics::presets::table_one(),
        kinematics::presets::panda(),
    ] {
        for _ in 0..200 {
            let poses: [SensorPose; 7] = std::array::from_fn(|_| random_pose(&mut rng));
            let geometry = geometry_of(&arm, &poses);
            let (q, qd, qdd) = random_state(&mut rng);
            let (ws, acc_true) = truth(&arm, &poses, &q, &qd, &qdd);
            let bias: [Vector3<f64>; 7] = std::array::from_fn(|_| random_vec(&mut rng, 0.3));
            let measured: [Vector3<f64>; 7] = std::array::from_fn(|i| acc_true[i] + bias[i]);
            for accel in [None, Some((&measured, &bias))] {
                let (kin, _) = propagate_chain(&geometry, &GRAVITY, &q, &qd, &qdd, accel);
                for i in 0..7 {
                    let link = ws.link(i);
                    assert!((kin[i].omega - link.omega).norm() < 1e-9, "ω_{i}");
                    assert!((kin[i].omega_dot - link.omega_dot).norm() < 1e-9, "ω̇_{i}");
                    assert!(
                        (kin[i].accel - acc_true[i]).norm() < 1e-9,
                        "link {i}: {} vs {}",
                        kin[i].accel,
                        acc_true[i]
                    );
                }
            }
        }
    }
}

fn params(arm: &Chain, poses: &[SensorPose; 7], lag: f64) -> EkfChainParams {
    EkfChainParams {
        geometry: geometry_of(arm, poses),
        gravity: GRAVITY,
        sigma_q: 3e-4,
        sigma_a: 0.054,
        encoder_lag: lag,
        snap_density: 1e6,
        bias_density: 0.02,
        nominal_bias: [Vector3::zeros(); 7],
        accel_delay: 0.0,
        virtual_variance_scale: 1.0,
    }
}

/// The EKF itself: with its prediction on the true state and exact readings (zero innovation),
/// the posterior kinematics it hands on equal the truth.
#[test]
fn ekf_step_on_exact_data_reproduces_truth() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0003);
    let arm = kinematics::presets::table_one();
    let poses: [SensorPose; 7] = std::array::from_fn(|_| random_pose(&mut rng));
    let p0 = SMatrix::<f64, 7, 7>::from_diagonal(&SVector::from([
        1e-6, 1e-2, 1.0, 100.0, 1e-2, 1e-2, 1e-2,
    ]));
    let mut chain = EkfChain::<7>::new(&params(&arm, &poses, 0.0), &p0);
    let h = 1e-3;
    for _ in 0..20 {
        let (q0, qd0, qdd0) = random_state(&mut rng);
        let qddd: [f64; 7] = std::array::from_fn(|_| rng.random_range(-100.0..100.0));
        let bias: [Vector3<f64>; 7] = std::array::from_fn(|_| random_vec(&mut rng, 0.2));
        for i in 0..7 {
            chain.joints[i].x = SVector::from([
                q0[i], qd0[i], qdd0[i], qddd[i], bias[i].x, bias[i].y, bias[i].z,
            ]);
            chain.joints[i].p = p0;
        }
        // Truth after one constant-jerk step.
        let f = estimator::discrete::transition::<4>(h);
        let mut q = [0.0; 7];
        let mut qd = [0.0; 7];
        let mut qdd = [0.0; 7];
        for i in 0..7 {
            let x = f * nalgebra::Vector4::new(q0[i], qd0[i], qdd0[i], qddd[i]);
            (q[i], qd[i], qdd[i]) = (x[0], x[1], x[2]);
        }
        let (ws, acc_true) = truth(&arm, &poses, &q, &qd, &qdd);
        let acc: [Vector3<f64>; 7] = std::array::from_fn(|i| acc_true[i] + bias[i]);
        let valid = SensorValidity {
            encoder: [true; 7],
            accel: [true; 7],
        };
        let mut reports = [JointReport::default(); 7];
        chain.step(h, &q, &acc, &valid, &mut reports);
        for i in 0..7 {
            assert!(reports[i].nis < 1e-12, "joint {i} NIS {}", reports[i].nis);
            let kin = chain.kinematics()[i];
            assert!((kin.omega - ws.link(i).omega).norm() < 1e-9);
            assert!((kin.omega_dot - ws.link(i).omega_dot).norm() < 1e-9);
            assert!((kin.accel - acc_true[i]).norm() < 1e-9);
            assert!((chain.joints[i].x[2] - qdd[i]).abs() < 1e-9);
        }
    }
}

/// Cholesky of the correlation matrix `D^{-1/2} P D^{-1/2}`: positive definiteness without the
/// states' very different scales getting in the way.
fn is_spd<const N: usize>(p: &SMatrix<f64, N, N>) -> bool {
    if (p - p.transpose()).abs().max() > 0.0 {
        return false;
    }
    if (0..N).any(|i| !(p[(i, i)] > 0.0 && p[(i, i)].is_finite())) {
        return false;
    }
    let d = SVector::<f64, N>::from_fn(|i, _| 1.0 / p[(i, i)].sqrt());
    let c = SMatrix::<f64, N, N>::from_fn(|i, j| p[(i, j)] * d[i] * d[j]);
    c.cholesky().is_some() && p.cholesky().is_some()
}

mod spd {
    use super::*;
    use proptest::prelude::{ProptestConfig, any, proptest};
    use rand_distr::{Distribution, Normal};

    /// Run the EKF chain on a random smooth motion with noisy readings and random dropouts;
    /// every joint's covariance must stay symmetric positive definite at every step.
    fn run<const NX: usize>(seed: u64, steps: usize, h: f64, drop_rate: f64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let arm = if seed.is_multiple_of(2) {
            kinematics::presets::table_one()
        } else {
            kinematics::presets::panda()
        };
        let poses: [SensorPose; 7] = std::array::from_fn(|_| random_pose(&mut rng));
        let p0 = SMatrix::<f64, NX, NX>::from_fn(|i, j| {
            if i == j {
                [1e-6, 1.0, 100.0, 1e5, 0.09, 0.09, 0.09][i]
            } else {
                0.0
            }
        });
        let mut chain = EkfChain::<NX>::new(&params(&arm, &poses, 5e-4), &p0);
        let amp: [f64; 7] = std::array::from_fn(|_| rng.random_range(0.05..0.8));
        let freq: [f64; 7] = std::array::from_fn(|_| rng.random_range(0.1..2.0));
        let noise_q = Normal::new(0.0, 3e-4).expect("normal");
        let noise_a = Normal::new(0.0, 0.054).expect("normal");
        let mut reports = [JointReport::default(); 7];
        for k in 1..=steps {
            let t = k as f64 * h;
            let w: [f64; 7] = std::array::from_fn(|i| 2.0 * std::f64::consts::PI * freq[i]);
            let q: [f64; 7] = std::array::from_fn(|i| amp[i] * (w[i] * t).sin());
            let qd: [f64; 7] = std::array::from_fn(|i| amp[i] * w[i] * (w[i] * t).cos());
            let qdd: [f64; 7] = std::array::from_fn(|i| -amp[i] * w[i] * w[i] * (w[i] * t).sin());
            let (_, acc_true) = truth(&arm, &poses, &q, &qd, &qdd);
            let q_meas: [f64; 7] = std::array::from_fn(|i| q[i] + noise_q.sample(&mut rng));
            let acc: [Vector3<f64>; 7] = std::array::from_fn(|i| {
                acc_true[i]
                    + Vector3::new(
                        noise_a.sample(&mut rng),
                        noise_a.sample(&mut rng),
                        noise_a.sample(&mut rng),
                    )
            });
            let valid = SensorValidity {
                encoder: std::array::from_fn(|_| rng.random::<f64>() >= drop_rate),
                accel: std::array::from_fn(|_| rng.random::<f64>() >= drop_rate),
            };
            chain.step(h, &q_meas, &acc, &valid, &mut reports);
            for (i, j) in chain.joints.iter().enumerate() {
                assert!(
                    is_spd(&j.p),
                    "seed {seed} step {k} joint {i}: P not SPD\n{}",
                    j.p
                );
                assert!(
                    !reports[i].rejected,
                    "seed {seed} step {k} joint {i}: update rejected"
                );
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 8, failure_persistence: None, .. ProptestConfig::default() })]
        #[test]
        fn covariance_stays_spd_with_bias_states(seed in any::<u64>(), drop in 0.0..0.3f64) {
            run::<7>(seed, 2500, 1e-3, drop);
        }

        #[test]
        fn covariance_stays_spd_without_bias_states(seed in any::<u64>(), drop in 0.0..0.3f64) {
            run::<4>(seed, 2500, 1e-3, drop);
        }

        #[test]
        fn covariance_stays_spd_at_other_steps(seed in any::<u64>(), h in 2e-4..5e-3f64) {
            run::<7>(seed, 1200, h, 0.05);
        }
    }

    /// The linear KFs too.
    #[test]
    fn kf_covariance_stays_spd() {
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let noise = Normal::new(0.0, 3e-4).expect("normal");
        for s in [1e3, 1e5, 1e7] {
            let p0 = SMatrix::<f64, 4, 4>::from_diagonal(&SVector::from([1e-6, 1.0, 100.0, 1e5]));
            let mut kf =
                estimator::kalman::ConstantJerkKf::new(s, 3e-4, 5e-4, SVector::zeros(), p0);
            for k in 0..20000 {
                kf.predict(1e-3);
                if k % 7 != 3 {
                    kf.update((k as f64 * 1e-3).sin() + noise.sample(&mut rng))
                        .expect("update");
                }
                assert!(is_spd(&kf.p), "S = {s}, step {k}");
            }
        }
    }
}

/// The structured fast path (`predict` on blocks, sequential scalar Joseph rows) equals the
/// dense reference (`F P Fᵀ + Q` with full matrices, batch Joseph update with the full H).
#[test]
fn structured_update_equals_dense_reference() {
    use estimator::ekf::{JointEkf, MeasRow, accel_rows, encoder_row_nx};
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0004);
    for _ in 0..300 {
        let a = SMatrix::<f64, 7, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let d = SMatrix::<f64, 7, 7>::from_diagonal(&SVector::from([
            1e-3, 0.1, 3.0, 100.0, 0.3, 0.3, 0.3,
        ]));
        let p0 = d * (a * a.transpose() + SMatrix::identity() * 0.05) * d;
        let x0 = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let (s, sb, h) = (1e6, 0.02, 1e-3);
        let mut fast = JointEkf::<7>::new(s, sb, x0, p0);
        let mut dense = fast.clone();
        fast.predict(h);
        // Dense prediction.
        let f4 = estimator::discrete::transition::<4>(h);
        let q4 = estimator::discrete::process_noise::<4>(h, s);
        let mut f = SMatrix::<f64, 7, 7>::identity();
        f.fixed_view_mut::<4, 4>(0, 0).copy_from(&f4);
        let mut q = SMatrix::<f64, 7, 7>::zeros();
        q.fixed_view_mut::<4, 4>(0, 0).copy_from(&q4);
        for k in 4..7 {
            q[(k, k)] = sb * h;
        }
        dense.x = f * dense.x;
        dense.p = f * dense.p * f.transpose() + q;
        let scale = dense.p.abs().max();
        assert!((fast.p - dense.p).abs().max() < 1e-12 * scale);
        assert!((fast.x - dense.x).abs().max() < 1e-12);
        // Update with the encoder row and three accelerometer rows.
        let jac = Matrix3::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let enc = nalgebra::RowVector4::new(1.0, -5e-4, 2.5e-7, -1.25e-10);
        let nu = SVector::<f64, 4>::from_fn(|_, _| rng.random_range(-0.1..0.1));
        let r = SVector::<f64, 4>::new(1e-7, 3e-3, 3e-3, 3e-3);
        let mut rows = [MeasRow::default(); 4];
        rows[0] = MeasRow {
            kin: [enc[0], enc[1], enc[2], enc[3]],
            bias_axis: None,
            nu: nu[0],
            r: r[0],
        };
        for a in 0..3 {
            rows[1 + a] = MeasRow {
                kin: [jac[(a, 0)], jac[(a, 1)], jac[(a, 2)], 0.0],
                bias_axis: Some(a),
                nu: nu[1 + a],
                r: r[1 + a],
            };
        }
        // The chain's compile-time row pattern (encoder row, then the three accelerometer rows on
        // bias states 4, 5, 6) must give the same update.
        let mut pattern = fast.clone();
        let out_pattern = pattern
            .update_pattern::<1, 4>(
                &[rows[0].kin, rows[1].kin, rows[2].kin, rows[3].kin],
                &[rows[0].nu, rows[1].nu, rows[2].nu, rows[3].nu],
                &[rows[0].r, rows[1].r, rows[2].r, rows[3].r],
            )
            .expect("pattern");
        let out_fast = fast.update_rows(&rows).expect("fast");
        let mut hm = SMatrix::<f64, 4, 7>::zeros();
        hm.fixed_view_mut::<1, 7>(0, 0)
            .copy_from(&encoder_row_nx::<7>(&enc));
        hm.fixed_view_mut::<3, 7>(1, 0)
            .copy_from(&accel_rows::<7>(&jac));
        let out_dense = dense.update(&hm, &nu, &r).expect("dense");
        let scale = dense.p.abs().max();
        assert!(
            (fast.p - dense.p).abs().max() < 1e-9 * scale,
            "{}",
            (fast.p - dense.p).abs().max() / scale
        );
        assert!((fast.x - dense.x).abs().max() < 1e-9 * dense.x.abs().max());
        assert!((out_fast.nis - out_dense.nis).abs() < 1e-8 * out_dense.nis.max(1.0));
        assert!((pattern.p - dense.p).abs().max() < 1e-9 * scale);
        assert!((pattern.x - dense.x).abs().max() < 1e-9 * dense.x.abs().max());
        assert!((out_pattern.nis - out_dense.nis).abs() < 1e-8 * out_dense.nis.max(1.0));
        assert_eq!(out_pattern.dof, 4);
    }
}

/// The anchored sin/cos equals `sin_cos` to rounding along random walks of the angle.
#[test]
fn angle_cache_equals_sin_cos() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0005);
    let mut cache = estimator::ekf::AngleCache::default();
    let mut theta: f64 = 0.3;
    let mut worst: f64 = 0.0;
    for k in 0..200_000 {
        theta += if k % 1000 == 0 {
            rng.random_range(-3.0..3.0)
        } else {
            rng.random_range(-0.02..0.02)
        };
        let (s, c) = cache.sin_cos(theta);
        let (s0, c0) = theta.sin_cos();
        worst = worst.max((s - s0).abs()).max((c - c0).abs());
    }
    assert!(worst < 1e-15, "worst {worst:e}");
}

/// A row whose innovation variance is not positive stops `update_pattern` there: the rows
/// before it are applied (as `update_rows` on those rows alone does) and the call reports it.
#[test]
fn update_pattern_stops_at_a_non_positive_innovation_variance() {
    use estimator::ekf::{JointEkf, MeasRow};
    use estimator::kalman::UpdateError;
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0006);
    let a = SMatrix::<f64, 7, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let p0 = a * a.transpose() + SMatrix::identity() * 0.1;
    let x0 = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let kin: [[f64; 4]; 4] =
        std::array::from_fn(|_| std::array::from_fn(|_| rng.random_range(-1.0..1.0)));
    let nu = [0.01, -0.02, 0.03, 0.04];
    let r = [1e-3, 2e-3, -1e6, 3e-3];
    let mut pattern = JointEkf::<7>::new(1e6, 0.02, x0, p0);
    let mut reference = pattern.clone();
    let out = pattern.update_pattern::<1, 4>(&kin, &nu, &r);
    assert_eq!(out.err(), Some(UpdateError::SingularInnovation));
    let rows: Vec<MeasRow> = (0..2)
        .map(|j| MeasRow {
            kin: kin[j],
            bias_axis: (j >= 1).then_some(j - 1),
            nu: nu[j],
            r: r[j],
        })
        .collect();
    reference.update_rows(&rows).expect("the first two rows");
    assert!((pattern.x - reference.x).abs().max() < 1e-12 * reference.x.abs().max());
    assert!((pattern.p - reference.p).abs().max() < 1e-12 * reference.p.abs().max());
    assert!(pattern.x != x0, "the rows before the bad one were applied");
}
