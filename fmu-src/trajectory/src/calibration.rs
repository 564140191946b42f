//! The calibration sequence (paper Section III.C, after eq. 6): one joint at a time, joints
//! 1..n in order, each a sine with periods of stagnation, the others held still at home.
//!
//! Joint j moves as `q_j = q_home,j + A_j sin φ(τ)` where the phase `φ` advances in quarter
//! turns: each quarter (0 → π/2, π/2 → π, …) takes `T_m` along the quintic profile `s` and is
//! followed by a still phase of `T_s`, so the joint pauses at `0, +A, 0, −A, 0, …`. With
//! `φ̇ = (π/2) s'/T_m`, `φ̈ = (π/2) s''/T_m²`:
//! `q̇ = A cos φ · φ̇`, `q̈ = A (cos φ · φ̈ − sin φ · φ̇²)`, continuous everywhere because
//! `φ̇ = φ̈ = 0` at the ends of each quarter.
//!
//! Per-joint window (documented duration): `T_joint = T_s + 4 · cycles · (T_m + T_s)`; with
//! the defaults (`T_m = 2 s`, `T_s = 1 s`, 2 cycles) 25 s per joint, n · 25 s in all (175 s for
//! the seven-joint Table I arm). Joint j (0-based) is excited in
//! `[t_0 + j·T_joint, t_0 + (j+1)·T_joint)`.

use std::f64::consts::FRAC_PI_2;

use serde::{Deserialize, Serialize};

use crate::profile::{S1_MAX, S2_MAX, S3_MAX, quintic};
use crate::{
    JointLimits, Reference, TrajectoryError, TrajectorySetup, check_finite, check_length,
    check_positive, check_posture, joint_count,
};

/// Default duration `T_m` of a quarter-turn move \[s\] (also the one the default calibration
/// amplitudes of [`TrajectorySetup::from_limits`] are sized for).
pub(crate) const DEFAULT_QUARTER_MOVE_DURATION: f64 = 2.0;

/// Configuration of the calibration sequence. The number of joints n is the length of `home`;
/// `amplitude`, `max_excursion` and the `limits` have one entry per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct CalibrationConfig {
    /// Posture every joint rests at when not excited \[rad\].
    pub home: Vec<f64>,
    /// Sine amplitude `A_j` per joint \[rad\] (> 0).
    pub amplitude: Vec<f64>,
    /// Duration `T_m` of each quarter-turn move \[s\].
    pub quarter_move_duration: f64,
    /// Duration `T_s` of each still phase \[s\] (≥ 0; > 0 to make the bias observable).
    pub still_duration: f64,
    /// Full sine periods per joint (each is 4 moves and 4 still phases).
    pub cycles: usize,
    /// Largest excursion from `home` per joint \[rad\] (singularity keep-out): `A_j` must not
    /// exceed it, nor the room to the position limits.
    pub max_excursion: Vec<f64>,
    /// Limits to respect: `home ± A` inside the position limits and the peak velocity,
    /// acceleration and jerk bounds below the limits (else an error).
    pub limits: JointLimits,
    /// Start time `t_0` \[s\].
    pub start_time: f64,
}

impl CalibrationConfig {
    /// The setup's calibration amplitudes about its home, within its excursion and limits;
    /// quarter moves of 2 s, still phases of 1 s, 2 cycles.
    pub fn for_setup(setup: &TrajectorySetup) -> Self {
        Self {
            home: setup.home.clone(),
            amplitude: setup.calibration_amplitude.clone(),
            quarter_move_duration: DEFAULT_QUARTER_MOVE_DURATION,
            still_duration: 1.0,
            cycles: 2,
            max_excursion: setup.excursion.clone(),
            limits: setup.limits.clone(),
            start_time: 0.0,
        }
    }
}

impl Default for CalibrationConfig {
    /// The Table I arm's ([`TrajectorySetup::table_one`]): amplitudes
    /// [`crate::TABLE_ONE_CALIBRATION_AMPLITUDE`] about [`crate::HOME`], inside
    /// [`crate::HOME_EXCURSION`].
    fn default() -> Self {
        Self::for_setup(&TrajectorySetup::table_one())
    }
}

/// Which joint (0-based index; joint 1 of the paper is 0) is excited during `[start, end)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CalibrationWindow {
    /// 0-based joint index.
    pub joint: usize,
    /// Window start \[s\].
    pub start: f64,
    /// Window end \[s\] (exclusive).
    pub end: f64,
}

/// A validated calibration sequence.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    home: Vec<f64>,
    amplitude: Vec<f64>,
    quarter_move_duration: f64,
    still_duration: f64,
    cycles: usize,
    start_time: f64,
    schedule: Vec<CalibrationWindow>,
}

impl Calibration {
    /// Validates the configuration and lays out the schedule.
    ///
    /// # Errors
    /// [`TrajectoryError::JointCount`] / [`TrajectoryError::WrongLength`] naming a per-joint
    /// vector of the wrong length, [`TrajectoryError::InvalidParameter`] for non-finite or
    /// non-positive values and [`TrajectoryError::ExceedsLimit`] when `home ± A` leaves the
    /// position limits (or the singularity keep-out `max_excursion`) or a peak rate bound
    /// exceeds its limit.
    pub fn new(c: CalibrationConfig) -> Result<Self, TrajectoryError> {
        let n = joint_count("calibration.home", c.home.len())?;
        check_posture("calibration.home", &c.home, n)?;
        check_length("calibration.amplitude", c.amplitude.len(), n)?;
        check_length("calibration.max_excursion", c.max_excursion.len(), n)?;
        c.limits.check("calibration.limits", n)?;
        for (j, &e) in c.max_excursion.iter().enumerate() {
            check_positive(&format!("calibration.max_excursion[{j}]"), e)?;
        }
        check_positive("calibration.quarter_move_duration", c.quarter_move_duration)?;
        if !(c.still_duration.is_finite() && c.still_duration >= 0.0) {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "calibration.still_duration".into(),
                value: c.still_duration,
                reason: "must be finite and >= 0",
            });
        }
        if c.cycles == 0 {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "calibration.cycles".into(),
                value: 0.0,
                reason: "must be >= 1",
            });
        }
        check_finite("calibration.start_time", c.start_time)?;
        let tm = c.quarter_move_duration;
        // Peak phase rates.
        let p1 = FRAC_PI_2 * S1_MAX / tm;
        let p2 = FRAC_PI_2 * S2_MAX / (tm * tm);
        let p3 = FRAC_PI_2 * S3_MAX / (tm * tm * tm);
        for j in 0..n {
            let a = c.amplitude[j];
            check_positive(&format!("calibration.amplitude[{j}]"), a)?;
            let room = c.limits.room(j, c.home[j]).min(c.max_excursion[j]);
            // q⃛ = A(−cos φ φ̇³ − 3 sin φ φ̇ φ̈ + cos φ φ⃛).
            let checks = [
                ("position", a, room),
                ("velocity", a * p1, c.limits.qd_max[j]),
                ("acceleration", a * (p1 * p1 + p2), c.limits.qdd_max[j]),
                (
                    "jerk",
                    a * (p1 * p1 * p1 + 3.0 * p1 * p2 + p3),
                    c.limits.jerk(j),
                ),
            ];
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
        let per_joint = c.still_duration + 4.0 * c.cycles as f64 * (tm + c.still_duration);
        let schedule = (0..n)
            .map(|j| CalibrationWindow {
                joint: j,
                start: c.start_time + j as f64 * per_joint,
                end: c.start_time + (j + 1) as f64 * per_joint,
            })
            .collect();
        Ok(Self {
            home: c.home,
            amplitude: c.amplitude,
            quarter_move_duration: tm,
            still_duration: c.still_duration,
            cycles: c.cycles,
            start_time: c.start_time,
            schedule,
        })
    }

    /// Which joint is excited in which window (joints 1..n in order).
    pub fn schedule(&self) -> &[CalibrationWindow] {
        &self.schedule
    }

    /// Duration of one joint's window: `T_s + 4 · cycles · (T_m + T_s)` \[s\].
    pub fn joint_duration(&self) -> f64 {
        self.still_duration
            + 4.0 * self.cycles as f64 * (self.quarter_move_duration + self.still_duration)
    }

    /// End of the whole sequence \[s\].
    pub fn end_time(&self) -> f64 {
        self.schedule.last().map_or(self.start_time, |w| w.end)
    }

    /// 0-based index of the joint whose window contains `t`, if any.
    pub fn excited_joint(&self, t: f64) -> Option<usize> {
        self.schedule
            .iter()
            .find(|w| t >= w.start && t < w.end)
            .map(|w| w.joint)
    }

    /// Phase `[φ, φ̇, φ̈]` at time `τ` since the start of a joint's window.
    fn phase(&self, tau: f64) -> [f64; 3] {
        let (tm, ts) = (self.quarter_move_duration, self.still_duration);
        let quarters = 4 * self.cycles;
        // Initial still phase.
        let u = tau - ts;
        if u <= 0.0 {
            return [0.0; 3];
        }
        let period = tm + ts;
        // Index of the quarter move that started last (clamped to the last one).
        let k = ((u / period).floor() as usize).min(quarters - 1);
        let local = u - k as f64 * period;
        let s = quintic(local / tm);
        [
            FRAC_PI_2 * (k as f64 + s[0]),
            FRAC_PI_2 * s[1] / tm,
            FRAC_PI_2 * s[2] / (tm * tm),
        ]
    }

    /// `out` has n joints (checked by [`crate::Trajectory::sample`]).
    pub(crate) fn sample(&self, t: f64, out: &mut Reference) {
        out.rest_at(&self.home);
        let Some(j) = self.excited_joint(t) else {
            return;
        };
        let [phi, phi1, phi2] = self.phase(t - self.schedule[j].start);
        let a = self.amplitude[j];
        let (s, c) = phi.sin_cos();
        out.q[j] += a * s;
        out.qd[j] = a * c * phi1;
        out.qdd[j] = a * (c * phi2 - s * phi1 * phi1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::check_derivatives;
    use crate::{HOME, HOME_EXCURSION, Trajectory, TrajectoryConfig};

    fn build() -> Trajectory {
        Trajectory::new(TrajectoryConfig::Calibration(CalibrationConfig::default())).unwrap()
    }

    #[test]
    fn schedule_is_joints_in_order_back_to_back() {
        let t = build();
        let s = t.calibration_schedule().unwrap();
        let per_joint = 1.0 + 4.0 * 2.0 * (2.0 + 1.0); // T_s + 4·cycles·(T_m + T_s)
        for (j, w) in s.iter().enumerate() {
            assert_eq!(w.joint, j);
            assert!((w.start - j as f64 * per_joint).abs() < 1e-12);
            assert!((w.end - w.start - per_joint).abs() < 1e-12);
        }
        assert_eq!(t.duration(), Some(7.0 * per_joint));
    }

    #[test]
    fn only_the_scheduled_joint_moves() {
        let t = build();
        let s = t.calibration_schedule().unwrap();
        let mut moved = [false; 7];
        let end = t.duration().unwrap();
        let mut k = 0;
        while f64::from(k) * 1e-3 < end + 1.0 {
            let time = f64::from(k) * 1e-3;
            let r = t.reference(time).unwrap();
            let active = s
                .iter()
                .find(|w| time >= w.start && time < w.end)
                .map(|w| w.joint);
            for j in 0..7 {
                let off = (r.q[j] - HOME[j]).abs() + r.qd[j].abs() + r.qdd[j].abs();
                if Some(j) == active {
                    moved[j] |= off > 1e-3;
                } else {
                    assert_eq!(
                        off,
                        0.0,
                        "joint {} moves at t={time} (window of {active:?})",
                        j + 1
                    );
                }
            }
            k += 1;
        }
        assert_eq!(moved, [true; 7], "every joint is excited in its window");
    }

    #[test]
    fn sine_with_still_phases() {
        let c = CalibrationConfig::default();
        let t = build();
        let (tm, ts) = (c.quarter_move_duration, c.still_duration);
        // Joint 3 (index 2): at the end of each quarter, the joint rests at 0, +A, 0, −A.
        let w = t.calibration_schedule().unwrap()[2];
        let expected = [1.0, 0.0, -1.0, 0.0, 1.0, 0.0, -1.0, 0.0];
        for (k, e) in expected.iter().enumerate() {
            // Middle of the still phase after quarter k.
            let time = w.start + ts + (k as f64) * (tm + ts) + tm + 0.5 * ts;
            let r = t.reference(time).unwrap();
            assert!(
                (r.q[2] - HOME[2] - e * c.amplitude[2]).abs() < 1e-12,
                "quarter {k}"
            );
            assert_eq!(r.qd[2], 0.0);
            assert_eq!(r.qdd[2], 0.0);
        }
        // Mid-move of the first quarter the joint moves with q̇ = A cos(π/4) (π/2)(15/8)/T_m.
        let r = t.reference(w.start + ts + 0.5 * tm).unwrap();
        let v = c.amplitude[2] * (std::f64::consts::FRAC_PI_4).cos() * FRAC_PI_2 * 15.0 / 8.0 / tm;
        assert!((r.qd[2] - v).abs() < 1e-12);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t = build();
        check_derivatives(&t, (0..3000).map(|k| 0.00731 + f64::from(k) * 0.0593), 1e-5);
    }

    #[test]
    fn limits_respected_on_dense_grid() {
        let c = CalibrationConfig::default();
        let l = &c.limits;
        let t = build();
        let end = t.duration().unwrap();
        let mut k = 0;
        let mut prev: Option<Reference> = None;
        let mut r = Reference::zeros(7);
        let jerk = l.qddd_max.as_ref().unwrap();
        while f64::from(k) * 1e-3 < end {
            t.sample(f64::from(k) * 1e-3, &mut r).unwrap();
            for j in 0..7 {
                assert!((r.q[j] - HOME[j]).abs() <= HOME_EXCURSION[j]);
                assert!(r.q[j] > l.q_min[j] && r.q[j] < l.q_max[j]);
                assert!(r.qd[j].abs() <= l.qd_max[j]);
                assert!(r.qdd[j].abs() <= l.qdd_max[j]);
                if let Some(p) = &prev {
                    assert!((r.qdd[j] - p.qdd[j]).abs() / 1e-3 <= jerk[j]);
                }
            }
            prev = Some(r.clone());
            k += 1;
        }
    }

    #[test]
    fn too_fast_or_too_wide_is_rejected() {
        let e = Calibration::new(CalibrationConfig {
            quarter_move_duration: 0.3,
            ..Default::default()
        })
        .unwrap_err();
        assert!(
            matches!(e, TrajectoryError::ExceedsLimit { joint: 1, .. }),
            "{e}"
        );
        let mut amplitude = CalibrationConfig::default().amplitude;
        amplitude[3] = 1.0; // joint 4 would come within 0.3 rad of its singularity
        let e = Calibration::new(CalibrationConfig {
            amplitude,
            ..Default::default()
        })
        .unwrap_err();
        assert!(
            matches!(
                e,
                TrajectoryError::ExceedsLimit {
                    joint: 4,
                    limit: "position",
                    ..
                }
            ),
            "{e}"
        );
    }
}
