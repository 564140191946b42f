//! Prints JSON for the Pinocchio cross-check of URDF chains (`tests/python/test_pinocchio_urdf.py`):
//! the chain `robot::parse_chain` + `robot::model::chain_of` extract from a URDF, and, per state,
//! our RNEA τ, ABA q̈ (armature 0, and with the printed rotor inertias), the CRBA mass matrix, each
//! link's kinematics and the specific force at a few sensor points per link.
//!
//! ```text
//! cargo run --release -q -p robot --example dump_urdf_dynamics -- FILE.urdf [TIP] [--seed S] [--count N]
//! cargo run --release -q -p robot --example dump_urdf_dynamics -- FILE.urdf [TIP] --stdin < states.json
//! ```
//!
//! `TIP` is a link name (default: the reader's own choice, the deepest revolute joint's child).
//! Without `--stdin`, `N` (default 128) states are drawn from a ChaCha8 generator seeded with `S`
//! (default 2024): q uniform in the URDF position limits (±π where there are none), q̇ in ±the
//! velocity limit (±2 rad/s without one), q̈ in ±10 rad/s², τ in ±half the effort limit (±20 Nm
//! without one). With `--stdin`, the states are a JSON list of `{"q", "qd", "qdd", "tau"}`.
//!
//! Frames. Pinocchio's joint frames are the URDF child link frames; ours are those rotated by
//! `A_i` (`UrdfJoint::to_urdf_frame`, our frame i → URDF link frame) so that every joint turns
//! about z. So that the Python side compares frame-independent quantities, each link's
//! kinematics is printed in the base frame:
//! - `rotation_urdf`: the URDF child link frame's axes in the base frame, `^0R_i A_iᵀ` (rows);
//! - `position`: the link frame's origin in the base frame (A_i is a rotation: the same origin);
//! - `omega`, `omega_dot`: `^0R_i ω_i`, `^0R_i ω̇_i`;
//! - `velocity`, `accel`: the origin's linear velocity and acceleration (classical, without
//!   gravity), `^0R_i v_i`, `^0R_i a_i`.
//!
//! Each sensor is printed with its placement in the URDF child link frame (`rotation_urdf` rows,
//! `position_urdf`: `A_i ^iR_S`, `A_i ^iX_S`) and its specific force `a − g` in its own axes
//! (`specific_force`, one 3-vector per sensor, sensors of link 1 first).

use std::io::Read;

use kinematics::{
    Chain, SensorPose, Workspace, aba, forward_kinematics, mass_matrix, rnea, specific_force,
};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::Deserialize;
use serde_json::{Value, json};

/// Sensors per link.
const SENSORS_PER_LINK: usize = 3;

/// One input state.
#[derive(Deserialize)]
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    tau: Vec<f64>,
}

struct Args {
    path: String,
    tip: Option<String>,
    seed: u64,
    count: usize,
    stdin: bool,
}

fn parse_args() -> Result<Args, String> {
    let usage = "usage: dump_urdf_dynamics FILE.urdf [TIP] [--seed S] [--count N] [--stdin]";
    let mut it = std::env::args().skip(1);
    let mut args = Args {
        path: String::new(),
        tip: None,
        seed: 2024,
        count: 128,
        stdin: false,
    };
    let mut positional = Vec::new();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--seed" => {
                let v = it.next().ok_or(usage)?;
                args.seed = v.parse().map_err(|e| format!("--seed {v}: {e}"))?;
            }
            "--count" => {
                let v = it.next().ok_or(usage)?;
                args.count = v.parse().map_err(|e| format!("--count {v}: {e}"))?;
            }
            "--stdin" => args.stdin = true,
            _ if a.starts_with("--") => return Err(format!("unknown option {a}; {usage}")),
            _ => positional.push(a),
        }
    }
    let mut positional = positional.into_iter();
    args.path = positional.next().ok_or(usage)?;
    args.tip = positional.next();
    if positional.next().is_some() {
        return Err(usage.into());
    }
    Ok(args)
}

fn vec3(v: &Vector3<f64>) -> Value {
    json!([v.x, v.y, v.z])
}

fn rows3(m: &Matrix3<f64>) -> Value {
    json!(
        (0..3)
            .map(|r| vec![m[(r, 0)], m[(r, 1)], m[(r, 2)]])
            .collect::<Vec<_>>()
    )
}

/// Seeded states within the URDF limits (see the module docs).
fn random_states(urdf: &robot::UrdfChain, seed: u64, count: usize) -> Vec<State> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let pi = std::f64::consts::PI;
    (0..count)
        .map(|_| {
            let mut s = State {
                q: Vec::new(),
                qd: Vec::new(),
                qdd: Vec::new(),
                tau: Vec::new(),
            };
            for j in &urdf.joints {
                let [lo, hi] = j.limits.position.unwrap_or([-pi, pi]);
                let v = j.limits.velocity.unwrap_or(2.0);
                let e = 0.5 * j.limits.effort.unwrap_or(40.0);
                s.q.push(rng.random_range(lo..hi));
                s.qd.push(rng.random_range(-v..v));
                s.qdd.push(rng.random_range(-10.0..10.0));
                s.tau.push(rng.random_range(-e..e));
            }
            s
        })
        .collect()
}

/// Seeded sensor poses: `SENSORS_PER_LINK` per link, 2 to 20 cm from the joint axis.
fn sensors(n: usize, seed: u64) -> Vec<Vec<SensorPose>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5e45_0a5e);
    (0..n)
        .map(|_| {
            (0..SENSORS_PER_LINK)
                .map(|_| SensorPose {
                    d: rng.random_range(-0.2..0.2),
                    theta: rng.random_range(-3.1..3.1),
                    r: rng.random_range(0.02..0.2),
                    alpha: rng.random_range(-3.1..3.1),
                })
                .collect()
        })
        .collect()
}

fn state_json(
    chain: &Chain,
    ws: &mut Workspace,
    s: &State,
    sensors: &[Vec<SensorPose>],
) -> Result<Value, String> {
    let n = chain.n();
    for (what, v) in [("q", &s.q), ("qd", &s.qd), ("qdd", &s.qdd), ("tau", &s.tau)] {
        if v.len() != n {
            return Err(format!(
                "a state's {what} has {} entries for {n} joints",
                v.len()
            ));
        }
    }
    let tau = rnea(chain, ws, &s.q, &s.qd, &s.qdd).to_vec();
    let qdd = aba(chain, ws, &s.q, &s.qd, &s.tau, false).to_vec();
    let qdd_rotor = aba(chain, ws, &s.q, &s.qd, &s.tau, true).to_vec();
    let m = mass_matrix(chain, ws, &s.q);
    let crba: Vec<Vec<f64>> = (0..n).map(|r| m.row(r).iter().copied().collect()).collect();
    forward_kinematics(chain, ws, &s.q, &s.qd, &s.qdd);
    let mut forces = Vec::new();
    for (i, link_sensors) in sensors.iter().enumerate() {
        for pose in link_sensors {
            forces.push(vec3(&specific_force(chain, ws, i, pose)));
        }
    }
    Ok(json!({
        "q": s.q, "qd": s.qd, "qdd": s.qdd, "tau": s.tau,
        "rnea": tau, "aba": qdd, "aba_rotor": qdd_rotor, "crba": crba,
        "specific_force": forces,
    }))
}

fn links_json(ws: &Workspace, urdf: &robot::UrdfChain) -> Value {
    let links: Vec<Value> = ws
        .links()
        .iter()
        .zip(&urdf.joints)
        .map(|(l, j)| {
            let r = l.rotation_to_base;
            json!({
                "rotation_urdf": rows3((r * j.to_urdf_frame.inverse()).matrix()),
                "position": vec3(&l.position),
                "omega": vec3(&(r * l.omega)),
                "omega_dot": vec3(&(r * l.omega_dot)),
                "velocity": vec3(&(r * l.velocity)),
                "accel": vec3(&(r * l.accel)),
            })
        })
        .collect();
    json!(links)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let text = std::fs::read_to_string(&args.path).map_err(|e| format!("{}: {e}", args.path))?;
    let urdf = robot::parse_chain(&text, args.tip.as_deref())
        .map_err(|e| format!("{}: {e}", args.path))?;
    let n = urdf.joints.len();
    // Seeded rotor inertias (Pinocchio's armature) for the with-rotor ABA.
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed ^ 0x0b0b);
    let rotor: Vec<f64> = (0..n).map(|_| rng.random_range(0.01..0.5)).collect();
    let chain = robot::model::chain_of(&urdf, &rotor);
    chain
        .validate()
        .map_err(|e| format!("{}: the chain is not valid: {e}", args.path))?;
    let states = if args.stdin {
        let mut input = String::new();
        std::io::stdin()
            .read_to_string(&mut input)
            .map_err(|e| format!("stdin: {e}"))?;
        serde_json::from_str::<Vec<State>>(&input).map_err(|e| format!("stdin: {e}"))?
    } else {
        random_states(&urdf, args.seed, args.count)
    };
    let sensors = sensors(n, args.seed);
    let mut ws = Workspace::for_chain(&chain);
    let mut out_states = Vec::with_capacity(states.len());
    for s in &states {
        let mut v = state_json(&chain, &mut ws, s, &sensors)?;
        // The workspace holds the forward kinematics of (q, q̇, q̈) (state_json ends with it).
        v["links"] = links_json(&ws, &urdf);
        out_states.push(v);
    }
    let joints: Vec<Value> = urdf
        .joints
        .iter()
        .map(|j| {
            json!({
                "name": j.name, "link": j.link, "continuous": j.continuous,
                "to_urdf_frame": rows3(j.to_urdf_frame.matrix()),
            })
        })
        .collect();
    let sensors_json: Vec<Value> = sensors
        .iter()
        .zip(&urdf.joints)
        .enumerate()
        .flat_map(|(i, (link_sensors, j))| {
            link_sensors.iter().map(move |p| {
                let a = j.to_urdf_frame;
                json!({
                    "link": i,
                    "pose": {"d": p.d, "theta": p.theta, "r": p.r, "alpha": p.alpha},
                    "rotation_urdf": rows3((a * p.rotation()).matrix()),
                    "position_urdf": vec3(&(a * p.position())),
                })
            })
        })
        .collect();
    let out = json!({
        "robot": urdf.robot_name,
        "root": urdf.root,
        "tip": urdf.tip,
        "joint_names": urdf.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        "joints": joints,
        "lumped": urdf.lumped,
        "gravity": vec3(&chain.gravity),
        "rotor_inertia": chain.rotor_inertia,
        "sensors": sensors_json,
        "seed": args.seed,
        "states": out_states,
    });
    println!(
        "{}",
        serde_json::to_string(&out).map_err(|e| format!("JSON: {e}"))?
    );
    Ok(())
}

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
