//! Criterion benchmarks of ABA, RNEA, CRBA and forward kinematics on the Panda.
//!
//! `cargo bench -p kinematics --bench dynamics`
//!
//! With `QDDOT_PYTHON=/path/to/python` (a Python with `pinocchio`, PyPI `pin`), the bench also
//! runs `benches/pinocchio_aba.py` on the same model and prints
//! `ABA ours X µs, Pinocchio Y µs, ratio Z`. "Ours" there is the best of several timed batches
//! (same method as the Python script); Pinocchio's figure is timed from Python, so it includes
//! the Python call overhead, which the script also reports.

use std::hint::black_box;
use std::process::Command;
use std::time::Instant;

use criterion::Criterion;
use kinematics::presets::panda;
use kinematics::{Arm, Workspace, aba, forward_kinematics, mass_matrix, rnea};
use nalgebra::SVector;

type V7 = SVector<f64, 7>;

fn state() -> (V7, V7, V7, V7) {
    let q = V7::from([0.3, -0.4, 0.5, -1.8, 0.2, 1.5, -0.7]);
    let qd = V7::from([0.5, -0.3, 0.8, -0.2, 1.1, -0.9, 0.4]);
    let qdd = V7::from([1.0, -2.0, 3.0, -1.5, 2.5, -0.5, 4.0]);
    let tau = V7::from([5.0, -20.0, 3.0, 10.0, -1.0, 0.5, 0.2]);
    (q, qd, qdd, tau)
}

fn bench_dynamics(c: &mut Criterion) {
    let arm = panda();
    let mut ws = Workspace::new();
    let (q, qd, qdd, tau) = state();
    let mut group = c.benchmark_group("panda");
    group.bench_function("aba", |b| {
        b.iter(|| {
            aba(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                false,
            )
        })
    });
    group.bench_function("aba_with_rotor", |b| {
        b.iter(|| {
            aba(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                true,
            )
        })
    });
    group.bench_function("rnea", |b| {
        b.iter(|| {
            rnea(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            )
        })
    });
    group.bench_function("crba", |b| {
        b.iter(|| mass_matrix(&arm, &mut ws, black_box(&q)))
    });
    group.bench_function("forward_kinematics", |b| {
        b.iter(|| {
            forward_kinematics(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&qdd),
            );
            ws.link(6).accel
        })
    });
    group.finish();
}

/// Best of 7 batches of `calls` calls, µs per call (robust against a busy machine).
fn best_us(calls: u32, mut f: impl FnMut()) -> f64 {
    (0..7)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..calls {
                f();
            }
            start.elapsed().as_secs_f64() / f64::from(calls) * 1e6
        })
        .fold(f64::INFINITY, f64::min)
}

/// Our best-of-batches times for (aba, rnea, crba, fk_acc), µs.
fn ours(arm: &Arm) -> [(&'static str, f64); 4] {
    let mut ws = Workspace::new();
    let (q, qd, qdd, tau) = state();
    let n = 200_000;
    [
        (
            "aba",
            best_us(n, || {
                black_box(aba(
                    arm,
                    &mut ws,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    false,
                ));
            }),
        ),
        (
            "rnea",
            best_us(n, || {
                black_box(rnea(
                    arm,
                    &mut ws,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&qdd),
                ));
            }),
        ),
        (
            "crba",
            best_us(n, || {
                black_box(mass_matrix(arm, &mut ws, black_box(&q)));
            }),
        ),
        (
            "fk_acc",
            best_us(n, || {
                forward_kinematics(arm, &mut ws, black_box(&q), black_box(&qd), black_box(&qdd));
                black_box(ws.link(6).accel);
            }),
        ),
    ]
}

fn compare_with_pinocchio() {
    let Some(python) = std::env::var_os("QDDOT_PYTHON") else {
        println!("QDDOT_PYTHON not set: skipping the Pinocchio comparison");
        return;
    };
    let arm = panda();
    let model = std::env::temp_dir().join(format!("qddot-panda-{}.json", std::process::id()));
    let written = serde_json::to_string(&arm)
        .map_err(|e| e.to_string())
        .and_then(|s| std::fs::write(&model, s).map_err(|e| e.to_string()));
    if let Err(e) = written {
        println!("cannot write the model for Pinocchio: {e}");
        return;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/pinocchio_aba.py");
    let output = Command::new(&python).arg(script).arg(&model).output();
    let _ = std::fs::remove_file(&model);
    let output = match output {
        Ok(o) if o.status.success() => o,
        Ok(o) => {
            println!(
                "pinocchio_aba.py failed: {}",
                String::from_utf8_lossy(&o.stderr)
            );
            return;
        }
        Err(e) => {
            println!("cannot run {}: {e}", python.to_string_lossy());
            return;
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    print!("{stdout}");
    let field = |name: &str| {
        stdout
            .lines()
            .filter_map(|l| l.strip_prefix("PINOCCHIO "))
            .filter_map(|l| l.split_once(' '))
            .find(|(k, _)| *k == name)
            .and_then(|(_, v)| v.trim().parse::<f64>().ok())
    };
    let ours = ours(&arm);
    for (name, us) in ours {
        if let Some(theirs) = field(name) {
            println!("  {name:7} ours {us:.3} µs, Pinocchio (from Python) {theirs:.3} µs");
        }
    }
    let ours_aba = ours[0].1;
    match (field("aba"), field("call_overhead")) {
        (Some(theirs), overhead) => {
            println!(
                "ABA ours {ours_aba:.3} µs, Pinocchio {theirs:.3} µs, ratio {:.2}",
                theirs / ours_aba
            );
            if let Some(o) = overhead {
                println!(
                    "  (Pinocchio timed from Python; a trivial bound call costs {o:.3} µs, \
                     so Pinocchio minus that is {:.3} µs, ratio {:.2})",
                    theirs - o,
                    (theirs - o) / ours_aba
                );
            }
        }
        (None, _) => println!("no ABA figure in pinocchio_aba.py output"),
    }
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    bench_dynamics(&mut criterion);
    criterion.final_summary();
    compare_with_pinocchio();
}
