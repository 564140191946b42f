//! `estimator::smoother::RtsSmoother` against an independent oracle.
//!
//! A seeded linear-Gaussian constant-jerk system (D = 4 per block, blocks with different snap
//! densities `S`, position measurements with noise, steps alternating 1 ms and 0.5 ms) is
//! filtered by a plain Kalman filter written here; its posteriors are pushed into the smoother.
//! The oracle is the batch smoother: the exact posterior mean and covariance of every state
//! given all measurements, from one dense whitened least-squares problem over the stacked
//! trajectory (prior on `x_0`, dynamics residuals weighted by `Q_k^{-1/2}`, measurement
//! residuals by `R^{-1/2}`), solved by a dense Householder QR factorisation (covariance
//! `U⁻¹U⁻ᵀ` with the triangular factor U). Nothing of the smoother (no gain, no recursion) is
//! used by the oracle.

// Numerical code indexes several parallel per-step / per-block arrays with one index.
#![allow(clippy::needless_range_loop)]

use std::time::Instant;

use estimator::discrete::{process_noise, transition};
use estimator::smoother::RtsSmoother;
use nalgebra::{DMatrix, DVector, Matrix4, RowVector4, Vector4};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// Position measurement noise σ \[rad\].
const SIGMA: f64 = 1e-4;
/// Snap densities of the two blocks of the oracle tests.
const S2: [f64; 2] = [1e3, 1e5];
/// Relative tolerance of the smoother against the batch oracle (errors normalised by the
/// oracle's standard deviations, see [`compare`]).
const TOL: f64 = 1e-6;

/// The prior `(m₀, P₀)` of the states at step 0.
fn prior() -> (Vector4<f64>, Matrix4<f64>) {
    (
        Vector4::new(0.1, 0.5, -1.0, 3.0),
        Matrix4::from_diagonal(&Vector4::new(1e-6, 1e-2, 1.0, 1e2)),
    )
}

/// The prior a filter re-initialised at step k > 0 starts from: `P₀` around the true state
/// plus a fixed offset of about one standard deviation (a plausible re-initialisation).
fn reset_prior(run: &Run, b: usize, k: usize) -> (Vector4<f64>, Matrix4<f64>) {
    let (m0, p0) = prior();
    if k == 0 {
        return (m0, p0);
    }
    let sd = p0.diagonal().map(f64::sqrt);
    let offset = Vector4::new(0.5, -0.3, 0.8, -1.2).component_mul(&sd);
    (run.truth[k][b] + offset, p0)
}

/// Per-step `(x, P)` of one block.
type Posteriors = Vec<(Vector4<f64>, Matrix4<f64>)>;

/// Step `h_k` from step k−1 to step k (h_0 unused): 1 ms and 0.5 ms alternately.
fn step(k: usize) -> f64 {
    if k % 2 == 1 { 1e-3 } else { 5e-4 }
}

/// A simulated record: times, true states `truth[k][b]`, measurements `y[k][b]`, and the
/// drawn noises (process noise `w[k][b]` with `x_k = F_k x_{k−1} + w_k`, `w[0]` zero;
/// measurement noise `v[k][b]` with `y_k = q_k + v_k`).
struct Run {
    s: Vec<f64>,
    t: Vec<f64>,
    truth: Vec<Vec<Vector4<f64>>>,
    y: Vec<Vec<f64>>,
    w: Vec<Vec<Vector4<f64>>>,
    v: Vec<Vec<f64>>,
}

fn simulate(n: usize, s: &[f64], seed: u64) -> Run {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let normal4 =
        |rng: &mut ChaCha8Rng| Vector4::from_fn(|_, _| rng.sample::<f64, _>(StandardNormal));
    let (m0, p0) = prior();
    let l0 = p0.map(f64::sqrt);
    let mut x: Vec<Vector4<f64>> = s.iter().map(|_| m0 + l0 * normal4(&mut rng)).collect();
    let mut t = Vec::with_capacity(n);
    let mut truth = Vec::with_capacity(n);
    let (mut y, mut w, mut v) = (Vec::new(), Vec::new(), Vec::new());
    let mut time = 0.0;
    for k in 0..n {
        let mut wk = vec![Vector4::zeros(); s.len()];
        if k > 0 {
            let h = step(k);
            time += h;
            let f = transition::<4>(h);
            for (b, xb) in x.iter_mut().enumerate() {
                let l = process_noise::<4>(h, s[b])
                    .cholesky()
                    .expect("Q > 0")
                    .unpack();
                wk[b] = l * normal4(&mut rng);
                *xb = f * *xb + wk[b];
            }
        }
        let vk: Vec<f64> = (0..s.len())
            .map(|_| SIGMA * rng.sample::<f64, _>(StandardNormal))
            .collect();
        t.push(time);
        y.push(x.iter().zip(&vk).map(|(xb, vb)| xb[0] + vb).collect());
        truth.push(x.clone());
        w.push(wk);
        v.push(vk);
    }
    Run {
        s: s.to_vec(),
        t,
        truth,
        y,
        w,
        v,
    }
}

/// A plain Kalman filter of block `b` (Joseph-form update), initialised to [`prior`] at step
/// 0 and re-initialised to [`reset_prior`] at every step in `resets`; the posteriors
/// `(x_{k|k}, P_{k|k})`.
fn kalman(run: &Run, b: usize, resets: &[usize]) -> Posteriors {
    let hrow = RowVector4::new(1.0, 0.0, 0.0, 0.0);
    let mut out = Vec::with_capacity(run.t.len());
    let (mut x, mut p) = prior();
    for k in 0..run.t.len() {
        if k == 0 || resets.contains(&k) {
            (x, p) = reset_prior(run, b, k);
        } else {
            let h = step(k);
            let f = transition::<4>(h);
            x = f * x;
            p = f * p * f.transpose() + process_noise::<4>(h, run.s[b]);
        }
        let pht = p * hrow.transpose();
        let sv = (hrow * pht)[0] + SIGMA * SIGMA;
        let kg = pht / sv;
        let a = Matrix4::identity() - kg * hrow;
        x += kg * (run.y[k][b] - x[0]);
        p = a * p * a.transpose() + kg * kg.transpose() * (SIGMA * SIGMA);
        p = (p + p.transpose()) * 0.5;
        out.push((x, p));
    }
    out
}

/// Batch oracle: the posterior of block `b`'s states at steps `k0..=k1` given the prior on
/// `x_{k0}` ([`reset_prior`]), the dynamics and the measurements `y_{k0..=k1}`: the whitened
/// least-squares problem over the stacked trajectory (prior residual
/// `P₀^{-1/2}(x_{k0} − m₀)`, dynamics residuals `Q_k^{-1/2}(x_k − F_k x_{k−1})`, measurement
/// residuals `(q_k − y_k)/σ`), by dense Householder QR `A = Q U`; the covariance is `U⁻¹U⁻ᵀ`.
///
/// Solved for the deviation `δ = T (x − x_true)` from the simulated truth (the problem is
/// linear, so any reference point gives the same answer; with the truth the right-hand sides
/// are the drawn noises `w_k`, `v_k`, with no cancellation of the large state values — in the
/// raw states `|q| / σ_q ~ 1e4` and the QR's rounding showed at 1e-5 σ), in the scaled
/// coordinates `T = diag(h⁻³, h⁻², h⁻¹, 1)` (h = 1 ms), where the states have comparable size.
fn batch(run: &Run, b: usize, k0: usize, k1: usize) -> Posteriors {
    let h0: f64 = 1e-3;
    let tv = Vector4::new(h0.powi(-3), h0.powi(-2), h0.powi(-1), 1.0);
    let t = Matrix4::from_diagonal(&tv);
    let t_inv = Matrix4::from_diagonal(&tv.map(|v| 1.0 / v));
    let n = k1 - k0 + 1;
    let rows = 4 + 4 * (n - 1) + n;
    let mut a = DMatrix::<f64>::zeros(rows, 4 * n);
    let mut rhs = DVector::<f64>::zeros(rows);
    let whitener = |c: Matrix4<f64>| {
        c.cholesky()
            .expect("covariance > 0")
            .l()
            .try_inverse()
            .expect("invertible")
    };
    // Residual rows `A δ − rhs`.
    let (m0, p0) = reset_prior(run, b, k0);
    let w0 = whitener(t * p0 * t);
    a.view_mut((0, 0), (4, 4)).copy_from(&w0);
    rhs.rows_mut(0, 4)
        .copy_from(&(w0 * t * (m0 - run.truth[k0][b])));
    let mut r = 4;
    for i in 1..n {
        let h = step(k0 + i);
        let fz = t * transition::<4>(h) * t_inv;
        let w = whitener(t * process_noise::<4>(h, run.s[b]) * t);
        a.view_mut((r, 4 * i), (4, 4)).copy_from(&w);
        a.view_mut((r, 4 * (i - 1)), (4, 4)).copy_from(&(-w * fz));
        // x_k − F x_{k−1} = w_k at the truth.
        rhs.rows_mut(r, 4).copy_from(&(-(w * t * run.w[k0 + i][b])));
        r += 4;
    }
    for i in 0..n {
        // q − y = h0³ δ_q + q_true − y = h0³ δ_q − v.
        a[(r, 4 * i)] = h0.powi(3) / SIGMA;
        rhs[r] = run.v[k0 + i][b] / SIGMA;
        r += 1;
    }
    let qr = a.qr();
    let rr = qr.r();
    qr.q_tr_mul(&mut rhs);
    let d = rr
        .solve_upper_triangular(&rhs.rows(0, 4 * n).into_owned())
        .expect("full rank");
    let r_inv = rr
        .solve_upper_triangular(&DMatrix::identity(4 * n, 4 * n))
        .expect("full rank");
    (0..n)
        .map(|i| {
            let ri = r_inv.rows(4 * i, 4);
            let cov = ri * ri.transpose();
            let cz = Matrix4::from_fn(|p, q| cov[(p, q)]);
            let dz = Vector4::from_fn(|p, _| d[4 * i + p]);
            (run.truth[k0 + i][b] + t_inv * dz, t_inv * cz * t_inv)
        })
        .collect()
}

/// Largest normalised difference between a smoother result and the oracle: means by the
/// oracle's standard deviations, `|Δx_i| / σ_i`; covariances by `σ_i σ_j`.
fn compare(x: &Vector4<f64>, p: &Matrix4<f64>, xb: &Vector4<f64>, pb: &Matrix4<f64>) -> f64 {
    let sd = pb.diagonal().map(f64::sqrt);
    let mut e: f64 = 0.0;
    for i in 0..4 {
        e = e.max((x[i] - xb[i]).abs() / sd[i]);
        for j in 0..4 {
            e = e.max((p[(i, j)] - pb[(i, j)]).abs() / (sd[i] * sd[j]));
        }
    }
    e
}

/// Pushes step k of `run` with the posteriors `post[b][k]`.
fn push(sm: &mut RtsSmoother<4>, run: &Run, post: &[Posteriors], k: usize, connected: bool) {
    let h = step(k.max(1));
    let f = transition::<4>(h);
    sm.push(run.t[k], &f, connected && k > 0, |b| {
        let (x, p) = post[b][k];
        (x, p, process_noise::<4>(h, run.s[b]))
    });
}

/// Every step's smoothed results `[k][b]` of `smooth_all`, checking the order (newest first).
fn smooth_all(sm: &mut RtsSmoother<4>) -> Vec<Posteriors> {
    let mut out = vec![vec![(Vector4::zeros(), Matrix4::zeros()); sm.blocks()]; sm.len()];
    let mut order = Vec::new();
    sm.smooth_all(|k, t, b, x, p| {
        order.push((k, b, t));
        out[k][b] = (*x, *p);
    });
    let blocks = sm.blocks();
    let expected: Vec<(usize, usize)> = (0..sm.len())
        .rev()
        .flat_map(|k| (0..blocks).map(move |b| (k, b)))
        .collect();
    let got: Vec<(usize, usize)> = order.iter().map(|&(k, b, _)| (k, b)).collect();
    assert_eq!(got, expected, "newest step first, blocks in order");
    assert!(order.windows(2).all(|w| w[0].2 >= w[1].2), "times decrease");
    out
}

/// Test 1: `smooth_all` and `fixed_lag` equal the batch smoother.
#[test]
fn smooth_all_and_fixed_lag_equal_the_batch_smoother() {
    let n = 160;
    let lag_steps = 20;
    let run = simulate(n, &S2, 1);
    let post: Vec<_> = (0..2).map(|b| kalman(&run, b, &[])).collect();
    let mut sm = RtsSmoother::<4>::new(2, n);
    let checks = [lag_steps, 57, 100, n - 1];
    let mut lagged = Vec::new();
    for k in 0..n {
        push(&mut sm, &run, &post, k, true);
        if checks.contains(&k) {
            let lag = run.t[k] - run.t[k - lag_steps];
            let mut by_time = vec![(Vector4::zeros(), Matrix4::zeros()); 2];
            let t = sm.fixed_lag(lag, |b, x, p| by_time[b] = (*x, *p));
            assert_eq!(t, Some(run.t[k - lag_steps]), "the step nearest t_K − lag");
            let mut by_steps = by_time.clone();
            let t = sm.fixed_lag_steps(lag_steps, |b, x, p| by_steps[b] = (*x, *p));
            assert_eq!(t, Some(run.t[k - lag_steps]));
            assert_eq!(by_time, by_steps);
            lagged.push((k, by_time));
        }
    }
    let mut worst_all: f64 = 0.0;
    let mut worst_lag: f64 = 0.0;
    let all = smooth_all(&mut sm);
    for b in 0..2 {
        let oracle = batch(&run, b, 0, n - 1);
        for k in 0..n {
            let e = compare(&all[k][b].0, &all[k][b].1, &oracle[k].0, &oracle[k].1);
            assert!(e <= TOL, "smooth_all block {b} step {k}: error {e:e}");
            worst_all = worst_all.max(e);
        }
        // The newest step is the filtered posterior, also in the oracle.
        assert!(
            compare(
                &post[b][n - 1].0,
                &post[b][n - 1].1,
                &oracle[n - 1].0,
                &oracle[n - 1].1
            ) <= TOL
        );
        for (kk, res) in &lagged {
            let oracle = batch(&run, b, 0, *kk);
            let o = &oracle[kk - lag_steps];
            let e = compare(&res[b].0, &res[b].1, &o.0, &o.1);
            assert!(e <= TOL, "fixed_lag block {b} newest {kk}: error {e:e}");
            worst_lag = worst_lag.max(e);
        }
    }
    println!(
        "batch oracle: worst normalised error smooth_all {worst_all:.2e}, fixed_lag {worst_lag:.2e}"
    );
}

/// Test 2: the smoothed variances never exceed the filtered ones; over a long run the smoothed
/// (offline and fixed-lag) RMSE is below the filter's on every state.
#[test]
fn smoothing_reduces_variance_and_error() {
    let n = 20_000;
    let lag_steps = 20;
    let run = simulate(n, &S2, 2);
    let post: Vec<_> = (0..2).map(|b| kalman(&run, b, &[])).collect();
    let mut offline = RtsSmoother::<4>::new(2, n);
    let mut ring = RtsSmoother::<4>::new(2, 32);
    // Squared errors [b][state]: filter, offline smoother, fixed lag (over the lagged steps).
    let mut se_f = [[0.0; 4]; 2];
    let mut se_s = [[0.0; 4]; 2];
    let mut se_l = [[0.0; 4]; 2];
    let mut se_fl = [[0.0; 4]; 2];
    for k in 0..n {
        push(&mut offline, &run, &post, k, true);
        push(&mut ring, &run, &post, k, true);
        if k >= lag_steps {
            let kl = k - lag_steps;
            let t = ring.fixed_lag_steps(lag_steps, |b, x, p| {
                for i in 0..4 {
                    se_l[b][i] += (x[i] - run.truth[kl][b][i]).powi(2);
                    se_fl[b][i] += (post[b][kl].0[i] - run.truth[kl][b][i]).powi(2);
                    assert!(p[(i, i)] <= post[b][kl].1[(i, i)] * (1.0 + 1e-9));
                }
            });
            assert_eq!(t, Some(run.t[kl]));
        }
    }
    let mut checked = 0;
    offline.smooth_all(|k, _, b, x, p| {
        for i in 0..4 {
            let pf = post[b][k].1[(i, i)];
            assert!(
                p[(i, i)] <= pf * (1.0 + 1e-9),
                "block {b} step {k} state {i}: smoothed variance {} > filtered {pf}",
                p[(i, i)]
            );
            se_s[b][i] += (x[i] - run.truth[k][b][i]).powi(2);
            se_f[b][i] += (post[b][k].0[i] - run.truth[k][b][i]).powi(2);
        }
        checked += 1;
    });
    assert_eq!(checked, 2 * n);
    let names = ["q", "qd", "qdd", "qddd"];
    for b in 0..2 {
        for i in 0..4 {
            let offline_ratio = (se_s[b][i] / se_f[b][i]).sqrt();
            let lag_ratio = (se_l[b][i] / se_fl[b][i]).sqrt();
            println!(
                "S = {:e}, {}: RMSE smoothed / filtered: offline {offline_ratio:.3}, \
                 fixed lag {lag_steps} steps {lag_ratio:.3} (filter RMSE {:.3e})",
                S2[b],
                names[i],
                (se_f[b][i] / n as f64).sqrt()
            );
            assert!(offline_ratio < 1.0 && lag_ratio < 1.0);
            if i == 2 {
                assert!(
                    offline_ratio < 0.8 && lag_ratio < 0.9,
                    "q̈ improves clearly: {offline_ratio}, {lag_ratio}"
                );
            }
        }
    }
}

/// Test 3a: a ring smaller than the lag returns its oldest step — the exact smoothed value there
/// (the oldest stored posterior summarises the dropped steps).
#[test]
fn ring_smaller_than_the_lag_returns_the_oldest_step() {
    let n = 60;
    let run = simulate(n, &S2, 3);
    let post: Vec<_> = (0..2).map(|b| kalman(&run, b, &[])).collect();
    let mut sm = RtsSmoother::<4>::new(2, 5);
    for k in 0..n {
        push(&mut sm, &run, &post, k, true);
    }
    assert_eq!(sm.len(), 5);
    assert_eq!(sm.capacity(), 5);
    let mut res = vec![(Vector4::zeros(), Matrix4::zeros()); 2];
    let lag = run.t[n - 1] - run.t[n - 21];
    assert_eq!(
        sm.fixed_lag(lag, |b, x, p| res[b] = (*x, *p)),
        Some(run.t[n - 5])
    );
    assert_eq!(
        sm.fixed_lag(f64::INFINITY, |_, _, _| {}),
        Some(run.t[n - 5])
    );
    assert_eq!(sm.fixed_lag_steps(20, |_, _, _| {}), Some(run.t[n - 5]));
    assert_eq!(sm.fixed_lag(0.0, |_, _, _| {}), Some(run.t[n - 1]));
    assert_eq!(sm.fixed_lag(f64::NAN, |_, _, _| {}), Some(run.t[n - 1]));
    for b in 0..2 {
        let o = &batch(&run, b, 0, n - 1)[n - 5];
        let e = compare(&res[b].0, &res[b].1, &o.0, &o.1);
        assert!(e <= TOL, "block {b}: {e:e}");
    }
    let all = smooth_all(&mut sm);
    assert_eq!(all.len(), 5);
    assert_eq!(all[0], res);
}

/// Test 3b: `connected = false` (both blocks reset at step j) stops the backward passes: fixed lag
/// returns step j; every segment is smoothed on its own (the batch smoother of that segment),
/// the step before the break is the filtered posterior.
#[test]
fn unconnected_step_stops_the_backward_pass() {
    let (n, j) = (120, 70);
    let run = simulate(n, &S2, 4);
    let post: Vec<_> = (0..2).map(|b| kalman(&run, b, &[j])).collect();
    let mut sm = RtsSmoother::<4>::new(2, n);
    for k in 0..n {
        push(&mut sm, &run, &post, k, k != j);
    }
    let mut res = vec![(Vector4::zeros(), Matrix4::zeros()); 2];
    assert_eq!(
        sm.fixed_lag_steps(60, |b, x, p| res[b] = (*x, *p)),
        Some(run.t[j])
    );
    let lag = run.t[n - 1] - run.t[n - 61];
    assert_eq!(sm.fixed_lag(lag, |_, _, _| {}), Some(run.t[j]));
    assert_eq!(sm.fixed_lag_steps(30, |_, _, _| {}), Some(run.t[n - 31]));
    let all = smooth_all(&mut sm);
    for b in 0..2 {
        let old = batch(&run, b, 0, j - 1);
        let new = batch(&run, b, j, n - 1);
        assert_eq!(all[j - 1][b], post[b][j - 1], "before the break: filtered");
        for k in 0..n {
            let o = if k < j { &old[k] } else { &new[k - j] };
            let e = compare(&all[k][b].0, &all[k][b].1, &o.0, &o.1);
            assert!(e <= TOL, "block {b} step {k}: {e:e}");
        }
        assert_eq!(all[j][b], res[b]);
    }
}

/// Test 3c: `break_block` (block 1 re-initialised at step j) breaks only that block's chain:
/// block 0 is the batch smoother of the whole record, block 1 that of each segment; the
/// fixed-lag step does not move.
#[test]
fn break_block_breaks_one_block_only() {
    let (n, j) = (120, 70);
    let run = simulate(n, &S2, 5);
    let post = vec![kalman(&run, 0, &[]), kalman(&run, 1, &[j])];
    let mut sm = RtsSmoother::<4>::new(2, n);
    for k in 0..n {
        push(&mut sm, &run, &post, k, true);
        if k == j {
            sm.break_block(1);
        }
    }
    sm.break_block(7); // out of range: ignored
    let mut res = vec![(Vector4::zeros(), Matrix4::zeros()); 2];
    assert_eq!(
        sm.fixed_lag_steps(60, |b, x, p| res[b] = (*x, *p)),
        Some(run.t[n - 61])
    );
    let all = smooth_all(&mut sm);
    let whole = batch(&run, 0, 0, n - 1);
    let old = batch(&run, 1, 0, j - 1);
    let new = batch(&run, 1, j, n - 1);
    assert_eq!(
        all[j - 1][1],
        post[1][j - 1],
        "block 1 before its break: filtered"
    );
    for k in 0..n {
        let e0 = compare(&all[k][0].0, &all[k][0].1, &whole[k].0, &whole[k].1);
        let o = if k < j { &old[k] } else { &new[k - j] };
        let e1 = compare(&all[k][1].0, &all[k][1].1, &o.0, &o.1);
        assert!(e0 <= TOL && e1 <= TOL, "step {k}: {e0:e}, {e1:e}");
    }
    assert_eq!(all[n - 61], res);
}

/// Posteriors of `blocks` blocks over `n` steps, for the allocation and timing tests.
fn data(blocks: usize, n: usize) -> (Run, Vec<Posteriors>) {
    let s: Vec<f64> = (0..blocks).map(|b| 10f64.powi(2 + b as i32 % 4)).collect();
    let run = simulate(n, &s, 6);
    let post = (0..blocks).map(|b| kalman(&run, b, &[])).collect();
    (run, post)
}

/// Test 4: after `new`, `push`, `fixed_lag`, `fixed_lag_steps`, `break_block` and `smooth_all`
/// allocate nothing (7 blocks, ring of 32 steps, wrapped).
#[test]
fn push_and_fixed_lag_allocate_nothing() {
    let (run, post) = data(7, 101);
    let fs: Vec<Matrix4<f64>> = (0..101).map(|k| transition::<4>(step(k.max(1)))).collect();
    let qs: Vec<Vec<Matrix4<f64>>> = (0..101)
        .map(|k| {
            run.s
                .iter()
                .map(|&s| process_noise::<4>(step(k.max(1)), s))
                .collect()
        })
        .collect();
    let mut sm = RtsSmoother::<4>::new(7, 32);
    let mut acc = [[0.0; 4]; 7];
    let count = allocation_counter::measure(|| {
        for k in 0..100 {
            sm.push(run.t[k], &fs[k], k > 0, |b| {
                (post[b][k].0, post[b][k].1, qs[k][b])
            });
            if k == 50 {
                sm.break_block(3);
            }
            let lag = 20.0 * 7.5e-4;
            sm.fixed_lag(lag, |b, x, _| acc[b][0] += x[0]);
            sm.fixed_lag_steps(20, |b, x, _| acc[b][1] += x[1]);
        }
        sm.smooth_all(|_, _, b, x, _| acc[b][2] += x[2]);
        std::hint::black_box(&acc);
    })
    .count_total;
    assert_eq!(count, 0, "{count} allocations");
    assert!(acc.iter().flatten().all(|v| v.is_finite()));
    assert_eq!(sm.len(), 32);
}

/// The counting allocator works (a Vec allocates).
#[test]
fn counting_allocator_sees_allocations() {
    let n = allocation_counter::measure(|| {
        let v: Vec<u8> = Vec::with_capacity(std::hint::black_box(64));
        std::hint::black_box(v);
    })
    .count_total;
    assert!(n >= 1);
}

/// Timing of one `push` + `fixed_lag` (B = 7, D = 4, lag 20 steps), printed only (run with
/// `--nocapture`; other tests run in parallel unless `--test-threads=1`).
#[test]
fn timing_push_and_fixed_lag() {
    let n = 20_000;
    let (run, post) = data(7, n);
    let f = transition::<4>(1e-3);
    let qs: Vec<Matrix4<f64>> = run.s.iter().map(|&s| process_noise::<4>(1e-3, s)).collect();
    let mut sm = RtsSmoother::<4>::new(7, 64);
    let mut acc = 0.0;
    let lag = 20.0 * 7.5e-4;
    let (mut t_push, mut t_lag) = (0.0, 0.0);
    for k in 0..n {
        let t0 = Instant::now();
        sm.push(run.t[k], &f, k > 0, |b| (post[b][k].0, post[b][k].1, qs[b]));
        let t1 = Instant::now();
        sm.fixed_lag(lag, |_, x, p| acc += x[2] + p[(2, 2)]);
        let t2 = Instant::now();
        if k >= 100 {
            t_push += (t1 - t0).as_secs_f64();
            t_lag += (t2 - t1).as_secs_f64();
        }
    }
    std::hint::black_box(acc);
    let m = (n - 100) as f64;
    println!(
        "B = 7, D = 4, lag 20 steps: push {:.2} µs, fixed_lag {:.2} µs, together {:.2} µs",
        t_push / m * 1e6,
        t_lag / m * 1e6,
        (t_push + t_lag) / m * 1e6
    );
}
