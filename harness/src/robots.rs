//! Which robot `harness pack --robot ROBOT` packs: a preset (`table_one`, `panda`) or a URDF
//! file, with the optional joints file and sensor layout ([`RobotRequest`]), made into the
//! [`RobotModel`] every FMU carries as `resources/robot.json` ([`robot_model`]).
//!
//! Everything is read and checked before anything is written: a refused input leaves the
//! output directory as it was.

use std::path::{Path, PathBuf};

use kinematics::RobotPreset;
use plant::PlantConfig;
use robot::model::{JointParams, Limits};
use robot::{RobotError, RobotModel};

/// What the user asked to pack.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RobotRequest {
    /// `table_one`, `panda` or a URDF path (`None`: the default robot).
    pub robot: Option<String>,
    /// `--tip LINK` (URDF only).
    pub tip: Option<String>,
    /// `--joints FILE`.
    pub joints: Option<PathBuf>,
    /// `--sensors FILE` (the layout).
    pub sensors: Option<PathBuf>,
    /// `--package-path DIR` (repeatable): where `package://` mesh filenames are looked for,
    /// before `ROS_PACKAGE_PATH` ([`load_meshes`]).
    pub package_path: Vec<PathBuf>,
}

/// Why a robot could not be made from the request.
#[derive(Debug, thiserror::Error)]
pub enum RobotRequestError {
    /// A file cannot be read.
    #[error("{}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// The robot description was refused.
    #[error(transparent)]
    Robot(#[from] RobotError),
    /// An option that does not apply.
    #[error("{0}")]
    Usage(String),
}

impl RobotRequest {
    /// Whether this is the default robot exactly as the committed modelDescriptions describe
    /// it (no robot, or `table_one` without a joints or sensors file): packed without a
    /// `robot.json`.
    pub fn is_default(&self) -> bool {
        self.robot
            .as_deref()
            .is_none_or(|r| r == RobotPreset::TableOne.as_str())
            && self.joints.is_none()
            && self.sensors.is_none()
    }

    /// The robot's name as `target/fmu/<name>/` and `out/<name>/` use it: the preset's name,
    /// or the URDF file's stem.
    pub fn name(&self) -> String {
        match self.robot.as_deref() {
            None => RobotPreset::TableOne.as_str().to_owned(),
            Some(r) if r.parse::<RobotPreset>().is_ok() => r.to_owned(),
            Some(r) => Path::new(r)
                .file_stem()
                .map_or_else(|| r.to_owned(), |s| s.to_string_lossy().into_owned()),
        }
    }
}

fn read(path: &Path) -> Result<String, RobotRequestError> {
    std::fs::read_to_string(path).map_err(|source| RobotRequestError::Read {
        path: path.to_path_buf(),
        source,
    })
}

/// The drive parameters and limits of a preset's joints: exactly the plant's and the
/// trajectory's defaults for it (stiffness, modal damping ratio, rotor inertia, friction,
/// controller gains, the initial posture as home; the preset's position, velocity,
/// acceleration and torque limits).
pub fn preset_joint_params(preset: RobotPreset) -> Vec<JointParams> {
    let c = PlantConfig {
        robot: preset.into(),
        ..PlantConfig::default()
    };
    let chain = preset.chain();
    let limits = preset.joint_limits();
    let zeta = match c.joint.damping {
        plant::Damping::ModalRatio { zeta } => zeta,
        plant::Damping::Explicit { .. } => 0.05,
    };
    (0..chain.n())
        .map(|i| JointParams {
            stiffness: c.joint.stiffness[i],
            damping_ratio: zeta,
            rotor_inertia: chain.rotor_inertia[i],
            viscous_friction: c.friction.viscous[i],
            coulomb_friction: c.friction.coulomb[i],
            kp: c.controller.kp[i],
            kd: c.controller.kd[i],
            home: c.initial_q[i],
            limits: Limits {
                position: Some([limits.q_min[i], limits.q_max[i]]),
                velocity: limits.qd_max[i],
                acceleration: limits.qdd_max[i],
                effort: limits.tau_max[i],
            },
        })
        .collect()
}

/// The robot description of `req` (`None` for the default robot, [`RobotRequest::is_default`]),
/// every file read and checked.
///
/// # Errors
/// A file that cannot be read, a refused URDF, joints file or layout (naming the file, the
/// element and the line where the parser gives one), `--tip` without a URDF.
pub fn robot_model(req: &RobotRequest) -> Result<Option<RobotModel>, RobotRequestError> {
    if req.is_default() {
        return Ok(None);
    }
    let robot = req
        .robot
        .clone()
        .unwrap_or_else(|| RobotPreset::TableOne.as_str().to_owned());
    let joints = req.joints.as_deref().map(read).transpose()?;
    let sensors = req.sensors.as_deref().map(read).transpose()?;
    let name_of = |p: &Option<PathBuf>| p.as_ref().map(|p| p.display().to_string());
    let (joints_name, sensors_name) = (name_of(&req.joints), name_of(&req.sensors));
    let joints_file = joints.as_deref().zip(joints_name.as_deref());
    let layout_file = sensors.as_deref().zip(sensors_name.as_deref());
    let model = if let Ok(preset) = robot.parse::<RobotPreset>() {
        if req.tip.is_some() {
            return Err(RobotRequestError::Usage(format!(
                "--tip applies to a URDF, not to the preset {robot}"
            )));
        }
        if req.joints.is_some() {
            return Err(RobotRequestError::Usage(format!(
                "--joints applies to a URDF; the preset {robot} has its own drive parameters (give a URDF of it to change them)"
            )));
        }
        RobotModel::from_chain(
            preset.as_str(),
            &format!("preset {}", preset.as_str()),
            preset.chain(),
            preset_joint_params(preset),
            layout_file,
        )?
    } else {
        let path = PathBuf::from(&robot);
        let text = read(&path)?;
        RobotModel::from_urdf(
            &text,
            &path.display().to_string(),
            req.tip.as_deref(),
            joints_file,
            layout_file,
        )?
    };
    model.validate()?;
    Ok(Some(model))
}

/// Reads the STL collision meshes of `model` when the request's robot is a URDF file: their
/// filenames relative to the URDF's folder, `file://`, or `package://` through
/// `--package-path` and then `ROS_PACKAGE_PATH` ([`robot::mesh::resolve`]). A mesh not found
/// or unreadable stays unread (said in its [`robot::mesh::MeshLoad`]). Nothing for a preset.
pub fn load_meshes(req: &RobotRequest, model: &mut RobotModel) -> Vec<robot::mesh::MeshLoad> {
    let Some(robot) = req.robot.as_deref() else {
        return Vec::new();
    };
    if robot.parse::<RobotPreset>().is_ok() {
        return Vec::new();
    }
    let path = Path::new(robot);
    let dirs = robot::mesh::package_dirs(
        &req.package_path,
        std::env::var_os("ROS_PACKAGE_PATH").as_deref(),
    );
    robot::mesh::load_meshes(&mut model.collision, path.parent(), &dirs)
}
