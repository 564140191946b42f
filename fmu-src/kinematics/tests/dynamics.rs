//! Behavioural tests of the dynamics algorithms, each against an independent reference:
//! a second algorithm, finite differences, energy balance or a closed form; on the presets
//! (7 joints, modified DH), the Panda written as placements and random chains of 1, 2, 3 and 12
//! joints mixing DH joints and placements (`common::chains`).
#![allow(clippy::unwrap_used, clippy::needless_range_loop)] // tests may unwrap; per-joint indexing

mod common;

use common::{chains, random_dh_chain, random_rotation, random_state, rel_err};
use kinematics::presets::{joint_limits_panda, joint_limits_table_one, panda, table_one};
use kinematics::{
    Chain, DhJoint, GRAVITY, JointFrame, JointLimits, KinematicsError, LinkInertia, MAX_JOINTS,
    SensorPose, Workspace, aba, coriolis_and_gravity, forward_kinematics, gravity_torque,
    kinetic_energy, mass_matrix, potential_energy, rnea, specific_force,
};
use nalgebra::{DVector, Matrix3, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn presets() -> [(&'static str, Chain, JointLimits); 2] {
    [
        ("table_one", table_one(), joint_limits_table_one()),
        ("panda", panda(), joint_limits_panda()),
    ]
}

/// A random state inside the joint limits (q), and within ±limit (q̇, q̈, τ up to 0.5 τ_max).
fn limited_state(rng: &mut ChaCha8Rng, lim: &JointLimits) -> [Vec<f64>; 4] {
    let q = (0..7)
        .map(|i| rng.random_range(lim.q_min[i]..lim.q_max[i]))
        .collect();
    let qd = (0..7)
        .map(|i| rng.random_range(-lim.qd_max[i]..lim.qd_max[i]))
        .collect();
    let qdd = (0..7)
        .map(|i| rng.random_range(-lim.qdd_max[i]..lim.qdd_max[i]))
        .collect();
    let tau = (0..7)
        .map(|i| rng.random_range(-0.5 * lim.tau_max[i]..0.5 * lim.tau_max[i]))
        .collect();
    [q, qd, qdd, tau]
}

/// States for `chain`: within the joint limits for a preset, random otherwise.
fn states(name: &str, chain: &Chain, rng: &mut ChaCha8Rng, count: usize) -> Vec<[Vec<f64>; 4]> {
    let limits = match name {
        "table_one" => Some(joint_limits_table_one()),
        "panda" | "panda as placements" => Some(joint_limits_panda()),
        _ => None,
    };
    (0..count)
        .map(|_| match &limits {
            Some(l) => limited_state(rng, l),
            None => random_state(rng, chain.n()),
        })
        .collect()
}

#[test]
fn presets_are_physically_valid() {
    for (name, arm, _) in presets() {
        assert_eq!(arm.validate(), Ok(()), "{name}");
        assert_eq!(arm.gravity, GRAVITY);
        assert_eq!(arm.n(), 7);
    }
}

#[test]
fn rnea_then_aba_returns_the_accelerations() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for (name, arm) in chains() {
        let mut ws = Workspace::for_chain(&arm);
        for [q, qd, qdd, _] in states(&name, &arm, &mut rng, 200) {
            let tau = rnea(&arm, &mut ws, &q, &qd, &qdd).to_vec();
            let back = aba(&arm, &mut ws, &q, &qd, &tau, false);
            assert!(rel_err(back, &qdd) < 1e-9, "{name}: {back:?} vs {qdd:?}");
            // Rigid-joint limit: τ_m = rnea + B q̈ must drive ABA-with-armature to the same q̈.
            let tau_m: Vec<f64> = (0..arm.n())
                .map(|i| tau[i] + arm.rotor_inertia[i] * qdd[i])
                .collect();
            let back = aba(&arm, &mut ws, &q, &qd, &tau_m, true);
            assert!(rel_err(back, &qdd) < 1e-9, "{name} with rotor");
        }
    }
}

#[test]
fn crba_columns_equal_rnea_differences_and_matrix_is_spd() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for (name, arm) in chains() {
        let n = arm.n();
        let mut ws = Workspace::for_chain(&arm);
        for [q, ..] in states(&name, &arm, &mut rng, 50) {
            let m = mass_matrix(&arm, &mut ws, &q).clone();
            assert_eq!(m.shape(), (n, n));
            let g = gravity_torque(&arm, &mut ws, &q).to_vec();
            for j in 0..n {
                let e_j: Vec<f64> = (0..n).map(|i| if i == j { 1.0 } else { 0.0 }).collect();
                let column: Vec<f64> = rnea(&arm, &mut ws, &q, &vec![0.0; n], &e_j)
                    .iter()
                    .zip(&g)
                    .map(|(t, g)| t - g)
                    .collect();
                let crba: Vec<f64> = m.column(j).iter().copied().collect();
                assert!(rel_err(&crba, &column) < 1e-12, "{name} column {j}");
            }
            assert!((&m - m.transpose()).norm() < 1e-14 * m.norm());
            assert!(m.cholesky().is_some(), "{name}: M not positive definite");
        }
    }
}

#[test]
fn aba_equals_crba_cholesky_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for (name, arm) in chains() {
        let n = arm.n();
        let mut ws = Workspace::for_chain(&arm);
        for [q, qd, _, tau] in states(&name, &arm, &mut rng, 100) {
            let bias = DVector::from_column_slice(coriolis_and_gravity(&arm, &mut ws, &q, &qd));
            for with_rotor in [false, true] {
                let mut m = mass_matrix(&arm, &mut ws, &q).clone();
                if with_rotor {
                    for i in 0..n {
                        m[(i, i)] += arm.rotor_inertia[i];
                    }
                }
                let chol = m.cholesky().expect("SPD mass matrix");
                let expected = chol.solve(&(DVector::from_column_slice(&tau) - &bias));
                let got = aba(&arm, &mut ws, &q, &qd, &tau, with_rotor);
                assert!(
                    rel_err(got, expected.as_slice()) < 1e-9,
                    "{name} rotor={with_rotor}"
                );
            }
        }
    }
}

#[test]
fn kinetic_energy_is_half_qd_m_qd() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for (name, arm) in chains() {
        let mut ws = Workspace::for_chain(&arm);
        for [q, qd, ..] in states(&name, &arm, &mut rng, 50) {
            let t = kinetic_energy(&arm, &mut ws, &q, &qd);
            let qd = DVector::from_column_slice(&qd);
            let expected = 0.5 * qd.dot(&(mass_matrix(&arm, &mut ws, &q) * &qd));
            assert!((t - expected).abs() < 1e-12 * expected.max(1.0), "{name}");
        }
    }
}

#[test]
fn gravity_torque_is_gradient_of_potential_energy() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let h = 1e-6;
    for (name, arm) in chains() {
        let n = arm.n();
        let mut ws = Workspace::for_chain(&arm);
        for [q, ..] in states(&name, &arm, &mut rng, 20) {
            let g = gravity_torque(&arm, &mut ws, &q).to_vec();
            let grad: Vec<f64> = (0..n)
                .map(|j| {
                    let (mut qp, mut qm) = (q.clone(), q.clone());
                    qp[j] += h;
                    qm[j] -= h;
                    (potential_energy(&arm, &mut ws, &qp) - potential_energy(&arm, &mut ws, &qm))
                        / (2.0 * h)
                })
                .collect();
            // Central difference: truncation ~h², round-off ~eps·V/h ≈ 1e-9.
            assert!(rel_err(&g, &grad) < 1e-7, "{name}: {g:?} vs {grad:?}");
        }
    }
}

/// `d/dt (T + V) = q̇ᵀ τ` along the flow of ABA: the energy is differentiated numerically
/// along (q̇, q̈), independent of the dynamics algorithms.
#[test]
fn energy_rate_equals_joint_power() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let h = 1e-6;
    for (name, arm) in chains() {
        let n = arm.n();
        let mut ws = Workspace::for_chain(&arm);
        for (k, [q, qd, _, tau_rand]) in states(&name, &arm, &mut rng, 40).into_iter().enumerate() {
            // Half of the cases free (τ = 0: energy conserved), half driven.
            let tau = if k % 2 == 0 { vec![0.0; n] } else { tau_rand };
            let qdd = aba(&arm, &mut ws, &q, &qd, &tau, false).to_vec();
            let mut energy = |s: f64| {
                let q: Vec<f64> = (0..n).map(|i| q[i] + s * qd[i]).collect();
                let v: Vec<f64> = (0..n).map(|i| qd[i] + s * qdd[i]).collect();
                kinetic_energy(&arm, &mut ws, &q, &v) + potential_energy(&arm, &mut ws, &q)
            };
            let rate = (energy(h) - energy(-h)) / (2.0 * h);
            let power: f64 = (0..n).map(|i| qd[i] * tau[i]).sum();
            let scale = ((0..n).map(|i| (qd[i] * tau[i]).abs()).sum::<f64>() + 1.0) * 1e-6;
            assert!(
                (rate - power).abs() < scale,
                "{name} k={k}: dE/dt {rate} vs q̇ᵀτ {power}"
            );
        }
    }
}

/// Every algorithm gives the same on a DH chain and on the same chain written as placements
/// (`Chain::to_placements`), to 1e-12 relative: RNEA, ABA with and without rotor, CRBA,
/// `g(q)`, `C q̇ + g`, the energies, the links' poses and motion, and a sensor's specific force;
/// on the presets and random DH chains of 1, 2, 3, 7 and 12 joints (with offsets, twists of 0,
/// ±π/2 and general).
#[test]
fn dh_and_placement_chains_have_the_same_dynamics() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut dh_chains = vec![table_one(), panda()];
    for n in [1, 2, 3, 7, 12] {
        dh_chains.push(random_dh_chain(&mut rng, n));
    }
    let pose = SensorPose {
        d: 0.07,
        theta: 0.4,
        r: 0.05,
        alpha: -0.9,
    };
    for dh in dh_chains {
        let placed = dh.to_placements();
        assert!(placed.joints.iter().all(|j| j.as_dh().is_none()));
        let n = dh.n();
        let (mut a, mut b) = (Workspace::for_chain(&dh), Workspace::for_chain(&placed));
        for _ in 0..30 {
            let [q, qd, qdd, tau] = random_state(&mut rng, n);
            let same = |x: &[f64], y: &[f64], what: &str| {
                assert!(rel_err(y, x) < 1e-12, "n = {n} {what}: {x:?} vs {y:?}");
            };
            same(
                rnea(&dh, &mut a, &q, &qd, &qdd),
                rnea(&placed, &mut b, &q, &qd, &qdd),
                "rnea",
            );
            for rotor in [false, true] {
                same(
                    aba(&dh, &mut a, &q, &qd, &tau, rotor),
                    aba(&placed, &mut b, &q, &qd, &tau, rotor),
                    "aba",
                );
            }
            same(
                mass_matrix(&dh, &mut a, &q).as_slice(),
                mass_matrix(&placed, &mut b, &q).as_slice(),
                "crba",
            );
            same(
                gravity_torque(&dh, &mut a, &q),
                gravity_torque(&placed, &mut b, &q),
                "g(q)",
            );
            same(
                coriolis_and_gravity(&dh, &mut a, &q, &qd),
                coriolis_and_gravity(&placed, &mut b, &q, &qd),
                "C q̇ + g",
            );
            same(
                &[
                    kinetic_energy(&dh, &mut a, &q, &qd),
                    potential_energy(&dh, &mut a, &q),
                ],
                &[
                    kinetic_energy(&placed, &mut b, &q, &qd),
                    potential_energy(&placed, &mut b, &q),
                ],
                "energies",
            );
            forward_kinematics(&dh, &mut a, &q, &qd, &qdd);
            forward_kinematics(&placed, &mut b, &q, &qd, &qdd);
            for i in 0..n {
                let (la, lb) = (a.link(i), b.link(i));
                let flat = |l: &kinematics::LinkMotion| -> Vec<f64> {
                    l.rotation_to_base
                        .matrix()
                        .iter()
                        .chain(l.position.iter())
                        .chain(l.omega.iter())
                        .chain(l.omega_dot.iter())
                        .chain(l.velocity.iter())
                        .chain(l.accel.iter())
                        .chain(l.gravity.iter())
                        .copied()
                        .collect()
                };
                same(&flat(la), &flat(lb), "link motion");
                let fa = specific_force(&dh, &a, i, &pose);
                let fb = specific_force(&placed, &b, i, &pose);
                same(fa.as_slice(), fb.as_slice(), "specific force");
            }
        }
    }
}

/// A single link in closed form: `τ = (I_zz + m l²) q̈ + m g l cos q` with the COM at distance
/// l on x_1 and x_1 horizontal at q = 0; once as a DH joint (`α = π/2`), once as a placement
/// whose rotation is `Rx(π/2)` followed by a spin of the joint frame about its own z by an angle
/// the link's own frame absorbs (COM and inertia turned with it).
#[test]
fn single_pendulum_matches_closed_form() {
    let (m, l, izz) = (2.0, 0.3, 0.05);
    let dh_chain = Chain {
        joints: vec![JointFrame::Dh(DhJoint::new(
            0.0,
            std::f64::consts::FRAC_PI_2,
            0.2,
        ))],
        links: vec![LinkInertia {
            mass: m,
            com: Vector3::new(l, 0.0, 0.0),
            inertia_com: Matrix3::from_diagonal(&Vector3::new(0.01, 0.04, izz)),
        }],
        rotor_inertia: vec![0.1],
        gravity: GRAVITY,
    };
    // The placement: Rx(π/2) Rz(φ) at the DH joint's origin [0, −0.2, 0], so its link frame is
    // the DH link frame turned by φ about z: the same body has its COM at Rz(−φ) [l, 0, 0] and
    // its inertia turned by Rz(−φ) in that frame.
    let phi = 0.7_f64;
    let placed = Chain {
        joints: vec![JointFrame::Placement {
            rotation: Rotation3::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2)
                * Rotation3::from_axis_angle(&Vector3::z_axis(), phi),
            translation: Vector3::new(0.0, -0.2, 0.0),
        }],
        links: vec![LinkInertia {
            mass: m,
            com: Vector3::new(l * phi.cos(), -l * phi.sin(), 0.0),
            inertia_com: {
                let r = Rotation3::from_axis_angle(&Vector3::z_axis(), -phi);
                r.matrix()
                    * Matrix3::from_diagonal(&Vector3::new(0.01, 0.04, izz))
                    * r.matrix().transpose()
            },
        }],
        rotor_inertia: vec![0.1],
        gravity: GRAVITY,
    };
    for chain in [dh_chain, placed] {
        chain.validate().expect("valid chain");
        let mut ws = Workspace::for_chain(&chain);
        for &(q, qd, qdd) in &[(0.0, 0.0, 0.0), (0.7, 1.5, -2.0), (-2.1, -3.0, 4.0)] {
            let tau = rnea(&chain, &mut ws, &[q], &[qd], &[qdd])[0];
            let expected = (izz + m * l * l) * qdd + m * 9.81 * l * q.cos();
            assert!((tau - expected).abs() < 1e-12, "{tau} vs {expected}");
            let qdd_rotor = aba(&chain, &mut ws, &[q], &[qd], &[tau], true)[0];
            let expected = (tau - m * 9.81 * l * q.cos()) / (izz + m * l * l + 0.1);
            assert!((qdd_rotor - expected).abs() < 1e-12);
            // V = m g (height of COM): the joint origin sits at [0, −0.2, 0] (level with the
            // base), x_1 = [cos q, 0, sin q] in the base, so the height is l sin q.
            let v = potential_energy(&chain, &mut ws, &[q]);
            assert!((v - m * 9.81 * l * q.sin()).abs() < 1e-12);
            let t = kinetic_energy(&chain, &mut ws, &[q], &[qd]);
            assert!((t - 0.5 * (izz + m * l * l) * qd * qd).abs() < 1e-12);
        }
    }
}

#[test]
fn validate_rejects_unphysical_parameters() {
    let good = panda();
    let mut bad = good.clone();
    bad.links[2].mass = 0.0;
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::NonPositiveMass { link: 2, .. })
    ));
    let mut bad = good.clone();
    bad.links[4].inertia_com[(0, 0)] = -0.1;
    assert!(bad.validate().is_err());
    let mut bad = good.clone();
    // Principal moments 1, 1, 3: positive definite but no real body (3 > 1 + 1).
    bad.links[0].inertia_com = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::TriangleInequality { link: 0 })
    ));
    let mut bad = good.clone();
    bad.links[1].inertia_com[(0, 1)] += 1e-3;
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::InertiaNotSymmetric { link: 1 })
    ));
    let mut bad = good.clone();
    bad.joints[6] = JointFrame::Dh(DhJoint::new(0.0, 0.0, f64::NAN));
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::NonFinite { index: 6, .. })
    ));
    let mut bad = good.clone();
    bad.rotor_inertia[3] = -0.1;
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::NegativeRotorInertia { joint: 3, .. })
    ));
    let mut bad = good.clone();
    bad.links[5].com.x = f64::INFINITY;
    assert!(bad.validate().is_err());
    // Sizes: one link and one rotor inertia per joint, 1 to 12 joints.
    let mut bad = good.clone();
    bad.links.pop();
    assert_eq!(
        bad.validate(),
        Err(KinematicsError::LengthMismatch {
            what: "links",
            len: 6,
            n: 7
        })
    );
    let mut bad = good.clone();
    bad.rotor_inertia.push(0.1);
    assert!(matches!(
        bad.validate(),
        Err(KinematicsError::LengthMismatch {
            what: "rotor_inertia",
            len: 8,
            ..
        })
    ));
    let empty = Chain {
        joints: vec![],
        links: vec![],
        rotor_inertia: vec![],
        gravity: GRAVITY,
    };
    assert_eq!(empty.validate(), Err(KinematicsError::JointCount { n: 0 }));
    let mut long = good.clone();
    while long.n() <= MAX_JOINTS {
        long.joints.push(good.joints[0]);
        long.links.push(good.links[0]);
        long.rotor_inertia.push(0.1);
    }
    assert_eq!(long.validate(), Err(KinematicsError::JointCount { n: 13 }));
    long.joints.pop();
    long.links.pop();
    long.rotor_inertia.pop();
    assert_eq!(long.validate(), Ok(()));
    // A placement's rotation must be one: not scaled, not a reflection, finite.
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let r = random_rotation(&mut rng);
    for (m, ok) in [
        (*r.matrix(), true),
        (r.matrix() * 1.001, false),
        (
            r.matrix() * Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0)),
            false,
        ),
        (Matrix3::repeat(f64::NAN), false),
    ] {
        let mut c = good.clone();
        c.joints[2] = JointFrame::Placement {
            rotation: Rotation3::from_matrix_unchecked(m),
            translation: Vector3::new(0.1, 0.0, 0.3),
        };
        let e = c.validate();
        assert_eq!(e.is_ok(), ok, "{e:?}");
        if !ok && m.iter().all(|v| v.is_finite()) {
            assert_eq!(e, Err(KinematicsError::NotARotation { joint: 2 }));
        }
    }
}

/// The JSON of a DH chain is what it always was (a literal written by hand); placements read
/// and write as rotation rows and a translation; both round-trip, in JSON and in postcard.
#[test]
fn chain_round_trips_through_json_and_postcard() {
    for (name, arm) in chains() {
        let text = serde_json::to_string(&arm).expect("serialise");
        let back: Chain = serde_json::from_str(&text).expect("deserialise");
        assert_eq!(back, arm, "{name}");
        let bytes = postcard::to_allocvec(&arm).expect("serialise");
        let back: Chain = postcard::from_bytes(&bytes).expect("deserialise");
        assert_eq!(back, arm, "{name}");
    }
    for (name, _, lim) in presets() {
        let text = serde_json::to_string(&lim).expect("serialise");
        let back: JointLimits = serde_json::from_str(&text).expect("deserialise");
        assert_eq!(back, lim, "{name}");
    }
    let one = r#"{"joints":[{"a":0.1,"alpha":1.5,"d":0.3,"theta_offset":-0.2}],
        "links":[{"mass":2.0,"com":[0.1,0.0,0.0],"inertia_com":[0.01,0.0,0.0,0.0,0.02,0.0,0.0,0.0,0.03]}],
        "rotor_inertia":[0.5],"gravity":[0.0,0.0,-9.81]}"#;
    let chain: Chain = serde_json::from_str(one).unwrap();
    assert_eq!(
        chain.joints,
        [JointFrame::Dh(DhJoint {
            a: 0.1,
            alpha: 1.5,
            d: 0.3,
            theta_offset: -0.2
        })]
    );
    assert_eq!(chain.links[0].inertia_com[(2, 2)], 0.03);
    assert_eq!(
        serde_json::to_string(&chain).unwrap(),
        one.split_whitespace().collect::<String>()
    );
    let placed =
        r#"{"rotation":[[0.0,-1.0,0.0],[1.0,0.0,0.0],[0.0,0.0,1.0]],"translation":[0.1,0.2,0.3]}"#;
    let frame: JointFrame = serde_json::from_str(placed).unwrap();
    let JointFrame::Placement {
        rotation,
        translation,
    } = frame
    else {
        panic!("{frame:?}");
    };
    // The rows as written: the frame's x axis is the parent's y axis.
    assert_eq!(rotation * Vector3::x(), Vector3::y());
    assert_eq!(translation, Vector3::new(0.1, 0.2, 0.3));
    assert_eq!(serde_json::to_string(&frame).unwrap(), placed);
    for bad in [
        r#"{"a":0.1,"alpha":1.5,"d":0.3}"#,
        r#"{"rotation":[[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]}"#,
        r#"{"a":0.1,"alpha":1.5,"d":0.3,"theta_offset":0.0,"translation":[0.0,0.0,0.0]}"#,
        r#"{"a":0.1,"alpha":1.5,"d":0.3,"theta_offset":0.0,"twist":1}"#,
    ] {
        assert!(serde_json::from_str::<JointFrame>(bad).is_err(), "{bad}");
    }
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
