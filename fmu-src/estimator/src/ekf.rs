//! The decentralised EKF chain of the paper (eqs. 2–4, 8): one 4-state constant-jerk filter per
//! joint (plus optional random-walk accelerometer-bias states), corrected by the joint encoder
//! and the link's triaxial accelerometer.
//!
//! # Model of joint i (1-based in the paper, 0-based in the arrays)
//! State `x_i = [q_i, q̇_i, q̈_i, q⃛_i, b_iᵀ]ᵀ` (`b_i ∈ R³`, sensor axes, only if bias states are
//! on: `NX = 7`; with `NX = 4` the configured nominal bias is used as a constant).
//! Dynamics: the exact discretisation of the constant-jerk chain (eq. 1) on the first four states,
//! `b_{k+1} = b_k + w_b` (random walk of density `S_b`).
//! Measurement (eq. 8): `y_i = [q_i ; ^S a_i(q_i, q̇_i, q̈_i) + b_i] + v`.
//!
//! The accelerometer model needs what link i−1 hands on, a [`LinkMessage`]
//! `(ω_{i−1}, ω̇_{i−1}, ^{i−1}a_v)` in frame i−1, with `^{i−1}a_v` the specific force at the
//! origin of joint i (the *virtual sensor*). With `R = ^{i−1}R_i(q_i) = R₀ Rz(q_i + θ₀)`, `R₀`
//! the joint frame's fixed rotation ([`FixedRotation`]: `Rx(α_{i−1})` for a modified-DH joint,
//! any rotation for a general joint frame) and `θ₀` its offset:
//!
//! ```text
//! ω_i   = Rᵀ ω_{i−1} + q̇_i z                                   (3b)
//! ω̇_i   = Rᵀ ω̇_{i−1} + (Rᵀ ω_{i−1}) × (q̇_i z) + q̈_i z             (3c)
//! ^i a_l = Rᵀ ^{i−1}a_v                                         (joint origin)
//! ^i a_S = ^i a_l + ω̇_i × ^iX_S + ω_i × (ω_i × ^iX_S)               (3)
//! ^S a   = ^S R_i ^i a_S                                         (8, without the bias)
//! ```
//!
//! and link i hands on, from its *measured* accelerometer with the bias removed (eq. 4),
//!
//! ```text
//! ^i a_v = ^iR_S (y_acc − b̂) + ω̇_i × (^iX_v − ^iX_S) + ω_i × (ω_i × (^iX_v − ^iX_S)),
//! ```
//!
//! `^iX_v = ^i p_{i+1}` (origin of joint i+1). The base is fixed: `ω_0 = ω̇_0 = 0`,
//! `^0a_v = −g_w`. Joints are processed 1 → n each step (`1 ≤ n ≤` [`MAX_JOINTS`], fixed when
//! the chain is built) and only neighbours exchange messages.
//!
//! # Noise bookkeeping for the virtual sensor
//! The virtual sensor carries the upstream accelerometer's noise (and the error of the upstream
//! estimates, through the lever arm) into the downstream joint's measurement. A [`LinkMessage`]
//! therefore also carries per-axis variances (an isotropic first-order approximation) of `a_v`,
//! `ω` and `ω̇`; joint i's accelerometer noise is
//! `r_i = σ_a² + var(a_v) + |X_S|² var(ω̇_{i−1}) + 4 |ω_i|² |X_S|² var(ω_{i−1})`.
//! For joint 1 the base message is exact and `r_1 = σ_a²`.

// Numerical code indexes several parallel per-joint / per-state arrays with one index.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix3, Rotation3, RowVector4, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::MAX_JOINTS;
use crate::config::ConfigError;
use crate::discrete::DiscreteModel;
#[cfg(feature = "reference")]
use crate::kalman::joseph_update;
use crate::kalman::{UpdateError, UpdateOutcome};
use kinematics::{
    DhJoint, JointFrame, SensorPose, angle_addition_max_step, sin_cos_by_angle_addition,
};

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

/// The chain's common update (an optional encoder row, then three accelerometer rows) with
/// the accelerometer rows as one block: after the encoder row's scalar update (`E = 1`), the
/// reduced 3×3 innovation covariance `S'` is inverted in closed form (cofactors and one
/// division, instead of three divisions in sequence: a shorter dependency chain), then
/// `x ← x + k₀ ν₀ + W ν'` and `P ← P − u₀ u₀ᵀ/d₀ − Ũ W ᵀ` with `W = Ũ S'⁻¹` (`Ũ`: the rows'
/// `P hᵀ` less their encoder part). The same batch update as the sequential rows of
/// [`JointEkf::update_pattern`]; `None` (nothing changed) unless `d₀` and `S'` are positive
/// definite and finite, in which case the sequential rows decide.
///
/// `us[j] = P h_j`, `a[j][m] = h_j·u_m` (`m ≤ j`), `nu`, `r` as in `update_pattern`.
/// Returns the NIS and its accelerometer part `ν'ᵀS'⁻¹ν'` (conditioned on the encoder row).
#[inline(always)]
fn block_update<const NX: usize, const E: usize, const M: usize>(
    p: &mut [[f64; NX]; NX],
    x: &mut [f64; NX],
    us: &[[f64; 8]; M],
    a: &[[f64; M]; M],
    nu: &[f64; M],
    r: &[f64; M],
) -> Option<(f64, f64)> {
    let g = |k: usize| E + k; // row of accelerometer axis k
    let (d0, nu0) = if E == 1 {
        (a[0][0] + r[0], nu[0])
    } else {
        (1.0, 0.0)
    };
    let inv0 = if E == 1 { 1.0 / d0 } else { 0.0 };
    // S' = S_aa − s_a0 s_0aᵀ/d₀ and ν' = ν_a − s_a0 ν₀/d₀.
    let entry = |j: usize, k: usize| {
        // k ≤ j
        let mut v = a[g(j)][g(k)];
        if j == k {
            v += r[g(j)];
        }
        if E == 1 {
            v -= a[g(j)][0] * a[g(k)][0] * inv0;
        }
        v
    };
    let (s00, s10, s11) = (entry(0, 0), entry(1, 0), entry(1, 1));
    let (s20, s21, s22) = (entry(2, 0), entry(2, 1), entry(2, 2));
    let s = [[s00, s10, s20], [s10, s11, s21], [s20, s21, s22]];
    let nup: [f64; 3] = std::array::from_fn(|j| {
        if E == 1 {
            nu[g(j)] - a[g(j)][0] * inv0 * nu0
        } else {
            nu[g(j)]
        }
    });
    // Cofactors of the symmetric S'; positive definite iff s00, the 2×2 minor and det > 0.
    let c00 = s[1][1] * s[2][2] - s[1][2] * s[1][2];
    let c01 = s[0][2] * s[1][2] - s[0][1] * s[2][2];
    let c02 = s[0][1] * s[1][2] - s[0][2] * s[1][1];
    let c11 = s[0][0] * s[2][2] - s[0][2] * s[0][2];
    let c12 = s[0][1] * s[0][2] - s[0][0] * s[1][2];
    let c22 = s[0][0] * s[1][1] - s[0][1] * s[0][1];
    let det = s[0][0] * c00 + s[0][1] * c01 + s[0][2] * c02;
    // (Both positive: their sum is below f64::MAX only if both are finite.)
    let spd = d0 > 0.0 && s[0][0] > 0.0 && c22 > 0.0 && det > 0.0 && d0 + det < f64::MAX;
    if !spd {
        return None;
    }
    // S'⁻¹ = cof / det; the division is applied last, so that the sums over the cofactors
    // need not wait for it.
    let inv_det = 1.0 / det;
    let cof = [[c00, c01, c02], [c01, c11, c12], [c02, c12, c22]];
    // Ũ_j = u_j − u₀ s_j0/d₀.
    let ut: [[f64; 8]; 3] = std::array::from_fn(|j| {
        let mut v = us[g(j)];
        if E == 1 {
            let c = F2::splat(a[g(j)][0] * inv0);
            let u0 = &us[0];
            pairwise::<8>(|i| (F2::load(&v, i) - F2::load(u0, i) * c).store(&mut v, i));
        }
        v
    });
    // W_j = Σ_k Ũ_k (S'⁻¹)_kj = (Σ_k Ũ_k cof_kj) / det.
    let scale = F2::splat(inv_det);
    let w: [[f64; 8]; 3] = std::array::from_fn(|j| {
        let mut v = [0.0; 8];
        let (m0, m1, m2) = (
            F2::splat(cof[0][j]),
            F2::splat(cof[1][j]),
            F2::splat(cof[2][j]),
        );
        pairwise::<8>(|i| {
            ((F2::load(&ut[0], i) * m0 + F2::load(&ut[1], i) * m1 + F2::load(&ut[2], i) * m2)
                * scale)
                .store(&mut v, i);
        });
        v
    });
    // x ← x + u₀ ν₀/d₀ + Σ_j W_j ν'_j.
    let step0 = F2::splat(inv0 * nu0);
    let stepw = nup.map(F2::splat);
    let mut xs = [0.0; 8];
    xs[..NX].copy_from_slice(x);
    pairwise::<8>(|i| {
        let mut v = F2::load(&xs, i);
        if E == 1 {
            v = v + F2::load(&us[0], i) * step0;
        }
        v = v
            + F2::load(&w[0], i) * stepw[0]
            + F2::load(&w[1], i) * stepw[1]
            + F2::load(&w[2], i) * stepw[2];
        v.store(&mut xs, i);
    });
    x.copy_from_slice(&xs[..NX]);
    let nis_a: f64 = (0..3)
        .map(|j| nup[j] * (cof[j][0] * nup[0] + cof[j][1] * nup[1] + cof[j][2] * nup[2]))
        .sum::<f64>()
        * inv_det;
    let nis = if E == 1 {
        nu0 * nu0 * inv0 + nis_a
    } else {
        nis_a
    };
    // P ← P − u₀ u₀ᵀ/d₀ − Σ_j Ũ_j W_jᵀ.
    let (l0, r0) = if E == 1 {
        (us[0], scaled(&us[0], inv0))
    } else {
        ([0.0; 8], [0.0; 8])
    };
    downdate::<NX, 4>(p, &[l0, ut[0], ut[1], ut[2]], &[r0, w[0], w[1], w[2]]);
    Some((nis, nis_a))
}

/// `h·v` for the sparse row `h = [kin, 0…] + e_bias`.
#[inline(always)]
fn dot_row(kin: &[f64; 4], bias: Option<usize>, v: &[f64; 8]) -> f64 {
    let d = kin[0] * v[0] + kin[1] * v[1] + kin[2] * v[2] + kin[3] * v[3];
    match bias {
        Some(b) => d + v[b],
        None => d,
    }
}

/// `s v`, two entries at a time.
#[inline(always)]
fn scaled(v: &[f64; 8], s: f64) -> [f64; 8] {
    let (mut out, s2) = ([0.0; 8], F2::splat(s));
    pairwise::<8>(|i| (F2::load(v, i) * s2).store(&mut out, i));
    out
}

/// `P ← P − Σ_t l_t r_tᵀ`, where the terms sum to a symmetric matrix (an update's rank-one
/// downdates `ũ_j (ũ_j/d_j)ᵀ`, or a block's `Ũ Wᵀ`): the upper triangle two rows of a column at
/// a time, each entry losing the terms in order, then the lower triangle from it, through a
/// local copy (so that later pair loads of `P` read what pair stores wrote).
#[inline(always)]
fn downdate<const NX: usize, const T: usize>(
    p: &mut [[f64; NX]; NX],
    left: &[[f64; 8]; T],
    right: &[[f64; 8]; T],
) {
    let mut lower = [[0.0; NX]; NX];
    for c in 0..NX {
        let rc: [F2; T] = std::array::from_fn(|t| F2::splat(right[t][c]));
        let col = &mut p[c];
        let mut rr = 0;
        while rr < c {
            let mut v = F2::load(col, rr);
            for t in 0..T {
                v = v - F2::load(&left[t], rr) * rc[t];
            }
            v.store(col, rr);
            lower[c][rr] = v.0[0];
            lower[c][rr + 1] = v.0[1];
            rr += 2;
        }
        if rr == c {
            let mut v = col[rr];
            for t in 0..T {
                v -= left[t][rr] * right[t][c];
            }
            col[rr] = v;
        }
    }
    for c in 0..NX {
        for rr in (c + 1)..NX {
            p[c][rr] = lower[rr][c];
        }
    }
}

/// Runs `$body` with `$j = 0, 1, 2, 3` (literals) for those below `$m` (a constant): the row
/// loops of [`JointEkf::update_pattern`] unrolled, so that each row's bias column is a
/// compile-time constant.
macro_rules! unroll_rows {
    ($m:expr, $j:ident, $body:block) => {
        {
            let $j: usize = 0;
            if $j < $m $body
        }
        {
            let $j: usize = 1;
            if $j < $m $body
        }
        {
            let $j: usize = 2;
            if $j < $m $body
        }
        {
            let $j: usize = 3;
            if $j < $m $body
        }
    };
}

/// What link i−1 hands on to joint i's filter (everything in frame i−1), and nothing else:
/// the decentralised scheme of the paper (Sec. III-B).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkMessage {
    /// `ω_{i−1}` \[rad/s\].
    pub omega: Vector3<f64>,
    /// `ω̇_{i−1}` \[rad/s²\].
    pub omega_dot: Vector3<f64>,
    /// `^{i−1}a_v`: specific force at the origin of joint i \[m/s²\] (eq. 4).
    pub a_v: Vector3<f64>,
    /// Per-axis variance of `a_v` \[(m/s²)²\].
    pub a_v_variance: f64,
    /// Per-axis variance of `ω_{i−1}` \[(rad/s)²\].
    pub omega_variance: f64,
    /// Per-axis variance of `ω̇_{i−1}` \[(rad/s²)²\].
    pub omega_dot_variance: f64,
}

impl LinkMessage {
    /// The fixed base: `ω_0 = ω̇_0 = 0`, `^0a_v = −g_w`, all exact.
    #[must_use]
    pub fn base(gravity: &Vector3<f64>) -> Self {
        Self {
            omega: Vector3::zeros(),
            omega_dot: Vector3::zeros(),
            a_v: -gravity,
            a_v_variance: 0.0,
            omega_variance: 0.0,
            omega_dot_variance: 0.0,
        }
    }
}

/// The fixed rotation `R₀` of a joint frame in its parent's: `^{i−1}R_i(q_i) = R₀ Rz(q_i + θ₀)`
/// (design note §2: `kinematics::JointFrame::fixed_rotation`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FixedRotation {
    /// `Rx(α_{i−1})` of a modified-DH joint, given by `α_{i−1}` \[rad\]: applied in structured
    /// form (two products per row), as the DH presets always were.
    Rx(f64),
    /// Any rotation (a joint placed by a URDF `<origin>` and turned so that its axis is z).
    General(Rotation3<f64>),
}

/// Constant geometry of one link as the filter uses it (precomputed from the joint's fixed
/// rotation and offset, the next joint's origin and the sensor pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkGeometry {
    /// `(sin α, cos α)` of `R₀ = Rx(α)` (`(0, 1)` with a `general` rotation).
    alpha_sin_cos: (f64, f64),
    /// `R₀` of `^{i−1}R_i = R₀ Rz(q_i + θ₀)` when it is not an `Rx(α)`.
    general: Option<Matrix3<f64>>,
    /// `θ₀` of `θ_i = q_i + θ₀`.
    theta_offset: f64,
    /// `^iX_S`: sensor point in frame i (eq. 7).
    x_s: Vector3<f64>,
    /// `^S R_i = (^iR_S)ᵀ`.
    r_s_i: Matrix3<f64>,
    /// `^iR_S`.
    r_i_s: Matrix3<f64>,
    /// `^iX_v = ^i p_{i+1}`: origin of the next joint in frame i (zero for the last link).
    x_v: Vector3<f64>,
    /// `^S R_i (z × ^iX_S)`: the (constant) derivative of the model reading by `q̈`.
    r_z_x: Vector3<f64>,
}

impl LinkGeometry {
    /// Geometry of link i from its joint frame's fixed rotation `R₀` and offset `θ₀`
    /// (`^{i−1}R_i = R₀ Rz(q_i + θ₀)`), the origin `^iX_v = ^ip_{i+1}` of the next joint in
    /// frame i (zero for the last link) and the accelerometer pose on the link.
    ///
    /// For a `kinematics::JointFrame` (design note §2): `Dh(j)` gives
    /// `FixedRotation::Rx(j.alpha)` and `j.theta_offset`, `Placement { rotation, .. }` gives
    /// `FixedRotation::General(rotation)` and 0; `next_origin` is the next frame's `origin()`.
    #[must_use]
    pub fn new(
        fixed_rotation: FixedRotation,
        theta_offset: f64,
        next_origin: Vector3<f64>,
        pose: &SensorPose,
    ) -> Self {
        let r_i_s = *pose.rotation().matrix();
        let (alpha_sin_cos, general) = match fixed_rotation {
            FixedRotation::Rx(alpha) => (alpha.sin_cos(), None),
            FixedRotation::General(r) => ((0.0, 1.0), Some(*r.matrix())),
        };
        Self {
            alpha_sin_cos,
            general,
            theta_offset,
            x_s: pose.position(),
            r_s_i: r_i_s.transpose(),
            r_i_s,
            x_v: next_origin,
            r_z_x: r_i_s.transpose() * z_cross(&pose.position()),
        }
    }

    /// Geometry of link i from its modified-DH joint, the next joint (`None` for the last
    /// link) and the accelerometer pose on the link.
    #[must_use]
    pub fn from_dh(joint: &DhJoint, next: Option<&DhJoint>, pose: &SensorPose) -> Self {
        Self::new(
            FixedRotation::Rx(joint.alpha),
            joint.theta_offset,
            next.map_or_else(Vector3::zeros, DhJoint::origin),
            pose,
        )
    }

    /// Geometry of link i from its joint frame (DH or placement), the next joint's frame
    /// (`None` for the last link) and the accelerometer pose on the link: `Dh(j)` gives
    /// `FixedRotation::Rx(j.alpha)` and `j.theta_offset` (as [`Self::from_dh`]), a placement
    /// `FixedRotation::General(rotation)` and 0.
    #[must_use]
    pub fn from_joint(joint: &JointFrame, next: Option<&JointFrame>, pose: &SensorPose) -> Self {
        let fixed_rotation = match joint {
            JointFrame::Dh(j) => FixedRotation::Rx(j.alpha),
            JointFrame::Placement { rotation, .. } => FixedRotation::General(*rotation),
        };
        Self::new(
            fixed_rotation,
            joint.theta_offset(),
            next.map_or_else(Vector3::zeros, JointFrame::origin),
            pose,
        )
    }

    /// `^iX_S`.
    #[must_use]
    pub fn sensor_position(&self) -> Vector3<f64> {
        self.x_s
    }

    /// `^iX_v`.
    #[must_use]
    pub fn next_joint_origin(&self) -> Vector3<f64> {
        self.x_v
    }

    /// Whether `R₀` is an `Rx(α)` (a DH joint).
    #[must_use]
    pub fn is_rx(&self) -> bool {
        self.general.is_none()
    }
}

/// Kinematic quantities of link i (all in frame i).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct LinkKinematics {
    /// `ω_i` \[rad/s\] (3b).
    pub omega: Vector3<f64>,
    /// `ω̇_i` \[rad/s²\] (3c).
    pub omega_dot: Vector3<f64>,
    /// `^i a_l`: specific force at the origin of frame i \[m/s²\].
    pub a_joint: Vector3<f64>,
    /// `^S a`: model accelerometer reading without bias, sensor axes \[m/s²\] (3), (8).
    pub accel: Vector3<f64>,
}

/// The incoming message with `R₀ᵀ` applied (`Rx(α_{i−1})ᵀ` for a DH joint): the part of
/// `^iR_{i−1} v` that does not depend on `q_i` (what is left is `Rz(θ_i)ᵀ`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Upstream {
    /// `R₀ᵀ ω_{i−1}`.
    omega: Vector3<f64>,
    /// `R₀ᵀ ω̇_{i−1}`.
    omega_dot: Vector3<f64>,
    /// `R₀ᵀ ^{i−1}a_v`.
    a_v: Vector3<f64>,
}

impl Upstream {
    /// Apply `R₀ᵀ` of link `geom` to the message.
    #[must_use]
    #[inline]
    pub fn new(geom: &LinkGeometry, msg: &LinkMessage) -> Self {
        match &geom.general {
            None => Self::rx(geom, msg),
            Some(r) => Self {
                omega: r.tr_mul(&msg.omega),
                omega_dot: r.tr_mul(&msg.omega_dot),
                a_v: r.tr_mul(&msg.a_v),
            },
        }
    }

    /// [`Self::new`] for a link whose `R₀` is an `Rx(α)` ([`LinkGeometry::is_rx`]), in
    /// structured form.
    #[inline(always)]
    fn rx(geom: &LinkGeometry, msg: &LinkMessage) -> Self {
        Self {
            omega: rx_t(geom.alpha_sin_cos, &msg.omega),
            omega_dot: rx_t(geom.alpha_sin_cos, &msg.omega_dot),
            a_v: rx_t(geom.alpha_sin_cos, &msg.a_v),
        }
    }
}

/// `Rx(α)ᵀ u` given `(sin α, cos α)`.
#[inline]
fn rx_t((s, c): (f64, f64), u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(u.x, c * u.y + s * u.z, -s * u.y + c * u.z)
}

/// `Rz(θ)ᵀ u` given `(sin θ, cos θ)`.
#[inline]
fn rz_t((s, c): (f64, f64), u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * u.x + s * u.y, -s * u.x + c * u.y, u.z)
}

/// `(sin θ, cos θ)` from a cached anchor angle: within 0.05 rad of the anchor by angle
/// addition ([`sin_cos_by_angle_addition`] of degree 8), otherwise by `sin_cos` (which moves
/// the anchor). The joint angles move by `h q̇` per step, so most evaluations skip `sin_cos`
/// (at 1 kHz and 2 rad/s, one in 25).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AngleCache {
    theta: f64,
    sin: f64,
    cos: f64,
}

impl Default for AngleCache {
    fn default() -> Self {
        Self {
            theta: 0.0,
            sin: 0.0,
            cos: 1.0,
        }
    }
}

impl AngleCache {
    /// Degree of the series: steps up to [`Self::MAX_STEP`].
    const DEGREE: usize = 8;
    /// 0.05 rad.
    const MAX_STEP: f64 = angle_addition_max_step(Self::DEGREE);

    /// `(sin θ, cos θ)`.
    #[inline]
    pub fn sin_cos(&mut self, theta: f64) -> (f64, f64) {
        let d = theta - self.theta;
        if d.abs() < Self::MAX_STEP {
            sin_cos_by_angle_addition::<{ Self::DEGREE }>((self.sin, self.cos), d)
        } else {
            let (s, c) = theta.sin_cos();
            if s.is_finite() {
                *self = Self {
                    theta,
                    sin: s,
                    cos: c,
                };
            }
            (s, c)
        }
    }
}

/// Degree of the series that moves `(sin θ, cos θ)` by a measurement update's correction
/// `Δ` ([`sin_cos_by_angle_addition`]): `|Δ| < 10⁻⁴`; a larger correction goes through the
/// [`AngleCache`].
const CORRECTION_DEGREE: usize = 3;
/// `10⁻⁴` rad.
const CORRECTION_MAX_STEP: f64 = angle_addition_max_step(CORRECTION_DEGREE);

/// `a × b` for `a` with a zero z entry (the products with it are skipped).
#[inline(always)]
fn cross_planar(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(a.y * b.z, -(a.x * b.z), a.x * b.y - a.y * b.x)
}

/// `z × v = [−v_y, v_x, 0]`.
#[inline(always)]
fn z_cross(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(-v.y, v.x, 0.0)
}

/// `v × z = [v_y, −v_x, 0]`.
#[inline(always)]
fn cross_z(v: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(v.y, -v.x, 0.0)
}

/// The shared part of [`link_kinematics_at`] and [`link_kinematics_jacobian_at`]:
/// `(w, ω̇ − …, a_l, ω, ω̇)` with `w = Rz(θ)ᵀ Rx(α)ᵀ ω_{i−1}`.
#[inline(always)]
fn link_motion(up: &Upstream, sc: (f64, f64), qd: f64, qdd: f64) -> [Vector3<f64>; 5] {
    let w = rz_t(sc, &up.omega);
    let wd = rz_t(sc, &up.omega_dot);
    let a_l = rz_t(sc, &up.a_v);
    // (3b) ω = w + q̇ z; (3c) ω̇ = ẇ + (w × z) q̇ + q̈ z.
    let omega = Vector3::new(w.x, w.y, w.z + qd);
    let omega_dot = Vector3::new(wd.x + w.y * qd, wd.y - w.x * qd, wd.z + qdd);
    [w, wd, a_l, omega, omega_dot]
}

/// Link i's kinematics and model reading (eqs. 3, 3b, 3c, 8 without the bias) from the
/// upstream part and `(sin θ_i, cos θ_i)`.
#[must_use]
#[inline]
pub fn link_kinematics_at(
    geom: &LinkGeometry,
    up: &Upstream,
    sc: (f64, f64),
    qd: f64,
    qdd: f64,
) -> LinkKinematics {
    let [_, _, a_l, omega, omega_dot] = link_motion(up, sc, qd, qdd);
    let x = &geom.x_s;
    let a_s = a_l + omega_dot.cross(x) + omega.cross(&omega.cross(x)); // (3)
    LinkKinematics {
        omega,
        omega_dot,
        a_joint: a_l,
        accel: geom.r_s_i * a_s,
    }
}

/// As [`link_kinematics_at`], plus the analytic Jacobian of the model reading with respect to
/// `(q, q̇, q̈)` (columns, sensor axes). W.r.t. `q⃛` it is zero, w.r.t. `b` it is `I₃`.
#[must_use]
#[inline(always)]
pub fn link_kinematics_jacobian_at(
    geom: &LinkGeometry,
    up: &Upstream,
    sc: (f64, f64),
    qd: f64,
    qdd: f64,
) -> (LinkKinematics, Matrix3<f64>) {
    let [w, wd, a_l, omega, omega_dot] = link_motion(up, sc, qd, qdd);
    let x = &geom.x_s;
    let omega_x_x = omega.cross(x);
    let a_s = a_l + omega_dot.cross(x) + omega.cross(&omega_x_x); // (3)

    // ∂/∂q: every upstream vector is rotated by Rz(θ)ᵀ, ∂(Rzᵀ u)/∂θ = (Rzᵀ u) × z.
    let dw = cross_z(&w);
    let dwd = cross_z(&wd);
    let dal = cross_z(&a_l);
    let dw_z = cross_z(&dw);
    let domega_dot_q = Vector3::new(dwd.x + dw_z.x * qd, dwd.y + dw_z.y * qd, 0.0);
    let da_q = dal
        + cross_planar(&domega_dot_q, x)
        + cross_planar(&dw, &omega_x_x)
        + omega.cross(&cross_planar(&dw, x));
    // ∂/∂q̇: ∂ω = z, ∂ω̇ = w × z.
    let z_x = z_cross(x);
    let da_qd = cross_planar(&cross_z(&w), x) + z_cross(&omega_x_x) + omega.cross(&z_x);
    // ∂/∂q̈: ∂ω̇ = z.
    let r = &geom.r_s_i;
    let jac = Matrix3::from_columns(&[r * da_q, r * da_qd, geom.r_z_x]);
    (
        LinkKinematics {
            omega,
            omega_dot,
            a_joint: a_l,
            accel: r * a_s,
        },
        jac,
    )
}

/// Evaluate link i's kinematics and accelerometer model (eqs. 3, 3b, 3c, 8 without the bias).
#[must_use]
pub fn link_kinematics(
    geom: &LinkGeometry,
    msg: &LinkMessage,
    q: f64,
    qd: f64,
    qdd: f64,
) -> LinkKinematics {
    let sc = (q + geom.theta_offset).sin_cos();
    link_kinematics_at(geom, &Upstream::new(geom, msg), sc, qd, qdd)
}

/// Link kinematics plus the analytic Jacobian of the accelerometer model with respect to
/// `(q, q̇, q̈)` (columns, sensor axes). The Jacobian w.r.t. `q⃛` is zero and w.r.t. `b` is `I₃`.
#[must_use]
pub fn link_kinematics_jacobian(
    geom: &LinkGeometry,
    msg: &LinkMessage,
    q: f64,
    qd: f64,
    qdd: f64,
) -> (LinkKinematics, Matrix3<f64>) {
    let sc = (q + geom.theta_offset).sin_cos();
    link_kinematics_jacobian_at(geom, &Upstream::new(geom, msg), sc, qd, qdd)
}

/// The message link i hands on to joint i+1 (eq. 4).
///
/// With `accel_meas_minus_bias = Some(y_acc − b̂)` the virtual sensor is built from the measured
/// accelerometer; with `None` (sensor invalid this step) from the model reading
/// `kin.accel`, i.e. pure kinematic propagation from `^i a_l`.
/// `var_*` are the per-axis variances for the noise bookkeeping (see module doc).
#[must_use]
pub fn virtual_sensor(
    geom: &LinkGeometry,
    kin: &LinkKinematics,
    accel_meas_minus_bias: Option<&Vector3<f64>>,
    var: VirtualSensorVariance,
) -> LinkMessage {
    let a_s = accel_meas_minus_bias.map_or(kin.accel, |m| *m);
    virtual_sensor_from(
        geom,
        &kin.omega,
        &kin.omega_dot,
        &a_s,
        accel_meas_minus_bias.is_some(),
        var,
    )
}

/// [`virtual_sensor`] from `ω_i`, `ω̇_i` and the sensor-axes specific force `a_s` (measured
/// minus bias if `measured`, else the model reading).
#[inline(always)]
fn virtual_sensor_from(
    geom: &LinkGeometry,
    omega: &Vector3<f64>,
    omega_dot: &Vector3<f64>,
    a_s: &Vector3<f64>,
    measured: bool,
    var: VirtualSensorVariance,
) -> LinkMessage {
    let lever = geom.x_v - geom.x_s;
    let a_v = geom.r_i_s * a_s + omega_dot.cross(&lever) + omega.cross(&omega.cross(&lever)); // (4)
    let omega_sq = omega.norm_squared();
    let a_v_variance = if measured {
        var.sigma_a2
            + var.bias
            + lever.norm_squared() * (var.omega_dot + 4.0 * omega_sq * var.omega)
    } else {
        // Model-based: the upstream a_v error plus this link's kinematic errors over the
        // full lever to the next joint (the model reading was not measured).
        let l2 = geom.x_v.norm_squared();
        var.upstream_a_v + l2 * (var.omega_dot + 4.0 * omega_sq * var.omega)
    };
    LinkMessage {
        omega: *omega,
        omega_dot: *omega_dot,
        a_v,
        a_v_variance,
        omega_variance: var.omega,
        omega_dot_variance: var.omega_dot,
    }
}

/// Per-axis variances used to build an outgoing [`LinkMessage`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VirtualSensorVariance {
    /// Accelerometer white-noise variance `σ_a²`.
    pub sigma_a2: f64,
    /// Mean variance of the bias estimate (0 without bias states).
    pub bias: f64,
    /// Variance of `ω_i`.
    pub omega: f64,
    /// Variance of `ω̇_i`.
    pub omega_dot: f64,
    /// Variance of the incoming `a_v` (used when the sensor is invalid).
    pub upstream_a_v: f64,
}

/// Accelerometer readings and the biases to remove from them, link 1..n (sensor axes).
pub type AccelReadings<'a> = (&'a [Vector3<f64>], &'a [Vector3<f64>]);

/// Noise-free propagation of the chain (no filtering): given joint positions, velocities and
/// accelerations and, optionally, accelerometer readings (with their biases), compute each
/// link's [`LinkKinematics`] and the outgoing [`LinkMessage`]s exactly as the EKF does, for
/// the `n = geometry.len()` links.
///
/// With `accel = None` the virtual sensors are model-based. Used by the tests to compare with
/// `kinematics::forward_kinematics` + `specific_force`.
///
/// # Panics
/// If `q`, `qd`, `qdd` or the readings have fewer than n entries.
#[must_use]
pub fn propagate_chain(
    geometry: &[LinkGeometry],
    gravity: &Vector3<f64>,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    accel: Option<AccelReadings<'_>>,
) -> (Vec<LinkKinematics>, Vec<LinkMessage>) {
    let n = geometry.len();
    let mut kin = vec![LinkKinematics::default(); n];
    let mut out = vec![LinkMessage::base(gravity); n];
    let mut msg = LinkMessage::base(gravity);
    for i in 0..n {
        kin[i] = link_kinematics(&geometry[i], &msg, q[i], qd[i], qdd[i]);
        let meas = accel.map(|(y, b)| y[i] - b[i]);
        out[i] = virtual_sensor(
            &geometry[i],
            &kin[i],
            meas.as_ref(),
            VirtualSensorVariance::default(),
        );
        msg = out[i];
    }
    (kin, out)
}

/// `(q, q̇, q̈)` at `t − δ`: `F(−δ)` (`fb[c][r] = F(−δ)(r, c)`, unit diagonal) applied to the
/// kinematic block of `x`.
#[inline]
fn delayed<const NX: usize>(fb: &[[f64; 4]; 4], x: &SVector<f64, NX>) -> [f64; 3] {
    std::array::from_fn(|r| {
        let mut acc = x[r];
        for c in (r + 1)..4 {
            acc += fb[c][r] * x[c];
        }
        acc
    })
}

/// One joint's EKF: `NX = 4` (no bias states) or `NX = 7` (random-walk bias states).
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct JointEkf<const NX: usize> {
    /// State `[q, q̇, q̈, q⃛, (b)]`.
    pub x: SVector<f64, NX>,
    /// Covariance `P`.
    pub p: SMatrix<f64, NX, NX>,
    /// `F(h)`, `Q(h, S)` of the constant-jerk part, cached by `h`.
    model: DiscreteModel<4>,
    /// Bias random-walk density `S_b` \[(m/s²)²/s\].
    bias_density: f64,
    /// Random-walk density of the gyro-bias state (state 7, `NX = 8`) \[(rad/s)²/s\].
    #[serde(default)]
    gyro_bias_density: f64,
}

impl<const NX: usize> JointEkf<NX> {
    /// A filter with snap density `snap_density`, bias random-walk density `bias_density` and
    /// the initial state and covariance.
    #[must_use]
    pub fn new(
        snap_density: f64,
        bias_density: f64,
        x0: SVector<f64, NX>,
        p0: SMatrix<f64, NX, NX>,
    ) -> Self {
        Self {
            x: x0,
            p: p0,
            model: DiscreteModel::new(snap_density),
            bias_density,
            gyro_bias_density: 0.0,
        }
    }

    /// The random-walk density of the gyro-bias state (`NX = 8`: state 7).
    pub fn set_gyro_bias_density(&mut self, density: f64) {
        self.gyro_bias_density = density;
    }

    /// Time update over `h`: constant jerk on the first four states (exact `F`, `Q`), random
    /// walk on the bias. Exploits `F = blockdiag(F₄, I)` with `F₄` upper triangular with a unit
    /// diagonal (its ones are not multiplied): `P_kk ← F₄ P_kk F₄ᵀ + Q` on the upper triangle,
    /// `P_kb ← F₄ P_kb`, `P_bb ← P_bb + S_b h I`.
    pub fn predict(&mut self, h: f64) {
        let (f, q) = self.model.matrices(h);
        let (f, q) = (f.data.0, q.data.0);
        self.predict_with(&f, &q, h);
    }

    /// [`Self::predict`] with `F(h)`, `Q(h, S)` of the constant-jerk part given (column-major
    /// arrays, `f[c][r] = F(r, c)`; the chain computes them once for all its joints).
    #[inline(always)]
    pub fn predict_with(&mut self, f: &[[f64; 4]; 4], q: &[[f64; 4]; 4], h: f64) {
        // F₄ v: row r is v_r + Σ_{c > r} F(r, c) v_c.
        let apply = |v: &[f64]| -> [f64; 4] {
            std::array::from_fn(|r| {
                let mut acc = v[r];
                for c in (r + 1)..4 {
                    acc += f[c][r] * v[c];
                }
                acc
            })
        };
        let x = &mut self.x.data.0[0];
        let xk = apply(&x[..4]);
        x[..4].copy_from_slice(&xk);
        let p = &mut self.p.data.0; // p[c][r] = P(r, c), symmetric
        // G = F₄ P_kk column by column (g[c][r] = G(r, c)), then
        // (G F₄ᵀ)(r, c) = G(r, c) + Σ_{j > c} G(r, j) F(c, j) on the upper triangle.
        // Each entry is written to both triangles (no separate mirroring pass).
        let g: [[f64; 4]; 4] = std::array::from_fn(|c| apply(&p[c][..4]));
        for c in 0..4 {
            for r in 0..=c {
                let mut acc = q[c][r] + g[c][r];
                for j in (c + 1)..4 {
                    acc += g[j][r] * f[j][c];
                }
                p[c][r] = acc;
                p[r][c] = acc;
            }
        }
        for c in 4..NX {
            let col = apply(&p[c][..4]);
            for r in 0..4 {
                p[c][r] = col[r];
                p[r][c] = col[r];
            }
        }
        let qb = self.bias_density * h;
        for k in 4..NX.min(7) {
            p[k][k] += qb;
        }
        if NX == 8 {
            p[7][7] += self.gyro_bias_density * h;
        }
    }

    /// [`Self::update_pattern`]'s sequential scalar updates for any rows (in chunks of
    /// [`MAX_ROWS`], each linearised at the state before the update): the test oracle of the
    /// chain's fixed patterns (cargo feature `reference`; the chain itself uses
    /// `update_pattern`). A row whose innovation variance is not positive and finite stops the
    /// update there (the rows before it are valid updates on their own) and is reported as an
    /// error.
    #[cfg(feature = "reference")]
    pub fn update_rows(&mut self, rows: &[MeasRow]) -> Result<UpdateOutcome, UpdateError> {
        let x0 = self.x.data.0[0];
        // The chain's row patterns (encoder and/or the three accelerometer rows with their bias
        // states) get their bias columns as constants.
        let axes = |rows: &[MeasRow]| -> [Option<usize>; 4] {
            std::array::from_fn(|j| rows.get(j).and_then(|r| r.bias_axis))
        };
        let acc = |a: usize| (4 + a < NX).then_some(4 + a);
        let nis = match (rows, axes(rows)) {
            ([e, a0, a1, a2], [None, Some(0), Some(1), Some(2)]) => self.update_chunk(
                &[*e, *a0, *a1, *a2],
                [None, acc(0), acc(1), acc(2)],
                &x0,
                false,
            ),
            ([a0, a1, a2], [Some(0), Some(1), Some(2), None]) => {
                self.update_chunk(&[*a0, *a1, *a2], [acc(0), acc(1), acc(2)], &x0, false)
            }
            ([e], [None, None, None, None]) => self.update_chunk(&[*e], [None], &x0, false),
            _ => {
                let mut nis = 0.0;
                for (n, chunk) in rows.chunks(MAX_ROWS).enumerate() {
                    let moved = n > 0;
                    let b = |r: &MeasRow| r.bias_axis.map(|a| 4 + a).filter(|&i| i < NX);
                    nis += match *chunk {
                        [a] => self.update_chunk(&[a], [b(&a)], &x0, moved),
                        [a, c] => self.update_chunk(&[a, c], [b(&a), b(&c)], &x0, moved),
                        [a, c, d] => {
                            self.update_chunk(&[a, c, d], [b(&a), b(&c), b(&d)], &x0, moved)
                        }
                        [a, c, d, e] => self.update_chunk(
                            &[a, c, d, e],
                            [b(&a), b(&c), b(&d), b(&e)],
                            &x0,
                            moved,
                        ),
                        _ => Ok(0.0),
                    }?;
                }
                Ok(nis)
            }
        }?;
        if !nis.is_finite() {
            return Err(UpdateError::NonFinite);
        }
        Ok(UpdateOutcome {
            nis,
            dof: rows.len(),
        })
    }

    /// Sequential scalar updates (diagonal `R`) for the chain's fixed row patterns, linearised
    /// at the current (predicted) state: exactly the batch EKF update, in place.
    /// `E ∈ {0, 1}` encoder-like rows without a bias column first, then `M − E` accelerometer
    /// rows, row `j` on axis `j − E` with the bias state `4 + j − E` (if `NX = 7`). `kin[j]`:
    /// the row's coefficients of `(q, q̇, q̈, q⃛)`, `nu[j]` its innovation, `r[j]` its variance;
    /// every row's sparsity is a compile-time constant.
    ///
    /// With `u_j = P₀ h_j` and `S = H P₀ Hᵀ + R = L D Lᵀ` (computed row by row from the scalars
    /// `h_j·u_m`), row j's vector is `ũ_j = u_j − Σ_{l<j} ũ_l (h_j·ũ_l)/d_l`, its re-linearised
    /// innovation `ν̃_j = ν_j − Σ_{l<j} (h_j·ũ_l) ν̃_l / d_l`, and the update
    /// `x ← x + Σ_j ũ_j ν̃_j/d_j`, `P ← P − Σ_j ũ_j ũ_jᵀ/d_j` — the scalar updates one after
    /// the other (each a rank-one downdate, equal to the Joseph form for the optimal gain),
    /// with `NIS = Σ_j ν̃_j²/d_j` the batch NIS. Only the upper triangle of `P` is computed;
    /// it is then mirrored, so `P` stays exactly symmetric. Three accelerometer rows (after the
    /// encoder row, if any) go as one block (`block_update`: the same update in closed form).
    #[inline(never)]
    pub fn update_pattern<const E: usize, const M: usize>(
        &mut self,
        kin: &[[f64; 4]; M],
        nu: &[f64; M],
        r: &[f64; M],
    ) -> Result<UpdateOutcome, UpdateError> {
        self.update_pattern_parts::<E, M>(kin, nu, r)
            .map(|(o, _)| o)
    }

    /// [`Self::update_pattern`], also returning the NIS part of the rows after the first `E`
    /// (the accelerometer's, conditioned on the encoder row: what fault detection watches).
    #[inline(never)]
    pub fn update_pattern_parts<const E: usize, const M: usize>(
        &mut self,
        kin: &[[f64; 4]; M],
        nu: &[f64; M],
        r: &[f64; M],
    ) -> Result<(UpdateOutcome, f64), UpdateError> {
        self.update_pattern_at::<E, M, 4>(kin, nu, r)
    }

    /// [`Self::update_pattern_parts`] with the rows after the first `E` on the bias states
    /// `B, B + 1, …` (if the state has them): `B = 4` the accelerometer's, `B = 7` the gyro's
    /// (`NX = 8`).
    #[inline(always)]
    pub fn update_pattern_at<const E: usize, const M: usize, const B: usize>(
        &mut self,
        kin: &[[f64; 4]; M],
        nu: &[f64; M],
        r: &[f64; M],
    ) -> Result<(UpdateOutcome, f64), UpdateError> {
        const { assert!(M <= MAX_ROWS && E <= M) };
        let bias_col = |j: usize| (j >= E && NX > B).then(|| (B + j - E).min(NX - 1));
        let (us, a) = self.project(kin, bias_col);
        if M == E + 3 {
            let (p, x) = (&mut self.p.data.0, &mut self.x.data.0[0]);
            if let Some((nis, nis_a)) = block_update::<NX, E, M>(p, x, &us, &a, nu, r) {
                return if nis.is_finite() {
                    Ok((UpdateOutcome { nis, dof: M }, nis_a))
                } else {
                    Err(UpdateError::NonFinite)
                };
            }
        }
        let (nis, nis_tail) = self.sequential_rows(kin, nu, r, bias_col, us, a, None, E)?;
        if !nis.is_finite() {
            return Err(UpdateError::NonFinite);
        }
        Ok((UpdateOutcome { nis, dof: M }, nis_tail))
    }

    /// The NIS `νᵀS⁻¹ν` of rows laid out as in [`Self::update_pattern`] (`E` rows without a
    /// bias column, then rows on the bias axes) at the current state and covariance, without
    /// updating anything; `None` unless `S` is positive definite and the NIS finite (fault
    /// detection of a sensor that is not used).
    #[must_use]
    pub fn innovation_nis<const E: usize, const M: usize, const B: usize>(
        &self,
        kin: &[[f64; 4]; M],
        nu: &[f64; M],
        r: &[f64; M],
    ) -> Option<f64> {
        const { assert!(M <= MAX_ROWS && E <= M) };
        let bias_col = |j: usize| (j >= E && NX > B).then(|| (B + j - E).min(NX - 1));
        let (_, mut a) = self.project(kin, bias_col);
        let mut nu = *nu;
        let mut inv_d = [0.0; M];
        let mut nis = 0.0;
        for j in 0..M {
            for l in 0..j {
                let mut v = a[j][l];
                for k in 0..l {
                    v -= a[j][k] * a[l][k] * inv_d[k];
                }
                a[j][l] = v;
            }
            let mut dj = a[j][j] + r[j];
            for l in 0..j {
                dj -= a[j][l] * a[j][l] * inv_d[l];
                nu[j] -= a[j][l] * inv_d[l] * nu[l];
            }
            if !(dj > 0.0 && dj.is_finite()) {
                return None;
            }
            inv_d[j] = 1.0 / dj;
            nis += nu[j] * nu[j] * inv_d[j];
        }
        nis.is_finite().then_some(nis)
    }

    /// The rows' projections `us[j] = P h_j` (rows padded to 8 entries: every pair of a row
    /// starts 16-byte aligned, so that pair loads read exactly what pair stores wrote) and
    /// `a[j][m] = h_j·u_m` (`m ≤ j`), for rows `h_j = [kin_j, 0…] + e_{bias_col(j)}`.
    #[inline(always)]
    fn project<const M: usize>(
        &self,
        kin: &[[f64; 4]; M],
        bias_col: impl Fn(usize) -> Option<usize> + Copy,
    ) -> ([[f64; 8]; M], [[f64; M]; M]) {
        const { assert!(NX <= 8) };
        let p = &self.p.data.0; // p[c][r] = P(r, c), symmetric
        // Two states at a time, every row from the same loaded pairs of P's first four columns.
        let mut us = [[0.0; 8]; M];
        let ks: [[F2; 4]; M] = std::array::from_fn(|j| kin[j].map(F2::splat));
        pairwise::<NX>(|i| {
            let cols = [
                F2::load(&p[0], i),
                F2::load(&p[1], i),
                F2::load(&p[2], i),
                F2::load(&p[3], i),
            ];
            unroll_rows!(M, j, {
                let k = &ks[j];
                let v = cols[0] * k[0] + cols[1] * k[1] + cols[2] * k[2] + cols[3] * k[3];
                match bias_col(j) {
                    Some(b) => (v + F2::load(&p[b], i)).store(&mut us[j], i),
                    None => v.store(&mut us[j], i),
                }
            });
        });
        if NX % 2 == 1 {
            let i = NX - 1;
            let cols = [p[0][i], p[1][i], p[2][i], p[3][i]];
            unroll_rows!(M, j, {
                let k = &kin[j];
                let v = cols[0] * k[0] + cols[1] * k[1] + cols[2] * k[2] + cols[3] * k[3];
                us[j][i] = match bias_col(j) {
                    Some(b) => v + p[b][i],
                    None => v,
                };
            });
        }
        let mut a = [[0.0; M]; M];
        unroll_rows!(M, j, {
            for m in 0..=j {
                a[j][m] = dot_row(&kin[j], bias_col(j), &us[m]);
            }
        });
        (us, a)
    }

    /// The rows one after the other from their projections ([`Self::project`]): the LDLᵀ
    /// recursion of `S` on the scalars `a`, then `ũ_j`, `x ← x + Σ_j ũ_j ν̃_j/d_j` and
    /// `P ← P − Σ_j ũ_j ũ_jᵀ/d_j` (see [`Self::update_pattern`]). `x0`: the linearisation point, if
    /// the state may already have moved from it (earlier rows of the same update): the
    /// innovations are then re-linearised. Returns `Σ ν̃_j²/d_j`; a row whose `d_j` is not
    /// positive and finite stops the update there (the rows before it are applied).
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn sequential_rows<const M: usize>(
        &mut self,
        kin: &[[f64; 4]; M],
        nu: &[f64; M],
        r: &[f64; M],
        bias_col: impl Fn(usize) -> Option<usize> + Copy,
        mut us: [[f64; 8]; M],
        mut a: [[f64; M]; M],
        x0: Option<&[f64; NX]>,
        tail_from: usize,
    ) -> Result<(f64, f64), UpdateError> {
        let p = &mut self.p.data.0; // p[c][r] = P(r, c), symmetric
        let x = &mut self.x.data.0[0];
        let mut nu = *nu;
        if let Some(x0) = x0 {
            let mut dx = [0.0; 8];
            for i in 0..NX {
                dx[i] = x[i] - x0[i];
            }
            for j in 0..M {
                nu[j] -= dot_row(&kin[j], bias_col(j), &dx);
            }
        }
        let mut d = [0.0; M];
        let mut inv_d = [0.0; M];
        let mut nis_terms = [0.0; M];
        for j in 0..M {
            for l in 0..j {
                let mut v = a[j][l];
                for k in 0..l {
                    v -= a[j][k] * a[l][k] * inv_d[k];
                }
                a[j][l] = v;
            }
            let mut dj = a[j][j] + r[j];
            for l in 0..j {
                dj -= a[j][l] * a[j][l] * inv_d[l];
                nu[j] -= a[j][l] * inv_d[l] * nu[l];
            }
            d[j] = dj;
            inv_d[j] = 1.0 / dj;
            nis_terms[j] = nu[j] * nu[j] * inv_d[j];
        }
        // Every d_j positive and finite (checked at once: the smallest positive and the sum
        // finite; an overflowing sum takes the row-by-row scan), else the rows stop at the
        // first one that is not (the rows before it depend only on each other).
        let lowest = d.iter().fold(f64::INFINITY, |m, &v| m.min(v));
        let sum: f64 = d.iter().sum();
        let applied = if lowest > 0.0 && sum < f64::INFINITY {
            M
        } else {
            d.iter()
                .position(|&v| !(v > 0.0 && v.is_finite()))
                .unwrap_or(M)
        };
        let nis: f64 = if applied == M {
            nis_terms.iter().sum()
        } else {
            nis_terms.iter().take(applied).sum()
        };
        let tail: f64 = nis_terms
            .iter()
            .take(applied)
            .skip(tail_from.min(applied))
            .sum();
        // ũ_j = u_j − Σ_{l<j} ũ_l (h_j·ũ_l)/d_l; x ← x + Σ_j ũ_j (ν̃_j/d_j). Rows not applied
        // get ũ_j = 0 and 1/d_j = 0 (they change nothing below).
        unroll_rows!(M, j, {
            if j < applied {
                let (done, rest) = us.split_at_mut(j);
                let uj = &mut rest[0];
                for l in 0..j {
                    let cl = a[j][l] * inv_d[l];
                    let c2 = F2::splat(cl);
                    let ul = &done[l];
                    pairwise::<NX>(|i| (F2::load(uj, i) - F2::load(ul, i) * c2).store(uj, i));
                    if NX % 2 == 1 {
                        uj[NX - 1] -= ul[NX - 1] * cl;
                    }
                }
                let step = inv_d[j] * nu[j];
                let step2 = F2::splat(step);
                pairwise::<NX>(|i| (F2::load(x, i) + F2::load(uj, i) * step2).store(x, i));
                if NX % 2 == 1 {
                    x[NX - 1] += uj[NX - 1] * step;
                }
            } else {
                us[j] = [0.0; 8];
                inv_d[j] = 0.0;
            }
        });
        let scaled_rows: [[f64; 8]; M] = std::array::from_fn(|j| scaled(&us[j], inv_d[j]));
        downdate::<NX, M>(p, &us, &scaled_rows);
        if applied < M {
            return Err(UpdateError::SingularInnovation);
        }
        Ok((nis, tail))
    }

    /// Up to [`MAX_ROWS`] rows of [`Self::update_rows`] with their bias columns (`bias[j]`:
    /// the state index whose coefficient in row j is 1), linearised at `x0`; `moved`: the state
    /// may already differ from `x0` (an earlier chunk). Returns `Σ ν_j² / s_j`.
    #[cfg(feature = "reference")]
    #[inline(always)]
    fn update_chunk<const M: usize>(
        &mut self,
        rows: &[MeasRow; M],
        bias: [Option<usize>; M],
        x0: &[f64; NX],
        moved: bool,
    ) -> Result<f64, UpdateError> {
        let kin = rows.map(|row| row.kin);
        let nu = rows.map(|row| row.nu);
        let r = rows.map(|row| row.r);
        let bias_col = |j: usize| bias[j];
        let (us, a) = self.project(&kin, bias_col);
        self.sequential_rows(&kin, &nu, &r, bias_col, us, a, moved.then_some(x0), 0)
            .map(|(nis, _)| nis)
    }

    /// Measurement update with `M` rows (`H`, innovation, diagonal `R`), dense batch Joseph
    /// form ([`joseph_update`]): the reference the fast paths are tested against (cargo
    /// feature `reference`).
    #[cfg(feature = "reference")]
    pub fn update<const M: usize>(
        &mut self,
        h: &SMatrix<f64, M, NX>,
        innovation: &SVector<f64, M>,
        r_diag: &SVector<f64, M>,
    ) -> Result<UpdateOutcome, UpdateError> {
        joseph_update(&mut self.x, &mut self.p, h, innovation, r_diag)
    }
}

/// Two `f64` lanes: the update's loops over the state are written two states at a time so that
/// they compile to 2-wide vector arithmetic (each lane does exactly the scalar operations).
#[derive(Clone, Copy, Debug, Default)]
struct F2([f64; 2]);

impl F2 {
    #[inline(always)]
    fn splat(v: f64) -> Self {
        Self([v, v])
    }

    /// `a[i], a[i + 1]`.
    #[inline(always)]
    fn load(a: &[f64], i: usize) -> Self {
        Self([a[i], a[i + 1]])
    }

    #[inline(always)]
    fn store(self, a: &mut [f64], i: usize) {
        a[i] = self.0[0];
        a[i + 1] = self.0[1];
    }
}

impl std::ops::Add for F2 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self([self.0[0] + o.0[0], self.0[1] + o.0[1]])
    }
}

impl std::ops::Sub for F2 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self([self.0[0] - o.0[0], self.0[1] - o.0[1]])
    }
}

impl std::ops::Mul for F2 {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self([self.0[0] * o.0[0], self.0[1] * o.0[1]])
    }
}

/// Calls `pair(i)` for `i = 0, 2, 4, …` below `N − 1`.
#[inline(always)]
fn pairwise<const N: usize>(mut pair: impl FnMut(usize)) {
    for q in 0..N / 2 {
        pair(2 * q);
    }
}

/// Rows [`JointEkf::update_pattern`] takes at most (`update_rows` takes longer slices in
/// chunks of this many).
pub const MAX_ROWS: usize = 4;

/// One scalar measurement row of a joint's EKF: `h = [kin, 0…] + e_{4 + bias_axis}`, with its
/// innovation `ν = y − h(x⁻)` and variance `r`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MeasRow {
    /// Coefficients of `(q, q̇, q̈, q⃛)`.
    pub kin: [f64; 4],
    /// Bias axis (0..3) whose state enters with coefficient 1, if any.
    pub bias_axis: Option<usize>,
    /// Innovation at the linearisation point.
    pub nu: f64,
    /// Measurement variance.
    pub r: f64,
}

/// Build the accelerometer rows of `H` for a state of dimension `NX`:
/// `[∂a/∂q, ∂a/∂q̇, ∂a/∂q̈, 0, I₃ (if NX = 7)]` (for the dense oracle [`JointEkf::update`];
/// cargo feature `reference`).
#[cfg(feature = "reference")]
#[must_use]
pub fn accel_rows<const NX: usize>(jac: &Matrix3<f64>) -> SMatrix<f64, 3, NX> {
    let mut h = SMatrix::<f64, 3, NX>::zeros();
    for r in 0..3 {
        for c in 0..3 {
            h[(r, c)] = jac[(r, c)];
        }
        if NX >= 7 {
            h[(r, 4 + r)] = 1.0;
        }
    }
    h
}

/// Build the encoder row of `H` (`[1, −τ, τ², −τ³, 0…]`) (for the dense oracle
/// [`JointEkf::update`]; cargo feature `reference`).
#[cfg(feature = "reference")]
#[must_use]
pub fn encoder_row_nx<const NX: usize>(row: &RowVector4<f64>) -> SMatrix<f64, 1, NX> {
    let mut h = SMatrix::<f64, 1, NX>::zeros();
    for c in 0..4 {
        h[(0, c)] = row[c];
    }
    h
}

/// What happened to one joint's filter in one step.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct JointReport {
    /// NIS of this step's update (0 without an update).
    pub nis: f64,
    /// Degrees of freedom of this step's update (0, 1, 3 or 4; one more with the gyro row).
    pub dof: u8,
    /// The update was rejected (singular `S` or non-finite result); the prediction was kept.
    pub rejected: bool,
    /// The virtual sensor handed on was model-based (this link's accelerometer was invalid).
    pub virtual_from_model: bool,
    /// The accelerometer's NIS this step (3 degrees of freedom; conditioned on the encoder row
    /// when both were used): from the update when it was used, from the state without it when
    /// it was only watched ([`SensorValidity::monitor_accel`]); `None` otherwise.
    pub acc_nis: Option<f64>,
    /// The accelerometer's model reading at the prediction, bias included (sensor axes).
    pub acc_model: Vector3<f64>,
    /// The gyro's NIS this step (as `acc_nis`; with gyros).
    pub gyro_nis: Option<f64>,
    /// The gyro's model reading at the prediction, bias included (with gyros).
    pub gyro_model: Vector3<f64>,
}

/// Validity of each sensor in one step (non-finite readings are skipped), joints 1..n.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SensorValidity {
    /// Encoder `i` finite.
    pub encoder: Vec<bool>,
    /// All three axes of accelerometer `i` finite (and the accelerometer in use).
    pub accel: Vec<bool>,
    /// Accelerometer `i` not used (`accel[i]` false) but finite and watched: its NIS is computed
    /// from the state without it (fault detection, waiting for it to recover).
    pub monitor_accel: Vec<bool>,
    /// Gyro `i` finite and in use (only with gyros).
    pub gyro: Vec<bool>,
    /// Gyro `i` not used but finite and watched (as `monitor_accel`).
    pub monitor_gyro: Vec<bool>,
}

impl SensorValidity {
    /// Every sensor of `n` joints valid (and none only watched).
    #[must_use]
    pub fn all_valid(n: usize) -> Self {
        Self {
            encoder: vec![true; n],
            accel: vec![true; n],
            monitor_accel: vec![false; n],
            gyro: vec![true; n],
            monitor_gyro: vec![false; n],
        }
    }
}

/// The gyro part of an [`EkfChain`] (issue 15; [`EkfChain::enable_gyro`]).
#[derive(Debug, Clone, PartialEq)]
pub struct GyroParams {
    /// Gyro noise standard deviation per axis \[rad/s\].
    pub sigma_g: f64,
    /// Delay `δ_g` of the gyro readings \[s\].
    pub delay: f64,
    /// Random-walk density of the gyro-bias estimates \[(rad/s)²/s\].
    pub bias_density: f64,
    /// Initial gyro biases, sensor 1..n (sensor axes \[rad/s\]).
    pub nominal_bias: Vec<Vector3<f64>>,
    /// Initial standard deviation of each bias axis \[rad/s\].
    pub bias_std: f64,
}

/// The chain's gyro state (sized at [`EkfChain::enable_gyro`]). The gyro bias is kept in
/// frame i: its z component (along joint i's axis, the one confounded with `q̇_i`) is the
/// joint filter's state 7 (`NX = 8`; the nominal constant otherwise), its x and y components
/// (which only the handed-on `ω_i` uses) are estimated apart, each a scalar random walk
/// corrected by the posterior residual.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct GyroState {
    sigma_g2: f64,
    /// `F(−δ_g)`.
    delay_back: [[f64; 4]; 4],
    bias_density: f64,
    /// Nominal biases in frame i.
    nominal: Vec<Vector3<f64>>,
    bias_var0: f64,
    /// x, y bias estimates in frame i.
    bias_xy: Vec<[f64; 2]>,
    /// Their variances.
    var_xy: Vec<[f64; 2]>,
}

/// The EKF chain of n joints (see the module doc), `1 ≤ n ≤` [`MAX_JOINTS`]. `NX = 7` with
/// bias states, `NX = 4` without. Every per-joint vector is sized once, in [`Self::new`].
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct EkfChain<const NX: usize> {
    /// One filter per joint, 1..n (all with the chain's snap density: [`Self::step`] computes
    /// `F(h)`, `Q(h, S)` once, from joint 1's model).
    pub joints: Vec<JointEkf<NX>>,
    /// Link geometry, 1..n.
    geometry: Vec<LinkGeometry>,
    /// Gravity in the base frame.
    gravity: Vector3<f64>,
    /// Encoder measurement row `[1, −τ, τ², −τ³]`.
    encoder_row: RowVector4<f64>,
    /// `σ_q²`.
    sigma_q2: f64,
    /// `σ_a²`.
    sigma_a2: f64,
    /// Nominal biases (the constant bias for `NX = 4`).
    nominal_bias: Vec<Vector3<f64>>,
    /// `(sin θ_i, cos θ_i)` of the last step's posterior (delayed) joint angles, from which
    /// [`Self::kinematics`] rebuilds the model readings.
    post_angle: Vec<(f64, f64)>,
    /// Messages handed on in the last step (`messages[i]` leaves link i).
    messages: Vec<LinkMessage>,
    /// `sin`/`cos` anchors of the joint angles.
    angles: Vec<AngleCache>,
    /// `F(−δ)`: takes the kinematic state back by the accelerometer delay `δ`.
    delay_back: [[f64; 4]; 4],
    /// Scale of the upstream (virtual-sensor) variance terms in `r_i`.
    virtual_scale: f64,
    /// Every link's `R₀` is an `Rx(α)` (a DH chain): [`Self::step`] takes the structured path
    /// without a test per link.
    all_rx: bool,
    /// Gyros, if enabled.
    gyro: Option<GyroState>,
    /// The scale of the upstream variance terms downstream of a model-based virtual sensor
    /// (an accelerometer not used), if not `virtual_scale` ([`Self::set_fallback_variance_scale`]).
    #[serde(default)]
    fallback_scale: Option<f64>,
    /// Per joint, the factor on the chain's `Q(h, S)` (1, or [`Self::set_snap_scale`]'s).
    #[serde(default)]
    snap_scale: Vec<f64>,
}

/// Parameters of [`EkfChain::new`]; `n = geometry.len()`.
#[derive(Debug, Clone, PartialEq)]
pub struct EkfChainParams {
    /// Link geometry 1..n.
    pub geometry: Vec<LinkGeometry>,
    /// Gravity in the base frame.
    pub gravity: Vector3<f64>,
    /// Encoder noise standard deviation \[rad\].
    pub sigma_q: f64,
    /// Accelerometer noise standard deviation per axis \[m/s²\].
    pub sigma_a: f64,
    /// Encoder low-pass time constant \[s\].
    pub encoder_lag: f64,
    /// Snap density `S`.
    pub snap_density: f64,
    /// Bias random-walk density `S_b`.
    pub bias_density: f64,
    /// Nominal biases, sensor 1..n.
    pub nominal_bias: Vec<Vector3<f64>>,
    /// Delay `δ` of the accelerometer readings \[s\] (group delay of their low-pass): the
    /// accelerometer model is evaluated at the state taken back by `δ`, `F(−δ) x`.
    pub accel_delay: f64,
    /// Scale of the upstream variance terms in the accelerometer noise `r_i` (1 = as derived).
    pub virtual_variance_scale: f64,
}

/// `b_i`: the estimated bias of state `x` (`NX = 7`), or the nominal constant (`NX = 4`).
#[inline(always)]
fn bias_of<const NX: usize>(x: &SVector<f64, NX>, nominal: &Vector3<f64>) -> Vector3<f64> {
    if NX >= 7 {
        Vector3::new(x[4], x[5], x[6])
    } else {
        *nominal
    }
}

impl<const NX: usize> EkfChain<NX> {
    /// A chain of `n = params.geometry.len()` joints, all at `x = 0` (nominal bias) with
    /// covariance `p0`.
    ///
    /// # Errors
    /// [`ConfigError::JointCount`] unless `1 ≤ n ≤` [`MAX_JOINTS`];
    /// [`ConfigError::Length`] unless `nominal_bias` has n entries.
    pub fn new(params: &EkfChainParams, p0: &SMatrix<f64, NX, NX>) -> Result<Self, ConfigError> {
        let n = params.geometry.len();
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
        let enc = crate::kalman::encoder_row::<4>(params.encoder_lag);
        let joint = JointEkf::new(
            params.snap_density,
            params.bias_density,
            SVector::zeros(),
            *p0,
        );
        let mut chain = Self {
            joints: vec![joint; n],
            geometry: params.geometry.clone(),
            gravity: params.gravity,
            encoder_row: RowVector4::new(enc[0], enc[1], enc[2], enc[3]),
            sigma_q2: params.sigma_q * params.sigma_q,
            sigma_a2: params.sigma_a * params.sigma_a,
            nominal_bias: params.nominal_bias.clone(),
            post_angle: vec![(0.0, 1.0); n],
            messages: vec![LinkMessage::base(&params.gravity); n],
            angles: vec![AngleCache::default(); n],
            delay_back: crate::discrete::transition::<4>(-params.accel_delay).data.0,
            virtual_scale: params.virtual_variance_scale,
            all_rx: params.geometry.iter().all(LinkGeometry::is_rx),
            gyro: None,
            fallback_scale: None,
            snap_scale: vec![1.0; n],
        };
        for i in 0..n {
            chain.reset_joint(i, 0.0, p0);
        }
        Ok(chain)
    }

    /// The number of joints n.
    #[must_use]
    pub fn joint_count(&self) -> usize {
        self.joints.len()
    }

    /// Downstream of a link whose accelerometer is not used (its virtual sensor model-based),
    /// scale the upstream variance terms of the accelerometer noise by `scale` instead of
    /// `virtual_variance_scale` (whose default, 0.3, was tuned with every accelerometer
    /// measured: the model-based virtual sensor's error, from an encoder-driven `q̈`, is then
    /// understated, and the downstream filters overconfident). `None`: as upstream.
    pub fn set_fallback_variance_scale(&mut self, scale: Option<f64>) {
        self.fallback_scale = scale;
    }

    /// Joint `i` runs with the snap density `scale · S` (`Q` is linear in `S`): a joint whose
    /// link carries no accelerometer is an encoder-only filter, best with the KF's density.
    pub fn set_snap_scale(&mut self, i: usize, scale: f64) {
        if let Some(s) = self.snap_scale.get_mut(i) {
            *s = scale;
        }
    }

    /// The factor on `Q(h, S)` of joint `i` ([`Self::set_snap_scale`]).
    #[must_use]
    pub fn snap_scale(&self, i: usize) -> f64 {
        self.snap_scale.get(i).copied().unwrap_or(1.0)
    }

    /// Fuse a rate gyro per link from now on ([`Self::step_imu`] with readings).
    ///
    /// # Errors
    /// [`ConfigError::Length`] unless `nominal_bias` has n entries.
    pub fn enable_gyro(&mut self, p: &GyroParams) -> Result<(), ConfigError> {
        let n = self.joints.len();
        if p.nominal_bias.len() != n {
            return Err(ConfigError::Length {
                field: "gyro_biases",
                len: p.nominal_bias.len(),
                joints: n,
            });
        }
        let var0 = p.bias_std * p.bias_std;
        let nominal: Vec<Vector3<f64>> = (0..n)
            .map(|i| self.geometry[i].r_i_s * p.nominal_bias[i])
            .collect();
        self.gyro = Some(GyroState {
            sigma_g2: p.sigma_g * p.sigma_g,
            delay_back: crate::discrete::transition::<4>(-p.delay).data.0,
            bias_density: p.bias_density,
            bias_xy: nominal.iter().map(|b| [b.x, b.y]).collect(),
            var_xy: vec![[var0; 2]; n],
            nominal,
            bias_var0: var0,
        });
        for j in &mut self.joints {
            j.set_gyro_bias_density(p.bias_density);
        }
        if NX == 8 {
            for i in 0..n {
                self.joints[i].x[NX - 1] = self.gyro.as_ref().map_or(0.0, |g| g.nominal[i].z);
            }
        }
        Ok(())
    }

    /// The gyro-bias estimate of sensor `i`, sensor axes (zero without gyros).
    #[must_use]
    pub fn gyro_bias(&self, i: usize) -> Vector3<f64> {
        self.gyro.as_ref().map_or_else(Vector3::zeros, |g| {
            let z = if NX == 8 {
                self.joints[i].x[NX - 1]
            } else {
                g.nominal[i].z
            };
            self.geometry[i].r_s_i * Vector3::new(g.bias_xy[i][0], g.bias_xy[i][1], z)
        })
    }

    /// Re-initialise joint `i`: `x = [q, 0, 0, 0, b_nominal]`, `P = p0`.
    pub fn reset_joint(&mut self, i: usize, q: f64, p0: &SMatrix<f64, NX, NX>) {
        let mut x = SVector::<f64, NX>::zeros();
        x[0] = q;
        if NX >= 7 {
            for k in 0..3 {
                x[4 + k] = self.nominal_bias[i][k];
            }
        }
        self.joints[i].x = x;
        self.joints[i].p = *p0;
        if let Some(g) = &mut self.gyro {
            g.bias_xy[i] = [g.nominal[i].x, g.nominal[i].y];
            g.var_xy[i] = [g.bias_var0; 2];
            if NX == 8 {
                self.joints[i].x[NX - 1] = g.nominal[i].z;
            }
        }
    }

    /// Current bias of sensor `i` (estimated, or the nominal constant without bias states).
    #[must_use]
    #[inline]
    pub fn bias(&self, i: usize) -> Vector3<f64> {
        if NX >= 7 {
            bias_of(&self.joints[i].x, &Vector3::zeros())
        } else {
            self.nominal_bias[i]
        }
    }

    /// Posterior link kinematics of the last step, links 1..n: `ω_i`, `ω̇_i` as handed on, and
    /// the model readings at the posterior (computed here, on demand: the step itself needs
    /// them only for a link whose accelerometer is invalid).
    #[must_use]
    pub fn kinematics(&self) -> Vec<LinkKinematics> {
        (0..self.joints.len())
            .map(|i| {
                let incoming = if i == 0 {
                    LinkMessage::base(&self.gravity)
                } else {
                    self.messages[i - 1]
                };
                let geom = &self.geometry[i];
                let up = Upstream::new(geom, &incoming);
                let out = &self.messages[i];
                let a_l = rz_t(self.post_angle[i], &up.a_v);
                let x = &geom.x_s;
                let a_s = a_l + out.omega_dot.cross(x) + out.omega.cross(&out.omega.cross(x)); // (3)
                LinkKinematics {
                    omega: out.omega,
                    omega_dot: out.omega_dot,
                    a_joint: a_l,
                    accel: geom.r_s_i * a_s,
                }
            })
            .collect()
    }

    /// Messages handed on in the last step, links 1..n.
    #[must_use]
    pub fn messages(&self) -> &[LinkMessage] {
        &self.messages
    }

    /// Link geometry, links 1..n.
    #[must_use]
    pub fn geometry(&self) -> &[LinkGeometry] {
        &self.geometry
    }

    /// One step: for joints 1 → n, predict over `h`, update with the valid sensors, hand on the
    /// message. `q_meas`/`acc` are the raw readings, `valid` says which to use; `reports`
    /// receives what happened to each joint. Allocates nothing.
    ///
    /// # Panics
    /// If `q_meas`, `acc`, `valid`'s vectors or `reports` have fewer than n entries.
    pub fn step(
        &mut self,
        h: f64,
        q_meas: &[f64],
        acc: &[Vector3<f64>],
        valid: &SensorValidity,
        reports: &mut [JointReport],
    ) {
        self.step_imu(h, q_meas, acc, None, valid, reports);
    }

    /// [`Self::step`] with gyro readings (used if the gyros are enabled,
    /// [`Self::enable_gyro`], where `valid.gyro` says so; ignored otherwise).
    ///
    /// # Panics
    /// As [`Self::step`]; also if `gyro` has fewer than n entries.
    pub fn step_imu(
        &mut self,
        h: f64,
        q_meas: &[f64],
        acc: &[Vector3<f64>],
        gyro: Option<&[Vector3<f64>]>,
        valid: &SensorValidity,
        reports: &mut [JointReport],
    ) {
        match (self.all_rx, gyro.filter(|_| self.gyro.is_some())) {
            (true, None) => self.step_with::<true, false>(h, q_meas, acc, &[], valid, reports),
            (false, None) => self.step_with::<false, false>(h, q_meas, acc, &[], valid, reports),
            (true, Some(g)) => self.step_with::<true, true>(h, q_meas, acc, g, valid, reports),
            (false, Some(g)) => self.step_with::<false, true>(h, q_meas, acc, g, valid, reports),
        }
    }

    /// [`Self::step_imu`]; `ALL_RX`: every link's `R₀` is an `Rx(α)`; `GYRO`: gyros enabled
    /// and `gyro` their readings.
    #[inline(always)]
    fn step_with<const ALL_RX: bool, const GYRO: bool>(
        &mut self,
        h: f64,
        q_meas: &[f64],
        acc: &[Vector3<f64>],
        gyro: &[Vector3<f64>],
        valid: &SensorValidity,
        reports: &mut [JointReport],
    ) {
        let n = self.joints.len();
        // Every per-joint slice cut to n once: the indexing below needs no further checks.
        let (q_meas, acc, reports) = (&q_meas[..n], &acc[..n], &mut reports[..n]);
        let (encoder_ok, accel_ok) = (&valid.encoder[..n], &valid.accel[..n]);
        let joints = &mut self.joints[..n];
        let geometry = &self.geometry[..n];
        let nominal_bias = &self.nominal_bias[..n];
        let angles = &mut self.angles[..n];
        let post_angle = &mut self.post_angle[..n];
        let messages = &mut self.messages[..n];
        let (monitor_accel, gyro_ok, monitor_gyro) = (
            &valid.monitor_accel[..n],
            &valid.gyro[..n],
            &valid.monitor_gyro[..n],
        );
        let mut gyro_state = self.gyro.as_mut();
        let fallback_scale = self.fallback_scale;
        // The scale of the upstream variance terms: `virtual_scale`, or downstream of a
        // model-based virtual sensor the fallback's.
        let mut scale = self.virtual_scale;
        // The same for the upstream ω variance in the gyro rows (1, or downstream of a gyro
        // not used the fallback's).
        let mut gyro_scale = 1.0;
        let mut msg = LinkMessage::base(&self.gravity);
        let e = self.encoder_row;
        // Every joint has the same snap density: F(h), Q(h, S) once for all of them.
        let (f, q) = {
            let (f, q) = joints[0].model.matrices(h);
            (f.data.0, q.data.0)
        };
        for i in 0..n {
            match self.snap_scale.get(i) {
                Some(&k) if k != 1.0 => {
                    let qk = q.map(|col| col.map(|v| k * v));
                    joints[i].predict_with(&f, &qk, h);
                }
                _ => joints[i].predict_with(&f, &q, h),
            }
            let geom = &geometry[i];
            let x = &joints[i].x;
            let up = if ALL_RX {
                Upstream::rx(geom, &msg)
            } else {
                Upstream::new(geom, &msg)
            };
            // The accelerometer chain lives at t − δ: x_δ = F(−δ) x (kinematic block).
            let xd = delayed(&self.delay_back, x);
            let sc = angles[i].sin_cos(xd[0] + geom.theta_offset);
            let (kin, jac) = link_kinematics_jacobian_at(geom, &up, sc, xd[1], xd[2]);
            let bias = bias_of(x, &nominal_bias[i]);
            // Accelerometer noise: own sensor + what the virtual sensor carries (module doc).
            let xs2 = geom.x_s.norm_squared();
            let r_acc = self.sigma_a2
                + scale
                    * (msg.a_v_variance
                        + xs2
                            * (msg.omega_dot_variance
                                + 4.0 * kin.omega.norm_squared() * msg.omega_variance));
            let nu_q = q_meas[i] - (e[0] * x[0] + e[1] * x[1] + e[2] * x[2] + e[3] * x[3]);
            let nu_a = acc[i] - (kin.accel + bias);
            let enc_row = MeasRow {
                kin: [e[0], e[1], e[2], e[3]],
                bias_axis: None,
                nu: nu_q,
                r: self.sigma_q2,
            };
            // Chain rule through x_δ = G x (G: the first three rows of F(−δ), unit diagonal):
            // the rows' coefficients of (q, q̇, q̈, q⃛) are the columns of J G.
            let fb = &self.delay_back; // fb[c][r] = F(−δ)(r, c)
            let (c0, c1, c2) = (jac.column(0), jac.column(1), jac.column(2));
            let k1 = c1 + c0 * fb[1][0];
            let k2 = c2 + c0 * fb[2][0] + c1 * fb[2][1];
            let k3 = c0 * fb[3][0] + c1 * fb[3][1] + c2 * fb[3][2];
            let acc_rows: [MeasRow; 3] = std::array::from_fn(|a| MeasRow {
                kin: [c0[a], k1[a], k2[a], k3[a]],
                bias_axis: (NX >= 7).then_some(a),
                nu: nu_a[a],
                r: r_acc,
            });
            let joint = &mut joints[i];
            let [a0, a1, a2] = acc_rows;
            // The prior, for what is re-linearised after the update (a watched accelerometer
            // that is not used, the gyro rows).
            let x_before = (GYRO || !accel_ok[i]).then_some(joint.x);
            let outcome = match (encoder_ok[i], accel_ok[i]) {
                (true, true) => Some(joint.update_pattern_parts::<1, 4>(
                    &[enc_row.kin, a0.kin, a1.kin, a2.kin],
                    &[enc_row.nu, a0.nu, a1.nu, a2.nu],
                    &[enc_row.r, r_acc, r_acc, r_acc],
                )),
                (false, true) => Some(joint.update_pattern_parts::<0, 3>(
                    &[a0.kin, a1.kin, a2.kin],
                    &[a0.nu, a1.nu, a2.nu],
                    &[r_acc; 3],
                )),
                (true, false) => Some(joint.update_pattern_parts::<1, 1>(
                    &[enc_row.kin],
                    &[enc_row.nu],
                    &[enc_row.r],
                )),
                (false, false) => None,
            };
            let acc_model = kin.accel + bias;
            reports[i] = match outcome {
                Some(Ok((o, nis_a))) => JointReport {
                    nis: o.nis,
                    dof: o.dof as u8,
                    acc_nis: accel_ok[i].then_some(nis_a),
                    acc_model,
                    ..JointReport::default()
                },
                Some(Err(_)) => JointReport {
                    rejected: true,
                    acc_model,
                    ..JointReport::default()
                },
                None => JointReport {
                    acc_model,
                    ..JointReport::default()
                },
            };
            if !accel_ok[i] && monitor_accel[i] {
                // Watched, not used: its NIS against the state the other rows gave.
                let x0 = x_before.unwrap_or(joint.x);
                let dx: [f64; 8] =
                    std::array::from_fn(|k| if k < NX { joint.x[k] - x0[k] } else { 0.0 });
                let rows = [a0, a1, a2];
                let nu =
                    rows.map(|row| row.nu - dot_row(&row.kin, row.bias_axis.map(|a| 4 + a), &dx));
                reports[i].acc_nis =
                    joint.innovation_nis::<0, 3, 4>(&rows.map(|row| row.kin), &nu, &[r_acc; 3]);
            }
            // The gyro (issue 15), in frame i: `R_iS y_g = w(q_i) + q̇_i z + b + noise` at t − δ_g,
            // `w = Rz(θ_i)ᵀ R₀ᵀ ω_{i−1}`. Its z row (`w_z` does not depend on `q_i`) is one more
            // row of the joint's update, on the bias state 7 (`NX = 8`), after the encoder and
            // accelerometer rows (its innovation re-linearised at the updated state); x and y
            // carry no information on `q̇_i`: they correct their own bias estimates and, with
            // the z row, give the measured `ω_i` handed on.
            let mut omega_measured = None;
            if GYRO && let Some(gs) = gyro_state.as_deref_mut() {
                let x0 = x_before.unwrap_or(joint.x);
                let xg = delayed(&gs.delay_back, &x0);
                let scg = angles[i].sin_cos(xg[0] + geom.theta_offset);
                let w = rz_t(scg, &up.omega);
                let bz0 = if NX == 8 { x0[NX - 1] } else { gs.nominal[i].z };
                for a in 0..2 {
                    gs.var_xy[i][a] += gs.bias_density * h;
                }
                let (bx, by) = (gs.bias_xy[i][0], gs.bias_xy[i][1]);
                let model = Vector3::new(w.x + bx, w.y + by, w.z + xg[1] + bz0);
                reports[i].gyro_model = geom.r_s_i * model;
                let meas = geom.r_i_s * gyro[i];
                let nu = meas - model;
                let fb = &gs.delay_back;
                let kin_z = [0.0, 1.0, fb[2][1], fb[3][1]];
                let xn = &joint.x;
                let mut dz =
                    (xn[1] - x0[1]) + fb[2][1] * (xn[2] - x0[2]) + fb[3][1] * (xn[3] - x0[3]);
                if NX == 8 {
                    dz += xn[NX - 1] - x0[NX - 1];
                }
                let nu_z = nu.z - dz;
                let r_up = gs.sigma_g2 + gyro_scale * msg.omega_variance;
                let r_xy = [r_up + gs.var_xy[i][0], r_up + gs.var_xy[i][1]];
                let nis_xy = nu.x * nu.x / r_xy[0] + nu.y * nu.y / r_xy[1];
                if gyro_ok[i] {
                    let out = if NX == 8 {
                        joint.update_pattern_at::<0, 1, 7>(&[kin_z], &[nu_z], &[r_up])
                    } else {
                        joint.update_pattern_at::<1, 1, 4>(&[kin_z], &[nu_z], &[r_up])
                    };
                    match out {
                        Ok((o, _)) => {
                            reports[i].gyro_nis = Some(o.nis + nis_xy);
                            reports[i].nis += o.nis;
                            reports[i].dof += 1;
                        }
                        Err(_) => reports[i].rejected = true,
                    }
                    let nus = [nu.x, nu.y];
                    for a in 0..2 {
                        let k = gs.var_xy[i][a] / r_xy[a];
                        if k.is_finite() && nus[a].is_finite() {
                            gs.bias_xy[i][a] += k * nus[a];
                            gs.var_xy[i][a] -= k * gs.var_xy[i][a];
                        }
                    }
                    let (bz, var_z) = if NX == 8 {
                        (joint.x[NX - 1], joint.p[(NX - 1, NX - 1)])
                    } else {
                        (gs.nominal[i].z, 0.0)
                    };
                    let b = Vector3::new(gs.bias_xy[i][0], gs.bias_xy[i][1], bz);
                    let var = gs.sigma_g2 + (gs.var_xy[i][0] + gs.var_xy[i][1] + var_z) / 3.0;
                    omega_measured = Some((meas - b, var));
                } else {
                    if let Some(s) = fallback_scale {
                        gyro_scale = s;
                    }
                    if !monitor_gyro[i] {
                        // (Not watched: no NIS.)
                    } else {
                        let nis_z = if NX == 8 {
                            joint.innovation_nis::<0, 1, 7>(&[kin_z], &[nu_z], &[r_up])
                        } else {
                            joint.innovation_nis::<1, 1, 4>(&[kin_z], &[nu_z], &[r_up])
                        };
                        reports[i].gyro_nis = nis_z.map(|v| v + nis_xy);
                    }
                }
            }
            // Hand on (eq. 4), from the posterior.
            let xp = &joints[i].x;
            let xpd = delayed(&self.delay_back, xp);
            let pp = &joints[i].p;
            let correction = xpd[0] - xd[0];
            let sc_post = if correction.abs() < CORRECTION_MAX_STEP {
                sin_cos_by_angle_addition::<CORRECTION_DEGREE>(sc, correction)
            } else {
                angles[i].sin_cos(xpd[0] + geom.theta_offset)
            };
            // (3b), (3c) at the posterior; the model reading only if it replaces the sensor.
            let [_, _, _, omega, omega_dot] = link_motion(&up, sc_post, xpd[1], xpd[2]);
            let bias_post = bias_of(xp, &nominal_bias[i]);
            let bias_var = if NX >= 7 {
                (pp[(4, 4)] + pp[(5, 5)] + pp[(6, 6)]) / 3.0
            } else {
                0.0
            };
            let w_sq = (omega - Z * xp[1]).norm_squared();
            let var = VirtualSensorVariance {
                sigma_a2: self.sigma_a2,
                bias: bias_var,
                omega: msg.omega_variance + pp[(1, 1)],
                omega_dot: msg.omega_dot_variance + pp[(2, 2)] + w_sq * pp[(1, 1)],
                upstream_a_v: msg.a_v_variance,
            };
            let a_s = if accel_ok[i] {
                acc[i] - bias_post
            } else {
                link_kinematics_at(geom, &up, sc_post, xpd[1], xpd[2]).accel
            };
            reports[i].virtual_from_model = !accel_ok[i];
            if !accel_ok[i]
                && let Some(s) = fallback_scale
            {
                scale = s;
            }
            let (omega, var) = match omega_measured {
                // With the gyro: z measured (its information on q̇_i is already in the
                // posterior's z), x and y the variance-weighted mean of the measured and the
                // upstream-propagated components (isotropic variances of each).
                Some((w, v)) if GYRO => {
                    let k = msg.omega_variance / (msg.omega_variance + v);
                    let fused = Vector3::new(
                        omega.x + (w.x - omega.x) * k,
                        omega.y + (w.y - omega.y) * k,
                        w.z,
                    );
                    let fused_var = v * (2.0 * k + 1.0) / 3.0;
                    (
                        fused,
                        VirtualSensorVariance {
                            omega: fused_var,
                            ..var
                        },
                    )
                }
                _ => (omega, var),
            };
            let out = virtual_sensor_from(geom, &omega, &omega_dot, &a_s, accel_ok[i], var);
            post_angle[i] = sc_post;
            messages[i] = out;
            msg = out;
        }
    }
}
