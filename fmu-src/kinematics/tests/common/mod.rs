//! Chains and states shared by the integration tests: the presets, the presets written as
//! placements, and random physical chains of 1, 2, 3 and 12 joints mixing DH joints and
//! placements of random rotations.
// Each test binary compiles this module and uses some of the helpers: the others are dead there.
#![allow(dead_code, clippy::unwrap_used)]

use kinematics::presets::{panda, table_one};
use kinematics::{Chain, DhJoint, GRAVITY, JointFrame, LinkInertia};
use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A random rotation (from a random unit quaternion).
pub fn random_rotation(rng: &mut ChaCha8Rng) -> Rotation3<f64> {
    let q = Quaternion::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    );
    UnitQuaternion::from_quaternion(q).to_rotation_matrix()
}

/// A random DH joint: twists 0, ±π/2 or general, levers exactly zero a third of the time,
/// any offset.
pub fn random_dh(rng: &mut ChaCha8Rng) -> DhJoint {
    let lever = |rng: &mut ChaCha8Rng, max: f64| {
        if rng.random_range(0..3) == 0 {
            0.0
        } else {
            rng.random_range(-max..max)
        }
    };
    DhJoint {
        a: lever(rng, 0.3),
        alpha: match rng.random_range(0..4) {
            0 => 0.0,
            1 => std::f64::consts::FRAC_PI_2,
            2 => -std::f64::consts::FRAC_PI_2,
            _ => rng.random_range(-3.2..3.2),
        },
        d: lever(rng, 0.4),
        theta_offset: rng.random_range(-3.2..3.2),
    }
}

/// A random physical link: mass 0.3–5 kg, centre of mass within 0.15 m, principal moments
/// obeying the triangle inequality about random axes.
pub fn random_link(rng: &mut ChaCha8Rng) -> LinkInertia {
    let rot = random_rotation(rng);
    let (l0, l1): (f64, f64) = (rng.random_range(0.01..0.1), rng.random_range(0.01..0.1));
    let l2 = rng.random_range((l0 - l1).abs() + 1e-3..l0 + l1);
    let inertia =
        rot.matrix() * Matrix3::from_diagonal(&Vector3::new(l0, l1, l2)) * rot.matrix().transpose();
    LinkInertia {
        mass: rng.random_range(0.3..5.0),
        com: Vector3::new(
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.15..0.15),
            rng.random_range(-0.15..0.15),
        ),
        inertia_com: (inertia + inertia.transpose()) * 0.5,
    }
}

/// A random physical n-joint chain, every other joint (at random) a placement.
pub fn random_chain(rng: &mut ChaCha8Rng, n: usize) -> Chain {
    let joints = (0..n)
        .map(|_| {
            if rng.random::<bool>() {
                JointFrame::Placement {
                    rotation: random_rotation(rng),
                    translation: Vector3::new(
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.3..0.3),
                        rng.random_range(-0.4..0.4),
                    ),
                }
            } else {
                JointFrame::Dh(random_dh(rng))
            }
        })
        .collect();
    let chain = Chain {
        joints,
        links: (0..n).map(|_| random_link(rng)).collect(),
        rotor_inertia: (0..n).map(|_| rng.random_range(0.0..0.5)).collect(),
        gravity: GRAVITY,
    };
    chain.validate().unwrap();
    chain
}

/// A random physical n-joint chain of DH joints only.
pub fn random_dh_chain(rng: &mut ChaCha8Rng, n: usize) -> Chain {
    let chain = Chain {
        joints: (0..n).map(|_| JointFrame::Dh(random_dh(rng))).collect(),
        links: (0..n).map(|_| random_link(rng)).collect(),
        rotor_inertia: (0..n).map(|_| rng.random_range(0.0..0.5)).collect(),
        gravity: GRAVITY,
    };
    chain.validate().unwrap();
    chain
}

/// Every chain the tests run on, named: the presets (7 joints, DH), the Panda written as
/// placements, and seeded random chains of 1, 2, 3 and 12 joints (DH and placements mixed).
pub fn chains() -> Vec<(String, Chain)> {
    let mut rng = ChaCha8Rng::seed_from_u64(0xc4a1);
    let mut out = vec![
        ("table_one".to_owned(), table_one()),
        ("panda".to_owned(), panda()),
        ("panda as placements".to_owned(), panda().to_placements()),
    ];
    for n in [1, 2, 3, 12] {
        out.push((format!("random n = {n}"), random_chain(&mut rng, n)));
    }
    out
}

/// A random state: `q` within ±`q_max`, `q̇` within ±2 rad/s, `q̈` within ±5 rad/s², `τ` within
/// ±10 Nm.
pub fn random_state(rng: &mut ChaCha8Rng, n: usize) -> [Vec<f64>; 4] {
    let mut v =
        |scale: f64| -> Vec<f64> { (0..n).map(|_| rng.random_range(-scale..scale)).collect() };
    [v(2.8), v(2.0), v(5.0), v(10.0)]
}

/// `|a − b|∞ / max(|b|∞, 1)`.
pub fn rel_err(a: &[f64], b: &[f64]) -> f64 {
    let diff = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    let scale = b.iter().fold(1.0_f64, |m, y| m.max(y.abs()));
    assert_eq!(a.len(), b.len());
    diff / scale
}
