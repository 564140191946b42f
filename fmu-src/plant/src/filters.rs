//! Discrete sensor filters, run at the internal rate `f_s = 1 / h`.

use serde::{Deserialize, Serialize};

/// First-order low-pass `ẏ = ω_c (x − y)`, discretised exactly for an input held over the
/// step (zero-order hold): `y ← y + α (x − y)`, `α = 1 − e^{−ω_c h}`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FirstOrderLowPass {
    alpha: f64,
}

impl FirstOrderLowPass {
    /// Cut-off `fc` \[Hz\] at step `h` \[s\].
    pub fn new(fc: f64, h: f64) -> Self {
        Self {
            alpha: -(-std::f64::consts::TAU * fc * h).exp_m1(),
        }
    }

    /// One step of state `y` with input `x`; returns the new output.
    #[inline]
    pub fn step(&self, y: &mut f64, x: f64) -> f64 {
        *y += self.alpha * (x - *y);
        *y
    }
}

/// Second-order Butterworth low-pass, bilinear transform with the cut-off pre-warped
/// (`K = tan(π fc / f_s)`), direct form II transposed.
///
/// `H(z) = b0 (1 + 2 z⁻¹ + z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²)`, unit DC gain, −3 dB at `fc`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Butterworth2 {
    b0: f64,
    a1: f64,
    a2: f64,
}

impl Butterworth2 {
    /// Cut-off `fc` \[Hz\] at step `h` \[s\] (`fc < 1 / (2h)`).
    pub fn new(fc: f64, h: f64) -> Self {
        let k = (std::f64::consts::PI * fc * h).tan();
        let k2 = k * k;
        let s2k = std::f64::consts::SQRT_2 * k;
        let norm = 1.0 / (1.0 + s2k + k2);
        Self {
            b0: k2 * norm,
            a1: 2.0 * (k2 - 1.0) * norm,
            a2: (1.0 - s2k + k2) * norm,
        }
    }

    /// The state `[s1, s2]` at rest with constant input (and output) `x`.
    pub fn steady_state(&self, x: f64) -> [f64; 2] {
        // y = b0 x + s1, s1' = b1 x − a1 y + s2, s2' = b2 x − a2 y with y = x, b1 = 2 b0, b2 = b0.
        let s2 = (self.b0 - self.a2) * x;
        let s1 = (2.0 * self.b0 - self.a1) * x + s2;
        [s1, s2]
    }

    /// One step with input `x`; returns the output.
    #[inline]
    pub fn step(&self, s: &mut [f64; 2], x: f64) -> f64 {
        let y = self.b0 * x + s[0];
        s[0] = 2.0 * self.b0 * x - self.a1 * y + s[1];
        s[1] = self.b0 * x - self.a2 * y;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Steady-state amplitude of a unit sine at `f` after the filter (fit over whole periods).
    fn gain(step: &mut dyn FnMut(f64) -> f64, f: f64, h: f64) -> f64 {
        let n = (1.0 / h) as usize; // one second
        let mut peak = 0.0_f64;
        for k in 0..2 * n {
            let y = step((std::f64::consts::TAU * f * k as f64 * h).sin());
            if k >= n {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn butterworth_minus_3db_at_cutoff_and_unit_dc_gain() {
        let h = 1e-4;
        let f = Butterworth2::new(300.0, h);
        let mut s = [0.0; 2];
        let g = gain(&mut |x| f.step(&mut s, x), 300.0, h);
        assert!((g - std::f64::consts::FRAC_1_SQRT_2).abs() < 2e-3, "{g}");
        // Analogue 2nd-order Butterworth: |H| = 1/√(1 + (f/fc)^4); at 30 Hz ≈ 1, at 1 kHz ≈ 0.0897.
        let mut s = [0.0; 2];
        let g = gain(&mut |x| f.step(&mut s, x), 1000.0, h);
        assert!(
            (g - 1.0 / (1.0 + (1000.0_f64 / 300.0).powi(4)).sqrt()).abs() < 0.01,
            "{g}"
        );
        let mut s = f.steady_state(2.5);
        for _ in 0..100 {
            assert!((f.step(&mut s, 2.5) - 2.5).abs() < 1e-12);
        }
    }

    #[test]
    fn first_order_time_constant() {
        let h = 1e-4;
        let f = FirstOrderLowPass::new(300.0, h);
        let tau = 1.0 / (std::f64::consts::TAU * 300.0);
        let mut y = 0.0;
        let n = (tau / h).round() as usize; // ≈ 5.3 steps; compare at the exact step time
        for _ in 0..n {
            f.step(&mut y, 1.0);
        }
        let expected = 1.0 - (-(n as f64) * h / tau).exp();
        assert!((y - expected).abs() < 1e-12);
        let g = gain(&mut |x| f.step(&mut y, x), 300.0, h);
        assert!((g - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01, "{g}");
    }
}
