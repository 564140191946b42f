//! The Co-Simulation state machine as a table: one row per function, one bit per state
//! (the shape of Reference-FMUs' `MASK_fmi2*`), plus the documented leniencies.
//!
//! States follow the standard's CS state table (FMI 2.0.5, §4.2.4). This FMU never runs
//! asynchronously, so `stepInProgress` and `stepCanceled` are never entered; they are kept in
//! the table so that it reads like the standard.
//!
//! Where real masters break the table, the table is lenient, on purpose:
//! - inputs may be set in `Instantiated`, before `fmi2SetupExperiment` (FMUChecker `-i`, fmi-sim);
//! - every variable may be read during `InitializationMode` (libcosim, FMUChecker read all);
//! - `fmi2Terminate` is accepted after an error (FMUChecker calls it).

use serde::{Deserialize, Serialize};

/// The state of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for `fmi2DoStep` (`slaveInitialized`/`stepComplete`).
    StepComplete,
    /// Never entered: no asynchronous steps.
    StepInProgress,
    /// After `fmi2DoStep` returned `fmi2Discard`.
    StepFailed,
    /// Never entered: no asynchronous steps.
    StepCanceled,
    /// After `fmi2Terminate`.
    Terminated,
    /// After any call returned `fmi2Error`.
    Error,
    /// After any call returned `fmi2Fatal`.
    Fatal,
}

impl State {
    const fn bit(self) -> u16 {
        1 << (self as u16)
    }
}

/// Every function of the common and Co-Simulation API that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Func {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetValue,
    SetValue,
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
}

use State::*;

const fn mask(states: &[State]) -> u16 {
    let mut m = 0;
    let mut i = 0;
    while i < states.len() {
        m |= states[i].bit();
        i += 1;
    }
    m
}

const ALL_BUT_FATAL: u16 = mask(&[
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
]);

/// The table: which states each function may be called in. `SetValue` rows are refined per
/// variable by [`crate::Interface`] (causality, variability, initial).
pub const TABLE: [(Func, u16); 21] = [
    (Func::SetDebugLogging, ALL_BUT_FATAL),
    (Func::FreeInstance, ALL_BUT_FATAL | Fatal.bit()),
    (Func::SetupExperiment, mask(&[Instantiated])),
    (Func::EnterInitializationMode, mask(&[Instantiated])),
    (Func::ExitInitializationMode, mask(&[InitializationMode])),
    // lenient: Terminate after Error (FMUChecker)
    (Func::Terminate, mask(&[StepComplete, StepFailed, Error])),
    (Func::Reset, ALL_BUT_FATAL),
    // lenient: everything may be read during initialization
    (
        Func::GetValue,
        mask(&[
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
        ]),
    ),
    // lenient: inputs before SetupExperiment (checked per variable)
    (
        Func::SetValue,
        mask(&[Instantiated, InitializationMode, StepComplete]),
    ),
    (Func::GetFmuState, ALL_BUT_FATAL),
    (Func::SetFmuState, ALL_BUT_FATAL),
    (Func::FreeFmuState, ALL_BUT_FATAL),
    (Func::SerializedFmuStateSize, ALL_BUT_FATAL),
    (Func::SerializeFmuState, ALL_BUT_FATAL),
    (Func::DeSerializeFmuState, ALL_BUT_FATAL),
    (
        Func::GetDirectionalDerivative,
        mask(&[
            InitializationMode,
            StepComplete,
            StepFailed,
            StepCanceled,
            Terminated,
            Error,
        ]),
    ),
    (
        Func::SetRealInputDerivatives,
        mask(&[Instantiated, InitializationMode, StepComplete]),
    ),
    (
        Func::GetRealOutputDerivatives,
        mask(&[StepComplete, StepFailed, StepCanceled, Terminated, Error]),
    ),
    (Func::DoStep, mask(&[StepComplete])),
    (Func::CancelStep, mask(&[StepInProgress])),
    (
        Func::GetStatus,
        mask(&[StepComplete, StepInProgress, StepFailed, Terminated]),
    ),
];

/// Whether `func` may be called in `state` according to [`TABLE`].
pub fn allowed(func: Func, state: State) -> bool {
    TABLE
        .iter()
        .find(|(f, _)| *f == func)
        .is_some_and(|(_, m)| m & state.bit() != 0)
}

/// Every state, for tests and generated call matrices.
pub const ALL_STATES: [State; 9] = [
    Instantiated,
    InitializationMode,
    StepComplete,
    StepInProgress,
    StepFailed,
    StepCanceled,
    Terminated,
    Error,
    Fatal,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_has_exactly_one_row() {
        use Func::*;
        let all = [
            SetDebugLogging,
            FreeInstance,
            SetupExperiment,
            EnterInitializationMode,
            ExitInitializationMode,
            Terminate,
            Reset,
            GetValue,
            SetValue,
            GetFmuState,
            SetFmuState,
            FreeFmuState,
            SerializedFmuStateSize,
            SerializeFmuState,
            DeSerializeFmuState,
            GetDirectionalDerivative,
            SetRealInputDerivatives,
            GetRealOutputDerivatives,
            DoStep,
            CancelStep,
            GetStatus,
        ];
        for f in all {
            assert_eq!(TABLE.iter().filter(|(g, _)| *g == f).count(), 1, "{f:?}");
        }
    }

    #[test]
    fn standard_rows() {
        // Straight from the standard's CS state table.
        assert!(allowed(Func::DoStep, StepComplete));
        for s in ALL_STATES.into_iter().filter(|s| *s != StepComplete) {
            assert!(!allowed(Func::DoStep, s), "DoStep in {s:?}");
        }
        assert!(allowed(Func::SetupExperiment, Instantiated));
        assert!(!allowed(Func::SetupExperiment, InitializationMode));
        assert!(!allowed(Func::ExitInitializationMode, Instantiated));
        assert!(!allowed(Func::GetValue, Instantiated));
        assert!(allowed(Func::GetValue, Terminated));
        assert!(!allowed(Func::Reset, Fatal));
        assert!(allowed(Func::FreeInstance, Fatal));
        assert!(!allowed(Func::CancelStep, StepComplete));
    }

    #[test]
    fn documented_leniencies() {
        assert!(
            allowed(Func::Terminate, Error),
            "FMUChecker terminates after Error"
        );
        assert!(
            allowed(Func::GetValue, InitializationMode),
            "libcosim reads all in Init"
        );
        assert!(
            allowed(Func::SetValue, Instantiated),
            "inputs before SetupExperiment"
        );
        assert!(!allowed(Func::Terminate, Instantiated));
        assert!(!allowed(Func::Terminate, Terminated));
    }
}
