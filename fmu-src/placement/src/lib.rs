//! Where to mount the link accelerometers (issue 14): the predicted q̈ error of the estimators
//! for a sensor layout, from the linearised measurement model through the chain and the
//! steady-state Riccati covariance of the filters, and a seeded search for the admissible
//! layout that minimises it. Pure Rust: no FMI, no I/O.
//!
//! # Notation (as the estimator crate, `fmu-src/estimator/src/lib.rs`)
//! n revolute joints, 0-based here; link i's frame turns about its z axis,
//! `^{i−1}R_i(q_i) = R₀ Rz(q_i + θ₀)`, its origin on joint i's axis. `^iX_S` is the
//! accelerometer point on link i (`x_s`), `^iX_v = ^ip_{i+1}` the next joint's origin. Each
//! joint's filter state is `[q, q̇, q̈, q⃛]` (constant jerk driven by white snap of density `S`,
//! `F = exp(A h)`, `Q(h, S)`, `estimator::discrete`); the encoder row is `[1, −τ, τ², −τ³]`
//! (σ_q), each accelerometer axis has white noise σ_a and is read at `t − δ` (`F(−δ)`).
//!
//! # Prediction model ([`Predictor`])
//! The estimators' q̈ error is predicted at configurations and motions `(q, q̇, q̈)` sampled
//! uniformly within the joint limits ([`sample_motions`]), then averaged (RMS over samples).
//!
//! **`ekf_full`** ([`Estimator::EkfFull`]): the full-chain EKF's measurement model is
//! linearised at the sample with its exact chain Jacobian
//! (`estimator::ekf_full::EkfFull::accel_model`, the delay included); the DARE of the `4n`
//! kinematic states with every encoder row (σ_q²) and every accelerometer axis (σ_a²) is solved
//! to steady state ([`riccati`]); the predicted q̈ σ of joint i is the square root of its q̈
//! diagonal entry of the posterior covariance. (The bias states are left out: their random walk
//! is slow against the 1–6 Hz motion and they take almost nothing from q̈.)
//!
//! **`ekf`** ([`Estimator::Ekf`], the decentralised chain): joint i's filter sees its encoder and
//! its own accelerometer through the reading's Jacobian by its own `(q_i, q̇_i, q̈_i)` (central
//! differences of the link recursion, eqs. 3, 3b, 3c; with the delay), with white noise
//! `σ_a²` on joint 1 and `2σ_a²` downstream (the virtual sensor of eq. 4 carries the upstream
//! accelerometer's noise into the model). Its steady-state posterior gives the *white* part
//! `W_i` (2×2, of `(q̇_i, q̈_i)`). The *upstream* part: link i's model takes `(ω_{i−1}, ω̇_{i−1})`
//! from the upstream filters' estimates; their error `e_{i−1} = (δω_{i−1}, δω̇_{i−1})` (6,
//! frame i−1, covariance `Σ_{i−1}`) shifts the model reading by `J_up e_{i−1}`
//! (`J_up = ∂ ^iX_S-reading / ∂(ω_{i−1}, ω̇_{i−1})` with the virtual sensor built from the
//! measured upstream reading: the lever is the vector from sensor i−1 to sensor i). These
//! errors are slow (filtered), so the filter follows them: at low frequency its q̈ makes the
//! model match the reading, `δq̈_i = m_iᵀ e_{i−1}`, `m_iᵀ = −h_q̈ᵀ J_up / |h_q̈|²` (`h_q̈ = z × X_S`,
//! the q̈ column; q and q̇ are pinned by the encoder). Then
//!
//! ```text
//! var q̈_i = W_i[q̈, q̈] + m_iᵀ Σ_{i−1} m_i,
//! e_i = A_i e_{i−1} + B_i (δq̇_i, δq̈_i)_white,   Σ_i = A_i Σ_{i−1} A_iᵀ + B_i W_i B_iᵀ,
//! δω_i = Rᵀδω_{i−1} + z δq̇_i,   δω̇_i = Rᵀδω̇_{i−1} + (Rᵀδω_{i−1}) × z q̇_i + (Rᵀω_{i−1}) × z δq̇_i + z δq̈_i,
//! ```
//!
//! with `δq̈_i` including the upstream part `m_iᵀ e_{i−1}` (in `A_i`).
//!
//! # Admissible poses ([`Mounting`])
//! A sensor point `x` on link i is admissible when `|x| ≤ reach` (from the link frame's
//! origin), its distance from joint i's axis (the frame's z axis: a sensor there has no lever
//! for its own joint's q̈) and from the next joint's axis (through `^ip_{i+1}` along
//! `R₀_{i+1} z`; none for the last link) is at least `axis_margin`. Orientation: the default
//! convention, `SensorPose::from_position(x, 0)` (the noise is isotropic, so it barely matters).
//!
//! # Search ([`optimise`])
//! Seeded coordinate descent from the default layout: candidate points on spherical shells
//! (a Fibonacci sphere of directions, radii up to the reach, randomly turned per link and
//! shell by the seed), only admissible ones; each sweep goes over the links 1 → n, trying every
//! candidate of one link with the others fixed and keeping the best; sweeps repeat until none
//! improves; then (`ekf`) a pattern search (±step along x, y, z, the step halved down to 2 mm)
//! polishes every link. For `ekf_full`, whose full-chain Riccati costs ~100× the chain
//! model's, the descent runs first on [`EKF_FULL_COARSE_MOTIONS`] motions over every candidate,
//! then on the search motions over each link's [`EKF_FULL_FINE_CANDIDATES`] best candidates of
//! the last coarse sweep (Table I: 19 s instead of 85 s, the objective 0.3 % higher). The
//! objective is the mean of the predicted q̈ variances over the joints.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

pub mod riccati;

use std::fmt;
use std::str::FromStr;

use estimator::EstimatorConfig;
use estimator::discrete::{process_noise, transition};
use estimator::ekf_full::{EkfFull, EkfFullParams, FullLink};
use kinematics::{JointFrame, SensorPose};
use nalgebra::{DMatrix, Matrix2, Matrix3, SMatrix, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Why a placement could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// No point of link `link` satisfies the mounting constraints.
    #[error(
        "link {link} ({name}): no admissible sensor pose within {reach} m of the link frame's origin \
         at least {margin} m off joint {joint}'s axis{next} (the link is too short for the reach; \
         give a larger --reach)",
        link = .link + 1, joint = .link + 1,
        next = if *.has_next { " and the next joint's axis" } else { "" }
    )]
    NoAdmissiblePose {
        /// Link, 0-based.
        link: usize,
        /// Its name.
        name: String,
        /// The reach \[m\].
        reach: f64,
        /// The axis margin \[m\].
        margin: f64,
        /// Whether a next joint exists.
        has_next: bool,
    },
    /// The inputs do not fit together.
    #[error("{0}")]
    Invalid(String),
    /// The Riccati equation could not be solved.
    #[error("Riccati equation: {0}")]
    Riccati(String),
}

/// Which estimator's error is predicted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Estimator {
    /// The decentralised EKF chain (`ekf`).
    Ekf,
    /// The full-chain EKF (`ekf_full`).
    EkfFull,
}

impl Estimator {
    /// `"ekf"` or `"ekf_full"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Ekf => "ekf",
            Self::EkfFull => "ekf_full",
        }
    }
}

impl fmt::Display for Estimator {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Estimator {
    type Err = PlacementError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "ekf" => Ok(Self::Ekf),
            "ekf_full" => Ok(Self::EkfFull),
            _ => Err(PlacementError::Invalid(format!(
                "unknown estimator {s:?} (expected ekf or ekf_full)"
            ))),
        }
    }
}

/// The sensor and filter figures of the prediction (the estimators' defaults).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Estimator step \[s\].
    pub h: f64,
    /// Encoder σ \[rad\].
    pub sigma_q: f64,
    /// Accelerometer σ per axis \[m/s²\].
    pub sigma_a: f64,
    /// Encoder lag τ \[s\].
    pub encoder_lag: f64,
    /// Accelerometer delay δ \[s\].
    pub accel_delay: f64,
    /// Snap density of `ekf`.
    pub snap_ekf: f64,
    /// Snap density of `ekf_full`.
    pub snap_full: f64,
}

impl Noise {
    /// The figures of an estimator configuration at step `h`.
    #[must_use]
    pub fn from_config(c: &EstimatorConfig, h: f64) -> Self {
        Self {
            h,
            sigma_q: c.sigma_q,
            sigma_a: c.sigma_a,
            encoder_lag: c.encoder_lag,
            accel_delay: c.accelerometer_delay,
            snap_ekf: c.snap_density,
            snap_full: c.ekf_full_snap_density,
        }
    }
}

impl Default for Noise {
    fn default() -> Self {
        Self::from_config(&EstimatorConfig::default(), 1e-3)
    }
}

/// One joint's range of motion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointRange {
    /// Lower position limit \[rad\].
    pub lower: f64,
    /// Upper position limit \[rad\].
    pub upper: f64,
    /// Velocity limit \[rad/s\].
    pub velocity: f64,
    /// Acceleration limit \[rad/s²\].
    pub acceleration: f64,
}

/// The robot as the placement sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    /// Joint frames 1..n.
    pub joints: Vec<JointFrame>,
    /// Ranges of motion 1..n.
    pub ranges: Vec<JointRange>,
    /// Gravity in the base frame \[m/s²\].
    pub gravity: Vector3<f64>,
    /// Link names 1..n (for messages).
    pub link_names: Vec<String>,
}

impl Robot {
    /// The number of joints n.
    #[must_use]
    pub fn n(&self) -> usize {
        self.joints.len()
    }

    /// `^ip_{i+1}` (zero for the last link).
    #[must_use]
    pub fn next_origin(&self, i: usize) -> Vector3<f64> {
        self.joints
            .get(i + 1)
            .map_or_else(Vector3::zeros, JointFrame::origin)
    }

    /// The next joint's axis in frame i: `(point, unit direction)`; `None` for the last link.
    #[must_use]
    pub fn next_axis(&self, i: usize) -> Option<(Vector3<f64>, Vector3<f64>)> {
        self.joints
            .get(i + 1)
            .map(|j| (j.origin(), j.fixed_rotation() * Vector3::z()))
    }

    fn check(&self) -> Result<(), PlacementError> {
        let n = self.n();
        if n == 0 || n > estimator::MAX_JOINTS {
            return Err(PlacementError::Invalid(format!(
                "{n} joints (expected 1 ..= {})",
                estimator::MAX_JOINTS
            )));
        }
        if self.ranges.len() != n || self.link_names.len() != n {
            return Err(PlacementError::Invalid(format!(
                "{} ranges and {} link names for {n} joints",
                self.ranges.len(),
                self.link_names.len()
            )));
        }
        Ok(())
    }
}

/// The mounting constraints (module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Mounting {
    /// Largest distance of the sensor point from the link frame's origin \[m\].
    pub reach: f64,
    /// Smallest distance from the link's own and the next joint's axis \[m\].
    pub axis_margin: f64,
}

impl Default for Mounting {
    fn default() -> Self {
        Self {
            reach: 0.4,
            axis_margin: 0.03,
        }
    }
}

/// Why a point is not admissible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Inadmissible {
    /// Farther than the reach from the link frame's origin (the distance).
    OutOfReach(f64),
    /// Closer than the margin to the link's own joint axis (the distance).
    OnOwnAxis(f64),
    /// Closer than the margin to the next joint's axis (the distance).
    OnNextAxis(f64),
}

/// Distance of `x` from the line through `p` along the unit vector `u`.
#[must_use]
pub fn distance_to_axis(x: &Vector3<f64>, p: &Vector3<f64>, u: &Vector3<f64>) -> f64 {
    (x - p).cross(u).norm()
}

impl Mounting {
    /// Whether `x` is an admissible point on link `i` of `robot` (module doc).
    ///
    /// # Errors
    /// The first constraint `x` breaks.
    pub fn check(&self, robot: &Robot, i: usize, x: &Vector3<f64>) -> Result<(), Inadmissible> {
        let r = x.norm();
        if r > self.reach {
            return Err(Inadmissible::OutOfReach(r));
        }
        let own = distance_to_axis(x, &Vector3::zeros(), &Vector3::z());
        if own < self.axis_margin {
            return Err(Inadmissible::OnOwnAxis(own));
        }
        if let Some((p, u)) = robot.next_axis(i) {
            let d = distance_to_axis(x, &p, &u);
            if d < self.axis_margin {
                return Err(Inadmissible::OnNextAxis(d));
            }
        }
        Ok(())
    }
}

/// One sampled configuration and motion of the whole chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    /// Positions \[rad\].
    pub q: Vec<f64>,
    /// Velocities \[rad/s\].
    pub qd: Vec<f64>,
    /// Accelerations \[rad/s²\].
    pub qdd: Vec<f64>,
}

/// `count` motions, seeded: `q` uniform within the position limits less 10 % of the range at
/// each end, `q̇` uniform within ±½ the velocity limit, `q̈` within ±½ the acceleration limit.
#[must_use]
pub fn sample_motions(ranges: &[JointRange], count: usize, seed: u64) -> Vec<Motion> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let mut m = Motion {
                q: Vec::new(),
                qd: Vec::new(),
                qdd: Vec::new(),
            };
            for r in ranges {
                let span = r.upper - r.lower;
                let (lo, hi) = (r.lower + 0.1 * span, r.upper - 0.1 * span);
                m.q.push(lo + (hi - lo) * rng.random::<f64>());
                m.qd.push(r.velocity * (rng.random::<f64>() - 0.5));
                m.qdd.push(r.acceleration * (rng.random::<f64>() - 0.5));
            }
            m
        })
        .collect()
}

/// `(ω, ω̇, a)` handed from link i−1 to link i (frame i−1; `a` the specific force at joint i's
/// origin).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Message {
    w: Vector3<f64>,
    wd: Vector3<f64>,
    a: Vector3<f64>,
}

/// Link i's `(ω_i, ω̇_i, ^iR_{i−1})` and the specific force at the point `x` (frame i), eqs.
/// 3, 3b, 3c, from the message of link i−1.
fn link_at(
    joint: &JointFrame,
    msg: &Message,
    q: f64,
    qd: f64,
    qdd: f64,
    x: &Vector3<f64>,
) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let r = joint.rotation(q);
    let w = r.inverse_transform_vector(&msg.w);
    let wd = r.inverse_transform_vector(&msg.wd);
    let al = r.inverse_transform_vector(&msg.a);
    let z = Vector3::z();
    let omega = w + z * qd;
    let omega_dot = wd + w.cross(&z) * qd + z * qdd;
    let a = al + omega_dot.cross(x) + omega.cross(&omega.cross(x));
    (omega, omega_dot, a)
}

/// The true messages into links 0..n at a motion (message k is what link k receives).
fn true_messages(robot: &Robot, m: &Motion) -> Vec<Message> {
    let mut out = Vec::with_capacity(robot.n());
    let mut msg = Message {
        w: Vector3::zeros(),
        wd: Vector3::zeros(),
        a: -robot.gravity,
    };
    for i in 0..robot.n() {
        out.push(msg);
        let xv = robot.next_origin(i);
        let (w, wd, a) = link_at(&robot.joints[i], &msg, m.q[i], m.qd[i], m.qdd[i], &xv);
        msg = Message { w, wd, a };
    }
    out
}

/// The predictor of the q̈ errors for one robot, estimator and set of sampled motions.
#[derive(Debug, Clone)]
pub struct Predictor {
    robot: Robot,
    noise: Noise,
    estimator: Estimator,
    motions: Vec<Motion>,
    messages: Vec<Vec<Message>>,
}

/// The white part of joint i's filter at one motion: the posterior covariance of `(q̇, q̈)`.
type White = Matrix2<f64>;

impl Predictor {
    /// A predictor over `motions`.
    ///
    /// # Errors
    /// [`PlacementError::Invalid`] for an inconsistent robot or motions of another length.
    pub fn new(
        robot: Robot,
        noise: Noise,
        estimator: Estimator,
        motions: Vec<Motion>,
    ) -> Result<Self, PlacementError> {
        robot.check()?;
        if motions.is_empty() || motions.iter().any(|m| m.q.len() != robot.n()) {
            return Err(PlacementError::Invalid(
                "no motions, or motions of another joint count".into(),
            ));
        }
        let messages = motions.iter().map(|m| true_messages(&robot, m)).collect();
        Ok(Self {
            robot,
            noise,
            estimator,
            motions,
            messages,
        })
    }

    /// The robot.
    #[must_use]
    pub fn robot(&self) -> &Robot {
        &self.robot
    }

    /// The estimator predicted.
    #[must_use]
    pub fn estimator(&self) -> Estimator {
        self.estimator
    }

    /// The number of sampled motions.
    #[must_use]
    pub fn motion_count(&self) -> usize {
        self.motions.len()
    }

    /// A predictor of the same robot and model on the first `count` motions only.
    #[must_use]
    pub fn subset(&self, count: usize) -> Self {
        let k = count.clamp(1, self.motions.len());
        Self {
            robot: self.robot.clone(),
            noise: self.noise,
            estimator: self.estimator,
            motions: self.motions[..k].to_vec(),
            messages: self.messages[..k].to_vec(),
        }
    }

    /// The predicted q̈ σ of every joint for the sensor points `x_s` (link frames) \[rad/s²\]:
    /// RMS over the motions of the module doc's model.
    ///
    /// # Errors
    /// [`PlacementError::Invalid`] for a layout of another length; a Riccati failure.
    pub fn predict(&self, x_s: &[Vector3<f64>]) -> Result<Vec<f64>, PlacementError> {
        if x_s.len() != self.robot.n() {
            return Err(PlacementError::Invalid(format!(
                "{} sensor points for {} links",
                x_s.len(),
                self.robot.n()
            )));
        }
        match self.estimator {
            Estimator::Ekf => {
                let whites = (0..self.robot.n())
                    .map(|i| self.whites(i, &x_s[i]))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(self.chain_sigma(x_s, &whites))
            }
            Estimator::EkfFull => self.full_sigma(x_s),
        }
    }

    /// The own-variable Jacobian `∂a(x)/∂(q_i, q̇_i, q̈_i)` of link i at motion k (frame i).
    fn own_jacobian(&self, k: usize, i: usize, x: &Vector3<f64>) -> Matrix3<f64> {
        let m = &self.motions[k];
        let msg = &self.messages[k][i];
        let j = &self.robot.joints[i];
        let base = [m.q[i], m.qd[i], m.qdd[i]];
        let mut jac = Matrix3::zeros();
        for v in 0..3 {
            let eps = 1e-5;
            let mut p = base;
            let mut n = base;
            p[v] += eps;
            n[v] -= eps;
            let ap = link_at(j, msg, p[0], p[1], p[2], x).2;
            let an = link_at(j, msg, n[0], n[1], n[2], x).2;
            jac.set_column(v, &((ap - an) / (2.0 * eps)));
        }
        jac
    }

    /// The white part (module doc) of joint i with the sensor at `x`, at every motion.
    fn whites(&self, i: usize, x: &Vector3<f64>) -> Result<Vec<White>, PlacementError> {
        let nz = &self.noise;
        let f = DMatrix::from_column_slice(4, 4, transition::<4>(nz.h).as_slice());
        let q = DMatrix::from_column_slice(4, 4, process_noise::<4>(nz.h, nz.snap_ekf).as_slice());
        let fb = transition::<4>(-nz.accel_delay);
        let tau = nz.encoder_lag;
        let ra = if i == 0 {
            nz.sigma_a.powi(2)
        } else {
            2.0 * nz.sigma_a.powi(2)
        };
        let r = [nz.sigma_q.powi(2), ra, ra, ra];
        let d = riccati::constant_jerk_scaling(1, nz.h);
        (0..self.motions.len())
            .map(|k| {
                let jac = self.own_jacobian(k, i, x);
                let mut h = DMatrix::zeros(4, 4);
                for (c, v) in [1.0, -tau, tau * tau, -tau * tau * tau].iter().enumerate() {
                    h[(0, c)] = *v;
                }
                // Chain rule through x_δ = F(−δ) x.
                for a in 0..3 {
                    for c in 0..4 {
                        let mut s = 0.0;
                        for v in 0..3 {
                            s += jac[(a, v)] * fb[(v, c)];
                        }
                        h[(1 + a, c)] = s;
                    }
                }
                let (fs, qs, hs) = riccati::scale(&d, &f, &q, &h);
                let (_, post) = riccati::steady_state(&fs, &qs, &hs, &r)?;
                let p = riccati::unscale(&d, &post);
                Ok(Matrix2::new(p[(1, 1)], p[(1, 2)], p[(2, 1)], p[(2, 2)]))
            })
            .collect()
    }

    /// The chain's q̈ σ from the white parts (per link, per motion) and the upstream
    /// propagation (module doc).
    fn chain_sigma(&self, x_s: &[Vector3<f64>], whites: &[Vec<White>]) -> Vec<f64> {
        let n = self.robot.n();
        let mut acc = vec![0.0; n];
        let z = Vector3::z();
        for (k, m) in self.motions.iter().enumerate() {
            let mut sigma = SMatrix::<f64, 6, 6>::zeros();
            for i in 0..n {
                let joint = &self.robot.joints[i];
                let msg = &self.messages[k][i];
                let w = &whites[i][k];
                let mut var = w[(1, 1)];
                let mut mrow = SMatrix::<f64, 1, 6>::zeros();
                if i > 0 {
                    // The reading of sensor i−1 (true) and the virtual sensor built from it.
                    let prev = &self.messages[k][i - 1];
                    let jp = &self.robot.joints[i - 1];
                    let xs_prev = x_s[i - 1];
                    let a_prev =
                        link_at(jp, prev, m.q[i - 1], m.qd[i - 1], m.qdd[i - 1], &xs_prev).2;
                    let lever = self.robot.next_origin(i - 1) - xs_prev;
                    let reading = |w1: &Vector3<f64>, wd1: &Vector3<f64>| {
                        let av = a_prev + wd1.cross(&lever) + w1.cross(&w1.cross(&lever));
                        let msg = Message {
                            w: *w1,
                            wd: *wd1,
                            a: av,
                        };
                        link_at(joint, &msg, m.q[i], m.qd[i], m.qdd[i], &x_s[i]).2
                    };
                    let mut jup = SMatrix::<f64, 3, 6>::zeros();
                    let eps = 1e-4;
                    for v in 0..6 {
                        let mut dw = Vector3::zeros();
                        let mut dwd = Vector3::zeros();
                        if v < 3 {
                            dw[v] = eps;
                        } else {
                            dwd[v - 3] = eps;
                        }
                        let ap = reading(&(msg.w + dw), &(msg.wd + dwd));
                        let an = reading(&(msg.w - dw), &(msg.wd - dwd));
                        jup.set_column(v, &((ap - an) / (2.0 * eps)));
                    }
                    let hq = z.cross(&x_s[i]);
                    let h2 = hq.norm_squared().max(1e-12);
                    mrow = -(hq.transpose() * jup) / h2;
                    var += (mrow * sigma * mrow.transpose())[(0, 0)];
                }
                acc[i] += var;
                // Propagate (δω, δω̇) to link i.
                let r = joint.rotation(m.q[i]);
                let rt = r.inverse().into_inner();
                let w_in = rt * msg.w;
                let mut a6 = SMatrix::<f64, 6, 6>::zeros();
                a6.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
                a6.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
                // (Rᵀδω) × z q̇_i = −q̇_i [z]× Rᵀ δω.
                let zx = z.cross_matrix();
                a6.fixed_view_mut::<3, 3>(3, 0)
                    .copy_from(&(-zx * rt * m.qd[i]));
                // δq̈_i's upstream part along z.
                let zm = SMatrix::<f64, 3, 1>::from_column_slice(z.as_slice()) * mrow;
                let mut low = a6.fixed_view::<3, 6>(3, 0).into_owned();
                low += zm;
                a6.fixed_view_mut::<3, 6>(3, 0).copy_from(&low);
                let mut b = SMatrix::<f64, 6, 2>::zeros();
                b.fixed_view_mut::<3, 1>(0, 0).copy_from(&z);
                b.fixed_view_mut::<3, 1>(3, 0).copy_from(&w_in.cross(&z));
                b.fixed_view_mut::<3, 1>(3, 1).copy_from(&z);
                sigma = a6 * sigma * a6.transpose() + b * w * b.transpose();
            }
        }
        let count = self.motions.len() as f64;
        acc.into_iter().map(|v| (v / count).sqrt()).collect()
    }

    /// `ekf_full`'s q̈ σ (module doc).
    fn full_sigma(&self, x_s: &[Vector3<f64>]) -> Result<Vec<f64>, PlacementError> {
        let n = self.robot.n();
        let nz = &self.noise;
        let links: Vec<FullLink> = (0..n)
            .map(|i| {
                let p = x_s[i];
                FullLink::from_joint(
                    &self.robot.joints[i],
                    self.robot.joints.get(i + 1),
                    &SensorPose::from_position([p.x, p.y, p.z], 0.0),
                )
            })
            .collect();
        let params = EkfFullParams {
            links,
            gravity: self.robot.gravity,
            sigma_q: nz.sigma_q,
            sigma_a: nz.sigma_a,
            encoder_lag: nz.encoder_lag,
            snap_density: nz.snap_full,
            bias_density: 1e-3,
            bias_states: false,
            nominal_bias: vec![Vector3::zeros(); n],
            accel_delay: nz.accel_delay,
            initial_std: [1e-3, 1.0, 10.0, 300.0, 0.3],
            gyro: None,
        };
        let filter = EkfFull::new(&params).map_err(|e| PlacementError::Invalid(e.to_string()))?;
        let ns = 4 * n;
        let f1 = transition::<4>(nz.h);
        let q1 = process_noise::<4>(nz.h, nz.snap_full);
        let mut f = DMatrix::zeros(ns, ns);
        let mut q = DMatrix::zeros(ns, ns);
        for j in 0..n {
            for r in 0..4 {
                for c in 0..4 {
                    f[(4 * j + r, 4 * j + c)] = f1[(r, c)];
                    q[(4 * j + r, 4 * j + c)] = q1[(r, c)];
                }
            }
        }
        let tau = nz.encoder_lag;
        let mut rdiag = vec![nz.sigma_q.powi(2); n];
        rdiag.extend(std::iter::repeat_n(nz.sigma_a.powi(2), 3 * n));
        let d = riccati::constant_jerk_scaling(n, nz.h);
        let mut acc = vec![0.0; n];
        for m in &self.motions {
            let mut x = vec![0.0; ns];
            for j in 0..n {
                x[4 * j] = m.q[j];
                x[4 * j + 1] = m.qd[j];
                x[4 * j + 2] = m.qdd[j];
            }
            let (_, jac) = filter.accel_model(&x);
            let mut h = DMatrix::zeros(4 * n, ns);
            for j in 0..n {
                for (c, v) in [1.0, -tau, tau * tau, -tau * tau * tau].iter().enumerate() {
                    h[(j, 4 * j + c)] = *v;
                }
            }
            h.view_mut((n, 0), (3 * n, ns)).copy_from(&jac);
            let (fs, qs, hs) = riccati::scale(&d, &f, &q, &h);
            let (_, post) = riccati::steady_state(&fs, &qs, &hs, &rdiag)?;
            let p = riccati::unscale(&d, &post);
            for j in 0..n {
                acc[j] += p[(4 * j + 2, 4 * j + 2)];
            }
        }
        let count = self.motions.len() as f64;
        Ok(acc.into_iter().map(|v| (v / count).sqrt()).collect())
    }
}

/// The objective: the mean predicted q̈ variance over the joints.
#[must_use]
pub fn objective(sigma: &[f64]) -> f64 {
    sigma.iter().map(|s| s * s).sum::<f64>() / sigma.len().max(1) as f64
}

/// Motions of `ekf_full`'s coarse search stage (see [`optimise`]).
pub const EKF_FULL_COARSE_MOTIONS: usize = 3;
/// Candidates per link of `ekf_full`'s fine search stage (see [`optimise`]).
pub const EKF_FULL_FINE_CANDIDATES: usize = 24;

/// Settings of [`optimise`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SearchOptions {
    /// Directions per spherical shell.
    pub directions: usize,
    /// Shells (radii evenly spaced up to the reach).
    pub shells: usize,
    /// Largest number of coordinate-descent sweeps.
    pub sweeps: usize,
    /// Motions used inside the search (the report predicts on all of them).
    pub search_motions: usize,
    /// Seed of the candidate sets.
    pub seed: u64,
}

impl Default for SearchOptions {
    fn default() -> Self {
        Self {
            directions: 64,
            shells: 6,
            sweeps: 4,
            search_motions: 12,
            seed: 14,
        }
    }
}

/// The outcome of [`optimise`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Placement {
    /// The optimised sensor points, link 1..n (frame i) \[m\].
    pub points: Vec<[f64; 3]>,
    /// The start points (the default layout, or its nearest admissible candidate).
    pub start: Vec<[f64; 3]>,
    /// Predicted q̈ σ per joint at the start layout \[rad/s²\].
    pub predicted_start: Vec<f64>,
    /// Predicted q̈ σ per joint at the optimised layout \[rad/s²\].
    pub predicted: Vec<f64>,
    /// Candidate points per link (admissible).
    pub candidates: Vec<usize>,
    /// Layouts evaluated.
    pub evaluations: usize,
    /// Sweeps run.
    pub sweeps: usize,
}

impl Placement {
    /// The optimised poses (the default orientation convention).
    #[must_use]
    pub fn poses(&self) -> Vec<SensorPose> {
        self.points
            .iter()
            .map(|p| SensorPose::from_position(*p, 0.0))
            .collect()
    }
}

/// The admissible candidate points of link i (module doc), seeded.
///
/// # Errors
/// [`PlacementError::NoAdmissiblePose`] when there is none.
pub fn candidates(
    robot: &Robot,
    mounting: &Mounting,
    i: usize,
    opts: &SearchOptions,
) -> Result<Vec<Vector3<f64>>, PlacementError> {
    let mut rng = ChaCha8Rng::seed_from_u64(
        opts.seed ^ (0x9e37_79b9_7f4a_7c15_u64.wrapping_mul(i as u64 + 1)),
    );
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let nd = opts.directions.max(4);
    let mut out = Vec::new();
    for s in 0..opts.shells.max(1) {
        let radius = mounting.reach * (s + 1) as f64 / opts.shells.max(1) as f64;
        let turn = rng.random::<f64>() * std::f64::consts::TAU;
        let tilt = rng.random::<f64>() * 2.0 - 1.0;
        for k in 0..nd {
            let zc = 1.0 - 2.0 * (k as f64 + 0.5) / nd as f64;
            let rho = (1.0 - zc * zc).sqrt();
            let phi = golden * k as f64 + turn;
            let dir = Vector3::new(rho * phi.cos(), rho * phi.sin(), zc);
            // Turn the sphere about x by the tilt, so that the shells do not line up.
            let (sa, ca) = (tilt * std::f64::consts::PI).sin_cos();
            let dir = Vector3::new(dir.x, ca * dir.y - sa * dir.z, sa * dir.y + ca * dir.z);
            let x = dir * radius * (1.0 - 1e-9);
            if mounting.check(robot, i, &x).is_ok() {
                out.push(x);
            }
        }
    }
    if out.is_empty() {
        return Err(PlacementError::NoAdmissiblePose {
            link: i,
            name: robot.link_names[i].clone(),
            reach: mounting.reach,
            margin: mounting.axis_margin,
            has_next: i + 1 < robot.n(),
        });
    }
    Ok(out)
}

/// The admissible sensor layout that minimises [`objective`] of the predicted q̈ σ, from
/// `start` (module doc).
///
/// # Errors
/// A link without admissible points ([`PlacementError::NoAdmissiblePose`]); a start of
/// another length; a Riccati failure.
pub fn optimise(
    predictor: &Predictor,
    mounting: &Mounting,
    start: &[Vector3<f64>],
    opts: &SearchOptions,
) -> Result<Placement, PlacementError> {
    let robot = predictor.robot();
    let n = robot.n();
    if start.len() != n {
        return Err(PlacementError::Invalid(format!(
            "{} start points for {n} links",
            start.len()
        )));
    }
    let cands = (0..n)
        .map(|i| candidates(robot, mounting, i, opts))
        .collect::<Result<Vec<_>, _>>()?;
    let search = predictor.subset(opts.search_motions);
    // Start: the given point if admissible, else the nearest admissible candidate.
    let mut x: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            if mounting.check(robot, i, &start[i]).is_ok() {
                start[i]
            } else {
                *cands[i]
                    .iter()
                    .min_by(|a, b| (*a - start[i]).norm().total_cmp(&(*b - start[i]).norm()))
                    .unwrap_or(&cands[i][0])
            }
        })
        .collect();
    let start_points = x.clone();
    let mut evaluations = 0;
    let mut sweeps = 0;
    match predictor.estimator() {
        Estimator::Ekf => {
            // White parts cached per link and candidate (they depend on that link's point only).
            let cand_whites = (0..n)
                .map(|i| {
                    cands[i]
                        .iter()
                        .map(|c| search.whites(i, c))
                        .collect::<Result<Vec<_>, _>>()
                })
                .collect::<Result<Vec<_>, _>>()?;
            let mut whites = (0..n)
                .map(|i| search.whites(i, &x[i]))
                .collect::<Result<Vec<_>, _>>()?;
            let mut best = objective(&search.chain_sigma(&x, &whites));
            evaluations += 1;
            for _ in 0..opts.sweeps.max(1) {
                sweeps += 1;
                let mut improved = false;
                for i in 0..n {
                    let keep = (x[i], whites[i].clone());
                    let mut choice = None;
                    for (c, cand) in cands[i].iter().enumerate() {
                        x[i] = *cand;
                        whites[i].clone_from(&cand_whites[i][c]);
                        let j = objective(&search.chain_sigma(&x, &whites));
                        evaluations += 1;
                        if j < best * (1.0 - 1e-9) {
                            best = j;
                            choice = Some(c);
                        }
                    }
                    match choice {
                        Some(c) => {
                            x[i] = cands[i][c];
                            whites[i].clone_from(&cand_whites[i][c]);
                            improved = true;
                        }
                        None => {
                            x[i] = keep.0;
                            whites[i] = keep.1;
                        }
                    }
                }
                if !improved {
                    break;
                }
            }
            // Pattern search.
            let mut step = mounting.reach / opts.shells.max(1) as f64 / 2.0;
            while step >= 2e-3 {
                let mut moved = true;
                while moved {
                    moved = false;
                    for i in 0..n {
                        for axis in 0..3 {
                            for sign in [1.0, -1.0] {
                                let mut y = x[i];
                                y[axis] += sign * step;
                                if mounting.check(robot, i, &y).is_err() {
                                    continue;
                                }
                                let keep = (x[i], whites[i].clone());
                                x[i] = y;
                                whites[i] = search.whites(i, &y)?;
                                let j = objective(&search.chain_sigma(&x, &whites));
                                evaluations += 1;
                                if j < best * (1.0 - 1e-9) {
                                    best = j;
                                    moved = true;
                                } else {
                                    x[i] = keep.0;
                                    whites[i] = keep.1;
                                }
                            }
                        }
                    }
                }
                step /= 2.0;
            }
        }
        Estimator::EkfFull => {
            // Coarse: coordinate descent on EKF_FULL_COARSE_MOTIONS motions over every
            // candidate, scoring each link's candidates in the last sweep; fine: descent on
            // the search motions over each link's EKF_FULL_FINE_CANDIDATES best (and the
            // current point). The full-chain Riccati is ~100× the chain model's cost.
            let coarse = predictor.subset(EKF_FULL_COARSE_MOTIONS.min(opts.search_motions));
            let mut best = objective(&coarse.predict(&x)?);
            evaluations += 1;
            let mut scores: Vec<Vec<f64>> =
                cands.iter().map(|c| vec![f64::INFINITY; c.len()]).collect();
            for _ in 0..opts.sweeps.max(1) {
                sweeps += 1;
                let mut improved = false;
                for i in 0..n {
                    let keep = x[i];
                    let mut choice = None;
                    for (c, cand) in cands[i].iter().enumerate() {
                        x[i] = *cand;
                        let j = objective(&coarse.predict(&x)?);
                        scores[i][c] = j;
                        evaluations += 1;
                        if j < best * (1.0 - 1e-9) {
                            best = j;
                            choice = Some(*cand);
                        }
                    }
                    x[i] = choice.unwrap_or(keep);
                    improved |= choice.is_some();
                }
                if !improved {
                    break;
                }
            }
            let fine: Vec<Vec<Vector3<f64>>> = (0..n)
                .map(|i| {
                    let mut order: Vec<usize> = (0..cands[i].len()).collect();
                    order.sort_by(|&a, &b| scores[i][a].total_cmp(&scores[i][b]));
                    order
                        .iter()
                        .take(EKF_FULL_FINE_CANDIDATES)
                        .map(|&c| cands[i][c])
                        .collect()
                })
                .collect();
            let mut best = objective(&search.predict(&x)?);
            evaluations += 1;
            for _ in 0..opts.sweeps.max(1) {
                sweeps += 1;
                let mut improved = false;
                for i in 0..n {
                    let keep = x[i];
                    let mut choice = None;
                    for cand in &fine[i] {
                        x[i] = *cand;
                        let j = objective(&search.predict(&x)?);
                        evaluations += 1;
                        if j < best * (1.0 - 1e-9) {
                            best = j;
                            choice = Some(*cand);
                        }
                    }
                    x[i] = choice.unwrap_or(keep);
                    improved |= choice.is_some();
                }
                if !improved {
                    break;
                }
            }
        }
    }
    let to_arr = |v: &[Vector3<f64>]| v.iter().map(|p| [p.x, p.y, p.z]).collect::<Vec<_>>();
    Ok(Placement {
        predicted_start: predictor.predict(&start_points)?,
        predicted: predictor.predict(&x)?,
        points: to_arr(&x),
        start: to_arr(&start_points),
        candidates: cands.iter().map(Vec::len).collect(),
        evaluations,
        sweeps,
    })
}
