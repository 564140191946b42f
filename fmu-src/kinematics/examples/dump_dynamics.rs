//! Prints JSON for the Pinocchio cross-check (`tests/python/test_pinocchio.py`): both presets
//! (DH, inertias, rotor inertias, one sensor per link) and seeded random states with RNEA,
//! ABA (with and without rotor inertia), CRBA and the sensors' specific forces.
//!
//! Under `placement_chains`, the same for chains given by joint placements (rotation by rows,
//! translation: [`kinematics::JointFrame::Placement`]): the Panda written as placements and a
//! seeded 12-joint chain of random placements (for a cross-check of the placement path; the
//! preset check reads `presets` only).
//!
//! `cargo run --release -q -p kinematics --example dump_dynamics [-- <states per preset>]`

use kinematics::presets::{joint_limits_panda, joint_limits_table_one, panda, table_one};
use kinematics::{
    Chain, GRAVITY, JointFrame, JointLimits, LinkInertia, SensorPose, Workspace, aba,
    forward_kinematics, mass_matrix, rnea, specific_force,
};
use nalgebra::{Matrix3, Quaternion, UnitQuaternion, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

/// One sensor per link at a few cm to 0.15 m from the joint axis, skewed axes.
fn sensors(rng: &mut ChaCha8Rng, n: usize) -> Vec<SensorPose> {
    (0..n)
        .map(|_| SensorPose {
            d: rng.random_range(-0.15..0.15),
            theta: rng.random_range(-3.1..3.1),
            r: rng.random_range(0.02..0.15),
            alpha: rng.random_range(-3.1..3.1),
        })
        .collect()
}

/// Per-joint ranges of the random states: `(q_min, q_max, q̇_max, q̈_max, τ_max)`.
struct Ranges {
    q_min: Vec<f64>,
    q_max: Vec<f64>,
    qd_max: Vec<f64>,
    qdd_max: Vec<f64>,
    tau_max: Vec<f64>,
}

impl From<&JointLimits> for Ranges {
    fn from(l: &JointLimits) -> Self {
        Self {
            q_min: l.q_min.to_vec(),
            q_max: l.q_max.to_vec(),
            qd_max: l.qd_max.to_vec(),
            qdd_max: l.qdd_max.to_vec(),
            tau_max: l.tau_max.to_vec(),
        }
    }
}

/// The states, the link inertias and the sensors of `arm` as JSON; `joints` written by the
/// caller.
fn dump(
    name: &str,
    arm: &Chain,
    joints: Vec<Value>,
    lim: &Ranges,
    n_states: usize,
    seed: u64,
) -> Value {
    let n = arm.n();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sensors = sensors(&mut rng, n);
    let mut ws = Workspace::for_chain(arm);
    let mut states = Vec::with_capacity(n_states);
    for _ in 0..n_states {
        let q: Vec<f64> = (0..n)
            .map(|i| rng.random_range(lim.q_min[i]..lim.q_max[i]))
            .collect();
        let qd: Vec<f64> = (0..n)
            .map(|i| rng.random_range(-lim.qd_max[i]..lim.qd_max[i]))
            .collect();
        let qdd: Vec<f64> = (0..n)
            .map(|i| rng.random_range(-lim.qdd_max[i]..lim.qdd_max[i]))
            .collect();
        let tau: Vec<f64> = (0..n)
            .map(|i| rng.random_range(-0.5 * lim.tau_max[i]..0.5 * lim.tau_max[i]))
            .collect();
        let tau_rnea = rnea(arm, &mut ws, &q, &qd, &qdd).to_vec();
        let qdd_aba = aba(arm, &mut ws, &q, &qd, &tau, false).to_vec();
        let qdd_aba_rotor = aba(arm, &mut ws, &q, &qd, &tau, true).to_vec();
        let m = mass_matrix(arm, &mut ws, &q).clone();
        forward_kinematics(arm, &mut ws, &q, &qd, &qdd);
        let forces: Vec<Value> = (0..n)
            .map(|i| {
                let f = specific_force(arm, &ws, i, &sensors[i]);
                json!([f.x, f.y, f.z])
            })
            .collect();
        let m_rows: Vec<Value> = (0..n)
            .map(|r| json!(m.row(r).iter().copied().collect::<Vec<f64>>()))
            .collect();
        states.push(json!({
            "q": q, "qd": qd, "qdd": qdd, "tau": tau,
            "rnea": tau_rnea, "aba": qdd_aba, "aba_rotor": qdd_aba_rotor,
            "crba": m_rows, "specific_force": forces,
        }));
    }
    let links: Vec<Value> = arm
        .links
        .iter()
        .map(|l| {
            let rows: Vec<Value> = (0..3)
                .map(|r| {
                    json!([
                        l.inertia_com[(r, 0)],
                        l.inertia_com[(r, 1)],
                        l.inertia_com[(r, 2)]
                    ])
                })
                .collect();
            json!({"mass": l.mass, "com": [l.com.x, l.com.y, l.com.z], "inertia_com": rows})
        })
        .collect();
    let sensors: Vec<Value> = sensors
        .iter()
        .map(|s| json!({"d": s.d, "theta": s.theta, "r": s.r, "alpha": s.alpha}))
        .collect();
    json!({
        "name": name,
        "gravity": [arm.gravity.x, arm.gravity.y, arm.gravity.z],
        "joints": joints, "links": links, "rotor_inertia": arm.rotor_inertia,
        "sensors": sensors, "states": states,
    })
}

/// A preset's DH joints as JSON.
fn dh_joints(arm: &Chain) -> Result<Vec<Value>, String> {
    arm.joints
        .iter()
        .map(|j| {
            let j = j.as_dh().ok_or("the presets are DH chains")?;
            Ok(json!({"a": j.a, "alpha": j.alpha, "d": j.d, "theta_offset": j.theta_offset}))
        })
        .collect()
}

/// A chain's joints as placements in JSON: the rotation by rows, the translation.
fn placement_joints(arm: &Chain) -> Vec<Value> {
    arm.joints
        .iter()
        .map(|j| {
            let JointFrame::Placement {
                rotation,
                translation,
            } = j.to_placement()
            else {
                unreachable!("to_placement gives a placement")
            };
            let m = rotation.matrix();
            let rows: Vec<Value> = (0..3)
                .map(|r| json!([m[(r, 0)], m[(r, 1)], m[(r, 2)]]))
                .collect();
            json!({"rotation": rows, "translation": [translation.x, translation.y, translation.z]})
        })
        .collect()
}

/// A seeded chain of `n` random placements with random physical links.
fn random_placement_chain(n: usize, seed: u64) -> Chain {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut rotation = || {
        let q = Quaternion::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        UnitQuaternion::from_quaternion(q).to_rotation_matrix()
    };
    let joints = (0..n)
        .map(|_| JointFrame::Placement {
            rotation: rotation(),
            translation: Vector3::new(0.05, -0.1, 0.2),
        })
        .collect();
    let links = (0..n)
        .map(|i| {
            let r = rotation();
            let d = Matrix3::from_diagonal(&Vector3::new(0.02, 0.03, 0.04));
            let inertia = r.matrix() * d * r.matrix().transpose();
            LinkInertia {
                mass: 0.5 + 0.2 * i as f64,
                com: Vector3::new(0.03, -0.02, 0.08),
                inertia_com: (inertia + inertia.transpose()) * 0.5,
            }
        })
        .collect();
    Chain {
        joints,
        links,
        rotor_inertia: (0..n).map(|i| 0.1 + 0.01 * i as f64).collect(),
        gravity: GRAVITY,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n_states: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 128,
    };
    let (t, p) = (table_one(), panda());
    let (lim_t, lim_p) = (
        Ranges::from(&joint_limits_table_one()),
        Ranges::from(&joint_limits_panda()),
    );
    let twelve = random_placement_chain(12, 2021);
    twelve.validate()?;
    let lim_12 = Ranges {
        q_min: vec![-3.0; 12],
        q_max: vec![3.0; 12],
        qd_max: vec![2.0; 12],
        qdd_max: vec![10.0; 12],
        tau_max: vec![20.0; 12],
    };
    let out = json!({
        "seed": 2019,
        "presets": [
            dump("table_one", &t, dh_joints(&t)?, &lim_t, n_states, 2019),
            dump("panda", &p, dh_joints(&p)?, &lim_p, n_states, 2020),
        ],
        "placement_chains": [
            dump("panda as placements", &p.to_placements(), placement_joints(&p), &lim_p, n_states, 2020),
            dump("random 12 joints", &twelve, placement_joints(&twelve), &lim_12, n_states, 2021),
        ],
    });
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
