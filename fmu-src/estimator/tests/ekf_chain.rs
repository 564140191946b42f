//! EKF chain against independent references: central finite differences for the measurement
//! Jacobian, `kinematics::forward_kinematics` + `specific_force` for the chain recursion.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use estimator::ekf::{
    EkfChain, EkfChainParams, FixedRotation, JointReport, LinkGeometry, LinkMessage,
    SensorValidity, link_kinematics, link_kinematics_jacobian, propagate_chain,
};
use kinematics::{
    Chain, DhJoint, GRAVITY, JointFrame, LinkInertia, SensorPose, Workspace, forward_kinematics,
    specific_force,
};
use nalgebra::{Matrix3, Rotation3, SMatrix, SVector, Vector3};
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

fn random_rotation(rng: &mut ChaCha8Rng) -> Rotation3<f64> {
    Rotation3::from_scaled_axis(random_vec(rng, 2.0))
}

/// A random N-joint DH chain (with offsets θ₀); the inertias do not enter the kinematics.
fn random_chain<const N: usize>(rng: &mut ChaCha8Rng) -> Chain {
    let joints = (0..N)
        .map(|_| {
            JointFrame::Dh(DhJoint {
                a: rng.random_range(-0.3..0.3),
                alpha: rng.random_range(-3.1..3.1),
                d: rng.random_range(-0.4..0.4),
                theta_offset: rng.random_range(-3.1..3.1),
            })
        })
        .collect();
    Chain {
        joints,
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

/// The DH joints of a chain built from DH joints (the presets, `random_chain`).
fn dh_joints(arm: &Chain) -> Vec<DhJoint> {
    arm.joints
        .iter()
        .filter_map(JointFrame::as_dh)
        .copied()
        .collect()
}

/// The filter's geometry of a DH chain, link by link (`LinkGeometry::from_dh`).
fn geometry_of(joints: &[DhJoint], poses: &[SensorPose]) -> Vec<LinkGeometry> {
    (0..joints.len())
        .map(|i| LinkGeometry::from_dh(&joints[i], joints.get(i + 1), &poses[i]))
        .collect()
}

/// The same chain written as general joint frames (what a URDF gives): the fixed rotation
/// `R₀ = Rx(α) Rz(θ₀)` as a rotation matrix, no offset, the next joint's origin
/// `[a, −d sin α, d cos α]` as a vector.
fn general_geometry_of(joints: &[DhJoint], poses: &[SensorPose]) -> Vec<LinkGeometry> {
    (0..joints.len())
        .map(|i| {
            let j = &joints[i];
            let r0 = Rotation3::from_axis_angle(&Vector3::x_axis(), j.alpha)
                * Rotation3::from_axis_angle(&Vector3::z_axis(), j.theta_offset);
            let next = joints.get(i + 1).map_or_else(Vector3::zeros, |n| {
                Vector3::new(n.a, -n.d * n.alpha.sin(), n.d * n.alpha.cos())
            });
            LinkGeometry::new(FixedRotation::General(r0), 0.0, next, &poses[i])
        })
        .collect()
}

/// ∂(^S a)/∂(q, q̇, q̈) analytic vs central differences, 1e-6 relative, on 2000 random
/// joints (DH or general fixed rotations), sensor poses, upstream messages and states.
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
        let pose = random_pose(&mut rng);
        // A DH joint, or a joint frame with a general fixed rotation (URDF).
        let geom = if rng.random::<bool>() {
            LinkGeometry::from_dh(&joint, Some(&next), &pose)
        } else {
            let r0 = FixedRotation::General(random_rotation(&mut rng));
            LinkGeometry::new(r0, joint.theta_offset, random_vec(&mut rng, 0.4), &pose)
        };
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

fn random_state(rng: &mut ChaCha8Rng, n: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    (
        (0..n).map(|_| rng.random_range(-2.5..2.5)).collect(),
        (0..n).map(|_| rng.random_range(-2.0..2.0)).collect(),
        (0..n).map(|_| rng.random_range(-15.0..15.0)).collect(),
    )
}

/// `kinematics::forward_kinematics` and the noise-free readings `specific_force` of the chain.
fn truth<const N: usize>(
    arm: &Chain,
    poses: &[SensorPose],
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> (Workspace, Vec<Vector3<f64>>) {
    let mut ws = Workspace::new(N);
    forward_kinematics(arm, &mut ws, q, qd, qdd);
    let acc = (0..N)
        .map(|i| specific_force(arm, &ws, i, &poses[i]))
        .collect();
    (ws, acc)
}

/// The chain recursion of `arm` (as DH joints and as general joint frames) against the
/// kinematics crate, `reps` random states and sensor poses.
fn check_recursion<const N: usize>(arm: &Chain, rng: &mut ChaCha8Rng, reps: usize) {
    for _ in 0..reps {
        let poses: Vec<SensorPose> = (0..N).map(|_| random_pose(rng)).collect();
        let (q, qd, qdd) = random_state(rng, N);
        let (ws, acc_true) = truth::<N>(arm, &poses, &q, &qd, &qdd);
        let bias: Vec<Vector3<f64>> = (0..N).map(|_| random_vec(rng, 0.3)).collect();
        let measured: Vec<Vector3<f64>> = (0..N).map(|i| acc_true[i] + bias[i]).collect();
        for geometry in [
            geometry_of(&dh_joints(arm), &poses),
            general_geometry_of(&dh_joints(arm), &poses),
        ] {
            for accel in [None, Some((&measured[..], &bias[..]))] {
                let (kin, _) = propagate_chain(&geometry, &GRAVITY, &q, &qd, &qdd, accel);
                assert_eq!(kin.len(), N);
                for i in 0..N {
                    let link = ws.link(i);
                    assert!((kin[i].omega - link.omega).norm() < 1e-9, "n = {N}: ω_{i}");
                    assert!(
                        (kin[i].omega_dot - link.omega_dot).norm() < 1e-9,
                        "n = {N}: ω̇_{i}"
                    );
                    assert!(
                        (kin[i].accel - acc_true[i]).norm() < 1e-9,
                        "n = {N}, link {i}: {} vs {}",
                        kin[i].accel,
                        acc_true[i]
                    );
                }
            }
        }
    }
}

/// Fed the true q, q̇, q̈ and noise-free readings, the chain's ω_i, ω̇_i and predicted readings
/// equal the kinematics crate's truth to 1e-9, both with measured and with model-based
/// virtual sensors, with the joints as DH parameters and as general fixed rotations; for both
/// presets and random chains of 1, 2, 3 and 12 joints, with random sensor poses.
#[test]
fn chain_recursion_equals_kinematics_truth() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0002);
    for arm in [
        kinematics::presets::table_one(),
        kinematics::presets::panda(),
    ] {
        check_recursion::<7>(&arm, &mut rng, 200);
    }
    for _ in 0..20 {
        check_recursion::<1>(&random_chain::<1>(&mut rng), &mut rng, 10);
        check_recursion::<2>(&random_chain::<2>(&mut rng), &mut rng, 10);
        check_recursion::<3>(&random_chain::<3>(&mut rng), &mut rng, 10);
        check_recursion::<12>(&random_chain::<12>(&mut rng), &mut rng, 10);
    }
}

fn params(geometry: Vec<LinkGeometry>, lag: f64) -> EkfChainParams {
    let n = geometry.len();
    EkfChainParams {
        geometry,
        gravity: GRAVITY,
        sigma_q: 3e-4,
        sigma_a: 0.054,
        encoder_lag: lag,
        snap_density: 1e6,
        bias_density: 0.02,
        nominal_bias: vec![Vector3::zeros(); n],
        accel_delay: 0.0,
        virtual_variance_scale: 1.0,
    }
}

/// The chain's sizes are checked: 1..=12 links, one nominal bias per link.
#[test]
fn chain_sizes_are_validated() {
    let p0 = SMatrix::<f64, 4, 4>::identity();
    let pose = SensorPose::from_position([0.1, 0.0, 0.0], 0.0);
    let link = LinkGeometry::from_dh(&DhJoint::new(0.0, 0.0, 0.0), None, &pose);
    for n in [1, 2, 12] {
        let chain = EkfChain::<4>::new(&params(vec![link; n], 0.0), &p0).expect("valid");
        assert_eq!(chain.joint_count(), n);
        assert_eq!(chain.messages().len(), n);
        assert_eq!(chain.kinematics().len(), n);
    }
    for n in [0, 13] {
        let e = EkfChain::<4>::new(&params(vec![link; n], 0.0), &p0).expect_err("size");
        assert_eq!(
            e.to_string(),
            format!("geometry has {n} joints (expected 1 ..= 12)")
        );
    }
    let mut p = params(vec![link; 3], 0.0);
    p.nominal_bias.pop();
    let e = EkfChain::<4>::new(&p, &p0).expect_err("short nominal_bias");
    assert_eq!(e.to_string(), "nominal_bias has 2 entries for 3 joints");
}

/// The EKF itself on `arm`: with its prediction on the true state and exact readings (zero
/// innovation), the posterior kinematics it hands on equal the truth.
fn exact_data_reproduces_truth<const N: usize>(arm: &Chain, rng: &mut ChaCha8Rng) {
    let poses: Vec<SensorPose> = (0..N).map(|_| random_pose(rng)).collect();
    let p0 = SMatrix::<f64, 7, 7>::from_diagonal(&SVector::from([
        1e-6, 1e-2, 1.0, 100.0, 1e-2, 1e-2, 1e-2,
    ]));
    let geometry = geometry_of(&dh_joints(arm), &poses);
    let mut chain = EkfChain::<7>::new(&params(geometry, 0.0), &p0).expect("valid");
    let h = 1e-3;
    let valid = SensorValidity::all_valid(N);
    let mut reports = vec![JointReport::default(); N];
    for _ in 0..20 {
        let (q0, qd0, qdd0) = random_state(rng, N);
        let qddd: Vec<f64> = (0..N).map(|_| rng.random_range(-100.0..100.0)).collect();
        let bias: Vec<Vector3<f64>> = (0..N).map(|_| random_vec(rng, 0.2)).collect();
        for i in 0..N {
            chain.joints[i].x = SVector::from([
                q0[i], qd0[i], qdd0[i], qddd[i], bias[i].x, bias[i].y, bias[i].z,
            ]);
            chain.joints[i].p = p0;
        }
        // Truth after one constant-jerk step.
        let f = estimator::discrete::transition::<4>(h);
        let mut q = vec![0.0; N];
        let mut qd = vec![0.0; N];
        let mut qdd = vec![0.0; N];
        for i in 0..N {
            let x = f * nalgebra::Vector4::new(q0[i], qd0[i], qdd0[i], qddd[i]);
            (q[i], qd[i], qdd[i]) = (x[0], x[1], x[2]);
        }
        let (ws, acc_true) = truth::<N>(arm, &poses, &q, &qd, &qdd);
        let acc: Vec<Vector3<f64>> = (0..N).map(|i| acc_true[i] + bias[i]).collect();
        chain.step(h, &q, &acc, &valid, &mut reports);
        let kin = chain.kinematics();
        for i in 0..N {
            assert!(
                reports[i].nis < 1e-12,
                "n = {N}, joint {i} NIS {}",
                reports[i].nis
            );
            assert!((kin[i].omega - ws.link(i).omega).norm() < 1e-9);
            assert!((kin[i].omega_dot - ws.link(i).omega_dot).norm() < 1e-9);
            assert!((kin[i].accel - acc_true[i]).norm() < 1e-9);
            assert!((chain.joints[i].x[2] - qdd[i]).abs() < 1e-9);
        }
    }
}

/// [`exact_data_reproduces_truth`] on the Table I arm and random chains of 2 and 12 joints.
#[test]
fn ekf_step_on_exact_data_reproduces_truth() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0003);
    exact_data_reproduces_truth::<7>(&kinematics::presets::table_one(), &mut rng);
    exact_data_reproduces_truth::<2>(&random_chain::<2>(&mut rng), &mut rng);
    exact_data_reproduces_truth::<12>(&random_chain::<12>(&mut rng), &mut rng);
}

/// Noisy readings of a multi-sine motion of `arm` (1 kHz), step by step.
struct NoisyRun<'a, const N: usize> {
    arm: &'a Chain,
    poses: Vec<SensorPose>,
    amp: Vec<f64>,
    freq: Vec<f64>,
    rng: ChaCha8Rng,
}

impl<const N: usize> NoisyRun<'_, N> {
    /// `(q_meas, acc)` at time `t`.
    fn readings(&mut self, t: f64) -> (Vec<f64>, Vec<Vector3<f64>>) {
        use rand_distr::{Distribution, Normal};
        let noise_q = Normal::new(0.0, 3e-4).expect("normal");
        let noise_a = Normal::new(0.0, 0.054).expect("normal");
        let w: Vec<f64> = (0..N)
            .map(|i| 2.0 * std::f64::consts::PI * self.freq[i])
            .collect();
        let q: Vec<f64> = (0..N).map(|i| self.amp[i] * (w[i] * t).sin()).collect();
        let qd: Vec<f64> = (0..N)
            .map(|i| self.amp[i] * w[i] * (w[i] * t).cos())
            .collect();
        let qdd: Vec<f64> = (0..N)
            .map(|i| -self.amp[i] * w[i] * w[i] * (w[i] * t).sin())
            .collect();
        let (_, acc_true) = truth::<N>(self.arm, &self.poses, &q, &qd, &qdd);
        let q_meas = (0..N)
            .map(|i| q[i] + noise_q.sample(&mut self.rng))
            .collect();
        let acc = (0..N)
            .map(|i| {
                acc_true[i]
                    + Vector3::new(
                        noise_a.sample(&mut self.rng),
                        noise_a.sample(&mut self.rng),
                        noise_a.sample(&mut self.rng),
                    )
            })
            .collect();
        (q_meas, acc)
    }
}

fn noisy_run<const N: usize>(arm: &Chain, seed: u64) -> NoisyRun<'_, N> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    NoisyRun {
        arm,
        poses: (0..N).map(|_| random_pose(&mut rng)).collect(),
        amp: (0..N).map(|_| rng.random_range(0.05..0.8)).collect(),
        freq: (0..N).map(|_| rng.random_range(0.1..2.0)).collect(),
        rng,
    }
}

/// One chain written two ways, as DH joints (`Rx(α)` in structured form, `θ = q + θ₀`) and as
/// general joint frames (`R₀ = Rx(α) Rz(θ₀)` as a matrix, `θ = q`): over a seeded noisy run
/// the two EKF chains' estimates agree to 1e-12 relative (`|a − b| / (|b| + RMS(b))`, the
/// floor of a last-bit change, see `tests/reference_equivalence.rs`), for both presets and a
/// random 12-joint chain with offsets.
#[test]
fn dh_and_general_fixed_rotations_give_the_same_estimates() {
    fn compare<const N: usize>(arm: &Chain, seed: u64) -> f64 {
        let mut run = noisy_run::<N>(arm, seed);
        let p0 = SMatrix::<f64, 7, 7>::from_diagonal(&SVector::from([
            1e-6, 1.0, 100.0, 1e5, 0.09, 0.09, 0.09,
        ]));
        let mut dh =
            EkfChain::<7>::new(&params(geometry_of(&dh_joints(arm), &run.poses), 5e-4), &p0)
                .expect("valid");
        let general = general_geometry_of(&dh_joints(arm), &run.poses);
        let mut gen_chain = EkfChain::<7>::new(&params(general, 5e-4), &p0).expect("valid");
        let valid = SensorValidity::all_valid(N);
        let mut reports = vec![JointReport::default(); N];
        let steps = 3000;
        // Per joint and quantity (q, q̇, q̈): the largest |a − b|, and Σ b² for the RMS.
        let mut worst = vec![[0.0f64; 3]; N];
        let mut sum_sq = vec![[0.0f64; 3]; N];
        let mut differing = 0usize;
        for k in 1..=steps {
            let (q_meas, acc) = run.readings(k as f64 * 1e-3);
            dh.step(1e-3, &q_meas, &acc, &valid, &mut reports);
            gen_chain.step(1e-3, &q_meas, &acc, &valid, &mut reports);
            for i in 0..N {
                for s in 0..3 {
                    let (a, b) = (gen_chain.joints[i].x[s], dh.joints[i].x[s]);
                    worst[i][s] = worst[i][s].max((a - b).abs());
                    sum_sq[i][s] += b * b;
                    differing += usize::from(a.to_bits() != b.to_bits());
                }
            }
        }
        assert!(
            differing > 0 || N == 7,
            "n = {N}: the two forms ran the same arithmetic"
        );
        let mut rel: f64 = 0.0;
        for i in 0..N {
            for s in 0..3 {
                let rms = (sum_sq[i][s] / steps as f64).sqrt();
                rel = rel.max(worst[i][s] / rms);
            }
        }
        rel
    }
    let table_one = compare::<7>(&kinematics::presets::table_one(), 11);
    let panda = compare::<7>(&kinematics::presets::panda(), 12);
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let random = compare::<12>(&random_chain::<12>(&mut rng), 14);
    eprintln!(
        "largest relative difference DH vs general: table_one {table_one:.1e}, panda {panda:.1e}, \
         random 12 joints {random:.1e}"
    );
    for rel in [table_one, panda, random] {
        assert!(rel <= 1e-12, "relative difference {rel:e}");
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

    /// Run the EKF chain of `arm` on a random smooth motion with noisy readings and random
    /// dropouts; every joint's covariance must stay symmetric positive definite at every step.
    fn run_on<const NX: usize, const N: usize>(
        arm: &Chain,
        seed: u64,
        steps: usize,
        h: f64,
        drop_rate: f64,
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let poses: Vec<SensorPose> = (0..N).map(|_| random_pose(&mut rng)).collect();
        let p0 = SMatrix::<f64, NX, NX>::from_fn(|i, j| {
            if i == j {
                [1e-6, 1.0, 100.0, 1e5, 0.09, 0.09, 0.09][i]
            } else {
                0.0
            }
        });
        let geometry = geometry_of(&dh_joints(arm), &poses);
        let mut chain = EkfChain::<NX>::new(&params(geometry, 5e-4), &p0).expect("valid");
        let amp: Vec<f64> = (0..N).map(|_| rng.random_range(0.05..0.8)).collect();
        let freq: Vec<f64> = (0..N).map(|_| rng.random_range(0.1..2.0)).collect();
        let noise_q = Normal::new(0.0, 3e-4).expect("normal");
        let noise_a = Normal::new(0.0, 0.054).expect("normal");
        let mut reports = vec![JointReport::default(); N];
        let mut valid = SensorValidity::all_valid(N);
        for k in 1..=steps {
            let t = k as f64 * h;
            let w: Vec<f64> = (0..N)
                .map(|i| 2.0 * std::f64::consts::PI * freq[i])
                .collect();
            let q: Vec<f64> = (0..N).map(|i| amp[i] * (w[i] * t).sin()).collect();
            let qd: Vec<f64> = (0..N).map(|i| amp[i] * w[i] * (w[i] * t).cos()).collect();
            let qdd: Vec<f64> = (0..N)
                .map(|i| -amp[i] * w[i] * w[i] * (w[i] * t).sin())
                .collect();
            let (_, acc_true) = truth::<N>(arm, &poses, &q, &qd, &qdd);
            let q_meas: Vec<f64> = (0..N).map(|i| q[i] + noise_q.sample(&mut rng)).collect();
            let acc: Vec<Vector3<f64>> = (0..N)
                .map(|i| {
                    acc_true[i]
                        + Vector3::new(
                            noise_a.sample(&mut rng),
                            noise_a.sample(&mut rng),
                            noise_a.sample(&mut rng),
                        )
                })
                .collect();
            for i in 0..N {
                valid.encoder[i] = rng.random::<f64>() >= drop_rate;
                valid.accel[i] = rng.random::<f64>() >= drop_rate;
            }
            chain.step(h, &q_meas, &acc, &valid, &mut reports);
            for (i, j) in chain.joints.iter().enumerate() {
                assert!(
                    is_spd(&j.p),
                    "n = {N}, seed {seed} step {k} joint {i}: P not SPD\n{}",
                    j.p
                );
                assert!(
                    !reports[i].rejected,
                    "n = {N}, seed {seed} step {k} joint {i}: update rejected"
                );
            }
        }
    }

    /// [`run_on`] on one of the presets.
    fn run<const NX: usize>(seed: u64, steps: usize, h: f64, drop_rate: f64) {
        let arm = if seed.is_multiple_of(2) {
            kinematics::presets::table_one()
        } else {
            kinematics::presets::panda()
        };
        run_on::<NX, 7>(&arm, seed, steps, h, drop_rate);
    }

    /// [`run_on`] on random chains of 2 and 12 joints.
    #[test]
    fn covariance_stays_spd_on_2_and_12_joint_chains() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0007);
        for seed in 0..2 {
            run_on::<7, 2>(&random_chain::<2>(&mut rng), seed, 2500, 1e-3, 0.1);
            run_on::<4, 2>(&random_chain::<2>(&mut rng), seed, 2500, 1e-3, 0.1);
            run_on::<7, 12>(&random_chain::<12>(&mut rng), seed, 2500, 1e-3, 0.1);
            run_on::<4, 12>(&random_chain::<12>(&mut rng), seed, 2500, 1e-3, 0.1);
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
