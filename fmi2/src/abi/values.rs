//! `fmi2GetReal` … `fmi2GetString` and `fmi2SetReal` … `fmi2SetString`: the C arrays become
//! slices (NULL with a non-zero count, or a count above [`MAX_ARRAY`], is an error) and C
//! strings `&str` (NULL or non-UTF-8 is an error naming the value reference).

use super::{MAX_ARRAY, guard, slice, slice_mut};
use crate::Status;
use crate::instance::SetValue;
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;
use crate::values::Value;
use model_description::ScalarType;
use std::ffi::CStr;

/// `fmi2GetReal` / `fmi2GetInteger` / `fmi2GetBoolean`.
unsafe fn get_values<M: CoSimModel, T: Copy>(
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

fn real_of(v: &Value) -> f64 {
    if let Value::Real(x) = v { *x } else { f64::NAN }
}

fn integer_of(v: &Value) -> fmi2Integer {
    if let Value::Integer(x) = v { *x } else { 0 }
}

fn boolean_of(v: &Value) -> fmi2Boolean {
    if let Value::Boolean(x) = v {
        fmi2Boolean::from(*x)
    } else {
        0
    }
}

/// `fmi2GetReal`
pub unsafe fn get_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    let (f, t) = (Function::GetReal, ScalarType::Real);
    // SAFETY: the importer's arrays, checked there.
    unsafe { get_values::<M, fmi2Real>(c, f, t, vr, nvr, value, real_of) }
}

/// `fmi2GetInteger`
pub unsafe fn get_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    let (f, t) = (Function::GetInteger, ScalarType::Integer);
    // SAFETY: the importer's arrays, checked there.
    unsafe { get_values::<M, fmi2Integer>(c, f, t, vr, nvr, value, integer_of) }
}

/// `fmi2GetBoolean`
pub unsafe fn get_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    let (f, t) = (Function::GetBoolean, ScalarType::Boolean);
    // SAFETY: the importer's arrays, checked there.
    unsafe { get_values::<M, fmi2Boolean>(c, f, t, vr, nvr, value, boolean_of) }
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
unsafe fn set_values<M: CoSimModel, T: Copy>(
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

/// `fmi2SetReal`
pub unsafe fn set_real<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    let (f, t) = (Function::SetReal, ScalarType::Real);
    // SAFETY: the importer's arrays, checked there.
    unsafe { set_values::<M, fmi2Real>(c, f, t, vr, nvr, value, SetValue::Real) }
}

/// `fmi2SetInteger`
pub unsafe fn set_integer<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    let (f, t) = (Function::SetInteger, ScalarType::Integer);
    // SAFETY: the importer's arrays, checked there.
    unsafe { set_values::<M, fmi2Integer>(c, f, t, vr, nvr, value, SetValue::Integer) }
}

/// `fmi2SetBoolean`
pub unsafe fn set_boolean<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    let (f, t) = (Function::SetBoolean, ScalarType::Boolean);
    // SAFETY: the importer's arrays, checked there.
    unsafe { set_values::<M, fmi2Boolean>(c, f, t, vr, nvr, value, SetValue::Boolean) }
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
