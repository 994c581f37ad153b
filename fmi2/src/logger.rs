//! Logging through the importer's `fmi2CallbackLogger`.
//!
//! The message is always passed as the argument of a `"%s"` format (the callback's message
//! parameter is a printf format in importers, so a `%` in a message must never reach it as a
//! format). Errors and fatal messages are always logged; everything else only in categories that
//! `fmi2SetDebugLogging` enabled.

#![forbid(unsafe_code)]

use crate::Status;
use model_description::LogCategory;

/// Log categories every pathfmu FMU declares (models may add their own).
pub const STANDARD_LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory {
        name: "logStatusWarning",
        description: "Warnings (always reported when enabled)",
    },
    LogCategory {
        name: "logStatusDiscard",
        description: "Discarded steps and the reason",
    },
    LogCategory {
        name: "logStatusError",
        description: "Errors: invalid calls, arguments and failed computations (always logged)",
    },
    LogCategory {
        name: "logStatusFatal",
        description: "Fatal errors, e.g. an internal panic (always logged)",
    },
    LogCategory {
        name: "logCalls",
        description: "Every FMI function call with its arguments",
    },
    LogCategory {
        name: "logEvents",
        description: "Model events: initialization summary, parameter changes",
    },
];

/// The sink the ABI layer gives the logger (wraps the C callback).
pub type Sink = Box<dyn Fn(Status, &str, &str) + Send>;

/// Per-instance logger: the callback and the set of enabled categories.
pub struct Logger {
    sink: Option<Sink>,
    categories: Vec<&'static str>,
    enabled: Vec<bool>,
}

impl Logger {
    /// A logger over `sink` for the declared `categories`; `logging_on` enables all of them.
    pub fn new(sink: Option<Sink>, categories: &[LogCategory], logging_on: bool) -> Self {
        Logger {
            sink,
            categories: categories.iter().map(|c| c.name).collect(),
            enabled: vec![logging_on; categories.len()],
        }
    }

    /// A logger that discards everything (tests, or a null callback).
    pub fn silent() -> Self {
        Logger {
            sink: None,
            categories: Vec::new(),
            enabled: Vec::new(),
        }
    }

    /// `fmi2SetDebugLogging`: enable/disable the named categories (all when `names` is empty).
    /// Unknown names are returned as an error and change nothing.
    pub fn set_debug_logging(&mut self, on: bool, names: &[&str]) -> Result<(), String> {
        if names.is_empty() {
            self.enabled.iter_mut().for_each(|e| *e = on);
            return Ok(());
        }
        let mut idx = Vec::with_capacity(names.len());
        for n in names {
            match self.categories.iter().position(|c| c == n) {
                Some(i) => idx.push(i),
                None => {
                    return Err(format!(
                        "unknown log category '{n}' (declared: {})",
                        self.categories.join(", ")
                    ));
                }
            }
        }
        for i in idx {
            self.enabled[i] = on;
        }
        Ok(())
    }

    /// Whether messages of `category` are currently passed on.
    pub fn enabled(&self, category: &str) -> bool {
        self.categories
            .iter()
            .zip(&self.enabled)
            .any(|(c, e)| *c == category && *e)
    }

    /// Logs `message` under `category` with `status`. Error and fatal messages are always
    /// passed on; others only if their category is enabled.
    pub fn log(&self, status: Status, category: &str, message: &str) {
        let always = matches!(status, Status::Error | Status::Fatal);
        if (always || self.enabled(category))
            && let Some(sink) = &self.sink
        {
            sink(status, category, message);
        }
    }

    /// Logs an error (category `logStatusError`).
    pub fn error(&self, message: &str) {
        self.log(Status::Error, "logStatusError", message);
    }

    /// Logs a warning (category `logStatusWarning`).
    pub fn warning(&self, message: &str) {
        self.log(Status::Warning, "logStatusWarning", message);
    }

    /// Logs an informational event (category `logEvents`).
    pub fn event(&self, message: &str) {
        self.log(Status::Ok, "logEvents", message);
    }

    /// Logs a call trace (category `logCalls`); `message` is only built when enabled.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.enabled("logCalls") {
            self.log(Status::Ok, "logCalls", &message());
        }
    }
}
