//! `qddot-fmi-battery FMU_DIR OUT_FILE [IMPORT]`: loads `JointTrajectory.fmu`,
//! `FlexibleJointArm.fmu` and `JointStateEstimator.fmu` from `FMU_DIR` through the FMI 2.0 C
//! API, with the binary of the platform it was built for (`binaries/win64/*.dll` when
//! cross-compiled for `x86_64-pc-windows-gnu` and run under Wine or Windows,
//! `binaries/linux64/*.so` natively on Linux), runs the battery of [`battery`] and writes
//! `OUT_FILE`: one line per check, the FMUs' log messages, the output names and the bits of
//! every output at every communication point (`step K …`), and `OUT_FILE.<id>.fmustate`, the
//! three FMU states serialized before step 501. With `IMPORT` (another run's `OUT_FILE`), that
//! run's `.fmustate` files are deserialized and replayed as well (`imported-step K …`).
//! The file never names the platform: `tests/wine.rs` compares a Windows and a Linux run.
//!
//! Exit status 0 when every check passed, 1 when one failed (each printed), 2 on an error
//! that stopped the battery.

mod battery;
mod fmu;

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context as _, Result, bail};

/// The FMUs, in the coupled run's order (trajectory → plant → estimator).
const MODELS: [&str; 3] = ["JointTrajectory", "FlexibleJointArm", "JointStateEstimator"];

fn run() -> Result<Vec<String>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (dir, out, import) = match args.as_slice() {
        [dir, out] => (dir, out, None),
        [dir, out, import] => (dir, out, Some(import)),
        _ => bail!("usage: qddot-fmi-battery FMU_DIR OUT_FILE [IMPORT]"),
    };
    let dir = PathBuf::from(dir);
    let mut fmus = Vec::new();
    for id in MODELS {
        let f = fmu::Fmu::load(&fmu::fmu_path(&dir, id))?;
        if f.id != id {
            bail!("{id}.fmu has modelIdentifier {}", f.id);
        }
        fmus.push(f);
    }
    let mut report = battery::Report::default();
    report.lines.push(format!(
        "qddot-fmi-battery: {} steps of {} s, states saved before step {}",
        battery::STEPS,
        battery::H,
        battery::SAVE_AT
    ));
    for f in &fmus {
        report.lines.push(format!("fmu {} guid {}", f.id, f.guid));
        battery::bad_inputs(f, &mut report)?;
    }
    let imported = match import {
        Some(prefix) => Some(
            MODELS
                .iter()
                .map(|id| {
                    let path = format!("{prefix}.{id}.fmustate");
                    std::fs::read(&path).with_context(|| format!("reading {path}"))
                })
                .collect::<Result<Vec<_>>>()?,
        ),
        None => None,
    };
    battery::coupled(
        [&fmus[0], &fmus[1], &fmus[2]],
        imported.as_deref(),
        &mut report,
    )?;
    let mut text = report.lines.join("\n");
    text.push('\n');
    std::fs::write(out, text).with_context(|| format!("writing {out}"))?;
    for (id, bytes) in &report.states {
        let path = format!("{out}.{id}.fmustate");
        std::fs::write(&path, bytes).with_context(|| format!("writing {path}"))?;
    }
    println!(
        "qddot-fmi-battery ({}): {} checks, {} failed; wrote {out}",
        fmu::PLATFORM,
        report
            .lines
            .iter()
            .filter(|l| l.starts_with("check "))
            .count(),
        report.failures.len()
    );
    Ok(report.failures)
}

fn main() -> ExitCode {
    match run() {
        Ok(failures) if failures.is_empty() => ExitCode::SUCCESS,
        Ok(failures) => {
            for f in failures {
                eprintln!("FAILED: {f}");
            }
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
    }
}
