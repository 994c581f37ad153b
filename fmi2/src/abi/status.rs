//! `fmi2GetStatus`, `fmi2GetRealStatus`, `fmi2GetIntegerStatus`, `fmi2GetBooleanStatus`,
//! `fmi2GetStringStatus`: the answer (if the kind has one of that type) through the
//! importer's out-pointer.

use super::guard;
use crate::Status;
use crate::instance::{StatusAnswer, StatusKind};
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;

/// A status query of function `f`; writes the answer through `write`.
unsafe fn get_status_of<M: CoSimModel, T>(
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

fn status_real(a: StatusAnswer) -> Option<f64> {
    if let StatusAnswer::Real(x) = a {
        Some(x)
    } else {
        None
    }
}

fn status_boolean(a: StatusAnswer) -> Option<fmi2Boolean> {
    if let StatusAnswer::Boolean(x) = a {
        Some(fmi2Boolean::from(x))
    } else {
        None
    }
}

/// Kinds without a value of that type.
fn status_none<T>(_: StatusAnswer) -> Option<T> {
    None
}

/// `fmi2GetStatus`
pub unsafe fn get_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    let f = Function::GetStatus;
    // SAFETY: the importer's out-pointer, checked there.
    unsafe { get_status_of::<M, fmi2Status>(c, f, s, value, status_none) }
}

/// `fmi2GetRealStatus`
pub unsafe fn get_real_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    let f = Function::GetRealStatus;
    // SAFETY: the importer's out-pointer, checked there.
    unsafe { get_status_of::<M, fmi2Real>(c, f, s, value, status_real) }
}

/// `fmi2GetIntegerStatus`
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let f = Function::GetIntegerStatus;
    // SAFETY: the importer's out-pointer, checked there.
    unsafe { get_status_of::<M, fmi2Integer>(c, f, s, value, status_none) }
}

/// `fmi2GetBooleanStatus`
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let f = Function::GetBooleanStatus;
    // SAFETY: the importer's out-pointer, checked there.
    unsafe { get_status_of::<M, fmi2Boolean>(c, f, s, value, status_boolean) }
}

/// `fmi2GetStringStatus`
pub unsafe fn get_string_status<M: CoSimModel>(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    let f = Function::GetStringStatus;
    // SAFETY: the importer's out-pointer, checked there.
    unsafe { get_status_of::<M, fmi2String>(c, f, s, value, status_none) }
}
