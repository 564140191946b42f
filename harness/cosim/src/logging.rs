//! A small `log` implementation for the CLI: `[LEVEL target] message` on stderr.
//!
//! FMU messages arrive with target `fmu` and the instance name in the text (see
//! [`crate::fmi`]). The level comes from the first of the environment variables given to
//! [`init`] that is set (`error`, `warn`, `info`, `debug`, `trace`, `off`), default `info`
//! (`warn` when quiet).

use log::{Level, LevelFilter, Log, Metadata, Record};

struct StderrLogger;

impl Log for StderrLogger {
    fn enabled(&self, metadata: &Metadata<'_>) -> bool {
        metadata.level() <= log::max_level()
    }

    fn log(&self, record: &Record<'_>) {
        if self.enabled(record.metadata()) {
            let level = match record.level() {
                Level::Error => "ERROR",
                Level::Warn => "WARN ",
                Level::Info => "INFO ",
                Level::Debug => "DEBUG",
                Level::Trace => "TRACE",
            };
            eprintln!("[{level} {}] {}", record.target(), record.args());
        }
    }

    fn flush(&self) {}
}

static LOGGER: StderrLogger = StderrLogger;

/// Parses a level word (`warn`, `INFO`, ...).
pub fn parse_level(s: &str) -> Option<LevelFilter> {
    s.trim().parse().ok()
}

/// Installs the logger (once; later calls only change the level), its level from the first
/// of `env_vars` that is set to a level word.
pub fn init(quiet: bool, env_vars: &[&str]) {
    let from_env = env_vars
        .iter()
        .find_map(|v| std::env::var(v).ok())
        .and_then(|s| parse_level(&s));
    let level = from_env.unwrap_or(if quiet {
        LevelFilter::Warn
    } else {
        LevelFilter::Info
    });
    let _ = log::set_logger(&LOGGER);
    log::set_max_level(level);
}
