//! Band-limited multi-sine excitation around a home posture, scaled into the joint limits.
//!
//! Per joint j: `q_d(t) = q_home + w(τ) x(τ)`, `x(τ) = Σ_k A_k sin(ω_k τ + φ_k)`, `τ = t − t_0`,
//! with the ramp-in window `w(τ) = s(τ / T_r)` (quintic, see `profile.rs`), so
//! `q̇_d(0) = q̈_d(0) = 0` and `q_d(0) = q_home`. Derivatives by Leibniz' rule:
//! `q̇ = w'x + w x'`, `q̈ = w''x + 2w'x' + w x''`, `q⃛ = w'''x + 3w''x' + 3w'x'' + w x'''`.
//!
//! Scaling (analytic, no search): with `S_k = Σ |A_k| ω_k^k` and `W_k = max|w^(k)|`,
//! `|q − q_home| ≤ S_0`, `|q̇| ≤ W_1 S_0 + S_1`, `|q̈| ≤ W_2 S_0 + 2 W_1 S_1 + S_2`,
//! `|q⃛| ≤ W_3 S_0 + 3 W_2 S_1 + 3 W_1 S_2 + S_3`. All four are linear in a common amplitude
//! scale, which is set so the tightest bound equals `margin ×` its limit (the position bound's
//! limit is `min(max_excursion, room to the position limits)`; the jerk bound counts only when
//! the limits have a jerk limit). Each joint is scaled on its own, so any robot's limits and any
//! band are respected.

use std::f64::consts::TAU;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::profile::{S1_MAX, S2_MAX, S3_MAX, quintic};
use crate::{
    JointLimits, Reference, TrajectoryError, TrajectorySetup, check_finite, check_length,
    check_positive, check_posture, joint_count,
};

/// Largest number of sines per joint accepted.
pub const MAX_SINES: usize = 16;

/// Highest upper band edge `f_max_hz` accepted \[Hz\]. Above it an excitation is pointless or
/// misrepresented:
/// - the scaling makes the amplitude of a component at the top of the band at most
///   `q̈_max / ω²` (and `q⃛_max / ω³` with a jerk limit): at 50 Hz and the Table I arm's
///   10 rad/s² that is 1.0e-4 rad, one LSB of the plant's 16-bit encoder (9.6e-5 rad), so
///   higher components move the arm by less than the encoder resolves;
/// - at the FMU's default 1 ms communication step (Nyquist 500 Hz) a 50 Hz component is held
///   over 1/20 of its period (the hold's H/2 delay is a 9° phase lag at 50 Hz), and the
///   plant's elastic modes start at 25 Hz: a reference above that excites the joints'
///   springs rather than the rigid motion the estimators are scored on.
pub const MAX_BAND_HZ: f64 = 50.0;

/// Configuration of the multi-sine excitation. The number of joints n is the length of
/// `home`; `max_excursion` and the `limits` have one entry per joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct MultiSineConfig {
    /// Posture the excitation oscillates about \[rad\].
    pub home: Vec<f64>,
    /// Seed of the frequencies, phases and relative amplitudes (ChaCha8).
    pub seed: u64,
    /// Sines per joint (1..=16). Frequencies are drawn one per equal log-width bin of the band.
    pub sines_per_joint: usize,
    /// Lower edge of the frequency band \[Hz\].
    pub f_min_hz: f64,
    /// Upper edge of the frequency band \[Hz\].
    pub f_max_hz: f64,
    /// Relative amplitude of a component ∝ `ω^(−p)` (times a seeded factor in \[0.5, 1\]);
    /// `p = 1` gives every component a similar velocity.
    pub amplitude_exponent: f64,
    /// Ramp-in duration `T_r` \[s\].
    pub ramp_duration: f64,
    /// Fraction of each limit the analytic bound may reach, in (0, 1].
    pub margin: f64,
    /// Largest excursion from `home` per joint \[rad\] (singularity keep-out), on top of the
    /// position limits; finite and > 0 (it bounds a joint without position limits).
    pub max_excursion: Vec<f64>,
    /// Joint limits to respect (position, velocity, acceleration, and jerk if given).
    pub limits: JointLimits,
    /// Start time `t_0` \[s\]; before it the reference rests at `home`.
    pub start_time: f64,
}

impl MultiSineConfig {
    /// The default excitation (see [`MultiSineConfig::default`]) about the setup's home, within
    /// its excursion and limits.
    pub fn for_setup(setup: &TrajectorySetup) -> Self {
        Self {
            home: setup.home.clone(),
            seed: 1,
            sines_per_joint: 4,
            f_min_hz: 1.0,
            f_max_hz: 6.0,
            amplitude_exponent: 0.5,
            ramp_duration: 2.0,
            margin: 0.8,
            max_excursion: setup.excursion.clone(),
            limits: setup.limits.clone(),
            start_time: 0.0,
        }
    }
}

impl Default for MultiSineConfig {
    /// The Table I arm's ([`TrajectorySetup::table_one`]): home posture, seed 1, 4 sines per
    /// joint in 1–6 Hz, amplitudes ∝ ω^−0.5, 2 s ramp, 0.8 of the limits: an
    /// identification-style excitation (`estimator/tests/accuracy.rs` is the study it serves).
    /// Why this band: the estimators are about accelerations, and a band up to a few Hz with
    /// the acceleration budget spread towards its top (p = 0.5 sits between equal velocities,
    /// p = 1, and equal positions, p = 0) is what separates an estimator with an accelerometer
    /// from encoder-only ones; with the earlier 0.1–2 Hz, p = 1 default the motion was gentle
    /// enough for a constant-jerk KF on the encoder (median q̈ RMSE 0.40 rad/s² on the Table I
    /// arm, against 1.9 here). The acceleration limits bind (peaks 6.9–14 rad/s² against
    /// 10–20); the peak jerk, ≈ 190–320 rad/s³, is far inside the 5000–10000 limits. Another
    /// robot keeps the band and margin ([`MultiSineConfig::for_setup`]): the scaling fits the
    /// amplitudes into its limits whatever they are.
    fn default() -> Self {
        Self::for_setup(&TrajectorySetup::table_one())
    }
}

/// One sine component `A sin(ω τ + φ)`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sine {
    /// Amplitude `A` \[rad\] (after scaling).
    pub amplitude: f64,
    /// Angular frequency `ω` \[rad/s\].
    pub omega: f64,
    /// Phase `φ` \[rad\].
    pub phase: f64,
}

/// A validated multi-sine excitation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MultiSine {
    home: Vec<f64>,
    ramp_duration: f64,
    start_time: f64,
    /// Per joint, its components.
    components: Vec<Vec<Sine>>,
}

impl MultiSine {
    /// Draws the components from the seed and scales them into the limits.
    ///
    /// # Errors
    /// [`TrajectoryError::JointCount`] / [`TrajectoryError::WrongLength`] for per-joint vectors
    /// of no, too many or unequal numbers of joints; [`TrajectoryError::InvalidParameter`] for a
    /// non-finite posture, an empty or non-positive band, a margin outside (0, 1], a home
    /// posture outside the position limits, etc.
    pub fn new(c: MultiSineConfig) -> Result<Self, TrajectoryError> {
        let n = joint_count("multi_sine.home", c.home.len())?;
        check_posture("multi_sine.home", &c.home, n)?;
        check_length("multi_sine.max_excursion", c.max_excursion.len(), n)?;
        c.limits.check("multi_sine.limits", n)?;
        for (j, &e) in c.max_excursion.iter().enumerate() {
            check_positive(&format!("multi_sine.max_excursion[{j}]"), e)?;
        }
        check_positive("multi_sine.f_min_hz", c.f_min_hz)?;
        check_positive("multi_sine.ramp_duration", c.ramp_duration)?;
        if !(c.f_max_hz.is_finite() && c.f_max_hz > c.f_min_hz) {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "multi_sine.f_max_hz".into(),
                value: c.f_max_hz,
                reason: "must be finite and > f_min_hz",
            });
        }
        if c.f_max_hz > MAX_BAND_HZ {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "multi_sine.f_max_hz".into(),
                value: c.f_max_hz,
                reason: "must be <= 50 Hz (MAX_BAND_HZ: above it the limits leave amplitudes \
                         below one encoder LSB and the 1 ms step holds the reference too long)",
            });
        }
        if !(1..=MAX_SINES).contains(&c.sines_per_joint) {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "multi_sine.sines_per_joint".into(),
                value: c.sines_per_joint as f64,
                reason: "must be in 1..=16",
            });
        }
        if !(c.margin.is_finite() && c.margin > 0.0 && c.margin <= 1.0) {
            return Err(TrajectoryError::InvalidParameter {
                parameter: "multi_sine.margin".into(),
                value: c.margin,
                reason: "must be in (0, 1]",
            });
        }
        check_finite("multi_sine.amplitude_exponent", c.amplitude_exponent)?;
        check_finite("multi_sine.start_time", c.start_time)?;

        let mut rng = ChaCha8Rng::seed_from_u64(c.seed);
        let k = c.sines_per_joint;
        let log_ratio = (c.f_max_hz / c.f_min_hz).ln();
        let tr = c.ramp_duration;
        let (w1, w2, w3) = (S1_MAX / tr, S2_MAX / (tr * tr), S3_MAX / (tr * tr * tr));
        let mut components: Vec<Vec<Sine>> = Vec::with_capacity(n);
        for j in 0..n {
            let room = c.limits.room(j, c.home[j]).min(c.max_excursion[j]);
            if !(room.is_finite() && room > 0.0) {
                return Err(TrajectoryError::InvalidParameter {
                    parameter: format!("multi_sine.home[{j}]"),
                    value: c.home[j],
                    reason: "leaves no room inside the position limits / max_excursion",
                });
            }
            let mut comps = Vec::with_capacity(k);
            // Stratified log-uniform frequencies: one per bin of width log_ratio / k.
            for b in 0..k {
                let u: f64 = rng.random();
                let f = c.f_min_hz * (log_ratio * (b as f64 + u) / k as f64).exp();
                let omega = TAU * f;
                let weight = omega.powf(-c.amplitude_exponent) * (0.5 + 0.5 * rng.random::<f64>());
                let phase = TAU * rng.random::<f64>();
                comps.push(Sine {
                    amplitude: weight,
                    omega,
                    phase,
                });
            }
            // S_k = Σ A ω^k for the unscaled amplitudes.
            let s = |p: i32| {
                comps
                    .iter()
                    .map(|c| c.amplitude * c.omega.powi(p))
                    .sum::<f64>()
            };
            let (s0, s1, s2, s3) = (s(0), s(1), s(2), s(3));
            let bound_v = w1 * s0 + s1;
            let bound_a = w2 * s0 + 2.0 * w1 * s1 + s2;
            let mut fit = (room / s0)
                .min(c.limits.qd_max[j] / bound_v)
                .min(c.limits.qdd_max[j] / bound_a);
            if let Some(jerk) = &c.limits.qddd_max {
                let bound_j = w3 * s0 + 3.0 * w2 * s1 + 3.0 * w1 * s2 + s3;
                fit = fit.min(jerk[j] / bound_j);
            }
            let scale = c.margin * fit;
            for comp in comps.iter_mut() {
                comp.amplitude *= scale;
            }
            components.push(comps);
        }
        Ok(Self {
            home: c.home,
            ramp_duration: tr,
            start_time: c.start_time,
            components,
        })
    }

    /// The scaled components of joint `j` (0-based).
    ///
    /// # Panics
    /// If `j >= n`.
    pub fn components(&self, j: usize) -> &[Sine] {
        &self.components[j]
    }

    /// The posture the excitation oscillates about (n joints).
    pub fn home(&self) -> &[f64] {
        &self.home
    }

    /// `out` has n joints (checked by [`crate::Trajectory::sample`]).
    pub(crate) fn sample(&self, t: f64, out: &mut Reference) {
        out.rest_at(&self.home);
        let tau = t - self.start_time;
        if tau <= 0.0 {
            return;
        }
        let tr = self.ramp_duration;
        let s = quintic(tau / tr);
        let (w, w1, w2) = (s[0], s[1] / tr, s[2] / (tr * tr));
        for (j, comps) in self.components.iter().enumerate() {
            let (mut x, mut x1, mut x2) = (0.0, 0.0, 0.0);
            for c in comps {
                let (sn, cs) = (c.omega * tau + c.phase).sin_cos();
                x += c.amplitude * sn;
                x1 += c.amplitude * c.omega * cs;
                x2 -= c.amplitude * c.omega * c.omega * sn;
            }
            out.q[j] += w * x;
            out.qd[j] = w1 * x + w * x1;
            out.qdd[j] = w2 * x + 2.0 * w1 * x1 + w * x2;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_util::check_derivatives;
    use crate::{HOME, Trajectory, TrajectoryConfig};

    fn build(c: MultiSineConfig) -> Trajectory {
        Trajectory::new(TrajectoryConfig::MultiSine(c)).unwrap()
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let t = build(MultiSineConfig::default());
        // Through the ramp (0..2 s) and well after it.
        check_derivatives(&t, (0..400).map(|k| 0.013 + f64::from(k) * 0.0371), 1e-5);
    }

    #[test]
    fn smooth_start_at_home() {
        let t = build(MultiSineConfig::default());
        let r0 = t.reference(0.0).unwrap();
        assert_eq!(r0, Reference::at_rest(&HOME));
        // Right after the start, velocity grows like t³ and acceleration like t² (window s(τ)).
        let r = t.reference(1e-3).unwrap();
        for j in 0..7 {
            assert!((r.q[j] - HOME[j]).abs() < 1e-8);
            assert!(r.qd[j].abs() < 1e-5);
            assert!(r.qdd[j].abs() < 1e-2);
        }
        assert_eq!(t.reference(-5.0).unwrap(), r0);
    }

    /// Peak |value| / limit over a dense grid of 120 s.
    fn peak_ratios(t: &Trajectory, c: &MultiSineConfig) -> Vec<[f64; 4]> {
        let n = c.home.len();
        let mut peaks = vec![[0.0_f64; 4]; n];
        let dt = 1e-3;
        let mut prev: Option<Reference> = None;
        let mut r = Reference::zeros(n);
        for k in 0..120_000 {
            t.sample(f64::from(k) * dt, &mut r).unwrap();
            for j in 0..n {
                let room = (c.limits.q_max[j] - c.home[j])
                    .min(c.home[j] - c.limits.q_min[j])
                    .min(c.max_excursion[j]);
                let p = &mut peaks[j];
                p[0] = p[0].max((r.q[j] - c.home[j]).abs() / room);
                p[1] = p[1].max(r.qd[j].abs() / c.limits.qd_max[j]);
                p[2] = p[2].max(r.qdd[j].abs() / c.limits.qdd_max[j]);
                if let (Some(pr), Some(jerk)) = (&prev, &c.limits.qddd_max) {
                    // Jerk by a backward difference of the analytic acceleration.
                    p[3] = p[3].max((r.qdd[j] - pr.qdd[j]).abs() / dt / jerk[j]);
                }
                // Absolute position limits too.
                assert!(r.q[j] > c.limits.q_min[j] && r.q[j] < c.limits.q_max[j]);
            }
            prev = Some(r.clone());
        }
        peaks
    }

    #[test]
    fn limits_respected_on_dense_grid_and_scale_not_trivial() {
        for seed in [1, 2, 77] {
            let c = MultiSineConfig {
                seed,
                ..MultiSineConfig::default()
            };
            let t = build(c.clone());
            let peaks = peak_ratios(&t, &c);
            for (j, p) in peaks.iter().enumerate() {
                for (kind, &v) in p.iter().enumerate() {
                    assert!(
                        v <= c.margin + 1e-9,
                        "seed {seed} joint {} kind {kind}: {v}",
                        j + 1
                    );
                }
                // The binding bound is conservative, but not absurdly so: the motion uses a
                // real share of the tightest limit.
                let used = p.iter().copied().fold(0.0, f64::max);
                assert!(
                    used > 0.25 * c.margin,
                    "seed {seed} joint {}: only {used}",
                    j + 1
                );
            }
        }
    }

    /// A joint without position limits is held by its excursion; one without a jerk limit is
    /// scaled by the others; a tight velocity limit binds.
    #[test]
    fn unbounded_joint_and_tight_rates_bind_where_they_should() {
        let mut c = MultiSineConfig::default();
        c.limits.q_min[0] = f64::NEG_INFINITY;
        c.limits.q_max[0] = f64::INFINITY;
        c.max_excursion[0] = 0.002;
        c.limits.qddd_max = None;
        c.limits.qd_max[2] = 0.05;
        let t = build(c.clone());
        let peaks = peak_ratios(&t, &c);
        // Joint 1: its small excursion binds, not its acceleration limit (as it would at 1.2).
        assert!(
            peaks[0][0] > 0.5 * c.margin && peaks[0][0] <= c.margin,
            "{:?}",
            peaks[0]
        );
        assert!(peaks[0][2] < 0.2, "{:?}", peaks[0]);
        // Joint 3: the velocity limit binds, position and acceleration stay well inside.
        assert!(
            peaks[2][1] > 0.5 * c.margin && peaks[2][1] <= c.margin,
            "{:?}",
            peaks[2]
        );
        assert!(peaks[2][0] < 0.2 && peaks[2][2] < 0.2, "{:?}", peaks[2]);
    }

    #[test]
    fn frequencies_in_band_and_seeded() {
        let c = MultiSineConfig::default();
        let a = MultiSine::new(c.clone()).unwrap();
        let b = MultiSine::new(c.clone()).unwrap();
        let d = MultiSine::new(MultiSineConfig {
            seed: 2,
            ..c.clone()
        })
        .unwrap();
        assert_eq!(a, b);
        assert_ne!(a, d);
        for j in 0..7 {
            assert_eq!(a.components(j).len(), 4);
            for s in a.components(j) {
                let f = s.omega / TAU;
                assert!((c.f_min_hz..=c.f_max_hz).contains(&f), "{f}");
                assert!(s.amplitude > 0.0);
            }
        }
        // Joints get different frequencies (independent draws).
        assert_ne!(a.components(0)[0].omega, a.components(1)[0].omega);
    }

    /// A band above 50 Hz (up to 1 MHz used to pass) is refused naming the value and the
    /// limit; 50 Hz itself is accepted.
    #[test]
    fn a_band_above_the_limit_is_refused() {
        let at = |f_max_hz: f64| {
            MultiSine::new(MultiSineConfig {
                f_max_hz,
                ..Default::default()
            })
        };
        let e = at(1e6).unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid trajectory parameter `multi_sine.f_max_hz` = 1000000: must be <= 50 Hz \
             (MAX_BAND_HZ: above it the limits leave amplitudes below one encoder LSB and the \
             1 ms step holds the reference too long)"
        );
        assert!(at(50.1).is_err());
        at(MAX_BAND_HZ).unwrap();
    }

    #[test]
    fn rejects_bad_parameters() {
        let mut nan_excursion = MultiSineConfig::default();
        nan_excursion.max_excursion[3] = f64::NAN;
        let bad = [
            MultiSineConfig {
                f_max_hz: 0.05,
                ..Default::default()
            },
            MultiSineConfig {
                margin: 1.5,
                ..Default::default()
            },
            MultiSineConfig {
                ramp_duration: 0.0,
                ..Default::default()
            },
            MultiSineConfig {
                sines_per_joint: 0,
                ..Default::default()
            },
            MultiSineConfig {
                home: vec![0.0, 3.0, 0.0, -1.3, 0.0, 0.9, 0.0],
                ..Default::default()
            },
            nan_excursion,
        ];
        let names = [
            "f_max_hz",
            "margin",
            "ramp_duration",
            "sines_per_joint",
            "home[1]",
            "max_excursion[3]",
        ];
        for (c, name) in bad.into_iter().zip(names) {
            let e = MultiSine::new(c).unwrap_err();
            assert!(e.to_string().contains(name), "{e} should name {name}");
        }
    }
}
