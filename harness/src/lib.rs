//! qddot harness: the co-simulation master and study runner for the qddot FMUs.
//!
//! - [`fmi`] imports FMI 2.0 Co-Simulation FMUs through `libloading` with hand-declared C
//!   types and a small C logger shim (built by `build.rs`); it is the only module with
//!   `unsafe` code (enforced by `#![deny(unsafe_code)]` here).
//! - [`model_description`] reads modelDescription.xml leniently.
//! - [`ssp`] reads and writes SSP 1.0 `SystemStructure.ssd` (zip or folder).
//! - [`master`] steps a system of [`Slave`]s: fixed or variable communication steps,
//!   Gauss–Seidel (default) or Jacobi, recording by name pattern.
//! - [`results`] is the CSV format, [`metrics`] the estimation-error figures (RMSE, max error,
//!   lag), [`plot`] the PNG figures.
//! - [`system`] loads an SSP into a master and runs it; [`pack`] builds and zips our FMUs and
//!   writes `target/fmu/default.ssp`; [`demo`] is the default study and [`bench`] measures
//!   its speed (`harness bench-demo`); [`calibrate`] runs the accelerometer calibration
//!   (`target/fmu/calibration.ssp`) and scores it against the plant's true sensors.
//!
//! The harness never links the FMU crates (they all export `fmi2DoStep`); it loads their
//! built shared libraries.
#![deny(unsafe_code)]
#![deny(missing_docs)]

pub mod bench;
pub mod calibrate;
pub mod demo;
pub mod fmi;
pub mod logging;
pub mod master;
pub mod metrics;
pub mod model_description;
pub mod pack;
pub mod plot;
pub mod results;
pub mod slave;
pub mod ssp;
pub mod system;

pub use master::{
    Component, Connection, Master, MasterConfig, MasterError, Order, ParameterValue, StepSchedule,
};
pub use results::Results;
pub use slave::{Slave, SlaveError, Status};
