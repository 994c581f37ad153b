//! `fmuResourceLocation` through `fmi2Instantiate` (FMI 2.0.4 section 2.1.5): every accepted
//! URI form, percent-encoded (RFC 8089) or as some importers pass it, unencoded; the layer logs
//! which directory it resolved. The resources folder is optional: a location whose directory
//! does not exist is an info message, and only a location that cannot be used warns.

mod common;

use common::*;
use std::ffi::{CStr, CString};
use std::path::{Path, PathBuf};

fn cs(s: &str) -> CString {
    CString::new(s).expect("no NUL")
}

/// Instantiates with a unique name, the right GUID and `resources`; returns (component, logs).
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
        encode(&self.dir, upper)
    }
}

/// A path percent-encoded as a URI path (everything but unreserved and '/').
fn encode(path: &Path, upper: bool) -> String {
    let mut out = String::new();
    for b in path.to_str().expect("UTF-8 temp path").bytes() {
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
    let file = ResourceDir::new();
    let not_a_dir = file.root.join("a file");
    std::fs::write(&not_a_dir, b"x").expect("temp file");
    let cases = [
        (
            format!("file://{}", encode(&not_a_dir, true)),
            format!(
                "resource location {} is not a directory",
                not_a_dir.display()
            ),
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

/// A resource directory under `name` (made unique), for the unencoded forms.
fn resource_dir_named(name: &str) -> ResourceDir {
    let root = std::env::temp_dir().join(format!(
        "{name}-{}-{}",
        std::process::id(),
        unique_name("r")
    ));
    let dir = root.join("resources");
    std::fs::create_dir_all(&dir).expect("temp dir");
    ResourceDir { root, dir }
}

/// The instance got `dir` (the demo logs what the model received), the layer said which
/// directory it resolved and how, and nothing warned.
fn assert_resolved(uri: &str, dir: &Path, how: &str) {
    let (c, logs) = with_resources(Some(&cs(uri)), true);
    assert!(!c.is_null(), "{uri}");
    free(c);
    let shown = dir.to_str().unwrap();
    assert!(
        has(&logs, log::Level::Info, &["resource directory: ", shown]),
        "{uri}: the model did not get {shown}: {logs:?}"
    );
    assert!(
        has(&logs, log::Level::Info, &["fmi2Instantiate", how, shown]),
        "{uri}: the layer did not log '{how}' {shown}: {logs:?}"
    );
    assert!(
        !logs.iter().any(|l| l.level <= log::Level::Warn),
        "{uri}: {logs:?}"
    );
}

/// RFC 8089 and the raw form some importers pass: a '%' not followed by two hex digits (the
/// URI cannot be decoded), a literal "%20" in a directory name (decodes to a path that does
/// not exist), and spaces (decoding changes nothing).
#[test]
fn unencoded_locations_resolve_to_the_raw_directory_and_say_so() {
    let percent = resource_dir_named("pathfmu raw 100% sure");
    let literal = resource_dir_named("pathfmu raw a%20b");
    let spaces = resource_dir_named("pathfmu raw a b");
    let raw = |r: &ResourceDir| format!("file://{}", r.dir.display());
    let not_encoded = "is not percent-encoded (RFC 8089); read as written: resources in";
    assert_resolved(&raw(&percent), &percent.dir, not_encoded);
    assert_resolved(&raw(&literal), &literal.dir, not_encoded);
    assert_resolved(&raw(&spaces), &spaces.dir, "resources in");
    // The same directories percent-encoded are read decoded.
    for r in [&percent, &literal, &spaces] {
        let uri = format!("file://{}", r.encoded(true));
        assert_resolved(&uri, &r.dir, "fmi2Instantiate: resources in");
    }
}

/// An FMU without resources (the importer names the extracted `resources/`, which does not
/// exist): an info message, no warning, no directory for the model.
#[test]
fn a_missing_resource_directory_is_info_not_a_warning() {
    let r = ResourceDir::new();
    let missing = r.root.join("no resources here");
    let uri = format!("file://{}", encode(&missing, true));
    let (c, logs) = with_resources(Some(&cs(&uri)), true);
    assert!(!c.is_null());
    free(c);
    assert!(
        !logs.iter().any(|l| l.level <= log::Level::Warn),
        "the resources folder is optional: {logs:?}"
    );
    assert!(
        has(
            &logs,
            log::Level::Info,
            &[
                "fmi2Instantiate: resource directory",
                missing.to_str().unwrap(),
                "does not exist; running without resources"
            ]
        ),
        "{logs:?}"
    );
    assert!(
        !logs
            .iter()
            .any(|l| l.message.starts_with("resource directory: ")),
        "nothing passed to the model: {logs:?}"
    );
}
