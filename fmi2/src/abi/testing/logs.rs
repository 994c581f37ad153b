//! Capture of the messages that reach the importer's logger, per instance name.

use std::collections::HashMap;
use std::sync::{Mutex, Once};

/// Panics whose message contains this text are a test's deliberate ones (e.g. a model's
/// panic hook that the layer must turn into fmi2Fatal): [`init`]'s panic hook keeps them out of
/// the test output; every other panic is printed as usual.
pub const DELIBERATE_PANIC: &str = "deliberate test panic";

/// One message that reached the importer's logger (through fmi-sys's `callback_logger_handler`,
/// which formats with vsnprintf and forwards to `callback_log`, which emits through `log`).
#[derive(Debug, Clone, PartialEq)]
pub struct Rec {
    /// fmi-sys maps fmi2OK → Info, fmi2Warning → Warn, fmi2Discard → Trace,
    /// fmi2Error and fmi2Fatal → Error.
    pub level: log::Level,
    /// The formatted message.
    pub message: String,
}

/// Records per instance name (the `log` target is the instance name).
static RECORDS: Mutex<Option<HashMap<String, Vec<Rec>>>> = Mutex::new(None);

struct Capture;

impl log::Log for Capture {
    fn enabled(&self, _: &log::Metadata<'_>) -> bool {
        true
    }
    fn log(&self, record: &log::Record<'_>) {
        let mut g = RECORDS.lock().unwrap_or_else(|e| e.into_inner());
        g.get_or_insert_with(HashMap::new)
            .entry(record.target().to_string())
            .or_default()
            .push(Rec {
                level: record.level(),
                message: record.args().to_string(),
            });
    }
    fn flush(&self) {}
}

static CAPTURE: Capture = Capture;
static INIT: Once = Once::new();

/// Installs the capturing logger and a panic hook that keeps deliberate panics (see
/// [`DELIBERATE_PANIC`]) out of the test output. Idempotent; every instantiation calls it.
pub fn init() {
    INIT.call_once(|| {
        log::set_logger(&CAPTURE).expect("no other logger in the test binary");
        log::set_max_level(log::LevelFilter::Trace);
        let default = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            let text = info
                .payload()
                .downcast_ref::<String>()
                .map(String::as_str)
                .or_else(|| info.payload().downcast_ref::<&str>().copied())
                .unwrap_or("");
            if !text.contains(DELIBERATE_PANIC) {
                default(info);
            }
        }));
    });
}

/// Removes and returns the records logged under instance name `name`.
pub fn take_logs(name: &str) -> Vec<Rec> {
    let mut g = RECORDS.lock().unwrap_or_else(|e| e.into_inner());
    g.get_or_insert_with(HashMap::new)
        .remove(name)
        .unwrap_or_default()
}

/// The records logged under `name` so far (not removed).
pub fn peek_logs(name: &str) -> Vec<Rec> {
    let g = RECORDS.lock().unwrap_or_else(|e| e.into_inner());
    g.as_ref()
        .and_then(|m| m.get(name))
        .cloned()
        .unwrap_or_default()
}

/// Whether any record is at `level` and contains every one of `parts`.
pub fn has(logs: &[Rec], level: log::Level, parts: &[&str]) -> bool {
    logs.iter()
        .any(|r| r.level == level && parts.iter().all(|p| r.message.contains(p)))
}
