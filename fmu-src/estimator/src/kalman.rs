//! Kalman-filter building blocks shared by the linear KFs and the EKF chain.
//!
//! Notation (textbook, as in the crate doc): state `x`, covariance `P`, measurement matrix `H`
//! (or the Jacobian of the measurement function for the EKF), measurement noise `R`
//! (diagonal here), innovation `ν = y − h(x)`, innovation covariance `S = H P Hᵀ + R`,
//! gain `K = P Hᵀ S⁻¹`, normalised innovation squared `NIS = νᵀ S⁻¹ ν`.

// Numerical code indexes several parallel per-joint / per-state arrays with one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::discrete::DiscreteModel;

/// Why a measurement update was not applied (the state is left untouched).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum UpdateError {
    /// The innovation covariance `S` was not positive definite (Cholesky failed).
    #[error("innovation covariance is not positive definite")]
    SingularInnovation,
    /// The update produced a non-finite state or covariance.
    #[error("update produced a non-finite state or covariance")]
    NonFinite,
}

/// Outcome of a successful update.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UpdateOutcome {
    /// Normalised innovation squared `νᵀ S⁻¹ ν` (χ² with `M` degrees of freedom if consistent).
    pub nis: f64,
    /// Degrees of freedom of the update (the measurement dimension `M`).
    pub dof: usize,
}

/// Measurement update in Joseph form, `P⁺ = (I − K H) P (I − K H)ᵀ + K R Kᵀ`, with a diagonal
/// `R = diag(r_diag)`. `x` and `P` are updated in place only on success; `P` is symmetrised.
///
/// `innovation` is `ν = y − h(x⁻)`; for a linear model `h(x) = H x`.
pub fn joseph_update<const NX: usize, const M: usize>(
    x: &mut SVector<f64, NX>,
    p: &mut SMatrix<f64, NX, NX>,
    h: &SMatrix<f64, M, NX>,
    innovation: &SVector<f64, M>,
    r_diag: &SVector<f64, M>,
) -> Result<UpdateOutcome, UpdateError> {
    let pht: SMatrix<f64, NX, M> = *p * h.transpose();
    let mut s: SMatrix<f64, M, M> = h * pht;
    for k in 0..M {
        s[(k, k)] += r_diag[k];
    }
    let chol = s.cholesky().ok_or(UpdateError::SingularInnovation)?;
    // K = P Hᵀ S⁻¹  ⇔  S Kᵀ = H P (S symmetric).
    let k_gain: SMatrix<f64, NX, M> = chol.solve(&pht.transpose()).transpose();
    let whitened = chol.l().solve_lower_triangular(innovation);
    let nis = whitened.map_or(f64::NAN, |w| w.norm_squared());
    let a: SMatrix<f64, NX, NX> = SMatrix::<f64, NX, NX>::identity() - k_gain * h;
    let kr: SMatrix<f64, NX, M> = SMatrix::<f64, NX, M>::from_fn(|i, j| k_gain[(i, j)] * r_diag[j]);
    let mut p_new = a * *p * a.transpose() + kr * k_gain.transpose();
    symmetrise(&mut p_new);
    let x_new = *x + k_gain * innovation;
    if !(nis.is_finite()
        && x_new.iter().all(|v| v.is_finite())
        && p_new.iter().all(|v| v.is_finite()))
    {
        return Err(UpdateError::NonFinite);
    }
    *x = x_new;
    *p = p_new;
    Ok(UpdateOutcome { nis, dof: M })
}

/// Scalar measurement update in Joseph form, the core of the sequential (row-by-row) update.
///
/// For one measurement row `h` with variance `r`, given `u = P h` and `s = hᵀ P h + r`, the gain
/// is `k = u / s` and the Joseph form `(I − k hᵀ) P (I − k hᵀ)ᵀ + r k kᵀ` is evaluated in its
/// expanded form `P − k uᵀ − u kᵀ + s k kᵀ = P − k wᵀ − w kᵀ`, `w = u − (s/2) k` — the same
/// polynomial in `k` for any gain, hence first-order insensitive to gain errors like the
/// product form. Only the upper triangle is computed and then mirrored, so the result is
/// exactly symmetric. `x ← x + k ν`.
///
/// With a diagonal `R`, rows processed one after the other (each with the innovation
/// re-linearised as `ν_j − h_j (x − x⁻)`) give exactly the batch update, and
/// `Σ ν_j² / s_j` is the batch NIS (the sequential form factors `S = L D Lᵀ`).
///
/// Returns this row's `ν² / s`.
#[inline]
pub fn joseph_scalar_core<const N: usize>(
    x: &mut [f64; N],
    p: &mut [[f64; N]; N],
    u: &[f64; N],
    s: f64,
    nu: f64,
) -> f64 {
    let inv_s = 1.0 / s;
    let k: [f64; N] = std::array::from_fn(|i| u[i] * inv_s);
    let half_s = 0.5 * s;
    let w: [f64; N] = std::array::from_fn(|i| u[i] - half_s * k[i]);
    for i in 0..N {
        x[i] += k[i] * nu;
    }
    // p[c][r] is P(r, c) (column-major, as nalgebra stores it); upper triangle r ≤ c.
    for c in 0..N {
        for r in 0..=c {
            p[c][r] -= k[r] * w[c] + w[r] * k[c];
        }
    }
    mirror_upper(p);
    nu * nu * inv_s
}

/// Copy the upper triangle of a column-major square array onto its lower triangle.
#[inline]
pub fn mirror_upper<const N: usize>(p: &mut [[f64; N]; N]) {
    for c in 0..N {
        for r in (c + 1)..N {
            p[c][r] = p[r][c];
        }
    }
}

/// Replace `P` by `(P + Pᵀ) / 2`.
pub fn symmetrise<const N: usize>(p: &mut SMatrix<f64, N, N>) {
    let a = &mut p.data.0;
    for c in 0..N {
        for r in (c + 1)..N {
            let m = 0.5 * (a[c][r] + a[r][c]);
            a[c][r] = m;
            a[r][c] = m;
        }
    }
}

/// Linear Kalman filter of one joint on an N-state chain of integrators with the encoder alone
/// (paper eq. 1 for N = 4, the constant-acceleration baseline for N = 3).
///
/// Measurement: `y = c x + v`, `v ~ N(0, σ_q²)`, where `c = [1, −τ, τ², −τ³, …]` models the
/// encoder's first-order low-pass of time constant `τ` to first order in its steady-state
/// response to a polynomial (`τ = 0` gives the plain `y = q + v`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct IntegratorKf<const N: usize> {
    /// State estimate `x = [q, q̇, q̈, …]`.
    pub x: SVector<f64, N>,
    /// State covariance `P`.
    pub p: SMatrix<f64, N, N>,
    /// Cached `F(h)`, `Q(h, S)`.
    model: DiscreteModel<N>,
    /// Measurement row `H = c`.
    h_row: SMatrix<f64, 1, N>,
    /// Measurement variance `R = σ_q²`.
    r: f64,
}

/// The paper's constant-jerk KF (eq. 1): `x = [q, q̇, q̈, q⃛]`, white snap.
pub type ConstantJerkKf = IntegratorKf<4>;
/// Constant-acceleration KF baseline: `x = [q, q̇, q̈]`, white jerk.
pub type ConstantAccelerationKf = IntegratorKf<3>;

/// Encoder measurement row `[1, −τ, τ², −τ³, …]` (steady-state response of `1/(1 + τ s)` to a
/// polynomial of degree `N − 1`).
#[must_use]
pub fn encoder_row<const N: usize>(tau: f64) -> SMatrix<f64, 1, N> {
    SMatrix::<f64, 1, N>::from_fn(|_, j| (-tau).powi(j as i32))
}

impl<const N: usize> IntegratorKf<N> {
    /// A filter with white-noise density `s` on the last state, encoder standard deviation
    /// `sigma_q`, encoder low-pass time constant `tau` and initial state/covariance.
    #[must_use]
    pub fn new(
        s: f64,
        sigma_q: f64,
        tau: f64,
        x0: SVector<f64, N>,
        p0: SMatrix<f64, N, N>,
    ) -> Self {
        Self {
            x: x0,
            p: p0,
            model: DiscreteModel::new(s),
            h_row: encoder_row::<N>(tau),
            r: sigma_q * sigma_q,
        }
    }

    /// Re-initialise the state and covariance (the model is kept).
    pub fn reset(&mut self, x0: SVector<f64, N>, p0: SMatrix<f64, N, N>) {
        self.x = x0;
        self.p = p0;
    }

    /// Time update over `h`: `x ← F x`, `P ← F P Fᵀ + Q`, with `F` upper triangular with a
    /// unit diagonal (its ones are not multiplied) and `P` formed on its upper triangle, then
    /// mirrored.
    pub fn predict(&mut self, h: f64) {
        let (f, q) = self.model.matrices(h);
        let f = f.data.0; // f[c][r] = F(r, c)
        let q = q.data.0;
        // F v: row r is v_r + Σ_{c > r} F(r, c) v_c.
        let apply = |v: &[f64; N]| -> [f64; N] {
            std::array::from_fn(|r| {
                let mut acc = v[r];
                for c in (r + 1)..N {
                    acc += f[c][r] * v[c];
                }
                acc
            })
        };
        let x = &mut self.x.data.0[0];
        *x = apply(x);
        let p = &mut self.p.data.0; // p[c][r] = P(r, c), symmetric
        // G = F P column by column, then (G Fᵀ)(r, c) = G(r, c) + Σ_{j > c} G(r, j) F(c, j).
        let g: [[f64; N]; N] = std::array::from_fn(|c| apply(&p[c]));
        for c in 0..N {
            for r in 0..=c {
                let mut acc = q[c][r] + g[c][r];
                for j in (c + 1)..N {
                    acc += g[j][r] * f[j][c];
                }
                p[c][r] = acc;
            }
        }
        mirror_upper(p);
    }

    /// Measurement update with encoder reading `y` (Joseph form, [`joseph_scalar_core`]: the
    /// scalar case of [`joseph_update`]). `x` and `P` change only on success.
    pub fn update(&mut self, y: f64) -> Result<UpdateOutcome, UpdateError> {
        let h = &self.h_row.data.0; // h[c][0] = H(0, c)
        let (mut x, mut p) = (self.x.data.0[0], self.p.data.0);
        let hx = (0..N).fold(0.0, |acc, c| acc + h[c][0] * x[c]);
        let nu = y - hx;
        // u = P hᵀ, s = h u + r.
        let u: [f64; N] =
            std::array::from_fn(|i| (0..N).fold(0.0, |acc, c| acc + p[c][i] * h[c][0]));
        let s = (0..N).fold(0.0, |acc, c| acc + h[c][0] * u[c]) + self.r;
        if !(s > 0.0 && s.is_finite()) {
            return Err(UpdateError::SingularInnovation);
        }
        let nis = joseph_scalar_core(&mut x, &mut p, &u, s, nu);
        if !(nis.is_finite()
            && x.iter().all(|v| v.is_finite())
            && p.iter().flatten().all(|v| v.is_finite()))
        {
            return Err(UpdateError::NonFinite);
        }
        self.x.data.0[0] = x;
        self.p.data.0 = p;
        Ok(UpdateOutcome { nis, dof: 1 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector4};

    /// Textbook (non-Joseph) form as an independent second algorithm.
    fn simple_update(
        x: &Vector4<f64>,
        p: &Matrix4<f64>,
        y: f64,
        r: f64,
    ) -> (Vector4<f64>, Matrix4<f64>) {
        let h = nalgebra::RowVector4::new(1.0, 0.0, 0.0, 0.0);
        let s = (h * p * h.transpose())[0] + r;
        let k = p * h.transpose() / s;
        (x + k * (y - x[0]), (Matrix4::identity() - k * h) * p)
    }

    /// The sequential scalar Joseph update equals the batch product-form Joseph update
    /// (diagonal R), state, covariance and NIS, on random SPD covariances and rows.
    #[test]
    fn sequential_scalar_joseph_equals_batch_joseph() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        for _ in 0..500 {
            let a = SMatrix::<f64, 7, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let p0 = a * a.transpose() + SMatrix::<f64, 7, 7>::identity() * 0.1;
            let h = SMatrix::<f64, 4, 7>::from_fn(|_, _| rng.random_range(-2.0..2.0));
            let nu = SVector::<f64, 4>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let r = SVector::<f64, 4>::from_fn(|_, _| rng.random_range(0.01..1.0));
            let x0 = SVector::<f64, 7>::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let (mut xb, mut pb) = (x0, p0);
            let batch = joseph_update(&mut xb, &mut pb, &h, &nu, &r).expect("batch");
            let (mut xs, mut ps) = (x0.data.0[0], p0.data.0);
            let mut nis = 0.0;
            for j in 0..4 {
                let pm = SMatrix::<f64, 7, 7>::from(ps);
                let hj = h.row(j).transpose();
                let u = pm * hj;
                let s = hj.dot(&u) + r[j];
                let dx = SVector::<f64, 7>::from(xs) - x0;
                let nu_j = nu[j] - hj.dot(&dx);
                nis += joseph_scalar_core(&mut xs, &mut ps, &u.data.0[0], s, nu_j);
            }
            let ps = SMatrix::<f64, 7, 7>::from(ps);
            assert!(
                (ps - ps.transpose()).abs().max() == 0.0,
                "exactly symmetric"
            );
            let scale = p0.abs().max();
            assert!(
                (ps - pb).abs().max() < 1e-10 * scale,
                "{}",
                (ps - pb).abs().max()
            );
            assert!((SVector::<f64, 7>::from(xs) - xb).abs().max() < 1e-10);
            assert!((nis - batch.nis).abs() < 1e-9 * batch.nis.max(1.0));
        }
    }

    #[test]
    fn joseph_equals_textbook_update_for_optimal_gain() {
        let p = Matrix4::new(
            2.0, 0.3, 0.1, 0.0, //
            0.3, 1.0, 0.2, 0.1, //
            0.1, 0.2, 3.0, 0.4, //
            0.0, 0.1, 0.4, 5.0,
        );
        let x = Vector4::new(0.1, -0.2, 0.3, 1.0);
        let mut kf = ConstantJerkKf::new(1.0, 0.5, 0.0, x, p);
        let out = kf.update(1.7).expect("update");
        let (x2, p2) = simple_update(&x, &p, 1.7, 0.25);
        assert!((kf.x - x2).abs().max() < 1e-12);
        assert!((kf.p - p2).abs().max() < 1e-12);
        // NIS = ν² / S with S = P₀₀ + R.
        assert!((out.nis - (1.6f64).powi(2) / 2.25).abs() < 1e-12);
    }

    /// Noise-free samples of a polynomial of degree ≤ 3: the constant-jerk model is exact, so
    /// the estimates converge to the analytic derivatives.
    #[test]
    fn constant_jerk_kf_converges_on_cubic() {
        let (c0, c1, c2, c3) = (0.3, -0.7, 1.9, 2.0);
        let qf = |t: f64| c0 + c1 * t + c2 * t * t + c3 * t * t * t;
        let qdf = |t: f64| c1 + 2.0 * c2 * t + 3.0 * c3 * t * t;
        let qddf = |t: f64| 2.0 * c2 + 6.0 * c3 * t;
        let h = 1e-3;
        let p0 = Matrix4::from_diagonal(&Vector4::new(1e-6, 1.0, 100.0, 1e4));
        let mut kf = ConstantJerkKf::new(1e3, 1e-4, 0.0, Vector4::new(qf(0.0), 0.0, 0.0, 0.0), p0);
        let n = 5000;
        for k in 1..=n {
            kf.predict(h);
            kf.update(qf(k as f64 * h)).expect("update");
        }
        let t = n as f64 * h;
        assert!((kf.x[0] - qf(t)).abs() < 1e-9, "q {}", kf.x[0] - qf(t));
        assert!((kf.x[1] - qdf(t)).abs() < 1e-6, "qd {}", kf.x[1] - qdf(t));
        assert!(
            (kf.x[2] - qddf(t)).abs() < 1e-4,
            "qdd {}",
            kf.x[2] - qddf(t)
        );
        assert!(
            (kf.x[3] - 6.0 * c3).abs() < 1e-3,
            "qddd {}",
            kf.x[3] - 6.0 * c3
        );
    }

    /// With the encoder low-pass modelled, the KF recovers the unfiltered cubic from samples of
    /// the exactly low-passed signal (steady state of 1/(1+τs) on a cubic: q − τq̇ + τ²q̈ − τ³q⃛).
    #[test]
    fn lag_model_recovers_derivatives_behind_first_order_lowpass() {
        let tau = 1.0 / (2.0 * std::f64::consts::PI * 300.0);
        let (c1, c2, c3) = (0.5, -1.0, 2.0);
        let qf = |t: f64| c1 * t + c2 * t * t + c3 * t * t * t;
        let qdf = |t: f64| c1 + 2.0 * c2 * t + 3.0 * c3 * t * t;
        // Exact low-pass output by fine forward integration of τ ẏ = q − y from y = q(0).
        let h = 1e-3;
        let sub = 2000;
        let mut y = 0.0;
        let p0 = Matrix4::from_diagonal(&Vector4::new(1e-6, 1.0, 100.0, 1e4));
        let mut kf = ConstantJerkKf::new(1e3, 1e-5, tau, Vector4::zeros(), p0);
        let mut plain = ConstantJerkKf::new(1e3, 1e-5, 0.0, Vector4::zeros(), p0);
        let n = 3000;
        for k in 1..=n {
            for m in 0..sub {
                // RK2 (midpoint) on τ ẏ = q(t) − y.
                let t0 = (k - 1) as f64 * h + m as f64 * h / sub as f64;
                let dt = h / sub as f64;
                let k1 = (qf(t0) - y) / tau;
                let k2 = (qf(t0 + 0.5 * dt) - (y + 0.5 * dt * k1)) / tau;
                y += dt * k2;
            }
            kf.predict(h);
            kf.update(y).expect("update");
            plain.predict(h);
            plain.update(y).expect("update");
        }
        let t = n as f64 * h;
        let err_lag = (kf.x[1] - qdf(t)).abs();
        let err_plain = (plain.x[1] - qdf(t)).abs();
        assert!(err_lag < 1e-5, "lag-modelled q̇ error {err_lag}");
        assert!(
            err_plain > 100.0 * err_lag,
            "plain {err_plain} vs lag {err_lag}"
        );
    }
}
