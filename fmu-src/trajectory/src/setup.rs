//! What a robot gives its trajectories: the joint limits ([`JointLimits`]) and the postures the
//! default motions use ([`TrajectorySetup`]: home, excursion, calibration amplitudes, the
//! minimum-jerk waypoints). The Table I arm's are written out ([`TrajectorySetup::table_one`]);
//! any other robot's follow from its limits by the rules of [`TrajectorySetup::from_limits`].

use std::f64::consts::{FRAC_PI_2, PI};

use serde::{Deserialize, Serialize};

use crate::calibration::DEFAULT_QUARTER_MOVE_DURATION;
use crate::profile::{S1_MAX, S2_MAX, S3_MAX};
use crate::{TrajectoryError, Waypoint, check_length, check_positive, check_posture, joint_count};

/// Home posture of the Table I arm \[rad\]: elbow (q4) and wrist (q6) bent, shoulder (q2)
/// raised, so that no two joint axes align (the LWR-type arm is singular at q2 = 0, q4 = 0 or
/// q6 = 0). Every default trajectory of this arm starts and rests here; the plant's default
/// initial posture is the same. ([`TrajectorySetup::table_one`]`.home`.)
pub const HOME: [f64; 7] = [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0];

/// Largest excursion from [`HOME`] the Table I arm's default trajectories use \[rad\]: keeps
/// q2, q4 and q6 at least 0.15 rad from their singular value 0 (with the default 0.8 margin:
/// 0.24 rad). ([`TrajectorySetup::table_one`]`.excursion`.)
pub const HOME_EXCURSION: [f64; 7] = [1.2, 0.45, 1.2, 0.7, 1.2, 0.6, 1.2];

/// Default calibration amplitudes of the Table I arm \[rad\] (the JointTrajectory FMU's
/// `calibration.amplitude[i]` start values): inside [`HOME_EXCURSION`] for every joint.
pub const TABLE_ONE_CALIBRATION_AMPLITUDE: [f64; 7] = [1.0, 0.4, 1.0, 0.6, 1.0, 0.5, 1.0];

/// The default rules: the excursion of a joint is this fraction of the half of its (nominal)
/// position range.
pub const EXCURSION_FRACTION: f64 = 0.4;

/// The default rules: the nominal position range of a joint without a position limit (a
/// continuous joint) is `[−π, π]`; one with a single bound, `2π` on the free side of it.
pub const UNBOUNDED_HALF_RANGE: f64 = PI;

/// The default rules: the calibration amplitude and the minimum-jerk moves use this fraction
/// of what the limits allow (the multi-sine's default margin is the same 0.8).
pub const DEFAULT_MARGIN: f64 = 0.8;

/// The default rules: the shortest minimum-jerk move \[s\], and the dwell between the two
/// moves out \[s\].
const SHORTEST_MOVE: f64 = 2.0;
const DWELL: f64 = 1.0;

/// Per-joint limits of the motion, joints 1..n (index 0..n−1). Every vector has one entry per
/// joint.
///
/// A joint without a position limit (a continuous joint) has `q_min = −∞`, `q_max = +∞`
/// (either side may be unbounded alone); in JSON an unbounded side is `null`. The JSON of
/// today's seven-joint limits (`{"q_min": [7 numbers], …, "tau_max": [...]}`) is accepted:
/// `tau_max` is not used by a trajectory and is ignored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower position limit \[rad\]; −∞ (JSON `null`): none.
    #[serde(with = "lower_bound")]
    pub q_min: Vec<f64>,
    /// Upper position limit \[rad\]; +∞ (JSON `null`): none.
    #[serde(with = "upper_bound")]
    pub q_max: Vec<f64>,
    /// Velocity limit, symmetric \[rad/s\].
    pub qd_max: Vec<f64>,
    /// Acceleration limit, symmetric \[rad/s²\].
    pub qdd_max: Vec<f64>,
    /// Jerk limit, symmetric \[rad/s³\]; `None` (or absent in JSON): no jerk limit.
    #[serde(default)]
    pub qddd_max: Option<Vec<f64>>,
}

impl JointLimits {
    /// The Table I arm's limits, LWR4+-like (the figures of
    /// `kinematics::presets::joint_limits_table_one`, bit for bit; the JointTrajectory FMU's
    /// tests check they agree): position ±170° (J1, J3, J5, J7) / ±120° (J2, J4, J6), velocity
    /// 110, 110, 128, 128, 204, 184, 184 °/s, acceleration 10, 10, 10, 10, 15, 20, 20 rad/s²,
    /// jerk 5000, 5000, 5000, 5000, 7500, 10000, 10000 rad/s³.
    pub fn table_one() -> Self {
        let deg = PI / 180.0;
        let q_max = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0].map(|v| v * deg);
        Self {
            q_min: q_max.map(|v| -v).to_vec(),
            q_max: q_max.to_vec(),
            qd_max: [110.0, 110.0, 128.0, 128.0, 204.0, 184.0, 184.0]
                .map(|v| v * deg)
                .to_vec(),
            qdd_max: vec![10.0, 10.0, 10.0, 10.0, 15.0, 20.0, 20.0],
            qddd_max: Some(vec![
                5000.0, 5000.0, 5000.0, 5000.0, 7500.0, 10000.0, 10000.0,
            ]),
        }
    }

    /// Number of joints (the length of `qd_max`; [`JointLimits::check`] checks the others).
    pub fn n(&self) -> usize {
        self.qd_max.len()
    }

    /// Whether joint `j` (0-based) has a lower and an upper position limit.
    ///
    /// # Panics
    /// If `j >= n`.
    pub fn is_bounded(&self, j: usize) -> bool {
        self.q_min[j].is_finite() && self.q_max[j].is_finite()
    }

    /// Distance from `q` to the nearer position limit of joint `j` (0-based) \[rad\]; +∞ for a
    /// joint without position limits.
    ///
    /// # Panics
    /// If `j >= n`.
    pub fn room(&self, j: usize, q: f64) -> f64 {
        (self.q_max[j] - q).min(q - self.q_min[j])
    }

    /// The nominal position range of joint `j` (0-based) the default rules use: its limits if
    /// it has both, `[−π, π]` if it has none, `2π` on the free side of a single bound.
    ///
    /// # Panics
    /// If `j >= n`.
    pub fn nominal_range(&self, j: usize) -> (f64, f64) {
        let (lo, hi) = (self.q_min[j], self.q_max[j]);
        match (lo.is_finite(), hi.is_finite()) {
            (true, true) => (lo, hi),
            (true, false) => (lo, lo + 2.0 * UNBOUNDED_HALF_RANGE),
            (false, true) => (hi - 2.0 * UNBOUNDED_HALF_RANGE, hi),
            (false, false) => (-UNBOUNDED_HALF_RANGE, UNBOUNDED_HALF_RANGE),
        }
    }

    /// Checks the limits are usable for `n` joints: every vector of length `n`, `q_min < q_max`
    /// (±∞ for a missing side, never NaN), finite positive rates. `name` is the path of the
    /// limits in messages (e.g. `multi_sine.limits`).
    ///
    /// # Errors
    /// [`TrajectoryError::WrongLength`] naming the vector, or
    /// [`TrajectoryError::InvalidParameter`] naming the entry.
    pub fn check(&self, name: &str, n: usize) -> Result<(), TrajectoryError> {
        check_length(&format!("{name}.q_min"), self.q_min.len(), n)?;
        check_length(&format!("{name}.q_max"), self.q_max.len(), n)?;
        check_length(&format!("{name}.qd_max"), self.qd_max.len(), n)?;
        check_length(&format!("{name}.qdd_max"), self.qdd_max.len(), n)?;
        if let Some(jerk) = &self.qddd_max {
            check_length(&format!("{name}.qddd_max"), jerk.len(), n)?;
        }
        for j in 0..n {
            let (lo, hi) = (self.q_min[j], self.q_max[j]);
            // NaN fails `lo < hi`; −∞ < +∞ is a joint without position limits.
            if !(lo < hi && lo < f64::INFINITY && hi > f64::NEG_INFINITY) {
                return Err(TrajectoryError::InvalidParameter {
                    parameter: format!("{name}.q_max[{j}]"),
                    value: hi,
                    reason: "position limits must satisfy q_min < q_max (a missing side: ±infinity, JSON null)",
                });
            }
            check_positive(&format!("{name}.qd_max[{j}]"), self.qd_max[j])?;
            check_positive(&format!("{name}.qdd_max[{j}]"), self.qdd_max[j])?;
            if let Some(jerk) = &self.qddd_max {
                check_positive(&format!("{name}.qddd_max[{j}]"), jerk[j])?;
            }
        }
        Ok(())
    }

    /// The jerk limit of joint `j` (0-based), +∞ without one.
    pub(crate) fn jerk(&self, j: usize) -> f64 {
        self.qddd_max.as_ref().map_or(f64::INFINITY, |v| v[j])
    }
}

/// `q_min`: −∞ ↔ `null` (JSON has no infinities).
mod lower_bound {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        super::finite_or_none(v).serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v = Vec::<Option<f64>>::deserialize(d)?;
        Ok(v.into_iter()
            .map(|x| x.unwrap_or(f64::NEG_INFINITY))
            .collect())
    }
}

/// `q_max`: +∞ ↔ `null`.
mod upper_bound {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub(super) fn serialize<S: Serializer>(v: &[f64], s: S) -> Result<S::Ok, S::Error> {
        super::finite_or_none(v).serialize(s)
    }

    pub(super) fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
        let v = Vec::<Option<f64>>::deserialize(d)?;
        Ok(v.into_iter().map(|x| x.unwrap_or(f64::INFINITY)).collect())
    }
}

fn finite_or_none(v: &[f64]) -> Vec<Option<f64>> {
    v.iter().map(|&x| (!x.is_infinite()).then_some(x)).collect()
}

/// What a robot gives its trajectories: limits, home posture and excursion per joint, and the
/// defaults of the calibration sequence and of the minimum-jerk moves. The generators' default
/// configurations come from it ([`crate::MultiSineConfig::for_setup`],
/// [`crate::MinimumJerkConfig::for_setup`], [`crate::CalibrationConfig::for_setup`],
/// [`crate::Hold::for_setup`]); their `Default` is the Table I arm's
/// ([`TrajectorySetup::table_one`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySetup {
    /// The joint limits every default motion respects.
    pub limits: JointLimits,
    /// Rest posture: the centre of the multi-sine and of the calibration sines, start and end of
    /// the minimum-jerk moves \[rad\].
    pub home: Vec<f64>,
    /// Largest excursion from `home` per joint the default motions use \[rad\] (on top of the
    /// position limits: a keep-out from singular postures, which the limits do not know).
    pub excursion: Vec<f64>,
    /// Calibration sine amplitude per joint \[rad\].
    pub calibration_amplitude: Vec<f64>,
    /// The default minimum-jerk moves, from `home`.
    pub waypoints: Vec<Waypoint>,
}

impl TrajectorySetup {
    /// The Table I arm (7 joints): [`JointLimits::table_one`], [`HOME`], [`HOME_EXCURSION`],
    /// [`TABLE_ONE_CALIBRATION_AMPLITUDE`], and four moves from [`HOME`]: a 2 s move of the
    /// shoulder and elbow, a 1 s dwell, a 1.5 s wrist move and 2.5 s back home. Its default
    /// trajectories are bit for bit those of the seven-joint code before it.
    pub fn table_one() -> Self {
        let mut a = HOME;
        a[0] += 0.5;
        a[1] += 0.3;
        a[3] += 0.4;
        let mut b = a;
        b[4] -= 0.6;
        b[5] += 0.4;
        b[6] += 0.8;
        let waypoints = [(a, 2.0), (a, 1.0), (b, 1.5), (HOME, 2.5)]
            .map(|(q, duration)| Waypoint {
                q: q.to_vec(),
                duration,
            })
            .to_vec();
        Self {
            limits: JointLimits::table_one(),
            home: HOME.to_vec(),
            excursion: HOME_EXCURSION.to_vec(),
            calibration_amplitude: TABLE_ONE_CALIBRATION_AMPLITUDE.to_vec(),
            waypoints,
        }
    }

    /// The default setup of any robot from its limits (n = `limits.n()`, 1..=12). With the
    /// nominal range `[lo, hi]` of joint j ([`JointLimits::nominal_range`]: its position limits,
    /// `[−π, π]` without them) and the peak phase rates of a calibration quarter move of
    /// `T_m = 2 s` (`p1 = (π/2)(15/8)/T_m`, `p2 = (π/2)(10/√3)/T_m²`, `p3 = (π/2)·60/T_m³`):
    ///
    /// - `home_j = (lo + hi)/2` (0 for a continuous joint);
    /// - `excursion_j = 0.4 · (hi − lo)/2` ([`EXCURSION_FRACTION`]);
    /// - `calibration_amplitude_j = 0.8 · min(excursion_j, q̇max_j/p1, q̈max_j/(p1² + p2),
    ///   q⃛max_j/(p1³ + 3 p1 p2 + p3))` ([`DEFAULT_MARGIN`]; the jerk term only with a jerk
    ///   limit);
    /// - waypoints: every joint to `home + excursion/2`, a 1 s dwell, to `home − excursion/2`,
    ///   back to `home`; each move takes the shortest time `T ≥ 2 s`, rounded up to 0.5 s, in
    ///   which every joint's peak velocity `(15/8)|Δ|/T`, acceleration `(10/√3)|Δ|/T²` and
    ///   jerk `60|Δ|/T³` stay within 0.8 of its limits.
    ///
    /// The multi-sine needs no rule of its own: [`crate::MultiSine::new`] scales each joint's
    /// amplitudes so that `|q − home|` stays within `margin · min(excursion, room to the
    /// position limits)` and the velocity, acceleration (and jerk) bounds within `margin` of
    /// the limits, for any band.
    ///
    /// # Errors
    /// [`TrajectoryError`] naming the entry of `limits` that is unusable
    /// ([`JointLimits::check`]) or a joint count outside 1..=12.
    pub fn from_limits(limits: JointLimits) -> Result<Self, TrajectoryError> {
        let n = joint_count("limits.qd_max", limits.n())?;
        limits.check("limits", n)?;
        let mut home = Vec::with_capacity(n);
        let mut excursion = Vec::with_capacity(n);
        let mut calibration_amplitude = Vec::with_capacity(n);
        let tm = DEFAULT_QUARTER_MOVE_DURATION;
        let p1 = FRAC_PI_2 * S1_MAX / tm;
        let p2 = FRAC_PI_2 * S2_MAX / (tm * tm);
        let p3 = FRAC_PI_2 * S3_MAX / (tm * tm * tm);
        for j in 0..n {
            let (lo, hi) = limits.nominal_range(j);
            let e = EXCURSION_FRACTION * 0.5 * (hi - lo);
            home.push(0.5 * (lo + hi));
            excursion.push(e);
            let widest = e
                .min(limits.qd_max[j] / p1)
                .min(limits.qdd_max[j] / (p1 * p1 + p2))
                .min(limits.jerk(j) / (p1 * p1 * p1 + 3.0 * p1 * p2 + p3));
            calibration_amplitude.push(DEFAULT_MARGIN * widest);
        }
        let half: Vec<f64> = excursion.iter().map(|e| 0.5 * e).collect();
        let out: Vec<f64> = home.iter().zip(&half).map(|(h, d)| h + d).collect();
        let back: Vec<f64> = home.iter().zip(&half).map(|(h, d)| h - d).collect();
        let t_half = shortest_move(&limits, &half);
        let t_full = shortest_move(&limits, &excursion);
        let waypoints = vec![
            Waypoint {
                q: out.clone(),
                duration: t_half,
            },
            Waypoint {
                q: out,
                duration: DWELL,
            },
            Waypoint {
                q: back,
                duration: t_full,
            },
            Waypoint {
                q: home.clone(),
                duration: t_half,
            },
        ];
        let setup = Self {
            limits,
            home,
            excursion,
            calibration_amplitude,
            waypoints,
        };
        setup.check()?;
        Ok(setup)
    }

    /// Number of joints.
    pub fn n(&self) -> usize {
        self.home.len()
    }

    /// Checks the setup: 1..=12 joints, every per-joint vector of length n, usable limits, a
    /// finite home strictly inside the position limits, finite positive excursions and
    /// calibration amplitudes, waypoints of n finite entries. (Whether a motion fits the
    /// limits is checked when it is built, e.g. by [`crate::Calibration::new`].)
    ///
    /// # Errors
    /// [`TrajectoryError`] naming the field (`setup.home[2]`, `setup.excursion`, …).
    pub fn check(&self) -> Result<(), TrajectoryError> {
        let n = joint_count("setup.home", self.home.len())?;
        check_posture("setup.home", &self.home, n)?;
        self.limits.check("setup.limits", n)?;
        check_length("setup.excursion", self.excursion.len(), n)?;
        check_length(
            "setup.calibration_amplitude",
            self.calibration_amplitude.len(),
            n,
        )?;
        for j in 0..n {
            // home and the limits are checked: not NaN.
            if self.limits.room(j, self.home[j]) <= 0.0 {
                return Err(TrajectoryError::InvalidParameter {
                    parameter: format!("setup.home[{j}]"),
                    value: self.home[j],
                    reason: "must lie strictly inside the position limits",
                });
            }
            check_positive(&format!("setup.excursion[{j}]"), self.excursion[j])?;
            check_positive(
                &format!("setup.calibration_amplitude[{j}]"),
                self.calibration_amplitude[j],
            )?;
        }
        for (k, w) in self.waypoints.iter().enumerate() {
            check_posture(&format!("setup.waypoints[{k}].q"), &w.q, n)?;
            check_positive(&format!("setup.waypoints[{k}].duration"), w.duration)?;
        }
        Ok(())
    }
}

/// The shortest rest-to-rest minimum-jerk move of `delta[j]` per joint within
/// [`DEFAULT_MARGIN`] of the limits, at least [`SHORTEST_MOVE`], rounded up to 0.5 s.
fn shortest_move(limits: &JointLimits, delta: &[f64]) -> f64 {
    let mut t = SHORTEST_MOVE;
    for (j, &d) in delta.iter().enumerate() {
        let d = d.abs();
        let by_velocity = S1_MAX * d / (DEFAULT_MARGIN * limits.qd_max[j]);
        let by_acceleration = (S2_MAX * d / (DEFAULT_MARGIN * limits.qdd_max[j])).sqrt();
        let by_jerk = (S3_MAX * d / (DEFAULT_MARGIN * limits.jerk(j))).cbrt();
        t = t.max(by_velocity).max(by_acceleration).max(by_jerk);
    }
    (2.0 * t).ceil() / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{
        CalibrationConfig, Hold, MinimumJerkConfig, MultiSineConfig, Trajectory, TrajectoryConfig,
    };

    /// Joint 1 bounded and asymmetric, joint 2 continuous with a tight velocity limit, joint 3
    /// bounded below only with a tight acceleration limit; no jerk limits.
    fn three_joints() -> JointLimits {
        JointLimits {
            q_min: vec![-2.0, f64::NEG_INFINITY, 0.5],
            q_max: vec![1.0, f64::INFINITY, f64::INFINITY],
            qd_max: vec![2.0, 0.5, 3.0],
            qdd_max: vec![10.0, 10.0, 1.0],
            qddd_max: None,
        }
    }

    #[test]
    fn rules_from_limits() {
        let s = TrajectorySetup::from_limits(three_joints()).unwrap();
        assert_eq!(s.n(), 3);
        // home: the middle of the range; 0 without limits; π above a single lower bound.
        assert_eq!(s.home, [-0.5, 0.0, 0.5 + PI]);
        // excursion: 0.4 of the half range (π for the unbounded ones).
        assert!((s.excursion[0] - 0.6).abs() < 1e-15);
        assert!((s.excursion[1] - 0.4 * PI).abs() < 1e-15);
        assert!((s.excursion[2] - 0.4 * PI).abs() < 1e-15);
        // Calibration, T_m = 2 s: peak phase rate p1 = (π/2)(15/8)/2, p1² + p2 with
        // p2 = (π/2)(10/√3)/4. Joint 1 by its excursion, joint 2 by its velocity, joint 3 by
        // its acceleration limit; 0.8 of each.
        let p1 = FRAC_PI_2 * 1.875 / 2.0;
        let p2 = FRAC_PI_2 * (10.0 / 3.0_f64.sqrt()) / 4.0;
        let expected = [0.8 * 0.6, 0.8 * 0.5 / p1, 0.8 * 1.0 / (p1 * p1 + p2)];
        for (a, e) in s.calibration_amplitude.iter().zip(expected) {
            assert!((a - e).abs() < 1e-12, "{a} vs {e}");
        }
        // Moves of excursion/2 out and back: joint 2's velocity needs
        // (15/8)(0.2π)/(0.8·0.5) = 2.95 s → 3 s; the move across (0.4π) 5.9 s → 6 s.
        let durations: Vec<f64> = s.waypoints.iter().map(|w| w.duration).collect();
        assert_eq!(durations, [3.0, 1.0, 6.0, 3.0]);
        assert_eq!(s.waypoints[3].q, s.home);
        for j in 0..3 {
            assert!((s.waypoints[0].q[j] - s.home[j] - 0.5 * s.excursion[j]).abs() < 1e-15);
            assert!((s.waypoints[2].q[j] - s.home[j] + 0.5 * s.excursion[j]).abs() < 1e-15);
        }
        // Every default motion of the setup builds.
        for c in [
            TrajectoryConfig::Hold(Hold::for_setup(&s)),
            TrajectoryConfig::MultiSine(MultiSineConfig::for_setup(&s)),
            TrajectoryConfig::MinimumJerk(MinimumJerkConfig::for_setup(&s)),
            TrajectoryConfig::Calibration(CalibrationConfig::for_setup(&s)),
        ] {
            assert_eq!(Trajectory::new(c).unwrap().n(), 3);
        }
    }

    #[test]
    fn unusable_limits_are_named() {
        let mut l = three_joints();
        l.qdd_max[1] = 0.0;
        let e = TrajectorySetup::from_limits(l).unwrap_err();
        assert!(e.to_string().contains("`limits.qdd_max[1]`"), "{e}");
        let mut l = three_joints();
        l.q_min.pop();
        let e = TrajectorySetup::from_limits(l).unwrap_err();
        assert!(
            e.to_string()
                .contains("`limits.q_min` has 2 entries, expected 3"),
            "{e}"
        );
        for n in [0, 13] {
            let l = JointLimits {
                q_min: vec![-1.0; n],
                q_max: vec![1.0; n],
                qd_max: vec![1.0; n],
                qdd_max: vec![1.0; n],
                qddd_max: None,
            };
            assert!(matches!(
                TrajectorySetup::from_limits(l),
                Err(TrajectoryError::JointCount { len, .. }) if len == n
            ));
        }
    }

    #[test]
    fn check_names_the_field() {
        let mut s = TrajectorySetup::table_one();
        s.home[3] = 2.5; // beyond the ±120° of joint 4
        let e = s.check().unwrap_err();
        assert!(e.to_string().contains("`setup.home[3]`"), "{e}");
        let mut s = TrajectorySetup::table_one();
        s.excursion.push(1.0);
        let e = s.check().unwrap_err();
        assert!(e.to_string().contains("`setup.excursion` has 8"), "{e}");
        let mut s = TrajectorySetup::table_one();
        s.calibration_amplitude[6] = -1.0;
        let e = s.check().unwrap_err();
        assert!(
            e.to_string().contains("`setup.calibration_amplitude[6]`"),
            "{e}"
        );
    }
}
