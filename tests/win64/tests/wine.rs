//! The packed FMUs' Windows binaries (`binaries/win64/<id>.dll`), tested under Wine against
//! their Linux binaries.
//!
//! When Wine and the `x86_64-pc-windows-gnu` toolchain are on this machine (outside CI their
//! absence skips the test, printing why; under `CI=true` it fails):
//! 1. packs the FMUs if they are stale or have no Windows binary (`harness pack`);
//! 2. cross-builds the battery program (`src/main.rs`) for Windows;
//! 3. builds the `bcryptprimitives.dll` stub (`wine/bcryptprimitives.c`: Wine 8.0 lacks the
//!    DLL Rust's std imports `ProcessPrng` from) and installs it in a throw-away `WINEPREFIX`
//!    (test scaffolding only; never packed);
//! 4. runs the battery natively on the `.so`s, under Wine on the `.dll`s (importing the Linux
//!    run's serialized FMU states), and natively again (importing the Windows run's states),
//!    each bounded in time;
//! 5. compares the two outputs: every check, log message and name identical; every Integer
//!    and Boolean output identical at every step; every Real output equal to 1e-9 of the
//!    variable's range. Not bit for bit: Rust's `sin`, `cos`, `exp`, … call the C library's,
//!    glibc's on Linux and msvcrt's on Windows (Wine's own under Wine), which round some
//!    results differently in the last bit; the test prints how many values differ and by how
//!    much.

use std::collections::BTreeMap;
use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use harness::fmus::OUR_FMUS;
use harness::pack::pack;
use harness::win64::{self, TARGET, Toolchain};
use harness::workspace::{Workspace, needs_pack};

/// The battery built for this machine.
const BATTERY: &str = env!("CARGO_BIN_EXE_qddot-fmi-battery");
/// How far a Real output of the Windows run may be from the Linux one, relative to the
/// largest magnitude the variable takes in the run.
const REAL_TOLERANCE: f64 = 1e-9;

fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
}

/// Skips the test (printing why) or, under CI, fails it.
fn unavailable(why: &str) {
    if in_ci() {
        panic!("CI=true and the Wine test cannot run: {why}");
    }
    eprintln!("SKIPPED (the Wine test needs Wine and the {TARGET} toolchain): {why}");
}

fn on_path(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

/// Wine's loader and server.
#[derive(Debug)]
struct Wine {
    loader: PathBuf,
    server: PathBuf,
}

/// `$QDDOT_WINE`, else Debian's `/usr/lib/wine/wine64` (package `wine64`, not on PATH), else
/// `wine64` or `wine` on PATH; the server beside the loader, else on PATH.
fn find_wine() -> Result<Wine, String> {
    if let Some(w) = std::env::var_os("QDDOT_WINE").map(PathBuf::from)
        && !w.is_file()
    {
        return Err(format!("QDDOT_WINE={} is not a file", w.display()));
    }
    let loader = std::env::var_os("QDDOT_WINE")
        .map(PathBuf::from)
        .or_else(|| Some(PathBuf::from("/usr/lib/wine/wine64")).filter(|p| p.is_file()))
        .or_else(|| on_path("wine64"))
        .or_else(|| on_path("wine"))
        .ok_or("no Wine: neither /usr/lib/wine/wine64 nor wine64 or wine on PATH (Debian: `apt-get install wine64`, which .ci/setup does; or set QDDOT_WINE)")?;
    let server = loader
        .parent()
        .map(|d| d.join("wineserver"))
        .filter(|p| p.is_file())
        .or_else(|| on_path("wineserver"))
        .ok_or_else(|| format!("no wineserver beside {} or on PATH", loader.display()))?;
    Ok(Wine { loader, server })
}

/// A throw-away WINEPREFIX; its wineserver is stopped on drop (only this prefix's).
struct Prefix<'w> {
    dir: tempfile::TempDir,
    wine: &'w Wine,
}

impl Prefix<'_> {
    fn command(&self, program: &Path) -> Command {
        let mut c = Command::new(program);
        c.env("WINEPREFIX", self.dir.path())
            .env("WINEDEBUG", "-all")
            // no Mono or Gecko installers on the first start
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=");
        c
    }
}

impl Drop for Prefix<'_> {
    fn drop(&mut self) {
        let _ = self
            .command(&self.wine.server)
            .arg("-k")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status();
    }
}

/// Runs `cmd` with its output in files under `dir`, killing it after `limit`; panics, with
/// its output, unless it exits with status 0. Returns its stdout and how long it took.
fn run(cmd: &mut Command, dir: &Path, what: &str, limit: Duration) -> (String, Duration) {
    let tag: String = what
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
        .collect();
    let (out_path, err_path) = (
        dir.join(format!("{tag}.out")),
        dir.join(format!("{tag}.err")),
    );
    let file = |p: &Path| std::fs::File::create(p).expect("a log file in the work folder");
    let t0 = Instant::now();
    let mut child = cmd
        .stdout(file(&out_path))
        .stderr(file(&err_path))
        .stdin(Stdio::null())
        .spawn()
        .unwrap_or_else(|e| panic!("{what}: cannot start {cmd:?}: {e}"));
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for the child") {
            break Some(s);
        }
        if t0.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    let read = |p: &Path| {
        let mut s = String::new();
        let _ = std::fs::File::open(p).and_then(|mut f| f.read_to_string(&mut s));
        s
    };
    let (out, err) = (read(&out_path), read(&err_path));
    match status {
        Some(s) if s.success() => (out, t0.elapsed()),
        Some(s) => panic!("{what} failed ({s}): {cmd:?}\n--- stdout\n{out}\n--- stderr\n{err}"),
        None => panic!(
            "{what} did not finish within {limit:?}: {cmd:?}\n--- stdout\n{out}\n--- stderr\n{err}"
        ),
    }
}

/// The packed FMUs, packed first when stale or without their Windows binary; each checked to
/// carry both binaries, its DLL checked again from the archive.
fn packed_fmus(ws: &Workspace) -> Vec<PathBuf> {
    let has_both = |path: &Path, id: &str| -> Result<(), String> {
        let file = std::fs::File::open(path).map_err(|e| e.to_string())?;
        let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
        zip.by_name(&format!("binaries/linux64/{id}.so"))
            .map_err(|e| format!("binaries/linux64/{id}.so: {e}"))?;
        let mut dll = Vec::new();
        zip.by_name(&format!("binaries/win64/{id}.dll"))
            .map_err(|e| format!("binaries/win64/{id}.dll: {e}"))?
            .read_to_end(&mut dll)
            .map_err(|e| e.to_string())?;
        win64::check_dll(Path::new(&format!("{}:{id}.dll", path.display())), &dll)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let all_there = || {
        OUR_FMUS
            .iter()
            .all(|c| has_both(&ws.packed(*c), c.model_identifier).is_ok())
    };
    if needs_pack(ws) || !all_there() {
        eprintln!("packing the FMUs (stale, or without binaries/win64)");
        pack(ws, true).expect("harness pack");
    }
    OUR_FMUS
        .iter()
        .map(|c| {
            let p = ws.packed(*c);
            if let Err(e) = has_both(&p, c.model_identifier) {
                panic!("{}: {e}", p.display());
            }
            p
        })
        .collect()
}

/// One run's output file, parsed.
#[derive(Debug)]
struct Output {
    /// Every line that is not a step row, in order.
    lines: Vec<String>,
    /// Output columns: (FMU.name, type).
    columns: Vec<(String, String)>,
    /// `step K` rows.
    steps: BTreeMap<usize, Vec<u64>>,
    /// `imported-step K` rows.
    imported: BTreeMap<usize, Vec<u64>>,
}

fn parse(path: &Path) -> Output {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut out = Output {
        lines: Vec::new(),
        columns: Vec::new(),
        steps: BTreeMap::new(),
        imported: BTreeMap::new(),
    };
    for line in text.lines() {
        let mut words = line.split(' ');
        let first = words.next().unwrap_or("");
        let rows = match first {
            "step" => Some(&mut out.steps),
            "imported-step" => Some(&mut out.imported),
            _ => None,
        };
        if let Some(rows) = rows {
            let k: usize = words
                .next()
                .and_then(|k| k.parse().ok())
                .expect("step number");
            let bits = words
                .map(|w| u64::from_str_radix(w, 16).expect("hex bits"))
                .collect();
            rows.insert(k, bits);
            continue;
        }
        if first == "outputs" {
            let fmu = words.next().unwrap_or("?").to_owned();
            for w in words {
                let (name, ty) = w.rsplit_once(':').expect("name:Type");
                out.columns.push((format!("{fmu}.{name}"), ty.to_owned()));
            }
        }
        out.lines.push(line.to_owned());
    }
    out
}

/// How two sets of rows compare.
#[derive(Debug, Default)]
struct Comparison {
    values: usize,
    bitwise_different: usize,
    max_relative: f64,
    first: Option<(usize, String)>,
    /// Values beyond the tolerance (or different Integers/Booleans): (step, column, a, b).
    failures: Vec<(usize, String, String, String)>,
}

fn compare(
    columns: &[(String, String)],
    a: &BTreeMap<usize, Vec<u64>>,
    b: &BTreeMap<usize, Vec<u64>>,
) -> Comparison {
    assert_eq!(
        a.keys().collect::<Vec<_>>(),
        b.keys().collect::<Vec<_>>(),
        "the two runs recorded different steps"
    );
    let scale: Vec<f64> = (0..columns.len())
        .map(|j| {
            a.values()
                .chain(b.values())
                .map(|r| f64::from_bits(r[j]).abs())
                .filter(|x| x.is_finite())
                .fold(0.0, f64::max)
        })
        .collect();
    let mut c = Comparison::default();
    for (k, ra) in a {
        let rb = &b[k];
        assert_eq!(ra.len(), columns.len(), "step {k}: row length");
        assert_eq!(rb.len(), columns.len(), "step {k}: row length");
        for (j, ((name, ty), (&x, &y))) in columns.iter().zip(ra.iter().zip(rb)).enumerate() {
            c.values += 1;
            if x == y {
                continue;
            }
            c.bitwise_different += 1;
            c.first.get_or_insert((*k, name.clone()));
            let (fx, fy) = (f64::from_bits(x), f64::from_bits(y));
            let within = ty == "Real"
                && ((fx.is_nan() && fy.is_nan()) || (fx - fy).abs() <= REAL_TOLERANCE * scale[j]);
            if ty == "Real" && fx.is_finite() && fy.is_finite() {
                let rel = (fx - fy).abs() / scale[j].max(f64::MIN_POSITIVE);
                c.max_relative = c.max_relative.max(rel);
            }
            if !within {
                let show = |v: u64, f: f64| {
                    if ty == "Real" {
                        format!("{f:e}")
                    } else {
                        v.to_string()
                    }
                };
                c.failures
                    .push((*k, name.clone(), show(x, fx), show(y, fy)));
            }
        }
    }
    c
}

fn summary(what: &str, c: &Comparison) -> String {
    format!(
        "{what}: {} of {} values differ in their bits{}, the largest by {:.2e} of the variable's range",
        c.bitwise_different,
        c.values,
        c.first
            .as_ref()
            .map(|(k, n)| format!(" (the first: {n} at step {k})"))
            .unwrap_or_default(),
        c.max_relative
    )
}

fn assert_within(what: &str, c: &Comparison) {
    eprintln!("{}", summary(what, c));
    assert!(
        c.failures.is_empty(),
        "{what}: {} values beyond {REAL_TOLERANCE:e} of their range (or different Integers/Booleans), the first ones: {:#?}",
        c.failures.len(),
        &c.failures[..c.failures.len().min(10)]
    );
}

#[test]
fn the_win64_dlls_pass_the_battery_under_wine_as_the_linux_libraries_do() {
    let tc: Toolchain = match win64::toolchain() {
        Ok(tc) => tc,
        Err(why) => return unavailable(&why.to_string()),
    };
    let wine = match find_wine() {
        Ok(w) => w,
        Err(why) => return unavailable(&why),
    };
    let ws = Workspace::locate();
    let t_total = Instant::now();
    let fmus = packed_fmus(&ws);

    let work = tempfile::Builder::new()
        .prefix("qddot-wine-")
        .tempdir()
        .expect("a work folder");
    let w = work.path();
    let fmu_dir = w.join("fmus");
    std::fs::create_dir(&fmu_dir).expect("fmus/");
    for f in &fmus {
        std::fs::copy(f, fmu_dir.join(f.file_name().expect("a file name"))).expect("copy .fmu");
    }

    // The battery for Windows.
    let t0 = Instant::now();
    win64::cargo_build(
        &ws,
        &tc,
        &["-p", "qddot-win64", "--bin", "qddot-fmi-battery"],
    )
    .expect("cross build of the battery");
    let build_time = t0.elapsed();
    let exe = ws
        .target
        .join(TARGET)
        .join("release")
        .join("qddot-fmi-battery.exe");
    assert!(exe.is_file(), "{} was not built", exe.display());

    // The stub and the prefix.
    let stub = w.join("bcryptprimitives.dll");
    let source = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("wine")
        .join("bcryptprimitives.c");
    run(
        Command::new(&tc.linker)
            .args(["-shared", "-O2", "-Wall", "-o"])
            .arg(&stub)
            .arg(&source)
            .arg("-ladvapi32"),
        w,
        "build the bcryptprimitives stub",
        Duration::from_secs(120),
    );
    let prefix = Prefix {
        dir: tempfile::Builder::new()
            .prefix("qddot-wineprefix-")
            .tempdir()
            .expect("a prefix folder"),
        wine: &wine,
    };
    let (_, boot_time) = run(
        prefix.command(&wine.loader).args(["wineboot", "--init"]),
        w,
        "wineboot --init",
        Duration::from_secs(300),
    );
    let system32 = prefix
        .dir
        .path()
        .join("drive_c")
        .join("windows")
        .join("system32");
    assert!(system32.is_dir(), "wineboot made no {}", system32.display());
    std::fs::copy(&stub, system32.join("bcryptprimitives.dll")).expect("install the stub");

    // Linux, Windows importing Linux's states, Linux importing Windows' states.
    let limit = Duration::from_secs(300);
    let (native0, _) = run(
        Command::new(BATTERY)
            .current_dir(w)
            .args(["fmus", "linux0.txt"]),
        w,
        "the battery on linux64",
        limit,
    );
    let (windows, wine_time) = run(
        prefix.command(&wine.loader).current_dir(w).arg(&exe).args([
            "fmus",
            "win64.txt",
            "linux0.txt",
        ]),
        w,
        "the battery on win64 under Wine",
        limit,
    );
    let (native, _) = run(
        Command::new(BATTERY)
            .current_dir(w)
            .args(["fmus", "linux.txt", "win64.txt"]),
        w,
        "the battery on linux64, importing the win64 states",
        limit,
    );
    eprint!("{native0}{windows}{native}");
    assert!(
        windows.contains("(win64)"),
        "the Wine run is the Windows build: {windows}"
    );

    let (l, wn) = (parse(&w.join("linux.txt")), parse(&w.join("win64.txt")));
    assert!(
        l.lines.iter().filter(|x| x.starts_with("check ")).count() >= 50,
        "the battery ran its checks: {:#?}",
        l.lines
    );
    if let Some(i) =
        (0..l.lines.len().max(wn.lines.len())).find(|&i| l.lines.get(i) != wn.lines.get(i))
    {
        panic!(
            "line {} of the non-step output differs:\n  linux64: {:?}\n  win64:   {:?}",
            i + 1,
            l.lines.get(i),
            wn.lines.get(i)
        );
    }
    assert_eq!(
        l.steps.len(),
        1001,
        "the outputs at t = 0 and after 1000 steps"
    );
    assert_eq!(
        wn.imported.len(),
        501,
        "the imported states replayed 500 steps"
    );

    assert_within(
        "win64 vs linux64, the coupled run",
        &compare(&l.columns, &l.steps, &wn.steps),
    );
    let tail = |o: &Output| -> BTreeMap<usize, Vec<u64>> {
        o.steps.range(500..).map(|(k, r)| (*k, r.clone())).collect()
    };
    assert_within(
        "win64 replaying linux64's serialized states vs its own run",
        &compare(&wn.columns, &tail(&wn), &wn.imported),
    );
    assert_within(
        "linux64 replaying win64's serialized states vs its own run",
        &compare(&l.columns, &tail(&l), &l.imported),
    );
    eprintln!(
        "the Wine test took {:.1} s: cross build of the battery {:.1} s, wineboot {:.1} s, the battery under Wine {:.1} s",
        t_total.elapsed().as_secs_f64(),
        build_time.as_secs_f64(),
        boot_time.as_secs_f64(),
        wine_time.as_secs_f64()
    );
}
