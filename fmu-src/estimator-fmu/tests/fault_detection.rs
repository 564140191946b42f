//! Issue 15 through the FMU's variables, in-process: `use_gyro` with the `gyro[i].*` inputs,
//! `fault_detection` with the outputs `sensor_ok[i]`, `gyro_ok[i]`, `isolated_sensors` and one
//! log line per change, on the plant (pure crate) with an accelerometer stuck from t = 2 s.

use estimator_fmu::{Estimator, variables::table};
use fmi2::{Level, Log, Model};
use plant::{FaultConfig, FaultKind, FaultSensor, JointVector, Plant, PlantConfig, PlantInputs};
use trajectory::{MultiSineConfig, Trajectory, TrajectoryConfig};

/// Keeps every line.
#[derive(Default)]
struct Lines(Vec<(Level, String)>);
impl Log for Lines {
    fn log(&mut self, level: Level, message: &str) {
        self.0.push((level, message.to_owned()));
    }
    fn info_enabled(&self) -> bool {
        true
    }
}

#[test]
fn a_stuck_accelerometer_is_isolated_with_one_log_line_and_gyros_are_read() {
    let (interface, h) = table();
    let mut pc = PlantConfig::default();
    pc.gyro.enabled = true;
    pc.faults = vec![FaultConfig::default(); 7];
    pc.faults[3] = FaultConfig {
        sensor: FaultSensor::Acc,
        kind: FaultKind::Stuck,
        time: 2.0,
        ..FaultConfig::default()
    };
    let mut plant = Plant::new(pc).unwrap();
    let truth = plant.truth().clone();
    let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();

    let mut v = interface.start_values().clone();
    assert!(!v.get_boolean(h.use_gyro) && !v.get_boolean(h.fault_detection));
    v.set_boolean(h.use_gyro, true);
    v.set_boolean(h.fault_detection, true);
    for i in 0..7 {
        let p = truth.true_poses[i];
        v.set(h.pose.d.at(i), p.d);
        v.set(h.pose.theta.at(i), p.theta);
        v.set(h.pose.r.at(i), p.r);
        v.set(h.pose.alpha.at(i), p.alpha);
        for a in 0..3 {
            v.set(h.bias[a].at(i), truth.bias[i][a]);
        }
    }
    let mut m = Estimator::default();
    let mut log = Lines::default();
    m.initialize(&mut v, 0.0, &mut log).unwrap();
    let dt = 1e-3;
    let (mut isolated_at, mut se_qd) = (None, 0.0);
    for k in 0..3000 {
        let t = k as f64 * dt;
        let r = traj.reference(t).unwrap();
        plant
            .set_inputs(&PlantInputs {
                q_d: JointVector::from_column_slice(&r.q),
                qd_d: JointVector::from_column_slice(&r.qd),
                qdd_d: JointVector::from_column_slice(&r.qdd),
                tau_ext: JointVector::zeros(7),
            })
            .unwrap();
        plant.step(dt).unwrap();
        let out = plant.outputs();
        for i in 0..7 {
            v.set(h.q_meas.at(i), out.q_meas[i]);
            for a in 0..3 {
                v.set(h.acc[a].at(i), out.acc[i][a]);
                v.set(h.gyro[a].at(i), out.gyro[i][a]);
            }
        }
        m.do_step(&mut v, t, dt, &mut log).unwrap();
        if isolated_at.is_none() && !v.get_boolean(h.sensor_ok[3]) {
            isolated_at = Some(out.time);
        }
        if (1.0..2.0).contains(&out.time) {
            se_qd += (v.get(h.qd_hat.at(0)) - out.qd[0]).powi(2);
        }
    }
    let at = isolated_at.expect("acc[4] isolated");
    assert!((2.0..2.05).contains(&at), "isolated at {at}");
    assert_eq!(v.get_integer(h.isolated_sensors), 1);
    for i in 0..7 {
        assert_eq!(
            v.get_boolean(h.sensor_ok[i]),
            i != 3,
            "sensor_ok[{}]",
            i + 1
        );
        assert!(v.get_boolean(h.gyro_ok[i]), "gyro_ok[{}]", i + 1);
    }
    let changes: Vec<_> = log
        .0
        .iter()
        .filter(|(_, l)| l.contains("found faulty") || l.contains("used again"))
        .collect();
    assert_eq!(changes.len(), 1, "{changes:?}");
    assert_eq!(changes[0].0, Level::Warning);
    assert!(
        changes[0].1.contains("acc[4] found faulty (stuck)"),
        "{}",
        changes[0].1
    );
    // The gyros are read: joint 1's q̇ is estimated at the gyro-fused accuracy (the accuracy
    // study's ekf without gyros: 3.4e-3 rad/s on joint 1).
    let rmse = (se_qd / 1000.0).sqrt();
    assert!(rmse < 2.5e-3, "q̇₁ RMSE {rmse}");
}
