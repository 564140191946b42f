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
//! origin of joint i (the *virtual sensor*). With `R = ^{i−1}R_i(q_i) = Rx(α_{i−1}) Rz(q_i + θ₀)`:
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
//! `^0a_v = −g_w`. Joints are processed 1 → n each step and only neighbours exchange messages.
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

use nalgebra::{Matrix3, RowVector4, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::discrete::DiscreteModel;
use crate::kalman::{UpdateError, UpdateOutcome, joseph_scalar_core, joseph_update};
use kinematics::{DhJoint, SensorPose};

const Z: Vector3<f64> = Vector3::new(0.0, 0.0, 1.0);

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

/// Constant geometry of one link as the filter uses it (precomputed from the DH joint, the
/// next joint's origin and the sensor pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkGeometry {
    /// `Rx(α_{i−1})ᵀ`.
    rx_alpha_t: Matrix3<f64>,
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
}

impl LinkGeometry {
    /// Geometry of link i from its joint, the next joint (`None` for the last link) and the
    /// accelerometer pose on the link.
    #[must_use]
    pub fn new(joint: &DhJoint, next: Option<&DhJoint>, pose: &SensorPose) -> Self {
        let rx = DhJoint {
            theta_offset: 0.0,
            ..*joint
        }
        .rotation(0.0);
        let r_i_s = *pose.rotation().matrix();
        Self {
            rx_alpha_t: rx.matrix().transpose(),
            theta_offset: joint.theta_offset,
            x_s: pose.position(),
            r_s_i: r_i_s.transpose(),
            r_i_s,
            x_v: next.map_or_else(Vector3::zeros, DhJoint::origin),
        }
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

/// The incoming message with `Rx(α_{i−1})ᵀ` applied: the part of `^iR_{i−1} v` that does not
/// depend on `q_i` (what is left is `Rz(θ_i)ᵀ`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Upstream {
    /// `Rx(α)ᵀ ω_{i−1}`.
    omega: Vector3<f64>,
    /// `Rx(α)ᵀ ω̇_{i−1}`.
    omega_dot: Vector3<f64>,
    /// `Rx(α)ᵀ ^{i−1}a_v`.
    a_v: Vector3<f64>,
}

impl Upstream {
    /// Apply `Rx(α_{i−1})ᵀ` of link `geom` to the message.
    #[must_use]
    pub fn new(geom: &LinkGeometry, msg: &LinkMessage) -> Self {
        Self {
            omega: geom.rx_alpha_t * msg.omega,
            omega_dot: geom.rx_alpha_t * msg.omega_dot,
            a_v: geom.rx_alpha_t * msg.a_v,
        }
    }
}

/// `Rz(θ)ᵀ u` given `(sin θ, cos θ)`.
#[inline]
fn rz_t((s, c): (f64, f64), u: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(c * u.x + s * u.y, -s * u.x + c * u.y, u.z)
}

/// `∂(Rz(θ)ᵀ u)/∂θ = −z × (Rz(θ)ᵀ u)` for a rotated vector `w = Rz(θ)ᵀ u`.
#[inline]
fn d_rotate(w: &Vector3<f64>) -> Vector3<f64> {
    Vector3::new(w.y, -w.x, 0.0)
}

/// `(sin θ, cos θ)` from a cached anchor angle: within 0.01 rad of the anchor by the angle
/// addition formula with 7th/8th-order Taylor series of `sin δ`, `cos δ` (truncation below
/// 1e-20, i.e. exact to rounding), otherwise by `sin_cos` (which moves the anchor). The
/// joint angles move by `h q̇` per step, so most evaluations skip `sin_cos`.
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
    /// `(sin θ, cos θ)`.
    #[inline]
    pub fn sin_cos(&mut self, theta: f64) -> (f64, f64) {
        let d = theta - self.theta;
        if d.abs() < 0.01 {
            let d2 = d * d;
            // Horner form of the Taylor series, with reciprocals (no divisions on this path).
            const I6: f64 = 1.0 / 6.0;
            const I20: f64 = 1.0 / 20.0;
            const I42: f64 = 1.0 / 42.0;
            const I12: f64 = 1.0 / 12.0;
            const I30: f64 = 1.0 / 30.0;
            const I56: f64 = 1.0 / 56.0;
            let sd = d * (1.0 - d2 * I6 * (1.0 - d2 * I20 * (1.0 - d2 * I42)));
            let cd = 1.0 - d2 * 0.5 * (1.0 - d2 * I12 * (1.0 - d2 * I30 * (1.0 - d2 * I56)));
            (self.sin * cd + self.cos * sd, self.cos * cd - self.sin * sd)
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
    let w = rz_t(sc, &up.omega);
    let wd = rz_t(sc, &up.omega_dot);
    let a_l = rz_t(sc, &up.a_v);
    let omega = w + Z * qd; // (3b)
    let omega_dot = wd + w.cross(&Z) * qd + Z * qdd; // (3c)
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
#[inline]
pub fn link_kinematics_jacobian_at(
    geom: &LinkGeometry,
    up: &Upstream,
    sc: (f64, f64),
    qd: f64,
    qdd: f64,
) -> (LinkKinematics, Matrix3<f64>) {
    let w = rz_t(sc, &up.omega);
    let wd = rz_t(sc, &up.omega_dot);
    let a_l = rz_t(sc, &up.a_v);
    let w_x_z = w.cross(&Z);
    let omega = w + Z * qd; // (3b)
    let omega_dot = wd + w_x_z * qd + Z * qdd; // (3c)
    let x = &geom.x_s;
    let omega_x_x = omega.cross(x);
    let a_s = a_l + omega_dot.cross(x) + omega.cross(&omega_x_x); // (3)

    // ∂/∂q: every upstream vector is rotated by Rz(θ)ᵀ.
    let dw = d_rotate(&w);
    let dwd = d_rotate(&wd);
    let dal = d_rotate(&a_l);
    let domega_dot_q = dwd + dw.cross(&Z) * qd;
    let da_q = dal + domega_dot_q.cross(x) + dw.cross(&omega_x_x) + omega.cross(&dw.cross(x));
    // ∂/∂q̇: ∂ω = z, ∂ω̇ = w × z.
    let da_qd = w_x_z.cross(x) + Z.cross(&omega_x_x) + omega.cross(&Z.cross(x));
    // ∂/∂q̈: ∂ω̇ = z.
    let da_qdd = Z.cross(x);
    let jac = geom.r_s_i * Matrix3::from_columns(&[da_q, da_qd, da_qdd]);
    (
        LinkKinematics {
            omega,
            omega_dot,
            a_joint: a_l,
            accel: geom.r_s_i * a_s,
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
    let lever = geom.x_v - geom.x_s;
    let a_s_meas = accel_meas_minus_bias.map_or(kin.accel, |m| *m);
    let a_v = geom.r_i_s * a_s_meas
        + kin.omega_dot.cross(&lever)
        + kin.omega.cross(&kin.omega.cross(&lever)); // (4)
    let omega_sq = kin.omega.norm_squared();
    let a_v_variance = if accel_meas_minus_bias.is_some() {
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
        omega: kin.omega,
        omega_dot: kin.omega_dot,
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

/// Accelerometer readings and the biases to remove from them, link 1..7 (sensor axes).
pub type AccelReadings<'a> = (&'a [Vector3<f64>; 7], &'a [Vector3<f64>; 7]);

/// Noise-free propagation of the chain (no filtering): given joint positions, velocities and
/// accelerations and, optionally, accelerometer readings (with their biases), compute each
/// link's [`LinkKinematics`] and the outgoing [`LinkMessage`]s exactly as the EKF does.
///
/// With `accel = None` the virtual sensors are model-based. Used by the tests to compare with
/// `kinematics::forward_kinematics` + `specific_force`.
#[must_use]
pub fn propagate_chain(
    geometry: &[LinkGeometry; 7],
    gravity: &Vector3<f64>,
    q: &[f64; 7],
    qd: &[f64; 7],
    qdd: &[f64; 7],
    accel: Option<AccelReadings<'_>>,
) -> ([LinkKinematics; 7], [LinkMessage; 7]) {
    let mut kin = [LinkKinematics::default(); 7];
    let mut out = [LinkMessage::base(gravity); 7];
    let mut msg = LinkMessage::base(gravity);
    for i in 0..7 {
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

/// `(q, q̇, q̈)` at `t − δ`: `F(−δ)` (`fb[c][r] = F(−δ)(r, c)`) applied to the kinematic block
/// of `x`.
#[inline]
fn delayed<const NX: usize>(fb: &[[f64; 4]; 4], x: &SVector<f64, NX>) -> [f64; 3] {
    std::array::from_fn(|r| (r..4).map(|c| fb[c][r] * x[c]).sum())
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
        }
    }

    /// Time update over `h`: constant jerk on the first four states (exact `F`, `Q`), random
    /// walk on the bias. Exploits `F = blockdiag(F₄, I)` with `F₄` upper triangular.
    pub fn predict(&mut self, h: f64) {
        let (f, q) = self.model.matrices(h);
        let f = f.data.0; // f[c][r] = F(r, c)
        let q = q.data.0;
        let x = &mut self.x.data.0[0];
        // x ← F x on the kinematic block (F upper triangular: row r uses x[r..4]).
        for r in 0..4 {
            let mut acc = 0.0;
            for c in r..4 {
                acc += f[c][r] * x[c];
            }
            x[r] = acc;
        }
        let p = &mut self.p.data.0; // p[c][r] = P(r, c), symmetric
        // Kinematic block: G = F P_kk (F upper triangular), then P_kk ← G Fᵀ + Q on the upper
        // triangle. Cross block: P_kb ← F P_kb. Bias block: P_bb ← P_bb + S_b h I.
        let mut g = [[0.0; 4]; 4]; // g[c][r] = G(r, c)
        for c in 0..4 {
            for r in 0..4 {
                let mut acc = 0.0;
                for j in r..4 {
                    acc += f[j][r] * p[c][j];
                }
                g[c][r] = acc;
            }
        }
        for c in 0..4 {
            for r in 0..=c {
                // (G Fᵀ)(r, c) = Σ_{j ≥ c} G(r, j) F(c, j)
                let mut acc = q[c][r];
                for j in c..4 {
                    acc += g[j][r] * f[j][c];
                }
                p[c][r] = acc;
            }
        }
        for c in 4..NX {
            let col = p[c];
            for r in 0..4 {
                let mut acc = 0.0;
                for j in r..4 {
                    acc += f[j][r] * col[j];
                }
                p[c][r] = acc;
            }
        }
        let qb = self.bias_density * h;
        for k in 4..NX {
            p[k][k] += qb;
        }
        crate::kalman::mirror_upper(p);
    }

    /// Sequential scalar updates (diagonal `R`), linearised at the current (predicted) state:
    /// exactly the batch EKF update, in Joseph form ([`crate::kalman::joseph_scalar_core`]),
    /// in place. A row whose innovation variance is not positive and finite stops the update
    /// there (the rows before it are valid updates on their own) and is reported as an error.
    pub fn update_rows(&mut self, rows: &[MeasRow]) -> Result<UpdateOutcome, UpdateError> {
        let x0 = self.x.data.0[0];
        let x = &mut self.x.data.0[0];
        let p = &mut self.p.data.0;
        let mut nis = 0.0;
        for row in rows {
            let k = &row.kin;
            let b = row.bias_axis.map(|a| 4 + a).filter(|&i| i < NX);
            let u: [f64; NX] = std::array::from_fn(|i| {
                let mut v = p[0][i] * k[0] + p[1][i] * k[1] + p[2][i] * k[2] + p[3][i] * k[3];
                if let Some(bi) = b {
                    v += p[bi][i];
                }
                v
            });
            let mut hu = k[0] * u[0] + k[1] * u[1] + k[2] * u[2] + k[3] * u[3];
            let mut hdx = k[0] * (x[0] - x0[0])
                + k[1] * (x[1] - x0[1])
                + k[2] * (x[2] - x0[2])
                + k[3] * (x[3] - x0[3]);
            if let Some(bi) = b {
                hu += u[bi];
                hdx += x[bi] - x0[bi];
            }
            let s = hu + row.r;
            if !(s > 0.0 && s.is_finite()) {
                return Err(UpdateError::SingularInnovation);
            }
            let nu = row.nu - hdx;
            nis += joseph_scalar_core(x, p, &u, s, nu);
        }
        if !nis.is_finite() {
            return Err(UpdateError::NonFinite);
        }
        Ok(UpdateOutcome {
            nis,
            dof: rows.len(),
        })
    }

    /// Measurement update with `M` rows (`H`, innovation, diagonal `R`), Joseph form.
    pub fn update<const M: usize>(
        &mut self,
        h: &SMatrix<f64, M, NX>,
        innovation: &SVector<f64, M>,
        r_diag: &SVector<f64, M>,
    ) -> Result<UpdateOutcome, UpdateError> {
        joseph_update(&mut self.x, &mut self.p, h, innovation, r_diag)
    }
}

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
/// `[∂a/∂q, ∂a/∂q̇, ∂a/∂q̈, 0, I₃ (if NX = 7)]`.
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

/// Build the encoder row of `H` (`[1, −τ, τ², −τ³, 0…]`).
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
    /// Degrees of freedom of this step's update (0, 1, 3 or 4).
    pub dof: u8,
    /// The update was rejected (singular `S` or non-finite result); the prediction was kept.
    pub rejected: bool,
    /// The virtual sensor handed on was model-based (this link's accelerometer was invalid).
    pub virtual_from_model: bool,
}

/// Validity of each sensor in one step (non-finite readings are skipped).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct SensorValidity {
    /// Encoder `i` finite.
    pub encoder: [bool; 7],
    /// All three axes of accelerometer `i` finite.
    pub accel: [bool; 7],
}

/// The seven-joint EKF chain (see the module doc). `NX = 7` with bias states, `NX = 4` without.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(bound = "")]
pub struct EkfChain<const NX: usize> {
    /// One filter per joint, 1..7.
    pub joints: [JointEkf<NX>; 7],
    /// Link geometry, 1..7.
    geometry: [LinkGeometry; 7],
    /// Gravity in the base frame.
    gravity: Vector3<f64>,
    /// Encoder measurement row `[1, −τ, τ², −τ³]`.
    encoder_row: RowVector4<f64>,
    /// `σ_q²`.
    sigma_q2: f64,
    /// `σ_a²`.
    sigma_a2: f64,
    /// Nominal biases (the constant bias for `NX = 4`).
    nominal_bias: [Vector3<f64>; 7],
    /// Posterior link kinematics of the last step.
    kinematics: [LinkKinematics; 7],
    /// Messages handed on in the last step (`messages[i]` leaves link i).
    messages: [LinkMessage; 7],
    /// `sin`/`cos` anchors of the joint angles.
    angles: [AngleCache; 7],
    /// `F(−δ)`: takes the kinematic state back by the accelerometer delay `δ`.
    delay_back: [[f64; 4]; 4],
    /// Scale of the upstream (virtual-sensor) variance terms in `r_i`.
    virtual_scale: f64,
}

/// Parameters of [`EkfChain::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EkfChainParams {
    /// Link geometry 1..7.
    pub geometry: [LinkGeometry; 7],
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
    /// Nominal biases.
    pub nominal_bias: [Vector3<f64>; 7],
    /// Delay `δ` of the accelerometer readings \[s\] (group delay of their low-pass): the
    /// accelerometer model is evaluated at the state taken back by `δ`, `F(−δ) x`.
    pub accel_delay: f64,
    /// Scale of the upstream variance terms in the accelerometer noise `r_i` (1 = as derived).
    pub virtual_variance_scale: f64,
}

impl<const NX: usize> EkfChain<NX> {
    /// A chain with all joints at `x = 0` (nominal bias) and covariance `p0`.
    #[must_use]
    pub fn new(params: &EkfChainParams, p0: &SMatrix<f64, NX, NX>) -> Self {
        let enc = crate::kalman::encoder_row::<4>(params.encoder_lag);
        let mut chain = Self {
            joints: std::array::from_fn(|_| {
                JointEkf::new(
                    params.snap_density,
                    params.bias_density,
                    SVector::zeros(),
                    *p0,
                )
            }),
            geometry: params.geometry,
            gravity: params.gravity,
            encoder_row: RowVector4::new(enc[0], enc[1], enc[2], enc[3]),
            sigma_q2: params.sigma_q * params.sigma_q,
            sigma_a2: params.sigma_a * params.sigma_a,
            nominal_bias: params.nominal_bias,
            kinematics: [LinkKinematics::default(); 7],
            messages: [LinkMessage::base(&params.gravity); 7],
            angles: [AngleCache::default(); 7],
            delay_back: crate::discrete::transition::<4>(-params.accel_delay).data.0,
            virtual_scale: params.virtual_variance_scale,
        };
        for i in 0..7 {
            chain.reset_joint(i, 0.0, p0);
        }
        chain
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
    }

    /// Current bias of sensor `i` (estimated, or the nominal constant without bias states).
    #[must_use]
    pub fn bias(&self, i: usize) -> Vector3<f64> {
        if NX >= 7 {
            let x = &self.joints[i].x;
            Vector3::new(x[4], x[5], x[6])
        } else {
            self.nominal_bias[i]
        }
    }

    /// Posterior link kinematics of the last step.
    #[must_use]
    pub fn kinematics(&self) -> &[LinkKinematics; 7] {
        &self.kinematics
    }

    /// Messages handed on in the last step.
    #[must_use]
    pub fn messages(&self) -> &[LinkMessage; 7] {
        &self.messages
    }

    /// Link geometry.
    #[must_use]
    pub fn geometry(&self) -> &[LinkGeometry; 7] {
        &self.geometry
    }

    /// One step: for joints 1 → 7, predict over `h`, update with the valid sensors, hand on the
    /// message. `q_meas`/`acc` are the raw readings, `valid` says which to use.
    pub fn step(
        &mut self,
        h: f64,
        q_meas: &[f64; 7],
        acc: &[Vector3<f64>; 7],
        valid: &SensorValidity,
        reports: &mut [JointReport; 7],
    ) {
        let mut msg = LinkMessage::base(&self.gravity);
        let enc_row = encoder_row_nx::<NX>(&self.encoder_row);
        for i in 0..7 {
            self.joints[i].predict(h);
            let geom = &self.geometry[i];
            let x = &self.joints[i].x;
            let up = Upstream::new(geom, &msg);
            // The accelerometer chain lives at t − δ: x_δ = F(−δ) x (kinematic block).
            let xd = delayed(&self.delay_back, x);
            let sc = self.angles[i].sin_cos(xd[0] + geom.theta_offset);
            let (kin, jac) = link_kinematics_jacobian_at(geom, &up, sc, xd[1], xd[2]);
            let bias = self.bias(i);
            // Accelerometer noise: own sensor + what the virtual sensor carries (module doc).
            let xs2 = geom.x_s.norm_squared();
            let r_acc = self.sigma_a2
                + self.virtual_scale
                    * (msg.a_v_variance
                        + xs2
                            * (msg.omega_dot_variance
                                + 4.0 * kin.omega.norm_squared() * msg.omega_variance));
            let nu_q = q_meas[i] - (enc_row * x)[0];
            let nu_a = acc[i] - (kin.accel + bias);
            let mut rows = [MeasRow::default(); 4];
            let mut m = 0;
            if valid.encoder[i] {
                rows[m] = MeasRow {
                    kin: [
                        self.encoder_row[0],
                        self.encoder_row[1],
                        self.encoder_row[2],
                        self.encoder_row[3],
                    ],
                    bias_axis: None,
                    nu: nu_q,
                    r: self.sigma_q2,
                };
                m += 1;
            }
            if valid.accel[i] {
                let fb = &self.delay_back; // fb[c][r] = F(−δ)(r, c)
                for a in 0..3 {
                    // Chain rule through x_δ = F(−δ) x: row · F(−δ).
                    let j = [jac[(a, 0)], jac[(a, 1)], jac[(a, 2)], 0.0];
                    let kin_row: [f64; 4] =
                        std::array::from_fn(|c| (0..=c).map(|r| j[r] * fb[c][r]).sum());
                    rows[m] = MeasRow {
                        kin: kin_row,
                        bias_axis: (NX >= 7).then_some(a),
                        nu: nu_a[a],
                        r: r_acc,
                    };
                    m += 1;
                }
            }
            let outcome = (m > 0).then(|| self.joints[i].update_rows(&rows[..m]));
            reports[i] = match outcome {
                Some(Ok(o)) => JointReport {
                    nis: o.nis,
                    dof: o.dof as u8,
                    ..JointReport::default()
                },
                Some(Err(_)) => JointReport {
                    rejected: true,
                    ..JointReport::default()
                },
                None => JointReport::default(),
            };
            // Hand on (eq. 4), from the posterior.
            let xp = &self.joints[i].x;
            let xpd = delayed(&self.delay_back, xp);
            let pp = &self.joints[i].p;
            let sc_post = self.angles[i].sin_cos(xpd[0] + geom.theta_offset);
            let kin_post = link_kinematics_at(geom, &up, sc_post, xpd[1], xpd[2]);
            let bias_post = self.bias(i);
            let bias_var = if NX >= 7 {
                (pp[(4, 4)] + pp[(5, 5)] + pp[(6, 6)]) / 3.0
            } else {
                0.0
            };
            let w_sq = (kin_post.omega - Z * xp[1]).norm_squared();
            let var = VirtualSensorVariance {
                sigma_a2: self.sigma_a2,
                bias: bias_var,
                omega: msg.omega_variance + pp[(1, 1)],
                omega_dot: msg.omega_dot_variance + pp[(2, 2)] + w_sq * pp[(1, 1)],
                upstream_a_v: msg.a_v_variance,
            };
            let meas = valid.accel[i].then(|| acc[i] - bias_post);
            reports[i].virtual_from_model = meas.is_none();
            let out = virtual_sensor(geom, &kin_post, meas.as_ref(), var);
            self.kinematics[i] = kin_post;
            self.messages[i] = out;
            msg = out;
        }
    }
}
