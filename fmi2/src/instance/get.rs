//! `fmi2GetReal`, `fmi2GetInteger`, `fmi2GetBoolean`, `fmi2GetString`, and the value-reference
//! lookup they share with `fmi2Set*`.

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::model::CoSimModel;
use crate::state_machine::{Function, MachineState};
use crate::values::Value;
use model_description::{ScalarType, Variable};
use std::ffi::CString;

/// The FMI name of a scalar type, for messages.
pub(super) fn type_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "Real",
        ScalarType::Integer => "Integer",
        ScalarType::Boolean => "Boolean",
        ScalarType::String => "String",
    }
}

impl<M: CoSimModel> Instance<M> {
    /// The declared variable of `vr` if it exists and has type `t`; else a logged `fmi2Error`.
    pub(crate) fn variable(
        &self,
        f: Function,
        vr: u32,
        t: ScalarType,
    ) -> Result<&Variable, Status> {
        match self.iface.info.variable(vr) {
            None => Err(self.fail(&format!("{}: unknown value reference {vr}", f.c_name()))),
            Some(v) if v.scalar_type != t => Err(self.fail(&format!(
                "{}: value reference {vr} ('{}') is a {}, not a {}",
                f.c_name(),
                v.name,
                type_name(v.scalar_type),
                type_name(t)
            ))),
            Some(v) => Ok(v),
        }
    }

    /// In initialization mode, lets the model update what a `fmi2Get*` should see.
    fn refresh_init_outputs(&mut self) {
        if self.state == MachineState::InitializationMode {
            let (model, values, ctx) = self.parts();
            model.initialization_outputs(values, &ctx);
        }
    }

    /// `fmi2Get*`: checks every value reference first, then calls `out(i, value)`.
    pub(crate) fn get(
        &mut self,
        f: Function,
        t: ScalarType,
        vrs: &[u32],
        mut out: impl FnMut(usize, &Value),
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        for &vr in vrs {
            if let Err(s) = self.variable(f, vr, t) {
                return s;
            }
        }
        self.refresh_init_outputs();
        for (i, &vr) in vrs.iter().enumerate() {
            let v = self.values.get(vr).expect("checked value reference");
            out(i, v);
        }
        Status::Ok
    }

    /// `fmi2GetString`: fills `string_out` with the values (pointers stay valid until the next call).
    pub(crate) fn get_strings(&mut self, vrs: &[u32]) -> Status {
        let mut strings = Vec::with_capacity(vrs.len());
        let s = self.get(Function::GetString, ScalarType::String, vrs, |_, v| {
            if let Value::String(s) = v {
                // Interior NULs cannot be set through the C API; strip defensively.
                strings.push(CString::new(s.replace('\0', "")).expect("no NUL"));
            }
        });
        if s == Status::Ok {
            self.string_out = strings;
        }
        s
    }
}
