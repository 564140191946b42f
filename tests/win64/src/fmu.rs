//! One `.fmu` as a C master sees it: unpacked into a temporary folder, its modelDescription's
//! GUID and variables read, the binary of this platform (`binaries/win64/<id>.dll` on Windows,
//! `binaries/linux64/<id>.so` on Linux) loaded and its 34 functions resolved through the
//! project's one declaration of the C interface (`fmi2-api`). The FMI logger is the C shim
//! `logger_shim.c`; every message lands in one process-wide list, tagged with the
//! `componentEnvironment` it came with.

use std::collections::HashMap;
use std::ffi::{CStr, c_char, c_int, c_void};
use std::path::{Path, PathBuf};
use std::str::FromStr;
use std::sync::{Mutex, MutexGuard, Once};

use anyhow::{Context as _, Result, anyhow, bail};
use fmi2_api::*;
use quick_xml::events::{BytesStart, Event};

/// The FMI 2.0 platform folder of this build.
pub const PLATFORM: &str = if cfg!(windows) { "win64" } else { "linux64" };
/// The shared library suffix of this build.
pub const SUFFIX: &str = if cfg!(windows) { ".dll" } else { ".so" };

/// One ScalarVariable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `causality` (`local` when absent).
    pub causality: Causality,
    /// The type element.
    pub base_type: BaseType,
}

/// A loaded FMU. The library is unloaded before its folder is deleted (field order).
#[derive(Debug)]
pub struct Fmu {
    /// `modelIdentifier`.
    pub id: String,
    /// The modelDescription's `guid`.
    pub guid: String,
    /// Every ScalarVariable, in document order.
    pub variables: Vec<Variable>,
    /// The 34 functions.
    pub api: Fmi2Functions,
    /// `file:` URI of the unpacked `resources/` folder.
    pub resources_uri: String,
    _lib: libloading::Library,
    _dir: tempfile::TempDir,
}

impl Fmu {
    /// Unpacks `path`, reads its modelDescription and loads its binary for this platform.
    pub fn load(path: &Path) -> Result<Fmu> {
        let dir = tempfile::Builder::new()
            .prefix("qddot-battery-")
            .tempdir()
            .context("a temporary folder")?;
        let file = std::fs::File::open(path).with_context(|| format!("{}", path.display()))?;
        zip::ZipArchive::new(file)
            .and_then(|mut z| z.extract(dir.path()))
            .with_context(|| format!("unpacking {}", path.display()))?;
        let md_path = dir.path().join("modelDescription.xml");
        let xml = std::fs::read_to_string(&md_path)
            .with_context(|| format!("{}: modelDescription.xml", path.display()))?;
        let md = parse_model_description(&xml)
            .with_context(|| format!("{}: modelDescription.xml", path.display()))?;
        let binary = dir
            .path()
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}{SUFFIX}", md.id));
        if !binary.is_file() {
            bail!(
                "{} has no binaries/{PLATFORM}/{}{SUFFIX}",
                path.display(),
                md.id
            );
        }
        // SAFETY: loading the FMU's binary runs its initialisers (Rust's std set-up only).
        let lib = unsafe { libloading::Library::new(&binary) }
            .with_context(|| format!("loading {}", binary.display()))?;
        let api = resolve_functions(&lib).with_context(|| format!("{}", binary.display()))?;
        let resources_uri = file_uri(&dir.path().join("resources"));
        Ok(Fmu {
            id: md.id,
            guid: md.guid,
            variables: md.variables,
            api,
            resources_uri,
            _lib: lib,
            _dir: dir,
        })
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&Variable> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| anyhow!("{} has no variable {name:?}", self.id))
    }

    /// The variables with this causality and access type (an Enumeration counts as Integer).
    pub fn select(&self, causality: Causality, ty: BaseType) -> Vec<&Variable> {
        self.variables
            .iter()
            .filter(|v| v.causality == causality && v.base_type.access_type() == ty)
            .collect()
    }

    /// A value reference that no variable of the FMU has (one past the largest).
    pub fn unknown_vr(&self) -> u32 {
        self.variables.iter().map(|v| v.vr).max().unwrap_or(0) + 1000
    }
}

fn resolve<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T> {
    let sym = format!("{name}\0");
    // SAFETY: `name` is an FMI 2.0 function whose C type is T (fmi2-api's table, checked
    // against the standard's headers by tests/abi.rs); the library outlives every use of the
    // pointer (it is a field of the same Fmu).
    let f = unsafe { lib.get::<T>(sym.as_bytes()) }
        .map_err(|e| anyhow!("does not export {name}: {e}"))?;
    Ok(*f)
}

fn resolve_functions(lib: &libloading::Library) -> Result<Fmi2Functions> {
    macro_rules! resolve_all {
        ($($name:ident : $ty:ident = fn($($arg:ty),* $(,)?) $(-> $ret:ty)?;)*) => {
            Fmi2Functions { $($name: resolve::<$ty>(lib, stringify!($name))?,)* }
        };
    }
    Ok(fmi2_api::with_fmi2_functions!(resolve_all))
}

/// What the battery needs of a modelDescription.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `guid`.
    pub guid: String,
    /// `<CoSimulation modelIdentifier>`.
    pub id: String,
    /// Every ScalarVariable.
    pub variables: Vec<Variable>,
}

fn attributes(e: &BytesStart<'_>) -> Result<HashMap<String, String>> {
    let mut out = HashMap::new();
    for a in e.attributes() {
        let a = a?;
        out.insert(
            String::from_utf8_lossy(a.key.as_ref()).into_owned(),
            a.unescape_value()?.into_owned(),
        );
    }
    Ok(out)
}

/// Reads the GUID, the model identifier and the ScalarVariables (name, value reference,
/// causality, type) of a modelDescription.
pub fn parse_model_description(xml: &str) -> Result<ModelDescription> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let mut guid = None;
    let mut id = None;
    let mut variables = Vec::new();
    let mut open: Option<(String, u32, Causality)> = None;
    loop {
        match reader.read_event()? {
            Event::Start(e) | Event::Empty(e) => {
                let name = e.name();
                match name.as_ref() {
                    b"fmiModelDescription" => guid = attributes(&e)?.remove("guid"),
                    b"CoSimulation" => id = attributes(&e)?.remove("modelIdentifier"),
                    b"ScalarVariable" => {
                        let mut a = attributes(&e)?;
                        let var = a
                            .remove("name")
                            .ok_or_else(|| anyhow!("nameless variable"))?;
                        let vr = a
                            .remove("valueReference")
                            .ok_or_else(|| anyhow!("{var}: no valueReference"))?
                            .parse()
                            .with_context(|| format!("{var}: valueReference"))?;
                        let causality = match a.remove("causality") {
                            Some(c) => Causality::from_str(&c)?,
                            None => Causality::Local,
                        };
                        open = Some((var, vr, causality));
                    }
                    other => {
                        if let Some((name, vr, causality)) = open.take() {
                            let ty = String::from_utf8_lossy(other);
                            let base_type = BaseType::from_str(&ty)
                                .with_context(|| format!("{name}: type element"))?;
                            variables.push(Variable {
                                name,
                                vr,
                                causality,
                                base_type,
                            });
                        }
                    }
                }
            }
            Event::Eof => break,
            _ => {}
        }
    }
    Ok(ModelDescription {
        guid: guid.ok_or_else(|| anyhow!("no guid"))?,
        id: id.ok_or_else(|| anyhow!("no <CoSimulation modelIdentifier>"))?,
        variables,
    })
}

/// `file:` URI of an absolute path: `file:///tmp/x` on Unix, `file:///C:/Users/x` on Windows;
/// bytes outside RFC 3986's unreserved set, `/` and `:` are percent-encoded.
pub fn file_uri(path: &Path) -> String {
    let text = path.to_string_lossy().replace('\\', "/");
    let mut uri = String::from("file://");
    if !text.starts_with('/') {
        uri.push('/');
    }
    for b in text.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/:".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

// ---- the logger ----------------------------------------------------------------------------

/// One logger call, as received.
#[derive(Debug, Clone, PartialEq)]
pub struct LogRecord {
    /// `componentEnvironment` (its address).
    pub env: usize,
    /// `instanceName`.
    pub instance: String,
    /// `status`.
    pub status: fmi2Status,
    /// `category`.
    pub category: String,
    /// The formatted message.
    pub text: String,
}

static LOG: Mutex<Vec<LogRecord>> = Mutex::new(Vec::new());

fn log() -> MutexGuard<'static, Vec<LogRecord>> {
    LOG.lock().unwrap_or_else(|e| e.into_inner())
}

/// The records whose environment is `env`.
pub fn records(env: usize) -> Vec<LogRecord> {
    log().iter().filter(|r| r.env == env).cloned().collect()
}

/// Drops the records of `env` (when its instance is gone: the address may be reused).
pub fn forget(env: usize) {
    log().retain(|r| r.env != env);
}

/// # Safety
/// `p` is NULL or a NUL-terminated string alive during the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        "<NULL>".to_owned()
    } else {
        // SAFETY: the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the shim inside the FMU's call: never unwinds.
extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: the FMI logger contract (NULL or NUL-terminated strings, alive during the
        // call); `message` is the shim's own buffer.
        let (instance, category, text) = unsafe { (text(instance), text(category), text(message)) };
        log().push(LogRecord {
            env: env as usize,
            instance,
            status,
            category,
            text,
        });
    });
}

type SinkFn = extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char);

unsafe extern "C" {
    fn battery_set_sink(sink: SinkFn);
    fn battery_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        message: fmi2String,
        ...
    );
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

unsafe extern "C" fn allocate_memory(n: usize, size: usize) -> *mut c_void {
    // SAFETY: the C library's calloc.
    unsafe { calloc(n, size) }
}

unsafe extern "C" fn free_memory(p: *mut c_void) {
    // SAFETY: the C library's free, of a pointer from allocate_memory (or NULL).
    unsafe { free(p) }
}

/// The callbacks a C master passes: the recording logger, `calloc`/`free`, no `stepFinished`.
pub fn callbacks(env: fmi2ComponentEnvironment) -> fmi2CallbackFunctions {
    static ONCE: Once = Once::new();
    // SAFETY: stores the sink's address in the shim, once, before any logger is handed out.
    ONCE.call_once(|| unsafe { battery_set_sink(sink) });
    fmi2CallbackFunctions {
        logger: Some(battery_logger),
        allocateMemory: Some(allocate_memory),
        freeMemory: Some(free_memory),
        stepFinished: None,
        componentEnvironment: env,
    }
}

/// The `.fmu` of `id` in `dir`.
pub fn fmu_path(dir: &Path, id: &str) -> PathBuf {
    dir.join(format!("{id}.fmu"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_variables_with_their_type_and_causality() {
        let md = parse_model_description(
            r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="M"/>
  <TypeDefinitions><SimpleType name="T"><Real unit="m"/></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="a[1]" valueReference="4" causality="output"><Real/></ScalarVariable>
    <ScalarVariable name="s" valueReference="0" causality="parameter" variability="fixed"><String start="x"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="2"><Enumeration declaredType="T" start="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#,
        )
        .expect("parses");
        assert_eq!(md.guid, "{g}");
        assert_eq!(md.id, "M");
        let names: Vec<(&str, u32, Causality, BaseType)> = md
            .variables
            .iter()
            .map(|v| (v.name.as_str(), v.vr, v.causality, v.base_type))
            .collect();
        assert_eq!(
            names,
            [
                ("a[1]", 4, Causality::Output, BaseType::Real),
                ("s", 0, Causality::Parameter, BaseType::String),
                ("e", 2, Causality::Local, BaseType::Enumeration),
            ]
        );
    }

    #[test]
    fn file_uris_are_absolute_and_encoded() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/resources")),
            "file:///tmp/a%20b/resources"
        );
        assert_eq!(
            file_uri(Path::new(r"C:\Users\x\resources")),
            "file:///C:/Users/x/resources"
        );
    }
}
