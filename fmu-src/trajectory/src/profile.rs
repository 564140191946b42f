//! The quintic rest-to-rest profile `s(τ) = 10τ³ − 15τ⁴ + 6τ⁵` and its derivatives.
//!
//! `s(0) = 0`, `s(1) = 1`, and `s'`, `s''` vanish at both ends: it is the minimum-jerk
//! profile (Flash & Hogan 1985) and the ramp-in window of the multi-sine excitation.

/// Peak of `|s'(τ)|` on \[0, 1\]: `15/8` at `τ = 1/2`.
pub(crate) const S1_MAX: f64 = 15.0 / 8.0;
/// Peak of `|s''(τ)|` on \[0, 1\]: `10/√3` at `τ = 1/2 ∓ √3/6`.
pub(crate) const S2_MAX: f64 = 5.773_502_691_896_258; // 10 / sqrt(3)
/// Peak of `|s'''(τ)|` on \[0, 1\]: `60` at `τ = 0` and `τ = 1`.
pub(crate) const S3_MAX: f64 = 60.0;

/// `[s, s', s'', s''']` at `τ`, clamped: `τ ≤ 0` gives `[0, 0, 0, 0]`, `τ ≥ 1` gives `[1, 0, 0, 0]`.
pub(crate) fn quintic(tau: f64) -> [f64; 4] {
    if tau <= 0.0 {
        return [0.0, 0.0, 0.0, 0.0];
    }
    if tau >= 1.0 {
        return [1.0, 0.0, 0.0, 0.0];
    }
    let t2 = tau * tau;
    let t3 = t2 * tau;
    let u = 1.0 - tau;
    [
        t3 * (10.0 - 15.0 * tau + 6.0 * t2),
        30.0 * t2 * u * u,
        60.0 * tau * u * (1.0 - 2.0 * tau),
        60.0 * (1.0 - 6.0 * tau + 6.0 * t2),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ends_and_peaks() {
        assert_eq!(quintic(0.0), [0.0; 4]);
        assert_eq!(quintic(1.0), [1.0, 0.0, 0.0, 0.0]);
        let s = quintic(0.5);
        assert!((s[0] - 0.5).abs() < 1e-15);
        assert!((s[1] - S1_MAX).abs() < 1e-12);
        // Peaks found by a dense scan, not by the closed forms above.
        let mut peaks = [0.0_f64; 3];
        for k in 0..=100_000 {
            let v = quintic(f64::from(k) / 100_000.0 * (1.0 - 1e-12));
            for (p, x) in peaks.iter_mut().zip(&v[1..]) {
                *p = p.max(x.abs());
            }
        }
        assert!((peaks[0] - S1_MAX).abs() < 1e-6);
        assert!((peaks[1] - S2_MAX).abs() < 1e-6);
        assert!((peaks[2] - S3_MAX).abs() < 1e-3);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let h = 1e-5;
        for k in 1..100 {
            let t = f64::from(k) / 100.0;
            let (lo, mid, hi) = (quintic(t - h), quintic(t), quintic(t + h));
            for d in 0..3 {
                let fd = (hi[d] - lo[d]) / (2.0 * h);
                assert!(
                    (fd - mid[d + 1]).abs() < 1e-6 * (1.0 + mid[d + 1].abs()),
                    "t={t} d={d}"
                );
            }
        }
    }
}
