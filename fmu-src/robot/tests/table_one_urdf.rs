//! The Table I preset (`kinematics::presets::table_one()`, modified DH) written as URDF and read
//! back by `robot::parse_chain` + `robot::model::chain_of`: the same robot, to rounding.
//!
//! Two URDFs are generated here from the preset:
//! - **plain** (committed as the fixture `tests/data/table_one.urdf`; regenerate it with
//!   `QDDOT_BLESS=1 cargo test -p robot --test table_one_urdf`, and
//!   `the_fixture_is_fresh` fails when it differs from what the preset gives): each DH joint as a
//!   joint `<origin>` (`xyz = [a, −d sin α, d cos α]`, `rpy` of `Rx(α) Rz(θ₀)`), `<axis xyz="0 0
//!   1">`, each link's inertial (its centre of mass, its tensor; link 7 with the preset's tool);
//! - **reoriented** (generated in the test only): every URDF link frame `U_i = D_i C_i` turned
//!   from the DH frame `D_i` by a fixed rotation `C_i` (so the axes are `C_iᵀ z`: x, −y, an
//!   oblique one, −z, …), inertials written in rotated `<inertial><origin rpy>` frames, link 3
//!   split in two bodies with one half on a link after a fixed joint folded into joint 4's
//!   placement, link 5 split with one half on a prismatic finger (lumped at q = 0), link 7 split
//!   with one half on a fixed, rotated tool link.
//!
//! Both must give the preset's RNEA, ABA (with and without the preset's rotor inertias), mass
//! matrix, forward kinematics and sensor specific forces to 1e-10 relative (to
//! `max(1, ‖value‖)`, per quantity and state) on 128 seeded random states.

#![allow(clippy::unwrap_used, clippy::expect_used)] // tests may unwrap (house rule)

use std::fmt::Write as _;

use kinematics::presets::{joint_limits_table_one, table_one};
use kinematics::{
    JointFrame, SensorPose, Workspace, aba, forward_kinematics, mass_matrix, rnea, specific_force,
};
use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const TOL: f64 = 1e-10;
const N_STATES: usize = 128;
const FIXTURE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/table_one.urdf");

// ---- elementary rotations, written here (independent of the reader) ---------------------------

fn rx(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn ry(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rz(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// URDF's `rpy`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn from_rpy([r, p, y]: [f64; 3]) -> Matrix3<f64> {
    rz(y) * ry(p) * rx(r)
}

/// `rpy` of a rotation (away from pitch = ±π/2; checked by the round trip).
fn rpy_of(m: &Matrix3<f64>) -> [f64; 3] {
    let pitch = (-m[(2, 0)]).atan2((m[(0, 0)].powi(2) + m[(1, 0)].powi(2)).sqrt());
    let roll = m[(2, 1)].atan2(m[(2, 2)]);
    let yaw = m[(1, 0)].atan2(m[(0, 0)]);
    let rpy = [roll, pitch, yaw];
    let back = from_rpy(rpy);
    assert!(
        (back - m).amax() < 1e-14,
        "rpy round trip failed for {m} (pitch {pitch})"
    );
    rpy
}

// ---- the URDF writer -------------------------------------------------------------------------

/// A rigid body: mass, centre of mass, inertia about it, in one frame.
#[derive(Clone, Copy)]
struct Body {
    mass: f64,
    com: Vector3<f64>,
    inertia: Matrix3<f64>,
}

/// Two half bodies at `com ± δ` whose sum is `b` (parallel-axis theorem).
fn split(b: &Body, delta: Vector3<f64>) -> (Body, Body) {
    let m = b.mass;
    let pair = m * (Matrix3::identity() * delta.norm_squared() - delta * delta.transpose());
    let j = (b.inertia - pair) * 0.5;
    let half = |c| Body {
        mass: 0.5 * m,
        com: c,
        inertia: j,
    };
    (half(b.com + delta), half(b.com - delta))
}

/// A number as URDF text that reads back to the same `f64` (Rust's shortest round-trip forms).
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if v.abs() < 1e-4 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn v3(v: &Vector3<f64>) -> String {
    a3([v.x, v.y, v.z])
}

fn a3(a: [f64; 3]) -> String {
    format!("{} {} {}", num(a[0]), num(a[1]), num(a[2]))
}

/// `<inertial>` of a body given in frame F whose pose in the link frame has rotation `r`
/// (the inertial frame's axes; `com` is rotated into the link frame).
fn inertial(b: &Body, r: &Matrix3<f64>, origin: &Vector3<f64>) -> String {
    let i = &b.inertia;
    format!(
        r#"<inertial><origin xyz="{}" rpy="{}"/><mass value="{}"/><inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/></inertial>"#,
        v3(&(r * b.com + origin)),
        a3(rpy_of(r)),
        num(b.mass),
        num(i[(0, 0)]),
        num(i[(0, 1)]),
        num(i[(0, 2)]),
        num(i[(1, 1)]),
        num(i[(1, 2)]),
        num(i[(2, 2)])
    )
}

#[allow(clippy::too_many_arguments)] // one argument per part of a URDF joint
fn joint(
    name: &str,
    kind: &str,
    parent: &str,
    child: &str,
    rot: &Matrix3<f64>,
    xyz: &Vector3<f64>,
    axis: Option<&Vector3<f64>>,
    limit: &str,
) -> String {
    let axis = axis.map_or(String::new(), |a| format!(r#"<axis xyz="{}"/>"#, v3(a)));
    format!(
        r#"  <joint name="{name}" type="{kind}">
    <parent link="{parent}"/><child link="{child}"/>
    <origin xyz="{}" rpy="{}"/>{axis}{limit}
  </joint>
"#,
        v3(xyz),
        a3(rpy_of(rot))
    )
}

/// The per-link frame turns `C_i` of the reoriented URDF (link 1..7) as rpy.
const TURNS: [[f64; 3]; 7] = [
    [0.0, 0.0, 0.0],
    [std::f64::consts::FRAC_PI_2, 0.0, 0.0], // axis C2ᵀ z = −y… (a quarter turn about x)
    [0.3, -0.7, 1.1],                        // oblique
    [std::f64::consts::PI, 0.0, 0.0],        // axis −z (half turn)
    [0.0, 0.4, -2.5],
    [0.0, -std::f64::consts::FRAC_PI_2 + 0.2, 0.0], // axis close to x
    [-1.2, 0.5, 0.9],
];

/// The URDF of the Table I arm; `reoriented` selects the second form (see the module docs).
fn table_one_urdf(reoriented: bool) -> String {
    let arm = table_one();
    let lim = joint_limits_table_one();
    let turn = |i: usize| -> Matrix3<f64> {
        if reoriented {
            from_rpy(TURNS[i])
        } else {
            Matrix3::identity()
        }
    };
    let mut out = String::new();
    out.push_str(r#"<?xml version="1.0"?>"#);
    out.push('\n');
    out.push_str(
        "<!-- The Table I arm of kinematics::presets::table_one() (modified DH) as a URDF, written by\n     fmu-src/robot/tests/table_one_urdf.rs; regenerate with\n     QDDOT_BLESS=1 cargo test -p robot --test table_one_urdf -->\n",
    );
    let name = if reoriented {
        "table_one_reoriented"
    } else {
        "table_one"
    };
    writeln!(out, r#"<robot name="{name}">"#).unwrap();
    out.push_str("  <link name=\"base\"/>\n");
    let mut links = String::new();
    let mut joints = String::new();
    // The URDF link joint i+1 hangs from and its frame's pose in the DH frame D_i.
    let mut parent = ("base".to_string(), Matrix3::identity(), Vector3::zeros());
    // Where the extra bodies sit in their link's URDF frame.
    let (rt, pt) = (from_rpy([0.2, -0.3, 0.7]), Vector3::new(0.02, -0.05, 0.03));
    for (i, (jf, link)) in arm.joints.iter().zip(&arm.links).enumerate() {
        let dh = jf.as_dh().expect("the preset is a DH chain");
        let c = turn(i);
        let ct = c.transpose();
        let link_name = format!("link{}", i + 1);
        // Joint i+1: the DH placement at q = 0 (F, p) in D_i, seen from the parent link frame
        // (R_P, p_P): rotation R_Pᵀ F C_{i+1}, origin R_Pᵀ (p − p_P); axis C_{i+1}ᵀ z.
        let fixed = rx(dh.alpha) * rz(dh.theta_offset);
        let p = Vector3::new(dh.a, -dh.d * dh.alpha.sin(), dh.d * dh.alpha.cos());
        let (parent_name, rp, pp) = &parent;
        let limit = format!(
            r#"<limit lower="{}" upper="{}" effort="{}" velocity="{}"/>"#,
            num(lim.q_min[i]),
            num(lim.q_max[i]),
            num(lim.tau_max[i]),
            num(lim.qd_max[i])
        );
        joints.push_str(&joint(
            &format!("joint{}", i + 1),
            "revolute",
            parent_name,
            &link_name,
            &(rp.transpose() * fixed * c),
            &(rp.transpose() * (p - pp)),
            Some(&(ct * Vector3::z())),
            &limit,
        ));
        parent = (link_name.clone(), c, Vector3::zeros());
        let body = Body {
            mass: link.mass,
            com: link.com,
            inertia: link.inertia_com,
        };
        // A body in D_i axes: its inertial frame turned by C_iᵀ in U_i (by rtᵀ C_iᵀ, at
        // −rtᵀ pt, in the extra link's frame).
        let own = if reoriented && matches!(i, 2 | 4 | 6) {
            let (a, b) = split(&body, Vector3::new(0.01, -0.006, 0.004));
            let extra = format!("{link_name}_extra");
            let b_inertial = inertial(&b, &(rt.transpose() * ct), &(-(rt.transpose() * pt)));
            writeln!(links, r#"  <link name="{extra}">{b_inertial}</link>"#).unwrap();
            let (jname, kind, axis, jlimit) = match i {
                // A fixed joint on the chain: link3 → link3_extra → (joint 4) → link4.
                2 => ("fixed3".to_string(), "fixed", None, ""),
                // A finger: prismatic, off the chain, taken at q = 0.
                4 => (
                    "finger5".to_string(),
                    "prismatic",
                    Some(Vector3::new(0.0, 0.6, 0.8)),
                    r#"<limit lower="-0.01" upper="0.04" effort="10" velocity="0.1"/>"#,
                ),
                _ => ("tool".to_string(), "fixed", None, ""),
            };
            joints.push_str(&joint(
                &jname,
                kind,
                &link_name,
                &extra,
                &rt,
                &pt,
                axis.as_ref(),
                jlimit,
            ));
            if i == 2 {
                parent = (extra, c * rt, c * pt);
            }
            inertial(&a, &ct, &Vector3::zeros())
        } else {
            inertial(&body, &ct, &Vector3::zeros())
        };
        writeln!(links, r#"  <link name="{link_name}">{own}</link>"#).unwrap();
    }
    out.push_str(&links);
    out.push_str(&joints);
    out.push_str("</robot>\n");
    out
}

// ---- the comparison --------------------------------------------------------------------------

fn rel(got: &[f64], expected: &[f64]) -> f64 {
    assert_eq!(got.len(), expected.len());
    let diff: f64 = got
        .iter()
        .zip(expected)
        .map(|(a, b)| (a - b).powi(2))
        .sum::<f64>()
        .sqrt();
    let norm: f64 = expected.iter().map(|b| b * b).sum::<f64>().sqrt();
    diff / norm.max(1.0)
}

fn flat(m: &DMatrix<f64>) -> Vec<f64> {
    m.iter().copied().collect()
}

fn flat3(vs: &[Vector3<f64>]) -> Vec<f64> {
    vs.iter().flat_map(|v| [v.x, v.y, v.z]).collect()
}

fn flat33(ms: &[Matrix3<f64>]) -> Vec<f64> {
    ms.iter().flat_map(|m| m.iter().copied()).collect()
}

/// Compares the chain read from `text` with the preset on seeded states; returns the worst
/// relative error per quantity.
fn compare(text: &str, turns: &[Matrix3<f64>]) -> Vec<(&'static str, f64)> {
    let preset = table_one();
    let lim = joint_limits_table_one();
    let urdf = robot::parse_chain(text, None).unwrap();
    assert_eq!(urdf.tip, "link7");
    let names: Vec<&str> = urdf.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(
        names,
        (1..=7).map(|i| format!("joint{i}")).collect::<Vec<_>>()
    );
    for (i, j) in urdf.joints.iter().enumerate() {
        assert_eq!(j.limits.position, Some([lim.q_min[i], lim.q_max[i]]));
        assert_eq!(j.limits.velocity, Some(lim.qd_max[i]));
        assert_eq!(j.limits.effort, Some(lim.tau_max[i]));
    }
    let ours = robot::model::chain_of(&urdf, &preset.rotor_inertia);
    ours.validate().unwrap();
    assert!(
        ours.joints
            .iter()
            .all(|j| matches!(j, JointFrame::Placement { .. }))
    );
    // Our frame i is D_i C_i A_i: C_i A_i must turn about z only (the same joint axis).
    let spin: Vec<Matrix3<f64>> = urdf
        .joints
        .iter()
        .zip(turns)
        .map(|(j, c)| c * j.to_urdf_frame.matrix())
        .collect();
    for (i, s) in spin.iter().enumerate() {
        assert!(
            (s * Vector3::z() - Vector3::z()).norm() < 1e-14,
            "joint {}: our frame's z is not the DH z",
            i + 1
        );
    }
    let mut rng = ChaCha8Rng::seed_from_u64(1971);
    // Sensor points on each link (in the DH frame), two per link.
    let points: Vec<[Vector3<f64>; 2]> = (0..7)
        .map(|_| {
            std::array::from_fn(|_| {
                Vector3::new(
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                    rng.random_range(-0.2..0.2),
                )
            })
        })
        .collect();
    let (mut wp, mut wo) = (Workspace::for_chain(&preset), Workspace::for_chain(&ours));
    let mut worst: Vec<(&'static str, f64)> = Vec::new();
    let mut record = |what: &'static str, e: f64, k: usize| {
        assert!(e < TOL, "state {k}: {what} differs by {e:.2e} (relative)");
        match worst.iter_mut().find(|(w, _)| *w == what) {
            Some((_, x)) => *x = x.max(e),
            None => worst.push((what, e)),
        }
    };
    for k in 0..N_STATES {
        let q: Vec<f64> = (0..7)
            .map(|i| rng.random_range(lim.q_min[i]..lim.q_max[i]))
            .collect();
        let qd: Vec<f64> = (0..7)
            .map(|i| rng.random_range(-lim.qd_max[i]..lim.qd_max[i]))
            .collect();
        let qdd: Vec<f64> = (0..7)
            .map(|i| rng.random_range(-lim.qdd_max[i]..lim.qdd_max[i]))
            .collect();
        let tau: Vec<f64> = (0..7)
            .map(|i| rng.random_range(-0.5 * lim.tau_max[i]..0.5 * lim.tau_max[i]))
            .collect();
        let a = rnea(&preset, &mut wp, &q, &qd, &qdd).to_vec();
        record("rnea", rel(rnea(&ours, &mut wo, &q, &qd, &qdd), &a), k);
        for rotor in [false, true] {
            let a = aba(&preset, &mut wp, &q, &qd, &tau, rotor).to_vec();
            let what = if rotor { "aba_rotor" } else { "aba" };
            record(what, rel(aba(&ours, &mut wo, &q, &qd, &tau, rotor), &a), k);
        }
        let m = flat(mass_matrix(&preset, &mut wp, &q));
        record(
            "mass_matrix",
            rel(&flat(mass_matrix(&ours, &mut wo, &q)), &m),
            k,
        );
        forward_kinematics(&preset, &mut wp, &q, &qd, &qdd);
        forward_kinematics(&ours, &mut wo, &q, &qd, &qdd);
        // Base-frame quantities (frame independent): the URDF link frames' axes, origins,
        // ω, ω̇, the origins' velocity and acceleration.
        let (lp, lo) = (wp.links(), wo.links());
        let base = |ls: &[kinematics::LinkMotion],
                    f: &dyn Fn(&kinematics::LinkMotion) -> Vector3<f64>| {
            ls.iter()
                .map(|l| l.rotation_to_base * f(l))
                .collect::<Vec<_>>()
        };
        let urdf_axes_dh: Vec<Matrix3<f64>> = lp
            .iter()
            .zip(turns)
            .map(|(l, c)| l.rotation_to_base.matrix() * c)
            .collect();
        let urdf_axes_ours: Vec<Matrix3<f64>> = lo
            .iter()
            .zip(&urdf.joints)
            .map(|(l, j)| (l.rotation_to_base * j.to_urdf_frame.inverse()).into_inner())
            .collect();
        record(
            "rotation",
            rel(&flat33(&urdf_axes_ours), &flat33(&urdf_axes_dh)),
            k,
        );
        let pos = |ls: &[kinematics::LinkMotion]| ls.iter().map(|l| l.position).collect::<Vec<_>>();
        record("position", rel(&flat3(&pos(lo)), &flat3(&pos(lp))), k);
        for (what, f) in [
            (
                "omega",
                (|l: &kinematics::LinkMotion| l.omega)
                    as fn(&kinematics::LinkMotion) -> Vector3<f64>,
            ),
            ("omega_dot", |l| l.omega_dot),
            ("velocity", |l| l.velocity),
            ("accel", |l| l.accel),
        ] {
            record(what, rel(&flat3(&base(lo, &f)), &flat3(&base(lp, &f))), k);
        }
        // Specific force at each point, in the base frame: ^0R_i ^iR_S (a − g)_S.
        let mut fp = Vec::new();
        let mut fo = Vec::new();
        for (i, pts) in points.iter().enumerate() {
            for x in pts {
                let sp = SensorPose::from_position([x.x, x.y, x.z], 0.4);
                let f = specific_force(&preset, &wp, i, &sp);
                fp.push(lp[i].rotation_to_base * (sp.rotation() * f));
                let xo = spin[i].transpose() * x;
                let so = SensorPose::from_position([xo.x, xo.y, xo.z], -1.1);
                let f = specific_force(&ours, &wo, i, &so);
                fo.push(lo[i].rotation_to_base * (so.rotation() * f));
            }
        }
        record("specific_force", rel(&flat3(&fo), &flat3(&fp)), k);
        if turns.iter().all(|c| *c == Matrix3::identity()) {
            // The plain URDF: our frames are the DH frames, sensor poses carry over as they are.
            for (i, pts) in points.iter().enumerate() {
                let sp = SensorPose::from_position([pts[0].x, pts[0].y, pts[0].z], 0.7);
                let e = rel(
                    flat3(&[specific_force(&ours, &wo, i, &sp)]).as_slice(),
                    &flat3(&[specific_force(&preset, &wp, i, &sp)]),
                );
                record("specific_force_same_pose", e, k);
            }
        }
    }
    worst
}

#[test]
fn the_fixture_is_fresh() {
    let generated = table_one_urdf(false);
    if std::env::var_os("QDDOT_BLESS").is_some_and(|v| v == "1") {
        std::fs::write(FIXTURE, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(FIXTURE).unwrap();
    assert!(
        committed == generated,
        "{FIXTURE} is stale (the preset changed?): regenerate it with \
         QDDOT_BLESS=1 cargo test -p robot --test table_one_urdf"
    );
}

#[test]
fn the_fixture_reads_back_as_the_dh_preset() {
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let worst = compare(&text, &[Matrix3::identity(); 7]);
    println!("table_one.urdf vs the DH preset, worst relative errors: {worst:?}");
}

#[test]
fn the_reoriented_urdf_reads_back_as_the_dh_preset() {
    let text = table_one_urdf(true);
    let urdf = robot::parse_chain(&text, None).unwrap();
    // What is lumped where: link 3's extra body (on the chain, before joint 4), link 5's
    // finger, link 7's tool.
    assert_eq!(urdf.lumped[2], ["link3", "link3_extra"]);
    assert_eq!(urdf.lumped[4], ["link5", "link5_extra"]);
    assert_eq!(urdf.lumped[6], ["link7", "link7_extra"]);
    let turns: Vec<Matrix3<f64>> = TURNS.iter().map(|t| from_rpy(*t)).collect();
    let worst = compare(&text, &turns);
    println!("reoriented Table I URDF vs the DH preset, worst relative errors: {worst:?}");
}

#[test]
fn the_comparison_can_fail() {
    // A 1 mm change of one joint origin in the URDF is seen (the check is not vacuous).
    let text = std::fs::read_to_string(FIXTURE).unwrap();
    let moved = text.replacen(r#"xyz="0 0 0.31""#, r#"xyz="0 0 0.311""#, 1);
    assert_ne!(moved, text);
    let r = std::panic::catch_unwind(|| compare(&moved, &[Matrix3::identity(); 7]));
    assert!(r.is_err(), "a moved joint went unnoticed");
}
