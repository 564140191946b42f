//! Writing an `.fmu` archive (FMI 2.0 §2.3): a zip with, at its root, `modelDescription.xml`,
//! `binaries/<platform>/<modelIdentifier>.<suffix>` per platform, and optionally
//! `documentation/…` and `resources/…`. Entries are deflated, names use forward slashes, the
//! shared libraries are marked executable.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use crate::model_description::{ModelDescription, ModelDescriptionError};

/// A platform folder under `binaries/` and its shared-library suffix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Platform {
    /// `binaries/linux64/<id>.so`.
    Linux64,
    /// `binaries/win64/<id>.dll`.
    Win64,
    /// `binaries/darwin64/<id>.dylib`.
    Darwin64,
}

impl Platform {
    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    /// The shared library's file suffix (with the dot).
    pub fn suffix(self) -> &'static str {
        match self {
            Platform::Linux64 => ".so",
            Platform::Win64 => ".dll",
            Platform::Darwin64 => ".dylib",
        }
    }

    /// The platform this process runs on, if FMI 2.0 names one.
    pub fn host() -> Option<Platform> {
        if cfg!(all(target_os = "linux", target_pointer_width = "64")) {
            Some(Platform::Linux64)
        } else if cfg!(all(target_os = "windows", target_pointer_width = "64")) {
            Some(Platform::Win64)
        } else if cfg!(all(target_os = "macos", target_pointer_width = "64")) {
            Some(Platform::Darwin64)
        } else {
            None
        }
    }
}

/// What goes into an `.fmu`.
#[derive(Debug, Clone, Default)]
pub struct FmuContents<'a> {
    /// The text of `modelDescription.xml`.
    pub model_description: &'a str,
    /// One shared library per platform.
    pub binaries: Vec<(Platform, &'a [u8])>,
    /// `documentation/index.html`, if any.
    pub documentation: Option<&'a str>,
    /// Files under `resources/`: (path relative to `resources/`, forward slashes; content).
    pub resources: Vec<(String, &'a [u8])>,
}

/// Why an `.fmu` could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ArchiveError {
    /// The modelDescription does not parse.
    #[error("the modelDescription to pack: {0}")]
    ModelDescription(#[from] ModelDescriptionError),
    /// It declares no Co-Simulation interface (which names the binaries).
    #[error("the modelDescription to pack has no <CoSimulation modelIdentifier=...>")]
    NotCoSimulation,
    /// A resource path is absolute, empty or climbs out of `resources/`.
    #[error("resource path {0:?} is not a relative path inside resources/")]
    ResourcePath(String),
    /// Writing the file failed.
    #[error("writing {}: {source}", path.display())]
    Io {
        /// The archive.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error("writing {}: {source}", path.display())]
    Zip {
        /// The archive.
        path: PathBuf,
        /// The cause.
        source: zip::result::ZipError,
    },
}

/// Writes `contents` to `out` (its parent folders created) and returns the parsed
/// modelDescription. Nothing is left at `out` when this fails: the zip is written to a
/// temporary file beside it and renamed into place.
pub fn write_fmu(contents: &FmuContents<'_>, out: &Path) -> Result<ModelDescription, ArchiveError> {
    let md = ModelDescription::parse(contents.model_description)?;
    let id = md
        .cs_model_identifier()
        .ok_or(ArchiveError::NotCoSimulation)?
        .to_owned();
    for (name, _) in &contents.resources {
        let bad = name.is_empty()
            || name.starts_with('/')
            || name.contains('\\')
            || name.split('/').any(|part| part.is_empty() || part == "..");
        if bad {
            return Err(ArchiveError::ResourcePath(name.clone()));
        }
    }
    let io = |source| ArchiveError::Io {
        path: out.to_owned(),
        source,
    };
    let zerr = |source| ArchiveError::Zip {
        path: out.to_owned(),
        source,
    };
    let dir = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir).map_err(io)?;
    let tmp = tempfile::Builder::new()
        .prefix(".cosim-fmu-")
        .tempfile_in(dir)
        .map_err(io)?;
    let mut zip = zip::ZipWriter::new(tmp.reopen().map_err(io)?);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let mut entries: Vec<(String, &[u8], u32)> = vec![(
        "modelDescription.xml".into(),
        contents.model_description.as_bytes(),
        0o644,
    )];
    for (platform, bytes) in &contents.binaries {
        entries.push((
            format!("binaries/{}/{id}{}", platform.folder(), platform.suffix()),
            bytes,
            0o755,
        ));
    }
    if let Some(doc) = contents.documentation {
        entries.push(("documentation/index.html".into(), doc.as_bytes(), 0o644));
    }
    for (name, bytes) in &contents.resources {
        entries.push((format!("resources/{name}"), bytes, 0o644));
    }
    for (name, bytes, mode) in &entries {
        zip.start_file(name.as_str(), opts.unix_permissions(*mode))
            .map_err(zerr)?;
        zip.write_all(bytes).map_err(io)?;
    }
    zip.finish().map_err(zerr)?;
    tmp.persist(out).map_err(|e| io(e.error))?;
    Ok(md)
}
