//! Logging through the importer's callback: `fmi2SetDebugLogging` (nCategories = 0 means all,
//! unknown categories are errors), debug/info only when enabled, errors always, the status →
//! level mapping, and `%` in messages passed verbatim (the callback's message is a printf
//! format; the layer must pass `"%s"` and the text as its argument).
//!
//! The callback is fmi-sys's C trampoline, which formats with vsnprintf like an importer.

mod common;

use common::*;
use std::ffi::CString;
use std::ptr::null;

fn set_debug_logging(f: &Fmu, on: bool, categories: &[&str]) -> fmi2Status {
    let owned: Vec<CString> = categories
        .iter()
        .map(|c| CString::new(*c).unwrap())
        .collect();
    let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
    let p = if ptrs.is_empty() {
        null()
    } else {
        ptrs.as_ptr()
    };
    // SAFETY: an array of `categories.len()` C strings (NULL when empty).
    unsafe { fmi2SetDebugLogging(f.c(), i32::from(on), ptrs.len(), p) }
}

/// The logCalls message of fmi2SetupExperiment (status fmi2OK → Info).
fn logs_calls(f: &Fmu) -> bool {
    assert_eq!(f.setup(0.0, None), OK);
    has(
        &f.logs(),
        log::Level::Info,
        &["fmi2SetupExperiment: startTime 0"],
    )
}

/// The logStatusDiscard message of an unavailable status kind (fmi2Discard → Trace).
fn logs_discards(f: &Fmu) -> bool {
    let mut s: fmi2Status = 0;
    // SAFETY: valid out-pointer.
    assert_eq!(
        unsafe { fmi2GetStatus(f.c(), fmi2StatusKind_fmi2DoStepStatus, &mut s) },
        DISCARD
    );
    has(
        &f.logs(),
        log::Level::Trace,
        &["fmi2GetStatus", "not available"],
    )
}

/// An error (always logged): a step with a wrong communication point.
fn logs_errors(f: &Fmu) -> bool {
    assert_eq!(f.step(123.0, 0.1), ERROR);
    has(&f.logs(), log::Level::Error, &["fmi2DoStep", "123"])
}

/// An initialized instance (so that status queries are allowed) with `logging_on`.
fn fmu(logging_on: bool) -> Fmu {
    let f = Fmu::with("log", logging_on, None);
    f.init();
    f.clear_logs();
    f
}

#[test]
fn logging_on_at_instantiation_enables_every_category() {
    let f = Fmu::with("log", true, None);
    assert!(logs_calls(&f));
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert!(logs_discards(&f));
    assert!(logs_errors(&f));
}

#[test]
fn logging_off_keeps_only_errors() {
    let f = Fmu::with("log", false, None);
    assert!(!logs_calls(&f));
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert!(!logs_discards(&f));
    assert!(logs_errors(&f), "errors are always logged");
    assert!(f.logs().is_empty());
}

#[test]
fn zero_categories_switch_all_on_and_off() {
    let f = Fmu::with("log", false, None);
    assert_eq!(set_debug_logging(&f, true, &[]), OK);
    assert!(logs_calls(&f));
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert!(logs_discards(&f));
    assert_eq!(set_debug_logging(&f, false, &[]), OK);
    assert!(!logs_discards(&f));
    assert!(
        logs_errors(&f),
        "errors are logged even with every category off"
    );
}

#[test]
fn single_categories() {
    let f = fmu(false);
    assert_eq!(set_debug_logging(&f, true, &["logStatusDiscard"]), OK);
    assert!(logs_discards(&f));
    assert_eq!(f.reset(), OK);
    assert!(!logs_calls(&f), "logCalls still off");
    assert_eq!(set_debug_logging(&f, true, &["logCalls"]), OK);
    assert_eq!(f.reset(), OK);
    assert!(logs_calls(&f));
    assert_eq!(
        set_debug_logging(&f, false, &["logCalls", "logStatusDiscard"]),
        OK
    );
    assert_eq!(f.reset(), OK);
    assert!(!logs_calls(&f));
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert!(!logs_discards(&f));
    // The model's own category is declared and accepted.
    assert_eq!(set_debug_logging(&f, true, &["logDemo"]), OK);
}

#[test]
fn unknown_categories_are_errors_and_change_nothing() {
    let f = fmu(false);
    assert_eq!(
        set_debug_logging(&f, true, &["logCalls", "noSuchCategory"]),
        ERROR
    );
    let errors = f.errors();
    assert!(
        errors
            .iter()
            .any(|e| e.contains("unknown log category 'noSuchCategory'")
                && e.contains("logStatusDiscard")),
        "names the unknown one and lists the declared ones: {errors:?}"
    );
    assert_eq!(f.reset(), OK);
    assert!(
        !logs_calls(&f),
        "logCalls (listed before the unknown one) was not enabled"
    );
    assert_eq!(set_debug_logging(&f, true, &[""]), ERROR);
    assert_eq!(
        set_debug_logging(&f, true, &["logcalls"]),
        ERROR,
        "names are case-sensitive"
    );
}

#[test]
fn null_categories_are_errors() {
    let f = fmu(false);
    let list = [c"logCalls".as_ptr(), null()];
    // SAFETY: a NULL array with n > 0 and an array with a NULL entry; the layer must check.
    unsafe {
        assert_eq!(fmi2SetDebugLogging(f.c(), 1, 3, null()), ERROR);
        assert_eq!(fmi2SetDebugLogging(f.c(), 1, 2, list.as_ptr()), ERROR);
    }
    let errors = f.errors();
    assert!(
        has_text(&errors, "categories is NULL with nCategories > 0"),
        "{errors:?}"
    );
    assert!(
        has_text(&errors, "a category is NULL or not UTF-8"),
        "{errors:?}"
    );
}

fn has_text(messages: &[String], text: &str) -> bool {
    messages.iter().any(|m| m.contains(text))
}

#[test]
fn status_maps_to_level() {
    // Warning: an unusable resource location at instantiation.
    let (name, c) = {
        let name = unique_name("log-warn");
        let cname = CString::new(name.clone()).unwrap();
        let c = Fmu::instantiate_raw(
            Some(&cname),
            fmi2Type_fmi2CoSimulation,
            Some(&Fmu::guid()),
            Some(c"http://nowhere"),
            &CALLBACKS.0,
            true,
        );
        (name, c)
    };
    assert!(has(
        &take_logs(&name),
        log::Level::Warn,
        &["not a file: URI"]
    ));
    // SAFETY: our instance.
    unsafe { fmi2FreeInstance(c) };
    // OK → Info, Discard → Trace, Error → Error, Fatal → Error.
    let f = Fmu::with("log", true, None);
    assert!(logs_calls(&f));
    assert_eq!(f.enter_init(), OK);
    assert_eq!(f.exit_init(), OK);
    assert!(logs_discards(&f));
    assert!(logs_errors(&f));
    let g = Fmu::with("log", false, None);
    assert_eq!(g.set_real(PANIC_AT, 0.0), OK);
    g.init();
    assert_eq!(g.step(0.0, 0.1), FATAL);
    assert!(
        has(&g.logs(), log::Level::Error, &["internal error (panic)"]),
        "fatal logged with logging off"
    );
}

/// Text that would be printf directives reaches the importer verbatim: the layer passes
/// `"%s"` as the format. (If it passed the text as the format, vsnprintf would read missing
/// arguments for `%s`/`%n` and crash or print garbage.)
#[test]
fn percent_signs_are_passed_verbatim() {
    let nasty = "%s%n%x%d%%%p%99999999s%";
    // A GUID echoed in an error message.
    let name = unique_name("log-pct");
    let cname = CString::new(name.clone()).unwrap();
    let g = CString::new(nasty).unwrap();
    let c = Fmu::instantiate_raw(
        Some(&cname),
        fmi2Type_fmi2CoSimulation,
        Some(&g),
        None,
        &CALLBACKS.0,
        false,
    );
    assert!(c.is_null());
    assert!(has(
        &take_logs(&name),
        log::Level::Error,
        &[&format!("GUID {nasty} does not match")]
    ));
    // An unknown category name echoed in an error message.
    let f = fmu(false);
    assert_eq!(set_debug_logging(&f, true, &[nasty]), ERROR);
    assert!(has_text(
        &f.errors(),
        &format!("unknown log category '{nasty}'")
    ));
    // A resource location echoed in a warning.
    let name = unique_name("log-pct");
    let cname = CString::new(name.clone()).unwrap();
    let uri = CString::new(format!("x{nasty}")).unwrap();
    let c = Fmu::instantiate_raw(
        Some(&cname),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        Some(&uri),
        &CALLBACKS.0,
        true,
    );
    assert!(!c.is_null());
    assert!(has(
        &take_logs(&name),
        log::Level::Warn,
        &[&format!("'x{nasty}' is not a file: URI")]
    ));
    // SAFETY: our instance.
    unsafe { fmi2FreeInstance(c) };
}
