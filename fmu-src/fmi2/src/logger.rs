//! The FMU's side of the master's logger callback.
//!
//! The callback is a C variadic function whose `message` argument is a printf format
//! (fmpy runs `vsnprintf` on it), so every message goes out as `logger(env, name, status,
//! category, "%s", text)`: a `%` in the text is never interpreted. The instance name and
//! `componentEnvironment` are the ones given to `fmi2Instantiate` (the name copied).

use crate::ffi::*;
use crate::model::{Level, Log};
use std::ffi::{CStr, CString, c_void};

/// Category bits, in the order of [`crate::variables::LOG_CATEGORIES`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    Calls = 5,
}

impl Category {
    fn c_name(self) -> &'static CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::Calls => c"logCalls",
        }
    }
    /// Bit mask of a `<LogCategories>` name (`logAll` = every bit); `None` if unknown.
    pub fn mask_of(name: &str) -> Option<u32> {
        Some(match name {
            "logEvents" => 1 << 0,
            "logStatusWarning" => 1 << 1,
            "logStatusDiscard" => 1 << 2,
            "logStatusError" => 1 << 3,
            "logStatusFatal" => 1 << 4,
            "logCalls" => 1 << 5,
            "logAll" => ALL_CATEGORIES,
            _ => return None,
        })
    }
}

/// Every category bit.
pub const ALL_CATEGORIES: u32 = (1 << 6) - 1;

/// The copied logger callback, environment and instance name of one instance.
#[derive(Debug)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    env: fmi2ComponentEnvironment,
    name: CString,
    /// `loggingOn` of `fmi2Instantiate` / `fmi2SetDebugLogging`.
    pub logging_on: bool,
    /// Enabled category bits (debug categories are only shown with `logging_on`).
    pub categories: u32,
}

impl Logger {
    /// A logger from the (copied) callbacks.
    pub fn new(
        callback: fmi2CallbackLogger,
        env: *mut c_void,
        instance_name: &str,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback,
            env,
            name: to_cstring(instance_name),
            logging_on,
            categories: ALL_CATEGORIES,
        }
    }

    /// Whether a message of this category would be sent. Status categories of warnings and
    /// worse are always sent; the others only with debug logging on and the category enabled.
    pub fn enabled(&self, cat: Category) -> bool {
        match cat {
            Category::StatusWarning
            | Category::StatusDiscard
            | Category::StatusError
            | Category::StatusFatal => true,
            _ => self.logging_on && self.categories & (1 << cat as u32) != 0,
        }
    }

    /// Send one message.
    pub fn emit(&self, status: fmi2Status, cat: Category, message: &str) {
        if !self.enabled(cat) {
            return;
        }
        let Some(cb) = self.callback else { return };
        let msg = to_cstring(message);
        // SAFETY: the callback was given by the master for this instance; every pointer passed
        // is a valid NUL-terminated string alive for the duration of the call, and the format
        // "%s" consumes exactly the one variadic argument passed.
        unsafe {
            cb(
                self.env,
                self.name.as_ptr(),
                status,
                cat.c_name().as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            );
        }
    }

    /// Log an error (`fmi2Error`, category `logStatusError`).
    pub fn error(&self, message: &str) {
        self.emit(fmi2Error, Category::StatusError, message);
    }
}

/// A C string from arbitrary text: interior NULs are escaped as `\0`.
pub fn to_cstring(s: &str) -> CString {
    CString::new(s).unwrap_or_else(|_| {
        let escaped = s.replace('\0', "\\0");
        CString::new(escaped).unwrap_or_default()
    })
}

/// The [`Log`] handed to model code: forwards to the master's logger and remembers whether a
/// warning was logged (the call then returns `fmi2Warning`).
pub struct ModelLog<'a> {
    logger: &'a Logger,
    /// A warning was logged during this call.
    pub warned: bool,
}

impl<'a> ModelLog<'a> {
    /// Wrap a logger.
    pub fn new(logger: &'a Logger) -> Self {
        ModelLog {
            logger,
            warned: false,
        }
    }
}

impl Log for ModelLog<'_> {
    fn log(&mut self, level: Level, message: &str) {
        match level {
            Level::Info => self.logger.emit(fmi2OK, Category::Events, message),
            Level::Warning => {
                self.warned = true;
                self.logger
                    .emit(fmi2Warning, Category::StatusWarning, message)
            }
            Level::Error => self.logger.emit(fmi2Error, Category::StatusError, message),
        }
    }
    fn info_enabled(&self) -> bool {
        self.logger.enabled(Category::Events)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interior_nul_is_escaped() {
        assert_eq!(to_cstring("a\0b").to_str().unwrap(), "a\\0b");
        assert_eq!(to_cstring("100%x").to_str().unwrap(), "100%x");
    }

    #[test]
    fn categories() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "x", false);
        assert!(l.enabled(Category::StatusError));
        assert!(!l.enabled(Category::Calls));
        l.logging_on = true;
        assert!(l.enabled(Category::Calls));
        l.categories = Category::mask_of("logEvents").unwrap();
        assert!(!l.enabled(Category::Calls));
        assert!(l.enabled(Category::Events));
        assert_eq!(Category::mask_of("logAll"), Some(ALL_CATEGORIES));
        assert_eq!(Category::mask_of("nope"), None);
    }
}
