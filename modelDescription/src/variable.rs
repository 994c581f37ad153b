//! One FMI 2.0 scalar variable: its type, causality, variability, initial, start, unit and range.

/// The FMI 2.0 scalar types pathfmu uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ScalarType {
    /// `fmi2Real` (f64).
    Real,
    /// `fmi2Integer` (i32).
    Integer,
    /// `fmi2Boolean` (i32 0/1 in C, bool here).
    Boolean,
    /// `fmi2String` (UTF-8 here).
    String,
}

/// FMI 2.0 causality (standard section 2.2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Causality {
    /// Independent parameter, set by the environment.
    Parameter,
    /// Computed by the FMU from parameters during initialization.
    CalculatedParameter,
    /// Input, set by the environment.
    Input,
    /// Output, computed by the FMU.
    Output,
    /// Local variable, visible but not part of the connection interface.
    Local,
}

/// FMI 2.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variability {
    /// Never changes.
    Constant,
    /// Fixed after initialization.
    Fixed,
    /// May be changed between communication points.
    Tunable,
    /// Changes only at communication points / events.
    Discrete,
    /// May change continuously (Real only).
    Continuous,
}

/// FMI 2.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Initial {
    /// The start value is used as is.
    Exact,
    /// The start value is an iteration guess.
    Approx,
    /// Computed by the FMU; no start value.
    Calculated,
}

/// A start value of the variable's type.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Real start value.
    Real(f64),
    /// Integer start value.
    Integer(i32),
    /// Boolean start value.
    Boolean(bool),
    /// String start value.
    String(String),
}

impl Start {
    /// The scalar type of this start value.
    pub fn scalar_type(&self) -> ScalarType {
        match self {
            Start::Real(_) => ScalarType::Real,
            Start::Integer(_) => ScalarType::Integer,
            Start::Boolean(_) => ScalarType::Boolean,
            Start::String(_) => ScalarType::String,
        }
    }
}

/// One scalar variable of an FMU's interface.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Variable name as it appears in the XML (and in users' scripts: a contract).
    pub name: String,
    /// Value reference; pathfmu uses the declaration index, unique over all types.
    pub value_reference: u32,
    /// Scalar type.
    pub scalar_type: ScalarType,
    /// Causality.
    pub causality: Causality,
    /// Variability.
    pub variability: Variability,
    /// `initial` attribute, if written explicitly.
    pub initial: Option<Initial>,
    /// Start value (required for inputs, parameters and `initial` exact/approx).
    pub start: Option<Start>,
    /// Unit name (must be one of [`crate::units::UNITS`]); Real only.
    pub unit: Option<&'static str>,
    /// Lower bound (Real and Integer); values below are rejected by `fmi2Set*`.
    pub min: Option<f64>,
    /// Upper bound (Real and Integer); values above are rejected by `fmi2Set*`.
    pub max: Option<f64>,
    /// Description (meaningful: what it is, sign convention, equation reference).
    pub description: String,
}

impl Variable {
    fn new(
        name: &str,
        scalar_type: ScalarType,
        causality: Causality,
        variability: Variability,
        description: &str,
    ) -> Self {
        Variable {
            name: name.to_string(),
            value_reference: u32::MAX,
            scalar_type,
            causality,
            variability,
            initial: None,
            start: None,
            unit: None,
            min: None,
            max: None,
            description: description.to_string(),
        }
    }

    /// A continuous Real input with its start value.
    pub fn input(name: &str, start: f64, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Real,
            Causality::Input,
            Variability::Continuous,
            description,
        );
        v.start = Some(Start::Real(start));
        v.unit = Some(unit);
        v
    }

    /// A continuous Real output computed by the FMU (`initial = "calculated"`, no start).
    pub fn output(name: &str, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Real,
            Causality::Output,
            Variability::Continuous,
            description,
        );
        v.initial = Some(Initial::Calculated);
        v.unit = Some(unit);
        v
    }

    /// A discrete Integer output (`initial = "calculated"`).
    pub fn output_integer(name: &str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Integer,
            Causality::Output,
            Variability::Discrete,
            description,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A discrete Boolean output (`initial = "calculated"`).
    pub fn output_boolean(name: &str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Boolean,
            Causality::Output,
            Variability::Discrete,
            description,
        );
        v.initial = Some(Initial::Calculated);
        v
    }

    /// A fixed Real parameter (`initial = "exact"`) with start value and unit.
    pub fn parameter(name: &str, start: f64, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Real,
            Causality::Parameter,
            Variability::Fixed,
            description,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Real(start));
        v.unit = Some(unit);
        v
    }

    /// A fixed Integer parameter.
    pub fn parameter_integer(name: &str, start: i32, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Integer,
            Causality::Parameter,
            Variability::Fixed,
            description,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Integer(start));
        v
    }

    /// A fixed Boolean parameter.
    pub fn parameter_boolean(name: &str, start: bool, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Boolean,
            Causality::Parameter,
            Variability::Fixed,
            description,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::Boolean(start));
        v
    }

    /// A fixed String parameter.
    pub fn parameter_string(name: &str, start: &str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::String,
            Causality::Parameter,
            Variability::Fixed,
            description,
        );
        v.initial = Some(Initial::Exact);
        v.start = Some(Start::String(start.to_string()));
        v
    }

    /// A Real calculated parameter (computed at exit of initialization, `initial = "calculated"`).
    pub fn calculated(name: &str, unit: &'static str, description: &str) -> Self {
        let mut v = Self::new(
            name,
            ScalarType::Real,
            Causality::CalculatedParameter,
            Variability::Fixed,
            description,
        );
        v.initial = Some(Initial::Calculated);
        v.unit = Some(unit);
        v
    }

    /// Makes a parameter tunable (settable between communication points).
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }

    /// Declares the admissible range [min, max]; `fmi2Set*` rejects values outside it.
    pub fn range(mut self, min: f64, max: f64) -> Self {
        self.min = Some(min);
        self.max = Some(max);
        self
    }

    /// Whether a value is admissible for this variable's declared range.
    pub fn in_range(&self, x: f64) -> bool {
        self.min.is_none_or(|m| x >= m) && self.max.is_none_or(|m| x <= m)
    }

    /// Whether this variable may be set in the given phase (FMI 2.0 section 2.2.7, table of
    /// allowed `fmi2Set*` per causality/variability). `initialized` is false in the
    /// instantiated and initialization-mode states, true after `fmi2ExitInitializationMode`.
    pub fn settable(&self, initialized: bool) -> bool {
        match (self.causality, self.variability) {
            (_, Variability::Constant) => false,
            (Causality::Input, _) => true,
            (Causality::Parameter, Variability::Tunable) => true,
            (Causality::Parameter, _) => !initialized,
            _ => !initialized && matches!(self.initial, Some(Initial::Exact | Initial::Approx)),
        }
    }
}
