//! The steady state of a Kalman filter's covariance: the discrete algebraic Riccati equation
//! (DARE) of the prior covariance,
//!
//! ```text
//! P = F P Fᵀ − F P Hᵀ (H P Hᵀ + R)⁻¹ H P Fᵀ + Q,
//! ```
//!
//! solved by the structure-preserving doubling algorithm (SDA; Chu, Fan, Lin 2005), the dual
//! of the control DARE with `A = Fᵀ`, `B = Hᵀ`:
//!
//! ```text
//! A₀ = Fᵀ, G₀ = Hᵀ R⁻¹ H, H₀ = Q;   W = I + G_k H_k,
//! A_{k+1} = A_k W⁻¹ A_k,   G_{k+1} = G_k + A_k W⁻¹ G_k A_kᵀ,   H_{k+1} = H_k + A_kᵀ H_k W⁻¹ A_k,
//! ```
//!
//! `H_k → P` quadratically (iteration k covers `2^k` filter steps). The posterior covariance
//! (what the estimators report after their update) is `P⁺ = P − P Hᵀ (H P Hᵀ + R)⁻¹ H P`.
//!
//! The caller scales the states (`x̃ = D x`) so that the entries are of one order of magnitude
//! ([`constant_jerk_scaling`]); [`iterate`] is the plain recursion, the tests' oracle.

use nalgebra::DMatrix;

use crate::PlacementError;

/// Largest number of doubling steps (2^60 filter steps: far beyond any convergence).
const MAX_DOUBLINGS: usize = 60;

/// The steady-state prior and posterior covariances `(P, P⁺)` for `(F, Q, H, R)` (R
/// diagonal, given as its diagonal).
///
/// # Errors
/// [`PlacementError::Riccati`] when a step's matrix is singular or the iteration does not
/// converge (an unobservable, unstable mode).
pub fn steady_state(
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &[f64],
) -> Result<(DMatrix<f64>, DMatrix<f64>), PlacementError> {
    let n = f.nrows();
    let mut hr = h.clone();
    for (row, &rv) in r.iter().enumerate() {
        let s = 1.0 / rv;
        hr.row_mut(row).scale_mut(s);
    }
    let mut a = f.transpose();
    let mut g = h.transpose() * &hr;
    let mut x = q.clone();
    let eye = DMatrix::<f64>::identity(n, n);
    for _ in 0..MAX_DOUBLINGS {
        let w = &eye + &g * &x;
        let lu = w.lu();
        let w_inv_a = lu
            .solve(&a)
            .ok_or_else(|| PlacementError::Riccati("singular doubling step".into()))?;
        let w_inv_g = lu
            .solve(&g)
            .ok_or_else(|| PlacementError::Riccati("singular doubling step".into()))?;
        let x_new = &x + a.transpose() * &x * &w_inv_a;
        let g_new = &g + &a * w_inv_g * a.transpose();
        let a_new = &a * &w_inv_a;
        let change = (&x_new - &x).amax();
        let scale = x_new.amax();
        x = (&x_new + x_new.transpose()) * 0.5;
        g = (&g_new + g_new.transpose()) * 0.5;
        a = a_new;
        if !scale.is_finite() {
            return Err(PlacementError::Riccati("diverged".into()));
        }
        if change <= 1e-13 * scale {
            let post = posterior(&x, h, r)?;
            return Ok((x, post));
        }
    }
    Err(PlacementError::Riccati(format!(
        "no convergence in {MAX_DOUBLINGS} doublings"
    )))
}

/// `P⁺ = P − P Hᵀ (H P Hᵀ + R)⁻¹ H P` (symmetrised).
///
/// # Errors
/// [`PlacementError::Riccati`] if `H P Hᵀ + R` is singular.
pub fn posterior(
    p: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &[f64],
) -> Result<DMatrix<f64>, PlacementError> {
    let ph = p * h.transpose();
    let mut s = h * &ph;
    for (i, &rv) in r.iter().enumerate() {
        s[(i, i)] += rv;
    }
    let k_t = s
        .cholesky()
        .ok_or_else(|| PlacementError::Riccati("innovation covariance not positive".into()))?
        .solve(&ph.transpose());
    let post = p - &ph * k_t;
    Ok((&post + post.transpose()) * 0.5)
}

/// The plain recursion (predict, then update) from `p0`, `steps` times: the prior covariance.
///
/// # Errors
/// As [`posterior`].
pub fn iterate(
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
    r: &[f64],
    p0: &DMatrix<f64>,
    steps: usize,
) -> Result<DMatrix<f64>, PlacementError> {
    let mut p = p0.clone();
    for _ in 0..steps {
        let post = posterior(&p, h, r)?;
        p = f * post * f.transpose() + q;
    }
    Ok(p)
}

/// The diagonal of `D` for `n` constant-jerk blocks `[q, q̇, q̈, q⃛]` at step `h`:
/// `(1, h, h², h³)` per block, so that `F̃ = D F D⁻¹` has the entries `1/k!` and the scaled
/// variances are of comparable size.
#[must_use]
pub fn constant_jerk_scaling(n: usize, h: f64) -> Vec<f64> {
    (0..4 * n).map(|k| h.powi((k % 4) as i32)).collect()
}

/// `(D F D⁻¹, D Q D, H D⁻¹)` for the diagonal `d` of `D`.
#[must_use]
pub fn scale(
    d: &[f64],
    f: &DMatrix<f64>,
    q: &DMatrix<f64>,
    h: &DMatrix<f64>,
) -> (DMatrix<f64>, DMatrix<f64>, DMatrix<f64>) {
    let fs = DMatrix::from_fn(f.nrows(), f.ncols(), |r, c| d[r] * f[(r, c)] / d[c]);
    let qs = DMatrix::from_fn(q.nrows(), q.ncols(), |r, c| d[r] * q[(r, c)] * d[c]);
    let hs = DMatrix::from_fn(h.nrows(), h.ncols(), |r, c| h[(r, c)] / d[c]);
    (fs, qs, hs)
}

/// `D⁻¹ P D⁻¹`: a scaled covariance back in the original units.
#[must_use]
pub fn unscale(d: &[f64], p: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(p.nrows(), p.ncols(), |r, c| p[(r, c)] / (d[r] * d[c]))
}
