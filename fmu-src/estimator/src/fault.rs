//! Sensor fault detection and isolation (issue 15 item 4): each link's accelerometer (and
//! gyro, with gyros) is watched through its own normalised innovations, pure and
//! allocation-free per step.
//!
//! # Tests, per sensor and step
//! - **χ² test**: the sensor's normalised innovation `NIS = νᵀS⁻¹ν` (3 degrees of freedom, the
//!   filter's own `S`, conditioned on the joint's other rows) summed over the last `W` steps
//!   ([`FaultDetectionConfig::window`]). Under a consistent filter and independent samples the
//!   sum is `χ²(3W)`; the test fails when it exceeds the `1 − α` quantile ([`chi2_quantile`],
//!   Wilson–Hilferty), `α` = [`FaultDetectionConfig::false_alarm_rate`] per window test. Each
//!   step's NIS enters clamped at [`NIS_CLAMP`] (a gross fault saturates the window, and the
//!   running sum stays exact: it is re-summed from the ring each time the ring wraps).
//! - **stuck test**: the reading has not changed (every axis within
//!   [`FaultDetectionConfig::stuck_tolerance`] of the previous sample) for
//!   [`FaultDetectionConfig::stuck_steps`] steps in a row while the model predicts change: its
//!   reading moved by more than the sensor's `stuck_min_change` since the run began, or the
//!   sensor's own noise (`sigma_a`, `sigma_g`) exceeds it (a noisy sensor never repeats a
//!   sample exactly; the filter's model reading alone is not enough: a stuck accelerometer
//!   drags the joint's q̈ estimate, and so the model reading, with it, which on link 1, whose
//!   gravity reading does not change with q₁, hid a stuck sensor for more than 0.3 s). With
//!   noise-free readings (a simulation with the sensor noise off) set `stuck_min_change_*`
//!   above the `sigma`s, so that only the model's move counts.
//! - A non-finite reading fails the step (a dropout).
//!
//! # Isolation and hysteresis
//! The chain hands each link's measured accelerometer (and gyro) on to the links after it, so a
//! faulty sensor also drives the innovations of every sensor downstream, and of the other
//! sensor of its own link, and a fast phase of the motion drives all of them at once: a failing
//! sensor's step counts only if no sensor in use upstream of it fails in the same step, and of
//! the two sensors of a link failing together only the more severe one's (a non-finite reading
//! before a stuck one before the larger χ² ratio) counts ([`FaultMonitor::decide`]); when a
//! sensor is declared faulty, the windows of the sensors it drove are emptied. A sensor in use
//! is declared faulty after [`FaultDetectionConfig::confirm_steps`] counted failing steps in a
//! row; a faulty sensor is used again after
//! [`FaultDetectionConfig::recovery_time`] of passing steps in a row (its NIS is still computed
//! while it is not used, against the state the other sensors give). Nothing here changes an
//! estimate: the front stops using a sensor only when its state turns faulty.

use serde::{Deserialize, Serialize};

use nalgebra::Vector3;

/// The largest NIS one step adds to a window.
pub const NIS_CLAMP: f64 = 1e6;

/// The largest window [`FaultDetectionConfig::window`] accepts (steps).
pub const MAX_WINDOW: u32 = 1000;

/// Parameters of the fault detection (`EstimatorConfig::fault_detection`). Off by default.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FaultDetectionConfig {
    /// Watch the sensors (`ekf`, `ekf_full`; the other kinds use no accelerometer).
    pub enabled: bool,
    /// Nominal false-alarm probability `α` of one window test (under the χ² assumption).
    /// Default 1e-9 (threshold 103.0 on `Σ NIS` over the default window). The filter's NIS is
    /// over-dispersed against `χ²(3W)`: in fast phases of the motion the constant-jerk model
    /// lags and every link's NIS rises together (on the accuracy study, 8 seeds × 20 s, without
    /// faults, windows reach 2.5× this threshold and fail for up to 21 steps in a row), so the
    /// nominal rate is far below the rate of failing windows actually seen; `confirm_steps`
    /// absorbs those excursions.
    pub false_alarm_rate: f64,
    /// Window of the χ² test \[steps\] (1 ..= 1000). Default 10 (10 ms at 1 kHz).
    pub window: u32,
    /// Failing steps in a row that declare a sensor faulty. Default 30: above the longest run
    /// of failing windows without faults (21 on the accuracy study, 8 seeds, with and without
    /// gyros), below the 50 ms detection target with the window (`tests/fault.rs`: stuck
    /// 37 ms, dropout 29 ms, a 0.5 m/s² bias step 35 ms).
    pub confirm_steps: u32,
    /// Passing time in a row after which a faulty sensor is used again \[s\]. Default 1.0.
    pub recovery_time: f64,
    /// Unchanged samples in a row for the stuck test. Default 8.
    pub stuck_steps: u32,
    /// Largest per-axis change between samples that counts as unchanged (default 0: equal).
    pub stuck_tolerance: f64,
    /// The change the model must predict during an unchanged run for the run to count as
    /// stuck \[m/s²\]: the model reading's move (largest axis), or `sigma_a`. Default 0.05
    /// (below the default `sigma_a` = 0.066: every unchanged run of a noisy accelerometer).
    pub stuck_min_change_accel: f64,
    /// The same for a gyro \[rad/s\] (`sigma_g`). Default 0.004 (below `sigma_g` = 5.5e-3).
    pub stuck_min_change_gyro: f64,
    /// With fault detection on, the scale of the upstream (virtual-sensor) variance terms in
    /// the accelerometer noise of the links downstream of an accelerometer not used (isolated,
    /// or non-finite), in place of `virtual_sensor_variance_scale` (see
    /// `EkfChain::set_fallback_variance_scale`), and of the upstream `ω` variance in the gyro
    /// rows downstream of a gyro not used (otherwise 1). Default 10: the smallest of 0.3, 1, 3,
    /// 10 with which each fault of `tests/fault.rs` isolates its sensor alone (with less, the
    /// links after an isolated sensor, their filters overconfident in the encoder-driven
    /// message, were isolated too, 40–120 ms later).
    pub fallback_variance_scale: f64,
}

impl Default for FaultDetectionConfig {
    fn default() -> Self {
        Self {
            enabled: false,
            false_alarm_rate: 1e-9,
            window: 10,
            confirm_steps: 30,
            recovery_time: 1.0,
            stuck_steps: 8,
            stuck_tolerance: 0.0,
            stuck_min_change_accel: 0.05,
            stuck_min_change_gyro: 0.004,
            fallback_variance_scale: 10.0,
        }
    }
}

/// The standard normal quantile `Φ⁻¹(p)`, `0 < p < 1` (Acklam's rational approximation,
/// relative error below 1.2e-9), ±∞ at the ends, NaN outside.
#[must_use]
pub fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < P_LOW {
        tail(p)
    } else if p <= 1.0 - P_LOW {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    } else {
        -tail(1.0 - p)
    }
}

/// The `p` quantile of `χ²(k)` by the Wilson–Hilferty approximation
/// `k (1 − 2/(9k) + z_p √(2/(9k)))³` (`z_p` = [`normal_quantile`]); in the upper tail within
/// 2 % of the exact quantile at `k = 3` and 0.5 % from `k = 30` on (tabulated values in the
/// tests; the default test has `k = 30`).
#[must_use]
pub fn chi2_quantile(k: f64, p: f64) -> f64 {
    let c = 2.0 / (9.0 * k);
    let base = 1.0 - c + normal_quantile(p) * c.sqrt();
    k * base.max(0.0).powi(3)
}

/// What a sensor's state did in one step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Change {
    /// No change.
    #[default]
    None,
    /// Declared faulty in this step (stops being used).
    Fault,
    /// Used again from this step on.
    Recovered,
}

/// Why a sensor failed its last failing step (for the log line).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Cause {
    /// No failure yet.
    #[default]
    None,
    /// The windowed χ² test.
    Chi2,
    /// The stuck test.
    Stuck,
    /// A non-finite reading.
    Invalid,
}

impl Cause {
    /// A word for the log.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Chi2 => "chi2",
            Self::Stuck => "stuck",
            Self::Invalid => "non-finite reading",
        }
    }
}

/// The state of one watched sensor (its NIS ring lives in [`FaultMonitor`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct SensorMonitor {
    /// Running sum of the ring.
    sum: f64,
    /// Next ring slot.
    head: u32,
    /// Entries in the ring (up to the window).
    filled: u32,
    /// The previous reading (the stuck test).
    previous: [f64; 3],
    /// Whether `previous` holds a finite reading.
    has_previous: bool,
    /// Unchanged samples in a row.
    unchanged: u32,
    /// The model reading when the unchanged run began.
    model_start: [f64; 3],
    /// The largest move of the model reading since (largest axis).
    model_moved: f64,
    /// Failing steps in a row.
    failing: u32,
    /// Passing time in a row \[s\].
    passing_time: f64,
    /// Declared faulty (not used).
    faulty: bool,
    /// The cause of the last failing step.
    cause: Cause,
    /// The last window statistic (sum of NIS over the window).
    statistic: f64,
}

impl SensorMonitor {
    /// Declared faulty (not used).
    #[must_use]
    pub fn faulty(&self) -> bool {
        self.faulty
    }

    /// The cause of the last failing step.
    #[must_use]
    pub fn cause(&self) -> Cause {
        self.cause
    }

    /// The last window statistic `Σ NIS` over the window.
    #[must_use]
    pub fn statistic(&self) -> f64 {
        self.statistic
    }

    /// Failing steps in a row, now.
    #[must_use]
    pub fn failing_steps(&self) -> u32 {
        self.failing
    }
}

/// One step's evidence on one sensor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The raw reading.
    pub reading: Vector3<f64>,
    /// The model's (predicted) reading, bias included.
    pub model: Vector3<f64>,
    /// The sensor's NIS this step (`None`: no NIS this step, e.g. its joint's update was
    /// rejected; the χ² window is left as it is).
    pub nis: Option<f64>,
}

/// The monitors of `count` sensors of one kind (accelerometers, or gyros), with their NIS rings
/// (one `Vec` of `count · window` entries, sized at construction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaultMonitor {
    config: FaultDetectionConfig,
    /// The χ² threshold of a full window.
    threshold: f64,
    /// The stuck test's `stuck_min_change` of this sensor kind.
    min_change: f64,
    /// The sensor's noise standard deviation per sample (`sigma_a`, `sigma_g`).
    noise_std: f64,
    /// Per sensor.
    sensors: Vec<SensorMonitor>,
    /// The NIS rings, sensor after sensor.
    ring: Vec<f64>,
}

impl FaultMonitor {
    /// Monitors of `count` sensors whose NIS has `dof` degrees of freedom per step;
    /// `min_change`: the stuck test's change for this kind, `noise_std` the sensor's noise
    /// standard deviation per sample.
    #[must_use]
    pub fn new(
        config: &FaultDetectionConfig,
        count: usize,
        dof: u32,
        min_change: f64,
        noise_std: f64,
    ) -> Self {
        let w = config.window.clamp(1, MAX_WINDOW);
        Self {
            config: *config,
            threshold: chi2_quantile(f64::from(dof * w), 1.0 - config.false_alarm_rate),
            min_change,
            noise_std,
            sensors: vec![SensorMonitor::default(); count],
            ring: vec![0.0; count * w as usize],
        }
    }

    /// The χ² threshold on a window's `Σ NIS`.
    #[must_use]
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Sensor `i`'s monitor.
    #[must_use]
    pub fn sensor(&self, i: usize) -> &SensorMonitor {
        &self.sensors[i]
    }

    /// Whether sensor `i` is declared faulty.
    #[must_use]
    #[inline]
    pub fn faulty(&self, i: usize) -> bool {
        self.sensors[i].faulty
    }

    /// Every sensor back to its initial state (in use, empty window).
    pub fn reset(&mut self) {
        self.sensors.fill(SensorMonitor::default());
        self.ring.fill(0.0);
    }

    /// One step of sensor `i` over `h` \[s\] with `obs`: [`Self::test`], then
    /// [`Self::decide`] (not suspended); allocates nothing.
    pub fn push(&mut self, i: usize, h: f64, obs: &Observation) -> Change {
        let fail = self.test(i, obs);
        self.decide(i, h, fail, false)
    }

    /// Whether sensor `i` is failing now and by how much: `(rank, ratio)` for comparing two
    /// failing sensors (rank 3 non-finite, 2 stuck, 1 χ², 0 not failing; ratio the window
    /// statistic over the threshold).
    #[must_use]
    pub fn severity(&self, i: usize) -> (u8, f64) {
        let s = &self.sensors[i];
        let rank = match s.cause {
            _ if s.failing == 0 => 0,
            Cause::Invalid => 3,
            Cause::Stuck => 2,
            Cause::Chi2 | Cause::None => 1,
        };
        (rank, s.statistic / self.threshold)
    }

    /// Empty sensor `i`'s χ² window and failing streak (its NIS was computed from states that
    /// an upstream sensor, since found faulty, had corrupted).
    pub fn clear_window(&mut self, i: usize) {
        let w = self.config.window.clamp(1, MAX_WINDOW) as usize;
        self.ring[i * w..(i + 1) * w].fill(0.0);
        let s = &mut self.sensors[i];
        s.sum = 0.0;
        s.head = 0;
        s.filled = 0;
        s.statistic = 0.0;
        if !s.faulty {
            s.failing = 0;
        }
    }

    /// The hysteresis of sensor `i` after this step's test `fail` over `h` \[s\]. `suspended`:
    /// the failure is explained by another sensor (upstream in the chain, or the other sensor
    /// of the link, failing too): it does not count towards declaring this sensor faulty (its
    /// streak restarts), though it still stops a faulty sensor's recovery.
    pub fn decide(&mut self, i: usize, h: f64, fail: bool, suspended: bool) -> Change {
        let s = &mut self.sensors[i];
        if fail {
            s.passing_time = 0.0;
            if suspended && !s.faulty {
                s.failing = 0;
                return Change::None;
            }
            s.failing = s.failing.saturating_add(1);
            if !s.faulty && s.failing >= self.config.confirm_steps.max(1) {
                s.faulty = true;
                return Change::Fault;
            }
        } else {
            s.failing = 0;
            if s.faulty {
                s.passing_time += h;
                if s.passing_time >= self.config.recovery_time {
                    s.faulty = false;
                    s.passing_time = 0.0;
                    return Change::Recovered;
                }
            }
        }
        Change::None
    }

    /// The tests of sensor `i` on this step's `obs` (window, stuck run, cause): whether it
    /// fails them.
    pub fn test(&mut self, i: usize, obs: &Observation) -> bool {
        let w = self.config.window.clamp(1, MAX_WINDOW);
        let ring = &mut self.ring[i * w as usize..(i + 1) * w as usize];
        let s = &mut self.sensors[i];
        let finite = obs.reading.iter().all(|v| v.is_finite());
        // χ² window.
        let mut chi2_fail = false;
        if finite && let Some(nis) = obs.nis {
            let v = if nis.is_nan() {
                NIS_CLAMP
            } else {
                nis.clamp(0.0, NIS_CLAMP)
            };
            let slot = s.head as usize;
            s.sum += v - ring[slot];
            ring[slot] = v;
            s.head += 1;
            if s.head == w {
                s.head = 0;
                s.sum = ring.iter().sum();
            }
            s.filled = (s.filled + 1).min(w);
            if s.filled == w {
                s.statistic = s.sum;
                chi2_fail = s.sum > self.threshold;
            }
        }
        // Stuck test.
        let mut stuck_fail = false;
        if finite {
            let r = [obs.reading.x, obs.reading.y, obs.reading.z];
            let m = [obs.model.x, obs.model.y, obs.model.z];
            let tol = self.config.stuck_tolerance;
            let same = s.has_previous && (0..3).all(|k| (r[k] - s.previous[k]).abs() <= tol);
            if same {
                s.unchanged += 1;
                let moved = (0..3)
                    .map(|k| (m[k] - s.model_start[k]).abs())
                    .fold(0.0, f64::max);
                if moved.is_finite() {
                    s.model_moved = s.model_moved.max(moved);
                }
                // The model predicts change: its reading moved, or the sensor's own noise
                // (a noisy sensor never repeats a sample).
                let predicted = s.model_moved.max(self.noise_std);
                stuck_fail = s.unchanged >= self.config.stuck_steps && predicted > self.min_change;
            } else {
                s.unchanged = 0;
                s.model_start = m;
                s.model_moved = 0.0;
            }
            s.previous = r;
            s.has_previous = true;
        } else {
            s.unchanged = 0;
            s.has_previous = false;
        }
        let fail = !finite || chi2_fail || stuck_fail;
        if fail {
            s.cause = if !finite {
                Cause::Invalid
            } else if stuck_fail {
                Cause::Stuck
            } else {
                Cause::Chi2
            };
        }
        fail
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_match_tables() {
        // Φ⁻¹: 0.975 → 1.959964, 1 − 1e-9 → 5.997807.
        assert!((normal_quantile(0.975) - 1.959_963_985).abs() < 1e-8);
        assert!((normal_quantile(1.0 - 1e-9) - 5.997_807_015).abs() < 1e-6);
        assert!((normal_quantile(0.01) + 2.326_347_874).abs() < 1e-8);
        // χ²: (k, p, tabulated).
        for (k, p, q, tol) in [
            (3.0, 0.999, 16.266, 0.02),
            (60.0, 0.99, 88.379, 0.005),
            (60.0, 0.999, 99.607, 0.005),
            (30.0, 0.999, 59.703, 0.005),
        ] {
            let v = chi2_quantile(k, p);
            assert!((v - q).abs() / q < tol, "χ²({k}) {p}: {v} vs {q}");
        }
    }

    fn obs(k: usize, nis: f64) -> Observation {
        let v = (k as f64 * 0.37).sin();
        Observation {
            reading: Vector3::new(v, -v, 2.0 * v),
            model: Vector3::new(v, -v, 2.0 * v),
            nis: Some(nis),
        }
    }

    #[test]
    fn hysteresis_and_recovery() {
        let c = FaultDetectionConfig {
            enabled: true,
            recovery_time: 0.01,
            window: 20,
            confirm_steps: 3,
            false_alarm_rate: 1e-12,
            ..FaultDetectionConfig::default()
        };
        let mut m = FaultMonitor::new(&c, 2, 3, c.stuck_min_change_accel, 0.0);
        let h = 1e-3;
        for k in 0..100 {
            assert_eq!(m.push(0, h, &obs(k, 3.0)), Change::None);
        }
        // A gross NIS fills the window over the threshold: confirmed on the third step.
        let mut changes = vec![];
        for k in 100..103 {
            changes.push(m.push(0, h, &obs(k, 1e5)));
        }
        assert_eq!(changes, [Change::None, Change::None, Change::Fault]);
        assert!(m.faulty(0) && !m.faulty(1));
        assert_eq!(m.sensor(0).cause(), Cause::Chi2);
        // Good again: the window clears after 20 steps, then 10 ms of passing steps.
        let mut back = None;
        for k in 103..200 {
            if m.push(0, h, &obs(k, 3.0)) == Change::Recovered {
                back = Some(k);
                break;
            }
        }
        assert_eq!(back, Some(131), "recovered at {back:?}");
        // Non-finite readings fail every step.
        let mut bad = obs(0, 3.0);
        bad.reading.y = f64::NAN;
        assert_eq!(m.push(1, h, &bad), Change::None);
        assert_eq!(m.push(1, h, &bad), Change::None);
        assert_eq!(m.push(1, h, &bad), Change::Fault);
        assert_eq!(m.sensor(1).cause(), Cause::Invalid);
    }

    #[test]
    fn stuck_needs_the_model_to_move() {
        let c = FaultDetectionConfig {
            enabled: true,
            confirm_steps: 3,
            ..FaultDetectionConfig::default()
        };
        let mut m = FaultMonitor::new(&c, 1, 3, 0.2, 0.0);
        let h = 1e-3;
        let held = Vector3::new(1.0, 2.0, 3.0);
        // Constant reading, constant model: never stuck.
        for _ in 0..100 {
            let o = Observation {
                reading: held,
                model: held,
                nis: Some(3.0),
            };
            assert_eq!(m.push(0, h, &o), Change::None);
        }
        // Constant reading, moving model: stuck once 8 unchanged samples and 0.2 of motion.
        let mut when = None;
        for k in 0..100 {
            let o = Observation {
                reading: held,
                model: held + Vector3::new(0.05 * k as f64, 0.0, 0.0),
                nis: Some(3.0),
            };
            if m.push(0, h, &o) == Change::Fault {
                when = Some(k);
                break;
            }
        }
        assert_eq!(
            when,
            Some(7),
            "5 steps to move 0.25 > 0.2, then 3 confirmations"
        );
        assert_eq!(m.sensor(0).cause(), Cause::Stuck);
        // A noisy sensor (σ above the change) is stuck without the model moving: after 8
        // unchanged samples and 3 confirmations.
        let mut m = FaultMonitor::new(&c, 1, 3, 0.05, 0.066);
        let mut when = None;
        for k in 0..100 {
            let o = Observation {
                reading: held,
                model: held,
                nis: Some(3.0),
            };
            if m.push(0, h, &o) == Change::Fault {
                when = Some(k);
                break;
            }
        }
        assert_eq!(when, Some(10));
    }
}
