//! Reference joint motions for a serial arm of n joints (1 ≤ n ≤ 12), with analytic
//! derivatives (pure Rust, no FMI).
//!
//! # Notation
//! A trajectory gives, at time `t` \[s\], the desired link-side joint position `q_d` \[rad\],
//! velocity `q̇_d` (`qd`) \[rad/s\] and acceleration `q̈_d` (`qdd`) \[rad/s²\] of joints 1..n
//! (array index 0..n−1). Every derivative is analytic (no finite differences), so `q̇_d` and
//! `q̈_d` can feed a controller's feed-forward and score an estimator.
//!
//! # Kinds
//! - [`Hold`]: a constant posture.
//! - [`MultiSine`]: band-limited excitation, per joint a sum of a few seeded sines around a
//!   home posture, scaled analytically (`Σ A ω^k` bounds, including the ramp-in window) to stay
//!   inside the [`JointLimits`] with a margin; smooth start with `q̇_d(0) = q̈_d(0) = 0`.
//! - [`MinimumJerk`]: rest-to-rest quintic moves through waypoints with given durations.
//! - [`Calibration`]: the paper's calibration excitation (Section III.C, after eq. 6): one joint
//!   at a time, joints 1..n in order, each a sine with periods of stagnation while the others are
//!   held at home; [`Trajectory::calibration_schedule`] says which joint moves when.
//!
//! # The robot
//! A trajectory knows a robot only through its [`JointLimits`] and the postures of a
//! [`TrajectorySetup`] (home, excursion, calibration amplitudes, minimum-jerk waypoints). The
//! Table I arm's are [`TrajectorySetup::table_one`] (every configuration's `Default`); any other
//! robot's follow from its limits, [`TrajectorySetup::from_limits`] (the rules are written
//! there). The number of joints n is the length of the configuration's posture (`home`,
//! `start`, `q`); every other per-joint vector must have that length.
//!
//! Build a trajectory from a serialisable [`TrajectoryConfig`] with [`Trajectory::new`] (which
//! validates it), then call [`Trajectory::sample`] with a [`Reference`] of n joints made once:
//! sampling allocates nothing. ([`Trajectory::reference`] returns a new [`Reference`], for
//! one-off use.)
//!
//! ```
//! use trajectory::{MultiSineConfig, Reference, Trajectory, TrajectoryConfig};
//! let traj = Trajectory::new(TrajectoryConfig::MultiSine(MultiSineConfig::default())).unwrap();
//! let mut r = Reference::zeros(traj.n());
//! traj.sample(0.0, &mut r).unwrap();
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
mod setup;

use serde::{Deserialize, Serialize};

pub use calibration::{Calibration, CalibrationConfig, CalibrationWindow};
pub use min_jerk::{MinimumJerk, MinimumJerkConfig, Waypoint};
pub use multisine::{MAX_BAND_HZ, MAX_SINES, MultiSine, MultiSineConfig, Sine};
pub use setup::{
    DEFAULT_MARGIN, EXCURSION_FRACTION, HOME, HOME_EXCURSION, JointLimits,
    TABLE_ONE_CALIBRATION_AMPLITUDE, TrajectorySetup, UNBOUNDED_HALF_RANGE,
};

/// Largest number of joints accepted.
pub const MAX_JOINTS: usize = 12;

/// Desired joint motion at one instant, n joints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// `q_d` \[rad\].
    pub q: Vec<f64>,
    /// `q̇_d` \[rad/s\].
    pub qd: Vec<f64>,
    /// `q̈_d` \[rad/s²\].
    pub qdd: Vec<f64>,
}

impl Reference {
    /// `n` joints at rest at 0 (a buffer for [`Trajectory::sample`]).
    pub fn zeros(n: usize) -> Self {
        Self {
            q: vec![0.0; n],
            qd: vec![0.0; n],
            qdd: vec![0.0; n],
        }
    }

    /// At rest at posture `q`.
    pub fn at_rest(q: &[f64]) -> Self {
        Self {
            q: q.to_vec(),
            qd: vec![0.0; q.len()],
            qdd: vec![0.0; q.len()],
        }
    }

    /// Number of joints (the length of `q`).
    pub fn n(&self) -> usize {
        self.q.len()
    }

    /// Sets `self` to rest at `q` (same length), in place.
    pub(crate) fn rest_at(&mut self, q: &[f64]) {
        self.q.copy_from_slice(q);
        self.qd.fill(0.0);
        self.qdd.fill(0.0);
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
    /// A per-joint vector does not have one entry per joint.
    #[error(
        "trajectory parameter `{parameter}` has {len} entries, expected {expected} (one per joint)"
    )]
    WrongLength {
        /// Path of the vector, e.g. `calibration.amplitude` or `multi_sine.limits.qd_max`.
        parameter: String,
        /// Its length.
        len: usize,
        /// The number of joints.
        expected: usize,
    },
    /// The posture that sets the number of joints has none or more than [`MAX_JOINTS`].
    #[error(
        "trajectory parameter `{parameter}` has {len} entries: the number of joints must be 1..={}",
        MAX_JOINTS
    )]
    JointCount {
        /// Path of the posture, e.g. `multi_sine.home`.
        parameter: String,
        /// Its length.
        len: usize,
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
    /// The posture \[rad\] (n joints).
    pub q: Vec<f64>,
}

impl Hold {
    /// Rest at the setup's home.
    pub fn for_setup(setup: &TrajectorySetup) -> Self {
        Self {
            q: setup.home.clone(),
        }
    }
}

impl Default for Hold {
    /// Rest at [`HOME`] (the Table I arm).
    fn default() -> Self {
        Self::for_setup(&TrajectorySetup::table_one())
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
    /// [`TrajectoryError::JointCount`] for a posture of no or more than 12 joints,
    /// [`TrajectoryError::WrongLength`] for a per-joint vector of another length,
    /// [`TrajectoryError::InvalidParameter`] for a value out of its domain (non-finite posture,
    /// non-positive duration, empty frequency band …) and [`TrajectoryError::ExceedsLimit`] for a
    /// minimum-jerk or calibration motion that would leave the joint limits.
    pub fn new(config: TrajectoryConfig) -> Result<Self, TrajectoryError> {
        Ok(match config {
            TrajectoryConfig::Hold(h) => {
                let n = joint_count("hold.q", h.q.len())?;
                check_posture("hold.q", &h.q, n)?;
                Self::Hold(h)
            }
            TrajectoryConfig::MultiSine(c) => Self::MultiSine(MultiSine::new(c)?),
            TrajectoryConfig::MinimumJerk(c) => Self::MinimumJerk(MinimumJerk::new(c)?),
            TrajectoryConfig::Calibration(c) => Self::Calibration(Calibration::new(c)?),
        })
    }

    /// Number of joints n.
    pub fn n(&self) -> usize {
        match self {
            Self::Hold(h) => h.q.len(),
            Self::MultiSine(m) => m.home().len(),
            Self::MinimumJerk(m) => m.start().len(),
            Self::Calibration(c) => c.schedule().len(),
        }
    }

    /// Writes `q_d, q̇_d, q̈_d` at time `t` \[s\] into `out` (n joints), allocating nothing.
    /// Before the start every kind rests at its initial posture; after its end a finite
    /// trajectory rests at its final posture.
    ///
    /// # Errors
    /// [`TrajectoryError::NonFiniteTime`] if `t` is NaN or infinite,
    /// [`TrajectoryError::WrongLength`] if `out` is not of n joints (`out` is left unchanged).
    pub fn sample(&self, t: f64, out: &mut Reference) -> Result<(), TrajectoryError> {
        if !t.is_finite() {
            return Err(TrajectoryError::NonFiniteTime(t));
        }
        let n = self.n();
        for (name, v) in [
            ("reference.q", &out.q),
            ("reference.qd", &out.qd),
            ("reference.qdd", &out.qdd),
        ] {
            if v.len() != n {
                return Err(TrajectoryError::WrongLength {
                    parameter: name.into(),
                    len: v.len(),
                    expected: n,
                });
            }
        }
        match self {
            Self::Hold(h) => out.rest_at(&h.q),
            Self::MultiSine(m) => m.sample(t, out),
            Self::MinimumJerk(m) => m.sample(t, out),
            Self::Calibration(c) => c.sample(t, out),
        }
        Ok(())
    }

    /// The reference at time `t` \[s\] in a new [`Reference`] (allocates; in a loop, use
    /// [`Trajectory::sample`] with one buffer).
    ///
    /// # Errors
    /// [`TrajectoryError::NonFiniteTime`] if `t` is NaN or infinite.
    pub fn reference(&self, t: f64) -> Result<Reference, TrajectoryError> {
        let mut r = Reference::zeros(self.n());
        self.sample(t, &mut r)?;
        Ok(r)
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

    /// For the calibration sequence, which joint is excited in which time window (n windows,
    /// joints in order); `None` for the other kinds.
    pub fn calibration_schedule(&self) -> Option<&[CalibrationWindow]> {
        match self {
            Self::Calibration(c) => Some(c.schedule()),
            _ => None,
        }
    }
}

/// The number of joints a posture of `len` entries sets: `len` if in 1..=[`MAX_JOINTS`].
pub(crate) fn joint_count(name: &str, len: usize) -> Result<usize, TrajectoryError> {
    if (1..=MAX_JOINTS).contains(&len) {
        Ok(len)
    } else {
        Err(TrajectoryError::JointCount {
            parameter: name.to_owned(),
            len,
        })
    }
}

/// Rejects a per-joint vector whose length is not `n`.
pub(crate) fn check_length(name: &str, len: usize, n: usize) -> Result<(), TrajectoryError> {
    if len == n {
        Ok(())
    } else {
        Err(TrajectoryError::WrongLength {
            parameter: name.to_owned(),
            len,
            expected: n,
        })
    }
}

/// Rejects a posture that is not of `n` joints or has a non-finite entry.
pub(crate) fn check_posture(name: &str, q: &[f64], n: usize) -> Result<(), TrajectoryError> {
    check_length(name, q.len(), n)?;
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

/// Rejects a value that is not finite.
pub(crate) fn check_finite(name: &str, v: f64) -> Result<(), TrajectoryError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(TrajectoryError::InvalidParameter {
            parameter: name.to_owned(),
            value: v,
            reason: "must be finite",
        })
    }
}

#[cfg(test)]
pub(crate) mod test_util {
    use super::Trajectory;

    /// Checks `qd`, `qdd` against central differences of `q`, `qd` on a grid of `times`.
    /// Tolerance `tol·(1 + |value|)`.
    pub(crate) fn check_derivatives(traj: &Trajectory, times: impl Iterator<Item = f64>, tol: f64) {
        let h = 1e-5;
        for t in times {
            let lo = traj.reference(t - h).unwrap();
            let mid = traj.reference(t).unwrap();
            let hi = traj.reference(t + h).unwrap();
            for j in 0..traj.n() {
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
        assert_eq!(t.reference(3.0).unwrap(), Reference::at_rest(&HOME));
        let mut r = Reference::zeros(7);
        assert!(matches!(
            t.sample(f64::NAN, &mut r),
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
        let l = JointLimits::table_one();
        for j in 0..7 {
            assert!(HOME[j] - HOME_EXCURSION[j] > l.q_min[j]);
            assert!(HOME[j] + HOME_EXCURSION[j] < l.q_max[j]);
            assert!(TABLE_ONE_CALIBRATION_AMPLITUDE[j] <= HOME_EXCURSION[j]);
        }
        TrajectorySetup::table_one().check().unwrap();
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
            let (a, b) = (back.reference(1.234).unwrap(), t.reference(1.234).unwrap());
            for j in 0..7 {
                assert!((a.q[j] - b.q[j]).abs() < 1e-12 && (a.qdd[j] - b.qdd[j]).abs() < 1e-10);
            }
        }
    }

    /// The JSON of the seven-joint code (arrays of 7, the kinematics limits with their
    /// `tau_max`) still reads, into the same values as the Table I defaults.
    #[test]
    fn seven_joint_json_of_before_still_reads() {
        let limits = r#"{
            "q_min": [-2.9670597283903604, -2.0943951023931953, -2.9670597283903604,
                      -2.0943951023931953, -2.9670597283903604, -2.0943951023931953,
                      -2.9670597283903604],
            "q_max": [2.9670597283903604, 2.0943951023931953, 2.9670597283903604,
                      2.0943951023931953, 2.9670597283903604, 2.0943951023931953,
                      2.9670597283903604],
            "qd_max": [1.9198621771937625, 1.9198621771937625, 2.234021442552742,
                       2.234021442552742, 3.5604716740684323, 3.2114058236695664,
                       3.2114058236695664],
            "qdd_max": [10.0, 10.0, 10.0, 10.0, 15.0, 20.0, 20.0],
            "qddd_max": [5000.0, 5000.0, 5000.0, 5000.0, 7500.0, 10000.0, 10000.0],
            "tau_max": [176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0]
        }"#;
        let json = format!(
            r#"{{"multi_sine": {{"home": [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0], "seed": 1,
                "max_excursion": [1.2, 0.45, 1.2, 0.7, 1.2, 0.6, 1.2], "limits": {limits}}}}}"#
        );
        let c: TrajectoryConfig = serde_json::from_str(&json).unwrap();
        assert_eq!(c, TrajectoryConfig::MultiSine(MultiSineConfig::default()));
        let json = r#"{"calibration": {"home": [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0],
            "amplitude": [0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0], "cycles": 3}}"#;
        let TrajectoryConfig::Calibration(c) = serde_json::from_str(json).unwrap() else {
            panic!("a calibration");
        };
        assert_eq!(c.amplitude, [0.95, 0.45, 1.0, 0.7, 1.0, 0.6, 1.0]);
        assert_eq!(c.cycles, 3);
        assert_eq!(c.limits, JointLimits::table_one());
        Trajectory::new(TrajectoryConfig::Calibration(c)).unwrap();
        let json = r#"{"minimum_jerk": {"start": [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0],
            "waypoints": [{"q": [0.1, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0], "duration": 2.0}]}}"#;
        let c: TrajectoryConfig = serde_json::from_str(json).unwrap();
        assert_eq!(Trajectory::new(c).unwrap().duration(), Some(2.0));
    }

    /// Every per-joint vector must have one entry per joint, the error naming it; the joint
    /// count is 1..=12.
    #[test]
    fn wrong_lengths_are_named() {
        let mut c = CalibrationConfig::default();
        c.amplitude.pop();
        let e = Trajectory::new(TrajectoryConfig::Calibration(c)).unwrap_err();
        assert_eq!(
            e.to_string(),
            "trajectory parameter `calibration.amplitude` has 6 entries, expected 7 (one per joint)"
        );
        let mut c = MultiSineConfig::default();
        c.limits.qdd_max.push(1.0);
        let e = Trajectory::new(TrajectoryConfig::MultiSine(c)).unwrap_err();
        assert!(
            matches!(&e, TrajectoryError::WrongLength { parameter, len: 8, expected: 7 }
                if parameter == "multi_sine.limits.qdd_max"),
            "{e}"
        );
        let mut c = MultiSineConfig::default();
        c.max_excursion.truncate(3);
        let e = Trajectory::new(TrajectoryConfig::MultiSine(c)).unwrap_err();
        assert!(
            e.to_string().contains("`multi_sine.max_excursion` has 3"),
            "{e}"
        );
        let mut c = MinimumJerkConfig::default();
        c.waypoints[2].q.push(0.0);
        let e = Trajectory::new(TrajectoryConfig::MinimumJerk(c)).unwrap_err();
        assert!(
            e.to_string()
                .contains("`minimum_jerk.waypoints[2].q` has 8"),
            "{e}"
        );
        for len in [0, 13] {
            let e =
                Trajectory::new(TrajectoryConfig::Hold(Hold { q: vec![0.0; len] })).unwrap_err();
            assert_eq!(
                e,
                TrajectoryError::JointCount {
                    parameter: "hold.q".into(),
                    len
                }
            );
        }
        let e = Trajectory::new(TrajectoryConfig::Hold(Hold { q: vec![0.0; 12] })).unwrap();
        assert_eq!(e.n(), 12);
    }

    #[test]
    fn a_buffer_of_another_size_is_refused_untouched() {
        let t = Trajectory::new(TrajectoryConfig::default()).unwrap();
        let mut r = Reference::zeros(6);
        let e = t.sample(1.0, &mut r).unwrap_err();
        assert!(
            e.to_string()
                .contains("`reference.q` has 6 entries, expected 7"),
            "{e}"
        );
        assert_eq!(r, Reference::zeros(6));
        let mut r = Reference::zeros(7);
        r.qdd.pop();
        let e = t.sample(1.0, &mut r).unwrap_err();
        assert!(e.to_string().contains("`reference.qdd` has 6"), "{e}");
    }

    /// A joint without position limits: ±infinity in memory, `null` in JSON, exact through
    /// postcard.
    #[test]
    fn unbounded_joints_round_trip() {
        let mut l = JointLimits::table_one();
        l.q_min[2] = f64::NEG_INFINITY;
        l.q_max[2] = f64::INFINITY;
        l.q_max[5] = f64::INFINITY;
        l.qddd_max = None;
        l.check("limits", 7).unwrap();
        let s = serde_json::to_string(&l).unwrap();
        assert_eq!(s.matches("null").count(), 4, "{s}"); // three bounds and the jerk limit
        let back: JointLimits = serde_json::from_str(&s).unwrap();
        assert_eq!(back, l);
        let bytes = postcard::to_allocvec(&l).unwrap();
        assert_eq!(postcard::from_bytes::<JointLimits>(&bytes).unwrap(), l);
        // Without `qddd_max` at all: no jerk limit.
        let s = s.replace(r#","qddd_max":null"#, "");
        assert!(!s.contains("qddd"), "{s}");
        assert_eq!(serde_json::from_str::<JointLimits>(&s).unwrap(), l);
        // An inverted or NaN range is refused, naming the joint.
        for (lo, hi) in [(1.0, -1.0), (f64::NAN, 1.0), (f64::INFINITY, f64::INFINITY)] {
            let mut bad = l.clone();
            bad.q_min[4] = lo;
            bad.q_max[4] = hi;
            let e = bad.check("limits", 7).unwrap_err();
            assert!(e.to_string().contains("limits.q_max[4]"), "{e}");
        }
    }
}
