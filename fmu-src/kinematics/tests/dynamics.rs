//! Behavioural tests of the dynamics algorithms, each against an independent reference:
//! a second algorithm, finite differences, energy balance or a closed form.

use kinematics::presets::{joint_limits_panda, joint_limits_table_one, panda, table_one};
use kinematics::{
    Arm, Chain, DhJoint, GRAVITY, JointLimits, LinkInertia, Workspace, aba, coriolis_and_gravity,
    gravity_torque, kinetic_energy, mass_matrix, potential_energy, rnea,
};
use nalgebra::{Matrix3, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V7 = SVector<f64, 7>;

fn presets() -> [(&'static str, Arm, JointLimits); 2] {
    [
        ("table_one", table_one(), joint_limits_table_one()),
        ("panda", panda(), joint_limits_panda()),
    ]
}

/// A random state inside the joint limits (q), and within ±limit (q̇, q̈, τ up to 0.5 τ_max).
fn random_state(rng: &mut ChaCha8Rng, lim: &JointLimits) -> (V7, V7, V7, V7) {
    let q = V7::from_fn(|i, _| rng.random_range(lim.q_min[i]..lim.q_max[i]));
    let qd = V7::from_fn(|i, _| rng.random_range(-lim.qd_max[i]..lim.qd_max[i]));
    let qdd = V7::from_fn(|i, _| rng.random_range(-lim.qdd_max[i]..lim.qdd_max[i]));
    let tau = V7::from_fn(|i, _| rng.random_range(-0.5 * lim.tau_max[i]..0.5 * lim.tau_max[i]));
    (q, qd, qdd, tau)
}

fn rel_err<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>) -> f64 {
    (a - b).norm() / b.norm().max(1.0)
}

#[test]
fn presets_are_physically_valid() {
    for (name, arm, _) in presets() {
        assert_eq!(arm.validate(), Ok(()), "{name}");
        assert_eq!(arm.gravity, GRAVITY);
    }
}

#[test]
fn rnea_then_aba_returns_the_accelerations() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut ws = Workspace::new();
    for (name, arm, lim) in presets() {
        for _ in 0..200 {
            let (q, qd, qdd, _) = random_state(&mut rng, &lim);
            let tau = rnea(&arm, &mut ws, &q, &qd, &qdd);
            let back = aba(&arm, &mut ws, &q, &qd, &tau, false);
            assert!(rel_err(&back, &qdd) < 1e-9, "{name}: {back} vs {qdd}");
            // Rigid-joint limit: τ_m = rnea + B q̈ must drive ABA-with-armature to the same q̈.
            let b = V7::from(arm.rotor_inertia);
            let tau_m = tau + b.component_mul(&qdd);
            let back = aba(&arm, &mut ws, &q, &qd, &tau_m, true);
            assert!(
                rel_err(&back, &qdd) < 1e-9,
                "{name} with rotor: {back} vs {qdd}"
            );
        }
    }
}

#[test]
fn crba_columns_equal_rnea_differences_and_matrix_is_spd() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut ws = Workspace::new();
    for (name, arm, lim) in presets() {
        for _ in 0..50 {
            let (q, _, _, _) = random_state(&mut rng, &lim);
            let m = mass_matrix(&arm, &mut ws, &q);
            let g = gravity_torque(&arm, &mut ws, &q);
            for j in 0..7 {
                let e_j = V7::from_fn(|i, _| if i == j { 1.0 } else { 0.0 });
                let column = rnea(&arm, &mut ws, &q, &V7::zeros(), &e_j) - g;
                let crba: V7 = m.column(j).into_owned();
                assert!(rel_err(&crba, &column) < 1e-12, "{name} column {j}");
            }
            assert!((m - m.transpose()).norm() < 1e-14 * m.norm());
            assert!(m.cholesky().is_some(), "{name}: M not positive definite");
        }
    }
}

#[test]
fn aba_equals_crba_cholesky_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut ws = Workspace::new();
    for (name, arm, lim) in presets() {
        for _ in 0..100 {
            let (q, qd, _, tau) = random_state(&mut rng, &lim);
            let bias = coriolis_and_gravity(&arm, &mut ws, &q, &qd);
            for with_rotor in [false, true] {
                let mut m = mass_matrix(&arm, &mut ws, &q);
                if with_rotor {
                    for i in 0..7 {
                        m[(i, i)] += arm.rotor_inertia[i];
                    }
                }
                let chol = m.cholesky().expect("SPD mass matrix");
                let expected = chol.solve(&(tau - bias));
                let got = aba(&arm, &mut ws, &q, &qd, &tau, with_rotor);
                assert!(rel_err(&got, &expected) < 1e-9, "{name} rotor={with_rotor}");
            }
        }
    }
}

#[test]
fn kinetic_energy_is_half_qd_m_qd() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let mut ws = Workspace::new();
    for (name, arm, lim) in presets() {
        for _ in 0..50 {
            let (q, qd, _, _) = random_state(&mut rng, &lim);
            let t = kinetic_energy(&arm, &mut ws, &q, &qd);
            let m = mass_matrix(&arm, &mut ws, &q);
            let expected = 0.5 * qd.dot(&(m * qd));
            assert!((t - expected).abs() < 1e-12 * expected.max(1.0), "{name}");
        }
    }
}

#[test]
fn gravity_torque_is_gradient_of_potential_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut ws = Workspace::new();
    let h = 1e-6;
    for (name, arm, lim) in presets() {
        for _ in 0..20 {
            let (q, _, _, _) = random_state(&mut rng, &lim);
            let g = gravity_torque(&arm, &mut ws, &q);
            let grad = V7::from_fn(|j, _| {
                let mut qp = q;
                let mut qm = q;
                qp[j] += h;
                qm[j] -= h;
                (potential_energy(&arm, &mut ws, &qp) - potential_energy(&arm, &mut ws, &qm))
                    / (2.0 * h)
            });
            // Central difference: truncation ~h², round-off ~eps·V/h ≈ 1e-9.
            assert!(
                (g - grad).norm() < 1e-7 * g.norm().max(1.0),
                "{name}: {g} vs {grad}"
            );
        }
    }
}

/// `d/dt (T + V) = q̇ᵀ τ` along the flow of ABA: the energy is differentiated numerically
/// along (q̇, q̈), independent of the dynamics algorithms.
#[test]
fn energy_rate_equals_joint_power() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut ws = Workspace::new();
    let h = 1e-6;
    for (name, arm, lim) in presets() {
        for k in 0..40 {
            let (q, qd, _, tau_rand) = random_state(&mut rng, &lim);
            // Half of the cases free (τ = 0: energy conserved), half driven.
            let tau = if k % 2 == 0 { V7::zeros() } else { tau_rand };
            let qdd = aba(&arm, &mut ws, &q, &qd, &tau, false);
            let mut energy = |q: V7, qd: V7| {
                kinetic_energy(&arm, &mut ws, &q, &qd) + potential_energy(&arm, &mut ws, &q)
            };
            let rate =
                (energy(q + h * qd, qd + h * qdd) - energy(q - h * qd, qd - h * qdd)) / (2.0 * h);
            let power = qd.dot(&tau);
            let scale = (qd.abs().dot(&tau.abs()) + 1.0) * 1e-6;
            assert!(
                (rate - power).abs() < scale,
                "{name} k={k}: dE/dt {rate} vs q̇ᵀτ {power}"
            );
        }
    }
}

/// Closed form: a single link swinging about a horizontal axis, COM at distance l on x_1:
/// `τ = (I_zz + m l²) q̈ + m g l cos q` (x_1 horizontal at q = 0).
#[test]
fn single_pendulum_matches_closed_form() {
    let (m, l, izz) = (2.0, 0.3, 0.05);
    let chain: Chain<1> = Chain {
        joints: [DhJoint::new(0.0, std::f64::consts::FRAC_PI_2, 0.2)],
        links: [LinkInertia {
            mass: m,
            com: Vector3::new(l, 0.0, 0.0),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(0.01, 0.04, izz)),
        }],
        rotor_inertia: [0.1],
        gravity: GRAVITY,
    };
    chain.validate().expect("valid chain");
    let mut ws = Workspace::<1>::new();
    for &(q, qd, qdd) in &[(0.0, 0.0, 0.0), (0.7, 1.5, -2.0), (-2.1, -3.0, 4.0)] {
        let (q, qd, qdd) = (
            SVector::from([q]),
            SVector::from([qd]),
            SVector::from([qdd]),
        );
        let tau = rnea(&chain, &mut ws, &q, &qd, &qdd)[0];
        let expected = (izz + m * l * l) * qdd[0] + m * 9.81 * l * q[0].cos();
        assert!((tau - expected).abs() < 1e-12, "{tau} vs {expected}");
        let qdd_rotor = aba(&chain, &mut ws, &q, &qd, &SVector::from([tau]), true)[0];
        let expected = (tau - m * 9.81 * l * q[0].cos()) / (izz + m * l * l + 0.1);
        assert!((qdd_rotor - expected).abs() < 1e-12);
        // V = m g (height of COM): the joint origin sits at [0, −0.2, 0] (level with the base),
        // x_1 = [cos q, 0, sin q] in the base, so the height is l sin q.
        let v = potential_energy(&chain, &mut ws, &q);
        assert!((v - m * 9.81 * l * q[0].sin()).abs() < 1e-12);
        let t = kinetic_energy(&chain, &mut ws, &q, &qd);
        assert!((t - 0.5 * (izz + m * l * l) * qd[0] * qd[0]).abs() < 1e-12);
    }
}

#[test]
fn validate_rejects_unphysical_parameters() {
    let good = panda();
    let mut bad = good.clone();
    bad.links[2].mass = 0.0;
    assert!(matches!(
        bad.validate(),
        Err(kinematics::KinematicsError::NonPositiveMass { link: 2, .. })
    ));
    let mut bad = good.clone();
    bad.links[4].inertia_com[(0, 0)] = -0.1;
    assert!(bad.validate().is_err());
    let mut bad = good.clone();
    // Principal moments 1, 1, 3: positive definite but no real body (3 > 1 + 1).
    bad.links[0].inertia_com = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
    assert!(matches!(
        bad.validate(),
        Err(kinematics::KinematicsError::TriangleInequality { link: 0 })
    ));
    let mut bad = good.clone();
    bad.links[1].inertia_com[(0, 1)] += 1e-3;
    assert!(matches!(
        bad.validate(),
        Err(kinematics::KinematicsError::InertiaNotSymmetric { link: 1 })
    ));
    let mut bad = good.clone();
    bad.joints[6].d = f64::NAN;
    assert!(matches!(
        bad.validate(),
        Err(kinematics::KinematicsError::NonFinite { index: 6, .. })
    ));
    let mut bad = good.clone();
    bad.rotor_inertia[3] = -0.1;
    assert!(matches!(
        bad.validate(),
        Err(kinematics::KinematicsError::NegativeRotorInertia { joint: 3, .. })
    ));
    let mut bad = good;
    bad.links[5].com.x = f64::INFINITY;
    assert!(bad.validate().is_err());
}

#[test]
fn chain_round_trips_through_json() {
    for (name, arm, lim) in presets() {
        let text = serde_json::to_string(&arm).expect("serialise");
        let back: Arm = serde_json::from_str(&text).expect("deserialise");
        assert_eq!(back, arm, "{name}");
        let text = serde_json::to_string(&lim).expect("serialise");
        let back: JointLimits = serde_json::from_str(&text).expect("deserialise");
        assert_eq!(back, lim);
    }
    // A wrong number of joints is an error, not a panic.
    let text = serde_json::to_string(&panda()).expect("serialise");
    assert!(serde_json::from_str::<Chain<6>>(&text).is_err());
}

#[test]
fn joint_limits_are_ordered_and_positive() {
    for (name, _, lim) in presets() {
        for i in 0..7 {
            assert!(lim.q_min[i] < lim.q_max[i], "{name} joint {i}");
            assert!(lim.qd_max[i] > 0.0 && lim.qdd_max[i] > 0.0 && lim.qddd_max[i] > 0.0);
            assert!(lim.tau_max[i] > 0.0);
        }
    }
}
