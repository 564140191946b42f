//! The robot a packed FMU carries (`resources/robot.json`, written by `harness pack --robot`):
//! the plant configuration it gives ([`plant_config`]) and the FMU's variables table for it
//! ([`robot_table`]), built once per process and robot ([`packed`]).

use fmi2::{Cache, Context, Interface, ModelError};
use kinematics::Chain;
use plant::{Damping, PlantConfig, RobotParameters};
use robot::RobotModel;
use robot::resources::read_packed;

use crate::variables::{Vars, table_with};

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

/// The plant configuration of `model`: its chain (with the joints' rotor inertias `B`), and per
/// joint the initial posture (`home`), `K`, friction, controller gains, the motor torque
/// limit (the joint's effort limit) and the sensors' nominal and true mountings; everything else as [`PlantConfig::default`] has it. The
/// plant takes one modal damping ratio for all joints: the joints' `damping_ratio` must agree.
///
/// # Errors
/// Differing damping ratios; the plant's validation of the result.
pub fn plant_config(model: &RobotModel) -> Result<PlantConfig, ModelError> {
    let j = &model.joints;
    let zeta = j.first().map_or(0.05, |p| p.damping_ratio);
    if let Some(k) = j.iter().position(|p| p.damping_ratio != zeta) {
        return Err(ModelError::error(format!(
            "robot {:?}: joint {} has damping ratio {}, joint 1 {zeta}; the FlexibleJointArm takes one modal damping ratio for all joints",
            model.name,
            k + 1,
            j[k].damping_ratio
        )));
    }
    let mut chain = model.chain.clone();
    chain.rotor_inertia = j.iter().map(|p| p.rotor_inertia).collect();
    let params = RobotParameters {
        initial_q: j.iter().map(|p| p.home).collect(),
        stiffness: j.iter().map(|p| p.stiffness).collect(),
        friction_viscous: j.iter().map(|p| p.viscous_friction).collect(),
        friction_coulomb: j.iter().map(|p| p.coulomb_friction).collect(),
        kp: j.iter().map(|p| p.kp).collect(),
        kd: j.iter().map(|p| p.kd).collect(),
        nominal_poses: model.sensors.clone(),
        true_poses: model.true_sensors.clone(),
    };
    let mut c = PlantConfig::for_custom_robot(chain, params)
        .map_err(|e| ModelError::error(format!("robot {:?}: {e}", model.name)))?;
    c.joint.damping = Damping::ModalRatio { zeta };
    // URDF `<limit effort>` (or the joints file's `effort_limit`): the drive's torque bound.
    c.controller.torque_limit = Some(j.iter().map(|p| p.limits.effort).collect());
    c.validate()
        .map_err(|e| ModelError::error(format!("robot {:?}: {e}", model.name)))?;
    Ok(c)
}

/// The FlexibleJointArm's table for `model`, its GUID salted with `identity` (the exact text
/// of the `robot.json` the FMU carries), and the chain.
///
/// # Errors
/// As [`plant_config`] and [`table_with`].
pub fn robot_table(model: &RobotModel, identity: &str) -> Result<Packed, ModelError> {
    let c = plant_config(model)?;
    let (interface, vars) =
        table_with(&c).map_err(|e| ModelError::error(format!("robot {:?}: {e}", model.name)))?;
    Ok(Packed {
        interface: interface.with_identity(identity),
        vars,
        chain: c.robot.chain(),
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

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests may unwrap

    use super::*;
    use robot::{JointParams, Limits};

    /// A packed robot's plant clips each motor torque at the joint's effort limit (the
    /// URDF's `<limit effort>`, or the joints file's `effort_limit`).
    #[test]
    fn the_effort_limits_bound_the_motor_torque() {
        let chain = kinematics::presets::panda();
        let effort = [87.0, 86.0, 85.0, 84.0, 12.0, 11.0, 10.0];
        let joints = (0..7)
            .map(|i| JointParams {
                stiffness: 1e4,
                damping_ratio: 0.05,
                rotor_inertia: 0.3,
                viscous_friction: 0.0,
                coulomb_friction: 0.0,
                kp: 1000.0,
                kd: 50.0,
                home: 0.0,
                limits: Limits {
                    position: None,
                    velocity: 2.0,
                    acceleration: 10.0,
                    effort: effort[i],
                },
            })
            .collect();
        let model = RobotModel::from_chain("arm", "test", chain, joints, None).unwrap();
        let c = plant_config(&model).unwrap();
        assert_eq!(
            c.controller.torque_limit.as_deref(),
            Some(effort.as_slice())
        );
    }
}
