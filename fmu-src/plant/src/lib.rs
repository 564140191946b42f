//! plant (pure Rust, no FMI).
#![forbid(unsafe_code)]
