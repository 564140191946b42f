//! The FMI path adds nothing: the default study run through the packed FMUs (default.ssp,
//! Gauss–Seidel, h = 1 ms) equals the same study stepped in-process through the pure crates.
//!
//! The in-process study is written from the FMUs' documented behaviour (fmu-src/*-fmu), not
//! from the harness:
//! - `trajectory`: `Trajectory::new(MultiSine { seed: 1, limits: table_one, .. })`; its
//!   outputs after `doStep(t, h)` are the reference sampled at `t + h`, after initialization
//!   at t0.
//! - `plant`: `Plant::new(PlantConfig { seed: 1, start_time: t0, ..PlantConfig::default() })`
//!   (the FMU's default integrator is checked to be the crate's); at initialization
//!   its inputs are the trajectory's initial outputs; at each step `set_inputs` (the
//!   trajectory's NEW outputs: Gauss–Seidel) then `step(h)`. Unconnected `tau_ext` is 0.
//! - four `JointStateEstimator`s (ekf, kf, fd_butterworth, fd): `EstimatorConfig` of their kind
//!   with the table_one chain, the plant's TRUE sensor poses (its configuration's
//!   `accelerometer.true_poses`) and TRUE 25 °C biases (`Plant::truth().bias`), stepped with
//!   the plant's new `q_meas` and `acc`; their initial outputs are the estimate at rest with
//!   `q` = the plant's initial `q_meas`.
//! - the master's grid: `t_k = t0 + k·h`, step `h_k = t_{k+1} − t_k` (the last point snapped
//!   to the stop time).
//!
//! Every recorded value (the plant's truth q, q̇, q̈, its q_meas and acc, every estimate)
//! must agree within 1e-9 relative; the test also prints how many are bit-identical.
//!
//! Needs the packed FMUs: packs (cargo build --release of the FMU crates) when
//! target/fmu/default.ssp is missing or older than the sources. Simulates 3 s in release
//! builds, 0.3 s in debug builds.

#![allow(clippy::unwrap_used)] // tests may unwrap (house rule)

use cosim::master::{Order, StepSchedule};
use cosim::system::{RunOptions, run_ssp};
use estimator::{ChainSpec, EstimatorConfig, EstimatorKind, JointStateEstimator};
use harness::fmus::{ESTIMATORS, JOINTS};
use harness::pack::pack;
use harness::workspace::{Workspace, needs_pack};
use plant::{JointVector, Plant, PlantConfig, PlantInputs};
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

const H: f64 = 1e-3;

fn stop_time() -> f64 {
    if cfg!(debug_assertions) { 0.3 } else { 3.0 }
}

/// An estimator instance's (name, q̂, q̇̂, q̈̂) at one communication point.
type EstimateRow<'a> = (&'a str, Vec<f64>, Vec<f64>, Vec<f64>);

/// One row of the in-process study, keyed like the harness's CSV columns.
fn row(
    reference: &trajectory::Reference,
    plant: &Plant,
    estimates: &[EstimateRow<'_>],
) -> Vec<(String, f64)> {
    let o = plant.outputs();
    let mut r = Vec::new();
    for i in 0..JOINTS {
        let j = i + 1;
        r.push((format!("trajectory.q_d[{j}]"), reference.q[i]));
        r.push((format!("trajectory.qd_d[{j}]"), reference.qd[i]));
        r.push((format!("trajectory.qdd_d[{j}]"), reference.qdd[i]));
        r.push((format!("plant.q[{j}]"), o.q[i]));
        r.push((format!("plant.qd[{j}]"), o.qd[i]));
        r.push((format!("plant.qdd[{j}]"), o.qdd[i]));
        r.push((format!("plant.q_meas[{j}]"), o.q_meas[i]));
        for (a, axis) in ["x", "y", "z"].iter().enumerate() {
            r.push((format!("plant.acc[{j}].{axis}"), o.acc[i][a]));
        }
        for (name, q, qd, qdd) in estimates {
            r.push((format!("{name}.q_hat[{j}]"), q[i]));
            r.push((format!("{name}.qd_hat[{j}]"), qd[i]));
            r.push((format!("{name}.qdd_hat[{j}]"), qdd[i]));
        }
    }
    r
}

fn inputs(r: &trajectory::Reference) -> PlantInputs {
    PlantInputs {
        q_d: JointVector::from_column_slice(&r.q),
        qd_d: JointVector::from_column_slice(&r.qd),
        qdd_d: JointVector::from_column_slice(&r.qdd),
        tau_ext: JointVector::zeros(7),
    }
}

/// The plant FMU's default integrator (the start value of its `integrator` parameter, which
/// default.ssp does not bind) must be `PlantConfig::default()`'s, or the study's plant is not
/// the crate's default plant. Checked here by name so that the failure says so (rather than
/// a mismatch of q at t = h).
fn assert_the_plant_fmu_integrates_like_the_crate_default() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../modelDescription/FlexibleJointArm.xml");
    let md =
        cosim::model_description::ModelDescription::parse(&std::fs::read_to_string(&path).unwrap())
            .unwrap();
    // An Enumeration: the start item's name.
    let start = md
        .variable("integrator")
        .and_then(|v| {
            v.item_name(v.start.as_deref()?.parse().ok()?)
                .map(str::to_owned)
        })
        .unwrap_or_default();
    let declared = match start.as_str() {
        "symplectic_euler" => plant::Integrator::SymplecticEuler,
        "velocity_verlet" => plant::Integrator::VelocityVerlet,
        "rk4" => plant::Integrator::Rk4,
        other => panic!("plant FMU integrator {other:?} unknown to this test"),
    };
    assert_eq!(
        declared,
        PlantConfig::default().integrator,
        "the plant FMU's default integrator is not PlantConfig::default()'s"
    );
}

/// The study in-process: one row per communication point, t0 included.
fn in_process(stop: f64) -> Vec<(f64, Vec<(String, f64)>)> {
    let t0 = 0.0;
    let trajectory = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig {
        seed: 1,
        limits: trajectory::JointLimits::table_one(),
        ..MultiSineConfig::default()
    }))
    .unwrap();
    let config = PlantConfig {
        seed: 1,
        start_time: t0,
        ..PlantConfig::default()
    };
    let true_poses = config.accelerometer.true_poses.clone();
    let mut plant = Plant::new(config).unwrap();
    let r0 = trajectory.reference(t0).unwrap();
    plant.set_inputs(&inputs(&r0)).unwrap();
    let true_biases = plant.truth().bias.clone();
    let kinds = [
        EstimatorKind::Ekf,
        EstimatorKind::Kf,
        EstimatorKind::FdButterworth,
        EstimatorKind::Fd,
    ];
    let mut estimators: Vec<(&str, JointStateEstimator)> = ESTIMATORS
        .iter()
        .zip(kinds)
        .map(|(&name, kind)| {
            assert_eq!(name, kind.as_str(), "instance named after its estimator");
            let c = EstimatorConfig {
                kind,
                chain: ChainSpec::Preset(kinematics::RobotPreset::TableOne),
                sensor_poses: true_poses.to_vec(),
                sensor_biases: true_biases.to_vec(),
                ..EstimatorConfig::default()
            };
            (name, JointStateEstimator::new(c).unwrap())
        })
        .collect();
    let q_meas0 = plant.outputs().q_meas.as_slice().to_vec();
    let initial: Vec<_> = estimators
        .iter()
        .map(|(n, e)| {
            let x = e.estimate();
            (*n, q_meas0.clone(), x.qd.clone(), x.qdd.clone())
        })
        .collect();
    let mut rows = vec![(t0, row(&r0, &plant, &initial))];
    let mut t = t0;
    let mut k = 0usize;
    while t < stop - 1e-6 * H {
        let mut t_next = t0 + (k + 1) as f64 * H;
        if t_next >= stop - 1e-6 * H {
            t_next = stop;
        }
        let h = t_next - t;
        let r = trajectory.reference(t + h).unwrap();
        plant.set_inputs(&inputs(&r)).unwrap();
        plant.step(h).unwrap();
        let o = plant.outputs();
        let m = estimator::Measurement {
            q_meas: o.q_meas.as_slice().to_vec(),
            acc: o.acc.to_vec(),
        };
        let mut est = Vec::new();
        for (name, e) in &mut estimators {
            let x = e.step(h, &m);
            est.push((*name, x.q.clone(), x.qd.clone(), x.qdd.clone()));
        }
        rows.push((t_next, row(&r, &plant, &est)));
        t = t_next;
        k += 1;
    }
    rows
}

#[test]
fn the_fmi_path_equals_the_pure_crates_stepped_in_process() {
    assert_the_plant_fmu_integrates_like_the_crate_default();
    let ws = Workspace::locate();
    if needs_pack(&ws) {
        pack(&ws, true).unwrap();
    }
    let stop = stop_time();
    let dir = tempfile::tempdir().unwrap();
    let record = [
        "trajectory.q_d[*]",
        "trajectory.qd_d[*]",
        "trajectory.qdd_d[*]",
        "plant.q[*]",
        "plant.qd[*]",
        "plant.qdd[*]",
        "plant.q_meas[*]",
        "plant.acc[*].?",
        "*.q_hat[*]",
        "*.qd_hat[*]",
        "*.qdd_hat[*]",
    ];
    let fmi = run_ssp(
        &ws.default_ssp(),
        RunOptions {
            start_time: Some(0.0),
            stop_time: Some(stop),
            schedule: StepSchedule::Fixed(H),
            order: Order::GaussSeidel,
            record: record.iter().map(|s| s.to_string()).collect(),
            ..RunOptions::default()
        },
        &dir.path().join("results.csv"),
    )
    .unwrap()
    .results;
    let mine = in_process(stop);
    assert_eq!(fmi.len(), mine.len(), "same number of communication points");
    let expected_columns = JOINTS * (3 + 3 + 1 + 3 + 3 * ESTIMATORS.len());
    assert_eq!(mine[0].1.len(), expected_columns);
    assert_eq!(
        fmi.names().len(),
        expected_columns,
        "recorded {:?}",
        fmi.names()
    );
    let (mut worst, mut worst_at, mut differing, mut total) = (0.0f64, String::new(), 0usize, 0);
    for (k, (t, values)) in mine.iter().enumerate() {
        let r = fmi.row(k);
        assert_eq!(r[0].to_bits(), t.to_bits(), "time of row {k}");
        for (name, want) in values {
            let j = fmi
                .column_index(name)
                .unwrap_or_else(|| panic!("{name} recorded"));
            let got = r[j + 1];
            total += 1;
            if got.to_bits() != want.to_bits() {
                differing += 1;
            }
            let rel = (got - want).abs() / want.abs().max(got.abs()).max(1e-300);
            let rel = if got == *want { 0.0 } else { rel };
            assert!(
                rel <= 1e-9 || (got - want).abs() < 1e-300,
                "{name} at t = {t}: FMI {got:e}, in-process {want:e} (relative {rel:e})"
            );
            if rel > worst {
                worst = rel;
                worst_at = format!("{name} at t = {t}");
            }
        }
    }
    println!(
        "{total} values over {} s: {differing} not bit-identical; largest relative difference {worst:e} {worst_at}",
        stop
    );
    // Not vacuous: the estimators moved, and differ from each other and from the truth.
    let last = &mine.last().unwrap().1;
    let get = |n: &str| last.iter().find(|(m, _)| m == n).unwrap().1;
    assert!(get("plant.qd[1]").abs() > 1e-3, "the arm moves");
    assert_ne!(get("ekf.qdd_hat[1]"), get("kf.qdd_hat[1]"));
    assert_ne!(get("ekf.qdd_hat[1]"), get("plant.qdd[1]"));
}
