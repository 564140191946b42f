//! Robot presets: the paper's Table I arm and the Franka Emika Panda, with joint limits.
//!
//! Tags as defined in `fmu-src/plant/MODEL.md` §0: **\[src\]** read in a named public source,
//! **\[approx\]** a documented stand-in where no public figure exists, **\[unverified\]** a
//! typical value not checked against a primary source.

use std::f64::consts::FRAC_PI_2;
use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::{Chain, DhJoint, GRAVITY, JointFrame, LinkInertia};

/// A named arm of this module: the one list of robot names every crate and FMU accepts
/// (parameter `robot`, the `config_json` fields).
///
/// Serialised by its name ([`Self::as_str`]), as [`FromStr`] parses it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RobotPreset {
    /// The paper's Table I arm (KUKA LWR4+-like): [`table_one`], [`joint_limits_table_one`].
    TableOne,
    /// Franka Emika Panda: [`panda`], [`joint_limits_panda`].
    Panda,
}

impl RobotPreset {
    /// Every preset, in the order of their names in messages.
    pub const ALL: [Self; 2] = [Self::TableOne, Self::Panda];

    /// The preset's name: `"table_one"` or `"panda"` (also its serde form).
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::TableOne => "table_one",
            Self::Panda => "panda",
        }
    }

    /// The chain model: [`table_one`] or [`panda`].
    pub fn chain(self) -> Chain {
        match self {
            Self::TableOne => table_one(),
            Self::Panda => panda(),
        }
    }

    /// The preset's seven joints in modified DH (the `joints` of [`Self::chain`], every one a
    /// [`JointFrame::Dh`]).
    pub fn dh_joints(self) -> [DhJoint; 7] {
        match self {
            Self::TableOne => table_one_joints(),
            Self::Panda => panda_joints(),
        }
    }

    /// The joint limits: [`joint_limits_table_one`] or [`joint_limits_panda`].
    pub fn joint_limits(self) -> JointLimits {
        match self {
            Self::TableOne => joint_limits_table_one(),
            Self::Panda => joint_limits_panda(),
        }
    }
}

impl fmt::Display for RobotPreset {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// A robot name that is not one of [`RobotPreset::ALL`].
#[derive(thiserror::Error, Debug, Clone, PartialEq, Eq)]
#[error("unknown robot {name:?} (expected one of: {})", ExpectedNames)]
pub struct UnknownRobotPreset {
    /// The rejected name.
    pub name: String,
}

/// The accepted names, comma-separated (from [`RobotPreset::ALL`]).
struct ExpectedNames;

impl fmt::Display for ExpectedNames {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in RobotPreset::ALL.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            f.write_str(p.as_str())?;
        }
        Ok(())
    }
}

impl FromStr for RobotPreset {
    type Err = UnknownRobotPreset;

    /// Exactly the names of [`RobotPreset::as_str`] (case-sensitive, no surrounding blanks).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| UnknownRobotPreset { name: s.to_owned() })
    }
}

/// Per-joint limits of a seven-joint arm (joint 1..7).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lower position limit \[rad\].
    pub q_min: [f64; 7],
    /// Upper position limit \[rad\].
    pub q_max: [f64; 7],
    /// Velocity limit, symmetric \[rad/s\].
    pub qd_max: [f64; 7],
    /// Acceleration limit, symmetric \[rad/s²\].
    pub qdd_max: [f64; 7],
    /// Jerk limit, symmetric \[rad/s³\].
    pub qddd_max: [f64; 7],
    /// Joint torque limit, symmetric \[Nm\].
    pub tau_max: [f64; 7],
}

/// Solid cylinder of mass `m`, radius `r`, length `l` with its axis along `axis` (0 = x, 1 = y,
/// 2 = z), inertia about its centre: `m r²/2` about the axis, `m (3r² + l²)/12` across it.
fn cylinder(m: f64, r: f64, l: f64, axis: usize) -> Matrix3<f64> {
    let along = m * r * r / 2.0;
    let across = m * (3.0 * r * r + l * l) / 12.0;
    let mut d = Vector3::repeat(across);
    d[axis.min(2)] = along;
    Matrix3::from_diagonal(&d)
}

/// Solid box of mass `m` and edge lengths `(lx, ly, lz)` along the frame axes, inertia about
/// its centre: `m (ly² + lz²)/12` about x, and so on.
fn cuboid(m: f64, [lx, ly, lz]: [f64; 3]) -> Matrix3<f64> {
    Matrix3::from_diagonal(&Vector3::new(
        m * (ly * ly + lz * lz) / 12.0,
        m * (lx * lx + lz * lz) / 12.0,
        m * (lx * lx + ly * ly) / 12.0,
    ))
}

/// Two rigidly joined bodies as one: total mass, common centre of mass, and the inertia about
/// it by the parallel-axis theorem, `I = Σ (I_k + m_k (|r_k|² 1 − r_k r_kᵀ))`, `r_k = c_k − c`.
fn join(a: &LinkInertia, b: &LinkInertia) -> LinkInertia {
    let mass = a.mass + b.mass;
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let shifted = |l: &LinkInertia| {
        let r = l.com - com;
        l.inertia_com + (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * l.mass
    };
    LinkInertia {
        mass,
        com,
        inertia_com: shifted(a) + shifted(b),
    }
}

/// Mass of the small tool the Table I preset carries on its flange \[kg\] \[approx\].
pub const TABLE_ONE_TOOL_MASS: f64 = 0.5;

/// The paper's arm (Table I): KUKA LWR4+-like kinematics, approximate inertias.
///
/// Modified DH: `d = [0.31, 0, 0.40, 0, 0.39, 0, 0]` m, `a = 0`, `θ_i = q_i`, and the twists
/// `α = [0, +π/2, −π/2, −π/2, +π/2, +π/2, −π/2]`. The paper's extracted text lost the twist
/// signs; these are the KUKA LWR4+ convention (our choice, see `fmu-src/plant/MODEL.md` §2.1).
///
/// Masses 4, 4, 3, 2.7, 1.7, 1.8, 0.3 kg \[src: Robotics Toolbox `mdl_LWR`, approximate\].
/// **The inertias are approximate \[approx\]**: each link is a solid cylinder placed along the
/// link (links 1, 3, 5 hang along −z_i below their frame origin, which sits at the next joint;
/// links 2, 4 reach along ±y_i toward the next joint; link 6 is the wrist housing along +y_6;
/// link 7 the flange disc on +z_7), with centre-of-mass offsets of a few cm off the axis.
///
/// **Link 7 carries a small tool \[approx\]**: a 0.5 kg ([`TABLE_ONE_TOOL_MASS`]) box of
/// 0.24 × 0.08 × 0.04 m (long side along x_7, the bracket of the link-7 accelerometer, see
/// `plant::default_nominal_poses`) centred at `[0.03, 0, 0.09]` m, joined to the 0.3 kg flange
/// disc: 0.8 kg, inertia about the joint-7 axis ≈ 3.4e-3 kg m². An arm is never run without a
/// tool, and the bare flange (2.4e-4 kg m²) would put the wrist's elastic mode at ≈ 1 kHz at
/// K = 1e4 Nm/rad, above the 500 Hz Nyquist frequency of a 1 kHz estimator (the mode aliases
/// into every estimate). With the tool the joint-7 mode sits near 300 Hz (K = 1e4).
///
/// Rotor inertias (reflected through the gear) `B = [0.6, 0.6, 0.4, 0.4, 0.2, 0.15, 0.15]` kg m²
/// \[approx: no public LWR4+ figure; chosen in the range of the Panda/FR3 values\].
pub fn table_one() -> Chain {
    // (mass, com, cylinder radius, length, axis)
    type Row = (f64, [f64; 3], f64, f64, usize);
    #[rustfmt::skip]
    let geometry: [Row; 7] = [
        (4.0, [0.0, 0.02, -0.10], 0.06, 0.20, 2),
        (4.0, [0.0, 0.12, 0.02], 0.06, 0.20, 1),
        (3.0, [0.0, -0.02, -0.10], 0.06, 0.20, 2),
        (2.7, [0.0, -0.10, 0.02], 0.06, 0.20, 1),
        (1.7, [0.0, 0.02, -0.10], 0.05, 0.19, 2),
        (1.8, [0.0, 0.03, 0.0], 0.05, 0.10, 1),
        (0.3, [0.0, 0.0, 0.06], 0.04, 0.03, 2),
    ];
    let mut links = geometry.map(|(m, c, r, l, axis)| LinkInertia {
        mass: m,
        com: Vector3::from(c),
        inertia_com: cylinder(m, r, l, axis),
    });
    let tool = LinkInertia {
        mass: TABLE_ONE_TOOL_MASS,
        com: Vector3::new(0.03, 0.0, 0.09),
        inertia_com: cuboid(TABLE_ONE_TOOL_MASS, [0.24, 0.08, 0.04]),
    };
    links[6] = join(&links[6], &tool);
    Chain {
        joints: table_one_joints().map(JointFrame::Dh).to_vec(),
        links: links.to_vec(),
        rotor_inertia: vec![0.6, 0.6, 0.4, 0.4, 0.2, 0.15, 0.15],
        gravity: GRAVITY,
    }
}

/// The modified-DH joints of [`table_one`].
fn table_one_joints() -> [DhJoint; 7] {
    let alpha = [
        0.0, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2,
    ];
    let d = [0.31, 0.0, 0.40, 0.0, 0.39, 0.0, 0.0];
    std::array::from_fn(|i| DhJoint::new(0.0, alpha[i], d[i]))
}

/// Distance of the Panda's flange frame along z_7 from frame 7 \[m\] (a fixed frame, not a joint).
pub const PANDA_FLANGE_D: f64 = 0.107;

/// Franka Emika Panda: Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, RA-L 4(4) 2019.
///
/// Modified DH: `d = [0.333, 0, 0.316, 0, 0.384, 0, 0]` m, `a = [0, 0, 0, 0.0825, −0.0825, 0,
/// 0.088]` m, `α = [0, −π/2, π/2, π/2, −π/2, π/2, π/2]`; the flange (`d = 0.107`) is
/// [`PANDA_FLANGE_D`]. Masses, centres of mass and inertia tensors about the centre of mass in
/// the link frame \[src: Gaz et al. 2019\]. The link-1 COM z (not identifiable from joint torques)
/// is −0.04762 m \[src: `panda.urdf` of PyPI example-robot-data 6.0.0, whose other inertial
/// figures equal Gaz et al.'s\]. Reflected motor inertias 0.6057 (A1, A2), 0.4625 (A3, A4),
/// 0.2055 (A5–A7) kg m² \[src: FR3 figures in Drake's README\].
pub fn panda() -> Chain {
    // (mass, com, [Ixx, Iyy, Izz], [Ixy, Ixz, Iyz])
    type Row = (f64, [f64; 3], [f64; 3], [f64; 3]);
    #[rustfmt::skip]
    let table: [Row; 7] = [
        (4.970684, [3.875e-3, 2.081e-3, -0.04762],        [0.70337, 0.70661, 0.009117],       [-1.39e-4, 6.772e-3, 1.9169e-2]),
        (0.646926, [-3.141e-3, -2.872e-2, 3.495e-3],      [7.962e-3, 2.811e-2, 2.5995e-2],    [-3.925e-3, 1.0254e-2, 7.04e-4]),
        (3.228604, [2.7518e-2, 3.9252e-2, -6.6502e-2],    [3.7242e-2, 3.6155e-2, 1.083e-2],   [-4.761e-3, -1.1396e-2, -1.2805e-2]),
        (3.587895, [-5.317e-2, 1.04419e-1, 2.7454e-2],    [2.5853e-2, 1.9552e-2, 2.8323e-2],  [7.796e-3, -1.332e-3, 8.641e-3]),
        (1.225946, [-1.1953e-2, 4.1065e-2, -3.8437e-2],   [3.5549e-2, 2.9474e-2, 8.627e-3],   [-2.117e-3, -4.037e-3, 2.29e-4]),
        (1.666555, [6.0149e-2, -1.4117e-2, -1.0517e-2],   [1.964e-3, 4.354e-3, 5.433e-3],     [1.09e-4, -1.158e-3, 3.41e-4]),
        (0.735522, [1.0517e-2, -4.252e-3, 6.1597e-2],     [1.2516e-2, 1.0027e-2, 4.815e-3],   [-4.28e-4, -1.196e-3, -7.41e-4]),
    ];
    let links = table.map(|(m, c, [ixx, iyy, izz], [ixy, ixz, iyz])| {
        #[rustfmt::skip]
        let inertia_com = Matrix3::new(
            ixx, ixy, ixz,
            ixy, iyy, iyz,
            ixz, iyz, izz,
        );
        LinkInertia {
            mass: m,
            com: Vector3::from(c),
            inertia_com,
        }
    });
    Chain {
        joints: panda_joints().map(JointFrame::Dh).to_vec(),
        links: links.to_vec(),
        rotor_inertia: vec![0.6057, 0.6057, 0.4625, 0.4625, 0.2055, 0.2055, 0.2055],
        gravity: GRAVITY,
    }
}

/// The modified-DH joints of [`panda`].
fn panda_joints() -> [DhJoint; 7] {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    std::array::from_fn(|i| DhJoint::new(a[i], alpha[i], d[i]))
}

/// Joint limits of the Table I arm, LWR4+-like **\[approx\]**.
///
/// Position ±170° (J1, J3, J5, J7) / ±120° (J2, J4, J6) and velocity 110, 110, 128, 128, 204,
/// 184, 184 °/s, torque 176, 176, 100, 100, 100, 38, 38 Nm: the LWR4+ data-sheet figures as
/// commonly quoted \[unverified\]. Acceleration and jerk: no public figure; set to the Panda's
/// order of magnitude \[approx\].
pub fn joint_limits_table_one() -> JointLimits {
    let deg = std::f64::consts::PI / 180.0;
    let q_max = [170.0, 120.0, 170.0, 120.0, 170.0, 120.0, 170.0].map(|v| v * deg);
    JointLimits {
        q_min: q_max.map(|v| -v),
        q_max,
        qd_max: [110.0, 110.0, 128.0, 128.0, 204.0, 184.0, 184.0].map(|v| v * deg),
        qdd_max: [10.0, 10.0, 10.0, 10.0, 15.0, 20.0, 20.0],
        qddd_max: [5000.0, 5000.0, 5000.0, 5000.0, 7500.0, 10000.0, 10000.0],
        tau_max: [176.0, 176.0, 100.0, 100.0, 100.0, 38.0, 38.0],
    }
}

/// Joint limits of the Panda \[src: libfranka figures, `fmu-src/plant/MODEL.md` §2.4; position
/// limits as in example-robot-data's `panda.urdf`, which equal libfranka's\].
pub fn joint_limits_panda() -> JointLimits {
    JointLimits {
        q_min: [
            -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
        ],
        q_max: [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973],
        qd_max: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61],
        qdd_max: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0],
        qddd_max: [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0],
        tau_max: [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Workspace, mass_matrix};

    /// The names parse back to their presets and are the serde form; anything else is refused
    /// with the list of valid names.
    #[test]
    fn robot_preset_names_parse_and_serialise() {
        for (name, preset) in [
            ("table_one", RobotPreset::TableOne),
            ("panda", RobotPreset::Panda),
        ] {
            assert_eq!(name.parse::<RobotPreset>(), Ok(preset));
            assert_eq!(preset.to_string(), name);
            assert_eq!(
                serde_json::to_string(&preset).unwrap(),
                format!("\"{name}\"")
            );
            let back: RobotPreset = serde_json::from_str(&format!("\"{name}\"")).unwrap();
            assert_eq!(back, preset);
        }
        for bad in ["Panda", " panda", "table one", "tableone", ""] {
            let e = bad.parse::<RobotPreset>().unwrap_err();
            assert_eq!(
                e.to_string(),
                format!("unknown robot {bad:?} (expected one of: table_one, panda)")
            );
        }
        assert!(serde_json::from_str::<RobotPreset>("\"lwr\"").is_err());
    }

    /// Each preset carries its own chain and limits.
    #[test]
    fn robot_presets_give_their_chains_and_limits() {
        assert_eq!(RobotPreset::TableOne.chain(), table_one());
        assert_eq!(RobotPreset::Panda.chain(), panda());
        assert_eq!(
            RobotPreset::TableOne.joint_limits(),
            joint_limits_table_one()
        );
        assert_eq!(RobotPreset::Panda.joint_limits(), joint_limits_panda());
        assert_ne!(table_one(), panda());
        for p in RobotPreset::ALL {
            let chain = p.chain();
            assert_eq!(chain.n(), 7);
            assert_eq!(chain.joints, p.dh_joints().map(JointFrame::Dh));
            chain.validate().unwrap();
        }
    }

    /// Inertia of a body about the frame origin, `I_c + m (|c|² 1 − c cᵀ)`.
    fn about_origin(l: &LinkInertia) -> Matrix3<f64> {
        l.inertia_com
            + (Matrix3::identity() * l.com.norm_squared() - l.com * l.com.transpose()) * l.mass
    }

    #[test]
    fn joined_bodies_keep_mass_first_and_second_moments() {
        let a = LinkInertia {
            mass: 0.3,
            com: Vector3::new(0.0, 0.0, 0.06),
            inertia_com: cylinder(0.3, 0.04, 0.03, 2),
        };
        let b = LinkInertia {
            mass: 0.5,
            com: Vector3::new(0.03, -0.01, 0.09),
            inertia_com: cuboid(0.5, [0.24, 0.08, 0.04]),
        };
        let j = join(&a, &b);
        assert!((j.mass - 0.8).abs() < 1e-15);
        assert!((j.com * j.mass - (a.com * a.mass + b.com * b.mass)).norm() < 1e-15);
        // Second moments about another point (the origin) add up.
        let diff = about_origin(&j) - (about_origin(&a) + about_origin(&b));
        assert!(diff.amax() < 1e-15, "{diff}");
        j.validate(6).unwrap();
    }

    #[test]
    fn cuboid_matches_the_thin_rod_limit() {
        // A long thin box about its short axes: m l² / 12.
        let i = cuboid(2.0, [1.0, 1e-6, 1e-6]);
        assert!((i[(1, 1)] - 2.0 / 12.0).abs() < 1e-9 && (i[(2, 2)] - 2.0 / 12.0).abs() < 1e-9);
        assert!(i[(0, 0)] < 1e-12);
    }

    /// The tool moves the wrist's two-mass elastic mode `ω² = K ((M⁻¹)₇₇ + 1/B₇)` well below
    /// the 500 Hz Nyquist frequency of a 1 kHz estimator at K = 1e4 Nm/rad (the bare flange:
    /// above 1 kHz).
    #[test]
    fn table_one_wrist_mode_is_below_nyquist() {
        let arm = table_one();
        let mut ws = Workspace::for_chain(&arm);
        let q = [0.0, 0.6, 0.0, -1.3, 0.0, 0.9, 0.0];
        let m_inv = mass_matrix(&arm, &mut ws, &q)
            .clone()
            .cholesky()
            .unwrap()
            .inverse();
        let f = (1e4 * (m_inv[(6, 6)] + 1.0 / arm.rotor_inertia[6])).sqrt() / std::f64::consts::TAU;
        assert!(f > 200.0 && f < 350.0, "{f} Hz");
        let mut bare = arm.clone();
        bare.links[6] = LinkInertia {
            mass: 0.3,
            com: Vector3::new(0.0, 0.0, 0.06),
            inertia_com: cylinder(0.3, 0.04, 0.03, 2),
        };
        let m_inv = mass_matrix(&bare, &mut ws, &q)
            .clone()
            .cholesky()
            .unwrap()
            .inverse();
        let f =
            (1e4 * (m_inv[(6, 6)] + 1.0 / bare.rotor_inertia[6])).sqrt() / std::f64::consts::TAU;
        assert!(f > 1000.0, "{f} Hz");
    }
}
