//! `Trajectory::sample` allocates nothing, for n = 2, 7 and 12 and every kind: a counting
//! global allocator counts the allocations made by the test thread while it samples.

use trajectory::{
    CalibrationConfig, Hold, JointLimits, MinimumJerkConfig, MultiSineConfig, Reference,
    Trajectory, TrajectoryConfig, TrajectorySetup,
};

/// Allocations made by this thread while `f` runs: the `allocation-counter` crate's counting
/// global allocator (per thread, so the test harness's own threads do not count).
fn allocations_during(f: impl FnOnce()) -> u64 {
    allocation_counter::measure(f).count_total
}

/// The Table I arm for n = 7, else n bounded joints of ±2 rad.
fn setup(n: usize) -> TrajectorySetup {
    if n == 7 {
        return TrajectorySetup::table_one();
    }
    TrajectorySetup::from_limits(JointLimits {
        q_min: vec![-2.0; n],
        q_max: vec![2.0; n],
        qd_max: vec![2.0; n],
        qdd_max: vec![10.0; n],
        qddd_max: Some(vec![5000.0; n]),
    })
    .expect("usable limits")
}

#[test]
fn sampling_allocates_nothing() {
    for n in [2, 7, 12] {
        let s = setup(n);
        for config in [
            TrajectoryConfig::Hold(Hold::for_setup(&s)),
            TrajectoryConfig::MultiSine(MultiSineConfig::for_setup(&s)),
            TrajectoryConfig::MinimumJerk(MinimumJerkConfig::for_setup(&s)),
            TrajectoryConfig::Calibration(CalibrationConfig::for_setup(&s)),
        ] {
            let traj = Trajectory::new(config).unwrap();
            let end = traj.duration().unwrap_or(20.0) + 1.0;
            let mut r = Reference::zeros(n);
            let mut sum = 0.0;
            let count = allocations_during(|| {
                // Before the start, through every segment or window, after the end.
                for k in 0..20_000 {
                    let t = -1.0 + (end + 1.0) * f64::from(k) / 20_000.0;
                    traj.sample(t, &mut r).unwrap();
                    sum += r.q[n - 1] + r.qd[0] + r.qdd[n / 2];
                }
                // The error paths too.
                assert!(traj.sample(f64::NAN, &mut r).is_err());
            });
            assert_eq!(count, 0, "n = {n}, {traj:?}: {count} allocations");
            assert!(sum.is_finite());
            // The counter counts: the allocating convenience is seen.
            let seen = allocations_during(|| {
                let r = traj.reference(0.5).unwrap();
                assert_eq!(r.n(), n);
            });
            assert!(seen >= 3, "n = {n}: {seen}");
        }
    }
}
