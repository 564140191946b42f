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
    values.set_integer(
        h.mode,
        estimator_fmu::variables::mode_type()
            .value_of("calibrate")
            .unwrap(),
    );
    values.set_string(h.calibration_output_file, file.to_str().unwrap());
    let mut model = Estimator::instantiate(&fmi2::Context::default()).unwrap();
    model.initialize(&mut values, 0.0, &mut NoLog).unwrap();

    let dt = 1e-3;
    let steps = (end / dt).ceil() as usize + 10;
    for k in 0..steps {
        let t = k as f64 * dt;
        let r = sequence.reference(t + dt).unwrap();
        let excited = match &sequence {
            Trajectory::Calibration(c) => c.excited_joint(t + dt).map_or(0, |j| j as i32 + 1),
            _ => 0,
        };
        plant
            .set_inputs(&PlantInputs {
                q_d: DVector::from_column_slice(&r.q),
                qd_d: DVector::from_column_slice(&r.qd),
                qdd_d: DVector::from_column_slice(&r.qdd),
                tau_ext: DVector::zeros(r.q.len()),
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

/// Uniform pseudo-noise in (−1, 1) (xorshift64*), seeded: no random-number crate needed here.
struct Noise(u64);
impl Noise {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        bits as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// The calibration mode on a three-joint instance (`table_for(3)`, chain in `config_json`,
/// method `tracked`): joints 1, 2, 3 are excited in turn while the readings come from
/// `kinematics::forward_kinematics` + `specific_force` at the true mounting, plus a bias and
/// ±0.02 m/s² noise. Every sensor is solved near the truth (observable parameters) or left
/// nominal, and the file (links 1..3) reads back into another three-joint instance.
#[test]
fn calibrate_mode_on_a_three_joint_chain() {
    use estimator::{ChainSpec, EstimatorConfig, EstimatorKind};
    use kinematics::{Chain, DhJoint, GRAVITY, JointFrame, LinkInertia, SensorPose, Workspace};
    use nalgebra::{Matrix3, Vector3};
    use std::f64::consts::{FRAC_PI_2, PI};

    let (interface, h) = estimator_fmu::variables::table_for(3).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("calibration.json");
    let joints = [
        DhJoint::new(0.0, 0.0, 0.3),
        DhJoint::new(0.0, -FRAC_PI_2, 0.0),
        DhJoint {
            a: 0.4,
            alpha: FRAC_PI_2,
            d: 0.05,
            theta_offset: 0.1,
        },
    ];
    let arm = Chain {
        joints: joints.iter().copied().map(JointFrame::Dh).collect(),
        links: vec![
            LinkInertia {
                mass: 1.0,
                com: Vector3::zeros(),
                inertia_com: Matrix3::identity() * 0.01,
            };
            3
        ],
        rotor_inertia: vec![0.0; 3],
        gravity: GRAVITY,
    };
    let truth = [
        SensorPose::from_position([-0.1, 0.15, 0.02], 0.2),
        SensorPose::from_position([0.05, 0.2, -0.1], -0.3),
        SensorPose::from_position([0.2, 0.05, 0.08], 0.1),
    ];
    let true_bias = [
        Vector3::new(0.02, -0.01, 0.03),
        Vector3::new(-0.03, 0.02, 0.0),
        Vector3::new(0.01, 0.01, -0.02),
    ];
    // The nominal mounting: a few millimetres and degrees off.
    let nominal: Vec<SensorPose> = truth
        .iter()
        .map(|p| SensorPose {
            d: p.d + 3e-3,
            theta: p.theta - 2.0 * PI / 180.0,
            r: p.r - 2e-3,
            alpha: p.alpha + 2.0 * PI / 180.0,
        })
        .collect();
    // (The estimator is not what this test is about: no divergence test on the joints' steps
    // from one window to the next.)
    let config = EstimatorConfig {
        kind: EstimatorKind::Kf,
        divergence_window: 0,
        ..EstimatorConfig::for_chain(ChainSpec::Dh(joints.to_vec()), nominal.clone())
    };
    let mut values = interface.start_values().clone();
    values.set_string(h.config_json, &serde_json::to_string(&config).unwrap());
    values.set_integer(
        h.mode,
        estimator_fmu::variables::mode_type()
            .value_of("calibrate")
            .unwrap(),
    );
    values.set(h.calibration_sensor_cutoff, 0.0);
    values.set_string(h.calibration_output_file, file.to_str().unwrap());
    let mut model = Estimator::with_vars(h.clone());
    model.initialize(&mut values, 0.0, &mut NoLog).unwrap();

    let (dt, window) = (1e-3, 4000);
    let home = [0.3, -0.6, 0.9];
    let mut ws = Workspace::new(3);
    let mut noise = Noise(0x5eed_0ca1);
    for k in 0..3 * window + 20 {
        let t = (k + 1) as f64 * dt;
        let excited = (k < 3 * window).then_some(k / window);
        let (mut q, mut qd, mut qdd) = (home, [0.0; 3], [0.0; 3]);
        if let Some(j) = excited {
            // Whole periods in a window: the joint leaves and returns to its home at rest.
            let s = (k % window) as f64 * dt;
            let (w1, w2) = (2.0 * PI * 0.5, 2.0 * PI * 1.25);
            q[j] += 0.5 * (1.0 - (w1 * s).cos()) + 0.2 * (1.0 - (w2 * s).cos());
            qd[j] = 0.5 * w1 * (w1 * s).sin() + 0.2 * w2 * (w2 * s).sin();
            qdd[j] = 0.5 * w1 * w1 * (w1 * s).cos() + 0.2 * w2 * w2 * (w2 * s).cos();
        }
        kinematics::forward_kinematics(
            &arm,
            &mut ws,
            &nalgebra::SVector::from(q),
            &nalgebra::SVector::from(qd),
            &nalgebra::SVector::from(qdd),
        );
        for i in 0..3 {
            let a = kinematics::specific_force(&arm, &ws, i, &truth[i]) + true_bias[i];
            for axis in 0..3 {
                values.set(h.acc[axis].at(i), a[axis] + 0.02 * noise.next());
            }
        }
        values.set_block(h.q_meas, &q);
        values.set_block(h.q_ref, &q);
        values.set_block(h.qd_ref, &qd);
        values.set_block(h.qdd_ref, &qdd);
        values.set_integer(h.calibration_joint, excited.map_or(0, |j| j as i32 + 1));
        model
            .do_step(&mut values, t - dt, dt, &mut NoWarnings)
            .unwrap();
    }
    model.terminate(&mut values, &mut NoWarnings).unwrap();

    for i in 0..3 {
        assert!(values.get_boolean(h.cal.converged[i]), "sensor {i} solved");
        let (t, n) = (truth[i], nominal[i]);
        let est = [
            values.get(h.cal.d.at(i)),
            values.get(h.cal.theta.at(i)),
            values.get(h.cal.r.at(i)),
            values.get(h.cal.alpha.at(i)),
        ];
        let mask = values.get_integer(h.cal.observable[i]);
        let params = [
            (est[0], t.d, n.d, 1e-3),
            (est[1], t.theta, n.theta, 0.2f64.to_radians()),
            (est[2], t.r, n.r, 1e-3),
            (est[3], t.alpha, n.alpha, 0.2f64.to_radians()),
        ];
        let mut observed = 0;
        for (p, (e, tv, nv, tol)) in params.iter().enumerate() {
            if mask & (1 << p) != 0 {
                observed += 1;
                assert!(
                    (e - tv).abs() < *tol,
                    "sensor {} parameter {p}: estimate {e}, truth {tv}, nominal {nv}",
                    i + 1
                );
            } else {
                assert_eq!(*e, *nv, "an unobservable parameter stays nominal");
            }
        }
        assert!(observed >= 3, "sensor {}: mask {mask:#b}", i + 1);
        for (axis, block) in h.cal.bias.iter().enumerate() {
            let b = values.get(block.at(i));
            assert!(
                (b - true_bias[i][axis]).abs() < 2e-3 * 9.81,
                "sensor {} bias {axis}: {b} vs {}",
                i + 1,
                true_bias[i][axis]
            );
        }
    }

    // The file has links 1..3 and reads back into another three-joint instance.
    let text = std::fs::read_to_string(&file).unwrap();
    let parsed = estimator::calibration::CalibrationFile::from_json_for(&text, 3).unwrap();
    let mut links: Vec<usize> = parsed.sensors.iter().map(|s| s.link).collect();
    links.sort_unstable();
    assert_eq!(links, [1, 2, 3]);
    let mut v2 = interface.start_values().clone();
    v2.set_string(h.config_json, &serde_json::to_string(&config).unwrap());
    v2.set_string(h.calibration_file, file.to_str().unwrap());
    let mut m2 = Estimator::with_vars(h.clone());
    m2.initialize(&mut v2, 0.0, &mut NoLog).unwrap();
    let c = estimator_fmu::configured(&v2, &h).unwrap();
    for s in &parsed.sensors {
        assert_eq!(c.sensor_poses[s.link - 1], s.pose);
    }
}
