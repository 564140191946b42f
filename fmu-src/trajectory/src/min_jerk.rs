//! Minimum-jerk point-to-point moves through a list of waypoints.
//!
//! Segment k goes from rest at `q_{k−1}` to rest at `q_k` in `T_k`:
//! `q = q_{k−1} + Δ s(τ)`, `q̇ = Δ s'(τ) / T_k`, `q̈ = Δ s''(τ) / T_k²`, `τ = (t − t_{k−1}) / T_k`,
//! `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` (Flash & Hogan's rest-to-rest minimum-jerk profile).
//! Peaks: `|q̇| ≤ 15/8 |Δ|/T`, `|q̈| ≤ 10/√3 |Δ|/T²`, `|q⃛| ≤ 60 |Δ|/T³`.
//! A waypoint equal to its predecessor is a dwell.

use serde::{Deserialize, Serialize};

use crate::profile::{S1_MAX, S2_MAX, S3_MAX, quintic};
use crate::{
    JointLimits, Reference, TrajectoryError, TrajectorySetup, check_finite, check_positive,
    check_posture, joint_count,
};

/// A target posture reached at rest after `duration` seconds.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// Target posture \[rad\] (n joints).
    pub q: Vec<f64>,
    /// Time to reach it from the previous waypoint \[s\], > 0.
    pub duration: f64,
}

/// Configuration of a minimum-jerk sequence. The number of joints n is the length of `start`;
/// every waypoint and the limits have one entry per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MinimumJerkConfig {
    /// Initial posture \[rad\].
    pub start: Vec<f64>,
    /// Waypoints, reached in order.
    pub waypoints: Vec<Waypoint>,
    /// Start time \[s\] of the first move.
    pub start_time: f64,
    /// Limits every segment's peak position, velocity, acceleration and jerk must respect; `None`
    /// skips the check.
    pub limits: Option<JointLimits>,
}

impl MinimumJerkConfig {
    /// The setup's moves ([`TrajectorySetup::waypoints`]) from its home, checked against its
    /// limits.
    pub fn for_setup(setup: &TrajectorySetup) -> Self {
        Self {
            start: setup.home.clone(),
            waypoints: setup.waypoints.clone(),
            start_time: 0.0,
            limits: Some(setup.limits.clone()),
        }
    }
}

impl Default for MinimumJerkConfig {
    /// The Table I arm's ([`TrajectorySetup::table_one`]): from [`crate::HOME`], a 2 s move of
    /// the shoulder and elbow, a 1 s dwell, a wrist move and back home.
    fn default() -> Self {
        Self::for_setup(&TrajectorySetup::table_one())
    }
}

/// A validated minimum-jerk sequence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MinimumJerk {
    start: Vec<f64>,
    waypoints: Vec<Waypoint>,
    /// End time of each segment (absolute) \[s\].
    ends: Vec<f64>,
    start_time: f64,
}

/// `ExceedsLimit` for a posture outside the position limits of joint `j` (0-based), if it is.
fn outside(l: &JointLimits, j: usize, q: f64) -> Result<(), TrajectoryError> {
    if q < l.q_min[j] || q > l.q_max[j] {
        return Err(TrajectoryError::ExceedsLimit {
            joint: j + 1,
            limit: "position",
            needed: q,
            allowed: if q < l.q_min[j] {
                l.q_min[j]
            } else {
                l.q_max[j]
            },
        });
    }
    Ok(())
}

impl MinimumJerk {
    /// Validates the waypoints (n finite entries, positive durations, inside the limits if
    /// given).
    ///
    /// # Errors
    /// [`TrajectoryError::JointCount`] / [`TrajectoryError::WrongLength`] naming a vector of
    /// the wrong length, [`TrajectoryError::InvalidParameter`] naming the waypoint, or
    /// [`TrajectoryError::ExceedsLimit`] naming the joint and limit a segment would exceed.
    pub fn new(c: MinimumJerkConfig) -> Result<Self, TrajectoryError> {
        let n = joint_count("minimum_jerk.start", c.start.len())?;
        check_posture("minimum_jerk.start", &c.start, n)?;
        check_finite("minimum_jerk.start_time", c.start_time)?;
        if let Some(l) = &c.limits {
            l.check("minimum_jerk.limits", n)?;
        }
        let mut ends = Vec::with_capacity(c.waypoints.len());
        let mut t = c.start_time;
        let mut prev: &[f64] = &c.start;
        for (k, w) in c.waypoints.iter().enumerate() {
            check_posture(&format!("minimum_jerk.waypoints[{k}].q"), &w.q, n)?;
            check_positive(&format!("minimum_jerk.waypoints[{k}].duration"), w.duration)?;
            if let Some(l) = &c.limits {
                for j in 0..n {
                    let d = (w.q[j] - prev[j]).abs();
                    let tt = w.duration;
                    let checks = [
                        ("velocity", S1_MAX * d / tt, l.qd_max[j]),
                        ("acceleration", S2_MAX * d / (tt * tt), l.qdd_max[j]),
                        ("jerk", S3_MAX * d / (tt * tt * tt), l.jerk(j)),
                    ];
                    outside(l, j, w.q[j])?;
                    for (limit, needed, allowed) in checks {
                        if needed > allowed {
                            return Err(TrajectoryError::ExceedsLimit {
                                joint: j + 1,
                                limit,
                                needed,
                                allowed,
                            });
                        }
                    }
                }
            }
            t += w.duration;
            ends.push(t);
            prev = &w.q;
        }
        if let Some(l) = &c.limits {
            for j in 0..n {
                outside(l, j, c.start[j])?;
            }
        }
        Ok(Self {
            start: c.start,
            waypoints: c.waypoints,
            ends,
            start_time: c.start_time,
        })
    }

    /// The initial posture (n joints).
    pub fn start(&self) -> &[f64] {
        &self.start
    }

    /// Time the last waypoint is reached \[s\].
    pub fn end_time(&self) -> f64 {
        self.ends.last().copied().unwrap_or(self.start_time)
    }

    /// `out` has n joints (checked by [`crate::Trajectory::sample`]).
    pub(crate) fn sample(&self, t: f64, out: &mut Reference) {
        if t <= self.start_time {
            out.rest_at(&self.start);
            return;
        }
        // First segment whose end lies after t.
        let k = self.ends.partition_point(|&e| e <= t);
        let Some(w) = self.waypoints.get(k) else {
            out.rest_at(self.waypoints.last().map_or(&self.start, |w| &w.q));
            return;
        };
        let from = if k == 0 {
            &self.start
        } else {
            &self.waypoints[k - 1].q
        };
        let t_begin = self.ends[k] - w.duration;
        let tt = w.duration;
        let s = quintic((t - t_begin) / tt);
        for j in 0..from.len() {
            let d = w.q[j] - from[j];
            out.q[j] = from[j] + d * s[0];
            out.qd[j] = d * s[1] / tt;
            out.qdd[j] = d * s[2] / (tt * tt);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::check_derivatives;
    use crate::{HOME, Trajectory, TrajectoryConfig};

    fn build(c: MinimumJerkConfig) -> Trajectory {
        Trajectory::new(TrajectoryConfig::MinimumJerk(c)).unwrap()
    }

    #[test]
    fn passes_through_waypoints_at_rest() {
        let c = MinimumJerkConfig::default();
        let t = build(c.clone());
        let mut time = c.start_time;
        assert_eq!(t.reference(time).unwrap(), Reference::at_rest(&c.start));
        for w in &c.waypoints {
            time += w.duration;
            let r = t.reference(time).unwrap();
            for j in 0..7 {
                assert!((r.q[j] - w.q[j]).abs() < 1e-12);
                assert!(r.qd[j].abs() < 1e-12 && r.qdd[j].abs() < 1e-9);
            }
        }
        assert_eq!(t.duration(), Some(time));
        assert_eq!(t.reference(time + 10.0).unwrap(), Reference::at_rest(&HOME));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t = build(MinimumJerkConfig::default());
        check_derivatives(&t, (0..700).map(|k| 0.0037 + f64::from(k) * 0.01), 1e-5);
    }

    #[test]
    fn midpoint_and_peak_velocity_closed_form() {
        // One joint moves 1 rad in 2 s: at mid-time q = 0.5, q̇ = 15/8 · 1/2.
        let mut target = HOME.to_vec();
        target[2] += 1.0;
        let t = build(MinimumJerkConfig {
            waypoints: vec![Waypoint {
                q: target,
                duration: 2.0,
            }],
            ..Default::default()
        });
        let r = t.reference(1.0).unwrap();
        assert!((r.q[2] - HOME[2] - 0.5).abs() < 1e-12);
        assert!((r.qd[2] - 15.0 / 16.0).abs() < 1e-12);
        assert!(r.qdd[2].abs() < 1e-12);
    }

    #[test]
    fn limits_respected_on_dense_grid() {
        let c = MinimumJerkConfig::default();
        let l = JointLimits::table_one();
        let t = build(c.clone());
        let end = t.duration().unwrap();
        let mut k = 0;
        let mut r = Reference::zeros(7);
        while f64::from(k) * 1e-3 <= end {
            t.sample(f64::from(k) * 1e-3, &mut r).unwrap();
            for j in 0..7 {
                assert!(r.q[j] >= l.q_min[j] && r.q[j] <= l.q_max[j]);
                assert!(r.qd[j].abs() <= l.qd_max[j]);
                assert!(r.qdd[j].abs() <= l.qdd_max[j]);
            }
            k += 1;
        }
    }

    #[test]
    fn too_fast_move_is_rejected_with_joint_and_limit() {
        let mut target = HOME.to_vec();
        target[0] += 2.0;
        let e = MinimumJerk::new(MinimumJerkConfig {
            waypoints: vec![Waypoint {
                q: target,
                duration: 0.5,
            }],
            ..Default::default()
        })
        .unwrap_err();
        assert!(
            matches!(
                e,
                TrajectoryError::ExceedsLimit {
                    joint: 1,
                    limit: "velocity",
                    ..
                }
            ),
            "{e}"
        );
        let e = MinimumJerk::new(MinimumJerkConfig {
            waypoints: vec![Waypoint {
                q: HOME.to_vec(),
                duration: -1.0,
            }],
            ..Default::default()
        })
        .unwrap_err();
        assert!(e.to_string().contains("waypoints[0].duration"), "{e}");
    }
}
