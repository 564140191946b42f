//! ABA on the Panda read from its URDF (example-robot-data's `panda.urdf`, chain to
//! panda_link7 with the hand and fingers lumped), ours against Pinocchio's, measured in the same
//! run on the same seeded states.
//!
//! `cargo bench -p robot --bench aba_vs_pinocchio`
//!
//! Python: `QDDOT_PYTHON`, else the repository's `.venv/bin/python`; the URDF: `QDDOT_PANDA_URDF`,
//! else found by `tests/python/bench_pinocchio_aba.py --print-urdf`. Without either the bench
//! says so and times ours only.
//!
//! Printed figures (µs per call, best of 7 batches over 1024 seeded states):
//! - ours: `kinematics::aba` called in a Rust loop over the states (no argument conversion);
//! - Pinocchio: `pin.aba` called in a Python loop over the same states, which includes the
//!   Python loop, the Boost.Python dispatch and the numpy ↔ Eigen conversions; the script also
//!   times the bare loop and `pin.integrate` (a bound call with similar conversions and ~n flops)
//!   as the per-call overhead, and Pinocchio minus that overhead is printed as an estimate of
//!   its C++ time. Before timing, the script checks Pinocchio's q̈ against ours on the states.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use criterion::Criterion;
use kinematics::{Chain, Workspace, aba};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::json;

const N_STATES: usize = 1024;
const REPO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
const SCRIPT: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../tests/python/bench_pinocchio_aba.py"
);

struct States {
    q: Vec<Vec<f64>>,
    qd: Vec<Vec<f64>>,
    tau: Vec<Vec<f64>>,
}

fn python() -> Option<PathBuf> {
    std::env::var_os("QDDOT_PYTHON")
        .map(PathBuf::from)
        .or_else(|| Some(Path::new(REPO).join(".venv/bin/python")).filter(|p| p.exists()))
}

fn panda_urdf(python: Option<&Path>) -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os("QDDOT_PANDA_URDF") {
        return Ok(PathBuf::from(p));
    }
    let python = python.ok_or("no Python (set QDDOT_PYTHON or QDDOT_PANDA_URDF)")?;
    let out = Command::new(python)
        .arg(SCRIPT)
        .arg("--print-urdf")
        .output()
        .map_err(|e| format!("{}: {e}", python.display()))?;
    if !out.status.success() {
        return Err(String::from_utf8_lossy(&out.stderr).into_owned());
    }
    Ok(PathBuf::from(String::from_utf8_lossy(&out.stdout).trim()))
}

/// Seeded states within the URDF's limits: q in the position limits, q̇ in ±velocity, τ in
/// ±half the effort limit.
fn states(urdf: &robot::UrdfChain) -> States {
    let mut rng = ChaCha8Rng::seed_from_u64(2025);
    let mut s = States {
        q: Vec::new(),
        qd: Vec::new(),
        tau: Vec::new(),
    };
    for _ in 0..N_STATES {
        let (mut q, mut qd, mut tau) = (Vec::new(), Vec::new(), Vec::new());
        for j in &urdf.joints {
            let [lo, hi] = j.limits.position.unwrap_or([-3.0, 3.0]);
            let v = j.limits.velocity.unwrap_or(2.0);
            let e = 0.5 * j.limits.effort.unwrap_or(40.0);
            q.push(rng.random_range(lo..hi));
            qd.push(rng.random_range(-v..v));
            tau.push(rng.random_range(-e..e));
        }
        s.q.push(q);
        s.qd.push(qd);
        s.tau.push(tau);
    }
    s
}

/// Best of 7 passes over all states, µs per call.
fn ours_us(chain: &Chain, ws: &mut Workspace, s: &States, passes: usize) -> f64 {
    (0..7)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..passes {
                for k in 0..N_STATES {
                    black_box(aba(
                        chain,
                        ws,
                        black_box(&s.q[k]),
                        black_box(&s.qd[k]),
                        black_box(&s.tau[k]),
                        false,
                    ));
                }
            }
            start.elapsed().as_secs_f64() / (passes * N_STATES) as f64 * 1e6
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    let python = python();
    let urdf_path = match panda_urdf(python.as_deref()) {
        Ok(p) => p,
        Err(e) => {
            println!("no Panda URDF ({e}): nothing to bench");
            return;
        }
    };
    let text = match std::fs::read_to_string(&urdf_path) {
        Ok(t) => t,
        Err(e) => {
            println!("{}: {e}", urdf_path.display());
            return;
        }
    };
    let urdf = match robot::parse_chain(&text, None) {
        Ok(u) => u,
        Err(e) => {
            println!("{}: {e}", urdf_path.display());
            return;
        }
    };
    let n = urdf.joints.len();
    let chain = robot::model::chain_of(&urdf, &vec![0.0; n]);
    let s = states(&urdf);
    let mut ws = Workspace::for_chain(&chain);

    let mut criterion = Criterion::default().configure_from_args();
    {
        let mut group = criterion.benchmark_group("panda_urdf");
        let mut k = 0;
        group.bench_function("aba_over_seeded_states", |b| {
            b.iter(|| {
                k = (k + 1) % N_STATES;
                aba(
                    &chain,
                    &mut ws,
                    black_box(&s.q[k]),
                    black_box(&s.qd[k]),
                    black_box(&s.tau[k]),
                    false,
                )[0]
            })
        });
        group.finish();
    }
    criterion.final_summary();

    let ours = ours_us(&chain, &mut ws, &s, 200);
    println!(
        "\nABA, Panda from {} ({} joints to {}, {N_STATES} seeded states)",
        urdf_path.display(),
        n,
        urdf.tip
    );
    println!("  ours       {ours:.3} µs per call (Rust loop, best of 7 passes)");
    let Some(python) = python else {
        println!("  Pinocchio  not timed: no Python (set QDDOT_PYTHON)");
        return;
    };
    // Our q̈ on the states, for the script's agreement check.
    let qdd: Vec<Vec<f64>> = (0..N_STATES)
        .map(|k| aba(&chain, &mut ws, &s.q[k], &s.qd[k], &s.tau[k], false).to_vec())
        .collect();
    let names: Vec<&str> = urdf.joints.iter().map(|j| j.name.as_str()).collect();
    let doc = json!({"joint_names": names, "q": s.q, "qd": s.qd, "tau": s.tau, "qdd": qdd});
    let file = std::env::temp_dir().join(format!("qddot-aba-states-{}.json", std::process::id()));
    if let Err(e) = std::fs::write(&file, doc.to_string()) {
        println!("  cannot write {}: {e}", file.display());
        return;
    }
    let out = Command::new(&python)
        .arg(SCRIPT)
        .arg(&urdf_path)
        .arg(&file)
        .output();
    let _ = std::fs::remove_file(&file);
    let out = match out {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            println!(
                "  bench_pinocchio_aba.py failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            return;
        }
        Err(e) => {
            println!("  cannot run {}: {e}", python.display());
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&out.stdout);
    let field = |name: &str| {
        stdout
            .lines()
            .filter_map(|l| l.strip_prefix("PINOCCHIO "))
            .filter_map(|l| l.split_once(' '))
            .find(|(k, _)| *k == name)
            .map(|(_, v)| v.trim().to_string())
    };
    let num = |name: &str| field(name).and_then(|v| v.parse::<f64>().ok());
    println!(
        "  Pinocchio {} (q̈ agrees with ours to {} relative on the states)",
        field("version").unwrap_or_default(),
        field("max_rel_diff").unwrap_or_else(|| "?".into())
    );
    match (num("aba_us"), num("loop_us"), num("integrate_us")) {
        (Some(aba_us), Some(loop_us), Some(integrate_us)) => {
            println!(
                "  Pinocchio  {aba_us:.3} µs per call of pin.aba from a Python loop (includes the loop, \
                 Boost.Python dispatch, numpy↔Eigen conversions): {:.2}× ours",
                aba_us / ours
            );
            println!(
                "  overhead   bare Python loop {loop_us:.3} µs; pin.integrate(model, q, v) (similar \
                 call and conversions, ~n flops) {integrate_us:.3} µs"
            );
            let est = aba_us - integrate_us;
            println!(
                "  Pinocchio  ≈ {est:.3} µs estimated C++ ABA time (pin.aba − pin.integrate): {:.2}× ours \
                 (an estimate: the overhead of two different bound calls is not identical)",
                est / ours
            );
        }
        _ => print!("  unexpected output of bench_pinocchio_aba.py:\n{stdout}"),
    }
}
