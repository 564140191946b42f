//! The FMU's calibration mode, in-process (no shared library): the plant (pure crate) runs the
//! calibration sequence at 25 °C, the model in `mode = "calibrate"` follows `calibration_joint`,
//! solves each sensor when its window closes, writes the calibration file, and a second
//! instance reads it back through `calibration_file`.

use estimator_fmu::{Estimator, variables::table};
use fmi2::{Level, Log, Model, NoLog};

/// Fails the test on any warning (a failed solve is logged as one).
struct NoWarnings;
impl Log for NoWarnings {
    fn log(&mut self, level: Level, message: &str) {
        assert_ne!(level, Level::Warning, "{message}");
    }
    fn info_enabled(&self) -> bool {
        false
    }
}
use nalgebra::DVector;
use plant::{Plant, PlantConfig, PlantInputs};
use trajectory::{CalibrationConfig, Trajectory, TrajectoryConfig};

#[test]
fn calibrate_mode_solves_each_sensor_and_writes_a_file_that_reads_back() {
    let (interface, h) = table();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("calibration.json");

    let mut plant_config = PlantConfig::default();
    plant_config.temperature.varying = false;
    let mut plant = Plant::new(plant_config).unwrap();
    let truth = plant.truth().clone();
    // A shorter sequence than the default (this test checks the plumbing; the accuracy of the
    // solver is asserted in the estimator crate's calibration tests).
    let sequence = Trajectory::new(TrajectoryConfig::Calibration(CalibrationConfig {
        cycles: 2,
        ..CalibrationConfig::default()
    }))
    .unwrap();
    let end = sequence.duration().unwrap();

    let mut values = interface.start_values().clone();
    values.set_string(h.mode, "calibrate");
    values.set_string(h.calibration_output_file, file.to_str().unwrap());
    let mut model = Estimator::instantiate(&fmi2::Context::default()).unwrap();
    model.initialize(&mut values, 0.0, &mut NoLog).unwrap();

    let dt = 1e-3;
    let steps = (end / dt).ceil() as usize + 10;
    for k in 0..steps {
        let t = k as f64 * dt;
        let r = sequence.sample(t + dt).unwrap();
        let excited = match &sequence {
            Trajectory::Calibration(c) => c.excited_joint(t + dt).map_or(0, |j| j as i32 + 1),
            _ => 0,
        };
        plant
            .set_inputs(&PlantInputs {
                q_d: DVector::from_column_slice(&r.q),
                qd_d: DVector::from_column_slice(&r.qd),
                qdd_d: DVector::from_column_slice(&r.qdd),
                tau_ext: DVector::zeros(7),
            })
            .unwrap();
        plant.step(dt).unwrap();
        let o = plant.outputs();
        values.set_block(h.q_meas, o.q_meas.as_slice());
        for axis in 0..3 {
            for i in 0..7 {
                values.set(h.acc[axis].at(i), o.acc[i][axis]);
            }
        }
        values.set_block(h.q_ref, o.q.as_slice());
        values.set_block(h.qd_ref, o.qd.as_slice());
        values.set_block(h.qdd_ref, o.qdd.as_slice());
        values.set_integer(h.calibration_joint, excited);
        model.do_step(&mut values, t, dt, &mut NoWarnings).unwrap();
    }
    model.terminate(&mut values, &mut NoWarnings).unwrap();

    for i in 0..7 {
        assert!(
            values.get_boolean(h.cal.converged[i]),
            "sensor {} not solved",
            i + 1
        );
        let t = truth.true_poses[i];
        let n = truth.nominal_poses[i];
        let est = (
            values.get(h.cal.d.at(i)),
            values.get(h.cal.theta.at(i)),
            values.get(h.cal.r.at(i)),
            values.get(h.cal.alpha.at(i)),
        );
        // Observable parameters land near the truth (loose bounds: this sequence is short; the
        // crate's calibration tests assert the 1 mm / 0.2° / 2 mg accuracy on the full one);
        // unobservable ones stay nominal.
        let mask = values.get_integer(h.cal.observable[i]);
        let params = [
            (est.0, t.d, n.d, 2e-3),
            (est.1, t.theta, n.theta, 0.5f64.to_radians()),
            (est.2, t.r, n.r, 2e-3),
            (est.3, t.alpha, n.alpha, 0.5f64.to_radians()),
        ];
        for (p, (e, tv, nv, tol)) in params.iter().enumerate() {
            if mask & (1 << p) != 0 {
                assert!(
                    (e - tv).abs() < *tol,
                    "sensor {} parameter {p}: estimate {e}, truth {tv}, nominal {nv}",
                    i + 1
                );
            } else {
                assert_eq!(*e, *nv, "an unobservable parameter stays nominal");
            }
        }
        // bias within 5 mg of the truth
        for axis in 0..3 {
            let b = values.get(h.cal.bias[axis].at(i));
            assert!(
                (b - truth.bias[i][axis]).abs() < 5e-3 * 9.81,
                "sensor {} bias {axis}: {b} vs {}",
                i + 1,
                truth.bias[i][axis]
            );
        }
    }

    // The file reads back as the estimator's mounting.
    let text = std::fs::read_to_string(&file).unwrap();
    let parsed: estimator::calibration::CalibrationFile = serde_json::from_str(&text).unwrap();
    assert_eq!(parsed.sensors.len(), 7);
    let mut v2 = interface.start_values().clone();
    v2.set_string(h.calibration_file, file.to_str().unwrap());
    let mut m2 = Estimator::instantiate(&fmi2::Context::default()).unwrap();
    m2.initialize(&mut v2, 0.0, &mut NoLog).unwrap();
    let c = estimator_fmu::configured(&v2, h).unwrap();
    for s in &parsed.sensors {
        assert_eq!(
            c.sensor_poses[s.link - 1],
            s.pose,
            "the file's mounting is the one used"
        );
        assert_eq!(c.sensor_biases[s.link - 1].as_slice(), &s.bias);
    }
    assert_ne!(
        c.sensor_poses,
        estimator_fmu::config_from(&v2, h).unwrap().sensor_poses
    );
}
