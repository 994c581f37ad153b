//! `fmi2SetReal`, `fmi2SetInteger`, `fmi2SetBoolean`, `fmi2SetString`: every value is validated
//! (reference, type, causality/variability in this state, finiteness, declared range, Boolean
//! 0 or 1, length)
//! before any is applied, so a rejected call changes nothing; tunable parameters changed after
//! initialization are then offered to the model, which may reject the change.

#![forbid(unsafe_code)]

use super::Instance;
use crate::Status;
use crate::model::CoSimModel;
use crate::state_machine::{Function, MachineState};
use crate::values::{Value, Values};
use model_description::{Causality, ScalarType, Variable};

/// Longest string accepted by `fmi2SetString` (bytes).
pub const MAX_STRING_LEN: usize = 1 << 16;

/// A value to set, already converted from C.
pub(crate) enum SetValue<'a> {
    /// Real
    Real(f64),
    /// Integer
    Integer(i32),
    /// Boolean as the importer passed it (only `fmi2True` = 1 and `fmi2False` = 0 are
    /// accepted).
    Boolean(i32),
    /// String (UTF-8 checked by the caller)
    Str(&'a str),
}

impl SetValue<'_> {
    /// The value to store.
    fn to_value(&self) -> Value {
        match self {
            SetValue::Real(x) => Value::Real(*x),
            SetValue::Integer(i) => Value::Integer(*i),
            SetValue::Boolean(b) => Value::Boolean(*b == 1),
            SetValue::Str(s) => Value::String((*s).to_string()),
        }
    }
}

impl<M: CoSimModel> Instance<M> {
    /// `fmi2Set*`: validate all, apply all, then let the model accept or reject tunable changes.
    pub(crate) fn set(
        &mut self,
        f: Function,
        t: ScalarType,
        vrs: &[u32],
        values: &[SetValue<'_>],
    ) -> Status {
        if let Err(s) = self.check(f) {
            return s;
        }
        let initialized = self.state == MachineState::StepComplete;
        for (&vr, val) in vrs.iter().zip(values) {
            if let Err(s) = self.admissible(f, t, vr, val, initialized) {
                return s;
            }
        }
        let before = self.values.clone();
        let tunables = self.apply(vrs, values, initialized);
        self.offer_tunables(f, before, &tunables)
    }

    /// Whether `val` may be stored into `vr` now; else a logged `fmi2Error`.
    fn admissible(
        &self,
        f: Function,
        t: ScalarType,
        vr: u32,
        val: &SetValue<'_>,
        initialized: bool,
    ) -> Result<(), Status> {
        let var = self.variable(f, vr, t)?;
        if !var.settable(initialized) {
            return Err(self.fail(&format!(
                "{}: '{}' ({:?} {:?}) cannot be set in state {}",
                f.c_name(),
                var.name,
                var.causality,
                var.variability,
                self.state.name()
            )));
        }
        let x = match val {
            SetValue::Real(x) => {
                if !x.is_finite() {
                    return Err(self.fail(&format!(
                        "{}: '{}' must be finite, got {x}",
                        f.c_name(),
                        var.name
                    )));
                }
                Some(*x)
            }
            SetValue::Integer(i) => Some(f64::from(*i)),
            SetValue::Boolean(b) if *b != 0 && *b != 1 => {
                return Err(self.fail(&format!(
                    "{}: '{}' = {b} is not an fmi2Boolean: FMI 2.0 (section 2.1.2) defines only \
                     fmi2True = 1 and fmi2False = 0",
                    f.c_name(),
                    var.name
                )));
            }
            SetValue::Str(s) if s.len() > MAX_STRING_LEN => {
                return Err(self.fail(&format!(
                    "{}: '{}' is {} bytes long, at most {MAX_STRING_LEN} are accepted",
                    f.c_name(),
                    var.name,
                    s.len()
                )));
            }
            _ => None,
        };
        match x {
            Some(x) if !var.in_range(x) => Err(self.out_of_range(f, var, x)),
            _ => Ok(()),
        }
    }

    /// The logged `fmi2Error` of a value outside the declared range.
    fn out_of_range(&self, f: Function, var: &Variable, x: f64) -> Status {
        self.fail(&format!(
            "{}: '{}' = {x} is outside its declared range [{}, {}]",
            f.c_name(),
            var.name,
            var.min.map_or("-inf".into(), |m| m.to_string()),
            var.max.map_or("inf".into(), |m| m.to_string())
        ))
    }

    /// Stores the (validated) values; returns the tunable parameters changed after
    /// initialization.
    fn apply(&mut self, vrs: &[u32], values: &[SetValue<'_>], initialized: bool) -> Vec<u32> {
        let mut tunables = Vec::new();
        for (&vr, val) in vrs.iter().zip(values) {
            *self.values.get_mut(vr).expect("checked value reference") = val.to_value();
            let var = &self.iface.info.variables[vr as usize];
            if initialized && var.causality == Causality::Parameter {
                tunables.push(vr);
            }
        }
        tunables
    }

    /// Offers each changed tunable parameter to the model; the first rejection restores
    /// `before` and is a logged `fmi2Error`.
    fn offer_tunables(&mut self, f: Function, before: Values, tunables: &[u32]) -> Status {
        for &vr in tunables {
            let (model, values, ctx) = self.parts();
            if let Err(e) = model.tunable_changed(values, vr, &ctx) {
                self.values = before;
                let name = &self.iface.info.variables[vr as usize].name;
                return self.fail(&format!("{}: change of '{name}' rejected: {e}", f.c_name()));
            }
        }
        Status::Ok
    }
}
