//! `fmi2Instantiate` (the logger sink over the importer's callback, the checks of name, type
//! and GUID, the resource location), `fmi2FreeInstance`, and the library's unload hook.
//!
//! The resources folder is optional: a location naming a directory that does not exist is an
//! info message, not a warning; only a location that cannot be used (not a local `file:` URI,
//! invalid escapes, not UTF-8, not a directory) warns.

use super::{fmu_state, text};
use crate::Status;
use crate::instance::Instance;
use crate::interface::InterfaceCell;
use crate::logger::{Logger, Sink};
use crate::model::CoSimModel;
use crate::sys::*;
use crate::uri::Resolved;
use std::ffi::{CStr, CString, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// The importer's component environment, passed back to its logger.
struct Env(*mut c_void);
// SAFETY: the pointer is only handed back to the importer's own callback, on whatever thread the
// importer calls the FMU from (FMI 2.0: the environment belongs to the importer).
unsafe impl Send for Env {}

fn make_sink(logger: fmi2CallbackLogger, env: *mut c_void, instance: &str) -> Option<Sink> {
    let log = logger?;
    let env = Env(env);
    let name = CString::new(instance.replace('\0', "")).unwrap_or_default();
    Some(Box::new(
        move |status: Status, category: &str, message: &str| {
            let cat = CString::new(category.replace('\0', "")).unwrap_or_default();
            let msg = CString::new(message.replace('\0', "?")).unwrap_or_default();
            let env = &env;
            // SAFETY: calling the importer's variadic logger with a "%s" format and one C string.
            unsafe {
                log(
                    env.0,
                    name.as_ptr(),
                    status.raw(),
                    cat.as_ptr(),
                    c"%s".as_ptr(),
                    msg.as_ptr(),
                )
            };
        },
    ))
}

/// The resource directory of `fmuResourceLocation`, logged: where the resources are (info),
/// that the FMU has none (info: the folder is optional), or why the location is unusable
/// (warning). None without a usable directory.
///
/// # Safety
/// `location` is NULL or a NUL-terminated C string.
unsafe fn resource_dir(location: fmi2String, logger: &Logger) -> Option<PathBuf> {
    // SAFETY: C string from the importer.
    let uri = match unsafe { text(location) } {
        None if location.is_null() => return None,
        None => {
            logger.warning("fmi2Instantiate: fmuResourceLocation is not valid UTF-8; no resources");
            return None;
        }
        Some(uri) => uri,
    };
    match crate::uri::resolve(uri) {
        Ok(Resolved::Dir {
            path,
            encoded: true,
        }) => {
            logger.event(&format!("fmi2Instantiate: resources in {}", path.display()));
            Some(path)
        }
        Ok(Resolved::Dir {
            path,
            encoded: false,
        }) => {
            logger.event(&format!(
                "fmi2Instantiate: fmuResourceLocation '{uri}' is not percent-encoded (RFC 8089); \
                 read as written: resources in {}",
                path.display()
            ));
            Some(path)
        }
        Ok(Resolved::Missing(path)) => {
            logger.event(&format!(
                "fmi2Instantiate: resource directory {} does not exist; running without resources",
                path.display()
            ));
            None
        }
        Ok(Resolved::NotADirectory(path)) => {
            logger.warning(&format!(
                "fmi2Instantiate: resource location {} is not a directory; no resources",
                path.display()
            ));
            None
        }
        Err(e) => {
            logger.warning(&format!("fmi2Instantiate: {e}"));
            None
        }
    }
}

/// The instance name, or why there is none that can be used.
///
/// # Safety
/// `name` is NULL or a NUL-terminated C string.
unsafe fn instance_name<'a>(name: fmi2String) -> Result<&'a str, String> {
    if name.is_null() {
        return Err("missing instance name".into());
    }
    // SAFETY: NUL-terminated C string from the importer.
    let bytes = unsafe { CStr::from_ptr(name) }.to_bytes();
    match std::str::from_utf8(bytes) {
        Ok("") => Err("missing instance name".into()),
        Ok(s) => Ok(s),
        Err(e) => {
            let at = e.valid_up_to();
            Err(format!(
                "instance name is not valid UTF-8 (byte 0x{:02x} at position {at} of {}: '{}')",
                bytes[at],
                bytes.len(),
                String::from_utf8_lossy(&bytes[..bytes.len().min(64)])
            ))
        }
    }
}

/// `fmi2Instantiate`: returns NULL (logged where a logger exists) on a wrong GUID, Model
/// Exchange, a missing instance name or a failing model. `interface` is the loaded library's
/// cell (the seven FMI arguments plus it).
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: CoSimModel>(
    interface: &InterfaceCell,
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        super::create_runtime_buffers();
        // SAFETY: non-null pointer to the importer's callback struct (valid for the instance life).
        let cb = unsafe { &*functions };
        // SAFETY: C string from the importer.
        let name = unsafe { instance_name(instanceName) };
        let iface = interface.get(M::model_info);
        // Without a usable name, the messages go out under "?".
        let sink = make_sink(
            cb.logger,
            cb.componentEnvironment,
            name.as_deref().unwrap_or("?"),
        );
        let logger = Logger::new(sink, &iface.info.log_categories, loggingOn != 0);
        let name = match name {
            Ok(n) => n,
            Err(why) => {
                logger.error(&format!("fmi2Instantiate: {why}"));
                return std::ptr::null_mut();
            }
        };
        if fmuType != fmi2Type_fmi2CoSimulation {
            logger.error(&format!(
                "fmi2Instantiate: {} supports Co-Simulation only",
                iface.info.model_identifier
            ));
            return std::ptr::null_mut();
        }
        // SAFETY: C string from the importer.
        match unsafe { text(fmuGUID) } {
            Some(g) if g == iface.guid => {}
            g => {
                logger.error(&format!(
                    "fmi2Instantiate: GUID {} does not match this FMU's {} (the modelDescription.xml and the binary differ)",
                    g.unwrap_or("(null)"),
                    iface.guid
                ));
                return std::ptr::null_mut();
            }
        }
        // SAFETY: C string from the importer.
        let resources = unsafe { resource_dir(fmuResourceLocation, &logger) };
        match Instance::<M>::new(iface, name, logger, resources) {
            Ok(inst) => Box::into_raw(Box::new(inst)).cast::<c_void>(),
            // Instance::new has logged the reason.
            Err(_) => std::ptr::null_mut(),
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// The library's unload hook (generated by [`crate::export_fmi2!`]): drops the interface the
/// loaded library kept for its instances, then runs the model's [`CoSimModel::unload`].
pub fn unload<M: CoSimModel>(interface: &InterfaceCell) {
    // The dynamic loader calls this; a panic must not unwind into it.
    let _ = catch_unwind(AssertUnwindSafe(|| interface.release()));
    let _ = catch_unwind(M::unload);
}

/// `fmi2FreeInstance`
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: pointer from our fmi2Instantiate, freed exactly once by the importer.
        let mut inst = unsafe { Box::from_raw(c.cast::<Instance<M>>()) };
        // FMI 2.0 section 2.1.6: free everything the instance allocated, FMU states included.
        fmu_state::release_all(&mut inst);
        drop(inst);
    }));
}
