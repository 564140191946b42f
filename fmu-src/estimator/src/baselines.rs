//! Encoder-only baseline estimators (see `fmu-src/estimator/METHOD.md` §9), one joint each:
//! backward differences, backward differences + 2nd-order Butterworth, causal
//! Savitzky–Golay and Levant's robust exact differentiator of order 2.
//! (The constant-jerk and constant-acceleration KFs live in [`crate::kalman`].)
//!
//! Every filter takes `y: Option<f64>`: `None` is a missing/invalid sample, the filter then
//! holds or extrapolates (documented per filter) and never produces a non-finite output.

use std::f64::consts::{PI, SQRT_2};

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

/// Position, velocity, acceleration estimate of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointDerivatives {
    /// `q` \[rad\].
    pub q: f64,
    /// `q̇` \[rad/s\].
    pub qd: f64,
    /// `q̈` \[rad/s²\].
    pub qdd: f64,
}

/// Shortest interval [`BackwardDifference`] differences over \[s\] (1 µs: a thousandth of the
/// usual 1 ms step, far above floating-point remainders of a master's time sums).
pub const MIN_DIFFERENCE_INTERVAL: f64 = 1e-6;

/// Backward differences: `v_k = (y_k − y_{k−1})/T`, `a_k = (v_k − v_{k−1})/T`.
///
/// A missing sample holds `v` and `a`; the next valid sample is differenced over the whole
/// elapsed time. The first sample gives `v = 0`, the second `a = 0`.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct BackwardDifference {
    /// Samples seen (saturates at 2).
    seen: u8,
    /// Last valid sample.
    y_prev: f64,
    /// Time since the last valid sample \[s\].
    elapsed: f64,
    /// Current estimate.
    out: JointDerivatives,
}

impl BackwardDifference {
    /// Start from the first sample `y0`.
    pub fn reset(&mut self, y0: f64) {
        *self = Self {
            seen: 1,
            y_prev: y0,
            elapsed: 0.0,
            out: JointDerivatives {
                q: y0,
                qd: 0.0,
                qdd: 0.0,
            },
        };
    }

    /// The current estimate.
    #[must_use]
    pub fn current(&self) -> JointDerivatives {
        self.out
    }

    /// One sample after a step `h`. A sample less than [`MIN_DIFFERENCE_INTERVAL`] after the
    /// last one used is not differenced (its quotient would be read noise over a rounding
    /// remainder, such as the 1e-13 s last step a master takes to reach its stop time): the
    /// estimate holds, and the next sample is differenced over the whole interval.
    pub fn step(&mut self, h: f64, y: Option<f64>) -> JointDerivatives {
        self.elapsed += h;
        if let Some(y) = y.filter(|_| self.elapsed >= MIN_DIFFERENCE_INTERVAL) {
            let v = (y - self.y_prev) / self.elapsed;
            let a = if self.seen >= 2 {
                (v - self.out.qd) / self.elapsed
            } else {
                0.0
            };
            self.seen = 2;
            self.out = JointDerivatives {
                q: y,
                qd: v,
                qdd: a,
            };
            self.y_prev = y;
            self.elapsed = 0.0;
        }
        self.out
    }
}

/// Second-order Butterworth low-pass as one biquad (SOS) section, direct form II transposed,
/// designed by the bilinear transform with pre-warping; coefficients recomputed when `h` changes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Butterworth2 {
    /// Cut-off \[Hz\].
    fc: f64,
    /// Step the coefficients belong to (0 before the first use).
    h: f64,
    /// `[b0, b1, b2, a1, a2]` with `a0 = 1`.
    c: [f64; 5],
    /// DF2T state.
    z: [f64; 2],
}

/// `[b0, b1, b2, a1, a2]` of the 2nd-order Butterworth low-pass with cut-off `fc` at step `h`.
///
/// `K = tan(π fc h)` (pre-warped), clamped below Nyquist at `fc h ≤ 0.49`.
#[must_use]
pub fn butterworth2_coefficients(fc: f64, h: f64) -> [f64; 5] {
    let k = (PI * (fc * h).min(0.49)).tan();
    let k2 = k * k;
    let norm = 1.0 / (1.0 + SQRT_2 * k + k2);
    let b0 = k2 * norm;
    [
        b0,
        2.0 * b0,
        b0,
        2.0 * (k2 - 1.0) * norm,
        (1.0 - SQRT_2 * k + k2) * norm,
    ]
}

impl Butterworth2 {
    /// A filter with cut-off `fc` \[Hz\], at rest.
    #[must_use]
    pub fn new(fc: f64) -> Self {
        Self {
            fc,
            h: 0.0,
            c: [0.0; 5],
            z: [0.0; 2],
        }
    }

    fn coefficients(&mut self, h: f64) -> [f64; 5] {
        if !crate::discrete::same_step(h, self.h) {
            self.h = h;
            self.c = butterworth2_coefficients(self.fc, h);
        }
        self.c
    }

    /// Set the state to the steady state of a constant input `x0` (unit DC gain).
    pub fn reset_to(&mut self, x0: f64) {
        let [b0, _, b2, _, a2] = if self.h <= 0.0 {
            // Any valid design has unit DC gain; use a nominal one until the step is known.
            butterworth2_coefficients(self.fc, 1e-3)
        } else {
            self.c
        };
        self.z = [(1.0 - b0) * x0, (b2 - a2) * x0];
    }

    /// Filter one input sample taken after a step `h`.
    pub fn step(&mut self, h: f64, x: f64) -> f64 {
        let [b0, b1, b2, a1, a2] = self.coefficients(h);
        let y = b0 * x + self.z[0];
        self.z[0] = b1 * x - a1 * y + self.z[1];
        self.z[1] = b2 * x - a2 * y;
        y
    }
}

/// Backward difference, then Butterworth on `v`; for `a`, the filtered `v` is differenced and
/// filtered again (`fmu-src/estimator/METHOD.md` §9, `fd_butterworth`).
///
/// A missing sample holds the raw velocity (the filters keep running); the next valid sample is
/// differenced over the whole elapsed time.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct FdButterworth {
    /// Last valid sample.
    y_prev: f64,
    /// Time since the last valid sample \[s\].
    elapsed: f64,
    /// Raw backward-difference velocity (held over missing samples).
    v_raw: f64,
    /// Last filtered velocity.
    v_prev: f64,
    /// Velocity low-pass.
    lp_v: Butterworth2,
    /// Acceleration low-pass.
    lp_a: Butterworth2,
    /// Current estimate.
    out: JointDerivatives,
}

impl FdButterworth {
    /// Cut-offs for the velocity and acceleration filters \[Hz\].
    #[must_use]
    pub fn new(fc_v: f64, fc_a: f64) -> Self {
        Self {
            y_prev: 0.0,
            elapsed: 0.0,
            v_raw: 0.0,
            v_prev: 0.0,
            lp_v: Butterworth2::new(fc_v),
            lp_a: Butterworth2::new(fc_a),
            out: JointDerivatives::default(),
        }
    }

    /// Start from the first sample `y0`, at rest.
    pub fn reset(&mut self, y0: f64) {
        self.y_prev = y0;
        self.elapsed = 0.0;
        self.v_raw = 0.0;
        self.v_prev = 0.0;
        self.lp_v.reset_to(0.0);
        self.lp_a.reset_to(0.0);
        self.out = JointDerivatives {
            q: y0,
            qd: 0.0,
            qdd: 0.0,
        };
    }

    /// The current estimate.
    #[must_use]
    pub fn current(&self) -> JointDerivatives {
        self.out
    }

    /// One sample after a step `h`.
    pub fn step(&mut self, h: f64, y: Option<f64>) -> JointDerivatives {
        self.elapsed += h;
        if let Some(y) = y {
            self.v_raw = (y - self.y_prev) / self.elapsed;
            self.y_prev = y;
            self.elapsed = 0.0;
            self.out.q = y;
        }
        let v = self.lp_v.step(h, self.v_raw);
        let a_raw = (v - self.v_prev) / h;
        self.v_prev = v;
        let a = self.lp_a.step(h, a_raw);
        self.out.qd = v;
        self.out.qdd = a;
        self.out
    }
}

/// Causal Savitzky–Golay differentiator: least-squares polynomial of order `p` over the last
/// `N` samples, evaluated (with its derivatives) at the newest sample. Assumes a constant step.
///
/// The window starts filled with the first sample (so the first `N` outputs carry a start-up
/// transient). A missing sample is replaced by the fit's one-step extrapolation.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SavitzkyGolay {
    /// `c[d][k]`: weight of `y_{n−k}` in the d-th derivative (unit sample spacing).
    coeffs: [Vec<f64>; 3],
    /// One-step extrapolation weights (prediction of `y_{n+1}`, unit spacing).
    predict: Vec<f64>,
    /// Ring buffer of the last N samples.
    buf: Vec<f64>,
    /// Index of the newest sample in `buf`.
    head: usize,
    /// Current estimate.
    out: JointDerivatives,
}

/// Error of the Savitzky–Golay design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error(
    "Savitzky-Golay needs order < window, order <= 5, window >= 2 (window {window}, order {order})"
)]
pub struct SavitzkyGolayError {
    /// Window length N.
    pub window: usize,
    /// Polynomial order p.
    pub order: usize,
}

/// Weights `c_d[k]` (k = 0 newest) of the causal SG differentiator for derivatives 0, 1, 2 and
/// the one-step prediction, at unit sample spacing.
pub fn savitzky_golay_weights(
    window: usize,
    order: usize,
) -> Result<([Vec<f64>; 3], Vec<f64>), SavitzkyGolayError> {
    if window < 2 || order >= window || order > 5 {
        return Err(SavitzkyGolayError { window, order });
    }
    // Scaled abscissa τ'_k = −k s, s = 1/(N−1) ∈ (0, 1], for conditioning.
    let s = 1.0 / (window - 1) as f64;
    let m = order + 1;
    let v = DMatrix::<f64>::from_fn(window, m, |k, j| (-(k as f64) * s).powi(j as i32));
    let vtv = v.transpose() * &v;
    let chol = vtv.cholesky().ok_or(SavitzkyGolayError { window, order })?;
    // pinv = (VᵀV)⁻¹ Vᵀ, row j gives the scaled coefficient a'_j; a_j = a'_j s^j.
    let pinv = chol.solve(&v.transpose());
    let mut coeffs: [Vec<f64>; 3] = [vec![0.0; window], vec![0.0; window], vec![0.0; window]];
    let fact = [1.0, 1.0, 2.0];
    for (d, c) in coeffs.iter_mut().enumerate() {
        if d > order {
            continue;
        }
        for (k, ck) in c.iter_mut().enumerate() {
            *ck = fact[d] * s.powi(d as i32) * pinv[(d, k)];
        }
    }
    // Prediction at τ = +1 sample: Σ_j a_j (1)^j = Σ_j a'_j s^j.
    let predict = (0..window)
        .map(|k| (0..m).map(|j| s.powi(j as i32) * pinv[(j, k)]).sum())
        .collect();
    Ok((coeffs, predict))
}

impl SavitzkyGolay {
    /// Design the filter (allocates its window once).
    pub fn new(window: usize, order: usize) -> Result<Self, SavitzkyGolayError> {
        let (coeffs, predict) = savitzky_golay_weights(window, order)?;
        Ok(Self {
            coeffs,
            predict,
            buf: vec![0.0; window],
            head: 0,
            out: JointDerivatives::default(),
        })
    }

    /// Fill the window with `y0`.
    pub fn reset(&mut self, y0: f64) {
        self.buf.iter_mut().for_each(|v| *v = y0);
        self.head = 0;
        self.out = JointDerivatives {
            q: y0,
            qd: 0.0,
            qdd: 0.0,
        };
    }

    fn dot(&self, w: &[f64]) -> f64 {
        let n = self.buf.len();
        w.iter()
            .enumerate()
            .map(|(k, wk)| wk * self.buf[(self.head + n - k) % n])
            .sum()
    }

    /// Standard-deviation gains `(g_q, g_v, g_a)` for white input noise: `σ_q · g` at step `h`.
    #[must_use]
    pub fn noise_gains(&self, h: f64) -> (f64, f64, f64) {
        let norm = |c: &Vec<f64>| c.iter().map(|v| v * v).sum::<f64>().sqrt();
        (
            norm(&self.coeffs[0]),
            norm(&self.coeffs[1]) / h,
            norm(&self.coeffs[2]) / (h * h),
        )
    }

    /// The current estimate.
    #[must_use]
    pub fn current(&self) -> JointDerivatives {
        self.out
    }

    /// One sample after a step `h`.
    pub fn step(&mut self, h: f64, y: Option<f64>) -> JointDerivatives {
        let n = self.buf.len();
        let y = y.unwrap_or_else(|| self.dot(&self.predict));
        self.head = (self.head + 1) % n;
        self.buf[self.head] = y;
        self.out = JointDerivatives {
            q: self.dot(&self.coeffs[0]),
            qd: self.dot(&self.coeffs[1]) / h,
            qdd: self.dot(&self.coeffs[2]) / (h * h),
        };
        self.out
    }
}

/// Levant's robust exact differentiator of order 2 (Levant 2003, recursive form):
///
/// ```text
/// ż₀ = v₀ = −λ₂ L^{1/3} |z₀ − y|^{2/3} sign(z₀ − y) + z₁
/// ż₁ = v₁ = −λ₁ L^{1/2} |z₁ − v₀|^{1/2} sign(z₁ − v₀) + z₂
/// ż₂ =      −λ₀ L sign(z₂ − v₁)
/// ```
///
/// with `(λ₂, λ₁, λ₀) = (2, 1.5, 1.1)` \[unverified: the usual values for this order,
/// `fmu-src/estimator/METHOD.md` §9\] and `L ≥ sup |q⃛|`.
/// Discretised by explicit Euler with `substeps` sub-steps per sample, `y` held over the step.
/// A missing sample is replaced by the current `z₀` (no correction).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Levant {
    /// Lipschitz constant `L` \[rad/s³\].
    lipschitz: f64,
    /// Sub-steps per sample.
    substeps: u32,
    /// `(z₀, z₁, z₂)`.
    z: [f64; 3],
}

impl Levant {
    /// Gains `(λ₂, λ₁, λ₀)`.
    pub const LAMBDA: [f64; 3] = [2.0, 1.5, 1.1];

    /// A differentiator with Lipschitz constant `lipschitz` and `substeps` ≥ 1.
    #[must_use]
    pub fn new(lipschitz: f64, substeps: u32) -> Self {
        Self {
            lipschitz,
            substeps: substeps.max(1),
            z: [0.0; 3],
        }
    }

    /// Start from `y0` at rest.
    pub fn reset(&mut self, y0: f64) {
        self.z = [y0, 0.0, 0.0];
    }

    /// The current estimate `(z₀, z₁, z₂)`.
    #[must_use]
    pub fn current(&self) -> JointDerivatives {
        JointDerivatives {
            q: self.z[0],
            qd: self.z[1],
            qdd: self.z[2],
        }
    }

    /// One sample after a step `h`.
    pub fn step(&mut self, h: f64, y: Option<f64>) -> JointDerivatives {
        let y = y.unwrap_or(self.z[0]);
        let l = self.lipschitz;
        let [l2, l1, l0] = Self::LAMBDA;
        let dt = h / f64::from(self.substeps);
        for _ in 0..self.substeps {
            let [z0, z1, z2] = self.z;
            let e0 = z0 - y;
            let v0 = -l2 * l.cbrt() * e0.abs().powf(2.0 / 3.0) * e0.signum() + z1;
            let e1 = z1 - v0;
            let v1 = -l1 * l.sqrt() * e1.abs().sqrt() * e1.signum() + z2;
            let e2 = z2 - v1;
            let v2 = -l0 * l * if e2 == 0.0 { 0.0 } else { e2.signum() };
            self.z = [z0 + dt * v0, z1 + dt * v1, z2 + dt * v2];
        }
        JointDerivatives {
            q: self.z[0],
            qd: self.z[1],
            qdd: self.z[2],
        }
    }
}

/// Standard-deviation gains `(g_v, g_a)` of a linear single-input filter for white input noise,
/// from its impulse response over `n` samples: `g = sqrt(Σ h_k²)`.
///
/// `run(y)` must advance a fresh copy of the filter by one sample and return `(v, a)`.
pub fn impulse_noise_gains(n: usize, mut run: impl FnMut(f64) -> (f64, f64)) -> (f64, f64) {
    let (mut sv, mut sa) = (0.0, 0.0);
    for k in 0..n {
        let (v, a) = run(if k == 0 { 1.0 } else { 0.0 });
        sv += v * v;
        sa += a * a;
    }
    (sv.sqrt(), sa.sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backward_difference_holds_over_a_rounding_remainder_step() {
        // y = c t² sampled at 1 ms, then a 1.6e-13 s remainder step whose reading carries a
        // read-noise jump of 1e-5 rad: held, not differenced (it would give ~6e7 rad/s).
        let (c, h) = (3.0, 1e-3);
        let mut bd = BackwardDifference::default();
        bd.reset(0.0);
        let mut out = JointDerivatives::default();
        for k in 1..=10 {
            let t = k as f64 * h;
            out = bd.step(h, Some(c * t * t));
        }
        let held = bd.step(1.6e-13, Some(c * 1e-4 + 1e-5));
        assert_eq!((held.qd, held.qdd), (out.qd, out.qdd));
        // The next sample is differenced over the whole interval since the last one used.
        let t = 11.0 * h + 1.6e-13;
        let next = bd.step(h, Some(c * t * t));
        let v = (c * t * t - c * 1e-4) / (h + 1.6e-13);
        assert!((next.qd - v).abs() < 1e-9, "{} vs {v}", next.qd);
    }

    #[test]
    fn backward_difference_matches_closed_form_on_quadratic() {
        // y = c t², v_k = c (2t − T), a_k = 2c exactly.
        let (c, h) = (3.0, 1e-3);
        let mut bd = BackwardDifference::default();
        bd.reset(0.0);
        let mut out = JointDerivatives::default();
        for k in 1..=10 {
            let t = k as f64 * h;
            out = bd.step(h, Some(c * t * t));
        }
        let t = 10.0 * h;
        assert!((out.qd - c * (2.0 * t - h)).abs() < 1e-9);
        assert!((out.qdd - 2.0 * c).abs() < 1e-6);
        // A missing sample: next valid one is differenced over 2h.
        bd.step(h, None);
        let out2 = bd.step(h, Some(c * (t + 2.0 * h).powi(2)));
        assert!((out2.qd - c * (2.0 * t + 2.0 * h)).abs() < 1e-9);
    }

    #[test]
    fn butterworth_frequency_response_is_minus_3db_at_cutoff() {
        let (fc, h) = (30.0, 1e-3);
        let [b0, b1, b2, a1, a2] = butterworth2_coefficients(fc, h);
        let w = 2.0 * PI * fc * h;
        let (c1, s1, c2, s2) = (w.cos(), -w.sin(), (2.0 * w).cos(), -(2.0 * w).sin());
        let num = ((b0 + b1 * c1 + b2 * c2).powi(2) + (b1 * s1 + b2 * s2).powi(2)).sqrt();
        let den = ((1.0 + a1 * c1 + a2 * c2).powi(2) + (a1 * s1 + a2 * s2).powi(2)).sqrt();
        assert!(
            (num / den - 1.0 / SQRT_2).abs() < 1e-12,
            "gain {}",
            num / den
        );
        // Unit DC gain.
        assert!(((b0 + b1 + b2) / (1.0 + a1 + a2) - 1.0).abs() < 1e-12);
        // Time domain: a 30 Hz sine settles to amplitude 1/√2.
        let mut f = Butterworth2::new(fc);
        let mut peak: f64 = 0.0;
        for k in 0..4000 {
            let y = f.step(h, (w * k as f64).sin());
            if k > 2000 {
                peak = peak.max(y.abs());
            }
        }
        assert!((peak - 1.0 / SQRT_2).abs() < 2e-3, "peak {peak}");
    }

    #[test]
    fn butterworth_reset_is_a_fixed_point() {
        let mut f = Butterworth2::new(40.0);
        f.step(1e-3, 0.0);
        f.reset_to(2.5);
        for _ in 0..10 {
            assert!((f.step(1e-3, 2.5) - 2.5).abs() < 1e-12);
        }
    }

    #[test]
    fn savitzky_golay_is_exact_on_polynomials_of_its_order() {
        let h = 1e-3;
        let (a, b, c, d) = (0.2, -1.0, 3.0, 7.0);
        let qf = |t: f64| a + b * t + c * t * t + d * t * t * t;
        let mut sg = SavitzkyGolay::new(41, 3).expect("design");
        sg.reset(qf(0.0));
        let mut out = JointDerivatives::default();
        let n = 100;
        for k in 1..=n {
            out = sg.step(h, Some(qf(k as f64 * h)));
        }
        let t = n as f64 * h;
        assert!((out.q - qf(t)).abs() < 1e-9);
        assert!((out.qd - (b + 2.0 * c * t + 3.0 * d * t * t)).abs() < 1e-7);
        assert!((out.qdd - (2.0 * c + 6.0 * d * t)).abs() < 1e-4);
        // A missing sample is replaced by the exact extrapolation of the cubic.
        let out_missing = sg.step(h, None);
        let t1 = t + h;
        assert!((out_missing.qd - (b + 2.0 * c * t1 + 3.0 * d * t1 * t1)).abs() < 1e-6);
        assert!(SavitzkyGolay::new(3, 3).is_err());
    }

    #[test]
    fn savitzky_golay_noise_gain_matches_monte_carlo() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        let h = 1e-3;
        let mut sg = SavitzkyGolay::new(21, 2).expect("design");
        sg.reset(0.0);
        let (_, gv, _) = sg.noise_gains(h);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let noise = Normal::new(0.0, 1.0).expect("normal");
        let (mut s2, mut n) = (0.0, 0);
        for k in 0..40000 {
            let out = sg.step(h, Some(noise.sample(&mut rng)));
            if k > 100 {
                s2 += out.qd * out.qd;
                n += 1;
            }
        }
        let std = (s2 / n as f64).sqrt();
        assert!((std / gv - 1.0).abs() < 0.03, "MC {std} vs gain {gv}");
    }

    #[test]
    fn fd_butterworth_tracks_a_ramp() {
        let h = 1e-3;
        let mut f = FdButterworth::new(50.0, 30.0);
        f.reset(0.0);
        let mut out = JointDerivatives::default();
        for k in 1..=2000 {
            out = f.step(h, Some(0.7 * k as f64 * h));
        }
        assert!((out.qd - 0.7).abs() < 1e-9);
        assert!(out.qdd.abs() < 1e-6);
    }

    #[test]
    fn impulse_gain_of_backward_difference_is_sqrt2_over_t() {
        let h = 1e-3;
        let mut bd = BackwardDifference::default();
        bd.reset(0.0);
        // Skip the start-up sample handling: warm up with one zero sample.
        bd.step(h, Some(0.0));
        let (gv, ga) = impulse_noise_gains(10, |y| {
            let o = bd.step(h, Some(y));
            (o.qd, o.qdd)
        });
        assert!((gv - SQRT_2 / h).abs() < 1e-6 * gv);
        assert!((ga - 6f64.sqrt() / (h * h)).abs() < 1e-6 * ga);
    }

    #[test]
    fn levant_converges_on_a_slow_sine() {
        let h = 1e-3;
        let mut lv = Levant::new(50.0, 10);
        lv.reset(0.0);
        let w = 2.0;
        let mut err: f64 = 0.0;
        for k in 1..=6000 {
            let t = k as f64 * h;
            let o = lv.step(h, Some((w * t).sin()));
            if t > 3.0 {
                err = err.max((o.qd - w * (w * t).cos()).abs());
            }
        }
        assert!(err < 0.05, "Levant q̇ error {err}");
    }
}
