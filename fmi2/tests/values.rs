//! `fmi2Get*` / `fmi2Set*` through the exported C ABI: every type, the set rules by causality
//! and variability (FMI 2.0.4 section 2.2.7), non-finite and out-of-range values, unknown and
//! wrongly typed value references, NULL arrays, strings that are not UTF-8 or too long, and
//! atomicity of multi-value sets.

mod common;

use common::*;
use fmi2::instance::MAX_STRING_LEN;
use std::ptr::{null, null_mut};

/// An instance in initialization mode (values readable, parameters settable).
fn in_init() -> Fmu {
    let f = Fmu::new("values");
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    f
}

/// An initialized instance (stepComplete).
fn initialized() -> Fmu {
    let f = Fmu::new("values");
    f.init();
    f
}

/// Every value of the demo model, as a comparable tuple (needs a state where gets are allowed).
fn all_values(f: &Fmu) -> (Vec<f64>, Vec<i32>, Vec<i32>, Vec<Option<String>>) {
    let (s1, r) = f.get_reals(&[U, K, X0, X, PANIC_AT, CALC]);
    let (s2, i) = f.get_integers(&[MODE]);
    let (s3, b) = f.get_booleans(&[FLAG]);
    let (s4, s) = f.get_strings(&[LABEL]);
    assert_eq!([s1, s2, s3, s4], [OK; 4], "{:?}", peek_logs(f.name()));
    (r, i, b, s)
}

#[test]
fn start_values_of_every_type() {
    let f = in_init();
    let (r, i, b, s) = all_values(&f);
    // u, k, x0, x (= x0 in initialization mode), panic_at, x0_twice (not yet calculated)
    assert_eq!(r, vec![0.0, 1.0, 0.0, 0.0, -1.0, 0.0]);
    assert_eq!(i, vec![1]);
    assert_eq!(b, vec![0]);
    assert_eq!(s, vec![Some("demo".to_string())]);
}

#[test]
fn set_then_get_every_type_before_initialization() {
    let f = Fmu::new("values");
    // Instantiated: parameters and inputs may be set (gets are not allowed yet).
    assert_eq!(f.set_reals(&[U, K, X0], &[0.5, -2.5, 7.25]), OK);
    assert_eq!(f.set_integers(&[MODE], &[3]), OK);
    assert_eq!(f.set_booleans(&[FLAG], &[1]), OK);
    assert_eq!(f.set_string(LABEL, "héllo wörld"), OK);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter_init(), OK);
    let (r, i, b, s) = all_values(&f);
    assert_eq!(
        &r[..4],
        &[0.5, -2.5, 7.25, 7.25],
        "x follows x0 in initialization mode"
    );
    assert_eq!((i[0], b[0], s[0].as_deref()), (3, 1, Some("héllo wörld")));
    // Initialization mode: still settable.
    assert_eq!(f.set_integers(&[MODE], &[2]), OK);
    assert_eq!(f.set_booleans(&[FLAG], &[0]), OK);
    assert_eq!(f.set_string(LABEL, ""), OK);
    assert_eq!(f.set_real(X0, -3.0), OK);
    let (r, i, b, s) = all_values(&f);
    assert_eq!(
        (r[2], r[3], i[0], b[0], s[0].as_deref()),
        (-3.0, -3.0, 2, 0, Some(""))
    );
}

#[test]
fn calculated_parameter_after_initialization() {
    let f = Fmu::new("values");
    assert_eq!(f.set_real(X0, 4.5), OK);
    f.init();
    assert_eq!(f.get_reals(&[X0, X, CALC]), (OK, vec![4.5, 4.5, 9.0]));
}

/// FMI 2.0 section 2.1.2 defines fmi2True = 1 and fmi2False = 0 only: any other value is
/// refused with the value in the message, and (in a multi-value call) nothing changes.
#[test]
fn booleans_other_than_true_and_false_are_refused() {
    let f = in_init();
    for bad in [2, -1, 255, 42, i32::MIN, i32::MAX] {
        assert_eq!(f.set_booleans(&[FLAG], &[bad]), ERROR, "{bad}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &[
                    "fmi2SetBoolean: 'flag'",
                    &format!("= {bad} is not an fmi2Boolean"),
                    "fmi2True = 1 and fmi2False = 0"
                ]
            ),
            "{bad}"
        );
        assert_eq!(f.get_booleans(&[FLAG]), (OK, vec![0]), "{bad}: unchanged");
    }
    assert_eq!(f.set_booleans(&[FLAG, FLAG], &[1, 2]), ERROR);
    assert_eq!(
        f.get_booleans(&[FLAG]),
        (OK, vec![0]),
        "atomic: nothing set"
    );
    assert_eq!(f.set_booleans(&[FLAG], &[1]), OK);
    assert_eq!(f.get_booleans(&[FLAG]), (OK, vec![1]));
    assert_eq!(f.set_booleans(&[FLAG], &[0]), OK);
    assert_eq!(f.get_booleans(&[FLAG]), (OK, vec![0]));
}

#[test]
fn after_initialization_inputs_and_tunables_may_be_set() {
    let f = initialized();
    assert_eq!(f.set_reals(&[U, K], &[2.0, -3.0]), OK, "{:?}", f.logs());
    assert_eq!(f.get_reals(&[U, K]), (OK, vec![2.0, -3.0]));
    // The tunable takes effect in the next step: x' = k·u.
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.real(X), -3.0);
}

#[test]
fn after_initialization_fixed_calculated_and_outputs_are_refused() {
    let f = initialized();
    f.clear_logs();
    let before = all_values(&f);
    for (vr, name) in [
        (X0, "x0"),
        (CALC, "x0_twice"),
        (X, "x"),
        (PANIC_AT, "panic_at"),
    ] {
        assert_eq!(f.set_real(vr, 1.0), ERROR, "{name}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &["fmi2SetReal", &format!("'{name}'"), "cannot be set"]
            ),
            "{name}"
        );
    }
    assert_eq!(f.set_integers(&[MODE], &[2]), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2SetInteger", "'mode'", "cannot be set"]
    ));
    assert_eq!(f.set_booleans(&[FLAG], &[1]), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2SetBoolean", "'flag'", "cannot be set"]
    ));
    assert_eq!(f.set_string(LABEL, "x"), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2SetString", "'label'", "cannot be set"]
    ));
    assert_eq!(all_values(&f), before, "refused sets change nothing");
    // The instance stays usable.
    assert_eq!(f.step(0.0, 0.1), OK);
}

#[test]
fn outputs_and_calculated_parameters_are_never_settable() {
    for f in [Fmu::new("values"), in_init()] {
        for (vr, name) in [(X, "x"), (CALC, "x0_twice")] {
            assert_eq!(f.set_real(vr, 1.0), ERROR, "{name}");
            assert!(
                has(&f.logs(), log::Level::Error, &["cannot be set", name]),
                "{name}"
            );
        }
    }
}

#[test]
fn non_finite_reals_are_refused_and_change_nothing() {
    for f in [Fmu::new("values"), in_init(), initialized()] {
        for vr in [U, K] {
            for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(f.set_real(vr, bad), ERROR, "vr {vr} = {bad}");
                assert!(
                    has(
                        &f.logs(),
                        log::Level::Error,
                        &["must be finite", &format!("{bad}")]
                    ),
                    "vr {vr} = {bad}"
                );
            }
        }
        // From instantiated, enter initialization mode so that the values can be read
        // (elsewhere this is refused and changes nothing).
        let _ = f.enter_init();
        assert_eq!(
            f.get_reals(&[U, K]),
            (OK, vec![0.0, 1.0]),
            "start values kept"
        );
    }
}

#[test]
fn subnormal_and_huge_values_within_range_are_accepted() {
    let f = in_init();
    let sub = f64::from_bits(1); // smallest subnormal
    assert_eq!(f.set_reals(&[U, K, X0], &[1e300, sub, -sub]), OK);
    assert_eq!(f.get_reals(&[U, K, X0]), (OK, vec![1e300, sub, -sub]));
    assert_eq!(f.set_real(U, f64::MAX), OK);
    assert_eq!(f.set_real(U, -f64::MAX), OK);
    assert_eq!(f.real(U), -f64::MAX);
}

#[test]
fn out_of_range_values_are_refused_not_clamped() {
    let f = in_init();
    for (vr, bad, name) in [
        (K, 10.000001, "k"),
        (K, -11.0, "k"),
        (K, 1e300, "k"),
        (X0, 100.5, "x0"),
        (X0, -1e9, "x0"),
    ] {
        assert_eq!(f.set_real(vr, bad), ERROR, "{name} = {bad}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &["outside its declared range", &format!("'{name}'")]
            ),
            "{name} = {bad}"
        );
    }
    for bad in [0, 4, -1, i32::MIN, i32::MAX] {
        assert_eq!(f.set_integers(&[MODE], &[bad]), ERROR, "mode = {bad}");
        assert!(has(
            &f.logs(),
            log::Level::Error,
            &[
                "fmi2SetInteger",
                "'mode'",
                "outside its declared range [1, 3]"
            ]
        ));
    }
    assert_eq!(
        f.get_reals(&[K, X0]),
        (OK, vec![1.0, 0.0]),
        "not clamped, unchanged"
    );
    assert_eq!(f.get_integers(&[MODE]), (OK, vec![1]));
    // The bounds themselves are admissible.
    assert_eq!(f.set_reals(&[K, X0], &[10.0, -100.0]), OK);
    assert_eq!(f.set_integers(&[MODE], &[3]), OK);
    assert_eq!(f.set_reals(&[K], &[-10.0]), OK);
    assert_eq!(f.set_integers(&[MODE], &[1]), OK);
}

#[test]
fn unknown_value_references_are_refused() {
    let f = in_init();
    for vr in [10, 11, 1000, u32::MAX] {
        let msg = format!("unknown value reference {vr}");
        assert_eq!(f.get_reals(&[vr]).0, ERROR);
        assert!(has(&f.logs(), log::Level::Error, &["fmi2GetReal", &msg]));
        assert_eq!(f.get_integers(&[vr]).0, ERROR);
        assert_eq!(f.get_booleans(&[vr]).0, ERROR);
        assert_eq!(f.get_strings(&[vr]).0, ERROR);
        assert_eq!(f.set_real(vr, 1.0), ERROR);
        assert!(has(&f.logs(), log::Level::Error, &["fmi2SetReal", &msg]));
        assert_eq!(f.set_integers(&[vr], &[1]), ERROR);
        assert_eq!(f.set_booleans(&[vr], &[1]), ERROR);
        assert_eq!(f.set_string(vr, "a"), ERROR);
        assert!(has(&f.logs(), log::Level::Error, &["fmi2SetString", &msg]));
    }
}

#[test]
fn wrong_types_are_refused() {
    let f = in_init();
    assert_eq!(f.get_integers(&[X]).0, ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2GetInteger", "'x'", "is a Real, not a Integer"]
    ));
    assert_eq!(f.get_reals(&[MODE]).0, ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2GetReal", "'mode'", "is a Integer, not a Real"]
    ));
    assert_eq!(f.get_booleans(&[LABEL]).0, ERROR);
    assert_eq!(f.get_strings(&[FLAG]).0, ERROR);
    assert_eq!(f.set_real(MODE, 2.0), ERROR);
    assert_eq!(f.set_integers(&[FLAG], &[1]), ERROR);
    assert_eq!(f.set_booleans(&[U], &[1]), ERROR);
    assert_eq!(f.set_string(K, "1"), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2SetString", "'k'", "is a Real, not a String"]
    ));
    assert_eq!(f.get_integers(&[MODE]), (OK, vec![1]));
    assert_eq!(f.get_reals(&[K]), (OK, vec![1.0]));
}

#[test]
fn zero_values_with_null_arrays_are_ok() {
    let f = in_init();
    // SAFETY: nvr = 0: the arrays are never read.
    unsafe {
        assert_eq!(fmi2GetReal(f.c(), null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetInteger(f.c(), null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetBoolean(f.c(), null(), 0, null_mut()), OK);
        assert_eq!(fmi2GetString(f.c(), null(), 0, null_mut()), OK);
        assert_eq!(fmi2SetReal(f.c(), null(), 0, null()), OK);
        assert_eq!(fmi2SetInteger(f.c(), null(), 0, null()), OK);
        assert_eq!(fmi2SetBoolean(f.c(), null(), 0, null()), OK);
        assert_eq!(fmi2SetString(f.c(), null(), 0, null()), OK);
    }
    assert!(f.errors().is_empty());
}

#[test]
fn null_arrays_with_values_are_errors() {
    let f = in_init();
    let mut r = [0.0];
    let mut i = [0];
    let mut s = [null()];
    let label = c"new";
    // SAFETY: the non-NULL arrays have one element; the layer must reject the NULL ones.
    unsafe {
        let statuses = [
            fmi2GetReal(f.c(), null(), 1, r.as_mut_ptr()),
            fmi2GetReal(f.c(), &X, 1, null_mut()),
            fmi2GetInteger(f.c(), null(), 1, i.as_mut_ptr()),
            fmi2GetInteger(f.c(), &MODE, 1, null_mut()),
            fmi2GetBoolean(f.c(), null(), 1, i.as_mut_ptr()),
            fmi2GetBoolean(f.c(), &FLAG, 1, null_mut()),
            fmi2GetString(f.c(), null(), 1, s.as_mut_ptr()),
            fmi2GetString(f.c(), &LABEL, 1, null_mut()),
            fmi2SetReal(f.c(), null(), 1, &1.0),
            fmi2SetReal(f.c(), &U, 1, null()),
            fmi2SetInteger(f.c(), null(), 1, &2),
            fmi2SetInteger(f.c(), &MODE, 1, null()),
            fmi2SetBoolean(f.c(), null(), 1, &1),
            fmi2SetBoolean(f.c(), &FLAG, 1, null()),
            fmi2SetString(f.c(), null(), 1, &label.as_ptr()),
            fmi2SetString(f.c(), &LABEL, 1, null()),
            // A NULL string inside a valid array.
            fmi2SetString(f.c(), &LABEL, 1, &null()),
        ];
        for (k, st) in statuses.iter().enumerate() {
            assert_eq!(*st, ERROR, "call #{k}");
        }
    }
    let errors = f.errors();
    assert_eq!(errors.len(), 17, "{errors:?}");
    assert!(
        errors[..16]
            .iter()
            .all(|e| e.contains("NULL array with nvr = 1")),
        "{errors:?}"
    );
    assert!(errors[16].contains("is NULL"), "{errors:?}");
    assert_eq!(all_values(&f).0[0], 0.0);
    assert_eq!(
        f.get_strings(&[LABEL]),
        (OK, vec![Some("demo".to_string())])
    );
}

#[test]
fn non_utf8_strings_are_refused() {
    let f = in_init();
    for bad in [
        &b"\xff\xfe"[..],
        b"abc\x80",
        b"\xc3",
        b"\xed\xa0\x80", /* surrogate */
    ] {
        assert_eq!(f.set_strings_bytes(&[LABEL], &[bad]), ERROR, "{bad:?}");
        assert!(
            has(
                &f.logs(),
                log::Level::Error,
                &["fmi2SetString", "not valid UTF-8"]
            ),
            "{bad:?}"
        );
    }
    assert_eq!(
        f.get_strings(&[LABEL]),
        (OK, vec![Some("demo".to_string())])
    );
}

#[test]
fn huge_strings_are_refused() {
    let f = in_init();
    let at_limit = "a".repeat(MAX_STRING_LEN);
    assert_eq!(f.set_string(LABEL, &at_limit), OK);
    assert_eq!(
        f.get_strings(&[LABEL]).1[0].as_deref(),
        Some(at_limit.as_str())
    );
    let too_long = "b".repeat(MAX_STRING_LEN + 1);
    assert_eq!(f.set_string(LABEL, &too_long), ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["'label'", &format!("{} bytes long", MAX_STRING_LEN + 1)]
    ));
    let ten_mb = "c".repeat(10 << 20);
    assert_eq!(f.set_string(LABEL, &ten_mb), ERROR);
    assert_eq!(
        f.get_strings(&[LABEL]).1[0].as_deref(),
        Some(at_limit.as_str()),
        "unchanged"
    );
}

#[test]
fn strings_with_percent_signs_round_trip() {
    let f = in_init();
    assert_eq!(f.set_string(LABEL, "%s%n%d%%"), OK);
    assert_eq!(f.get_strings(&[LABEL]).1[0].as_deref(), Some("%s%n%d%%"));
}

#[test]
fn multi_value_sets_are_atomic() {
    let f = in_init();
    // One bad value anywhere makes the whole call fail without changing the others.
    let cases: [(&[u32], &[f64]); 5] = [
        (&[U, K, X0], &[5.0, 2.0, f64::NAN]),
        (&[U, K, X0], &[f64::INFINITY, 2.0, 3.0]),
        (&[U, K, X0], &[5.0, 20.0, 3.0]),
        (&[U, 999, X0], &[5.0, 2.0, 3.0]),
        (&[U, X, X0], &[5.0, 2.0, 3.0]),
    ];
    for (vrs, xs) in cases {
        assert_eq!(f.set_reals(vrs, xs), ERROR, "{vrs:?} {xs:?}");
        assert_eq!(
            f.get_reals(&[U, K, X0]),
            (OK, vec![0.0, 1.0, 0.0]),
            "{vrs:?} {xs:?}"
        );
    }
    assert_eq!(f.set_integers(&[MODE, MODE, 3], &[2, 7, 1]), ERROR);
    assert_eq!(f.get_integers(&[MODE]), (OK, vec![1]));
    assert_eq!(
        f.set_strings_bytes(&[LABEL, LABEL], &[b"good", b"\xff"]),
        ERROR
    );
    assert_eq!(f.get_strings(&[LABEL]).1[0].as_deref(), Some("demo"));
    // After initialization: an input with a fixed parameter.
    let g = initialized();
    assert_eq!(g.set_reals(&[U, X0], &[3.0, 1.0]), ERROR);
    assert_eq!(g.get_reals(&[U, X0]), (OK, vec![0.0, 0.0]));
    // All good: all applied.
    assert_eq!(f.set_reals(&[U, K, X0], &[5.0, 2.0, 3.0]), OK);
    assert_eq!(f.get_reals(&[U, K, X0]), (OK, vec![5.0, 2.0, 3.0]));
}

#[test]
fn failed_gets_report_no_partial_results() {
    let f = in_init();
    let mut out = [123.0, 456.0];
    // SAFETY: arrays of two elements.
    let s = unsafe { fmi2GetReal(f.c(), [U, 999].as_ptr(), 2, out.as_mut_ptr()) };
    assert_eq!(s, ERROR);
    assert_eq!(
        out,
        [123.0, 456.0],
        "every value reference is checked before anything is written"
    );
}

#[test]
fn get_string_pointers_stay_valid_until_the_next_call() {
    let f = in_init();
    assert_eq!(f.set_string(LABEL, "first"), OK);
    let mut out = [null(); 2];
    // SAFETY: arrays of two elements; the strings are read before the next call.
    unsafe {
        assert_eq!(
            fmi2GetString(f.c(), [LABEL, LABEL].as_ptr(), 2, out.as_mut_ptr()),
            OK
        );
        assert_eq!(std::ffi::CStr::from_ptr(out[0]).to_str(), Ok("first"));
        assert_eq!(std::ffi::CStr::from_ptr(out[1]).to_str(), Ok("first"));
        // A failing call must not invalidate them.
        assert_eq!(
            fmi2GetString(f.c(), [999].as_ptr(), 1, out.as_mut_ptr()),
            ERROR
        );
        assert_eq!(std::ffi::CStr::from_ptr(out[0]).to_str(), Ok("first"));
    }
}

#[test]
fn arrays_up_to_the_layer_limit_work_and_longer_ones_are_errors() {
    let f = in_init();
    assert_eq!(f.set_real(X0, 1.25), OK);
    let n = fmi2::abi::MAX_ARRAY;
    let (s, xs) = f.get_reals(&vec![X; n]);
    assert_eq!(s, OK);
    assert!(xs.iter().all(|&x| x == 1.25));
    let (s, _) = f.get_reals(&vec![X; n + 1]);
    assert_eq!(s, ERROR);
    assert!(has(
        &f.logs(),
        log::Level::Error,
        &["fmi2GetReal", &format!("nvr = {}", n + 1)]
    ));
}
