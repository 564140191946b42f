//! `tanh` for the smooth Coulomb friction `F_c tanh(θ̇ / v_s)`, inlined: fdlibm's algorithm
//! (`s_tanh.c` on `s_expm1.c`, the C library's on Linux), without the call into the C library
//! and with the saturated tails returned at once. Within three ulps (3.3e−16 relative) of
//! `f64::tanh` (a test checks it: glibc runs the same algorithm on an `expm1` compiled with
//! fused multiply-adds, whose last bit `−t / (t + 2)` amplifies up to ~2.5×); bit for bit the
//! same where the tails saturate. In the friction term that is ≤ 4e−15 Nm.
//!
//! The algorithm and its constants (bit for bit) are fdlibm's: Copyright © 1993 by Sun
//! Microsystems, Inc. Developed at SunPro, a Sun Microsystems, Inc. business. Permission to
//! use, copy, modify, and distribute this software is freely granted, provided that this
//! notice is preserved.

/// `|x|` from which `tanh x` rounds to `±1`: `1 − tanh x = 2 / (e^{2x} + 1) < 2 e^{−38.2}
/// ≈ 2.6e−17` for `x ≥ 19.1`, below half the spacing of the doubles under 1 (2⁻⁵⁴ ≈ 5.6e−17),
/// so the correctly rounded result is exactly ±1 (fdlibm returns it from 22 on and computes
/// it below).
pub(crate) const TANH_SATURATION: f64 = 19.1;

/// `tanh x = −t / (t + 2)`, `t = expm1(−2|x|)`, with the sign of `x`; `±1` for
/// `|x| ≥ 19.1`; NaN gives NaN. Branch-free (the saturation is a bit mask, not a branch), so
/// that [`tanh_lanes`] runs the lanes side by side.
#[inline(always)]
pub(crate) fn tanh(x: f64) -> f64 {
    let a = x.abs();
    let saturated = a >= TANH_SATURATION;
    // −2|x| is exact; clamped where the result is ±1 anyway (NaN stays NaN).
    let y = -2.0 * a.min(TANH_SATURATION);
    let y = if a.is_nan() { a } else { y };
    let t = expm1_nonpositive(y);
    let z = -t / (t + 2.0);
    let mask = u64::from(saturated).wrapping_neg();
    let z = f64::from_bits((z.to_bits() & !mask) | (1.0_f64.to_bits() & mask));
    z.copysign(x)
}

/// [`tanh`] of every lane: straight-line code over the lanes, which the compiler interleaves
/// and vectorises (each `tanh` alone is a ~120-cycle chain of dependent operations).
#[inline(always)]
pub(crate) fn tanh_lanes<const L: usize>(x: &[f64; L]) -> [f64; L] {
    let mut out = [0.0; L];
    for i in 0..L {
        out[i] = tanh(x[i]);
    }
    out
}

/// `eʸ − 1` for `−38.2 ≤ y ≤ 0` (and NaN), branch-free: `y = k ln 2 + r`, `|r| ≤ ln 2 / 2`
/// (k rounded to nearest, `ln 2` in two parts so that `k · LN2_HI` is exact), fdlibm's
/// rational approximation of `expm1(r)`, the reduction's rounding error `c` carried to first
/// order (`expm1(r + c) ≈ expm1(r) + c (1 + expm1(r))`), and
/// `expm1(y) = 2^k expm1(r) + (2^k − 1)`, where the scaling and `2^k − 1` are exact.
#[inline(always)]
fn expm1_nonpositive(y: f64) -> f64 {
    const LN2_HI: f64 = 6.931_471_803_691_238e-1; // 0x3fe62e42_fee00000: 32 significant bits
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10; // 0x3dea39ef_35793c76
    const INV_LN2: f64 = std::f64::consts::LOG2_E;
    // 1.5 · 2⁵²: (v + SHIFT) − SHIFT rounds v to the nearest integer.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    const Q1: f64 = -3.333_333_333_333_313e-2;
    const Q2: f64 = 1.587_301_587_254_814_6e-3;
    const Q3: f64 = -7.936_507_578_674_88e-5;
    const Q4: f64 = 4.008_217_827_329_362e-6;
    const Q5: f64 = -2.010_992_181_836_243_7e-7;
    let big = y * INV_LN2 + SHIFT;
    let kf = big - SHIFT;
    let hi = y - kf * LN2_HI;
    let lo = kf * LN2_LO;
    let r = hi - lo;
    let c = (hi - r) - lo;
    // fdlibm's kernel: expm1(r) = r − (r E − r²/2).
    let hfx = 0.5 * r;
    let hxs = r * hfx;
    let r1 = 1.0 + hxs * (Q1 + hxs * (Q2 + hxs * (Q3 + hxs * (Q4 + hxs * Q5))));
    let t = 3.0 - r1 * hfx;
    let e = hxs * ((r1 - t) / (6.0 - r * t));
    let p = r - (r * e - hxs);
    let p = p + c * (1.0 + p);
    // 2^k, k in −56..=0: the low bits of `big` hold k (its spacing is 1), so the biased
    // exponent k + 1023 is in its low 12 bits (for NaN the bits are garbage, p is NaN).
    let two_k = f64::from_bits(big.to_bits().wrapping_add(1023) << 52);
    p * two_k + (two_k - 1.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Distance in ulps between two doubles of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    /// Within three ulps of the C library's `tanh` (glibc's: the same algorithm on an `expm1`
    /// built with fused multiply-adds, so the two differ by the last bit of `expm1`, which
    /// `−t / (t + 2)` amplifies up to ~2.5×) on random arguments over every branch (tiny,
    /// below 1, up to the saturation, beyond), densely around the branch points, and bit for
    /// bit at the saturated tails and the special values.
    #[test]
    fn tanh_is_within_three_ulps_of_the_c_library() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x7a);
        let mut args: Vec<f64> = Vec::new();
        for _ in 0..300_000 {
            args.push(rng.random_range(-25.0..25.0));
            args.push(rng.random_range(-1.5..1.5));
            // Log-uniform magnitudes 1e-20 .. 1e2.
            let m = 10f64.powf(rng.random_range(-20.0..2.0));
            args.push(if rng.random::<bool>() { m } else { -m });
        }
        let ln2 = std::f64::consts::LN_2;
        // Branch points of tanh (1, the saturation) and of expm1 at ±2x (k = ±1, ±2, 20, 56).
        for p in [
            1.0,
            TANH_SATURATION,
            0.25 * ln2,
            0.75 * ln2,
            10.0 * ln2,
            19.5 * ln2,
            2f64.powi(-55),
        ] {
            let mut x = p;
            let mut y = p;
            for _ in 0..2000 {
                args.extend([x, -x, y, -y]);
                x = x.next_up();
                y = y.next_down();
            }
        }
        args.extend([0.0, -0.0, 1e-300, 5e-324, f64::INFINITY, f64::NEG_INFINITY]);
        let (mut worst, mut exact) = (0, 0);
        for &x in &args {
            let (ours, libm) = (tanh(x), x.tanh());
            assert_eq!(
                ours.is_sign_negative(),
                libm.is_sign_negative(),
                "x = {x:e}"
            );
            let d = ulps(ours, libm);
            assert!(d <= 3, "x = {x:e}: {ours:e} vs {libm:e}");
            if x.abs() >= TANH_SATURATION || x.abs() < 1e-300 {
                assert_eq!(ours.to_bits(), libm.to_bits(), "x = {x:e}");
            }
            worst = worst.max(d);
            exact += usize::from(d == 0);
        }
        println!(
            "tanh: {exact} of {} bit for bit, worst {worst} ulp",
            args.len()
        );
        assert!(tanh(f64::NAN).is_nan());
    }
}
