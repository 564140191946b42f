//! [`RobotModel`]: everything the three FMUs need to know about a robot, in one JSON document
//! (`resources/robot.json` in every packed FMU): the chain, the joints' drive parameters and
//! limits, the accelerometers' nominal layout and true mounting.
//!
//! Built from a preset (`table_one`, `panda`: exactly today's models) or from a URDF
//! ([`crate::urdf`]) with an optional joints file ([`JointsFile`]) and sensor layout
//! ([`LayoutFile`]); what URDF does not say comes from documented defaults derived from the robot
//! ([`JointParams::derived`], [`default_layout`]).

use kinematics::{Chain, JointFrame, LinkInertia, SensorPose};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::collision::CollisionShape;
use crate::files::{JointOverrides, JointsFile, LayoutFile};
use crate::urdf::{UrdfChain, UrdfLimits};

/// The format tag of a robot description.
pub const ROBOT_FORMAT: &str = "qddot-robot/1";

/// Target of the default joint stiffness: the two-mass elastic mode of every joint at this
/// frequency at the home posture \[Hz\] (below the 500 Hz Nyquist frequency of a 1 kHz
/// estimator, above the controller's bandwidth; the Table I arm's modes are 25–66 Hz at its
/// proximal joints).
pub const DEFAULT_MODE_HZ: f64 = 40.0;
/// Default reflected rotor inertia as a fraction of the link-side inertia `M_ii` the joint sees
/// at the home posture (Table I: `B_i / M_ii` between 0.1 and 1).
pub const DEFAULT_ROTOR_FRACTION: f64 = 0.5;
/// Smallest default rotor inertia \[kg m²\] (a wrist joint with almost nothing beyond it): a
/// geared drive reflects its rotor's inertia by the gear ratio squared (1e-5 kg m² through
/// 100:1 is 0.1 kg m²; the Table I arm's and the Panda preset's wrists have 0.15–0.2). A
/// smaller `B` with the effort-derived Coulomb friction would also make the motor side too
/// stiff for the plant's 0.1 ms internal step (UR5 wrist 3: `h·F_c/(v_s B)` = 1.9 at 0.01).
pub const MIN_ROTOR_INERTIA: f64 = 0.1;
/// Bandwidth of the default motor-side PD controller \[Hz\]: `Kp = B (2π f)²`.
pub const DEFAULT_CONTROL_HZ: f64 = 10.0;
/// Damping ratio of the default PD controller: `Kd = 2 ζ B (2π f)`.
pub const DEFAULT_CONTROL_DAMPING: f64 = 1.2;
/// Default Coulomb friction per newton-metre of the joint's effort limit (the Table I arm's
/// 11.6 Nm at 176 Nm).
pub const COULOMB_PER_EFFORT: f64 = 11.6 / 176.0;
/// Default viscous friction per newton-metre of the joint's effort limit \[s/rad\] (14.4 N m s
/// at 176 Nm).
pub const VISCOUS_PER_EFFORT: f64 = 14.4 / 176.0;
/// Default modal damping ratio ζ of a joint's spring (`D = 2 ζ √(K μ)`).
pub const DEFAULT_SPRING_DAMPING: f64 = 0.05;
/// Default effort limit where the URDF gives none \[Nm\] (the frictions then default to 0).
pub const DEFAULT_EFFORT: f64 = 100.0;
/// Default velocity limit where the URDF gives none \[rad/s\].
pub const DEFAULT_VELOCITY: f64 = 2.0;
/// Default acceleration limit \[rad/s²\] (URDF has none).
pub const DEFAULT_ACCELERATION: f64 = 10.0;

/// Why a robot description could not be built or read.
#[derive(Debug, thiserror::Error)]
pub enum RobotError {
    /// The URDF was refused.
    #[error("{file}: {error}")]
    Urdf {
        /// The URDF file (as given).
        file: String,
        /// What was wrong.
        #[source]
        error: crate::urdf::UrdfError,
    },
    /// A joints or layout file was refused.
    #[error("{file}: {message}")]
    File {
        /// The file.
        file: String,
        /// What was wrong, and where.
        message: String,
    },
    /// The chain is not a valid one (the kinematics' check).
    #[error("robot {robot:?}: {source}")]
    Chain {
        /// The robot.
        robot: String,
        /// The cause.
        #[source]
        source: kinematics::KinematicsError,
    },
    /// A robot description document is malformed.
    #[error("robot description: {0}")]
    Json(String),
}

/// Limits of one joint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// `[lower, upper]` \[rad\]; `None` for a continuous joint.
    pub position: Option<[f64; 2]>,
    /// Velocity limit \[rad/s\].
    pub velocity: f64,
    /// Acceleration limit \[rad/s²\].
    pub acceleration: f64,
    /// Joint torque limit \[Nm\].
    pub effort: f64,
}

/// Drive parameters of one joint (Spong's flexible joint: link side, spring, motor side).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JointParams {
    /// Joint stiffness `K` \[Nm/rad\].
    pub stiffness: f64,
    /// Modal damping ratio ζ of the joint's spring (`D = 2 ζ √(K μ)`).
    pub damping_ratio: f64,
    /// Reflected rotor inertia `B` \[kg m²\].
    pub rotor_inertia: f64,
    /// Viscous friction `F_v` \[Nm s/rad\].
    pub viscous_friction: f64,
    /// Coulomb friction `F_c` \[Nm\].
    pub coulomb_friction: f64,
    /// Motor-side PD controller gain `Kp` \[Nm/rad\].
    pub kp: f64,
    /// Motor-side PD controller gain `Kd` \[Nm s/rad\].
    pub kd: f64,
    /// Initial (and home) position \[rad\].
    pub home: f64,
    /// Limits.
    pub limits: Limits,
}

/// A robot as the FMUs see it: the `robot.json` of every packed FMU.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotModel {
    /// [`ROBOT_FORMAT`].
    pub format: String,
    /// The robot's name (a preset's name, or the URDF's `<robot name>`).
    pub name: String,
    /// Where it came from (`preset table_one`, `urdf panda.urdf, tip panda_link7`).
    pub source: String,
    /// The chain.
    pub chain: Chain,
    /// The joints' names (URDF joint names, or `joint1`…).
    pub joint_names: Vec<String>,
    /// The links' names (URDF child link names, or `link1`…).
    pub link_names: Vec<String>,
    /// Drive parameters and limits, joint 1..n.
    pub joints: Vec<JointParams>,
    /// The accelerometers' nominal mounting, link 1..n (the estimators' default).
    pub sensors: Vec<SensorPose>,
    /// The accelerometers' true mounting, link 1..n (the plant's).
    pub true_sensors: Vec<SensorPose>,
    /// Which links carry a sensor, link 1..n (the layout file's `mounted`; every link by
    /// default). The estimators never read the sensors of the others
    /// (`estimator::EstimatorConfig::sensor_mounted`); the plant simulates a sensor on every
    /// link all the same, at its pose in `sensors` / `true_sensors`. In `robot.json` the key is
    /// written only when some link has none, and a document without it (every `robot.json`
    /// before issue 14) has a sensor on every link: no format change.
    #[serde(default, skip_serializing_if = "all_mounted")]
    pub mounted: Vec<bool>,
    /// Collision geometry per link 1..n, in frame i (the URDF's `<collision>`,
    /// [`crate::collision`]). In `robot.json` the key is written only when some link has
    /// geometry (the presets have none: their `robot.json` is what it was before); a document
    /// without it has none.
    #[serde(default, skip_serializing_if = "no_collision")]
    pub collision: Vec<Vec<CollisionShape>>,
}

/// Whether no link has collision geometry.
fn no_collision(c: &[Vec<CollisionShape>]) -> bool {
    c.iter().all(Vec::is_empty)
}

/// Whether every link carries a sensor (an empty list: the default of a `robot.json` without
/// `mounted`).
fn all_mounted(mounted: &[bool]) -> bool {
    mounted.iter().all(|&m| m)
}

impl RobotModel {
    /// The number of joints.
    pub fn n(&self) -> usize {
        self.chain.n()
    }

    /// The collision geometry of link `i` (0-based; empty without any).
    pub fn collision_of(&self, i: usize) -> &[CollisionShape] {
        self.collision.get(i).map_or(&[], Vec::as_slice)
    }

    /// Whether every link carries a sensor ([`Self::mounted`]).
    pub fn every_link_mounted(&self) -> bool {
        all_mounted(&self.mounted)
    }

    /// The robot of a URDF: the serial chain from its root to `tip` ([`crate::urdf`]; `None`
    /// chooses the deepest link), with the joints file `joints` and the layout file `layout`
    /// (each `(text, file name)`; the name is for messages and chooses JSON or TOML) over the
    /// derived defaults. Names: the URDF joint names and their child links.
    ///
    /// What is derived, in order (the defaults' circularity: home comes from the limits, the
    /// link-side inertia from home, the rotor inertia from that):
    /// 1. each joint's home: the joints file's, else [`JointParams::default_home`];
    /// 2. `M_ii` from the chain's mass matrix at that home (gravity [`kinematics::GRAVITY`]);
    /// 3. each joint's parameters, [`JointParams::with_overrides`] (rotor inertia, then
    ///    stiffness and gains from it);
    /// 4. the chain's `rotor_inertia` = the joints' `B`;
    /// 5. the sensors: the layout file's poses over [`default_layout`], the true mounting
    ///    the file's `true` section over [`true_layout`] of the nominal one, the links that
    ///    carry one the file's `mounted` list (every link without it).
    ///
    /// `source` reads `urdf <file>, tip <tip>` (and `, joints <file>`, `, layout <file>`).
    ///
    /// # Errors
    /// The URDF's refusal ([`RobotError::Urdf`]); a joints or layout file's
    /// ([`RobotError::File`], naming the file, the joint or link and the field); a model that
    /// fails [`Self::validate`].
    pub fn from_urdf(
        urdf_text: &str,
        urdf_file: &str,
        tip: Option<&str>,
        joints: Option<(&str, &str)>,
        layout: Option<(&str, &str)>,
    ) -> Result<Self, RobotError> {
        let urdf = crate::urdf::parse_chain(urdf_text, tip).map_err(|error| RobotError::Urdf {
            file: urdf_file.to_string(),
            error,
        })?;
        let n = urdf.joints.len();
        let joint_names: Vec<String> = urdf.joints.iter().map(|j| j.name.clone()).collect();
        let link_names: Vec<String> = urdf.joints.iter().map(|j| j.link.clone()).collect();
        let overrides = match joints {
            Some((text, file)) => JointsFile::parse(text, file)?.for_joints(&joint_names, file)?,
            None => vec![JointOverrides::default(); n],
        };
        let layout_file = layout
            .map(|(text, file)| LayoutFile::parse(text, file).map(|l| (l, file)))
            .transpose()?;
        let joints_file = joints.map_or("", |(_, f)| f);
        let refused = |i: usize, message: String| RobotError::File {
            file: joints_file.to_string(),
            message: format!("joint {:?}: {message}", joint_names[i]),
        };
        let home: Vec<f64> = urdf
            .joints
            .iter()
            .zip(&overrides)
            .map(|(j, o)| {
                o.home
                    .unwrap_or_else(|| JointParams::default_home(&j.limits))
            })
            .collect();
        let mut chain = chain_of(&urdf, &vec![0.0; n]);
        chain.validate().map_err(|source| RobotError::Chain {
            robot: urdf.robot_name.clone(),
            source,
        })?;
        let m_ii = link_side_inertias(&chain, &home);
        let mut params = Vec::with_capacity(n);
        for (i, (j, o)) in urdf.joints.iter().zip(&overrides).enumerate() {
            params.push(
                JointParams::with_overrides(m_ii[i], &j.limits, o).map_err(|m| refused(i, m))?,
            );
        }
        chain.rotor_inertia = params.iter().map(|p| p.rotor_inertia).collect();
        let defaults = default_layout(&chain);
        let (sensors, true_sensors) = match &layout_file {
            Some((l, file)) => l.resolve(&link_names, &defaults, file)?,
            None => {
                let t = true_layout(&defaults);
                (defaults, t)
            }
        };
        let mounted = match &layout_file {
            Some((l, file)) => l.resolve_mounted(&link_names, file)?,
            None => vec![true; n],
        };
        let mut source = format!("urdf {urdf_file}, tip {}", urdf.tip);
        if let Some((_, f)) = joints {
            source.push_str(&format!(", joints {f}"));
        }
        if let Some((_, f)) = layout {
            source.push_str(&format!(", layout {f}"));
        }
        let model = Self {
            format: ROBOT_FORMAT.to_string(),
            name: urdf.robot_name.clone(),
            source,
            chain,
            joint_names,
            link_names,
            joints: params,
            sensors,
            true_sensors,
            mounted,
            collision: if no_collision(&urdf.collision) {
                Vec::new()
            } else {
                urdf.collision.clone()
            },
        };
        model.validate()?;
        Ok(model)
    }

    /// A robot from a chain and its joints' parameters (the presets: the caller gives the
    /// plant's preset defaults), with the layout file `layout` (`(text, file name)`) over
    /// [`default_layout`], or [`default_layout`] itself, and the true mounting as in
    /// [`Self::from_urdf`]. Names: `joint1`…, `link1`… (a layout file may key by either the
    /// link name or its 1-based index). The chain's `rotor_inertia` is set to the joints' `B`.
    ///
    /// # Errors
    /// An invalid chain, a joints vector of another length, a refused layout file, a model
    /// that fails [`Self::validate`].
    pub fn from_chain(
        name: &str,
        source: &str,
        mut chain: Chain,
        joints: Vec<JointParams>,
        layout: Option<(&str, &str)>,
    ) -> Result<Self, RobotError> {
        chain.validate().map_err(|source| RobotError::Chain {
            robot: name.to_string(),
            source,
        })?;
        let n = chain.n();
        if joints.len() != n {
            return Err(RobotError::Json(format!(
                "robot {name:?}: {} joint parameter sets for {n} joints",
                joints.len()
            )));
        }
        chain.rotor_inertia = joints.iter().map(|p| p.rotor_inertia).collect();
        let link_names: Vec<String> = (1..=n).map(|i| format!("link{i}")).collect();
        let defaults = default_layout(&chain);
        let (sensors, true_sensors, mounted) = match layout {
            Some((text, file)) => {
                let l = LayoutFile::parse(text, file)?;
                let (s, t) = l.resolve(&link_names, &defaults, file)?;
                (s, t, l.resolve_mounted(&link_names, file)?)
            }
            None => {
                let t = true_layout(&defaults);
                (defaults, t, vec![true; n])
            }
        };
        let model = Self {
            format: ROBOT_FORMAT.to_string(),
            name: name.to_string(),
            source: source.to_string(),
            chain,
            joint_names: (1..=n).map(|i| format!("joint{i}")).collect(),
            link_names,
            joints,
            sensors,
            true_sensors,
            mounted,
            collision: Vec::new(),
        };
        model.validate()?;
        Ok(model)
    }

    /// The link-side inertia `M_ii` each joint sees at the home posture (the joints' `home`),
    /// from the chain's mass matrix: what the default rotor inertia and stiffness are derived
    /// from.
    pub fn link_side_inertias(&self) -> Vec<f64> {
        let home: Vec<f64> = self.joints.iter().map(|j| j.home).collect();
        link_side_inertias(&self.chain, &home)
    }

    /// Checks sizes, the chain, and every number.
    ///
    /// # Errors
    /// The first problem found.
    pub fn validate(&self) -> Result<(), RobotError> {
        let bad = |m: String| RobotError::Json(format!("robot {:?}: {m}", self.name));
        if self.format != ROBOT_FORMAT {
            return Err(bad(format!(
                "format {:?} is not {ROBOT_FORMAT}",
                self.format
            )));
        }
        self.chain.validate().map_err(|source| RobotError::Chain {
            robot: self.name.clone(),
            source,
        })?;
        let n = self.n();
        for (what, len) in [
            ("joint_names", self.joint_names.len()),
            ("link_names", self.link_names.len()),
            ("joints", self.joints.len()),
            ("sensors", self.sensors.len()),
            ("true_sensors", self.true_sensors.len()),
            ("mounted", self.mounted.len()),
        ] {
            if len != n {
                return Err(bad(format!("{what} has {len} entries for {n} joints")));
            }
        }
        if !self.collision.is_empty() && self.collision.len() != n {
            return Err(bad(format!(
                "collision has {} entries for {n} joints",
                self.collision.len()
            )));
        }
        for (i, j) in self.joints.iter().enumerate() {
            let finite = [
                j.stiffness,
                j.damping_ratio,
                j.rotor_inertia,
                j.viscous_friction,
                j.coulomb_friction,
                j.kp,
                j.kd,
                j.home,
                j.limits.velocity,
                j.limits.acceleration,
                j.limits.effort,
            ]
            .iter()
            .all(|v| v.is_finite());
            if !finite {
                return Err(bad(format!("joint {}: a parameter is not finite", i + 1)));
            }
            if j.stiffness <= 0.0 || j.rotor_inertia <= 0.0 {
                return Err(bad(format!(
                    "joint {}: stiffness and rotor inertia must be positive",
                    i + 1
                )));
            }
            if [
                j.damping_ratio,
                j.viscous_friction,
                j.coulomb_friction,
                j.kp,
                j.kd,
            ]
            .iter()
            .any(|&v| v < 0.0)
            {
                return Err(bad(format!(
                    "joint {}: damping ratio, frictions and gains must not be negative",
                    i + 1
                )));
            }
            if j.limits.velocity <= 0.0 || j.limits.acceleration <= 0.0 || j.limits.effort <= 0.0 {
                return Err(bad(format!(
                    "joint {}: velocity, acceleration and effort limits must be positive",
                    i + 1
                )));
            }
            if let Some([lo, hi]) = j.limits.position
                && !(lo.is_finite() && hi.is_finite())
            {
                return Err(bad(format!(
                    "joint {}: a position limit is not finite",
                    i + 1
                )));
            }
            if let Some([lo, hi]) = j.limits.position
                && !(lo < hi && lo <= j.home && j.home <= hi)
            {
                return Err(bad(format!(
                    "joint {}: home {} outside its limits [{lo}, {hi}]",
                    i + 1,
                    j.home
                )));
            }
        }
        for (i, s) in self.sensors.iter().chain(&self.true_sensors).enumerate() {
            if !s.is_finite() {
                return Err(bad(format!("sensor {}: a pose is not finite", i % n + 1)));
            }
        }
        Ok(())
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }

    /// Parses and validates a robot description (without `mounted`: a sensor on every link).
    ///
    /// # Errors
    /// Malformed JSON or a failed [`Self::validate`].
    pub fn from_json(text: &str) -> Result<Self, RobotError> {
        let mut m: Self =
            serde_json::from_str(text).map_err(|e| RobotError::Json(e.to_string()))?;
        if m.mounted.is_empty() {
            // No `mounted` key: a sensor on every link.
            m.mounted = vec![true; m.chain.n()];
        }
        m.validate()?;
        Ok(m)
    }
}

/// Rigid-body data the defaults need: the link-side inertia each joint sees at the home
/// posture, `M_ii(q_home)`, from the chain's mass matrix.
fn link_side_inertias(chain: &Chain, home: &[f64]) -> Vec<f64> {
    let mut ws = kinematics::Workspace::for_chain(chain);
    let m = kinematics::mass_matrix(chain, &mut ws, home);
    (0..chain.n()).map(|i| m[(i, i)]).collect()
}

impl JointParams {
    /// The documented defaults of a joint that sees the link-side inertia `m_ii` at home and
    /// has the URDF limits `limits`:
    /// - rotor inertia `B = max(DEFAULT_ROTOR_FRACTION · M_ii, MIN_ROTOR_INERTIA)`;
    /// - stiffness `K` putting the two-mass mode `ω² = K (1/B + 1/M_ii)` at
    ///   [`DEFAULT_MODE_HZ`];
    /// - spring damping ratio ζ = [`DEFAULT_SPRING_DAMPING`];
    /// - controller `Kp = B (2π f_c)²`, `Kd = 2 ζ_c B (2π f_c)` with `f_c` =
    ///   [`DEFAULT_CONTROL_HZ`], `ζ_c` = [`DEFAULT_CONTROL_DAMPING`];
    /// - friction from the effort limit ([`COULOMB_PER_EFFORT`], [`VISCOUS_PER_EFFORT`]),
    ///   none without one;
    /// - home: [`Self::default_home`] (the middle of the position limits
    ///   inside them);
    /// - limits: the URDF's, velocity [`DEFAULT_VELOCITY`] and effort [`DEFAULT_EFFORT`] where
    ///   it gives none, acceleration [`DEFAULT_ACCELERATION`].
    pub fn derived(m_ii: f64, limits: &UrdfLimits) -> Self {
        let b = (DEFAULT_ROTOR_FRACTION * m_ii).max(MIN_ROTOR_INERTIA);
        let (k, kp, kd) = drive_defaults(m_ii, b);
        let effort = limits.effort.unwrap_or(DEFAULT_EFFORT);
        Self {
            stiffness: k,
            damping_ratio: DEFAULT_SPRING_DAMPING,
            rotor_inertia: b,
            viscous_friction: limits.effort.map_or(0.0, |e| VISCOUS_PER_EFFORT * e),
            coulomb_friction: limits.effort.map_or(0.0, |e| COULOMB_PER_EFFORT * e),
            kp,
            kd,
            home: Self::default_home(limits),
            limits: Limits {
                position: limits.position,
                velocity: limits.velocity.unwrap_or(DEFAULT_VELOCITY),
                acceleration: DEFAULT_ACCELERATION,
                effort,
            },
        }
    }

    /// The default home of a joint with the limits `limits`: the middle of its position range
    /// (0 for a continuous joint), as the JointTrajectory's default motions centre on it
    /// (`trajectory::TrajectorySetup::from_limits`), so that the plant starts where the
    /// reference does. (The middle keeps the arm away from the stretched postures that limits
    /// like the Panda's joint 4, [−3.07, −0.07], put at one end.)
    pub fn default_home(limits: &UrdfLimits) -> f64 {
        match limits.position {
            Some([lo, hi]) => 0.5 * (lo + hi),
            None => 0.0,
        }
    }

    /// [`Self::derived`] with what a joints file gives for the joint ([`JointOverrides`],
    /// already merged with the file's `defaults`) put over it, in this order:
    /// - the limits: `velocity_limit`, `acceleration_limit`, `effort_limit` replace the
    ///   URDF's (or the defaults); the friction defaults follow the effort limit used;
    /// - the rotor inertia `B`: `rotor_inertia · gear_ratio²` when both are given (a
    ///   motor-side inertia reflected through the gear), `rotor_inertia` alone as given (link
    ///   side), else the default; `gear_ratio` without `rotor_inertia` is refused;
    /// - the stiffness and controller defaults are derived from that `B` (the mode at
    ///   [`DEFAULT_MODE_HZ`], the bandwidth [`DEFAULT_CONTROL_HZ`]), unless given;
    /// - every other field as given.
    ///
    /// `m_ii` is the link-side inertia at the home posture (the given homes included).
    ///
    /// # Errors
    /// `gear_ratio` without `rotor_inertia`; a `home` outside the position limits (the message
    /// names the field).
    pub fn with_overrides(
        m_ii: f64,
        limits: &UrdfLimits,
        o: &JointOverrides,
    ) -> Result<Self, String> {
        let merged = UrdfLimits {
            position: limits.position,
            velocity: o.velocity_limit.or(limits.velocity),
            effort: o.effort_limit.or(limits.effort),
        };
        let base = Self::derived(m_ii, &merged);
        let b = match (o.rotor_inertia, o.gear_ratio) {
            (Some(b), Some(n)) => b * n * n,
            (Some(b), None) => b,
            (None, Some(_)) => {
                return Err(
                    "field `gear_ratio` is given without `rotor_inertia` (the gear ratio only reflects a motor-side rotor inertia)"
                        .into(),
                );
            }
            (None, None) => base.rotor_inertia,
        };
        let (k, kp, kd) = drive_defaults(m_ii, b);
        let home = o.home.unwrap_or(base.home);
        if let Some([lo, hi]) = limits.position
            && !(lo <= home && home <= hi)
        {
            return Err(format!(
                "field `home` is {home}, outside the joint's position limits [{lo}, {hi}]"
            ));
        }
        Ok(Self {
            stiffness: o.stiffness.unwrap_or(k),
            damping_ratio: o.damping_ratio.unwrap_or(base.damping_ratio),
            rotor_inertia: b,
            viscous_friction: o.viscous_friction.unwrap_or(base.viscous_friction),
            coulomb_friction: o.coulomb_friction.unwrap_or(base.coulomb_friction),
            kp: o.kp.unwrap_or(kp),
            kd: o.kd.unwrap_or(kd),
            home,
            limits: Limits {
                acceleration: o.acceleration_limit.unwrap_or(base.limits.acceleration),
                ..base.limits
            },
        })
    }

    /// The two-mass elastic mode of this joint \[Hz\] against the link-side inertia `m_ii`:
    /// `√(K (1/B + 1/M_ii)) / 2π`.
    pub fn mode_hz(&self, m_ii: f64) -> f64 {
        (self.stiffness * (1.0 / self.rotor_inertia + 1.0 / m_ii)).sqrt() / std::f64::consts::TAU
    }
}

/// The default stiffness and controller gains of a joint with link-side inertia `m_ii` and
/// rotor inertia `b`: `K` putting `ω² = K (1/B + 1/M_ii)` at [`DEFAULT_MODE_HZ`], `Kp = B ω_c²`,
/// `Kd = 2 ζ_c B ω_c`.
fn drive_defaults(m_ii: f64, b: f64) -> (f64, f64, f64) {
    let omega = std::f64::consts::TAU * DEFAULT_MODE_HZ;
    let k = omega * omega / (1.0 / b + 1.0 / m_ii.max(f64::MIN_POSITIVE));
    let wc = std::f64::consts::TAU * DEFAULT_CONTROL_HZ;
    (k, b * wc * wc, 2.0 * DEFAULT_CONTROL_DAMPING * b * wc)
}

/// Lever of the default sensor brackets from their own joint's axis \[m\]. Measured on the
/// Panda (15 s multi-sine, seeds 11, 22, 33, 44, true poses given to the EKF): EKF/KF q̈ RMSE
/// median over joints 0.15–0.21 and worst joint 0.47 with 0.2 m, 0.14–0.19 and 0.45 with
/// 0.25 m, 0.13–0.18 and 0.42 with 0.3 m (Table I's hand-made layout on the Panda: 0.26–0.47,
/// 0.64).
pub const BRACKET: f64 = 0.25;
/// How far before the next joint's origin the default sensor sits, along the link \[m\].
pub const BEFORE_NEXT_JOINT: f64 = 0.05;

/// The default nominal layout of a chain: on each link, near the next joint (so that the
/// vector from one sensor to the next, through which upstream errors enter the EKF chain, is
/// short), at least [`BRACKET`] from the link's own joint axis (the q̈ signal of an
/// accelerometer grows with its lever): sensor i at the next joint's origin `^iX_v` pulled
/// [`BEFORE_NEXT_JOINT`] back along the link, then pushed out radially from axis z_i to
/// [`BRACKET`] if it is closer; on the last link, [`BRACKET`] out along x. Orientation θ_S = 0
/// (the eq. 7 form, [`SensorPose::from_position`]).
pub fn default_layout(chain: &Chain) -> Vec<SensorPose> {
    let n = chain.n();
    (0..n)
        .map(|i| {
            let next = if i + 1 < n {
                chain.joints[i + 1].origin()
            } else {
                Vector3::zeros()
            };
            let mut x = if next.norm() > BEFORE_NEXT_JOINT {
                next * (1.0 - BEFORE_NEXT_JOINT / next.norm())
            } else {
                next
            };
            let radial = Vector3::new(x.x, x.y, 0.0);
            let r = radial.norm();
            if r < BRACKET {
                let dir = if r > 1e-9 { radial / r } else { Vector3::x() };
                x += dir * (BRACKET - r);
            }
            SensorPose::from_position([x.x, x.y, x.z], 0.0)
        })
        .collect()
}

/// The true mounting of a layout: each sensor misplaced by a fixed, documented table of
/// errors (1–4 mm in `d_S`, `r_S`, 0.5–2.5° in `θ_S`, `α_S`; the Table I arm's seven, repeated
/// for more links), independent of any seed so that calibration scores compare.
pub fn true_layout(nominal: &[SensorPose]) -> Vec<SensorPose> {
    let deg = std::f64::consts::PI / 180.0;
    // (Δd [m], Δθ [rad], Δr [m], Δα [rad])
    let delta = [
        (0.003, 1.5 * deg, -0.002, -0.75 * deg),
        (-0.002, -2.0 * deg, 0.004, 0.75 * deg),
        (0.004, 1.0 * deg, 0.002, 1.0 * deg),
        (-0.003, 2.5 * deg, -0.003, -0.5 * deg),
        (0.002, -1.5 * deg, 0.003, 0.5 * deg),
        (-0.004, 0.5 * deg, -0.001, -2.0 * deg),
        (0.001, -deg, 0.002, 1.5 * deg),
    ];
    nominal
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let (dd, dt, dr, da) = delta[i % delta.len()];
            SensorPose {
                d: p.d + dd,
                theta: p.theta + dt,
                r: p.r + dr,
                alpha: p.alpha + da,
            }
        })
        .collect()
}

/// A chain from an extracted URDF chain: every joint a placement, rotor inertias from the
/// given parameters.
pub fn chain_of(urdf: &UrdfChain, rotor_inertia: &[f64]) -> Chain {
    Chain {
        joints: urdf
            .joints
            .iter()
            .map(|j| JointFrame::Placement {
                rotation: j.rotation,
                translation: j.translation,
            })
            .collect(),
        links: urdf
            .links
            .iter()
            .map(|l| LinkInertia {
                mass: l.mass,
                com: l.com,
                inertia_com: l.inertia_com,
            })
            .collect(),
        rotor_inertia: rotor_inertia.to_vec(),
        gravity: kinematics::GRAVITY,
    }
}
