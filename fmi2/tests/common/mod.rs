//! Shared helpers of the export-layer ABI tests: the demo model exported through
//! `export_fmi2!`, a capturing `log` backend behind fmi-sys's C logger trampoline, and a thin
//! owner of one instance that calls the exported C functions.
//!
//! Every test crate that includes this module exports the 34 `fmi2*` symbols of the demo model
//! (one `export_fmi2!` per test binary) and calls them exactly as an importer would.

#![allow(dead_code, clippy::missing_safety_doc)]

#[path = "../demo_model.rs"]
pub mod demo_model;

pub use demo_model::{Demo, DemoVar};
pub use fmi2::sys::*;

fmi2::export_fmi2!(Demo);

use fmi2::CoSimModel;
use fmi2::fmu_state::Snapshot;
use std::collections::HashMap;
use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, Once};

pub const OK: fmi2Status = fmi2Status_fmi2OK;
pub const WARNING: fmi2Status = fmi2Status_fmi2Warning;
pub const DISCARD: fmi2Status = fmi2Status_fmi2Discard;
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;
pub const FATAL: fmi2Status = fmi2Status_fmi2Fatal;

/// Value references of the demo model.
pub const U: u32 = DemoVar::U as u32;
pub const K: u32 = DemoVar::K as u32;
pub const X0: u32 = DemoVar::X0 as u32;
pub const X: u32 = DemoVar::X as u32;
pub const LABEL: u32 = DemoVar::Label as u32;
pub const MODE: u32 = DemoVar::Mode as u32;
pub const FLAG: u32 = DemoVar::Flag as u32;
pub const PANIC_AT: u32 = DemoVar::PanicAt as u32;
pub const CALC: u32 = DemoVar::Calc as u32;

/// Name of the FMI status, for assertion messages.
pub fn status_name(s: fmi2Status) -> &'static str {
    match s {
        0 => "fmi2OK",
        1 => "fmi2Warning",
        2 => "fmi2Discard",
        3 => "fmi2Error",
        4 => "fmi2Fatal",
        5 => "fmi2Pending",
        _ => "(invalid fmi2Status)",
    }
}

// ---------------------------------------------------------------------------------------------
// Log capture
// ---------------------------------------------------------------------------------------------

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

/// Installs the capturing logger and a panic hook that keeps the demo model's deliberate
/// panics out of the test output (every other panic is printed as usual).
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
            if !text.contains("deliberate test panic") {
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

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A process-unique instance name starting with `prefix`.
pub fn unique_name(prefix: &str) -> String {
    format!("{prefix}-{}", COUNTER.fetch_add(1, Ordering::Relaxed))
}

// ---------------------------------------------------------------------------------------------
// Callbacks and instantiation
// ---------------------------------------------------------------------------------------------

/// `fmi2CallbackFunctions` holding only the logger trampoline; shareable because the
/// component environment is NULL.
pub struct Callbacks(pub fmi2CallbackFunctions);
// SAFETY: the struct holds function pointers and a NULL environment only.
unsafe impl Sync for Callbacks {}

/// Callbacks with fmi-sys's C logger trampoline (formats with vsnprintf, like an importer).
pub static CALLBACKS: Callbacks = Callbacks(fmi2CallbackFunctions {
    logger: Some(logger::callback_logger_handler),
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: null_mut(),
});

/// Callbacks without a logger.
pub static NO_LOGGER: Callbacks = Callbacks(fmi2CallbackFunctions {
    logger: None,
    allocateMemory: None,
    freeMemory: None,
    stepFinished: None,
    componentEnvironment: null_mut(),
});

/// The demo model's GUID as a C string.
pub fn guid() -> CString {
    CString::new(Demo::interface().guid.clone()).expect("GUID without NUL")
}

/// Raw `fmi2Instantiate` with C strings (None = NULL pointer).
pub fn instantiate_raw(
    name: Option<&CStr>,
    kind: fmi2Type,
    guid: Option<&CStr>,
    resources: Option<&CStr>,
    callbacks: *const fmi2CallbackFunctions,
    logging_on: bool,
) -> fmi2Component {
    init();
    let p = |s: Option<&CStr>| s.map_or(null(), CStr::as_ptr);
    // SAFETY: valid C strings or NULL, callbacks static or NULL.
    unsafe {
        fmi2Instantiate(
            p(name),
            kind,
            p(guid),
            p(resources),
            callbacks,
            0,
            i32::from(logging_on),
        )
    }
}

/// Owner of one demo instance; frees it on drop.
pub struct Fmu {
    /// The component pointer (NULL once freed).
    pub c: fmi2Component,
    /// The unique instance name (the log target).
    pub name: String,
}

// SAFETY: an instance may be used from any thread, one thread at a time (the layer keeps no
// global mutable state; the tests move an `Fmu` into one thread).
unsafe impl Send for Fmu {}

impl Fmu {
    /// A Co-Simulation instance with logging on and no resource location.
    pub fn new(prefix: &str) -> Fmu {
        Fmu::with(prefix, true, None)
    }

    /// An instance with `logging_on` and an optional resource URI.
    pub fn with(prefix: &str, logging_on: bool, resources: Option<&str>) -> Fmu {
        let name = unique_name(prefix);
        let cname = CString::new(name.clone()).expect("name");
        let res = resources.map(|r| CString::new(r).expect("uri"));
        let c = instantiate_raw(
            Some(&cname),
            fmi2Type_fmi2CoSimulation,
            Some(&guid()),
            res.as_deref(),
            &CALLBACKS.0,
            logging_on,
        );
        assert!(
            !c.is_null(),
            "fmi2Instantiate returned NULL: {:?}",
            take_logs(&name)
        );
        Fmu { c, name }
    }

    /// Frees the instance now.
    pub fn free(mut self) {
        // SAFETY: our live instance, freed once.
        unsafe { fmi2FreeInstance(self.c) };
        self.c = null_mut();
    }

    /// Removes and returns this instance's log records.
    pub fn logs(&self) -> Vec<Rec> {
        take_logs(&self.name)
    }

    /// Drops this instance's log records.
    pub fn clear_logs(&self) {
        take_logs(&self.name);
    }

    /// Messages logged at Error level (fmi2Error and fmi2Fatal), removing all records.
    pub fn errors(&self) -> Vec<String> {
        self.logs()
            .into_iter()
            .filter(|r| r.level == log::Level::Error)
            .map(|r| r.message)
            .collect()
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        fmi2SetupExperiment(
            self.c,
            0,
            0.0,
            start,
            i32::from(stop.is_some()),
            stop.unwrap_or(0.0),
        )
    }
    pub fn enter_init(&self) -> fmi2Status {
        fmi2EnterInitializationMode(self.c)
    }
    pub fn exit_init(&self) -> fmi2Status {
        fmi2ExitInitializationMode(self.c)
    }
    pub fn terminate(&self) -> fmi2Status {
        fmi2Terminate(self.c)
    }
    pub fn reset(&self) -> fmi2Status {
        fmi2Reset(self.c)
    }
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        fmi2DoStep(self.c, t, h, 1)
    }

    /// Setup (start 0, no stop time), enter and exit initialization, asserting fmi2OK.
    pub fn init(&self) {
        self.init_with(0.0, None);
    }

    /// Setup with `start`/`stop`, enter and exit initialization, asserting fmi2OK.
    pub fn init_with(&self, start: f64, stop: Option<f64>) {
        assert_eq!(
            self.setup(start, stop),
            OK,
            "setup: {:?}",
            peek_logs(&self.name)
        );
        assert_eq!(self.enter_init(), OK, "enter: {:?}", peek_logs(&self.name));
        assert_eq!(self.exit_init(), OK, "exit: {:?}", peek_logs(&self.name));
    }

    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Real, asserting fmi2OK.
    pub fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_reals(&[vr]);
        assert_eq!(s, OK, "fmi2GetReal({vr}): {:?}", peek_logs(&self.name));
        v[0]
    }
    pub fn get_integers(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { fmi2GetInteger(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    pub fn get_booleans(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-7; vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { fmi2GetBoolean(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// Strings (copied out of the FMU's buffers); None for a NULL pointer.
    pub fn get_strings(&self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![null(); vrs.len()];
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { fmi2GetString(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        let strings = out
            .iter()
            // SAFETY: NUL-terminated strings owned by the FMU until its next call.
            .map(|&p| {
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
            })
            .collect();
        (s, strings)
    }

    pub fn set_reals(&self, vrs: &[u32], xs: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: arrays of vrs.len() elements.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    pub fn set_real(&self, vr: u32, x: f64) -> fmi2Status {
        self.set_reals(&[vr], &[x])
    }
    pub fn set_integers(&self, vrs: &[u32], xs: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: arrays of vrs.len() elements.
        unsafe { fmi2SetInteger(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    pub fn set_booleans(&self, vrs: &[u32], xs: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: arrays of vrs.len() elements.
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    /// Sets strings given as raw bytes (need not be UTF-8; must not contain NUL).
    pub fn set_strings_bytes(&self, vrs: &[u32], xs: &[&[u8]]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        let owned: Vec<CString> = xs
            .iter()
            .map(|b| CString::new(b.to_vec()).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: arrays of vrs.len() elements; strings live until after the call.
        unsafe { fmi2SetString(self.c, vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }
    pub fn set_string(&self, vr: u32, s: &str) -> fmi2Status {
        self.set_strings_bytes(&[vr], &[s.as_bytes()])
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, asserting fmi2OK.
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        // SAFETY: valid out-pointer.
        let s = unsafe { fmi2GetRealStatus(self.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        assert_eq!(s, OK, "fmi2GetRealStatus: {:?}", peek_logs(&self.name));
        t
    }

    /// `fmi2GetFMUstate` into a new state, asserting fmi2OK.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut st: fmi2FMUstate = null_mut();
        // SAFETY: valid out-pointer.
        let s = unsafe { fmi2GetFMUstate(self.c, &mut st) };
        assert_eq!(s, OK, "fmi2GetFMUstate: {:?}", peek_logs(&self.name));
        assert!(!st.is_null());
        st
    }

    /// `fmi2FreeFMUstate`, asserting fmi2OK and that the pointer was set to NULL.
    pub fn free_state(&self, mut st: fmi2FMUstate) {
        // SAFETY: a state of this FMU.
        let s = unsafe { fmi2FreeFMUstate(self.c, &mut st) };
        assert_eq!(s, OK, "fmi2FreeFMUstate: {:?}", peek_logs(&self.name));
        assert!(st.is_null(), "fmi2FreeFMUstate must set the state to NULL");
    }

    /// The serialized bytes of `st`, asserting fmi2OK.
    pub fn serialize(&self, st: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: valid state and out-pointer.
        let s = unsafe { fmi2SerializedFMUstateSize(self.c, st, &mut n) };
        assert_eq!(
            s,
            OK,
            "fmi2SerializedFMUstateSize: {:?}",
            peek_logs(&self.name)
        );
        let mut buf = vec![0u8; n];
        // SAFETY: buffer of n bytes.
        let s =
            unsafe { fmi2SerializeFMUstate(self.c, st, buf.as_mut_ptr().cast::<fmi2Byte>(), n) };
        assert_eq!(s, OK, "fmi2SerializeFMUstate: {:?}", peek_logs(&self.name));
        buf
    }

    /// `fmi2DeSerializeFMUstate` of `bytes` into a new state (status, state).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = null_mut();
        // SAFETY: buffer of bytes.len() bytes, valid out-pointer.
        let s = unsafe {
            fmi2DeSerializeFMUstate(
                self.c,
                bytes.as_ptr().cast::<fmi2Byte>(),
                bytes.len(),
                &mut st,
            )
        };
        (s, st)
    }

    pub fn set_state(&self, st: fmi2FMUstate) -> fmi2Status {
        // SAFETY: a state of this FMU (or NULL, which the layer rejects).
        unsafe { fmi2SetFMUstate(self.c, st) }
    }

    /// The complete observable state (machine state, clock, values, model state) through
    /// get → serialize → parse; None when `fmi2GetFMUstate` is refused (e.g. in fatal).
    /// Does not log on success.
    pub fn snapshot(&self) -> Option<Snapshot> {
        let mut st: fmi2FMUstate = null_mut();
        // SAFETY: valid out-pointer.
        if unsafe { fmi2GetFMUstate(self.c, &mut st) } != OK {
            return None;
        }
        let bytes = self.serialize(st);
        self.free_state(st);
        let iface = Demo::interface();
        Some(Snapshot::from_bytes(&bytes, &iface.guid, &iface.info).expect("own bytes parse"))
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: our live instance, freed once.
            unsafe { fmi2FreeInstance(self.c) };
            self.c = null_mut();
        }
        take_logs(&self.name);
    }
}

/// Whether any record is at `level` and contains every one of `parts`.
pub fn has(logs: &[Rec], level: log::Level, parts: &[&str]) -> bool {
    logs.iter()
        .any(|r| r.level == level && parts.iter().all(|p| r.message.contains(p)))
}

/// A pointer that may be NULL, as `*const c_char`, for raw calls.
pub fn cptr(s: Option<&CStr>) -> *const c_char {
    s.map_or(null(), CStr::as_ptr)
}

/// A NULL component environment, for completeness of raw callback structs.
pub fn null_env() -> *mut c_void {
    null_mut()
}
