//! The random FMI call-sequence driver shared by the seeded property test
//! (`tests/fuzz_calls.rs`) and the cargo-fuzz target (`fuzz/fuzz_targets/fmi_calls.rs`).
//! See `fuzz_calls.rs` for the properties it checks.
//!
//! Longer than the usual ~450 lines because it is one generator: a match over the 40 kinds of
//! call, each with its argument choices and the property checks of its result.

#![allow(dead_code)]

use crate::common::*;
use fmi2::instance::MAX_STRING_LEN;
use std::ffi::{CString, c_char};
use std::ptr::{null, null_mut};
use std::sync::atomic::{AtomicU64, Ordering::Relaxed};

/// The source of every choice: SplitMix64 from a seed (tiny, good enough to pick arguments),
/// or the bytes of a fuzzer input (8 at a time, zeros once exhausted).
pub struct Rng {
    state: u64,
    input: Option<(Vec<u8>, usize)>,
}

impl Rng {
    /// Choices from a seed.
    pub fn seeded(seed: u64) -> Rng {
        Rng {
            state: seed,
            input: None,
        }
    }

    /// Choices read from fuzzer input bytes.
    pub fn from_bytes(data: &[u8]) -> Rng {
        Rng {
            state: 0,
            input: Some((data.to_vec(), 0)),
        }
    }

    pub fn next(&mut self) -> u64 {
        if let Some((data, at)) = &mut self.input {
            let mut b = [0u8; 8];
            for slot in &mut b {
                if let Some(&x) = data.get(*at) {
                    *slot = x;
                    *at += 1;
                }
            }
            return u64::from_le_bytes(b);
        }
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    fn chance(&mut self, percent: u64) -> bool {
        self.next() % 100 < percent
    }
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

const SPECIAL_REALS: [f64; 22] = [
    f64::NAN,
    -f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MIN_POSITIVE,
    f64::MIN_POSITIVE / 4.0, // subnormal
    -5e-324,                 // smallest subnormal
    1e300,
    -1e300,
    f64::MAX,
    f64::MIN,
    1.0,
    0.5,
    -3.0,
    10.0,
    -10.0,
    10.5,
    100.0,
    101.0,
    1e7,
];

const STATUS_KINDS: [u32; 6] = [0, 1, 2, 3, 4, 99];
const CATEGORIES: [&str; 9] = [
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "logEvents",
    "logDemo",
    "nope",
    "%s%n",
];

fn real(r: &mut Rng) -> f64 {
    if r.chance(60) {
        r.pick(&SPECIAL_REALS)
    } else {
        r.uniform(-20.0, 20.0)
    }
}

fn integer(r: &mut Rng) -> i32 {
    if r.chance(70) {
        r.pick(&[i32::MIN, -1, 0, 1, 2, 3, 4, i32::MAX])
    } else {
        r.next() as i32
    }
}

fn vr(r: &mut Rng) -> u32 {
    if r.chance(85) {
        r.below(9) as u32
    } else {
        r.pick(&[9, 10, 1000, u32::MAX])
    }
}

fn vrs(r: &mut Rng) -> Vec<u32> {
    let n = r.pick(&[0, 1, 1, 1, 2, 3, 5]);
    (0..n).map(|_| vr(r)).collect()
}

/// A C string argument: bytes without NUL (maybe not UTF-8), or None for NULL.
fn string(r: &mut Rng) -> Option<Vec<u8>> {
    match r.below(10) {
        0 => None,
        1 => Some(Vec::new()),
        2 => Some(b"%s%n%x".to_vec()),
        3 => Some(vec![0xff, 0xfe, b'a']),
        4 if r.chance(5) => Some(vec![b'L'; MAX_STRING_LEN + r.below(2)]),
        _ => Some((0..r.below(12)).map(|_| 1 + r.below(255) as u8).collect()),
    }
}

/// Coverage counters over all sequences (to show the run is not vacuous).
pub struct Stats {
    pub instances: AtomicU64,
    pub calls: AtomicU64,
    /// Per status 0..=4, by function group: [doStep, set, get, FMU state, other].
    pub statuses: [[AtomicU64; 5]; 5],
    pub machine: [AtomicU64; 9],
}

#[allow(clippy::declare_interior_mutable_const)]
const ZERO: AtomicU64 = AtomicU64::new(0);
#[allow(clippy::declare_interior_mutable_const)]
const ROW: [AtomicU64; 5] = [ZERO; 5];
pub static STATS: Stats = Stats {
    instances: ZERO,
    calls: ZERO,
    statuses: [ROW; 5],
    machine: [ZERO; 9],
};

fn group(function: &str) -> usize {
    match function {
        "fmi2DoStep" => 0,
        f if f.starts_with("fmi2Set") && !f.contains("FMUstate") && !f.contains("Debug") => 1,
        f if f.starts_with("fmi2Get") && !f.contains("FMUstate") && !f.contains("Status") => 2,
        f if f.contains("FMUstate") => 3,
        _ => 4,
    }
}

/// A sequence-local record of what was called, for the failure report.
pub struct Trace {
    pub seed: u64,
    pub calls: Vec<String>,
}

impl Trace {
    fn fail(&self, what: &str) -> ! {
        let tail: Vec<&String> = self
            .calls
            .iter()
            .rev()
            .take(60)
            .collect::<Vec<_>>()
            .into_iter()
            .rev()
            .collect();
        panic!(
            "fuzz property violated (seed {:#x}, call {}): {what}\nlast calls:\n{}",
            self.seed,
            self.calls.len(),
            tail.iter()
                .map(|s| s.as_str())
                .collect::<Vec<_>>()
                .join("\n")
        );
    }
}

/// Serialized bytes of the instance's current state (None if refused, e.g. in fatal).
fn observe(c: fmi2Component) -> Option<Vec<u8>> {
    let mut st: fmi2FMUstate = null_mut();
    // SAFETY: valid pointers; the state is freed before returning.
    unsafe {
        if fmi2GetFMUstate(c, &mut st) != OK {
            return None;
        }
        let mut n = 0usize;
        assert_eq!(fmi2SerializedFMUstateSize(c, st, &mut n), OK);
        let mut buf = vec![0u8; n];
        assert_eq!(fmi2SerializeFMUstate(c, st, buf.as_mut_ptr().cast(), n), OK);
        assert_eq!(fmi2FreeFMUstate(c, &mut st), OK);
        Some(buf)
    }
}

/// Which functions leave the instance unchanged when they return fmi2Error.
fn error_changes_nothing(function: &str) -> bool {
    function != "fmi2ExitInitializationMode"
}

struct Seq {
    rng: Rng,
    c: fmi2Component,
    /// Live FMU states of this FMU.
    states: Vec<fmi2FMUstate>,
    /// Bytes returned by fmi2SerializeFMUstate.
    blobs: Vec<Vec<u8>>,
    fatal: bool,
    trace: Trace,
}

impl Seq {
    fn check_status(&self, function: &str, s: fmi2Status) {
        if s > FATAL {
            self.trace
                .fail(&format!("{function} returned {s} ({})", status_name(s)));
        }
        if self.fatal && s != ERROR {
            self.trace.fail(&format!(
                "{function} returned {} after fmi2Fatal",
                status_name(s)
            ));
        }
    }

    /// One random call; returns false when the instance was freed.
    fn step(&mut self) -> bool {
        let c = self.c;
        let mut before = observe(c);
        let function_index = self.rng.below(40);
        // SAFETY: every pointer below is NULL or points to a live local buffer of the stated
        // length; FMU states are live states of this FMU.
        let (function, status): (&str, Option<fmi2Status>) = unsafe {
            match function_index {
                0 => {
                    let on = self.rng.pick(&[0, 1, 2]);
                    let names: Vec<CString> = (0..self.rng.below(3))
                        .map(|_| CString::new(self.rng.pick(&CATEGORIES)).unwrap())
                        .collect();
                    let mut ptrs: Vec<fmi2String> = names.iter().map(|n| n.as_ptr()).collect();
                    if !ptrs.is_empty() && self.rng.chance(15) {
                        let i = self.rng.below(ptrs.len());
                        ptrs[i] = null();
                    }
                    let (p, n) = match self.rng.below(10) {
                        0 => (null(), 0),
                        1 => (null(), 1 + self.rng.below(3)),
                        _ => (
                            if ptrs.is_empty() {
                                null()
                            } else {
                                ptrs.as_ptr()
                            },
                            ptrs.len(),
                        ),
                    };
                    self.trace
                        .calls
                        .push(format!("fmi2SetDebugLogging({on}, {n}, {:?})", names));
                    (
                        "fmi2SetDebugLogging",
                        Some(fmi2SetDebugLogging(c, on, n, p)),
                    )
                }
                1 => {
                    let (td, tol, start, sd, stop) = (
                        self.rng.pick(&[0, 1]),
                        real(&mut self.rng),
                        if self.rng.chance(70) {
                            0.0
                        } else {
                            real(&mut self.rng)
                        },
                        self.rng.pick(&[0, 1]),
                        if self.rng.chance(50) {
                            1.0
                        } else {
                            real(&mut self.rng)
                        },
                    );
                    self.trace.calls.push(format!(
                        "fmi2SetupExperiment({td}, {tol}, {start}, {sd}, {stop})"
                    ));
                    (
                        "fmi2SetupExperiment",
                        Some(fmi2SetupExperiment(c, td, tol, start, sd, stop)),
                    )
                }
                2 | 3 => {
                    self.trace.calls.push("fmi2EnterInitializationMode".into());
                    (
                        "fmi2EnterInitializationMode",
                        Some(fmi2EnterInitializationMode(c)),
                    )
                }
                4 | 5 => {
                    self.trace.calls.push("fmi2ExitInitializationMode".into());
                    (
                        "fmi2ExitInitializationMode",
                        Some(fmi2ExitInitializationMode(c)),
                    )
                }
                6 => {
                    self.trace.calls.push("fmi2Terminate".into());
                    ("fmi2Terminate", Some(fmi2Terminate(c)))
                }
                7 => {
                    self.trace.calls.push("fmi2Reset".into());
                    ("fmi2Reset", Some(fmi2Reset(c)))
                }
                8..=11 => {
                    let v = vrs(&mut self.rng);
                    let null_vr = self.rng.chance(5);
                    let null_out = self.rng.chance(5);
                    let n = v.len();
                    let pv = if null_vr { null() } else { v.as_ptr() };
                    let (name, s) = match function_index {
                        8 => {
                            let mut out = vec![0.0; n];
                            let po = if null_out {
                                null_mut()
                            } else {
                                out.as_mut_ptr()
                            };
                            let s = fmi2GetReal(c, pv, n, po);
                            if s == OK && out.iter().any(|x| !x.is_finite()) {
                                self.trace
                                    .calls
                                    .push(format!("fmi2GetReal({v:?}) = {out:?}"));
                                self.trace
                                    .fail("fmi2GetReal returned fmi2OK with a non-finite value");
                            }
                            ("fmi2GetReal", s)
                        }
                        9 => {
                            let mut out = vec![0; n];
                            let po = if null_out {
                                null_mut()
                            } else {
                                out.as_mut_ptr()
                            };
                            ("fmi2GetInteger", fmi2GetInteger(c, pv, n, po))
                        }
                        10 => {
                            let mut out = vec![0; n];
                            let po = if null_out {
                                null_mut()
                            } else {
                                out.as_mut_ptr()
                            };
                            ("fmi2GetBoolean", fmi2GetBoolean(c, pv, n, po))
                        }
                        _ => {
                            let mut out = vec![null(); n];
                            let po = if null_out {
                                null_mut()
                            } else {
                                out.as_mut_ptr()
                            };
                            let s = fmi2GetString(c, pv, n, po);
                            if s == OK && !null_out && n > 0 && out.iter().any(|p| p.is_null()) {
                                self.trace
                                    .fail("fmi2GetString returned fmi2OK with a NULL string");
                            }
                            ("fmi2GetString", s)
                        }
                    };
                    self.trace.calls.push(format!(
                        "{name}({v:?}, null vr {null_vr}, null out {null_out})"
                    ));
                    (name, Some(s))
                }
                12..=17 => {
                    let v = vrs(&mut self.rng);
                    let n = v.len();
                    let null_vr = self.rng.chance(5);
                    let null_val = self.rng.chance(5);
                    let pv = if null_vr { null() } else { v.as_ptr() };
                    let kind = match function_index {
                        12..=14 => 0,
                        15 => 1,
                        16 => 2,
                        _ => 3,
                    };
                    let (name, s, desc) = match kind {
                        0 => {
                            let xs: Vec<f64> = (0..n).map(|_| real(&mut self.rng)).collect();
                            let p = if null_val { null() } else { xs.as_ptr() };
                            ("fmi2SetReal", fmi2SetReal(c, pv, n, p), format!("{xs:?}"))
                        }
                        1 => {
                            let xs: Vec<i32> = (0..n).map(|_| integer(&mut self.rng)).collect();
                            let p = if null_val { null() } else { xs.as_ptr() };
                            (
                                "fmi2SetInteger",
                                fmi2SetInteger(c, pv, n, p),
                                format!("{xs:?}"),
                            )
                        }
                        2 => {
                            let xs: Vec<i32> = (0..n)
                                .map(|_| self.rng.pick(&[0, 1, 2, -1, i32::MIN]))
                                .collect();
                            let p = if null_val { null() } else { xs.as_ptr() };
                            (
                                "fmi2SetBoolean",
                                fmi2SetBoolean(c, pv, n, p),
                                format!("{xs:?}"),
                            )
                        }
                        _ => {
                            let owned: Vec<Option<CString>> = (0..n)
                                .map(|_| string(&mut self.rng).map(|b| CString::new(b).unwrap()))
                                .collect();
                            let ptrs: Vec<*const c_char> = owned
                                .iter()
                                .map(|o| o.as_ref().map_or(null(), |s| s.as_ptr()))
                                .collect();
                            let p = if null_val { null() } else { ptrs.as_ptr() };
                            let lens: Vec<Option<usize>> = owned
                                .iter()
                                .map(|o| o.as_ref().map(|s| s.as_bytes().len()))
                                .collect();
                            (
                                "fmi2SetString",
                                fmi2SetString(c, pv, n, p),
                                format!("lengths {lens:?}"),
                            )
                        }
                    };
                    self.trace.calls.push(format!(
                        "{name}({v:?}, {desc}, null vr {null_vr}, null values {null_val})"
                    ));
                    (name, Some(s))
                }
                18..=22 => {
                    // fmi2DoStep, usually at the FMU's time.
                    let mut now = 0.0;
                    let qs = fmi2GetRealStatus(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut now);
                    self.check_status("fmi2GetRealStatus", qs);
                    if self.rng.chance(10) {
                        // A large input, so that the demo discards the step (|x| > 1e6).
                        self.trace.calls.push("fmi2SetReal(u = 1e7)".into());
                        let s = fmi2SetReal(c, &U, 1, &1e7);
                        self.check_status("fmi2SetReal", s);
                        before = observe(c);
                    }
                    let t = match self.rng.below(10) {
                        0 => real(&mut self.rng),
                        1 => now + 1e-12,
                        _ => now,
                    };
                    let h = if self.rng.chance(70) {
                        self.rng.pick(&[0.1, 0.01, 1e-3, 0.25])
                    } else {
                        self.rng.pick(&[
                            0.0,
                            -0.0,
                            -1.0,
                            f64::NAN,
                            f64::INFINITY,
                            1e-300,
                            5e-324,
                            1e300,
                        ])
                    };
                    self.trace.calls.push(format!("fmi2DoStep({t}, {h})"));
                    (
                        "fmi2DoStep",
                        Some(fmi2DoStep(c, t, h, self.rng.pick(&[0, 1]))),
                    )
                }
                23 | 24 => {
                    // fmi2GetFMUstate into a new slot, an existing state, or a NULL pointer.
                    let name = "fmi2GetFMUstate";
                    match self.rng.below(10) {
                        0 => {
                            self.trace.calls.push("fmi2GetFMUstate(NULL)".into());
                            (name, Some(fmi2GetFMUstate(c, null_mut())))
                        }
                        1..=3 if !self.states.is_empty() => {
                            let i = self.rng.below(self.states.len());
                            let old = self.states[i];
                            self.trace
                                .calls
                                .push(format!("fmi2GetFMUstate(&states[{i}])"));
                            let s = fmi2GetFMUstate(c, &mut self.states[i]);
                            if self.states[i] != old {
                                self.trace
                                    .fail("fmi2GetFMUstate replaced an existing state pointer");
                            }
                            (name, Some(s))
                        }
                        _ => {
                            let mut st: fmi2FMUstate = null_mut();
                            self.trace.calls.push("fmi2GetFMUstate(&NULL)".into());
                            let s = fmi2GetFMUstate(c, &mut st);
                            if (s == OK) == st.is_null() {
                                self.trace
                                    .fail("fmi2GetFMUstate: status and state disagree");
                            }
                            if !st.is_null() {
                                self.states.push(st);
                            }
                            (name, Some(s))
                        }
                    }
                }
                25 => {
                    let name = "fmi2SetFMUstate";
                    if self.states.is_empty() || self.rng.chance(10) {
                        self.trace.calls.push("fmi2SetFMUstate(NULL)".into());
                        (name, Some(fmi2SetFMUstate(c, null_mut())))
                    } else {
                        let i = self.rng.below(self.states.len());
                        let st = self.states[i];
                        self.trace
                            .calls
                            .push(format!("fmi2SetFMUstate(states[{i}])"));
                        let s = fmi2SetFMUstate(c, st);
                        if s == OK {
                            let mut n = 0usize;
                            let expected = if fmi2SerializedFMUstateSize(c, st, &mut n) == OK {
                                let mut buf = vec![0u8; n];
                                (fmi2SerializeFMUstate(c, st, buf.as_mut_ptr().cast(), n) == OK)
                                    .then_some(buf)
                            } else {
                                None
                            };
                            let now = observe(c);
                            if expected.is_none() || now != expected {
                                self.trace.fail("after fmi2SetFMUstate(s) the instance does not serialize to the bytes of s");
                            }
                        }
                        (name, Some(s))
                    }
                }
                26 => {
                    let name = "fmi2FreeFMUstate";
                    match self.rng.below(10) {
                        0 => {
                            self.trace.calls.push("fmi2FreeFMUstate(NULL)".into());
                            (name, Some(fmi2FreeFMUstate(c, null_mut())))
                        }
                        1 => {
                            let mut st: fmi2FMUstate = null_mut();
                            self.trace.calls.push("fmi2FreeFMUstate(&NULL)".into());
                            (name, Some(fmi2FreeFMUstate(c, &mut st)))
                        }
                        _ if !self.states.is_empty() => {
                            let i = self.rng.below(self.states.len());
                            self.trace
                                .calls
                                .push(format!("fmi2FreeFMUstate(&states[{i}])"));
                            let s = fmi2FreeFMUstate(c, &mut self.states[i]);
                            if (s == OK) != self.states[i].is_null() {
                                self.trace
                                    .fail("fmi2FreeFMUstate: status and NULLing disagree");
                            }
                            if self.states[i].is_null() {
                                self.states.swap_remove(i);
                            }
                            (name, Some(s))
                        }
                        _ => {
                            self.trace
                                .calls
                                .push("fmi2FreeFMUstate(NULL) (no states)".into());
                            (name, Some(fmi2FreeFMUstate(c, null_mut())))
                        }
                    }
                }
                27 | 28 => {
                    // Size and serialize a state (or NULL), into a right-sized or short buffer.
                    let st = if self.states.is_empty() || self.rng.chance(10) {
                        null_mut()
                    } else {
                        self.states[self.rng.below(self.states.len())]
                    };
                    let mut n = 0usize;
                    let size_ptr: *mut usize = if self.rng.chance(5) {
                        null_mut()
                    } else {
                        &mut n
                    };
                    self.trace
                        .calls
                        .push(format!("fmi2SerializedFMUstateSize({st:?})"));
                    let s = fmi2SerializedFMUstateSize(c, st, size_ptr);
                    self.check_status("fmi2SerializedFMUstateSize", s);
                    if s == OK && size_ptr.is_null() {
                        self.trace
                            .fail("fmi2SerializedFMUstateSize: fmi2OK with a NULL size pointer");
                    }
                    let short = self.rng.chance(10) && n > 0;
                    let len = if short { self.rng.below(n) } else { n };
                    let mut buf = vec![0u8; len];
                    let p: *mut fmi2Byte = if self.rng.chance(5) {
                        null_mut()
                    } else {
                        buf.as_mut_ptr().cast()
                    };
                    self.trace.calls.push(format!(
                        "fmi2SerializeFMUstate({st:?}, {len} bytes, NULL {})",
                        p.is_null()
                    ));
                    let s = fmi2SerializeFMUstate(c, st, p, len);
                    if s == OK {
                        if short && len < n {
                            self.trace
                                .fail("fmi2SerializeFMUstate: fmi2OK into a short buffer");
                        }
                        // Property 5: our own bytes deserialize.
                        let mut back: fmi2FMUstate = null_mut();
                        let d =
                            fmi2DeSerializeFMUstate(c, buf.as_ptr().cast(), buf.len(), &mut back);
                        if d != OK && !self.fatal {
                            self.trace.fail("bytes from fmi2SerializeFMUstate are rejected by fmi2DeSerializeFMUstate");
                        }
                        if !back.is_null() {
                            self.states.push(back);
                        }
                        self.blobs.push(buf);
                    }
                    ("fmi2SerializeFMUstate", Some(s))
                }
                29 | 30 => {
                    // Deserialize good, corrupted, truncated, garbage or NULL bytes.
                    let mut bytes = if self.blobs.is_empty() {
                        (0..self.rng.below(300))
                            .map(|_| self.rng.next() as u8)
                            .collect()
                    } else {
                        self.blobs[self.rng.below(self.blobs.len())].clone()
                    };
                    let how = self.rng.below(6);
                    match how {
                        0 if !bytes.is_empty() => {
                            let i = self.rng.below(bytes.len());
                            bytes[i] ^= 1 << self.rng.below(8);
                        }
                        1 => bytes.truncate(self.rng.below(bytes.len() + 1)),
                        2 => {
                            bytes.extend((0..1 + self.rng.below(8)).map(|_| self.rng.next() as u8))
                        }
                        _ => {}
                    }
                    let null_bytes = self.rng.chance(5);
                    let null_out = self.rng.chance(5);
                    let mut st: fmi2FMUstate = null_mut();
                    let out: *mut fmi2FMUstate = if null_out { null_mut() } else { &mut st };
                    let (p, n) = if null_bytes {
                        (null(), self.rng.pick(&[0, bytes.len()]))
                    } else {
                        (bytes.as_ptr().cast(), bytes.len())
                    };
                    self.trace.calls.push(format!("fmi2DeSerializeFMUstate({n} bytes, edit {how}, NULL bytes {null_bytes}, NULL out {null_out})"));
                    let s = fmi2DeSerializeFMUstate(c, p, n, out);
                    if !st.is_null() {
                        self.states.push(st);
                    }
                    ("fmi2DeSerializeFMUstate", Some(s))
                }
                31 => {
                    let which = self.rng.below(4);
                    let v = vrs(&mut self.rng);
                    let n = v.len();
                    let mut out = vec![0.0; n];
                    let orders = vec![1; n];
                    let vals = vec![0.5; n];
                    self.trace
                        .calls
                        .push(format!("unsupported #{which}({v:?})"));
                    match which {
                        0 => (
                            "fmi2GetDirectionalDerivative",
                            Some(fmi2GetDirectionalDerivative(
                                c,
                                v.as_ptr(),
                                n,
                                v.as_ptr(),
                                n,
                                vals.as_ptr(),
                                out.as_mut_ptr(),
                            )),
                        ),
                        1 => (
                            "fmi2SetRealInputDerivatives",
                            Some(fmi2SetRealInputDerivatives(
                                c,
                                v.as_ptr(),
                                n,
                                orders.as_ptr(),
                                vals.as_ptr(),
                            )),
                        ),
                        2 => (
                            "fmi2GetRealOutputDerivatives",
                            Some(fmi2GetRealOutputDerivatives(
                                c,
                                v.as_ptr(),
                                n,
                                orders.as_ptr(),
                                out.as_mut_ptr(),
                            )),
                        ),
                        _ => ("fmi2CancelStep", Some(fmi2CancelStep(c))),
                    }
                }
                32 | 33 => {
                    let kind = self.rng.pick(&STATUS_KINDS);
                    let null_out = self.rng.chance(5);
                    let which = self.rng.below(5);
                    self.trace.calls.push(format!(
                        "status query #{which}(kind {kind}, NULL out {null_out})"
                    ));
                    let mut st: fmi2Status = 0;
                    let mut r = 0.0;
                    let mut i = 0;
                    let mut p: fmi2String = null();
                    let s = match (which, null_out) {
                        (0, false) => fmi2GetStatus(c, kind, &mut st),
                        (1, false) => fmi2GetRealStatus(c, kind, &mut r),
                        (2, false) => fmi2GetIntegerStatus(c, kind, &mut i),
                        (3, false) => fmi2GetBooleanStatus(c, kind, &mut i),
                        (4, false) => fmi2GetStringStatus(c, kind, &mut p),
                        (0, true) => fmi2GetStatus(c, kind, null_mut()),
                        (1, true) => fmi2GetRealStatus(c, kind, null_mut()),
                        (2, true) => fmi2GetIntegerStatus(c, kind, null_mut()),
                        (3, true) => fmi2GetBooleanStatus(c, kind, null_mut()),
                        _ => fmi2GetStringStatus(c, kind, null_mut()),
                    };
                    if which == 1 && s == OK && !r.is_finite() {
                        self.trace
                            .fail(&format!("fmi2GetRealStatus returned fmi2OK with {r}"));
                    }
                    ("fmi2Get*Status", Some(s))
                }
                34 => {
                    // Class functions and an unrelated instance must not disturb this one.
                    let p = fmi2GetTypesPlatform();
                    let v = fmi2GetVersion();
                    if std::ffi::CStr::from_ptr(p).to_bytes() != b"default"
                        || std::ffi::CStr::from_ptr(v).to_bytes() != b"2.0"
                    {
                        self.trace.fail("fmi2GetTypesPlatform/fmi2GetVersion");
                    }
                    let (other, other_name) = random_instantiate(&mut self.rng, &mut self.trace);
                    if !other.is_null() {
                        fmi2FreeInstance(other);
                    }
                    take_logs(&other_name);
                    ("fmi2Instantiate (another)", None)
                }
                35 => {
                    // The demo's deliberate panic: set panic_at (only settable before init).
                    let at = self.rng.pick(&[0.0, 0.05, 0.3]);
                    self.trace
                        .calls
                        .push(format!("fmi2SetReal(panic_at = {at})"));
                    ("fmi2SetReal", Some(fmi2SetReal(c, &PANIC_AT, 1, &at)))
                }
                _ => {
                    // The usual initialization (so that sequences get past it often).
                    let stop = self.rng.pick(&[0, 1]);
                    self.trace
                        .calls
                        .push(format!("setup(stop defined {stop}) + enter + exit"));
                    let s = fmi2SetupExperiment(c, 0, 0.0, 0.0, stop, 1.0);
                    self.check_status("fmi2SetupExperiment", s);
                    let s = fmi2EnterInitializationMode(c);
                    self.check_status("fmi2EnterInitializationMode", s);
                    (
                        "fmi2ExitInitializationMode",
                        Some(fmi2ExitInitializationMode(c)),
                    )
                }
            }
        };
        STATS.calls.fetch_add(1, Relaxed);
        if let Some(b) = &before {
            // The machine-state byte follows magic, version, GUID length and GUID.
            let m = 16 + u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
            STATS.machine[usize::from(b[m]).min(8)].fetch_add(1, Relaxed);
        } else if self.fatal {
            STATS.machine[8].fetch_add(1, Relaxed);
        }
        if let Some(s) = status {
            self.check_status(function, s);
            STATS.statuses[group(function)][(s as usize).min(4)].fetch_add(1, Relaxed);
            if s == FATAL {
                self.fatal = true;
            }
            if s == ERROR && error_changes_nothing(function) && before.is_some() {
                let after = observe(c);
                if after != before {
                    self.trace.fail(&format!(
                        "{function} returned fmi2Error but changed the instance"
                    ));
                }
            }
        }
        true
    }
}

/// fmi2Instantiate with mostly valid, sometimes invalid arguments; checks that valid arguments
/// give an instance and invalid ones NULL.
pub fn random_instantiate(r: &mut Rng, trace: &mut Trace) -> (fmi2Component, String) {
    let name = unique_name("fuzz");
    let valid_name = !r.chance(5);
    let cname = CString::new(name.clone()).unwrap();
    let empty = CString::new("").unwrap();
    let valid_kind = !r.chance(5);
    let kind = if valid_kind {
        fmi2Type_fmi2CoSimulation
    } else {
        r.pick(&[0, 2, 77])
    };
    let valid_guid = !r.chance(5);
    let good_guid = Fmu::guid();
    let bad_guid = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let resources = string(r).map(|b| CString::new(b).unwrap());
    let valid_callbacks = !r.chance(3);
    let callbacks: *const fmi2CallbackFunctions = if !valid_callbacks {
        null()
    } else if r.chance(10) {
        &NO_LOGGER.0
    } else {
        &CALLBACKS.0
    };
    let logging_on = r.chance(30);
    let name_arg = if valid_name {
        Some(cname.as_c_str())
    } else if r.chance(50) {
        None
    } else {
        Some(empty.as_c_str())
    };
    trace.calls.push(format!(
        "fmi2Instantiate(name ok {valid_name}, kind {kind}, guid ok {valid_guid}, resources {:?}, callbacks ok {valid_callbacks}, logging {logging_on})",
        resources.as_ref().map(|s| s.as_bytes().len())
    ));
    let c = Fmu::instantiate_raw(
        name_arg,
        kind,
        Some(if valid_guid { &good_guid } else { &bad_guid }),
        resources.as_deref(),
        callbacks,
        logging_on,
    );
    let expect = valid_name && valid_kind && valid_guid && valid_callbacks;
    if c.is_null() == expect {
        trace.fail(&format!(
            "fmi2Instantiate returned {c:?}, expected an instance: {expect}"
        ));
    }
    take_logs(&name);
    take_logs("?");
    (c, name)
}

/// One sequence from a seed.
pub fn run_seeded(seed: u64) {
    run(Rng::seeded(seed), seed);
}

/// One sequence driven by fuzzer input bytes.
pub fn run_bytes(data: &[u8]) {
    run(Rng::from_bytes(data), 0);
}

fn run(mut rng: Rng, seed: u64) {
    let mut trace = Trace {
        seed,
        calls: Vec::new(),
    };
    let (c, name) = random_instantiate(&mut rng, &mut trace);
    if c.is_null() {
        return;
    }
    STATS.instances.fetch_add(1, Relaxed);
    let mut seq = Seq {
        rng,
        c,
        states: Vec::new(),
        blobs: Vec::new(),
        fatal: false,
        trace,
    };
    let n = 1 + seq.rng.below(60);
    for _ in 0..n {
        if !seq.step() {
            break;
        }
    }
    // Property 6: release the leftover FMU states through the instance itself; in fatal it
    // refuses, and fmi2FreeInstance releases them (FMI 2.0 section 2.1.6). Then free the
    // instance in whatever state it is.
    let leftover = std::mem::take(&mut seq.states);
    let mut refused = Vec::new();
    for mut st in leftover {
        // SAFETY: a live state of this FMU.
        if unsafe { fmi2FreeFMUstate(seq.c, &mut st) } != OK {
            refused.push(st);
        } else if !st.is_null() {
            seq.trace
                .fail("fmi2FreeFMUstate returned fmi2OK without setting the state to NULL");
        }
    }
    if !refused.is_empty() && !seq.fatal {
        seq.trace
            .fail("fmi2FreeFMUstate refused outside the fatal state");
    }
    // SAFETY: our live instance, freed once.
    unsafe { fmi2FreeInstance(seq.c) };
    take_logs(&name);
    take_logs("?");
}
