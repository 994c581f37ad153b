//! Instance storage derived from the declaration: one slot per variable, indexed by value
//! reference, initialised from the start values.

#![forbid(unsafe_code)]

use model_description::{ModelInfo, ParamValue, ScalarType, Start};

/// The current value of one variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Real value.
    Real(f64),
    /// Integer value.
    Integer(i32),
    /// Boolean value.
    Boolean(bool),
    /// String value.
    String(String),
}

impl Value {
    /// The scalar type of the value.
    pub fn scalar_type(&self) -> ScalarType {
        match self {
            Value::Real(_) => ScalarType::Real,
            Value::Integer(_) => ScalarType::Integer,
            Value::Boolean(_) => ScalarType::Boolean,
            Value::String(_) => ScalarType::String,
        }
    }

    /// The value as a parameter-table value (strings borrowed), for
    /// [`ParamTable::apply`](model_description::ParamTable::apply).
    pub fn as_param(&self) -> ParamValue<'_> {
        match self {
            Value::Real(x) => ParamValue::Real(*x),
            Value::Integer(x) => ParamValue::Integer(*x),
            Value::Boolean(x) => ParamValue::Boolean(*x),
            Value::String(x) => ParamValue::String(x),
        }
    }
}

/// All variable values of one instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    slots: Vec<Value>,
}

impl Values {
    /// Values at their start values (calculated variables start at 0 / false / "").
    pub fn from_start(info: &ModelInfo) -> Self {
        let slots = info
            .variables
            .iter()
            .map(|v| match (&v.start, v.scalar_type) {
                (Some(Start::Real(x)), _) => Value::Real(*x),
                (Some(Start::Integer(x)), _) => Value::Integer(*x),
                (Some(Start::Boolean(x)), _) => Value::Boolean(*x),
                (Some(Start::String(x)), _) => Value::String(x.clone()),
                (None, ScalarType::Real) => Value::Real(0.0),
                (None, ScalarType::Integer) => Value::Integer(0),
                (None, ScalarType::Boolean) => Value::Boolean(false),
                (None, ScalarType::String) => Value::String(String::new()),
            })
            .collect();
        Values { slots }
    }

    /// Builds from raw slots (FMU state restore); the caller checks types against the declaration.
    pub fn from_slots(slots: Vec<Value>) -> Self {
        Values { slots }
    }

    /// All slots, in value-reference order.
    pub fn slots(&self) -> &[Value] {
        &self.slots
    }

    /// The slot of a value reference, if it exists.
    pub fn get(&self, vr: u32) -> Option<&Value> {
        self.slots.get(vr as usize)
    }

    /// Mutable slot of a value reference, if it exists.
    pub fn get_mut(&mut self, vr: u32) -> Option<&mut Value> {
        self.slots.get_mut(vr as usize)
    }

    /// The Real value of `vr`. Panics if `vr` is not a Real (a bug in the FMU crate, which the
    /// ABI layer turns into `fmi2Fatal`).
    pub fn real(&self, vr: impl Into<u32>) -> f64 {
        let vr = vr.into();
        match self.slots.get(vr as usize) {
            Some(Value::Real(x)) => *x,
            other => panic!("value reference {vr} is not a Real: {other:?}"),
        }
    }

    /// The Integer value of `vr` (panics if not an Integer).
    pub fn integer(&self, vr: impl Into<u32>) -> i32 {
        let vr = vr.into();
        match self.slots.get(vr as usize) {
            Some(Value::Integer(x)) => *x,
            other => panic!("value reference {vr} is not an Integer: {other:?}"),
        }
    }

    /// The Boolean value of `vr` (panics if not a Boolean).
    pub fn boolean(&self, vr: impl Into<u32>) -> bool {
        let vr = vr.into();
        match self.slots.get(vr as usize) {
            Some(Value::Boolean(x)) => *x,
            other => panic!("value reference {vr} is not a Boolean: {other:?}"),
        }
    }

    /// The String value of `vr` (panics if not a String).
    pub fn string(&self, vr: impl Into<u32>) -> &str {
        let vr = vr.into();
        match self.slots.get(vr as usize) {
            Some(Value::String(x)) => x,
            other => panic!("value reference {vr} is not a String: {other:?}"),
        }
    }

    /// Sets a Real computed by the model (panics if not a Real).
    pub fn set_real(&mut self, vr: impl Into<u32>, x: f64) {
        let vr = vr.into();
        match self.slots.get_mut(vr as usize) {
            Some(Value::Real(slot)) => *slot = x,
            other => panic!("value reference {vr} is not a Real: {other:?}"),
        }
    }

    /// Sets an Integer computed by the model (panics if not an Integer).
    pub fn set_integer(&mut self, vr: impl Into<u32>, x: i32) {
        let vr = vr.into();
        match self.slots.get_mut(vr as usize) {
            Some(Value::Integer(slot)) => *slot = x,
            other => panic!("value reference {vr} is not an Integer: {other:?}"),
        }
    }

    /// Sets a Boolean computed by the model (panics if not a Boolean).
    pub fn set_boolean(&mut self, vr: impl Into<u32>, x: bool) {
        let vr = vr.into();
        match self.slots.get_mut(vr as usize) {
            Some(Value::Boolean(slot)) => *slot = x,
            other => panic!("value reference {vr} is not a Boolean: {other:?}"),
        }
    }
}
