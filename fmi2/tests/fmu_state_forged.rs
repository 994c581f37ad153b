//! Bytes that must never become an FMU state, through the exported C ABI: every single-byte
//! corruption, truncation and extension, a checksum mismatch, another format version, another
//! FMU's state, and forged bytes with valid checksums (wrong counts, types, machine states,
//! model state lengths, non-finite or out-of-range values). Each is fmi2Error with a message,
//! never a crash, and leaves the instance as it was.

mod common;

use common::*;
use fmi2::fmu_state::{FORMAT_VERSION, Snapshot};
use fmi2::{CoSimModel, Interface, Values};
use model_description::{DefaultExperiment, ModelInfo, Variable};
use std::sync::OnceLock;

/// FNV-1a 64 (the format's checksum), to forge bytes that pass the checksum.
fn fnv1a(data: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in data {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// Rewrites the checksum of `bytes` after a deliberate edit.
fn reseal(bytes: &mut [u8]) {
    let n = bytes.len() - 8;
    let sum = fnv1a(&bytes[..n]);
    bytes[n..].copy_from_slice(&sum.to_le_bytes());
}

/// Offset of the machine-state byte (after magic, version, GUID length and GUID).
fn machine_offset(bytes: &[u8]) -> usize {
    16 + u32::from_le_bytes(bytes[12..16].try_into().unwrap()) as usize
}

/// Deserializes into `f` expecting fmi2Error with a message containing `text`.
fn assert_rejected(f: &Fmu, bytes: &[u8], text: &str, what: &str) {
    let (s, st) = f.deserialize(bytes);
    assert_eq!(s, ERROR, "{what}");
    assert!(st.is_null(), "{what}: no state may be created");
    let errors = f.errors();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("fmi2DeSerializeFMUstate") && e.contains(text)),
        "{what}: expected '{text}' in {errors:?}"
    );
}

#[test]
fn every_single_byte_corruption_is_rejected() {
    let f = running(2);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    f.clear_logs();
    for i in 0..good.len() {
        for flip in [0x01u8, 0x80, 0xff] {
            let mut bad = good.clone();
            bad[i] ^= flip;
            let text = if i < 8 {
                "bad magic"
            } else {
                "checksum mismatch"
            };
            assert_rejected(&f, &bad, text, &format!("byte {i} ^ {flip:#x}"));
        }
    }
    // The instance is unaffected and the good bytes still work.
    let (s, st) = f.deserialize(&good);
    assert_eq!(s, OK);
    f.free_state(st);
    assert_eq!(f.step(0.02, 0.01), OK);
}

#[test]
fn every_truncation_and_extension_is_rejected() {
    let f = running(2);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    f.clear_logs();
    for n in 0..good.len() {
        let (s, st) = f.deserialize(&good[..n]);
        assert_eq!(s, ERROR, "prefix of {n} bytes");
        assert!(st.is_null());
        assert!(
            f.errors()
                .iter()
                .any(|e| e.contains("fmi2DeSerializeFMUstate")),
            "prefix of {n} bytes"
        );
    }
    let mut longer = good.clone();
    longer.push(0);
    assert_rejected(&f, &longer, "checksum mismatch", "one byte appended");
}

#[test]
fn checksum_mismatch_is_named() {
    let f = running(2);
    let st = f.get_state();
    let mut bytes = f.serialize(st);
    f.free_state(st);
    let n = bytes.len();
    // The model's x (last f64 before the checksum) changed, checksum kept.
    bytes[n - 9] ^= 0x10;
    assert_rejected(&f, &bytes, "checksum mismatch", "edited x");
}

#[test]
fn wrong_format_version_is_rejected() {
    let f = running(1);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    for v in [0, FORMAT_VERSION + 1, u32::MAX] {
        let mut bad = good.clone();
        bad[8..12].copy_from_slice(&v.to_le_bytes());
        reseal(&mut bad);
        assert_rejected(&f, &bad, &format!("format version {v}"), "version");
    }
}

/// A second FMU interface with the demo's variables but another identifier, and a third that
/// differs only in its version: both must have GUIDs of their own.
fn other_interface(identifier: &'static str, version: &'static str) -> Interface {
    Interface::new(
        ModelInfo::from_handles(
            identifier,
            identifier,
            "A different FMU with the same variables",
            version,
            fmi2::STANDARD_LOG_CATEGORIES.to_vec(),
            DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                tolerance: 1e-6,
                step_size: 0.1,
            },
            &[0u32, 1],
            |i| match i {
                0 => Variable::input("u", 0.0, "1", "input"),
                _ => Variable::output("x", "m", "state"),
            },
        )
        .expect("valid declaration"),
    )
}

fn other_fmu() -> &'static Interface {
    static I: OnceLock<Interface> = OnceLock::new();
    I.get_or_init(|| other_interface("OtherDemo", "0.1"))
}

#[test]
fn other_fmus_state_is_rejected_at_byte_level() {
    let f = running(1);
    let st = f.get_state();
    let bytes = f.serialize(st);
    f.free_state(st);
    let demo = Demo::interface();
    assert!(Snapshot::from_bytes(&bytes, &demo.guid, &demo.info).is_ok());
    let other = other_fmu();
    assert_ne!(other.guid, demo.guid);
    let e = Snapshot::from_bytes(&bytes, &other.guid, &other.info).unwrap_err();
    assert!(
        e.contains("another FMU") && e.contains(&demo.guid) && e.contains(&other.guid),
        "{e}"
    );
    // The same model in another version is another FMU too (the GUID hashes the interface).
    let newer = other_interface("OtherDemo", "0.2");
    assert_ne!(newer.guid, other.guid);
}

#[test]
fn other_fmus_state_is_rejected_through_the_abi() {
    let other = other_fmu();
    let foreign = Snapshot {
        guid: other.guid.clone(),
        machine: fmi2::MachineState::StepComplete,
        clock: Default::default(),
        values: Values::from_start(&other.info),
        model: Vec::new(),
    };
    let f = running(1);
    let before = f.snapshot().unwrap();
    assert_rejected(
        &f,
        &foreign.to_bytes(),
        "belongs to another FMU",
        "other FMU",
    );
    // Same variable count as the demo, other GUID: still rejected by the GUID.
    let mut lookalike = f.snapshot().unwrap();
    lookalike.guid = other.guid.clone();
    assert_rejected(
        &f,
        &lookalike.to_bytes(),
        "belongs to another FMU",
        "other GUID",
    );
    assert_eq!(f.snapshot().unwrap(), before);
}

#[test]
fn forged_bytes_with_valid_checksums_are_rejected() {
    let f = running(2);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    let m = machine_offset(&good);
    let slots = m + 1 + 24 + 8 + 8 + 1 + 8 + 1; // slot count (u32)
    let forge = |edit: &dyn Fn(&mut Vec<u8>)| {
        let mut b = good.clone();
        edit(&mut b);
        reseal(&mut b);
        b
    };
    let cases: Vec<(Vec<u8>, &str, &str)> = vec![
        (
            forge(&|b| b[m] = 200),
            "invalid machine state code",
            "machine code",
        ),
        (
            forge(&|b| b[m + 1..m + 9].copy_from_slice(&f64::NAN.to_le_bytes())),
            "non-finite time",
            "NaN start time",
        ),
        (
            forge(&|b| b[m + 33..m + 41].copy_from_slice(&f64::INFINITY.to_le_bytes())),
            "non-finite time",
            "inf time",
        ),
        (
            forge(&|b| b[slots..slots + 4].copy_from_slice(&8u32.to_le_bytes())),
            "8 variables",
            "slot count",
        ),
        (
            forge(&|b| b[slots + 4] = 1),
            "wrong type",
            "Real slot tagged Integer",
        ),
        (
            forge(&|b| b[slots + 4] = 9),
            "invalid value tag 9",
            "bad tag",
        ),
        (
            forge(&|b| {
                let n = b.len();
                b.insert(n - 8, 0);
            }),
            "trailing bytes",
            "trailing byte",
        ),
        (
            forge(&|b| {
                let n = b.len();
                b[n - 32..n - 24].copy_from_slice(&u64::MAX.to_le_bytes());
            }),
            "truncated",
            "model length u64::MAX",
        ),
        (
            forge(&|b| b[12..16].copy_from_slice(&u32::MAX.to_le_bytes())),
            "truncated",
            "GUID length u32::MAX",
        ),
    ];
    for (bytes, text, what) in cases {
        assert_rejected(&f, &bytes, text, what);
    }
    // A huge string length inside the label slot.
    let label_slot = {
        // Slots in value-reference order: u, k, x0, x (Real: 1 + 8 bytes), then label.
        slots + 4 + 4 * 9
    };
    assert_eq!(good[label_slot], 3, "label is a String slot");
    let bad =
        forge(&|b| b[label_slot + 1..label_slot + 5].copy_from_slice(&u32::MAX.to_le_bytes()));
    assert_rejected(&f, &bad, "truncated", "string length u32::MAX");
    let bad = forge(&|b| {
        let n = u32::from_le_bytes(b[label_slot + 1..label_slot + 5].try_into().unwrap()) as usize;
        assert!(n > 0);
        b[label_slot + 5] = 0xff;
    });
    assert_rejected(&f, &bad, "non-UTF-8", "label not UTF-8");
    assert_eq!(f.step(0.02, 0.01), OK, "the instance is still usable");
}

/// The model's own state bytes are parsed at fmi2SetFMUstate: a wrong count is an error and
/// leaves the instance as it was.
#[test]
fn forged_model_state_is_rejected_at_set() {
    let f = running(2);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    let n = good.len();
    // Model state = u64 count + count·f64; make the count 2 (with a second value appended).
    let mut bad = good[..n - 8].to_vec();
    let len_at = n - 32;
    bad[len_at..len_at + 8].copy_from_slice(&24u64.to_le_bytes());
    bad[len_at + 8..len_at + 16].copy_from_slice(&2u64.to_le_bytes());
    bad.extend_from_slice(&1.0f64.to_le_bytes());
    bad.extend_from_slice(&[0; 8]);
    reseal(&mut bad);
    let (s, st) = f.deserialize(&bad);
    assert_eq!(
        s,
        OK,
        "the layer cannot judge the model's bytes: {:?}",
        f.logs()
    );
    let before = f.snapshot().unwrap();
    assert_eq!(f.set_state(st), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2SetFMUstate", "demo state must hold 1 value, got 2"]
    ));
    assert_eq!(f.snapshot().unwrap(), before);
    f.free_state(st);
}

/// A model-state count whose byte length overflows must be an error, not a panic (which the
/// layer turns into fmi2Fatal, killing the instance).
#[test]
fn forged_model_state_length_overflow_is_an_error_not_fatal() {
    let f = running(2);
    let st = f.get_state();
    let mut bytes = f.serialize(st);
    f.free_state(st);
    let n = bytes.len();
    // count · 8 fits in usize, 8 + count · 8 does not.
    let count: u64 = u64::MAX / 8;
    bytes[n - 24..n - 16].copy_from_slice(&count.to_le_bytes());
    reseal(&mut bytes);
    let (s, st) = f.deserialize(&bytes);
    assert_eq!(s, OK);
    let set = f.set_state(st);
    let logs = f.logs();
    assert_eq!(status_name(set), "fmi2Error", "{logs:?}");
    assert!(
        has(
            &logs,
            log::Level::Error,
            &["fmi2SetFMUstate", "length overflow"]
        ),
        "{logs:?}"
    );
    f.free_state(st);
}

/// fmi2GetFMUstate can never capture stepInProgress, stepCanceled or fatal; bytes that claim
/// one of them (forged with a valid checksum) must not put the instance there. Otherwise a
/// restored "stepInProgress" leaves an instance that refuses fmi2Reset, fmi2SetFMUstate and
/// fmi2GetReal (and accepts fmi2CancelStep), and a restored "fatal" kills it.
#[test]
fn forged_unreachable_machine_states_are_rejected() {
    for (code, name) in [(3u8, "stepInProgress"), (5, "stepCanceled"), (8, "fatal")] {
        let f = running(2);
        let st = f.get_state();
        let mut bytes = f.serialize(st);
        f.free_state(st);
        let m = machine_offset(&bytes);
        assert_eq!(bytes[m], 2, "taken in stepComplete");
        bytes[m] = code;
        reseal(&mut bytes);
        let (d, st) = f.deserialize(&bytes);
        let set = if d == OK { f.set_state(st) } else { d };
        let after = f.snapshot().map(|s| s.machine.name());
        // Clean up before asserting (free_state needs an allowed state).
        if !st.is_null() {
            let other = Fmu::new("state-cleanup");
            other.free_state(st);
        }
        assert_eq!(
            set,
            ERROR,
            "{name}: restoring it returned {}, instance now in {after:?}",
            status_name(set)
        );
        assert_eq!(after, Some("stepComplete"), "{name}");
    }
}

/// Values inside a (checksum-valid, forged) state are not validated like fmi2Set* values:
/// a NaN input or an out-of-range parameter comes back through fmi2GetReal with fmi2OK.
#[test]
fn forged_non_finite_or_out_of_range_values_are_rejected() {
    let f = running(2);
    let st = f.get_state();
    let good = f.serialize(st);
    f.free_state(st);
    let slots = machine_offset(&good) + 1 + 24 + 8 + 8 + 1 + 8 + 1;
    // Slot 0 is u (tag + f64), slot 1 is k in [-10, 10].
    for (at, value, what) in [
        (slots + 4 + 1, f64::NAN, "u = NaN"),
        (slots + 4 + 9 + 1, 1e9, "k = 1e9"),
    ] {
        let mut bad = good.clone();
        bad[at..at + 8].copy_from_slice(&value.to_le_bytes());
        reseal(&mut bad);
        let (d, st) = f.deserialize(&bad);
        let set = if d == OK { f.set_state(st) } else { d };
        if !st.is_null() {
            f.free_state(st);
        }
        assert_eq!(
            set,
            ERROR,
            "{what} accepted: u, k = {:?}",
            f.get_reals(&[U, K])
        );
    }
}
