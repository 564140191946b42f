//! The JointTrajectory FMU.
