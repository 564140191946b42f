//! Criterion benchmarks of ABA, RNEA, CRBA and forward kinematics on the Panda and the
//! Table I arm, with the previous ABA (general 6×6 Plücker algebra, kept below as
//! [`reference`]) timed in the same run.
//!
//! `cargo bench -p kinematics --bench dynamics` ends with the lines
//! `ABA <arm>: ours X µs, previous (general 6×6) Y µs, Y/X` (best of several timed batches).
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
use kinematics::presets::{panda, table_one};
use kinematics::{Chain, ChainDynamics, Workspace, aba, forward_kinematics, mass_matrix, rnea};
use nalgebra::SVector;

/// The ABA as it stood before the structured version (commit 238a02f): Featherstone's table
/// 7.1 on general 6×6 spatial algebra, the Plücker transform built from `^{i−1}R_i` and
/// `^{i−1}p_i`, the twist's sine and cosine cached. Timed beside [`aba`] in the same run.
mod reference {
    use kinematics::{Chain, DhJoint, LinkInertia};
    use nalgebra::{Matrix3, Matrix6, Rotation3, SVector, Vector3, Vector6};

    fn skew(v: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::new(0.0, -v.z, v.y, v.z, 0.0, -v.x, -v.y, v.x, 0.0)
    }

    fn split(m: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
        (
            m.fixed_rows::<3>(0).into_owned(),
            m.fixed_rows::<3>(3).into_owned(),
        )
    }

    fn join(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector6<f64> {
        Vector6::new(a.x, a.y, a.z, b.x, b.y, b.z)
    }

    fn spatial_inertia(link: &LinkInertia) -> Matrix6<f64> {
        let (m, cx) = (link.mass, skew(&link.com));
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(link.inertia_com + m * cx * cx.transpose()));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(m * cx));
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(m * cx.transpose()));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&Matrix3::from_diagonal_element(m));
        out
    }

    fn inertia_to_parent(e: &Matrix3<f64>, r: &Vector3<f64>, i: &Matrix6<f64>) -> Matrix6<f64> {
        let rot = e.transpose();
        let a = rot * i.fixed_view::<3, 3>(0, 0) * e;
        let b = rot * i.fixed_view::<3, 3>(0, 3) * e;
        let m = rot * i.fixed_view::<3, 3>(3, 3) * e;
        let rx = skew(r);
        let b_new = b + rx * m;
        let a_new = a + rx * b.transpose() - b_new * rx;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a_new);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b_new);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&b_new.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&m);
        out
    }

    /// Per-link scratch and the cached `(sin α, cos α)`, `^{i−1}p_i`.
    pub struct Scratch {
        sc_alpha: [(f64, f64); 7],
        origin: [Vector3<f64>; 7],
        e: [Matrix3<f64>; 7],
        c: [Vector6<f64>; 7],
        ia: [Matrix6<f64>; 7],
        pa: [Vector6<f64>; 7],
        u_vec: [Vector6<f64>; 7],
        d: [f64; 7],
        u: [f64; 7],
    }

    impl Scratch {
        /// For a seven-joint DH chain (the presets).
        pub fn new(arm: &Chain) -> Self {
            let dh = |i: usize| -> DhJoint {
                *arm.joints[i]
                    .as_dh()
                    .expect("the previous ABA takes DH chains")
            };
            Self {
                sc_alpha: std::array::from_fn(|i| dh(i).alpha.sin_cos()),
                origin: std::array::from_fn(|i| dh(i).origin()),
                e: [Matrix3::identity(); 7],
                c: [Vector6::zeros(); 7],
                ia: [Matrix6::zeros(); 7],
                pa: [Vector6::zeros(); 7],
                u_vec: [Vector6::zeros(); 7],
                d: [0.0; 7],
                u: [0.0; 7],
            }
        }
    }

    pub fn aba(
        arm: &Chain,
        ws: &mut Scratch,
        q: &SVector<f64, 7>,
        qd: &SVector<f64, 7>,
        tau: &SVector<f64, 7>,
    ) -> SVector<f64, 7> {
        let z = Vector3::new(0.0, 0.0, 1.0);
        let (mut rot_base, mut omega, mut vel) =
            (Rotation3::identity(), Vector3::zeros(), Vector3::zeros());
        for i in 0..7 {
            let (sa, ca) = ws.sc_alpha[i];
            let (st, ct) = (q[i] + arm.joints[i].theta_offset()).sin_cos();
            let r = Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca);
            let p = ws.origin[i];
            let e = r.transpose();
            rot_base *= Rotation3::from_matrix_unchecked(r);
            vel = e * (vel + omega.cross(&p));
            omega = e * omega + qd[i] * z;
            let v = join(&omega, &vel);
            let inertia = spatial_inertia(&arm.links[i]);
            let (w, vl) = split(&v);
            let s_qd = Vector3::new(0.0, 0.0, qd[i]);
            ws.e[i] = e;
            ws.c[i] = join(&w.cross(&s_qd), &vl.cross(&s_qd));
            let (n, f) = split(&(inertia * v));
            ws.pa[i] = join(&(w.cross(&n) + vl.cross(&f)), &w.cross(&f));
            ws.ia[i] = inertia;
        }
        std::hint::black_box(&rot_base);
        for i in (0..7).rev() {
            let u_vec: Vector6<f64> = ws.ia[i].column(2).into_owned();
            let d = u_vec[2];
            let u = tau[i] - ws.pa[i][2];
            ws.u_vec[i] = u_vec;
            ws.d[i] = d;
            ws.u[i] = u;
            if i > 0 {
                let ia = ws.ia[i] - u_vec * (u_vec.transpose() / d);
                let pa = ws.pa[i] + ia * ws.c[i] + u_vec * (u / d);
                let (e, r) = (ws.e[i], ws.origin[i]);
                ws.ia[i - 1] += inertia_to_parent(&e, &r, &ia);
                let (n, f) = split(&pa);
                let fl = e.tr_mul(&f);
                ws.pa[i - 1] += join(&(e.tr_mul(&n) + r.cross(&fl)), &fl);
            }
        }
        let mut qdd = SVector::<f64, 7>::zeros();
        let mut a_parent = join(&Vector3::zeros(), &(-arm.gravity));
        for i in 0..7 {
            let (e, r) = (ws.e[i], ws.origin[i]);
            let (w, v) = split(&a_parent);
            let mut a = join(&(e * w), &(e * (v - r.cross(&w)))) + ws.c[i];
            qdd[i] = (ws.u[i] - ws.u_vec[i].dot(&a)) / ws.d[i];
            a[2] += qdd[i];
            a_parent = a;
        }
        qdd
    }
}

type V7 = SVector<f64, 7>;

fn state() -> (V7, V7, V7, V7) {
    let q = V7::from([0.3, -0.4, 0.5, -1.8, 0.2, 1.5, -0.7]);
    let qd = V7::from([0.5, -0.3, 0.8, -0.2, 1.1, -0.9, 0.4]);
    let qdd = V7::from([1.0, -2.0, 3.0, -1.5, 2.5, -0.5, 4.0]);
    let tau = V7::from([5.0, -20.0, 3.0, 10.0, -1.0, 0.5, 0.2]);
    (q, qd, qdd, tau)
}

fn bench_dynamics(c: &mut Criterion) {
    let (q, qd, qdd, tau) = state();
    for (name, arm) in [("panda", panda()), ("table_one", table_one())] {
        let mut ws = Workspace::for_chain(&arm);
        let mut scratch = reference::Scratch::new(&arm);
        let mut group = c.benchmark_group(name);
        group.bench_function("aba", |b| {
            b.iter(|| {
                aba(
                    &arm,
                    &mut ws,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    false,
                )[0]
            })
        });
        let mut bound = ChainDynamics::new(arm.clone());
        group.bench_function("aba_bound_chain", |b| {
            b.iter(|| bound.aba(black_box(&q), black_box(&qd), black_box(&tau), false)[0])
        });
        group.bench_function("aba_bound_chain_link_motion", |b| {
            b.iter(|| {
                bound.aba_link_motion(black_box(&q), black_box(&qd), black_box(&tau), false)[0]
            })
        });
        group.bench_function("aba_previous_6x6", |b| {
            b.iter(|| {
                reference::aba(
                    &arm,
                    &mut scratch,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                )
            })
        });
        group.finish();
    }
    let arm = panda();
    let mut ws = Workspace::for_chain(&arm);
    let mut group = c.benchmark_group("panda");
    group.bench_function("aba_with_rotor", |b| {
        b.iter(|| {
            aba(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                true,
            )[0]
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
            )[0]
        })
    });
    group.bench_function("crba", |b| {
        b.iter(|| mass_matrix(&arm, &mut ws, black_box(&q))[(0, 0)])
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
    // Other joint counts and the placement path.
    let mut group = c.benchmark_group("sizes");
    for (name, chain) in [
        ("panda_as_placements", panda().to_placements()),
        ("panda_first_3", first_joints(&panda(), 3)),
        ("twelve_joints", twelve_joints()),
    ] {
        let n = chain.n();
        let (q, qd, tau) = (vec![0.3; n], vec![-0.4; n], vec![2.0; n]);
        let mut ws = Workspace::for_chain(&chain);
        group.bench_function(format!("aba_{name}"), |b| {
            b.iter(|| {
                aba(
                    &chain,
                    &mut ws,
                    black_box(&q),
                    black_box(&qd),
                    black_box(&tau),
                    false,
                )[0]
            })
        });
    }
    group.finish();
}

/// The first `n` joints and links of `chain`.
fn first_joints(chain: &Chain, n: usize) -> Chain {
    let mut c = chain.clone();
    c.joints.truncate(n);
    c.links.truncate(n);
    c.rotor_inertia.truncate(n);
    c
}

/// The Table I arm followed by the Panda's first five joints (12 joints, DH).
fn twelve_joints() -> Chain {
    let (mut c, p) = (table_one(), panda());
    c.joints.extend(&p.joints[..5]);
    c.links.extend(&p.links[..5]);
    c.rotor_inertia.extend(&p.rotor_inertia[..5]);
    c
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
fn ours(arm: &Chain) -> [(&'static str, f64); 4] {
    let mut ws = Workspace::for_chain(arm);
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

/// Best-of-batches ABA times, ours and the previous implementation, in the same run.
fn compare_with_previous() {
    let (q, qd, _, tau) = state();
    for (name, arm) in [("panda", panda()), ("table_one", table_one())] {
        let mut ws = Workspace::for_chain(&arm);
        let mut scratch = reference::Scratch::new(&arm);
        // The two agree (to rounding) before they are timed.
        let ours = SVector::<f64, 7>::from_column_slice(aba(&arm, &mut ws, &q, &qd, &tau, false));
        let previous = reference::aba(&arm, &mut scratch, &q, &qd, &tau);
        assert!((ours - previous).amax() < 1e-9 * previous.amax().max(1.0));
        let n = 200_000;
        let t_ours = best_us(n, || {
            black_box(aba(
                &arm,
                &mut ws,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
                false,
            ));
        });
        let t_prev = best_us(n, || {
            black_box(reference::aba(
                &arm,
                &mut scratch,
                black_box(&q),
                black_box(&qd),
                black_box(&tau),
            ));
        });
        println!(
            "ABA {name}: ours {t_ours:.3} µs, previous (general 6×6) {t_prev:.3} µs, {:.2}× faster",
            t_prev / t_ours
        );
    }
}

fn main() {
    let mut criterion = Criterion::default().configure_from_args();
    bench_dynamics(&mut criterion);
    criterion.final_summary();
    compare_with_previous();
    compare_with_pinocchio();
}
