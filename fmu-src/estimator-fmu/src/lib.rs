//! The JointStateEstimator FMU.
