//! The heap boxes behind `fmi2FMUstate` and the six FMU-state functions. An instance accepts
//! only the boxes it handed out and has not freed (their addresses are kept in
//! `live_states`), so a stale, foreign or forged pointer is an error, never a dereference.

use super::{guard, slice_mut};
use crate::Status;
use crate::fmu_state::Snapshot;
use crate::instance::Instance;
use crate::model::CoSimModel;
use crate::state_machine::Function;
use crate::sys::*;
use std::ffi::c_void;

/// Heap box behind an `fmi2FMUstate`.
#[repr(C)]
struct StateBox {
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

/// Frees every state the instance still holds (`fmi2FreeInstance`).
pub(super) fn release_all<M: CoSimModel>(inst: &mut Instance<M>) {
    for a in std::mem::take(&mut inst.live_states) {
        // SAFETY: every address in `live_states` is a live Box<StateBox> of this instance.
        drop(unsafe { Box::from_raw(a as *mut StateBox) });
    }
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
