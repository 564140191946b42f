//! Estimation-error figures: RMSE, maximum absolute error and lag of best cross-correlation.
//!
//! For an estimate x̂_k of a true signal x_k sampled at the communication points (after an
//! initial transient of `skip_initial` seconds is dropped):
//! - RMSE = sqrt(mean((x̂_k − x_k)²)),
//! - max error = max |x̂_k − x_k|,
//! - lag = the shift L (in seconds, positive when the estimate lags behind the truth) that
//!   maximises the normalised cross-correlation ρ(L) = corr(x̂_{k}, x_{k−L}) over
//!   |L| ≤ `max_lag`, refined below one sample by a parabola through ρ(L−1), ρ(L), ρ(L+1).
//!
//! For the qddot studies the estimate of q̇ is `<estimator>.qd_hat[i]` against the plant's
//! truth `<plant>.qd[i]`, and q̈ is `<estimator>.qdd_hat[i]` against `<plant>.qdd[i]`.

use std::collections::BTreeMap;

use cosim::results::{Columns, Results};

/// Error figures of one estimated signal.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SignalMetrics {
    /// Root-mean-square error.
    pub rmse: f64,
    /// Largest absolute error.
    pub max_error: f64,
    /// Lag of the best cross-correlation with the truth (s); positive = estimate late.
    pub lag: f64,
}

/// Settings of [`signal_metrics`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MetricsConfig {
    /// Samples with `t < t0 + skip_initial` are ignored (filter start-up) (s).
    pub skip_initial: f64,
    /// Largest lag searched, each way (s).
    pub max_lag: f64,
}

impl Default for MetricsConfig {
    fn default() -> Self {
        Self {
            skip_initial: 0.5,
            max_lag: 0.1,
        }
    }
}

/// RMSE of `estimate − truth`.
pub fn rmse(estimate: &[f64], truth: &[f64]) -> f64 {
    assert_eq!(estimate.len(), truth.len());
    if estimate.is_empty() {
        return f64::NAN;
    }
    let ss: f64 = estimate
        .iter()
        .zip(truth)
        .map(|(e, t)| (e - t) * (e - t))
        .sum();
    (ss / estimate.len() as f64).sqrt()
}

/// max |estimate − truth|.
pub fn max_error(estimate: &[f64], truth: &[f64]) -> f64 {
    assert_eq!(estimate.len(), truth.len());
    estimate
        .iter()
        .zip(truth)
        .map(|(e, t)| (e - t).abs())
        .fold(f64::NAN, f64::max)
}

/// Normalised cross-correlation of `estimate[k]` with `truth[k − lag]` over the overlap,
/// computed directly (two passes). The reference for [`Correlator`].
#[cfg(test)]
fn correlation(estimate: &[f64], truth: &[f64], lag: isize) -> f64 {
    let n = estimate.len() as isize;
    let (e, t) = if lag >= 0 {
        (&estimate[lag as usize..], &truth[..(n - lag) as usize])
    } else {
        (&estimate[..(n + lag) as usize], &truth[(-lag) as usize..])
    };
    let m = e.len() as f64;
    if e.len() < 2 {
        return f64::NAN;
    }
    let (me, mt) = (e.iter().sum::<f64>() / m, t.iter().sum::<f64>() / m);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in e.iter().zip(t) {
        let (x, y) = (a - me, b - mt);
        sxy += x * y;
        sxx += x * x;
        syy += y * y;
    }
    sxy / (sxx * syy).sqrt()
}

/// The normalised cross-correlation at many lags in one pass per lag: both signals are
/// centred on their global means once (the correlation does not change), the sums Σx, Σx²
/// over any overlap come from prefix sums, so each lag costs one multiply-add per sample
/// (Σ x·y, four independent accumulators).
struct Correlator {
    e: Vec<f64>,
    t: Vec<f64>,
    /// Prefix sums: `pe[k] = Σ_{j<k} e_j`, `qe[k] = Σ_{j<k} e_j²`, same for t.
    pe: Vec<f64>,
    qe: Vec<f64>,
    pt: Vec<f64>,
    qt: Vec<f64>,
}

fn prefix(x: &[f64]) -> (Vec<f64>, Vec<f64>) {
    let (mut p, mut q) = (
        Vec::with_capacity(x.len() + 1),
        Vec::with_capacity(x.len() + 1),
    );
    let (mut s, mut s2) = (0.0, 0.0);
    p.push(0.0);
    q.push(0.0);
    for &v in x {
        s += v;
        s2 += v * v;
        p.push(s);
        q.push(s2);
    }
    (p, q)
}

fn centred(x: &[f64]) -> Vec<f64> {
    let m = x.iter().sum::<f64>() / x.len().max(1) as f64;
    x.iter().map(|v| v - m).collect()
}

#[cfg(test)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let tail: f64 = ra.iter().zip(rb).map(|(x, y)| x * y).sum();
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

impl Correlator {
    fn new(estimate: &[f64], truth: &[f64]) -> Self {
        let (e, t) = (centred(estimate), centred(truth));
        let (pe, qe) = prefix(&e);
        let (pt, qt) = prefix(&t);
        Self {
            e,
            t,
            pe,
            qe,
            pt,
            qt,
        }
    }

    /// ρ of `estimate[k]` with `truth[k − lag]` over the overlap (one lag, the reference for
    /// [`Correlator::all`]).
    #[cfg(test)]
    fn at(&self, lag: isize) -> f64 {
        let l = lag.unsigned_abs();
        if l + 2 > self.e.len() {
            return f64::NAN;
        }
        let m = self.e.len() - l;
        let sxy = if lag >= 0 {
            dot(&self.e[l..l + m], &self.t[..m])
        } else {
            dot(&self.e[..m], &self.t[l..l + m])
        };
        self.rho(lag, sxy)
    }

    /// ρ at `lag` from Σ e_k·t_{k−lag} over the overlap.
    fn rho(&self, lag: isize, sxy: f64) -> f64 {
        let n = self.e.len();
        let l = lag.unsigned_abs();
        if l + 2 > n {
            return f64::NAN;
        }
        let m = n - l;
        let (a, b) = if lag >= 0 { (l, 0) } else { (0, l) };
        let mf = m as f64;
        let (se, see) = (self.pe[a + m] - self.pe[a], self.qe[a + m] - self.qe[a]);
        let (st, stt) = (self.pt[b + m] - self.pt[b], self.qt[b + m] - self.qt[b]);
        let cov = sxy - se * st / mf;
        let ve = see - se * se / mf;
        let vt = stt - st * st / mf;
        cov / (ve * vt).sqrt()
    }

    /// ρ at every lag in `−max..=max` (index `max + lag`): the products Σ e_k·t_{k−lag} of
    /// [`LAG_BLOCK`] neighbouring lags at once ([`cross_block`]), one load of t per sample for
    /// all of them.
    fn all(&self, max: usize) -> Vec<f64> {
        let mut rho = vec![f64::NAN; 2 * max + 1];
        let mut s = [0.0; LAG_BLOCK];
        // lag = +l: Σ_k e[k + l]·t[k]; lag = −l: Σ_k t[k + l]·e[k].
        for (x, y, sign) in [(&self.e, &self.t, 1isize), (&self.t, &self.e, -1)] {
            let mut l0 = usize::from(sign < 0);
            while l0 <= max {
                cross_block(x, y, l0, &mut s);
                for (j, &sxy) in s.iter().enumerate() {
                    let l = l0 + j;
                    if l <= max {
                        let lag = sign * l as isize;
                        rho[(max as isize + lag) as usize] = self.rho(lag, sxy);
                    }
                }
                l0 += LAG_BLOCK;
            }
        }
        rho
    }
}

/// Lags computed together by [`cross_block`].
const LAG_BLOCK: usize = 8;

/// `s[j] = Σ_{k < n − l0 − j} x[k + l0 + j]·y[k]` for j < [`LAG_BLOCK`] (n = `x.len()` =
/// `y.len()`; 0 for the shifts without overlap): the common part two samples at a time with
/// two partial sums per lag (16 independent accumulators), then each lag's few extra terms.
fn cross_block(x: &[f64], y: &[f64], l0: usize, s: &mut [f64; LAG_BLOCK]) {
    const B: usize = LAG_BLOCK;
    let n = x.len().min(y.len());
    *s = [0.0; B];
    if l0 >= n {
        return;
    }
    let xs = &x[l0..n];
    // The overlap of the longest shift, l0 + B − 1 (possibly none).
    let m = n.saturating_sub(l0 + B - 1);
    let mut acc = [[0.0f64; 2]; B];
    let pairs = m / 2;
    for p in 0..pairs {
        let k = 2 * p;
        let (y0, y1) = (y[k], y[k + 1]);
        let xw = &xs[k..k + B + 1];
        for j in 0..B {
            acc[j][0] += xw[j] * y0;
            acc[j][1] += xw[j + 1] * y1;
        }
    }
    for (j, sj) in s.iter_mut().enumerate() {
        let len = (n - l0).saturating_sub(j);
        let tail: f64 = (2 * pairs..len).map(|k| xs[k + j] * y[k]).sum();
        *sj = (acc[j][0] + acc[j][1]) + tail;
    }
}

/// The lag (in samples, sub-sample refined) maximising the cross-correlation, |lag| ≤ `max`.
pub fn best_lag_samples(estimate: &[f64], truth: &[f64], max: usize) -> f64 {
    assert_eq!(estimate.len(), truth.len());
    let max = max.min(estimate.len().saturating_sub(2));
    let rho = Correlator::new(estimate, truth).all(max);
    let max = max as isize;
    let Some((best, _)) = rho
        .iter()
        .enumerate()
        .filter(|(_, r)| r.is_finite())
        .max_by(|a, b| a.1.total_cmp(b.1))
    else {
        return f64::NAN;
    };
    let mut lag = best as f64 - max as f64;
    if best > 0 && best + 1 < rho.len() {
        let (a, b, c) = (rho[best - 1], rho[best], rho[best + 1]);
        let denom = a - 2.0 * b + c;
        if denom < 0.0 {
            lag += 0.5 * (a - c) / denom;
        }
    }
    lag
}

/// Trailing moving RMS: element k is sqrt(mean(x_j²)) over j = k+1−`window` ..= k (over the
/// k+1 samples available at the start). `window` 0 is taken as 1.
pub fn moving_rms(x: &[f64], window: usize) -> Vec<f64> {
    let w = window.max(1);
    let mut out = Vec::with_capacity(x.len());
    let mut sum = 0.0;
    for k in 0..x.len() {
        sum += x[k] * x[k];
        if k >= w {
            sum -= x[k - w] * x[k - w];
        }
        let n = (k + 1).min(w) as f64;
        out.push((sum.max(0.0) / n).sqrt());
    }
    out
}

/// RMSE, max error and lag of `estimate` against `truth`, both sampled at `time` (uniform
/// spacing is assumed for the lag: the mean step is used).
pub fn signal_metrics(
    time: &[f64],
    estimate: &[f64],
    truth: &[f64],
    cfg: &MetricsConfig,
) -> SignalMetrics {
    assert!(time.len() == estimate.len() && time.len() == truth.len());
    if time.is_empty() {
        return SignalMetrics {
            rmse: f64::NAN,
            max_error: f64::NAN,
            lag: f64::NAN,
        };
    }
    let t_min = time[0] + cfg.skip_initial;
    let first = time
        .iter()
        .position(|&t| t >= t_min - 1e-12)
        .unwrap_or(time.len());
    let (t, e, x) = (&time[first..], &estimate[first..], &truth[first..]);
    if t.len() < 3 {
        return SignalMetrics {
            rmse: f64::NAN,
            max_error: f64::NAN,
            lag: f64::NAN,
        };
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    let max_samples = (cfg.max_lag / dt).round() as usize;
    SignalMetrics {
        rmse: rmse(e, x),
        max_error: max_error(e, x),
        lag: best_lag_samples(e, x, max_samples) * dt,
    }
}

/// Metrics of one estimator: per joint (index 0 = joint 1), for q̇ and q̈.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EstimatorMetrics {
    /// q̇ errors (rad/s), lag (s).
    pub qd: Vec<SignalMetrics>,
    /// q̈ errors (rad/s²), lag (s).
    pub qdd: Vec<SignalMetrics>,
    /// The fixed-lag smoother's q̈ errors (`qdd_smooth`, against the truth at `t − lag`; empty
    /// when not smoothed), [`smoothed_metrics`].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub qdd_smooth: Vec<SignalMetrics>,
}

/// The content of metrics.json.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StudyMetrics {
    /// Settings used.
    pub config: MetricsConfig,
    /// Instance holding the truth.
    pub truth_instance: String,
    /// Number of joints.
    pub joints: usize,
    /// Per estimator instance.
    pub estimators: BTreeMap<String, EstimatorMetrics>,
}

/// Why metrics could not be computed.
#[derive(Debug, thiserror::Error)]
pub enum MetricsError {
    /// A column the metrics need was not recorded.
    #[error("column {0:?} was not recorded")]
    MissingColumn(String),
}

/// Metrics of every estimator in `estimators` for joints 1..=`joints`, against the truth of
/// `truth_instance` (column names as written by the master for multi-instance systems).
pub fn study_metrics(
    results: &Results,
    truth_instance: &str,
    estimators: &[&str],
    joints: usize,
    cfg: &MetricsConfig,
) -> Result<StudyMetrics, MetricsError> {
    let columns = results.columns();
    let mut out = BTreeMap::new();
    for &est in estimators {
        let m = estimator_metrics(&columns, truth_instance, est, joints, cfg)?;
        out.insert(est.to_owned(), m);
    }
    Ok(StudyMetrics {
        config: *cfg,
        truth_instance: truth_instance.to_owned(),
        joints,
        estimators: out,
    })
}

/// The metrics of one estimator of [`study_metrics`] (one entry of
/// [`StudyMetrics::estimators`]), from the columns of the results.
pub fn estimator_metrics(
    columns: &Columns,
    truth_instance: &str,
    estimator: &str,
    joints: usize,
    cfg: &MetricsConfig,
) -> Result<EstimatorMetrics, MetricsError> {
    let time = columns.time();
    let col = |name: String| columns.get(&name).ok_or(MetricsError::MissingColumn(name));
    let mut m = EstimatorMetrics {
        qd: Vec::with_capacity(joints),
        qdd: Vec::with_capacity(joints),
        qdd_smooth: Vec::new(),
    };
    for i in 1..=joints {
        let qd = col(format!("{truth_instance}.qd[{i}]"))?;
        let qd_hat = col(format!("{estimator}.qd_hat[{i}]"))?;
        m.qd.push(signal_metrics(time, qd_hat, qd, cfg));
        let qdd = col(format!("{truth_instance}.qdd[{i}]"))?;
        let qdd_hat = col(format!("{estimator}.qdd_hat[{i}]"))?;
        m.qdd.push(signal_metrics(time, qdd_hat, qdd, cfg));
    }
    Ok(m)
}

/// The q̈ metrics of `estimator`'s fixed-lag smoothed output `qdd_smooth[i]` (the estimate of
/// the state at `t − lag`, output at t) against the truth at `t − lag`: the smoothed series
/// moved back by `lag` (the nearest whole number of rows), then as [`signal_metrics`]. `None`
/// when the columns were not recorded.
pub fn smoothed_metrics(
    columns: &Columns,
    truth_instance: &str,
    estimator: &str,
    joints: usize,
    lag: f64,
    cfg: &MetricsConfig,
) -> Option<Vec<SignalMetrics>> {
    let time = columns.time();
    let dt = if time.len() > 1 {
        time[1] - time[0]
    } else {
        return None;
    };
    let rows = (lag / dt).round() as usize;
    let len = time.len().checked_sub(rows).filter(|&l| l > 1)?;
    (1..=joints)
        .map(|i| {
            let truth = columns.get(&format!("{truth_instance}.qdd[{i}]"))?;
            let smooth = columns.get(&format!("{estimator}.qdd_smooth[{i}]"))?;
            Some(signal_metrics(
                &time[..len],
                &smooth[rows..],
                &truth[..len],
                cfg,
            ))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_prefix_sum_correlator_equals_the_direct_correlation_at_every_lag() {
        // A delayed, noisy, offset copy (deterministic pseudo-noise) so ρ varies with the lag.
        let n: usize = 3000;
        let truth: Vec<f64> = (0..n)
            .map(|k| 5.0 + (k as f64 * 0.013).sin() + 0.3 * (k as f64 * 0.071).cos())
            .collect();
        let mut x = 12345u64;
        let estimate: Vec<f64> = (0..n)
            .map(|k| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let noise = ((x >> 11) as f64 / (1u64 << 53) as f64) - 0.5;
                truth[k.saturating_sub(7)] + 0.2 * noise - 2.0
            })
            .collect();
        let c = Correlator::new(&estimate, &truth);
        for lag in -200..=200 {
            let (fast, direct) = (c.at(lag), correlation(&estimate, &truth, lag));
            assert!(
                (fast - direct).abs() < 1e-10,
                "lag {lag}: {fast} vs {direct}"
            );
        }
        assert!(c.at(n as isize).is_nan());
        // Every lag at once (blocks of LAG_BLOCK lags): the direct correlation where the
        // overlap is long; to the last valid lag n − 2 (an overlap of two samples, where the
        // prefix-sum variances lose digits) the one-lag products.
        for max in [0, 1, 7, 8, 9, 200, n - 2] {
            let all = c.all(max);
            assert_eq!(all.len(), 2 * max + 1);
            for (i, &r) in all.iter().enumerate() {
                let lag = i as isize - max as isize;
                let one = c.at(lag);
                assert!(
                    (r - one).abs() <= 1e-12 * one.abs().max(1.0),
                    "max {max} lag {lag}: {r} vs {one}"
                );
                if lag.abs() <= 200 {
                    let direct = correlation(&estimate, &truth, lag);
                    assert!(
                        (r - direct).abs() < 1e-10,
                        "max {max} lag {lag}: {r} vs {direct}"
                    );
                }
            }
        }
        let best = best_lag_samples(&estimate, &truth, 50);
        assert!((best - 7.0).abs() < 0.5, "{best}");
    }
}
