//! Where the workspace, its target directory and the packed FMUs are, and whether the packed
//! FMUs are older than their sources.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// Where the workspace and its target directory are.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Workspace {
    /// The workspace root (holding the root Cargo.toml).
    pub root: PathBuf,
    /// The cargo target directory.
    pub target: PathBuf,
}

impl Workspace {
    /// The workspace this harness was built in (`harness/..`), with `CARGO_TARGET_DIR` if set.
    pub fn locate() -> Self {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"))
            .parent()
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        Self::at(root)
    }

    /// A workspace at `root` (target from `CARGO_TARGET_DIR`, else `root/target`).
    pub fn at(root: PathBuf) -> Self {
        let target = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(t) => {
                let t = PathBuf::from(t);
                if t.is_absolute() { t } else { root.join(t) }
            }
            None => root.join("target"),
        };
        Self { root, target }
    }

    /// `target/fmu`.
    pub fn fmu_dir(&self) -> PathBuf {
        self.target.join("fmu")
    }

    /// Where `pack` writes the FMUs of `req`'s robot: [`Self::fmu_dir`] for the default robot,
    /// `target/fmu/<robot name>` otherwise.
    pub fn robot_fmu_dir(&self, req: &crate::robots::RobotRequest) -> PathBuf {
        if req.is_default() {
            self.fmu_dir()
        } else {
            self.fmu_dir().join(req.name())
        }
    }

    /// `target/fmu/default.ssp`.
    pub fn default_ssp(&self) -> PathBuf {
        self.fmu_dir().join("default.ssp")
    }

    /// `target/fmu/calibration.ssp`.
    pub fn calibration_ssp(&self) -> PathBuf {
        self.fmu_dir().join("calibration.ssp")
    }

    /// The packed `.fmu` of `fmu` in `target/fmu`.
    pub fn packed(&self, fmu: crate::fmus::FmuCrate) -> PathBuf {
        self.fmu_dir().join(fmu.file_name())
    }
}

fn newest_mtime(path: &Path, newest: &mut SystemTime) {
    let Ok(meta) = std::fs::metadata(path) else {
        return;
    };
    if meta.is_dir() {
        if path
            .file_name()
            .is_some_and(|n| n == "target" || n == ".git")
        {
            return;
        }
        if let Ok(rd) = std::fs::read_dir(path) {
            for e in rd.flatten() {
                newest_mtime(&e.path(), newest);
            }
        }
    } else if let Ok(m) = meta.modified()
        && m > *newest
    {
        *newest = m;
    }
}

/// True when `target/fmu/default.ssp` is missing or older than any file under `fmu-src/`,
/// `modelDescription/`, or the root `Cargo.toml` / `Cargo.lock`.
pub fn needs_pack(ws: &Workspace) -> bool {
    needs_pack_in(ws, &ws.fmu_dir(), &[])
}

/// True when `dir/default.ssp` is missing or older than the sources [`needs_pack`] watches or
/// any of `inputs` (a robot's URDF, joints and layout files).
pub fn needs_pack_in(ws: &Workspace, dir: &Path, inputs: &[PathBuf]) -> bool {
    let Ok(packed) = std::fs::metadata(dir.join("default.ssp")).and_then(|m| m.modified()) else {
        return true;
    };
    let mut newest = SystemTime::UNIX_EPOCH;
    for p in ["fmu-src", "modelDescription", "Cargo.toml", "Cargo.lock"] {
        newest_mtime(&ws.root.join(p), &mut newest);
    }
    for p in inputs {
        newest_mtime(p, &mut newest);
    }
    newest > packed
}
