//! Reference joint motions for the seven-joint arm, with analytic derivatives (pure Rust, no FMI).
//!
//! # Notation
//! A trajectory gives, at time `t` \[s\], the desired link-side joint position `q_d` \[rad\],
//! velocity `q̇_d` (`qd`) \[rad/s\] and acceleration `q̈_d` (`qdd`) \[rad/s²\] of joints 1..7
//! (array index 0..6). Every derivative is analytic (no finite differences), so `q̇_d` and
//! `q̈_d` can feed a controller's feed-forward and score an estimator.
//!
//! # Kinds
//! - [`Hold`]: a constant posture.
//! - [`MultiSine`]: band-limited excitation, per joint a sum of a few seeded sines around a
//!   home posture, scaled analytically (`Σ A ω^k` bounds, including the ramp-in window) to stay
//!   inside [`kinematics::JointLimits`] with a margin; smooth start with `q̇_d(0) = q̈_d(0) = 0`.
//! - [`MinimumJerk`]: rest-to-rest quintic moves through waypoints with given durations.
//! - [`Calibration`]: the paper's calibration excitation (Section III.C, after eq. 6): one joint
//!   at a time, joints 1..7 in order, each a sine with periods of stagnation while the others are
//!   held at home; [`Trajectory::calibration_schedule`] says which joint moves when.
//!
//! Build one from a serialisable [`TrajectoryConfig`] with [`Trajectory::new`] (which validates
//! it), then call [`Trajectory::sample`]. Sampling allocates nothing.
//!
//! ```
//! use trajectory::{Trajectory, TrajectoryConfig, MultiSineConfig};
//! let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();
//! let r = traj.sample(0.0).unwrap();
//! assert_eq!(r.qd, [0.0; 7]);
//! assert_eq!(r.q, trajectory::HOME);
//! ```
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod calibration;
mod min_jerk;
mod multisine;
mod profile;

use serde::{Deserialize, Serialize};

pub use calibration::{Calibration, CalibrationConfig, CalibrationWindow};
pub use kinematics::JointLimits;
pub use min_jerk::{MinimumJerk, MinimumJerkConfig, Waypoint};
pub use multisine::{MultiSine, MultiSineConfig};

/// Number of joints.
pub const N: usize = 7;

/// Home posture of the Table I arm \[rad\]: elbow (q4) and wrist (q6) bent, shoulder (q2)
/// raised, so that no two joint axes align (the LWR-type arm is singular at q2 = 0, q4 = 0 or
/// q6 = 0). Every default trajectory starts and rests here; the plant's default initial
/// posture is the same.
pub const HOME: [f64; N] = [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0];

/// Largest excursion from [`HOME`] the default trajectories use \[rad\]: keeps q2, q4 and q6 at
/// least 0.15 rad from their singular value 0 (with the default 0.8 margin: 0.24 rad).
pub const HOME_EXCURSION: [f64; N] = [1.2, 0.45, 1.2, 0.7, 1.2, 0.6, 1.2];

/// Desired joint motion at one instant.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// `q_d` \[rad\].
    pub q: [f64; N],
    /// `q̇_d` \[rad/s\].
    pub qd: [f64; N],
    /// `q̈_d` \[rad/s²\].
    pub qdd: [f64; N],
}

impl Reference {
    /// At rest at posture `q`.
    pub const fn at_rest(q: [f64; N]) -> Self {
        Self {
            q,
            qd: [0.0; N],
            qdd: [0.0; N],
        }
    }
}

/// Errors building or sampling a trajectory. Every variant names the offending item.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum TrajectoryError {
    /// A configuration value is out of its domain.
    #[error("invalid trajectory parameter `{parameter}` = {value}: {reason}")]
    InvalidParameter {
        /// Path of the parameter, e.g. `multi_sine.f_max_hz` or `waypoints[2].duration`.
        parameter: String,
        /// The offending value.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The motion as configured would exceed a joint limit.
    #[error(
        "joint {joint} (1-based) would exceed its {limit} limit: needs {needed}, limit {allowed}"
    )]
    ExceedsLimit {
        /// 1-based joint number.
        joint: usize,
        /// Which limit: "position", "velocity", "acceleration" or "jerk".
        limit: &'static str,
        /// Peak value the motion reaches (bound).
        needed: f64,
        /// The limit (times the margin where one applies).
        allowed: f64,
    },
    /// `sample` was called with a NaN or infinite time.
    #[error("sample time {0} is not finite")]
    NonFiniteTime(f64),
}

/// A constant posture.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Hold {
    /// The posture \[rad\].
    pub q: [f64; N],
}

impl Default for Hold {
    fn default() -> Self {
        Self { q: HOME }
    }
}

/// Serialisable description of a trajectory (the FMU's parameters map onto it).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrajectoryConfig {
    /// A constant posture.
    Hold(Hold),
    /// Band-limited multi-sine excitation.
    MultiSine(MultiSineConfig),
    /// Minimum-jerk moves through waypoints.
    MinimumJerk(MinimumJerkConfig),
    /// The one-joint-at-a-time calibration sequence.
    Calibration(CalibrationConfig),
}

impl Default for TrajectoryConfig {
    fn default() -> Self {
        Self::MultiSine(MultiSineConfig::default())
    }
}

/// A validated trajectory, ready to sample. `Clone + Serialize + Deserialize` so an FMU can
/// save and restore it by value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Trajectory {
    /// A constant posture.
    Hold(Hold),
    /// Band-limited multi-sine excitation.
    MultiSine(MultiSine),
    /// Minimum-jerk moves through waypoints.
    MinimumJerk(MinimumJerk),
    /// The one-joint-at-a-time calibration sequence.
    Calibration(Calibration),
}

impl Trajectory {
    /// Validates `config` and precomputes what sampling needs (amplitudes, segment times).
    ///
    /// # Errors
    /// [`TrajectoryError::InvalidParameter`] for a value out of its domain (non-finite posture,
    /// non-positive duration, empty frequency band …) and [`TrajectoryError::ExceedsLimit`] for a
    /// minimum-jerk or calibration motion that would leave the joint limits.
    pub fn new(config: TrajectoryConfig) -> Result<Self, TrajectoryError> {
        Ok(match config {
            TrajectoryConfig::Hold(h) => {
                check_posture("hold.q", &h.q)?;
                Self::Hold(h)
            }
            TrajectoryConfig::MultiSine(c) => Self::MultiSine(MultiSine::new(c)?),
            TrajectoryConfig::MinimumJerk(c) => Self::MinimumJerk(MinimumJerk::new(c)?),
            TrajectoryConfig::Calibration(c) => Self::Calibration(Calibration::new(c)?),
        })
    }

    /// `q_d, q̇_d, q̈_d` at time `t` \[s\]. Before the start every kind rests at its initial
    /// posture; after its end a finite trajectory rests at its final posture.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFiniteTime`] if `t` is NaN or infinite.
    pub fn sample(&self, t: f64) -> Result<Reference, TrajectoryError> {
        if !t.is_finite() {
            return Err(TrajectoryError::NonFiniteTime(t));
        }
        Ok(match self {
            Self::Hold(h) => Reference::at_rest(h.q),
            Self::MultiSine(m) => m.sample(t),
            Self::MinimumJerk(m) => m.sample(t),
            Self::Calibration(c) => c.sample(t),
        })
    }

    /// Time after which the reference stays constant, or `None` if it never does.
    pub fn duration(&self) -> Option<f64> {
        match self {
            Self::Hold(_) => Some(0.0),
            Self::MultiSine(_) => None,
            Self::MinimumJerk(m) => Some(m.end_time()),
            Self::Calibration(c) => Some(c.end_time()),
        }
    }

    /// For the calibration sequence, which joint is excited in which time window; `None` for the
    /// other kinds.
    pub fn calibration_schedule(&self) -> Option<&[CalibrationWindow; N]> {
        match self {
            Self::Calibration(c) => Some(c.schedule()),
            _ => None,
        }
    }
}

/// Rejects a posture with a non-finite entry.
pub(crate) fn check_posture(name: &str, q: &[f64; N]) -> Result<(), TrajectoryError> {
    for (j, &v) in q.iter().enumerate() {
        if !v.is_finite() {
            return Err(TrajectoryError::InvalidParameter {
                parameter: format!("{name}[{j}]"),
                value: v,
                reason: "must be finite",
            });
        }
    }
    Ok(())
}

/// Rejects a value that is not finite and strictly positive.
pub(crate) fn check_positive(name: &str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(TrajectoryError::InvalidParameter {
            parameter: name.to_owned(),
            value: v,
            reason: "must be finite and > 0",
        })
    }
}

/// Checks a limit set is usable: finite, `q_min < q_max`, positive rates.
pub(crate) fn check_limits(limits: &JointLimits) -> Result<(), TrajectoryError> {
    for j in 0..N {
        let (lo, hi) = (limits.q_min[j], limits.q_max[j]);
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(TrajectoryError::InvalidParameter {
                parameter: format!("limits.q_max[{j}]"),
                value: hi,
                reason: "position limits must be finite with q_min < q_max",
            });
        }
        check_positive(&format!("limits.qd_max[{j}]"), limits.qd_max[j])?;
        check_positive(&format!("limits.qdd_max[{j}]"), limits.qdd_max[j])?;
        check_positive(&format!("limits.qddd_max[{j}]"), limits.qddd_max[j])?;
    }
    Ok(())
}

/// Default limits: the Table I arm's.
pub(crate) fn default_limits() -> JointLimits {
    kinematics::RobotPreset::TableOne.joint_limits()
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::{N, Reference, Trajectory};

    /// Checks `qd`, `qdd` against central differences of `q`, `qd` on a grid of `times`.
    /// Tolerance `tol·(1 + |value|)`.
    pub(crate) fn check_derivatives(traj: &Trajectory, times: impl Iterator<Item = f64>, tol: f64) {
        let h = 1e-5;
        for t in times {
            let lo: Reference = traj.sample(t - h).unwrap();
            let mid = traj.sample(t).unwrap();
            let hi = traj.sample(t + h).unwrap();
            for j in 0..N {
                let v = (hi.q[j] - lo.q[j]) / (2.0 * h);
                let a = (hi.qd[j] - lo.qd[j]) / (2.0 * h);
                assert!(
                    (v - mid.qd[j]).abs() < tol * (1.0 + mid.qd[j].abs()),
                    "t={t} joint {j}: fd velocity {v} vs analytic {}",
                    mid.qd[j]
                );
                assert!(
                    (a - mid.qdd[j]).abs() < tol * (1.0 + mid.qdd[j].abs()),
                    "t={t} joint {j}: fd acceleration {a} vs analytic {}",
                    mid.qdd[j]
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hold_is_constant_and_rejects_nan() {
        let t = Trajectory::new(TrajectoryConfig::Hold(Hold::default())).unwrap();
        assert_eq!(t.sample(3.0).unwrap(), Reference::at_rest(HOME));
        assert!(matches!(
            t.sample(f64::NAN),
            Err(TrajectoryError::NonFiniteTime(_))
        ));
        let mut bad = Hold::default();
        bad.q[4] = f64::INFINITY;
        let e = Trajectory::new(TrajectoryConfig::Hold(bad)).unwrap_err();
        assert!(e.to_string().contains("hold.q[4]"), "{e}");
    }

    #[test]
    fn home_keeps_away_from_singularities() {
        // The LWR-type arm is singular where q2, q4 or q6 is 0 (two axes align).
        for j in [1, 3, 5] {
            assert!(
                HOME[j].abs() - HOME_EXCURSION[j] >= 0.15 - 1e-12,
                "joint {}",
                j + 1
            );
        }
        let l = default_limits();
        for j in 0..N {
            assert!(HOME[j] - HOME_EXCURSION[j] > l.q_min[j]);
            assert!(HOME[j] + HOME_EXCURSION[j] < l.q_max[j]);
        }
    }

    #[test]
    fn config_round_trips_through_json() {
        for c in [
            TrajectoryConfig::Hold(Hold::default()),
            TrajectoryConfig::MultiSine(MultiSineConfig::default()),
            TrajectoryConfig::MinimumJerk(MinimumJerkConfig::default()),
            TrajectoryConfig::Calibration(CalibrationConfig::default()),
        ] {
            let s = serde_json::to_string(&c).unwrap();
            let back: TrajectoryConfig = serde_json::from_str(&s).unwrap();
            assert_eq!(back, c);
            let t = Trajectory::new(c).unwrap();
            // The FMU saves state with postcard (not self-describing): must round-trip exactly.
            let bytes = postcard::to_allocvec(&t).unwrap();
            let exact: Trajectory = postcard::from_bytes(&bytes).unwrap();
            assert_eq!(exact, t);
            let s = serde_json::to_string(&t).unwrap();
            let back: Trajectory = serde_json::from_str(&s).unwrap();
            let (a, b) = (back.sample(1.234).unwrap(), t.sample(1.234).unwrap());
            for j in 0..N {
                assert!((a.q[j] - b.q[j]).abs() < 1e-12 && (a.qdd[j] - b.qdd[j]).abs() < 1e-10);
            }
        }
    }
}
