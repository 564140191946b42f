//! The robot a packed FMU carries (`resources/robot.json`, written by `harness pack --robot`):
//! the JointStateEstimator's start values for it ([`joint_defaults`]) and its variables table
//! ([`robot_table`]), built once per process and robot ([`packed`]).

use fmi2::{Cache, Context, Interface, ModelError};
use kinematics::Chain;
use nalgebra::Vector3;
use robot::RobotModel;
use robot::resources::read_packed;

use crate::variables::{JointDefaults, Vars, table_with};

/// A packed robot's table and chain.
#[derive(Debug)]
pub struct Packed {
    /// The FMU's interface for the robot (its GUID salted with the robot's text).
    pub interface: Interface,
    /// The variables' handles.
    pub vars: Vars,
    /// The chain (`robot = "custom"` selects it).
    pub chain: Chain,
}

/// The start values of `model`'s table: the nominal sensor layout, no bias, the joints at
/// home, `robot = "custom"` (its chain), `sensor_mounted[i]` = the links that carry a sensor
/// (`RobotModel::mounted`).
pub fn joint_defaults(model: &RobotModel) -> JointDefaults {
    JointDefaults {
        sensor_poses: model.sensors.clone(),
        sensor_biases: vec![Vector3::zeros(); model.n()],
        initial_q: model.joints.iter().map(|j| j.home).collect(),
        robot: "custom".to_owned(),
        sensor_mounted: model.mounted.clone(),
    }
}

/// The JointStateEstimator's table for `model`, its GUID salted with `identity` (the exact
/// text of the `robot.json` the FMU carries), and the chain.
///
/// # Errors
/// As [`table_with`].
pub fn robot_table(model: &RobotModel, identity: &str) -> Result<Packed, ModelError> {
    let (interface, vars) = table_with(&joint_defaults(model))
        .map_err(|e| ModelError::error(format!("robot {:?}: {e}", model.name)))?;
    Ok(Packed {
        interface: interface.with_identity(identity),
        vars,
        chain: model.chain.clone(),
    })
}

static PACKED: Cache<Packed> = Cache::new();

/// The packed robot of the instance `ctx` describes: `None` without `resources/robot.json`
/// (the default robot).
///
/// # Errors
/// A `robot.json` that cannot be read or used.
pub fn packed(ctx: &Context) -> Result<Option<&'static Packed>, ModelError> {
    let Some(p) =
        read_packed(ctx.resource_dir.as_deref()).map_err(|e| ModelError::error(e.to_string()))?
    else {
        return Ok(None);
    };
    PACKED
        .get_or_try_insert(&p.text, || robot_table(&p.model, &p.text))
        .map(Some)
}
