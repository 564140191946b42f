//! The FMUs' Windows binaries: `binaries/win64/<modelIdentifier>.dll`, cross-compiled for the
//! `x86_64-pc-windows-gnu` Rust target with Debian's mingw-w64 linker.
//!
//! - [`toolchain`] says whether this machine can build them: the target's standard library
//!   installed (`rustup target add x86_64-pc-windows-gnu`) and the linker runnable
//!   (`$CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER`, else `x86_64-w64-mingw32-gcc` from
//!   Debian's `gcc-mingw-w64-x86-64`); if not, [`Unavailable`] says which is missing and how
//!   to install it;
//! - [`cargo_build`] runs `cargo build --release --target x86_64-pc-windows-gnu` with that
//!   linker (the FMU crates here, the Wine test's battery program in `tests/win64`); each
//!   `cdylib` lands as `target/x86_64-pc-windows-gnu/release/<libname>.dll`;
//! - [`check_dll`] reads the PE export and import tables (the `object` crate): the DLL must
//!   be PE32+ x86-64, export exactly the 34 FMI 2.0 functions ([`FUNCTION_NAMES`]) and import
//!   no MinGW runtime DLL (`libgcc_s_seh-1.dll`, `libwinpthread-1.dll`, …), which a Windows
//!   machine does not have;
//! - [`Win64Build`] is what `harness pack` does with all of it: build (or, with
//!   `--no-build`, take the DLLs as built), strip the debug info, check, pack; when the
//!   toolchain is missing it packs the Linux binaries alone and logs why.

use std::ffi::OsString;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use cosim::fmi::FUNCTION_NAMES;
use object::Object as _;

use crate::fmus::{FmuCrate, OUR_FMUS};
use crate::workspace::Workspace;

/// The Rust target of the Windows binaries.
pub const TARGET: &str = "x86_64-pc-windows-gnu";
/// The variable that names cargo's linker for [`TARGET`].
pub const LINKER_ENV: &str = "CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER";
/// The linker when [`LINKER_ENV`] is not set (Debian's `gcc-mingw-w64-x86-64`).
pub const DEFAULT_LINKER: &str = "x86_64-w64-mingw32-gcc";

/// Why this machine cannot build the Windows binaries.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum Unavailable {
    /// The target's standard library is not installed.
    #[error(
        "the Rust standard library for {TARGET} is not installed ({detail}): `rustup target add {TARGET}` installs it (.ci/setup does)"
    )]
    Target {
        /// What was found.
        detail: String,
    },
    /// The linker cannot be run.
    #[error(
        "the linker {linker} cannot be run ({detail}): on Debian `apt-get install gcc-mingw-w64-x86-64` installs it (.ci/setup does), or {LINKER_ENV} names another"
    )]
    Linker {
        /// The linker tried.
        linker: String,
        /// Why it failed.
        detail: String,
    },
}

/// Why building or checking a Windows binary failed (with the toolchain present).
#[derive(Debug, thiserror::Error)]
pub enum Win64Error {
    /// File-system failure.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
    },
    /// `cargo build --target x86_64-pc-windows-gnu` failed.
    #[error("{0}")]
    Build(String),
    /// The file is not a PE32+ x86-64 image.
    #[error("{}: not a 64-bit x86 Windows DLL: {reason}", path.display())]
    NotPe {
        /// The file.
        path: PathBuf,
        /// What the PE reader said.
        reason: String,
    },
    /// The DLL does not export exactly the 34 FMI 2.0 functions.
    #[error("{}: must export exactly the 34 FMI 2.0 CS functions; {message}", path.display())]
    Exports {
        /// The DLL.
        path: PathBuf,
        /// Missing and extra names.
        message: String,
    },
    /// The DLL needs a MinGW runtime DLL.
    #[error("{}: imports {dll}, a MinGW runtime DLL that Windows does not have (link it statically)", path.display())]
    RuntimeDll {
        /// The DLL.
        path: PathBuf,
        /// The imported runtime DLL.
        dll: String,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Win64Error + '_ {
    move |source| Win64Error::Io {
        path: path.to_owned(),
        source,
    }
}

/// A toolchain that can build the Windows binaries.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Toolchain {
    /// The linker cargo is given ([`LINKER_ENV`]).
    pub linker: OsString,
}

fn first_line(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes)
        .lines()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("")
        .trim()
        .to_owned()
}

/// Whether this machine can build the Windows binaries (see the module docs).
pub fn toolchain() -> Result<Toolchain, Unavailable> {
    let rustc = std::env::var_os("RUSTC").unwrap_or_else(|| "rustc".into());
    let out = Command::new(&rustc)
        .args(["--print", "target-libdir", "--target", TARGET])
        .output()
        .map_err(|e| Unavailable::Target {
            detail: format!("cannot run {}: {e}", Path::new(&rustc).display()),
        })?;
    if !out.status.success() {
        return Err(Unavailable::Target {
            detail: format!(
                "rustc --print target-libdir --target {TARGET}: {}",
                first_line(&out.stderr)
            ),
        });
    }
    let libdir = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let has_std = std::fs::read_dir(&libdir).is_ok_and(|rd| {
        rd.flatten().any(|e| {
            let n = e.file_name();
            let n = n.to_string_lossy();
            n.starts_with("libstd-") && n.ends_with(".rlib")
        })
    });
    if !has_std {
        return Err(Unavailable::Target {
            detail: format!("no libstd-*.rlib in {}", libdir.display()),
        });
    }
    let linker = std::env::var_os(LINKER_ENV)
        .filter(|l| !l.is_empty())
        .unwrap_or_else(|| DEFAULT_LINKER.into());
    let unavailable = |detail: String| Unavailable::Linker {
        linker: Path::new(&linker).display().to_string(),
        detail,
    };
    match Command::new(&linker).arg("--version").output() {
        Ok(o) if o.status.success() => Ok(Toolchain { linker }),
        Ok(o) => Err(unavailable(format!(
            "--version exited with {}: {}",
            o.status,
            first_line(&o.stderr)
        ))),
        Err(e) => Err(unavailable(e.to_string())),
    }
}

/// `cargo build --release --target x86_64-pc-windows-gnu ARGS` in the workspace, with the
/// toolchain's linker.
pub fn cargo_build(ws: &Workspace, tc: &Toolchain, args: &[&str]) -> Result<(), Win64Error> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&ws.root)
        .args(["build", "--release", "--target", TARGET])
        .args(args)
        .env(LINKER_ENV, &tc.linker);
    log::info!("running {cmd:?}");
    let status = cmd.status().map_err(io(&ws.root))?;
    if status.success() {
        Ok(())
    } else {
        Err(Win64Error::Build(format!(
            "cargo build --release --target {TARGET} {} failed ({status})",
            args.join(" ")
        )))
    }
}

/// The FMU crates' libraries for Windows (`-p <crate>… --lib`).
pub fn build_fmus(ws: &Workspace, tc: &Toolchain) -> Result<(), Win64Error> {
    let mut args = Vec::new();
    for c in OUR_FMUS {
        args.extend(["-p", c.package]);
    }
    args.push("--lib");
    cargo_build(ws, tc, &args)
}

/// `target/x86_64-pc-windows-gnu/release/<libname>.dll`.
pub fn dll_path(ws: &Workspace, fmu: FmuCrate) -> PathBuf {
    ws.target
        .join(TARGET)
        .join("release")
        .join(format!("{}.dll", fmu.lib_name))
}

/// What a PE file exports and imports.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PeTables {
    /// Exported names.
    pub exports: Vec<String>,
    /// Imported DLLs, each once, in table order.
    pub imports: Vec<String>,
}

/// Reads the export and import tables of a PE32+ x86-64 image.
pub fn pe_tables(path: &Path, bytes: &[u8]) -> Result<PeTables, Win64Error> {
    let not_pe = |reason: String| Win64Error::NotPe {
        path: path.to_owned(),
        reason,
    };
    let read = |e: object::Error| not_pe(e.to_string());
    let file = object::read::pe::PeFile64::parse(bytes).map_err(read)?;
    if file.architecture() != object::Architecture::X86_64 {
        return Err(not_pe(format!("machine {:?}", file.architecture())));
    }
    let mut exports = Vec::new();
    for e in file.exports().map_err(read)? {
        exports.push(match e.map_err(read)?.name() {
            object::read::NameOrOrdinal::Name(n) => String::from_utf8_lossy(n).into_owned(),
            object::read::NameOrOrdinal::Ordinal(o) => format!("<ordinal {o}>"),
        });
    }
    let mut imports: Vec<String> = Vec::new();
    for i in file.imports().map_err(read)? {
        let i = i.map_err(read)?;
        let lib = String::from_utf8_lossy(i.library()).into_owned();
        if !imports.contains(&lib) {
            imports.push(lib);
        }
    }
    Ok(PeTables { exports, imports })
}

/// `None` when `exports` are exactly the 34 FMI 2.0 CS functions, else what is missing and
/// what is extra.
pub fn export_problems(exports: &[String]) -> Option<String> {
    let missing: Vec<&str> = FUNCTION_NAMES
        .iter()
        .copied()
        .filter(|f| !exports.iter().any(|e| e == f))
        .collect();
    let extra: Vec<&str> = exports
        .iter()
        .map(String::as_str)
        .filter(|e| !FUNCTION_NAMES.contains(e))
        .collect();
    (!missing.is_empty() || !extra.is_empty())
        .then(|| format!("missing {missing:?}, extra {extra:?}"))
}

/// The first import that is a MinGW runtime DLL (`lib*.dll`: `libgcc_s_seh-1.dll`,
/// `libwinpthread-1.dll`, `libstdc++-6.dll`); system DLLs are never called `lib…`.
pub fn runtime_dll(imports: &[String]) -> Option<&str> {
    imports
        .iter()
        .map(String::as_str)
        .find(|i| i.to_ascii_lowercase().starts_with("lib"))
}

/// Checks a DLL as the module docs say; returns its tables.
pub fn check_dll(path: &Path, bytes: &[u8]) -> Result<PeTables, Win64Error> {
    let tables = pe_tables(path, bytes)?;
    if let Some(message) = export_problems(&tables.exports) {
        return Err(Win64Error::Exports {
            path: path.to_owned(),
            message,
        });
    }
    if let Some(dll) = runtime_dll(&tables.imports) {
        return Err(Win64Error::RuntimeDll {
            path: path.to_owned(),
            dll: dll.to_owned(),
        });
    }
    Ok(tables)
}

/// Copies `dll` into `dir` without its debug info (`x86_64-w64-mingw32-strip --strip-debug`,
/// else the host's `strip`, which reads PE too on Debian); `None` (packed as built) when
/// neither works.
pub fn strip_debug(dll: &Path, dir: &Path) -> Option<PathBuf> {
    let out = dir.join(dll.file_name()?);
    for tool in ["x86_64-w64-mingw32-strip", "strip"] {
        match Command::new(tool)
            .arg("--strip-debug")
            .arg("-o")
            .arg(&out)
            .arg(dll)
            .output()
        {
            Ok(o) if o.status.success() && out.is_file() => return Some(out),
            Ok(o) => log::debug!(
                "{tool} --strip-debug {} failed ({}): {}",
                dll.display(),
                o.status,
                first_line(&o.stderr)
            ),
            Err(e) => log::debug!("cannot run {tool}: {e}"),
        }
    }
    log::info!(
        "packing {} with its debug info (no strip worked)",
        dll.display()
    );
    None
}

/// What `harness pack` packs for Windows.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Win64Build {
    /// The DLLs are built (or, with `--no-build`, taken as they are).
    Ready,
    /// No Windows binaries, for this reason (already logged).
    Missing(String),
}

impl Win64Build {
    /// With `build`: builds the FMU crates for Windows when the toolchain is there (a failed
    /// build is an error), else logs why the FMUs get no Windows binaries. Without `build`:
    /// the DLLs already in `target/x86_64-pc-windows-gnu/release` are used.
    pub fn prepare(ws: &Workspace, build: bool) -> Result<Self, Win64Error> {
        if !build {
            return Ok(Self::Ready);
        }
        match toolchain() {
            Ok(tc) => {
                let t0 = Instant::now();
                build_fmus(ws, &tc)?;
                log::info!(
                    "the Windows build ({TARGET}) took {:.1} s",
                    t0.elapsed().as_secs_f64()
                );
                Ok(Self::Ready)
            }
            Err(why) => {
                log::warn!("the FMUs get no Windows binaries (binaries/win64): {why}");
                Ok(Self::Missing(why.to_string()))
            }
        }
    }

    /// The DLL to pack for `fmu`: stripped of its debug info (into `scratch`) and checked
    /// ([`check_dll`]); `None` when there is none (logged).
    pub fn dll(
        &self,
        ws: &Workspace,
        fmu: FmuCrate,
        scratch: &Path,
    ) -> Result<Option<Vec<u8>>, Win64Error> {
        if let Self::Missing(_) = self {
            return Ok(None);
        }
        let built = dll_path(ws, fmu);
        if !built.is_file() {
            log::warn!(
                "{} gets no Windows binary: {} is not built (`harness pack` without --no-build builds it)",
                fmu.model_identifier,
                built.display()
            );
            return Ok(None);
        }
        let packed = strip_debug(&built, scratch).unwrap_or(built);
        let bytes = std::fs::read(&packed).map_err(io(&packed))?;
        check_dll(&packed, &bytes)?;
        Ok(Some(bytes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn exports_must_be_exactly_the_fmi_functions() {
        let all = names(&FUNCTION_NAMES);
        assert_eq!(export_problems(&all), None);
        let mut fewer = all.clone();
        fewer.retain(|n| n != "fmi2DoStep");
        let p = export_problems(&fewer).expect("a missing function is a problem");
        assert!(p.contains("missing [\"fmi2DoStep\"]"), "{p}");
        let mut more = all;
        more.push("rust_eh_personality".to_owned());
        let p = export_problems(&more).expect("an extra export is a problem");
        assert!(p.contains("extra [\"rust_eh_personality\"]"), "{p}");
    }

    #[test]
    fn mingw_runtime_dlls_are_refused_system_dlls_are_not() {
        let system = names(&[
            "KERNEL32.dll",
            "msvcrt.dll",
            "ntdll.dll",
            "bcryptprimitives.dll",
            "api-ms-win-core-synch-l1-2-0.dll",
        ]);
        assert_eq!(runtime_dll(&system), None);
        let mut with = system;
        with.push("libwinpthread-1.dll".to_owned());
        assert_eq!(runtime_dll(&with), Some("libwinpthread-1.dll"));
    }

    #[test]
    fn an_elf_library_is_not_a_windows_dll() {
        let elf = b"\x7fELF\x02\x01\x01\0\0\0\0\0\0\0\0\0";
        let e = pe_tables(Path::new("libx.so"), elf).expect_err("ELF is not PE");
        assert!(matches!(e, Win64Error::NotPe { .. }), "{e}");
        assert!(
            e.to_string()
                .starts_with("libx.so: not a 64-bit x86 Windows DLL"),
            "{e}"
        );
    }

    #[test]
    fn the_reasons_say_how_to_install_what_is_missing() {
        let t = Unavailable::Target {
            detail: "no libstd-*.rlib in /x".to_owned(),
        };
        assert!(
            t.to_string()
                .contains("rustup target add x86_64-pc-windows-gnu"),
            "{t}"
        );
        let l = Unavailable::Linker {
            linker: DEFAULT_LINKER.to_owned(),
            detail: "No such file or directory (os error 2)".to_owned(),
        };
        assert!(
            l.to_string()
                .contains("apt-get install gcc-mingw-w64-x86-64"),
            "{l}"
        );
        assert!(l.to_string().contains(LINKER_ENV), "{l}");
    }

    /// `toolchain()` in a child process (this test binary running `toolchain_in_child`) with
    /// one variable set: the variable never touches this process.
    fn toolchain_with(var: &str, value: &std::ffi::OsStr) -> String {
        let out = Command::new(std::env::current_exe().expect("test binary"))
            .args([
                "--exact",
                "win64::tests::toolchain_in_child",
                "--nocapture",
                "--ignored",
            ])
            .env(var, value)
            .output()
            .expect("the test binary runs");
        let text = String::from_utf8_lossy(&out.stdout).into_owned();
        assert!(out.status.success(), "{text}");
        text
    }

    #[test]
    fn a_linker_that_cannot_run_makes_the_toolchain_unavailable() {
        let text = toolchain_with(LINKER_ENV, "/nonexistent/x86_64-w64-mingw32-gcc".as_ref());
        // A missing target is reported before the linker: also unavailable.
        assert!(
            text.contains("toolchain: Err(Linker") || text.contains("toolchain: Err(Target"),
            "{text}"
        );
        if text.contains("toolchain: Err(Linker") {
            assert!(
                text.contains("/nonexistent/x86_64-w64-mingw32-gcc"),
                "{text}"
            );
        }
    }

    #[test]
    fn a_target_without_its_standard_library_makes_the_toolchain_unavailable() {
        let dir = tempfile::tempdir().expect("a temporary folder");
        let rustc = dir.path().join("rustc");
        std::fs::write(
            &rustc,
            "#!/bin/sh\necho /nonexistent/lib/rustlib/x86_64-pc-windows-gnu/lib\n",
        )
        .expect("the fake rustc");
        let status = Command::new("chmod")
            .arg("+x")
            .arg(&rustc)
            .status()
            .expect("chmod");
        assert!(status.success());
        let text = toolchain_with("RUSTC", rustc.as_os_str());
        assert!(text.contains("toolchain: Err(Target"), "{text}");
        assert!(
            text.contains("no libstd-*.rlib in /nonexistent/lib/rustlib/x86_64-pc-windows-gnu/lib"),
            "{text}"
        );
    }

    /// Run by the tests above in a child process.
    #[test]
    #[ignore = "run in a child process by toolchain_with"]
    fn toolchain_in_child() {
        println!("toolchain: {:?}", toolchain());
    }
}
