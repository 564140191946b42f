//! The FlexibleJointArm FMU.
