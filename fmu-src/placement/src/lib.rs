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
//! A layout puts a sensor on some links ([`Predictor::predict_layout`]: `None` for a link
//! without one, `estimator::EstimatorConfig::sensor_mounted`); no sensor at all is the
//! encoder-only KF ([`Predictor::predict_kf`]).
//!
//! **`ekf_full`** ([`Estimator::EkfFull`]): the full-chain EKF's measurement model is
//! linearised at the sample with its exact chain Jacobian
//! (`estimator::ekf_full::EkfFull::accel_model`, the delay included); the DARE of the `4n`
//! kinematic states with every encoder row (σ_q²) and every axis of every *mounted*
//! accelerometer (σ_a²; a link without a sensor has no rows) is solved to steady state
//! ([`riccati`]), the joints beyond the last sensor with the KF's snap density (as the
//! estimator runs them); the predicted q̈ σ of joint i is the square root of its q̈ diagonal
//! entry of the posterior covariance: the filter's own claim, its model taken as the truth.
//! (The bias states are left out: their random walk is slow against the 1–6 Hz motion and they
//! take almost nothing from q̈.)
//!
//! **`ekf`** ([`Estimator::Ekf`], the decentralised chain; `filter.rs`): the error of the
//! filter as it runs, not of an ideal one. Joint i's filter sees its encoder and its own
//! accelerometer through the reading's Jacobian by its own `(q_i, q̇_i, q̈_i)` (central
//! differences of the link recursion, eqs. 3, 3b, 3c; with the delay), and takes the incoming
//! message `(ω_{i−1}, ω̇_{i−1}, a_{i−1})` as known. Its steady-state gain `K_i` is the one of
//! the noise it *assumes*: `σ_a² + κ (var a + |X_S|² (var ω̇ + 4|ω_i|² var ω))` per axis with the
//! message's variances as the chain hands them on (`METHOD.md` §4.6) and `κ` =
//! `virtual_sensor_variance_scale`, or downstream of a link without a sensor the fallback scale
//! (`fault_detection.fallback_variance_scale`, 10 against 0.3: the EKF then leans on its
//! encoder). A joint without a sensor runs on its encoder alone with the KF's snap density and
//! hands on the model-based message (`a` moved over `^iX_v` from the incoming one). The true
//! errors: the reading's own white noise (`σ_a²`, `2σ_a²` when an upstream sensor's noise rides
//! in on the virtual sensor of eq. 4), the encoder's, the motion's snap (the KF's density
//! `kf_snap_density` for every joint: one truth, the KF's own tuning on the study), and the
//! message's error `e_{i−1} = (δω, δω̇, δa)` (9, frame i−1), a linear map of the upstream
//! joints' posterior `(δq̇, δq̈)` (taken back by `δ`):
//!
//! ```text
//! δω_i = Rᵀδω_{i−1} + z δq̇_i,   δω̇_i = Rᵀδω̇_{i−1} + (Rᵀδω_{i−1}) × z q̇_i + (Rᵀω_{i−1}) × z δq̇_i + z δq̈_i,
//! δa_i = L(ω_i, ℓ) (δω_i, δω̇_i) [+ Rᵀδa_{i−1} without a sensor],   ℓ = X_v − X_S (without: X_v),
//! ```
//!
//! which enters joint i's update as `K_i J_up e_{i−1}` (`J_up` = ∂ reading / ∂ message). The
//! stacked posterior errors `E` of all joints then follow `E_k = (I − C)⁻¹ (Ψ E_{k−1} + noise)`
//! (`Ψ` = blocks `(I − K_i H_i) F`, `C` the strictly lower coupling), and their steady-state
//! covariance solves the discrete Lyapunov equation `Σ = Φ Σ Φᵀ + N` (doubling); the predicted
//! q̈ σ of joint i is the square root of its q̈ entry.
//!
//! # Admissible poses ([`Mounting`])
//! A sensor point `x` on link i is admissible when `|x| ≤ reach` (from the link frame's
//! origin), its distance from joint i's axis (the frame's z axis: a sensor there has no lever
//! for its own joint's q̈) and from the next joint's axis (through `^ip_{i+1}` along
//! `R₀_{i+1} z`; none for the last link) is at least `axis_margin`. Orientation: the default
//! convention, `SensorPose::from_position(x, 0)` (the noise is isotropic, so it barely matters).
//! Only the links that carry a sensor need admissible points ([`optimise_links`]).
//!
//! **Collision geometry** ([`Robot::collision`], the URDF's `<collision>` boxes, cylinders and
//! spheres in frame i, and its STL meshes once read, `robot::collision`, `robot::mesh`): on a
//! link that has primitives or read meshes (both "primitives" below), a point is also
//! admissible only if it is inside none of them (signed distance ≥ −[`SURFACE_TOLERANCE`]) and
//! within `bracket` of the nearest one's surface (signed distance ≤ `bracket` +
//! [`SURFACE_TOLERANCE`]): on the link's surface or on a bracket at most that long. A link with
//! only meshes that were not read, or without collision geometry, keeps the reach and axis
//! rule alone
//! ([`Robot::surface_rule`] says which applied).
//!
//! # Search ([`optimise`], [`optimise_links`])
//! Seeded coordinate descent from the default layout over the links that carry a sensor:
//! candidate points on spherical shells (a Fibonacci sphere of directions, radii up to the
//! reach, randomly turned per link and shell by the seed; on a link with collision primitives
//! instead points on each primitive's surface offset outward by 0 … `bracket`: the nearest
//! surface point of each direction of a Fibonacci sphere around the primitive, moved along the
//! outward normal; on a read mesh, area-weighted random points of its triangles moved along
//! the face normal), only admissible ones; each sweep
//! goes over the links 1 → n, trying every candidate of one link with the others fixed and
//! keeping the best; sweeps repeat until none improves. The descent runs first on
//! [`COARSE_MOTIONS`] motions over every candidate, then on the search motions over each link's
//! [`FINE_CANDIDATES`] best candidates of the last coarse sweep; then (`ekf`) a pattern search
//! (±step along x, y, z, the step halved down to 2 mm) polishes every link. The objective is
//! the mean of the predicted q̈ variances over the joints. Table I, 7 links: 12 s (`ekf`), 17 s
//! (`ekf_full`) on one core.
//!
//! # Which sensors matter most ([`rank_links`])
//! A greedy forward selection over the placed sensors at their optimised poses: from no sensor
//! (the KF), each step adds the link whose sensor lowers the objective most.
#![forbid(unsafe_code)]
#![deny(missing_docs)]
// Numerical code indexes several parallel per-joint arrays with one index.
#![allow(clippy::needless_range_loop)]

mod filter;
pub mod riccati;

use std::fmt;
use std::str::FromStr;

use estimator::EstimatorConfig;
use estimator::discrete::{process_noise, transition};
use estimator::ekf_full::{EkfFull, EkfFullParams, FullLink};
use kinematics::{JointFrame, SensorPose};
use nalgebra::{DMatrix, Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
pub use robot::collision::{CollisionShape, Geometry};
use serde::{Deserialize, Serialize};

/// Why a placement could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlacementError {
    /// No point of link `link` satisfies the mounting constraints.
    #[error(
        "link {link} ({name}): no admissible sensor pose within {reach} m of the link frame's origin \
         at least {margin} m off joint {joint}'s axis{next}{surface} (the link is too short for the reach; \
         give a larger --reach{more})",
        link = .link + 1, joint = .link + 1,
        next = if *.has_next { " and the next joint's axis" } else { "" },
        surface = match .bracket {
            Some(b) => format!(", outside its collision primitives and within {b} m of their surface"),
            None => String::new(),
        },
        more = if .bracket.is_some() { " or --bracket" } else { "" }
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
        /// The bracket \[m\] when the link has collision primitives (the surface rule applied).
        bracket: Option<f64>,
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
    /// Snap density of the encoder-only KF (`kf`), which a joint without a sensor runs with.
    pub snap_kf: f64,
    /// `ekf`'s factor on the upstream variances in a reading's assumed noise
    /// (`virtual_sensor_variance_scale`).
    pub virtual_scale: f64,
    /// The same factor downstream of a link whose reading is not used, a link without a
    /// sensor among them (`fault_detection.fallback_variance_scale`).
    pub fallback_scale: f64,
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
            snap_kf: c.kf_snap_density,
            virtual_scale: c.virtual_sensor_variance_scale,
            fallback_scale: c.fault_detection.fallback_variance_scale,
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
    /// Collision geometry per link 1..n in frame i (empty, or empty lists: none; module doc).
    pub collision: Vec<Vec<CollisionShape>>,
}

/// Tolerance of the surface rule \[m\]: a point this far inside a primitive counts as on
/// its surface (rounding), as does one this far beyond the bracket.
pub const SURFACE_TOLERANCE: f64 = 1e-9;

/// Which mounting rule applied on a link ([`Robot::surface_rule`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SurfaceRule {
    /// The link has collision primitives or read meshes: on their surface or within the
    /// bracket of it.
    Primitives {
        /// Boxes, cylinders and spheres.
        primitives: usize,
        /// Meshes that were read (surfaces like the primitives).
        #[serde(default)]
        read: usize,
        /// Meshes beside them (not read).
        meshes: usize,
    },
    /// The link's collision geometry is meshes only, none read: no surface constraint.
    MeshOnly {
        /// Meshes.
        meshes: usize,
    },
    /// No collision geometry: no surface constraint.
    NoGeometry,
}

impl fmt::Display for SurfaceRule {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Primitives {
                primitives,
                read,
                meshes,
            } => {
                if *read == 0 {
                    write!(
                        f,
                        "on or within the bracket of {primitives} collision primitive(s)"
                    )?;
                } else if *primitives == 0 {
                    write!(f, "on or within the bracket of {read} collision mesh(es)")?;
                } else {
                    write!(
                        f,
                        "on or within the bracket of {primitives} collision primitive(s) and {read} mesh(es)"
                    )?;
                }
                if *meshes > 0 {
                    write!(f, " ({meshes} mesh(es) not read)")?;
                }
                Ok(())
            }
            Self::MeshOnly { meshes } => write!(
                f,
                "collision geometry is {meshes} mesh(es) only (not read): no surface constraint"
            ),
            Self::NoGeometry => f.write_str("no collision geometry: no surface constraint"),
        }
    }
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

    /// The collision shapes of link i with a known surface: primitives (boxes, cylinders,
    /// spheres) and meshes that were read.
    pub fn primitives(&self, i: usize) -> impl Iterator<Item = &CollisionShape> {
        self.collision
            .get(i)
            .into_iter()
            .flatten()
            .filter(|c| c.has_surface())
    }

    /// Which mounting rule applies on link i (module doc).
    #[must_use]
    pub fn surface_rule(&self, i: usize) -> SurfaceRule {
        let all = self.collision.get(i).map_or(0, Vec::len);
        let surfaces = self.primitives(i).count();
        let read = self.primitives(i).filter(|c| !c.is_primitive()).count();
        let primitives = surfaces - read;
        let meshes = all - surfaces;
        if surfaces > 0 {
            SurfaceRule::Primitives {
                primitives,
                read,
                meshes,
            }
        } else if meshes > 0 {
            SurfaceRule::MeshOnly { meshes }
        } else {
            SurfaceRule::NoGeometry
        }
    }

    fn check(&self) -> Result<(), PlacementError> {
        let n = self.n();
        if n == 0 || n > estimator::MAX_JOINTS {
            return Err(PlacementError::Invalid(format!(
                "{n} joints (expected 1 ..= {})",
                estimator::MAX_JOINTS
            )));
        }
        if !self.collision.is_empty() && self.collision.len() != n {
            return Err(PlacementError::Invalid(format!(
                "collision geometry for {} links of {n}",
                self.collision.len()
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
    /// On a link with collision primitives: the largest distance from the nearest
    /// primitive's surface (a bracket) \[m\].
    pub bracket: f64,
}

impl Default for Mounting {
    fn default() -> Self {
        Self {
            reach: 0.4,
            axis_margin: 0.03,
            bracket: 0.05,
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
    /// Inside a collision primitive of the link (its index in the link's collision list, the
    /// depth \[m\]).
    InsideCollision {
        /// Index in the link's collision list.
        shape: usize,
        /// How deep inside \[m\].
        depth: f64,
    },
    /// Farther than the bracket from the nearest collision primitive's surface (its index in
    /// the link's collision list, the distance \[m\]).
    BeyondBracket {
        /// Index of the nearest primitive in the link's collision list.
        shape: usize,
        /// Distance from its surface \[m\].
        distance: f64,
    },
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
        // The surface rule, on a link with collision primitives.
        let mut nearest: Option<(usize, f64)> = None;
        for (k, c) in robot.collision.get(i).into_iter().flatten().enumerate() {
            let Some(d) = c.signed_distance(x) else {
                continue;
            };
            if d < -SURFACE_TOLERANCE {
                return Err(Inadmissible::InsideCollision {
                    shape: k,
                    depth: -d,
                });
            }
            if nearest.is_none_or(|(_, b)| d < b) {
                nearest = Some((k, d));
            }
        }
        if let Some((shape, distance)) = nearest
            && distance > self.bracket + SURFACE_TOLERANCE
        {
            return Err(Inadmissible::BeyondBracket { shape, distance });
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
        let layout: Vec<Option<Vector3<f64>>> = x_s.iter().copied().map(Some).collect();
        self.predict_layout(&layout)
    }

    /// The predicted q̈ σ of every joint with a sensor at `x_s[i]` on each link whose entry is
    /// `Some`, and none on the others (module doc, *Links without a sensor*) \[rad/s²\].
    ///
    /// # Errors
    /// [`PlacementError::Invalid`] for a layout of another length; a Riccati failure.
    pub fn predict_layout(&self, x_s: &[Option<Vector3<f64>>]) -> Result<Vec<f64>, PlacementError> {
        let n = self.robot.n();
        if x_s.len() != n {
            return Err(PlacementError::Invalid(format!(
                "{} sensor points for {n} links",
                x_s.len(),
            )));
        }
        let mounted: Vec<bool> = x_s.iter().map(Option::is_some).collect();
        let points: Vec<Vector3<f64>> = x_s
            .iter()
            .map(|p| p.unwrap_or_else(Vector3::zeros))
            .collect();
        self.sigma_of(&points, &mounted)
    }

    /// The predicted q̈ σ for the points `x_s` on the links `mounted` (the others' points are
    /// not used).
    fn sigma_of(&self, x_s: &[Vector3<f64>], mounted: &[bool]) -> Result<Vec<f64>, PlacementError> {
        match self.estimator {
            Estimator::Ekf => self.filter_sigma(x_s, mounted),
            Estimator::EkfFull => self.full_sigma(x_s, mounted),
        }
    }

    /// The predicted q̈ σ of every joint without any sensor: the encoder-only KF (`kf`).
    ///
    /// # Errors
    /// A Riccati failure.
    pub fn predict_kf(&self) -> Result<Vec<f64>, PlacementError> {
        self.predict_layout(&vec![None; self.robot.n()])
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

    /// `ekf_full`'s q̈ σ (module doc) with the sensors at `x_s` on the links `mounted`.
    fn full_sigma(
        &self,
        x_s: &[Vector3<f64>],
        mounted: &[bool],
    ) -> Result<Vec<f64>, PlacementError> {
        let n = self.robot.n();
        let nz = &self.noise;
        let links: Vec<FullLink> = (0..n)
            .map(|i| {
                // A link without a sensor has no rows: any pose will do.
                let p = if mounted[i] {
                    x_s[i]
                } else {
                    Vector3::new(0.1, 0.1, 0.1)
                };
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
        // Joints beyond the last sensor (every joint without any) are seen by no sensor: they
        // run with the KF's density, as the estimator does.
        let seen = mounted.iter().rposition(|&m| m).map_or(0, |l| l + 1);
        let q_full = process_noise::<4>(nz.h, nz.snap_full);
        let q_kf = process_noise::<4>(nz.h, nz.snap_kf);
        let mut f = DMatrix::zeros(ns, ns);
        let mut q = DMatrix::zeros(ns, ns);
        for j in 0..n {
            let q1 = if j < seen { &q_full } else { &q_kf };
            for r in 0..4 {
                for c in 0..4 {
                    f[(4 * j + r, 4 * j + c)] = f1[(r, c)];
                    q[(4 * j + r, 4 * j + c)] = q1[(r, c)];
                }
            }
        }
        let tau = nz.encoder_lag;
        let rows: Vec<usize> = (0..n).filter(|&i| mounted[i]).collect();
        let mut rdiag = vec![nz.sigma_q.powi(2); n];
        rdiag.extend(std::iter::repeat_n(nz.sigma_a.powi(2), 3 * rows.len()));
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
            let mut h = DMatrix::zeros(n + 3 * rows.len(), ns);
            for j in 0..n {
                for (c, v) in [1.0, -tau, tau * tau, -tau * tau * tau].iter().enumerate() {
                    h[(j, 4 * j + c)] = *v;
                }
            }
            for (k, &i) in rows.iter().enumerate() {
                h.view_mut((n + 3 * k, 0), (3, ns))
                    .copy_from(&jac.view((3 * i, 0), (3, ns)));
            }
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

/// Motions of the coarse search stage (see [`optimise`]).
pub const COARSE_MOTIONS: usize = 3;
/// Candidates per link of the fine search stage (see [`optimise`]).
pub const FINE_CANDIDATES: usize = 24;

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

/// The outcome of [`optimise`] / [`optimise_links`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Placement {
    /// Which links carry a sensor, link 1..n (every link for [`optimise`]).
    pub mounted: Vec<bool>,
    /// The optimised sensor points, link 1..n (frame i) \[m\]; `None` for a link without a
    /// sensor.
    pub points: Vec<Option<[f64; 3]>>,
    /// The start points (the default layout, or its nearest admissible candidate) on the same
    /// links.
    pub start: Vec<Option<[f64; 3]>>,
    /// Predicted q̈ σ per joint at the start layout \[rad/s²\].
    pub predicted_start: Vec<f64>,
    /// Predicted q̈ σ per joint at the optimised layout \[rad/s²\].
    pub predicted: Vec<f64>,
    /// Predicted q̈ σ per joint without any sensor (the encoder-only KF) \[rad/s²\].
    pub predicted_kf: Vec<f64>,
    /// Candidate points per link (admissible; 0 for a link without a sensor).
    pub candidates: Vec<usize>,
    /// Layouts evaluated.
    pub evaluations: usize,
    /// Sweeps run.
    pub sweeps: usize,
}

impl Placement {
    /// The optimised poses (the default orientation convention); `None` for a link without a
    /// sensor.
    #[must_use]
    pub fn poses(&self) -> Vec<Option<SensorPose>> {
        self.points
            .iter()
            .map(|p| p.map(|p| SensorPose::from_position(p, 0.0)))
            .collect()
    }

    /// The optimised points as a layout for [`Predictor::predict_layout`].
    #[must_use]
    pub fn layout(&self) -> Vec<Option<Vector3<f64>>> {
        self.points.iter().map(|p| p.map(Vector3::from)).collect()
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
    let primitives: Vec<&CollisionShape> = robot.primitives(i).collect();
    // On a link with collision primitives: points on each primitive's surface, offset outward
    // by 0 … bracket (the shells' count of offsets, half of them).
    let offsets = (opts.shells / 2).max(1);
    for c in &primitives {
        if let Some(mesh) = c.mesh() {
            // Area-weighted points of the triangles, along the face normal by 0 … bracket.
            for s in 0..offsets {
                let t = if offsets == 1 {
                    0.0
                } else {
                    mounting.bracket * s as f64 / (offsets - 1) as f64
                };
                for _ in 0..nd {
                    let (p, n) = mesh.sample(rng.random(), rng.random(), rng.random());
                    // The normal by the vertex order: the other side for an inward-wound face.
                    let x = c.to_frame(&(p + n * t));
                    if mounting.check(robot, i, &x).is_ok() {
                        out.push(x);
                    } else if t > 0.0 {
                        let y = c.to_frame(&(p - n * t));
                        if mounting.check(robot, i, &y).is_ok() {
                            out.push(y);
                        }
                    }
                }
            }
            continue;
        }
        let big = c.bounding_radius() + 1.0;
        for s in 0..offsets {
            let t = if offsets == 1 {
                0.0
            } else {
                mounting.bracket * s as f64 / (offsets - 1) as f64
            };
            let turn = rng.random::<f64>() * std::f64::consts::TAU;
            for k in 0..nd {
                let zc = 1.0 - 2.0 * (k as f64 + 0.5) / nd as f64;
                let rho = (1.0 - zc * zc).sqrt();
                let phi = golden * k as f64 + turn;
                let dir = Vector3::new(rho * phi.cos(), rho * phi.sin(), zc);
                // A point far outside, its nearest surface point, the outward normal there.
                let far = c.to_frame(&(dir * big));
                let Some(on) = c.closest_point(&far) else {
                    continue;
                };
                let normal = (far - on).normalize();
                let x = on + normal * t;
                if mounting.check(robot, i, &x).is_ok() {
                    out.push(x);
                }
            }
        }
    }
    // Elsewhere: spherical shells up to the reach.
    let shells = if primitives.is_empty() {
        opts.shells.max(1)
    } else {
        0
    };
    for s in 0..shells {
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
            bracket: (!primitives.is_empty()).then_some(mounting.bracket),
        });
    }
    Ok(out)
}

/// The admissible sensor layout that minimises [`objective`] of the predicted q̈ σ, from
/// `start`, with a sensor on every link (module doc): [`optimise_links`] on all links.
///
/// # Errors
/// As [`optimise_links`].
pub fn optimise(
    predictor: &Predictor,
    mounting: &Mounting,
    start: &[Vector3<f64>],
    opts: &SearchOptions,
) -> Result<Placement, PlacementError> {
    optimise_links(
        predictor,
        mounting,
        start,
        &vec![true; predictor.robot().n()],
        opts,
    )
}

/// The admissible poses of the sensors on the links `mounted` (link 1..n) that minimise
/// [`objective`] of the predicted q̈ σ, the other links without a sensor, from `start` (one
/// point per link; those of links without a sensor are not used). Only the mounted links'
/// poses are searched, and only they must have admissible points.
///
/// # Errors
/// A mounted link without admissible points ([`PlacementError::NoAdmissiblePose`]); a start
/// or `mounted` of another length, no link mounted ([`PlacementError::Invalid`]); a Riccati
/// failure.
pub fn optimise_links(
    predictor: &Predictor,
    mounting: &Mounting,
    start: &[Vector3<f64>],
    mounted: &[bool],
    opts: &SearchOptions,
) -> Result<Placement, PlacementError> {
    let robot = predictor.robot();
    let n = robot.n();
    if start.len() != n || mounted.len() != n {
        return Err(PlacementError::Invalid(format!(
            "{} start points and {} mounted flags for {n} links",
            start.len(),
            mounted.len()
        )));
    }
    if !mounted.iter().any(|&m| m) {
        return Err(PlacementError::Invalid("no link carries a sensor".into()));
    }
    let links: Vec<usize> = (0..n).filter(|&i| mounted[i]).collect();
    let cands = (0..n)
        .map(|i| {
            if mounted[i] {
                candidates(robot, mounting, i, opts)
            } else {
                Ok(Vec::new())
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let search = predictor.subset(opts.search_motions);
    // Start: the given point if admissible, else the nearest admissible candidate (links
    // without a sensor keep theirs: it is not used).
    let mut x: Vec<Vector3<f64>> = (0..n)
        .map(|i| {
            if !mounted[i] || mounting.check(robot, i, &start[i]).is_ok() {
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
    let layout_of = |x: &[Vector3<f64>]| -> Vec<Option<Vector3<f64>>> {
        (0..n).map(|i| mounted[i].then_some(x[i])).collect()
    };
    let mut evaluations = 0;
    let mut sweeps = 0;
    // Coarse: coordinate descent on COARSE_MOTIONS motions over every candidate, scoring each
    // link's candidates in the last sweep; fine: descent on the search motions over each
    // link's FINE_CANDIDATES best; then (`ekf`) a pattern search on the search motions.
    let coarse = predictor.subset(COARSE_MOTIONS.min(opts.search_motions));
    let mut eval = |p: &Predictor, x: &[Vector3<f64>]| -> Result<f64, PlacementError> {
        evaluations += 1;
        Ok(objective(&p.sigma_of(x, mounted)?))
    };
    let mut best = eval(&coarse, &x)?;
    let mut scores: Vec<Vec<f64>> = cands.iter().map(|c| vec![f64::INFINITY; c.len()]).collect();
    for _ in 0..opts.sweeps.max(1) {
        sweeps += 1;
        let mut improved = false;
        for &i in &links {
            let keep = x[i];
            let mut choice = None;
            for (c, cand) in cands[i].iter().enumerate() {
                x[i] = *cand;
                let j = eval(&coarse, &x)?;
                scores[i][c] = j;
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
                .take(FINE_CANDIDATES)
                .map(|&c| cands[i][c])
                .collect()
        })
        .collect();
    let mut best = eval(&search, &x)?;
    for _ in 0..opts.sweeps.max(1) {
        sweeps += 1;
        let mut improved = false;
        for &i in &links {
            let keep = x[i];
            let mut choice = None;
            for cand in &fine[i] {
                x[i] = *cand;
                let j = eval(&search, &x)?;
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
    if predictor.estimator() == Estimator::Ekf {
        // Pattern search: ±step along x, y, z, the step halved down to 2 mm.
        let mut step = mounting.reach / opts.shells.max(1) as f64 / 2.0;
        while step >= 2e-3 {
            let mut moved = true;
            while moved {
                moved = false;
                for &i in &links {
                    for axis in 0..3 {
                        for sign in [1.0, -1.0] {
                            let mut y = x[i];
                            y[axis] += sign * step;
                            if mounting.check(robot, i, &y).is_err() {
                                continue;
                            }
                            let keep = x[i];
                            x[i] = y;
                            let j = eval(&search, &x)?;
                            if j < best * (1.0 - 1e-9) {
                                best = j;
                                moved = true;
                            } else {
                                x[i] = keep;
                            }
                        }
                    }
                }
            }
            step /= 2.0;
        }
    }
    let to_arr = |v: &[Option<Vector3<f64>>]| {
        v.iter()
            .map(|p| p.map(|p| [p.x, p.y, p.z]))
            .collect::<Vec<_>>()
    };
    let (start_layout, layout) = (layout_of(&start_points), layout_of(&x));
    Ok(Placement {
        mounted: mounted.to_vec(),
        predicted_start: predictor.predict_layout(&start_layout)?,
        predicted: predictor.predict_layout(&layout)?,
        predicted_kf: predictor.predict_kf()?,
        points: to_arr(&layout),
        start: to_arr(&start_layout),
        candidates: cands.iter().map(Vec::len).collect(),
        evaluations,
        sweeps,
    })
}

/// One step of [`rank_links`]: the first `k` links of the ranking carry their sensors.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankStep {
    /// The links carrying a sensor, 1-based, in the order the ranking added them (`k` of
    /// them).
    pub links: Vec<usize>,
    /// Predicted q̈ σ per joint with those sensors \[rad/s²\].
    pub predicted: Vec<f64>,
    /// [`objective`] of `predicted`.
    pub objective: f64,
}

impl RankStep {
    /// The number of sensors `k`.
    #[must_use]
    pub fn k(&self) -> usize {
        self.links.len()
    }

    /// The worst joint's predicted σ.
    #[must_use]
    pub fn worst(&self) -> f64 {
        self.predicted.iter().copied().fold(0.0, f64::max)
    }

    /// The median over the joints of the predicted σ.
    #[must_use]
    pub fn median(&self) -> f64 {
        median(&self.predicted)
    }
}

/// The median of `v` (NaN when empty).
#[must_use]
pub fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    match n {
        0 => f64::NAN,
        _ if n % 2 == 1 => s[n / 2],
        _ => 0.5 * (s[n / 2 - 1] + s[n / 2]),
    }
}

/// Which of the placement's sensors matter most: a greedy forward selection over the links
/// that carry one in `placement`, each at its optimised pose. Step 0 has no sensor (the
/// encoder-only KF); step k adds, to the k − 1 links already chosen, the link whose sensor
/// lowers [`objective`] of the predicted q̈ σ most. The last step is the whole placement.
/// (The poses are those optimised with every listed sensor present, not re-optimised per k.)
///
/// # Errors
/// A placement of another robot's length; a Riccati failure.
pub fn rank_links(
    predictor: &Predictor,
    placement: &Placement,
) -> Result<Vec<RankStep>, PlacementError> {
    let n = predictor.robot().n();
    if placement.points.len() != n {
        return Err(PlacementError::Invalid(format!(
            "a placement of {} links for {n}",
            placement.points.len()
        )));
    }
    let full = placement.layout();
    let mut layout: Vec<Option<Vector3<f64>>> = vec![None; n];
    let kf = predictor.predict_layout(&layout)?;
    let mut steps = vec![RankStep {
        links: Vec::new(),
        objective: objective(&kf),
        predicted: kf,
    }];
    let mut left: Vec<usize> = (0..n).filter(|&i| full[i].is_some()).collect();
    while !left.is_empty() {
        let mut best: Option<(usize, Vec<f64>, f64)> = None;
        for (k, &i) in left.iter().enumerate() {
            layout[i] = full[i];
            let sigma = predictor.predict_layout(&layout)?;
            layout[i] = None;
            let j = objective(&sigma);
            if best.as_ref().is_none_or(|b| j < b.2) {
                best = Some((k, sigma, j));
            }
        }
        let Some((k, predicted, objective)) = best else {
            break;
        };
        let i = left.remove(k);
        layout[i] = full[i];
        let mut links = steps.last().map(|s| s.links.clone()).unwrap_or_default();
        links.push(i + 1);
        steps.push(RankStep {
            links,
            predicted,
            objective,
        });
    }
    Ok(steps)
}
