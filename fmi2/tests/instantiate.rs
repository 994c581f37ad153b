//! `fmi2Instantiate` through the exported C ABI: GUID check, interface type, instance name,
//! callbacks, and every form of `fmuResourceLocation` (FMI 2.0.4 section 2.1.5).

mod common;

use common::*;
use std::ffi::{CStr, CString};
use std::path::PathBuf;

fn cs(s: &str) -> CString {
    CString::new(s).expect("no NUL")
}

/// Instantiates with `name`, the right GUID and `resources`; returns (component, logs).
fn with_resources(resources: Option<&CStr>, logging_on: bool) -> (fmi2Component, Vec<Rec>) {
    let name = unique_name("inst");
    let c = Fmu::instantiate_raw(
        Some(&cs(&name)),
        fmi2Type_fmi2CoSimulation,
        Some(&Fmu::guid()),
        resources,
        &CALLBACKS.0,
        logging_on,
    );
    let logs = take_logs(&name);
    (c, logs)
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

/// NULL, empty and non-UTF-8 names are all "missing" (logged under the name "?"). One test,
/// because they share that log target.
#[test]
fn missing_instance_names_are_null() {
    let bad_utf8 = CString::new(vec![0xffu8, 0xfe]).unwrap();
    for (what, name) in [
        ("NULL", None),
        ("empty", Some(cs(""))),
        ("non-UTF-8", Some(bad_utf8)),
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
        assert!(
            has(
                &take_logs("?"),
                log::Level::Error,
                &["fmi2Instantiate: missing instance name"]
            ),
            "{what}"
        );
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

/// A resource directory whose path needs percent-encoding (space, non-ASCII, percent sign).
struct ResourceDir {
    root: PathBuf,
    dir: PathBuf,
}

impl ResourceDir {
    fn new() -> ResourceDir {
        let root = std::env::temp_dir().join(format!(
            "pathfmu res ü%-{}-{}",
            std::process::id(),
            unique_name("r")
        ));
        let dir = root.join("resources");
        std::fs::create_dir_all(&dir).expect("temp dir");
        ResourceDir { root, dir }
    }

    /// The absolute path percent-encoded as a URI path (everything but unreserved and '/').
    fn encoded(&self, upper: bool) -> String {
        let mut out = String::new();
        for b in self.dir.to_str().expect("UTF-8 temp path").bytes() {
            if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
                out.push(b as char);
            } else if upper {
                out.push_str(&format!("%{b:02X}"));
            } else {
                out.push_str(&format!("%{b:02x}"));
            }
        }
        out
    }
}

impl Drop for ResourceDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.root);
    }
}

#[test]
fn resource_uri_forms_resolve_to_the_directory() {
    let r = ResourceDir::new();
    let enc = r.encoded(true);
    let plain = r.dir.to_str().unwrap().to_string();
    let forms = [
        format!("file://{enc}"),                // file:///abs/path
        format!("file:{enc}"),                  // file:/abs/path
        format!("file://localhost{enc}"),       // file://localhost/abs/path
        format!("file:/{enc}"),                 // file://abs/path (missing third slash)
        format!("file://{enc}/"),               // trailing slash
        format!("file://{}", r.encoded(false)), // lower-case escapes
    ];
    for uri in forms {
        let (c, logs) = with_resources(Some(&cs(&uri)), true);
        assert!(!c.is_null(), "{uri}");
        free(c);
        assert!(
            !logs.iter().any(|l| l.level <= log::Level::Warn),
            "{uri}: {logs:?}"
        );
        assert!(
            has(&logs, log::Level::Info, &["resource directory: ", &plain]),
            "{uri} did not resolve to {plain}: {logs:?}"
        );
    }
}

#[test]
fn unusable_resource_locations_only_warn() {
    let missing = std::env::temp_dir().join(format!("pathfmu missing-{}", unique_name("r")));
    let missing_enc = missing.to_str().unwrap().replace(' ', "%20");
    let cases = [
        (
            format!("file://{missing_enc}"),
            format!("resource directory {} does not exist", missing.display()),
        ),
        (
            "file:///tmp/%zz".to_string(),
            "invalid %-escape".to_string(),
        ),
        ("file:///tmp/%4".to_string(), "invalid %-escape".to_string()),
        (
            "file:///tmp/%ff".to_string(),
            "invalid %-escape".to_string(),
        ),
        (
            "http://example.com/resources".to_string(),
            "is not a file: URI".to_string(),
        ),
        ("".to_string(), "is not a file: URI".to_string()),
        ("/tmp".to_string(), "is not a file: URI".to_string()),
        (
            "file://host:80/x".to_string(),
            "names a remote host".to_string(),
        ),
    ];
    for (uri, warning) in cases {
        let (c, logs) = with_resources(Some(&cs(&uri)), true);
        assert!(!c.is_null(), "'{uri}' must not prevent instantiation");
        assert!(
            has(&logs, log::Level::Warn, &["fmi2Instantiate", &warning]),
            "'{uri}': {logs:?}"
        );
        assert!(
            !logs
                .iter()
                .any(|l| l.message.starts_with("resource directory: ")),
            "'{uri}' passed to the model"
        );
        // The instance works.
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        free(c);
    }
    // Not UTF-8.
    let bad = CString::new(vec![b'f', b'i', b'l', b'e', b':', 0xff]).unwrap();
    let (c, logs) = with_resources(Some(&bad), true);
    assert!(!c.is_null());
    assert!(
        has(&logs, log::Level::Warn, &["not valid UTF-8"]),
        "{logs:?}"
    );
    free(c);
}

#[test]
fn warnings_follow_logging_on() {
    let (c, logs) = with_resources(Some(&cs("http://example.com")), false);
    assert!(!c.is_null());
    assert!(
        logs.is_empty(),
        "warnings are debug output: only with loggingOn or fmi2SetDebugLogging: {logs:?}"
    );
    free(c);
}

#[test]
fn null_resource_location_is_fine() {
    let (c, logs) = with_resources(None, true);
    assert!(!c.is_null());
    assert!(
        !logs
            .iter()
            .any(|l| l.level <= log::Level::Warn || l.message.starts_with("resource directory")),
        "{logs:?}"
    );
    free(c);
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
