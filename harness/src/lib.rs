//! qddot's studies, on the generic [`cosim`] engine: the three FMUs and their names
//! ([`fmus`]), where the workspace and the packed FMUs are ([`workspace`]), the three systems
//! built in one place ([`systems`]: default, calibration, study), packing ([`pack`]) with the
//! FMUs' Windows binaries ([`win64`]), the accelerometer calibration and its scoring
//! ([`calibrate`]), the default study ([`demo`]) with its error figures ([`metrics`]) and plots
//! ([`plot`]), its speed ([`bench`]), and one scored run, the unit of the studies ([`score`]); estimation from a recorded log
//! ([`estimate`]).
//!
//! Dependencies point one way: `fmus` ← `workspace` ← `systems` ← `pack` ← `calibrate` ←
//! `demo` ← `bench`; `win64` (← `fmus`, `workspace`) ← `pack`; `score` ← `systems`,
//! `metrics`; `estimate` ← `systems`; `metrics` and `plot` stand alone. The harness never links the FMU crates (they
//! all export `fmi2DoStep`): it loads their built shared libraries through [`cosim`].
#![deny(unsafe_code)]
#![deny(missing_docs)]

pub mod bench;
pub mod calibrate;
pub mod demo;
pub mod estimate;
pub mod fault;
pub mod fmus;
pub mod metrics;
pub mod pack;
pub mod placement;
pub mod plot;
pub mod robots;
pub mod score;
pub mod systems;
pub mod win64;
pub mod workspace;
