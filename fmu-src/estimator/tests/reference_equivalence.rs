//! The structured EKF chain and KF (block-triangular predict, the EKF's rank-one row downdates
//! with the accelerometer rows as one 3×3 block,
//! component-wise kinematics, …) against straightforward reference implementations kept here:
//! dense 7×7 `F P Fᵀ + Q`, the batch Joseph update with Cholesky ([`joseph_update`]), link
//! kinematics from full rotation matrices, eqs. 3, 3b, 3c, 4, 8 written out as in the paper.
//! On a study run (the Table I plant, default multi-sine, every sensor effect on, 1 kHz) the
//! estimates must agree to a few 1e-12 relative: the fast paths only reorder floating-point
//! arithmetic. That is the floor for any reordering: q̈ is the innovation (a difference of
//! two nearly equal angles, known to an ulp) times a gain of order 1e4 s⁻², so a last-bit
//! change of the innovation moves q̈ by ~1e-12 of its RMS. Measured (largest over the run of
//! `|fast − ref| / (|ref| + RMS(ref))`, q, q̇, q̈): EKF 7e-16, 5e-13, 1.1e-12; KF 5e-16, 7e-13,
//! 1.9e-12. The previous (pre-optimisation) EKF against the same reference: 9e-16, 6e-13,
//! 6e-13 (its KF used these very dense expressions: 0).
//!
//! `cargo test -p estimator --test reference_equivalence -- --nocapture` prints the largest
//! relative differences.

use estimator::discrete::{process_noise, transition};
use estimator::kalman::joseph_update;
use estimator::{EstimatorConfig, EstimatorKind, JointFlags, JointStateEstimator, Measurement};
use kinematics::{DhJoint, SensorPose};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use plant::{JointVector, Plant, PlantConfig, PlantInputs};
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

type M7 = SMatrix<f64, 7, 7>;
type V7 = SVector<f64, 7>;

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// What link i − 1 hands on (frame i − 1), with the variances of the noise bookkeeping.
#[derive(Clone, Copy)]
struct Message {
    omega: Vector3<f64>,
    omega_dot: Vector3<f64>,
    a_v: Vector3<f64>,
    var_a_v: f64,
    var_omega: f64,
    var_omega_dot: f64,
}

/// Link i's kinematics at `(q, q̇, q̈)` from the incoming message, with full matrices:
/// `E = (^{i−1}R_i)ᵀ`, `ω = E ω' + q̇ z` (3b), `ω̇ = E ω̇' + (E ω') × q̇ z + q̈ z` (3c),
/// `a_S = E a_v' + ω̇ × X_S + ω × (ω × X_S)` (3), model reading `R_Sᵀ a_S` (8).
/// Returns `(ω, ω̇, reading, ∂reading/∂(q, q̇, q̈))`.
fn link(
    joint: &DhJoint,
    pose: &SensorPose,
    msg: &Message,
    q: f64,
    qd: f64,
    qdd: f64,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>, Matrix3<f64>) {
    let e = joint.rotation(q).matrix().transpose();
    let x = pose.position();
    let r_s = pose.rotation().matrix().transpose();
    let (w, wd, al) = (e * msg.omega, e * msg.omega_dot, e * msg.a_v);
    let omega = w + Z * qd;
    let omega_dot = wd + w.cross(&(Z * qd)) + Z * qdd;
    let a_s = al + omega_dot.cross(&x) + omega.cross(&omega.cross(&x));
    // ∂E/∂q u = (E u) × z for every incoming vector u.
    let (dw, dwd, dal) = (w.cross(&Z), wd.cross(&Z), al.cross(&Z));
    let d_omega_dot_q = dwd + dw.cross(&(Z * qd));
    let da_q =
        dal + d_omega_dot_q.cross(&x) + dw.cross(&omega.cross(&x)) + omega.cross(&dw.cross(&x));
    let da_qd = w.cross(&Z).cross(&x) + Z.cross(&omega.cross(&x)) + omega.cross(&Z.cross(&x));
    let da_qdd = Z.cross(&x);
    let jac = r_s * Matrix3::from_columns(&[da_q, da_qd, da_qdd]);
    (omega, omega_dot, r_s * a_s, jac)
}

/// The reference EKF chain: seven 7-state filters `[q, q̇, q̈, q⃛, b]` in dense algebra.
struct Reference {
    cfg: EstimatorConfig,
    joints: [DhJoint; 7],
    x: [V7; 7],
    p: [M7; 7],
}

impl Reference {
    fn new(cfg: &EstimatorConfig, q0: &[f64]) -> Self {
        let s = &cfg.initial_std;
        let std = [s.q, s.qd, s.qdd, s.qddd, s.bias, s.bias, s.bias];
        let p0 = M7::from_diagonal(&V7::from_fn(|i, _| std[i] * std[i]));
        Self {
            cfg: cfg.clone(),
            joints: std::array::from_fn(|i| {
                *cfg.chain.joints()[i]
                    .as_dh()
                    .expect("the reference is for DH chains")
            }),
            x: std::array::from_fn(|i| {
                let b = cfg.sensor_biases[i];
                V7::from([q0[i], 0.0, 0.0, 0.0, b.x, b.y, b.z])
            }),
            p: [p0; 7],
        }
    }

    fn step(&mut self, h: f64, m: &Measurement) {
        let c = &self.cfg;
        // F, Q of the 7-state model: constant jerk (eq. 1) and random-walk biases.
        let mut f = M7::identity();
        f.fixed_view_mut::<4, 4>(0, 0)
            .copy_from(&transition::<4>(h));
        let mut q = M7::zeros();
        q.fixed_view_mut::<4, 4>(0, 0)
            .copy_from(&process_noise::<4>(h, c.snap_density));
        for k in 4..7 {
            q[(k, k)] = c.bias_random_walk_density * h;
        }
        let back = transition::<4>(-c.accelerometer_delay); // F(−δ)
        let tau = c.encoder_lag;
        let enc = nalgebra::RowVector4::new(1.0, -tau, tau * tau, -tau * tau * tau);
        let (sa2, sq2) = (c.sigma_a * c.sigma_a, c.sigma_q * c.sigma_q);
        let mut msg = Message {
            omega: Vector3::zeros(),
            omega_dot: Vector3::zeros(),
            a_v: -c.gravity,
            var_a_v: 0.0,
            var_omega: 0.0,
            var_omega_dot: 0.0,
        };
        for i in 0..7 {
            let (joint, pose) = (&self.joints[i], &c.sensor_poses[i]);
            let next = self
                .joints
                .get(i + 1)
                .map_or_else(Vector3::zeros, DhJoint::origin);
            self.x[i] = f * self.x[i];
            let p = f * self.p[i] * f.transpose() + q;
            self.p[i] = (p + p.transpose()) * 0.5;
            let x = self.x[i];
            let xd = back * x.fixed_rows::<4>(0);
            let (omega, _, reading, jac) = link(joint, pose, &msg, xd[0], xd[1], xd[2]);
            let bias = Vector3::new(x[4], x[5], x[6]);
            let r_acc = sa2
                + c.virtual_sensor_variance_scale
                    * (msg.var_a_v
                        + pose.position().norm_squared()
                            * (msg.var_omega_dot + 4.0 * omega.norm_squared() * msg.var_omega));
            // H = [enc, 0; ∂a/∂(q, q̇, q̈) F(−δ), I₃], ν = y − h(x).
            let mut hm = SMatrix::<f64, 4, 7>::zeros();
            hm.fixed_view_mut::<1, 4>(0, 0).copy_from(&enc);
            let mut j4 = SMatrix::<f64, 3, 4>::zeros();
            j4.fixed_view_mut::<3, 3>(0, 0).copy_from(&jac);
            hm.fixed_view_mut::<3, 4>(1, 0).copy_from(&(j4 * back));
            hm.fixed_view_mut::<3, 3>(1, 4)
                .copy_from(&Matrix3::identity());
            let acc_nu = m.acc[i] - (reading + bias);
            let nu = SVector::<f64, 4>::new(
                m.q_meas[i] - (enc * x.fixed_rows::<4>(0))[0],
                acc_nu.x,
                acc_nu.y,
                acc_nu.z,
            );
            let r = SVector::<f64, 4>::new(sq2, r_acc, r_acc, r_acc);
            joseph_update(&mut self.x[i], &mut self.p[i], &hm, &nu, &r).expect("update");
            // Hand on (eq. 4) from the posterior.
            let (x, p) = (self.x[i], self.p[i]);
            let xd = back * x.fixed_rows::<4>(0);
            let (omega, omega_dot, _, _) = link(joint, pose, &msg, xd[0], xd[1], xd[2]);
            let bias = Vector3::new(x[4], x[5], x[6]);
            let var_omega = msg.var_omega + p[(1, 1)];
            let w_sq = (omega - Z * x[1]).norm_squared();
            let var_omega_dot = msg.var_omega_dot + p[(2, 2)] + w_sq * p[(1, 1)];
            let lever = next - pose.position();
            let a_v = pose.rotation().matrix() * (m.acc[i] - bias)
                + omega_dot.cross(&lever)
                + omega.cross(&omega.cross(&lever));
            let var_bias = (p[(4, 4)] + p[(5, 5)] + p[(6, 6)]) / 3.0;
            msg = Message {
                omega,
                omega_dot,
                a_v,
                var_a_v: sa2
                    + var_bias
                    + lever.norm_squared()
                        * (var_omega_dot + 4.0 * omega.norm_squared() * var_omega),
                var_omega,
                var_omega_dot,
            };
        }
    }
}

/// The reference constant-jerk KF of one joint: dense `F P Fᵀ + Q`, batch Joseph update.
struct ReferenceKf {
    x: SVector<f64, 4>,
    p: SMatrix<f64, 4, 4>,
}

/// Measurements of a study run: the default plant (every sensor effect on) following the
/// default multi-sine for `seconds` at 1 kHz.
fn study(seconds: f64) -> (PlantConfig, Vec<Measurement>) {
    let cfg = PlantConfig::default();
    let mut plant = Plant::new(cfg.clone()).expect("plant");
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default()))
        .expect("trajectory");
    let h = 1e-3;
    let mut out = Vec::new();
    for k in 0..(seconds / h).round() as usize {
        let r = traj.reference(k as f64 * h).expect("sample");
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .expect("inputs");
        plant.step(h).expect("plant step");
        let o = plant.outputs();
        out.push(Measurement {
            q_meas: o.q_meas.as_slice().to_vec(),
            acc: o.acc.to_vec(),
        });
    }
    (cfg, out)
}

/// Tolerance on [`compare`]'s relative differences (see the crate doc for the measured values).
const TOLERANCE: f64 = 4e-12;

/// Largest `|a − b| / (|b| + scale)` over the run, per derivative order, where `scale` is the
/// RMS of the reference estimate of that order over the run (so that zero crossings do not
/// divide by zero).
fn compare(fast: &[[[f64; 7]; 3]], reference: &[[[f64; 7]; 3]]) -> [f64; 3] {
    let n = reference.len() as f64;
    std::array::from_fn(|d| {
        let rms = (reference
            .iter()
            .map(|e| e[d].iter().map(|v| v * v).sum::<f64>() / 7.0)
            .sum::<f64>()
            / n)
            .sqrt();
        fast.iter()
            .zip(reference)
            .flat_map(|(a, b)| {
                (0..7).map(move |i| (a[d][i] - b[d][i]).abs() / (b[d][i].abs() + rms))
            })
            .fold(0.0, f64::max)
    })
}

#[test]
fn ekf_chain_equals_the_dense_reference_on_a_study_run() {
    let (plant_cfg, data) = study(3.0);
    let truth = Plant::new(plant_cfg).expect("plant").truth().clone();
    let cfg = EstimatorConfig {
        sensor_poses: truth.true_poses.to_vec(),
        sensor_biases: truth.bias.to_vec(),
        ..EstimatorConfig::with_kind(EstimatorKind::Ekf)
    };
    assert!(cfg.bias_states);
    let mut fast = JointStateEstimator::new(cfg.clone()).expect("config");
    let mut reference = Reference::new(&cfg, &data[0].q_meas);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (k, m) in data.iter().enumerate() {
        let e = fast.step(1e-3, m);
        for f in &e.flags {
            assert!(
                !f.contains(JointFlags::DIVERGENCE_RESET)
                    && !f.contains(JointFlags::NUMERIC_RESET)
                    && !f.contains(JointFlags::UPDATE_REJECTED),
                "step {k}: {f:?}"
            );
        }
        if k > 0 {
            reference.step(1e-3, m);
        }
        a.push([&e.q, &e.qd, &e.qdd].map(|v| std::array::from_fn(|i| v[i])));
        b.push(std::array::from_fn(|d| {
            std::array::from_fn(|i| reference.x[i][d])
        }));
    }
    let worst = compare(&a, &b);
    println!(
        "EKF: largest relative differences (q, q̇, q̈) {:.2e} {:.2e} {:.2e}",
        worst[0], worst[1], worst[2]
    );
    // The run moves: the estimates are not trivially equal.
    assert!(b.iter().any(|e| e[2].iter().any(|v| v.abs() > 1.0)));
    for (d, w) in worst.iter().enumerate() {
        assert!(*w < TOLERANCE, "derivative {d}: {w:e}");
    }
}

#[test]
fn kf_equals_the_dense_reference_on_a_study_run() {
    let (_, data) = study(3.0);
    let cfg = EstimatorConfig::with_kind(EstimatorKind::Kf);
    let mut fast = JointStateEstimator::new(cfg.clone()).expect("config");
    let s = &cfg.initial_std;
    let p0 = SMatrix::<f64, 4, 4>::from_diagonal(&SVector::<f64, 4>::new(
        s.q * s.q,
        s.qd * s.qd,
        s.qdd * s.qdd,
        s.qddd * s.qddd,
    ));
    let mut reference: [ReferenceKf; 7] = std::array::from_fn(|i| ReferenceKf {
        x: SVector::<f64, 4>::new(data[0].q_meas[i], 0.0, 0.0, 0.0),
        p: p0,
    });
    let h = 1e-3;
    let f = transition::<4>(h);
    let q = process_noise::<4>(h, cfg.kf_snap_density);
    let tau = cfg.encoder_lag;
    let enc = SMatrix::<f64, 1, 4>::new(1.0, -tau, tau * tau, -tau * tau * tau);
    let r = SVector::<f64, 1>::new(cfg.sigma_q * cfg.sigma_q);
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (k, m) in data.iter().enumerate() {
        let e = fast.step(h, m);
        if k > 0 {
            for (i, kf) in reference.iter_mut().enumerate() {
                kf.x = f * kf.x;
                let p = f * kf.p * f.transpose() + q;
                kf.p = (p + p.transpose()) * 0.5;
                let nu = SVector::<f64, 1>::new(m.q_meas[i] - (enc * kf.x)[0]);
                joseph_update(&mut kf.x, &mut kf.p, &enc, &nu, &r).expect("update");
            }
        }
        a.push([&e.q, &e.qd, &e.qdd].map(|v| std::array::from_fn(|i| v[i])));
        b.push(std::array::from_fn(|d| {
            std::array::from_fn(|i| reference[i].x[d])
        }));
    }
    let worst = compare(&a, &b);
    println!(
        "KF: largest relative differences (q, q̇, q̈) {:.2e} {:.2e} {:.2e}",
        worst[0], worst[1], worst[2]
    );
    for (d, w) in worst.iter().enumerate() {
        assert!(*w < TOLERANCE, "derivative {d}: {w:e}");
    }
}
