//! Sines and cosines of angles that move in small steps, by angle addition from known ones: the
//! plant's joint rotations between the ABA's exact ones, its temperature cycle, the EKF's joint
//! angles.

/// `(sin(a + b), cos(a + b))` from `(sin a, cos a)` and `(sin b, cos b)`: the angle-addition
/// formulas `sin(a + b) = sin a cos b + cos a sin b`, `cos(a + b) = cos a cos b − sin a sin b`
/// (four products, two sums, each rounded once: within an ulp of 1 of the exact sums of the
/// given numbers).
#[inline(always)]
pub fn sin_cos_of_sum((s, c): (f64, f64), (sb, cb): (f64, f64)) -> (f64, f64) {
    (s * cb + c * sb, c * cb - s * sb)
}

/// The largest step `|δ|` for which [`sin_cos_by_angle_addition`] with `degree` meets its
/// accuracy bound: `1e-4` (degree 3), `0.01` (6), `0.05` (8).
///
/// Callers bind it to a constant (`const MAX: f64 = angle_addition_max_step(8);`): evaluated
/// at compile time, then.
///
/// # Panics
/// For another degree (at compile time where it is evaluated in a constant).
#[inline]
pub const fn angle_addition_max_step(degree: usize) -> f64 {
    match degree {
        3 => 1e-4,
        6 => 0.01,
        8 => 0.05,
        _ => panic!("angle addition is defined for degrees 3, 6 and 8"),
    }
}

/// `(sin(θ + δ), cos(θ + δ))` from `anchor = (sin θ, cos θ)` for a small step `δ`:
/// [`sin_cos_of_sum`] of the anchor and `(sin δ, cos δ)`, these by their Taylor polynomials of
/// degree `DEGREE` (3, 6 or 8; `sin δ ≈ δ − δ³/3! + …`, `cos δ ≈ 1 − δ²/2! + …`, every term of
/// degree ≤ `DEGREE`). The caller checks that `|δ| ≤` [`angle_addition_max_step`]`(DEGREE)`
/// (beyond it the truncation grows as `δ^(DEGREE+1)`).
///
/// # Accuracy (one bound, every degree)
/// Within the maximum step the truncation of both series is below `6·10⁻¹⁸` (`< 2⁻⁵⁷`, a
/// thirtieth of an ulp of 1), so the result is rounding alone:
///
/// | `DEGREE` | max step | first omitted terms there |
/// |---|---|---|
/// | 3 | `1e-4` | `δ⁴/4! = 4.2e-18`, `δ⁵/5! = 8.3e-23` |
/// | 6 | `0.01` | `δ⁷/7! = 2.0e-18`, `δ⁸/8! = 2.5e-21` |
/// | 8 | `0.05` | `δ⁹/9! = 5.4e-18`, `δ¹⁰/10! = 2.7e-20` |
///
/// From a correctly rounded anchor both results are within `2⁻⁵²` (an ulp of 1) of
/// `f64::sin_cos(θ + δ)`, and `(sin δ, cos δ)` within `2⁻⁵³` of `f64::sin_cos(δ)` (checked
/// by the tests on random angles). An anchor that is itself a result of additions carries its
/// own error on: the callers re-anchor on an exact `sin_cos` (the plant every 64 steps, the
/// EKF whenever the angle leaves the step).
///
/// The polynomials are evaluated by Horner's rule at degrees 3 and 6 and in Estrin's form at
/// degree 8 (pairs of terms by powers of `δ⁴`: a shorter dependency chain on the EKF's
/// critical path), with reciprocal coefficients (no division). Each degree's arithmetic is
/// fixed: its callers' results are reproducible bit for bit.
#[inline(always)]
pub fn sin_cos_by_angle_addition<const DEGREE: usize>(
    anchor: (f64, f64),
    delta: f64,
) -> (f64, f64) {
    const S3: f64 = 1.0 / 6.0;
    const S5: f64 = 1.0 / 120.0;
    const S7: f64 = 1.0 / 5040.0;
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = 1.0 / 720.0;
    const C8: f64 = 1.0 / 40320.0;
    const { assert!(DEGREE == 3 || DEGREE == 6 || DEGREE == 8) };
    let d = delta;
    let d2 = d * d;
    let step = match DEGREE {
        3 => (d * (1.0 - d2 * S3), 1.0 - d2 * 0.5),
        6 => (
            d * (1.0 - d2 * (S3 - d2 * S5)),
            1.0 - d2 * (0.5 - d2 * (C4 - d2 * C6)),
        ),
        _ => {
            let d4 = d2 * d2;
            (
                d * ((1.0 - d2 * S3) + d4 * (S5 - d2 * S7)),
                (1.0 - d2 * 0.5) + d4 * ((C4 - d2 * C6) + d4 * C8),
            )
        }
    };
    sin_cos_of_sum(anchor, step)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const ULP_OF_ONE: f64 = f64::EPSILON; // 2⁻⁵²

    /// Largest `|ours − f64::sin_cos|` over random anchors in [−4, 4] and steps up to the
    /// maximum, for the results and for the step's own `(sin δ, cos δ)`.
    fn worst_errors<const DEGREE: usize>(rng: &mut ChaCha8Rng) -> (f64, f64) {
        let max = angle_addition_max_step(DEGREE);
        let (mut result, mut step) = (0.0_f64, 0.0_f64);
        for k in 0..200_000 {
            let theta: f64 = rng.random_range(-4.0..4.0);
            // Every tenth step at the maximum itself.
            let delta = if k % 10 == 0 {
                max.copysign(theta)
            } else {
                rng.random_range(-max..max)
            };
            // The step as callers form it: the difference of two angles (exact here).
            let target = theta + delta;
            let delta = target - theta;
            let (s, c) = sin_cos_by_angle_addition::<DEGREE>(theta.sin_cos(), delta);
            let (s0, c0) = target.sin_cos();
            result = result.max((s - s0).abs()).max((c - c0).abs());
            let (sd, cd) = sin_cos_by_angle_addition::<DEGREE>((0.0, 1.0), delta);
            let (sd0, cd0) = delta.sin_cos();
            step = step.max((sd - sd0).abs()).max((cd - cd0).abs());
        }
        (result, step)
    }

    /// The documented bound: from an exact anchor within an ulp of 1 of `f64::sin_cos(θ + δ)`,
    /// the series within half of that of `f64::sin_cos(δ)`, at every degree.
    #[test]
    fn angle_addition_is_within_an_ulp_of_sin_cos() {
        let mut rng = ChaCha8Rng::seed_from_u64(0xadd);
        for (degree, (result, step)) in [
            (3, worst_errors::<3>(&mut rng)),
            (6, worst_errors::<6>(&mut rng)),
            (8, worst_errors::<8>(&mut rng)),
        ] {
            assert!(result <= ULP_OF_ONE, "degree {degree}: {result:e}");
            assert!(step <= 0.5 * ULP_OF_ONE, "degree {degree}: {step:e}");
        }
    }

    /// Beyond the maximum step the truncation shows: at five times the step of degree 3,
    /// `cos δ` misses `δ⁴/4! = 2.6e-15` (a dozen ulps of 1).
    #[test]
    fn beyond_the_maximum_step_the_series_is_truncated() {
        let delta = 5.0 * angle_addition_max_step(3);
        let (_, cd) = sin_cos_by_angle_addition::<3>((0.0, 1.0), delta);
        let missing = delta.powi(4) / 24.0;
        let error = delta.cos() - cd;
        assert!((error - missing).abs() < 0.1 * missing, "{error:e}");
    }

    /// The sum formula on exact quarter turns: exact results.
    #[test]
    fn sum_of_quarter_turns_is_exact() {
        let quarter = (1.0, 0.0);
        assert_eq!(sin_cos_of_sum(quarter, quarter), (0.0, -1.0));
        assert_eq!(sin_cos_of_sum((0.0, -1.0), quarter), (-1.0, 0.0));
        assert_eq!(sin_cos_of_sum((0.6, 0.8), (0.0, 1.0)), (0.6, 0.8));
    }
}
