//! Prints JSON for the Pinocchio cross-check (`tests/python/test_pinocchio.py`): both presets
//! (DH, inertias, rotor inertias, one sensor per link) and seeded random states with RNEA,
//! ABA (with and without rotor inertia), CRBA and the sensors' specific forces.
//!
//! `cargo run --release -q -p kinematics --example dump_dynamics [-- <states per preset>]`

use kinematics::presets::{joint_limits_panda, joint_limits_table_one, panda, table_one};
use kinematics::{
    Arm, JointLimits, SensorPose, Workspace, aba, forward_kinematics, mass_matrix, rnea,
    specific_force,
};
use nalgebra::SVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

type V7 = SVector<f64, 7>;

/// One sensor per link at a few cm to 0.15 m from the joint axis, skewed axes.
fn sensors(rng: &mut ChaCha8Rng) -> [SensorPose; 7] {
    std::array::from_fn(|_| SensorPose {
        d: rng.random_range(-0.15..0.15),
        theta: rng.random_range(-3.1..3.1),
        r: rng.random_range(0.02..0.15),
        alpha: rng.random_range(-3.1..3.1),
    })
}

fn vec(v: &V7) -> Value {
    json!(v.iter().copied().collect::<Vec<f64>>())
}

fn dump(name: &str, arm: &Arm, lim: &JointLimits, n_states: usize, seed: u64) -> Value {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let sensors = sensors(&mut rng);
    let mut ws = Workspace::new();
    let mut states = Vec::with_capacity(n_states);
    for _ in 0..n_states {
        let q = V7::from_fn(|i, _| rng.random_range(lim.q_min[i]..lim.q_max[i]));
        let qd = V7::from_fn(|i, _| rng.random_range(-lim.qd_max[i]..lim.qd_max[i]));
        let qdd = V7::from_fn(|i, _| rng.random_range(-lim.qdd_max[i]..lim.qdd_max[i]));
        let tau = V7::from_fn(|i, _| rng.random_range(-0.5 * lim.tau_max[i]..0.5 * lim.tau_max[i]));
        let tau_rnea = rnea(arm, &mut ws, &q, &qd, &qdd);
        let qdd_aba = aba(arm, &mut ws, &q, &qd, &tau, false);
        let qdd_aba_rotor = aba(arm, &mut ws, &q, &qd, &tau, true);
        let m = mass_matrix(arm, &mut ws, &q);
        forward_kinematics(arm, &mut ws, &q, &qd, &qdd);
        let forces: Vec<Value> = (0..7)
            .map(|i| {
                let f = specific_force(arm, &ws, i, &sensors[i]);
                json!([f.x, f.y, f.z])
            })
            .collect();
        let m_rows: Vec<Value> = (0..7)
            .map(|r| json!(m.row(r).iter().copied().collect::<Vec<f64>>()))
            .collect();
        states.push(json!({
            "q": vec(&q), "qd": vec(&qd), "qdd": vec(&qdd), "tau": vec(&tau),
            "rnea": vec(&tau_rnea), "aba": vec(&qdd_aba), "aba_rotor": vec(&qdd_aba_rotor),
            "crba": m_rows, "specific_force": forces,
        }));
    }
    let joints: Vec<Value> = arm
        .joints
        .iter()
        .map(|j| json!({"a": j.a, "alpha": j.alpha, "d": j.d, "theta_offset": j.theta_offset}))
        .collect();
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
        "joints": joints, "links": links, "rotor_inertia": arm.rotor_inertia.to_vec(),
        "sensors": sensors, "states": states,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let n_states: usize = match std::env::args().nth(1) {
        Some(s) => s.parse()?,
        None => 128,
    };
    let out = json!({
        "seed": 2019,
        "presets": [
            dump("table_one", &table_one(), &joint_limits_table_one(), n_states, 2019),
            dump("panda", &panda(), &joint_limits_panda(), n_states, 2020),
        ],
    });
    println!("{}", serde_json::to_string(&out)?);
    Ok(())
}
