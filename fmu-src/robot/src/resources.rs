//! The robot description a packed FMU carries: `resources/robot.json` ([`ROBOT_FILE`]),
//! written by `harness pack --robot …` and read by every FMU at instantiation. An FMU without
//! it is the default robot's (the Table I arm, as the committed `modelDescription/` says).

use std::path::Path;

use crate::model::{RobotError, RobotModel};

/// The file name under an FMU's `resources/`.
pub const ROBOT_FILE: &str = "robot.json";

/// A robot description read from an FMU's resources: its text (the FMU's identity, mixed into
/// its GUID) and the parsed, validated model.
#[derive(Debug, Clone)]
pub struct PackedRobot {
    /// The file's text, exactly.
    pub text: String,
    /// The robot.
    pub model: RobotModel,
}

/// The robot of the FMU whose resources are in `resource_dir`: `None` without a resource
/// directory or without [`ROBOT_FILE`] in it (the default robot).
///
/// # Errors
/// A file that exists and cannot be read or is not a valid robot description.
pub fn read_packed(resource_dir: Option<&Path>) -> Result<Option<PackedRobot>, RobotError> {
    let Some(dir) = resource_dir else {
        return Ok(None);
    };
    let path = dir.join(ROBOT_FILE);
    if !path.is_file() {
        return Ok(None);
    }
    let file = path.display().to_string();
    let text = std::fs::read_to_string(&path).map_err(|e| RobotError::File {
        file: file.clone(),
        message: e.to_string(),
    })?;
    let model = RobotModel::from_json(&text).map_err(|e| RobotError::File {
        file,
        message: e.to_string(),
    })?;
    Ok(Some(PackedRobot { text, model }))
}
