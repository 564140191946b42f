//! What the tests that run the `harness` binary on the workspace's packed FMUs share.

use std::process::{Command, Output};
use std::sync::Once;

use harness::pack::pack;
use harness::workspace::{Workspace, needs_pack};

/// The workspace, its target/fmu packed first (once per test binary) when missing or stale.
#[allow(clippy::unwrap_used)] // tests may unwrap (house rule)
pub fn packed() -> Workspace {
    static PACK: Once = Once::new();
    let ws = Workspace::locate();
    PACK.call_once(|| {
        if needs_pack(&ws) {
            pack(&ws, true).unwrap();
        }
    });
    ws
}

/// Runs the `harness` binary with `args`.
#[allow(clippy::unwrap_used)] // tests may unwrap (house rule)
pub fn harness(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_harness"))
        .args(args)
        .output()
        .unwrap()
}
