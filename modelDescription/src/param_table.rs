//! Parameter tables: each parameter of an FMU written once, as one entry over a field of the
//! model's parameter struct.
//!
//! An entry ([`Param`], usually written with [`param!`](crate::param)) holds the FMU name, the
//! unit, the declared range, the description and the field (a getter/setter pair). From a
//! [`ParamTable`] derive:
//! - the declaration: one [`Variable`] per entry, its start value read from the struct's
//!   `Default` ([`ParamTable::variables`]);
//! - the value→struct mapping at initialization, which also checks each value against the
//!   declared range ([`ParamTable::apply`]), so the ranges the FMU accepts are the declared ones
//!   by construction (`fmi2Set*` refuses values outside them with the same bounds).
//!
//! The struct itself (e.g. `vehicle::PlantParams`) knows nothing of FMI. A table occupies one
//! contiguous block of value references starting at [`ParamTable::first_vr`]; an FMU may have
//! several tables (e.g. one per block). [`ModelInfo::new`](crate::ModelInfo::new) refuses a
//! declaration in which a block is not where its table says (value reference = index).

use crate::variable::{ScalarType, Start, Variable};
use std::fmt;

/// A parameter's current value as the FMU holds it (strings borrowed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParamValue<'a> {
    /// Real value.
    Real(f64),
    /// Integer value.
    Integer(i32),
    /// Boolean value.
    Boolean(bool),
    /// String value.
    String(&'a str),
}

impl ParamValue<'_> {
    /// The scalar type of the value.
    pub fn scalar_type(&self) -> ScalarType {
        match self {
            ParamValue::Real(_) => ScalarType::Real,
            ParamValue::Integer(_) => ScalarType::Integer,
            ParamValue::Boolean(_) => ScalarType::Boolean,
            ParamValue::String(_) => ScalarType::String,
        }
    }
}

/// How an entry reads and writes its struct field. Setters that convert (an integer code to an
/// enum, a string to a type) return the conversion's error, which names the parameter.
pub enum Access<S> {
    /// An `f64` field.
    Real {
        /// Reads the field.
        get: fn(&S) -> f64,
        /// Writes the field.
        set: fn(&mut S, f64),
    },
    /// A field converted from and to `i32`.
    Integer {
        /// Reads the field as its integer code.
        get: fn(&S) -> i32,
        /// Writes the field from its integer code.
        set: fn(&mut S, i32) -> Result<(), String>,
    },
    /// A `bool` field.
    Boolean {
        /// Reads the field.
        get: fn(&S) -> bool,
        /// Writes the field.
        set: fn(&mut S, bool),
    },
    /// A field converted from and to a string.
    String {
        /// Reads the field as a string.
        get: fn(&S) -> String,
        /// Writes the field from a string.
        set: fn(&mut S, &str) -> Result<(), String>,
    },
}

/// One parameter: FMU name, unit, declared range, description and the struct field.
pub struct Param<S> {
    /// FMU variable name (a contract).
    pub name: &'static str,
    /// Unit (Real parameters; one of [`crate::units::UNITS`]).
    pub unit: Option<&'static str>,
    /// Declared `[min, max]` (Real and Integer); values outside are refused by `fmi2Set*` and by
    /// [`ParamTable::apply`].
    pub range: Option<(f64, f64)>,
    /// Description in the XML (what it is, sign convention, equation reference).
    pub description: &'static str,
    /// The struct field.
    pub access: Access<S>,
}

/// A value that the table refused, or a value of the wrong type (a bug of the FMU crate).
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterError {
    /// FMU name of the parameter.
    pub name: &'static str,
    /// What is wrong, with the value seen.
    pub message: String,
}

impl fmt::Display for ParameterError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ParameterError {}

fn scalar_name(t: ScalarType) -> &'static str {
    match t {
        ScalarType::Real => "Real",
        ScalarType::Integer => "Integer",
        ScalarType::Boolean => "Boolean",
        ScalarType::String => "String",
    }
}

impl<S> Param<S> {
    /// The scalar type of the parameter.
    pub fn scalar_type(&self) -> ScalarType {
        match self.access {
            Access::Real { .. } => ScalarType::Real,
            Access::Integer { .. } => ScalarType::Integer,
            Access::Boolean { .. } => ScalarType::Boolean,
            Access::String { .. } => ScalarType::String,
        }
    }

    /// The field's value in `s`, as a start value.
    pub fn value_in(&self, s: &S) -> Start {
        match &self.access {
            Access::Real { get, .. } => Start::Real(get(s)),
            Access::Integer { get, .. } => Start::Integer(get(s)),
            Access::Boolean { get, .. } => Start::Boolean(get(s)),
            Access::String { get, .. } => Start::String(get(s)),
        }
    }

    /// The declared variable (value reference `vr`), its start value the field's value in
    /// `defaults`.
    pub fn variable(&self, defaults: &S, vr: u32) -> Variable {
        let (name, desc) = (self.name, self.description);
        let mut v = match self.value_in(defaults) {
            Start::Real(x) => Variable::parameter(name, x, self.unit.unwrap_or("1"), desc),
            Start::Integer(x) => Variable::parameter_integer(name, x, desc),
            Start::Boolean(x) => Variable::parameter_boolean(name, x, desc),
            Start::String(x) => Variable::parameter_string(name, &x, desc),
        };
        if let Some((lo, hi)) = self.range {
            v = v.range(lo, hi);
        }
        v.value_reference = vr;
        v
    }

    /// Whether `x` lies in the declared range (always true without one).
    pub fn in_range(&self, x: f64) -> bool {
        self.range.is_none_or(|(lo, hi)| lo <= x && x <= hi)
    }

    fn refuse(&self, message: String) -> ParameterError {
        ParameterError {
            name: self.name,
            message,
        }
    }

    fn check_range(&self, x: f64, shown: &dyn fmt::Display) -> Result<(), ParameterError> {
        if !x.is_finite() {
            return Err(self.refuse(format!(
                "parameter `{}` = {shown} is invalid: must be finite",
                self.name
            )));
        }
        match self.range {
            Some((lo, hi)) if !self.in_range(x) => Err(self.refuse(format!(
                "parameter `{}` = {shown} is outside its declared range [{lo}, {hi}]",
                self.name
            ))),
            _ => Ok(()),
        }
    }

    /// Writes `value` into the field of `s` after checking its type, finiteness and declared
    /// range. On error `s` is unchanged.
    pub fn set(&self, s: &mut S, value: ParamValue<'_>) -> Result<(), ParameterError> {
        let wrong_type = || {
            self.refuse(format!(
                "parameter `{}`: the table says {}, the value is of type {} (declaration and table disagree)",
                self.name,
                scalar_name(self.scalar_type()),
                scalar_name(value.scalar_type())
            ))
        };
        match (&self.access, value) {
            (Access::Real { set, .. }, ParamValue::Real(x)) => {
                self.check_range(x, &x)?;
                set(s, x);
            }
            (Access::Integer { set, .. }, ParamValue::Integer(x)) => {
                self.check_range(f64::from(x), &x)?;
                set(s, x).map_err(|e| self.refuse(e))?;
            }
            (Access::Boolean { set, .. }, ParamValue::Boolean(x)) => set(s, x),
            (Access::String { set, .. }, ParamValue::String(x)) => {
                set(s, x).map_err(|e| self.refuse(e))?;
            }
            _ => return Err(wrong_type()),
        }
        Ok(())
    }
}

/// The parameters of one FMU (or one block of them): entries in value-reference order from
/// `first_vr` on.
pub struct ParamTable<S: 'static> {
    first_vr: u32,
    params: &'static [Param<S>],
}

impl<S: 'static> ParamTable<S> {
    /// A table whose entries get the value references `first_vr`, `first_vr + 1`, ….
    pub const fn new(first_vr: u32, params: &'static [Param<S>]) -> Self {
        ParamTable { first_vr, params }
    }

    /// Value reference of the first entry.
    pub const fn first_vr(&self) -> u32 {
        self.first_vr
    }

    /// The entries, in value-reference order.
    pub const fn params(&self) -> &'static [Param<S>] {
        self.params
    }

    /// Value reference of the entry at `index`.
    pub fn vr(&self, index: usize) -> u32 {
        self.first_vr + index as u32
    }

    /// The entries with their value references.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &'static Param<S>)> + '_ {
        self.params.iter().enumerate().map(|(i, p)| (self.vr(i), p))
    }

    /// The entry named `name` and its value reference.
    pub fn by_name(&self, name: &str) -> Option<(u32, &'static Param<S>)> {
        self.iter().find(|(_, p)| p.name == name)
    }

    /// The declared variables, with value references set; start values from `defaults`.
    pub fn variables(&self, defaults: &S) -> Vec<Variable> {
        self.iter()
            .map(|(vr, p)| p.variable(defaults, vr))
            .collect()
    }

    /// Writes every entry's value into `target`: `value(vr)` gives the FMU's current value of a
    /// value reference. Each value is checked as in [`Param::set`]; the first refused one is the
    /// error (`target` then holds the entries before it).
    pub fn apply<'v>(
        &self,
        target: &mut S,
        value: impl Fn(u32) -> Option<ParamValue<'v>>,
    ) -> Result<(), ParameterError> {
        for (vr, p) in self.iter() {
            let x = value(vr).ok_or_else(|| {
                p.refuse(format!(
                    "parameter `{}`: value reference {vr} does not exist (declaration and table disagree)",
                    p.name
                ))
            })?;
            p.set(target, x)?;
        }
        Ok(())
    }
}

/// One [`Param`] entry over a field of the parameter struct (nested fields as `tyre.lky`).
///
/// - `param!(Real "name" => field, "unit", [min, max], "description")`: an `f64` field;
/// - `param!(Integer "name" => field, [min, max], "description")`: a field with
///   `From<Field> for i32` and `TryFrom<i32> for Field` (the error names the parameter);
/// - `param!(Boolean "name" => field, "description")`: a `bool` field;
/// - `param!(String "name" => field, "description")`: a field with `Display` and
///   `TryFrom<&str>`.
///
/// ```
/// use model_description::param_table::ParamTable;
/// #[derive(Default)]
/// struct Gains { k: f64, order: i32, on: bool }
/// const TABLE: ParamTable<Gains> = ParamTable::new(3, &[
///     model_description::param!(Real "k" => k, "1", [0.0, 10.0], "gain"),
///     model_description::param!(Integer "order" => order, [1, 4], "filter order"),
///     model_description::param!(Boolean "on" => on, "switch"),
/// ]);
/// let vars = TABLE.variables(&Gains::default());
/// assert_eq!((vars[1].name.as_str(), vars[1].value_reference), ("order", 4));
/// ```
#[macro_export]
macro_rules! param {
    (Real $name:literal => $($field:ident).+, $unit:literal, [$min:expr, $max:expr], $desc:expr) => {
        $crate::param_table::Param {
            name: $name,
            unit: ::core::option::Option::Some($unit),
            range: ::core::option::Option::Some(($min, $max)),
            description: $desc,
            access: $crate::param_table::Access::Real {
                get: |s| s.$($field).+,
                set: |s, x| s.$($field).+ = x,
            },
        }
    };
    (Integer $name:literal => $($field:ident).+, [$min:expr, $max:expr], $desc:expr) => {
        $crate::param_table::Param {
            name: $name,
            unit: ::core::option::Option::None,
            range: ::core::option::Option::Some(($min as f64, $max as f64)),
            description: $desc,
            access: $crate::param_table::Access::Integer {
                get: |s| ::core::convert::From::from(s.$($field).+),
                set: |s, x| {
                    s.$($field).+ = ::core::convert::TryFrom::try_from(x)
                        .map_err(|e| ::std::string::ToString::to_string(&e))?;
                    ::core::result::Result::Ok(())
                },
            },
        }
    };
    (Boolean $name:literal => $($field:ident).+, $desc:expr) => {
        $crate::param_table::Param {
            name: $name,
            unit: ::core::option::Option::None,
            range: ::core::option::Option::None,
            description: $desc,
            access: $crate::param_table::Access::Boolean {
                get: |s| s.$($field).+,
                set: |s, x| s.$($field).+ = x,
            },
        }
    };
    (String $name:literal => $($field:ident).+, $desc:expr) => {
        $crate::param_table::Param {
            name: $name,
            unit: ::core::option::Option::None,
            range: ::core::option::Option::None,
            description: $desc,
            access: $crate::param_table::Access::String {
                get: |s| ::std::string::ToString::to_string(&s.$($field).+),
                set: |s, x| {
                    s.$($field).+ = ::core::convert::TryFrom::try_from(x)
                        .map_err(|e| ::std::string::ToString::to_string(&e))?;
                    ::core::result::Result::Ok(())
                },
            },
        }
    };
}
