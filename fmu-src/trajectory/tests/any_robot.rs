//! Any robot, from its limits alone ([`TrajectorySetup::from_limits`]): for n = 1, 2 and 12
//! joints of mixed kinds (bounded, continuous, bounded on one side, narrow; with and without a
//! jerk limit) every default trajectory, sampled every millisecond over its whole duration,
//! stays within the position limits and the excursion about home, and within the velocity,
//! acceleration and jerk limits, and moves every joint.

// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

use trajectory::{
    CalibrationConfig, Hold, JointLimits, MinimumJerkConfig, MultiSineConfig, Reference,
    Trajectory, TrajectoryConfig, TrajectorySetup,
};

/// n joints cycling through four kinds (the pattern starts at a different kind for each n, so
/// that n = 1 is a continuous joint and n = 2 a one-sided and a narrow one); rates differ per
/// joint; a jerk limit except for n = 2.
fn limits(n: usize) -> JointLimits {
    let (mut q_min, mut q_max) = (Vec::new(), Vec::new());
    for j in 0..n {
        let (lo, hi) = match (j + n) % 4 {
            0 => (-1.0 - 0.3 * j as f64, 2.0 + 0.1 * j as f64),
            1 => (f64::NEG_INFINITY, f64::INFINITY),
            2 => (-0.5, f64::INFINITY),
            _ => (0.2, 0.6),
        };
        q_min.push(lo);
        q_max.push(hi);
    }
    JointLimits {
        q_min,
        q_max,
        qd_max: (0..n).map(|j| 0.5 + 0.4 * j as f64).collect(),
        qdd_max: (0..n).map(|j| 2.0 + 1.5 * j as f64).collect(),
        qddd_max: (n != 2).then(|| (0..n).map(|j| 100.0 + 400.0 * j as f64).collect()),
    }
}

/// Samples `traj` every millisecond on `[0, end]` and checks every limit; returns per joint the
/// largest share of a limit used (position room, velocity, acceleration).
fn check_within(traj: &Trajectory, s: &TrajectorySetup, end: f64, what: &str) -> Vec<f64> {
    let n = s.n();
    let l = &s.limits;
    let dt = 1e-3;
    let mut r = Reference::zeros(n);
    let mut prev_qdd = vec![0.0; n];
    let mut used = vec![0.0_f64; n];
    let steps = (end / dt).ceil() as u32;
    for k in 0..=steps {
        traj.sample(f64::from(k) * dt, &mut r)
            .expect("a finite time");
        for j in 0..n {
            let ctx = || format!("{what}, n = {n}, joint {} at step {k}", j + 1);
            assert!(
                r.q[j] >= l.q_min[j] && r.q[j] <= l.q_max[j],
                "{}: q = {}",
                ctx(),
                r.q[j]
            );
            let dev = (r.q[j] - s.home[j]).abs();
            assert!(
                dev <= s.excursion[j] * (1.0 + 1e-12),
                "{}: |q − home| = {dev}",
                ctx()
            );
            assert!(r.qd[j].abs() <= l.qd_max[j], "{}: q̇ = {}", ctx(), r.qd[j]);
            assert!(
                r.qdd[j].abs() <= l.qdd_max[j],
                "{}: q̈ = {}",
                ctx(),
                r.qdd[j]
            );
            if let (true, Some(jerk)) = (k > 0, &l.qddd_max) {
                // |Δq̈|/Δt is the mean jerk over the step: within the peak, within the limit.
                let mean = (r.qdd[j] - prev_qdd[j]).abs() / dt;
                assert!(mean <= jerk[j] * (1.0 + 1e-9), "{}: jerk {mean}", ctx());
            }
            prev_qdd[j] = r.qdd[j];
            let room = l.room(j, s.home[j]).min(s.excursion[j]);
            used[j] = used[j]
                .max(dev / room)
                .max(r.qd[j].abs() / l.qd_max[j])
                .max(r.qdd[j].abs() / l.qdd_max[j]);
        }
    }
    used
}

#[test]
fn default_trajectories_of_any_robot_stay_within_its_limits() {
    for n in [1, 2, 12] {
        let s = TrajectorySetup::from_limits(limits(n)).unwrap();
        assert_eq!(s.n(), n);

        let ms =
            Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::for_setup(&s))).unwrap();
        let used = check_within(&ms, &s, 30.0, "multi-sine");
        for (j, u) in used.iter().enumerate() {
            // Scaled to the binding limit's margin (0.8), not to nothing.
            assert!(
                *u > 0.2 && *u <= 0.8 + 1e-9,
                "multi-sine n = {n} joint {}: {u}",
                j + 1
            );
        }

        let mj = Trajectory::new(TrajectoryConfig::MinimumJerk(MinimumJerkConfig::for_setup(
            &s,
        )))
        .unwrap();
        let end = mj.duration().unwrap();
        let used = check_within(&mj, &s, end + 1.0, "minimum-jerk");
        for (j, u) in used.iter().enumerate() {
            assert!(*u > 0.05, "minimum-jerk n = {n} joint {}: {u}", j + 1);
        }
        assert_eq!(
            mj.reference(end + 0.5).unwrap(),
            Reference::at_rest(&s.home)
        );

        let cal = Trajectory::new(TrajectoryConfig::Calibration(CalibrationConfig::for_setup(
            &s,
        )))
        .unwrap();
        let end = cal.duration().unwrap();
        assert_eq!(cal.calibration_schedule().unwrap().len(), n);
        assert!((end - n as f64 * 25.0).abs() < 1e-9, "n = {n}: {end}");
        let used = check_within(&cal, &s, end + 1.0, "calibration");
        for (j, u) in used.iter().enumerate() {
            assert!(*u > 0.1, "calibration n = {n} joint {}: {u}", j + 1);
        }

        let hold = Trajectory::new(TrajectoryConfig::Hold(Hold::for_setup(&s))).unwrap();
        check_within(&hold, &s, 1.0, "hold");
    }
}
