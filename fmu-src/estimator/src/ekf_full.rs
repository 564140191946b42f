//! `ekf_full`: one EKF over every joint's constant-jerk states and every accelerometer's bias
//! states, corrected by every encoder and every accelerometer axis through the exact
//! measurement Jacobian of the whole chain (issue 13; `METHOD.md` §"ekf_full").
//!
//! # Model (n joints, 1-based in the paper, 0-based in the arrays)
//! State (`N = 4n + 3n` with bias states, `4n` without; 3n more with gyros, below), kinematic
//! states first:
//!
//! ```text
//! x = [q_1, q̇_1, q̈_1, q⃛_1, …, q_n, q̇_n, q̈_n, q⃛_n,  b_1ᵀ, …, b_nᵀ]ᵀ
//! ```
//!
//! Dynamics: each joint's block is the chain's constant-jerk model (eq. 1), `F(h) = exp(A h)`,
//! `Q(h, S)` ([`crate::discrete`]); each bias a random walk of density `S_b`: `F` is
//! block-diagonal, `Q` too.
//!
//! Measurement, all joints at once (eq. 8), `y = h(x) + v`:
//!
//! ```text
//! y_q,i   = [1, −τ, τ², −τ³] x_i                                      (encoder, with its lag)
//! y_a,i   = ^S a_i(q_1..i, q̇_1..i, q̈_1..i at t − δ) + b_i                   (accelerometer)
//! ```
//!
//! where `^S a_i` is the *model* reading of the chain's recursion from the fixed base
//! (`ω_0 = ω̇_0 = 0`, `^0a_v = −g`), eqs. 3, 3b, 3c and the model-based virtual sensor of eq. 4:
//!
//! ```text
//! R = R₀ Rz(q_i + θ₀),  w = Rᵀ ω_{i−1},  ẇ = Rᵀ ω̇_{i−1},  ^i a_l = Rᵀ ^{i−1}a_v
//! ω_i = w + q̇_i z,  ω̇_i = ẇ + (w × z) q̇_i + q̈_i z                              (3b, 3c)
//! ^S a_i = ^S R_i (^i a_l + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S))                        (3, 8)
//! ^i a_v = ^i a_l + ω̇_i × ^iX_v + ω_i × (ω_i × ^iX_v)                   (handed to link i+1)
//! ```
//!
//! Unlike the decentralised chain ([`crate::ekf`]), no measured upstream accelerometer enters
//! link i's model: every sensor's information reaches every joint through the cross
//! covariances, and the noise of each axis is `σ_a²` alone (no virtual-sensor variance).
//!
//! # Gyros (`use_gyro`)
//! With [`EkfFullParams::gyro`], link i's rate gyro reads, in the accelerometer's frame,
//! `y_g,i = ^S R_i (ω_i + (δ − δ_g) ω̇_i) + b_g,i` (the recursion's `ω_i` at `t − δ` taken to
//! `t − δ_g` to first order), three more rows per link after its encoder and accelerometer
//! rows, on the kinematic states of joints ≤ i and (with bias states) link i's 3 gyro-bias
//! random-walk states, after the accelerometer biases: `N = 10n`. `METHOD.md` §13.1b.
//!
//! # Exact Jacobian (forward mode through the recursion)
//! Next to the values, the recursion carries the tangents `∂(ω, ω̇, a_v)/∂v` of the message
//! for every upstream variable `v ∈ {q_j, q̇_j, q̈_j}`, `j < i`; they go through link i linearly
//! (`R₀ᵀ`, `Rzᵀ`, `∂ω̇_i = ∂ẇ + (∂w × z) q̇_i`, the cross products with `^iX_S`, `^iX_v`). Link
//! i's own variables seed three more: `∂/∂q_i` rotates every upstream vector,
//! `∂(Rzᵀ u)/∂θ = (Rzᵀ u) × z`; `∂ω_i/∂q̇_i = z`, `∂ω̇_i/∂q̇_i = w × z`; `∂ω̇_i/∂q̈_i = z`.
//! The reading's tangent is
//! `∂a_S = ∂a_l + ∂ω̇_i × X_S + ∂ω_i × (ω_i × X_S) + ω_i × (∂ω_i × X_S)`. The delay is the chain
//! rule through `x_δ = F(−δ) x` (as in the chain). A unit test checks the Jacobian against
//! central finite differences.
//!
//! # Cost: what is exploited
//! - `P` is stored once, upper triangle only (column-major, `p[c·N + r]`, `r ≤ c`): every
//!   update writes the upper triangle alone, so `P` is symmetric by construction.
//! - Predict: `F` is block-diagonal with unit-diagonal, upper-triangular 4×4 blocks; `F P Fᵀ`
//!   is applied block by block to the upper triangle (`O(N²)`, not `O(N³)`).
//! - Update: the rows of joint i (its encoder, its three accelerometer axes) form one block,
//!   blocks joint 1 → n. The accelerometer rows of link i are dense only on the kinematic
//!   states of joints ≤ i (a prefix of `x`, by the state order above) plus one bias state, the
//!   encoder row on four states: `u = P h` costs `N × (4i + 5)`. Within a block the rows are
//!   sequential scalar updates, computed from the block's projections by an LDLᵀ recursion
//!   (the batch update, exactly), and `P` is downdated once per block by a rank-≤4 update
//!   `P ← P − Σ_t g_t g_tᵀ`, `g_t = ũ_t / √d_t`.
//! - Storage: every buffer is sized in [`EkfFull::new`]; [`EkfFull::step`] allocates nothing.

// Numerical code indexes several parallel per-joint / per-state arrays with one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{DMatrix, Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::MAX_JOINTS;
use crate::config::ConfigError;
use crate::discrete::DiscreteModel;
use crate::ekf::{AngleCache, GyroParams, JointReport, SensorValidity};
use kinematics::{JointFrame, SensorPose};

/// Constant geometry of link i for [`EkfFull`] (from the joint frame, the next joint's origin
/// and the sensor pose, as [`crate::LinkGeometry::from_joint`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FullLink {
    /// `R₀` of `^{i−1}R_i = R₀ Rz(q_i + θ₀)` when it is not an `Rx(α)`.
    general: Option<Matrix3<f64>>,
    /// `(sin α, cos α)` of `R₀ = Rx(α)`.
    alpha_sin_cos: (f64, f64),
    /// `θ₀`.
    theta_offset: f64,
    /// `^iX_S`.
    x_s: Vector3<f64>,
    /// `^S R_i`.
    r_s_i: Matrix3<f64>,
    /// `^iX_v = ^ip_{i+1}` (zero for the last link).
    x_v: Vector3<f64>,
}

impl FullLink {
    /// Link i from its joint frame, the next joint's frame (`None` for the last link) and the
    /// accelerometer pose on the link.
    #[must_use]
    pub fn from_joint(joint: &JointFrame, next: Option<&JointFrame>, pose: &SensorPose) -> Self {
        let (general, alpha_sin_cos) = match joint {
            JointFrame::Dh(j) => (None, j.alpha.sin_cos()),
            JointFrame::Placement { rotation, .. } => (Some(*rotation.matrix()), (0.0, 1.0)),
        };
        Self {
            general,
            alpha_sin_cos,
            theta_offset: joint.theta_offset(),
            x_s: pose.position(),
            r_s_i: pose.rotation().matrix().transpose(),
            x_v: next.map_or_else(Vector3::zeros, JointFrame::origin),
        }
    }

    /// `R₀ᵀ u`.
    #[inline(always)]
    fn r0_t(&self, u: &Vector3<f64>) -> Vector3<f64> {
        match &self.general {
            None => {
                let (s, c) = self.alpha_sin_cos;
                Vector3::new(u.x, c * u.y + s * u.z, -s * u.y + c * u.z)
            }
            Some(r) => r.tr_mul(u),
        }
    }
}

/// `Rz(θ)ᵀ u` given `(sin θ, cos θ)`.
#[inline(always)]
fn rz_t((s, c): (f64, f64), u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * u.x + s * u.y, -s * u.x + c * u.y, u.z)
}

/// `v × z = [v_y, −v_x, 0]`.
#[inline(always)]
fn cross_z(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, -v.x, 0.0)
}

/// Tangent of a link message (or of link i's own motion): `∂ω`, `∂ω̇`, `∂a` by one variable.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
struct Tangent {
    w: Vector3<f64>,
    wd: Vector3<f64>,
    a: Vector3<f64>,
}

/// `(q, q̇, q̈)` at `t − δ` of one joint's kinematic block `xk` (`fb[c][r] = F(−δ)(r, c)`).
#[inline(always)]
fn delayed(fb: &[[f64; 4]; 4], xk: &[f64]) -> [f64; 3] {
    std::array::from_fn(|r| {
        let mut acc = xk[r];
        for c in (r + 1)..4 {
            acc += fb[c][r] * xk[c];
        }
        acc
    })
}

/// Where [`chain_model`] writes the gyros' part: `(δ − δ_g, pred_g, hgyro)`.
type GyroOut<'a> = (f64, &'a mut [Vector3<f64>], &'a mut [f64]);

/// The model readings `pred[i] = ^S a_i` (without bias) of every link at the kinematic state
/// `xk` (`4n` entries, taken back by the delay `F(−δ)`), and the Jacobian rows: accelerometer
/// axis a of link i has its coefficients of joint j's `(q, q̇, q̈, q⃛)` (j ≤ i) at
/// `hacc[(3i + a)·4n + 4j ..][..4]` (the entries of joints > i are not written). With `gyro`
/// (`(shift, pred_g, hgyro)`, `shift = δ − δ_g`), the same for the gyros' model readings
/// `^S R_i (ω_i + shift·ω̇_i)` (module doc, "Gyros").
#[allow(clippy::too_many_arguments)]
fn chain_model(
    links: &[FullLink],
    gravity: &Vector3<f64>,
    fb: &[[f64; 4]; 4],
    xk: &[f64],
    angles: &mut [AngleCache],
    tan: &mut [Tangent],
    pred: &mut [Vector3<f64>],
    hacc: &mut [f64],
    mut gyro: Option<GyroOut<'_>>,
) {
    let n = links.len();
    let kn = 4 * n;
    let (mut w_msg, mut wd_msg, mut a_msg) = (Vector3::zeros(), Vector3::zeros(), -gravity);
    for i in 0..n {
        let l = &links[i];
        let xd = delayed(fb, &xk[4 * i..4 * i + 4]);
        let sc = angles[i].sin_cos(xd[0] + l.theta_offset);
        let (qd, qdd) = (xd[1], xd[2]);
        let rot = |v: &Vector3<f64>| rz_t(sc, &l.r0_t(v));
        let (w, wd, al) = (rot(&w_msg), rot(&wd_msg), rot(&a_msg));
        // (3b), (3c).
        let omega = Vector3::new(w.x, w.y, w.z + qd);
        let omega_dot = Vector3::new(wd.x + w.y * qd, wd.y - w.x * qd, wd.z + qdd);
        let ox_s = omega.cross(&l.x_s);
        let ox_v = omega.cross(&l.x_v);
        let a_s = al + omega_dot.cross(&l.x_s) + omega.cross(&ox_s); // (3)
        pred[i] = l.r_s_i * a_s;
        if let Some((shift, pred_g, _)) = gyro.as_mut() {
            pred_g[i] = l.r_s_i * (omega + *shift * omega_dot);
        }
        let last = i + 1 == n;
        // A tangent (∂ω_i, ∂ω̇_i, ∂a_l) → the reading's tangent; the message tangent in place.
        let reading = |t: &mut Tangent| -> Vector3<f64> {
            let da_s =
                t.a + t.wd.cross(&l.x_s) + t.w.cross(&ox_s) + omega.cross(&t.w.cross(&l.x_s));
            if !last {
                t.a = t.a + t.wd.cross(&l.x_v) + t.w.cross(&ox_v) + omega.cross(&t.w.cross(&l.x_v));
            }
            l.r_s_i * da_s
        };
        let row = |a: usize| (3 * i + a) * kn;
        let write = |h: &mut [f64], j: usize, c: [Vector3<f64>; 3]| {
            // Chain rule through x_δ = F(−δ) x: the coefficients of (q, q̇, q̈, q⃛).
            let k1 = c[1] + c[0] * fb[1][0];
            let k2 = c[2] + c[0] * fb[2][0] + c[1] * fb[2][1];
            let k3 = c[0] * fb[3][0] + c[1] * fb[3][1] + c[2] * fb[3][2];
            for a in 0..3 {
                let o = row(a) + 4 * j;
                h[o] = c[0][a];
                h[o + 1] = k1[a];
                h[o + 2] = k2[a];
                h[o + 3] = k3[a];
            }
        };
        // The gyro reading's tangent from (∂ω_i, ∂ω̇_i).
        let gyro_reading = |t: &Tangent, shift: f64| l.r_s_i * (t.w + shift * t.wd);
        // Upstream variables: through R₀ᵀ, Rzᵀ, then ∂ω̇ += (∂w × z) q̇.
        for j in 0..i {
            let mut c = [Vector3::zeros(); 3];
            let mut cg = [Vector3::zeros(); 3];
            for k in 0..3 {
                let t = &mut tan[3 * j + k];
                let dw = rot(&t.w);
                let dwd = rot(&t.wd);
                t.a = rot(&t.a);
                t.w = dw;
                t.wd = Vector3::new(dwd.x + dw.y * qd, dwd.y - dw.x * qd, dwd.z);
                if let Some((shift, _, _)) = &gyro {
                    cg[k] = gyro_reading(t, *shift);
                }
                c[k] = reading(t);
            }
            write(hacc, j, c);
            if let Some((_, _, hgyro)) = gyro.as_mut() {
                write(hgyro, j, cg);
            }
        }
        // Own variables.
        let dw_q = cross_z(&w);
        let dwd_q = cross_z(&wd) + cross_z(&dw_q) * qd;
        let seeds = [
            Tangent {
                w: dw_q,
                wd: dwd_q,
                a: cross_z(&al),
            },
            Tangent {
                w: Vector3::z(),
                wd: cross_z(&w),
                a: Vector3::zeros(),
            },
            Tangent {
                w: Vector3::zeros(),
                wd: Vector3::z(),
                a: Vector3::zeros(),
            },
        ];
        let mut c = [Vector3::zeros(); 3];
        let mut cg = [Vector3::zeros(); 3];
        for k in 0..3 {
            let mut t = seeds[k];
            if let Some((shift, _, _)) = &gyro {
                cg[k] = gyro_reading(&t, *shift);
            }
            c[k] = reading(&mut t);
            tan[3 * i + k] = t;
        }
        write(hacc, i, c);
        if let Some((_, _, hgyro)) = gyro.as_mut() {
            write(hgyro, i, cg);
        }
        // Model-based virtual sensor at the next joint (eq. 4 with the model reading).
        w_msg = omega;
        wd_msg = omega_dot;
        a_msg = al + omega_dot.cross(&l.x_v) + omega.cross(&ox_v);
    }
}

/// `Σ a_k b_k` in two interleaved partial sums (independent chains for the pipeline).
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0; 4];
    let chunks = n / 4;
    for k in 0..chunks {
        for l in 0..4 {
            s[l] += a[4 * k + l] * b[4 * k + l];
        }
    }
    let mut tail = 0.0;
    for k in 4 * chunks..n {
        tail += a[k] * b[k];
    }
    (s[0] + s[1]) + (s[2] + s[3]) + tail
}

/// One measurement row: coefficients `coef` on the states `s0 .. s0 + coef.len()` plus a
/// coefficient 1 on state `extra` (a bias state, beyond the segment), if any.
#[derive(Debug, Clone, Copy)]
struct Row<'a> {
    s0: usize,
    coef: &'a [f64],
    extra: Option<usize>,
}

impl Row<'_> {
    /// `h·v`.
    #[inline(always)]
    fn dot(&self, v: &[f64]) -> f64 {
        let d = dot(self.coef, &v[self.s0..self.s0 + self.coef.len()]);
        match self.extra {
            Some(b) => d + v[b],
            None => d,
        }
    }
}

/// `u_t = P h_t` for up to four rows, `P` stored in full (`p[c·ns + r]`): column axpys over
/// the rows' nonzero coefficients. `u[t]` has `ns` entries. Dispatched as [`update_block`]
/// (the same bits at every width).
fn project(p: &[f64], ns: usize, rows: &[Row<'_>], u: &mut [&mut [f64]]) {
    pulp::Arch::new().dispatch(Project { p, ns, rows, u });
}

/// [`project`]'s arguments, for the dispatch: `with_simd` is compiled once per instruction
/// set, and the kernel is inlined into it.
struct Project<'a, 'r, 'u> {
    p: &'a [f64],
    ns: usize,
    rows: &'a [Row<'r>],
    u: &'a mut [&'u mut [f64]],
}

impl pulp::WithSimd for Project<'_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        project_kernel(self.p, self.ns, self.rows, self.u);
    }
}

#[inline(always)]
fn project_kernel(p: &[f64], ns: usize, rows: &[Row<'_>], u: &mut [&mut [f64]]) {
    for (row, ut) in rows.iter().zip(u.iter_mut()) {
        let ut = &mut ut[..ns];
        ut.fill(0.0);
        let cols = row.coef.len();
        // Four columns at a time: one pass over u per four.
        let mut k = 0;
        while k + 4 <= cols {
            let c = row.s0 + k;
            let (p0, p1, p2, p3) = (
                &p[c * ns..(c + 1) * ns],
                &p[(c + 1) * ns..(c + 2) * ns],
                &p[(c + 2) * ns..(c + 3) * ns],
                &p[(c + 3) * ns..(c + 4) * ns],
            );
            let h = &row.coef[k..k + 4];
            let (h0, h1, h2, h3) = (h[0], h[1], h[2], h[3]);
            for ((((v, a), b), c), d) in ut.iter_mut().zip(p0).zip(p1).zip(p2).zip(p3) {
                *v += (h0 * a + h1 * b) + (h2 * c + h3 * d);
            }
            k += 4;
        }
        for k in k..cols {
            let c = row.s0 + k;
            let hk = row.coef[k];
            for (v, a) in ut.iter_mut().zip(&p[c * ns..(c + 1) * ns]) {
                *v += hk * a;
            }
        }
        if let Some(b) = row.extra {
            for (v, a) in ut.iter_mut().zip(&p[b * ns..(b + 1) * ns]) {
                *v += a;
            }
        }
    }
}

/// `P ← P − Σ_t g_t g_tᵀ` on the full matrix: entry `(r, c)` loses `Σ_t g_t[r] g_t[c]`, the
/// same products summed in the same order as entry `(c, r)`, so `P` stays exactly symmetric.
/// (Only the upper triangle and a mirror copy is the same arithmetic but slower: the strided
/// copy costs more than the half it saves.)
/// Inlined into [`update_block`]'s dispatched kernel.
#[inline(always)]
fn downdate_kernel<const M: usize>(p: &mut [f64], ns: usize, g: [&[f64]; M]) {
    let g: [&[f64]; M] = std::array::from_fn(|t| &g[t][..ns]);
    for c in 0..ns {
        let gc: [f64; M] = std::array::from_fn(|t| g[t][c]);
        let col = &mut p[c * ns..(c + 1) * ns];
        for r in 0..ns {
            let mut s = g[0][r] * gc[0];
            for t in 1..M {
                s += g[t][r] * gc[t];
            }
            col[r] -= s;
        }
    }
}

/// [`EkfFull::predict`]'s arguments, for the dispatch (as [`Project`]).
struct Predict<'a> {
    filter: &'a mut EkfFull,
    f: &'a [[f64; 4]; 4],
    q: &'a [[f64; 4]; 4],
    h: f64,
}

impl pulp::WithSimd for Predict<'_> {
    type Output = ();
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) {
        self.filter.predict_kernel(self.f, self.q, self.h);
    }
}

/// What one block of rows did ([`update_block`]).
#[derive(Debug, Clone, Copy, Default)]
struct BlockOutcome {
    /// NIS of the applied rows.
    nis: f64,
    /// NIS of the applied rows from `counted_from` on.
    nis_counted: f64,
    /// Rows applied.
    dof: u8,
    /// A row was rejected (innovation variance not positive or a non-finite gain).
    rejected: bool,
}

/// One block of up to four rows (innovations `nu` at the linearisation point, variances `r`)
/// applied to `x`, `P`: the projections `u_t = P h_t`, the sequential scalar updates by the
/// LDLᵀ recursion (`ũ_t = u_t − Σ_{l<t} g_l (h_t·g_l)`, `d_t = h_t·u_t + r_t − Σ_{l<t}
/// (h_t·g_l)²`, `g_t = ũ_t/√d_t`), each innovation re-linearised by `h_t·Δx` (`dx` gathers the
/// state's change), then `P ← P − Σ_t g_t g_tᵀ` once.
///
/// Run with the widest SIMD the CPU has (`pulp`'s runtime dispatch; AVX2 on x86-64 v3). The
/// arithmetic is element-wise or in a fixed order, without fused multiply-adds, so every width
/// gives the same bits.
fn update_block(block: UpdateBlock<'_, '_>) -> BlockOutcome {
    pulp::Arch::new().dispatch(block)
}

/// [`update_block`]'s arguments (`u`: scratch of 4 × `ns`; rows from `counted_from` on count
/// in [`BlockOutcome::nis_counted`]).
struct UpdateBlock<'a, 'r> {
    x: &'a mut [f64],
    p: &'a mut [f64],
    u: &'a mut [f64],
    dx: &'a mut [f64],
    ns: usize,
    rows: &'a [Row<'r>],
    nu: &'a [f64],
    r: &'a [f64],
    counted_from: usize,
}

impl pulp::WithSimd for UpdateBlock<'_, '_> {
    type Output = BlockOutcome;
    /// Compiled once per instruction set; the kernel is inlined into it.
    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> BlockOutcome {
        update_block_kernel(self)
    }
}

#[inline(always)]
fn update_block_kernel(block: UpdateBlock<'_, '_>) -> BlockOutcome {
    let UpdateBlock {
        x,
        p,
        u,
        dx,
        ns,
        rows,
        nu,
        r,
        counted_from,
    } = block;
    let m = rows.len();
    {
        let (u0, rest) = u.split_at_mut(ns);
        let (u1, rest) = rest.split_at_mut(ns);
        let (u2, u3) = rest.split_at_mut(ns);
        let mut us: [&mut [f64]; 4] = [u0, u1, u2, u3];
        project_kernel(p, ns, rows, &mut us[..m]);
    }
    let mut out = BlockOutcome::default();
    let mut applied = [false; 4];
    for t in 0..m {
        let (done, rest) = u.split_at_mut(t * ns);
        let ut = &mut rest[..ns];
        let mut d = rows[t].dot(ut) + r[t];
        for l in 0..t {
            if !applied[l] {
                continue;
            }
            let gl = &done[l * ns..(l + 1) * ns];
            let c = rows[t].dot(gl);
            d -= c * c;
            for (a, b) in ut.iter_mut().zip(gl) {
                *a -= c * b;
            }
        }
        let nut = nu[t] - rows[t].dot(dx);
        if !(d > 0.0 && d.is_finite()) {
            out.rejected = true;
            continue;
        }
        let s = 1.0 / d.sqrt();
        let et = nut * s;
        let mut sum = 0.0;
        for v in ut.iter_mut() {
            *v *= s;
            sum += *v;
        }
        if !(sum.is_finite() && et.is_finite()) {
            out.rejected = true;
            continue;
        }
        for k in 0..ns {
            let step = ut[k] * et;
            x[k] += step;
            dx[k] += step;
        }
        out.nis += et * et;
        if t >= counted_from {
            out.nis_counted += et * et;
        }
        out.dof += 1;
        applied[t] = true;
    }
    let mut g: [&[f64]; 4] = [&[]; 4];
    let mut k = 0;
    for t in 0..m {
        if applied[t] {
            g[k] = &u[t * ns..(t + 1) * ns];
            k += 1;
        }
    }
    match k {
        1 => downdate_kernel::<1>(p, ns, [g[0]]),
        2 => downdate_kernel::<2>(p, ns, [g[0], g[1]]),
        3 => downdate_kernel::<3>(p, ns, [g[0], g[1], g[2]]),
        4 => downdate_kernel::<4>(p, ns, [g[0], g[1], g[2], g[3]]),
        _ => {}
    }
    out
}

/// The NIS of a sensor's three rows (innovations `nu0` at the linearisation point,
/// re-linearised by `dx`; variance `r` per axis) at the current `P`, nothing updated: fault
/// detection of a sensor not used.
fn watched_nis(
    p: &[f64],
    u: &mut [f64],
    dx: &[f64],
    ns: usize,
    rows: &[Row<'_>; 3],
    nu0: [f64; 3],
    r: f64,
) -> Option<f64> {
    let (u0, rest) = u.split_at_mut(ns);
    let (u1, rest) = rest.split_at_mut(ns);
    let (u2, _) = rest.split_at_mut(ns);
    let mut us: [&mut [f64]; 3] = [u0, u1, u2];
    project(p, ns, rows, &mut us);
    // S = H P Hᵀ + R by its LDLᵀ, the whitened innovations one after the other.
    let mut s = [[0.0; 3]; 3];
    for t in 0..3 {
        for l in 0..=t {
            s[t][l] = rows[t].dot(us[l]);
        }
        s[t][t] += r;
    }
    let mut nu: [f64; 3] = std::array::from_fn(|a| nu0[a] - rows[a].dot(dx));
    let mut inv_d = [0.0; 3];
    let mut nis = 0.0;
    for t in 0..3 {
        for l in 0..t {
            let mut v = s[t][l];
            for k in 0..l {
                v -= s[t][k] * s[l][k] * inv_d[k];
            }
            s[t][l] = v;
        }
        let mut d = s[t][t];
        for l in 0..t {
            d -= s[t][l] * s[t][l] * inv_d[l];
            nu[t] -= s[t][l] * inv_d[l] * nu[l];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        inv_d[t] = 1.0 / d;
        nis += nu[t] * nu[t] * inv_d[t];
    }
    nis.is_finite().then_some(nis)
}

/// Parameters of [`EkfFull::new`]; `n = links.len()`.
#[derive(Debug, Clone, PartialEq)]
pub struct EkfFullParams {
    /// Link geometry 1..n.
    pub links: Vec<FullLink>,
    /// Gravity in the base frame.
    pub gravity: Vector3<f64>,
    /// Encoder noise standard deviation \[rad\].
    pub sigma_q: f64,
    /// Accelerometer noise standard deviation per axis \[m/s²\].
    pub sigma_a: f64,
    /// Encoder low-pass time constant \[s\].
    pub encoder_lag: f64,
    /// Snap density `S` of every joint.
    pub snap_density: f64,
    /// Bias random-walk density `S_b`.
    pub bias_density: f64,
    /// Estimate the biases (3 random-walk states per accelerometer); else the nominal biases
    /// are constants.
    pub bias_states: bool,
    /// Nominal biases, sensor 1..n.
    pub nominal_bias: Vec<Vector3<f64>>,
    /// Delay `δ` of the accelerometer readings \[s\].
    pub accel_delay: f64,
    /// Initial standard deviations of `(q, q̇, q̈, q⃛, b)` (the diagonal of `P` at a reset).
    pub initial_std: [f64; 5],
    /// Fuse a rate gyro per link (module doc, "Gyros"); its biases are 3 random-walk states
    /// per gyro with `bias_states`, the nominal constants otherwise.
    pub gyro: Option<GyroParams>,
}

/// The gyro part of [`EkfFull`] (from [`GyroParams`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
struct FullGyro {
    sigma_g2: f64,
    /// `δ − δ_g`: the gyro model is `ω_i + (δ − δ_g) ω̇_i` at `t − δ`.
    shift: f64,
    bias_density: f64,
    /// Nominal biases, sensor 1..n (sensor axes).
    nominal: Vec<Vector3<f64>>,
    bias_var0: f64,
}

/// The full-chain EKF (module doc), `1 ≤ n ≤` [`MAX_JOINTS`].
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct EkfFull {
    links: Vec<FullLink>,
    gravity: Vector3<f64>,
    /// Number of states `N`.
    ns: usize,
    bias_states: bool,
    /// State, see the module doc.
    x: Vec<f64>,
    /// Covariance, column-major `p[c·N + r]`, exactly symmetric.
    p: Vec<f64>,
    model: DiscreteModel<4>,
    bias_density: f64,
    encoder_row: [f64; 4],
    sigma_q2: f64,
    sigma_a2: f64,
    nominal_bias: Vec<Vector3<f64>>,
    /// `F(−δ)`, `fb[c][r] = F(−δ)(r, c)`.
    delay_back: [[f64; 4]; 4],
    /// Initial variances of `(q, q̇, q̈, q⃛, b)`.
    p0: [f64; 5],
    angles: Vec<AngleCache>,
    /// Gyros, if fused.
    gyro: Option<FullGyro>,
    /// Per joint, the factor on `Q(h, S)` (1, or [`Self::set_snap_scale`]'s).
    snap_scale: Vec<f64>,
    // Work space, sized in `new`.
    tan: Vec<Tangent>,
    pred: Vec<Vector3<f64>>,
    hacc: Vec<f64>,
    /// The gyros' model readings (without bias) and Jacobian rows, as `pred`, `hacc`.
    pred_g: Vec<Vector3<f64>>,
    hgyro: Vec<f64>,
    u: Vec<f64>,
    dx: Vec<f64>,
}

impl EkfFull {
    /// A filter of `n = params.links.len()` joints at `x = 0` (nominal biases), `P = P₀`.
    ///
    /// # Errors
    /// [`ConfigError::JointCount`] unless `1 ≤ n ≤` [`MAX_JOINTS`]; [`ConfigError::Length`]
    /// unless `nominal_bias` (and the gyros' `nominal_bias`) has n entries.
    pub fn new(params: &EkfFullParams) -> Result<Self, ConfigError> {
        let n = params.links.len();
        if !(1..=MAX_JOINTS).contains(&n) {
            return Err(ConfigError::JointCount {
                field: "geometry",
                n,
            });
        }
        if params.nominal_bias.len() != n {
            return Err(ConfigError::Length {
                field: "nominal_bias",
                len: params.nominal_bias.len(),
                joints: n,
            });
        }
        if let Some(g) = &params.gyro
            && g.nominal_bias.len() != n
        {
            return Err(ConfigError::Length {
                field: "gyro_biases",
                len: g.nominal_bias.len(),
                joints: n,
            });
        }
        let gyro_states = params.bias_states && params.gyro.is_some();
        let ns = 4 * n
            + if params.bias_states { 3 * n } else { 0 }
            + if gyro_states { 3 * n } else { 0 };
        let tau = params.encoder_lag;
        let mut f = Self {
            links: params.links.clone(),
            gravity: params.gravity,
            ns,
            bias_states: params.bias_states,
            x: vec![0.0; ns],
            p: vec![0.0; ns * ns],
            model: DiscreteModel::new(params.snap_density),
            bias_density: params.bias_density,
            encoder_row: [1.0, -tau, tau * tau, -tau * tau * tau],
            sigma_q2: params.sigma_q * params.sigma_q,
            sigma_a2: params.sigma_a * params.sigma_a,
            nominal_bias: params.nominal_bias.clone(),
            delay_back: crate::discrete::transition::<4>(-params.accel_delay).data.0,
            p0: params.initial_std.map(|s| s * s),
            angles: vec![AngleCache::default(); n],
            snap_scale: vec![1.0; n],
            gyro: params.gyro.as_ref().map(|g| FullGyro {
                sigma_g2: g.sigma_g * g.sigma_g,
                shift: params.accel_delay - g.delay,
                bias_density: g.bias_density,
                nominal: g.nominal_bias.clone(),
                bias_var0: g.bias_std * g.bias_std,
            }),
            tan: vec![Tangent::default(); 3 * n],
            pred: vec![Vector3::zeros(); n],
            hacc: vec![0.0; 3 * n * 4 * n],
            pred_g: vec![Vector3::zeros(); if params.gyro.is_some() { n } else { 0 }],
            hgyro: vec![
                0.0;
                if params.gyro.is_some() {
                    3 * n * 4 * n
                } else {
                    0
                }
            ],
            u: vec![0.0; 4 * ns],
            dx: vec![0.0; ns],
        };
        for i in 0..n {
            f.reset_joint(i, 0.0);
        }
        Ok(f)
    }

    /// The number of joints n.
    #[must_use]
    pub fn joint_count(&self) -> usize {
        self.links.len()
    }

    /// The number of states `N` (`7n` with bias states, `10n` with gyro-bias states too, `4n`
    /// without).
    #[must_use]
    pub fn state_count(&self) -> usize {
        self.ns
    }

    /// The state vector (module doc).
    #[must_use]
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// `P(r, c)`.
    #[must_use]
    #[inline]
    pub fn covariance(&self, r: usize, c: usize) -> f64 {
        let (r, c) = (r.min(c), r.max(c));
        self.p[c * self.ns + r]
    }

    /// `F(h)` and `Q(h)` of the whole state, as [`Self::step`]'s prediction applies them
    /// (block-diagonal: each joint's constant-jerk block with its snap scale, the bias random
    /// walks); allocating, for the offline smoother.
    #[must_use]
    pub fn process_model(&self, h: f64) -> (DMatrix<f64>, DMatrix<f64>) {
        let (ns, n) = (self.ns, self.links.len());
        let f4 = crate::discrete::transition::<4>(h);
        let q4 = crate::discrete::process_noise::<4>(h, self.model.density());
        let mut f = DMatrix::identity(ns, ns);
        let mut q = DMatrix::zeros(ns, ns);
        for j in 0..n {
            let k = self.snap_scale[j];
            for r in 0..4 {
                for c in 0..4 {
                    f[(4 * j + r, 4 * j + c)] = f4[(r, c)];
                    q[(4 * j + r, 4 * j + c)] = if k == 1.0 { q4[(r, c)] } else { k * q4[(r, c)] };
                }
            }
        }
        let qg = self.gyro.as_ref().map_or(0.0, |g| g.bias_density * h);
        for s in 4 * n..ns {
            q[(s, s)] = if s < 7 * n { self.bias_density * h } else { qg };
        }
        (f, q)
    }

    /// The full covariance matrix `P` (allocating).
    #[must_use]
    pub fn covariance_matrix(&self) -> DMatrix<f64> {
        DMatrix::from_fn(self.ns, self.ns, |r, c| self.covariance(r, c))
    }

    /// `(q_i, q̇_i, q̈_i)`.
    #[must_use]
    #[inline]
    pub fn joint_state(&self, i: usize) -> [f64; 3] {
        [self.x[4 * i], self.x[4 * i + 1], self.x[4 * i + 2]]
    }

    /// Standard deviations of `(q_i, q̇_i, q̈_i)` from `P`.
    #[must_use]
    #[inline]
    pub fn joint_std(&self, i: usize) -> [f64; 3] {
        std::array::from_fn(|k| {
            let s = 4 * i + k;
            self.p[s * self.ns + s].max(0.0).sqrt()
        })
    }

    /// Bias of sensor `i` (estimated, or the nominal constant without bias states).
    #[must_use]
    #[inline]
    pub fn bias(&self, i: usize) -> Vector3<f64> {
        if self.bias_states {
            let b = 4 * self.links.len() + 3 * i;
            Vector3::new(self.x[b], self.x[b + 1], self.x[b + 2])
        } else {
            self.nominal_bias[i]
        }
    }

    /// Joint `i` runs with the snap density `scale · S` (a joint that no sensor sees, at or
    /// beyond its link, is an encoder-only filter, best with the KF's density).
    pub fn set_snap_scale(&mut self, i: usize, scale: f64) {
        if let Some(s) = self.snap_scale.get_mut(i) {
            *s = scale;
        }
    }

    /// Whether the gyros are fused.
    #[must_use]
    pub fn uses_gyro(&self) -> bool {
        self.gyro.is_some()
    }

    /// First state of the gyro biases (with gyros and bias states).
    fn gyro_base(&self) -> Option<usize> {
        (self.bias_states && self.gyro.is_some()).then(|| 7 * self.links.len())
    }

    /// Gyro bias of link `i` (sensor axes; estimated, or the nominal constant without bias
    /// states; zero without gyros).
    #[must_use]
    #[inline]
    pub fn gyro_bias(&self, i: usize) -> Vector3<f64> {
        match (self.gyro_base(), &self.gyro) {
            (Some(b), _) => {
                let b = b + 3 * i;
                Vector3::new(self.x[b], self.x[b + 1], self.x[b + 2])
            }
            (None, Some(g)) => g.nominal[i],
            (None, None) => Vector3::zeros(),
        }
    }

    /// Re-initialise joint `i`: `x_i = [q, 0, 0, 0]`, its biases nominal, its rows and columns of
    /// `P` zero but for the initial variances on the diagonal (no correlation with the other
    /// joints: `P` stays positive definite).
    pub fn reset_joint(&mut self, i: usize, q: f64) {
        let ns = self.ns;
        self.x[4 * i..4 * i + 4].copy_from_slice(&[q, 0.0, 0.0, 0.0]);
        if self.bias_states {
            let b = 4 * self.links.len() + 3 * i;
            for k in 0..3 {
                self.x[b + k] = self.nominal_bias[i][k];
            }
        }
        let gyro_base = self.gyro_base();
        let n = self.links.len();
        if let (Some(b), Some(g)) = (gyro_base, &self.gyro) {
            for k in 0..3 {
                self.x[b + 3 * i + k] = g.nominal[i][k];
            }
        }
        let kn = 4 * self.links.len();
        let (nb, p0) = (if self.bias_states { 3 } else { 0 }, self.p0);
        let ng = if gyro_base.is_some() { 3 } else { 0 };
        let var_g = self.gyro.as_ref().map_or(0.0, |g| g.bias_var0);
        let states = (0..4 + nb + ng).map(|k| {
            if k < 4 {
                (4 * i + k, p0[k])
            } else if k < 4 + nb {
                (kn + 3 * i + k - 4, p0[4])
            } else {
                (7 * n + 3 * i + k - 7, var_g)
            }
        });
        for (s, var) in states {
            for k in 0..ns {
                self.p[s * ns + k] = 0.0;
                self.p[k * ns + s] = 0.0;
            }
            self.p[s * ns + s] = var;
        }
    }

    /// After an isolated sensor of link `i` (a gyro found faulty): the motion states
    /// `(q̇, q̈, q⃛)` of joints 1..=i, which its faulty samples moved, get their initial variances
    /// added to `P`'s diagonal (a positive semi-definite addition: `P` stays positive
    /// definite), so that the healthy sensors take them back within a few steps instead of the
    /// filter trusting the corrupted estimate (and their innovations blaming the next sensor).
    pub fn inflate_motion(&mut self, i: usize) {
        let ns = self.ns;
        for j in 0..=i.min(self.links.len() - 1) {
            for k in 1..4 {
                let s = 4 * j + k;
                self.p[s * ns + s] += self.p0[k];
            }
        }
    }

    /// Whether every state and every entry of `P` (upper triangle) is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        let ns = self.ns;
        let mut s = 0.0;
        for c in 0..ns {
            s += self.p[c * ns..=c * ns + c].iter().sum::<f64>();
        }
        s += self.x.iter().sum::<f64>();
        s.is_finite() && self.x.iter().all(|v| v.is_finite())
    }

    /// Time update over `h`: `x ← F x`, `P ← F P Fᵀ + Q` on the upper triangle, block by block;
    /// dispatched as [`update_block`] (the same bits at every width).
    fn predict(&mut self, f: &[[f64; 4]; 4], q: &[[f64; 4]; 4], h: f64) {
        pulp::Arch::new().dispatch(Predict {
            filter: self,
            f,
            q,
            h,
        });
    }

    /// [`Self::predict`], inlined into its dispatched kernel.
    #[inline(always)]
    fn predict_kernel(&mut self, f: &[[f64; 4]; 4], q: &[[f64; 4]; 4], h: f64) {
        let (ns, n) = (self.ns, self.links.len());
        let kn = 4 * n;
        let apply = |v: &mut [f64]| {
            for r in 0..3 {
                let mut acc = v[r];
                for c in (r + 1)..4 {
                    acc += f[c][r] * v[c];
                }
                v[r] = acc;
            }
        };
        for j in 0..n {
            apply(&mut self.x[4 * j..4 * j + 4]);
        }
        let p = &mut self.p;
        // The lower triangles of the diagonal kinematic blocks (read by F P below).
        for j in 0..n {
            for c in 4 * j..4 * j + 4 {
                for r in (c + 1)..4 * j + 4 {
                    p[c * ns + r] = p[r * ns + c];
                }
            }
        }
        // F P: column c, the kinematic blocks at or above it.
        for c in 0..ns {
            let blocks = if c < kn { c / 4 + 1 } else { n };
            let col = &mut p[c * ns..c * ns + ns];
            for j in 0..blocks {
                apply(&mut col[4 * j..4 * j + 4]);
            }
        }
        // (F P) Fᵀ: within each kinematic block, column r += Σ_{k>r} F(r, k) column k (rows up
        // to the diagonal; columns k > r are read before they change).
        for j in 0..n {
            for r in 0..3 {
                let c = 4 * j + r;
                for k in (r + 1)..4 {
                    let fk = f[k][r];
                    let src = (4 * j + k) * ns;
                    for row in 0..=c {
                        p[c * ns + row] += fk * p[src + row];
                    }
                }
            }
            let k = self.snap_scale[j];
            for c in 0..4 {
                for r in 0..=c {
                    p[(4 * j + c) * ns + 4 * j + r] += if k == 1.0 { q[c][r] } else { k * q[c][r] };
                }
            }
        }
        let qb = self.bias_density * h;
        let qg = self.gyro.as_ref().map_or(0.0, |g| g.bias_density * h);
        for s in kn..ns {
            p[s * ns + s] += if s < 7 * n { qb } else { qg };
        }
        // The lower triangle from the upper one.
        for c in 0..ns {
            for r in (c + 1)..ns {
                p[c * ns + r] = p[r * ns + c];
            }
        }
    }

    /// Test oracle (feature `reference`; issue 13's "other direction"): zero every covariance
    /// between the states of links `i` and `j` with `|i − j| > neighbours` (a link's states: its
    /// joint's block and its sensor's biases), as a chain that carries only the
    /// cross-covariances of links up to `neighbours` apart would hold `P`. With `bound`, each
    /// dropped `P_rc` adds `|P_rc| √(P_rr/P_cc)` to `P_rr` (and the mirror to `P_cc`): every
    /// dropped pair minus its two additions is a positive semi-definite 2×2, so the result
    /// bounds `P` from above and stays positive semi-definite. Without, the entries are only
    /// zeroed (`P` may become indefinite).
    #[cfg(feature = "reference")]
    pub fn band_covariance(&mut self, neighbours: usize, bound: bool) {
        let n = self.links.len();
        let ns = self.ns;
        let link = |s: usize| {
            if s < 4 * n {
                s / 4
            } else {
                ((s - 4 * n) / 3) % n
            }
        };
        let diag: Vec<f64> = (0..ns).map(|r| self.p[r * ns + r]).collect();
        let mut inflate = vec![0.0; ns];
        for c in 0..ns {
            for r in 0..ns {
                if link(r).abs_diff(link(c)) > neighbours {
                    let p = self.p[c * ns + r].abs();
                    if bound && p > 0.0 {
                        inflate[r] += p * (diag[r] / diag[c]).sqrt();
                    }
                    self.p[c * ns + r] = 0.0;
                }
            }
        }
        for (r, d) in inflate.iter().enumerate() {
            self.p[r * ns + r] += d;
        }
    }

    /// One step: predict over `h`, then update with every valid sensor, joint 1 → n (module
    /// doc). `q_meas`/`acc`/`gyro` are the raw readings (`gyro` used only if the gyros are
    /// fused), `valid` says which to use; `reports[i]` receives joint i's part: the NIS of its
    /// rows (their whitened innovations, in the order of the sequential update: the sum over the
    /// joints is the batch NIS), their count, the accelerometer's and the gyro's own NIS and
    /// model readings, and whether a row was rejected (innovation variance not positive or a
    /// non-finite gain). Allocates nothing.
    ///
    /// # Panics
    /// If `q_meas`, `acc`, `gyro`, `valid`'s vectors or `reports` have fewer than n entries.
    pub fn step(
        &mut self,
        h: f64,
        q_meas: &[f64],
        acc: &[Vector3<f64>],
        gyro: Option<&[Vector3<f64>]>,
        valid: &SensorValidity,
        reports: &mut [JointReport],
    ) {
        let n = self.links.len();
        let (ns, kn) = (self.ns, 4 * n);
        let (f, q) = {
            let (f, q) = self.model.matrices(h);
            (f.data.0, q.data.0)
        };
        self.predict(&f, &q, h);
        let gyro = gyro.filter(|_| self.gyro.is_some());
        chain_model(
            &self.links,
            &self.gravity,
            &self.delay_back,
            &self.x[..kn],
            &mut self.angles,
            &mut self.tan,
            &mut self.pred,
            &mut self.hacc,
            match (&self.gyro, gyro) {
                (Some(g), Some(_)) => Some((g.shift, &mut self.pred_g[..], &mut self.hgyro[..])),
                _ => None,
            },
        );
        // Innovations at the predicted state (the linearisation point); later rows are
        // re-linearised by h·Δx, Δx the change of the state by the rows before them.
        self.dx.fill(0.0);
        let e = self.encoder_row;
        let gyro_base = self.gyro_base();
        for i in 0..n {
            let mut report = JointReport::default();
            let mut rows_buf = [Row {
                s0: 0,
                coef: &[],
                extra: None,
            }; 4];
            let mut nu = [0.0; 4];
            let mut r = [0.0; 4];
            let mut m = 0;
            let x = &self.x;
            if valid.encoder[i] {
                rows_buf[m] = Row {
                    s0: 4 * i,
                    coef: &e,
                    extra: None,
                };
                nu[m] = q_meas[i] - dot(&e, &x[4 * i..4 * i + 4]);
                r[m] = self.sigma_q2;
                m += 1;
            }
            let enc_rows = m;
            let bias = self.bias(i);
            report.acc_model = self.pred[i] + bias;
            let acc_rows: [Row<'_>; 3] = std::array::from_fn(|a| {
                let o = (3 * i + a) * kn;
                Row {
                    s0: 0,
                    coef: &self.hacc[o..o + 4 * (i + 1)],
                    extra: self.bias_states.then_some(kn + 3 * i + a),
                }
            });
            let acc_nu: [f64; 3] = std::array::from_fn(|a| acc[i][a] - report.acc_model[a]);
            if valid.accel[i] {
                for a in 0..3 {
                    rows_buf[m] = acc_rows[a];
                    nu[m] = acc_nu[a];
                    r[m] = self.sigma_a2;
                    m += 1;
                }
            }
            if m > 0 {
                let o = update_block(UpdateBlock {
                    x: &mut self.x,
                    p: &mut self.p,
                    u: &mut self.u,
                    dx: &mut self.dx,
                    ns,
                    rows: &rows_buf[..m],
                    nu: &nu[..m],
                    r: &r[..m],
                    counted_from: enc_rows,
                });
                report.nis = o.nis;
                report.dof = o.dof;
                report.rejected = o.rejected;
                if valid.accel[i] {
                    report.acc_nis = (!o.rejected).then_some(o.nis_counted);
                }
            }
            if !valid.accel[i] && valid.monitor_accel[i] {
                // Watched, not used (fault detection): its NIS after the encoder row.
                report.acc_nis = watched_nis(
                    &self.p,
                    &mut self.u,
                    &self.dx,
                    ns,
                    &acc_rows,
                    acc_nu,
                    self.sigma_a2,
                );
            }
            // The gyro's three rows (module doc, "Gyros"), a block of their own after the
            // encoder's and the accelerometer's.
            if let (Some(g), Some(readings)) = (&self.gyro, gyro) {
                let bias_g = match gyro_base {
                    Some(b) => {
                        let b = b + 3 * i;
                        Vector3::new(self.x[b], self.x[b + 1], self.x[b + 2])
                    }
                    None => g.nominal[i],
                };
                report.gyro_model = self.pred_g[i] + bias_g;
                let rows: [Row<'_>; 3] = std::array::from_fn(|a| {
                    let o = (3 * i + a) * kn;
                    Row {
                        s0: 0,
                        coef: &self.hgyro[o..o + 4 * (i + 1)],
                        extra: gyro_base.map(|b| b + 3 * i + a),
                    }
                });
                let nu_g: [f64; 3] = std::array::from_fn(|a| readings[i][a] - report.gyro_model[a]);
                if valid.gyro[i] {
                    let o = update_block(UpdateBlock {
                        x: &mut self.x,
                        p: &mut self.p,
                        u: &mut self.u,
                        dx: &mut self.dx,
                        ns,
                        rows: &rows,
                        nu: &nu_g,
                        r: &[g.sigma_g2; 3],
                        counted_from: 0,
                    });
                    report.nis += o.nis;
                    report.dof += o.dof;
                    report.rejected |= o.rejected;
                    report.gyro_nis = (!o.rejected).then_some(o.nis_counted);
                } else if valid.monitor_gyro[i] {
                    report.gyro_nis =
                        watched_nis(&self.p, &mut self.u, &self.dx, ns, &rows, nu_g, g.sigma_g2);
                }
            }
            reports[i] = report;
        }
    }

    /// The model readings (without bias) and the accelerometer Jacobian `∂(^S a_1..n)/∂x`
    /// (`3n × N`, the bias columns included) at the state `x` (the test oracle of the exact
    /// Jacobian; allocating).
    ///
    /// # Panics
    /// If `x` has not `N` entries.
    #[must_use]
    pub fn accel_model(&self, x: &[f64]) -> (Vec<Vector3<f64>>, DMatrix<f64>) {
        let (acc, _) = self.models(x);
        acc
    }

    /// As [`Self::accel_model`], for the gyros' readings `^S R_i (ω_i + (δ − δ_g) ω̇_i)` and
    /// their Jacobian (the gyro-bias columns included); `None` without gyros.
    ///
    /// # Panics
    /// If `x` has not `N` entries.
    #[must_use]
    pub fn gyro_model(&self, x: &[f64]) -> Option<(Vec<Vector3<f64>>, DMatrix<f64>)> {
        self.models(x).1
    }

    /// [`Self::accel_model`] and [`Self::gyro_model`].
    #[allow(clippy::type_complexity)]
    fn models(
        &self,
        x: &[f64],
    ) -> (
        (Vec<Vector3<f64>>, DMatrix<f64>),
        Option<(Vec<Vector3<f64>>, DMatrix<f64>)>,
    ) {
        assert_eq!(x.len(), self.ns, "state of {} entries", self.ns);
        let n = self.links.len();
        let kn = 4 * n;
        let mut angles = vec![AngleCache::default(); n];
        let mut tan = vec![Tangent::default(); 3 * n];
        let mut pred = vec![Vector3::zeros(); n];
        let mut hacc = vec![0.0; 3 * n * kn];
        let mut pred_g = vec![Vector3::zeros(); n];
        let mut hgyro = vec![0.0; 3 * n * kn];
        chain_model(
            &self.links,
            &self.gravity,
            &self.delay_back,
            &x[..kn],
            &mut angles,
            &mut tan,
            &mut pred,
            &mut hacc,
            self.gyro
                .as_ref()
                .map(|g| (g.shift, &mut pred_g[..], &mut hgyro[..])),
        );
        let jacobian = |h: &[f64], bias: Option<usize>| {
            DMatrix::from_fn(3 * n, self.ns, |row, c| {
                let i = row / 3;
                if c < kn {
                    if c < 4 * (i + 1) {
                        h[row * kn + c]
                    } else {
                        0.0
                    }
                } else if bias.is_some_and(|b| c == b + row) {
                    1.0
                } else {
                    0.0
                }
            })
        };
        let acc = (pred, jacobian(&hacc, self.bias_states.then_some(kn)));
        let gyro = self
            .gyro
            .is_some()
            .then(|| (pred_g, jacobian(&hgyro, self.gyro_base())));
        (acc, gyro)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinematics::DhJoint;

    fn filter(joints: &[JointFrame], bias_states: bool) -> EkfFull {
        filter_with(joints, bias_states, false)
    }

    fn filter_with(joints: &[JointFrame], bias_states: bool, gyro: bool) -> EkfFull {
        let n = joints.len();
        let links = (0..n)
            .map(|i| {
                let pose = SensorPose {
                    d: 0.05 + 0.01 * i as f64,
                    theta: 0.3 * i as f64,
                    r: 0.2,
                    alpha: 0.4 - 0.1 * i as f64,
                };
                FullLink::from_joint(&joints[i], joints.get(i + 1), &pose)
            })
            .collect();
        EkfFull::new(&EkfFullParams {
            links,
            gravity: Vector3::new(0.0, 0.0, -9.81),
            sigma_q: 1e-4,
            sigma_a: 0.07,
            encoder_lag: 5e-4,
            snap_density: 1e6,
            bias_density: 3e-3,
            bias_states,
            nominal_bias: vec![Vector3::new(0.01, -0.02, 0.03); n],
            accel_delay: 7.5e-4,
            initial_std: [1e-3, 1.0, 10.0, 300.0, 0.3],
            gyro: gyro.then(|| GyroParams {
                sigma_g: 3e-3,
                delay: 1e-3,
                bias_density: 1e-6,
                nominal_bias: vec![Vector3::new(-0.01, 0.02, 0.005); n],
                bias_std: 0.02,
            }),
        })
        .expect("valid")
    }

    /// The forward-mode Jacobian of every accelerometer and gyro reading equals central finite
    /// differences, on the Table I arm, the Panda and the Panda written as placements.
    #[test]
    fn exact_jacobian_matches_central_differences() {
        let panda = kinematics::presets::panda().joints;
        let placements: Vec<JointFrame> = panda
            .iter()
            .map(|j| JointFrame::Placement {
                rotation: j.rotation(0.0),
                translation: j.origin(),
            })
            .collect();
        let dh3: Vec<JointFrame> = (0..3)
            .map(|i| JointFrame::Dh(DhJoint::new(0.1 * i as f64, 0.7 * i as f64, 0.2)))
            .collect();
        for (name, joints) in [
            ("table_one", kinematics::presets::table_one().joints),
            ("panda", panda.clone()),
            ("panda placements", placements),
            ("three joints", dh3),
        ] {
            for (bias_states, gyro) in [(true, false), (false, false), (true, true), (false, true)]
            {
                let f = filter_with(&joints, bias_states, gyro);
                let ns = f.state_count();
                let x: Vec<f64> = (0..ns)
                    .map(|k| {
                        0.7 * ((k as f64) * 1.3 + 0.2).sin() * if k % 4 == 3 { 20.0 } else { 1.0 }
                    })
                    .collect();
                let (_, jac) = f.accel_model(&x);
                let gyro_jac = f.gyro_model(&x).map(|(_, j)| j);
                assert_eq!(gyro_jac.is_some(), gyro);
                let gyro_base = 4 * joints.len() + if bias_states { 3 * joints.len() } else { 0 };
                let mut worst: f64 = 0.0;
                for c in 0..ns {
                    let step = if c % 4 == 3 && c < 4 * joints.len() {
                        1e-3
                    } else {
                        1e-6
                    };
                    let (mut xp, mut xm) = (x.clone(), x.clone());
                    xp[c] += step;
                    xm[c] -= step;
                    let (yp, _) = f.accel_model(&xp);
                    let (ym, _) = f.accel_model(&xm);
                    if let Some(gj) = &gyro_jac {
                        let (gp, _) = f.gyro_model(&xp).expect("gyros");
                        let (gm, _) = f.gyro_model(&xm).expect("gyros");
                        for row in 0..3 * joints.len() {
                            let (i, a) = (row / 3, row % 3);
                            let bias = if bias_states && c == gyro_base + row {
                                1.0
                            } else {
                                0.0
                            };
                            let fd = (gp[i][a] - gm[i][a]) / (2.0 * step) + bias;
                            let err = (fd - gj[(row, c)]).abs() / (1.0 + fd.abs());
                            worst = worst.max(err);
                        }
                    }
                    for row in 0..3 * joints.len() {
                        let (i, a) = (row / 3, row % 3);
                        // The bias enters the reading y = ^Sa + b, not the model: add it.
                        let bias = if bias_states && c == 4 * joints.len() + row {
                            1.0
                        } else {
                            0.0
                        };
                        let fd = (yp[i][a] - ym[i][a]) / (2.0 * step) + bias;
                        let err = (fd - jac[(row, c)]).abs() / (1.0 + fd.abs());
                        worst = worst.max(err);
                    }
                }
                assert!(
                    worst < 1e-6,
                    "{name} (bias states {bias_states}, gyros {gyro}): {worst:e}"
                );
            }
        }
    }

    /// `P` stays symmetric positive definite over a noisy run with variable steps.
    #[test]
    fn covariance_stays_positive_definite() {
        let f0 = filter(&kinematics::presets::table_one().joints, true);
        let mut f = f0.clone();
        let n = f.joint_count();
        let valid = SensorValidity::all_valid(n);
        let mut reports = vec![JointReport::default(); n];
        for k in 0..3000 {
            let t = k as f64 * 1e-3;
            let q: Vec<f64> = (0..n).map(|i| 0.3 * (t * (1.0 + i as f64)).sin()).collect();
            let acc: Vec<Vector3<f64>> = (0..n)
                .map(|i| Vector3::new(0.1 * (t + i as f64).cos(), 9.81 * (0.2 * t).cos(), 0.3))
                .collect();
            let h = if k % 3 == 0 { 5e-4 } else { 1e-3 };
            f.step(h, &q, &acc, None, &valid, &mut reports);
        }
        let p = f.covariance_matrix();
        assert!(p.iter().all(|v| v.is_finite()));
        let eig = p.symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "smallest eigenvalue {}", eig.min());
        assert!(f.is_finite());
    }
}
