//! FMU states and status queries through the driver.

use super::logs::peek_logs;
use super::{Fmu, OK, function, functions};
use crate::ExportedModel;
use crate::fmu_state::Snapshot;
use crate::sys::*;
use std::ptr::null_mut;

impl<M: ExportedModel> Fmu<M> {
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`, asserting fmi2OK.
    pub fn last_successful_time(&self) -> f64 {
        let mut t = f64::NAN;
        let get = function(functions::<M>().get_real_status);
        // SAFETY: valid out-pointer.
        let s = unsafe { get(self.c(), fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
        assert_eq!(s, OK, "fmi2GetRealStatus: {:?}", peek_logs(self.name()));
        t
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`, asserting fmi2OK.
    pub fn terminated(&self) -> bool {
        let mut b: fmi2Boolean = -7;
        let get = function(functions::<M>().get_boolean_status);
        // SAFETY: valid out-pointer.
        let s = unsafe { get(self.c(), fmi2StatusKind_fmi2Terminated, &mut b) };
        assert_eq!(s, OK, "fmi2GetBooleanStatus: {:?}", peek_logs(self.name()));
        b != 0
    }

    /// `fmi2GetFMUstate` into a new state, asserting fmi2OK.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut st: fmi2FMUstate = null_mut();
        let get = function(functions::<M>().get_fmu_state);
        // SAFETY: valid out-pointer.
        let s = unsafe { get(self.c(), &mut st) };
        assert_eq!(s, OK, "fmi2GetFMUstate: {:?}", peek_logs(self.name()));
        assert!(!st.is_null());
        st
    }

    /// `fmi2FreeFMUstate`, asserting fmi2OK and that the pointer was set to NULL.
    pub fn free_state(&self, mut st: fmi2FMUstate) {
        let free = function(functions::<M>().free_fmu_state);
        // SAFETY: a state of this FMU.
        let s = unsafe { free(self.c(), &mut st) };
        assert_eq!(s, OK, "fmi2FreeFMUstate: {:?}", peek_logs(self.name()));
        assert!(st.is_null(), "fmi2FreeFMUstate must set the state to NULL");
    }

    /// The serialized bytes of `st`, asserting fmi2OK.
    pub fn serialize(&self, st: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        let size = function(functions::<M>().serialized_fmu_state_size);
        // SAFETY: valid state and out-pointer.
        let s = unsafe { size(self.c(), st, &mut n) };
        assert_eq!(
            s,
            OK,
            "fmi2SerializedFMUstateSize: {:?}",
            peek_logs(self.name())
        );
        let mut buf = vec![0u8; n];
        let serialize = function(functions::<M>().serialize_fmu_state);
        // SAFETY: buffer of n bytes.
        let s = unsafe { serialize(self.c(), st, buf.as_mut_ptr().cast::<fmi2Byte>(), n) };
        assert_eq!(s, OK, "fmi2SerializeFMUstate: {:?}", peek_logs(self.name()));
        buf
    }

    /// `fmi2DeSerializeFMUstate` of `bytes` into a new state (status, state).
    pub fn deserialize(&self, bytes: &[u8]) -> (fmi2Status, fmi2FMUstate) {
        let mut st: fmi2FMUstate = null_mut();
        let de = function(functions::<M>().deserialize_fmu_state);
        // SAFETY: buffer of bytes.len() bytes, valid out-pointer.
        let s = unsafe {
            de(
                self.c(),
                bytes.as_ptr().cast::<fmi2Byte>(),
                bytes.len(),
                &mut st,
            )
        };
        (s, st)
    }

    /// `fmi2SetFMUstate`
    pub fn set_state(&self, st: fmi2FMUstate) -> fmi2Status {
        let set = function(functions::<M>().set_fmu_state);
        // SAFETY: a state of this FMU (or NULL, which the layer rejects).
        unsafe { set(self.c(), st) }
    }

    /// The complete observable state (machine state, clock, values, model state) through
    /// get → serialize → parse; None when `fmi2GetFMUstate` is refused (e.g. in fatal).
    /// Does not log on success.
    pub fn snapshot(&self) -> Option<Snapshot> {
        let mut st: fmi2FMUstate = null_mut();
        let get = function(functions::<M>().get_fmu_state);
        // SAFETY: valid out-pointer.
        if unsafe { get(self.c(), &mut st) } != OK {
            return None;
        }
        let bytes = self.serialize(st);
        self.free_state(st);
        let iface = self.interface();
        Some(Snapshot::from_bytes(&bytes, &iface.guid, &iface.info).expect("own bytes parse"))
    }
}
