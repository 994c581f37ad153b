//! The C ABI: the only module of pathfmu's FMI layer with `unsafe`.
//!
//! Every exported function goes through [`guard`] (`fmi2Instantiate` and `fmi2FreeInstance`, which
//! have no instance yet or any more, do the same themselves): null checks, conversion of C arrays
//! and strings into Rust slices and `&str`, and `catch_unwind` so that no panic ever crosses into
//! the importer (a panic becomes `fmi2Fatal`, logged, and the instance then refuses
//! everything but `fmi2FreeInstance`). [`crate::export_fmi2!`] generates the 34 `#[no_mangle]`
//! functions of an FMU crate, each a one-line forward to the generic function here, and checks
//! every signature against the bindgen types of `fmi-sys` at compile time.

#![allow(
    clippy::missing_safety_doc,
    clippy::not_unsafe_ptr_arg_deref,
    non_snake_case
)]

mod library_memory;

pub use library_memory::{LibraryAllocator, arena_bytes_used, create_runtime_buffers};

use crate::Status;
use crate::fmu_state::Snapshot;
use crate::instance::{Instance, SetValue, StatusAnswer, StatusKind};
use crate::interface::InterfaceCell;
use crate::logger::{Logger, Sink};
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;
use crate::values::Value;
use model_description::ScalarType;
use std::ffi::{CStr, CString, c_char, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Upper bound on array lengths accepted from the importer (guards against garbage counts).
pub const MAX_ARRAY: usize = 1 << 20;

const OK: fmi2Status = fmi2Status_fmi2OK;
const ERROR: fmi2Status = fmi2Status_fmi2Error;

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_string()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_string()
    }
}

/// Runs `body` on the instance behind `c` with panics caught.
pub fn guard<M: CoSimModel>(
    c: fmi2Component,
    f: Function,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    if c.is_null() {
        return ERROR;
    }
    let p = c.cast::<Instance<M>>();
    // SAFETY: a non-null fmi2Component is a pointer returned by our fmi2Instantiate and not yet
    // freed (FMI 2.0 section 2.1.5: the importer passes back what instantiate returned).
    match catch_unwind(AssertUnwindSafe(|| body(unsafe { &mut *p }))) {
        Ok(s) => s.raw(),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            // SAFETY: as above; the panicking borrow has ended.
            let inst = unsafe { &mut *p };
            catch_unwind(AssertUnwindSafe(|| inst.fatal(f, &text)))
                .map_or(fmi2Status_fmi2Fatal, |s| s.raw())
        }
    }
}

/// A slice from a C array; `n == 0` gives an empty slice whatever the pointer.
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if p.is_null() || n > MAX_ARRAY {
        None
    } else {
        // SAFETY: the importer guarantees `n` valid elements at `p` (FMI 2.0 section 2.1.7).
        Some(unsafe { std::slice::from_raw_parts(p, n) })
    }
}

/// A mutable slice from a C array.
unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if p.is_null() || n > MAX_ARRAY {
        None
    } else {
        // SAFETY: as for `slice`; the importer owns the output buffer.
        Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
    }
}

/// A `&str` from a C string (None for null or non-UTF-8).
unsafe fn text<'a>(p: *const c_char) -> Option<&'a str> {
    if p.is_null() {
        None
    } else {
        // SAFETY: the importer passes NUL-terminated strings.
        unsafe { CStr::from_ptr(p) }.to_str().ok()
    }
}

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

/// `fmi2GetTypesPlatform`
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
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
        create_runtime_buffers();
        // SAFETY: non-null pointer to the importer's callback struct (valid for the instance life).
        let cb = unsafe { &*functions };
        // SAFETY: C strings from the importer.
        let name = unsafe { text(instanceName) }.unwrap_or("");
        let iface = interface.get(M::model_info);
        let sink = make_sink(
            cb.logger,
            cb.componentEnvironment,
            if name.is_empty() { "?" } else { name },
        );
        let logger = Logger::new(sink, &iface.info.log_categories, loggingOn != 0);
        if name.is_empty() {
            logger.error("fmi2Instantiate: missing instance name");
            return std::ptr::null_mut();
        }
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
        let resources = match unsafe { text(fmuResourceLocation) } {
            None if fmuResourceLocation.is_null() => None,
            None => {
                logger.warning(
                    "fmi2Instantiate: fmuResourceLocation is not valid UTF-8; no resources",
                );
                None
            }
            Some(uri) => match crate::uri::resource_path(uri) {
                Ok(p) if p.is_dir() => Some(p),
                Ok(p) => {
                    logger.warning(&format!(
                        "fmi2Instantiate: resource directory {} does not exist",
                        p.display()
                    ));
                    None
                }
                Err(e) => {
                    logger.warning(&format!("fmi2Instantiate: {e}"));
                    None
                }
            },
        };
        match Instance::<M>::new(iface, name, logger, resources) {
            Ok(inst) => Box::into_raw(Box::new(inst)).cast::<c_void>(),
            // Instance::new has logged the reason.
            Err(_) => std::ptr::null_mut(),
        }
    }));
    r.unwrap_or(std::ptr::null_mut())
}

/// The library's unload hook (generated by [`crate::export_fmi2!`]): drops the interface the
/// loaded library kept for its instances.
pub fn unload(interface: &InterfaceCell) {
    // The dynamic loader calls this; a panic must not unwind into it.
    let _ = catch_unwind(AssertUnwindSafe(|| interface.release()));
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
        for a in std::mem::take(&mut inst.live_states) {
            // SAFETY: every address in `live_states` is a live Box<StateBox> of this instance.
            drop(unsafe { Box::from_raw(a as *mut StateBox) });
        }
        drop(inst);
    }));
}

/// `fmi2SetDebugLogging`
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    guard::<M>(c, Function::SetDebugLogging, |inst| {
        // SAFETY: array of n C strings from the importer.
        let Some(raw) = (unsafe { slice(categories, n) }) else {
            return inst.fail("fmi2SetDebugLogging: categories is NULL with nCategories > 0");
        };
        let mut names = Vec::with_capacity(raw.len());
        for &p in raw {
            // SAFETY: C string from the importer.
            match unsafe { text(p) } {
                Some(s) => names.push(s),
                None => return inst.fail("fmi2SetDebugLogging: a category is NULL or not UTF-8"),
            }
        }
        inst.set_debug_logging(on != 0, &names)
    })
}

/// `fmi2SetupExperiment`
pub fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tol_defined: fmi2Boolean,
    tol: f64,
    start: f64,
    stop_defined: fmi2Boolean,
    stop: f64,
) -> fmi2Status {
    guard::<M>(c, Function::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tol_defined != 0).then_some(tol),
            start,
            (stop_defined != 0).then_some(stop),
        )
    })
}

/// `fmi2EnterInitializationMode`
pub fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::EnterInitializationMode, |inst| {
        inst.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`
pub fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::ExitInitializationMode, |inst| {
        inst.exit_initialization_mode()
    })
}

/// `fmi2Terminate`
pub fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::Terminate, |inst| inst.terminate())
}

/// `fmi2Reset`
pub fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::Reset, |inst| inst.reset())
}

/// `fmi2GetReal` / `fmi2GetInteger` / `fmi2GetBoolean`.
pub unsafe fn get_values<M: CoSimModel, T: Copy>(
    c: fmi2Component,
    f: Function,
    t: ScalarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut T,
    conv: fn(&Value) -> T,
) -> fmi2Status {
    guard::<M>(c, f, |inst| {
        // SAFETY: importer arrays of nvr elements.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.fail(&format!(
                "{}: NULL array with nvr = {nvr} (or nvr above {MAX_ARRAY})",
                f.c_name()
            ));
        };
        inst.get(f, t, vrs, |i, v| out[i] = conv(v))
    })
}

/// Value converters for [`get_values`].
pub fn real_of(v: &Value) -> f64 {
    if let Value::Real(x) = v { *x } else { f64::NAN }
}
/// Integer converter.
pub fn integer_of(v: &Value) -> fmi2Integer {
    if let Value::Integer(x) = v { *x } else { 0 }
}
/// Boolean converter.
pub fn boolean_of(v: &Value) -> fmi2Boolean {
    if let Value::Boolean(x) = v {
        fmi2Boolean::from(*x)
    } else {
        0
    }
}

/// `fmi2GetString`
pub unsafe fn get_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    guard::<M>(c, Function::GetString, |inst| {
        // SAFETY: importer arrays of nvr elements.
        let (Some(vrs), Some(out)) = (unsafe { slice(vr, nvr) }, unsafe { slice_mut(value, nvr) })
        else {
            return inst.fail(&format!(
                "fmi2GetString: NULL array with nvr = {nvr} (or nvr above {MAX_ARRAY})"
            ));
        };
        let s = inst.get_strings(vrs);
        if s == Status::Ok {
            for (o, cs) in out.iter_mut().zip(&inst.string_out) {
                *o = cs.as_ptr();
            }
        }
        s
    })
}

/// `fmi2SetReal` / `fmi2SetInteger` / `fmi2SetBoolean`.
pub unsafe fn set_values<M: CoSimModel, T: Copy>(
    c: fmi2Component,
    f: Function,
    t: ScalarType,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const T,
    conv: fn(T) -> SetValue<'static>,
) -> fmi2Status {
    guard::<M>(c, f, |inst| {
        // SAFETY: importer arrays of nvr elements.
        let (Some(vrs), Some(vals)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.fail(&format!(
                "{}: NULL array with nvr = {nvr} (or nvr above {MAX_ARRAY})",
                f.c_name()
            ));
        };
        let vals: Vec<SetValue<'_>> = vals.iter().map(|&v| conv(v)).collect();
        inst.set(f, t, vrs, &vals)
    })
}

/// `fmi2SetString`
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    guard::<M>(c, Function::SetString, |inst| {
        // SAFETY: importer arrays of nvr elements.
        let (Some(vrs), Some(raw)) = (unsafe { slice(vr, nvr) }, unsafe { slice(value, nvr) })
        else {
            return inst.fail(&format!(
                "fmi2SetString: NULL array with nvr = {nvr} (or nvr above {MAX_ARRAY})"
            ));
        };
        let mut vals = Vec::with_capacity(raw.len());
        for (&p, &r) in raw.iter().zip(vrs) {
            if p.is_null() {
                return inst.fail(&format!(
                    "fmi2SetString: value for value reference {r} is NULL"
                ));
            }
            // SAFETY: NUL-terminated C string from the importer.
            match unsafe { CStr::from_ptr(p) }.to_str() {
                Ok(s) => vals.push(SetValue::Str(s)),
                Err(_) => {
                    return inst.fail(&format!(
                        "fmi2SetString: value for value reference {r} is not valid UTF-8"
                    ));
                }
            }
        }
        inst.set(Function::SetString, ScalarType::String, vrs, &vals)
    })
}

/// Heap box behind an `fmi2FMUstate`.
#[repr(C)]
pub struct StateBox {
    magic: u64,
    snapshot: Snapshot,
    bytes: Option<Vec<u8>>,
}

const STATE_MAGIC: u64 = 0x5041_5448_464d_5531; // "PATHFMU1"

/// Borrows an `fmi2FMUstate` of this instance (None for NULL, a freed state, or a pointer this
/// instance did not hand out).
fn state_box<'a, M: CoSimModel>(inst: &Instance<M>, s: fmi2FMUstate) -> Option<&'a mut StateBox> {
    if s.is_null() || !inst.live_states.contains(&(s as usize)) {
        return None;
    }
    // SAFETY: the address is one this instance allocated as a Box<StateBox> and has not freed
    // (tracked in `live_states`); the magic is a second check against memory corruption.
    let b = unsafe { &mut *s.cast::<StateBox>() };
    (b.magic == STATE_MAGIC).then_some(b)
}

fn store_state<M: CoSimModel>(inst: &mut Instance<M>, slot: &mut fmi2FMUstate, snapshot: Snapshot) {
    if let Some(b) = state_box(inst, *slot) {
        b.snapshot = snapshot;
        b.bytes = None;
    } else {
        let p = Box::into_raw(Box::new(StateBox {
            magic: STATE_MAGIC,
            snapshot,
            bytes: None,
        }));
        inst.live_states.push(p as usize);
        *slot = p.cast::<c_void>();
    }
}

/// Frees a state of this instance (after `state_box` accepted it).
fn drop_state<M: CoSimModel>(inst: &mut Instance<M>, s: fmi2FMUstate) {
    inst.live_states.retain(|&a| a != s as usize);
    // SAFETY: `s` was allocated by this instance as a Box<StateBox> and is freed exactly once
    // (it has just been removed from `live_states`).
    drop(unsafe { Box::from_raw(s.cast::<StateBox>()) });
}

/// `fmi2GetFMUstate`
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard::<M>(c, Function::GetFMUstate, |inst| {
        if state.is_null() {
            return inst.fail("fmi2GetFMUstate: FMUstate pointer is NULL");
        }
        match inst.snapshot() {
            Ok(snap) => {
                // SAFETY: non-null out-pointer from the importer.
                store_state(inst, unsafe { &mut *state }, snap);
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2SetFMUstate`
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    guard::<M>(c, Function::SetFMUstate, |inst| {
        if let Err(s) = inst.check(Function::SetFMUstate) {
            return s;
        }
        match state_box(inst, state) {
            Some(b) => inst.restore(&b.snapshot),
            None => {
                inst.fail("fmi2SetFMUstate: FMUstate is NULL or not a live state of this instance")
            }
        }
    })
}

/// `fmi2FreeFMUstate`
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard::<M>(c, Function::FreeFMUstate, |inst| {
        if let Err(s) = inst.check(Function::FreeFMUstate) {
            return s;
        }
        if state.is_null() {
            return inst.fail("fmi2FreeFMUstate: FMUstate pointer is NULL");
        }
        // SAFETY: non-null pointer from the importer.
        let slot = unsafe { &mut *state };
        if slot.is_null() {
            return Status::Ok;
        }
        if state_box(inst, *slot).is_none() {
            return inst.fail("fmi2FreeFMUstate: not a live state of this instance");
        }
        drop_state(inst, *slot);
        *slot = std::ptr::null_mut();
        Status::Ok
    })
}

/// `fmi2SerializedFMUstateSize`
pub unsafe fn serialized_size<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    guard::<M>(c, Function::SerializedFMUstateSize, |inst| {
        if let Err(s) = inst.check(Function::SerializedFMUstateSize) {
            return s;
        }
        let Some(b) = state_box(inst, state) else {
            return inst.fail(
                "fmi2SerializedFMUstateSize: FMUstate is NULL or not a live state of this instance",
            );
        };
        if size.is_null() {
            return inst.fail("fmi2SerializedFMUstateSize: size pointer is NULL");
        }
        let n = b.bytes.get_or_insert_with(|| b.snapshot.to_bytes()).len();
        // SAFETY: non-null out-pointer.
        unsafe { *size = n };
        Status::Ok
    })
}

/// `fmi2SerializeFMUstate`
pub unsafe fn serialize<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    out: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    guard::<M>(c, Function::SerializeFMUstate, |inst| {
        if let Err(s) = inst.check(Function::SerializeFMUstate) {
            return s;
        }
        let Some(b) = state_box(inst, state) else {
            return inst.fail(
                "fmi2SerializeFMUstate: FMUstate is NULL or not a live state of this instance",
            );
        };
        let bytes = b.bytes.get_or_insert_with(|| b.snapshot.to_bytes());
        if size < bytes.len() {
            return inst.fail(&format!(
                "fmi2SerializeFMUstate: buffer of {size} bytes, {} needed",
                bytes.len()
            ));
        }
        // SAFETY: importer buffer of `size` bytes.
        let Some(dst) = (unsafe { slice_mut(out.cast::<u8>(), bytes.len()) }) else {
            return inst.fail("fmi2SerializeFMUstate: buffer is NULL");
        };
        dst.copy_from_slice(bytes);
        Status::Ok
    })
}

/// `fmi2DeSerializeFMUstate`
pub unsafe fn deserialize<M: CoSimModel>(
    c: fmi2Component,
    bytes: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    guard::<M>(c, Function::DeSerializeFMUstate, |inst| {
        if let Err(s) = inst.check(Function::DeSerializeFMUstate) {
            return s;
        }
        if state.is_null() {
            return inst.fail("fmi2DeSerializeFMUstate: FMUstate pointer is NULL");
        }
        // SAFETY: importer buffer of `size` bytes (size may exceed MAX_ARRAY for big states).
        let data: &[u8] = if size == 0 || bytes.is_null() {
            &[]
        } else {
            unsafe { std::slice::from_raw_parts(bytes.cast::<u8>(), size) }
        };
        let iface = inst.interface();
        match Snapshot::from_bytes(data, &iface.guid, &iface.info) {
            Ok(snap) => {
                // SAFETY: non-null out-pointer.
                store_state(inst, unsafe { &mut *state }, snap);
                Status::Ok
            }
            Err(e) => inst.fail(&format!("fmi2DeSerializeFMUstate: {e}")),
        }
    })
}

/// `fmi2DoStep`
pub fn do_step<M: CoSimModel>(
    c: fmi2Component,
    t: f64,
    h: f64,
    _no_prior: fmi2Boolean,
) -> fmi2Status {
    guard::<M>(c, Function::DoStep, |inst| inst.do_step(t, h))
}

/// Functions pathfmu does not provide (capability flags false).
pub fn unsupported<M: CoSimModel>(c: fmi2Component, f: Function, why: &str) -> fmi2Status {
    guard::<M>(c, f, |inst| inst.unsupported(f, why))
}

/// `fmi2CancelStep`: never legal (no asynchronous step can be in progress).
pub fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    guard::<M>(c, Function::CancelStep, |inst| {
        match inst.check(Function::CancelStep) {
            Err(s) => s,
            Ok(()) => Status::Ok,
        }
    })
}

/// `fmi2GetStatus` / `fmi2GetRealStatus` / … : writes the answer through `write`.
pub unsafe fn get_status<M: CoSimModel, T>(
    c: fmi2Component,
    f: Function,
    kind: fmi2StatusKind,
    value: *mut T,
    write: fn(StatusAnswer) -> Option<T>,
) -> fmi2Status {
    guard::<M>(c, f, |inst| {
        if value.is_null() {
            return inst.fail(&format!("{}: value pointer is NULL", f.c_name()));
        }
        match inst.status_query(f, StatusKind::from_raw(kind)) {
            Ok(a) => match write(a) {
                Some(v) => {
                    // SAFETY: non-null out-pointer.
                    unsafe { value.write(v) };
                    Status::Ok
                }
                None => Status::Discard,
            },
            Err(s) => s,
        }
    })
}

/// Status answer → Real.
pub fn status_real(a: StatusAnswer) -> Option<f64> {
    if let StatusAnswer::Real(x) = a {
        Some(x)
    } else {
        None
    }
}
/// Status answer → Boolean.
pub fn status_boolean(a: StatusAnswer) -> Option<fmi2Boolean> {
    if let StatusAnswer::Boolean(x) = a {
        Some(fmi2Boolean::from(x))
    } else {
        None
    }
}
/// Status answer → nothing (kinds without a value of that type).
pub fn status_none<T>(_: StatusAnswer) -> Option<T> {
    None
}

/// Keeps `OK` referenced for readers of the constants above.
pub const STATUS_OK: fmi2Status = OK;
