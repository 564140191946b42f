//! The robot a packed FMU carries (`resources/robot.json`, written by `harness pack --robot`):
//! the JointTrajectory's robot for it ([`trajectory_robot`]: its limits and home) and its
//! variables table ([`robot_table`]), built once per process and robot ([`packed`]).

use fmi2::{Cache, Context, Interface, ModelError};
use robot::RobotModel;
use robot::resources::read_packed;
use trajectory::{JointLimits, TrajectorySetup};

use crate::variables::{Robot, Vars, table_for};

/// A packed robot's table and trajectory robot.
#[derive(Debug)]
pub struct Packed {
    /// The FMU's interface for the robot (its GUID salted with the robot's text).
    pub interface: Interface,
    /// The variables' handles.
    pub vars: Vars,
    /// The robot (name, limits, default postures).
    pub robot: Robot,
}

/// `model`'s joint limits: position (none for a continuous joint), velocity, acceleration; no
/// jerk limit.
pub fn joint_limits(model: &RobotModel) -> JointLimits {
    let j = &model.joints;
    JointLimits {
        q_min: j
            .iter()
            .map(|p| p.limits.position.map_or(f64::NEG_INFINITY, |[lo, _]| lo))
            .collect(),
        q_max: j
            .iter()
            .map(|p| p.limits.position.map_or(f64::INFINITY, |[_, hi]| hi))
            .collect(),
        qd_max: j.iter().map(|p| p.limits.velocity).collect(),
        qdd_max: j.iter().map(|p| p.limits.acceleration).collect(),
        qddd_max: None,
    }
}

/// The trajectory robot of `model`: [`TrajectorySetup::from_limits`] of its limits, centred
/// on the robot's home: where the home differs from the rule's (mid-range), the default
/// motions move with it and each excursion shrinks to 0.4 of the room to the nearer limit.
///
/// # Errors
/// Limits the trajectory cannot use, or a home whose motions leave the limits, named.
pub fn trajectory_robot(model: &RobotModel) -> Result<Robot, ModelError> {
    let bad =
        |e: trajectory::TrajectoryError| ModelError::error(format!("robot {:?}: {e}", model.name));
    let limits = joint_limits(model);
    let mut setup = TrajectorySetup::from_limits(limits).map_err(bad)?;
    for (j, p) in model.joints.iter().enumerate() {
        let shift = p.home - setup.home[j];
        if shift == 0.0 {
            continue;
        }
        setup.home[j] = p.home;
        let room = setup.limits.room(j, p.home);
        let e = setup.excursion[j].min(trajectory::EXCURSION_FRACTION * room);
        let scale = if setup.excursion[j] > 0.0 {
            e / setup.excursion[j]
        } else {
            0.0
        };
        setup.excursion[j] = e;
        setup.calibration_amplitude[j] *= scale;
        for w in &mut setup.waypoints {
            // Each waypoint keeps its offset from home, scaled like the excursion.
            let offset = w.q[j] - (p.home - shift);
            w.q[j] = p.home + scale * offset;
        }
    }
    setup.check().map_err(bad)?;
    Ok(Robot {
        name: model.name.clone(),
        setup,
    })
}

/// The JointTrajectory's table for `model`, its GUID salted with `identity` (the exact text of
/// the `robot.json` the FMU carries), and the robot.
///
/// # Errors
/// As [`trajectory_robot`] and [`table_for`].
pub fn robot_table(model: &RobotModel, identity: &str) -> Result<Packed, ModelError> {
    let robot = trajectory_robot(model)?;
    let (interface, vars) =
        table_for(&robot).map_err(|e| ModelError::error(format!("robot {:?}: {e}", model.name)))?;
    Ok(Packed {
        interface: interface.with_identity(identity),
        vars,
        robot,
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
