//! The FMI 2.0 Co-Simulation call-sequence rules, checked through the exported C ABI.
//!
//! [`STANDARD`] is the table of FMI 2.0.4, section 4.2.4 ("State Machine of Calling Sequence
//! from Master to Slave", the table of which function may be called in which state), written
//! here independently of `fmi2::state_machine::ALLOWED` (and cross-checked against the
//! per-function state masks of two independent exporters built on that table, the Modelica
//! Association's Reference FMUs and the FMU SDK). For every one of the 34 functions and
//! every state the layer can reach (instantiated, initializationMode, stepComplete, stepFailed,
//! terminated, error, fatal), a fresh instance is driven into the state and the function is
//! called:
//! - allowed: it works (no "illegal call sequence" error; the function's own result, and the
//!   state it leads to);
//! - not allowed: `fmi2Error`, an error message naming the function and the state, and the
//!   instance unchanged (machine state, clock, every value and the model state, compared through
//!   a serialized FMU state; in `fatal`, which refuses `fmi2GetFMUstate`, through a probe).
//!
//! Cells where pathfmu deliberately or knowingly differs from the standard are listed in
//! [`EXTENSIONS`] and [`DISAGREEMENTS`]; `table_matches_layer_except_listed` pins that list
//! against the layer's own table, and `disagreements_follow_the_standard` (ignored until the
//! layer is fixed) checks the standard's verdict in the reachable ones.
//!
//! Longer than the usual ~450 lines because it is one table check: the standard's table, the
//! driver into each state, the call of each of the 34 functions and its expected effect are
//! read together, cell by cell.

mod common;

use common::*;
use fmi2::fmu_state::Snapshot;
use fmi2::state_machine::{ALLOWED, MachineState};
use std::ffi::CString;
use std::ptr::{null, null_mut};

/// The states of the table, in column order.
const STATES: [&str; 9] = [
    "instantiated",
    "initializationMode",
    "stepComplete",
    "stepInProgress",
    "stepFailed",
    "stepCanceled",
    "terminated",
    "error",
    "fatal",
];

const Y: bool = true;
const N: bool = false;

/// FMI 2.0.4 section 4.2.4, Co-Simulation: may the function be called in the state?
/// `fmi2Instantiate` is only callable in the "start" state, i.e. never on an existing instance.
#[rustfmt::skip]
const STANDARD: [(&str, [bool; 9]); 34] = [
    //                                 inst  init  done  prog  fail  canc  term  err   fatal
    ("fmi2GetTypesPlatform",          [Y,    Y,    Y,    Y,    Y,    Y,    Y,    Y,    Y]),
    ("fmi2GetVersion",                [Y,    Y,    Y,    Y,    Y,    Y,    Y,    Y,    Y]),
    ("fmi2SetDebugLogging",           [Y,    Y,    Y,    Y,    Y,    Y,    Y,    Y,    N]),
    ("fmi2Instantiate",               [N,    N,    N,    N,    N,    N,    N,    N,    N]),
    ("fmi2FreeInstance",              [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SetupExperiment",           [Y,    N,    N,    N,    N,    N,    N,    N,    N]),
    ("fmi2EnterInitializationMode",   [Y,    N,    N,    N,    N,    N,    N,    N,    N]),
    ("fmi2ExitInitializationMode",    [N,    Y,    N,    N,    N,    N,    N,    N,    N]),
    ("fmi2Terminate",                 [N,    N,    Y,    N,    Y,    N,    N,    N,    N]),
    ("fmi2Reset",                     [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2GetReal",                   [N,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2GetInteger",                [N,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2GetBoolean",                [N,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2GetString",                 [N,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SetReal",                   [Y,    Y,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2SetInteger",                [Y,    Y,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2SetBoolean",                [Y,    Y,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2SetString",                 [Y,    Y,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2GetFMUstate",               [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SetFMUstate",               [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2FreeFMUstate",              [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SerializedFMUstateSize",    [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SerializeFMUstate",         [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2DeSerializeFMUstate",       [Y,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2GetDirectionalDerivative",  [N,    Y,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2SetRealInputDerivatives",   [Y,    Y,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2GetRealOutputDerivatives",  [N,    N,    Y,    N,    Y,    Y,    Y,    Y,    N]),
    ("fmi2DoStep",                    [N,    N,    Y,    N,    N,    N,    N,    N,    N]),
    ("fmi2CancelStep",                [N,    N,    N,    Y,    N,    N,    N,    N,    N]),
    ("fmi2GetStatus",                 [N,    N,    Y,    Y,    Y,    N,    Y,    N,    N]),
    ("fmi2GetRealStatus",             [N,    N,    Y,    Y,    Y,    N,    Y,    N,    N]),
    ("fmi2GetIntegerStatus",          [N,    N,    Y,    Y,    Y,    N,    Y,    N,    N]),
    ("fmi2GetBooleanStatus",          [N,    N,    Y,    Y,    Y,    N,    Y,    N,    N]),
    ("fmi2GetStringStatus",           [N,    N,    Y,    Y,    Y,    N,    Y,    N,    N]),
];

/// Deliberate extensions of pathfmu beyond the standard (function, state): the layer accepts
/// the call although the table says no.
const EXTENSIONS: &[(&str, &str, &str)] = &[(
    "fmi2FreeInstance",
    "fatal",
    "a host must always be able to release an instance that failed (documented in state_machine.rs)",
)];

/// Cells where `ALLOWED` differs from the standard and that are not deliberate: reported to
/// the owner of `fmi2/src/state_machine.rs`. The ABI tests skip them (reachable ones are
/// checked by the ignored `disagreements_follow_the_standard`).
const DISAGREEMENTS: &[(&str, &str)] = &[];

fn standard(function: &str, state: &str) -> bool {
    let col = STATES
        .iter()
        .position(|s| *s == state)
        .expect("state in table");
    STANDARD
        .iter()
        .find(|(f, _)| *f == function)
        .expect("function in table")
        .1[col]
}

fn listed(function: &str, state: &str) -> bool {
    DISAGREEMENTS.contains(&(function, state))
        || EXTENSIONS
            .iter()
            .any(|(f, s, _)| *f == function && *s == state)
}

#[test]
fn table_covers_34_distinct_functions() {
    for (i, (f, _)) in STANDARD.iter().enumerate() {
        assert!(STANDARD[i + 1..].iter().all(|(g, _)| g != f), "{f} twice");
    }
    let layer: Vec<String> = ALLOWED.iter().map(|(f, _)| f.c_name()).collect();
    for (f, _) in STANDARD {
        assert!(
            layer.iter().any(|g| g == f),
            "{f} missing from the layer's table"
        );
    }
    assert_eq!(layer.len(), 34);
}

/// Pins every difference between the layer's table and the standard's to the listed cells:
/// fails when a new difference appears, and when a listed one is fixed (then remove it from
/// the list and from the `#[ignore]` below).
#[test]
fn table_matches_layer_except_listed() {
    let mut unexpected = Vec::new();
    let mut fixed = Vec::new();
    for (f, mask) in ALLOWED {
        let name = f.c_name();
        for state in MachineState::ALL {
            let layer = mask & state as u32 != 0;
            assert_eq!(layer, f.allowed_in(state));
            let std = standard(&name, state.name());
            let is_listed = listed(&name, state.name());
            if layer != std && !is_listed {
                unexpected.push(format!(
                    "{name} in {}: standard {std}, layer {layer}",
                    state.name()
                ));
            }
            if layer == std && is_listed {
                fixed.push(format!("{name} in {}", state.name()));
            }
        }
    }
    assert!(
        unexpected.is_empty(),
        "differences from FMI 2.0.4 4.2.4 not listed:\n{}",
        unexpected.join("\n")
    );
    assert!(
        fixed.is_empty(),
        "listed differences that no longer exist (update the lists):\n{}",
        fixed.join("\n")
    );
}

// ---------------------------------------------------------------------------------------------
// Driving an instance into a state
// ---------------------------------------------------------------------------------------------

/// The reachable states.
const REACHABLE: [&str; 7] = [
    "instantiated",
    "initializationMode",
    "stepComplete",
    "stepFailed",
    "terminated",
    "error",
    "fatal",
];

/// Communication time of the instances driven into stepComplete and beyond.
const T1: f64 = 0.1;

/// A fresh instance in `state` (with logs cleared). stepComplete, stepFailed and terminated
/// come after one successful step of 0.1 with u = 0.5, so the state is not all start values.
fn drive(state: &str) -> Fmu {
    let f = Fmu::new(&format!("seq-{state}"));
    let ok = |s: fmi2Status, what: &str| {
        assert_eq!(
            s,
            OK,
            "{what} while driving to {state}: {:?}",
            peek_logs(f.name())
        )
    };
    match state {
        "instantiated" => {}
        "initializationMode" => {
            ok(f.setup(0.0, None), "setup");
            ok(f.enter_init(), "enter");
        }
        "stepComplete" | "stepFailed" | "terminated" => {
            f.init();
            ok(f.set_real(U, 0.5), "set u");
            ok(f.step(0.0, T1), "step");
            match state {
                "stepFailed" => {
                    ok(f.set_real(U, 1e8), "set u");
                    assert_eq!(
                        f.step(T1, 0.1),
                        DISCARD,
                        "the demo discards when |x| would exceed 1e6"
                    );
                }
                "terminated" => ok(f.terminate(), "terminate"),
                _ => {}
            }
        }
        "error" => {
            ok(f.set_string(LABEL, ""), "set label");
            ok(f.setup(0.0, None), "setup");
            ok(f.enter_init(), "enter");
            assert_eq!(
                f.exit_init(),
                ERROR,
                "the demo fails exit of initialization on an empty label"
            );
        }
        "fatal" => {
            ok(f.set_real(PANIC_AT, 0.0), "set panic_at");
            f.init();
            assert_eq!(f.step(0.0, T1), FATAL, "the demo panics in doStep");
        }
        _ => unreachable!("{state}"),
    }
    f.clear_logs();
    f
}

/// What can be observed of an instance without changing it.
#[derive(Debug, Clone, PartialEq)]
enum Observed {
    /// Everything, through a serialized FMU state.
    State(Snapshot),
    /// fmi2GetFMUstate was refused; a probe `fmi2GetReal` was refused naming state `fatal`.
    Fatal,
    /// Neither (a failure of the test expectation).
    Unknown(String),
}

fn observe(f: &Fmu) -> Observed {
    if let Some(s) = f.snapshot() {
        return Observed::State(s);
    }
    f.clear_logs();
    let (s, _) = f.get_reals(&[X]);
    let logs = f.logs();
    if s == ERROR && has(&logs, log::Level::Error, &["fmi2GetReal", "state fatal"]) {
        Observed::Fatal
    } else {
        Observed::Unknown(format!("{} {logs:?}", status_name(s)))
    }
}

fn machine(o: &Observed) -> Option<&'static str> {
    match o {
        Observed::State(s) => Some(s.machine.name()),
        Observed::Fatal => Some("fatal"),
        Observed::Unknown(_) => None,
    }
}

/// What an allowed call must do to the instance.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Effect {
    /// Nothing observable changes.
    None,
    /// Only values change; the machine state stays.
    Values,
    /// The machine state becomes this one.
    To(&'static str),
    /// The instance is gone.
    Freed,
}

/// The result of one call: its status (None for functions without one) and any problem found
/// with its own outputs.
struct Called {
    status: Option<fmi2Status>,
    problem: Option<String>,
}

fn called(status: fmi2Status) -> Called {
    Called {
        status: Some(status),
        problem: None,
    }
}

/// A state of the same FMU from another instance (in stepComplete), for calls that need one.
struct Donor {
    fmu: Fmu,
    state: fmi2FMUstate,
    bytes: Vec<u8>,
}

impl Donor {
    fn new() -> Donor {
        let fmu = drive("stepComplete");
        let state = fmu.get_state();
        let bytes = fmu.serialize(state);
        Donor { fmu, state, bytes }
    }
}

impl Drop for Donor {
    fn drop(&mut self) {
        if !self.state.is_null() {
            self.fmu.free_state(self.state);
        }
    }
}

/// A state owned by `f` (FMU states belong to the instance that created them) holding the
/// donor's content, made by deserializing the donor's bytes into `f`; None where `f` cannot.
fn own_state(f: &Fmu, donor: &Donor) -> Option<fmi2FMUstate> {
    let mut st: fmi2FMUstate = null_mut();
    // SAFETY: valid buffer and out-pointer.
    let s = unsafe {
        fmi2DeSerializeFMUstate(
            f.c(),
            donor.bytes.as_ptr().cast(),
            donor.bytes.len(),
            &mut st,
        )
    };
    (s == OK && !st.is_null()).then_some(st)
}

/// Calls `function` on `f` (in `state`) with arguments valid for it wherever the standard
/// allows it; returns the status and what an allowed call must do.
fn call(function: &str, f: &Fmu, state: &str, donor: &mut Donor) -> (Called, Effect) {
    let c = f.c();
    let allowed = standard(function, state);
    let pre_init = matches!(state, "instantiated" | "initializationMode");
    let now = if matches!(state, "stepComplete" | "stepFailed" | "terminated") {
        T1
    } else {
        0.0
    };
    // SAFETY (all calls below): valid pointers to live local buffers, NULL only where the
    // count is 0, states of this FMU.
    unsafe {
        match function {
            "fmi2GetTypesPlatform" | "fmi2GetVersion" => {
                let (p, want) = if function == "fmi2GetTypesPlatform" {
                    (fmi2GetTypesPlatform(), "default")
                } else {
                    (fmi2GetVersion(), "2.0")
                };
                let got = std::ffi::CStr::from_ptr(p).to_str().unwrap_or("?");
                let problem = (got != want).then(|| format!("returned '{got}', expected '{want}'"));
                (
                    Called {
                        status: None,
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2SetDebugLogging" => (called(fmi2SetDebugLogging(c, 1, 0, null())), Effect::None),
            "fmi2Instantiate" => {
                // Creates an independent instance; the existing one must not notice.
                let other = Fmu::new("seq-other");
                other.init();
                let problem = (other.step(0.0, 0.1) != OK)
                    .then(|| "the new instance does not work".to_string());
                (
                    Called {
                        status: None,
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2FreeInstance" => {
                fmi2FreeInstance(c);
                (
                    Called {
                        status: None,
                        problem: None,
                    },
                    Effect::Freed,
                )
            }
            "fmi2SetupExperiment" => (
                called(fmi2SetupExperiment(c, 1, 1e-6, 0.0, 0, 0.0)),
                Effect::None,
            ),
            "fmi2EnterInitializationMode" => (
                called(fmi2EnterInitializationMode(c)),
                Effect::To("initializationMode"),
            ),
            "fmi2ExitInitializationMode" => (
                called(fmi2ExitInitializationMode(c)),
                Effect::To("stepComplete"),
            ),
            "fmi2Terminate" => (called(fmi2Terminate(c)), Effect::To("terminated")),
            "fmi2Reset" => (called(fmi2Reset(c)), Effect::To("instantiated")),
            "fmi2GetReal" => {
                let mut v = [f64::NAN];
                let s = fmi2GetReal(c, &X, 1, v.as_mut_ptr());
                let problem = (s == OK && !v[0].is_finite()).then(|| format!("x = {}", v[0]));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetInteger" => {
                let mut v = [0];
                let s = fmi2GetInteger(c, &MODE, 1, v.as_mut_ptr());
                let problem = (s == OK && v[0] != 1).then(|| format!("mode = {}", v[0]));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetBoolean" => {
                let mut v = [7];
                let s = fmi2GetBoolean(c, &FLAG, 1, v.as_mut_ptr());
                let problem = (s == OK && v[0] != 0).then(|| format!("flag = {}", v[0]));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetString" => {
                let mut v = [null()];
                let s = fmi2GetString(c, &LABEL, 1, v.as_mut_ptr());
                let problem = (s == OK && v[0].is_null()).then(|| "NULL string".to_string());
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2SetReal" => (called(fmi2SetReal(c, &U, 1, &0.25)), Effect::Values),
            // Fixed parameters are settable only before initialization; in stepComplete,
            // nvr = 0 isolates the sequence check (the causality rules are in values.rs).
            "fmi2SetInteger" if pre_init || !allowed => {
                (called(fmi2SetInteger(c, &MODE, 1, &2)), Effect::Values)
            }
            "fmi2SetBoolean" if pre_init || !allowed => {
                (called(fmi2SetBoolean(c, &FLAG, 1, &1)), Effect::Values)
            }
            "fmi2SetString" if pre_init || !allowed => {
                let s = CString::new("abc").expect("no NUL");
                (
                    called(fmi2SetString(c, &LABEL, 1, &s.as_ptr())),
                    Effect::Values,
                )
            }
            "fmi2SetInteger" => (called(fmi2SetInteger(c, null(), 0, null())), Effect::None),
            "fmi2SetBoolean" => (called(fmi2SetBoolean(c, null(), 0, null())), Effect::None),
            "fmi2SetString" => (called(fmi2SetString(c, null(), 0, null())), Effect::None),
            "fmi2GetFMUstate" => {
                let mut st: fmi2FMUstate = null_mut();
                let s = fmi2GetFMUstate(c, &mut st);
                let problem = match (s == OK, st.is_null()) {
                    (true, true) => Some("fmi2OK but no state".to_string()),
                    (false, false) => {
                        Some("a state was created although the call failed".to_string())
                    }
                    _ => None,
                };
                if !st.is_null() {
                    f.free_state(st);
                }
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2SetFMUstate" => {
                if allowed {
                    // Its own current state: nothing may change.
                    let st = f.get_state();
                    let s = fmi2SetFMUstate(c, st);
                    f.free_state(st);
                    (called(s), Effect::None)
                } else {
                    (called(fmi2SetFMUstate(c, donor.state)), Effect::None)
                }
            }
            "fmi2FreeFMUstate" => {
                let mut st = if allowed {
                    own_state(f, donor).unwrap_or(donor.state)
                } else {
                    donor.state
                };
                let was_donor = st == donor.state;
                let s = fmi2FreeFMUstate(c, &mut st);
                if was_donor {
                    donor.state = st;
                }
                let problem = match (s == OK, st.is_null()) {
                    (true, false) => {
                        Some("fmi2OK but the state pointer was not set to NULL".to_string())
                    }
                    (false, true) => {
                        Some("the state was freed although the call failed".to_string())
                    }
                    _ => None,
                };
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2SerializedFMUstateSize" => {
                let mut n = 0usize;
                let st = if allowed {
                    own_state(f, donor).unwrap_or(donor.state)
                } else {
                    donor.state
                };
                let s = fmi2SerializedFMUstateSize(c, st, &mut n);
                if st != donor.state {
                    f.free_state(st);
                }
                let problem = (s == OK && n != donor.bytes.len())
                    .then(|| format!("size {n}, expected {}", donor.bytes.len()));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2SerializeFMUstate" => {
                let mut buf = vec![0u8; donor.bytes.len()];
                let st = if allowed {
                    own_state(f, donor).unwrap_or(donor.state)
                } else {
                    donor.state
                };
                let s = fmi2SerializeFMUstate(c, st, buf.as_mut_ptr().cast(), buf.len());
                if st != donor.state {
                    f.free_state(st);
                }
                let problem = (s == OK && buf != donor.bytes)
                    .then(|| "bytes differ from the donor's".to_string());
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2DeSerializeFMUstate" => {
                let mut st: fmi2FMUstate = null_mut();
                let s = fmi2DeSerializeFMUstate(
                    c,
                    donor.bytes.as_ptr().cast(),
                    donor.bytes.len(),
                    &mut st,
                );
                let problem = match (s == OK, st.is_null()) {
                    (true, true) => Some("fmi2OK but no state".to_string()),
                    (false, false) => {
                        Some("a state was created although the call failed".to_string())
                    }
                    _ => None,
                };
                if !st.is_null() {
                    f.free_state(st);
                }
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetDirectionalDerivative" => {
                let mut dv = [0.0];
                (
                    called(fmi2GetDirectionalDerivative(
                        c,
                        &X,
                        1,
                        &U,
                        1,
                        &1.0,
                        dv.as_mut_ptr(),
                    )),
                    Effect::None,
                )
            }
            "fmi2SetRealInputDerivatives" => (
                called(fmi2SetRealInputDerivatives(c, &U, 1, &1, &0.0)),
                Effect::None,
            ),
            "fmi2GetRealOutputDerivatives" => {
                let mut v = [0.0];
                (
                    called(fmi2GetRealOutputDerivatives(c, &X, 1, &1, v.as_mut_ptr())),
                    Effect::None,
                )
            }
            "fmi2DoStep" => (
                called(fmi2DoStep(c, now, 0.1, 1)),
                Effect::To("stepComplete"),
            ),
            "fmi2CancelStep" => (called(fmi2CancelStep(c)), Effect::None),
            "fmi2GetStatus" => {
                let mut v: fmi2Status = 99;
                (
                    called(fmi2GetStatus(c, fmi2StatusKind_fmi2DoStepStatus, &mut v)),
                    Effect::None,
                )
            }
            "fmi2GetRealStatus" => {
                let mut v = f64::NAN;
                let s = fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut v);
                let problem = (s == OK && v != now)
                    .then(|| format!("last successful time {v}, expected {now}"));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetIntegerStatus" => {
                let mut v = 0;
                (
                    called(fmi2GetIntegerStatus(
                        c,
                        fmi2StatusKind_fmi2DoStepStatus,
                        &mut v,
                    )),
                    Effect::None,
                )
            }
            "fmi2GetBooleanStatus" => {
                let mut v = 7;
                let s = fmi2GetBooleanStatus(c, fmi2StatusKind_fmi2Terminated, &mut v);
                let problem = (s == OK && v != 0)
                    .then(|| format!("fmi2Terminated = {v}, the demo never asks to terminate"));
                (
                    Called {
                        status: Some(s),
                        problem,
                    },
                    Effect::None,
                )
            }
            "fmi2GetStringStatus" => {
                let mut v = null();
                (
                    called(fmi2GetStringStatus(
                        c,
                        fmi2StatusKind_fmi2DoStepStatus,
                        &mut v,
                    )),
                    Effect::None,
                )
            }
            _ => unreachable!("{function}"),
        }
    }
}

/// The status an allowed call returns with the arguments of [`call`], and a message it must
/// log (unsupported functions and unavailable status kinds).
fn expected_when_allowed(function: &str) -> (fmi2Status, Option<(log::Level, &'static str)>) {
    match function {
        "fmi2GetDirectionalDerivative"
        | "fmi2SetRealInputDerivatives"
        | "fmi2GetRealOutputDerivatives" => (ERROR, Some((log::Level::Error, "not supported"))),
        // Synchronous doStep: only fmi2LastSuccessfulTime (Real) and fmi2Terminated (Boolean)
        // have answers; the other kinds are fmi2Discard (FMI 2.0.4 section 4.2.3).
        "fmi2GetStatus" | "fmi2GetIntegerStatus" | "fmi2GetStringStatus" => {
            (DISCARD, Some((log::Level::Trace, "not available")))
        }
        _ => (OK, None),
    }
}

/// Checks one cell; returns a description of every deviation.
fn check_cell(function: &str, state: &str) -> Vec<String> {
    let mut problems = Vec::new();
    let mut donor = Donor::new();
    let mut f = drive(state);
    let before = observe(&f);
    f.clear_logs();
    if machine(&before) != Some(state) {
        return vec![format!(
            "{function} in {state}: could not drive the instance there: {before:?}"
        )];
    }
    let allowed = standard(function, state)
        || EXTENSIONS
            .iter()
            .any(|(g, s, _)| *g == function && *s == state);
    let (out, effect) = call(function, &f, state, &mut donor);
    if effect == Effect::Freed {
        f.mark_freed();
    }
    let logs = f.logs();
    let sequence_error = logs
        .iter()
        .any(|r| r.message.contains("illegal call sequence"));
    let mut problem = |m: String| problems.push(format!("{function} in {state}: {m}"));
    if let Some(p) = &out.problem {
        problem(p.clone());
    }
    if function == "fmi2Instantiate" {
        // The table's row means "not on an existing instance": a C API can only create a
        // new, independent one, which must leave this instance alone.
        let after = observe(&f);
        if after != before {
            problem(format!(
                "creating another instance changed this one: {before:?} -> {after:?}"
            ));
        }
    } else if allowed {
        if sequence_error {
            problem(format!(
                "allowed, but refused as an illegal call sequence: {logs:?}"
            ));
        }
        let (want, msg) = expected_when_allowed(function);
        if let Some(s) = out.status
            && s != want
        {
            problem(format!(
                "allowed: returned {}, expected {}; log {logs:?}",
                status_name(s),
                status_name(want)
            ));
        }
        if let Some((level, text)) = msg
            && !has(&logs, level, &[function, text])
        {
            problem(format!("expected a {level} message '{text}', got {logs:?}"));
        }
        if effect != Effect::Freed {
            let after = observe(&f);
            match effect {
                Effect::None if after != before => {
                    problem(format!("changed the instance: {before:?} -> {after:?}"))
                }
                Effect::Values if machine(&after) != Some(state) => problem(format!(
                    "changed the machine state to {:?}",
                    machine(&after)
                )),
                Effect::To(s) if machine(&after) != Some(s) => {
                    problem(format!("led to {:?}, expected {s}", machine(&after)))
                }
                _ => {}
            }
        }
    } else {
        if out.status != Some(ERROR) {
            problem(format!(
                "not allowed: returned {:?}, expected fmi2Error",
                out.status.map(status_name)
            ));
        }
        if !has(
            &logs,
            log::Level::Error,
            &[
                function,
                "illegal call sequence",
                &format!("in state {state}"),
            ],
        ) {
            problem(format!(
                "not allowed: no error message naming the function and state {state}: {logs:?}"
            ));
        }
        let after = observe(&f);
        if after != before {
            problem(format!(
                "a refused call changed the instance: {before:?} -> {after:?}"
            ));
        }
    }
    problems
}

fn check_state(state: &str) {
    let mut problems = Vec::new();
    for (function, _) in STANDARD {
        if DISAGREEMENTS.contains(&(function, state)) {
            continue; // see `disagreements_follow_the_standard`
        }
        problems.extend(check_cell(function, state));
    }
    assert!(
        problems.is_empty(),
        "{} deviation(s) from FMI 2.0.4 4.2.4:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

#[test]
fn in_instantiated() {
    check_state("instantiated");
}

#[test]
fn in_initialization_mode() {
    check_state("initializationMode");
}

#[test]
fn in_step_complete() {
    check_state("stepComplete");
}

#[test]
fn in_step_failed() {
    check_state("stepFailed");
}

#[test]
fn in_terminated() {
    check_state("terminated");
}

#[test]
fn in_error() {
    check_state("error");
}

#[test]
fn in_fatal() {
    check_state("fatal");
}

/// DISAGREEMENT (reported; src/state_machine.rs is not ours): the standard's verdict in the
/// reachable cells of [`DISAGREEMENTS`]. Fails until `ALLOWED` allows fmi2Get*Status in
/// terminated.
#[test]
fn disagreements_follow_the_standard() {
    let mut problems = Vec::new();
    for (function, state) in DISAGREEMENTS {
        if REACHABLE.contains(state) {
            problems.extend(check_cell(function, state));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// The unreachable states are never entered: a synchronous doStep cannot be in progress or
/// canceled, so fmi2CancelStep is refused in every reachable state.
#[test]
fn step_in_progress_and_canceled_are_never_entered() {
    for state in REACHABLE {
        let f = drive(state);
        assert_eq!(fmi2CancelStep(f.c()), ERROR, "{state}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &["fmi2CancelStep", &format!("in state {state}")]
            ),
            "{state}"
        );
        let o = observe(&f);
        assert!(
            !matches!(machine(&o), Some("stepInProgress" | "stepCanceled")),
            "{state}: {o:?}"
        );
    }
}

/// NULL component: every instance function returns fmi2Error (nothing to log to).
#[test]
fn null_component_is_an_error_everywhere() {
    let c: fmi2Component = null_mut();
    let mut st: fmi2FMUstate = null_mut();
    let mut n = 0usize;
    let mut r = 0.0;
    let mut i = 0;
    let mut s: fmi2Status = 0;
    let mut p = null();
    // SAFETY: NULL component; the layer must not dereference anything.
    unsafe {
        let statuses = [
            fmi2SetDebugLogging(c, 1, 0, null()),
            fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0),
            fmi2EnterInitializationMode(c),
            fmi2ExitInitializationMode(c),
            fmi2Terminate(c),
            fmi2Reset(c),
            fmi2GetReal(c, &X, 1, &mut r),
            fmi2GetInteger(c, &MODE, 1, &mut i),
            fmi2GetBoolean(c, &FLAG, 1, &mut i),
            fmi2GetString(c, &LABEL, 1, &mut p),
            fmi2SetReal(c, &U, 1, &1.0),
            fmi2SetInteger(c, &MODE, 1, &1),
            fmi2SetBoolean(c, &FLAG, 1, &1),
            fmi2SetString(c, &LABEL, 1, &c"a".as_ptr()),
            fmi2GetFMUstate(c, &mut st),
            fmi2SetFMUstate(c, st),
            fmi2FreeFMUstate(c, &mut st),
            fmi2SerializedFMUstateSize(c, st, &mut n),
            fmi2SerializeFMUstate(c, st, null_mut(), 0),
            fmi2DeSerializeFMUstate(c, null(), 0, &mut st),
            fmi2GetDirectionalDerivative(c, null(), 0, null(), 0, null(), null_mut()),
            fmi2SetRealInputDerivatives(c, null(), 0, null(), null()),
            fmi2GetRealOutputDerivatives(c, null(), 0, null(), null_mut()),
            fmi2DoStep(c, 0.0, 0.1, 1),
            fmi2CancelStep(c),
            fmi2GetStatus(c, 0, &mut s),
            fmi2GetRealStatus(c, 2, &mut r),
            fmi2GetIntegerStatus(c, 0, &mut i),
            fmi2GetBooleanStatus(c, 3, &mut i),
            fmi2GetStringStatus(c, 0, &mut p),
        ];
        for (k, st) in statuses.iter().enumerate() {
            assert_eq!(*st, ERROR, "call #{k} with a NULL component");
        }
        assert!(st.is_null(), "no state may be created for a NULL component");
        fmi2FreeInstance(c); // must not crash
    }
}
