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
    HOME, JointLimits, N, Reference, TrajectoryError, check_limits, check_positive, check_posture,
    default_limits,
};

/// A target posture reached at rest after `duration` seconds.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Waypoint {
    /// Target posture \[rad\].
    pub q: [f64; N],
    /// Time to reach it from the previous waypoint \[s\], > 0.
    pub duration: f64,
}

/// Configuration of a minimum-jerk sequence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MinimumJerkConfig {
    /// Initial posture \[rad\].
    pub start: [f64; N],
    /// Waypoints, reached in order.
    pub waypoints: Vec<Waypoint>,
    /// Start time \[s\] of the first move.
    pub start_time: f64,
    /// Limits every segment's peak position, velocity, acceleration and jerk must respect; `None`
    /// skips the check.
    pub limits: Option<JointLimits>,
}

impl Default for MinimumJerkConfig {
    /// From [`HOME`]: a 2 s move of the shoulder and elbow, a 1 s dwell, a wrist move and back
    /// home.
    fn default() -> Self {
        let mut a = HOME;
        a[0] += 0.5;
        a[1] += 0.3;
        a[3] += 0.4;
        let mut b = a;
        b[4] -= 0.6;
        b[5] += 0.4;
        b[6] += 0.8;
        Self {
            start: HOME,
            waypoints: vec![
                Waypoint {
                    q: a,
                    duration: 2.0,
                },
                Waypoint {
                    q: a,
                    duration: 1.0,
                },
                Waypoint {
                    q: b,
                    duration: 1.5,
                },
                Waypoint {
                    q: HOME,
                    duration: 2.5,
                },
            ],
            start_time: 0.0,
            limits: Some(default_limits()),
        }
    }
}

/// A validated minimum-jerk sequence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MinimumJerk {
    start: [f64; N],
    waypoints: Vec<Waypoint>,
    /// End time of each segment (absolute) \[s\].
    ends: Vec<f64>,
    start_time: f64,
}

impl MinimumJerk {
    /// Validates the waypoints (finite, positive durations, inside the limits if given).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidParameter`] naming the waypoint, or
    /// [`TrajectoryError::ExceedsLimit`] naming the joint and limit a segment would exceed.
    pub fn new(c: MinimumJerkConfig) -> Result<Self, TrajectoryError> {
        check_posture("minimum_jerk.start", &c.start)?;
        if !c.start_time.is_finite() {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "minimum_jerk.start_time".into(),
                value: c.start_time,
                reason: "must be finite",
            });
        }
        if let Some(l) = &c.limits {
            check_limits(l)?;
        }
        let mut ends = Vec::with_capacity(c.waypoints.len());
        let mut t = c.start_time;
        let mut prev = c.start;
        for (k, w) in c.waypoints.iter().enumerate() {
            check_posture(&format!("minimum_jerk.waypoints[{k}].q"), &w.q)?;
            check_positive(&format!("minimum_jerk.waypoints[{k}].duration"), w.duration)?;
            if let Some(l) = &c.limits {
                for j in 0..N {
                    let d = (w.q[j] - prev[j]).abs();
                    let tt = w.duration;
                    let checks = [
                        ("velocity", S1_MAX * d / tt, l.qd_max[j]),
                        ("acceleration", S2_MAX * d / (tt * tt), l.qdd_max[j]),
                        ("jerk", S3_MAX * d / (tt * tt * tt), l.qddd_max[j]),
                    ];
                    if w.q[j] < l.q_min[j] || w.q[j] > l.q_max[j] {
                        return Err(TrajectoryError::ExceedsLimit {
                            joint: j + 1,
                            limit: "position",
                            needed: w.q[j],
                            allowed: if w.q[j] < l.q_min[j] {
                                l.q_min[j]
                            } else {
                                l.q_max[j]
                            },
                        });
                    }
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
            prev = w.q;
        }
        if let Some(l) = &c.limits {
            for j in 0..N {
                if c.start[j] < l.q_min[j] || c.start[j] > l.q_max[j] {
                    return Err(TrajectoryError::ExceedsLimit {
                        joint: j + 1,
                        limit: "position",
                        needed: c.start[j],
                        allowed: if c.start[j] < l.q_min[j] {
                            l.q_min[j]
                        } else {
                            l.q_max[j]
                        },
                    });
                }
            }
        }
        Ok(Self {
            start: c.start,
            waypoints: c.waypoints,
            ends,
            start_time: c.start_time,
        })
    }

    /// Time the last waypoint is reached \[s\].
    pub fn end_time(&self) -> f64 {
        self.ends.last().copied().unwrap_or(self.start_time)
    }

    pub(crate) fn sample(&self, t: f64) -> Reference {
        if t <= self.start_time {
            return Reference::at_rest(self.start);
        }
        // First segment whose end lies after t.
        let k = self.ends.partition_point(|&e| e <= t);
        let Some(w) = self.waypoints.get(k) else {
            return Reference::at_rest(self.waypoints.last().map_or(self.start, |w| w.q));
        };
        let from = if k == 0 {
            self.start
        } else {
            self.waypoints[k - 1].q
        };
        let t_begin = self.ends[k] - w.duration;
        let tt = w.duration;
        let s = quintic((t - t_begin) / tt);
        let mut r = Reference::at_rest(from);
        for j in 0..N {
            let d = w.q[j] - from[j];
            r.q[j] = from[j] + d * s[0];
            r.qd[j] = d * s[1] / tt;
            r.qdd[j] = d * s[2] / (tt * tt);
        }
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::check_derivatives;
    use crate::{Trajectory, TrajectoryConfig};

    fn build(c: MinimumJerkConfig) -> Trajectory {
        Trajectory::new(TrajectoryConfig::MinimumJerk(c)).unwrap()
    }

    #[test]
    fn passes_through_waypoints_at_rest() {
        let c = MinimumJerkConfig::default();
        let t = build(c.clone());
        let mut time = c.start_time;
        assert_eq!(t.sample(time).unwrap(), Reference::at_rest(c.start));
        for w in &c.waypoints {
            time += w.duration;
            let r = t.sample(time).unwrap();
            for j in 0..N {
                assert!((r.q[j] - w.q[j]).abs() < 1e-12);
                assert!(r.qd[j].abs() < 1e-12 && r.qdd[j].abs() < 1e-9);
            }
        }
        assert_eq!(t.duration(), Some(time));
        assert_eq!(t.sample(time + 10.0).unwrap(), Reference::at_rest(HOME));
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t = build(MinimumJerkConfig::default());
        check_derivatives(&t, (0..700).map(|k| 0.0037 + f64::from(k) * 0.01), 1e-5);
    }

    #[test]
    fn midpoint_and_peak_velocity_closed_form() {
        // One joint moves 1 rad in 2 s: at mid-time q = 0.5, q̇ = 15/8 · 1/2.
        let mut target = HOME;
        target[2] += 1.0;
        let t = build(MinimumJerkConfig {
            waypoints: vec![Waypoint {
                q: target,
                duration: 2.0,
            }],
            ..Default::default()
        });
        let r = t.sample(1.0).unwrap();
        assert!((r.q[2] - HOME[2] - 0.5).abs() < 1e-12);
        assert!((r.qd[2] - 15.0 / 16.0).abs() < 1e-12);
        assert!(r.qdd[2].abs() < 1e-12);
    }

    #[test]
    fn limits_respected_on_dense_grid() {
        let c = MinimumJerkConfig::default();
        let l = default_limits();
        let t = build(c.clone());
        let end = t.duration().unwrap();
        let mut k = 0;
        while f64::from(k) * 1e-3 <= end {
            let r = t.sample(f64::from(k) * 1e-3).unwrap();
            for j in 0..N {
                assert!(r.q[j] >= l.q_min[j] && r.q[j] <= l.q_max[j]);
                assert!(r.qd[j].abs() <= l.qd_max[j]);
                assert!(r.qdd[j].abs() <= l.qdd_max[j]);
            }
            k += 1;
        }
    }

    #[test]
    fn too_fast_move_is_rejected_with_joint_and_limit() {
        let mut target = HOME;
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
                q: HOME,
                duration: -1.0,
            }],
            ..Default::default()
        })
        .unwrap_err();
        assert!(e.to_string().contains("waypoints[0].duration"), "{e}");
    }
}
