//! `fmi2Instantiate` through the exported C ABI: GUID check, interface type, instance name,
//! callbacks (`fmuResourceLocation` is in `resources.rs`).

mod common;

use common::*;
use std::ffi::CString;

fn cs(s: &str) -> CString {
    CString::new(s).expect("no NUL")
}

fn free(c: fmi2Component) {
    // SAFETY: a live instance of ours (or NULL).
    unsafe { fmi2FreeInstance(c) }
}

#[test]
fn right_guid_gives_a_working_instance() {
    let f = Fmu::new("inst");
    f.init();
    assert_eq!(f.step(0.0, 0.1), OK);
    assert!(f.errors().is_empty());
}

#[test]
fn wrong_guid_is_null_and_logged() {
    let wrong = [
        "{00000000-0000-0000-0000-000000000000}",
        "",
        "%s%n",
        &format!(" {}", Demo_guid()),
        &Demo_guid().to_uppercase(),
    ];
    for g in wrong {
        let name = unique_name("inst");
        let c = Fmu::instantiate_raw(
            Some(&cs(&name)),
            fmi2Type_fmi2CoSimulation,
            Some(&cs(g)),
            None,
            &CALLBACKS.0,
            false,
        );
        assert!(c.is_null(), "GUID '{g}' accepted");
        let logs = take_logs(&name);
        assert!(
            has(
                &logs,
                log::Level::Error,
                &["fmi2Instantiate: GUID", g, "does not match", &Demo_guid()]
            ),
            "'{g}': {logs:?}"
        );
    }
    // NULL GUID.
    let name = unique_name("inst");
    let c = Fmu::instantiate_raw(
        Some(&cs(&name)),
        fmi2Type_fmi2CoSimulation,
        None,
        None,
        &CALLBACKS.0,
        false,
    );
    assert!(c.is_null());
    assert!(has(
        &take_logs(&name),
        log::Level::Error,
        &["GUID (null) does not match"]
    ));
}

#[allow(non_snake_case)]
fn Demo_guid() -> String {
    Fmu::guid().into_string().unwrap()
}

#[test]
fn model_exchange_and_unknown_types_are_null() {
    for kind in [fmi2Type_fmi2ModelExchange, 2, 99] {
        let name = unique_name("inst");
        let c = Fmu::instantiate_raw(
            Some(&cs(&name)),
            kind,
            Some(&Fmu::guid()),
            None,
            &CALLBACKS.0,
            false,
        );
        assert!(c.is_null(), "type {kind}");
        assert!(
            has(
                &take_logs(&name),
                log::Level::Error,
                &["Demo supports Co-Simulation only"]
            ),
            "type {kind}"
        );
    }
}

/// NULL and empty names are "missing"; a non-UTF-8 name is reported as such, with the first
/// invalid byte (all logged under the name "?"). One test, because they share that log target.
#[test]
fn unusable_instance_names_are_null_with_the_reason() {
    let bad_utf8 = CString::new(vec![b'a', 0xffu8, 0xfe]).unwrap();
    for (what, name, reason) in [
        ("NULL", None, "fmi2Instantiate: missing instance name"),
        (
            "empty",
            Some(cs("")),
            "fmi2Instantiate: missing instance name",
        ),
        (
            "non-UTF-8",
            Some(bad_utf8),
            "fmi2Instantiate: instance name is not valid UTF-8 (byte 0xff at position 1 of 3",
        ),
    ] {
        take_logs("?");
        let c = Fmu::instantiate_raw(
            name.as_deref(),
            fmi2Type_fmi2CoSimulation,
            Some(&Fmu::guid()),
            None,
            &CALLBACKS.0,
            false,
        );
        assert!(c.is_null(), "{what} name accepted");
        let logs = take_logs("?");
        assert!(has(&logs, log::Level::Error, &[reason]), "{what}: {logs:?}");
    }
}

#[test]
fn null_callbacks_are_null() {
    let c = Fmu::instantiate_raw(
        Some(&cs("no-callbacks")),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        None,
        std::ptr::null(),
        true,
    );
    assert!(c.is_null());
}

#[test]
fn without_a_logger_the_instance_works_silently() {
    let name = unique_name("inst-silent");
    let c = Fmu::instantiate_raw(
        Some(&cs(&name)),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        None,
        &NO_LOGGER.0,
        true,
    );
    assert!(!c.is_null());
    assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
    assert_eq!(fmi2EnterInitializationMode(c), OK);
    assert_eq!(fmi2ExitInitializationMode(c), OK);
    assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), OK);
    assert_eq!(
        fmi2DoStep(c, 7.0, 0.1, 1),
        ERROR,
        "errors are still reported by status"
    );
    free(c);
    assert!(take_logs(&name).is_empty());
    // Wrong GUID without a logger: NULL, no crash.
    let c = Fmu::instantiate_raw(
        Some(&cs(&name)),
        fmi2Type_fmi2CoSimulation,
        Some(&cs("{x}")),
        None,
        &NO_LOGGER.0,
        true,
    );
    assert!(c.is_null());
}

#[test]
fn instance_names_are_kept_verbatim() {
    for name in ["with %s and %n", "ünïcödé", "a b\tc"] {
        let unique = format!("{name}-{}", unique_name(""));
        let c = Fmu::instantiate_raw(
            Some(&cs(&unique)),
            fmi2Type_fmi2CoSimulation,
            Some(&Fmu::guid()),
            None,
            &CALLBACKS.0,
            true,
        );
        assert!(!c.is_null());
        assert_eq!(fmi2DoStep(c, 0.0, 0.1, 1), ERROR);
        assert!(
            has(&take_logs(&unique), log::Level::Error, &["fmi2DoStep"]),
            "logged under '{unique}'"
        );
        free(c);
    }
    // Two instances may share a name.
    let a = Fmu::instantiate_raw(
        Some(&cs("same")),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        None,
        &CALLBACKS.0,
        false,
    );
    let b = Fmu::instantiate_raw(
        Some(&cs("same")),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        None,
        &CALLBACKS.0,
        false,
    );
    assert!(!a.is_null() && !b.is_null() && a != b);
    free(a);
    free(b);
}

/// A model that fails to instantiate: NULL, and the model's reason logged.
#[test]
fn failing_model_is_null_and_logged() {
    let name = unique_name("fail-instantiate");
    let c = Fmu::instantiate_raw(
        Some(&cs(&name)),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        None,
        &CALLBACKS.0,
        false,
    );
    assert!(c.is_null());
    let logs = take_logs(&name);
    assert!(
        has(
            &logs,
            log::Level::Error,
            &["fmi2Instantiate", "deliberate instantiate failure"]
        ),
        "{logs:?}"
    );
}
