//! `fmi2Get*` / `fmi2Set*` through the driver: arrays by value reference, single values by
//! value reference or name.

use super::logs::peek_logs;
use super::{Fmu, OK, Var, function, functions};
use crate::ExportedModel;
use crate::sys::*;
use std::ffi::{CStr, CString};
use std::ptr::null;

impl<M: ExportedModel> Fmu<M> {
    /// `fmi2GetReal` of `vrs` (status, values; NaN where nothing was written).
    pub fn get_reals(&self, vrs: &[u32]) -> (fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vrs.len()];
        let get = function(functions::<M>().get_real);
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { get(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Real, asserting fmi2OK.
    pub fn real(&self, v: impl Var) -> f64 {
        let vr = self.vr(v);
        let (s, x) = self.get_reals(&[vr]);
        assert_eq!(s, OK, "fmi2GetReal({vr}): {:?}", peek_logs(self.name()));
        x[0]
    }
    /// `fmi2GetInteger` of `vrs` (status, values; i32::MIN where nothing was written).
    pub fn get_integers(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![i32::MIN; vrs.len()];
        let get = function(functions::<M>().get_integer);
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { get(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// One Integer, asserting fmi2OK.
    pub fn integer(&self, v: impl Var) -> i32 {
        let vr = self.vr(v);
        let (s, x) = self.get_integers(&[vr]);
        assert_eq!(s, OK, "fmi2GetInteger({vr}): {:?}", peek_logs(self.name()));
        x[0]
    }
    /// `fmi2GetBoolean` of `vrs` (status, raw fmi2Boolean values; -7 where nothing was
    /// written).
    pub fn get_booleans(&self, vrs: &[u32]) -> (fmi2Status, Vec<i32>) {
        let mut out = vec![-7; vrs.len()];
        let get = function(functions::<M>().get_boolean);
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { get(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        (s, out)
    }
    /// Strings (copied out of the FMU's buffers); None for a NULL pointer.
    pub fn get_strings(&self, vrs: &[u32]) -> (fmi2Status, Vec<Option<String>>) {
        let mut out: Vec<fmi2String> = vec![null(); vrs.len()];
        let get = function(functions::<M>().get_string);
        // SAFETY: arrays of vrs.len() elements.
        let s = unsafe { get(self.c(), vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        let strings = out
            .iter()
            // SAFETY: NUL-terminated strings owned by the FMU until its next call.
            .map(|&p| {
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
            })
            .collect();
        (s, strings)
    }

    /// `fmi2SetReal` of `vrs` to `xs`.
    pub fn set_reals(&self, vrs: &[u32], xs: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        let set = function(functions::<M>().set_real);
        // SAFETY: arrays of vrs.len() elements.
        unsafe { set(self.c(), vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    /// `fmi2SetReal` of one variable.
    pub fn set_real(&self, v: impl Var, x: f64) -> fmi2Status {
        self.set_reals(&[self.vr(v)], &[x])
    }
    /// `fmi2SetInteger` of `vrs` to `xs`.
    pub fn set_integers(&self, vrs: &[u32], xs: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        let set = function(functions::<M>().set_integer);
        // SAFETY: arrays of vrs.len() elements.
        unsafe { set(self.c(), vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    /// `fmi2SetInteger` of one variable.
    pub fn set_integer(&self, v: impl Var, x: i32) -> fmi2Status {
        self.set_integers(&[self.vr(v)], &[x])
    }
    /// `fmi2SetBoolean` of `vrs` to the raw fmi2Boolean values `xs`.
    pub fn set_booleans(&self, vrs: &[u32], xs: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        let set = function(functions::<M>().set_boolean);
        // SAFETY: arrays of vrs.len() elements.
        unsafe { set(self.c(), vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }
    /// Sets strings given as raw bytes (need not be UTF-8; must not contain NUL).
    pub fn set_strings_bytes(&self, vrs: &[u32], xs: &[&[u8]]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        let owned: Vec<CString> = xs
            .iter()
            .map(|b| CString::new(b.to_vec()).expect("no NUL"))
            .collect();
        let ptrs: Vec<fmi2String> = owned.iter().map(|c| c.as_ptr()).collect();
        let set = function(functions::<M>().set_string);
        // SAFETY: arrays of vrs.len() elements; strings live until after the call.
        unsafe { set(self.c(), vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) }
    }
    /// `fmi2SetString` of one variable.
    pub fn set_string(&self, v: impl Var, s: &str) -> fmi2Status {
        self.set_strings_bytes(&[self.vr(v)], &[s.as_bytes()])
    }
}
