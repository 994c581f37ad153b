//! [`Fmu`]: one instance of the FMU linked into the test binary, its creation and life cycle.

use super::logs::{Rec, init, peek_logs, take_logs};
use super::{CALLBACKS, OK, Var, function, functions, unique_name};
use crate::sys::*;
use crate::{ExportedModel, Interface};
use std::ffi::{CStr, CString};
use std::marker::PhantomData;
use std::ptr::{null, null_mut};
use std::sync::Arc;

/// Owner of one instance of `M` (freed on drop, its log records dropped with it). Methods
/// returning an `fmi2Status` leave the assertion to the test; the others assert `fmi2OK` and
/// show the instance's log in the message.
pub struct Fmu<M: ExportedModel> {
    /// The component pointer (NULL once freed).
    c: fmi2Component,
    /// The unique instance name (the log target).
    name: String,
    /// The declaration, for lookups by name and snapshot parsing.
    iface: Arc<Interface>,
    model: PhantomData<fn() -> M>,
}

// SAFETY: an instance may be used from any thread, one thread at a time (the layer keeps no
// global mutable state; tests move an `Fmu` into one thread).
unsafe impl<M: ExportedModel> Send for Fmu<M> {}

impl<M: ExportedModel> Fmu<M> {
    /// A Co-Simulation instance with logging on and no resource location.
    pub fn new(prefix: &str) -> Self {
        Self::with(prefix, true, None)
    }

    /// An instance named `prefix-<n>` with `logging_on` and an optional resource URI; panics
    /// (with the log) if `fmi2Instantiate` returns NULL.
    pub fn with(prefix: &str, logging_on: bool, resources: Option<&str>) -> Self {
        let name = unique_name(prefix);
        let cname = CString::new(name.clone()).expect("name");
        let res = resources.map(|r| CString::new(r).expect("uri"));
        let c = Self::instantiate_raw(
            Some(&cname),
            fmi2Type_fmi2CoSimulation,
            Some(&Self::guid()),
            res.as_deref(),
            &CALLBACKS.0,
            logging_on,
        );
        assert!(
            !c.is_null(),
            "fmi2Instantiate returned NULL: {:?}",
            take_logs(&name)
        );
        Fmu {
            c,
            name,
            iface: M::library_interface(),
            model: PhantomData,
        }
    }

    /// The FMU's GUID as a C string.
    pub fn guid() -> CString {
        CString::new(M::library_interface().guid.clone()).expect("GUID without NUL")
    }

    /// Raw `fmi2Instantiate` with C strings (None = NULL pointer); installs the log capture.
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
            function(functions::<M>().instantiate)(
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

    /// The component pointer, for raw calls.
    pub fn c(&self) -> fmi2Component {
        self.c
    }

    /// The instance name (the target of its log records).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU's interface (declaration, GUID, XML).
    pub fn interface(&self) -> &Interface {
        &self.iface
    }

    /// The value reference of `v` (a name is looked up in the declaration).
    pub fn vr(&self, v: impl Var) -> u32 {
        v.value_reference(&self.iface.info)
    }

    /// Frees the instance now.
    pub fn free(mut self) {
        // SAFETY: our live instance, freed once.
        unsafe { function(functions::<M>().free_instance)(self.c) };
        self.c = null_mut();
    }

    /// Records that a raw `fmi2FreeInstance` has freed the instance (drop then frees nothing).
    pub fn mark_freed(&mut self) {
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

    /// `fmi2SetupExperiment` without tolerance, from `start`, with an optional stop time.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> fmi2Status {
        let (defined, stop) = (i32::from(stop.is_some()), stop.unwrap_or(0.0));
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().setup_experiment)(self.c, 0, 0.0, start, defined, stop) }
    }
    /// `fmi2EnterInitializationMode`
    pub fn enter_init(&self) -> fmi2Status {
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().enter_initialization_mode)(self.c) }
    }
    /// `fmi2ExitInitializationMode`
    pub fn exit_init(&self) -> fmi2Status {
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().exit_initialization_mode)(self.c) }
    }
    /// `fmi2Terminate`
    pub fn terminate(&self) -> fmi2Status {
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().terminate)(self.c) }
    }
    /// `fmi2Reset`
    pub fn reset(&self) -> fmi2Status {
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().reset)(self.c) }
    }
    /// `fmi2DoStep` from `t` by `h` (noSetFMUStatePriorToCurrentPoint true).
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: our live instance.
        unsafe { function(functions::<M>().do_step)(self.c, t, h, 1) }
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

    /// Setup (start 0, no stop time) and enter initialization, asserting fmi2OK; returns the
    /// status of `fmi2ExitInitializationMode` (for tests of failing initializations).
    pub fn try_init(&self) -> fmi2Status {
        assert_eq!(
            self.setup(0.0, None),
            OK,
            "setup: {:?}",
            peek_logs(&self.name)
        );
        assert_eq!(self.enter_init(), OK, "enter: {:?}", peek_logs(&self.name));
        self.exit_init()
    }

    /// Steps `n` times by `h` from `t0` (time `t0 + i·h`, not summed), calling `before(self, t)`
    /// before each step and asserting fmi2OK; returns the time reached.
    pub fn run(&self, t0: f64, h: f64, n: usize, mut before: impl FnMut(&Self, f64)) -> f64 {
        let mut t = t0;
        for i in 0..n {
            before(self, t);
            assert_eq!(
                self.step(t, h),
                OK,
                "step at t = {t}: {:?}",
                peek_logs(&self.name)
            );
            t = t0 + (i + 1) as f64 * h;
        }
        t
    }
}

impl<M: ExportedModel> Drop for Fmu<M> {
    fn drop(&mut self) {
        if !self.c.is_null() {
            // SAFETY: our live instance, freed once.
            unsafe { function(functions::<M>().free_instance)(self.c) };
            self.c = null_mut();
        }
        take_logs(&self.name);
    }
}
