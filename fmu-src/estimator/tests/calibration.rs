//! Exploration (temporary).

use estimator::calibration::{
    CalibrationOptions, CalibrationSample, ExcitationGeometry, SensorCalibration, SensorCalibrator,
    SensorParameters,
};
use nalgebra::{SVector, Vector3};
use plant::{Plant, PlantConfig, PlantInputs, Vector7};
use trajectory::{CalibrationConfig, Trajectory, TrajectoryConfig};

const MG: f64 = 9.81e-3;

struct Variant {
    upstream: bool,
    filter: bool,
}

struct Run {
    results: Vec<[SensorCalibration; 7]>,
    truth: plant::SensorTruth,
    duration: f64,
    wall: f64,
}

fn simulate(pc: PlantConfig, cc: CalibrationConfig, variants: &[Variant]) -> Run {
    let wall = std::time::Instant::now();
    let mut plant = Plant::new(pc).unwrap();
    let traj = Trajectory::new(TrajectoryConfig::Calibration(cc)).unwrap();
    let schedule = *traj.calibration_schedule().unwrap();
    let end = traj.duration().unwrap();
    let h: f64 = std::env::var("H")
        .map(|v| v.parse().unwrap())
        .unwrap_or(1e-4);
    let steps = (end / h).round() as usize;
    let chain = plant.chain().clone();
    let mut cals: Vec<[SensorCalibrator; 7]> = variants
        .iter()
        .map(|v| {
            std::array::from_fn(|_| {
                SensorCalibrator::new(CalibrationOptions {
                    feature_filter: v.filter.then_some(estimator::FeatureFilter {
                        cutoff_hz: 300.0,
                        sample_period: h,
                    }),
                    decimation: (1e-3 / h).round() as usize,
                    ..Default::default()
                })
                .unwrap()
            })
        })
        .collect();
    let mut current = None;
    let mut q_start = SVector::<f64, 7>::zeros();
    let mut dev = [[0.0f64; 2]; 7];
    let mut vib = [[0.0f64; 4]; 7];
    let mut ma = [0.0f64; 100];
    for _ in 0..steps {
        let r = traj.sample(plant.time()).unwrap();
        plant
            .set_inputs(&PlantInputs {
                q_d: Vector7::from(r.q),
                qd_d: Vector7::from(r.qd),
                qdd_d: Vector7::from(r.qdd),
                tau_ext: Vector7::zeros(),
            })
            .unwrap();
        plant.step(h).unwrap();
        let o = plant.outputs();
        let t = o.time;
        let Some(j) = schedule
            .iter()
            .find(|w| t >= w.start && t < w.end)
            .map(|w| w.joint)
        else {
            continue;
        };
        let q: SVector<f64, 7> = o.q;
        let rr = traj.sample(t).unwrap();
        let e = o.qdd[j] - rr.qdd[j];
        vib[j][0] += e * e;
        vib[j][1] += 1.0;
        ma.rotate_right(1);
        ma[0] = e;
        let m: f64 = ma.iter().sum::<f64>() / 100.0;
        vib[j][2] += m * m;
        vib[j][3] += rr.qdd[j] * rr.qdd[j];
        if current != Some(j) {
            q_start = q;
        }
        for k in 0..7 {
            if k != j {
                dev[j][0] = dev[j][0].max((o.q[k] - q_start[k]).abs());
                dev[j][1] = dev[j][1].max(o.qdd[k].abs());
            }
        }
        for (v, cal) in variants.iter().zip(cals.iter_mut()) {
            for i in 0..7 {
                if !(j == i || (v.upstream && j + 1 == i)) {
                    continue;
                }
                if current != Some(j) {
                    cal[i]
                        .begin_window(ExcitationGeometry::from_chain(&chain, &q, j, i).unwrap())
                        .unwrap();
                }
                cal[i]
                    .push(&CalibrationSample {
                        q: o.q[j],
                        qd: o.qd[j],
                        qdd: o.qdd[j],
                        acc: o.acc[i],
                    })
                    .unwrap();
            }
        }
        current = Some(j);
    }
    for j in 0..7 {
        println!(
            "window {}: qdd rms ref {:.3}, vib rms {:.4}, vib after 10-MA {:.4}",
            j + 1,
            (vib[j][3] / vib[j][1]).sqrt(),
            (vib[j][0] / vib[j][1]).sqrt(),
            (vib[j][2] / vib[j][1]).sqrt()
        );
        println!(
            "window {}: other joints max |dq| {:.2e} rad, max |qdd| {:.2e} rad/s2",
            j + 1,
            dev[j][0],
            dev[j][1]
        );
    }
    let truth = plant.truth().clone();
    let results = cals
        .iter()
        .map(|cal| {
            std::array::from_fn(|i| {
                cal[i]
                    .solve(&SensorParameters {
                        pose: truth.nominal_poses[i],
                        bias: Vector3::zeros(),
                    })
                    .unwrap()
            })
        })
        .collect();
    Run {
        results,
        truth,
        duration: end,
        wall: wall.elapsed().as_secs_f64(),
    }
}

fn errors(c: &SensorCalibration, truth: &plant::SensorTruth, i: usize) -> (f64, f64, f64) {
    let tp = truth.true_poses[i];
    let pos = (c.pose.position() - tp.position()).norm();
    let ang = (tp.rotation().inverse() * c.pose.rotation()).angle();
    let bias = (c.bias - truth.bias[i]).amax();
    (pos, ang, bias)
}

#[test]
fn explore() {
    let variants = [
        Variant {
            upstream: false,
            filter: true,
        },
        Variant {
            upstream: true,
            filter: false,
        },
        Variant {
            upstream: true,
            filter: true,
        },
    ];
    let mut pc = PlantConfig::default();
    pc.temperature.varying = false;
    if std::env::var("IDEAL").is_ok() {
        pc = pc.ideal_sensors();
    }
    let run = simulate(pc, CalibrationConfig::default(), &variants);
    println!("duration {} s, wall {:.1} s", run.duration, run.wall);
    for (k, res) in run.results.iter().enumerate() {
        println!("variant {k}");
        for i in 0..7 {
            let (p, a, b) = errors(&res[i], &run.truth, i);
            let c = &res[i];
            println!(
                "  S{}: pos {:.3} mm  ang {:.3} deg  bias {:.3} mg  rms {:.4}  obs {:?} std [{:.2}mm {:.3}d {:.2}mm {:.3}d {:.2}mg {:.2}mg {:.2}mg] cond {:.1e} it {}",
                i + 1,
                p * 1e3,
                a.to_degrees(),
                b / MG,
                c.residual_rms,
                c.observable.map(u8::from),
                c.std[0] * 1e3,
                c.std[1].to_degrees(),
                c.std[2] * 1e3,
                c.std[3].to_degrees(),
                c.std[4] / MG,
                c.std[5] / MG,
                c.std[6] / MG,
                c.condition,
                c.iterations
            );
            let e = c.parameters().to_vector()
                - SensorParameters {
                    pose: run.truth.true_poses[i],
                    bias: run.truth.bias[i],
                }
                .to_vector();
            let z: Vec<String> = (0..7).map(|p| format!("{:+.1}", e[p] / c.std[p])).collect();
            println!("      err/std {:?}", z);
        }
    }
}
