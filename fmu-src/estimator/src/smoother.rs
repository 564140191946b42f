//! Rauch–Tung–Striebel smoothing over recorded filter steps: fixed lag (a ring buffer of the
//! newest steps) and offline (the whole record).
//!
//! # Maths
//! A forward filter hands over, after each step k and for each block b (a joint's `D`
//! kinematic states, `x = [q, q̇, q̈, q⃛]` for `D = 4`), its posterior `x_{k|k}`, `P_{k|k}` and
//! the `F_{k+1}`, `Q_{k+1}` of the prediction that led from step k to step k+1 (`F` common to
//! all blocks of a step, `Q` per block; for the constant-jerk model `F = exp(A h)`,
//! `Q(h, S)` of [`crate::discrete`]). From these the smoother recomputes the prior of step
//! k+1,
//!
//! - `x_{k+1|k} = F_{k+1} x_{k|k}`, `P_{k+1|k} = F_{k+1} P_{k|k} F_{k+1}ᵀ + Q_{k+1}`,
//!
//! and the smoother gain
//!
//! - `G_k = P_{k|k} F_{k+1}ᵀ P_{k+1|k}⁻¹`,
//!
//! once, when step k+1 is pushed ([`RtsSmoother::push`]; `P_{k+1|k}` symmetrised, `G_k` by a
//! Cholesky solve `P_{k+1|k} G_kᵀ = F_{k+1} P_{k|k}ᵀ`), and stores them with step k. The
//! backward pass is then only the two recursions
//!
//! - `x^s_k = x_{k|k} + G_k (x^s_{k+1} − x_{k+1|k})`,
//! - `P^s_k = P_{k|k} + G_k (P^s_{k+1} − P_{k+1|k}) G_kᵀ` (symmetrised),
//!
//! started from `x^s_K = x_{K|K}`, `P^s_K = P_{K|K}` at the newest step K. For a linear-Gaussian
//! model and the exact filter this is the posterior mean and covariance of `x_k` given all
//! measurements up to step K (checked against a dense batch least-squares solve in
//! `tests/smoother.rs`).
//!
//! # Breaks
//! A block's chain is broken between steps k and k+1 when step k+1 was pushed with
//! `connected = false` (all blocks: the first step, a filter reset), when
//! [`RtsSmoother::break_block`] was called after pushing step k+1 (one block re-initialised),
//! or when `P_{k+1|k}` is not positive definite or anything in the link (`x_{k+1|k}`,
//! `P_{k+1|k}`, `G_k`, the posteriors of k and k+1) is non-finite. Across a break no
//! information flows back: the step before it is returned as filtered (`x^s_k = x_{k|k}`,
//! `P^s_k = P_{k|k}`) and the steps before that are smoothed from there, i.e. each unbroken
//! segment is smoothed on its own — the exact answer when the newer segment starts afresh
//! (independent of the older one). Non-finite posteriors are thus returned as given at their
//! own step but never propagate to other steps.
//!
//! # Marginal blocks
//! Used on a marginal block of a larger filter (a joint's 4 kinematic states of a filter that
//! also has bias states or other joints), this is the RTS smoother of that marginal with its
//! own `F`, `Q`: exact when the block's `F` and `Q` are the filter's (block-diagonal `F`, `Q`)
//! and its cross-covariances with the rest are zero, an approximation otherwise (the
//! measurements' information reaching the block through other states is then counted only
//! through the block's filtered posteriors).
//!
//! # Cost and memory
//! Everything is allocated in [`RtsSmoother::new`]: `capacity × blocks` records of
//! `x_{k|k}`, `P_{k|k}`, `G_k`, `x_{k+1|k}`, `P_{k+1|k}`. [`RtsSmoother::push`] costs
//! O(B D³) (one Cholesky factorisation per block), [`RtsSmoother::fixed_lag`] O(steps back ×
//! B × D³); neither allocates.

use nalgebra::{Cholesky, SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// What the smoother keeps of one block at one recorded step.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
struct Entry<const D: usize> {
    /// Filtered state `x_{k|k}`.
    x: SVector<f64, D>,
    /// Filtered covariance `P_{k|k}`.
    p: SMatrix<f64, D, D>,
    /// Smoother gain `G_k` (valid only if `linked`).
    g: SMatrix<f64, D, D>,
    /// Prior of the next step `x_{k+1|k}` (valid only if `linked`).
    x_pred: SVector<f64, D>,
    /// Prior covariance of the next step `P_{k+1|k}`, symmetric (valid only if `linked`).
    p_pred: SMatrix<f64, D, D>,
    /// Whether the chain of this block continues from this step to the next recorded one.
    linked: bool,
}

impl<const D: usize> Entry<D> {
    fn zeros() -> Self {
        Self {
            x: SVector::zeros(),
            p: SMatrix::zeros(),
            g: SMatrix::zeros(),
            x_pred: SVector::zeros(),
            p_pred: SMatrix::zeros(),
            linked: false,
        }
    }
}

/// The serialised form of [`RtsSmoother`], validated on deserialisation.
#[derive(Deserialize)]
#[serde(bound = "")]
struct RtsSmootherData<const D: usize> {
    blocks: usize,
    times: Vec<f64>,
    connected: Vec<bool>,
    entries: Vec<Entry<D>>,
    head: usize,
    len: usize,
}

impl<const D: usize> TryFrom<RtsSmootherData<D>> for RtsSmoother<D> {
    type Error = String;

    fn try_from(d: RtsSmootherData<D>) -> Result<Self, String> {
        let capacity = d.times.len();
        if capacity < 2
            || d.connected.len() != capacity
            || Some(d.entries.len()) != capacity.checked_mul(d.blocks)
            || d.head >= capacity
            || d.len > capacity
        {
            return Err(format!(
                "inconsistent RTS smoother: {} blocks, {} times, {} connected flags, {} entries, \
                 head {}, len {}",
                d.blocks,
                capacity,
                d.connected.len(),
                d.entries.len(),
                d.head,
                d.len
            ));
        }
        Ok(Self {
            blocks: d.blocks,
            times: d.times,
            connected: d.connected,
            entries: d.entries,
            head: d.head,
            len: d.len,
            work: vec![(SVector::zeros(), SMatrix::zeros()); d.blocks],
        })
    }
}

/// `(M + Mᵀ) / 2`.
fn symmetrised<const D: usize>(m: &SMatrix<f64, D, D>) -> SMatrix<f64, D, D> {
    (m + m.transpose()) * 0.5
}

fn all_finite<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> bool {
    m.iter().all(|v| v.is_finite())
}

/// Rauch–Tung–Striebel smoother over the newest `capacity` recorded steps of `blocks`
/// independent `D`-state blocks (see the module doc for the maths and the break rules).
///
/// Steps are indexed from the oldest recorded one (index 0) to the newest (`len() − 1`).
/// Serialisable (the work buffers are not serialised; deserialisation checks the buffer sizes).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "", try_from = "RtsSmootherData<D>")]
pub struct RtsSmoother<const D: usize> {
    /// Block count B.
    blocks: usize,
    /// Time of each ring slot's step (length = capacity).
    times: Vec<f64>,
    /// Whether each ring slot's step follows from the previous recorded one (step-level).
    connected: Vec<bool>,
    /// `entries[slot * blocks + b]`.
    entries: Vec<Entry<D>>,
    /// Ring slot of the oldest recorded step.
    head: usize,
    /// Recorded steps.
    len: usize,
    /// Per-block `(x^s, P^s)` of the step being processed, for [`RtsSmoother::smooth_all`].
    #[serde(skip)]
    work: Vec<(SVector<f64, D>, SMatrix<f64, D, D>)>,
}

impl<const D: usize> RtsSmoother<D> {
    /// A smoother for `blocks` blocks with room for `capacity` steps per block (at least 2: a
    /// smaller `capacity` is raised to 2); all buffers are allocated here.
    #[must_use]
    pub fn new(blocks: usize, capacity: usize) -> Self {
        let capacity = capacity.max(2);
        Self {
            blocks,
            times: vec![0.0; capacity],
            connected: vec![false; capacity],
            entries: vec![Entry::zeros(); capacity * blocks],
            head: 0,
            len: 0,
            work: vec![(SVector::zeros(), SMatrix::zeros()); blocks],
        }
    }

    /// The block count B.
    #[must_use]
    pub fn blocks(&self) -> usize {
        self.blocks
    }

    /// The most steps kept; pushing more drops the oldest.
    #[must_use]
    pub fn capacity(&self) -> usize {
        self.times.len()
    }

    /// The number of recorded steps.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no step is recorded.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The time of the newest recorded step (None if empty).
    #[must_use]
    pub fn newest_time(&self) -> Option<f64> {
        (self.len > 0).then(|| self.times[self.slot(self.len - 1)])
    }

    /// Forget every recorded step (e.g. after a filter reset); keeps the buffers.
    pub fn clear(&mut self) {
        self.head = 0;
        self.len = 0;
    }

    /// Ring slot of step index `i` (0 = oldest).
    fn slot(&self, i: usize) -> usize {
        (self.head + i) % self.times.len()
    }

    /// Record step k at time `t`.
    ///
    /// `post(b)` gives block b's `(x_{k|k}, P_{k|k}, Q_k)`; `f = F_k` is the transition from the
    /// previous recorded step to this one (common to all blocks). `connected = false` says the
    /// step does not follow from the previous one (a reset of all blocks): the backward passes
    /// stop there. The first recorded step, a step whose `t` is not greater than the previous
    /// step's (or not finite), and a non-finite `f` are never connected. For each block the
    /// prior `x_{k|k−1}`, `P_{k|k−1}` and the gain `G_{k−1}` are computed here and stored with
    /// step k−1; a prior covariance that is not positive definite, or any non-finite value,
    /// breaks that block's chain at this step (module doc). When the ring is full the oldest
    /// step is dropped. `post` is called once per block, in order 0..B. Allocates nothing.
    pub fn push(
        &mut self,
        t: f64,
        f: &SMatrix<f64, D, D>,
        connected: bool,
        mut post: impl FnMut(usize) -> (SVector<f64, D>, SMatrix<f64, D, D>, SMatrix<f64, D, D>),
    ) {
        let cap = self.times.len();
        let prev = (self.len > 0).then(|| self.slot(self.len - 1));
        let new = if self.len < cap {
            self.len += 1;
            self.slot(self.len - 1)
        } else {
            let s = self.head;
            self.head = (self.head + 1) % cap;
            s
        };
        let linked = match prev {
            Some(p) => connected && t.is_finite() && t > self.times[p] && all_finite(f),
            None => false,
        };
        self.times[new] = t;
        self.connected[new] = linked;
        let nb = self.blocks;
        for b in 0..nb {
            let (x, p, q) = post(b);
            let e = &mut self.entries[new * nb + b];
            e.x = x;
            e.p = p;
            e.linked = false;
            if let (Some(ps), true) = (prev, linked) {
                let old = &mut self.entries[ps * nb + b];
                old.linked = Self::link(old, f, &q, &x, &p);
            }
        }
    }

    /// Computes `x_{k+1|k}`, `P_{k+1|k}`, `G_k` into `old` (step k); whether the link is valid.
    fn link(
        old: &mut Entry<D>,
        f: &SMatrix<f64, D, D>,
        q: &SMatrix<f64, D, D>,
        x_next: &SVector<f64, D>,
        p_next: &SMatrix<f64, D, D>,
    ) -> bool {
        old.x_pred = f * old.x;
        // F P_{k|k}ᵀ = (P_{k|k} Fᵀ)ᵀ.
        let fp = f * old.p.transpose();
        old.p_pred = symmetrised(&(fp * f.transpose() + q));
        if !(all_finite(&old.x_pred)
            && all_finite(&old.p_pred)
            && all_finite(&old.x)
            && all_finite(x_next)
            && all_finite(p_next))
        {
            return false;
        }
        let Some(chol) = Cholesky::new(old.p_pred) else {
            return false;
        };
        // P_{k+1|k} G_kᵀ = F P_{k|k}ᵀ.
        old.g = chol.solve(&fp).transpose();
        all_finite(&old.g)
    }

    /// Mark block `b`'s chain broken at the newest step (the joint was re-initialised there):
    /// no information flows from the newest step to the older ones for this block. Does
    /// nothing for `b ≥ blocks()` or with fewer than two recorded steps.
    pub fn break_block(&mut self, b: usize) {
        if b < self.blocks && self.len >= 2 {
            let s = self.slot(self.len - 2);
            self.entries[s * self.blocks + b].linked = false;
        }
    }

    /// Fixed lag: the backward pass from the newest step K back to the recorded step whose time
    /// is nearest `t_K − lag` (the older one on a tie), but not past the oldest recorded step
    /// nor past the newest step pushed with `connected = false` (whichever is nearer).
    ///
    /// Calls `out(b, &x^s, &P^s)` for every block b with the smoothed state and covariance at
    /// that step and returns the step's time (None if empty). A non-finite `lag` other than
    /// `+∞` (which reaches the oldest reachable step) counts as 0; `lag ≤ 0` gives the newest
    /// step (filtered). Per-block breaks (module doc) do not move the step; that block's result
    /// is then its own segment's. Cost O(steps back × B × D³); allocates nothing.
    pub fn fixed_lag(
        &self,
        lag: f64,
        mut out: impl FnMut(usize, &SVector<f64, D>, &SMatrix<f64, D, D>),
    ) -> Option<f64> {
        self.fixed_lag_and_filtered(lag, |b, xs, ps, _, _| out(b, xs, ps))
    }

    /// [`RtsSmoother::fixed_lag`], also giving each block's *filtered* state and covariance at
    /// the same step: `out(b, &x^s, &P^s, &x^f, &P^f)`. Allocates nothing.
    pub fn fixed_lag_and_filtered(
        &self,
        lag: f64,
        out: impl FnMut(
            usize,
            &SVector<f64, D>,
            &SMatrix<f64, D, D>,
            &SVector<f64, D>,
            &SMatrix<f64, D, D>,
        ),
    ) -> Option<f64> {
        let newest = self.len.checked_sub(1)?;
        let oldest = self.oldest_reachable();
        let lag = if lag.is_nan() { 0.0 } else { lag };
        let target = self.times[self.slot(newest)] - lag;
        let mut best = newest;
        if lag > 0.0 {
            let mut best_d = f64::INFINITY;
            for i in (oldest..=newest).rev() {
                let d = (self.times[self.slot(i)] - target).abs();
                if d <= best_d {
                    best = i;
                    best_d = d;
                } else {
                    // Times increase along a connected chain: the distance only grows now.
                    break;
                }
            }
        }
        Some(self.backward_to(best, out))
    }

    /// Fixed lag in steps: as [`RtsSmoother::fixed_lag`] but at `steps` recorded steps before
    /// the newest (or the oldest reachable step, whichever is nearer); returns the step's time
    /// (None if empty). Allocates nothing.
    pub fn fixed_lag_steps(
        &self,
        steps: usize,
        mut out: impl FnMut(usize, &SVector<f64, D>, &SMatrix<f64, D, D>),
    ) -> Option<f64> {
        let newest = self.len.checked_sub(1)?;
        let i = newest.saturating_sub(steps).max(self.oldest_reachable());
        Some(self.backward_to(i, |b, xs, ps, _, _| out(b, xs, ps)))
    }

    /// Index of the oldest step reachable from the newest without crossing a step pushed with
    /// `connected = false` (needs `len ≥ 1`).
    fn oldest_reachable(&self) -> usize {
        let mut i = self.len - 1;
        while i > 0 && self.connected[self.slot(i)] {
            i -= 1;
        }
        i
    }

    /// The backward pass from the newest step to step index `target`; `out(b, x^s, P^s, x^f,
    /// P^f)` per block at step `target`; the time of step `target`.
    fn backward_to(
        &self,
        target: usize,
        mut out: impl FnMut(
            usize,
            &SVector<f64, D>,
            &SMatrix<f64, D, D>,
            &SVector<f64, D>,
            &SMatrix<f64, D, D>,
        ),
    ) -> f64 {
        let nb = self.blocks;
        let newest = self.len - 1;
        for b in 0..nb {
            let e = &self.entries[self.slot(newest) * nb + b];
            let (mut xs, mut ps) = (e.x, e.p);
            for i in (target..newest).rev() {
                let e = &self.entries[self.slot(i) * nb + b];
                (xs, ps) = Self::step_back(e, &xs, &ps);
            }
            let f = &self.entries[self.slot(target) * nb + b];
            out(b, &xs, &ps, &f.x, &f.p);
        }
        self.times[self.slot(target)]
    }

    /// One backward step: `(x^s_k, P^s_k)` from `(x^s_{k+1}, P^s_{k+1})` and step k's entry.
    #[inline]
    fn step_back(
        e: &Entry<D>,
        xs: &SVector<f64, D>,
        ps: &SMatrix<f64, D, D>,
    ) -> (SVector<f64, D>, SMatrix<f64, D, D>) {
        if e.linked {
            let x = e.x + e.g * (xs - e.x_pred);
            let p = e.p + e.g * (ps - e.p_pred) * e.g.transpose();
            (x, symmetrised(&p))
        } else {
            (e.x, e.p)
        }
    }

    /// Offline: the full backward pass over every recorded step (each unbroken segment smoothed
    /// on its own, module doc). Calls `out(k, t_k, b, &x^s_k, &P^s_k)` for every step index k
    /// (0 = oldest recorded) and block b, **newest step first** (k = len − 1 down to 0; blocks
    /// 0..B within a step). Allocates nothing.
    pub fn smooth_all(
        &mut self,
        mut out: impl FnMut(usize, f64, usize, &SVector<f64, D>, &SMatrix<f64, D, D>),
    ) {
        let nb = self.blocks;
        for i in (0..self.len).rev() {
            let s = self.slot(i);
            let t = self.times[s];
            for b in 0..nb {
                let e = &self.entries[s * nb + b];
                let w = &mut self.work[b];
                *w = if i + 1 == self.len {
                    (e.x, e.p)
                } else {
                    Self::step_back(e, &w.0, &w.1)
                };
                out(i, t, b, &w.0, &w.1);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Vector1};

    #[test]
    fn empty_and_capacity() {
        let mut s = RtsSmoother::<4>::new(3, 0);
        assert_eq!(s.capacity(), 2);
        assert_eq!(s.blocks(), 3);
        assert!(s.is_empty());
        assert_eq!(
            s.fixed_lag(1.0, |_, _, _| panic!("no output when empty")),
            None
        );
        let mut n = 0;
        s.smooth_all(|_, _, _, _, _| n += 1);
        assert_eq!(n, 0);
        let f = SMatrix::<f64, 4, 4>::identity();
        for k in 0..5 {
            s.push(k as f64, &f, true, |_| {
                (SVector::zeros(), SMatrix::identity(), SMatrix::identity())
            });
        }
        assert_eq!(s.len(), 2);
        assert_eq!(s.newest_time(), Some(4.0));
        assert_eq!(s.fixed_lag(10.0, |_, _, _| {}), Some(3.0));
        s.clear();
        assert!(s.is_empty());
        assert_eq!(s.newest_time(), None);
    }

    /// Two scalar steps: the smoothed first state against the joint-Gaussian closed form.
    #[test]
    fn scalar_two_steps_match_closed_form() {
        let (m0, p0, f, q, r, y) = (0.3, 2.0, 1.5, 0.7, 0.4, 1.9);
        // Filter at step 1.
        let (xp, pp) = (f * m0, f * f * p0 + q);
        let k = pp / (pp + r);
        let (x1, p1) = (xp + k * (y - xp), (1.0 - k) * pp);
        let mut s = RtsSmoother::<1>::new(1, 4);
        let fm = Matrix1::new(f);
        s.push(0.0, &fm, false, |_| {
            (Vector1::new(m0), Matrix1::new(p0), Matrix1::zeros())
        });
        s.push(1.0, &fm, true, |_| {
            (Vector1::new(x1), Matrix1::new(p1), Matrix1::new(q))
        });
        // x0 | y: Cov(x0, y) = p0 f, Var(y) = f² p0 + q + r.
        let vy = f * f * p0 + q + r;
        let xs = m0 + p0 * f * (y - f * m0) / vy;
        let ps = p0 - (p0 * f).powi(2) / vy;
        let t = s.fixed_lag(1.0, |b, x, p| {
            assert_eq!(b, 0);
            assert!((x[0] - xs).abs() < 1e-14, "{} vs {xs}", x[0]);
            assert!((p[(0, 0)] - ps).abs() < 1e-14, "{} vs {ps}", p[(0, 0)]);
        });
        assert_eq!(t, Some(0.0));
    }

    /// A prior covariance that is not positive definite, or a non-finite posterior, breaks the
    /// chain: the step before is returned as filtered, the step itself as given, and nothing
    /// non-finite reaches the older steps.
    #[test]
    fn indefinite_or_non_finite_links_break_the_chain() {
        let f = Matrix1::new(1.0);
        let mut s = RtsSmoother::<1>::new(2, 8);
        for k in 0..4 {
            s.push(k as f64, &f, k > 0, |b| {
                let (x, q) = match (k, b) {
                    (2, 0) => (f64::NAN, 0.1),
                    (3, 1) => (1.0, -10.0),
                    _ => (k as f64, 0.1),
                };
                (Vector1::new(x), Matrix1::new(0.5), Matrix1::new(q))
            });
        }
        let mut got = [[f64::NAN; 2]; 4];
        s.smooth_all(|k, _, b, x, _| got[k][b] = x[0]);
        assert!(got[2][0].is_nan());
        assert_eq!(got[1][0], 1.0, "before the non-finite step: filtered");
        assert!(
            got[0][0].is_finite() && got[0][0] != 0.0,
            "smoothed from step 1"
        );
        assert_eq!(got[2][1], 2.0, "before the indefinite prior: filtered");
        assert!(got[0][1].is_finite() && got[1][1] != 1.0);
    }

    #[test]
    fn serde_round_trip_and_validation() {
        let f = Matrix1::new(1.0);
        let mut s = RtsSmoother::<1>::new(2, 3);
        for k in 0..4 {
            s.push(k as f64, &f, true, |b| {
                let v = (k + b) as f64;
                (Vector1::new(v), Matrix1::new(0.5), Matrix1::new(0.1))
            });
        }
        let json = serde_json::to_string(&s).expect("serialises");
        let mut back: RtsSmoother<1> = serde_json::from_str(&json).expect("deserialises");
        let mut a = Vec::new();
        let mut c = Vec::new();
        s.smooth_all(|k, t, b, x, p| a.push((k, t, b, x[0], p[(0, 0)])));
        back.smooth_all(|k, t, b, x, p| c.push((k, t, b, x[0], p[(0, 0)])));
        assert_eq!(a, c);
        assert_eq!(a.len(), 6);
        let bad = json.replacen("\"head\":1", "\"head\":3", 1);
        assert_ne!(bad, json);
        assert!(serde_json::from_str::<RtsSmoother<1>>(&bad).is_err());
    }
}
