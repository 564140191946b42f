//! Packing our FMUs and writing the systems.
//!
//! `harness pack` runs `cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu`
//! (the shared libraries and each crate's `describe` binary), then for each FMU:
//! 1. `target/release/<package>-describe --out DIR` writes the FMU's `modelDescription.xml`
//!    and `documentation/index.html` from its variables table; the modelDescription must be
//!    byte-identical to the committed `modelDescription/<modelIdentifier>.xml`
//!    ([`PackError::Stale`] otherwise, naming the command that regenerates it);
//! 2. the library `target/release/lib<libname>.so` is copied without its debug info
//!    (`strip --strip-debug`, else `objcopy --strip-debug`, else as built) and checked with
//!    `nm -D --defined-only` (when `nm` is installed) to export exactly the 34 FMI 2.0
//!    Co-Simulation functions;
//! 3. `target/fmu/<modelIdentifier>.fmu` is written ([`cosim::archive::write_fmu`]):
//!    `modelDescription.xml`, `binaries/linux64/<modelIdentifier>.so`,
//!    `binaries/win64/<modelIdentifier>.dll` (cross-compiled, stripped and checked by
//!    [`crate::win64`]; left out, with a warning saying why, when the machine has no
//!    `x86_64-pc-windows-gnu` target or no mingw-w64 linker), `documentation/index.html`.
//!
//! Then [`crate::systems`] writes `target/fmu/default.ssp` and `target/fmu/calibration.ssp`,
//! loading every packed FMU once with its modelDescription's GUID (a binary that refuses it is
//! stale too).

use std::path::{Path, PathBuf};
use std::process::Command;

use cosim::archive::{ArchiveError, FmuContents, Platform, write_fmu};
use cosim::fmi::FUNCTION_NAMES;

use crate::fmus::{FmuCrate, OUR_FMUS};
use crate::systems::{SystemsError, write_calibration_ssp, write_default_ssp};
use crate::workspace::Workspace;

/// The command that regenerates the committed modelDescriptions.
pub const BLESS_COMMAND: &str = "QDDOT_BLESS=1 cargo test --workspace model_description";

/// Why packing failed.
#[derive(Debug, thiserror::Error)]
pub enum PackError {
    /// File-system failure.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// `cargo build` or a `describe` binary failed.
    #[error("{0}")]
    Build(String),
    /// A required input file is missing.
    #[error("{what} not found at {} ({hint})", path.display())]
    Missing {
        /// What is missing.
        what: String,
        /// Where it was expected.
        path: PathBuf,
        /// How to make it.
        hint: String,
    },
    /// The committed modelDescription differs from the one the built crate describes.
    #[error("{} is stale (the variables table of {package} changed): run `{BLESS_COMMAND}` and commit it", xml.display())]
    Stale {
        /// `modelDescription/<modelIdentifier>.xml`.
        xml: PathBuf,
        /// The FMU crate.
        package: &'static str,
    },
    /// The `.fmu` could not be written.
    #[error(transparent)]
    Archive(#[from] ArchiveError),
    /// The library does not export exactly the 34 FMI 2.0 CS functions.
    #[error("{}: {message}", library.display())]
    Exports {
        /// The shared library.
        library: PathBuf,
        /// Missing and extra symbols.
        message: String,
    },
    /// A system could not be written.
    #[error(transparent)]
    Systems(#[from] SystemsError),
    /// The Windows build or a Windows binary failed.
    #[error(transparent)]
    Win64(#[from] crate::win64::Win64Error),
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackError + '_ {
    move |source| PackError::Io {
        path: path.to_owned(),
        source,
    }
}

/// `cargo build --release -p plant-fmu -p estimator-fmu -p trajectory-fmu`.
pub fn cargo_build_release(ws: &Workspace) -> Result<(), PackError> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&ws.root).args(["build", "--release"]);
    for c in OUR_FMUS {
        cmd.args(["-p", c.package]);
    }
    log::info!("running {cmd:?}");
    let status = cmd.status().map_err(io(&ws.root))?;
    if status.success() {
        Ok(())
    } else {
        Err(PackError::Build(format!(
            "cargo build --release of the FMU crates failed ({status})"
        )))
    }
}

/// The modelDescription and documentation of `fmu`, written by its crate's `describe`
/// binary into `dir`: `(modelDescription.xml, documentation/index.html)`.
pub fn describe(ws: &Workspace, fmu: FmuCrate, dir: &Path) -> Result<(String, String), PackError> {
    describe_with(ws, fmu, dir, None)
}

/// [`describe`] of the FMU whose resources are in `resources` (`--resources DIR`: the robot
/// its `robot.json` describes).
pub fn describe_with(
    ws: &Workspace,
    fmu: FmuCrate,
    dir: &Path,
    resources: Option<&Path>,
) -> Result<(String, String), PackError> {
    let bin = ws
        .target
        .join("release")
        .join(format!("{}-describe", fmu.package));
    if !bin.is_file() {
        return Err(PackError::Missing {
            what: format!("the describe binary of {}", fmu.package),
            path: bin,
            hint: format!("cargo build --release -p {}", fmu.package),
        });
    }
    let mut cmd = Command::new(&bin);
    cmd.arg("--out").arg(dir);
    if let Some(r) = resources {
        cmd.arg("--resources").arg(r);
    }
    let out = cmd.output().map_err(io(&bin))?;
    if !out.status.success() {
        return Err(PackError::Build(format!(
            "{} --out {} failed ({}): {}",
            bin.display(),
            dir.display(),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    let read = |p: PathBuf| std::fs::read_to_string(&p).map_err(io(&p));
    Ok((
        read(dir.join("modelDescription.xml"))?,
        read(dir.join("documentation").join("index.html"))?,
    ))
}

/// Copies `library` to `dir` without its debug info: `strip --strip-debug -o`, else
/// `objcopy --strip-debug`. Returns `None` (and the caller packs the library as built) when
/// neither tool is installed or both fail.
pub fn strip_debug(library: &Path, dir: &Path) -> Option<PathBuf> {
    let name = library.file_name()?;
    let out = dir.join(name);
    let attempts: [(&str, Vec<&std::ffi::OsStr>); 2] = [
        (
            "strip",
            vec![
                "--strip-debug".as_ref(),
                "-o".as_ref(),
                out.as_os_str(),
                library.as_os_str(),
            ],
        ),
        (
            "objcopy",
            vec![
                "--strip-debug".as_ref(),
                library.as_os_str(),
                out.as_os_str(),
            ],
        ),
    ];
    for (tool, args) in attempts {
        match Command::new(tool).args(&args).output() {
            Ok(o) if o.status.success() && out.is_file() => return Some(out.clone()),
            Ok(o) => log::warn!(
                "{tool} --strip-debug {} failed ({}): {}",
                library.display(),
                o.status,
                String::from_utf8_lossy(&o.stderr).trim()
            ),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                log::debug!("{tool} is not installed");
            }
            Err(e) => log::warn!("cannot run {tool}: {e}"),
        }
    }
    log::info!(
        "packing {} with its debug info (neither strip nor objcopy worked)",
        library.display()
    );
    None
}

/// The defined dynamic symbols of `library` (`nm -D --defined-only`), or `None` when `nm` is
/// not installed.
pub fn defined_dynamic_symbols(library: &Path) -> Result<Option<Vec<String>>, PackError> {
    let out = match Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(library)
        .output()
    {
        Ok(o) => o,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(io(library)(e)),
    };
    if !out.status.success() {
        return Err(PackError::Exports {
            library: library.to_owned(),
            message: format!(
                "nm -D --defined-only failed ({}): {}",
                out.status,
                String::from_utf8_lossy(&out.stderr).trim()
            ),
        });
    }
    // Lines are `ADDRESS TYPE NAME` (the address is absent for some types).
    Ok(Some(
        String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter_map(|l| l.split_whitespace().last())
            .map(|n| n.split('@').next().unwrap_or(n).to_owned())
            .collect(),
    ))
}

/// Checks that `library` exports exactly the 34 FMI 2.0 CS functions ([`FUNCTION_NAMES`]);
/// skipped (Ok) when `nm` is not installed.
pub fn check_exports(library: &Path) -> Result<(), PackError> {
    let Some(symbols) = defined_dynamic_symbols(library)? else {
        log::info!("nm is not installed: export check skipped");
        return Ok(());
    };
    let missing: Vec<&str> = FUNCTION_NAMES
        .iter()
        .copied()
        .filter(|s| !symbols.iter().any(|x| x == s))
        .collect();
    let extra: Vec<&str> = symbols
        .iter()
        .map(String::as_str)
        .filter(|s| !FUNCTION_NAMES.contains(s))
        .collect();
    if missing.is_empty() && extra.is_empty() {
        Ok(())
    } else {
        Err(PackError::Exports {
            library: library.to_owned(),
            message: format!(
                "must export exactly the 34 FMI 2.0 CS functions; missing {missing:?}, extra {extra:?}"
            ),
        })
    }
}

/// What `pack` wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PackReport {
    /// The `.fmu` files.
    pub fmus: Vec<PathBuf>,
    /// `default.ssp`.
    pub ssp: PathBuf,
    /// `calibration.ssp`.
    pub calibration_ssp: PathBuf,
}

/// Builds (when `build`) and packs every FMU crate (see the module docs), then writes
/// default.ssp and calibration.ssp.
pub fn pack(ws: &Workspace, build: bool) -> Result<PackReport, PackError> {
    pack_into(ws, build, &ws.fmu_dir(), None)
}

/// [`pack`] for a robot: the FMUs and systems into `dir`, each FMU carrying `robot` as
/// `resources/robot.json` (its modelDescription generated for that robot, with its own GUID);
/// `None`: the default robot, whose modelDescriptions must equal the committed ones.
pub fn pack_into(
    ws: &Workspace,
    build: bool,
    dir: &Path,
    robot: Option<&robot::RobotModel>,
) -> Result<PackReport, PackError> {
    if build {
        cargo_build_release(ws)?;
    }
    let win64 = crate::win64::Win64Build::prepare(ws, build)?;
    let dir = dir.to_path_buf();
    let scratch = tempfile::Builder::new()
        .prefix("qddot-pack-")
        .tempdir()
        .map_err(io(&dir))?;
    let robot_json = robot.map(robot::RobotModel::to_json);
    let resources_dir = scratch.path().join("resources");
    if let Some(text) = &robot_json {
        std::fs::create_dir_all(&resources_dir).map_err(io(&resources_dir))?;
        let f = resources_dir.join(robot::resources::ROBOT_FILE);
        std::fs::write(&f, text).map_err(io(&f))?;
    }
    // Every modelDescription first: a robot one of the FMUs refuses leaves `dir` untouched.
    let mut descriptions = Vec::with_capacity(OUR_FMUS.len());
    for c in OUR_FMUS {
        let committed = ws
            .root
            .join("modelDescription")
            .join(format!("{}.xml", c.model_identifier));
        let described = scratch.path().join(c.model_identifier);
        let (xml, documentation) = describe_with(
            ws,
            c,
            &described,
            robot_json.as_ref().map(|_| resources_dir.as_path()),
        )?;
        match std::fs::read_to_string(&committed) {
            _ if robot_json.is_some() => {}
            Ok(text) if text == xml => {}
            Ok(_) => {
                return Err(PackError::Stale {
                    xml: committed,
                    package: c.package,
                });
            }
            Err(source) => {
                return Err(PackError::Io {
                    path: committed,
                    source,
                });
            }
        }
        descriptions.push((c, xml, documentation));
    }
    // The FMUs and systems are made in a staging folder and copied into `dir` once all of
    // them are (a robot the systems refuse leaves `dir` untouched too).
    let staging = scratch.path().join("out");
    std::fs::create_dir_all(&staging).map_err(io(&staging))?;
    let mut staged = Vec::new();
    for (c, xml, documentation) in descriptions {
        let lib = ws
            .target
            .join("release")
            .join(format!("lib{}.so", c.lib_name));
        if !lib.is_file() {
            return Err(PackError::Missing {
                what: format!("shared library of {}", c.package),
                path: lib,
                hint: format!("cargo build --release -p {}", c.package),
            });
        }
        let packed_lib = strip_debug(&lib, scratch.path()).unwrap_or(lib);
        check_exports(&packed_lib)?;
        let so = std::fs::read(&packed_lib).map_err(io(&packed_lib))?;
        let dll = win64.dll(ws, c, scratch.path())?;
        let mut binaries = vec![(Platform::Linux64, so.as_slice())];
        binaries.extend(dll.as_deref().map(|d| (Platform::Win64, d)));
        let out = staging.join(c.file_name());
        let resources = robot_json
            .as_ref()
            .map(|t| (robot::resources::ROBOT_FILE.to_owned(), t.as_bytes()))
            .into_iter()
            .collect();
        write_fmu(
            &FmuContents {
                model_description: &xml,
                binaries,
                documentation: Some(&documentation),
                resources,
            },
            &out,
        )?;
        staged.push(out);
    }
    let ssp = write_default_ssp(&staging)?;
    let calibration_ssp = write_calibration_ssp(&staging)?;
    std::fs::create_dir_all(&dir).map_err(io(&dir))?;
    let place = |staged: &Path| -> Result<PathBuf, PackError> {
        let to = dir.join(staged.file_name().unwrap_or_default());
        std::fs::copy(staged, &to).map_err(io(&to))?;
        log::info!("wrote {}", to.display());
        Ok(to)
    };
    let fmus = staged
        .iter()
        .map(|f: &PathBuf| place(f))
        .collect::<Result<Vec<_>, _>>()?;
    let ssp = place(&ssp)?;
    let calibration_ssp = place(&calibration_ssp)?;
    Ok(PackReport {
        fmus,
        ssp,
        calibration_ssp,
    })
}
