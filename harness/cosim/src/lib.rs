//! `cosim`: a generic FMI 2.0 Co-Simulation engine. It knows FMI 2.0 and SSP 1.0, not what
//! the FMUs it runs compute.
//!
//! - [`archive`] writes an `.fmu` (modelDescription, binaries per platform, documentation,
//!   resources).
//! - [`fmi`] imports FMUs: unpacks an `.fmu`, reads its modelDescription, resolves the 34
//!   functions of the `fmi2-api` table through `libloading`, and wraps each instance as a
//!   [`Slave`]; [`fmi::logger`] is the master's side of the FMI logger. It is the only module
//!   with `unsafe` code (`#![deny(unsafe_code)]` everywhere else).
//! - [`model_description`] reads modelDescription.xml (lenient, faithful to what it keeps).
//! - [`ssp`] reads and writes SSP 1.0 `SystemStructure.ssd` (zip or folder).
//! - [`slave`] is the trait the master drives ([`Slave`]); FMU instances and in-process models
//!   implement it.
//! - [`master`] steps a system: fixed or variable communication steps, Gauss–Seidel or Jacobi,
//!   a two-thread pipelined run with the same results, recording by name pattern.
//! - [`results`] holds recorded rows, streams them to CSV ([`results::CsvStream`]) and reads
//!   CSV back.
//! - [`replay`] plays recorded signals back as a component ([`replay::Replay`]).
//! - [`system`] loads an SSP into a [`Master`] and runs it to a CSV (flushed also on error).
//! - [`jobs`] runs independent jobs on every core; [`logging`] is a small stderr `log` backend;
//!   [`timing`] measures a master (timed slaves, a pass-through chain, thread CPU time).
//!
//! Dependencies point one way: `fmi` → `model_description`, `slave`; `master` → `slave`,
//! `results`, `model_description`; `replay` → `master`, `slave`; `system` → `fmi`, `ssp`, `master`, `results`; nothing points
//! back.
#![deny(unsafe_code)]
#![deny(missing_docs)]

pub mod archive;
pub mod fmi;
pub mod jobs;
pub mod logging;
pub mod master;
pub mod model_description;
pub mod replay;
pub mod results;
pub mod slave;
pub mod ssp;
pub mod system;
pub mod timing;

pub use master::{
    Component, Connection, Master, MasterConfig, MasterError, Order, ParameterValue, StepSchedule,
};
pub use results::Results;
pub use slave::{Slave, SlaveError, Status};
