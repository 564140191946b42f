//! Exact discretisation of a chain of integrators driven by white noise.
//!
//! The continuous model is `ẋ = A x + G w` with `A` the N×N chain of integrators (ones on the
//! superdiagonal), `G = e_N` (the noise drives the last state) and `w` white noise of (two-sided)
//! power spectral density `S`. For the paper's constant-jerk model (eq. 1) N = 4,
//! `x = [q, q̇, q̈, q⃛]` and `w` is the snap; for the constant-acceleration baseline N = 3 and
//! `w` is the jerk.
//!
//! Closed forms (0-based indices i, j < N):
//! - `F = exp(A h)`: `F_ij = h^(j−i) / (j−i)!` for `j ≥ i`, else 0;
//! - `Q = ∫₀ʰ exp(A τ) G S Gᵀ exp(A τ)ᵀ dτ`:
//!   `Q_ij = S · h^(2N−1−i−j) / ((N−1−i)! (N−1−j)! (2N−1−i−j))`.
//!
//! The unit tests check both against the matrix exponential and Van Loan's method.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

/// `k!` for the small `k` used here, as `f64`.
fn factorial(k: usize) -> f64 {
    (1..=k).fold(1.0, |acc, v| acc * v as f64)
}

/// `F = exp(A h)` for the N-state chain of integrators.
#[must_use]
pub fn transition<const N: usize>(h: f64) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| {
        if j >= i {
            h.powi((j - i) as i32) / factorial(j - i)
        } else {
            0.0
        }
    })
}

/// Process-noise covariance `Q` of the N-state chain of integrators for white noise of
/// density `s` on the last state's derivative, over a step `h` (closed form, see module doc).
#[must_use]
pub fn process_noise<const N: usize>(h: f64, s: f64) -> SMatrix<f64, N, N> {
    SMatrix::<f64, N, N>::from_fn(|i, j| {
        let p = 2 * N - 1 - i - j;
        s * h.powi(p as i32) / (factorial(N - 1 - i) * factorial(N - 1 - j) * p as f64)
    })
}

/// Relative change of `h` below which [`DiscreteModel::matrices`] (and the other per-step
/// caches) reuse their cached matrices: masters' steps `t_{k+1} − t_k` wobble by a few 1e-12
/// relative at t = 20 s; the effect of 1e-9 on F, Q is far under any filter's resolution.
pub const STEP_REUSE_TOLERANCE: f64 = 1e-9;

/// Whether a cache computed for step `cached` serves step `h` (equal within
/// [`STEP_REUSE_TOLERANCE`], relative; a cache for 0 serves nothing).
#[must_use]
pub fn same_step(h: f64, cached: f64) -> bool {
    cached != 0.0 && (h - cached).abs() <= STEP_REUSE_TOLERANCE * cached.abs()
}

/// `F` and `Q` of one step length, recomputed only when `h` changes.
///
/// The cache compares `h` with a relative tolerance of [`STEP_REUSE_TOLERANCE`]: the
/// recomputation happens when the communication step changes, never per step for a constant
/// step, even when the master's steps jitter by an ulp.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct DiscreteModel<const N: usize> {
    /// Step length the matrices belong to \[s\] (0 before the first use: no valid step is 0).
    h: f64,
    /// Noise density `S` the matrices were computed for.
    s: f64,
    /// State transition `F = exp(A h)`.
    f: SMatrix<f64, N, N>,
    /// Process noise `Q(h, S)`.
    q: SMatrix<f64, N, N>,
}

impl<const N: usize> DiscreteModel<N> {
    /// A model with white-noise density `s` on the last state; matrices computed on first use.
    #[must_use]
    pub fn new(s: f64) -> Self {
        Self {
            h: 0.0,
            s,
            f: SMatrix::identity(),
            q: SMatrix::zeros(),
        }
    }

    /// The noise density `S`.
    #[must_use]
    pub fn density(&self) -> f64 {
        self.s
    }

    /// `(F, Q)` for step `h`, recomputed only if `h` differs from the cached step by more than
    /// [`STEP_REUSE_TOLERANCE`] (relative): masters compute steps as `t_{k+1} − t_k`, which
    /// jitter by an ulp around a constant step; such a step reuses the cached matrices.
    pub fn matrices(&mut self, h: f64) -> (&SMatrix<f64, N, N>, &SMatrix<f64, N, N>) {
        if !same_step(h, self.h) {
            self.h = h;
            self.f = transition::<N>(h);
            self.q = process_noise::<N>(h, self.s);
        }
        (&self.f, &self.q)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, SMatrix};

    /// Continuous A of the N-chain.
    fn a_matrix<const N: usize>() -> SMatrix<f64, N, N> {
        SMatrix::<f64, N, N>::from_fn(|i, j| if j == i + 1 { 1.0 } else { 0.0 })
    }

    /// Van Loan (1978): exp([[−A, G S Gᵀ], [0, Aᵀ]] h) = [[·, F⁻¹Q], [0, Fᵀ]], so Q = F · (F⁻¹Q).
    ///
    /// Computed in the scaled coordinates `z = T x`, `T = diag(h⁻³, h⁻², h⁻¹, 1)`, where every
    /// entry of `Q_z = T Q T` has the same magnitude (`A_z h` is the unit nilpotent matrix), so
    /// the matrix exponential is accurate entry by entry; then `Q = T⁻¹ Q_z T⁻¹`.
    fn van_loan_4(h: f64, s: f64) -> (Matrix4<f64>, Matrix4<f64>) {
        let t = nalgebra::Vector4::new(h.powi(-3), h.powi(-2), h.powi(-1), 1.0);
        let t_inv = t.map(|v| 1.0 / v);
        let a_z = Matrix4::from_diagonal(&t) * a_matrix::<4>() * Matrix4::from_diagonal(&t_inv);
        let mut m = SMatrix::<f64, 8, 8>::zeros();
        m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(-a_z));
        m[(3, 7)] = s; // G = T e₄ = e₄
        m.fixed_view_mut::<4, 4>(4, 4).copy_from(&a_z.transpose());
        let e = (m * h).exp();
        let f_z = e.fixed_view::<4, 4>(4, 4).transpose();
        let q_z = f_z * e.fixed_view::<4, 4>(0, 4);
        let back = Matrix4::from_diagonal(&t_inv);
        (back * f_z * Matrix4::from_diagonal(&t), back * q_z * back)
    }

    /// Van Loan without scaling (accurate only where h is not small).
    fn van_loan_4_unscaled(h: f64, s: f64) -> Matrix4<f64> {
        let a = a_matrix::<4>();
        let mut m = SMatrix::<f64, 8, 8>::zeros();
        m.fixed_view_mut::<4, 4>(0, 0).copy_from(&(-a));
        m[(3, 7)] = s;
        m.fixed_view_mut::<4, 4>(4, 4).copy_from(&a.transpose());
        let e = (m * h).exp();
        e.fixed_view::<4, 4>(4, 4).transpose() * e.fixed_view::<4, 4>(0, 4)
    }

    #[test]
    fn transition_equals_matrix_exponential() {
        for &h in &[1e-4, 1e-3, 0.01, 0.37] {
            let f = transition::<4>(h);
            let e = (a_matrix::<4>() * h).exp();
            assert!((f - e).abs().max() < 1e-14, "h = {h}");
            let f3 = transition::<3>(h);
            let e3 = (a_matrix::<3>() * h).exp();
            assert!((f3 - e3).abs().max() < 1e-14, "h = {h}");
        }
    }

    #[test]
    fn closed_form_q_matches_van_loan() {
        for &(h, s) in &[
            (1e-3, 1e5),
            (1e-3, 1e6),
            (2e-3, 3.0),
            (0.05, 1.0),
            (0.5, 7.0),
        ] {
            let q = process_noise::<4>(h, s);
            let (f_vl, q_vl) = van_loan_4(h, s);
            assert!((f_vl - transition::<4>(h)).abs().max() < 1e-12);
            for i in 0..4 {
                for j in 0..4 {
                    let rel = (q[(i, j)] - q_vl[(i, j)]).abs() / q_vl[(i, j)].abs();
                    assert!(
                        rel < 1e-9,
                        "h={h} s={s} Q[{i},{j}] {} vs {}",
                        q[(i, j)],
                        q_vl[(i, j)]
                    );
                }
            }
        }
        for &h in &[0.1, 0.5, 1.0] {
            let q = process_noise::<4>(h, 2.0);
            let q_vl = van_loan_4_unscaled(h, 2.0);
            let rel = ((q - q_vl).abs().max()) / q.abs().max();
            assert!(rel < 1e-10, "unscaled Van Loan, h = {h}: {rel}");
        }
    }

    #[test]
    fn q_matches_numerical_quadrature_for_three_states() {
        // Q = ∫₀ʰ Φ(τ) G S Gᵀ Φ(τ)ᵀ dτ by composite Simpson on a 2-chain-free integrand.
        let (h, s) = (0.2, 2.5);
        let n = 2000;
        let mut acc = SMatrix::<f64, 3, 3>::zeros();
        for k in 0..=n {
            let tau = h * k as f64 / n as f64;
            let w = if k == 0 || k == n {
                1.0
            } else if k % 2 == 1 {
                4.0
            } else {
                2.0
            };
            let phi_g = transition::<3>(tau).column(2).into_owned();
            acc += phi_g * phi_g.transpose() * (w * s);
        }
        acc *= h / (3.0 * n as f64);
        assert!((acc - process_noise::<3>(h, s)).abs().max() < 1e-12);
    }

    #[test]
    fn cache_recomputes_only_on_new_step() {
        let mut m = DiscreteModel::<4>::new(10.0);
        let f1 = *m.matrices(1e-3).0;
        assert!((f1[(0, 1)] - 1e-3).abs() < 1e-18);
        let (f2, q2) = m.matrices(2e-3);
        assert!((f2[(0, 1)] - 2e-3).abs() < 1e-18);
        assert!((q2[(3, 3)] - 10.0 * 2e-3).abs() < 1e-15);
    }
}
